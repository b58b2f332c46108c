//! Cold-start guess for the equilibrium: a table of the inverse load law.
//!
//! In `s = sqrt(1 - W/capacity)` the inverse `u(s)` (u = cos^2 alpha) is smooth over the whole
//! stable branch, including the peak, where `W(u)` has a maximum and `u(W)` a square-root
//! branch point. A piecewise cubic Hermite fit of `u(s)` lands close enough that one Newton step
//! reaches the solver tolerance. The table is in `W / k_s`, so it does not depend on k_s.
//!
//! Nodes are uniform in the spring length L, not in u: W carries a `1/L` term, which is very
//! curved near full extension when b is close to a/2 (L -> b - a/2 small); `du = L dL / (ab)`
//! packs the nodes there.

use crate::geometry::{Eval, Geometry};

/// Intervals of the table, uniform in L from alpha = 90 deg to the peak.
const INTERVALS: usize = 32;
const NODES: usize = INTERVALS + 1;

#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Predictor {
    /// Node abscissae, decreasing from full extension (index 0) to the peak (0).
    s: [f64; NODES],
    /// cos^2 alpha at the nodes.
    u: [f64; NODES],
    /// du/ds at the nodes.
    du_ds: [f64; NODES],
    /// Bound on |u_guess - u_true|, measured at interval midpoints.
    pub tolerance: f64,
    c2_peak: f64,
    s2_peak: f64,
    cap: f64,
}

impl Predictor {
    /// `cap` is W/k_s at the peak `(c2_peak, s2_peak)`.
    pub fn build(geo: &Geometry, c2_peak: f64, s2_peak: f64, cap: f64) -> Predictor {
        let mut table = Predictor {
            s: [0.0; NODES],
            u: [0.0; NODES],
            du_ds: [0.0; NODES],
            tolerance: 0.0,
            c2_peak,
            s2_peak,
            cap,
        };
        for j in 0..NODES {
            let ev = table.eval_at(geo, j as f64 / INTERVALS as f64);
            table.u[j] = ev.c2;
            if j == INTERVALS {
                // Near the peak s ~ sqrt(-w_uu / (2 cap)) (u_peak - u).
                table.s[j] = 0.0;
                table.du_ds[j] = -(2.0 * cap / -ev.w_uu).sqrt();
            } else {
                let s = table.s_of(ev.w);
                table.s[j] = s;
                table.du_ds[j] = -2.0 * cap * s / ev.w_u;
            }
        }
        // Degenerate slopes (should not occur on a valid branch) fall back to secants.
        for j in 0..NODES {
            if !table.du_ds[j].is_finite() {
                let (i, k) = if j == INTERVALS {
                    (j - 1, j)
                } else {
                    (j, j + 1)
                };
                table.du_ds[j] = (table.u[k] - table.u[i]) / (table.s[k] - table.s[i]);
            }
        }
        let mut worst: f64 = 0.0;
        for j in 0..INTERVALS {
            let ev = table.eval_at(geo, (j as f64 + 0.5) / INTERVALS as f64);
            let guess = table.guess_u(ev.w);
            worst = worst.max((guess - ev.c2).abs());
        }
        table.tolerance = if worst.is_finite() {
            2.0 * worst + 4.0 * f64::EPSILON * c2_peak
        } else {
            f64::INFINITY
        };
        table
    }

    /// Evaluation at `L = bm + frac (L_peak - bm)`, with sin^2 formed without cancellation
    /// near alpha = 0.
    fn eval_at(&self, geo: &Geometry, frac: f64) -> Eval {
        let bm = geo.bm;
        let l_peak = geo.spring_length(self.c2_peak, self.s2_peak);
        let l = bm + frac * (l_peak - bm);
        let c2 = if frac >= 1.0 {
            self.c2_peak
        } else {
            ((l - bm) * (l + bm) / (2.0 * geo.ab)).clamp(0.0, self.c2_peak)
        };
        let s2 = self.s2_peak + (self.c2_peak - c2);
        geo.eval_trig(c2, s2, s2.sqrt())
    }

    fn s_of(&self, w: f64) -> f64 {
        (1.0 - w / self.cap).max(0.0).sqrt()
    }

    /// Guessed cos^2 alpha for the normalised load `w` (W / k_s).
    pub fn guess_u(&self, w: f64) -> f64 {
        let s = self.s_of(w);
        if s.is_nan() {
            return self.u[INTERVALS];
        }
        if s >= self.s[0] {
            return 0.0;
        }
        // s is decreasing in the index: find j with s[j] >= s > s[j + 1].
        let (mut lo, mut hi) = (0, INTERVALS);
        while hi - lo > 1 {
            let mid = (lo + hi) / 2;
            if self.s[mid] >= s {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        let (x0, x1) = (self.s[hi], self.s[lo]);
        let width = x1 - x0;
        let t = ((s - x0) / width).clamp(0.0, 1.0);
        let (t2, t3) = (t * t, t * t * t);
        let u = (2.0 * t3 - 3.0 * t2 + 1.0) * self.u[hi]
            + (t3 - 2.0 * t2 + t) * width * self.du_ds[hi]
            + (3.0 * t2 - 2.0 * t3) * self.u[lo]
            + (t3 - t2) * width * self.du_ds[lo];
        if u.is_finite() {
            u.clamp(0.0, self.c2_peak)
        } else {
            self.u[hi] + t * (self.u[lo] - self.u[hi])
        }
    }

    /// (cos^2, sin^2) of the guess, sin^2 measured from the peak to keep precision at small alpha.
    pub fn guess_trig(&self, w: f64) -> (f64, f64) {
        let u = self.guess_u(w);
        (u, self.s2_peak + (self.c2_peak - u))
    }
}

#[cfg(test)]
mod tests {
    use crate::params::{ForceLaw, Params};
    use crate::Gear;

    #[test]
    fn guesses_are_within_the_measured_tolerance() {
        for (a, b, l0) in [
            (0.2, 0.3, 0.24),
            (0.2, 0.106, 0.1),
            (0.1, 0.29, 0.3),
            (1.0, 0.6, 0.2),
        ] {
            for law in [ForceLaw::Exact, ForceLaw::Paper] {
                let p = Params {
                    a,
                    b,
                    l0,
                    k_s: 1.0,
                    law,
                };
                let g = Gear::new(p).unwrap();
                let t = g.predictor_for_tests();
                // One Newton step from the guess must reach ~1e-13: tight for usual shapes.
                let limit = if b > 0.75 * a { 2e-6 } else { 1e-4 };
                assert!(t.tolerance < limit, "{p:?} {}", t.tolerance);
                if p.a == 0.2 && p.b == 0.3 {
                    assert!(t.tolerance < 1e-7);
                }
                for i in 0..=997 {
                    let alpha = g.alpha_peak()
                        + (std::f64::consts::FRAC_PI_2 - g.alpha_peak()) * f64::from(i) / 997.0;
                    let c = alpha.cos();
                    let guess = t.guess_u(g.load_at(alpha));
                    assert!((guess - c * c).abs() <= t.tolerance, "{p:?} {alpha}");
                }
            }
        }
    }
}
