//! The exported C functions called in-process, as a host calls them: the
//! outputs against the model core and against the load-driven gear, the
//! conditions (told once per episode, never a warning status), parameter and
//! input checks, tunable and fixed parameters.
mod common;

use common::{flags, Fmu, Shape};
use gear_stroke::export::*;
use gear_stroke::types::*;
use gear_stroke::vars::{Var, Variable, VARIABLES};
use landing_gear_model::{ForceLaw, Gear, Params, StrokeOutputs};

fn assert_close(a: f64, b: f64, rel: f64, what: &str) {
    assert!(
        (a - b).abs() <= rel * b.abs().max(1e-12),
        "{what}: {a} vs {b}"
    );
}

/// The FMU's outputs, as the host reads them, in the model core's struct (through the
/// FMU's output map).
fn read_outputs(f: &Fmu) -> StrokeOutputs {
    use gear_stroke::model::outputs;
    let [contact, snap_through, bottomed] = flags(f);
    let mut o = StrokeOutputs {
        contact,
        snap_through,
        bottomed,
        ..StrokeOutputs::default()
    };
    outputs::set_values(&mut o, std::array::from_fn(|i| f.get(outputs::VARS[i])));
    o
}

#[test]
fn instantiate_refuses_what_it_cannot_run_and_says_why() {
    fmi_testing::check_instantiation::<gear_stroke::GearStroke>();
}

#[test]
fn initialized_with_the_defaults_the_wheel_is_just_off_the_ground() {
    let f = Fmu::initialized();
    let gear = Shape::NOMINAL.gear();
    assert_eq!(read_outputs(&f), gear.evaluate(0.0, 0.0));
    assert_eq!(f.get(Var::Force), 0.0);
    assert_eq!(flags(&f), [false; 3]);
    assert_eq!(f.get(Var::SpringLength), 0.24, "L = L0 unloaded");
    assert_eq!(f.get(Var::Capacity), gear.capacity());
    assert_eq!(f.get(Var::StrokeAtCapacity), gear.stroke_at_capacity());
    assert_eq!(f.get(Var::Travel), gear.travel());
    // docs/model.md: peak at 182.05 mm, links flat at 554.26 mm, 3580.9 N.
    assert_close(f.get(Var::StrokeAtCapacity), 0.18205, 1e-4, "peak");
    assert_close(f.get(Var::Travel), 0.55426, 1e-5, "travel");
    assert_close(f.get(Var::Capacity), 3580.9, 1e-5, "capacity");
    for v in VARIABLES {
        if let gear_stroke::vars::Start::Real(x) = v.start {
            assert_eq!(f.get(v.var), x, "{}", v.name);
        }
    }
    assert_eq!(f.take_log().len(), 0, "nothing to tell: no contact");
}

#[test]
fn every_output_is_the_model_cores_at_the_stroke_and_rate() {
    for shape in [
        Shape::NOMINAL,
        Shape {
            c_d: 3000.0,
            ..Shape::NOMINAL
        },
        Shape {
            a: 0.2,
            b: 0.4,
            l0: 0.35,
            law: ForceLaw::Paper,
            c_d: 800.0,
            ..Shape::NOMINAL
        },
    ] {
        let f = shape.cs();
        let gear = shape.gear();
        let travel = gear.travel();
        let mut t = 0.0;
        for i in 0..=120 {
            // From off the ground through the peak to the stop, compressing and rebounding.
            let x = -0.02 + (travel + 0.04) * f64::from(i) / 120.0;
            let rate = if i % 2 == 0 { 0.7 } else { -0.4 };
            assert_eq!(f.set(Var::Stroke, x), fmi2OK);
            assert_eq!(f.set(Var::StrokeRate, rate), fmi2OK);
            assert_eq!(f.step(t, 1e-3), fmi2OK);
            t += 1e-3;
            assert_eq!(
                read_outputs(&f),
                gear.evaluate(x, rate),
                "{shape:?} x = {x}"
            );
        }
    }
}

/// The check: the stroke-driven FMU at the load-driven gear's deflection for a load W
/// gives back W, from 2.5 % to 97.5 % of the capacity, under both laws, for b = 1.5a and for
/// gears with b != 1.5a. The load-driven side is the model core's equilibrium solver.
#[test]
fn at_the_load_driven_deflection_the_force_is_the_load() {
    let shapes = [
        (0.2, 0.3, 0.24),
        (0.2, 0.4, 0.35),
        (0.3, 0.2, 0.25),
        (0.1, 0.25, 0.2),
    ];
    for law in [ForceLaw::Exact, ForceLaw::Paper] {
        for (a, b, l0) in shapes {
            let load_driven = Gear::new(Params {
                a,
                b,
                l0,
                k_s: 1e5,
                law,
            })
            .unwrap();
            let f = Shape {
                a,
                b,
                l0,
                law,
                c_d: 0.0,
                ..Shape::NOMINAL
            }
            .cs();
            let cap = load_driven.capacity();
            assert_close(f.get(Var::Capacity), cap, 1e-12, "capacity");
            assert_close(
                f.get(Var::StrokeAtCapacity),
                load_driven.at_capacity().deflection,
                1e-7,
                "strokeAtCapacity",
            );
            let mut worst = 0.0_f64;
            let mut t = 0.0;
            for i in 1..=39 {
                let w = cap * f64::from(i) * 0.025;
                let s = load_driven.solve(w, None).unwrap().state;
                assert_eq!(f.set(Var::Stroke, s.deflection), fmi2OK);
                assert_eq!(f.step(t, 0.01), fmi2OK);
                t += 0.01;
                worst = worst.max((f.get(Var::Force) / w - 1.0).abs());
                let what = format!("{law:?} ({a}, {b}, {l0}) W = {w}");
                assert_close(f.get(Var::Stiffness), s.stiffness, 1e-6, &what);
                assert_close(f.get(Var::Alpha), s.alpha, 1e-9, &what);
                assert_close(f.get(Var::Theta3), s.theta3, 1e-9, &what);
                assert_close(f.get(Var::SpringForce), s.spring_force, 1e-9, &what);
                assert_eq!(flags(&f), [true, false, false], "{what}");
            }
            assert!(
                worst <= 1e-9,
                "{law:?} ({a}, {b}, {l0}): |force/W - 1| = {worst:e}"
            );
        }
    }
}

/// The messages of one run, split by status, and every status the calls returned.
fn ramp(f: &Fmu, strokes: &[f64], rate: f64, h: f64) -> (Vec<common::Message>, fmi2Status) {
    let mut worst = fmi2OK;
    let mut events = Vec::new();
    let mut t = 0.0;
    for &x in strokes {
        worst = worst.max(f.set(Var::Stroke, x));
        worst = worst.max(f.set(Var::StrokeRate, rate));
        worst = worst.max(f.step(t, h));
        t += h;
        let force = f.get(Var::Force);
        assert!(force.is_finite(), "stroke {x} m: force {force} N");
        events.extend(f.take_log());
    }
    (events, worst)
}

#[test]
fn contact_snap_through_and_bottoming_are_told_once_each_and_never_as_a_warning() {
    let f = Fmu::initialized();
    let travel = f.get(Var::Travel);
    let top = travel + 0.02;
    let n = 400;
    let mut strokes: Vec<f64> = (0..=n)
        .map(|i| -0.02 + (top + 0.02) * f64::from(i) / f64::from(n))
        .collect();
    let back: Vec<f64> = strokes.iter().rev().copied().collect();
    strokes.extend(back);
    // Twice through, so the second landing is told again.
    let twice: Vec<f64> = strokes.iter().chain(strokes.iter()).copied().collect();
    let (log, worst) = ramp(&f, &twice, 0.0, 1e-3);
    assert_eq!(worst, fmi2OK, "no master stops: {log:?}");
    let said: Vec<(fmi2Status, &str, &str)> = log
        .iter()
        .map(|m| {
            let what = m.raw.split(": ").nth(2).unwrap_or("");
            (m.status, m.category.as_str(), what)
        })
        .collect();
    let episode = [
        (fmi2OK, "logEvents", "contact begins"),
        (fmi2Warning, "logEvents", "snap-through begins"),
        (fmi2Warning, "logEvents", "bottomed begins"),
        (fmi2OK, "logEvents", "bottomed ends"),
        (fmi2OK, "logEvents", "snap-through ends"),
        (fmi2OK, "logEvents", "contact ends"),
    ];
    assert_eq!(said.len(), 12, "{log:?}");
    for (got, want) in said.iter().zip(episode.iter().chain(episode.iter())) {
        assert_eq!((got.0, got.1), (want.0, want.1), "{log:?}");
        assert!(
            got.2.starts_with(want.2),
            "{} does not start with {}",
            got.2,
            want.2
        );
    }
    // The messages say where: "fmi2DoStep: t = ... s: snap-through begins: stroke = ... m is past
    // the peak at strokeAtCapacity = 0.182049 m (capacity 3580.9... N)".
    let snap = &log[1].raw;
    assert!(snap.starts_with("fmi2DoStep: t = "), "{snap}");
    assert!(snap.contains("strokeAtCapacity = 0.182049 m"), "{snap}");
    assert!(
        log[2].raw.contains("k_stop = 10000000 N/m"),
        "{}",
        log[2].raw
    );
    assert!(
        log[2].raw.contains("end of travel at 0.554256 m"),
        "{}",
        log[2].raw
    );
}

#[test]
fn a_step_across_three_limits_tells_them_in_one_message() {
    let f = Fmu::initialized();
    assert_eq!(f.set(Var::Stroke, 0.6), fmi2OK);
    assert_eq!(f.step(0.0, 0.5), fmi2OK);
    let log = f.take_log();
    assert_eq!(log.len(), 1, "{log:?}");
    let m = &log[0];
    assert_eq!((m.status, m.category.as_str()), (fmi2Warning, "logEvents"));
    assert!(
        m.raw.starts_with("fmi2DoStep: t = 0.5 s: contact begins"),
        "{}",
        m.raw
    );
    assert!(m.raw.contains("; snap-through begins") && m.raw.contains("; bottomed begins"));
    assert_eq!(flags(&f), [true; 3]);
    // On the stop: the frozen linkage's force plus k_stop (x - travel).
    let gear = Shape::NOMINAL.gear();
    let end = gear.evaluate(gear.travel(), 0.0);
    assert_close(
        f.get(Var::Force),
        end.force + 1e7 * (0.6 - gear.travel()),
        1e-12,
        "force on the stop",
    );
    assert_eq!(f.get(Var::Stiffness), 1e7);
    assert_eq!(f.get(Var::Alpha), 0.0);
    assert_eq!(f.set(Var::Stroke, -0.1), fmi2OK);
    assert_eq!(f.step(0.5, 0.5), fmi2OK);
    let m = f.last();
    assert_eq!(m.status, fmi2OK);
    assert!(
        m.raw.contains("contact ends")
            && m.raw.contains("snap-through ends")
            && m.raw.contains("bottomed ends"),
        "{}",
        m.raw
    );
}

#[test]
fn a_damper_pulling_on_rebound_lifts_the_wheel_off_and_contact_ends() {
    let shape = Shape {
        c_d: 20000.0,
        ..Shape::NOMINAL
    };
    let f = shape.cs();
    assert_eq!(f.set(Var::Stroke, 0.05), fmi2OK);
    assert_eq!(f.step(0.0, 0.01), fmi2OK);
    assert!(f.last().raw.contains("contact begins"));
    let pushing = f.get(Var::Force);
    assert!(pushing > 0.0);
    assert_eq!(f.set(Var::StrokeRate, -3.0), fmi2OK);
    assert_eq!(f.step(0.01, 0.01), fmi2OK);
    assert_eq!(f.get(Var::Force), 0.0, "the ground does not pull");
    assert_eq!((f.get(Var::Stiffness), f.get(Var::Damping)), (0.0, 0.0));
    assert!(f.get(Var::SpringForce) + f.get(Var::DamperForce) < 0.0);
    assert_eq!(
        flags(&f),
        [false, false, false],
        "the stroke is positive, but W <= 0: the wheel is in the air"
    );
    let log = f.take_log();
    assert_eq!(log.len(), 1, "{log:?}");
    assert!(log[0].raw.contains("contact ends"), "{log:?}");
    // Compressing again, the wheel is back on the ground.
    assert_eq!(f.set(Var::StrokeRate, 0.5), fmi2OK);
    assert_eq!(f.step(0.02, 0.01), fmi2OK);
    assert_eq!(flags(&f), [true, false, false]);
    assert!(f.last().raw.contains("contact begins"));
}

#[test]
fn a_gear_without_a_peak_never_snaps_through() {
    // Exact law, a = 0.2, b = 0.6, L0 = 0.68: the load-driven FMU refuses it (no peak before
    // the links lie flat); here the capacity is the force at the end of travel.
    let shape = Shape {
        a: 0.2,
        b: 0.6,
        l0: 0.68,
        ..Shape::NOMINAL
    };
    let f = shape.cs();
    let travel = f.get(Var::Travel);
    assert_eq!(f.get(Var::StrokeAtCapacity), travel);
    let strokes: Vec<f64> = (0..=200)
        .map(|i| (travel + 0.01) * f64::from(i) / 200.0)
        .collect();
    let (log, worst) = ramp(&f, &strokes, 0.0, 1e-3);
    assert_eq!(worst, fmi2OK);
    assert!(
        log.iter().all(|m| !m.raw.contains("snap-through")),
        "{log:?}"
    );
    assert_eq!(log.len(), 2, "contact, then bottomed: {log:?}");
    assert_eq!(flags(&f), [true, false, true]);
    let me = shape.me();
    assert_eq!(
        common::event_indicators(&me)[1],
        -1.0 - gear_stroke::model::FLAG_HYSTERESIS
    );
}

#[test]
fn parameters_are_checked_at_initialization_with_the_variable_and_bound_named() {
    for (var, value, words) in [
        (Var::L0, 0.4, "L0 = 0.4 m must be less than b + a/2 = 0.4 m"),
        (Var::L0, 0.1, "L0 = 0.1 m must be at least b - a/2 = 0.2 m"),
        (Var::B, 0.1, "b = 0.1 m must be greater than a/2 = 0.1 m"),
    ] {
        let f = Fmu::new();
        assert_eq!(
            f.set(var, value),
            fmi2OK,
            "{words}: checked at initialization"
        );
        assert_eq!(f.init(), fmi2Error, "{words}");
        let m = f.last();
        assert!(
            m.raw
                .starts_with(&format!("fmi2ExitInitializationMode: {words}")),
            "{} does not start with {words}",
            m.raw
        );
    }
    for (var, value, words) in [
        (
            Var::KS,
            0.0,
            "k_s = 0 N/m is below its minimum 2.2250738585072014e-308: it must be positive",
        ),
        (Var::CD, -1.0, "c_d = -1 N.s/m is below its minimum 0"),
        (Var::Stroke, f64::NAN, "stroke = NaN is not a finite number"),
        (
            Var::StrokeRate,
            f64::INFINITY,
            "strokeRate = inf is not a finite number",
        ),
    ] {
        let f = Fmu::initialized();
        assert_eq!(f.set(Var::Stroke, 0.1), fmi2OK);
        let before = f.get(Var::Force);
        assert_eq!(f.set(var, value), fmi2Error, "{words}");
        let m = f.last();
        assert!(m.raw.contains(words), "{} does not say {words}", m.raw);
        assert_eq!(f.get(Var::Force), before, "outputs keep their values");
    }
    // Fixed parameters are checked when they are set, before initialization.
    for (var, value, words) in [
        (
            Var::KStop,
            -5.0,
            "k_stop = -5 N/m is below its minimum 2.2250738585072014e-308: it must be positive",
        ),
        (
            Var::A,
            -0.2,
            "a = -0.2 m is below its minimum 2.2250738585072014e-308: it must be positive",
        ),
    ] {
        let f = Fmu::new();
        assert_eq!(f.set(var, value), fmi2Error, "{words}");
        assert!(f.last().raw.contains(words), "{words}");
    }
    let f = Fmu::new();
    assert_eq!(f.set_int(Var::ForceLaw, 3), fmi2Error);
    assert!(f.last().raw.contains("forceLaw = 3 must be 1"));
}

#[test]
fn the_geometry_the_law_and_the_stop_are_fixed_k_s_and_c_d_are_tunable() {
    for var in [Var::A, Var::B, Var::L0, Var::KStop] {
        let f = Fmu::initialized();
        assert_eq!(f.set(var, 0.25), fmi2Error);
        let words = format!("{} is a fixed parameter", var.name());
        assert!(f.last().raw.contains(&words), "{words}");
    }
    let f = Fmu::initialized();
    assert_eq!(f.set_int(Var::ForceLaw, 2), fmi2Error);
    for var in [Var::Force, Var::Capacity, Var::Travel] {
        let f = Fmu::initialized();
        assert_eq!(f.set(var, 1.0), fmi2Error);
        assert!(f.last().raw.contains("cannot be set"));
    }
    let f = Fmu::initialized();
    let c0 = f.get(Var::Capacity);
    let (x, rate) = (0.1, 0.5);
    assert_eq!(f.set(Var::Stroke, x), fmi2OK);
    assert_eq!(f.set(Var::StrokeRate, rate), fmi2OK);
    assert_eq!(f.set(Var::KS, 2e5), fmi2OK);
    assert_eq!(f.set(Var::CD, 1500.0), fmi2OK);
    assert_eq!(f.step(0.0, 0.1), fmi2OK);
    assert_close(
        f.get(Var::Capacity),
        2.0 * c0,
        1e-12,
        "capacity is proportional to k_s",
    );
    let tuned = landing_gear_model::StrokeGear::new(landing_gear_model::StrokeParams {
        k_s: 2e5,
        c_d: 1500.0,
        ..landing_gear_model::StrokeParams::NOMINAL
    })
    .unwrap();
    assert_eq!(read_outputs(&f), tuned.evaluate(x, rate));
    assert!(f.get(Var::Damping) > 0.0 && f.get(Var::DamperForce) > 0.0);
    // Read back as set, and in force after a reset only as the defaults.
    assert_eq!((f.get(Var::KS), f.get(Var::CD)), (2e5, 1500.0));
    assert_eq!(unsafe { fmi2Reset(f.c) }, fmi2OK);
    assert_eq!(f.init(), fmi2OK);
    assert_eq!(
        (f.get(Var::KS), f.get(Var::CD), f.get(Var::Stroke)),
        (1e5, 0.0, 0.0)
    );
}

#[test]
fn forces_that_overflow_are_an_error_not_an_infinity() {
    let f = Shape {
        c_d: 1e10,
        ..Shape::NOMINAL
    }
    .cs();
    assert_eq!(f.set(Var::Stroke, 0.1), fmi2OK);
    assert_eq!(f.set(Var::StrokeRate, 1e300), fmi2OK);
    assert_eq!(f.step(0.0, 0.1), fmi2Error);
    let m = f.last();
    assert!(
        m.raw.contains("overflow") && m.raw.contains("damperForce"),
        "{}",
        m.raw
    );
    // A large but finite stroke on the stop is a large finite force.
    let f = Fmu::initialized();
    assert_eq!(f.set(Var::Stroke, 1e290), fmi2OK);
    assert_eq!(f.step(0.0, 0.1), fmi2OK);
    assert_close(f.get(Var::Force), 1e297, 1e-12, "k_stop x");
}

#[test]
fn instances_are_independent_across_threads() {
    let handles: Vec<_> = (0..4)
        .map(|k| {
            std::thread::spawn(move || {
                let shape = Shape {
                    c_d: 1000.0 * f64::from(k),
                    ..Shape::NOMINAL
                };
                let f = shape.cs();
                let gear = shape.gear();
                for i in 0..300 {
                    let x = 0.002 * f64::from(i % 150);
                    let rate = 0.1 * f64::from(k);
                    f.set(Var::Stroke, x);
                    f.set(Var::StrokeRate, rate);
                    assert_eq!(f.step(f64::from(i) * 0.01, 0.01), fmi2OK);
                    assert_eq!(f.get(Var::Force), gear.evaluate(x, rate).force);
                }
            })
        })
        .collect();
    for h in handles {
        h.join().unwrap();
    }
}

/// fmi2DoStep's arguments, states, NULL and foreign instances, value references,
/// status queries, debug logging: the layer's, for this FMU.
#[test]
fn the_layers_call_checks_hold() {
    fmi_testing::check_calls::<gear_stroke::GearStroke>();
}
