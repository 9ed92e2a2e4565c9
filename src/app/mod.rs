//! The egui user interface: app state, side panel, views. It calls the core and never
//! re-implements it.

mod controls;
mod views;

use serde::{Deserialize, Serialize};

use crate::core::scenario::{PRESETS, Scenario};
use crate::core::{GearwearError, Problem, ScenarioError, StiffnessReport, stiffness_report};

/// Key of the persisted app state.
pub const APP_KEY: &str = "gearwear-app";

/// What the TVMS view shows.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
pub enum TvmsMode {
    /// Mesh stiffness k_m(θ) over several mesh periods.
    #[default]
    Mesh,
    /// Stacked compliance components of one tooth pair over its engagement.
    Components,
}

/// View settings that persist with the scenario.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct ViewOptions {
    /// TVMS view mode.
    pub tvms_mode: TvmsMode,
    /// Mesh periods shown in the TVMS view.
    pub periods: u32,
    /// Draw the ISO 6336 c_γα·b reference line.
    pub show_iso: bool,
}

impl Default for ViewOptions {
    fn default() -> Self {
        Self {
            tvms_mode: TvmsMode::Mesh,
            periods: 3,
            show_iso: true,
        }
    }
}

/// Results derived from the scenario; never persisted.
#[derive(Debug, Default)]
pub struct Computed {
    /// Scenario the results below belong to.
    key: Option<Scenario>,
    /// Last result of a valid scenario (kept while the current one is invalid).
    pub report: Option<StiffnessReport>,
    /// Name of the scenario of `report`.
    pub report_scenario: String,
    /// Validation problems of the current scenario.
    pub problems: Vec<Problem>,
    /// Any other error of the current scenario.
    pub error: Option<String>,
}

/// The gearwear app.
#[derive(Debug, Serialize, Deserialize)]
#[serde(default)]
pub struct GearwearApp {
    /// The scenario being edited.
    pub scenario: Scenario,
    /// Name of the preset the scenario started from.
    pub preset: String,
    /// View settings.
    pub view: ViewOptions,
    /// Derived results.
    #[serde(skip)]
    pub computed: Computed,
}

impl Default for GearwearApp {
    fn default() -> Self {
        let mut app = Self {
            scenario: Scenario::default(),
            preset: PRESETS[0].name.to_string(),
            view: ViewOptions::default(),
            computed: Computed::default(),
        };
        app.refresh();
        app
    }
}

impl GearwearApp {
    /// Creates the app, restoring the last session's scenario if there is one.
    pub fn new(cc: &eframe::CreationContext<'_>) -> Self {
        let mut app: Self = cc
            .storage
            .and_then(|s| eframe::get_value(s, APP_KEY))
            .unwrap_or_default();
        // A stored scenario from another build may fail validation: it is kept and shown with
        // its messages, and the default result is shown until it is fixed.
        app.refresh();
        if app.computed.report.is_none() {
            let fallback = Scenario::default();
            if let Ok(r) = stiffness_report(&fallback) {
                app.computed.report = Some(r);
                app.computed.report_scenario = format!("{} (fallback)", fallback.name);
            }
        }
        app
    }

    /// Loads a preset by name, replacing the scenario.
    pub fn load_preset(&mut self, name: &str) -> Result<(), ScenarioError> {
        self.scenario = Scenario::preset(name)?;
        self.preset = name.to_string();
        self.refresh();
        Ok(())
    }

    /// Recomputes the derived results if the scenario changed (same frame: the stiffness
    /// chain takes well under a millisecond).
    pub fn refresh(&mut self) {
        if self.computed.key.as_ref() == Some(&self.scenario) {
            return;
        }
        self.computed.key = Some(self.scenario.clone());
        match stiffness_report(&self.scenario) {
            Ok(r) => {
                self.computed.report = Some(r);
                self.computed.report_scenario = self.scenario.name.clone();
                self.computed.problems.clear();
                self.computed.error = None;
            }
            Err(GearwearError::Scenario(ScenarioError::Invalid(p))) => {
                self.computed.problems = p;
                self.computed.error = None;
            }
            Err(e) => {
                self.computed.problems.clear();
                self.computed.error = Some(e.to_string());
            }
        }
    }

    /// The whole UI inside `ui` (used by the eframe app and by the UI tests).
    pub fn ui_contents(&mut self, ui: &mut egui::Ui) {
        egui::Panel::top("top_bar").show(ui, |ui| {
            ui.horizontal(|ui| {
                ui.heading("gearwear");
                ui.label("spur-gear mesh stiffness and wear");
                ui.with_layout(egui::Layout::right_to_left(egui::Align::Center), |ui| {
                    theme_picker(ui);
                });
            });
        });
        egui::Panel::bottom("status").show(ui, |ui| {
            views::status_line(ui, &self.scenario, &self.computed);
        });
        egui::Panel::left("controls")
            .resizable(true)
            .default_size(290.0)
            .show(ui, |ui| {
                egui::ScrollArea::vertical().show(ui, |ui| {
                    controls::side_panel(ui, self);
                });
            });
        // Controls changed above: recompute before drawing the views (same frame).
        self.refresh();
        egui::CentralPanel::default().show(ui, |ui| {
            views::central(ui, &self.computed, &mut self.view);
        });
    }
}

/// Theme choice with plain-text labels.
fn theme_picker(ui: &mut egui::Ui) {
    let mut pref = ui.ctx().options(|o| o.theme_preference);
    let before = pref;
    egui::ComboBox::from_label("Theme")
        .selected_text(format!("{pref:?}"))
        .show_ui(ui, |ui| {
            ui.selectable_value(&mut pref, egui::ThemePreference::System, "System");
            ui.selectable_value(&mut pref, egui::ThemePreference::Light, "Light");
            ui.selectable_value(&mut pref, egui::ThemePreference::Dark, "Dark");
        });
    if pref != before {
        ui.ctx().set_theme(pref);
    }
}

impl eframe::App for GearwearApp {
    fn ui(&mut self, ui: &mut egui::Ui, _frame: &mut eframe::Frame) {
        self.ui_contents(ui);
    }

    fn save(&mut self, storage: &mut dyn eframe::Storage) {
        eframe::set_value(storage, APP_KEY, self);
    }
}
