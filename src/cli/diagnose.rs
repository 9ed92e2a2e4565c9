//! `gearwear diagnose`: the wear state and life fitted to recordings.

use serde_json::json;

use gearwear_core::GearwearError;
use gearwear_core::scenario::Scenario;

use super::ScenarioArgs;
use super::tsa::{TsaArgs, tsa_report};

/// Arguments of `gearwear diagnose`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// Scenario of the pair (its wear coefficient is the fit's starting scale).
    #[command(flatten)]
    pub input: ScenarioArgs,
    /// The dynamics solver.
    #[command(flatten)]
    pub solver: super::SolverArg,
    /// A recording and its age, e.g. `rec-1.csv@1e6` or `rec-1.csv@120h`; repeatable. With
    /// --manifest also a folder or a quoted glob ("month-*.mat") whose ages the manifest
    /// gives.
    #[arg(long = "record", required_unless_present = "manifest")]
    pub records: Vec<String>,
    /// CSV of the recordings' ages, `file,age` a line (paths from the manifest's folder; a
    /// header line allowed; ages in revolutions, or hours with h). Alone: every recording it
    /// lists; with --record GLOB: those the glob matches. The recordings are fitted in the
    /// order of their ages.
    #[arg(long)]
    pub manifest: Option<std::path::PathBuf>,
    /// Fit a gain per harmonic (data behind an unknown transfer path).
    #[arg(long)]
    pub unknown_gain: bool,
    /// The chain between bearing and sensor the recordings were made through, as `rig
    /// --transfer`: `housing` (the rig's default: generic housing, general-purpose
    /// accelerometer), `none` (the bearing acceleration itself) or a CSV file of a measured
    /// FRF; its gain |T·S| at the mesh harmonics scales the model's (not used with
    /// --unknown-gain). Real recordings behind an unknown path: --unknown-gain.
    #[arg(long, default_value = "housing")]
    pub transfer: String,
    /// Depth limit of the life [m] (default 20 µm, an assumption).
    #[arg(long, default_value_t = 20e-6)]
    pub limit_depth: f64,
    /// Layout and TSA settings of the recordings (as for `tsa`).
    #[command(flatten)]
    pub tsa: TsaArgs,
}

/// Runs `gearwear diagnose`: the text for standard output.
pub(super) fn command(a: Args) -> Result<String, GearwearError> {
    let Args {
        input,
        solver,
        records,
        manifest,
        unknown_gain,
        transfer,
        limit_depth,
        tsa,
    } = a;
    let s = solver.apply(input.load()?)?;
    let records = match &manifest {
        None => records,
        Some(m) => with_manifest(&records, m, s.operating.speed_rpm)?,
    };
    run_diagnose(&s, &records, unknown_gain, &transfer, limit_depth, &tsa)
}

/// The `FILE@AGE` list of `records` with the ages of `manifest`: each `--record` that is not
/// `FILE@AGE` (a file, a folder or a glob) looked up in the manifest, or every recording of
/// the manifest when none is given; sorted by age (`speed_rpm` [rpm] converts hours).
fn with_manifest(
    records: &[String],
    manifest: &std::path::Path,
    speed_rpm: f64,
) -> Result<Vec<String>, GearwearError> {
    use super::batch::{expand_inputs, read_manifest, same_file};
    use gearwear_core::pipeline::diagnose::parse_age;
    let listed = read_manifest(manifest)?;
    let mut out: Vec<(String, String)> = Vec::new();
    if records.is_empty() {
        out = listed
            .iter()
            .map(|(f, a)| (f.display().to_string(), a.clone()))
            .collect();
    }
    for r in records {
        if let Some((file, age)) = r.rsplit_once('@')
            && std::path::Path::new(file).is_file()
        {
            out.push((file.to_string(), age.to_string()));
            continue;
        }
        let files = expand_inputs(&[std::path::PathBuf::from(r)])?;
        // a glob over the folder may match the manifest itself
        for f in files.into_iter().filter(|f| !same_file(f, manifest)) {
            let age = listed
                .iter()
                .find(|(m, _)| same_file(m, &f))
                .map(|(_, a)| a.clone())
                .ok_or_else(|| {
                    GearwearError::Input(format!(
                        "{}: not in the manifest {} (give its age there, or FILE@AGE)",
                        f.display(),
                        manifest.display()
                    ))
                })?;
            out.push((f.display().to_string(), age));
        }
    }
    let revs = |a: &str| parse_age(a, speed_rpm).unwrap_or(f64::NAN);
    out.sort_by(|x, y| revs(&x.1).total_cmp(&revs(&y.1)));
    Ok(out.into_iter().map(|(f, a)| format!("{f}@{a}")).collect())
}

/// `gearwear diagnose`: TSA of every recording, the model trend once, the fit.
fn run_diagnose(
    s: &Scenario,
    records: &[String],
    unknown_gain: bool,
    transfer: &str,
    limit_depth: f64,
    a: &TsaArgs,
) -> Result<String, GearwearError> {
    use gearwear_core::pipeline::diagnose::{
        DiagnoseOptions, ModelTrend, check_recordings, fit_wear, observe, parse_age, trend_span,
    };
    let v = s.validate()?;
    let chain = super::rig::rig_chain(transfer)?;
    let mut obs = Vec::new();
    let mut items = Vec::new();
    // mesh frequency [Hz] and sample rate [Hz] of each recording, and the TSA's warnings
    let mut mesh_hz = Vec::new();
    let mut rates = Vec::new();
    let mut tsa_warnings = Vec::new();
    let mut series = a.clone();
    for r in records {
        let (file, age) = r.rsplit_once('@').ok_or_else(|| {
            GearwearError::Input(format!(
                "--record {r}: give FILE@AGE (revolutions, or hours with h)"
            ))
        })?;
        let revs = parse_age(age, s.operating.speed_rpm).ok_or_else(|| {
            GearwearError::Input(format!(
                "--record {r}: the age `{age}` is not a number of revolutions or hours"
            ))
        })?;
        let path = std::path::Path::new(file);
        let (rec, an) = tsa_report(&series, path)?;
        // without a tach every later record follows the first one's mesh line, so the series
        // trends on the gear, not on the estimator's choice (docs/model.md §8.6)
        if let Some(t) = &an.tacho
            && series.tacho_mesh.is_none()
            && series.tacho_harmonic.is_none()
        {
            series.tacho_mesh = Some(t.stage + 1);
            series.tacho_harmonic = Some(t.harmonic);
        }
        obs.push(observe(file, revs, &rec, &an.tsa, &an.settings)?);
        items.push((file, revs, an.tsa.speed_rpm.mean));
        mesh_hz.push(an.tsa.speed_rpm.mean / 60.0 * f64::from(an.settings.teeth));
        rates.push(rec.sample_rate);
        tsa_warnings.extend(
            an.tsa
                .warnings
                .iter()
                .map(|w| format!("{file}: {}", w.message)),
        );
    }
    check_recordings(&items).map_err(|(i, m)| {
        GearwearError::Input(if m.contains("ages must increase") {
            format!(
                "--record {}: not older than the recording before it (ages must increase)",
                records[i]
            )
        } else {
            m
        })
    })?;
    let last = obs.iter().map(|o| o.revolutions).fold(0.0, f64::max);
    // the chain's gain at the mesh harmonics of the recordings' mean mesh frequency
    let fm = mesh_hz.iter().sum::<f64>() / mesh_hz.len().max(1) as f64;
    let o = DiagnoseOptions {
        unknown_gain,
        gains: [1.0, 2.0, 3.0].map(|h: f64| chain.gain_at(h * fm)),
        limit_depth_m: limit_depth,
        ..DiagnoseOptions::default()
    };
    // the trend to 4× the last age at the scenario's k₀ covers k up to 4 k₀, its dynamics
    // output at the rate the rig simulates for records at the recordings' rate
    let rate = rates.iter().copied().fold(0.0, f64::max);
    let trend = ModelTrend::new_for_records(&v, trend_span(last), o.trend_points, Some(rate))?;
    let d = fit_wear(&trend, &obs, &o)?;
    let hours = d.life_revolutions.map(|n| n / 60.0 / s.operating.speed_rpm);
    let mut out = serde_json::to_value(&d).unwrap_or_default();
    out["life_hours"] = json!(hours);
    out["remaining_life_hours"] = json!(
        d.remaining_life_revolutions
            .map(|n| n / 60.0 / s.operating.speed_rpm)
    );
    out["recordings"] = json!(records);
    out["observations"] = json!(obs);
    out["transfer"] = json!(if unknown_gain {
        "fitted (--unknown-gain)"
    } else {
        transfer
    });
    let mut text = if a.json {
        serde_json::to_string_pretty(&out).unwrap_or_default() + "\n"
    } else {
        diagnosis_table(&d, &obs, records, s.operating.speed_rpm)
    };
    // the fit's warnings, and the recordings' TSA notes as `tsa` prints them, on standard error
    for w in &d.warnings {
        text.push_str(&format!("warning: {}\n", w.message));
    }
    for w in tsa_warnings {
        text.push_str(&format!("note: {w}\n"));
    }
    Ok(text)
}

/// Pinion revolutions as a number and, at `rpm`, in hours: `2.40e6 rev (26.7 h)`.
fn revs_hours(n: f64, rpm: f64) -> String {
    format!("{n:.3e} rev ({:.1} h)", n / 60.0 / rpm)
}

/// `diagnose`'s text: the recordings with their 1×–3× and ±, then the fit (k with its 90 %
/// interval, the depth now, the life and what is left of it, χ²); `--json` gives the document.
fn diagnosis_table(
    d: &gearwear_core::pipeline::diagnose::Diagnosis,
    obs: &[gearwear_core::pipeline::diagnose::Observation],
    records: &[String],
    rpm: f64,
) -> String {
    use std::fmt::Write as _;
    let mut t = String::new();
    let w = records
        .iter()
        .map(|r| r.chars().count())
        .max()
        .unwrap_or(9)
        .max(9);
    let _ = writeln!(
        t,
        "{:<w$}  {:>12}  {:>21}  {:>21}  {:>21}",
        "recording", "age [rev]", "1x [m/s²]", "2x [m/s²]", "3x [m/s²]"
    );
    for (r, o) in records.iter().zip(obs) {
        let pm = |h: usize| format!("{:.5} ± {:.5}", o.harmonics[h], o.sigma[h]);
        let _ = writeln!(
            t,
            "{r:<w$}  {:>12.4e}  {:>21}  {:>21}  {:>21}",
            o.revolutions,
            pm(0),
            pm(1),
            pm(2)
        );
    }
    let (lo, hi) = d.wear_coefficient_interval;
    let _ = writeln!(
        t,
        "\nwear coefficient k   {:.3e} m²/N (90 % interval {lo:.3e} … {hi:.3e})",
        d.wear_coefficient
    );
    if !d.identifiable {
        let why = d
            .not_identifiable_because
            .as_deref()
            .unwrap_or("the data do not tell k apart");
        let _ = writeln!(t, "                     not identifiable: {why}");
    }
    let _ = writeln!(
        t,
        "deepest wear now     {:.2} µm at {} (limit {:.1} µm)",
        d.current_max_depth_m * 1e6,
        revs_hours(d.last_age_revolutions, rpm),
        d.limit_depth_m * 1e6
    );
    let life = match (d.life_revolutions, d.limit_reached) {
        (Some(n), true) => format!("the limit was reached at {}", revs_hours(n, rpm)),
        (Some(n), false) => format!("{} of age", revs_hours(n, rpm)),
        (None, _) => "beyond the model trend (4× the last age)".into(),
    };
    let _ = writeln!(t, "life to the limit    {life}");
    if let Some(n) = d.remaining_life_revolutions {
        let _ = writeln!(t, "remaining life       {}", revs_hours(n, rpm));
    }
    let _ = writeln!(
        t,
        "fit                  χ² {:.2} for {} degrees of freedom ({} data){}",
        d.chi2,
        d.dof,
        d.data,
        if d.interval_scale > 1.0 {
            format!(
                "; interval widened by √(χ²/dof) = {:.2}",
                d.interval_scale.sqrt()
            )
        } else {
            String::new()
        }
    );
    let _ = writeln!(t, "(all figures: --json)");
    t
}
