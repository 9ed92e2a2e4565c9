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
