//! The exported C functions called in-process, as a host calls them: the
//! instantiation, the initial values, the parameter checks and their messages,
//! and the outputs against formulas written here.
mod common;

use common::{friction, wheel_with, Fmu};
use landing_wheel::export::*;
use landing_wheel::types::*;
use landing_wheel::vars::{Start, Var, GUID, VARIABLES};

#[test]
fn instantiate_refuses_what_it_cannot_run_and_says_why() {
    fmi_testing::check_instantiation::<landing_wheel::LandingWheel>();
}

#[test]
fn the_defaults_are_a_wheel_at_rest_touching_down_at_20_m_s() {
    let f = Fmu::initialized();
    for v in VARIABLES {
        if let Start::Real(x) = v.start {
            assert_eq!(f.get(v.var), x, "{}", v.name);
        }
    }
    assert_eq!((f.get(Var::Spin), f.get(Var::Slip)), (0.0, -1.0));
    // At rest on ground moving at 20 m/s: the slip is -1, the drag nearly μ_max F_z, rearward.
    let load = 196.2;
    let drag = load * friction(0.8, 8.0, -1.0);
    assert!((f.get(Var::DragForce) - drag).abs() <= 1e-12 * load);
    assert!(f.get(Var::DragForce) < -0.79 * load);
    assert_eq!(f.get(Var::SideForce), 0.0);
    assert_eq!(f.get(Var::DragImpulse), 0.0);
    // I dω/dt = −F_x r: the spin-up's acceleration.
    assert!((f.get(Var::DerOmega) + drag * 0.1 / 4e-3).abs() <= 1e-12 * 4e3);
}

/// The states start at initialSpin and 0 from instantiation on, and move with initialSpin
/// when it is set in initialization mode.
#[test]
fn the_states_start_right_in_initialization_mode_and_after() {
    let f = Fmu::new();
    assert_eq!(f.set(Var::InitialSpin, 150.0), fmi2OK);
    unsafe {
        assert_eq!(fmi2SetupExperiment(f.c, 0, 0.0, 0.0, 0, 0.0), fmi2OK);
        assert_eq!(fmi2EnterInitializationMode(f.c), fmi2OK);
    }
    assert_eq!(f.get(Var::Spin), 150.0);
    assert_eq!(f.set(Var::InitialSpin, 200.0), fmi2OK);
    assert_eq!((f.get(Var::Omega), f.get(Var::Impulse)), (200.0, 0.0));
    assert_eq!(
        f.get(Var::Slip),
        0.0,
        "200 rad/s on a 0.1 m wheel is 20 m/s: rolling"
    );
    assert_eq!(f.get(Var::DragForce), 0.0);
    assert_eq!(unsafe { fmi2ExitInitializationMode(f.c) }, fmi2OK);
    assert_eq!(f.get(Var::Spin), 200.0);

    let f = Fmu::try_new("me", GUID, fmi2ModelExchange).0.unwrap();
    assert_eq!(f.set(Var::InitialSpin, 50.0), fmi2OK);
    assert_eq!(f.init(), fmi2OK);
    assert_eq!(common::states(&f), [50.0, 0.0]);
}

#[test]
fn invalid_parameters_are_refused_with_the_rule_and_change_nothing() {
    let cases: [(Var, f64, &str); 11] = [
        (
            Var::Inertia,
            0.0,
            "inertia = 0 kg.m2 is below its minimum 2.2250738585072014e-308: it must be positive",
        ),
        (
            Var::RollingRadius,
            -0.1,
            "rollingRadius = -0.1 m is below its minimum 2.2250738585072014e-308: it must be positive",
        ),
        (
            Var::FrictionMax,
            0.0,
            "frictionMax = 0 is below its minimum 2.2250738585072014e-308: it must be positive",
        ),
        (
            Var::SlipStiffness,
            -8.0,
            "slipStiffness = -8 is below its minimum 2.2250738585072014e-308: it must be positive",
        ),
        (
            Var::CorneringStiffness,
            0.0,
            "corneringStiffness = 0 1/rad is below its minimum 2.2250738585072014e-308: it must be positive",
        ),
        (
            Var::SlipSpeedFloor,
            0.0,
            "slipSpeedFloor = 0 m/s is below its minimum 2.2250738585072014e-308: it must be positive",
        ),
        (
            Var::BearingDamping,
            -1e-3,
            "bearingDamping = -0.001 N.m.s/rad is below its minimum 0",
        ),
        (
            Var::InitialSpin,
            -10.0,
            "initialSpin = -10 rad/s is below its minimum 0",
        ),
        (
            Var::VerticalLoad,
            f64::NAN,
            "verticalLoad = NaN is not a finite number",
        ),
        (
            Var::ForwardSpeed,
            f64::INFINITY,
            "forwardSpeed = inf is not a finite number",
        ),
        (Var::DragForce, 1.0, "dragForce is an output and cannot be set"),
    ];
    for (var, value, words) in cases {
        let f = Fmu::new();
        assert_eq!(f.set(var, value), fmi2Error, "{var:?} = {value}");
        let m = f.last();
        assert!(m.raw.contains(words), "{words}: {}", m.raw);
        assert_eq!(m.category, "logStatusError");
    }
    // Refused: the value before stays (readable in the Error state).
    let f = Fmu::initialized();
    assert_eq!(f.set(Var::VerticalLoad, 300.0), fmi2OK);
    assert_eq!(f.set(Var::VerticalLoad, f64::NAN), fmi2Error);
    assert_eq!(f.get(Var::VerticalLoad), 300.0);
}

#[test]
fn values_whose_outputs_would_overflow_are_refused() {
    // Legal one by one, but dω/dt = −F_x r / I overflows.
    let f = wheel_with(&[(Var::Inertia, 1e-300)]);
    assert_eq!(f.set(Var::VerticalLoad, 1e10), fmi2Error);
    let m = f.last();
    assert!(
        m.raw
            .contains("verticalLoad = 1e10 is out of range: it would make der(omega) = inf"),
        "{}",
        m.raw
    );
    assert_eq!(f.get(Var::VerticalLoad), 196.2);
    let f = Fmu::new();
    assert_eq!(
        f.set(Var::InitialSpin, 1e308),
        fmi2OK,
        "rim speed 1e307 m/s"
    );
    assert_eq!(
        f.set(Var::RollingRadius, 10.0),
        fmi2Error,
        "ω r overflows in the slip"
    );
    assert!(f.last().raw.contains("slip = inf"), "{}", f.last().raw);
}

#[test]
fn fixed_parameters_are_refused_after_initialization() {
    for var in [
        Var::Inertia,
        Var::RollingRadius,
        Var::FrictionMax,
        Var::SlipStiffness,
        Var::CorneringStiffness,
        Var::SlipSpeedFloor,
        Var::BearingDamping,
        Var::InitialSpin,
    ] {
        let f = Fmu::initialized();
        assert_eq!(f.set(var, 1.0), fmi2Error, "{var:?}");
        assert!(f.last().raw.contains("is a fixed parameter"), "{var:?}");
    }
    let f = Fmu::initialized();
    assert_eq!(f.set(Var::Omega, 1.0), fmi2Error);
    assert!(f
        .last()
        .raw
        .contains("omega is a local variable and cannot be set"));
}

/// The outputs as docs/model.md writes them, computed here from the inputs and the spin.
#[test]
fn the_outputs_follow_their_definitions() {
    let (i, r, mu, k, c, v_eps) = (5e-3, 0.12, 0.7, 12.0, 6.0, 0.3);
    let f = wheel_with(&[
        (Var::Inertia, i),
        (Var::RollingRadius, r),
        (Var::FrictionMax, mu),
        (Var::SlipStiffness, k),
        (Var::CorneringStiffness, c),
        (Var::SlipSpeedFloor, v_eps),
        (Var::InitialSpin, 90.0),
    ]);
    for (load, v_x, v_y) in [
        (250.0, 15.0, 1.0),
        (80.0, -4.0, -2.0),
        (400.0, 0.1, 0.5),
        (0.0, 15.0, 1.0),
        (-30.0, 15.0, 1.0),
    ] {
        assert_eq!(f.set(Var::VerticalLoad, load), fmi2OK);
        assert_eq!(f.set(Var::ForwardSpeed, v_x), fmi2OK);
        assert_eq!(f.set(Var::SideSpeed, v_y), fmi2OK);
        let kappa = (90.0 * r - v_x) / f64::max(v_x.abs(), v_eps);
        let psi = f64::atan2(v_y, v_x.abs());
        let pressing = load.max(0.0);
        let drag = pressing * friction(mu, k, kappa);
        let side = -pressing * friction(mu, c, psi);
        let close = |a: f64, b: f64| (a - b).abs() <= 1e-13 * b.abs().max(1.0);
        assert!(close(f.get(Var::Slip), kappa), "{load} {v_x}");
        assert!(close(f.get(Var::SlipAngle), psi));
        assert!(close(f.get(Var::DragForce), drag));
        assert!(close(f.get(Var::SideForce), side));
        assert!(close(f.get(Var::DerOmega), -drag * r / i));
        assert!(close(f.get(Var::DerImpulse), drag));
        assert!(f.get(Var::DragForce).abs() <= mu * pressing);
        assert!(f.get(Var::SideForce).abs() <= mu * pressing);
    }
}

#[test]
fn a_step_that_overflows_is_refused_and_keeps_the_states() {
    // A wheel of 1e300 kg m² at rest on ground at 1e10 m/s under 1e308 N: every value is
    // finite, but the drag impulse grows by μ_max F_z = 0.8e308 N s every second.
    let f = wheel_with(&[
        (Var::Inertia, 1e300),
        (Var::VerticalLoad, 1e308),
        (Var::ForwardSpeed, 1e10),
    ]);
    let omega = f.get(Var::Omega);
    assert_eq!(f.step(0.0, 10.0), fmi2Error);
    let m = f.last();
    assert!(
        m.raw.contains("overflows: impulse would be -inf"),
        "{}",
        m.raw
    );
    assert_eq!(f.get(Var::Omega), omega, "states unchanged");
    assert_eq!(f.get(Var::DragImpulse), 0.0);
}

/// fmi2DoStep's arguments and variable steps, states, NULL and foreign instances,
/// value references, status queries, debug logging: the layer's, for this FMU.
#[test]
fn the_layers_call_checks_hold() {
    fmi_testing::check_calls::<landing_wheel::LandingWheel>();
}
