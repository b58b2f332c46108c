//! The identities of docs/model.md, checked numerically through the public API.
//! Expected values come from joint positions, finite differences or the paper, never from the
//! formulas the crate itself uses.

use std::f64::consts::{FRAC_PI_2, PI};

use landing_gear_model::{ForceLaw, Gear, Params};
use nalgebra::Point2;

fn gear(a: f64, b: f64, l0: f64, law: ForceLaw) -> Gear {
    Gear::new(Params {
        a,
        b,
        l0,
        k_s: 1e5,
        law,
    })
    .expect("valid parameters")
}

fn nominal(law: ForceLaw) -> Gear {
    Gear::new(Params {
        law,
        ..Params::NOMINAL
    })
    .unwrap()
}

fn close(x: f64, y: f64, tol: f64) -> bool {
    (x - y).abs() <= tol
}

fn dist(p: Point2<f64>, q: Point2<f64>) -> f64 {
    (p - q).norm()
}

/// A few geometries of different shape, all valid for both laws.
fn shapes() -> Vec<(f64, f64, f64)> {
    vec![
        (0.2, 0.3, 0.24),
        (0.1, 0.25, 0.21),
        (0.3, 0.2, 0.25),
        (0.2, 0.5, 0.5),
    ]
}

fn degrees(x: f64) -> f64 {
    x * 180.0 / PI
}

#[test]
fn joints_form_the_parallelogram() {
    for (a, b, l0) in shapes() {
        let g = gear(a, b, l0, ForceLaw::Exact);
        for alpha in [0.2, 0.6, 1.0, 1.4, FRAC_PI_2] {
            let k = g.kinematics(alpha);
            let j = k.joints;
            let tol = 1e-14;
            assert!(close(dist(j.d, j.b), k.spring_length, tol));
            assert!(close(dist(j.a, j.d), b, tol));
            assert!(close(dist(j.c, j.b), b, tol));
            assert!(close(dist(j.c, j.d), a / 2.0, tol));
            assert!(close(dist(j.c, j.e), a / 2.0, tol));
            assert!(close(dist(j.a, j.b), a / 2.0, tol));
            assert!(close(dist(j.b, j.f), a, tol));
            assert!(close(
                dist(j.a, Point2::from((j.b.coords + j.f.coords) / 2.0)),
                0.0,
                tol
            ));
            // DE and BF parallel at alpha; BC at beta.
            let de = j.e - j.d;
            let bf = j.b - j.f;
            assert!(close(de.y.atan2(de.x), alpha, 1e-14));
            assert!(close(bf.y.atan2(bf.x), alpha, 1e-14));
            let cb = j.c - j.b;
            assert!(close(cb.y.atan2(cb.x), k.beta, 1e-14));
            assert!(close(k.alpha + k.beta, PI, 1e-15));
        }
    }
}

#[test]
fn closed_forms_match_joint_positions() {
    for (a, b, l0) in shapes() {
        for law in [ForceLaw::Exact, ForceLaw::Paper] {
            let g = gear(a, b, l0, law);
            for alpha in [0.15, 0.5, 0.9, 1.3, 1.55] {
                let k = g.kinematics(alpha);
                let j = k.joints;
                let (s, c) = alpha.sin_cos();
                // eq. 2 with the typo fixed
                let l2 = a * a / 4.0 + b * b + a * b * (2.0 * alpha).cos();
                assert!(close(k.spring_length, l2.sqrt(), 1e-14));
                assert!(close(k.xx, a * c, 1e-15));
                // eq. 6 and the horizontal offset
                let ef = j.e - j.f;
                assert!(close(ef.y, (1.5 * a + b) * s, 1e-14));
                assert!(close(ef.x, (1.5 * a - b) * c, 1e-14));
                assert!(close(k.x_m, ef.y, 1e-14));
                assert!(close(k.pin_distance, ef.norm(), 1e-14));
                let expected_height = match law {
                    ForceLaw::Exact => ef.norm(),
                    ForceLaw::Paper => ef.y,
                };
                assert!(close(k.height, expected_height, 1e-14));
                // eq. 5: theta3 is the spring's inclination, tan identity
                let tan = (b - a / 2.0) / (b + a / 2.0) * alpha.tan();
                assert!(close(k.theta3.tan(), tan, 1e-11 * tan.max(1.0)), "{alpha}");
                let bd = j.d - j.b;
                assert!(close(k.theta3, bd.y.atan2(-bd.x), 1e-12));
                assert!(close(k.theta3 + k.theta4, alpha, 1e-15));
            }
        }
    }
}

#[test]
fn pins_stay_aligned_for_the_papers_proportions() {
    // b = 1.5 a: E above F, X_m = h.
    for s in [0.5, 1.0, 1.5] {
        let g = gear(0.2 * s, 0.3 * s, 0.24 * s, ForceLaw::Exact);
        for alpha in [0.3, 0.8, 1.2, FRAC_PI_2] {
            let k = g.kinematics(alpha);
            assert!(close(k.x_m, k.pin_distance, 1e-15));
            let ef = k.joints.e - k.joints.f;
            assert!(close(ef.x, 0.0, 1e-15));
        }
    }
}

/// W from its definition `T dL/d(-h)`, with lengths measured between joints.
fn virtual_work_load(g: &Gear, alpha: f64) -> f64 {
    let p = g.params();
    let d = 1e-6;
    let length = |x: f64| {
        let j = g.kinematics(x).joints;
        dist(j.d, j.b)
    };
    let pins = |x: f64| {
        let j = g.kinematics(x).joints;
        dist(j.e, j.f)
    };
    let dl_dminus_h =
        (length(alpha + d) - length(alpha - d)) / -(pins(alpha + d) - pins(alpha - d));
    p.k_s * (length(alpha) - p.l0) * dl_dminus_h
}

#[test]
fn exact_law_is_virtual_work() {
    for (a, b, l0) in shapes() {
        let g = gear(a, b, l0, ForceLaw::Exact);
        let scale = g.capacity();
        let mut alpha = g.alpha_peak();
        while alpha < 1.5 {
            let fd = virtual_work_load(&g, alpha);
            assert!(close(g.load_at(alpha), fd, 1e-7 * scale), "{alpha}");
            alpha += 0.05;
        }
    }
}

#[test]
fn paper_law_is_eq_8() {
    // eq. 8's bracket, with the angles of the paper, times k_s (L - L0).
    for (a, b, l0) in shapes() {
        let g = gear(a, b, l0, ForceLaw::Paper);
        for alpha in [0.4, 0.8, 1.2, 1.5] {
            let k = g.kinematics(alpha);
            let beta = PI - alpha;
            let t3 = k.theta3;
            let bracket =
                (PI + t3 - beta).sin() * alpha.sin() / (beta - alpha - FRAC_PI_2).cos() - t3.sin();
            let expected = 1e5 * (k.spring_length - l0) * bracket;
            assert!(
                close(g.load_at(alpha), expected, 1e-9 * g.capacity()),
                "{alpha}"
            );
        }
    }
}

/// dW/dx by central differences, x = height0 - height.
fn fd_stiffness(g: &Gear, alpha: f64) -> f64 {
    let d = 1e-6;
    let x = |a: f64| g.height_unloaded() - g.kinematics(a).height;
    (g.load_at(alpha + d) - g.load_at(alpha - d)) / (x(alpha + d) - x(alpha - d))
}

#[test]
fn stiffness_is_the_slope_of_load_against_deflection() {
    for (a, b, l0) in shapes() {
        for law in [ForceLaw::Exact, ForceLaw::Paper] {
            let g = gear(a, b, l0, law);
            let scale = g.stiffness_at(g.alpha_unloaded()).abs();
            let mut alpha = g.alpha_peak() * 0.8;
            while alpha < 1.5 {
                let fd = fd_stiffness(&g, alpha);
                assert!(
                    close(g.stiffness_at(alpha), fd, 1e-6 * scale),
                    "{law:?} {alpha}"
                );
                alpha += 0.04;
            }
            // Sign of k_t: stable branch positive, beyond the peak negative.
            assert!(g.stiffness_at(g.alpha_peak() * 0.9) < 0.0);
            assert!(g.stiffness_at(FRAC_PI_2) > 0.0);
            assert!(g.stiffness_at(g.alpha_peak()).abs() <= 1e-9 * scale);
        }
    }
}

#[test]
fn stiffness_at_90_degrees_is_finite_and_continuous() {
    // The exact law's k_t has sin 2 alpha cancelled; compare with the limit from just below.
    for (a, b, l0) in shapes() {
        let g = gear(a, b, l0, ForceLaw::Exact);
        let at = g.stiffness_at(FRAC_PI_2);
        let near = g.stiffness_at(FRAC_PI_2 - 1e-5);
        assert!(at.is_finite() && close(at, near, 1e-6 * at));
    }
}

#[test]
fn unloaded_stiffness_is_spring_times_levers() {
    for (a, b, l0) in shapes() {
        for law in [ForceLaw::Exact, ForceLaw::Paper] {
            let g = gear(a, b, l0, law);
            let alpha = g.alpha_unloaded();
            let d = 1e-6;
            let len = |x: f64| g.kinematics(x).spring_length;
            let hgt = |x: f64| g.kinematics(x).height;
            let dl_dx = (len(alpha + d) - len(alpha - d)) / -(hgt(alpha + d) - hgt(alpha - d));
            // Energy-consistent only for the exact law; the paper's lever is a sin(alpha) / (2 L).
            let lever = match law {
                ForceLaw::Exact => dl_dx,
                ForceLaw::Paper => a * alpha.sin() / (2.0 * l0),
            };
            let expected = 1e5 * dl_dx * lever;
            let u = g.unloaded();
            assert!(
                close(u.stiffness, expected, 1e-7 * expected),
                "{law:?} {a} {b} {} {expected}",
                u.stiffness
            );
            assert!(close(u.spring_length, l0, 1e-15));
            assert!(u.load.abs() <= 1e-10 * g.capacity());
            assert_eq!(u.deflection, 0.0);
        }
    }
}

#[test]
fn paper_law_is_half_the_exact_law_for_b_one_and_a_half_a() {
    for s in [0.5, 1.0, 1.25] {
        let (a, b, l0) = (0.2 * s, 0.3 * s, 0.24 * s);
        let exact = gear(a, b, l0, ForceLaw::Exact);
        let paper = gear(a, b, l0, ForceLaw::Paper);
        for alpha in [0.5, 0.7, 1.0, 1.3, FRAC_PI_2] {
            let (we, wp) = (exact.load_at(alpha), paper.load_at(alpha));
            assert!(close(wp, 0.5 * we, 1e-12 * exact.capacity()));
            let (ke, kp) = (exact.stiffness_at(alpha), paper.stiffness_at(alpha));
            assert!(close(kp, 0.5 * ke, 1e-9 * ke.abs().max(1.0)));
        }
        assert!(close(
            paper.capacity(),
            0.5 * exact.capacity(),
            1e-12 * exact.capacity()
        ));
    }
}

#[test]
fn headline_angles_of_the_nominal_gear() {
    for law in [ForceLaw::Exact, ForceLaw::Paper] {
        let g = nominal(law);
        let beta0 = 180.0 - degrees(g.alpha_unloaded());
        let beta_peak = 180.0 - degrees(g.alpha_peak());
        assert!(close(beta0, 112.52, 0.01), "{beta0}");
        assert!(close(beta_peak, 141.66, 0.01), "{beta_peak}");
    }
    // Both laws share the angles exactly.
    let (e, p) = (nominal(ForceLaw::Exact), nominal(ForceLaw::Paper));
    assert_eq!(e.alpha_unloaded(), p.alpha_unloaded());
    assert!(close(e.alpha_peak(), p.alpha_peak(), 1e-14));
}

#[test]
fn unloaded_angle_stretches_nothing() {
    // alpha0 from the spring length alone: L(alpha0) = L0 measured between joints D and B.
    for (a, b, l0) in shapes() {
        let g = gear(a, b, l0, ForceLaw::Exact);
        let j = g.kinematics(g.alpha_unloaded()).joints;
        assert!(close(dist(j.d, j.b), l0, 1e-15));
    }
}

#[test]
fn peak_is_the_maximum_load() {
    for (a, b, l0) in shapes() {
        for law in [ForceLaw::Exact, ForceLaw::Paper] {
            let g = gear(a, b, l0, law);
            let cap = g.capacity();
            assert!(cap > 0.0);
            assert_eq!(cap, g.load_at(g.alpha_peak()));
            // Scan: nothing on (0, pi/2] carries more.
            let n = 2000;
            for i in 1..=n {
                let alpha = FRAC_PI_2 * i as f64 / n as f64;
                assert!(g.load_at(alpha) <= cap * (1.0 + 1e-15));
            }
            // Full extension pulls: L(90 deg) = b - a/2 <= L0.
            let fe = g.full_extension_load();
            assert!(fe <= 0.0);
            assert!(close(fe, g.load_at(FRAC_PI_2), 0.0));
            let spring = 1e5 * (b - a / 2.0 - l0);
            let expected = match law {
                ForceLaw::Exact => spring * (1.5 * a + b) / (3.0 * (b - a / 2.0)),
                ForceLaw::Paper => spring * a / (2.0 * (b - a / 2.0)),
            };
            assert!(close(fe, expected, 1e-12 * cap));
        }
    }
}

#[test]
fn table_4_of_the_paper() {
    let x_max = [0.26, 0.39, 0.52, 0.65, 0.78];
    let stroke = [0.157, 0.236, 0.314, 0.393, 0.472];
    let scales = [0.5, 0.75, 1.0, 1.25, 1.5];
    let at_beta = |g: &Gear, beta_deg: f64| g.kinematics(PI - beta_deg.to_radians()).x_m;
    for i in 0..5 {
        let s = scales[i];
        let g = gear(0.2 * s, 0.3 * s, 0.24 * s, ForceLaw::Paper);
        let top = at_beta(&g, 120.0);
        let ours = top - at_beta(&g, 160.0);
        // Printed to 2 and 3 significant digits.
        assert!(close(top, x_max[i], 0.005), "model {}: {top}", i + 1);
        assert!(close(ours, stroke[i], 0.5e-3), "model {}: {ours}", i + 1);
        let independent = 0.6 * s * (60.0_f64.to_radians().sin() - 20.0_f64.to_radians().sin());
        assert!(close(ours, independent, 1e-14));
        assert!(close(ours, 0.31440 * s, 0.5e-5 * s));
    }
}

#[test]
fn scaled_models_share_stiffness_and_scale_loads() {
    for law in [ForceLaw::Exact, ForceLaw::Paper] {
        let base = gear(0.2, 0.3, 0.24, law);
        for s in [0.5, 0.75, 1.25, 1.5] {
            let g = gear(0.2 * s, 0.3 * s, 0.24 * s, law);
            assert!(close(g.alpha_unloaded(), base.alpha_unloaded(), 1e-14));
            assert!(close(g.alpha_peak(), base.alpha_peak(), 1e-13));
            assert!(close(
                g.capacity(),
                s * base.capacity(),
                1e-12 * g.capacity()
            ));
            for alpha in [0.7, 1.0, 1.3, FRAC_PI_2] {
                let (k, k1) = (g.stiffness_at(alpha), base.stiffness_at(alpha));
                assert!(close(k, k1, 1e-10 * k1.abs()), "{s} {alpha}");
                assert!(close(
                    g.load_at(alpha),
                    s * base.load_at(alpha),
                    1e-10 * g.capacity()
                ));
            }
        }
    }
}

#[test]
fn everything_is_linear_in_the_spring_constant() {
    for law in [ForceLaw::Exact, ForceLaw::Paper] {
        let g = nominal(law);
        for factor in [0.6, 1.0, 1.4, 37.0] {
            let k_s = 1e5 * factor;
            let h = g.with_spring_constant(k_s).unwrap();
            let fresh = Gear::new(Params { k_s, ..*g.params() }).unwrap();
            assert_eq!(h, fresh);
            assert_eq!(h.params().k_s, k_s);
            assert_eq!(h.alpha_peak(), g.alpha_peak());
            assert!(close(
                h.capacity(),
                factor * g.capacity(),
                1e-12 * h.capacity()
            ));
            let fe = g.full_extension_load();
            assert!(close(
                h.full_extension_load(),
                factor * fe,
                1e-12 * h.capacity()
            ));
            for alpha in [0.7, 1.1, 1.5] {
                let k = g.stiffness_at(alpha);
                assert!(close(
                    h.stiffness_at(alpha),
                    factor * k,
                    1e-12 * (factor * k).abs()
                ));
                // Independent check: k_t by finite differences of the rescaled load.
                let fd = fd_stiffness(&h, alpha);
                assert!(close(h.stiffness_at(alpha), fd, 1e-6 * fd.abs()));
            }
        }
        assert!(g.with_spring_constant(-1.0).is_err());
        assert!(g.with_spring_constant(f64::NAN).is_err());
        assert!(g.with_spring_constant(f64::INFINITY).is_err());
    }
}

#[test]
fn state_matches_its_parts() {
    for law in [ForceLaw::Exact, ForceLaw::Paper] {
        let g = nominal(law);
        for alpha in [g.alpha_peak(), 0.9, g.alpha_unloaded(), 1.4, FRAC_PI_2] {
            let st = g.state_at(alpha);
            let k = g.kinematics(alpha);
            assert_eq!(st.alpha, alpha);
            assert!(close(st.beta, PI - alpha, 0.0));
            assert!(close(st.theta3, k.theta3, 1e-15) && close(st.theta4, k.theta4, 1e-15));
            assert!(close(st.spring_length, k.spring_length, 1e-15));
            assert!(close(st.spring_force, 1e5 * (k.spring_length - 0.24), 1e-9));
            assert!(close(st.height, k.height, 1e-15));
            assert!(close(st.deflection, g.height_unloaded() - k.height, 1e-15));
            assert!(close(st.load, g.load_at(alpha), 0.0));
            assert!(close(st.stiffness, g.stiffness_at(alpha), 0.0));
        }
        let cap = g.at_capacity();
        assert_eq!(cap.alpha, g.alpha_peak());
        assert_eq!(cap.load, g.capacity());
        // Loading lowers the gear and lengthens the spring.
        assert!(cap.deflection > 0.0 && cap.spring_force > 0.0);
    }
}

fn state_fields(st: &landing_gear_model::State) -> [f64; 9] {
    [
        st.beta,
        st.theta3,
        st.theta4,
        st.spring_length,
        st.spring_force,
        st.height,
        st.deflection,
        st.load,
        st.stiffness,
    ]
}

#[test]
fn off_the_branch_the_laws_are_extrapolated_and_a_non_finite_angle_gives_nan() {
    for law in [ForceLaw::Exact, ForceLaw::Paper] {
        let g = nominal(law);
        let (l0, k_s, a) = (g.params().l0, g.params().k_s, g.params().a);
        // A finite angle outside (0, pi/2]: the formulas of docs/model.md, finite, with
        // lengths measured between the joints.
        for alpha in [0.0, -0.0, -1.0, 3.0, 1e300] {
            let k = g.kinematics(alpha);
            let st = g.state_at(alpha);
            assert!(
                state_fields(&st).iter().all(|x| x.is_finite()),
                "{law:?} {alpha}: {st:?}"
            );
            let length = dist(k.joints.d, k.joints.b);
            let pins = dist(k.joints.e, k.joints.f);
            assert!(close(k.spring_length, length, 1e-14), "{law:?} {alpha}");
            let tension = k_s * (length - l0);
            let expected = match law {
                ForceLaw::Exact => tension * pins / (3.0 * length),
                ForceLaw::Paper => tension * a * alpha.sin() / (2.0 * length),
            };
            let load = g.load_at(alpha);
            assert!(
                close(load, expected, 1e-9 * g.capacity()),
                "{law:?} {alpha}: W = {load}, closed form {expected}"
            );
            assert_eq!(st.load, load);
            assert_eq!(st.stiffness, g.stiffness_at(alpha));
            assert!(close(st.spring_length, length, 1e-14));
            assert!(close(st.height, k.height, 1e-15));
        }
        // NaN or an infinite angle: NaN out, no panic.
        for alpha in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
            let k = g.kinematics(alpha);
            let st = g.state_at(alpha);
            assert!(g.load_at(alpha).is_nan() && g.stiffness_at(alpha).is_nan());
            for x in [k.spring_length, k.height, k.theta3, k.theta4, k.joints.f.x] {
                assert!(x.is_nan(), "{law:?} {alpha}: {k:?}");
            }
            // beta = pi - alpha is the only one that stays infinite for an infinite alpha.
            let derived = &state_fields(&st)[1..];
            assert!(
                derived.iter().all(|x| x.is_nan()),
                "{law:?} {alpha}: {st:?}"
            );
            assert_eq!(st.beta.is_nan(), alpha.is_nan(), "{st:?}");
        }
    }
}
