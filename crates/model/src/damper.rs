//! The damper on the spring's axis DB of the stroke-driven gear: its law and its coefficients.
//!
//! With `Ldot = dL/dt = L' xdot` (L' = kappa_l r > 0 inside the travel, so Ldot has the sign of
//! the stroke rate) the damper force along DB, tension positive, is
//!
//! ```text
//! linear (viscous):  T_d = c Ldot
//! orifice:           T_d = c Ldot |Ldot|      (NACA Report 1154: oil through an orifice)
//! c = c_comp for Ldot >= 0 (compression), rebound_factor * c_comp for Ldot < 0 (extension)
//! ```
//!
//! with c_comp = c_d (linear) or c_q (orifice). `T_d` is homogeneous in xdot of degree 1 or 2
//! on each side, so its power is `T_d Ldot = (xdot dW/dxdot) / degree` of the vertical force's
//! damper share: what the campaigns' damperDissipation integrates.

use crate::params::{num, ParamError};

/// Which law the damper on the spring's axis follows.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum DamperLaw {
    /// Viscous, `c_d dL/dt` (default).
    #[default]
    Linear,
    /// Orifice, `c_q dL/dt |dL/dt|`.
    Orifice,
}

impl DamperLaw {
    /// The law of an integer parameter code (1 linear, 2 orifice).
    pub fn from_code(code: i32) -> Option<DamperLaw> {
        match code {
            1 => Some(DamperLaw::Linear),
            2 => Some(DamperLaw::Orifice),
            _ => None,
        }
    }

    /// The law of an integer parameter code, or why there is none.
    pub fn parse(code: i32) -> Result<DamperLaw, String> {
        DamperLaw::from_code(code).ok_or_else(|| {
            format!(
                "damperLaw = {code} must be 1 (linear, c_d dL/dt) or 2 (orifice, c_q dL/dt |dL/dt|)"
            )
        })
    }

    /// The integer parameter code: 1 linear, 2 orifice.
    pub fn code(self) -> i32 {
        match self {
            DamperLaw::Linear => 1,
            DamperLaw::Orifice => 2,
        }
    }

    /// Short lower-case name, for messages.
    pub fn name(self) -> &'static str {
        match self {
            DamperLaw::Linear => "linear",
            DamperLaw::Orifice => "orifice",
        }
    }

    /// The degree of the damper force in the stroke rate: 1 linear, 2 orifice. The damper's
    /// power is `xdot * damping / degree` (Euler's theorem on homogeneous functions).
    pub fn degree(self) -> f64 {
        match self {
            DamperLaw::Linear => 1.0,
            DamperLaw::Orifice => 2.0,
        }
    }
}

/// The largest rebound factor accepted: a rebound coefficient up to 100 times the compression
/// one. Real dampers stay within about 1-10; a larger number is most likely a coefficient typed
/// where the factor belongs.
pub const MAX_REBOUND_FACTOR: f64 = 100.0;

/// Checks the damper's three numbers.
pub(crate) fn check(c_d: f64, c_q: f64, rebound_factor: f64) -> Result<(), ParamError> {
    check_coefficient("c_d", c_d, "N s/m")?;
    check_coefficient("c_q", c_q, "N s2/m2")?;
    check_rebound_factor(rebound_factor)
}

pub(crate) fn check_coefficient(
    name: &'static str,
    value: f64,
    unit: &str,
) -> Result<(), ParamError> {
    if value.is_finite() && value >= 0.0 {
        Ok(())
    } else {
        Err(ParamError::new(
            name,
            format!(
                "{name} = {} {unit} must be zero or positive and finite",
                num(value)
            ),
        ))
    }
}

pub(crate) fn check_rebound_factor(value: f64) -> Result<(), ParamError> {
    if (0.0..=MAX_REBOUND_FACTOR).contains(&value) {
        Ok(())
    } else {
        Err(ParamError::new(
            "reboundFactor",
            format!(
                "reboundFactor = {} must be from 0 to {MAX_REBOUND_FACTOR}: the rebound (extension) coefficient is this factor times the compression one",
                num(value)
            ),
        ))
    }
}

/// The damper as the step uses it: the law and the coefficient of each side.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Damper {
    pub law: DamperLaw,
    /// c_d or c_q, for dL/dt >= 0.
    pub compression: f64,
    /// `rebound_factor * compression`, for dL/dt < 0 (with the factor 1, `compression` itself).
    pub rebound: f64,
}

impl Damper {
    pub fn new(law: DamperLaw, c_d: f64, c_q: f64, rebound_factor: f64) -> Damper {
        let compression = match law {
            DamperLaw::Linear => c_d,
            DamperLaw::Orifice => c_q,
        };
        Damper {
            law,
            compression,
            rebound: compression * rebound_factor,
        }
    }

    /// The coefficient of the side the stroke rate is on (0 and -0 count as compression).
    #[inline(always)]
    pub fn coefficient(&self, stroke_rate: f64) -> f64 {
        if stroke_rate < 0.0 {
            self.rebound
        } else {
            self.compression
        }
    }

    /// The damper force along DB and its slope `dT_d/dLdot`, at `L' = kappa_l r` and the
    /// stroke rate. The linear law's product is formed as `c kappa_l r xdot`, left to right.
    #[inline(always)]
    pub fn tension(&self, kappa_l: f64, r: f64, stroke_rate: f64) -> (f64, f64) {
        let c = self.coefficient(stroke_rate);
        match self.law {
            DamperLaw::Linear => (c * kappa_l * r * stroke_rate, c),
            DamperLaw::Orifice => {
                let rate = kappa_l * r * stroke_rate;
                let c_abs = c * rate.abs();
                (c_abs * rate, 2.0 * c_abs)
            }
        }
    }
}
