//! The drop-test rig: the smallest airframe, a rigid mass on the gear moving vertically.
//!
//! States z (m, height of the unloaded wheel's contact point above the ground) and v = dz/dt
//! (m/s), `m dv/dt = F_gear - m g (1 - lambda)`, z(0) = dropHeight, v(0) = -sinkSpeed. The gear
//! sees stroke = -z and strokeRate = -v. No tyre.

use crate::params::{num, positive_finite, ParamError};

/// Parameters of the rig, SI units.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RigParams {
    /// The mass on the gear, kg.
    pub mass: f64,
    /// Gravity, m/s^2.
    pub g: f64,
    /// Fraction of the weight the wing carries (lambda), -.
    pub lift_factor: f64,
    /// Downward speed at the start, m/s.
    pub sink_speed: f64,
    /// Height of the wheel above the ground at the start, m (0: touchdown at t = 0).
    pub drop_height: f64,
}

impl RigParams {
    /// The classic 40 kg drop at 2 m/s, no lift, from touchdown.
    pub const NOMINAL: RigParams = RigParams {
        mass: 40.0,
        g: 9.81,
        lift_factor: 0.0,
        sink_speed: 2.0,
        drop_height: 0.0,
    };

    pub fn validate(&self) -> Result<(), ParamError> {
        positive_finite("mass", self.mass, "kg")?;
        positive_finite("g", self.g, "m/s2")?;
        finite("liftFactor", self.lift_factor, "")?;
        finite("sinkSpeed", self.sink_speed, " m/s")?;
        finite("dropHeight", self.drop_height, " m")?;
        if self.drop_height < 0.0 {
            return Err(ParamError::new(
                "dropHeight",
                format!(
                    "dropHeight = {} m must not be negative: the wheel starts on or above the ground",
                    num(self.drop_height)
                ),
            ));
        }
        Ok(())
    }
}

fn finite(name: &'static str, value: f64, unit: &str) -> Result<(), ParamError> {
    if value.is_finite() {
        Ok(())
    } else {
        Err(ParamError::new(
            name,
            format!("{name} = {}{unit} must be finite", num(value)),
        ))
    }
}

/// The continuous states.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RigState {
    /// Height of the unloaded wheel's contact point above the ground, m.
    pub z: f64,
    /// dz/dt, m/s (negative while sinking).
    pub v: f64,
}

/// Their time derivatives (Model Exchange).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RigDerivatives {
    /// m/s
    pub dz_dt: f64,
    /// m/s^2
    pub dv_dt: f64,
}

/// The rig's outputs.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RigOutputs {
    /// -z, m: the gear's input.
    pub stroke: f64,
    /// -v, m/s: the gear's input.
    pub stroke_rate: f64,
    /// gearForce / (m g), -.
    pub load_factor: f64,
    /// `m v^2 / 2 + m g (1 - lambda) z`, J: with an undamped gear, this plus the gear's work is
    /// constant.
    pub energy: f64,
}

/// A validated rig.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DropRig {
    params: RigParams,
    /// g (1 - lambda), m/s^2: what is left of gravity once the wing has lifted.
    net_gravity: f64,
    inv_mass: f64,
}

impl DropRig {
    pub fn new(params: RigParams) -> Result<DropRig, ParamError> {
        params.validate()?;
        Ok(DropRig {
            params,
            net_gravity: params.g * (1.0 - params.lift_factor),
            inv_mass: 1.0 / params.mass,
        })
    }

    pub fn params(&self) -> &RigParams {
        &self.params
    }

    /// `g (1 - lambda)`, m/s^2.
    pub fn net_gravity(&self) -> f64 {
        self.net_gravity
    }

    /// z = dropHeight, v = -sinkSpeed.
    pub fn initial_state(&self) -> RigState {
        RigState {
            z: self.params.drop_height,
            v: -self.params.sink_speed,
        }
    }

    /// Sink speed at touchdown, `sqrt(v0^2 + 2 g (1 - lambda) d)`, m/s (after a free fall from
    /// the drop height; NaN if the mass never reaches the ground).
    pub fn touchdown_speed(&self) -> f64 {
        let v0 = self.params.sink_speed;
        (v0 * v0 + 2.0 * self.net_gravity * self.params.drop_height).sqrt()
    }

    /// Right-hand side under the gear force `force` (N, up positive).
    pub fn derivatives(&self, state: &RigState, force: f64) -> RigDerivatives {
        RigDerivatives {
            dz_dt: state.v,
            dv_dt: force * self.inv_mass - self.net_gravity,
        }
    }

    /// The state after a communication step of `h` s (h >= 0), under a gear force
    /// `force + force_rate * t` for t in [0, h] (N and N/s; force_rate = 0 is the zero-order
    /// hold, a master's input derivative gives the first-order hold).
    ///
    /// Exact, not an approximation: over the step the force is a known function of time, not of
    /// the state, so the acceleration `(force + force_rate t)/m - g (1 - lambda)` is a
    /// polynomial in t and so are its integrals v and z. Any integrator of order >= 3 would
    /// give the same result with more work; the only coupling error left is the master's hold
    /// of the force, not the rig's integration.
    pub fn step(&self, state: &RigState, h: f64, force: f64, force_rate: f64) -> RigState {
        let accel = force * self.inv_mass - self.net_gravity;
        let jerk = force_rate * self.inv_mass;
        RigState {
            z: state.z + h * (state.v + h * (accel / 2.0 + h * jerk / 6.0)),
            v: state.v + h * (accel + h * jerk / 2.0),
        }
    }

    /// Outputs at `state` under the gear force `force` (N).
    pub fn outputs(&self, state: &RigState, force: f64) -> RigOutputs {
        let m = self.params.mass;
        RigOutputs {
            stroke: -state.z,
            stroke_rate: -state.v,
            load_factor: force / (m * self.params.g),
            energy: 0.5 * m * state.v * state.v + m * self.net_gravity * state.z,
        }
    }
}
