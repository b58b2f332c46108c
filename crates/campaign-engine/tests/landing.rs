//! The master on the packaged drop-test SSP (target/ssp/DropTest.ssp, built by
//! `cargo build --release` at the root) against the energy balance of an
//! undamped landing: it stores the mass's energy and gives it back, so the
//! first rebound ends with a lift-off at the touchdown speed and the carriage
//! rises v0² / (2 g (1 - λ)) above its touchdown point; the drop's work to the
//! largest stroke is m v0² / 2 + m g (1 - λ) x_max. The zero-order hold's
//! error is first order in the step: 1e-3 of these at 1e-5 s.

use campaign_engine::master::{Options, Stop, System};
use std::path::PathBuf;

fn ssp() -> PathBuf {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..");
    let path = root.join("target/ssp/DropTest.ssp");
    assert!(
        path.is_file(),
        "{} not found: run `cargo build --release` at the repository root first",
        path.display()
    );
    path
}

fn options(stop: Stop) -> Options {
    Options {
        stop_time: 2.4,
        step: 1e-5,
        stop,
        record: false,
        log_events: false,
    }
}

#[test]
fn the_first_rebound_of_an_undamped_drop_gives_the_energy_back() {
    let dir = std::env::temp_dir().join(format!("campaign-engine-landing-{}", std::process::id()));
    let mut system = System::open(&ssp(), &dir).expect("the SSP opens");
    let (m, g, lift, v0) = (40.0, 9.81, 0.667, 2.165);
    let params = [
        ("rig.mass", m),
        ("rig.sinkSpeed", v0),
        ("rig.liftFactor", lift),
    ];
    let members = ["gear.springForce", "gear.pinForceA"];
    let outcome = system.run_one(&params, &options(Stop::FirstRebound), &["rig.z"], &members);
    let landing = outcome.result.expect("the landing runs");
    let f = &landing.figures;
    // it stopped at the lift-off, its last recorded point
    assert_eq!(outcome.recorded[0].len(), landing.steps + 1);
    assert!(landing.steps < 240_000, "stopped before the stop time");
    assert!((f.duration - landing.steps as f64 * 1e-5).abs() < 1e-12);
    let close = |x: f64, want: f64, what: &str| {
        assert!((x / want - 1.0).abs() < 1e-3, "{what}: {x} against {want}");
    };
    close(f.carriage_lift_off_speed, v0, "lift-off speed");
    let descent = g * (1.0 - lift);
    close(
        f.carriage_bounce_height,
        v0 * v0 / (2.0 * descent),
        "bounce height",
    );
    let required = 0.5 * m * v0 * v0 + m * descent * f.max_stroke;
    close(f.drop_absorbed_energy, required, "the gear's work to x_max");
    close(
        f.max_descent,
        f.max_stroke,
        "the carriage's lowest point is the largest stroke",
    );
    // the rig's own load factors: F / (m g) and F / (m g) + λ at the peak
    close(
        f.peak_load_factor,
        f.peak_force / (m * g),
        "peak load factor",
    );
    close(
        f.inertia_load_factor,
        f.peak_force / (m * g) + lift,
        "inertia load factor",
    );
    // the spring is in tension and the pin carries load at the peak
    assert!(
        f.member_peaks[0] > 0.0 && f.member_peaks[1] > 0.0,
        "{:?}",
        f.member_peaks
    );
    assert!(!f.snap_through && !f.bottomed);

    // to the stop time: every step, and the mass lands again (the figures are then the
    // whole run's: the largest stroke no smaller)
    let full = system.run_one(&params, &options(Stop::Never), &[], &[]);
    let full = full.result.expect("the landing runs");
    assert_eq!(full.steps, 240_000);
    assert!(full.figures.max_stroke >= f.max_stroke);
    let _ = std::fs::remove_dir_all(&dir);
}
