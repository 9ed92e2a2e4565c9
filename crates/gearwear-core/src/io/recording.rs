//! Recorded vibration: readers over any `Read` and writers over any `Write` (the caller opens
//! the file), streaming so a large file is read once, with errors that give the line number.
//!
//! * [`read_csv`]: delimited text (comma or semicolon, else runs of spaces and tabs; `#` lines
//!   are comments; only the first line may be a header; a UTF-8 byte-order mark before it is
//!   ignored). Columns are chosen by 0-based index. The sample rate is either given or taken
//!   from a time column (mean spacing; a non-increasing time is an error). A header line is
//!   detected when its chosen columns are not numbers. The fields are unquoted numbers, so the
//!   reader splits lines itself (the csv crate cannot express runs of spaces as one separator,
//!   which the PHM 2009 files use) and parses with the standard library's exact `f64` parser.
//! * [`read_phm09`]: the PHM Society 2009 gearbox challenge layout — three columns (input
//!   accelerometer, output accelerometer, tach at 10 pulses per input revolution), sampled at
//!   200 kHz / 3 = 66 666.67 Hz, no time column.
//! * [`read_wav`] (hound): PCM integer (scaled to ±1) or float WAV, mono or multichannel, with
//!   the vibration and tach channels chosen by index.
//! * [`write_csv`], [`write_wav`]: the same layouts written back (time, vibration, tach).
//!
//! Every reader refuses an empty file ([`RecordingError::EmptyFile`]) and a vibration signal
//! no analysis can use: non-finite or constant ([`crate::signal::check_vibration`]).

use std::io::{BufRead, Read, Seek, Write};

use super::csv::usable;
pub use super::csv::{
    CsvLayout, Dialect, NanPolicy, RecordingError, SLOWEST_PLAUSIBLE_RATE_HZ, TimeUnit,
    csv_columns, read_csv, read_csv_dialect, read_csv_header, read_csv_header_dialect,
};
pub use crate::signal::Recording;

/// A CSV column (or WAV channel) chosen by 0-based index or by its header name.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Column {
    /// 0-based index.
    Index(usize),
    /// Name in the header line (compared without surrounding blanks and quotes, ignoring
    /// case).
    Name(String),
}

impl std::str::FromStr for Column {
    type Err = std::convert::Infallible;
    /// A whole number is an index, anything else a name.
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        Ok(match s.trim().parse::<usize>() {
            Ok(i) => Column::Index(i),
            Err(_) => Column::Name(s.trim().to_string()),
        })
    }
}

impl Column {
    /// The 0-based index: itself, or the position of the name in `header`.
    pub fn resolve(&self, header: Option<&[String]>) -> Result<usize, RecordingError> {
        match self {
            Column::Index(i) => Ok(*i),
            Column::Name(n) => {
                let Some(h) = header else {
                    return Err(RecordingError::Settings(format!(
                        "column `{n}`: the file has no header line, give the column's number"
                    )));
                };
                h.iter()
                    .position(|c| c.eq_ignore_ascii_case(n))
                    .ok_or_else(|| {
                        RecordingError::Settings(format!(
                            "no column `{n}` in the header; it has: {}",
                            h.join(", ")
                        ))
                    })
            }
        }
    }
}

/// Channels of a WAV recording [-].
pub fn wav_channels<R: Read>(input: R) -> Result<usize, RecordingError> {
    let r = hound::WavReader::new(std::io::BufReader::new(input))
        .map_err(|e| RecordingError::Settings(format!("WAV: {e}")))?;
    Ok(r.spec().channels as usize)
}

/// Sample rate of the PHM 2009 gearbox data: 200 kHz / 3 [Hz].
pub const PHM09_SAMPLE_RATE: f64 = 200_000.0 / 3.0;
/// Tach pulses per input-shaft revolution in the PHM 2009 data [-].
pub const PHM09_PULSES_PER_REV: usize = 10;

/// Accelerometer of a PHM 2009 file.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Phm09Channel {
    /// Column 0: accelerometer on the input side.
    Input,
    /// Column 1: accelerometer on the output side.
    Output,
}

/// Reads a PHM 2009 gearbox file (three columns, see the module docs).
pub fn read_phm09<R: Read>(input: R, channel: Phm09Channel) -> Result<Recording, RecordingError> {
    read_csv(
        input,
        &CsvLayout {
            time_col: None,
            vib_col: match channel {
                Phm09Channel::Input => 0,
                Phm09Channel::Output => 1,
            },
            tach_col: Some(2),
            sample_rate: Some(PHM09_SAMPLE_RATE),
        },
    )
}

/// Reads a WAV recording: channel `vib_channel` as vibration and `tach_channel` as tach
/// (0-based). Integer PCM is scaled to ±1 full scale.
pub fn read_wav<R: Read>(
    input: R,
    vib_channel: usize,
    tach_channel: Option<usize>,
) -> Result<Recording, RecordingError> {
    let wav_err = |e: hound::Error| RecordingError::Settings(format!("WAV: {e}"));
    let mut input = std::io::BufReader::new(input);
    if input
        .fill_buf()
        .map_err(|e| wav_err(hound::Error::IoError(e)))?
        .is_empty()
    {
        return Err(RecordingError::EmptyFile);
    }
    let mut rd = hound::WavReader::new(input).map_err(wav_err)?;
    let spec = rd.spec();
    let ch = spec.channels as usize;
    for (what, c) in [("vibration", Some(vib_channel)), ("tach", tach_channel)] {
        if let Some(c) = c
            && c >= ch
        {
            return Err(RecordingError::Settings(format!(
                "WAV has {ch} channel(s); {what} channel {c} does not exist (0-based)"
            )));
        }
    }
    // the header's frame count is only a hint (a damaged header may claim billions)
    let frames = (rd.duration() as usize).min(1 << 22);
    let mut rec = Recording {
        start_time: 0.0,
        sample_rate: spec.sample_rate as f64,
        vibration: Vec::with_capacity(frames),
        tach: tach_channel.map(|_| Vec::with_capacity(frames)),
    };
    let mut push = |i: usize, v: f64| {
        let c = i % ch;
        if c == vib_channel {
            rec.vibration.push(v);
        }
        if Some(c) == tach_channel
            && let Some(t) = rec.tach.as_mut()
        {
            t.push(v);
        }
    };
    match spec.sample_format {
        hound::SampleFormat::Float => {
            for (i, v) in rd.samples::<f32>().enumerate() {
                let v = v.map_err(wav_err)? as f64;
                if !v.is_finite() {
                    return Err(RecordingError::Settings(format!(
                        "WAV sample {} (frame {}) is not finite",
                        i,
                        i / ch
                    )));
                }
                push(i, v);
            }
        }
        hound::SampleFormat::Int => {
            let full = (1i64 << (spec.bits_per_sample.clamp(1, 32) - 1)) as f64;
            for (i, v) in rd.samples::<i32>().enumerate() {
                push(i, v.map_err(wav_err)? as f64 / full);
            }
        }
    }
    if rec.vibration.len() < 2 {
        return Err(RecordingError::Empty);
    }
    if rec
        .tach
        .as_ref()
        .is_some_and(|t| t.len() != rec.vibration.len())
    {
        return Err(RecordingError::Settings(
            "WAV ends inside a frame: channels of unequal length".into(),
        ));
    }
    usable(rec, &format!("vibration channel {vib_channel}"))
}

/// Writes `time,vibration,tach` rows (a header line first; no tach column without a tach).
pub fn write_csv<W: Write>(out: W, rec: &Recording) -> std::io::Result<()> {
    let mut w = std::io::BufWriter::new(out);
    match &rec.tach {
        Some(_) => writeln!(w, "time_s,vibration,tach_v")?,
        None => writeln!(w, "time_s,vibration")?,
    }
    for (i, v) in rec.vibration.iter().enumerate() {
        let t = rec.start_time + i as f64 / rec.sample_rate;
        match &rec.tach {
            Some(k) => writeln!(w, "{t},{v},{}", k[i])?,
            None => writeln!(w, "{t},{v}")?,
        }
    }
    w.flush()
}

/// Writes a 32-bit float WAV: channel 0 vibration, channel 1 tach (if any). The sample rate is
/// rounded to whole hertz (the WAV header holds an integer).
pub fn write_wav<W: Write + Seek>(out: W, rec: &Recording) -> Result<(), RecordingError> {
    let wav_err = |e: hound::Error| RecordingError::Settings(format!("WAV: {e}"));
    let channels = if rec.tach.is_some() { 2 } else { 1 };
    let spec = hound::WavSpec {
        channels,
        sample_rate: rec.sample_rate.round().clamp(1.0, u32::MAX as f64) as u32,
        bits_per_sample: 32,
        sample_format: hound::SampleFormat::Float,
    };
    let mut w = hound::WavWriter::new(out, spec).map_err(wav_err)?;
    for (i, v) in rec.vibration.iter().enumerate() {
        w.write_sample(*v as f32).map_err(wav_err)?;
        if let Some(k) = &rec.tach {
            w.write_sample(k[i] as f32).map_err(wav_err)?;
        }
    }
    w.finalize().map_err(wav_err)
}
