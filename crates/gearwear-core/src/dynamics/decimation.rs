//! Anti-alias filter for taking every D-th integrator step as an output sample.
//!
//! The mesh-stiffness jumps excite the system up to tens of kHz (hundreds of m/s² at the 26th
//! to 30th mesh harmonic near the 12.3 kHz mode of the default pair). Point sampling at the
//! output rate f_o folds that content onto the band of interest — onto and around the mesh
//! harmonics themselves. The outputs that carry it (the accelerations) are therefore low-pass
//! filtered at the integrator rate before decimation with a linear-phase FIR:
//!
//! h[m] = 2 f_c sinc(2 f_c (m − H)) · I₀(β √(1 − ((m − H)/H)²)) / I₀(β), m = 0..2H, Σh = 1
//!
//! (windowed-sinc design with a Kaiser window; Oppenheim & Schafer, *Discrete-Time Signal
//! Processing*, 3rd ed., §7.6). f_c = 0.5 f_o / f_step, β = 7.857 for 80 dB stop-band
//! attenuation, and the length from Kaiser's formula N − 1 = (A − 8)/(2.285 Δω) with the
//! transition from 0.35 f_o to 0.65 f_o, so the band 0 … 0.35 f_o (0 … 7 kHz at 20 kHz) is
//! flat to 1e-4 and everything that could fold into it is 80 dB down. Zero phase: the filter is
//! centred on each output instant.

/// Kaiser window shape parameter for 80 dB attenuation: 0.1102 (A − 8.7) [-].
const BETA: f64 = 7.857;

/// Modified Bessel function of the first kind, order 0, by its power series
/// I₀(x) = Σ ((x/2)^k / k!)² (converges for all x; 40 terms reach 1e-16 for x ≤ 10).
fn bessel_i0(x: f64) -> f64 {
    let mut sum = 1.0;
    let mut term = 1.0;
    let q = 0.25 * x * x;
    for k in 1..60 {
        term *= q / (k as f64 * k as f64);
        sum += term;
        if term < 1e-17 * sum {
            break;
        }
    }
    sum
}

/// Taps of the anti-alias low-pass for decimation by `factor` (see the module docs); a single
/// unit tap for `factor` ≤ 1. Length 2H + 1 with H = ⌈0.5 (A − 8)/(2.285 · 2π · 0.3/D)⌉.
pub fn antialias_taps(factor: usize) -> Vec<f64> {
    if factor <= 1 {
        return vec![1.0];
    }
    let d = factor as f64;
    let dw = std::f64::consts::TAU * 0.3 / d;
    let h = ((80.0 - 8.0) / (2.285 * dw) / 2.0).ceil() as usize;
    let fc = 0.5 / d;
    let i0b = bessel_i0(BETA);
    let mut taps: Vec<f64> = (0..=2 * h)
        .map(|m| {
            let x = m as f64 - h as f64;
            let sinc = if x == 0.0 {
                1.0
            } else {
                let a = std::f64::consts::PI * 2.0 * fc * x;
                a.sin() / a
            };
            let r = x / h as f64;
            2.0 * fc * sinc * bessel_i0(BETA * (1.0 - r * r).max(0.0).sqrt()) / i0b
        })
        .collect();
    let sum: f64 = taps.iter().sum();
    taps.iter_mut().for_each(|t| *t /= sum);
    taps
}

#[cfg(test)]
mod tests {
    use super::*;

    fn gain(taps: &[f64], f: f64) -> f64 {
        let (mut re, mut im) = (0.0, 0.0);
        for (m, t) in taps.iter().enumerate() {
            let a = std::f64::consts::TAU * f * m as f64;
            re += t * a.cos();
            im += t * a.sin();
        }
        (re * re + im * im).sqrt()
    }

    /// The series against tabulated I₀ (Abramowitz & Stegun table 9.8): I₀(1) = 1.266065878,
    /// I₀(5) = 27.23987182.
    #[test]
    fn bessel_i0_values() {
        assert!((bessel_i0(1.0) - 1.266_065_878).abs() < 1e-8);
        assert!((bessel_i0(5.0) - 27.239_871_82).abs() < 1e-6);
    }

    /// Pass band 0 … 0.35 f_o flat within 1e-3 (the Kaiser design gives ≈ 1e-4), every
    /// frequency from 0.65 f_o up to the step Nyquist at least 75 dB down (design 80 dB).
    #[test]
    fn passband_flat_stopband_80_db() {
        for d in [4usize, 20, 40] {
            let t = antialias_taps(d);
            let fo = 1.0 / d as f64; // output rate in cycles per step
            for i in 0..=50 {
                let f = 0.35 * fo * i as f64 / 50.0;
                assert!(
                    (gain(&t, f) - 1.0).abs() < 1e-3,
                    "D {d} f {f}: {}",
                    gain(&t, f)
                );
            }
            let n = 2000;
            for i in 0..=n {
                let f = 0.65 * fo + (0.5 - 0.65 * fo) * i as f64 / n as f64;
                assert!(
                    gain(&t, f) < 10f64.powf(-75.0 / 20.0),
                    "D {d} f {f}: {}",
                    gain(&t, f)
                );
            }
        }
        assert_eq!(antialias_taps(1), vec![1.0]);
    }
}
