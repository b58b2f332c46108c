//! The in-process host of the layer (`fmi_testing`) on this FMU, and what the
//! rig's tests add to it.
#![allow(dead_code)]

use drop_rig::export::*;
use drop_rig::types::*;
use drop_rig::vars::{Var, Variable};
use drop_rig::DropTestRig;

pub type Fmu = fmi_testing::Fmu<DropTestRig>;

pub fn vr(var: Var) -> u32 {
    var.info().vr
}

/// Relative closeness with an absolute floor of `tol` (for values near zero).
pub fn close(a: f64, b: f64, tol: f64) -> bool {
    (a - b).abs() <= tol * b.abs().max(1.0)
}

/// A Co-Simulation instance with parameters set before initialization, initialized.
pub fn rig_with(params: &[(Var, f64)]) -> Fmu {
    let f = Fmu::new();
    for &(var, value) in params {
        assert_eq!(
            f.set(var, value),
            fmi2OK,
            "{var:?} = {value}: {:?}",
            f.take_log()
        );
    }
    assert_eq!(f.init(), fmi2OK, "{:?}", f.take_log());
    f
}

/// fmi2SetRealInputDerivatives of gearForce, order 1.
pub fn set_force_rate(f: &Fmu, rate: f64) -> fmi2Status {
    unsafe { fmi2SetRealInputDerivatives(f.c, &vr(Var::GearForce), 1, &1, &rate) }
}

/// All four continuous states: z, v, zWheel, vWheel.
pub fn all_states(f: &Fmu) -> [f64; 4] {
    let mut x = [f64::NAN; 4];
    assert_eq!(
        unsafe { fmi2GetContinuousStates(f.c, x.as_mut_ptr(), 4) },
        fmi2OK
    );
    x
}

pub fn set_all_states(f: &Fmu, x: [f64; 4]) -> fmi2Status {
    unsafe { fmi2SetContinuousStates(f.c, x.as_ptr(), 4) }
}

pub fn all_derivatives(f: &Fmu) -> [f64; 4] {
    let mut dx = [f64::NAN; 4];
    let s = unsafe { fmi2GetDerivatives(f.c, dx.as_mut_ptr(), 4) };
    assert_eq!(s, fmi2OK, "{:?}", f.take_log());
    dx
}

/// The mass's states z, v (the wheel's, unused without a wheel, are left as they are).
pub fn states(f: &Fmu) -> [f64; 2] {
    let x = all_states(f);
    [x[0], x[1]]
}

pub fn set_states(f: &Fmu, x: [f64; 2]) -> fmi2Status {
    let all = all_states(f);
    set_all_states(f, [x[0], x[1], all[2], all[3]])
}

/// The mass's state derivatives.
pub fn derivatives(f: &Fmu) -> [f64; 2] {
    let dx = all_derivatives(f);
    [dx[0], dx[1]]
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
