//! Every figure of one landing, the only place they are computed (the
//! campaigns, certify, the drop tests and the reports read them), accumulated
//! point by point over the communication points t_n = n h as docs/drop-test.md
//! and docs/certification.md define them (trapezoidal integrals over the
//! points; tests/python/oracle/figures.py computes them again in numpy, for
//! the tests):
//!
//! - maxStroke x_max at its first index i_max, timeOfMaxStroke = i_max h;
//! - peakForce F_max, the largest force;
//! - absorbedEnergy, ∫ F dx from the first point with F > 0 to i_max;
//! - efficiency = absorbedEnergy / (F_max x_max);
//! - liftOffSpeed = -strokeRate at the first point at or after i_max where
//!   F <= 0 (NaN where the mass stays on the ground);
//! - bounceHeight = z_lo + max(v_lo, 0)² / (2 g (1 - λ)): the height above its
//!   touchdown point the carriage rises to after that lift-off (z_lo = -stroke
//!   and v_lo = liftOffSpeed there), with the lift on; NaN where it never lifts
//!   off, where it lifts off with λ >= 1 (it never comes back) or where the rig
//!   has no carriage height (a wheel of its own: the stroke is the strut's);
//! - damperDissipation = ∫ damping strokeRate² / n dt over the whole run, the
//!   damper's power: its share of the force is homogeneous of degree n in the
//!   stroke rate (1 linear, 2 orifice), so by Euler's theorem that share times
//!   strokeRate is damping strokeRate² / n;
//! - snapThrough, bottomed: whether the flag was ever set;
//! - peakSpringForce, the largest spring force (`gear.springForce`);
//! - peakPinForce, the largest pin force (`gear.pinForceA` .. `pinForceD`, the
//!   largest of the four at each point).
//!
//! - peakLoadFactor, inertiaLoadFactor, groundLoadFactor: the largest of the rig
//!   FMU's own outputs loadFactor, inertiaLoadFactor and groundLoadFactor
//!   (each read under the force the rig holds over the next step);
//! - peakTyreForce, the largest ground reaction (`rig.tyreForce`); maxDescent,
//!   the carriage's lowest point below touchdown, -min z (`rig.z`);
//! - the first cycle (docs/drop-test.md): it ends at the lift-off above or,
//!   where the mass stays on the ground, at the first point after i_max where
//!   strokeRate >= 0; netWork = ∫ F dx from the first point with F > 0 to its
//!   end, endOfCycleTime and strokeAtEndOfCycle there (NaN while it goes on);
//!   requiredEnergy = m v0² / 2 + m g (1 - λ) x_max, what the gear must absorb
//!   by the balance of the mass (the master's, from its parameters);
//! - the drop (scripts/certify, the carriage's view on either rig): the first
//!   rebound ends at the first point after the carriage's lowest one (the first
//!   minimum of z) where the ground reaction is back to 0 (a lift-off) or,
//!   before that, where v, having risen above 0, falls below 0 again (the top
//!   of a rebound on the ground); `Stop::FirstRebound` ends the landing there,
//!   so the figures are the drop's. dropAbsorbedEnergy = ∫ F dx from the first
//!   point with F != 0 at or before i_max (else t = 0) to i_max, summed as
//!   numpy's np.sum does (pairwise, [`pairwise_sum`]), dropEfficiency its
//!   ratio to F_max x_max (NaN unless both are positive); carriageLiftOffSpeed
//!   = v and carriageBounceHeight = z + max(v, 0)² / (2 g (1 - λ)) at the
//!   run's last point where that is a lift-off (ground reaction <= 0 after the
//!   lowest point; NaN otherwise, the bounce also where λ >= 1);
//!   peakBottomedForce, the largest force while bottomed (NaN if never), and
//!   the peaks of chosen member loads, each the value of the largest magnitude
//!   with its sign (the first such).
//!
//! The campaign's sums run in time order, so they can differ from numpy's
//! pairwise sums in the last bits; the drop's work is numpy's sum; every other
//! figure is one of the points' values.

/// One communication point: the rig's stroke and rate, the gear's force and
/// damping (∂force/∂strokeRate), spring force, largest pin force and flags, and
/// the rig's carriage and ground reaction.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Point {
    pub stroke: f64,
    pub stroke_rate: f64,
    pub force: f64,
    pub damping: f64,
    pub spring_force: f64,
    pub pin_force: f64,
    pub snap_through: bool,
    pub bottomed: bool,
    /// The carriage's height, m (0 at touchdown from dropHeight 0, up positive).
    pub z: f64,
    /// The carriage's velocity, m/s, up positive.
    pub v: f64,
    /// The ground reaction, N (the gear force on the single-mass rig).
    pub tyre_force: f64,
    /// The rig's gearForce / (m1 g).
    pub load_factor: f64,
    /// The rig's inertiaLoadFactor (FAR/CS 23.725, the lift applied mechanically).
    pub inertia_load_factor: f64,
    /// The rig's tyreForce / ((m1 + m2) g).
    pub ground_load_factor: f64,
}

/// Where a landing's first cycle or first rebound stands.
#[derive(Clone, Copy, Debug, Default)]
struct Rebound {
    /// First point after the lowest one with the ground reaction <= 0.
    lift_off: Option<usize>,
    /// First point after the lowest one with v > 0.
    rising: Option<usize>,
    /// First point after `rising` with v < 0.
    top: Option<usize>,
}

#[derive(Clone, Debug)]
pub struct Accumulator {
    h: f64,
    /// The damper force's degree in the stroke rate: 1 linear, 2 orifice.
    damper_degree: f64,
    n: usize,
    prev: Point,
    max_stroke: f64,
    i_max: usize,
    peak_force: f64,
    contact_from: Option<usize>,
    work: f64,
    absorbed: f64,
    /// (speed, stroke) at the lift-off.
    lift_off: Option<(f64, f64)>,
    dissipation: f64,
    snap_through: bool,
    bottomed: bool,
    peak_spring_force: f64,
    peak_pin_force: f64,
    /// The first cycle: where the lift-off is, the work and stroke there.
    lift_off_at: Option<(usize, f64, f64)>,
    /// The first point after i_max with strokeRate >= 0, the work and stroke there.
    stops_falling: Option<(usize, f64, f64)>,
    peak_load_factor: f64,
    peak_inertia_load_factor: f64,
    peak_ground_load_factor: f64,
    peak_tyre_force: f64,
    min_z: f64,
    /// The drop: the first point with F != 0, the work of each step (point n - 1
    /// to n at n - 1), the lowest point and the rebound after it.
    touch: Option<usize>,
    terms: Vec<f64>,
    i_low: usize,
    rebound: Rebound,
    peak_bottomed_force: f64,
    members: Vec<f64>,
}

/// The figures at the end of a landing.
#[derive(Clone, Debug, PartialEq)]
pub struct Figures {
    pub max_stroke: f64,
    pub time_of_max_stroke: f64,
    pub peak_force: f64,
    pub absorbed_energy: f64,
    pub efficiency: f64,
    pub lift_off_speed: f64,
    pub bounce_height: f64,
    pub damper_dissipation: f64,
    pub snap_through: bool,
    pub bottomed: bool,
    pub peak_spring_force: f64,
    pub peak_pin_force: f64,
    pub peak_load_factor: f64,
    pub inertia_load_factor: f64,
    pub ground_load_factor: f64,
    pub peak_tyre_force: f64,
    pub max_descent: f64,
    pub net_work: f64,
    pub end_of_cycle_time: f64,
    pub stroke_at_end_of_cycle: f64,
    pub drop_absorbed_energy: f64,
    pub drop_efficiency: f64,
    pub carriage_lift_off_speed: f64,
    pub carriage_bounce_height: f64,
    pub peak_bottomed_force: f64,
    /// The member loads' signed peaks, in the order they were pushed.
    pub member_peaks: Vec<f64>,
    /// The time of the last point, s.
    pub duration: f64,
}

impl Accumulator {
    /// Starts at t = 0 with the first point, for a linear damper.
    pub fn new(h: f64, p: Point) -> Accumulator {
        Accumulator::with_damper_degree(h, p, 1.0)
    }

    /// Starts at t = 0 with the first point; the damper force is homogeneous of
    /// `damper_degree` in the stroke rate (1 linear, 2 orifice).
    pub fn with_damper_degree(h: f64, p: Point, damper_degree: f64) -> Accumulator {
        Accumulator {
            h,
            damper_degree,
            n: 0,
            prev: p,
            max_stroke: p.stroke,
            i_max: 0,
            peak_force: p.force,
            contact_from: (p.force > 0.0).then_some(0),
            work: 0.0,
            absorbed: 0.0,
            lift_off: (p.force <= 0.0).then_some((-p.stroke_rate, p.stroke)),
            dissipation: 0.0,
            snap_through: p.snap_through,
            bottomed: p.bottomed,
            peak_spring_force: p.spring_force,
            peak_pin_force: p.pin_force,
            lift_off_at: (p.force <= 0.0).then_some((0, 0.0, p.stroke)),
            stops_falling: None,
            peak_load_factor: p.load_factor,
            peak_inertia_load_factor: p.inertia_load_factor,
            peak_ground_load_factor: p.ground_load_factor,
            peak_tyre_force: p.tyre_force,
            min_z: p.z,
            touch: (p.force != 0.0).then_some(0),
            terms: Vec::new(),
            i_low: 0,
            rebound: Rebound::default(),
            peak_bottomed_force: if p.bottomed { p.force } else { f64::NAN },
            members: Vec::new(),
        }
    }

    /// The member loads at the current point (the first point's after `new`,
    /// each later point's after `push`): their signed peaks are kept.
    pub fn members(&mut self, values: &[f64]) {
        if self.members.len() != values.len() {
            self.members = values.to_vec();
            return;
        }
        for (peak, &x) in self.members.iter_mut().zip(values) {
            if x.abs() > peak.abs() {
                *peak = x;
            }
        }
    }

    /// The next communication point.
    #[inline]
    pub fn push(&mut self, p: Point) {
        let q = self.prev;
        self.n += 1;
        if self.contact_from.is_some() {
            self.work += 0.5 * (p.force + q.force) * (p.stroke - q.stroke);
        } else if p.force > 0.0 {
            self.contact_from = Some(self.n);
        }
        // Divided by 1 (linear) the same bits as the product.
        let degree = self.damper_degree;
        let power = |x: &Point| x.damping * (x.stroke_rate * x.stroke_rate) / degree;
        self.dissipation += 0.5 * (power(&q) + power(&p)) * self.h;
        if p.force > self.peak_force {
            self.peak_force = p.force;
        }
        if p.spring_force > self.peak_spring_force {
            self.peak_spring_force = p.spring_force;
        }
        if p.pin_force > self.peak_pin_force {
            self.peak_pin_force = p.pin_force;
        }
        if p.stroke > self.max_stroke {
            self.max_stroke = p.stroke;
            self.i_max = self.n;
            self.absorbed = self.work;
            self.lift_off = None;
        }
        if self.lift_off.is_none() && p.force <= 0.0 {
            self.lift_off = Some((-p.stroke_rate, p.stroke));
        }
        self.snap_through |= p.snap_through;
        self.bottomed |= p.bottomed;
        self.first_cycle(&p);
        self.drop(&q, &p);
        self.prev = p;
    }

    fn first_cycle(&mut self, p: &Point) {
        let n = self.n;
        if self.i_max == n {
            self.lift_off_at = None;
            self.stops_falling = None;
        }
        if self.lift_off_at.is_none() && p.force <= 0.0 {
            self.lift_off_at = Some((n, self.work, p.stroke));
        }
        if self.stops_falling.is_none() && n > self.i_max && p.stroke_rate >= 0.0 {
            self.stops_falling = Some((n, self.work, p.stroke));
        }
    }

    fn drop(&mut self, q: &Point, p: &Point) {
        let n = self.n;
        self.terms
            .push(0.5 * (p.force + q.force) * (p.stroke - q.stroke));
        if self.touch.is_none() && p.force != 0.0 {
            self.touch = Some(n);
        }
        self.peak_load_factor = self.peak_load_factor.max_of(p.load_factor);
        self.peak_inertia_load_factor = self.peak_inertia_load_factor.max_of(p.inertia_load_factor);
        self.peak_ground_load_factor = self.peak_ground_load_factor.max_of(p.ground_load_factor);
        self.peak_tyre_force = self.peak_tyre_force.max_of(p.tyre_force);
        if p.bottomed && (self.peak_bottomed_force.is_nan() || p.force > self.peak_bottomed_force) {
            self.peak_bottomed_force = p.force;
        }
        if -p.z > -self.min_z {
            self.min_z = p.z;
            self.i_low = n;
            self.rebound = Rebound::default();
            return;
        }
        let r = &mut self.rebound;
        if r.lift_off.is_none() && p.tyre_force <= 0.0 {
            r.lift_off = Some(n);
        }
        match r.rising {
            None if p.v > 0.0 => r.rising = Some(n),
            Some(_) if r.top.is_none() && p.v < 0.0 => r.top = Some(n),
            _ => {}
        }
    }

    /// The point where the first rebound ends (see the module's doc), once
    /// it has.
    pub fn rebound_end(&self) -> Option<usize> {
        match (self.rebound.lift_off, self.rebound.top) {
            (Some(a), Some(b)) => Some(a.min(b)),
            (a, b) => a.or(b),
        }
    }

    /// Whether the mass has left the ground after its largest stroke so far.
    pub fn lifted_off(&self) -> bool {
        self.lift_off.is_some()
    }

    /// The figures; `descent` = g (1 - λ), m/s², where the stroke is the
    /// carriage's depth below its touchdown point (the single-mass rig), None
    /// otherwise (no bounce height).
    pub fn figures(&self, descent: Option<f64>) -> Figures {
        self.figures_of_carriage(descent, descent.unwrap_or(f64::NAN))
    }

    /// The figures; `descent` as for [`Accumulator::figures`], and the
    /// carriage's own `carriage_descent` = g (1 - λ) on either rig, for its
    /// bounce after the drop's lift-off.
    pub fn figures_of_carriage(&self, descent: Option<f64>, carriage_descent: f64) -> Figures {
        let bounce = match (self.lift_off, descent) {
            (Some((speed, stroke)), Some(a)) => bounce_height(-stroke, speed, a),
            _ => f64::NAN,
        };
        let cycle = match (self.lift_off_at, self.stops_falling) {
            (Some(end), _) | (None, Some(end)) => end,
            (None, None) => (usize::MAX, f64::NAN, f64::NAN),
        };
        let first = self.touch.filter(|&i| i <= self.i_max).unwrap_or(0);
        let drop_absorbed = 0.0 + pairwise_sum(&self.terms[first..self.i_max]);
        let drop_efficiency = if self.peak_force > 0.0 && self.max_stroke > 0.0 {
            drop_absorbed / (self.peak_force * self.max_stroke)
        } else {
            f64::NAN
        };
        let last = &self.prev;
        let lifts_off = last.tyre_force <= 0.0 && self.n > self.i_low;
        let (carriage_speed, carriage_bounce) = if !lifts_off {
            (f64::NAN, f64::NAN)
        } else {
            (last.v, bounce_height(last.z, last.v, carriage_descent))
        };
        Figures {
            max_stroke: self.max_stroke,
            time_of_max_stroke: self.i_max as f64 * self.h,
            peak_force: self.peak_force,
            absorbed_energy: self.absorbed,
            efficiency: self.absorbed / (self.peak_force * self.max_stroke),
            lift_off_speed: self.lift_off.map_or(f64::NAN, |(speed, _)| speed),
            bounce_height: bounce,
            damper_dissipation: self.dissipation,
            snap_through: self.snap_through,
            bottomed: self.bottomed,
            peak_spring_force: self.peak_spring_force,
            peak_pin_force: self.peak_pin_force,
            peak_load_factor: self.peak_load_factor,
            inertia_load_factor: self.peak_inertia_load_factor,
            ground_load_factor: self.peak_ground_load_factor,
            peak_tyre_force: self.peak_tyre_force,
            max_descent: -self.min_z,
            net_work: cycle.1,
            end_of_cycle_time: if cycle.0 == usize::MAX {
                f64::NAN
            } else {
                cycle.0 as f64 * self.h
            },
            stroke_at_end_of_cycle: cycle.2,
            drop_absorbed_energy: drop_absorbed,
            drop_efficiency,
            carriage_lift_off_speed: carriage_speed,
            carriage_bounce_height: carriage_bounce,
            peak_bottomed_force: self.peak_bottomed_force,
            member_peaks: self.members.clone(),
            duration: self.n as f64 * self.h,
        }
    }
}

/// The larger of two figures, the first where they tie (a running peak).
trait MaxOf {
    fn max_of(self, x: f64) -> f64;
}

impl MaxOf for f64 {
    #[inline]
    fn max_of(self, x: f64) -> f64 {
        if x > self {
            x
        } else {
            self
        }
    }
}

/// The sum of `terms` as numpy's `np.sum` of a float64 array adds them
/// (pairwise_sum in numpy's loops: eight running sums over blocks of at most
/// 128 terms, halves above), so that a figure summed here has numpy's bits.
pub fn pairwise_sum(terms: &[f64]) -> f64 {
    let n = terms.len();
    if n < 8 {
        let mut sum = 0.0;
        for &x in terms {
            sum += x;
        }
        sum
    } else if n <= 128 {
        let mut r = [0.0; 8];
        r.copy_from_slice(&terms[..8]);
        let whole = n - n % 8;
        let mut i = 8;
        while i < whole {
            for (j, rj) in r.iter_mut().enumerate() {
                *rj += terms[i + j];
            }
            i += 8;
        }
        let mut sum = ((r[0] + r[1]) + (r[2] + r[3])) + ((r[4] + r[5]) + (r[6] + r[7]));
        for &x in &terms[whole..] {
            sum += x;
        }
        sum
    } else {
        let mut half = n / 2;
        half -= half % 8;
        pairwise_sum(&terms[..half]) + pairwise_sum(&terms[half..])
    }
}

/// The highest point above the touchdown point of a carriage that leaves the
/// ground at height `z` (m, up positive) rising at `v` (m/s) under the net
/// downward acceleration `descent` = g (1 - λ) (m/s²): `z + v² / (2 descent)`,
/// or `z` itself when it already falls; NaN where `descent` <= 0 (it never
/// comes back down).
pub fn bounce_height(z: f64, v: f64, descent: f64) -> f64 {
    if descent > 0.0 {
        let up = v.max(0.0);
        z + up * up / (2.0 * descent)
    } else {
        f64::NAN
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn point(stroke: f64, stroke_rate: f64, force: f64, damping: f64) -> Point {
        Point {
            stroke,
            stroke_rate,
            force,
            damping,
            spring_force: 2.0 * force,
            pin_force: 3.0 * force,
            ..Point::default()
        }
    }

    /// A linear spring F = k x under a mass bouncing as x = A sin(w t): the
    /// absorbed energy is k A² / 2, the efficiency 1/2, the lift-off speed A w.
    #[test]
    fn linear_spring_closed_form() {
        let (k, a, w) = (1e5, 0.05, 50.0);
        let h = 1e-5;
        let steps = (std::f64::consts::PI / w / h) as usize + 10;
        let at = |n: usize| {
            let t = n as f64 * h;
            let x = a * (w * t).sin();
            point(x, a * w * (w * t).cos(), (k * x).max(0.0), 3.0)
        };
        let mut m = Accumulator::new(h, at(0));
        for n in 1..=steps {
            m.push(at(n));
        }
        let f = m.figures(Some(9.81));
        assert!(
            (f.max_stroke - a).abs() < 1e-8,
            "sampled at h: within a (w h)² / 2"
        );
        assert!((f.time_of_max_stroke - std::f64::consts::FRAC_PI_2 / w).abs() < 2e-5);
        assert!((f.peak_force - k * a).abs() < 1e-3);
        assert_eq!(f.peak_spring_force, 2.0 * f.peak_force);
        assert_eq!(f.peak_pin_force, 3.0 * f.peak_force);
        assert!((f.absorbed_energy / (0.5 * k * a * a) - 1.0).abs() < 1e-6);
        assert!((f.efficiency - 0.5).abs() < 1e-6);
        assert!((f.lift_off_speed - a * w).abs() < 1e-3);
        // ∫ c (A w cos)² dt over steps h = c A² w² (T/2 + ...) ~ trapezoid of the samples
        let exact = 3.0 * (a * w).powi(2) * (steps as f64 * h) / 2.0;
        assert!((f.damper_dissipation / exact - 1.0).abs() < 0.01);
        // It leaves at x = 0 rising at A w: the ballistic height (A w)² / (2 g).
        let ballistic = (a * w).powi(2) / (2.0 * 9.81);
        assert!(
            (f.bounce_height / ballistic - 1.0).abs() < 1e-3,
            "{}",
            f.bounce_height
        );
        assert!(m.figures(None).bounce_height.is_nan(), "no carriage height");
        assert!(
            m.figures(Some(0.0)).bounce_height.is_nan(),
            "lift 1: it never comes back"
        );
        // An orifice damper's damping 2 c |v| v: the power c |v|³ is half of damping v².
        let mut q = Accumulator::with_damper_degree(h, at(0), 2.0);
        let mut linear = Accumulator::new(h, at(0));
        for n in 1..=steps {
            q.push(at(n));
            linear.push(at(n));
        }
        let (fq, fl) = (q.figures(None), linear.figures(None));
        assert_eq!(fq.damper_dissipation, fl.damper_dissipation / 2.0);
    }

    /// The same bounce seen from the carriage (z = -x, v = -dx/dt, the ground
    /// reaction the spring's): the first rebound ends at the lift-off, at
    /// t = pi / w, rising at A w; the first cycle too, with no net work.
    #[test]
    fn the_drop_and_the_first_cycle_of_a_linear_spring() {
        let (k, a, w) = (1e5, 0.05, 50.0);
        let h = 1e-5;
        let at = |n: usize| {
            let t = n as f64 * h;
            let x = a * (w * t).sin();
            let xd = a * w * (w * t).cos();
            let f = (k * x).max(0.0);
            Point {
                z: -x,
                v: -xd,
                tyre_force: f,
                load_factor: f / 400.0,
                inertia_load_factor: f / 400.0 + 0.5,
                ground_load_factor: f / 400.0,
                bottomed: x > 0.9 * a,
                ..point(x, xd, f, 0.0)
            }
        };
        let mut m = Accumulator::new(h, at(0));
        let mut n = 0;
        while m.rebound_end().is_none() {
            n += 1;
            m.push(at(n));
            m.members(&[-(n as f64).min(100.0), 1.0]);
        }
        let t_end = n as f64 * h;
        assert!(
            (t_end - std::f64::consts::PI / w).abs() < 2.0 * h,
            "{t_end}"
        );
        let f = m.figures_of_carriage(Some(9.81), 9.81);
        assert!((f.max_descent - a).abs() < 1e-8);
        assert_eq!(f.peak_tyre_force, f.peak_force);
        assert_eq!(f.inertia_load_factor, f.peak_force / 400.0 + 0.5);
        assert!((f.drop_absorbed_energy / (0.5 * k * a * a) - 1.0).abs() < 1e-6);
        assert!((f.drop_efficiency - 0.5).abs() < 1e-6);
        assert!((f.carriage_lift_off_speed - a * w).abs() < 1e-3);
        let ballistic = (a * w).powi(2) / (2.0 * 9.81);
        assert!((f.carriage_bounce_height / ballistic - 1.0).abs() < 1e-3);
        assert!((f.end_of_cycle_time - t_end).abs() < 1e-12);
        assert!(f.net_work.abs() < 1e-6 * 0.5 * k * a * a, "{}", f.net_work);
        assert_eq!(f.peak_bottomed_force, f.peak_force);
        assert_eq!(f.member_peaks, vec![-100.0, 1.0]);
        assert!((f.duration - t_end).abs() < 1e-12);
    }

    /// A carriage that stays on the ground: its rebound ends at its top (v
    /// back below 0), not at a lift-off; the first cycle where the stroke
    /// stops falling.
    #[test]
    fn a_rebound_on_the_ground_ends_at_its_top() {
        let h = 0.1;
        let zs = [0.0, -0.1, -0.2, -0.15, -0.1, -0.12, -0.3];
        let p = |i: usize| {
            let z = zs[i];
            let v = if i == 0 { -1.0 } else { (z - zs[i - 1]) / h };
            Point {
                z,
                v,
                tyre_force: 1.0,
                ..point(-z, -v, 1.0, 0.0)
            }
        };
        let mut m = Accumulator::new(h, p(0));
        let mut ends = Vec::new();
        let mut cycle = Vec::new();
        for i in 1..zs.len() {
            m.push(p(i));
            ends.push(m.rebound_end());
            cycle.push(m.figures(None).end_of_cycle_time / h);
        }
        // lowest at 2, rising at 3, falling at 5; a new low at 6 starts over
        assert_eq!(ends, [None, None, None, None, Some(5), None]);
        // the stroke stops falling at 5 (strokeRate 0.2 >= 0), after its largest at 2
        assert!(cycle[..4].iter().all(|t| t.is_nan()), "{cycle:?}");
        assert!((cycle[4] - 5.0).abs() < 1e-9, "{cycle:?}");
        assert!(
            cycle[5].is_nan(),
            "the new largest stroke at 6 starts the cycle again"
        );
        assert!(
            m.figures(None).carriage_lift_off_speed.is_nan(),
            "it never lifts off"
        );
    }

    /// numpy's pairwise sum: exact on integers at every length, and on one
    /// case whose rounding depends on the order, the blocks' order.
    #[test]
    fn pairwise_sum_of_numpy() {
        for n in 0..300_usize {
            let terms: Vec<f64> = (0..n).map(|i| i as f64).collect();
            assert_eq!(pairwise_sum(&terms), (n * n.saturating_sub(1) / 2) as f64);
        }
        // 1 then sixteen 2^-53: sequentially each is lost; in blocks of
        // eight they add up first.
        let mut terms = vec![1.0];
        terms.extend(std::iter::repeat(f64::EPSILON / 2.0).take(16));
        let sequential: f64 = terms.iter().sum();
        assert_eq!(sequential, 1.0);
        assert!(pairwise_sum(&terms) > 1.0);
    }

    #[test]
    fn bounce_height_is_the_ballistic_apex() {
        // 2 m/s up from the touchdown point under 9.81: 0.2039 m.
        assert!((bounce_height(0.0, 2.0, 9.81) - 4.0 / 19.62).abs() < 1e-15);
        // Lifting off 1 cm below the touchdown point (a damper pulling the wheel off).
        assert!((bounce_height(-0.01, 1.0, 9.81) - (-0.01 + 1.0 / 19.62)).abs() < 1e-15);
        // Already falling: its apex is where it is.
        assert_eq!(bounce_height(-0.01, -0.3, 9.81), -0.01);
        assert!(bounce_height(0.0, 1.0, -1.0).is_nan());
    }

    #[test]
    fn stays_on_the_ground_and_first_argmax() {
        let h = 0.1;
        let mut m = Accumulator::new(h, point(0.0, 1.0, 0.0, 0.0));
        for (x, f) in [(0.1, 1.0), (0.2, 2.0), (0.2, 1.5), (0.15, 1.0), (0.2, 0.5)] {
            m.push(point(x, 0.0, f, 0.0));
        }
        let f = m.figures(Some(9.81));
        assert_eq!(f.max_stroke, 0.2);
        assert_eq!(f.time_of_max_stroke, 2.0 * h, "the first of equal maxima");
        assert!(f.lift_off_speed.is_nan());
        assert!(f.bounce_height.is_nan(), "never lifts off");
        // from the first point with a force (n = 1) to the first maximum (n = 2)
        assert_eq!(f.absorbed_energy, 0.5 * (2.0 + 1.0) * (0.2 - 0.1));
    }
}
