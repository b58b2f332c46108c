//! The landing wheel: its spin-up at touchdown, the drag and the side force at the contact patch.
//!
//! Axes: x forward along the wheel's heading, y across it, both in the ground plane; the forces
//! are those of the ground on the wheel, and so on the airframe at the contact point (the strut is
//! taken as rigid fore and aft and sideways). Inputs: the vertical load F_z (N, > 0 pressing the
//! wheel on the ground) and the velocity of the contact patch over the ground, v_x along the
//! heading and v_y across it (m/s). State: the spin ω (rad/s, positive rolling forward).
//!
//! - slip `κ = (ω r_w − v_x) / max(|v_x|, v_ε)`, drag `F_x = μ_x(κ) F_z` (negative, rearward, while
//!   the wheel is slower than the ground), `I_w dω/dt = −F_x r_w − c_b ω`;
//! - slip angle `ψ = atan2(v_y, |v_x|)`, side force `F_y = −μ_y(ψ) F_z`;
//! - no force with F_z ≤ 0: the wheel in the air spins on, slowed by the bearing's c_b only.
//!
//! Both curves are Pacejka's magic formula `D sin(C atan(B s))` with C = 1 and D = μ_max:
//! `μ(s) = μ_max B s / sqrt(1 + (B s)²)`, odd, strictly increasing and levelling out at μ_max, with
//! the slope k = B μ_max at s = 0 (the parameters are k and μ_max). A rising curve slides at the full
//! μ_max through a spin-up, as FAR/CS 23.479(b) and Appendix D take it, and makes the implicit step
//! below one equation with one root.
//!
//! The momentum balance holds whatever the curve: `∫ F_x r_w dt = −I_w Δω − c_b ∫ω dt`, so a spin-up
//! from rest to ω r_w = v_x at constant v_x with c_b = 0 takes the drag impulse `−I_w v_x / r_w²`.
//! The impulse `J = ∫ F_x dt` is a second state, so that a co-simulation master can hand the
//! airframe the drag of a whole step (ΔJ / h) even when the spin-up is over within it.
//!
//! [`RollingWheel::step`] integrates over a step of any length by backward Euler, whose implicit
//! equation is solved exactly (to rounding) by a bracketed Newton: each sub-step ends between ω and
//! the lock, so the rim speed ω r_w never crosses v_x through the friction, however stiff the slip
//! (its time constant `I_w max(|v_x|, v_ε) / (r_w² k F_z)` can be microseconds). The sub-steps are
//! chosen by the local error (step doubling, and the Richardson-extrapolated value where it stays on
//! the same side of the lock), so the step is second-order accurate where the spin changes and takes
//! the whole communication step at once where the wheel rolls locked.

use crate::params::{num, ParamError};

/// The parameters, SI units.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WheelParams {
    /// I_w, kg m² (> 0).
    pub inertia: f64,
    /// r_w, m (> 0).
    pub rolling_radius: f64,
    /// μ_max, the level both friction curves approach (> 0).
    pub friction_max: f64,
    /// dμ_x/dκ at κ = 0 (> 0).
    pub slip_stiffness: f64,
    /// dμ_y/dψ at ψ = 0, 1/rad (> 0).
    pub cornering_stiffness: f64,
    /// v_ε, m/s (> 0): below it the slip is measured against v_ε, not |v_x|.
    pub slip_speed_floor: f64,
    /// c_b, N m s/rad (>= 0): the bearing's viscous torque c_b ω.
    pub bearing_damping: f64,
    /// ω at the start, rad/s (>= 0).
    pub initial_spin: f64,
}

impl WheelParams {
    /// A main wheel of a 40 kg UAV (docs/model.md, "Landing wheel", says where each value comes from).
    pub const UAV_MAIN: WheelParams = WheelParams {
        inertia: 4e-3,
        rolling_radius: 0.1,
        friction_max: 0.8,
        slip_stiffness: 8.0,
        cornering_stiffness: 8.0,
        slip_speed_floor: 0.1,
        bearing_damping: 0.0,
        initial_spin: 0.0,
    };

    pub fn validate(&self) -> Result<(), ParamError> {
        for (name, value, unit) in [
            ("inertia", self.inertia, " kg.m2"),
            ("rollingRadius", self.rolling_radius, " m"),
            ("frictionMax", self.friction_max, ""),
            ("slipStiffness", self.slip_stiffness, ""),
            ("corneringStiffness", self.cornering_stiffness, " 1/rad"),
            ("slipSpeedFloor", self.slip_speed_floor, " m/s"),
        ] {
            if !(value.is_finite() && value > 0.0) {
                return Err(ParamError::new(
                    name,
                    format!("{name} = {}{unit} must be positive and finite", num(value)),
                ));
            }
        }
        for (name, value, unit, why) in [
            (
                "bearingDamping",
                self.bearing_damping,
                " N.m.s/rad",
                "a bearing takes energy out, it cannot put it in",
            ),
            (
                "initialSpin",
                self.initial_spin,
                " rad/s",
                "the wheel spins forward or stands at the start",
            ),
        ] {
            if !(value.is_finite() && value >= 0.0) {
                return Err(ParamError::new(
                    name,
                    format!(
                        "{name} = {}{unit} must be zero or positive and finite: {why}",
                        num(value)
                    ),
                ));
            }
        }
        Ok(())
    }
}

/// The inputs.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct WheelInputs {
    /// F_z, N: > 0 pressing the wheel on the ground, <= 0 in the air.
    pub vertical_load: f64,
    /// v_x, m/s: the contact patch's speed over the ground along the wheel's heading.
    pub forward_speed: f64,
    /// v_y, m/s: the contact patch's speed over the ground across the heading.
    pub side_speed: f64,
}

/// The continuous states.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SpinState {
    /// ω, rad/s.
    pub omega: f64,
    /// J = ∫ F_x dt since the start, N s.
    pub impulse: f64,
}

/// What the wheel gives the airframe.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WheelOutputs {
    /// F_x, N (negative: rearward).
    pub drag_force: f64,
    /// F_y, N (opposite to v_y).
    pub side_force: f64,
    /// ω, rad/s.
    pub spin: f64,
    /// κ, -.
    pub slip: f64,
    /// ψ, rad.
    pub slip_angle: f64,
    /// J, N s.
    pub drag_impulse: f64,
}

/// dω/dt and dJ/dt.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SpinDerivatives {
    pub d_omega: f64,
    pub d_impulse: f64,
}

/// What the partial derivatives are taken with respect to, the columns of [`WheelPartials`].
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum WheelKnown {
    VerticalLoad = 0,
    ForwardSpeed = 1,
    SideSpeed = 2,
    Omega = 3,
    Impulse = 4,
}

/// ∂(each output and state derivative)/∂(each [`WheelKnown`]). A partial that does not exist
/// (∂ψ at v_x = v_y = 0) is NaN; at the kinks (F_z = 0, |v_x| = v_ε, v_x = 0) the one-sided
/// derivative of the side the value is computed on.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WheelPartials {
    pub drag_force: [f64; 5],
    pub side_force: [f64; 5],
    pub spin: [f64; 5],
    pub slip: [f64; 5],
    pub slip_angle: [f64; 5],
    pub drag_impulse: [f64; 5],
    pub d_omega: [f64; 5],
    pub d_impulse: [f64; 5],
}

/// A step's result and how many implicit sub-steps it took.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SpinStep {
    pub state: SpinState,
    pub substeps: usize,
}

/// The local error each accepted sub-step may make in the rim speed ω r_w, relative to
/// |v_x| + v_ε + |ω| r_w.
pub const STEP_TOLERANCE: f64 = 1e-8;
/// The trials one step may spend on choosing sub-steps; the rest of the step, if any, is then one
/// backward-Euler sub-step (stable and on the right side of the lock, only less accurate). Only
/// inputs far outside a wheel's range (1e300 N) come near it.
pub const MAX_TRIALS: usize = 100_000;

/// The wheel with validated parameters.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RollingWheel {
    params: WheelParams,
}

impl RollingWheel {
    pub fn new(params: WheelParams) -> Result<RollingWheel, ParamError> {
        params.validate()?;
        Ok(RollingWheel { params })
    }

    pub fn params(&self) -> &WheelParams {
        &self.params
    }

    /// ω = initialSpin, J = 0.
    pub fn initial_state(&self) -> SpinState {
        SpinState {
            omega: self.params.initial_spin,
            impulse: 0.0,
        }
    }

    /// max(|v_x|, v_ε), m/s.
    fn slip_speed(&self, forward_speed: f64) -> f64 {
        forward_speed.abs().max(self.params.slip_speed_floor)
    }

    /// κ of spin `omega` at `forward_speed`.
    pub fn slip(&self, omega: f64, forward_speed: f64) -> f64 {
        (omega * self.params.rolling_radius - forward_speed) / self.slip_speed(forward_speed)
    }

    /// ψ = atan2(v_y, |v_x|), rad, in [-π/2, π/2].
    pub fn slip_angle(forward_speed: f64, side_speed: f64) -> f64 {
        side_speed.atan2(forward_speed.abs())
    }

    /// μ_x(κ).
    pub fn drag_friction(&self, kappa: f64) -> f64 {
        curve(self.params.friction_max, self.params.slip_stiffness, kappa).0
    }

    /// μ_y(ψ).
    pub fn side_friction(&self, psi: f64) -> f64 {
        curve(
            self.params.friction_max,
            self.params.cornering_stiffness,
            psi,
        )
        .0
    }

    pub fn outputs(&self, x: &SpinState, u: &WheelInputs) -> WheelOutputs {
        let load = u.vertical_load.max(0.0);
        let slip = self.slip(x.omega, u.forward_speed);
        let slip_angle = RollingWheel::slip_angle(u.forward_speed, u.side_speed);
        // In the air no force at all, and straight ahead no side force: 0 N, not −0 N.
        let (drag_force, side_force) = if load > 0.0 {
            (
                load * self.drag_friction(slip),
                0.0 - load * self.side_friction(slip_angle),
            )
        } else {
            (0.0, 0.0)
        };
        WheelOutputs {
            drag_force,
            side_force,
            spin: x.omega,
            slip,
            slip_angle,
            drag_impulse: x.impulse,
        }
    }

    pub fn derivatives(&self, x: &SpinState, u: &WheelInputs) -> SpinDerivatives {
        let drag = self.outputs(x, u).drag_force;
        SpinDerivatives {
            d_omega: self.spin_acceleration(x.omega, drag),
            d_impulse: drag,
        }
    }

    /// dω/dt = −(F_x r_w + c_b ω) / I_w.
    fn spin_acceleration(&self, omega: f64, drag: f64) -> f64 {
        let p = &self.params;
        -(drag * p.rolling_radius + p.bearing_damping * omega) / p.inertia
    }

    pub fn partials(&self, x: &SpinState, u: &WheelInputs) -> WheelPartials {
        let p = &self.params;
        let on_ground = u.vertical_load > 0.0;
        let load = u.vertical_load.max(0.0);
        let (v_x, v_y) = (u.forward_speed, u.side_speed);
        let slip_speed = self.slip_speed(v_x);
        let kappa = self.slip(x.omega, v_x);
        // κ = (ω r − v_x) / V with V = |v_x| where |v_x| >= v_ε, else v_ε.
        let dkappa_dv = if v_x.abs() >= p.slip_speed_floor {
            -(1.0 + kappa * v_x.signum()) / slip_speed
        } else {
            -1.0 / slip_speed
        };
        let dkappa_domega = p.rolling_radius / slip_speed;
        let (mu_x, dmu_x) = curve(p.friction_max, p.slip_stiffness, kappa);
        let psi = RollingWheel::slip_angle(v_x, v_y);
        let (mu_y, dmu_y) = curve(p.friction_max, p.cornering_stiffness, psi);
        // ψ = atan2(v_y, |v_x|): ∂ψ/∂v_y = |v_x| / ρ², ∂ψ/∂v_x = −v_y sgn(v_x) / ρ².
        let rho = v_x.hypot(v_y);
        let sign_x = if v_x < 0.0 { -1.0 } else { 1.0 };
        let dpsi_dvy = v_x.abs() / rho / rho;
        let dpsi_dvx = -v_y * sign_x / rho / rho;
        let gate = |d: f64| if on_ground { d } else { 0.0 };
        let drag_force = [
            gate(mu_x),
            load * dmu_x * dkappa_dv,
            0.0,
            load * dmu_x * dkappa_domega,
            0.0,
        ];
        let side_force = [
            gate(-mu_y),
            if on_ground {
                -load * dmu_y * dpsi_dvx
            } else {
                0.0
            },
            if on_ground {
                -load * dmu_y * dpsi_dvy
            } else {
                0.0
            },
            0.0,
            0.0,
        ];
        let mut d_omega = drag_force.map(|d| -d * p.rolling_radius / p.inertia);
        d_omega[WheelKnown::Omega as usize] -= p.bearing_damping / p.inertia;
        WheelPartials {
            drag_force,
            side_force,
            spin: [0.0, 0.0, 0.0, 1.0, 0.0],
            slip: [0.0, dkappa_dv, 0.0, dkappa_domega, 0.0],
            slip_angle: [0.0, dpsi_dvx, dpsi_dvy, 0.0, 0.0],
            drag_impulse: [0.0, 0.0, 0.0, 0.0, 1.0],
            d_omega,
            d_impulse: drag_force,
        }
    }

    /// The states after `h` s from `x`, the inputs moving from `u` at `rates` (per second; zero:
    /// held) over the step.
    pub fn step(&self, x: &SpinState, h: f64, u: &WheelInputs, rates: &WheelInputs) -> SpinStep {
        let at = |s: f64| WheelInputs {
            vertical_load: u.vertical_load + rates.vertical_load * s,
            forward_speed: u.forward_speed + rates.forward_speed * s,
            side_speed: u.side_speed + rates.side_speed * s,
        };
        // F_z is linear over the step: on the ground (F_z > 0) on one side of its zero, if that is
        // inside the step, in the air on the other.
        let zero = -u.vertical_load / rates.vertical_load;
        let cuts = if zero > 0.0 && zero < h {
            [0.0, zero, h]
        } else {
            [0.0, h, h]
        };
        let mut out = SpinStep {
            state: *x,
            substeps: 0,
        };
        for pair in cuts.windows(2) {
            let (a, b) = (pair[0], pair[1]);
            if b <= a {
                continue;
            }
            if at(0.5 * (a + b)).vertical_load > 0.0 {
                self.on_ground(&mut out, a, b, &at);
            } else {
                let p = &self.params;
                out.state.omega *= (-p.bearing_damping * (b - a) / p.inertia).exp();
                out.substeps += 1;
            }
        }
        out
    }

    /// Adaptive backward Euler from `a` to `b` s into the step, the inputs at `at(s)`.
    fn on_ground(&self, out: &mut SpinStep, a: f64, b: f64, at: &impl Fn(f64) -> WheelInputs) {
        let r = self.params.rolling_radius;
        let (mut t, mut dt) = (a, b - a);
        let mut trials = 0;
        while t < b {
            let end = if dt >= b - t { b } else { t + dt };
            let u_end = at(end);
            let x = out.state;
            if trials >= MAX_TRIALS {
                out.state = self.implicit(&x, b - t, &at(b));
                out.substeps += 1;
                return;
            }
            trials += 1;
            let mid = 0.5 * (t + end);
            let (full, half) = self.implicit_pair(&x, (end - t, &u_end), (mid - t, &at(mid)));
            let two = self.implicit(&half, end - mid, &u_end);
            let error = r * (full.omega - two.omega).abs();
            let scale =
                u_end.forward_speed.abs() + self.params.slip_speed_floor + r * two.omega.abs();
            let tolerance = STEP_TOLERANCE * scale;
            if error <= tolerance {
                out.state = lock_side(&x, &full, &two, r, u_end.forward_speed);
                out.substeps += 1;
                dt = (end - t) * growth(error, tolerance);
                t = end;
            } else {
                // NaN errors shrink too.
                let shrink = 0.9 * (tolerance / error).sqrt();
                dt = (end - t) * if shrink > 0.2 { shrink } else { 0.2 };
            }
        }
    }

    /// One backward-Euler sub-step of `dt` s from `x` with the inputs `u` at its end:
    /// `I_w (ω' − ω) = −dt (r_w F_x(ω') + c_b ω')`, `J' = J + dt F_x(ω')`.
    pub fn implicit(&self, x: &SpinState, dt: f64, u: &WheelInputs) -> SpinState {
        match self.sub_step(x, dt, u) {
            SubStep::Done(state) => state,
            SubStep::Solve(mut solver) => {
                while solver.iterate() {}
                solver.finish()
            }
        }
    }

    /// Two independent sub-steps from `x` (of `dt_a` s to the inputs `u_a`, of `dt_b` s to `u_b`),
    /// each exactly [`RollingWheel::implicit`]'s: their Newton iterations are interleaved, so that
    /// the processor overlaps the two chains of divisions (each iteration waits on the last).
    fn implicit_pair(
        &self,
        x: &SpinState,
        (dt_a, u_a): (f64, &WheelInputs),
        (dt_b, u_b): (f64, &WheelInputs),
    ) -> (SpinState, SpinState) {
        match (self.sub_step(x, dt_a, u_a), self.sub_step(x, dt_b, u_b)) {
            (SubStep::Solve(mut a), SubStep::Solve(mut b)) => {
                let (mut more_a, mut more_b) = (true, true);
                while more_a && more_b {
                    more_a = a.iterate();
                    more_b = b.iterate();
                }
                while more_a {
                    more_a = a.iterate();
                }
                while more_b {
                    more_b = b.iterate();
                }
                (a.finish(), b.finish())
            }
            (a, b) => (a.complete(), b.complete()),
        }
    }

    /// A sub-step set up: done where no friction counts (the bearing alone), else the solver of
    /// its implicit equation.
    fn sub_step<'w>(&'w self, x: &SpinState, dt: f64, u: &WheelInputs) -> SubStep<'w> {
        let p = &self.params;
        let load = u.vertical_load.max(0.0);
        let v = u.forward_speed;
        let r = p.rolling_radius;
        // Divided by dt r F_z: θ (ω' − ω) + μ_x(κ(ω')) + β ω' = 0, increasing in ω'.
        let theta = p.inertia / (dt * r * load);
        let beta = p.bearing_damping / (r * load);
        if !(load > 0.0 && theta.is_finite() && beta.is_finite()) {
            // No friction that counts beside the inertia or the bearing: the bearing alone.
            let omega = x.omega / (1.0 + dt * p.bearing_damping / p.inertia);
            return SubStep::Done(SpinState {
                omega,
                impulse: x.impulse + dt * load * self.drag_friction(self.slip(omega, v)),
            });
        }
        SubStep::Solve(SpinSolver::new(self, *x, dt, load, v, theta, beta))
    }
}

/// A sub-step: its state, or the solver that finds it.
enum SubStep<'w> {
    Done(SpinState),
    Solve(SpinSolver<'w>),
}

impl SubStep<'_> {
    fn complete(self) -> SpinState {
        match self {
            SubStep::Done(state) => state,
            SubStep::Solve(mut solver) => {
                while solver.iterate() {}
                solver.finish()
            }
        }
    }
}

/// The root of `θ (w − ω) + μ_x(κ(w)) + β w`, by Newton's method kept inside the bracket that the
/// signs give: between ω and the equilibrium, which lies between 0 and the lock v_x / r_w. Each
/// point's curve is evaluated once: the residual's at ω starts the iteration, and the root's is
/// the last iterate's where it stays the root.
struct SpinSolver<'w> {
    wheel: &'w RollingWheel,
    x: SpinState,
    dt: f64,
    load: f64,
    v: f64,
    theta: f64,
    beta: f64,
    slip_speed: f64,
    lo: f64,
    hi: f64,
    w: f64,
    // μ_x and its slope at w, where `evaluated`
    at_w: (f64, f64),
    evaluated: bool,
    iterations: usize,
}

impl<'w> SpinSolver<'w> {
    fn new(
        wheel: &'w RollingWheel,
        x: SpinState,
        dt: f64,
        load: f64,
        v: f64,
        theta: f64,
        beta: f64,
    ) -> SpinSolver<'w> {
        let r = wheel.params.rolling_radius;
        let omega = x.omega;
        let lock = v / r;
        let mut s = SpinSolver {
            wheel,
            x,
            dt,
            load,
            v,
            theta,
            beta,
            slip_speed: wheel.slip_speed(v),
            lo: omega,
            hi: omega,
            w: omega,
            at_w: (0.0, 0.0),
            evaluated: true,
            iterations: 0,
        };
        s.at_w = s.friction(omega);
        let (g0, _) = s.residual(omega, s.at_w);
        if g0 == 0.0 {
            s.iterations = MAX_NEWTON;
        } else if g0 < 0.0 {
            s.hi = lock.max(0.0).max(omega);
        } else {
            s.lo = lock.min(0.0).min(omega);
        }
        s
    }

    fn friction(&self, w: f64) -> (f64, f64) {
        let p = &self.wheel.params;
        curve(p.friction_max, p.slip_stiffness, self.wheel.slip(w, self.v))
    }

    fn residual(&self, w: f64, (mu, dmu): (f64, f64)) -> (f64, f64) {
        let r = self.wheel.params.rolling_radius;
        (
            self.theta * (w - self.x.omega) + mu + self.beta * w,
            self.theta + dmu * r / self.slip_speed + self.beta,
        )
    }

    /// One iteration; false once the root is found (to the last double: Newton's steps where they
    /// stay inside the bracket, halvings where not, so the bracket closes in on the root from
    /// both sides).
    fn iterate(&mut self) -> bool {
        if self.iterations >= MAX_NEWTON {
            return false;
        }
        self.iterations += 1;
        let w = self.w;
        if !self.evaluated {
            self.at_w = self.friction(w);
            self.evaluated = true;
        }
        let (g, dg) = self.residual(w, self.at_w);
        if g == 0.0 {
            return false;
        }
        if g < 0.0 {
            self.lo = w;
        } else {
            self.hi = w;
        }
        let newton = w - g / dg;
        if (newton - w).abs() <= f64::EPSILON * w.abs() {
            // Newton's correction is below the last digit of w.
            return false;
        }
        let middle = 0.5 * (self.lo + self.hi);
        if middle <= self.lo || middle >= self.hi {
            return false;
        }
        self.w = if newton > self.lo && newton < self.hi {
            newton
        } else {
            middle
        };
        self.evaluated = false;
        self.iterations < MAX_NEWTON
    }

    /// The sub-step's state from the root.
    fn finish(self) -> SpinState {
        let p = &self.wheel.params;
        let r = p.rolling_radius;
        let (omega0, v) = (self.x.omega, self.v);
        let mut omega = self.w.clamp(self.lo, self.hi);
        // v_x / r_w times r_w need not give v_x back: without a bearing, the root is not past the
        // lock, so take the last double on ω's side of it.
        let side = |w: f64| w * r - v;
        if self.beta == 0.0 {
            for _ in 0..64 {
                if side(omega) * side(omega0) >= 0.0 {
                    break;
                }
                omega = next_toward(omega, omega0);
            }
        }
        let (mu, dmu) = if self.evaluated && omega.to_bits() == self.w.to_bits() {
            self.at_w
        } else {
            self.friction(omega)
        };
        let (dt, load) = (self.dt, self.load);
        // dt F_x(ω') two ways, equal at the root: from the curve, or from the step's balance
        // −(I_w Δω + dt c_b ω') / r_w. The rounding of ω' moves the first by dt F_z μ' r_w / V and
        // the second by I_w / r_w per rad/s: take the one it moves less, so that the impulse is
        // accurate and the balance exact to rounding, in stiff and in gentle sub-steps alike.
        let impulse = if self.theta >= dmu * r / self.wheel.slip_speed(v) {
            dt * load * mu
        } else {
            -(p.inertia * (omega - omega0) + dt * p.bearing_damping * omega) / r
        };
        SpinState {
            omega,
            impulse: self.x.impulse + impulse,
        }
    }
}

/// The Newton iterations one sub-step's root may take (it takes a few).
const MAX_NEWTON: usize = 300;

/// The magic formula with C = 1 and D = `level`, of slope `stiffness` at 0: the value and the
/// derivative at `s`. B s is formed as stiffness s / level, so that no factor overflows alone.
fn curve(level: f64, stiffness: f64, s: f64) -> (f64, f64) {
    let bs = stiffness * s / level;
    if bs.abs() > 1e150 {
        // 1 + (B s)² would overflow: the curve is at its level, its slope below 1e-300.
        return (level.copysign(bs), 0.0);
    }
    let q = 1.0 + bs * bs;
    let root = q.sqrt();
    (level * bs / root, stiffness / (q * root))
}

/// The sub-step's result: the extrapolation `2 two − full` of the half steps and the whole one,
/// second order, where it ends on the same side of the lock v_x / r_w as the half steps (which
/// never cross it); the half steps' result elsewhere. Both keep the momentum balance, which is
/// linear in the states.
fn lock_side(x: &SpinState, full: &SpinState, two: &SpinState, r: f64, v: f64) -> SpinState {
    let extrapolated = SpinState {
        omega: 2.0 * two.omega - full.omega,
        impulse: 2.0 * two.impulse - full.impulse,
    };
    let side = |s: &SpinState| s.omega * r - v;
    let (a, b) = (side(two), side(&extrapolated));
    let same_side = (a > 0.0 && b > 0.0) || (a < 0.0 && b < 0.0);
    // And in the direction both backward-Euler results moved (a scalar autonomous solution is
    // monotone): where the sub-step moves ω by a few last digits, the difference is rounding.
    let moved = extrapolated.omega - x.omega;
    let monotone = moved * (two.omega - x.omega) >= 0.0 && moved * (full.omega - x.omega) >= 0.0;
    if same_side && monotone && extrapolated.omega.is_finite() && extrapolated.impulse.is_finite() {
        extrapolated
    } else {
        *two
    }
}

/// The double next to `x` in the direction of `target` (`f64::next_up` and `next_down` are newer
/// than the workspace's Rust).
fn next_toward(x: f64, target: f64) -> f64 {
    if x == target || x.is_nan() {
        return x;
    }
    if x == 0.0 {
        return f64::from_bits(1).copysign(target - x);
    }
    let away_from_zero = (target > x) == (x > 0.0);
    let bits = x.to_bits();
    f64::from_bits(if away_from_zero { bits + 1 } else { bits - 1 })
}

/// How much longer the next sub-step may be: 0.9 sqrt(tolerance / error) for a first-order error
/// estimate, at most 5 times.
fn growth(error: f64, tolerance: f64) -> f64 {
    if error <= 0.0 {
        5.0
    } else {
        (0.9 * (tolerance / error).sqrt()).clamp(0.2, 5.0)
    }
}
