//! Model Exchange as an integrator drives it: a stroke ramp that crosses contact, the peak and
//! the end of travel and comes back. The Real outputs follow the stroke; the flags hold the
//! values of the last event until fmi2NewDiscreteStates, which tells the host, one message per
//! change; no call returns a warning.
mod common;

use common::{event_indicators, flags, new_discrete_states, Fmu, Shape};
use gear_stroke::export::*;
use gear_stroke::model::FLAG_HYSTERESIS;
use gear_stroke::types::*;
use gear_stroke::vars::Var;
use landing_gear_model::ForceLaw;

/// The stroke of a triangle ramp at time t: from -20 mm up to the travel + 20 mm at t = 1 s,
/// and back down at t = 2 s.
fn ramp(t: f64, top: f64) -> f64 {
    let up = if t <= 1.0 { t } else { 2.0 - t };
    -0.02 + (top + 0.02) * up
}

/// Runs the ramp in `steps` integrator steps; returns the flags after every event and the
/// messages of the events.
fn run(f: &Fmu, steps: u32) -> (Vec<[bool; 3]>, Vec<common::Message>) {
    let top = f.get(Var::Travel) + 0.02;
    assert_eq!(new_discrete_states(f), fmi2OK);
    assert_eq!(unsafe { fmi2EnterContinuousTimeMode(f.c) }, fmi2OK);
    f.take_log();
    let mut latched = flags(f);
    let mut z_before = event_indicators(f);
    let mut after_events = Vec::new();
    let mut messages = Vec::new();
    for i in 1..=steps {
        let t = 2.0 * f64::from(i) / f64::from(steps);
        assert_eq!(unsafe { fmi2SetTime(f.c, t) }, fmi2OK);
        assert_eq!(f.set(Var::Stroke, ramp(t, top)), fmi2OK);
        // The outputs follow the stroke in continuous time...
        let force = f.get(Var::Force);
        assert!(force.is_finite() && force >= 0.0);
        let z = event_indicators(f);
        // ...the flags do not: they change only at events.
        assert_eq!(
            flags(f),
            latched,
            "t = {t}: a flag changed in continuous-time mode"
        );
        let (mut enter, mut terminate) = (fmi2True, fmi2True);
        assert_eq!(
            unsafe { fmi2CompletedIntegratorStep(f.c, fmi2True, &mut enter, &mut terminate) },
            fmi2OK
        );
        assert_eq!((enter, terminate), (fmi2False, fmi2False));
        assert!(
            f.take_log().is_empty(),
            "t = {t}: nothing to tell between events"
        );
        let crossed = z
            .iter()
            .zip(&z_before)
            .any(|(a, b)| (*a > 0.0) != (*b > 0.0));
        z_before = z;
        if !crossed {
            continue;
        }
        // The integrator has found a state event (here: at the end of the step).
        assert_eq!(unsafe { fmi2EnterEventMode(f.c) }, fmi2OK);
        assert_eq!(
            flags(f),
            latched,
            "t = {t}: entering event mode changes nothing yet"
        );
        assert!(f.take_log().is_empty(), "told at fmi2NewDiscreteStates");
        assert_eq!(new_discrete_states(f), fmi2OK, "never a warning");
        assert_ne!(flags(f), latched, "t = {t}");
        latched = flags(f);
        assert_eq!(latched, common::flags_of(z), "t = {t}");
        after_events.push(latched);
        messages.extend(f.take_log());
        // As an integrator does, the indicators after the event are the new reference.
        z_before = event_indicators(f);
        assert_eq!(unsafe { fmi2EnterContinuousTimeMode(f.c) }, fmi2OK);
    }
    (after_events, messages)
}

#[test]
fn a_stroke_ramp_crosses_contact_the_peak_and_the_end_of_travel_and_comes_back() {
    for law in [ForceLaw::Exact, ForceLaw::Paper] {
        let f = Shape {
            law,
            c_d: 1000.0,
            ..Shape::NOMINAL
        }
        .me();
        let (after_events, messages) = run(&f, 2000);
        let (t, n) = (true, false);
        assert_eq!(
            after_events,
            [
                [t, n, n],
                [t, t, n],
                [t, t, t],
                [t, t, n],
                [t, n, n],
                [n, n, n]
            ],
            "{law:?}"
        );
        let said: Vec<(fmi2Status, &str)> = messages
            .iter()
            .map(|m| (m.status, m.raw.split(": ").nth(2).unwrap_or("")))
            .collect();
        assert_eq!(said.len(), 6, "{messages:?}");
        for (i, what) in [
            "contact begins",
            "snap-through begins",
            "bottomed begins",
            "bottomed ends",
            "snap-through ends",
            "contact ends",
        ]
        .iter()
        .enumerate()
        {
            // a touchdown is an ordinary event; a snap-through or a bottoming a limit
            let status = if i == 1 || i == 2 {
                fmi2Warning
            } else {
                fmi2OK
            };
            assert_eq!(said[i].0, status, "{messages:?}");
            assert!(said[i].1.starts_with(what), "{} is not {what}", said[i].1);
            assert!(messages[i].raw.starts_with("fmi2NewDiscreteStates: t = "));
            assert_eq!(messages[i].category, "logEvents");
        }
    }
}

#[test]
fn without_states_the_model_exchange_calls_take_nx_zero() {
    let f = Shape::NOMINAL.me();
    unsafe {
        assert_eq!(fmi2GetDerivatives(f.c, std::ptr::null_mut(), 0), fmi2OK);
        assert_eq!(
            fmi2GetContinuousStates(f.c, std::ptr::null_mut(), 0),
            fmi2OK
        );
    }
    let mut x = [0.0; 1];
    assert_eq!(
        unsafe { fmi2GetDerivatives(f.c, x.as_mut_ptr(), 1) },
        fmi2Error
    );
    assert!(f.last().raw.contains("no continuous states"));
    let f = Shape::NOMINAL.me();
    let mut z = [0.0; 2];
    assert_eq!(
        unsafe { fmi2GetEventIndicators(f.c, z.as_mut_ptr(), 2) },
        fmi2Error
    );
    assert!(f.last().raw.contains("4 event indicators"));
    let f = Shape::NOMINAL.me();
    assert_eq!(
        f.step(0.0, 0.1),
        fmi2Error,
        "fmi2DoStep is Co-Simulation only"
    );
}

/// The flags of a sweep in event mode, where each stroke is an event: each flag set exactly
/// where its indicator is positive, the indicator never left at zero, and within a picometre
/// of a limit the flag of the side the stroke came from.
#[test]
fn each_flag_is_the_sign_of_its_indicator_with_a_picometre_of_hysteresis() {
    let h = FLAG_HYSTERESIS;
    for law in [ForceLaw::Exact, ForceLaw::Paper] {
        let f = Shape {
            law,
            ..Shape::NOMINAL
        }
        .me();
        let (peak, travel) = (f.get(Var::StrokeAtCapacity), f.get(Var::Travel));
        let up = [
            -0.1,
            -h,
            0.0,
            h / 2.0,
            h,
            0.1,
            peak + h / 2.0,
            peak + 2.0 * h,
            0.4,
            travel,
            travel + h / 2.0,
            travel + 2.0 * h,
            1.0,
        ];
        // Going up, a flag turns on at limit + h; coming down, off at limit - h.
        let limits = [0.0, peak, travel];
        let expect = |x: f64, rising: bool| {
            limits.map(|limit| {
                if rising {
                    x - limit - h >= 0.0
                } else {
                    x - limit + h > 0.0
                }
            })
        };
        let down: Vec<f64> = up.iter().rev().copied().collect();
        for (strokes, rising) in [(&up[..], true), (&down[..], false)] {
            for &x in strokes {
                assert_eq!(f.set(Var::Stroke, x), fmi2OK);
                let z = event_indicators(&f);
                let now = flags(&f);
                assert_eq!(now, expect(x, rising), "{law:?} x = {x} rising {rising}");
                assert_eq!(now, common::flags_of(z), "{law:?} x = {x}: {z:?}");
                assert!(z.iter().all(|&z| z != 0.0), "{z:?}");
                f.take_log();
            }
        }
        // In the band around contact the flag depends on where the stroke came from.
        assert!(expect(0.0, false)[0] && !expect(0.0, true)[0]);
    }
}

/// A root finder lands on the zero of an indicator that is linear in time to the bit (fmpy's
/// CVode does on a stroke ramp); the event there flips the flag all the same, and the
/// indicator moves away from zero, so the way back is an event too.
#[test]
fn an_event_located_exactly_at_the_zero_of_an_indicator_flips_its_flag() {
    let h = FLAG_HYSTERESIS;
    let f = Shape::NOMINAL.me();
    assert_eq!(new_discrete_states(&f), fmi2OK);
    let travel = f.get(Var::Travel);
    for (x, contact) in [(h, true), (-h, false), (h, true)] {
        assert_eq!(unsafe { fmi2EnterContinuousTimeMode(f.c) }, fmi2OK);
        assert_eq!(f.set(Var::Stroke, x), fmi2OK);
        assert_eq!(event_indicators(&f)[0], 0.0, "the root: x = {x}");
        assert_eq!(unsafe { fmi2EnterEventMode(f.c) }, fmi2OK);
        assert_eq!(new_discrete_states(&f), fmi2OK);
        assert_eq!(flags(&f)[0], contact, "x = {x}");
        assert_eq!(
            event_indicators(&f)[0],
            if contact { 2.0 * h } else { -2.0 * h }
        );
        let m = f.last();
        assert!(m.raw.contains(if contact {
            "contact begins"
        } else {
            "contact ends"
        }));
    }
    // The same at the end of travel: the first stroke (in ulps from below) where the
    // indicator is not negative, as a root finder's bracket ends there.
    assert_eq!(unsafe { fmi2EnterContinuousTimeMode(f.c) }, fmi2OK);
    let mut x = travel + 0.5 * h;
    loop {
        f.set(Var::Stroke, x);
        if event_indicators(&f)[2] >= 0.0 {
            break;
        }
        x = f64::from_bits(x.to_bits() + 1);
    }
    assert!(x < travel + 1.01 * h, "{x}");
    assert!(!flags(&f)[2], "continuous time: not yet");
    assert_eq!(unsafe { fmi2EnterEventMode(f.c) }, fmi2OK);
    assert_eq!(new_discrete_states(&f), fmi2OK);
    assert!(flags(&f)[2], "bottomed at x = {x}");
    assert!(event_indicators(&f)[2] > h);
}
