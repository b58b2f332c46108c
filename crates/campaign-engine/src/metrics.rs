//! The figures of one landing, accumulated point by point over the
//! communication points t_n = n h, as scripts/drop_test_report/metrics.py and
//! docs/drop-test.md define them (trapezoidal integrals over the points):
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
//! The sums run in time order, so they can differ from numpy's pairwise sums in
//! the last bits; every other figure is one of the points' values.

/// One communication point: the rig's stroke and rate, the gear's force and
/// damping (∂force/∂strokeRate), spring force, largest pin force and flags.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Point {
    pub stroke: f64,
    pub stroke_rate: f64,
    pub force: f64,
    pub damping: f64,
    pub spring_force: f64,
    pub pin_force: f64,
    pub snap_through: bool,
    pub bottomed: bool,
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
        self.prev = p;
    }

    /// Whether the mass has left the ground after its largest stroke so far.
    pub fn lifted_off(&self) -> bool {
        self.lift_off.is_some()
    }

    /// The figures; `descent` = g (1 - λ), m/s², where the stroke is the
    /// carriage's depth below its touchdown point (the single-mass rig), None
    /// otherwise (no bounce height).
    pub fn figures(&self, descent: Option<f64>) -> Figures {
        let bounce = match (self.lift_off, descent) {
            (Some((speed, stroke)), Some(a)) => bounce_height(-stroke, speed, a),
            _ => f64::NAN,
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
        }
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
            snap_through: false,
            bottomed: false,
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
