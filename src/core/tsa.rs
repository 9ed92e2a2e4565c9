//! Tachometer processing and Time Synchronous Averaging (physics.md §8).
//!
//! * [`pulse_times`]: rising edges of a raw tach waveform with a hysteresis (Schmitt) trigger;
//!   each edge time is placed by linear interpolation between the two samples that straddle
//!   the upper threshold (sub-sample accuracy).
//! * [`synchronous_average`]: the shaft phase is interpolated linearly through the pulse times
//!   (one pulse = 1/PPR revolution); each whole revolution k is resampled at N_s equal angle
//!   steps t_{k,j} (phase k + j/N_s) with linear or cubic (Catmull–Rom) interpolation of the
//!   signal, and the M revolutions are averaged: x̄_j = (1/M) Σ_k x(t_{k,j}). Asynchronous noise
//!   falls as 1/√M (its variance as 1/M).

/// Interpolation of the signal at the resampling instants.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum Interpolation {
    /// Linear between samples.
    Linear,
    /// Catmull–Rom cubic through four samples.
    Cubic,
}

/// Errors of the TSA chain.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum TsaError {
    /// Bad setting.
    #[error("{field} = {value}: must be {allowed}")]
    BadSetting {
        /// Setting name.
        field: &'static str,
        /// Value given.
        value: f64,
        /// Allowed range in words.
        allowed: &'static str,
    },
    /// Fewer pulses than one whole revolution needs.
    #[error("found {found} tach pulses; at least {needed} are needed for one whole revolution")]
    TooFewPulses {
        /// Pulses found.
        found: usize,
        /// Pulses needed.
        needed: usize,
    },
}

/// Rising-edge times [s] of the tach waveform `tach` sampled at `fs` [Hz]: an edge is armed
/// when the signal falls below `low` and fires when it then rises above `high` (`low < high`).
pub fn pulse_times(tach: &[f64], fs: f64, low: f64, high: f64) -> Result<Vec<f64>, TsaError> {
    if !(fs.is_finite() && fs > 0.0) {
        return Err(TsaError::BadSetting {
            field: "sample rate",
            value: fs,
            allowed: "> 0 Hz",
        });
    }
    if !(low.is_finite() && high.is_finite() && low < high) {
        return Err(TsaError::BadSetting {
            field: "tach threshold low",
            value: low,
            allowed: "finite and below the high threshold",
        });
    }
    let mut armed = tach.first().is_some_and(|&v| v < low);
    let mut out = Vec::new();
    for i in 1..tach.len() {
        let (a, b) = (tach[i - 1], tach[i]);
        if b < low {
            armed = true;
        } else if armed && a < high && b >= high {
            let frac = if b > a { (high - a) / (b - a) } else { 0.0 };
            out.push((i as f64 - 1.0 + frac) / fs);
            armed = false;
        }
    }
    Ok(out)
}

/// Result of a synchronous average.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct TsaResult {
    /// The averaged revolution, N_s samples [unit of the signal].
    pub average: Vec<f64>,
    /// Revolutions averaged M [-].
    pub revolutions: usize,
    /// Samples per revolution N_s [-].
    pub samples_per_rev: usize,
    /// Mean shaft speed over the averaged revolutions [rev/s].
    pub mean_speed_rev_s: f64,
}

fn sample_at(x: &[f64], u: f64, how: Interpolation) -> f64 {
    let n = x.len();
    let i = (u.floor().max(0.0) as usize).min(n - 2);
    let t = (u - i as f64).clamp(0.0, 1.0);
    match how {
        Interpolation::Linear => x[i] + t * (x[i + 1] - x[i]),
        Interpolation::Cubic => {
            let p0 = x[i.saturating_sub(1)];
            let (p1, p2) = (x[i], x[i + 1]);
            let p3 = x[(i + 2).min(n - 1)];
            0.5 * (2.0 * p1
                + (-p0 + p2) * t
                + (2.0 * p0 - 5.0 * p1 + 4.0 * p2 - p3) * t * t
                + (-p0 + 3.0 * p1 - 3.0 * p2 + p3) * t * t * t)
        }
    }
}

/// Averages `max_revs` (or all whole) revolutions of signal `x` (sampled at `fs` [Hz], time 0
/// at sample 0) synchronously with the shaft whose tach pulses are at `pulses` [s],
/// `ppr` pulses per revolution, resampled at `samples_per_rev` points per revolution.
pub fn synchronous_average(
    x: &[f64],
    fs: f64,
    pulses: &[f64],
    ppr: usize,
    samples_per_rev: usize,
    max_revs: Option<usize>,
    how: Interpolation,
) -> Result<TsaResult, TsaError> {
    if !(fs.is_finite() && fs > 0.0) {
        return Err(TsaError::BadSetting {
            field: "sample rate",
            value: fs,
            allowed: "> 0 Hz",
        });
    }
    if ppr == 0 {
        return Err(TsaError::BadSetting {
            field: "pulses per revolution",
            value: 0.0,
            allowed: "≥ 1",
        });
    }
    if !(4..=1 << 20).contains(&samples_per_rev) {
        return Err(TsaError::BadSetting {
            field: "samples per revolution",
            value: samples_per_rev as f64,
            allowed: "in [4, 2^20]",
        });
    }
    if x.len() < 4 {
        return Err(TsaError::BadSetting {
            field: "signal length",
            value: x.len() as f64,
            allowed: "at least 4 samples",
        });
    }
    // pulses inside the record, increasing
    let t_end = (x.len() - 1) as f64 / fs;
    let p: Vec<f64> = pulses
        .iter()
        .copied()
        .filter(|t| t.is_finite() && *t >= 0.0 && *t <= t_end)
        .collect();
    if p.windows(2).any(|w| w[1] <= w[0]) {
        return Err(TsaError::BadSetting {
            field: "pulse times",
            value: f64::NAN,
            allowed: "strictly increasing",
        });
    }
    let whole = p.len().saturating_sub(1) / ppr;
    if whole == 0 {
        return Err(TsaError::TooFewPulses {
            found: p.len(),
            needed: ppr + 1,
        });
    }
    let m = max_revs.map_or(whole, |r| r.min(whole)).max(1);
    let mut avg = vec![0.0; samples_per_rev];
    for k in 0..m {
        for (j, a) in avg.iter_mut().enumerate() {
            // phase in pulses from the first pulse: k·ppr + j·ppr/N_s
            let phase = (k * ppr) as f64 + j as f64 * ppr as f64 / samples_per_rev as f64;
            let i = (phase.floor() as usize).min(p.len() - 2);
            let frac = phase - i as f64;
            let t = p[i] + frac * (p[i + 1] - p[i]);
            *a += sample_at(x, t * fs, how);
        }
    }
    for a in &mut avg {
        *a /= m as f64;
    }
    Ok(TsaResult {
        average: avg,
        revolutions: m,
        samples_per_rev,
        mean_speed_rev_s: m as f64 / (p[m * ppr] - p[0]),
    })
}

/// Kurtosis E[(x − x̄)⁴] / σ⁴ [-] (3 for Gaussian noise, 1.5 for a sine).
pub fn kurtosis(x: &[f64]) -> f64 {
    let n = x.len() as f64;
    let m = x.iter().sum::<f64>() / n;
    let (mut m2, mut m4) = (0.0, 0.0);
    for v in x {
        let d = (v - m) * (v - m);
        m2 += d;
        m4 += d * d;
    }
    (m4 / n) / (m2 / n).powi(2)
}

/// RMS about the mean [unit of x].
pub fn rms(x: &[f64]) -> f64 {
    let n = x.len() as f64;
    let m = x.iter().sum::<f64>() / n;
    (x.iter().map(|v| (v - m) * (v - m)).sum::<f64>() / n).sqrt()
}

/// Crest factor: peak |x − x̄| over RMS [-] (√2 for a sine).
pub fn crest_factor(x: &[f64]) -> f64 {
    let n = x.len() as f64;
    let m = x.iter().sum::<f64>() / n;
    x.iter().map(|v| (v - m).abs()).fold(0.0, f64::max) / rms(x)
}

/// Amplitude of shaft order `order` in one averaged revolution: 2|X_order|/N_s (single DFT
/// bin); 0 at or above the Nyquist order N_s/2 [unit of the average].
pub fn order_amplitude(average: &[f64], order: usize) -> f64 {
    if order >= average.len() / 2 {
        return 0.0;
    }
    let n = average.len() as f64;
    let (mut re, mut im) = (0.0, 0.0);
    for (j, v) in average.iter().enumerate() {
        let a = std::f64::consts::TAU * order as f64 * j as f64 / n;
        re += v * a.cos();
        im -= v * a.sin();
    }
    2.0 * (re * re + im * im).sqrt() / n
}
