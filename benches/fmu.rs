//! The speed of one co-simulation step of the packaged FMU (issue 5), as a master sees it.
//!
//! `scripts/bench` runs this (`cargo bench --bench fmu`); it is never part of `cargo test`.
//! One step is `fmi2SetReal(load) -> fmi2DoStep -> fmi2GetReal(deflection, beta, theta3,
//! theta4, springForce, stiffness)`, on two load sequences of the total load W = mass g + load:
//!
//! - `smooth`: a slow cosine from 0 to 0.9 x capacity and back, one period per [`PERIOD`] steps;
//! - `jumps`: independent uniform loads in [0, 0.99 x capacity] from a fixed-seed splitmix64.
//!
//! Measured on the shared object of `target/fmu/FourBarLandingGear.fmu`, loaded with dlopen by
//! `fourbar_landing_gear::host` (as a master loads it):
//!
//! - median wall time per step over several rounds;
//! - instructions per step: callgrind with `--toggle-collect` on the three calls (inclusive
//!   cost), difference of two runs with N1 and N2 steps divided by N2 - N1 (set-up cancels);
//! - calls to malloc/calloc/realloc/... inside the three calls, from the same callgrind runs;
//! - instantiate + initialization time, and the size of the .fmu.
//!
//! The shared object exports only the 44 fmi2 functions, so the load-law evaluation counter
//! (`Model::last_evaluations`) cannot be read from it. The identical input sequence is therefore
//! replayed in this process through the exported C functions of the `gear_load` rlib
//! (the same source as the shared object), reading the counter from the instance after each
//! step, and once more through the model core (`Gear::solve` with the FMU's warm-start chain);
//! the three output checksums must agree bit for bit, and the model core's evaluation counts
//! must equal the rlib's. The in-process replay also counts heap allocations with a counting
//! global allocator, and compares every output with a cold solve (`Gear::solve(w, None)`).
#![allow(non_upper_case_globals)]

use fourbar_landing_gear::host::{self, Fmu, Slave};
use gear_load::export as fmi;
use gear_load::types::*;
use gear_load::vars::{Var, Variable};
use gear_load::Instance;
use landing_gear_model::{Gear, State};
use landing_gear_test_support::SplitMix64;

#[path = "../tests/support/in_process.rs"]
mod in_process;
use in_process::InProcessFmu;
use std::alloc::{GlobalAlloc, Layout, System};
use std::collections::HashMap;
use std::ffi::c_void;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::process::{Command, ExitCode};
use std::sync::atomic::{AtomicU64, Ordering::Relaxed};
use std::time::Instant;

/// Steps of one period of the smooth sweep.
const PERIOD: usize = 10_000;
/// Communication step, s.
const H: f64 = 1e-3;
const SEED: u64 = 0x5eed_0000_0000_0005;
/// Steps per timing round and per in-process replay.
const STEPS: usize = 100_000;
const ROUNDS: usize = 7;
/// The two step counts of the callgrind runs (multiples of PERIOD, so both runs sweep whole
/// periods and the difference is a whole period).
const CALLGRIND_STEPS: (usize, usize) = (PERIOD, 2 * PERIOD);
const INSTANTIATIONS: usize = 2000;

/// Targets of issue 5.
const TARGET_SMOOTH_EVALUATIONS: f64 = 2.0;
const TARGET_JUMP_EVALUATIONS: u32 = 8;
const TARGET_INSTRUCTIONS: f64 = 1500.0;
const TARGET_INIT_US: f64 = 50.0;
const TARGET_FMU_BYTES: u64 = 300 * 1000;

const OUTPUTS: [(&str, Var); 6] = [
    ("deflection", Var::Deflection),
    ("beta", Var::Beta),
    ("theta3", Var::Theta3),
    ("theta4", Var::Theta4),
    ("springForce", Var::SpringForce),
    ("stiffness", Var::Stiffness),
];

// ---------------------------------------------------------------------------
// Heap allocations of this process (the in-process replay).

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
// Load sequences.

#[derive(Clone, Copy, Debug, PartialEq)]
enum Case {
    Smooth,
    Jumps,
    /// Every other load above the capacity: the overload warning allocates its message, so
    /// the allocation counters must see it (a check of the counters, not a benchmark).
    Overload,
}

impl Case {
    fn name(self) -> &'static str {
        match self {
            Case::Smooth => "smooth",
            Case::Jumps => "jumps",
            Case::Overload => "overload",
        }
    }

    fn parse(s: &str) -> Option<Case> {
        [Case::Smooth, Case::Jumps, Case::Overload]
            .into_iter()
            .find(|c| c.name() == s)
    }
}

/// The total loads W of `n` steps.
fn totals(case: Case, capacity: f64, n: usize) -> Vec<f64> {
    let mut rng = SplitMix64::new(SEED);
    (1..=n)
        .map(|i| match case {
            Case::Smooth => {
                let phase = 2.0 * std::f64::consts::PI * (i % PERIOD) as f64 / PERIOD as f64;
                0.45 * capacity * (1.0 - phase.cos())
            }
            Case::Jumps => 0.99 * capacity * rng.unit(),
            Case::Overload => capacity * if i % 2 == 0 { 0.5 } else { 1.05 },
        })
        .collect()
}

/// The `load` input for each step, with the default mass on the gear: load = W - mass g.
fn inputs(case: Case, capacity: f64, weight: f64, n: usize) -> Vec<f64> {
    totals(case, capacity, n)
        .into_iter()
        .map(|w| w - weight)
        .collect()
}

/// FNV-1a over the bit patterns of the outputs, one 64-bit word at a time.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
struct Checksum(u64);

impl Checksum {
    fn new() -> Checksum {
        Checksum(0xcbf2_9ce4_8422_2325)
    }
    fn add(&mut self, values: &[f64]) {
        for v in values {
            self.0 = (self.0 ^ v.to_bits()).wrapping_mul(0x0000_0100_0000_01b3);
        }
    }
}

// ---------------------------------------------------------------------------
// The packaged FMU through dlopen.

struct Dlopen<'a> {
    slave: Slave<'a>,
    load: [u32; 1],
    outputs: [u32; 6],
    t: f64,
}

impl<'a> Dlopen<'a> {
    fn new(fmu: &'a Fmu) -> Result<Dlopen<'a>, String> {
        let slave = fmu
            .instantiate("bench", false)
            .map_err(|log| format!("fmi2Instantiate failed: {log:?}"))?;
        let status = slave.initialize();
        if status != host::OK {
            return Err(format!(
                "initialization returned {}: {:?}",
                host::status_name(status),
                slave.take_log()
            ));
        }
        Ok(Dlopen {
            load: [fmu.vr("load")],
            outputs: OUTPUTS.map(|(name, _)| fmu.vr(name)),
            slave,
            t: 0.0,
        })
    }

    fn real(&self, name: &str) -> f64 {
        self.slave.real(name).1
    }

    #[inline(always)]
    fn step(&mut self, load: f64, y: &mut [f64; 6]) -> u32 {
        let s1 = self.slave.set_real(&self.load, &[load]);
        let s2 = self.slave.do_step(self.t, H);
        let s3 = self.slave.get_real(&self.outputs, y);
        self.t += H;
        s1.max(s2).max(s3)
    }
}

/// Checks that the entry points come from the FMU's shared object, not from the copy of the
/// rlib that this binary also links (for the in-process replay).
fn check_origin(fmu: &Fmu) -> Result<(), String> {
    let pointers = [
        fmu.functions.fmi2SetReal as *const c_void,
        fmu.functions.fmi2DoStep as *const c_void,
        fmu.functions.fmi2GetReal as *const c_void,
    ];
    for p in pointers {
        let mut info: libc::Dl_info = unsafe { std::mem::zeroed() };
        if unsafe { libc::dladdr(p, &mut info) } == 0 || info.dli_fname.is_null() {
            return Err("dladdr cannot place an FMI entry point".into());
        }
        let file = unsafe { std::ffi::CStr::from_ptr(info.dli_fname) }.to_string_lossy();
        if !file.ends_with("FourBarLandingGear.so") {
            return Err(format!(
                "an FMI entry point resolves to {file}, not the FMU"
            ));
        }
    }
    Ok(())
}

/// `steps CASE N`: N steps through the dlopen'd FMU, for callgrind. Prints the checksum.
fn steps_mode(fmu_path: &Path, case: Case, n: usize) -> Result<(), String> {
    let fmu = Fmu::load(fmu_path)?;
    check_origin(&fmu)?;
    let mut d = Dlopen::new(&fmu)?;
    let loads = inputs(case, d.real("capacity"), d.real("mass") * d.real("g"), n);
    let mut sum = Checksum::new();
    let mut y = [0.0; 6];
    let mut worst = host::OK;
    for &load in &loads {
        worst = worst.max(d.step(load, &mut y));
        sum.add(&y);
    }
    println!(
        "{case:?} {n} steps: checksum {:016x}, worst status {}",
        sum.0,
        host::status_name(worst)
    );
    Ok(())
}

struct Timing {
    /// Median over the rounds, ns per step.
    median_ns: f64,
    min_ns: f64,
    checksum: Checksum,
}

fn time_case(fmu: &Fmu, case: Case) -> Result<Timing, String> {
    let mut per_step = Vec::new();
    let mut checksum = None;
    for _ in 0..ROUNDS {
        let mut d = Dlopen::new(fmu)?;
        let loads = inputs(
            case,
            d.real("capacity"),
            d.real("mass") * d.real("g"),
            STEPS,
        );
        let mut sum = Checksum::new();
        let mut y = [0.0; 6];
        let mut worst = host::OK;
        let start = Instant::now();
        for &load in &loads {
            worst = worst.max(d.step(load, &mut y));
            sum.add(&y);
        }
        let elapsed = start.elapsed();
        if worst != host::OK {
            return Err(format!(
                "{case:?}: a step returned {}",
                host::status_name(worst)
            ));
        }
        if checksum.is_some_and(|c| c != sum) {
            return Err(format!("{case:?}: two rounds gave different outputs"));
        }
        checksum = Some(sum);
        per_step.push(elapsed.as_nanos() as f64 / STEPS as f64);
    }
    per_step.sort_by(f64::total_cmp);
    Ok(Timing {
        median_ns: per_step[per_step.len() / 2],
        min_ns: per_step[0],
        checksum: checksum.expect("at least one round"),
    })
}

/// Median time of fmi2Instantiate + SetupExperiment + Enter/ExitInitializationMode, us. It
/// includes the host's few small allocations around fmi2Instantiate (boxes for the logger).
fn time_initialization(fmu: &Fmu) -> Result<(f64, f64), String> {
    let mut times = Vec::with_capacity(INSTANTIATIONS);
    for _ in 0..INSTANTIATIONS {
        let start = Instant::now();
        let slave = fmu
            .instantiate("bench", false)
            .map_err(|log| format!("fmi2Instantiate failed: {log:?}"))?;
        let status = slave.initialize();
        let elapsed = start.elapsed();
        drop(slave);
        if status != host::OK {
            return Err(format!(
                "initialization returned {}",
                host::status_name(status)
            ));
        }
        times.push(elapsed.as_nanos() as f64 / 1e3);
    }
    times.sort_by(f64::total_cmp);
    Ok((times[times.len() / 2], times[0]))
}

// ---------------------------------------------------------------------------
// The same code in this process: the rlib's exported functions.

/// The in-process instance with what one benchmark step sets and reads.
struct InProcess {
    fmu: InProcessFmu,
    load: u32,
    outputs: [u32; 6],
    t: f64,
}

impl InProcess {
    fn new() -> Result<InProcess, String> {
        Ok(InProcess {
            fmu: InProcessFmu::new("replay")?,
            load: Var::Load.info().vr,
            outputs: OUTPUTS.map(|(_, v)| v.info().vr),
            t: 0.0,
        })
    }

    fn instance(&self) -> &Instance {
        self.fmu.instance()
    }

    fn real(&self, var: Var) -> f64 {
        self.fmu.real(var).1
    }

    fn step(&mut self, load: f64, y: &mut [f64; 6]) -> fmi2Status {
        let c = self.fmu.c;
        let status = unsafe {
            fmi::fmi2SetReal(c, &self.load, 1, &load)
                .max(fmi::fmi2DoStep(c, self.t, H, fmi2True))
                .max(fmi::fmi2GetReal(
                    c,
                    self.outputs.as_ptr(),
                    6,
                    y.as_mut_ptr(),
                ))
        };
        self.t += H;
        status
    }
}

fn outputs_of(s: &State) -> [f64; 6] {
    [
        s.deflection,
        s.beta,
        s.theta3,
        s.theta4,
        s.spring_force,
        s.stiffness,
    ]
}

struct Replay {
    mean_evaluations: f64,
    max_evaluations: u32,
    /// Steps that took 1, 2, 3, ... evaluations.
    histogram: Vec<usize>,
    allocations: u64,
    max_allocations_in_a_step: u64,
    checksum: Checksum,
    /// Largest |fast - cold| / max(|cold|, scale of the output) over all steps and outputs.
    deviation: f64,
}

/// The identical step sequence in process: counters, allocations, agreement with the model
/// core (warm chain: identical bits and evaluations; cold: within `deviation`).
fn replay(case: Case, n: usize) -> Result<Replay, String> {
    let mut fmu = InProcess::new()?;
    let params = fmu.instance().model.params()?;
    let gear = Gear::new(params).map_err(|e| e.to_string())?;
    let (mass, g) = (fmu.real(Var::Mass), fmu.real(Var::G));
    let capacity = fmu.real(Var::Capacity);
    if capacity != gear.capacity() {
        return Err("the model core's gear is not the FMU's".into());
    }
    let loads = inputs(case, capacity, mass * g, n);
    // The scale of each output over the stable branch, so values near zero (deflection and
    // spring force unloaded, stiffness at the peak) are compared on their range.
    let scale: [f64; 6] = {
        let (u, p) = (
            outputs_of(&gear.unloaded()),
            outputs_of(&gear.at_capacity()),
        );
        std::array::from_fn(|i| u[i].abs().max(p[i].abs()))
    };
    let mut warm = Some(gear.solve(mass * g, None).map_err(|e| e.to_string())?.warm);
    let mut replay = Replay {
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
    let mut y = [0.0; 6];
    for &load in &loads {
        let before = ALLOCATIONS.load(Relaxed);
        let status = fmu.step(load, &mut y);
        let allocations = ALLOCATIONS.load(Relaxed) - before;
        if status > fmi2Warning {
            return Err(format!("{case:?}: an in-process step returned {status}"));
        }
        replay.allocations += allocations;
        replay.max_allocations_in_a_step = replay.max_allocations_in_a_step.max(allocations);
        let evaluations = fmu.instance().model.last_evaluations;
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
        let w = mass * g + load;
        let warm_solution = gear.solve_from(w, warm).map_err(|e| e.to_string())?;
        warm = Some(warm_solution.warm);
        core_sum.add(&outputs_of(&warm_solution.state));
        if warm_solution.evaluations != evaluations {
            return Err(format!(
                "{case:?}: the model core used {} evaluations where the FMU used {evaluations}",
                warm_solution.evaluations
            ));
        }
        let cold = outputs_of(&gear.solve(w, None).map_err(|e| e.to_string())?.state);
        for i in 0..6 {
            let d = (y[i] - cold[i]).abs() / cold[i].abs().max(scale[i]);
            replay.deviation = replay.deviation.max(d);
        }
    }
    if core_sum != replay.checksum {
        return Err(format!(
            "{case:?}: the model core's warm chain and the in-process FMU disagree"
        ));
    }
    replay.mean_evaluations = total_evaluations as f64 / n as f64;
    Ok(replay)
}

// ---------------------------------------------------------------------------
// callgrind

struct Callgrind {
    instructions_per_step: f64,
    allocations_per_step: f64,
    /// Inclusive instructions per step of each of the three calls.
    per_call: Vec<(String, f64)>,
}

struct CallgrindRun {
    instructions: u64,
    allocations: u64,
    per_call: HashMap<String, u64>,
}

const ALLOCATORS: [&str; 8] = [
    "malloc",
    "calloc",
    "realloc",
    "posix_memalign",
    "aligned_alloc",
    "memalign",
    "__libc_malloc",
    "__libc_calloc",
];
const CALLS: [&str; 3] = ["fmi2SetReal", "fmi2DoStep", "fmi2GetReal"];

fn run_callgrind(
    fmu_path: &Path,
    case: Case,
    n: usize,
    dir: &Path,
) -> Result<CallgrindRun, String> {
    let out = dir.join(format!("callgrind.{}.{n}.out", case.name()));
    let exe = std::env::current_exe().map_err(|e| e.to_string())?;
    let mut cmd = Command::new("valgrind");
    cmd.arg("--tool=callgrind");
    for call in CALLS {
        cmd.arg(format!("--toggle-collect={call}"));
    }
    cmd.arg(format!("--callgrind-out-file={}", out.display()))
        .arg(&exe)
        .args(["steps", case.name(), &n.to_string(), "--fmu"])
        .arg(fmu_path);
    let output = cmd
        .output()
        .map_err(|e| format!("cannot run valgrind: {e}"))?;
    if !output.status.success() {
        return Err(format!(
            "valgrind failed: {}",
            String::from_utf8_lossy(&output.stderr)
        ));
    }
    let text = std::fs::read_to_string(&out).map_err(|e| format!("{}: {e}", out.display()))?;
    let mut run = parse_callgrind(&text)?;
    run.per_call = inclusive_costs(&out);
    Ok(run)
}

/// Total Ir (the `summary:` line) and the number of calls to the C allocator.
fn parse_callgrind(text: &str) -> Result<CallgrindRun, String> {
    let mut names: HashMap<String, String> = HashMap::new();
    // "(id) name" defines a compressed name, "(id)" refers to it.
    let mut resolve = |spec: &str| -> String {
        let spec = spec.trim();
        if let Some(rest) = spec.strip_prefix('(') {
            if let Some((id, name)) = rest.split_once(')') {
                let name = name.trim();
                if name.is_empty() {
                    return names.get(id).cloned().unwrap_or_default();
                }
                names.insert(id.to_string(), name.to_string());
                return name.to_string();
            }
        }
        spec.to_string()
    };
    let mut instructions = None;
    let mut allocations = 0;
    let mut callee = String::new();
    for line in text.lines() {
        if let Some(rest) = line.strip_prefix("summary:") {
            instructions = rest.split_whitespace().next().and_then(|x| x.parse().ok());
        } else if let Some(rest) = line.strip_prefix("cfn=") {
            callee = resolve(rest);
        } else if let Some(rest) = line.strip_prefix("fn=") {
            resolve(rest);
        } else if let Some(rest) = line.strip_prefix("calls=") {
            let count: u64 = rest
                .split_whitespace()
                .next()
                .and_then(|x| x.parse().ok())
                .unwrap_or(0);
            if ALLOCATORS.contains(&callee.as_str()) {
                allocations += count;
            }
        }
    }
    Ok(CallgrindRun {
        instructions: instructions.ok_or("no summary line in the callgrind output")?,
        allocations,
        per_call: HashMap::new(),
    })
}

/// Inclusive Ir of each of the three calls, from callgrind_annotate (empty if unavailable).
fn inclusive_costs(out: &Path) -> HashMap<String, u64> {
    let mut costs = HashMap::new();
    let Ok(output) = Command::new("callgrind_annotate")
        .arg("--inclusive=yes")
        .arg(out)
        .output()
    else {
        return costs;
    };
    for line in String::from_utf8_lossy(&output.stdout).lines() {
        let mut words = line.split_whitespace();
        let Some(count) = words
            .next()
            .and_then(|w| w.replace(',', "").parse::<u64>().ok())
        else {
            continue;
        };
        for call in CALLS {
            if line.contains(&format!(":{call} ")) || line.ends_with(&format!(":{call}")) {
                costs.insert(call.to_string(), count);
            }
        }
    }
    costs
}

fn callgrind(fmu_path: &Path, case: Case) -> Result<Callgrind, String> {
    let dir = std::env::temp_dir().join(format!("fourbar-bench-{}", std::process::id()));
    std::fs::create_dir_all(&dir).map_err(|e| e.to_string())?;
    let (n1, n2) = CALLGRIND_STEPS;
    let a = run_callgrind(fmu_path, case, n1, &dir);
    let b = run_callgrind(fmu_path, case, n2, &dir);
    let _ = std::fs::remove_dir_all(&dir);
    let (a, b) = (a?, b?);
    let dn = (n2 - n1) as f64;
    let per_call = CALLS
        .iter()
        .filter_map(|&call| {
            let (x, y) = (a.per_call.get(call)?, b.per_call.get(call)?);
            Some((call.to_string(), (*y as f64 - *x as f64) / dn))
        })
        .collect();
    Ok(Callgrind {
        instructions_per_step: (b.instructions as f64 - a.instructions as f64) / dn,
        allocations_per_step: (b.allocations as f64 - a.allocations as f64) / dn,
        per_call,
    })
}

// ---------------------------------------------------------------------------
// The report.

/// criterion's median estimate of one benchmark, ns.
fn criterion_median(dir: &Path, name: &str) -> Option<f64> {
    let text = std::fs::read_to_string(dir.join(name).join("new/estimates.json")).ok()?;
    let median = &text[text.find("\"median\"")?..];
    let point = &median[median.find("\"point_estimate\":")? + "\"point_estimate\":".len()..];
    let end = point.find([',', '}'])?;
    point[..end].trim().parse().ok()
}

fn machine() -> (String, String, String) {
    let cpus = std::thread::available_parallelism()
        .map(|n| n.to_string())
        .unwrap_or_else(|_| "?".into());
    let model = std::fs::read_to_string("/proc/cpuinfo")
        .ok()
        .and_then(|t| {
            t.lines()
                .find(|l| l.starts_with("model name"))
                .and_then(|l| l.split_once(':'))
                .map(|(_, m)| m.trim().to_string())
        })
        .unwrap_or_else(|| "unknown".into());
    let rustc = Command::new("rustc")
        .arg("-V")
        .output()
        .ok()
        .map(|o| String::from_utf8_lossy(&o.stdout).trim().to_string())
        .unwrap_or_else(|| "unknown".into());
    (cpus, model, rustc)
}

fn yes(ok: bool) -> &'static str {
    if ok {
        "**met**"
    } else {
        "**missed**"
    }
}

struct Options {
    fmu: PathBuf,
    criterion: Option<PathBuf>,
    markdown: Option<PathBuf>,
    callgrind: bool,
}

fn full_run(opts: &Options) -> Result<(), String> {
    let fmu = Fmu::load(&opts.fmu)?;
    check_origin(&fmu)?;
    let fmu_bytes = std::fs::metadata(&opts.fmu)
        .map_err(|e| e.to_string())?
        .len();
    let so_bytes = {
        let file = std::fs::File::open(&opts.fmu).map_err(|e| e.to_string())?;
        let mut zip = zip::ZipArchive::new(file).map_err(|e| e.to_string())?;
        let entry = zip
            .by_name("binaries/linux64/FourBarLandingGear.so")
            .map_err(|e| e.to_string())?;
        entry.size()
    };

    eprintln!("timing {ROUNDS} rounds of {STEPS} steps (dlopen) ...");
    let smooth_t = time_case(&fmu, Case::Smooth)?;
    let jumps_t = time_case(&fmu, Case::Jumps)?;
    eprintln!("timing {INSTANTIATIONS} instantiations ...");
    let (init_us, init_min_us) = time_initialization(&fmu)?;

    eprintln!("in-process replay of {STEPS} steps (rlib) ...");
    let smooth_r = replay(Case::Smooth, STEPS)?;
    let jumps_r = replay(Case::Jumps, STEPS)?;
    let overload_r = replay(Case::Overload, 1000)?;
    for (case, t, r) in [
        (Case::Smooth, &smooth_t, &smooth_r),
        (Case::Jumps, &jumps_t, &jumps_r),
    ] {
        if t.checksum != r.checksum {
            return Err(format!(
                "{case:?}: the packaged FMU ({:016x}) and the in-process rlib ({:016x}) disagree",
                t.checksum.0, r.checksum.0
            ));
        }
    }

    let (smooth_c, jumps_c, overload_c) = if opts.callgrind {
        eprintln!(
            "callgrind: {} and {} steps per case ...",
            CALLGRIND_STEPS.0, CALLGRIND_STEPS.1
        );
        (
            Some(callgrind(&opts.fmu, Case::Smooth)?),
            Some(callgrind(&opts.fmu, Case::Jumps)?),
            Some(callgrind(&opts.fmu, Case::Overload)?),
        )
    } else {
        (None, None, None)
    };

    let criterion: Vec<(&str, &str, Option<f64>)> = [
        (
            "kinematics",
            "one kinematics evaluation (`Gear::kinematics`)",
        ),
        ("load_law", "one load-law evaluation (`Gear::load_at`)"),
        (
            "solve_cold",
            "cold equilibrium solve (`Gear::solve(w, None)`)",
        ),
        (
            "solve_warm",
            "warm solve, previous step of the sweep as start",
        ),
    ]
    .into_iter()
    .map(|(id, what)| {
        (
            id,
            what,
            opts.criterion
                .as_deref()
                .and_then(|d| criterion_median(d, id)),
        )
    })
    .collect();

    // The table.
    let mut t = String::new();
    let f1 = |x: f64| format!("{x:.1}");
    let instr = |c: &Option<Callgrind>| {
        c.as_ref()
            .map_or("n/a".into(), |c| f1(c.instructions_per_step))
    };
    let allocs = |c: &Option<Callgrind>| {
        c.as_ref()
            .map_or("n/a".into(), |c| match c.allocations_per_step {
                0.0 => "0".to_string(),
                x => format!("{x:.2}"),
            })
    };
    let deviation = |d: f64| {
        if d == 0.0 {
            "0 (same bits)".to_string()
        } else {
            format!("{d:.1e}")
        }
    };
    let smooth_instr_ok = smooth_c
        .as_ref()
        .map(|c| c.instructions_per_step <= TARGET_INSTRUCTIONS);
    let _ = writeln!(t, "| per step | smooth sweep | random jumps | target | |");
    let _ = writeln!(t, "|---|---:|---:|---|---|");
    let _ = writeln!(
        t,
        "| wall time, median of {ROUNDS} rounds (min), ns | {} ({}) | {} ({}) | - | |",
        f1(smooth_t.median_ns),
        f1(smooth_t.min_ns),
        f1(jumps_t.median_ns),
        f1(jumps_t.min_ns)
    );
    let _ = writeln!(
        t,
        "| instructions, callgrind, SetReal + DoStep + GetReal inclusive | {} | {} | <= {TARGET_INSTRUCTIONS} (smooth) | {} |",
        instr(&smooth_c),
        instr(&jumps_c),
        smooth_instr_ok.map_or("not measured", yes)
    );
    for call in CALLS {
        let of = |c: &Option<Callgrind>| {
            c.as_ref()
                .and_then(|c| c.per_call.iter().find(|(n, _)| n == call))
                .map_or("n/a".into(), |(_, x)| f1(*x))
        };
        let _ = writeln!(
            t,
            "| &nbsp;&nbsp;of which `{call}` | {} | {} | | |",
            of(&smooth_c),
            of(&jumps_c)
        );
    }
    let _ = writeln!(
        t,
        "| load-law evaluations, mean | {:.4} | {:.4} | <= {TARGET_SMOOTH_EVALUATIONS} (smooth) | {} |",
        smooth_r.mean_evaluations,
        jumps_r.mean_evaluations,
        yes(smooth_r.mean_evaluations <= TARGET_SMOOTH_EVALUATIONS)
    );
    let _ = writeln!(
        t,
        "| load-law evaluations, max | {} | {} | <= {TARGET_JUMP_EVALUATIONS} (jumps) | {} |",
        smooth_r.max_evaluations,
        jumps_r.max_evaluations,
        yes(jumps_r.max_evaluations <= TARGET_JUMP_EVALUATIONS)
    );
    let hist = |r: &Replay| {
        r.histogram
            .iter()
            .enumerate()
            .filter(|(_, &c)| c > 0)
            .map(|(k, c)| format!("{}: {c}", k + 1))
            .collect::<Vec<_>>()
            .join(", ")
    };
    let _ = writeln!(
        t,
        "| steps by evaluations (evaluations: steps) | {} | {} | | |",
        hist(&smooth_r),
        hist(&jumps_r)
    );
    let _ = writeln!(
        t,
        "| heap allocations, in-process (counting allocator) | {} | {} | 0 | {} |",
        smooth_r.allocations as f64 / STEPS as f64,
        jumps_r.allocations as f64 / STEPS as f64,
        yes(smooth_r.allocations == 0 && jumps_r.allocations == 0)
    );
    let _ = writeln!(
        t,
        "| heap allocations, packaged FMU (callgrind: calls to malloc & co.) | {} | {} | 0 | {} |",
        allocs(&smooth_c),
        allocs(&jumps_c),
        match (&smooth_c, &jumps_c) {
            (Some(s), Some(j)) =>
                yes(s.allocations_per_step == 0.0 && j.allocations_per_step == 0.0),
            _ => "not measured",
        }
    );
    let _ = writeln!(
        t,
        "| largest deviation from a cold solve, relative | {} | {} | <= 1e-12 | {} |",
        deviation(smooth_r.deviation),
        deviation(jumps_r.deviation),
        yes(smooth_r.deviation <= 1e-12 && jumps_r.deviation <= 1e-12)
    );
    let _ = writeln!(
        t,
        "| checksum of the outputs ({STEPS} steps; FMU = rlib = model core) | `{:016x}` | `{:016x}` | identical | **met** |",
        smooth_t.checksum.0, jumps_t.checksum.0
    );
    let _ = writeln!(t);
    let _ = writeln!(t, "| once | value | target | |");
    let _ = writeln!(t, "|---|---:|---|---|");
    let _ = writeln!(
        t,
        "| instantiate + initialization, median of {INSTANTIATIONS} (min), us | {init_us:.2} ({init_min_us:.2}) | < {TARGET_INIT_US} | {} |",
        yes(init_us < TARGET_INIT_US)
    );
    let _ = writeln!(
        t,
        "| FourBarLandingGear.fmu, bytes | {fmu_bytes} ({:.1} KB) | < 300 KB | {} |",
        fmu_bytes as f64 / 1000.0,
        yes(fmu_bytes < TARGET_FMU_BYTES)
    );
    let _ = writeln!(
        t,
        "| its shared object, uncompressed, bytes | {so_bytes} | | |"
    );
    for (id, what, median) in &criterion {
        let _ = writeln!(
            t,
            "| criterion `{id}`: {what}, median ns | {} | | |",
            median.map_or("not run".into(), f1)
        );
    }
    let _ = writeln!(t);
    let _ = writeln!(
        t,
        "Counter checks (overload case, every other load 1.05 x capacity, whose warning allocates \
         its message): in-process {:.2} allocations per step, {} in the worst step; callgrind {} \
         per step. Zero above is therefore a measured zero.",
        overload_r.allocations as f64 / 1000.0,
        overload_r.max_allocations_in_a_step,
        allocs(&overload_c)
    );

    let (cpus, model, rustc) = machine();
    let machine_text = format!("- `nproc`: {cpus}\n- CPU: {model}\n- {rustc}\n");
    println!("{t}");
    println!("{machine_text}");

    if let Some(path) = &opts.markdown {
        let doc = format!(
            "{}{t}\n## Machine\n\n{machine_text}\n{}",
            DOC_HEAD, DOC_TAIL
        );
        std::fs::write(path, doc).map_err(|e| format!("{}: {e}", path.display()))?;
        eprintln!("wrote {}", path.display());
    }
    Ok(())
}

const DOC_HEAD: &str = "# Performance

A co-simulation master calls the FMU at every communication step, so the cost of one step is the
product's speed. This page is written by `scripts/bench --write` (the numbers below are one run
of it; `scripts/bench` alone prints the same table without touching this file).

One step is `fmi2SetReal(load) -> fmi2DoStep -> fmi2GetReal(deflection, beta, theta3, theta4,
springForce, stiffness)` on the packaged `target/fmu/FourBarLandingGear.fmu` (release build),
loaded with `dlopen` through its C API by `src/host.rs`, with the default mass of 40 kg and
`load = W - mass g`, for two sequences of the total load W:

- **smooth sweep**: a slow cosine, `W = 0.45 capacity (1 - cos(2 pi i / 10000))`, from 0 to
  0.9 x capacity and back every 10 000 steps;
- **random jumps**: W uniform in [0, 0.99 x capacity], independent at every step (fixed-seed
  splitmix64).

## Results

";

const DOC_TAIL: &str = "## How each figure is measured

- **Wall time**: 7 rounds of 100 000 steps, each on a fresh instance; the median round's time
  divided by the steps. It includes the importer's thin wrappers and a checksum update (a few
  ns). Timings are noisy on a shared machine; the instruction count is the stable figure.
- **Instructions**: `valgrind --tool=callgrind --toggle-collect=fmi2SetReal
  --toggle-collect=fmi2DoStep --toggle-collect=fmi2GetReal`, so only the three calls and what
  they call are counted (inclusive cost), once with 10 000 and once with 20 000 steps of the
  same sequence; the difference of the totals over the 10 000 extra steps. Unzipping, loading,
  instantiation and initialization cancel. Deterministic: the same build gives the same count.
  The per-call rows come from `callgrind_annotate --inclusive=yes` of the same runs.
- **Load-law evaluations**: the shared object exports exactly the 44 `fmi2` functions, so the
  counter cannot be read from it. The benchmark replays the identical input sequence in process
  through the exported C functions of the `gear_load` rlib (the same source, built with
  the same release profile) and reads `Model::last_evaluations` from the instance after each
  step; it replays it a third time through the model core (`Gear::solve` with the previous
  step's equilibrium as warm start, as the FMU does) and requires the same count at every step
  and bit-identical outputs. The checksums (FNV-1a of the outputs' bits) of the packaged FMU,
  the rlib and the model core must all agree, or the benchmark fails. One evaluation is the
  load law with its derivatives at one angle (`Solution::evaluations`).
- **Heap allocations**: in process, a counting global allocator around the three calls; on the
  packaged shared object, the calls to `malloc`, `calloc`, `realloc`, `posix_memalign`,
  `aligned_alloc` and `memalign` that callgrind records inside the three calls (same difference
  of two runs). The counter check above shows that both counters do see an allocation.
- **Agreement**: every output of every in-process step against a cold solve
  (`Gear::solve(w, None)`), relative to `max(|cold|, the output's largest magnitude on the stable
  branch)` so that values passing through zero are compared on their range. `tests/fast_path.rs`
  (part of `cargo test`) checks the same to 1e-12 over a long random run.
- **Instantiate + initialization**: `fmi2Instantiate` + `fmi2SetupExperiment` +
  `fmi2EnterInitializationMode` + `fmi2ExitInitializationMode` (which builds the gear: the
  snap-through peak and the predictor table) through `src/host.rs`, median of 2000.
- **Sizes**: the `.fmu` file and its shared object. The release profile (root `Cargo.toml`):
  `opt-level = 3`, `lto = true`, `codegen-units = 1`, `strip = true`, and unwinding kept so
  that panics are caught at the C boundary (no `panic = \"abort\"`).
- **criterion** (`crates/model/benches/model.rs`): the model core alone on the nominal gear;
  the warm solve starts from the equilibrium of the previous step of a 1000-step sweep.

## Where the instructions go

Profile of one smooth-sweep step at the time of writing (callgrind, self cost per step, on an
unstripped build of the same release profile; about 1380 in all):

| part | instructions |
|---|---:|
| solver bookkeeping: Taylor steps, bracket, stop tests, state (`Gear::solve_from`) | ~360 |
| 2 load-law evaluations (`eval_trig`) | ~245 |
| table guess (`Predictor::guess`) | ~125 |
| 2 acos (libm: alpha at the end, theta4) | ~155 |
| `fmi2GetReal` of 6 outputs | ~175 |
| `fmi2SetReal` of 1 input | ~95 |
| `fmi2DoStep` around the solve (checks, `Model::update`, outputs) | ~225 |

History (each its own commit): the value-reference lookup inlined with its error message out of
line (-162), the solved state's theta4 from the last evaluation's cosine and spring length
instead of a second sin/cos (-112), a cheap lower bound that skips the warm-start test's cosine
when it must fail anyway (-73), the reference check reading the table entry it found (-18):
2608 -> 2241, results bit-identical. Then `fmi2GetReal` reading in one pass when the outputs
are current and a single `fmi2SetReal` value checked once (-226): 2015, bit-identical. Then the
solver iterating in cos^2/sin^2 alpha throughout (Taylor steps and bisections as offsets in
them, the bracket ordered in whichever of the two is better resolved), converting to alpha once
at the end, with the FMU warm-starting from the last solution's cos^2/sin^2 instead of its
angle: no acos and no sin/cos per iteration (-256): 1759. That changes results in the last bits
(new checksums); the model's agreement tests and the fast-path test pass unchanged.

Then, all bit-identical (same checksums): the solver's bracket tests without `f64::min`'s NaN
handling, the warm start's cheap test first and the model step's point checked once (-105); the
table guess finding its interval from a bucket of s instead of a binary search (-42); the input
path inlined, with the value and state checks folding to compares (`call` is a constant at
every export) and their messages and the k_s rescale out of line (-106); the same for
`fmi2GetReal` and `fmi2DoStep`, and value references indexing a generated table per type
instead of a match (-113): 1393, under the 1500 target. Then the per-check message functions
folded back into one mechanism: the shared `error` helper takes `fmt::Arguments` and is cold, so
every check formats its message out of line and keeps its plain sequential form (-11): 1382. The wall time did not move with them
(212 ns before, 206 to 217 ns in runs after: noise): what went were cheap compares, moves and call overhead,
while a step's time is the dependent chain of divisions, square roots and the two acos.

Tried and not kept:

- `opt-level = \"s\"` / `\"z\"`: 2961 / 3565 instructions per step (+32 % / +59 %) for a
  shared object only 1.7 % / 2.2 % smaller compressed (most of it is the standard library's
  formatting and unwinding), so the release profile stays at `opt-level = 3`.
- Starting a slowly varying load from the previous equilibrium's evaluation (a Taylor step from
  there instead of the table guess): 1.60 instead of 1.97 evaluations per step, but no fewer
  instructions (one more pass of the iteration's bookkeeping, larger values copied per step),
  and the results then differ from a cold solve by up to 1.6e-12 relative, because two starts
  stop at different points within the solver's 2.5e-13 tolerance on alpha; the agreement
  target is 1e-12.
- Keeping only the best point's position in the solver, not its evaluation (re-evaluating it
  in the rare case the bracket runs out): +10 instructions per step, the register allocation
  of the loop got worse.
- Skipping the acos of the last Taylor step with a bound on the correction: the usual last
  evaluation already stops on its residual, before that step, so there was nothing to save.

## Reproduce

```sh
scripts/bench           # builds what it needs, runs everything, prints the table
scripts/bench --write   # the same, and rewrites docs/performance.md
```

It needs valgrind for the instruction and allocation counts (`apt-get install valgrind`);
without it those rows say n/a. It takes a few minutes on 2 cores, most of it building.
";

fn main() -> ExitCode {
    match run(std::env::args().skip(1).collect()) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::FAILURE
        }
    }
}

fn run(args: Vec<String>) -> Result<(), String> {
    let mut opts = Options {
        fmu: PathBuf::from(fourbar_landing_gear::FMU_PATH),
        criterion: None,
        markdown: None,
        callgrind: true,
    };
    let mut positional = Vec::new();
    let mut it = args.into_iter();
    while let Some(arg) = it.next() {
        match arg.as_str() {
            // cargo bench passes --bench to harness = false targets.
            "--bench" => {}
            "--fmu" => opts.fmu = it.next().ok_or("--fmu needs a path")?.into(),
            "--criterion" => {
                opts.criterion = Some(it.next().ok_or("--criterion needs a folder")?.into())
            }
            "--markdown" => opts.markdown = Some(it.next().ok_or("--markdown needs a path")?.into()),
            "--no-callgrind" => opts.callgrind = false,
            other if other.starts_with('-') => {
                return Err(format!(
                    "unknown option {other}; usage: fmu [--fmu F] [--criterion DIR] [--markdown FILE] [--no-callgrind] | steps smooth|jumps|overload N [--fmu F]"
                ))
            }
            _ => positional.push(arg),
        }
    }
    match positional.as_slice() {
        [] => full_run(&opts),
        [mode, case, n] if mode == "steps" => {
            let case = Case::parse(case).ok_or_else(|| format!("unknown case {case}"))?;
            let n = n.parse().map_err(|_| format!("not a step count: {n}"))?;
            steps_mode(&opts.fmu, case, n)
        }
        other => Err(format!("unexpected arguments {other:?}")),
    }
}
