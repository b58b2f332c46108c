//! The in-process host of the layer (`fmi_testing`) on this FMU, and what the
//! wheel's tests add to it.
#![allow(dead_code)]

use landing_wheel::export::*;
use landing_wheel::types::*;
use landing_wheel::vars::{Var, Variable};
use landing_wheel::LandingWheel;

pub type Fmu = fmi_testing::Fmu<LandingWheel>;

pub fn vr(var: Var) -> u32 {
    var.info().vr
}

/// A Co-Simulation instance with parameters and inputs set before initialization, initialized.
pub fn wheel_with(values: &[(Var, f64)]) -> Fmu {
    let f = Fmu::new();
    set_all(&f, values);
    assert_eq!(f.init(), fmi2OK, "{:?}", f.take_log());
    f
}

/// A Model Exchange instance with `values` set, initialized, in continuous-time mode.
pub fn me_with(values: &[(Var, f64)]) -> Fmu {
    let f = Fmu::try_new("me", landing_wheel::vars::GUID, fmi2ModelExchange)
        .0
        .unwrap();
    set_all(&f, values);
    assert_eq!(f.init(), fmi2OK, "{:?}", f.take_log());
    assert_eq!(unsafe { fmi2EnterContinuousTimeMode(f.c) }, fmi2OK);
    f
}

pub fn set_all(f: &Fmu, values: &[(Var, f64)]) {
    for &(var, value) in values {
        assert_eq!(
            f.set(var, value),
            fmi2OK,
            "{var:?} = {value}: {:?}",
            f.take_log()
        );
    }
}

/// fmi2SetRealInputDerivatives of one input, order 1.
pub fn set_rate(f: &Fmu, input: Var, rate: f64) -> fmi2Status {
    unsafe { fmi2SetRealInputDerivatives(f.c, &vr(input), 1, &1, &rate) }
}

/// Both continuous states: omega, impulse.
pub fn states(f: &Fmu) -> [f64; 2] {
    let mut x = [f64::NAN; 2];
    assert_eq!(
        unsafe { fmi2GetContinuousStates(f.c, x.as_mut_ptr(), 2) },
        fmi2OK
    );
    x
}

pub fn set_states(f: &Fmu, x: [f64; 2]) -> fmi2Status {
    unsafe { fmi2SetContinuousStates(f.c, x.as_ptr(), 2) }
}

pub fn derivatives(f: &Fmu) -> [f64; 2] {
    let mut dx = [f64::NAN; 2];
    let s = unsafe { fmi2GetDerivatives(f.c, dx.as_mut_ptr(), 2) };
    assert_eq!(s, fmi2OK, "{:?}", f.take_log());
    dx
}

/// d(unknowns)/d(known) through fmi2GetDirectionalDerivative with a unit seed.
pub fn directional(f: &Fmu, unknowns: &[Var], known: Var) -> Vec<f64> {
    let refs: Vec<u32> = unknowns.iter().map(|&v| vr(v)).collect();
    let mut out = vec![f64::NAN; refs.len()];
    let s = unsafe {
        fmi2GetDirectionalDerivative(
            f.c,
            refs.as_ptr(),
            refs.len(),
            &vr(known),
            1,
            &1.0,
            out.as_mut_ptr(),
        )
    };
    assert_eq!(s, fmi2OK, "{:?}", f.take_log());
    out
}

/// The friction curve of docs/model.md: μ_max B s / sqrt(1 + (B s)²), B = stiffness / μ_max.
pub fn friction(friction_max: f64, stiffness: f64, s: f64) -> f64 {
    let b = stiffness / friction_max;
    friction_max * b * s / (1.0 + (b * s).powi(2)).sqrt()
}
