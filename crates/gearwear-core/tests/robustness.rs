//! Property tests: no input makes a parser or a stage panic, hang or return a non-finite
//! number. Each property runs a bounded number of cases (proptest's shrinking turns any
//! failure into a small regression case to copy into `regressions` below).

use gearwear_core::Scenario;
use gearwear_core::io::recording::{CsvLayout, Phm09Channel, read_csv, read_phm09, read_wav};
use proptest::prelude::*;

fn finite_recording(r: &gearwear_core::io::recording::Recording) -> bool {
    r.sample_rate.is_finite()
        && r.sample_rate > 0.0
        && r.vibration.iter().all(|v| v.is_finite())
        && r.tach
            .as_ref()
            .is_none_or(|t| t.iter().all(|v| v.is_finite()))
}

/// Text made of the pieces recordings are made of (numbers, separators, words, comments,
/// line ends), so the parser's paths are reached far more often than by uniform bytes.
fn recording_text() -> impl Strategy<Value = String> {
    let piece = prop_oneof![
        Just(",".to_string()),
        Just(";".to_string()),
        Just("\t".to_string()),
        Just("  ".to_string()),
        Just("\n".to_string()),
        Just("\r\n".to_string()),
        Just("# c\n".to_string()),
        Just("nan".to_string()),
        Just("inf".to_string()),
        Just("time".to_string()),
        Just("\"q\"".to_string()),
        any::<f64>().prop_map(|v| v.to_string()),
        (-1000i64..1000).prop_map(|v| v.to_string()),
        "[ -~]{0,6}",
    ];
    prop::collection::vec(piece, 0..120).prop_map(|v| v.concat())
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 400, ..ProptestConfig::default() })]

    #[test]
    fn csv_reader_never_panics(
        text in recording_text(),
        bytes in prop::collection::vec(any::<u8>(), 0..200),
        time in prop::option::of(0usize..4),
        vib in 0usize..4,
        tach in prop::option::of(0usize..4),
        fs in prop::option::of(prop_oneof![Just(-1.0), Just(0.0), Just(f64::NAN), 1.0..1e6]),
    ) {
        let layout = CsvLayout { time_col: time, vib_col: vib, tach_col: tach, sample_rate: fs };
        for input in [text.as_bytes(), &bytes[..]] {
            if let Ok(r) = read_csv(input, &layout) {
                prop_assert!(finite_recording(&r), "{r:?}");
                prop_assert!(r.vibration.len() >= 2);
            }
        }
    }

    #[test]
    fn phm09_reader_never_panics(text in recording_text(), out in any::<bool>()) {
        let ch = if out { Phm09Channel::Output } else { Phm09Channel::Input };
        if let Ok(r) = read_phm09(text.as_bytes(), ch) {
            prop_assert!(finite_recording(&r));
        }
    }

    /// A valid WAV header followed by arbitrary bytes, arbitrary header edits, or arbitrary
    /// bytes alone.
    #[test]
    fn wav_reader_never_panics(
        body in prop::collection::vec(any::<u8>(), 0..400),
        edits in prop::collection::vec((0usize..44, any::<u8>()), 0..6),
        vib in 0usize..3,
        tach in prop::option::of(0usize..3),
    ) {
        let mut file = wav_header(2, 8000, 16, 1);
        for (i, b) in edits {
            file[i] = b;
        }
        file.extend_from_slice(&body);
        for input in [&file[..], &body[..]] {
            if let Ok(r) = read_wav(input, vib, tach) {
                prop_assert!(finite_recording(&r));
            }
        }
    }

    #[test]
    fn scenario_toml_never_panics(text in "[a-z_\\[\\]=. \"0-9\\n#-]{0,200}") {
        let _ = Scenario::from_toml_str(&text);
    }

    /// Edits of a valid scenario file (a line replaced by arbitrary text) give a scenario or
    /// an error naming what is wrong.
    #[test]
    fn edited_scenario_files_give_a_scenario_or_a_message(line in 0usize..70, text in "[ -~]{0,40}") {
        let toml = Scenario::default().to_toml_string();
        let mut lines: Vec<&str> = toml.lines().collect();
        let i = line.min(lines.len() - 1);
        lines[i] = &text;
        match Scenario::from_toml_str(&lines.join("\n")) {
            Ok(_) => {}
            Err(e) => prop_assert!(!e.to_string().is_empty()),
        }
    }
}

/// A canonical 44-byte PCM WAV header with room for `frames` frames.
fn wav_header(channels: u16, rate: u32, bits: u16, frames: u32) -> Vec<u8> {
    let block = channels * bits / 8;
    let data = frames * block as u32;
    let mut h = Vec::with_capacity(44);
    h.extend_from_slice(b"RIFF");
    h.extend_from_slice(&(36 + data).to_le_bytes());
    h.extend_from_slice(b"WAVEfmt ");
    h.extend_from_slice(&16u32.to_le_bytes());
    h.extend_from_slice(&1u16.to_le_bytes());
    h.extend_from_slice(&channels.to_le_bytes());
    h.extend_from_slice(&rate.to_le_bytes());
    h.extend_from_slice(&(rate * block as u32).to_le_bytes());
    h.extend_from_slice(&block.to_le_bytes());
    h.extend_from_slice(&bits.to_le_bytes());
    h.extend_from_slice(b"data");
    h.extend_from_slice(&data.to_le_bytes());
    h
}

/// Values a user can type: in range, at the edges, far outside, and not numbers at all.
fn value() -> impl Strategy<Value = String> {
    prop_oneof![
        (-1e3f64..1e3).prop_map(|v| format!("{v:e}")),
        (1e-9f64..1e-1).prop_map(|v| format!("{v:e}")),
        (0u32..400).prop_map(|v| v.to_string()),
        Just("0".to_string()),
        Just("-1".to_string()),
        Just("1e300".to_string()),
        Just("nan".to_string()),
        Just("inf".to_string()),
        Just("-inf".to_string()),
    ]
}

const KEYS: [&str; 24] = [
    "gear.teeth_pinion",
    "gear.teeth_gear",
    "gear.module",
    "gear.pressure_angle_deg",
    "gear.face_width",
    "gear.addendum_coeff",
    "gear.clearance_coeff",
    "gear.rack_tip_radius_coeff",
    "gear.bore_radius_pinion",
    "gear.bore_radius_gear",
    "material.youngs_modulus",
    "material.poisson_ratio",
    "lubricant.viscosity",
    "lubricant.roughness_rms",
    "wear.coefficient",
    "wear.horizon_revolutions",
    "wear.max_depth_step",
    "operating.speed_rpm",
    "operating.pinion_torque",
    "system.mesh_damping_ratio",
    "system.bearing_stiffness_gear",
    "numerics.tvms_points",
    "numerics.profile_slices",
    "numerics.time_step",
];

proptest! {
    #![proptest_config(ProptestConfig { cases: 96, ..ProptestConfig::default() })]

    /// Any combination of edited values: either validation names the problems, or the
    /// stiffness chain and a short wear run return finite results or a typed error.
    #[test]
    fn any_scenario_gives_finite_results_or_an_error(
        edits in prop::collection::vec((0usize..KEYS.len(), value()), 1..5)
    ) {
        let mut s = Scenario::default();
        s.numerics.tvms_points = 60;
        s.numerics.profile_slices = 120;
        for (k, v) in &edits {
            let _ = s.set(KEYS[*k], v); // a type error leaves the value as it was
        }
        // keep the runs short enough for an unoptimised test build
        s.numerics.tvms_points = s.numerics.tvms_points.min(120);
        s.numerics.profile_slices = s.numerics.profile_slices.min(200);
        if gearwear_core::validate(&s).is_err() {
            return Ok(());
        }
        match gearwear_core::stiffness_report(&s) {
            Ok(r) => {
                prop_assert!(r.mesh.k_n_per_m.iter().all(|k| k.is_finite() && *k >= 0.0));
            }
            Err(e) => prop_assert!(!e.to_string().is_empty()),
        }
        s.wear.horizon_revolutions = s.wear.horizon_revolutions.min(2e5);
        if let Ok(w) = gearwear_core::wear_run(&s, &[0.0, s.wear.horizon_revolutions]) {
            for cp in &w.checkpoints {
                prop_assert!(cp.pinion.depth_m.iter().chain(&cp.gear.depth_m).all(|h| h.is_finite() && *h >= 0.0));
            }
        }
    }
}

/// Regression: a header that claims 2^32 − 1 frames must not reserve memory for them.
#[test]
fn wav_header_claiming_huge_length_is_an_error_not_an_abort() {
    let mut file = wav_header(1, 8000, 16, 4);
    file[40..44].copy_from_slice(&u32::MAX.to_le_bytes());
    file.extend_from_slice(&[0, 0, 1, 0]);
    match read_wav(&file[..], 0, None) {
        Ok(r) => assert!(r.vibration.len() <= 2),
        Err(e) => assert!(!e.to_string().is_empty()),
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 200, ..ProptestConfig::default() })]

    /// The TSA chain on arbitrary signals, pulse lists (unsorted, repeated, NaN, outside the
    /// record) and settings: a report with finite numbers or an error.
    #[test]
    fn tsa_chain_never_panics(
        x in prop::collection::vec(-1e3f64..1e3, 0..3000),
        pulses in prop::collection::vec(prop_oneof![-1.0f64..2.0, Just(f64::NAN)], 0..40),
        fs in prop_oneof![Just(0.0), Just(f64::NAN), 10.0f64..5000.0],
        ppr in 0usize..5,
        teeth in 0u32..80,
        ns in prop::option::of(0usize..5000),
        block in 0usize..4,
        tach in any::<bool>(),
    ) {
        use gearwear_core::signal::report::{TsaSettings, analyse, noise_floor_vs_m};
        let rec = gearwear_core::io::recording::Recording {
            start_time: 0.0,
            sample_rate: fs,
            tach: tach.then(|| x.iter().map(|v| if *v > 0.0 { 5.0 } else { 0.0 }).collect()),
            vibration: x,
        };
        let set = TsaSettings {
            pulses_per_rev: ppr,
            teeth,
            samples_per_rev: ns,
            block_revolutions: block,
            ..TsaSettings::default()
        };
        let given = (!tach).then_some(&pulses[..]);
        if let Ok(r) = analyse(&rec, given, &set, None) {
            prop_assert!(r.average.iter().chain(&r.orders).chain(&r.mesh_harmonics).all(|v| v.is_finite()));
            let _ = noise_floor_vs_m(&rec, &r.pulse_times, &set);
        }
    }
}
