//! `gearwear wear`: Archard wear over revolutions, or the wear life to a depth.

use serde_json::json;

use gearwear_core::GearwearError;
use gearwear_core::scenario::Scenario;

use super::wear_output::{wear_json, wear_table};
use super::{ScenarioArgs, parse_revs};

/// Arguments of `gearwear wear`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// Scenario selection and overrides.
    #[command(flatten)]
    pub input: ScenarioArgs,
    /// Pinion revolutions at which to record the worn state, comma separated.
    #[arg(long, value_delimiter = ',', default_value = "0,5e5,1e6,2e6,3e6")]
    pub revs: Vec<String>,
    /// Wear life: run until the deepest point of any tooth on either gear reaches this depth
    /// [m] and report `life_revolutions` (the checkpoints of --revs below it on the way).
    #[arg(long)]
    pub until_depth: Option<f64>,
    /// Longest run of --until-depth [pinion revolutions].
    #[arg(long, default_value_t = 1e10)]
    pub max_revs: f64,
    /// Print one JSON object instead of a table.
    #[arg(long)]
    pub json: bool,
}

/// Runs `gearwear wear`: the text for standard output.
pub(super) fn command(a: Args) -> Result<String, GearwearError> {
    let Args {
        input,
        revs,
        until_depth,
        max_revs,
        json,
    } = a;
    let s = input.load()?;
    let revs = parse_revs(&revs)?;
    if !s.stages.is_empty() {
        return super::train::wear(&s, &revs, until_depth, max_revs, json);
    }
    if let Some(limit) = until_depth {
        let life = s.validate()?.wear_life(&revs, limit, max_revs)?;
        return Ok(life_output(&s, &life, json));
    }
    let r = gearwear_core::wear_run(&s, &revs).map_err(|e| super::with_unworn_warnings(&s, e))?;
    Ok(if json {
        wear_json(&r)
    } else {
        wear_table(&s, &r)
    })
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
