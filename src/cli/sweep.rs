//! `gearwear sweep --grid FILE`: a grid of scenarios (the Cartesian product of the value lists
//! in the grid file, over the base scenario) through the wear + dynamics sweep on all cores
//! (rayon), one JSON line per scenario with its harmonic trend. `--shard i/n` keeps the grid
//! points whose index k satisfies k mod n = i − 1, so n copies of the command under GNU
//! parallel or a Slurm array job cover the grid once between them.
//!
//! Grid file (TOML):
//!
//! ```toml
//! revs = [0, 1e6, 3e6]                  # wear checkpoints (optional; else --revs)
//! [axes]
//! "wear.coefficient" = [1e-17, 5e-17]
//! "operating.pinion_torque" = [40, 60, 80]
//! ```

use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::Mutex;

use rayon::prelude::*;
use serde_json::json;

use gearwear_core::pipeline::IoAction;
use gearwear_core::{GearwearError, Scenario};

use super::{ScenarioArgs, parse_revs};

/// One grid point: its index and the (key, value) edits.
#[derive(Debug, Clone, PartialEq)]
pub struct GridPoint {
    /// Index in the full grid (row-major over the axes in file order) [-].
    pub index: usize,
    /// Dotted keys and TOML values.
    pub set: Vec<(String, toml::Value)>,
}

/// A parsed grid file.
#[derive(Debug, Clone, PartialEq)]
pub struct Grid {
    /// Checkpoints, if the file gives them [pinion revolutions].
    pub revs: Option<Vec<f64>>,
    /// Axes in file order: key and values.
    pub axes: Vec<(String, Vec<toml::Value>)>,
}

fn bad(m: String) -> GearwearError {
    GearwearError::Input(m)
}

/// Parses a grid file; every axis needs at least one value, and the grid at most 10⁶ points.
pub fn parse_grid(text: &str) -> Result<Grid, GearwearError> {
    let t: toml::Table = toml::from_str(text).map_err(|e| bad(format!("grid file: {e}")))?;
    for k in t.keys() {
        if k != "revs" && k != "axes" {
            return Err(bad(format!(
                "grid file: unknown key `{k}` (expected `revs` and [axes])"
            )));
        }
    }
    let revs = match t.get("revs") {
        None => None,
        Some(toml::Value::Array(a)) => Some(
            a.iter()
                .enumerate()
                .map(|(i, v)| {
                    v.as_float()
                        .or_else(|| v.as_integer().map(|n| n as f64))
                        .ok_or_else(|| bad(format!("grid file: revs[{i}] = {v} is not a number")))
                })
                .collect::<Result<Vec<f64>, _>>()?,
        ),
        Some(v) => return Err(bad(format!("grid file: revs = {v} must be a list"))),
    };
    let axes_t = t
        .get("axes")
        .and_then(|v| v.as_table())
        .ok_or_else(|| bad("grid file: no [axes] table".into()))?;
    let mut axes = Vec::new();
    let mut points = 1usize;
    for (k, v) in axes_t {
        let vals = match v {
            toml::Value::Array(a) if !a.is_empty() => a.clone(),
            toml::Value::Array(_) => return Err(bad(format!("grid file: axis `{k}` is empty"))),
            other => vec![other.clone()],
        };
        points = points.saturating_mul(vals.len());
        axes.push((k.clone(), vals));
    }
    if axes.is_empty() {
        return Err(bad("grid file: [axes] holds no axis".into()));
    }
    if points > 1_000_000 {
        return Err(bad(format!("grid file: {points} points; at most 10⁶")));
    }
    Ok(Grid { revs, axes })
}

/// Parses `i/n` (1 ≤ i ≤ n).
pub fn parse_shard(s: &str) -> Result<(usize, usize), GearwearError> {
    let (i, n) = s
        .split_once('/')
        .and_then(|(i, n)| {
            Some((
                i.trim().parse::<usize>().ok()?,
                n.trim().parse::<usize>().ok()?,
            ))
        })
        .ok_or_else(|| bad(format!("--shard `{s}`: expected i/n, e.g. 3/8")))?;
    if n == 0 || i == 0 || i > n {
        return Err(bad(format!("--shard {i}/{n}: need 1 ≤ i ≤ n")));
    }
    Ok((i, n))
}

/// The grid points of shard `i` of `n` (all points for 1/1).
pub fn points(grid: &Grid, shard: (usize, usize)) -> Vec<GridPoint> {
    let total: usize = grid.axes.iter().map(|a| a.1.len()).product();
    (0..total)
        .filter(|k| k % shard.1 == shard.0 - 1)
        .map(|index| {
            let mut rest = index;
            let mut set = Vec::with_capacity(grid.axes.len());
            // row-major: the last axis varies fastest
            let mut strides = vec![1usize; grid.axes.len()];
            for a in (0..grid.axes.len().saturating_sub(1)).rev() {
                strides[a] = strides[a + 1] * grid.axes[a + 1].1.len();
            }
            for (a, (key, vals)) in grid.axes.iter().enumerate() {
                let j = rest / strides[a];
                rest %= strides[a];
                set.push((key.clone(), vals[j].clone()));
            }
            GridPoint { index, set }
        })
        .collect()
}

fn line(
    base: &Scenario,
    p: &GridPoint,
    revs: &[f64],
    duration: Option<f64>,
    fs: Option<f64>,
) -> serde_json::Value {
    let set: serde_json::Map<String, serde_json::Value> = p
        .set
        .iter()
        .map(|(k, v)| {
            (
                k.clone(),
                serde_json::to_value(v).unwrap_or(serde_json::Value::Null),
            )
        })
        .collect();
    let mut s = base.clone();
    for (k, v) in &p.set {
        if let Err(e) = s.set(k, &v.to_string()) {
            return json!({ "index": p.index, "set": set, "error": e.to_string() });
        }
    }
    if let Err(e) = super::simulate::resolves_the_harmonics(&s, duration, fs) {
        return json!({ "index": p.index, "set": set, "error": e.to_string() });
    }
    match gearwear_core::simulate_sweep(&s, revs, duration, fs) {
        Ok(r) => json!({
            "index": p.index,
            "set": set,
            "mesh_frequency_hz": r.mesh_frequency_hz,
            "revolutions": r.states.iter().map(|st| st.revolutions).collect::<Vec<_>>(),
            "harmonics_gear_y": r.states.iter().map(|st| st.harmonics_gear_y[..3].to_vec()).collect::<Vec<_>>(),
            "harmonics_pinion_y": r.states.iter().map(|st| st.harmonics_pinion_y[..3].to_vec()).collect::<Vec<_>>(),
            "rms_gear_y": r.states.iter().map(|st| st.rms_gear_y).collect::<Vec<_>>(),
            "warnings": r.warnings.iter().map(|w| w.message.clone()).collect::<Vec<_>>(),
        }),
        Err(e) => json!({ "index": p.index, "set": set, "error": e.to_string() }),
    }
}

/// Runs the grid and writes JSON Lines to `out` (a progress bar on a terminal's stderr);
/// returns a one-line summary.
pub fn run(
    base: &Scenario,
    grid_file: &Path,
    shard: Option<&str>,
    revs: &[f64],
    duration: Option<f64>,
    fs: Option<f64>,
    out: &mut (dyn Write + Send),
) -> Result<String, GearwearError> {
    let text = std::fs::read_to_string(grid_file).map_err(|e| {
        GearwearError::io(
            gearwear_core::pipeline::IoAction::Read,
            grid_file.display(),
            &e,
        )
    })?;
    let grid = parse_grid(&text)?;
    let shard = shard.map(parse_shard).transpose()?.unwrap_or((1, 1));
    let revs = grid.revs.clone().unwrap_or_else(|| revs.to_vec());
    gearwear_core::validate(base)?;
    let pts = points(&grid, shard);
    let bar = indicatif::ProgressBar::new(pts.len() as u64);
    bar.set_style(
        indicatif::ProgressStyle::with_template(
            "{bar:40} {pos}/{len} scenarios · {elapsed} elapsed · ETA {eta}",
        )
        .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
    );
    let sink = Mutex::new((out, 0usize, None::<std::io::Error>));
    pts.par_iter().for_each(|p| {
        let v = line(base, p, &revs, duration, fs);
        let failed = v.get("error").is_some();
        if let Ok(mut g) = sink.lock() {
            let r = writeln!(g.0, "{v}");
            if let Err(e) = r {
                g.2.get_or_insert(e);
            }
            if failed {
                g.1 += 1;
            }
        }
        bar.inc(1);
    });
    bar.finish_and_clear();
    let (out, errors, io) = sink
        .into_inner()
        .map_err(|_| bad("output lock poisoned".into()))?;
    if let Some(e) = io {
        return Err(GearwearError::io(
            gearwear_core::pipeline::IoAction::Write,
            "the results",
            &e,
        ));
    }
    out.flush().map_err(|e| {
        GearwearError::io(gearwear_core::pipeline::IoAction::Write, "the results", &e)
    })?;
    Ok(format!(
        "{} scenarios of shard {}/{} ({} with an error line)",
        pts.len(),
        shard.0,
        shard.1,
        errors
    ))
}

/// Arguments of `gearwear sweep`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// Base scenario and overrides.
    #[command(flatten)]
    pub input: ScenarioArgs,
    /// The dynamics solver.
    #[command(flatten)]
    pub solver: super::SolverArg,
    /// Grid file: `[axes]` with `"dotted.key" = [values…]`, optional `revs = […]`.
    #[arg(long)]
    pub grid: PathBuf,
    /// Run shard i of n (1-based), e.g. `--shard 3/8`.
    #[arg(long)]
    pub shard: Option<String>,
    /// Wear checkpoints when the grid file gives none, comma separated.
    #[arg(long, value_delimiter = ',', default_value = "0,1e6,2e6,3e6")]
    pub revs: Vec<String>,
    /// Simulated time kept per checkpoint [s].
    #[arg(long)]
    pub duration: Option<f64>,
    /// Output sampling rate [Hz].
    #[arg(long)]
    pub fs: Option<f64>,
    /// Write the JSON Lines here instead of standard output.
    #[arg(long)]
    pub out: Option<PathBuf>,
}

/// Runs `gearwear sweep`: the text for standard output.
pub(super) fn command(a: Args, err: &mut dyn Write) -> Result<String, GearwearError> {
    let Args {
        input,
        solver,
        grid,
        shard,
        revs,
        duration,
        fs,
        out: out_path,
    } = a;
    input.load().map_err(GearwearError::from).and_then(|s| {
        let s = solver.apply(s)?;
        let revs = parse_revs(&revs)?;
        // the base scenario's own speed first, before a file is made (each grid point's speed
        // is checked again on its line)
        super::simulate::resolves_the_harmonics(&s, duration, fs)?;
        let mut file: Box<dyn Write + Send> = match &out_path {
            Some(p) => Box::new(std::io::BufWriter::new(
                std::fs::File::create(p)
                    .map_err(|e| GearwearError::io(IoAction::Write, p.display(), &e))?,
            )),
            None => Box::new(std::io::stdout()),
        };
        let summary = run(&s, &grid, shard.as_deref(), &revs, duration, fs, &mut *file)?;
        drop(file);
        let _ = writeln!(err, "{summary}");
        Ok(String::new())
    })
}
