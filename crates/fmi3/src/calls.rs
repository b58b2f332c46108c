//! FMI 3.0's state machine (the standard's section 2.3.1, and 3.2 and 4.2 for
//! Model Exchange and Co-Simulation): the states as bits, and [`Call`],
//! generated from the one table of FMI 3.0 functions (`fmi3_functions!` in
//! `export.rs`) where each call is listed once with its allowed states.
//!
//! The state is not stored twice: it is read from the core's FMI 2.0 state,
//! which maps one to one onto the FMI 3.0 states an instance here can reach
//! ([`State::of`]). Configuration, Reconfiguration, IntermediateUpdate and
//! ClockActivation Mode are never entered (no structural parameters, no
//! intermediate update, no Scheduled Execution); they are in the masks so that
//! the table says what the standard says.
use fmi_core::calls::State as Core;
use fmi_core::instance::{error, Instance, Result};
use fmi_core::model::Model;

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum State {
    Instantiated = 1 << 0,
    ConfigurationMode = 1 << 1,
    InitializationMode = 1 << 2,
    EventMode = 1 << 3,
    ContinuousTimeMode = 1 << 4,
    StepMode = 1 << 5,
    StepDiscarded = 1 << 6,
    IntermediateUpdateMode = 1 << 7,
    ReconfigurationMode = 1 << 8,
    ClockActivationMode = 1 << 9,
    Terminated = 1 << 10,
    /// After fmi3Fatal: only fmi3FreeInstance.
    Fatal = 1 << 11,
}

impl State {
    pub const ALL: [State; 12] = [
        State::Instantiated,
        State::ConfigurationMode,
        State::InitializationMode,
        State::EventMode,
        State::ContinuousTimeMode,
        State::StepMode,
        State::StepDiscarded,
        State::IntermediateUpdateMode,
        State::ReconfigurationMode,
        State::ClockActivationMode,
        State::Terminated,
        State::Fatal,
    ];

    /// The FMI 3.0 state of a core in state `core`. An error leaves the
    /// instance where only the Terminated calls work (as Reference-FMUs' CALL
    /// macro does: get values to diagnose, reset, free).
    pub fn of(core: Core) -> State {
        match core {
            Core::Instantiated => State::Instantiated,
            Core::InitializationMode => State::InitializationMode,
            Core::EventMode => State::EventMode,
            Core::ContinuousTimeMode => State::ContinuousTimeMode,
            Core::StepComplete | Core::StepInProgress => State::StepMode,
            Core::StepFailed | Core::StepCanceled => State::StepDiscarded,
            Core::Terminated | Core::Error => State::Terminated,
            Core::Fatal => State::Fatal,
        }
    }

    pub fn name(self) -> &'static str {
        match self {
            State::Instantiated => "Instantiated",
            State::ConfigurationMode => "ConfigurationMode",
            State::InitializationMode => "InitializationMode",
            State::EventMode => "EventMode",
            State::ContinuousTimeMode => "ContinuousTimeMode",
            State::StepMode => "StepMode",
            State::StepDiscarded => "StepDiscarded",
            State::IntermediateUpdateMode => "IntermediateUpdateMode",
            State::ReconfigurationMode => "ReconfigurationMode",
            State::ClockActivationMode => "ClockActivationMode",
            State::Terminated => "Terminated",
            State::Fatal => "Fatal",
        }
    }

    /// The names of the states in `mask`.
    pub fn names(mask: u32) -> Vec<&'static str> {
        State::ALL
            .iter()
            .filter(|&&s| mask & s as u32 != 0)
            .map(|s| s.name())
            .collect()
    }
}

pub(crate) const INSTANTIATED: u32 = State::Instantiated as u32;
pub(crate) const CONFIG: u32 = State::ConfigurationMode as u32;
pub(crate) const INIT: u32 = State::InitializationMode as u32;
pub(crate) const EVENT: u32 = State::EventMode as u32;
pub(crate) const CONTINUOUS: u32 = State::ContinuousTimeMode as u32;
pub(crate) const STEP: u32 = State::StepMode as u32;
pub(crate) const DISCARDED: u32 = State::StepDiscarded as u32;
pub(crate) const INTERMEDIATE: u32 = State::IntermediateUpdateMode as u32;
pub(crate) const RECONFIG: u32 = State::ReconfigurationMode as u32;
pub(crate) const CLOCK_ACTIVATION: u32 = State::ClockActivationMode as u32;
pub(crate) const TERMINATED: u32 = State::Terminated as u32;

/// Every state but Fatal: the super state "FMU State Setable" and the calls
/// allowed anywhere (logging, reset, FMU states, counts).
pub(crate) const ANY: u32 = INSTANTIATED
    | CONFIG
    | INIT
    | EVENT
    | CONTINUOUS
    | STEP
    | DISCARDED
    | INTERMEDIATE
    | RECONFIG
    | CLOCK_ACTIVATION
    | TERMINATED;
/// fmi3Get{Type}: everywhere but Instantiated (outputs are computed from Initialization Mode on).
pub(crate) const GET: u32 = ANY & !INSTANTIATED;
/// fmi3Set{Type} for Float64 (continuous inputs in Continuous-Time Mode too).
pub(crate) const SET_FLOAT: u32 =
    INSTANTIATED | CONFIG | INIT | EVENT | CONTINUOUS | STEP | INTERMEDIATE | RECONFIG;
/// fmi3Set{Type} for the discrete types: not in Continuous-Time Mode.
pub(crate) const SET_DISCRETE: u32 = SET_FLOAT & !CONTINUOUS;
/// Directional and adjoint derivatives (Reference-FMUs' mask).
pub(crate) const DERIVATIVES: u32 = INIT | EVENT | CONTINUOUS | STEP | DISCARDED | TERMINATED;
/// The Model Exchange reads of states, derivatives and event indicators.
pub(crate) const ME_READ: u32 = INIT | EVENT | CONTINUOUS | TERMINATED;

pub use fmi_core::calls::Interface;

/// The state check of FMI 3.0, on the state read from the core.
#[inline(always)]
pub fn check<M: Model>(inst: &Instance<M>, call: Call) -> Result<()> {
    let state = State::of(inst.state);
    if call.interface().admits(inst.kind) && call.allowed() & state as u32 != 0 {
        return Ok(());
    }
    error(format_args!(
        "illegal call sequence: {} is not allowed in {} for a {} instance (allowed in {:?}{})",
        call.name(),
        state.name(),
        inst.kind.name(),
        State::names(call.allowed()),
        match call.interface() {
            Interface::Both => "",
            Interface::ModelExchange => ", Model Exchange only",
            Interface::CoSimulation => ", Co-Simulation only",
        }
    ))
}

crate::fmi3_functions!(fmi_core::declare_calls);

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_core_state_maps_to_one_fmi3_state() {
        for &core in Core::ALL {
            let s = State::of(core);
            assert!(State::ALL.contains(&s), "{core:?}");
        }
    }

    #[test]
    fn every_call_that_takes_an_instance_is_declared_once() {
        // 75 functions, less the five that take none: fmi3GetVersion and the
        // three fmi3Instantiate* and fmi3FreeInstance.
        assert_eq!(Call::ALL.len(), 70);
        for (i, a) in Call::ALL.iter().enumerate() {
            assert!(a.name().starts_with("fmi3"));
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
