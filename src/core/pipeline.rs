//! Scenario → results: validation and the stiffness chain, as the CLI and the app call it.

use crate::core::error::{ScenarioError, Warning};
use crate::core::geometry::{FlankWear, GearPair};
use crate::core::iso6336::{Iso6336Input, Iso6336Stiffness, iso6336_stiffness};
use crate::core::scenario::Scenario;
use crate::core::tvms::{MeshStiffness, TvmsError, TvmsOptions, mesh_stiffness};
use crate::core::wear::{WearError, WearResult, WearSimulation};

/// Any error of a gearwear run.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum GearwearError {
    /// The scenario could not be read or is invalid (CLI exit code 2).
    #[error(transparent)]
    Scenario(#[from] ScenarioError),
    /// The stiffness calculation failed (CLI exit code 1).
    #[error(transparent)]
    Tvms(#[from] TvmsError),
    /// The wear simulation failed or its checkpoints are invalid.
    #[error(transparent)]
    Wear(#[from] WearError),
}

impl GearwearError {
    /// True for errors caused by the input (as opposed to a failed run).
    pub fn is_input_error(&self) -> bool {
        matches!(
            self,
            GearwearError::Scenario(_) | GearwearError::Wear(WearError::BadCheckpoints(_))
        )
    }
}

/// Validates every rule at once and builds the gear pair.
///
/// Returns all problems together in [`ScenarioError::Invalid`], or the pair with the warnings
/// that go with any result computed from it.
pub fn validate(s: &Scenario) -> Result<(GearPair, Vec<Warning>), ScenarioError> {
    let mut problems = s.problems();
    let geometry_inputs_ok = !problems.iter().any(|p| p.field.starts_with("gear."));
    let mut warnings = Vec::new();
    let pair = GearPair::new(&s.gear);
    if geometry_inputs_ok {
        let (p, w) = pair.problems();
        problems.extend(p);
        warnings.extend(w);
    }
    if problems.is_empty() {
        Ok((pair, warnings))
    } else {
        Err(ScenarioError::Invalid(problems))
    }
}

/// Geometry, healthy mesh stiffness and the ISO 6336 reference of a scenario.
#[derive(Debug, Clone, PartialEq)]
pub struct StiffnessReport {
    /// The gear pair.
    pub pair: GearPair,
    /// Mesh stiffness over one mesh period.
    pub mesh: MeshStiffness,
    /// ISO 6336-1 reference values.
    pub iso: Iso6336Stiffness,
    /// Warnings of validation and of the stiffness model.
    pub warnings: Vec<Warning>,
}

/// Computes the healthy stiffness report of `s`.
pub fn stiffness_report(s: &Scenario) -> Result<StiffnessReport, GearwearError> {
    let (pair, mut warnings) = validate(s)?;
    let opts = TvmsOptions::from_scenario(s);
    let none = FlankWear::none();
    let mesh = mesh_stiffness(&pair, &s.material, &none, &none, &opts)?;
    warnings.extend(mesh.warnings.iter().cloned());
    let iso = iso6336_stiffness(&Iso6336Input::from_pair(&pair, &s.gear));
    Ok(StiffnessReport {
        pair,
        mesh,
        iso,
        warnings,
    })
}

/// Runs the wear simulation of `s` and records the worn states at `revolutions` (pinion
/// revolutions). Validation warnings come first in the result's warnings.
pub fn wear_run(s: &Scenario, revolutions: &[f64]) -> Result<WearResult, GearwearError> {
    let (pair, mut warnings) = validate(s)?;
    let mut r = WearSimulation::run(&pair, s, revolutions)?;
    if let Some(first) = r.checkpoints.first() {
        warnings.extend(first.geometric.warnings.iter().cloned());
    }
    warnings.append(&mut r.warnings);
    r.warnings = warnings;
    Ok(r)
}
