//! The FMI 3.0 C API of FourBarLandingGear, in process (`common`).
mod common;

use common::{check_member_loads_declared, Fmu3, Kind3};
use fmi3::types::*;
use gear_load::vars::{Var, Variable};
use gear_load::GearLoad;
use landing_gear_model::{Gear, Members, Params};

fmi3_tests!(gear_load::GearLoad);

/// The member loads are Float64 outputs of the FMI 3.0 interface, at value references 23 to
/// 30, depending on mass and load, and read through fmi3GetFloat64 they are the free body of
/// the solved configuration under its spring force.
#[test]
fn the_member_loads_as_fmi3_outputs() {
    check_member_loads_declared(
        include_str!("../../../modelDescription/FourBarLandingGear.xml"),
        23,
        "7 8",
    );
    let f = Fmu3::<GearLoad>::initialized(Kind3::Cs);
    let gear = Gear::new(Params::NOMINAL).unwrap();
    let members = Members::new(0.2, 0.3);
    let vrs: Vec<u32> = (23..31).collect();
    let mut t = 0.0;
    for load in [0.0, 1000.0, 3000.0, 5000.0] {
        assert_eq!(f.set(Var::Load.info().vr, load), fmi3OK);
        assert_eq!(f.step(t, 0.01).0, fmi3OK);
        t += 0.01;
        let (s, values) = f.get(&vrs);
        assert_eq!(s, fmi3OK);
        let state = gear.solve(40.0 * 9.81 + load, None).unwrap().state;
        let expected = members.at(state.alpha, state.spring_force).to_array();
        for (mine, theirs) in values.iter().zip(expected) {
            assert!(
                (mine - theirs).abs() <= 1e-9 * theirs.abs().max(1.0),
                "{load}: {mine} vs {theirs}"
            );
        }
    }
}
