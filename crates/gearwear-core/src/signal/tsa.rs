//! Tachometer processing and Time Synchronous Averaging (docs/model.md §8).
//!
//! * [`pulse_times`]: rising edges of a raw tach waveform with a hysteresis (Schmitt) trigger;
//!   each edge time is placed by linear interpolation between the two samples that straddle
//!   the upper threshold (sub-sample accuracy).
//! * [`synchronous_average`]: the shaft phase is interpolated linearly through the pulse times
//!   (one pulse = 1/PPR revolution; more pulses per revolution follow faster speed changes); each whole revolution k is resampled at N_s equal angle
//!   steps t_{k,j} (phase k + j/N_s) with linear or cubic (Catmull–Rom) interpolation of the
//!   signal, and the M revolutions are averaged: x̄_j = (1/M) Σ_k x(t_{k,j}). Asynchronous noise
//!   falls as 1/√M (its variance as 1/M).
//! * [`resampled_revolutions`]: the individual resampled revolutions (for overlays).
//! * [`order_spectrum`]: order amplitudes of the averaged revolution (rustfft), 2|X_k|/N_s.
//! * [`decompose`]: regular, residual and difference signals by zeroing orders of the FFT of the
//!   average (PHM-BGU `SA_filtering.m` does the same): the **regular** signal keeps shaft orders
//!   1..S, the mesh harmonics h·z and their sidebands h·z ± 1..B; the **residual** is the
//!   average minus its mean, shaft orders and mesh harmonics (sidebands kept); the
//!   **difference** is the residual minus the sidebands too.
//! * [`speed_from_pulses`]: instantaneous speed per revolution from the pulse times.

use rustfft::num_complex::Complex;

/// Interpolation of the signal at the resampling instants.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum Interpolation {
    /// Linear between samples.
    Linear,
    /// Catmull–Rom cubic through four samples.
    Cubic,
    /// Windowed sinc (Lanczos kernel, 8 lobes, 16 samples): near-exact for content up to
    /// about 0.4 × the sample rate, where the cubic already loses several per cent.
    Sinc,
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
    /// No tach signal to take pulses from.
    #[error("{0}")]
    NoTach(String),
    /// The record's speed is not the one assumed (a nominal clearly beaten by a multiple of
    /// it), or a speed search cannot tell its candidates apart.
    #[error("{message}")]
    WrongSpeed {
        /// What is wrong and what would do.
        message: String,
        /// The speeds [rpm] the record supports, best first.
        candidates_rpm: Vec<f64>,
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
    /// Averages of contiguous blocks of the averaged revolutions, for the average's standard
    /// error ([`block_standard_error`]): (revolutions in the block, its average) [-, unit of
    /// the signal]; at most [`MAX_BLOCKS`] blocks, one when fewer than 4 revolutions.
    #[serde(skip)]
    pub blocks: Vec<(usize, Vec<f64>)>,
    /// Mean shaft speed over the averaged revolutions [rev/s].
    pub mean_speed_rev_s: f64,
}

/// The value of uniform samples `x` at fractional index `u` (clamped to the record) [unit of x].
pub(crate) fn sample_at(x: &[f64], u: f64, how: Interpolation) -> f64 {
    let n = x.len();
    // truncation is the floor for u ≥ 0 (and cheaper than f64::floor without SSE4.1)
    let i = (u.max(0.0) as usize).min(n - 2);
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
        Interpolation::Sinc => {
            if i >= 7 && i + 8 < n {
                lanczos_tabulated(&x[i - 7..i + 9], t)
            } else {
                lanczos(x, i, t)
            }
        }
    }
}

/// Phases a sample interval of the tabulated Lanczos-8 kernel is cut into [-].
const LANCZOS_PHASES: usize = 1024;

/// The normalised Lanczos-8 weights of taps k = −7..=8 at the `LANCZOS_PHASES + 1` phases
/// t = j / `LANCZOS_PHASES` of the interval (computed once).
fn lanczos_table() -> &'static [[f64; 16]] {
    static TABLE: std::sync::OnceLock<Vec<[f64; 16]>> = std::sync::OnceLock::new();
    TABLE.get_or_init(|| {
        (0..=LANCZOS_PHASES)
            .map(|j| {
                let mut w = [0.0; 16];
                let t = j as f64 / LANCZOS_PHASES as f64;
                if j == 0 || j == LANCZOS_PHASES {
                    w[if j == 0 { 7 } else { 8 }] = 1.0;
                    return w;
                }
                let pi = std::f64::consts::PI;
                for (q, wq) in w.iter_mut().enumerate() {
                    let d = t - (q as f64 - 7.0);
                    *wq = (pi * d).sin() * (pi * d / 8.0).sin() * 8.0 / (pi * pi * d * d);
                }
                let sum: f64 = w.iter().sum();
                w.iter_mut().for_each(|v| *v /= sum);
                w
            })
            .collect()
    })
}

/// Lanczos-8 interpolation at fraction `t` past the 8th of the 16 samples `x16` (samples
/// i − 7..=i + 8), with the weights interpolated linearly between the tabulated phases
/// (spacing 1/1024 of a sample: weight error below 10⁻⁵; about 3× faster than evaluating the
/// kernel).
#[inline]
fn lanczos_tabulated(x16: &[f64], t: f64) -> f64 {
    let table = lanczos_table();
    let u = t * LANCZOS_PHASES as f64;
    let j = (u as usize).min(LANCZOS_PHASES - 1);
    let f = u - j as f64;
    let (a, b) = (&table[j], &table[j + 1]);
    let Ok(x16) = <&[f64; 16]>::try_from(x16) else {
        return f64::NAN;
    };
    // Σ a_q x_q + f Σ (b_q − a_q) x_q, four partial sums each
    let (mut sa, mut sb) = ([0.0f64; 4], [0.0f64; 4]);
    for q in 0..16 {
        sa[q % 4] += a[q] * x16[q];
        sb[q % 4] += b[q] * x16[q];
    }
    let (sa, sb) = (sa.iter().sum::<f64>(), sb.iter().sum::<f64>());
    sa + f * (sb - sa)
}

/// Lanczos-8 interpolation at sample i + t (t in [0, 1]): Σ_k x_k L(u − k) over the 16
/// nearest samples, L(d) = sinc(d)·sinc(d/8), weights normalised to sum 1 (so a constant is
/// exact); samples beyond the ends are clamped to the end values.
fn lanczos(x: &[f64], i: usize, t: f64) -> f64 {
    const A: isize = 8;
    if t == 0.0 {
        return x[i];
    }
    if t >= 1.0 {
        // on the next sample (the last interval, clamped): the kernel's 0/0 there
        return x[(i + 1).min(x.len() - 1)];
    }
    let n = x.len() as isize;
    let pi = std::f64::consts::PI;
    // sin(π(t − k)) = (−1)^k sin(πt): one sine for all taps; the window terms
    // sin(π(t − k)/8) for k = 1−A..A step by −π/8 in angle, so they follow by rotation from
    // the first one (two multiplications each instead of a sine)
    let s_t = (pi * t).sin();
    let (sr, cr) = (pi / A as f64).sin_cos();
    let first = t - (1 - A) as f64;
    let (mut sw, mut cw) = (pi * first / A as f64).sin_cos();
    let (mut sum, mut wsum) = (0.0, 0.0);
    for k in (1 - A)..=A {
        let d = t - k as f64;
        let sign = if k.rem_euclid(2) == 0 { 1.0 } else { -1.0 };
        let w = sign * s_t * sw * A as f64 / (pi * pi * d * d);
        let idx = (i as isize + k).clamp(0, n - 1) as usize;
        sum += w * x[idx];
        wsum += w;
        // angle − π/8
        let (s2, c2) = (sw * cr - cw * sr, cw * cr + sw * sr);
        sw = s2;
        cw = c2;
    }
    sum / wsum
}

/// Resamples whole revolution `k` (0-based, counted from the first pulse) at N_s equal angle
/// steps, handing (j, x(t_{k,j})) to `sink`. `p` must hold pulses up to (k+1)·ppr. The
/// interpolation is chosen once per revolution, so its inner loop carries no branch on it.
#[allow(clippy::too_many_arguments)]
#[inline]
fn resample_revolution(
    x: &[f64],
    fs: f64,
    p: &[f64],
    ppr: usize,
    k: usize,
    how: Resampling,
    sink: impl FnMut(usize, f64),
    samples_per_rev: usize,
) {
    match how.interpolation {
        Interpolation::Linear => resample_with(
            x,
            fs,
            p,
            ppr,
            k,
            how.pulse_phase,
            sink,
            samples_per_rev,
            |x, u| sample_at(x, u, Interpolation::Linear),
        ),
        Interpolation::Cubic => resample_with(
            x,
            fs,
            p,
            ppr,
            k,
            how.pulse_phase,
            sink,
            samples_per_rev,
            cubic_at,
        ),
        Interpolation::Sinc => resample_with(
            x,
            fs,
            p,
            ppr,
            k,
            how.pulse_phase,
            sink,
            samples_per_rev,
            |x, u| sample_at(x, u, Interpolation::Sinc),
        ),
    }
}

/// Catmull–Rom at fractional index `u` (as [`sample_at`] with [`Interpolation::Cubic`]), the
/// neighbours read without clamping away from the record's ends.
#[inline(always)]
fn cubic_at(x: &[f64], u: f64) -> f64 {
    let n = x.len();
    let i = (u.max(0.0) as usize).min(n - 2);
    if i == 0 || i + 2 >= n {
        return sample_at(x, u, Interpolation::Cubic);
    }
    let t = (u - i as f64).clamp(0.0, 1.0);
    let w = &x[i - 1..i + 3];
    let (p0, p1, p2, p3) = (w[0], w[1], w[2], w[3]);
    p1 + 0.5
        * t
        * (p2 - p0 + t * (2.0 * p0 - 5.0 * p1 + 4.0 * p2 - p3 + t * (3.0 * (p1 - p2) + p3 - p0)))
}

/// [`resample_revolution`] with the signal's interpolation `at` fixed at compile time.
#[allow(clippy::too_many_arguments)]
#[inline(always)]
fn resample_with(
    x: &[f64],
    fs: f64,
    p: &[f64],
    ppr: usize,
    k: usize,
    phase_rule: PulsePhase,
    mut sink: impl FnMut(usize, f64),
    samples_per_rev: usize,
    at: impl Fn(&[f64], f64) -> f64,
) {
    let step = ppr as f64 / samples_per_rev as f64;
    let mut interval = PulseInterval::default();
    // interval by interval: the instant at local phase f of pulse interval i is the
    // interval's polynomial in f, in sample units; the instants first, then the signal
    let mut u = Vec::with_capacity(samples_per_rev);
    for iv in 0..ppr {
        let i = k * ppr + iv;
        interval.time(p, i as f64, phase_rule);
        let [c0, c1, c2, c3] = interval.c.map(|c| c * fs);
        let last = iv + 1 == ppr;
        while u.len() < samples_per_rev {
            let f = u.len() as f64 * step - iv as f64;
            if f >= 1.0 && !last {
                break;
            }
            u.push(c0 + f * (c1 + f * (c2 + f * c3)));
        }
    }
    for (j, &uj) in u.iter().enumerate() {
        sink(j, at(x, uj));
    }
}

/// [`pulse_time`] with the polynomial of the last interval kept: the instant at phase i + f is
/// t_i + f (c₁ + f (c₂ + f c₃)) on interval i (the same cubic, or line, as [`pulse_time`]).
#[derive(Debug, Clone, Copy, Default)]
struct PulseInterval {
    /// Interval index + 1 (0: none yet).
    at: usize,
    c: [f64; 4],
}

impl PulseInterval {
    #[inline]
    fn time(&mut self, p: &[f64], phase: f64, how: PulsePhase) -> f64 {
        let n = p.len();
        let i = (phase.max(0.0) as usize).min(n - 2);
        if self.at != i + 1 {
            self.at = i + 1;
            self.c = if how == PulsePhase::Linear || n < 4 {
                [p[i], p[i + 1] - p[i], 0.0, 0.0]
            } else {
                // the cubic through nodes s..s+3, in the local variable f = phase − i
                let s = i.saturating_sub(1).min(n - 4);
                let o = s as f64 - i as f64; // node s at f = o
                let y = [
                    p[s] - p[i],
                    p[s + 1] - p[i],
                    p[s + 2] - p[i],
                    p[s + 3] - p[i],
                ];
                // Newton divided differences on unit-spaced nodes o, o+1, o+2, o+3
                let d1 = [y[1] - y[0], y[2] - y[1], y[3] - y[2]];
                let d2 = [(d1[1] - d1[0]) / 2.0, (d1[2] - d1[1]) / 2.0];
                let d3 = (d2[1] - d2[0]) / 3.0;
                // y(f) = y0 + (f−o) d1₀ + (f−o)(f−o−1) d2₀ + (f−o)(f−o−1)(f−o−2) d3, expanded
                let (a, b, c) = (o, o + 1.0, o + 2.0);
                let c3 = d3;
                let c2 = d2[0] - d3 * (a + b + c);
                let c1 = d1[0] - d2[0] * (a + b) + d3 * (a * b + a * c + b * c);
                let c0 = y[0] - d1[0] * a + d2[0] * a * b - d3 * a * b * c;
                [p[i] + c0, c1, c2, c3]
            };
        }
        let f = phase - i as f64;
        let [c0, c1, c2, c3] = self.c;
        c0 + f * (c1 + f * (c2 + f * c3))
    }
}

/// The instant of tach phase `phase` [pulses from the first pulse] from the pulse times `p`
/// [s] (at least two): linear between neighbouring pulses, or the cubic through the four
/// pulses around the interval (Lagrange; one-sided in the first and last interval), whose
/// error falls as the fourth power of the pulse spacing instead of the second. Under a
/// speed that changes within a revolution, linear phase is late or early by up to
/// Ω̇T²/8 (1 % fluctuation at 1 Hz on a 25 Hz shaft: 3·10⁻⁴ revolutions, a phase error of
/// 0.7 rad at order 380), which spreads the high mesh harmonics into their sidebands.
#[cfg(test)]
fn pulse_time(p: &[f64], phase: f64, how: PulsePhase) -> f64 {
    let n = p.len();
    let i = (phase.floor().max(0.0) as usize).min(n - 2);
    let frac = phase - i as f64;
    if how == PulsePhase::Linear || n < 4 {
        return p[i] + frac * (p[i + 1] - p[i]);
    }
    let s = i.saturating_sub(1).min(n - 4);
    let x = phase - s as f64;
    let (d1, d2, d3) = (p[s + 1] - p[s], p[s + 2] - p[s], p[s + 3] - p[s]);
    let l1 = x * (x - 2.0) * (x - 3.0) / 2.0;
    let l2 = -x * (x - 1.0) * (x - 3.0) / 2.0;
    let l3 = x * (x - 1.0) * (x - 2.0) / 6.0;
    p[s] + l1 * d1 + l2 * d2 + l3 * d3
}

/// How a record is resampled onto the shaft angle: the signal's interpolation at the resampling
/// instants and the shaft phase between tach pulses.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Resampling {
    /// Interpolation of the signal.
    pub interpolation: Interpolation,
    /// Phase between pulses.
    pub pulse_phase: PulsePhase,
}

impl Resampling {
    /// `interpolation` with the default (cubic) phase between pulses.
    pub fn with(interpolation: Interpolation) -> Self {
        Self {
            interpolation,
            pulse_phase: PulsePhase::Cubic,
        }
    }
}

/// How the shaft phase between tach pulses is found.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum PulsePhase {
    /// Linear in time between neighbouring pulses (the classical TSA).
    Linear,
    /// The cubic through the four pulses around each interval (default).
    #[default]
    Cubic,
}

/// Pulses inside the record (0 ≤ t ≤ last sample), checked strictly increasing, and the number
/// of whole revolutions they span.
fn usable_pulses(
    x_len: usize,
    fs: f64,
    pulses: &[f64],
    ppr: usize,
) -> Result<(Vec<f64>, usize), TsaError> {
    let t_end = (x_len.max(1) - 1) as f64 / fs;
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
    let whole = p.len().saturating_sub(1) / ppr.max(1);
    if whole == 0 {
        return Err(TsaError::TooFewPulses {
            found: p.len(),
            needed: ppr + 1,
        });
    }
    Ok((p, whole))
}

/// The settings every resampling needs: fs > 0, ppr ≥ 1, N_s ≥ 4, at least 4 samples.
fn check_resampling(
    len: usize,
    fs: f64,
    ppr: usize,
    samples_per_rev: usize,
) -> Result<(), TsaError> {
    if !(fs.is_finite() && fs > 0.0) || ppr == 0 || samples_per_rev < 4 || len < 4 {
        return Err(TsaError::BadSetting {
            field: "resampling settings",
            value: f64::NAN,
            allowed: "fs > 0, ppr ≥ 1, N_s ≥ 4, ≥ 4 samples",
        });
    }
    Ok(())
}

/// The first `count` whole revolutions resampled one by one (same resampling as
/// [`synchronous_average`]), for an overlay of revolutions on their average.
#[allow(clippy::too_many_arguments)]
pub fn resampled_revolutions(
    x: &[f64],
    fs: f64,
    pulses: &[f64],
    ppr: usize,
    samples_per_rev: usize,
    count: usize,
    how: Resampling,
) -> Result<Vec<Vec<f64>>, TsaError> {
    check_resampling(x.len(), fs, ppr, samples_per_rev)?;
    let (p, whole) = usable_pulses(x.len(), fs, pulses, ppr)?;
    Ok((0..count.min(whole))
        .map(|k| {
            let mut rev = vec![0.0; samples_per_rev];
            resample_revolution(x, fs, &p, ppr, k, how, |j, v| rev[j] = v, samples_per_rev);
            rev
        })
        .collect())
}

/// Revolutions summed together before their partial sums are added, in order: the same
/// grouping on every machine and thread count, so the average is the same to the last bit.
const REVOLUTIONS_PER_CHUNK: usize = 32;

/// Σ over revolutions `revs` of what `one` adds for each (into a buffer of `len`), in fixed
/// chunks of [`REVOLUTIONS_PER_CHUNK`] summed side by side on all cores natively (rayon) and one
/// after another in the browser, the chunks' sums then added in order [unit of the signal].
fn chunked_sum(
    revs: std::ops::Range<usize>,
    len: usize,
    one: impl Fn(usize, &mut [f64]) + Sync,
) -> Vec<f64> {
    let ks: Vec<usize> = revs.collect();
    let part = |chunk: &[usize]| {
        let mut a = vec![0.0; len];
        for &k in chunk {
            one(k, &mut a);
        }
        a
    };
    #[cfg(not(target_arch = "wasm32"))]
    let parts: Vec<Vec<f64>> = {
        use rayon::prelude::*;
        ks.par_chunks(REVOLUTIONS_PER_CHUNK).map(part).collect()
    };
    #[cfg(target_arch = "wasm32")]
    let parts: Vec<Vec<f64>> = ks.chunks(REVOLUTIONS_PER_CHUNK).map(part).collect();
    let mut sum = vec![0.0; len];
    for p in parts {
        for (s, v) in sum.iter_mut().zip(p) {
            *s += v;
        }
    }
    sum
}

/// Average of whole revolutions `revs` (0-based, counted from the first pulse); the range is
/// cut to the revolutions the record holds [unit of x].
pub fn average_of_revolutions(
    x: &[f64],
    fs: f64,
    pulses: &[f64],
    ppr: usize,
    samples_per_rev: usize,
    revs: std::ops::Range<usize>,
    how: Resampling,
) -> Result<Vec<f64>, TsaError> {
    check_resampling(x.len(), fs, ppr, samples_per_rev)?;
    let (p, whole) = usable_pulses(x.len(), fs, pulses, ppr)?;
    let revs = revs.start.min(whole)..revs.end.min(whole);
    let m = revs.len().max(1) as f64;
    let mut avg = chunked_sum(revs, samples_per_rev, |k, a| {
        resample_revolution(x, fs, &p, ppr, k, how, |j, v| a[j] += v, samples_per_rev)
    });
    avg.iter_mut().for_each(|a| *a /= m);
    Ok(avg)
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
    how: Resampling,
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
    let (p, whole) = usable_pulses(x.len(), fs, pulses, ppr)?;
    let m = max_revs.map_or(whole, |r| r.min(whole)).max(1);
    // contiguous blocks (at most 2^21 samples held), each summed in chunks; the average is
    // the sum of the blocks' sums
    let count = if m < 4 {
        1
    } else {
        m.min(MAX_BLOCKS).min((1 << 21) / samples_per_rev).max(1)
    };
    let mut avg = vec![0.0; samples_per_rev];
    let mut blocks = Vec::with_capacity(count);
    for b in 0..count {
        let range = b * m / count..(b + 1) * m / count;
        let len = range.len();
        let sum = chunked_sum(range, samples_per_rev, |k, a| {
            resample_revolution(x, fs, &p, ppr, k, how, |j, v| a[j] += v, samples_per_rev)
        });
        for (a, v) in avg.iter_mut().zip(&sum) {
            *a += v;
        }
        blocks.push((len, sum.iter().map(|v| v / len.max(1) as f64).collect()));
    }
    for a in &mut avg {
        *a /= m as f64;
    }
    Ok(TsaResult {
        average: avg,
        blocks,
        revolutions: m,
        samples_per_rev,
        mean_speed_rev_s: m as f64 / (p[m * ppr] - p[0]),
    })
}

/// Most blocks a synchronous average keeps for its standard error [-].
pub const MAX_BLOCKS: usize = 16;

/// Standard error of the amplitude of order `order` of the average of `blocks` (see
/// [`TsaResult::blocks`]) [unit of the signal]: each block's complex order value projected on
/// the phase of the whole average's (the part of the noise that moves the amplitude), the
/// spread of the projections over the blocks (weighted by their revolutions) over √(B − 1)
/// (docs/model.md §8.6; physics reference §26: block standard error). `None` with fewer than
/// 4 blocks.
pub fn block_standard_error(blocks: &[(usize, Vec<f64>)], order: usize) -> Option<f64> {
    if blocks.len() < 4 {
        return None;
    }
    let value = |a: &[f64]| {
        let n = a.len() as f64;
        let (mut re, mut im) = (0.0, 0.0);
        for (j, v) in a.iter().enumerate() {
            let ph = -std::f64::consts::TAU * (order * j % a.len()) as f64 / n;
            re += v * ph.cos();
            im += v * ph.sin();
        }
        (2.0 * re / n, 2.0 * im / n)
    };
    let vals: Vec<(f64, (f64, f64))> = blocks.iter().map(|(m, a)| (*m as f64, value(a))).collect();
    let total: f64 = vals.iter().map(|v| v.0).sum();
    let (re, im) = vals
        .iter()
        .fold((0.0, 0.0), |s, (w, (r, i))| (s.0 + w * r, s.1 + w * i));
    let (re, im) = (re / total, im / total);
    let norm = re.hypot(im);
    let (ur, ui) = if norm > 0.0 {
        (re / norm, im / norm)
    } else {
        (1.0, 0.0)
    };
    let proj: Vec<(f64, f64)> = vals
        .iter()
        .map(|(w, (r, i))| (*w, r * ur + i * ui))
        .collect();
    let mean = proj.iter().map(|(w, p)| w * p).sum::<f64>() / total;
    // variance of one revolution's projection, from the blocks: Σ w (p − p̄)² / (B − 1) is the
    // variance of a block of the mean size times that size
    let b = proj.len() as f64;
    let var_rev = proj
        .iter()
        .map(|(w, p)| w * (p - mean) * (p - mean))
        .sum::<f64>()
        / (b - 1.0);
    Some((var_rev / total).sqrt())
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

/// Order amplitudes of one averaged revolution by FFT (rustfft): entry k is the amplitude of
/// shaft order k, 2|X_k|/N_s (|X_0|/N_s for the mean), k = 0..=N_s/2 [unit of the average].
pub fn order_spectrum(average: &[f64]) -> Vec<f64> {
    let n = average.len();
    if n < 2 {
        return vec![];
    }
    let mut buf: Vec<Complex<f64>> = average.iter().map(|&v| Complex::new(v, 0.0)).collect();
    super::fft::forward_in_place(&mut buf);
    (0..=n / 2)
        .map(|k| {
            let a = buf[k].norm() / n as f64;
            if k == 0 || (n.is_multiple_of(2) && k == n / 2) {
                a
            } else {
                2.0 * a
            }
        })
        .collect()
}

/// Which orders [`decompose`] treats as regular.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub struct DecomposeSettings {
    /// Mesh order z (teeth on the averaged shaft) [-].
    pub mesh_order: usize,
    /// A second mesh order of the averaged shaft (its other gear in a train), treated as the
    /// first [-].
    pub other_mesh_order: Option<usize>,
    /// Shaft orders 1..=S removed from the residual [-].
    pub shaft_orders: usize,
    /// Sidebands h·z ± 1..=B about every mesh harmonic removed from the difference signal [-].
    pub sideband_orders: usize,
}

/// Regular, residual and difference signals of one averaged revolution [unit of the average].
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Decomposition {
    /// Shaft orders, mesh harmonics and their sidebands only.
    pub regular: Vec<f64>,
    /// Average minus mean, shaft orders and mesh harmonics.
    pub residual: Vec<f64>,
    /// Residual minus the sidebands.
    pub difference: Vec<f64>,
}

/// Splits an averaged revolution into regular, residual and difference signals by zeroing
/// orders of its FFT (both the positive and the mirrored negative order).
pub fn decompose(average: &[f64], settings: &DecomposeSettings) -> Result<Decomposition, TsaError> {
    let n = average.len();
    let z = settings.mesh_order;
    if z == 0 || z >= n / 2 {
        return Err(TsaError::BadSetting {
            field: "mesh order",
            value: z as f64,
            allowed: "≥ 1 and below half the samples per revolution",
        });
    }
    // class of each order 0..=n/2: 0 = other, 1 = shaft/mesh (removed from residual), 2 = sideband
    let half = n / 2;
    let mut class = vec![0u8; half + 1];
    class[0] = 1;
    for c in class
        .iter_mut()
        .take(settings.shaft_orders.min(half) + 1)
        .skip(1)
    {
        *c = 1;
    }
    for zz in std::iter::once(z).chain(settings.other_mesh_order.filter(|&o| o > 0)) {
        let mut h = zz;
        while h <= half {
            class[h] = 1;
            h += zz;
        }
    }
    for zz in std::iter::once(z).chain(settings.other_mesh_order.filter(|&o| o > 0)) {
        let mut h = zz;
        while h <= half {
            for b in 1..=settings.sideband_orders {
                for k in [h.checked_sub(b), Some(h + b)].into_iter().flatten() {
                    if k <= half && class[k] == 0 {
                        class[k] = 2;
                    }
                }
            }
            h += zz;
        }
    }
    let mut spec: Vec<Complex<f64>> = average.iter().map(|&v| Complex::new(v, 0.0)).collect();
    super::fft::forward_in_place(&mut spec);
    let inverse = super::fft::inverse(n);
    let order_of = |i: usize| if i <= half { i } else { n - i };
    let build = |keep: &dyn Fn(u8) -> bool| {
        let mut b: Vec<Complex<f64>> = spec
            .iter()
            .enumerate()
            .map(|(i, c)| {
                let cl = class[order_of(i)];
                if i != 0 && keep(cl) {
                    *c
                } else {
                    Complex::new(0.0, 0.0)
                }
            })
            .collect();
        inverse.process(&mut b);
        b.iter().map(|c| c.re / n as f64).collect::<Vec<f64>>()
    };
    Ok(Decomposition {
        regular: build(&|c| c >= 1),
        residual: build(&|c| c != 1),
        difference: build(&|c| c == 0),
    })
}

/// Amplitudes of mesh harmonics 1..=count from an order spectrum (0 beyond its end) [unit].
pub fn mesh_harmonics(orders: &[f64], mesh_order: usize, count: usize) -> Vec<f64> {
    (1..=count)
        .map(|h| orders.get(h * mesh_order).copied().unwrap_or(0.0))
        .collect()
}

/// Speed of each whole revolution from the pulse times: (mid time [s], speed [rpm]).
pub fn speed_from_pulses(pulses: &[f64], ppr: usize) -> Vec<(f64, f64)> {
    if ppr == 0 {
        return vec![];
    }
    pulses
        .windows(ppr + 1)
        .step_by(ppr)
        .filter(|w| w[ppr] > w[0])
        .map(|w| (0.5 * (w[0] + w[ppr]), 60.0 / (w[ppr] - w[0])))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The Lanczos-8 interpolator reproduces a sine at 0.3 × the sample rate to 0.3 %
    /// between samples (where the Catmull–Rom cubic is off by several per cent), and a
    /// constant exactly.
    #[test]
    fn lanczos_interpolates_high_frequencies() {
        let f = 0.3;
        let x: Vec<f64> = (0..200)
            .map(|i| (std::f64::consts::TAU * f * i as f64).sin())
            .collect();
        let mut worst: f64 = 0.0;
        let mut worst_cubic: f64 = 0.0;
        for k in 0..400 {
            let u = 50.0 + k as f64 * 0.25 + 0.1;
            let truth = (std::f64::consts::TAU * f * u).sin();
            worst = worst.max((sample_at(&x, u, Interpolation::Sinc) - truth).abs());
            worst_cubic = worst_cubic.max((sample_at(&x, u, Interpolation::Cubic) - truth).abs());
        }
        assert!(worst < 3e-3, "sinc {worst}");
        assert!(worst_cubic > 10.0 * worst, "cubic {worst_cubic}");
        let c = vec![2.5; 40];
        assert!((sample_at(&c, 20.37, Interpolation::Sinc) - 2.5).abs() < 1e-12);
    }

    /// The kept interval polynomial gives the instants of [`pulse_time`] (within 10⁻¹² s) for
    /// both phase rules, in the first, inner and last intervals.
    #[test]
    fn interval_polynomial_matches_pulse_time() {
        let p: Vec<f64> = (0..12)
            .map(|k| 0.04 * k as f64 + 1e-3 * (0.7 * k as f64).sin())
            .collect();
        for how in [PulsePhase::Cubic, PulsePhase::Linear] {
            let mut iv = PulseInterval::default();
            for j in 0..1100 {
                let phase = j as f64 * 0.01;
                let (a, b) = (iv.time(&p, phase, how), pulse_time(&p, phase, how));
                assert!((a - b).abs() < 1e-12, "{how:?} at {phase}: {a} vs {b}");
            }
        }
    }

    /// The tabulated kernel (used away from the ends) against the kernel evaluated exactly,
    /// on a signal of unit-variance pseudo-random samples: within 2·10⁻⁵ everywhere.
    #[test]
    fn tabulated_lanczos_matches_the_kernel() {
        let mut state = 12345u64;
        let x: Vec<f64> = (0..64)
            .map(|_| {
                state = state
                    .wrapping_mul(6364136223846793005)
                    .wrapping_add(1442695040888963407);
                ((state >> 11) as f64 / (1u64 << 53) as f64 - 0.5) * 3.46
            })
            .collect();
        let mut worst: f64 = 0.0;
        for k in 0..5000 {
            let u = 20.0 + k as f64 * 0.0037;
            let i = u.floor() as usize;
            let t = u - i as f64;
            worst = worst.max((lanczos_tabulated(&x[i - 7..i + 9], t) - lanczos(&x, i, t)).abs());
        }
        assert!(worst < 2e-5, "{worst}");
    }
}
