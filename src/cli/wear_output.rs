//! `gearwear wear`'s output of a wear result, as JSON and as a table: written once for the
//! one-pair command (`wear`) and a train's stages (`train`).

use serde_json::json;

use gearwear_core::scenario::Scenario;

/// A flank's depths as JSON.
fn flank_json(f: &gearwear_core::wear::FlankDepth) -> serde_json::Value {
    json!({
        "position": f.roll,
        "position_kind": "roll parameter t = tan(pressure angle at the point), root to tip",
        "radius_m": f.radius_m,
        "depth_m": f.depth_m,
        "max_depth_m": f.max_depth_m,
        "max_at": f.max_at_roll,
        "max_at_radius_m": f.max_at_radius_m,
    })
}

pub(super) fn wear_json(r: &gearwear_core::wear::WearResult) -> String {
    let cps: Vec<_> = r
        .checkpoints
        .iter()
        .map(|c| {
            let mut cp = json!({
                "revolutions": c.revolutions,
                "steps": c.steps,
                "pinion": flank_json(&c.pinion),
                "gear": flank_json(&c.gear),
                "tvms_summary": {
                    "geometric": c.geometric.summary,
                    "loaded_tangent": c.loaded.tangent,
                    "loaded_effective": c.loaded.effective,
                    "force_over_te_mean": c.loaded.force_over_te_mean,
                    "unloaded_fraction": c.loaded.unloaded_fraction,
                    "transmission_error": {
                        "mean_m": c.loaded.mean_transmission_error_m,
                        "ptp_m": c.loaded.transmission_error_ptp_m,
                    },
                    "double_start_shift_rad": c.loaded.double_start_shift_rad,
                    "double_end_shift_rad": c.loaded.double_end_shift_rad,
                },
            });
            if !c.teeth.is_empty() {
                let deepest = |m: gearwear_core::geometry::Member| {
                    let (h, tooth) = c.deepest(m);
                    json!({ "depth_m": h, "tooth": tooth })
                };
                cp["deepest_m"] = json!({
                    "pinion": deepest(gearwear_core::geometry::Member::Pinion),
                    "gear": deepest(gearwear_core::geometry::Member::Gear),
                });
                cp["teeth"] = json!({
                    "position_kind": "engagement node j of the contact grid: the pinion flank root to tip, the gear flank tip to root",
                    "differing": c.teeth.iter().map(|t| json!({
                        "gear": t.member.name(),
                        "tooth": t.tooth,
                        "depth_difference_m": t.depth_difference_m,
                        "largest_difference_m": t.extreme_m(),
                    })).collect::<Vec<_>>(),
                });
            }
            cp
        })
        .collect();
    let v = json!({
        "checkpoints": cps,
        "warnings": r.warnings.iter().map(|w| w.message.clone()).collect::<Vec<_>>(),
    });
    let mut text = serde_json::to_string_pretty(&v).unwrap_or_default();
    text.push('\n');
    text
}

pub(super) fn wear_table(s: &Scenario, r: &gearwear_core::wear::WearResult) -> String {
    use std::fmt::Write as _;
    let mut t = String::new();
    let _ = writeln!(
        t,
        "gearwear wear — {} (k = {:.3e} m²/N, T_p = {} N·m, {} rpm)",
        s.name, s.wear.coefficient, s.operating.pinion_torque, s.operating.speed_rpm
    );
    let _ = writeln!(
        t,
        "{:>12} {:>6} {:>15} {:>10} {:>15} {:>10} {:>15}",
        "revolutions",
        "steps",
        "pinion max [µm]",
        "at r [mm]",
        "gear max [µm]",
        "at r [mm]",
        "k_m mean [N/m]"
    );
    for c in &r.checkpoints {
        let _ = writeln!(
            t,
            "{:>12.4e} {:>6} {:>15.3} {:>10.3} {:>15.3} {:>10.3} {:>15.4e}",
            c.revolutions,
            c.steps,
            c.pinion.max_depth_m * 1e6,
            c.pinion.max_at_radius_m * 1e3,
            c.gear.max_depth_m * 1e6,
            c.gear.max_at_radius_m * 1e3,
            c.geometric.summary.mean
        );
    }
    let _ = writeln!(
        t,
        "\n{:>12} {:>21} {:>19} {:>19}",
        "revolutions", "tangent k mean [N/m]", "static TE mean [µm]", "static TE p-p [µm]"
    );
    for c in &r.checkpoints {
        let _ = writeln!(
            t,
            "{:>12.4e} {:>21.4e} {:>19.3} {:>19.3}",
            c.revolutions,
            c.loaded.tangent.mean,
            c.loaded.mean_transmission_error_m * 1e6,
            c.loaded.transmission_error_ptp_m * 1e6
        );
    }
    if let Some(c) = r.checkpoints.last().filter(|c| !c.teeth.is_empty()) {
        // the teeth whose wear differs most, largest first
        let mut teeth: Vec<_> = c.teeth.iter().map(|t| (t, t.extreme_m())).collect();
        teeth.sort_by(|a, b| b.1.abs().total_cmp(&a.1.abs()));
        let _ = writeln!(
            t,
            "\ntooth by tooth at {:.4e} revolutions: largest depth beyond the representative flank ({} teeth differ)",
            c.revolutions,
            teeth.len()
        );
        for (w, d) in teeth.iter().take(10) {
            let _ = writeln!(
                t,
                "{:>8} {:>4} {:>+10.3} µm",
                w.member.name(),
                w.tooth,
                d * 1e6
            );
        }
        for m in gearwear_core::geometry::Member::BOTH {
            let (h, tooth) = c.deepest(m);
            let _ = writeln!(
                t,
                "deepest point of any {m} tooth: {:.3} µm{}",
                h * 1e6,
                tooth.map_or(" (the representative flank)".to_string(), |k| format!(
                    " (tooth {k})"
                ))
            );
        }
    }
    for w in &r.warnings {
        let _ = writeln!(t, "warning: {}", w.message);
    }
    t
}
