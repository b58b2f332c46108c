//! The in-process host of the layer (`fmi_testing`) on this FMU, and what the
//! stroke gear's tests add to it.
#![allow(dead_code)]

use gear_stroke::export::*;
use gear_stroke::types::*;
use gear_stroke::vars::{Var, Variable};
use gear_stroke::GearStroke;
use landing_gear_model::{DamperLaw, ForceLaw, StrokeGear, StrokeParams};

#[allow(unused_imports)]
pub use fmi_testing::{callbacks, Message};

pub type Fmu = fmi_testing::Fmu<GearStroke>;

pub fn vr(var: Var) -> u32 {
    var.info().vr
}

/// The parameters a test sets: the geometry, the law and the damper (k_s and k_stop nominal).
#[derive(Clone, Copy, Debug)]
pub struct Shape {
    pub a: f64,
    pub b: f64,
    pub l0: f64,
    pub law: ForceLaw,
    pub c_d: f64,
    pub damper_law: DamperLaw,
    pub c_q: f64,
    pub rebound_factor: f64,
}

impl Shape {
    pub const NOMINAL: Shape = Shape {
        a: 0.2,
        b: 0.3,
        l0: 0.24,
        law: ForceLaw::Exact,
        c_d: 0.0,
        damper_law: DamperLaw::Linear,
        c_q: 0.0,
        rebound_factor: 1.0,
    };

    pub fn params(&self) -> StrokeParams {
        StrokeParams {
            a: self.a,
            b: self.b,
            l0: self.l0,
            law: self.law,
            c_d: self.c_d,
            damper_law: self.damper_law,
            c_q: self.c_q,
            rebound_factor: self.rebound_factor,
            ..StrokeParams::NOMINAL
        }
    }

    /// The model core's gear of these parameters.
    pub fn gear(&self) -> StrokeGear {
        StrokeGear::new(self.params()).expect("valid parameters")
    }

    /// An instance with these parameters, not yet initialized.
    pub fn set_on(&self, f: &Fmu) {
        for (var, value) in [
            (Var::A, self.a),
            (Var::B, self.b),
            (Var::L0, self.l0),
            (Var::CD, self.c_d),
            (Var::CQ, self.c_q),
            (Var::ReboundFactor, self.rebound_factor),
        ] {
            assert_eq!(f.set(var, value), fmi2OK, "{var:?}");
        }
        assert_eq!(f.set_int(Var::ForceLaw, self.law.code()), fmi2OK);
        assert_eq!(f.set_int(Var::DamperLaw, self.damper_law.code()), fmi2OK);
    }

    /// A Co-Simulation instance with these parameters, initialized.
    pub fn cs(&self) -> Fmu {
        let f = Fmu::new();
        self.set_on(&f);
        assert_eq!(f.init(), fmi2OK, "{:?}", f.take_log());
        f
    }

    /// A Model Exchange instance with these parameters, initialized (in event mode).
    pub fn me(&self) -> Fmu {
        let f = Fmu::try_new("me", gear_stroke::vars::GUID, fmi2ModelExchange)
            .0
            .expect("Model Exchange is declared");
        self.set_on(&f);
        assert_eq!(f.init(), fmi2OK, "{:?}", f.take_log());
        f
    }
}

/// contact, snapThrough, bottomed as the host reads them.
pub fn flags(f: &Fmu) -> [bool; 3] {
    [Var::Contact, Var::SnapThrough, Var::Bottomed].map(|v| f.boolean(v))
}

/// The flags the event indicators imply: contact where stroke and W both are positive,
/// snapThrough and bottomed where theirs is.
pub fn flags_of(z: [f64; 4]) -> [bool; 3] {
    [z[0] > 0.0 && z[3] > 0.0, z[1] > 0.0, z[2] > 0.0]
}

pub fn event_indicators(f: &Fmu) -> [f64; 4] {
    let mut z = [f64::NAN; 4];
    let s = unsafe { fmi2GetEventIndicators(f.c, z.as_mut_ptr(), 4) };
    assert_eq!(s, fmi2OK, "{:?}", f.take_log());
    z
}

pub fn new_discrete_states(f: &Fmu) -> fmi2Status {
    let mut info: fmi2EventInfo = unsafe { std::mem::zeroed() };
    info.newDiscreteStatesNeeded = fmi2True;
    let s = unsafe { fmi2NewDiscreteStates(f.c, &mut info) };
    assert_eq!(info.newDiscreteStatesNeeded, fmi2False);
    assert_eq!(info.nextEventTimeDefined, fmi2False);
    assert_eq!(info.terminateSimulation, fmi2False);
    s
}
