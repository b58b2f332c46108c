//! Benchmarks of the stroke-driven gear on the nominal gear: one evaluation (the FMU step's
//! physics) and one set of partials (directional derivatives, not on the step path), over a
//! slow stroke sweep from touchdown to 90 % of the snap-through stroke and back.
//!
//! `cargo bench -p landing-gear-model --bench stroke` runs criterion. With `--steps N` it
//! instead makes N evaluations and prints their checksum, for instruction counts:
//! `valgrind --tool=callgrind <bench binary> --steps N` for two N, the difference over the
//! difference of N is the cost of one evaluation.
#![deny(unsafe_code)]
use criterion::Criterion;
use landing_gear_model::{StrokeGear, StrokeParams};
use std::hint::black_box;
use std::time::Duration;

const PERIOD: usize = 1000;

/// (stroke, strokeRate) of a cosine sweep with a period of PERIOD steps of 1e-4 s.
fn sweep(gear: &StrokeGear) -> Vec<(f64, f64)> {
    let amplitude = 0.45 * gear.stroke_at_capacity();
    let omega = 2.0 * std::f64::consts::PI / (PERIOD as f64 * 1e-4);
    (0..PERIOD)
        .map(|i| {
            let t = i as f64 * 1e-4;
            (
                amplitude * (1.0 - (omega * t).cos()),
                amplitude * omega * (omega * t).sin(),
            )
        })
        .collect()
}

fn steps(gear: &StrokeGear, inputs: &[(f64, f64)], n: usize) -> f64 {
    let mut checksum = 0.0;
    for i in 0..n {
        let (x, v) = inputs[i % PERIOD];
        let out = gear.evaluate(black_box(x), black_box(v));
        // The six outputs the FMU benchmark reads.
        checksum += black_box(out.force)
            + black_box(out.stiffness)
            + black_box(out.damping)
            + black_box(out.spring_force)
            + black_box(out.beta)
            + black_box(out.theta3);
    }
    checksum
}

fn main() {
    let gear = StrokeGear::new(StrokeParams::NOMINAL).expect("the nominal gear is valid");
    let inputs = sweep(&gear);
    let args: Vec<String> = std::env::args().collect();
    if let Some(i) = args.iter().position(|a| a == "--steps") {
        let n = args
            .get(i + 1)
            .and_then(|s| s.parse().ok())
            .expect("--steps N");
        println!("{}", steps(&gear, &inputs, n));
        return;
    }
    let mut c = Criterion::default()
        .warm_up_time(Duration::from_millis(500))
        .measurement_time(Duration::from_secs(2))
        .sample_size(50)
        .configure_from_args();
    c.bench_function("stroke_evaluate", |b| {
        let mut i = 0;
        b.iter(|| {
            i = (i + 1) % PERIOD;
            let (x, v) = inputs[i];
            gear.evaluate(black_box(x), black_box(v))
        })
    });
    c.bench_function("stroke_partials", |b| {
        let mut i = 0;
        b.iter(|| {
            i = (i + 1) % PERIOD;
            let (x, v) = inputs[i];
            gear.partials(black_box(x), black_box(v))
        })
    });
    c.final_summary();
}
