//! Amplitude spectra and mesh-harmonic amplitudes (rustfft).
//!
//! * [`amplitude_spectrum`]: one-sided amplitude spectrum with a Hann or flat-top window,
//!   scaled so a sine of amplitude A at a bin centre reads A (divide by Σw, double the
//!   non-DC bins); dB re 1 unit with [`to_db`].
//! * [`mesh_harmonics`]: leakage-free amplitudes of the mesh harmonics by **angle-synchronous
//!   resampling**: the signal is resampled at N_s equal steps of the pinion angle over a whole
//!   number M of pinion revolutions (six-point Lagrange interpolation in time, angle inverted by
//!   linear interpolation of the monotonic angle samples); the h-th mesh harmonic is then order
//!   h·z_p, exactly bin h·z_p·M of the M·N_s-point DFT, amplitude 2|X|/(M N_s). Speed
//!   fluctuation does not smear it, and no window is needed.

use rustfft::FftPlanner;
use rustfft::num_complex::Complex;

/// Spectral window.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum Window {
    /// Hann window (good frequency resolution; amplitude exact only at bin centres).
    Hann,
    /// Flat-top window (amplitude within 0.01 dB anywhere between bins).
    FlatTop,
}

fn window(w: Window, n: usize) -> Vec<f64> {
    let tau = std::f64::consts::TAU;
    (0..n)
        .map(|i| {
            let x = i as f64 / n as f64;
            match w {
                Window::Hann => 0.5 - 0.5 * (tau * x).cos(),
                // SRS flat-top coefficients (HFT-like 5-term, as in common DSP libraries)
                Window::FlatTop => {
                    0.215_578_95 - 0.416_631_58 * (tau * x).cos()
                        + 0.277_263_158 * (2.0 * tau * x).cos()
                        - 0.083_578_947 * (3.0 * tau * x).cos()
                        + 0.006_947_368 * (4.0 * tau * x).cos()
                }
            }
        })
        .collect()
}

/// One-sided amplitude spectrum of `x` sampled at `fs` [Hz]: (frequencies [Hz], amplitudes in
/// the unit of x). The mean is removed first.
pub fn amplitude_spectrum(x: &[f64], fs: f64, w: Window) -> (Vec<f64>, Vec<f64>) {
    let n = x.len();
    if n < 2 {
        return (vec![], vec![]);
    }
    let mean = x.iter().sum::<f64>() / n as f64;
    let win = window(w, n);
    let sum_w: f64 = win.iter().sum();
    let mut buf: Vec<Complex<f64>> = x
        .iter()
        .zip(&win)
        .map(|(v, w)| Complex::new((v - mean) * w, 0.0))
        .collect();
    FftPlanner::new().plan_fft_forward(n).process(&mut buf);
    let half = n / 2 + 1;
    let freqs = (0..half).map(|k| k as f64 * fs / n as f64).collect();
    let amps = (0..half)
        .map(|k| {
            let a = buf[k].norm() / sum_w;
            if k == 0 || (n.is_multiple_of(2) && k == n / 2) {
                a
            } else {
                2.0 * a
            }
        })
        .collect();
    (freqs, amps)
}

/// 20 log10(a / reference), floored at −300 dB.
pub fn to_db(a: f64, reference: f64) -> f64 {
    20.0 * (a / reference).max(1e-15).log10()
}

/// Six-point Lagrange (quintic) interpolation of uniform samples `y` at fractional index u.
/// Amplitude error for a sine with ≥ 8 samples per period: < 0.1 % (0.02 % at 10 samples).
fn lagrange6(y: &[f64], u: f64) -> f64 {
    let n = y.len();
    if n < 6 {
        let i = (u.floor().max(0.0) as usize).min(n - 2);
        let t = u - i as f64;
        return y[i] + t * (y[i + 1] - y[i]);
    }
    let i = (u.floor() as isize).clamp(2, n as isize - 4) as usize;
    let t = u - i as f64; // in [-2, 3] at the ends, [0, 1) inside
    let nodes = [-2.0, -1.0, 0.0, 1.0, 2.0, 3.0];
    let mut sum = 0.0;
    for (a, &xa) in nodes.iter().enumerate() {
        let mut w = 1.0;
        for (b, &xb) in nodes.iter().enumerate() {
            if a != b {
                w *= (t - xb) / (xa - xb);
            }
        }
        sum += w * y[i + a - 2];
    }
    sum
}

/// Resamples `x` (uniform in time) at `per_rev` equal steps of the shaft angle `angle` [rad]
/// (monotonic increasing, same length) over as many whole revolutions as fit; returns the
/// resampled signal and the number of revolutions M.
pub fn angle_resample(x: &[f64], angle: &[f64], per_rev: usize) -> (Vec<f64>, usize) {
    let n = x.len().min(angle.len());
    if n < 4 || per_rev < 2 {
        return (vec![], 0);
    }
    let tau = std::f64::consts::TAU;
    let a0 = angle[0];
    let revs = ((angle[n - 1] - a0) / tau).floor() as usize;
    let mut out = Vec::with_capacity(revs * per_rev);
    let mut j = 0usize;
    for k in 0..revs * per_rev {
        let target = a0 + tau * k as f64 / per_rev as f64;
        while j + 2 < n && angle[j + 1] < target {
            j += 1;
        }
        let (aj, aj1) = (angle[j], angle[j + 1]);
        let u = j as f64
            + if aj1 > aj {
                ((target - aj) / (aj1 - aj)).clamp(0.0, 1.0)
            } else {
                0.0
            };
        out.push(lagrange6(&x[..n], u));
    }
    (out, revs)
}

/// Amplitudes of mesh harmonics h = 1..=`count` of signal `x` with pinion angle `angle`,
/// pinion teeth `z`, `per_rev` samples per revolution (see the module docs).
pub fn mesh_harmonics(x: &[f64], angle: &[f64], z: u32, per_rev: usize, count: usize) -> Vec<f64> {
    let (y, revs) = angle_resample(x, angle, per_rev);
    if revs == 0 {
        return vec![0.0; count];
    }
    let l = y.len();
    let mut buf: Vec<Complex<f64>> = y.iter().map(|&v| Complex::new(v, 0.0)).collect();
    FftPlanner::new().plan_fft_forward(l).process(&mut buf);
    (1..=count)
        .map(|h| {
            let bin = h * z as usize * revs;
            if bin < l / 2 {
                2.0 * buf[bin].norm() / l as f64
            } else {
                0.0
            }
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn spectrum_scaling_reads_the_sine_amplitude() {
        let fs = 1000.0;
        let n = 1000;
        let x: Vec<f64> = (0..n)
            .map(|i| 3.0 * (std::f64::consts::TAU * 50.0 * i as f64 / fs).sin())
            .collect();
        for w in [Window::Hann, Window::FlatTop] {
            let (f, a) = amplitude_spectrum(&x, fs, w);
            let k = f.iter().position(|&v| (v - 50.0).abs() < 1e-9).unwrap();
            assert!((a[k] - 3.0).abs() < 3e-3 * 3.0, "{w:?}: {}", a[k]);
        }
        // flat-top half a bin off centre: within its passband ripple of 0.01 dB (0.115 %)
        let x: Vec<f64> = (0..n)
            .map(|i| 3.0 * (std::f64::consts::TAU * 50.5 * i as f64 / fs).sin())
            .collect();
        let (_, a) = amplitude_spectrum(&x, fs, Window::FlatTop);
        let peak = a.iter().copied().fold(0.0, f64::max);
        assert!((peak - 3.0).abs() < 3.0 * 1.2e-3, "{peak}");
    }
}
