//! MATLAB MAT-files (level 5: the `-v6` and `-v7` formats, compressed or not, as MATLAB and
//! `scipy.io.savemat` write them) read with the pure-Rust `matrw` crate, so the browser build
//! reads them too. The v7.3 format is an HDF5 container and is refused with the conversion to
//! make.
//!
//! Variables are named as in MATLAB, struct fields by dotted names (`Head_1.SampFreq`). A
//! variable that occurs twice in a file is the last one, as MATLAB's `load` keeps it. The
//! vibration is a real numeric vector (1×N or N×1, any numeric class, converted to `f64`); the
//! sample rate a real scalar variable or a number given.

use super::csv::{Recording, RecordingError};

/// Which variables hold what.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct MatLayout {
    /// Vibration vector; `None`: the file's only real vector of 16 samples or more.
    pub vib_var: Option<String>,
    /// Raw tach waveform vector, if any (same length as the vibration).
    pub tach_var: Option<String>,
    /// Scalar variable holding the sample rate [Hz].
    pub fs_var: Option<String>,
    /// Sample rate [Hz] (instead of `fs_var`).
    pub sample_rate: Option<f64>,
}

/// One variable of a MAT-file as listed to a user.
#[derive(Debug, Clone, PartialEq)]
pub struct MatEntry {
    /// Dotted name.
    pub name: String,
    /// Dimensions (rows, columns, …).
    pub dims: Vec<usize>,
    /// What it is: the numeric class (`double`, `int16`, …), `char`, `struct`, `cell`,
    /// `sparse` or `unsupported`.
    pub class: String,
    /// Its value when it is a real numeric scalar.
    pub scalar: Option<f64>,
}

impl std::fmt::Display for MatEntry {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let dims: Vec<String> = self.dims.iter().map(usize::to_string).collect();
        write!(f, "{} ({} {}", self.name, dims.join("×"), self.class)?;
        if let Some(v) = self.scalar {
            write!(f, " = {v}")?;
        }
        write!(f, ")")
    }
}

/// Whether `bytes` start like a MAT-file (the 116-byte text header of level 5 and v7.3).
pub fn is_mat_file(bytes: &[u8]) -> bool {
    bytes.starts_with(b"MATLAB 5.0 MAT-file") || bytes.starts_with(b"MATLAB 7.3 MAT-file")
}

fn parse(bytes: &[u8]) -> Result<matrw::MatFile, RecordingError> {
    if bytes.is_empty() {
        return Err(RecordingError::EmptyFile);
    }
    let v73 = bytes.len() >= 128 && bytes[124..128] == [0x00, 0x02, b'I', b'M']
        || bytes.len() >= 128 && bytes[124..128] == [0x02, 0x00, b'M', b'I']
        || bytes.starts_with(b"MATLAB 7.3");
    if v73 {
        return Err(RecordingError::Settings(
            "a MATLAB v7.3 (HDF5) MAT-file is not read: save it as v7 in MATLAB \
             (save(file, '-v7')), or load it in Python (h5py or mat73) and write it with \
             scipy.io.savemat"
                .into(),
        ));
    }
    if bytes.len() < 128 || !bytes.starts_with(b"MATLAB") {
        return Err(RecordingError::Settings(
            "not a MAT-file (it does not start with MATLAB's 128-byte header)".into(),
        ));
    }
    // The header's first 116 bytes are descriptive text; the crate expects MATLAB's own
    // wording ("MATLAB 5.0 MAT-file, Platform: …") where other writers differ (SciPy omits
    // the comma), so the text is replaced by MATLAB's before parsing.
    let mut owned = bytes.to_vec();
    let text = b"MATLAB 5.0 MAT-file, Platform: any";
    owned[..116].fill(b' ');
    owned[..text.len()].copy_from_slice(text);
    // the crate may panic on a damaged file; the panic is turned into an error
    std::panic::catch_unwind(move || matrw::load_matfile_from_u8(&owned))
        .map_err(|_| RecordingError::Settings("damaged MAT-file: it could not be parsed".into()))?
        .map_err(|e| RecordingError::Settings(format!("MAT-file: {e}")))
}

fn class_of(v: &matrw::MatVariable) -> &'static str {
    use matrw::{MatVariable as V, MatlabType as T};
    match v {
        V::NumericArray(a) => match a.numeric_type() {
            T::U8(_) => "uint8",
            T::I8(_) => "int8",
            T::U16(_) => "uint16",
            T::I16(_) => "int16",
            T::U32(_) => "uint32",
            T::I32(_) => "int32",
            T::U64(_) => "uint64",
            T::I64(_) => "int64",
            T::F32(_) => "single",
            T::F64(_) => "double",
            T::UTF8(_) | T::UTF16(_) => "char",
            T::BOOL(_) => "logical",
        },
        V::SparseArray(_) => "sparse",
        V::Structure(_) | V::StructureArray(_) => "struct",
        V::CellArray(_) => "cell",
        V::Compressed(c) => class_of(&c.value),
        V::Null | V::Unsupported => "unsupported",
    }
}

/// The real values of a numeric array as `f64` (`None` for complex, char and other types).
fn values(v: &matrw::MatVariable) -> Option<Vec<f64>> {
    use matrw::{MatVariable as V, MatlabType as T};
    let a = match v {
        V::NumericArray(a) if !a.is_complex() => a,
        V::Compressed(c) => return values(&c.value),
        _ => return None,
    };
    Some(match a.numeric_type() {
        T::U8(x) => x.iter().map(|&v| f64::from(v)).collect(),
        T::I8(x) => x.iter().map(|&v| f64::from(v)).collect(),
        T::U16(x) => x.iter().map(|&v| f64::from(v)).collect(),
        T::I16(x) => x.iter().map(|&v| f64::from(v)).collect(),
        T::U32(x) => x.iter().map(|&v| f64::from(v)).collect(),
        T::I32(x) => x.iter().map(|&v| f64::from(v)).collect(),
        T::U64(x) => x.iter().map(|&v| v as f64).collect(),
        T::I64(x) => x.iter().map(|&v| v as f64).collect(),
        T::F32(x) => x.iter().map(|&v| f64::from(v)).collect(),
        T::F64(x) => x.clone(),
        T::UTF8(_) | T::UTF16(_) | T::BOOL(_) => return None,
    })
}

/// The fields of a struct (a 1×1 struct array too); `None` for anything else.
fn fields(v: &matrw::MatVariable) -> Option<Vec<(&String, &matrw::MatVariable)>> {
    use matrw::MatVariable as V;
    match v {
        V::Structure(s) => Some(s.value.iter().collect()),
        V::StructureArray(a) if a.value.len() == 1 => fields(&a.value[0]),
        V::Compressed(c) => fields(&c.value),
        _ => None,
    }
}

fn dims(v: &matrw::MatVariable) -> Vec<usize> {
    use matrw::MatVariable as V;
    match v {
        V::NumericArray(a) => a.dim.clone(),
        V::SparseArray(a) => a.dim.clone(),
        V::StructureArray(a) => a.dim.clone(),
        V::CellArray(a) => a.dim.clone(),
        V::Structure(_) => vec![1, 1],
        V::Compressed(c) => dims(&c.value),
        V::Null | V::Unsupported => vec![0, 0],
    }
}

fn list_into(prefix: &str, v: &matrw::MatVariable, out: &mut Vec<MatEntry>) {
    let scalar = values(v).filter(|x| x.len() == 1).map(|x| x[0]);
    out.push(MatEntry {
        name: prefix.to_string(),
        dims: dims(v),
        class: class_of(v).to_string(),
        scalar,
    });
    for (name, f) in fields(v).into_iter().flatten() {
        list_into(&format!("{prefix}.{name}"), f, out);
    }
}

/// The variables of a MAT-file, struct fields as dotted names, in file order (a name that
/// occurs twice listed once, with its last value).
pub fn mat_variables(bytes: &[u8]) -> Result<Vec<MatEntry>, RecordingError> {
    let m = parse(bytes)?;
    let mut out = Vec::new();
    for (name, v) in m.iter() {
        list_into(name, v, &mut out);
    }
    Ok(out)
}

/// The variable of dotted name `name`.
fn find<'a>(m: &'a matrw::MatFile, name: &str) -> Option<&'a matrw::MatVariable> {
    let mut parts = name.split('.');
    let top = parts.next()?;
    let mut v = m.iter().find(|(k, _)| *k == top).map(|(_, v)| v)?;
    for p in parts {
        v = fields(v)?.into_iter().find(|(k, _)| *k == p)?.1;
    }
    Some(v)
}

fn listing(m: &matrw::MatFile) -> String {
    let mut all = Vec::new();
    for (name, v) in m.iter() {
        list_into(name, v, &mut all);
    }
    if all.is_empty() {
        return "the file holds no variables".into();
    }
    let shown: Vec<String> = all.iter().take(40).map(|e| e.to_string()).collect();
    let more = all.len().saturating_sub(40);
    format!(
        "the file has: {}{}",
        shown.join(", "),
        if more > 0 {
            format!(" and {more} more")
        } else {
            String::new()
        }
    )
}

/// The real vector `name` (1×N or N×1).
fn vector(m: &matrw::MatFile, name: &str, what: &str) -> Result<Vec<f64>, RecordingError> {
    let v = find(m, name).ok_or_else(|| {
        RecordingError::Settings(format!("no variable `{name}` ({what}); {}", listing(m)))
    })?;
    let d = dims(v);
    let x = values(v).ok_or_else(|| {
        RecordingError::Settings(format!(
            "`{name}` ({what}) is {}, not a real numeric vector",
            class_of(v)
        ))
    })?;
    if d.iter().filter(|&&n| n > 1).count() > 1 {
        let ds: Vec<String> = d.iter().map(usize::to_string).collect();
        return Err(RecordingError::Settings(format!(
            "`{name}` ({what}) is a {} matrix, not a vector: save one channel as its own \
             variable",
            ds.join("×")
        )));
    }
    Ok(x)
}

/// The vibration variable's name: the given one, else the file's only real vector of 16
/// samples or more.
fn vibration_name(m: &matrw::MatFile, layout: &MatLayout) -> Result<String, RecordingError> {
    if let Some(v) = &layout.vib_var {
        return Ok(v.clone());
    }
    let mut all = Vec::new();
    for (name, v) in m.iter() {
        list_into(name, v, &mut all);
    }
    let long: Vec<&MatEntry> = all
        .iter()
        .filter(|e| {
            e.dims.iter().filter(|&&n| n > 1).count() == 1
                && e.dims.iter().product::<usize>() >= 16
                && !matches!(e.class.as_str(), "char" | "struct" | "cell" | "sparse")
        })
        .filter(|e| e.name.split('.').next() != layout.tach_var.as_deref())
        .collect();
    match long.as_slice() {
        [one] => Ok(one.name.clone()),
        _ => Err(RecordingError::Settings(format!(
            "give the vibration variable (--vib-var NAME); {}",
            listing(m)
        ))),
    }
}

/// Reads a recording from a MAT-file's bytes (see the module docs): the recording and notes
/// (which variable was taken when none was named).
pub fn read_mat(
    bytes: &[u8],
    layout: &MatLayout,
) -> Result<(Recording, Vec<String>), RecordingError> {
    let m = parse(bytes)?;
    let mut notes = Vec::new();
    let vib_name = vibration_name(&m, layout)?;
    if layout.vib_var.is_none() {
        notes.push(format!(
            "vibration from `{vib_name}`, the file's only long vector"
        ));
    }
    let vibration = vector(&m, &vib_name, "vibration")?;
    let tach = match &layout.tach_var {
        Some(t) => {
            let x = vector(&m, t, "tach")?;
            if x.len() != vibration.len() {
                return Err(RecordingError::Settings(format!(
                    "tach `{t}` has {} samples, the vibration `{vib_name}` {}: they must be \
                     sampled together",
                    x.len(),
                    vibration.len()
                )));
            }
            Some(x)
        }
        None => None,
    };
    let sample_rate = match (&layout.fs_var, layout.sample_rate) {
        (Some(_), Some(_)) => {
            return Err(RecordingError::Settings(
                "give the sample rate as a variable or as a number, not both".into(),
            ));
        }
        (None, Some(fs)) => fs,
        (Some(name), None) => {
            let x = vector(&m, name, "sample rate")?;
            match x.as_slice() {
                [fs] => *fs,
                _ => {
                    return Err(RecordingError::Settings(format!(
                        "`{name}` (sample rate) holds {} values, not one",
                        x.len()
                    )));
                }
            }
        }
        (None, None) => {
            return Err(RecordingError::Settings(format!(
                "give the sample rate: --fs HZ or --fs-var NAME; {}",
                listing(&m)
            )));
        }
    };
    if !(sample_rate.is_finite() && sample_rate > 0.0) {
        return Err(RecordingError::Settings(format!(
            "sample rate {sample_rate}: must be > 0 Hz"
        )));
    }
    if vibration.len() < 2 {
        return Err(RecordingError::Empty);
    }
    let rec = Recording {
        sample_rate,
        start_time: 0.0,
        vibration,
        tach,
    };
    let rec = super::csv::usable(rec, &format!("variable `{vib_name}`"))?;
    Ok((rec, notes))
}

/// The layout guessed from a file's variables (what an app fills in when a file arrives, for
/// the user to correct): the tach is a long vector whose name says tach, key, pulse or
/// trigger; the vibration the other long vector (the only one, or the first of several); the
/// sample rate a real scalar named fs, sf, rate, samp(ling)freq, sample(_)rate or
/// sampling_rate (in any struct). `None` where nothing fits.
pub fn guess_layout(entries: &[MatEntry]) -> MatLayout {
    let leaf = |e: &MatEntry| {
        e.name
            .rsplit('.')
            .next()
            .unwrap_or_default()
            .to_lowercase()
            .replace('_', "")
    };
    let long: Vec<&MatEntry> = entries
        .iter()
        .filter(|e| {
            e.dims.iter().filter(|&&n| n > 1).count() == 1
                && e.dims.iter().product::<usize>() >= 16
                && !matches!(e.class.as_str(), "char" | "struct" | "cell" | "sparse")
        })
        .collect();
    let is_tach = |e: &MatEntry| {
        let n = leaf(e);
        ["tach", "key", "puls", "trigger", "trig"]
            .iter()
            .any(|w| n.contains(w))
    };
    let tach = long.iter().find(|e| is_tach(e)).map(|e| e.name.clone());
    let vib = long.iter().find(|e| !is_tach(e)).map(|e| e.name.clone());
    let fs_var = entries
        .iter()
        .filter(|e| e.scalar.is_some_and(|v| v > 0.0))
        .find(|e| {
            matches!(
                leaf(e).as_str(),
                "fs" | "sf" | "rate" | "sampfreq" | "samplingfreq" | "samplerate" | "samplingrate"
            )
        })
        .map(|e| e.name.clone());
    MatLayout {
        vib_var: vib,
        tach_var: tach,
        fs_var,
        sample_rate: None,
    }
}
