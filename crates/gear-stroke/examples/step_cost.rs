//! The cost of one co-simulation step of the stroke-driven FMU's shared library, for callgrind:
//! `fmi2SetReal(stroke) -> fmi2DoStep -> fmi2GetReal(force, stiffness, damping, springForce, beta,
//! theta3)`, N times, through the library loaded with dlopen as a master loads it. The library is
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
#![allow(unsafe_code)]

use gear_stroke::types::*;
use gear_stroke::vars::{Var, Variable, GUID};
use std::ffi::{c_void, CString};
use std::process::ExitCode;

/// Steps of one period of the stroke sweep (both callgrind runs sweep whole periods).
const PERIOD: usize = 10_000;
const H: f64 = 1e-4;

type SetReal = unsafe extern "C" fn(fmi2Component, *const u32, usize, *const f64) -> fmi2Status;
type GetReal = unsafe extern "C" fn(fmi2Component, *const u32, usize, *mut f64) -> fmi2Status;
type DoStep = unsafe extern "C" fn(fmi2Component, f64, f64, fmi2Boolean) -> fmi2Status;
type Instantiate = unsafe extern "C" fn(
    fmi2String,
    fmi2Type,
    fmi2String,
    fmi2String,
    *const fmi2CallbackFunctions,
    fmi2Boolean,
    fmi2Boolean,
) -> fmi2Component;
type Setup =
    unsafe extern "C" fn(fmi2Component, fmi2Boolean, f64, f64, fmi2Boolean, f64) -> fmi2Status;
type Plain = unsafe extern "C" fn(fmi2Component) -> fmi2Status;

fn symbol<T: Copy>(lib: *mut c_void, name: &str) -> Result<T, String> {
    let c_name = CString::new(name).map_err(|e| e.to_string())?;
    let p = unsafe { libc::dlsym(lib, c_name.as_ptr()) };
    if p.is_null() {
        return Err(format!("the library has no symbol {name}"));
    }
    assert_eq!(std::mem::size_of::<T>(), std::mem::size_of::<*mut c_void>());
    Ok(unsafe { std::mem::transmute_copy::<*mut c_void, T>(&p) })
}

fn run(path: &str, case: &str, n: usize) -> Result<(), String> {
    let (mid, amplitude) = match case {
        "smooth" => (0.09, 0.08),
        "landing" => (0.29, 0.31),
        other => return Err(format!("unknown case {other} (smooth or landing)")),
    };
    let c_path = CString::new(path).map_err(|e| e.to_string())?;
    let lib = unsafe { libc::dlopen(c_path.as_ptr(), libc::RTLD_NOW | libc::RTLD_LOCAL) };
    if lib.is_null() {
        return Err(format!("cannot dlopen {path}"));
    }
    let instantiate: Instantiate = symbol(lib, "fmi2Instantiate")?;
    let setup: Setup = symbol(lib, "fmi2SetupExperiment")?;
    let enter: Plain = symbol(lib, "fmi2EnterInitializationMode")?;
    let exit: Plain = symbol(lib, "fmi2ExitInitializationMode")?;
    let set_real: SetReal = symbol(lib, "fmi2SetReal")?;
    let get_real: GetReal = symbol(lib, "fmi2GetReal")?;
    let do_step: DoStep = symbol(lib, "fmi2DoStep")?;
    let callbacks = fmi_testing::callbacks(None);
    let guid = CString::new(GUID).map_err(|e| e.to_string())?;
    let c = unsafe {
        instantiate(
            c"bench".as_ptr(),
            fmi2CoSimulation,
            guid.as_ptr(),
            std::ptr::null(),
            &callbacks,
            fmi2False,
            fmi2False,
        )
    };
    if c.is_null() {
        return Err("fmi2Instantiate failed".into());
    }
    let damper = [Var::CD.info().vr, Var::StrokeRate.info().vr];
    let stroke = Var::Stroke.info().vr;
    let outputs = [
        Var::Force,
        Var::Stiffness,
        Var::Damping,
        Var::SpringForce,
        Var::Beta,
        Var::Theta3,
    ]
    .map(|v| v.info().vr);
    let mut worst = fmi2OK;
    unsafe {
        worst = worst.max(set_real(c, damper.as_ptr(), 2, [1000.0, 1.0].as_ptr()));
        worst = worst.max(setup(c, fmi2False, 0.0, 0.0, fmi2False, 0.0));
        worst = worst.max(enter(c));
        worst = worst.max(exit(c));
    }
    let mut y = [0.0; 6];
    let mut checksum = 0.0;
    let mut t = 0.0;
    for i in 0..n {
        let phase = 2.0 * std::f64::consts::PI * (i % PERIOD) as f64 / PERIOD as f64;
        let x = mid - amplitude * phase.cos();
        unsafe {
            worst = worst.max(set_real(c, &stroke, 1, &x));
            worst = worst.max(do_step(c, t, H, fmi2True));
            worst = worst.max(get_real(c, outputs.as_ptr(), outputs.len(), y.as_mut_ptr()));
        }
        t += H;
        checksum += y.iter().sum::<f64>();
    }
    println!("{case} {n} steps: checksum {checksum:.9e}, worst status {worst}");
    if worst == fmi2OK {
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
