//! 1 s of simulated time at default settings (target < 100 ms, one thread) and a
//! 5-checkpoint sweep with spectra (target < 1 s on 2 cores); FFT/harmonic extraction; 1 s of
//! the two-stage SpectraQuest train against 1 s of its first stage alone (target ≤ 2.5×).

use criterion::{Criterion, criterion_group, criterion_main};
use gearwear_core::dynamics::{DynamicsOptions, simulate, simulate_train};
use gearwear_core::pipeline::healthy_problem;
use gearwear_core::scenario::Scenario;
use gearwear_core::signal::spectrum::{Window, amplitude_spectrum, mesh_harmonics};
use std::hint::black_box;

fn dynamics(c: &mut Criterion) {
    let s = Scenario::default();
    let (_, p) = healthy_problem(&s).unwrap();
    let o = gearwear_core::timing::one_second(&s);
    c.bench_function("dynamics_1s_default", |b| {
        b.iter(|| simulate(black_box(&p), &o).unwrap())
    });
    // extended tooth contact off (docs/model.md §4.1): the ratio to the default above
    let mut off = s.clone();
    off.contact.extended = false;
    let (_, p_off) = healthy_problem(&off).unwrap();
    c.bench_function("dynamics_1s_without_extended_contact", |b| {
        b.iter(|| simulate(black_box(&p_off), &o).unwrap())
    });
    let no_split = DynamicsOptions {
        split_at_events: false,
        mesh_locked_step: false,
        ..o
    };
    c.bench_function("dynamics_1s_without_step_split", |b| {
        b.iter(|| simulate(black_box(&p), &no_split).unwrap())
    });
    let r = simulate(&p, &o).unwrap();
    c.bench_function("spectrum_hann_20k_samples", |b| {
        b.iter(|| amplitude_spectrum(black_box(&r.accel_gear_y), r.sample_rate_hz, Window::Hann))
    });
    c.bench_function("mesh_harmonics_1s", |b| {
        b.iter(|| mesh_harmonics(black_box(&r.accel_gear_y), &r.pinion_angle_rad, 19, 1024, 5))
    });
    // a gear train (docs/model.md §21): 1 s of the two-stage train and of its first stage
    // alone, same step and output rate
    let sq = Scenario::preset("spectraquest-2-stage").unwrap();
    let train = sq.validate_train().unwrap();
    let tp = train.healthy_problem().unwrap();
    let stage1 = train.stages()[0].healthy_problem().unwrap();
    let ot = gearwear_core::timing::one_second(train.stages()[0].scenario());
    c.bench_function("dynamics_1s_spectraquest_first_stage_alone", |b| {
        b.iter(|| simulate(black_box(&stage1), &ot).unwrap())
    });
    c.bench_function("dynamics_1s_spectraquest_train", |b| {
        b.iter(|| simulate_train(black_box(&tp), &ot).unwrap())
    });
    c.bench_function("sweep_5_checkpoints_default", |b| {
        b.iter(|| {
            gearwear_core::simulate_sweep(black_box(&s), &[0.0, 5e5, 1e6, 2e6, 3e6], None, None)
                .unwrap()
        })
    });
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(10);
    targets = dynamics
}
criterion_main!(benches);
