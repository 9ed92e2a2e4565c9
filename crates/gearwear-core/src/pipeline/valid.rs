//! A scenario checked once: every rule of the scenario and of its geometry, the gear pair
//! built, the warnings that go with any result computed from it.

use crate::error::{ScenarioError, Warning};
use crate::geometry::GearPair;
use crate::scenario::Scenario;

/// A scenario that passed validation, with its gear pair and warnings. Only
/// [`Scenario::validate`] (or [`validate`]) makes one, so a function that takes a
/// `&ValidScenario` never checks it again.
#[derive(Debug, Clone, PartialEq)]
pub struct ValidScenario {
    scenario: Scenario,
    pair: GearPair,
    warnings: Vec<Warning>,
}

impl ValidScenario {
    /// The scenario.
    pub fn scenario(&self) -> &Scenario {
        &self.scenario
    }

    /// The gear pair built from it.
    pub fn pair(&self) -> &GearPair {
        &self.pair
    }

    /// Warnings of validation (geometry near a limit), first in every result's warnings.
    pub fn warnings(&self) -> &[Warning] {
        &self.warnings
    }

    /// Mesh frequency at the operating speed, z_p · n / 60 [Hz].
    pub fn mesh_frequency_hz(&self) -> f64 {
        f64::from(self.pair.pinion.teeth) * self.scenario.operating.speed_rpm / 60.0
    }

    /// Pinion (driving shaft) speed [rev/s].
    pub fn shaft_speed_rev_s(&self) -> f64 {
        self.scenario.operating.speed_rpm / 60.0
    }
}

impl Scenario {
    /// Checks every rule at once and builds the gear pair.
    ///
    /// Returns all problems together in [`ScenarioError::Invalid`], or the validated scenario
    /// with the warnings that go with any result computed from it.
    pub fn validate(&self) -> Result<ValidScenario, ScenarioError> {
        let mut problems = self.problems();
        if problems.is_empty() && !self.stages.is_empty() {
            return Err(ScenarioError::Train {
                stages: self.stage_count(),
            });
        }
        let geometry_inputs_ok = !problems.iter().any(|p| p.field.starts_with("gear."));
        let mut warnings = Vec::new();
        let pair = GearPair::new(&self.gear);
        if geometry_inputs_ok {
            let (p, w) = pair.problems();
            problems.extend(p);
            warnings.extend(w);
            let m = &self.modification;
            // the smaller addendum (tip to reference circle, with any profile shift)
            let addendum = (pair.pinion.tip_radius - pair.pinion.pitch_radius)
                .min(pair.gear.tip_radius - pair.gear.pitch_radius);
            for (field, amount) in [
                ("modification.tip_relief_amount", m.tip_relief_amount),
                ("modification.root_relief_amount", m.root_relief_amount),
            ] {
                if amount > addendum {
                    problems.push(crate::error::Problem::new(
                        field,
                        amount,
                        &format!(
                            "at most the addendum r_a − r = {} m",
                            crate::scenario::fields::number(addendum)
                        ),
                    ));
                }
            }
        }
        if problems.is_empty()
            && let Some(p) = beyond_elastic_contact(self, &pair)
        {
            problems.push(p);
        }
        if problems.is_empty() && self.has_tooth_faults() {
            // the response with faulty teeth repeats over the hunting period
            let hunting = pair.hunting_cycles() / pair.pinion.teeth; // pinion revolutions
            let revs = self.numerics.analysis_revolutions;
            let whole = (revs / f64::from(hunting)).round() * f64::from(hunting);
            if hunting > 1 && ((revs - whole).abs() > 1e-9 || whole == 0.0) {
                warnings.push(crate::error::Warning {
                    kind: "hunting_period",
                    message: format!(
                        "with single-tooth faults the response repeats every {hunting} pinion revolutions (the hunting period); numerics.analysis_revolutions = {revs} is not a whole number of them (harmonics and TSA blocks of {hunting} revolutions need one)"
                    ),
                });
            }
        }
        if problems.is_empty() {
            Ok(ValidScenario {
                scenario: self.clone(),
                pair,
                warnings,
            })
        } else {
            Err(ScenarioError::Invalid(problems))
        }
    }
}

/// Peak Hertz pressure beyond which no result of the elastic contact model is a prediction
/// [Pa]: hardened steel yields below the surface near p0 ≈ 3–4 GPa, gear contacts run at
/// 0.5–2 GPa (physics reference §28, "inputs beyond the model").
pub const P0_BEYOND_MODEL: f64 = 10e9;

/// The torque as a problem when the Hertz pressure at the pitch point under the whole load on
/// one tooth pair, p0 = √(F E*/(π R′ W)) with F = T/r_b1 and R′ = ρ1 ρ2/(ρ1 + ρ2),
/// ρ_i = r_bi tan α_w (Johnson 1985, §4.2; docs/model.md §5.1), exceeds [`P0_BEYOND_MODEL`];
/// it names the unit slip that explains it (N·mm typed as N·m) where the torque a thousand
/// times smaller gives an ordinary gear contact.
fn beyond_elastic_contact(s: &Scenario, pair: &GearPair) -> Option<crate::error::Problem> {
    let t = s.operating.pinion_torque;
    let tan_w = pair.working_pressure_angle.tan();
    let (rho1, rho2) = (
        pair.pinion.base_radius * tan_w,
        pair.gear.base_radius * tan_w,
    );
    let r_eq = rho1 * rho2 / (rho1 + rho2);
    let e_star =
        crate::contact::effective_modulus(s.material.youngs_modulus, s.material.poisson_ratio);
    let force = t / pair.pinion.base_radius;
    let (_, p0) = crate::contact::hertz_line_contact(force, r_eq, pair.face_width, e_star);
    if !(p0.is_finite() && p0 > P0_BEYOND_MODEL) {
        return None;
    }
    // p0 grows as √T: the largest torque within the model, to 3 significant digits
    let t_max = t * (P0_BEYOND_MODEL / p0).powi(2);
    let digits3 = |x: f64| {
        let step = 10f64.powf(x.abs().log10().floor() - 2.0);
        (x / step).round() * step
    };
    let slip = if (0.3e9..=4e9).contains(&(p0 / 1000f64.sqrt())) {
        format!(
            " — did you mean {} N·m, the value given in N·mm?",
            digits3(t / 1000.0)
        )
    } else {
        String::new()
    };
    Some(crate::error::Problem::new(
        "operating.pinion_torque",
        t,
        &format!(
            "at most about {} N·m for this pair: at {} N·m the Hertz pressure at the pitch point is about {:.1} GPa, far beyond elastic contact (hardened steel yields near 3–4 GPa; gear contacts run at 0.5–2 GPa){slip}",
            digits3(t_max),
            digits3(t),
            p0 / 1e9
        ),
    ))
}

/// [`Scenario::validate`] as a function.
pub fn validate(s: &Scenario) -> Result<ValidScenario, ScenarioError> {
    s.validate()
}

/// A gear train that passed validation: every stage as a validated one-stage scenario at its
/// operating point ([`Scenario::stage_scenario`]), first stage first.
#[derive(Debug, Clone, PartialEq)]
pub struct ValidTrain {
    scenario: Scenario,
    stages: Vec<ValidScenario>,
}

impl ValidTrain {
    /// The train's scenario.
    pub fn scenario(&self) -> &Scenario {
        &self.scenario
    }

    /// The stages, each a validated one-stage scenario.
    pub fn stages(&self) -> &[ValidScenario] {
        &self.stages
    }

    /// The train's kinematics for the recording chain (`signal::train`), shaft 0 the input.
    pub fn gear_train(&self) -> crate::signal::train::GearTrain {
        self.scenario.gear_train()
    }
}

impl Scenario {
    /// Validates the scenario as it runs: a single pair as a pair ([`Scenario::validate`]), a
    /// train stage by stage ([`Scenario::validate_train`]) — what a command that prints or
    /// keeps the whole scenario checks.
    pub fn validate_whole(&self) -> Result<(), ScenarioError> {
        if self.stages.is_empty() {
            self.validate().map(|_| ())
        } else {
            self.validate_train().map(|_| ())
        }
    }

    /// Checks every rule of the train and of each stage (a stage's problems named
    /// `stages[k].…`) and validates every stage at its operating point. A one-stage scenario
    /// is a train of one.
    pub fn validate_train(&self) -> Result<ValidTrain, ScenarioError> {
        let problems = self.problems();
        if !problems.is_empty() {
            return Err(ScenarioError::Invalid(problems));
        }
        let mut stages = Vec::new();
        for i in 0..self.stage_count() {
            let s = self.stage_scenario(i).ok_or(ScenarioError::Train {
                stages: self.stage_count(),
            })?;
            match s.validate() {
                Ok(v) => stages.push(v),
                Err(ScenarioError::Invalid(p)) if i > 0 => {
                    return Err(ScenarioError::Invalid(
                        p.into_iter()
                            .map(|mut q| {
                                q.field = format!("stages[{}].{}", i - 1, q.field);
                                q
                            })
                            .collect(),
                    ));
                }
                Err(e) => return Err(e),
            }
        }
        Ok(ValidTrain {
            scenario: self.clone(),
            stages,
        })
    }
}
