//! Pinion and gear tooth outlines meshing at the pitch point, with the line of action.

use egui::{Color32, Ui};
use egui_plot::{Line, LineStyle, PlotPoints, Points};

use gearwear_core::StiffnessReport;

/// The outlines the Geometry view draws, in metres: built once with the stiffness report (the
/// app keeps it beside the report), not in `ui` every frame.
#[derive(Debug, Clone, Default)]
pub struct ProfileDrawing {
    /// The whole pinion, tooth 0 on +y through the pitch point.
    pinion: Vec<[f64; 2]>,
    /// The whole gear above it, a tooth space facing the pinion's tooth 0.
    gear: Vec<[f64; 2]>,
    /// The relief on the teeth next to the pitch point, exaggerated: (legend, outline).
    relief_lines: Vec<(String, Vec<[f64; 2]>)>,
    /// The faulty teeth: (legend, outline).
    fault_lines: Vec<(String, Vec<[f64; 2]>)>,
    /// The root cracks, each a line on its tooth: (legend, [start, end]).
    crack_lines: Vec<(String, Vec<[f64; 2]>)>,
}

impl ProfileDrawing {
    /// The outlines of `r`'s pair, relief and faulty teeth.
    pub fn of(r: &StiffnessReport) -> Self {
        let pair = &r.pair;
        let a = pair.centre_distance;
        let pinion = pair.pinion.gear_outline(24, [0.0, 0.0], 0.0);
        let gear_rotation = gear_rotation(r);
        let gear = pair.gear.gear_outline(24, [0.0, a], gear_rotation);
        // the relief drawn on the teeth next to the pitch point, exaggerated to a fifth of a
        // module
        let mut relief_lines = Vec::new();
        if !r.relief.is_none() {
            for (g, rel, centre, rot) in [
                (&pair.pinion, &r.relief.pinion, [0.0, 0.0], 0.0),
                (&pair.gear, &r.relief.gear, [0.0, a], gear_rotation),
            ] {
                let depth = rel.as_flank_depth(g, 80);
                let max = depth.depth_m.iter().fold(0.0f64, |m, &d| m.max(d));
                if max <= 0.0 {
                    continue;
                }
                let factor = (0.2 * g.module / max).round().max(1.0);
                let z = g.teeth;
                for k in [z - 1, 0, 1] {
                    relief_lines.push((
                        format!("relief × {factor:.0}"),
                        g.placed_tooth(
                            40,
                            Some((&depth, factor, gearwear_core::scenario::WornFlanks::Both)),
                            centre,
                            rot,
                            k,
                        ),
                    ));
                }
            }
        }
        let fault_lines = r
            .faulty_teeth
            .iter()
            .map(|&(member, k, kind)| {
                let (g, centre, rot, name) = match member {
                    gearwear_core::geometry::Member::Pinion => {
                        (&pair.pinion, [0.0, 0.0], 0.0, "pinion")
                    }
                    gearwear_core::geometry::Member::Gear => {
                        (&pair.gear, [0.0, a], gear_rotation, "gear")
                    }
                };
                (
                    format!("{kind}: {name} tooth {k}"),
                    g.placed_tooth(40, None, centre, rot, k),
                )
            })
            .collect();
        let crack_lines = r
            .cracks
            .iter()
            .map(|&(member, k, line)| {
                let (g, centre, rot) = match member {
                    gearwear_core::geometry::Member::Pinion => (&pair.pinion, [0.0, 0.0], 0.0),
                    gearwear_core::geometry::Member::Gear => (&pair.gear, [0.0, a], gear_rotation),
                };
                (
                    format!("root crack: {} tooth {k}", member.name()),
                    g.placed_points(&line, centre, rot, k),
                )
            })
            .collect();
        Self {
            pinion,
            gear,
            relief_lines,
            fault_lines,
            crack_lines,
        }
    }
}

/// The colour of a crack: the text colour (black or white with the theme), apart from the
/// teeth's colours and the faulty tooth's.
fn crack_colour(ui: &Ui) -> Color32 {
    ui.visuals().strong_text_color()
}

/// The gear's rotation in the drawing: a tooth space facing the pinion's tooth 0 [rad].
fn gear_rotation(r: &StiffnessReport) -> f64 {
    std::f64::consts::PI + std::f64::consts::PI / f64::from(r.pair.gear.teeth)
}

pub(super) fn ui(ui: &mut Ui, r: &StiffnessReport, d: &ProfileDrawing, size: egui::Vec2) {
    ui.horizontal_wrapped(|ui| {
        ui.label("Teeth at the pitch point:");
        ui.colored_label(Color32::from_rgb(0x3a, 0x8e, 0xe6), "pinion");
        ui.colored_label(Color32::from_rgb(0xe6, 0x8a, 0x3a), "gear");
        ui.colored_label(Color32::from_rgb(0x30, 0xb0, 0x60), "path of contact A–D");
        if !r.relief.is_none() {
            ui.colored_label(
                Color32::from_rgb(0xd0, 0x40, 0x40),
                "relief (dashed, exaggerated)",
            );
        }
        if !r.faulty_teeth.is_empty() {
            ui.colored_label(Color32::from_rgb(0xe0, 0x20, 0x60), "faulty teeth (bold)");
        }
        if !r.cracks.is_empty() {
            ui.colored_label(crack_colour(ui), "root cracks (to scale)");
        }
    });
    let pair = &r.pair;
    let a = pair.centre_distance;
    let mm = |p: [f64; 2]| [p[0] * 1e3, p[1] * 1e3];
    let (pin, gear, relief_lines, fault_lines) =
        (&d.pinion, &d.gear, &d.relief_lines, &d.fault_lines);
    // Line of action through the pitch point, tangent to both base circles.
    let a0 = pair.working_pressure_angle;
    let rp1 = pair.pinion.working_pitch_radius;
    let dir = [-a0.cos(), a0.sin()];
    let n1 = [
        pair.pinion.base_radius * a0.sin(),
        pair.pinion.base_radius * a0.cos(),
    ];
    let at = |s: f64| [n1[0] + dir[0] * s, n1[1] + dir[1] * s];
    let loa = &pair.loa;
    let circle = |c: [f64; 2], r: f64| -> Vec<[f64; 2]> {
        (0..=180)
            .map(|i| {
                let t = i as f64 / 180.0 * std::f64::consts::TAU;
                mm([c[0] + r * t.cos(), c[1] + r * t.sin()])
            })
            .collect()
    };
    let crack_colour = crack_colour(ui);
    let pinion_colour = Color32::from_rgb(0x3a, 0x8e, 0xe6);
    let gear_colour = Color32::from_rgb(0xe6, 0x8a, 0x3a);
    // Default view: the mesh region.
    let half = pair.pinion.module * 1e3 * 5.0;
    let side = size.x.min(size.y * 0.62).max(150.0);
    // The id follows the pair size, so the view re-centres when the geometry changes.
    let key = (
        pair.pinion.teeth,
        pair.gear.teeth,
        (pair.pinion.module * 1e7).round() as i64,
    );
    super::plot(("profile_plot", key))
        .x_grid_spacer(super::nice_grid())
        .data_aspect(1.0)
        .width(size.x)
        .height(side)
        .x_axis_label("x [mm]")
        .y_axis_label("y [mm]")
        .label_formatter(|h| super::hover(h, "x", "mm", "y", 1.0, "mm"))
        .default_x_bounds(-half, half)
        .default_y_bounds(rp1 * 1e3 - half, rp1 * 1e3 + half)
        .show(ui, |p| {
            p.line(
                Line::new(
                    "pinion",
                    PlotPoints::from(pin.iter().map(|&q| mm(q)).collect::<Vec<_>>()),
                )
                .color(pinion_colour)
                .width(1.5),
            );
            p.line(
                Line::new(
                    "gear",
                    PlotPoints::from(gear.iter().map(|&q| mm(q)).collect::<Vec<_>>()),
                )
                .color(gear_colour)
                .width(1.5),
            );
            for (name, pts) in relief_lines {
                p.line(
                    Line::new(
                        name.clone(),
                        PlotPoints::from(pts.iter().map(|&q| mm(q)).collect::<Vec<_>>()),
                    )
                    .color(Color32::from_rgb(0xd0, 0x40, 0x40))
                    .style(LineStyle::dashed_dense())
                    .width(1.2),
                );
            }
            for (name, pts) in &d.crack_lines {
                p.line(
                    Line::new(
                        name.clone(),
                        PlotPoints::from(pts.iter().map(|&q| mm(q)).collect::<Vec<_>>()),
                    )
                    .color(crack_colour)
                    .width(3.0),
                );
            }
            for (name, pts) in fault_lines {
                p.line(
                    Line::new(
                        name.clone(),
                        PlotPoints::from(pts.iter().map(|&q| mm(q)).collect::<Vec<_>>()),
                    )
                    .color(Color32::from_rgb(0xe0, 0x20, 0x60))
                    .width(3.5),
                );
            }
            p.line(
                Line::new("pitch circles", PlotPoints::from(circle([0.0, 0.0], rp1)))
                    .color(Color32::GRAY)
                    .style(LineStyle::dashed_dense())
                    .width(0.7),
            );
            p.line(
                Line::new(
                    "pitch circles",
                    PlotPoints::from(circle([0.0, a], pair.gear.working_pitch_radius)),
                )
                .color(Color32::GRAY)
                .style(LineStyle::dashed_dense())
                .width(0.7),
            );
            p.line(
                Line::new(
                    "line of action N1–N2",
                    PlotPoints::from(vec![mm(at(0.0)), mm(at(loa.n1n2))]),
                )
                .color(Color32::from_gray(150))
                .width(0.8),
            );
            p.line(
                Line::new(
                    "path of contact A–D",
                    PlotPoints::from(vec![mm(at(loa.start)), mm(at(loa.end))]),
                )
                .color(Color32::from_rgb(0x30, 0xb0, 0x60))
                .width(3.0),
            );
            p.points(
                Points::new(
                    "A, B, P, C, D",
                    PlotPoints::from(
                        [
                            loa.start,
                            loa.single_start,
                            loa.pitch,
                            loa.single_end,
                            loa.end,
                        ]
                        .iter()
                        .map(|&s| mm(at(s)))
                        .collect::<Vec<_>>(),
                    ),
                )
                .radius(3.0)
                .color(Color32::from_rgb(0x30, 0xb0, 0x60)),
            );
        });
}

/// Geometry table of both gears and the path of contact.
pub(super) fn table(ui: &mut Ui, r: &StiffnessReport) {
    let p = &r.pair;
    let row = |ui: &mut Ui, name: &str, a: String, b: String| {
        ui.label(name);
        ui.label(a);
        ui.label(b);
        ui.end_row();
    };
    let mm = |v: f64| format!("{:.3}", v * 1e3);
    egui::Grid::new("geometry_table")
        .striped(true)
        .num_columns(3)
        .show(ui, |ui| {
            ui.strong("radius [mm]");
            ui.strong("pinion");
            ui.strong("gear");
            ui.end_row();
            row(
                ui,
                "reference r",
                mm(p.pinion.pitch_radius),
                mm(p.gear.pitch_radius),
            );
            row(
                ui,
                "working pitch r_w",
                mm(p.pinion.working_pitch_radius),
                mm(p.gear.working_pitch_radius),
            );
            row(
                ui,
                "base r_b",
                mm(p.pinion.base_radius),
                mm(p.gear.base_radius),
            );
            row(
                ui,
                "tip r_a",
                mm(p.pinion.tip_radius),
                mm(p.gear.tip_radius),
            );
            row(
                ui,
                "root r_f",
                mm(p.pinion.root_radius),
                mm(p.gear.root_radius),
            );
            row(
                ui,
                "bore r_int",
                mm(p.pinion.bore_radius),
                mm(p.gear.bore_radius),
            );
            row(
                ui,
                "root half angle θ_f [rad]",
                format!("{:.4}", p.pinion.root_half_angle),
                format!("{:.4}", p.gear.root_half_angle),
            );
        });
    let l = &p.loa;
    ui.label(format!(
        "contact ratio ε = {:.4}; working pressure angle α_w = {:.3}°, centre distance a_w = {} mm (x1 = {}, x2 = {}); path of contact A–D = {} mm, base pitch p_b = {} mm; single contact B–C from {} to {} mm after A",
        p.contact_ratio,
        p.working_pressure_angle.to_degrees(),
        mm(p.centre_distance),
        p.pinion.profile_shift,
        p.gear.profile_shift,
        mm(l.end - l.start),
        mm(l.base_pitch),
        mm(l.single_start - l.start),
        mm(l.single_end - l.start)
    ));
}
