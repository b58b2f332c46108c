//! The cost of one co-simulation step of the stroke-driven FMU's shared library, for callgrind:
//! `fmi2SetReal(stroke) -> fmi2DoStep -> fmi2GetReal(force, stiffness, damping, springForce, beta,
//! theta3)`, N times, through the library loaded by the importer (crates/importer) as a master loads it. The library is
//! the one the packaging puts into the FMU (`cargo build --release -p gear-stroke --lib`).
//!
//! ```sh
//! cargo build --release -p gear-stroke --lib --example step_cost
//! for n in 10000 20000; do
//!   valgrind --tool=callgrind --toggle-collect=fmi2SetReal --toggle-collect=fmi2DoStep \
//!     --toggle-collect=fmi2GetReal --callgrind-out-file=target/callgrind.stroke.$n \
//!     target/release/examples/step_cost target/release/libgear_stroke.so smooth $n
//! done
//! grep summary target/callgrind.stroke.*   # (second - first) / 10000 = instructions per step
//! ```
//!
//! Cases: `smooth`, a slow cosine of the stroke between 10 and 170 mm (inside the travel, before
//! the peak: the linkage branch, no events); `landing`, between -20 and 600 mm, across contact,
//! the peak and the end of travel and back once per period (each crossing logs one message).
//! A damper (c_d = 1000 N.s/m) and strokeRate = 1 m/s keep the damper terms in play.
use fmi_importer::fmi2::{Instance, Library, OK};
use gear_stroke::vars::{Var, Variable, GUID};
use std::path::Path;
use std::process::ExitCode;
use std::sync::Arc;

/// Steps of one period of the stroke sweep (both callgrind runs sweep whole periods).
const PERIOD: usize = 10_000;
const H: f64 = 1e-4;

fn run(path: &str, case: &str, n: usize) -> Result<(), String> {
    let (mid, amplitude) = match case {
        "smooth" => (0.09, 0.08),
        "landing" => (0.29, 0.31),
        other => return Err(format!("unknown case {other} (smooth or landing)")),
    };
    // The library loaded as a master loads it: the importer's loader.
    let lib = Arc::new(Library::open(Path::new(path))?);
    let mut c = Instance::new(lib, "bench", GUID, "")?;
    let damper = [Var::CD.info().vr, Var::StrokeRate.info().vr];
    let stroke = [Var::Stroke.info().vr];
    let outputs = [
        Var::Force,
        Var::Stiffness,
        Var::Damping,
        Var::SpringForce,
        Var::Beta,
        Var::Theta3,
    ]
    .map(|v| v.info().vr);
    let mut worst = c.set_real(&damper, &[1000.0, 1.0]).max(c.initialize());
    let mut y = [0.0; 6];
    let mut checksum = 0.0;
    let mut t = 0.0;
    for i in 0..n {
        let phase = 2.0 * std::f64::consts::PI * (i % PERIOD) as f64 / PERIOD as f64;
        let x = mid - amplitude * phase.cos();
        worst = worst
            .max(c.set_real(&stroke, &[x]))
            .max(c.do_step(t, H))
            .max(c.get_real(&outputs, &mut y));
        t += H;
        checksum += y.iter().sum::<f64>();
    }
    println!("{case} {n} steps: checksum {checksum:.9e}, worst status {worst}");
    if worst == OK {
        Ok(())
    } else {
        Err(format!("a call returned status {worst}"))
    }
}

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().collect();
    let [_, path, case, n] = args.as_slice() else {
        eprintln!("usage: step_cost LIBRARY smooth|landing STEPS");
        return ExitCode::from(2);
    };
    match n
        .parse()
        .map_err(|e| format!("STEPS: {e}"))
        .and_then(|n| run(path, case, n))
    {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("step_cost: {e}");
            ExitCode::FAILURE
        }
    }
}
