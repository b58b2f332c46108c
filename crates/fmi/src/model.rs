//! The landing gear behind the variable table: parameter and input values,
//! the cached outputs, and the equilibrium update. Safe code, no FFI: the
//! glue in `export.rs` turns its results into FMI statuses and log messages.

use crate::vars::{Start, Var};
use landing_gear_model::{ForceLaw, Gear, Params, Partial, State, Warm};

/// What an operation tells the host besides its values.
#[derive(Debug, Clone, PartialEq)]
pub enum Outcome {
    Ok,
    /// The call did its job and has news for the log (fmi2OK, category logEvents):
    /// an overload episode starts or ends.
    Event(String),
    /// The call did its job but something is not quite right (an overload, with
    /// warnOnOverload = true).
    Warning(String),
}

/// An error the host must hear about; the model's values are unchanged.
pub type ModelError = String;

#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Outputs {
    pub vertical_load: f64,
    pub deflection: f64,
    pub height: f64,
    pub alpha: f64,
    pub beta: f64,
    pub theta3: f64,
    pub theta4: f64,
    pub spring_length: f64,
    pub spring_force: f64,
    pub stiffness: f64,
    pub capacity: f64,
    /// W / capacity.
    pub load_ratio: f64,
    pub overloaded: bool,
}

impl Outputs {
    fn from_state(s: &State, vertical_load: f64, capacity: f64, overloaded: bool) -> Outputs {
        Outputs {
            load_ratio: vertical_load / capacity,
            vertical_load,
            deflection: s.deflection,
            height: s.height,
            alpha: s.alpha,
            beta: s.beta,
            theta3: s.theta3,
            theta4: s.theta4,
            spring_length: s.spring_length,
            spring_force: s.spring_force,
            stiffness: s.stiffness,
            capacity,
            overloaded,
        }
    }

    fn all_finite(&self) -> bool {
        [
            self.vertical_load,
            self.deflection,
            self.height,
            self.alpha,
            self.beta,
            self.theta3,
            self.theta4,
            self.spring_length,
            self.spring_force,
            self.stiffness,
            self.capacity,
            self.load_ratio,
        ]
        .iter()
        .all(|x| x.is_finite())
    }
}

#[derive(Clone, Debug)]
pub struct Model {
    pub a: f64,
    pub b: f64,
    pub l0: f64,
    pub k_s: f64,
    pub g: f64,
    pub force_law: i32,
    /// fmi2Warning from the calls that compute an overloaded configuration.
    pub warn_on_overload: bool,
    pub mass: f64,
    pub load: f64,
    /// First time derivatives of the inputs (fmi2SetRealInputDerivatives),
    /// kg/s and N/s; zero until set, and reset when the input is set.
    pub mass_rate: f64,
    pub load_rate: f64,
    pub(crate) gear: Option<Gear>,
    pub(crate) outputs: Outputs,
    /// Last equilibrium: the warm start of the next solve.
    pub(crate) last_warm: Option<Warm>,
    /// Inputs or k_s changed since the outputs were computed.
    pub(crate) dirty: bool,
    /// Load-law evaluations of the last update (for benchmarks).
    pub last_evaluations: u32,
}

fn start_real(var: Var) -> f64 {
    match var.info().start {
        Start::Real(x) => x,
        _ => f64::NAN,
    }
}

fn start_integer(var: Var) -> i32 {
    match var.info().start {
        Start::Integer(x) => x,
        _ => 0,
    }
}

fn start_boolean(var: Var) -> bool {
    matches!(var.info().start, Start::Boolean(true))
}

/// A refusal's message, formatted out of line so that a check on the input path costs a
/// compare.
#[cold]
#[inline(never)]
fn refusal(message: std::fmt::Arguments) -> ModelError {
    message.to_string()
}

impl Default for Model {
    fn default() -> Self {
        Model::new()
    }
}

impl Model {
    /// The instantiated defaults: the start values of the modelDescription.
    pub fn new() -> Model {
        Model {
            a: start_real(Var::A),
            b: start_real(Var::B),
            l0: start_real(Var::L0),
            k_s: start_real(Var::KS),
            g: start_real(Var::G),
            force_law: start_integer(Var::ForceLaw),
            warn_on_overload: start_boolean(Var::WarnOnOverload),
            mass: start_real(Var::Mass),
            load: start_real(Var::Load),
            mass_rate: 0.0,
            load_rate: 0.0,
            gear: None,
            outputs: Outputs::default(),
            last_warm: None,
            dirty: true,
            last_evaluations: 0,
        }
    }

    pub fn gear(&self) -> Option<&Gear> {
        self.gear.as_ref()
    }

    pub fn outputs(&self) -> &Outputs {
        &self.outputs
    }

    pub fn is_dirty(&self) -> bool {
        self.dirty
    }

    pub fn params(&self) -> Result<Params, ModelError> {
        let law = ForceLaw::from_code(self.force_law).ok_or_else(|| {
            format!(
                "forceLaw = {} must be 1 (exact) or 2 (paper eq. 8)",
                self.force_law
            )
        })?;
        Ok(Params {
            a: self.a,
            b: self.b,
            l0: self.l0,
            k_s: self.k_s,
            law,
        })
    }

    pub fn total_load(&self) -> f64 {
        self.mass * self.g + self.load
    }

    /// The value of a Real variable. Outputs are the cached results of the
    /// last update.
    #[inline]
    pub fn get_real(&self, var: Var) -> Option<f64> {
        let o = &self.outputs;
        Some(match var {
            Var::A => self.a,
            Var::B => self.b,
            Var::L0 => self.l0,
            Var::KS => self.k_s,
            Var::G => self.g,
            Var::Mass => self.mass,
            Var::Load => self.load,
            Var::VerticalLoad => o.vertical_load,
            Var::Deflection => o.deflection,
            Var::Height => o.height,
            Var::Alpha => o.alpha,
            Var::Beta => o.beta,
            Var::Theta3 => o.theta3,
            Var::Theta4 => o.theta4,
            Var::SpringLength => o.spring_length,
            Var::SpringForce => o.spring_force,
            Var::Stiffness => o.stiffness,
            Var::Capacity => o.capacity,
            Var::LoadRatio => o.load_ratio,
            Var::ForceLaw | Var::Overloaded | Var::WarnOnOverload => return None,
        })
    }

    /// Checks a Real value for `var` without storing it (so that a vector of
    /// values is applied all or nothing). Always inlined: on the input path the
    /// checks fold to compares, and `refusal` formats out of line.
    #[inline(always)]
    pub fn check_real(&self, var: Var, value: f64) -> Result<(), ModelError> {
        if !value.is_finite() {
            let name = var.info().name;
            return Err(refusal(format_args!(
                "{name} = {value} is not a finite number"
            )));
        }
        match var {
            Var::Mass if value < 0.0 => Err(refusal(format_args!(
                "mass = {value} kg must not be negative"
            ))),
            Var::KS if value <= 0.0 => Err(refusal(format_args!(
                "k_s = {value} N/m must be positive and finite"
            ))),
            Var::G if value < 0.0 => Err(refusal(format_args!(
                "g = {value} m/s2 must not be negative"
            ))),
            _ => Ok(()),
        }
    }

    /// Stores a checked Real value. A new k_s rescales the gear at once (it
    /// is tunable); the geometry waits for `initialize`.
    #[inline(always)]
    pub fn set_real(&mut self, var: Var, value: f64) -> Result<(), ModelError> {
        self.check_real(var, value)?;
        match var {
            Var::A => self.a = value,
            Var::B => self.b = value,
            Var::L0 => self.l0 = value,
            Var::G => self.g = value,
            Var::Mass => (self.mass, self.mass_rate) = (value, 0.0),
            Var::Load => (self.load, self.load_rate) = (value, 0.0),
            Var::KS => self.set_spring_constant(value)?,
            Var::VerticalLoad
            | Var::Deflection
            | Var::Height
            | Var::Alpha
            | Var::Beta
            | Var::Theta3
            | Var::Theta4
            | Var::SpringLength
            | Var::SpringForce
            | Var::Stiffness
            | Var::Capacity
            | Var::LoadRatio
            | Var::ForceLaw
            | Var::Overloaded
            | Var::WarnOnOverload => return Err(format!("{} cannot be set", var.info().name)),
        }
        if matches!(var, Var::A | Var::B | Var::L0 | Var::G) {
            self.gear = None;
        }
        self.dirty = true;
        Ok(())
    }

    /// Out of line: rescaling copies the gear, which the input path must not pay for.
    #[inline(never)]
    fn set_spring_constant(&mut self, k_s: f64) -> Result<(), ModelError> {
        if let Some(gear) = &self.gear {
            self.gear = Some(gear.with_spring_constant(k_s).map_err(|e| e.to_string())?);
        }
        self.k_s = k_s;
        Ok(())
    }

    pub fn get_integer(&self, var: Var) -> Option<i32> {
        match var {
            Var::ForceLaw => Some(self.force_law),
            _ => None,
        }
    }

    pub fn set_integer(&mut self, var: Var, value: i32) -> Result<(), ModelError> {
        match var {
            Var::ForceLaw if ForceLaw::from_code(value).is_some() => {
                self.force_law = value;
                self.gear = None;
                self.dirty = true;
                Ok(())
            }
            Var::ForceLaw => Err(format!(
                "forceLaw = {value} must be 1 (exact, virtual work) or 2 (paper eq. 8)"
            )),
            _ => Err(format!("{} is not an Integer variable", var.info().name)),
        }
    }

    pub fn get_boolean(&self, var: Var) -> Option<bool> {
        match var {
            Var::Overloaded => Some(self.outputs.overloaded),
            Var::WarnOnOverload => Some(self.warn_on_overload),
            _ => None,
        }
    }

    pub fn set_boolean(&mut self, var: Var, value: bool) -> Result<(), ModelError> {
        match var {
            Var::WarnOnOverload => {
                self.warn_on_overload = value;
                Ok(())
            }
            _ => Err(format!("{} cannot be set", var.info().name)),
        }
    }

    /// Builds the gear from the parameters (fixed from here on) and computes
    /// the outputs for the current inputs.
    pub fn initialize(&mut self) -> Result<Outcome, ModelError> {
        if !(self.g.is_finite() && self.g >= 0.0) {
            return Err(format!(
                "g = {} m/s2 must be finite and not negative",
                self.g
            ));
        }
        let gear = Gear::new(self.params()?).map_err(|e| e.to_string())?;
        self.gear = Some(gear);
        self.last_warm = None;
        self.dirty = true;
        self.update()
    }

    /// Outputs for the current inputs, if they changed; warm-started from the
    /// last equilibrium. On error the outputs keep their last valid values.
    pub fn update(&mut self) -> Result<Outcome, ModelError> {
        let Some(gear) = &self.gear else {
            return Err(
                "the gear is not built yet: parameters are checked in fmi2ExitInitializationMode"
                    .into(),
            );
        };
        if !self.dirty {
            return Ok(Outcome::Ok);
        }
        let w = self.total_load();
        if !w.is_finite() {
            return Err(format!(
                "the total load mass*g + load = {} kg * {} m/s2 + {} N is not finite",
                self.mass, self.g, self.load
            ));
        }
        let solution = gear
            .solve_from(w, self.last_warm)
            .map_err(|e| format!("equilibrium for W = {w} N: {e}"))?;
        // The limits themselves count as overloaded: that is the z <= 0 side
        // of the event indicators capacity - W and W - W(full extension), so
        // Co-Simulation and Model Exchange agree exactly at the boundary.
        let at_limit = w >= gear.capacity() || w <= gear.full_extension_load();
        let outputs = Outputs::from_state(
            &solution.state,
            w,
            gear.capacity(),
            solution.overloaded.is_some() || at_limit,
        );
        if !outputs.all_finite() {
            return Err(format!(
                "internal error: the equilibrium for W = {w} N is not finite; outputs unchanged"
            ));
        }
        self.last_evaluations = solution.evaluations;
        self.outputs = outputs;
        self.last_warm = Some(solution.warm);
        self.dirty = false;
        Ok(Outcome::Ok)
    }

    /// What the host hears of the overload flag, given the flag it last heard
    /// (`reported`): with warnOnOverload a warning at every call while overloaded,
    /// otherwise one event message where an episode starts and one where it ends.
    pub fn overload_outcome(&self, reported: bool) -> Outcome {
        let now = self.outputs.overloaded;
        match self.overload_message() {
            Some(message) if self.warn_on_overload => Outcome::Warning(format!("overloaded: {message}")),
            Some(message) if !reported => Outcome::Event(format!(
                "overload begins: {message}; the calls return fmi2OK (set warnOnOverload = true for fmi2Warning)"
            )),
            None if reported && !now => Outcome::Event(format!(
                "overload ends: W = {:.6} N is back in the stable range ({:.6} N to the capacity {:.6} N)",
                self.outputs.vertical_load,
                self.gear.as_ref().map_or(f64::NAN, Gear::full_extension_load),
                self.outputs.capacity
            )),
            _ => Outcome::Ok,
        }
    }

    /// What is wrong while the load is outside the stable range.
    pub fn overload_message(&self) -> Option<String> {
        let gear = self.gear.as_ref()?;
        if !self.outputs.overloaded {
            return None;
        }
        let w = self.outputs.vertical_load;
        if w >= gear.capacity() {
            Some(format!(
                "W = {w:.6} N is at or above the capacity {:.6} N (snap-through at beta = {:.4} deg); \
                 outputs hold the snap-through configuration",
                gear.capacity(),
                (std::f64::consts::PI - gear.alpha_peak()).to_degrees()
            ))
        } else {
            Some(format!(
                "W = {w:.6} N pulls to or beyond full extension ({:.6} N at alpha = 90 deg); \
                 outputs hold the fully extended configuration",
                gear.full_extension_load()
            ))
        }
    }

    /// Sets the first time derivative of an input.
    pub fn set_input_rate(&mut self, var: Var, order: i32, rate: f64) -> Result<(), ModelError> {
        let name = var.info().name;
        if order != 1 {
            return Err(format!("order {order} for {name}: this FMU interpolates inputs with first derivatives only"));
        }
        if !rate.is_finite() {
            return Err(format!(
                "the derivative of {name} = {rate} is not a finite number"
            ));
        }
        match var {
            Var::Mass => self.mass_rate = rate,
            Var::Load => self.load_rate = rate,
            _ => {
                return Err(format!(
                    "{name} is not an input: only mass and load have input derivatives"
                ))
            }
        }
        Ok(())
    }

    /// Inputs at the end of a step of `h` seconds, extrapolated with their
    /// derivatives (canInterpolateInputs).
    #[inline]
    pub fn advance_inputs(&mut self, h: f64) -> Result<(), ModelError> {
        if self.mass_rate == 0.0 && self.load_rate == 0.0 {
            return Ok(());
        }
        self.extrapolate_inputs(h)
    }

    #[inline(never)]
    fn extrapolate_inputs(&mut self, h: f64) -> Result<(), ModelError> {
        let mass = self.mass + h * self.mass_rate;
        let load = self.load + h * self.load_rate;
        if !(mass.is_finite() && load.is_finite()) {
            return Err(format!("the inputs extrapolated over the step are not finite (mass = {mass} kg, load = {load} N)"));
        }
        if mass < 0.0 {
            return Err(format!("mass extrapolated over the step with derivative {} kg/s becomes {mass} kg, which is negative", self.mass_rate));
        }
        (self.mass, self.load, self.dirty) = (mass, load, true);
        Ok(())
    }

    /// d(output)/dW and d(output)/dk_s at the current equilibrium, for a
    /// Real output or the capacity; `None` for any other variable.
    pub fn partials(&self, var: Var) -> Option<Partial> {
        let gear = self.gear.as_ref()?;
        let state = gear.state_at(self.outputs.alpha);
        let s = gear.sensitivities(&state, self.outputs.overloaded);
        Some(match var {
            Var::VerticalLoad => Partial {
                load: 1.0,
                k_s: 0.0,
            },
            Var::Deflection => s.deflection,
            Var::Height => s.height,
            Var::Alpha => s.alpha,
            Var::Beta => s.beta,
            Var::Theta3 => s.theta3,
            Var::Theta4 => s.theta4,
            Var::SpringLength => s.spring_length,
            Var::SpringForce => s.spring_force,
            Var::Stiffness => s.stiffness,
            Var::Capacity => s.capacity,
            // W / C(k_s): C is proportional to k_s.
            Var::LoadRatio => {
                let (w, c) = (self.outputs.vertical_load, self.outputs.capacity);
                Partial {
                    load: 1.0 / c,
                    k_s: -w / (c * c) * s.capacity.k_s,
                }
            }
            Var::A
            | Var::B
            | Var::L0
            | Var::KS
            | Var::G
            | Var::ForceLaw
            | Var::Mass
            | Var::Load
            | Var::Overloaded
            | Var::WarnOnOverload => return None,
        })
    }

    /// dW/dt from the input derivatives, N/s.
    pub fn load_rate_total(&self) -> f64 {
        self.g * self.mass_rate + self.load_rate
    }
}
