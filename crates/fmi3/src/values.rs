//! What FMI 3.0 reads and writes beyond the core's FMI 2.0 accessors, in safe
//! code: `time` and the event indicators as Float64 variables, enumerations as
//! Int64, the types no variable here has, the adjoint as the transpose of the
//! directional derivatives, and the scalar checks of FMI 3.0's array arguments.

use fmi_core::instance::{error, Failure, Instance, Result};
use fmi_core::model::{Model, Outcome};
use fmi_core::vars::{VarType, Variable};

/// The value reference of `time`, the independent variable the FMI 3.0
/// modelDescription adds (`landing_gear_md::fmi3::TIME_VALUE_REFERENCE`).
pub const TIME: u32 = 0;

/// `nValues` must equal `nValueReferences`: every variable here is a scalar.
pub fn scalars(nvr: usize, n_values: usize) -> Result<()> {
    if nvr == n_values {
        return Ok(());
    }
    error(format_args!(
        "nValues = {n_values} but nValueReferences = {nvr}: every variable of this FMU is a scalar"
    ))
}

/// The first outcome that is not OK, so that a warning is not lost.
pub fn keep(first: Outcome, next: Outcome) -> Outcome {
    if first == Outcome::Ok {
        next
    } else {
        first
    }
}

/// For the types this FMU has no variable of: any value reference is refused.
pub fn none_of_type(vr: &[u32], ty: &str) -> Result {
    match vr.first() {
        None => Ok(Outcome::Ok),
        Some(r) => error(format_args!(
            "value reference {r} is not a {ty} variable: this FMU has no {ty} variables"
        )),
    }
}

pub fn no_clocks() -> Result {
    error(format_args!(
        "this FMU declares no clocks (no <Clock> variable in modelDescription.xml)"
    ))
}

/// What ModelStructure declares `vr` to depend on: in Initialization Mode its
/// InitialUnknown's dependencies where it is one, otherwise those of its Output,
/// ContinuousStateDerivative or EventIndicator.
pub fn dependencies_of<M: Model>(inst: &Instance<M>, vr: u32) -> Result<&'static [(u32, u32)]> {
    let declared = || M::Var::DEPENDENCIES.iter().filter(move |d| d.vr == vr);
    let initializing = inst.state == fmi_core::calls::State::InitializationMode;
    let entry = declared()
        .find(|d| d.initial == initializing)
        .or_else(|| declared().next());
    match entry {
        None => error(format_args!(
            "value reference {vr} is not an unknown of ModelStructure (an output, a state derivative, an initial unknown or an event indicator)"
        )),
        Some(d) => Ok(d.on),
    }
}

/// `nDependencies` must be what fmi3GetNumberOfVariableDependencies said.
pub fn counted(n: usize, declared: usize, vr: u32) -> Result<usize> {
    if n == declared {
        return Ok(n);
    }
    error(format_args!(
        "nDependencies = {n}, but value reference {vr} has {declared} (fmi3GetNumberOfVariableDependencies)"
    ))
}

/// fmi3GetVariableDependencies' arrays; every variable here is a scalar (element 0).
pub fn write_dependencies(
    on: &[(u32, u32)],
    element_of_dependent: &mut [usize],
    knowns: &mut [u32],
    element_of_knowns: &mut [usize],
    kinds: &mut [u32],
) -> Result {
    for (j, &(known, kind)) in on.iter().enumerate() {
        (element_of_dependent[j], knowns[j]) = (0, known);
        (element_of_knowns[j], kinds[j]) = (0, kind);
    }
    Ok(Outcome::Ok)
}

pub fn not_provided(what: &str) -> Result {
    error(format_args!("{what}"))
}

/// Float64 reads: `time`, the event indicators (one core call for all of them)
/// and the core's Real variables.
pub fn get_float64<M: Model>(inst: &mut Instance<M>, vr: &[u32], values: &mut [f64]) -> Result {
    let indicators = M::Var::EVENT_INDICATORS;
    if !vr.iter().any(|r| *r == TIME || indicators.contains(r)) {
        return inst.get_real(vr, values);
    }
    let (mut outcome, mut z) = (Outcome::Ok, Vec::new());
    for (value, &r) in values.iter_mut().zip(vr) {
        if r == TIME {
            *value = inst.time;
        } else if let Some(i) = indicators.iter().position(|&e| e == r) {
            if z.is_empty() {
                z = vec![0.0; indicators.len()];
                outcome = keep(outcome, inst.event_indicators(&mut z)?);
            }
            *value = z[i];
        } else {
            outcome = keep(outcome, inst.get_real(&[r], std::slice::from_mut(value))?);
        }
    }
    Ok(outcome)
}

pub fn set_float64<M: Model>(inst: &mut Instance<M>, vr: &[u32], values: &[f64]) -> Result {
    for &r in vr {
        if r == TIME {
            return error(format_args!(
                "time (value reference {TIME}) is the independent variable: it cannot be set (Model Exchange: fmi3SetTime)"
            ));
        }
        if M::Var::EVENT_INDICATORS.contains(&r) {
            return error(format_args!(
                "value reference {r} is an event indicator, calculated: it cannot be set"
            ));
        }
    }
    inst.set_real(vr, values)
}

/// Int32 is an Integer variable, Int64 an enumeration (FMI 3.0 reads
/// `<Enumeration>` with fmi3GetInt64): a value reference of the other kind is refused.
pub fn integer_kind<M: Model>(vr: &[u32], enumeration: bool) -> Result<()> {
    for &r in vr {
        let is_enumeration = M::Var::ENUMERATIONS.contains(&r);
        if M::Var::lookup(VarType::Integer, r).is_some() && is_enumeration != enumeration {
            return error(format_args!(
                "value reference {r} is {}",
                if is_enumeration {
                    "an Enumeration: read and write it with fmi3GetInt64/fmi3SetInt64"
                } else {
                    "an Int32: read and write it with fmi3GetInt32/fmi3SetInt32"
                }
            ));
        }
    }
    Ok(())
}

pub fn get_int64<M: Model>(inst: &mut Instance<M>, vr: &[u32], values: &mut [i64]) -> Result {
    integer_kind::<M>(vr, true)?;
    let mut narrow = vec![0; vr.len()];
    let outcome = inst.get_integer(vr, &mut narrow)?;
    for (v, n) in values.iter_mut().zip(narrow) {
        *v = n.into();
    }
    Ok(outcome)
}

pub fn set_int64<M: Model>(inst: &mut Instance<M>, vr: &[u32], values: &[i64]) -> Result {
    integer_kind::<M>(vr, true)?;
    let mut narrow = Vec::with_capacity(values.len());
    for (&v, r) in values.iter().zip(vr) {
        narrow.push(i32::try_from(v).map_err(|_| {
            Failure::Error(format!(
                "value {v} for value reference {r} is not an item of its enumeration"
            ))
        })?);
    }
    inst.set_integer(vr, &narrow)
}

/// sensitivity = Jᵀ seed, with J the core's directional derivatives: one
/// directional derivative per known, contracted with the seed (no second model code).
pub fn adjoint<M: Model>(
    inst: &mut Instance<M>,
    unknowns: &[u32],
    knowns: &[u32],
    seed: &[f64],
    sensitivity: &mut [f64],
) -> Result {
    let mut column = vec![0.0; unknowns.len()];
    let mut outcome = Outcome::Ok;
    for (s, &k) in sensitivity.iter_mut().zip(knowns) {
        outcome = keep(
            outcome,
            inst.directional_derivative(unknowns, &[k], &[1.0], &mut column)?,
        );
        *s = seed.iter().zip(&column).map(|(a, b)| a * b).sum();
    }
    Ok(outcome)
}
