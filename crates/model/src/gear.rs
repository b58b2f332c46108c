//! The gear: cached characteristic states and the equilibrium solver.

use std::f64::consts::{FRAC_PI_2, PI};
use std::fmt;

use crate::geometry::{alpha_from, trig, Eval, Geometry, Kinematics};
use crate::params::{num, ParamError, Params};
use crate::predictor::Predictor;

/// Relative tolerance on alpha at which [`Gear::solve`] stops: the Taylor correction at the
/// returned point is at most this times alpha (see [`Gear::solve`] for the other stops).
pub const ALPHA_TOLERANCE: f64 = 2.5e-13;

/// Relative residual, of `max(|load|, capacity)`, that must also be met to stop on
/// [`ALPHA_TOLERANCE`]; the rounding level of the law always suffices.
const RESIDUAL_TOLERANCE: f64 = 1e-10;

/// Most load-law evaluations one solve may use; only reached if rounding stalls the bracket.
const MAX_EVALUATIONS: u32 = 100;

/// The gear in one configuration (an equilibrium, or any angle on the branch).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct State {
    /// rad
    pub alpha: f64,
    /// `pi - alpha`, rad
    pub beta: f64,
    /// Spring inclination, rad
    pub theta3: f64,
    /// Angle DBC, rad
    pub theta4: f64,
    /// m
    pub spring_length: f64,
    /// Spring tension `k_s (L - L0)`, N
    pub spring_force: f64,
    /// Height of the law (`h` or `X_m`), m
    pub height: f64,
    /// `height0 - height`, m
    pub deflection: f64,
    /// Vertical load `W(alpha)`, N
    pub load: f64,
    /// Tangent stiffness `dW/dx`, N/m
    pub stiffness: f64,
}

/// The end of the stable branch that a load beyond its range was clamped to.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Limit {
    /// Load above the snap-through capacity: state at the peak.
    Capacity,
    /// Pull beyond the full-extension load: state at alpha = 90 deg.
    FullExtension,
}

/// Result of [`Gear::solve`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Solution {
    pub state: State,
    /// `Some` when the load was outside `[full_extension_load, capacity]`.
    pub overloaded: Option<Limit>,
    /// Load-law evaluations used (value and derivatives together count once), including the
    /// one that produced `state`.
    pub evaluations: u32,
    /// Where this solve ended: the warm start of the next one ([`Gear::solve_from`]).
    pub warm: Warm,
}

/// An equilibrium as the solver holds it (cos^2 and sin^2 of alpha), to start the next solve
/// from without converting through the angle.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Warm {
    c2: f64,
    s2: f64,
}

impl Warm {
    pub fn from_alpha(alpha: f64) -> Warm {
        let (s, c) = trig(alpha);
        Warm {
            c2: c * c,
            s2: s * s,
        }
    }

    /// cos^2 and sin^2 of alpha, as stored (e.g. to serialize a warm start).
    pub fn trig_squares(self) -> (f64, f64) {
        (self.c2, self.s2)
    }

    /// The inverse of [`Warm::trig_squares`]; `None` unless both are finite in [0, 1].
    pub fn from_trig_squares(c2: f64, s2: f64) -> Option<Warm> {
        ((0.0..=1.0).contains(&c2) && (0.0..=1.0).contains(&s2)).then_some(Warm { c2, s2 })
    }
}

/// Why [`Gear::solve`] could not run.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SolveError {
    /// The load was NaN or infinite.
    NonFiniteLoad,
}

impl fmt::Display for SolveError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            SolveError::NonFiniteLoad => f.write_str("the load must be a finite number of newtons"),
        }
    }
}

impl std::error::Error for SolveError {}

/// A validated gear with its unloaded state, snap-through peak and branch ends cached.
#[derive(Clone, Debug, PartialEq)]
pub struct Gear {
    params: Params,
    geo: Geometry,
    alpha0: f64,
    c2_0: f64,
    s2_0: f64,
    height0: f64,
    alpha_peak: f64,
    c2_peak: f64,
    s2_peak: f64,
    /// capacity / k_s
    cap_n: f64,
    /// full-extension load / k_s
    full_n: f64,
    capacity: f64,
    full_extension_load: f64,
    predictor: Predictor,
}

/// One end of the solver's bracket.
#[derive(Clone, Copy)]
struct End {
    c2: f64,
    s2: f64,
    /// The initial ends are known without evaluating the law.
    evaluated: bool,
}

impl Gear {
    /// Validates the parameters and finds the unloaded state, the peak and the branch ends.
    pub fn new(params: Params) -> Result<Gear, ParamError> {
        params.validate()?;
        let geo = Geometry::new(&params);
        let (c2_0, s2_0) = geo.unloaded_trig();
        let alpha0 = alpha_from(c2_0, s2_0);
        let height0 = geo.eval_trig(c2_0, s2_0, s2_0.sqrt()).height;
        let alpha_peak = find_peak(&geo, alpha0);
        let (sp, cp) = trig(alpha_peak);
        let (c2_peak, s2_peak) = (cp * cp, sp * sp);
        let cap_n = geo.eval_trig(c2_peak, s2_peak, sp).w;
        let full_n = geo.eval_trig(0.0, 1.0, 1.0).w;
        let predictor = Predictor::build(&geo, c2_peak, s2_peak, cap_n);
        let k_s = params.k_s;
        let gear = Gear {
            params,
            geo,
            alpha0,
            c2_0,
            s2_0,
            height0,
            alpha_peak,
            c2_peak,
            s2_peak,
            cap_n,
            full_n,
            capacity: k_s * cap_n,
            full_extension_load: k_s * full_n,
            predictor,
        };
        let sane = [
            alpha0,
            height0,
            alpha_peak,
            gear.capacity,
            gear.full_extension_load,
        ]
        .iter()
        .all(|x| x.is_finite())
            && alpha_peak > 0.0
            && alpha_peak < alpha0
            && gear.capacity > 0.0
            && gear.full_extension_load <= 0.0;
        if sane {
            Ok(gear)
        } else {
            Err(ParamError::new(
                "L0",
                format!(
                    "a = {} m, b = {} m, L0 = {} m, k_s = {} N/m: no stable branch could be computed (values at the limit of floating point)",
                    num(params.a),
                    num(params.b),
                    num(params.l0),
                    num(params.k_s)
                ),
            ))
        }
    }

    pub fn params(&self) -> &Params {
        &self.params
    }

    /// The same gear with another spring constant. Angles do not depend on k_s and loads are
    /// linear in it, so nothing is re-solved; the result equals `Gear::new` with that k_s.
    pub fn with_spring_constant(&self, k_s: f64) -> Result<Gear, ParamError> {
        let params = Params { k_s, ..self.params };
        // The same rules, in the same order, as `Gear::new`.
        params.validate()?;
        let (capacity, full_extension_load) = (k_s * self.cap_n, k_s * self.full_n);
        if !(capacity.is_finite() && full_extension_load.is_finite()) {
            return Err(ParamError::new(
                "k_s",
                format!(
                    "k_s = {} N/m is too large for this geometry: the loads overflow",
                    num(k_s)
                ),
            ));
        }
        Ok(Gear {
            params,
            capacity,
            full_extension_load,
            ..self.clone()
        })
    }

    /// Unloaded angle alpha0 (L = L0), rad.
    pub fn alpha_unloaded(&self) -> f64 {
        self.alpha0
    }

    /// Snap-through angle, where k_t = 0, rad.
    pub fn alpha_peak(&self) -> f64 {
        self.alpha_peak
    }

    /// Largest load on the stable branch, `W(alpha_peak) > 0`, N.
    pub fn capacity(&self) -> f64 {
        self.capacity
    }

    /// Load at full extension, `W(pi/2) <= 0` (the strongest pull the branch holds), N.
    pub fn full_extension_load(&self) -> f64 {
        self.full_extension_load
    }

    /// Height of the law at the unloaded state, m.
    pub fn height_unloaded(&self) -> f64 {
        self.height0
    }

    /// Linkage configuration at `alpha`. Any f64 is accepted; outside (0, pi/2] the formulas
    /// are merely extrapolated, and a NaN or infinite `alpha` gives NaN (here and in
    /// [`Gear::state_at`], [`Gear::load_at`], [`Gear::stiffness_at`]).
    pub fn kinematics(&self, alpha: f64) -> Kinematics {
        self.geo.kinematics(alpha)
    }

    /// Vertical load `W(alpha)`, N.
    pub fn load_at(&self, alpha: f64) -> f64 {
        self.params.k_s * self.geo.eval(alpha).w
    }

    /// Tangent stiffness `k_t = dW/dx` at `alpha`, N/m.
    pub fn stiffness_at(&self, alpha: f64) -> f64 {
        self.params.k_s * self.geo.eval(alpha).kt
    }

    /// Full state at `alpha`.
    pub fn state_at(&self, alpha: f64) -> State {
        self.state_of(alpha, &self.geo.eval(alpha))
    }

    /// State at alpha0: no load, no deflection.
    pub fn unloaded(&self) -> State {
        let ev = self.geo.eval_trig(self.c2_0, self.s2_0, self.s2_0.sqrt());
        self.state_from(self.alpha0, &ev)
    }

    /// State at the snap-through peak.
    pub fn at_capacity(&self) -> State {
        self.state_at(self.alpha_peak)
    }

    fn state_from(&self, alpha: f64, ev: &Eval) -> State {
        self.state_with(alpha, ev, self.geo.kinematics(alpha).theta4)
    }

    /// [`Gear::state_from`] for `ev = geo.eval(alpha)`, whose cosine and spring length are the
    /// ones `kinematics(alpha)` computes: the same state without a second sin/cos.
    fn state_of(&self, alpha: f64, ev: &Eval) -> State {
        self.state_with(alpha, ev, self.geo.theta4(ev.cos, ev.length))
    }

    fn state_with(&self, alpha: f64, ev: &Eval, theta4: f64) -> State {
        let k_s = self.params.k_s;
        State {
            alpha,
            beta: PI - alpha,
            theta3: alpha - theta4,
            theta4,
            spring_length: ev.length,
            spring_force: k_s * ev.extension,
            height: ev.height,
            deflection: self.height0 - ev.height,
            load: k_s * ev.w,
            stiffness: k_s * ev.kt,
        }
    }

    /// Equilibrium on the stable branch `[alpha_peak, pi/2]` under the vertical load `load` (N).
    ///
    /// The start is a tabulated inverse of the load law (see `predictor.rs`), typically within
    /// 1e-7 in `cos^2 alpha`. `warm` (a previous alpha) replaces it only when it agrees with that
    /// guess to within the table's local accuracy, e.g. for a repeated or slowly varying load; it
    /// is ignored if not finite or off the branch.
    ///
    /// Iteration: second-order Taylor steps in `t = -1/L` (W is nearly linear in t and stays
    /// well scaled at 90 deg, where `dW/dalpha -> 0`, and at the peak, where `dW/dt -> 0`),
    /// inside a bracket that every evaluation shrinks; when a step leaves the bracket or failed
    /// to halve the residual, one geometric bisection in L.
    ///
    /// Tolerance reached: it stops at an evaluated point whose Taylor correction is at most
    /// [`ALPHA_TOLERANCE`]` * alpha` (2.5e-13) with a residual below 1e-10 of
    /// `max(|load|, capacity)`; or whose residual is at the law's rounding level; or whose
    /// correction is below two ulps of alpha. So alpha is within about 2.5e-13 relative of the
    /// root except where the root itself is ill-conditioned (at the peak and where W is flat or
    /// extremely steep in alpha), and `|W(alpha) - load| <= 1e-10 * max(|load|, capacity)` (tests:
    /// <= 3e-12 over 2000 random gears; alpha agrees with an independent bisection to 1e-12).
    /// Typically 2 evaluations, at most 3 in the tests for random loads on random gears.
    ///
    /// A load above the capacity gives the peak state with `Some(Limit::Capacity)`, below the
    /// full-extension load the 90 deg state with `Some(Limit::FullExtension)`; loads equal to
    /// either limit are in range. Only a non-finite load is an error.
    pub fn solve(&self, load: f64, warm: Option<f64>) -> Result<Solution, SolveError> {
        let warm = warm
            .filter(|w| (self.alpha_peak..=FRAC_PI_2).contains(w))
            .map(Warm::from_alpha);
        self.solve_from(load, warm)
    }

    /// [`Gear::solve`] warm-started from a previous solution's [`Solution::warm`]: no angle
    /// conversion on the way in. The warm start replaces the table guess only when it agrees
    /// with it to within the table's local accuracy.
    pub fn solve_from(&self, load: f64, warm: Option<Warm>) -> Result<Solution, SolveError> {
        if !load.is_finite() {
            return Err(SolveError::NonFiniteLoad);
        }
        let at_end = |alpha: f64, overloaded| Solution {
            state: self.state_at(alpha),
            overloaded,
            evaluations: 1,
            warm: Warm::from_alpha(alpha),
        };
        if load >= self.capacity {
            let limit = (load > self.capacity).then_some(Limit::Capacity);
            return Ok(at_end(self.alpha_peak, limit));
        }
        if load <= self.full_extension_load {
            let limit = (load < self.full_extension_load).then_some(Limit::FullExtension);
            return Ok(at_end(FRAC_PI_2, limit));
        }
        let target = load / self.params.k_s;
        let (guess, tolerance) = self.predictor.guess(target);
        let start = match warm {
            // Close to the guess (the cheap test, and the one that fails while the load moves)
            // and on the branch (cos^2 between the peak's and 0).
            Some(w)
                if (w.c2 - guess.0).abs() <= tolerance
                    && !below((w.c2, w.s2), (self.c2_peak, self.s2_peak)) =>
            {
                (w.c2, w.s2)
            }
            _ => guess,
        };
        let ((c2, s2), ev, evaluations) = self.iterate(target, start);
        let alpha = alpha_from(c2, s2);
        Ok(Solution {
            state: self.state_of(alpha, &ev),
            overloaded: None,
            evaluations,
            warm: Warm { c2, s2 },
        })
    }

    /// Geometric midpoint of the bracket in spring length: balanced even when the bracket spans
    /// decades of L (b - a/2 small, where W has a steep 1/L term).
    fn bisect(&self, lo: &End, hi: &End) -> (f64, f64) {
        // Geometric mean of the lengths: L_m^2 - L_lo^2 = L_lo (L_hi - L_lo), and
        // L_hi - L_lo = 2ab (u_hi - u_lo) / (L_hi + L_lo); offsets keep c2 and s2 precise.
        let g = &self.geo;
        let (l_lo, l_hi) = (g.spring_length(lo.c2, lo.s2), g.spring_length(hi.c2, hi.s2));
        let du = (hi.c2 - lo.c2) * l_lo / (l_lo + l_hi);
        clamped(lo.c2 + du, lo.s2 - du)
    }

    /// Second-order Taylor step for the residual `r` in `t = -1/L`, where
    /// `W = k_s g (1 - L0/L)` is nearly linear (g varies slowly), even when L spans decades
    /// near full extension; t is as smooth as u at 90 deg and at the peak. Returns the step and
    /// the point it leads to as (cos^2, sin^2), clamped to [0, pi/2].
    fn model_step(&self, ev: &Eval, r: f64) -> (f64, (f64, f64)) {
        let (l, ab) = (ev.length, self.geo.ab);
        let du_dt = l * l * l / ab;
        let d2u_dt2 = 3.0 * l * du_dt;
        let w_t = ev.w_u * du_dt;
        let w_tt = ev.w_uu * du_dt * du_dt + ev.w_u * d2u_dt2;
        let dt = taylor_step(r, w_t, w_tt);
        // L' = -1/(t + dt) = L / (1 - L dt); a non-positive denominator overshoots past the peak.
        // du = (L'^2 - L^2) / (2ab), applied as an offset so c2 and s2 keep their precision.
        let x = l * dt;
        let denominator = 1.0 - x;
        let candidate = if denominator > 0.0 {
            let du = l * l * x * (2.0 - x) / (denominator * denominator * 2.0 * ab);
            clamped(ev.c2 + du, ev.s2 - du)
        } else {
            (1.0, 0.0)
        };
        (dt, candidate)
    }

    /// Safeguarded second-order iteration for `W/k_s = target` from `start` = (cos^2 alpha,
    /// sin^2 alpha) on the branch; see [`Gear::solve`]. It works in cos^2 alpha throughout (the
    /// Taylor steps and bisections are offsets in it, and the law is evaluated from it), so no
    /// angle is converted until the end. Returns the point, its evaluation and the evaluations
    /// used. Bracket ends: `lo` on the peak's side (larger cos^2), `hi` on the 90 deg side.
    fn iterate(&self, target: f64, start: (f64, f64)) -> ((f64, f64), Eval, u32) {
        let mut lo = End {
            c2: self.c2_peak,
            s2: self.s2_peak,
            evaluated: false,
        };
        let mut hi = End {
            c2: 0.0,
            s2: 1.0,
            evaluated: false,
        };
        let (mut c2, mut s2) = start;
        let mut best: Option<(f64, (f64, f64), Eval)> = None;
        // Residual before the last model step, if the last step was one; see the progress test.
        let mut model_from: Option<f64> = None;
        let mut evaluations = 0;
        while evaluations < MAX_EVALUATIONS {
            let sin = s2.sqrt();
            let ev = self.geo.eval_trig(c2, s2, sin);
            evaluations += 1;
            let r = ev.w - target;
            if r.abs() <= ev.w_err + 4.0 * f64::EPSILON * target.abs() {
                return ((c2, s2), ev, evaluations);
            }
            if best.as_ref().map_or(true, |(b, _, _)| r.abs() < *b) {
                best = Some((r.abs(), (c2, s2), ev));
            }
            // W falls with alpha: carrying more than the load means the root lies at larger
            // alpha, that is smaller cos^2.
            let here = End {
                c2,
                s2,
                evaluated: true,
            };
            if r > 0.0 {
                lo = here;
            } else {
                hi = here;
            }
            let (dt, candidate) = self.model_step(&ev, r);
            // Where W is extremely steep in alpha (b just above a/2, near 90 deg) the alpha test
            // alone would leave a visible residual, so it must be small too.
            let small = r.abs() <= RESIDUAL_TOLERANCE * target.abs().max(self.cap_n);
            // |alpha' - alpha| from sin(alpha' - alpha) = sin' cos - cos' sin, exact for the
            // small corrections it is compared with; sin alpha <= alpha makes the tests strict.
            let correction = (candidate.1.sqrt() * ev.cos - candidate.0.sqrt() * sin).abs();
            // A correction below two ulps of alpha: no representable alpha is closer.
            let unresolvable = correction <= 2.0 * f64::EPSILON * sin;
            if dt.is_finite() && (unresolvable || (small && correction <= ALPHA_TOLERANCE * sin)) {
                return ((c2, s2), ev, evaluations);
            }
            // Trust the model unless its last step failed to halve |r|; then bisect once, so at
            // least every second step is a bisection while the model does badly.
            let trusted = dt.is_finite() && model_from.map_or(true, |r0| r.abs() <= 0.5 * r0);
            let (lo_p, hi_p) = ((lo.c2, lo.s2), (hi.c2, hi.s2));
            let inside = |p| below(lo_p, p) && below(p, hi_p);
            let model_next = if !trusted {
                None
            } else if inside(candidate) {
                Some(candidate)
            } else if !below(candidate, hi_p) && !hi.evaluated {
                // The root may sit at the end itself (load at full extension): try the end.
                Some(hi_p)
            } else if !below(lo_p, candidate) && !lo.evaluated {
                Some(lo_p)
            } else {
                None
            };
            model_from = model_next.map(|_| r.abs());
            (c2, s2) = match model_next {
                Some(next) => next,
                None => {
                    let mid = self.bisect(&lo, &hi);
                    let fresh_end =
                        (mid == lo_p && !lo.evaluated) || (mid == hi_p && !hi.evaluated);
                    if !(fresh_end || inside(mid)) {
                        // The bracket is down to adjacent floating-point numbers.
                        break;
                    }
                    mid
                }
            };
        }
        match best {
            Some((_, point, ev)) => (point, ev, evaluations),
            None => ((c2, s2), self.geo.eval_trig(c2, s2, s2.sqrt()), evaluations),
        }
    }
}

/// Step in x to the root of the second-order Taylor model `r + w_x dx + w_xx dx^2 / 2`.
/// Unlike Newton it stays well scaled at the peak, where `w_x -> 0`; the branch has `w_x >= 0`,
/// which picks the root on the branch side. If the model peaks below the target (a load just
/// under the capacity), it steps to the model's vertex; elsewhere without a root, Newton.
/// Whether the point `p` = (cos^2, sin^2) lies at a smaller alpha than `q`, compared in the
/// better-resolved coordinate: sin^2 below 45 deg (cos^2 is all but 1 at small alpha), cos^2
/// above.
fn below(p: (f64, f64), q: (f64, f64)) -> bool {
    // `p.1 <= 0.5 || q.1 <= 0.5` is `p.1.min(q.1) <= 0.5`, NaN included, without min's NaN
    // handling: this runs several times per iteration.
    if p.1 <= 0.5 || q.1 <= 0.5 {
        p.1 < q.1
    } else {
        p.0 > q.0
    }
}

/// cos^2 and sin^2 kept in [0, 1] (alpha in [0, pi/2]).
fn clamped(c2: f64, s2: f64) -> (f64, f64) {
    (c2.clamp(0.0, 1.0), s2.clamp(0.0, 1.0))
}

fn taylor_step(r: f64, w_x: f64, w_xx: f64) -> f64 {
    let slope = w_x.max(0.0);
    let disc = slope * slope - 2.0 * r * w_xx;
    let dx = if disc >= 0.0 {
        -2.0 * r / (slope + disc.sqrt())
    } else if w_xx < 0.0 {
        -slope / w_xx
    } else {
        f64::NAN
    };
    if dx.is_finite() {
        dx
    } else {
        -r / w_x
    }
}

/// The peak: the root of k_t in (0, alpha0), where k_t < 0 at 0 and > 0 at alpha0.
/// Bisection to adjacent floating-point numbers; returns the k_t >= 0 side so the peak state
/// still belongs to the stable branch.
fn find_peak(geo: &Geometry, alpha0: f64) -> f64 {
    let kt = |alpha: f64| geo.eval(alpha).kt;
    let (mut lo, mut hi) = (0.0_f64, alpha0);
    for _ in 0..200 {
        let mid = lo + (hi - lo) / 2.0;
        if !(mid > lo && mid < hi) {
            break;
        }
        if kt(mid) < 0.0 {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    hi
}
#[cfg(test)]
impl Gear {
    pub(crate) fn predictor_for_tests(&self) -> &Predictor {
        &self.predictor
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::params::ForceLaw;

    /// The safeguard, without the predictor's help: starts anywhere on the branch, including
    /// the peak (dW/du = 0) and 90 deg.
    #[test]
    fn iteration_converges_from_any_start() {
        let shapes = [
            (0.2, 0.3, 0.24),
            (0.2, 0.106, 0.1),
            (0.1, 0.3, 0.3297),
            (1.0, 0.6, 0.2),
        ];
        let mut worst = 0;
        for (a, b, l0) in shapes {
            for law in [ForceLaw::Exact, ForceLaw::Paper] {
                let p = Params {
                    a,
                    b,
                    l0,
                    k_s: 1e4,
                    law,
                };
                let g = Gear::new(p).unwrap();
                let span = FRAC_PI_2 - g.alpha_peak;
                let starts = [0.0, 1e-9, 0.01, 0.3, 0.5, 0.7, 0.99, 1.0 - 1e-9, 1.0]
                    .map(|f| g.alpha_peak + f * span);
                for i in 0..=40 {
                    let f = f64::from(i) / 40.0;
                    let load = g.full_extension_load + f * (g.capacity - g.full_extension_load);
                    let load = load.min(g.capacity * (1.0 - 1e-12));
                    for start in starts {
                        let (s, c) = trig(start.min(FRAC_PI_2));
                        let ((c2, s2), ev, n) = g.iterate(load / p.k_s, (c * c, s * s));
                        let residual = (p.k_s * ev.w - load).abs();
                        let scale = load.abs().max(g.capacity);
                        assert!(residual <= 1e-9 * scale, "{p:?} {load} {start}: {residual}");
                        let alpha = alpha_from(c2, s2);
                        assert!(alpha >= g.alpha_peak && alpha <= FRAC_PI_2);
                        assert_eq!(ev, g.geo.eval_trig(c2, s2, s2.sqrt()));
                        worst = worst.max(n);
                    }
                }
            }
        }
        // 9 when written; with the predictor, real solves take <= 3 (see tests/solver.rs).
        assert!(worst <= 14, "{worst}");
    }
}
