//! The helpers every version's exports share at the C boundary: the instance
//! and FMU state behind a host's pointer, argument checks, and the status of a
//! call's result with its message to the logger.
#![allow(non_upper_case_globals)]

use crate::calls::State;
use crate::fmustate::Snapshot;
use crate::instance::{Failure, Instance, Result};
use crate::model::{Model, Outcome};
use crate::status::*;
use std::ffi::CStr;
use std::os::raw::{c_char, c_void};

/// The instance behind `c`, if `c` is one of ours and still alive.
///
/// # Safety
/// `c` must be null or a pointer returned by the version's `Instantiate`.
pub unsafe fn instance<'a, M: Model>(c: *mut c_void) -> Option<&'a mut Instance<M>> {
    let instance = unsafe { c.cast::<Instance<M>>().as_mut()? };
    (instance.magic == Instance::<M>::MAGIC).then_some(instance)
}

pub fn panic_message(payload: &(dyn std::any::Any + Send)) -> &str {
    payload
        .downcast_ref::<&str>()
        .copied()
        .or_else(|| payload.downcast_ref::<String>().map(String::as_str))
        .unwrap_or("unknown panic")
}

/// The status of a call's result (of either FMI version: the status codes are
/// the same), with its message to the logger; an error moves the instance to
/// the Error state, a panic to Fatal.
#[inline(always)]
pub fn finish<M: Model>(
    inst: &mut Instance<M>,
    name: &str,
    result: std::thread::Result<Result>,
) -> Status {
    match result {
        Ok(Ok(Outcome::Ok)) => OK,
        Ok(Ok(Outcome::Event(message))) => {
            inst.logger.log_event(OK, &format!("{name}: {message}"));
            OK
        }
        Ok(Ok(Outcome::Alert(message))) => {
            inst.logger
                .log_event(WARNING, &format!("{name}: {message}"));
            OK
        }
        Ok(Ok(Outcome::Warning(message))) => {
            inst.logger
                .log_status(WARNING, &format!("{name}: {message}"));
            WARNING
        }
        Ok(Err(Failure::Discard(message))) => {
            inst.logger
                .log_status(DISCARD, &format!("{name}: {message}"));
            DISCARD
        }
        Ok(Err(Failure::Error(message))) => {
            inst.logger.log_status(ERROR, &format!("{name}: {message}"));
            if inst.state != State::Fatal {
                inst.state = State::Error;
            }
            ERROR
        }
        Err(payload) => {
            inst.state = State::Fatal;
            let message = panic_message(payload.as_ref());
            inst.logger.log_status(
                FATAL,
                &format!(
                    "{name}: internal error, the instance is unusable (please report): {message}"
                ),
            );
            FATAL
        }
    }
}

/// `n` values at `p`, or an error naming the argument when `p` is null.
///
/// # Safety
/// If `p` is not null it must point to `n` valid values.
pub unsafe fn slice<'a, T>(p: *const T, n: usize, what: &str) -> Result<&'a [T]> {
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
pub unsafe fn slice_mut<'a, T>(p: *mut T, n: usize, what: &str) -> Result<&'a mut [T]> {
    unsafe { slice(p as *const T, n, what)? };
    if n == 0 {
        return Ok(&mut []);
    }
    Ok(unsafe { std::slice::from_raw_parts_mut(p, n) })
}

/// # Safety
/// `p` must be null or a NUL-terminated string.
pub unsafe fn string<'a>(p: *const c_char, what: &str) -> Result<&'a str> {
    if p.is_null() {
        return Err(Failure::Error(format!("argument {what} is NULL")));
    }
    unsafe { CStr::from_ptr(p) }
        .to_str()
        .map_err(|_| Failure::Error(format!("argument {what} is not valid UTF-8")))
}

/// # Safety
/// `p` must be null or point to a writable value.
pub unsafe fn out<'a, T>(p: *mut T, what: &str) -> Result<&'a mut T> {
    unsafe { p.as_mut() }.ok_or_else(|| Failure::Error(format!("argument {what} is NULL")))
}

/// Refuses a call whose capability flag is false.
pub fn enabled(on: bool, flag: &str) -> Result<()> {
    if on {
        return Ok(());
    }
    Err(Failure::Error(format!(
        "{flag} is false in modelDescription.xml: this FMU does not support the call"
    )))
}

/// The snapshot behind an FMU-state pointer, if it is one of ours and alive.
///
/// # Safety
/// `p` must be null or a pointer this FMU returned as an FMU state.
pub unsafe fn snapshot<'a, M: Model>(p: *mut c_void) -> Result<&'a mut Snapshot<M>> {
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
pub unsafe fn store<M: Model>(slot: &mut *mut c_void, s: Snapshot<M>) -> Result {
    if slot.is_null() {
        *slot = Box::into_raw(Box::new(s)).cast();
    } else {
        *unsafe { snapshot::<M>(*slot)? } = s;
    }
    Ok(Outcome::Ok)
}
