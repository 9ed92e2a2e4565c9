//! Recorded vibration: a CSV reader over any `Read` (the caller opens the file), streaming row
//! by row, with errors that give the line number.
//!
//! Columns are chosen by 0-based index. The sample rate is either given or taken from a time
//! column (mean spacing; a non-increasing time is an error). A header line is detected when its
//! chosen columns are not numbers.

use std::io::Read;

/// Errors reading a recording.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum RecordingError {
    /// Malformed content.
    #[error("line {line}: {message}")]
    Bad {
        /// 1-based line number.
        line: usize,
        /// What is wrong.
        message: String,
    },
    /// Nothing usable in the file.
    #[error("the recording holds no data rows")]
    Empty,
    /// Bad column or rate settings.
    #[error("{0}")]
    Settings(String),
}

/// Which columns hold what.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CsvLayout {
    /// Time column [s], if any.
    pub time_col: Option<usize>,
    /// Vibration column.
    pub vib_col: usize,
    /// Raw tach waveform column, if any.
    pub tach_col: Option<usize>,
    /// Sample rate [Hz] when there is no time column.
    pub sample_rate: Option<f64>,
}

/// A loaded recording.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Recording {
    /// Sample rate [Hz].
    pub sample_rate: f64,
    /// Vibration samples [unit of the file].
    pub vibration: Vec<f64>,
    /// Tach waveform samples, if a tach column was given.
    pub tach: Option<Vec<f64>>,
}

/// Reads a CSV recording (comma, semicolon or tab separated; `#` lines are comments).
pub fn read_csv<R: Read>(input: R, layout: &CsvLayout) -> Result<Recording, RecordingError> {
    if layout.time_col.is_none() && layout.sample_rate.is_none() {
        return Err(RecordingError::Settings(
            "give a time column or a sample rate".into(),
        ));
    }
    if let Some(fs) = layout.sample_rate
        && !(fs.is_finite() && fs > 0.0)
    {
        return Err(RecordingError::Settings(format!(
            "sample rate {fs}: must be > 0 Hz"
        )));
    }
    let mut buf = std::io::BufReader::new(input);
    let mut first = Vec::new();
    use std::io::BufRead as _;
    // sniff the delimiter from the first non-comment line
    let mut sniff = String::new();
    loop {
        sniff.clear();
        let n = buf.read_line(&mut sniff).map_err(|e| RecordingError::Bad {
            line: 1,
            message: e.to_string(),
        })?;
        if n == 0 {
            return Err(RecordingError::Empty);
        }
        first.extend_from_slice(sniff.as_bytes());
        if !sniff.trim_start().starts_with('#') && !sniff.trim().is_empty() {
            break;
        }
    }
    let delim = [b',', b';', b'\t']
        .into_iter()
        .max_by_key(|d| sniff.bytes().filter(|b| b == d).count())
        .unwrap_or(b',');
    let chained = std::io::Cursor::new(first).chain(buf);
    let mut rdr = csv::ReaderBuilder::new()
        .delimiter(delim)
        .has_headers(false)
        .comment(Some(b'#'))
        .flexible(true)
        .trim(csv::Trim::All)
        .from_reader(chained);
    let mut rec = Recording {
        tach: layout.tach_col.map(|_| Vec::new()),
        ..Recording::default()
    };
    let mut times = Vec::new();
    let mut row = csv::StringRecord::new();
    let mut data_rows = 0usize;
    loop {
        let line = rdr.position().line() as usize;
        match rdr.read_record(&mut row) {
            Ok(false) => break,
            Ok(true) => {}
            Err(e) => {
                return Err(RecordingError::Bad {
                    line,
                    message: e.to_string(),
                });
            }
        }
        let line = row.position().map_or(line, |p| p.line() as usize);
        let get = |c: usize, what: &str| -> Result<Option<f64>, RecordingError> {
            match row.get(c) {
                None => Err(RecordingError::Bad {
                    line,
                    message: format!("no column {c} ({what}); the row has {} columns", row.len()),
                }),
                Some(s) => Ok(s.parse::<f64>().ok()),
            }
        };
        let v = get(layout.vib_col, "vibration")?;
        if v.is_none() && data_rows == 0 {
            continue; // header
        }
        let v = v
            .filter(|x| x.is_finite())
            .ok_or_else(|| RecordingError::Bad {
                line,
                message: format!(
                    "vibration column {}: `{}` is not a finite number",
                    layout.vib_col,
                    row.get(layout.vib_col).unwrap_or("")
                ),
            })?;
        rec.vibration.push(v);
        if let Some(c) = layout.time_col {
            let t =
                get(c, "time")?
                    .filter(|x| x.is_finite())
                    .ok_or_else(|| RecordingError::Bad {
                        line,
                        message: format!("time column {c} is not a finite number"),
                    })?;
            if times.last().is_some_and(|&p| t <= p) {
                return Err(RecordingError::Bad {
                    line,
                    message: format!("time {t} does not increase"),
                });
            }
            times.push(t);
        }
        if let (Some(c), Some(tach)) = (layout.tach_col, rec.tach.as_mut()) {
            let t =
                get(c, "tach")?
                    .filter(|x| x.is_finite())
                    .ok_or_else(|| RecordingError::Bad {
                        line,
                        message: format!("tach column {c} is not a finite number"),
                    })?;
            tach.push(t);
        }
        data_rows += 1;
    }
    if data_rows < 2 {
        return Err(RecordingError::Empty);
    }
    rec.sample_rate = match layout.sample_rate {
        Some(fs) => fs,
        None => (times.len() - 1) as f64 / (times[times.len() - 1] - times[0]),
    };
    Ok(rec)
}
