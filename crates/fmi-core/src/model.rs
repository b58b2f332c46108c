//! What a model supplies to the FMI layer: the `Model` trait, in the spirit of
//! Reference-FMUs' `model.h`. Everything here is safe code over Rust values; the
//! layer owns the state machine, the logging, the argument checks, the FMU-state
//! frame and the 44 exports.
//!
//! Defaults refuse or do nothing, so a model implements only what its
//! modelDescription declares.

use crate::fmustate::StateReader;
use crate::vars::{Start, Variable};

/// An error the host must hear about; the model's values are unchanged. The
/// layer prefixes the function's name and logs it.
pub type ModelError = String;

/// A refusal's message, formatted out of line so that a check on the input path
/// costs a compare.
#[cold]
#[inline(never)]
pub fn refusal(message: std::fmt::Arguments) -> ModelError {
    message.to_string()
}

/// A value as a modeller reads it in a message: the shortest round-trip form, with
/// an exponent only when very large or small (1e300, not three hundred digits).
pub fn num(x: f64) -> String {
    let m = x.abs();
    if !x.is_finite() || m == 0.0 || (1e-4..1e9).contains(&m) {
        format!("{x}")
    } else {
        format!("{x:e}")
    }
}

/// One map from a model's Real outputs to the fields of the struct that holds
/// them: `fmi2::output_map!(pub mod outputs for Outputs { Force => force, ... })`
/// gives the module `outputs` with `VARS` (the variables, in map order), `N`,
/// `get(&o, var)` (`None` for a variable not in the map), `values(&o)` and
/// `set_values(&mut o, values)`, so that reading, serializing, checking and naming
/// the outputs walk one list. `Var` must be in scope where it is invoked.
#[macro_export]
macro_rules! output_map {
    ($vis:vis mod $name:ident for $ty:ty { $($var:ident => $($field:ident).+),* $(,)? }) => {
        /// The Real outputs and their fields (`fmi2::output_map!`).
        $vis mod $name {
            #[allow(unused_imports)]
            use super::*;

            pub const VARS: &[Var] = &[$(Var::$var),*];
            pub const N: usize = VARS.len();

            #[inline(always)]
            pub fn get(o: &$ty, var: Var) -> Option<f64> {
                match var {
                    $(Var::$var => Some(o.$($field).+),)*
                    #[allow(unreachable_patterns)]
                    _ => None,
                }
            }

            #[inline(always)]
            pub fn values(o: &$ty) -> [f64; N] {
                [$(o.$($field).+),*]
            }

            pub fn set_values(o: &mut $ty, values: [f64; N]) {
                let mut values = values.into_iter();
                $(o.$($field).+ = values.next().unwrap_or(f64::NAN);)*
            }
        }
    };
}

/// One map from variables to the fields of a struct that holds their values, of any
/// `Copy` type: `fmi2::field_map!(pub mod states: f64 for RigState { Z => z, V => v })`
/// gives the module `states` with `VARS` (in map order), `get(&s, var)` and
/// `set(&mut s, var, value)` (`None`/`false` for a variable not in the map), so that an
/// adapter declares once which variable is which field and routes get and set through
/// the map. A field may be a path (`p.k_s`). `Var` must be in scope where it is invoked.
#[macro_export]
macro_rules! field_map {
    ($vis:vis mod $name:ident: $t:ty, for $ty:ty { $($var:ident => $($field:ident).+),* $(,)? }) => {
        /// Variables and their fields (`fmi2::field_map!`).
        $vis mod $name {
            #[allow(unused_imports)]
            use super::*;

            pub const VARS: &[Var] = &[$(Var::$var),*];

            #[inline(always)]
            pub fn get(s: &$ty, var: Var) -> Option<$t> {
                match var {
                    $(Var::$var => Some(s.$($field).+),)*
                    #[allow(unreachable_patterns)]
                    _ => None,
                }
            }

            /// Stores `value` in the field of `var`; false if `var` is not in the map.
            #[inline(always)]
            pub fn set(s: &mut $ty, var: Var, value: $t) -> bool {
                match var {
                    $(Var::$var => s.$($field).+ = value,)*
                    #[allow(unreachable_patterns)]
                    _ => return false,
                }
                true
            }
        }
    };
}

/// The parameter map beside the output map: [`field_map!`] for Real parameters and
/// inputs, `fmi2::param_map!(pub mod params for GearLoad { A => p.a, Mass => mass })`.
#[macro_export]
macro_rules! param_map {
    ($vis:vis mod $name:ident for $ty:ty { $($body:tt)* }) => {
        $crate::field_map!($vis mod $name: f64, for $ty { $($body)* });
    };
}

/// What an operation tells the host besides its values.
#[derive(Debug, Clone, PartialEq)]
pub enum Outcome {
    Ok,
    /// The call did its job (fmi2OK) and has news for the log, category logEvents:
    /// a condition ended, or an ordinary one began (not in [`Model::ALERTS`]).
    Event(String),
    /// The call did its job (fmi2OK) and has news that the log shows as a warning,
    /// category logEvents: a condition of [`Model::ALERTS`] began, a physics limit
    /// the user must see. Hosts that show only warnings and errors (OMSimulator's
    /// release builds) show it; the status stays fmi2OK, so no master stops.
    Alert(String),
    /// The call did its job but something is not quite right.
    Warning(String),
}

/// One model behind the FMI layer.
pub trait Model: Clone + Send + Sized + 'static {
    /// The variable table generated from the modelDescription.
    type Var: Variable;

    /// Boolean outputs that the host hears of once where they begin and once where
    /// they end, never through a status: a master must not stop because the physics
    /// reached a limit. Bit i of [`Model::conditions`] is `CONDITIONS[i]`. In Model
    /// Exchange their values change only at events.
    const CONDITIONS: &'static [Self::Var] = &[];

    /// Bits of [`Model::conditions`] whose beginning is a limit the user must see:
    /// logged with the severity of a warning ([`Outcome::Alert`]). The others (an
    /// ordinary event, such as a touchdown) begin with an fmi2OK message. Every
    /// condition by default.
    const ALERTS: u32 = u32::MAX;

    /// Version of the model's hidden part of an FMU state ([`Model::write_hidden`]).
    const STATE_VERSION: u16 = 1;

    /// A model to set the start values on ([`Model::instantiated`]): any values the
    /// setters accept.
    fn new() -> Self;

    /// The instantiated defaults: [`Model::new`] with each parameter's and input's start
    /// value set through the setters, in declaration order. A start value the model
    /// refuses is a bug of the modelDescription: a panic (`check_calls` instantiates).
    fn instantiated() -> Self {
        let mut m = Self::new();
        for v in Self::Var::TABLE
            .iter()
            .filter(|v| crate::fmustate::in_state(v))
        {
            let set = match v.start {
                Start::Real(x) => v.admit_real(x).and_then(|()| m.set_real(v.var, x)),
                Start::Integer(x) => v.admit_integer(x).and_then(|()| m.set_integer(v.var, x)),
                Start::Boolean(x) => m.set_boolean(v.var, x),
                Start::None | Start::String(_) => Ok(()),
            };
            set.unwrap_or_else(|e| panic!("the start value of {} is refused: {e}", v.name));
        }
        m
    }

    // ---- values ------------------------------------------------------------

    /// The value of a Real variable (outputs as of the last update).
    fn get_real(&self, var: Self::Var) -> Option<f64>;

    /// A Real output that the model computes only when it is read, not in its update, for
    /// a `var` where [`Model::get_real`] gives `None` (the layer reads it off the path of the
    /// values a step caches). An error where it is not finite (never a NaN or an infinity);
    /// by default `var` has no Real value.
    fn computed_real(&self, var: Self::Var) -> Result<f64, ModelError> {
        Err(format!("{} has no Real value", var.name()))
    }

    /// Checks a Real value without storing it, so that a vector of values is
    /// applied all or nothing. The layer has checked that `var` may be set now and
    /// that `value` is finite.
    fn check_real(&self, _var: Self::Var, _value: f64) -> Result<(), ModelError> {
        Ok(())
    }

    /// Stores a Real value (checking it as [`Model::check_real`] does).
    fn set_real(&mut self, var: Self::Var, value: f64) -> Result<(), ModelError>;

    fn get_integer(&self, _var: Self::Var) -> Option<i32> {
        None
    }

    fn set_integer(&mut self, var: Self::Var, _value: i32) -> Result<(), ModelError> {
        Err(format!("{} cannot be set", var.name()))
    }

    fn get_boolean(&self, _var: Self::Var) -> Option<bool> {
        None
    }

    fn set_boolean(&mut self, var: Self::Var, _value: bool) -> Result<(), ModelError> {
        Err(format!("{} cannot be set", var.name()))
    }

    // ---- life cycle --------------------------------------------------------

    /// Inputs or parameters changed since the outputs were computed. By default
    /// never: a model that evaluates its outputs at each read caches nothing.
    fn is_dirty(&self) -> bool {
        false
    }

    /// The parameters have been checked and the outputs computed at least once; by
    /// default always (nothing to build).
    fn is_initialized(&self) -> bool {
        true
    }

    /// fmi2ExitInitializationMode: checks the parameters (fixed from here on)
    /// and computes the outputs.
    fn initialize(&mut self) -> Result<(), ModelError>;

    /// Recomputes the outputs from the current inputs and states, if they changed;
    /// nothing by default (see [`Model::is_dirty`]).
    fn update(&mut self) -> Result<(), ModelError> {
        Ok(())
    }

    /// Co-Simulation: a model with states integrates them from `t` over `h` (checked
    /// by the layer), with the inputs moving at `input_rates` (per Real input, in
    /// declaration order; 0: held). The layer then moves the inputs to the step's
    /// end and updates the outputs.
    fn do_step(&mut self, _t: f64, _h: f64, _input_rates: &[f64]) -> Result<(), ModelError> {
        Ok(())
    }

    // ---- conditions (see CONDITIONS) ----------------------------------------

    /// Bit i set while `CONDITIONS[i]` is true, read through [`Model::get_boolean`].
    #[inline(always)]
    fn conditions(&self) -> u32 {
        let on =
            |(i, &var): (usize, &Self::Var)| u32::from(self.get_boolean(var) == Some(true)) << i;
        Self::CONDITIONS
            .iter()
            .enumerate()
            .map(on)
            .fold(0, |bits, bit| bits | bit)
    }

    /// The message where condition `index` begins (`begins`) or ends.
    fn condition_message(&self, _index: usize, _begins: bool) -> String {
        String::new()
    }

    /// A warning for every reporting call (fmi2DoStep, initialization, events)
    /// while it is `Some`: for users who asked to be stopped.
    fn warning(&self) -> Option<String> {
        None
    }

    // ---- Model Exchange ------------------------------------------------------

    /// The event indicators; `z` has the declared length.
    fn event_indicators(&self, _z: &mut [f64]) -> Result<(), ModelError> {
        Ok(())
    }

    /// The event indicators while the conditions are `latched` (those of the last
    /// event, the bits of [`Model::conditions`]); by default [`Model::event_indicators`].
    /// With [`Model::event_conditions`], for conditions with hysteresis.
    fn latched_event_indicators(&self, z: &mut [f64], _latched: u32) -> Result<(), ModelError> {
        self.event_indicators(z)
    }

    /// The conditions at a Model Exchange event, given those of the last event
    /// (`latched`); by default [`Model::conditions`]. A condition that is the sign of
    /// an indicator needs hysteresis here: a root finder lands on the zero of an
    /// indicator that is linear in time to the bit, and no sign change follows, so
    /// the condition must flip at the zero itself, and the indicator then move away
    /// from it (see the stroke-driven gear).
    fn event_conditions(&self, _latched: u32) -> u32 {
        self.conditions()
    }

    /// The continuous states; `x` has the declared length.
    fn continuous_states(&self, _x: &mut [f64]) {}

    fn set_continuous_states(&mut self, _x: &[f64]) -> Result<(), ModelError> {
        Ok(())
    }

    fn derivatives(&self, _dx: &mut [f64]) -> Result<(), ModelError> {
        Ok(())
    }

    /// By default the modelDescription's (`Variable::NOMINALS`).
    fn nominals(&self, x: &mut [f64]) {
        match Self::Var::NOMINALS {
            n if n.len() == x.len() => x.copy_from_slice(n),
            _ => x.fill(1.0),
        }
    }

    /// The independent variable moved (fmi2SetTime; and the end of each step in CS).
    fn set_time(&mut self, _t: f64) {}

    // ---- derivatives -------------------------------------------------------

    /// d(unknowns)/d(knowns) · seed at the current point.
    fn directional_derivative(
        &mut self,
        _unknowns: &[Self::Var],
        _knowns: &[Self::Var],
        _seed: &[f64],
        _out: &mut [f64],
    ) -> Result<(), ModelError> {
        Err("this model provides no directional derivatives".into())
    }

    /// fmi2GetRealOutputDerivatives for one output (the layer has checked that 1 <=
    /// `order` <= maxOutputDerivativeOrder): by default the directional derivative
    /// along the inputs' rates, which is dy/dt for a model without states.
    fn output_derivative(
        &mut self,
        var: Self::Var,
        _order: i32,
        input_rates: &[f64],
    ) -> Result<f64, ModelError> {
        let inputs: Vec<Self::Var> = crate::inputs::real_inputs::<Self::Var>()
            .map(|v| v.var)
            .collect();
        let mut d = [0.0];
        self.directional_derivative(&[var], &inputs, input_rates, &mut d)?;
        Ok(d[0])
    }

    // ---- FMU state -----------------------------------------------------------

    /// What an FMU state needs besides the parameters, inputs, input derivatives and
    /// continuous states,
    /// which the layer writes from the variable table: memory the table cannot see
    /// (a warm start, cached results, flags). Nothing by default.
    fn write_hidden(&self, _out: &mut Vec<u8>) {}

    /// Reads what [`Model::write_hidden`] wrote, into a model whose parameters,
    /// inputs and states the layer has set through the setters: checks every value,
    /// and that the hidden state agrees with them.
    fn read_hidden(&mut self, _r: &mut StateReader) -> Result<(), ModelError> {
        Ok(())
    }
}
