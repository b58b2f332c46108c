//! The strut mode of the stroke-driven gear, the lift-off of the one-sided gear, and the
//! two-mass drop test (wheel and tyre): against closed forms, quadrature, an independent
//! Runge-Kutta and the load-driven gear.

use landing_gear_model::{
    DropRig, Gear, Params, RigParams, RigState, StrokeGear, StrokeParams, Wheel, WheelState,
};

fn gear(c_d: f64) -> StrokeGear {
    StrokeGear::new(StrokeParams {
        c_d,
        ..StrokeParams::NOMINAL
    })
    .unwrap()
}

fn strut(c_d: f64) -> StrokeGear {
    gear(c_d).with_strut_only(true)
}

#[test]
fn contact_is_false_where_the_damper_lifts_the_massless_wheel() {
    let g = gear(3000.0);
    // Fast rebound at a small stroke: W < 0.
    let (x, xdot) = (0.01, -2.0);
    assert!(g.linkage_force(x, xdot) < 0.0);
    let o = g.evaluate(x, xdot);
    assert_eq!(o.force, 0.0);
    assert!(!o.contact, "stroke > 0 but W <= 0 is in the air");
    // Compressing: W > 0, in contact; on the stop always.
    assert!(g.evaluate(x, 0.5).contact);
    assert!(g.evaluate(g.travel() + 1e-3, -2.0).contact);
    // The lift-off indicator is W itself inside the travel, continuous at x = 0.
    let w = g.evaluate(x, 0.5).force;
    assert_eq!(g.linkage_force(x, 0.5), w);
    let near = g.linkage_force(1e-12, 0.5);
    assert!((g.linkage_force(0.0, 0.5) - near).abs() < 1e-6 * near.abs());
}

#[test]
fn the_default_gear_is_unchanged_by_the_strut_option() {
    let g = gear(1000.0);
    let s = g.with_strut_only(false);
    for x in [-0.01, 0.0, 0.02, 0.1, 0.3, 0.6] {
        for xdot in [-3.0, 0.0, 2.0] {
            assert_eq!(g.evaluate(x, xdot), s.evaluate(x, xdot));
        }
    }
}

#[test]
fn the_strut_is_two_sided_with_a_top_out_stop() {
    let s = strut(3000.0);
    let k_stop = s.params().k_stop;
    // Below x = 0: the stop alone, no damper.
    let o = s.evaluate(-1e-3, -5.0);
    assert_eq!(o.force, k_stop * -1e-3);
    assert_eq!((o.stiffness, o.damping), (k_stop, 0.0));
    assert!(o.contact);
    assert_eq!(o.alpha, gear(3000.0).evaluate(-1e-3, 0.0).alpha);
    // x = 0: no force, no contact.
    let o = s.evaluate(0.0, -1.0);
    assert_eq!(o.force, 0.0);
    assert!(!o.contact);
    // Inside the travel: W of either sign, with the damper's derivatives.
    let (x, xdot) = (0.01, -2.0);
    let w = s.linkage_force(x, xdot);
    let o = s.evaluate(x, xdot);
    assert!(w < 0.0);
    assert_eq!(o.force, w);
    assert!(o.contact);
    let g0 = gear(3000.0).evaluate(x, 0.0);
    // W = k_s (L - L0) G + c_d G^2 xdot: the damping is c_d G^2 at every rate.
    let damping_static = gear(3000.0).evaluate(x, 0.5).damping;
    assert!((o.damping - damping_static).abs() < 1e-9 * damping_static);
    assert!((o.force - (g0.force + o.damping * xdot)).abs() < 1e-9 * g0.force);
    // The partials agree with central differences on both sides of x = 0.
    for (x, xdot) in [(-2e-3, -1.0), (0.01, -2.0), (0.05, 1.0)] {
        let p = s.partials(x, xdot);
        let dx = 1e-7;
        let fd = (s.evaluate(x + dx, xdot).force - s.evaluate(x - dx, xdot).force) / (2.0 * dx);
        assert!(
            (p.force.stroke - fd).abs() <= 1e-5 * fd.abs().max(1.0),
            "{x}: {fd} {:?}",
            p.force
        );
        let dv = 1e-6;
        let fv = (s.evaluate(x, xdot + dv).force - s.evaluate(x, xdot - dv).force) / (2.0 * dv);
        assert!(
            (p.force.stroke_rate - fv).abs() <= 1e-6 * fv.abs().max(1.0),
            "{x}: {fv}"
        );
    }
}

#[test]
fn the_strut_work_includes_the_top_out_stop() {
    let s = strut(0.0);
    // Quadrature of the static force from 0 to x (Simpson), against work(x).
    let simpson = |x: f64| {
        let n = 2000;
        let h = x / f64::from(n);
        let f = |y: f64| s.evaluate(y, 0.0).force;
        let mut sum = f(0.0) + f(x);
        for i in 1..n {
            sum += f(h * f64::from(i)) * if i % 2 == 1 { 4.0 } else { 2.0 };
        }
        sum * h / 3.0
    };
    for x in [-5e-3, -1e-4, 0.03, 0.1] {
        let want = simpson(x);
        assert!(
            (s.work(x) - want).abs() <= 1e-9 * want.abs(),
            "{x}: {} {want}",
            s.work(x)
        );
    }
    assert_eq!(gear(0.0).work(-5e-3), 0.0);
}

fn two_mass(wheel: Wheel, lift_factor: f64) -> DropRig {
    DropRig::with_wheel(
        RigParams {
            lift_factor,
            ..RigParams::NOMINAL
        },
        wheel,
    )
    .unwrap()
}

#[test]
fn a_wheel_without_a_tyre_is_refused_naming_both() {
    let err = DropRig::with_wheel(
        RigParams::NOMINAL,
        Wheel {
            tyre_stiffness: 0.0,
            ..Wheel::EXAMPLE
        },
    )
    .unwrap_err();
    assert_eq!(err.parameter, "tyreStiffness");
    assert!(err.message.contains("wheelMass"), "{}", err.message);
    // Without a wheel the tyre is unused.
    let rig = DropRig::with_wheel(
        RigParams::NOMINAL,
        Wheel {
            tyre_stiffness: 0.0,
            ..Wheel::NONE
        },
    );
    assert!(rig.is_ok());
    for bad in [
        Wheel {
            mass: -1.0,
            ..Wheel::EXAMPLE
        },
        Wheel {
            tyre_damping: -1.0,
            ..Wheel::EXAMPLE
        },
    ] {
        assert!(DropRig::with_wheel(RigParams::NOMINAL, bad).is_err());
    }
}

#[test]
fn without_a_wheel_the_rig_is_the_single_mass_rig() {
    let r = DropRig::new(RigParams::NOMINAL).unwrap();
    assert!(!r.has_wheel());
    let w = r.initial_wheel_state();
    assert_eq!(w, WheelState::default());
    let s = RigState { z: -0.03, v: 1.2 };
    let o = r.outputs(&s, &w, 800.0);
    assert_eq!((o.stroke, o.stroke_rate), (0.03, -1.2));
    assert_eq!(o.tyre_force, 800.0);
    assert_eq!(o.tyre_deflection, 0.0);
    assert_eq!(r.wheel_step(&w, 1e-3, 800.0, 10.0), w);
}

#[test]
fn the_inertia_load_factor_adds_the_lift() {
    // Without a wheel n = F/(m g) + lambda, bit for bit the single-mass expression.
    let r = two_mass(Wheel::NONE, 0.667);
    let o = r.outputs(&RigState { z: 0.0, v: 0.0 }, &WheelState::default(), 1962.0);
    // 1962 N on 40 kg at 9.81 m/s2 is 5 g.
    assert!((o.load_factor - 5.0).abs() < 1e-12);
    assert_eq!(o.inertia_load_factor, 1962.0 / (40.0 * 9.81) + 0.667);
    assert_eq!(o.ground_load_factor, o.load_factor);
    // With a wheel the lift device carries lambda (m1 + m2) g on the carriage m1:
    // n = (F_s + lambda (m1 + m2) g) / (m1 g), and the ground reaction is F_t / ((m1 + m2) g).
    for lambda in [0.667, 1.0] {
        let r = two_mass(Wheel::EXAMPLE, lambda);
        let wheel = WheelState { z: -0.01, v: 0.0 };
        let o = r.outputs(&RigState { z: 0.0, v: 0.0 }, &wheel, 1962.0);
        let want = (1962.0 + lambda * 41.0 * 9.81) / (40.0 * 9.81);
        assert!((o.inertia_load_factor - want).abs() < 1e-14, "{lambda}");
        // 1.5e5 N/m over 10 mm under 41 kg
        assert!((o.ground_load_factor - 1500.0 / (41.0 * 9.81)).abs() < 1e-14);
    }
}

#[test]
fn the_lift_carries_the_dropped_weight_of_both_masses() {
    // In the air the wheel hangs on the top-out stop: the strut's force is internal, so the
    // centre of mass of carriage and wheel falls at g (1 - lambda), the closed form
    // d - v0 t - g (1 - lambda) t^2 / 2, whatever the stop's ringing.
    let s = strut(0.0);
    let (lambda, d, v0, m1, m2, g) = (0.667, 0.5, 2.0, 40.0, 1.0, 9.81);
    let r = DropRig::with_wheel(
        RigParams {
            lift_factor: lambda,
            drop_height: d,
            sink_speed: v0,
            ..RigParams::NOMINAL
        },
        Wheel::EXAMPLE,
    )
    .unwrap();
    let (mut st, mut w) = (r.initial_state(), r.initial_wheel_state());
    let h = 1e-6;
    let steps = 50_000; // 0.05 s: still in the air
    let mut ext = 0.0_f64;
    for _ in 0..steps {
        let o = r.outputs(&st, &w, 0.0);
        let force = s.evaluate(o.stroke, o.stroke_rate).force;
        ext = ext.min(o.stroke);
        (st, w) = (r.step(&st, h, force, 0.0), r.wheel_step(&w, h, force, 0.0));
    }
    assert!(w.z > 0.0, "still in the air");
    assert!(ext < 0.0, "the wheel hangs on the top-out stop: {ext}");
    let t = h * f64::from(steps);
    let centre = (m1 * st.z + m2 * w.z) / (m1 + m2);
    let want = d - v0 * t - 0.5 * g * (1.0 - lambda) * t * t;
    assert!((centre - want).abs() < 1e-9, "{centre} {want}");
    // The carriage alone would rise under a lift of the whole weight: lambda = 1 and the
    // centre of mass keeps its speed.
    let r1 = two_mass(Wheel::EXAMPLE, 1.0);
    let d1 = r1.derivatives(&r1.initial_state(), 0.0);
    assert!((d1.dv_dt - 9.81 * 1.0 / 40.0).abs() < 1e-14, "{}", d1.dv_dt);
}

#[test]
fn undamped_with_the_lift_the_energy_of_the_contract_holds() {
    // The contract's energy, written here from the parameters (not the rig's output):
    // 1/2 m1 v^2 + (m1 g - lambda (m1 + m2) g) z + 1/2 m2 vw^2 + m2 g zw + 1/2 k_t d^2 + E_strut.
    let s = strut(0.0);
    let (lambda, m1, m2, g, k_t) = (0.667, 40.0, 1.0, 9.81, 1.5e5);
    let r = two_mass(Wheel::EXAMPLE, lambda);
    let energy = |st: &RigState, w: &WheelState| {
        let d = (-w.z).max(0.0);
        0.5 * m1 * st.v * st.v
            + (m1 * g - lambda * (m1 + m2) * g) * st.z
            + 0.5 * m2 * w.v * w.v
            + m2 * g * w.z
            + 0.5 * k_t * d * d
            + s.work(w.z - st.z)
    };
    let drift = |h: f64| {
        let (mut st, mut w) = (r.initial_state(), r.initial_wheel_state());
        let e0 = energy(&st, &w);
        let mut drift = 0.0_f64;
        for _ in 0..(0.12 / h).round() as u32 {
            let o = r.outputs(&st, &w, 0.0);
            let force = s.evaluate(o.stroke, o.stroke_rate).force;
            (st, w) = (r.step(&st, h, force, 0.0), r.wheel_step(&w, h, force, 0.0));
            drift = drift.max((energy(&st, &w) - e0).abs());
        }
        drift
    };
    let d = [drift(2e-5), drift(1e-5)];
    assert!(d[1] < 0.4, "{d:?}");
    assert!(
        (1.7..=2.3).contains(&(d[0] / d[1])),
        "first order in h: {d:?}"
    );
}

#[test]
fn the_wheel_step_follows_the_closed_forms() {
    let r = two_mass(Wheel::EXAMPLE, 0.0);
    let (k_t, m2, g) = (1.5e5, 1.0, 9.81);
    // In the air under a constant strut force: a parabola.
    let w = WheelState { z: 0.05, v: -1.0 };
    let f = 3.0;
    let t = 0.01;
    let end = r.wheel_step(&w, t, f, 0.0);
    let a = -f / m2 - g;
    assert!((end.z - (0.05 - t + 0.5 * a * t * t)).abs() < 1e-14);
    // On the undamped tyre under a constant force: a harmonic oscillation about
    // d* = (F + m2 g)/k_t.
    let w = WheelState { z: 0.0, v: -1.0 };
    let f = 200.0;
    let omega = (k_t / m2).sqrt();
    let z_eq = -(f + m2 * g) / k_t;
    let t = 0.005; // within the first compression (half period 8.1 ms)
    let mut s = w;
    for _ in 0..500 {
        s = r.wheel_step(&s, t / 500.0, f, 0.0);
    }
    let want = z_eq + (0.0 - z_eq) * (omega * t).cos() + (-1.0) / omega * (omega * t).sin();
    assert!((s.z - want).abs() < 1e-9, "{} {want}", s.z);
    // The tyre force is k_t d, and the energy of the wheel plus tyre follows the work of the
    // strut force.
    let o = r.outputs(&RigState { z: 1.0, v: 0.0 }, &s, f);
    assert!((o.tyre_force - k_t * -s.z).abs() < 1e-9);
    assert_eq!(o.tyre_deflection, -s.z);
}

/// The two-mass landing with the strut, co-simulated with the force held over each step
/// (zero-order hold, as the reference master does). Returns the largest drift of the
/// contract's energy, the largest stroke, and the final state.
fn cosimulate(
    strut: &StrokeGear,
    r: &DropRig,
    h: f64,
    t_end: f64,
) -> (f64, f64, RigState, WheelState, f64) {
    let (mut s, mut w) = (r.initial_state(), r.initial_wheel_state());
    let total = |s: &RigState, w: &WheelState| {
        let o = r.outputs(s, w, 0.0);
        o.energy + strut.work(o.stroke)
    };
    let e0 = total(&s, &w);
    let (mut drift, mut x_max) = (0.0_f64, 0.0_f64);
    let mut force = 0.0;
    for _ in 0..(t_end / h).round() as u32 {
        let o = r.outputs(&s, &w, 0.0);
        force = strut.evaluate(o.stroke, o.stroke_rate).force;
        (s, w) = (r.step(&s, h, force, 0.0), r.wheel_step(&w, h, force, 0.0));
        x_max = x_max.max(r.outputs(&s, &w, 0.0).stroke);
        drift = drift.max((total(&s, &w) - e0).abs());
    }
    (drift, x_max, s, w, force)
}

#[test]
fn undamped_the_two_mass_energy_holds_to_first_order_in_the_step() {
    let s = strut(0.0);
    let r = two_mass(Wheel::EXAMPLE, 0.0);
    let drift = |h: f64| cosimulate(&s, &r, h, 0.12).0;
    let d = [drift(4e-5), drift(2e-5), drift(1e-5)];
    // 1e-5 s: below 0.5 % of the 80 J at touchdown.
    assert!(d[2] < 0.4, "{d:?}");
    for pair in d.windows(2) {
        let ratio = pair[0] / pair[1];
        assert!((1.7..=2.3).contains(&ratio), "{d:?}");
    }
}

#[test]
fn damped_the_two_mass_rig_settles_where_the_load_driven_gear_does() {
    let lambda = 0.3;
    let s = strut(3000.0);
    let r = DropRig::with_wheel(
        RigParams {
            lift_factor: lambda,
            ..RigParams::NOMINAL
        },
        Wheel {
            tyre_damping: 50.0,
            ..Wheel::EXAMPLE
        },
    )
    .unwrap();
    let (_, _, state, wheel, force) = cosimulate(&s, &r, 1e-5, 3.0);
    let o = r.outputs(&state, &wheel, force);
    let (m1, m2, g) = (40.0, 1.0, 9.81);
    // The lift carries lambda (m1 + m2) g of the carriage's weight m1 g.
    let load = (m1 - lambda * (m1 + m2)) * g;
    let deflection = Gear::new(Params::NOMINAL)
        .unwrap()
        .solve(load, None)
        .unwrap()
        .state
        .deflection;
    assert!(
        (o.stroke - deflection).abs() < 1e-9,
        "{} {deflection}",
        o.stroke
    );
    assert!((force - load).abs() < 1e-6 * load, "{force} {load}");
    let tyre = (m1 + m2) * (1.0 - lambda) * g;
    assert!(
        (o.tyre_force - tyre).abs() < 1e-6 * tyre,
        "{} {tyre}",
        o.tyre_force
    );
}
