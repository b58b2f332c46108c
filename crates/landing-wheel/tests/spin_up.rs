//! The spin-up through the C API: the drag impulse of a spin-up at constant speed is the
//! momentum balance I_w v_x / r_w² at a coarse and a fine communication step and through a
//! Model Exchange integrator, the spin ends at ω r_w = v_x, the forces never exceed μ_max F_z,
//! Co-Simulation agrees with Model Exchange, also with inputs that move over the steps, and
//! the output derivatives are the outputs' rates.
mod common;

use common::{derivatives, me_with, set_rate, set_states, states, wheel_with, Fmu};
use landing_wheel::export::*;
use landing_wheel::types::*;
use landing_wheel::vars::Var;

const I: f64 = 4e-3;
const R: f64 = 0.1;
const MU: f64 = 0.8;

/// One communication point: t, spin, dragForce, sideForce, dragImpulse.
type Sample = [f64; 5];

fn sample(f: &Fmu, t: f64) -> Sample {
    [
        t,
        f.get(Var::Spin),
        f.get(Var::DragForce),
        f.get(Var::SideForce),
        f.get(Var::DragImpulse),
    ]
}

/// Co-Simulation from rest to `t_end` in steps of `h`, the inputs held.
fn co_simulate(values: &[(Var, f64)], h: f64, t_end: f64) -> Vec<Sample> {
    let f = wheel_with(values);
    let n = (t_end / h).round() as usize;
    let mut out = vec![sample(&f, 0.0)];
    for i in 0..n {
        let t = h * i as f64;
        assert_eq!(f.step(t, h), fmi2OK, "{:?}", f.take_log());
        out.push(sample(&f, t + h));
    }
    out
}

/// Classic fourth-order Runge-Kutta on the FMU's Model Exchange interface: the states through
/// fmi2SetContinuousStates, their rates from fmi2GetDerivatives, the inputs from `inputs(t)`.
fn model_exchange(
    f: &Fmu,
    dt: f64,
    t_end: f64,
    every: usize,
    inputs: impl Fn(f64) -> [f64; 3],
) -> Vec<Sample> {
    let set_inputs = |t: f64| {
        let [load, forward, side] = inputs(t);
        for (var, value) in [
            (Var::VerticalLoad, load),
            (Var::ForwardSpeed, forward),
            (Var::SideSpeed, side),
        ] {
            assert_eq!(f.set(var, value), fmi2OK);
        }
        assert_eq!(unsafe { fmi2SetTime(f.c, t) }, fmi2OK);
    };
    let rate = |t: f64, x: [f64; 2]| {
        set_inputs(t);
        assert_eq!(set_states(f, x), fmi2OK);
        derivatives(f)
    };
    let n = (t_end / dt).round() as usize;
    let mut x = states(f);
    set_inputs(0.0);
    let mut out = vec![sample(f, 0.0)];
    for i in 0..n {
        let t = dt * i as f64;
        let k1 = rate(t, x);
        let k2 = rate(
            t + dt / 2.0,
            [x[0] + dt / 2.0 * k1[0], x[1] + dt / 2.0 * k1[1]],
        );
        let k3 = rate(
            t + dt / 2.0,
            [x[0] + dt / 2.0 * k2[0], x[1] + dt / 2.0 * k2[1]],
        );
        let k4 = rate(t + dt, [x[0] + dt * k3[0], x[1] + dt * k3[1]]);
        for j in 0..2 {
            x[j] += dt / 6.0 * (k1[j] + 2.0 * k2[j] + 2.0 * k3[j] + k4[j]);
        }
        if (i + 1) % every == 0 {
            set_inputs(t + dt);
            assert_eq!(set_states(f, x), fmi2OK);
            out.push(sample(f, t + dt));
        }
    }
    out
}

/// ∫ dragForce dt by the trapezoidal rule over the samples.
fn trapezoid(samples: &[Sample]) -> f64 {
    samples
        .windows(2)
        .map(|w| 0.5 * (w[1][0] - w[0][0]) * (w[0][2] + w[1][2]))
        .sum()
}

#[test]
fn the_drag_impulse_of_a_spin_up_is_i_v_over_r_squared_at_a_coarse_and_a_fine_step() {
    for (load, v) in [(196.2, 20.0), (600.0, 35.0), (40.0, 8.0)] {
        let values = [(Var::VerticalLoad, load), (Var::ForwardSpeed, v)];
        let balance = -I * v / (R * R);
        // 0.1 s steps: the spin-up is over within the first; 1e-4 s: it takes hundreds.
        for h in [0.1, 1e-4] {
            let run = co_simulate(&values, h, 0.6);
            let last = run.last().unwrap();
            assert!(
                (last[4] - balance).abs() <= 1e-10 * balance.abs(),
                "F_z {load}, v_x {v}, h {h}: ∫F_x dt = {}, −I v / r² = {balance}",
                last[4]
            );
            assert!(
                (last[1] * R - v).abs() <= 1e-9 * v,
                "h {h}: spin {}",
                last[1]
            );
            for pair in run.windows(2) {
                let (a, b) = (pair[0], pair[1]);
                assert!(b[2].abs() <= MU * load && b[2] <= 0.0, "{b:?}");
                // The step's mean drag from the impulse: within μ_max F_z too.
                let mean = (b[4] - a[4]) / h;
                assert!(mean.abs() <= MU * load * (1.0 + 1e-9), "{mean}");
            }
            if h < 1e-3 {
                // The sampled drag integrates to the impulse output: two routes to one number.
                let sampled = trapezoid(&run);
                assert!(
                    (sampled - balance).abs() <= 1e-6 * balance.abs(),
                    "{sampled} vs {balance}"
                );
            } else {
                // At 0.1 s a master that holds each sample over the next step applies the drag
                // of a wheel at rest for a whole step: far from the spin-up's impulse, which
                // the impulse output holds.
                let held: f64 = run[..run.len() - 1].iter().map(|s| s[2] * h).sum();
                assert!((held - balance).abs() > 0.5 * balance.abs(), "{held}");
            }
        }
    }
}

#[test]
fn model_exchange_through_an_integrator_gives_the_same_impulse_and_lock() {
    let (load, v) = (196.2, 20.0);
    let f = me_with(&[]);
    let run = model_exchange(&f, 1e-4, 0.4, 10, |_| [load, v, 0.0]);
    let last = run.last().unwrap();
    let balance = -I * v / (R * R);
    assert!(
        (last[4] - balance).abs() <= 1e-9 * balance.abs(),
        "{} vs {balance}",
        last[4]
    );
    assert!((last[1] * R - v).abs() <= 1e-9 * v);
    assert!((trapezoid(&run) - balance).abs() <= 1e-5 * balance.abs());
    assert!(run.iter().all(|s| s[2].abs() <= MU * load));
}

#[test]
fn co_simulation_agrees_with_model_exchange_along_the_spin_up() {
    let (load, v, side) = (300.0, 25.0, 1.5);
    let values = [
        (Var::VerticalLoad, load),
        (Var::ForwardSpeed, v),
        (Var::SideSpeed, side),
        (Var::BearingDamping, 1e-4),
    ];
    let f = me_with(&values);
    let me = model_exchange(&f, 1e-5, 0.2, 100, |_| [load, v, side]);
    for h in [1e-3, 0.02] {
        let cs = co_simulate(&values, h, 0.2);
        let every = (h / 1e-3).round() as usize;
        for (c, m) in cs.iter().zip(me.iter().step_by(every)) {
            assert!((c[0] - m[0]).abs() < 1e-12);
            assert!(
                (c[1] - m[1]).abs() * R <= 1e-7 * v,
                "h {h}, t {}: spin {} vs {}",
                c[0],
                c[1],
                m[1]
            );
            assert!((c[2] - m[2]).abs() <= 1e-5 * load, "drag at {}", c[0]);
            assert_eq!(c[3], m[3], "the side force needs no state");
            assert!((c[4] - m[4]).abs() <= 1e-7 * I * v / (R * R));
        }
    }
}

/// A touchdown inside a communication step: the load ramps up through 0 and the airframe
/// slows, given to the Co-Simulation as input derivatives; Model Exchange takes the same lines.
#[test]
fn inputs_moving_over_the_steps_match_model_exchange() {
    let (load0, load_rate, v0, v_rate) = (-50.0, 4000.0, 24.0, -20.0);
    let inputs = move |t: f64| [load0 + load_rate * t, v0 + v_rate * t, 0.5];
    let f = me_with(&[(Var::InitialSpin, 20.0)]);
    let me = model_exchange(&f, 1e-5, 0.3, 2000, inputs);
    let cs = wheel_with(&[
        (Var::InitialSpin, 20.0),
        (Var::VerticalLoad, load0),
        (Var::ForwardSpeed, v0),
        (Var::SideSpeed, 0.5),
    ]);
    let h = 0.02;
    for (i, m) in me.iter().enumerate().skip(1) {
        let t = h * (i - 1) as f64;
        let [load, v, _] = inputs(t);
        // Setting an input drops its derivative: set both, then the slopes.
        assert_eq!(cs.set(Var::VerticalLoad, load), fmi2OK);
        assert_eq!(cs.set(Var::ForwardSpeed, v), fmi2OK);
        assert_eq!(set_rate(&cs, Var::VerticalLoad, load_rate), fmi2OK);
        assert_eq!(set_rate(&cs, Var::ForwardSpeed, v_rate), fmi2OK);
        assert_eq!(cs.step(t, h), fmi2OK);
        let c = sample(&cs, t + h);
        assert!((c[0] - m[0]).abs() < 1e-12);
        assert!(
            (c[1] - m[1]).abs() * R <= 1e-7 * v0,
            "t {}: spin {} vs {}",
            c[0],
            c[1],
            m[1]
        );
        assert!((c[4] - m[4]).abs() <= 1e-7 * I * v0 / (R * R), "t {}", c[0]);
    }
}

#[test]
fn in_the_air_the_wheel_keeps_its_spin_or_its_bearing_slows_it() {
    let c_b = 2e-4;
    for (damping, want) in [(0.0, 300.0), (c_b, 300.0 * (-c_b * 0.5 / I).exp())] {
        let f = wheel_with(&[
            (Var::InitialSpin, 300.0),
            (Var::BearingDamping, damping),
            (Var::VerticalLoad, -10.0),
        ]);
        for i in 0..5 {
            assert_eq!(f.step(0.1 * f64::from(i), 0.1), fmi2OK);
            assert_eq!((f.get(Var::DragForce), f.get(Var::SideForce)), (0.0, 0.0));
        }
        assert!(
            (f.get(Var::Spin) - want).abs() <= 1e-12 * 300.0,
            "{damping}"
        );
        assert_eq!(f.get(Var::DragImpulse), 0.0);
    }
}

/// fmi2GetRealOutputDerivatives against central differences of the outputs along the motion:
/// the states moved by their derivatives and the inputs by their input derivatives.
#[test]
fn the_output_derivatives_are_the_outputs_rates() {
    let outputs = [
        Var::DragForce,
        Var::SideForce,
        Var::Spin,
        Var::Slip,
        Var::SlipAngle,
        Var::DragImpulse,
    ];
    let values = [
        (Var::InitialSpin, 120.0),
        (Var::BearingDamping, 1e-4),
        (Var::VerticalLoad, 250.0),
        (Var::ForwardSpeed, 18.0),
        (Var::SideSpeed, 1.1),
    ];
    let rates = [900.0, -15.0, 3.0];
    let cs = wheel_with(&values);
    for (var, rate) in [Var::VerticalLoad, Var::ForwardSpeed, Var::SideSpeed]
        .into_iter()
        .zip(rates)
    {
        assert_eq!(set_rate(&cs, var, rate), fmi2OK);
    }
    let refs: Vec<u32> = outputs.iter().map(|&v| common::vr(v)).collect();
    let mut got = [f64::NAN; 6];
    let s = unsafe {
        fmi2GetRealOutputDerivatives(cs.c, refs.as_ptr(), 6, [1; 6].as_ptr(), got.as_mut_ptr())
    };
    assert_eq!(s, fmi2OK, "{:?}", cs.take_log());
    let me = me_with(&values);
    let x = states(&me);
    let dx = derivatives(&me);
    let at = |d: f64| -> Vec<f64> {
        assert_eq!(
            set_states(&me, [x[0] + d * dx[0], x[1] + d * dx[1]]),
            fmi2OK
        );
        for ((var, base), rate) in values[2..].iter().zip(rates) {
            assert_eq!(me.set(*var, base + d * rate), fmi2OK);
        }
        outputs.iter().map(|&v| me.get(v)).collect()
    };
    let d = 1e-7;
    let (up, down) = (at(d), at(-d));
    for k in 0..6 {
        let fd = (up[k] - down[k]) / (2.0 * d);
        assert!(
            (fd - got[k]).abs() <= 1e-5 * fd.abs().max(1e-3),
            "{:?}: {} vs {fd}",
            outputs[k],
            got[k]
        );
    }
}
