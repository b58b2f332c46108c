//! Instructions and heap allocations per step of the packaged FMU, from callgrind: this
//! binary's `steps` mode run twice under valgrind, with collection switched on only inside the
//! three calls of a step (inclusive cost); the difference of the two runs, divided by the
//! difference of their step counts, is the cost of one step (set-up cancels).

use crate::cases::{Sequence, StepBench, CALLGRIND_STEPS};
use std::collections::HashMap;
use std::path::Path;
use std::process::Command;

pub struct Callgrind {
    pub instructions_per_step: f64,
    pub allocations_per_step: f64,
    /// Calls to the allocator in the extra steps of the longer run, and how many steps those are.
    pub allocations: u64,
    pub steps: usize,
    /// Inclusive instructions per step of each of the three calls.
    pub per_call: Vec<(String, f64)>,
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
pub const CALLS: [&str; 3] = ["fmi2SetReal", "fmi2DoStep", "fmi2GetReal"];

fn run_callgrind(
    fmu_path: &Path,
    bench: &StepBench,
    sequence: Sequence,
    n: usize,
    dir: &Path,
) -> Result<CallgrindRun, String> {
    let out = dir.join(format!(
        "callgrind.{}.{}.{n}.out",
        bench.key,
        sequence.name()
    ));
    let exe = std::env::current_exe().map_err(|e| e.to_string())?;
    let mut cmd = Command::new("valgrind");
    cmd.arg("--tool=callgrind");
    for call in CALLS {
        cmd.arg(format!("--toggle-collect={call}"));
    }
    cmd.arg(format!("--callgrind-out-file={}", out.display()))
        .arg(&exe)
        .args(["steps", bench.key, sequence.name(), &n.to_string(), "--fmu"])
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

/// The cost of one step of `sequence` on the FMU at `fmu_path`.
pub fn callgrind(
    fmu_path: &Path,
    bench: &StepBench,
    sequence: Sequence,
) -> Result<Callgrind, String> {
    let dir = std::env::temp_dir().join(format!("fourbar-bench-{}", std::process::id()));
    std::fs::create_dir_all(&dir).map_err(|e| e.to_string())?;
    let (n1, n2) = CALLGRIND_STEPS;
    let a = run_callgrind(fmu_path, bench, sequence, n1, &dir);
    let b = run_callgrind(fmu_path, bench, sequence, n2, &dir);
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
        allocations: b.allocations.saturating_sub(a.allocations),
        steps: n2 - n1,
        per_call,
    })
}
