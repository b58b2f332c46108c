//! The stroke-driven gear behind the variable table: parameter and input
//! values, the cached outputs, and the update (one closed-form evaluation of
//! `StrokeGear`, no iteration). Safe code, no FFI: the layer (`fmi2`) turns its
//! results into FMI statuses and log messages.

use crate::vars::{Var, Variable};
use fmi2::fmustate::{StateReader, StateWriter};
use fmi2::{Model, ModelError};
use landing_gear_model::{
    ForceLaw, StrokeGear, StrokeOutputs, StrokeParams, StrokePartial, StrokePartials,
};

/// The outputs before the first update: zeros, nothing set. Readable (in the
/// Error state after a failed initialization) and finite.
const UNSET: StrokeOutputs = StrokeOutputs {
    force: 0.0,
    stiffness: 0.0,
    damping: 0.0,
    alpha: 0.0,
    beta: 0.0,
    theta3: 0.0,
    theta4: 0.0,
    height: 0.0,
    spring_length: 0.0,
    spring_force: 0.0,
    damper_force: 0.0,
    contact: false,
    snap_through: false,
    bottomed: false,
};

/// The Real outputs, in one order for serialization and the finiteness check.
const REALS: usize = 11;

#[inline(always)]
fn reals(o: &StrokeOutputs) -> [f64; REALS] {
    [
        o.force,
        o.stiffness,
        o.damping,
        o.alpha,
        o.beta,
        o.theta3,
        o.theta4,
        o.height,
        o.spring_length,
        o.spring_force,
        o.damper_force,
    ]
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

/// The Model Exchange indicators while the flags are `latched`: each plain indicator moved by
/// the hysteresis, so that it crosses zero where its flag flips.
fn with_hysteresis(plain: [f64; 3], latched: u32) -> [f64; 3] {
    std::array::from_fn(|i| {
        if latched & (1 << i) != 0 {
            plain[i] + FLAG_HYSTERESIS
        } else {
            plain[i] - FLAG_HYSTERESIS
        }
    })
}

/// Flags of the FMU-state payload.
const FLAG_GEAR: u32 = 1;
const FLAG_DIRTY: u32 = 2;

/// The knowns of directional derivatives and their seeds, in the order of
/// [`StrokePartial`]'s fields.
#[derive(Clone, Copy, Debug, Default)]
struct Seeds {
    stroke: f64,
    stroke_rate: f64,
    k_s: f64,
    c_d: f64,
}

const KNOWNS: [&str; 4] = ["stroke", "strokeRate", "k_s", "c_d"];

impl Seeds {
    /// `p . seeds`, or the known whose partial is unbounded. A zero seed adds
    /// nothing, even to an unbounded partial: d(alpha)/d(k_s) is 0 at the end of
    /// travel, where d(alpha)/d(stroke) is not finite.
    fn apply(&self, p: &StrokePartial) -> Result<f64, Option<usize>> {
        let terms = [
            (p.stroke, self.stroke),
            (p.stroke_rate, self.stroke_rate),
            (p.k_s, self.k_s),
            (p.c_d, self.c_d),
        ];
        let mut d = 0.0;
        for (i, (partial, seed)) in terms.into_iter().enumerate() {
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
}

/// capacity (N), strokeAtCapacity (m) and travel (m) of a gear.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub(crate) struct Limits {
    capacity: f64,
    stroke_at_capacity: f64,
    travel: f64,
}

impl Limits {
    fn of(gear: Option<&StrokeGear>) -> Limits {
        gear.map_or(Limits::default(), |g| Limits {
            capacity: g.capacity(),
            stroke_at_capacity: g.stroke_at_capacity(),
            travel: g.travel(),
        })
    }
}

#[derive(Clone, Debug)]
pub struct GearStroke {
    pub a: f64,
    pub b: f64,
    pub l0: f64,
    pub k_s: f64,
    pub c_d: f64,
    pub k_stop: f64,
    pub force_law: i32,
    /// Inputs: m (compression positive) and m/s.
    pub stroke: f64,
    pub stroke_rate: f64,
    /// First time derivatives of the inputs (fmi2SetRealInputDerivatives), m/s
    /// and m/s2; zero until set, and reset when the input is set.
    pub stroke_derivative: f64,
    pub stroke_rate_derivative: f64,
    pub(crate) gear: Option<StrokeGear>,
    /// The calculated parameters of `gear` (0 while there is none), cached
    /// so that reading the outputs is a load each.
    pub(crate) limits: Limits,
    pub(crate) outputs: StrokeOutputs,
    /// Inputs or tunable parameters changed since the outputs were computed.
    pub(crate) dirty: bool,
}

/// A refusal's message, formatted out of line so that a check on the input path costs a
/// compare.
#[cold]
#[inline(never)]
fn refusal(message: std::fmt::Arguments) -> ModelError {
    message.to_string()
}

impl Default for GearStroke {
    fn default() -> Self {
        GearStroke::new()
    }
}

impl GearStroke {
    /// The instantiated defaults: the start values of the modelDescription.
    pub fn new() -> GearStroke {
        GearStroke {
            a: Var::A.start_real(),
            b: Var::B.start_real(),
            l0: Var::L0.start_real(),
            k_s: Var::KS.start_real(),
            c_d: Var::CD.start_real(),
            k_stop: Var::KStop.start_real(),
            force_law: Var::ForceLaw.start_integer(),
            stroke: Var::Stroke.start_real(),
            stroke_rate: Var::StrokeRate.start_real(),
            stroke_derivative: 0.0,
            stroke_rate_derivative: 0.0,
            gear: None,
            limits: Limits::default(),
            outputs: UNSET,
            dirty: true,
        }
    }

    pub fn gear(&self) -> Option<&StrokeGear> {
        self.gear.as_ref()
    }

    pub fn outputs(&self) -> &StrokeOutputs {
        &self.outputs
    }

    pub fn params(&self) -> Result<StrokeParams, ModelError> {
        let law = ForceLaw::from_code(self.force_law).ok_or_else(|| {
            format!(
                "forceLaw = {} must be 1 (exact) or 2 (paper eq. 8)",
                self.force_law
            )
        })?;
        Ok(StrokeParams {
            a: self.a,
            b: self.b,
            l0: self.l0,
            k_s: self.k_s,
            c_d: self.c_d,
            k_stop: self.k_stop,
            law,
        })
    }

    /// The value of a Real variable. Outputs are the cached results of the
    /// last update; the calculated parameters are 0 until the gear is built.
    #[inline(always)]
    pub fn get_real(&self, var: Var) -> Option<f64> {
        let o = &self.outputs;
        Some(match var {
            Var::A => self.a,
            Var::B => self.b,
            Var::L0 => self.l0,
            Var::KS => self.k_s,
            Var::CD => self.c_d,
            Var::KStop => self.k_stop,
            Var::Stroke => self.stroke,
            Var::StrokeRate => self.stroke_rate,
            Var::Force => o.force,
            Var::Stiffness => o.stiffness,
            Var::Damping => o.damping,
            Var::Alpha => o.alpha,
            Var::Beta => o.beta,
            Var::Theta3 => o.theta3,
            Var::Theta4 => o.theta4,
            Var::Height => o.height,
            Var::SpringLength => o.spring_length,
            Var::SpringForce => o.spring_force,
            Var::DamperForce => o.damper_force,
            Var::Capacity => self.limits.capacity,
            Var::StrokeAtCapacity => self.limits.stroke_at_capacity,
            Var::Travel => self.limits.travel,
            Var::ForceLaw | Var::Contact | Var::SnapThrough | Var::Bottomed => return None,
        })
    }

    /// Checks a Real value for `var` without storing it (so that a vector of
    /// values is applied all or nothing). Always inlined: on the input path the
    /// checks fold to compares, and `refusal` formats out of line. The lengths
    /// are checked together in `initialize`, where their bounds are known.
    #[inline(always)]
    pub fn check_real(&self, var: Var, value: f64) -> Result<(), ModelError> {
        if !value.is_finite() {
            let name = var.info().name;
            return Err(refusal(format_args!(
                "{name} = {value} is not a finite number"
            )));
        }
        match var {
            Var::KS if value <= 0.0 => {
                Err(refusal(format_args!("k_s = {value} N/m must be positive")))
            }
            Var::CD if value < 0.0 => Err(refusal(format_args!(
                "c_d = {value} N.s/m must be zero (no damper) or positive"
            ))),
            Var::KStop if value <= 0.0 => Err(refusal(format_args!(
                "k_stop = {value} N/m must be positive"
            ))),
            _ => Ok(()),
        }
    }

    /// Stores a checked Real value. Setting an input starts a new segment of
    /// it: its derivative is zero until the master sets one again. A new k_s
    /// or c_d retunes the gear at once (they are tunable); the geometry waits
    /// for `initialize`.
    #[inline(always)]
    pub fn set_real(&mut self, var: Var, value: f64) -> Result<(), ModelError> {
        self.check_real(var, value)?;
        match var {
            Var::Stroke => (self.stroke, self.stroke_derivative) = (value, 0.0),
            Var::StrokeRate => (self.stroke_rate, self.stroke_rate_derivative) = (value, 0.0),
            // The geometry and the stop are fixed: settable before initialization only.
            Var::A => (self.a, self.gear, self.limits) = (value, None, Limits::default()),
            Var::B => (self.b, self.gear, self.limits) = (value, None, Limits::default()),
            Var::L0 => (self.l0, self.gear, self.limits) = (value, None, Limits::default()),
            Var::KStop => (self.k_stop, self.gear, self.limits) = (value, None, Limits::default()),
            Var::KS => self.tune_spring(value)?,
            Var::CD => self.tune_damper(value)?,
            Var::Force
            | Var::Stiffness
            | Var::Damping
            | Var::Alpha
            | Var::Beta
            | Var::Theta3
            | Var::Theta4
            | Var::Height
            | Var::SpringLength
            | Var::SpringForce
            | Var::DamperForce
            | Var::Capacity
            | Var::StrokeAtCapacity
            | Var::Travel
            | Var::ForceLaw
            | Var::Contact
            | Var::SnapThrough
            | Var::Bottomed => return Err(format!("{} cannot be set", var.info().name)),
        }
        self.dirty = true;
        Ok(())
    }

    /// The gear and its calculated parameters, which change together.
    fn set_gear(&mut self, gear: Option<StrokeGear>) {
        self.limits = Limits::of(gear.as_ref());
        self.gear = gear;
    }

    /// Out of line: retuning copies the gear, which the input path must not pay for.
    #[inline(never)]
    fn tune_spring(&mut self, k_s: f64) -> Result<(), ModelError> {
        if let Some(gear) = &self.gear {
            self.set_gear(Some(
                gear.with_spring_constant(k_s).map_err(|e| e.to_string())?,
            ));
        }
        self.k_s = k_s;
        Ok(())
    }

    #[inline(never)]
    fn tune_damper(&mut self, c_d: f64) -> Result<(), ModelError> {
        if let Some(gear) = &self.gear {
            self.set_gear(Some(gear.with_damping(c_d).map_err(|e| e.to_string())?));
        }
        self.c_d = c_d;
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
                self.set_gear(None);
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
        let o = &self.outputs;
        match var {
            Var::Contact => Some(o.contact),
            Var::SnapThrough => Some(o.snap_through),
            Var::Bottomed => Some(o.bottomed),
            _ => None,
        }
    }

    /// Builds the gear from the parameters (fixed from here on) and computes
    /// the outputs for the current inputs.
    pub fn initialize(&mut self) -> Result<(), ModelError> {
        let gear = StrokeGear::new(self.params()?).map_err(|e| e.to_string())?;
        self.set_gear(Some(gear));
        self.dirty = true;
        self.update()
    }

    /// Outputs for the current inputs, if they changed: one closed-form
    /// evaluation. On error the outputs keep their last valid values.
    #[inline(always)]
    pub fn update(&mut self) -> Result<(), ModelError> {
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

    #[cold]
    #[inline(never)]
    fn overflow(&self, o: &StrokeOutputs) -> ModelError {
        let names = [
            "force",
            "stiffness",
            "damping",
            "alpha",
            "beta",
            "theta3",
            "theta4",
            "height",
            "springLength",
            "springForce",
            "damperForce",
        ];
        let bad: Vec<&str> = names
            .iter()
            .zip(reals(o))
            .filter(|(_, x)| !x.is_finite())
            .map(|(name, _)| *name)
            .collect();
        format!(
            "at stroke = {} m and strokeRate = {} m/s the outputs {} overflow (k_s = {} N/m, c_d = {} N.s/m, k_stop = {} N/m); outputs unchanged",
            num(self.stroke),
            num(self.stroke_rate),
            bad.join(", "),
            num(self.k_s),
            num(self.c_d),
            num(self.k_stop)
        )
    }

    /// Sets the first time derivative of an input.
    pub fn set_input_rate(&mut self, var: Var, order: i32, rate: f64) -> Result<(), ModelError> {
        let name = var.info().name;
        if order != 1 {
            return Err(format!(
                "order {order} for {name}: this FMU interpolates inputs with first derivatives only"
            ));
        }
        if !rate.is_finite() {
            return Err(format!(
                "the derivative of {name} = {rate} is not a finite number"
            ));
        }
        match var {
            Var::Stroke => self.stroke_derivative = rate,
            Var::StrokeRate => self.stroke_rate_derivative = rate,
            _ => {
                return Err(format!(
                    "{name} is not an input: only stroke and strokeRate have input derivatives"
                ))
            }
        }
        Ok(())
    }

    /// Inputs at the end of a step of `h` seconds, extrapolated with their
    /// derivatives (canInterpolateInputs): the force of the step's end.
    #[inline(always)]
    pub fn advance_inputs(&mut self, h: f64) -> Result<(), ModelError> {
        if self.stroke_derivative == 0.0 && self.stroke_rate_derivative == 0.0 {
            return Ok(());
        }
        self.extrapolate_inputs(h)
    }

    #[inline(never)]
    fn extrapolate_inputs(&mut self, h: f64) -> Result<(), ModelError> {
        let stroke = self.stroke + h * self.stroke_derivative;
        let stroke_rate = self.stroke_rate + h * self.stroke_rate_derivative;
        if !(stroke.is_finite() && stroke_rate.is_finite()) {
            return Err(format!(
                "the inputs extrapolated over the step of {h} s are not finite (stroke = {stroke} m, strokeRate = {stroke_rate} m/s)"
            ));
        }
        (self.stroke, self.stroke_rate, self.dirty) = (stroke, stroke_rate, true);
        Ok(())
    }

    /// Partial derivatives at the current inputs (not on the step path).
    pub fn partials(&self) -> Result<StrokePartials, ModelError> {
        let gear = self.gear.as_ref().ok_or_else(not_built)?;
        Ok(gear.partials(self.stroke, self.stroke_rate))
    }

    /// The derivative of `var` along `seeds`, with a message a modeller reads
    /// where it is unbounded.
    fn derivative(&self, p: &StrokePartials, var: Var, seeds: &Seeds) -> Result<f64, ModelError> {
        let partial = select(p, var)
            .ok_or_else(|| format!("{} is not an output or calculated parameter", var.name()))?;
        seeds.apply(&partial).map_err(|unbounded| match unbounded {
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
                    KNOWNS[i]
                )
            }
            None => format!(
                "the derivative of {} overflows for these seeds",
                var.name()
            ),
        })
    }
}

/// A value as a modeller reads it in a message: in full (a stroke an ulp past a limit shows
/// it), with an exponent only when very large or small.
fn num(x: f64) -> String {
    let m = x.abs();
    if !x.is_finite() || m == 0.0 || (1e-4..1e9).contains(&m) {
        format!("{x}")
    } else {
        format!("{x:e}")
    }
}

#[cold]
fn not_built() -> ModelError {
    "the gear is not built yet: parameters are checked in fmi2ExitInitializationMode".into()
}

/// The partials of a Real output or calculated parameter.
fn select(p: &StrokePartials, var: Var) -> Option<StrokePartial> {
    Some(match var {
        Var::Force => p.force,
        Var::Stiffness => p.stiffness,
        Var::Damping => p.damping,
        Var::Alpha => p.alpha,
        Var::Beta => p.beta,
        Var::Theta3 => p.theta3,
        Var::Theta4 => p.theta4,
        Var::Height => p.height,
        Var::SpringLength => p.spring_length,
        Var::SpringForce => p.spring_force,
        Var::DamperForce => p.damper_force,
        Var::Capacity => p.capacity,
        Var::StrokeAtCapacity => p.stroke_at_capacity,
        Var::Travel => p.travel,
        Var::A
        | Var::B
        | Var::L0
        | Var::KS
        | Var::CD
        | Var::KStop
        | Var::ForceLaw
        | Var::Stroke
        | Var::StrokeRate
        | Var::Contact
        | Var::SnapThrough
        | Var::Bottomed => return None,
    })
}

impl Model for GearStroke {
    type Var = Var;
    /// Lift-off, snap-through and bottoming are physics, not failures: flags,
    /// with one message where each begins and one where it ends.
    const CONDITIONS: &'static [Var] = &[Var::Contact, Var::SnapThrough, Var::Bottomed];
    const STATE_VERSION: u16 = 1;

    fn new() -> GearStroke {
        GearStroke::new()
    }

    #[inline(always)]
    fn get_real(&self, var: Var) -> Option<f64> {
        GearStroke::get_real(self, var)
    }

    #[inline(always)]
    fn check_real(&self, var: Var, value: f64) -> Result<(), ModelError> {
        GearStroke::check_real(self, var, value)
    }

    #[inline(always)]
    fn set_real(&mut self, var: Var, value: f64) -> Result<(), ModelError> {
        GearStroke::set_real(self, var, value)
    }

    fn get_integer(&self, var: Var) -> Option<i32> {
        GearStroke::get_integer(self, var)
    }

    fn set_integer(&mut self, var: Var, value: i32) -> Result<(), ModelError> {
        GearStroke::set_integer(self, var, value)
    }

    fn get_boolean(&self, var: Var) -> Option<bool> {
        GearStroke::get_boolean(self, var)
    }

    #[inline(always)]
    fn is_dirty(&self) -> bool {
        self.dirty
    }

    fn is_initialized(&self) -> bool {
        self.gear.is_some()
    }

    fn initialize(&mut self) -> Result<(), ModelError> {
        GearStroke::initialize(self)
    }

    #[inline(always)]
    fn update(&mut self) -> Result<(), ModelError> {
        GearStroke::update(self)
    }

    #[inline(always)]
    fn advance_inputs(&mut self, h: f64) -> Result<(), ModelError> {
        GearStroke::advance_inputs(self, h)
    }

    #[inline(always)]
    fn conditions(&self) -> u32 {
        let o = &self.outputs;
        (u32::from(o.contact) * CONTACT)
            | (u32::from(o.snap_through) * SNAP_THROUGH)
            | (u32::from(o.bottomed) * BOTTOMED)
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
                num(self.k_stop)
            ),
            _ => format!("bottomed ends: stroke = {x} m is back within the travel of {travel:.6} m"),
        }
    }

    /// z0 = stroke (contact), z1 = stroke - strokeAtCapacity (snapThrough; the
    /// constant -1 without a peak), z2 = stroke - travel (bottomed), each moved by
    /// [`FLAG_HYSTERESIS`] toward the side its flag would flip to: positive while the
    /// flag is set, negative while not, zero where it flips.
    fn event_indicators(&self, z: &mut [f64]) -> Result<(), ModelError> {
        self.latched_event_indicators(z, self.conditions())
    }

    fn latched_event_indicators(&self, z: &mut [f64], latched: u32) -> Result<(), ModelError> {
        let gear = self.gear.as_ref().ok_or_else(not_built)?;
        let plain = gear.indicators(self.stroke).to_array();
        z.copy_from_slice(&with_hysteresis(plain, latched));
        Ok(())
    }

    /// A flag turns on where its indicator reaches zero from below and off where it
    /// reaches zero from above: the boundary belongs to the side it flips to.
    fn event_conditions(&self, latched: u32) -> u32 {
        let Some(gear) = &self.gear else {
            return self.conditions();
        };
        let z = with_hysteresis(gear.indicators(self.stroke).to_array(), latched);
        (0..3)
            .filter(|&i| {
                if latched & (1 << i) != 0 {
                    z[i] > 0.0
                } else {
                    z[i] >= 0.0
                }
            })
            .map(|i| 1 << i)
            .sum()
    }

    /// Outputs and calculated parameters with respect to the inputs stroke and
    /// strokeRate and the tunable k_s and c_d, analytic, at the current inputs.
    fn directional_derivative(
        &mut self,
        unknowns: &[Var],
        knowns: &[Var],
        seed: &[f64],
        out: &mut [f64],
    ) -> Result<(), ModelError> {
        let mut seeds = Seeds::default();
        for (&var, &dv) in knowns.iter().zip(seed) {
            match var {
                Var::Stroke => seeds.stroke += dv,
                Var::StrokeRate => seeds.stroke_rate += dv,
                Var::KS => seeds.k_s += dv,
                Var::CD => seeds.c_d += dv,
                _ => {
                    return Err(format!(
                        "{} cannot be a known: derivatives are with respect to stroke, strokeRate, k_s and c_d",
                        var.name()
                    ))
                }
            }
        }
        let p = self.partials()?;
        for (value, &var) in out.iter_mut().zip(unknowns) {
            *value = self.derivative(&p, var, &seeds)?;
        }
        Ok(())
    }

    fn set_input_derivative(&mut self, var: Var, order: i32, value: f64) -> Result<(), ModelError> {
        self.set_input_rate(var, order, value)
    }

    /// dy/dt by the chain rule through the input derivatives: the outputs'
    /// rate along the inputs' first-order extrapolation over the step.
    fn output_derivative(&self, var: Var, order: i32) -> Result<f64, ModelError> {
        if order != 1 {
            return Err(format!(
                "order {order} for {}: maxOutputDerivativeOrder is 1",
                var.name()
            ));
        }
        let seeds = Seeds {
            stroke: self.stroke_derivative,
            stroke_rate: self.stroke_rate_derivative,
            ..Seeds::default()
        };
        let p = self.partials()?;
        self.derivative(&p, var, &seeds)
    }

    /// Payload version 1: a, b, L0, k_s, c_d, k_stop, stroke, strokeRate,
    /// d(stroke)/dt, d(strokeRate)/dt; forceLaw, flags; the 11 Real outputs
    /// and the condition bits.
    fn write_state(&self, out: &mut Vec<u8>) {
        for x in [
            self.a,
            self.b,
            self.l0,
            self.k_s,
            self.c_d,
            self.k_stop,
            self.stroke,
            self.stroke_rate,
            self.stroke_derivative,
            self.stroke_rate_derivative,
        ] {
            out.put_f64(x);
        }
        out.put_u32(self.force_law as u32);
        let flags = u32::from(self.gear.is_some()) * FLAG_GEAR + u32::from(self.dirty) * FLAG_DIRTY;
        out.put_u32(flags);
        for x in reals(&self.outputs) {
            out.put_f64(x);
        }
        out.put_u32(self.conditions());
    }

    /// Every value is checked as if it came through the API, and outputs that
    /// claim to be up to date must be the gear's at the stored inputs.
    fn read_state(r: &mut StateReader) -> Result<GearStroke, ModelError> {
        let mut m = GearStroke::new();
        let f: [f64; 10] = std::array::from_fn(|_| r.f64());
        [
            m.a,
            m.b,
            m.l0,
            m.k_s,
            m.c_d,
            m.k_stop,
            m.stroke,
            m.stroke_rate,
            m.stroke_derivative,
            m.stroke_rate_derivative,
        ] = f;
        m.force_law = r.u32() as i32;
        let flags = r.u32();
        let reals: [f64; REALS] = std::array::from_fn(|_| r.f64());
        let bits = r.u32();
        if !all_finite(&reals) {
            return Err("the serialized outputs are not finite".into());
        }
        if flags & !(FLAG_GEAR | FLAG_DIRTY) != 0
            || bits & !(CONTACT | SNAP_THROUGH | BOTTOMED) != 0
        {
            return Err("the serialized state has unknown flags".into());
        }
        let serialized = |e: ModelError| format!("the serialized state is invalid: {e}");
        for var in [
            Var::A,
            Var::B,
            Var::L0,
            Var::KS,
            Var::CD,
            Var::KStop,
            Var::Stroke,
            Var::StrokeRate,
        ] {
            let value = m.get_real(var).unwrap_or(f64::NAN);
            m.check_real(var, value).map_err(serialized)?;
        }
        for (name, x) in [
            ("d(stroke)/dt", m.stroke_derivative),
            ("d(strokeRate)/dt", m.stroke_rate_derivative),
        ] {
            if !x.is_finite() {
                return Err(format!("the serialized {name} = {x} is not finite"));
            }
        }
        let [force, stiffness, damping, alpha, beta, theta3, theta4, height, spring_length, spring_force, damper_force] =
            reals;
        m.outputs = StrokeOutputs {
            force,
            stiffness,
            damping,
            alpha,
            beta,
            theta3,
            theta4,
            height,
            spring_length,
            spring_force,
            damper_force,
            contact: bits & CONTACT != 0,
            snap_through: bits & SNAP_THROUGH != 0,
            bottomed: bits & BOTTOMED != 0,
        };
        m.dirty = flags & FLAG_DIRTY != 0;
        let params = m.params().map_err(serialized)?;
        if flags & FLAG_GEAR != 0 {
            let gear = StrokeGear::new(params)
                .map_err(|e| format!("the serialized parameters are invalid: {e}"))?;
            if !m.dirty && gear.evaluate(m.stroke, m.stroke_rate) != m.outputs {
                return Err(
                    "the serialized outputs are not the gear's at the serialized stroke and strokeRate"
                        .into(),
                );
            }
            m.set_gear(Some(gear));
        }
        Ok(m)
    }
}
