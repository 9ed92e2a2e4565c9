//! TSA of 60 s at 50 kHz (3 M samples) with a raw tach (target < 200 ms), and the CSV loader on
//! a 100 MB recording (target ≥ 100 MB/s).

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use gearwear::core::recording::{CsvLayout, Recording, read_csv};
use gearwear::core::tsa::Interpolation;
use gearwear::core::tsa_report::{TsaSettings, analyse};
use std::f64::consts::TAU;
use std::hint::black_box;

/// 60 s at 50 kHz: mesh order 19 and its harmonics on a shaft at 25 rev/s ± 2 %, noise, and a
/// once-per-rev square-wave tach.
fn recording() -> Recording {
    let fs = 50_000.0;
    let n = 3_000_000;
    let mut seed = 0x9e37_79b9_7f4a_7c15u64;
    let mut noise = move || {
        seed ^= seed << 13;
        seed ^= seed >> 7;
        seed ^= seed << 17;
        (seed >> 11) as f64 / (1u64 << 53) as f64 - 0.5
    };
    let phase = |t: f64| 25.0 * t + 0.02 * 25.0 / (TAU * 0.7) * (1.0 - (TAU * 0.7 * t).cos());
    let mut vib = Vec::with_capacity(n);
    let mut tach = Vec::with_capacity(n);
    for i in 0..n {
        let t = i as f64 / fs;
        let ph = phase(t);
        vib.push((TAU * 19.0 * ph).sin() + 0.4 * (TAU * 38.0 * ph + 1.0).sin() + 0.5 * noise());
        tach.push(if ph.fract() < 0.5 { 5.0 } else { 0.0 });
    }
    Recording {
        sample_rate: fs,
        vibration: vib,
        tach: Some(tach),
    }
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
