//! The standard's state machine: each state once, as bits, the masks of states
//! a table names, and `declare_calls!`, which generates a version's `Call` from
//! its one table of functions (`fmi2_functions!`, `fmi3_functions!`), where each
//! call is listed once with its C name, the states it may be called in and its
//! interface (FMI 2.0, sections 3.2.3 and 4.2.4), as Reference-FMUs' `MASK_fmi2*`
//! lines do. The states are FMI 2.0's; FMI 3.0's map one to one onto them.

/// Declares the states once: the enum, its names and the exhaustive list that
/// decoding (FMU states) walks.
macro_rules! states {
    ($($state:ident = $bit:literal,)*) => {
        /// States of the FMI 2.0 state machines, as bits so that each call can
        /// name the set of states it is allowed in.
        #[derive(Clone, Copy, Debug, PartialEq, Eq)]
        pub enum State {
            $($state = 1 << $bit,)*
        }

        impl State {
            /// Every state, in bit order.
            pub const ALL: &'static [State] = &[$(State::$state,)*];

            pub fn name(self) -> &'static str {
                match self {
                    $(State::$state => stringify!($state),)*
                }
            }
        }
    };
}

states! {
    Instantiated = 0,
    InitializationMode = 1,
    StepComplete = 2,
    StepInProgress = 3,
    StepFailed = 4,
    StepCanceled = 5,
    Terminated = 6,
    Error = 7,
    Fatal = 8,
    EventMode = 9,
    ContinuousTimeMode = 10,
}

impl State {
    /// The state whose bit is `code`, if any.
    pub fn from_code(code: u32) -> Option<State> {
        State::ALL.iter().copied().find(|&s| s as u32 == code)
    }
}

pub const INSTANTIATED: u32 = State::Instantiated as u32;
pub const INIT: u32 = State::InitializationMode as u32;
pub const STEP_COMPLETE: u32 = State::StepComplete as u32;
pub const STEP_IN_PROGRESS: u32 = State::StepInProgress as u32;
pub const STEP_FAILED: u32 = State::StepFailed as u32;
pub const STEP_CANCELED: u32 = State::StepCanceled as u32;
pub const TERMINATED: u32 = State::Terminated as u32;
pub const ERROR: u32 = State::Error as u32;
pub const EVENT: u32 = State::EventMode as u32;
pub const CONTINUOUS: u32 = State::ContinuousTimeMode as u32;

pub const ANY_BUT_FATAL: u32 = INSTANTIATED
    | INIT
    | EVENT
    | CONTINUOUS
    | STEP_COMPLETE
    | STEP_IN_PROGRESS
    | STEP_FAILED
    | STEP_CANCELED
    | TERMINATED
    | ERROR;
pub const AFTER_INIT: u32 =
    INIT | EVENT | CONTINUOUS | STEP_COMPLETE | STEP_FAILED | STEP_CANCELED | TERMINATED | ERROR;
pub const SETTABLE: u32 = INSTANTIATED | INIT | EVENT | CONTINUOUS | STEP_COMPLETE;
pub const FMU_STATE: u32 = ANY_BUT_FATAL & !STEP_IN_PROGRESS;
pub const ME_READ: u32 = INIT | EVENT | CONTINUOUS | TERMINATED | ERROR;
pub const CS_STATUS: u32 =
    STEP_COMPLETE | STEP_IN_PROGRESS | STEP_FAILED | STEP_CANCELED | TERMINATED;
pub const CS_AFTER_STEP: u32 = STEP_COMPLETE | STEP_FAILED | STEP_CANCELED | TERMINATED | ERROR;

/// Which interface a call belongs to (the same in FMI 2.0 and 3.0).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Interface {
    Both,
    ModelExchange,
    CoSimulation,
}

impl Interface {
    /// An instance of `kind` may make the call.
    #[inline(always)]
    pub fn admits(self, kind: crate::instance::Kind) -> bool {
        use crate::instance::Kind;
        !matches!(
            (self, kind),
            (Interface::ModelExchange, Kind::CoSimulation)
                | (Interface::CoSimulation, Kind::ModelExchange)
        )
    }
}

/// Generates `Call` from a version's table (`fmi2_functions!`, `fmi3_functions!`):
/// one variant per function that takes an instance, with its C name, allowed
/// states (a mask of the invoking module's `State` bits) and [`Interface`].
#[doc(hidden)]
#[macro_export]
macro_rules! declare_calls {
    (
        free { $($free:tt)* }
        calls { $(
            $call:ident [$allowed:expr, $interface:ident]
            fn $c_name:ident ($($sig:tt)*) => |$inst:pat_param| $body:block
        )* }
    ) => {
        /// The functions of the table that take an instance.
        #[derive(Clone, Copy, Debug, PartialEq, Eq)]
        pub enum Call {
            $($call,)*
        }

        impl Call {
            pub const ALL: &'static [Call] = &[$(Call::$call,)*];

            pub const fn name(self) -> &'static str {
                match self {
                    $(Call::$call => stringify!($c_name),)*
                }
            }

            /// The states the call is allowed in, as a mask of [`State`] bits.
            pub const fn allowed(self) -> u32 {
                match self {
                    $(Call::$call => $allowed,)*
                }
            }

            pub const fn interface(self) -> $crate::calls::Interface {
                match self {
                    $(Call::$call => $crate::calls::Interface::$interface,)*
                }
            }
        }
    };
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_state_decodes_from_its_code() {
        assert_eq!(State::ALL.len(), 11);
        for &s in State::ALL {
            assert_eq!(State::from_code(s as u32), Some(s), "{}", s.name());
        }
        assert_eq!(State::from_code(3), None);
    }
}
