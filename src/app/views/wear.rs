//! Wear views: depth along both flanks (checkpoints overlaid), worn vs healthy tooth outline
//! with a labelled exaggeration, and the mesh stiffness healthy vs worn (geometric and
//! loaded). All follow the wear scrubber.

use egui::{Color32, RichText, Ui};
use egui_plot::{Corner, Legend, Line, LineStyle, Plot, PlotPoints, Span, VLine};

use serde::{Deserialize, Serialize};

use super::Results;
use gearwear_core::StiffnessReport;
use gearwear_core::geometry::GearGeometry;
use gearwear_core::scenario::WornFlanks;
use gearwear_core::wear::{FlankDepth, WearCheckpoint};

const PINION: Color32 = Color32::from_rgb(0x3a, 0x8e, 0xe6);
const GEAR: Color32 = Color32::from_rgb(0xe6, 0x8a, 0x3a);
const WORN: Color32 = Color32::from_rgb(0xd0, 0x40, 0x40);
const LOST: Color32 = Color32::from_rgba_premultiplied(0x60, 0x20, 0x20, 0x40);

/// The wear view at the scrubber's checkpoint; owns its options.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct WearView {
    /// Depth exaggeration of the worn tooth outline [-].
    pub exaggeration: f64,
    /// Show the static transmission error instead of the mesh stiffness.
    pub show_te: bool,
}

impl Default for WearView {
    fn default() -> Self {
        Self {
            exaggeration: 50.0,
            show_te: false,
        }
    }
}

impl WearView {
    /// Draws the view.
    pub(super) fn ui(&mut self, ui: &mut Ui, res: &Results) {
        draw(ui, res.report, res, self);
    }
}

fn draw(ui: &mut Ui, report: &StiffnessReport, res: &Results, view: &mut WearView) {
    let Some(w) = res.wear else {
        ui.label(if res.computing {
            "Wear is being computed…"
        } else {
            "No wear result yet."
        });
        return;
    };
    if w.checkpoints.is_empty() {
        ui.label("The wear run recorded no checkpoint.");
        return;
    }
    let sel = res.checkpoint.min(w.checkpoints.len() - 1);
    let cp = &w.checkpoints[sel];
    ui.label(RichText::new(summary(cp)).strong());
    if !w.warnings.is_empty() {
        for warn in &w.warnings {
            ui.label(
                RichText::new(format!("warning: {warn}"))
                    .color(Color32::from_rgb(0xd0, 0x90, 0x20)),
            );
        }
    }
    ui.separator();
    let width = ui.available_width();
    egui::Panel::left("wear_depth_view")
        .resizable(true)
        .default_size(width * 0.48)
        .size_range(200.0..=width * 0.7)
        .show(ui, |ui| {
            let h = (ui.available_height() - 40.0) / 2.0;
            depth_plot(
                ui,
                "Pinion flank",
                "wear_depth_pinion",
                PINION,
                &report.pair.pinion,
                &w.checkpoints,
                sel,
                |c| &c.pinion,
                h,
            );
            depth_plot(
                ui,
                "Gear flank",
                "wear_depth_gear",
                GEAR,
                &report.pair.gear,
                &w.checkpoints,
                sel,
                |c| &c.gear,
                h,
            );
        });
    egui::CentralPanel::default().show(ui, |ui| {
        let h = (ui.available_height() - 70.0) / 2.0;
        // caption and slider on lines of their own, so both fit a narrow column (a row wider
        // than the column widens it for the plots below, which then run under the next view)
        ui.label("Worn (red) vs healthy teeth");
        ui.add(
            egui::Slider::new(&mut view.exaggeration, 1.0..=500.0)
                .logarithmic(true)
                .text("× depth"),
        )
        .on_hover_text("Exaggeration of the wear depth in the tooth outlines");
        let flanks = res
            .wear_scenario
            .map_or(WornFlanks::Loaded, |s| s.wear.flanks);
        outline_plot(ui, report, cp, (view.exaggeration, flanks), h);
        ui.horizontal_wrapped(|ui| {
            ui.selectable_value(&mut view.show_te, false, "Mesh stiffness");
            ui.selectable_value(&mut view.show_te, true, "Static transmission error");
        });
        if view.show_te {
            te_plot(ui, &w.checkpoints[0], cp, h);
        } else {
            tvms_plot(ui, &w.checkpoints[0], cp, h);
        }
    });
}

fn summary(cp: &WearCheckpoint) -> String {
    let shift =
        |s: Option<f64>| s.map_or("–".to_string(), |v| format!("{:+.3}°", v.to_degrees()));
    format!(
        "N = {} rev: max wear pinion {:.2} µm at r = {:.2} mm, gear {:.2} µm at r = {:.2} mm · mean k_m: beam {:.3e}, tangent {:.3e}, effective {:.3e} N/m · static TE p-p {:.2} µm · a pair unloaded at {:.0} % of positions · load-sharing start/end shift {} / {}",
        super::readable(cp.revolutions),
        cp.pinion.max_depth_m * 1e6,
        cp.pinion.max_at_radius_m * 1e3,
        cp.gear.max_depth_m * 1e6,
        cp.gear.max_at_radius_m * 1e3,
        cp.geometric.summary.mean,
        cp.loaded.tangent.mean,
        cp.loaded.effective.mean,
        cp.loaded.transmission_error_ptp_m * 1e6,
        100.0 * cp.loaded.unloaded_fraction,
        shift(cp.loaded.double_start_shift_rad),
        shift(cp.loaded.double_end_shift_rad),
    )
}

#[allow(clippy::too_many_arguments)]
fn depth_plot(
    ui: &mut Ui,
    title: &str,
    id: &str,
    colour: Color32,
    gear: &GearGeometry,
    cps: &[WearCheckpoint],
    sel: usize,
    flank: fn(&WearCheckpoint) -> &FlankDepth,
    height: f32,
) {
    ui.label(format!(
        "{title}: wear depth, checkpoints 0 to {sel} (bold: selected)"
    ));
    let pitch = gear.pitch_radius * 1e3;
    Plot::new(id)
        .x_grid_spacer(super::nice_grid())
        .x_axis_formatter(super::tick_label)
        .height(height.max(120.0))
        .legend(Legend::default().position(Corner::RightTop))
        .width(ui.available_width())
        .x_axis_label("flank radius r [mm], root to tip")
        .y_axis_label("wear depth h [µm]")
        .include_y(0.0)
        .label_formatter(|h| super::hover(h, "r", "mm", "h", 1.0, "µm"))
        .show(ui, |p| {
            p.vline(
                VLine::new("pitch circle", pitch)
                    .style(LineStyle::dashed_loose())
                    .color(Color32::GRAY),
            );
            for (i, cp) in cps.iter().enumerate().take(sel + 1) {
                let f = flank(cp);
                let pts: Vec<[f64; 2]> = f
                    .radius_m
                    .iter()
                    .zip(&f.depth_m)
                    .map(|(r, h)| [r * 1e3, h * 1e6])
                    .collect();
                let strength = 0.25 + 0.75 * (i as f32 + 1.0) / (sel as f32 + 1.0);
                if i == sel {
                    let name = format!("N = {} rev", super::readable(cp.revolutions));
                    p.line(
                        Line::new(name, PlotPoints::from(pts))
                            .color(colour)
                            .width(2.5),
                    );
                } else {
                    // earlier checkpoints: faded, without legend entries
                    p.line(
                        Line::new("", PlotPoints::from(pts))
                            .color(colour.gamma_multiply(strength * 0.7))
                            .width(1.0),
                    );
                }
            }
        });
}

fn outline_plot(
    ui: &mut Ui,
    report: &StiffnessReport,
    cp: &WearCheckpoint,
    (factor, flanks): (f64, WornFlanks),
    height: f32,
) {
    let pair = &report.pair;
    let m = pair.pinion.module;
    // each tooth in its own frame, height measured from its root circle, side by side
    let place = |g: &GearGeometry, pts: Vec<[f64; 2]>, dx: f64| -> Vec<[f64; 2]> {
        pts.into_iter()
            .map(|p| [(p[0] + dx) * 1e3, (p[1] - g.root_radius) * 1e3])
            .collect()
    };
    let wp = cp.pinion.as_flank_wear();
    let wg = cp.gear.as_flank_wear();

    let healthy_p = place(&pair.pinion, pair.pinion.tooth_outline(60, None), -1.6 * m);
    let worn_p = place(
        &pair.pinion,
        pair.pinion.tooth_outline(60, Some((&wp, factor, flanks))),
        -1.6 * m,
    );
    let healthy_g = place(&pair.gear, pair.gear.tooth_outline(60, None), 1.6 * m);
    let worn_g = place(
        &pair.gear,
        pair.gear.tooth_outline(60, Some((&wg, factor, flanks))),
        1.6 * m,
    );
    Plot::new("worn_outline")
        .x_grid_spacer(super::nice_grid())
        .x_axis_formatter(super::tick_label)
        .height(height.max(120.0))
        .data_aspect(1.0)
        .legend(Legend::default().position(Corner::LeftTop))
        .width(ui.available_width())
        .x_axis_label(format!(
            "pinion | gear tooth [mm] · loaded flank right · wear × {factor:.0}"
        ))
        .y_axis_label("height above root circle [mm]")
        .label_formatter(|h| super::hover(h, "x", "mm", "y", 1.0, "mm"))
        .show(ui, |p| {
            p.line(
                Line::new("healthy pinion", PlotPoints::from(healthy_p))
                    .color(PINION)
                    .width(1.2),
            );
            p.line(
                Line::new("healthy gear", PlotPoints::from(healthy_g))
                    .color(GEAR)
                    .width(1.2),
            );
            p.line(
                Line::new(format!("worn (× {factor:.0})"), PlotPoints::from(worn_p))
                    .color(WORN)
                    .width(1.8),
            );
            p.line(
                Line::new(format!("worn (× {factor:.0})"), PlotPoints::from(worn_g))
                    .color(WORN)
                    .width(1.8),
            );
        });
}

fn tvms_plot(ui: &mut Ui, healthy: &WearCheckpoint, cp: &WearCheckpoint, height: f32) {
    let t = healthy.geometric.period_rad.to_degrees();
    let series = |k: &[f64], angle: &[f64]| -> Vec<[f64; 2]> {
        (0..2)
            .flat_map(|p| {
                angle
                    .iter()
                    .zip(k)
                    .map(move |(a, k)| [a.to_degrees() + p as f64 * t, k * 1e-8])
            })
            .collect()
    };
    Plot::new("wear_tvms")
        .x_grid_spacer(super::nice_grid())
        .x_axis_formatter(super::tick_label)
        .height(height.max(120.0))
        .width(ui.available_width())
        .legend(Legend::default().position(Corner::RightBottom))
        .x_axis_label("pinion angle θ [°]")
        .y_axis_label("mesh stiffness [10⁸ N/m]")
        .include_y(0.0)
        .label_formatter(|h| super::hover(h, "θ", "°", "k", 1e8, "N/m"))
        .show(ui, |p| {
            p.line(
                Line::new(
                    "healthy",
                    PlotPoints::from(series(
                        &healthy.geometric.k_n_per_m,
                        &healthy.geometric.angle_rad,
                    )),
                )
                .color(Color32::GRAY)
                .width(1.5),
            );
            p.line(
                Line::new(
                    "worn: beam stiffness k_m",
                    PlotPoints::from(series(&cp.geometric.k_n_per_m, &cp.geometric.angle_rad)),
                )
                .color(PINION)
                .style(LineStyle::dashed_dense())
                .width(1.5),
            );
            // where a pair in geometric contact carries no load
            let c = &cp.contact;
            let step = t / c.angle_rad.len().max(1) as f64;
            for period in 0..2 {
                let mut i = 0;
                while i < c.loaded_pairs.len() {
                    if c.loaded_pairs[i] < c.pairs_in_contact[i] {
                        let start = i;
                        while i < c.loaded_pairs.len() && c.loaded_pairs[i] < c.pairs_in_contact[i]
                        {
                            i += 1;
                        }
                        let a = c.angle_rad[start].to_degrees() + period as f64 * t;
                        p.span(
                            Span::new("a pair out of contact", a..=a + (i - start) as f64 * step)
                                .fill(LOST),
                        );
                    }
                    i += 1;
                }
            }
            p.line(
                Line::new(
                    "worn: tangent Σk_j of the loaded pairs",
                    PlotPoints::from(series(&c.tangent_stiffness_n_per_m, &c.angle_rad)),
                )
                .color(WORN)
                .width(2.0),
            );
            p.line(
                Line::new(
                    "worn: effective F/(δ − min e_j)",
                    PlotPoints::from(series(&c.effective_stiffness_n_per_m, &c.angle_rad)),
                )
                .color(GEAR)
                .width(1.5),
            );
        });
}

fn te_plot(ui: &mut Ui, healthy: &WearCheckpoint, cp: &WearCheckpoint, height: f32) {
    let t = healthy.contact.period_rad.to_degrees();
    let series = |c: &gearwear_core::contact::ContactAnalysis| -> Vec<[f64; 2]> {
        (0..2)
            .flat_map(|p| {
                c.angle_rad
                    .iter()
                    .zip(&c.transmission_error_m)
                    .map(move |(a, d)| [a.to_degrees() + p as f64 * t, d * 1e6])
            })
            .collect()
    };
    Plot::new("wear_te")
        .x_grid_spacer(super::nice_grid())
        .x_axis_formatter(super::tick_label)
        .height(height.max(120.0))
        .width(ui.available_width())
        .legend(Legend::default().position(Corner::RightBottom))
        .x_axis_label("pinion angle θ [°]")
        .y_axis_label("static transmission error δ [µm]")
        .include_y(0.0)
        .label_formatter(|h| super::hover(h, "θ", "°", "δ", 1.0, "µm"))
        .show(ui, |p| {
            p.line(
                Line::new("healthy", PlotPoints::from(series(&healthy.contact)))
                    .color(Color32::GRAY)
                    .width(1.5),
            );
            p.line(
                Line::new("worn", PlotPoints::from(series(&cp.contact)))
                    .color(WORN)
                    .width(2.0),
            );
        });
}
