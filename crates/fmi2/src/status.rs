//! fmi2GetStatus and friends: the status kinds of FMI 2.0 Co-Simulation, read
//! from the core's instance.
#![allow(non_upper_case_globals)]

use crate::types::*;
use fmi_core::instance::{Failure, Instance, Result};
use fmi_core::model::Model;

pub fn get_status<M: Model>(inst: &Instance<M>, kind: fmi2StatusKind) -> Result<fmi2Status> {
    match kind {
        fmi2DoStepStatus => Ok(inst.last_step_status),
        _ => Err(Failure::Discard(format!(
            "status kind {} is not available from fmi2GetStatus",
            kind_name(kind)
        ))),
    }
}

pub fn get_real_status<M: Model>(inst: &Instance<M>, kind: fmi2StatusKind) -> Result<f64> {
    match kind {
        fmi2LastSuccessfulTime => Ok(inst.time),
        _ => Err(Failure::Discard(format!(
            "status kind {} is not available from fmi2GetRealStatus",
            kind_name(kind)
        ))),
    }
}

pub fn get_boolean_status(kind: fmi2StatusKind) -> Result<bool> {
    match kind {
        // No model here asks the master to end the simulation.
        fmi2Terminated => Ok(false),
        _ => Err(Failure::Discard(format!(
            "status kind {} is not available from fmi2GetBooleanStatus",
            kind_name(kind)
        ))),
    }
}

fn kind_name(kind: fmi2StatusKind) -> String {
    match kind {
        fmi2DoStepStatus => "fmi2DoStepStatus".into(),
        fmi2PendingStatus => {
            "fmi2PendingStatus (no step is ever pending: fmi2DoStep is synchronous)".into()
        }
        fmi2LastSuccessfulTime => "fmi2LastSuccessfulTime".into(),
        fmi2Terminated => "fmi2Terminated".into(),
        other => format!("{other} (not an fmi2StatusKind)"),
    }
}
