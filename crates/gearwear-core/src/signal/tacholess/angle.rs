//! Refinement of the tacholess shaft angle in the angle domain and its pulses (docs/model.md
//! §8.3, steps 4–5): the record resampled onto the present angle, where the followed line is a
//! stationary order, band-passed there, made analytic (FFT); its unwrapped phase divided by the
//! line's order is the new angle. The band's FFT wraps at the record's ends, so the first and
//! last 2/b revolutions (b the band in orders) are dropped from the residual and the pulses.

use super::super::fft::{forward_in_place, inverse};
use super::super::tsa::{Interpolation, sample_at};
use rustfft::num_complex::Complex;
use std::f64::consts::TAU;

/// Analytic signal of `x` keeping the positive-frequency bins in [lo, hi] (bin units).
pub(super) fn analytic_band(x: &[f64], lo: f64, hi: f64) -> Vec<Complex<f64>> {
    let n = x.len();
    let mut buf: Vec<Complex<f64>> = x.iter().map(|&v| Complex::new(v, 0.0)).collect();
    forward_in_place(&mut buf);
    for (k, c) in buf.iter_mut().enumerate() {
        let f = k as f64;
        if k <= n / 2 && f >= lo && f <= hi {
            *c *= 2.0;
        } else {
            *c = Complex::new(0.0, 0.0);
        }
    }
    inverse(n).process(&mut buf);
    buf.iter_mut().for_each(|c| *c /= n as f64);
    buf
}

/// Unwrapped phase of an analytic signal [rad].
pub(super) fn unwrapped(z: &[Complex<f64>]) -> Vec<f64> {
    let mut out = Vec::with_capacity(z.len());
    let (mut prev, mut offset) = (0.0, 0.0);
    for (i, c) in z.iter().enumerate() {
        let p = c.arg();
        if i > 0 {
            let d = p - prev;
            if d > std::f64::consts::PI {
                offset -= TAU;
            } else if d < -std::f64::consts::PI {
                offset += TAU;
            }
        }
        prev = p;
        out.push(p + offset);
    }
    out
}

/// Sample positions (in samples) of the uniform angles θ0 + 2πj/`per_rev`, j < `m`, inverting
/// the monotone angle `theta` [rad].
fn times_of_angles(theta: &[f64], per_rev: usize, m: usize) -> Vec<f64> {
    let n = theta.len();
    let mut t_of = Vec::with_capacity(m);
    let mut i = 0usize;
    for j in 0..m {
        let target = theta[0] + TAU * j as f64 / per_rev as f64;
        while i + 1 < n && theta[i + 1] < target {
            i += 1;
        }
        let (a, b) = (theta[i], theta[(i + 1).min(n - 1)]);
        let w = if b > a { (target - a) / (b - a) } else { 0.0 };
        t_of.push(i as f64 + w.clamp(0.0, 1.0));
    }
    t_of
}

/// One refinement of input angle `theta` [rad] at the samples of `x` by the line at input
/// order `order` within ±`band` input orders: the new angle and the RMS of the correction of
/// the line's phase over the interior [rad]; `None` when the angle spans under two turns.
pub(super) fn refine(x: &[f64], theta: &[f64], order: f64, band: f64) -> Option<(Vec<f64>, f64)> {
    let n = x.len();
    let revs = ((theta[n - 1] - theta[0]) / TAU).floor() as usize;
    if revs < 2 {
        return None;
    }
    let per_rev = ((n as f64 / revs as f64).ceil() as usize).next_power_of_two();
    let m = revs * per_rev;
    let t_of = times_of_angles(theta, per_rev, m);
    let xa: Vec<f64> = t_of
        .iter()
        .map(|&u| sample_at(x, u, Interpolation::Cubic))
        .collect();
    // order domain: bin k is input order k / revs
    let rr = revs as f64;
    let pa = unwrapped(&analytic_band(
        &xa,
        (order - band) * rr,
        (order + band) * rr,
    ));
    let corr: Vec<f64> = pa
        .iter()
        .enumerate()
        .map(|(j, &p)| (p - pa[0]) / order - TAU * j as f64 / per_rev as f64)
        .collect();
    // the correction's mean is an arbitrary angle offset; its RMS about the mean over the
    // interior (away from the band's wrap) measures how far the angle moved
    let margin = ((2.0 / band).ceil() as usize * per_rev).min(m / 4);
    let inner = &corr[margin..m - margin];
    let len = inner.len().max(1) as f64;
    let cm = inner.iter().sum::<f64>() / len;
    let residual = order * (inner.iter().map(|v| (v - cm) * (v - cm)).sum::<f64>() / len).sqrt();
    // θ at sample times: θ(t_of[j]) = θ0 + 2πj/per_rev + corr[j], linear between the uniform
    // angles and extrapolated linearly past the first and last
    let mut new = Vec::with_capacity(n);
    let mut j = 0usize;
    for i in 0..n {
        let u = i as f64;
        while j + 2 < m && t_of[j + 1] < u {
            j += 1;
        }
        let jb = j + 1;
        let (ta, tb) = (t_of[j], t_of[jb]);
        let w = if tb > ta { (u - ta) / (tb - ta) } else { 0.0 };
        let th_a = TAU * j as f64 / per_rev as f64 + corr[j];
        let th_b = TAU * jb as f64 / per_rev as f64 + corr[jb];
        new.push(theta[0] + th_a + w * (th_b - th_a));
    }
    Some((new, residual))
}

/// Pulse times [s] where input angle `theta` [rad] at `fs` [Hz] passes whole multiples of
/// `step` [input rad], between `lo` and `hi` [input rad].
pub(super) fn pulses(theta: &[f64], fs: f64, step: f64, lo: f64, hi: f64) -> Vec<f64> {
    let mut out = Vec::new();
    let mut k = (lo / step).ceil();
    for i in 1..theta.len() {
        let target = step * k;
        if target > hi {
            break;
        }
        if theta[i] >= target && theta[i - 1] < target {
            let w = (target - theta[i - 1]) / (theta[i] - theta[i - 1]);
            out.push((i as f64 - 1.0 + w) / fs);
            k += 1.0;
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A line of order 19 on an angle that runs 1 % fast and wobbles: one refinement brings
    /// the angle onto the line's within 10⁻³ rad of the shaft, and the pulses of a linear angle
    /// are uniform.
    #[test]
    fn refinement_follows_the_line_and_pulses_are_uniform() {
        let fs = 5000.0;
        let n = 50_000;
        let true_angle = |i: usize| TAU * 10.0 * i as f64 / fs;
        let x: Vec<f64> = (0..n).map(|i| (19.0 * true_angle(i)).cos()).collect();
        let guess: Vec<f64> = (0..n)
            .map(|i| 1.01 * true_angle(i) + 0.002 * (0.3 * true_angle(i)).sin())
            .collect();
        let (theta, _) = refine(&x, &guess, 19.0, 0.5).unwrap();
        // compare the increments (the angle's offset is arbitrary) over the interior
        let (a, b) = (n / 4, 3 * n / 4);
        let d = (theta[b] - theta[a]) - (true_angle(b) - true_angle(a));
        assert!(d.abs() < 1e-3, "{d}");
        let lin: Vec<f64> = (0..1000).map(|i| i as f64 * 0.01).collect();
        let p = pulses(&lin, 100.0, 0.5, 0.25, 9.0);
        assert_eq!(p.len(), 18);
        assert!(p.windows(2).all(|w| (w[1] - w[0] - 0.5).abs() < 1e-9));
        let z: Vec<Complex<f64>> = (0..100)
            .map(|k| Complex::from_polar(1.0, 0.3 * k as f64))
            .collect();
        let u = unwrapped(&z);
        assert!((u[99] - 0.3 * 99.0).abs() < 1e-9);
    }
}
