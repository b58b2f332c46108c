//! The C types of `fmi3PlatformTypes.h` and `fmi3FunctionTypes.h`. Enums from
//! the host are plain integers (a Rust enum holding a made-up value would be
//! undefined behaviour); `fmi3Boolean` is C's 1-byte `bool`, not an int as in
//! FMI 2.0. `tests/abi.rs` checks them against fmi-sys's bindings.
#![allow(non_camel_case_types, non_upper_case_globals, non_snake_case)]

use std::os::raw::{c_char, c_uint, c_void};

pub type fmi3Instance = *mut c_void;
pub type fmi3InstanceEnvironment = *mut c_void;
pub type fmi3FMUState = *mut c_void;
pub type fmi3ValueReference = u32;
pub type fmi3Float32 = f32;
pub type fmi3Float64 = f64;
pub type fmi3Int8 = i8;
pub type fmi3UInt8 = u8;
pub type fmi3Int16 = i16;
pub type fmi3UInt16 = u16;
pub type fmi3Int32 = i32;
pub type fmi3UInt32 = u32;
pub type fmi3Int64 = i64;
pub type fmi3UInt64 = u64;
pub type fmi3Boolean = bool;
pub type fmi3Char = c_char;
pub type fmi3String = *const fmi3Char;
pub type fmi3Byte = u8;
pub type fmi3Binary = *const fmi3Byte;
pub type fmi3Clock = bool;

pub type fmi3Status = c_uint;
pub const fmi3OK: fmi3Status = 0;
pub const fmi3Warning: fmi3Status = 1;
pub const fmi3Discard: fmi3Status = 2;
pub const fmi3Error: fmi3Status = 3;
pub const fmi3Fatal: fmi3Status = 4;

pub type fmi3DependencyKind = c_uint;
pub type fmi3IntervalQualifier = c_uint;

/// The core's logger takes this callback type (`fmi_core::logging::LogMessage3`).
pub type fmi3LogMessageCallback = fmi_core::logging::LogMessage3;
pub type fmi3ClockUpdateCallback =
    Option<unsafe extern "C" fn(instanceEnvironment: fmi3InstanceEnvironment)>;
pub type fmi3IntermediateUpdateCallback = Option<
    unsafe extern "C" fn(
        instanceEnvironment: fmi3InstanceEnvironment,
        intermediateUpdateTime: fmi3Float64,
        intermediateVariableSetRequested: fmi3Boolean,
        intermediateVariableGetAllowed: fmi3Boolean,
        intermediateStepFinished: fmi3Boolean,
        canReturnEarly: fmi3Boolean,
        earlyReturnRequested: *mut fmi3Boolean,
        earlyReturnTime: *mut fmi3Float64,
    ),
>;
pub type fmi3LockPreemptionCallback = Option<unsafe extern "C" fn()>;
pub type fmi3UnlockPreemptionCallback = Option<unsafe extern "C" fn()>;

/// `fmi3Version` of the standard header.
pub const VERSION: &[u8] = b"3.0\0";

// The core reports its own status codes; they are fmi3Status's, passed on unchanged.
const _: () = {
    use fmi_core::status as core;
    assert!(fmi3OK == core::OK && fmi3Warning == core::WARNING && fmi3Discard == core::DISCARD);
    assert!(fmi3Error == core::ERROR && fmi3Fatal == core::FATAL);
};
