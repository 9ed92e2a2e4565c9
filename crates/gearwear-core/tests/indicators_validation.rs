//! Condition indicators and the signal decomposition against closed-form answers.

use gearwear_core::signal::indicators::{
    Na4Baseline, energy_ratio, fm0, kurtosis, normalised_moment, sideband_level_factor,
};
use gearwear_core::signal::tsa::{DecomposeSettings, decompose, mesh_harmonics, order_spectrum};
use rand_chacha::ChaCha8Rng;
use rand_core::SeedableRng;
use rand_distr::{Distribution, StandardNormal};
use std::f64::consts::TAU;

const Z: usize = 19;

/// Reproducible standard-normal samples (ChaCha8 stream, rand_distr's standard normal).
fn normal(seed: u64) -> impl FnMut() -> f64 {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    move || StandardNormal.sample(&mut rng)
}

/// Σ a_k sin(k θ_j + φ_k) over one revolution of n samples.
fn orders(n: usize, parts: &[(usize, f64, f64)]) -> Vec<f64> {
    (0..n)
        .map(|j| {
            let th = TAU * j as f64 / n as f64;
            parts
                .iter()
                .map(|&(k, a, ph)| a * (k as f64 * th + ph).sin())
                .sum()
        })
        .collect()
}

fn settings() -> DecomposeSettings {
    DecomposeSettings {
        mesh_order: Z,
        other_mesh_order: None,
        shaft_orders: 2,
        sideband_orders: 1,
    }
}

/// FM0 of a pure mesh tone A sin(zθ): peak-to-peak 2A over Σ P_h = A, so FM0 = 2 exactly; with
/// a second harmonic B sin(2zθ) in phase quadrature the peak-to-peak is found numerically
/// and FM0 = p2p/(A + B).
#[test]
fn fm0_of_mesh_tones() {
    let x = orders(1024, &[(Z, 0.7, 0.3)]);
    let o = order_spectrum(&x);
    let h = mesh_harmonics(&o, Z, 3);
    assert!((h[0] - 0.7).abs() < 1e-12 && h[1].abs() < 1e-12);
    assert!((fm0(&x, &h) - 2.0).abs() < 1e-4, "{}", fm0(&x, &h));
    let x = orders(1024, &[(Z, 1.0, 0.0), (2 * Z, 0.5, 1.0)]);
    let o = order_spectrum(&x);
    let h = mesh_harmonics(&o, Z, 3);
    let (lo, hi) = x
        .iter()
        .fold((1e9f64, -1e9f64), |(a, b), &v| (a.min(v), b.max(v)));
    assert!((fm0(&x, &h) - (hi - lo) / 1.5).abs() < 1e-9);
}

/// The decomposition takes out exactly the orders it should: regular = shaft orders 1–2, mesh
/// harmonics and first sidebands; residual = sidebands + other orders; difference = other
/// orders only (to round-off, 1e-12 of unit amplitudes).
#[test]
fn regular_residual_difference_split_the_orders() {
    let n = 1024;
    let shaft = [(1, 0.3, 0.1), (2, 0.2, 0.4)];
    let mesh = [(Z, 1.0, 0.0), (2 * Z, 0.4, 0.7), (3 * Z, 0.2, 1.1)];
    let side = [
        (Z - 1, 0.05, 0.2),
        (Z + 1, 0.07, 0.9),
        (2 * Z + 1, 0.03, 0.0),
    ];
    let other = [(5, 0.02, 0.3), (31, 0.04, 2.0), (3 * Z + 3, 0.01, 0.5)];
    let mut all = vec![];
    all.extend_from_slice(&shaft);
    all.extend_from_slice(&mesh);
    all.extend_from_slice(&side);
    all.extend_from_slice(&other);
    let x: Vec<f64> = orders(n, &all).iter().map(|v| v + 2.5).collect(); // with a mean
    let d = decompose(&x, &settings()).unwrap();
    let close = |a: &[f64], b: &[f64]| a.iter().zip(b).all(|(p, q)| (p - q).abs() < 1e-12);
    let mut reg = vec![];
    reg.extend_from_slice(&shaft);
    reg.extend_from_slice(&mesh);
    reg.extend_from_slice(&side);
    assert!(close(&d.regular, &orders(n, &reg)));
    let mut res = vec![];
    res.extend_from_slice(&side);
    res.extend_from_slice(&other);
    assert!(close(&d.residual, &orders(n, &res)));
    assert!(close(&d.difference, &orders(n, &other)));
    assert!(
        decompose(
            &x,
            &DecomposeSettings {
                mesh_order: 600,
                ..settings()
            }
        )
        .is_err()
    );
}

/// Energy ratio RMS(d)/RMS(y) and sideband level factor (A_{z−1}+A_{z+1})/RMS(x) of signals
/// built from known orders: exact to round-off.
#[test]
fn energy_ratio_and_sideband_level_closed_form() {
    let n = 1024;
    let (a, s, b) = (1.0, 0.1, 0.05);
    let x = orders(
        n,
        &[(Z, a, 0.0), (Z - 1, s, 0.3), (Z + 1, s, 1.3), (7, b, 0.0)],
    );
    let d = decompose(&x, &settings()).unwrap();
    let er = energy_ratio(&d.difference, &d.regular);
    let expect = b / (a * a + 2.0 * s * s).sqrt();
    assert!((er - expect).abs() < 1e-12, "{er} vs {expect}");
    let o = order_spectrum(&x);
    let slf = sideband_level_factor(&x, &o, Z);
    let rms = ((a * a + 2.0 * s * s + b * b) / 2.0).sqrt();
    assert!((slf - 2.0 * s / rms).abs() < 1e-12, "{slf}");
}

/// Normalised moments of Gaussian noise: FM4 = 3, M6A = 15, M8A = 105 (moments of the normal
/// distribution). With 2^18 samples the sampling spread is ≈ 0.3 %, 1 %, 3 % of those; the
/// tolerances are 3 %, 8 %, 20 %. A sine gives 1.5, 2.5, 35/8 exactly (moments of a sine).
#[test]
fn fm4_m6a_m8a_of_noise_and_sine() {
    let mut g = normal(99);
    let x: Vec<f64> = (0..1 << 18).map(|_| g()).collect();
    let (m4, m6, m8) = (
        normalised_moment(&x, 4),
        normalised_moment(&x, 6),
        normalised_moment(&x, 8),
    );
    assert!((m4 / 3.0 - 1.0).abs() < 0.03, "FM4 {m4}");
    assert!((m6 / 15.0 - 1.0).abs() < 0.08, "M6A {m6}");
    assert!((m8 / 105.0 - 1.0).abs() < 0.2, "M8A {m8}");
    let s = orders(4096, &[(3, 1.0, 0.0)]);
    assert!((kurtosis(&s) - 1.5).abs() < 1e-12);
    assert!((normalised_moment(&s, 6) - 2.5).abs() < 1e-12);
    assert!((normalised_moment(&s, 8) - 35.0 / 8.0).abs() < 1e-12);
}

/// NA4 over a sequence of records: ≈ 3 while the gear is healthy (Gaussian residual), then
/// rising record by record as a localised fault (a short impulse once per revolution) grows,
/// because its variance is judged against the healthy baseline.
#[test]
fn na4_rises_with_a_growing_fault() {
    let n = 4096;
    let mut g = normal(5);
    let mut base = Na4Baseline::new();
    let mut values = vec![];
    let faults = [0.0, 0.0, 0.0, 0.0, 4.0, 8.0, 12.0, 16.0];
    for &f in &faults {
        let tsa: Vec<f64> = (0..n)
            .map(|j| {
                let d = j as f64 - 1000.0;
                (Z as f64 * TAU * j as f64 / n as f64).sin()
                    + 0.1 * g()
                    + 0.1 * f * (-(d * d) / 18.0).exp()
            })
            .collect();
        let parts = decompose(&tsa, &settings()).unwrap();
        values.push(base.push(&parts.residual));
    }
    assert_eq!(base.records(), faults.len());
    for v in &values[..4] {
        assert!((v - 3.0).abs() < 0.4, "healthy NA4 {v}: {values:?}");
    }
    for w in values[3..].windows(2) {
        assert!(w[1] > w[0], "NA4 must rise with the fault: {values:?}");
    }
    assert!(values[7] > 3.0 * values[0], "{values:?}");
}
