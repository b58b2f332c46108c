//! The fixed-step master over an SSP system: every component instantiated
//! once, reset between landings, and stepped Gauss-Seidel with a zero-order
//! hold, in the sequence of the tests' oracle tests/python/oracle/cosim.py:
//!
//! - t = 0, after initialization: in execution order, each component gets the
//!   connected inputs whose source has been read already, then its outputs are
//!   read;
//! - each step [t_n, t_n + h], in execution order: the component's connected
//!   inputs from the latest outputs of their sources (those stepped earlier in
//!   this step give their new values, the others hold theirs from t_n),
//!   fmi2DoStep(t_n, h), its outputs read.
//!
//! - after the sweep (and at t = 0), each component whose connected inputs come
//!   from components after it (the rig's gearForce) gets them, and its outputs
//!   are read again: the rig's outputs of the force it holds over the next step
//!   (tyreForce, the load factors) belong to the point, as in cosim.py.
//!
//! The execution order puts first the components none of whose connected
//! outputs depend directly on their connected inputs (the rig, whose stroke
//! and rate are its states), in the SSD's order otherwise.
//!
//! This is the only landing master: the campaigns (`System::run`), the
//! certification drops, the drop tests and the reports (`System::run_one`)
//! run on it, and its figures are metrics.rs's.

use crate::component::{set_parameter, take_texts, Fmu, LOG_CATEGORIES};
use crate::fmi::{self, Instance, Status};
use crate::metrics::{Accumulator, Figures, Point};
use crate::ssp::{self, Bound};
use fmi_importer::md::{VarType, Variable};
use std::path::Path;

/// The variables the figures read: component `rig` (the airframe: its stroke,
/// rate and parameters) and component `gear` (its force, damping, spring and
/// pin forces and flags).
pub const STROKE: &str = "rig.stroke";
pub const STROKE_RATE: &str = "rig.strokeRate";
pub const FORCE: &str = "gear.force";
pub const DAMPING: &str = "gear.damping";
pub const SPRING_FORCE: &str = "gear.springForce";
/// The pins of the linkage: the landing's peakPinForce is the largest of them.
pub const PIN_FORCES: [&str; 4] = [
    "gear.pinForceA",
    "gear.pinForceB",
    "gear.pinForceC",
    "gear.pinForceD",
];
pub const SNAP_THROUGH: &str = "gear.snapThrough";
/// The carriage (the rig's mass): its height and velocity (locals of the rig),
/// the ground reaction and the rig's own load factors.
pub const Z: &str = "rig.z";
pub const V: &str = "rig.v";
pub const TYRE_FORCE: &str = "rig.tyreForce";
pub const LOAD_FACTOR: &str = "rig.loadFactor";
pub const INERTIA_LOAD_FACTOR: &str = "rig.inertiaLoadFactor";
pub const GROUND_LOAD_FACTOR: &str = "rig.groundLoadFactor";
pub const BOTTOMED: &str = "gear.bottomed";
pub const MASS: &str = "rig.mass";
pub const GRAVITY: &str = "rig.g";
pub const LIFT_FACTOR: &str = "rig.liftFactor";
/// A rig that carries a wheel (wheelMass > 0) has a strut stroke, not a
/// height: the lift-off stop and the bounce height need the single mass.
pub const WHEEL_MASS: &str = "rig.wheelMass";
/// The gear's damper law (1 linear, 2 orifice: the degree of its force in the
/// stroke rate), for the damper's dissipation; a gear without it is linear.
pub const DAMPER_LAW: &str = "gear.damperLaw";
/// The gear's end of travel, capacity and stop stiffness: the physical range
/// of the stroke (see [`STOP_REACH_CAPACITIES`]). A system without them is
/// checked for finite values only.
pub const TRAVEL: &str = "gear.travel";
pub const CAPACITY: &str = "gear.capacity";
pub const K_STOP: &str = "gear.k_stop";
/// The stop's reach: the stroke beyond the travel at which the stop's force
/// k_stop (stroke - travel) reaches this many times the capacity (on a strut,
/// also the top-out stop's k_stop |stroke| below stroke = 0). A landing whose
/// stroke goes past the travel plus the reach has left the physical range: a
/// communication step too coarse for the stop is the usual cause.
pub const STOP_REACH_CAPACITIES: f64 = 100.0;

const EVENT_CATEGORIES: [&str; 4] = [
    "logEvents",
    "logStatusWarning",
    "logStatusError",
    "logStatusFatal",
];

struct Node {
    name: String,
    fmu: Fmu,
    instance: Option<Instance>,
    needs_reset: bool,
    bindings: Vec<(String, Bound)>,
    in_vr: Vec<u32>,
    in_src: Vec<(usize, usize)>,
    in_buf: Vec<f64>,
    /// The inputs whose sources come later in the order (set after the sweep).
    back_vr: Vec<u32>,
    back_src: Vec<(usize, usize)>,
    back_buf: Vec<f64>,
    logs_events: bool,
    out_vr: Vec<u32>,
    out_buf: Vec<f64>,
    /// Each slot's variable (index into md.variables).
    out_idx: Vec<usize>,
    /// The slots read after the node's step, and after its inputs from later
    /// nodes are set (those that depend on them), with their buffers.
    step_read: Reads,
    back_read: Reads,
    bool_vr: Vec<u32>,
    bool_buf: Vec<i32>,
}

impl Node {
    /// The instance, there outside a run's setup.
    fn inst(&mut self) -> &mut Instance {
        self.instance.as_mut().expect("instance")
    }
}

/// One variable of the system, for a campaign's checks.
#[derive(Clone, Debug)]
pub struct VariableInfo {
    pub component: String,
    pub name: String,
    /// Real, Integer, Boolean, Enumeration or String.
    pub type_name: &'static str,
    pub causality: String,
    pub variability: String,
    pub start: Option<f64>,
    pub min: Option<f64>,
    pub max: Option<f64>,
    pub unit: Option<String>,
}

/// Where a landing ends before its stop time.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Stop {
    /// At the stop time.
    Never,
    /// Once the single mass has left the ground for good (changes no
    /// campaign figure).
    LiftedOffForGood,
    /// At the end of the first rebound (metrics.rs): the drop's figures.
    FirstRebound,
}

#[derive(Clone, Copy, Debug)]
pub struct Options {
    pub stop_time: f64,
    pub step: f64,
    pub stop: Stop,
    /// Keep every communication point of the figures' variables (for tests).
    pub record: bool,
    /// Log the FMUs' logEvents too (Outcome::messages).
    pub log_events: bool,
}

/// Every communication point of a recorded landing.
#[derive(Clone, Debug, Default)]
pub struct Trace {
    pub stroke: Vec<f64>,
    pub stroke_rate: Vec<f64>,
    pub force: Vec<f64>,
    pub damping: Vec<f64>,
    pub spring_force: Vec<f64>,
    pub pin_force: Vec<f64>,
    pub snap_through: Vec<bool>,
    pub bottomed: Vec<bool>,
}

impl Trace {
    fn push(&mut self, p: &Point) {
        self.stroke.push(p.stroke);
        self.stroke_rate.push(p.stroke_rate);
        self.force.push(p.force);
        self.damping.push(p.damping);
        self.spring_force.push(p.spring_force);
        self.pin_force.push(p.pin_force);
        self.snap_through.push(p.snap_through);
        self.bottomed.push(p.bottomed);
    }
}

/// What one landing gave.
#[derive(Clone, Debug)]
pub struct Outcome {
    /// Err: why the landing failed: the FMU's refusal, with its messages, a
    /// parameter outside its declared bounds, or a state that left the
    /// physical range (the landing stopped there).
    pub result: Result<Landing, String>,
    /// The FMUs' warnings of an ok run.
    pub warnings: String,
    pub trace: Option<Trace>,
    /// Every communication point of the variables asked for (`run_one`), one
    /// column each, in their order (Booleans as 0 and 1).
    pub recorded: Vec<Vec<f64>>,
    /// Every message the FMUs logged: (component, status, category, text).
    pub messages: Vec<(String, i32, String, String)>,
}

#[derive(Clone, Debug)]
pub struct Landing {
    pub figures: Figures,
    pub mass: f64,
    pub g: f64,
    pub lift_factor: f64,
    /// The rig's wheel m2 (kg; 0: the single-mass rig).
    pub wheel_mass: f64,
    /// Communication steps taken (fewer than stop_time / step after a stop).
    pub steps: usize,
    /// The stroke rate at t = 0, m/s (the sink speed at a touchdown there).
    pub initial_stroke_rate: f64,
}

impl Landing {
    /// What the gear must absorb by the balance of the mass, J: its kinetic
    /// energy at t = 0 plus the fall over the largest stroke under the lift,
    /// `m v0² / 2 + m g (1 - λ) x_max` (the single-mass rig's).
    pub fn required_energy(&self) -> f64 {
        let (m, v0) = (self.mass, self.initial_stroke_rate);
        0.5 * m * v0 * v0 + m * self.g * (1.0 - self.lift_factor) * self.figures.max_stroke
    }
}

type Slot = (usize, usize);

pub struct System {
    nodes: Vec<Node>,
    /// The components in the roles of the rig and the gear (see [`roles`]).
    roles: (String, String),
    stroke: Slot,
    stroke_rate: Slot,
    force: Slot,
    damping: Slot,
    spring_force: Slot,
    pin_forces: [Slot; 4],
    snap_through: Slot,
    bottomed: Slot,
    z: Slot,
    v: Slot,
    tyre_force: Slot,
    load_factor: Slot,
    inertia_load_factor: Slot,
    ground_load_factor: Slot,
}

/// Some of a node's output slots, read in one fmi2GetReal.
#[derive(Clone, Debug, Default)]
struct Reads {
    slots: Vec<usize>,
    vr: Vec<u32>,
    buf: Vec<f64>,
}

impl Reads {
    #[inline]
    fn read(&mut self, inst: &mut Instance, out: &mut [f64]) -> Status {
        if self.vr.is_empty() {
            return fmi::OK;
        }
        let st = inst.get_real(&self.vr, &mut self.buf);
        for (&slot, &x) in self.slots.iter().zip(&self.buf) {
            out[slot] = x;
        }
        st
    }
}

/// Where a variable a run records is read: a Real or a Boolean slot.
#[derive(Clone, Copy, Debug)]
enum Column {
    Real(Slot),
    Boolean(Slot),
}

/// The slot of a Real variable's value in its node's outputs read at every
/// point (added there the first time).
fn real_slot(nodes: &mut [Node], n: usize, i: usize) -> Result<usize, String> {
    let v = &nodes[n].fmu.md.variables[i];
    if v.var_type != VarType::Real {
        return Err(format!(
            "{}.{} is a {}, not a Real",
            nodes[n].name,
            v.name,
            v.var_type.name()
        ));
    }
    let vr = v.value_reference;
    let node = &mut nodes[n];
    Ok(match node.out_vr.iter().position(|&r| r == vr) {
        Some(s) => s,
        None => {
            node.out_vr.push(vr);
            node.out_buf.push(0.0);
            node.out_idx.push(i);
            node.out_vr.len() - 1
        }
    })
}

/// The components in the roles of the rig and the gear: those named `rig` and
/// `gear`, or else the one pair connected as a drop test connects them (the
/// rig's stroke and strokeRate into the gear's, the gear's force into the
/// rig's gearForce), whatever their names.
pub fn roles(structure: &ssp::SystemStructure) -> Result<(String, String), String> {
    let named = |n: &str| structure.components.iter().any(|c| c.name == n);
    if named("rig") && named("gear") {
        return Ok(("rig".into(), "gear".into()));
    }
    let linked = |from: (&str, &str), to: (&str, &str)| {
        structure.connections.iter().any(|c| {
            (c.from.0.as_str(), c.from.1.as_str()) == from
                && (c.to.0.as_str(), c.to.1.as_str()) == to
        })
    };
    let mut pairs = Vec::new();
    for r in &structure.components {
        for g in &structure.components {
            let (r, g) = (r.name.as_str(), g.name.as_str());
            if r != g
                && linked((r, "stroke"), (g, "stroke"))
                && linked((r, "strokeRate"), (g, "strokeRate"))
                && linked((g, "force"), (r, "gearForce"))
            {
                pairs.push((r.to_string(), g.to_string()));
            }
        }
    }
    match pairs.len() {
        1 => Ok(pairs.remove(0)),
        n => Err(format!(
            "{} rig/gear pair: expected components named rig and gear, or one component whose stroke and \
             strokeRate feed another's stroke and strokeRate and whose gearForce takes its force",
            if n == 0 { "no" } else { "more than one" }
        )),
    }
}

/// A figure's variable ("rig.x", "gear.x") in the system's components.
fn in_roles(roles: &(String, String), name: &str) -> String {
    match name.split_once('.') {
        Some(("rig", var)) => format!("{}.{var}", roles.0),
        Some(("gear", var)) => format!("{}.{var}", roles.1),
        _ => name.to_string(),
    }
}

/// A variable the master can read at every point: an output or a local.
fn readable(nodes: &[Node], name: &str) -> Result<(usize, usize), String> {
    let (comp, var) = split(name)?;
    let (n, i) = lookup(nodes, comp, var)?;
    let causality = &nodes[n].fmu.md.variables[i].causality;
    if causality != "output" && causality != "local" {
        return Err(format!("{name} is a {causality}, not an output or a local"));
    }
    Ok((n, i))
}

/// The node of the component `comp` and the index of its variable `var`.
fn lookup(nodes: &[Node], comp: &str, var: &str) -> Result<(usize, usize), String> {
    let n = nodes
        .iter()
        .position(|n| n.name == comp)
        .ok_or_else(|| format!("no component {comp} in the SSP"))?;
    let i = nodes[n]
        .fmu
        .md
        .index(var)
        .ok_or_else(|| format!("{comp} has no variable {var}"))?;
    Ok((n, i))
}

fn split(name: &str) -> Result<(&str, &str), String> {
    name.split_once('.')
        .ok_or_else(|| format!("{name}: not a component.variable name"))
}

fn failure(node: &mut Node, function: &str, status: Status, t: Option<f64>) -> String {
    let mut m = format!("{}: {function}", node.name);
    if let Some(t) = t {
        m.push_str(&format!(" at t = {t} s"));
    }
    m.push_str(&format!(" returned {}", fmi::status_name(status)));
    if let Some(i) = node.instance.as_mut() {
        let texts = take_texts(i, fmi::WARNING);
        if !texts.is_empty() {
            m.push_str(": ");
            m.push_str(&texts);
        }
    }
    if status >= fmi::FATAL {
        node.instance = None;
    }
    m
}

macro_rules! check {
    ($node:expr, $status:expr, $function:expr, $t:expr) => {{
        let status = $status;
        if status > fmi::WARNING {
            return Err(failure($node, $function, status, $t));
        }
    }};
}

impl System {
    /// Reads the SSP at `path`, unpacks its FMUs into `dir` (once: see
    /// ssp::open), loads them and instantiates each component.
    pub fn open(path: &Path, dir: &Path) -> Result<System, String> {
        let (structure, unpacked) = ssp::open(path, dir)?;
        let roles = roles(&structure)?;
        let role = |name: &str| in_roles(&roles, name);
        let mut nodes = Vec::new();
        for (c, u) in structure.components.iter().zip(unpacked) {
            for (name, _) in &c.parameters {
                match u.md.variable(name) {
                    Some(v) if v.causality == "parameter" => {}
                    _ => {
                        return Err(format!(
                            "the SSP binds {}.{name}, which is no parameter",
                            c.name
                        ))
                    }
                }
            }
            nodes.push(Node {
                name: c.name.clone(),
                fmu: Fmu::load(&u.dir, u.md)?,
                instance: None,
                needs_reset: false,
                bindings: c.parameters.clone(),
                in_vr: Vec::new(),
                in_src: Vec::new(),
                in_buf: Vec::new(),
                back_vr: Vec::new(),
                back_src: Vec::new(),
                back_buf: Vec::new(),
                logs_events: false,
                out_vr: Vec::new(),
                out_buf: Vec::new(),
                out_idx: Vec::new(),
                step_read: Reads::default(),
                back_read: Reads::default(),
                bool_vr: Vec::new(),
                bool_buf: Vec::new(),
            });
        }
        let find = |nodes: &[Node],
                    comp: &str,
                    var: &str,
                    causality: &str|
         -> Result<(usize, usize), String> {
            let (n, i) = lookup(nodes, comp, var)?;
            let v = &nodes[n].fmu.md.variables[i];
            if v.causality != causality {
                return Err(format!(
                    "{comp}.{var} is {}, not an {causality}",
                    v.causality
                ));
            }
            Ok((n, i))
        };
        // Execution order: components whose connected outputs need none of
        // their connected inputs first.
        let mut leads = Vec::new();
        let mut rest = Vec::new();
        for (k, node) in nodes.iter().enumerate() {
            let mut outs = Vec::new();
            let mut ins = Vec::new();
            for c in &structure.connections {
                if c.from.0 == node.name {
                    outs.push(find(&nodes, &c.from.0, &c.from.1, "output")?.1);
                }
                if c.to.0 == node.name {
                    ins.push(find(&nodes, &c.to.0, &c.to.1, "input")?.1);
                }
            }
            if outs.iter().any(|&o| node.fmu.md.feeds_through(o, &ins)) {
                rest.push(k);
            } else {
                leads.push(k);
            }
        }
        let order: Vec<usize> = leads.into_iter().chain(rest).collect();
        let mut nodes: Vec<Node> = {
            let mut slots: Vec<Option<Node>> = nodes.into_iter().map(Some).collect();
            order
                .iter()
                .map(|&k| slots[k].take().expect("each once"))
                .collect()
        };
        // Output slots: connected outputs and the figures' outputs.
        for c in &structure.connections {
            let (sn, si) = find(&nodes, &c.from.0, &c.from.1, "output")?;
            let (tn, ti) = find(&nodes, &c.to.0, &c.to.1, "input")?;
            let slot = real_slot(&mut nodes, sn, si)?;
            let tv = &nodes[tn].fmu.md.variables[ti];
            if tv.var_type != VarType::Real {
                return Err(format!(
                    "{}.{}: only Real connections are supported",
                    c.to.0, c.to.1
                ));
            }
            let vr = tv.value_reference;
            if sn < tn {
                nodes[tn].in_vr.push(vr);
                nodes[tn].in_src.push((sn, slot));
                nodes[tn].in_buf.push(0.0);
            } else {
                nodes[tn].back_vr.push(vr);
                nodes[tn].back_src.push((sn, slot));
                nodes[tn].back_buf.push(0.0);
            }
        }
        let figure = |nodes: &[Node], name: &str| -> Result<(usize, usize), String> {
            let (comp, var) = split(name)?;
            find(nodes, comp, var, "output")
                .map_err(|e| format!("the landing's figures need {name}: {e}"))
        };
        let mut real = |name: &str| -> Result<Slot, String> {
            let (n, i) = figure(&nodes, name)?;
            Ok((n, real_slot(&mut nodes, n, i)?))
        };
        let stroke = real(&role(STROKE))?;
        let stroke_rate = real(&role(STROKE_RATE))?;
        let force = real(&role(FORCE))?;
        let damping = real(&role(DAMPING))?;
        let spring_force = real(&role(SPRING_FORCE))?;
        let pin_forces = [
            real(&role(PIN_FORCES[0]))?,
            real(&role(PIN_FORCES[1]))?,
            real(&role(PIN_FORCES[2]))?,
            real(&role(PIN_FORCES[3]))?,
        ];
        let mut boolean = |name: &str| -> Result<Slot, String> {
            let (n, i) = figure(&nodes, name)?;
            let v = &nodes[n].fmu.md.variables[i];
            if v.var_type != VarType::Boolean {
                return Err(format!("{name} is not a Boolean"));
            }
            let vr = v.value_reference;
            nodes[n].bool_vr.push(vr);
            nodes[n].bool_buf.push(0);
            Ok((n, nodes[n].bool_vr.len() - 1))
        };
        let snap_through = boolean(&role(SNAP_THROUGH))?;
        let bottomed = boolean(&role(BOTTOMED))?;
        let mut carriage = |name: &str| -> Result<Slot, String> {
            let (n, i) = readable(&nodes, name)
                .map_err(|e| format!("the landing's figures need {name}: {e}"))?;
            Ok((n, real_slot(&mut nodes, n, i)?))
        };
        let z = carriage(&role(Z))?;
        let v = carriage(&role(V))?;
        let tyre_force = carriage(&role(TYRE_FORCE))?;
        let load_factor = carriage(&role(LOAD_FACTOR))?;
        let inertia_load_factor = carriage(&role(INERTIA_LOAD_FACTOR))?;
        let ground_load_factor = carriage(&role(GROUND_LOAD_FACTOR))?;
        let mut system = System {
            nodes,
            roles,
            stroke,
            stroke_rate,
            force,
            damping,
            spring_force,
            pin_forces,
            snap_through,
            bottomed,
            z,
            v,
            tyre_force,
            load_factor,
            inertia_load_factor,
            ground_load_factor,
        };
        for k in 0..system.nodes.len() {
            system.instantiate(k)?;
        }
        Ok(system)
    }

    fn instantiate(&mut self, k: usize) -> Result<(), String> {
        let node = &mut self.nodes[k];
        let (i, st) = node.fmu.instantiate(&node.name)?;
        node.instance = Some(i);
        node.needs_reset = false;
        node.logs_events = false;
        check!(node, st, "fmi2SetDebugLogging", None);
        Ok(())
    }

    /// Every variable of every component.
    pub fn variables(&self) -> Vec<VariableInfo> {
        let mut out = Vec::new();
        for n in &self.nodes {
            for v in &n.fmu.md.variables {
                out.push(VariableInfo {
                    component: n.name.clone(),
                    name: v.name.clone(),
                    type_name: v.type_name(),
                    causality: v.causality.clone(),
                    variability: v.variability.clone(),
                    start: v.start_value().ok().flatten(),
                    min: v.min_value().ok().flatten(),
                    max: v.max_value().ok().flatten(),
                    unit: v.unit.clone(),
                });
            }
        }
        out
    }

    /// The SSP's parameter bindings: (component, variable, value), in
    /// execution order.
    pub fn bindings(&self) -> Vec<(String, String, Bound)> {
        self.nodes
            .iter()
            .flat_map(|n| {
                n.bindings
                    .iter()
                    .map(|(name, b)| (n.name.clone(), name.clone(), *b))
            })
            .collect()
    }

    /// The components in the roles of the rig and the gear.
    pub fn roles(&self) -> (String, String) {
        self.roles.clone()
    }

    /// (component, model name, GUID) in execution order.
    pub fn components(&self) -> Vec<(String, String, String)> {
        self.nodes
            .iter()
            .map(|n| {
                (
                    n.name.clone(),
                    n.fmu.md.model_name.clone(),
                    n.fmu.md.guid.clone(),
                )
            })
            .collect()
    }

    /// One landing from t = 0 to opts.stop_time with the parameters set over
    /// the SSP's bindings.
    pub fn run(&mut self, params: &[(&str, f64)], opts: &Options) -> Outcome {
        self.run_one(params, opts, &[], &[])
    }

    /// One landing as [`System::run`], recording every point of the variables
    /// `record` (outputs or locals, Real or Boolean) and the signed peaks of
    /// the Real variables `members` (Figures::member_peaks, in their order).
    pub fn run_one(
        &mut self,
        params: &[(&str, f64)],
        opts: &Options,
        record: &[&str],
        members: &[&str],
    ) -> Outcome {
        let mut trace = opts.record.then(Trace::default);
        let mut recorded = Vec::new();
        let result = self.columns(record).and_then(|columns| {
            let members = self.columns(members)?;
            if members.iter().any(|c| matches!(c, Column::Boolean(_))) {
                return Err("a member load is a Real".to_string());
            }
            recorded = vec![Vec::new(); columns.len()];
            self.simulate(
                params,
                opts,
                trace.as_mut(),
                &columns,
                &members,
                &mut recorded,
            )
        });
        let mut warnings = Vec::new();
        let mut messages = Vec::new();
        for node in &mut self.nodes {
            if let Some(i) = node.instance.as_mut() {
                if result.is_ok() {
                    let _ = i.terminate();
                }
                for (status, category, m) in i.take_messages() {
                    if category != "logEvents" {
                        warnings.push(format!("{}: {m}", node.name));
                    }
                    messages.push((node.name.clone(), status as i32, category, m));
                }
                node.needs_reset = true;
            }
        }
        Outcome {
            result,
            warnings: warnings.join("; "),
            trace,
            recorded,
            messages,
        }
    }

    /// The values of the Real variables `names` right after initialization with
    /// `params` (e.g. the gear's capacity, strokeAtCapacity and travel).
    pub fn values(&mut self, params: &[(&str, f64)], names: &[&str]) -> Result<Vec<f64>, String> {
        let result = self.prepare(params, false).and_then(|()| {
            names
                .iter()
                .map(|&name| self.parameter(name)?.ok_or(format!("no variable {name}")))
                .collect()
        });
        self.finish(result.is_ok());
        result
    }

    /// One component driven alone after initialization with `params`: for each
    /// row of `rows` its Real `inputs` are set to the row, fmi2DoStep(i dt, dt)
    /// and its Real `outputs` read (e.g. the gear's static curve: stroke and
    /// strokeRate 0 in, force out). One row of outputs per row.
    pub fn drive(
        &mut self,
        params: &[(&str, f64)],
        component: &str,
        inputs: &[&str],
        rows: &[Vec<f64>],
        outputs: &[&str],
        dt: f64,
    ) -> Result<Vec<Vec<f64>>, String> {
        let result = self.prepare(params, false).and_then(|()| {
            let n = self
                .nodes
                .iter()
                .position(|n| n.name == component)
                .ok_or_else(|| format!("no component {component} in the SSP"))?;
            let vr = |names: &[&str], node: &Node| -> Result<Vec<u32>, String> {
                names
                    .iter()
                    .map(|name| {
                        node.fmu
                            .md
                            .variable(name)
                            .filter(|v| v.var_type == VarType::Real)
                            .map(|v| v.value_reference)
                            .ok_or_else(|| format!("{component} has no Real variable {name}"))
                    })
                    .collect()
            };
            let (in_vr, out_vr) = (vr(inputs, &self.nodes[n])?, vr(outputs, &self.nodes[n])?);
            let mut out = Vec::with_capacity(rows.len());
            for (i, row) in rows.iter().enumerate() {
                if row.len() != in_vr.len() {
                    return Err(format!(
                        "row {i} has {} values for {} inputs",
                        row.len(),
                        in_vr.len()
                    ));
                }
                let node = &mut self.nodes[n];
                let inst = node.instance.as_mut().expect("instance");
                let mut values = vec![0.0; out_vr.len()];
                let t = i as f64 * dt;
                let mut st = inst.set_real(&in_vr, row);
                if st <= fmi::WARNING {
                    st = inst.do_step(t, dt);
                }
                if st <= fmi::WARNING {
                    st = inst.get_real(&out_vr, &mut values);
                }
                check!(node, st, "fmi2SetReal/fmi2DoStep/fmi2GetReal", Some(t));
                out.push(values);
            }
            Ok(out)
        });
        self.finish(result.is_ok());
        result
    }

    /// After a run: terminated where it went well, reset before the next.
    fn finish(&mut self, ok: bool) {
        for node in &mut self.nodes {
            if let Some(i) = node.instance.as_mut() {
                if ok {
                    let _ = i.terminate();
                }
                // Said in the result already where it failed.
                drop(i.take_messages());
                node.needs_reset = true;
            }
        }
    }

    /// Where each named variable is read at every point.
    fn columns(&mut self, names: &[&str]) -> Result<Vec<Column>, String> {
        names
            .iter()
            .map(|name| {
                let (n, i) = readable(&self.nodes, name)?;
                let v = &self.nodes[n].fmu.md.variables[i];
                match v.var_type {
                    VarType::Real => Ok(Column::Real((n, real_slot(&mut self.nodes, n, i)?))),
                    VarType::Boolean => {
                        let vr = v.value_reference;
                        let node = &mut self.nodes[n];
                        let slot = match node.bool_vr.iter().position(|&r| r == vr) {
                            Some(s) => s,
                            None => {
                                node.bool_vr.push(vr);
                                node.bool_buf.push(0);
                                node.bool_vr.len() - 1
                            }
                        };
                        Ok(Column::Boolean((n, slot)))
                    }
                    t => Err(format!(
                        "{name} is a {}: only Reals and Booleans are recorded",
                        t.name()
                    )),
                }
            })
            .collect()
    }

    fn prepare(&mut self, params: &[(&str, f64)], log_events: bool) -> Result<(), String> {
        // Resolve every name before any call.
        let mut per_node: Vec<Vec<(usize, f64)>> = vec![Vec::new(); self.nodes.len()];
        for &(name, value) in params {
            let (comp, var) = split(name)?;
            let n = self
                .nodes
                .iter()
                .position(|n| n.name == comp)
                .ok_or_else(|| format!("{name}: no component {comp}"))?;
            let i = self.nodes[n]
                .fmu
                .md
                .index(var)
                .ok_or_else(|| format!("{name}: {comp} has no variable {var}"))?;
            if self.nodes[n].fmu.md.variables[i].causality != "parameter" {
                return Err(format!("{name} is not a parameter"));
            }
            per_node[n].push((i, value));
        }
        for (k, sets) in per_node.into_iter().enumerate() {
            if self.nodes[k].instance.is_none() {
                self.instantiate(k)?;
            } else if self.nodes[k].needs_reset {
                let node = &mut self.nodes[k];
                let st = node.inst().reset();
                node.needs_reset = false;
                if st > fmi::WARNING {
                    // A reset refused: start over with a new instance.
                    node.instance = None;
                    self.instantiate(k)?;
                }
            }
            let node = &mut self.nodes[k];
            // A reset may or may not restore the instantiation's categories.
            if log_events || node.logs_events {
                let categories: &[&str] = if log_events {
                    &EVENT_CATEGORIES
                } else {
                    &LOG_CATEGORIES
                };
                let st = node.inst().set_debug_logging(categories);
                check!(node, st, "fmi2SetDebugLogging", None);
                node.logs_events = log_events;
            }
            let st = node.inst().setup_experiment();
            check!(node, st, "fmi2SetupExperiment", None);
            let bound: Vec<(usize, f64)> = node
                .bindings
                .iter()
                .filter_map(|(name, b)| node.fmu.md.index(name).map(|i| (i, b.as_f64())))
                .collect();
            for (i, value) in bound.into_iter().chain(sets) {
                let v = &node.fmu.md.variables[i];
                let what = format!("{}.{} = {value}", node.name, v.name);
                let inst = node.instance.as_mut().expect("instance");
                let st = set_parameter(inst, v, value, &what)?;
                check!(
                    node,
                    st,
                    &format!("fmi2Set{} of {}", v.type_name(), v.name),
                    None
                );
                // What the FMU accepted but its modelDescription excludes
                // (an FMU that does not check its bounds; the FMI layer of ours does).
                if bounds(v).is_some_and(|(min, max)| {
                    min.is_some_and(|m| value < m) || max.is_some_and(|m| value > m)
                }) {
                    return Err(out_of_bounds(&node.name, v, value));
                }
            }
            let st = node.inst().enter_initialization_mode();
            check!(node, st, "fmi2EnterInitializationMode", None);
            let st = node.inst().exit_initialization_mode();
            check!(node, st, "fmi2ExitInitializationMode", None);
        }
        Ok(())
    }

    /// The degree of the gear's damper force in the stroke rate, from
    /// [`DAMPER_LAW`]: 1 (linear, or no such parameter) or 2 (orifice).
    fn damper_degree(&mut self) -> Result<f64, String> {
        let Some((n, vr, var)) = self.in_system(DAMPER_LAW)? else {
            return Ok(1.0);
        };
        let node = &mut self.nodes[n];
        let mut out = [0];
        let st = node.inst().get_integer(&[vr], &mut out);
        check!(node, st, &format!("fmi2GetInteger of {var}"), None);
        match out[0] {
            1 => Ok(1.0),
            2 => Ok(2.0),
            law => Err(format!(
                "{DAMPER_LAW} = {law}: the damper's dissipation knows the laws 1 (linear) and 2 (orifice)"
            )),
        }
    }

    fn parameter(&mut self, name: &str) -> Result<Option<f64>, String> {
        let Some((n, vr, var)) = self.in_system(name)? else {
            return Ok(None);
        };
        let node = &mut self.nodes[n];
        let mut out = [0.0];
        let st = node.inst().get_real(&[vr], &mut out);
        check!(node, st, &format!("fmi2GetReal of {var}"), None);
        Ok(Some(out[0]))
    }

    /// The node, value reference and variable name of `name` ("rig.x",
    /// "gear.x": in the roles), None where the system has no such variable.
    fn in_system(&self, name: &str) -> Result<Option<(usize, u32, String)>, String> {
        let name = in_roles(&self.roles, name);
        let (comp, var) = split(&name)?;
        let Some(n) = self.nodes.iter().position(|n| n.name == comp) else {
            return Ok(None);
        };
        Ok(self.nodes[n]
            .fmu
            .md
            .variable(var)
            .map(|v| (n, v.value_reference, var.to_string())))
    }

    #[inline]
    fn point(&self) -> Point {
        let r = |s: Slot| self.nodes[s.0].out_buf[s.1];
        let b = |s: Slot| self.nodes[s.0].bool_buf[s.1] != 0;
        Point {
            stroke: r(self.stroke),
            stroke_rate: r(self.stroke_rate),
            force: r(self.force),
            damping: r(self.damping),
            spring_force: r(self.spring_force),
            pin_force: self.pin_forces.iter().fold(0.0, |m, &s| r(s).max(m)),
            snap_through: b(self.snap_through),
            bottomed: b(self.bottomed),
            z: r(self.z),
            v: r(self.v),
            tyre_force: r(self.tyre_force),
            load_factor: r(self.load_factor),
            inertia_load_factor: r(self.inertia_load_factor),
            ground_load_factor: r(self.ground_load_factor),
        }
    }

    #[inline]
    fn value(&self, c: Column) -> f64 {
        match c {
            Column::Real(s) => self.nodes[s.0].out_buf[s.1],
            Column::Boolean(s) => f64::from(u8::from(self.nodes[s.0].bool_buf[s.1] != 0)),
        }
    }

    /// Reads node k's outputs (Real, then Boolean).
    /// Reads node k's outputs after its step: those that do not depend on its
    /// inputs from later nodes (all of them where it has none), its Booleans
    /// where it has none.
    fn read(&mut self, k: usize) -> Status {
        let node = &mut self.nodes[k];
        let inst = node.instance.as_mut().expect("instance");
        let mut st = node.step_read.read(inst, &mut node.out_buf);
        if st <= fmi::WARNING && node.back_src.is_empty() && !node.bool_vr.is_empty() {
            st = inst.get_boolean(&node.bool_vr, &mut node.bool_buf);
        }
        st
    }

    /// Splits each node's slots between the read after its step and the read
    /// after its inputs from later nodes (the outputs that depend on them, by
    /// the ModelStructure; locals too).
    fn plan_reads(&mut self) {
        for node in &mut self.nodes {
            let back: Vec<usize> = node
                .back_vr
                .iter()
                .filter_map(|&vr| {
                    node.fmu.md.variables.iter().position(|v| {
                        v.value_reference == vr
                            && v.var_type == VarType::Real
                            && v.causality == "input"
                    })
                })
                .collect();
            let (mut step, mut after) = (Reads::default(), Reads::default());
            for (slot, &i) in node.out_idx.iter().enumerate() {
                let depends = !back.is_empty()
                    && (node.fmu.md.variables[i].causality != "output"
                        || node.fmu.md.feeds_through(i, &back));
                let r = if depends { &mut after } else { &mut step };
                r.slots.push(slot);
                r.vr.push(node.out_vr[slot]);
                r.buf.push(0.0);
            }
            node.step_read = step;
            node.back_read = after;
        }
    }

    /// After a sweep: each node with inputs from later nodes gets them, and
    /// its outputs are read again.
    fn feed_back(&mut self, t: f64) -> Result<(), String> {
        for k in 0..self.nodes.len() {
            if self.nodes[k].back_src.is_empty() {
                continue;
            }
            for j in 0..self.nodes[k].back_src.len() {
                let (s, slot) = self.nodes[k].back_src[j];
                let v = self.nodes[s].out_buf[slot];
                self.nodes[k].back_buf[j] = v;
            }
            let node = &mut self.nodes[k];
            let inst = node.instance.as_mut().expect("instance");
            let mut st = inst.set_real(&node.back_vr, &node.back_buf);
            if st <= fmi::WARNING {
                st = node.back_read.read(inst, &mut node.out_buf);
            }
            if st <= fmi::WARNING && !node.bool_vr.is_empty() {
                st = inst.get_boolean(&node.bool_vr, &mut node.bool_buf);
            }
            check!(
                &mut self.nodes[k],
                st,
                "fmi2SetReal/fmi2GetReal/fmi2GetBoolean",
                Some(t)
            );
        }
        Ok(())
    }

    fn simulate(
        &mut self,
        params: &[(&str, f64)],
        opts: &Options,
        mut trace: Option<&mut Trace>,
        columns: &[Column],
        members: &[Column],
        recorded: &mut [Vec<f64>],
    ) -> Result<Landing, String> {
        let h = opts.step;
        if !(h > 0.0 && h.is_finite() && opts.stop_time.is_finite()) {
            return Err(format!("bad step {h} s or stop time {} s", opts.stop_time));
        }
        let steps = (opts.stop_time / h).round();
        if steps < 1.0 || (steps * h - opts.stop_time).abs() > 1e-9 * opts.stop_time {
            return Err(format!(
                "stop_time {} s is not a whole number of steps of {h} s",
                opts.stop_time
            ));
        }
        let steps = steps as usize;
        self.prepare(params, opts.log_events)?;
        self.plan_reads();
        let mass = self.parameter(MASS)?.ok_or("the figures need rig.mass")?;
        let g = self.parameter(GRAVITY)?.ok_or("the figures need rig.g")?;
        let lift_factor = self
            .parameter(LIFT_FACTOR)?
            .ok_or("the figures need rig.liftFactor")?;
        let wheel_mass = self.parameter(WHEEL_MASS)?.unwrap_or(0.0);
        let single_mass = wheel_mass == 0.0;
        let descent = g * (1.0 - lift_factor);
        let damper_degree = self.damper_degree()?;
        let range = Range::of(
            self.parameter(TRAVEL)?,
            self.parameter(CAPACITY)?,
            self.parameter(K_STOP)?,
            !single_mass,
        );
        let mut member_values = vec![0.0; members.len()];

        // t = 0
        for k in 0..self.nodes.len() {
            let mut vr = Vec::new();
            let mut values = Vec::new();
            for j in 0..self.nodes[k].in_src.len() {
                let (s, slot) = self.nodes[k].in_src[j];
                vr.push(self.nodes[k].in_vr[j]);
                values.push(self.nodes[s].out_buf[slot]);
            }
            let mut st = fmi::OK;
            if !vr.is_empty() {
                st = self.nodes[k]
                    .instance
                    .as_mut()
                    .expect("instance")
                    .set_real(&vr, &values);
            }
            if st <= fmi::WARNING {
                st = self.read(k);
            }
            check!(
                &mut self.nodes[k],
                st,
                "fmi2SetReal/fmi2GetReal/fmi2GetBoolean",
                Some(0.0)
            );
        }
        self.feed_back(0.0)?;
        let p0 = self.point();
        let mut acc = Accumulator::with_damper_degree(h, p0, damper_degree);
        self.observe(
            &p0,
            &mut acc,
            trace.as_deref_mut(),
            columns,
            members,
            &mut member_values,
            recorded,
        );
        // The point that leaves the range is recorded, then refused.
        range.check(&p0, 0.0)?;
        let mut taken = steps;
        for n in 0..steps {
            let t = n as f64 * h;
            for k in 0..self.nodes.len() {
                for j in 0..self.nodes[k].in_src.len() {
                    let (s, slot) = self.nodes[k].in_src[j];
                    let v = self.nodes[s].out_buf[slot];
                    self.nodes[k].in_buf[j] = v;
                }
                let mut st = {
                    let node = &mut self.nodes[k];
                    let inst = node.instance.as_mut().expect("instance");
                    let mut st = fmi::OK;
                    if !node.in_vr.is_empty() {
                        st = inst.set_real(&node.in_vr, &node.in_buf);
                    }
                    if st <= fmi::WARNING {
                        st = inst.do_step(t, h);
                    }
                    st
                };
                if st <= fmi::WARNING {
                    st = self.read(k);
                }
                check!(
                    &mut self.nodes[k],
                    st,
                    "fmi2SetReal/fmi2DoStep/fmi2GetReal/fmi2GetBoolean",
                    Some(t)
                );
            }
            self.feed_back(t + h)?;
            let p = self.point();
            acc.push(p);
            self.observe(
                &p,
                &mut acc,
                trace.as_deref_mut(),
                columns,
                members,
                &mut member_values,
                recorded,
            );
            range.check(&p, (n + 1) as f64 * h)?;
            let stop = match opts.stop {
                Stop::Never => false,
                Stop::LiftedOffForGood => {
                    single_mass
                        && p.force == 0.0
                        && p.damping == 0.0
                        && p.stroke < 0.0
                        && acc.lifted_off()
                        && !returns_before(
                            -p.stroke,
                            -p.stroke_rate,
                            descent,
                            opts.stop_time - (n + 1) as f64 * h,
                            h,
                        )
                }
                Stop::FirstRebound => acc.rebound_end().is_some(),
            };
            if stop {
                taken = n + 1;
                break;
            }
        }
        let figures = acc.figures_of_carriage(single_mass.then_some(descent), descent);
        let finite = [
            figures.max_stroke,
            figures.peak_force,
            figures.absorbed_energy,
            figures.damper_dissipation,
            figures.peak_spring_force,
            figures.peak_pin_force,
        ]
        .iter()
        .all(|x| x.is_finite());
        if !finite {
            return Err("an FMU output is not finite".into());
        }
        Ok(Landing {
            figures,
            mass,
            g,
            lift_factor,
            wheel_mass,
            steps: taken,
            initial_stroke_rate: p0.stroke_rate,
        })
    }

    /// One point's records: the trace, the recorded columns, the member loads.
    #[allow(clippy::too_many_arguments)]
    #[inline]
    fn observe(
        &self,
        p: &Point,
        acc: &mut Accumulator,
        trace: Option<&mut Trace>,
        columns: &[Column],
        members: &[Column],
        member_values: &mut [f64],
        recorded: &mut [Vec<f64>],
    ) {
        if let Some(t) = trace {
            t.push(p);
        }
        for (c, out) in columns.iter().zip(recorded.iter_mut()) {
            out.push(self.value(*c));
        }
        if !members.is_empty() {
            for (c, x) in members.iter().zip(member_values.iter_mut()) {
                *x = self.value(*c);
            }
            acc.members(member_values);
        }
    }
}

/// A variable's declared min and max (None where unparsable, as unbounded).
fn bounds(v: &Variable) -> Option<(Option<f64>, Option<f64>)> {
    Some((v.min_value().ok()?, v.max_value().ok()?))
}

fn out_of_bounds(component: &str, v: &Variable, value: f64) -> String {
    let unit = v.unit.as_deref().map_or(String::new(), |u| format!(" {u}"));
    let (relation, bound) = match bounds(v).unwrap_or_default() {
        (Some(m), _) if value < m => ("below its declared min", m),
        (_, Some(m)) => ("above its declared max", m),
        _ => ("outside its declared bounds", f64::NAN),
    };
    format!(
        "{component}.{} = {value}{unit} is {relation} {bound}{unit} (modelDescription)",
        v.name
    )
}

/// The physical range of a landing's state (see [`STOP_REACH_CAPACITIES`]).
struct Range {
    travel: f64,
    capacity: f64,
    reach: f64,
    strut: bool,
}

impl Range {
    fn of(travel: Option<f64>, capacity: Option<f64>, k_stop: Option<f64>, strut: bool) -> Range {
        let (travel, capacity, reach) = match (travel, capacity, k_stop) {
            (Some(x), Some(c), Some(k)) if k > 0.0 => (x, c, STOP_REACH_CAPACITIES * c / k),
            _ => (f64::INFINITY, f64::NAN, f64::INFINITY),
        };
        Range {
            travel,
            capacity,
            reach,
            strut,
        }
    }

    /// Err with the reason where the point at time `t` is out of the range.
    #[inline]
    fn check(&self, p: &Point, t: f64) -> Result<(), String> {
        let finite = p.stroke.is_finite()
            && p.stroke_rate.is_finite()
            && p.force.is_finite()
            && p.damping.is_finite();
        let inside =
            p.stroke <= self.travel + self.reach && !(self.strut && p.stroke < -self.reach);
        if finite && inside {
            Ok(())
        } else {
            Err(self.reason(p, t))
        }
    }

    #[cold]
    #[inline(never)]
    fn reason(&self, p: &Point, t: f64) -> String {
        let t = (t * 1e9).round() / 1e9;
        let tail = "the landing left the physical range (a communication step too coarse for \
                    the stop, see the step rule, is the usual cause)";
        let values = [
            (STROKE, p.stroke),
            (STROKE_RATE, p.stroke_rate),
            (FORCE, p.force),
            (DAMPING, p.damping),
        ];
        if let Some((name, v)) = values.iter().find(|(_, v)| !v.is_finite()) {
            return format!("t = {t} s: {name} = {v} is not finite: {tail}");
        }
        let reach = format!(
            "the stop's reach {:.6} m, where its force reaches {STOP_REACH_CAPACITIES} times the \
             capacity {:.1} N",
            self.reach, self.capacity
        );
        if p.stroke > self.travel {
            format!(
                "t = {t} s: {STROKE} = {} m is past the gear's travel {:.6} m plus {reach}: {tail}",
                p.stroke, self.travel
            )
        } else {
            format!(
                "t = {t} s: {STROKE} = {} m is below the strut's top-out (stroke 0) by more than \
                 {reach}: {tail}",
                p.stroke
            )
        }
    }
}

/// Whether a free mass at height `z` > 0 rising at `v` (up positive) under the
/// downward acceleration `a` comes back to the ground within `remaining`
/// seconds, with a margin of a few steps `h` for rounding.
pub fn returns_before(z: f64, v: f64, a: f64, remaining: f64, h: f64) -> bool {
    let back = if a > 0.0 {
        (v + (v * v + 2.0 * a * z).sqrt()) / a
    } else if a == 0.0 && v < 0.0 {
        z / -v
    } else if v >= 0.0 {
        f64::INFINITY
    } else {
        // Falling with an upward net force: no simple bound, keep going.
        0.0
    };
    back.is_nan() || back <= remaining * (1.0 + 1e-9) + 4.0 * h
}

#[cfg(test)]
mod tests {
    use super::{returns_before, Point, Range, STOP_REACH_CAPACITIES};

    fn at(stroke: f64) -> Point {
        Point {
            stroke,
            stroke_rate: 0.0,
            force: 0.0,
            damping: 0.0,
            ..Point::default()
        }
    }

    /// The nominal gear: travel 0.554 m, capacity 3581 N, k_stop 1e7 N/m:
    /// the stop reaches 100 capacities 35.8 mm past the travel.
    #[test]
    fn physical_range_of_the_stroke() {
        let (travel, capacity, k_stop) = (0.554, 3581.0, 1e7);
        let reach = STOP_REACH_CAPACITIES * capacity / k_stop;
        assert!((reach - 0.03581).abs() < 1e-12);
        let single = Range::of(Some(travel), Some(capacity), Some(k_stop), false);
        assert!(single.check(&at(travel + 0.99 * reach), 0.1).is_ok());
        let e = single.check(&at(travel + 1.01 * reach), 0.1).unwrap_err();
        assert!(e.starts_with("t = 0.1 s: rig.stroke = 0.5901"), "{e}");
        assert!(
            e.contains("past the gear's travel 0.554000 m plus the stop's reach 0.035810 m"),
            "{e}"
        );
        // in the air, the single mass is anywhere above the ground
        assert!(single.check(&at(-10.0), 0.0).is_ok());
        let strut = Range::of(Some(travel), Some(capacity), Some(k_stop), true);
        assert!(strut.check(&at(-0.99 * reach), 0.0).is_ok());
        let e = strut.check(&at(-1.01 * reach), 0.0).unwrap_err();
        assert!(e.contains("below the strut's top-out"), "{e}");
        let mut p = at(0.01);
        p.force = f64::INFINITY;
        let e = single.check(&p, 0.2).unwrap_err();
        assert!(
            e.starts_with("t = 0.2 s: gear.force = inf is not finite"),
            "{e}"
        );
        // without the gear's travel: finite values only
        let open = Range::of(None, None, None, false);
        assert!(open.check(&at(1e9), 0.0).is_ok());
        p.force = f64::NAN;
        assert!(open.check(&p, 0.0).is_err());
    }

    #[test]
    fn flight_time() {
        // 2 m/s up under 9.81: back after 0.4077 s
        assert!(returns_before(0.0, 2.0, 9.81, 0.5, 1e-5));
        assert!(!returns_before(0.0, 2.0, 9.81, 0.3, 1e-5));
        // a lift of 1: no gravity, rising: never
        assert!(!returns_before(0.01, 0.1, 0.0, 10.0, 1e-5));
        assert!(returns_before(0.01, -0.1, 0.0, 0.2, 1e-5));
    }
}
