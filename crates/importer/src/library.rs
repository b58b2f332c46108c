//! The platform's dynamic loader (dlopen on Unix, LoadLibraryW on Windows,
//! where the win64 test driver runs under wine) and the one generator of the
//! entry-point tables of both FMI versions.
use std::ffi::{c_void, CStr, CString};
use std::path::Path;

/// An open shared object, closed on drop.
pub struct Handle(*mut c_void);

// SAFETY: a library handle may be used and closed from any thread.
unsafe impl Send for Handle {}
unsafe impl Sync for Handle {}

impl Handle {
    /// Opens the shared object at `path`.
    pub fn open(path: &Path) -> Result<Handle, String> {
        // SAFETY: the OS loader runs the library's initializers, which an
        // FMU binary must allow (the standard's contract).
        unsafe { os::open(path) }
            .map(Handle)
            .map_err(|reason| format!("cannot load {}: {reason}", path.display()))
    }

    /// The entry point `name`, as the function pointer type `F`.
    ///
    /// # Safety
    /// `F` must be the type of the symbol `name` (the layer's table says which).
    pub unsafe fn symbol<F: Copy>(&self, name: &str, path: &Path) -> Result<F, String> {
        assert_eq!(std::mem::size_of::<F>(), std::mem::size_of::<*mut c_void>());
        let c_name = CString::new(name).expect("no NUL in a symbol name");
        // SAFETY: a live handle and a NUL-terminated name.
        let p = unsafe { os::symbol(self.0, &c_name) };
        if p.is_null() {
            return Err(format!("{} does not export {name}", path.display()));
        }
        // SAFETY: the caller names F, the symbol's type.
        Ok(unsafe { std::mem::transmute_copy::<*mut c_void, F>(&p) })
    }
}

impl Drop for Handle {
    fn drop(&mut self) {
        // SAFETY: the handle is live; its owner (a Library, kept alive by every
        // instance through an Arc) is dropped after the last call into it.
        unsafe { os::close(self.0) };
    }
}

#[cfg(unix)]
mod os {
    use std::ffi::{c_void, CStr};
    use std::path::Path;

    pub unsafe fn open(path: &Path) -> Result<*mut c_void, String> {
        use std::os::unix::ffi::OsStrExt;
        let c_path = std::ffi::CString::new(path.as_os_str().as_bytes())
            .map_err(|_| "the path contains a NUL byte".to_string())?;
        // RTLD_LOCAL: two FMUs built on the same layer (same symbol names)
        // live side by side.
        let handle = unsafe { libc::dlopen(c_path.as_ptr(), libc::RTLD_NOW | libc::RTLD_LOCAL) };
        if handle.is_null() {
            let e = unsafe { libc::dlerror() };
            return Err(if e.is_null() {
                "unknown dlopen error".into()
            } else {
                unsafe { CStr::from_ptr(e) }.to_string_lossy().into_owned()
            });
        }
        Ok(handle)
    }

    pub unsafe fn symbol(handle: *mut c_void, name: &CStr) -> *mut c_void {
        unsafe { libc::dlsym(handle, name.as_ptr()) }
    }

    pub unsafe fn close(handle: *mut c_void) {
        unsafe { libc::dlclose(handle) };
    }
}

#[cfg(windows)]
mod os {
    use std::ffi::{c_void, CStr};
    use std::path::Path;

    #[link(name = "kernel32")]
    extern "system" {
        fn LoadLibraryW(name: *const u16) -> *mut c_void;
        fn GetProcAddress(module: *mut c_void, name: *const std::ffi::c_char) -> *mut c_void;
        fn FreeLibrary(module: *mut c_void) -> i32;
        fn GetLastError() -> u32;
    }

    pub unsafe fn open(path: &Path) -> Result<*mut c_void, String> {
        use std::os::windows::ffi::OsStrExt;
        let wide: Vec<u16> = path.as_os_str().encode_wide().chain([0]).collect();
        let handle = unsafe { LoadLibraryW(wide.as_ptr()) };
        if handle.is_null() {
            return Err(format!("LoadLibraryW failed with error {}", unsafe {
                GetLastError()
            }));
        }
        Ok(handle)
    }

    pub unsafe fn symbol(handle: *mut c_void, name: &CStr) -> *mut c_void {
        unsafe { GetProcAddress(handle, name.as_ptr()) }
    }

    pub unsafe fn close(handle: *mut c_void) {
        unsafe { FreeLibrary(handle) };
    }
}

/// The entry points of one FMI version: one per row of the layer's table of
/// functions (`fmi2_functions!`, `fmi3_functions!`), with the layer's C types;
/// `$status` is the return type of the calls. Every one is bound, as importers
/// do: a binary that lacks one is refused at load.
macro_rules! functions {
    (
        [$status:ty]
        free { $(fn $free:ident ($($farg:ident: $fty:ty),*) -> $fret:ty $fbody:block)* }
        calls { $(
            $call:ident [$allowed:expr, $interface:ident]
            fn $name:ident ($($arg:ident: $ty:ty),*) => |$inst:pat_param| $body:block
        )* }
    ) => {
        /// Entry points of the shared object.
        #[allow(non_snake_case, clippy::unused_unit)]
        pub struct Functions {
            $(pub $free: unsafe extern "C" fn($($fty),*) -> $fret,)*
            $(pub $name: unsafe extern "C" fn($($ty),*) -> $status,)*
        }

        impl Functions {
            /// # Safety
            /// `handle` is an open binary of this FMI version.
            unsafe fn load(
                handle: &$crate::library::Handle,
                path: &std::path::Path,
            ) -> Result<Functions, String> {
                Ok(Functions {
                    $($free: unsafe { handle.symbol(stringify!($free), path)? },)*
                    $($name: unsafe { handle.symbol(stringify!($name), path)? },)*
                })
            }
        }

        /// One FMU's shared object and its entry points.
        pub struct Library {
            pub functions: Functions,
            // Dropped after the functions: closes the binary.
            _handle: $crate::library::Handle,
        }

        impl Library {
            /// Opens the binary at `path` and binds every entry point.
            pub fn open(path: &std::path::Path) -> Result<Library, String> {
                let handle = $crate::library::Handle::open(path)?;
                // SAFETY: the binary of this version's FMU (the caller's path).
                let functions = unsafe { Functions::load(&handle, path) }?;
                Ok(Library { functions, _handle: handle })
            }
        }
    };
}

pub(crate) use functions;

/// A NUL-terminated C string's text (empty for NULL).
///
/// # Safety
/// `p` is NULL or points to a NUL-terminated string.
pub(crate) unsafe fn text(p: *const std::ffi::c_char) -> String {
    if p.is_null() {
        String::new()
    } else {
        unsafe { CStr::from_ptr(p) }.to_string_lossy().into_owned()
    }
}
