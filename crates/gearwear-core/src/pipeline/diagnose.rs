//! The way back from vibration to wear (docs/model.md §20): the wear coefficient k fitted to
//! the TSA mesh harmonics of recordings at known ages, with its interval, the present wear
//! depth and the life to a depth limit.
//!
//! For a fixed operating point Archard's wear depends on k·N only (each increment is
//! k·p·s·ΔN, and p and s depend on the current profile), so one model trend of the mesh
//! harmonics over N at the scenario's own k₀, tabulated once, gives the trend for any k by
//! rescaling the axis: A_h(N; k) = A_h(N·k/k₀; k₀). The fit minimises
//! χ²(k) = Σ_i Σ_h ((a_ih − E_ih) / σ_ih)², E_ih = √((g_h A_h(N_i k/k₀))² + σ_ih²) (the amplitude
//! a harmonic reads with noise), over a logarithmic grid of k, with σ_ih the noise of recording
//! i's average at the mesh orders and g_h the known gains of the chain between the model's
//! bearing acceleration and the data (a rig's |T·S|), or (unknown gain, for data behind an
//! unknown transfer path) the least-squares gain of each harmonic at that k. The interval is
//! where χ² stays within 2.71·S² of its minimum (90 % for one parameter), S² = χ²/dof when that
//! exceeds 1; above [`CHI2_PER_DOF_WARN`] the fit also warns (docs/model.md §20).

use super::{GearwearError, Sweep, SweepOptions, ValidScenario};

/// One recording's TSA mesh harmonics at a known age.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Observation {
    /// Pinion revolutions at the recording [-].
    pub revolutions: f64,
    /// TSA mesh harmonics 1×–3× [m/s²].
    pub harmonics: [f64; 3],
    /// Their uncertainty, e.g. the average's noise floor [m/s²] (> 0).
    pub sigma: [f64; 3],
}

/// Options of the fit.
#[derive(Debug, Clone, PartialEq)]
pub struct DiagnoseOptions {
    /// Fit a gain per harmonic (data behind an unknown transfer path).
    pub unknown_gain: bool,
    /// Known gains per harmonic between the model's bearing acceleration and the data (e.g.
    /// a rig's |T·S| at h·f_m) when the gain is not fitted (default 1) [-].
    pub gains: [f64; 3],
    /// Depth limit for the life [m] (default 20 µm, an assumption: what depth ends a
    /// gear's life is the user's criterion).
    pub limit_depth_m: f64,
    /// Search range of k as factors of the scenario's k₀ (default 1/20 to 20).
    pub range: (f64, f64),
    /// Points of the model trend (default 41).
    pub trend_points: usize,
}

impl Default for DiagnoseOptions {
    fn default() -> Self {
        Self {
            unknown_gain: false,
            gains: [1.0; 3],
            limit_depth_m: 20e-6,
            range: (0.05, 20.0),
            trend_points: 41,
        }
    }
}

/// One harmonic's residual.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Residual {
    /// Pinion revolutions of the recording [-].
    pub revolutions: f64,
    /// Harmonic h [-].
    pub harmonic: u32,
    /// Measured minus fitted model [m/s²].
    pub residual: f64,
    /// In units of the recording's σ [-].
    pub normalised: f64,
}

/// What the fit finds.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Diagnosis {
    /// Fitted wear coefficient [m²/N].
    pub wear_coefficient: f64,
    /// 90 % interval of k [m²/N] (the grid's ends when χ² does not rise that far).
    pub wear_coefficient_interval: (f64, f64),
    /// Gains per harmonic (1 unless fitted) [-].
    pub gains: [f64; 3],
    /// Largest wear depth at the last recording's age with the fitted k [m].
    pub current_max_depth_m: f64,
    /// Depth limit of the life [m].
    pub limit_depth_m: f64,
    /// Pinion revolutions until the limit with the fitted k (None beyond the trend) [-]: the
    /// age at which the deepest wear reaches it, on the recordings' age axis.
    pub life_revolutions: Option<f64>,
    /// The last recording's age [pinion revolutions].
    pub last_age_revolutions: f64,
    /// The deepest wear at the last recording is at or past the limit: `life_revolutions` is
    /// then when it was reached, not a life left.
    pub limit_reached: bool,
    /// Revolutions left after the last recording until the limit (None when it is reached or
    /// beyond the trend) [-].
    pub remaining_life_revolutions: Option<f64>,
    /// χ² at the minimum and the number of data [-].
    pub chi2: f64,
    /// Data points [-].
    pub data: usize,
    /// Residuals per recording and harmonic.
    pub residuals: Vec<Residual>,
    /// Degrees of freedom of χ²: data less the fitted parameters (k, and a gain per harmonic
    /// when fitted) [-].
    pub dof: usize,
    /// Factor the interval's χ² rise was scaled by: χ²/dof when that exceeds 1 (the σ scaled
    /// by its square root), else 1 [-].
    pub interval_scale: f64,
    /// Whether the data tell k apart.
    pub identifiable: bool,
    /// Why not, when they do not.
    pub not_identifiable_because: Option<String>,
    /// What makes the result doubtful (a poor fit: χ²/dof above [`CHI2_PER_DOF_WARN`]).
    pub warnings: Vec<crate::error::Warning>,
}

/// χ²/dof above which the fit is reported as poor and its interval widened by √(χ²/dof).
pub const CHI2_PER_DOF_WARN: f64 = 2.0;

/// Points of the logarithmic grid of k [-] (0.2 % steps over the default range's 80-fold
/// span at 4·10⁶ revolutions, well within a typical ±2 % interval).
pub const GRID_POINTS: usize = 2001;

/// The model trend: revolutions at k₀ [-], harmonics 1×–3× [m/s²], largest depth [m].
#[derive(Debug, Clone, PartialEq)]
pub struct ModelTrend {
    /// The scenario's own wear coefficient k₀ [m²/N].
    pub k0: f64,
    /// Pinion revolutions at k₀ [-].
    pub revolutions: Vec<f64>,
    /// Mesh harmonics 1×–3× of ÿ_g [m/s²].
    pub harmonics: Vec<[f64; 3]>,
    /// Largest wear depth on either gear [m].
    pub max_depth_m: Vec<f64>,
}

impl ModelTrend {
    /// The trend of `v` over 0..=`max_revolutions` at `points` ages (wear + dynamics, the
    /// states in parallel natively).
    pub fn new(
        v: &ValidScenario,
        max_revolutions: f64,
        points: usize,
    ) -> Result<Self, GearwearError> {
        let r = Self::sweep(v, max_revolutions, points)?.finish_fastest()?;
        Ok(Self::from_report(v.scenario().wear.coefficient, &r))
    }

    /// The sweep whose report makes the trend ([`ModelTrend::from_report`]): `points` equal
    /// steps from 0 to `max_revolutions` (at least 3 points). The app advances it in slices.
    pub fn sweep(
        v: &ValidScenario,
        max_revolutions: f64,
        points: usize,
    ) -> Result<Sweep, GearwearError> {
        Self::sweep_for_records(v, max_revolutions, points, None)
    }

    /// The trend of `v` for recordings sampled at `record_rate_hz` (see
    /// [`ModelTrend::sweep_for_records`]).
    pub fn new_for_records(
        v: &ValidScenario,
        max_revolutions: f64,
        points: usize,
        record_rate_hz: Option<f64>,
    ) -> Result<Self, GearwearError> {
        let r = Self::sweep_for_records(v, max_revolutions, points, record_rate_hz)?
            .finish_fastest()?;
        Ok(Self::from_report(v.scenario().wear.coefficient, &r))
    }

    /// [`ModelTrend::sweep`] with the dynamics' output at the rate the virtual rig simulates
    /// for recordings at `record_rate_hz` (at least twice that rate, as
    /// [`super::rig_sweep_options`]; `None`: the scenario's output rate), so that the trend's
    /// harmonics are those of the simulation a rig record at that rate is made of.
    pub fn sweep_for_records(
        v: &ValidScenario,
        max_revolutions: f64,
        points: usize,
        record_rate_hz: Option<f64>,
    ) -> Result<Sweep, GearwearError> {
        let n = points.max(3);
        let revs: Vec<f64> = (0..n)
            .map(|i| max_revolutions * i as f64 / (n - 1) as f64)
            .collect();
        Sweep::new(
            v,
            &SweepOptions {
                revolutions: revs,
                output_rate_hz: record_rate_hz
                    .map(|f| v.scenario().numerics.output_rate.max(2.0 * f)),
                ..SweepOptions::default()
            },
        )
    }

    /// The trend of a sweep's report at wear coefficient `k0` [m²/N].
    pub fn from_report(k0: f64, r: &super::SimulationReport) -> Self {
        Self {
            k0,
            revolutions: r.states.iter().map(|s| s.revolutions).collect(),
            harmonics: r
                .states
                .iter()
                .map(|s| {
                    [
                        s.harmonics_gear_y[0],
                        s.harmonics_gear_y[1],
                        s.harmonics_gear_y[2],
                    ]
                })
                .collect(),
            max_depth_m: r.wear.checkpoints.iter().map(|c| c.deepest_m()).collect(),
        }
    }

    /// Revolutions at k₀ the trend ends at [-].
    pub fn end_revolutions(&self) -> f64 {
        self.revolutions.last().copied().unwrap_or(0.0)
    }

    /// The trend's harmonics 1×–3× for wear coefficient `k` at `n` revolutions (None beyond
    /// the trend) [m/s²].
    pub fn harmonics_for(&self, k: f64, n: f64) -> Option<[f64; 3]> {
        self.harmonics_at(n * k / self.k0)
    }

    /// Linear interpolation of `y` at `n` revolutions at k₀ (None beyond the trend).
    fn at<T: Copy>(&self, n: f64, y: &[T], lerp: impl Fn(T, T, f64) -> T) -> Option<T> {
        let r = &self.revolutions;
        if !(n >= r[0] && n <= r[r.len() - 1]) {
            return None;
        }
        let i = r.partition_point(|&x| x <= n).clamp(1, r.len() - 1);
        let w = (n - r[i - 1]) / (r[i] - r[i - 1]);
        Some(lerp(y[i - 1], y[i], w))
    }

    /// The harmonics at `n` revolutions at k₀: a cubic (Catmull–Rom on the trend's equal
    /// steps, one-sided at its ends) through the tabulated ages (None beyond the trend). The
    /// harmonics bend over the steps of the trend (a 3·10⁵-revolution step of the default CLI
    /// trend: linear interpolation 0.8 % off at 1× between the nodes); the cubic follows.
    fn harmonics_at(&self, n: f64) -> Option<[f64; 3]> {
        let r = &self.revolutions;
        let m = r.len();
        if !(n >= r[0] && n <= r[m - 1]) {
            return None;
        }
        if m < 3 {
            return self.at(n, &self.harmonics, |a, b, w| {
                [0, 1, 2].map(|h| a[h] + w * (b[h] - a[h]))
            });
        }
        let i = r.partition_point(|&x| x <= n).clamp(1, m - 1);
        let w = (n - r[i - 1]) / (r[i] - r[i - 1]);
        let y = &self.harmonics;
        let (p1, p2) = (y[i - 1], y[i]);
        // a neighbour beyond an end: the reflected one (2p₁ − p₂, a straight continuation)
        let p0 = if i >= 2 {
            y[i - 2]
        } else {
            [0, 1, 2].map(|h| 2.0 * p1[h] - p2[h])
        };
        let p3 = if i + 1 < m {
            y[i + 1]
        } else {
            [0, 1, 2].map(|h| 2.0 * p2[h] - p1[h])
        };
        let (w2, w3) = (w * w, w * w * w);
        Some([0, 1, 2].map(|h| {
            0.5 * (2.0 * p1[h]
                + (p2[h] - p0[h]) * w
                + (2.0 * p0[h] - 5.0 * p1[h] + 4.0 * p2[h] - p3[h]) * w2
                + (3.0 * p1[h] - p0[h] - 3.0 * p2[h] + p3[h]) * w3)
        }))
    }

    fn depth_at(&self, n: f64) -> Option<f64> {
        self.at(n, &self.max_depth_m, |a, b, w| a + w * (b - a))
    }
}

/// Fits k to `obs` against `trend` (see the module docs).
pub fn fit_wear(
    trend: &ModelTrend,
    obs: &[Observation],
    o: &DiagnoseOptions,
) -> Result<Diagnosis, GearwearError> {
    if obs.is_empty() {
        return Err(GearwearError::Input(
            "diagnose: give at least one recording".into(),
        ));
    }
    for (i, w) in obs.windows(2).enumerate() {
        if w[1].revolutions <= w[0].revolutions {
            return Err(GearwearError::Input(format!(
                "diagnose: recording {} is not older than recording {} (ages must increase)",
                i + 2,
                i + 1
            )));
        }
    }
    if obs.iter().any(|b| {
        b.sigma.iter().any(|s| !(s.is_finite() && *s > 0.0))
            || b.harmonics.iter().any(|a| !a.is_finite())
    }) {
        return Err(GearwearError::Input(
            "diagnose: every harmonic needs a finite value and an uncertainty > 0".into(),
        ));
    }
    let last = obs[obs.len() - 1].revolutions;
    let k0 = trend.k0;
    let end = trend.revolutions[trend.revolutions.len() - 1];
    // a k whose last age falls beyond the trend cannot be evaluated
    let k_hi = (o.range.1 * k0).min(k0 * end / last.max(1.0));
    let k_lo = o.range.0 * k0;
    if k_hi.partial_cmp(&k_lo) != Some(std::cmp::Ordering::Greater) {
        return Err(GearwearError::Input(
            "diagnose: the model trend is too short for the recordings' ages".into(),
        ));
    }
    let steps = (GRID_POINTS - 1) as f64;
    let grid: Vec<f64> = (0..GRID_POINTS)
        .map(|i| k_lo * (k_hi / k_lo).powf(i as f64 / steps))
        .collect();
    // χ² and gains at one k
    let eval = |k: f64| -> Option<(f64, [f64; 3])> {
        let model: Vec<[f64; 3]> = obs
            .iter()
            .map(|b| trend.harmonics_at(b.revolutions * k / k0))
            .collect::<Option<_>>()?;
        let gains = fitted_gains(obs, &model, o);
        let chi2 = obs
            .iter()
            .zip(&model)
            .map(|(b, m)| {
                (0..3)
                    .map(|h| {
                        ((b.harmonics[h] - expected(gains[h] * m[h], b.sigma[h])) / b.sigma[h])
                            .powi(2)
                    })
                    .sum::<f64>()
            })
            .sum();
        Some((chi2, gains))
    };
    let curve: Vec<(f64, f64, [f64; 3])> = grid
        .iter()
        .filter_map(|&k| eval(k).map(|(c, g)| (k, c, g)))
        .collect();
    let (i_min, &(k, chi2, gains)) = curve
        .iter()
        .enumerate()
        .min_by(|a, b| a.1.1.total_cmp(&b.1.1))
        .ok_or_else(|| GearwearError::Failed("diagnose: no k could be evaluated".into()))?;
    let data = 3 * obs.len();
    let dof = data.saturating_sub(1 + if o.unknown_gain { 3 } else { 0 });
    let per_dof = if dof > 0 { chi2 / dof as f64 } else { f64::NAN };
    let mut warnings = Vec::new();
    if per_dof > CHI2_PER_DOF_WARN {
        warnings.push(crate::error::Warning {
            kind: "diagnose_poor_fit",
            message: format!(
                "diagnose: χ² {chi2:.1} for {dof} degrees of freedom (χ²/dof {per_dof:.1}): the model does not explain the recordings within their noise, so the 90 % interval of k was widened by √(χ²/dof) = {:.2}; {}",
                per_dof.sqrt(),
                if o.unknown_gain {
                    "the model's trend itself differs from the data's (another operating point, scenario or sensor position?)"
                } else {
                    "the likely cause is a transfer path or sensor other than the one assumed (the model's harmonics scaled by the wrong gains): try the unknown-gain fit (--unknown-gain) or the recordings' own transfer path (--transfer)"
                }
            ),
        });
    }
    // the σ scaled by √(χ²/dof) when χ² exceeds its degrees of freedom (the Particle Data
    // Group's scale factor), i.e. the χ² rise of the interval by χ²/dof
    let interval_scale = if per_dof > 1.0 { per_dof } else { 1.0 };
    let rise = 2.71 * interval_scale;
    let interval = interval_of(&curve, i_min, chi2 + rise);
    let (g_lo, g_hi) = (grid[0], grid[grid.len() - 1]);
    let at_edge = interval.0 <= g_lo * 1.0001 || interval.1 >= g_hi * 0.9999;
    let identifiable: Result<(), String> = if obs.len() < 2 {
        Err("one recording: its harmonics can be matched at several ages, so k is not determined (give recordings at two or more ages)".into())
    } else if at_edge {
        Err(format!(
            "the 90 % interval of k ({:.2e} to {:.2e} m²/N) reaches the end of the search range ({g_lo:.2e} to {g_hi:.2e} m²/N): the data do not pin k there (a trend flatter than the data's noise, or k outside the range the model trend covers)",
            interval.0, interval.1
        ))
    } else {
        Ok(())
    };
    let model: Vec<[f64; 3]> = obs
        .iter()
        .map(|b| {
            trend
                .harmonics_at(b.revolutions * k / k0)
                .unwrap_or([0.0; 3])
        })
        .collect();
    let residuals = obs
        .iter()
        .zip(&model)
        .flat_map(|(b, m)| {
            (0..3).map(move |h| {
                let r = b.harmonics[h] - expected(gains[h] * m[h], b.sigma[h]);
                Residual {
                    revolutions: b.revolutions,
                    harmonic: h as u32 + 1,
                    residual: r,
                    normalised: r / b.sigma[h],
                }
            })
        })
        .collect();
    // depth now and life to the limit, on the trend's k₀ axis
    let current = trend.depth_at(last * k / k0).unwrap_or(f64::NAN);
    let life = trend
        .max_depth_m
        .iter()
        .position(|&d| d >= o.limit_depth_m)
        .filter(|&i| i > 0)
        .map(|i| {
            let (d0, d1) = (trend.max_depth_m[i - 1], trend.max_depth_m[i]);
            let (n0, n1) = (trend.revolutions[i - 1], trend.revolutions[i]);
            let n = n0 + (o.limit_depth_m - d0) / (d1 - d0) * (n1 - n0);
            n * k0 / k
        });
    Ok(Diagnosis {
        wear_coefficient: k,
        wear_coefficient_interval: interval,
        gains,
        current_max_depth_m: current,
        limit_depth_m: o.limit_depth_m,
        life_revolutions: life,
        last_age_revolutions: last,
        limit_reached: current >= o.limit_depth_m,
        remaining_life_revolutions: life
            .map(|n| n - last)
            .filter(|&r| r > 0.0 && current < o.limit_depth_m),
        chi2,
        data,
        residuals,
        dof,
        interval_scale,
        identifiable: identifiable.is_ok(),
        not_identifiable_because: identifiable.err(),
        warnings,
    })
}

/// The gains of the fit at one k: the known ones, or (unknown gain) each harmonic's weighted
/// least-squares gain of the data on `model`.
fn fitted_gains(obs: &[Observation], model: &[[f64; 3]], o: &DiagnoseOptions) -> [f64; 3] {
    let mut gains = o.gains;
    if o.unknown_gain {
        for (h, g) in gains.iter_mut().enumerate() {
            let (mut num, mut den) = (0.0, 0.0);
            for (b, m) in obs.iter().zip(model) {
                let w = 1.0 / (b.sigma[h] * b.sigma[h]);
                num += w * b.harmonics[h] * m[h];
                den += w * m[h] * m[h];
            }
            *g = if den > 0.0 { num / den } else { 1.0 };
        }
    }
    gains
}

/// The amplitude a harmonic of amplitude `a` is expected to read with complex noise whose part
/// in phase with it has standard deviation `sigma`: |a + n| is biased up, to first order
/// √(a² + σ²) (the Rice mean a + σ²/(2a) for a ≫ σ) [m/s²].
fn expected(a: f64, sigma: f64) -> f64 {
    a.hypot(sigma)
}

/// The 90 % interval: where χ² stays below `level` around the minimum `i_min` of `curve`
/// (k, χ², gains), its ends interpolated (linearly in log k) between the grid points where χ²
/// crosses the level; a grid end where it does not.
fn interval_of(curve: &[(f64, f64, [f64; 3])], i_min: usize, level: f64) -> (f64, f64) {
    let cross = |a: &(f64, f64, [f64; 3]), b: &(f64, f64, [f64; 3])| {
        let w = ((level - a.1) / (b.1 - a.1)).clamp(0.0, 1.0);
        (a.0.ln() + w * (b.0.ln() - a.0.ln())).exp()
    };
    // the outermost crossings (χ² may dip again away from the minimum: the interval holds it)
    let lo = (0..=i_min)
        .find(|&i| curve[i].1 <= level)
        .map_or(curve[0].0, |i| {
            if i == 0 {
                curve[0].0
            } else {
                cross(&curve[i - 1], &curve[i])
            }
        });
    let last = curve.len() - 1;
    let hi = (i_min..=last)
        .rev()
        .find(|&i| curve[i].1 <= level)
        .map_or(curve[last].0, |i| {
            if i == last {
                curve[last].0
            } else {
                cross(&curve[i + 1], &curve[i])
            }
        });
    (lo, hi)
}

/// Real degrees of freedom of the noise estimate at one mesh harmonic: the 11 complex order
/// amplitudes around h·z of [`harmonic_noise`](crate::signal::report::harmonic_noise) [-].
pub const NOISE_DOF: f64 = 22.0;

/// The uncertainty of a report's TSA mesh harmonics 1×–3× [m/s²]: the noise at each mesh
/// order ([`harmonic_noise`](crate::signal::report::harmonic_noise), from the two half-averages),
/// and at least 2 % of the amplitude for what the model does not reproduce. The noise's
/// variance is estimated from [`NOISE_DOF`] degrees of freedom, so its inverse (the weight of
/// the fit) is too large by ν/(ν − 2) on average (an inverse χ²): the variance is scaled by
/// that factor (1.1), which makes the weights unbiased.
pub fn harmonic_sigma(
    rec: &crate::io::recording::Recording,
    report: &crate::signal::report::TsaReport,
    settings: &crate::signal::report::TsaSettings,
) -> Result<[f64; 3], GearwearError> {
    let noise = crate::signal::report::harmonic_noise(rec, report, settings)
        .map_err(|e| GearwearError::Input(e.to_string()))?;
    let a = &report.mesh_harmonics;
    let unbiased = (NOISE_DOF / (NOISE_DOF - 2.0)).sqrt();
    Ok([0, 1, 2].map(|h| {
        (unbiased * noise[h])
            .max(0.02 * a.get(h).copied().unwrap_or(0.0))
            .max(1e-12)
    }))
}

/// Pinion revolutions the model trend must span for recordings up to `last` revolutions: four
/// times the last age (so that k up to 4 k₀ can be evaluated), at least 10⁵ [-].
pub fn trend_span(last: f64) -> f64 {
    (4.0 * last).max(1e5)
}

/// Fewest revolutions a recording's average must hold [-].
pub const MIN_REVOLUTIONS: usize = 4;

/// One recording's observation for the fit (its TSA report, the noise at its mesh harmonics
/// and its age), or why it cannot be used: fewer than [`MIN_REVOLUTIONS`] revolutions
/// averaged, or no noise estimate. `name` names it in the message.
pub fn observe(
    name: &str,
    revolutions: f64,
    rec: &crate::io::recording::Recording,
    rep: &crate::signal::report::TsaReport,
    set: &crate::signal::report::TsaSettings,
) -> Result<Observation, GearwearError> {
    if rep.revolutions_averaged < MIN_REVOLUTIONS {
        return Err(GearwearError::Input(format!(
            "{name}: only {} revolutions: a recording needs at least {MIN_REVOLUTIONS}",
            rep.revolutions_averaged
        )));
    }
    if !(revolutions.is_finite() && revolutions >= 0.0) {
        return Err(GearwearError::Input(format!(
            "{name}: age {revolutions} revolutions: must be a number ≥ 0"
        )));
    }
    let sigma = harmonic_sigma(rec, rep, set).map_err(|e| match e {
        GearwearError::Input(m) => GearwearError::Input(format!("{name}: {m}")),
        e => e,
    })?;
    Ok(Observation {
        revolutions,
        harmonics: [
            rep.mesh_harmonics[0],
            rep.mesh_harmonics[1],
            rep.mesh_harmonics[2],
        ],
        sigma,
    })
}

/// Checks that a set of recordings (name, age [rev], mean shaft speed [rpm], in the order
/// given) fits together: the mean speeds within 5 % of the first's, the ages increasing.
/// The error names the offending recording by its index.
pub fn check_recordings(items: &[(&str, f64, f64)]) -> Result<(), (usize, String)> {
    let Some(&(f0, _, n0)) = items.first() else {
        return Ok(());
    };
    if let Some(i) = items
        .iter()
        .position(|(_, _, n)| (n / n0 - 1.0).abs() > 0.05)
    {
        let (f, _, n) = items[i];
        return Err((
            i,
            format!(
                "{f}: mean speed {n:.1} rpm differs by more than 5 % from {f0} ({n0:.1} rpm): the recordings must come from one operating speed"
            ),
        ));
    }
    if let Some(i) = items.windows(2).position(|w| w[1].1 <= w[0].1) {
        return Err((
            i + 1,
            format!(
                "{}: not older than the recording before it (ages must increase)",
                items[i + 1].0
            ),
        ));
    }
    Ok(())
}

/// An age as a person gives it: pinion revolutions (`1e6`, `2500000`), or operating hours at
/// `speed_rpm` with an `h` suffix (`120h`) [-].
pub fn parse_age(text: &str, speed_rpm: f64) -> Option<f64> {
    let t = text.trim();
    match t.strip_suffix('h') {
        Some(h) => h.trim().parse::<f64>().ok().map(|h| h * 60.0 * speed_rpm),
        None => t.parse::<f64>().ok(),
    }
    .filter(|n| n.is_finite() && *n >= 0.0)
}
