//! The fixed-step master over an SSP system: every component instantiated
//! once, reset between landings, and stepped Gauss-Seidel with a zero-order
//! hold, in the sequence of scripts/drop_test_report/cosim.py:
//!
//! - t = 0, after initialization: in execution order, each component gets the
//!   connected inputs whose source has been read already, then its outputs are
//!   read;
//! - each step [t_n, t_n + h], in execution order: the component's connected
//!   inputs from the latest outputs of their sources (those stepped earlier in
//!   this step give their new values, the others hold theirs from t_n),
//!   fmi2DoStep(t_n, h), its outputs read.
//!
//! The execution order puts first the components none of whose connected
//! outputs depend directly on their connected inputs (the rig, whose stroke
//! and rate are its states), in the SSD's order otherwise.

use crate::fmi::{self, Instance, Library, Status};
use crate::metrics::{Accumulator, Figures, Point};
use crate::ssp::{self, Bound};
use fmi_importer::md::{ModelDescription, VarType, Variable};
use std::path::Path;
use std::sync::Arc;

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

const LOG_CATEGORIES: [&str; 3] = ["logStatusWarning", "logStatusError", "logStatusFatal"];

struct Node {
    name: String,
    md: ModelDescription,
    lib: Arc<Library>,
    resource_uri: String,
    instance: Option<Instance>,
    needs_reset: bool,
    bindings: Vec<(String, Bound)>,
    in_vr: Vec<u32>,
    in_src: Vec<(usize, usize)>,
    in_buf: Vec<f64>,
    out_vr: Vec<u32>,
    out_buf: Vec<f64>,
    bool_vr: Vec<u32>,
    bool_buf: Vec<i32>,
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

#[derive(Clone, Copy, Debug)]
pub struct Options {
    pub stop_time: f64,
    pub step: f64,
    /// Stop once the mass has left the ground for good (changes no figure).
    pub early_stop: bool,
    /// Keep every communication point (for tests and plots).
    pub record: bool,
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
}

impl Landing {
    /// The peak gear force over the carriage's weight, `peakForce / (m1 g)`.
    pub fn peak_load_factor(&self) -> f64 {
        self.figures.peak_force / (self.mass * self.g)
    }

    /// The limit inertia load factor with the lift applied mechanically, as DropTestRig's
    /// `inertiaLoadFactor`: `peakLoadFactor + L` on the single-mass rig; with a wheel the
    /// lift device carries L (m1 + m2) g on the carriage, so `(F_s + L (m1 + m2) g)/(m1 g)`.
    pub fn inertia_load_factor(&self) -> f64 {
        if self.wheel_mass == 0.0 {
            self.peak_load_factor() + self.lift_factor
        } else {
            let weight = self.mass * self.g;
            (self.figures.peak_force + self.lift_factor * (self.mass + self.wheel_mass) * self.g)
                / weight
        }
    }
}

type Slot = (usize, usize);

pub struct System {
    nodes: Vec<Node>,
    stroke: Slot,
    stroke_rate: Slot,
    force: Slot,
    damping: Slot,
    spring_force: Slot,
    pin_forces: [Slot; 4],
    snap_through: Slot,
    bottomed: Slot,
}

fn resource_uri(dir: &Path) -> String {
    fmi::file_uri(&dir.join("resources"))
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
        let texts: Vec<String> = i
            .take_messages()
            .into_iter()
            .filter(|r| r.0 >= fmi::WARNING)
            .map(|r| r.2)
            .collect();
        if !texts.is_empty() {
            m.push_str(": ");
            m.push_str(&texts.join("; "));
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
        let mut nodes = Vec::new();
        for (c, u) in structure.components.iter().zip(unpacked) {
            let lib = Arc::new(Library::open(&fmi::binary(&u.dir, &u.md.model_identifier))?);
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
                resource_uri: resource_uri(&u.dir),
                md: u.md,
                lib,
                instance: None,
                needs_reset: false,
                bindings: c.parameters.clone(),
                in_vr: Vec::new(),
                in_src: Vec::new(),
                in_buf: Vec::new(),
                out_vr: Vec::new(),
                out_buf: Vec::new(),
                bool_vr: Vec::new(),
                bool_buf: Vec::new(),
            });
        }
        let find = |nodes: &[Node],
                    comp: &str,
                    var: &str,
                    causality: &str|
         -> Result<(usize, usize), String> {
            let n = nodes
                .iter()
                .position(|n| n.name == comp)
                .ok_or_else(|| format!("no component {comp} in the SSP"))?;
            let i = nodes[n]
                .md
                .index(var)
                .ok_or_else(|| format!("{comp} has no variable {var}"))?;
            let v = &nodes[n].md.variables[i];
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
            if outs.iter().any(|&o| node.md.feeds_through(o, &ins)) {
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
        fn real_slot(nodes: &mut [Node], n: usize, i: usize) -> Result<usize, String> {
            let v = &nodes[n].md.variables[i];
            if v.var_type != VarType::Real {
                return Err(format!(
                    "{}.{} is a {}, not a Real",
                    nodes[n].name,
                    v.name,
                    v.type_name()
                ));
            }
            let vr = v.value_reference;
            let node = &mut nodes[n];
            Ok(match node.out_vr.iter().position(|&r| r == vr) {
                Some(s) => s,
                None => {
                    node.out_vr.push(vr);
                    node.out_buf.push(0.0);
                    node.out_vr.len() - 1
                }
            })
        }
        for c in &structure.connections {
            let (sn, si) = find(&nodes, &c.from.0, &c.from.1, "output")?;
            let (tn, ti) = find(&nodes, &c.to.0, &c.to.1, "input")?;
            let slot = real_slot(&mut nodes, sn, si)?;
            let tv = &nodes[tn].md.variables[ti];
            if tv.var_type != VarType::Real {
                return Err(format!(
                    "{}.{}: only Real connections are supported",
                    c.to.0, c.to.1
                ));
            }
            let vr = tv.value_reference;
            nodes[tn].in_vr.push(vr);
            nodes[tn].in_src.push((sn, slot));
            nodes[tn].in_buf.push(0.0);
        }
        let mut real = |name: &str| -> Result<Slot, String> {
            let (comp, var) = split(name)?;
            let (n, i) = find(&nodes, comp, var, "output")
                .map_err(|e| format!("the landing's figures need {name}: {e}"))?;
            Ok((n, real_slot(&mut nodes, n, i)?))
        };
        let stroke = real(STROKE)?;
        let stroke_rate = real(STROKE_RATE)?;
        let force = real(FORCE)?;
        let damping = real(DAMPING)?;
        let spring_force = real(SPRING_FORCE)?;
        let pin_forces = [
            real(PIN_FORCES[0])?,
            real(PIN_FORCES[1])?,
            real(PIN_FORCES[2])?,
            real(PIN_FORCES[3])?,
        ];
        let mut boolean = |name: &str| -> Result<Slot, String> {
            let (comp, var) = split(name)?;
            let (n, i) = find(&nodes, comp, var, "output")
                .map_err(|e| format!("the landing's figures need {name}: {e}"))?;
            let v = &nodes[n].md.variables[i];
            if v.var_type != VarType::Boolean {
                return Err(format!("{name} is not a Boolean"));
            }
            let vr = v.value_reference;
            nodes[n].bool_vr.push(vr);
            nodes[n].bool_buf.push(0);
            Ok((n, nodes[n].bool_vr.len() - 1))
        };
        let snap_through = boolean(SNAP_THROUGH)?;
        let bottomed = boolean(BOTTOMED)?;
        let mut system = System {
            nodes,
            stroke,
            stroke_rate,
            force,
            damping,
            spring_force,
            pin_forces,
            snap_through,
            bottomed,
        };
        for k in 0..system.nodes.len() {
            system.instantiate(k)?;
        }
        Ok(system)
    }

    fn instantiate(&mut self, k: usize) -> Result<(), String> {
        let node = &mut self.nodes[k];
        let mut i = Instance::new(
            node.lib.clone(),
            &node.name,
            &node.md.guid,
            &node.resource_uri,
        )?;
        let st = i.set_debug_logging(&LOG_CATEGORIES);
        node.instance = Some(i);
        node.needs_reset = false;
        check!(node, st, "fmi2SetDebugLogging", None);
        Ok(())
    }

    /// Every variable of every component.
    pub fn variables(&self) -> Vec<VariableInfo> {
        let mut out = Vec::new();
        for n in &self.nodes {
            for v in &n.md.variables {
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

    /// (component, model name, GUID) in execution order.
    pub fn components(&self) -> Vec<(String, String, String)> {
        self.nodes
            .iter()
            .map(|n| (n.name.clone(), n.md.model_name.clone(), n.md.guid.clone()))
            .collect()
    }

    /// One landing from t = 0 to opts.stop_time with the parameters set over
    /// the SSP's bindings.
    pub fn run(&mut self, params: &[(&str, f64)], opts: &Options) -> Outcome {
        let mut trace = opts.record.then(Trace::default);
        let result = self.simulate(params, opts, trace.as_mut());
        let mut warnings = Vec::new();
        for node in &mut self.nodes {
            if let Some(i) = node.instance.as_mut() {
                if result.is_ok() {
                    let _ = i.terminate();
                }
                for (_, _, m) in i.take_messages() {
                    warnings.push(format!("{}: {m}", node.name));
                }
                node.needs_reset = true;
            }
        }
        Outcome {
            result,
            warnings: warnings.join("; "),
            trace,
        }
    }

    fn prepare(&mut self, params: &[(&str, f64)]) -> Result<(), String> {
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
                .md
                .index(var)
                .ok_or_else(|| format!("{name}: {comp} has no variable {var}"))?;
            if self.nodes[n].md.variables[i].causality != "parameter" {
                return Err(format!("{name} is not a parameter"));
            }
            per_node[n].push((i, value));
        }
        for (k, sets) in per_node.into_iter().enumerate() {
            if self.nodes[k].instance.is_none() {
                self.instantiate(k)?;
            } else if self.nodes[k].needs_reset {
                let node = &mut self.nodes[k];
                let st = node.instance.as_mut().expect("instance").reset();
                node.needs_reset = false;
                if st > fmi::WARNING {
                    // A reset refused: start over with a new instance.
                    node.instance = None;
                    self.instantiate(k)?;
                }
            }
            let node = &mut self.nodes[k];
            let st = node.instance.as_mut().expect("instance").setup_experiment();
            check!(node, st, "fmi2SetupExperiment", None);
            let bound: Vec<(usize, f64)> = node
                .bindings
                .iter()
                .filter_map(|(name, b)| node.md.index(name).map(|i| (i, b.as_f64())))
                .collect();
            for (i, value) in bound.into_iter().chain(sets) {
                let v = &node.md.variables[i];
                let vr = [v.value_reference];
                let what = format!("{}.{} = {value}", node.name, v.name);
                let inst = node.instance.as_mut().expect("instance");
                let st = match v.var_type {
                    VarType::Real => inst.set_real(&vr, &[value]),
                    VarType::Integer => {
                        if value.fract() != 0.0 || value.abs() > i32::MAX as f64 {
                            return Err(format!("{what}: not an integer"));
                        }
                        inst.set_integer(&vr, &[value as i32])
                    }
                    VarType::Boolean => {
                        if value != 0.0 && value != 1.0 {
                            return Err(format!("{what}: a Boolean is 0 or 1"));
                        }
                        inst.set_boolean(&vr, &[value as i32])
                    }
                    VarType::String => {
                        return Err(format!("{what}: String parameters are not supported"))
                    }
                };
                check!(
                    node,
                    st,
                    &format!("fmi2Set{} of {}", v.type_name(), v.name),
                    None
                );
                // What the FMU accepted but its modelDescription excludes
                // (a bound it does not check, e.g. of an unused parameter).
                if bounds(v).is_some_and(|(min, max)| {
                    min.is_some_and(|m| value < m) || max.is_some_and(|m| value > m)
                }) {
                    return Err(out_of_bounds(&node.name, v, value));
                }
            }
            let st = node
                .instance
                .as_mut()
                .expect("instance")
                .enter_initialization_mode();
            check!(node, st, "fmi2EnterInitializationMode", None);
            let st = node
                .instance
                .as_mut()
                .expect("instance")
                .exit_initialization_mode();
            check!(node, st, "fmi2ExitInitializationMode", None);
        }
        Ok(())
    }

    /// The degree of the gear's damper force in the stroke rate, from
    /// [`DAMPER_LAW`]: 1 (linear, or no such parameter) or 2 (orifice).
    fn damper_degree(&mut self) -> Result<f64, String> {
        let (comp, var) = split(DAMPER_LAW)?;
        let Some(n) = self.nodes.iter().position(|n| n.name == comp) else {
            return Ok(1.0);
        };
        let node = &mut self.nodes[n];
        let Some(v) = node.md.variable(var) else {
            return Ok(1.0);
        };
        let vr = [v.value_reference];
        let mut out = [0];
        let st = node
            .instance
            .as_mut()
            .expect("instance")
            .get_integer(&vr, &mut out);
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
        let (comp, var) = split(name)?;
        let Some(n) = self.nodes.iter().position(|n| n.name == comp) else {
            return Ok(None);
        };
        let node = &mut self.nodes[n];
        let Some(v) = node.md.variable(var) else {
            return Ok(None);
        };
        let vr = [v.value_reference];
        let mut out = [0.0];
        let st = node
            .instance
            .as_mut()
            .expect("instance")
            .get_real(&vr, &mut out);
        check!(node, st, &format!("fmi2GetReal of {var}"), None);
        Ok(Some(out[0]))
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
        }
    }

    fn simulate(
        &mut self,
        params: &[(&str, f64)],
        opts: &Options,
        mut trace: Option<&mut Trace>,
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
        self.prepare(params)?;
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

        // t = 0
        for k in 0..self.nodes.len() {
            let mut vr = Vec::new();
            let mut values = Vec::new();
            for j in 0..self.nodes[k].in_src.len() {
                let (s, slot) = self.nodes[k].in_src[j];
                if s < k {
                    vr.push(self.nodes[k].in_vr[j]);
                    values.push(self.nodes[s].out_buf[slot]);
                }
            }
            let node = &mut self.nodes[k];
            let inst = node.instance.as_mut().expect("instance");
            let mut st = fmi::OK;
            if !vr.is_empty() {
                st = inst.set_real(&vr, &values);
            }
            if st <= fmi::WARNING {
                st = inst.get_real(&node.out_vr, &mut node.out_buf);
                if st <= fmi::WARNING && !node.bool_vr.is_empty() {
                    st = inst.get_boolean(&node.bool_vr, &mut node.bool_buf);
                }
            }
            check!(
                node,
                st,
                "fmi2SetReal/fmi2GetReal/fmi2GetBoolean",
                Some(0.0)
            );
        }
        let p0 = self.point();
        range.check(&p0, 0.0)?;
        let mut acc = Accumulator::with_damper_degree(h, p0, damper_degree);
        if let Some(t) = trace.as_deref_mut() {
            t.push(&p0);
        }
        let mut taken = steps;
        for n in 0..steps {
            let t = n as f64 * h;
            for k in 0..self.nodes.len() {
                for j in 0..self.nodes[k].in_src.len() {
                    let (s, slot) = self.nodes[k].in_src[j];
                    let v = self.nodes[s].out_buf[slot];
                    self.nodes[k].in_buf[j] = v;
                }
                let node = &mut self.nodes[k];
                let inst = node.instance.as_mut().expect("instance");
                let mut st = fmi::OK;
                if !node.in_vr.is_empty() {
                    st = inst.set_real(&node.in_vr, &node.in_buf);
                }
                if st <= fmi::WARNING {
                    st = inst.do_step(t, h);
                    if st <= fmi::WARNING {
                        st = inst.get_real(&node.out_vr, &mut node.out_buf);
                        if st <= fmi::WARNING && !node.bool_vr.is_empty() {
                            st = inst.get_boolean(&node.bool_vr, &mut node.bool_buf);
                        }
                    }
                }
                check!(
                    node,
                    st,
                    "fmi2SetReal/fmi2DoStep/fmi2GetReal/fmi2GetBoolean",
                    Some(t)
                );
            }
            let p = self.point();
            if let Some(tr) = trace.as_deref_mut() {
                tr.push(&p);
            }
            range.check(&p, (n + 1) as f64 * h)?;
            acc.push(p);
            if opts.early_stop
                && single_mass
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
            {
                taken = n + 1;
                break;
            }
        }
        let figures = acc.figures(single_mass.then_some(descent));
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
        })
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
            spring_force: 0.0,
            pin_force: 0.0,
            snap_through: false,
            bottomed: false,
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
