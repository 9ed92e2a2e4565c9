//! A nominal speed that is a multiple off (docs/model.md §8.6): on the real SpectraQuest
//! records (`../shared/real-gear-data/gfd/`, two stages 32:80, 48:64) and on a simulated record
//! of one pair, the tacholess estimate never answers with a wrong speed: a nominal of ⅓, ½, ⅔,
//! 1.5, 2 or 3 × the true speed is refused (naming the speed the record supports) or, where
//! it answers, answers the true speed. The speed search over a range finds the true speed
//! without a nominal. The reference speeds are those of the independent NumPy pulses
//! (`gfd/pulses/`, README there), not this code's.

use gearwear_core::io::recording::{CsvLayout, read_csv};
use gearwear_core::signal::Recording;
use gearwear_core::signal::analysis::{AnalysisSettings, AngleSource, analyse_recording};
use gearwear_core::signal::tacholess::{pick_speed, speed_search};
use gearwear_core::signal::tsa::TsaError;
use std::path::PathBuf;

const RECORDS: [&str; 6] = [
    "h30hz0", "h30hz50", "h30hz90", "b30hz0", "b30hz50", "b30hz90",
];
const MULTIPLES: [f64; 6] = [1.0 / 3.0, 0.5, 2.0 / 3.0, 1.5, 2.0, 3.0];

fn data_dir() -> Option<PathBuf> {
    let d = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../../shared/real-gear-data/gfd");
    if d.join("h30hz0_a1.csv").is_file() {
        return Some(d);
    }
    assert!(
        std::env::var("GEARWEAR_REQUIRE_REAL_DATA").map_or(true, |v| v != "1"),
        "GEARWEAR_REQUIRE_REAL_DATA=1 but the real recordings are missing at {}",
        d.display()
    );
    eprintln!(
        "note: real recordings not found at {}: skipped",
        d.display()
    );
    None
}

fn record(dir: &std::path::Path, name: &str) -> Recording {
    let f = std::fs::File::open(dir.join(format!("{name}_a1.csv"))).unwrap();
    let layout = CsvLayout {
        time_col: Some(0),
        vib_col: 1,
        tach_col: None,
        sample_rate: None,
    };
    read_csv(f, &layout).unwrap()
}

/// The true input speed [rpm]: the reference pulses' (32 a revolution).
fn reference_rpm(dir: &std::path::Path, name: &str) -> f64 {
    let p: Vec<f64> = std::fs::read_to_string(dir.join(format!("pulses/{name}_32ppr.txt")))
        .unwrap()
        .lines()
        .filter(|l| !l.trim().is_empty() && !l.starts_with('#'))
        .map(|l| l.trim().parse().unwrap())
        .collect();
    60.0 * (p.len() - 1) as f64 / 32.0 / (p[p.len() - 1] - p[0])
}

fn settings(nominal: f64) -> AnalysisSettings {
    let mut s = AnalysisSettings::gear(32);
    s.train = "32:80,48:64".parse().unwrap();
    s.nominal_rpm = Some(nominal);
    s
}

/// Every record at every wrong multiple: refused, or the true speed (within 0.5 %); a refusal
/// that names a speed names the true one first. At the nominal 1800 rpm every record is
/// accepted at its true speed, the nominal's comb score above every rival's. Prints the
/// note's table.
#[test]
fn a_nominal_a_multiple_off_never_gives_a_wrong_speed_on_the_real_records() {
    let Some(dir) = data_dir() else { return };
    for name in RECORDS {
        let rec = record(&dir, name);
        let truth = reference_rpm(&dir, name);
        let ok = analyse_recording(&rec, AngleSource::TachoLess, &settings(1800.0), None)
            .unwrap_or_else(|e| panic!("{name} at the nominal 1800 rpm: {e}"));
        let got = ok.tacho.as_ref().unwrap();
        assert!(
            (got.speed_shaft_rpm / truth - 1.0).abs() < 0.005,
            "{name}: {got:?}"
        );
        let nominal = got
            .speed_candidates
            .iter()
            .find(|c| c.ratio == 1.0)
            .unwrap()
            .score;
        let rival = got
            .speed_candidates
            .iter()
            .filter(|c| c.ratio != 1.0)
            .map(|c| c.score)
            .fold(f64::NEG_INFINITY, f64::max);
        assert!(nominal > rival, "{name}: {:?}", got.speed_candidates);
        println!(
            "{name}: true {truth:.1} rpm, at 1800: {:.1} rpm, residual {:.3} rad, comb score {nominal:.1} (best rival {rival:.1})",
            got.speed_shaft_rpm, got.phase_residual_rad
        );
        for m in MULTIPLES {
            let nominal = m * 1800.0;
            match analyse_recording(&rec, AngleSource::TachoLess, &settings(nominal), None) {
                Ok(a) => {
                    let rpm = a.tacho.unwrap().speed_shaft_rpm;
                    println!("  nominal {nominal:.0}: accepted at {rpm:.1} rpm");
                    assert!(
                        (rpm / truth - 1.0).abs() < 0.005,
                        "{name} at the nominal {nominal:.0} rpm: a wrong speed {rpm:.1} rpm accepted (true {truth:.1})"
                    );
                }
                Err(TsaError::WrongSpeed {
                    message,
                    candidates_rpm,
                }) => {
                    println!("  nominal {nominal:.0}: refused, {message}");
                    assert!(
                        (candidates_rpm[0] / truth - 1.0).abs() < 0.005,
                        "{name} at {nominal:.0}: the refusal names {candidates_rpm:?}, not {truth:.1}"
                    );
                }
                Err(e) => println!("  nominal {nominal:.0}: refused, {e}"),
            }
        }
    }
}

/// Without a nominal: the search over 600–4000 rpm (a 6.7:1 range, every multiple of the
/// true speed in it) puts the true speed first on every record; where the second is too close
/// to call, it refuses listing the true speed first, and where it picks, it picks the truth.
#[test]
fn the_speed_search_finds_the_real_records_speed_without_a_nominal() {
    let Some(dir) = data_dir() else { return };
    let train = "32:80,48:64".parse().unwrap();
    for name in RECORDS {
        let rec = record(&dir, name);
        let truth = reference_rpm(&dir, name);
        let c = speed_search(&rec.vibration, rec.sample_rate, &train, 0, 600.0, 4000.0).unwrap();
        let list: Vec<(f64, f64)> = c
            .iter()
            .map(|c| (c.rpm.round(), (10.0 * c.score).round() / 10.0))
            .collect();
        println!("{name}: true {truth:.1} rpm, candidates (rpm, score) {list:?}");
        assert!((c[0].rpm / truth - 1.0).abs() < 0.005, "{name}: {list:?}");
        match pick_speed(&c) {
            Ok(rpm) => assert!(
                (rpm / truth - 1.0).abs() < 0.005,
                "{name}: {rpm} against {truth}"
            ),
            Err(TsaError::WrongSpeed {
                message,
                candidates_rpm,
            }) => {
                println!("  refused: {message}");
                assert!(
                    (candidates_rpm[0] / truth - 1.0).abs() < 0.005,
                    "{name}: {message}"
                );
            }
            Err(e) => panic!("{name}: {e}"),
        }
    }
}
