//! Kinematics of the linkage and the two load laws.
//!
//! Everything internal is written in `c2 = cos^2 alpha` and `s2 = sin^2 alpha`: `L^2` and `h^2`
//! are linear in them, so the load is smooth in `u = c2` even at alpha = 90 deg, where it is flat
//! in alpha. Keeping both `c2` and `s2` keeps full precision at either end of the range.

use nalgebra::{Point2, Vector2};

use crate::params::{ForceLaw, Params};

/// Joint positions, with C at the origin and y up.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Joints {
    /// Middle of link BF, end of link AD.
    pub a: Point2<f64>,
    /// Lower end of link BC, end of link BF, lower end of the spring.
    pub b: Point2<f64>,
    /// Middle of link DE, pivot of link BC.
    pub c: Point2<f64>,
    /// End of link DE, upper end of the spring and of link AD.
    pub d: Point2<f64>,
    /// Upper pin (main mass).
    pub e: Point2<f64>,
    /// Lower pin (wheel).
    pub f: Point2<f64>,
}

/// Configuration of the linkage at one angle alpha.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Kinematics {
    /// Angle of DE and BF to the horizontal, rad.
    pub alpha: f64,
    /// Angle of BC and AD, `pi - alpha`, rad.
    pub beta: f64,
    /// Spring length `L = |DB|`, m.
    pub spring_length: f64,
    /// `Xx = a cos(alpha)` of eq. 3, m.
    pub xx: f64,
    /// Spring inclination `alpha - theta4`, rad.
    pub theta3: f64,
    /// Angle DBC (eq. 4), rad.
    pub theta4: f64,
    /// `X_m = E_y - F_y` (eq. 6), m.
    pub x_m: f64,
    /// `h = |EF|`, m.
    pub pin_distance: f64,
    /// Height used by the load law: `h` (exact) or `X_m` (paper), m.
    pub height: f64,
    /// Joint positions.
    pub joints: Joints,
}

/// Derived constants of one geometry.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Geometry {
    pub a: f64,
    pub b: f64,
    pub l0: f64,
    pub law: ForceLaw,
    /// b + a/2
    pub bp: f64,
    /// b - a/2
    pub bm: f64,
    /// 3a/2 + b
    pub p: f64,
    /// 3a/2 - b
    pub q: f64,
    pub ab: f64,
}

/// One evaluation of the load law, normalised by k_s (so it is independent of k_s).
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Eval {
    pub c2: f64,
    pub s2: f64,
    /// cos alpha: `trig`'s when the angle is known ([`Geometry::eval`]), else `sqrt(c2)`.
    pub cos: f64,
    pub length: f64,
    /// `L - L0`, m.
    pub extension: f64,
    /// W / k_s, m.
    pub w: f64,
    /// d(W/k_s)/du with u = cos^2 alpha.
    pub w_u: f64,
    /// d^2(W/k_s)/du^2.
    pub w_uu: f64,
    /// k_t / k_s.
    pub kt: f64,
    pub height: f64,
    /// Bound on the rounding error of `w`.
    pub w_err: f64,
}

/// sin and cos of alpha, exact at 90 deg so the full-extension state is exactly flat-free.
pub(crate) fn trig(alpha: f64) -> (f64, f64) {
    if alpha == std::f64::consts::FRAC_PI_2 {
        (1.0, 0.0)
    } else {
        alpha.sin_cos()
    }
}

/// alpha in [0, pi/2] from cos^2 and sin^2, using whichever is the better conditioned.
pub(crate) fn alpha_from(c2: f64, s2: f64) -> f64 {
    let c2 = c2.clamp(0.0, 1.0);
    let s2 = s2.clamp(0.0, 1.0);
    if c2 <= s2 {
        c2.sqrt().acos()
    } else {
        s2.sqrt().asin()
    }
}

impl Geometry {
    pub fn new(params: &Params) -> Geometry {
        let (a, b) = (params.a, params.b);
        Geometry {
            a,
            b,
            l0: params.l0,
            law: params.law,
            bp: b + a / 2.0,
            bm: b - a / 2.0,
            p: 1.5 * a + b,
            q: 1.5 * a - b,
            ab: a * b,
        }
    }

    pub fn spring_length(&self, c2: f64, s2: f64) -> f64 {
        (self.bp * self.bp * c2 + self.bm * self.bm * s2).sqrt()
    }

    pub fn pin_distance(&self, c2: f64, s2: f64) -> f64 {
        (self.q * self.q * c2 + self.p * self.p * s2).sqrt()
    }

    /// `L^2 - L0^2` without cancellation (the small factor is formed exactly, Sterbenz), and the
    /// size of the terms it came from, for its rounding error. `L^2 = bp^2 - 2ab s2 = bm^2 + 2ab c2`.
    pub fn stretch(&self, c2: f64, s2: f64) -> (f64, f64) {
        let two_ab = 2.0 * self.ab;
        if s2 <= c2 {
            let rest = (self.bp - self.l0) * (self.bp + self.l0);
            (rest - two_ab * s2, rest.abs() + two_ab * s2)
        } else {
            let rest = (self.bm - self.l0) * (self.bm + self.l0);
            (rest + two_ab * c2, rest.abs() + two_ab * c2)
        }
    }

    /// cos^2 and sin^2 of the unloaded angle (L = L0), in factored form to avoid cancellation.
    pub fn unloaded_trig(&self) -> (f64, f64) {
        let c2 = (self.l0 - self.bm) * (self.l0 + self.bm) / (2.0 * self.ab);
        let s2 = (self.bp - self.l0) * (self.bp + self.l0) / (2.0 * self.ab);
        (c2.clamp(0.0, 1.0), s2.clamp(0.0, 1.0))
    }

    pub fn eval(&self, alpha: f64) -> Eval {
        let (s, c) = trig(alpha);
        Eval {
            cos: c,
            ..self.eval_trig(c * c, s * s, s)
        }
    }

    /// Both laws are `W = k_s g(u) (1 - L0/L(u))`; only g differs.
    pub fn eval_trig(&self, c2: f64, s2: f64, sin: f64) -> Eval {
        let ab = self.ab;
        let l = self.spring_length(c2, s2);
        let l0 = self.l0;
        // m = 1 - L0/L, which cancels near the unloaded state and for L0 close to b + a/2.
        let (stretch, terms) = self.stretch(c2, s2);
        let m = stretch / (l * (l + l0));
        let l_u = ab / l;
        let l_uu = -ab * ab / (l * l * l);
        let m_u = l0 * l_u / (l * l);
        let m_uu = l0 * (l_uu / (l * l) - 2.0 * l_u * l_u / (l * l * l));
        let (g, g_u, g_uu, kt, height) = match self.law {
            ForceLaw::Exact => {
                let h = self.pin_distance(c2, s2);
                let kt = (h * h * l0 / (l * l * l) - 3.0 * m) / 9.0;
                (h / 3.0, -ab / h, -3.0 * ab * ab / (h * h * h), kt, h)
            }
            ForceLaw::Paper => {
                let half_a = self.a / 2.0;
                let kt = self.a / (2.0 * self.p) * (2.0 * ab * s2 * l0 / (l * l * l) - m);
                (
                    half_a * sin,
                    -half_a / (2.0 * sin),
                    -half_a / (4.0 * sin * sin * sin),
                    kt,
                    self.p * sin,
                )
            }
        };
        Eval {
            c2,
            s2,
            cos: c2.sqrt(),
            length: l,
            extension: stretch / (l + l0),
            w: g * m,
            w_u: g_u * m + g * m_u,
            w_uu: g_uu * m + 2.0 * g_u * m_u + g * m_uu,
            kt,
            height,
            w_err: 8.0 * f64::EPSILON * g.abs() * (terms / (l * (l + l0)) + m.abs()),
        }
    }

    /// Angle DBC (eq. 4) from cos alpha and the spring length.
    pub fn theta4(&self, cos: f64, length: f64) -> f64 {
        let (l, xx) = (length, self.a * cos);
        let arg = (l * l + self.bm * self.bm - xx * xx) / (2.0 * l * self.bm);
        arg.clamp(-1.0, 1.0).acos()
    }

    pub fn kinematics(&self, alpha: f64) -> Kinematics {
        let (s, c) = trig(alpha);
        let (c2, s2) = (c * c, s * s);
        let l = self.spring_length(c2, s2);
        let xx = self.a * c;
        let theta4 = self.theta4(c, l);
        let x_m = self.p * s;
        let pin_distance = self.pin_distance(c2, s2);
        let e = Vector2::new(c, s);
        let pc = Point2::origin();
        let pd = pc - e * (self.a / 2.0);
        let pe = pc + e * (self.a / 2.0);
        let pb = Point2::new(self.b * c, -self.b * s);
        Kinematics {
            alpha,
            beta: std::f64::consts::PI - alpha,
            spring_length: l,
            xx,
            theta3: alpha - theta4,
            theta4,
            x_m,
            pin_distance,
            height: match self.law {
                ForceLaw::Exact => pin_distance,
                ForceLaw::Paper => x_m,
            },
            joints: Joints {
                a: pb + (pd - pc),
                b: pb,
                c: pc,
                d: pd,
                e: pe,
                f: pb - e * self.a,
            },
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn geometries() -> Vec<Geometry> {
        let mut out = Vec::new();
        for law in [ForceLaw::Exact, ForceLaw::Paper] {
            for (a, b, l0) in [(0.2, 0.3, 0.24), (0.1, 0.25, 0.2), (0.3, 0.2, 0.3)] {
                out.push(Geometry::new(&Params {
                    a,
                    b,
                    l0,
                    k_s: 1.0,
                    law,
                }));
            }
        }
        out
    }

    fn at_u(g: &Geometry, u: f64) -> Eval {
        g.eval_trig(u, 1.0 - u, (1.0 - u).sqrt())
    }

    #[test]
    fn u_derivatives_match_finite_differences() {
        for g in geometries() {
            for u in [0.02, 0.1, 0.35, 0.6, 0.9] {
                let d = 1e-5;
                let (lo, mid, hi) = (at_u(&g, u - d), at_u(&g, u), at_u(&g, u + d));
                let span = 2.0 * d;
                let fd = (hi.w - lo.w) / span;
                let fd2 = (hi.w_u - lo.w_u) / span;
                assert!(
                    (fd - mid.w_u).abs() <= 1e-7 * (1.0 + mid.w_u.abs()),
                    "{g:?} {u}"
                );
                assert!(
                    (fd2 - mid.w_uu).abs() <= 1e-5 * (1.0 + mid.w_uu.abs()),
                    "{g:?} {u}"
                );
            }
        }
    }

    #[test]
    fn load_slope_is_stiffness_times_height_slope() {
        // dW/du = -k_t dheight/du, since x = height0 - height.
        for g in geometries() {
            for u in [0.05, 0.3, 0.7] {
                let d = 1e-6;
                let mid = at_u(&g, u);
                let dh = (at_u(&g, u + d).height - at_u(&g, u - d).height) / (2.0 * d);
                assert!((mid.w_u + mid.kt * dh).abs() <= 1e-7 * mid.w_u.abs().max(1e-3));
            }
        }
    }

    #[test]
    fn alpha_from_keeps_precision_at_both_ends() {
        for alpha in [
            1e-9,
            1e-4,
            0.3,
            0.785,
            1.2,
            std::f64::consts::FRAC_PI_2 - 1e-6,
        ] {
            let (s, c) = trig(alpha);
            let back = alpha_from(c * c, s * s);
            assert!(
                (back - alpha).abs() <= 4.0 * f64::EPSILON * alpha,
                "{alpha} {back}"
            );
        }
        assert_eq!(alpha_from(0.0, 1.0), std::f64::consts::FRAC_PI_2);
    }
}
