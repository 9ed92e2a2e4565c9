//! Shaft angle without a tachometer, from the phase of one mesh line of a gear train
//! (docs/model.md §8.3, §8.6; phase demodulation after Bonnardot, El Badaoui, Randall,
//! Danière & Guillet 2005, MSSP 19:766–785; the ridge seed after the multi-step approach of
//! Combet & Gelman 2007, MSSP 21:2590–2606). [`tacholess_pulses`] runs these stages:
//!
//! 1. **Checks** of the settings against the record ([`check_settings`]).
//! 2. **Long spectrum** ([`lines`]): a Welch amplitude spectrum (Hann, 50 % overlap,
//!    resolution a tenth of the slowest shaft's order) and each line's local floor.
//! 3. **Speed** ([`speed`]): the rival speeds k × nominal scored by the comb of every line of
//!    the train — a nominal clearly beaten by another multiple is refused, naming the speed
//!    the record supports — then the mean speed within ±`search` of the nominal.
//! 4. **Carrier and band** ([`carrier`]): the mesh harmonic followed and its band.
//! 5. **Ridge** ([`ridge`]): the speed frame by frame, its integral a first shaft angle.
//! 6. **Refinement** ([`angle`]): `iterations` passes in the angle domain; the last pass's
//!    phase correction (its RMS, the phase residual) must stay under
//!    `max_phase_residual_rad`, else the followed line is no mesh harmonic (or it slips).
//! 7. **Pulses** of the averaged shaft at whole fractions 1/N of a revolution, with the
//!    estimate's quality; the pulses' mean speed is checked against the nominal.

mod angle;
mod carrier;
mod lines;
mod ridge;
mod speed;

pub use lines::{line_snr_db, strongest_line};
pub use speed::{DECISIVE_SCORE, HYPOTHESES, SpeedCandidate};

use super::train::GearTrain;
use super::tsa::TsaError;
use std::f64::consts::TAU;

/// Largest phase residual [rad] of a followed line that the estimate accepts (default of
/// `TachoLess::max_phase_residual_rad`): a mesh line of a steady record leaves 0.01–0.05 rad,
/// a simulated one with 2 % speed fluctuation and 20 dB noise about 0.1; a line that is no
/// mesh harmonic of the assumed speed (a wrong nominal, a wrong train) leaves radians.
pub const MAX_PHASE_RESIDUAL_RAD: f64 = 0.5;

/// Settings of the estimate.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct TachoLess {
    /// Nominal speed of shaft `speed_shaft` [rev/s].
    pub nominal_rev_s: f64,
    /// The recorded gear train.
    pub train: GearTrain,
    /// 0-based shaft whose nominal speed is given [-].
    pub speed_shaft: usize,
    /// 0-based shaft whose pulses are handed out (the averaged shaft) [-].
    pub shaft: usize,
    /// 0-based stage whose mesh line is followed; `None` for the best (see [`carrier`]).
    pub mesh: Option<usize>,
    /// Mesh harmonic followed; `None` for the best of 1–3 [-].
    pub harmonic: Option<u32>,
    /// Half-width of the demodulation band in orders of the averaged shaft; `None` for the
    /// automatic band (at most ±0.5 orders, clear of the train's other strong lines) [-].
    pub band_orders: Option<f64>,
    /// Relative range searched around the nominal speed for the mean speed (default 0.03) [-].
    pub search: f64,
    /// Largest relative deviation of the instantaneous speed from the mean (default 0.1) [-].
    pub max_variation: f64,
    /// Refinements in the angle domain [-] (default 2).
    pub iterations: usize,
    /// Pulses per revolution of the averaged shaft to hand out [-].
    pub pulses_per_rev: usize,
    /// Least line SNR [dB] for a mesh line to count as found (default 10).
    pub min_snr_db: f64,
    /// Largest phase residual accepted [rad] (default [`MAX_PHASE_RESIDUAL_RAD`]).
    #[serde(default = "default_residual")]
    pub max_phase_residual_rad: f64,
}

fn default_residual() -> f64 {
    MAX_PHASE_RESIDUAL_RAD
}

impl TachoLess {
    /// The estimate for one gear of `teeth` at `nominal_rpm` [rpm]: the best harmonic, the
    /// automatic band, one pulse a tooth.
    pub fn at_nominal(nominal_rpm: f64, teeth: u32) -> Self {
        Self::for_train(nominal_rpm, GearTrain::gear(teeth), 0, 0)
    }

    /// The estimate for `train` with shaft `speed_shaft` (0-based) at `nominal_rpm` [rpm],
    /// pulses for shaft `shaft`: one a tooth of its first synchronous mesh.
    pub fn for_train(nominal_rpm: f64, train: GearTrain, speed_shaft: usize, shaft: usize) -> Self {
        let ppr = train
            .synchronous_orders(shaft)
            .first()
            .copied()
            .unwrap_or(1)
            .max(1) as usize;
        Self {
            nominal_rev_s: nominal_rpm / 60.0,
            train,
            speed_shaft,
            shaft,
            mesh: None,
            harmonic: None,
            band_orders: None,
            search: 0.03,
            max_variation: 0.1,
            iterations: 2,
            pulses_per_rev: ppr,
            min_snr_db: 10.0,
            max_phase_residual_rad: MAX_PHASE_RESIDUAL_RAD,
        }
    }
}

/// The estimated shaft angle as pulses, with its quality.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct TachoEstimate {
    /// Pulse times [s] from the record's first sample.
    #[serde(skip)]
    pub pulses: Vec<f64>,
    /// Pulses per revolution of the averaged shaft [-].
    pub pulses_per_rev: usize,
    /// Mean speed of the averaged shaft over the pulses [rpm].
    pub mean_rpm: f64,
    /// Lowest and highest frame speed of the averaged shaft (the ridge) [rpm].
    pub min_rpm: f64,
    /// See `min_rpm` [rpm].
    pub max_rpm: f64,
    /// Mean speed of the shaft whose nominal was given [rpm].
    pub speed_shaft_rpm: f64,
    /// That shaft's name.
    pub speed_shaft: String,
    /// The nominal given for that shaft [rpm].
    pub nominal_rpm: f64,
    /// 0-based stage whose line was followed.
    pub stage: usize,
    /// Harmonic followed [-].
    pub harmonic: u32,
    /// Frequency of the followed line at the mean speed [Hz].
    pub carrier_hz: f64,
    /// Half-width of the demodulation band [Hz].
    pub band_hz: f64,
    /// The same in orders of the averaged shaft [-].
    pub band_orders: f64,
    /// Amplitude of the followed line over the local spectral floor [dB].
    pub line_snr_db: f64,
    /// RMS of the last refinement's correction of the line's phase [rad] (small when the
    /// refinements have converged; of the order of 1/SNR for a clean line).
    pub phase_residual_rad: f64,
    /// The rival speeds k × nominal with their comb scores (k in [`HYPOTHESES`]).
    pub speed_candidates: Vec<SpeedCandidate>,
}

/// The train's speeds: every shaft's ratio to the input, the nominal input speed [rev/s].
struct Kinematics {
    r: Vec<f64>,
    f1_nom: f64,
}

impl Kinematics {
    /// Mesh frequency of stage `j` at input speed `f1` [rev/s] [Hz].
    fn mesh_hz(&self, train: &GearTrain, j: usize, f1: f64) -> f64 {
        f64::from(train.stages[j].driver_teeth) * self.r[j] * f1
    }
}

/// Stage 1: the settings against the record of `n` samples at `fs` [Hz].
fn check_settings(n: usize, fs: f64, s: &TachoLess) -> Result<Kinematics, TsaError> {
    let train = &s.train;
    train.check().map_err(TsaError::NoTach)?;
    let shafts = train.shafts();
    if !(fs.is_finite() && fs > 0.0) {
        return Err(TsaError::BadSetting {
            field: "sample rate",
            value: fs,
            allowed: "> 0 Hz",
        });
    }
    if !(s.nominal_rev_s.is_finite() && s.nominal_rev_s > 0.0) {
        return Err(TsaError::BadSetting {
            field: "nominal speed",
            value: s.nominal_rev_s * 60.0,
            allowed: "> 0 rpm",
        });
    }
    if s.shaft >= shafts || s.speed_shaft >= shafts {
        return Err(TsaError::BadSetting {
            field: "shaft",
            value: s.shaft.max(s.speed_shaft) as f64 + 1.0,
            allowed: "a shaft of the train",
        });
    }
    let bad = |field, value, allowed| {
        Err(TsaError::BadSetting {
            field,
            value,
            allowed,
        })
    };
    if !(s.search.is_finite() && s.search > 0.0 && s.search <= 0.3) {
        return bad(
            "tacholess search",
            s.search,
            "in (0, 0.3] (relative to the nominal speed)",
        );
    }
    if !(s.max_variation.is_finite() && s.max_variation > 0.0 && s.max_variation <= 0.5) {
        return bad(
            "tacholess speed variation",
            s.max_variation,
            "in (0, 0.5] (relative to the mean speed)",
        );
    }
    if let Some(b) = s.band_orders
        && !(b.is_finite() && b > 0.0 && b <= 10.0)
    {
        return bad(
            "tacholess band",
            b,
            "in (0, 10] orders of the averaged shaft",
        );
    }
    if let Some(m) = s.mesh
        && m >= train.stages.len()
    {
        return bad("tacholess mesh", m as f64 + 1.0, "a stage of the train");
    }
    if s.harmonic == Some(0) {
        return bad("tacholess harmonic", 0.0, "≥ 1");
    }
    if !(s.max_phase_residual_rad.is_finite() && s.max_phase_residual_rad > 0.0) {
        return bad(
            "tacholess phase residual limit",
            s.max_phase_residual_rad,
            "> 0 rad",
        );
    }
    let r = train.ratios();
    let f1_nom = s.nominal_rev_s / r[s.speed_shaft];
    let revs = n as f64 / fs * f1_nom * r[s.shaft];
    if revs < 8.0 {
        return Err(TsaError::NoTach(format!(
            "the record spans {revs:.1} revolutions of the averaged shaft at the nominal speed; the tacholess estimate needs at least 8"
        )));
    }
    Ok(Kinematics { r, f1_nom })
}

/// Stage 2: the long spectrum of `x` at a resolution of a tenth of the slowest shaft's order
/// at input speed `f1_low` [rev/s], with its floors (ring `ring`) tabulated over the comb's
/// frequencies from `lo_hz`, every comb limited to 0.45 × the sample rate.
fn long_spectrum(x: &[f64], fs: f64, slowest_hz: f64, lo_hz: f64, ring: f64) -> speed::Spectrum {
    let welch = lines::Welch::of(
        x,
        fs,
        lines::Welch::length_for(fs, 0.1 * slowest_hz, x.len()),
    );
    let limit_hz = 0.45 * fs;
    let floors = lines::Floors::of(&welch, ring, lo_hz, limit_hz);
    speed::Spectrum {
        welch,
        floors,
        limit_hz,
    }
}

/// The floor ring of a train's lines: clear of the search and the speed variation, and of a
/// few shaft orders around the first mesh [-].
fn floor_ring(s: &TachoLess, k: &Kinematics) -> f64 {
    let mesh0 = f64::from(s.train.stages[0].driver_teeth);
    (s.search + s.max_variation)
        .max(4.0 * k.r[s.shaft] / mesh0)
        .min(0.3)
}

/// The floor ring of a train's lines for a search without a settings' nominal search range:
/// [`floor_ring`] with the default search (3 %) and speed variation (10 %) [-].
fn search_ring(train: &GearTrain) -> f64 {
    let mesh0 = f64::from(train.stages[0].driver_teeth);
    0.13f64.max(4.0 / mesh0).min(0.3)
}

/// The mesh harmonics 1–3 of every stage below the limit at the nominal speed, with floors.
fn nominal_lines(
    spec: &speed::Spectrum,
    s: &TachoLess,
    k: &Kinematics,
) -> Result<Vec<speed::NominalLine>, TsaError> {
    let ring = floor_ring(s, k);
    let mut out = Vec::new();
    for j in 0..s.train.stages.len() {
        for h in 1..=3u32 {
            let hz = f64::from(h) * k.mesh_hz(&s.train, j, k.f1_nom);
            if hz * (1.0 + s.search + s.max_variation) >= spec.limit_hz {
                continue;
            }
            let floor = spec.welch.floor(hz, ring);
            if floor > 0.0 {
                out.push(speed::NominalLine {
                    stage: j,
                    h,
                    hz,
                    floor,
                });
            }
        }
    }
    if out.is_empty() {
        return Err(TsaError::NoTach(format!(
            "no mesh harmonic of the train lies below 0.45 × the sample rate ({:.0} Hz) at the nominal speed: check the nominal speed and the teeth",
            spec.limit_hz
        )));
    }
    Ok(out)
}

/// "2×", "1.5×" or "3×" for a ratio k ≥ 1 [-].
fn times(k: f64) -> String {
    format!("{}×", (k * 100.0).round() / 100.0)
}

/// Stage 3a: the rival speeds of the nominal scored. A rival scoring [`DECISIVE_SCORE`] or more
/// (lines of its own that stand out) refuses the nominal when it beats it by that much (naming
/// the speed the record supports), or as ambiguous when it scores at least as high.
/// A shaft's name in a sentence: "shaft 1" as it is, "input" as "the input shaft".
pub(crate) fn shaft_phrase(name: &str) -> String {
    if name.starts_with("shaft") {
        name.to_string()
    } else {
        format!("the {name} shaft")
    }
}

fn judge_nominal(
    spec: &speed::Spectrum,
    s: &TachoLess,
    k: &Kinematics,
) -> Result<Vec<SpeedCandidate>, TsaError> {
    let f1_low = k.f1_nom * HYPOTHESES[0] * (1.0 - s.search);
    let comb = speed::full_comb(&s.train, spec.limit_hz / f1_low);
    let to_rpm = 60.0 * k.r[s.speed_shaft];
    let cands = speed::hypotheses(spec, &comb, k.f1_nom, s.search, to_rpm);
    let nominal = cands
        .iter()
        .find(|c| c.ratio == 1.0)
        .map_or(f64::NEG_INFINITY, |c| c.score);
    let best = cands
        .iter()
        .copied()
        .filter(|c| c.ratio != 1.0)
        .fold(cands[0], |a, b| if b.score > a.score { b } else { a });
    let nominal_rpm = s.nominal_rev_s * 60.0;
    let shaft = shaft_phrase(&s.train.shaft_name(s.speed_shaft));
    // a rival counts only with evidence of its own: lines that stand out at its speed
    if best.score < DECISIVE_SCORE {
        return Ok(cands);
    }
    if best.score - nominal >= DECISIVE_SCORE {
        let hint = if best.ratio < 1.0 {
            format!("is the nominal {} too high?", times(1.0 / best.ratio))
        } else {
            format!("is the nominal {} too low?", times(best.ratio))
        };
        return Err(TsaError::WrongSpeed {
            message: format!(
                "the record's lines fit {:.0} rpm of {shaft}, not the nominal {nominal_rpm:.0} rpm (comb score {:.1} against {:.1}): {hint} Give --nominal-rpm {:.0}, or search with --speed-range",
                best.rpm, best.score, nominal, best.rpm
            ),
            candidates_rpm: vec![best.rpm],
        });
    }
    if best.score >= nominal {
        return Err(TsaError::WrongSpeed {
            message: format!(
                "the record's lines fit {:.0} rpm of {shaft} ({} the nominal; comb score {:.1}) at least as well as the nominal {nominal_rpm:.0} rpm ({:.1}): the speed is ambiguous. Give the speed you know more exactly, or search with --speed-range",
                best.rpm,
                times(best.ratio),
                best.score,
                nominal
            ),
            candidates_rpm: vec![
                best.rpm,
                cands
                    .iter()
                    .find(|c| c.ratio == 1.0)
                    .map_or(nominal_rpm, |c| c.rpm),
            ],
        });
    }
    Ok(cands)
}

/// The candidate speeds [rpm] of shaft `speed_shaft` of `train` within `lo_rpm`–`hi_rpm` in
/// record `x` sampled at `fs` [Hz], best first (see [`speed`]): for a record whose speed is
/// not known. [`pick_speed`] chooses among them.
pub fn speed_search(
    x: &[f64],
    fs: f64,
    train: &GearTrain,
    speed_shaft: usize,
    lo_rpm: f64,
    hi_rpm: f64,
) -> Result<Vec<SpeedCandidate>, TsaError> {
    train.check().map_err(TsaError::NoTach)?;
    if !(fs.is_finite() && fs > 0.0) {
        return Err(TsaError::BadSetting {
            field: "sample rate",
            value: fs,
            allowed: "> 0 Hz",
        });
    }
    if !(lo_rpm.is_finite()
        && hi_rpm.is_finite()
        && lo_rpm > 0.0
        && hi_rpm > lo_rpm * 1.01
        && hi_rpm <= 100.0 * lo_rpm)
    {
        return Err(TsaError::NoTach(format!(
            "speed range {lo_rpm}:{hi_rpm} rpm: give LOW:HIGH with 0 < LOW < HIGH ≤ 100 × LOW"
        )));
    }
    let r = train.ratios();
    if speed_shaft >= r.len() {
        return Err(TsaError::BadSetting {
            field: "shaft",
            value: speed_shaft as f64 + 1.0,
            allowed: "a shaft of the train",
        });
    }
    let (lo, hi) = (
        lo_rpm / 60.0 / r[speed_shaft],
        hi_rpm / 60.0 / r[speed_shaft],
    );
    let slowest = r.iter().copied().fold(f64::INFINITY, f64::min) * lo;
    let limit = 0.45 * fs;
    let comb = speed::full_comb(train, limit / lo);
    let ring = search_ring(train);
    let spec = long_spectrum(x, fs, slowest, 0.9 * slowest, ring);
    if x.len() as f64 / fs * slowest < 8.0 {
        return Err(TsaError::NoTach(format!(
            "the record spans {:.1} revolutions of the slowest shaft at {lo_rpm} rpm: the speed search needs at least 8",
            x.len() as f64 / fs * slowest
        )));
    }
    Ok(speed::search_range(
        &spec,
        &comb,
        lo,
        hi,
        60.0 * r[speed_shaft],
    ))
}

/// The comb scores of record `x` sampled at `fs` [Hz] at speed `rpm` of shaft `shaft` of
/// `train` and at each multiple `ratios` of it (within ±0.5 %), the given speed first (ratio
/// 1): whether a tach's speed is the one the record's lines support ([`speed`]).
pub fn speed_scores(
    x: &[f64],
    fs: f64,
    train: &GearTrain,
    shaft: usize,
    rpm: f64,
    ratios: &[f64],
) -> Vec<SpeedCandidate> {
    let r = train.ratios();
    if train.check().is_err() || shaft >= r.len() || !(fs > 0.0 && rpm > 0.0) || x.len() < 64 {
        return Vec::new();
    }
    let f1 = rpm / 60.0 / r[shaft];
    let low = ratios.iter().copied().fold(1.0, f64::min);
    let slowest = r.iter().copied().fold(f64::INFINITY, f64::min) * f1 * low;
    let limit = 0.45 * fs;
    let comb = speed::full_comb(train, limit / (0.99 * low * f1));
    let spec = long_spectrum(x, fs, slowest, 0.9 * slowest, search_ring(train));
    std::iter::once(1.0)
        .chain(ratios.iter().copied().filter(|&k| k != 1.0))
        .map(|k| {
            let (f, score) = speed::best_in(&spec, &comb, k * f1 * 0.995, k * f1 * 1.005);
            SpeedCandidate {
                rpm: f * 60.0 * r[shaft],
                ratio: k,
                score,
            }
        })
        .collect()
}

/// The speed [rpm] of the best of `cands` (best first, as [`speed_search`] gives them),
/// refused when the second is within [`DECISIVE_SCORE`] of it (too close to call) or none
/// scores above zero (no line of the train stands out).
pub fn pick_speed(cands: &[SpeedCandidate]) -> Result<f64, TsaError> {
    let list = |c: &[SpeedCandidate]| {
        c.iter()
            .map(|c| format!("{:.1} rpm (score {:.1})", c.rpm, c.score))
            .collect::<Vec<_>>()
            .join(", ")
    };
    match cands {
        [] => Err(TsaError::NoTach(
            "the speed search found no candidate in the range".into(),
        )),
        [best, ..] if best.score <= 0.0 => Err(TsaError::NoTach(format!(
            "no speed in the range makes the train's lines stand out (best {}): check the train, the range and the sample rate",
            list(&cands[..1])
        ))),
        [best, second, ..] if best.score - second.score < DECISIVE_SCORE => {
            Err(TsaError::WrongSpeed {
                message: format!(
                    "the speed search cannot tell {} apart (scores within {DECISIVE_SCORE}): give --nominal-rpm with one of them",
                    list(&cands[..2])
                ),
                candidates_rpm: cands.iter().map(|c| c.rpm).collect(),
            })
        }
        [best, ..] => Ok(best.rpm),
    }
}

/// Pulse times of the averaged shaft of record `x` sampled at `fs` [Hz], estimated from a
/// mesh line's phase (see the module docs), with the estimate's quality.
pub fn tacholess_pulses(x: &[f64], fs: f64, s: &TachoLess) -> Result<TachoEstimate, TsaError> {
    let n = x.len();
    let k = check_settings(n, fs, s)?;
    let train = &s.train;
    let slowest = k.r.iter().copied().fold(f64::INFINITY, f64::min) * k.f1_nom;
    // the lowest line of any rival's comb: the slowest shaft's order at ⅓ the nominal
    let lo_hz = 0.9 * slowest * HYPOTHESES[0] * (1.0 - s.search);
    let spec = long_spectrum(x, fs, slowest * HYPOTHESES[0], lo_hz, floor_ring(s, &k));
    let lines = nominal_lines(&spec, s, &k)?;
    let speed_candidates = judge_nominal(&spec, s, &k)?;
    let f1 = k.f1_nom * speed::mean_speed(&spec.welch, &lines, s.search);
    let c = carrier::choose(&carrier::candidates(&spec.welch, &lines, s, f1), s)?;
    let snr_db = 20.0 * c.snr.max(1e-12).log10();
    // orders of the followed line on the input shaft [-] and its band in input orders
    let order1 = f64::from(c.h) * f64::from(train.stages[c.stage].driver_teeth) * k.r[c.stage];
    let band1 = c.band / f1;
    let mesh_order = order1 / f64::from(c.h);
    let harmonic_orders: Vec<f64> = (1..=3u32)
        .map(|h| f64::from(h) * mesh_order)
        .filter(|o| o * k.f1_nom * (1.0 + s.search + s.max_variation) < spec.limit_hz)
        .collect();
    let long_amp: Vec<f64> = harmonic_orders
        .iter()
        .map(|o| spec.welch.at(o * f1).max(1e-300))
        .collect();
    let to_rpm = 60.0 * k.r[s.speed_shaft];
    let search = ridge::RidgeSearch {
        band_hz: c.band,
        orders: &harmonic_orders,
        long_amp: &long_amp,
        f1,
        max_variation: s.max_variation,
    };
    let rd = ridge::ridge(x, fs, &search, to_rpm)?;
    let (fmin, fmax) = rd
        .speed
        .iter()
        .fold((f64::INFINITY, 0.0f64), |(a, b), &v| (a.min(v), b.max(v)));
    let mut theta = ridge::first_angle(&rd, n, fs);
    let mut residual = f64::NAN;
    for _ in 0..s.iterations {
        match angle::refine(x, &theta, order1, band1) {
            Some((t, res)) => (theta, residual) = (t, res),
            None => break,
        }
    }
    check_angle(&theta, residual, s, &c)?;
    // pulses of the averaged shaft, away from the band's wrap at both ends
    let ratio = k.r[s.shaft];
    let margin = (2.0 / band1).ceil() * TAU; // input rad
    let ppr = s.pulses_per_rev.max(1);
    let step = TAU / ppr as f64 / ratio; // input rad per pulse
    let pulses = angle::pulses(&theta, fs, step, theta[0] + margin, theta[n - 1] - margin);
    if pulses.len() < 4 * ppr + 1 {
        return Err(TsaError::NoTach(format!(
            "the tacholess estimate leaves {} revolutions of the averaged shaft after dropping {:.0} revolutions at each end (the band's edge effect): the record is too short",
            pulses.len() / ppr,
            (2.0 / band1).ceil() * ratio
        )));
    }
    let mean_avg = (pulses.len() - 1) as f64 / ppr as f64 / (pulses[pulses.len() - 1] - pulses[0]);
    let speed_shaft_rpm = mean_avg / ratio * to_rpm;
    let nominal_rpm = s.nominal_rev_s * 60.0;
    if (speed_shaft_rpm / nominal_rpm - 1.0).abs() > s.search + 0.005 {
        return Err(TsaError::NoTach(format!(
            "the estimated mean speed {speed_shaft_rpm:.1} rpm of the {} shaft differs from the nominal {nominal_rpm:.1} rpm by {:.1} % (more than the ±{:.0} % searched): the estimate is inconsistent",
            train.shaft_name(s.speed_shaft),
            100.0 * (speed_shaft_rpm / nominal_rpm - 1.0),
            100.0 * s.search
        )));
    }
    Ok(TachoEstimate {
        pulses,
        pulses_per_rev: ppr,
        mean_rpm: mean_avg * 60.0,
        min_rpm: fmin * ratio * 60.0,
        max_rpm: fmax * ratio * 60.0,
        speed_shaft_rpm,
        speed_shaft: train.shaft_name(s.speed_shaft),
        nominal_rpm,
        stage: c.stage,
        harmonic: c.h,
        carrier_hz: order1 * mean_avg / ratio,
        band_hz: c.band,
        band_orders: c.band / (f1 * ratio),
        line_snr_db: snr_db,
        phase_residual_rad: if residual.is_finite() { residual } else { 0.0 },
        speed_candidates,
    })
}

/// Stage 6's check: the refined angle increases monotonically and its last correction stays
/// under the phase-residual limit.
fn check_angle(
    theta: &[f64],
    residual: f64,
    s: &TachoLess,
    c: &carrier::Candidate,
) -> Result<(), TsaError> {
    if theta
        .windows(2)
        .any(|w| w[1].partial_cmp(&w[0]) != Some(std::cmp::Ordering::Greater))
    {
        return Err(TsaError::NoTach(
            "the estimated shaft angle does not increase monotonically: the followed mesh line is too weak or too disturbed (choose another mesh harmonic or a narrower band), or the nominal speed is wrong".into(),
        ));
    }
    if residual.is_finite() && residual > s.max_phase_residual_rad {
        return Err(TsaError::NoTach(format!(
            "the followed line (mesh {} harmonic {}) leaves a phase residual of {residual:.2} rad after refinement (at most {:.2} accepted; a mesh line of a steady record leaves a few hundredths): it is not a mesh harmonic at the assumed speed, or its phase slips — check the nominal speed and the train, or choose another harmonic",
            c.stage + 1,
            c.h,
            s.max_phase_residual_rad
        )));
    }
    Ok(())
}
