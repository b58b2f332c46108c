//! The landing wheel behind the variable table: the parameters, the states ω and
//! the drag impulse, the three inputs. Outputs and state derivatives are not
//! cached: each read evaluates the core's closed forms, so they always belong to
//! the current states and inputs. Safe code, no FFI: the layer (`fmi2`) turns the
//! results into FMI statuses and log messages.
//!
//! One invariant makes every read safe: every value the host can read is
//! finite. Each change (a set, a step, new states, a restored FMU state) is
//! made on a copy, checked, and only then kept, so a refused change leaves the
//! instance as it was.

use crate::vars::{Causality, Var, Variable};
use fmi2::model::num;
use fmi2::{Model, ModelError};
use landing_gear_model::{
    RollingWheel, SpinDerivatives, SpinState, WheelInputs, WheelOutputs, WheelParams, WheelPartials,
};

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LandingWheel {
    /// The validated parameters.
    wheel: RollingWheel,
    state: SpinState,
    inputs: WheelInputs,
}

/// The knowns of the derivatives: the inputs and the states.
const KNOWNS: &str = "verticalLoad, forwardSpeed, sideSpeed and the states omega and impulse";

/// The knowns as variables, in the order of `landing_gear_model::WheelKnown` (the columns of the partials).
const KNOWN_VARS: [Var; 5] = [
    Var::VerticalLoad,
    Var::ForwardSpeed,
    Var::SideSpeed,
    Var::Omega,
    Var::Impulse,
];

fmi2::param_map!(mod wheel_params for WheelParams {
    Inertia => inertia,
    RollingRadius => rolling_radius,
    FrictionMax => friction_max,
    SlipStiffness => slip_stiffness,
    CorneringStiffness => cornering_stiffness,
    SlipSpeedFloor => slip_speed_floor,
    BearingDamping => bearing_damping,
    InitialSpin => initial_spin,
});

fmi2::param_map!(mod inputs for WheelInputs {
    VerticalLoad => vertical_load,
    ForwardSpeed => forward_speed,
    SideSpeed => side_speed,
});

fmi2::field_map!(mod states: f64, for SpinState {
    Omega => omega,
    Impulse => impulse,
});

fmi2::output_map!(pub mod outputs for WheelOutputs {
    DragForce => drag_force,
    SideForce => side_force,
    Spin => spin,
    Slip => slip,
    SlipAngle => slip_angle,
    DragImpulse => drag_impulse,
});

fmi2::output_map!(pub mod derivatives for SpinDerivatives {
    DerOmega => d_omega,
    DerImpulse => d_impulse,
});

// The rows of the core's partials: each output's and state derivative's.
fmi2::field_map!(mod rows: [f64; 5], for WheelPartials {
    DragForce => drag_force,
    SideForce => side_force,
    Spin => spin,
    Slip => slip,
    SlipAngle => slip_angle,
    DragImpulse => drag_impulse,
    DerOmega => d_omega,
    DerImpulse => d_impulse,
});

impl LandingWheel {
    fn params(&self) -> &WheelParams {
        self.wheel.params()
    }

    /// The invariant: the first value the host can read that is not finite, if any.
    /// Parameters, states and inputs are finite by their own checks.
    fn out_of_range(&self) -> Option<(&'static str, f64)> {
        let o = self.wheel.outputs(&self.state, &self.inputs);
        let d = self.wheel.derivatives(&self.state, &self.inputs);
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
    fn with_real(&self, var: Var, value: f64) -> Result<LandingWheel, ModelError> {
        let name = var.name();
        let (mut next, mut p) = (*self, *self.params());
        if wheel_params::set(&mut p, var, value) {
            next.wheel = RollingWheel::new(p).map_err(|e| e.message)?;
            // The parameters are fixed: the layer takes them only before
            // fmi2ExitInitializationMode, where the states are still the initial ones.
            next.state = next.wheel.initial_state();
        } else if !inputs::set(&mut next.inputs, var, value) {
            return Err(format!("{name} cannot be set"));
        }
        if let Some((what, x)) = next.out_of_range() {
            return Err(format!(
                "{name} = {} is out of range: it would make {what} = {x}, not a finite number",
                num(value)
            ));
        }
        Ok(next)
    }

    /// The state after a communication step of `h` s from `t`, the inputs moving at
    /// `rates` (`RollingWheel::step`); the layer then moves the inputs to the step's end.
    fn advance(&self, t: f64, h: f64, rates: &[f64]) -> Result<LandingWheel, ModelError> {
        let &[load_rate, forward_rate, side_rate] = rates else {
            return Err(format!("{} input rates given, 3 expected", rates.len()));
        };
        let moving = WheelInputs {
            vertical_load: load_rate,
            forward_speed: forward_rate,
            side_speed: side_rate,
        };
        let next = LandingWheel {
            state: self.wheel.step(&self.state, h, &self.inputs, &moving).state,
            ..*self
        };
        let bad = [("omega", next.state.omega), ("impulse", next.state.impulse)]
            .into_iter()
            .find(|(_, x)| !x.is_finite())
            .or_else(|| next.out_of_range());
        match bad {
            None => Ok(next),
            Some((what, x)) => Err(format!(
                "the step from t = {t} s by {h} s overflows: {what} would be {x} \
                 (verticalLoad = {} N, forwardSpeed = {} m/s); states unchanged",
                num(self.inputs.vertical_load),
                num(self.inputs.forward_speed)
            )),
        }
    }

    /// d(unknown)/d(known) at the current point, for the outputs and the state
    /// derivatives with respect to the inputs and the states.
    fn partial(
        &self,
        partials: &WheelPartials,
        unknown: Var,
        known: Var,
    ) -> Result<f64, ModelError> {
        let Some(row) = rows::get(partials, unknown) else {
            return Err(format!(
                "{} is not an output or a state derivative",
                unknown.name()
            ));
        };
        let Some(k) = KNOWN_VARS.iter().position(|&v| v == known) else {
            return Err(format!(
                "{} cannot be a known: derivatives are with respect to {KNOWNS}",
                known.name()
            ));
        };
        let d = row[k];
        if d.is_finite() {
            Ok(d)
        } else {
            Err(LandingWheel::undefined(unknown, known, d))
        }
    }

    fn undefined(unknown: Var, known: Var, d: f64) -> ModelError {
        format!(
            "d {}/d {} = {d} is not defined here (at forwardSpeed = sideSpeed = 0 the slip angle \
             has no derivative)",
            unknown.name(),
            known.name()
        )
    }
}

impl Model for LandingWheel {
    type Var = Var;
    const STATE_VERSION: u16 = 1;

    /// The UAV main wheel at rest: the layer sets the start values (`Model::instantiated`).
    fn new() -> LandingWheel {
        let wheel = RollingWheel::new(WheelParams::UAV_MAIN).expect("the UAV main wheel is valid");
        LandingWheel {
            state: wheel.initial_state(),
            wheel,
            inputs: WheelInputs::default(),
        }
    }

    /// The value of a Real variable at the current states and inputs.
    #[inline]
    fn get_real(&self, var: Var) -> Option<f64> {
        wheel_params::get(self.params(), var)
            .or_else(|| inputs::get(&self.inputs, var))
            .or_else(|| states::get(&self.state, var))
            .or_else(|| outputs::get(&self.wheel.outputs(&self.state, &self.inputs), var))
            .or_else(|| derivatives::get(&self.wheel.derivatives(&self.state, &self.inputs), var))
    }

    fn check_real(&self, var: Var, value: f64) -> Result<(), ModelError> {
        self.with_real(var, value).map(|_| ())
    }

    #[inline]
    fn set_real(&mut self, var: Var, value: f64) -> Result<(), ModelError> {
        *self = self.with_real(var, value)?;
        Ok(())
    }

    // Outputs are evaluated at each read, and parameters checked when they are set (each
    // alone: no rule ties two of them): never dirty, always initialized, nothing to update.

    fn initialize(&mut self) -> Result<(), ModelError> {
        Ok(())
    }

    /// Integrates ω and the impulse over the step itself (see `RollingWheel::step`).
    fn do_step(&mut self, t: f64, h: f64, input_rates: &[f64]) -> Result<(), ModelError> {
        *self = self.advance(t, h, input_rates)?;
        Ok(())
    }

    fn continuous_states(&self, x: &mut [f64]) {
        if let [omega, impulse] = x {
            (*omega, *impulse) = (self.state.omega, self.state.impulse);
        }
    }

    fn set_continuous_states(&mut self, x: &[f64]) -> Result<(), ModelError> {
        let &[omega, impulse] = x else {
            return Err(format!("{} states given, 2 expected", x.len()));
        };
        let next = LandingWheel {
            state: SpinState { omega, impulse },
            ..*self
        };
        if let Some((what, value)) = next.out_of_range() {
            return Err(format!(
                "the states omega = {} rad/s, impulse = {} N s are out of range: they would make {what} = {value}, not a finite number",
                num(omega),
                num(impulse)
            ));
        }
        *self = next;
        Ok(())
    }

    fn derivatives(&self, dx: &mut [f64]) -> Result<(), ModelError> {
        let d = self.wheel.derivatives(&self.state, &self.inputs);
        if let [d_omega, d_impulse] = dx {
            (*d_omega, *d_impulse) = (d.d_omega, d.d_impulse);
        }
        Ok(())
    }

    // The wheel is autonomous: the time enters only through the states and inputs, so
    // fmi2SetTime has nothing to do (the default).

    fn directional_derivative(
        &mut self,
        unknowns: &[Var],
        knowns: &[Var],
        seed: &[f64],
        out: &mut [f64],
    ) -> Result<(), ModelError> {
        let partials = self.wheel.partials(&self.state, &self.inputs);
        for (value, &unknown) in out.iter_mut().zip(unknowns) {
            let mut d = 0.0;
            for (&known, &s) in knowns.iter().zip(seed) {
                d += self.partial(&partials, unknown, known)? * s;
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

    /// dy/dt at the communication point: the states move with their derivatives and the
    /// inputs with their input derivatives (0 where the master gave none).
    fn output_derivative(
        &mut self,
        var: Var,
        _order: i32,
        rates: &[f64],
    ) -> Result<f64, ModelError> {
        let name = var.name();
        if var.info().causality != Causality::Output {
            return Err(format!("{name} is not an output"));
        }
        let partials = self.wheel.partials(&self.state, &self.inputs);
        let d = self.wheel.derivatives(&self.state, &self.inputs);
        let movers = [
            (Var::VerticalLoad, rates[0]),
            (Var::ForwardSpeed, rates[1]),
            (Var::SideSpeed, rates[2]),
            (Var::Omega, d.d_omega),
            (Var::Impulse, d.d_impulse),
        ];
        let mut rate = 0.0;
        // Only what moves: a partial that does not exist (the slip angle's at rest) times a
        // known that does not move is no rate.
        for (known, speed) in movers.into_iter().filter(|(_, s)| *s != 0.0) {
            rate += self.partial(&partials, var, known)? * speed;
        }
        if rate.is_finite() {
            Ok(rate)
        } else {
            Err(format!(
                "the time derivative of {name} = {rate} is not finite here"
            ))
        }
    }
}
