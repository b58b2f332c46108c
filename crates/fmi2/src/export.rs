//! The 44 functions of `fmi2Functions.h`. Each one checks its pointers,
//! turns them into safe values, runs the operation inside `catch_unwind` so
//! no panic reaches the host, and turns the result into a status and a log
//! message. With `logging` (the host's callback), the only module with `unsafe`
//! code. Each function is generic over the model; `export_fmu!` gives a model
//! crate its 44 `#[no_mangle]` symbols, each forwarding to its function here.
#![allow(non_snake_case, non_upper_case_globals)]

use crate::calls::{Call, State};
use crate::fmustate::Snapshot;
use crate::instance::{Failure, Instance, Kind, Result};
use crate::logging::Logger;
use crate::model::{Model, Outcome};
use crate::types::*;
use crate::vars::Variable;
use std::ffi::CStr;
use std::os::raw::c_char;
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::ptr;

/// The instance behind `c`, if `c` is one of ours and still alive.
///
/// # Safety
/// `c` must be null or a pointer returned by `fmi2Instantiate`.
unsafe fn instance<'a, M: Model>(c: fmi2Component) -> Option<&'a mut Instance<M>> {
    let instance = unsafe { c.cast::<Instance<M>>().as_mut()? };
    (instance.magic == Instance::<M>::MAGIC).then_some(instance)
}

fn panic_message(payload: &(dyn std::any::Any + Send)) -> &str {
    payload
        .downcast_ref::<&str>()
        .copied()
        .or_else(|| payload.downcast_ref::<String>().map(String::as_str))
        .unwrap_or("unknown panic")
}

/// Runs `op` on the instance after the state check, and reports the result.
#[inline(always)]
fn run<M: Model>(
    c: fmi2Component,
    call: Call,
    op: impl FnOnce(&mut Instance<M>) -> Result,
) -> fmi2Status {
    // SAFETY: the host passes the pointer fmi2Instantiate gave it (or null).
    let Some(inst) = (unsafe { instance::<M>(c) }) else {
        return fmi2Error;
    };
    // DoStep and SetupExperiment trace themselves with their arguments.
    if !matches!(call, Call::DoStep | Call::SetupExperiment) {
        inst.logger.log_call(|| call.name().to_string());
    }
    let result = catch_unwind(AssertUnwindSafe(|| {
        inst.check_state(call)?;
        op(inst)
    }));
    let name = call.name();
    match result {
        Ok(Ok(Outcome::Ok)) => fmi2OK,
        Ok(Ok(Outcome::Event(message))) => {
            inst.logger.log_event(fmi2OK, &format!("{name}: {message}"));
            fmi2OK
        }
        Ok(Ok(Outcome::Alert(message))) => {
            inst.logger
                .log_event(fmi2Warning, &format!("{name}: {message}"));
            fmi2OK
        }
        Ok(Ok(Outcome::Warning(message))) => {
            inst.logger
                .log_status(fmi2Warning, &format!("{name}: {message}"));
            fmi2Warning
        }
        Ok(Err(Failure::Discard(message))) => {
            inst.logger
                .log_status(fmi2Discard, &format!("{name}: {message}"));
            fmi2Discard
        }
        Ok(Err(Failure::Error(message))) => {
            inst.logger
                .log_status(fmi2Error, &format!("{name}: {message}"));
            if inst.state != State::Fatal {
                inst.state = State::Error;
            }
            fmi2Error
        }
        Err(payload) => {
            inst.state = State::Fatal;
            let message = panic_message(payload.as_ref());
            inst.logger.log_status(
                fmi2Fatal,
                &format!(
                    "{name}: internal error, the instance is unusable (please report): {message}"
                ),
            );
            fmi2Fatal
        }
    }
}

/// `n` values at `p`, or an error naming the argument when `p` is null.
///
/// # Safety
/// If `p` is not null it must point to `n` valid values.
unsafe fn slice<'a, T>(p: *const T, n: usize, what: &str) -> Result<&'a [T]> {
    if n == 0 {
        return Ok(&[]);
    }
    if p.is_null() {
        return Err(Failure::Error(format!(
            "argument {what} is NULL but {n} values were passed"
        )));
    }
    if n > isize::MAX as usize / std::mem::size_of::<T>().max(1) {
        return Err(Failure::Error(format!(
            "{n} values for argument {what} cannot be addressed"
        )));
    }
    Ok(unsafe { std::slice::from_raw_parts(p, n) })
}

/// # Safety
/// As [`slice`], for writing.
unsafe fn slice_mut<'a, T>(p: *mut T, n: usize, what: &str) -> Result<&'a mut [T]> {
    unsafe { slice(p as *const T, n, what)? };
    if n == 0 {
        return Ok(&mut []);
    }
    Ok(unsafe { std::slice::from_raw_parts_mut(p, n) })
}

/// # Safety
/// `p` must be null or a NUL-terminated string.
unsafe fn string<'a>(p: fmi2String, what: &str) -> Result<&'a str> {
    if p.is_null() {
        return Err(Failure::Error(format!("argument {what} is NULL")));
    }
    unsafe { CStr::from_ptr(p) }
        .to_str()
        .map_err(|_| Failure::Error(format!("argument {what} is not valid UTF-8")))
}

/// # Safety
/// `p` must be null or point to a writable value.
unsafe fn out<'a, T>(p: *mut T, what: &str) -> Result<&'a mut T> {
    unsafe { p.as_mut() }.ok_or_else(|| Failure::Error(format!("argument {what} is NULL")))
}

fn not_enabled(flag: &str) -> Result {
    Err(Failure::Error(format!(
        "{flag} is false in modelDescription.xml: this FMU does not support the call"
    )))
}

// ---------------------------------------------------------------------------
// Common functions

pub fn fmi2GetTypesPlatform() -> *const c_char {
    TYPES_PLATFORM.as_ptr().cast()
}

pub fn fmi2GetVersion() -> *const c_char {
    VERSION.as_ptr().cast()
}

/// # Safety
/// Pointers as the FMI 2.0 standard defines them.
pub unsafe fn fmi2SetDebugLogging<M: Model>(
    c: fmi2Component,
    loggingOn: fmi2Boolean,
    nCategories: usize,
    categories: *const fmi2String,
) -> fmi2Status {
    run::<M>(c, Call::SetDebugLogging, |inst| {
        let pointers = unsafe { slice(categories, nCategories, "categories")? };
        let mut names = Vec::with_capacity(pointers.len());
        for (i, &p) in pointers.iter().enumerate() {
            names.push(unsafe { string(p, &format!("categories[{i}]"))? });
        }
        let unknown = inst.logger.set_debug_logging(loggingOn != fmi2False, names);
        if unknown.is_empty() {
            Ok(Outcome::Ok)
        } else {
            Ok(Outcome::Warning(format!(
                "unknown log categories {unknown:?} ignored; the categories are {:?}",
                M::Var::LOG_CATEGORIES
            )))
        }
    })
}

/// # Safety
/// Pointers as the FMI 2.0 standard defines them.
pub unsafe fn fmi2Instantiate<M: Model>(
    instanceName: fmi2String,
    fmuType: fmi2Type,
    fmuGUID: fmi2String,
    _fmuResourceLocation: fmi2String,
    functions: *const fmi2CallbackFunctions,
    _visible: fmi2Boolean,
    loggingOn: fmi2Boolean,
) -> fmi2Component {
    // Without callbacks there is no way to say what went wrong.
    let Some(functions) = (unsafe { functions.as_ref() }) else {
        return ptr::null_mut();
    };
    let functions = *functions;
    if functions.logger.is_none() {
        return ptr::null_mut();
    }
    let instantiate = || -> std::result::Result<Box<Instance<M>>, (Logger, String)> {
        let name = unsafe { string(instanceName, "instanceName") }.unwrap_or("");
        let logger = Logger::new(
            functions.logger,
            functions.componentEnvironment,
            if name.is_empty() { "?" } else { name },
            loggingOn != fmi2False,
        );
        if name.is_empty() {
            return Err((logger, "instanceName must be a non-empty string".into()));
        }
        let kind = match fmuType {
            fmi2CoSimulation => Kind::CoSimulation,
            fmi2ModelExchange if M::Var::CAPABILITIES.provides_model_exchange => Kind::ModelExchange,
            _ => {
                return Err((logger, format!(
                    "fmuType {fmuType} is not supported: this FMU implements fmi2CoSimulation (1){}",
                    if M::Var::CAPABILITIES.provides_model_exchange { " and fmi2ModelExchange (0)" } else { " only" }
                )))
            }
        };
        let guid = match unsafe { string(fmuGUID, "fmuGUID") } {
            Ok(g) => g,
            Err(_) => return Err((logger, "fmuGUID is NULL or not valid UTF-8".into())),
        };
        if guid != M::Var::GUID {
            return Err((logger, format!(
                "fmuGUID {guid} does not match this binary's {}: the modelDescription.xml and the binary come from different builds",
                M::Var::GUID
            )));
        }
        Ok(Box::new(Instance::<M>::new(logger, kind)))
    };
    match catch_unwind(AssertUnwindSafe(instantiate)) {
        Ok(Ok(instance)) => {
            instance.logger.log_call(|| {
                format!(
                    "fmi2Instantiate: instance {} created for {:?}",
                    instance.logger.instance_name(),
                    instance.kind
                )
            });
            Box::into_raw(instance).cast()
        }
        Ok(Err((logger, message))) => {
            logger.log_status(fmi2Error, &format!("fmi2Instantiate: {message}"));
            ptr::null_mut()
        }
        Err(_) => ptr::null_mut(),
    }
}

/// # Safety
/// `c` must be null or a live instance; it is invalid afterwards.
pub unsafe fn fmi2FreeInstance<M: Model>(c: fmi2Component) {
    let _ = catch_unwind(|| {
        if let Some(inst) = unsafe { instance::<M>(c) } {
            inst.logger.log_call(|| "fmi2FreeInstance".into());
            inst.magic = 0;
            // SAFETY: created by Box::into_raw in fmi2Instantiate; the magic
            // was live, so it has not been freed before.
            drop(unsafe { Box::from_raw(c.cast::<Instance<M>>()) });
        }
    });
}

/// # Safety
/// `c` must be null or a live instance.
pub unsafe fn fmi2SetupExperiment<M: Model>(
    c: fmi2Component,
    toleranceDefined: fmi2Boolean,
    tolerance: fmi2Real,
    startTime: fmi2Real,
    stopTimeDefined: fmi2Boolean,
    stopTime: fmi2Real,
) -> fmi2Status {
    run::<M>(c, Call::SetupExperiment, |inst| {
        inst.setup_experiment(
            (toleranceDefined != fmi2False).then_some(tolerance),
            startTime,
            (stopTimeDefined != fmi2False).then_some(stopTime),
        )
    })
}

/// # Safety
/// `c` must be null or a live instance.
pub unsafe fn fmi2EnterInitializationMode<M: Model>(c: fmi2Component) -> fmi2Status {
    run::<M>(
        c,
        Call::EnterInitializationMode,
        Instance::enter_initialization_mode,
    )
}

/// # Safety
/// `c` must be null or a live instance.
pub unsafe fn fmi2ExitInitializationMode<M: Model>(c: fmi2Component) -> fmi2Status {
    run::<M>(
        c,
        Call::ExitInitializationMode,
        Instance::exit_initialization_mode,
    )
}

/// # Safety
/// `c` must be null or a live instance.
pub unsafe fn fmi2Terminate<M: Model>(c: fmi2Component) -> fmi2Status {
    run::<M>(c, Call::Terminate, Instance::<M>::terminate)
}

/// # Safety
/// `c` must be null or a live instance.
pub unsafe fn fmi2Reset<M: Model>(c: fmi2Component) -> fmi2Status {
    run::<M>(c, Call::Reset, Instance::<M>::reset)
}

/// # Safety
/// Pointers as the FMI 2.0 standard defines them.
pub unsafe fn fmi2GetReal<M: Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2Real,
) -> fmi2Status {
    run::<M>(c, Call::GetReal, |inst| {
        let vr = unsafe { slice(vr, nvr, "vr")? };
        let values = unsafe { slice_mut(value, nvr, "value")? };
        inst.get_real(vr, values)
    })
}

/// # Safety
/// Pointers as the FMI 2.0 standard defines them.
pub unsafe fn fmi2GetInteger<M: Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2Integer,
) -> fmi2Status {
    run::<M>(c, Call::GetInteger, |inst| {
        let vr = unsafe { slice(vr, nvr, "vr")? };
        let values = unsafe { slice_mut(value, nvr, "value")? };
        inst.get_integer(vr, values)
    })
}

/// # Safety
/// Pointers as the FMI 2.0 standard defines them.
pub unsafe fn fmi2GetBoolean<M: Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2Boolean,
) -> fmi2Status {
    run::<M>(c, Call::GetBoolean, |inst| {
        let vr = unsafe { slice(vr, nvr, "vr")? };
        let values = unsafe { slice_mut(value, nvr, "value")? };
        let mut flags = [false; 8];
        let mut outcome = Outcome::Ok;
        // In chunks, so no allocation is needed for any nvr.
        for (vr, values) in vr.chunks(flags.len()).zip(values.chunks_mut(flags.len())) {
            let chunk = inst.get_boolean(vr, &mut flags[..vr.len()])?;
            if outcome == Outcome::Ok {
                outcome = chunk;
            }
            for (v, &f) in values.iter_mut().zip(&flags) {
                *v = if f { fmi2True } else { fmi2False };
            }
        }
        Ok(outcome)
    })
}

/// # Safety
/// Pointers as the FMI 2.0 standard defines them.
pub unsafe fn fmi2GetString<M: Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2String,
) -> fmi2Status {
    run::<M>(c, Call::GetString, |inst| {
        let vr = unsafe { slice(vr, nvr, "vr")? };
        unsafe { slice_mut(value, nvr, "value")? };
        inst.string_variable(vr)
    })
}

/// # Safety
/// Pointers as the FMI 2.0 standard defines them.
pub unsafe fn fmi2SetReal<M: Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2Real,
) -> fmi2Status {
    run::<M>(c, Call::SetReal, |inst| {
        let vr = unsafe { slice(vr, nvr, "vr")? };
        let values = unsafe { slice(value, nvr, "value")? };
        inst.set_real(vr, values)
    })
}

/// # Safety
/// Pointers as the FMI 2.0 standard defines them.
pub unsafe fn fmi2SetInteger<M: Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2Integer,
) -> fmi2Status {
    run::<M>(c, Call::SetInteger, |inst| {
        let vr = unsafe { slice(vr, nvr, "vr")? };
        let values = unsafe { slice(value, nvr, "value")? };
        inst.set_integer(vr, values)
    })
}

/// # Safety
/// Pointers as the FMI 2.0 standard defines them.
pub unsafe fn fmi2SetBoolean<M: Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2Boolean,
) -> fmi2Status {
    run::<M>(c, Call::SetBoolean, |inst| {
        let vr = unsafe { slice(vr, nvr, "vr")? };
        let values = unsafe { slice(value, nvr, "value")? };
        let mut flags = [false; 8];
        // In chunks, so no allocation is needed for any nvr; each chunk is all or nothing.
        for (vr, values) in vr.chunks(flags.len()).zip(values.chunks(flags.len())) {
            for (f, &v) in flags.iter_mut().zip(values) {
                *f = v != fmi2False;
            }
            inst.set_boolean(vr, &flags[..vr.len()])?;
        }
        Ok(Outcome::Ok)
    })
}

/// # Safety
/// Pointers as the FMI 2.0 standard defines them.
pub unsafe fn fmi2SetString<M: Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2String,
) -> fmi2Status {
    run::<M>(c, Call::SetString, |inst| {
        let vr = unsafe { slice(vr, nvr, "vr")? };
        unsafe { slice(value, nvr, "value")? };
        inst.string_variable(vr)
    })
}

// ---------------------------------------------------------------------------
// FMU state, directional derivatives

/// The snapshot behind an `fmi2FMUstate`, if it is one of ours and alive.
///
/// # Safety
/// `p` must be null or a pointer this FMU returned as an FMU state.
unsafe fn snapshot<'a, M: Model>(p: fmi2FMUstate) -> Result<&'a mut Snapshot<M>> {
    match unsafe { p.cast::<Snapshot<M>>().as_mut() } {
        None => Err(Failure::Error("argument FMUstate is NULL".into())),
        Some(s) if s.magic == Snapshot::<M>::MAGIC => Ok(s),
        Some(_) => Err(Failure::Error(
            "FMUstate is not a live state of this FMU (freed, or from another FMU)".into(),
        )),
    }
}

/// Stores `s` at `*slot`: over the state already there, or as a new one.
///
/// # Safety
/// `*slot` must be null or a live FMU state of this FMU.
unsafe fn store<M: Model>(slot: &mut fmi2FMUstate, s: Snapshot<M>) -> Result {
    if slot.is_null() {
        *slot = Box::into_raw(Box::new(s)).cast();
    } else {
        *unsafe { snapshot::<M>(*slot)? } = s;
    }
    Ok(Outcome::Ok)
}

/// # Safety
/// Pointers as the FMI 2.0 standard defines them.
pub unsafe fn fmi2GetFMUstate<M: Model>(
    c: fmi2Component,
    FMUstate: *mut fmi2FMUstate,
) -> fmi2Status {
    run::<M>(c, Call::GetFMUstate, |inst| {
        if !M::Var::CAPABILITIES.can_get_and_set_fmu_state {
            return not_enabled("canGetAndSetFMUstate");
        }
        let slot = unsafe { out(FMUstate, "FMUstate")? };
        unsafe { store(slot, inst.snapshot()) }
    })
}

/// # Safety
/// Pointers as the FMI 2.0 standard defines them.
pub unsafe fn fmi2SetFMUstate<M: Model>(c: fmi2Component, FMUstate: fmi2FMUstate) -> fmi2Status {
    run::<M>(c, Call::SetFMUstate, |inst| {
        if !M::Var::CAPABILITIES.can_get_and_set_fmu_state {
            return not_enabled("canGetAndSetFMUstate");
        }
        let s = unsafe { snapshot::<M>(FMUstate)? };
        inst.restore(s)
    })
}

/// # Safety
/// Pointers as the FMI 2.0 standard defines them.
pub unsafe fn fmi2FreeFMUstate<M: Model>(
    c: fmi2Component,
    FMUstate: *mut fmi2FMUstate,
) -> fmi2Status {
    run::<M>(c, Call::FreeFMUstate, |_| {
        if !M::Var::CAPABILITIES.can_get_and_set_fmu_state {
            return not_enabled("canGetAndSetFMUstate");
        }
        let slot = unsafe { out(FMUstate, "FMUstate")? };
        if slot.is_null() {
            return Ok(Outcome::Ok);
        }
        unsafe { snapshot::<M>(*slot)? }.magic = 0;
        // SAFETY: a live snapshot was created by Box::into_raw in `store`.
        drop(unsafe { Box::from_raw(slot.cast::<Snapshot<M>>()) });
        *slot = ptr::null_mut();
        Ok(Outcome::Ok)
    })
}

/// # Safety
/// Pointers as the FMI 2.0 standard defines them.
pub unsafe fn fmi2SerializedFMUstateSize<M: Model>(
    c: fmi2Component,
    FMUstate: fmi2FMUstate,
    size: *mut usize,
) -> fmi2Status {
    run::<M>(c, Call::SerializedFMUstateSize, |_| {
        if !M::Var::CAPABILITIES.can_serialize_fmu_state {
            return not_enabled("canSerializeFMUstate");
        }
        let s = unsafe { snapshot::<M>(FMUstate)? };
        *unsafe { out(size, "size")? } = s.serialize().len();
        Ok(Outcome::Ok)
    })
}

/// # Safety
/// Pointers as the FMI 2.0 standard defines them.
pub unsafe fn fmi2SerializeFMUstate<M: Model>(
    c: fmi2Component,
    FMUstate: fmi2FMUstate,
    serializedState: *mut fmi2Byte,
    size: usize,
) -> fmi2Status {
    run::<M>(c, Call::SerializeFMUstate, |_| {
        if !M::Var::CAPABILITIES.can_serialize_fmu_state {
            return not_enabled("canSerializeFMUstate");
        }
        let bytes = unsafe { snapshot::<M>(FMUstate)? }.serialize();
        if size < bytes.len() {
            return Err(Failure::Error(format!(
                "size = {size} is too small: the state needs {} bytes (fmi2SerializedFMUstateSize)",
                bytes.len()
            )));
        }
        let buffer =
            unsafe { slice_mut(serializedState.cast::<u8>(), bytes.len(), "serializedState")? };
        buffer.copy_from_slice(&bytes);
        Ok(Outcome::Ok)
    })
}

/// # Safety
/// Pointers as the FMI 2.0 standard defines them.
pub unsafe fn fmi2DeSerializeFMUstate<M: Model>(
    c: fmi2Component,
    serializedState: *const fmi2Byte,
    size: usize,
    FMUstate: *mut fmi2FMUstate,
) -> fmi2Status {
    run::<M>(c, Call::DeSerializeFMUstate, |_| {
        if !M::Var::CAPABILITIES.can_serialize_fmu_state {
            return not_enabled("canSerializeFMUstate");
        }
        let slot = unsafe { out(FMUstate, "FMUstate")? };
        let bytes = unsafe { slice(serializedState.cast::<u8>(), size, "serializedState")? };
        let s = Snapshot::<M>::deserialize(bytes)?;
        unsafe { store(slot, s) }
    })
}

/// # Safety
/// Pointers as the FMI 2.0 standard defines them.
pub unsafe fn fmi2GetDirectionalDerivative<M: Model>(
    c: fmi2Component,
    vUnknown_ref: *const fmi2ValueReference,
    nUnknown: usize,
    vKnown_ref: *const fmi2ValueReference,
    nKnown: usize,
    dvKnown: *const fmi2Real,
    dvUnknown: *mut fmi2Real,
) -> fmi2Status {
    run::<M>(c, Call::GetDirectionalDerivative, |inst| {
        if !M::Var::CAPABILITIES.provides_directional_derivative {
            return not_enabled("providesDirectionalDerivative");
        }
        let unknowns = unsafe { slice(vUnknown_ref, nUnknown, "vUnknown_ref")? };
        let knowns = unsafe { slice(vKnown_ref, nKnown, "vKnown_ref")? };
        let seed = unsafe { slice(dvKnown, nKnown, "dvKnown")? };
        let out = unsafe { slice_mut(dvUnknown, nUnknown, "dvUnknown")? };
        inst.directional_derivative(unknowns, knowns, seed, out)
    })
}

// ---------------------------------------------------------------------------
// Co-Simulation

/// # Safety
/// Pointers as the FMI 2.0 standard defines them.
pub unsafe fn fmi2SetRealInputDerivatives<M: Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    order: *const fmi2Integer,
    value: *const fmi2Real,
) -> fmi2Status {
    run::<M>(c, Call::SetRealInputDerivatives, |inst| {
        if !M::Var::CAPABILITIES.can_interpolate_inputs {
            return not_enabled("canInterpolateInputs");
        }
        let vr = unsafe { slice(vr, nvr, "vr")? };
        let order = unsafe { slice(order, nvr, "order")? };
        let values = unsafe { slice(value, nvr, "value")? };
        inst.set_input_derivatives(vr, order, values)
    })
}

/// # Safety
/// Pointers as the FMI 2.0 standard defines them.
pub unsafe fn fmi2GetRealOutputDerivatives<M: Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    order: *const fmi2Integer,
    value: *mut fmi2Real,
) -> fmi2Status {
    run::<M>(c, Call::GetRealOutputDerivatives, |inst| {
        if M::Var::CAPABILITIES.max_output_derivative_order < 1 {
            return not_enabled("maxOutputDerivativeOrder > 0");
        }
        let vr = unsafe { slice(vr, nvr, "vr")? };
        let order = unsafe { slice(order, nvr, "order")? };
        let values = unsafe { slice_mut(value, nvr, "value")? };
        inst.output_derivatives(vr, order, values)
    })
}

/// # Safety
/// `c` must be null or a live instance.
pub unsafe fn fmi2DoStep<M: Model>(
    c: fmi2Component,
    currentCommunicationPoint: fmi2Real,
    communicationStepSize: fmi2Real,
    _noSetFMUStatePriorToCurrentPoint: fmi2Boolean,
) -> fmi2Status {
    let status = run::<M>(c, Call::DoStep, |inst| {
        inst.do_step(currentCommunicationPoint, communicationStepSize)
    });
    if let Some(inst) = unsafe { instance::<M>(c) } {
        inst.last_step_status = status;
    }
    status
}

/// # Safety
/// `c` must be null or a live instance.
pub unsafe fn fmi2CancelStep<M: Model>(c: fmi2Component) -> fmi2Status {
    // Allowed only while a step is in progress, which never happens here:
    // fmi2DoStep is synchronous, so the state check always answers.
    run::<M>(c, Call::CancelStep, |_| {
        Err(Failure::Error("no step is in progress".into()))
    })
}

/// # Safety
/// Pointers as the FMI 2.0 standard defines them.
pub unsafe fn fmi2GetStatus<M: Model>(
    c: fmi2Component,
    s: fmi2StatusKind,
    value: *mut fmi2Status,
) -> fmi2Status {
    run::<M>(c, Call::GetStatus, |inst| {
        let value = unsafe { out(value, "value")? };
        *value = inst.get_status(s)?;
        Ok(Outcome::Ok)
    })
}

/// # Safety
/// Pointers as the FMI 2.0 standard defines them.
pub unsafe fn fmi2GetRealStatus<M: Model>(
    c: fmi2Component,
    s: fmi2StatusKind,
    value: *mut fmi2Real,
) -> fmi2Status {
    run::<M>(c, Call::GetRealStatus, |inst| {
        let value = unsafe { out(value, "value")? };
        *value = inst.get_real_status(s)?;
        Ok(Outcome::Ok)
    })
}

/// # Safety
/// Pointers as the FMI 2.0 standard defines them.
pub unsafe fn fmi2GetIntegerStatus<M: Model>(
    c: fmi2Component,
    s: fmi2StatusKind,
    value: *mut fmi2Integer,
) -> fmi2Status {
    run::<M>(c, Call::GetIntegerStatus, |_| {
        unsafe { out(value, "value")? };
        Err(Failure::Discard(format!(
            "FMI 2.0 defines no Integer status (kind {s} asked)"
        )))
    })
}

/// # Safety
/// Pointers as the FMI 2.0 standard defines them.
pub unsafe fn fmi2GetBooleanStatus<M: Model>(
    c: fmi2Component,
    s: fmi2StatusKind,
    value: *mut fmi2Boolean,
) -> fmi2Status {
    run::<M>(c, Call::GetBooleanStatus, |inst| {
        let value = unsafe { out(value, "value")? };
        *value = if inst.get_boolean_status(s)? {
            fmi2True
        } else {
            fmi2False
        };
        Ok(Outcome::Ok)
    })
}

/// # Safety
/// Pointers as the FMI 2.0 standard defines them.
pub unsafe fn fmi2GetStringStatus<M: Model>(
    c: fmi2Component,
    s: fmi2StatusKind,
    value: *mut fmi2String,
) -> fmi2Status {
    run::<M>(c, Call::GetStringStatus, |_| {
        unsafe { out(value, "value")? };
        Err(Failure::Discard(format!(
            "no String status is available (kind {s}): fmi2DoStep is synchronous, so nothing is ever pending"
        )))
    })
}

// ---------------------------------------------------------------------------
// Model Exchange

/// # Safety
/// `c` must be null or a live instance.
pub unsafe fn fmi2EnterEventMode<M: Model>(c: fmi2Component) -> fmi2Status {
    run::<M>(c, Call::EnterEventMode, Instance::<M>::enter_event_mode)
}

/// # Safety
/// Pointers as the FMI 2.0 standard defines them.
pub unsafe fn fmi2NewDiscreteStates<M: Model>(
    c: fmi2Component,
    eventInfo: *mut fmi2EventInfo,
) -> fmi2Status {
    run::<M>(c, Call::NewDiscreteStates, |inst| {
        let info = unsafe { out(eventInfo, "eventInfo")? };
        let outcome = inst.new_discrete_states()?;
        // No discrete states to iterate, no time events, never a stop.
        *info = fmi2EventInfo {
            newDiscreteStatesNeeded: fmi2False,
            terminateSimulation: fmi2False,
            nominalsOfContinuousStatesChanged: fmi2False,
            valuesOfContinuousStatesChanged: fmi2False,
            nextEventTimeDefined: fmi2False,
            nextEventTime: 0.0,
        };
        Ok(outcome)
    })
}

/// # Safety
/// `c` must be null or a live instance.
pub unsafe fn fmi2EnterContinuousTimeMode<M: Model>(c: fmi2Component) -> fmi2Status {
    run::<M>(
        c,
        Call::EnterContinuousTimeMode,
        Instance::enter_continuous_time_mode,
    )
}

/// # Safety
/// Pointers as the FMI 2.0 standard defines them.
pub unsafe fn fmi2CompletedIntegratorStep<M: Model>(
    c: fmi2Component,
    _noSetFMUStatePriorToCurrentPoint: fmi2Boolean,
    enterEventMode: *mut fmi2Boolean,
    terminateSimulation: *mut fmi2Boolean,
) -> fmi2Status {
    run::<M>(c, Call::CompletedIntegratorStep, |_| {
        let enter = unsafe { out(enterEventMode, "enterEventMode")? };
        let terminate = unsafe { out(terminateSimulation, "terminateSimulation")? };
        // Events are state events, found through the event indicators.
        *enter = fmi2False;
        *terminate = fmi2False;
        Ok(Outcome::Ok)
    })
}

/// # Safety
/// `c` must be null or a live instance.
pub unsafe fn fmi2SetTime<M: Model>(c: fmi2Component, time: fmi2Real) -> fmi2Status {
    run::<M>(c, Call::SetTime, |inst| inst.set_time(time))
}

/// # Safety
/// Pointers as the FMI 2.0 standard defines them.
pub unsafe fn fmi2SetContinuousStates<M: Model>(
    c: fmi2Component,
    x: *const fmi2Real,
    nx: usize,
) -> fmi2Status {
    run::<M>(c, Call::SetContinuousStates, |inst| {
        let x = unsafe { slice(x, nx, "x")? };
        inst.set_continuous_states(x)
    })
}

/// # Safety
/// Pointers as the FMI 2.0 standard defines them.
pub unsafe fn fmi2GetDerivatives<M: Model>(
    c: fmi2Component,
    derivatives: *mut fmi2Real,
    nx: usize,
) -> fmi2Status {
    run::<M>(c, Call::GetDerivatives, |inst| {
        let dx = unsafe { slice_mut(derivatives, nx, "derivatives")? };
        inst.derivatives(dx)
    })
}

/// # Safety
/// Pointers as the FMI 2.0 standard defines them.
pub unsafe fn fmi2GetEventIndicators<M: Model>(
    c: fmi2Component,
    eventIndicators: *mut fmi2Real,
    ni: usize,
) -> fmi2Status {
    run::<M>(c, Call::GetEventIndicators, |inst| {
        let z = unsafe { slice_mut(eventIndicators, ni, "eventIndicators")? };
        inst.event_indicators(z)
    })
}

/// # Safety
/// Pointers as the FMI 2.0 standard defines them.
pub unsafe fn fmi2GetContinuousStates<M: Model>(
    c: fmi2Component,
    x: *mut fmi2Real,
    nx: usize,
) -> fmi2Status {
    run::<M>(c, Call::GetContinuousStates, |inst| {
        let x = unsafe { slice_mut(x, nx, "x")? };
        inst.continuous_states(x)
    })
}

/// # Safety
/// Pointers as the FMI 2.0 standard defines them.
pub unsafe fn fmi2GetNominalsOfContinuousStates<M: Model>(
    c: fmi2Component,
    x_nominal: *mut fmi2Real,
    nx: usize,
) -> fmi2Status {
    run::<M>(c, Call::GetNominalsOfContinuousStates, |inst| {
        let x = unsafe { slice_mut(x_nominal, nx, "x_nominal")? };
        inst.nominals(x)
    })
}

/// The 44 `fmi2*` symbols of a model, each forwarding to the generic function of
/// the same name above: invoke it once in the model's crate, in a module of its
/// own (`pub mod export { fmi2::export_fmu!(crate::MyModel); }`).
#[macro_export]
macro_rules! export_fmu {
    ($model:ty) => {
        /// # Safety
        /// Pointers as the FMI 2.0 standard defines them.
        #[no_mangle]
        #[allow(unsafe_code, non_snake_case)]
        pub extern "C" fn fmi2GetTypesPlatform() -> *const ::std::os::raw::c_char {
            $crate::export::fmi2GetTypesPlatform()
        }

        /// # Safety
        /// Pointers as the FMI 2.0 standard defines them.
        #[no_mangle]
        #[allow(unsafe_code, non_snake_case)]
        pub extern "C" fn fmi2GetVersion() -> *const ::std::os::raw::c_char {
            $crate::export::fmi2GetVersion()
        }

        /// # Safety
        /// Pointers as the FMI 2.0 standard defines them.
        #[no_mangle]
        #[allow(unsafe_code, non_snake_case)]
        pub unsafe extern "C" fn fmi2SetDebugLogging(
            c: $crate::types::fmi2Component,
            loggingOn: $crate::types::fmi2Boolean,
            nCategories: usize,
            categories: *const $crate::types::fmi2String,
        ) -> $crate::types::fmi2Status {
            unsafe {
                $crate::export::fmi2SetDebugLogging::<$model>(c, loggingOn, nCategories, categories)
            }
        }

        /// # Safety
        /// Pointers as the FMI 2.0 standard defines them.
        #[no_mangle]
        #[allow(unsafe_code, non_snake_case)]
        pub unsafe extern "C" fn fmi2Instantiate(
            instanceName: $crate::types::fmi2String,
            fmuType: $crate::types::fmi2Type,
            fmuGUID: $crate::types::fmi2String,
            _fmuResourceLocation: $crate::types::fmi2String,
            functions: *const $crate::types::fmi2CallbackFunctions,
            _visible: $crate::types::fmi2Boolean,
            loggingOn: $crate::types::fmi2Boolean,
        ) -> $crate::types::fmi2Component {
            unsafe {
                $crate::export::fmi2Instantiate::<$model>(
                    instanceName,
                    fmuType,
                    fmuGUID,
                    _fmuResourceLocation,
                    functions,
                    _visible,
                    loggingOn,
                )
            }
        }

        /// # Safety
        /// Pointers as the FMI 2.0 standard defines them.
        #[no_mangle]
        #[allow(unsafe_code, non_snake_case)]
        pub unsafe extern "C" fn fmi2FreeInstance(c: $crate::types::fmi2Component) {
            unsafe { $crate::export::fmi2FreeInstance::<$model>(c) }
        }

        /// # Safety
        /// Pointers as the FMI 2.0 standard defines them.
        #[no_mangle]
        #[allow(unsafe_code, non_snake_case)]
        pub unsafe extern "C" fn fmi2SetupExperiment(
            c: $crate::types::fmi2Component,
            toleranceDefined: $crate::types::fmi2Boolean,
            tolerance: $crate::types::fmi2Real,
            startTime: $crate::types::fmi2Real,
            stopTimeDefined: $crate::types::fmi2Boolean,
            stopTime: $crate::types::fmi2Real,
        ) -> $crate::types::fmi2Status {
            unsafe {
                $crate::export::fmi2SetupExperiment::<$model>(
                    c,
                    toleranceDefined,
                    tolerance,
                    startTime,
                    stopTimeDefined,
                    stopTime,
                )
            }
        }

        /// # Safety
        /// Pointers as the FMI 2.0 standard defines them.
        #[no_mangle]
        #[allow(unsafe_code, non_snake_case)]
        pub unsafe extern "C" fn fmi2EnterInitializationMode(
            c: $crate::types::fmi2Component,
        ) -> $crate::types::fmi2Status {
            unsafe { $crate::export::fmi2EnterInitializationMode::<$model>(c) }
        }

        /// # Safety
        /// Pointers as the FMI 2.0 standard defines them.
        #[no_mangle]
        #[allow(unsafe_code, non_snake_case)]
        pub unsafe extern "C" fn fmi2ExitInitializationMode(
            c: $crate::types::fmi2Component,
        ) -> $crate::types::fmi2Status {
            unsafe { $crate::export::fmi2ExitInitializationMode::<$model>(c) }
        }

        /// # Safety
        /// Pointers as the FMI 2.0 standard defines them.
        #[no_mangle]
        #[allow(unsafe_code, non_snake_case)]
        pub unsafe extern "C" fn fmi2Terminate(
            c: $crate::types::fmi2Component,
        ) -> $crate::types::fmi2Status {
            unsafe { $crate::export::fmi2Terminate::<$model>(c) }
        }

        /// # Safety
        /// Pointers as the FMI 2.0 standard defines them.
        #[no_mangle]
        #[allow(unsafe_code, non_snake_case)]
        pub unsafe extern "C" fn fmi2Reset(
            c: $crate::types::fmi2Component,
        ) -> $crate::types::fmi2Status {
            unsafe { $crate::export::fmi2Reset::<$model>(c) }
        }

        /// # Safety
        /// Pointers as the FMI 2.0 standard defines them.
        #[no_mangle]
        #[allow(unsafe_code, non_snake_case)]
        pub unsafe extern "C" fn fmi2GetReal(
            c: $crate::types::fmi2Component,
            vr: *const $crate::types::fmi2ValueReference,
            nvr: usize,
            value: *mut $crate::types::fmi2Real,
        ) -> $crate::types::fmi2Status {
            unsafe { $crate::export::fmi2GetReal::<$model>(c, vr, nvr, value) }
        }

        /// # Safety
        /// Pointers as the FMI 2.0 standard defines them.
        #[no_mangle]
        #[allow(unsafe_code, non_snake_case)]
        pub unsafe extern "C" fn fmi2GetInteger(
            c: $crate::types::fmi2Component,
            vr: *const $crate::types::fmi2ValueReference,
            nvr: usize,
            value: *mut $crate::types::fmi2Integer,
        ) -> $crate::types::fmi2Status {
            unsafe { $crate::export::fmi2GetInteger::<$model>(c, vr, nvr, value) }
        }

        /// # Safety
        /// Pointers as the FMI 2.0 standard defines them.
        #[no_mangle]
        #[allow(unsafe_code, non_snake_case)]
        pub unsafe extern "C" fn fmi2GetBoolean(
            c: $crate::types::fmi2Component,
            vr: *const $crate::types::fmi2ValueReference,
            nvr: usize,
            value: *mut $crate::types::fmi2Boolean,
        ) -> $crate::types::fmi2Status {
            unsafe { $crate::export::fmi2GetBoolean::<$model>(c, vr, nvr, value) }
        }

        /// # Safety
        /// Pointers as the FMI 2.0 standard defines them.
        #[no_mangle]
        #[allow(unsafe_code, non_snake_case)]
        pub unsafe extern "C" fn fmi2GetString(
            c: $crate::types::fmi2Component,
            vr: *const $crate::types::fmi2ValueReference,
            nvr: usize,
            value: *mut $crate::types::fmi2String,
        ) -> $crate::types::fmi2Status {
            unsafe { $crate::export::fmi2GetString::<$model>(c, vr, nvr, value) }
        }

        /// # Safety
        /// Pointers as the FMI 2.0 standard defines them.
        #[no_mangle]
        #[allow(unsafe_code, non_snake_case)]
        pub unsafe extern "C" fn fmi2SetReal(
            c: $crate::types::fmi2Component,
            vr: *const $crate::types::fmi2ValueReference,
            nvr: usize,
            value: *const $crate::types::fmi2Real,
        ) -> $crate::types::fmi2Status {
            unsafe { $crate::export::fmi2SetReal::<$model>(c, vr, nvr, value) }
        }

        /// # Safety
        /// Pointers as the FMI 2.0 standard defines them.
        #[no_mangle]
        #[allow(unsafe_code, non_snake_case)]
        pub unsafe extern "C" fn fmi2SetInteger(
            c: $crate::types::fmi2Component,
            vr: *const $crate::types::fmi2ValueReference,
            nvr: usize,
            value: *const $crate::types::fmi2Integer,
        ) -> $crate::types::fmi2Status {
            unsafe { $crate::export::fmi2SetInteger::<$model>(c, vr, nvr, value) }
        }

        /// # Safety
        /// Pointers as the FMI 2.0 standard defines them.
        #[no_mangle]
        #[allow(unsafe_code, non_snake_case)]
        pub unsafe extern "C" fn fmi2SetBoolean(
            c: $crate::types::fmi2Component,
            vr: *const $crate::types::fmi2ValueReference,
            nvr: usize,
            value: *const $crate::types::fmi2Boolean,
        ) -> $crate::types::fmi2Status {
            unsafe { $crate::export::fmi2SetBoolean::<$model>(c, vr, nvr, value) }
        }

        /// # Safety
        /// Pointers as the FMI 2.0 standard defines them.
        #[no_mangle]
        #[allow(unsafe_code, non_snake_case)]
        pub unsafe extern "C" fn fmi2SetString(
            c: $crate::types::fmi2Component,
            vr: *const $crate::types::fmi2ValueReference,
            nvr: usize,
            value: *const $crate::types::fmi2String,
        ) -> $crate::types::fmi2Status {
            unsafe { $crate::export::fmi2SetString::<$model>(c, vr, nvr, value) }
        }

        /// # Safety
        /// Pointers as the FMI 2.0 standard defines them.
        #[no_mangle]
        #[allow(unsafe_code, non_snake_case)]
        pub unsafe extern "C" fn fmi2GetFMUstate(
            c: $crate::types::fmi2Component,
            FMUstate: *mut $crate::types::fmi2FMUstate,
        ) -> $crate::types::fmi2Status {
            unsafe { $crate::export::fmi2GetFMUstate::<$model>(c, FMUstate) }
        }

        /// # Safety
        /// Pointers as the FMI 2.0 standard defines them.
        #[no_mangle]
        #[allow(unsafe_code, non_snake_case)]
        pub unsafe extern "C" fn fmi2SetFMUstate(
            c: $crate::types::fmi2Component,
            FMUstate: $crate::types::fmi2FMUstate,
        ) -> $crate::types::fmi2Status {
            unsafe { $crate::export::fmi2SetFMUstate::<$model>(c, FMUstate) }
        }

        /// # Safety
        /// Pointers as the FMI 2.0 standard defines them.
        #[no_mangle]
        #[allow(unsafe_code, non_snake_case)]
        pub unsafe extern "C" fn fmi2FreeFMUstate(
            c: $crate::types::fmi2Component,
            FMUstate: *mut $crate::types::fmi2FMUstate,
        ) -> $crate::types::fmi2Status {
            unsafe { $crate::export::fmi2FreeFMUstate::<$model>(c, FMUstate) }
        }

        /// # Safety
        /// Pointers as the FMI 2.0 standard defines them.
        #[no_mangle]
        #[allow(unsafe_code, non_snake_case)]
        pub unsafe extern "C" fn fmi2SerializedFMUstateSize(
            c: $crate::types::fmi2Component,
            FMUstate: $crate::types::fmi2FMUstate,
            size: *mut usize,
        ) -> $crate::types::fmi2Status {
            unsafe { $crate::export::fmi2SerializedFMUstateSize::<$model>(c, FMUstate, size) }
        }

        /// # Safety
        /// Pointers as the FMI 2.0 standard defines them.
        #[no_mangle]
        #[allow(unsafe_code, non_snake_case)]
        pub unsafe extern "C" fn fmi2SerializeFMUstate(
            c: $crate::types::fmi2Component,
            FMUstate: $crate::types::fmi2FMUstate,
            serializedState: *mut $crate::types::fmi2Byte,
            size: usize,
        ) -> $crate::types::fmi2Status {
            unsafe {
                $crate::export::fmi2SerializeFMUstate::<$model>(c, FMUstate, serializedState, size)
            }
        }

        /// # Safety
        /// Pointers as the FMI 2.0 standard defines them.
        #[no_mangle]
        #[allow(unsafe_code, non_snake_case)]
        pub unsafe extern "C" fn fmi2DeSerializeFMUstate(
            c: $crate::types::fmi2Component,
            serializedState: *const $crate::types::fmi2Byte,
            size: usize,
            FMUstate: *mut $crate::types::fmi2FMUstate,
        ) -> $crate::types::fmi2Status {
            unsafe {
                $crate::export::fmi2DeSerializeFMUstate::<$model>(
                    c,
                    serializedState,
                    size,
                    FMUstate,
                )
            }
        }

        /// # Safety
        /// Pointers as the FMI 2.0 standard defines them.
        #[no_mangle]
        #[allow(unsafe_code, non_snake_case)]
        pub unsafe extern "C" fn fmi2GetDirectionalDerivative(
            c: $crate::types::fmi2Component,
            vUnknown_ref: *const $crate::types::fmi2ValueReference,
            nUnknown: usize,
            vKnown_ref: *const $crate::types::fmi2ValueReference,
            nKnown: usize,
            dvKnown: *const $crate::types::fmi2Real,
            dvUnknown: *mut $crate::types::fmi2Real,
        ) -> $crate::types::fmi2Status {
            unsafe {
                $crate::export::fmi2GetDirectionalDerivative::<$model>(
                    c,
                    vUnknown_ref,
                    nUnknown,
                    vKnown_ref,
                    nKnown,
                    dvKnown,
                    dvUnknown,
                )
            }
        }

        /// # Safety
        /// Pointers as the FMI 2.0 standard defines them.
        #[no_mangle]
        #[allow(unsafe_code, non_snake_case)]
        pub unsafe extern "C" fn fmi2SetRealInputDerivatives(
            c: $crate::types::fmi2Component,
            vr: *const $crate::types::fmi2ValueReference,
            nvr: usize,
            order: *const $crate::types::fmi2Integer,
            value: *const $crate::types::fmi2Real,
        ) -> $crate::types::fmi2Status {
            unsafe {
                $crate::export::fmi2SetRealInputDerivatives::<$model>(c, vr, nvr, order, value)
            }
        }

        /// # Safety
        /// Pointers as the FMI 2.0 standard defines them.
        #[no_mangle]
        #[allow(unsafe_code, non_snake_case)]
        pub unsafe extern "C" fn fmi2GetRealOutputDerivatives(
            c: $crate::types::fmi2Component,
            vr: *const $crate::types::fmi2ValueReference,
            nvr: usize,
            order: *const $crate::types::fmi2Integer,
            value: *mut $crate::types::fmi2Real,
        ) -> $crate::types::fmi2Status {
            unsafe {
                $crate::export::fmi2GetRealOutputDerivatives::<$model>(c, vr, nvr, order, value)
            }
        }

        /// # Safety
        /// Pointers as the FMI 2.0 standard defines them.
        #[no_mangle]
        #[allow(unsafe_code, non_snake_case)]
        pub unsafe extern "C" fn fmi2DoStep(
            c: $crate::types::fmi2Component,
            currentCommunicationPoint: $crate::types::fmi2Real,
            communicationStepSize: $crate::types::fmi2Real,
            _noSetFMUStatePriorToCurrentPoint: $crate::types::fmi2Boolean,
        ) -> $crate::types::fmi2Status {
            unsafe {
                $crate::export::fmi2DoStep::<$model>(
                    c,
                    currentCommunicationPoint,
                    communicationStepSize,
                    _noSetFMUStatePriorToCurrentPoint,
                )
            }
        }

        /// # Safety
        /// Pointers as the FMI 2.0 standard defines them.
        #[no_mangle]
        #[allow(unsafe_code, non_snake_case)]
        pub unsafe extern "C" fn fmi2CancelStep(
            c: $crate::types::fmi2Component,
        ) -> $crate::types::fmi2Status {
            unsafe { $crate::export::fmi2CancelStep::<$model>(c) }
        }

        /// # Safety
        /// Pointers as the FMI 2.0 standard defines them.
        #[no_mangle]
        #[allow(unsafe_code, non_snake_case)]
        pub unsafe extern "C" fn fmi2GetStatus(
            c: $crate::types::fmi2Component,
            s: $crate::types::fmi2StatusKind,
            value: *mut $crate::types::fmi2Status,
        ) -> $crate::types::fmi2Status {
            unsafe { $crate::export::fmi2GetStatus::<$model>(c, s, value) }
        }

        /// # Safety
        /// Pointers as the FMI 2.0 standard defines them.
        #[no_mangle]
        #[allow(unsafe_code, non_snake_case)]
        pub unsafe extern "C" fn fmi2GetRealStatus(
            c: $crate::types::fmi2Component,
            s: $crate::types::fmi2StatusKind,
            value: *mut $crate::types::fmi2Real,
        ) -> $crate::types::fmi2Status {
            unsafe { $crate::export::fmi2GetRealStatus::<$model>(c, s, value) }
        }

        /// # Safety
        /// Pointers as the FMI 2.0 standard defines them.
        #[no_mangle]
        #[allow(unsafe_code, non_snake_case)]
        pub unsafe extern "C" fn fmi2GetIntegerStatus(
            c: $crate::types::fmi2Component,
            s: $crate::types::fmi2StatusKind,
            value: *mut $crate::types::fmi2Integer,
        ) -> $crate::types::fmi2Status {
            unsafe { $crate::export::fmi2GetIntegerStatus::<$model>(c, s, value) }
        }

        /// # Safety
        /// Pointers as the FMI 2.0 standard defines them.
        #[no_mangle]
        #[allow(unsafe_code, non_snake_case)]
        pub unsafe extern "C" fn fmi2GetBooleanStatus(
            c: $crate::types::fmi2Component,
            s: $crate::types::fmi2StatusKind,
            value: *mut $crate::types::fmi2Boolean,
        ) -> $crate::types::fmi2Status {
            unsafe { $crate::export::fmi2GetBooleanStatus::<$model>(c, s, value) }
        }

        /// # Safety
        /// Pointers as the FMI 2.0 standard defines them.
        #[no_mangle]
        #[allow(unsafe_code, non_snake_case)]
        pub unsafe extern "C" fn fmi2GetStringStatus(
            c: $crate::types::fmi2Component,
            s: $crate::types::fmi2StatusKind,
            value: *mut $crate::types::fmi2String,
        ) -> $crate::types::fmi2Status {
            unsafe { $crate::export::fmi2GetStringStatus::<$model>(c, s, value) }
        }

        /// # Safety
        /// Pointers as the FMI 2.0 standard defines them.
        #[no_mangle]
        #[allow(unsafe_code, non_snake_case)]
        pub unsafe extern "C" fn fmi2EnterEventMode(
            c: $crate::types::fmi2Component,
        ) -> $crate::types::fmi2Status {
            unsafe { $crate::export::fmi2EnterEventMode::<$model>(c) }
        }

        /// # Safety
        /// Pointers as the FMI 2.0 standard defines them.
        #[no_mangle]
        #[allow(unsafe_code, non_snake_case)]
        pub unsafe extern "C" fn fmi2NewDiscreteStates(
            c: $crate::types::fmi2Component,
            eventInfo: *mut $crate::types::fmi2EventInfo,
        ) -> $crate::types::fmi2Status {
            unsafe { $crate::export::fmi2NewDiscreteStates::<$model>(c, eventInfo) }
        }

        /// # Safety
        /// Pointers as the FMI 2.0 standard defines them.
        #[no_mangle]
        #[allow(unsafe_code, non_snake_case)]
        pub unsafe extern "C" fn fmi2EnterContinuousTimeMode(
            c: $crate::types::fmi2Component,
        ) -> $crate::types::fmi2Status {
            unsafe { $crate::export::fmi2EnterContinuousTimeMode::<$model>(c) }
        }

        /// # Safety
        /// Pointers as the FMI 2.0 standard defines them.
        #[no_mangle]
        #[allow(unsafe_code, non_snake_case)]
        pub unsafe extern "C" fn fmi2CompletedIntegratorStep(
            c: $crate::types::fmi2Component,
            _noSetFMUStatePriorToCurrentPoint: $crate::types::fmi2Boolean,
            enterEventMode: *mut $crate::types::fmi2Boolean,
            terminateSimulation: *mut $crate::types::fmi2Boolean,
        ) -> $crate::types::fmi2Status {
            unsafe {
                $crate::export::fmi2CompletedIntegratorStep::<$model>(
                    c,
                    _noSetFMUStatePriorToCurrentPoint,
                    enterEventMode,
                    terminateSimulation,
                )
            }
        }

        /// # Safety
        /// Pointers as the FMI 2.0 standard defines them.
        #[no_mangle]
        #[allow(unsafe_code, non_snake_case)]
        pub unsafe extern "C" fn fmi2SetTime(
            c: $crate::types::fmi2Component,
            time: $crate::types::fmi2Real,
        ) -> $crate::types::fmi2Status {
            unsafe { $crate::export::fmi2SetTime::<$model>(c, time) }
        }

        /// # Safety
        /// Pointers as the FMI 2.0 standard defines them.
        #[no_mangle]
        #[allow(unsafe_code, non_snake_case)]
        pub unsafe extern "C" fn fmi2SetContinuousStates(
            c: $crate::types::fmi2Component,
            x: *const $crate::types::fmi2Real,
            nx: usize,
        ) -> $crate::types::fmi2Status {
            unsafe { $crate::export::fmi2SetContinuousStates::<$model>(c, x, nx) }
        }

        /// # Safety
        /// Pointers as the FMI 2.0 standard defines them.
        #[no_mangle]
        #[allow(unsafe_code, non_snake_case)]
        pub unsafe extern "C" fn fmi2GetDerivatives(
            c: $crate::types::fmi2Component,
            derivatives: *mut $crate::types::fmi2Real,
            nx: usize,
        ) -> $crate::types::fmi2Status {
            unsafe { $crate::export::fmi2GetDerivatives::<$model>(c, derivatives, nx) }
        }

        /// # Safety
        /// Pointers as the FMI 2.0 standard defines them.
        #[no_mangle]
        #[allow(unsafe_code, non_snake_case)]
        pub unsafe extern "C" fn fmi2GetEventIndicators(
            c: $crate::types::fmi2Component,
            eventIndicators: *mut $crate::types::fmi2Real,
            ni: usize,
        ) -> $crate::types::fmi2Status {
            unsafe { $crate::export::fmi2GetEventIndicators::<$model>(c, eventIndicators, ni) }
        }

        /// # Safety
        /// Pointers as the FMI 2.0 standard defines them.
        #[no_mangle]
        #[allow(unsafe_code, non_snake_case)]
        pub unsafe extern "C" fn fmi2GetContinuousStates(
            c: $crate::types::fmi2Component,
            x: *mut $crate::types::fmi2Real,
            nx: usize,
        ) -> $crate::types::fmi2Status {
            unsafe { $crate::export::fmi2GetContinuousStates::<$model>(c, x, nx) }
        }

        /// # Safety
        /// Pointers as the FMI 2.0 standard defines them.
        #[no_mangle]
        #[allow(unsafe_code, non_snake_case)]
        pub unsafe extern "C" fn fmi2GetNominalsOfContinuousStates(
            c: $crate::types::fmi2Component,
            x_nominal: *mut $crate::types::fmi2Real,
            nx: usize,
        ) -> $crate::types::fmi2Status {
            unsafe { $crate::export::fmi2GetNominalsOfContinuousStates::<$model>(c, x_nominal, nx) }
        }
    };
}
