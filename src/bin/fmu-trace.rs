//! A fixed C-API scenario on a packaged FMU, printed one call per line, so
//! that the binaries of two platforms can be compared: the test of the
//! distribution FMU runs it natively on `binaries/linux64` and, compiled for
//! x86_64-pc-windows-gnu, under wine on `binaries/win64`
//! (tests/python/test_dist.py).
//!
//! `fmu-trace [FMU]` (default: the host FMU of the build) prints lines
//! `label,status,value,...`: the label names the calls, the status is the
//! worst fmi2Status of them, the values are what the calls returned (Reals
//! in Rust's shortest round-trip form). Log messages are printed as
//! `log,status,category` (the format: `fourbar_landing_gear::trace`).
//! `fmu-trace3` is its FMI 3.0 counterpart.
#![deny(unsafe_code)]
use fmi_importer::fmi2::{self as host, Fmu, Slave, Status};
use fourbar_landing_gear::trace::{self, line};
use landing_gear_md::VarType;
use std::ffi::{c_int, c_void, CStr};
use std::path::PathBuf;
use std::ptr;

fn main() {
    let path = std::env::args()
        .nth(1)
        .map(PathBuf::from)
        .unwrap_or_else(|| PathBuf::from(fourbar_landing_gear::FMU_PATH));
    let fmu = Fmu::load(&path).unwrap_or_else(|e| {
        eprintln!("fmu-trace: {e}");
        std::process::exit(1)
    });
    Trace::new(&fmu).run();
}

struct Trace<'a> {
    fmu: &'a Fmu,
    /// Real outputs and calculated parameters, in modelDescription order.
    reals: Vec<u32>,
    booleans: Vec<u32>,
}

// Each call goes through the FMU's C API.
#[allow(unsafe_code)]
impl<'a> Trace<'a> {
    fn new(fmu: &'a Fmu) -> Trace<'a> {
        let of = |ty: VarType| -> Vec<u32> {
            fmu.md
                .variables
                .iter()
                .filter(|v| v.var_type == ty)
                .filter(|v| v.causality == "output" || v.causality == "calculatedParameter")
                .map(|v| v.value_reference)
                .collect()
        };
        Trace {
            fmu,
            reals: of(VarType::Real),
            booleans: of(VarType::Boolean),
        }
    }

    /// The status and values of every Real and Boolean output.
    fn outputs(&self, slave: &mut Slave, label: &str, status: Status) {
        let mut reals = vec![0.0; self.reals.len()];
        let mut flags: Vec<c_int> = vec![0; self.booleans.len()];
        let read = slave
            .get_real(&self.reals, &mut reals)
            .max(slave.get_boolean(&self.booleans, &mut flags));
        reals.extend(flags.iter().map(|&b| f64::from(b)));
        line(label, status.max(read), &reals);
        for m in slave.take_log() {
            trace::log(m.status, &m.category);
        }
    }

    fn instantiate(&self, name: &str, fmu_type: u32) -> Slave<'a> {
        self.fmu
            .instantiate_with(name, &self.fmu.md.guid, fmu_type, false)
            .unwrap_or_else(|log| panic!("fmi2Instantiate {name} failed: {log:?}"))
    }

    fn run(&self) {
        let f = &self.fmu.functions;
        let fmu = self.fmu;
        let text = |p: *const std::ffi::c_char| unsafe { CStr::from_ptr(p) }.to_string_lossy();
        println!(
            "types_platform,0,{}",
            text(unsafe { (f.fmi2GetTypesPlatform)() })
        );
        println!("version,0,{}", text(unsafe { (f.fmi2GetVersion)() }));
        let [load, mass, k_s, deflection] =
            ["load", "mass", "k_s", "deflection"].map(|n| fmu.vr(n));

        // Co-simulation: a softer spring, a load ramp through the capacity
        // and back down to a pull beyond full extension.
        let mut cs = self.instantiate("cs", 1);
        let s = cs.set_real(&[k_s], &[8e4]).max(cs.initialize());
        self.outputs(&mut cs, "cs_initialized", s);
        let (_, capacity) = cs.real("capacity");
        let weight = cs.real("mass").1 * cs.real("g").1;
        let peak = 1.1 * (capacity - weight);
        let pull = -3.0 * capacity;
        let loads = (0..=40)
            .map(|i| peak * f64::from(i) / 40.0)
            .chain((1..=20).map(|i| peak + (pull - peak) * f64::from(i) / 20.0));
        let mut t = 0.0;
        let h = 0.01;
        for (i, extra) in loads.enumerate() {
            let s = cs.set_real(&[load], &[extra]).max(cs.do_step(t, h));
            t += h;
            self.outputs(&mut cs, &format!("cs_step_{i}"), s);
        }

        // Directional derivatives at a mid load, and output derivatives.
        let s = cs
            .set_real(&[load], &[0.5 * (capacity - weight)])
            .max(cs.do_step(t, h));
        t += h;
        self.outputs(&mut cs, "cs_mid_load", s);
        let outputs: Vec<u32> = self.reals.clone();
        for (name, known) in [("mass", mass), ("load", load), ("k_s", k_s)] {
            let mut d = vec![0.0; outputs.len()];
            let s = unsafe {
                (f.fmi2GetDirectionalDerivative)(
                    cs.c,
                    outputs.as_ptr(),
                    outputs.len(),
                    &known,
                    1,
                    &1.0,
                    d.as_mut_ptr(),
                )
            };
            line(&format!("directional_derivative_{name}"), s, &d);
        }
        let s = unsafe { (f.fmi2SetRealInputDerivatives)(cs.c, &load, 1, &1, &1000.0) }
            .max(cs.do_step(t, h));
        t += h;
        let mut dy = [0.0];
        let s = s.max(unsafe {
            (f.fmi2GetRealOutputDerivatives)(cs.c, &deflection, 1, &1, dy.as_mut_ptr())
        });
        line("output_derivative_deflection", s, &dy);

        // FMU state: take it, move on, serialize, deserialize, restore.
        unsafe {
            let mut state: *mut c_void = ptr::null_mut();
            let s = (f.fmi2GetFMUstate)(cs.c, &mut state);
            self.outputs(&mut cs, "state_taken", s);
            let s = cs.set_real(&[load], &[0.0]).max(cs.do_step(t, h));
            self.outputs(&mut cs, "state_moved_on", s);
            let mut size = 0;
            let s = (f.fmi2SerializedFMUstateSize)(cs.c, state, &mut size);
            let mut bytes = vec![0; size];
            let s = s.max((f.fmi2SerializeFMUstate)(
                cs.c,
                state,
                bytes.as_mut_ptr(),
                size,
            ));
            line("state_serialized", s, &[size as f64]);
            let mut copy: *mut c_void = ptr::null_mut();
            let s = (f.fmi2DeSerializeFMUstate)(cs.c, bytes.as_ptr(), size, &mut copy)
                .max((f.fmi2SetFMUstate)(cs.c, copy));
            self.outputs(&mut cs, "state_restored", s);
            bytes[size / 2] ^= 4;
            let mut bad: *mut c_void = ptr::null_mut();
            let s = (f.fmi2DeSerializeFMUstate)(cs.c, bytes.as_ptr(), size, &mut bad);
            line("state_corrupted", s, &[]);
            (f.fmi2FreeFMUstate)(cs.c, &mut state);
            (f.fmi2FreeFMUstate)(cs.c, &mut copy);
        }
        let _ = cs.take_log();

        // Bad input, then reset and reuse.
        let s = cs.set_real(&[mass], &[f64::NAN]);
        self.outputs(&mut cs, "nan_mass", s);
        let s = cs.reset().max(cs.initialize());
        self.outputs(&mut cs, "reset", s);
        drop(cs);

        // The paper's load law (forceLaw 2).
        let mut paper = self.instantiate("paper", 1);
        let s = paper
            .set_integer(&[fmu.vr("forceLaw")], &[2])
            .max(paper.initialize());
        let s = s
            .max(paper.set_real(&[load], &[500.0]))
            .max(paper.do_step(0.0, h));
        self.outputs(&mut paper, "paper_law", s);
        drop(paper);

        // Model exchange: event indicators along a ramp through the capacity.
        let mut me = self.instantiate("me", 0);
        let s = me
            .initialize()
            .max(unsafe { (f.fmi2EnterContinuousTimeMode)(me.c) });
        self.outputs(&mut me, "me_initialized", s);
        let n = fmu.md.number_of_event_indicators;
        let (_, capacity) = me.real("capacity");
        for i in 0..=10 {
            let ti = i as f64 * 0.1;
            let mut z = vec![0.0; n];
            let s = unsafe { (f.fmi2SetTime)(me.c, ti) }
                .max(me.set_real(&[load], &[(capacity - weight) * 1.2 * ti]))
                .max(unsafe { (f.fmi2GetEventIndicators)(me.c, z.as_mut_ptr(), n) });
            line(&format!("me_event_indicators_{i}"), s, &z);
            self.outputs(&mut me, &format!("me_outputs_{i}"), s);
        }
        drop(me);

        // A wrong GUID is refused.
        let refused = fmu
            .instantiate_with("x", "{not-the-guid}", 1, false)
            .is_err();
        line(
            "wrong_guid_refused",
            host::OK,
            &[f64::from(u8::from(refused))],
        );
    }
}
