//! Wear 0 → 3·10⁶ revolutions with 5 checkpoints, default preset (target < 50 ms).

use criterion::{Criterion, criterion_group, criterion_main};
use gearwear_core::geometry::GearPair;
use gearwear_core::scenario::Scenario;
use gearwear_core::wear::WearSimulation;
use std::hint::black_box;

fn wear(c: &mut Criterion) {
    let s = Scenario::default();
    let pair = GearPair::new(&s.gear);
    let revs = [0.0, 5e5, 1e6, 2e6, 3e6];
    c.bench_function("wear_default_3e6_5_checkpoints", |b| {
        b.iter(|| WearSimulation::run(black_box(&pair), &s, &revs).unwrap())
    });
    let app: Vec<f64> = (0..=10).map(|i| 3e5 * i as f64).collect();
    c.bench_function("wear_default_3e6_11_checkpoints_app", |b| {
        b.iter(|| WearSimulation::run(black_box(&pair), &s, &app).unwrap())
    });
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(20);
    targets = wear
}
criterion_main!(benches);
