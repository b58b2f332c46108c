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

use crate::vars::{Var, Variable};
use fmi2::fmustate::{StateReader, StateWriter};
use fmi2::{Model, ModelError};
use landing_gear_model::{DropRig, RigParams, RigState};

/// Nominal sizes of z (m) and v (m/s) for an integrator's error control: strokes
/// of a small gear are centimetres, sink speeds a few m/s.
pub const NOMINALS: [f64; 2] = [0.1, 1.0];

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DropTestRig {
    /// The validated parameters.
    rig: DropRig,
    state: RigState,
    /// gearForce, N (up positive).
    gear_force: f64,
    /// d(gearForce)/dt, N/s (fmi2SetRealInputDerivatives): 0, a force held over the
    /// step, until a master gives one; setting gearForce resets it to 0.
    gear_force_rate: f64,
}

/// A value as a modeller reads it: the shortest round-trip form, with an exponent
/// when very large or small (1e300, not three hundred digits).
fn num(x: f64) -> String {
    let m = x.abs();
    if !x.is_finite() || m == 0.0 || (1e-4..1e9).contains(&m) {
        format!("{x}")
    } else {
        format!("{x:e}")
    }
}

impl Default for DropTestRig {
    fn default() -> Self {
        DropTestRig::new()
    }
}

impl DropTestRig {
    /// The instantiated defaults: the start values of the modelDescription, at t = 0.
    pub fn new() -> DropTestRig {
        let params = RigParams {
            mass: Var::Mass.start_real(),
            g: Var::G.start_real(),
            lift_factor: Var::LiftFactor.start_real(),
            sink_speed: Var::SinkSpeed.start_real(),
            drop_height: Var::DropHeight.start_real(),
        };
        // A unit test proves the start values valid.
        let rig = DropRig::new(params).expect("the modelDescription's start values are valid");
        DropTestRig {
            state: rig.initial_state(),
            rig,
            gear_force: Var::GearForce.start_real(),
            gear_force_rate: 0.0,
        }
    }

    pub fn params(&self) -> &RigParams {
        self.rig.params()
    }

    pub fn state(&self) -> RigState {
        self.state
    }

    pub fn gear_force(&self) -> f64 {
        self.gear_force
    }

    pub fn gear_force_rate(&self) -> f64 {
        self.gear_force_rate
    }

    /// Every Real value the host can read, with its name.
    fn readable(&self) -> [(&'static str, f64); 6] {
        let o = self.rig.outputs(&self.state, self.gear_force);
        let d = self.rig.derivatives(&self.state, self.gear_force);
        [
            ("stroke", o.stroke),
            ("strokeRate", o.stroke_rate),
            ("loadFactor", o.load_factor),
            ("energy", o.energy),
            ("der(z)", d.dz_dt),
            ("der(v)", d.dv_dt),
        ]
    }

    /// The invariant: the first value that is not finite, if any. Parameters,
    /// states and the input are finite by their own checks.
    fn out_of_range(&self) -> Option<(&'static str, f64)> {
        self.readable().into_iter().find(|(_, x)| !x.is_finite())
    }

    /// `self` with a Real value stored, checked: the one place a set is decided,
    /// so that checking and storing cannot disagree.
    fn with_real(&self, var: Var, value: f64) -> Result<DropTestRig, ModelError> {
        let name = var.name();
        if !value.is_finite() {
            return Err(format!("{name} = {value} is not a finite number"));
        }
        let mut next = *self;
        match var {
            Var::Mass | Var::G | Var::LiftFactor | Var::SinkSpeed | Var::DropHeight => {
                let mut p = *self.rig.params();
                match var {
                    Var::Mass => p.mass = value,
                    Var::G => p.g = value,
                    Var::LiftFactor => p.lift_factor = value,
                    Var::SinkSpeed => p.sink_speed = value,
                    _ => p.drop_height = value,
                }
                next.rig = DropRig::new(p).map_err(|e| e.message)?;
                // The parameters are fixed: the layer takes them only before
                // fmi2ExitInitializationMode, where the states are still the initial ones.
                next.state = next.rig.initial_state();
            }
            Var::GearForce => (next.gear_force, next.gear_force_rate) = (value, 0.0),
            Var::Z
            | Var::DerZ
            | Var::V
            | Var::DerV
            | Var::Stroke
            | Var::StrokeRate
            | Var::LoadFactor
            | Var::Energy => return Err(format!("{name} cannot be set")),
        }
        if let Some((what, x)) = next.out_of_range() {
            return Err(format!(
                "{name} = {} is out of range: it would make {what} = {x}, not a finite number",
                num(value)
            ));
        }
        Ok(next)
    }

    /// The value of a Real variable at the current states and input.
    pub fn get_real(&self, var: Var) -> f64 {
        let p = self.rig.params();
        let o = self.rig.outputs(&self.state, self.gear_force);
        let d = || self.rig.derivatives(&self.state, self.gear_force);
        match var {
            Var::Mass => p.mass,
            Var::G => p.g,
            Var::LiftFactor => p.lift_factor,
            Var::SinkSpeed => p.sink_speed,
            Var::DropHeight => p.drop_height,
            Var::GearForce => self.gear_force,
            Var::Z => self.state.z,
            Var::DerZ => d().dz_dt,
            Var::V => self.state.v,
            Var::DerV => d().dv_dt,
            Var::Stroke => o.stroke,
            Var::StrokeRate => o.stroke_rate,
            Var::LoadFactor => o.load_factor,
            Var::Energy => o.energy,
        }
    }

    /// The state after a communication step of `h` s from `t`: exact for the
    /// gear force `gearForce + d(gearForce)/dt * s`, s in [0, h] (`DropRig::step`);
    /// gearForce ends the step at that line's end value.
    pub fn advance(&self, t: f64, h: f64) -> Result<DropTestRig, ModelError> {
        let next = DropTestRig {
            state: self
                .rig
                .step(&self.state, h, self.gear_force, self.gear_force_rate),
            gear_force: self.gear_force + self.gear_force_rate * h,
            ..*self
        };
        let bad = [
            ("z", next.state.z),
            ("v", next.state.v),
            ("gearForce", next.gear_force),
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
                num(self.gear_force_rate)
            )),
        }
    }

    /// d(unknown)/d(known) at the current point, for the outputs and the state
    /// derivatives with respect to gearForce and the states.
    fn partial(&self, unknown: Var, known: Var) -> Result<f64, ModelError> {
        let m = self.params().mass;
        let is_known = matches!(known, Var::GearForce | Var::Z | Var::V);
        let d = match (unknown, known) {
            (Var::Stroke, Var::Z) | (Var::StrokeRate, Var::V) => -1.0,
            (Var::LoadFactor, Var::GearForce) => 1.0 / (m * self.params().g),
            (Var::Energy, Var::Z) => m * self.rig.net_gravity(),
            (Var::Energy, Var::V) => m * self.state.v,
            (Var::DerZ, Var::V) => 1.0,
            (Var::DerV, Var::GearForce) => 1.0 / m,
            (
                Var::Stroke
                | Var::StrokeRate
                | Var::LoadFactor
                | Var::Energy
                | Var::DerZ
                | Var::DerV,
                _,
            ) if is_known => 0.0,
            (
                Var::Stroke
                | Var::StrokeRate
                | Var::LoadFactor
                | Var::Energy
                | Var::DerZ
                | Var::DerV,
                _,
            ) => {
                return Err(format!(
                    "{} cannot be a known: derivatives are with respect to gearForce and the states z and v",
                    known.name()
                ))
            }
            _ => {
                return Err(format!(
                    "{} is not an output or a state derivative",
                    unknown.name()
                ))
            }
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
    const STATE_VERSION: u16 = 1;

    fn new() -> DropTestRig {
        DropTestRig::new()
    }

    #[inline]
    fn get_real(&self, var: Var) -> Option<f64> {
        Some(DropTestRig::get_real(self, var))
    }

    fn check_real(&self, var: Var, value: f64) -> Result<(), ModelError> {
        self.with_real(var, value).map(|_| ())
    }

    #[inline]
    fn set_real(&mut self, var: Var, value: f64) -> Result<(), ModelError> {
        *self = self.with_real(var, value)?;
        Ok(())
    }

    /// Never: outputs are evaluated at each read.
    fn is_dirty(&self) -> bool {
        false
    }

    /// Always: parameters are checked when they are set, and outputs need no
    /// solve, so there is nothing left to do at fmi2ExitInitializationMode.
    fn is_initialized(&self) -> bool {
        true
    }

    fn initialize(&mut self) -> Result<(), ModelError> {
        Ok(())
    }

    fn update(&mut self) -> Result<(), ModelError> {
        Ok(())
    }

    /// Integrates z and v over the step itself, exactly for a gear force that
    /// is held (no input derivative) or linear (with one).
    fn do_step(&mut self, t: f64, h: f64) -> Result<(), ModelError> {
        *self = self.advance(t, h)?;
        Ok(())
    }

    fn continuous_states(&self, x: &mut [f64]) {
        if let [z, v] = x {
            (*z, *v) = (self.state.z, self.state.v);
        }
    }

    fn set_continuous_states(&mut self, x: &[f64]) -> Result<(), ModelError> {
        let &[z, v] = x else {
            return Err(format!("{} states given, 2 expected", x.len()));
        };
        let next = DropTestRig {
            state: RigState { z, v },
            ..*self
        };
        if let Some((what, value)) = next.out_of_range() {
            return Err(format!(
                "the states z = {} m, v = {} m/s are out of range: they would make {what} = {value}, not a finite number",
                num(z),
                num(v)
            ));
        }
        *self = next;
        Ok(())
    }

    fn derivatives(&self, dx: &mut [f64]) -> Result<(), ModelError> {
        let d = self.rig.derivatives(&self.state, self.gear_force);
        if let [dz, dv] = dx {
            (*dz, *dv) = (d.dz_dt, d.dv_dt);
        }
        Ok(())
    }

    fn nominals(&self, x: &mut [f64]) {
        x.copy_from_slice(&NOMINALS);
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

    fn set_input_derivative(&mut self, var: Var, order: i32, value: f64) -> Result<(), ModelError> {
        let name = var.name();
        if var != Var::GearForce {
            return Err(format!(
                "{name} is not an input: only gearForce has an input derivative"
            ));
        }
        if order != 1 {
            return Err(format!(
                "order {order} for gearForce: this FMU takes the first derivative only (a force linear over the step)"
            ));
        }
        if !value.is_finite() {
            return Err(format!(
                "the derivative of gearForce = {value} N/s is not a finite number"
            ));
        }
        self.gear_force_rate = value;
        Ok(())
    }

    /// dy/dt at the communication point: the states move with v and der(v), and
    /// gearForce with its input derivative (0 when the master gave none).
    fn output_derivative(&self, var: Var, order: i32) -> Result<f64, ModelError> {
        let name = var.name();
        if order != 1 {
            return Err(format!(
                "order {order} for {name}: maxOutputDerivativeOrder is 1"
            ));
        }
        let d = self.rig.derivatives(&self.state, self.gear_force);
        let p = self.params();
        let rate = match var {
            Var::Stroke => -d.dz_dt,
            Var::StrokeRate => -d.dv_dt,
            Var::LoadFactor => self.gear_force_rate / (p.mass * p.g),
            // d/dt (m v^2/2 + m g (1 - lambda) z) = v (m dv/dt + m g (1 - lambda)): the gear's power.
            Var::Energy => self.gear_force * self.state.v,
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

    /// Payload version 1: mass, g, liftFactor, sinkSpeed, dropHeight; z, v;
    /// gearForce, d(gearForce)/dt (nine f64, little-endian).
    fn write_state(&self, out: &mut Vec<u8>) {
        let p = self.params();
        for x in [
            p.mass,
            p.g,
            p.lift_factor,
            p.sink_speed,
            p.drop_height,
            self.state.z,
            self.state.v,
            self.gear_force,
            self.gear_force_rate,
        ] {
            out.put_f64(x);
        }
    }

    fn read_state(r: &mut StateReader) -> Result<DropTestRig, ModelError> {
        let [mass, g, lift_factor, sink_speed, drop_height, z, v, gear_force, gear_force_rate]: [f64;
            9] = std::array::from_fn(|_| r.f64());
        let rig = DropRig::new(RigParams {
            mass,
            g,
            lift_factor,
            sink_speed,
            drop_height,
        })
        .map_err(|e| format!("the serialized parameters are invalid: {e}"))?;
        for (name, x) in [
            ("z", z),
            ("v", v),
            ("gearForce", gear_force),
            ("d(gearForce)/dt", gear_force_rate),
        ] {
            if !x.is_finite() {
                return Err(format!("the serialized {name} = {x} is not finite"));
            }
        }
        let m = DropTestRig {
            rig,
            state: RigState { z, v },
            gear_force,
            gear_force_rate,
        };
        if let Some((what, x)) = m.out_of_range() {
            return Err(format!(
                "the serialized state is out of range: {what} = {x} is not a finite number"
            ));
        }
        Ok(m)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_start_values_are_the_nominal_drop() {
        let m = DropTestRig::new();
        assert_eq!(*m.params(), RigParams::NOMINAL);
        assert_eq!(m.state(), RigState { z: 0.0, v: -2.0 });
        assert_eq!(m.gear_force(), 0.0);
    }
}
