//! Tach processing, time synchronous averaging and simple indicators against closed-form
//! answers.

use gearwear_core::signal::indicators::{crest_factor, kurtosis, rms};
use gearwear_core::signal::tsa::{
    Interpolation, PulsePhase, Resampling, pulse_times, synchronous_average,
};
use rand_chacha::ChaCha8Rng;
use rand_core::SeedableRng;
use rand_distr::{Distribution, StandardNormal};
use std::f64::consts::{PI, TAU};

/// Reproducible standard-normal samples (ChaCha8 stream, rand_distr's standard normal).
fn normal(seed: u64) -> impl FnMut() -> f64 {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    move || StandardNormal.sample(&mut rng)
}

/// Asynchronous noise in the average falls as 1/√M: with the resampling instants on the
/// samples (no interpolation smoothing), RMS(average)·√M/σ within 15 % of 1 at M = 4, 16, 64
/// (the RMS of 256 averaged points scatters by ≈ 1/√512 ≈ 4.4 %).
#[test]
fn noise_falls_as_one_over_sqrt_m() {
    let ns = 256;
    let rev_hz = 10.0;
    let fs = ns as f64 * rev_hz;
    let revs = 70;
    let mut g = normal(0x1234_5678_9abc_def1);
    let x: Vec<f64> = (0..revs * ns + 10).map(|_| g()).collect();
    let pulses: Vec<f64> = (0..=revs).map(|k| k as f64 / rev_hz).collect();
    for m in [4usize, 16, 64] {
        let r = synchronous_average(
            &x,
            fs,
            &pulses,
            1,
            ns,
            Some(m),
            Resampling::with(Interpolation::Linear),
        )
        .unwrap();
        assert_eq!(r.revolutions, m);
        let ratio = rms(&r.average) * (m as f64).sqrt();
        assert!((ratio - 1.0).abs() < 0.15, "M = {m}: {ratio}");
    }
}

/// Order amplitude of the averaged revolution: 2|X_order|/N_s.
fn order_amplitude(avg: &[f64], order: usize) -> f64 {
    let n = avg.len() as f64;
    let (mut re, mut im) = (0.0, 0.0);
    for (j, v) in avg.iter().enumerate() {
        let a = TAU * order as f64 * j as f64 / n;
        re += v * a.cos();
        im -= v * a.sin();
    }
    2.0 * (re * re + im * im).sqrt() / n
}

/// ±5 % sinusoidal speed fluctuation: averaging driven by the tach recovers the mesh order
/// (z = 19) within 2 %, while averaging at the nominal speed smears it.
#[test]
fn tach_driven_average_survives_speed_fluctuation() {
    let fs = 20_000.0;
    let f0 = 25.0; // nominal rev/s
    let z = 19;
    let fm = 1.3; // modulation frequency [Hz]
    let eps = 0.05 * f0 / fm; // phase amplitude in revolutions for ±5 % speed
    let phase = |t: f64| f0 * t + eps / TAU * (TAU * fm * t).sin(); // revolutions
    let n = (8.0 * fs) as usize;
    let x: Vec<f64> = (0..n)
        .map(|i| (TAU * z as f64 * phase(i as f64 / fs)).sin())
        .collect();
    // exact pulse times: phase(t) = k by Newton
    let mut pulses = Vec::new();
    let mut t = 0.0;
    for k in 0..190 {
        for _ in 0..30 {
            let d = f0 + eps * fm * (TAU * fm * t).cos();
            t -= (phase(t) - k as f64) / d;
        }
        pulses.push(t);
    }
    let ns = 1024;
    let r = synchronous_average(
        &x,
        fs,
        &pulses,
        1,
        ns,
        None,
        Resampling::with(Interpolation::Cubic),
    )
    .unwrap();
    let a = order_amplitude(&r.average, z);
    assert!((a - 1.0).abs() < 0.02, "tach-driven: {a}");
    let nominal: Vec<f64> = (0..190).map(|k| k as f64 / f0).collect();
    let rn = synchronous_average(
        &x,
        fs,
        &nominal,
        1,
        ns,
        None,
        Resampling::with(Interpolation::Cubic),
    )
    .unwrap();
    let an = order_amplitude(&rn.average, z);
    assert!(
        an < 0.5,
        "nominal-speed average should smear the mesh order: {an}"
    );
    assert!(a - an > 0.5);
}

/// A high order under a speed that changes within each revolution (1 % at 1 Hz on a 25 Hz
/// shaft, 50 kHz, once-per-revolution tach at the exact instants): with the phase cubic
/// through four pulses the average recovers order 380 within 0.5 % (the cubic's phase error,
/// ≈ (9/16)·h⁴·φ⁗/24 ≈ 4·10⁻⁷ revolutions, costs ≈ 0.01 %); with the phase linear between pulses
/// (late or early by up to Ω̇T²/8 ≈ 3·10⁻⁴ revolutions, 0.7 rad at order 380) it loses more
/// than 5 %. Analytic reference: the order's amplitude is 1.
#[test]
fn cubic_pulse_phase_keeps_high_orders_under_speed_change() {
    let fs = 50_000.0;
    let f0 = 25.0;
    let fm = 1.0;
    let eps = 0.01 * f0 / (TAU * fm); // phase amplitude [rev] for a ±1 % speed
    let phase = |t: f64| f0 * t - eps * (TAU * fm * t).cos(); // revolutions
    let order = 380.0;
    let n = (2.5 * fs) as usize;
    let x: Vec<f64> = (0..n)
        .map(|i| (TAU * order * phase(i as f64 / fs)).sin())
        .collect();
    let mut pulses = Vec::new();
    let mut t = 0.0;
    for k in 0..60 {
        let target = phase(0.0) + k as f64;
        for _ in 0..30 {
            let d = f0 + eps * TAU * fm * (TAU * fm * t).sin();
            t -= (phase(t) - target) / d;
        }
        pulses.push(t);
    }
    let amp = |pulse_phase: PulsePhase| {
        let how = Resampling {
            interpolation: Interpolation::Sinc,
            pulse_phase,
        };
        let r = synchronous_average(&x, fs, &pulses, 1, 4096, None, how).unwrap();
        order_amplitude(&r.average, 380)
    };
    let (cubic, linear) = (amp(PulsePhase::Cubic), amp(PulsePhase::Linear));
    eprintln!("order 380 under 1 % speed change: cubic phase {cubic}, linear {linear}");
    assert!((cubic - 1.0).abs() < 0.005, "cubic phase: {cubic}");
    assert!(linear < 0.95, "linear phase: {linear}");
}

/// A tach square wave with ragged (two-sample ramp) edges, noise and 3 pulses per revolution:
/// every pulse found, each within 0.1 samples of the true upper-threshold crossing (noise
/// 0.05 on a 2.5-per-sample ramp moves a crossing by about 0.02 samples).
#[test]
fn pulse_detection_counts_and_times_edges() {
    let fs = 10_000.0;
    let period = 0.0137; // s between pulses (not a whole number of samples)
    let n = 20_000;
    let mut g = normal(42);
    let level = |t: f64| {
        let ph = (t / period).fract();
        // rising ramp over 2 samples at ph = 0, falling at ph = 0.5
        let ramp = 2.0 / fs / period;
        if ph < ramp {
            5.0 * ph / ramp
        } else if ph < 0.5 {
            5.0
        } else if ph < 0.5 + ramp {
            5.0 * (1.0 - (ph - 0.5) / ramp)
        } else {
            0.0
        }
    };
    let tach: Vec<f64> = (0..n).map(|i| level(i as f64 / fs) + 0.05 * g()).collect();
    let p = pulse_times(&tach, fs, 1.0, 2.5).unwrap();
    // edges at t = k·period, k = 0, 1, … inside the record (the record starts low, armed)
    let expected = ((n - 1) as f64 / fs / period).floor() as usize + 1;
    assert_eq!(p.len(), expected, "count");
    let ramp_s = 2.0 / fs;
    for (k, t) in p.iter().enumerate() {
        let truth = k as f64 * period + 0.5 * ramp_s; // crossing of 2.5 on the ramp
        assert!(
            (t - truth).abs() < 0.05 / fs * 2.0,
            "pulse {k}: {t} vs {truth}"
        );
    }
    assert!(pulse_times(&tach, fs, 3.0, 2.0).is_err());
}

#[test]
fn indicators_of_signals_with_known_answers() {
    let sine: Vec<f64> = (0..10_000)
        .map(|i| (TAU * 7.0 * i as f64 / 10_000.0).sin())
        .collect();
    assert!((kurtosis(&sine) - 1.5).abs() < 1e-9);
    assert!((crest_factor(&sine) - 2f64.sqrt()).abs() < 1e-6);
    assert!((rms(&sine) - 0.5f64.sqrt()).abs() < 1e-12);
    let mut g = normal(7);
    let noise: Vec<f64> = (0..200_000).map(|_| g()).collect();
    // sampling spread of the kurtosis of 2e5 Gaussian samples ≈ √(24/n) ≈ 0.011
    assert!(
        (kurtosis(&noise) - 3.0).abs() < 0.05,
        "{}",
        kurtosis(&noise)
    );
    let _ = PI;
}

#[test]
fn bad_settings_are_errors() {
    let x = vec![0.0; 100];
    let linear = Resampling::with(Interpolation::Linear);
    // (sample rate, pulses, pulses per revolution): no ppr, one pulse, negative rate, unsorted
    for (fs, pulses, ppr) in [
        (100.0, &[0.1, 0.5][..], 0),
        (100.0, &[0.1][..], 1),
        (-1.0, &[0.1, 0.5][..], 1),
        (100.0, &[0.5, 0.1, 0.7][..], 1),
    ] {
        assert!(
            synchronous_average(&x, fs, pulses, ppr, 64, None, linear).is_err(),
            "fs {fs}, pulses {pulses:?}, ppr {ppr}"
        );
    }
}

/// Blocks of two revolutions: a component at shaft order ½ (a gear with twice the teeth on
/// the other shaft) cancels in a revolution-by-revolution average over an even number of
/// revolutions but is kept, at block order 1, when blocks of two revolutions are averaged;
/// the mesh order becomes 2z in block orders and keeps its amplitude.
#[test]
fn block_averaging_keeps_the_other_shafts_orders() {
    use gearwear_core::io::recording::Recording;
    use gearwear_core::signal::report::{TsaSettings, analyse};
    let fs = 10_240.0;
    let rev_hz = 10.0;
    let n = (40.0 / rev_hz * fs) as usize + 10;
    let x: Vec<f64> = (0..n)
        .map(|i| {
            let ph = rev_hz * i as f64 / fs;
            (TAU * 19.0 * ph).sin() + 0.5 * (TAU * 0.5 * ph + 0.3).sin()
        })
        .collect();
    let pulses: Vec<f64> = (0..=40).map(|k| k as f64 / rev_hz).collect();
    let rec = Recording {
        start_time: 0.0,
        sample_rate: fs,
        vibration: x,
        tach: None,
    };
    let one = analyse(
        &rec,
        Some(&pulses),
        &TsaSettings {
            teeth: 19,
            max_revolutions: Some(40),
            ..TsaSettings::default()
        },
        None,
    )
    .unwrap();
    let two = analyse(
        &rec,
        Some(&pulses),
        &TsaSettings {
            teeth: 19,
            block_revolutions: 2,
            ..TsaSettings::default()
        },
        None,
    )
    .unwrap();
    assert_eq!(two.block_revolutions, 2);
    assert_eq!(two.revolutions_averaged, 40);
    assert!(one.average.iter().all(|v| v.is_finite()));
    assert!(
        (one.mesh_harmonics[0] - 1.0).abs() < 1e-3,
        "{:?}",
        one.mesh_harmonics
    );
    assert!(
        one.orders[1].abs() < 1e-3,
        "order ½ must cancel per revolution: {}",
        one.orders[1]
    );
    assert!(
        (two.orders[1] - 0.5).abs() < 5e-3,
        "block order 1: {}",
        two.orders[1]
    );
    assert!(
        (two.mesh_harmonics[0] - 1.0).abs() < 1e-3,
        "{:?}",
        two.mesh_harmonics
    );
}

/// A synthetic record at 20 kHz: mesh harmonics 1–3 of a 19-tooth shaft at 25 rev/s, a strong
/// tooth-synchronous component at order 19·19 (9.0 kHz, 0.45 of the sample rate, where the
/// interpolation at the resampling instants is poor), a localised fault (a Gaussian burst of
/// the mesh period's width once per revolution when `fault`), white noise; the shaft speed
/// fluctuates by ±`eps` at 1.3 Hz. Returns the recording and its pulse times.
fn near_nyquist_record(eps: f64, fault: bool) -> (gearwear_core::signal::Recording, Vec<f64>) {
    let fs = 20_000.0;
    let f0 = 25.0;
    let fmod = 1.3;
    let amp = eps * f0 / fmod / TAU; // phase amplitude [rev] for ±eps speed
    let phase = |t: f64| f0 * t + amp * (TAU * fmod * t).sin();
    let n = (4.0 * fs) as usize;
    let mut g = normal(99);
    let x: Vec<f64> = (0..n)
        .map(|i| {
            let p = phase(i as f64 / fs);
            let a = TAU * p;
            let mut v = (19.0 * a).sin() + 0.6 * (38.0 * a).sin() + 0.3 * (57.0 * a).sin();
            v += 20.0 * (361.0 * a).sin();
            if fault {
                let d = (p - p.floor() - 0.3) * 19.0; // distance in tooth periods
                v += 3.0 * (-0.5 * (d / 0.15).powi(2)).exp();
            }
            v + 0.05 * g()
        })
        .collect();
    // pulse times: phase = k (Newton on the known phase)
    let revs = phase(n as f64 / fs).floor() as usize;
    let pulses: Vec<f64> = (1..revs)
        .map(|k| {
            let mut t = k as f64 / f0;
            for _ in 0..20 {
                let d = f0 + amp * TAU * fmod * (TAU * fmod * t).cos();
                t -= (phase(t) - k as f64) / d;
            }
            t
        })
        .collect();
    (
        gearwear_core::signal::Recording {
            start_time: 0.0,
            sample_rate: fs,
            vibration: x,
            tach: None,
        },
        pulses,
    )
}

/// With the band limit before resampling (docs/model.md §8.2), FM4 of a healthy record does
/// not depend on a 1 % speed fluctuation (within 25 %), and the indicators of a localised
/// fault are unchanged by it (FM4 within 10 %; measured healthy 3.04 / 2.99, fault 33.2 /
/// 33.2); without the band limit the near-Nyquist component's interpolation error dominates
/// the difference signal (FM4 1.50, a sine's 1.5) and moves with the fluctuation (2.18).
#[test]
fn band_limit_keeps_indicators_independent_of_speed_fluctuation() {
    use gearwear_core::signal::report::{TsaSettings, analyse};
    let fm4 = |eps: f64, fault: bool, band: Option<f64>| {
        let (rec, p) = near_nyquist_record(eps, fault);
        let set = TsaSettings {
            teeth: 19,
            samples_per_rev: Some(1024),
            band_limit: band,
            ..TsaSettings::default()
        };
        analyse(&rec, Some(&p), &set, None)
            .unwrap()
            .indicators
            .fm4
            .unwrap()
    };
    let on = Some(0.25);
    let (h0, h1) = (fm4(0.0, false, on), fm4(0.01, false, on));
    assert!((h1 / h0 - 1.0).abs() < 0.25, "healthy FM4 {h0} vs {h1}");
    let (f0, f1) = (fm4(0.0, true, on), fm4(0.01, true, on));
    assert!((f1 / f0 - 1.0).abs() < 0.10, "fault FM4 {f0} vs {f1}");
    assert!(f0 > 2.0 * h0, "the fault stands out: {f0} vs {h0}");
    let (u0, u1) = (fm4(0.0, false, None), fm4(0.01, false, None));
    assert!(
        (u1 / u0 - 1.0).abs() > 0.25,
        "without the band limit: {u0} vs {u1}"
    );
}

/// A record of mesh harmonics 1–3 (1, 0.4, 0.2) of a 19-tooth shaft at 25 rev/s whose speed
/// fluctuates by ±`eps` at 1.3 Hz, with white noise, at 20 kHz, and its true pulse times.
fn fluctuating_mesh(eps: f64) -> (Vec<f64>, Vec<f64>) {
    let fs = 20_000.0;
    let f0 = 25.0;
    let fmod = 1.3;
    let amp = eps * f0 / fmod / TAU;
    let phase = |t: f64| f0 * t + amp * (TAU * fmod * t).sin();
    let n = (8.0 * fs) as usize;
    let mut g = normal(7);
    let x = (0..n)
        .map(|i| {
            let a = TAU * phase(i as f64 / fs);
            (19.0 * a).sin() + 0.4 * (38.0 * a).sin() + 0.2 * (57.0 * a).sin() + 0.1 * g()
        })
        .collect();
    let revs = phase(n as f64 / fs).floor() as usize;
    let pulses = (1..revs)
        .map(|k| {
            let mut t = k as f64 / f0;
            for _ in 0..30 {
                t -= (phase(t) - k as f64) / (f0 + amp * TAU * fmod * (TAU * fmod * t).cos());
            }
            t
        })
        .collect();
    (x, pulses)
}

/// Without a tach (docs/model.md §8.3): the shaft angle from the phase of a mesh line in a
/// narrow band, seeded by the speed ridge, recovers the ±4 % case: with a pulse a tooth the
/// TSA's mesh orders 19, 38, 57 are within 1 % of 1, 0.4, 0.2 (the analytic amplitudes; a true
/// once-per-revolution tach with the cubic phase is within 3 %), while an average at the
/// nominal speed smears them; the estimate's mean speed is within 0.1 % of the truth; a speed
/// swinging ±60 % is refused with a message.
#[test]
fn tacholess_tsa_recovers_the_mesh_orders_and_refuses_a_sweep() {
    use gearwear_core::signal::tacholess::{TachoLess, tacholess_pulses};
    let fs = 20_000.0;
    let (x, truth) = fluctuating_mesh(0.04);
    let set = TachoLess::at_nominal(1500.0, 19);
    let e = tacholess_pulses(&x, fs, &set).unwrap();
    let p = &e.pulses;
    assert!(
        p.len() / 19 + 12 >= truth.len(),
        "{} pulses vs {} revolutions",
        p.len(),
        truth.len()
    );
    let true_mean = (truth.len() - 1) as f64 / (truth[truth.len() - 1] - truth[0]) * 60.0;
    assert!(
        (e.mean_rpm / true_mean - 1.0).abs() < 1e-3,
        "{} vs {true_mean}",
        e.mean_rpm
    );
    assert!(
        e.max_rpm > 1.03 * 1500.0 && e.min_rpm < 0.97 * 1500.0,
        "{e:?}"
    );
    let avg_with = |pulses: &[f64], ppr: usize, phase: PulsePhase| {
        let how = Resampling {
            interpolation: Interpolation::Cubic,
            pulse_phase: phase,
        };
        synchronous_average(&x, fs, pulses, ppr, 1024, None, how)
            .unwrap()
            .average
    };
    let avg = |pulses: &[f64], ppr: usize| avg_with(pulses, ppr, PulsePhase::Cubic);
    let est = avg(p, 19);
    // with a once-per-revolution tach the linear phase between pulses smears 3× by 5 %; the
    // cubic through four pulses keeps it within 3 %
    let tach = avg_with(&truth, 1, PulsePhase::Linear);
    assert!(order_amplitude(&tach, 57) < 0.97 * 0.2);
    let tach = avg(&truth, 1);
    assert!((order_amplitude(&tach, 57) / 0.2 - 1.0).abs() < 0.03);
    for (o, want) in [(19, 1.0), (38, 0.4), (57, 0.2)] {
        let a = order_amplitude(&est, o);
        assert!((a / want - 1.0).abs() < 0.01, "order {o}: {a} vs {want}");
    }
    let nominal: Vec<f64> = (1..195).map(|k| k as f64 / 25.0).collect();
    assert!(
        order_amplitude(&avg(&nominal, 1), 57) < 0.5 * 0.2,
        "nominal speed smears 3×"
    );
    let (sweep, _) = fluctuating_mesh(0.6);
    let e = tacholess_pulses(&sweep, fs, &set)
        .map(|p| p.pulses.len())
        .unwrap_err()
        .to_string();
    // the line is spread over ±60 %: no steady line stands out, or the ridge hits its range
    assert!(
        e.contains("speed may vary too much") || e.contains("speed varies too much"),
        "{e}"
    );
}

/// Without a mesh line the tacholess estimate refuses (white noise only: "no mesh line near
/// the nominal speed"), and a nominal speed 10 % off the truth (outside the ±3 % searched) is
/// refused rather than averaged at the wrong speed; a nominal 2 % off still finds the speed.
#[test]
fn tacholess_refuses_noise_and_a_wrong_nominal() {
    use gearwear_core::signal::tacholess::{TachoLess, tacholess_pulses};
    let fs = 20_000.0;
    let mut g = normal(11);
    let noise: Vec<f64> = (0..160_000).map(|_| g()).collect();
    let e = tacholess_pulses(&noise, fs, &TachoLess::at_nominal(1500.0, 19))
        .unwrap_err()
        .to_string();
    assert!(e.contains("no mesh line near the nominal"), "{e}");
    let (x, _) = fluctuating_mesh(0.0);
    let off = tacholess_pulses(&x, fs, &TachoLess::at_nominal(1650.0, 19));
    assert!(off.is_err(), "{off:?}");
    let near = tacholess_pulses(&x, fs, &TachoLess::at_nominal(1530.0, 19)).unwrap();
    assert!(
        (near.mean_rpm / 1500.0 - 1.0).abs() < 1e-4,
        "{}",
        near.mean_rpm
    );
}

/// A two-stage record (32:80) whose first mesh harmonic carries sidebands of the intermediate
/// shaft (±0.4 input orders, 0.8 of the carrier, asynchronous to the input shaft) over a slow
/// speed wander and noise: the TSA must give the mesh harmonics' own amplitudes (1, 0.8, 0.6:
/// the analytic reference; the sidebands average out). The automatic band (narrowed below
/// the sidebands) recovers 1×–3× within 1 %; a ±0.5-order band, which holds them, lets their
/// phase modulation into the angle: 1× looks coherent but 2× and 3× come out low.
#[test]
fn tacholess_band_excludes_another_shafts_sidebands() {
    use gearwear_core::signal::tacholess::{TachoLess, tacholess_pulses};
    let fs = 20_000.0;
    let f1 = 25.0;
    let (eps, fw) = (2e-4, 0.2);
    let phase = |t: f64| f1 * t - eps * f1 / (TAU * fw) * (TAU * fw * t).cos();
    let n = (10.0 * fs) as usize;
    let mut g = normal(5);
    let x: Vec<f64> = (0..n)
        .map(|i| {
            let th = TAU * phase(i as f64 / fs);
            (32.0 * th).cos()
                + 0.8 * (64.0 * th + 0.4).cos()
                + 0.6 * (96.0 * th + 1.1).cos()
                + 0.8 * (31.6 * th + 0.3).cos()
                + 0.8 * (32.4 * th + 1.9).cos()
                + 0.3 * g()
        })
        .collect();
    let train: gearwear_core::signal::train::GearTrain = "32:80".parse().unwrap();
    let amps = |band: Option<f64>, harmonic: Option<u32>| {
        let mut t = TachoLess::for_train(1500.0, train.clone(), 0, 0);
        t.band_orders = band;
        t.harmonic = harmonic;
        let e = tacholess_pulses(&x, fs, &t).unwrap();
        let how = Resampling {
            interpolation: Interpolation::Sinc,
            pulse_phase: PulsePhase::Cubic,
        };
        let avg = synchronous_average(&x, fs, &e.pulses, 32, 1024, None, how)
            .unwrap()
            .average;
        (
            [32, 64, 96].map(|o| order_amplitude(&avg, o)),
            e.band_orders,
        )
    };
    // left to itself the estimate follows 1× (the lowest harmonic within 6 dB of the best
    // score) in a band narrowed below the sidebands; the isolated 2× keeps the full ±0.5
    let (auto, band) = amps(None, None);
    assert!(band < 0.4, "automatic band {band} holds the sidebands");
    let (second, second_band) = amps(None, Some(2));
    assert!((second_band - 0.5).abs() < 1e-9, "{second_band}");
    for r in [auto, second] {
        for (a, want) in r.iter().zip([1.0, 0.8, 0.6]) {
            assert!((a / want - 1.0).abs() < 0.01, "automatic: {r:?}");
        }
    }
    let (wide, _) = amps(Some(0.5), Some(1));
    assert!(
        wide[1] < 0.97 * 0.8 || wide[2] < 0.97 * 0.6,
        "±0.5 orders: {wide:?}"
    );
}

/// The standard error of the mesh harmonics (docs/model.md §8.6) against the spread over
/// independent noise seeds of one record (an independent estimate: 40 averages of the same
/// signal in new noise): mesh orders 19, 38, 57 of amplitudes 1, 0.4, 0.2 in white noise of
/// σ = 3 over 120 revolutions (the SNR of one sample −7 dB, the harmonics' own several σ
/// over their error), exact pulses, the default chain. The reported σ of each harmonic (the
/// mean over the seeds) is within a factor 1.5 of the seeds' standard deviation of that
/// harmonic, and the truth lies within ±3 reported σ of 38 of 40 averages at least.
#[test]
fn mesh_harmonics_sigma_matches_the_spread_over_noise_seeds() {
    use gearwear_core::io::recording::Recording;
    use gearwear_core::signal::report::{TsaSettings, analyse};
    let fs = 10_240.0;
    let rev_hz = 20.0;
    let revs = 120;
    let n = (revs as f64 / rev_hz * fs) as usize + 10;
    let truth = [1.0, 0.4, 0.2];
    let pulses: Vec<f64> = (0..=revs).map(|k| k as f64 / rev_hz).collect();
    let seeds = 40;
    let mut values = vec![Vec::new(); 3];
    let mut sigmas = vec![Vec::new(); 3];
    for seed in 0..seeds {
        let mut g = normal(100 + seed);
        let x: Vec<f64> = (0..n)
            .map(|i| {
                let ph = rev_hz * i as f64 / fs;
                (1..=3)
                    .map(|h| truth[h - 1] * (TAU * 19.0 * h as f64 * ph + 0.4 * h as f64).sin())
                    .sum::<f64>()
                    + 3.0 * g()
            })
            .collect();
        let rec = Recording {
            start_time: 0.0,
            sample_rate: fs,
            vibration: x,
            tach: None,
        };
        let r = analyse(
            &rec,
            Some(&pulses),
            &TsaSettings {
                teeth: 19,
                ..TsaSettings::default()
            },
            None,
        )
        .unwrap();
        for h in 0..3 {
            values[h].push(r.mesh_harmonics[h]);
            sigmas[h].push(r.mesh_harmonics_sigma[h].expect("16 blocks"));
        }
    }
    for h in 0..3 {
        let mean = values[h].iter().sum::<f64>() / seeds as f64;
        let spread =
            (values[h].iter().map(|v| (v - mean).powi(2)).sum::<f64>() / (seeds - 1) as f64).sqrt();
        let sigma = sigmas[h].iter().sum::<f64>() / seeds as f64;
        let inside = values[h]
            .iter()
            .zip(&sigmas[h])
            .filter(|(v, s)| (*v - truth[h]).abs() <= 3.0 * *s)
            .count();
        println!(
            "{}×: mean {mean:.4} (truth {}), spread over seeds {spread:.4}, reported σ {sigma:.4} (ratio {:.2}), truth within 3σ in {inside} of {seeds}",
            h + 1,
            truth[h],
            sigma / spread
        );
        assert!(
            sigma / spread < 1.5 && spread / sigma < 1.5,
            "{}×: σ {sigma} against spread {spread}",
            h + 1
        );
        assert!(inside >= 38, "{}×: {inside}", h + 1);
    }
}

/// Self-coherence of the followed line (docs/model.md §8.6; physics reference §26), measured on
/// a record with known amplitudes: mesh orders 19, 38, 57 of 1, 0.4, 0.4 whose phases each
/// wander independently and slowly (0.25 rad RMS, a few tenths of a hertz: what a real line's
/// load and its sidebands do), so each line alone is coherent with the shaft to
/// exp(−σ²/2) = 0.969 of its amplitude: the TSA under the true angle (exact pulses) keeps
/// that within 1 %. Following line h makes that line coherent (its full amplitude within 1 %)
/// and imprints its wander, scaled by k/h, on every other line k: the analytic limit
/// A_k·exp(−σ²(1 + (k/h)²)/2) within 10 % (following 1×, 3× keeps 0.73 of its amplitude).
/// Printed for the note.
#[test]
fn the_followed_line_is_made_coherent_the_others_lose_some() {
    use gearwear_core::signal::tacholess::{TachoLess, tacholess_pulses};
    let fs = 20_000.0;
    let f0 = 25.0;
    let n = (12.0 * fs) as usize;
    let amps = [1.0, 0.4, 0.4];
    // slow independent phase wanders: sums of a few low sines with random phases, RMS 0.25 rad
    let mut g = normal(21);
    let wander: Vec<Vec<(f64, f64)>> = (0..3)
        .map(|_| {
            (0..6)
                .map(|k| (0.1 + 0.07 * k as f64, TAU * g().abs().fract()))
                .collect()
        })
        .collect();
    let sigma = 0.25;
    let phi = |h: usize, t: f64| {
        let w = &wander[h];
        sigma
            * (2.0 / w.len() as f64).sqrt()
            * w.iter().map(|(f, p)| (TAU * f * t + p).sin()).sum::<f64>()
    };
    let mut noise = normal(22);
    let x: Vec<f64> = (0..n)
        .map(|i| {
            let t = i as f64 / fs;
            let a = TAU * f0 * t;
            (0..3)
                .map(|h| amps[h] * (19.0 * (h + 1) as f64 * a + phi(h, t)).sin())
                .sum::<f64>()
                + 0.05 * noise()
        })
        .collect();
    let truth: Vec<f64> = (1..(12.0 * f0) as usize).map(|k| k as f64 / f0).collect();
    let how = Resampling {
        interpolation: Interpolation::Cubic,
        pulse_phase: PulsePhase::Cubic,
    };
    let harmonics = |p: &[f64], ppr: usize| {
        let avg = synchronous_average(&x, fs, p, ppr, 1024, None, how)
            .unwrap()
            .average;
        [19, 38, 57].map(|o| order_amplitude(&avg, o))
    };
    let reference = harmonics(&truth, 1);
    println!("true angle: {reference:.4?} (each line alone 0.969 of 1, 0.4, 0.4)");
    for k in 0..3 {
        assert!((reference[k] / (amps[k] * (-sigma * sigma / 2.0f64).exp()) - 1.0).abs() < 0.01);
    }
    for h in 1..=3u32 {
        let mut set = TachoLess::at_nominal(1500.0, 19);
        set.harmonic = Some(h);
        let e = tacholess_pulses(&x, fs, &set).unwrap();
        let got = harmonics(&e.pulses, 19);
        println!(
            "following {h}×: {got:.4?} (phase residual {:.3} rad)",
            e.phase_residual_rad
        );
        for k in 0..3 {
            let ratio = (k + 1) as f64 / f64::from(h);
            let followed = k + 1 == h as usize;
            let want = if followed {
                amps[k]
            } else {
                amps[k] * (-sigma * sigma * (1.0 + ratio * ratio) / 2.0).exp()
            };
            let tol = if followed { 0.01 } else { 0.1 };
            assert!(
                (got[k] / want - 1.0).abs() < tol,
                "{}× following {h}×: {got:?}, want {want}",
                k + 1
            );
        }
    }
}
