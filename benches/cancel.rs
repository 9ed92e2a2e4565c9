//! Cancellation latency of the app's background job (target ≤ 100 ms): the time from
//! `cancel` to the end of the worker thread, with the cancel pressed in the middle of a
//! checkpoint's dynamics (the longest unit of work), default scenario.

use criterion::{Criterion, criterion_group, criterion_main};
use gearwear::app::jobs::{Progress, WearJob};
use gearwear_core::Scenario;
use std::time::{Duration, Instant};

fn cancel(c: &mut Criterion) {
    let s = Scenario::default();
    let ctx = egui::Context::default();
    c.bench_function("cancel_during_dynamics", |b| {
        b.iter_custom(|iters| {
            let mut total = Duration::ZERO;
            for _ in 0..iters {
                let mut job = WearJob::start(&s, &ctx).unwrap();
                // wait for the dynamics stage, then 30 ms into a checkpoint
                while !matches!(job.poll_progress(), Some(Progress::Dynamics { .. })) {
                    std::thread::sleep(Duration::from_millis(1));
                }
                std::thread::sleep(Duration::from_millis(30));
                let t0 = Instant::now();
                job.cancel_and_join();
                total += t0.elapsed();
            }
            total
        })
    });
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(10).warm_up_time(Duration::from_millis(500)).measurement_time(Duration::from_secs(3));
    targets = cancel
}
criterion_main!(benches);
