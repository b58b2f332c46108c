//! The gear driven by its stroke: the force element an airframe model couples to.
//!
//! The same linkage and load laws as [`crate::Gear`], solved the other way: the stroke
//! `x = H0 - H` (H the law's height: `h = |EF|` for the exact law, `X_m` for eq. 8) fixes the
//! configuration in closed form. Both laws have the same structure, with law constants
//! `kappa_l`, `kappa_g` and `d0` (the height with the links flat):
//!
//! ```text
//! L^2 - L0^2 = kappa_l (H0^2 - H^2) = kappa_l x (H0 + H)      so  L' = dL/dx = kappa_l H/L
//! W = T g,   g = kappa_g H/L,   T = k_s (L - L0) + T_d,   T_d = c_d L' xdot (linear damper)
//! H^2 = d0^2 + den sin^2(alpha) = sum^2 - den cos^2(alpha),   den = sum^2 - d0^2, sum = 3a/2 + b
//! exact law:  kappa_l = kappa_g = 1/3,              d0 = |3a/2 - b|, den = 6ab
//! eq. 8:      kappa_l = 2ab/sum^2, kappa_g = a/(2 sum), d0 = 0,        den = sum^2
//! ```
//!
//! With `r = H/L` every output and derivative is a rational function of r, L and x:
//! `r' = -(1 + kappa_l r^2)/L`, `r'' = -3 kappa_l r r'/L`. One evaluation is one square root
//! for L, two for sin and cos of alpha and two arctangents for the angles (`atan.rs`: a
//! rational approximation, a third of the cost of libm's); no iteration. The damper force T_d
//! along DB is linear or orifice (`damper.rs`), with its own coefficient on rebound.
//! See `docs/model.md`, "Stroke-driven gear".

use std::f64::consts::PI;

use crate::atan::atan2_first_quadrant;
use crate::damper::{self, Damper, DamperLaw};
use crate::geometry::Geometry;
use crate::loads::{MemberLoads, Members};
use crate::params::{bound, num, positive_finite, ForceLaw, ParamError, Params};

/// Parameters of the stroke-driven gear, SI units.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct StrokeParams {
    /// Length of links DE and BF, m.
    pub a: f64,
    /// Length of links BC and AD, m.
    pub b: f64,
    /// Free length of the spring DB, m.
    pub l0: f64,
    /// Spring constant, N/m.
    pub k_s: f64,
    /// Viscous damper on the spring axis DB (coil-over), N s/m; 0: no damper. Used by the
    /// linear damper law only.
    pub c_d: f64,
    /// Stiffness of the stop beyond the end of travel, N/m.
    pub k_stop: f64,
    /// Load law.
    pub law: ForceLaw,
    /// Damper law: linear (`c_d dL/dt`) or orifice (`c_q dL/dt |dL/dt|`).
    pub damper_law: DamperLaw,
    /// Orifice coefficient in compression, N s^2/m^2; used by the orifice law only.
    pub c_q: f64,
    /// The damper's coefficient in extension (dL/dt < 0) over the one in compression, under
    /// either law; 1: the same both ways.
    pub rebound_factor: f64,
}

impl StrokeParams {
    /// Table 1 of the paper (exact law), no damper, a 1e7 N/m stop.
    pub const NOMINAL: StrokeParams = StrokeParams {
        a: 0.2,
        b: 0.3,
        l0: 0.24,
        k_s: 1e5,
        c_d: 0.0,
        k_stop: 1e7,
        law: ForceLaw::Exact,
        damper_law: DamperLaw::Linear,
        c_q: 0.0,
        rebound_factor: 1.0,
    };

    /// The linkage part, as the load-driven gear takes it.
    pub fn linkage(&self) -> Params {
        Params {
            a: self.a,
            b: self.b,
            l0: self.l0,
            k_s: self.k_s,
            law: self.law,
        }
    }

    /// Checks every rule under which [`StrokeGear::new`] can build a gear. Unlike the
    /// load-driven gear, a gear with no snap-through peak before the links lie flat is valid.
    pub fn validate(&self) -> Result<(), ParamError> {
        self.linkage().check_linkage()?;
        let upper = self.b + self.a / 2.0;
        if self.l0 >= upper {
            return Err(ParamError::new(
                "L0",
                format!(
                    "L0 = {} m must be less than b + a/2 = {} m: the links would lie flat unloaded, leaving no travel",
                    num(self.l0),
                    bound(upper)
                ),
            ));
        }
        damper::check(self.c_d, self.c_q, self.rebound_factor)?;
        positive_finite("k_stop", self.k_stop, "N/m")
    }

    fn damper(&self) -> Damper {
        Damper::new(self.damper_law, self.c_d, self.c_q, self.rebound_factor)
    }
}

/// Everything the gear outputs for one stroke and stroke rate.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct StrokeOutputs {
    /// Vertical force on the airframe, up positive, `max(0, W)` (the ground only pushes), N.
    pub force: f64,
    /// `d force / d stroke`, negative past the peak, N/m.
    pub stiffness: f64,
    /// `d force / d strokeRate`, N s/m (the orifice law's grows with |strokeRate|).
    pub damping: f64,
    /// Angle of DE and BF to the horizontal, rad.
    pub alpha: f64,
    /// `pi - alpha`, rad.
    pub beta: f64,
    /// Spring inclination, rad.
    pub theta3: f64,
    /// Angle DBC, rad.
    pub theta4: f64,
    /// Height of the law (`h = |EF|` exact, `X_m` eq. 8), m.
    pub height: f64,
    /// Spring length `L = |DB|`, m.
    pub spring_length: f64,
    /// Spring tension `k_s (L - L0)`, N.
    pub spring_force: f64,
    /// Damper force along DB, N (tension positive): `c dL/dt` (linear) or `c dL/dt |dL/dt|`
    /// (orifice), c the compression coefficient or, for dL/dt < 0, the rebound one.
    pub damper_force: f64,
    /// The wheel touches the ground: stroke > 0 and W > 0 (beyond the travel: always). As a
    /// strut ([`StrokeGear::with_strut_only`]): the force is not 0.
    pub contact: bool,
    /// Past the snap-through peak: stroke > strokeAtCapacity (never set without an interior peak).
    pub snap_through: bool,
    /// Beyond the end of travel, on the stop: stroke > travel.
    pub bottomed: bool,
}

/// Partial derivatives of one output.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct StrokePartial {
    /// per m of stroke
    pub stroke: f64,
    /// per m/s of stroke rate
    pub stroke_rate: f64,
    /// per N/m of k_s
    pub k_s: f64,
    /// per N s/m of c_d
    pub c_d: f64,
    /// per N s^2/m^2 of c_q
    pub c_q: f64,
    /// per unit of the rebound factor
    pub rebound_factor: f64,
}

/// Partial derivatives of every Real output and calculated parameter. A non-finite entry is a
/// derivative that is unbounded there (an angle at full extension, alpha = 90 deg, or at the
/// end of travel of an exact-law gear with b != 1.5a, where h is flat in alpha): the FMI layer
/// reports an error rather than return it.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct StrokePartials {
    pub force: StrokePartial,
    pub stiffness: StrokePartial,
    pub damping: StrokePartial,
    pub alpha: StrokePartial,
    pub beta: StrokePartial,
    pub theta3: StrokePartial,
    pub theta4: StrokePartial,
    pub height: StrokePartial,
    pub spring_length: StrokePartial,
    pub spring_force: StrokePartial,
    pub damper_force: StrokePartial,
    pub capacity: StrokePartial,
    pub stroke_at_capacity: StrokePartial,
    pub travel: StrokePartial,
}

/// Model Exchange event indicators, m: each crosses zero where its flag changes, and the flag
/// is set exactly when the indicator is positive.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StrokeIndicators {
    /// `stroke`: contact.
    pub contact: f64,
    /// `stroke - strokeAtCapacity`: snapThrough; the constant -1 for a gear with no interior
    /// peak, which never snaps through.
    pub snap_through: f64,
    /// `stroke - travel`: bottomed.
    pub bottomed: f64,
}

impl StrokeIndicators {
    /// In the order contact, snapThrough, bottomed.
    pub fn to_array(self) -> [f64; 3] {
        [self.contact, self.snap_through, self.bottomed]
    }
}

/// Where a stroke puts the gear.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Regime {
    /// stroke <= 0: the wheel is off the ground, the linkage unloaded.
    Free,
    /// 0 < stroke <= travel: the linkage carries the load.
    Linkage,
    /// stroke > travel: the linkage is frozen at the end of travel, the stop carries the rest.
    Bottomed,
}

/// The configuration at one stroke inside the travel, before the damper and the forces.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Linkage {
    height: f64,
    length: f64,
    /// `L - L0`, m.
    extension: f64,
    /// `H / L`.
    r: f64,
    /// `dr/dx`, 1/m.
    r_x: f64,
    sin: f64,
    cos: f64,
}

/// The law's constants (see the module documentation).
#[derive(Clone, Copy, Debug, PartialEq)]
struct Law {
    kappa_l: f64,
    kappa_g: f64,
    /// Height with the links flat (alpha = 0), m.
    d0: f64,
    /// `sum^2 - d0^2`, m^2.
    den: f64,
}

/// The damper's terms of [`StrokeGear::partials`] at one stroke and rate: `T_d` along DB,
/// its stroke derivatives over kappa_l, the derivatives of W in the rate, of the damper force,
/// and of force, stiffness, damping and damper force per unit of the side's coefficient.
#[derive(Clone, Copy, Debug)]
struct DamperShare {
    tension: f64,
    tension_x: f64,
    tension_xx: f64,
    w_v: f64,
    w_xv: f64,
    w_vv: f64,
    damper_force_x: f64,
    damper_force_v: f64,
    per_c: [f64; 4],
}

/// A validated stroke-driven gear, with its unloaded state, end of travel and capacity cached.
/// Cheap to copy.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StrokeGear {
    params: StrokeParams,
    law: Law,
    damper: Damper,
    /// 3a/2 + b, m.
    sum: f64,
    /// b + a/2 and b - a/2, m.
    bp: f64,
    bm: f64,
    inv_den: f64,
    /// `sum - H0`, formed without cancellation, m.
    sum_minus_h0: f64,
    /// Unloaded height H0, m.
    height0: f64,
    travel: f64,
    /// The linkage at the end of travel (x = travel).
    end: Linkage,
    /// Interior snap-through peak, if any.
    peak: Option<f64>,
    /// Largest static force over the travel / k_s, m.
    capacity_n: f64,
    stroke_at_capacity: f64,
    /// Outputs with the wheel off the ground (the unloaded configuration).
    free: StrokeOutputs,
    /// The strut between an airframe and a wheel of its own (see [`StrokeGear::with_strut_only`]).
    strut_only: bool,
}

impl StrokeGear {
    /// Validates the parameters and finds the unloaded state, the end of travel and the
    /// capacity (bisection for the peak: once per gear, not per step).
    pub fn new(params: StrokeParams) -> Result<StrokeGear, ParamError> {
        params.validate()?;
        let (a, b) = (params.a, params.b);
        let sum = 1.5 * a + b;
        let law = match params.law {
            ForceLaw::Exact => {
                let diff = (1.5 * a - b).abs();
                // b = 1.5a as typed (0.2 and 0.3) leaves an ulp of 3a/2 - b: the user's gear
                // has E above F, so its flat height is 0 and every derivative stays finite.
                let d0 = if diff <= 8.0 * f64::EPSILON * sum {
                    0.0
                } else {
                    diff
                };
                Law {
                    kappa_l: 1.0 / 3.0,
                    kappa_g: 1.0 / 3.0,
                    d0,
                    den: 6.0 * a * b,
                }
            }
            ForceLaw::Paper => Law {
                kappa_l: 2.0 * a * b / (sum * sum),
                kappa_g: a / (2.0 * sum),
                d0: 0.0,
                den: sum * sum,
            },
        };
        let (c2_0, s2_0) = Geometry::new(&params.linkage()).unloaded_trig();
        let height0 = (law.d0 * law.d0 + law.den * s2_0).sqrt();
        let (s0, c0) = (s2_0.sqrt(), c2_0.sqrt());
        let (bp, bm) = (b + a / 2.0, b - a / 2.0);
        let alpha0 = atan2_first_quadrant(s0, c0);
        let theta3_0 = atan2_first_quadrant(bm * s0, bp * c0);
        let mut gear = StrokeGear {
            params,
            law,
            damper: params.damper(),
            sum,
            bp,
            bm,
            inv_den: 1.0 / law.den,
            sum_minus_h0: law.den * c2_0 / (sum + height0),
            height0,
            travel: height0 - law.d0,
            end: Linkage {
                height: 0.0,
                length: 0.0,
                extension: 0.0,
                r: 0.0,
                r_x: 0.0,
                sin: 0.0,
                cos: 1.0,
            },
            peak: None,
            capacity_n: 0.0,
            stroke_at_capacity: 0.0,
            free: StrokeOutputs {
                force: 0.0,
                stiffness: 0.0,
                damping: 0.0,
                alpha: alpha0,
                beta: PI - alpha0,
                theta3: theta3_0,
                theta4: alpha0 - theta3_0,
                height: height0,
                spring_length: params.l0,
                spring_force: 0.0,
                damper_force: 0.0,
                contact: false,
                snap_through: false,
                bottomed: false,
            },
            strut_only: false,
        };
        // A guard: L0 < b + a/2 leaves some travel, unless rounding takes it.
        if gear.travel <= 0.0 || gear.travel.is_nan() {
            return Err(ParamError::new(
                "L0",
                format!(
                    "L0 = {} m is too close to b + a/2 = {} m: the links lie flat unloaded, leaving no travel",
                    num(params.l0),
                    bound(bp)
                ),
            ));
        }
        gear.end = gear.linkage_at(gear.travel);
        gear.find_capacity();
        let sane = [gear.height0, gear.capacity(), gear.end.length]
            .iter()
            .all(|v| v.is_finite());
        if sane {
            Ok(gear)
        } else {
            Err(ParamError::new(
                "k_s",
                format!(
                    "a = {} m, b = {} m, L0 = {} m, k_s = {} N/m: the forces of this gear overflow or cannot be computed",
                    num(a),
                    num(b),
                    num(params.l0),
                    num(params.k_s)
                ),
            ))
        }
    }

    pub fn params(&self) -> &StrokeParams {
        &self.params
    }

    /// The same gear with another spring constant (tunable): nothing is re-solved, the peak's
    /// stroke does not depend on k_s and the forces are linear in it.
    pub fn with_spring_constant(&self, k_s: f64) -> Result<StrokeGear, ParamError> {
        positive_finite("k_s", k_s, "N/m")?;
        let gear = StrokeGear {
            params: StrokeParams { k_s, ..self.params },
            ..*self
        };
        if gear.capacity().is_finite() {
            Ok(gear)
        } else {
            Err(ParamError::new(
                "k_s",
                format!(
                    "k_s = {} N/m is too large for this geometry: the forces overflow",
                    num(k_s)
                ),
            ))
        }
    }

    /// The same gear with another linear damper coefficient, N s/m (tunable).
    pub fn with_damping(&self, c_d: f64) -> Result<StrokeGear, ParamError> {
        damper::check_coefficient("c_d", c_d, "N s/m")?;
        Ok(self.with_damper(StrokeParams { c_d, ..self.params }))
    }

    /// The same gear with another orifice coefficient, N s^2/m^2 (tunable).
    pub fn with_orifice_coefficient(&self, c_q: f64) -> Result<StrokeGear, ParamError> {
        damper::check_coefficient("c_q", c_q, "N s2/m2")?;
        Ok(self.with_damper(StrokeParams { c_q, ..self.params }))
    }

    /// The same gear with another rebound factor (tunable): the damper's coefficient in
    /// extension over the one in compression.
    pub fn with_rebound_factor(&self, rebound_factor: f64) -> Result<StrokeGear, ParamError> {
        damper::check_rebound_factor(rebound_factor)?;
        Ok(self.with_damper(StrokeParams {
            rebound_factor,
            ..self.params
        }))
    }

    fn with_damper(&self, params: StrokeParams) -> StrokeGear {
        StrokeGear {
            params,
            damper: params.damper(),
            ..*self
        }
    }

    /// The same gear as a strut between the airframe and a wheel that the airframe model
    /// carries (`true`), or on a massless wheel on rigid ground (`false`, the default). As a
    /// strut the force is two-sided: inside the travel it is W itself, negative where the damper
    /// resists a fast extension (the strut holds its wheel), and below x = 0 it is the top-out
    /// stop `k_stop x` alone (no damper); `contact` means force != 0.
    pub fn with_strut_only(&self, strut_only: bool) -> StrokeGear {
        StrokeGear {
            strut_only,
            ..*self
        }
    }

    /// Whether the gear is a two-sided strut ([`StrokeGear::with_strut_only`]).
    pub fn strut_only(&self) -> bool {
        self.strut_only
    }

    /// Largest static force (c_d = 0) over the travel, N.
    pub fn capacity(&self) -> f64 {
        self.params.k_s * self.capacity_n
    }

    /// Stroke of the capacity: the snap-through peak, or the travel when there is no interior
    /// peak, m.
    pub fn stroke_at_capacity(&self) -> f64 {
        self.stroke_at_capacity
    }

    /// Stroke at the end of travel, m: `H0 - |3a/2 - b|` (exact law, links flat) or `X_m0`
    /// (eq. 8).
    pub fn travel(&self) -> f64 {
        self.travel
    }

    /// Whether the static force has a maximum inside the travel (a snap-through).
    pub fn has_peak(&self) -> bool {
        self.peak.is_some()
    }

    /// Unloaded height H0 (x = 0), m.
    pub fn height_unloaded(&self) -> f64 {
        self.height0
    }

    /// Which side of contact and of the end of travel `stroke` (m) is on.
    pub fn regime(&self, stroke: f64) -> Regime {
        if stroke <= 0.0 {
            Regime::Free
        } else if stroke > self.travel {
            Regime::Bottomed
        } else {
            Regime::Linkage
        }
    }

    /// Configuration at `x` in (0, travel].
    fn linkage_at(&self, x: f64) -> Linkage {
        let Law { kappa_l, d0, .. } = self.law;
        let h0 = self.height0;
        let l0 = self.params.l0;
        let h = h0 - x;
        // L^2 - L0^2 = kappa_l x (H0 + H), exact in x, no cancellation near the unloaded state.
        let stretch = kappa_l * x * (h0 + h);
        let length = (l0 * l0 + stretch).sqrt();
        let inv_l = 1.0 / length;
        let r = h * inv_l;
        // Each of sin^2, cos^2 from its own small factor, precise at both ends of the travel.
        let s2 = (self.travel - x) * (h + d0) * self.inv_den;
        let c2 = (self.sum_minus_h0 + x) * (self.sum + h) * self.inv_den;
        Linkage {
            height: h,
            length,
            extension: stretch / (length + l0),
            r,
            r_x: -(1.0 + kappa_l * r * r) * inv_l,
            sin: s2.sqrt(),
            cos: c2.sqrt(),
        }
    }

    /// Static force / k_s and its stroke derivative, at x in (0, travel].
    fn static_n(&self, x: f64) -> (f64, f64) {
        let k = self.linkage_at(x);
        let Law {
            kappa_l, kappa_g, ..
        } = self.law;
        (
            kappa_g * k.r * k.extension,
            kappa_g * (k.r_x * k.extension + kappa_l * k.r * k.r),
        )
    }

    /// The capacity: the root of the static stiffness (positive at x = 0+, and, where the gear
    /// snaps through, negative at the end of travel), by bisection to adjacent floats.
    fn find_capacity(&mut self) {
        let (w_end, kt_end) = self.static_n(self.travel);
        if kt_end >= 0.0 || kt_end.is_nan() {
            self.peak = None;
            self.stroke_at_capacity = self.travel;
            self.capacity_n = w_end;
            return;
        }
        let (mut lo, mut hi) = (0.0_f64, self.travel);
        loop {
            let mid = lo + (hi - lo) / 2.0;
            if !(mid > lo && mid < hi) {
                break;
            }
            if self.static_n(mid).1 >= 0.0 {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        // Keep the side whose stiffness is >= 0: the peak itself is not past the peak.
        let x_peak = if lo > 0.0 { lo } else { hi };
        self.peak = Some(x_peak);
        self.stroke_at_capacity = x_peak;
        self.capacity_n = self.static_n(x_peak).0;
    }

    /// All outputs at `stroke` (m, compression positive) and `stroke_rate` (m/s). Closed form.
    /// Both must be finite (the FMI layer rejects others when they are set); a NaN comes out
    /// as NaN, not as a plausible state.
    pub fn evaluate(&self, stroke: f64, stroke_rate: f64) -> StrokeOutputs {
        let x = stroke;
        if x <= 0.0 {
            if self.strut_only && x < 0.0 {
                // The wheel hangs on the top-out stop: the closed-coil spring at L0 is solid.
                return StrokeOutputs {
                    force: self.params.k_stop * x,
                    stiffness: self.params.k_stop,
                    contact: true,
                    ..self.free
                };
            }
            return self.free;
        }
        let k_s = self.params.k_s;
        let Law {
            kappa_l, kappa_g, ..
        } = self.law;
        let snap_through = matches!(self.peak, Some(p) if x > p);
        if x > self.travel {
            let e = &self.end;
            let spring_force = k_s * e.extension;
            return StrokeOutputs {
                force: spring_force * kappa_g * e.r + self.params.k_stop * (x - self.travel),
                stiffness: self.params.k_stop,
                damping: 0.0,
                alpha: 0.0,
                beta: PI,
                theta3: 0.0,
                theta4: 0.0,
                height: e.height,
                spring_length: e.length,
                spring_force,
                damper_force: 0.0,
                contact: true,
                snap_through,
                bottomed: true,
            };
        }
        let k = self.linkage_at(x);
        let spring_force = k_s * k.extension;
        // The damper force along DB and its slope in dL/dt (c_d itself for the linear law).
        let (damper_force, slope) = self.damper.tension(kappa_l, k.r, stroke_rate);
        let tension = spring_force + damper_force;
        let w = kappa_g * k.r * tension;
        // W = 0 still pushes (the end of travel of a b = 1.5a gear): its derivatives are the
        // contact side's. `+ 0.0` turns a -0 into 0.
        let (force, stiffness, damping) = if w < 0.0 && !self.strut_only {
            // Rebound faster than the spring extends: the massless wheel lifts off.
            (0.0, 0.0, 0.0)
        } else {
            // d(dL/dt)/dx = kappa_l r_x xdot, d(dL/dt)/dxdot = kappa_l r.
            let tension_x = kappa_l * (k_s * k.r + slope * k.r_x * stroke_rate);
            (
                w + 0.0,
                kappa_g * (k.r_x * tension + k.r * tension_x),
                slope * kappa_g * kappa_l * k.r * k.r,
            )
        };
        let alpha = atan2_first_quadrant(k.sin, k.cos);
        let theta3 = atan2_first_quadrant(self.bm * k.sin, self.bp * k.cos);
        StrokeOutputs {
            force,
            stiffness,
            damping,
            alpha,
            beta: PI - alpha,
            theta3,
            theta4: alpha - theta3,
            height: k.height,
            spring_length: k.length,
            spring_force,
            damper_force,
            // On a massless wheel the ground pushes only while W > 0 (W <= 0: the wheel is in
            // the air, though the stroke is positive); a strut touches while it carries a force.
            contact: if self.strut_only { w != 0.0 } else { w > 0.0 },
            snap_through,
            bottomed: false,
        }
    }

    /// Partial derivatives of every output at `stroke` and `stroke_rate` (one-sided where an
    /// output has a kink: at x = 0 and at lift-off the zero side, at the end of travel the
    /// linkage side). Not on the step path: it re-evaluates the configuration.
    pub fn partials(&self, stroke: f64, stroke_rate: f64) -> StrokePartials {
        let x = stroke;
        let xdot = stroke_rate;
        let k_s = self.params.k_s;
        let Law {
            kappa_l, kappa_g, ..
        } = self.law;
        let ks_only = |v: f64| StrokePartial {
            k_s: v,
            ..StrokePartial::default()
        };
        let capacity = ks_only(self.capacity_n);
        match self.regime(x) {
            Regime::Free if self.strut_only && x < 0.0 => StrokePartials {
                force: StrokePartial {
                    stroke: self.params.k_stop,
                    ..StrokePartial::default()
                },
                capacity,
                ..StrokePartials::default()
            },
            Regime::Free => StrokePartials {
                capacity,
                ..StrokePartials::default()
            },
            Regime::Bottomed => {
                let e = &self.end;
                StrokePartials {
                    force: StrokePartial {
                        stroke: self.params.k_stop,
                        k_s: kappa_g * e.r * e.extension,
                        ..StrokePartial::default()
                    },
                    spring_force: ks_only(e.extension),
                    capacity,
                    ..StrokePartials::default()
                }
            }
            Regime::Linkage => {
                let k = self.linkage_at(x);
                let (r, r_x) = (k.r, k.r_x);
                let r_xx = -3.0 * kappa_l * r * r_x / k.length;
                let d = self.damper_share(r, r_x, r_xx, xdot);
                let tension = k_s * k.extension + d.tension;
                let tension_x = kappa_l * (k_s * r + d.tension_x);
                let tension_xx = kappa_l * (k_s * r_x + d.tension_xx);
                let w = kappa_g * r * tension;
                // d c / d (the law's coefficient) and d c / d reboundFactor, c the side's
                // coefficient: each parameter's partial is that times the one per unit of c.
                let (by_coefficient, by_factor) = if xdot < 0.0 {
                    (self.params.rebound_factor, self.damper.compression)
                } else {
                    (1.0, 0.0)
                };
                let parameters = |per_c: f64| {
                    let of_law = by_coefficient * per_c;
                    let (c_d, c_q) = match self.damper.law {
                        DamperLaw::Linear => (of_law, 0.0),
                        DamperLaw::Orifice => (0.0, of_law),
                    };
                    (c_d, c_q, by_factor * per_c)
                };
                let (force, stiffness, damping) = if w < 0.0 && !self.strut_only {
                    Default::default()
                } else {
                    let w_x = kappa_g * (r_x * tension + r * tension_x);
                    let w_xx = kappa_g * (r_xx * tension + 2.0 * r_x * tension_x + r * tension_xx);
                    let [force_c, stiffness_c, damping_c, _] = d.per_c;
                    let (force_d, force_q, force_f) = parameters(force_c);
                    let (stiffness_d, stiffness_q, stiffness_f) = parameters(stiffness_c);
                    let (damping_d, damping_q, damping_f) = parameters(damping_c);
                    (
                        StrokePartial {
                            stroke: w_x,
                            stroke_rate: d.w_v,
                            k_s: kappa_g * r * k.extension,
                            c_d: force_d,
                            c_q: force_q,
                            rebound_factor: force_f,
                        },
                        StrokePartial {
                            stroke: w_xx,
                            stroke_rate: d.w_xv,
                            k_s: kappa_g * (r_x * k.extension + kappa_l * r * r),
                            c_d: stiffness_d,
                            c_q: stiffness_q,
                            rebound_factor: stiffness_f,
                        },
                        StrokePartial {
                            stroke: d.w_xv,
                            stroke_rate: d.w_vv,
                            k_s: 0.0,
                            c_d: damping_d,
                            c_q: damping_q,
                            rebound_factor: damping_f,
                        },
                    )
                };
                let alpha_x = self.alpha_rate(&k);
                let (s2, c2) = (k.sin * k.sin, k.cos * k.cos);
                let rho = self.bm / self.bp;
                // tan(theta3) = rho tan(alpha)
                let theta3_alpha = rho / (c2 + rho * rho * s2);
                let along = |v: f64| StrokePartial {
                    stroke: v,
                    ..StrokePartial::default()
                };
                StrokePartials {
                    force,
                    stiffness,
                    damping,
                    alpha: along(alpha_x),
                    beta: along(-alpha_x),
                    theta3: along(theta3_alpha * alpha_x),
                    theta4: along((1.0 - theta3_alpha) * alpha_x),
                    height: along(-1.0),
                    spring_length: along(kappa_l * r),
                    spring_force: StrokePartial {
                        stroke: k_s * kappa_l * r,
                        k_s: k.extension,
                        ..StrokePartial::default()
                    },
                    damper_force: {
                        let (c_d, c_q, rebound_factor) = parameters(d.per_c[3]);
                        StrokePartial {
                            stroke: d.damper_force_x,
                            stroke_rate: d.damper_force_v,
                            k_s: 0.0,
                            c_d,
                            c_q,
                            rebound_factor,
                        }
                    },
                    capacity,
                    ..StrokePartials::default()
                }
            }
        }
    }

    /// The damper's terms at `r = H/L`, its stroke derivatives `r_x`, `r_xx` and the stroke
    /// rate (with the side's coefficient c), for [`StrokeGear::partials`]. The linear law's are
    /// formed as the step forms them, so that its partials keep their bits.
    fn damper_share(&self, r: f64, r_x: f64, r_xx: f64, xdot: f64) -> DamperShare {
        let Law {
            kappa_l, kappa_g, ..
        } = self.law;
        let c = self.damper.coefficient(xdot);
        match self.damper.law {
            DamperLaw::Linear => {
                let g2 = kappa_g * kappa_l * r * r;
                DamperShare {
                    tension: c * kappa_l * r * xdot,
                    tension_x: c * r_x * xdot,
                    tension_xx: c * r_xx * xdot,
                    w_v: c * g2,
                    w_xv: 2.0 * c * kappa_g * kappa_l * r * r_x,
                    w_vv: 0.0,
                    damper_force_x: c * kappa_l * r_x * xdot,
                    damper_force_v: c * kappa_l * r,
                    per_c: [
                        g2 * xdot,
                        2.0 * kappa_g * kappa_l * r * r_x * xdot,
                        g2,
                        kappa_l * r * xdot,
                    ],
                }
            }
            DamperLaw::Orifice => {
                // T_d = c kappa_l^2 r^2 q with q = xdot |xdot|; W's share kappa_g r T_d.
                let (speed, q) = (xdot.abs(), xdot * xdot.abs());
                let k2 = kappa_l * kappa_l;
                let r2 = r * r;
                let sign = if xdot < 0.0 { -1.0 } else { 1.0 };
                DamperShare {
                    tension: c * k2 * r2 * q,
                    // Both divided by kappa_l, as `partials` multiplies them by it.
                    tension_x: 2.0 * c * kappa_l * r * r_x * q,
                    tension_xx: 2.0 * c * kappa_l * (r_x * r_x + r * r_xx) * q,
                    w_v: 2.0 * c * kappa_g * k2 * r2 * r * speed,
                    w_xv: 6.0 * c * kappa_g * k2 * r2 * r_x * speed,
                    w_vv: 2.0 * c * kappa_g * k2 * r2 * r * sign,
                    damper_force_x: 2.0 * c * k2 * r * r_x * q,
                    damper_force_v: 2.0 * c * k2 * r2 * speed,
                    per_c: [
                        kappa_g * k2 * r2 * r * q,
                        3.0 * kappa_g * k2 * r2 * r_x * q,
                        2.0 * kappa_g * k2 * r2 * r * speed,
                        k2 * r2 * q,
                    ],
                }
            }
        }
    }

    /// d(alpha)/dx = -H / (den sin cos): from `H^2 = d0^2 + den sin^2`. Unbounded at alpha =
    /// 90 deg and, when d0 > 0, at alpha = 0; with d0 = 0, `H / sin = sqrt(den)` stays finite.
    fn alpha_rate(&self, k: &Linkage) -> f64 {
        let height_per_sin = if self.law.d0 == 0.0 {
            self.law.den.sqrt()
        } else {
            k.height / k.sin
        };
        -height_per_sin / (self.law.den * k.cos)
    }

    /// Event indicators at `stroke` (m).
    pub fn indicators(&self, stroke: f64) -> StrokeIndicators {
        StrokeIndicators {
            contact: stroke,
            snap_through: match self.peak {
                Some(p) => stroke - p,
                None => -1.0,
            },
            bottomed: stroke - self.travel,
        }
    }

    /// The force the linkage would carry at `stroke` and `stroke_rate` (N), of either sign:
    /// W inside the travel, the force on the stop beyond it, and below x = 0 the limit at
    /// x = 0+, the damper's alone (`c G0^2 xdot` linear, `c G0^3 xdot |xdot|` orifice under
    /// the exact law). The wheel on the ground (contact of the one-sided gear) is
    /// `stroke > 0` and this `> 0`: Model Exchange's event indicator for lift-off.
    pub fn linkage_force(&self, stroke: f64, stroke_rate: f64) -> f64 {
        let Law {
            kappa_l, kappa_g, ..
        } = self.law;
        match self.regime(stroke) {
            Regime::Free => {
                let r0 = self.height0 / self.params.l0;
                match self.damper.law {
                    DamperLaw::Linear => {
                        let c = self.damper.coefficient(stroke_rate);
                        c * kappa_g * kappa_l * r0 * r0 * stroke_rate
                    }
                    DamperLaw::Orifice => {
                        kappa_g * r0 * self.damper.tension(kappa_l, r0, stroke_rate).0
                    }
                }
            }
            Regime::Linkage => {
                let k = self.linkage_at(stroke);
                let damper_force = self.damper.tension(kappa_l, k.r, stroke_rate).0;
                let tension = self.params.k_s * k.extension + damper_force;
                kappa_g * k.r * tension
            }
            Regime::Bottomed => self.evaluate(stroke, stroke_rate).force,
        }
    }

    /// The force along the spring axis DB that the members carry, at `stroke` (m) with the
    /// outputs `o` of [`StrokeGear::evaluate`] there, N (tension positive): `springForce +
    /// damperForce`, also where the massless wheel has lifted off (W <= 0: the links carry what
    /// the stroke and rate imply, as those two outputs say) and on the bottoming stop, which acts
    /// between E and F beside the frozen linkage. Below x = 0 the strut's top-out stop is the
    /// solid coil: its force `k_stop x` (< 0) acts along DB, `T = 3 L0 W / h0`. Off the ground:
    /// 0. See docs/model.md, "Member loads".
    pub fn member_tension(&self, stroke: f64, o: &StrokeOutputs) -> f64 {
        if self.strut_only && stroke < 0.0 {
            self.members().tension_for(o.alpha, o.force)
        } else {
            o.spring_force + o.damper_force
        }
    }

    /// The loads in every member at `stroke` (m) with the outputs `o` of
    /// [`StrokeGear::evaluate`] there: the free body of [`Members`] at `o.alpha` under
    /// [`StrokeGear::member_tension`]. Off the hot path: the FMU computes them when they are read.
    pub fn member_loads(&self, stroke: f64, o: &StrokeOutputs) -> MemberLoads {
        self.members().at(o.alpha, self.member_tension(stroke, o))
    }

    /// The linkage's lengths, for [`Members`].
    pub fn members(&self) -> Members {
        Members::new(self.params.a, self.params.b)
    }

    /// Partial derivatives of the eight member loads (in the order of
    /// [`MemberLoads::to_array`]) at `stroke` and `stroke_rate`, through T and alpha: one-sided
    /// where [`StrokeGear::partials`] is; non-finite where alpha's stroke derivative is
    /// unbounded (the end of travel of an exact-law gear with b != 1.5a).
    pub fn member_partials(&self, stroke: f64, stroke_rate: f64) -> [StrokePartial; 8] {
        let o = self.evaluate(stroke, stroke_rate);
        let p = self.partials(stroke, stroke_rate);
        let tension = if self.strut_only && stroke < 0.0 {
            let per_force = self.members().tension_for(o.alpha, 1.0);
            StrokePartial {
                stroke: p.force.stroke * per_force,
                ..StrokePartial::default()
            }
        } else {
            let (s, d) = (p.spring_force, p.damper_force);
            StrokePartial {
                stroke: s.stroke + d.stroke,
                stroke_rate: s.stroke_rate + d.stroke_rate,
                k_s: s.k_s + d.k_s,
                c_d: s.c_d + d.c_d,
                c_q: s.c_q + d.c_q,
                rebound_factor: s.rebound_factor + d.rebound_factor,
            }
        };
        let (per_t, per_alpha) = self
            .members()
            .partials(o.alpha, self.member_tension(stroke, &o));
        let (per_t, per_alpha) = (per_t.to_array(), per_alpha.to_array());
        let alpha = p.alpha;
        // A zero alpha partial adds nothing, even where the load's alpha partial is 0.
        let chain =
            |t: f64, a: f64, dt: f64, da: f64| t * dt + if da == 0.0 { 0.0 } else { a * da };
        std::array::from_fn(|i| StrokePartial {
            stroke: chain(per_t[i], per_alpha[i], tension.stroke, alpha.stroke),
            stroke_rate: chain(
                per_t[i],
                per_alpha[i],
                tension.stroke_rate,
                alpha.stroke_rate,
            ),
            k_s: chain(per_t[i], per_alpha[i], tension.k_s, alpha.k_s),
            c_d: chain(per_t[i], per_alpha[i], tension.c_d, alpha.c_d),
            c_q: chain(per_t[i], per_alpha[i], tension.c_q, alpha.c_q),
            rebound_factor: chain(
                per_t[i],
                per_alpha[i],
                tension.rebound_factor,
                alpha.rebound_factor,
            ),
        })
    }

    /// Energy held by the spring, `k_s (L - L0)^2 / 2`, J (0 off the ground, frozen on the stop).
    pub fn spring_energy(&self, stroke: f64) -> f64 {
        let e = match self.regime(stroke) {
            Regime::Free => 0.0,
            Regime::Linkage => self.linkage_at(stroke).extension,
            Regime::Bottomed => self.end.extension,
        };
        0.5 * self.params.k_s * e * e
    }

    /// Work of the static force (c_d = 0) from x = 0 to `stroke`, J: the potential of the gear.
    /// Inside the travel `W = k_s (L - L0) L' kappa_g/kappa_l`, so it is
    /// `kappa_g/kappa_l` times the spring energy: the spring energy itself under the exact law,
    /// `(3a/2 + b)/(4b)` of it under eq. 8 (half for b = 1.5a). On the stop, plus the frozen
    /// linkage's constant force and the stop's `k_stop y^2 / 2`.
    pub fn work(&self, stroke: f64) -> f64 {
        let ratio = self.law.kappa_g / self.law.kappa_l;
        match self.regime(stroke) {
            // The strut's top-out stop below x = 0.
            Regime::Free if self.strut_only => 0.5 * self.params.k_stop * stroke * stroke,
            Regime::Free => 0.0,
            Regime::Linkage => ratio * self.spring_energy(stroke),
            Regime::Bottomed => {
                let y = stroke - self.travel;
                let e = &self.end;
                let k_s = self.params.k_s;
                ratio * 0.5 * k_s * e.extension * e.extension
                    + k_s * e.extension * self.law.kappa_g * e.r * y
                    + 0.5 * self.params.k_stop * y * y
            }
        }
    }

    /// Largest stroke of an undamped landing (c_d ignored) from the energy balance
    /// `m v0^2 / 2 + m g (1 - lambda) (d + x_max) = work(x_max)`: the first stroke where the
    /// gear has absorbed the energy of the fall. A scan of the travel and bisection; on the stop
    /// the balance is a quadratic, solved in closed form. m (kg), v0 (m/s), g (m/s^2),
    /// lambda (-), d (m, the drop height above touchdown).
    pub fn max_stroke(&self, m: f64, v0: f64, g: f64, lambda: f64, d: f64) -> f64 {
        let weight = m * g * (1.0 - lambda);
        let residual = |x: f64| self.work(x) - (0.5 * m * v0 * v0 + weight * (d + x));
        const SCAN: u32 = 4096;
        let mut lo = 0.0_f64;
        if residual(lo) >= 0.0 {
            return 0.0;
        }
        for i in 1..=SCAN {
            let hi = self.travel * f64::from(i) / f64::from(SCAN);
            if residual(hi) >= 0.0 {
                let mut hi = hi;
                loop {
                    let mid = lo + (hi - lo) / 2.0;
                    if !(mid > lo && mid < hi) {
                        return hi;
                    }
                    if residual(mid) < 0.0 {
                        lo = mid;
                    } else {
                        hi = mid;
                    }
                }
            }
            lo = hi;
        }
        // On the stop: k_stop y^2 / 2 + slope y + r_end = 0 with r_end < 0.
        let r_end = residual(self.travel);
        let e = &self.end;
        let slope = self.params.k_s * e.extension * self.law.kappa_g * e.r - weight;
        let k_stop = self.params.k_stop;
        let root = (slope * slope - 2.0 * k_stop * r_end).sqrt();
        let y = if slope >= 0.0 {
            -2.0 * r_end / (slope + root)
        } else {
            (root - slope) / k_stop
        };
        self.travel + y
    }
}
