//! The speed of one co-simulation step of each packaged FMU, as a master sees it.
//!
//! `scripts/bench` runs this (`cargo bench --bench fmu`); it is never part of `cargo test`.
//! `cases.rs` says what is measured: for each FMU its file in `target/fmu/`, the input set and
//! the outputs read at each step (`fmi2SetReal -> fmi2DoStep -> fmi2GetReal`), its input
//! sequences and its targets. An FMU whose file is missing is reported and skipped; the
//! load-driven one must be there.
//!
//! Measured on the FMU's shared object, loaded with dlopen by `fourbar_landing_gear::host`
//! (`driver.rs`, as a master loads it):
//!
//! - median wall time per step over several rounds;
//! - instructions per step (`callgrind.rs`): callgrind with `--toggle-collect` on the three
//!   calls (inclusive cost), difference of two runs with N1 and N2 steps divided by N2 - N1
//!   (set-up cancels);
//! - calls to malloc/calloc/realloc/... inside the three calls, from the same callgrind runs;
//! - instantiate + initialization time, and the size of the .fmu.
//!
//! The shared object exports only the 44 fmi2 functions, so nothing else can be read from it.
//! `replay.rs` therefore replays the identical input sequence in this process: for the
//! load-driven gear through the exported C functions of the `gear_load` rlib (the same
//! source as the shared object), reading the load-law evaluation counter after each step and
//! counting heap allocations with a counting global allocator, and once more through the
//! model core (`Gear::solve` with the FMU's warm-start chain): the three output checksums must
//! agree bit for bit, and every output is compared with a cold solve. For the stroke-driven
//! gear the outputs of the packaged FMU are compared with the model core's closed form.
//! `report.rs` writes the tables and fills the page's template, `performance.md.in`.
#![deny(unsafe_code)]

use cases::{Check, Sequence, StepBench, COUNTER_CHECK_STEPS, STEPS};
use report::{CheckFigures, CounterCheck, Measured, Section, SequenceFigures};
use std::path::{Path, PathBuf};
use std::process::ExitCode;

mod callgrind;
mod cases;
// The C API through dlopen, and in process: the boundary.
#[allow(unsafe_code)]
mod driver;
#[allow(unsafe_code)]
#[path = "../../tests/support/in_process.rs"]
mod in_process;
#[allow(unsafe_code)] // the counting allocator and the in-process C calls
mod replay;
mod report;
mod template;

struct Options {
    /// The folder of the packaged FMUs.
    fmu_dir: PathBuf,
    /// The FMU of the `steps` mode.
    fmu: Option<PathBuf>,
    criterion: Option<PathBuf>,
    markdown: Option<PathBuf>,
    callgrind: bool,
}

/// The .fmu file and the size of its shared object.
fn sizes(path: &Path, model_identifier: &str) -> Result<(u64, u64), String> {
    let fmu_bytes = std::fs::metadata(path)
        .map_err(|e| format!("{}: {e}", path.display()))?
        .len();
    let file = std::fs::File::open(path).map_err(|e| e.to_string())?;
    let mut zip = zip::ZipArchive::new(file).map_err(|e| e.to_string())?;
    let entry = zip
        .by_name(&format!("binaries/linux64/{model_identifier}.so"))
        .map_err(|e| format!("{}: {e}", path.display()))?;
    Ok((fmu_bytes, entry.size()))
}

/// criterion's median estimate of one benchmark, ns.
fn criterion_median(dir: &Path, name: &str) -> Option<f64> {
    let text = std::fs::read_to_string(dir.join(name).join("new/estimates.json")).ok()?;
    let median = &text[text.find("\"median\"")?..];
    let point = &median[median.find("\"point_estimate\":")? + "\"point_estimate\":".len()..];
    let end = point.find([',', '}'])?;
    point[..end].trim().parse().ok()
}

/// Every figure of one FMU.
fn measure(bench: &'static StepBench, path: &Path, opts: &Options) -> Result<Measured, String> {
    let fmu = driver::load(path)?;
    let (fmu_bytes, so_bytes) = sizes(path, &fmu.md.model_identifier)?;
    let name = bench.file;

    eprintln!(
        "{name}: timing {} rounds of {STEPS} steps (dlopen) ...",
        cases::ROUNDS
    );
    let timings = bench
        .sequences
        .iter()
        .map(|&s| driver::time_sequence(&fmu, bench, s))
        .collect::<Result<Vec<_>, _>>()?;
    eprintln!(
        "{name}: timing {} instantiations ...",
        cases::INSTANTIATIONS
    );
    let initialization_us = driver::time_initialization(&fmu)?;

    let checks = bench
        .sequences
        .iter()
        .zip(&timings)
        .map(|(&sequence, timing)| check(&fmu, bench, sequence, timing))
        .collect::<Result<Vec<_>, _>>()?;
    let counter_replay = match (bench.counter_check, bench.check) {
        (Some(sequence), Check::LoadInProcess { .. }) => Some((
            sequence,
            replay::replay_load(bench, sequence, COUNTER_CHECK_STEPS)?,
        )),
        (Some(_), Check::StrokeCore) => {
            return Err(format!(
                "{name}: a counter check needs the in-process replay"
            ))
        }
        (None, _) => None,
    };

    let callgrind_of = |sequence: Sequence| -> Result<Option<callgrind::Callgrind>, String> {
        if opts.callgrind {
            callgrind::callgrind(path, bench, sequence).map(Some)
        } else {
            Ok(None)
        }
    };
    if opts.callgrind {
        eprintln!(
            "{name}: callgrind, {} and {} steps per sequence ...",
            cases::CALLGRIND_STEPS.0,
            cases::CALLGRIND_STEPS.1
        );
    }
    let mut sequences = Vec::new();
    for ((&sequence, timing), check) in bench.sequences.iter().zip(timings).zip(checks) {
        sequences.push(SequenceFigures {
            sequence,
            timing,
            callgrind: callgrind_of(sequence)?,
            check,
        });
    }
    let counter_check = match counter_replay {
        Some((sequence, replay)) => Some(CounterCheck {
            sequence,
            replay,
            callgrind: callgrind_of(sequence)?,
        }),
        None => None,
    };
    let criterion = bench
        .criterion
        .iter()
        .map(|&(id, what)| {
            let median = opts
                .criterion
                .as_deref()
                .and_then(|d| criterion_median(d, id));
            (id, what, median)
        })
        .collect();
    Ok(Measured {
        bench,
        fmu_bytes,
        so_bytes,
        initialization_us,
        sequences,
        counter_check,
        criterion,
    })
}

/// The in-process check of one sequence, whose outputs through dlopen had `timing`'s checksum.
fn check(
    fmu: &fmi_importer::fmi2::Fmu,
    bench: &StepBench,
    sequence: Sequence,
    timing: &driver::Timing,
) -> Result<CheckFigures, String> {
    let name = bench.file;
    match bench.check {
        Check::LoadInProcess { .. } => {
            eprintln!("{name}: in-process replay of {STEPS} steps of {sequence:?} (rlib) ...");
            let r = replay::replay_load(bench, sequence, STEPS)?;
            if r.checksum != timing.checksum {
                return Err(format!(
                    "{name} {sequence:?}: the packaged FMU ({:016x}) and the in-process rlib ({:016x}) disagree",
                    timing.checksum.0, r.checksum.0
                ));
            }
            Ok(CheckFigures::Load(r))
        }
        Check::StrokeCore => {
            eprintln!("{name}: {STEPS} steps of {sequence:?} against the model core ...");
            let recording = driver::record(fmu, bench, sequence, STEPS)?;
            if recording.checksum != timing.checksum {
                return Err(format!(
                    "{name} {sequence:?}: two runs of the same steps gave different outputs"
                ));
            }
            let d = &recording.instance;
            let params = replay::stroke_params(
                &|n| d.real(n),
                d.integer("forceLaw")?,
                d.integer("damperLaw")?,
            )?;
            let r = replay::replay_stroke(
                bench,
                params,
                d.real("travel")?,
                d.real("strokeRate")?,
                &recording.inputs,
                &recording.outputs,
            )?;
            Ok(CheckFigures::Stroke(r))
        }
    }
}

fn full_run(opts: &Options) -> Result<(), String> {
    let mut sections = Vec::new();
    for bench in cases::BENCHES {
        let path = opts.fmu_dir.join(bench.file);
        if !path.exists() {
            if bench.key == cases::LOAD.key {
                return Err(format!(
                    "{} not found (cargo build --release packages it)",
                    path.display()
                ));
            }
            eprintln!(
                "{}: not found in {}, not measured (measuring the others only)",
                bench.file,
                opts.fmu_dir.display()
            );
            sections.push(Section {
                bench,
                measured: None,
            });
            continue;
        }
        sections.push(Section {
            bench,
            measured: Some(measure(bench, &path, opts)?),
        });
    }

    for s in &sections {
        println!("{}\n\n{}", s.bench.file, report::section(s));
    }
    let machine = report::machine();
    println!("{machine}");

    if let Some(path) = &opts.markdown {
        let doc = report::page(&sections, &machine)?;
        std::fs::write(path, doc).map_err(|e| format!("{}: {e}", path.display()))?;
        eprintln!("wrote {}", path.display());
    }
    Ok(())
}

const USAGE: &str =
    "usage: fmu [--fmu-dir DIR] [--criterion DIR] [--markdown FILE] [--no-callgrind] \
                     | steps load|stroke SEQUENCE N --fmu FILE";

fn run(args: Vec<String>) -> Result<(), String> {
    let fmu_dir = Path::new(fourbar_landing_gear::FMU_PATH)
        .parent()
        .ok_or("FMU_PATH has no folder")?
        .to_path_buf();
    let mut opts = Options {
        fmu_dir,
        fmu: None,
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
            "--fmu-dir" => opts.fmu_dir = it.next().ok_or("--fmu-dir needs a folder")?.into(),
            "--fmu" => opts.fmu = Some(it.next().ok_or("--fmu needs a path")?.into()),
            "--criterion" => {
                opts.criterion = Some(it.next().ok_or("--criterion needs a folder")?.into())
            }
            "--markdown" => {
                opts.markdown = Some(it.next().ok_or("--markdown needs a path")?.into())
            }
            "--no-callgrind" => opts.callgrind = false,
            other if other.starts_with('-') => {
                return Err(format!("unknown option {other}; {USAGE}"))
            }
            _ => positional.push(arg),
        }
    }
    match positional.as_slice() {
        [] if opts.fmu.is_none() => full_run(&opts),
        [] => Err(format!("--fmu is for the steps mode; {USAGE}")),
        [mode, bench, sequence, n] if mode == "steps" => {
            let bench = cases::bench_named(bench).ok_or_else(|| format!("unknown FMU {bench}"))?;
            let sequence =
                Sequence::parse(sequence).ok_or_else(|| format!("unknown sequence {sequence}"))?;
            let n = n.parse().map_err(|_| format!("not a step count: {n}"))?;
            let path = opts.fmu.unwrap_or_else(|| opts.fmu_dir.join(bench.file));
            driver::steps_mode(&path, bench, sequence, n)
        }
        other => Err(format!("unexpected arguments {other:?}; {USAGE}")),
    }
}

fn main() -> ExitCode {
    match run(std::env::args().skip(1).collect()) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::FAILURE
        }
    }
}
