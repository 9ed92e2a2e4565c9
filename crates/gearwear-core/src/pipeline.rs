//! Scenario → results: validation and the stiffness chain, as the CLI and the app call it.

use crate::dynamics::modal::{Mode, modes};
use crate::dynamics::{
    DynamicsError, DynamicsOptions, DynamicsProblem, DynamicsResult, MeshTables,
};
use crate::error::{ScenarioError, Warning};
use crate::geometry::{FlankWear, GearPair};
use crate::scenario::Scenario;
use crate::signal::spectrum::mesh_harmonics;
use crate::stiffness::iso6336::{Iso6336Input, Iso6336Stiffness, iso6336_stiffness};
use crate::stiffness::{MeshStiffness, TvmsError, TvmsOptions, mesh_stiffness};
use crate::wear::{WearCheckpoint, WearError, WearResult, WearSimulation};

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
    /// The dynamic simulation failed (e.g. diverged).
    #[error(transparent)]
    Dynamics(#[from] DynamicsError),
    /// A recording, a setting or a file given on the command line is unusable (exit code 2).
    #[error("{0}")]
    Input(String),
}

impl GearwearError {
    /// True for errors caused by the input (as opposed to a failed run).
    pub fn is_input_error(&self) -> bool {
        matches!(
            self,
            GearwearError::Scenario(_)
                | GearwearError::Input(_)
                | GearwearError::Wear(WearError::BadCheckpoints(_))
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

/// Harmonic amplitudes and signals of one worn state.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct SimulatedState {
    /// Pinion revolutions of the wear checkpoint [-].
    pub revolutions: f64,
    /// Amplitudes of mesh harmonics 1..=5 of ÿ_g [m/s²].
    pub harmonics_gear_y: Vec<f64>,
    /// Amplitudes of mesh harmonics 1..=5 of ÿ_p [m/s²].
    pub harmonics_pinion_y: Vec<f64>,
    /// RMS of ÿ_g (mean removed) [m/s²].
    pub rms_gear_y: f64,
    /// RMS of ÿ_p (mean removed) [m/s²].
    pub rms_pinion_y: f64,
    /// The time signals.
    pub signals: DynamicsResult,
}

/// A wear sweep through the dynamic model.
#[derive(Debug, Clone, PartialEq)]
pub struct SimulationReport {
    /// Mesh frequency at the reference speed [Hz].
    pub mesh_frequency_hz: f64,
    /// Natural frequencies of the linearised healthy system [Hz].
    pub modes: Vec<Mode>,
    /// The wear run.
    pub wear: WearResult,
    /// One dynamic state per wear checkpoint.
    pub states: Vec<SimulatedState>,
    /// Warnings of every stage.
    pub warnings: Vec<Warning>,
}

/// Time settings of a sweep: kept duration [s] and transient [s] (from the scenario's
/// revolution counts unless given).
pub fn dynamics_options(
    s: &Scenario,
    duration: Option<f64>,
    output_rate: Option<f64>,
) -> DynamicsOptions {
    let rev_s = 60.0 / s.operating.speed_rpm;
    DynamicsOptions {
        time_step: s.numerics.time_step,
        output_rate: output_rate.unwrap_or(s.numerics.output_rate),
        duration: duration.unwrap_or(s.numerics.analysis_revolutions * rev_s),
        transient: s.numerics.transient_revolutions * rev_s,
        split_at_events: s.numerics.split_steps_at_contact,
    }
}

/// Simulates one worn state (a [`StateRun`] advanced to its end).
pub fn simulate_state(
    s: &Scenario,
    pair: &GearPair,
    cp: &WearCheckpoint,
    opts: &DynamicsOptions,
) -> Result<SimulatedState, GearwearError> {
    let mut run = StateRun::new(s, pair, cp, opts)?;
    while !run.advance(usize::MAX)? {}
    Ok(run.finish())
}

/// The dynamics of one worn state as a resumable run ([`DynamicsRun`] plus the harmonics and
/// RMS of its signals): advance it in slices of integration steps, then finish it.
///
/// [`DynamicsRun`]: crate::dynamics::DynamicsRun
#[derive(Debug, Clone)]
pub struct StateRun {
    run: crate::dynamics::DynamicsRun,
    revolutions: f64,
    friction_warning: Option<Warning>,
    samples_per_rev: usize,
    teeth: u32,
}

impl StateRun {
    /// Builds the mesh tables of checkpoint `cp` and sets the run up from static equilibrium.
    pub fn new(
        s: &Scenario,
        pair: &GearPair,
        cp: &WearCheckpoint,
        opts: &DynamicsOptions,
    ) -> Result<Self, GearwearError> {
        let tables = MeshTables::new(
            s,
            &cp.geometric,
            &cp.contact,
            DynamicsProblem::friction_mode(s),
        );
        let problem = DynamicsProblem::new(s, pair, tables, cp.contact.transmission_error_m[0]);
        let s0 = problem.equilibrium();
        Ok(Self {
            run: crate::dynamics::DynamicsRun::new(problem, opts, s0)?,
            revolutions: cp.revolutions,
            friction_warning: MeshTables::friction_warning(s, &cp.contact),
            samples_per_rev: s.numerics.samples_per_rev as usize,
            teeth: pair.pinion.teeth,
        })
    }

    /// Integrates up to `max_steps` steps; `Ok(true)` once the run is complete.
    pub fn advance(&mut self, max_steps: usize) -> Result<bool, GearwearError> {
        Ok(self.run.advance(max_steps)?)
    }

    /// Fraction of the integration done [-].
    pub fn fraction_done(&self) -> f64 {
        self.run.fraction_done()
    }

    /// The state's signals, mesh harmonics 1..=5 (order tracking, [`mesh_harmonics`]) and RMS.
    pub fn finish(self) -> SimulatedState {
        let mut sig = self.run.finish();
        if let Some(w) = self.friction_warning {
            sig.warnings.push(w);
        }
        let (z, per_rev) = (self.teeth, self.samples_per_rev);
        let rms = crate::signal::indicators::rms;
        SimulatedState {
            revolutions: self.revolutions,
            harmonics_gear_y: mesh_harmonics(
                &sig.accel_gear_y,
                &sig.pinion_angle_rad,
                z,
                per_rev,
                5,
            ),
            harmonics_pinion_y: mesh_harmonics(
                &sig.accel_pinion_y,
                &sig.pinion_angle_rad,
                z,
                per_rev,
                5,
            ),
            rms_gear_y: rms(&sig.accel_gear_y),
            rms_pinion_y: rms(&sig.accel_pinion_y),
            signals: sig,
        }
    }
}

/// The linearised problem of the healthy scenario (for modes and checks).
pub fn healthy_problem(s: &Scenario) -> Result<(GearPair, DynamicsProblem), GearwearError> {
    let r = wear_run(
        &Scenario {
            wear: crate::scenario::WearParams {
                coefficient: 0.0,
                ..s.wear.clone()
            },
            ..s.clone()
        },
        &[0.0],
    )?;
    let (pair, _) = validate(s)?;
    let cp = &r.checkpoints[0];
    let tables = MeshTables::new(
        s,
        &cp.geometric,
        &cp.contact,
        DynamicsProblem::friction_mode(s),
    );
    let p = DynamicsProblem::new(s, &pair, tables, cp.contact.transmission_error_m[0]);
    Ok((pair, p))
}

/// Wear checkpoints → dynamics → mesh-harmonic amplitudes (the chapter's Figure 8 chain).
/// Native builds simulate the states in parallel.
pub fn simulate_sweep(
    s: &Scenario,
    revolutions: &[f64],
    duration: Option<f64>,
    output_rate: Option<f64>,
) -> Result<SimulationReport, GearwearError> {
    let wear = wear_run(s, revolutions)?;
    let (pair, _) = validate(s)?;
    let opts = dynamics_options(s, duration, output_rate);
    let (_, healthy) = healthy_problem(s)?;
    let modes = modes(&healthy);
    let mut warnings = wear.warnings.clone();
    if let Some(top) = modes.last() {
        let steps = 1.0 / (top.frequency_hz * opts.time_step);
        if steps < 20.0 {
            warnings.push(Warning {
                kind: "time_step",
                message: format!(
                    "time step {:.2e} s gives only {steps:.1} steps per period of the highest natural frequency ({:.0} Hz); use ≤ {:.2e} s",
                    opts.time_step, top.frequency_hz, 1.0 / (20.0 * top.frequency_hz)
                ),
            });
        }
    }
    #[cfg(not(target_arch = "wasm32"))]
    let states: Result<Vec<_>, _> = {
        use rayon::prelude::*;
        wear.checkpoints
            .par_iter()
            .map(|cp| simulate_state(s, &pair, cp, &opts))
            .collect()
    };
    #[cfg(target_arch = "wasm32")]
    let states: Result<Vec<_>, _> = wear
        .checkpoints
        .iter()
        .map(|cp| simulate_state(s, &pair, cp, &opts))
        .collect();
    let states = states?;
    for st in &states {
        for w in &st.signals.warnings {
            if !warnings.iter().any(|x| x.message == w.message) {
                warnings.push(w.clone());
            }
        }
    }
    Ok(SimulationReport {
        mesh_frequency_hz: f64::from(pair.pinion.teeth) * s.operating.speed_rpm / 60.0,
        modes,
        wear,
        states,
        warnings,
    })
}

/// Error of a virtual-rig run.
impl From<crate::rig::RigError> for GearwearError {
    fn from(e: crate::rig::RigError) -> Self {
        match e {
            crate::rig::RigError::TooShort(_) => {
                GearwearError::Dynamics(DynamicsError::BadSetting {
                    field: "duration",
                    value: f64::NAN,
                    allowed: "at least one whole pinion revolution for the rig",
                })
            }
            e => GearwearError::Input(e.to_string()),
        }
    }
}

/// Virtual-rig recordings of the wear checkpoints at `revolutions`: each checkpoint is
/// simulated at an output rate of at least twice the rig's sample rate (so the rig resamples a
/// signal that holds everything it can record), then recorded (see [`crate::rig`]).
pub fn rig_sweep(
    s: &Scenario,
    revolutions: &[f64],
    rig: &crate::rig::RigSettings,
) -> Result<Vec<crate::rig::RigRecording>, GearwearError> {
    let (pair, _) = validate(s)?;
    let wear = wear_run(s, revolutions)?;
    let rate = s.numerics.output_rate.max(2.0 * rig.sample_rate_hz);
    let opts = dynamics_options(s, None, Some(rate));
    let teeth = [pair.pinion.teeth, pair.gear.teeth];
    wear.checkpoints
        .iter()
        .map(|cp| {
            let st = simulate_state(s, &pair, cp, &opts)?;
            Ok(crate::rig::record(&st.signals, teeth, rig)?)
        })
        .collect()
}
