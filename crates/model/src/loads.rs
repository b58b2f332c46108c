//! The loads in every member of the linkage, for the stress engineer: from the free body of
//! each link at one configuration alpha under the force T along the spring axis DB.
//!
//! BC, AD and the spring DB are two-force members; DE (pins D, C, E) and BF (pins B, A, F) are
//! three-force links, loaded by W between the pins E and F along the pin line EF (which is
//! vertical for b = 1.5a; for other proportions the loads below hold in the linkage's own
//! frame, and the magnitudes, axial forces and moments do not depend on the frame). With
//! `c = cos(alpha)`, `s = sin(alpha)`, `L = |DB|`, `h = |EF|`, the moments of BF about B and of
//! DE about C and the force balance of DE give (docs/model.md, "Member loads"):
//!
//! ```text
//! W    = T h / (3 L)                    the exact law: the load that balances T
//! N_BC = N_AD = -2 b T / (3 L)          axial, tension positive: both in compression
//! |C|  = |A| = 2 b |T| / (3 L)          the pins of the two-force links' other ends
//! |D|  = |B| = |T| sqrt((a/2 + b/3)^2 c^2 + (a/2 - b/3)^2 s^2) / L
//! M_DE = M_BF = a b T s c / (3 L) = (a/2) W (b sin 2 alpha) / h
//! ```
//!
//! For b = 1.5a, `|D| = T a c / L` and `M = (a/2) W c`. Everything is linear in T (the pin
//! forces in |T|): the law's W enters only through this free body, so the eq. 8 law, whose W
//! does not balance its own spring, gets the loads of its spring's T (see docs/model.md).

use std::cell::Cell;

use crate::geometry::trig;

/// The loads at one configuration. Axial forces and moments are signed, pin forces are the
/// magnitudes of the resultants each pin transmits.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct MemberLoads {
    /// Force along the spring axis DB, tension positive (spring plus damper), N.
    pub tension: f64,
    /// The load between E and F, along EF, that balances it: `T h / (3 L)`, compressing
    /// positive, N.
    pub pin_load: f64,
    /// Axial force of link BC, tension positive, N.
    pub axial_force_bc: f64,
    /// Axial force of link AD, tension positive, N.
    pub axial_force_ad: f64,
    /// Pin A (BF and AD): the force of AD on BF, N.
    pub pin_force_a: f64,
    /// Pin B (BF, BC, spring): the resultant of BC and the spring on BF, N.
    pub pin_force_b: f64,
    /// Pin C (DE and BC): the force of BC on DE, N.
    pub pin_force_c: f64,
    /// Pin D (DE, AD, spring): the resultant of AD and the spring on DE, N.
    pub pin_force_d: f64,
    /// Bending moment of DE at C, the moment of the load at E about C, positive under a
    /// compressing load (T > 0), N m.
    pub bending_moment_de: f64,
    /// Bending moment of BF at A, the moment of the load at F about A, N m.
    pub bending_moment_bf: f64,
}

impl MemberLoads {
    /// The eight loads of the FMUs' outputs, in their order: axialForceBC, axialForceAD,
    /// pinForceA, pinForceB, pinForceC, pinForceD, bendingMomentDE, bendingMomentBF.
    pub fn to_array(&self) -> [f64; 8] {
        [
            self.axial_force_bc,
            self.axial_force_ad,
            self.pin_force_a,
            self.pin_force_b,
            self.pin_force_c,
            self.pin_force_d,
            self.bending_moment_de,
            self.bending_moment_bf,
        ]
    }

    /// Every load finite (a huge T can overflow a product).
    pub fn is_finite(&self) -> bool {
        self.to_array().iter().all(|x| x.is_finite()) && self.pin_load.is_finite()
    }
}

/// The lengths of a linkage, for its member loads.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Members {
    /// Length of DE and BF, m.
    pub a: f64,
    /// Length of BC and AD, m.
    pub b: f64,
}

/// The geometric factors at one angle: each load is T (or |T|) times one of them.
#[derive(Clone, Copy, Debug)]
struct Factors {
    /// h / (3 L)
    pin_load: f64,
    /// -2b / (3 L)
    axial: f64,
    /// sqrt((a/2 + b/3)^2 c^2 + (a/2 - b/3)^2 s^2) / L
    three_force_pin: f64,
    /// a b s c / (3 L)
    moment: f64,
}

impl Members {
    pub fn new(a: f64, b: f64) -> Members {
        Members { a, b }
    }

    /// `(L, h, R)` at cos and sin of alpha: L = |DB|, h = |EF| and R the pin factor.
    fn lengths(&self, c: f64, s: f64) -> (f64, f64, f64) {
        let (a, b) = (self.a, self.b);
        let (bp, bm) = (b + a / 2.0, b - a / 2.0);
        let (p, q) = (1.5 * a + b, 1.5 * a - b);
        let (u, v) = (a / 2.0 + b / 3.0, a / 2.0 - b / 3.0);
        let l = ((bp * c) * (bp * c) + (bm * s) * (bm * s)).sqrt();
        let h = ((q * c) * (q * c) + (p * s) * (p * s)).sqrt();
        let r = ((u * c) * (u * c) + (v * s) * (v * s)).sqrt();
        (l, h, r)
    }

    fn factors(&self, c: f64, s: f64) -> Factors {
        let (l, h, r) = self.lengths(c, s);
        let third = 1.0 / (3.0 * l);
        Factors {
            pin_load: h * third,
            axial: -2.0 * self.b * third,
            three_force_pin: r / l,
            moment: self.a * self.b * s * c * third,
        }
    }

    /// The loads at `alpha` (rad, 0 to 90 deg) under the spring-axis force `tension` (N,
    /// tension positive).
    pub fn at(&self, alpha: f64, tension: f64) -> MemberLoads {
        let (s, c) = trig(alpha);
        let f = self.factors(c, s);
        let t = tension;
        let axial = f.axial * t;
        MemberLoads {
            tension: t,
            pin_load: f.pin_load * t,
            axial_force_bc: axial,
            axial_force_ad: axial,
            pin_force_a: axial.abs(),
            pin_force_b: f.three_force_pin * t.abs(),
            pin_force_c: axial.abs(),
            pin_force_d: f.three_force_pin * t.abs(),
            bending_moment_de: f.moment * t,
            bending_moment_bf: f.moment * t,
        }
    }

    /// The spring-axis force whose free body carries `pin_load` (N) between E and F at
    /// `alpha`: `3 L W / h`; infinite where h = 0 (b = 1.5a with the links flat), where no
    /// force between E and F can hold the spring.
    pub fn tension_for(&self, alpha: f64, pin_load: f64) -> f64 {
        let (s, c) = trig(alpha);
        let (l, h, _) = self.lengths(c, s);
        3.0 * l * pin_load / h
    }

    /// The partial derivatives of every load at `alpha` and `tension`: per N of T and per rad
    /// of alpha. The pin forces take the side of T >= 0 at T = 0, where |T| has its kink.
    pub fn partials(&self, alpha: f64, tension: f64) -> (MemberLoads, MemberLoads) {
        let (s, c) = trig(alpha);
        let (a, b) = (self.a, self.b);
        let (l, h, r) = self.lengths(c, s);
        let f = self.factors(c, s);
        let sign = if tension < 0.0 { -1.0 } else { 1.0 };
        let per_t = MemberLoads {
            tension: 1.0,
            pin_load: f.pin_load,
            axial_force_bc: f.axial,
            axial_force_ad: f.axial,
            pin_force_a: -f.axial * sign,
            pin_force_b: f.three_force_pin * sign,
            pin_force_c: -f.axial * sign,
            pin_force_d: f.three_force_pin * sign,
            bending_moment_de: f.moment,
            bending_moment_bf: f.moment,
        };
        // dL/dalpha = -2ab s c / L, dh/dalpha = 6ab s c / h, dR/dalpha = (v^2 - u^2) s c / R.
        let sc = s * c;
        let l_a = -2.0 * a * b * sc / l;
        let (p, q) = (1.5 * a + b, 1.5 * a - b);
        // Where h = 0 (q = 0, s = 0): h = p s, so dh/dalpha = p c.
        let h_a = if h > 0.0 {
            (p * p - q * q) * sc / h
        } else {
            p * c
        };
        let (u, v) = (a / 2.0 + b / 3.0, a / 2.0 - b / 3.0);
        // Where R = 0 (v = 0, c = 0): R = u c, so dR/dalpha = -u s.
        let r_a = if r > 0.0 {
            (v * v - u * u) * sc / r
        } else {
            -u * s
        };
        let inv_l_a = -l_a / (l * l);
        let t = tension;
        let axial_a = -2.0 * b / 3.0 * inv_l_a * t;
        let pin_a = (r_a / l + r * inv_l_a) * t.abs();
        let moment_a = a * b / 3.0 * ((c * c - s * s) / l + sc * inv_l_a) * t;
        let per_alpha = MemberLoads {
            tension: 0.0,
            pin_load: (h_a / l + h * inv_l_a) / 3.0 * t,
            axial_force_bc: axial_a,
            axial_force_ad: axial_a,
            pin_force_a: axial_a * -sign,
            pin_force_b: pin_a,
            pin_force_c: axial_a * -sign,
            pin_force_d: pin_a,
            bending_moment_de: moment_a,
            bending_moment_bf: moment_a,
        };
        (per_t, per_alpha)
    }
}

/// The last loads [`MemberCache::load`] computed, with the lengths, angle and force they came
/// from: the eight loads read one at a time (one `fmi2GetReal` of them) share one free body.
#[derive(Clone, Debug, Default)]
pub struct MemberCache {
    key: Cell<Option<[u64; 4]>>,
    loads: Cell<[f64; 8]>,
}

impl MemberCache {
    /// Load `i` (in the order of [`MemberLoads::to_array`]) of `members.at(alpha, tension)`,
    /// the free body computed once for the same four values (to the bit).
    pub fn load(&self, members: Members, alpha: f64, tension: f64, i: usize) -> f64 {
        let key = [members.a, members.b, alpha, tension].map(f64::to_bits);
        if self.key.get() != Some(key) {
            self.loads.set(members.at(alpha, tension).to_array());
            self.key.set(Some(key));
        }
        self.loads.get()[i]
    }
}
