//! Cold-start guess for the equilibrium: a table of the inverse load law.
//!
//! In `s = sqrt(1 - W/capacity)` the inverse of the load law is smooth over the whole stable
//! branch, including the peak, where `W` has a maximum and the plain inverse a square-root
//! branch point. The table holds `v = 1/L` against s: `W = k_s g (1 - L0 v)` with g nearly
//! constant where L is small, so `v` is close to quadratic in s even when b - a/2 is tiny and W
//! spans decades near full extension. A piecewise cubic Hermite fit lands close enough that
//! one Newton step reaches the solver tolerance. Nodes are uniform in L. The table is in
//! `W / k_s`, so it does not depend on k_s.

use crate::geometry::{Eval, Geometry};

/// Intervals of the table, uniform in L from alpha = 90 deg to the peak.
const INTERVALS: usize = 32;
const NODES: usize = INTERVALS + 1;
/// Buckets uniform in s over `[0, s[0])`, each naming the interval its top lies in, so a guess
/// finds its interval in a step or two instead of a binary search.
const BUCKETS: usize = 64;

#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Predictor {
    /// Node abscissae, decreasing from full extension (index 0) to the peak (0).
    s: [f64; NODES],
    /// 1/L at the nodes.
    v: [f64; NODES],
    /// dv/ds at the nodes.
    dv_ds: [f64; NODES],
    /// Bound on |u_guess - u_true| in each interval, from the midpoints of it and its
    /// neighbours; local, because u spans decades near full extension when b - a/2 is small.
    tolerance: [f64; INTERVALS],
    /// Per bucket: the last interval whose upper node is at or above the bucket's top.
    bucket_start: [u8; BUCKETS],
    /// BUCKETS / s[0]
    bucket_scale: f64,
    c2_peak: f64,
    s2_peak: f64,
    cap: f64,
    bm: f64,
    bp: f64,
    ab: f64,
}

impl Predictor {
    /// `cap` is W/k_s at the peak `(c2_peak, s2_peak)`.
    pub fn build(geo: &Geometry, c2_peak: f64, s2_peak: f64, cap: f64) -> Predictor {
        let mut table = Predictor {
            s: [0.0; NODES],
            v: [0.0; NODES],
            dv_ds: [0.0; NODES],
            bm: geo.bm,
            bp: geo.bp,
            ab: geo.ab,
            tolerance: [f64::INFINITY; INTERVALS],
            bucket_start: [0; BUCKETS],
            bucket_scale: 0.0,
            c2_peak,
            s2_peak,
            cap,
        };
        for j in 0..NODES {
            let ev = table.eval_at(geo, j as f64 / INTERVALS as f64);
            let l = ev.length;
            table.v[j] = 1.0 / l;
            // dv/du = -(dL/du) / L^2 = -ab / L^3
            let dv_du = -geo.ab / (l * l * l);
            let du_ds = if j == INTERVALS {
                // Near the peak s ~ sqrt(-w_uu / (2 cap)) (u_peak - u).
                table.s[j] = 0.0;
                -(2.0 * cap / -ev.w_uu).sqrt()
            } else {
                let s = table.s_of(ev.w);
                table.s[j] = s;
                -2.0 * cap * s / ev.w_u
            };
            table.dv_ds[j] = dv_du * du_ds;
        }
        // Degenerate slopes (should not occur on a valid branch) fall back to secants.
        for j in 0..NODES {
            if !table.dv_ds[j].is_finite() {
                let (i, k) = if j == INTERVALS {
                    (j - 1, j)
                } else {
                    (j, j + 1)
                };
                table.dv_ds[j] = (table.v[k] - table.v[i]) / (table.s[k] - table.s[i]);
            }
        }
        table.bucket_scale = BUCKETS as f64 / table.s[0];
        for k in 0..BUCKETS {
            let top = (k + 1) as f64 / table.bucket_scale;
            let last = (0..INTERVALS)
                .rev()
                .find(|&j| table.s[j] >= top)
                .unwrap_or(0);
            table.bucket_start[k] = last as u8;
        }
        let mut error = [0.0; INTERVALS];
        for (j, e) in error.iter_mut().enumerate() {
            let ev = table.eval_at(geo, (j as f64 + 0.5) / INTERVALS as f64);
            let (guess, _) = table.guess(ev.w);
            *e = (guess.0 - ev.c2).abs();
        }
        for j in 0..INTERVALS {
            let near = &error[j.saturating_sub(1)..(j + 2).min(INTERVALS)];
            let worst = near.iter().fold(0.0_f64, |m, &e| m.max(e));
            let tol = 2.0 * worst + 4.0 * f64::EPSILON * table.u_at(j + 1);
            table.tolerance[j] = if tol.is_finite() { tol } else { f64::INFINITY };
        }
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

    /// cos^2 alpha at node j.
    fn u_at(&self, j: usize) -> f64 {
        let l = 1.0 / self.v[j];
        (l - self.bm) * (l + self.bm) / (2.0 * self.ab)
    }

    fn s_of(&self, w: f64) -> f64 {
        (1.0 - w / self.cap).max(0.0).sqrt()
    }

    /// Guessed `1/L` for the normalised load `w` (W / k_s), and the interval used.
    fn guess_v(&self, w: f64) -> (f64, usize) {
        let s = self.s_of(w);
        if s.is_nan() {
            return (self.v[INTERVALS], INTERVALS - 1);
        }
        if s >= self.s[0] {
            return (self.v[0], 0);
        }
        // s is decreasing in the index: the interval is the last j < INTERVALS with
        // s[j] >= s, found from s's bucket. Down only if rounding put s above its bucket's
        // top (s[0] > s ends it); up past the nodes inside the bucket.
        // Via i64: a signed conversion is one instruction, an unsigned one a branchy pair.
        let bucket = ((s * self.bucket_scale) as i64).clamp(0, BUCKETS as i64 - 1) as usize;
        let mut lo = usize::from(self.bucket_start[bucket]);
        while self.s[lo] < s {
            lo -= 1;
        }
        while lo + 1 < INTERVALS && self.s[lo + 1] >= s {
            lo += 1;
        }
        let hi = lo + 1;
        let (x0, x1) = (self.s[hi], self.s[lo]);
        let width = x1 - x0;
        let t = ((s - x0) / width).clamp(0.0, 1.0);
        let (t2, t3) = (t * t, t * t * t);
        let v = (2.0 * t3 - 3.0 * t2 + 1.0) * self.v[hi]
            + (t3 - 2.0 * t2 + t) * width * self.dv_ds[hi]
            + (3.0 * t2 - 2.0 * t3) * self.v[lo]
            + (t3 - t2) * width * self.dv_ds[lo];
        let v = if v.is_finite() {
            v.clamp(self.v[INTERVALS], self.v[0])
        } else {
            self.v[hi] + t * (self.v[lo] - self.v[hi])
        };
        (v, lo)
    }

    /// Guessed (cos^2, sin^2) for the normalised load `w`, each from L without cancellation,
    /// and a bound on the error of the guessed cos^2.
    pub fn guess(&self, w: f64) -> ((f64, f64), f64) {
        let (v, interval) = self.guess_v(w);
        let l = 1.0 / v;
        let c2 = ((l - self.bm) * (l + self.bm) / (2.0 * self.ab)).clamp(0.0, self.c2_peak);
        let s2 = ((self.bp - l) * (self.bp + l) / (2.0 * self.ab)).clamp(self.s2_peak, 1.0);
        let tol = self
            .tolerance
            .get(interval)
            .copied()
            .unwrap_or(f64::INFINITY);
        ((c2, s2), tol)
    }
}

#[cfg(test)]
mod tests {
    use super::INTERVALS;
    use crate::params::{ForceLaw, Params};
    use crate::Gear;

    #[test]
    fn buckets_find_the_interval_a_search_finds() {
        for (a, b, l0) in [(0.2, 0.3, 0.24), (0.2, 0.106, 0.1), (1.0, 0.6, 0.2)] {
            let p = Params {
                a,
                b,
                l0,
                k_s: 1.0,
                law: ForceLaw::Exact,
            };
            let g = Gear::new(p).unwrap();
            let t = g.predictor_for_tests();
            let expected = |s: f64| (0..INTERVALS).rev().find(|&j| t.s[j] >= s).unwrap();
            // Every node exactly, its neighbours in floating point, and a fine grid.
            let mut probes: Vec<f64> = t.s[1..]
                .iter()
                .flat_map(|&x| {
                    [
                        x,
                        f64::from_bits(x.to_bits() + 1),
                        f64::from_bits(x.to_bits().max(1) - 1),
                    ]
                })
                .collect();
            probes.extend((0..10_000).map(|i| t.s[0] * f64::from(i) / 10_000.0));
            for s in probes.into_iter().filter(|&s| s < t.s[0]) {
                // w from s, then s back from w as guess_v forms it.
                let w = t.cap * (1.0 - s * s);
                let s = t.s_of(w);
                if s >= t.s[0] {
                    continue;
                }
                assert_eq!(t.guess_v(w).1, expected(s), "{p:?} s = {s}");
            }
        }
    }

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
                let worst = t.tolerance.iter().fold(0.0_f64, |m, &e| m.max(e));
                assert!(worst < limit, "{p:?} {worst}");
                if p.a == 0.2 && p.b == 0.3 {
                    assert!(worst < 1e-7, "{worst}");
                }
                for i in 0..=997 {
                    let alpha = g.alpha_peak()
                        + (std::f64::consts::FRAC_PI_2 - g.alpha_peak()) * f64::from(i) / 997.0;
                    let c = alpha.cos();
                    let ((guess, _), tol) = t.guess(g.load_at(alpha));
                    assert!((guess - c * c).abs() <= tol, "{p:?} {alpha}");
                }
            }
        }
    }
}
