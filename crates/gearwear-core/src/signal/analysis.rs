//! One analysis of a recorded vibration, the same for the CLI's `tsa` and `diagnose` and the
//! app's TSA and Diagnosis views (docs/model.md §8.4): the recording's gear train and the shaft
//! to average, the shaft angle from a tach channel, a pulse file or the tacholess estimate,
//! the checks that the angle agrees with the kinematics, then the TSA chain
//! ([`super::report::analyse`]), and every shaft's speed and every mesh's frequency and order.
//!
//! Time convention: pulse times given with a record are on the record's own clock — the
//! values of its time column, or seconds from its first sample when it has none
//! ([`super::Recording::start_time`]).

use super::Recording;
use super::indicators::{Na4Baseline, rms};
use super::report::{TsaReport, TsaSettings, analyse};
use super::tacholess::{
    DECISIVE_SCORE, TachoEstimate, TachoLess, pick_speed, speed_search, tacholess_pulses,
};
use super::train::GearTrain;
use super::tsa::TsaError;

/// Where the shaft angle comes from.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum AngleSource<'a> {
    /// The recording's tach waveform, `per_rev` pulses a revolution of the averaged shaft.
    Tach {
        /// Pulses per revolution [-].
        per_rev: usize,
    },
    /// Pulse times [s] on the record's clock, `per_rev` a revolution of the averaged shaft.
    Pulses {
        /// Pulse times [s].
        times: &'a [f64],
        /// Pulses per revolution [-].
        per_rev: usize,
    },
    /// No tach: the phase of a mesh line at the nominal speed (docs/model.md §8.3).
    TachoLess,
}

impl<'a> AngleSource<'a> {
    /// The shaft angle's source for a recording: pulse times when given, else its tach
    /// waveform, else (with a nominal speed to search around) the tacholess estimate; `None`
    /// when there is none of the three. `per_rev` pulses a revolution of the averaged shaft.
    pub fn choose(
        pulses: Option<&'a [f64]>,
        has_tach: bool,
        has_nominal_speed: bool,
        per_rev: usize,
    ) -> Option<Self> {
        match (pulses, has_tach, has_nominal_speed) {
            (Some(times), _, _) => Some(AngleSource::Pulses { times, per_rev }),
            (None, true, _) => Some(AngleSource::Tach { per_rev }),
            (None, false, true) => Some(AngleSource::TachoLess),
            (None, false, false) => None,
        }
    }
}

/// Overrides of the tacholess estimate (each `None` for automatic).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct TachoOptions {
    /// 0-based stage whose line is followed.
    pub mesh: Option<usize>,
    /// Harmonic followed [-].
    pub harmonic: Option<u32>,
    /// Half-width of the band in orders of the averaged shaft [-].
    pub band_orders: Option<f64>,
    /// Relative range searched around the nominal speed (default 0.03) [-].
    pub search: f64,
}

impl Default for TachoOptions {
    fn default() -> Self {
        Self {
            mesh: None,
            harmonic: None,
            band_orders: None,
            search: 0.03,
        }
    }
}

/// What a recording is and how to average it.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct AnalysisSettings {
    /// The recorded gear train.
    pub train: GearTrain,
    /// 0-based shaft averaged [-].
    pub shaft: usize,
    /// 0-based shaft whose nominal speed is given [-].
    pub speed_shaft: usize,
    /// Nominal speed of `speed_shaft` [rpm]: needed without a tach (or `speed_range_rpm`),
    /// checked against the measured speed with one.
    pub nominal_rpm: Option<f64>,
    /// Without a tach or a nominal: the range of `speed_shaft`'s speed searched for the
    /// record's speed (low, high) [rpm] ([`speed_search`], [`pick_speed`]).
    #[serde(default)]
    pub speed_range_rpm: Option<(f64, f64)>,
    /// Tacholess overrides.
    pub tacho: TachoOptions,
    /// The TSA chain's settings; `teeth`, `pulses_per_rev` and `other_mesh_order` are set from
    /// the train and the angle source.
    pub tsa: TsaSettings,
}

impl AnalysisSettings {
    /// One gear of `teeth` on the averaged shaft, the TSA defaults.
    pub fn gear(teeth: u32) -> Self {
        Self {
            train: GearTrain::gear(teeth),
            shaft: 0,
            speed_shaft: 0,
            nominal_rpm: None,
            speed_range_rpm: None,
            tacho: TachoOptions::default(),
            tsa: TsaSettings {
                teeth,
                ..TsaSettings::default()
            },
        }
    }
}

/// A shaft of the train.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct ShaftLine {
    /// Name (input, intermediate, output, shaft N).
    pub name: String,
    /// Mean speed [rpm].
    pub speed_rpm: f64,
    /// Speed over the input shaft's [-].
    pub ratio: f64,
    /// Its order seen from the averaged shaft [-].
    pub order: f64,
    /// True for the averaged shaft.
    pub averaged: bool,
}

/// A mesh of the train.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct MeshLine {
    /// 1-based stage number.
    pub stage: usize,
    /// Driver teeth [-].
    pub driver_teeth: u32,
    /// Driven teeth [-] (`None`: not described).
    pub driven_teeth: Option<u32>,
    /// Mesh frequency at the mean speed [Hz].
    pub frequency_hz: f64,
    /// Mesh order on the averaged shaft [-].
    pub order: f64,
    /// Whether the average keeps it (the averaged shaft carries one of its gears).
    pub synchronous: bool,
    /// Its harmonics 1×–3× in the average [unit of the signal]; `None` when not synchronous.
    pub harmonics: Option<[f64; 3]>,
}

impl MeshLine {
    /// The stage's teeth as written in a train: `DRIVER:DRIVEN` (or `DRIVER`).
    pub fn teeth(&self) -> String {
        super::train::TrainStage {
            driver_teeth: self.driver_teeth,
            driven_teeth: self.driven_teeth,
        }
        .to_string()
    }
}

/// Everything an analysis found.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct RecordingAnalysis {
    /// The TSA report of the averaged shaft.
    pub tsa: TsaReport,
    /// The TSA settings used (teeth, pulses per revolution and other mesh from the train).
    pub settings: TsaSettings,
    /// Every shaft with its speed.
    pub shafts: Vec<ShaftLine>,
    /// Every mesh with its frequency, order and (when synchronous) harmonics.
    pub meshes: Vec<MeshLine>,
    /// The tacholess estimate and its quality, when there was no tach.
    pub tacho: Option<TachoEstimate>,
    /// RMS of the difference signal [unit of the signal].
    pub difference_rms: f64,
}

/// Analyses `rec` as `s` says, the shaft angle from `source` (see the module docs); `baseline`
/// carries NA4's running baseline across a series of records. The stages: the settings
/// ([`check_settings`]), the angle ([`angle`]), its agreement with the kinematics
/// ([`check_speed`]), the TSA chain ([`analyse`]), the pulses against the record
/// ([`pulses_contradict`]), every shaft and mesh ([`shafts_and_meshes`]).
pub fn analyse_recording(
    rec: &Recording,
    source: AngleSource<'_>,
    s: &AnalysisSettings,
    baseline: Option<&mut Na4Baseline>,
) -> Result<RecordingAnalysis, TsaError> {
    rec.check()?;
    check_settings(s)?;
    let orders = s.train.synchronous_orders(s.shaft);
    let mut settings = TsaSettings {
        teeth: orders[0],
        other_mesh_order: orders.get(1).copied(),
        ..s.tsa.clone()
    };
    let (pulses, tacho) = angle(rec, source, s, &mut settings)?;
    if let Some(p) = &pulses {
        let ppr = settings.pulses_per_rev.max(1);
        let mut spans: Vec<f64> = p.windows(ppr + 1).map(|w| w[ppr] - w[0]).collect();
        if !spans.is_empty() {
            let m = spans.len() / 2;
            spans.select_nth_unstable_by(m, f64::total_cmp);
            if spans[m] > 0.0 {
                check_speed(rec, s, &settings, tacho.is_some(), 60.0 / spans[m])?;
            }
        }
    }
    let mut tsa = analyse(rec, pulses.as_deref(), &settings, baseline)?;
    if pulses.is_none() {
        check_speed(rec, s, &settings, false, tsa.speed_rpm.mean)?;
    }
    if tacho.is_none()
        && let Some(w) = pulses_contradict(
            rec,
            &s.train,
            s.shaft,
            tsa.speed_rpm.mean,
            settings.pulses_per_rev,
        )
    {
        tsa.warnings.push(w);
    }
    let (shafts, meshes) = shafts_and_meshes(&s.train, s.shaft, &tsa, settings.block_revolutions);
    let difference_rms = rms(&tsa.parts.difference);
    Ok(RecordingAnalysis {
        tsa,
        settings,
        shafts,
        meshes,
        tacho,
        difference_rms,
    })
}

/// The settings' train, shafts and nominal speed.
fn check_settings(s: &AnalysisSettings) -> Result<(), TsaError> {
    let train = &s.train;
    train.check().map_err(TsaError::NoTach)?;
    let n_shafts = train.shafts();
    for (what, i) in [("averaged shaft", s.shaft), ("speed shaft", s.speed_shaft)] {
        if i >= n_shafts {
            return Err(TsaError::NoTach(format!(
                "{what} {}: the train {train} has {n_shafts} shaft{}",
                i + 1,
                if n_shafts == 1 { "" } else { "s" }
            )));
        }
    }
    if let Some(n) = s.nominal_rpm
        && !(n.is_finite() && n > 0.0)
    {
        return Err(TsaError::BadSetting {
            field: "nominal speed",
            value: n,
            allowed: "> 0 rpm",
        });
    }
    Ok(())
}

/// The shaft angle of `rec` from `source`: the pulse times from the record's first sample
/// (`None`: the TSA takes them from the tach waveform) and the tacholess estimate when there
/// was one; sets the pulses per revolution of `settings`.
fn angle(
    rec: &Recording,
    source: AngleSource<'_>,
    s: &AnalysisSettings,
    settings: &mut TsaSettings,
) -> Result<(Option<Vec<f64>>, Option<TachoEstimate>), TsaError> {
    match source {
        AngleSource::Tach { per_rev } => {
            if rec.tach.is_none() {
                return Err(TsaError::NoTach(
                    "the recording has no tach channel: give pulse times, or a nominal speed for the tacholess estimate".into(),
                ));
            }
            settings.pulses_per_rev = per_rev;
            Ok((None, None))
        }
        AngleSource::Pulses { times, per_rev } => {
            let t_end = rec.start_time + (rec.vibration.len().max(1) - 1) as f64 / rec.sample_rate;
            let inside = times
                .iter()
                .filter(|&&t| t >= rec.start_time && t <= t_end)
                .count();
            if inside < 2 && !times.is_empty() {
                return Err(TsaError::NoTach(format!(
                    "{} of {} pulse times fall inside the record ({:.6} to {:.6} s on its clock; pulses {:.6} to {:.6} s): pulse times are on the record's clock — its time column, or seconds from the first sample without one",
                    inside,
                    times.len(),
                    rec.start_time,
                    t_end,
                    times[0],
                    times[times.len() - 1]
                )));
            }
            settings.pulses_per_rev = per_rev;
            Ok((
                Some(times.iter().map(|t| t - rec.start_time).collect()),
                None,
            ))
        }
        AngleSource::TachoLess => {
            let e = tacholess(rec, s)?;
            settings.pulses_per_rev = e.pulses_per_rev;
            Ok((Some(e.pulses.clone()), Some(e)))
        }
    }
}

/// The tacholess estimate of `rec` at the settings' nominal speed, or at the speed found in
/// their range ([`speed_search`], [`pick_speed`]; its candidates then in the estimate).
fn tacholess(rec: &Recording, s: &AnalysisSettings) -> Result<TachoEstimate, TsaError> {
    let (nominal, searched) = match (s.nominal_rpm, s.speed_range_rpm) {
        (Some(n), _) => (n, None),
        (None, Some((lo, hi))) => {
            let c = search(rec, s, (lo, hi))?;
            match pick_speed(&c) {
                Ok(p) => (p, Some(c)),
                Err(e) => return Err(search_undecided(rec, s, (lo, hi), &c, e)),
            }
        }
        (None, None) => {
            return Err(TsaError::NoTach(
                "no tach: give the nominal speed of a shaft (or a speed range to search) for the tacholess estimate".into(),
            ));
        }
    };
    let mut e = match estimate_at(rec, s, nominal) {
        Ok(e) => e,
        Err(err) => match &searched {
            None => return Err(suggestion_that_holds(rec, s, nominal, err)),
            Some(_) => searched_refused(rec, s, nominal, err)?,
        },
    };
    if let Some(c) = searched {
        e.speed_candidates = c;
    }
    Ok(e)
}

/// The speed search of `rec` over `lo`–`hi` [rpm] of the settings' speed shaft.
fn search(
    rec: &Recording,
    s: &AnalysisSettings,
    (lo, hi): (f64, f64),
) -> Result<Vec<super::tacholess::SpeedCandidate>, TsaError> {
    speed_search(
        &rec.vibration,
        rec.sample_rate,
        &s.train,
        s.speed_shaft,
        lo,
        hi,
    )
}

/// The tacholess estimate of `rec` with the speed shaft at `rpm` [rpm]: the test a speed the
/// user gives goes through, and so the one every suggested speed is checked with first.
fn estimate_at(rec: &Recording, s: &AnalysisSettings, rpm: f64) -> Result<TachoEstimate, TsaError> {
    let mut t = TachoLess::for_train(rpm, s.train.clone(), s.speed_shaft, s.shaft);
    t.mesh = s.tacho.mesh;
    t.harmonic = s.tacho.harmonic;
    t.band_orders = s.tacho.band_orders;
    t.search = s.tacho.search;
    tacholess_pulses(&rec.vibration, rec.sample_rate, &t)
}

/// Whether the estimate accepts `rpm` [rpm] as the speed shaft's speed.
fn holds(rec: &Recording, s: &AnalysisSettings, rpm: f64) -> bool {
    estimate_at(rec, s, rpm).is_ok()
}

/// The range the tool searches itself when a suggestion would fail: ¼ to 4 × the nominal.
fn own_search_range(nominal: f64) -> (f64, f64) {
    (nominal / 4.0, nominal * 4.0)
}

/// The speed a search of [`own_search_range`] finds and the estimate accepts, if one does.
fn searched_speed_that_holds(rec: &Recording, s: &AnalysisSettings, nominal: f64) -> Option<f64> {
    let (lo, hi) = own_search_range(nominal);
    let c = search(rec, s, (lo, hi)).ok()?;
    let p = pick_speed(&c).ok()?;
    holds(rec, s, p.round()).then_some(p)
}

/// What to tell a user whose nominal speed was refused with `err`: the refusal as it is when
/// every speed it names passes the same test; only those that pass when some do; else the
/// speed the tool's own search finds and the test accepts; else that no speed of the given
/// teeth and train explains the record, and what to check — never a speed the tool would
/// refuse in turn. A failure that is not about the speed (a setting) is returned as it is.
fn suggestion_that_holds(
    rec: &Recording,
    s: &AnalysisSettings,
    nominal: f64,
    err: TsaError,
) -> TsaError {
    let named = match &err {
        TsaError::WrongSpeed { candidates_rpm, .. } => candidates_rpm.clone(),
        TsaError::NoTach(_) => Vec::new(),
        _ => return err,
    };
    // the speeds as the message prints them, as the user will give them
    let passing: Vec<f64> = named
        .iter()
        .copied()
        .filter(|&c| holds(rec, s, c.round()))
        .collect();
    if !named.is_empty() && passing.len() == named.len() {
        return err;
    }
    let list = |v: &[f64]| {
        v.iter()
            .map(|c| format!("{c:.0} rpm"))
            .collect::<Vec<_>>()
            .join(", ")
    };
    if !passing.is_empty() {
        return TsaError::WrongSpeed {
            message: format!(
                "{err}; of the speeds named only {} passes the estimate's checks: give --nominal-rpm {:.0}",
                list(&passing),
                passing[0]
            ),
            candidates_rpm: passing,
        };
    }
    let shaft = super::tacholess::shaft_phrase(&s.train.shaft_name(s.speed_shaft));
    let (lo, hi) = own_search_range(nominal);
    let refused = if named.is_empty() {
        String::new()
    } else {
        format!(", nor {} (refused in turn by the same test)", list(&named))
    };
    match searched_speed_that_holds(rec, s, nominal) {
        Some(p) if (p / nominal - 1.0).abs() > s.tacho.search => TsaError::WrongSpeed {
            message: format!(
                "the record's lines do not confirm the nominal {nominal:.0} rpm of {shaft}{refused} ({err}); a search from {lo:.0} to {hi:.0} rpm finds {p:.1} rpm, which the estimate accepts. Give --nominal-rpm {p:.0}"
            ),
            candidates_rpm: vec![p],
        },
        _ if named.is_empty() => TsaError::NoTach(format!(
            "{err} (a search from {lo:.0} to {hi:.0} rpm found no speed the estimate accepts either: check the tooth count (--teeth), the gear train (--train) and the channel)"
        )),
        _ => TsaError::NoTach(format!(
            "no speed of {shaft} explains the record's lines with these teeth: not the nominal {nominal:.0} rpm{refused}, and no speed a search from {lo:.0} to {hi:.0} rpm finds. Check the tooth count (--teeth), the gear train (--train) and the channel"
        )),
    }
}

/// A range search that cannot choose between its best speeds (`err`): the refusal as it is
/// when the estimate accepts each speed it names; only those it accepts when some; else that
/// no speed in the range explains the record with these teeth, and what to check.
fn search_undecided(
    rec: &Recording,
    s: &AnalysisSettings,
    (lo, hi): (f64, f64),
    cands: &[super::tacholess::SpeedCandidate],
    err: TsaError,
) -> TsaError {
    if !matches!(err, TsaError::WrongSpeed { .. }) {
        return err;
    }
    // the two the message names
    let named: Vec<f64> = cands.iter().take(2).map(|c| c.rpm).collect();
    let passing: Vec<f64> = named
        .iter()
        .copied()
        .filter(|&c| holds(rec, s, c.round()))
        .collect();
    if passing.len() == named.len() {
        return err;
    }
    let list = |v: &[f64]| {
        v.iter()
            .map(|c| format!("{c:.1} rpm"))
            .collect::<Vec<_>>()
            .join(" and ")
    };
    match passing.first() {
        Some(&p) => TsaError::WrongSpeed {
            message: format!(
                "the speed search from {lo:.0} to {hi:.0} rpm cannot tell {} apart by their lines, and the estimate accepts only {p:.1} rpm: give --nominal-rpm {p:.0}",
                list(&named)
            ),
            candidates_rpm: vec![p],
        },
        None => TsaError::NoTach(format!(
            "no speed from {lo:.0} to {hi:.0} rpm explains the record's lines with these teeth: the search's best, {}, are refused by the estimate. Check the tooth count (--teeth), the gear train (--train) and the channel",
            list(&named)
        )),
    }
}

/// A speed the search found (`found` [rpm]) that the estimate refused with `err`: the speed
/// the refusal names instead when the test accepts it (the search had picked a multiple of
/// it), else a message that names the search, not a nominal the user never gave.
fn searched_refused(
    rec: &Recording,
    s: &AnalysisSettings,
    found: f64,
    err: TsaError,
) -> Result<TachoEstimate, TsaError> {
    if let TsaError::WrongSpeed { candidates_rpm, .. } = &err
        && let [c] = candidates_rpm.as_slice()
        && let Ok(e) = estimate_at(rec, s, *c)
    {
        return Ok(e);
    }
    let shaft = super::tacholess::shaft_phrase(&s.train.shaft_name(s.speed_shaft));
    let (lo, hi) = s.speed_range_rpm.unwrap_or((found, found));
    Err(TsaError::NoTach(format!(
        "the speed search from {lo:.0} to {hi:.0} rpm found {found:.1} rpm of {shaft}, which the record's lines do not confirm ({err}). Check the tooth count (--teeth), the gear train (--train) and the channel",
        err = match &err {
            TsaError::WrongSpeed { .. } => "a multiple of it fits as well or better".to_string(),
            e => e.to_string(),
        }
    )))
}

/// The pulses' speed of the averaged shaft `avg_rpm` [rpm] against the kinematics: its mesh
/// below the Nyquist frequency, and (for pulses not from the tacholess estimate) the speed
/// shaft within 10 % of a nominal given.
fn check_speed(
    rec: &Recording,
    s: &AnalysisSettings,
    settings: &TsaSettings,
    tacholess: bool,
    avg_rpm: f64,
) -> Result<(), TsaError> {
    let z = settings.teeth;
    let r = s.train.ratios();
    let mesh_hz = f64::from(z) * avg_rpm / 60.0;
    if mesh_hz >= 0.5 * rec.sample_rate {
        return Err(TsaError::NoTach(format!(
            "the pulses give the averaged shaft {avg_rpm:.1} rpm with {} pulses a revolution, which puts its mesh (order {z}) at {mesh_hz:.0} Hz, above the Nyquist frequency {:.0} Hz: check the pulses per revolution",
            settings.pulses_per_rev,
            0.5 * rec.sample_rate
        )));
    }
    if let Some(nominal) = s.nominal_rpm
        && !tacholess
    {
        let given = avg_rpm / r[s.shaft] * r[s.speed_shaft];
        if (given / nominal - 1.0).abs() > 0.1 {
            return Err(TsaError::NoTach(format!(
                "the pulses give the {} shaft {given:.1} rpm ({} pulses a revolution) but its nominal speed is {nominal:.1} rpm: check the pulses per revolution (a ratio of {:.2}) or the nominal speed",
                s.train.shaft_name(s.speed_shaft),
                settings.pulses_per_rev,
                given / nominal
            )));
        }
    }
    Ok(())
}

/// Every shaft of `train` with its speed and every mesh with its frequency, order and (when
/// synchronous with averaged shaft `shaft`) harmonics 1×–3× in the report `tsa` of blocks of
/// `block` revolutions.
fn shafts_and_meshes(
    train: &GearTrain,
    shaft: usize,
    tsa: &TsaReport,
    block: usize,
) -> (Vec<ShaftLine>, Vec<MeshLine>) {
    let r = train.ratios();
    let f1 = tsa.speed_rpm.mean / 60.0 / r[shaft];
    let shafts = (0..train.shafts())
        .map(|i| ShaftLine {
            name: train.shaft_name(i),
            speed_rpm: f1 * r[i] * 60.0,
            ratio: r[i],
            order: r[i] / r[shaft],
            averaged: i == shaft,
        })
        .collect();
    let block = block.max(1);
    let meshes = train
        .meshes_on(shaft)
        .into_iter()
        .map(|m| {
            let st = train.stages[m.stage];
            let harmonics = m.synchronous.then(|| {
                let o = m.order.round() as usize * block;
                [1, 2, 3].map(|h| tsa.orders.get(h * o).copied().unwrap_or(0.0))
            });
            MeshLine {
                stage: m.stage + 1,
                driver_teeth: st.driver_teeth,
                driven_teeth: st.driven_teeth,
                frequency_hz: f64::from(st.driver_teeth) * r[m.stage] * f1,
                order: m.order,
                synchronous: m.synchronous,
                harmonics,
            }
        })
        .collect();
    (shafts, meshes)
}

/// The warning that the pulses contradict the record (docs/model.md §8.6): the comb of the
/// train's lines ([`super::tacholess::speed_scores`]) at a multiple k of the pulses' speed —
/// k in [`super::tacholess::HYPOTHESES`], or 1/z or z for a pulse a tooth read as one a
/// revolution and the reverse — scores [`DECISIVE_SCORE`] or more and beats the comb at the
/// pulses' speed by as much. `None` otherwise: a mesh line weaker than the noise, a tone of
/// no shaft, is no contradiction.
fn pulses_contradict(
    rec: &Recording,
    train: &GearTrain,
    shaft: usize,
    avg_rpm: f64,
    ppr: usize,
) -> Option<crate::error::Warning> {
    let z = train
        .synchronous_orders(shaft)
        .first()
        .copied()
        .unwrap_or(1)
        .max(1);
    let mut ratios = super::tacholess::HYPOTHESES.to_vec();
    if z > 1 {
        ratios.extend([1.0 / f64::from(z), f64::from(z)]);
    }
    let c = super::tacholess::speed_scores(
        &rec.vibration,
        rec.sample_rate,
        train,
        shaft,
        avg_rpm,
        &ratios,
    );
    let here = c.first()?.score;
    let best = c[1..]
        .iter()
        .copied()
        .fold(c[0], |a, b| if b.score > a.score { b } else { a });
    (best.ratio != 1.0 && best.score >= DECISIVE_SCORE && best.score - here >= DECISIVE_SCORE).then(|| crate::error::Warning {
        kind: "pulses_contradict",
        message: format!(
            "the pulses put the {} shaft at {avg_rpm:.1} rpm ({ppr} a revolution), but the record's lines fit {:.1} rpm ({:.3}× that; comb score {:.1} against {:.1}): check the pulses per revolution and the teeth",
            train.shaft_name(shaft),
            best.rpm,
            best.ratio,
            best.score,
            here
        ),
    })
}
