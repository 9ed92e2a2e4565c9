//! Transfer path and sensor of the virtual rig (docs/model.md §10.1): what lies between the
//! bearing acceleration the model computes and the number the data acquisition stores.
//!
//! * **Structure**: a sum of base-excited modes, T(ω) = Σ_k g_k (ω_k² + 2iζ_kω_kω) /
//!   (ω_k² − ω² + 2iζ_kω_kω) (unit static gain when Σ g_k = 1), or none.
//! * **Sensor**: the accelerometer's mounted resonance, ω_s² / (ω_s² − ω² + 2iζ_sω_sω), and its
//!   bandwidth as a two-pole Butterworth low-pass, 1 / (1 − (ω/ω_c)² + i√2 ω/ω_c).
//! * **Anti-alias filter** of the acquisition: flat to 0.4 f_s, a raised-cosine taper to
//!   0.5 f_s, zero beyond (an ideal sigma-delta converter's response).
//!
//! The rig's signal is periodic in the pinion angle, so the chain is applied in the order
//! domain of that periodic table at the mean speed (each order at the frequency it has at the
//! mean speed: quasi-steady under speed fluctuation, like the response itself).

use rustfft::num_complex::Complex;
use std::f64::consts::TAU;

/// One structural mode of the housing.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct StructuralMode {
    /// Natural frequency [Hz].
    pub frequency_hz: f64,
    /// Damping ratio [-].
    pub damping: f64,
    /// Participation (static gain share) [-].
    pub gain: f64,
}

/// One point of a measured frequency response function.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct FrfPoint {
    /// Frequency [Hz].
    pub frequency_hz: f64,
    /// Magnitude |T| [-] (sensor acceleration over bearing acceleration).
    pub magnitude: f64,
    /// Phase [rad].
    pub phase_rad: f64,
}

/// The structure between bearing and sensor.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum TransferPath {
    /// The sensor sees the bearing acceleration itself (earlier releases).
    None,
    /// A sum of base-excited modes.
    Modes(Vec<StructuralMode>),
    /// A measured FRF (e.g. from a hammer test), frequencies increasing: magnitude and phase
    /// interpolated linearly between its points and held at its ends.
    Frf(Vec<FrfPoint>),
}

impl TransferPath {
    /// A generic small gearbox housing (an assumption, not a measured structure): modes at
    /// 2.2, 4.1 and 7.3 kHz with 4, 4 and 5 % damping and shares 0.5, 0.3, 0.2 of the static
    /// gain — panel and casing modes of a housing a few hundred millimetres across fall in
    /// this range.
    pub fn generic_housing() -> Self {
        Self::Modes(vec![
            StructuralMode {
                frequency_hz: 2200.0,
                damping: 0.04,
                gain: 0.5,
            },
            StructuralMode {
                frequency_hz: 4100.0,
                damping: 0.04,
                gain: 0.3,
            },
            StructuralMode {
                frequency_hz: 7300.0,
                damping: 0.05,
                gain: 0.2,
            },
        ])
    }

    /// T(f) [-].
    pub fn response(&self, f_hz: f64) -> Complex<f64> {
        match self {
            Self::None => Complex::new(1.0, 0.0),
            Self::Modes(modes) => {
                let w = TAU * f_hz;
                modes
                    .iter()
                    .map(|m| {
                        let wk = TAU * m.frequency_hz;
                        let c = 2.0 * m.damping * wk * w;
                        m.gain * Complex::new(wk * wk, c) / Complex::new(wk * wk - w * w, c)
                    })
                    .sum()
            }
            Self::Frf(points) => {
                let (first, last) = match (points.first(), points.last()) {
                    (Some(a), Some(b)) => (a, b),
                    _ => return Complex::new(1.0, 0.0),
                };
                let (mag, phase) = if f_hz <= first.frequency_hz {
                    (first.magnitude, first.phase_rad)
                } else if f_hz >= last.frequency_hz {
                    (last.magnitude, last.phase_rad)
                } else {
                    let i = points.partition_point(|p| p.frequency_hz <= f_hz).max(1);
                    let (a, b) = (&points[i - 1], &points[i]);
                    let w = (f_hz - a.frequency_hz) / (b.frequency_hz - a.frequency_hz);
                    (
                        a.magnitude + w * (b.magnitude - a.magnitude),
                        a.phase_rad + w * (b.phase_rad - a.phase_rad),
                    )
                };
                Complex::from_polar(mag, phase)
            }
        }
    }
}

/// The accelerometer.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Sensor {
    /// Mounted resonance [Hz]; `None` for an ideal sensor.
    pub resonance_hz: Option<f64>,
    /// Damping ratio of the mounted resonance [-].
    pub resonance_damping: f64,
    /// −3 dB bandwidth (two-pole Butterworth) [Hz]; `None` for unlimited.
    pub bandwidth_hz: Option<f64>,
}

impl Sensor {
    /// An ideal sensor (earlier releases).
    pub const IDEAL: Sensor = Sensor {
        resonance_hz: None,
        resonance_damping: 0.02,
        bandwidth_hz: None,
    };

    /// A general-purpose stud-mounted accelerometer (an assumption): resonance 28 kHz,
    /// 2 % damping, usable bandwidth 10 kHz.
    pub const GENERAL_PURPOSE: Sensor = Sensor {
        resonance_hz: Some(28_000.0),
        resonance_damping: 0.02,
        bandwidth_hz: Some(10_000.0),
    };

    /// S(f) [-].
    pub fn response(&self, f_hz: f64) -> Complex<f64> {
        let mut h = Complex::new(1.0, 0.0);
        if let Some(fs) = self.resonance_hz {
            let (w, ws) = (TAU * f_hz, TAU * fs);
            h *= Complex::new(ws * ws, 0.0)
                / Complex::new(ws * ws - w * w, 2.0 * self.resonance_damping * ws * w);
        }
        if let Some(fc) = self.bandwidth_hz {
            let r = f_hz / fc;
            h /= Complex::new(1.0 - r * r, std::f64::consts::SQRT_2 * r);
        }
        h
    }
}

/// Gain of the acquisition's anti-alias filter at `f_hz` for sample rate `fs_hz` [-].
pub fn anti_alias(f_hz: f64, fs_hz: f64) -> f64 {
    let (pass, stop) = (0.4 * fs_hz, 0.5 * fs_hz);
    if f_hz <= pass {
        1.0
    } else if f_hz >= stop {
        0.0
    } else {
        0.5 * (1.0 + (std::f64::consts::PI * (f_hz - pass) / (stop - pass)).cos())
    }
}

/// Applies the chain to a table periodic over `revs` pinion revolutions whose fundamental
/// (one revolution) is at `f_rev_hz`; `aa` is the acquisition rate [Hz] and the largest speed
/// as a multiple of the mean (anti-alias edge moved down by it), or `None` for no anti-alias
/// filter. The result has `out_len` points over the same revolutions (at least the table's):
/// the filtered spectrum zero-padded, i.e. the band-limited interpolation of the table.
pub fn apply_in_order_domain(
    table: &[f64],
    revs: usize,
    out_len: usize,
    f_rev_hz: f64,
    path: &TransferPath,
    sensor: &Sensor,
    aa: Option<(f64, f64)>,
) -> Vec<f64> {
    let n = table.len();
    if n < 2 || revs == 0 {
        return table.to_vec();
    }
    let m = out_len.max(n);
    let mut buf: Vec<Complex<f64>> = table.iter().map(|&v| Complex::new(v, 0.0)).collect();
    crate::signal::fft::forward_in_place(&mut buf);
    let mut out = vec![Complex::new(0.0, 0.0); m];
    for (i, c) in buf.iter().enumerate() {
        // bin i is order i/revs of the pinion (mirrored above n/2)
        let (k, mirrored) = if i <= n / 2 {
            (i, false)
        } else {
            (n - i, true)
        };
        let f = k as f64 / revs as f64 * f_rev_hz;
        let mut h = path.response(f) * sensor.response(f);
        if let Some((fs, top)) = aa {
            h *= anti_alias(f * top, fs);
        }
        let v = c * if mirrored { h.conj() } else { h };
        // the Nyquist bin of an even table is split between the two ends of the longer one
        if n.is_multiple_of(2) && i == n / 2 && m > n {
            out[i] += 0.5 * v;
            out[m - i] += 0.5 * v;
        } else if mirrored {
            out[m - (n - i)] = v;
        } else {
            out[i] = v;
        }
    }
    crate::signal::fft::inverse(m).process(&mut out);
    out.iter().map(|c| c.re / n as f64).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn single_mode_gain_and_phase() {
        let p = TransferPath::Modes(vec![StructuralMode {
            frequency_hz: 1000.0,
            damping: 0.05,
            gain: 1.0,
        }]);
        // static gain 1; at resonance |T| = √(1 + 4ζ²)/(2ζ)
        assert!((p.response(0.0) - Complex::new(1.0, 0.0)).norm() < 1e-15);
        let z = 0.05f64;
        let at = p.response(1000.0).norm();
        assert!(
            (at - (1.0 + 4.0 * z * z).sqrt() / (2.0 * z)).abs() < 1e-9,
            "{at}"
        );
        // far above: |T| → 2ζ f_k / f
        let hi = p.response(1e6).norm();
        assert!((hi - 2.0 * z * 1000.0 / 1e6).abs() < 1e-6, "{hi}");
        assert_eq!(TransferPath::None.response(123.0), Complex::new(1.0, 0.0));
    }

    #[test]
    fn butterworth_bandwidth_is_minus_3_db() {
        let s = Sensor {
            resonance_hz: None,
            resonance_damping: 0.02,
            bandwidth_hz: Some(10_000.0),
        };
        assert!((s.response(10_000.0).norm() - std::f64::consts::FRAC_1_SQRT_2).abs() < 1e-12);
        assert!((s.response(10.0).norm() - 1.0).abs() < 1e-6);
        assert_eq!(Sensor::IDEAL.response(5e4), Complex::new(1.0, 0.0));
        assert_eq!(anti_alias(0.3e4, 1e4), 1.0);
        assert_eq!(anti_alias(0.5e4, 1e4), 0.0);
        assert!((anti_alias(0.45e4, 1e4) - 0.5).abs() < 1e-12);
    }

    #[test]
    fn order_domain_filter_scales_a_tone_by_the_response() {
        // 4 revolutions of 256 points, order 19 at 25 Hz shaft speed: 475 Hz
        let (revs, per) = (4usize, 256usize);
        let n = revs * per;
        let t: Vec<f64> = (0..n)
            .map(|i| (TAU * 19.0 * i as f64 / per as f64).cos())
            .collect();
        let p = TransferPath::Modes(vec![StructuralMode {
            frequency_hz: 475.0,
            damping: 0.1,
            gain: 1.0,
        }]);
        let h = p.response(475.0);
        for m in [n, 3 * n] {
            let out = apply_in_order_domain(&t, revs, m, 25.0, &p, &Sensor::IDEAL, None);
            assert_eq!(out.len(), m);
            let err = (0..m)
                .map(|i| {
                    let want =
                        h.norm() * (TAU * 19.0 * (i * n) as f64 / (m * per) as f64 + h.arg()).cos();
                    (out[i] - want).abs()
                })
                .fold(0.0, f64::max);
            assert!(err < 1e-9, "{m}: {err}");
        }
    }
}
