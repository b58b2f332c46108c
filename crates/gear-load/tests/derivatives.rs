//! Directional derivatives, input interpolation and output derivatives
//! through the C API, checked against central finite differences of the
//! FMU itself (independent instances, re-solved at perturbed inputs).
mod common;

use common::{vr, Fmu};
use gear_load::export::*;
use gear_load::types::*;
use gear_load::vars::Var;

/// Every Real unknown of the variable table (the outputs and the calculated parameters), so a
/// new output is checked here without being listed.
fn unknowns() -> Vec<Var> {
    fmi_testing::real_unknowns()
}

#[test]
fn the_checked_unknowns_are_the_real_outputs_and_the_capacity() {
    let u = unknowns();
    for v in [Var::Deflection, Var::Stiffness, Var::Capacity] {
        assert!(u.contains(&v), "{v:?} missing from {u:?}");
    }
    assert!(!u.contains(&Var::Overloaded) && !u.contains(&Var::Mass));
}

fn outputs_at(mass: f64, load: f64, k_s: f64) -> Vec<f64> {
    let f = Fmu::new();
    f.set(Var::KS, k_s);
    f.set(Var::Mass, mass);
    f.set(Var::Load, load);
    assert_eq!(f.init(), fmi2OK);
    unknowns().into_iter().map(|v| f.get(v)).collect()
}

fn directional(f: &Fmu, known: Var, seed: f64) -> Vec<f64> {
    let unknowns: Vec<u32> = unknowns().into_iter().map(vr).collect();
    let mut out = vec![f64::NAN; unknowns.len()];
    let s = unsafe {
        fmi2GetDirectionalDerivative(
            f.c,
            unknowns.as_ptr(),
            unknowns.len(),
            &vr(known),
            1,
            &seed,
            out.as_mut_ptr(),
        )
    };
    assert_eq!(s, fmi2OK, "{:?}", f.take_log());
    out
}

#[test]
fn directional_derivatives_match_central_differences() {
    for (mass, load, k_s) in [
        (40.0, 0.0, 1e5),
        (40.0, 2000.0, 1e5),
        (10.0, -80.0, 6e4),
        (120.0, 1000.0, 2.5e5),
    ] {
        let f = Fmu::new();
        f.set(Var::KS, k_s);
        f.set(Var::Mass, mass);
        f.set(Var::Load, load);
        assert_eq!(f.init(), fmi2OK);
        for (known, step) in [(Var::Mass, 1e-4), (Var::Load, 1e-3), (Var::KS, 1e-1)] {
            let got = directional(&f, known, 1.0);
            let at = |d: f64| match known {
                Var::Mass => outputs_at(mass + d, load, k_s),
                Var::Load => outputs_at(mass, load + d, k_s),
                _ => outputs_at(mass, load, k_s + d),
            };
            let (plus, minus) = (at(step), at(-step));
            for (i, var) in unknowns().iter().enumerate() {
                let fd = (plus[i] - minus[i]) / (2.0 * step);
                let scale = fd.abs().max(got[i].abs());
                assert!(
                    (fd - got[i]).abs() <= 1e-5 * scale + 1e-12,
                    "d {var:?} / d {known:?} at m={mass}, load={load}, k_s={k_s}: {} vs FD {fd}",
                    got[i]
                );
            }
        }
    }
}

#[test]
fn seeds_combine_linearly_and_bad_knowns_are_refused() {
    let f = Fmu::initialized();
    let both = [vr(Var::Mass), vr(Var::Load)];
    let mut d = [0.0];
    let s = unsafe {
        fmi2GetDirectionalDerivative(
            f.c,
            &vr(Var::Deflection),
            1,
            both.as_ptr(),
            2,
            [1.0, 2.0].as_ptr(),
            d.as_mut_ptr(),
        )
    };
    assert_eq!(s, fmi2OK);
    let dm = directional(&f, Var::Mass, 1.0)[1];
    let dl = directional(&f, Var::Load, 1.0)[1];
    assert!((d[0] - (dm + 2.0 * dl)).abs() <= 1e-15 * d[0].abs());
    assert!((dm - 9.81 * dl).abs() <= 1e-15 * dm, "d/dmass = g d/dload");
    let s = unsafe {
        fmi2GetDirectionalDerivative(
            f.c,
            &vr(Var::Deflection),
            1,
            &vr(Var::A),
            1,
            &1.0,
            d.as_mut_ptr(),
        )
    };
    assert_eq!(s, fmi2Error);
    assert!(f.last().raw.contains("a cannot be a known"));
    let f = Fmu::initialized();
    let s = unsafe {
        fmi2GetDirectionalDerivative(
            f.c,
            &vr(Var::Mass),
            1,
            &vr(Var::Load),
            1,
            &1.0,
            d.as_mut_ptr(),
        )
    };
    assert_eq!(s, fmi2Error);
    assert!(f.last().raw.contains("mass is not an output"));
}

#[test]
fn overloaded_outputs_do_not_move_with_the_load() {
    let f = Fmu::initialized();
    f.set(Var::Load, 1e5);
    assert_eq!(f.step(0.0, 0.1), fmi2OK);
    let d = directional(&f, Var::Load, 1.0);
    let capacity = f.get(Var::Capacity);
    for (var, x) in unknowns().into_iter().zip(d) {
        let expected = match var {
            // The load and its ratio to the capacity still follow the load.
            Var::VerticalLoad => 1.0,
            Var::LoadRatio => 1.0 / capacity,
            _ => 0.0,
        };
        assert_eq!(x, expected, "{var:?}");
    }
}

#[test]
fn input_derivatives_are_used_inside_the_step_and_give_output_derivatives() {
    let f = Fmu::initialized();
    let rates = [vr(Var::Load)];
    let order = [1];
    assert_eq!(
        unsafe {
            fmi2SetRealInputDerivatives(f.c, rates.as_ptr(), 1, order.as_ptr(), [500.0].as_ptr())
        },
        fmi2OK
    );
    assert_eq!(f.step(0.0, 0.5), fmi2OK);
    // The step ends at load + h * dload/dt.
    assert_eq!(f.get(Var::Load), 250.0);
    let reference = outputs_at(40.0, 250.0, 1e5);
    assert!((f.get(Var::Deflection) - reference[1]).abs() <= 1e-12 * reference[1]);
    // dy/dt = dy/dW * dW/dt.
    let mut dydt = [0.0];
    assert_eq!(
        unsafe {
            fmi2GetRealOutputDerivatives(
                f.c,
                &vr(Var::Deflection),
                1,
                order.as_ptr(),
                dydt.as_mut_ptr(),
            )
        },
        fmi2OK
    );
    let dydw = directional(&f, Var::Load, 1.0)[1];
    assert!((dydt[0] - 500.0 * dydw).abs() <= 1e-15 * dydt[0].abs());
    // Setting the input starts a new segment: its derivative is zero again.
    f.set(Var::Load, 300.0);
    assert_eq!(f.step(0.5, 0.5), fmi2OK);
    assert_eq!(f.get(Var::Load), 300.0);
    // Orders other than 1, derivatives of non-inputs, and a mass extrapolated below zero are refused.
    let f = Fmu::initialized();
    assert_eq!(
        unsafe {
            fmi2GetRealOutputDerivatives(
                f.c,
                &vr(Var::Deflection),
                1,
                [2].as_ptr(),
                dydt.as_mut_ptr(),
            )
        },
        fmi2Error
    );
    assert!(f.last().raw.contains("maxOutputDerivativeOrder is 1"));
    let f = Fmu::initialized();
    assert_eq!(
        unsafe {
            fmi2SetRealInputDerivatives(f.c, &vr(Var::KS), 1, order.as_ptr(), [1.0].as_ptr())
        },
        fmi2Error
    );
    assert!(f.last().raw.contains("k_s is not an input"));
    let f = Fmu::initialized();
    assert_eq!(
        unsafe {
            fmi2SetRealInputDerivatives(f.c, &vr(Var::Mass), 1, order.as_ptr(), [-100.0].as_ptr())
        },
        fmi2OK
    );
    assert_eq!(f.step(0.0, 1.0), fmi2Error);
    let message = f.last().raw;
    assert!(
        message.contains("mass extrapolated over the step of 1 s with its derivative -100 becomes -60: mass = -60 kg is below its minimum 0"),
        "{message}"
    );
}
