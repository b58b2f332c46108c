//! Compile-time proof that our C types and the signatures of all 44 functions
//! that `export_fmu!` exports (here for the layer's test model) are those of the
//! standard header, as bound by `fmi-sys`: a mismatch in any argument or return
//! type fails to compile.
mod mock;

use fmi2::types as ours;
use fmi_sys::fmi2 as sys;
use mock::export;
use std::mem::{align_of, offset_of, size_of};

/// Type equality, checked by the compiler.
fn same<T>(_: &T, _: &T) {}

#[test]
fn every_exported_function_has_the_header_signature() {
    let _: sys::fmi2GetTypesPlatformTYPE = Some(export::fmi2GetTypesPlatform);
    let _: sys::fmi2GetVersionTYPE = Some(export::fmi2GetVersion);
    let _: sys::fmi2SetDebugLoggingTYPE = Some(export::fmi2SetDebugLogging);
    // These two take a struct of ours, which is a different Rust type than
    // fmi-sys's: the other arguments are checked here, the structs' layout below.
    let _: unsafe extern "C" fn(
        sys::fmi2String,
        sys::fmi2Type,
        sys::fmi2String,
        sys::fmi2String,
        *const ours::fmi2CallbackFunctions,
        sys::fmi2Boolean,
        sys::fmi2Boolean,
    ) -> sys::fmi2Component = export::fmi2Instantiate;
    let _: sys::fmi2FreeInstanceTYPE = Some(export::fmi2FreeInstance);
    let _: sys::fmi2SetupExperimentTYPE = Some(export::fmi2SetupExperiment);
    let _: sys::fmi2EnterInitializationModeTYPE = Some(export::fmi2EnterInitializationMode);
    let _: sys::fmi2ExitInitializationModeTYPE = Some(export::fmi2ExitInitializationMode);
    let _: sys::fmi2TerminateTYPE = Some(export::fmi2Terminate);
    let _: sys::fmi2ResetTYPE = Some(export::fmi2Reset);
    let _: sys::fmi2GetRealTYPE = Some(export::fmi2GetReal);
    let _: sys::fmi2GetIntegerTYPE = Some(export::fmi2GetInteger);
    let _: sys::fmi2GetBooleanTYPE = Some(export::fmi2GetBoolean);
    let _: sys::fmi2GetStringTYPE = Some(export::fmi2GetString);
    let _: sys::fmi2SetRealTYPE = Some(export::fmi2SetReal);
    let _: sys::fmi2SetIntegerTYPE = Some(export::fmi2SetInteger);
    let _: sys::fmi2SetBooleanTYPE = Some(export::fmi2SetBoolean);
    let _: sys::fmi2SetStringTYPE = Some(export::fmi2SetString);
    let _: sys::fmi2GetFMUstateTYPE = Some(export::fmi2GetFMUstate);
    let _: sys::fmi2SetFMUstateTYPE = Some(export::fmi2SetFMUstate);
    let _: sys::fmi2FreeFMUstateTYPE = Some(export::fmi2FreeFMUstate);
    let _: sys::fmi2SerializedFMUstateSizeTYPE = Some(export::fmi2SerializedFMUstateSize);
    let _: sys::fmi2SerializeFMUstateTYPE = Some(export::fmi2SerializeFMUstate);
    let _: sys::fmi2DeSerializeFMUstateTYPE = Some(export::fmi2DeSerializeFMUstate);
    let _: sys::fmi2GetDirectionalDerivativeTYPE = Some(export::fmi2GetDirectionalDerivative);
    let _: sys::fmi2EnterEventModeTYPE = Some(export::fmi2EnterEventMode);
    let _: unsafe extern "C" fn(sys::fmi2Component, *mut ours::fmi2EventInfo) -> sys::fmi2Status =
        export::fmi2NewDiscreteStates;
    let _: sys::fmi2EnterContinuousTimeModeTYPE = Some(export::fmi2EnterContinuousTimeMode);
    let _: sys::fmi2CompletedIntegratorStepTYPE = Some(export::fmi2CompletedIntegratorStep);
    let _: sys::fmi2SetTimeTYPE = Some(export::fmi2SetTime);
    let _: sys::fmi2SetContinuousStatesTYPE = Some(export::fmi2SetContinuousStates);
    let _: sys::fmi2GetDerivativesTYPE = Some(export::fmi2GetDerivatives);
    let _: sys::fmi2GetEventIndicatorsTYPE = Some(export::fmi2GetEventIndicators);
    let _: sys::fmi2GetContinuousStatesTYPE = Some(export::fmi2GetContinuousStates);
    let _: sys::fmi2GetNominalsOfContinuousStatesTYPE =
        Some(export::fmi2GetNominalsOfContinuousStates);
    let _: sys::fmi2SetRealInputDerivativesTYPE = Some(export::fmi2SetRealInputDerivatives);
    let _: sys::fmi2GetRealOutputDerivativesTYPE = Some(export::fmi2GetRealOutputDerivatives);
    let _: sys::fmi2DoStepTYPE = Some(export::fmi2DoStep);
    let _: sys::fmi2CancelStepTYPE = Some(export::fmi2CancelStep);
    let _: sys::fmi2GetStatusTYPE = Some(export::fmi2GetStatus);
    let _: sys::fmi2GetRealStatusTYPE = Some(export::fmi2GetRealStatus);
    let _: sys::fmi2GetIntegerStatusTYPE = Some(export::fmi2GetIntegerStatus);
    let _: sys::fmi2GetBooleanStatusTYPE = Some(export::fmi2GetBooleanStatus);
    let _: sys::fmi2GetStringStatusTYPE = Some(export::fmi2GetStringStatus);
}

/// The names above are exactly the functions the header declares.
pub const EXPORTED: [&str; 44] = [
    "fmi2GetTypesPlatform",
    "fmi2GetVersion",
    "fmi2SetDebugLogging",
    "fmi2Instantiate",
    "fmi2FreeInstance",
    "fmi2SetupExperiment",
    "fmi2EnterInitializationMode",
    "fmi2ExitInitializationMode",
    "fmi2Terminate",
    "fmi2Reset",
    "fmi2GetReal",
    "fmi2GetInteger",
    "fmi2GetBoolean",
    "fmi2GetString",
    "fmi2SetReal",
    "fmi2SetInteger",
    "fmi2SetBoolean",
    "fmi2SetString",
    "fmi2GetFMUstate",
    "fmi2SetFMUstate",
    "fmi2FreeFMUstate",
    "fmi2SerializedFMUstateSize",
    "fmi2SerializeFMUstate",
    "fmi2DeSerializeFMUstate",
    "fmi2GetDirectionalDerivative",
    "fmi2EnterEventMode",
    "fmi2NewDiscreteStates",
    "fmi2EnterContinuousTimeMode",
    "fmi2CompletedIntegratorStep",
    "fmi2SetTime",
    "fmi2SetContinuousStates",
    "fmi2GetDerivatives",
    "fmi2GetEventIndicators",
    "fmi2GetContinuousStates",
    "fmi2GetNominalsOfContinuousStates",
    "fmi2SetRealInputDerivatives",
    "fmi2GetRealOutputDerivatives",
    "fmi2DoStep",
    "fmi2CancelStep",
    "fmi2GetStatus",
    "fmi2GetRealStatus",
    "fmi2GetIntegerStatus",
    "fmi2GetBooleanStatus",
    "fmi2GetStringStatus",
];

#[test]
fn the_list_is_the_header_and_has_44_functions() {
    let header = include_str!(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/tests/fmi2Functions.symbols"
    ));
    let mut declared: Vec<&str> = header.split_whitespace().collect();
    let mut ours: Vec<&str> = EXPORTED.to_vec();
    declared.sort();
    ours.sort();
    assert_eq!(ours, declared);
    assert_eq!(ours.len(), 44);
}

#[test]
fn callback_struct_and_event_info_have_the_header_layout() {
    assert_eq!(
        size_of::<ours::fmi2CallbackFunctions>(),
        size_of::<sys::fmi2CallbackFunctions>()
    );
    assert_eq!(
        align_of::<ours::fmi2CallbackFunctions>(),
        align_of::<sys::fmi2CallbackFunctions>()
    );
    assert_eq!(
        offset_of!(ours::fmi2CallbackFunctions, logger),
        offset_of!(sys::fmi2CallbackFunctions, logger)
    );
    assert_eq!(
        offset_of!(ours::fmi2CallbackFunctions, allocateMemory),
        offset_of!(sys::fmi2CallbackFunctions, allocateMemory)
    );
    assert_eq!(
        offset_of!(ours::fmi2CallbackFunctions, freeMemory),
        offset_of!(sys::fmi2CallbackFunctions, freeMemory)
    );
    assert_eq!(
        offset_of!(ours::fmi2CallbackFunctions, stepFinished),
        offset_of!(sys::fmi2CallbackFunctions, stepFinished)
    );
    assert_eq!(
        offset_of!(ours::fmi2CallbackFunctions, componentEnvironment),
        offset_of!(sys::fmi2CallbackFunctions, componentEnvironment)
    );
    let a: ours::fmi2CallbackFunctions = unsafe { std::mem::zeroed() };
    let b: sys::fmi2CallbackFunctions = unsafe { std::mem::zeroed() };
    same(&a.logger, &b.logger);
    same(&a.allocateMemory, &b.allocateMemory);
    same(&a.freeMemory, &b.freeMemory);
    same(&a.stepFinished, &b.stepFinished);
    same(&a.componentEnvironment, &b.componentEnvironment);

    assert_eq!(
        size_of::<ours::fmi2EventInfo>(),
        size_of::<sys::fmi2EventInfo>()
    );
    assert_eq!(
        offset_of!(ours::fmi2EventInfo, nextEventTime),
        offset_of!(sys::fmi2EventInfo, nextEventTime)
    );
}

#[test]
fn constants_are_the_header_values() {
    assert_eq!(ours::fmi2OK, sys::fmi2Status_fmi2OK);
    assert_eq!(ours::fmi2Warning, sys::fmi2Status_fmi2Warning);
    assert_eq!(ours::fmi2Discard, sys::fmi2Status_fmi2Discard);
    assert_eq!(ours::fmi2Error, sys::fmi2Status_fmi2Error);
    assert_eq!(ours::fmi2Fatal, sys::fmi2Status_fmi2Fatal);
    assert_eq!(ours::fmi2Pending, sys::fmi2Status_fmi2Pending);
    assert_eq!(ours::fmi2CoSimulation, sys::fmi2Type_fmi2CoSimulation);
    assert_eq!(ours::fmi2ModelExchange, sys::fmi2Type_fmi2ModelExchange);
    assert_eq!(ours::fmi2DoStepStatus, sys::fmi2StatusKind_fmi2DoStepStatus);
    assert_eq!(
        ours::fmi2PendingStatus,
        sys::fmi2StatusKind_fmi2PendingStatus
    );
    assert_eq!(
        ours::fmi2LastSuccessfulTime,
        sys::fmi2StatusKind_fmi2LastSuccessfulTime
    );
    assert_eq!(ours::fmi2Terminated, sys::fmi2StatusKind_fmi2Terminated);
    assert_eq!(ours::fmi2True as u32, sys::fmi2True);
    assert_eq!(ours::fmi2False as u32, sys::fmi2False);
    assert_eq!(ours::TYPES_PLATFORM, &sys::fmi2TypesPlatform[..]);
    assert_eq!(ours::VERSION, &sys::fmi2Version[..]);
    let (x, y): (ours::fmi2Real, sys::fmi2Real) = (0.0, 0.0);
    same(&x, &y);
    let (x, y): (ours::fmi2Boolean, sys::fmi2Boolean) = (0, 0);
    same(&x, &y);
    let (x, y): (ours::fmi2ValueReference, sys::fmi2ValueReference) = (0, 0);
    same(&x, &y);
}
