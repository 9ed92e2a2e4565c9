//! `gearwear map`: the operating map over speeds and torques.

use gearwear_core::GearwearError;

use super::ScenarioArgs;

/// Arguments of `gearwear map`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// Scenario selection and overrides.
    #[command(flatten)]
    pub input: ScenarioArgs,
    /// The dynamics solver.
    #[command(flatten)]
    pub solver: super::SolverArg,
    /// Pinion speeds FROM:TO:STEP [rpm], e.g. 300:7000:200.
    #[arg(long)]
    pub speeds: String,
    /// Pinion torques [N·m], comma separated (default: the scenario's).
    #[arg(long, value_delimiter = ',')]
    pub torques: Vec<f64>,
    /// Wear state of the map [pinion revolutions].
    #[arg(long, default_value_t = 0.0)]
    pub revs: f64,
    /// How the points start: `independent` (each from static equilibrium), `up` or
    /// `down` (each from the end of the previous speed: a run-up or run-down), `both`
    /// (up in `points`, down in `points_down`).
    #[arg(long, default_value = "independent")]
    pub sweep: String,
    /// Print one JSON object instead of a table.
    #[arg(long)]
    pub json: bool,
}

/// Runs `gearwear map`: the text for standard output.
pub(super) fn command(a: Args) -> Result<String, GearwearError> {
    let Args {
        input,
        solver,
        speeds,
        torques,
        revs,
        sweep,
        json,
    } = a;
    input.load().map_err(GearwearError::from).and_then(|s| {
        let s = solver.apply(s)?;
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
            let mut v = serde_json::to_value(&m).unwrap_or_default();
            v["warnings"] = m.warnings.iter().map(|w| w.message.clone()).collect();
            serde_json::to_string_pretty(&v).unwrap_or_default() + "\n"
        } else {
            map_table(&m)
        })
    })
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
            "{:>10} {:>10} {:>8} {:>12} {:>10} {:>10} {:>10} {:>9}",
            "n [rpm]",
            "T_p [N·m]",
            "K_v [-]",
            "DTE rms [µm]",
            "1× [m/s²]",
            "2× [m/s²]",
            "3× [m/s²]",
            "loss [-]"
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
                "{:>10.1} {:>10.1} {:>8.3} {:>12.4} {:>10.3} {:>10.3} {:>10.3} {:>9.3}",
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
    for w in &m.warnings {
        let _ = writeln!(t, "warning: {}", w.message);
    }
    t
}
