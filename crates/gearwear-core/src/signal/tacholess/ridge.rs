//! The speed ridge of the tacholess estimate (docs/model.md §8.3, step 3): a short-time
//! spectrum (Hann frames whose main lobe fits in the carrier's band, hop a quarter frame) gives
//! the speed frame by frame as the comb maximum of the followed stage's harmonics within
//! ±`max_variation` of the mean, refined by a parabola; a median of five frames takes out
//! single-frame slips, and the integral of the interpolated ridge is the first shaft angle.

use super::super::fft::forward;
use super::super::spectrum::{Window, window};
use super::super::tsa::TsaError;
use rustfft::num_complex::Complex;
use std::f64::consts::TAU;

/// The ridge: frame centres [s] and the median-filtered input speed there [rev/s].
pub(super) struct Ridge {
    pub(super) times: Vec<f64>,
    pub(super) speed: Vec<f64>,
}

/// What the ridge follows: the carrier's band [Hz], the input orders of its stage's
/// harmonics with their long-spectrum amplitudes (the weights), the mean input speed [rev/s]
/// and the largest relative variation searched [-].
pub(super) struct RidgeSearch<'a> {
    pub(super) band_hz: f64,
    pub(super) orders: &'a [f64],
    pub(super) long_amp: &'a [f64],
    pub(super) f1: f64,
    pub(super) max_variation: f64,
}

/// The best relative speed of one frame's magnitudes `mag` (bin width `fdf` [Hz]) on a grid
/// of `points` steps of `step` from 1 − v: (speed ratio, whether the maximum is at the grid's
/// edge).
fn frame_speed(
    mag: &[f64],
    fdf: f64,
    r: &RidgeSearch<'_>,
    step: f64,
    points: usize,
) -> (f64, bool) {
    let read = |f: f64| {
        let u = f / fdf;
        let k = u.floor() as usize;
        if k + 1 >= mag.len() {
            return 0.0;
        }
        let t = u - k as f64;
        mag[k] * (1.0 - t) + mag[k + 1] * t
    };
    let score = |q: f64| -> f64 {
        r.orders
            .iter()
            .zip(r.long_amp)
            .map(|(&o, la)| read(o * r.f1 * q) / la)
            .sum()
    };
    let q_of = |i: usize| 1.0 - r.max_variation + i as f64 * step;
    let (mut bi, mut bs) = (0usize, f64::NEG_INFINITY);
    for i in 0..points {
        let v = score(q_of(i));
        if v > bs {
            bs = v;
            bi = i;
        }
    }
    let edge = bi == 0 || bi + 1 >= points;
    // parabola through the maximum and its neighbours
    let mut q = q_of(bi);
    if !edge {
        let (a, c) = (score(q_of(bi - 1)), score(q_of(bi + 1)));
        let den = a - 2.0 * bs + c;
        if den < 0.0 {
            q += step * (0.5 * (a - c) / den).clamp(-0.5, 0.5);
        }
    }
    (q, edge)
}

/// The speed ridge of record `x` sampled at `fs` [Hz]; refused when more than 5 % of the
/// frames sit at the edge of the range (the speed varies more than searched). `to_rpm` turns
/// an input speed into the nominal shaft's, for the message.
pub(super) fn ridge(
    x: &[f64],
    fs: f64,
    r: &RidgeSearch<'_>,
    to_rpm: f64,
) -> Result<Ridge, TsaError> {
    let n = x.len();
    let mut flen = ((2.0 * fs / r.band_hz).ceil() as usize)
        .next_power_of_two()
        .max(64);
    while flen > 64 && flen * 4 > n {
        flen /= 2;
    }
    let hop = (flen / 4).max(1);
    let fw = window(Window::Hann, flen);
    let fft = forward(flen);
    let fdf = fs / flen as f64;
    let top = r.orders.last().copied().unwrap_or(1.0) * r.f1;
    let step = 0.25 * fdf / top;
    let points = (2.0 * r.max_variation / step).ceil() as usize + 1;
    let mut buf = vec![Complex::new(0.0, 0.0); flen];
    let mut mag = vec![0.0; flen / 2 + 1];
    let (mut times, mut raw) = (Vec::new(), Vec::new());
    let mut at_edge = 0usize;
    let mut start = 0usize;
    while start + flen <= n {
        let seg = &x[start..start + flen];
        let mean = seg.iter().sum::<f64>() / flen as f64;
        for ((b, v), w) in buf.iter_mut().zip(seg).zip(&fw) {
            *b = Complex::new((v - mean) * w, 0.0);
        }
        fft.process(&mut buf);
        for (m, b) in mag.iter_mut().zip(&buf) {
            *m = b.norm();
        }
        let (q, edge) = frame_speed(&mag, fdf, r, step, points);
        at_edge += usize::from(edge);
        times.push((start as f64 + 0.5 * flen as f64) / fs);
        raw.push(r.f1 * q);
        start += hop;
    }
    if times.len() < 2 {
        return Err(TsaError::NoTach(
            "the record is too short for the speed ridge of the tacholess estimate".into(),
        ));
    }
    if at_edge * 20 > times.len() {
        return Err(TsaError::NoTach(format!(
            "the shaft speed varies by more than ±{:.0} % from its mean {:.1} rpm in {at_edge} of {} frames: the speed varies too much for the tacholess estimate",
            100.0 * r.max_variation,
            r.f1 * to_rpm,
            times.len()
        )));
    }
    Ok(Ridge {
        speed: median5(&raw),
        times,
    })
}

/// A running median of five (fewer at the ends).
fn median5(v: &[f64]) -> Vec<f64> {
    (0..v.len())
        .map(|i| {
            let mut w: Vec<f64> = v[i.saturating_sub(2)..(i + 3).min(v.len())].to_vec();
            let m = w.len() / 2;
            w.select_nth_unstable_by(m, f64::total_cmp);
            w[m]
        })
        .collect()
}

/// The input shaft's angle at each of `n` samples at `fs` [Hz]: the trapezoidal integral of
/// the ridge's speed, linear between frame centres and constant past the first and last
/// [rad].
pub(super) fn first_angle(ridge: &Ridge, n: usize, fs: f64) -> Vec<f64> {
    let (t, v) = (&ridge.times, &ridge.speed);
    let speed_at = |time: f64| -> f64 {
        let k = t.partition_point(|&c| c <= time);
        if k == 0 {
            v[0]
        } else if k >= t.len() {
            v[t.len() - 1]
        } else {
            let w = (time - t[k - 1]) / (t[k] - t[k - 1]);
            v[k - 1] * (1.0 - w) + v[k] * w
        }
    };
    let mut theta = Vec::with_capacity(n);
    let mut acc = 0.0;
    let mut prev = speed_at(0.0);
    theta.push(0.0);
    for i in 1..n {
        let s = speed_at(i as f64 / fs);
        acc += TAU * 0.5 * (prev + s) / fs;
        prev = s;
        theta.push(acc);
    }
    theta
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A single-frame slip is taken out by the running median; a constant ridge integrates to
    /// 2π f t.
    #[test]
    fn median_and_first_angle() {
        let v = [1.0, 1.0, 9.0, 1.0, 1.0, 1.0];
        assert!(median5(&v).iter().all(|&m| m == 1.0));
        let ridge = Ridge {
            times: vec![0.0, 1.0],
            speed: vec![2.0, 2.0],
        };
        let theta = first_angle(&ridge, 101, 100.0);
        assert!((theta[100] - TAU * 2.0).abs() < 1e-9, "{}", theta[100]);
    }
}
