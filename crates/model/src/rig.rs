//! The drop-test rig: the smallest airframe, a rigid mass on the gear moving vertically.
//!
//! States z (m, height of the unloaded wheel's contact point above the ground) and v = dz/dt
//! (m/s), `m dv/dt = F_gear - m g (1 - lambda)`, z(0) = dropHeight, v(0) = -sinkSpeed. The gear
//! sees stroke = -z and strokeRate = -v.
//!
//! With a [`Wheel`] of mass m2 > 0 it is the two-mass drop test: the gear is the strut between
//! m1 and the wheel, and a one-sided tyre between the wheel and the ground. The wheel's states
//! zw (height, 0 with the tyre just touching) and vw, `m2 dvw/dt = F_t - F_gear - m2 g`,
//! `F_t = max(0, k_t d + c_t dd/dt)` for the deflection d = -zw > 0; the gear sees
//! stroke = zw - z and strokeRate = vw - v. The carriage m1 (`mass`) and the wheel m2 together
//! are the dropped weight `(m1 + m2) g`, and the lift device carries `lambda (m1 + m2) g`, acting
//! on the carriage: `m1 dv/dt = F_gear - m1 g + lambda (m1 + m2) g`.

use crate::params::{num, positive_finite, ParamError};

/// Parameters of the rig, SI units.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RigParams {
    /// The mass on the gear, kg: with a wheel, the carriage m1 (the wheel's m2 is dropped with it).
    pub mass: f64,
    /// Gravity, m/s^2.
    pub g: f64,
    /// Fraction lambda of the dropped weight `(mass + wheel mass) g` that the lift device carries,
    /// acting on the mass, -.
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
        if !(0.0..=1.0).contains(&self.lift_factor) {
            return Err(ParamError::new(
                "liftFactor",
                format!(
                    "liftFactor = {} must be between 0 (no lift) and 1 (the wing carries the whole weight)",
                    num(self.lift_factor)
                ),
            ));
        }
        if self.sink_speed < 0.0 {
            return Err(ParamError::new(
                "sinkSpeed",
                format!(
                    "sinkSpeed = {} m/s must not be negative: the mass is released moving down or at rest",
                    num(self.sink_speed)
                ),
            ));
        }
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

/// The wheel, tyre and axle under the strut (the unsprung mass). `mass = 0` is the single-mass
/// rig: the gear's wheel is massless and stands on rigid ground.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Wheel {
    /// m2, kg (>= 0).
    pub mass: f64,
    /// k_t, N/m (> 0 when mass > 0).
    pub tyre_stiffness: f64,
    /// c_t, N s/m (>= 0).
    pub tyre_damping: f64,
}

impl Wheel {
    /// No wheel: the single-mass rig (the tyre's defaults, unused).
    pub const NONE: Wheel = Wheel {
        mass: 0.0,
        tyre_stiffness: 1.5e5,
        tyre_damping: 0.0,
    };

    /// The example wheel of a 40 kg UAV's main gear: 1 kg on a 1.5e5 N/m tyre, undamped.
    pub const EXAMPLE: Wheel = Wheel {
        mass: 1.0,
        tyre_stiffness: 1.5e5,
        tyre_damping: 0.0,
    };

    /// Every rule, including the one between the parameters: a wheel needs a tyre.
    pub fn validate(&self) -> Result<(), ParamError> {
        self.check_each()?;
        if self.mass > 0.0 && self.tyre_stiffness <= 0.0 {
            return Err(ParamError::new(
                "tyreStiffness",
                format!(
                    "tyreStiffness = {} N/m must be positive with wheelMass = {} kg: a wheel needs a tyre to stand on",
                    num(self.tyre_stiffness),
                    num(self.mass)
                ),
            ));
        }
        Ok(())
    }

    /// The rules of each parameter alone (an FMU checks these where a value is set, and the
    /// rule between them once all are set).
    pub fn check_each(&self) -> Result<(), ParamError> {
        for (name, value, unit) in [
            ("wheelMass", self.mass, " kg"),
            ("tyreStiffness", self.tyre_stiffness, " N/m"),
            ("tyreDamping", self.tyre_damping, " N s/m"),
        ] {
            finite(name, value, unit)?;
        }
        if self.mass < 0.0 {
            return Err(ParamError::new(
                "wheelMass",
                format!(
                    "wheelMass = {} kg must be zero (no wheel) or positive",
                    num(self.mass)
                ),
            ));
        }
        if self.tyre_damping < 0.0 {
            return Err(ParamError::new(
                "tyreDamping",
                format!(
                    "tyreDamping = {} N s/m must be zero or positive",
                    num(self.tyre_damping)
                ),
            ));
        }
        Ok(())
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

/// The wheel's states (two-mass rig; both 0 and unused without a wheel).
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct WheelState {
    /// Height of the wheel, 0 with the tyre just touching the ground, m.
    pub z: f64,
    /// dz/dt, m/s.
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
    /// `m v^2 / 2 + (m g - L) z` with L the lift force, plus with a wheel `m2 vw^2 / 2 + m2 g zw`
    /// and the tyre's `k_t d^2 / 2`, J: with an undamped gear and tyre, this plus the gear's work
    /// is constant. Without a wheel `m g - L = m g (1 - lambda)`.
    pub energy: f64,
    /// The ground reaction on the tyre, N: F_t, or the gear force without a wheel.
    pub tyre_force: f64,
    /// The tyre deflection d = -zw, m (0 without a wheel; negative in the air).
    pub tyre_deflection: f64,
    /// The regulations' limit inertia load factor with the lift applied mechanically,
    /// `(gearForce + L) / (m g)` with the lift force `L = lambda (m + m2) g`: the mass's
    /// deceleration in g plus 1; `gearForce / (m g) + lambda` without a wheel, -.
    pub inertia_load_factor: f64,
    /// The ground reaction in dropped weights, `tyreForce / ((m + m2) g)`; without a wheel
    /// `gearForce / (m g)`, -.
    pub ground_load_factor: f64,
}

/// A validated rig.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DropRig {
    params: RigParams,
    wheel: Wheel,
    /// g - L / m, m/s^2: what is left of gravity on the mass once the lift L acts on it;
    /// `g (1 - lambda)` without a wheel.
    net_gravity: f64,
    /// The lift force `lambda (m + m2) g`, N (with a wheel; 0 and unused without one).
    lift_force: f64,
    inv_mass: f64,
}

impl DropRig {
    /// The single-mass rig.
    pub fn new(params: RigParams) -> Result<DropRig, ParamError> {
        DropRig::with_wheel(params, Wheel::NONE)
    }

    /// The rig with a wheel (two-mass drop test when `wheel.mass > 0`).
    pub fn with_wheel(params: RigParams, wheel: Wheel) -> Result<DropRig, ParamError> {
        params.validate()?;
        wheel.validate()?;
        let RigParams {
            mass,
            g,
            lift_factor,
            ..
        } = params;
        // Without a wheel the single-mass rig's own expression, bit for bit.
        let (net_gravity, lift_force) = if wheel.mass > 0.0 {
            let lift_force = lift_factor * (mass + wheel.mass) * g;
            (g - lift_force / mass, lift_force)
        } else {
            (g * (1.0 - lift_factor), 0.0)
        };
        Ok(DropRig {
            params,
            wheel,
            net_gravity,
            lift_force,
            inv_mass: 1.0 / mass,
        })
    }

    pub fn params(&self) -> &RigParams {
        &self.params
    }

    pub fn wheel(&self) -> &Wheel {
        &self.wheel
    }

    /// A wheel of its own (m2 > 0): the two-mass rig.
    pub fn has_wheel(&self) -> bool {
        self.wheel.mass > 0.0
    }

    /// The wheel starts with the mass, zw = dropHeight, vw = -sinkSpeed; without a wheel 0, 0.
    pub fn initial_wheel_state(&self) -> WheelState {
        if self.has_wheel() {
            WheelState {
                z: self.params.drop_height,
                v: -self.params.sink_speed,
            }
        } else {
            WheelState::default()
        }
    }

    /// The tyre force F_t (N, >= 0) at the wheel's state: one-sided.
    pub fn tyre_force(&self, wheel: &WheelState) -> f64 {
        let deflection = -wheel.z;
        if !self.has_wheel() || deflection <= 0.0 {
            return 0.0;
        }
        let f = self.wheel.tyre_stiffness * deflection - self.wheel.tyre_damping * wheel.v;
        f.max(0.0)
    }

    /// The wheel's right-hand side under the gear force `force` (N, pushing the wheel down);
    /// zero without a wheel.
    pub fn wheel_derivatives(&self, wheel: &WheelState, force: f64) -> RigDerivatives {
        if !self.has_wheel() {
            return RigDerivatives {
                dz_dt: 0.0,
                dv_dt: 0.0,
            };
        }
        RigDerivatives {
            dz_dt: wheel.v,
            dv_dt: (self.tyre_force(wheel) - force) / self.wheel.mass - self.params.g,
        }
    }

    /// The wheel after a communication step of `h` s under the gear force
    /// `force + force_rate t`: classic Runge-Kutta in substeps that resolve the tyre
    /// (`omega h_sub <= 0.02`, omega = sqrt(k_t/m2) + c_t/m2), so that what is left is the
    /// master's hold of the force, as for the mass. Unchanged without a wheel.
    pub fn wheel_step(
        &self,
        wheel: &WheelState,
        h: f64,
        force: f64,
        force_rate: f64,
    ) -> WheelState {
        if !self.has_wheel() {
            return *wheel;
        }
        let Wheel {
            mass,
            tyre_stiffness,
            tyre_damping,
        } = self.wheel;
        let omega = (tyre_stiffness / mass).sqrt() + tyre_damping / mass;
        let n = (h * omega / 0.02).ceil().clamp(1.0, 1e6);
        let dt = h / n;
        let accel =
            |t: f64, s: &WheelState| self.wheel_derivatives(s, force + force_rate * t).dv_dt;
        let mut s = *wheel;
        for i in 0..n as u32 {
            let t = dt * f64::from(i);
            let k1 = (s.v, accel(t, &s));
            let s2 = WheelState {
                z: s.z + 0.5 * dt * k1.0,
                v: s.v + 0.5 * dt * k1.1,
            };
            let k2 = (s2.v, accel(t + 0.5 * dt, &s2));
            let s3 = WheelState {
                z: s.z + 0.5 * dt * k2.0,
                v: s.v + 0.5 * dt * k2.1,
            };
            let k3 = (s3.v, accel(t + 0.5 * dt, &s3));
            let s4 = WheelState {
                z: s.z + dt * k3.0,
                v: s.v + dt * k3.1,
            };
            let k4 = (s4.v, accel(t + dt, &s4));
            s = WheelState {
                z: s.z + dt / 6.0 * (k1.0 + 2.0 * k2.0 + 2.0 * k3.0 + k4.0),
                v: s.v + dt / 6.0 * (k1.1 + 2.0 * k2.1 + 2.0 * k3.1 + k4.1),
            };
        }
        s
    }

    /// What is left of gravity on the mass under the lift, m/s^2: `g (1 - lambda)` without a
    /// wheel, `g - lambda (m + m2) g / m` with one.
    pub fn net_gravity(&self) -> f64 {
        self.net_gravity
    }

    /// The dropped weight `(m + m2) g`, N: the mass and the wheel.
    pub fn dropped_weight(&self) -> f64 {
        (self.params.mass + self.wheel.mass) * self.params.g
    }

    /// z = dropHeight, v = -sinkSpeed.
    pub fn initial_state(&self) -> RigState {
        RigState {
            z: self.params.drop_height,
            v: -self.params.sink_speed,
        }
    }

    /// Sink speed at touchdown, `sqrt(v0^2 + 2 g (1 - lambda) d)`, m/s (after a free fall from
    /// the drop height; NaN if the mass never reaches the ground). With a wheel, the speed of
    /// the mass and the wheel falling together (the wheel hanging on the strut's top-out stop),
    /// whose net acceleration is also `g (1 - lambda)`.
    pub fn touchdown_speed(&self) -> f64 {
        let v0 = self.params.sink_speed;
        let descent = self.params.g * (1.0 - self.params.lift_factor);
        (v0 * v0 + 2.0 * descent * self.params.drop_height).sqrt()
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

    /// Outputs at `state` (and the wheel's, unused without a wheel) under the gear force
    /// `force` (N).
    pub fn outputs(&self, state: &RigState, wheel: &WheelState, force: f64) -> RigOutputs {
        let m = self.params.mass;
        let load_factor = force / (m * self.params.g);
        let energy = 0.5 * m * state.v * state.v + m * self.net_gravity * state.z;
        if !self.has_wheel() {
            return RigOutputs {
                stroke: -state.z,
                stroke_rate: -state.v,
                load_factor,
                energy,
                tyre_force: force,
                tyre_deflection: 0.0,
                inertia_load_factor: load_factor + self.params.lift_factor,
                ground_load_factor: load_factor,
            };
        }
        let tyre_force = self.tyre_force(wheel);
        let m2 = self.wheel.mass;
        let deflection = -wheel.z;
        let tyre_energy = if deflection > 0.0 {
            0.5 * self.wheel.tyre_stiffness * deflection * deflection
        } else {
            0.0
        };
        RigOutputs {
            stroke: wheel.z - state.z,
            stroke_rate: wheel.v - state.v,
            load_factor,
            energy: energy
                + 0.5 * m2 * wheel.v * wheel.v
                + m2 * self.params.g * wheel.z
                + tyre_energy,
            tyre_force,
            tyre_deflection: deflection,
            inertia_load_factor: (force + self.lift_force) / (m * self.params.g),
            ground_load_factor: tyre_force / self.dropped_weight(),
        }
    }
}
