//! The status of a call as the core reports it: the codes of `fmi2Status` and
//! `fmi3Status`, which are the same numbers in both standards (OK 0 to Fatal 4),
//! so that each version's exports pass them on unchanged (each ABI crate checks
//! the equality at compile time).

pub type Status = std::os::raw::c_uint;
pub const OK: Status = 0;
pub const WARNING: Status = 1;
pub const DISCARD: Status = 2;
pub const ERROR: Status = 3;
pub const FATAL: Status = 4;
