//! MAT-files: the variables of a level-5 file written by the `matrw` crate (an independent
//! writer) read back, struct fields by dotted names, a variable that occurs twice, every
//! numeric class, the errors that list the variables; v7.3 (HDF5) by h5py read as its CSV.

use gearwear_core::io::matlab::{MatLayout, mat_variables, read_mat};
use matrw::{MatFile, matvar, save_matfile_v7};

fn signal(n: usize) -> Vec<f64> {
    (0..n)
        .map(|i| (i as f64 * 0.21).sin() + 0.1 * (i as f64 * 0.013).cos())
        .collect()
}

fn written(m: MatFile, compress: bool) -> Vec<u8> {
    static N: std::sync::atomic::AtomicUsize = std::sync::atomic::AtomicUsize::new(0);
    let k = N.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
    let dir = std::env::temp_dir().join(format!("gearwear-mat-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join(format!("m{k}.mat"));
    save_matfile_v7(path.to_str().unwrap(), m, compress).unwrap();
    let b = std::fs::read(&path).unwrap();
    let _ = std::fs::remove_file(&path);
    b
}

fn file(vib: &[f64], fs: f64, compress: bool) -> Vec<u8> {
    let mut m = MatFile::new();
    m.insert("vib", matvar!(vib.to_vec()));
    m.insert("tach", matvar!(vec![0.0; vib.len()]));
    m.insert("Head_1", matvar!({ SampFreq: fs, label: "rig" }));
    written(m, compress)
}

#[test]
fn variables_are_read_by_dotted_name_compressed_or_not() {
    let x = signal(3000);
    for compress in [false, true] {
        let bytes = file(&x, 25_600.0, compress);
        let layout = MatLayout {
            vib_var: Some("vib".into()),
            tach_var: Some("tach".into()),
            fs_var: Some("Head_1.SampFreq".into()),
            sample_rate: None,
        };
        let (rec, notes) = read_mat(&bytes, &layout).unwrap();
        assert_eq!(rec.vibration, x, "compress {compress}");
        assert_eq!(rec.sample_rate, 25_600.0);
        assert_eq!(rec.tach.as_ref().map(Vec::len), Some(3000));
        assert!(notes.is_empty(), "{notes:?}");
        let names: Vec<String> = mat_variables(&bytes)
            .unwrap()
            .iter()
            .map(|e| e.to_string())
            .collect();
        assert!(
            names.contains(&"Head_1.SampFreq (1×1 double = 25600)".to_string()),
            "{names:?}"
        );
    }
}

/// MATLAB's `load` keeps the last of two variables of one name: so does the reader.
#[test]
fn a_variable_written_twice_is_the_last_one() {
    let first = file(&signal(500), 1000.0, false);
    let later: Vec<f64> = signal(700).iter().map(|v| 2.0 * v).collect();
    let second = file(&later, 2000.0, false);
    let mut both = first.clone();
    both.extend_from_slice(&second[128..]);
    let layout = MatLayout {
        vib_var: Some("vib".into()),
        fs_var: Some("Head_1.SampFreq".into()),
        ..MatLayout::default()
    };
    let (rec, _) = read_mat(&both, &layout).unwrap();
    assert_eq!(rec.vibration, later);
    assert_eq!(rec.sample_rate, 2000.0);
    assert_eq!(
        mat_variables(&both)
            .unwrap()
            .iter()
            .filter(|e| e.name == "vib")
            .count(),
        1
    );
}

#[test]
fn every_numeric_class_reads_as_its_values() {
    let x: Vec<i16> = (0..64).map(|i| (i * 37 % 101 - 50) as i16).collect();
    let mut m = MatFile::new();
    m.insert("counts", matvar!(x.clone()));
    let f: Vec<f32> = (0..64).map(|i| i as f32 * 0.5).collect();
    m.insert("volts", matvar!(f.clone()));
    let bytes = written(m, false);
    let rec = |name: &str| {
        read_mat(
            &bytes,
            &MatLayout {
                vib_var: Some(name.into()),
                sample_rate: Some(100.0),
                ..MatLayout::default()
            },
        )
        .unwrap()
        .0
        .vibration
    };
    assert_eq!(
        rec("counts"),
        x.iter().map(|&v| f64::from(v)).collect::<Vec<_>>()
    );
    assert_eq!(
        rec("volts"),
        f.iter().map(|&v| f64::from(v)).collect::<Vec<_>>()
    );
}

#[test]
fn wrong_names_list_the_variables_and_a_broken_v73_names_the_conversion() {
    let bytes = file(&signal(300), 1000.0, false);
    let e = read_mat(
        &bytes,
        &MatLayout {
            vib_var: Some("vibration".into()),
            sample_rate: Some(1000.0),
            ..MatLayout::default()
        },
    )
    .unwrap_err()
    .to_string();
    assert!(
        e.contains("no variable `vibration`") && e.contains("vib (1×300 double)"),
        "{e}"
    );
    // two long vectors: which one is the vibration must be said
    let e = read_mat(
        &bytes,
        &MatLayout {
            sample_rate: Some(1e3),
            ..MatLayout::default()
        },
    )
    .unwrap_err()
    .to_string();
    assert!(e.contains("--vib-var"), "{e}");
    // without a rate: the scalars are shown with their values
    let e = read_mat(
        &bytes,
        &MatLayout {
            vib_var: Some("vib".into()),
            ..MatLayout::default()
        },
    )
    .unwrap_err()
    .to_string();
    assert!(
        e.contains("--fs-var") && e.contains("SampFreq (1×1 double = 1000)"),
        "{e}"
    );
    let e = read_mat(
        &bytes,
        &MatLayout {
            vib_var: Some("Head_1".into()),
            sample_rate: Some(1e3),
            ..MatLayout::default()
        },
    )
    .unwrap_err()
    .to_string();
    assert!(e.contains("struct, not a real numeric vector"), "{e}");
    // a v7.3 header without the HDF5 file behind it: named, with the conversion to try
    let mut v73 = vec![b' '; 128];
    v73[..19].copy_from_slice(b"MATLAB 7.3 MAT-file");
    v73[124..128].copy_from_slice(&[0x00, 0x02, b'I', b'M']);
    let e = read_mat(&v73, &MatLayout::default())
        .unwrap_err()
        .to_string();
    assert!(e.contains("v7.3") && e.contains("save(file, '-v7')"), "{e}");
    // damaged: a valid header, then garbage
    let mut bad = bytes[..128].to_vec();
    bad.extend_from_slice(&[0xAB; 64]);
    assert!(read_mat(&bad, &MatLayout::default()).is_err());
    assert!(read_mat(&bytes[..200], &MatLayout::default()).is_err());
    assert!(read_mat(b"", &MatLayout::default()).is_err());
}

/// The layout guessed from the variables: the tach by its name, the vibration the other long
/// vector, the sample rate a scalar named as one (in a struct too); nothing where nothing
/// fits.
#[test]
fn the_layout_is_guessed_from_the_names() {
    use gearwear_core::io::matlab::guess_layout;
    let bytes = file(&signal(300), 1000.0, false);
    let g = guess_layout(&mat_variables(&bytes).unwrap());
    assert_eq!(g.vib_var.as_deref(), Some("vib"));
    assert_eq!(g.tach_var.as_deref(), Some("tach"));
    assert_eq!(g.fs_var.as_deref(), Some("Head_1.SampFreq"));
    let mut m = MatFile::new();
    m.insert("DE_time", matvar!(signal(400)));
    m.insert("RPM", matvar!(1797.0));
    let g = guess_layout(&mat_variables(&written(m, true)).unwrap());
    assert_eq!(g.vib_var.as_deref(), Some("DE_time"));
    assert_eq!((g.tach_var, g.fs_var), (None, None));
}

/// A v7.3 file (HDF5 behind MATLAB's 512-byte header) written by h5py from the sample CSV
/// (tests/data/make_rig_sample_v73_mat.py): the same samples as the CSV, the struct field by its
/// dotted name, MATLAB's dimensions (1×N: HDF5 holds them reversed), the layout guessed.
#[test]
fn a_v73_file_written_by_h5py_reads_as_its_csv() {
    use gearwear_core::io::matlab::guess_layout;
    use gearwear_core::io::recording::{CsvLayout, read_csv};
    let data = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../tests/data");
    let bytes = std::fs::read(data.join("rig_sample_v73.mat")).unwrap();
    let csv = read_csv(
        std::fs::File::open(data.join("rig_sample.csv")).unwrap(),
        &CsvLayout {
            time_col: Some(0),
            vib_col: 1,
            tach_col: Some(2),
            sample_rate: None,
        },
    )
    .unwrap();
    let entries = mat_variables(&bytes).unwrap();
    let names: Vec<String> = entries.iter().map(|e| e.to_string()).collect();
    assert!(
        names.contains(&"vib (4803×1 double)".to_string())
            || names.contains(&"vib (1×4803 double)".to_string()),
        "{names:?}"
    );
    assert!(
        names
            .iter()
            .any(|n| n.starts_with("Head_1.SampFreq (1×1 double = 20000")),
        "{names:?}"
    );
    let g = guess_layout(&entries);
    assert_eq!(
        (
            g.vib_var.as_deref(),
            g.tach_var.as_deref(),
            g.fs_var.as_deref()
        ),
        (Some("vib"), Some("tach"), Some("Head_1.SampFreq"))
    );
    let (rec, _) = read_mat(&bytes, &g).unwrap();
    assert_eq!(rec.vibration, csv.vibration);
    assert_eq!(rec.tach, csv.tach);
    assert!((rec.sample_rate - csv.sample_rate).abs() < 1e-9 * csv.sample_rate);
    // a wrong name lists the v7.3 file's variables too
    let e = read_mat(
        &bytes,
        &MatLayout {
            vib_var: Some("accel".into()),
            sample_rate: Some(1e3),
            ..MatLayout::default()
        },
    )
    .unwrap_err()
    .to_string();
    assert!(
        e.contains("no variable `accel`") && e.contains("tach ("),
        "{e}"
    );
}

/// The files of tests/data written by other writers (tests/data/make_mat_writers.py, each read
/// back there by SciPy's loadmat, the independent reference).
fn writers_file(name: &str) -> Vec<u8> {
    let data = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../tests/data");
    std::fs::read(data.join(name)).unwrap()
}

/// The script's recording: 2048 samples at 20 480 Hz of sin(2π 475 t) + 0.25 sin(2π 950 t).
fn script_signal() -> Vec<f64> {
    (0..2048)
        .map(|i| {
            let t = i as f64 / 20480.0;
            (std::f64::consts::TAU * 475.0 * t).sin()
                + 0.25 * (std::f64::consts::TAU * 950.0 * t).sin()
        })
        .collect()
}

fn layout_data1() -> MatLayout {
    MatLayout {
        vib_var: Some("Data1".into()),
        fs_var: Some("Head_1.SampFreq".into()),
        ..MatLayout::default()
    }
}

#[test]
fn scipy_files_of_every_kind_read_compressed_or_not() {
    for name in ["mat_scipy_kinds.mat", "mat_scipy_kinds_z.mat"] {
        let bytes = writers_file(name);
        let (rec, _) = read_mat(&bytes, &layout_data1()).unwrap();
        assert_eq!(rec.sample_rate, 20480.0, "{name}");
        let want = script_signal();
        assert_eq!(rec.vibration.len(), want.len());
        let err = rec.vibration.iter().zip(&want).map(|(a, b)| (a - b).abs());
        assert!(err.fold(0.0, f64::max) < 1e-12, "{name}");
        let e = mat_variables(&bytes).unwrap();
        let find = |n: &str| {
            e.iter()
                .find(|v| v.name == n)
                .unwrap_or_else(|| panic!("{n}: {e:?}"))
        };
        let fields = e
            .iter()
            .filter(|v| v.name.matches('.').count() == 1 && v.name.starts_with("Head_1."));
        assert_eq!(fields.count(), 48, "{name}: the struct's 48 fields");
        assert_eq!(find("Head_1.Sub.Gain").scalar, Some(2.5));
        assert_eq!(find("Head_1.Unit").class, "char");
        assert_eq!(find("Head_1.Empty").dims, [0, 0]);
        assert_eq!(find("Head_1.Notes").class, "cell");
        assert_eq!(find("Head_1.Flag").class, "logical");
        assert_eq!(find("Head_1.Small").scalar, Some(-3.0));
        assert_eq!(find("Head_1.Z").scalar, None, "complex: no real value");
        assert_eq!(find("S").class, "sparse");
        assert_eq!(
            (find("Pair").class.as_str(), find("Pair").dims.as_slice()),
            ("struct", &[1, 2][..])
        );
    }
}

#[test]
fn a_libmatio_file_with_an_empty_field_and_a_variable_written_twice_reads_in_either_byte_order() {
    for name in ["mat_libmatio_like.mat", "mat_big_endian.mat"] {
        let bytes = writers_file(name);
        let (rec, _) = read_mat(&bytes, &layout_data1()).unwrap();
        assert_eq!(rec.sample_rate, 20480.0, "{name}");
        assert_eq!(rec.vibration, script_signal(), "{name}: the last Data1");
        let e = mat_variables(&bytes).unwrap();
        assert_eq!(e.iter().filter(|v| v.name == "Data1").count(), 1);
        let comment = e.iter().find(|v| v.name == "Head_1.Comment").unwrap();
        assert_eq!(comment.dims, [0, 0], "{name}");
    }
}

proptest::proptest! {
    #![proptest_config(proptest::prelude::ProptestConfig::with_cases(400))]
    /// Damaged files (bytes changed, cut, or lengths overwritten) give a message or a reading,
    /// never a panic: the reader checks every length against the bytes there are.
    #[test]
    fn damaged_mat_files_never_panic(
        which in 0usize..4,
        at in 0usize..20_000,
        byte in 0u8..=255,
        cut in 0usize..21_000,
        word in proptest::num::u32::ANY,
    ) {
        let names = ["mat_scipy_kinds.mat", "mat_scipy_kinds_z.mat", "mat_libmatio_like.mat", "mat_big_endian.mat"];
        let mut b = writers_file(names[which]);
        if b.len() > 128 {
            let i = 128 + at % (b.len() - 128);
            b[i] = byte;
            let j = 128 + (at * 7) % (b.len() - 128);
            let end = (j + 4).min(b.len());
            b[j..end].copy_from_slice(&word.to_le_bytes()[..end - j]);
        }
        b.truncate(cut.max(1));
        let _ = mat_variables(&b);
        let _ = read_mat(&b, &layout_data1());
    }
}
