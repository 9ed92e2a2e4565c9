//! `gearwear simulate`: wear checkpoints through the dynamic model.

use std::path::PathBuf;

use serde_json::json;

use gearwear_core::GearwearError;
use gearwear_core::pipeline::IoAction;
use gearwear_core::scenario::Scenario;

use super::{ScenarioArgs, parse_revs};

/// Arguments of `gearwear simulate`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// Scenario selection and overrides.
    #[command(flatten)]
    pub input: ScenarioArgs,
    /// The dynamics solver.
    #[command(flatten)]
    pub solver: super::SolverArg,
    /// Pinion revolutions of the wear checkpoints, comma separated.
    #[arg(long, value_delimiter = ',', default_value = "0,5e5,1e6,2e6,3e6")]
    pub revs: Vec<String>,
    /// Simulated time kept per checkpoint [s] (default: numerics.analysis_revolutions).
    #[arg(long)]
    pub duration: Option<f64>,
    /// Output sampling rate [Hz] (default: numerics.output_rate).
    #[arg(long)]
    pub fs: Option<f64>,
    /// Print one JSON object instead of a table.
    #[arg(long)]
    pub json: bool,
    /// Write the time signals and spectra of each checkpoint as CSV files into this folder.
    #[arg(long)]
    pub csv: Option<PathBuf>,
}

/// Runs `gearwear simulate`: the text for standard output.
pub(super) fn command(a: Args) -> Result<String, GearwearError> {
    let Args {
        input,
        solver,
        revs,
        duration,
        fs,
        json,
        csv,
    } = a;
    input.load().map_err(GearwearError::from).and_then(|s| {
        let s = solver.apply(s)?;
        let revs = parse_revs(&revs)?;
        if !s.stages.is_empty() {
            if csv.is_some() {
                return Err(GearwearError::Input(
                    "--csv writes one pair's signals: give --stage K for one stage of the train"
                        .into(),
                ));
            }
            return super::train::simulate(&s, &revs, duration, fs, json);
        }
        resolves_the_harmonics(&s, duration, fs)?;
        let r = gearwear_core::simulate_sweep(&s, &revs, duration, fs)
            .map_err(|e| super::with_unworn_warnings(&s, e))?;
        if let Some(dir) = &csv {
            write_csv(dir, &r)
                .map_err(|e| GearwearError::io(IoAction::Write, dir.display(), &e))?;
        }
        Ok(if json {
            simulate_json(&r)
        } else {
            simulate_table(&s, &r)
        })
    })
}

/// Refuses a kept duration or an output rate that cannot resolve the mesh harmonics 1×–3×
/// `simulate` reports (they would print as zeros or aliases): at least one pinion revolution
/// kept, and an output rate above twice the 3× mesh frequency. The message says what would do.
pub(super) fn resolves_the_harmonics(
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
                "solver": st.solver.solver,
                "periodic": st.solver.periodic,
                "solver_note": st.solver.fallback,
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
        "{:>12} {:>16} {:>16} {:>16} {:>16}",
        "revolutions", "gear_y 1× [m/s²]", "2× [m/s²]", "3× [m/s²]", "rms [m/s²]"
    );
    for st in &r.states {
        let h = &st.harmonics_gear_y;
        let _ = writeln!(
            t,
            "{:>12.4e} {:>16.4} {:>16.4} {:>16.4} {:>16.4}",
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
