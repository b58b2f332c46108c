//! How the equilibrium moves with the load and the spring constant: the
//! implicit function theorem on `W(x) = load`, with the state parametrised by
//! the deflection x. Rates per unit deflection are finite everywhere on the
//! branch except for the angles at alpha = 90 deg, where alpha itself moves
//! infinitely fast (h is flat in alpha there).

use crate::gear::{Gear, State};
use crate::params::ForceLaw;

/// d/dx of each state quantity at one angle (x = deflection, m).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Rates {
    /// rad/m
    pub alpha: f64,
    pub beta: f64,
    pub theta3: f64,
    pub theta4: f64,
    /// m/m
    pub spring_length: f64,
    /// N/m
    pub spring_force: f64,
    /// m/m (always -1: height falls as the deflection grows)
    pub height: f64,
    /// m/m (always 1)
    pub deflection: f64,
    /// N/m per m: dk_t/dx, negative: the gear softens
    pub stiffness: f64,
}

impl Gear {
    /// Rates of the state per unit deflection at `alpha`.
    pub fn rates(&self, alpha: f64) -> Rates {
        let p = self.params();
        let (a, b, l0, k_s) = (p.a, p.b, p.l0, p.k_s);
        let s = self.state_at(alpha);
        let l = s.spring_length;
        let (sin, cos) = alpha.sin_cos();
        // d(alpha)/dx = 1 / (-dheight/dalpha)
        let (dl_dx, dkt_dx, dalpha_dx) = match p.law {
            ForceLaw::Exact => {
                let h = s.height;
                let dh_dalpha = 3.0 * a * b * (2.0 * alpha).sin() / h;
                let dkt_dx = -(k_s * h * l0 / 9.0) * (3.0 / l.powi(3) + h * h / l.powi(5));
                (h / (3.0 * l), dkt_dx, -1.0 / dh_dalpha)
            }
            ForceLaw::Paper => {
                let pp = 1.5 * a + b;
                let dl_dx = 2.0 * a * b * sin / (pp * l);
                let dkt_dx = -(3.0 * k_s * a * a * b * l0 * sin / (pp * pp))
                    * (1.0 / l.powi(3) + 2.0 * a * b * sin * sin / l.powi(5));
                (dl_dx, dkt_dx, -1.0 / (pp * cos))
            }
        };
        let r = (b - a / 2.0) / (b + a / 2.0);
        let dtheta3_dalpha = r / (cos * cos + r * r * sin * sin);
        Rates {
            alpha: dalpha_dx,
            beta: -dalpha_dx,
            theta3: dtheta3_dalpha * dalpha_dx,
            theta4: (1.0 - dtheta3_dalpha) * dalpha_dx,
            spring_length: dl_dx,
            spring_force: k_s * dl_dx,
            height: -1.0,
            deflection: 1.0,
            stiffness: dkt_dx,
        }
    }

    /// Partial derivatives of the equilibrium `state` (as returned by
    /// [`Gear::solve`]) with respect to the load W (N) and to k_s (N/m) at
    /// fixed load. A clamped (overloaded) state does not move with the load.
    pub fn sensitivities(&self, state: &State, clamped: bool) -> Sensitivities {
        let k_s = self.params().k_s;
        let rates = self.rates(state.alpha);
        // W = k_s phi(x): dx/dW = 1/k_t and, at fixed W, dx/dk_s = -W/(k_s k_t).
        let (dx_dw, dx_dks) = (1.0 / state.stiffness, -state.load / (k_s * state.stiffness));
        // A clamped state does not move, even where a rate is unbounded (alpha = 90 deg).
        let per = |rate: f64, explicit_ks: f64| {
            if clamped {
                Partial {
                    load: 0.0,
                    k_s: explicit_ks,
                }
            } else {
                Partial {
                    load: rate * dx_dw,
                    k_s: rate * dx_dks + explicit_ks,
                }
            }
        };
        Sensitivities {
            alpha: per(rates.alpha, 0.0),
            beta: per(rates.beta, 0.0),
            theta3: per(rates.theta3, 0.0),
            theta4: per(rates.theta4, 0.0),
            spring_length: per(rates.spring_length, 0.0),
            spring_force: per(rates.spring_force, state.spring_force / k_s),
            height: per(rates.height, 0.0),
            deflection: per(rates.deflection, 0.0),
            stiffness: per(rates.stiffness, state.stiffness / k_s),
            capacity: Partial {
                load: 0.0,
                k_s: self.capacity() / k_s,
            },
        }
    }
}

/// d/dW (per N) and d/dk_s (per N/m) of one quantity.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct Partial {
    pub load: f64,
    pub k_s: f64,
}

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sensitivities {
    pub alpha: Partial,
    pub beta: Partial,
    pub theta3: Partial,
    pub theta4: Partial,
    pub spring_length: Partial,
    pub spring_force: Partial,
    pub height: Partial,
    pub deflection: Partial,
    pub stiffness: Partial,
    pub capacity: Partial,
}

#[cfg(test)]
mod tests {
    use crate::{ForceLaw, Gear, Params, State};

    fn fields(s: &State) -> [f64; 8] {
        [
            s.alpha,
            s.theta3,
            s.theta4,
            s.spring_length,
            s.spring_force,
            s.height,
            s.deflection,
            s.stiffness,
        ]
    }

    fn check(gear: &Gear, w: f64) {
        let sol = gear.solve(w, None).unwrap();
        let sens = gear.sensitivities(&sol.state, false);
        let got_w = [
            sens.alpha.load,
            sens.theta3.load,
            sens.theta4.load,
            sens.spring_length.load,
            sens.spring_force.load,
            sens.height.load,
            sens.deflection.load,
            sens.stiffness.load,
        ];
        let got_k = [
            sens.alpha.k_s,
            sens.theta3.k_s,
            sens.theta4.k_s,
            sens.spring_length.k_s,
            sens.spring_force.k_s,
            sens.height.k_s,
            sens.deflection.k_s,
            sens.stiffness.k_s,
        ];
        // Central differences of independent cold solves.
        let dw = 1e-5 * gear.capacity();
        let plus = fields(&gear.solve(w + dw, None).unwrap().state);
        let minus = fields(&gear.solve(w - dw, None).unwrap().state);
        let k_s = gear.params().k_s;
        let dk = 1e-6 * k_s;
        let kp = fields(
            &gear
                .with_spring_constant(k_s + dk)
                .unwrap()
                .solve(w, None)
                .unwrap()
                .state,
        );
        let km = fields(
            &gear
                .with_spring_constant(k_s - dk)
                .unwrap()
                .solve(w, None)
                .unwrap()
                .state,
        );
        for i in 0..8 {
            let fd = (plus[i] - minus[i]) / (2.0 * dw);
            let scale = fd.abs().max(got_w[i].abs()).max(1e-12);
            assert!(
                (fd - got_w[i]).abs() <= 1e-5 * scale,
                "d/dW field {i} at W = {w}: {} vs FD {fd}",
                got_w[i]
            );
            let fdk = (kp[i] - km[i]) / (2.0 * dk);
            let scale = fdk.abs().max(got_k[i].abs()).max(1e-15);
            assert!(
                (fdk - got_k[i]).abs() <= 1e-5 * scale,
                "d/dk_s field {i} at W = {w}: {} vs FD {fdk}",
                got_k[i]
            );
        }
        let c = gear.with_spring_constant(k_s + dk).unwrap().capacity()
            - gear.with_spring_constant(k_s - dk).unwrap().capacity();
        assert!((c / (2.0 * dk) - sens.capacity.k_s).abs() <= 1e-9 * sens.capacity.k_s);
    }

    #[test]
    fn partials_match_central_differences_of_cold_solves() {
        for law in [ForceLaw::Exact, ForceLaw::Paper] {
            for (a, b, l0) in [(0.2, 0.3, 0.24), (0.2, 0.4, 0.35), (0.1, 0.25, 0.2)] {
                let gear = Gear::new(Params {
                    a,
                    b,
                    l0,
                    k_s: 7e4,
                    law,
                })
                .unwrap();
                let cap = gear.capacity();
                let pull = gear.full_extension_load();
                for f in [0.05, 0.3, 0.6, 0.9] {
                    check(&gear, f * cap);
                }
                // Unless the unloaded state is already full extension (alpha = 90 deg, where
                // the angles' rates are unbounded).
                if pull < -1e-6 * cap {
                    check(&gear, 0.5 * pull);
                }
            }
        }
    }

    #[test]
    fn clamped_states_do_not_move_with_the_load() {
        let gear = Gear::new(Params::NOMINAL).unwrap();
        let sol = gear.solve(2.0 * gear.capacity(), None).unwrap();
        let s = gear.sensitivities(&sol.state, true);
        assert_eq!(s.deflection.load, 0.0);
        assert_eq!(s.alpha.k_s, 0.0);
        assert!((s.spring_force.k_s - sol.state.spring_force / 1e5).abs() < 1e-15);
        let pulled = gear
            .solve(2.0 * gear.full_extension_load() - 1.0, None)
            .unwrap();
        let s = gear.sensitivities(&pulled.state, true);
        assert_eq!(
            (s.alpha.load, s.theta3.k_s),
            (0.0, 0.0),
            "no NaN from the unbounded rates at 90 deg"
        );
    }
}
