//! Recordings: round trips, malformed files with line numbers, the sample files of each
//! format.

use gearwear_core::io::recording::{CsvLayout, RecordingError, read_csv};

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
        RecordingError::EmptyFile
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

mod formats {
    use gearwear_core::io::recording::{
        CsvLayout, PHM09_PULSES_PER_REV, PHM09_SAMPLE_RATE, Phm09Channel, Recording,
        RecordingError, read_csv, read_phm09, read_wav, write_csv, write_wav,
    };
    use gearwear_core::signal::report::{TsaSettings, analyse};

    fn data(name: &str) -> std::path::PathBuf {
        std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("../../tests/data")
            .join(name)
    }

    /// The three sample files under tests/data hold the same virtual-rig recording (CSV with
    /// time column, WAV float 2 channels, PHM 2009 layout with runs of spaces and tabs): all
    /// load to the same vibration (WAV to f32 precision, PHM to its 7 printed digits) and
    /// give the same TSA.
    #[test]
    fn sample_files_load_alike() {
        let csv = read_csv(
            std::fs::File::open(data("rig_sample.csv")).unwrap(),
            &CsvLayout {
                time_col: Some(0),
                vib_col: 1,
                tach_col: Some(2),
                sample_rate: None,
            },
        )
        .unwrap();
        let wav = read_wav(
            std::fs::File::open(data("rig_sample.wav")).unwrap(),
            0,
            Some(1),
        )
        .unwrap();
        let phm = read_phm09(
            std::fs::File::open(data("phm09_sample.txt")).unwrap(),
            Phm09Channel::Input,
        )
        .unwrap();
        assert_eq!(csv.vibration.len(), 4803);
        assert!((csv.sample_rate - 20_000.0).abs() < 1e-6);
        assert_eq!(wav.sample_rate, 20_000.0);
        assert_eq!(phm.sample_rate, PHM09_SAMPLE_RATE);
        assert_eq!(wav.vibration.len(), csv.vibration.len());
        assert_eq!(phm.vibration.len(), csv.vibration.len());
        for i in 0..csv.vibration.len() {
            let c = csv.vibration[i];
            assert!((wav.vibration[i] - c).abs() <= 1e-6 * c.abs().max(1.0));
            assert!((phm.vibration[i] - c).abs() <= 1e-6 * c.abs().max(1.0));
        }
        let out = read_phm09(
            std::fs::File::open(data("phm09_sample.txt")).unwrap(),
            Phm09Channel::Output,
        )
        .unwrap();
        assert!((out.vibration[10] + 0.5 * csv.vibration[10]).abs() < 1e-3);
        let set = TsaSettings {
            pulses_per_rev: PHM09_PULSES_PER_REV,
            teeth: 19,
            ..TsaSettings::default()
        };
        let a = analyse(&csv, None, &set, None).unwrap();
        let b = analyse(&wav, None, &set, None).unwrap();
        assert!(a.revolutions_averaged >= 5, "{}", a.revolutions_averaged);
        assert_eq!(a.revolutions_averaged, b.revolutions_averaged);
        for h in 0..3 {
            assert!(
                (a.mesh_harmonics[h] - b.mesh_harmonics[h]).abs()
                    < 1e-4 * a.mesh_harmonics[h].max(1.0)
            );
        }
    }

    #[test]
    fn wav_round_trip_float_and_int16() {
        let rec = Recording {
            start_time: 0.0,
            sample_rate: 8000.0,
            vibration: (0..1000).map(|i| (i as f64 * 0.05).sin() * 0.8).collect(),
            tach: Some(
                (0..1000)
                    .map(|i| if i % 100 < 50 { 1.0 } else { 0.0 })
                    .collect(),
            ),
        };
        let mut buf = std::io::Cursor::new(Vec::new());
        write_wav(&mut buf, &rec).unwrap();
        let back = read_wav(std::io::Cursor::new(buf.into_inner()), 0, Some(1)).unwrap();
        assert_eq!(back.sample_rate, 8000.0);
        for (a, b) in back.vibration.iter().zip(&rec.vibration) {
            assert!((a - b).abs() < 1e-7);
        }
        assert_eq!(back.tach.unwrap()[60], 0.0);
        // 16-bit PCM, mono: scaled to ±1 full scale
        let spec = hound::WavSpec {
            channels: 1,
            sample_rate: 1000,
            bits_per_sample: 16,
            sample_format: hound::SampleFormat::Int,
        };
        let mut buf = std::io::Cursor::new(Vec::new());
        {
            let mut w = hound::WavWriter::new(&mut buf, spec).unwrap();
            for v in [0i16, 16384, -32768, 100] {
                w.write_sample(v).unwrap();
            }
            w.finalize().unwrap();
        }
        let r = read_wav(std::io::Cursor::new(buf.into_inner()), 0, None).unwrap();
        assert_eq!(r.vibration, vec![0.0, 0.5, -1.0, 100.0 / 32768.0]);
        assert!(r.tach.is_none());
    }

    #[test]
    fn malformed_wav_and_phm_files() {
        let e = read_wav(&b"RIFF\x10\x00\x00\x00WAVEjunk"[..], 0, None).unwrap_err();
        assert!(e.to_string().starts_with("WAV:"), "{e}");
        assert_eq!(
            read_wav(&b""[..], 0, None).unwrap_err(),
            RecordingError::EmptyFile
        );
        let mut buf = std::io::Cursor::new(Vec::new());
        write_wav(
            &mut buf,
            &Recording {
                start_time: 0.0,
                sample_rate: 100.0,
                vibration: vec![0.0; 10],
                tach: None,
            },
        )
        .unwrap();
        let e = read_wav(std::io::Cursor::new(buf.into_inner()), 0, Some(1)).unwrap_err();
        assert!(e.to_string().contains("1 channel"), "{e}");
        // PHM with a missing tach column on line 3, and a word on line 2
        let e = read_phm09(&b"1 2 3\n4 5 6\n7 8\n"[..], Phm09Channel::Input).unwrap_err();
        assert!(matches!(e, RecordingError::Bad { line: 3, .. }), "{e}");
        let e = read_phm09(&b"1 2 3\n4 five 6\n"[..], Phm09Channel::Output).unwrap_err();
        assert!(matches!(e, RecordingError::Bad { line: 2, .. }), "{e}");
        assert_eq!(
            read_phm09(&b"\n\n"[..], Phm09Channel::Input).unwrap_err(),
            RecordingError::Empty
        );
    }

    #[test]
    fn csv_writer_round_trip() {
        let rec = Recording {
            start_time: 0.0,
            sample_rate: 500.0,
            vibration: vec![1.5, -2.25, 3.0],
            tach: Some(vec![0.0, 5.0, 0.0]),
        };
        let mut out = Vec::new();
        write_csv(&mut out, &rec).unwrap();
        let back = read_csv(
            &out[..],
            &CsvLayout {
                time_col: Some(0),
                vib_col: 1,
                tach_col: Some(2),
                sample_rate: None,
            },
        )
        .unwrap();
        assert_eq!(back, rec);
    }
}

/// An empty file is called empty by every reader (it used to be "no header line" when a column
/// was named, a WAV error for a WAV); a file of only comments and blank lines holds no data.
#[test]
fn an_empty_file_is_called_empty() {
    use gearwear_core::io::recording::{Column, read_csv_header, read_wav};
    let e = read_csv_header(&b""[..]).unwrap_err();
    assert_eq!(e, RecordingError::EmptyFile);
    assert!(e.to_string().contains("the file is empty"), "{e}");
    assert!(!e.to_string().contains("header"), "{e}");
    assert_eq!(
        read_csv_header(&b"# a comment\n\n"[..]).unwrap_err(),
        RecordingError::Empty
    );
    let e = read_csv(&b""[..], &LAYOUT).unwrap_err();
    assert!(e.to_string().contains("the file is empty"), "{e}");
    let e = read_wav(&b""[..], 0, None).unwrap_err();
    assert!(e.to_string().contains("the file is empty"), "{e}");
    // a file with data and no header still asks for the column's number
    assert_eq!(read_csv_header(&b"0,1\n"[..]).unwrap(), None);
    let e = Column::Name("time_s".into()).resolve(None).unwrap_err();
    assert!(e.to_string().contains("no header line"), "{e}");
}

/// A UTF-8 byte-order mark before the header (Excel's "CSV UTF-8") is read as if it were not
/// there: the first column keeps its name and the file loads as without the mark; a UTF-16
/// file is named as such.
#[test]
fn a_byte_order_mark_is_ignored() {
    use gearwear_core::io::recording::{Column, read_csv_header};
    let body: String = (0..200)
        .map(|i| {
            format!(
                "{},{},{}\n",
                i as f64 / 1000.0,
                (i as f64 * 0.3).sin(),
                i % 2
            )
        })
        .collect();
    let plain = format!("time_s,vibration,tach\n{body}");
    let bom = format!("\u{feff}{plain}");
    assert!(bom.as_bytes().starts_with(b"\xEF\xBB\xBF"));
    let h = read_csv_header(bom.as_bytes()).unwrap().unwrap();
    assert_eq!(h, ["time_s", "vibration", "tach"]);
    assert_eq!(
        Column::Name("time_s".into()).resolve(Some(&h)).unwrap(),
        0,
        "{h:?}"
    );
    let a = read_csv(plain.as_bytes(), &LAYOUT).unwrap();
    let b = read_csv(bom.as_bytes(), &LAYOUT).unwrap();
    assert_eq!(a, b);
    // a mark before data (no header) too
    let b = read_csv(format!("\u{feff}{body}").as_bytes(), &LAYOUT).unwrap();
    assert_eq!(a, b);
    let mut utf16 = vec![0xFF, 0xFE];
    for c in "time_s,vibration\n0,1\n".encode_utf16() {
        utf16.extend_from_slice(&c.to_le_bytes());
    }
    let e = read_csv(&utf16[..], &LAYOUT).unwrap_err();
    assert!(e.to_string().contains("UTF-16"), "{e}");
}

/// A constant or non-finite vibration signal is named as such: by the core's check (how many
/// samples, the first index; "constant: all N samples equal X") and by the readers, which
/// refuse it with the column or channel.
#[test]
fn a_constant_or_non_finite_vibration_is_named() {
    use gearwear_core::io::recording::{Recording, read_wav};
    use gearwear_core::signal::check_vibration;
    let e = check_vibration(&[0.0; 100]).unwrap_err().to_string();
    assert!(
        e.contains("constant") && e.contains("all 100 samples equal 0"),
        "{e}"
    );
    let e = check_vibration(&[2.5, 2.5, 2.5]).unwrap_err().to_string();
    assert!(e.contains("equal 2.5"), "{e}");
    let mut x: Vec<f64> = (0..50).map(|i| (i as f64).sin()).collect();
    x[7] = f64::NAN;
    x[20] = f64::INFINITY;
    let e = check_vibration(&x).unwrap_err().to_string();
    assert!(
        e.contains("2 of 50") && e.contains("not finite") && e.contains("index 7"),
        "{e}"
    );
    assert!(check_vibration(&[0.0, 1e-12]).is_ok());
    assert!(check_vibration(&[]).is_ok());
    // the CSV reader
    let text: String = (0..100)
        .map(|i| format!("{},0,{}\n", i as f64 / 1000.0, i % 2))
        .collect();
    let e = read_csv(text.as_bytes(), &LAYOUT).unwrap_err().to_string();
    assert!(
        e.contains("constant") && e.contains("vibration column 1"),
        "{e}"
    );
    // the WAV reader: all-zero integer PCM
    let spec = hound::WavSpec {
        channels: 1,
        sample_rate: 1000,
        bits_per_sample: 16,
        sample_format: hound::SampleFormat::Int,
    };
    let mut buf = std::io::Cursor::new(Vec::new());
    {
        let mut w = hound::WavWriter::new(&mut buf, spec).unwrap();
        for _ in 0..100 {
            w.write_sample(0i16).unwrap();
        }
        w.finalize().unwrap();
    }
    let e = read_wav(std::io::Cursor::new(buf.into_inner()), 0, None)
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("constant") && e.contains("vibration channel 0"),
        "{e}"
    );
    // a record's own check: the sample rate, the tach's length, then the vibration
    let rec = |fs: f64, n_tach: usize, vib: Vec<f64>| Recording {
        sample_rate: fs,
        start_time: 0.0,
        vibration: vib,
        tach: Some(vec![0.0; n_tach]),
    };
    let vib: Vec<f64> = (0..1000).map(|i| (i as f64 * 0.1).sin()).collect();
    assert!(rec(1000.0, 1000, vib.clone()).check().is_ok());
    let e = rec(0.0, 1000, vib.clone()).check().unwrap_err().to_string();
    assert!(e.contains("sample rate") && e.contains("> 0"), "{e}");
    let e = rec(1000.0, 10, vib).check().unwrap_err().to_string();
    assert!(
        e.contains("tach has 10 samples") && e.contains("vibration 1000"),
        "{e}"
    );
    let e = rec(1000.0, 1000, vec![0.0; 1000])
        .check()
        .unwrap_err()
        .to_string();
    assert!(e.contains("constant"), "{e}");
}

/// The column count a reader guesses the layout from: header or first data row, a BOM and
/// comments skipped, any of the separators.
#[test]
fn the_column_count_guesses_the_layout() {
    use gearwear_core::io::recording::{RecordingError, csv_columns};
    assert_eq!(csv_columns(&b"time_s,vib\n0,1\n"[..]).unwrap(), 2);
    assert_eq!(
        csv_columns(&b"\xEF\xBB\xBF# note\n\n0 1 2\n"[..]).unwrap(),
        3
    );
    assert_eq!(csv_columns(&b"0;1;0.5\n"[..]).unwrap(), 3);
    assert!(matches!(
        csv_columns(&b""[..]),
        Err(RecordingError::EmptyFile)
    ));
}

/// The dialects of loggers and spreadsheets: a European Excel CSV (semicolons, decimal
/// commas, a preamble), missing values skipped or refused by line, a time column in
/// milliseconds named by its header, by the option, or refused with the rate it would give.
#[test]
fn csv_dialects_read_the_same_record() {
    use gearwear_core::io::recording::{Dialect, NanPolicy, TimeUnit, read_csv_dialect};
    let fs = 20_000.0;
    let n = 400;
    let x = |i: usize| (i as f64 * 0.37).sin() + 0.25 * (i as f64 * 0.05).cos();
    let plain: String = std::iter::once("time_s,vibration,tach\n".to_string())
        .chain((0..n).map(|i| format!("{},{},{}\n", i as f64 / fs, x(i), i % 2)))
        .collect();
    let want = read_csv(plain.as_bytes(), &LAYOUT).unwrap();
    // Excel, German locale: a preamble, semicolons, decimal commas
    let mut euro = String::from("Messung 12\nGerät: Logger 3\n");
    euro.push_str("Zeit [s];Beschleunigung;Tacho\n");
    for i in 0..n {
        let row = format!("{};{};{}\n", i as f64 / fs, x(i), i % 2);
        euro.push_str(&row.replace('.', ","));
    }
    let d = Dialect {
        skip_rows: 2,
        ..Dialect::default()
    };
    let (got, notes) = read_csv_dialect(euro.as_bytes(), &LAYOUT, &d).unwrap();
    assert_eq!(got, want);
    assert!(
        notes.iter().any(|n| n.contains("decimal comma")),
        "{notes:?}"
    );
    let given = Dialect {
        skip_rows: 2,
        delimiter: Some(b';'),
        decimal: Some(b','),
        ..Dialect::default()
    };
    assert_eq!(
        read_csv_dialect(euro.as_bytes(), &LAYOUT, &given)
            .unwrap()
            .0,
        want
    );
    // without the preamble skipped, its first line is refused as data, naming the option
    let e = read_csv_dialect(euro.as_bytes(), &LAYOUT, &Dialect::default()).unwrap_err();
    assert!(
        e.to_string().contains("line 1") && e.to_string().contains("--skip-rows"),
        "{e}"
    );
    // a separator that is also the decimal mark
    let both = Dialect {
        delimiter: Some(b','),
        decimal: Some(b','),
        ..Dialect::default()
    };
    assert!(read_csv_dialect(plain.as_bytes(), &LAYOUT, &both).is_err());

    // one NaN row: refused on its line by default, filled with --nan skip
    let mut lines: Vec<String> = plain.lines().map(str::to_string).collect();
    let hole = 101; // data row 100
    lines[hole] = format!("{},NaN,{}", 100.0 / fs, 0);
    let holed = lines.join("\n") + "\n";
    let e = read_csv(holed.as_bytes(), &LAYOUT).unwrap_err().to_string();
    assert!(e.contains("line 102") && e.contains("--nan skip"), "{e}");
    let skip = Dialect {
        nan: NanPolicy::Skip,
        ..Dialect::default()
    };
    let (got, notes) = read_csv_dialect(holed.as_bytes(), &LAYOUT, &skip).unwrap();
    assert_eq!(got.vibration.len(), n);
    assert!((got.sample_rate - fs).abs() < 1e-6 * fs);
    let mid = 0.5 * (x(99) + x(101));
    assert!(
        (got.vibration[100] - mid).abs() < 1e-12,
        "{}",
        got.vibration[100]
    );
    assert_eq!(got.vibration[99], x(99));
    assert!(notes.iter().any(|m| m.contains("line 102")), "{notes:?}");

    // the time in milliseconds
    let ms: String = std::iter::once("t,vibration,tach\n".to_string())
        .chain((0..n).map(|i| format!("{},{},{}\n", i as f64 / fs * 1e3, x(i), i % 2)))
        .collect();
    let e = read_csv(ms.as_bytes(), &LAYOUT).unwrap_err().to_string();
    assert!(
        e.contains("20.0000 Hz if it counts seconds") && e.contains("20000.0 Hz (--time-unit ms)"),
        "{e}"
    );
    let as_ms = Dialect {
        time_unit: Some(TimeUnit::Milliseconds),
        ..Dialect::default()
    };
    let got = read_csv_dialect(ms.as_bytes(), &LAYOUT, &as_ms).unwrap().0;
    assert!(
        (got.sample_rate - fs).abs() < 1e-6 * fs,
        "{}",
        got.sample_rate
    );
    assert_eq!(got.vibration, want.vibration);
    let named = ms.replacen("t,", "time_ms,", 1);
    let (got, notes) = read_csv_dialect(named.as_bytes(), &LAYOUT, &Dialect::default()).unwrap();
    assert!((got.sample_rate - fs).abs() < 1e-6 * fs);
    assert!(notes.iter().any(|m| m.contains("time_ms")), "{notes:?}");
}
