//! Left side panel: preset picker and the gear / material controls, each with its unit, a
//! tooltip, and the validation messages that concern it.

use egui::{RichText, Slider, Ui};

use super::GearwearApp;
use gearwear_core::Problem;
use gearwear_core::scenario::{
    BeamModulus, DriveModel, FrictionModel, PRESETS, Scenario, WearPressure,
};

/// Colour of validation messages.
const ERROR_COLOUR: egui::Color32 = egui::Color32::from_rgb(0xe0, 0x40, 0x40);

pub(super) fn side_panel(ui: &mut Ui, app: &mut GearwearApp) {
    ui.add_space(4.0);
    ui.horizontal(|ui| {
        let mut chosen = None;
        egui::ComboBox::from_label("Preset")
            .selected_text(app.preset.clone())
            .show_ui(ui, |ui| {
                for p in PRESETS {
                    if ui.selectable_label(app.preset == p.name, p.name).clicked() {
                        chosen = Some(p.name);
                    }
                }
            });
        if let Some(name) = chosen {
            // names come from PRESETS, so this cannot fail
            let _ = app.load_preset(name);
        }
    });
    ui.label(RichText::new(&app.scenario.source).small().weak());
    ui.separator();

    let problems = app.computed.problems.clone();
    let s = &mut app.scenario;
    let base = Scenario::preset(&app.preset).unwrap_or_default();

    egui::CollapsingHeader::new("Gear pair")
        .default_open(true)
        .show(ui, |ui| {
            let g = &mut s.gear;
            teeth(ui, &mut g.teeth_pinion, "Pinion teeth z1", "Number of teeth of the driving pinion. Standard 20° full-depth teeth undercut below about 17.", "gear.teeth_pinion", &problems);
            teeth(ui, &mut g.teeth_gear, "Gear teeth z2", "Number of teeth of the driven gear.", "gear.teeth_gear", &problems);
            scaled(ui, &mut g.module, 1e3, 0.5..=12.0, "Module m [mm]", "Module m = pitch diameter / teeth. Typical 1–10 mm.", "gear.module", &problems);
            scaled(ui, &mut g.pressure_angle_deg, 1.0, 14.5..=30.0, "Pressure angle α0 [°]", "Pressure angle of the generating rack; 20° is standard.", "gear.pressure_angle_deg", &problems);
            scaled(ui, &mut g.face_width, 1e3, 2.0..=100.0, "Face width W [mm]", "Axial width of the teeth.", "gear.face_width", &problems);
            scaled(ui, &mut g.bore_radius_pinion, 1e3, 1.0..=100.0, "Pinion bore r_int [mm]", "Inner radius of the pinion rim; must be below the root radius. Sets h_f = r_f/r_int of the Sainsot foundation term.", "gear.bore_radius_pinion", &problems);
            scaled(ui, &mut g.bore_radius_gear, 1e3, 1.0..=200.0, "Gear bore r_int [mm]", "Inner radius of the gear rim; must be below the root radius.", "gear.bore_radius_gear", &problems);
            scaled(ui, &mut g.addendum_coeff, 1.0, 0.5..=1.5, "Addendum coeff. ha* [-]", "Tooth addendum in modules (1.0 standard).", "gear.addendum_coeff", &problems);
            show_problems(ui, &problems, "contact_ratio");
            if ui.button("Reset gear pair").on_hover_text("Back to the preset's geometry").clicked() {
                *g = base.gear.clone();
            }
        });

    egui::CollapsingHeader::new("Material")
        .default_open(true)
        .show(ui, |ui| {
            let m = &mut s.material;
            scaled(ui, &mut m.youngs_modulus, 1e-9, 50.0..=400.0, "Young's modulus E [GPa]", "Steel ≈ 206–210 GPa.", "material.youngs_modulus", &problems);
            scaled(ui, &mut m.poisson_ratio, 1.0, 0.01..=0.49, "Poisson ratio ν [-]", "Must lie in (0, 0.5); steel 0.3.", "material.poisson_ratio", &problems);
            ui.horizontal(|ui| {
                ui.label("Beam modulus E'")
                    .on_hover_text("Plane stress E' = E for narrow teeth (Tian/Chen–Shao); plane strain E' = E/(1−ν²) for wide teeth.");
                ui.radio_value(&mut m.beam_modulus, BeamModulus::PlaneStress, "E");
                ui.radio_value(&mut m.beam_modulus, BeamModulus::PlaneStrain, "E/(1−ν²)");
            });
            if ui.button("Reset material").clicked() {
                *m = base.material.clone();
            }
        });

    egui::CollapsingHeader::new("Wear and operating point")
        .default_open(true)
        .show(ui, |ui| {
            let w = &mut s.wear;
            ui.add(
                Slider::new(&mut w.coefficient, 1e-19..=1e-14)
                    .logarithmic(true)
                    .text("Wear coeff. k [m²/N]")
                    .custom_formatter(|v, _| format!("{v:.2e}")),
            )
            .on_hover_text("Dimensional Archard coefficient k = K/H (volume per unit load and sliding distance). Mild wear of lubricated steel: about 1e-18 to 1e-16 m²/N.");
            show_problems(ui, &problems, "wear.coefficient");
            ui.add(
                Slider::new(&mut w.horizon_revolutions, 1e4..=1e8)
                    .logarithmic(true)
                    .text("Horizon [pinion rev]")
                    .custom_formatter(|v, _| format!("{v:.2e}")),
            )
            .on_hover_text("Wear is simulated from 0 to this many pinion revolutions; the scrubber below shows 11 checkpoints.");
            show_problems(ui, &problems, "wear.horizon_revolutions");
            ui.horizontal(|ui| {
                ui.label("Pressure in h += k·p·s").on_hover_text("Peak Hertz pressure p_max, or the mean pressure (π/4)·p_max.");
                ui.radio_value(&mut w.pressure, WearPressure::Max, "p_max");
                ui.radio_value(&mut w.pressure, WearPressure::Mean, "mean");
            });
            let o = &mut s.operating;
            scaled(ui, &mut o.pinion_torque, 1.0, 1.0..=500.0, "Pinion torque T_p [N·m]", "Torque on the pinion; the normal load is T_p / r_b1.", "operating.pinion_torque", &problems);
            scaled(ui, &mut o.speed_rpm, 1.0, 100.0..=6000.0, "Pinion speed [rpm]", "Pinion speed: sets rolling and sliding speeds.", "operating.speed_rpm", &problems);
            if ui.button("Reset wear and operating point").clicked() {
                s.wear = base.wear.clone();
                s.operating = base.operating.clone();
            }
        });

    egui::CollapsingHeader::new("Lubricant and friction")
        .default_open(false)
        .show(ui, |ui| {
            let l = &mut s.lubricant;
            ui.horizontal(|ui| {
                ui.label("Friction μ").on_hover_text("Xu et al. 2007 EHL regression (from load, speeds, viscosity, roughness), or a constant coefficient.");
                ui.radio_value(&mut l.friction_model, FrictionModel::Xu2007, "Xu 2007");
                ui.radio_value(&mut l.friction_model, FrictionModel::Constant, "constant");
            });
            log_value(ui, &mut l.viscosity, 1e-3..=1.0, "Viscosity η0 [Pa·s]", "Dynamic viscosity at the inlet temperature; ISO VG 100 at 40 °C ≈ 0.09 Pa·s (Xu 2007 fitted range about 0.003–0.13).", "lubricant.viscosity", &problems);
            scaled(ui, &mut l.roughness_rms, 1e6, 0.01..=3.0, "Roughness S [µm]", "Composite RMS surface roughness of the two flanks (Xu 2007 fitted range 0.1–0.8 µm).", "lubricant.roughness_rms", &problems);
            scaled(ui, &mut l.constant_friction, 1.0, 0.0..=0.3, "Constant μ [-]", "Used when the friction model is 'constant'; boundary-lubricated steel ≈ 0.05–0.1.", "lubricant.constant_friction", &problems);
            scaled(ui, &mut l.slide_to_roll_clamp, 1.0, 0.0..=2.0, "|SR| clamp [-]", "Limits the slide-to-roll ratio fed to the Xu regression (0 = no clamp): near the pitch point SR tends to 0 and the regression's log(SR) term diverges.", "lubricant.slide_to_roll_clamp", &problems);
            if ui.button("Reset lubricant").clicked() {
                *l = base.lubricant.clone();
            }
        });

    egui::CollapsingHeader::new("System: drive, inertias, couplings, bearings")
        .default_open(false)
        .show(ui, |ui| {
            let o = &mut s.operating;
            ui.horizontal(|ui| {
                ui.label("Drive").on_hover_text("Speed regulator: T_m = T_L z_p/z_g + K_ω(ω_ref − ω_m). Prescribed: the motor turns at exactly the set speed.");
                ui.radio_value(&mut o.drive, DriveModel::SpeedRegulator, "regulator");
                ui.radio_value(&mut o.drive, DriveModel::PrescribedMotorSpeed, "prescribed speed");
            });
            log_value(ui, &mut o.regulator_gain, 1e-2..=1e3, "Regulator gain K_ω [N·m·s/rad]", "Proportional gain of the speed regulator.", "operating.regulator_gain", &problems);
            let y = &mut s.system;
            log_value(ui, &mut y.inertia_motor, 1e-5..=10.0, "Motor inertia J_m [kg·m²]", "Rotor inertia of the drive motor.", "system.inertia_motor", &problems);
            log_value(ui, &mut y.inertia_pinion, 1e-6..=1.0, "Pinion inertia J_p [kg·m²]", "Polar inertia of the pinion body (default: steel annulus r_int..r_p).", "system.inertia_pinion", &problems);
            log_value(ui, &mut y.inertia_gear, 1e-6..=1.0, "Gear inertia J_g [kg·m²]", "Polar inertia of the gear body.", "system.inertia_gear", &problems);
            log_value(ui, &mut y.inertia_load, 1e-5..=10.0, "Load inertia J_L [kg·m²]", "Inertia of the brake or load.", "system.inertia_load", &problems);
            log_value(ui, &mut y.mass_pinion, 1e-2..=100.0, "Pinion mass m_p [kg]", "Translating mass of the pinion and its share of the shaft.", "system.mass_pinion", &problems);
            log_value(ui, &mut y.mass_gear, 1e-2..=100.0, "Gear mass m_g [kg]", "Translating mass of the gear and its share of the shaft.", "system.mass_gear", &problems);
            log_value(ui, &mut y.coupling_stiffness_input, 1e2..=1e7, "Coupling k_c1 [N·m/rad]", "Torsional stiffness motor–pinion.", "system.coupling_stiffness_input", &problems);
            log_value(ui, &mut y.coupling_stiffness_output, 1e2..=1e7, "Coupling k_c2 [N·m/rad]", "Torsional stiffness gear–load.", "system.coupling_stiffness_output", &problems);
            log_value(ui, &mut y.coupling_damping_input, 1e-3..=1e2, "Coupling c_c1 [N·m·s/rad]", "Torsional damping motor–pinion.", "system.coupling_damping_input", &problems);
            log_value(ui, &mut y.coupling_damping_output, 1e-3..=1e2, "Coupling c_c2 [N·m·s/rad]", "Torsional damping gear–load.", "system.coupling_damping_output", &problems);
            log_value(ui, &mut y.bearing_stiffness_pinion, 1e6..=1e10, "Bearing k_p [N/m]", "Pinion bearing stiffness, x and y. Rolling-element bearings: about 1e8–1e9 N/m.", "system.bearing_stiffness_pinion", &problems);
            log_value(ui, &mut y.bearing_stiffness_gear, 1e6..=1e10, "Bearing k_g [N/m]", "Gear bearing stiffness, x and y.", "system.bearing_stiffness_gear", &problems);
            log_value(ui, &mut y.bearing_damping_pinion, 1e0..=1e5, "Bearing c_p [N·s/m]", "Pinion bearing damping, x and y.", "system.bearing_damping_pinion", &problems);
            log_value(ui, &mut y.bearing_damping_gear, 1e0..=1e5, "Bearing c_g [N·s/m]", "Gear bearing damping, x and y.", "system.bearing_damping_gear", &problems);
            scaled(ui, &mut y.mesh_damping_ratio, 1.0, 0.0..=0.3, "Mesh damping ratio ζ_m [-]", "c_m = 2 ζ_m √(k_mean m_e) with the mean mesh stiffness k_mean and the equivalent mass m_e; 0.03–0.17 is usual.", "system.mesh_damping_ratio", &problems);
            if ui.button("Reset system").clicked() {
                s.system = base.system.clone();
                s.operating.drive = base.operating.drive;
                s.operating.regulator_gain = base.operating.regulator_gain;
            }
        });

    egui::CollapsingHeader::new("Numerics")
        .default_open(false)
        .show(ui, |ui| {
            let n = &mut s.numerics;
            ui.add(Slider::new(&mut n.tvms_points, 50..=2000).text("TVMS points / mesh period"))
                .on_hover_text("Mesh positions per mesh period (default 400).");
            show_problems(ui, &problems, "numerics.tvms_points");
            ui.add(Slider::new(&mut n.profile_slices, 50..=3000).text("Profile slices"))
                .on_hover_text(
                    "Slices of the involute flank in the potential-energy integrals (default 600).",
                );
            show_problems(ui, &problems, "numerics.profile_slices");
            scaled(ui, &mut n.time_step, 1e6, 0.1..=20.0, "Time step Δt [µs]", "Fixed RK4 step of the dynamics; keep ≥ 20 steps per period of the highest natural frequency (a warning says when not). Default 2.5 µs.", "numerics.time_step", &problems);
            ui.checkbox(&mut n.split_steps_at_contact, "Split steps at contact entry/exit")
                .on_hover_text("Split an integration step where a tooth pair enters or leaves contact, so the stiffness jump falls between RK4 sub-steps: the integration stays fourth order (at the default step about 350× smaller DTE error for under 10 % more time).");
            scaled(ui, &mut n.output_rate, 1e-3, 1.0..=200.0, "Output rate [kHz]", "Sampling rate of the dynamic signals (after the anti-alias filter). Spectra reach half of it.", "numerics.output_rate", &problems);
            scaled(ui, &mut n.transient_revolutions, 1.0, 0.0..=100.0, "Transient [pinion rev]", "Revolutions simulated and discarded before the record starts.", "numerics.transient_revolutions", &problems);
            scaled(ui, &mut n.analysis_revolutions, 1.0, 1.0..=200.0, "Record [pinion rev]", "Revolutions kept for signals, spectra and harmonics of each checkpoint.", "numerics.analysis_revolutions", &problems);
            if ui.button("Reset numerics").clicked() {
                *n = base.numerics.clone();
            }
        });

    if !problems.is_empty() {
        ui.separator();
        ui.label(
            RichText::new(format!(
                "{} problem(s): the plots show the last valid scenario",
                problems.len()
            ))
            .color(ERROR_COLOUR),
        );
    }
}

fn teeth(ui: &mut Ui, z: &mut u32, label: &str, tip: &str, key: &str, problems: &[Problem]) {
    ui.add(Slider::new(z, 8..=150).text(label))
        .on_hover_text(tip);
    show_problems(ui, problems, key);
}

/// A slider that shows `value × factor` (display unit) and writes back only on change, so an
/// untouched SI value never picks up rounding.
#[allow(clippy::too_many_arguments)]
fn scaled(
    ui: &mut Ui,
    value: &mut f64,
    factor: f64,
    range: std::ops::RangeInclusive<f64>,
    label: &str,
    tip: &str,
    key: &str,
    problems: &[Problem],
) {
    let mut shown = *value * factor;
    let r = ui.add(
        Slider::new(&mut shown, range)
            .text(label)
            .clamping(egui::SliderClamping::Never),
    );
    r.on_hover_text(tip);
    if shown != *value * factor {
        *value = shown / factor;
    }
    show_problems(ui, problems, key);
}

/// A logarithmic slider over a quantity that spans decades, shown in engineering notation.
fn log_value(
    ui: &mut Ui,
    value: &mut f64,
    range: std::ops::RangeInclusive<f64>,
    label: &str,
    tip: &str,
    key: &str,
    problems: &[Problem],
) {
    ui.add(
        Slider::new(value, range)
            .logarithmic(true)
            .clamping(egui::SliderClamping::Never)
            .text(label)
            .custom_formatter(|v, _| format!("{v:.3e}")),
    )
    .on_hover_text(tip);
    show_problems(ui, problems, key);
}

fn show_problems(ui: &mut Ui, problems: &[Problem], key: &str) {
    for p in problems.iter().filter(|p| p.field == key) {
        ui.label(RichText::new(format!("{p}")).color(ERROR_COLOUR).small());
    }
}
