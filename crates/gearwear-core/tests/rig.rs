//! Virtual rig: the same TSA chain as for recordings must give back the model's own
//! (noise-free, angle-synchronous) mesh harmonics from a rig recording with speed fluctuation
//! and noise.

use gearwear_core::Scenario;
use gearwear_core::pipeline::{SimulatedState, dynamics_options, simulate_state, validate};
use gearwear_core::rig::{Fluctuation, RigSettings, Shaft, Tone, record};
use gearwear_core::signal::report::{TsaSettings, analyse, noise_floor_vs_m};

const MESH: [f64; 3] = [2.0, 0.8, 0.3];

/// A steady, exactly revolution-periodic stand-in for a simulated response: mesh harmonics
/// `MESH` [m/s²] of ÿ_g on a 19-tooth pinion at 1500 rpm, 100 kHz, 20 revolutions, plus a
/// large 26th mesh harmonic (12.35 kHz, the size the default pair's stiffness jumps excite).
/// A known signal lets the tolerances be tight; the model's own response goes through the
/// rig in `rig_records_the_model_response`.
fn healthy_state() -> (Scenario, SimulatedState) {
    let s = Scenario::default();
    let v = validate(&s).unwrap();
    let wear = v.wear_run(&[0.0]).unwrap();
    let mut st = simulate_state(
        &v,
        &wear.checkpoints[0],
        &dynamics_options(&s, Some(0.1), None),
    )
    .unwrap();
    let fs = 100_000.0;
    let rev_hz = 25.0;
    let n = (20.0 / rev_hz * fs) as usize + 1;
    let tau = std::f64::consts::TAU;
    let z = 19.0;
    let sig = &mut st.signals;
    sig.sample_rate_hz = fs;
    sig.time_s = (0..n).map(|i| i as f64 / fs).collect();
    sig.pinion_angle_rad = sig.time_s.iter().map(|t| tau * rev_hz * t + 0.2).collect();
    let wave = |th: f64| {
        MESH.iter()
            .enumerate()
            .map(|(h, a)| a * ((h + 1) as f64 * z * th + 0.4 * h as f64).sin())
            .sum::<f64>()
            + 50.0 * (26.0 * z * th).sin()
    };
    sig.accel_gear_y = sig.pinion_angle_rad.iter().map(|&th| wave(th)).collect();
    sig.accel_pinion_y = sig.accel_gear_y.iter().map(|v| -v).collect();
    st.harmonics_gear_y = MESH.to_vec();
    st.rms_gear_y = gearwear_core::signal::indicators::rms(&sig.accel_gear_y);
    (s, st)
}

fn tsa_settings(s: &Scenario, teeth: u32, ppr: usize) -> TsaSettings {
    let _ = s;
    TsaSettings {
        pulses_per_rev: ppr,
        teeth,
        samples_per_rev: Some(4096),
        interpolation: gearwear_core::signal::tsa::Interpolation::Sinc,
        ..TsaSettings::default()
    }
}

/// ±5 % sinusoidal speed fluctuation, no noise: the tach-driven TSA of the rig recording
/// recovers the model's 1×, 2×, 3× mesh harmonics of ÿ_g within 2 %; the speed found from the
/// pulses spans the imposed ±5 % (within 0.5 % of the mean).
#[test]
fn rig_tsa_recovers_the_model_harmonics_under_speed_fluctuation() {
    let (s, st) = healthy_state();
    let z = 19;
    let rig = RigSettings {
        speed_fluctuation: 0.05,
        fluctuation: Fluctuation::Sine { frequency_hz: 2.0 },
        snr_db: None,
        revolutions: 40.0,
        pulses_per_rev: 2,
        ..RigSettings::default().direct()
    };
    let rec = record(&st.signals, [z, s.gear.teeth_gear], &rig).unwrap();
    let r = analyse(&rec.recording, None, &tsa_settings(&s, z, 2), None).unwrap();
    assert!(r.revolutions_averaged >= 38, "{}", r.revolutions_averaged);
    for h in 0..3 {
        let (a, m) = (r.mesh_harmonics[h], st.harmonics_gear_y[h]);
        assert!(
            (a / m - 1.0).abs() < 0.02,
            "{}x: TSA {a} vs model {m}",
            h + 1
        );
    }
    let mean = rec.mean_speed_rpm;
    assert!(
        (r.speed_rpm.max / mean - 1.05).abs() < 0.005,
        "{:?}",
        r.speed_rpm
    );
    assert!(
        (r.speed_rpm.min / mean - 0.95).abs() < 0.005,
        "{:?}",
        r.speed_rpm
    );
}

/// The gear shaft as tach shaft: order z_g carries the same mesh harmonics.
#[test]
fn rig_on_the_gear_shaft() {
    let (s, st) = healthy_state();
    let teeth = [19, s.gear.teeth_gear];
    let rig = RigSettings {
        shaft: Shaft::Gear,
        snr_db: None,
        speed_fluctuation: 0.0,
        revolutions: 12.0,
        ..RigSettings::default().direct()
    };
    let rec = record(&st.signals, teeth, &rig).unwrap();
    assert_eq!(rec.shaft_teeth, teeth[1]);
    let r = analyse(
        &rec.recording,
        None,
        &TsaSettings {
            teeth: teeth[1],
            samples_per_rev: Some(2048),
            ..TsaSettings::default()
        },
        None,
    )
    .unwrap();
    let (a, m) = (r.mesh_harmonics[0], st.harmonics_gear_y[0]);
    assert!((a / m - 1.0).abs() < 0.02, "TSA {a} vs model {m}");
}

/// Noise at a set SNR is added with the stated σ, reproducibly for a seed, and the TSA noise
/// floor falls as 1/√M (teaching-plot estimate within 25 % of σ/√M at M = 1…16: the estimate
/// of one block pair carries ≈ 1/√N_s ≈ 3 % scatter, plus the synchronous part's leakage).
#[test]
fn noise_is_reproducible_and_averages_out() {
    let (s, st) = healthy_state();
    let teeth = [19, s.gear.teeth_gear];
    let rig = RigSettings {
        snr_db: Some(0.0),
        speed_fluctuation: 0.02,
        fluctuation: Fluctuation::Random { bandwidth_hz: 3.0 },
        // 64 pulses per rev: with one, linear phase between pulses misplaces the large 26th
        // mesh harmonic by ~0.7 of its period under this fluctuation, which then averages
        // out like noise and would hide the 1/√M law being checked
        pulses_per_rev: 64,
        revolutions: 34.0,
        tones: vec![Tone {
            frequency_hz: 1234.5,
            relative_amplitude: 0.3,
        }],
        ..RigSettings::default().direct()
    };
    let a = record(&st.signals, teeth, &rig).unwrap();
    let b = record(&st.signals, teeth, &rig).unwrap();
    assert_eq!(a, b, "same seed, same recording");
    let c = record(
        &st.signals,
        teeth,
        &RigSettings {
            seed: 7,
            ..rig.clone()
        },
    )
    .unwrap();
    assert_ne!(a.recording.vibration, c.recording.vibration);
    // the teaching plot is about asynchronous noise: the deterministic tone (which the comb
    // filter of the average suppresses by its own law, not as 1/√M) is left out here
    let a = record(
        &st.signals,
        teeth,
        &RigSettings {
            tones: vec![],
            ..rig.clone()
        },
    )
    .unwrap();
    assert!(
        (a.noise_sigma / st.rms_gear_y - 1.0).abs() < 0.02,
        "{}",
        a.noise_sigma
    );
    let set = tsa_settings(&s, teeth[0], 64);
    let r = analyse(&a.recording, None, &set, None).unwrap();
    let floor = noise_floor_vs_m(&a.recording, &r.pulse_times, &set).unwrap();
    assert!(floor.len() >= 5);
    // white noise through the TSA's band-limit FIR keeps Σ h_i² of its variance
    let kept = set.band_limit.map_or(1.0, |b| {
        gearwear_core::signal::report::band_limit_taps(b)
            .iter()
            .map(|h| h * h)
            .sum::<f64>()
    });
    for (m, v) in floor {
        let expect = a.noise_sigma * kept.sqrt() / (m as f64).sqrt();
        assert!((v / expect - 1.0).abs() < 0.25, "M = {m}: {v} vs {expect}");
    }
    // the harmonics survive 0 dB noise: 1× within 5 % after 33 revolutions
    assert!((r.mesh_harmonics[0] / st.harmonics_gear_y[0] - 1.0).abs() < 0.05);
}

#[test]
fn bad_rig_settings_are_errors() {
    let (s, st) = healthy_state();
    let teeth = [19, s.gear.teeth_gear];
    for bad in [
        RigSettings {
            pulses_per_rev: 0,
            ..RigSettings::default().direct()
        },
        RigSettings {
            sample_rate_hz: f64::NAN,
            ..RigSettings::default().direct()
        },
        RigSettings {
            speed_fluctuation: 0.9,
            ..RigSettings::default().direct()
        },
        RigSettings {
            snr_db: Some(f64::INFINITY),
            ..RigSettings::default().direct()
        },
    ] {
        let e = record(&st.signals, teeth, &bad).unwrap_err();
        assert!(e.to_string().contains("must be"), "{e}");
    }
}

/// The default pair's simulated response (friction on) through `rig_sweep` (simulated at
/// 100 kHz for a 50 kHz rig), no fluctuation or noise: the TSA gives back the model's own
/// mesh harmonics within 3 % (measured 1.2 %, 0.2 %, 0.02 %: the stiffness-jump content at
/// the 26th–30th mesh harmonic is ~600× the 1× and is resampled twice, by the rig's angle
/// table and by the TSA).
#[test]
fn rig_records_the_model_response() {
    let s = Scenario::default();
    let rig = RigSettings {
        speed_fluctuation: 0.0,
        snr_db: None,
        revolutions: 60.0,
        ..RigSettings::default().direct()
    };
    let recs = gearwear_core::pipeline::rig_sweep(&validate(&s).unwrap(), &[0.0], &rig).unwrap();
    let r = analyse(
        &recs[0].recording,
        None,
        &TsaSettings {
            teeth: s.gear.teeth_pinion,
            ..TsaSettings::default()
        },
        None,
    )
    .unwrap();
    let v = validate(&s).unwrap();
    let wear = v.wear_run(&[0.0]).unwrap();
    let st = simulate_state(&v, &wear.checkpoints[0], &dynamics_options(&s, None, None)).unwrap();
    for h in 0..3 {
        let (a, m) = (r.mesh_harmonics[h], st.harmonics_gear_y[h]);
        assert!(
            (a / m - 1.0).abs() < 0.03,
            "{}x: TSA {a} vs model {m}",
            h + 1
        );
    }
}

/// A measured FRF read from a file stands in for the modal housing: the generic housing's own
/// response tabulated every 5 Hz (magnitude, phase in degrees, as a CSV) gives the same rig
/// recording within 0.5 % of its RMS (linear interpolation between points 5 Hz apart; an
/// independent path through the file reader and the interpolation).
#[test]
fn a_tabulated_frf_reproduces_the_modal_housing() {
    use gearwear_core::rig::transfer::TransferPath;
    let (_, st) = healthy_state();
    let housing = TransferPath::generic_housing();
    let mut csv = String::from("frequency_hz,magnitude,phase_deg\n");
    for i in 0..=6000 {
        let f = 5.0 * f64::from(i);
        let h = housing.response(f);
        csv.push_str(&format!("{f},{},{}\n", h.norm(), h.arg().to_degrees()));
    }
    let frf = gearwear_core::io::frf::read_frf_csv(&csv).unwrap();
    let base = RigSettings {
        snr_db: None,
        speed_fluctuation: 0.0,
        ..RigSettings::default()
    };
    let a = record(&st.signals, [19, 19], &base).unwrap();
    let b = record(
        &st.signals,
        [19, 19],
        &RigSettings {
            transfer: frf,
            ..base.clone()
        },
    )
    .unwrap();
    let (x, y) = (&a.recording.vibration, &b.recording.vibration);
    assert_eq!(x.len(), y.len());
    let rms = (x.iter().map(|v| v * v).sum::<f64>() / x.len() as f64).sqrt();
    let err = (x.iter().zip(y).map(|(p, q)| (p - q).powi(2)).sum::<f64>() / x.len() as f64).sqrt();
    assert!(err < 5e-3 * rms, "difference {err} vs RMS {rms}");
}

/// The app's rig over the checkpoints of a wear sweep (`RigTsaRun`: each state at its own
/// 20 kHz output, 30 dB SNR, default housing, 1 % fluctuation) keeps the first checkpoint's
/// noise in every later one, as one sensor would: the uniformly worn pair's NA4 at 3·10⁶
/// revolutions stays near the Gaussian 3 (below 4; measured 3.01), where a noise set from each
/// record's own RMS — which grows with wear — raised the residual against the earlier
/// checkpoints' baseline (the app's 11 checkpoints: NA4 6.5 at 3·10⁶).
#[test]
fn rig_series_keeps_one_noise_level() {
    use gearwear_core::pipeline::{RigTsaRun, Sweep, SweepOptions};
    let s = Scenario::default();
    let v = validate(&s).unwrap();
    let report = Sweep::new(
        &v,
        &SweepOptions {
            revolutions: vec![0.0, 1e6, 2e6, 3e6],
            duration_s: None,
            output_rate_hz: None,
        },
    )
    .unwrap()
    .finish_fastest()
    .unwrap();
    let rig = RigSettings {
        snr_db: Some(30.0),
        speed_fluctuation: 0.01,
        ..RigSettings::default()
    };
    let set = TsaSettings {
        teeth: 19,
        ..TsaSettings::default()
    };
    let out = RigTsaRun::new(std::sync::Arc::new(report), [19, 19], rig, set, 3).finish();
    let na4 = out.trend.last().and_then(|p| p.na4).unwrap();
    eprintln!("NA4 at 3e6 revolutions: {na4:.2}");
    assert!(na4 < 4.0, "NA4 {na4}");
}

/// The TSA's angle 0 is the tach shaft's angle `first_pulse_shaft_angle_rad`: a burst once
/// per pinion revolution at a known pinion angle θ_b (the simulated signal starting at 0.2 rad,
/// not on a mark) comes out of the rig and the TSA at (θ_b − that angle) mod 2π, for the tach
/// on the pinion (1 and 3 pulses a revolution) and on the gear of a 19/19 pair; within two
/// samples of the 4096 of a revolution and the shaft's turn during the tach edge's rise (the
/// TSA triggers at 70 % of the edge, 28 µs after its start: 0.004 rad at 1500 rpm).
#[test]
fn the_tsa_angle_zero_is_the_first_pulse_shaft_angle() {
    let (s, mut st) = healthy_state();
    let tau = std::f64::consts::TAU;
    let burst_at = 2.0_f64; // pinion angle of the burst [rad]
    let sig = &mut st.signals;
    sig.accel_gear_y = sig
        .pinion_angle_rad
        .iter()
        .map(|&th| {
            let d = (th - burst_at + 0.5 * tau).rem_euclid(tau) - 0.5 * tau;
            (-(d / 0.02).powi(2)).exp() * 100.0
        })
        .collect();
    for (shaft, ppr) in [(Shaft::Pinion, 1), (Shaft::Pinion, 3), (Shaft::Gear, 1)] {
        let rig = RigSettings {
            snr_db: None,
            speed_fluctuation: 0.0,
            revolutions: 12.0,
            pulses_per_rev: ppr,
            shaft,
            ..RigSettings::default().direct()
        };
        let rec = record(&st.signals, [19, 19], &rig).unwrap();
        let r = analyse(&rec.recording, None, &tsa_settings(&s, 19, ppr), None).unwrap();
        let n = r.average.len();
        let peak = r
            .average
            .iter()
            .enumerate()
            .max_by(|a, b| a.1.total_cmp(b.1))
            .unwrap()
            .0;
        let got = tau * peak as f64 / n as f64;
        // 19/19: the gear turns with the pinion, its angle z1/z2·θ_p = θ_p
        let want = (burst_at - rec.first_pulse_shaft_angle_rad).rem_euclid(tau);
        let off = ((got - want + 0.5 * tau).rem_euclid(tau) - 0.5 * tau).abs();
        let rise = tau * rec.mean_speed_rpm / 60.0 * rig.tach_rise_s;
        assert!(
            off <= 2.0 * tau / n as f64 + rise,
            "{shaft:?} ppr {ppr}: burst at {got:.4} rad in the TSA, expected {want:.4}"
        );
    }
}

/// The standard error of the mesh harmonics (docs/model.md §8.6) on one rig record against the
/// spread over noise seeds (independent: the same simulated and recorded signal of the default
/// pair, unworn, through the default housing and sensor with its 2 % speed fluctuation, given
/// 30 noise seeds at 10 dB by `rig::with_noise`): the reported σ of 1×, 2×, 3× (the mean over the
/// seeds) within a factor 1.5 of the seeds' standard deviation of each harmonic. Printed for the
/// note.
#[test]
fn mesh_harmonics_sigma_matches_the_spread_over_noise_seeds_of_a_rig_record() {
    use gearwear_core::pipeline::{Sweep, rig_sweep_options};
    use gearwear_core::rig::{record_with_noise_stream, with_noise};
    let s = Scenario::default();
    let v = validate(&s).unwrap();
    let rig = RigSettings::default();
    let report = Sweep::new(&v, &rig_sweep_options(&s, &[0.0], &rig))
        .unwrap()
        .finish_fastest()
        .unwrap();
    let teeth = [s.gear.teeth_pinion, s.gear.teeth_gear];
    let quiet = RigSettings {
        snr_db: None,
        ..rig.clone()
    };
    let clean = record_with_noise_stream(&report.states[0].signals, teeth, &quiet, 0).unwrap();
    let set = TsaSettings {
        teeth: 19,
        ..TsaSettings::default()
    };
    let seeds = 30u64;
    let (mut values, mut sigmas) = (vec![Vec::new(); 3], vec![Vec::new(); 3]);
    for seed in 1..=seeds {
        let noisy = RigSettings {
            snr_db: Some(10.0),
            seed,
            ..rig.clone()
        };
        let r = with_noise(&clean, &noisy, 0).unwrap();
        let rep = analyse(&r.recording, None, &set, None).unwrap();
        for h in 0..3 {
            values[h].push(rep.mesh_harmonics[h]);
            sigmas[h].push(rep.mesh_harmonics_sigma[h].expect("60 revolutions"));
        }
    }
    for h in 0..3 {
        let n = seeds as f64;
        let mean = values[h].iter().sum::<f64>() / n;
        let spread = (values[h].iter().map(|v| (v - mean).powi(2)).sum::<f64>() / (n - 1.0)).sqrt();
        let sigma = sigmas[h].iter().sum::<f64>() / n;
        println!(
            "{}×: mean {mean:.4} m/s², spread over seeds {spread:.4}, reported σ {sigma:.4} (ratio {:.2})",
            h + 1,
            sigma / spread
        );
        assert!(
            sigma / spread < 1.5 && spread / sigma < 1.5,
            "{}×: σ {sigma} against the seeds' spread {spread}",
            h + 1
        );
    }
}
