//! The main job: loads the packaged FMU through its C API, puts the paper's
//! 40 kg gear on it, then ramps an extra load up to (and one step past) the
//! capacity and prints the equilibrium at each step.
//!
//! `fourbar-landing-gear reference [--a A] [--b B] [--L0 L0] [--k_s K] [--forceLaw N]`
//! reads total loads W (N), one per line, from standard input and prints
//! the model core's cold-solved equilibrium for each as CSV: the reference
//! the Python tests compare the FMU against.
//!
//! `fourbar-landing-gear cross-check [--out DIR] [FMU]` writes the FMI Cross-Check packages of
//! the FMU (see crates/cross-check; `scripts/cross-check` runs it).
#![deny(unsafe_code)]

use fmi_importer::fmi2::{self as host, Fmu};
use landing_gear_model::{ForceLaw, Gear, Params};
use std::io::BufRead;
use std::path::Path;
use std::process::ExitCode;

const OUTPUTS: [&str; 10] = [
    "verticalLoad",
    "deflection",
    "height",
    "alpha",
    "beta",
    "theta3",
    "theta4",
    "springLength",
    "springForce",
    "stiffness",
];

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let result = match args.first().map(String::as_str) {
        Some("reference") => reference(&args[1..]),
        Some("cross-check") => {
            cross_check::run(&args[1..], Path::new(fourbar_landing_gear::FMU_PATH))
        }
        None => main_job(Path::new(fourbar_landing_gear::FMU_PATH)),
        Some(path) if !path.starts_with('-') => main_job(Path::new(path)),
        Some(other) => Err(format!("unknown argument {other}; usage: fourbar-landing-gear [FMU] | reference [--a A] [--b B] [--L0 L0] [--k_s K] [--forceLaw N] | cross-check [--out DIR] [FMU]")),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::FAILURE
        }
    }
}

fn main_job(path: &Path) -> Result<(), String> {
    let fmu = Fmu::load(path)?;
    println!("FMU: {}  (GUID {})", path.display(), fmu.md.guid);
    let mut slave = fmu
        .instantiate("gear", false)
        .map_err(|log| format!("fmi2Instantiate failed: {log:?}"))?;
    let status = slave.initialize();
    if status > host::WARNING {
        return Err(format!(
            "initialization returned {}: {:?}",
            host::status_name(status),
            slave.take_log()
        ));
    }
    let vr: Vec<u32> = OUTPUTS.iter().map(|n| fmu.vr(n)).collect();
    let (_, capacity) = slave.real("capacity");
    let (_, mass) = slave.real("mass");
    let (_, g) = slave.real("g");
    let weight = mass * g;
    println!(
        "Nominal gear (Table 1): a = 0.2 m, b = 0.3 m, L0 = 0.24 m, k_s = 1e5 N/m, exact load law"
    );
    println!("Supported mass {mass} kg: W = {weight:.3} N; capacity (snap-through peak) {capacity:.3} N\n");

    println!(
        "{:>8} {:>11} {:>11} {:>10} {:>9} {:>9} {:>9} {:>10} {:>11} {:>12}  overloaded",
        "t [s]",
        "W [N]",
        "x [mm]",
        "h [mm]",
        "beta[deg]",
        "th3[deg]",
        "th4[deg]",
        "L [mm]",
        "F_s [N]",
        "k_t [N/m]"
    );
    let load_vr = [fmu.vr("load")];
    let overloaded_vr = [fmu.vr("overloaded")];
    let steps = 20;
    let h = 0.05;
    let mut t = 0.0;
    let row = |slave: &mut host::Slave, t: f64, status: u32| -> Result<(), String> {
        let mut y = [0.0; OUTPUTS.len()];
        let mut flag = [0];
        let s = slave
            .get_real(&vr, &mut y)
            .max(slave.get_boolean(&overloaded_vr, &mut flag));
        if s > host::WARNING {
            return Err(format!("fmi2GetReal returned {}", host::status_name(s)));
        }
        println!(
            "{t:>8.2} {:>11.3} {:>11.4} {:>10.3} {:>9.3} {:>9.3} {:>9.3} {:>10.3} {:>11.3} {:>12.1}  {}{}",
            y[0],
            y[1] * 1e3,
            y[2] * 1e3,
            y[4].to_degrees(),
            y[5].to_degrees(),
            y[6].to_degrees(),
            y[7] * 1e3,
            y[8],
            y[9],
            flag[0] != 0,
            if status == host::WARNING { "  (fmi2Warning)" } else { "" }
        );
        Ok(())
    };
    row(&mut slave, t, status)?;
    // Extra load from 0 to capacity - m g, then one step beyond the peak.
    for i in 1..=steps + 1 {
        let extra = (capacity - weight) * (i as f64 / steps as f64).min(1.0)
            + if i > steps { 0.05 * capacity } else { 0.0 };
        slave.set_real(&load_vr, &[extra]);
        let s = slave.do_step(t, h);
        t += h;
        if s > host::WARNING {
            return Err(format!(
                "fmi2DoStep returned {}: {:?}",
                host::status_name(s),
                slave.take_log()
            ));
        }
        row(&mut slave, t, s)?;
    }
    for m in slave.take_log() {
        println!(
            "\nFMU log [{}] {}: {}",
            m.category,
            host::status_name(m.status),
            m.text()
        );
    }
    slave.terminate();
    Ok(())
}

fn reference(args: &[String]) -> Result<(), String> {
    let mut params = Params::NOMINAL;
    let mut it = args.iter();
    while let Some(flag) = it.next() {
        let value = it.next().ok_or_else(|| format!("{flag} needs a value"))?;
        let x: f64 = value
            .parse()
            .map_err(|_| format!("{flag} {value}: not a number"))?;
        match flag.as_str() {
            "--a" => params.a = x,
            "--b" => params.b = x,
            "--L0" => params.l0 = x,
            "--k_s" => params.k_s = x,
            "--forceLaw" => {
                params.law = ForceLaw::from_code(x as i32).ok_or("--forceLaw must be 1 or 2")?
            }
            _ => return Err(format!("unknown option {flag}")),
        }
    }
    let gear = Gear::new(params).map_err(|e| e.to_string())?;
    println!("{},overloaded,capacity", OUTPUTS.join(","));
    for line in std::io::stdin().lock().lines() {
        let line = line.map_err(|e| e.to_string())?;
        let line = line.trim();
        if line.is_empty() {
            continue;
        }
        let w: f64 = line.parse().map_err(|_| format!("not a load: {line}"))?;
        let sol = gear.solve(w, None).map_err(|e| e.to_string())?;
        let s = &sol.state;
        let values = [
            w,
            s.deflection,
            s.height,
            s.alpha,
            s.beta,
            s.theta3,
            s.theta4,
            s.spring_length,
            s.spring_force,
            s.stiffness,
        ];
        let mut out: Vec<String> = values.iter().map(|v| format!("{v:.17e}")).collect();
        out.push(u8::from(sol.overloaded.is_some()).to_string());
        out.push(format!("{:.17e}", gear.capacity()));
        println!("{}", out.join(","));
    }
    Ok(())
}
