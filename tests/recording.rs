//! CSV recordings: round trip, malformed files with line numbers, and the `tsa` command on a
//! generated recording.

use gearwear::core::recording::{CsvLayout, RecordingError, read_csv};
use std::f64::consts::TAU;

const LAYOUT: CsvLayout = CsvLayout {
    time_col: Some(0),
    vib_col: 1,
    tach_col: Some(2),
    sample_rate: None,
};

#[test]
fn round_trip_with_header_comments_and_delimiters() {
    for delim in [",", ";", "\t"] {
        let mut text = String::from("# rig recording\n");
        text.push_str(&format!("time{delim}accel{delim}tach\n"));
        let fs = 1000.0;
        let rows: Vec<(f64, f64, f64)> = (0..500)
            .map(|i| {
                (
                    i as f64 / fs,
                    (i as f64 * 0.1).sin(),
                    if i % 50 < 25 { 5.0 } else { 0.0 },
                )
            })
            .collect();
        for (t, a, k) in &rows {
            text.push_str(&format!("{t}{delim}{a}{delim}{k}\n"));
        }
        let r = read_csv(text.as_bytes(), &LAYOUT).unwrap();
        assert!(
            (r.sample_rate - fs).abs() < 1e-6 * fs,
            "{delim:?}: {}",
            r.sample_rate
        );
        assert_eq!(r.vibration.len(), rows.len());
        for (v, row) in r.vibration.iter().zip(&rows) {
            assert_eq!(*v, row.1);
        }
        assert_eq!(r.tach.as_ref().unwrap()[30], 0.0);
    }
}

#[test]
fn malformed_files_name_the_line() {
    let e = read_csv("t,a,k\n0,1,0\n0.001,x,0\n".as_bytes(), &LAYOUT).unwrap_err();
    assert!(matches!(e, RecordingError::Bad { line: 3, .. }), "{e}");
    assert!(e.to_string().contains("line 3"));
    let e = read_csv("0,1,0\n0.001,2\n".as_bytes(), &LAYOUT).unwrap_err();
    assert!(
        e.to_string().contains("line 2") && e.to_string().contains("column 2"),
        "{e}"
    );
    let e = read_csv("0,1,0\n0,2,0\n".as_bytes(), &LAYOUT).unwrap_err();
    assert!(e.to_string().contains("does not increase"), "{e}");
    assert_eq!(
        read_csv("".as_bytes(), &LAYOUT).unwrap_err(),
        RecordingError::Empty
    );
    assert_eq!(
        read_csv("# only a comment\n".as_bytes(), &LAYOUT).unwrap_err(),
        RecordingError::Empty
    );
    let no_rate = CsvLayout {
        time_col: None,
        vib_col: 0,
        tach_col: None,
        sample_rate: None,
    };
    assert!(matches!(
        read_csv("1\n2\n".as_bytes(), &no_rate),
        Err(RecordingError::Settings(_))
    ));
    let e = read_csv("0,inf,0\n".as_bytes(), &LAYOUT).unwrap_err();
    assert!(e.to_string().contains("finite"), "{e}");
}

#[test]
fn tsa_command_recovers_the_mesh_order() {
    let fs = 10_000.0;
    let shaft = 25.0;
    let n = (4.0 * fs) as usize;
    let mut text = String::from("accel,tach\n");
    for i in 0..n {
        let t = i as f64 / fs;
        let a = 2.0 * (TAU * 19.0 * shaft * t).sin() + 0.5 * (TAU * 38.0 * shaft * t + 0.4).sin();
        let tach = if (t * shaft).fract() < 0.2 { 5.0 } else { 0.0 };
        text.push_str(&format!("{a},{tach}\n"));
    }
    let dir = std::env::temp_dir().join(format!("gearwear-tsa-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("rec.csv");
    std::fs::write(&path, text).unwrap();
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_gearwear"))
        .args([
            "tsa",
            "--input",
            path.to_str().unwrap(),
            "--fs",
            "10000",
            "--vib-col",
            "0",
            "--tach-col",
            "1",
            "--teeth",
            "19",
            "--json",
        ])
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let h = v["mesh_harmonics"].as_array().unwrap();
    // the tach edge is located to a fraction of a sample, so the averaged orders are exact to ~1 %
    assert!((h[0].as_f64().unwrap() - 2.0).abs() < 0.02 * 2.0, "{h:?}");
    assert!((h[1].as_f64().unwrap() - 0.5).abs() < 0.02 * 0.5, "{h:?}");
    assert!((v["speed_rpm"]["mean"].as_f64().unwrap() - 1500.0).abs() < 1.0);
    assert!(v["revolutions_averaged"].as_u64().unwrap() >= 98);
    let bad = std::process::Command::new(env!("CARGO_BIN_EXE_gearwear"))
        .args([
            "tsa",
            "--input",
            path.to_str().unwrap(),
            "--fs",
            "10000",
            "--vib-col",
            "5",
            "--tach-col",
            "1",
            "--teeth",
            "19",
        ])
        .output()
        .unwrap();
    assert_eq!(bad.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&bad.stderr).contains("line 1"));
    std::fs::remove_dir_all(&dir).ok();
}
