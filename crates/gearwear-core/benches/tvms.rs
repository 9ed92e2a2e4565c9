//! TVMS of one state (issue target: < 1 ms at 400 points, native release).

use criterion::{Criterion, criterion_group, criterion_main};
use gearwear_core::geometry::{FlankWear, GearPair};
use gearwear_core::scenario::Scenario;
use gearwear_core::stiffness::{TvmsOptions, mesh_stiffness};
use std::hint::black_box;

fn tvms(c: &mut Criterion) {
    let s = Scenario::default();
    let pair = GearPair::new(&s.gear);
    let none = FlankWear::none();
    let opts = TvmsOptions::default();
    c.bench_function("tvms_default_400_points", |b| {
        b.iter(|| mesh_stiffness(black_box(&pair), &s.material, &none, &none, &opts).unwrap())
    });
    let worn = FlankWear {
        roll: (0..=100).map(|i| i as f64 * 0.006).collect(),
        depth_m: (0..=100).map(|i| 2e-7 * i as f64).collect(),
    };
    c.bench_function("tvms_worn_400_points", |b| {
        b.iter(|| mesh_stiffness(black_box(&pair), &s.material, &worn, &worn, &opts).unwrap())
    });
    c.bench_function("stiffness_report_default", |b| {
        b.iter(|| gearwear_core::stiffness_report(black_box(&s)).unwrap())
    });
}

criterion_group!(benches, tvms);
criterion_main!(benches);
