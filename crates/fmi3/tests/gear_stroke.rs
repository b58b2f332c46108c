//! The FMI 3.0 C API of FourBarLandingGearStroke, in process (`common`).
mod common;

use common::{Fmu3, Kind3};
use fmi3::types::*;
use gear_stroke::vars::{Var, Variable};
use gear_stroke::GearStroke;
use landing_gear_md::fmi3::render_fmi3;
use landing_gear_model::{StrokeGear, StrokeParams};

fmi3_tests!(gear_stroke::GearStroke);

const MEMBERS: [&str; 8] = [
    "axialForceBC",
    "axialForceAD",
    "pinForceA",
    "pinForceB",
    "pinForceC",
    "pinForceD",
    "bendingMomentDE",
    "bendingMomentBF",
];

/// The member loads are Float64 outputs of the FMI 3.0 interface, at value references 28 to
/// 35, depending on stroke and strokeRate, and read through fmi3GetFloat64 they are the model
/// core's free body at the stroke.
#[test]
fn the_member_loads_as_fmi3_outputs() {
    let xml = render_fmi3(include_str!(
        "../../../modelDescription/FourBarLandingGearStroke.xml"
    ))
    .unwrap();
    for (i, name) in MEMBERS.iter().enumerate() {
        let unit = if i >= 6 { "N.m" } else { "N" };
        let declared = format!("<Float64 name=\"{name}\" valueReference=\"{}\"", 28 + i);
        let at = xml.find(&declared).unwrap_or_else(|| panic!("{declared}"));
        let end = at + xml[at..].find("/>").unwrap();
        let element = &xml[at..end];
        assert!(element.contains("causality=\"output\""), "{element}");
        assert!(element.contains(&format!("unit=\"{unit}\"")), "{element}");
        let output = format!("<Output valueReference=\"{}\" dependencies=\"8 9\"", 28 + i);
        assert!(xml.contains(&output), "{output}");
    }
    let f = Fmu3::<GearStroke>::initialized(Kind3::Cs);
    let gear = StrokeGear::new(StrokeParams::NOMINAL).unwrap();
    let vrs: Vec<u32> = (28..36).collect();
    let mut t = 0.0;
    for (x, rate) in [(0.05, 0.0), (0.2, 0.0), (0.6, 0.0), (-0.01, 0.0)] {
        assert_eq!(f.set(Var::Stroke.info().vr, x), fmi3OK);
        assert_eq!(f.set(Var::StrokeRate.info().vr, rate), fmi3OK);
        assert_eq!(f.step(t, 1e-3).0, fmi3OK);
        t += 1e-3;
        let (s, values) = f.get(&vrs);
        assert_eq!(s, fmi3OK);
        let o = gear.evaluate(x, rate);
        assert_eq!(values, gear.member_loads(x, &o).to_array(), "x = {x}");
    }
}
