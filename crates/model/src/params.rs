//! Parameters, force-law selection and their validation.

use std::fmt;

use crate::geometry::Geometry;

/// Which load law relates the spring tension to the vertical load.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum ForceLaw {
    /// Virtual work: `W = T h / (3 L)`, height `h = |EF|` (default).
    #[default]
    Exact,
    /// The paper's eq. 8: `W = T a sin(alpha) / (2 L)`, height `X_m`.
    Paper,
}

impl ForceLaw {
    /// Maps the integer parameter code (1 exact, 2 paper) to a law.
    pub fn from_code(code: i32) -> Option<ForceLaw> {
        match code {
            1 => Some(ForceLaw::Exact),
            2 => Some(ForceLaw::Paper),
            _ => None,
        }
    }

    /// The law of an integer parameter code, or why there is none.
    pub fn parse(code: i32) -> Result<ForceLaw, String> {
        ForceLaw::from_code(code).ok_or_else(|| {
            format!("forceLaw = {code} must be 1 (exact, virtual work) or 2 (paper eq. 8)")
        })
    }

    /// The integer parameter code: 1 exact, 2 paper.
    pub fn code(self) -> i32 {
        match self {
            ForceLaw::Exact => 1,
            ForceLaw::Paper => 2,
        }
    }

    /// Short lower-case name, for messages and logs.
    pub fn name(self) -> &'static str {
        match self {
            ForceLaw::Exact => "exact",
            ForceLaw::Paper => "paper",
        }
    }
}

/// Gear parameters in SI units.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Params {
    /// Length of links DE and BF, m.
    pub a: f64,
    /// Length of links BC and AD, m.
    pub b: f64,
    /// Free length of the spring DB, m.
    pub l0: f64,
    /// Spring constant, N/m.
    pub k_s: f64,
    /// Load law.
    pub law: ForceLaw,
}

impl Params {
    /// Table 1 of the paper, with the exact load law.
    pub const NOMINAL: Params = Params {
        a: 0.2,
        b: 0.3,
        l0: 0.24,
        k_s: 1e5,
        law: ForceLaw::Exact,
    };

    /// Checks every rule under which [`crate::Gear::new`] can build a gear.
    pub fn validate(&self) -> Result<(), ParamError> {
        self.check_linkage()?;
        let (a, b, l0) = (self.a, self.b, self.l0);
        let (lower, upper) = (b - a / 2.0, b + a / 2.0);
        // The peak exists iff k_t < 0 with the links flat (alpha = 0); k_t is monotone below alpha0.
        let geo = Geometry::new(self);
        let kt_flat = geo.eval_trig(1.0, 0.0, 0.0).kt;
        if kt_flat.is_nan() || kt_flat >= 0.0 {
            let message = match self.law {
                ForceLaw::Exact => {
                    let q = 1.5 * a - b;
                    let limit = 3.0 * upper.powi(3) / (q * q + 3.0 * upper * upper);
                    format!(
                        "L0 = {} m must be less than 3 (b + a/2)^3 / ((3a/2 - b)^2 + 3 (b + a/2)^2) = {} m for the exact law: no snap-through peak before the links lie flat",
                        num(l0),
                        bound(limit)
                    )
                }
                ForceLaw::Paper => format!(
                    "L0 = {} m must be less than b + a/2 = {} m for the paper law: no snap-through peak before the links lie flat",
                    num(l0),
                    bound(upper)
                ),
            };
            return Err(ParamError::new("L0", message));
        }
        // The largest |W| on the branch is bounded by k_s times this length.
        let load_scale = self.k_s * (1.5 * a + b) * (1.0 + l0 / lower.max(f64::MIN_POSITIVE));
        if !load_scale.is_finite() {
            return Err(ParamError::new(
                "k_s",
                format!(
                    "k_s = {} N/m is too large for this geometry: the loads overflow",
                    num(self.k_s)
                ),
            ));
        }
        Ok(())
    }

    /// The rules every gear shares, load- or stroke-driven: positive finite lengths and k_s,
    /// a computable geometry, and an unloaded state `b - a/2 <= L0 <= b + a/2`.
    pub(crate) fn check_linkage(&self) -> Result<(), ParamError> {
        positive_finite("a", self.a, "m")?;
        positive_finite("b", self.b, "m")?;
        positive_finite("L0", self.l0, "m")?;
        positive_finite("k_s", self.k_s, "N/m")?;
        let (a, b, l0) = (self.a, self.b, self.l0);
        let half_a = a / 2.0;
        if b <= half_a {
            return Err(ParamError::new(
                "b",
                format!(
                    "b = {} m must be greater than a/2 = {} m: angle DBC (theta4) is undefined",
                    num(b),
                    bound(half_a)
                ),
            ));
        }
        // Products of the lengths must stay representable, or every formula turns NaN.
        let scale = [a * b, (b + half_a).powi(3), (1.5 * a + b).powi(2)];
        if scale.iter().any(|x| !x.is_normal()) {
            return Err(ParamError::new(
                "a",
                format!(
                    "a = {} m and b = {} m are outside the range that can be computed with (products of lengths overflow or underflow)",
                    num(a),
                    num(b)
                ),
            ));
        }
        let lower = b - half_a;
        if l0 < lower {
            return Err(ParamError::new(
                "L0",
                format!(
                    "L0 = {} m must be at least b - a/2 = {} m: the spring would be stretched even at full extension (alpha = 90 deg)",
                    num(l0),
                    bound(lower)
                ),
            ));
        }
        let upper = b + half_a;
        if l0 > upper {
            return Err(ParamError::new(
                "L0",
                format!(
                    "L0 = {} m must be at most b + a/2 = {} m: the spring could never stretch",
                    num(l0),
                    bound(upper)
                ),
            ));
        }
        Ok(())
    }
}

/// A rejected parameter set: which parameter, and why, in words a modeller understands.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ParamError {
    /// Name of the offending parameter as the FMUs spell it: `a`, `b`, `L0`, `k_s` (every
    /// gear), `c_d`, `k_stop` (the stroke-driven gear), `mass`, `g`, `liftFactor`, `sinkSpeed`,
    /// `dropHeight` (the drop-test rig), `inertia`, `rollingRadius`, `frictionMax`, ... (the
    /// landing wheel).
    pub parameter: &'static str,
    /// Full sentence naming the parameter, its value and the bound it breaks.
    pub message: String,
}

impl ParamError {
    pub(crate) fn new(parameter: &'static str, message: String) -> ParamError {
        ParamError { parameter, message }
    }
}

impl fmt::Display for ParamError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.message)
    }
}

impl std::error::Error for ParamError {}

pub(crate) fn positive_finite(
    name: &'static str,
    value: f64,
    unit: &str,
) -> Result<(), ParamError> {
    if value.is_finite() && value > 0.0 {
        Ok(())
    } else {
        Err(ParamError::new(
            name,
            format!("{name} = {} {unit} must be positive and finite", num(value)),
        ))
    }
}

/// A value as the user typed it: shortest round-trip form, exponent only when very large or small.
pub(crate) fn num(x: f64) -> String {
    let m = x.abs();
    if !x.is_finite() || m == 0.0 || (1e-4..1e9).contains(&m) {
        format!("{x}")
    } else {
        format!("{x:e}")
    }
}

/// A derived bound, rounded to 10 significant digits so `0.3 - 0.1` reads `0.2`.
pub(crate) fn bound(x: f64) -> String {
    let rounded = format!("{x:.9e}").parse::<f64>().unwrap_or(x);
    num(rounded)
}
