//! Static model of the four-bar landing gear of Son, Adipta & Bur (Int. J. Technology, 2019).
//!
//! Joint C sits at the origin, y up; links DE and BF stay parallel at angle alpha to the
//! horizontal, BC and AD at beta = pi - alpha, and the coil spring is the diagonal DB. A vertical
//! load between the upper pin E (main mass) and the lower pin F (wheel) flattens the links,
//! stretches the spring and lowers the gear until the snap-through peak, past which there is no
//! stable equilibrium. See `docs/model.md` for the derivation.
//!
//! [`Gear`] is driven by the load (it returns the deflection); [`StrokeGear`] is the same linkage
//! driven by the stroke (it returns the force, for an airframe model), and [`DropRig`] is the
//! smallest airframe for it, a mass in a drop test. [`RollingWheel`] is the wheel under the gear:
//! its spin-up at touchdown, the drag and the side force it gives the airframe.
//! [`Members`] gives the loads in every link
//! and pin from their free bodies.
//!
//! Pure safe Rust, no panics: invalid parameters and non-finite loads are errors.

#![forbid(unsafe_code)]

mod atan;
mod damper;
mod gear;
mod geometry;
mod loads;
mod params;
mod predictor;
mod rig;
mod sensitivity;
mod stroke;
mod wheel;

pub use damper::{DamperLaw, MAX_REBOUND_FACTOR};
pub use gear::{Gear, Limit, Solution, SolveError, State, Warm, ALPHA_TOLERANCE};
pub use geometry::{Joints, Kinematics};
pub use loads::{MemberCache, MemberLoads, Members};
pub use params::{ForceLaw, ParamError, Params};
pub use rig::{DropRig, RigDerivatives, RigOutputs, RigParams, RigState, Wheel, WheelState};
pub use sensitivity::{Partial, Rates, Sensitivities};
pub use stroke::{
    Regime, StrokeGear, StrokeIndicators, StrokeOutputs, StrokeParams, StrokePartial,
    StrokePartials,
};
pub use wheel::{
    RollingWheel, SpinDerivatives, SpinState, SpinStep, WheelInputs, WheelKnown, WheelOutputs,
    WheelParams, WheelPartials, MAX_TRIALS, STEP_TOLERANCE,
};
