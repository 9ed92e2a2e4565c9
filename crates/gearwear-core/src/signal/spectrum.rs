//! Amplitude spectra and mesh-harmonic amplitudes (rustfft).
//!
//! * [`amplitude_spectrum`]: one-sided amplitude spectrum with a Hann or flat-top window,
//!   scaled so a sine of amplitude A at a bin centre reads A (divide by Σw, double the
//!   non-DC bins); dB re 1 unit with [`to_db`].
//! * [`mesh_harmonics`]: leakage-free amplitudes of the mesh harmonics by **order tracking**
//!   against once-per-revolution marks of the pinion angle, as a sum over the samples
//!   themselves (no interpolation of the signal); speed fluctuation does not smear them, and no
//!   window is needed.
//! * [`angle_resample`]: the signal at N equal steps of the pinion angle over its whole
//!   revolutions (linear phase between the marks, Lanczos-8 interpolation in time), for the
//!   virtual rig's angle table.

use rustfft::num_complex::Complex;

/// Spectral window.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum Window {
    /// Hann window (good frequency resolution; amplitude exact only at bin centres).
    Hann,
    /// Flat-top window (amplitude within 0.01 dB anywhere between bins).
    FlatTop,
}

/// The periodic window `w` of `n` samples (x = i/n) [-].
pub(crate) fn window(w: Window, n: usize) -> Vec<f64> {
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
    super::fft::forward_in_place(&mut buf);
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

/// A line spectrum's envelope for drawing: the largest amplitude of `a` at frequencies `f`
/// [Hz] in each of `bins` equal bins of x = f·`scale` over (0, `x_max`] (e.g. `scale` = 1/f_shaft
/// for orders), with the x where it stands; DC and empty bins left out. Every line keeps its
/// height and the floor becomes a band, where all of an FFT's bins would fill a plot.
pub fn peak_envelope(f: &[f64], a: &[f64], scale: f64, x_max: f64, bins: usize) -> Vec<(f64, f64)> {
    let bins = bins.max(1);
    let mut peak = vec![(0.0f64, 0.0f64); bins];
    for (fi, ai) in f.iter().zip(a).skip(1) {
        let x = fi * scale;
        if x.is_nan() || x > x_max {
            break;
        }
        let b = ((x / x_max * bins as f64) as usize).min(bins - 1);
        if *ai > peak[b].1 {
            peak[b] = (x, *ai);
        }
    }
    peak.into_iter().filter(|p| p.1 > 0.0).collect()
}

/// 20 log10(a / reference), floored at −300 dB.
pub fn to_db(a: f64, reference: f64) -> f64 {
    20.0 * (a / reference).max(1e-15).log10()
}

/// Resamples `x` (uniform in time) at `per_rev` equal steps of the shaft angle `angle` [rad]
/// (monotonic increasing, same length) over as many whole revolutions as fit; returns the
/// resampled signal and the number of revolutions M.
///
/// The angle is used as a once-per-revolution tachometer would be: the instants t_k at which
/// it passes a₀ + 2πk are found (linear interpolation between samples), and inside each
/// revolution the phase is taken linear in time, t_{k,j} = t_k + (j/N_s)(t_{k+1} − t_k). The
/// shaft's own torsional vibration at the mesh frequency and above (and its aliases in the
/// point-sampled angle) then does not phase-modulate the resampling, which it would if each
/// target angle were inverted through the vibrating angle samples.
pub fn angle_resample(x: &[f64], angle: &[f64], per_rev: usize) -> (Vec<f64>, usize) {
    let n = x.len().min(angle.len());
    if n < 4 || per_rev < 2 {
        return (vec![], 0);
    }
    let marks = revolution_marks(&angle[..n]);
    let revs = marks.len() - 1;
    let mut out = Vec::with_capacity(revs * per_rev);
    for k in 0..revs {
        let (u0, u1) = (marks[k], marks[k + 1]);
        for jj in 0..per_rev {
            let u = u0 + (u1 - u0) * jj as f64 / per_rev as f64;
            out.push(super::tsa::sample_at(
                &x[..n],
                u,
                super::tsa::Interpolation::Sinc,
            ));
        }
    }
    (out, revs)
}

/// The whole number of samples per revolution of `angle` [rad] when every once-per-revolution
/// crossing a₀ + 2πk falls within 10⁻³ of a sample of k times it (a run whose step is locked to
/// the mesh, [`crate::dynamics::DynamicsOptions::mesh_locked_step`], with an output sample
/// every step), with the whole revolutions M;
/// `None` otherwise or with fewer than one revolution.
pub fn whole_samples_per_rev(angle: &[f64]) -> Option<(usize, usize)> {
    if angle.len() < 4 {
        return None;
    }
    let marks = revolution_marks(angle);
    let revs = marks.len() - 1;
    if revs == 0 {
        return None;
    }
    let per = ((marks[revs] - marks[0]) / revs as f64).round();
    let ok = per >= 2.0
        && marks
            .iter()
            .enumerate()
            .all(|(k, &m)| (m - marks[0] - k as f64 * per).abs() < 1e-3);
    ok.then_some((per as usize, revs))
}

/// Fractional sample index of each whole-revolution crossing a₀ + 2πk of `angle`, k = 0..=M.
fn revolution_marks(angle: &[f64]) -> Vec<f64> {
    let n = angle.len();
    let tau = std::f64::consts::TAU;
    let a0 = angle[0];
    let revs = ((angle[n - 1] - a0) / tau).floor().max(0.0) as usize;
    let mut marks = Vec::with_capacity(revs + 1);
    let mut j = 0usize;
    for k in 0..=revs {
        let target = a0 + tau * k as f64;
        while j + 2 < n && angle[j + 1] < target {
            j += 1;
        }
        let (aj, aj1) = (angle[j], angle[j + 1]);
        let frac = if aj1 > aj {
            ((target - aj) / (aj1 - aj)).clamp(0.0, 1.0)
        } else {
            0.0
        };
        marks.push(j as f64 + frac);
    }
    marks
}

/// Order tracking without interpolation of the signal, against a once-per-revolution tach:
/// the instants at which the pinion angle passes a₀ + 2πk are found (linear interpolation of
/// the angle samples), and the shaft phase φ [rev] between them is a cubic Hermite curve
/// through those marks (slopes by centred differences), as a rig's TSA would build it. The
/// body's own torsional vibration is deliberately *not* used as phase: at the mesh
/// frequency and above it phase-modulates the large high-order content onto the mesh orders
/// (on the default pair, using the raw angle turned a 2× of 0.10 m/s² into 0.74 m/s²).
/// A_h = 2 |∫₀^M x e^{−i2π h z φ} dφ| / M is a sum over the samples themselves, each weighted
/// by dφ/di. For a constant speed with a whole number of samples per revolution this is
/// exactly the DFT bin, slow speed fluctuation is followed by the cubic phase, and no value
/// between samples is ever needed, so the large content near the Nyquist frequency
/// (the stiffness-jump response) cannot leak into the mesh orders through interpolation
/// error (interpolating resampling gave 5–35 % errors on the default pair). Over two or more
/// whole revolutions the integral carries a Hann window in the phase, w = 1 − cos(2πφ/M)
/// (normalised by ∫w dφ): a sum over samples of a window that does not start and end on
/// samples leaks O(1/N) of the large high harmonics into the mesh orders through its ends
/// (±3 % of 1× on a 20-revolution record of the default pair at 20 kHz, with where the record
/// starts; docs/model.md §7.3); the window's zero ends remove that, and revolution orders are
/// whole bins, so a mesh order and its sidebands at ±1 revolution order, M ≥ 2 bins away, stay
/// apart. `per_rev` is kept for the callers' N_s and unused.
pub fn mesh_harmonics(x: &[f64], angle: &[f64], z: u32, per_rev: usize, count: usize) -> Vec<f64> {
    let _ = per_rev;
    let n = x.len().min(angle.len());
    if n < 4 {
        return vec![0.0; count];
    }
    let marks = revolution_marks(&angle[..n]);
    let m = marks.len() - 1;
    if m == 0 {
        return vec![0.0; count];
    }
    let tau = std::f64::consts::TAU;
    // slope dφ/du at each mark [rev per sample]: centred differences, one-sided at the ends
    let slope: Vec<f64> = (0..=m)
        .map(|k| {
            let (a, b) = (k.saturating_sub(1), (k + 1).min(m));
            (b - a) as f64 / (marks[b] - marks[a])
        })
        .collect();
    let mut acc = vec![(0.0f64, 0.0f64); count];
    let mut wsum = 0.0;
    for k in 0..m {
        let (u0, u1) = (marks[k], marks[k + 1]);
        let hk = u1 - u0;
        if hk <= 0.0 {
            continue;
        }
        let (d0, d1) = (slope[k] * hk, slope[k + 1] * hk);
        let mut i = u0.ceil() as usize;
        while (i as f64) < u1 && i < n {
            // cubic Hermite φ(s) on s ∈ [0, 1) with φ(0) = 0, φ(1) = 1, φ'(0) = d0, φ'(1) = d1
            let t = (i as f64 - u0) / hk;
            let (t2, t3) = (t * t, t * t * t);
            // φ − k: the whole revolutions k drop out of e^{−i 2π h z φ} (h z is an integer)
            let phi = (-2.0 * t3 + 3.0 * t2) + d0 * (t3 - 2.0 * t2 + t) + d1 * (t3 - t2);
            let dphi = ((-6.0 * t2 + 6.0 * t)
                + d0 * (3.0 * t2 - 4.0 * t + 1.0)
                + d1 * (3.0 * t2 - 2.0 * t))
                / hk; // [rev per sample]
            // e^{i 2π h z φ} for h = 1, 2, … by the angle-addition recurrence from the first
            // (one sin_cos per sample instead of two per order)
            let (s1, c1) = (tau * z as f64 * phi).sin_cos();
            let (mut sh, mut ch) = (s1, c1);
            let w = if m >= 2 {
                1.0 - (tau * (k as f64 + phi) / m as f64).cos()
            } else {
                1.0
            };
            let wx = w * dphi * x[i];
            for a in acc.iter_mut() {
                a.0 += wx * ch;
                a.1 -= wx * sh;
                (sh, ch) = (sh * c1 + ch * s1, ch * c1 - sh * s1);
            }
            wsum += w * dphi;
            i += 1;
        }
    }
    if wsum <= 0.0 {
        return vec![0.0; count];
    }
    acc.iter()
        .map(|(re, im)| 2.0 * (re * re + im * im).sqrt() / wsum)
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

#[cfg(test)]
mod order_tracking_tests {
    use super::*;

    /// Synchronous content only, at a speed with a non-integer number of samples per
    /// revolution (810.6), with components near the Nyquist frequency 300–3000× larger than
    /// the mesh harmonics, and a sideband one revolution order beside 1× (order 20, 0.2): the
    /// harmonics come back within 10⁻⁴. Without the Hann window the sum over samples of a
    /// window that does not start and end on samples leaked O(1/N) of the large components
    /// (1.5 % on 2×); interpolating resampling gave errors of 5–35 % here.
    #[test]
    fn mesh_harmonics_ignore_large_near_nyquist_orders() {
        let fs = 20_000.0;
        let rev_hz = 25.0 * 0.987;
        let n = 16_001;
        let tau = std::f64::consts::TAU;
        let comps = [
            (19.0, 0.66),
            (38.0, 0.10),
            (57.0, 0.66),
            (380.0, 300.0),
            (342.0, 200.0),
            (304.0, 100.0),
            (7.0, 3.0),
            (20.0, 0.2),
        ];
        let x: Vec<f64> = (0..n)
            .map(|i| {
                let ph = rev_hz * i as f64 / fs;
                comps
                    .iter()
                    .map(|(o, a)| a * (tau * o * ph + 0.1 * o).sin())
                    .sum()
            })
            .collect();
        let angle: Vec<f64> = (0..n).map(|i| tau * rev_hz * i as f64 / fs + 0.3).collect();
        let h = mesh_harmonics(&x, &angle, 19, 1024, 3);
        for (got, want) in h.iter().zip([0.66, 0.10, 0.66]) {
            assert!((got / want - 1.0).abs() < 1e-4, "{h:?}");
        }
    }
}
