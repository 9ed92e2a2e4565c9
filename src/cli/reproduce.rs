//! `gearwear reproduce --out DIR`: the chapter's chain on a scenario
//! ([`gearwear_core::pipeline::reproduce`]) written as `DIR/report.md` with one PNG figure per
//! figure of the chapter. A file is rewritten only when its bytes change, so the committed
//! report in `assets/reproduction/` moves only when the results do.

use std::path::{Path, PathBuf};

use gearwear_core::pipeline::reproduce::{Claim, MeshCycle, Reproduction, Verdict, reproduce};
use gearwear_core::pipeline::{GearwearError, IoAction};
use gearwear_core::scenario::Scenario;

use super::ScenarioArgs;
use super::plot::{PALETTE, Series, bar_panel, line_panel, line_panel_at, render, spectrum_panel};

/// One file of the report and whether this run changed it.
#[derive(Debug, Clone, serde::Serialize)]
pub struct Written {
    /// File name inside the output folder.
    pub file: String,
    /// True when the file was created or its content changed.
    pub changed: bool,
}

/// What `reproduce` hands back to the command line.
#[derive(Debug, Clone, serde::Serialize)]
pub struct Outcome {
    /// The claims with their verdicts.
    pub claims: Vec<Claim>,
    /// The verdicts under other documented parameter choices.
    pub alternatives: Vec<Alternative>,
    /// The files of the report.
    pub files: Vec<Written>,
}

/// Documented parameter choices under which the verdicts are measured again: (key, value,
/// why this choice).
const ALTERNATIVES: [(&str, &str, &str); 10] = [
    ("operating.pinion_torque", "30", "half the load"),
    ("operating.pinion_torque", "120", "twice the load"),
    ("operating.speed_rpm", "1000", "lower speed"),
    ("operating.speed_rpm", "2500", "higher speed"),
    (
        "system.mesh_damping_ratio",
        "0.15",
        "twice the mesh damping",
    ),
    (
        "wear.pressure",
        "mean",
        "mean instead of peak Hertz pressure in Archard's law",
    ),
    (
        "wear.flanks",
        "both",
        "both flanks worn (the first round's model)",
    ),
    (
        "modification.tip_relief_amount",
        "8.25e-6",
        "the design tip relief F_bt/(c_γα·b) on both gears",
    ),
    (
        "wear.load_model",
        "dynamic",
        "dynamic-load wear (pressure from the dynamic pair forces)",
    ),
    (
        "contact.extended",
        "false",
        "contact on the theoretical path only (no extended tooth contact: the previous release's model)",
    ),
];

/// The verdicts of one alternative run.
#[derive(Debug, Clone, serde::Serialize)]
pub struct Alternative {
    /// `key=value` of the change.
    pub change: String,
    /// What it stands for.
    pub meaning: &'static str,
    /// Verdict per claim, in the order of the claims; an error message when the run failed.
    pub verdicts: Result<Vec<Verdict>, String>,
}

/// Runs the reproduction of `s` and writes the report into `dir`.
pub fn run(s: &Scenario, dir: &Path) -> Result<Outcome, GearwearError> {
    let v = s.validate()?;
    std::fs::create_dir_all(dir)
        .map_err(|e| GearwearError::io(IoAction::Write, dir.display(), &e))?;
    let r = reproduce(&v, &Default::default())?;
    let alternatives: Vec<Alternative> = ALTERNATIVES
        .iter()
        .map(|(key, value, meaning)| {
            let mut a = s.clone();
            let verdicts = a
                .set(key, value)
                .map_err(GearwearError::from)
                .and_then(|()| reproduce(&a.validate()?, &Default::default()))
                .map(|x| x.claims.iter().map(|c| c.verdict).collect())
                .map_err(|e| e.to_string());
            Alternative {
                change: format!("{key}={value}"),
                meaning,
                verdicts,
            }
        })
        .collect();
    let figures = figures(&r).map_err(|e| GearwearError::Failed(format!("plotting: {e}")))?;
    let text = markdown(s, &r, &alternatives);
    if text.contains("NaN") || text.contains("inf ") {
        return Err(GearwearError::Failed(
            "the reproduction measured a non-finite number; the report is not written".into(),
        ));
    }
    check_report(&text, &figures, &r.claims).map_err(GearwearError::Failed)?;
    let mut files = Vec::new();
    for (name, bytes) in figures
        .iter()
        .map(|(n, b)| (n.to_string(), b.as_slice()))
        .chain(std::iter::once(("report.md".to_string(), text.as_bytes())))
    {
        let path = dir.join(&name);
        let changed = write_if_changed(&path, bytes)
            .map_err(|e| GearwearError::io(IoAction::Write, path.display(), &e))?;
        files.push(Written {
            file: name,
            changed,
        });
    }
    Ok(Outcome {
        claims: r.claims,
        alternatives,
        files,
    })
}

/// The report links every figure, states every claim, and every figure is a PNG.
fn check_report(text: &str, figures: &[(&str, Vec<u8>)], claims: &[Claim]) -> Result<(), String> {
    for (name, bytes) in figures {
        if !text.contains(&format!("]({name})")) {
            return Err(format!("the report does not link {name}"));
        }
        if !bytes.starts_with(b"\x89PNG") {
            return Err(format!("{name} is not a PNG"));
        }
    }
    for c in claims {
        if !text.contains(&format!("**({}) ", c.id)) {
            return Err(format!("the report does not state claim ({})", c.id));
        }
    }
    Ok(())
}

/// Writes `bytes` to `path` unless the file already holds them; true when written.
fn write_if_changed(path: &Path, bytes: &[u8]) -> std::io::Result<bool> {
    if std::fs::read(path).is_ok_and(|old| old == bytes) {
        return Ok(false);
    }
    std::fs::write(path, bytes)?;
    Ok(true)
}

/// Label of an age in pinion revolutions.
fn age(revs: f64) -> String {
    if revs == 0.0 {
        "unworn".into()
    } else {
        format!("{:.1}·10⁶ rev", revs / 1e6)
    }
}

fn color(i: usize) -> plotters::style::RGBColor {
    PALETTE[i % PALETTE.len()]
}

fn solid(label: String, points: Vec<(f64, f64)>, i: usize) -> Series {
    Series {
        label,
        points,
        color: color(i),
        dashed: false,
        markers: false,
    }
}

/// A mesh-cycle panel: title, axis label, the curve of a cycle, scale to the axis unit.
type CyclePanel<'a> = (&'a str, &'a str, fn(&MeshCycle) -> &Vec<f64>, f64);

/// The figures as (file name, PNG bytes).
fn figures(r: &Reproduction) -> Result<Vec<(&'static str, Vec<u8>)>, String> {
    let mut out = Vec::new();
    // Fig. 117.3: wear depth along both flanks, beam TVMS and loaded tangent stiffness
    out.push((
        "fig-117-3.png",
        render(1400, 1000, |root| {
            let p = root.split_evenly((2, 2));
            let depth = |pinion: bool| -> Vec<Series> {
                r.wear
                    .iter()
                    .enumerate()
                    .skip(1)
                    .map(|(i, cp)| {
                        let f = if pinion { &cp.pinion } else { &cp.gear };
                        solid(
                            age(cp.revolutions),
                            f.radius_m
                                .iter()
                                .zip(&f.depth_m)
                                .map(|(r, d)| (r * 1e3, d * 1e6))
                                .collect(),
                            i,
                        )
                    })
                    .collect()
            };
            line_panel(
                &p[0],
                "Wear depth, pinion (loaded flank)",
                "radius [mm]",
                "depth [µm]",
                &depth(true),
                true,
            )?;
            line_panel(
                &p[1],
                "Wear depth, gear (loaded flank)",
                "radius [mm]",
                "depth [µm]",
                &depth(false),
                true,
            )?;
            let tvms: Vec<Series> = r
                .wear
                .iter()
                .enumerate()
                .map(|(i, cp)| {
                    let g = &cp.geometric;
                    solid(
                        age(cp.revolutions),
                        g.angle_rad
                            .iter()
                            .zip(&g.k_n_per_m)
                            .map(|(a, k)| (a / g.period_rad, k / 1e8))
                            .collect(),
                        i,
                    )
                })
                .collect();
            line_panel(
                &p[2],
                "Beam mesh stiffness (TVMS)",
                "mesh position [mesh periods]",
                "stiffness [10⁸ N/m]",
                &tvms,
                false,
            )?;
            let base = &r.wear[0];
            let mut delta: Vec<Series> = Vec::new();
            for (i, cp) in r.wear.iter().enumerate().skip(1) {
                let g = &cp.geometric;
                delta.push(solid(
                    format!("beam, {}", age(cp.revolutions)),
                    g.angle_rad
                        .iter()
                        .zip(g.k_n_per_m.iter().zip(&base.geometric.k_n_per_m))
                        .map(|(a, (k, k0))| (a / g.period_rad, (k - k0) / 1e6))
                        .collect(),
                    i,
                ));
                let c = &cp.contact;
                let same = c
                    .tangent_stiffness_n_per_m
                    .iter()
                    .zip(&g.k_n_per_m)
                    .all(|(a, b)| (a - b).abs() <= 1e-9 * b.abs());
                if same {
                    continue;
                }
                delta.push(Series {
                    label: format!("loaded tangent, {}", age(cp.revolutions)),
                    points: c
                        .angle_rad
                        .iter()
                        .zip(
                            c.tangent_stiffness_n_per_m
                                .iter()
                                .zip(&base.contact.tangent_stiffness_n_per_m),
                        )
                        .map(|(a, (k, k0))| (a / c.period_rad, (k - k0) / 1e6))
                        .collect(),
                    color: color(i),
                    dashed: true,
                    markers: false,
                });
            }
            line_panel_at(
                &p[3],
                "Change of stiffness from the unworn pair",
                "mesh position [mesh periods]",
                "Δ stiffness [10⁶ N/m]",
                &delta,
                false,
                plotters::prelude::SeriesLabelPosition::LowerRight,
            )
        })?,
    ));
    // Figs. 117.5 and 117.6: mesh-cycle curves
    let cycle_fig = |panels: [CyclePanel; 2]| {
        render(1400, 560, |root| {
            let p = root.split_evenly((1, 2));
            for (k, (title, unit, pick, scale)) in panels.iter().enumerate() {
                let series: Vec<Series> = r
                    .cycles
                    .iter()
                    .enumerate()
                    .map(|(i, c)| {
                        solid(
                            age(c.revolutions),
                            c.phase
                                .iter()
                                .zip(pick(c))
                                .map(|(x, y)| (*x, y * scale))
                                .collect(),
                            i,
                        )
                    })
                    .collect();
                line_panel(
                    &p[k],
                    title,
                    "mesh phase [mesh periods]",
                    unit,
                    &series,
                    false,
                )?;
            }
            Ok(())
        })
    };
    out.push((
        "fig-117-5.png",
        cycle_fig([
            ("Dynamic transmission error", "DTE [µm]", |c| &c.dte_m, 1e6),
            (
                "Friction coefficient (load-weighted)",
                "μ [-]",
                |c| &c.mu,
                1.0,
            ),
        ])?,
    ));
    out.push((
        "fig-117-6.png",
        cycle_fig([
            (
                "Dynamic mesh stiffness (pairs in contact)",
                "k_m [10⁸ N/m]",
                |c| &c.k_mesh_n_per_m,
                1e-8,
            ),
            (
                "Net friction force",
                "force [N]",
                |c| &c.friction_force_n,
                1.0,
            ),
        ])?,
    ));
    // Fig. 117.7: spectra of the unworn and the oldest state
    let last = r.spectra.len() - 1;
    let fm = r.mesh_frequency_hz;
    let x_max = r.spectra[0].frequency_hz.last().copied().unwrap_or(7000.0);
    let marks: Vec<f64> = (1..)
        .map(|h| h as f64 * fm)
        .take_while(|f| *f <= x_max)
        .collect();
    out.push((
        "fig-117-7.png",
        render(1400, 1000, |root| {
            let p = root.split_evenly((2, 1));
            for (k, (title, gear)) in [("Gear, Y acceleration", true), ("Pinion, Y acceleration", false)]
                .into_iter()
                .enumerate()
            {
                let mut series = Vec::new();
                let mut peaks = Vec::new();
                for (i, &a) in [0, last].iter().enumerate() {
                    let sp = &r.spectra[a];
                    let y = if gear { &sp.gear_y } else { &sp.pinion_y };
                    let c = if i == 0 { 0 } else { 3 };
                    series.push(solid(
                        age(sp.revolutions),
                        sp.frequency_hz.iter().copied().zip(y.iter().copied()).collect(),
                        c,
                    ));
                    peaks.push((
                        marks
                            .iter()
                            .map(|&f| (f, peak_near(&sp.frequency_hz, y, f, 0.02 * fm)))
                            .collect(),
                        color(c),
                    ));
                }
                spectrum_panel(
                    &p[k],
                    &format!("{title} (dotted: mesh harmonics h·f_m, f_m = {fm:.1} Hz; circles: their amplitudes)"),
                    &series,
                    x_max,
                    &marks,
                    &peaks,
                )?;
            }
            Ok(())
        })?,
    ));
    // Fig. 117.8: harmonics against revolutions, with the mechanism switches
    out.push((
        "fig-117-8.png",
        render(1500, 540, |root| {
            let p = root.split_evenly((1, 3));
            for (h, area) in p.iter().enumerate() {
                let line = |pts: &[gearwear_core::pipeline::reproduce::StatePoint],
                            label: &str,
                            i: usize,
                            dashed: bool| Series {
                    label: label.into(),
                    points: pts
                        .iter()
                        .map(|q| (q.revolutions / 1e6, q.harmonics[h]))
                        .collect(),
                    color: color(i),
                    dashed,
                    markers: !dashed,
                };
                line_panel(
                    area,
                    &format!("{}× mesh harmonic of ÿ_g", h + 1),
                    "pinion revolutions [10⁶]",
                    "amplitude [m/s²]",
                    &[
                        line(&r.trend, "model", 0, false),
                        line(&r.stiffness_only, "beam stiffness only", 1, true),
                        line(&r.profile_only, "worn profile only", 2, true),
                    ],
                    true,
                )?;
            }
            Ok(())
        })?,
    ));
    // Fig. 117.10: TSA harmonics of the virtual rig at the ages
    out.push((
        "fig-117-10.png",
        render(1100, 600, |root| {
            let groups: Vec<String> = (1..=3).map(|h| format!("{h}× mesh")).collect();
            let bars: Vec<(String, plotters::style::RGBColor, Vec<f64>)> = r
                .rig
                .iter()
                .enumerate()
                .map(|(i, p)| (age(p.revolutions), color(i), p.tsa.to_vec()))
                .collect();
            let marks: Vec<Vec<f64>> = (0..3)
                .map(|h| r.rig.iter().map(|x| x.model[h]).collect())
                .collect();
            bar_panel(
                root,
                "TSA mesh harmonics of the virtual rig (ÿ_g, 50 kHz, ε = 1 %, 30 dB)",
                "amplitude [m/s²]",
                &groups,
                &bars,
                Some(("model, noise-free", &marks)),
            )
        })?,
    ));
    Ok(out)
}

/// Largest amplitude within `tol` of `f` [unit of `a`].
fn peak_near(freq: &[f64], a: &[f64], f: f64, tol: f64) -> f64 {
    freq.iter()
        .zip(a)
        .filter(|(x, _)| (**x - f).abs() <= tol)
        .fold(0.0f64, |m, (_, v)| m.max(*v))
}

fn verdict(c: &Claim) -> &'static str {
    match c.verdict {
        Verdict::Agrees => "**agrees**",
        Verdict::Differs => "**differs**",
    }
}

/// The report's text.
fn markdown(s: &Scenario, r: &Reproduction, alternatives: &[Alternative]) -> String {
    use std::fmt::Write;
    let mut t = String::new();
    let g = &s.gear;
    let _ = writeln!(
        t,
        "# The chapter reproduced\n\n\
         Generated by `gearwear reproduce --out assets/reproduction` (part of the test command, \
         `scripts/check.sh`) from the default scenario. Every number below is measured by that \
         run; every verdict is computed from those numbers. The source is Sun, Wang, Zhang, Gu & \
         Ball (2020), *Modelling of spur gear dynamic behaviours with tooth surface wear* — \
         \"the chapter\". Its parameter table could not be found, so the scenario is the \
         project's default (docs/model.md), not the chapter's gear.\n\n\
         **Scenario:** {}/{} teeth, module {} mm, face width {} mm, pressure angle {}°; pinion \
         torque {} N·m at {} rpm (mesh frequency {:.1} Hz); Archard coefficient {:e} m²/N on the \
         loaded flank; Xu (2007) friction; mesh damping ratio {}.\n\n\
         **How a difference is explained.** Where the model differs from a claim, the dynamics \
         are run again with one mechanism of wear switched off: *beam stiffness only* keeps the \
         worn teeth's beam stiffness but the unworn involute (wear deviations e_j = 0); *worn \
         profile only* keeps the worn deviations on the unworn beam stiffness. The mechanism \
         whose run carries the change is named as its cause.\n",
        g.teeth_pinion,
        g.teeth_gear,
        g.module * 1e3,
        g.face_width * 1e3,
        g.pressure_angle_deg,
        s.operating.pinion_torque,
        s.operating.speed_rpm,
        r.mesh_frequency_hz,
        s.wear.coefficient,
        s.system.mesh_damping_ratio,
    );
    let _ = writeln!(t, "## Claims at a glance\n");
    let _ = writeln!(
        t,
        "| | Fig. | The chapter claims | gearwear |\n|---|---|---|---|"
    );
    for c in &r.claims {
        let _ = writeln!(
            t,
            "| ({}) | {} | {} | {} |",
            c.id,
            c.figure,
            c.statement,
            verdict(c)
        );
    }
    let agrees = r
        .claims
        .iter()
        .filter(|c| c.verdict == Verdict::Agrees)
        .count();
    let _ = writeln!(t, "\n{agrees} of {} claims agree.\n", r.claims.len());
    let sections = [
        (
            "117.3",
            "fig-117-3.png",
            "Wear depth along the loaded flank of each gear and the mesh stiffness at several ages",
            "Top: Archard wear depth h(r) on the loaded flank at each age (the coast flank keeps \
             its involute). Bottom left: the beam TVMS (potential-energy method, worn section) \
             over one mesh period. Bottom right: its change from the unworn pair; where the \
             loaded tangent stiffness Σ k_j over the pairs that carry load in the quasi-static \
             contact analysis differs from the beam TVMS (a worn pair statically out of \
             contact), it is drawn dashed.",
        ),
        (
            "117.5",
            "fig-117-5.png",
            "Dynamic transmission error and friction coefficient over a mesh cycle",
            "Averages over every mesh period of the kept record, binned by the phase of the \
             pinion angle.",
        ),
        (
            "117.6",
            "fig-117-6.png",
            "Dynamic mesh stiffness and friction force over a mesh cycle",
            "k_m sums the stiffness of the pairs in contact at each instant (a pair out of \
             contact adds nothing); the friction force is the net force of all pairs.",
        ),
        (
            "117.7",
            "fig-117-7.png",
            "Y acceleration spectra of gear and pinion, 0–7 kHz",
            "Flat-top amplitude spectra of the kept record, unworn and at the last age.",
        ),
        (
            "117.8",
            "fig-117-8.png",
            "Mesh harmonics 1×, 2×, 3× against revolutions",
            "Order-tracked amplitudes of ÿ_g; dashed: the same dynamics with one mechanism of \
             wear switched off.",
        ),
        (
            "117.10",
            "fig-117-10.png",
            "TSA mesh harmonics of the virtual rig at four ages",
            "The rig records ÿ_g at 50 kHz with a 1-per-rev tach, a 1 % sinusoidal speed \
             fluctuation and 30 dB SNR, with no transfer path (the bearing acceleration of \
             Fig. 117.8); TSA over the recording; black ticks: the model's noise-free \
             harmonics.",
        ),
    ];
    for (fig, file, title, caption) in sections {
        let _ = writeln!(
            t,
            "## Fig. {fig} — {title}\n\n![Fig. {fig}]({file})\n\n{caption}\n"
        );
        if fig == "117.3" {
            let lost: Vec<String> = r
                .wear
                .iter()
                .filter(|cp| cp.loaded.unloaded_fraction > 0.0)
                .map(|cp| {
                    format!(
                        "{} ({:.1} % of the mesh period)",
                        age(cp.revolutions),
                        100.0 * cp.loaded.unloaded_fraction
                    )
                })
                .collect();
            let _ = writeln!(
                t,
                "Statically, a worn pair is out of contact inside the double zone at: {}.\n",
                if lost.is_empty() {
                    "no age (the loaded tangent stiffness equals the beam TVMS)".to_string()
                } else {
                    lost.join(", ")
                }
            );
        }
        for c in r.claims.iter().filter(|c| c.figure == fig) {
            let _ = writeln!(
                t,
                "**({}) {}** — {}.\n\n- Measured: {}.\n- {}: {}.\n",
                c.id,
                c.statement,
                verdict(c),
                c.measured,
                if c.verdict == Verdict::Agrees {
                    "Why"
                } else {
                    "Why it differs"
                },
                c.reason
            );
        }
    }
    let _ = writeln!(
        t,
        "## The verdicts under other documented choices\n\nThe same chain with one documented \
         parameter changed from the default (`--set key=value`); a claim that holds under a \
         choice shows *agrees* in its column.\n"
    );
    let head: Vec<String> = r.claims.iter().map(|c| format!("({})", c.id)).collect();
    let _ = writeln!(
        t,
        "| change | meaning | {} |\n|---|---|{}",
        head.join(" | "),
        "---|".repeat(head.len())
    );
    let short = |v: &Verdict| match v {
        Verdict::Agrees => "agrees",
        Verdict::Differs => "differs",
    };
    let base: Vec<&str> = r.claims.iter().map(|c| short(&c.verdict)).collect();
    let _ = writeln!(
        t,
        "| (default) | the scenario above | {} |",
        base.join(" | ")
    );
    for a in alternatives {
        match &a.verdicts {
            Ok(v) => {
                let cells: Vec<&str> = v.iter().map(short).collect();
                let _ = writeln!(
                    t,
                    "| `{}` | {} | {} |",
                    a.change,
                    a.meaning,
                    cells.join(" | ")
                );
            }
            Err(e) => {
                let _ = writeln!(t, "| `{}` | {} | run failed: {e} |", a.change, a.meaning);
            }
        }
    }
    // claims that differ by default but hold under some documented choice
    let mut holds = Vec::new();
    for (ci, c) in r.claims.iter().enumerate() {
        if c.verdict == Verdict::Agrees {
            continue;
        }
        let with: Vec<String> = alternatives
            .iter()
            .filter(|a| {
                a.verdicts
                    .as_ref()
                    .is_ok_and(|v| v.get(ci) == Some(&Verdict::Agrees))
            })
            .map(|a| format!("`{}`", a.change))
            .collect();
        if !with.is_empty() {
            holds.push(format!("({}) holds with {}", c.id, with.join(", ")));
        }
    }
    let _ = writeln!(
        t,
        "\n{}",
        if holds.is_empty() {
            "No claim that differs by default holds under any of these choices.".to_string()
        } else {
            format!(
                "Claims that differ by default but hold under a choice: {}; the other differing claims differ under every choice.",
                holds.join("; ")
            )
        }
    );
    let _ = writeln!(
        t,
        "\n## Numbers behind the trends\n\n| revolutions | 1× | 2× | 3× [m/s²] | mean k_m [N/m] | \
         friction RMS [N] | mean μ | mean DTE [µm] | contact loss |\n|---|---|---|---|---|---|---|---|---|"
    );
    for p in &r.trend {
        let _ = writeln!(
            t,
            "| {:.2e} | {:.4} | {:.4} | {:.4} | {:.4e} | {:.2} | {:.4} | {:.3} | {:.3} |",
            p.revolutions,
            p.harmonics[0],
            p.harmonics[1],
            p.harmonics[2],
            p.k_mesh_mean_n_per_m,
            p.friction_rms_n,
            p.mu_mean,
            p.dte_mean_m * 1e6,
            p.contact_loss_fraction
        );
    }
    let modes: Vec<String> = r
        .modes
        .iter()
        .map(|m| format!("{:.0}", m.frequency_hz))
        .collect();
    let _ = writeln!(
        t,
        "\nNatural frequencies of the unworn linearised system [Hz]: {}.",
        modes.join(", ")
    );
    t
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn files_are_rewritten_only_when_they_change() {
        let dir = std::env::temp_dir().join(format!("gearwear-wic-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let p = dir.join("a.txt");
        let _ = std::fs::remove_file(&p);
        assert!(write_if_changed(&p, b"one").unwrap());
        assert!(!write_if_changed(&p, b"one").unwrap());
        assert!(write_if_changed(&p, b"two").unwrap());
        assert_eq!(std::fs::read(&p).unwrap(), b"two");
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn a_report_missing_a_figure_or_a_claim_is_refused() {
        let png = b"\x89PNG....".to_vec();
        let claim = Claim {
            id: 'a',
            figure: "117.3",
            statement: "s",
            measured: "m".into(),
            verdict: Verdict::Agrees,
            reason: "r".into(),
        };
        let good = "![x](f.png)\n**(a) s**";
        assert!(
            check_report(
                good,
                &[("f.png", png.clone())],
                std::slice::from_ref(&claim)
            )
            .is_ok()
        );
        assert!(
            check_report(
                "**(a) s**",
                &[("f.png", png.clone())],
                std::slice::from_ref(&claim)
            )
            .is_err()
        );
        assert!(
            check_report(
                "![x](f.png)",
                &[("f.png", png)],
                std::slice::from_ref(&claim)
            )
            .is_err()
        );
        assert!(check_report(good, &[("f.png", b"GIF89a".to_vec())], &[claim]).is_err());
    }
}

/// Arguments of `gearwear reproduce`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// Scenario selection and overrides.
    #[command(flatten)]
    pub input: ScenarioArgs,
    /// Folder of the report.
    #[arg(long)]
    pub out: PathBuf,
    /// Print the claims and files as JSON instead of a table.
    #[arg(long)]
    pub json: bool,
}

/// Runs `gearwear reproduce`: the text for standard output.
pub(super) fn command(a: Args) -> Result<String, GearwearError> {
    let Args { input, out, json } = a;
    {
        input.load().map_err(GearwearError::from).and_then(|s| {
            let o = run(&s, &out)?;
            Ok(if json {
                serde_json::to_string_pretty(&o).unwrap_or_default() + "\n"
            } else {
                reproduce_table(&o, &out)
            })
        })
    }
}

/// `gearwear reproduce`: the claims and the files written.
fn reproduce_table(o: &Outcome, dir: &std::path::Path) -> String {
    use gearwear_core::pipeline::reproduce::Verdict;
    let mut t = String::new();
    for c in &o.claims {
        let v = match c.verdict {
            Verdict::Agrees => "agrees",
            Verdict::Differs => "differs",
        };
        t += &format!("({}) Fig. {:<7} {:<8} {}\n", c.id, c.figure, v, c.statement);
    }
    let changed = o.files.iter().filter(|f| f.changed).count();
    t += &format!(
        "{}: {} files, {} changed\n",
        dir.join("report.md").display(),
        o.files.len(),
        changed
    );
    t
}
