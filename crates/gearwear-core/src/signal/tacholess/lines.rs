//! The long spectrum of the tacholess estimate and how a line is read from it
//! (docs/model.md §8.3): a Welch amplitude spectrum, a line's amplitude within ±1 bin, and the
//! local floor (median over a ring clear of the line's own spread) tabulated once.

use super::super::fft::forward;
use super::super::spectrum::{Window, window};
use rustfft::num_complex::Complex;

/// Welch amplitude spectrum: amplitude of a sine per bin (Hann, 50 % overlap) [unit of x].
pub(super) struct Welch {
    pub(super) amp: Vec<f64>,
    /// Bin width [Hz].
    pub(super) df: f64,
}

impl Welch {
    /// The spectrum of `x` sampled at `fs` [Hz] in segments of `len` samples.
    pub(super) fn of(x: &[f64], fs: f64, len: usize) -> Self {
        let len = len.max(16);
        let hop = len / 2;
        let w = window(Window::Hann, len);
        let sw: f64 = w.iter().sum();
        let fft = forward(len);
        let mut power = vec![0.0; len / 2 + 1];
        let mut segments = 0usize;
        let mut buf = vec![Complex::new(0.0, 0.0); len];
        let mut start = 0;
        while start + len <= x.len() {
            let seg = &x[start..start + len];
            let mean = seg.iter().sum::<f64>() / len as f64;
            for ((b, v), wi) in buf.iter_mut().zip(seg).zip(&w) {
                *b = Complex::new((v - mean) * wi, 0.0);
            }
            fft.process(&mut buf);
            for (p, b) in power.iter_mut().zip(&buf) {
                *p += b.norm_sqr();
            }
            segments += 1;
            start += hop;
        }
        let s = segments.max(1) as f64;
        Self {
            amp: power.iter().map(|p| 2.0 * (p / s).sqrt() / sw).collect(),
            df: fs / len as f64,
        }
    }

    /// Segment length for a resolution of `resolution_hz` [Hz] or finer, with at least four
    /// segments in `n` samples where it can (a power of two, 64 at least).
    pub(super) fn length_for(fs: f64, resolution_hz: f64, n: usize) -> usize {
        let mut len = ((fs / resolution_hz.max(1e-9)).ceil().min(1e9) as usize)
            .next_power_of_two()
            .min(1 << 16);
        while len > 64 && len * 4 > n {
            len /= 2;
        }
        len
    }

    /// Largest amplitude within ±1 bin of `f` [Hz] (a line between bins is not missed).
    pub(super) fn at(&self, f: f64) -> f64 {
        let k = (f / self.df).round();
        if k.is_nan() || k < 1.0 || k as usize + 1 >= self.amp.len() {
            return 0.0;
        }
        let k = k as usize;
        self.amp[k - 1].max(self.amp[k]).max(self.amp[k + 1])
    }

    /// Median amplitude over the ring (1 − 2v) f … (1 − v) f and (1 + v) f … (1 + 2v) f
    /// around `f` [Hz]: outside the range a line at `f` occupies under a speed varying by ±v;
    /// 0 when the ring holds fewer than 8 bins.
    pub(super) fn floor(&self, f: f64, v: f64) -> f64 {
        let bin = |g: f64| ((g / self.df).round().max(1.0) as usize).min(self.amp.len() - 1);
        let mut vals: Vec<f64> = (bin(f * (1.0 - 2.0 * v))..=bin(f * (1.0 - v)))
            .chain(bin(f * (1.0 + v))..=bin(f * (1.0 + 2.0 * v)))
            .map(|k| self.amp[k])
            .collect();
        if vals.len() < 8 {
            return 0.0;
        }
        let m = vals.len() / 2;
        vals.select_nth_unstable_by(m, f64::total_cmp);
        vals[m]
    }
}

/// The floor of a spectrum tabulated on a geometric grid (ratio 1.005) from `lo` to `hi`
/// [Hz], so a comb read at thousands of speeds takes no median per line.
pub(super) struct Floors {
    lo: f64,
    ln_step: f64,
    vals: Vec<f64>,
}

impl Floors {
    /// [`Welch::floor`] of `spec` with ring `v` tabulated over `lo`–`hi` [Hz].
    pub(super) fn of(spec: &Welch, v: f64, lo: f64, hi: f64) -> Self {
        let ln_step = 1.005f64.ln();
        let lo = lo.max(spec.df);
        let count = ((hi.max(lo) / lo).ln() / ln_step).ceil() as usize + 2;
        let vals = (0..count.min(20_000))
            .map(|i| spec.floor(lo * (ln_step * i as f64).exp(), v))
            .collect();
        Self { lo, ln_step, vals }
    }

    /// The floor at `f` [Hz] (nearest grid point; 0 outside the table or where the ring is
    /// too narrow to tell) [unit of the spectrum].
    pub(super) fn at(&self, f: f64) -> f64 {
        if f.is_nan() || f < self.lo {
            return 0.0;
        }
        let i = ((f / self.lo).ln() / self.ln_step).round() as usize;
        self.vals.get(i).copied().unwrap_or(0.0)
    }
}

/// The largest SNR [dB] of the lines at `freqs` [Hz] in the Welch spectrum of `x` (the first
/// 2²⁰ samples at most) at a resolution of `resolution_hz` or finer, each over its floor ring
/// of ±10–20 % (see `Welch::floor`): whether a record holds a line where the kinematics put
/// one. Frequencies at or above the Nyquist frequency are skipped; −∞ when none is left.
pub fn line_snr_db(x: &[f64], fs: f64, freqs: &[f64], resolution_hz: f64) -> f64 {
    let x = &x[..x.len().min(1 << 20)];
    if x.len() < 64 {
        return f64::NEG_INFINITY;
    }
    let spec = Welch::of(x, fs, Welch::length_for(fs, resolution_hz, x.len()));
    freqs
        .iter()
        .filter(|&&f| f > 0.0 && f < 0.5 * fs)
        .map(|&f| {
            let fl = spec.floor(f, 0.1);
            if fl > 0.0 {
                20.0 * (spec.at(f) / fl).max(1e-12).log10()
            } else {
                f64::NEG_INFINITY
            }
        })
        .fold(f64::NEG_INFINITY, f64::max)
}

/// The strongest line of `x` sampled at `fs` [Hz] between `lo_hz` and 0.45 × the sample rate,
/// at a resolution of `resolution_hz` or finer (the first 2²⁰ samples at most): its frequency
/// (interpolated between bins by a parabola through the log amplitudes) [Hz] and its SNR
/// over the floor ring of ±10–20 % [dB]; `None` for a record too short or without a floor.
pub fn strongest_line(x: &[f64], fs: f64, lo_hz: f64, resolution_hz: f64) -> Option<(f64, f64)> {
    let x = &x[..x.len().min(1 << 20)];
    if x.len() < 64 || fs.is_nan() || fs <= 0.0 {
        return None;
    }
    let spec = Welch::of(x, fs, Welch::length_for(fs, resolution_hz, x.len()));
    let lo = ((lo_hz / spec.df).ceil() as usize).max(2);
    let hi = ((0.45 * fs / spec.df) as usize).min(spec.amp.len() - 2);
    let floors = Floors::of(&spec, 0.1, lo as f64 * spec.df, hi as f64 * spec.df);
    let (mut best, mut best_snr) = (0usize, 0.0f64);
    for k in lo..hi {
        let a = spec.amp[k];
        if a < spec.amp[k - 1] || a < spec.amp[k + 1] {
            continue;
        }
        let fl = floors.at(k as f64 * spec.df);
        if fl > 0.0 && a / fl > best_snr {
            best_snr = a / fl;
            best = k;
        }
    }
    if best == 0 {
        return None;
    }
    let ln = |k: usize| spec.amp[k].max(1e-300).ln();
    let (a, b, c) = (ln(best - 1), ln(best), ln(best + 1));
    let den = a - 2.0 * b + c;
    let shift = if den < 0.0 {
        (0.5 * (a - c) / den).clamp(-0.5, 0.5)
    } else {
        0.0
    };
    Some(((best as f64 + shift) * spec.df, 20.0 * best_snr.log10()))
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::TAU;

    fn tone(fs: f64, f: f64, a: f64, n: usize) -> Vec<f64> {
        (0..n)
            .map(|i| a * (TAU * f * i as f64 / fs).sin())
            .collect()
    }

    /// A sine on a bin reads its amplitude (Hann, coherent gain removed) within 1 %.
    #[test]
    fn welch_reads_a_sines_amplitude() {
        let (fs, len) = (8192.0, 1024);
        let x = tone(fs, 1000.0, 2.5, 16 * len);
        let w = Welch::of(&x, fs, len);
        assert!((w.at(1000.0) / 2.5 - 1.0).abs() < 0.01, "{}", w.at(1000.0));
        assert!(w.at(3000.0) < 1e-6);
    }

    /// The tabulated floor is the ring's median at its grid points, and 0 where the ring is
    /// too narrow; the strongest line of a tone in noise is found at its frequency.
    #[test]
    fn floors_and_the_strongest_line() {
        let fs = 8192.0;
        let mut state = 1u64;
        let mut rnd = || {
            state = state
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (state >> 11) as f64 / (1u64 << 53) as f64 - 0.5
        };
        let x: Vec<f64> = tone(fs, 1234.5, 1.0, 1 << 16)
            .into_iter()
            .map(|v| v + 0.5 * rnd())
            .collect();
        let w = Welch::of(&x, fs, 4096);
        let f = Floors::of(&w, 0.1, 100.0, 3000.0);
        assert_eq!(f.at(100.0), w.floor(100.0, 0.1));
        assert_eq!(f.at(50.0), 0.0);
        let (hz, snr) = strongest_line(&x, fs, 50.0, 2.0).unwrap();
        assert!((hz - 1234.5).abs() < 0.5 && snr > 30.0, "{hz} {snr}");
    }
}
