//! The landing gear behind the variable table: parameter and input values,
//! the cached outputs, and the equilibrium update. Safe code, no FFI: the
//! layer (`fmi2`) turns its results into FMI statuses and log messages.

use crate::vars::{Var, Variable};
use fmi2::fmustate::{StateReader, StateWriter};
use fmi2::{Model, ModelError};
use landing_gear_model::{ForceLaw, Gear, Params, Partial, State, Warm};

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

    /// The Real outputs, in one order for serialization and the finiteness check.
    pub const REALS: usize = 12;

    #[inline]
    pub fn reals(&self) -> [f64; Outputs::REALS] {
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
    }

    pub fn from_reals(x: [f64; Outputs::REALS], overloaded: bool) -> Outputs {
        let [vertical_load, deflection, height, alpha, beta, theta3, theta4, spring_length, spring_force, stiffness, capacity, load_ratio] =
            x;
        Outputs {
            vertical_load,
            deflection,
            height,
            alpha,
            beta,
            theta3,
            theta4,
            spring_length,
            spring_force,
            stiffness,
            capacity,
            load_ratio,
            overloaded,
        }
    }

    #[inline]
    fn all_finite(&self) -> bool {
        self.reals().iter().all(|x| x.is_finite())
    }
}

#[derive(Clone, Debug)]
pub struct GearLoad {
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

/// A refusal's message, formatted out of line so that a check on the input path costs a
/// compare.
#[cold]
#[inline(never)]
fn refusal(message: std::fmt::Arguments) -> ModelError {
    message.to_string()
}

impl Default for GearLoad {
    fn default() -> Self {
        GearLoad::new()
    }
}

impl GearLoad {
    /// The instantiated defaults: the start values of the modelDescription.
    pub fn new() -> GearLoad {
        GearLoad {
            a: Var::A.start_real(),
            b: Var::B.start_real(),
            l0: Var::L0.start_real(),
            k_s: Var::KS.start_real(),
            g: Var::G.start_real(),
            force_law: Var::ForceLaw.start_integer(),
            warn_on_overload: Var::WarnOnOverload.start_boolean(),
            mass: Var::Mass.start_real(),
            load: Var::Load.start_real(),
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
    pub fn initialize(&mut self) -> Result<(), ModelError> {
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
    pub fn update(&mut self) -> Result<(), ModelError> {
        let Some(gear) = &self.gear else {
            return Err(
                "the gear is not built yet: parameters are checked in fmi2ExitInitializationMode"
                    .into(),
            );
        };
        if !self.dirty {
            return Ok(());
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
        Ok(())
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

/// Bit 0 of [`Model::conditions`]: `overloaded`.
const OVERLOADED: u32 = 1;
const FLAG_GEAR: u32 = 1;
const FLAG_DIRTY: u32 = 2;
const FLAG_WARN_ON_OVERLOAD: u32 = 4;

impl Model for GearLoad {
    type Var = Var;
    const CONDITIONS: &'static [Var] = &[Var::Overloaded];
    const STATE_VERSION: u16 = 1;

    fn new() -> GearLoad {
        GearLoad::new()
    }

    #[inline(always)]
    fn get_real(&self, var: Var) -> Option<f64> {
        GearLoad::get_real(self, var)
    }

    #[inline(always)]
    fn check_real(&self, var: Var, value: f64) -> Result<(), ModelError> {
        GearLoad::check_real(self, var, value)
    }

    #[inline(always)]
    fn set_real(&mut self, var: Var, value: f64) -> Result<(), ModelError> {
        GearLoad::set_real(self, var, value)
    }

    fn get_integer(&self, var: Var) -> Option<i32> {
        GearLoad::get_integer(self, var)
    }

    fn set_integer(&mut self, var: Var, value: i32) -> Result<(), ModelError> {
        GearLoad::set_integer(self, var, value)
    }

    fn get_boolean(&self, var: Var) -> Option<bool> {
        GearLoad::get_boolean(self, var)
    }

    fn set_boolean(&mut self, var: Var, value: bool) -> Result<(), ModelError> {
        GearLoad::set_boolean(self, var, value)
    }

    #[inline(always)]
    fn is_dirty(&self) -> bool {
        self.dirty
    }

    fn is_initialized(&self) -> bool {
        self.gear.is_some()
    }

    fn initialize(&mut self) -> Result<(), ModelError> {
        GearLoad::initialize(self)
    }

    #[inline(always)]
    fn update(&mut self) -> Result<(), ModelError> {
        GearLoad::update(self)
    }

    #[inline(always)]
    fn advance_inputs(&mut self, h: f64) -> Result<(), ModelError> {
        GearLoad::advance_inputs(self, h)
    }

    #[inline(always)]
    fn conditions(&self) -> u32 {
        u32::from(self.outputs.overloaded) * OVERLOADED
    }

    fn condition_message(&self, _index: usize, begins: bool) -> String {
        match self.overload_message() {
            Some(message) if begins => format!(
                "overload begins: {message}; the calls return fmi2OK (set warnOnOverload = true for fmi2Warning)"
            ),
            _ => format!(
                "overload ends: W = {:.6} N is back in the stable range ({:.6} N to the capacity {:.6} N)",
                self.outputs.vertical_load,
                self.gear.as_ref().map_or(f64::NAN, Gear::full_extension_load),
                self.outputs.capacity
            ),
        }
    }

    #[inline(always)]
    fn warning(&self) -> Option<String> {
        if self.warn_on_overload && self.outputs.overloaded {
            self.overload_message().map(|m| format!("overloaded: {m}"))
        } else {
            None
        }
    }

    /// z0 = capacity - W and z1 = W - W(full extension): both positive on the
    /// stable range, so a sign change is an overload event.
    fn event_indicators(&self, z: &mut [f64]) -> Result<(), ModelError> {
        let gear = self.gear.as_ref().ok_or("the gear is not built")?;
        let w = self.total_load();
        if let [z0, z1] = z {
            *z0 = gear.capacity() - w;
            *z1 = w - gear.full_extension_load();
        }
        Ok(())
    }

    /// Outputs (and the capacity) with respect to the inputs mass and load and the
    /// tunable k_s, at the current equilibrium (implicit function theorem on
    /// W(x) = load).
    fn directional_derivative(
        &mut self,
        unknowns: &[Var],
        knowns: &[Var],
        seed: &[f64],
        out: &mut [f64],
    ) -> Result<(), ModelError> {
        let (mut d_load, mut d_ks) = (0.0, 0.0);
        for (&var, &dv) in knowns.iter().zip(seed) {
            match var {
                Var::Mass => d_load += self.g * dv,
                Var::Load => d_load += dv,
                Var::KS => d_ks += dv,
                _ => {
                    return Err(format!(
                        "{} cannot be a known: derivatives are with respect to mass, load and k_s",
                        var.name()
                    ))
                }
            }
        }
        for (value, &var) in out.iter_mut().zip(unknowns) {
            let p = self.partials(var).ok_or_else(|| {
                format!("{} is not an output or calculated parameter", var.name())
            })?;
            let d = p.load * d_load + p.k_s * d_ks;
            if !d.is_finite() {
                return Err(format!(
                    "the derivative of {} is unbounded here (alpha = {:.6} rad): the gear is at full extension or at the snap-through peak",
                    var.name(),
                    self.outputs.alpha
                ));
            }
            *value = d;
        }
        Ok(())
    }

    fn set_input_derivative(&mut self, var: Var, order: i32, value: f64) -> Result<(), ModelError> {
        self.set_input_rate(var, order, value)
    }

    /// dy/dt by the chain rule through dW/dt of the input derivatives.
    fn output_derivative(&self, var: Var, order: i32) -> Result<f64, ModelError> {
        if order != 1 {
            return Err(format!(
                "order {order} for {}: maxOutputDerivativeOrder is 1",
                var.name()
            ));
        }
        let p = self
            .partials(var)
            .ok_or_else(|| format!("{} is not an output", var.name()))?;
        let d = p.load * self.load_rate_total();
        if !d.is_finite() {
            return Err(format!(
                "the time derivative of {} is unbounded here",
                var.name()
            ));
        }
        Ok(d)
    }

    /// Payload version 1: a, b, L0, k_s, g, mass, load, d(mass)/dt, d(load)/dt;
    /// forceLaw, flags; the warm start (cos^2, sin^2; NaN: none); the 12 Real
    /// outputs and `overloaded`.
    fn write_state(&self, out: &mut Vec<u8>) {
        for x in [
            self.a,
            self.b,
            self.l0,
            self.k_s,
            self.g,
            self.mass,
            self.load,
            self.mass_rate,
            self.load_rate,
        ] {
            out.put_f64(x);
        }
        let flags = [
            (self.gear.is_some(), FLAG_GEAR),
            (self.dirty, FLAG_DIRTY),
            (self.warn_on_overload, FLAG_WARN_ON_OVERLOAD),
        ]
        .into_iter()
        .filter_map(|(on, flag)| on.then_some(flag))
        .sum::<u32>();
        out.put_u32(self.force_law as u32);
        out.put_u32(flags);
        let (c2, s2) = self
            .last_warm
            .map_or((f64::NAN, f64::NAN), Warm::trig_squares);
        out.put_f64(c2);
        out.put_f64(s2);
        let o = &self.outputs;
        for x in o.reals() {
            out.put_f64(x);
        }
        out.put_u32(u32::from(o.overloaded));
    }

    fn read_state(r: &mut StateReader) -> Result<GearLoad, ModelError> {
        let mut m = GearLoad::new();
        let f: [f64; 9] = std::array::from_fn(|_| r.f64());
        [
            m.a,
            m.b,
            m.l0,
            m.k_s,
            m.g,
            m.mass,
            m.load,
            m.mass_rate,
            m.load_rate,
        ] = f;
        m.force_law = r.u32() as i32;
        let flags = r.u32();
        m.last_warm = Warm::from_trig_squares(r.f64(), r.f64());
        m.dirty = flags & FLAG_DIRTY != 0;
        m.warn_on_overload = flags & FLAG_WARN_ON_OVERLOAD != 0;
        let reals: [f64; Outputs::REALS] = std::array::from_fn(|_| r.f64());
        m.outputs = Outputs::from_reals(reals, r.u32() != 0);
        if flags & FLAG_GEAR != 0 {
            let params = m.params()?;
            m.gear = Some(
                Gear::new(params)
                    .map_err(|e| format!("the serialized parameters are invalid: {e}"))?,
            );
        }
        for (name, x) in [
            ("mass", m.mass),
            ("load", m.load),
            ("d(mass)/dt", m.mass_rate),
            ("d(load)/dt", m.load_rate),
        ] {
            if !x.is_finite() {
                return Err(format!("the serialized {name} = {x} is not finite"));
            }
        }
        Ok(m)
    }
}
