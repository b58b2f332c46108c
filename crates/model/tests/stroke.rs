//! The stroke-driven gear against what does not come from its own formulas: the numbers of
//! the physics contract (docs/model.md; re-derived by hand from the joint positions), the load-driven solver, central
//! differences, numerical quadrature and brute-force sampling.

use landing_gear_model::{
    ForceLaw, Gear, Params, Regime, StrokeGear, StrokeOutputs, StrokeParams, StrokePartial,
};
use landing_gear_test_support::SplitMix64;

const M: f64 = 40.0;
const G: f64 = 9.81;

fn stroke_gear(a: f64, b: f64, l0: f64, law: ForceLaw) -> StrokeGear {
    StrokeGear::new(StrokeParams {
        a,
        b,
        l0,
        law,
        ..StrokeParams::NOMINAL
    })
    .expect("valid parameters")
}

fn nominal() -> StrokeGear {
    StrokeGear::new(StrokeParams::NOMINAL).unwrap()
}

fn close(got: f64, want: f64, tol: f64) -> bool {
    (got - want).abs() <= tol
}

/// The gear shapes used throughout: the paper's b = 1.5a, two with b != 1.5a (one with b < 1.5a)
/// and a small one; all valid for both laws and for the load-driven gear.
fn shapes() -> [(f64, f64, f64); 4] {
    [
        (0.2, 0.3, 0.24),
        (0.2, 0.4, 0.35),
        (0.1, 0.25, 0.2),
        (0.3, 0.2, 0.25),
    ]
}

/// Speed at which a 40 kg mass would arrive if the gear had just absorbed `energy` (J) over the
/// stroke `x` (m): `m v^2 / 2 = energy - m g x`.
fn speed_for(energy: f64, x: f64) -> f64 {
    (2.0 * (energy - M * G * x) / M).sqrt()
}

#[test]
fn physics_md_numbers_for_the_nominal_gear() {
    let gear = nominal();
    // 40 kg at 2 m/s, lambda = 0: x_max = 70.62 mm, 2612.5 N, 6.66 g.
    let x_max = gear.max_stroke(M, 2.0, G, 0.0, 0.0);
    assert!(close(x_max * 1e3, 70.62, 0.005), "x_max = {x_max}");
    let at_max = gear.evaluate(x_max, 0.0);
    assert!(close(at_max.force, 2612.5, 0.05), "{}", at_max.force);
    assert!(close(at_max.force / (M * G), 6.66, 0.005));
    // The peak at 182.05 mm, beta = 141.66 deg, with the load-driven capacity 3580.90 N.
    let x_peak = gear.stroke_at_capacity();
    assert!(gear.has_peak());
    assert!(close(x_peak * 1e3, 182.05, 0.005), "{x_peak}");
    assert!(
        close(gear.capacity(), 3580.90, 0.005),
        "{}",
        gear.capacity()
    );
    assert!(close(
        gear.evaluate(x_peak, 0.0).beta.to_degrees(),
        141.66,
        0.005
    ));
    // The spring holds 474.1 J there: about 4.49 m/s.
    let e_peak = gear.spring_energy(x_peak);
    assert!(close(e_peak, 474.1, 0.05), "{e_peak}");
    assert!(close(speed_for(e_peak, x_peak), 4.49, 0.005));
    // Links flat at 554.26 mm with L = b + a/2 = 0.4 m: 1280 J, about 7.29 m/s.
    let x_flat = gear.travel();
    assert!(close(x_flat * 1e3, 554.26, 0.005), "{x_flat}");
    let flat = gear.evaluate(x_flat, 0.0);
    assert!(close(flat.spring_length, 0.4, 1e-12));
    assert!(close(flat.alpha, 0.0, 1e-12));
    assert!(close(gear.spring_energy(x_flat), 1280.0, 1e-9));
    assert!(close(speed_for(1280.0, x_flat), 7.29, 0.005));
    // G0 = dL/dx = 0.7698 at the unloaded state, k_t0 = k_s G0^2 = 59259 N/m.
    let g0 = gear.partials(1e-12, 0.0).spring_length.stroke;
    assert!(close(g0, 0.7698, 5e-5), "{g0}");
    let k0 = gear.evaluate(1e-12, 0.0).stiffness;
    assert!(
        close(k0, 1e5 * 0.7698003589195012_f64.powi(2), 1e-3),
        "{k0}"
    );
    assert!(close(k0, 59259.26, 0.01));
    // Critical damping of 40 kg on it: 2 sqrt(59259 * 40) = 3079 N s/m of damping, reached with
    // c_d = 3079 / G0^2 = 5196 N s/m ("about 5200").
    let critical = 2.0 * (k0 * M).sqrt();
    assert!(close(critical, 3080.0, 1.0), "{critical}");
    let c_d = critical / (g0 * g0);
    assert!(close(c_d, 5200.0, 5.0), "{c_d}");
    let damped = gear.with_damping(c_d).unwrap();
    let touch = damped.evaluate(1e-12, 2.0);
    assert!(close(touch.damping, critical, 1e-6 * critical));
}

#[test]
fn the_landing_thresholds_of_physics_md() {
    let gear = nominal();
    let x_peak = gear.stroke_at_capacity();
    // Snap-through above about 4.49 m/s, bottoming above about 7.29 m/s.
    assert!(gear.max_stroke(M, 4.48, G, 0.0, 0.0) < x_peak);
    assert!(gear.max_stroke(M, 4.50, G, 0.0, 0.0) > x_peak);
    // The 7.29 m/s once quoted is the speed whose energy the spring holds at the end of travel,
    // but past x = 524.8 mm the force falls below the weight (it is 0 with the links flat), so
    // the mass stops earlier: it bottoms only above 7.3085 m/s, where m v^2 / 2 reaches the
    // largest `k_s (L - L0)^2 / 2 - m g x` over the travel (1068.29 J at x = 524.79 mm).
    assert!(gear.max_stroke(M, 7.30, G, 0.0, 0.0) < gear.travel());
    let bottomed = gear.max_stroke(M, 7.31, G, 0.0, 0.0);
    assert!(bottomed > gear.travel());
    // On the stop the balance is k_stop y^2 / 2 = m v^2/2 + m g x - 1280 J (the nominal
    // gear's frozen linkage carries no force, h = 0 there).
    let y = bottomed - gear.travel();
    let surplus = 0.5 * M * 7.31 * 7.31 + M * G * bottomed - 1280.0;
    assert!(close(0.5 * 1e7 * y * y, surplus, 1e-6 * surplus));
    // The drop height adds m g d: from d at v0 the gear sees the touchdown speed.
    let d = 0.05;
    let v_touch = (4.0 + 2.0 * G * d).sqrt();
    let from_height = gear.max_stroke(M, 2.0, G, 0.0, d);
    assert!(close(
        from_height,
        gear.max_stroke(M, v_touch, G, 0.0, 0.0),
        1e-12
    ));
    // Lift lowers the stroke: lambda = 1 leaves only the kinetic energy.
    let lifted = gear.max_stroke(M, 2.0, G, 1.0, 0.0);
    assert!(lifted < x_max_nominal(&gear));
    assert!(close(gear.spring_energy(lifted), 80.0, 1e-9));
}

fn x_max_nominal(gear: &StrokeGear) -> f64 {
    gear.max_stroke(M, 2.0, G, 0.0, 0.0)
}

/// The energy balance solved independently with the load-driven gear: bisection in alpha on
/// its joint positions (spring length |DB|, height from the pins), from the unloaded state down.
#[test]
fn x_max_agrees_with_the_load_driven_geometry() {
    let gear = Gear::new(Params::NOMINAL).unwrap();
    let a0 = gear.alpha_unloaded();
    let h0 = gear.kinematics(a0).height;
    let residual = |alpha: f64| {
        let k = gear.kinematics(alpha);
        let l = (k.joints.d - k.joints.b).norm();
        0.5 * 1e5 * (l - 0.24).powi(2) - 0.5 * M * 4.0 - M * G * (h0 - k.height)
    };
    let (mut lo, mut hi) = (gear.alpha_peak(), a0);
    for _ in 0..100 {
        let mid = 0.5 * (lo + hi);
        if residual(mid) > 0.0 {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    let want = h0 - gear.kinematics(lo).height;
    let got = nominal().max_stroke(M, 2.0, G, 0.0, 0.0);
    assert!(close(got, want, 1e-12), "{got} {want}");
    // The bottoming speed: the largest k_s (L - L0)^2 / 2 - m g x over the travel, on a grid
    // of alpha from the unloaded state to the flat links.
    let n = 200_000;
    let most = (0..=n)
        .map(|i| residual(a0 * f64::from(i) / f64::from(n)) + 0.5 * M * 4.0)
        .fold(f64::MIN, f64::max);
    let v_bottom = (2.0 * most / M).sqrt();
    assert!(close(v_bottom, 7.3085, 5e-5), "{v_bottom}");
    let stroke = nominal();
    assert!(stroke.max_stroke(M, v_bottom - 1e-4, G, 0.0, 0.0) < stroke.travel());
    assert!(stroke.max_stroke(M, v_bottom + 1e-4, G, 0.0, 0.0) > stroke.travel());
}

#[test]
fn force_matches_the_load_driven_gear_at_its_deflection() {
    for law in [ForceLaw::Exact, ForceLaw::Paper] {
        for (a, b, l0) in shapes() {
            let load_driven = Gear::new(Params {
                a,
                b,
                l0,
                k_s: 1e5,
                law,
            })
            .unwrap();
            let gear = stroke_gear(a, b, l0, law);
            let cap = load_driven.capacity();
            assert!(close(gear.capacity(), cap, 1e-12 * cap));
            let peak = load_driven.at_capacity().deflection;
            assert!(close(gear.stroke_at_capacity(), peak, 1e-7 * peak));
            let mut worst = 0.0_f64;
            for i in 1..=39 {
                let w = cap * f64::from(i) * 0.025;
                let s = load_driven.solve(w, None).unwrap().state;
                let out = gear.evaluate(s.deflection, 0.0);
                worst = worst.max((out.force / w - 1.0).abs());
                let tol = 1e-9;
                assert!(close(out.alpha, s.alpha, tol), "{law:?} {a} {b} {w}");
                assert!(close(out.beta, s.beta, tol));
                assert!(close(out.theta3, s.theta3, tol));
                assert!(close(out.theta4, s.theta4, tol));
                assert!(close(out.spring_length, s.spring_length, tol));
                assert!(close(out.height, s.height, tol));
                assert!(close(out.spring_force, s.spring_force, 1e-9 * w));
                assert!(close(
                    out.stiffness,
                    s.stiffness,
                    1e-6 * s.stiffness.abs() + 1e-6
                ));
                assert!(out.contact && !out.snap_through && !out.bottomed);
            }
            assert!(
                worst <= 1e-9,
                "{law:?} ({a}, {b}, {l0}): |force/W - 1| = {worst:e}"
            );
        }
    }
}

#[test]
fn off_the_ground_the_gear_shows_its_unloaded_state() {
    for law in [ForceLaw::Exact, ForceLaw::Paper] {
        for (a, b, l0) in shapes() {
            let unloaded = Gear::new(Params {
                a,
                b,
                l0,
                k_s: 1e5,
                law,
            })
            .unwrap()
            .unloaded();
            let gear = stroke_gear(a, b, l0, law).with_damping(2000.0).unwrap();
            for x in [0.0, -1e-9, -0.3] {
                let out = gear.evaluate(x, 1.5);
                assert_eq!((out.force, out.stiffness, out.damping), (0.0, 0.0, 0.0));
                assert_eq!((out.spring_force, out.damper_force), (0.0, 0.0));
                assert!(!out.contact && !out.snap_through && !out.bottomed);
                assert!(close(out.alpha, unloaded.alpha, 1e-14));
                assert!(close(out.theta3, unloaded.theta3, 1e-14));
                assert!(close(out.theta4, unloaded.theta4, 1e-14));
                assert!(close(out.height, unloaded.height, 1e-15));
                assert_eq!(out.spring_length, l0);
            }
            // Continuous at touchdown with no rate (alpha moves like sqrt(x) from 90 deg).
            let just = gear.evaluate(1e-13, 0.0);
            assert!(close(just.alpha, unloaded.alpha, 1e-6));
            assert!(just.force.abs() < 1e-6);
        }
    }
}

#[test]
fn a_nan_stroke_is_not_hidden() {
    let gear = nominal();
    assert!(gear.evaluate(f64::NAN, 0.0).force.is_nan());
    assert!(gear.evaluate(0.1, f64::NAN).force.is_nan());
}

#[test]
fn the_damper_on_the_spring_axis() {
    // Exact law: damping = c_d G^2 with G = dL/dx, the spring axis's lever; the damper force is
    // c_d times the spring's own rate of extension (measured here by differencing L).
    let gear = stroke_gear(0.2, 0.4, 0.35, ForceLaw::Exact)
        .with_damping(3000.0)
        .unwrap();
    for x in [0.01, 0.1, 0.2] {
        let rate = 1.3;
        let dx = 1e-6;
        let lp = gear.evaluate(x + dx, rate).spring_length;
        let lm = gear.evaluate(x - dx, rate).spring_length;
        let lever = (lp - lm) / (2.0 * dx);
        let out = gear.evaluate(x, rate);
        assert!(close(
            out.damping,
            3000.0 * lever * lever,
            1e-6 * out.damping
        ));
        assert!(close(
            out.damper_force,
            3000.0 * lever * rate,
            1e-6 * out.damper_force
        ));
        // Virtual work: force = (spring + damper tension) dL/dx.
        let tension = out.spring_force + out.damper_force;
        assert!(close(out.force, tension * lever, 1e-6 * out.force));
    }
    // Eq. 8 with b = 1.5a: half of the exact law's damping, as for the load and the stiffness.
    let exact = nominal().with_damping(1000.0).unwrap();
    let paper = stroke_gear(0.2, 0.3, 0.24, ForceLaw::Paper)
        .with_damping(1000.0)
        .unwrap();
    for x in [0.02, 0.15, 0.4] {
        let (e, p) = (exact.evaluate(x, 0.7), paper.evaluate(x, 0.7));
        assert!(close(p.damping, 0.5 * e.damping, 1e-12 * e.damping));
        assert!(close(p.force, 0.5 * e.force, 1e-12 * e.force));
    }
}

#[test]
fn rebound_faster_than_the_spring_lifts_the_wheel_off() {
    let gear = nominal().with_damping(20000.0).unwrap();
    let x = 0.05;
    let still = gear.evaluate(x, 0.0);
    let out = gear.evaluate(x, -3.0);
    assert!(out.spring_force + out.damper_force < 0.0);
    assert_eq!((out.force, out.stiffness, out.damping), (0.0, 0.0, 0.0));
    assert!(
        !out.contact,
        "stroke > 0 but W < 0: the wheel is in the air"
    );
    let p = gear.partials(x, -3.0);
    assert_eq!(p.force, StrokePartial::default());
    assert_eq!(p.stiffness, StrokePartial::default());
    // Compression keeps pushing.
    assert!(gear.evaluate(x, 3.0).force > still.force);
}

#[test]
fn a_gear_with_no_peak_is_valid_and_never_snaps_through() {
    // Exact law, a = 0.2, b = 0.6: the peak needs L0 < 3 (0.7)^3 / (0.3^2 + 3 0.7^2) = 0.6596 m.
    let params = Params {
        a: 0.2,
        b: 0.6,
        l0: 0.68,
        k_s: 1e5,
        law: ForceLaw::Exact,
    };
    assert_eq!(Gear::new(params).unwrap_err().parameter, "L0");
    let gear = stroke_gear(0.2, 0.6, 0.68, ForceLaw::Exact);
    assert!(!gear.has_peak());
    assert_eq!(gear.stroke_at_capacity(), gear.travel());
    // x_travel = h0 - |3a/2 - b|, with h0 from the joint positions of the load-driven kinematics.
    let k0 = landing_gear_model::Gear::new(Params { l0: 0.6, ..params })
        .unwrap()
        .kinematics(gear.evaluate(0.0, 0.0).alpha);
    let h0 = (k0.joints.e - k0.joints.f).norm();
    assert!(close(gear.travel(), h0 - 0.3, 1e-12));
    // The force rises all the way (sampled), and the capacity is its value at the travel.
    let mut last = 0.0;
    for i in 1..=2000 {
        let x = gear.travel() * f64::from(i) / 2000.0;
        let out = gear.evaluate(x, 0.0);
        assert!(out.force > last, "{x}");
        assert!(out.stiffness > 0.0);
        assert!(!out.snap_through && !out.bottomed);
        assert!(gear.indicators(x).snap_through < 0.0);
        last = out.force;
    }
    assert!(close(gear.capacity(), last, 1e-12 * last));
    let beyond = gear.evaluate(gear.travel() + 1e-3, 0.0);
    assert!(beyond.bottomed && !beyond.snap_through);
    assert!(close(beyond.force, last + 1e4, 1e-9 * last));
}

#[test]
fn capacity_is_the_largest_force_over_the_travel() {
    let mut rng = SplitMix64::new(10);
    for _ in 0..200 {
        let a = rng.uniform(0.05, 1.0);
        let b = rng.uniform(a / 2.0 * 1.05, 4.0 * a);
        let l0 = rng.uniform(b - a / 2.0, b + a / 2.0 - 1e-3 * a);
        let law = if rng.chance(0.5) {
            ForceLaw::Exact
        } else {
            ForceLaw::Paper
        };
        let gear = stroke_gear(a, b, l0, law);
        let n = 4000;
        let (mut best, mut at) = (0.0_f64, 0.0);
        for i in 1..=n {
            let x = gear.travel() * f64::from(i) / f64::from(n);
            let f = gear.evaluate(x, 0.0).force;
            if f > best {
                (best, at) = (f, x);
            }
        }
        let cap = gear.capacity();
        assert!(cap >= best * (1.0 - 1e-12), "{a} {b} {l0} {law:?}");
        assert!(
            cap <= best * (1.0 + 1e-5),
            "{a} {b} {l0} {law:?}: {cap} {best}"
        );
        let spacing = gear.travel() / f64::from(n);
        assert!((gear.stroke_at_capacity() - at).abs() <= 1.01 * spacing);
        // The flags follow the peak.
        let x_cap = gear.stroke_at_capacity();
        if gear.has_peak() {
            assert!(!gear.evaluate(x_cap, 0.0).snap_through);
            assert!(gear.evaluate(x_cap + spacing, 0.0).snap_through);
            assert!(gear.evaluate(x_cap + spacing, 0.0).stiffness < 0.0);
        }
    }
}

#[test]
fn indicators_change_sign_with_the_flags() {
    for law in [ForceLaw::Exact, ForceLaw::Paper] {
        for (a, b, l0) in shapes() {
            let gear = stroke_gear(a, b, l0, law);
            let top = 1.2 * gear.travel();
            for i in -100..=1200 {
                let x = top * f64::from(i) / 1000.0;
                let out = gear.evaluate(x, 0.4);
                let z = gear.indicators(x);
                assert_eq!(out.contact, z.contact > 0.0, "{x}");
                assert_eq!(out.snap_through, z.snap_through > 0.0, "{x}");
                assert_eq!(out.bottomed, z.bottomed > 0.0, "{x}");
                assert_eq!(z.to_array(), [z.contact, z.snap_through, z.bottomed]);
                let regime = match (out.contact, out.bottomed) {
                    (false, _) => Regime::Free,
                    (true, false) => Regime::Linkage,
                    (true, true) => Regime::Bottomed,
                };
                assert_eq!(gear.regime(x), regime);
            }
            // Exactly at each crossing the flag is still clear: it sets just past it.
            assert!(!gear.evaluate(gear.travel(), 0.0).bottomed);
            assert!(gear.evaluate(gear.travel() * (1.0 + 1e-15), 0.0).bottomed);
        }
    }
}

#[test]
fn on_the_stop_the_linkage_is_frozen() {
    for law in [ForceLaw::Exact, ForceLaw::Paper] {
        for (a, b, l0) in shapes() {
            let gear = stroke_gear(a, b, l0, law).with_damping(500.0).unwrap();
            let t = gear.travel();
            let end = gear.evaluate(t, 0.0);
            for y in [1e-9, 1e-4, 0.01] {
                let out = gear.evaluate(t + y, 2.0);
                assert!(out.bottomed);
                assert_eq!(out.alpha, 0.0);
                assert_eq!(out.stiffness, 1e7);
                assert_eq!(out.damping, 0.0);
                assert_eq!(out.damper_force, 0.0);
                assert!(close(out.spring_length, end.spring_length, 1e-15));
                assert!(close(out.height, end.height, 1e-15));
                assert!(close(out.spring_length, b + a / 2.0, 1e-12));
                // The static force is continuous through the end of travel.
                assert!(close(
                    out.force,
                    end.force + 1e7 * y,
                    1e-9 * (1.0 + end.force)
                ));
            }
            // Links flat: h = |3a/2 - b| (exact), X_m = 0 (eq. 8).
            let flat_height = match law {
                ForceLaw::Exact => (1.5 * a - b).abs(),
                ForceLaw::Paper => 0.0,
            };
            assert!(close(end.height, flat_height, 1e-12));
        }
    }
}

/// Central differences of `evaluate` in stroke and rate, and of rebuilt gears in k_s and c_d.
fn check_partials(gear: &StrokeGear, x: f64, rate: f64) {
    let fields = |o: &StrokeOutputs| {
        [
            o.force,
            o.stiffness,
            o.damping,
            o.alpha,
            o.beta,
            o.theta3,
            o.theta4,
            o.height,
            o.spring_length,
            o.spring_force,
            o.damper_force,
        ]
    };
    let p = gear.partials(x, rate);
    let got = [
        p.force,
        p.stiffness,
        p.damping,
        p.alpha,
        p.beta,
        p.theta3,
        p.theta4,
        p.height,
        p.spring_length,
        p.spring_force,
        p.damper_force,
    ];
    let names = [
        "force",
        "stiffness",
        "damping",
        "alpha",
        "beta",
        "theta3",
        "theta4",
        "height",
        "springLength",
        "springForce",
        "damperForce",
    ];
    let StrokeParams { k_s, c_d, .. } = *gear.params();
    let dx = 1e-6 * gear.travel();
    let dv = 1e-6;
    let dk = 1e-6 * k_s;
    let dc = 1e-3;
    let diff = |plus: StrokeOutputs, minus: StrokeOutputs, h: f64| {
        let (p, m) = (fields(&plus), fields(&minus));
        std::array::from_fn::<f64, 11, _>(|i| (p[i] - m[i]) / (2.0 * h))
    };
    let by_x = diff(gear.evaluate(x + dx, rate), gear.evaluate(x - dx, rate), dx);
    let by_v = diff(gear.evaluate(x, rate + dv), gear.evaluate(x, rate - dv), dv);
    let by_k = diff(
        gear.with_spring_constant(k_s + dk)
            .unwrap()
            .evaluate(x, rate),
        gear.with_spring_constant(k_s - dk)
            .unwrap()
            .evaluate(x, rate),
        dk,
    );
    let by_c = diff(
        gear.with_damping(c_d + dc).unwrap().evaluate(x, rate),
        gear.with_damping(c_d - dc).unwrap().evaluate(x, rate),
        dc,
    );
    let value = fields(&gear.evaluate(x, rate));
    for i in 0..11 {
        let pairs = [
            ("stroke", got[i].stroke, by_x[i], dx),
            ("strokeRate", got[i].stroke_rate, by_v[i], dv),
            ("k_s", got[i].k_s, by_k[i], dk),
            ("c_d", got[i].c_d, by_c[i], dc),
        ];
        for (wrt, analytic, fd, h) in pairs {
            // Truncation (relative) plus the rounding of the two evaluations over 2h.
            let tol =
                1e-6 * analytic.abs().max(fd.abs()) + 64.0 * f64::EPSILON * value[i].abs() / h;
            assert!(
                (analytic - fd).abs() <= tol,
                "d {}/d {wrt} at x = {x}, rate = {rate}, {:?}: analytic {analytic}, FD {fd}",
                names[i],
                gear.params()
            );
        }
    }
    // The calculated parameters: capacity is linear in k_s, the strokes do not move.
    let cap = (gear.with_spring_constant(k_s + dk).unwrap().capacity()
        - gear.with_spring_constant(k_s - dk).unwrap().capacity())
        / (2.0 * dk);
    assert!(close(p.capacity.k_s, cap, 1e-9 * cap));
    assert_eq!(p.travel, StrokePartial::default());
    assert_eq!(p.stroke_at_capacity, StrokePartial::default());
}

#[test]
fn partials_match_central_differences() {
    for law in [ForceLaw::Exact, ForceLaw::Paper] {
        for (a, b, l0) in shapes() {
            for c_d in [0.0_f64, 1500.0] {
                // c_d = 0 would make the c_d difference leave the valid range: start above it.
                let gear = stroke_gear(a, b, l0, law)
                    .with_damping(c_d.max(1e-2))
                    .unwrap();
                let t = gear.travel();
                for f in [0.02, 0.2, 0.5, 0.8, 0.97] {
                    for rate in [0.0, 1.7, -0.4] {
                        check_partials(&gear, f * t, rate);
                    }
                }
                // On the stop.
                check_partials(&gear, 1.01 * t, 0.3);
                // Off the ground: nothing moves.
                check_partials(&gear, -0.01, 0.3);
            }
        }
    }
}

#[test]
fn partials_match_central_differences_on_random_gears() {
    let mut rng = SplitMix64::new(42);
    for _ in 0..150 {
        let a = rng.uniform(0.05, 1.0);
        let b = rng.uniform(a / 2.0 * 1.1, 4.0 * a);
        // Away from the two ends of the L0 range, where alpha0 = 90 deg (alpha ~ sqrt(x)) or
        // the travel vanishes.
        let (lo, hi) = (b - a / 2.0, b + a / 2.0);
        let l0 = rng.uniform(lo + 0.05 * a, hi - 0.05 * a);
        let law = if rng.chance(0.5) {
            ForceLaw::Exact
        } else {
            ForceLaw::Paper
        };
        let gear = StrokeGear::new(StrokeParams {
            a,
            b,
            l0,
            k_s: 10f64.powf(rng.uniform(3.0, 6.0)),
            c_d: rng.uniform(1.0, 5000.0),
            k_stop: 1e7,
            law,
            ..StrokeParams::NOMINAL
        })
        .unwrap();
        for _ in 0..5 {
            let x = rng.uniform(0.02, 0.95) * gear.travel();
            check_partials(&gear, x, rng.uniform(0.0, 3.0));
        }
    }
}

#[test]
fn partials_at_the_end_of_travel() {
    // b = 1.5a: every derivative stays finite at the flat links, and agrees with a backward
    // difference (the linkage side).
    for law in [ForceLaw::Exact, ForceLaw::Paper] {
        let gear = stroke_gear(0.2, 0.3, 0.24, law);
        let t = gear.travel();
        let p = gear.partials(t, 0.0);
        let dx = 1e-7;
        let back = |f: fn(&StrokeOutputs) -> f64| {
            (f(&gear.evaluate(t, 0.0)) - f(&gear.evaluate(t - dx, 0.0))) / dx
        };
        for (analytic, fd) in [
            (p.alpha.stroke, back(|o| o.alpha)),
            (p.theta3.stroke, back(|o| o.theta3)),
            (p.theta4.stroke, back(|o| o.theta4)),
            (p.force.stroke, back(|o| o.force)),
        ] {
            assert!(analytic.is_finite());
            assert!(
                close(analytic, fd, 1e-5 * analytic.abs().max(1.0)),
                "{law:?}: {analytic} {fd}"
            );
        }
    }
    // b != 1.5a under the exact law: h has its minimum at alpha = 0, so alpha moves infinitely
    // fast there; the partials say so with a non-finite value, the forces stay finite.
    let gear = stroke_gear(0.2, 0.4, 0.35, ForceLaw::Exact);
    let p = gear.partials(gear.travel(), 0.0);
    for angle in [p.alpha, p.beta, p.theta3, p.theta4] {
        assert!(!angle.stroke.is_finite());
    }
    for v in [p.force.stroke, p.stiffness.stroke, p.spring_length.stroke] {
        assert!(v.is_finite());
    }
    // ...and just inside, large but finite, growing like 1/sqrt(travel - x).
    let near = |y: f64| gear.partials(gear.travel() - y, 0.0).alpha.stroke;
    let ratio = near(1e-8) / near(1e-6);
    assert!(close(ratio, 10.0, 1e-3), "{ratio}");
    // The same gear under eq. 8 has X_m = sum sin(alpha): finite.
    let paper = stroke_gear(0.2, 0.4, 0.35, ForceLaw::Paper);
    assert!(paper.partials(paper.travel(), 0.0).alpha.stroke.is_finite());
}

/// Gauss-Legendre, 5 points, on `panels` equal panels.
fn integrate(f: impl Fn(f64) -> f64, lo: f64, hi: f64, panels: u32) -> f64 {
    let nodes = [
        (0.0, 128.0 / 225.0),
        (-0.538_469_310_105_683_1, 0.478_628_670_499_366_5),
        (0.538_469_310_105_683_1, 0.478_628_670_499_366_5),
        (-0.906_179_845_938_664, 0.236_926_885_056_189_1),
        (0.906_179_845_938_664, 0.236_926_885_056_189_1),
    ];
    let h = (hi - lo) / f64::from(panels);
    (0..panels)
        .map(|i| {
            let mid = lo + h * (f64::from(i) + 0.5);
            nodes
                .iter()
                .map(|(t, w)| w * f(mid + 0.5 * h * t))
                .sum::<f64>()
                * 0.5
                * h
        })
        .sum()
}

#[test]
fn the_work_of_the_force_is_the_spring_energy() {
    for law in [ForceLaw::Exact, ForceLaw::Paper] {
        for (a, b, l0) in shapes() {
            let gear = stroke_gear(a, b, l0, law);
            let t = gear.travel();
            for f in [0.1, 0.33, 0.7, 1.0] {
                let x = f * t;
                let work = integrate(|s| gear.evaluate(s, 0.0).force, 0.0, x, 400);
                let spring = gear.spring_energy(x);
                let want = 0.5 * 1e5 * (gear.evaluate(x, 0.0).spring_length - l0).powi(2);
                assert!(close(spring, want, 1e-12 * want));
                assert!(
                    close(gear.work(x), work, 1e-9 * work),
                    "{law:?} {a} {b} {f}"
                );
                if law == ForceLaw::Exact {
                    assert!(close(work, spring, 1e-9 * spring), "{a} {b} {f}");
                }
            }
            // Eq. 8 with b = 1.5a carries half the load of the exact law, so half the work.
            if law == ForceLaw::Paper && b == 1.5 * a {
                assert!(close(gear.work(t), 0.5 * gear.spring_energy(t), 1e-12));
            }
            // On the stop: plus the work of the frozen linkage and of the stop.
            let y = 0.02;
            let beyond = gear.work(t) + integrate(|s| gear.evaluate(s, 0.0).force, t, t + y, 50);
            assert!(close(gear.work(t + y), beyond, 1e-9 * beyond));
        }
    }
}

#[test]
fn invalid_parameters_name_the_parameter() {
    let with = |f: fn(&mut StrokeParams)| {
        let mut p = StrokeParams::NOMINAL;
        f(&mut p);
        StrokeGear::new(p).map(|_| ()).unwrap_err()
    };
    let e = with(|p| p.l0 = 0.4);
    assert_eq!(e.parameter, "L0");
    assert!(e.message.contains("no travel"), "{}", e.message);
    assert_eq!(with(|p| p.l0 = 0.05).parameter, "L0");
    // An ulp below b + a/2 the travel is tiny (about 10 nm), and still computes.
    let tiny = StrokeGear::new(StrokeParams {
        l0: 0.4 - 5e-17,
        ..StrokeParams::NOMINAL
    })
    .unwrap();
    assert!(
        tiny.travel() > 0.0 && tiny.travel() < 1e-7,
        "{}",
        tiny.travel()
    );
    for x in [0.5, 1.0, 2.0].map(|f| f * tiny.travel()) {
        let out = tiny.evaluate(x, 0.1);
        assert!(out.force.is_finite() && out.stiffness.is_finite() && out.alpha.is_finite());
        assert!(tiny.partials(x, 0.1).force.stroke.is_finite());
    }
    assert_eq!(with(|p| p.c_d = -1.0).parameter, "c_d");
    assert_eq!(with(|p| p.c_d = f64::NAN).parameter, "c_d");
    assert_eq!(with(|p| p.k_stop = 0.0).parameter, "k_stop");
    assert_eq!(with(|p| p.k_s = f64::INFINITY).parameter, "k_s");
    assert_eq!(with(|p| p.b = 0.1).parameter, "b");
    let gear = nominal();
    assert_eq!(gear.with_damping(-2.0).unwrap_err().parameter, "c_d");
    assert_eq!(gear.with_spring_constant(0.0).unwrap_err().parameter, "k_s");
    // Tuning equals building anew.
    let tuned = gear.with_spring_constant(3e4).unwrap();
    let fresh = StrokeGear::new(StrokeParams {
        k_s: 3e4,
        ..StrokeParams::NOMINAL
    })
    .unwrap();
    assert_eq!(tuned, fresh);
}
