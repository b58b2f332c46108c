//! The stroke-driven gear behind the variable table: parameter and input
//! values, the cached outputs, and the update (one closed-form evaluation of
//! `StrokeGear`, no iteration). Safe code, no FFI: the layer (`fmi2`) turns its
//! results into FMI statuses and log messages.

use crate::vars::{Var, Variability, Variable};
use fmi2::fmustate::{StateReader, StateWriter};
use fmi2::model::num;
use fmi2::{Model, ModelError};
use landing_gear_model::{
    DamperLaw, ForceLaw, MemberCache, StrokeGear, StrokeOutputs, StrokeParams, StrokePartial,
    StrokePartials,
};

fmi2::output_map!(pub mod outputs for StrokeOutputs {
    Force => force,
    Stiffness => stiffness,
    Damping => damping,
    Alpha => alpha,
    Beta => beta,
    Theta3 => theta3,
    Theta4 => theta4,
    Height => height,
    SpringLength => spring_length,
    SpringForce => spring_force,
    DamperForce => damper_force,
});

fmi2::param_map!(pub mod params for GearStroke {
    A => p.a,
    B => p.b,
    L0 => p.l0,
    KS => p.k_s,
    CD => p.c_d,
    CQ => p.c_q,
    ReboundFactor => p.rebound_factor,
    KStop => p.k_stop,
    Stroke => stroke,
    StrokeRate => stroke_rate,
});

fmi2::field_map!(pub mod booleans: bool, for GearStroke {
    Contact => outputs.contact,
    SnapThrough => outputs.snap_through,
    Bottomed => outputs.bottomed,
    StrutOnly => strut_only,
});

// The partials of the outputs and calculated parameters.
fmi2::field_map!(mod partials: StrokePartial, for StrokePartials {
    Force => force,
    Stiffness => stiffness,
    Damping => damping,
    Alpha => alpha,
    Beta => beta,
    Theta3 => theta3,
    Theta4 => theta4,
    Height => height,
    SpringLength => spring_length,
    SpringForce => spring_force,
    DamperForce => damper_force,
    Capacity => capacity,
    StrokeAtCapacity => stroke_at_capacity,
    Travel => travel,
});

/// The member loads, in the order of `MemberLoads::to_array`: the outputs computed from
/// the free bodies of the links when they are read, not in the step.
const MEMBERS: [Var; 8] = [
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
fn member_index(var: Var) -> Option<usize> {
    MEMBERS.iter().position(|&m| m == var)
}

/// Every value finite, in one compare: `0 x` is 0 for a finite x and NaN for
/// an infinite or NaN one, and a sum of zeros cannot overflow.
#[inline(always)]
fn all_finite(values: &[f64]) -> bool {
    values.iter().fold(0.0, |sum, &x| sum + 0.0 * x) == 0.0
}

/// The outputs that can overflow for finite inputs and valid parameters: the
/// forces and their derivatives, products of k_s, c_d, k_stop with the stroke
/// and its rate. The angles, the height and the spring length are bounded by
/// the geometry, which `StrokeGear::new` checked.
#[inline(always)]
fn forces_finite(o: &StrokeOutputs) -> bool {
    all_finite(&[
        o.force,
        o.stiffness,
        o.damping,
        o.spring_force,
        o.damper_force,
    ])
}

/// Bits of [`Model::conditions`], in the order of `GearStroke::CONDITIONS`.
const CONTACT: u32 = 1;
const SNAP_THROUGH: u32 = 2;
const BOTTOMED: u32 = 4;

/// Half-width of the band around each limit (stroke 0, strokeAtCapacity, travel) in which a
/// Model Exchange flag keeps the value of the last event, m. A root finder lands on the zero of
/// an indicator that is linear in time (a stroke ramp) to the bit; with the flag the plain sign
/// of `stroke - limit`, an event there would change nothing and no sign change would follow. So
/// in Model Exchange a flag turns on a picometre past its limit and off a picometre before it,
/// exactly where its indicator is zero, and the indicator then moves away from zero.
pub const FLAG_HYSTERESIS: f64 = 1e-12;

/// The band of the lift-off indicator W, as a fraction of the capacity (N per N).
pub const FORCE_HYSTERESIS: f64 = 1e-12;

/// Event indicators: stroke, stroke - strokeAtCapacity, stroke - travel, W.
pub const INDICATORS: usize = 4;

/// The flag each indicator belongs to: contact needs both stroke > 0 and W > 0.
const INDICATOR_FLAG: [u32; INDICATORS] = [CONTACT, SNAP_THROUGH, BOTTOMED, CONTACT];

/// The Model Exchange indicators while the flags are `latched`: each plain indicator moved by
/// its band (`FLAG_HYSTERESIS` m for the strokes, `force_band` N for W), so that it crosses
/// zero where its flag flips.
fn with_hysteresis(plain: [f64; INDICATORS], latched: u32, force_band: f64) -> [f64; INDICATORS] {
    std::array::from_fn(|i| {
        let band = if i == 3 { force_band } else { FLAG_HYSTERESIS };
        if latched & INDICATOR_FLAG[i] != 0 {
            plain[i] + band
        } else {
            plain[i] - band
        }
    })
}

/// Flags of the FMU-state payload.
const FLAG_GEAR: u32 = 1;
const FLAG_DIRTY: u32 = 2;

/// The knowns of directional derivatives, in the order of [`StrokePartial`]'s fields.
const KNOWNS: [Var; 6] = [
    Var::Stroke,
    Var::StrokeRate,
    Var::KS,
    Var::CD,
    Var::CQ,
    Var::ReboundFactor,
];

/// `p . seeds` (in the order of `KNOWNS`), or the known whose partial is unbounded. A
/// zero seed adds nothing, even to an unbounded partial: d(alpha)/d(k_s) is 0 at the
/// end of travel, where d(alpha)/d(stroke) is not finite.
fn along(p: &StrokePartial, seeds: &[f64; 6]) -> Result<f64, Option<usize>> {
    let mut d = 0.0;
    for (i, (partial, &seed)) in [
        p.stroke,
        p.stroke_rate,
        p.k_s,
        p.c_d,
        p.c_q,
        p.rebound_factor,
    ]
    .into_iter()
    .zip(seeds)
    .enumerate()
    {
        if seed == 0.0 {
            continue;
        }
        if !partial.is_finite() {
            return Err(Some(i));
        }
        d += partial * seed;
    }
    if d.is_finite() {
        Ok(d)
    } else {
        Err(None)
    }
}

/// Before the first update the outputs are zeros, nothing set: readable (in the
/// Error state after a failed initialization) and finite.
#[derive(Clone, Debug, Default)]
pub struct GearStroke {
    /// a, b, L0 (m), k_s (N/m), c_d (N.s/m), k_stop (N/m), the load law and the damper
    /// (law, c_q in N.s2/m2, rebound factor), as set (checked together at
    /// fmi2ExitInitializationMode).
    pub p: StrokeParams,
    /// The strut between the airframe and a wheel of its own (two-sided force).
    pub strut_only: bool,
    /// Inputs: m (compression positive) and m/s.
    pub stroke: f64,
    pub stroke_rate: f64,
    pub(crate) gear: Option<StrokeGear>,
    pub(crate) outputs: StrokeOutputs,
    /// Inputs or tunable parameters changed since the outputs were computed.
    pub(crate) dirty: bool,
    /// The member loads last read (not state: keyed by what they came from).
    pub(crate) member_cache: MemberCache,
}

impl GearStroke {
    /// Out of line: retuning copies the gear, which the input path must not pay for.
    #[inline(never)]
    fn tune_spring(&mut self, k_s: f64) -> Result<(), ModelError> {
        if let Some(gear) = &self.gear {
            self.gear = Some(gear.with_spring_constant(k_s).map_err(|e| e.to_string())?);
        }
        self.p.k_s = k_s;
        Ok(())
    }

    #[inline(never)]
    fn tune_damper(&mut self, c_d: f64) -> Result<(), ModelError> {
        if let Some(gear) = &self.gear {
            self.gear = Some(gear.with_damping(c_d).map_err(|e| e.to_string())?);
        }
        self.p.c_d = c_d;
        Ok(())
    }

    #[inline(never)]
    fn tune_orifice(&mut self, c_q: f64) -> Result<(), ModelError> {
        if let Some(gear) = &self.gear {
            self.gear = Some(
                gear.with_orifice_coefficient(c_q)
                    .map_err(|e| e.to_string())?,
            );
        }
        self.p.c_q = c_q;
        Ok(())
    }

    #[inline(never)]
    fn tune_rebound(&mut self, factor: f64) -> Result<(), ModelError> {
        if let Some(gear) = &self.gear {
            self.gear = Some(
                gear.with_rebound_factor(factor)
                    .map_err(|e| e.to_string())?,
            );
        }
        self.p.rebound_factor = factor;
        Ok(())
    }

    #[cold]
    #[inline(never)]
    fn overflow(&self, o: &StrokeOutputs) -> ModelError {
        let bad: Vec<&str> = outputs::VARS
            .iter()
            .zip(outputs::values(o))
            .filter(|(_, x)| !x.is_finite())
            .map(|(var, _)| var.name())
            .collect();
        format!(
            "at stroke = {} m and strokeRate = {} m/s the outputs {} overflow (k_s = {} N/m, {}, reboundFactor = {}, k_stop = {} N/m); outputs unchanged",
            num(self.stroke),
            num(self.stroke_rate),
            bad.join(", "),
            num(self.p.k_s),
            match self.p.damper_law {
                DamperLaw::Linear => format!("c_d = {} N.s/m", num(self.p.c_d)),
                DamperLaw::Orifice => format!("orifice c_q = {} N.s2/m2", num(self.p.c_q)),
            },
            num(self.p.rebound_factor),
            num(self.p.k_stop)
        )
    }

    /// Member load `i` (of [`member_index`]) at the current outputs, 0 before the gear is
    /// built; not finite where it overflows.
    #[inline(always)]
    fn member_load(&self, i: usize) -> f64 {
        let Some(gear) = &self.gear else {
            return 0.0;
        };
        let tension = gear.member_tension(self.stroke, &self.outputs);
        self.member_cache
            .load(gear.members(), self.outputs.alpha, tension, i)
    }

    /// Why member load `var` cannot be read: it overflows (a huge damper force).
    #[cold]
    #[inline(never)]
    fn member_overflow(&self, var: Var) -> ModelError {
        let o = &self.outputs;
        format!(
            "{} is not finite at stroke = {} m and strokeRate = {} m/s (springForce = {} N, damperForce = {} N): the member loads overflow",
            var.name(),
            num(self.stroke),
            num(self.stroke_rate),
            num(o.spring_force),
            num(o.damper_force)
        )
    }

    /// The Model Exchange event indicators while the flags are `latched`.
    fn indicators(&self, gear: &StrokeGear, latched: u32) -> [f64; INDICATORS] {
        let [x, peak, end] = gear.indicators(self.stroke).to_array();
        let w = gear.linkage_force(self.stroke, self.stroke_rate);
        with_hysteresis(
            [x, peak, end, w],
            latched,
            FORCE_HYSTERESIS * gear.capacity(),
        )
    }

    /// Partial derivatives at the current inputs (not on the step path).
    pub fn partials(&self) -> Result<StrokePartials, ModelError> {
        let gear = self.gear.as_ref().ok_or_else(not_built)?;
        Ok(gear.partials(self.stroke, self.stroke_rate))
    }

    /// The derivative of `var` along `seeds`, with a message a modeller reads
    /// where it is unbounded.
    fn derivative(
        &self,
        p: &StrokePartials,
        members: Option<&[StrokePartial; 8]>,
        var: Var,
        seeds: &[f64; 6],
    ) -> Result<f64, ModelError> {
        let member = member_index(var).and_then(|i| members.map(|m| m[i]));
        let partial = member
            .or_else(|| partials::get(p, var))
            .ok_or_else(|| format!("{} is not an output or calculated parameter", var.name()))?;
        along(&partial, seeds).map_err(|unbounded| match unbounded {
            Some(i) => {
                let at = self.gear.as_ref().map_or(String::new(), |gear| {
                    format!(
                        " at stroke = {} m (travel = {} m, alpha = {:.6} deg)",
                        num(self.stroke),
                        num(gear.travel()),
                        self.outputs.alpha.to_degrees()
                    )
                });
                format!(
                    "d {} / d {} is unbounded{at}: an angle moves infinitely fast where the links lie flat at the end of travel (exact law with b != 1.5 a) or stand at alpha = 90 deg",
                    var.name(),
                    KNOWNS[i].name()
                )
            }
            None => format!(
                "the derivative of {} overflows for these seeds",
                var.name()
            ),
        })
    }
}

#[cold]
fn no_real_value(var: Var) -> ModelError {
    format!("{} has no Real value", var.name())
}

#[cold]
fn not_built() -> ModelError {
    "the gear is not built yet: parameters are checked in fmi2ExitInitializationMode".into()
}

impl Model for GearStroke {
    type Var = Var;
    /// Lift-off, snap-through and bottoming are physics, not failures: flags,
    /// with one message where each begins and one where it ends.
    const CONDITIONS: &'static [Var] = &[Var::Contact, Var::SnapThrough, Var::Bottomed];
    /// A touchdown is an ordinary event (fmi2OK); a snap-through or a bottoming
    /// is a limit the user must see, logged with a warning's severity.
    const ALERTS: u32 = SNAP_THROUGH | BOTTOMED;
    const STATE_VERSION: u16 = 3;

    /// Zeros: the layer sets the start values (`Model::instantiated`).
    fn new() -> GearStroke {
        GearStroke::default()
    }

    /// The value of a Real variable. Outputs are the cached results of the
    /// last update; the calculated parameters are 0 until the gear is built.
    #[inline(always)]
    fn get_real(&self, var: Var) -> Option<f64> {
        // The outputs first: they are what a step reads.
        if let Some(x) = outputs::get(&self.outputs, var).or_else(|| params::get(self, var)) {
            return Some(x);
        }
        let gear = self.gear.as_ref();
        Some(match var {
            Var::Capacity => gear.map_or(0.0, StrokeGear::capacity),
            Var::StrokeAtCapacity => gear.map_or(0.0, StrokeGear::stroke_at_capacity),
            Var::Travel => gear.map_or(0.0, StrokeGear::travel),
            // The member loads: `computed_real`.
            _ => return None,
        })
    }

    /// The member loads, computed when read from the cached configuration; an error naming
    /// the load and the forces it came from where one overflows (a huge damper force).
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

    /// Stores a Real value, which the layer has checked against its declared bounds
    /// (k_s, k_stop > 0; c_d, c_q >= 0; reboundFactor in [0, 100]). A new k_s or c_d
    /// retunes the gear at once (they are tunable); the geometry waits for `initialize`:
    /// the lengths are checked together there, where their relations are known.
    #[inline(always)]
    fn set_real(&mut self, var: Var, value: f64) -> Result<(), ModelError> {
        match var {
            Var::KS => self.tune_spring(value)?,
            Var::CD => self.tune_damper(value)?,
            Var::CQ => self.tune_orifice(value)?,
            Var::ReboundFactor => self.tune_rebound(value)?,
            _ if params::set(self, var, value) => {
                // The geometry and the stop are fixed: settable before initialization only.
                if var.info().variability == Variability::Fixed {
                    self.gear = None;
                }
            }
            _ => return Err(format!("{} cannot be set", var.name())),
        }
        self.dirty = true;
        Ok(())
    }

    fn get_integer(&self, var: Var) -> Option<i32> {
        match var {
            Var::ForceLaw => Some(self.p.law.code()),
            Var::DamperLaw => Some(self.p.damper_law.code()),
            _ => None,
        }
    }

    /// forceLaw and damperLaw, the Integers (Enumerations): fixed, so the gear waits for
    /// `initialize`.
    fn set_integer(&mut self, var: Var, value: i32) -> Result<(), ModelError> {
        match var {
            Var::ForceLaw => self.p.law = ForceLaw::parse(value)?,
            Var::DamperLaw => self.p.damper_law = DamperLaw::parse(value)?,
            _ => return Err(format!("{} cannot be set", var.name())),
        }
        (self.gear, self.dirty) = (None, true);
        Ok(())
    }

    fn get_boolean(&self, var: Var) -> Option<bool> {
        booleans::get(self, var)
    }

    /// strutOnly is the only Boolean parameter (the layer passes only parameters); fixed,
    /// so the gear waits for `initialize`.
    fn set_boolean(&mut self, var: Var, value: bool) -> Result<(), ModelError> {
        booleans::set(self, var, value);
        (self.gear, self.dirty) = (None, true);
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
        let gear = StrokeGear::new(self.p).map_err(|e| e.to_string())?;
        self.gear = Some(gear.with_strut_only(self.strut_only));
        self.dirty = true;
        self.update()
    }

    /// Outputs for the current inputs, if they changed: one closed-form
    /// evaluation. On error the outputs keep their last valid values.
    #[inline(always)]
    fn update(&mut self) -> Result<(), ModelError> {
        let Some(gear) = &self.gear else {
            return Err(not_built());
        };
        if !self.dirty {
            return Ok(());
        }
        let outputs = gear.evaluate(self.stroke, self.stroke_rate);
        if !forces_finite(&outputs) {
            return Err(self.overflow(&outputs));
        }
        self.outputs = outputs;
        self.dirty = false;
        Ok(())
    }

    fn condition_message(&self, index: usize, begins: bool) -> String {
        let x = num(self.stroke);
        let Some(gear) = &self.gear else {
            return format!("stroke = {x} m");
        };
        let (peak, travel, capacity) = (gear.stroke_at_capacity(), gear.travel(), gear.capacity());
        match (index, begins) {
            (0, true) => format!("contact begins: the wheel touches the ground (stroke = {x} m)"),
            (0, false) => {
                format!("contact ends: the wheel is off the ground (stroke = {x} m); force = 0")
            }
            (1, true) => format!(
                "snap-through begins: stroke = {x} m is past the peak at strokeAtCapacity = {peak:.6} m (capacity {capacity:.6} N): the force falls as the stroke grows"
            ),
            (1, false) => format!(
                "snap-through ends: stroke = {x} m is back before the peak at strokeAtCapacity = {peak:.6} m"
            ),
            (2, true) => format!(
                "bottomed begins: stroke = {x} m is beyond the end of travel at {travel:.6} m: the links lie flat and the stop (k_stop = {} N/m) carries the rest",
                num(self.p.k_stop)
            ),
            _ => format!("bottomed ends: stroke = {x} m is back within the travel of {travel:.6} m"),
        }
    }

    /// z0 = stroke (contact), z1 = stroke - strokeAtCapacity (snapThrough; the
    /// constant -1 without a peak), z2 = stroke - travel (bottomed), each moved by
    /// [`FLAG_HYSTERESIS`] toward the side its flag would flip to: positive while the
    /// flag is set, negative while not, zero where it flips; z3 = W, the linkage's force
    /// (lift-off where a damper pulls on rebound), moved by [`FORCE_HYSTERESIS`] of the
    /// capacity with the contact flag. Contact is set while z0 and z3 both are.
    fn event_indicators(&self, z: &mut [f64]) -> Result<(), ModelError> {
        self.latched_event_indicators(z, self.conditions())
    }

    fn latched_event_indicators(&self, z: &mut [f64], latched: u32) -> Result<(), ModelError> {
        let gear = self.gear.as_ref().ok_or_else(not_built)?;
        z.copy_from_slice(&self.indicators(gear, latched));
        Ok(())
    }

    /// A flag turns on where its indicator reaches zero from below and off where it
    /// reaches zero from above: the boundary belongs to the side it flips to.
    fn event_conditions(&self, latched: u32) -> u32 {
        let Some(gear) = &self.gear else {
            return self.conditions();
        };
        let z = self.indicators(gear, latched);
        let on = |i: usize| {
            if latched & INDICATOR_FLAG[i] != 0 {
                z[i] > 0.0
            } else {
                z[i] >= 0.0
            }
        };
        // The strut's contact (force != 0) holds on both sides of stroke = 0: the plain value.
        let contact = if self.strut_only {
            self.outputs.contact
        } else {
            on(0) && on(3)
        };
        (u32::from(contact) * CONTACT)
            | (u32::from(on(1)) * SNAP_THROUGH)
            | (u32::from(on(2)) * BOTTOMED)
    }

    /// Outputs and calculated parameters with respect to the inputs stroke and
    /// strokeRate and the tunable k_s, c_d, c_q and reboundFactor, analytic, at the
    /// current inputs.
    fn directional_derivative(
        &mut self,
        unknowns: &[Var],
        knowns: &[Var],
        seed: &[f64],
        out: &mut [f64],
    ) -> Result<(), ModelError> {
        let mut seeds = [0.0; 6];
        for (&var, &dv) in knowns.iter().zip(seed) {
            let Some(i) = KNOWNS.iter().position(|&k| k == var) else {
                return Err(format!(
                    "{} cannot be a known: derivatives are with respect to stroke, strokeRate, k_s, c_d, c_q and reboundFactor",
                    var.name()
                ));
            };
            seeds[i] += dv;
        }
        let p = self.partials()?;
        let members = match &self.gear {
            Some(gear) if unknowns.iter().any(|&v| member_index(v).is_some()) => {
                Some(gear.member_partials(self.stroke, self.stroke_rate))
            }
            _ => None,
        };
        for (value, &var) in out.iter_mut().zip(unknowns) {
            *value = self.derivative(&p, members.as_ref(), var, &seeds)?;
        }
        Ok(())
    }

    /// Version 3: the flags. The outputs are the gear's at the restored inputs,
    /// computed again rather than stored: a closed form, so the same to the bit.
    fn write_hidden(&self, out: &mut Vec<u8>) {
        let flags = u32::from(self.gear.is_some()) * FLAG_GEAR + u32::from(self.dirty) * FLAG_DIRTY;
        out.put_u32(flags);
    }

    fn read_hidden(&mut self, r: &mut StateReader) -> Result<(), ModelError> {
        let flags = r.u32();
        if flags & !(FLAG_GEAR | FLAG_DIRTY) != 0 {
            return Err(format!("unknown flags {flags:#x}"));
        }
        if flags & FLAG_GEAR != 0 {
            let gear = StrokeGear::new(self.p)
                .map_err(|e| format!("the serialized parameters are invalid: {e}"))?;
            (self.gear, self.dirty) = (Some(gear.with_strut_only(self.strut_only)), true);
            // Up to date when it was taken: then the update succeeded at these inputs.
            let updated = self.update();
            if flags & FLAG_DIRTY == 0 {
                updated?;
            }
        }
        self.dirty = flags & FLAG_DIRTY != 0;
        Ok(())
    }
}
