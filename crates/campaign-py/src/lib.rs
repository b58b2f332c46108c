//! `fourbar_campaign._engine`: the campaign master (crates/campaign-engine) for
//! Python. `System(ssp, workdir)` unpacks and loads the SSP's FMUs and
//! instantiates them once; `System.run(params, stop_time, step)` runs one
//! landing (the GIL released meanwhile) and returns its row as a dict.
#![deny(unsafe_code)]

use campaign_engine::master::{Options, System as Master};
use campaign_engine::ssp::Bound as Binding;
use pyo3::exceptions::PyRuntimeError;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use std::path::PathBuf;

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

#[pyclass(module = "fourbar_campaign._engine")]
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
            early_stop,
            record,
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
                let peak_load_factor = l.peak_load_factor();
                (
                    "ok",
                    outcome.warnings.as_str(),
                    l.steps,
                    [
                        f.max_stroke,
                        f.time_of_max_stroke,
                        f.peak_force,
                        peak_load_factor,
                        l.inertia_load_factor(),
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
}

#[pymodule]
fn _engine(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<System>()?;
    m.add("FIGURES", FIGURES.to_vec())?;
    m.add("FLAGS", FLAGS.to_vec())?;
    Ok(())
}
