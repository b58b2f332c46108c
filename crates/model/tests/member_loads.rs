//! The loads in every member (`Members`, docs/model.md "Member loads") against free bodies
//! written here from the joint positions of the contract, not from the crate's formulas: each
//! link's equilibrium closing over the whole stroke, the full planar equilibrium of the four
//! links solved as a linear system (nalgebra's SVD), the capacity, and the nominal numbers at
//! beta = 120 deg.

use landing_gear_model::{
    ForceLaw, Gear, MemberCache, MemberLoads, Members, Params, StrokeGear, StrokeOutputs,
    StrokeParams,
};
use nalgebra::{DMatrix, DVector, Vector2};

type V = Vector2<f64>;

/// The joints A, B, C, D, E, F at alpha: C at the origin, e = (cos, sin), D = -(a/2) e,
/// E = (a/2) e, B = b (cos, -sin), A = B + D, F = B - a e.
struct Joints {
    a: V,
    b: V,
    c: V,
    d: V,
    e: V,
    f: V,
}

fn joints(a: f64, b: f64, alpha: f64) -> Joints {
    let e = V::new(alpha.cos(), alpha.sin());
    let c = V::zeros();
    let d = c - e * (a / 2.0);
    let pb = V::new(b * alpha.cos(), -b * alpha.sin());
    Joints {
        a: pb + d,
        b: pb,
        c,
        d,
        e: c + e * (a / 2.0),
        f: pb - e * a,
    }
}

fn cross(p: V, q: V) -> f64 {
    p.x * q.y - p.y * q.x
}

/// The unit vector from p to q (zero where they coincide: no force acts along it then).
fn unit(p: V, q: V) -> V {
    let d = q - p;
    let n = d.norm();
    if n == 0.0 {
        V::zeros()
    } else {
        d / n
    }
}

/// The forces on the three-force links from the loads: (DE at D, C, E; BF at B, A, F).
/// BC and AD act along their axes with their axial forces (tension pulls the pins together),
/// the spring along DB with T, the load W along EF, pressing E towards F.
fn link_forces(j: &Joints, m: &MemberLoads) -> ([V; 3], [V; 3]) {
    let spring = unit(j.d, j.b) * m.tension;
    let u = unit(j.f, j.e);
    let de = [
        unit(j.d, j.a) * m.axial_force_ad + spring,
        unit(j.c, j.b) * m.axial_force_bc,
        -u * m.pin_load,
    ];
    let bf = [
        unit(j.b, j.c) * m.axial_force_bc - spring,
        unit(j.a, j.d) * m.axial_force_ad,
        u * m.pin_load,
    ];
    (de, bf)
}

/// Largest relative residual of every link's equilibrium and of the pin forces and moments
/// the loads claim, on the scale of the largest force (moments: times a).
fn closing(a: f64, b: f64, alpha: f64, m: &MemberLoads) -> f64 {
    let j = joints(a, b, alpha);
    let ([fd, fc, fe], [fb, fa, ff]) = link_forces(&j, m);
    let force_scale = [m.tension, m.pin_load, m.axial_force_bc, m.axial_force_ad]
        .iter()
        .fold(0.0_f64, |s, x| s.max(x.abs()));
    if force_scale == 0.0 {
        return m.to_array().iter().fold(0.0_f64, |s, x| s.max(x.abs()));
    }
    let moment_scale = force_scale * a;
    let forces = [
        (fd + fc + fe).norm(),
        (fb + fa + ff).norm(),
        fd.norm() - m.pin_force_d,
        fb.norm() - m.pin_force_b,
        fc.norm() - m.pin_force_c,
        fa.norm() - m.pin_force_a,
    ];
    let moments = [
        // DE about C and BF about A.
        cross(j.d - j.c, fd) + cross(j.e - j.c, fe),
        cross(j.b - j.a, fb) + cross(j.f - j.a, ff),
        // The bending moments: the load's moment about the middle pin, clockwise positive,
        // equal to that of the other end's force, counter-clockwise.
        -cross(j.e - j.c, fe) - m.bending_moment_de,
        cross(j.d - j.c, fd) - m.bending_moment_de,
        -cross(j.f - j.a, ff) - m.bending_moment_bf,
        cross(j.b - j.a, fb) - m.bending_moment_bf,
    ];
    let f = forces.iter().fold(0.0_f64, |s, x| s.max(x.abs())) / force_scale;
    let mo = moments.iter().fold(0.0_f64, |s, x| s.max(x.abs())) / moment_scale;
    f.max(mo)
}

fn stroke_gear(a: f64, b: f64, l0: f64, law: ForceLaw, c_d: f64) -> StrokeGear {
    StrokeGear::new(StrokeParams {
        a,
        b,
        l0,
        c_d,
        law,
        ..StrokeParams::NOMINAL
    })
    .expect("valid parameters")
}

/// Gears of several shapes (b = 1.5a and not, one without an interior peak) under both laws.
fn stroke_gears() -> Vec<StrokeGear> {
    let mut out = Vec::new();
    for law in [ForceLaw::Exact, ForceLaw::Paper] {
        for (a, b, l0) in [
            (0.2, 0.3, 0.24),
            (0.2, 0.4, 0.35),
            (0.1, 0.25, 0.21),
            (0.3, 0.2, 0.25),
            (0.2, 0.5, 0.5),
        ] {
            out.push(stroke_gear(a, b, l0, law, 2000.0));
        }
    }
    out
}

#[test]
fn every_link_is_in_equilibrium_over_the_whole_stroke() {
    let mut worst = 0.0_f64;
    for g in stroke_gears() {
        let (a, b) = (g.params().a, g.params().b);
        let n = 400;
        for i in 1..=n {
            let x = g.travel() * f64::from(i) / f64::from(n);
            for rate in [0.0, 0.4, -1.5] {
                let o = g.evaluate(x, rate);
                let m = g.member_loads(x, &o);
                assert_eq!(m.tension, o.spring_force + o.damper_force);
                let r = closing(a, b, o.alpha, &m);
                assert!(
                    r <= 1e-9,
                    "a = {a}, b = {b}, x = {x}, rate = {rate}: {r:e}, {m:?}"
                );
                worst = worst.max(r);
            }
        }
    }
    eprintln!("worst closing residual over the stroke: {worst:e}");
    assert!(worst > 0.0, "the residuals were computed");
}

#[test]
fn every_link_is_in_equilibrium_on_the_load_driven_branch() {
    for law in [ForceLaw::Exact, ForceLaw::Paper] {
        for (a, b, l0) in [(0.2, 0.3, 0.24), (0.2, 0.4, 0.35), (0.1, 0.25, 0.21)] {
            let g = Gear::new(Params {
                a,
                b,
                l0,
                k_s: 1e5,
                law,
            })
            .unwrap();
            let members = Members::new(a, b);
            let n = 200;
            for i in 0..=n {
                let w = g.full_extension_load()
                    + (g.capacity() - g.full_extension_load()) * f64::from(i) / f64::from(n);
                let s = g.solve(w, None).unwrap().state;
                let m = members.at(s.alpha, s.spring_force);
                assert!(
                    closing(a, b, s.alpha, &m) <= 1e-9,
                    "{law:?} {a} {b} W = {w}"
                );
                if law == ForceLaw::Exact {
                    // The exact law's W is the load the free body carries.
                    let scale = g.capacity().max(w.abs());
                    assert!(
                        (m.pin_load - w).abs() <= 1e-9 * scale,
                        "{a} {b}: {} vs {w}",
                        m.pin_load
                    );
                }
            }
        }
    }
}

#[test]
fn the_eq8_law_balances_twice_its_force_for_b_one_and_a_half_a() {
    // Eq. 8 resolves the spring along DE as if DE were a two-force member: the load that
    // actually balances its spring is the exact law's, twice the paper's for b = 1.5a.
    let g = stroke_gear(0.2, 0.3, 0.24, ForceLaw::Paper, 0.0);
    for x in [0.01, 0.05, 0.1, 0.2] {
        let o = g.evaluate(x, 0.0);
        let m = g.member_loads(x, &o);
        assert!(
            (m.pin_load / o.force - 2.0).abs() <= 1e-12,
            "{x}: {m:?} {o:?}"
        );
    }
    let exact = stroke_gear(0.2, 0.3, 0.24, ForceLaw::Exact, 0.0);
    for x in [0.01, 0.1, 0.3, 0.5] {
        let o = exact.evaluate(x, 0.0);
        let m = exact.member_loads(x, &o);
        assert!((m.pin_load / o.force - 1.0).abs() <= 1e-12, "{x}");
    }
}

/// The planar equilibrium of the four links as a linear system, an oracle that shares nothing
/// with `Members`: unknowns the pin forces on BC (at C and B) and on AD (at D and A), 2 each,
/// and the load W; equations the forces and moment of each of BC, AD, DE, BF (12, of rank 9:
/// the whole linkage's balance is the sum). The spring's T is given.
struct Oracle {
    /// On BC from DE at C, from BF at B; on AD from DE at D, from BF at A.
    bc_c: V,
    bc_b: V,
    ad_d: V,
    ad_a: V,
    w: f64,
    residual: f64,
    j: Joints,
    spring: V,
    u: V,
}

fn oracle(a: f64, b: f64, alpha: f64, tension: f64) -> Oracle {
    let j = joints(a, b, alpha);
    let spring = unit(j.d, j.b) * tension;
    let u = unit(j.f, j.e);
    let mut m = DMatrix::<f64>::zeros(12, 9);
    let mut rhs = DVector::<f64>::zeros(12);
    // Columns: 0-1 bc_c, 2-3 bc_b, 4-5 ad_d, 6-7 ad_a, 8 W.
    let force = |m: &mut DMatrix<f64>, row: usize, col: usize, sign: f64| {
        m[(row, col)] += sign;
        m[(row + 1, col + 1)] += sign;
    };
    let moment = |m: &mut DMatrix<f64>, row: usize, col: usize, arm: V, sign: f64| {
        // arm x (fx, fy) = arm.x fy - arm.y fx
        m[(row, col)] += -arm.y * sign;
        m[(row, col + 1)] += arm.x * sign;
    };
    // BC: bc_c + bc_b = 0, moment about C.
    force(&mut m, 0, 0, 1.0);
    force(&mut m, 0, 2, 1.0);
    moment(&mut m, 2, 2, j.b - j.c, 1.0);
    // AD: ad_d + ad_a = 0, moment about D.
    force(&mut m, 3, 4, 1.0);
    force(&mut m, 3, 6, 1.0);
    moment(&mut m, 5, 6, j.a - j.d, 1.0);
    // DE: -bc_c (at C) - ad_d (at D) + spring (at D) - W u (at E) = 0, moment about C.
    force(&mut m, 6, 0, -1.0);
    force(&mut m, 6, 4, -1.0);
    m[(6, 8)] = -u.x;
    m[(7, 8)] = -u.y;
    rhs[6] = -spring.x;
    rhs[7] = -spring.y;
    moment(&mut m, 8, 4, j.d - j.c, -1.0);
    m[(8, 8)] = -cross(j.e - j.c, u);
    rhs[8] = -cross(j.d - j.c, spring);
    // BF: -bc_b (at B) - ad_a (at A) - spring (at B) + W u (at F) = 0, moment about B.
    force(&mut m, 9, 2, -1.0);
    force(&mut m, 9, 6, -1.0);
    m[(9, 8)] = u.x;
    m[(10, 8)] = u.y;
    rhs[9] = spring.x;
    rhs[10] = spring.y;
    moment(&mut m, 11, 6, j.a - j.b, -1.0);
    m[(11, 8)] = cross(j.f - j.b, u);
    let svd = m.clone().svd(true, true);
    let x = svd.solve(&rhs, 1e-12).expect("SVD solve");
    let residual = (&m * &x - &rhs).norm() / tension.abs();
    let v = |i: usize| V::new(x[i], x[i + 1]);
    Oracle {
        bc_c: v(0),
        bc_b: v(2),
        ad_d: v(4),
        ad_a: v(6),
        w: x[8],
        residual,
        spring,
        u,
        j,
    }
}

impl Oracle {
    /// The eight loads in the FMUs' order, and W, from the solved pin forces.
    fn loads(&self) -> ([f64; 8], f64) {
        let j = &self.j;
        // A link in tension is pulled outwards at its ends: the force on BC at B points away
        // from C.
        let n_bc = self.bc_b.dot(&unit(j.c, j.b));
        let n_ad = self.ad_a.dot(&unit(j.d, j.a));
        let pin_d = -self.ad_d + self.spring;
        let pin_b = -self.bc_b - self.spring;
        let m_de = -cross(j.e - j.c, -self.u * self.w);
        let m_bf = -cross(j.f - j.a, self.u * self.w);
        (
            [
                n_bc,
                n_ad,
                self.ad_a.norm(),
                pin_b.norm(),
                self.bc_c.norm(),
                pin_d.norm(),
                m_de,
                m_bf,
            ],
            self.w,
        )
    }
}

#[test]
fn the_loads_are_the_planar_equilibrium_of_the_links() {
    for (a, b) in [(0.2, 0.3), (0.2, 0.4), (0.1, 0.25), (0.3, 0.2)] {
        let members = Members::new(a, b);
        for deg in [8.0_f64, 25.0, 38.34, 50.0, 60.0, 75.0, 85.0] {
            let alpha = deg.to_radians();
            for tension in [2457.5, -800.0, 16000.0] {
                let o = oracle(a, b, alpha, tension);
                assert!(o.residual <= 1e-9, "{a} {b} {deg}: {}", o.residual);
                let (expected, w) = o.loads();
                let m = members.at(alpha, tension);
                let scale = tension.abs() * (1.0 + b / a);
                assert!((m.pin_load - w).abs() <= 1e-9 * scale, "{a} {b} {deg}: W");
                for (k, (mine, theirs)) in m.to_array().iter().zip(expected).enumerate() {
                    let tol = if k >= 6 {
                        1e-9 * scale * a
                    } else {
                        1e-9 * scale
                    };
                    assert!(
                        (mine - theirs).abs() <= tol,
                        "{a} {b} {deg} deg, T = {tension}: load {k}: {mine} vs {theirs}"
                    );
                }
            }
        }
    }
}

/// The nominal gear's configuration at alpha with the spring's T, from the closed forms of
/// the contract: L^2 = a^2/4 + b^2 + a b cos 2 alpha.
fn nominal_tension(alpha: f64) -> f64 {
    let (a, b, l0, k_s) = (0.2_f64, 0.3_f64, 0.24_f64, 1e5);
    let l = (a * a / 4.0 + b * b + a * b * (2.0 * alpha).cos()).sqrt();
    k_s * (l - l0)
}

#[test]
fn the_nominal_numbers_at_beta_120_deg() {
    // physics.md: W = 1608.82 N, T = 2457.51 N, BC = AD = -1857.71 N, pin B = pin D =
    // 928.85 N, M = 80.44 N m, to the printed rounding.
    let alpha = 60.0_f64.to_radians();
    let t = nominal_tension(alpha);
    assert!((t - 2457.51).abs() <= 0.005, "{t}");
    let m = Members::new(0.2, 0.3).at(alpha, t);
    let gear = Gear::new(Params::NOMINAL).unwrap();
    assert!((gear.load_at(alpha) - 1608.82).abs() <= 0.005);
    assert!((m.pin_load - 1608.82).abs() <= 0.005, "{m:?}");
    for n in [m.axial_force_bc, m.axial_force_ad] {
        assert!((n + 1857.71).abs() <= 0.005, "{m:?}");
    }
    for p in [m.pin_force_b, m.pin_force_d] {
        assert!((p - 928.85).abs() <= 0.005, "{m:?}");
    }
    // Pins A and C carry the two-force links' compression.
    for p in [m.pin_force_a, m.pin_force_c] {
        assert!((p - 1857.71).abs() <= 0.005, "{m:?}");
    }
    for moment in [m.bending_moment_de, m.bending_moment_bf] {
        assert!((moment - 80.44).abs() <= 0.005, "{m:?}");
        // (a/2) W cos(alpha)
        assert!((moment - 0.1 * m.pin_load * 0.5).abs() <= 1e-9 * moment);
    }
    let (oracle_loads, w) = oracle(0.2, 0.3, alpha, t).loads();
    assert!((w - 1608.82).abs() <= 0.005);
    assert!((oracle_loads[3] - 928.85).abs() <= 0.005);
}

#[test]
fn at_the_capacity_the_spring_carries_about_2_7_times_the_load() {
    let gear = Gear::new(Params::NOMINAL).unwrap();
    let s = gear.at_capacity();
    let m = Members::new(0.2, 0.3).at(s.alpha, s.spring_force);
    assert!((m.pin_load / gear.capacity() - 1.0).abs() <= 1e-12);
    // T / W = 3 L / h at the peak, beta = 141.659 deg; physics.md: "2.7 times".
    let alpha = s.alpha;
    let l = (0.01 + 0.09 + 0.06 * (2.0 * alpha).cos()).sqrt();
    let h = 0.6 * alpha.sin();
    let ratio = m.tension / m.pin_load;
    assert!((ratio - 3.0 * l / h).abs() <= 1e-12 * ratio);
    assert!((ratio - 2.72).abs() <= 0.005, "{ratio}");
    assert!((m.tension - nominal_tension(alpha)).abs() <= 1e-9 * m.tension);
    let (expected, w) = oracle(0.2, 0.3, alpha, m.tension).loads();
    assert!((w - gear.capacity()).abs() <= 1e-9 * w);
    for (mine, theirs) in m.to_array().iter().zip(expected) {
        assert!(
            (mine - theirs).abs() <= 1e-9 * m.tension,
            "{mine} vs {theirs}"
        );
    }
    // Pins A and C carry 2b T/(3L): 1.61 times the ground load at the peak.
    assert!((m.pin_force_c / gear.capacity() - 1.612).abs() <= 0.001);
}

#[test]
fn in_the_certification_drops_the_spring_carries_1_76_to_2_08_times_the_load() {
    // Undamped 40 kg drops on the single-mass rig (energy balance): the limit drop (2.165 m/s,
    // lift 0.667), the reserve drop (1.2 v0, lift 1), the ground-load drop (2.25 h: 1.5 v0).
    let g = stroke_gear(0.2, 0.3, 0.24, ForceLaw::Exact, 0.0);
    let v0 = (2.0_f64 * 9.81 * 0.239).sqrt();
    for (v, lift, ratio) in [
        (v0, 0.667, 1.763),
        (1.2 * v0, 1.0, 1.849),
        (1.5 * v0, 0.667, 2.076),
    ] {
        let x = g.max_stroke(40.0, v, 9.81, lift, 0.0);
        let o = g.evaluate(x, 0.0);
        let m = g.member_loads(x, &o);
        assert!(
            (m.tension / o.force - ratio).abs() <= 0.0015,
            "{v}: {}",
            m.tension / o.force
        );
    }
}

#[test]
fn the_partials_are_the_slopes() {
    for (a, b) in [(0.2, 0.3), (0.2, 0.4), (0.3, 0.2)] {
        let members = Members::new(a, b);
        for alpha in [0.2, 0.7, 1.1, 1.45] {
            for t in [1500.0, -700.0] {
                let (per_t, per_alpha) = members.partials(alpha, t);
                let d = 1e-6;
                let at = |alpha: f64, t: f64| members.at(alpha, t).to_array();
                let (hi, lo) = (at(alpha + d, t), at(alpha - d, t));
                let (thi, tlo) = (at(alpha, t + 1.0), at(alpha, t - 1.0));
                for k in 0..8 {
                    let fd = (hi[k] - lo[k]) / (2.0 * d);
                    let mine = per_alpha.to_array()[k];
                    assert!(
                        (fd - mine).abs() <= 1e-6 * (1.0 + fd.abs()),
                        "{a} {b} {alpha} {t}: d/dalpha of {k}: {mine} vs {fd}"
                    );
                    let fd = (thi[k] - tlo[k]) / 2.0;
                    let mine = per_t.to_array()[k];
                    assert!((fd - mine).abs() <= 1e-9 * (1.0 + fd.abs()), "d/dT {k}");
                }
            }
        }
    }
}

#[test]
fn the_stop_and_the_air() {
    let g = stroke_gear(0.2, 0.3, 0.24, ForceLaw::Exact, 1000.0);
    // Off the ground: nothing is loaded.
    let o = g.evaluate(-0.01, -1.0);
    assert_eq!(g.member_loads(-0.01, &o).to_array(), [0.0; 8]);
    // On the bottoming stop: the frozen spring's tension in the flat links (the stop acts
    // between E and F); BC and AD carry -2b T/(3L) with L = b + a/2.
    let x = g.travel() + 0.002;
    let o: StrokeOutputs = g.evaluate(x, 0.5);
    let m = g.member_loads(x, &o);
    let t = 1e5 * (0.4 - 0.24);
    assert!((m.tension - t).abs() <= 1e-9 * t);
    assert!((m.axial_force_bc + 2.0 * 0.3 * t / (3.0 * 0.4)).abs() <= 1e-9 * t);
    assert_eq!(m.bending_moment_de, 0.0);
    assert!(
        m.pin_load.abs() <= 1e-9 * t,
        "no vertical load on the flat links"
    );
    // The strut's top-out stop is the solid coil: its pull k_stop x acts along DB.
    let strut = g.with_strut_only(true);
    let x = -1e-4;
    let o = strut.evaluate(x, 0.0);
    let m = strut.member_loads(x, &o);
    assert!(
        (m.pin_load - o.force).abs() <= 1e-9 * o.force.abs(),
        "{m:?} {o:?}"
    );
    assert!(m.tension < 0.0 && m.axial_force_bc > 0.0, "{m:?}");
    assert!(closing(0.2, 0.3, o.alpha, &m) <= 1e-9);
}

#[test]
fn the_cache_gives_the_free_body_of_what_it_is_asked() {
    let cache = MemberCache::default();
    let (nominal, wide) = (Members::new(0.2, 0.3), Members::new(0.2, 0.4));
    for (members, alpha, t) in [
        (nominal, 1.0, 2000.0),
        (nominal, 1.0, 2000.0),
        (nominal, 1.0, 2500.0),
        (nominal, 0.9, 2500.0),
        (wide, 0.9, 2500.0),
        (nominal, 1.0, 2000.0),
    ] {
        let expected = members.at(alpha, t).to_array();
        for (i, value) in expected.iter().enumerate() {
            assert_eq!(
                cache.load(members, alpha, t, i),
                *value,
                "{members:?} {alpha} {t} {i}"
            );
        }
    }
}
