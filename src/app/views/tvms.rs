//! Time-varying mesh stiffness: k_m(θ) over several mesh periods with the double-contact
//! zones shaded and the ISO 6336 reference, or the stacked compliance components of one pair.

use super::ShowLegend as _;
use egui::{Color32, Ui};
use egui_plot::{Corner, FilledArea, HLine, Line, LineStyle, PlotPoints, Span};

use serde::{Deserialize, Serialize};

use super::super::TvmsMode;
use super::Results;
use gearwear_core::StiffnessReport;

/// One stacked layer: name, colour, and its compliance [m/N] of a pair.
type Layer = (
    &'static str,
    Color32,
    fn(&gearwear_core::stiffness::PairCompliance) -> f64,
);

const ZONE: Color32 = Color32::from_rgba_premultiplied(0x40, 0x40, 0x90, 0x48);

/// The geometry & stiffness view: the meshing profiles with the path of contact and the
/// geometry table beside the mesh stiffness (or the stacked pair compliances); owns its
/// options.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct StiffnessView {
    /// What the stiffness plot shows.
    pub tvms_mode: TvmsMode,
    /// Mesh periods shown.
    pub periods: u32,
    /// Draw the ISO 6336 c_γα·b reference line.
    pub show_iso: bool,
}

impl Default for StiffnessView {
    fn default() -> Self {
        Self {
            tvms_mode: TvmsMode::Mesh,
            periods: 3,
            show_iso: true,
        }
    }
}

impl StiffnessView {
    /// Draws the view.
    pub(super) fn ui(&mut self, ui: &mut Ui, res: &Results) {
        let report = res.report;
        ui.label(egui::RichText::new(super::summary_text(report)).strong());
        ui.separator();
        let width = ui.available_width();
        super::view_panel("profile_view", width)
            .resizable(true)
            .default_size((width * 0.4).max(220.0))
            .size_range(180.0..=width * 0.7)
            .show(ui, |ui| {
                let size = ui.available_size();
                super::profile::ui(ui, report, res.profile, size);
                ui.add_space(6.0);
                egui::ScrollArea::vertical().show(ui, |ui| super::profile::table(ui, report));
            });
        egui::CentralPanel::default().show(ui, |ui| {
            plots(ui, report, self, res.reference);
        });
    }
}

fn plots(
    ui: &mut Ui,
    r: &StiffnessReport,
    view: &mut StiffnessView,
    reference: Option<&super::super::compare::Reference>,
) {
    ui.horizontal_wrapped(|ui| {
        ui.selectable_value(&mut view.tvms_mode, TvmsMode::Mesh, "Mesh stiffness k_m(θ)");
        ui.selectable_value(
            &mut view.tvms_mode,
            TvmsMode::Components,
            "Pair components (stacked)",
        );
        // offered with faulty teeth only (every pair alike otherwise)
        let faulty = r.by_tooth.is_some();
        if faulty {
            ui.selectable_value(&mut view.tvms_mode, TvmsMode::ByTooth, "Hunting period")
                .on_hover_text("The mesh stiffness over the hunting period, every tooth pair once, the faulty teeth's cycles marked");
        }
        if !faulty && view.tvms_mode == TvmsMode::ByTooth {
            view.tvms_mode = TvmsMode::Mesh;
        }
    });
    // the mesh plot's settings on a row of their own (one row with the modes ran past a
    // narrow column and widened the plot beyond the window)
    ui.horizontal_wrapped(|ui| {
        if view.tvms_mode == TvmsMode::Mesh {
            // a short slider: the row fits a narrow column with its label
            ui.scope(|ui| {
                ui.spacing_mut().slider_width = 70.0;
                ui.add(egui::Slider::new(&mut view.periods, 1..=5).text("periods"));
            });
            ui.checkbox(&mut view.show_iso, "ISO 6336 c_γα·b");
        }
    });
    match view.tvms_mode {
        TvmsMode::Mesh => mesh(ui, r, view, reference),
        TvmsMode::Components => components(ui, r),
        TvmsMode::ByTooth => {
            if let Some(b) = &r.by_tooth {
                by_tooth_plot(ui, "tvms_by_tooth", b, None, r.mesh.period_rad, None);
            }
        }
    }
}

/// The mesh stiffness tooth by tooth over the hunting period against the mesh cycle, each
/// faulty tooth's entries marked; with `healthy`, that curve drawn grey beneath (`height`
/// None: the space left).
pub(super) fn by_tooth_plot(
    ui: &mut Ui,
    id: &str,
    b: &gearwear_core::stiffness::faults::ToothByTooth,
    healthy: Option<(&str, &gearwear_core::stiffness::faults::ToothByTooth)>,
    period_rad: f64,
    height: Option<f32>,
) {
    let pts = |t: &gearwear_core::stiffness::faults::ToothByTooth| -> Vec<[f64; 2]> {
        t.angle_rad
            .iter()
            .zip(&t.k_n_per_m)
            .map(|(a, k)| [a / period_rad, k * 1e-8])
            .collect()
    };
    let mut plot = super::plot(id)
        .x_grid_spacer(super::nice_grid())
        .width(ui.available_width())
        .x_axis_label(format!(
            "mesh cycle  (hunting period: {} cycles, every tooth pair once)",
            b.cycles
        ))
        .y_axis_label("mesh stiffness k_m [10⁸ N/m]")
        .include_y(0.0)
        .label_formatter(|h| super::hover(h, "cycle", "", "k", 1e8, "N/m"));
    if let Some(h) = height {
        plot = plot.height(h.max(120.0));
    }
    plot.show_legend(ui, id, super::legend().position(Corner::RightBottom), |p| {
        if let Some((name, h)) = healthy {
            p.line(
                Line::new(name.to_string(), PlotPoints::from(pts(h)))
                    .color(Color32::GRAY)
                    .width(1.2),
            );
        }
        p.line(
            Line::new("k_m tooth by tooth", PlotPoints::from(pts(b)))
                .width(1.5)
                .color(Color32::from_rgb(0x3a, 0x8e, 0xe6)),
        );
        for (c, member, tooth) in &b.faulty_entries {
            p.vline(
                egui_plot::VLine::new(
                    format!("faulty {} tooth {tooth} enters", member.name()),
                    f64::from(*c),
                )
                .color(Color32::from_rgb(0xe0, 0x20, 0x60))
                .style(LineStyle::dashed_loose())
                .width(1.2),
            );
        }
    });
}

/// k_m(θ) over `view.periods` mesh periods of `m` [°, 10⁸ N/m].
fn mesh_points(m: &gearwear_core::stiffness::MeshStiffness, periods: usize) -> Vec<[f64; 2]> {
    let t_deg = m.period_rad.to_degrees();
    let mut pts = Vec::with_capacity(m.angle_rad.len() * periods);
    for p in 0..periods {
        for (a, k) in m.angle_rad.iter().zip(&m.k_n_per_m) {
            pts.push([a.to_degrees() + p as f64 * t_deg, k * 1e-8]);
        }
    }
    pts
}

fn mesh(
    ui: &mut Ui,
    r: &StiffnessReport,
    view: &StiffnessView,
    reference: Option<&super::super::compare::Reference>,
) {
    let m = &r.mesh;
    let t_deg = m.period_rad.to_degrees();
    let eps = m.contact_ratio;
    let periods = view.periods.max(1) as usize;
    let pts = mesh_points(m, periods);
    let iso = r.iso.c_gamma_alpha_n_per_m * 1e-8;
    let mean = m.summary.mean * 1e-8;
    // the zones' name as wide as they are drawn (egui_plot cuts a span's name to "d...")
    let zone = zone_label((eps - 1.0) / periods as f64, ui.available_width());
    super::plot("tvms_plot")
        .x_grid_spacer(super::nice_grid())
        .width(ui.available_width())
        .x_axis_label("pinion angle θ [°]  (from the start of contact of a pair)")
        .y_axis_label("mesh stiffness k_m [10⁸ N/m]")
        .include_y(0.0)
        .include_y(m.summary.double_max * 1.15e-8)
        .label_formatter(|h| super::hover(h, "θ", "°", "k", 1e8, "N/m"))
        .show_legend(
            ui,
            "tvms_plot",
            super::legend().position(Corner::RightBottom),
            |p| {
                for k in 0..periods {
                    let a = k as f64 * t_deg;
                    p.span(Span::new(zone, a..=a + (eps - 1.0) * t_deg).fill(ZONE));
                }
                p.line(
                    Line::new("k_m (potential energy)", PlotPoints::from(pts))
                        .width(2.0)
                        .color(Color32::from_rgb(0x3a, 0x8e, 0xe6)),
                );
                if let Some(rf) = reference {
                    // the reference over the same angle range (its own mesh period)
                    let theirs = &rf.report.mesh;
                    let span = periods as f64 * t_deg;
                    let n = (span / theirs.period_rad.to_degrees()).ceil().max(1.0) as usize;
                    let pts: Vec<[f64; 2]> = mesh_points(theirs, n)
                        .into_iter()
                        .filter(|q| q[0] <= span)
                        .collect();
                    p.line(
                        Line::new(rf.label(), PlotPoints::from(pts))
                            .width(2.0)
                            .style(LineStyle::dashed_dense())
                            .color(super::REFERENCE),
                    );
                }
                p.hline(
                    HLine::new("mean", mean)
                        .style(LineStyle::dashed_loose())
                        .color(Color32::GRAY),
                );
                if view.show_iso {
                    p.hline(
                        HLine::new("ISO 6336-1 c_γα·b", iso)
                            .color(Color32::from_rgb(0xd0, 0x50, 0x50))
                            .width(1.5),
                    );
                }
            },
        );
}

fn components(ui: &mut Ui, r: &StiffnessReport) {
    let e = &r.mesh.engagement;
    let t_deg = r.mesh.period_rad.to_degrees();
    let eps = r.mesh.contact_ratio;
    let x: Vec<f64> = e.angle_rad.iter().map(|a| a.to_degrees()).collect();
    // cumulative compliance [nm/N = 1e-9 m/N]: Hertz, bending, shear, axial, foundation (both teeth)
    let layers: [Layer; 5] = [
        ("Hertz", Color32::from_rgb(0x9b, 0x59, 0xb6), |c| c.hertz),
        ("bending", Color32::from_rgb(0x3a, 0x8e, 0xe6), |c| {
            c.pinion.beam.bending + c.gear.beam.bending
        }),
        ("shear", Color32::from_rgb(0x2e, 0xb8, 0x72), |c| {
            c.pinion.beam.shear + c.gear.beam.shear
        }),
        ("axial", Color32::from_rgb(0xf1, 0xc4, 0x0f), |c| {
            c.pinion.beam.axial + c.gear.beam.axial
        }),
        (
            "fillet foundation",
            Color32::from_rgb(0xe6, 0x7e, 0x22),
            |c| c.pinion.foundation + c.gear.foundation,
        ),
    ];
    let mut lower = vec![0.0; x.len()];
    let text_colour = ui.visuals().strong_text_color();
    let plot_width = ui.available_width();
    super::plot("components_plot")
        .x_grid_spacer(super::nice_grid())
        .width(ui.available_width())
        .x_axis_label("pinion angle from the pair's start of contact [°]")
        .y_axis_label("pair compliance 1/k_j [nm/N] (stacked, in series)")
        .include_y(0.0)
        .label_formatter(|h| super::hover(h, "θ", "°", "1/k", 1e-9, "m/N"))
        .show_legend(
            ui,
            "components_plot",
            super::legend().position(Corner::LeftTop),
            |p| {
                let zone = zone_label((eps - 1.0) / eps, plot_width);
                p.span(Span::new(zone, 0.0..=(eps - 1.0) * t_deg).fill(ZONE));
                p.span(Span::new(zone, t_deg..=eps * t_deg).fill(ZONE));
                for (name, colour, f) in layers {
                    let upper: Vec<f64> = lower
                        .iter()
                        .zip(&e.compliance)
                        .map(|(l, c)| l + f(c) * 1e9)
                        .collect();
                    p.add(
                        FilledArea::new(name, &x, &lower, &upper)
                            .fill_color(colour.gamma_multiply(0.6))
                            .stroke(egui::Stroke::new(1.0, colour)),
                    );
                    lower = upper;
                }
                let total: Vec<[f64; 2]> = x.iter().zip(&lower).map(|(&a, &b)| [a, b]).collect();
                p.line(
                    Line::new("total 1/k_j", PlotPoints::from(total))
                        .color(text_colour)
                        .width(1.5),
                );
            },
        );
}

/// The double-contact zones' name for a zone `share` of a plot `width` px wide: in full where
/// it fits (about 100 px with the y axis taken off), shorter where it does not.
fn zone_label(share: f64, width: f32) -> &'static str {
    let px = share * f64::from((width - 70.0).max(0.0));
    if px >= 100.0 {
        "double contact"
    } else if px >= 50.0 {
        "2 pairs"
    } else {
        "2"
    }
}
