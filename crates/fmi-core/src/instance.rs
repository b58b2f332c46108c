//! One FMU instance of a model `M`: the standard's state machine, checked in
//! one place ([`Instance::check_state`]), and the operations behind each FMI
//! function, written in safe code on slices that `export.rs` has already checked.

// Matches on the header's constants, which keep the header's names.
#![allow(non_upper_case_globals)]

use crate::calls::State;
use crate::fmustate::{fnv1a64, Snapshot};
use crate::inputs::InputRates;
use crate::logging::Logger;
use crate::model::{Model, ModelError, Outcome};
use crate::status::{Status, OK};
use crate::vars::{Causality, VarType, Variability, Variable};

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

    pub fn code(self) -> u32 {
        match self {
            Kind::ModelExchange => 0,
            Kind::CoSimulation => 1,
        }
    }

    pub fn from_code(code: u32) -> Option<Kind> {
        [Kind::ModelExchange, Kind::CoSimulation]
            .into_iter()
            .find(|k| k.code() == code)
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

/// Formats an error out of line, so that a check on the step path costs a compare.
#[cold]
#[inline(never)]
pub fn error<T>(message: std::fmt::Arguments) -> Result<T> {
    Err(Failure::Error(message.to_string()))
}

pub struct Instance<M: Model> {
    pub magic: u64,
    pub kind: Kind,
    pub logger: Logger,
    pub state: State,
    pub model: M,
    /// The Real inputs' derivatives (fmi2SetRealInputDerivatives).
    pub inputs: InputRates,
    pub time: f64,
    pub stop_time: Option<f64>,
    pub last_step_status: Status,
    /// The model's conditions as the host last heard of them: at the last
    /// fmi2DoStep or initialization (Co-Simulation), at the last event (Model
    /// Exchange, where they are also the values the host reads).
    pub reported: u32,
}

impl<M: Model> Instance<M> {
    /// Marks a live instance of this model, so that a stale or foreign pointer is
    /// refused instead of being used (as far as a pointer can be checked at all).
    pub const MAGIC: u64 = fnv1a64(M::Var::GUID.as_bytes(), 0x4c47_464d_5532_0002);

    pub fn new(logger: Logger, kind: Kind) -> Instance<M> {
        Instance {
            magic: Self::MAGIC,
            kind,
            logger,
            state: State::Instantiated,
            model: M::instantiated(),
            inputs: InputRates::held::<M::Var>(),
            time: 0.0,
            stop_time: None,
            last_step_status: OK,
            reported: 0,
        }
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
        self.model.set_time(start_time);
        Ok(Outcome::Ok)
    }

    pub fn enter_initialization_mode(&mut self) -> Result {
        self.state = State::InitializationMode;
        Ok(Outcome::Ok)
    }

    /// Parameters are checked here; outputs are consistent from now on, before any step.
    pub fn exit_initialization_mode(&mut self) -> Result {
        self.model.initialize()?;
        self.state = match self.kind {
            Kind::CoSimulation => State::StepComplete,
            Kind::ModelExchange => State::EventMode,
        };
        Ok(self.report_conditions())
    }

    pub fn terminate(&mut self) -> Result {
        self.state = State::Terminated;
        Ok(Outcome::Ok)
    }

    /// Back to the instantiated defaults; debug logging stays as it is.
    pub fn reset(&mut self) -> Result {
        self.model = M::instantiated();
        self.inputs = InputRates::held::<M::Var>();
        self.time = 0.0;
        self.stop_time = None;
        self.last_step_status = OK;
        self.reported = 0;
        self.state = State::Instantiated;
        Ok(Outcome::Ok)
    }

    /// Outputs must reflect the current inputs and parameters before they are
    /// read (direct feedthrough), from initialization mode on.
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
        if self.model.is_initialized() {
            self.model.update()?;
        } else {
            self.model.initialize()?;
        }
        // Model Exchange: a condition changes only at events, and the host hears
        // of it there. Co-Simulation reports at fmi2DoStep.
        if self.kind == Kind::ModelExchange && self.state != State::ContinuousTimeMode {
            return Ok(self.report_conditions());
        }
        Ok(Outcome::Ok)
    }

    /// The one place where the host hears of the model's conditions: a warning
    /// while the model asks for one, otherwise one event message for each
    /// condition that began or ended since the host last heard.
    fn report_conditions(&mut self) -> Outcome {
        let now = match self.kind {
            Kind::ModelExchange => self.model.event_conditions(self.reported),
            Kind::CoSimulation => self.model.conditions(),
        };
        let was = std::mem::replace(&mut self.reported, now);
        if let Some(message) = self.model.warning() {
            return Outcome::Warning(message);
        }
        if now == was {
            return Outcome::Ok;
        }
        self.condition_news(now, was)
    }

    #[cold]
    #[inline(never)]
    fn condition_news(&self, now: u32, was: u32) -> Outcome {
        let mut news = Vec::new();
        for i in 0..M::CONDITIONS.len() {
            let bit = 1 << i;
            if (now ^ was) & bit != 0 {
                news.push(self.model.condition_message(i, now & bit != 0));
            }
        }
        // Rounded to the nanosecond for the reader: sums of steps carry float noise.
        let message = format!(
            "t = {} s: {}",
            (self.time * 1e9).round() / 1e9,
            news.join("; ")
        );
        if now & !was & M::ALERTS != 0 {
            Outcome::Alert(message)
        } else {
            Outcome::Event(message)
        }
    }

    /// Inlined on the step path; the message is built out of line.
    #[inline]
    fn variable(ty: VarType, vr: u32) -> Result<M::Var> {
        match M::Var::lookup(ty, vr) {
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

    /// Checks every value reference of a get before reading any, and refreshes
    /// the outputs if one of them is calculated. No allocation: this is on the
    /// path of every communication step.
    fn prepare_get(&mut self, ty: VarType, vr: &[u32]) -> Result {
        let mut calculated = false;
        for &r in vr {
            calculated |= matches!(
                Self::variable(ty, r)?.info().causality,
                Causality::Output | Causality::CalculatedParameter | Causality::Local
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
        for (i, (value, &r)) in values.iter_mut().zip(vr).enumerate() {
            let var = Self::variable(VarType::Real, r)?;
            *value = match self.model.get_real(var) {
                Some(x) => x,
                // Off this loop: a call that came back into it would cost every read.
                None => return self.get_computed_reals(&vr[i..], &mut values[i..], outcome),
            };
        }
        Ok(outcome)
    }

    /// The rest of a Real read from the first value the step did not cache: the model's
    /// [`Model::computed_real`] where [`Model::get_real`] has none.
    #[cold]
    #[inline(never)]
    fn get_computed_reals(&self, vr: &[u32], values: &mut [f64], outcome: Outcome) -> Result {
        for (value, &r) in values.iter_mut().zip(vr) {
            let var = Self::variable(VarType::Real, r)?;
            *value = match self.model.get_real(var) {
                Some(x) => x,
                None => self.model.computed_real(var)?,
            };
        }
        Ok(outcome)
    }

    pub fn get_integer(&mut self, vr: &[u32], values: &mut [i32]) -> Result {
        let outcome = if self.model.is_dirty() {
            self.prepare_get(VarType::Integer, vr)?
        } else {
            Outcome::Ok
        };
        for (value, &r) in values.iter_mut().zip(vr) {
            let var = Self::variable(VarType::Integer, r)?;
            *value = self
                .model
                .get_integer(var)
                .ok_or_else(|| Failure::Error(format!("{} has no Integer value", var.name())))?;
        }
        Ok(outcome)
    }

    pub fn get_boolean(&mut self, vr: &[u32], values: &mut [bool]) -> Result {
        let outcome = if self.model.is_dirty() {
            self.prepare_get(VarType::Boolean, vr)?
        } else {
            Outcome::Ok
        };
        for (value, &r) in values.iter_mut().zip(vr) {
            let var = Self::variable(VarType::Boolean, r)?;
            let condition = M::CONDITIONS.iter().position(|&c| c == var);
            *value = match condition {
                // Model Exchange: a condition is what the host was told at the last event.
                Some(i) if self.kind == Kind::ModelExchange => self.reported & (1 << i) != 0,
                _ => self.model.get_boolean(var).ok_or_else(|| {
                    Failure::Error(format!("{} has no Boolean value", var.name()))
                })?,
            };
        }
        Ok(outcome)
    }

    /// Which variables may be set now (FMI 2.0, section 4.2.4 and the
    /// causality/variability table).
    #[inline]
    fn check_settable(&self, var: M::Var) -> Result<()> {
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
            _ => error(format_args!("{} is {} and cannot be set", info.name, info.causality.phrase())),
        }
    }

    #[inline]
    pub fn set_real(&mut self, vr: &[u32], values: &[f64]) -> Result {
        // One value (the usual input update): Model::set_real checks it before storing.
        if let ([r], [value]) = (vr, values) {
            let var = Self::variable(VarType::Real, *r)?;
            self.check_settable(var)?;
            var.info().admit_real(*value)?;
            self.model.set_real(var, *value)?;
            self.inputs.reset(var);
            return Ok(Outcome::Ok);
        }
        // All or nothing: check every pair before the first is stored.
        for (&r, &value) in vr.iter().zip(values) {
            let var = Self::variable(VarType::Real, r)?;
            self.check_settable(var)?;
            var.info().admit_real(value)?;
            self.model.check_real(var, value)?;
        }
        for (&r, &value) in vr.iter().zip(values) {
            let var = Self::variable(VarType::Real, r)?;
            self.model.set_real(var, value)?;
            self.inputs.reset(var);
        }
        Ok(Outcome::Ok)
    }

    pub fn set_integer(&mut self, vr: &[u32], values: &[i32]) -> Result {
        let mut staged = self.model.clone();
        for (&r, &value) in vr.iter().zip(values) {
            let var = Self::variable(VarType::Integer, r)?;
            self.check_settable(var)?;
            var.info().admit_integer(value)?;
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

    /// No model here has String variables: any value reference is checked and,
    /// if it were one, refused.
    pub fn string_variable(&self, vr: &[u32]) -> Result {
        match vr.first() {
            None => Ok(Outcome::Ok),
            Some(&r) => {
                let var = Self::variable(VarType::String, r)?;
                error(format_args!("{} is a String: not supported", var.name()))
            }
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
        self.model.do_step(t, h, self.inputs.rates())?;
        if self.inputs.moving() {
            self.inputs.extrapolate(&mut self.model, h)?;
        }
        self.model.update()?;
        self.time = t + h;
        Ok(self.report_conditions())
    }

    pub fn snapshot(&self) -> Snapshot<M> {
        Snapshot {
            magic: Snapshot::<M>::MAGIC,
            model: self.model.clone(),
            inputs: self.inputs.clone(),
            time: self.time,
            stop_time: self.stop_time,
            state: self.state,
            kind: self.kind,
            last_step_status: self.last_step_status,
            reported: self.reported,
        }
    }

    /// Restores everything a snapshot holds, the state machine's state too (so a
    /// master can roll back out of an error, as the standard allows). A state of
    /// the other interface is refused: its state machine state means nothing here.
    pub fn restore(&mut self, s: &Snapshot<M>) -> Result {
        if s.kind != self.kind {
            return error(format_args!(
                "the FMU state was taken from a {} instance; this instance is {}",
                s.kind.name(),
                self.kind.name()
            ));
        }
        self.model = s.model.clone();
        self.inputs = s.inputs.clone();
        self.time = s.time;
        self.stop_time = s.stop_time;
        self.state = s.state;
        self.last_step_status = s.last_step_status;
        self.reported = s.reported;
        Ok(Outcome::Ok)
    }

    // Model Exchange.

    pub fn set_time(&mut self, t: f64) -> Result {
        if !t.is_finite() {
            return error(format_args!("time = {t} s is not a finite number"));
        }
        self.time = t;
        self.model.set_time(t);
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
            Outcome::Ok => self.report_conditions(),
            other => other,
        })
    }

    pub fn enter_continuous_time_mode(&mut self) -> Result {
        self.state = State::ContinuousTimeMode;
        Ok(Outcome::Ok)
    }

    /// nx must be the declared number of continuous states.
    fn check_states(&self, nx: usize) -> Result<()> {
        let declared = M::Var::CAPABILITIES.number_of_continuous_states;
        if nx == declared {
            return Ok(());
        }
        if declared == 0 {
            return error(format_args!(
                "nx = {nx}, but this model has no continuous states (numberOfContinuousStates = 0)"
            ));
        }
        error(format_args!(
            "nx = {nx}, but this model has {declared} continuous states"
        ))
    }

    pub fn continuous_states(&mut self, x: &mut [f64]) -> Result {
        self.check_states(x.len())?;
        self.model.continuous_states(x);
        Ok(Outcome::Ok)
    }

    pub fn set_continuous_states(&mut self, x: &[f64]) -> Result {
        self.check_states(x.len())?;
        if let Some(bad) = x.iter().position(|v| !v.is_finite()) {
            return error(format_args!("x[{bad}] = {} is not a finite number", x[bad]));
        }
        self.model.set_continuous_states(x)?;
        Ok(Outcome::Ok)
    }

    pub fn derivatives(&mut self, dx: &mut [f64]) -> Result {
        self.check_states(dx.len())?;
        let outcome = self.refresh()?;
        self.model.derivatives(dx)?;
        Ok(outcome)
    }

    pub fn nominals(&mut self, x: &mut [f64]) -> Result {
        self.check_states(x.len())?;
        self.model.nominals(x);
        Ok(Outcome::Ok)
    }

    pub fn event_indicators(&mut self, z: &mut [f64]) -> Result {
        let declared = M::Var::CAPABILITIES.number_of_event_indicators;
        if z.len() != declared {
            return error(format_args!(
                "ni = {}, but this model has {declared} event indicators",
                z.len()
            ));
        }
        let outcome = self.refresh()?;
        if !self.model.is_initialized() {
            return error(format_args!(
                "the model is not initialized: parameters are checked in fmi2ExitInitializationMode"
            ));
        }
        self.model.latched_event_indicators(z, self.reported)?;
        Ok(outcome)
    }

    /// Directional derivative of unknowns with respect to knowns at the current point.
    pub fn directional_derivative(
        &mut self,
        unknowns: &[u32],
        knowns: &[u32],
        seed: &[f64],
        out: &mut [f64],
    ) -> Result {
        let outcome = self.refresh()?;
        let mut known_vars = Vec::with_capacity(knowns.len());
        for (&r, &dv) in knowns.iter().zip(seed) {
            let var = Self::variable(VarType::Real, r)?;
            if !dv.is_finite() {
                return error(format_args!(
                    "the seed for {} = {dv} is not finite",
                    var.name()
                ));
            }
            known_vars.push(var);
        }
        let mut unknown_vars = Vec::with_capacity(unknowns.len());
        for &r in unknowns {
            unknown_vars.push(Self::variable(VarType::Real, r)?);
        }
        self.model
            .directional_derivative(&unknown_vars, &known_vars, seed, out)?;
        Ok(outcome)
    }

    pub fn set_input_derivatives(&mut self, vr: &[u32], order: &[i32], values: &[f64]) -> Result {
        let mut staged = self.inputs.clone();
        for ((&r, &n), &v) in vr.iter().zip(order).zip(values) {
            staged.set(Self::variable(VarType::Real, r)?, n, v)?;
        }
        self.inputs = staged;
        Ok(Outcome::Ok)
    }

    pub fn output_derivatives(&mut self, vr: &[u32], order: &[i32], out: &mut [f64]) -> Result {
        let outcome = self.refresh()?;
        let max = M::Var::CAPABILITIES.max_output_derivative_order;
        for ((value, &r), &n) in out.iter_mut().zip(vr).zip(order) {
            let var = Self::variable(VarType::Real, r)?;
            if n < 1 || n as u32 > max {
                let name = var.name();
                return error(format_args!(
                    "order {n} for {name}: maxOutputDerivativeOrder is {max}"
                ));
            }
            *value = self.model.output_derivative(var, n, self.inputs.rates())?;
        }
        Ok(outcome)
    }
}
