//! The C API of FMI 2.0 as one table, `fmi2_functions!`: each of the 44
//! functions of `fmi2Functions.h` once, with its signature and, for those that
//! take an instance, the states it is allowed in, its interface and its body.
//! From the table come the generic functions below (`fmi2GetReal::<M>`, the
//! in-process host of `testing`), the `#[no_mangle]` shims of `export_fmu!`, the
//! state machine's [`Call`] (`calls.rs`), the host's ABI (`src/host.rs` in the root
//! package) and the ABI test against the standard's header (`tests/abi.rs`).
//!
//! Each body checks its pointers and turns them into safe values; `run` checks
//! the state, catches every panic and turns the result into a status and a log
//! message. With `logging` (the host's callback), the only module with `unsafe`.
#![allow(non_snake_case, non_upper_case_globals)]

use crate::calls::*;
use crate::types::*;
pub use fmi_core::boundary::{
    enabled, finish, instance, out, panic_message, slice, slice_mut, snapshot, store, string,
};
use fmi_core::fmustate::Snapshot;
use fmi_core::instance::{Failure, Instance, Kind, Result};
use fmi_core::logging::Logger;
use fmi_core::model::{Model, Outcome};
use fmi_core::vars::Variable;
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::ptr;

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
        check_state(inst, call)?;
        op(inst)
    }));
    let status = finish(inst, call.name(), result);
    if call == Call::DoStep {
        inst.last_step_status = status;
    }
    status
}

/// Booleans to and from `fmi2Boolean`, in chunks, so that no nvr allocates.
const CHUNK: usize = 8;

/// The table. `free` functions take no instance; each of the `calls` names its
/// [`Call`] variant, its allowed states and interface, and its body, which
/// `run` calls with the instance after the state check.
#[doc(hidden)]
#[macro_export]
macro_rules! fmi2_functions {
    ($generator:path $([$($extra:tt)*])?) => { $generator! { $([$($extra)*])?
free {
    fn fmi2GetTypesPlatform() -> *const fmi2Char { TYPES_PLATFORM.as_ptr().cast() }

    fn fmi2GetVersion() -> *const fmi2Char { VERSION.as_ptr().cast() }

    fn fmi2Instantiate(instanceName: fmi2String, fmuType: fmi2Type, fmuGUID: fmi2String,
        _fmuResourceLocation: fmi2String, functions: *const fmi2CallbackFunctions,
        _visible: fmi2Boolean, loggingOn: fmi2Boolean) -> fmi2Component {
        unsafe { instantiate::<M>(instanceName, fmuType, fmuGUID, functions, loggingOn) }
    }

    fn fmi2FreeInstance(c: fmi2Component) -> () {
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
}
calls {
    SetDebugLogging [ANY_BUT_FATAL, Both]
    fn fmi2SetDebugLogging(c: fmi2Component, loggingOn: fmi2Boolean, nCategories: usize,
        categories: *const fmi2String) => |inst| {
        let pointers = unsafe { slice(categories, nCategories, "categories")? };
        let mut names = Vec::with_capacity(pointers.len());
        for (i, &p) in pointers.iter().enumerate() {
            names.push(unsafe { string(p, &format!("categories[{i}]"))? });
        }
        let unknown = inst.logger.set_debug_logging(loggingOn != fmi2False, names);
        if unknown.is_empty() {
            return Ok(Outcome::Ok);
        }
        Ok(Outcome::Warning(format!(
            "unknown log categories {unknown:?} ignored; the categories are {:?}",
            M::Var::LOG_CATEGORIES
        )))
    }

    SetupExperiment [INSTANTIATED, Both]
    fn fmi2SetupExperiment(c: fmi2Component, toleranceDefined: fmi2Boolean, tolerance: fmi2Real,
        startTime: fmi2Real, stopTimeDefined: fmi2Boolean, stopTime: fmi2Real) => |inst| {
        inst.setup_experiment(
            (toleranceDefined != fmi2False).then_some(tolerance),
            startTime,
            (stopTimeDefined != fmi2False).then_some(stopTime),
        )
    }

    EnterInitializationMode [INSTANTIATED, Both]
    fn fmi2EnterInitializationMode(c: fmi2Component) => |inst| { inst.enter_initialization_mode() }

    ExitInitializationMode [INIT, Both]
    fn fmi2ExitInitializationMode(c: fmi2Component) => |inst| { inst.exit_initialization_mode() }

    Terminate [EVENT | CONTINUOUS | STEP_COMPLETE | STEP_FAILED | STEP_CANCELED, Both]
    fn fmi2Terminate(c: fmi2Component) => |inst| { inst.terminate() }

    Reset [ANY_BUT_FATAL & !STEP_IN_PROGRESS, Both]
    fn fmi2Reset(c: fmi2Component) => |inst| { inst.reset() }

    GetReal [AFTER_INIT, Both]
    fn fmi2GetReal(c: fmi2Component, vr: *const fmi2ValueReference, nvr: usize,
        value: *mut fmi2Real) => |inst| {
        inst.get_real(unsafe { slice(vr, nvr, "vr")? }, unsafe { slice_mut(value, nvr, "value")? })
    }

    GetInteger [AFTER_INIT, Both]
    fn fmi2GetInteger(c: fmi2Component, vr: *const fmi2ValueReference, nvr: usize,
        value: *mut fmi2Integer) => |inst| {
        inst.get_integer(unsafe { slice(vr, nvr, "vr")? }, unsafe { slice_mut(value, nvr, "value")? })
    }

    GetBoolean [AFTER_INIT, Both]
    fn fmi2GetBoolean(c: fmi2Component, vr: *const fmi2ValueReference, nvr: usize,
        value: *mut fmi2Boolean) => |inst| {
        let vr = unsafe { slice(vr, nvr, "vr")? };
        let values = unsafe { slice_mut(value, nvr, "value")? };
        let mut flags = [false; CHUNK];
        let mut outcome = Outcome::Ok;
        for (vr, values) in vr.chunks(CHUNK).zip(values.chunks_mut(CHUNK)) {
            let chunk = inst.get_boolean(vr, &mut flags[..vr.len()])?;
            if outcome == Outcome::Ok {
                outcome = chunk;
            }
            for (v, &f) in values.iter_mut().zip(&flags) {
                *v = if f { fmi2True } else { fmi2False };
            }
        }
        Ok(outcome)
    }

    GetString [AFTER_INIT, Both]
    fn fmi2GetString(c: fmi2Component, vr: *const fmi2ValueReference, nvr: usize,
        value: *mut fmi2String) => |inst| {
        unsafe { slice_mut(value, nvr, "value")? };
        inst.string_variable(unsafe { slice(vr, nvr, "vr")? })
    }

    SetReal [SETTABLE, Both]
    fn fmi2SetReal(c: fmi2Component, vr: *const fmi2ValueReference, nvr: usize,
        value: *const fmi2Real) => |inst| {
        inst.set_real(unsafe { slice(vr, nvr, "vr")? }, unsafe { slice(value, nvr, "value")? })
    }

    SetInteger [SETTABLE, Both]
    fn fmi2SetInteger(c: fmi2Component, vr: *const fmi2ValueReference, nvr: usize,
        value: *const fmi2Integer) => |inst| {
        inst.set_integer(unsafe { slice(vr, nvr, "vr")? }, unsafe { slice(value, nvr, "value")? })
    }

    SetBoolean [SETTABLE, Both]
    fn fmi2SetBoolean(c: fmi2Component, vr: *const fmi2ValueReference, nvr: usize,
        value: *const fmi2Boolean) => |inst| {
        let vr = unsafe { slice(vr, nvr, "vr")? };
        let values = unsafe { slice(value, nvr, "value")? };
        let mut flags = [false; CHUNK];
        // Each chunk is all or nothing.
        for (vr, values) in vr.chunks(CHUNK).zip(values.chunks(CHUNK)) {
            for (f, &v) in flags.iter_mut().zip(values) {
                *f = v != fmi2False;
            }
            inst.set_boolean(vr, &flags[..vr.len()])?;
        }
        Ok(Outcome::Ok)
    }

    SetString [SETTABLE, Both]
    fn fmi2SetString(c: fmi2Component, vr: *const fmi2ValueReference, nvr: usize,
        value: *const fmi2String) => |inst| {
        unsafe { slice(value, nvr, "value")? };
        inst.string_variable(unsafe { slice(vr, nvr, "vr")? })
    }

    GetFMUstate [FMU_STATE, Both]
    fn fmi2GetFMUstate(c: fmi2Component, FMUstate: *mut fmi2FMUstate) => |inst| {
        enabled(M::Var::CAPABILITIES.can_get_and_set_fmu_state, "canGetAndSetFMUstate")?;
        unsafe { store(out(FMUstate, "FMUstate")?, inst.snapshot()) }
    }

    SetFMUstate [FMU_STATE, Both]
    fn fmi2SetFMUstate(c: fmi2Component, FMUstate: fmi2FMUstate) => |inst| {
        enabled(M::Var::CAPABILITIES.can_get_and_set_fmu_state, "canGetAndSetFMUstate")?;
        inst.restore(unsafe { snapshot::<M>(FMUstate)? })
    }

    FreeFMUstate [FMU_STATE, Both]
    fn fmi2FreeFMUstate(c: fmi2Component, FMUstate: *mut fmi2FMUstate) => |_| {
        enabled(M::Var::CAPABILITIES.can_get_and_set_fmu_state, "canGetAndSetFMUstate")?;
        let slot = unsafe { out(FMUstate, "FMUstate")? };
        if slot.is_null() {
            return Ok(Outcome::Ok);
        }
        unsafe { snapshot::<M>(*slot)? }.magic = 0;
        // SAFETY: a live snapshot was created by Box::into_raw in `store`.
        drop(unsafe { Box::from_raw(slot.cast::<Snapshot<M>>()) });
        *slot = ptr::null_mut();
        Ok(Outcome::Ok)
    }

    SerializedFMUstateSize [FMU_STATE, Both]
    fn fmi2SerializedFMUstateSize(c: fmi2Component, FMUstate: fmi2FMUstate,
        size: *mut usize) => |_| {
        enabled(M::Var::CAPABILITIES.can_serialize_fmu_state, "canSerializeFMUstate")?;
        let s = unsafe { snapshot::<M>(FMUstate)? };
        *unsafe { out(size, "size")? } = s.serialize().len();
        Ok(Outcome::Ok)
    }

    SerializeFMUstate [FMU_STATE, Both]
    fn fmi2SerializeFMUstate(c: fmi2Component, FMUstate: fmi2FMUstate,
        serializedState: *mut fmi2Byte, size: usize) => |_| {
        enabled(M::Var::CAPABILITIES.can_serialize_fmu_state, "canSerializeFMUstate")?;
        let bytes = unsafe { snapshot::<M>(FMUstate)? }.serialize();
        if size < bytes.len() {
            return Err(Failure::Error(format!(
                "size = {size} is too small: the state needs {} bytes (fmi2SerializedFMUstateSize)",
                bytes.len()
            )));
        }
        unsafe { slice_mut(serializedState.cast::<u8>(), bytes.len(), "serializedState")? }
            .copy_from_slice(&bytes);
        Ok(Outcome::Ok)
    }

    DeSerializeFMUstate [FMU_STATE, Both]
    fn fmi2DeSerializeFMUstate(c: fmi2Component, serializedState: *const fmi2Byte, size: usize,
        FMUstate: *mut fmi2FMUstate) => |_| {
        enabled(M::Var::CAPABILITIES.can_serialize_fmu_state, "canSerializeFMUstate")?;
        let slot = unsafe { out(FMUstate, "FMUstate")? };
        let bytes = unsafe { slice(serializedState.cast::<u8>(), size, "serializedState")? };
        unsafe { store(slot, Snapshot::<M>::deserialize(bytes)?) }
    }

    GetDirectionalDerivative [AFTER_INIT, Both]
    fn fmi2GetDirectionalDerivative(c: fmi2Component, vUnknown_ref: *const fmi2ValueReference,
        nUnknown: usize, vKnown_ref: *const fmi2ValueReference, nKnown: usize,
        dvKnown: *const fmi2Real, dvUnknown: *mut fmi2Real) => |inst| {
        let caps = M::Var::CAPABILITIES;
        enabled(caps.provides_directional_derivative, "providesDirectionalDerivative")?;
        let unknowns = unsafe { slice(vUnknown_ref, nUnknown, "vUnknown_ref")? };
        let knowns = unsafe { slice(vKnown_ref, nKnown, "vKnown_ref")? };
        let seed = unsafe { slice(dvKnown, nKnown, "dvKnown")? };
        let out = unsafe { slice_mut(dvUnknown, nUnknown, "dvUnknown")? };
        inst.directional_derivative(unknowns, knowns, seed, out)
    }

    SetRealInputDerivatives [INSTANTIATED | INIT | STEP_COMPLETE, CoSimulation]
    fn fmi2SetRealInputDerivatives(c: fmi2Component, vr: *const fmi2ValueReference, nvr: usize,
        order: *const fmi2Integer, value: *const fmi2Real) => |inst| {
        enabled(M::Var::CAPABILITIES.can_interpolate_inputs, "canInterpolateInputs")?;
        let vr = unsafe { slice(vr, nvr, "vr")? };
        let order = unsafe { slice(order, nvr, "order")? };
        inst.set_input_derivatives(vr, order, unsafe { slice(value, nvr, "value")? })
    }

    GetRealOutputDerivatives [CS_AFTER_STEP, CoSimulation]
    fn fmi2GetRealOutputDerivatives(c: fmi2Component, vr: *const fmi2ValueReference, nvr: usize,
        order: *const fmi2Integer, value: *mut fmi2Real) => |inst| {
        let order_1 = M::Var::CAPABILITIES.max_output_derivative_order >= 1;
        enabled(order_1, "maxOutputDerivativeOrder > 0")?;
        let vr = unsafe { slice(vr, nvr, "vr")? };
        let order = unsafe { slice(order, nvr, "order")? };
        inst.output_derivatives(vr, order, unsafe { slice_mut(value, nvr, "value")? })
    }

    DoStep [STEP_COMPLETE, CoSimulation]
    fn fmi2DoStep(c: fmi2Component, currentCommunicationPoint: fmi2Real,
        communicationStepSize: fmi2Real, _noSetFMUStatePriorToCurrentPoint: fmi2Boolean) => |inst| {
        inst.do_step(currentCommunicationPoint, communicationStepSize)
    }

    // Allowed only while a step is in progress, which never happens here:
    // fmi2DoStep is synchronous, so the state check always answers.
    CancelStep [STEP_IN_PROGRESS, CoSimulation]
    fn fmi2CancelStep(c: fmi2Component) => |_| {
        Err(Failure::Error("no step is in progress".into()))
    }

    GetStatus [CS_STATUS, CoSimulation]
    fn fmi2GetStatus(c: fmi2Component, s: fmi2StatusKind, value: *mut fmi2Status) => |inst| {
        *unsafe { out(value, "value")? } = $crate::status::get_status(inst, s)?;
        Ok(Outcome::Ok)
    }

    GetRealStatus [CS_STATUS, CoSimulation]
    fn fmi2GetRealStatus(c: fmi2Component, s: fmi2StatusKind, value: *mut fmi2Real) => |inst| {
        *unsafe { out(value, "value")? } = $crate::status::get_real_status(inst, s)?;
        Ok(Outcome::Ok)
    }

    GetIntegerStatus [CS_STATUS, CoSimulation]
    fn fmi2GetIntegerStatus(c: fmi2Component, s: fmi2StatusKind,
        value: *mut fmi2Integer) => |_| {
        unsafe { out(value, "value")? };
        Err(Failure::Discard(format!("FMI 2.0 defines no Integer status (kind {s} asked)")))
    }

    GetBooleanStatus [CS_STATUS, CoSimulation]
    fn fmi2GetBooleanStatus(c: fmi2Component, s: fmi2StatusKind,
        value: *mut fmi2Boolean) => |_| {
        let value = unsafe { out(value, "value")? };
        *value = if $crate::status::get_boolean_status(s)? { fmi2True } else { fmi2False };
        Ok(Outcome::Ok)
    }

    GetStringStatus [CS_STATUS, CoSimulation]
    fn fmi2GetStringStatus(c: fmi2Component, s: fmi2StatusKind, value: *mut fmi2String) => |_| {
        unsafe { out(value, "value")? };
        Err(Failure::Discard(format!(
            "no String status is available (kind {s}): fmi2DoStep is synchronous, so nothing is ever pending"
        )))
    }

    EnterEventMode [EVENT | CONTINUOUS, ModelExchange]
    fn fmi2EnterEventMode(c: fmi2Component) => |inst| { inst.enter_event_mode() }

    NewDiscreteStates [EVENT, ModelExchange]
    fn fmi2NewDiscreteStates(c: fmi2Component, eventInfo: *mut fmi2EventInfo) => |inst| {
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
    }

    EnterContinuousTimeMode [EVENT, ModelExchange]
    fn fmi2EnterContinuousTimeMode(c: fmi2Component) => |inst| {
        inst.enter_continuous_time_mode()
    }

    CompletedIntegratorStep [CONTINUOUS, ModelExchange]
    fn fmi2CompletedIntegratorStep(c: fmi2Component, _noSetFMUStatePriorToCurrentPoint: fmi2Boolean,
        enterEventMode: *mut fmi2Boolean, terminateSimulation: *mut fmi2Boolean) => |_| {
        let enter = unsafe { out(enterEventMode, "enterEventMode")? };
        let terminate = unsafe { out(terminateSimulation, "terminateSimulation")? };
        // Events are state events, found through the event indicators.
        (*enter, *terminate) = (fmi2False, fmi2False);
        Ok(Outcome::Ok)
    }

    SetTime [EVENT | CONTINUOUS, ModelExchange]
    fn fmi2SetTime(c: fmi2Component, time: fmi2Real) => |inst| { inst.set_time(time) }

    SetContinuousStates [CONTINUOUS, ModelExchange]
    fn fmi2SetContinuousStates(c: fmi2Component, x: *const fmi2Real, nx: usize) => |inst| {
        inst.set_continuous_states(unsafe { slice(x, nx, "x")? })
    }

    GetDerivatives [ME_READ, ModelExchange]
    fn fmi2GetDerivatives(c: fmi2Component, derivatives: *mut fmi2Real, nx: usize) => |inst| {
        inst.derivatives(unsafe { slice_mut(derivatives, nx, "derivatives")? })
    }

    GetEventIndicators [ME_READ, ModelExchange]
    fn fmi2GetEventIndicators(c: fmi2Component, eventIndicators: *mut fmi2Real,
        ni: usize) => |inst| {
        inst.event_indicators(unsafe { slice_mut(eventIndicators, ni, "eventIndicators")? })
    }

    GetContinuousStates [ME_READ, ModelExchange]
    fn fmi2GetContinuousStates(c: fmi2Component, x: *mut fmi2Real, nx: usize) => |inst| {
        inst.continuous_states(unsafe { slice_mut(x, nx, "x")? })
    }

    GetNominalsOfContinuousStates [ME_READ, ModelExchange]
    fn fmi2GetNominalsOfContinuousStates(c: fmi2Component, x_nominal: *mut fmi2Real,
        nx: usize) => |inst| {
        inst.nominals(unsafe { slice_mut(x_nominal, nx, "x_nominal")? })
    }
}
    } };
}

/// The generic functions of the table, one per row, over any model.
macro_rules! generic_functions {
    (
        free { $(
            fn $free:ident ($($farg:ident: $fty:ty),*) -> $fret:ty $fbody:block
        )* }
        calls { $(
            $call:ident [$allowed:expr, $interface:ident]
            fn $name:ident ($c:ident: $cty:ty $(, $arg:ident: $ty:ty)*)
            => |$inst:pat_param| $body:block
        )* }
    ) => {
        /// The C names of the table, in its order.
        pub const FUNCTIONS: &[&str] = &[$(stringify!($free),)* $(stringify!($name),)*];
        $(
            /// # Safety
            /// Pointers as the FMI 2.0 standard defines them.
            #[allow(clippy::unused_unit)]
            pub unsafe fn $free<M: Model>($($farg: $fty),*) -> $fret $fbody
        )*
        $(
            /// # Safety
            /// Pointers as the FMI 2.0 standard defines them.
            #[inline(always)]
            pub unsafe fn $name<M: Model>($c: $cty $(, $arg: $ty)*) -> fmi2Status {
                run::<M>($c, Call::$call, |$inst: &mut Instance<M>| $body)
            }
        )*
    };
}

fmi2_functions!(generic_functions);

/// fmi2Instantiate: NULL with a logged reason for a missing logger, an empty
/// name, an unknown fmuType or a wrong GUID.
///
/// # Safety
/// Pointers as the FMI 2.0 standard defines them.
unsafe fn instantiate<M: Model>(
    instanceName: fmi2String,
    fmuType: fmi2Type,
    fmuGUID: fmi2String,
    functions: *const fmi2CallbackFunctions,
    loggingOn: fmi2Boolean,
) -> fmi2Component {
    // Without callbacks there is no way to say what went wrong.
    let Some(functions) = (unsafe { functions.as_ref() }).copied() else {
        return ptr::null_mut();
    };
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
        let me = M::Var::CAPABILITIES.provides_model_exchange;
        let kind = match fmuType {
            fmi2CoSimulation => Kind::CoSimulation,
            fmi2ModelExchange if me => Kind::ModelExchange,
            _ => {
                return Err((logger, format!(
                    "fmuType {fmuType} is not supported: this FMU implements fmi2CoSimulation (1){}",
                    if me { " and fmi2ModelExchange (0)" } else { " only" }
                )))
            }
        };
        let Ok(guid) = (unsafe { string(fmuGUID, "fmuGUID") }) else {
            return Err((logger, "fmuGUID is NULL or not valid UTF-8".into()));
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

/// The `#[no_mangle]` shim of each row of the table, forwarding to its generic function.
#[doc(hidden)]
#[macro_export]
macro_rules! __fmi2_shims {
    (
        [$model:ty]
        free { $(
            fn $free:ident ($($farg:ident: $fty:ty),*) -> $fret:ty $fbody:block
        )* }
        calls { $(
            $call:ident [$allowed:expr, $interface:ident]
            fn $name:ident ($($arg:ident: $ty:ty),*) => |$inst:pat_param| $body:block
        )* }
    ) => {
        use $crate::types::*;
        $(
            /// # Safety
            /// Pointers as the FMI 2.0 standard defines them.
            #[no_mangle]
            #[allow(unsafe_code, non_snake_case, clippy::unused_unit)]
            pub unsafe extern "C" fn $free($($farg: $fty),*) -> $fret {
                unsafe { $crate::export::$free::<$model>($($farg),*) }
            }
        )*
        $(
            /// # Safety
            /// Pointers as the FMI 2.0 standard defines them.
            #[no_mangle]
            #[allow(unsafe_code, non_snake_case)]
            pub unsafe extern "C" fn $name($($arg: $ty),*) -> fmi2Status {
                unsafe { $crate::export::$name::<$model>($($arg),*) }
            }
        )*
    };
}

/// The 44 `fmi2*` symbols of a model: invoke it once in the model's crate, in a
/// module of its own (`pub mod export { fmi2::export_fmu!(crate::MyModel); }`).
#[macro_export]
macro_rules! export_fmu {
    ($model:ty) => {
        $crate::fmi2_functions!($crate::__fmi2_shims[$model]);
    };
}
