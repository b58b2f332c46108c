//! One FMU instance: the standard's state machine, checked in one place
//! ([`Instance::check_state`]), and the operations behind each FMI function,
//! written in safe code on slices that `export.rs` has already checked.

// Matches on the header's constants, which keep the header's names.
#![allow(non_upper_case_globals)]

use crate::fmustate::{Snapshot, SNAPSHOT_MAGIC};
use crate::logging::Logger;
use crate::model::{Model, ModelError, Outcome};
use crate::types::*;
use crate::vars::{lookup_var, Causality, Var, VarType, Variability, NUMBER_OF_EVENT_INDICATORS};

/// Declares the states once: the enum, its names and the exhaustive list
/// that decoding (FMU states) walks.
macro_rules! states {
    ($($state:ident = $bit:literal,)*) => {
        /// States of the FMI 2.0 state machines (sections 3.2.3 and 4.2.4), as bits so
        /// that each function can name the set of states it is allowed in.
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

const INSTANTIATED: u32 = State::Instantiated as u32;
const INIT: u32 = State::InitializationMode as u32;
const STEP_COMPLETE: u32 = State::StepComplete as u32;
const STEP_IN_PROGRESS: u32 = State::StepInProgress as u32;
const STEP_FAILED: u32 = State::StepFailed as u32;
const STEP_CANCELED: u32 = State::StepCanceled as u32;
const TERMINATED: u32 = State::Terminated as u32;
const ERROR: u32 = State::Error as u32;
const EVENT: u32 = State::EventMode as u32;
const CONTINUOUS: u32 = State::ContinuousTimeMode as u32;

/// The FMI functions that take an instance, with the states the standard
/// allows each in.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Call {
    SetDebugLogging,
    SetupExperiment,
    EnterInitializationMode,
    ExitInitializationMode,
    Terminate,
    Reset,
    GetReal,
    GetInteger,
    GetBoolean,
    GetString,
    SetReal,
    SetInteger,
    SetBoolean,
    SetString,
    GetFMUstate,
    SetFMUstate,
    FreeFMUstate,
    SerializedFMUstateSize,
    SerializeFMUstate,
    DeSerializeFMUstate,
    GetDirectionalDerivative,
    SetRealInputDerivatives,
    GetRealOutputDerivatives,
    DoStep,
    CancelStep,
    GetStatus,
    GetRealStatus,
    GetIntegerStatus,
    GetBooleanStatus,
    GetStringStatus,
    EnterEventMode,
    NewDiscreteStates,
    EnterContinuousTimeMode,
    CompletedIntegratorStep,
    SetTime,
    SetContinuousStates,
    GetDerivatives,
    GetEventIndicators,
    GetContinuousStates,
    GetNominalsOfContinuousStates,
}

impl Call {
    pub fn name(self) -> &'static str {
        match self {
            Call::SetDebugLogging => "fmi2SetDebugLogging",
            Call::SetupExperiment => "fmi2SetupExperiment",
            Call::EnterInitializationMode => "fmi2EnterInitializationMode",
            Call::ExitInitializationMode => "fmi2ExitInitializationMode",
            Call::Terminate => "fmi2Terminate",
            Call::Reset => "fmi2Reset",
            Call::GetReal => "fmi2GetReal",
            Call::GetInteger => "fmi2GetInteger",
            Call::GetBoolean => "fmi2GetBoolean",
            Call::GetString => "fmi2GetString",
            Call::SetReal => "fmi2SetReal",
            Call::SetInteger => "fmi2SetInteger",
            Call::SetBoolean => "fmi2SetBoolean",
            Call::SetString => "fmi2SetString",
            Call::GetFMUstate => "fmi2GetFMUstate",
            Call::SetFMUstate => "fmi2SetFMUstate",
            Call::FreeFMUstate => "fmi2FreeFMUstate",
            Call::SerializedFMUstateSize => "fmi2SerializedFMUstateSize",
            Call::SerializeFMUstate => "fmi2SerializeFMUstate",
            Call::DeSerializeFMUstate => "fmi2DeSerializeFMUstate",
            Call::GetDirectionalDerivative => "fmi2GetDirectionalDerivative",
            Call::SetRealInputDerivatives => "fmi2SetRealInputDerivatives",
            Call::GetRealOutputDerivatives => "fmi2GetRealOutputDerivatives",
            Call::DoStep => "fmi2DoStep",
            Call::CancelStep => "fmi2CancelStep",
            Call::GetStatus => "fmi2GetStatus",
            Call::GetRealStatus => "fmi2GetRealStatus",
            Call::GetIntegerStatus => "fmi2GetIntegerStatus",
            Call::GetBooleanStatus => "fmi2GetBooleanStatus",
            Call::GetStringStatus => "fmi2GetStringStatus",
            Call::EnterEventMode => "fmi2EnterEventMode",
            Call::NewDiscreteStates => "fmi2NewDiscreteStates",
            Call::EnterContinuousTimeMode => "fmi2EnterContinuousTimeMode",
            Call::CompletedIntegratorStep => "fmi2CompletedIntegratorStep",
            Call::SetTime => "fmi2SetTime",
            Call::SetContinuousStates => "fmi2SetContinuousStates",
            Call::GetDerivatives => "fmi2GetDerivatives",
            Call::GetEventIndicators => "fmi2GetEventIndicators",
            Call::GetContinuousStates => "fmi2GetContinuousStates",
            Call::GetNominalsOfContinuousStates => "fmi2GetNominalsOfContinuousStates",
        }
    }

    /// The states the call is allowed in (FMI 2.0, sections 3.2.3 and 4.2.4).
    fn allowed(self) -> u32 {
        const ANY_BUT_FATAL: u32 = INSTANTIATED
            | INIT
            | EVENT
            | CONTINUOUS
            | STEP_COMPLETE
            | STEP_IN_PROGRESS
            | STEP_FAILED
            | STEP_CANCELED
            | TERMINATED
            | ERROR;
        const AFTER_INIT: u32 = INIT
            | EVENT
            | CONTINUOUS
            | STEP_COMPLETE
            | STEP_FAILED
            | STEP_CANCELED
            | TERMINATED
            | ERROR;
        const ME_READ: u32 = INIT | EVENT | CONTINUOUS | TERMINATED | ERROR;
        match self {
            Call::SetDebugLogging => ANY_BUT_FATAL,
            Call::SetupExperiment | Call::EnterInitializationMode => INSTANTIATED,
            Call::ExitInitializationMode => INIT,
            Call::Terminate => EVENT | CONTINUOUS | STEP_COMPLETE | STEP_FAILED | STEP_CANCELED,
            Call::Reset => ANY_BUT_FATAL & !STEP_IN_PROGRESS,
            Call::GetReal | Call::GetInteger | Call::GetBoolean | Call::GetString => AFTER_INIT,
            Call::SetReal | Call::SetInteger | Call::SetBoolean | Call::SetString => {
                INSTANTIATED | INIT | EVENT | CONTINUOUS | STEP_COMPLETE
            }
            Call::GetFMUstate
            | Call::SetFMUstate
            | Call::FreeFMUstate
            | Call::SerializedFMUstateSize
            | Call::SerializeFMUstate
            | Call::DeSerializeFMUstate => ANY_BUT_FATAL & !STEP_IN_PROGRESS,
            Call::GetDirectionalDerivative => AFTER_INIT,
            Call::SetRealInputDerivatives => INSTANTIATED | INIT | STEP_COMPLETE,
            Call::GetRealOutputDerivatives => {
                STEP_COMPLETE | STEP_FAILED | STEP_CANCELED | TERMINATED | ERROR
            }
            Call::DoStep => STEP_COMPLETE,
            Call::CancelStep => STEP_IN_PROGRESS,
            Call::GetStatus
            | Call::GetRealStatus
            | Call::GetIntegerStatus
            | Call::GetBooleanStatus
            | Call::GetStringStatus => {
                STEP_COMPLETE | STEP_IN_PROGRESS | STEP_FAILED | STEP_CANCELED | TERMINATED
            }
            Call::EnterEventMode => EVENT | CONTINUOUS,
            Call::NewDiscreteStates | Call::EnterContinuousTimeMode => EVENT,
            Call::CompletedIntegratorStep | Call::SetContinuousStates => CONTINUOUS,
            Call::SetTime => EVENT | CONTINUOUS,
            Call::GetDerivatives
            | Call::GetEventIndicators
            | Call::GetContinuousStates
            | Call::GetNominalsOfContinuousStates => ME_READ,
        }
    }

    fn is_model_exchange_only(self) -> bool {
        matches!(
            self,
            Call::EnterEventMode
                | Call::NewDiscreteStates
                | Call::EnterContinuousTimeMode
                | Call::CompletedIntegratorStep
                | Call::SetTime
                | Call::SetContinuousStates
                | Call::GetDerivatives
                | Call::GetEventIndicators
                | Call::GetContinuousStates
                | Call::GetNominalsOfContinuousStates
        )
    }

    fn is_co_simulation_only(self) -> bool {
        matches!(
            self,
            Call::DoStep
                | Call::CancelStep
                | Call::SetRealInputDerivatives
                | Call::GetRealOutputDerivatives
                | Call::GetStatus
                | Call::GetRealStatus
                | Call::GetIntegerStatus
                | Call::GetBooleanStatus
                | Call::GetStringStatus
        )
    }
}

/// The interface an instance was created for (fmuType of fmi2Instantiate).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Kind {
    ModelExchange,
    CoSimulation,
}

impl Kind {
    pub fn name(self) -> &'static str {
        match self {
            Kind::ModelExchange => "Model Exchange",
            Kind::CoSimulation => "Co-Simulation",
        }
    }
}

/// What an operation returns to the glue: the status it earned and, when
/// not OK, the message the host must see.
pub type Result<T = Outcome> = std::result::Result<T, Failure>;

#[derive(Debug, Clone, PartialEq)]
pub enum Failure {
    /// fmi2Discard: the call did nothing, and the instance is as before.
    Discard(String),
    /// fmi2Error: the instance moves to the Error state.
    Error(String),
}

impl From<ModelError> for Failure {
    fn from(message: ModelError) -> Failure {
        Failure::Error(message)
    }
}

#[cold]
#[inline(never)]
fn error<T>(message: std::fmt::Arguments) -> Result<T> {
    Err(Failure::Error(message.to_string()))
}

/// Marks a live instance, so that a stale or foreign pointer is refused
/// instead of being used (as far as a pointer can be checked at all).
pub const MAGIC: u64 = 0x4c47_464d_5532_0001;

pub struct Instance {
    pub magic: u64,
    pub kind: Kind,
    pub logger: Logger,
    pub state: State,
    pub model: Model,
    pub time: f64,
    pub stop_time: Option<f64>,
    pub last_step_status: fmi2Status,
    /// `overloaded` as the host last heard of it: at the last fmi2DoStep or
    /// initialization (Co-Simulation), at the last event (Model Exchange, where it is
    /// also the value read in continuous-time mode). An overload episode starts and
    /// ends where the model's flag leaves this value.
    pub overload_reported: bool,
}

impl Instance {
    pub fn new(logger: Logger, kind: Kind) -> Instance {
        Instance {
            magic: MAGIC,
            kind,
            logger,
            state: State::Instantiated,
            model: Model::new(),
            time: 0.0,
            stop_time: None,
            last_step_status: fmi2OK,
            overload_reported: false,
        }
    }

    /// The one place the state machine is checked.
    /// Inlined so that, with `call` a constant at every export, the check folds to a compare
    /// and a bit test (`error` formats its message out of line).
    #[inline(always)]
    pub fn check_state(&self, call: Call) -> Result<()> {
        let wrong_interface = match self.kind {
            Kind::CoSimulation => call.is_model_exchange_only(),
            Kind::ModelExchange => call.is_co_simulation_only(),
        };
        if wrong_interface {
            return error(format_args!(
                "illegal call sequence in state {}: {} belongs to the other interface than this instance's ({:?})",
                self.state.name(),
                call.name(),
                self.kind
            ));
        }
        if call.allowed() & self.state as u32 != 0 {
            return Ok(());
        }
        let why = match call {
            // fmi2DoStep finishes its work before it returns, so a step is never pending.
            Call::CancelStep => ": no step is in progress to cancel (fmi2DoStep is synchronous)",
            _ => "",
        };
        error(format_args!(
            "illegal call sequence in state {}{why}",
            self.state.name()
        ))
    }

    pub fn setup_experiment(
        &mut self,
        tolerance: Option<f64>,
        start_time: f64,
        stop_time: Option<f64>,
    ) -> Result {
        self.logger.log_call(|| {
            let or_none = |x: Option<f64>| x.map_or("none".to_string(), |x| x.to_string());
            format!(
                "fmi2SetupExperiment(tolerance={}, startTime={start_time}, stopTime={})",
                or_none(tolerance),
                or_none(stop_time)
            )
        });
        if let Some(tol) = tolerance {
            if !(tol.is_finite() && tol > 0.0) {
                return error(format_args!(
                    "tolerance = {tol} must be positive and finite"
                ));
            }
        }
        if !start_time.is_finite() {
            return error(format_args!(
                "startTime = {start_time} s is not a finite number"
            ));
        }
        if let Some(stop) = stop_time {
            if !(stop.is_finite() && stop >= start_time) {
                return error(format_args!(
                    "stopTime = {stop} s must be finite and not before startTime = {start_time} s"
                ));
            }
        }
        self.time = start_time;
        self.stop_time = stop_time;
        Ok(Outcome::Ok)
    }

    pub fn enter_initialization_mode(&mut self) -> Result {
        self.state = State::InitializationMode;
        Ok(Outcome::Ok)
    }

    /// Parameters are checked and the gear is built here; outputs are
    /// consistent from now on, before any step.
    pub fn exit_initialization_mode(&mut self) -> Result {
        self.model.initialize()?;
        self.state = match self.kind {
            Kind::CoSimulation => State::StepComplete,
            Kind::ModelExchange => State::EventMode,
        };
        Ok(self.report_overload())
    }

    pub fn terminate(&mut self) -> Result {
        self.state = State::Terminated;
        Ok(Outcome::Ok)
    }

    /// Back to the instantiated defaults; debug logging stays as it is.
    pub fn reset(&mut self) -> Result {
        self.model = Model::new();
        self.time = 0.0;
        self.stop_time = None;
        self.last_step_status = fmi2OK;
        self.overload_reported = false;
        self.state = State::Instantiated;
        Ok(Outcome::Ok)
    }

    /// Outputs must reflect the current inputs and parameters before they
    /// are read (direct feedthrough), from initialization mode on.
    fn refresh(&mut self) -> Result {
        let computing = matches!(
            self.state,
            State::InitializationMode
                | State::StepComplete
                | State::EventMode
                | State::ContinuousTimeMode
        );
        if !self.model.is_dirty() || !computing {
            return Ok(Outcome::Ok);
        }
        if self.model.gear().is_none() {
            self.model.initialize()?;
        } else {
            self.model.update()?;
        }
        // Model Exchange: a discrete output changes only at events, and the
        // host hears of it there. Co-Simulation reports at fmi2DoStep.
        if self.kind == Kind::ModelExchange && self.state != State::ContinuousTimeMode {
            return Ok(self.report_overload());
        }
        Ok(Outcome::Ok)
    }

    /// The one place where the host hears of the overload flag (see
    /// [`Model::overload_outcome`]).
    fn report_overload(&mut self) -> Outcome {
        let outcome = self.model.overload_outcome(self.overload_reported);
        self.overload_reported = self.model.outputs().overloaded;
        match outcome {
            // Rounded to the nanosecond for the reader: sums of steps carry float noise.
            Outcome::Event(message) => Outcome::Event(format!(
                "t = {} s: {message}",
                (self.time * 1e9).round() / 1e9
            )),
            other => other,
        }
    }

    /// Inlined on the step path; the message is built out of line.
    #[inline]
    fn variable(ty: VarType, vr: u32) -> Result<Var> {
        match lookup_var(ty, vr) {
            Some(var) => Ok(var),
            None => Err(Self::unknown_reference(ty, vr)),
        }
    }

    #[cold]
    #[inline(never)]
    fn unknown_reference(ty: VarType, vr: u32) -> Failure {
        Failure::Error(format!(
            "no {} variable has value reference {vr}",
            ty.name()
        ))
    }

    /// Checks every value reference of a get before reading any, and
    /// refreshes the outputs if one of them is calculated. No allocation:
    /// this is on the path of every communication step.
    fn prepare_get(&mut self, ty: VarType, vr: &[u32]) -> Result {
        let mut calculated = false;
        for &r in vr {
            calculated |= matches!(
                Self::variable(ty, r)?.info().causality,
                Causality::Output | Causality::CalculatedParameter
            );
        }
        if calculated {
            self.refresh()
        } else {
            Ok(Outcome::Ok)
        }
    }

    #[inline]
    pub fn get_real(&mut self, vr: &[u32], values: &mut [f64]) -> Result {
        // Up to date (the usual case after fmi2DoStep): one pass is enough.
        let outcome = if self.model.is_dirty() {
            self.prepare_get(VarType::Real, vr)?
        } else {
            Outcome::Ok
        };
        for (value, &r) in values.iter_mut().zip(vr) {
            let var = Self::variable(VarType::Real, r)?;
            *value = match self.model.get_real(var) {
                Some(x) => x,
                None => return error(format_args!("{} has no Real value", var.info().name)),
            };
        }
        Ok(outcome)
    }

    pub fn get_integer(&mut self, vr: &[u32], values: &mut [i32]) -> Result {
        for (value, &r) in values.iter_mut().zip(vr) {
            let var = Self::variable(VarType::Integer, r)?;
            *value = self.model.get_integer(var).ok_or_else(|| {
                Failure::Error(format!("{} has no Integer value", var.info().name))
            })?;
        }
        Ok(Outcome::Ok)
    }

    pub fn get_boolean(&mut self, vr: &[u32], values: &mut [bool]) -> Result {
        let outcome = if self.model.is_dirty() {
            self.prepare_get(VarType::Boolean, vr)?
        } else {
            Outcome::Ok
        };
        for (value, &r) in values.iter_mut().zip(vr) {
            let var = Self::variable(VarType::Boolean, r)?;
            *value = match var {
                Var::Overloaded if self.state == State::ContinuousTimeMode => {
                    self.overload_reported
                }
                _ => self.model.get_boolean(var).ok_or_else(|| {
                    Failure::Error(format!("{} has no Boolean value", var.info().name))
                })?,
            };
        }
        Ok(outcome)
    }

    /// Which variables may be set now (FMI 2.0, section 4.2.4 and the
    /// causality/variability table).
    #[inline]
    fn check_settable(&self, var: Var) -> Result<()> {
        let info = var.info();
        match info.causality {
            Causality::Input => Ok(()),
            Causality::Parameter => match (info.variability, self.state) {
                (Variability::Tunable, _) | (_, State::Instantiated | State::InitializationMode) => Ok(()),
                _ => error(format_args!(
                    "{} is a fixed parameter: it can be set only before fmi2ExitInitializationMode (reset the instance to change it)",
                    info.name
                )),
            },
            _ => error(format_args!("{} is {} and cannot be set", info.name, causality_name(info.causality))),
        }
    }

    #[inline]
    pub fn set_real(&mut self, vr: &[u32], values: &[f64]) -> Result {
        // One value (the usual input update): Model::set_real checks it before storing.
        if let ([r], [value]) = (vr, values) {
            let var = Self::variable(VarType::Real, *r)?;
            self.check_settable(var)?;
            self.model.set_real(var, *value)?;
            return Ok(Outcome::Ok);
        }
        // All or nothing: check every pair before the first is stored.
        for (&r, &value) in vr.iter().zip(values) {
            let var = Self::variable(VarType::Real, r)?;
            self.check_settable(var)?;
            self.model.check_real(var, value)?;
        }
        for (&r, &value) in vr.iter().zip(values) {
            self.model
                .set_real(Self::variable(VarType::Real, r)?, value)?;
        }
        Ok(Outcome::Ok)
    }

    pub fn set_integer(&mut self, vr: &[u32], values: &[i32]) -> Result {
        let mut staged = self.model.clone();
        for (&r, &value) in vr.iter().zip(values) {
            let var = Self::variable(VarType::Integer, r)?;
            self.check_settable(var)?;
            staged.set_integer(var, value)?;
        }
        self.model = staged;
        Ok(Outcome::Ok)
    }

    pub fn set_boolean(&mut self, vr: &[u32], values: &[bool]) -> Result {
        let mut staged = self.model.clone();
        for (&r, &value) in vr.iter().zip(values) {
            let var = Self::variable(VarType::Boolean, r)?;
            self.check_settable(var)?;
            staged.set_boolean(var, value)?;
        }
        self.model = staged;
        Ok(Outcome::Ok)
    }

    /// This model has no String variables: any value reference is unknown.
    pub fn string_variable(&self, vr: &[u32]) -> Result {
        match vr.first() {
            None => Ok(Outcome::Ok),
            Some(&r) => Self::variable(VarType::String, r).map(|_| Outcome::Ok),
        }
    }

    #[inline]
    pub fn do_step(&mut self, t: f64, h: f64) -> Result {
        self.logger.log_call(|| {
            format!("fmi2DoStep(currentCommunicationPoint={t}, communicationStepSize={h})")
        });
        if !t.is_finite() || !h.is_finite() {
            return error(format_args!("currentCommunicationPoint = {t} s and communicationStepSize = {h} s must be finite"));
        }
        if h <= 0.0 {
            return error(format_args!(
                "communicationStepSize = {h} s must be positive"
            ));
        }
        let eps = 1e-9 * self.time.abs().max(1.0);
        if (t - self.time).abs() > eps {
            return error(format_args!(
                "currentCommunicationPoint = {t} s is not the instance's time {} s: steps must follow each other",
                self.time
            ));
        }
        if let Some(stop) = self.stop_time {
            if t + h > stop + eps {
                return error(format_args!("the step from {t} s by {h} s passes the stopTime {stop} s of fmi2SetupExperiment"));
            }
        }
        self.model.advance_inputs(h)?;
        self.model.update()?;
        self.time = t + h;
        Ok(self.report_overload())
    }

    pub fn snapshot(&self) -> Snapshot {
        Snapshot {
            magic: SNAPSHOT_MAGIC,
            model: self.model.clone(),
            time: self.time,
            stop_time: self.stop_time,
            state: self.state,
            kind: self.kind,
            last_step_status: self.last_step_status,
            overload_reported: self.overload_reported,
        }
    }

    /// Restores everything a snapshot holds, the state machine's state too
    /// (so a master can roll back out of an error, as the standard allows).
    /// A state of the other interface is refused: its state machine state means
    /// nothing here.
    pub fn restore(&mut self, s: &Snapshot) -> Result {
        if s.kind != self.kind {
            return error(format_args!(
                "the FMU state was taken from a {} instance; this instance is {}",
                s.kind.name(),
                self.kind.name()
            ));
        }
        self.model = s.model.clone();
        self.time = s.time;
        self.stop_time = s.stop_time;
        self.state = s.state;
        self.last_step_status = s.last_step_status;
        self.overload_reported = s.overload_reported;
        Ok(Outcome::Ok)
    }

    // Model Exchange. The gear has no continuous states: its outputs are
    // algebraic in the inputs, and its only events are the load crossing
    // the capacity or the full-extension load (two event indicators).

    pub fn set_time(&mut self, t: f64) -> Result {
        if !t.is_finite() {
            return error(format_args!("time = {t} s is not a finite number"));
        }
        self.time = t;
        Ok(Outcome::Ok)
    }

    pub fn enter_event_mode(&mut self) -> Result {
        self.state = State::EventMode;
        Ok(Outcome::Ok)
    }

    pub fn new_discrete_states(&mut self) -> Result {
        let outcome = self.refresh()?;
        // The outputs may have been computed in continuous-time mode, unreported.
        Ok(match outcome {
            Outcome::Ok => self.report_overload(),
            other => other,
        })
    }

    pub fn enter_continuous_time_mode(&mut self) -> Result {
        self.state = State::ContinuousTimeMode;
        Ok(Outcome::Ok)
    }

    /// nx must be 0: there are no continuous states to set or read.
    pub fn check_no_states(&self, nx: usize) -> Result {
        if nx == 0 {
            Ok(Outcome::Ok)
        } else {
            error(format_args!(
                "nx = {nx}, but this model has no continuous states (numberOfContinuousStates = 0)"
            ))
        }
    }

    /// z0 = capacity - W and z1 = W - W(full extension): both positive on
    /// the stable range, so a sign change is an overload event.
    pub fn event_indicators(&mut self, z: &mut [f64]) -> Result {
        if z.len() != NUMBER_OF_EVENT_INDICATORS {
            return error(format_args!(
                "ni = {}, but this model has {NUMBER_OF_EVENT_INDICATORS} event indicators",
                z.len()
            ));
        }
        let outcome = self.refresh()?;
        let gear = self
            .model
            .gear()
            .ok_or_else(|| Failure::Error("the gear is not built".into()))?;
        let w = self.model.total_load();
        if let [z0, z1] = z {
            *z0 = gear.capacity() - w;
            *z1 = w - gear.full_extension_load();
        }
        Ok(outcome)
    }

    /// Directional derivative of outputs (and the capacity) with respect to
    /// the inputs mass and load and the tunable k_s, at the current
    /// equilibrium (implicit function theorem on W(x) = load).
    pub fn directional_derivative(
        &mut self,
        unknowns: &[u32],
        knowns: &[u32],
        seed: &[f64],
        out: &mut [f64],
    ) -> Result {
        let outcome = self.refresh()?;
        let (mut d_load, mut d_ks) = (0.0, 0.0);
        for (&r, &dv) in knowns.iter().zip(seed) {
            let var = Self::variable(VarType::Real, r)?;
            if !dv.is_finite() {
                return error(format_args!(
                    "the seed for {} = {dv} is not finite",
                    var.info().name
                ));
            }
            match var {
                Var::Mass => d_load += self.model.g * dv,
                Var::Load => d_load += dv,
                Var::KS => d_ks += dv,
                _ => {
                    return error(format_args!(
                        "{} cannot be a known: derivatives are with respect to mass, load and k_s",
                        var.info().name
                    ))
                }
            }
        }
        for (value, &r) in out.iter_mut().zip(unknowns) {
            let var = Self::variable(VarType::Real, r)?;
            let p = self.model.partials(var).ok_or_else(|| {
                Failure::Error(format!(
                    "{} is not an output or calculated parameter",
                    var.info().name
                ))
            })?;
            let d = p.load * d_load + p.k_s * d_ks;
            if !d.is_finite() {
                return error(format_args!(
                    "the derivative of {} is unbounded here (alpha = {:.6} rad): the gear is at full extension or at the snap-through peak",
                    var.info().name,
                    self.model.outputs().alpha
                ));
            }
            *value = d;
        }
        Ok(outcome)
    }

    pub fn set_input_derivatives(&mut self, vr: &[u32], order: &[i32], values: &[f64]) -> Result {
        let mut staged = self.model.clone();
        for ((&r, &n), &v) in vr.iter().zip(order).zip(values) {
            staged.set_input_rate(Self::variable(VarType::Real, r)?, n, v)?;
        }
        self.model = staged;
        Ok(Outcome::Ok)
    }

    /// First time derivatives of outputs at the current time: the chain rule
    /// through dW/dt of the input derivatives.
    pub fn output_derivatives(&mut self, vr: &[u32], order: &[i32], out: &mut [f64]) -> Result {
        let outcome = self.refresh()?;
        let w_rate = self.model.load_rate_total();
        for ((value, &r), &n) in out.iter_mut().zip(vr).zip(order) {
            let var = Self::variable(VarType::Real, r)?;
            if n != 1 {
                return error(format_args!(
                    "order {n} for {}: maxOutputDerivativeOrder is 1",
                    var.info().name
                ));
            }
            let p = self
                .model
                .partials(var)
                .ok_or_else(|| Failure::Error(format!("{} is not an output", var.info().name)))?;
            let d = p.load * w_rate;
            if !d.is_finite() {
                return error(format_args!(
                    "the time derivative of {} is unbounded here",
                    var.info().name
                ));
            }
            *value = d;
        }
        Ok(outcome)
    }

    pub fn get_status(&self, kind: fmi2StatusKind) -> Result<fmi2Status> {
        match kind {
            fmi2DoStepStatus => Ok(self.last_step_status),
            _ => Err(Failure::Discard(format!(
                "status kind {} is not available from fmi2GetStatus",
                kind_name(kind)
            ))),
        }
    }

    pub fn get_real_status(&self, kind: fmi2StatusKind) -> Result<f64> {
        match kind {
            fmi2LastSuccessfulTime => Ok(self.time),
            _ => Err(Failure::Discard(format!(
                "status kind {} is not available from fmi2GetRealStatus",
                kind_name(kind)
            ))),
        }
    }

    pub fn get_boolean_status(&self, kind: fmi2StatusKind) -> Result<bool> {
        match kind {
            // The gear never asks the master to end the simulation.
            fmi2Terminated => Ok(false),
            _ => Err(Failure::Discard(format!(
                "status kind {} is not available from fmi2GetBooleanStatus",
                kind_name(kind)
            ))),
        }
    }
}

fn kind_name(kind: fmi2StatusKind) -> String {
    match kind {
        fmi2DoStepStatus => "fmi2DoStepStatus".into(),
        fmi2PendingStatus => {
            "fmi2PendingStatus (no step is ever pending: fmi2DoStep is synchronous)".into()
        }
        fmi2LastSuccessfulTime => "fmi2LastSuccessfulTime".into(),
        fmi2Terminated => "fmi2Terminated".into(),
        other => format!("{other} (not an fmi2StatusKind)"),
    }
}

fn causality_name(c: Causality) -> &'static str {
    match c {
        Causality::Parameter => "a parameter",
        Causality::CalculatedParameter => "a calculated parameter",
        Causality::Input => "an input",
        Causality::Output => "an output",
        Causality::Local => "a local variable",
        Causality::Independent => "the independent variable",
    }
}
