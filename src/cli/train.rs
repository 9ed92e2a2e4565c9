//! The commands that model a whole gear train (docs/model.md §21.1): `simulate`, `rig`, `wear`
//! and `modes` of a scenario with `[[stages]]`. Revolutions are input-shaft revolutions; each
//! stage reports at its own operating point. One-stage scenarios never come here.

use std::fmt::Write as _;

use serde_json::json;

use gearwear_core::GearwearError;
use gearwear_core::dynamics::TrainResult;
use gearwear_core::pipeline::ValidTrain;
use gearwear_core::scenario::Scenario;

/// The train's kinematics as JSON: shafts (speed, ratio) and meshes (teeth, frequency).
fn kinematics(t: &ValidTrain) -> serde_json::Value {
    serde_json::to_value(t.kinematics()).unwrap_or_default()
}

/// Per mesh of a run: harmonics 1×–3× of its driven gear's ÿ in its own mesh orders, RMS,
/// contact loss, mean stiffness and friction.
fn mesh_outputs(t: &ValidTrain, r: &TrainResult) -> Vec<serde_json::Value> {
    let s = t.scenario();
    let per_rev = s.numerics.samples_per_rev as usize;
    s.stage_teeth()
        .iter()
        .enumerate()
        .map(|(i, [d, _])| {
            let b = &r.bearings[i];
            let angle = &r.shaft_angle_rad[i];
            let h = |x: &[f64]| {
                gearwear_core::signal::spectrum::mesh_harmonics(x, angle, *d, per_rev, 3)
            };
            let m = &r.meshes[i];
            json!({
                "stage": i + 1,
                "harmonics": { "gear_y": h(&b.gear_y), "pinion_y": h(&b.pinion_y), "unit": "m/s²" },
                "rms": { "gear_y": rms(&b.gear_y), "pinion_y": rms(&b.pinion_y) },
                "contact_loss_fraction": m.contact_loss_fraction,
                "mesh_stiffness_mean_n_per_m": mean(&m.k_mesh_n_per_m),
                "mesh_force_mean_n": mean(&m.mesh_force_n),
                "mesh_force_max_n": m.mesh_force_max_n,
                "friction_coefficient_mean": mean(&m.mu),
                "dte_rms_m": rms(&m.dte_m),
            })
        })
        .collect()
}

fn mean(v: &[f64]) -> f64 {
    v.iter().sum::<f64>() / v.len().max(1) as f64
}

fn rms(v: &[f64]) -> f64 {
    let m = mean(v);
    (v.iter().map(|x| (x - m) * (x - m)).sum::<f64>() / v.len().max(1) as f64).sqrt()
}

fn pretty(v: &serde_json::Value) -> String {
    format!("{}\n", serde_json::to_string_pretty(v).unwrap_or_default())
}

/// `simulate` of a train: the train's dynamics at each checkpoint of input revolutions.
pub(super) fn simulate(
    s: &Scenario,
    revs: &[f64],
    duration: Option<f64>,
    fs: Option<f64>,
    json_out: bool,
) -> Result<String, GearwearError> {
    let t = s.validate_train()?;
    let revs = gearwear_core::wear::checked_checkpoints(revs)?;
    let opts = t.options(duration, fs);
    let fastest = s
        .stage_teeth()
        .iter()
        .enumerate()
        .map(|(i, [d, _])| f64::from(*d) * s.operating.speed_rpm * s.stage_speed_ratio(i) / 60.0)
        .fold(0.0, f64::max);
    if opts.output_rate <= 6.0 * fastest {
        return Err(GearwearError::Input(format!(
            "output rate {} Hz cannot resolve the mesh harmonics 1×–3× of the train (fastest mesh {fastest:.1} Hz): give --fs above {:.0} Hz",
            opts.output_rate,
            6.0 * fastest
        )));
    }
    // each mesh's harmonics are taken over whole revolutions of its driving shaft: the
    // slowest (the last stage's) must turn at least once in the kept duration
    let last = s.stage_count() - 1;
    let slowest = s.operating.speed_rpm / 60.0 * s.stage_speed_ratio(last);
    if opts.duration * slowest < 1.0 {
        return Err(GearwearError::Input(format!(
            "duration {} s keeps {:.2} revolutions of the last stage's driving shaft ({:.1} rpm): each mesh's harmonics need at least one, give --duration ≥ {:.3} s",
            opts.duration,
            opts.duration * slowest,
            slowest * 60.0,
            1.0 / slowest
        )));
    }
    let modes = t.modes()?;
    let mut cps = Vec::new();
    let mut warnings: Vec<String> = Vec::new();
    for &rv in &revs {
        let (_, r) = t.simulate(rv, &opts)?;
        for w in &r.warnings {
            if !warnings.contains(&w.message) {
                warnings.push(w.message.clone());
            }
        }
        cps.push(json!({
            "revolutions": rv,
            "meshes": mesh_outputs(&t, &r),
            "sample_rate_hz": r.sample_rate_hz,
        }));
    }
    let mut v = kinematics(&t);
    v["revolutions_kind"] = json!("input-shaft revolutions (stage i's pinion: × its speed ratio)");
    v["natural_frequencies_hz"] = json!(modes.iter().map(|m| m.frequency_hz).collect::<Vec<_>>());
    v["modes_mesh_energy_share"] = json!(
        modes
            .iter()
            .map(|m| &m.mesh_energy_share)
            .collect::<Vec<_>>()
    );
    v["checkpoints"] = json!(cps);
    v["warnings"] = json!(warnings);
    if json_out {
        return Ok(pretty(&v));
    }
    let mut out = format!(
        "gearwear simulate — {}: a train of {} stages ({}), input {} rpm\n",
        s.name,
        s.stage_count(),
        t.gear_train(),
        s.operating.speed_rpm
    );
    for m in v["meshes"].as_array().into_iter().flatten() {
        let _ = writeln!(
            out,
            "  mesh {}: {}/{} teeth, {:.2} Hz ({:.4} input orders), pinion torque {:.2} N·m",
            m["stage"],
            m["driving_teeth"],
            m["driven_teeth"],
            m["frequency_hz"].as_f64().unwrap_or(0.0),
            m["input_order"].as_f64().unwrap_or(0.0),
            m["pinion_torque_n_m"].as_f64().unwrap_or(0.0)
        );
    }
    let _ = writeln!(
        out,
        "  natural frequencies {} Hz",
        modes
            .iter()
            .map(|m| format!("{:.0}", m.frequency_hz))
            .collect::<Vec<_>>()
            .join(", ")
    );
    let _ = writeln!(
        out,
        "{:>12} {:>6} {:>16} {:>12} {:>12} {:>12} {:>10}",
        "revolutions", "mesh", "gear_y 1× [m/s²]", "2×", "3×", "rms", "loss"
    );
    for c in &cps {
        for m in c["meshes"].as_array().into_iter().flatten() {
            let h: Vec<f64> = m["harmonics"]["gear_y"]
                .as_array()
                .into_iter()
                .flatten()
                .filter_map(|x| x.as_f64())
                .collect();
            let _ = writeln!(
                out,
                "{:>12.4e} {:>6} {:>16.4} {:>12.4} {:>12.4} {:>12.4} {:>10.4}",
                c["revolutions"].as_f64().unwrap_or(0.0),
                m["stage"],
                h.first().copied().unwrap_or(0.0),
                h.get(1).copied().unwrap_or(0.0),
                h.get(2).copied().unwrap_or(0.0),
                m["rms"]["gear_y"].as_f64().unwrap_or(0.0),
                m["contact_loss_fraction"].as_f64().unwrap_or(0.0)
            );
        }
    }
    for w in &warnings {
        let _ = writeln!(out, "warning: {w}");
    }
    Ok(out)
}

/// `modes` of a train: frequencies, each mode's strain-energy share per mesh, its dominant
/// coordinate.
pub(super) fn modes(s: &Scenario, json_out: bool) -> Result<String, GearwearError> {
    let t = s.validate_train()?;
    let modes = t.modes()?;
    let names = gearwear_core::dynamics::train_dof_names(s.stage_count());
    if json_out {
        let mut v = kinematics(&t);
        v["natural_frequencies_hz"] =
            json!(modes.iter().map(|m| m.frequency_hz).collect::<Vec<_>>());
        v["modes"] = json!(modes);
        v["dof_names"] = json!(names);
        return Ok(pretty(&v));
    }
    let mut out = format!("modes of the train {} (unworn)\n", t.gear_train());
    let _ = writeln!(
        out,
        "{:>4} {:>12}  {:>24}  dominant DOF",
        "mode", "f [Hz]", "strain energy in meshes"
    );
    for (i, m) in modes.iter().enumerate() {
        let (d, _) = m
            .shape
            .iter()
            .enumerate()
            .map(|(k, v)| {
                // rotations weighed by a typical radius (3 cm) against translations
                let is_rotation = k < 2 || (k - 2) % 6 < 2;
                (k, v.abs() * if is_rotation { 0.03 } else { 1.0 })
            })
            .fold((0, 0.0), |a, b| if b.1 > a.1 { b } else { a });
        let shares = m
            .mesh_energy_share
            .iter()
            .map(|x| format!("{:.0} %", 100.0 * x))
            .collect::<Vec<_>>()
            .join(" / ");
        let _ = writeln!(
            out,
            "{:>4} {:>12.2}  {:>24}  {}",
            i + 1,
            m.frequency_hz,
            shares,
            names[d]
        );
    }
    Ok(out)
}

/// `wear` of a train: every stage's wear at the input revolutions, or the life to a depth
/// naming the stage, gear and tooth that reach it first.
pub(super) fn wear(
    s: &Scenario,
    revs: &[f64],
    until_depth: Option<f64>,
    max_revs: f64,
    json_out: bool,
) -> Result<String, GearwearError> {
    let t = s.validate_train()?;
    if let Some(limit) = until_depth {
        let life = t.wear_life(limit, max_revs)?;
        let hours = life
            .first
            .as_ref()
            .map(|f| f.input_revolutions / s.operating.speed_rpm / 60.0);
        if json_out {
            let mut v = kinematics(&t);
            v["limit_depth_m"] = json!(limit);
            v["first"] = json!(life.first);
            v["life_input_revolutions"] = json!(life.first.as_ref().map(|f| f.input_revolutions));
            v["life_hours"] = json!(hours);
            v["stages"] = json!(life
                .stages
                .iter()
                .enumerate()
                .map(|(i, l)| json!({
                    "stage": i + 1,
                    "life_pinion_revolutions": l.life_revolutions,
                    "life_input_revolutions": l.life_revolutions.map(|n| n / s.stage_speed_ratio(i)),
                    "worn_through": l.worn_through_at.as_ref().map(|w| w.1.clone()),
                }))
                .collect::<Vec<_>>());
            return Ok(pretty(&v));
        }
        let mut out = format!(
            "wear life of the train {} to {:.2} µm\n",
            t.gear_train(),
            limit * 1e6
        );
        for (i, l) in life.stages.iter().enumerate() {
            let _ = writeln!(
                out,
                "  stage {}: {}",
                i + 1,
                match (l.life_revolutions, &l.worn_through_at) {
                    (Some(n), _) => format!(
                        "{n:.4e} of its pinion's revolutions = {:.4e} input revolutions",
                        n / s.stage_speed_ratio(i)
                    ),
                    (None, Some((_, why))) => format!("worn through: {why}"),
                    (None, None) => "not reached within the revolution limit".into(),
                }
            );
        }
        let _ = writeln!(
            out,
            "{}",
            match &life.first {
                Some(f) => format!(
                    "first: stage {} {}{} at {:.4e} input revolutions ({:.1} h at {} rpm)",
                    f.stage + 1,
                    f.member.name(),
                    f.tooth.map(|k| format!(" tooth {k}")).unwrap_or_default(),
                    f.input_revolutions,
                    hours.unwrap_or(0.0),
                    s.operating.speed_rpm
                ),
                None => "no stage reaches the limit within the revolution limit".into(),
            }
        );
        return Ok(out);
    }
    let w = t.wear_runs(revs)?;
    if json_out {
        let mut v = kinematics(&t);
        v["revolutions"] = json!(w.revolutions);
        v["revolutions_kind"] = json!(
            "input-shaft revolutions; each stage's checkpoints are at its own pinion's revolutions"
        );
        v["stages"] = json!(
            w.stages
                .iter()
                .enumerate()
                .map(|(i, r)| {
                    let mut x: serde_json::Value =
                        serde_json::from_str(&super::wear_output::wear_json(r)).unwrap_or_default();
                    x["stage"] = json!(i + 1);
                    x
                })
                .collect::<Vec<_>>()
        );
        return Ok(pretty(&v));
    }
    let mut out = String::new();
    for (i, r) in w.stages.iter().enumerate() {
        let st = s.stage_scenario(i).unwrap_or_default();
        let _ = writeln!(
            out,
            "stage {} ({}/{} at {:.1} rpm, {:.2} N·m; revolutions of its pinion):",
            i + 1,
            st.gear.teeth_pinion,
            st.gear.teeth_gear,
            st.operating.speed_rpm,
            st.operating.pinion_torque
        );
        out += &super::wear_output::wear_table(&st, r);
    }
    Ok(out)
}
