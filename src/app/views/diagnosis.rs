//! The diagnosis view (docs/model.md §20): the wear coefficient fitted to the TSA mesh
//! harmonics of several recordings of known ages — recordings dropped on the window or opened
//! (read in the page on the web: nothing is uploaded), or virtual-rig recordings of the pair
//! worn with a coefficient the fit is not told — with the measured 1×–3× against the model's
//! trend for the fitted k and its 90 % band, the present wear on the tooth drawing, the life
//! to a depth limit and the residuals. A background task does the TSA of every recording, the
//! model trend and the fit; a recording that cannot be used is marked and the others kept.

use super::ShowLegend as _;
use egui::{Color32, RichText, Ui};
use egui_plot::{Corner, Line, LineStyle, PlotPoints, Points};
use serde::{Deserialize, Serialize};

use super::super::jobs::{Keyed, KeyedPoll, Step};
use super::Results;
use super::tsa::{LoadedFile, TsaOptions, analyse_recording, rig_settings, tsa_settings};
use gearwear_core::Scenario;
use gearwear_core::pipeline::diagnose::{
    DiagnoseOptions, Diagnosis, ModelTrend, Observation, check_recordings, fit_wear, observe,
    parse_age, trend_span,
};
use gearwear_core::pipeline::{SimulationReport, Sweep, SweepOptions, SweepStatus, ValidScenario};
use gearwear_core::wear::WearCheckpoint;

const COLOURS: [Color32; 3] = [
    Color32::from_rgb(0x3a, 0x8e, 0xe6),
    Color32::from_rgb(0xe6, 0x8a, 0x3a),
    Color32::from_rgb(0x30, 0xb0, 0x60),
];
const BAD: Color32 = Color32::from_rgb(0xe0, 0x40, 0x40);

/// Where the recordings come from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
pub enum DiagnosisSource {
    /// Recordings opened or dropped on the window while this view is shown.
    #[default]
    Files,
    /// The virtual rig: the pair worn with `rig_k_factor` × the scenario's coefficient,
    /// recorded at four ages with the TSA view's rig settings.
    Rig,
}

/// Settings of the view (persisted).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct DiagnosisSettings {
    /// Source of the recordings.
    pub source: DiagnosisSource,
    /// Fit a gain per harmonic (data behind an unknown transfer path).
    pub unknown_gain: bool,
    /// Depth limit of the life [m].
    pub limit_depth_m: f64,
    /// Rig: the rig pair's wear coefficient as a multiple of the scenario's [-].
    pub rig_k_factor: f64,
}

impl Default for DiagnosisSettings {
    fn default() -> Self {
        Self {
            source: DiagnosisSource::Files,
            unknown_gain: false,
            limit_depth_m: 20e-6,
            rig_k_factor: 1.6,
        }
    }
}

/// An opened recording with the age the user gives it.
#[derive(Debug, Clone)]
pub struct Entry {
    /// The file.
    pub file: LoadedFile,
    /// Age as typed: revolutions, or hours with `h`.
    pub age: String,
}

/// How one recording went.
#[derive(Debug, Clone, PartialEq)]
pub struct EntryResult {
    /// Name.
    pub name: String,
    /// Age [pinion revolutions].
    pub revolutions: f64,
    /// Mean shaft speed [rpm].
    pub speed_rpm: f64,
    /// The observation, or why the recording is not used.
    pub outcome: Result<Observation, String>,
}

/// What the task hands back.
#[derive(Debug, Clone, Default)]
pub struct DiagnosisOutput {
    /// Every recording, used or not.
    pub entries: Vec<EntryResult>,
    /// The fit, or why there is none.
    pub diagnosis: Option<Result<Diagnosis, String>>,
    /// The model trend at the scenario's k₀.
    pub trend: Option<ModelTrend>,
    /// The wear state of the trend nearest the present one (for the tooth drawing).
    pub present: Option<WearCheckpoint>,
}

/// Ages of the rig recordings as fractions of the horizon.
const RIG_AGES: [f64; 4] = [1.0 / 6.0, 1.0 / 3.0, 2.0 / 3.0, 1.0];

enum Phase {
    /// Wear and dynamics of the rig pair at the recording ages.
    RigSweep(Box<Sweep>),
    /// Record and average state i of the rig pair's report.
    RigRecord(Box<SimulationReport>, usize),
    /// Average file i.
    File(usize),
    /// The model trend.
    Trend(Box<Sweep>),
    /// Done: hand over.
    Done,
}

/// The task's work (see the module docs); one unit is a slice of a sweep or the TSA of one
/// recording.
pub struct DiagnosisWork {
    phase: Phase,
    v: ValidScenario,
    settings: DiagnosisSettings,
    tsa: TsaOptions,
    files: Vec<Entry>,
    rig_ages: Vec<f64>,
    out: DiagnosisOutput,
    obs: Vec<(usize, Observation)>,
    trend_points: usize,
    steps_total: usize,
    steps_done: usize,
}

impl DiagnosisWork {
    fn new(
        s: &Scenario,
        settings: &DiagnosisSettings,
        tsa: &TsaOptions,
        files: Vec<Entry>,
    ) -> Result<Self, String> {
        let v = s.validate().map_err(|e| e.to_string())?;
        let horizon = s.wear.horizon_revolutions.max(1e5);
        let rig_ages: Vec<f64> = RIG_AGES.iter().map(|f| f * horizon).collect();
        let phase = match settings.source {
            DiagnosisSource::Files => Phase::File(0),
            DiagnosisSource::Rig => {
                let mut r = s.clone();
                r.wear.coefficient *= settings.rig_k_factor;
                let rv = r.validate().map_err(|e| e.to_string())?;
                let rig = rig_settings(tsa);
                let rate = s.numerics.output_rate.max(2.0 * rig.sample_rate_hz);
                Phase::RigSweep(Box::new(
                    Sweep::new(
                        &rv,
                        &SweepOptions {
                            revolutions: rig_ages.clone(),
                            duration_s: None,
                            output_rate_hz: Some(rate),
                        },
                    )
                    .map_err(|e| e.to_string())?,
                ))
            }
        };
        let steps_total = match settings.source {
            DiagnosisSource::Files => files.len(),
            DiagnosisSource::Rig => 2 * RIG_AGES.len(),
        } + DiagnoseOptions::default().trend_points;
        Ok(Self {
            phase,
            v,
            settings: settings.clone(),
            tsa: tsa.clone(),
            files,
            rig_ages,
            out: DiagnosisOutput::default(),
            obs: Vec::new(),
            trend_points: DiagnoseOptions::default().trend_points,
            steps_total,
            steps_done: 0,
        })
    }

    /// The next phase after the recordings: checks them together, then the trend.
    fn after_recordings(&mut self) -> Phase {
        // sort the usable recordings by age; drop (and mark) those that do not fit together
        loop {
            let mut used: Vec<usize> = (0..self.out.entries.len())
                .filter(|&i| self.out.entries[i].outcome.is_ok())
                .collect();
            used.sort_by(|&a, &b| {
                self.out.entries[a]
                    .revolutions
                    .total_cmp(&self.out.entries[b].revolutions)
            });
            let items: Vec<(&str, f64, f64)> = used
                .iter()
                .map(|&i| {
                    let e = &self.out.entries[i];
                    (e.name.as_str(), e.revolutions, e.speed_rpm)
                })
                .collect();
            match check_recordings(&items) {
                Ok(()) => {
                    self.obs = used
                        .iter()
                        .filter_map(|&i| self.out.entries[i].outcome.as_ref().ok().map(|o| (i, *o)))
                        .collect();
                    break;
                }
                Err((j, m)) => self.out.entries[used[j]].outcome = Err(m),
            }
        }
        if self.obs.is_empty() {
            self.out.diagnosis = Some(Err(match self.out.entries.len() {
                0 => "no recordings yet: drop recordings on the window or use Add recording…, and give each its age".into(),
                _ => "no usable recording (see the marks above)".into(),
            }));
            return Phase::Done;
        }
        let last = self
            .obs
            .iter()
            .map(|(_, o)| o.revolutions)
            .fold(0.0, f64::max);
        match ModelTrend::sweep(&self.v, trend_span(last), self.trend_points) {
            Ok(s) => Phase::Trend(Box::new(s)),
            Err(e) => {
                self.out.diagnosis = Some(Err(e.to_string()));
                Phase::Done
            }
        }
    }

    /// One unit of the trend: natively its states on all cores at once, on the web a slice of
    /// the frames. The report when done, else the sweep back.
    #[allow(clippy::type_complexity)]
    fn trend_step(
        &mut self,
        sw: Box<Sweep>,
    ) -> Result<Result<SimulationReport, Box<Sweep>>, gearwear_core::GearwearError> {
        #[cfg(not(target_arch = "wasm32"))]
        {
            Ok(Ok(sw.finish_fastest()?))
        }
        #[cfg(target_arch = "wasm32")]
        {
            let mut sw = sw;
            match sw.advance(1)? {
                SweepStatus::Running(_) => {
                    self.steps_done = self.steps_total - self.trend_points
                        + (sw.fraction_done() * self.trend_points as f64) as usize;
                    Ok(Err(sw))
                }
                SweepStatus::Done => Ok(Ok(sw.finish()?)),
            }
        }
    }

    /// The fit on the finished trend.
    fn fit(&mut self, report: &SimulationReport) {
        let s = self.v.scenario();
        let trend = ModelTrend::from_report(s.wear.coefficient, report);
        let gains = match self.settings.source {
            // the rig's housing and sensor are known: their gains at the mesh harmonics
            DiagnosisSource::Rig => {
                let rig = rig_settings(&self.tsa);
                let fm = self.v.mesh_frequency_hz();
                [1.0, 2.0, 3.0].map(|h: f64| rig.gain_at(h * fm))
            }
            DiagnosisSource::Files => [1.0; 3],
        };
        let o = DiagnoseOptions {
            unknown_gain: self.settings.unknown_gain,
            gains,
            limit_depth_m: self.settings.limit_depth_m,
            ..DiagnoseOptions::default()
        };
        let obs: Vec<Observation> = self.obs.iter().map(|(_, o)| *o).collect();
        let d = fit_wear(&trend, &obs, &o).map_err(|e| e.to_string());
        if let Ok(d) = &d {
            let last = obs.iter().map(|o| o.revolutions).fold(0.0, f64::max);
            let at = last * d.wear_coefficient / trend.k0;
            self.out.present = report
                .wear
                .checkpoints
                .iter()
                .min_by(|a, b| {
                    (a.revolutions - at)
                        .abs()
                        .total_cmp(&(b.revolutions - at).abs())
                })
                .cloned();
        }
        self.out.diagnosis = Some(d);
        self.out.trend = Some(trend);
    }
}

impl Step for DiagnosisWork {
    type Output = DiagnosisOutput;
    fn step(&mut self) -> Option<DiagnosisOutput> {
        let phase = std::mem::replace(&mut self.phase, Phase::Done);
        self.phase = match phase {
            Phase::RigSweep(mut sw) => match sw.advance(1) {
                Ok(SweepStatus::Running(_)) => Phase::RigSweep(sw),
                Ok(SweepStatus::Done) => match sw.finish() {
                    Ok(r) => {
                        self.steps_done += RIG_AGES.len();
                        Phase::RigRecord(Box::new(r), 0)
                    }
                    Err(e) => {
                        self.out.diagnosis = Some(Err(e.to_string()));
                        Phase::Done
                    }
                },
                Err(e) => {
                    self.out.diagnosis = Some(Err(e.to_string()));
                    Phase::Done
                }
            },
            Phase::RigRecord(r, i) => match r.states.get(i) {
                None => self.after_recordings(),
                Some(st) => {
                    let revs = self.rig_ages[i];
                    let name = format!("rig at {} rev", super::readable(revs));
                    let rig = rig_settings(&self.tsa);
                    let teeth = [self.v.pair().pinion.teeth, self.v.pair().gear.teeth];
                    // each age its own noise stream, as `rig --revs` records a series
                    let outcome = gearwear_core::rig::record_with_noise_stream(
                        &st.signals,
                        teeth,
                        &rig,
                        i as u64,
                    )
                    .map_err(|e| e.to_string())
                    .and_then(|rr| {
                        let set = tsa_settings(&self.tsa, rr.pulses_per_rev, rr.shaft_teeth);
                        let rep =
                            gearwear_core::signal::report::analyse(&rr.recording, None, &set, None)
                                .map_err(|e| e.to_string())?;
                        let o = observe(&name, revs, &rr.recording, &rep, &set)
                            .map_err(|e| e.to_string())?;
                        Ok((o, rep.speed_rpm.mean))
                    });
                    self.out.entries.push(EntryResult {
                        name,
                        revolutions: revs,
                        speed_rpm: outcome.as_ref().map_or(0.0, |o| o.1),
                        outcome: outcome.map(|o| o.0),
                    });
                    self.steps_done += 1;
                    Phase::RigRecord(r, i + 1)
                }
            },
            Phase::File(i) => match self.files.get(i) {
                None => self.after_recordings(),
                Some(e) => {
                    let speed_for_hours = self.v.scenario().operating.speed_rpm;
                    let name = e.file.name.clone();
                    let revs = parse_age(&e.age, speed_for_hours);
                    let outcome = match revs {
                        None => Err(format!(
                            "{name}: give its age in pinion revolutions, or in hours with h (e.g. 1e6 or 120h)"
                        )),
                        Some(n) => analyse_recording(&e.file, &self.tsa).and_then(|(rec, a)| {
                            // every later record follows the first one's mesh line
                            if let Some(t) = &a.tacho
                                && self.tsa.follow.is_none()
                            {
                                self.tsa.follow = Some((t.stage, t.harmonic));
                            }
                            let o = observe(&name, n, &rec, &a.tsa, &a.settings)
                                .map_err(|e| e.to_string())?;
                            Ok((o, a.tsa.speed_rpm.mean))
                        }),
                    };
                    self.out.entries.push(EntryResult {
                        name,
                        revolutions: revs.unwrap_or(f64::NAN),
                        speed_rpm: outcome.as_ref().map_or(0.0, |o| o.1),
                        outcome: outcome.map(|o| o.0),
                    });
                    self.steps_done += 1;
                    Phase::File(i + 1)
                }
            },
            Phase::Trend(sw) => match self.trend_step(sw) {
                Ok(Ok(r)) => {
                    self.fit(&r);
                    Phase::Done
                }
                Ok(Err(sw)) => Phase::Trend(sw),
                Err(e) => {
                    self.out.diagnosis = Some(Err(e.to_string()));
                    Phase::Done
                }
            },
            Phase::Done => return Some(std::mem::take(&mut self.out)),
        };
        None
    }
    fn progress(&self) -> f32 {
        (self.steps_done as f32 / self.steps_total.max(1) as f32).min(1.0)
    }
}

/// What a diagnosis is computed from.
#[derive(Debug, Clone)]
struct Key {
    settings: DiagnosisSettings,
    tsa: TsaOptions,
    scenario: Scenario,
    files: Vec<(String, std::sync::Arc<Vec<u8>>)>,
}

impl PartialEq for Key {
    fn eq(&self, o: &Self) -> bool {
        self.settings == o.settings
            && self.tsa == o.tsa
            && self.scenario == o.scenario
            && self.files.len() == o.files.len()
            && self
                .files
                .iter()
                .zip(&o.files)
                .all(|(a, b)| a.0 == b.0 && std::sync::Arc::ptr_eq(&a.1, &b.1))
    }
}

/// The view's derived state (not persisted).
#[derive(Debug, Default)]
pub struct DiagnosisCache {
    /// The inputs of the results shown and the task computing newer ones.
    jobs: Keyed<Key, DiagnosisWork>,
    /// The recordings opened for the view, with their ages.
    pub files: Vec<Entry>,
    /// The last results.
    pub out: DiagnosisOutput,
    /// The user asked to open a recording (the app shows the dialog).
    pub open_requested: bool,
    /// The TSA view's file settings the recordings are read with: the kinematics (teeth, or
    /// train and shaft), pulses per revolution, tach (or the nominal speed) — shown beside the
    /// list.
    read_with: Option<(String, usize, Option<f64>)>,
}

impl std::fmt::Debug for DiagnosisWork {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("DiagnosisWork").finish_non_exhaustive()
    }
}

impl DiagnosisCache {
    /// True while the task runs.
    pub fn is_computing(&self) -> bool {
        self.jobs.is_computing()
    }

    /// Blocks until the running task is done and takes its results (tests; native only).
    #[cfg(not(target_arch = "wasm32"))]
    pub fn wait(&mut self) {
        if let Some(out) = self.jobs.wait() {
            self.out = out;
        }
    }

    /// Adds an opened recording (its age empty until the user gives it, or guessed from a
    /// number in the file name followed by `rev` or `h`).
    pub fn add(&mut self, name: String, bytes: Vec<u8>) {
        let age = guess_age(&name).unwrap_or_default();
        self.files.push(Entry {
            file: LoadedFile {
                name,
                bytes: std::sync::Arc::new(bytes),
            },
            age,
        });
    }
}

/// An age in a file name such as `rec_1e6rev.csv` or `pump_120h.wav`: the number before `rev`
/// or `h` (as typed: `1e6`, `120h`).
fn guess_age(name: &str) -> Option<String> {
    let stem = name.rsplit_once('.').map_or(name, |(s, _)| s);
    for part in stem.split(['_', '-', ' ', '@']) {
        if let Some(n) = part.strip_suffix("rev")
            && n.parse::<f64>().is_ok()
        {
            return Some(n.to_string());
        }
        if let Some(n) = part.strip_suffix('h')
            && n.parse::<f64>().is_ok()
        {
            return Some(format!("{n}h"));
        }
    }
    None
}

/// The diagnosis view.
#[derive(Debug, Default, Serialize, Deserialize)]
#[serde(default)]
pub struct DiagnosisView {
    /// Settings.
    pub settings: DiagnosisSettings,
    /// Recordings and results (not persisted).
    #[serde(skip)]
    pub cache: DiagnosisCache,
}

impl Clone for DiagnosisView {
    fn clone(&self) -> Self {
        Self {
            settings: self.settings.clone(),
            cache: DiagnosisCache::default(),
        }
    }
}

impl PartialEq for DiagnosisView {
    fn eq(&self, o: &Self) -> bool {
        self.settings == o.settings
    }
}

impl DiagnosisView {
    /// Keeps the diagnosis up to date with its inputs (called while the view is shown).
    pub fn update(&mut self, scenario: &Scenario, tsa: &TsaOptions, ctx: &egui::Context) {
        let c = &mut self.cache;
        c.read_with = Some((
            if tsa.file_train.trim().is_empty() {
                format!("{} teeth on the averaged shaft", tsa.file_teeth)
            } else {
                format!(
                    "the train {}, shaft {} averaged",
                    tsa.file_train.trim(),
                    tsa.file_shaft
                )
            },
            tsa.file_ppr,
            (!tsa.file_tach).then_some(tsa.nominal_rpm),
        ));
        let key = Key {
            settings: self.settings.clone(),
            tsa: tsa.clone(),
            scenario: scenario.clone(),
            files: match self.settings.source {
                DiagnosisSource::Files => c
                    .files
                    .iter()
                    .map(|e| (e.age.clone(), e.file.bytes.clone()))
                    .collect(),
                DiagnosisSource::Rig => Vec::new(),
            },
        };
        match c.jobs.poll(&key, ctx, 8.0) {
            KeyedPoll::Ready(out) => {
                c.out = out;
                return;
            }
            KeyedPoll::Running | KeyedPoll::Current => return,
            KeyedPoll::Stale => {}
        }
        let files = match self.settings.source {
            DiagnosisSource::Files => c.files.clone(),
            DiagnosisSource::Rig => Vec::new(),
        };
        let started = match DiagnosisWork::new(scenario, &self.settings, tsa, files) {
            Ok(w) => c
                .jobs
                .start("gearwear-diagnosis", key, w, ctx)
                .map_err(|e| e.to_string()),
            Err(e) => {
                c.jobs.show(key);
                Err(e)
            }
        };
        if let Err(e) = started {
            c.out = DiagnosisOutput {
                diagnosis: Some(Err(e)),
                ..DiagnosisOutput::default()
            };
        }
    }

    /// Draws the view.
    pub(super) fn ui(&mut self, ui: &mut Ui, res: &Results) {
        let speed = res.wear_scenario.map_or(1.0, |s| s.operating.speed_rpm);
        settings_ui(ui, &mut self.settings, &mut self.cache);
        let c = &self.cache;
        if let Some(Ok(d)) = &c.out.diagnosis {
            let k0 = c.out.trend.as_ref().map_or(1.0, |t| t.k0);
            ui.label(
                RichText::new(format!(
                    "k = {:.3e} m²/N ({:.2} × the scenario's), 90 %: {:.2e} to {:.2e} · present deepest wear {:.2} µm · {}",
                    d.wear_coefficient,
                    d.wear_coefficient / k0,
                    d.wear_coefficient_interval.0,
                    d.wear_coefficient_interval.1,
                    d.current_max_depth_m * 1e6,
                    life_text(d, speed)
                ))
                .strong(),
            );
            match &d.not_identifiable_because {
                None => {
                    ui.label(format!(
                        "identifiable: chi-square χ² = {:.3} for {} data; gains 1×–3× {:.2}, {:.2}, {:.2}",
                        d.chi2, d.data, d.gains[0], d.gains[1], d.gains[2]
                    ));
                }
                Some(why) => {
                    ui.label(RichText::new(format!("not identifiable: {why}")).color(BAD));
                }
            }
            // a poor fit: the interval widened, the likely cause named
            for w in &d.warnings {
                ui.label(RichText::new(&w.message).color(BAD));
            }
        } else if let Some(Err(e)) = &c.out.diagnosis {
            // nothing to fit yet is a state, not an error; while a newer fit is computed the
            // older one's message (e.g. "no recordings yet" under a recording just added) is
            // not shown
            if c.is_computing() {
                ui.label("The recordings are being averaged and fitted…");
            } else if c.out.entries.is_empty() {
                ui.label(e);
            } else {
                ui.label(RichText::new(e).color(BAD));
            }
        }
        let (Some(Ok(d)), Some(trend)) = (&c.out.diagnosis, &c.out.trend) else {
            return;
        };
        let h = (ui.available_height() - 30.0).max(200.0);
        let w = ui.available_width();
        ui.horizontal(|ui| {
            ui.vertical(|ui| {
                ui.set_width(w * 0.58);
                trend_plot(ui, d, trend, &c.out.entries, h * 0.62);
                residual_plot(ui, d, h * 0.38 - 24.0);
            });
            ui.vertical(|ui| {
                ui.set_width(w * 0.4);
                if let Some(cp) = &c.out.present {
                    // the caption names the exaggeration the plot draws (capped for heavy wear)
                    let (shown, _) = super::wear::shown_exaggeration(res.report, cp, 50.0);
                    ui.label(format!(
                        "The present wear (deepest {:.2} µm) on the teeth, × {shown:.0}",
                        d.current_max_depth_m * 1e6
                    ));
                    super::wear::outline_plot(
                        ui,
                        res.report,
                        cp,
                        (50.0, gearwear_core::scenario::WornFlanks::Loaded),
                        h - 30.0,
                    );
                }
            });
        });
    }
}

fn settings_ui(ui: &mut Ui, o: &mut DiagnosisSettings, c: &mut DiagnosisCache) {
    ui.horizontal_wrapped(|ui| {
        ui.label("Recordings:");
        ui.selectable_value(&mut o.source, DiagnosisSource::Files, "opened files")
            .on_hover_text("Recordings dropped on the window or opened while this view is shown (read here, nothing is uploaded); the TSA view's file settings (columns, pulses, teeth, tach) read them");
        ui.selectable_value(&mut o.source, DiagnosisSource::Rig, "virtual rig")
            .on_hover_text("The pair worn with a coefficient the fit is not told, recorded at four ages with the TSA view's rig settings (housing, noise, speed fluctuation)");
        if o.source == DiagnosisSource::Rig {
            let l = ui.label("rig wear coefficient ×");
            ui.add(egui::DragValue::new(&mut o.rig_k_factor).range(0.05..=20.0).speed(0.01))
                .labelled_by(l.id)
                .on_hover_text("The rig pair's wear coefficient as a multiple of the scenario's: what the fit should find");
        } else if ui.button("Add recording…").clicked() {
            c.open_requested = true;
        }
        ui.separator();
        ui.checkbox(&mut o.unknown_gain, "unknown gain per harmonic")
            .on_hover_text("Fit a gain per harmonic (data behind an unknown transfer path): k then comes from the trend's shape alone");
        let l = ui.label("depth limit");
        let mut um = o.limit_depth_m * 1e6;
        if ui
            .add(egui::DragValue::new(&mut um).range(0.1..=5000.0).speed(0.1).suffix(" µm"))
            .labelled_by(l.id)
            .changed()
        {
            o.limit_depth_m = um * 1e-6;
        }
        if let Some(p) = c.jobs.progress() {
            ui.add(
                egui::ProgressBar::new(p)
                    .text(format!("TSA, model trend and fit: {:.0} %", 100.0 * p))
                    .desired_width(240.0),
            );
        }
    });
    if o.source == DiagnosisSource::Files {
        if let Some((kin, ppr, nominal)) = &c.read_with {
            ui.label(format!(
                "Read with the TSA view's file settings: {kin}, {} (change them there)",
                match nominal {
                    None => format!("{ppr} tach pulses per revolution"),
                    Some(n) => format!("no tach, nominal input speed {} rpm", super::readable(*n)),
                }
            ));
        }
        let mut remove = None;
        egui::Grid::new("diagnosis_files")
            .striped(true)
            .show(ui, |ui| {
                for h in [
                    "recording",
                    "age (rev, or h)",
                    "mean speed",
                    "1× / 2× / 3× [m/s²]",
                    "",
                ] {
                    ui.label(RichText::new(h).strong());
                }
                ui.end_row();
                for (i, e) in c.files.iter_mut().enumerate() {
                    ui.label(&e.file.name);
                    ui.add(
                        egui::TextEdit::singleline(&mut e.age)
                            .desired_width(90.0)
                            .hint_text("e.g. 1e6 or 120h"),
                    );
                    let r = c.out.entries.iter().find(|r| r.name == e.file.name);
                    match r.map(|r| (&r.outcome, r.speed_rpm)) {
                        Some((Ok(ob), n)) => {
                            ui.label(format!("{n:.1} rpm"));
                            ui.label(format!(
                                "{:.3} / {:.3} / {:.3}",
                                ob.harmonics[0], ob.harmonics[1], ob.harmonics[2]
                            ));
                        }
                        Some((Err(m), _)) => {
                            ui.label(RichText::new("not used").color(BAD));
                            ui.label(RichText::new(m).color(BAD));
                        }
                        None => {
                            ui.label("");
                            ui.label("");
                        }
                    }
                    if ui.small_button("remove").clicked() {
                        remove = Some(i);
                    }
                    ui.end_row();
                }
            });
        if let Some(i) = remove {
            c.files.remove(i);
        }
    } else {
        ui.horizontal_wrapped(|ui| {
            for r in &c.out.entries {
                match &r.outcome {
                    Ok(o) => ui.label(format!(
                        "{}: {:.3} / {:.3} / {:.3} m/s²",
                        r.name, o.harmonics[0], o.harmonics[1], o.harmonics[2]
                    )),
                    Err(m) => ui.label(RichText::new(m).color(BAD)),
                };
            }
        });
    }
}

/// Measured 1×–3× (points with ±σ bars) against the model trend for the fitted k (lines) and
/// the ends of its 90 % interval (dashed).
fn trend_plot(ui: &mut Ui, d: &Diagnosis, t: &ModelTrend, entries: &[EntryResult], h: f32) {
    let obs: Vec<&Observation> = entries
        .iter()
        .filter_map(|e| e.outcome.as_ref().ok())
        .collect();
    let last = obs.iter().map(|o| o.revolutions).fold(0.0, f64::max);
    let end = (t.end_revolutions() * t.k0 / d.wear_coefficient).min(1.5 * last.max(1.0));
    let (div, axis, unit) = super::revolutions_axis(end);
    ui.label("TSA mesh harmonics (points, ±σ) and the model for the fitted k (lines; dashed: the 90 % interval's ends)");
    super::plot("diag_trend")
        .x_grid_spacer(super::nice_grid())
        .height(h.max(120.0))
        .width(ui.available_width())
        .include_y(0.0)
        .include_x(0.0)
        .x_axis_label(axis)
        .y_axis_label("amplitude [m/s²]")
        .label_formatter(move |hp| super::hover(hp, "N", unit, "a", 1.0, "m/s²"))
        .show_legend(
            ui,
            "diag_trend",
            super::small_legend(Corner::LeftTop),
            |p| {
                let curve = |k: f64, hh: usize| -> Vec<[f64; 2]> {
                    (0..=100)
                        .filter_map(|i| {
                            let n = end * f64::from(i) / 100.0;
                            t.harmonics_for(k, n)
                                .map(|a| [n / div, d.gains[hh] * a[hh]])
                        })
                        .collect()
                };
                for (hh, colour) in COLOURS.iter().enumerate() {
                    let name = format!("{}×", hh + 1);
                    p.line(
                        Line::new(
                            name.clone(),
                            PlotPoints::from(curve(d.wear_coefficient, hh)),
                        )
                        .color(*colour)
                        .width(2.0),
                    );
                    for k in [d.wear_coefficient_interval.0, d.wear_coefficient_interval.1] {
                        // the harmonic's own colour (a paler one made its legend entry grey:
                        // egui_plot greys an entry whose items differ in colour)
                        p.line(
                            Line::new(name.clone(), PlotPoints::from(curve(k, hh)))
                                .color(*colour)
                                .style(LineStyle::dashed_dense())
                                .width(1.0),
                        );
                    }
                    let pts: Vec<[f64; 2]> = obs
                        .iter()
                        .map(|o| [o.revolutions / div, o.harmonics[hh]])
                        .collect();
                    p.points(
                        Points::new(name.clone(), PlotPoints::from(pts))
                            .color(*colour)
                            .radius(4.0),
                    );
                    for o in &obs {
                        let (x, y, s) = (o.revolutions / div, o.harmonics[hh], o.sigma[hh]);
                        p.line(
                            Line::new(name.clone(), PlotPoints::from(vec![[x, y - s], [x, y + s]]))
                                .color(*colour)
                                .width(1.5),
                        );
                    }
                }
            },
        );
}

/// Residuals in units of each recording's σ, per harmonic.
fn residual_plot(ui: &mut Ui, d: &Diagnosis, h: f32) {
    let last = d
        .residuals
        .iter()
        .map(|r| r.revolutions)
        .fold(0.0, f64::max);
    let (div, axis, unit) = super::revolutions_axis(last);
    ui.label("Residuals (measured − model) / σ");
    super::plot("diag_residuals")
        .x_grid_spacer(super::nice_grid())
        .height(h.max(80.0))
        .width(ui.available_width())
        .include_y(-2.0)
        .include_y(2.0)
        .include_x(0.0)
        .x_axis_label(axis)
        .y_axis_label("residual / σ")
        .label_formatter(move |hp| super::hover(hp, "N", unit, "r/σ", 1.0, ""))
        .show(ui, |p| {
            p.hline(egui_plot::HLine::new("0", 0.0).color(Color32::GRAY));
            for (hh, colour) in COLOURS.iter().enumerate() {
                let pts: Vec<[f64; 2]> = d
                    .residuals
                    .iter()
                    .filter(|r| r.harmonic as usize == hh + 1)
                    .map(|r| [r.revolutions / div, r.normalised])
                    .collect();
                p.points(
                    Points::new(format!("{}×", hh + 1), PlotPoints::from(pts))
                        .color(*colour)
                        .radius(4.0),
                );
            }
        });
}

/// The life as the fit knows it: past the limit when it was reached, otherwise the age at the
/// limit and what is left after the last recording.
fn life_text(d: &gearwear_core::pipeline::diagnose::Diagnosis, speed_rpm: f64) -> String {
    let limit = d.limit_depth_m * 1e6;
    let rev = |n: f64| {
        format!(
            "{} rev ({} h at {} rpm)",
            super::readable(n),
            super::readable(n / speed_rpm / 60.0),
            super::readable(speed_rpm)
        )
    };
    match (
        d.limit_reached,
        d.life_revolutions,
        d.remaining_life_revolutions,
    ) {
        (true, Some(n), _) => format!(
            "limit {limit:.1} µm reached at {} (before the last recording, {} rev)",
            rev(n),
            super::readable(d.last_age_revolutions)
        ),
        (true, None, _) => format!("limit {limit:.1} µm reached"),
        (false, Some(n), Some(left)) => format!(
            "limit {limit:.1} µm at {}: {} left after the last recording",
            rev(n),
            rev(left)
        ),
        (false, Some(n), None) => format!("limit {limit:.1} µm at {}", rev(n)),
        (false, None, _) => format!("limit {limit:.1} µm: beyond the model trend"),
    }
}

#[cfg(test)]
mod tests {
    #[test]
    fn ages_in_file_names() {
        assert_eq!(super::guess_age("rec_1e6rev.csv").as_deref(), Some("1e6"));
        assert_eq!(super::guess_age("pump-120h.wav").as_deref(), Some("120h"));
        assert_eq!(super::guess_age("run.txt"), None);
    }
}
