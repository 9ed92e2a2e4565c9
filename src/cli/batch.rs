//! Batches of recordings: `tsa` over a folder, a glob or several files (one result per file,
//! a spreadsheet summary), and the manifest of ages `diagnose` reads with a glob.

use std::path::{Path, PathBuf};

use rayon::prelude::*;
use serde_json::json;

use gearwear_core::GearwearError;
use gearwear_core::pipeline::IoAction;

use super::tsa::{TsaCommand, single, tsa_json, tsa_report, unit_of};

/// Runs `gearwear tsa` on one file or a batch: the text for standard output and the exit code (2 when a file of a
/// batch failed).
pub(super) fn command(a: &TsaCommand) -> Result<(String, i32), GearwearError> {
    if a.input.is_empty() {
        return Err(GearwearError::Input(
            "tsa: give the recording with --input FILE (or a folder, a glob, several files)".into(),
        ));
    }
    let files = expand_inputs(&a.input)?;
    let one = files.len() == 1 && a.input.len() == 1 && a.input[0].is_file();
    if !one {
        if a.spectrum_png.is_some() {
            return Err(GearwearError::Input(
                "--spectrum-png draws one recording: give one --input file".into(),
            ));
        }
        return tsa_batch(a, &files);
    }
    if a.summary.is_some() {
        return Err(GearwearError::Input(
            "--summary is written for a batch: give a folder, a glob or several files".into(),
        ));
    }
    single(a, &files[0]).map(|t| (t, 0))
}

/// Whether `s` holds a glob pattern's special characters.
fn is_glob(s: &str) -> bool {
    s.contains(['*', '?', '['])
}

/// The files of `inputs`: a file as given, a folder's files (not hidden, sorted by name), a
/// glob's matches (sorted); an error names an input that matches nothing.
pub(super) fn expand_inputs(inputs: &[PathBuf]) -> Result<Vec<PathBuf>, GearwearError> {
    let mut out = Vec::new();
    for p in inputs {
        let text = p.to_string_lossy();
        if p.is_dir() {
            let rd = std::fs::read_dir(p)
                .map_err(|e| GearwearError::io(IoAction::Read, p.display(), &e))?;
            let mut files: Vec<PathBuf> = rd
                .filter_map(|e| e.ok().map(|e| e.path()))
                .filter(|f| f.is_file())
                .filter(|f| {
                    !f.file_name()
                        .and_then(|n| n.to_str())
                        .is_some_and(|n| n.starts_with('.'))
                })
                .collect();
            files.sort();
            if files.is_empty() {
                return Err(GearwearError::Input(format!(
                    "{}: the folder holds no files",
                    p.display()
                )));
            }
            out.extend(files);
        } else if !p.exists() && is_glob(&text) {
            let paths = glob::glob(&text)
                .map_err(|e| GearwearError::Input(format!("--input {text}: {e}")))?;
            let mut files: Vec<PathBuf> = paths
                .filter_map(Result::ok)
                .filter(|f| f.is_file())
                .collect();
            files.sort();
            if files.is_empty() {
                return Err(GearwearError::Input(format!(
                    "--input {text}: no file matches"
                )));
            }
            out.extend(files);
        } else {
            out.push(p.clone());
        }
    }
    Ok(out)
}

/// One file's result in a batch: its JSON document, or its error.
type Outcome = Result<serde_json::Value, String>;

/// `gearwear tsa` over several files: the table or JSON lines, and exit code 2 when any
/// failed. The files run in parallel (rayon), the output keeps their order.
pub(super) fn tsa_batch(c: &TsaCommand, files: &[PathBuf]) -> Result<(String, i32), GearwearError> {
    let a = &c.settings;
    let results: Vec<Outcome> = files
        .par_iter()
        .map(|f| {
            tsa_report(a, f)
                .map(|(_, an)| tsa_json(a, &an))
                .map_err(|e| {
                    // the file is named in its row
                    let e = e.to_string();
                    let own = format!("{}: ", f.display());
                    e.strip_prefix(&own).map_or(e.clone(), str::to_string)
                })
        })
        .collect();
    if let Some(path) = &c.summary {
        std::fs::write(path, summary_csv(&unit_of(a), files, &results))
            .map_err(|e| GearwearError::io(IoAction::Write, path.display(), &e))?;
    }
    let failed = results.iter().filter(|r| r.is_err()).count();
    let mut text = if a.json {
        json_lines(files, &results)
    } else {
        table(&unit_of(a), files, &results)
    };
    if failed > 0 {
        text.push_str(&format!(
            "warning: {failed} of {} files failed (their `error` above)\n",
            files.len()
        ));
    }
    Ok((text, if failed > 0 { 2 } else { 0 }))
}

/// One JSON document a line, each with its `file` (and `error` for a file that failed).
fn json_lines(files: &[PathBuf], results: &[Outcome]) -> String {
    let mut out = String::new();
    for (f, r) in files.iter().zip(results) {
        let mut v = match r {
            Ok(v) => v.clone(),
            Err(e) => json!({ "error": e }),
        };
        v["file"] = json!(f.display().to_string());
        out.push_str(&serde_json::to_string(&v).unwrap_or_default());
        out.push('\n');
    }
    out
}

/// The indicators of a summary, as (JSON key, column title).
fn indicator_columns(unit: &str) -> Vec<(String, String)> {
    // the names of `Indicators::table`, keyed as the JSON document keys them
    [
        "RMS",
        "peak",
        "crest factor",
        "kurtosis",
        "FM0",
        "FM4",
        "M6A",
        "M8A",
        "NA4",
        "energy ratio",
        "sideband level",
    ]
    .iter()
    .map(|name| {
        let key = name.to_lowercase().replace(' ', "_");
        let u = match *name {
            "RMS" | "peak" => unit.to_string(),
            _ => "-".into(),
        };
        (key.clone(), format!("{key} [{u}]"))
    })
    .collect()
}

fn number(v: &serde_json::Value) -> String {
    v.as_f64().map_or(String::new(), |x| format!("{x}"))
}

/// A CSV field: quoted when it holds a separator, a quote or a line break.
fn field(s: &str) -> String {
    if s.contains([',', '"', '\n', '\r']) {
        format!("\"{}\"", s.replace('"', "\"\""))
    } else {
        s.to_string()
    }
}

/// The `--summary` CSV: a header with units, one row per file (empty numbers and its error
/// for a file that failed).
pub(super) fn summary_csv(unit: &str, files: &[PathBuf], results: &[Outcome]) -> String {
    let ind = indicator_columns(unit);
    let mut head = vec![
        "file".to_string(),
        "speed_rpm [rpm]".into(),
        "revolutions_averaged [-]".into(),
    ];
    head.extend((1..=3).map(|h| format!("mesh_{h}x [{unit}]")));
    // each harmonic's standard uncertainty (`tsa`'s ±), empty where the record gives none
    head.extend((1..=3).map(|h| format!("mesh_{h}x_sigma [{unit}]")));
    head.extend(ind.iter().map(|(_, t)| t.clone()));
    head.push(format!("difference_rms [{unit}]"));
    head.push("error".into());
    let mut out = head.iter().map(|h| field(h)).collect::<Vec<_>>().join(",") + "\n";
    for (f, r) in files.iter().zip(results) {
        let mut row = vec![field(&f.display().to_string())];
        match r {
            Ok(v) => {
                row.push(number(&v["speed_rpm"]["mean"]));
                row.push(number(&v["revolutions_averaged"]));
                row.extend((0..3).map(|h| number(&v["mesh_harmonics"][h])));
                row.extend((0..3).map(|h| number(&v["mesh_harmonics_sigma"][h])));
                row.extend(ind.iter().map(|(k, _)| number(&v["indicators"][k])));
                row.push(number(&v["difference_rms"]));
                row.push(String::new());
            }
            Err(e) => {
                row.extend(std::iter::repeat_n(String::new(), head.len() - 2));
                row.push(field(e));
            }
        }
        out.push_str(&row.join(","));
        out.push('\n');
    }
    out
}

/// The text table of a batch: a row per file (speed, 1×–3× with their ±, RMS, kurtosis, FM4),
/// the error of a file that failed in its row.
fn table(unit: &str, files: &[PathBuf], results: &[Outcome]) -> String {
    let names: Vec<String> = files.iter().map(|f| f.display().to_string()).collect();
    let w = names
        .iter()
        .map(|n| n.chars().count())
        .max()
        .unwrap_or(4)
        .max(4);
    let mut out = format!(
        "{:<w$}  {:>9}  {:>21}  {:>21}  {:>21}  {:>11}  {:>8}  {:>8}\n",
        "file", "rpm", "1x", "2x", "3x", "RMS", "kurtosis", "FM4"
    );
    for (n, r) in names.iter().zip(results) {
        match r {
            Ok(v) => {
                let g = |x: &serde_json::Value, p: usize| {
                    x.as_f64().map_or("-".into(), |x| format!("{x:.p$}"))
                };
                // a harmonic and its standard uncertainty, `1.23456 ± 0.01234`
                let pm = |h: usize| match v["mesh_harmonics_sigma"][h].as_f64() {
                    Some(sd) => format!("{} ± {sd:.5}", g(&v["mesh_harmonics"][h], 5)),
                    None => g(&v["mesh_harmonics"][h], 5),
                };
                out.push_str(&format!(
                    "{n:<w$}  {:>9}  {:>21}  {:>21}  {:>21}  {:>11}  {:>8}  {:>8}\n",
                    g(&v["speed_rpm"]["mean"], 1),
                    pm(0),
                    pm(1),
                    pm(2),
                    g(&v["indicators"]["rms"], 5),
                    g(&v["indicators"]["kurtosis"], 3),
                    g(&v["indicators"]["fm4"], 3),
                ));
            }
            Err(e) => out.push_str(&format!("{n:<w$}  error: {e}\n")),
        }
    }
    out.push_str(&format!(
        "amplitudes in [{unit}], ± one standard uncertainty; indicators [-]\n"
    ));
    out
}

/// The ages of a manifest CSV (`file,age` a line; a header line, `#` comments and blank
/// lines allowed; comma, semicolon or tab separated): each file as a path from the manifest's
/// folder, with its age as written (revolutions, or hours with `h`).
pub(super) fn read_manifest(path: &Path) -> Result<Vec<(PathBuf, String)>, GearwearError> {
    let text = std::fs::read_to_string(path)
        .map_err(|e| GearwearError::io(IoAction::Read, path.display(), &e))?;
    let dir = path.parent().unwrap_or(Path::new("."));
    let mut out = Vec::new();
    for (i, line) in text.trim_start_matches('\u{feff}').lines().enumerate() {
        let l = line.trim();
        if l.is_empty() || l.starts_with('#') {
            continue;
        }
        let sep = [',', ';', '\t'].into_iter().find(|c| l.contains(*c));
        let Some((file, age)) = sep.and_then(|c| l.split_once(c)) else {
            return Err(GearwearError::Input(format!(
                "{} line {}: give FILE,AGE",
                path.display(),
                i + 1
            )));
        };
        let (file, age) = (file.trim().trim_matches('"'), age.trim().trim_matches('"'));
        let numeric = age.trim_end_matches('h').trim().parse::<f64>().is_ok();
        if out.is_empty() && !numeric {
            continue; // a header line
        }
        out.push((dir.join(file), age.to_string()));
    }
    if out.is_empty() {
        return Err(GearwearError::Input(format!(
            "{}: the manifest lists no recordings",
            path.display()
        )));
    }
    Ok(out)
}

/// The same file? (both canonicalised where they exist)
pub(super) fn same_file(a: &Path, b: &Path) -> bool {
    match (a.canonicalize(), b.canonicalize()) {
        (Ok(x), Ok(y)) => x == y,
        _ => a == b,
    }
}
