//! TSA of 60 s at 50 kHz (3 M samples) with a raw tach (target < 200 ms), and the CSV loader on
//! a 100 MB recording (target ≥ 100 MB/s).

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use gearwear_core::io::recording::{CsvLayout, Recording, read_csv};
use gearwear_core::signal::report::{TsaSettings, analyse};
use gearwear_core::signal::tsa::Interpolation;
use std::hint::black_box;

/// 60 s at 50 kHz (the shared workload of `gearwear_core::timing`).
fn recording() -> Recording {
    gearwear_core::timing::synthetic_recording(60.0)
}

fn tsa(c: &mut Criterion) {
    let rec = recording();
    for (name, how) in [
        ("tsa_3M_samples_cubic", Interpolation::Cubic),
        ("tsa_3M_samples_linear", Interpolation::Linear),
        ("tsa_3M_samples_sinc", Interpolation::Sinc),
    ] {
        let set = TsaSettings {
            teeth: 19,
            interpolation: how,
            ..TsaSettings::default()
        };
        c.bench_function(name, |b| {
            b.iter(|| analyse(black_box(&rec), None, &set, None).unwrap())
        });
    }
}

fn csv_loader(c: &mut Criterion) {
    // ≈ 100 MB of `time,vibration,tach` rows as a rig would write them
    let mut text = String::with_capacity(105_000_000);
    text.push_str("time_s,vibration,tach_v\n");
    let mut i = 0usize;
    while text.len() < 100_000_000 {
        let t = i as f64 / 50_000.0;
        let v = (t * 2984.5).sin() * 3.217_654_3 + (t * 77.0).cos() * 0.5;
        let k = if (t * 25.0).fract() < 0.5 { 5.0 } else { 0.0 };
        text.push_str(&format!("{t},{v},{k}\n"));
        i += 1;
    }
    let bytes = text.into_bytes();
    let layout = CsvLayout {
        time_col: Some(0),
        vib_col: 1,
        tach_col: Some(2),
        sample_rate: None,
    };
    let mut g = c.benchmark_group("csv_loader");
    g.throughput(Throughput::Bytes(bytes.len() as u64));
    g.sample_size(10);
    g.bench_function("read_csv_100MB", |b| {
        b.iter(|| read_csv(black_box(&bytes[..]), &layout).unwrap())
    });
    g.finish();
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(10);
    targets = tsa, csv_loader
}
criterion_main!(benches);
