//! Compile-time proof that the table of FMI 3.0 functions (`fmi3_functions!`),
//! from which `export_fmu3!` generates the 75 exports, has the signatures of
//! the standard header as bound by fmi-sys (feature `fmi3`), and that our C
//! types are the header's: a mismatch in any argument or return type (an
//! `int` for `fmi3Boolean`, a variadic logger) fails to compile. At run time:
//! the table covers every function of the header and each shim is a function
//! of its own.
use fmi3::types as ours;
use fmi_sys::fmi3 as sys;
use std::marker::PhantomData;

/// Type equality, checked by the compiler.
fn same<T>(_: PhantomData<T>, _: PhantomData<T>) {}

/// The table read with the header's types: each row's signature must be the
/// type of the header's function of the same name (a field of fmi-sys's
/// `Fmi3Binding`), or this does not compile.
mod header {
    use fmi_sys::fmi3::*;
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
            pub fn signatures(header: &Fmi3Binding) {
                $(same_function(&header.$free, PhantomData::<unsafe extern "C" fn($($fty),*) -> $fret>);)*
                $(same_function(&header.$name, PhantomData::<unsafe extern "C" fn($($ty),*) -> fmi3Status>);)*
            }
        };
    }

    fmi3::fmi3_functions!(check);
}

/// The 75 shims, as a model crate exports them (gear-load's own are its
/// fmi2 ones: the fmi3 shims need its feature `fmi3`).
mod export {
    fmi3::export_fmu3!(gear_load::GearLoad);
}

/// Each row's name and its shim, taken as a pointer of the row's signature in
/// our types (the header's, by `header::signatures` and the type checks below):
/// a shim of another signature does not compile.
mod table {
    use fmi3::types::*;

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
                        let f: unsafe extern "C" fn($($ty),*) -> fmi3Status = crate::export::$name;
                        f as usize
                    }),)*
                ]
            }
        };
    }

    fmi3::fmi3_functions!(exports);
}

macro_rules! same_types {
    ($($t:ident),*) => {
        $(same(PhantomData::<ours::$t>, PhantomData::<sys::$t>);)*
    };
}

/// The number of functions of the header: the fields of fmi-sys's
/// `Fmi3Binding`, one `Result<fn, libloading::Error>` per function of
/// fmi3Functions.h (all of one size and alignment) beside the library handle.
fn header_function_count() -> usize {
    fn field_size<T>(_: fn(&sys::Fmi3Binding) -> &T) -> usize {
        std::mem::size_of::<T>()
    }
    let function = field_size(|h| &h.fmi3GetFloat64);
    assert_eq!(function, field_size(|h| &h.fmi3GetVersion));
    assert_eq!(function, field_size(|h| &h.fmi3DoStep));
    let handle = std::mem::size_of::<*mut std::ffi::c_void>(); // libloading's Library
    let functions = std::mem::size_of::<sys::Fmi3Binding>() - handle;
    assert_eq!(
        functions % function,
        0,
        "Fmi3Binding is not a handle and functions"
    );
    functions / function
}

#[test]
fn the_table_has_the_75_functions_of_the_header_once_each() {
    // Each name is a function of the header (`header::signatures`): as many
    // distinct names as the header has functions is all of them.
    let mut names = fmi3::export::FUNCTIONS.to_vec();
    names.sort();
    names.dedup();
    assert_eq!(names.len(), fmi3::export::FUNCTIONS.len(), "a name twice");
    assert_eq!(names.len(), header_function_count());
    assert_eq!(names.len(), 75, "fmi3Functions.h declares 75");
}

#[test]
fn every_row_has_a_shim_of_the_header_signature_and_of_its_own() {
    let exports = table::exports();
    let names: Vec<&str> = exports.iter().map(|&(name, _)| name).collect();
    assert_eq!(names, fmi3::export::FUNCTIONS);
    let mut addresses: Vec<usize> = exports.iter().map(|&(_, f)| f).collect();
    addresses.sort();
    addresses.dedup();
    assert_eq!(
        addresses.len(),
        exports.len(),
        "two names export one function"
    );
    // Through the header's type, the call that needs no instance.
    let version: unsafe extern "C" fn() -> *const std::ffi::c_char = export::fmi3GetVersion;
    let text = unsafe { std::ffi::CStr::from_ptr(version()) };
    assert_eq!(text.to_bytes_with_nul(), sys::fmi3Version);
}

#[test]
fn types_and_constants_are_the_header_ones() {
    same_types!(
        fmi3Instance,
        fmi3InstanceEnvironment,
        fmi3FMUState,
        fmi3ValueReference,
        fmi3Float32,
        fmi3Float64,
        fmi3Int8,
        fmi3UInt8,
        fmi3Int16,
        fmi3UInt16,
        fmi3Int32,
        fmi3UInt32,
        fmi3Int64,
        fmi3UInt64,
        fmi3Boolean,
        fmi3Char,
        fmi3String,
        fmi3Byte,
        fmi3Binary,
        fmi3Clock,
        fmi3Status,
        fmi3DependencyKind,
        fmi3IntervalQualifier,
        fmi3LogMessageCallback,
        fmi3ClockUpdateCallback,
        fmi3IntermediateUpdateCallback,
        fmi3LockPreemptionCallback,
        fmi3UnlockPreemptionCallback
    );
    assert_eq!(std::mem::size_of::<ours::fmi3Boolean>(), 1);
    assert_eq!(ours::fmi3OK, sys::fmi3Status_fmi3OK);
    assert_eq!(ours::fmi3Warning, sys::fmi3Status_fmi3Warning);
    assert_eq!(ours::fmi3Discard, sys::fmi3Status_fmi3Discard);
    assert_eq!(ours::fmi3Error, sys::fmi3Status_fmi3Error);
    assert_eq!(ours::fmi3Fatal, sys::fmi3Status_fmi3Fatal);
    assert_eq!(ours::VERSION, &sys::fmi3Version[..]);
}
