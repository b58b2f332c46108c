//! The benchmark's sequences replayed in this process, where the packaged shared object
//! cannot be looked into: load-law evaluations, heap allocations, and agreement with the
//! model core, bit for bit or to a tolerance.

use crate::cases::{Checksum, Sequence, StepBench, H};
use crate::in_process::InProcessFmu;
use gear_load::export as fmi;
use gear_load::types::*;
use gear_load::vars::{Var, Variable, VARIABLES};
use landing_gear_model::{
    DamperLaw, ForceLaw, Gear, State, StrokeGear, StrokeOutputs, StrokeParams,
};
use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::atomic::{AtomicU64, Ordering::Relaxed};

// ---------------------------------------------------------------------------
// Heap allocations of this process.

struct Counting;

static ALLOCATIONS: AtomicU64 = AtomicU64::new(0);

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        ALLOCATIONS.fetch_add(1, Relaxed);
        unsafe { System.alloc(layout) }
    }
    unsafe fn alloc_zeroed(&self, layout: Layout) -> *mut u8 {
        ALLOCATIONS.fetch_add(1, Relaxed);
        unsafe { System.alloc_zeroed(layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        ALLOCATIONS.fetch_add(1, Relaxed);
        unsafe { System.realloc(ptr, layout, new_size) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

// ---------------------------------------------------------------------------
// The load-driven gear: the rlib's exported functions and the model core.

fn var_named(name: &str) -> Result<Var, String> {
    VARIABLES
        .iter()
        .find(|v| v.name == name)
        .map(|v| v.var)
        .ok_or_else(|| format!("gear_load has no variable {name}"))
}

/// The in-process instance with what one benchmark step sets and reads.
struct InProcess {
    fmu: InProcessFmu,
    input: u32,
    outputs: Vec<u32>,
    t: f64,
}

impl InProcess {
    fn new(bench: &StepBench) -> Result<InProcess, String> {
        Ok(InProcess {
            fmu: InProcessFmu::new("replay")?,
            input: var_named(bench.input)?.info().vr,
            outputs: bench
                .outputs
                .iter()
                .map(|name| Ok(var_named(name)?.info().vr))
                .collect::<Result<_, String>>()?,
            t: 0.0,
        })
    }

    fn real(&self, name: &str) -> Result<f64, String> {
        let (status, value) = self.fmu.real(var_named(name)?);
        if status != fmi2OK {
            return Err(format!("in-process fmi2GetReal({name}) returned {status}"));
        }
        Ok(value)
    }

    fn step(&mut self, input: f64, y: &mut [f64]) -> fmi2Status {
        let c = self.fmu.c;
        let status = unsafe {
            fmi::fmi2SetReal(c, &self.input, 1, &input)
                .max(fmi::fmi2DoStep(c, self.t, H, fmi2True))
                .max(fmi::fmi2GetReal(
                    c,
                    self.outputs.as_ptr(),
                    y.len(),
                    y.as_mut_ptr(),
                ))
        };
        self.t += H;
        status
    }
}

/// Reads one output from what the model core computes.
type Reader<T> = Box<dyn Fn(&T) -> f64>;

/// How to read each output of the step from the model core's state: the FMU's output map
/// on the outputs of that state (those the state holds: not the load, capacity, ratio).
fn state_readers(names: &[&str]) -> Result<Vec<Reader<State>>, String> {
    use gear_load::model::{outputs, Outputs};
    names
        .iter()
        .map(|&name| -> Result<Reader<State>, String> {
            let var = VARIABLES.iter().find(|v| v.name == name).map(|v| v.var);
            match var {
                Some(Var::VerticalLoad | Var::Capacity | Var::LoadRatio) | None => {
                    Err(format!("the model core's state has no output {name}"))
                }
                Some(var) => Ok(Box::new(move |s: &State| {
                    let o = Outputs::from_state(s, f64::NAN, f64::NAN, false);
                    outputs::get(&o, var).unwrap_or(f64::NAN)
                })),
            }
        })
        .collect()
}

pub struct LoadReplay {
    pub mean_evaluations: f64,
    pub max_evaluations: u32,
    /// Steps that took 1, 2, 3, ... evaluations.
    pub histogram: Vec<usize>,
    pub allocations: u64,
    pub max_allocations_in_a_step: u64,
    pub checksum: Checksum,
    /// Largest |fast - cold| / max(|cold|, scale of the output) over all steps and outputs.
    pub deviation: f64,
}

/// The identical step sequence in process: counters, allocations, agreement with the model
/// core (warm chain: identical bits and evaluations; cold: within `deviation`).
pub fn replay_load(bench: &StepBench, sequence: Sequence, n: usize) -> Result<LoadReplay, String> {
    let mut fmu = InProcess::new(bench)?;
    let params = fmu.fmu.instance().model.p;
    let gear = Gear::new(params).map_err(|e| e.to_string())?;
    let weight = fmu.real("mass")? * fmu.real("g")?;
    if fmu.real("capacity")? != gear.capacity() {
        return Err("the model core's gear is not the FMU's".into());
    }
    let inputs = sequence.inputs(&|name| fmu.real(name), n)?;
    let readers = state_readers(bench.outputs)?;
    let outputs_of = |s: &State| readers.iter().map(|read| read(s)).collect::<Vec<f64>>();
    // The scale of each output over the stable branch, so values near zero (deflection and
    // spring force unloaded, stiffness at the peak) are compared on their range.
    let scale: Vec<f64> = {
        let (u, p) = (
            outputs_of(&gear.unloaded()),
            outputs_of(&gear.at_capacity()),
        );
        u.iter()
            .zip(&p)
            .map(|(u, p)| u.abs().max(p.abs()))
            .collect()
    };
    let mut warm = Some(gear.solve(weight, None).map_err(|e| e.to_string())?.warm);
    let mut replay = LoadReplay {
        mean_evaluations: 0.0,
        max_evaluations: 0,
        histogram: Vec::new(),
        allocations: 0,
        max_allocations_in_a_step: 0,
        checksum: Checksum::new(),
        deviation: 0.0,
    };
    let mut core_sum = Checksum::new();
    let mut total_evaluations = 0u64;
    let mut y = vec![0.0; bench.outputs.len()];
    for &load in &inputs {
        let before = ALLOCATIONS.load(Relaxed);
        let status = fmu.step(load, &mut y);
        let allocations = ALLOCATIONS.load(Relaxed) - before;
        if status > fmi2Warning {
            return Err(format!(
                "{sequence:?}: an in-process step returned {status}"
            ));
        }
        replay.allocations += allocations;
        replay.max_allocations_in_a_step = replay.max_allocations_in_a_step.max(allocations);
        let evaluations = fmu.fmu.instance().model.last_evaluations;
        total_evaluations += u64::from(evaluations);
        replay.max_evaluations = replay.max_evaluations.max(evaluations);
        let k = evaluations as usize;
        if replay.histogram.len() < k {
            replay.histogram.resize(k, 0);
        }
        if k > 0 {
            replay.histogram[k - 1] += 1;
        }
        replay.checksum.add(&y);

        // The model core, warm-started as the FMU does it, on the load the FMU computes.
        let w = weight + load;
        let warm_solution = gear.solve_from(w, warm).map_err(|e| e.to_string())?;
        warm = Some(warm_solution.warm);
        core_sum.add(&outputs_of(&warm_solution.state));
        if warm_solution.evaluations != evaluations {
            return Err(format!(
                "{sequence:?}: the model core used {} evaluations where the FMU used {evaluations}",
                warm_solution.evaluations
            ));
        }
        let cold = outputs_of(&gear.solve(w, None).map_err(|e| e.to_string())?.state);
        for i in 0..y.len() {
            let d = (y[i] - cold[i]).abs() / cold[i].abs().max(scale[i]);
            replay.deviation = replay.deviation.max(d);
        }
    }
    if core_sum != replay.checksum {
        return Err(format!(
            "{sequence:?}: the model core's warm chain and the in-process FMU disagree"
        ));
    }
    replay.mean_evaluations = total_evaluations as f64 / n as f64;
    Ok(replay)
}

// ---------------------------------------------------------------------------
// The stroke-driven gear: the model core's closed form.

/// The parameters of the stroke-driven gear as the FMU reports them.
pub fn stroke_params(
    real: &dyn Fn(&str) -> Result<f64, String>,
    force_law: i32,
    damper_law: i32,
) -> Result<StrokeParams, String> {
    Ok(StrokeParams {
        a: real("a")?,
        b: real("b")?,
        l0: real("L0")?,
        k_s: real("k_s")?,
        c_d: real("c_d")?,
        k_stop: real("k_stop")?,
        law: ForceLaw::from_code(force_law)
            .ok_or_else(|| format!("the FMU reports forceLaw = {force_law}"))?,
        damper_law: DamperLaw::from_code(damper_law)
            .ok_or_else(|| format!("the FMU reports damperLaw = {damper_law}"))?,
        c_q: real("c_q")?,
        rebound_factor: real("reboundFactor")?,
    })
}

/// How to read each output of the step from the model core's outputs. (Not the stroke
/// gear's output map: its rlib beside the load gear's would define the fmi2 symbols twice.)
fn stroke_readers(names: &[&str]) -> Result<Vec<Reader<StrokeOutputs>>, String> {
    names
        .iter()
        .map(|&name| -> Result<Reader<StrokeOutputs>, String> {
            let read: fn(&StrokeOutputs) -> f64 = match name {
                "force" => |o| o.force,
                "stiffness" => |o| o.stiffness,
                "damping" => |o| o.damping,
                "alpha" => |o| o.alpha,
                "beta" => |o| o.beta,
                "theta3" => |o| o.theta3,
                "theta4" => |o| o.theta4,
                "height" => |o| o.height,
                "springLength" => |o| o.spring_length,
                "springForce" => |o| o.spring_force,
                "damperForce" => |o| o.damper_force,
                _ => return Err(format!("the stroke model core has no output {name}")),
            };
            Ok(Box::new(read))
        })
        .collect()
}

pub struct StrokeReplay {
    pub checksum: Checksum,
    /// Largest |FMU - core| / max(|core|, the output's largest magnitude over the sequence).
    pub deviation: f64,
    /// Steps off the ground, on the linkage before the peak, past the peak, beyond the travel.
    pub regimes: [usize; 4],
    /// The gear's travel, m (the model core's, equal to the FMU's `travel`).
    pub travel: f64,
}

/// The model core at the strokes `inputs` and the FMU's `stroke_rate` (the benchmark leaves
/// `strokeRate` at its start value), compared with the outputs `fmu_outputs` of the packaged
/// FMU's steps (`bench.outputs` after each step, one row a step).
pub fn replay_stroke(
    bench: &StepBench,
    params: StrokeParams,
    fmu_travel: f64,
    stroke_rate: f64,
    inputs: &[f64],
    fmu_outputs: &[Vec<f64>],
) -> Result<StrokeReplay, String> {
    let gear = StrokeGear::new(params).map_err(|e| e.to_string())?;
    if gear.travel() != fmu_travel {
        return Err(format!(
            "the model core's gear (travel {} m) is not the FMU's (travel {fmu_travel} m)",
            gear.travel()
        ));
    }
    let readers = stroke_readers(bench.outputs)?;
    let core: Vec<(StrokeOutputs, Vec<f64>)> = inputs
        .iter()
        .map(|&x| {
            let o = gear.evaluate(x, stroke_rate);
            (o, readers.iter().map(|read| read(&o)).collect())
        })
        .collect();
    let mut scale = vec![0.0f64; bench.outputs.len()];
    for (_, values) in &core {
        for (s, v) in scale.iter_mut().zip(values) {
            *s = s.max(v.abs());
        }
    }
    let mut replay = StrokeReplay {
        checksum: Checksum::new(),
        deviation: 0.0,
        regimes: [0; 4],
        travel: gear.travel(),
    };
    for ((o, values), y) in core.iter().zip(fmu_outputs) {
        replay.checksum.add(values);
        for i in 0..values.len() {
            let difference = (y[i] - values[i]).abs();
            // An output that is zero all along (damping with c_d = 0) has no scale: equal is
            // 0, anything else infinitely far; a NaN from the FMU must not vanish in max().
            let d = match difference {
                0.0 => 0.0,
                _ if difference.is_nan() => f64::INFINITY,
                _ => difference / values[i].abs().max(scale[i]),
            };
            replay.deviation = replay.deviation.max(d);
        }
        let regime = match (o.contact, o.snap_through, o.bottomed) {
            (false, _, _) => 0,
            (true, _, true) => 3,
            (true, true, false) => 2,
            (true, false, false) => 1,
        };
        replay.regimes[regime] += 1;
    }
    Ok(replay)
}
