//! `fourbar._engine`: the landing master (crates/campaign-engine) for
//! Python. `System(ssp, workdir)` unpacks and loads the SSP's FMUs and
//! instantiates them once; `System.run(params, stop_time, step)` runs one
//! landing (the GIL released meanwhile) and returns its campaign row as a dict;
//! `System.run_one` runs one landing with a stop rule, records chosen
//! variables and returns every figure of metrics.rs (certify, the drop tests,
//! the reports); `values` and `drive` read a component after initialization
//! and drive it alone (the gear's limits and static curve).
#![deny(unsafe_code)]

use campaign_engine::master::{Landing, Options, Stop, System as Master};
use campaign_engine::ssp::Bound as Binding;
use pyo3::exceptions::{PyRuntimeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use std::path::PathBuf;

mod units;

/// The row's figures, in the order of the results file.
const FIGURES: [&str; 12] = [
    "maxStroke",
    "timeOfMaxStroke",
    "peakForce",
    "peakLoadFactor",
    "inertiaLoadFactor",
    "absorbedEnergy",
    "efficiency",
    "liftOffSpeed",
    "damperDissipation",
    "bounceHeight",
    "peakSpringForce",
    "peakPinForce",
];
const FLAGS: [&str; 2] = ["snapThrough", "bottomed"];

/// Every figure of a landing by name (metrics.rs), NaN where it has none.
fn figures<'py>(py: Python<'py>, l: &Landing, members: &[String]) -> PyResult<Bound<'py, PyDict>> {
    let f = &l.figures;
    let d = PyDict::new(py);
    let reals = [
        ("maxStroke", f.max_stroke),
        ("timeOfMaxStroke", f.time_of_max_stroke),
        ("peakForce", f.peak_force),
        ("peakLoadFactor", f.peak_load_factor),
        ("inertiaLoadFactor", f.inertia_load_factor),
        ("groundLoadFactor", f.ground_load_factor),
        ("absorbedEnergy", f.absorbed_energy),
        ("efficiency", f.efficiency),
        ("liftOffSpeed", f.lift_off_speed),
        ("bounceHeight", f.bounce_height),
        ("damperDissipation", f.damper_dissipation),
        ("peakSpringForce", f.peak_spring_force),
        ("peakPinForce", f.peak_pin_force),
        ("peakTyreForce", f.peak_tyre_force),
        ("maxDescent", f.max_descent),
        ("netWork", f.net_work),
        ("endOfCycleTime", f.end_of_cycle_time),
        ("strokeAtEndOfCycle", f.stroke_at_end_of_cycle),
        ("requiredEnergy", l.required_energy()),
        ("dropAbsorbedEnergy", f.drop_absorbed_energy),
        ("dropEfficiency", f.drop_efficiency),
        ("carriageLiftOffSpeed", f.carriage_lift_off_speed),
        ("carriageBounceHeight", f.carriage_bounce_height),
        ("peakBottomedForce", f.peak_bottomed_force),
        ("duration", f.duration),
        ("mass", l.mass),
        ("g", l.g),
        ("liftFactor", l.lift_factor),
        ("wheelMass", l.wheel_mass),
    ];
    for (k, v) in reals {
        d.set_item(k, v)?;
    }
    d.set_item("snapThrough", f.snap_through)?;
    d.set_item("bottomed", f.bottomed)?;
    let loads = PyDict::new(py);
    for (name, peak) in members.iter().zip(&f.member_peaks) {
        loads.set_item(name, peak)?;
    }
    d.set_item("memberLoads", loads)?;
    Ok(d)
}

#[pyclass(module = "fourbar._engine")]
struct System {
    inner: Master,
}

#[pymethods]
impl System {
    #[new]
    fn new(py: Python<'_>, ssp: PathBuf, workdir: PathBuf) -> PyResult<Self> {
        let inner = py
            .allow_threads(|| Master::open(&ssp, &workdir))
            .map_err(PyRuntimeError::new_err)?;
        Ok(System { inner })
    }

    /// Every variable: dicts of component, name, type, causality,
    /// variability, start, min, max, unit.
    fn variables<'py>(&self, py: Python<'py>) -> PyResult<Vec<Bound<'py, PyDict>>> {
        self.inner
            .variables()
            .into_iter()
            .map(|v| {
                let d = PyDict::new(py);
                d.set_item("component", v.component)?;
                d.set_item("name", v.name)?;
                d.set_item("type", v.type_name)?;
                d.set_item("causality", v.causality)?;
                d.set_item("variability", v.variability)?;
                d.set_item("start", v.start)?;
                d.set_item("min", v.min)?;
                d.set_item("max", v.max)?;
                d.set_item("unit", v.unit)?;
                Ok(d)
            })
            .collect()
    }

    /// The components in the roles of the rig and the gear: (rig, gear).
    fn roles(&self) -> (String, String) {
        self.inner.roles()
    }

    /// (component, model name, GUID) in execution order.
    fn components(&self) -> Vec<(String, String, String)> {
        self.inner.components()
    }

    /// The SSP's parameter bindings: (component.variable, value) with the
    /// value as the file types it (float, int or bool).
    fn bindings<'py>(&self, py: Python<'py>) -> PyResult<Vec<(String, Bound<'py, PyAny>)>> {
        self.inner
            .bindings()
            .into_iter()
            .map(|(c, n, b)| {
                let value = match b {
                    Binding::Real(x) => x.into_pyobject(py)?.into_any(),
                    Binding::Integer(i) => i.into_pyobject(py)?.into_any(),
                    Binding::Boolean(v) => v.into_pyobject(py)?.to_owned().into_any(),
                };
                Ok((format!("{c}.{n}"), value))
            })
            .collect()
    }

    /// One landing. `params`: (component.variable, value) pairs over the SSP's
    /// bindings. Returns the row: status "ok" or "failed", message (on a
    /// failed row, why), steps and the figures (NaN and the flags None where
    /// failed: nothing was computed); with record=True also the points.
    #[pyo3(signature = (params, stop_time, step, early_stop = true, record = false))]
    fn run<'py>(
        &mut self,
        py: Python<'py>,
        params: Vec<(String, f64)>,
        stop_time: f64,
        step: f64,
        early_stop: bool,
        record: bool,
    ) -> PyResult<Bound<'py, PyDict>> {
        let opts = Options {
            stop_time,
            step,
            stop: if early_stop {
                Stop::LiftedOffForGood
            } else {
                Stop::Never
            },
            record,
            log_events: false,
        };
        let inner = &mut self.inner;
        let outcome = py.allow_threads(|| {
            let named: Vec<(&str, f64)> = params.iter().map(|(n, v)| (n.as_str(), *v)).collect();
            inner.run(&named, &opts)
        });
        let d = PyDict::new(py);
        // The row's figures, NaN (and the flags None) for a failed landing.
        let (status, message, steps, figures, flags) = match &outcome.result {
            Ok(l) => {
                let f = &l.figures;
                (
                    "ok",
                    outcome.warnings.as_str(),
                    l.steps,
                    [
                        f.max_stroke,
                        f.time_of_max_stroke,
                        f.peak_force,
                        f.peak_load_factor,
                        f.inertia_load_factor,
                        f.absorbed_energy,
                        f.efficiency,
                        f.lift_off_speed,
                        f.damper_dissipation,
                        f.bounce_height,
                        f.peak_spring_force,
                        f.peak_pin_force,
                    ],
                    [Some(f.snap_through), Some(f.bottomed)],
                )
            }
            Err(message) => ("failed", message.as_str(), 0, [f64::NAN; 12], [None; 2]),
        };
        d.set_item("status", status)?;
        d.set_item("message", message)?;
        d.set_item("steps", steps)?;
        for (k, v) in FIGURES.iter().zip(figures) {
            d.set_item(k, v)?;
        }
        for (k, v) in FLAGS.iter().zip(flags) {
            d.set_item(k, v)?;
        }
        if let Some(t) = outcome.trace {
            d.set_item("stroke", t.stroke)?;
            d.set_item("strokeRate", t.stroke_rate)?;
            d.set_item("force", t.force)?;
            d.set_item("damping", t.damping)?;
            d.set_item("springForce", t.spring_force)?;
            d.set_item("pinForce", t.pin_force)?;
            d.set_item("snapThroughFlag", t.snap_through)?;
            d.set_item("bottomedFlag", t.bottomed)?;
        }
        Ok(d)
    }

    /// One landing to its stop rule: stop "time" (the stop time), "lift-off"
    /// (the single mass off the ground for good) or "rebound" (the end of the
    /// first rebound: the drop). Returns a dict: status "ok" or "failed",
    /// message, steps, figures (every figure by name, with memberLoads: the
    /// signed peaks of the Real variables `members`, by name; None where
    /// failed), recorded (name -> every point of the variables `record`,
    /// outputs or locals, as lists, up to the failure where failed) and
    /// messages ((component, status, category, text) of every log message;
    /// logEvents too with events=True).
    #[pyo3(signature = (params, stop_time, step, stop = "time", record = Vec::new(), members = Vec::new(), events = false))]
    #[allow(clippy::too_many_arguments)]
    fn run_one<'py>(
        &mut self,
        py: Python<'py>,
        params: Vec<(String, f64)>,
        stop_time: f64,
        step: f64,
        stop: &str,
        record: Vec<String>,
        members: Vec<String>,
        events: bool,
    ) -> PyResult<Bound<'py, PyDict>> {
        let stop = match stop {
            "time" => Stop::Never,
            "lift-off" => Stop::LiftedOffForGood,
            "rebound" => Stop::FirstRebound,
            other => {
                return Err(PyValueError::new_err(format!(
                    "stop {other:?}: expected \"time\", \"lift-off\" or \"rebound\""
                )))
            }
        };
        let opts = Options {
            stop_time,
            step,
            stop,
            record: false,
            log_events: events,
        };
        let inner = &mut self.inner;
        let outcome = py.allow_threads(|| {
            let named: Vec<(&str, f64)> = params.iter().map(|(n, v)| (n.as_str(), *v)).collect();
            let record: Vec<&str> = record.iter().map(String::as_str).collect();
            let members: Vec<&str> = members.iter().map(String::as_str).collect();
            inner.run_one(&named, &opts, &record, &members)
        });
        let d = PyDict::new(py);
        match &outcome.result {
            Ok(l) => {
                d.set_item("status", "ok")?;
                d.set_item("message", outcome.warnings.as_str())?;
                d.set_item("steps", l.steps)?;
                d.set_item("figures", figures(py, l, &members)?)?;
            }
            Err(message) => {
                d.set_item("status", "failed")?;
                d.set_item("message", message.as_str())?;
                d.set_item("steps", 0)?;
                d.set_item("figures", py.None())?;
            }
        }
        let recorded = PyDict::new(py);
        for (name, column) in record.iter().zip(outcome.recorded) {
            recorded.set_item(name, column)?;
        }
        d.set_item("recorded", recorded)?;
        d.set_item("messages", outcome.messages)?;
        Ok(d)
    }

    /// The values of Real variables (component.variable) right after
    /// initialization with `params`.
    fn values(
        &mut self,
        py: Python<'_>,
        params: Vec<(String, f64)>,
        names: Vec<String>,
    ) -> PyResult<Vec<f64>> {
        let inner = &mut self.inner;
        py.allow_threads(|| {
            let named: Vec<(&str, f64)> = params.iter().map(|(n, v)| (n.as_str(), *v)).collect();
            let names: Vec<&str> = names.iter().map(String::as_str).collect();
            inner.values(&named, &names)
        })
        .map_err(PyRuntimeError::new_err)
    }

    /// One component driven alone after initialization with `params`: each
    /// row of `rows` into its Real `inputs`, fmi2DoStep(i dt, dt), its Real
    /// `outputs` read; one list of outputs per row.
    #[pyo3(signature = (params, component, inputs, rows, outputs, dt = 1e-3))]
    #[allow(clippy::too_many_arguments)]
    fn drive(
        &mut self,
        py: Python<'_>,
        params: Vec<(String, f64)>,
        component: String,
        inputs: Vec<String>,
        rows: Vec<Vec<f64>>,
        outputs: Vec<String>,
        dt: f64,
    ) -> PyResult<Vec<Vec<f64>>> {
        let inner = &mut self.inner;
        py.allow_threads(|| {
            let named: Vec<(&str, f64)> = params.iter().map(|(n, v)| (n.as_str(), *v)).collect();
            let inputs: Vec<&str> = inputs.iter().map(String::as_str).collect();
            let outputs: Vec<&str> = outputs.iter().map(String::as_str).collect();
            inner.drive(&named, &component, &inputs, &rows, &outputs, dt)
        })
        .map_err(PyRuntimeError::new_err)
    }
}

#[pymodule]
fn _engine(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<System>()?;
    m.add_class::<units::Units>()?;
    m.add("FIGURES", FIGURES.to_vec())?;
    m.add("FLAGS", FLAGS.to_vec())?;
    Ok(())
}
