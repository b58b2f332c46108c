//! The C API of FMI 3.0 as one table, `fmi3_functions!`: each of the 75
//! functions of `fmi3Functions.h` once, with its signature and, for those that
//! take an instance, its allowed states, interface and body. From it come the
//! generic functions below, the `#[no_mangle]` shims of `export_fmu3!`, the
//! state machine's [`Call`] and the ABI test against fmi-sys (`tests/abi.rs`).
//!
//! The bodies run on the core's [`Instance`] with the core's pointer checks
//! (`fmi_core::boundary::{slice, out, ...}`) and its status mapping
//! (`fmi_core::boundary::finish`); only the state check, the C types and what
//! FMI 3.0 adds (time and event indicators as variables, Int64 enumerations,
//! the adjoint) are here.
#![allow(non_snake_case, non_upper_case_globals)]

use crate::calls::*;
use crate::types::*;
use crate::values::*;
use fmi_core::boundary::{
    enabled, finish, instance, out, slice, slice_mut, snapshot, store, string,
};
use fmi_core::fmustate::Snapshot;
use fmi_core::instance::{error, Instance, Kind, Result};
use fmi_core::logging::Logger;
use fmi_core::model::{Model, Outcome};
use fmi_core::vars::Variable;
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::ptr;

/// Runs `op` on the instance after the state check, and reports the result.
#[inline(always)]
fn run<M: Model>(
    c: fmi3Instance,
    call: Call,
    op: impl FnOnce(&mut Instance<M>) -> Result,
) -> fmi3Status {
    // SAFETY: the host passes the pointer fmi3Instantiate* gave it (or null).
    let Some(inst) = (unsafe { instance::<M>(c) }) else {
        return fmi3Error;
    };
    inst.logger.log_call(|| call.name().to_string());
    let result = catch_unwind(AssertUnwindSafe(|| {
        check(inst, call)?;
        op(inst)
    }));
    finish(inst, call.name(), result)
}

/// The table. `free` functions take no instance; each of the `calls` names its
/// [`Call`] variant, its allowed states and interface, and its body.
#[doc(hidden)]
#[macro_export]
macro_rules! fmi3_functions {
    ($generator:path $([$($extra:tt)*])?) => { $generator! { $([$($extra)*])?
free {
    fn fmi3GetVersion() -> *const fmi3Char { VERSION.as_ptr().cast() }

    fn fmi3InstantiateModelExchange(instanceName: fmi3String, instantiationToken: fmi3String,
        _resourcePath: fmi3String, _visible: fmi3Boolean, loggingOn: fmi3Boolean,
        instanceEnvironment: fmi3InstanceEnvironment,
        logMessage: fmi3LogMessageCallback) -> fmi3Instance {
        let me = M::Var::CAPABILITIES.provides_model_exchange;
        let refusal = (!me).then_some("this FMU has no <ModelExchange> interface (Co-Simulation only)");
        unsafe { instantiate::<M>("fmi3InstantiateModelExchange", Kind::ModelExchange, instanceName,
            instantiationToken, loggingOn, instanceEnvironment, logMessage, refusal) }
    }

    fn fmi3InstantiateCoSimulation(instanceName: fmi3String, instantiationToken: fmi3String,
        _resourcePath: fmi3String, _visible: fmi3Boolean, loggingOn: fmi3Boolean,
        eventModeUsed: fmi3Boolean, _earlyReturnAllowed: fmi3Boolean,
        _requiredIntermediateVariables: *const fmi3ValueReference,
        _nRequiredIntermediateVariables: usize, instanceEnvironment: fmi3InstanceEnvironment,
        logMessage: fmi3LogMessageCallback,
        _intermediateUpdate: fmi3IntermediateUpdateCallback) -> fmi3Instance {
        // No condition of these models changes inside a step (see docs/model.md).
        let refusal = eventModeUsed.then_some(
            "eventModeUsed = true, but hasEventMode is false in modelDescription.xml: instantiate with eventModeUsed = false");
        unsafe { instantiate::<M>("fmi3InstantiateCoSimulation", Kind::CoSimulation, instanceName,
            instantiationToken, loggingOn, instanceEnvironment, logMessage, refusal) }
    }

    fn fmi3InstantiateScheduledExecution(instanceName: fmi3String, instantiationToken: fmi3String,
        _resourcePath: fmi3String, _visible: fmi3Boolean, loggingOn: fmi3Boolean,
        instanceEnvironment: fmi3InstanceEnvironment, logMessage: fmi3LogMessageCallback,
        _clockUpdate: fmi3ClockUpdateCallback, _lockPreemption: fmi3LockPreemptionCallback,
        _unlockPreemption: fmi3UnlockPreemptionCallback) -> fmi3Instance {
        let refusal = Some("Scheduled Execution is not provided (no <ScheduledExecution> in modelDescription.xml)");
        unsafe { instantiate::<M>("fmi3InstantiateScheduledExecution", Kind::CoSimulation,
            instanceName, instantiationToken, loggingOn, instanceEnvironment, logMessage, refusal) }
    }

    fn fmi3FreeInstance(c: fmi3Instance) -> () {
        let _ = catch_unwind(|| {
            if let Some(inst) = unsafe { instance::<M>(c) } {
                inst.logger.log_call(|| "fmi3FreeInstance".into());
                inst.magic = 0;
                // SAFETY: created by Box::into_raw in instantiate; the magic was live.
                drop(unsafe { Box::from_raw(c.cast::<Instance<M>>()) });
            }
        });
    }
}
calls {
    SetDebugLogging [ANY, Both]
    fn fmi3SetDebugLogging(c: fmi3Instance, loggingOn: fmi3Boolean, nCategories: usize,
        categories: *const fmi3String) => |inst| {
        let pointers = unsafe { slice(categories, nCategories, "categories")? };
        let mut names = Vec::with_capacity(pointers.len());
        for (i, &p) in pointers.iter().enumerate() {
            names.push(unsafe { string(p, &format!("categories[{i}]"))? });
        }
        let unknown = inst.logger.set_debug_logging(loggingOn, names);
        if unknown.is_empty() {
            return Ok(Outcome::Ok);
        }
        Ok(Outcome::Warning(format!(
            "unknown log categories {unknown:?} ignored; the categories are {:?}",
            M::Var::LOG_CATEGORIES
        )))
    }

    EnterInitializationMode [INSTANTIATED, Both]
    fn fmi3EnterInitializationMode(c: fmi3Instance, toleranceDefined: fmi3Boolean,
        tolerance: fmi3Float64, startTime: fmi3Float64, stopTimeDefined: fmi3Boolean,
        stopTime: fmi3Float64) => |inst| {
        inst.setup_experiment(toleranceDefined.then_some(tolerance), startTime,
            stopTimeDefined.then_some(stopTime))?;
        inst.enter_initialization_mode()
    }

    ExitInitializationMode [INIT, Both]
    fn fmi3ExitInitializationMode(c: fmi3Instance) => |inst| { inst.exit_initialization_mode() }

    EnterEventMode [EVENT | CONTINUOUS | STEP, Both]
    fn fmi3EnterEventMode(c: fmi3Instance) => |inst| {
        if inst.kind == Kind::CoSimulation {
            return not_provided("hasEventMode is false (the instance has eventModeUsed = false): Co-Simulation never enters Event Mode");
        }
        inst.enter_event_mode()
    }

    Terminate [EVENT | CONTINUOUS | STEP | DISCARDED | RECONFIG, Both]
    fn fmi3Terminate(c: fmi3Instance) => |inst| { inst.terminate() }

    Reset [ANY, Both]
    fn fmi3Reset(c: fmi3Instance) => |inst| { inst.reset() }

    GetFloat32 [GET, Both]
    fn fmi3GetFloat32(c: fmi3Instance, vr: *const fmi3ValueReference, nvr: usize,
        _values: *mut fmi3Float32, _nValues: usize) => |_| {
        none_of_type(unsafe { slice(vr, nvr, "valueReferences")? }, "Float32")
    }

    GetFloat64 [GET, Both]
    fn fmi3GetFloat64(c: fmi3Instance, vr: *const fmi3ValueReference, nvr: usize,
        values: *mut fmi3Float64, nValues: usize) => |inst| {
        scalars(nvr, nValues)?;
        get_float64(inst, unsafe { slice(vr, nvr, "valueReferences")? },
            unsafe { slice_mut(values, nvr, "values")? })
    }

    GetInt8 [GET, Both]
    fn fmi3GetInt8(c: fmi3Instance, vr: *const fmi3ValueReference, nvr: usize,
        _values: *mut fmi3Int8, _nValues: usize) => |_| {
        none_of_type(unsafe { slice(vr, nvr, "valueReferences")? }, "Int8")
    }

    GetUInt8 [GET, Both]
    fn fmi3GetUInt8(c: fmi3Instance, vr: *const fmi3ValueReference, nvr: usize,
        _values: *mut fmi3UInt8, _nValues: usize) => |_| {
        none_of_type(unsafe { slice(vr, nvr, "valueReferences")? }, "UInt8")
    }

    GetInt16 [GET, Both]
    fn fmi3GetInt16(c: fmi3Instance, vr: *const fmi3ValueReference, nvr: usize,
        _values: *mut fmi3Int16, _nValues: usize) => |_| {
        none_of_type(unsafe { slice(vr, nvr, "valueReferences")? }, "Int16")
    }

    GetUInt16 [GET, Both]
    fn fmi3GetUInt16(c: fmi3Instance, vr: *const fmi3ValueReference, nvr: usize,
        _values: *mut fmi3UInt16, _nValues: usize) => |_| {
        none_of_type(unsafe { slice(vr, nvr, "valueReferences")? }, "UInt16")
    }

    GetInt32 [GET, Both]
    fn fmi3GetInt32(c: fmi3Instance, vr: *const fmi3ValueReference, nvr: usize,
        values: *mut fmi3Int32, nValues: usize) => |inst| {
        scalars(nvr, nValues)?;
        let vr = unsafe { slice(vr, nvr, "valueReferences")? };
        integer_kind::<M>(vr, false)?;
        inst.get_integer(vr, unsafe { slice_mut(values, nvr, "values")? })
    }

    GetUInt32 [GET, Both]
    fn fmi3GetUInt32(c: fmi3Instance, vr: *const fmi3ValueReference, nvr: usize,
        _values: *mut fmi3UInt32, _nValues: usize) => |_| {
        none_of_type(unsafe { slice(vr, nvr, "valueReferences")? }, "UInt32")
    }

    GetInt64 [GET, Both]
    fn fmi3GetInt64(c: fmi3Instance, vr: *const fmi3ValueReference, nvr: usize,
        values: *mut fmi3Int64, nValues: usize) => |inst| {
        scalars(nvr, nValues)?;
        get_int64(inst, unsafe { slice(vr, nvr, "valueReferences")? },
            unsafe { slice_mut(values, nvr, "values")? })
    }

    GetUInt64 [GET, Both]
    fn fmi3GetUInt64(c: fmi3Instance, vr: *const fmi3ValueReference, nvr: usize,
        _values: *mut fmi3UInt64, _nValues: usize) => |_| {
        none_of_type(unsafe { slice(vr, nvr, "valueReferences")? }, "UInt64")
    }

    GetBoolean [GET, Both]
    fn fmi3GetBoolean(c: fmi3Instance, vr: *const fmi3ValueReference, nvr: usize,
        values: *mut fmi3Boolean, nValues: usize) => |inst| {
        scalars(nvr, nValues)?;
        inst.get_boolean(unsafe { slice(vr, nvr, "valueReferences")? },
            unsafe { slice_mut(values, nvr, "values")? })
    }

    GetString [GET, Both]
    fn fmi3GetString(c: fmi3Instance, vr: *const fmi3ValueReference, nvr: usize,
        values: *mut fmi3String, nValues: usize) => |inst| {
        scalars(nvr, nValues)?;
        unsafe { slice_mut(values, nvr, "values")? };
        inst.string_variable(unsafe { slice(vr, nvr, "valueReferences")? })
    }

    GetBinary [GET, Both]
    fn fmi3GetBinary(c: fmi3Instance, vr: *const fmi3ValueReference, nvr: usize,
        _valueSizes: *mut usize, _values: *mut fmi3Binary, _nValues: usize) => |_| {
        none_of_type(unsafe { slice(vr, nvr, "valueReferences")? }, "Binary")
    }

    GetClock [GET, Both]
    fn fmi3GetClock(c: fmi3Instance, _vr: *const fmi3ValueReference, _nvr: usize,
        _values: *mut fmi3Clock) => |_| { no_clocks() }

    SetFloat32 [SET_FLOAT, Both]
    fn fmi3SetFloat32(c: fmi3Instance, vr: *const fmi3ValueReference, nvr: usize,
        _values: *const fmi3Float32, _nValues: usize) => |_| {
        none_of_type(unsafe { slice(vr, nvr, "valueReferences")? }, "Float32")
    }

    SetFloat64 [SET_FLOAT, Both]
    fn fmi3SetFloat64(c: fmi3Instance, vr: *const fmi3ValueReference, nvr: usize,
        values: *const fmi3Float64, nValues: usize) => |inst| {
        scalars(nvr, nValues)?;
        set_float64(inst, unsafe { slice(vr, nvr, "valueReferences")? },
            unsafe { slice(values, nvr, "values")? })
    }

    SetInt8 [SET_DISCRETE, Both]
    fn fmi3SetInt8(c: fmi3Instance, vr: *const fmi3ValueReference, nvr: usize,
        _values: *const fmi3Int8, _nValues: usize) => |_| {
        none_of_type(unsafe { slice(vr, nvr, "valueReferences")? }, "Int8")
    }

    SetUInt8 [SET_DISCRETE, Both]
    fn fmi3SetUInt8(c: fmi3Instance, vr: *const fmi3ValueReference, nvr: usize,
        _values: *const fmi3UInt8, _nValues: usize) => |_| {
        none_of_type(unsafe { slice(vr, nvr, "valueReferences")? }, "UInt8")
    }

    SetInt16 [SET_DISCRETE, Both]
    fn fmi3SetInt16(c: fmi3Instance, vr: *const fmi3ValueReference, nvr: usize,
        _values: *const fmi3Int16, _nValues: usize) => |_| {
        none_of_type(unsafe { slice(vr, nvr, "valueReferences")? }, "Int16")
    }

    SetUInt16 [SET_DISCRETE, Both]
    fn fmi3SetUInt16(c: fmi3Instance, vr: *const fmi3ValueReference, nvr: usize,
        _values: *const fmi3UInt16, _nValues: usize) => |_| {
        none_of_type(unsafe { slice(vr, nvr, "valueReferences")? }, "UInt16")
    }

    SetInt32 [SET_DISCRETE, Both]
    fn fmi3SetInt32(c: fmi3Instance, vr: *const fmi3ValueReference, nvr: usize,
        values: *const fmi3Int32, nValues: usize) => |inst| {
        scalars(nvr, nValues)?;
        let vr = unsafe { slice(vr, nvr, "valueReferences")? };
        integer_kind::<M>(vr, false)?;
        inst.set_integer(vr, unsafe { slice(values, nvr, "values")? })
    }

    SetUInt32 [SET_DISCRETE, Both]
    fn fmi3SetUInt32(c: fmi3Instance, vr: *const fmi3ValueReference, nvr: usize,
        _values: *const fmi3UInt32, _nValues: usize) => |_| {
        none_of_type(unsafe { slice(vr, nvr, "valueReferences")? }, "UInt32")
    }

    SetInt64 [SET_DISCRETE, Both]
    fn fmi3SetInt64(c: fmi3Instance, vr: *const fmi3ValueReference, nvr: usize,
        values: *const fmi3Int64, nValues: usize) => |inst| {
        scalars(nvr, nValues)?;
        set_int64(inst, unsafe { slice(vr, nvr, "valueReferences")? },
            unsafe { slice(values, nvr, "values")? })
    }

    SetUInt64 [SET_DISCRETE, Both]
    fn fmi3SetUInt64(c: fmi3Instance, vr: *const fmi3ValueReference, nvr: usize,
        _values: *const fmi3UInt64, _nValues: usize) => |_| {
        none_of_type(unsafe { slice(vr, nvr, "valueReferences")? }, "UInt64")
    }

    SetBoolean [SET_DISCRETE, Both]
    fn fmi3SetBoolean(c: fmi3Instance, vr: *const fmi3ValueReference, nvr: usize,
        values: *const fmi3Boolean, nValues: usize) => |inst| {
        scalars(nvr, nValues)?;
        inst.set_boolean(unsafe { slice(vr, nvr, "valueReferences")? },
            unsafe { slice(values, nvr, "values")? })
    }

    SetString [SET_DISCRETE, Both]
    fn fmi3SetString(c: fmi3Instance, vr: *const fmi3ValueReference, nvr: usize,
        values: *const fmi3String, nValues: usize) => |inst| {
        scalars(nvr, nValues)?;
        unsafe { slice(values, nvr, "values")? };
        inst.string_variable(unsafe { slice(vr, nvr, "valueReferences")? })
    }

    SetBinary [SET_DISCRETE, Both]
    fn fmi3SetBinary(c: fmi3Instance, vr: *const fmi3ValueReference, nvr: usize,
        _valueSizes: *const usize, _values: *const fmi3Binary, _nValues: usize) => |_| {
        none_of_type(unsafe { slice(vr, nvr, "valueReferences")? }, "Binary")
    }

    SetClock [SET_DISCRETE, Both]
    fn fmi3SetClock(c: fmi3Instance, _vr: *const fmi3ValueReference, _nvr: usize,
        _values: *const fmi3Clock) => |_| { no_clocks() }

    GetNumberOfVariableDependencies [ANY, Both]
    fn fmi3GetNumberOfVariableDependencies(c: fmi3Instance, vr: fmi3ValueReference,
        nDependencies: *mut usize) => |inst| {
        *unsafe { out(nDependencies, "nDependencies")? } = dependencies_of(inst, vr)?.len();
        Ok(Outcome::Ok)
    }

    GetVariableDependencies [ANY, Both]
    fn fmi3GetVariableDependencies(c: fmi3Instance, dependent: fmi3ValueReference,
        elementIndicesOfDependent: *mut usize, independents: *mut fmi3ValueReference,
        elementIndicesOfIndependents: *mut usize, dependencyKinds: *mut fmi3DependencyKind,
        nDependencies: usize) => |inst| {
        let on = dependencies_of(inst, dependent)?;
        let n = counted(nDependencies, on.len(), dependent)?;
        write_dependencies(on,
            unsafe { slice_mut(elementIndicesOfDependent, n, "elementIndicesOfDependent")? },
            unsafe { slice_mut(independents, n, "independents")? },
            unsafe { slice_mut(elementIndicesOfIndependents, n, "elementIndicesOfIndependents")? },
            unsafe { slice_mut(dependencyKinds, n, "dependencyKinds")? })
    }

    GetFMUState [ANY, Both]
    fn fmi3GetFMUState(c: fmi3Instance, FMUState: *mut fmi3FMUState) => |inst| {
        enabled(M::Var::CAPABILITIES.can_get_and_set_fmu_state, "canGetAndSetFMUState")?;
        unsafe { store(out(FMUState, "FMUState")?, inst.snapshot()) }
    }

    SetFMUState [ANY, Both]
    fn fmi3SetFMUState(c: fmi3Instance, FMUState: fmi3FMUState) => |inst| {
        enabled(M::Var::CAPABILITIES.can_get_and_set_fmu_state, "canGetAndSetFMUState")?;
        inst.restore(unsafe { snapshot::<M>(FMUState)? })
    }

    FreeFMUState [ANY, Both]
    fn fmi3FreeFMUState(c: fmi3Instance, FMUState: *mut fmi3FMUState) => |_| {
        enabled(M::Var::CAPABILITIES.can_get_and_set_fmu_state, "canGetAndSetFMUState")?;
        let slot = unsafe { out(FMUState, "FMUState")? };
        if slot.is_null() {
            return Ok(Outcome::Ok);
        }
        unsafe { snapshot::<M>(*slot)? }.magic = 0;
        // SAFETY: a live snapshot was created by Box::into_raw in `store`.
        drop(unsafe { Box::from_raw(slot.cast::<Snapshot<M>>()) });
        *slot = ptr::null_mut();
        Ok(Outcome::Ok)
    }

    SerializedFMUStateSize [ANY, Both]
    fn fmi3SerializedFMUStateSize(c: fmi3Instance, FMUState: fmi3FMUState,
        size: *mut usize) => |_| {
        enabled(M::Var::CAPABILITIES.can_serialize_fmu_state, "canSerializeFMUState")?;
        let s = unsafe { snapshot::<M>(FMUState)? };
        *unsafe { out(size, "size")? } = s.serialize_for(M::Var::INSTANTIATION_TOKEN).len();
        Ok(Outcome::Ok)
    }

    SerializeFMUState [ANY, Both]
    fn fmi3SerializeFMUState(c: fmi3Instance, FMUState: fmi3FMUState,
        serializedState: *mut fmi3Byte, size: usize) => |_| {
        enabled(M::Var::CAPABILITIES.can_serialize_fmu_state, "canSerializeFMUState")?;
        let bytes = unsafe { snapshot::<M>(FMUState)? }.serialize_for(M::Var::INSTANTIATION_TOKEN);
        if size < bytes.len() {
            return error(format_args!(
                "size = {size} is too small: the state needs {} bytes (fmi3SerializedFMUStateSize)",
                bytes.len()
            ));
        }
        unsafe { slice_mut(serializedState, bytes.len(), "serializedState")? }
            .copy_from_slice(&bytes);
        Ok(Outcome::Ok)
    }

    DeserializeFMUState [ANY, Both]
    fn fmi3DeserializeFMUState(c: fmi3Instance, serializedState: *const fmi3Byte, size: usize,
        FMUState: *mut fmi3FMUState) => |_| {
        enabled(M::Var::CAPABILITIES.can_serialize_fmu_state, "canSerializeFMUState")?;
        let slot = unsafe { out(FMUState, "FMUState")? };
        let bytes = unsafe { slice(serializedState, size, "serializedState")? };
        let s = Snapshot::<M>::deserialize_for(bytes, M::Var::INSTANTIATION_TOKEN)?;
        unsafe { store(slot, s) }
    }

    GetDirectionalDerivative [DERIVATIVES, Both]
    fn fmi3GetDirectionalDerivative(c: fmi3Instance, unknowns: *const fmi3ValueReference,
        nUnknowns: usize, knowns: *const fmi3ValueReference, nKnowns: usize,
        seed: *const fmi3Float64, nSeed: usize, sensitivity: *mut fmi3Float64,
        nSensitivity: usize) => |inst| {
        let caps = M::Var::CAPABILITIES;
        enabled(caps.provides_directional_derivative, "providesDirectionalDerivatives")?;
        if (nSeed, nSensitivity) != (nKnowns, nUnknowns) {
            return error(format_args!("nSeed = {nSeed} must be nKnowns = {nKnowns} and nSensitivity = {nSensitivity} must be nUnknowns = {nUnknowns}"));
        }
        inst.directional_derivative(unsafe { slice(unknowns, nUnknowns, "unknowns")? },
            unsafe { slice(knowns, nKnowns, "knowns")? }, unsafe { slice(seed, nSeed, "seed")? },
            unsafe { slice_mut(sensitivity, nSensitivity, "sensitivity")? })
    }

    GetAdjointDerivative [DERIVATIVES, Both]
    fn fmi3GetAdjointDerivative(c: fmi3Instance, unknowns: *const fmi3ValueReference,
        nUnknowns: usize, knowns: *const fmi3ValueReference, nKnowns: usize,
        seed: *const fmi3Float64, nSeed: usize, sensitivity: *mut fmi3Float64,
        nSensitivity: usize) => |inst| {
        // The declaration's flag is the directional one's (md renders both from it).
        enabled(M::Var::CAPABILITIES.provides_directional_derivative, "providesAdjointDerivatives")?;
        if (nSeed, nSensitivity) != (nUnknowns, nKnowns) {
            return error(format_args!("nSeed = {nSeed} must be nUnknowns = {nUnknowns} and nSensitivity = {nSensitivity} must be nKnowns = {nKnowns}"));
        }
        adjoint(inst, unsafe { slice(unknowns, nUnknowns, "unknowns")? },
            unsafe { slice(knowns, nKnowns, "knowns")? }, unsafe { slice(seed, nSeed, "seed")? },
            unsafe { slice_mut(sensitivity, nSensitivity, "sensitivity")? })
    }

    EnterConfigurationMode [ANY, Both]
    fn fmi3EnterConfigurationMode(c: fmi3Instance) => |_| {
        not_provided("this FMU has no structural parameters: Configuration Mode does not exist for it")
    }

    ExitConfigurationMode [ANY, Both]
    fn fmi3ExitConfigurationMode(c: fmi3Instance) => |_| {
        not_provided("this FMU has no structural parameters: Configuration Mode does not exist for it")
    }

    GetIntervalDecimal [ANY, Both]
    fn fmi3GetIntervalDecimal(c: fmi3Instance, _vr: *const fmi3ValueReference, _nvr: usize,
        _intervals: *mut fmi3Float64, _qualifiers: *mut fmi3IntervalQualifier) => |_| { no_clocks() }

    GetIntervalFraction [ANY, Both]
    fn fmi3GetIntervalFraction(c: fmi3Instance, _vr: *const fmi3ValueReference, _nvr: usize,
        _counters: *mut fmi3UInt64, _resolutions: *mut fmi3UInt64,
        _qualifiers: *mut fmi3IntervalQualifier) => |_| { no_clocks() }

    GetShiftDecimal [ANY, Both]
    fn fmi3GetShiftDecimal(c: fmi3Instance, _vr: *const fmi3ValueReference, _nvr: usize,
        _shifts: *mut fmi3Float64) => |_| { no_clocks() }

    GetShiftFraction [ANY, Both]
    fn fmi3GetShiftFraction(c: fmi3Instance, _vr: *const fmi3ValueReference, _nvr: usize,
        _counters: *mut fmi3UInt64, _resolutions: *mut fmi3UInt64) => |_| { no_clocks() }

    SetIntervalDecimal [ANY, Both]
    fn fmi3SetIntervalDecimal(c: fmi3Instance, _vr: *const fmi3ValueReference, _nvr: usize,
        _intervals: *const fmi3Float64) => |_| { no_clocks() }

    SetIntervalFraction [ANY, Both]
    fn fmi3SetIntervalFraction(c: fmi3Instance, _vr: *const fmi3ValueReference, _nvr: usize,
        _counters: *const fmi3UInt64, _resolutions: *const fmi3UInt64) => |_| { no_clocks() }

    SetShiftDecimal [ANY, Both]
    fn fmi3SetShiftDecimal(c: fmi3Instance, _vr: *const fmi3ValueReference, _nvr: usize,
        _shifts: *const fmi3Float64) => |_| { no_clocks() }

    SetShiftFraction [ANY, Both]
    fn fmi3SetShiftFraction(c: fmi3Instance, _vr: *const fmi3ValueReference, _nvr: usize,
        _counters: *const fmi3UInt64, _resolutions: *const fmi3UInt64) => |_| { no_clocks() }

    EvaluateDiscreteStates [ANY, Both]
    fn fmi3EvaluateDiscreteStates(c: fmi3Instance) => |_| {
        not_provided("providesEvaluateDiscreteStates is false in modelDescription.xml: this FMU does not support the call")
    }

    UpdateDiscreteStates [EVENT, Both]
    fn fmi3UpdateDiscreteStates(c: fmi3Instance, discreteStatesNeedUpdate: *mut fmi3Boolean,
        terminateSimulation: *mut fmi3Boolean, nominalsOfContinuousStatesChanged: *mut fmi3Boolean,
        valuesOfContinuousStatesChanged: *mut fmi3Boolean, nextEventTimeDefined: *mut fmi3Boolean,
        nextEventTime: *mut fmi3Float64) => |inst| {
        let flags = unsafe { [
            out(discreteStatesNeedUpdate, "discreteStatesNeedUpdate")?,
            out(terminateSimulation, "terminateSimulation")?,
            out(nominalsOfContinuousStatesChanged, "nominalsOfContinuousStatesChanged")?,
            out(valuesOfContinuousStatesChanged, "valuesOfContinuousStatesChanged")?,
            out(nextEventTimeDefined, "nextEventTimeDefined")?,
        ] };
        let next = unsafe { out(nextEventTime, "nextEventTime")? };
        let outcome = inst.new_discrete_states()?;
        // No discrete states to iterate, no time events, never a stop.
        for f in flags {
            *f = false;
        }
        *next = 0.0;
        Ok(outcome)
    }

    EnterContinuousTimeMode [EVENT, ModelExchange]
    fn fmi3EnterContinuousTimeMode(c: fmi3Instance) => |inst| { inst.enter_continuous_time_mode() }

    CompletedIntegratorStep [CONTINUOUS, ModelExchange]
    fn fmi3CompletedIntegratorStep(c: fmi3Instance, _noSetFMUStatePriorToCurrentPoint: fmi3Boolean,
        enterEventMode: *mut fmi3Boolean, terminateSimulation: *mut fmi3Boolean) => |_| {
        let enter = unsafe { out(enterEventMode, "enterEventMode")? };
        let terminate = unsafe { out(terminateSimulation, "terminateSimulation")? };
        // Events are state events, found through the event indicators.
        (*enter, *terminate) = (false, false);
        Ok(Outcome::Ok)
    }

    SetTime [EVENT | CONTINUOUS, ModelExchange]
    fn fmi3SetTime(c: fmi3Instance, time: fmi3Float64) => |inst| { inst.set_time(time) }

    SetContinuousStates [CONTINUOUS, ModelExchange]
    fn fmi3SetContinuousStates(c: fmi3Instance, x: *const fmi3Float64, nx: usize) => |inst| {
        inst.set_continuous_states(unsafe { slice(x, nx, "continuousStates")? })
    }

    GetContinuousStateDerivatives [ME_READ, ModelExchange]
    fn fmi3GetContinuousStateDerivatives(c: fmi3Instance, derivatives: *mut fmi3Float64,
        nx: usize) => |inst| {
        inst.derivatives(unsafe { slice_mut(derivatives, nx, "derivatives")? })
    }

    GetEventIndicators [ME_READ, ModelExchange]
    fn fmi3GetEventIndicators(c: fmi3Instance, eventIndicators: *mut fmi3Float64,
        ni: usize) => |inst| {
        inst.event_indicators(unsafe { slice_mut(eventIndicators, ni, "eventIndicators")? })
    }

    GetContinuousStates [ME_READ, ModelExchange]
    fn fmi3GetContinuousStates(c: fmi3Instance, x: *mut fmi3Float64, nx: usize) => |inst| {
        inst.continuous_states(unsafe { slice_mut(x, nx, "continuousStates")? })
    }

    GetNominalsOfContinuousStates [ME_READ, ModelExchange]
    fn fmi3GetNominalsOfContinuousStates(c: fmi3Instance, nominals: *mut fmi3Float64,
        nx: usize) => |inst| {
        inst.nominals(unsafe { slice_mut(nominals, nx, "nominals")? })
    }

    GetNumberOfEventIndicators [ANY, ModelExchange]
    fn fmi3GetNumberOfEventIndicators(c: fmi3Instance, n: *mut usize) => |_| {
        *unsafe { out(n, "nEventIndicators")? } = M::Var::CAPABILITIES.number_of_event_indicators;
        Ok(Outcome::Ok)
    }

    GetNumberOfContinuousStates [ANY, ModelExchange]
    fn fmi3GetNumberOfContinuousStates(c: fmi3Instance, n: *mut usize) => |_| {
        *unsafe { out(n, "nContinuousStates")? } = M::Var::CAPABILITIES.number_of_continuous_states;
        Ok(Outcome::Ok)
    }

    // Only after Event Mode, which Co-Simulation never enters here (hasEventMode = false).
    EnterStepMode [EVENT, CoSimulation]
    fn fmi3EnterStepMode(c: fmi3Instance) => |inst| {
        inst.state = fmi_core::calls::State::StepComplete;
        Ok(Outcome::Ok)
    }

    GetOutputDerivatives [STEP | DISCARDED | TERMINATED, CoSimulation]
    fn fmi3GetOutputDerivatives(c: fmi3Instance, vr: *const fmi3ValueReference, nvr: usize,
        orders: *const fmi3Int32, values: *mut fmi3Float64, nValues: usize) => |inst| {
        let max = M::Var::CAPABILITIES.max_output_derivative_order;
        enabled(max >= 1, "maxOutputDerivativeOrder > 0")?;
        scalars(nvr, nValues)?;
        let orders = unsafe { slice(orders, nvr, "orders")? };
        if let Some(n) = orders.iter().find(|&&n| n < 1 || n as u32 > max) {
            return error(format_args!("order {n} is not available: maxOutputDerivativeOrder is {max}"));
        }
        inst.output_derivatives(unsafe { slice(vr, nvr, "valueReferences")? }, orders,
            unsafe { slice_mut(values, nvr, "values")? })
    }

    DoStep [STEP, CoSimulation]
    fn fmi3DoStep(c: fmi3Instance, currentCommunicationPoint: fmi3Float64,
        communicationStepSize: fmi3Float64, _noSetFMUStatePriorToCurrentPoint: fmi3Boolean,
        eventHandlingNeeded: *mut fmi3Boolean, terminateSimulation: *mut fmi3Boolean,
        earlyReturn: *mut fmi3Boolean, lastSuccessfulTime: *mut fmi3Float64) => |inst| {
        let flags = unsafe { [
            out(eventHandlingNeeded, "eventHandlingNeeded")?,
            out(terminateSimulation, "terminateSimulation")?,
            out(earlyReturn, "earlyReturn")?,
        ] };
        let last = unsafe { out(lastSuccessfulTime, "lastSuccessfulTime")? };
        // No event inside a step, a limit is a flag, never a stop; never early.
        for f in flags {
            *f = false;
        }
        let result = inst.do_step(currentCommunicationPoint, communicationStepSize);
        *last = inst.time;
        result
    }

    ActivateModelPartition [ANY, Both]
    fn fmi3ActivateModelPartition(c: fmi3Instance, _clockReference: fmi3ValueReference,
        _activationTime: fmi3Float64) => |_| {
        not_provided("Scheduled Execution is not provided (no <ScheduledExecution> in modelDescription.xml)")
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
            /// Pointers as the FMI 3.0 standard defines them.
            #[allow(clippy::unused_unit, clippy::too_many_arguments)]
            pub unsafe fn $free<M: Model>($($farg: $fty),*) -> $fret $fbody
        )*
        $(
            /// # Safety
            /// Pointers as the FMI 3.0 standard defines them.
            #[inline(always)]
            #[allow(clippy::too_many_arguments)]
            pub unsafe fn $name<M: Model>($c: $cty $(, $arg: $ty)*) -> fmi3Status {
                run::<M>($c, Call::$call, |$inst: &mut Instance<M>| $body)
            }
        )*
    };
}

fmi3_functions!(generic_functions);

/// fmi3Instantiate*: NULL with a logged reason (when there is a logger) for
/// an empty name, a wrong token or an interface this FMU does not provide.
///
/// # Safety
/// Pointers as the FMI 3.0 standard defines them.
#[allow(clippy::too_many_arguments)]
unsafe fn instantiate<M: Model>(
    call: &str,
    kind: Kind,
    instance_name: fmi3String,
    token: fmi3String,
    logging_on: bool,
    environment: fmi3InstanceEnvironment,
    log_message: fmi3LogMessageCallback,
    refusal: Option<&str>,
) -> fmi3Instance {
    let instantiate = || -> std::result::Result<Box<Instance<M>>, (Logger, String)> {
        let name = unsafe { string(instance_name, "instanceName") }.unwrap_or("");
        let shown = if name.is_empty() { "?" } else { name };
        let logger = Logger::new_fmi3(log_message, environment, shown, logging_on);
        if let Some(why) = refusal {
            return Err((logger, why.to_string()));
        }
        if name.is_empty() {
            return Err((logger, "instanceName must be a non-empty string".into()));
        }
        let expected = M::Var::INSTANTIATION_TOKEN;
        match unsafe { string(token, "instantiationToken") } {
            Ok(t) if t == expected && !expected.is_empty() => {}
            Ok(t) => return Err((logger, format!(
                "instantiationToken {t} does not match this binary's {expected}: the modelDescription.xml and the binary come from different builds"
            ))),
            Err(_) => return Err((logger, "instantiationToken is NULL or not valid UTF-8".into())),
        }
        Ok(Box::new(Instance::<M>::new(logger, kind)))
    };
    match catch_unwind(AssertUnwindSafe(instantiate)) {
        Ok(Ok(instance)) => {
            instance.logger.log_call(|| {
                format!(
                    "{call}: instance {} created for {}",
                    instance.logger.instance_name(),
                    kind.name()
                )
            });
            Box::into_raw(instance).cast()
        }
        Ok(Err((logger, message))) => {
            logger.log_status(fmi3Error, &format!("{call}: {message}"));
            ptr::null_mut()
        }
        Err(_) => ptr::null_mut(),
    }
}

/// The `#[no_mangle]` shim of each row of the table, forwarding to its generic function.
#[doc(hidden)]
#[macro_export]
macro_rules! __fmi3_shims {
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
            /// Pointers as the FMI 3.0 standard defines them.
            #[no_mangle]
            #[allow(unsafe_code, non_snake_case, clippy::unused_unit, clippy::too_many_arguments)]
            pub unsafe extern "C" fn $free($($farg: $fty),*) -> $fret {
                unsafe { $crate::export::$free::<$model>($($farg),*) }
            }
        )*
        $(
            /// # Safety
            /// Pointers as the FMI 3.0 standard defines them.
            #[no_mangle]
            #[allow(unsafe_code, non_snake_case, clippy::too_many_arguments)]
            pub unsafe extern "C" fn $name($($arg: $ty),*) -> fmi3Status {
                unsafe { $crate::export::$name::<$model>($($arg),*) }
            }
        )*
    };
}

/// The 75 `fmi3*` symbols of a model: invoke it once in the model's crate, in a
/// module of its own, in the FMI 3.0 build (`fmi3::export_fmu3!(crate::MyModel);`).
#[macro_export]
macro_rules! export_fmu3 {
    ($model:ty) => {
        $crate::fmi3_functions!($crate::__fmi3_shims[$model]);
    };
}
