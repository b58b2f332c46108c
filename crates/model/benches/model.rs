//! criterion benchmarks of the model core on the nominal gear (Table 1 of the paper):
//! one kinematics evaluation, one load-law evaluation, a cold equilibrium solve and a warm one
//! (warm-started from the equilibrium of the previous step of a slow sweep, as the FMU does).
//!
//! `cargo bench -p landing-gear-model` (scripts/bench runs it and tabulates the medians).
#![deny(unsafe_code)]
use criterion::{criterion_group, criterion_main, Criterion};
use landing_gear_model::{Gear, Params};
use std::hint::black_box;
use std::time::Duration;

/// Loads of a slow cosine sweep from 0 to 0.9 x capacity, as in the FMU benchmark.
fn sweep(gear: &Gear, n: usize) -> Vec<f64> {
    (0..n)
        .map(|i| {
            let phase = 2.0 * std::f64::consts::PI * i as f64 / n as f64;
            0.45 * gear.capacity() * (1.0 - phase.cos())
        })
        .collect()
}

fn benches(c: &mut Criterion) {
    let gear = Gear::new(Params::NOMINAL).expect("the nominal gear is valid");
    let loads = sweep(&gear, 1000);
    let alphas: Vec<f64> = loads
        .iter()
        .map(|&w| gear.solve(w, None).expect("finite load").state.alpha)
        .collect();
    let n = loads.len();

    c.bench_function("kinematics", |b| {
        let mut i = 0;
        b.iter(|| {
            i = (i + 1) % n;
            gear.kinematics(black_box(alphas[i]))
        })
    });
    c.bench_function("load_law", |b| {
        let mut i = 0;
        b.iter(|| {
            i = (i + 1) % n;
            gear.load_at(black_box(alphas[i]))
        })
    });
    c.bench_function("solve_cold", |b| {
        let mut i = 0;
        b.iter(|| {
            i = (i + 1) % n;
            gear.solve(black_box(loads[i]), None)
        })
    });
    // Warm: the load of step i with the equilibrium of step i - 1 as the start.
    c.bench_function("solve_warm", |b| {
        let mut i = 0;
        b.iter(|| {
            i = (i + 1) % n;
            let previous = alphas[(i + n - 1) % n];
            gear.solve(black_box(loads[i]), Some(black_box(previous)))
        })
    });
}

criterion_group! {
    name = model;
    config = Criterion::default()
        .warm_up_time(Duration::from_millis(500))
        .measurement_time(Duration::from_secs(2))
        .sample_size(50);
    targets = benches
}
criterion_main!(model);
