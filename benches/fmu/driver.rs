//! The packaged FMU as a master drives it: its shared object loaded with dlopen
//! (`fourbar_landing_gear::host`), timed per step and per instantiation.

use crate::cases::{Checksum, Sequence, StepBench, H, INSTANTIATIONS, ROUNDS, STEPS};
use fmi_importer::fmi2::{self as host, Fmu, Slave};
use std::ffi::c_void;
use std::path::Path;
use std::time::Instant;

/// One initialized instance with the value references of one benchmark step.
pub struct Dlopen<'a> {
    slave: Slave<'a>,
    input: [u32; 1],
    outputs: Vec<u32>,
    t: f64,
}

fn value_reference(fmu: &Fmu, name: &str) -> Result<u32, String> {
    fmu.value_reference(name)
        .ok_or_else(|| format!("{} has no variable {name}", fmu.md.model_identifier))
}

impl<'a> Dlopen<'a> {
    pub fn new(fmu: &'a Fmu, bench: &StepBench) -> Result<Dlopen<'a>, String> {
        let input = [value_reference(fmu, bench.input)?];
        let outputs = bench
            .outputs
            .iter()
            .map(|name| value_reference(fmu, name))
            .collect::<Result<_, _>>()?;
        let mut slave = fmu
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
            slave,
            input,
            outputs,
            t: 0.0,
        })
    }

    /// fmi2GetReal of the variable `name`.
    pub fn real(&self, name: &str) -> Result<f64, String> {
        let vr = [value_reference(self.slave.fmu, name)?];
        let mut value = [f64::NAN];
        // Through a shared reference (the sequences read values by a Fn).
        let status = unsafe {
            (self.slave.f().fmi2GetReal)(self.slave.c, vr.as_ptr(), 1, value.as_mut_ptr())
        };
        if status != host::OK {
            return Err(format!(
                "fmi2GetReal({name}) returned {}",
                host::status_name(status)
            ));
        }
        Ok(value[0])
    }

    /// fmi2GetInteger of the variable `name`.
    pub fn integer(&self, name: &str) -> Result<i32, String> {
        let vr = [value_reference(self.slave.fmu, name)?];
        let mut value = [0];
        let status = unsafe {
            (self.slave.f().fmi2GetInteger)(self.slave.c, vr.as_ptr(), 1, value.as_mut_ptr())
        };
        if status != host::OK {
            return Err(format!(
                "fmi2GetInteger({name}) returned {}",
                host::status_name(status)
            ));
        }
        Ok(value[0])
    }

    /// The inputs of `n` steps of `sequence`, from this instance's values.
    pub fn inputs(&self, sequence: Sequence, n: usize) -> Result<Vec<f64>, String> {
        sequence.inputs(&|name| self.real(name), n)
    }

    /// One benchmark step; `y` receives the outputs. Returns the worst status.
    #[inline(always)]
    pub fn step(&mut self, input: f64, y: &mut [f64]) -> u32 {
        let s1 = self.slave.set_real(&self.input, &[input]);
        let s2 = self.slave.do_step(self.t, H);
        let s3 = self.slave.get_real(&self.outputs, y);
        self.t += H;
        s1.max(s2).max(s3)
    }
}

/// Loads the FMU and checks that the entry points come from its shared object, not from the
/// copy of the rlib that this binary also links (for the in-process replay).
pub fn load(path: &Path) -> Result<Fmu, String> {
    let fmu = Fmu::load(path)?;
    let library = format!("{}.so", fmu.md.model_identifier);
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
        if !file.ends_with(&library) {
            return Err(format!(
                "an FMI entry point resolves to {file}, not the FMU's {library}"
            ));
        }
    }
    Ok(fmu)
}

/// `steps BENCH SEQUENCE N`: N steps through the dlopen'd FMU, for callgrind. Prints the
/// checksum.
pub fn steps_mode(
    fmu_path: &Path,
    bench: &StepBench,
    sequence: Sequence,
    n: usize,
) -> Result<(), String> {
    let fmu = load(fmu_path)?;
    let mut d = Dlopen::new(&fmu, bench)?;
    let inputs = d.inputs(sequence, n)?;
    let mut sum = Checksum::new();
    let mut y = vec![0.0; bench.outputs.len()];
    let mut worst = host::OK;
    for &input in &inputs {
        worst = worst.max(d.step(input, &mut y));
        sum.add(&y);
    }
    println!(
        "{} {sequence:?} {n} steps: checksum {:016x}, worst status {}",
        bench.key,
        sum.0,
        host::status_name(worst)
    );
    Ok(())
}

pub struct Timing {
    /// Median over the rounds, ns per step.
    pub median_ns: f64,
    pub min_ns: f64,
    pub checksum: Checksum,
}

/// [`ROUNDS`] rounds of [`STEPS`] steps, each on a fresh instance; every step must return
/// fmi2OK and every round give the same outputs.
pub fn time_sequence(fmu: &Fmu, bench: &StepBench, sequence: Sequence) -> Result<Timing, String> {
    let mut per_step = Vec::new();
    let mut checksum = None;
    for _ in 0..ROUNDS {
        let mut d = Dlopen::new(fmu, bench)?;
        let inputs = d.inputs(sequence, STEPS)?;
        let mut sum = Checksum::new();
        let mut y = vec![0.0; bench.outputs.len()];
        let mut worst = host::OK;
        let start = Instant::now();
        for &input in &inputs {
            worst = worst.max(d.step(input, &mut y));
            sum.add(&y);
        }
        let elapsed = start.elapsed();
        if worst != host::OK {
            return Err(format!(
                "{} {sequence:?}: a step returned {}",
                bench.key,
                host::status_name(worst)
            ));
        }
        if checksum.is_some_and(|c| c != sum) {
            return Err(format!(
                "{} {sequence:?}: two rounds gave different outputs",
                bench.key
            ));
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

/// Median and minimum time of fmi2Instantiate + SetupExperiment + Enter/ExitInitializationMode,
/// us. It includes the host's few small allocations around fmi2Instantiate (boxes for the
/// logger).
pub fn time_initialization(fmu: &Fmu) -> Result<(f64, f64), String> {
    let mut times = Vec::with_capacity(INSTANTIATIONS);
    for _ in 0..INSTANTIATIONS {
        let start = Instant::now();
        let mut slave = fmu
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

/// The inputs and outputs of `n` steps of `sequence` on a fresh instance, for a comparison
/// with the model core. Every step must return fmi2OK.
pub fn record<'a>(
    fmu: &'a Fmu,
    bench: &StepBench,
    sequence: Sequence,
    n: usize,
) -> Result<Recording<'a>, String> {
    let mut d = Dlopen::new(fmu, bench)?;
    let inputs = d.inputs(sequence, n)?;
    let mut outputs = Vec::with_capacity(n);
    let mut checksum = Checksum::new();
    for &input in &inputs {
        let mut y = vec![0.0; bench.outputs.len()];
        let status = d.step(input, &mut y);
        if status != host::OK {
            return Err(format!(
                "{} {sequence:?}: the step to {} = {input} returned {}",
                bench.key,
                bench.input,
                host::status_name(status)
            ));
        }
        checksum.add(&y);
        outputs.push(y);
    }
    Ok(Recording {
        instance: d,
        inputs,
        outputs,
        checksum,
    })
}

/// What [`record`] saw; the instance stays open to read its parameters.
pub struct Recording<'a> {
    pub instance: Dlopen<'a>,
    pub inputs: Vec<f64>,
    pub outputs: Vec<Vec<f64>>,
    pub checksum: Checksum,
}
