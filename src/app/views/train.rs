//! The gear-train view (docs/model.md §21.1): a drawing of the train (shafts, gears, meshes,
//! speeds), the train's modes with each mesh's share of their strain energy, and the virtual
//! rig's record of the train (one accelerometer on a shaft's bearing) as a spectrum in orders
//! of the input shaft, every mesh's harmonics and every shaft's first orders marked. The
//! record can be sent to the TSA view, which averages it shaft by shaft. Computed by a
//! background task from the whole train at the wear of the set input revolutions.

use super::ShowLegend as _;
use egui::{Color32, RichText, Ui};
use egui_plot::{Corner, Line, LineStyle, PlotPoints, VLine};
use serde::{Deserialize, Serialize};

use super::super::jobs::{Keyed, KeyedPoll, Step};
use gearwear_core::Scenario;
use gearwear_core::dynamics::{TrainMode, TrainRun};
use gearwear_core::pipeline::ValidTrain;
use gearwear_core::rig::{RigSettings, TrainSensor};

/// Integration steps per unit of the task's work [-].
const UNIT: usize = 4000;
/// Highest order of the input shaft the spectrum shows [-].
const MAX_ORDER: f64 = 110.0;
/// Most wear the view runs before its record [input-shaft revolutions] (each stage's wear runs
/// in one unit of the task: a fraction of a second natively at this length).
const MAX_WEAR_REVS: f64 = 1e8;
/// Bins of the spectrum drawn (each its largest amplitude) [-].
const SPECTRUM_BINS: usize = 1100;
/// The meshes' colours (mesh 1, 2, …).
const MESH_COLOURS: [Color32; 4] = [
    Color32::from_rgb(0x1f, 0x77, 0xb4),
    Color32::from_rgb(0xd6, 0x27, 0x28),
    Color32::from_rgb(0x2c, 0xa0, 0x2c),
    Color32::from_rgb(0x94, 0x67, 0xbd),
];

/// The view's settings (persisted).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct TrainSettings {
    /// Wear before the record: input-shaft revolutions (every stage at its own load) [-].
    pub revolutions: f64,
    /// The shaft whose bearing carries the accelerometer (0: input) [-].
    pub sensor_shaft: usize,
    /// The shaft with the tach (0: input) [-].
    pub tach_shaft: usize,
    /// Signal-to-noise ratio of the record [dB].
    pub snr_db: f64,
    /// Record length in revolutions of the tach shaft [-].
    pub record_revs: f64,
}

impl Default for TrainSettings {
    fn default() -> Self {
        Self {
            revolutions: 0.0,
            sensor_shaft: 1,
            tach_shaft: 0,
            snr_db: 30.0,
            record_revs: 60.0,
        }
    }
}

/// What the task hands over.
#[derive(Debug, Clone)]
pub struct TrainOutput {
    /// The train's modes (unworn).
    pub modes: Vec<TrainMode>,
    /// The record's amplitude spectrum, the largest in each of [`SPECTRUM_BINS`] bins:
    /// (input-shaft order, dB re 1 m/s²).
    pub spectrum: Vec<[f64; 2]>,
    /// Input shaft speed of the record [Hz].
    pub input_hz: f64,
    /// Per mesh: input-shaft order of its mesh frequency, and harmonics 1×–3× of the
    /// record's spectrum there [m/s²].
    pub meshes: Vec<(f64, [f64; 3])>,
    /// Per shaft: speed over the input's [-].
    pub ratios: Vec<f64>,
    /// Deepest wear of each stage [m] (pinion, gear).
    pub wear_m: Vec<[f64; 2]>,
    /// The record as CSV (file name, bytes), for the TSA view.
    pub record: (String, Vec<u8>),
    /// The record's tach shaft (0-based) and the train's text form.
    pub tach_shaft: usize,
    /// The train as `32:80,48:64`.
    pub train: String,
    /// What the record cannot be (a train period longer than the simulated record).
    pub note: Option<String>,
}

/// The view (settings persisted, cache not).
#[derive(Debug, Default, Serialize, Deserialize)]
#[serde(default)]
pub struct TrainView {
    /// Settings.
    pub settings: TrainSettings,
    /// Derived state.
    #[serde(skip)]
    pub cache: TrainCache,
}

impl Clone for TrainView {
    fn clone(&self) -> Self {
        Self {
            settings: self.settings.clone(),
            cache: TrainCache::default(),
        }
    }
}

impl PartialEq for TrainView {
    fn eq(&self, other: &Self) -> bool {
        self.settings == other.settings
    }
}

/// The view's derived state.
#[derive(Debug, Default)]
pub struct TrainCache {
    jobs: Keyed<TrainKey, TrainWork>,
    /// The last result (or why there is none).
    pub result: Option<Result<TrainOutput, String>>,
    /// The whole train shown (for the drawing), if the scenario is one.
    pub train: Option<Scenario>,
    /// The user asked to analyse the record in the TSA view: (file name, bytes, train, shaft
    /// 1-based).
    pub send_to_tsa: Option<(String, Vec<u8>, String, usize)>,
}

impl TrainCache {
    /// True while a task computes results for newer inputs.
    pub fn is_computing(&self) -> bool {
        self.jobs.is_computing()
    }

    /// Blocks until the running task is done and takes its results (tests; native only).
    #[cfg(not(target_arch = "wasm32"))]
    pub fn wait(&mut self) {
        if let Some(out) = self.jobs.wait() {
            self.result = Some(out);
        }
    }
}

#[derive(Debug, Clone, PartialEq)]
struct TrainKey {
    scenario: Scenario,
    settings: TrainSettings,
}

/// The task's work: validation and wear, then the train's integration in units, then the rig.
pub struct TrainWork {
    key: TrainKey,
    state: WorkState,
}

enum WorkState {
    Start,
    Running(Box<(ValidTrain, TrainRun, Vec<[f64; 2]>)>),
    Done,
}

impl Step for TrainWork {
    type Output = Result<TrainOutput, String>;
    fn step(&mut self) -> Option<Self::Output> {
        match std::mem::replace(&mut self.state, WorkState::Done) {
            WorkState::Start => match start(&self.key) {
                Ok(run) => {
                    self.state = WorkState::Running(Box::new(run));
                    None
                }
                Err(e) => Some(Err(e)),
            },
            WorkState::Running(mut b) => match b.1.advance(UNIT) {
                Ok(false) => {
                    self.state = WorkState::Running(b);
                    None
                }
                Ok(true) => {
                    let (t, run, wear) = *b;
                    Some(finish(&self.key, &t, run, wear))
                }
                Err(e) => Some(Err(e.to_string())),
            },
            WorkState::Done => None,
        }
    }
    fn progress(&self) -> f32 {
        match &self.state {
            WorkState::Running(b) => b.1.fraction_done() as f32,
            _ => 0.0,
        }
    }
}

/// The rig settings of the view.
fn rig_settings(k: &TrainKey) -> RigSettings {
    RigSettings {
        revolutions: k.settings.record_revs,
        sample_rate_hz: 20_000.0,
        speed_fluctuation: 0.0,
        snr_db: Some(k.settings.snr_db),
        ..RigSettings::default()
    }
}

fn start(k: &TrainKey) -> Result<(ValidTrain, TrainRun, Vec<[f64; 2]>), String> {
    let t = k.scenario.validate_train().map_err(|e| e.to_string())?;
    let revs = k.settings.revolutions;
    if !(revs.is_finite() && (0.0..=MAX_WEAR_REVS).contains(&revs)) {
        return Err(format!(
            "wear revolutions {revs}: this view wears the train up to {MAX_WEAR_REVS:e} input revolutions (each stage's wear runs in one piece here; longer wear: the CLI's `wear`)"
        ));
    }
    let (w, problem) = t.worn_problem(revs).map_err(|e| e.to_string())?;
    let wear = match w.stages.as_slice() {
        [] => vec![[0.0, 0.0]; t.stages().len()],
        stages => stages
            .iter()
            .filter_map(|r| r.checkpoints.last())
            .map(|c| [c.pinion.max_depth_m, c.gear.max_depth_m])
            .collect(),
    };
    let rig = rig_settings(k);
    let opts = t.options(None, Some(40_000.0f64.max(2.0 * rig.sample_rate_hz)));
    let run = TrainRun::new(problem, &opts).map_err(|e| e.to_string())?;
    Ok((t, run, wear))
}

fn finish(
    k: &TrainKey,
    t: &ValidTrain,
    run: TrainRun,
    wear_m: Vec<[f64; 2]>,
) -> Result<TrainOutput, String> {
    let signals = run.finish();
    let s = t.scenario();
    let n = s.stage_count();
    let teeth = s.stage_teeth();
    let rig = rig_settings(k);
    let sensor = TrainSensor::on_shaft(k.settings.sensor_shaft.min(n), n);
    let tach = k.settings.tach_shaft.min(n);
    let recs = gearwear_core::rig::record_train(&signals, &teeth, &[sensor], tach, &rig)
        .map_err(|e| e.to_string())?;
    let rec = &recs[0];
    let ratio_tach = s.stage_speed_ratio(tach);
    let input_hz = rec.mean_speed_rpm / 60.0 / ratio_tach;
    let (f, a) = gearwear_core::signal::spectrum::amplitude_spectrum(
        &rec.recording.vibration,
        rec.recording.sample_rate,
        gearwear_core::signal::spectrum::Window::Hann,
    );
    let spectrum: Vec<[f64; 2]> = gearwear_core::signal::spectrum::peak_envelope(
        &f,
        &a,
        1.0 / input_hz,
        MAX_ORDER,
        SPECTRUM_BINS,
    )
    .into_iter()
    .map(|(o, ai)| [o, gearwear_core::signal::spectrum::to_db(ai, 1.0)])
    .collect();
    let line = |order: f64| {
        f.iter()
            .zip(&a)
            .filter(|(fi, _)| (*fi / input_hz - order).abs() < 0.05)
            .map(|(_, ai)| *ai)
            .fold(0.0, f64::max)
    };
    let meshes = teeth
        .iter()
        .enumerate()
        .map(|(i, [d, _])| {
            let o = f64::from(*d) * s.stage_speed_ratio(i);
            (o, [line(o), line(2.0 * o), line(3.0 * o)])
        })
        .collect();
    let mut bytes = Vec::new();
    gearwear_core::io::recording::write_csv(&mut bytes, &rec.recording)
        .map_err(|e| e.to_string())?;
    Ok(TrainOutput {
        modes: t.modes().map_err(|e| e.to_string())?,
        spectrum,
        input_hz,
        meshes,
        ratios: (0..=n).map(|k| s.stage_speed_ratio(k)).collect(),
        wear_m,
        record: (
            format!(
                "{}-train-{}rev.csv",
                super::super::export::file_stem(&s.name),
                k.settings.revolutions
            ),
            bytes,
        ),
        tach_shaft: tach,
        train: t.gear_train().to_string(),
        note: rec.note.clone(),
    })
}

impl TrainView {
    /// Starts or polls the task for the whole scenario `train` (`None`: a single pair).
    pub fn update(&mut self, train: Option<&Scenario>, ctx: &egui::Context) {
        let c = &mut self.cache;
        c.train = train.cloned();
        let Some(s) = train else {
            c.result = None;
            return;
        };
        let key = TrainKey {
            scenario: s.clone(),
            settings: self.settings.clone(),
        };
        match c.jobs.poll(&key, ctx, 8.0) {
            KeyedPoll::Ready(out) => {
                c.result = Some(out);
                return;
            }
            KeyedPoll::Running | KeyedPoll::Current => return,
            KeyedPoll::Stale => {}
        }
        let work = TrainWork {
            key: key.clone(),
            state: WorkState::Start,
        };
        if let Err(e) = c.jobs.start("gearwear-train", key, work, ctx) {
            c.result = Some(Err(e.to_string()));
        }
    }

    /// The spectrum as CSV (file name, text), if there is one.
    pub fn csv(&self, stem: &str) -> Option<(String, String)> {
        let Some(Ok(r)) = &self.cache.result else {
            return None;
        };
        let mut t = String::from(
            "# the train's record on the virtual rig, Hann window\ninput_order,amplitude_db_re_1_m_s2\n",
        );
        for p in &r.spectrum {
            t.push_str(&format!("{},{}\n", p[0], p[1]));
        }
        Some((format!("{stem}-train-spectrum.csv"), t))
    }

    /// Draws the view.
    pub fn ui(&mut self, ui: &mut Ui) {
        let Some(train) = self.cache.train.clone() else {
            ui.label(
                "One stage: this view shows a gear train of several stages. Pick the preset \
                 spectraquest-2-stage (or open a scenario with [[stages]]) to see one.",
            );
            return;
        };
        let n = train.stage_count();
        ui.horizontal_wrapped(|ui| {
            ui.label("Wear before the record");
            ui.add(
                egui::DragValue::new(&mut self.settings.revolutions)
                    .range(0.0..=MAX_WEAR_REVS)
                    .speed(1e4)
                    .suffix(" input rev"),
            )
            .on_hover_text("Every stage wears at its own torque and speed for this many input-shaft revolutions (the wear law and coefficient of the scenario)");
            ui.separator();
            let names = |k: usize| shaft_name(&train, k);
            let sensor_label = ui.label("accelerometer on");
            egui::ComboBox::from_id_salt("train_sensor")
                .selected_text(names(self.settings.sensor_shaft))
                .show_ui(ui, |ui| {
                    for k in 0..=n {
                        ui.selectable_value(&mut self.settings.sensor_shaft, k, names(k));
                    }
                })
                .response
                .labelled_by(sensor_label.id)
                .on_hover_text("The shaft whose bearing carries the accelerometer: it sees the gears on that shaft, each mesh they belong to");
            let tach_label = ui.label("tach on");
            egui::ComboBox::from_id_salt("train_tach")
                .selected_text(names(self.settings.tach_shaft))
                .show_ui(ui, |ui| {
                    for k in 0..=n {
                        ui.selectable_value(&mut self.settings.tach_shaft, k, names(k));
                    }
                })
                .response
                .labelled_by(tach_label.id)
                .on_hover_text("The shaft whose revolutions the record's tach marks (and the TSA view averages)");
            ui.label("SNR");
            ui.add(
                egui::DragValue::new(&mut self.settings.snr_db)
                    .range(-20.0..=120.0)
                    .speed(0.5)
                    .suffix(" dB"),
            );
        });
        let computing = self.cache.is_computing();
        let drawing_h = (ui.available_height() * 0.28).clamp(110.0, 220.0);
        draw_train(ui, &train, drawing_h);
        match &self.cache.result {
            None => {
                ui.label(if computing {
                    "Simulating the train…"
                } else {
                    "No result yet."
                });
            }
            Some(Err(e)) => {
                ui.label(RichText::new(e).color(Color32::from_rgb(0xd0, 0x40, 0x40)));
            }
            Some(Ok(r)) => {
                if computing {
                    ui.label(RichText::new("computing newer results…").weak());
                }
                if let Some(n) = &r.note {
                    ui.label(
                        RichText::new(format!("note: {n}"))
                            .color(Color32::from_rgb(0xd0, 0x90, 0x20)),
                    );
                }
                let mut send = false;
                ui.horizontal_wrapped(|ui| {
                    for (i, (o, h)) in r.meshes.iter().enumerate() {
                        ui.label(
                            RichText::new(format!(
                                "mesh {} at {:.2} input orders: 1×–3× {:.3} / {:.3} / {:.3} m/s²",
                                i + 1,
                                o,
                                h[0],
                                h[1],
                                h[2]
                            ))
                            .color(MESH_COLOURS[i % 4]),
                        );
                    }
                    if r.wear_m.iter().flatten().any(|d| *d > 0.0) {
                        ui.label(format!(
                            "deepest wear {}",
                            r.wear_m
                                .iter()
                                .enumerate()
                                .map(|(i, w)| format!(
                                    "stage {}: {:.2} / {:.2} µm",
                                    i + 1,
                                    w[0] * 1e6,
                                    w[1] * 1e6
                                ))
                                .collect::<Vec<_>>()
                                .join(", ")
                        ));
                    }
                    send = ui
                        .button("Analyse the record in the TSA view")
                        .on_hover_text("Opens this record in the TSA view as a recording of the train, averaged on the tach shaft (choose any shaft there)")
                        .clicked();
                });
                if send {
                    self.cache.send_to_tsa = Some((
                        r.record.0.clone(),
                        r.record.1.clone(),
                        r.train.clone(),
                        r.tach_shaft + 1,
                    ));
                }
                let h = (ui.available_height() - 150.0).max(140.0);
                spectrum_plot(ui, r, h);
                modes_table(ui, r);
            }
        }
    }
}

/// A shaft's name with its speed.
fn shaft_name(s: &Scenario, k: usize) -> String {
    let t = s.gear_train();
    format!(
        "{} ({:.0} rpm)",
        t.shaft_name(k),
        s.operating.speed_rpm * s.stage_speed_ratio(k)
    )
}

/// The train from the side: each shaft a horizontal line (input at the top), each gear a
/// bar of its pitch diameter on its shaft, meshing gears touching; tooth counts on the gears,
/// names and speeds on the shafts.
fn draw_train(ui: &mut Ui, s: &Scenario, height: f32) {
    let (rect, _) = ui.allocate_exact_size(
        egui::vec2(ui.available_width(), height),
        egui::Sense::hover(),
    );
    let p = ui.painter_at(rect);
    let visuals = ui.visuals();
    let ink = visuals.text_color();
    let teeth = s.stage_teeth();
    let mut modules = vec![s.gear.module];
    modules.extend(s.stages.iter().map(|st| st.gear.module));
    // vertical extent in metres: the first pinion's radius, the centre distances, the last
    // gear's radius
    let radius = |i: usize, k: usize| 0.5 * modules[i] * f64::from(teeth[i][k]);
    let mut shaft_y = vec![0.0];
    for i in 0..teeth.len() {
        let y = shaft_y[i] + radius(i, 0) + radius(i, 1);
        shaft_y.push(y);
    }
    let top = -radius(0, 0);
    let bottom = shaft_y[teeth.len()] + radius(teeth.len() - 1, 1);
    let scale = (rect.height() as f64 - 16.0) / (bottom - top);
    let y_of = |y: f64| rect.top() + 8.0 + ((y - top) * scale) as f32;
    let left = rect.left() + 150.0;
    let width = (rect.width() - 170.0).max(60.0);
    let x_of = |i: usize| left + width * (i as f32 + 0.5) / teeth.len() as f32;
    let font = egui::FontId::proportional(12.0);
    for (k, y) in shaft_y.iter().enumerate() {
        let yy = y_of(*y);
        let x0 = if k == 0 {
            left - 10.0
        } else {
            x_of(k - 1) - 14.0
        };
        let x1 = if k == teeth.len() {
            left + width + 10.0
        } else {
            x_of(k) + 14.0
        };
        p.line_segment(
            [egui::pos2(x0, yy), egui::pos2(x1, yy)],
            egui::Stroke::new(2.5, ink.gamma_multiply(0.6)),
        );
        p.text(
            egui::pos2(rect.left() + 4.0, yy),
            egui::Align2::LEFT_CENTER,
            shaft_name(s, k),
            font.clone(),
            ink,
        );
    }
    for (i, [d, g]) in teeth.iter().enumerate() {
        let x = x_of(i);
        let c = MESH_COLOURS[i % 4];
        for (k, z, y) in [(0, d, shaft_y[i]), (1, g, shaft_y[i + 1])] {
            let r = radius(i, k);
            let rect_g = egui::Rect::from_min_max(
                egui::pos2(x - 6.0, y_of(y - r)),
                egui::pos2(x + 6.0, y_of(y + r)),
            );
            p.rect_filled(rect_g, 2.0, c.gamma_multiply(0.55));
            p.text(
                egui::pos2(x + 10.0, y_of(y) + if k == 0 { -9.0 } else { 9.0 }),
                egui::Align2::LEFT_CENTER,
                format!("{z}"),
                font.clone(),
                ink,
            );
        }
        p.text(
            egui::pos2(x - 10.0, y_of(shaft_y[i] + radius(i, 0))),
            egui::Align2::RIGHT_CENTER,
            format!("mesh {}", i + 1),
            font.clone(),
            c,
        );
    }
}

/// The record's spectrum in input-shaft orders, each mesh's harmonics 1×–3× in its colour
/// and each shaft's orders 1× and 2× dashed grey.
fn spectrum_plot(ui: &mut Ui, r: &TrainOutput, h: f32) {
    ui.label(format!(
        "Spectrum of the record (accelerometer through the housing, Hann window; the largest line in each 0.1-order bin) in orders of the input shaft ({:.2} Hz): mesh harmonics dashed in the meshes' colours, shaft orders 1× and 2× dashed grey",
        r.input_hz
    ));
    let f0 = r.input_hz;
    let ink = ui.visuals().text_color();
    super::plot("train_spectrum")
        .x_grid_spacer(super::nice_grid())
        .y_grid_spacer(super::nice_y_grid())
        .height(h)
        .width(ui.available_width())
        .include_x(0.0)
        .include_x(MAX_ORDER)
        .x_axis_label("order of the input shaft [-]")
        .y_axis_label("amplitude [dB re 1 m/s²]")
        .label_formatter(move |hp| {
            super::hover(hp, "order", "", "L", 1.0, "dB").map(|t| {
                let o = match hp {
                    egui_plot::HoverPosition::NearDataPoint { position, .. }
                    | egui_plot::HoverPosition::Elsewhere { position } => position.x,
                };
                format!("{t}\nf = {:.1} Hz", o * f0)
            })
        })
        .show_legend(
            ui,
            "train_spectrum",
            super::legend().position(Corner::RightTop),
            |p| {
                for (k, ratio) in r.ratios.iter().enumerate() {
                    for m in [1.0, 2.0] {
                        p.vline(
                            VLine::new(format!("shaft {} orders", k + 1), m * ratio)
                                .color(Color32::from_gray(140))
                                .style(LineStyle::dashed_dense())
                                .width(0.8),
                        );
                    }
                }
                for (i, (o, _)) in r.meshes.iter().enumerate() {
                    for m in 1..=3 {
                        let x = f64::from(m) * o;
                        if x <= MAX_ORDER {
                            p.vline(
                                VLine::new(format!("mesh {} harmonics", i + 1), x)
                                    .color(MESH_COLOURS[i % 4].gamma_multiply(0.6))
                                    .style(LineStyle::dashed_loose())
                                    .width(1.0),
                            );
                        }
                    }
                }
                p.line(
                    Line::new("record", PlotPoints::from(r.spectrum.clone()))
                        .color(ink)
                        .width(1.2),
                );
            },
        );
}

/// The modes with their strain-energy shares per mesh.
fn modes_table(ui: &mut Ui, r: &TrainOutput) {
    ui.label(RichText::new("Modes of the unworn train (strain energy in each mesh)").strong());
    egui::ScrollArea::vertical()
        .id_salt("train_modes")
        .max_height(ui.available_height().max(60.0))
        .show(ui, |ui| {
            egui::Grid::new("train_modes_grid")
                .striped(true)
                .show(ui, |ui| {
                    ui.label("f [Hz]");
                    for i in 0..r.meshes.len() {
                        ui.label(
                            RichText::new(format!("mesh {}", i + 1)).color(MESH_COLOURS[i % 4]),
                        );
                    }
                    ui.end_row();
                    for m in &r.modes {
                        ui.label(format!("{:.1}", m.frequency_hz));
                        for s in &m.mesh_energy_share {
                            ui.label(format!("{:.1} %", 100.0 * s));
                        }
                        ui.end_row();
                    }
                });
        });
}
