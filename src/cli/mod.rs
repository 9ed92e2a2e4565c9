//! The command-line interface: headless runs over the same core as the app.
//!
//! Exit codes: 0 success, 2 invalid input (message on stderr), 1 failed run.

mod plot;
mod reproduce;
mod sweep;

use std::io::Write;
use std::path::PathBuf;

use clap::{Args, Parser, Subcommand};
use serde_json::json;

use gearwear_core::io::recording::Column;
use gearwear_core::pipeline::IoAction;
use gearwear_core::scenario::{PRESETS, Scenario};
use gearwear_core::{GearwearError, ScenarioError, StiffnessReport, stiffness_report};

/// gearwear: spur-gear dynamics under progressive tooth wear. Without a command it opens
/// the app.
#[derive(Debug, Parser)]
#[command(name = "gearwear", version, about, long_about = None)]
pub struct Cli {
    /// What to run; omit to open the app window.
    #[command(subcommand)]
    pub command: Option<Command>,
    /// With no command: the view the app opens on.
    #[arg(long, value_parser = ["stiffness", "wear", "dynamics", "map", "tsa", "diagnosis"])]
    pub view: Option<String>,
    /// With no command: open the app on this TOML scenario file, or on this recording
    /// (.csv, .wav, PHM 2009 .txt) in the TSA view, read with the view's file settings.
    #[arg(long = "open")]
    pub open: Option<PathBuf>,
    /// With no command: show this view side by side with the first.
    #[arg(long, value_parser = ["stiffness", "wear", "dynamics", "map", "tsa", "diagnosis"])]
    pub beside: Option<String>,
    /// With no command: open on this preset instead of the last session's scenario.
    #[arg(long)]
    pub preset: Option<String>,
    /// With no command: save exports (scenario, CSV, PNG) straight into this folder instead
    /// of asking with a file dialog.
    #[arg(long)]
    pub export_dir: Option<PathBuf>,
}

/// What `main` should do after parsing the arguments.
#[derive(Debug)]
pub enum Entry {
    /// Open the app window with these start options.
    App(crate::app::StartOptions),
    /// Exit with this code (a command ran, or the arguments were wrong).
    Exit(i32),
}

/// Subcommands.
#[derive(Debug, Subcommand)]
pub enum Command {
    /// Time-varying mesh stiffness of the healthy pair (potential-energy method) and ISO 6336.
    Tvms {
        /// Scenario selection and overrides.
        #[command(flatten)]
        input: ScenarioArgs,
        /// Mesh positions per mesh period (overrides numerics.tvms_points).
        #[arg(long)]
        points: Option<u32>,
        /// Print one JSON object instead of a table.
        #[arg(long)]
        json: bool,
    },
    /// Archard wear of both flanks over revolutions, with the worn mesh stiffness.
    Wear {
        /// Scenario selection and overrides.
        #[command(flatten)]
        input: ScenarioArgs,
        /// Pinion revolutions at which to record the worn state, comma separated.
        #[arg(long, value_delimiter = ',', default_value = "0,5e5,1e6,2e6,3e6")]
        revs: Vec<String>,
        /// Wear life: run until the deepest point of any tooth on either gear reaches this depth
        /// [m] and report `life_revolutions` (the checkpoints of --revs below it on the way).
        #[arg(long)]
        until_depth: Option<f64>,
        /// Longest run of --until-depth [pinion revolutions].
        #[arg(long, default_value_t = 1e10)]
        max_revs: f64,
        /// Print one JSON object instead of a table.
        #[arg(long)]
        json: bool,
    },
    /// Operating map: dynamic factor, RMS DTE, mesh harmonics and contact loss over speeds
    /// (and torques), with the resonance speeds where h·f_m meets a natural frequency that
    /// moves the mesh; points on all cores.
    Map {
        /// Scenario selection and overrides.
        #[command(flatten)]
        input: ScenarioArgs,
        /// Pinion speeds FROM:TO:STEP [rpm], e.g. 300:7000:200.
        #[arg(long)]
        speeds: String,
        /// Pinion torques [N·m], comma separated (default: the scenario's).
        #[arg(long, value_delimiter = ',')]
        torques: Vec<f64>,
        /// Wear state of the map [pinion revolutions].
        #[arg(long, default_value_t = 0.0)]
        revs: f64,
        /// How the points start: `independent` (each from static equilibrium), `up` or
        /// `down` (each from the end of the previous speed: a run-up or run-down), `both`
        /// (up in `points`, down in `points_down`).
        #[arg(long, default_value = "independent")]
        sweep: String,
        /// Print one JSON object instead of a table.
        #[arg(long)]
        json: bool,
    },
    /// Wear state and life from recordings: each `--record FILE@AGE` is TSA-processed as
    /// `tsa` does, and the wear coefficient is fitted to their 1×–3× against the model's trend
    /// (docs/model.md §20). AGE in pinion revolutions, or hours with an `h` suffix (at the
    /// scenario's speed).
    Diagnose {
        /// Scenario of the pair (its wear coefficient is the fit's starting scale).
        #[command(flatten)]
        input: ScenarioArgs,
        /// A recording and its age, e.g. `rec-1.csv@1e6` or `rec-1.csv@120h`; repeatable.
        #[arg(long = "record", required = true)]
        records: Vec<String>,
        /// Fit a gain per harmonic (data behind an unknown transfer path).
        #[arg(long)]
        unknown_gain: bool,
        /// Depth limit of the life [m] (default 20 µm, an assumption).
        #[arg(long, default_value_t = 20e-6)]
        limit_depth: f64,
        /// Layout and TSA settings of the recordings (as for `tsa`).
        #[command(flatten)]
        tsa: TsaArgs,
    },
    /// The chapter's chain measured claim by claim: writes DIR/report.md with one PNG figure
    /// per figure of the chapter (files rewritten only when they change).
    Reproduce {
        /// Scenario selection and overrides.
        #[command(flatten)]
        input: ScenarioArgs,
        /// Folder of the report.
        #[arg(long)]
        out: PathBuf,
        /// Print the claims and files as JSON instead of a table.
        #[arg(long)]
        json: bool,
    },
    /// Wear checkpoints through the 8-DOF dynamic model: mesh-harmonic amplitudes of the Y
    /// accelerations against revolutions.
    Simulate {
        /// Scenario selection and overrides.
        #[command(flatten)]
        input: ScenarioArgs,
        /// Pinion revolutions of the wear checkpoints, comma separated.
        #[arg(long, value_delimiter = ',', default_value = "0,5e5,1e6,2e6,3e6")]
        revs: Vec<String>,
        /// Simulated time kept per checkpoint [s] (default: numerics.analysis_revolutions).
        #[arg(long)]
        duration: Option<f64>,
        /// Output sampling rate [Hz] (default: numerics.output_rate).
        #[arg(long)]
        fs: Option<f64>,
        /// Print one JSON object instead of a table.
        #[arg(long)]
        json: bool,
        /// Write the time signals and spectra of each checkpoint as CSV files into this folder.
        #[arg(long)]
        csv: Option<PathBuf>,
    },
    /// A grid of scenarios (Cartesian product of the value lists in a TOML grid file) through
    /// the wear + dynamics sweep on all cores; one JSON line per scenario with its harmonic
    /// trend. `--shard i/n` runs every n-th point for a scheduler array job.
    Sweep {
        /// Base scenario and overrides.
        #[command(flatten)]
        input: ScenarioArgs,
        /// Grid file: `[axes]` with `"dotted.key" = [values…]`, optional `revs = […]`.
        #[arg(long)]
        grid: PathBuf,
        /// Run shard i of n (1-based), e.g. `--shard 3/8`.
        #[arg(long)]
        shard: Option<String>,
        /// Wear checkpoints when the grid file gives none, comma separated.
        #[arg(long, value_delimiter = ',', default_value = "0,1e6,2e6,3e6")]
        revs: Vec<String>,
        /// Simulated time kept per checkpoint [s].
        #[arg(long)]
        duration: Option<f64>,
        /// Output sampling rate [Hz].
        #[arg(long)]
        fs: Option<f64>,
        /// Write the JSON Lines here instead of standard output.
        #[arg(long)]
        out: Option<PathBuf>,
    },
    /// Natural frequencies of the linearised healthy system, with the mesh harmonics.
    Modes {
        /// Scenario selection and overrides.
        #[command(flatten)]
        input: ScenarioArgs,
        /// Print JSON.
        #[arg(long)]
        json: bool,
    },
    /// The Xu 2007 EHL friction coefficient at one point (inputs in the regression's units).
    Friction {
        /// Slide-to-roll ratio [-].
        #[arg(long, allow_hyphen_values = true)]
        sr: f64,
        /// Maximum Hertz pressure [GPa].
        #[arg(long)]
        ph_gpa: f64,
        /// Entraining velocity [m/s].
        #[arg(long)]
        ve: f64,
        /// Effective radius of curvature [m].
        #[arg(long)]
        r: f64,
        /// Composite RMS roughness [µm].
        #[arg(long)]
        s_um: f64,
        /// Dynamic viscosity at inlet temperature [cP = mPa·s].
        #[arg(long)]
        nu0_cp: f64,
    },
    /// Time Synchronous Averaging of a recorded vibration signal with its tachometer:
    /// mesh harmonics, condition indicators and speed.
    Tsa(TsaArgs),
    /// Virtual test rig: simulate wear checkpoints and write what an accelerometer and a
    /// tachometer would record (speed fluctuation, noise, tones), as CSV or WAV.
    Rig {
        /// Scenario selection and overrides.
        #[command(flatten)]
        input: ScenarioArgs,
        /// Pinion revolutions of the wear checkpoints, comma separated; one file each.
        #[arg(long, value_delimiter = ',', default_value = "0")]
        revs: Vec<String>,
        /// Output file (.csv or .wav); with several checkpoints `-<revs>` is added to the stem.
        #[arg(long)]
        out: PathBuf,
        /// Length of each recording in revolutions of the tach shaft.
        #[arg(long, default_value_t = 60.0)]
        length_revs: f64,
        /// Sensor sample rate [Hz].
        #[arg(long, default_value_t = 50_000.0)]
        fs: f64,
        /// Peak speed fluctuation as a fraction of the mean (0.05 = ±5 %).
        #[arg(long, default_value_t = 0.02)]
        fluctuation: f64,
        /// Frequency of a sinusoidal speed fluctuation [Hz]; see --random-bandwidth.
        #[arg(long, default_value_t = 1.0)]
        fluctuation_hz: f64,
        /// Use slow random fluctuation with content below this frequency [Hz] instead.
        #[arg(long)]
        random_bandwidth: Option<f64>,
        /// Signal-to-noise ratio [dB]; omit for 10 dB, `inf` for none.
        #[arg(long, default_value_t = 10.0, allow_hyphen_values = true)]
        snr_db: f64,
        /// Interfering tone `FREQ_HZ:REL_AMPLITUDE` (amplitude relative to the signal RMS),
        /// repeatable.
        #[arg(long = "tone")]
        tones: Vec<String>,
        /// Tach pulses per revolution.
        #[arg(long, default_value_t = 1)]
        ppr: usize,
        /// Shaft carrying the tach.
        #[arg(long, default_value = "pinion", value_parser = ["pinion", "gear"])]
        shaft: String,
        /// Accelerometer: gear or pinion bearing, Y direction.
        #[arg(long, default_value = "gear", value_parser = ["gear", "pinion"])]
        channel: String,
        /// Seed of the noise and random fluctuation.
        #[arg(long, default_value_t = 2009)]
        seed: u64,
        /// Between bearing and sensor: `housing` (a generic housing, a general-purpose
        /// accelerometer and the anti-alias filter; docs/model.md §10.1), `none` (the
        /// bearing acceleration itself, as earlier releases), or a CSV file of a measured FRF
        /// (frequency [Hz], magnitude, phase [deg]) in place of the generic housing.
        #[arg(long, default_value = "housing")]
        transfer: String,
    },
    /// Print the full scenario as TOML (to copy and edit).
    Scenario {
        /// Scenario selection and overrides.
        #[command(flatten)]
        input: ScenarioArgs,
    },
    /// List the presets with their sources.
    Presets,
    /// List every scenario key that `--set` and scenario files take: its unit, valid range,
    /// value in the chosen scenario and meaning.
    Fields {
        /// Scenario whose values are listed.
        #[command(flatten)]
        input: ScenarioArgs,
        /// Print a JSON array instead of a table.
        #[arg(long)]
        json: bool,
    },
    /// Integrate the healthy scenario's dynamics once from static equilibrium with a given
    /// time step and print the record as JSON (convergence studies, comparisons with other
    /// integrators): wall time of the integration, steps, time, dynamic transmission error, and
    /// with `--problem` the system itself (parameters, packed mesh tables, initial state).
    Integrate {
        /// Scenario selection and overrides.
        #[command(flatten)]
        input: ScenarioArgs,
        /// Integration time step [s] (default: numerics.time_step).
        #[arg(long)]
        time_step: Option<f64>,
        /// Simulated time [s] (no transient is dropped).
        #[arg(long, default_value_t = 0.05)]
        duration: f64,
        /// Output sampling rate [Hz].
        #[arg(long, default_value_t = 20_000.0)]
        fs: f64,
        /// Repeats of the integration; the wall time reported is their median.
        #[arg(long, default_value_t = 3, value_parser = clap::value_parser!(u32).range(1..=1000))]
        repeats: u32,
        /// Also print the system (parameters, packed tables, initial state).
        #[arg(long)]
        problem: bool,
    },
    /// Time the core stages on the default scenario (median of repeats; the browser's
    /// counterpart is the page `index.html#timing`).
    Timing {
        /// Repeats per stage.
        #[arg(long, default_value_t = 5, value_parser = clap::value_parser!(u32).range(1..=1000))]
        repeats: u32,
        /// Print JSON instead of a table.
        #[arg(long)]
        json: bool,
    },
}

/// Where the scenario comes from.
#[derive(Debug, Args)]
pub struct ScenarioArgs {
    /// Start from a preset (see `gearwear presets`).
    #[arg(long, conflicts_with = "scenario")]
    pub preset: Option<String>,
    /// Start from a TOML scenario file.
    #[arg(long)]
    pub scenario: Option<PathBuf>,
    /// Override one value: dotted key = value in SI units, e.g. `--set gear.module=0.004`
    /// (repeatable); `gearwear fields` lists every key with its unit and range.
    #[arg(long = "set", value_name = "KEY=VALUE")]
    pub set: Vec<String>,
}

impl ScenarioArgs {
    /// Builds the scenario: preset or file, then every `--set` in order.
    pub fn load(&self) -> Result<Scenario, ScenarioError> {
        let mut s = match (&self.preset, &self.scenario) {
            (_, Some(path)) => {
                let text = std::fs::read_to_string(path).map_err(|e| {
                    ScenarioError::Parse(format!("cannot read {}: {e}", path.display()))
                })?;
                Scenario::from_toml_str(&text)?
            }
            (Some(name), None) => Scenario::preset(name)?,
            (None, None) => Scenario::default(),
        };
        for kv in &self.set {
            let (k, v) = kv.split_once('=').ok_or_else(|| ScenarioError::BadValue {
                key: kv.clone(),
                value: String::new(),
                expected: "KEY=VALUE".into(),
            })?;
            s.set(k.trim(), v)?;
        }
        Ok(s)
    }
}

/// Parses the process arguments and runs a subcommand if one is given.
pub fn main_entry() -> Entry {
    let cli = match Cli::try_parse() {
        Ok(c) => c,
        Err(e) => {
            let code = if e.use_stderr() { 2 } else { 0 };
            let _ = e.print();
            return Entry::Exit(code);
        }
    };
    let Some(command) = cli.command else {
        if let Some(Err(e)) = cli.preset.as_deref().map(Scenario::preset) {
            eprintln!("error: {e}");
            return Entry::Exit(2);
        }
        let is_scenario = cli.open.as_ref().is_none_or(|p| {
            p.extension()
                .is_some_and(|e| e.eq_ignore_ascii_case("toml"))
        });
        let recording = match &cli.open {
            Some(path) if !is_scenario => match std::fs::read(path) {
                Ok(b) => Some((
                    path.file_name()
                        .map_or("recording".into(), |n| n.to_string_lossy().into_owned()),
                    b,
                )),
                Err(e) => {
                    eprintln!("error: {}: {e}", path.display());
                    return Entry::Exit(2);
                }
            },
            _ => None,
        };
        let scenario = match &cli.open {
            None => None,
            Some(_) if !is_scenario => None,
            Some(path) => match std::fs::read_to_string(path)
                .map_err(|e| e.to_string())
                .and_then(|t| Scenario::from_toml_str(&t).map_err(|e| e.to_string()))
            {
                Ok(s) => Some(Box::new(s)),
                Err(e) => {
                    eprintln!("error: {}: {e}", path.display());
                    return Entry::Exit(2);
                }
            },
        };
        return Entry::App(crate::app::StartOptions {
            tab: cli.view.as_deref().map(view_tab),
            beside: cli.beside.as_deref().map(view_tab),
            preset: cli.preset,
            scenario,
            recording,
            export_dir: cli.export_dir,
        });
    };
    let mut out = std::io::stdout().lock();
    let mut err = std::io::stderr().lock();
    Entry::Exit(run(command, &mut out, &mut err))
}

/// The view named on the command line (the names are checked by clap).
fn view_tab(name: &str) -> crate::app::Tab {
    match name {
        "wear" => crate::app::Tab::Wear,
        "dynamics" => crate::app::Tab::Dynamics,
        "map" => crate::app::Tab::Map,
        "diagnosis" => crate::app::Tab::Diagnosis,
        "tsa" => crate::app::Tab::Tsa,
        _ => crate::app::Tab::Stiffness,
    }
}

/// Runs one command, writing results to `out` and messages to `err`; returns the exit code.
pub fn run(command: Command, out: &mut dyn Write, err: &mut dyn Write) -> i32 {
    let result = match command {
        Command::Tvms {
            input,
            points,
            json,
        } => input.load().map_err(GearwearError::from).and_then(|mut s| {
            if let Some(n) = points {
                s.numerics.tvms_points = n;
            }
            let r = stiffness_report(&s)?;
            Ok(if json {
                tvms_json(&s, &r)
            } else {
                tvms_table(&s, &r)
            })
        }),
        Command::Wear {
            input,
            revs,
            until_depth: Some(limit),
            max_revs,
            json,
        } => input.load().map_err(GearwearError::from).and_then(|s| {
            let revs = parse_revs(&revs)?;
            let v = s.validate()?;
            let life = v.wear_life(&revs, limit, max_revs)?;
            Ok(life_output(&s, &life, json))
        }),
        Command::Wear {
            input, revs, json, ..
        } => {
            input.load().map_err(GearwearError::from).and_then(|s| {
                let revs = parse_revs(&revs)?;
                let r = gearwear_core::wear_run(&s, &revs)?;
                Ok(if json {
                    wear_json(&r)
                } else {
                    wear_table(&s, &r)
                })
            })
        }
        Command::Map {
            input,
            speeds,
            torques,
            revs,
            sweep,
            json,
        } => input.load().map_err(GearwearError::from).and_then(|s| {
            use gearwear_core::pipeline::map::MapSweep;
            let speeds_rpm = parse_range(&speeds)?;
            let sweep = MapSweep::parse(&sweep).ok_or_else(|| {
                GearwearError::Input(format!(
                    "--sweep {sweep}: give independent, up, down or both"
                ))
            })?;
            let v = s.validate()?;
            let o = gearwear_core::pipeline::map::MapOptions {
                speeds_rpm,
                torques,
                revolutions: revs,
                sweep,
                ..Default::default()
            };
            let lanes = if sweep == MapSweep::UpDown { 2 } else { 1 };
            let total = o.speeds_rpm.len() * o.torques.len().max(1) * lanes;
            let bar = indicatif::ProgressBar::new(total as u64);
            bar.set_style(
                indicatif::ProgressStyle::with_template("map {bar:40} {pos}/{len} points {elapsed}")
                    .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
            );
            let m = gearwear_core::pipeline::map::operating_map_parallel(&v, &o, || bar.inc(1));
            bar.finish_and_clear();
            let m = m?;
            Ok(if json {
                serde_json::to_string_pretty(&m).unwrap_or_default() + "\n"
            } else {
                map_table(&m)
            })
        }),
        Command::Diagnose {
            input,
            records,
            unknown_gain,
            limit_depth,
            tsa,
        } => input
            .load()
            .map_err(GearwearError::from)
            .and_then(|s| run_diagnose(&s, &records, unknown_gain, limit_depth, &tsa)),
        Command::Reproduce { input, out, json } => {
            input.load().map_err(GearwearError::from).and_then(|s| {
                let o = reproduce::run(&s, &out)?;
                Ok(if json {
                    serde_json::to_string_pretty(&o).unwrap_or_default() + "\n"
                } else {
                    reproduce_table(&o, &out)
                })
            })
        }
        Command::Simulate {
            input,
            revs,
            duration,
            fs,
            json,
            csv,
        } => input.load().map_err(GearwearError::from).and_then(|s| {
            let revs = parse_revs(&revs)?;
            resolves_the_harmonics(&s, duration, fs)?;
            let r = gearwear_core::simulate_sweep(&s, &revs, duration, fs)?;
            if let Some(dir) = &csv {
                write_csv(dir, &r)
                    .map_err(|e| GearwearError::io(IoAction::Write, dir.display(), &e))?;
            }
            Ok(if json {
                simulate_json(&r)
            } else {
                simulate_table(&s, &r)
            })
        }),
        Command::Sweep {
            input,
            grid,
            shard,
            revs,
            duration,
            fs,
            out: out_path,
        } => input.load().map_err(GearwearError::from).and_then(|s| {
            let revs = parse_revs(&revs)?;
            let mut file: Box<dyn Write + Send> = match &out_path {
                Some(p) => Box::new(std::io::BufWriter::new(
                    std::fs::File::create(p)
                        .map_err(|e| GearwearError::io(IoAction::Write, p.display(), &e))?,
                )),
                None => Box::new(std::io::stdout()),
            };
            let summary = sweep::run(&s, &grid, shard.as_deref(), &revs, duration, fs, &mut *file)?;
            drop(file);
            let _ = writeln!(err, "{summary}");
            Ok(String::new())
        }),
        Command::Modes { input, json } => input.load().map_err(GearwearError::from).and_then(|s| {
            let (_, p) = gearwear_core::pipeline::healthy_problem(&s)?;
            let m = gearwear_core::dynamics::modal::modes(&p);
            let fm = p.mesh_frequency();
            Ok(if json {
                let v = json!({
                    "mesh_frequency_hz": fm,
                    "natural_frequencies_hz": m.iter().map(|x| x.frequency_hz).collect::<Vec<_>>(),
                    "modes": m,
                    "dof_names": gearwear_core::dynamics::modal::DOF_NAMES,
                });
                format!("{}\n", serde_json::to_string_pretty(&v).unwrap_or_default())
            } else {
                use std::fmt::Write as _;
                let mut t = format!(
                    "mesh frequency {fm:.2} Hz (harmonics 2x {:.1}, 3x {:.1} Hz)\n",
                    2.0 * fm,
                    3.0 * fm
                );
                let _ = writeln!(
                    t,
                    "{:>4} {:>12} {:>10}  dominant DOF",
                    "mode", "f [Hz]", "f / f_mesh"
                );
                for (i, md) in m.iter().enumerate() {
                    let (d, _) = md
                        .shape
                        .iter()
                        .enumerate()
                        .map(|(i, v)| (i, v.abs() * if i < 4 { 0.03 } else { 1.0 }))
                        .fold((0, 0.0), |a, b| if b.1 > a.1 { b } else { a });
                    let _ = writeln!(
                        t,
                        "{:>4} {:>12.2} {:>10.3}  {}",
                        i + 1,
                        md.frequency_hz,
                        md.frequency_hz / fm,
                        gearwear_core::dynamics::modal::DOF_NAMES[d]
                    );
                }
                t
            })
        }),
        Command::Friction {
            sr,
            ph_gpa,
            ve,
            r,
            s_um,
            nu0_cp,
        } => {
            let bad = [
                ("sr", sr),
                ("ph-gpa", ph_gpa),
                ("ve", ve),
                ("r", r),
                ("s-um", s_um),
                ("nu0-cp", nu0_cp),
            ]
            .iter()
            .find(|(k, v)| !v.is_finite() || (*k != "sr" && *v <= 0.0))
            .map(|(k, v)| {
                format!(
                    "--{k} = {v}: must be a finite number{}",
                    if *k == "sr" { "" } else { " > 0" }
                )
            });
            match bad {
                Some(msg) => Err(GearwearError::Scenario(ScenarioError::Parse(msg))),
                None => {
                    let mu = gearwear_core::contact::friction::xu2007(
                        &gearwear_core::contact::friction::FrictionInput {
                            slide_to_roll: sr,
                            hertz_pressure_pa: ph_gpa * 1e9,
                            entraining_speed: ve,
                            viscosity_pa_s: nu0_cp * 1e-3,
                            radius_m: r,
                            roughness_m: s_um * 1e-6,
                        },
                        None,
                    );
                    Ok(format!("{mu:.6}\n"))
                }
            }
        }
        Command::Tsa(a) => run_tsa(&a),
        Command::Rig {
            input,
            revs,
            out,
            length_revs,
            fs,
            fluctuation,
            fluctuation_hz,
            random_bandwidth,
            snr_db,
            tones,
            ppr,
            shaft,
            channel,
            seed,
            transfer,
        } => input.load().map_err(GearwearError::from).and_then(|s| {
            let bad = GearwearError::Input;
            let revs = parse_revs(&revs)?;
            let mut tone_list = Vec::new();
            for t in &tones {
                let (f, a) = t
                    .split_once(':')
                    .and_then(|(f, a)| Some((f.trim().parse().ok()?, a.trim().parse().ok()?)))
                    .ok_or_else(|| bad(format!("--tone `{t}`: expected FREQ_HZ:REL_AMPLITUDE")))?;
                tone_list.push(gearwear_core::rig::Tone {
                    frequency_hz: f,
                    relative_amplitude: a,
                });
            }
            use gearwear_core::rig::{Channel, Fluctuation, RigSettings, Shaft};
            let rig = RigSettings {
                channel: if channel == "pinion" { Channel::PinionY } else { Channel::GearY },
                shaft: if shaft == "gear" { Shaft::Gear } else { Shaft::Pinion },
                pulses_per_rev: ppr,
                revolutions: length_revs,
                sample_rate_hz: fs,
                speed_fluctuation: fluctuation,
                fluctuation: match random_bandwidth {
                    Some(b) => Fluctuation::Random { bandwidth_hz: b },
                    None => Fluctuation::Sine {
                        frequency_hz: fluctuation_hz,
                    },
                },
                snr_db: snr_db.is_finite().then_some(snr_db),
                tones: tone_list,
                seed,
                ..match transfer.as_str() {
                    "none" => RigSettings::default().direct(),
                    "housing" => RigSettings::default(),
                    path => {
                        let text = std::fs::read_to_string(path)
                            .map_err(|e| GearwearError::io(IoAction::Read, path, &e))?;
                        RigSettings {
                            transfer: gearwear_core::io::frf::read_frf_csv(&text)
                                .map_err(|e| bad(format!("--transfer {path}: {e}")))?,
                            ..RigSettings::default()
                        }
                    }
                }
            };
            // the recordings come in the sweep's order: sorted, each revolution count once
            let revs = gearwear_core::wear::checked_checkpoints(&revs)?;
            let recs = gearwear_core::pipeline::rig_sweep(&s.validate()?, &revs, &rig)?;
            let mut text = String::new();
            for (rv, r) in revs.iter().zip(&recs) {
                let path = if revs.len() == 1 {
                    out.clone()
                } else {
                    let stem = out.file_stem().and_then(|x| x.to_str()).unwrap_or("rig");
                    let ext = out.extension().and_then(|x| x.to_str()).unwrap_or("csv");
                    out.with_file_name(format!("{stem}-{rv}.{ext}"))
                };
                let wav = path.extension().is_some_and(|e| e.eq_ignore_ascii_case("wav"));
                let res = std::fs::File::create(&path)
                    .map_err(|e| e.to_string())
                    .and_then(|f| {
                        if wav {
                            gearwear_core::io::recording::write_wav(std::io::BufWriter::new(f), &r.recording)
                                .map_err(|e| e.to_string())
                        } else {
                            gearwear_core::io::recording::write_csv(f, &r.recording).map_err(|e| e.to_string())
                        }
                    });
                res.map_err(|message| GearwearError::Io {
                    action: IoAction::Write,
                    path: path.display().to_string(),
                    message,
                })?;
                text.push_str(&format!(
                    "{}: {} samples at {} Hz, {:.1} rpm tach shaft ({} teeth, {} pulses/rev), noise σ {:.4} m/s²; TSA with --ppr {} --teeth {}{}\n",
                    path.display(),
                    r.recording.vibration.len(),
                    r.recording.sample_rate,
                    r.mean_speed_rpm,
                    r.shaft_teeth,
                    r.pulses_per_rev,
                    r.noise_sigma,
                    r.pulses_per_rev,
                    r.shaft_teeth,
                    if wav { " --format wav --vib-col 0 --tach-col 1" } else { " --time-col 0 --vib-col 1 --tach-col 2" },
                ));
            }
            Ok(text)
        }),
        Command::Scenario { input } => input.load().map_err(GearwearError::from).and_then(|s| {
            gearwear_core::validate(&s)?;
            Ok(s.to_toml_string())
        }),
        Command::Fields { input, json } => input
            .load()
            .map_err(GearwearError::from)
            .map(|s| fields_listing(&s, json)),
        Command::Presets => Ok(PRESETS
            .iter()
            .map(|p| format!("{:<12} {}\n", p.name, (p.build)().source))
            .collect()),
        Command::Integrate {
            input,
            time_step,
            duration,
            fs,
            repeats,
            problem,
        } => input
            .load()
            .map_err(GearwearError::from)
            .and_then(|s| integrate(&s, time_step, duration, fs, repeats as usize, problem)),
        Command::Timing { repeats, json } => {
            gearwear_core::timing::core_timings(repeats as usize).map(|t| {
                if json {
                    serde_json::to_string_pretty(&t).unwrap_or_default() + "\n"
                } else {
                    t.iter()
                        .map(|x| format!("{:<30} {:>10.2} ms\n", x.stage, x.median_ms))
                        .collect()
                }
            })
        }
    };
    match result {
        Ok(text) => {
            // results on stdout, warnings and notes of a table on stderr (so a table or a
            // JSON document on stdout stays clean to parse or to pipe)
            let (mut keep, mut tell) = (String::with_capacity(text.len()), String::new());
            for line in text.split_inclusive('\n') {
                if line.starts_with("warning: ") || line.starts_with("note: ") {
                    tell.push_str(line);
                } else {
                    keep.push_str(line);
                }
            }
            if out.write_all(keep.as_bytes()).is_err() {
                return 1;
            }
            let _ = err.write_all(tell.as_bytes());
            0
        }
        Err(e) => {
            let _ = writeln!(err, "error: {e}");
            e.exit_code()
        }
    }
}

/// `FROM:TO:STEP` as the list of values (TO included when the steps land on it).
fn parse_range(text: &str) -> Result<Vec<f64>, GearwearError> {
    let bad = || {
        GearwearError::Input(format!(
            "--speeds {text}: give FROM:TO:STEP with 0 < FROM ≤ TO and STEP > 0, at most 10 000 values"
        ))
    };
    let parts: Vec<f64> = text
        .split(':')
        .map(|p| p.trim().parse::<f64>())
        .collect::<Result<_, _>>()
        .map_err(|_| bad())?;
    let [from, to, step] = parts[..] else {
        return Err(bad());
    };
    gearwear_core::pipeline::map::speed_range(from, to, step).ok_or_else(bad)
}

/// `gearwear map` as a table.
fn map_table(m: &gearwear_core::pipeline::map::OperatingMap) -> String {
    use std::fmt::Write as _;
    let mut t = String::new();
    let head = |t: &mut String, title: &str| {
        let _ = writeln!(t, "{title}");
        let _ = writeln!(
            t,
            "{:>10} {:>10} {:>8} {:>12} {:>9} {:>9} {:>9} {:>8}",
            "rpm", "T_p [N·m]", "K_v", "DTE rms [µm]", "1× [m/s²]", "2×", "3×", "loss"
        );
    };
    let sets: Vec<(&str, &Vec<gearwear_core::pipeline::map::MapPoint>)> =
        match (m.sweep, m.points_down.is_empty()) {
            (gearwear_core::pipeline::map::MapSweep::UpDown, false) => {
                vec![("sweep up", &m.points), ("sweep down", &m.points_down)]
            }
            (gearwear_core::pipeline::map::MapSweep::Up, _) => vec![("sweep up", &m.points)],
            (gearwear_core::pipeline::map::MapSweep::Down, _) => {
                vec![("sweep down", &m.points)]
            }
            _ => vec![("each point from static equilibrium", &m.points)],
        };
    for (title, points) in sets {
        head(&mut t, title);
        for p in points {
            let _ = writeln!(
                t,
                "{:>10.1} {:>10.1} {:>8.3} {:>12.4} {:>9.3} {:>9.3} {:>9.3} {:>8.3}",
                p.speed_rpm,
                p.pinion_torque,
                p.dynamic_factor,
                p.dte_rms_m * 1e6,
                p.harmonics_gear_y[0],
                p.harmonics_gear_y[1],
                p.harmonics_gear_y[2],
                p.contact_loss_fraction
            );
        }
    }
    for r in &m.resonances {
        let _ = writeln!(
            t,
            "resonance: {}× f_m = {:.0} Hz at {:.0} rpm (mesh participation {:.0} %)",
            r.harmonic,
            r.natural_frequency_hz,
            r.speed_rpm,
            100.0 * r.mesh_participation
        );
    }
    t
}

/// `gearwear reproduce`: the claims and the files written.
fn reproduce_table(o: &reproduce::Outcome, dir: &std::path::Path) -> String {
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

/// `gearwear fields`: the field table with the values of `s`.
fn fields_listing(s: &Scenario, json: bool) -> String {
    use gearwear_core::scenario::FIELDS;
    if json {
        let v: Vec<_> = FIELDS
            .iter()
            .map(|f| {
                json!({
                    "key": f.key,
                    "group": f.group.title(),
                    "label": f.label,
                    "unit": f.unit,
                    "accepts": f.accepts(),
                    "value": f.value_text(s),
                    "description": f.tooltip,
                })
            })
            .collect();
        return format!("{}\n", serde_json::to_string_pretty(&v).unwrap_or_default());
    }
    use std::fmt::Write as _;
    let mut t = String::new();
    let mut group = None;
    for f in FIELDS {
        if group != Some(f.group) {
            let _ = writeln!(t, "\n[{}]", f.group.title());
            group = Some(f.group);
        }
        let _ = writeln!(
            t,
            "  {:<36} {:<14} {:<44} {}",
            f.key,
            f.value_text(s),
            f.accepts(),
            f.label
        );
    }
    t
}

/// `gearwear integrate`: one timed integration of the healthy problem, as JSON.
fn integrate(
    s: &Scenario,
    time_step: Option<f64>,
    duration: f64,
    fs: f64,
    repeats: usize,
    with_problem: bool,
) -> Result<String, GearwearError> {
    use gearwear_core::dynamics::{DynamicsOptions, simulate};
    let (_, p) = gearwear_core::pipeline::healthy_problem(s)?;
    let o = DynamicsOptions {
        time_step: time_step.unwrap_or(s.numerics.time_step),
        transient: 0.0,
        ..DynamicsOptions::of(s, Some(duration), Some(fs))
    };
    let mut times = Vec::new();
    let mut r = None;
    for _ in 0..repeats.max(1) {
        let start = std::time::Instant::now();
        let out = simulate(&p, &o)?;
        times.push(start.elapsed().as_secs_f64() * 1e3);
        r = Some(out);
    }
    let r = r.expect("at least one repeat");
    times.sort_by(f64::total_cmp);
    let mut v = serde_json::json!({
        "time_step_s": o.time_step,
        "wall_ms": times[times.len() / 2],
        "steps": r.steps,
        "sample_rate_hz": r.sample_rate_hz,
        "time_s": r.time_s,
        "dte_m": r.dte_m,
        "warnings": r.warnings,
    });
    if with_problem {
        v["problem"] = serde_json::json!({
            "base_radius_m": p.base_radius,
            "teeth": p.teeth,
            "coupling_stiffness_nm_per_rad": p.coupling_stiffness,
            "coupling_damping_nms_per_rad": p.coupling_damping,
            "bearing_stiffness_n_per_m": p.bearing_stiffness,
            "bearing_damping_ns_per_m": p.bearing_damping,
            "mesh_damping_ns_per_m": p.mesh_damping,
            "pinion_torque_nm": p.pinion_torque,
            "speed_rad_per_s": p.speed,
            "drive": format!("{:?}", p.drive),
            "regulator_gain_nms_per_rad": p.regulator_gain,
            "constant_mesh_stiffness_n_per_m": p.tables.constant_mesh_stiffness,
            "packed": p.packed(),
            "initial_state": p.equilibrium().to_vec(),
        });
    }
    Ok(serde_json::to_string(&v).unwrap_or_default() + "\n")
}

/// Arguments of `gearwear tsa`.
#[derive(Debug, Args)]
pub struct TsaArgs {
    /// Recording file (`tsa`; `diagnose` takes `--record FILE@AGE` instead).
    #[arg(long)]
    input: Option<PathBuf>,
    /// File format: csv (delimited text), phm09 (PHM 2009 gearbox, 3 columns, 66.67 kHz,
    /// 10 pulses/rev), wav.
    #[arg(long, default_value = "csv", value_parser = ["csv", "phm09", "wav"])]
    format: String,
    /// Sample rate [Hz] for CSV without a time column (not with --time-col: the time column
    /// sets the rate).
    #[arg(long, conflicts_with = "time_col")]
    fs: Option<f64>,
    /// CSV: column of the time [s], by 0-based number or header name. Its values are the
    /// record's clock: pulse times (--pulses) are read on the same clock.
    #[arg(long)]
    time_col: Option<Column>,
    /// Column (CSV: 0-based number or header name) or channel (WAV: number) of the
    /// vibration signal.
    #[arg(long, default_value = "1")]
    vib_col: Column,
    /// Column (CSV: number or header name) or channel (WAV: number) of the raw tach waveform.
    #[arg(long)]
    tach_col: Option<Column>,
    /// PHM 2009: accelerometer to use.
    #[arg(long, default_value = "input", value_parser = ["input", "output"])]
    phm_channel: String,
    /// File of tach pulse times [s], one per line (instead of a tach channel), on the record's
    /// clock: the values of its time column, or seconds from its first sample without one.
    #[arg(long)]
    pulses: Option<PathBuf>,
    /// Nominal speed [rpm] of the shaft named by --speed-shaft (default the input shaft).
    /// Without a tach the shaft angle is estimated from the phase of a mesh line found within
    /// ±3 % of it (docs/model.md §8.3); with a tach or pulses it is checked against them.
    #[arg(long)]
    nominal_rpm: Option<f64>,
    /// Tach pulses per revolution of the averaged shaft (PHM 2009: 10; otherwise 1).
    #[arg(long)]
    ppr: Option<usize>,
    /// Teeth of the gear on the averaged shaft (a one-stage train whose mate is not
    /// described; mesh order = teeth). Give this or --train.
    #[arg(long, conflicts_with = "train", required_unless_present = "train")]
    teeth: Option<u32>,
    /// The recorded gear train, stages DRIVER:DRIVEN from the input, e.g. 32:80,48:64
    /// (docs/model.md §8.4). Every shaft's speed and every mesh's order are listed.
    #[arg(long)]
    train: Option<String>,
    /// Shaft to average: a 1-based number or input / intermediate / output (default input).
    #[arg(long)]
    shaft: Option<String>,
    /// Shaft whose --nominal-rpm is given: a number or a name as for --shaft (default input).
    #[arg(long)]
    speed_shaft: Option<String>,
    /// Tacholess: the mesh (1-based stage) whose line is followed (default: the best).
    #[arg(long)]
    tacho_mesh: Option<usize>,
    /// Tacholess: the harmonic of that mesh followed (default: the lowest of the strong,
    /// isolated ones).
    #[arg(long)]
    tacho_harmonic: Option<u32>,
    /// Tacholess: half-width of the demodulation band in orders of the averaged shaft
    /// (default: ±0.5, narrowed clear of the train's other strong lines).
    #[arg(long)]
    tacho_band: Option<f64>,
    /// Tacholess: the range searched around the nominal speed [%].
    #[arg(long, default_value_t = 3.0)]
    tacho_search_pct: f64,
    /// Unit of the vibration signal, printed with every amplitude (default: the record's
    /// unit, unnamed).
    #[arg(long)]
    unit: Option<String>,
    /// Angle samples per revolution (default: a power of two ≥ 12 × teeth and ≥ 256).
    #[arg(long)]
    samples_per_rev: Option<usize>,
    /// Average at most this many revolutions.
    #[arg(long)]
    max_revs: Option<usize>,
    /// Average blocks of this many revolutions (e.g. the hunting period); orders are then
    /// counted per block.
    #[arg(long, default_value_t = 1)]
    block_revs: usize,
    /// Interpolation at the resampling instants (sinc: Lanczos-8, near-exact below the band
    /// limit; cubic: Catmull–Rom, faster, a few per cent low near 0.25 of the sample rate).
    #[arg(long, default_value = "sinc", value_parser = ["linear", "cubic", "sinc"])]
    interpolation: String,
    /// Shaft phase between tach pulses: the cubic through four pulses, or linear in time (the
    /// classical TSA; docs/model.md §8.2).
    #[arg(long, default_value = "cubic", value_parser = ["cubic", "linear"])]
    pulse_phase: String,
    /// Band limit before resampling as a fraction of the sample rate, or `none`. The default
    /// (0.25) is raised where its FIR would cut a mesh harmonic the report uses (3× and its
    /// sidebands: passed within 0.1 %); a value given is kept, with a warning where it cuts
    /// (docs/model.md §8.2).
    #[arg(long)]
    band_limit: Option<String>,
    /// Print JSON.
    #[arg(long)]
    json: bool,
}

fn run_tsa(a: &TsaArgs) -> Result<String, GearwearError> {
    let input = a
        .input
        .clone()
        .ok_or_else(|| GearwearError::Input("tsa: give the recording with --input FILE".into()))?;
    let (_, r) = tsa_report(a, &input)?;
    tsa_output(a, &r)
}

/// Reads `input` with the layout of `a` and runs the one recording analysis on it
/// (`signal::analysis`): the recording and what the analysis found.
fn tsa_report(
    a: &TsaArgs,
    input: &std::path::Path,
) -> Result<
    (
        gearwear_core::signal::Recording,
        gearwear_core::signal::analysis::RecordingAnalysis,
    ),
    GearwearError,
> {
    use gearwear_core::io::recording::{
        CsvLayout, PHM09_PULSES_PER_REV, Phm09Channel, read_csv, read_csv_header, read_phm09,
        read_wav,
    };
    use gearwear_core::signal::analysis::{
        AnalysisSettings, AngleSource, TachoOptions, analyse_recording,
    };
    use gearwear_core::signal::report::TsaSettings;
    use gearwear_core::signal::train::GearTrain;
    use gearwear_core::signal::tsa::{Interpolation, PulsePhase};
    let bad = GearwearError::Input;
    let train: GearTrain = match (&a.train, a.teeth) {
        (Some(t), _) => t
            .parse()
            .map_err(|e: String| bad(format!("--train: {e}")))?,
        (None, Some(z)) => GearTrain::gear(z),
        (None, None) => return Err(bad("give --teeth or --train".into())),
    };
    train.check().map_err(|e| bad(format!("--train: {e}")))?;
    let shaft_of = |flag: &str, v: &Option<String>| -> Result<usize, GearwearError> {
        match v {
            Some(v) => train
                .shaft_index(v)
                .map_err(|e| bad(format!("{flag}: {e}"))),
            None => Ok(0),
        }
    };
    let shaft = shaft_of("--shaft", &a.shaft)?;
    let speed_shaft = shaft_of("--speed-shaft", &a.speed_shaft)?;
    if let Some(m) = a.tacho_mesh
        && (m == 0 || m > train.stages.len())
    {
        return Err(bad(format!(
            "--tacho-mesh {m}: the train has {} stage{} (1..={})",
            train.stages.len(),
            if train.stages.len() == 1 { "" } else { "s" },
            train.stages.len()
        )));
    }
    if !(a.tacho_search_pct.is_finite() && a.tacho_search_pct > 0.0 && a.tacho_search_pct <= 30.0) {
        return Err(bad(format!(
            "--tacho-search-pct {}: give a range in (0, 30] %",
            a.tacho_search_pct
        )));
    }
    let open = || {
        std::fs::File::open(input)
            .map_err(|e| GearwearError::io(IoAction::Read, input.display(), &e))
    };
    let header = if a.format == "csv" {
        read_csv_header(open()?).map_err(|e| bad(format!("{}: {e}", input.display())))?
    } else {
        None
    };
    let col = |c: &Column| {
        c.resolve(header.as_deref())
            .map_err(|e| bad(format!("{}: {e}", input.display())))
    };
    let vib_col = col(&a.vib_col)?;
    let tach_col = a.tach_col.as_ref().map(&col).transpose()?;
    let time_col = a.time_col.as_ref().map(&col).transpose()?;
    let file = open()?;
    let rec = match a.format.as_str() {
        "phm09" => read_phm09(
            file,
            if a.phm_channel == "output" {
                Phm09Channel::Output
            } else {
                Phm09Channel::Input
            },
        ),
        "wav" => read_wav(file, vib_col, tach_col),
        _ => read_csv(
            file,
            &CsvLayout {
                time_col,
                vib_col,
                tach_col,
                sample_rate: a.fs,
            },
        ),
    }
    .map_err(|e| bad(format!("{}: {e}", input.display())))?;
    let pulse_list = match &a.pulses {
        Some(path) => {
            let text = std::fs::read_to_string(path)
                .map_err(|e| GearwearError::io(IoAction::Read, path.display(), &e))?;
            let mut v = Vec::new();
            for (i, l) in text.lines().enumerate() {
                let l = l.trim();
                if l.is_empty() || l.starts_with('#') {
                    continue;
                }
                v.push(
                    l.parse::<f64>()
                        .ok()
                        .filter(|t| t.is_finite())
                        .ok_or_else(|| {
                            bad(format!(
                                "{} line {}: `{l}` is not a time in s",
                                path.display(),
                                i + 1
                            ))
                        })?,
                );
            }
            Some(v)
        }
        None => None,
    };
    let ppr = a.ppr.unwrap_or(if a.format == "phm09" {
        PHM09_PULSES_PER_REV
    } else {
        1
    });
    let source = match (&pulse_list, rec.tach.is_some(), a.nominal_rpm) {
        (Some(p), _, _) => AngleSource::Pulses {
            times: p,
            per_rev: ppr,
        },
        (None, true, _) => AngleSource::Tach { per_rev: ppr },
        (None, false, Some(_)) => AngleSource::TachoLess,
        (None, false, None) => {
            return Err(bad(format!(
                "{}: no tach column and no pulse file: give --tach-col, --pulses, or --nominal-rpm for the tacholess estimate",
                input.display()
            )));
        }
    };
    let settings = AnalysisSettings {
        train: train.clone(),
        shaft,
        speed_shaft,
        nominal_rpm: a.nominal_rpm,
        tacho: TachoOptions {
            mesh: a.tacho_mesh.map(|m| m - 1),
            harmonic: a.tacho_harmonic,
            band_orders: a.tacho_band,
            search: a.tacho_search_pct / 100.0,
        },
        tsa: TsaSettings {
            samples_per_rev: a.samples_per_rev,
            max_revolutions: a.max_revs,
            block_revolutions: a.block_revs,
            interpolation: match a.interpolation.as_str() {
                "linear" => Interpolation::Linear,
                "cubic" => Interpolation::Cubic,
                _ => Interpolation::Sinc,
            },
            pulse_phase: match a.pulse_phase.as_str() {
                "linear" => PulsePhase::Linear,
                _ => PulsePhase::Cubic,
            },
            band_limit: match a.band_limit.as_deref() {
                None => TsaSettings::default().band_limit,
                Some("none") => None,
                Some(v) => Some(v.parse::<f64>().map_err(|_| {
                    bad(format!(
                        "--band-limit {v}: give a fraction of the sample rate in (0, 0.5] or none"
                    ))
                })?),
            },
            band_limit_raise: a.band_limit.is_none(),
            ..TsaSettings::default()
        },
    };
    let r = analyse_recording(&rec, source, &settings, None)
        .map_err(|e| bad(format!("{}: {e}", input.display())))?;
    Ok((rec, r))
}

/// `gearwear diagnose`: TSA of every recording, the model trend once, the fit.
fn run_diagnose(
    s: &Scenario,
    records: &[String],
    unknown_gain: bool,
    limit_depth: f64,
    a: &TsaArgs,
) -> Result<String, GearwearError> {
    use gearwear_core::pipeline::diagnose::{
        DiagnoseOptions, ModelTrend, check_recordings, fit_wear, observe, parse_age, trend_span,
    };
    let v = s.validate()?;
    let mut obs = Vec::new();
    let mut items = Vec::new();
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
        let (rec, an) = tsa_report(a, path)?;
        obs.push(observe(file, revs, &rec, &an.tsa, &an.settings)?);
        items.push((file, revs, an.tsa.speed_rpm.mean));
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
    let o = DiagnoseOptions {
        unknown_gain,
        limit_depth_m: limit_depth,
        ..DiagnoseOptions::default()
    };
    // the trend to 4× the last age at the scenario's k₀ covers k up to 4 k₀
    let trend = ModelTrend::new(&v, trend_span(last), o.trend_points)?;
    let d = fit_wear(&trend, &obs, &o)?;
    let hours = d.life_revolutions.map(|n| n / 60.0 / s.operating.speed_rpm);
    let mut out = serde_json::to_value(&d).unwrap_or_default();
    out["life_hours"] = json!(hours);
    out["recordings"] = json!(records);
    out["observations"] = json!(obs);
    Ok(serde_json::to_string_pretty(&out).unwrap_or_default() + "\n")
}

/// `gearwear tsa`'s output of analysis `an`.
fn tsa_output(
    a: &TsaArgs,
    an: &gearwear_core::signal::analysis::RecordingAnalysis,
) -> Result<String, GearwearError> {
    let r = &an.tsa;
    let warnings: Vec<String> = r.warnings.iter().map(|w| w.message.clone()).collect();
    let unit = a
        .unit
        .clone()
        .unwrap_or_else(|| "unit of the record".into());
    let shaft = an.shafts.iter().find(|s| s.averaged);
    let train = if a.train.is_some() {
        Some(
            an.meshes
                .iter()
                .map(|m| m.teeth())
                .collect::<Vec<_>>()
                .join(","),
        )
    } else {
        None
    };
    if a.json {
        let v = json!({
            "unit": unit,
            "train": train,
            "shaft": shaft.map(|s| s.name.clone()),
            "revolutions_averaged": r.revolutions_averaged,
            "samples_per_rev": r.samples_per_rev,
            "block_revolutions": r.block_revolutions,
            "pulses": r.pulses,
            "pulses_per_rev": an.settings.pulses_per_rev,
            "mesh_harmonics": r.mesh_harmonics,
            "indicators": r.indicators,
            "difference_rms": an.difference_rms,
            "speed_rpm": r.speed_rpm,
            "shafts": an.shafts,
            "meshes": an.meshes,
            "tacholess": an.tacho,
            "band_limit": r.band_limit,
            "warnings": warnings,
        });
        Ok(format!(
            "{}\n",
            serde_json::to_string_pretty(&v).unwrap_or_default()
        ))
    } else {
        use std::fmt::Write as _;
        let mut t = format!(
            "TSA of {}: {} revolutions × {} samples (averaged shaft: {}), speed {:.1} rpm (min {:.1}, max {:.1})\n",
            a.input
                .as_deref()
                .unwrap_or(std::path::Path::new("-"))
                .display(),
            r.revolutions_averaged,
            r.samples_per_rev,
            shaft.map_or("averaged".into(), |s| s.name.clone()),
            r.speed_rpm.mean,
            r.speed_rpm.min,
            r.speed_rpm.max,
        );
        match &an.tacho {
            Some(q) => {
                let _ = writeln!(
                    t,
                    "shaft angle without a tach: mesh {} harmonic {} at {:.1} Hz, band ±{:.2} orders (±{:.1} Hz), line SNR {:.1} dB, phase residual {:.3} rad, speed {:.1}–{:.1} rpm (nominal {:.1} rpm of {}, measured {:.1})",
                    q.stage + 1,
                    q.harmonic,
                    q.carrier_hz,
                    q.band_orders,
                    q.band_hz,
                    q.line_snr_db,
                    q.phase_residual_rad,
                    q.min_rpm,
                    q.max_rpm,
                    q.nominal_rpm,
                    q.speed_shaft,
                    q.speed_shaft_rpm
                );
            }
            None => {
                let _ = writeln!(
                    t,
                    "shaft angle from {} tach pulses, {} a revolution",
                    r.pulses, an.settings.pulses_per_rev
                );
            }
        }
        if an.shafts.len() > 1 {
            let _ = writeln!(t, "shafts:");
            for s in &an.shafts {
                let _ = writeln!(
                    t,
                    "  {:<13} {:>9.1} rpm  order {:.4} of the averaged shaft{}",
                    s.name,
                    s.speed_rpm,
                    s.order,
                    if s.averaged { " (averaged)" } else { "" }
                );
            }
            let _ = writeln!(t, "meshes:");
            for m in &an.meshes {
                let teeth = m.teeth();
                match m.harmonics {
                    Some(h) => {
                        let _ = writeln!(
                            t,
                            "  stage {} ({teeth}) {:>8.1} Hz  order {:.0}: 1x {:.5} 2x {:.5} 3x {:.5} [{unit}]",
                            m.stage, m.frequency_hz, m.order, h[0], h[1], h[2]
                        );
                    }
                    None => {
                        let _ = writeln!(
                            t,
                            "  stage {} ({teeth}) {:>8.1} Hz  order {:.4}: not synchronous with the averaged shaft (averaged out)",
                            m.stage, m.frequency_hz, m.order
                        );
                    }
                }
            }
        }
        if let Some(b) = r.band_limit {
            let _ = writeln!(t, "band limit {b:.4} of the sample rate");
        }
        let _ = writeln!(
            t,
            "mesh harmonics (order {}) 1x {:.5} 2x {:.5} 3x {:.5} [{unit}]",
            an.settings.teeth, r.mesh_harmonics[0], r.mesh_harmonics[1], r.mesh_harmonics[2],
        );
        for (name, v) in r.indicators.table() {
            let u = match name {
                "RMS" | "peak" => format!(" [{unit}]"),
                _ => String::new(),
            };
            let _ = writeln!(
                t,
                "{name:<15} {}{u}",
                v.map_or("undefined (no variation)".to_string(), |x| format!(
                    "{x:.5}"
                ))
            );
        }
        let _ = writeln!(
            t,
            "{:<15} {:.5} [{unit}]",
            "difference RMS", an.difference_rms
        );
        for w in &warnings {
            let _ = writeln!(t, "note: {w}");
        }
        Ok(t)
    }
}

/// Refuses a kept duration or an output rate that cannot resolve the mesh harmonics 1×–3×
/// `simulate` reports (they would print as zeros or aliases): at least one pinion revolution
/// kept, and an output rate above twice the 3× mesh frequency. The message says what would do.
fn resolves_the_harmonics(
    s: &Scenario,
    duration: Option<f64>,
    fs: Option<f64>,
) -> Result<(), GearwearError> {
    let o = gearwear_core::dynamics::DynamicsOptions::of(s, duration, fs);
    let rev_s = s.operating.speed_rpm / 60.0;
    let mesh = f64::from(s.gear.teeth_pinion) * rev_s;
    if !(rev_s > 0.0 && mesh.is_finite()) {
        return Ok(()); // the scenario's own validation names a bad speed
    }
    if o.output_rate <= 6.0 * mesh {
        return Err(GearwearError::Input(format!(
            "output rate {} Hz cannot resolve the mesh harmonics 1×–3× (mesh {:.1} Hz, 3× at {:.0} Hz): give --fs above {:.0} Hz (twice the 3× mesh frequency)",
            o.output_rate,
            mesh,
            3.0 * mesh,
            6.0 * mesh
        )));
    }
    let revs = o.duration * rev_s;
    if revs < 1.0 {
        return Err(GearwearError::Input(format!(
            "duration {} s keeps {revs:.2} pinion revolutions at {} rpm: the mesh harmonics need at least one whole revolution, give --duration ≥ {:.3} s (the default keeps numerics.analysis_revolutions)",
            o.duration,
            s.operating.speed_rpm,
            1.0 / rev_s
        )));
    }
    Ok(())
}

/// Mean of `v` (0 for none).
fn mean(v: &[f64]) -> f64 {
    v.iter().sum::<f64>() / v.len().max(1) as f64
}

/// Root mean square of `v` about zero (0 for none).
fn rms_about_zero(v: &[f64]) -> f64 {
    (v.iter().map(|x| x * x).sum::<f64>() / v.len().max(1) as f64).sqrt()
}

fn simulate_json(r: &gearwear_core::SimulationReport) -> String {
    let cps: Vec<_> = r
        .states
        .iter()
        .map(|st| {
            json!({
                "revolutions": st.revolutions,
                "harmonics": { "gear_y": st.harmonics_gear_y, "pinion_y": st.harmonics_pinion_y, "unit": "m/s²" },
                "rms": { "gear_y": st.rms_gear_y, "pinion_y": st.rms_pinion_y },
                "contact_loss_fraction": st.signals.contact_loss_fraction,
                "mesh_stiffness_mean_n_per_m": mean(&st.signals.k_mesh_n_per_m),
                "friction_coefficient_mean": mean(&st.signals.mu),
                "friction_force_rms_n": rms_about_zero(&st.signals.friction_force_n),
                "sample_rate_hz": st.signals.sample_rate_hz,
                "warnings": st.signals.warnings.iter().map(|w| w.message.clone()).collect::<Vec<_>>(),
            })
        })
        .collect();
    let v = json!({
        "mesh_frequency_hz": r.mesh_frequency_hz,
        "natural_frequencies_hz": r.modes.iter().map(|m| m.frequency_hz).collect::<Vec<_>>(),
        "checkpoints": cps,
        "warnings": r.warnings.iter().map(|w| w.message.clone()).collect::<Vec<_>>(),
    });
    format!("{}\n", serde_json::to_string_pretty(&v).unwrap_or_default())
}

fn simulate_table(s: &Scenario, r: &gearwear_core::SimulationReport) -> String {
    use std::fmt::Write as _;
    let mut t = format!(
        "gearwear simulate — {}: mesh frequency {:.2} Hz; natural frequencies {} Hz\n",
        s.name,
        r.mesh_frequency_hz,
        r.modes
            .iter()
            .map(|m| format!("{:.0}", m.frequency_hz))
            .collect::<Vec<_>>()
            .join(", ")
    );
    let _ = writeln!(
        t,
        "{:>12} {:>12} {:>12} {:>12} {:>12} {:>10}",
        "revolutions", "gear_y 1x", "2x", "3x", "rms", "[m/s²]"
    );
    for st in &r.states {
        let h = &st.harmonics_gear_y;
        let _ = writeln!(
            t,
            "{:>12.4e} {:>12.4} {:>12.4} {:>12.4} {:>12.4}",
            st.revolutions, h[0], h[1], h[2], st.rms_gear_y
        );
    }
    for w in &r.warnings {
        let _ = writeln!(t, "warning: {}", w.message);
    }
    t
}

fn write_csv(dir: &std::path::Path, r: &gearwear_core::SimulationReport) -> std::io::Result<()> {
    use std::io::Write as _;
    std::fs::create_dir_all(dir)?;
    for (i, st) in r.states.iter().enumerate() {
        let g = &st.signals;
        std::fs::write(
            dir.join(format!("signals_{i:02}.csv")),
            gearwear_core::io::export::signals_csv(g, st.revolutions),
        )?;
        let (fr, a) = gearwear_core::signal::spectrum::amplitude_spectrum(
            &g.accel_gear_y,
            g.sample_rate_hz,
            gearwear_core::signal::spectrum::Window::Hann,
        );
        let (_, ap) = gearwear_core::signal::spectrum::amplitude_spectrum(
            &g.accel_pinion_y,
            g.sample_rate_hz,
            gearwear_core::signal::spectrum::Window::Hann,
        );
        let mut f = std::io::BufWriter::new(std::fs::File::create(
            dir.join(format!("spectrum_{i:02}.csv")),
        )?);
        writeln!(
            f,
            "# revolutions = {}, Hann window, amplitude spectrum",
            st.revolutions
        )?;
        writeln!(f, "frequency_hz,gear_y_m_s2,pinion_y_m_s2")?;
        for k in 0..fr.len() {
            writeln!(f, "{},{},{}", fr[k], a[k], ap[k])?;
        }
    }
    Ok(())
}

fn parse_revs(revs: &[String]) -> Result<Vec<f64>, GearwearError> {
    revs.iter()
        .enumerate()
        .map(|(i, r)| {
            r.trim().parse::<f64>().map_err(|_| {
                GearwearError::Wear(gearwear_core::wear::WearError::BadCheckpoints(format!(
                    "revs[{i}] = `{r}` is not a number"
                )))
            })
        })
        .collect()
}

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

fn wear_json(r: &gearwear_core::wear::WearResult) -> String {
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

/// `wear --until-depth`: the life and the checkpoints on the way.
fn life_output(s: &Scenario, l: &gearwear_core::pipeline::WearLife, json: bool) -> String {
    let hours = l.life_revolutions.map(|n| n / s.operating.speed_rpm / 60.0);
    if json {
        let mut v: serde_json::Value =
            serde_json::from_str(&wear_json(&l.wear)).unwrap_or_default();
        v["limit_depth_m"] = json!(l.limit_m);
        v["life_revolutions"] = json!(l.life_revolutions);
        v["life_hours"] = json!(hours);
        v["operating_speed_rpm"] = json!(s.operating.speed_rpm);
        v["worn_through_at_revolutions"] = json!(l.worn_through_at.as_ref().map(|w| w.0));
        v["worn_through"] = json!(l.worn_through_at.as_ref().map(|w| w.1.clone()));
        let mut t = serde_json::to_string_pretty(&v).unwrap_or_default();
        t.push('\n');
        t
    } else {
        let mut t = wear_table(s, &l.wear);
        t += &match (l.life_revolutions, &l.worn_through_at) {
            (Some(n), _) => format!(
                "life to {:.2} µm: {n:.4e} pinion revolutions ({:.1} h at {} rpm)\n",
                l.limit_m * 1e6,
                hours.unwrap_or(0.0),
                s.operating.speed_rpm
            ),
            (None, Some((n, why))) => format!("worn through at {n:.4e} revolutions: {why}\n"),
            (None, None) => format!(
                "the depth limit {:.2} µm is not reached within the revolution limit\n",
                l.limit_m * 1e6
            ),
        };
        t
    }
}

fn wear_table(s: &Scenario, r: &gearwear_core::wear::WearResult) -> String {
    use std::fmt::Write as _;
    let mut t = String::new();
    let _ = writeln!(
        t,
        "gearwear wear — {} (k = {:.3e} m²/N, T_p = {} N·m, {} rpm)",
        s.name, s.wear.coefficient, s.operating.pinion_torque, s.operating.speed_rpm
    );
    let _ = writeln!(
        t,
        "{:>12} {:>6} {:>14} {:>14} {:>14} {:>14} {:>12}",
        "revolutions",
        "steps",
        "pinion max µm",
        "at r [mm]",
        "gear max µm",
        "at r [mm]",
        "k_m mean"
    );
    for c in &r.checkpoints {
        let _ = writeln!(
            t,
            "{:>12.4e} {:>6} {:>14.3} {:>14.3} {:>14.3} {:>14.3} {:>12.4e}",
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
        "\n{:>12} {:>14} {:>16} {:>16}",
        "revolutions", "tangent k mean", "static TE mean µm", "static TE p-p µm"
    );
    for c in &r.checkpoints {
        let _ = writeln!(
            t,
            "{:>12.4e} {:>14.4e} {:>16.3} {:>16.3}",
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

fn tvms_json(s: &Scenario, r: &StiffnessReport) -> String {
    let m = &r.mesh;
    let v = json!({
        "scenario": s.name,
        "contact_ratio": r.pair.contact_ratio,
        "working_pressure_angle_deg": r.pair.working_pressure_angle.to_degrees(),
        "centre_distance_m": r.pair.centre_distance,
        "tip_shortening": r.pair.tip_shortening,
        "radii_m": {
            "reference": [r.pair.pinion.pitch_radius, r.pair.gear.pitch_radius],
            "working_pitch": [r.pair.pinion.working_pitch_radius, r.pair.gear.working_pitch_radius],
            "base": [r.pair.pinion.base_radius, r.pair.gear.base_radius],
            "tip": [r.pair.pinion.tip_radius, r.pair.gear.tip_radius],
            "root": [r.pair.pinion.root_radius, r.pair.gear.root_radius],
        },
        "mesh_period_rad": m.period_rad,
        "hertz_n_per_m": m.hertz_n_per_m,
        "line_of_action_m": r.pair.loa,
        "mesh_stiffness": {
            "angle_rad": m.angle_rad,
            "k_n_per_m": m.k_n_per_m,
            "pairs_in_contact": m.pairs_in_contact,
        },
        "summary": m.summary,
        "iso6336": {
            "c_prime_th": r.iso.c_prime_th,
            "c_prime": r.iso.c_prime,
            "c_gamma_alpha": r.iso.c_gamma_alpha,
            "c_gamma_alpha_n_per_m": r.iso.c_gamma_alpha_n_per_m,
            "unit": "N/(mm·µm)",
        },
        "design_tip_relief_m": gearwear_core::stiffness::iso6336::design_relief_amount(
            &r.iso,
            s.operating.pinion_torque / r.pair.pinion.base_radius,
        ),
        "warnings": r.warnings.iter().map(|w| w.message.clone()).collect::<Vec<_>>(),
    });
    let mut text = serde_json::to_string_pretty(&v).unwrap_or_default();
    text.push('\n');
    text
}

fn tvms_table(s: &Scenario, r: &StiffnessReport) -> String {
    use std::fmt::Write as _;
    let m = &r.mesh;
    let mut t = String::new();
    let g = &s.gear;
    let _ = writeln!(
        t,
        "gearwear tvms — {} ({}/{} teeth, m {} mm, α0 {}°, W {} mm)",
        s.name,
        g.teeth_pinion,
        g.teeth_gear,
        g.module * 1e3,
        g.pressure_angle_deg,
        g.face_width * 1e3
    );
    let _ = writeln!(t, "contact ratio          {:.4}", r.pair.contact_ratio);
    let _ = writeln!(t, "Hertz k_h              {:.4e} N/m", m.hertz_n_per_m);
    let _ = writeln!(
        t,
        "single zone min / max  {:.4e} / {:.4e} N/m",
        m.summary.single_min, m.summary.single_max
    );
    let _ = writeln!(
        t,
        "double zone min / max  {:.4e} / {:.4e} N/m",
        m.summary.double_min, m.summary.double_max
    );
    let _ = writeln!(t, "mean                   {:.4e} N/m", m.summary.mean);
    let _ = writeln!(
        t,
        "ISO 6336-1             c'_th {:.4}  c' {:.4}  c_γα {:.4} N/(mm·µm)  (c_γα·b = {:.4e} N/m)",
        r.iso.c_prime_th, r.iso.c_prime, r.iso.c_gamma_alpha, r.iso.c_gamma_alpha_n_per_m
    );
    let _ = writeln!(t, "\n  angle [deg]   pairs   k_m [N/m]");
    let step = (m.angle_rad.len() / 20).max(1);
    for i in (0..m.angle_rad.len()).step_by(step) {
        let _ = writeln!(
            t,
            "  {:>10.4}   {:>5}   {:.4e}",
            m.angle_rad[i].to_degrees(),
            m.pairs_in_contact[i],
            m.k_n_per_m[i]
        );
    }
    for w in &r.warnings {
        let _ = writeln!(t, "warning: {}", w.message);
    }
    t
}
