//! The drop-test rig behind the variable table: the parameters, the states z
//! and v, the gear force and its time derivative. Outputs and state derivatives
//! are not cached: each read evaluates the core's closed forms (a few flops), so
//! they always belong to the current states and input. Safe code, no FFI: the
//! layer (`fmi2`) turns the results into FMI statuses and log messages.
//!
//! One invariant makes every read safe: every value the host can read is
//! finite. Each change (a set, a step, new states, a restored FMU state) is
//! made on a copy, checked, and only then kept, so a refused change leaves the
//! instance as it was.

use crate::vars::{Causality, Var, Variable};
use fmi2::model::num;
use fmi2::{Model, ModelError};
use landing_gear_model::{
    DropRig, RigDerivatives, RigOutputs, RigParams, RigState, Wheel, WheelState,
};

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DropTestRig {
    /// The validated parameters (with the wheel once the wheel's parameters agree:
    /// checked at fmi2ExitInitializationMode).
    rig: DropRig,
    /// wheelMass, tyreStiffness, tyreDamping as set, each valid alone.
    wheel: Wheel,
    state: RigState,
    wheel_state: WheelState,
    /// gearForce, N (up positive).
    gear_force: f64,
}

fmi2::param_map!(mod rig_params for RigParams {
    Mass => mass,
    G => g,
    LiftFactor => lift_factor,
    SinkSpeed => sink_speed,
    DropHeight => drop_height,
});

fmi2::param_map!(mod wheel_params for Wheel {
    WheelMass => mass,
    TyreStiffness => tyre_stiffness,
    TyreDamping => tyre_damping,
});

fmi2::param_map!(mod inputs for DropTestRig {
    GearForce => gear_force,
});

fmi2::field_map!(mod states: f64, for DropTestRig {
    Z => state.z,
    V => state.v,
    ZWheel => wheel_state.z,
    VWheel => wheel_state.v,
});

fmi2::output_map!(pub mod outputs for RigOutputs {
    Stroke => stroke,
    StrokeRate => stroke_rate,
    LoadFactor => load_factor,
    Energy => energy,
    TyreForce => tyre_force,
    TyreDeflection => tyre_deflection,
    InertiaLoadFactor => inertia_load_factor,
    GroundLoadFactor => ground_load_factor,
});

/// The state derivatives of the carriage and of the wheel.
#[derive(Clone, Copy, Debug)]
pub struct Derivatives {
    pub body: RigDerivatives,
    pub wheel: RigDerivatives,
}

fmi2::output_map!(pub mod derivatives for Derivatives {
    DerZ => body.dz_dt,
    DerV => body.dv_dt,
    DerZWheel => wheel.dz_dt,
    DerVWheel => wheel.dv_dt,
});

impl DropTestRig {
    fn params(&self) -> &RigParams {
        self.rig.params()
    }

    /// The rig of `params` with the wheel as set: without it while the wheel's
    /// parameters disagree (wheelMass > 0, tyreStiffness <= 0), which
    /// fmi2ExitInitializationMode refuses.
    fn build(params: RigParams, wheel: Wheel) -> Result<DropRig, ModelError> {
        wheel.check_each().map_err(|e| e.message)?;
        DropRig::with_wheel(params, wheel).or_else(|_| {
            DropRig::with_wheel(params, Wheel { mass: 0.0, ..wheel }).map_err(|e| e.message)
        })
    }

    fn outputs(&self) -> RigOutputs {
        self.rig
            .outputs(&self.state, &self.wheel_state, self.gear_force)
    }

    fn derivatives(&self) -> Derivatives {
        Derivatives {
            body: self.rig.derivatives(&self.state, self.gear_force),
            wheel: self
                .rig
                .wheel_derivatives(&self.wheel_state, self.gear_force),
        }
    }

    /// The invariant: the first value the host can read that is not finite, if any.
    /// Parameters, states and the input are finite by their own checks.
    fn out_of_range(&self) -> Option<(&'static str, f64)> {
        let (o, d) = (self.outputs(), self.derivatives());
        let named = |(var, x): (&Var, f64)| (var.name(), x);
        (outputs::VARS.iter().zip(outputs::values(&o)).map(named))
            .chain(
                derivatives::VARS
                    .iter()
                    .zip(derivatives::values(&d))
                    .map(named),
            )
            .find(|(_, x)| !x.is_finite())
    }

    /// `self` with a Real value stored, checked: the one place a set is decided,
    /// so that checking and storing cannot disagree.
    fn with_real(&self, var: Var, value: f64) -> Result<DropTestRig, ModelError> {
        let name = var.name();
        let (mut next, mut p) = (*self, *self.params());
        if rig_params::set(&mut p, var, value) {
            p.validate().map_err(|e| e.message)?;
            next.rig = DropTestRig::build(p, self.wheel)?;
        } else if wheel_params::set(&mut next.wheel, var, value) {
            next.rig = DropTestRig::build(p, next.wheel)?;
        } else if !inputs::set(&mut next, var, value) {
            return Err(format!("{name} cannot be set"));
        }
        if var.info().causality == Causality::Parameter {
            // The parameters are fixed: the layer takes them only before
            // fmi2ExitInitializationMode, where the states are still the initial ones.
            next.state = next.rig.initial_state();
            next.wheel_state = next.rig.initial_wheel_state();
        }
        if let Some((what, x)) = next.out_of_range() {
            return Err(format!(
                "{name} = {} is out of range: it would make {what} = {x}, not a finite number",
                num(value)
            ));
        }
        Ok(next)
    }

    /// The state after a communication step of `h` s from `t`: exact for the
    /// gear force `gearForce + rate * s`, s in [0, h] (`DropRig::step`); the layer
    /// then moves gearForce to that line's end value.
    fn advance(&self, t: f64, h: f64, rate: f64) -> Result<DropTestRig, ModelError> {
        let next = DropTestRig {
            state: self.rig.step(&self.state, h, self.gear_force, rate),
            wheel_state: self
                .rig
                .wheel_step(&self.wheel_state, h, self.gear_force, rate),
            ..*self
        };
        let bad = [
            ("z", next.state.z),
            ("v", next.state.v),
            ("zWheel", next.wheel_state.z),
            ("vWheel", next.wheel_state.v),
        ]
        .into_iter()
        .find(|(_, x)| !x.is_finite())
        .or_else(|| next.out_of_range());
        match bad {
            None => Ok(next),
            Some((what, x)) => Err(format!(
                "the step from t = {t} s by {h} s overflows: {what} would be {x} \
                 (gearForce = {} N, d(gearForce)/dt = {} N/s); states unchanged",
                num(self.gear_force),
                num(rate)
            )),
        }
    }

    /// d(unknown)/d(known) at the current point, for the outputs and the state
    /// derivatives with respect to gearForce and the states.
    fn partial(&self, unknown: Var, known: Var) -> Result<f64, ModelError> {
        let m = self.params().mass;
        let derivative = matches!(
            unknown,
            Var::DerZ | Var::DerV | Var::DerZWheel | Var::DerVWheel
        );
        if unknown.info().causality != Causality::Output && !derivative {
            return Err(format!(
                "{} is not an output or a state derivative",
                unknown.name()
            ));
        }
        if !matches!(
            known,
            Var::GearForce | Var::Z | Var::V | Var::ZWheel | Var::VWheel
        ) {
            return Err(format!(
                "{} cannot be a known: derivatives are with respect to gearForce and the states z, v, zWheel and vWheel",
                known.name()
            ));
        }
        let wheel = self.rig.has_wheel();
        let Wheel {
            mass: m2,
            tyre_stiffness: k_t,
            tyre_damping: c_t,
        } = *self.rig.wheel();
        let on = |x: f64| if wheel { x } else { 0.0 };
        // The tyre pushes: its force moves with the wheel's state.
        let tyre = wheel && self.rig.tyre_force(&self.wheel_state) > 0.0;
        let (tyre_z, tyre_v) = if tyre { (-k_t, -c_t) } else { (0.0, 0.0) };
        let d = match (unknown, known) {
            (Var::Stroke, Var::Z) | (Var::StrokeRate, Var::V) => -1.0,
            (Var::Stroke, Var::ZWheel) | (Var::StrokeRate, Var::VWheel) => on(1.0),
            (Var::LoadFactor | Var::InertiaLoadFactor, Var::GearForce) => {
                1.0 / (m * self.params().g)
            }
            (Var::Energy, Var::Z) => m * self.rig.net_gravity(),
            (Var::Energy, Var::V) => m * self.state.v,
            // d/dzw (m2 g zw + k_t zw^2 / 2 where zw < 0)
            (Var::Energy, Var::ZWheel) => on(m2 * self.params().g
                + if self.wheel_state.z < 0.0 {
                    k_t * self.wheel_state.z
                } else {
                    0.0
                }),
            (Var::Energy, Var::VWheel) => on(m2 * self.wheel_state.v),
            (Var::TyreForce, Var::GearForce) => {
                if wheel {
                    0.0
                } else {
                    1.0
                }
            }
            (Var::TyreForce, Var::ZWheel) => tyre_z,
            (Var::TyreForce, Var::VWheel) => tyre_v,
            (Var::GroundLoadFactor, Var::GearForce) => {
                if wheel {
                    0.0
                } else {
                    1.0 / (m * self.params().g)
                }
            }
            (Var::GroundLoadFactor, Var::ZWheel) => tyre_z / self.rig.dropped_weight(),
            (Var::GroundLoadFactor, Var::VWheel) => tyre_v / self.rig.dropped_weight(),
            (Var::TyreDeflection, Var::ZWheel) => on(-1.0),
            (Var::DerZ, Var::V) => 1.0,
            (Var::DerV, Var::GearForce) => 1.0 / m,
            (Var::DerZWheel, Var::VWheel) => on(1.0),
            (Var::DerVWheel, Var::GearForce) => on(-1.0 / m2),
            (Var::DerVWheel, Var::ZWheel) => on(tyre_z / m2),
            (Var::DerVWheel, Var::VWheel) => on(tyre_v / m2),
            _ => 0.0,
        };
        if d.is_finite() {
            Ok(d)
        } else {
            Err(format!(
                "d {}/d {} = {d} is not finite here",
                unknown.name(),
                known.name()
            ))
        }
    }
}

impl Model for DropTestRig {
    type Var = Var;
    const STATE_VERSION: u16 = 3;

    /// The nominal drop without a wheel, at t = 0: the layer sets the start values
    /// (`Model::instantiated`).
    fn new() -> DropTestRig {
        let rig = DropRig::new(RigParams::NOMINAL).expect("the nominal drop is valid");
        DropTestRig {
            state: rig.initial_state(),
            wheel_state: rig.initial_wheel_state(),
            wheel: Wheel::NONE,
            rig,
            gear_force: 0.0,
        }
    }

    /// The value of a Real variable at the current states and input.
    #[inline]
    fn get_real(&self, var: Var) -> Option<f64> {
        rig_params::get(self.params(), var)
            .or_else(|| wheel_params::get(&self.wheel, var))
            .or_else(|| inputs::get(self, var))
            .or_else(|| states::get(self, var))
            .or_else(|| outputs::get(&self.outputs(), var))
            .or_else(|| derivatives::get(&self.derivatives(), var))
    }

    fn check_real(&self, var: Var, value: f64) -> Result<(), ModelError> {
        self.with_real(var, value).map(|_| ())
    }

    #[inline]
    fn set_real(&mut self, var: Var, value: f64) -> Result<(), ModelError> {
        *self = self.with_real(var, value)?;
        Ok(())
    }

    // Outputs are evaluated at each read, and parameters checked when they are set:
    // never dirty, always initialized, nothing to update (the defaults).

    /// The one rule between parameters: a wheel needs a tyre.
    fn initialize(&mut self) -> Result<(), ModelError> {
        self.wheel.validate().map_err(|e| e.message)?;
        Ok(())
    }

    /// Integrates z and v over the step itself, exactly for a gear force that
    /// is held (no input derivative) or linear (with one).
    fn do_step(&mut self, t: f64, h: f64, input_rates: &[f64]) -> Result<(), ModelError> {
        *self = self.advance(t, h, input_rates[0])?;
        Ok(())
    }

    fn continuous_states(&self, x: &mut [f64]) {
        if let [z, v, zw, vw] = x {
            (*z, *v) = (self.state.z, self.state.v);
            (*zw, *vw) = (self.wheel_state.z, self.wheel_state.v);
        }
    }

    fn set_continuous_states(&mut self, x: &[f64]) -> Result<(), ModelError> {
        let &[z, v, zw, vw] = x else {
            return Err(format!("{} states given, 4 expected", x.len()));
        };
        let next = DropTestRig {
            state: RigState { z, v },
            wheel_state: WheelState { z: zw, v: vw },
            ..*self
        };
        if let Some((what, value)) = next.out_of_range() {
            return Err(format!(
                "the states z = {} m, v = {} m/s, zWheel = {} m, vWheel = {} m/s are out of range: they would make {what} = {value}, not a finite number",
                num(z),
                num(v),
                num(zw),
                num(vw)
            ));
        }
        *self = next;
        Ok(())
    }

    fn derivatives(&self, dx: &mut [f64]) -> Result<(), ModelError> {
        let d = self.rig.derivatives(&self.state, self.gear_force);
        let dw = self
            .rig
            .wheel_derivatives(&self.wheel_state, self.gear_force);
        if let [dz, dv, dzw, dvw] = dx {
            (*dz, *dv) = (d.dz_dt, d.dv_dt);
            (*dzw, *dvw) = (dw.dz_dt, dw.dv_dt);
        }
        Ok(())
    }

    // The rig is autonomous: the time enters only through the states, so
    // fmi2SetTime has nothing to do (the default).

    fn directional_derivative(
        &mut self,
        unknowns: &[Var],
        knowns: &[Var],
        seed: &[f64],
        out: &mut [f64],
    ) -> Result<(), ModelError> {
        for (value, &unknown) in out.iter_mut().zip(unknowns) {
            let mut d = 0.0;
            for (&known, &s) in knowns.iter().zip(seed) {
                d += self.partial(unknown, known)? * s;
            }
            if !d.is_finite() {
                return Err(format!(
                    "the directional derivative of {} is not finite for this seed",
                    unknown.name()
                ));
            }
            *value = d;
        }
        Ok(())
    }

    /// dy/dt at the communication point: the states move with v and der(v), and
    /// gearForce with its input derivative (0 when the master gave none).
    fn output_derivative(
        &mut self,
        var: Var,
        _order: i32,
        rates: &[f64],
    ) -> Result<f64, ModelError> {
        let (name, gear_force_rate) = (var.name(), rates[0]);
        let d = self.rig.derivatives(&self.state, self.gear_force);
        let dw = self
            .rig
            .wheel_derivatives(&self.wheel_state, self.gear_force);
        let p = self.params();
        let tyre_rate = || {
            if self.rig.tyre_force(&self.wheel_state) > 0.0 {
                let w = self.rig.wheel();
                -w.tyre_stiffness * dw.dz_dt - w.tyre_damping * dw.dv_dt
            } else {
                0.0
            }
        };
        let rate = match var {
            Var::Stroke => dw.dz_dt - d.dz_dt,
            Var::StrokeRate => dw.dv_dt - d.dv_dt,
            Var::LoadFactor | Var::InertiaLoadFactor => gear_force_rate / (p.mass * p.g),
            // d/dt (m v^2/2 + (m g - L) z) = v (m dv/dt + m g - L), L the lift: the gear's
            // power; with a wheel, the strut's power on both masses less the tyre's damping.
            Var::Energy if self.rig.has_wheel() => {
                let deflection = -self.wheel_state.z;
                // (F_t - k_t d) vw: the tyre's damping (F_t = k_t d - c_t vw) or its clipping.
                let tyre = if deflection > 0.0 {
                    let k_t = self.rig.wheel().tyre_stiffness;
                    (self.rig.tyre_force(&self.wheel_state) - k_t * deflection) * self.wheel_state.v
                } else {
                    0.0
                };
                self.gear_force * (self.state.v - self.wheel_state.v) + tyre
            }
            Var::Energy => self.gear_force * self.state.v,
            Var::TyreForce if self.rig.has_wheel() => tyre_rate(),
            Var::GroundLoadFactor if self.rig.has_wheel() => {
                tyre_rate() / self.rig.dropped_weight()
            }
            Var::GroundLoadFactor => gear_force_rate / (p.mass * p.g),
            Var::TyreForce => gear_force_rate,
            Var::TyreDeflection => -dw.dz_dt,
            _ => return Err(format!("{name} is not an output")),
        };
        if rate.is_finite() {
            Ok(rate)
        } else {
            Err(format!(
                "the time derivative of {name} = {rate} is not finite here"
            ))
        }
    }
}
