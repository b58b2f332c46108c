//! The stroke-driven gear's orifice damper and rebound factor against what does not come from
//! its own formulas: the contract's closed forms written here from the joint positions
//! (docs/model.md, "Linkage"), central differences of the gear itself, and the linear damper's
//! old formulas frozen in this file for the bits of the defaults.

use landing_gear_model::{
    DamperLaw, ForceLaw, StrokeGear, StrokeOutputs, StrokeParams, MAX_REBOUND_FACTOR,
};
use landing_gear_test_support::SplitMix64;

fn gear(params: StrokeParams) -> StrokeGear {
    StrokeGear::new(params).expect("valid parameters")
}

fn orifice(c_q: f64, rebound_factor: f64) -> StrokeParams {
    StrokeParams {
        damper_law: DamperLaw::Orifice,
        c_q,
        rebound_factor,
        ..StrokeParams::NOMINAL
    }
}

/// The paper's b = 1.5a and a b != 1.5a gear, under both laws.
fn shapes() -> Vec<StrokeParams> {
    let mut out = Vec::new();
    for law in [ForceLaw::Exact, ForceLaw::Paper] {
        for (a, b, l0) in [(0.2, 0.3, 0.24), (0.2, 0.4, 0.35)] {
            out.push(StrokeParams {
                a,
                b,
                l0,
                law,
                ..StrokeParams::NOMINAL
            });
        }
    }
    out
}

/// The contract at a stroke inside the travel, from the joint positions alone: the vertical
/// force W, the damper force along DB and the spring's rate dL/dt.
struct Contract {
    w: f64,
    damper_force: f64,
    spring_rate: f64,
}

fn contract(p: &StrokeParams, x: f64, xdot: f64) -> Contract {
    let (a, b) = (p.a, p.b);
    let (bp, bm, sum, diff) = (b + a / 2.0, b - a / 2.0, 1.5 * a + b, 1.5 * a - b);
    // L^2 = bp^2 cos^2 + bm^2 sin^2; at L0: the unloaded angle.
    let s2_0 = (bp * bp - p.l0 * p.l0) / (bp * bp - bm * bm);
    let length_of = |s2: f64| (bp * bp * (1.0 - s2) + bm * bm * s2).sqrt();
    // The law's height H (|EF| or X_m) gives sin^2 alpha; L' = dL/dx and W per T.
    let (length, l_rate, w_per_t) = match p.law {
        ForceLaw::Exact => {
            let h_of = |s2: f64| (diff * diff * (1.0 - s2) + sum * sum * s2).sqrt();
            let h = h_of(s2_0) - x;
            let s2 = (h * h - diff * diff) / (sum * sum - diff * diff);
            let length = length_of(s2);
            let g = h / (3.0 * length);
            (length, g, g)
        }
        ForceLaw::Paper => {
            let sin = s2_0.sqrt() - x / sum;
            let length = length_of(sin * sin);
            (
                length,
                2.0 * a * b * sin / (sum * length),
                a * sin / (2.0 * length),
            )
        }
    };
    let spring_rate = l_rate * xdot;
    let c = match p.damper_law {
        DamperLaw::Linear => p.c_d,
        DamperLaw::Orifice => p.c_q,
    } * if spring_rate < 0.0 {
        p.rebound_factor
    } else {
        1.0
    };
    let damper_force = match p.damper_law {
        DamperLaw::Linear => c * spring_rate,
        DamperLaw::Orifice => c * spring_rate * spring_rate.abs(),
    };
    Contract {
        w: (p.k_s * (length - p.l0) + damper_force) * w_per_t,
        damper_force,
        spring_rate,
    }
}

fn rel(got: f64, want: f64) -> f64 {
    (got - want).abs() / want.abs().max(1e-300)
}

#[test]
fn the_orifice_force_is_the_contracts_closed_form() {
    for shape in shapes() {
        for rebound_factor in [1.0, 4.0] {
            let p = StrokeParams {
                damper_law: DamperLaw::Orifice,
                c_q: 2500.0,
                rebound_factor,
                ..shape
            };
            let strut = gear(p).with_strut_only(true);
            let travel = strut.travel();
            for f in [0.01, 0.1, 0.4, 0.7, 0.95] {
                for xdot in [2.0, 0.3, 0.0, -0.3, -1.5] {
                    let x = f * travel;
                    let want = contract(&p, x, xdot);
                    let got = strut.evaluate(x, xdot);
                    assert!(
                        rel(got.force, want.w) < 1e-12 || (got.force - want.w).abs() < 1e-9,
                        "{p:?} x = {x}, xdot = {xdot}: force {} vs {}",
                        got.force,
                        want.w
                    );
                    assert!(
                        (got.damper_force - want.damper_force).abs()
                            <= 1e-12 * want.damper_force.abs() + 1e-9,
                        "damper force {} vs {}",
                        got.damper_force,
                        want.damper_force
                    );
                    // On the massless wheel: max(0, W).
                    let wheel = gear(p).evaluate(x, xdot);
                    assert_eq!(wheel.force, got.force.max(0.0));
                    assert_eq!(wheel.contact, got.force > 0.0);
                }
            }
        }
    }
}

#[test]
fn the_touchdown_step_is_c_q_g0_cubed_v0_squared() {
    // physics.md: on the massless wheel the orifice force steps at touchdown to c_q G0^3 v0^2;
    // nominal gear G0 = dL/dx = 0.76980 at the unloaded state.
    let (c_q, v0) = (3000.0, 2.0);
    let g = gear(orifice(c_q, 3.0));
    let at = g.evaluate(1e-12, v0);
    let g0: f64 = 0.769800;
    assert!(
        rel(at.force, c_q * g0.powi(3) * v0 * v0) < 1e-5,
        "{}",
        at.force
    );
    // The event indicator's limit below x = 0 is that force.
    assert!(rel(g.linkage_force(0.0, v0), at.force) < 1e-9);
    assert!(rel(g.linkage_force(-0.01, -v0), -3.0 * at.force) < 1e-9);
    // And for the linear damper c_d G0^2 v0, rebound factor included.
    let lin = gear(StrokeParams {
        c_d: 3000.0,
        rebound_factor: 2.0,
        ..StrokeParams::NOMINAL
    });
    let at = lin.evaluate(1e-12, -v0).damper_force;
    assert!(rel(at, -2.0 * 3000.0 * g0 * v0) < 1e-5);
    assert!(rel(lin.linkage_force(0.0, -v0), at * g0) < 1e-5);
}

/// Central differences of the gear's own force: stiffness and damping are its partials.
#[test]
fn damping_and_stiffness_are_finite_differences_of_the_force() {
    for shape in shapes() {
        for (law, c) in [(DamperLaw::Orifice, 3000.0), (DamperLaw::Linear, 2000.0)] {
            let p = StrokeParams {
                damper_law: law,
                c_d: c,
                c_q: c,
                rebound_factor: 3.0,
                ..shape
            };
            let strut = gear(p).with_strut_only(true);
            let travel = strut.travel();
            for f in [0.05, 0.3, 0.8] {
                for xdot in [1.7, 0.2, -0.2, -1.1] {
                    let x = f * travel;
                    let o = strut.evaluate(x, xdot);
                    let (dx, dv) = (1e-7 * travel, 1e-7);
                    let fd_x = (strut.evaluate(x + dx, xdot).force
                        - strut.evaluate(x - dx, xdot).force)
                        / (2.0 * dx);
                    let fd_v = (strut.evaluate(x, xdot + dv).force
                        - strut.evaluate(x, xdot - dv).force)
                        / (2.0 * dv);
                    let tol = |a: f64, b: f64| 1e-6 * a.abs().max(b.abs()) + 1e-6;
                    assert!(
                        (o.stiffness - fd_x).abs() <= tol(o.stiffness, fd_x),
                        "{law:?} {p:?} x = {x}, xdot = {xdot}: stiffness {} vs {fd_x}",
                        o.stiffness
                    );
                    assert!(
                        (o.damping - fd_v).abs() <= tol(o.damping, fd_v),
                        "{law:?} x = {x}, xdot = {xdot}: damping {} vs {fd_v}",
                        o.damping
                    );
                }
            }
        }
    }
}

#[test]
fn the_orifice_damping_is_twice_c_q_g_cubed_times_the_speed() {
    // Exact law: dW/dxdot = 2 c_q G^3 |xdot|, the rebound factor times that on rebound.
    let p = orifice(2000.0, 5.0);
    let g = gear(p).with_strut_only(true);
    for (x, xdot) in [(0.03, 1.2), (0.12, -0.7)] {
        let c = contract(&p, x, 1.0);
        let big_g = c.spring_rate; // L' at unit rate
        let factor = if xdot < 0.0 { 5.0 } else { 1.0 };
        let want = 2.0 * factor * 2000.0 * big_g.powi(3) * f64::abs(xdot);
        assert!(rel(g.evaluate(x, xdot).damping, want) < 1e-12);
    }
    // At rest the orifice has no damping at all: a linear damper's c_d G^2 would stay.
    assert_eq!(g.evaluate(0.05, 0.0).damping, 0.0);
}

#[test]
fn the_rebound_factor_scales_the_extension_side_only() {
    for law in [DamperLaw::Linear, DamperLaw::Orifice] {
        let with = |factor: f64| {
            gear(StrokeParams {
                damper_law: law,
                c_d: 1500.0,
                c_q: 1500.0,
                rebound_factor: factor,
                ..StrokeParams::NOMINAL
            })
            .with_strut_only(true)
        };
        let (one, three) = (with(1.0), with(3.0));
        for x in [0.02, 0.1, 0.3] {
            let static_w = one.evaluate(x, 0.0).force;
            for v in [0.1, 1.0, 2.5] {
                // Compression: the factor changes nothing, to the bit.
                assert_eq!(one.evaluate(x, v), three.evaluate(x, v));
                // Extension: the damper's share odd in the rate, times the factor.
                let up = one.evaluate(x, v).force - static_w;
                let down = three.evaluate(x, -v).force - static_w;
                assert!(
                    rel(down, -3.0 * up) < 1e-9,
                    "{law:?} x = {x}, v = {v}: {down} vs {}",
                    -3.0 * up
                );
                let d_up = one.evaluate(x, v).damper_force;
                let d_down = three.evaluate(x, -v).damper_force;
                assert!(rel(d_down, -3.0 * d_up) < 1e-12);
            }
        }
        // 0: no damping on rebound.
        let none = with(0.0);
        assert_eq!(none.evaluate(0.1, -1.0).damper_force, 0.0);
        assert_eq!(
            none.evaluate(0.1, -1.0).force,
            none.evaluate(0.1, 0.0).force
        );
    }
}

/// The linear damper's formulas before the orifice law, frozen here: the defaults (linear,
/// reboundFactor 1) must give their bits, whatever c_q is.
#[test]
fn the_defaults_keep_the_linear_dampers_bits() {
    let mut rng = SplitMix64::new(19);
    for shape in shapes() {
        let (kappa_l, kappa_g) = match shape.law {
            ForceLaw::Exact => (1.0 / 3.0, 1.0 / 3.0),
            ForceLaw::Paper => {
                let sum = 1.5 * shape.a + shape.b;
                (2.0 * shape.a * shape.b / (sum * sum), shape.a / (2.0 * sum))
            }
        };
        for c_d in [0.0, 800.0, 3000.0] {
            let p = StrokeParams { c_d, ..shape };
            let reference = gear(p);
            // c_q is not the linear law's: any value, the same bits.
            let other = gear(StrokeParams { c_q: 1234.5, ..p });
            for strut in [false, true] {
                let (g, o) = (
                    reference.with_strut_only(strut),
                    other.with_strut_only(strut),
                );
                for _ in 0..200 {
                    let x = rng.uniform(-0.05, 1.1) * g.travel();
                    let xdot = rng.uniform(-6.0, 6.0);
                    let out = g.evaluate(x, xdot);
                    assert_eq!(out, o.evaluate(x, xdot));
                    assert_eq!(g.partials(x, xdot), o.partials(x, xdot));
                    assert_eq!(
                        g.linkage_force(x, xdot).to_bits(),
                        o.linkage_force(x, xdot).to_bits()
                    );
                    if !(x > 0.0 && x <= g.travel()) {
                        continue;
                    }
                    // The old step, from the outputs it shares: r = H (1/L).
                    let length = out.spring_length;
                    let inv_l = 1.0 / length;
                    let r = out.height * inv_l;
                    let r_x = -(1.0 + kappa_l * r * r) * inv_l;
                    let damper_force = c_d * kappa_l * r * xdot;
                    let tension = out.spring_force + damper_force;
                    let w = kappa_g * r * tension;
                    assert_eq!(out.damper_force.to_bits(), damper_force.to_bits());
                    if w < 0.0 && !strut {
                        assert_eq!((out.force, out.stiffness, out.damping), (0.0, 0.0, 0.0));
                        continue;
                    }
                    let tension_x = kappa_l * (p.k_s * r + c_d * r_x * xdot);
                    assert_eq!(out.force.to_bits(), (w + 0.0).to_bits());
                    assert_eq!(
                        out.stiffness.to_bits(),
                        (kappa_g * (r_x * tension + r * tension_x)).to_bits()
                    );
                    assert_eq!(
                        out.damping.to_bits(),
                        (c_d * kappa_g * kappa_l * r * r).to_bits()
                    );
                    let pa = g.partials(x, xdot);
                    let g2 = kappa_g * kappa_l * r * r;
                    assert_eq!(pa.force.stroke_rate.to_bits(), (c_d * g2).to_bits());
                    assert_eq!(
                        pa.force.c_d.to_bits(),
                        (kappa_g * kappa_l * r * r * xdot).to_bits()
                    );
                    assert_eq!(
                        pa.damping.stroke.to_bits(),
                        (2.0 * c_d * kappa_g * kappa_l * r * r_x).to_bits()
                    );
                    // On rebound the coefficient is c_d times the factor.
                    let by_factor = if xdot < 0.0 { c_d * g2 * xdot } else { 0.0 };
                    assert_eq!(pa.force.c_q, 0.0);
                    assert!(rel(pa.force.rebound_factor, by_factor) < 1e-15 || by_factor == 0.0);
                }
            }
        }
    }
}

#[test]
fn under_the_orifice_law_c_d_is_not_used() {
    let p = orifice(2000.0, 2.5);
    let (a, b) = (gear(p), gear(StrokeParams { c_d: 5000.0, ..p }));
    for (x, xdot) in [(0.05, 1.0), (0.2, -0.5), (-0.01, 1.0), (0.6, 2.0)] {
        assert_eq!(a.evaluate(x, xdot), b.evaluate(x, xdot));
        assert_eq!(a.partials(x, xdot), b.partials(x, xdot));
    }
}

/// The power the damper takes from the airframe, `damping xdot^2 / degree` (the damper's share
/// of W is homogeneous of that degree in xdot), is the damper force along DB times dL/dt under
/// the exact law: the contract's `c_q |dL/dt|^3`.
#[test]
fn the_dampers_power_is_damping_times_rate_squared_over_the_degree() {
    for law in [DamperLaw::Linear, DamperLaw::Orifice] {
        let p = StrokeParams {
            damper_law: law,
            c_d: 1800.0,
            c_q: 1800.0,
            rebound_factor: 2.5,
            ..StrokeParams::NOMINAL
        };
        let g = gear(p).with_strut_only(true);
        for (x, xdot) in [(0.02, 2.0), (0.1, 0.4), (0.1, -0.4), (0.3, -1.3)] {
            let o = g.evaluate(x, xdot);
            let spring_rate = g.partials(x, xdot).spring_length.stroke * xdot;
            let power = o.damping * (xdot * xdot) / law.degree();
            assert!(
                rel(power, o.damper_force * spring_rate) < 1e-12,
                "{law:?} x = {x}, xdot = {xdot}"
            );
            if law == DamperLaw::Orifice {
                let c = if xdot < 0.0 { 2.5 * 1800.0 } else { 1800.0 };
                assert!(rel(power, c * spring_rate.abs().powi(3)) < 1e-12);
            }
        }
    }
}

#[test]
fn a_fast_orifice_rebound_lifts_the_massless_wheel_off() {
    let g = gear(orifice(3000.0, 4.0));
    let x = 0.02;
    let static_w = g.evaluate(x, 0.0).force;
    // W = 0 where the rebound damper's pull equals the spring's push: solve for the rate.
    let c = contract(&orifice(3000.0, 4.0), x, 1.0);
    let damper_per_v2 = 4.0 * 3000.0 * c.spring_rate.powi(3);
    let v_zero = -(static_w / damper_per_v2).sqrt();
    let before = g.evaluate(x, 0.99 * v_zero);
    let after = g.evaluate(x, 1.01 * v_zero);
    assert!(before.contact && before.force > 0.0);
    assert!(!after.contact);
    assert_eq!(
        (after.force, after.stiffness, after.damping),
        (0.0, 0.0, 0.0)
    );
    assert!(after.damper_force < 0.0, "the axial force the rate implies");
    assert!(g.linkage_force(x, 0.99 * v_zero) > 0.0 && g.linkage_force(x, 1.01 * v_zero) < 0.0);
    // The strut holds its wheel: the force goes negative instead.
    assert!(g.with_strut_only(true).evaluate(x, 1.01 * v_zero).force < 0.0);
}

fn fields(o: &StrokeOutputs) -> [f64; 4] {
    [o.force, o.stiffness, o.damping, o.damper_force]
}

/// Every partial of the damper's outputs, c_q's and reboundFactor's among them, against central
/// differences of rebuilt gears.
#[test]
fn partials_of_the_orifice_gear_match_central_differences() {
    for shape in shapes() {
        for law in [DamperLaw::Orifice, DamperLaw::Linear] {
            let p = StrokeParams {
                damper_law: law,
                c_d: 1500.0,
                c_q: 2500.0,
                rebound_factor: 2.0,
                ..shape
            };
            for strut in [false, true] {
                let g = gear(p).with_strut_only(strut);
                let travel = g.travel();
                for (f, xdot) in [(0.05, 1.3), (0.3, -0.4), (0.6, 0.7), (0.9, -1.8)] {
                    let x = f * travel;
                    if !strut && g.evaluate(x, xdot).force == 0.0 {
                        continue;
                    }
                    let pa = g.partials(x, xdot);
                    let got = [pa.force, pa.stiffness, pa.damping, pa.damper_force];
                    let at = |g: &StrokeGear, x: f64, v: f64| fields(&g.evaluate(x, v));
                    let central = |plus: [f64; 4], minus: [f64; 4], h: f64| {
                        std::array::from_fn::<f64, 4, _>(|i| (plus[i] - minus[i]) / (2.0 * h))
                    };
                    let (dx, dv, dc, df) = (1e-6 * travel, 1e-6, 1e-3, 1e-6);
                    let rebuilt = |q: StrokeParams| gear(q).with_strut_only(strut);
                    let by = [
                        central(at(&g, x + dx, xdot), at(&g, x - dx, xdot), dx),
                        central(at(&g, x, xdot + dv), at(&g, x, xdot - dv), dv),
                        central(
                            at(
                                &rebuilt(StrokeParams {
                                    c_d: 1500.0 + dc,
                                    ..p
                                }),
                                x,
                                xdot,
                            ),
                            at(
                                &rebuilt(StrokeParams {
                                    c_d: 1500.0 - dc,
                                    ..p
                                }),
                                x,
                                xdot,
                            ),
                            dc,
                        ),
                        central(
                            at(
                                &rebuilt(StrokeParams {
                                    c_q: 2500.0 + dc,
                                    ..p
                                }),
                                x,
                                xdot,
                            ),
                            at(
                                &rebuilt(StrokeParams {
                                    c_q: 2500.0 - dc,
                                    ..p
                                }),
                                x,
                                xdot,
                            ),
                            dc,
                        ),
                        central(
                            at(&g.with_rebound_factor(2.0 + df).unwrap(), x, xdot),
                            at(&g.with_rebound_factor(2.0 - df).unwrap(), x, xdot),
                            df,
                        ),
                    ];
                    let names = ["force", "stiffness", "damping", "damperForce"];
                    let value = at(&g, x, xdot);
                    for i in 0..4 {
                        let analytic = [
                            got[i].stroke,
                            got[i].stroke_rate,
                            got[i].c_d,
                            got[i].c_q,
                            got[i].rebound_factor,
                        ];
                        let steps = [dx, dv, dc, dc, df];
                        for (j, wrt) in ["stroke", "strokeRate", "c_d", "c_q", "reboundFactor"]
                            .iter()
                            .enumerate()
                        {
                            let fd = by[j][i];
                            let tol = 1e-6 * analytic[j].abs().max(fd.abs())
                                + 64.0 * f64::EPSILON * value[i].abs() / steps[j];
                            assert!(
                                (analytic[j] - fd).abs() <= tol,
                                "{law:?} strut {strut} {:?} x = {x}, xdot = {xdot}: d {}/d {wrt} = {} vs FD {fd}",
                                shape.law,
                                names[i],
                                analytic[j]
                            );
                        }
                    }
                }
            }
        }
    }
}

#[test]
fn bad_damper_parameters_are_refused_by_name() {
    for c_q in [-1.0, f64::NAN, f64::INFINITY] {
        let e = StrokeGear::new(orifice(c_q, 1.0)).unwrap_err();
        assert_eq!(e.parameter, "c_q");
        assert!(
            e.message.contains("must be zero or positive"),
            "{}",
            e.message
        );
        let g = gear(orifice(1.0, 1.0));
        assert_eq!(
            g.with_orifice_coefficient(c_q).unwrap_err().parameter,
            "c_q"
        );
    }
    for factor in [-0.5, MAX_REBOUND_FACTOR * 1.01, f64::NAN] {
        let e = StrokeGear::new(orifice(1.0, factor)).unwrap_err();
        assert_eq!(e.parameter, "reboundFactor");
        assert!(e.message.contains("from 0 to 100"), "{}", e.message);
        let g = gear(orifice(1.0, 1.0));
        assert!(g.with_rebound_factor(factor).is_err());
    }
    for factor in [0.0, MAX_REBOUND_FACTOR] {
        assert!(StrokeGear::new(orifice(1.0, factor)).is_ok());
    }
    // Tuning equals building anew.
    let g = gear(orifice(1.0, 1.0));
    assert_eq!(
        g.with_orifice_coefficient(2200.0)
            .unwrap()
            .with_rebound_factor(3.5)
            .unwrap(),
        gear(orifice(2200.0, 3.5))
    );
    assert_eq!(DamperLaw::parse(2), Ok(DamperLaw::Orifice));
    assert!(DamperLaw::parse(3).unwrap_err().contains("damperLaw = 3"));
}
