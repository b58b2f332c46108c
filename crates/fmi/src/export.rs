//! The 44 functions of `fmi2Functions.h`. Each one checks its pointers,
//! turns them into safe values, runs the operation inside `catch_unwind` so
//! no panic reaches the host, and turns the result into a status and a log
//! message. This is the only module with `unsafe` code.
#![allow(non_snake_case, non_upper_case_globals)]

use crate::fmustate::{Snapshot, SERIALIZED_SIZE, SNAPSHOT_MAGIC};
use crate::instance::{Call, Failure, Instance, Kind, Result, State, MAGIC};
use crate::logging::Logger;
use crate::model::Outcome;
use crate::types::*;
use crate::vars::{
    CAN_GET_AND_SET_FMUSTATE, CAN_INTERPOLATE_INPUTS, CAN_SERIALIZE_FMUSTATE, GUID,
    MAX_OUTPUT_DERIVATIVE_ORDER, PROVIDES_DIRECTIONAL_DERIVATIVE, PROVIDES_MODEL_EXCHANGE,
};
use std::ffi::CStr;
use std::os::raw::c_char;
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::ptr;

/// The instance behind `c`, if `c` is one of ours and still alive.
///
/// # Safety
/// `c` must be null or a pointer returned by `fmi2Instantiate`.
unsafe fn instance<'a>(c: fmi2Component) -> Option<&'a mut Instance> {
    let instance = unsafe { c.cast::<Instance>().as_mut()? };
    (instance.magic == MAGIC).then_some(instance)
}

fn panic_message(payload: &(dyn std::any::Any + Send)) -> &str {
    payload
        .downcast_ref::<&str>()
        .copied()
        .or_else(|| payload.downcast_ref::<String>().map(String::as_str))
        .unwrap_or("unknown panic")
}

/// Runs `op` on the instance after the state check, and reports the result.
fn run(c: fmi2Component, call: Call, op: impl FnOnce(&mut Instance) -> Result) -> fmi2Status {
    // SAFETY: the host passes the pointer fmi2Instantiate gave it (or null).
    let Some(inst) = (unsafe { instance(c) }) else {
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
            inst.logger.log_event(&format!("{name}: {message}"));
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

#[no_mangle]
pub extern "C" fn fmi2GetTypesPlatform() -> *const c_char {
    TYPES_PLATFORM.as_ptr().cast()
}

#[no_mangle]
pub extern "C" fn fmi2GetVersion() -> *const c_char {
    VERSION.as_ptr().cast()
}

/// # Safety
/// Pointers as the FMI 2.0 standard defines them.
#[no_mangle]
pub unsafe extern "C" fn fmi2SetDebugLogging(
    c: fmi2Component,
    loggingOn: fmi2Boolean,
    nCategories: usize,
    categories: *const fmi2String,
) -> fmi2Status {
    run(c, Call::SetDebugLogging, |inst| {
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
                crate::vars::LOG_CATEGORIES
            )))
        }
    })
}

/// # Safety
/// Pointers as the FMI 2.0 standard defines them.
#[no_mangle]
pub unsafe extern "C" fn fmi2Instantiate(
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
    let instantiate = || -> std::result::Result<Box<Instance>, (Logger, String)> {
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
            fmi2ModelExchange if PROVIDES_MODEL_EXCHANGE => Kind::ModelExchange,
            _ => {
                return Err((logger, format!(
                    "fmuType {fmuType} is not supported: this FMU implements fmi2CoSimulation (1){}",
                    if PROVIDES_MODEL_EXCHANGE { " and fmi2ModelExchange (0)" } else { " only" }
                )))
            }
        };
        let guid = match unsafe { string(fmuGUID, "fmuGUID") } {
            Ok(g) => g,
            Err(_) => return Err((logger, "fmuGUID is NULL or not valid UTF-8".into())),
        };
        if guid != GUID {
            return Err((logger, format!(
                "fmuGUID {guid} does not match this binary's {GUID}: the modelDescription.xml and the binary come from different builds"
            )));
        }
        Ok(Box::new(Instance::new(logger, kind)))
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
#[no_mangle]
pub unsafe extern "C" fn fmi2FreeInstance(c: fmi2Component) {
    let _ = catch_unwind(|| {
        if let Some(inst) = unsafe { instance(c) } {
            inst.logger.log_call(|| "fmi2FreeInstance".into());
            inst.magic = 0;
            // SAFETY: created by Box::into_raw in fmi2Instantiate; the magic
            // was live, so it has not been freed before.
            drop(unsafe { Box::from_raw(c.cast::<Instance>()) });
        }
    });
}

/// # Safety
/// `c` must be null or a live instance.
#[no_mangle]
pub unsafe extern "C" fn fmi2SetupExperiment(
    c: fmi2Component,
    toleranceDefined: fmi2Boolean,
    tolerance: fmi2Real,
    startTime: fmi2Real,
    stopTimeDefined: fmi2Boolean,
    stopTime: fmi2Real,
) -> fmi2Status {
    run(c, Call::SetupExperiment, |inst| {
        inst.setup_experiment(
            (toleranceDefined != fmi2False).then_some(tolerance),
            startTime,
            (stopTimeDefined != fmi2False).then_some(stopTime),
        )
    })
}

/// # Safety
/// `c` must be null or a live instance.
#[no_mangle]
pub unsafe extern "C" fn fmi2EnterInitializationMode(c: fmi2Component) -> fmi2Status {
    run(
        c,
        Call::EnterInitializationMode,
        Instance::enter_initialization_mode,
    )
}

/// # Safety
/// `c` must be null or a live instance.
#[no_mangle]
pub unsafe extern "C" fn fmi2ExitInitializationMode(c: fmi2Component) -> fmi2Status {
    run(
        c,
        Call::ExitInitializationMode,
        Instance::exit_initialization_mode,
    )
}

/// # Safety
/// `c` must be null or a live instance.
#[no_mangle]
pub unsafe extern "C" fn fmi2Terminate(c: fmi2Component) -> fmi2Status {
    run(c, Call::Terminate, Instance::terminate)
}

/// # Safety
/// `c` must be null or a live instance.
#[no_mangle]
pub unsafe extern "C" fn fmi2Reset(c: fmi2Component) -> fmi2Status {
    run(c, Call::Reset, Instance::reset)
}

/// # Safety
/// Pointers as the FMI 2.0 standard defines them.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetReal(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2Real,
) -> fmi2Status {
    run(c, Call::GetReal, |inst| {
        let vr = unsafe { slice(vr, nvr, "vr")? };
        let values = unsafe { slice_mut(value, nvr, "value")? };
        inst.get_real(vr, values)
    })
}

/// # Safety
/// Pointers as the FMI 2.0 standard defines them.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetInteger(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2Integer,
) -> fmi2Status {
    run(c, Call::GetInteger, |inst| {
        let vr = unsafe { slice(vr, nvr, "vr")? };
        let values = unsafe { slice_mut(value, nvr, "value")? };
        inst.get_integer(vr, values)
    })
}

/// # Safety
/// Pointers as the FMI 2.0 standard defines them.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetBoolean(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2Boolean,
) -> fmi2Status {
    run(c, Call::GetBoolean, |inst| {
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
#[no_mangle]
pub unsafe extern "C" fn fmi2GetString(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2String,
) -> fmi2Status {
    run(c, Call::GetString, |inst| {
        let vr = unsafe { slice(vr, nvr, "vr")? };
        unsafe { slice_mut(value, nvr, "value")? };
        inst.string_variable(vr)
    })
}

/// # Safety
/// Pointers as the FMI 2.0 standard defines them.
#[no_mangle]
pub unsafe extern "C" fn fmi2SetReal(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2Real,
) -> fmi2Status {
    run(c, Call::SetReal, |inst| {
        let vr = unsafe { slice(vr, nvr, "vr")? };
        let values = unsafe { slice(value, nvr, "value")? };
        inst.set_real(vr, values)
    })
}

/// # Safety
/// Pointers as the FMI 2.0 standard defines them.
#[no_mangle]
pub unsafe extern "C" fn fmi2SetInteger(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2Integer,
) -> fmi2Status {
    run(c, Call::SetInteger, |inst| {
        let vr = unsafe { slice(vr, nvr, "vr")? };
        let values = unsafe { slice(value, nvr, "value")? };
        inst.set_integer(vr, values)
    })
}

/// # Safety
/// Pointers as the FMI 2.0 standard defines them.
#[no_mangle]
pub unsafe extern "C" fn fmi2SetBoolean(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2Boolean,
) -> fmi2Status {
    run(c, Call::SetBoolean, |inst| {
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
#[no_mangle]
pub unsafe extern "C" fn fmi2SetString(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2String,
) -> fmi2Status {
    run(c, Call::SetString, |inst| {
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
unsafe fn snapshot<'a>(p: fmi2FMUstate) -> Result<&'a mut Snapshot> {
    match unsafe { p.cast::<Snapshot>().as_mut() } {
        None => Err(Failure::Error("argument FMUstate is NULL".into())),
        Some(s) if s.magic == SNAPSHOT_MAGIC => Ok(s),
        Some(_) => Err(Failure::Error(
            "FMUstate is not a live state of this FMU (freed, or from another FMU)".into(),
        )),
    }
}

/// Stores `s` at `*slot`: over the state already there, or as a new one.
///
/// # Safety
/// `*slot` must be null or a live FMU state of this FMU.
unsafe fn store(slot: &mut fmi2FMUstate, s: Snapshot) -> Result {
    if slot.is_null() {
        *slot = Box::into_raw(Box::new(s)).cast();
    } else {
        *unsafe { snapshot(*slot)? } = s;
    }
    Ok(Outcome::Ok)
}

/// # Safety
/// Pointers as the FMI 2.0 standard defines them.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetFMUstate(
    c: fmi2Component,
    FMUstate: *mut fmi2FMUstate,
) -> fmi2Status {
    run(c, Call::GetFMUstate, |inst| {
        if !CAN_GET_AND_SET_FMUSTATE {
            return not_enabled("canGetAndSetFMUstate");
        }
        let slot = unsafe { out(FMUstate, "FMUstate")? };
        unsafe { store(slot, inst.snapshot()) }
    })
}

/// # Safety
/// Pointers as the FMI 2.0 standard defines them.
#[no_mangle]
pub unsafe extern "C" fn fmi2SetFMUstate(c: fmi2Component, FMUstate: fmi2FMUstate) -> fmi2Status {
    run(c, Call::SetFMUstate, |inst| {
        if !CAN_GET_AND_SET_FMUSTATE {
            return not_enabled("canGetAndSetFMUstate");
        }
        let s = unsafe { snapshot(FMUstate)? };
        inst.restore(s)
    })
}

/// # Safety
/// Pointers as the FMI 2.0 standard defines them.
#[no_mangle]
pub unsafe extern "C" fn fmi2FreeFMUstate(
    c: fmi2Component,
    FMUstate: *mut fmi2FMUstate,
) -> fmi2Status {
    run(c, Call::FreeFMUstate, |_| {
        if !CAN_GET_AND_SET_FMUSTATE {
            return not_enabled("canGetAndSetFMUstate");
        }
        let slot = unsafe { out(FMUstate, "FMUstate")? };
        if slot.is_null() {
            return Ok(Outcome::Ok);
        }
        unsafe { snapshot(*slot)? }.magic = 0;
        // SAFETY: a live snapshot was created by Box::into_raw in `store`.
        drop(unsafe { Box::from_raw(slot.cast::<Snapshot>()) });
        *slot = ptr::null_mut();
        Ok(Outcome::Ok)
    })
}

/// # Safety
/// Pointers as the FMI 2.0 standard defines them.
#[no_mangle]
pub unsafe extern "C" fn fmi2SerializedFMUstateSize(
    c: fmi2Component,
    FMUstate: fmi2FMUstate,
    size: *mut usize,
) -> fmi2Status {
    run(c, Call::SerializedFMUstateSize, |_| {
        if !CAN_SERIALIZE_FMUSTATE {
            return not_enabled("canSerializeFMUstate");
        }
        unsafe { snapshot(FMUstate)? };
        *unsafe { out(size, "size")? } = SERIALIZED_SIZE;
        Ok(Outcome::Ok)
    })
}

/// # Safety
/// Pointers as the FMI 2.0 standard defines them.
#[no_mangle]
pub unsafe extern "C" fn fmi2SerializeFMUstate(
    c: fmi2Component,
    FMUstate: fmi2FMUstate,
    serializedState: *mut fmi2Byte,
    size: usize,
) -> fmi2Status {
    run(c, Call::SerializeFMUstate, |_| {
        if !CAN_SERIALIZE_FMUSTATE {
            return not_enabled("canSerializeFMUstate");
        }
        let s = unsafe { snapshot(FMUstate)? };
        if size < SERIALIZED_SIZE {
            return Err(Failure::Error(format!(
                "size = {size} is too small: the state needs {SERIALIZED_SIZE} bytes (fmi2SerializedFMUstateSize)"
            )));
        }
        let buffer = unsafe {
            slice_mut(
                serializedState.cast::<u8>(),
                SERIALIZED_SIZE,
                "serializedState",
            )?
        };
        buffer.copy_from_slice(&s.serialize());
        Ok(Outcome::Ok)
    })
}

/// # Safety
/// Pointers as the FMI 2.0 standard defines them.
#[no_mangle]
pub unsafe extern "C" fn fmi2DeSerializeFMUstate(
    c: fmi2Component,
    serializedState: *const fmi2Byte,
    size: usize,
    FMUstate: *mut fmi2FMUstate,
) -> fmi2Status {
    run(c, Call::DeSerializeFMUstate, |_| {
        if !CAN_SERIALIZE_FMUSTATE {
            return not_enabled("canSerializeFMUstate");
        }
        let slot = unsafe { out(FMUstate, "FMUstate")? };
        let bytes = unsafe { slice(serializedState.cast::<u8>(), size, "serializedState")? };
        let s = Snapshot::deserialize(bytes)?;
        unsafe { store(slot, s) }
    })
}

/// # Safety
/// Pointers as the FMI 2.0 standard defines them.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetDirectionalDerivative(
    c: fmi2Component,
    vUnknown_ref: *const fmi2ValueReference,
    nUnknown: usize,
    vKnown_ref: *const fmi2ValueReference,
    nKnown: usize,
    dvKnown: *const fmi2Real,
    dvUnknown: *mut fmi2Real,
) -> fmi2Status {
    run(c, Call::GetDirectionalDerivative, |inst| {
        if !PROVIDES_DIRECTIONAL_DERIVATIVE {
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
#[no_mangle]
pub unsafe extern "C" fn fmi2SetRealInputDerivatives(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    order: *const fmi2Integer,
    value: *const fmi2Real,
) -> fmi2Status {
    run(c, Call::SetRealInputDerivatives, |inst| {
        if !CAN_INTERPOLATE_INPUTS {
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
#[no_mangle]
pub unsafe extern "C" fn fmi2GetRealOutputDerivatives(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    order: *const fmi2Integer,
    value: *mut fmi2Real,
) -> fmi2Status {
    run(c, Call::GetRealOutputDerivatives, |inst| {
        if MAX_OUTPUT_DERIVATIVE_ORDER < 1 {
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
#[no_mangle]
pub unsafe extern "C" fn fmi2DoStep(
    c: fmi2Component,
    currentCommunicationPoint: fmi2Real,
    communicationStepSize: fmi2Real,
    _noSetFMUStatePriorToCurrentPoint: fmi2Boolean,
) -> fmi2Status {
    let status = run(c, Call::DoStep, |inst| {
        inst.do_step(currentCommunicationPoint, communicationStepSize)
    });
    if let Some(inst) = unsafe { instance(c) } {
        inst.last_step_status = status;
    }
    status
}

/// # Safety
/// `c` must be null or a live instance.
#[no_mangle]
pub unsafe extern "C" fn fmi2CancelStep(c: fmi2Component) -> fmi2Status {
    // Allowed only while a step is in progress, which never happens here:
    // fmi2DoStep is synchronous, so the state check always answers.
    run(c, Call::CancelStep, |_| {
        Err(Failure::Error("no step is in progress".into()))
    })
}

/// # Safety
/// Pointers as the FMI 2.0 standard defines them.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetStatus(
    c: fmi2Component,
    s: fmi2StatusKind,
    value: *mut fmi2Status,
) -> fmi2Status {
    run(c, Call::GetStatus, |inst| {
        let value = unsafe { out(value, "value")? };
        *value = inst.get_status(s)?;
        Ok(Outcome::Ok)
    })
}

/// # Safety
/// Pointers as the FMI 2.0 standard defines them.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetRealStatus(
    c: fmi2Component,
    s: fmi2StatusKind,
    value: *mut fmi2Real,
) -> fmi2Status {
    run(c, Call::GetRealStatus, |inst| {
        let value = unsafe { out(value, "value")? };
        *value = inst.get_real_status(s)?;
        Ok(Outcome::Ok)
    })
}

/// # Safety
/// Pointers as the FMI 2.0 standard defines them.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetIntegerStatus(
    c: fmi2Component,
    s: fmi2StatusKind,
    value: *mut fmi2Integer,
) -> fmi2Status {
    run(c, Call::GetIntegerStatus, |_| {
        unsafe { out(value, "value")? };
        Err(Failure::Discard(format!(
            "FMI 2.0 defines no Integer status (kind {s} asked)"
        )))
    })
}

/// # Safety
/// Pointers as the FMI 2.0 standard defines them.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetBooleanStatus(
    c: fmi2Component,
    s: fmi2StatusKind,
    value: *mut fmi2Boolean,
) -> fmi2Status {
    run(c, Call::GetBooleanStatus, |inst| {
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
#[no_mangle]
pub unsafe extern "C" fn fmi2GetStringStatus(
    c: fmi2Component,
    s: fmi2StatusKind,
    value: *mut fmi2String,
) -> fmi2Status {
    run(c, Call::GetStringStatus, |_| {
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
#[no_mangle]
pub unsafe extern "C" fn fmi2EnterEventMode(c: fmi2Component) -> fmi2Status {
    run(c, Call::EnterEventMode, Instance::enter_event_mode)
}

/// # Safety
/// Pointers as the FMI 2.0 standard defines them.
#[no_mangle]
pub unsafe extern "C" fn fmi2NewDiscreteStates(
    c: fmi2Component,
    eventInfo: *mut fmi2EventInfo,
) -> fmi2Status {
    run(c, Call::NewDiscreteStates, |inst| {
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
#[no_mangle]
pub unsafe extern "C" fn fmi2EnterContinuousTimeMode(c: fmi2Component) -> fmi2Status {
    run(
        c,
        Call::EnterContinuousTimeMode,
        Instance::enter_continuous_time_mode,
    )
}

/// # Safety
/// Pointers as the FMI 2.0 standard defines them.
#[no_mangle]
pub unsafe extern "C" fn fmi2CompletedIntegratorStep(
    c: fmi2Component,
    _noSetFMUStatePriorToCurrentPoint: fmi2Boolean,
    enterEventMode: *mut fmi2Boolean,
    terminateSimulation: *mut fmi2Boolean,
) -> fmi2Status {
    run(c, Call::CompletedIntegratorStep, |_| {
        let enter = unsafe { out(enterEventMode, "enterEventMode")? };
        let terminate = unsafe { out(terminateSimulation, "terminateSimulation")? };
        // Overload events are state events, found through the event indicators.
        *enter = fmi2False;
        *terminate = fmi2False;
        Ok(Outcome::Ok)
    })
}

/// # Safety
/// `c` must be null or a live instance.
#[no_mangle]
pub unsafe extern "C" fn fmi2SetTime(c: fmi2Component, time: fmi2Real) -> fmi2Status {
    run(c, Call::SetTime, |inst| inst.set_time(time))
}

/// # Safety
/// Pointers as the FMI 2.0 standard defines them.
#[no_mangle]
pub unsafe extern "C" fn fmi2SetContinuousStates(
    c: fmi2Component,
    x: *const fmi2Real,
    nx: usize,
) -> fmi2Status {
    run(c, Call::SetContinuousStates, |inst| {
        unsafe { slice(x, nx, "x")? };
        inst.check_no_states(nx)
    })
}

/// # Safety
/// Pointers as the FMI 2.0 standard defines them.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetDerivatives(
    c: fmi2Component,
    derivatives: *mut fmi2Real,
    nx: usize,
) -> fmi2Status {
    run(c, Call::GetDerivatives, |inst| {
        unsafe { slice_mut(derivatives, nx, "derivatives")? };
        inst.check_no_states(nx)
    })
}

/// # Safety
/// Pointers as the FMI 2.0 standard defines them.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetEventIndicators(
    c: fmi2Component,
    eventIndicators: *mut fmi2Real,
    ni: usize,
) -> fmi2Status {
    run(c, Call::GetEventIndicators, |inst| {
        let z = unsafe { slice_mut(eventIndicators, ni, "eventIndicators")? };
        inst.event_indicators(z)
    })
}

/// # Safety
/// Pointers as the FMI 2.0 standard defines them.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetContinuousStates(
    c: fmi2Component,
    x: *mut fmi2Real,
    nx: usize,
) -> fmi2Status {
    run(c, Call::GetContinuousStates, |inst| {
        unsafe { slice_mut(x, nx, "x")? };
        inst.check_no_states(nx)
    })
}

/// # Safety
/// Pointers as the FMI 2.0 standard defines them.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetNominalsOfContinuousStates(
    c: fmi2Component,
    x_nominal: *mut fmi2Real,
    nx: usize,
) -> fmi2Status {
    run(c, Call::GetNominalsOfContinuousStates, |inst| {
        unsafe { slice_mut(x_nominal, nx, "x_nominal")? };
        inst.check_no_states(nx)
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::sync::Mutex;

    unsafe extern "C" fn record(
        env: *mut std::ffi::c_void,
        _: fmi2String,
        status: fmi2Status,
        _: fmi2String,
        message: fmi2String,
    ) {
        let log = unsafe { &*(env as *const Mutex<Vec<(fmi2Status, String)>>) };
        let text = unsafe { CStr::from_ptr(message) }
            .to_string_lossy()
            .into_owned();
        log.lock().unwrap().push((status, text));
    }

    #[test]
    fn a_panic_is_caught_reported_as_fatal_and_the_instance_refuses_further_work() {
        type Plain = unsafe extern "C" fn(
            *mut std::ffi::c_void,
            fmi2String,
            fmi2Status,
            fmi2String,
            fmi2String,
        );
        type Variadic = unsafe extern "C" fn(
            *mut std::ffi::c_void,
            fmi2String,
            fmi2Status,
            fmi2String,
            fmi2String,
            ...
        );
        let log: Mutex<Vec<(fmi2Status, String)>> = Mutex::default();
        let cb = fmi2CallbackFunctions {
            logger: Some(unsafe { std::mem::transmute::<Plain, Variadic>(record) }),
            allocateMemory: None,
            freeMemory: None,
            stepFinished: None,
            componentEnvironment: &log as *const _ as *mut std::ffi::c_void,
        };
        let guid = std::ffi::CString::new(GUID).unwrap();
        let c = unsafe {
            fmi2Instantiate(
                c"p".as_ptr(),
                fmi2CoSimulation,
                guid.as_ptr(),
                ptr::null(),
                &cb,
                0,
                0,
            )
        };
        assert!(!c.is_null());
        let status = run(c, Call::SetupExperiment, |_| panic!("boom at 100%"));
        assert_eq!(status, fmi2Fatal);
        let (s, m) = log.lock().unwrap().pop().unwrap();
        assert_eq!(s, fmi2Fatal);
        assert!(
            m.contains("internal error") && m.contains("boom at 100%%"),
            "{m}"
        );
        assert_eq!(
            unsafe { fmi2Reset(c) },
            fmi2Error,
            "nothing but fmi2FreeInstance after fmi2Fatal"
        );
        unsafe { fmi2FreeInstance(c) };
    }
}
