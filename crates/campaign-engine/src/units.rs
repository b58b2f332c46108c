//! Gear units under a flying airframe: N units, each a stroke-driven gear FMU
//! (FourBarLandingGearStroke) and a wheel FMU (LandingWheel) at a contact point
//! of the airframe, stepped together in one call per airframe step.
//!
//! Frames: body axes x forward, y right, z down, origin at the centre of
//! gravity; the local frame is north-east-down turned by the heading, so that
//! the body's attitude in it is pitch θ then roll φ only:
//! `M = R_y(θ) R_x(φ)` takes body vectors to it.
//! - Stroke of a unit: the depth of its contact point (at zero stroke) below
//!   the ground, `(M r)_z - h` with h the centre of gravity's height, measured
//!   along the strut (body z): divided by `cos θ cos φ`; its rate from the
//!   point's velocity `v + ω × r`, likewise.
//! - The gear's force F acts along the strut (body -z); the wheel takes its
//!   vertical component `F cos θ cos φ` as its load and the contact patch's
//!   velocity along the heading (local x) and across it (local y); its drag
//!   (the step's mean, the change of its drag impulse over the step) and side
//!   force act in the ground plane. The strut is rigid fore and aft and
//!   sideways: those forces reach the airframe at the contact point.
//! - Each step holds the inputs over the step (zero-order hold, as the
//!   campaign master): the forces of the step [t, t + h] are those of the
//!   airframe's state at t.
//!
//! The total force and moment about the centre of gravity (the contact point
//! lies the stroke below its zero-stroke location along the strut) are what
//! the airframe model takes: one force and one moment per step.

use crate::component::{set_parameter, take_texts, Fmu};
use crate::fmi::{self, Instance};
use crate::master::STOP_REACH_CAPACITIES;
use fmi_importer::md::Variable;
use std::path::Path;

/// The variable `name` of `fmu`, of `causality`.
fn variable<'a>(fmu: &'a Fmu, name: &str, causality: &str) -> Result<&'a Variable, String> {
    let v = fmu
        .md
        .variable(name)
        .ok_or_else(|| format!("{} has no variable {name}", fmu.md.model_name))?;
    if v.causality != causality {
        return Err(format!(
            "{}.{name} is {}, not {causality}",
            fmu.md.model_name, v.causality
        ));
    }
    Ok(v)
}

/// The value references of the variables `names` of `fmu`, each of `causality`.
fn value_references<const N: usize>(
    fmu: &Fmu,
    names: [&str; N],
    causality: &str,
) -> Result<[u32; N], String> {
    let mut out = [0; N];
    for (r, name) in out.iter_mut().zip(names) {
        *r = variable(fmu, name, causality)?.value_reference;
    }
    Ok(out)
}

/// A Co-Simulation instance of `fmu` with `parameters` set in initialization mode.
fn instantiate(fmu: &Fmu, name: &str, parameters: &[(String, f64)]) -> Result<Instance, String> {
    let (mut inst, _) = fmu.instantiate(name)?;
    let fail = |inst: &mut Instance, what: &str, status: fmi::Status| {
        format!(
            "{name}: {what} returned {}: {}",
            fmi::status_name(status),
            take_texts(inst, fmi::OK)
        )
    };
    let s = inst.setup_experiment();
    if s > fmi::WARNING {
        return Err(fail(&mut inst, "fmi2SetupExperiment", s));
    }
    let s = inst.enter_initialization_mode();
    if s > fmi::WARNING {
        return Err(fail(&mut inst, "fmi2EnterInitializationMode", s));
    }
    for (p, value) in parameters {
        let v = variable(fmu, p, "parameter")?;
        let what = format!("setting {p} = {value}");
        let s = set_parameter(&mut inst, v, *value, &format!("{name}: {what}"))?;
        if s > fmi::WARNING {
            return Err(fail(&mut inst, &what, s));
        }
    }
    let s = inst.exit_initialization_mode();
    if s > fmi::WARNING {
        return Err(fail(&mut inst, "fmi2ExitInitializationMode", s));
    }
    inst.take_messages();
    Ok(inst)
}
/// A unit as the caller describes it.
#[derive(Clone, Debug)]
pub struct UnitConfig {
    pub name: String,
    /// The contact point at zero stroke relative to the centre of gravity, body
    /// axes (x forward, y right, z down), m.
    pub location: [f64; 3],
    /// Gear and wheel parameters (name, value) over the FMUs' start values.
    pub gear: Vec<(String, f64)>,
    pub wheel: Vec<(String, f64)>,
}

/// The airframe's state at the start of a step (SI, body axes, relative to the ground).
#[derive(Clone, Copy, Debug, Default)]
pub struct Airframe {
    /// Height of the centre of gravity above the ground, m.
    pub height: f64,
    /// Roll φ and pitch θ, rad.
    pub roll: f64,
    pub pitch: f64,
    /// Velocity of the centre of gravity over the ground, body axes, m/s.
    pub velocity: [f64; 3],
    /// Angular velocity (p, q, r), rad/s.
    pub rates: [f64; 3],
}

/// One unit's values of the last step.
#[derive(Clone, Copy, Debug, Default)]
pub struct UnitState {
    pub stroke: f64,
    pub stroke_rate: f64,
    /// The gear's force along the strut, N (>= 0 on the massless wheel).
    pub strut_force: f64,
    /// Its vertical component, the wheel's load, N.
    pub vertical_force: f64,
    /// The wheel's mean drag over the step and its side force, N.
    pub drag_force: f64,
    pub side_force: f64,
    pub spin: f64,
    pub slip: f64,
    pub forward_speed: f64,
    pub contact: bool,
    pub snap_through: bool,
    pub bottomed: bool,
}

struct Unit {
    config: UnitConfig,
    gear: Instance,
    wheel: Instance,
    impulse: f64,
    state: UnitState,
    capacity: f64,
    travel: f64,
    /// The largest physical stroke: the travel plus the stop's reach (see
    /// [`STOP_REACH_CAPACITIES`]); beyond it the step is too coarse for the stop.
    reach: f64,
    /// The wheel keeps its spin in the air (no bearing damping): a unit in the air
    /// need not be stepped until it touches (see [`Units::step`]).
    can_coast: bool,
    /// Time in the air not yet stepped, s, and the inputs it held.
    coasting: f64,
    coast_inputs: [f64; 4],
}

/// Value references of the variables a step uses.
struct Refs {
    gear_in: [u32; 2],
    gear_out: [u32; 1],
    gear_flags: [u32; 3],
    gear_range: [u32; 3],
    wheel_in: [u32; 3],
    wheel_out: [u32; 4],
}

/// Every step of a recorded landing, per unit.
#[derive(Clone, Debug, Default)]
pub struct UnitTrace {
    pub stroke: Vec<f64>,
    pub stroke_rate: Vec<f64>,
    pub vertical_force: Vec<f64>,
    pub drag_force: Vec<f64>,
    pub side_force: Vec<f64>,
    pub spin: Vec<f64>,
    pub slip: Vec<f64>,
    pub forward_speed: Vec<f64>,
    pub snap_through: Vec<bool>,
    pub bottomed: Vec<bool>,
}

pub struct Units {
    units: Vec<Unit>,
    refs: Refs,
    time: f64,
    record: bool,
    /// Step end times of the record and each unit's record.
    pub times: Vec<f64>,
    pub traces: Vec<UnitTrace>,
    force: [f64; 3],
    moment: [f64; 3],
}

fn cross(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

/// `M = R_y(θ) R_x(φ)`, rows, body to the heading-aligned local frame (NED).
fn attitude(roll: f64, pitch: f64) -> [[f64; 3]; 3] {
    let (sf, cf) = roll.sin_cos();
    let (st, ct) = pitch.sin_cos();
    [
        [ct, st * sf, st * cf],
        [0.0, cf, -sf],
        [-st, ct * sf, ct * cf],
    ]
}

fn mul(m: &[[f64; 3]; 3], v: [f64; 3]) -> [f64; 3] {
    [
        m[0][0] * v[0] + m[0][1] * v[1] + m[0][2] * v[2],
        m[1][0] * v[0] + m[1][1] * v[1] + m[1][2] * v[2],
        m[2][0] * v[0] + m[2][1] * v[1] + m[2][2] * v[2],
    ]
}

fn mul_transposed(m: &[[f64; 3]; 3], v: [f64; 3]) -> [f64; 3] {
    [
        m[0][0] * v[0] + m[1][0] * v[1] + m[2][0] * v[2],
        m[0][1] * v[0] + m[1][1] * v[1] + m[2][1] * v[2],
        m[0][2] * v[0] + m[1][2] * v[1] + m[2][2] * v[2],
    ]
}

/// A unit's stroke, stroke rate and the contact patch's velocity along and
/// across the heading, for the airframe's state (see the module's frames).
pub fn contact_kinematics(a: &Airframe, location: [f64; 3]) -> [f64; 4] {
    kinematics(a, &attitude(a.roll, a.pitch), location)
}

/// [`contact_kinematics`] with the attitude's matrix computed once per step.
fn kinematics(a: &Airframe, m: &[[f64; 3]; 3], location: [f64; 3]) -> [f64; 4] {
    let along_strut = m[2][2];
    let depth = mul(m, location)[2] - a.height;
    let w = cross(a.rates, location);
    let v = [
        a.velocity[0] + w[0],
        a.velocity[1] + w[1],
        a.velocity[2] + w[2],
    ];
    let v_local = mul(m, v);
    [
        depth / along_strut,
        v_local[2] / along_strut,
        v_local[0],
        v_local[1],
    ]
}

impl Units {
    /// Instantiates a gear and a wheel for each unit from the two FMUs
    /// (unpacked under `workdir`).
    pub fn open(
        gear_fmu: &Path,
        wheel_fmu: &Path,
        workdir: &Path,
        configs: &[UnitConfig],
        record: bool,
    ) -> Result<Units, String> {
        let gear = Fmu::open(gear_fmu, &workdir.join("gear"))?;
        let wheel = Fmu::open(wheel_fmu, &workdir.join("wheel"))?;
        let [capacity, travel] =
            value_references(&gear, ["capacity", "travel"], "calculatedParameter")?;
        let [k_stop] = value_references(&gear, ["k_stop"], "parameter")?;
        let refs = Refs {
            gear_in: value_references(&gear, ["stroke", "strokeRate"], "input")?,
            gear_out: value_references(&gear, ["force"], "output")?,
            gear_flags: value_references(&gear, ["contact", "snapThrough", "bottomed"], "output")?,
            gear_range: [capacity, travel, k_stop],
            wheel_in: value_references(
                &wheel,
                ["verticalLoad", "forwardSpeed", "sideSpeed"],
                "input",
            )?,
            wheel_out: value_references(
                &wheel,
                ["dragImpulse", "sideForce", "spin", "slip"],
                "output",
            )?,
        };
        let mut units = Vec::new();
        for c in configs {
            let mut g_inst = instantiate(&gear, &format!("{}.gear", c.name), &c.gear)?;
            let w_inst = instantiate(&wheel, &format!("{}.wheel", c.name), &c.wheel)?;
            let mut range = [0.0; 3];
            let s = g_inst.get_real(&refs.gear_range, &mut range);
            if s > fmi::WARNING {
                return Err(format!("{}: cannot read the gear's capacity", c.name));
            }
            units.push(Unit {
                config: c.clone(),
                gear: g_inst,
                wheel: w_inst,
                impulse: 0.0,
                state: UnitState::default(),
                capacity: range[0],
                travel: range[1],
                reach: range[1] + STOP_REACH_CAPACITIES * range[0] / range[2],
                can_coast: c
                    .wheel
                    .iter()
                    .all(|(n, v)| n != "bearingDamping" || *v == 0.0),
                coasting: 0.0,
                coast_inputs: [0.0; 4],
            });
        }
        let n = units.len();
        Ok(Units {
            units,
            refs,
            time: 0.0,
            record,
            times: Vec::new(),
            traces: vec![UnitTrace::default(); n],
            force: [0.0; 3],
            moment: [0.0; 3],
        })
    }

    pub fn names(&self) -> Vec<String> {
        self.units.iter().map(|u| u.config.name.clone()).collect()
    }

    /// Each unit's (capacity N, travel m).
    pub fn ranges(&self) -> Vec<(f64, f64)> {
        self.units.iter().map(|u| (u.capacity, u.travel)).collect()
    }

    pub fn states(&self) -> Vec<UnitState> {
        self.units.iter().map(|u| u.state).collect()
    }

    /// Total force (body axes, N) and moment about the centre of gravity (N m) of the last step.
    pub fn total(&self) -> ([f64; 3], [f64; 3]) {
        (self.force, self.moment)
    }

    /// One step [t, t + h] of every unit from the airframe's state at t: each
    /// gear then its wheel; the total force and moment are kept for [`Units::total`].
    ///
    /// A unit whose contact point stays above the ground (stroke <= 0 now and no
    /// force in its last step) gives no force and its wheel no torque (no bearing
    /// damping): its FMUs are not called; the time in the air is stepped in one
    /// step (both FMUs take any step size) just before it next touches, so their
    /// times and states are what stepping every step would give.
    pub fn step(&mut self, airframe: &Airframe, h: f64) -> Result<(), String> {
        let t = self.time;
        let m = attitude(airframe.roll, airframe.pitch);
        let along_strut = m[2][2];
        let mut force = [0.0; 3];
        let mut moment = [0.0; 3];
        for u in &mut self.units {
            let [stroke, stroke_rate, vx, vy] = kinematics(airframe, &m, u.config.location);
            if stroke.is_nan() || stroke > u.reach {
                return Err(format!(
                    "{}: the stroke {stroke:.6} m at t = {t} s is past the travel plus the stop's reach, \
                     {:.6} m: the step is too coarse for the stop (or the airframe's state is not finite)",
                    u.config.name, u.reach
                ));
            }
            if u.can_coast && stroke <= 0.0 && u.state.strut_force == 0.0 {
                if u.coasting == 0.0 {
                    u.coast_inputs = [stroke, stroke_rate, vx, vy];
                }
                u.coasting += h;
                u.state = UnitState {
                    stroke,
                    stroke_rate,
                    drag_force: 0.0,
                    side_force: 0.0,
                    forward_speed: vx,
                    contact: false,
                    ..u.state
                };
                continue;
            }
            if u.coasting > 0.0 {
                let start = t - u.coasting;
                let [x, xd, cvx, cvy] = u.coast_inputs;
                let status = u.gear.set_real(&self.refs.gear_in, &[x, xd]);
                let status = status.max(u.gear.do_step(start, u.coasting));
                if status > fmi::WARNING {
                    return Err(step_failure(
                        &mut u.gear,
                        &u.config.name,
                        "gear",
                        status,
                        start,
                    ));
                }
                let status = u.wheel.set_real(&self.refs.wheel_in, &[0.0, cvx, cvy]);
                let status = status.max(u.wheel.do_step(start, u.coasting));
                let mut j = [0.0];
                let status = status.max(u.wheel.get_real(&self.refs.wheel_out[..1], &mut j));
                if status > fmi::WARNING {
                    return Err(step_failure(
                        &mut u.wheel,
                        &u.config.name,
                        "wheel",
                        status,
                        start,
                    ));
                }
                u.impulse = j[0];
                u.coasting = 0.0;
            }
            let status = u.gear.set_real(&self.refs.gear_in, &[stroke, stroke_rate]);
            let status = status.max(u.gear.do_step(t, h));
            let mut f = [0.0];
            let status = status.max(u.gear.get_real(&self.refs.gear_out, &mut f));
            let mut flags = [0; 3];
            let status = status.max(u.gear.get_boolean(&self.refs.gear_flags, &mut flags));
            if status > fmi::WARNING {
                return Err(step_failure(&mut u.gear, &u.config.name, "gear", status, t));
            }
            let strut_force = f[0];
            let vertical = strut_force * along_strut;
            let status = u.wheel.set_real(&self.refs.wheel_in, &[vertical, vx, vy]);
            let status = status.max(u.wheel.do_step(t, h));
            let mut out = [0.0; 4];
            let status = status.max(u.wheel.get_real(&self.refs.wheel_out, &mut out));
            if status > fmi::WARNING {
                return Err(step_failure(
                    &mut u.wheel,
                    &u.config.name,
                    "wheel",
                    status,
                    t,
                ));
            }
            let drag = (out[0] - u.impulse) / h;
            u.impulse = out[0];
            u.state = UnitState {
                stroke,
                stroke_rate,
                strut_force,
                vertical_force: vertical,
                drag_force: drag,
                side_force: out[1],
                spin: out[2],
                slip: out[3],
                forward_speed: vx,
                contact: flags[0] != 0,
                snap_through: flags[1] != 0,
                bottomed: flags[2] != 0,
            };
            let tyre = mul_transposed(&m, [drag, out[1], 0.0]);
            let f_body = [tyre[0], tyre[1], tyre[2] - strut_force];
            // The contact point: the stroke below its zero-stroke location along the strut.
            let l = u.config.location;
            let point = [l[0], l[1], l[2] - stroke.max(0.0)];
            let r = cross(point, f_body);
            for k in 0..3 {
                force[k] += f_body[k];
                moment[k] += r[k];
            }
        }
        self.force = force;
        self.moment = moment;
        self.time = t + h;
        if self.record {
            self.times.push(self.time);
            for (u, tr) in self.units.iter().zip(&mut self.traces) {
                let s = &u.state;
                tr.stroke.push(s.stroke);
                tr.stroke_rate.push(s.stroke_rate);
                tr.vertical_force.push(s.vertical_force);
                tr.drag_force.push(s.drag_force);
                tr.side_force.push(s.side_force);
                tr.spin.push(s.spin);
                tr.slip.push(s.slip);
                tr.forward_speed.push(s.forward_speed);
                tr.snap_through.push(s.snap_through);
                tr.bottomed.push(s.bottomed);
            }
        }
        Ok(())
    }

    /// The FMUs' warnings since the last call: (unit, message).
    pub fn take_warnings(&mut self) -> Vec<(String, String)> {
        let mut out = Vec::new();
        for u in &mut self.units {
            for inst in [&mut u.gear, &mut u.wheel] {
                for (status, _, m) in inst.take_messages() {
                    if status >= fmi::WARNING {
                        out.push((u.config.name.clone(), m));
                    }
                }
            }
        }
        out
    }
}

fn step_failure(
    inst: &mut Instance,
    unit: &str,
    what: &str,
    status: fmi::Status,
    t: f64,
) -> String {
    format!(
        "{unit}.{what}: step at t = {t} s returned {}: {}",
        fmi::status_name(status),
        take_texts(inst, fmi::OK)
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn kinematics_of_a_pitched_rolled_airframe() {
        // Independent: the point's NED position and velocity from the full
        // rotation matrix written out as the product of the two rotations.
        let (roll, pitch) = (0.1_f64, 0.2_f64);
        let a = Airframe {
            height: 0.5,
            roll,
            pitch,
            velocity: [20.0, 0.3, 1.5],
            rates: [0.2, -0.4, 0.1],
        };
        let r = [-0.2, 0.7, 0.6];
        let ry = [
            [pitch.cos(), 0.0, pitch.sin()],
            [0.0, 1.0, 0.0],
            [-pitch.sin(), 0.0, pitch.cos()],
        ];
        let rx = [
            [1.0, 0.0, 0.0],
            [0.0, roll.cos(), -roll.sin()],
            [0.0, roll.sin(), roll.cos()],
        ];
        let mut m = [[0.0; 3]; 3];
        for i in 0..3 {
            for j in 0..3 {
                m[i][j] = (0..3).map(|k| ry[i][k] * rx[k][j]).sum();
            }
        }
        let pos: f64 = (0..3).map(|k| m[2][k] * r[k]).sum();
        let w = cross(a.rates, r);
        let v: Vec<f64> = (0..3)
            .map(|i| (0..3).map(|k| m[i][k] * (a.velocity[k] + w[k])).sum())
            .collect();
        let c = pitch.cos() * roll.cos();
        let k = contact_kinematics(&a, r);
        assert!((k[0] - (pos - a.height) / c).abs() < 1e-14);
        assert!((k[1] - v[2] / c).abs() < 1e-14);
        assert!((k[2] - v[0]).abs() < 1e-14);
        assert!((k[3] - v[1]).abs() < 1e-14);
    }
}
