//! Equilibrium solver: accuracy, agreement of warm and cold starts, limits, efficiency.
//! Random cases come from a small splitmix64 generator with fixed seeds.

use std::f64::consts::FRAC_PI_2;

use landing_gear_model::{ForceLaw, Gear, Limit, Params, SolveError};
use landing_gear_test_support::SplitMix64;

fn random_params(rng: &mut SplitMix64) -> Params {
    let a = rng.uniform(0.05, 1.0);
    let b = rng.uniform(a / 2.0 * 1.05, 3.0 * a);
    let l0 = rng.uniform(b - a / 2.0, b + a / 2.0);
    let k_s = 10f64.powf(rng.uniform(2.0, 7.0));
    let law = if rng.unit() < 0.5 {
        ForceLaw::Exact
    } else {
        ForceLaw::Paper
    };
    Params { a, b, l0, k_s, law }
}

/// |dW/dalpha| from the public stiffness and an independent height slope.
fn load_slope(g: &Gear, alpha: f64) -> f64 {
    let p = g.params();
    let (a, b) = (p.a, p.b);
    let dheight = match p.law {
        ForceLaw::Exact => {
            let h = g.kinematics(alpha).pin_distance;
            3.0 * a * b * (2.0 * alpha).sin() / h
        }
        ForceLaw::Paper => (1.5 * a + b) * alpha.cos(),
    };
    (g.stiffness_at(alpha) * dheight).abs()
}

/// How far alpha may move when W is only known to rounding: what conditioning allows beyond
/// the 1e-12 relative target, near the peak and 90 deg where dW/dalpha -> 0.
fn rounding_allowance(g: &Gear, alpha: f64, load: f64) -> f64 {
    let scale = load.abs() + g.capacity() + g.full_extension_load().abs();
    64.0 * f64::EPSILON * scale / load_slope(g, alpha)
}

/// Root by plain bisection on the public load law, to adjacent floating-point numbers.
fn reference_alpha(g: &Gear, load: f64) -> f64 {
    let (mut lo, mut hi) = (g.alpha_peak(), FRAC_PI_2);
    loop {
        let mid = lo + (hi - lo) / 2.0;
        if !(mid > lo && mid < hi) {
            return mid;
        }
        if g.load_at(mid) > load {
            lo = mid;
        } else {
            hi = mid;
        }
    }
}

fn assert_on_branch(g: &Gear, load: f64, alpha: f64, state_load: f64) {
    let scale = load.abs().max(g.capacity());
    assert!(
        (state_load - load).abs() <= 1e-9 * scale,
        "residual {} for load {load} of {:?}",
        state_load - load,
        g.params()
    );
    assert!(alpha >= g.alpha_peak() && alpha <= FRAC_PI_2, "{alpha}");
    // The state is evaluated at the solver's cos^2 alpha, which alpha represents to rounding:
    // W(alpha) may differ by the law's rounding plus the slope times a few ulps of alpha.
    let at_alpha = g.load_at(alpha);
    let ulps = 4.0 * f64::EPSILON * alpha * load_slope(g, alpha);
    assert!(
        (state_load - at_alpha).abs() <= 64.0 * f64::EPSILON * scale + ulps,
        "state load {state_load} vs W(alpha) {at_alpha}"
    );
}

#[test]
fn random_gears_and_loads() {
    let mut rng = SplitMix64::new(0x5EED_0001);
    let (mut accepted, mut tried) = (0, 0);
    let (mut worst_evals, mut total_evals, mut solves) = (0, 0u64, 0u64);
    let mut worst_residual: f64 = 0.0;
    let mut worst_agreement: f64 = 0.0;
    let mut worst_near = 0;
    for case in 0..2000 {
        tried += 1;
        let params = random_params(&mut rng);
        let Ok(g) = Gear::new(params) else {
            assert!(params.validate().is_err());
            continue;
        };
        assert!(params.validate().is_ok());
        accepted += 1;
        let (cap, fe) = (g.capacity(), g.full_extension_load());
        assert!(cap > 0.0 && fe <= 0.0 && g.alpha_peak() < g.alpha_unloaded());
        for i in 0..8 {
            let load = rng.uniform(fe, cap);
            let cold = g.solve(load, None).unwrap();
            assert_eq!(cold.overloaded, None);
            assert_on_branch(&g, load, cold.state.alpha, cold.state.load);
            let jump = rng.uniform(g.alpha_peak(), FRAC_PI_2);
            let warm = g.solve(load, Some(jump)).unwrap();
            assert_on_branch(&g, load, warm.state.alpha, warm.state.load);
            let (ac, aw) = (cold.state.alpha, warm.state.alpha);
            let allowed = 1e-12 * ac + rounding_allowance(&g, ac, load);
            assert!(
                (ac - aw).abs() <= allowed,
                "{case} {params:?} {load}: {ac} vs {aw}"
            );
            worst_agreement = worst_agreement.max((ac - aw).abs() / ac);
            // A warm start close enough to be used: the answer for a slightly different load.
            let nearby = load + rng.uniform(-1e-6, 1e-6) * (cap - fe);
            let start = g.solve(nearby.clamp(fe, cap), None).unwrap().state.alpha;
            let near = g.solve(load, Some(start)).unwrap();
            assert_on_branch(&g, load, near.state.alpha, near.state.load);
            let an = near.state.alpha;
            assert!(
                (ac - an).abs() <= allowed,
                "{case} {params:?} {load}: {ac} vs {an}"
            );
            worst_agreement = worst_agreement.max((ac - an).abs() / ac);
            worst_near = worst_near.max(near.evaluations);
            // Restarting from the answer costs one evaluation.
            let again = g.solve(load, Some(ac)).unwrap();
            assert_eq!(again.evaluations, 1, "{params:?} {load}");
            assert_eq!(again.state.alpha, ac);
            for s in [cold, warm] {
                worst_evals = worst_evals.max(s.evaluations);
                total_evals += u64::from(s.evaluations);
                solves += 1;
            }
            let scale = load.abs().max(cap);
            worst_residual = worst_residual.max((cold.state.load - load).abs() / scale);
            if i < 2 {
                let r = reference_alpha(&g, load);
                let allowed = 1e-12 * r + rounding_allowance(&g, r, load);
                assert!((ac - r).abs() <= allowed, "{params:?} {load}: {ac} vs {r}");
            }
        }
        check_limits(&g);
    }
    println!(
        "accepted {accepted}/{tried}; evaluations mean {:.3}, max {worst_evals}; residual <= {worst_residual:.2e} of scale; warm/cold alpha agree to {worst_agreement:.2e}; nearby warm starts max {worst_near} evaluations",
        total_evals as f64 / solves as f64
    );
    assert!(accepted * 10 >= tried * 7, "{accepted} of {tried}");
    assert!(
        worst_evals <= 8 && worst_near <= 8,
        "{worst_evals} {worst_near}"
    );
}

fn check_limits(g: &Gear) {
    let (cap, fe) = (g.capacity(), g.full_extension_load());
    let over = g.solve(cap * (1.0 + 1e-12), None).unwrap();
    assert_eq!(over.overloaded, Some(Limit::Capacity));
    assert_eq!(over.state.alpha, g.alpha_peak());
    assert_eq!(over.state.load, cap);
    let over = g.solve(f64::MAX, Some(1.0)).unwrap();
    assert_eq!(over.overloaded, Some(Limit::Capacity));
    let at = g.solve(cap, Some(1.2)).unwrap();
    assert_eq!(at.overloaded, None);
    assert_eq!(at.state.alpha, g.alpha_peak());
    let pull = g.solve(fe - 1e-9 * cap - 1.0, None).unwrap();
    assert_eq!(pull.overloaded, Some(Limit::FullExtension));
    assert_eq!(pull.state.alpha, FRAC_PI_2);
    assert_eq!(pull.state.load, fe);
    let pull = g.solve(-f64::MAX, None).unwrap();
    assert_eq!(pull.overloaded, Some(Limit::FullExtension));
    let full = g.solve(fe, None).unwrap();
    assert_eq!(full.overloaded, None);
    assert_eq!(full.state.alpha, FRAC_PI_2);
    // Just inside either end.
    for load in [
        cap * (1.0 - 1e-15),
        cap * (1.0 - 1e-9),
        fe + 1e-12 * cap,
        fe + 1e-6 * cap,
    ] {
        let s = g.solve(load, None).unwrap();
        assert_eq!(s.overloaded, None);
        assert_on_branch(g, load, s.state.alpha, s.state.load);
        assert!(
            s.evaluations <= 8,
            "{:?} {load} {}",
            g.params(),
            s.evaluations
        );
    }
    // Zero load is the unloaded state (when alpha0 is not at 90 deg, where W is flat).
    let zero = g.solve(0.0, None).unwrap();
    let a0 = g.alpha_unloaded();
    assert!((zero.state.alpha - a0).abs() <= 1e-12 * a0 + rounding_allowance(g, a0, 0.0));
}

#[test]
fn non_finite_loads_are_errors() {
    let g = Gear::new(Params::NOMINAL).unwrap();
    for load in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
        assert_eq!(g.solve(load, None), Err(SolveError::NonFiniteLoad));
        assert_eq!(g.solve(load, Some(1.0)), Err(SolveError::NonFiniteLoad));
    }
    assert!(!SolveError::NonFiniteLoad.to_string().is_empty());
}

#[test]
fn bad_warm_starts_are_ignored() {
    let g = Gear::new(Params::NOMINAL).unwrap();
    let load = 0.5 * g.capacity();
    let cold = g.solve(load, None).unwrap();
    for warm in [
        f64::NAN,
        f64::INFINITY,
        -1.0,
        0.0,
        0.1,
        2.0,
        1e300,
        g.alpha_peak() * 0.99,
    ] {
        let s = g.solve(load, Some(warm)).unwrap();
        assert_eq!(s, cold, "{warm}");
    }
}

#[test]
fn loads_follow_the_branch() {
    // Loading lowers the gear; pulling extends it past alpha0 towards 90 deg.
    for law in [ForceLaw::Exact, ForceLaw::Paper] {
        let g = Gear::new(Params {
            law,
            ..Params::NOMINAL
        })
        .unwrap();
        let mut previous = f64::INFINITY;
        for i in 0..=100 {
            let f = i as f64 / 100.0;
            let load = g.full_extension_load() + f * (g.capacity() - g.full_extension_load());
            let s = g.solve(load, None).unwrap().state;
            assert!(s.alpha < previous || i == 0);
            assert!(s.stiffness >= 0.0);
            previous = s.alpha;
        }
        // 40 kg on the nominal gear: a deflection, positive stiffness.
        let w = 40.0 * 9.81;
        let s = g.solve(w, None).unwrap().state;
        assert!(s.alpha < g.alpha_unloaded() && s.deflection > 0.0 && s.stiffness > 0.0);
        assert!((s.spring_force - 1e5 * (s.spring_length - 0.24)).abs() < 1e-6);
    }
}

#[test]
fn unloaded_at_full_extension() {
    // L0 = b - a/2: alpha0 = 90 deg, so any pull is beyond the branch.
    for law in [ForceLaw::Exact, ForceLaw::Paper] {
        let g = Gear::new(Params {
            a: 0.2,
            b: 0.3,
            l0: 0.3 - 0.1,
            k_s: 1e5,
            law,
        })
        .unwrap();
        assert_eq!(g.alpha_unloaded(), FRAC_PI_2);
        assert!(g.full_extension_load().abs() <= 1e-12 * g.capacity());
        let s = g.solve(-1.0, None).unwrap();
        assert_eq!(s.overloaded, Some(Limit::FullExtension));
        let s = g.solve(0.3 * g.capacity(), None).unwrap();
        assert_on_branch(&g, 0.3 * g.capacity(), s.state.alpha, s.state.load);
    }
}

/// Mean and max evaluations of a warm-started smooth sweep and of random jumps.
fn efficiency(law: ForceLaw) -> (f64, u32, u32, u32) {
    let g = Gear::new(Params {
        law,
        ..Params::NOMINAL
    })
    .unwrap();
    let steps = 10_000;
    let mut warm = None;
    let mut total = 0;
    for i in 0..=steps {
        let load = 0.9 * g.capacity() * i as f64 / steps as f64;
        let s = g.solve(load, warm).unwrap();
        total += s.evaluations;
        warm = Some(s.state.alpha);
    }
    let mean = f64::from(total) / f64::from(steps + 1);
    let mut rng = SplitMix64::new(0x5EED_0002);
    let (mut max_warm, mut max_cold) = (0, 0);
    let mut warm = None;
    for _ in 0..10_000 {
        let load = rng.uniform(g.full_extension_load(), g.capacity());
        let s = g.solve(load, warm).unwrap();
        max_warm = max_warm.max(s.evaluations);
        max_cold = max_cold.max(g.solve(load, None).unwrap().evaluations);
        warm = Some(s.state.alpha);
    }
    (mean, max_warm, max_cold, total)
}

#[test]
fn few_evaluations_per_step() {
    for law in [ForceLaw::Exact, ForceLaw::Paper] {
        let (mean, max_warm, max_cold, _) = efficiency(law);
        println!(
            "{law:?}: smooth sweep mean {mean:.4} evaluations/step; random jumps max {max_warm} (warm), {max_cold} (cold)"
        );
        assert!(mean <= 2.0, "{mean}");
        assert!(max_warm <= 8 && max_cold <= 8);
    }
}

#[test]
fn extreme_shapes_still_solve() {
    let mut cases = Vec::new();
    for law in [ForceLaw::Exact, ForceLaw::Paper] {
        let p = |a, b, l0, k_s| Params { a, b, l0, k_s, law };
        // b barely above a/2: the spring is nearly zero length at full extension.
        cases.push(p(0.2, 0.1 * (1.0 + 1e-6), 0.05, 1e5));
        cases.push(p(0.2, 0.1 * (1.0 + 1e-6), 2e-7, 1e5));
        cases.push(p(0.2, 0.1 * (1.0 + 1e-3), 0.1, 1e5));
        // Long links; for the exact law only a narrow band of L0 is valid.
        cases.push(p(0.1, 0.6, 0.5604, 1e5));
        cases.push(p(0.1, 0.6, 0.55 + 1e-9, 1e5));
        // Nearly flat unloaded state: tiny alpha0 and alpha_peak.
        cases.push(p(0.2, 0.3, 0.4 * (1.0 - 1e-9), 1e5));
        cases.push(p(0.2, 0.3, 0.4 * (1.0 - 1e-4), 1e5));
        // Scales and springs far from the nominal.
        cases.push(p(2e-6, 3e-6, 2.4e-6, 1e5));
        cases.push(p(2e5, 3e5, 2.4e5, 1e5));
        cases.push(p(0.2, 0.3, 0.24, 1e-3));
        cases.push(p(0.2, 0.3, 0.24, 1e12));
    }
    let mut rng = SplitMix64::new(0x5EED_0003);
    let mut report = Vec::new();
    for params in cases {
        let Ok(g) = Gear::new(params) else {
            // Only the exact law's no-peak rule may reject these.
            let err = params.validate().unwrap_err();
            assert!(err.message.contains("no snap-through peak"), "{err}");
            continue;
        };
        assert!(g.alpha_peak() > 0.0 && g.alpha_peak() < g.alpha_unloaded());
        let (mut worst, mut total) = (0, 0);
        let (cap, fe) = (g.capacity(), g.full_extension_load());
        let mut warm = None;
        for _ in 0..300 {
            // Half the loads uniform, half packed towards either end of the branch.
            let u = rng.unit();
            let load = match rng.next_u64() % 3 {
                0 => fe + u * (cap - fe),
                1 => cap * (1.0 - u.powi(8)),
                _ => fe + (cap - fe) * u.powi(8),
            };
            let s = g.solve(load, warm).unwrap();
            assert_on_branch(&g, load, s.state.alpha, s.state.load);
            let r = reference_alpha(&g, load);
            let allowed = 1e-12 * r + rounding_allowance(&g, r, load);
            assert!((s.state.alpha - r).abs() <= allowed, "{params:?} {load}");
            worst = worst.max(s.evaluations);
            total += s.evaluations;
            warm = Some(s.state.alpha);
        }
        report.push(format!(
            "{params:?}: mean {:.2} max {worst}",
            f64::from(total) / 300.0
        ));
        assert!(worst <= 8, "{params:?}: {worst}");
    }
    println!("{}", report.join("\n"));
}
