//! FMI 2.0's [`Call`], generated from the one table of FMI 2.0 functions
//! (`fmi2_functions!` in `export.rs`), and the state check of every call; the
//! states and masks are the core's.

pub use fmi_core::calls::*;
use fmi_core::instance::{error, Instance, Result};
use fmi_core::model::Model;

crate::fmi2_functions!(fmi_core::declare_calls);

/// The one place the state machine is checked. Inlined so that, with `call` a
/// constant at every export, the check folds to a compare and a bit test
/// (`error` formats its message out of line).
#[inline(always)]
pub fn check_state<M: Model>(inst: &Instance<M>, call: Call) -> Result<()> {
    if !call.interface().admits(inst.kind) {
        return error(format_args!(
            "illegal call sequence in state {}: {} belongs to the other interface than this instance's ({:?})",
            inst.state.name(),
            call.name(),
            inst.kind
        ));
    }
    if call.allowed() & inst.state as u32 != 0 {
        return Ok(());
    }
    let why = match call {
        // fmi2DoStep finishes its work before it returns, so a step is never pending.
        Call::CancelStep => ": no step is in progress to cancel (fmi2DoStep is synchronous)",
        _ => "",
    };
    error(format_args!(
        "illegal call sequence in state {}{why}",
        inst.state.name()
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_call_that_takes_an_instance_is_declared_once() {
        // 44 functions, less the four that take no instance: fmi2GetTypesPlatform,
        // fmi2GetVersion, fmi2Instantiate, fmi2FreeInstance.
        assert_eq!(Call::ALL.len(), 40);
        for (i, a) in Call::ALL.iter().enumerate() {
            assert!(a.name().starts_with("fmi2"));
            assert!(
                a.allowed() != 0 && a.allowed() & State::Fatal as u32 == 0,
                "{a:?}"
            );
            for b in &Call::ALL[i + 1..] {
                assert_ne!(a.name(), b.name());
            }
        }
    }
}
