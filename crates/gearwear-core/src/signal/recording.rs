//! A sampled vibration signal with its optional tach waveform: what the TSA chain reads, the
//! virtual rig writes, and the file readers of `io::recording` load.

/// A recording: vibration and tach sampled at one rate.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Recording {
    /// Sample rate [Hz].
    pub sample_rate: f64,
    /// Time of the first sample on the record's clock [s]: the first value of a time column,
    /// else 0. Pulse times handed with a record are on the same clock (docs/model.md §8.1).
    pub start_time: f64,
    /// Vibration samples [unit of the file, m/s² from the rig].
    pub vibration: Vec<f64>,
    /// Tach waveform samples [V], if there is a tach channel.
    pub tach: Option<Vec<f64>>,
}

impl Recording {
    /// Refuses a record no analysis can use, naming the problem: a sample rate that is not a
    /// finite number > 0, a tach channel of another length than the vibration (the two are
    /// sampled together, one tach sample per vibration sample), or a vibration signal that
    /// [`check_vibration`] refuses (non-finite or constant).
    pub fn check(&self) -> Result<(), super::tsa::TsaError> {
        use super::tsa::TsaError;
        if !(self.sample_rate.is_finite() && self.sample_rate > 0.0) {
            return Err(TsaError::BadSetting {
                field: "sample rate",
                value: self.sample_rate,
                allowed: "a finite number > 0 Hz",
            });
        }
        if let Some(t) = &self.tach
            && t.len() != self.vibration.len()
        {
            return Err(TsaError::NoTach(format!(
                "the tach has {} samples and the vibration {}: they are sampled together, one tach sample per vibration sample",
                t.len(),
                self.vibration.len()
            )));
        }
        if let Some(t) = &self.tach {
            finite("tach", t)?;
        }
        check_vibration(&self.vibration)
    }
}

/// Refuses non-finite samples of the `what` signal `x`: how many, and the first index.
fn finite(what: &str, x: &[f64]) -> Result<(), super::tsa::TsaError> {
    let mut bad = x.iter().enumerate().filter(|(_, v)| !v.is_finite());
    if let Some((first, v)) = bad.next() {
        let count = 1 + bad.count();
        return Err(super::tsa::TsaError::NoTach(format!(
            "{count} of {} {what} samples {} not finite (NaN or infinite), the first at index {first} ({v})",
            x.len(),
            if count == 1 { "is" } else { "are" }
        )));
    }
    Ok(())
}

/// Refuses a vibration record that no analysis can use, with a message naming the problem:
/// non-finite samples (how many, and the first index: NaN or ±∞ poison every average and
/// spectrum), or a constant record ("constant: all N samples equal X": no line to find, no
/// variation to average — a disconnected sensor, a zero-filled export or the wrong column).
/// An empty record passes (its length is the caller's to check).
pub fn check_vibration(x: &[f64]) -> Result<(), super::tsa::TsaError> {
    use super::tsa::TsaError;
    finite("vibration", x)?;
    if let [first, rest @ ..] = x
        && !rest.is_empty()
        && rest.iter().all(|v| v == first)
    {
        return Err(TsaError::NoTach(format!(
            "the vibration is constant: all {} samples equal {first}, nothing to analyse (a disconnected sensor, a zero-filled record or the wrong column?)",
            x.len()
        )));
    }
    Ok(())
}
