//! The FMI 3.0 counterpart of fmu-trace.rs: a fixed C-API scenario on an
//! FMI 3.0 FMU, printed one call per line, so that the binaries of two
//! platforms can be compared. The tests run it natively on `x86_64-linux`,
//! compiled for x86_64-pc-windows-gnu under wine on `x86_64-windows`
//! (tests/python/test_dist_fmi3.py) and compiled for aarch64 under qemu-user on
//! `aarch64-linux` (scripts/aarch64-trace, tests/python/test_aarch64.py).
//!
//! `fmu-trace3 [FMU]` (default: the host's FMI 3.0 FourBarLandingGear.fmu)
//! reads the variables from the FMU's modelDescription.xml, so it traces each
//! FMU; only the input sweep is chosen per model ([`SWEEPS`]).
//! It prints `label,status,value,...` lines (the status is the worst
//! fmi3Status of the calls) and `log,status,category` per log message, the
//! format of `fourbar_landing_gear::trace`.
#![deny(unsafe_code)]
use fmi_importer::fmi3::{Fmu, Instance, Status, OK};
use fourbar_landing_gear::trace::{self, line};
use landing_gear_md::{VarType, Variable};
use std::ffi::c_void;
use std::path::{Path, PathBuf};
use std::ptr;

/// The Float64 inputs of a model at each step, and what is set before.
struct Sweep {
    model: &'static str,
    /// Parameters set in Instantiated Mode.
    parameters: &'static [(&'static str, f64)],
    step_size: f64,
    steps: usize,
    /// The value of every Float64 input at step `i`; `value` reads a variable
    /// of the instance (for values known after initialization, or a feedback
    /// loop).
    inputs: fn(i: usize, value: Value) -> Vec<(&'static str, f64)>,
}

/// Reads a Float64 variable of the instance by name.
type Value<'a> = &'a dyn Fn(&str) -> f64;

const SWEEPS: &[Sweep] = &[
    // A softer spring, a load ramp through the capacity and back down to a
    // pull beyond full extension (fmu-trace.rs's).
    Sweep {
        model: "FourBarLandingGear",
        parameters: &[("k_s", 8e4)],
        step_size: 0.01,
        steps: 61,
        inputs: |i, value| {
            let mass = 40.0;
            let capacity = value("capacity");
            let peak = 1.1 * (capacity - mass * value("g"));
            let pull = -3.0 * capacity;
            let load = if i <= 40 {
                peak * i as f64 / 40.0
            } else {
                peak + (pull - peak) * (i - 40) as f64 / 20.0
            };
            vec![("mass", mass), ("load", load)]
        },
    },
    // From lift-off through contact, snap-through and past the travel into
    // the stop, and back, at the stroke rate the profile has.
    Sweep {
        model: "FourBarLandingGearStroke",
        parameters: &[("c_d", 1000.0)],
        step_size: STROKE_STEP,
        steps: STROKE_STEPS,
        inputs: |i, value| {
            // The stroke as a fraction of the travel: up in 70 steps, down in the rest.
            let (low, high, up) = (-0.05, 1.05, 70);
            let (fraction, per_step) = if i <= up {
                let slope = (high - low) / up as f64;
                (low + slope * i as f64, slope)
            } else {
                let slope = (low - high) / (STROKE_STEPS - up) as f64;
                (high + slope * (i - up) as f64, slope)
            };
            let travel = value("travel");
            vec![
                ("stroke", travel * fraction),
                ("strokeRate", travel * per_step / STROKE_STEP),
            ]
        },
    },
    // A drop at 2.5 m/s onto a stand-in gear, a spring and damper on the
    // rig's own stroke (the rig steps by itself): impact, compression, rebound.
    Sweep {
        model: "DropTestRig",
        parameters: &[("sinkSpeed", 2.5), ("liftFactor", 0.0)],
        step_size: 1e-3,
        steps: 150,
        inputs: |_, value| {
            let (stroke, rate) = (value("stroke"), value("strokeRate"));
            let force = if stroke > 0.0 {
                (3e4 * stroke + 400.0 * rate).max(0.0)
            } else {
                0.0
            };
            vec![("gearForce", force)]
        },
    },
    // A wheel in the air (its bearing slowing it), touching down at 25 m/s under a load that
    // ramps up, spinning up while the airframe slows and sways, and lifting off again.
    Sweep {
        model: "LandingWheel",
        parameters: &[("bearingDamping", 1e-4), ("initialSpin", 20.0)],
        step_size: 1e-3,
        steps: 150,
        inputs: |i, _| {
            let i = i as f64;
            let load = if i < 10.0 {
                -20.0
            } else if i < 120.0 {
                (40.0 * (i - 10.0)).min(300.0)
            } else {
                -5.0
            };
            vec![
                ("verticalLoad", load),
                ("forwardSpeed", 25.0 - 0.01 * i),
                ("sideSpeed", 0.5 * (0.1 * i).sin()),
            ]
        },
    },
];

const STROKE_STEP: f64 = 0.002;
const STROKE_STEPS: usize = 100;

/// Samples of the sweep in the Model Exchange segment.
const ME_SAMPLES: usize = 40;

fn main() {
    let path = std::env::args()
        .nth(1)
        .map(PathBuf::from)
        .unwrap_or_else(|| {
            Path::new(fourbar_landing_gear::FMU3_DIR).join("FourBarLandingGear.fmu")
        });
    let fmu = Fmu::load(&path).unwrap_or_else(|e| fail(&e));
    let id = fmu.md.model_identifier.as_str();
    let sweep = SWEEPS
        .iter()
        .find(|s| s.model == id)
        .unwrap_or_else(|| fail(&format!("no input sweep for model {id} (SWEEPS)")));
    Trace::new(&fmu, sweep).run();
}

fn fail(message: &str) -> ! {
    eprintln!("fmu-trace3: {message}");
    std::process::exit(1)
}

struct Trace<'a> {
    fmu: &'a Fmu,
    sweep: &'a Sweep,
    // Value references in modelDescription order.
    /// The Float64 inputs, and their names.
    inputs: Vec<u32>,
    input_names: Vec<&'a str>,
    /// The Float64 outputs: the unknowns of the derivatives.
    outputs: Vec<u32>,
    /// The Float64 outputs and calculated parameters, and the Boolean ones: each line's values.
    reals: Vec<u32>,
    booleans: Vec<u32>,
}

fn flags(values: &[bool]) -> Vec<f64> {
    values.iter().map(|&b| f64::from(u8::from(b))).collect()
}

// Each call goes through the FMU's C API.
#[allow(unsafe_code)]
impl<'a> Trace<'a> {
    fn new(fmu: &'a Fmu, sweep: &'a Sweep) -> Trace<'a> {
        let of = |ty: VarType, causalities: &[&str]| -> Vec<&'a Variable> {
            fmu.md
                .variables
                .iter()
                .filter(|v| v.var_type == ty && causalities.contains(&v.causality.as_str()))
                .collect()
        };
        let vrs = |vars: Vec<&Variable>| vars.iter().map(|v| v.value_reference).collect();
        let inputs = of(VarType::Real, &["input"]);
        let input_names: Vec<&str> = inputs.iter().map(|v| v.name.as_str()).collect();
        // The names the sweep sets (the values do not matter here).
        let mut swept: Vec<&str> = (sweep.inputs)(0, &|_| 1.0)
            .into_iter()
            .map(|(n, _)| n)
            .collect();
        let mut declared = input_names.clone();
        swept.sort();
        declared.sort();
        if swept != declared {
            fail(&format!(
                "the sweep of {} sets {swept:?}, the Float64 inputs are {declared:?}",
                sweep.model
            ));
        }
        Trace {
            fmu,
            sweep,
            inputs: vrs(inputs),
            input_names,
            outputs: vrs(of(VarType::Real, &["output"])),
            reals: vrs(of(VarType::Real, &["output", "calculatedParameter"])),
            booleans: vrs(of(VarType::Boolean, &["output", "calculatedParameter"])),
        }
    }

    /// The status and values of every Float64 and Boolean output, then
    /// `extra`, then the messages logged since the last line.
    fn outputs(&self, inst: &Instance, label: &str, status: Status, extra: &[f64]) {
        let mut reals = vec![0.0; self.reals.len()];
        let mut booleans = vec![false; self.booleans.len()];
        let read = inst
            .get_float64(&self.reals, &mut reals)
            .max(inst.get_boolean(&self.booleans, &mut booleans));
        reals.extend(flags(&booleans));
        reals.extend(extra);
        line(label, status.max(read), &reals);
        self.log(inst);
    }

    /// The Float64 variable `name` (NaN if the call fails).
    fn float64(&self, inst: &Instance, name: &str) -> f64 {
        let mut v = [f64::NAN];
        inst.get_float64(&[self.fmu.vr(name)], &mut v);
        v[0]
    }

    fn log(&self, inst: &Instance) {
        for m in inst.take_log() {
            trace::log(m.status, &m.category);
        }
    }

    /// Sets the sweep's inputs of step `i` (in the order of `self.inputs`).
    fn set_inputs(&self, inst: &Instance, i: usize) -> Status {
        let values = (self.sweep.inputs)(i, &|n| self.float64(inst, n));
        let by_name = |name: &str| values.iter().find(|(n, _)| *n == name).map(|(_, v)| *v);
        let values: Vec<f64> = self
            .input_names
            .iter()
            .map(|n| by_name(n).expect("Trace::new checked the sweep's names"))
            .collect();
        inst.set_float64(&self.inputs, &values)
    }

    fn set_parameters(&self, inst: &Instance) -> Status {
        let (names, values): (Vec<&str>, Vec<f64>) = self.sweep.parameters.iter().copied().unzip();
        let vrs: Vec<u32> = names.iter().map(|n| self.fmu.vr(n)).collect();
        inst.set_float64(&vrs, &values)
    }

    fn instantiate_co_simulation(&self, name: &str) -> Instance {
        self.fmu
            .instantiate_co_simulation(name, self.fmu.token())
            .unwrap_or_else(|log| fail(&format!("fmi3InstantiateCoSimulation {name}: {log:?}")))
    }

    fn run(&self) {
        let f = &self.fmu.functions;
        let version = unsafe { std::ffi::CStr::from_ptr((f.fmi3GetVersion)()) };
        println!("version,0,{}", version.to_string_lossy());
        let h = self.sweep.step_size;

        // Co-Simulation through the sweep.
        let cs = self.instantiate_co_simulation("cs");
        let s = self.set_parameters(&cs).max(cs.initialize(0.0));
        self.outputs(&cs, "cs_initialized", s, &[]);
        let mut t = 0.0;
        for i in 0..self.sweep.steps {
            let s = self.set_inputs(&cs, i);
            let (step, [event, terminate, early], last) = cs.do_step(t, h);
            t += h;
            let mut extra = vec![last];
            extra.extend(flags(&[event, terminate, early]));
            self.outputs(&cs, &format!("cs_step_{i}"), s.max(step), &extra);
            if i == self.sweep.steps / 2 {
                self.derivatives(&cs);
            }
        }

        // FMU state: take it, move on, serialize, deserialize, restore, and
        // the same step again.
        unsafe {
            let mut state: *mut c_void = ptr::null_mut();
            let s = (f.fmi3GetFMUState)(cs.c, &mut state);
            self.outputs(&cs, "state_taken", s, &[]);
            let s = self.set_inputs(&cs, 0).max(cs.do_step(t, h).0);
            self.outputs(&cs, "state_moved_on", s, &[]);
            let mut size = 0;
            let s = (f.fmi3SerializedFMUStateSize)(cs.c, state, &mut size);
            let mut bytes = vec![0; size];
            let s = s.max((f.fmi3SerializeFMUState)(
                cs.c,
                state,
                bytes.as_mut_ptr(),
                size,
            ));
            line("state_serialized", s, &[size as f64]);
            let mut copy: *mut c_void = ptr::null_mut();
            let s = (f.fmi3DeserializeFMUState)(cs.c, bytes.as_ptr(), size, &mut copy)
                .max((f.fmi3SetFMUState)(cs.c, copy));
            self.outputs(&cs, "state_restored", s, &[]);
            let s = self.set_inputs(&cs, 0).max(cs.do_step(t, h).0);
            self.outputs(&cs, "state_replayed", s, &[]);
            bytes[size / 2] ^= 4;
            let mut bad: *mut c_void = ptr::null_mut();
            let s = (f.fmi3DeserializeFMUState)(cs.c, bytes.as_ptr(), size, &mut bad);
            line("state_corrupted", s, &[]);
            let s =
                (f.fmi3FreeFMUState)(cs.c, &mut state).max((f.fmi3FreeFMUState)(cs.c, &mut copy));
            line("state_freed", s, &[]);
        }
        self.log(&cs);

        // Bad input, then reset and reuse.
        if let Some(&first) = self.inputs.first() {
            let s = cs.set_float64(&[first], &[f64::NAN]);
            self.outputs(&cs, "nan_input", s, &[]);
        }
        let s = cs
            .reset()
            .max(self.set_parameters(&cs))
            .max(cs.initialize(0.0));
        self.outputs(&cs, "reset", s, &[]);
        drop(cs);

        if self.fmu.md.model_exchange.is_some() {
            self.model_exchange();
        }

        // A wrong instantiation token is refused.
        let refused = self
            .fmu
            .instantiate_co_simulation("x", "{not-the-token}")
            .is_err();
        line("wrong_token_refused", OK, &[f64::from(u8::from(refused))]);
    }

    /// Derivatives of the Float64 outputs: directional (one per input),
    /// adjoint (every output seeded), and the first output derivatives.
    fn derivatives(&self, inst: &Instance) {
        let f = &self.fmu.functions;
        let outputs = &self.outputs;
        for (name, known) in self.input_names.iter().zip(&self.inputs) {
            let mut d = vec![0.0; outputs.len()];
            let s = unsafe {
                (f.fmi3GetDirectionalDerivative)(
                    inst.c,
                    outputs.as_ptr(),
                    outputs.len(),
                    known,
                    1,
                    &1.0,
                    1,
                    d.as_mut_ptr(),
                    d.len(),
                )
            };
            line(&format!("directional_derivative_{name}"), s, &d);
        }
        let seed = vec![1.0; outputs.len()];
        let mut d = vec![0.0; self.inputs.len()];
        let s = unsafe {
            (f.fmi3GetAdjointDerivative)(
                inst.c,
                outputs.as_ptr(),
                outputs.len(),
                self.inputs.as_ptr(),
                self.inputs.len(),
                seed.as_ptr(),
                seed.len(),
                d.as_mut_ptr(),
                d.len(),
            )
        };
        line("adjoint_derivative", s, &d);
        let orders = vec![1; outputs.len()];
        let mut dy = vec![0.0; outputs.len()];
        let s = unsafe {
            (f.fmi3GetOutputDerivatives)(
                inst.c,
                outputs.as_ptr(),
                outputs.len(),
                orders.as_ptr(),
                dy.as_mut_ptr(),
                dy.len(),
            )
        };
        line("output_derivatives", s, &dy);
        self.log(inst);
    }

    /// Model Exchange: the sweep sampled, explicit Euler on the continuous
    /// states, event handling where an event indicator changes sign.
    fn model_exchange(&self) {
        let f = &self.fmu.functions;
        let me = self
            .fmu
            .instantiate_model_exchange("me", self.fmu.token())
            .unwrap_or_else(|log| fail(&format!("fmi3InstantiateModelExchange: {log:?}")));
        let (mut nx, mut nz) = (0, 0);
        let s = unsafe {
            (f.fmi3GetNumberOfContinuousStates)(me.c, &mut nx)
                .max((f.fmi3GetNumberOfEventIndicators)(me.c, &mut nz))
        };
        line("me_sizes", s, &[nx as f64, nz as f64]);
        let md = &self.fmu.md;
        if (nx, nz)
            != (
                md.number_of_continuous_states(),
                md.number_of_event_indicators,
            )
        {
            fail(&format!(
                "the FMU has {nx} continuous states and {nz} event indicators, its modelDescription {} and {}",
                md.number_of_continuous_states(), md.number_of_event_indicators
            ));
        }
        let s = self.set_parameters(&me).max(me.initialize(0.0));
        let s = s.max(self.event_update(&me));
        let s = s.max(unsafe { (f.fmi3EnterContinuousTimeMode)(me.c) });
        self.outputs(&me, "me_initialized", s, &[]);
        if nx > 0 {
            let mut nominals = vec![0.0; nx];
            let s =
                unsafe { (f.fmi3GetNominalsOfContinuousStates)(me.c, nominals.as_mut_ptr(), nx) };
            line("me_nominals", s, &nominals);
        }

        let h = self.sweep.step_size;
        let (mut x, mut dx, mut z) = (vec![0.0; nx], vec![0.0; nx], vec![0.0; nz]);
        let mut previous: Option<Vec<f64>> = None;
        for i in 0..=ME_SAMPLES {
            let t = i as f64 * h;
            let sample = i * (self.sweep.steps - 1) / ME_SAMPLES;
            let s = unsafe { (f.fmi3SetTime)(me.c, t) }.max(self.set_inputs(&me, sample));
            let s = s.max(unsafe {
                (f.fmi3GetContinuousStates)(me.c, x.as_mut_ptr(), nx)
                    .max((f.fmi3GetContinuousStateDerivatives)(
                        me.c,
                        dx.as_mut_ptr(),
                        nx,
                    ))
                    .max((f.fmi3GetEventIndicators)(me.c, z.as_mut_ptr(), nz))
            });
            if nx > 0 {
                line(&format!("me_states_{i}"), s, &[x.as_slice(), &dx].concat());
            }
            if nz > 0 {
                line(&format!("me_event_indicators_{i}"), s, &z);
            }
            self.outputs(&me, &format!("me_outputs_{i}"), s, &[]);

            for (x, dx) in x.iter_mut().zip(&dx) {
                *x += h * dx;
            }
            let (mut enter, mut terminate) = (false, false);
            let s = unsafe {
                (f.fmi3SetContinuousStates)(me.c, x.as_ptr(), nx).max((f
                    .fmi3CompletedIntegratorStep)(
                    me.c,
                    true,
                    &mut enter,
                    &mut terminate,
                ))
            };
            let crossed = previous
                .as_ref()
                .is_some_and(|p| p.iter().zip(&z).any(|(a, b)| (*a > 0.0) != (*b > 0.0)));
            previous = Some(z.clone());
            if enter || crossed {
                let s = s
                    .max(unsafe { (f.fmi3EnterEventMode)(me.c) })
                    .max(self.event_update(&me))
                    .max(unsafe { (f.fmi3EnterContinuousTimeMode)(me.c) });
                line(&format!("me_event_{i}"), s, &flags(&[enter, terminate]));
            } else if s != OK {
                line(&format!("me_step_{i}"), s, &[]);
            }
        }
        let s = unsafe { (f.fmi3Terminate)(me.c) };
        self.outputs(&me, "me_terminated", s, &[]);
    }

    /// fmi3UpdateDiscreteStates in Event Mode (once: the models need no
    /// iteration), printed with its flags and nextEventTime.
    fn event_update(&self, me: &Instance) -> Status {
        let mut flags5 = [false; 5];
        let mut next = f64::NAN;
        let [update, terminate, nominals, values, defined] = &mut flags5;
        let s = unsafe {
            (self.fmu.functions.fmi3UpdateDiscreteStates)(
                me.c, update, terminate, nominals, values, defined, &mut next,
            )
        };
        let mut values = flags(&flags5);
        values.push(next);
        line("me_update_discrete_states", s, &values);
        s
    }
}
