//! The chain for a gear train (docs/model.md §21.1): every stage's wear at its own operating
//! point (the one-stage model on the stage's scenario, `Scenario::stage_scenario`), the
//! train's dynamics at the stages' worn states, its modes, and the wear life naming the stage
//! and tooth that reach the depth limit first. Revolutions of a train are input-shaft
//! revolutions; stage i's pinion turns r_i = r · Π_{j<i} z_d,j/z_g,j times.

use super::error::GearwearError;
use super::stages::{WearLife, problem_of};
use super::valid::{ValidScenario, ValidTrain};
use crate::dynamics::{DynamicsOptions, TrainMode, TrainProblem, TrainResult, TrainRun};
use crate::geometry::Member;
use crate::wear::{WearCheckpoint, WearResult, WearSimulation};

/// The wear of every stage of a train at the same input-shaft revolutions.
#[derive(Debug, Clone, PartialEq)]
pub struct TrainWear {
    /// Input-shaft revolutions of the checkpoints [-].
    pub revolutions: Vec<f64>,
    /// Per stage: its wear result, checkpoints at its own pinion's revolutions.
    pub stages: Vec<WearResult>,
}

/// Where a train's wear life ends.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct TrainLifeEnd {
    /// 0-based stage [-].
    pub stage: usize,
    /// The stage's gear that reaches the limit (pinion: its driving gear) .
    pub member: Member,
    /// Its tooth, when one tooth wears deeper than the rest (tooth-by-tooth wear) [-].
    pub tooth: Option<u32>,
    /// Input-shaft revolutions at the limit [-].
    pub input_revolutions: f64,
}

/// The wear life of every stage and the first to reach the limit.
#[derive(Debug, Clone, PartialEq)]
pub struct TrainLife {
    /// Per stage, its life in its own pinion's revolutions.
    pub stages: Vec<WearLife>,
    /// The stage, gear and tooth that reach the limit first; `None` when none does.
    pub first: Option<TrainLifeEnd>,
}

impl ValidTrain {
    /// Speed of stage `i`'s driving shaft over the input's [-].
    pub fn stage_ratio(&self, i: usize) -> f64 {
        self.scenario().stage_speed_ratio(i)
    }

    /// Every stage's wear with checkpoints at input-shaft `revolutions`, each stage at its own
    /// torque and speed (quasi-static or dynamic-load, as the scenario's wear model says).
    pub fn wear_runs(&self, revolutions: &[f64]) -> Result<TrainWear, GearwearError> {
        let mut stages = Vec::new();
        for (i, v) in self.stages().iter().enumerate() {
            let r = self.stage_ratio(i);
            let own: Vec<f64> = revolutions.iter().map(|x| x * r).collect();
            stages.push(v.wear_run(&own)?);
        }
        Ok(TrainWear {
            revolutions: revolutions.to_vec(),
            stages,
        })
    }

    /// The wear life of every stage to the depth `limit_m` [m], for at most `max_revolutions`
    /// input-shaft revolutions, and the first stage (its gear and tooth) to reach it.
    pub fn wear_life(
        &self,
        limit_m: f64,
        max_revolutions: f64,
    ) -> Result<TrainLife, GearwearError> {
        let mut stages = Vec::new();
        let mut first: Option<TrainLifeEnd> = None;
        for (i, v) in self.stages().iter().enumerate() {
            let r = self.stage_ratio(i);
            let life = v.wear_life(&[], limit_m, max_revolutions * r)?;
            if let Some(n) = life.life_revolutions {
                let input = n / r;
                if first.as_ref().is_none_or(|f| input < f.input_revolutions) {
                    let (member, tooth) = life
                        .wear
                        .checkpoints
                        .last()
                        .map(deepest_member)
                        .unwrap_or((Member::Pinion, None));
                    first = Some(TrainLifeEnd {
                        stage: i,
                        member,
                        tooth,
                        input_revolutions: input,
                    });
                }
            }
            stages.push(life);
        }
        Ok(TrainLife { stages, first })
    }

    /// The train's dynamic problem at one worn state per stage (`checkpoints[i]` of stage i;
    /// each with the stage's faults).
    pub fn problem(&self, checkpoints: &[&WearCheckpoint]) -> Result<TrainProblem, GearwearError> {
        if checkpoints.len() != self.stages().len() {
            return Err(GearwearError::Input(format!(
                "{} worn states for a train of {} stages: one per stage",
                checkpoints.len(),
                self.stages().len()
            )));
        }
        let stages = self
            .stages()
            .iter()
            .zip(checkpoints)
            .map(|(v, cp)| problem_of(v, cp))
            .collect::<Result<Vec<_>, _>>()?;
        Ok(TrainProblem::new(stages))
    }

    /// The train's problem with every stage unworn.
    pub fn healthy_problem(&self) -> Result<TrainProblem, GearwearError> {
        let cps = self
            .stages()
            .iter()
            .map(unworn)
            .collect::<Result<Vec<_>, _>>()?;
        self.problem(&cps.iter().collect::<Vec<_>>())
    }

    /// The run settings of the train: the first stage's (its transient and kept revolutions
    /// are input-shaft revolutions).
    pub fn options(&self, duration: Option<f64>, output_rate: Option<f64>) -> DynamicsOptions {
        DynamicsOptions::of(self.stages()[0].scenario(), duration, output_rate)
    }

    /// The train's problem at the stages' worn states after `revolutions` input-shaft
    /// revolutions of wear (0: unworn, and no wear result), with the wear.
    pub fn worn_problem(
        &self,
        revolutions: f64,
    ) -> Result<(TrainWear, TrainProblem), GearwearError> {
        if revolutions <= 0.0 {
            let wear = TrainWear {
                revolutions: vec![0.0],
                stages: Vec::new(),
            };
            return Ok((wear, self.healthy_problem()?));
        }
        let wear = self.wear_runs(&[revolutions])?;
        let cps: Vec<&WearCheckpoint> = wear
            .stages
            .iter()
            .map(|w| w.checkpoints.last())
            .collect::<Option<Vec<_>>>()
            .ok_or_else(|| GearwearError::Failed("a stage's wear run gave no checkpoint".into()))?;
        let problem = self.problem(&cps)?;
        Ok((wear, problem))
    }

    /// Simulates the train at the stages' worn states after `revolutions` input-shaft
    /// revolutions of wear (0: unworn): returns the wear and the signals.
    pub fn simulate(
        &self,
        revolutions: f64,
        opts: &DynamicsOptions,
    ) -> Result<(TrainWear, TrainResult), GearwearError> {
        let (wear, problem) = self.worn_problem(revolutions)?;
        let mut run = TrainRun::new(problem, opts)?;
        while !run.advance(usize::MAX)? {}
        let mut r = run.finish();
        for v in self.stages() {
            r.warnings.extend(v.warnings().iter().cloned());
        }
        Ok((wear, r))
    }

    /// The virtual rig's recordings of the train after `revolutions` input-shaft revolutions
    /// of wear: the train simulated (output rate at least twice the rig's sample rate, as for
    /// one stage) and recorded by each of `sensors` with the tach on `tach_shaft`
    /// ([`crate::rig::record_train`]). Returns the signals too.
    pub fn rig(
        &self,
        revolutions: f64,
        sensors: &[crate::rig::TrainSensor],
        tach_shaft: usize,
        settings: &crate::rig::RigSettings,
    ) -> Result<(TrainResult, Vec<crate::rig::RigRecording>), GearwearError> {
        let s = self.scenario();
        let opts = self.options(
            None,
            Some(s.numerics.output_rate.max(2.0 * settings.sample_rate_hz)),
        );
        let (_, signals) = self.simulate(revolutions, &opts)?;
        let teeth = s.stage_teeth();
        let recs = crate::rig::record_train(&signals, &teeth, sensors, tach_shaft, settings)?;
        Ok((signals, recs))
    }

    /// The modes of the unworn train.
    pub fn modes(&self) -> Result<Vec<TrainMode>, GearwearError> {
        Ok(crate::dynamics::train_modes(&self.healthy_problem()?))
    }
}

fn unworn(v: &ValidScenario) -> Result<WearCheckpoint, GearwearError> {
    Ok(WearSimulation::unworn_checkpoint(v.pair(), v.scenario())?)
}

/// The gear of `cp` worn deepest, with its tooth when one stands out.
fn deepest_member(cp: &WearCheckpoint) -> (Member, Option<u32>) {
    let p = cp.deepest(Member::Pinion);
    let g = cp.deepest(Member::Gear);
    if g.0 > p.0 {
        (Member::Gear, g.1)
    } else {
        (Member::Pinion, p.1)
    }
}
