//! The Real inputs' first time derivatives (fmi2SetRealInputDerivatives), kept by
//! the layer for every model: over a Co-Simulation step the inputs move along them
//! (canInterpolateInputs), and the output derivatives follow from them. A model
//! sees the rates only where its physics needs them (`Model::do_step`,
//! `Model::output_derivative`).

use crate::model::{num, Model, ModelError};
use crate::vars::{Causality, VarInfo, VarType, Variable};

/// The Real inputs of a table, in declaration order: the order of the rates.
pub fn real_inputs<V: Variable>() -> impl Iterator<Item = &'static VarInfo<V>> {
    V::TABLE
        .iter()
        .filter(|v| v.ty == VarType::Real && v.causality == Causality::Input)
}

#[derive(Clone, Debug, PartialEq)]
pub struct InputRates {
    /// d(input)/dt per Real input, units of the input per second; 0: held.
    rates: Vec<f64>,
    /// Some rate is not 0: the step path tests this one flag.
    moving: bool,
}

impl InputRates {
    /// Every input held (no derivative given).
    pub fn held<V: Variable>() -> InputRates {
        InputRates {
            rates: vec![0.0; real_inputs::<V>().count()],
            moving: false,
        }
    }

    pub fn rates(&self) -> &[f64] {
        &self.rates
    }

    #[inline(always)]
    pub fn moving(&self) -> bool {
        self.moving
    }

    /// The host set `var`: a new segment of it, held until a derivative is given again.
    #[inline(always)]
    pub fn reset<V: Variable>(&mut self, var: V) {
        if self.moving {
            if let Some(i) = real_inputs::<V>().position(|v| v.var == var) {
                self.rates[i] = 0.0;
                self.moving = self.rates.iter().any(|&r| r != 0.0);
            }
        }
    }

    /// fmi2SetRealInputDerivatives for one input: the first derivative, finite.
    pub fn set<V: Variable>(&mut self, var: V, order: i32, rate: f64) -> Result<(), ModelError> {
        let name = var.name();
        let Some(i) = real_inputs::<V>().position(|v| v.var == var) else {
            let inputs: Vec<&str> = real_inputs::<V>().map(|v| v.name).collect();
            let have = match inputs.len() {
                1 => "has an input derivative",
                _ => "have input derivatives",
            };
            return Err(format!(
                "{name} is not an input: only {} {have}",
                inputs.join(" and ")
            ));
        };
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
        self.rates[i] = rate;
        self.moving = self.rates.iter().any(|&r| r != 0.0);
        Ok(())
    }

    /// Moves each input along its rate to the end of a step of `h` s, `x + h r`: all
    /// or nothing, each value checked as the API checks a set.
    #[inline(never)]
    pub fn extrapolate<M: Model>(&self, model: &mut M, h: f64) -> Result<(), ModelError> {
        let moved = || {
            real_inputs::<M::Var>()
                .zip(&self.rates)
                .filter(|(_, &r)| r != 0.0)
                .map(|(v, &r)| (v, r, model_value(model, v) + h * r))
        };
        for (v, r, x) in moved() {
            let refused = |why: String| {
                format!(
                    "{} extrapolated over the step of {h} s with its derivative {} becomes {}: {why}",
                    v.name,
                    num(r),
                    num(x)
                )
            };
            v.admit_real(x).map_err(refused)?;
            model.check_real(v.var, x).map_err(refused)?;
        }
        let next: Vec<_> = moved().map(|(v, _, x)| (v.var, x)).collect();
        for (var, x) in next {
            model.set_real(var, x)?;
        }
        Ok(())
    }
}

fn model_value<M: Model>(model: &M, v: &VarInfo<M::Var>) -> f64 {
    model.get_real(v.var).unwrap_or(f64::NAN)
}
