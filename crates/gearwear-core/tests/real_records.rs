//! The recording chain on real recordings of a real gearbox (`../shared/real-gear-data/gfd/`:
//! SpectraQuest simulator, two stages 32:80 then 48:64, no tachometer, steady ≈ 1800 rpm,
//! healthy and broken tooth at 0 / 50 / 90 % load; README there). The data stay outside the
//! repository: a plain `cargo test` without them skips these tests with a printed note;
//! `.ci/run` sets `GEARWEAR_REQUIRE_REAL_DATA=1`, which makes their absence a failure.
//!
//! The reference is independent of the tacholess code under test: the shaft-angle pulses in
//! `gfd/pulses/` come from a separate NumPy estimate (README there), and the TSA with them
//! agrees with a NumPy TSA within 1 %.

use gearwear_core::io::recording::{CsvLayout, Recording, read_csv};
use gearwear_core::signal::analysis::{
    AnalysisSettings, AngleSource, RecordingAnalysis, analyse_recording,
};
use gearwear_core::signal::tsa::Interpolation;
use std::path::PathBuf;

const RECORDS: [&str; 6] = [
    "h30hz0", "b30hz0", "h30hz50", "b30hz50", "h30hz90", "b30hz90",
];

/// The data folder, or `None` (with a note) when it is absent and not required.
fn data_dir() -> Option<PathBuf> {
    let d = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../../shared/real-gear-data/gfd");
    if d.join("h30hz0_a1.csv").is_file() {
        return Some(d);
    }
    if std::env::var("GEARWEAR_REQUIRE_REAL_DATA").is_ok_and(|v| v == "1") {
        panic!(
            "GEARWEAR_REQUIRE_REAL_DATA=1 but the real recordings are missing at {}",
            d.display()
        );
    }
    eprintln!(
        "note: real recordings not found at {}: tests on real data skipped",
        d.display()
    );
    None
}

fn record(dir: &std::path::Path, name: &str) -> Recording {
    let f = std::fs::File::open(dir.join(format!("{name}_a1.csv"))).unwrap();
    read_csv(
        f,
        &CsvLayout {
            time_col: Some(0),
            vib_col: 1,
            tach_col: None,
            sample_rate: None,
        },
    )
    .unwrap()
}

fn reference_pulses(dir: &std::path::Path, name: &str) -> Vec<f64> {
    std::fs::read_to_string(dir.join(format!("pulses/{name}_32ppr.txt")))
        .unwrap()
        .lines()
        .filter(|l| !l.trim().is_empty() && !l.starts_with('#'))
        .map(|l| l.trim().parse().unwrap())
        .collect()
}

/// The SpectraQuest train, input shaft averaged, the README's reference TSA (cubic) with the
/// band limit as given.
fn settings(band_limit: Option<f64>, nominal: Option<f64>) -> AnalysisSettings {
    let mut s = AnalysisSettings::gear(32);
    s.train = "32:80,48:64".parse().unwrap();
    s.nominal_rpm = nominal;
    s.tsa.interpolation = Interpolation::Cubic;
    s.tsa.band_limit = band_limit;
    s
}

fn with_pulses(rec: &Recording, p: &[f64], band: Option<f64>) -> RecordingAnalysis {
    analyse_recording(
        rec,
        AngleSource::Pulses {
            times: p,
            per_rev: 32,
        },
        &settings(band, None),
        None,
    )
    .unwrap()
}

fn rel(a: f64, b: f64) -> f64 {
    (a / b - 1.0).abs()
}

/// On all six records, tacholess at the nominal 1800 rpm (default chain): the mean speed within
/// 0.3 % of the reference pulses'; the followed harmonic 1× within 3 % of the TSA with the
/// reference pulses over the same revolutions, and 2×, 3× not below 0.97 of it. (Timing jitter
/// of an angle can only lower the TSA amplitude of a line it was not taken from; the reference
/// pulses come from a ±0.5-order band that holds the intermediate shaft's sidebands at ±0.4
/// orders, so their 1× is a little higher and their 2×, 3× up to 27 % lower than with the
/// narrower automatic band — `tacholess_band_excludes_another_shafts_sidebands` shows on a
/// record with known amplitudes which is right.) The default band limit leaves the reference
/// TSA's harmonics within 0.5 % of the TSA without one. Prints the note's table.
#[test]
fn tacholess_matches_the_reference_pulses_on_every_record() {
    let Some(dir) = data_dir() else { return };
    println!(
        "| record | speed ref / tacholess [rpm] | 1× ref / tl | 2× ref / tl | 3× ref / tl | FM4 ref / tl | NA4 ref / tl | sideband level ref / tl | followed | line SNR [dB] | phase residual [rad] | band [orders] |"
    );
    println!("|---|---|---|---|---|---|---|---|---|---|---|---|");
    for name in RECORDS {
        let rec = record(&dir, name);
        let p = reference_pulses(&dir, name);
        let none = with_pulses(&rec, &p, None);
        let full = with_pulses(&rec, &p, AnalysisSettings::gear(32).tsa.band_limit);
        for h in 0..3 {
            let (a, b) = (none.tsa.mesh_harmonics[h], full.tsa.mesh_harmonics[h]);
            assert!(
                rel(b, a) < 0.005,
                "{name}: {}× with the default band limit {b} vs none {a}",
                h + 1
            );
        }
        assert!(
            !full
                .tsa
                .warnings
                .iter()
                .any(|w| w.kind == "band_limit_cuts"),
            "{name}: {:?}",
            full.tsa.warnings
        );
        let tl = analyse_recording(
            &rec,
            AngleSource::TachoLess,
            &settings(AnalysisSettings::gear(32).tsa.band_limit, Some(1800.0)),
            None,
        )
        .unwrap_or_else(|e| panic!("{name}: {e}"));
        let q = tl.tacho.as_ref().unwrap();
        assert!(
            rel(tl.tsa.speed_rpm.mean, full.tsa.speed_rpm.mean) < 0.003,
            "{name}: speed {} vs {}",
            tl.tsa.speed_rpm.mean,
            full.tsa.speed_rpm.mean
        );
        // the reference over the revolutions the tacholess estimate keeps
        let tp = &tl.tsa.pulse_times;
        let same: Vec<f64> = p
            .iter()
            .copied()
            .filter(|&t| t >= tp[0] - 1e-4 && t <= tp[tp.len() - 1] + 1e-4)
            .collect();
        let dflt = with_pulses(&rec, &same, AnalysisSettings::gear(32).tsa.band_limit);
        let (r, t) = (&dflt.tsa.mesh_harmonics, &tl.tsa.mesh_harmonics);
        assert!(
            rel(t[0], r[0]) < 0.03,
            "{name}: 1× tacholess {t:?} vs {r:?}"
        );
        for h in 1..3 {
            assert!(
                t[h] > 0.97 * r[h],
                "{name}: {}× tacholess {t:?} vs {r:?}",
                h + 1
            );
        }
        let i = |r: &RecordingAnalysis| {
            let v = &r.tsa.indicators;
            (
                v.fm4.unwrap_or(f64::NAN),
                v.na4.unwrap_or(f64::NAN),
                v.sideband_level.unwrap_or(f64::NAN),
            )
        };
        let (a, b) = (i(&dflt), i(&tl));
        let m = |r: &RecordingAnalysis, h: usize| r.tsa.mesh_harmonics[h];
        println!(
            "| {name} | {:.1} / {:.1} | {:.3} / {:.3} | {:.3} / {:.3} | {:.3} / {:.3} | {:.2} / {:.2} | {:.2} / {:.2} | {:.3} / {:.3} | mesh {} {}× | {:.1} | {:.3} | {:.2} |",
            dflt.tsa.speed_rpm.mean,
            tl.tsa.speed_rpm.mean,
            m(&dflt, 0),
            m(&tl, 0),
            m(&dflt, 1),
            m(&tl, 1),
            m(&dflt, 2),
            m(&tl, 2),
            a.0,
            b.0,
            a.1,
            b.1,
            a.2,
            b.2,
            q.stage + 1,
            q.harmonic,
            q.line_snr_db,
            q.phase_residual_rad,
            q.band_orders
        );
    }
}

/// The intermediate shaft of the same records, tacholess from the input speed: it turns at
/// 0.4 × the input (the train's kinematics), and its average keeps both meshes (orders 80 and
/// 48), whose first harmonics equal the input shaft average's 1× of mesh 1 within 5 %
/// (one line seen from either shaft; the two averages differ in revolutions and noise).
#[test]
fn intermediate_shaft_follows_the_train() {
    let Some(dir) = data_dir() else { return };
    let rec = record(&dir, "h30hz50");
    let input = analyse_recording(
        &rec,
        AngleSource::TachoLess,
        &settings(Some(0.25), Some(1800.0)),
        None,
    )
    .unwrap();
    let mut s = settings(Some(0.25), Some(1800.0));
    s.shaft = 1;
    let mid = analyse_recording(&rec, AngleSource::TachoLess, &s, None).unwrap();
    assert!(
        rel(mid.tsa.speed_rpm.mean, 0.4 * input.tsa.speed_rpm.mean) < 1e-3,
        "{} vs {}",
        mid.tsa.speed_rpm.mean,
        input.tsa.speed_rpm.mean
    );
    assert_eq!(mid.settings.teeth, 80);
    assert_eq!(mid.settings.other_mesh_order, Some(48));
    let m1 = mid.meshes[0].harmonics.unwrap()[0];
    assert!(
        rel(m1, input.tsa.mesh_harmonics[0]) < 0.05,
        "{m1} vs {}",
        input.tsa.mesh_harmonics[0]
    );
    assert!(mid.meshes[1].synchronous && mid.meshes[1].harmonics.is_some());
    assert!(!input.meshes[1].synchronous && input.meshes[1].harmonics.is_none());
    assert!((input.meshes[1].order - 19.2).abs() < 1e-9);
}

/// What the indicators say on the real records (docs/model.md §8.5), tacholess with the train,
/// the default chain: the sideband level factor and the 1×/2× pattern separate the broken-tooth
/// records from the healthy ones at every load (sideband level at least 1.5× the healthy
/// record's; 1× above 2× on every broken record and below it on every healthy one), while FM4
/// and NA4 stay near the Gaussian 3 on both (within [2, 4]). One gearbox per condition: the
/// difference may come from the assembly as much as from the tooth. Prints the table.
#[test]
fn indicators_on_the_real_records() {
    let Some(dir) = data_dir() else { return };
    let mut rows = Vec::new();
    for name in RECORDS {
        let rec = record(&dir, name);
        let a = analyse_recording(
            &rec,
            AngleSource::TachoLess,
            &settings(AnalysisSettings::gear(32).tsa.band_limit, Some(1800.0)),
            None,
        )
        .unwrap();
        rows.push((name, a));
    }
    let names: Vec<&str> = rows[0]
        .1
        .tsa
        .indicators
        .table()
        .iter()
        .map(|(n, _)| *n)
        .collect();
    println!("| indicator | {} |", RECORDS.join(" | "));
    println!("|---|{}", "---|".repeat(RECORDS.len()));
    for (i, n) in names.iter().enumerate() {
        let vals: Vec<String> = rows
            .iter()
            .map(|(_, a)| {
                a.tsa.indicators.table()[i]
                    .1
                    .map_or("—".into(), |v| format!("{v:.3}"))
            })
            .collect();
        println!("| {n} | {} |", vals.join(" | "));
    }
    for h in 0..3 {
        let vals: Vec<String> = rows
            .iter()
            .map(|(_, a)| format!("{:.3}", a.tsa.mesh_harmonics[h]))
            .collect();
        println!("| mesh {}× | {} |", h + 1, vals.join(" | "));
    }
    let vals: Vec<String> = rows
        .iter()
        .map(|(_, a)| format!("{:.3}", a.difference_rms))
        .collect();
    println!("| difference RMS | {} |", vals.join(" | "));
    for pair in rows.chunks(2) {
        let (h, b) = (&pair[0].1, &pair[1].1);
        let (hn, bn) = (pair[0].0, pair[1].0);
        let sl = |a: &RecordingAnalysis| a.tsa.indicators.sideband_level.unwrap();
        assert!(sl(b) > 1.5 * sl(h), "{bn} {} vs {hn} {}", sl(b), sl(h));
        let m = |a: &RecordingAnalysis, k: usize| a.tsa.mesh_harmonics[k];
        assert!(m(b, 0) > m(b, 1) && m(h, 0) < m(h, 1), "{bn}, {hn}");
        for (n, a) in [(hn, h), (bn, b)] {
            for v in [a.tsa.indicators.fm4.unwrap(), a.tsa.indicators.na4.unwrap()] {
                assert!((2.0..=4.0).contains(&v), "{n}: {v}");
            }
        }
    }
}

/// Every speed the tool suggests is one it accepts when the user takes it, on every record,
/// with the right and with wrong tooth counts and nominals: a wrong tooth count (19 for 32,
/// the app's default when a file is opened) is said to be the thing to check instead of a
/// chain of sub-harmonics; a rough nominal (1500 for 1795 rpm) gets the speed the tool's own
/// search finds and accepts; a range search never names a nominal.
#[test]
fn every_suggested_speed_holds_and_a_wrong_tooth_count_is_named() {
    use gearwear_core::signal::tsa::TsaError;
    let Some(dir) = data_dir() else { return };
    let run = |rec: &Recording, teeth: u32, nominal: Option<f64>, range: Option<(f64, f64)>| {
        let mut s = AnalysisSettings::gear(teeth);
        s.nominal_rpm = nominal;
        s.speed_range_rpm = range;
        analyse_recording(rec, AngleSource::TachoLess, &s, None).map(|_| ())
    };
    for name in RECORDS {
        let rec = record(&dir, name);
        for teeth in [32, 19] {
            for nominal in [1500.0, 900.0, 3600.0, 1200.0] {
                match run(&rec, teeth, Some(nominal), None) {
                    Ok(()) => {}
                    Err(TsaError::WrongSpeed {
                        candidates_rpm,
                        message,
                    }) => {
                        assert!(!candidates_rpm.is_empty(), "{name}: {message}");
                        for c in candidates_rpm {
                            // the speed as the message prints it, as the user gives it
                            let taken = run(&rec, teeth, Some(c.round()), None);
                            assert!(
                                taken.is_ok(),
                                "{name} z{teeth} {nominal}: suggested {c:.0}: {message} → {taken:?}"
                            );
                        }
                    }
                    Err(e) => {
                        let m = e.to_string();
                        assert!(!m.contains("Give --nominal-rpm"), "{name}: {m}");
                    }
                }
            }
        }
        // 19 teeth on the record the report came from (1795 rpm): nothing fits, and the
        // message says what to check. (On h30hz90, 19 teeth at 3017 rpm put the mesh line
        // where 32 teeth at 1791 rpm do, and the estimate accepts it: telling the two apart by
        // the shaft orders is the tooth-count test not yet built.)
        if name == "h30hz50" {
            let m = run(&rec, 19, Some(1500.0), None).unwrap_err().to_string();
            assert!(m.contains("Check the tooth count"), "{name}: {m}");
            let m = run(&rec, 19, None, Some((300.0, 6000.0)))
                .unwrap_err()
                .to_string();
            assert!(
                m.contains("Check the tooth count") && !m.contains("nominal"),
                "{name}: {m}"
            );
        }
        // the rough nominal: the search's speed, within 0.2 % of the truth (≈ 1791–1800 rpm)
        if let Err(TsaError::WrongSpeed { candidates_rpm, .. }) = run(&rec, 32, Some(1500.0), None)
        {
            assert!(
                (1785.0..1805.0).contains(&candidates_rpm[0]),
                "{name}: {candidates_rpm:?}"
            );
        }
    }
}
