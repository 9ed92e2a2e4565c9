//! `gearwear scenario`: the full scenario as TOML.

use gearwear_core::GearwearError;

use super::ScenarioArgs;

/// Arguments of `gearwear scenario`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// Scenario selection and overrides.
    #[command(flatten)]
    pub input: ScenarioArgs,
}

/// Runs `gearwear scenario`: the text for standard output.
pub(super) fn command(a: Args) -> Result<String, GearwearError> {
    let Args { input } = a;
    input.load().map_err(GearwearError::from).and_then(|s| {
        // a gear train is checked stage by stage and printed whole
        s.validate_whole()?;
        Ok(s.to_toml_string())
    })
}
