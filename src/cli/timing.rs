//! `gearwear timing`: the core stages timed.

use gearwear_core::GearwearError;

/// Arguments of `gearwear timing`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// Repeats per stage.
    #[arg(long, default_value_t = 5, value_parser = clap::value_parser!(u32).range(1..=1000))]
    pub repeats: u32,
    /// Print JSON instead of a table.
    #[arg(long)]
    pub json: bool,
    /// Leave out the app updates on the transient solver (seconds each; the periodic ones,
    /// the default, are always timed).
    #[arg(long)]
    pub no_transient: bool,
}

/// Runs `gearwear timing`: the text for standard output.
pub(super) fn command(a: Args) -> Result<String, GearwearError> {
    let Args {
        repeats,
        json,
        no_transient,
    } = a;
    {
        let mut t = gearwear_core::timing::core_timings(repeats as usize)?;
        if !no_transient {
            t.extend(gearwear_core::timing::transient_app_timings(
                (repeats as usize).min(2),
            )?);
        }
        Ok::<_, GearwearError>(t).map(|t| {
            if json {
                serde_json::to_string_pretty(&t).unwrap_or_default() + "\n"
            } else {
                t.iter()
                    .map(|x| format!("{:<30} {:>10.2} ms\n", x.stage, x.median_ms))
                    .collect()
            }
        })
    }
}
