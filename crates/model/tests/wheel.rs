//! The landing wheel's spin-up against its closed form, its momentum balance, the lock it never
//! crosses, the air, inputs that move over a step (against a Runge-Kutta of the ODE written here)
//! and its partial derivatives against finite differences.

use landing_gear_model::{
    RollingWheel, SpinState, WheelInputs, WheelKnown, WheelParams, WheelPartials, STEP_TOLERANCE,
};
use landing_gear_test_support::SplitMix64;

const UAV: WheelParams = WheelParams::UAV_MAIN;

fn wheel(params: WheelParams) -> RollingWheel {
    RollingWheel::new(params).expect("valid wheel")
}

fn inputs(vertical_load: f64, forward_speed: f64, side_speed: f64) -> WheelInputs {
    WheelInputs {
        vertical_load,
        forward_speed,
        side_speed,
    }
}

const HELD: WheelInputs = WheelInputs {
    vertical_load: 0.0,
    forward_speed: 0.0,
    side_speed: 0.0,
};

/// The friction curve as docs/model.md writes it: μ_max B s / sqrt(1 + (B s)²), B = k / μ_max.
fn mu(p: &WheelParams, stiffness: f64, s: f64) -> f64 {
    let b = stiffness / p.friction_max;
    p.friction_max * b * s / (1.0 + (b * s).powi(2)).sqrt()
}

/// Φ(u) = sqrt(1 + u²) − ln((1 + sqrt(1 + u²)) / u), whose derivative is sqrt(1 + u²) / u.
fn phi(u: f64) -> f64 {
    let q = (1.0 + u * u).sqrt();
    q - ((1.0 + q) / u).ln()
}

/// The spin-up at constant F_z and v_x >= v_ε with c_b = 0, in closed form: with u = −B κ and
/// a = r² F_z / (I V), du/dt = −a k u / sqrt(1 + u²), so Φ(u(t)) = Φ(u0) − a k t. Solved for u
/// by bisection; returns ω(t).
fn spin_up(p: &WheelParams, load: f64, v: f64, t: f64) -> f64 {
    let b = p.slip_stiffness / p.friction_max;
    let a = p.rolling_radius.powi(2) * load / (p.inertia * v);
    let u0 = -b * (p.initial_spin * p.rolling_radius - v) / v;
    let target = phi(u0) - a * p.slip_stiffness * t;
    let (mut lo, mut hi) = (0.0_f64, u0);
    if phi(f64::MIN_POSITIVE) >= target {
        return v / p.rolling_radius;
    }
    for _ in 0..2000 {
        let mid = 0.5 * (lo + hi);
        if mid <= lo || mid >= hi {
            break;
        }
        if phi(mid) < target {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    let kappa = -0.5 * (lo + hi) / b;
    (v + kappa * v) / p.rolling_radius
}

/// Steps of `h` from the initial state to `t_end` under held inputs; after each, the state.
fn run(w: &RollingWheel, u: &WheelInputs, h: f64, t_end: f64) -> Vec<(f64, SpinState, usize)> {
    let mut x = w.initial_state();
    let mut out = Vec::new();
    let n = (t_end / h).round() as usize;
    for i in 1..=n {
        let s = w.step(&x, h, u, &HELD);
        x = s.state;
        out.push((h * i as f64, x, s.substeps));
    }
    out
}

#[test]
fn the_spin_up_follows_its_closed_form_at_any_step() {
    let (load, v) = (196.2, 20.0);
    let w = wheel(UAV);
    let u = inputs(load, v, 0.0);
    let r = UAV.rolling_radius;
    // The spin-up takes about I v / (r² μ_max F_z) = 51 ms.
    for h in [1e-4, 1e-3, 5e-3, 0.02, 0.1] {
        let mut worst: f64 = 0.0;
        for (t, x, _) in run(&w, &u, h, 0.2) {
            let want = spin_up(&UAV, load, v, t);
            worst = worst.max((x.omega - want).abs() * r / v);
        }
        // The step's local tolerance is 1e-8 of |v_x| + v_ε + ω r_w; the global error stays near it.
        assert!(
            worst <= 3.0 * STEP_TOLERANCE,
            "h = {h}: rim speed off by {worst} of v_x"
        );
    }
}

#[test]
fn the_drag_impulse_of_a_spin_up_is_the_momentum_balance_and_the_spin_ends_locked() {
    for (load, v, params) in [
        (196.2, 20.0, UAV),
        (600.0, 35.0, UAV),
        (
            50.0,
            8.0,
            WheelParams {
                inertia: 0.02,
                rolling_radius: 0.15,
                slip_stiffness: 30.0,
                ..UAV
            },
        ),
    ] {
        let w = wheel(params);
        let u = inputs(load, v, 0.0);
        let r_w = params.rolling_radius;
        let want = -params.inertia * v / (r_w * r_w);
        for h in [1e-4, 0.01, 1.0] {
            let last = run(&w, &u, h, 1.0).pop().unwrap().1;
            // Exact but for the rounding of thousands of sub-steps.
            assert!(
                (last.impulse - want).abs() <= 1e-10 * want.abs(),
                "h = {h}: ∫F_x dt = {}, −I v / r² = {want}",
                last.impulse
            );
            assert!(
                (last.omega * r_w - v).abs() <= 1e-10 * v,
                "{h}: {}",
                last.omega
            );
        }
    }
}

/// The effort docs/model.md quotes, in sub-steps (not time: no test depends on the machine).
#[test]
fn a_whole_spin_up_in_one_step_takes_some_thousands_of_sub_steps() {
    let w = wheel(UAV);
    let s = w.step(&w.initial_state(), 0.2, &inputs(196.2, 20.0, 0.0), &HELD);
    assert!(
        (3000..=6000).contains(&s.substeps),
        "{} sub-steps",
        s.substeps
    );
    assert!((s.state.omega * UAV.rolling_radius - 20.0).abs() <= 1e-10 * 20.0);
}

#[test]
fn a_locked_wheel_takes_a_whole_step_at_once_and_stays_locked() {
    let w = wheel(UAV);
    let u = inputs(300.0, 25.0, 0.0);
    let x = SpinState {
        omega: 250.0,
        impulse: -3.0,
    };
    let s = w.step(&x, 0.5, &u, &HELD);
    assert_eq!(s.state, x, "exactly at the lock: nothing moves");
    assert_eq!(s.substeps, 1);
}

/// Held inputs, random wheels, loads and steps from 1 µs to 10 s: the friction never carries the
/// rim speed past v_x (the slip keeps its sign), the spin moves monotonically, and without a
/// bearing I_w Δω = −r_w ΔJ at every step.
#[test]
fn the_friction_never_carries_the_rim_past_the_ground_and_the_balance_holds() {
    let mut rng = SplitMix64::new(22);
    for case in 0..300 {
        let p = WheelParams {
            inertia: 10f64.powf(rng.uniform(-4.0, 1.0)),
            rolling_radius: rng.uniform(0.03, 0.6),
            friction_max: rng.uniform(0.2, 1.2),
            slip_stiffness: 10f64.powf(rng.uniform(0.0, 2.0)),
            slip_speed_floor: 10f64.powf(rng.uniform(-3.0, 0.0)),
            initial_spin: rng.uniform(0.0, 400.0),
            ..UAV
        };
        let w = wheel(p);
        let load = 10f64.powf(rng.uniform(-2.0, 6.0));
        let v = rng.uniform(-40.0, 60.0);
        let u = inputs(load, v, 0.0);
        let mut x = w.initial_state();
        let start_side = (x.omega * p.rolling_radius - v).signum();
        for _ in 0..20 {
            let h = 10f64.powf(rng.uniform(-6.0, 1.0));
            let next = w.step(&x, h, &u, &HELD).state;
            let side = next.omega * p.rolling_radius - v;
            assert!(
                side * start_side >= 0.0,
                "case {case}: crossed the lock: {} -> {} rad/s, lock {} ({p:?}, F_z {load}, v_x {v}, h {h})",
                x.omega,
                next.omega,
                v / p.rolling_radius
            );
            assert!(
                (next.omega - x.omega) * start_side <= 0.0,
                "case {case}: moved away from the lock: {} -> {} rad/s, lock {} ({p:?}, F_z {load}, v_x {v}, h {h})",
                x.omega,
                next.omega,
                v / p.rolling_radius
            );
            let balance =
                p.inertia * (next.omega - x.omega) + p.rolling_radius * (next.impulse - x.impulse);
            let size = p.inertia * (next.omega - x.omega).abs() + p.inertia * x.omega.abs();
            assert!(
                balance.abs() <= 1e-11 * size,
                "case {case}: I Δω + r ΔJ = {balance} ({p:?}, F_z {load}, v_x {v}, h {h})"
            );
            // The mean drag of the step never exceeds μ_max F_z (but for the rounding of J).
            let rounding = 4.0 * f64::EPSILON * next.impulse.abs();
            assert!(
                (next.impulse - x.impulse).abs()
                    <= p.friction_max * load * h * (1.0 + 1e-12) + rounding,
                "case {case}: mean drag {} N, F_z {load}, {p:?}, v {v}, h {h}, {x:?} -> {next:?}",
                (next.impulse - x.impulse) / h
            );
            x = next;
        }
    }
}

#[test]
fn in_the_air_the_wheel_spins_on_slowed_by_its_bearing_only() {
    let w = wheel(WheelParams {
        initial_spin: 200.0,
        ..UAV
    });
    let x = w.initial_state();
    for load in [0.0, -50.0] {
        let u = inputs(load, 20.0, 3.0);
        let s = w.step(&x, 0.7, &u, &HELD);
        assert_eq!(s.state, x, "no bearing: the spin is kept bit for bit");
        let o = w.outputs(&x, &u);
        assert_eq!((o.drag_force, o.side_force), (0.0, 0.0));
    }
    let c_b = 2e-4;
    let p = WheelParams {
        initial_spin: 200.0,
        bearing_damping: c_b,
        ..UAV
    };
    let w = wheel(p);
    let x = w.initial_state();
    let s = w.step(&x, 3.0, &inputs(-1.0, 20.0, 0.0), &HELD);
    let want = 200.0 * (-c_b * 3.0 / p.inertia).exp();
    assert!((s.state.omega - want).abs() <= 1e-13 * 200.0);
    assert_eq!(s.state.impulse, 0.0);
}

/// The ODE of docs/model.md, written here: dω/dt = −(r F_z⁺ μ_x(κ) + c_b ω) / I, dJ/dt = F_z⁺ μ_x(κ).
fn rates(p: &WheelParams, omega: f64, u: &WheelInputs) -> (f64, f64) {
    let load = u.vertical_load.max(0.0);
    let v = u.forward_speed;
    let kappa = (omega * p.rolling_radius - v) / v.abs().max(p.slip_speed_floor);
    let drag = load * mu(p, p.slip_stiffness, kappa);
    (
        -(p.rolling_radius * drag + p.bearing_damping * omega) / p.inertia,
        drag,
    )
}

/// Classic fourth-order Runge-Kutta of the ODE with `n` steps over `h`, inputs at `at(t)`.
fn rk4(
    p: &WheelParams,
    x: SpinState,
    h: f64,
    n: usize,
    at: impl Fn(f64) -> WheelInputs,
) -> SpinState {
    let dt = h / n as f64;
    let (mut w, mut j) = (x.omega, x.impulse);
    for i in 0..n {
        let t = dt * i as f64;
        let k1 = rates(p, w, &at(t));
        let k2 = rates(p, w + 0.5 * dt * k1.0, &at(t + 0.5 * dt));
        let k3 = rates(p, w + 0.5 * dt * k2.0, &at(t + 0.5 * dt));
        let k4 = rates(p, w + dt * k3.0, &at(t + dt));
        w += dt / 6.0 * (k1.0 + 2.0 * k2.0 + 2.0 * k3.0 + k4.0);
        j += dt / 6.0 * (k1.1 + 2.0 * k2.1 + 2.0 * k3.1 + k4.1);
    }
    SpinState {
        omega: w,
        impulse: j,
    }
}

/// Touchdown inside a step (F_z rising through 0), the airframe slowing and a bearing: one
/// co-simulation step against the Runge-Kutta over the same linear inputs.
#[test]
fn inputs_moving_over_a_step_give_the_ode_s_solution() {
    let p = WheelParams {
        bearing_damping: 1e-4,
        initial_spin: 30.0,
        ..UAV
    };
    let w = wheel(p);
    let start = inputs(-100.0, 24.0, 1.0);
    let slope = inputs(8000.0, -40.0, 0.0);
    let at = |t: f64| WheelInputs {
        vertical_load: start.vertical_load + slope.vertical_load * t,
        forward_speed: start.forward_speed + slope.forward_speed * t,
        side_speed: start.side_speed,
    };
    let x = w.initial_state();
    for h in [0.01, 0.05, 0.12] {
        let got = w.step(&x, h, &start, &slope).state;
        let want = rk4(&p, x, h, 200_000, at);
        // The rim speed to the step's tolerance of v_x, the impulse to as much of I v_x / r_w.
        let tol = 3.0 * STEP_TOLERANCE;
        assert!(
            (got.omega - want.omega).abs() * p.rolling_radius <= tol * 24.0,
            "h = {h}: ω {} vs {}",
            got.omega,
            want.omega
        );
        assert!(
            (got.impulse - want.impulse).abs() <= tol * p.inertia * 24.0 / p.rolling_radius.powi(2),
            "h = {h}: J {} vs {}",
            got.impulse,
            want.impulse
        );
    }
    // The same interval in many small steps agrees with the one big step.
    let mut y = x;
    for i in 0..120 {
        let t = 1e-3 * i as f64;
        y = w.step(&y, 1e-3, &at(t), &slope).state;
    }
    let one = w.step(&x, 0.12, &start, &slope).state;
    assert!((y.omega - one.omega).abs() * p.rolling_radius <= 3.0 * STEP_TOLERANCE * 24.0);
}

#[test]
fn the_curves_are_odd_rising_and_level_out_at_the_friction_limit() {
    let w = wheel(UAV);
    assert_eq!(w.drag_friction(0.0), 0.0);
    let mut previous = -1.0;
    for i in -2000..=2000 {
        let kappa = f64::from(i) * 5e-3;
        let m = w.drag_friction(kappa);
        assert_eq!(w.drag_friction(-kappa), -m, "odd");
        assert!(
            m > previous || (m == previous && m.abs() == UAV.friction_max),
            "rising"
        );
        assert!(m.abs() <= UAV.friction_max);
        assert!((m - mu(&UAV, UAV.slip_stiffness, kappa)).abs() <= 1e-15);
        previous = m;
    }
    // The slope at 0 is the stiffness; the level is μ_max; 90 % of it at B s = 2.065.
    let ds = 1e-7;
    assert!((w.drag_friction(ds) / ds - UAV.slip_stiffness).abs() <= 1e-9 * UAV.slip_stiffness);
    assert!((w.side_friction(ds) / ds - UAV.cornering_stiffness).abs() <= 1e-9);
    assert!((w.drag_friction(1e6) - 0.8).abs() < 1e-12);
    assert_eq!(w.drag_friction(1e300), 0.8);
    assert_eq!(w.drag_friction(-f64::INFINITY), -0.8);
    let b = UAV.slip_stiffness / UAV.friction_max;
    assert!((w.drag_friction(2.065 / b) / 0.8 - 0.9).abs() < 1e-4);
}

#[test]
fn the_side_force_opposes_the_side_slip_and_needs_no_state() {
    let w = wheel(UAV);
    let x = w.initial_state();
    let load = 250.0;
    for (v_x, v_y) in [
        (20.0, 1.0),
        (-20.0, 1.0),
        (20.0, -3.0),
        (0.0, 2.0),
        (0.0, 0.0),
        (5.0, 0.0),
    ] {
        let o = w.outputs(&x, &inputs(load, v_x, v_y));
        let psi = f64::atan2(v_y, f64::abs(v_x));
        assert_eq!(o.slip_angle, psi);
        assert!(
            (o.side_force + load * mu(&UAV, UAV.cornering_stiffness, psi)).abs() <= 1e-12 * load
        );
        assert!(o.side_force * v_y <= 0.0, "opposes v_y");
        assert!(o.side_force.abs() <= UAV.friction_max * load);
    }
    // Sliding sideways (ψ = 90°): close to μ_max F_z.
    let o = w.outputs(&x, &inputs(load, 0.0, 1.0));
    assert!(
        (o.side_force + load * mu(&UAV, UAV.cornering_stiffness, std::f64::consts::FRAC_PI_2))
            .abs()
            < 1e-9
    );
}

#[test]
fn below_the_slip_speed_floor_the_slip_is_measured_against_it() {
    let w = wheel(UAV);
    let x = SpinState {
        omega: 0.5,
        impulse: 0.0,
    };
    let o = w.outputs(&x, &inputs(100.0, 0.02, 0.0));
    assert!((o.slip - (0.5 * 0.1 - 0.02) / 0.1).abs() < 1e-15);
    let o = w.outputs(&x, &inputs(100.0, -3.0, 0.0));
    assert!((o.slip - (0.05 + 3.0) / 3.0).abs() < 1e-15);
}

/// Every partial against a central difference of the outputs and derivatives, at random points
/// away from the kinks.
#[test]
fn the_partials_are_the_derivatives() {
    let mut rng = SplitMix64::new(5);
    let p = WheelParams {
        bearing_damping: 3e-4,
        ..UAV
    };
    let w = wheel(p);
    let values = |x: &SpinState, u: &WheelInputs| -> [f64; 8] {
        let o = w.outputs(x, u);
        let d = w.derivatives(x, u);
        [
            o.drag_force,
            o.side_force,
            o.spin,
            o.slip,
            o.slip_angle,
            o.drag_impulse,
            d.d_omega,
            d.d_impulse,
        ]
    };
    let rows = |j: &WheelPartials| -> [[f64; 5]; 8] {
        [
            j.drag_force,
            j.side_force,
            j.spin,
            j.slip,
            j.slip_angle,
            j.drag_impulse,
            j.d_omega,
            j.d_impulse,
        ]
    };
    for _ in 0..200 {
        let sign = if rng.chance(0.3) { -1.0 } else { 1.0 };
        let u = inputs(
            rng.uniform(10.0, 800.0),
            sign * 10f64.powf(rng.uniform(-2.5, 1.6)),
            rng.uniform(-5.0, 5.0),
        );
        if (u.forward_speed.abs() - p.slip_speed_floor).abs() < 1e-3 {
            continue;
        }
        let x = SpinState {
            omega: rng.uniform(0.0, 400.0),
            impulse: rng.uniform(-5.0, 0.0),
        };
        let jac = rows(&w.partials(&x, &u));
        for k in [
            WheelKnown::VerticalLoad,
            WheelKnown::ForwardSpeed,
            WheelKnown::SideSpeed,
            WheelKnown::Omega,
            WheelKnown::Impulse,
        ] {
            let moved = |d: f64| {
                let (mut x, mut u) = (x, u);
                match k {
                    WheelKnown::VerticalLoad => u.vertical_load += d,
                    WheelKnown::ForwardSpeed => u.forward_speed += d,
                    WheelKnown::SideSpeed => u.side_speed += d,
                    WheelKnown::Omega => x.omega += d,
                    WheelKnown::Impulse => x.impulse += d,
                }
                values(&x, &u)
            };
            let base = match k {
                WheelKnown::VerticalLoad => u.vertical_load,
                WheelKnown::ForwardSpeed => u.forward_speed,
                WheelKnown::SideSpeed => u.side_speed,
                WheelKnown::Omega => x.omega,
                WheelKnown::Impulse => x.impulse,
            };
            let d = 1e-6 * base.abs().max(1e-3);
            let (up, down) = (moved(d), moved(-d));
            for row in 0..8 {
                let fd = (up[row] - down[row]) / (2.0 * d);
                let got = jac[row][k as usize];
                // The difference quotient's own rounding: ε |value| / d.
                let rounding = 1e-13 * (up[row].abs() + down[row].abs()) / d;
                let scale = fd.abs().max(got.abs()).max(1e-6);
                assert!(
                    (fd - got).abs() <= 1e-5 * scale + rounding,
                    "row {row}, {k:?} at {x:?} {u:?}: {got} vs {fd}"
                );
            }
        }
    }
}

#[test]
fn bad_parameters_are_refused_with_the_rule() {
    let cases: [(WheelParams, &str); 7] = [
        (
            WheelParams { inertia: 0.0, ..UAV },
            "inertia = 0 kg.m2 must be positive and finite",
        ),
        (
            WheelParams {
                rolling_radius: -0.1,
                ..UAV
            },
            "rollingRadius = -0.1 m must be positive and finite",
        ),
        (
            WheelParams {
                friction_max: f64::NAN,
                ..UAV
            },
            "frictionMax = NaN must be positive and finite",
        ),
        (
            WheelParams {
                cornering_stiffness: 0.0,
                ..UAV
            },
            "corneringStiffness = 0 1/rad must be positive and finite",
        ),
        (
            WheelParams {
                slip_speed_floor: 0.0,
                ..UAV
            },
            "slipSpeedFloor = 0 m/s must be positive and finite",
        ),
        (
            WheelParams {
                bearing_damping: -1e-3,
                ..UAV
            },
            "bearingDamping = -0.001 N.m.s/rad must be zero or positive and finite: a bearing takes energy out",
        ),
        (
            WheelParams {
                initial_spin: -5.0,
                ..UAV
            },
            "initialSpin = -5 rad/s must be zero or positive and finite",
        ),
    ];
    for (p, words) in cases {
        let e = RollingWheel::new(p).unwrap_err();
        assert!(e.message.contains(words), "{words}: {}", e.message);
    }
    assert!(RollingWheel::new(UAV).is_ok());
}
