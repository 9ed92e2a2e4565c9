//! One TSA + indicator chain for simulated (virtual rig) and recorded vibration alike:
//! tach → pulses → synchronous average → order spectrum, decomposition, mesh harmonics,
//! indicators, speed (docs/model.md §8). The CLI `tsa` command and the app's TSA view call
//! [`analyse`].

use crate::error::Warning;
use crate::signal::Recording;
use crate::signal::indicators::{Indicators, Na4Baseline};
use crate::signal::tsa::{
    DecomposeSettings, Decomposition, Interpolation, PulsePhase, Resampling, TsaError,
    average_of_revolutions, block_standard_error, decompose, mesh_harmonics, order_spectrum,
    pulse_times, resampled_revolutions, speed_from_pulses, synchronous_average,
};

/// Settings of the TSA chain.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct TsaSettings {
    /// Tach pulses per revolution of the averaged shaft [-].
    pub pulses_per_rev: usize,
    /// Teeth on the averaged shaft, its mesh order z [-].
    pub teeth: u32,
    /// Samples per revolution N_s [-]; `None` for the default (see [`default_samples_per_rev`]).
    pub samples_per_rev: Option<usize>,
    /// Revolutions to average at most; `None` for all whole revolutions.
    pub max_revolutions: Option<usize>,
    /// Interpolation of the signal at the resampling instants.
    pub interpolation: Interpolation,
    /// Shaft orders 1..=S taken out of the residual signal [-].
    pub shaft_orders: usize,
    /// Sidebands ±1..=B of each mesh harmonic taken out of the difference signal [-].
    pub sideband_orders: usize,
    /// Tach thresholds (low, high) [unit of the tach]; `None` for 30 % / 70 % of its range.
    pub thresholds: Option<(f64, f64)>,
    /// Resampled revolutions kept for an overlay [-].
    pub overlay: usize,
    /// Revolutions per averaged block B [-] (1: revolution by revolution). With B > 1 each
    /// block of B revolutions is one period of the average (e.g. the hunting period of a pair,
    /// so every tooth of the other gear meets the same teeth in every block); orders are then
    /// counted per block (the mesh order is B·z, and the shaft orders and sidebands taken
    /// out by the decomposition are block orders).
    pub block_revolutions: usize,
    /// Band limit applied to the record before angle resampling, as a fraction of its sample
    /// rate: a 255-tap windowed-sinc FIR flat to about 0.8 of it and more than 70 dB down
    /// from it (docs/model.md §8.2); `None` for none. Interpolation at the resampling instants is accurate only well
    /// below the Nyquist frequency, and its error is not synchronous, so content near Nyquist
    /// would otherwise land in the residual and difference signals (default 0.25).
    #[serde(default = "default_band_limit")]
    pub band_limit: Option<f64>,
    /// Raise the band limit above `band_limit` where its passband would cut a mesh harmonic
    /// the report uses (3× the highest mesh order and its sidebands at the fastest revolution):
    /// to the least fraction (at most 0.5) that passes it within 0.1 % (default true; an
    /// explicit limit from the user is kept as given, with a warning when it cuts).
    #[serde(default = "default_true")]
    pub band_limit_raise: bool,
    /// A second whole mesh order of the averaged shaft (the other gear of a train's
    /// intermediate shaft) [-]: its harmonics are taken out of the residual and difference
    /// signals as the first mesh's are, and the band limit passes its 3rd harmonic too.
    #[serde(default)]
    pub other_mesh_order: Option<u32>,
    /// Shaft phase between tach pulses: the cubic through four pulses (default) or linear, the
    /// classical TSA, which under a speed that changes within a revolution misplaces the high
    /// orders (docs/model.md §8.2).
    #[serde(default)]
    pub pulse_phase: PulsePhase,
}

fn default_band_limit() -> Option<f64> {
    Some(0.25)
}

fn default_true() -> bool {
    true
}

impl TsaSettings {
    /// The interpolation and the phase between pulses.
    pub fn resampling(&self) -> Resampling {
        Resampling {
            interpolation: self.interpolation,
            pulse_phase: self.pulse_phase,
        }
    }
}

impl Default for TsaSettings {
    fn default() -> Self {
        Self {
            pulses_per_rev: 1,
            teeth: 19,
            samples_per_rev: None,
            max_revolutions: None,
            interpolation: Interpolation::Sinc,
            shaft_orders: 2,
            sideband_orders: 1,
            thresholds: None,
            overlay: 8,
            block_revolutions: 1,
            pulse_phase: PulsePhase::Cubic,
            band_limit: default_band_limit(),
            band_limit_raise: true,
            other_mesh_order: None,
        }
    }
}

/// Least default N_s: the power of two ≥ 4 × (3 z) and ≥ 256, so the third mesh harmonic and
/// its sidebands lie well below the Nyquist order N_s/2. [`analyse`] raises it to the power of
/// two at or above the samples the record holds per revolution, so resampling never
/// decimates (which would fold high orders onto the mesh orders).
pub fn default_samples_per_rev(teeth: u32) -> usize {
    (12 * teeth as usize).max(256).next_power_of_two()
}

/// Speed of the averaged shaft over the record [rpm].
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct SpeedStats {
    /// Mean over the averaged revolutions [rpm].
    pub mean: f64,
    /// Lowest revolution speed [rpm].
    pub min: f64,
    /// Highest revolution speed [rpm].
    pub max: f64,
}

/// What [`analyse`] found.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct TsaReport {
    /// Revolutions averaged M (the effective number; blocks × revolutions per block) [-].
    pub revolutions_averaged: usize,
    /// Samples per averaged period (one revolution, or one block) N_s [-].
    pub samples_per_rev: usize,
    /// Revolutions per averaged block [-].
    pub block_revolutions: usize,
    /// Tach pulses used [-].
    pub pulses: usize,
    /// The pulse times used [s].
    #[serde(skip)]
    pub pulse_times: Vec<f64>,
    /// The averaged revolution [unit of the signal].
    pub average: Vec<f64>,
    /// The first resampled revolutions [unit of the signal].
    pub overlay: Vec<Vec<f64>>,
    /// Order amplitudes, index = shaft order [unit of the signal].
    pub orders: Vec<f64>,
    /// Amplitudes at 1×, 2×, 3× mesh order [unit of the signal].
    pub mesh_harmonics: Vec<f64>,
    /// Standard errors of `mesh_harmonics` from the spread over blocks of revolutions (see
    /// [`crate::signal::tsa::block_standard_error`]); `None` each with fewer than 4 blocks
    /// [unit of the signal].
    pub mesh_harmonics_sigma: Vec<Option<f64>>,
    /// Regular, residual and difference signals.
    pub parts: Decomposition,
    /// Condition indicators.
    pub indicators: Indicators,
    /// Shaft speed [rpm].
    pub speed_rpm: SpeedStats,
    /// Speed of each revolution: (time [s], speed [rpm]).
    pub speed_trace: Vec<(f64, f64)>,
    /// Band limit applied before resampling, as a fraction of the sample rate (after any
    /// raise); `None` for none [-].
    pub band_limit: Option<f64>,
    /// Notes and validity warnings.
    pub warnings: Vec<Warning>,
}

/// Runs the TSA chain on `rec`, with the tach pulses taken from `pulses` when given, else
/// detected in the recording's tach waveform; `baseline` carries NA4's running baseline
/// across a sequence of records. The stages: the pulses ([`pulses_of`]), the samples per
/// period ([`samples_per_period`]), the band limit ([`band_limit_stage`]), the average with
/// its blocks, the order spectrum, decomposition, harmonics with their standard errors and
/// indicators, the speed ([`speed_stats`]).
pub fn analyse(
    rec: &Recording,
    pulses: Option<&[f64]>,
    settings: &TsaSettings,
    baseline: Option<&mut Na4Baseline>,
) -> Result<TsaReport, TsaError> {
    let mut warnings = Vec::new();
    let block = settings.block_revolutions;
    if !(1..=1000).contains(&block) {
        return Err(TsaError::BadSetting {
            field: "revolutions per block",
            value: block as f64,
            allowed: "in [1, 1000]",
        });
    }
    // a block of B revolutions is one averaged period: B·ppr pulses, B·z mesh order
    let ppr = settings.pulses_per_rev * block;
    let z = settings.teeth as usize * block;
    let ns_given = settings.samples_per_rev.map(|n| n * block);
    let mut ns =
        ns_given.unwrap_or_else(|| default_samples_per_rev(settings.teeth).max(256) * block);
    if z == 0 || 3 * z >= ns / 2 {
        return Err(TsaError::BadSetting {
            field: "samples per revolution",
            value: ns as f64,
            allowed: "above 6 × teeth (third mesh harmonic below the Nyquist order)",
        });
    }
    let p = pulses_of(rec, pulses, settings, &mut warnings)?;
    let p: &[f64] = &p;
    ns = samples_per_period(rec, p, ppr, ns, ns_given.is_some(), &mut warnings);
    let (vibration, applied) = band_limit_stage(rec, p, ppr, z, settings, &mut warnings)?;
    let vibration: &[f64] = &vibration;
    let r = synchronous_average(
        vibration,
        rec.sample_rate,
        p,
        ppr,
        ns,
        settings.max_revolutions,
        settings.resampling(),
    )?;
    if r.revolutions < 10 {
        warnings.push(Warning {
            kind: "few_revolutions",
            message: format!(
                "only {} revolutions averaged: asynchronous noise is reduced by just 1/√{} (docs/model.md §8 suggests M ≥ 30)",
                r.revolutions, r.revolutions
            ),
        });
    }
    let overlay = resampled_revolutions(
        vibration,
        rec.sample_rate,
        p,
        ppr,
        ns,
        settings.overlay,
        settings.resampling(),
    )?;
    let orders = order_spectrum(&r.average);
    let harmonics = mesh_harmonics(&orders, z, 3);
    let parts = decompose(
        &r.average,
        &DecomposeSettings {
            mesh_order: z,
            other_mesh_order: settings.other_mesh_order.map(|o| o as usize * block),
            shaft_orders: settings.shaft_orders,
            sideband_orders: settings.sideband_orders,
        },
    )?;
    let indicators = Indicators::of(&r.average, &parts, &orders, &harmonics, z, baseline);
    let (trace, min, max) = speed_stats(
        p,
        settings.pulses_per_rev,
        r.revolutions * block,
        &mut warnings,
    );
    Ok(TsaReport {
        revolutions_averaged: r.revolutions * block,
        samples_per_rev: ns,
        block_revolutions: block,
        pulses: p.len(),
        pulse_times: p.to_vec(),
        average: r.average,
        overlay,
        orders,
        mesh_harmonics_sigma: (1..=3)
            .map(|h| block_standard_error(&r.blocks, h * z))
            .collect(),
        mesh_harmonics: harmonics,
        parts,
        indicators,
        speed_rpm: SpeedStats {
            mean: r.mean_speed_rev_s * 60.0 * block as f64,
            min,
            max,
        },
        speed_trace: trace,
        band_limit: applied,
        warnings,
    })
}

/// The last stage of [`analyse`]: the speed of each of the first `revs` revolutions of pulses
/// `p` (`ppr` a revolution) as (time [s], speed [rpm]), the lowest and the highest [rpm], with a
/// warning when they differ by more than 20 %.
fn speed_stats(
    p: &[f64],
    ppr: usize,
    revs: usize,
    warnings: &mut Vec<Warning>,
) -> (Vec<(f64, f64)>, f64, f64) {
    let trace: Vec<(f64, f64)> = speed_from_pulses(p, ppr).into_iter().take(revs).collect();
    let (min, max) = trace
        .iter()
        .fold((f64::INFINITY, 0.0f64), |(a, b), &(_, v)| {
            (a.min(v), b.max(v))
        });
    let spread = if min > 0.0 { max / min - 1.0 } else { 0.0 };
    if spread > 0.2 {
        warnings.push(Warning {
            kind: "speed_spread",
            message: format!(
                "shaft speed varies by {:.0} % over the averaged revolutions: orders are exact but the response itself changes with speed",
                100.0 * spread
            ),
        });
    }
    (trace, min, max)
}

/// Stage 1 of [`analyse`]: the pulses given, else those detected in the recording's tach
/// waveform (thresholds at 30 % / 70 % of its range unless set, with a note).
fn pulses_of<'a>(
    rec: &Recording,
    pulses: Option<&'a [f64]>,
    settings: &TsaSettings,
    warnings: &mut Vec<Warning>,
) -> Result<std::borrow::Cow<'a, [f64]>, TsaError> {
    match (pulses, &rec.tach) {
        (Some(p), _) => Ok(std::borrow::Cow::Borrowed(p)),
        (None, Some(tach)) => {
            let (low, high) = match settings.thresholds {
                Some(t) => t,
                None => {
                    let (lo, hi) = tach
                        .iter()
                        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| {
                            (a.min(v), b.max(v))
                        });
                    if hi.partial_cmp(&lo) != Some(std::cmp::Ordering::Greater) {
                        return Err(TsaError::NoTach(
                            "the tach channel is constant: no pulses".into(),
                        ));
                    }
                    let t = (lo + 0.3 * (hi - lo), lo + 0.7 * (hi - lo));
                    warnings.push(Warning {
                        kind: "tach_thresholds",
                        message: format!(
                            "tach thresholds {:.4} / {:.4} (30 % / 70 % of the tach range)",
                            t.0, t.1
                        ),
                    });
                    t
                }
            };
            Ok(std::borrow::Cow::Owned(pulse_times(
                tach,
                rec.sample_rate,
                low,
                high,
            )?))
        }
        (None, None) => Err(TsaError::NoTach(
            "no tach: give a tach channel or a pulse-time file".into(),
        )),
    }
}

/// Stage 2 of [`analyse`]: samples per averaged period — the default raised to the power of
/// two at or above the samples the record holds per period (resampling to fewer folds the
/// orders above N_s/2 onto lower ones: angle-domain aliasing); a given one kept, with a warning.
fn samples_per_period(
    rec: &Recording,
    p: &[f64],
    ppr: usize,
    ns: usize,
    given: bool,
    warnings: &mut Vec<Warning>,
) -> usize {
    let mut ns = ns;
    // samples the record holds per revolution: resampling to fewer folds the orders above
    // N_s/2 onto lower ones (angle-domain aliasing), so the default covers the record
    if p.len() > ppr {
        let per_rev =
            (p[p.len() - 1] - p[0]) / ((p.len() - 1) as f64 / ppr as f64) * rec.sample_rate;
        if per_rev.is_finite() && per_rev > ns as f64 {
            match given {
                false => ns = (per_rev.ceil() as usize).next_power_of_two().min(1 << 18),
                true => warnings.push(Warning {
                    kind: "angle_aliasing",
                    message: format!(
                        "{ns} samples per revolution is below the record's {per_rev:.0}: orders above {} fold onto lower orders (leave samples per revolution to its default, or low-pass the record)",
                        ns / 2
                    ),
                }),
            }
        }
    }
    ns
}

/// Stage 3 of [`analyse`]: the band limit before resampling (docs/model.md §8.2), raised where
/// it would cut a harmonic the report uses (3× the highest mesh order `z` or the other mesh's,
/// and their sidebands, at the fastest averaged period of `p`), with a warning for each
/// harmonic it cuts or that lies above the Nyquist frequency: the signal to resample and the
/// limit applied (fraction of the sample rate).
fn band_limit_stage<'a>(
    rec: &'a Recording,
    p: &[f64],
    ppr: usize,
    z: usize,
    settings: &TsaSettings,
    warnings: &mut Vec<Warning>,
) -> Result<(std::borrow::Cow<'a, [f64]>, Option<f64>), TsaError> {
    let block = settings.block_revolutions;
    // the highest order the report reads: 3× the highest mesh order and its sidebands, at the
    // fastest averaged period; the band limit must pass it (docs/model.md §8.2)
    let z_top = settings
        .other_mesh_order
        .map_or(z, |o| z.max(o as usize * block));
    let top_order = (3 * z_top + settings.sideband_orders * block) as f64;
    let fastest = p
        .windows(ppr + 1)
        .step_by(ppr.max(1))
        .map(|w| 1.0 / (w[ppr] - w[0]))
        .filter(|v| v.is_finite())
        .fold(0.0f64, f64::max); // periods per second
    match settings.band_limit {
        Some(frac) => {
            if !(frac.is_finite() && frac > 0.0 && frac <= 0.5) {
                return Err(TsaError::BadSetting {
                    field: "band limit",
                    value: frac,
                    allowed: "in (0, 0.5] of the sample rate",
                });
            }
            let mut used = frac;
            // only what lies below the Nyquist frequency can be passed (the rest is flagged)
            let top_rel = (top_order * fastest / rec.sample_rate).min(
                ((0.5 * rec.sample_rate / fastest).floor() / (rec.sample_rate / fastest)).max(0.0),
            );
            if settings.band_limit_raise && (1.0 - band_limit_gain(frac, top_rel)).abs() > 1e-3 {
                used = raised_band_limit(frac, top_rel);
            }
            for (label, order) in [(z, 1), (z, 2), (z, 3)]
                .into_iter()
                .map(|(zz, h)| (format!("{h}×"), h * zz))
                .chain(settings.other_mesh_order.into_iter().flat_map(|o| {
                    (1..=3)
                        .map(move |h| (format!("{h}× of mesh order {o}"), h * o as usize * block))
                }))
            {
                let f = order as f64 * fastest;
                if f >= 0.5 * rec.sample_rate {
                    warnings.push(Warning {
                        kind: "above_nyquist",
                        message: format!(
                            "the {label} mesh harmonic ({:.0} Hz at the fastest revolution) lies above the Nyquist frequency {:.0} Hz: its amplitude and the indicators built on it mean nothing (check the speed, the teeth and the pulses per revolution, or record faster)",
                            f,
                            0.5 * rec.sample_rate
                        ),
                    });
                    continue;
                }
                let g = band_limit_gain(used, f / rec.sample_rate);
                if (1.0 - g).abs() > 0.005 {
                    warnings.push(Warning {
                        kind: "band_limit_cuts",
                        message: format!(
                            "the band limit at {:.3} of the sample rate passes the {label} mesh harmonic ({:.0} Hz) at {:.1} % of its amplitude: that harmonic and the indicators built on it are low ({})",
                            used,
                            f,
                            100.0 * g,
                            if used >= 0.5 {
                                "it lies too close to the Nyquist frequency: record at a higher sample rate"
                            } else {
                                "raise --band-limit or leave it to its default"
                            }
                        ),
                    });
                }
            }
            Ok((
                std::borrow::Cow::Owned(band_limited(&rec.vibration, used)),
                Some(used),
            ))
        }
        None => Ok((std::borrow::Cow::Borrowed(&rec.vibration[..]), None)),
    }
}

/// [`noise_floor_vs_m`] of the recording a report was made from, at the report's own pulses and
/// samples per revolution (the automatic choice of `settings` depends on the record, so the
/// floor is measured on the same grid as the report's average).
pub fn report_noise_floor(
    rec: &Recording,
    report: &TsaReport,
    settings: &TsaSettings,
) -> Result<Vec<(usize, f64)>, TsaError> {
    let same_grid = TsaSettings {
        samples_per_rev: Some((report.samples_per_rev / report.block_revolutions.max(1)).max(4)),
        ..settings.clone()
    };
    noise_floor_vs_m(rec, &report.pulse_times, &same_grid)
}

/// Noise left in the average against M, for the teaching plot: for M = 1, 2, 4, … the averages
/// of two disjoint blocks of M revolutions differ only by their asynchronous parts, so
/// RMS(difference)/√2 estimates the noise in one M-average (σ/√M for white noise)
/// [unit of the signal].
pub fn noise_floor_vs_m(
    rec: &Recording,
    pulses: &[f64],
    settings: &TsaSettings,
) -> Result<Vec<(usize, f64)>, TsaError> {
    let block = settings.block_revolutions.clamp(1, 1000);
    let ns = settings
        .samples_per_rev
        .unwrap_or_else(|| default_samples_per_rev(settings.teeth.min(1 << 16)))
        .saturating_mul(block);
    let ppr = settings.pulses_per_rev.max(1).saturating_mul(block);
    let whole = pulses.len().saturating_sub(1) / ppr;
    let x: std::borrow::Cow<[f64]> = match settings.band_limit {
        Some(f) if f.is_finite() && f > 0.0 && f <= 0.5 => {
            std::borrow::Cow::Owned(band_limited(&rec.vibration, f))
        }
        _ => std::borrow::Cow::Borrowed(&rec.vibration),
    };
    let mut out = Vec::new();
    let mut m = 1;
    while 2 * m <= whole {
        let avg = |r| {
            average_of_revolutions(
                &x,
                rec.sample_rate,
                pulses,
                ppr,
                ns,
                r,
                settings.resampling(),
            )
        };
        let (a, b) = (avg(0..m)?, avg(m..2 * m)?);
        let diff: Vec<f64> = a.iter().zip(&b).map(|(x, y)| x - y).collect();
        out.push((
            m,
            crate::signal::indicators::rms(&diff) / std::f64::consts::SQRT_2,
        ));
        m *= 2;
    }
    Ok(out)
}

/// The noise in a report's mesh harmonics 1×–3× (docs/model.md §20) [unit of the signal]: half
/// the difference of the averages of the first and the second half of the averaged periods has
/// the same asynchronous noise as the whole average and no synchronous part; the RMS of its
/// order amplitudes over the 11 orders centred on h·z, divided by √2 (the part of a complex
/// noise in phase with the harmonic), is the standard deviation of the measured amplitude. Unlike
/// a white-noise estimate from the broadband floor, it follows the noise where it is: near the
/// mesh orders, not near the strong high harmonics whose interpolation residue dominates the
/// floor. Zero when fewer than two periods were averaged.
pub fn harmonic_noise(
    rec: &Recording,
    report: &TsaReport,
    settings: &TsaSettings,
) -> Result<[f64; 3], TsaError> {
    let block = report.block_revolutions.max(1);
    let periods = report.revolutions_averaged / block;
    let m = periods / 2;
    if m == 0 {
        return Ok([0.0; 3]);
    }
    let ns = report.samples_per_rev;
    let ppr = settings.pulses_per_rev.max(1).saturating_mul(block);
    let x: std::borrow::Cow<[f64]> = match settings.band_limit {
        Some(f) if f.is_finite() && f > 0.0 && f <= 0.5 => {
            std::borrow::Cow::Owned(band_limited(&rec.vibration, f))
        }
        _ => std::borrow::Cow::Borrowed(&rec.vibration),
    };
    let avg = |r| {
        average_of_revolutions(
            &x,
            rec.sample_rate,
            &report.pulse_times,
            ppr,
            ns,
            r,
            settings.resampling(),
        )
    };
    let (a, b) = (avg(0..m)?, avg(m..2 * m)?);
    // (A − B)/2 from 2m periods has the noise of a 2m-average; scale to the report's M
    let scale = 0.5 * (2.0 * m as f64 / periods as f64).sqrt();
    let d: Vec<f64> = a.iter().zip(&b).map(|(x, y)| scale * (x - y)).collect();
    let orders = order_spectrum(&d);
    let z = settings.teeth as usize * block;
    Ok([1, 2, 3].map(|h| {
        let q = h * z;
        let near: Vec<f64> = (q.saturating_sub(5).max(1)..=q + 5)
            .filter_map(|j| orders.get(j).copied())
            .collect();
        if near.is_empty() {
            return 0.0;
        }
        (near.iter().map(|v| v * v).sum::<f64>() / near.len() as f64).sqrt()
            / std::f64::consts::SQRT_2
    }))
}

/// Taps of the band limit's FIR: a Blackman-windowed sinc of 255 taps, cut off at 0.9·`frac`
/// of the sample rate, unit gain at DC (docs/model.md §8.2): flat to about 0.8·`frac`, more than
/// 70 dB down from `frac`.
pub fn band_limit_taps(frac: f64) -> Vec<f64> {
    let n = 255usize;
    let m = (n - 1) as f64 / 2.0;
    let fc = 0.9 * frac;
    let mut h: Vec<f64> = (0..n)
        .map(|i| {
            let t = i as f64 - m;
            let sinc = if t == 0.0 {
                2.0 * fc
            } else {
                (std::f64::consts::TAU * fc * t).sin() / (std::f64::consts::PI * t)
            };
            let a = std::f64::consts::TAU * i as f64 / (n - 1) as f64;
            sinc * (0.42 - 0.5 * a.cos() + 0.08 * (2.0 * a).cos())
        })
        .collect();
    let sum: f64 = h.iter().sum();
    h.iter_mut().for_each(|v| *v /= sum);
    h
}

/// Gain of the band limit's FIR ([`band_limit_taps`] of `frac`) at frequency `f_rel`, a
/// fraction of the sample rate: Σ h_k cos(2π f (k − m)) of the symmetric taps [-].
pub fn band_limit_gain(frac: f64, f_rel: f64) -> f64 {
    let h = band_limit_taps(frac);
    let m = (h.len() - 1) as f64 / 2.0;
    h.iter()
        .enumerate()
        .map(|(k, v)| v * (std::f64::consts::TAU * f_rel * (k as f64 - m)).cos())
        .sum()
}

/// The least band limit in [`frac`, 0.5] whose FIR passes `f_rel` (a fraction of the sample
/// rate) within 0.1 %, by bisection (the gain there rises with the limit) [-]; 0.5 when none
/// does.
pub fn raised_band_limit(frac: f64, f_rel: f64) -> f64 {
    let ok = |b: f64| (1.0 - band_limit_gain(b, f_rel)).abs() <= 1e-3;
    if ok(frac) {
        return frac;
    }
    if !ok(0.5) {
        return 0.5;
    }
    let (mut lo, mut hi) = (frac, 0.5);
    for _ in 0..40 {
        let mid = 0.5 * (lo + hi);
        if ok(mid) {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    hi
}

/// `x` low-passed by the band limit's FIR ([`band_limit_taps`]), zero-phase (the delay of the
/// symmetric filter removed), by overlap-save FFT convolution in blocks (docs/model.md §8.2).
/// The record's ends are extended by their edge values. The taps are real, so two blocks go
/// through one complex FFT, one as the real and one as the imaginary part: (a + ib) ∗ h =
/// a ∗ h + i (b ∗ h).
pub fn band_limited(x: &[f64], frac: f64) -> Vec<f64> {
    use rustfft::num_complex::Complex;
    let n = x.len();
    let h = band_limit_taps(frac);
    let l = h.len();
    if n < 4 {
        return x.to_vec();
    }
    let half = (l - 1) / 2;
    let block = 4096usize;
    let step = block - (l - 1);
    let fft = crate::signal::fft::forward(block);
    let mut hf: Vec<Complex<f64>> = (0..block)
        .map(|i| Complex::new(if i < l { h[i] } else { 0.0 }, 0.0))
        .collect();
    fft.process(&mut hf);
    let scale = 1.0 / block as f64;
    hf.iter_mut().for_each(|c| *c *= scale);
    // extended input: `half` edge values before x[0] and after x[n − 1]; output sample k is
    // the FIR centred on x[k], i.e. the full-overlap convolution ending at extended index
    // k + 2·half
    let total = n + 2 * half;
    let at = |k: isize| -> f64 {
        if k < 0 || k as usize >= total {
            return 0.0;
        }
        let j = k - half as isize;
        x[j.clamp(0, n as isize - 1) as usize]
    };
    // block q covers extended indices q·step − (l − 1) .. q·step − (l − 1) + block; its valid
    // outputs are the convolutions ending at extended index e = q·step + i, i in 0..step,
    // each centred on x[e − 2·half]. Pairs of blocks (q, q + 1) fill ext[q·step..(q + 2)·step].
    let blocks = (n + 2 * half).div_ceil(step);
    // one pair's input: extended indices from `k0`, straight from x where it lies inside
    let fill = |k0: isize, dst: &mut [Complex<f64>], imag: bool| {
        let j0 = k0 - half as isize; // x index of dst[0]
        let inside =
            j0 >= 0 && k0 >= 0 && (j0 as usize + block) <= n && (k0 as usize + block) <= total;
        if inside {
            let src = &x[j0 as usize..j0 as usize + block];
            if imag {
                dst.iter_mut().zip(src).for_each(|(d, v)| d.im = *v);
            } else {
                dst.iter_mut().zip(src).for_each(|(d, v)| d.re = *v);
            }
        } else {
            for (i, d) in dst.iter_mut().enumerate() {
                let v = at(k0 + i as isize);
                if imag {
                    d.im = v;
                } else {
                    d.re = v;
                }
            }
        }
    };
    let mut out = vec![0.0; n];
    // pair c (blocks 2c, 2c + 1) gives output samples 2c·step − 2·half .. (2c + 2)·step − 2·half
    let pairs = blocks.div_ceil(2);
    let mut slices: Vec<(usize, &mut [f64])> = Vec::with_capacity(pairs);
    let mut rest: &mut [f64] = &mut out;
    for c in 0..pairs {
        let lo = (2 * c * step).saturating_sub(2 * half);
        let hi = ((2 * c + 2) * step).saturating_sub(2 * half).min(n);
        let (here, tail) = rest.split_at_mut(hi - lo);
        slices.push((c, here));
        rest = tail;
    }
    let pair = |(c, dst): (usize, &mut [f64])| {
        let q = 2 * c;
        let two = q + 1 < blocks;
        let fft = crate::signal::fft::forward(block);
        let ifft = crate::signal::fft::inverse(block);
        let mut buf = vec![Complex::new(0.0, 0.0); block];
        let k0 = (q * step) as isize - (l - 1) as isize;
        fill(k0, &mut buf, false);
        if two {
            fill(k0 + step as isize, &mut buf, true);
        }
        fft.process(&mut buf);
        for (c, hh) in buf.iter_mut().zip(&hf) {
            *c *= hh;
        }
        ifft.process(&mut buf);
        // e = q·step + i (real part) and (q + 1)·step + i (imaginary part), output e − 2·half
        let skip = (2 * half).saturating_sub(q * step);
        let valid = &buf[l - 1..];
        let values = valid
            .iter()
            .map(|c| c.re)
            .chain(valid.iter().map(|c| c.im))
            .skip(skip);
        for (d, v) in dst.iter_mut().zip(values) {
            *d = v;
        }
    };
    #[cfg(not(target_arch = "wasm32"))]
    {
        use rayon::prelude::*;
        slices.into_par_iter().for_each(pair);
    }
    #[cfg(target_arch = "wasm32")]
    slices.into_iter().for_each(pair);
    out
}

#[cfg(test)]
mod band_limit_tests {
    use super::*;

    #[test]
    fn overlap_save_equals_direct_convolution() {
        let n = 40_000;
        let x: Vec<f64> = (0..n)
            .map(|i| ((i * 7919) % 1013) as f64 / 1013.0 - 0.5 + (i as f64 * 0.37).sin())
            .collect();
        let h = band_limit_taps(0.25);
        let half = (h.len() - 1) / 2;
        let y = band_limited(&x, 0.25);
        assert_eq!(y.len(), n);
        for k in [0usize, 1, 100, 16_000, 16_383, 16_384, 39_999] {
            let direct: f64 = h
                .iter()
                .enumerate()
                .map(|(i, hi)| {
                    let j = (k as isize + i as isize - half as isize).clamp(0, n as isize - 1);
                    hi * x[j as usize]
                })
                .sum();
            assert!(
                (y[k] - direct).abs() < 1e-9,
                "k = {k}: {} vs {direct}",
                y[k]
            );
        }
    }

    #[test]
    fn passes_below_and_stops_above_the_limit() {
        let n = 50_000;
        let tone = |f: f64| -> Vec<f64> {
            (0..n)
                .map(|i| (std::f64::consts::TAU * f * i as f64).cos())
                .collect()
        };
        let amp = |y: &[f64]| y[5_000..45_000].iter().fold(0.0f64, |m, v| m.max(v.abs()));
        let pass = amp(&band_limited(&tone(0.15), 0.25));
        let stop = amp(&band_limited(&tone(0.26), 0.25));
        assert!((pass - 1.0).abs() < 1e-3, "{pass}");
        assert!(stop < 3e-4, "{stop}");
    }
}
