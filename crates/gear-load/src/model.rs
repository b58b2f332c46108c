//! The landing gear behind the variable table: parameter and input values,
//! the cached outputs, and the equilibrium update. Safe code, no FFI: the
//! layer (`fmi2`) turns its results into FMI statuses and log messages.

use crate::vars::{Var, Variability, Variable};
use fmi2::fmustate::{StateReader, StateWriter};
use fmi2::{Model, ModelError};
use landing_gear_model::{ForceLaw, Gear, Members, Params, Partial, Sensitivities, State, Warm};

/// The outputs of the last update: the equilibrium the core solved (the held
/// configuration in an overload) and what the FMU adds to it.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Outputs {
    pub state: State,
    /// W = mass g + load, N (in an overload not the state's load).
    pub vertical_load: f64,
    pub capacity: f64,
    /// W / capacity.
    pub load_ratio: f64,
    pub overloaded: bool,
}

impl Outputs {
    pub fn from_state(s: &State, vertical_load: f64, capacity: f64, overloaded: bool) -> Outputs {
        Outputs {
            state: *s,
            load_ratio: vertical_load / capacity,
            vertical_load,
            capacity,
            overloaded,
        }
    }

    #[inline]
    fn all_finite(&self) -> bool {
        outputs::values(self).iter().all(|x| x.is_finite())
    }
}

fmi2::output_map!(pub mod outputs for Outputs {
    VerticalLoad => vertical_load,
    Deflection => state.deflection,
    Height => state.height,
    Alpha => state.alpha,
    Beta => state.beta,
    Theta3 => state.theta3,
    Theta4 => state.theta4,
    SpringLength => state.spring_length,
    SpringForce => state.spring_force,
    Stiffness => state.stiffness,
    Capacity => capacity,
    LoadRatio => load_ratio,
});

fmi2::param_map!(pub mod params for GearLoad {
    A => p.a,
    B => p.b,
    L0 => p.l0,
    KS => p.k_s,
    G => g,
    Mass => mass,
    Load => load,
});

fmi2::field_map!(pub mod booleans: bool, for GearLoad {
    Overloaded => outputs.overloaded,
    WarnOnOverload => warn_on_overload,
});

/// The member loads, in the order of `MemberLoads::to_array`: the outputs computed from
/// the free bodies of the links when they are read, not in the step.
pub const MEMBERS: [Var; 8] = [
    Var::AxialForceBC,
    Var::AxialForceAD,
    Var::PinForceA,
    Var::PinForceB,
    Var::PinForceC,
    Var::PinForceD,
    Var::BendingMomentDE,
    Var::BendingMomentBF,
];

/// Which member load a variable is (its index in [`MEMBERS`]).
pub fn member_index(var: Var) -> Option<usize> {
    MEMBERS.iter().position(|&m| m == var)
}

// The partials of the outputs the core's sensitivities hold.
fmi2::field_map!(mod sensitivities: Partial, for Sensitivities {
    Deflection => deflection,
    Height => height,
    Alpha => alpha,
    Beta => beta,
    Theta3 => theta3,
    Theta4 => theta4,
    SpringLength => spring_length,
    SpringForce => spring_force,
    Stiffness => stiffness,
    Capacity => capacity,
});

#[derive(Clone, Debug, Default)]
pub struct GearLoad {
    /// a, b, L0 (m), k_s (N/m) and the load law, as set (checked together at
    /// fmi2ExitInitializationMode).
    pub p: Params,
    pub g: f64,
    /// fmi2Warning from the calls that compute an overloaded configuration.
    pub warn_on_overload: bool,
    pub mass: f64,
    pub load: f64,
    pub(crate) gear: Option<Gear>,
    pub(crate) outputs: Outputs,
    /// Last equilibrium: the warm start of the next solve.
    pub(crate) last_warm: Option<Warm>,
    /// The warm start the outputs were solved from: with the inputs, it gives them
    /// again to the bit (an FMU state holds it instead of the outputs).
    pub(crate) solved_from: Option<Warm>,
    /// Inputs or k_s changed since the outputs were computed.
    pub(crate) dirty: bool,
    /// Load-law evaluations of the last update (for benchmarks).
    pub last_evaluations: u32,
}

impl GearLoad {
    fn total_load(&self) -> f64 {
        self.mass * self.g + self.load
    }

    /// Out of line: rescaling copies the gear, which the input path must not pay for.
    #[inline(never)]
    fn set_spring_constant(&mut self, k_s: f64) -> Result<(), ModelError> {
        if let Some(gear) = &self.gear {
            self.gear = Some(gear.with_spring_constant(k_s).map_err(|e| e.to_string())?);
        }
        self.p.k_s = k_s;
        Ok(())
    }

    /// The links of the gear as set.
    fn members(&self) -> Members {
        Members::new(self.p.a, self.p.b)
    }

    /// Member load `i` (of [`member_index`]) at the current equilibrium, under the spring's
    /// tension (in an overload, of the held configuration); 0 before the gear is built, not
    /// finite where it overflows.
    #[inline(always)]
    fn member_load(&self, i: usize) -> f64 {
        if self.gear.is_none() {
            return 0.0;
        }
        // No cache: a static load case reads them now and then (the stroke-driven gear, read
        // at every step of a landing campaign, keeps one).
        let o = &self.outputs;
        self.members()
            .at(o.state.alpha, o.state.spring_force)
            .to_array()[i]
    }

    /// Why member load `var` cannot be read: it overflows (k_s near the largest float).
    #[cold]
    #[inline(never)]
    fn member_overflow(&self, var: Var) -> ModelError {
        format!(
            "{} is not finite at W = {} N (springForce = {} N, alpha = {} rad): the member loads overflow",
            var.name(),
            self.outputs.vertical_load,
            self.outputs.state.spring_force,
            self.outputs.state.alpha
        )
    }

    /// d(member load i)/dW and /dk_s, through the spring force and alpha.
    fn member_partial(&self, i: usize, s: &Sensitivities) -> Partial {
        let o = &self.outputs;
        let (per_t, per_alpha) = self.members().partials(o.state.alpha, o.state.spring_force);
        let (t, a) = (per_t.to_array()[i], per_alpha.to_array()[i]);
        // A zero rate of alpha adds nothing, even where alpha's is unbounded elsewhere.
        let chain = |dt: f64, da: f64| t * dt + if da == 0.0 { 0.0 } else { a * da };
        Partial {
            load: chain(s.spring_force.load, s.alpha.load),
            k_s: chain(s.spring_force.k_s, s.alpha.k_s),
        }
    }

    /// What is wrong while the load is outside the stable range.
    fn overload_message(&self) -> Option<String> {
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

    /// d(output)/dW and d(output)/dk_s at the current equilibrium, for a
    /// Real output or the capacity; `None` for any other variable.
    fn partials(&self, var: Var) -> Option<Partial> {
        let gear = self.gear.as_ref()?;
        let state = gear.state_at(self.outputs.state.alpha);
        let s = gear.sensitivities(&state, self.outputs.overloaded);
        if let Some(p) = sensitivities::get(&s, var) {
            return Some(p);
        }
        Some(match var {
            Var::VerticalLoad => Partial {
                load: 1.0,
                k_s: 0.0,
            },
            // W / C(k_s): C is proportional to k_s.
            Var::LoadRatio => {
                let (w, c) = (self.outputs.vertical_load, self.outputs.capacity);
                Partial {
                    load: 1.0 / c,
                    k_s: -w / (c * c) * s.capacity.k_s,
                }
            }
            _ => self.member_partial(member_index(var)?, &s),
        })
    }
}

#[cold]
fn no_real_value(var: Var) -> ModelError {
    format!("{} has no Real value", var.name())
}

/// Flags of the hidden state.
const FLAG_GEAR: u32 = 1;
const FLAG_DIRTY: u32 = 2;

impl Model for GearLoad {
    type Var = Var;
    const CONDITIONS: &'static [Var] = &[Var::Overloaded];
    const STATE_VERSION: u16 = 3;

    /// Zeros: the layer sets the start values (`Model::instantiated`).
    fn new() -> GearLoad {
        GearLoad::default()
    }

    /// Outputs are the cached results of the last update; the member loads come from
    /// `computed_real`.
    #[inline(always)]
    fn get_real(&self, var: Var) -> Option<f64> {
        // The outputs first: they are what a step reads.
        outputs::get(&self.outputs, var).or_else(|| params::get(self, var))
    }

    /// The member loads, computed when read from the cached configuration; an error naming
    /// the load and its spring force where one overflows (k_s near the largest float).
    fn computed_real(&self, var: Var) -> Result<f64, ModelError> {
        let Some(i) = member_index(var) else {
            return Err(no_real_value(var));
        };
        let value = self.member_load(i);
        if value.is_finite() {
            Ok(value)
        } else {
            Err(self.member_overflow(var))
        }
    }

    /// A new k_s rescales the gear at once (it is tunable); the geometry waits
    /// for `initialize`. The layer passes only parameters and inputs, within their
    /// declared bounds (mass, g >= 0, k_s > 0).
    #[inline(always)]
    fn set_real(&mut self, var: Var, value: f64) -> Result<(), ModelError> {
        if var == Var::KS {
            self.set_spring_constant(value)?;
        } else if params::set(self, var, value) {
            if var.info().variability == Variability::Fixed {
                self.gear = None;
            }
        } else {
            return Err(format!("{} cannot be set", var.name()));
        }
        self.dirty = true;
        Ok(())
    }

    fn get_integer(&self, var: Var) -> Option<i32> {
        (var == Var::ForceLaw).then_some(self.p.law.code())
    }

    /// forceLaw is the one Integer.
    fn set_integer(&mut self, _var: Var, value: i32) -> Result<(), ModelError> {
        (self.p.law, self.gear, self.dirty) = (ForceLaw::parse(value)?, None, true);
        Ok(())
    }

    fn get_boolean(&self, var: Var) -> Option<bool> {
        booleans::get(self, var)
    }

    /// warnOnOverload is the one settable Boolean (the layer passes only parameters).
    fn set_boolean(&mut self, var: Var, value: bool) -> Result<(), ModelError> {
        booleans::set(self, var, value);
        Ok(())
    }

    #[inline(always)]
    fn is_dirty(&self) -> bool {
        self.dirty
    }

    fn is_initialized(&self) -> bool {
        self.gear.is_some()
    }

    /// Builds the gear from the parameters (fixed from here on) and computes
    /// the outputs for the current inputs.
    fn initialize(&mut self) -> Result<(), ModelError> {
        let gear = Gear::new(self.p).map_err(|e| e.to_string())?;
        self.gear = Some(gear);
        self.last_warm = None;
        self.dirty = true;
        self.update()
    }

    /// Outputs for the current inputs, if they changed; warm-started from the
    /// last equilibrium. On error the outputs keep their last valid values.
    #[inline(always)]
    fn update(&mut self) -> Result<(), ModelError> {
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
        let from = self.last_warm;
        let solution = gear
            .solve_from(w, from)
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
        (self.last_warm, self.solved_from) = (Some(solution.warm), from);
        self.dirty = false;
        Ok(())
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
            // Without a k_s seed, an unbounded d/dk_s adds nothing.
            let mut d = p.load * d_load;
            if d_ks != 0.0 {
                d += p.k_s * d_ks;
            }
            if !d.is_finite() {
                return Err(format!(
                    "the derivative of {} is unbounded here (alpha = {:.6} rad): the gear is at full extension or at the snap-through peak",
                    var.name(),
                    self.outputs.state.alpha
                ));
            }
            *value = d;
        }
        Ok(())
    }

    /// Version 3: flags; the warm start (cos^2, sin^2; NaN: none) the outputs were
    /// solved from, or while they are stale the next solve's. The outputs are solved
    /// again at restore: the same inputs from the same warm start give the same bits.
    fn write_hidden(&self, out: &mut Vec<u8>) {
        let warm = if self.dirty {
            self.last_warm
        } else {
            self.solved_from
        };
        let (c2, s2) = warm.map_or((f64::NAN, f64::NAN), Warm::trig_squares);
        let flags = u32::from(self.gear.is_some()) * FLAG_GEAR + u32::from(self.dirty) * FLAG_DIRTY;
        out.put_u32(flags);
        out.put_f64(c2);
        out.put_f64(s2);
    }

    /// Checked as the API checks: the parameters build a gear, and outputs that
    /// were up to date are the equilibrium again.
    fn read_hidden(&mut self, r: &mut StateReader) -> Result<(), ModelError> {
        let (flags, c2, s2) = (r.u32(), r.f64(), r.f64());
        if flags & !(FLAG_GEAR | FLAG_DIRTY) != 0 {
            return Err(format!("unknown flags {flags:#x}"));
        }
        let warm = Warm::from_trig_squares(c2, s2);
        if warm.is_none() && !(c2.is_nan() && s2.is_nan()) {
            return Err(format!(
                "the warm start cos^2 = {c2}, sin^2 = {s2} is not one"
            ));
        }
        self.last_warm = warm;
        if flags & FLAG_GEAR != 0 {
            let gear = Gear::new(self.p).map_err(|e| format!("the parameters are invalid: {e}"))?;
            (self.gear, self.dirty) = (Some(gear), true);
            if flags & FLAG_DIRTY == 0 {
                self.update()?;
            }
        }
        self.dirty = flags & FLAG_DIRTY != 0;
        Ok(())
    }
}
