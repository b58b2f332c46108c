//! Compile-time proof that the table of FMI 2.0 functions (`fmi2_functions!`),
//! from which `export_fmu!` generates the 44 exports, has the signatures of the
//! standard header as bound by `fmi-sys`, and that our C types are the header's:
//! a mismatch in any argument or return type fails to compile. At run time: the
//! table covers every function of the header, each export is a function of its
//! own, and the structs have the header's layout.
mod mock;

use fmi2::types as ours;
use fmi_sys::fmi2 as sys;
use mock::export;
use std::mem::{align_of, offset_of, size_of};

/// Type equality, checked by the compiler.
fn same<T>(_: &T, _: &T) {}

/// The table of `fmi2::export` read with the header's types: each row's
/// signature must be the type of the header's function of the same name (a
/// field of fmi-sys's `Fmi2Binding`), or this does not compile. The shims are
/// the same rows with our types, which the tests below prove equal to the
/// header's.
mod header {
    use fmi_sys::fmi2::*;
    use std::marker::PhantomData;

    fn same_function<T, E>(_: &Result<T, E>, _: PhantomData<T>) {}

    macro_rules! check {
        (
            free { $(fn $free:ident ($($farg:ident: $fty:ty),*) -> $fret:ty $fbody:block)* }
            calls { $(
                $call:ident [$allowed:expr, $interface:ident]
                fn $name:ident ($($arg:ident: $ty:ty),*) => |$inst:pat_param| $body:block
            )* }
        ) => {
            #[allow(dead_code, clippy::unused_unit)]
            pub fn signatures(header: &Fmi2Binding) {
                $(same_function(&header.$free, PhantomData::<unsafe extern "C" fn($($fty),*) -> $fret>);)*
                $(same_function(&header.$name, PhantomData::<unsafe extern "C" fn($($ty),*) -> fmi2Status>);)*
            }
        };
    }

    fmi2::fmi2_functions!(check);
}

/// Each row's name and its export, taken as a pointer of the row's signature
/// in our types (the header's, by `header::signatures` and the layout tests
/// below): an export of another signature does not compile.
mod table {
    use fmi2::types::*;

    macro_rules! exports {
        (
            free { $(fn $free:ident ($($farg:ident: $fty:ty),*) -> $fret:ty $fbody:block)* }
            calls { $(
                $call:ident [$allowed:expr, $interface:ident]
                fn $name:ident ($($arg:ident: $ty:ty),*) => |$inst:pat_param| $body:block
            )* }
        ) => {
            pub fn exports() -> Vec<(&'static str, usize)> {
                vec![
                    $((stringify!($free), {
                        let f: unsafe extern "C" fn($($fty),*) -> $fret = crate::export::$free;
                        f as usize
                    }),)*
                    $((stringify!($name), {
                        let f: unsafe extern "C" fn($($ty),*) -> fmi2Status = crate::export::$name;
                        f as usize
                    }),)*
                ]
            }
        };
    }

    fmi2::fmi2_functions!(exports);
}

/// The number of functions of the header: the fields of fmi-sys's
/// `Fmi2Binding`, one `Result<fn, libloading::Error>` per function of
/// fmi2Functions.h (all of one size and alignment) beside the library handle.
fn header_function_count() -> usize {
    fn field_size<T>(_: fn(&sys::Fmi2Binding) -> &T) -> usize {
        size_of::<T>()
    }
    let function = field_size(|h| &h.fmi2GetReal);
    assert_eq!(function, field_size(|h| &h.fmi2GetTypesPlatform));
    assert_eq!(function, field_size(|h| &h.fmi2DoStep));
    let handle = size_of::<*mut std::ffi::c_void>(); // libloading's Library
    let functions = size_of::<sys::Fmi2Binding>() - handle;
    assert_eq!(
        functions % function,
        0,
        "Fmi2Binding is not a handle and functions"
    );
    functions / function
}

#[test]
fn the_table_has_the_44_functions_of_the_header_once_each() {
    // Each name is a function of the header (`header::signatures`): as many
    // distinct names as the header has functions is all of them.
    let mut names = fmi2::export::FUNCTIONS.to_vec();
    names.sort();
    names.dedup();
    assert_eq!(names.len(), fmi2::export::FUNCTIONS.len(), "a name twice");
    assert_eq!(names.len(), header_function_count());
    assert_eq!(names.len(), 44, "fmi2Functions.h declares 44");
}

#[test]
fn every_row_is_exported_with_the_header_signature_as_a_function_of_its_own() {
    let exports = table::exports();
    let names: Vec<&str> = exports.iter().map(|&(name, _)| name).collect();
    assert_eq!(names, fmi2::export::FUNCTIONS);
    let mut addresses: Vec<usize> = exports.iter().map(|&(_, f)| f).collect();
    addresses.sort();
    addresses.dedup();
    assert_eq!(
        addresses.len(),
        exports.len(),
        "two names export one function"
    );
    // Through the header's types, the two calls that need no instance.
    let version: unsafe extern "C" fn() -> *const std::ffi::c_char = export::fmi2GetVersion;
    let platform: unsafe extern "C" fn() -> *const std::ffi::c_char = export::fmi2GetTypesPlatform;
    let text = |f: unsafe extern "C" fn() -> *const std::ffi::c_char| {
        unsafe { std::ffi::CStr::from_ptr(f()) }
            .to_bytes_with_nul()
            .to_vec()
    };
    assert_eq!(text(version), sys::fmi2Version);
    assert_eq!(text(platform), sys::fmi2TypesPlatform);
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
        align_of::<ours::fmi2EventInfo>(),
        align_of::<sys::fmi2EventInfo>()
    );
    macro_rules! same_offsets {
        ($t:ident: $($field:ident),*) => {
            $(assert_eq!(offset_of!(ours::$t, $field), offset_of!(sys::$t, $field), stringify!($field));)*
        };
    }
    same_offsets!(fmi2EventInfo:
        newDiscreteStatesNeeded,
        terminateSimulation,
        nominalsOfContinuousStatesChanged,
        valuesOfContinuousStatesChanged,
        nextEventTimeDefined,
        nextEventTime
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
