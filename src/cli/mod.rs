//! The command-line interface: headless runs over the same core as the app.
//!
//! Exit codes: 0 success, 2 invalid input (message on stderr), 1 failed run.

use std::io::Write;
use std::path::PathBuf;

use clap::{Args, Parser, Subcommand};
use serde_json::json;

use crate::core::scenario::{PRESETS, Scenario};
use crate::core::{GearwearError, ScenarioError, StiffnessReport, stiffness_report};

/// gearwear: spur-gear dynamics under progressive tooth wear. Without a command it opens
/// the app.
#[derive(Debug, Parser)]
#[command(name = "gearwear", version, about, long_about = None)]
pub struct Cli {
    /// What to run; omit to open the app window.
    #[command(subcommand)]
    pub command: Option<Command>,
    /// With no command: the view the app opens on.
    #[arg(long, value_parser = ["stiffness", "wear", "dynamics"])]
    pub view: Option<String>,
    /// With no command: open on this preset instead of the last session's scenario.
    #[arg(long)]
    pub preset: Option<String>,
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
        /// Print one JSON object instead of a table.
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
    /// Time Synchronous Averaging of a recorded vibration signal with its tachometer.
    Tsa {
        /// Recording file.
        #[arg(long)]
        input: PathBuf,
        /// File format (CSV for now).
        #[arg(long, default_value = "csv", value_parser = ["csv"])]
        format: String,
        /// Sample rate [Hz] (or give --time-col).
        #[arg(long)]
        fs: Option<f64>,
        /// 0-based column of the time [s].
        #[arg(long)]
        time_col: Option<usize>,
        /// 0-based column of the vibration signal.
        #[arg(long, default_value_t = 1)]
        vib_col: usize,
        /// 0-based column of the raw tach waveform.
        #[arg(long)]
        tach_col: Option<usize>,
        /// File of tach pulse times [s], one per line (instead of --tach-col).
        #[arg(long)]
        pulses: Option<PathBuf>,
        /// Tach pulses per revolution of the averaged shaft.
        #[arg(long, default_value_t = 1)]
        ppr: usize,
        /// Teeth of the gear on the averaged shaft (mesh order = teeth).
        #[arg(long)]
        teeth: u32,
        /// Angle samples per revolution.
        #[arg(long, default_value_t = 1024)]
        samples_per_rev: usize,
        /// Print JSON.
        #[arg(long)]
        json: bool,
    },
    /// Print the full scenario as TOML (to copy and edit).
    Scenario {
        /// Scenario selection and overrides.
        #[command(flatten)]
        input: ScenarioArgs,
    },
    /// List the presets with their sources.
    Presets,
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
    /// Override one value: dotted key = value, e.g. `--set gear.module=0.004` (repeatable).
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
        return Entry::App(crate::app::StartOptions {
            tab: match cli.view.as_deref() {
                Some("wear") => Some(crate::app::Tab::Wear),
                Some("dynamics") => Some(crate::app::Tab::Dynamics),
                Some(_) => Some(crate::app::Tab::Stiffness),
                None => None,
            },
            preset: cli.preset,
        });
    };
    let mut out = std::io::stdout().lock();
    let mut err = std::io::stderr().lock();
    Entry::Exit(run(command, &mut out, &mut err))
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
        Command::Wear { input, revs, json } => {
            input.load().map_err(GearwearError::from).and_then(|s| {
                let revs = parse_revs(&revs)?;
                let r = crate::core::wear_run(&s, &revs)?;
                Ok(if json {
                    wear_json(&r)
                } else {
                    wear_table(&s, &r)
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
            let r = crate::core::simulate_sweep(&s, &revs, duration, fs)?;
            if let Some(dir) = &csv {
                write_csv(dir, &r).map_err(|e| {
                    GearwearError::Scenario(ScenarioError::Parse(format!(
                        "cannot write CSV into {}: {e}",
                        dir.display()
                    )))
                })?;
            }
            Ok(if json {
                simulate_json(&r)
            } else {
                simulate_table(&s, &r)
            })
        }),
        Command::Modes { input, json } => input.load().map_err(GearwearError::from).and_then(|s| {
            let (_, p) = crate::core::pipeline::healthy_problem(&s)?;
            let m = crate::core::modal::modes(&p);
            let fm = p.mesh_frequency();
            Ok(if json {
                let v = json!({
                    "mesh_frequency_hz": fm,
                    "natural_frequencies_hz": m.iter().map(|x| x.frequency_hz).collect::<Vec<_>>(),
                    "modes": m,
                    "dof_names": crate::core::modal::DOF_NAMES,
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
                        crate::core::modal::DOF_NAMES[d]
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
                    let mu = crate::core::friction::xu2007(
                        &crate::core::friction::FrictionInput {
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
        Command::Tsa {
            input,
            format: _,
            fs,
            time_col,
            vib_col,
            tach_col,
            pulses,
            ppr,
            teeth,
            samples_per_rev,
            json,
        } => run_tsa(
            &input,
            fs,
            time_col,
            vib_col,
            tach_col,
            pulses.as_deref(),
            ppr,
            teeth,
            samples_per_rev,
            json,
        ),
        Command::Scenario { input } => input.load().map_err(GearwearError::from).and_then(|s| {
            crate::core::validate(&s)?;
            Ok(s.to_toml_string())
        }),
        Command::Presets => Ok(PRESETS
            .iter()
            .map(|p| format!("{:<12} {}\n", p.name, (p.build)().source))
            .collect()),
    };
    match result {
        Ok(text) => {
            if out.write_all(text.as_bytes()).is_err() {
                return 1;
            }
            0
        }
        Err(e) => {
            let _ = writeln!(err, "error: {e}");
            if e.is_input_error() { 2 } else { 1 }
        }
    }
}

#[allow(clippy::too_many_arguments)]
fn run_tsa(
    input: &std::path::Path,
    fs: Option<f64>,
    time_col: Option<usize>,
    vib_col: usize,
    tach_col: Option<usize>,
    pulses: Option<&std::path::Path>,
    ppr: usize,
    teeth: u32,
    samples_per_rev: usize,
    json: bool,
) -> Result<String, GearwearError> {
    use crate::core::recording::{CsvLayout, read_csv};
    use crate::core::tsa::{
        Interpolation, crest_factor, kurtosis, order_amplitude, pulse_times, rms,
        synchronous_average,
    };
    let bad = |m: String| GearwearError::Scenario(ScenarioError::Parse(m));
    let file = std::fs::File::open(input)
        .map_err(|e| bad(format!("cannot read {}: {e}", input.display())))?;
    let rec = read_csv(
        file,
        &CsvLayout {
            time_col,
            vib_col,
            tach_col,
            sample_rate: fs,
        },
    )
    .map_err(|e| bad(format!("{}: {e}", input.display())))?;
    let mut warnings = Vec::new();
    let p = match (pulses, &rec.tach) {
        (Some(path), _) => {
            let text = std::fs::read_to_string(path)
                .map_err(|e| bad(format!("cannot read {}: {e}", path.display())))?;
            let mut v = Vec::new();
            for (i, l) in text.lines().enumerate() {
                let l = l.trim();
                if l.is_empty() || l.starts_with('#') {
                    continue;
                }
                v.push(l.parse::<f64>().map_err(|_| {
                    bad(format!(
                        "{} line {}: `{l}` is not a time in s",
                        path.display(),
                        i + 1
                    ))
                })?);
            }
            v
        }
        (None, Some(tach)) => {
            let (lo, hi) = tach
                .iter()
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| {
                    (a.min(v), b.max(v))
                });
            if hi.is_nan() || lo.is_nan() || hi <= lo {
                return Err(bad("the tach column is constant: no pulses".into()));
            }
            let (l, h) = (lo + 0.3 * (hi - lo), lo + 0.7 * (hi - lo));
            warnings.push(format!(
                "tach thresholds {l:.4} / {h:.4} (30 % / 70 % of the tach range)"
            ));
            pulse_times(tach, rec.sample_rate, l, h).map_err(|e| bad(e.to_string()))?
        }
        (None, None) => return Err(bad("give --tach-col or --pulses".into())),
    };
    let r = synchronous_average(
        &rec.vibration,
        rec.sample_rate,
        &p,
        ppr,
        samples_per_rev,
        None,
        Interpolation::Cubic,
    )
    .map_err(|e| bad(e.to_string()))?;
    let harm: Vec<f64> = (1..=3)
        .map(|h| order_amplitude(&r.average, h * teeth as usize))
        .collect();
    let rev_times: Vec<f64> = p
        .windows(ppr + 1)
        .step_by(ppr)
        .map(|w| w[ppr] - w[0])
        .collect();
    let rpm = |dt: f64| 60.0 / dt;
    let (mut smin, mut smax) = (f64::INFINITY, 0.0f64);
    for &dt in &rev_times {
        smin = smin.min(rpm(dt));
        smax = smax.max(rpm(dt));
    }
    let mean_rpm = r.mean_speed_rev_s * 60.0;
    let peak = r.average.iter().map(|v| v.abs()).fold(0.0, f64::max);
    if json {
        let v = json!({
            "revolutions_averaged": r.revolutions,
            "samples_per_rev": r.samples_per_rev,
            "mesh_harmonics": harm,
            "indicators": { "rms": rms(&r.average), "peak": peak, "crest_factor": crest_factor(&r.average), "kurtosis": kurtosis(&r.average) },
            "speed_rpm": { "mean": mean_rpm, "min": smin, "max": smax },
            "warnings": warnings,
        });
        Ok(format!(
            "{}\n",
            serde_json::to_string_pretty(&v).unwrap_or_default()
        ))
    } else {
        Ok(format!(
            "TSA of {}: {} revolutions × {} samples, speed {:.1} rpm (min {:.1}, max {:.1})\nmesh harmonics 1x {:.5} 2x {:.5} 3x {:.5}\nRMS {:.5}  peak {:.5}  crest {:.3}  kurtosis {:.3}\n{}",
            input.display(),
            r.revolutions,
            r.samples_per_rev,
            mean_rpm,
            smin,
            smax,
            harm[0],
            harm[1],
            harm[2],
            rms(&r.average),
            peak,
            crest_factor(&r.average),
            kurtosis(&r.average),
            warnings
                .iter()
                .map(|w| format!("note: {w}\n"))
                .collect::<String>()
        ))
    }
}

fn simulate_json(r: &crate::core::SimulationReport) -> String {
    let cps: Vec<_> = r
        .states
        .iter()
        .map(|st| {
            json!({
                "revolutions": st.revolutions,
                "harmonics": { "gear_y": st.harmonics_gear_y, "pinion_y": st.harmonics_pinion_y, "unit": "m/s²" },
                "rms": { "gear_y": st.rms_gear_y, "pinion_y": st.rms_pinion_y },
                "contact_loss_fraction": st.signals.contact_loss_fraction,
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

fn simulate_table(s: &Scenario, r: &crate::core::SimulationReport) -> String {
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

fn write_csv(dir: &std::path::Path, r: &crate::core::SimulationReport) -> std::io::Result<()> {
    use std::io::Write as _;
    std::fs::create_dir_all(dir)?;
    for (i, st) in r.states.iter().enumerate() {
        let g = &st.signals;
        let mut f = std::io::BufWriter::new(std::fs::File::create(
            dir.join(format!("signals_{i:02}.csv")),
        )?);
        writeln!(f, "# revolutions = {}", st.revolutions)?;
        writeln!(
            f,
            "time_s,accel_pinion_y_m_s2,accel_gear_y_m_s2,accel_pinion_x_m_s2,accel_gear_x_m_s2,dte_m,mesh_force_n,friction_force_n,mu,k_mesh_n_per_m,speed_pinion_rad_s,speed_gear_rad_s"
        )?;
        for k in 0..g.time_s.len() {
            writeln!(
                f,
                "{},{},{},{},{},{},{},{},{},{},{},{}",
                g.time_s[k],
                g.accel_pinion_y[k],
                g.accel_gear_y[k],
                g.accel_pinion_x[k],
                g.accel_gear_x[k],
                g.dte_m[k],
                g.mesh_force_n[k],
                g.friction_force_n[k],
                g.mu[k],
                g.k_mesh_n_per_m[k],
                g.speed_pinion[k],
                g.speed_gear[k]
            )?;
        }
        let (fr, a) = crate::core::spectrum::amplitude_spectrum(
            &g.accel_gear_y,
            g.sample_rate_hz,
            crate::core::spectrum::Window::Hann,
        );
        let (_, ap) = crate::core::spectrum::amplitude_spectrum(
            &g.accel_pinion_y,
            g.sample_rate_hz,
            crate::core::spectrum::Window::Hann,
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
                GearwearError::Wear(crate::core::wear::WearError::BadCheckpoints(format!(
                    "revs[{i}] = `{r}` is not a number"
                )))
            })
        })
        .collect()
}

fn flank_json(f: &crate::core::wear::FlankDepth) -> serde_json::Value {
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

fn wear_json(r: &crate::core::wear::WearResult) -> String {
    let cps: Vec<_> = r
        .checkpoints
        .iter()
        .map(|c| {
            json!({
                "revolutions": c.revolutions,
                "steps": c.steps,
                "pinion": flank_json(&c.pinion),
                "gear": flank_json(&c.gear),
                "tvms_summary": {
                    "geometric": c.geometric.summary,
                    "loaded": c.loaded,
                },
            })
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

fn wear_table(s: &Scenario, r: &crate::core::wear::WearResult) -> String {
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
        "revolutions", "loaded F/δ mean", "static TE mean µm", "static TE p-p µm"
    );
    for c in &r.checkpoints {
        let _ = writeln!(
            t,
            "{:>12.4e} {:>14.4e} {:>16.3} {:>16.3}",
            c.revolutions,
            c.loaded.mean,
            c.loaded.mean_transmission_error_m * 1e6,
            c.loaded.transmission_error_ptp_m * 1e6
        );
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
