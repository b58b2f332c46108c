//! `fourbar._engine.Units`: the gear units of an airframe landing
//! (campaign_engine::units) for a Python master that steps JSBSim: one call
//! per JSBSim step, in JSBSim's units, returns the total force and moment.
#![deny(unsafe_code)]

use campaign_engine::units::{Airframe, UnitConfig, Units as Inner};
use pyo3::exceptions::PyRuntimeError;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use std::path::PathBuf;

const METRE_PER_FOOT: f64 = 0.3048;
const NEWTON_PER_POUND: f64 = 4.448_221_615_260_5;

#[pyclass(module = "fourbar._engine")]
pub struct Units {
    inner: Inner,
}

#[pymethods]
impl Units {
    /// `units`: (name, (x, y, z) of the contact point at zero stroke relative to
    /// the centre of gravity in body axes, m, [(gear parameter, value)],
    /// [(wheel parameter, value)]).
    #[new]
    #[pyo3(signature = (gear_fmu, wheel_fmu, workdir, units, record = false))]
    #[allow(clippy::type_complexity)]
    fn new(
        gear_fmu: PathBuf,
        wheel_fmu: PathBuf,
        workdir: PathBuf,
        units: Vec<(String, [f64; 3], Vec<(String, f64)>, Vec<(String, f64)>)>,
        record: bool,
    ) -> PyResult<Self> {
        let configs: Vec<UnitConfig> = units
            .into_iter()
            .map(|(name, location, gear, wheel)| UnitConfig {
                name,
                location,
                gear,
                wheel,
            })
            .collect();
        let inner = Inner::open(&gear_fmu, &wheel_fmu, &workdir, &configs, record)
            .map_err(PyRuntimeError::new_err)?;
        Ok(Units { inner })
    }

    fn names(&self) -> Vec<String> {
        self.inner.names()
    }

    /// Each unit's (capacity N, travel m).
    fn ranges(&self) -> Vec<(f64, f64)> {
        self.inner.ranges()
    }

    /// One step of `dt` seconds from JSBSim's state (position/h-agl-ft,
    /// attitude/phi-rad, attitude/theta-rad, velocities/u,v,w-fps,
    /// velocities/p,q,r-rad_sec): the units' total force in body axes (lbs)
    /// and moment about the centre of gravity (lbs ft).
    #[allow(clippy::too_many_arguments)]
    fn step_jsbsim(
        &mut self,
        h_agl_ft: f64,
        phi: f64,
        theta: f64,
        u_fps: f64,
        v_fps: f64,
        w_fps: f64,
        p: f64,
        q: f64,
        r: f64,
        dt: f64,
    ) -> PyResult<(f64, f64, f64, f64, f64, f64)> {
        let a = Airframe {
            height: h_agl_ft * METRE_PER_FOOT,
            roll: phi,
            pitch: theta,
            velocity: [
                u_fps * METRE_PER_FOOT,
                v_fps * METRE_PER_FOOT,
                w_fps * METRE_PER_FOOT,
            ],
            rates: [p, q, r],
        };
        self.inner.step(&a, dt).map_err(PyRuntimeError::new_err)?;
        let (f, m) = self.inner.total();
        let lbs = 1.0 / NEWTON_PER_POUND;
        let lbs_ft = lbs / METRE_PER_FOOT;
        Ok((
            f[0] * lbs,
            f[1] * lbs,
            f[2] * lbs,
            m[0] * lbs_ft,
            m[1] * lbs_ft,
            m[2] * lbs_ft,
        ))
    }

    /// The last step's values of each unit (SI): dicts of stroke, strokeRate,
    /// strutForce, verticalForce, dragForce, sideForce, spin, slip, forwardSpeed,
    /// contact, snapThrough, bottomed.
    fn states<'py>(&self, py: Python<'py>) -> PyResult<Vec<Bound<'py, PyDict>>> {
        self.inner
            .states()
            .into_iter()
            .map(|s| {
                let d = PyDict::new(py);
                d.set_item("stroke", s.stroke)?;
                d.set_item("strokeRate", s.stroke_rate)?;
                d.set_item("strutForce", s.strut_force)?;
                d.set_item("verticalForce", s.vertical_force)?;
                d.set_item("dragForce", s.drag_force)?;
                d.set_item("sideForce", s.side_force)?;
                d.set_item("spin", s.spin)?;
                d.set_item("slip", s.slip)?;
                d.set_item("forwardSpeed", s.forward_speed)?;
                d.set_item("contact", s.contact)?;
                d.set_item("snapThrough", s.snap_through)?;
                d.set_item("bottomed", s.bottomed)?;
                Ok(d)
            })
            .collect()
    }

    /// The record (record=True): time (each step's end) and per unit the
    /// lists of each step's stroke, strokeRate, verticalForce, dragForce,
    /// sideForce, spin, slip, forwardSpeed, snapThrough, bottomed.
    fn trace<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        d.set_item("time", self.inner.times.clone())?;
        for (name, t) in self.inner.names().iter().zip(&self.inner.traces) {
            let u = PyDict::new(py);
            u.set_item("stroke", t.stroke.clone())?;
            u.set_item("strokeRate", t.stroke_rate.clone())?;
            u.set_item("verticalForce", t.vertical_force.clone())?;
            u.set_item("dragForce", t.drag_force.clone())?;
            u.set_item("sideForce", t.side_force.clone())?;
            u.set_item("spin", t.spin.clone())?;
            u.set_item("slip", t.slip.clone())?;
            u.set_item("forwardSpeed", t.forward_speed.clone())?;
            u.set_item("snapThrough", t.snap_through.clone())?;
            u.set_item("bottomed", t.bottomed.clone())?;
            d.set_item(name, u)?;
        }
        Ok(d)
    }

    /// The FMUs' warnings since the last call: (unit, message).
    fn warnings(&mut self) -> Vec<(String, String)> {
        self.inner.take_warnings()
    }
}
