//! The chain for a gear train (docs/model.md §21.1): every stage's wear at its own operating
//! point (the one-stage model on the stage's scenario, `Scenario::stage_scenario`), the
//! train's dynamics at the stages' worn states, its modes, and the wear life naming the stage
//! and tooth that reach the depth limit first. Revolutions of a train are input-shaft
//! revolutions; stage i's pinion turns r_i = r · Π_{j<i} z_d,j/z_g,j times.

use std::sync::atomic::{AtomicBool, Ordering};

use super::error::GearwearError;
use super::stages::{
    WearLife, WearLifeRun, binned_pair_forces, duty_scenarios, problem_of, with_validation_warnings,
};
use super::valid::{ValidScenario, ValidTrain};
use crate::dynamics::{DynamicsOptions, TrainMode, TrainProblem, TrainResult, TrainRun};
use crate::geometry::Member;
use crate::wear::{WearCheckpoint, WearResult, WearSimulation};

/// Integration steps between looks at a stop flag [-].
const SLICE: usize = 20_000;

/// The error of a run stopped where the caller gave no stop flag (cannot happen).
fn stopped() -> GearwearError {
    GearwearError::Failed("the run was stopped".into())
}

/// Runs `run` to its end in slices, `None` once `stop` is set.
fn finish_unless(
    mut run: TrainRun,
    stop: &AtomicBool,
) -> Result<Option<TrainResult>, GearwearError> {
    while !run.advance(SLICE)? {
        if stop.load(Ordering::Relaxed) {
            return Ok(None);
        }
    }
    Ok(Some(run.finish()))
}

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

/// A shaft of a train: its speed at the input's operating speed.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct TrainShaft {
    /// 0-based shaft (0: the input; k: the shaft of stage k's driven gear) [-].
    pub shaft: usize,
    /// Its name ("input", "intermediate", "output", or "shaft k").
    pub name: String,
    /// Its speed [rpm].
    pub speed_rpm: f64,
    /// Its speed over the input's, Π z_d/z_g of the stages before it [-].
    pub ratio: f64,
}

/// A mesh of a train at the input's operating point.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct TrainMesh {
    /// 1-based stage [-].
    pub stage: usize,
    /// Teeth of its driving gear [-].
    pub driving_teeth: u32,
    /// Teeth of its driven gear [-].
    pub driven_teeth: u32,
    /// Mesh frequency z_d n_d / 60 [Hz].
    pub frequency_hz: f64,
    /// Mesh frequency in orders of the input shaft, z_d · ratio [-].
    pub input_order: f64,
    /// Torque on its driving gear, T_1 / ratio (lossless) [N·m].
    pub pinion_torque_n_m: f64,
}

/// A train's kinematics: its shafts and meshes (docs/model.md §21).
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct TrainKinematics {
    /// The train as the recording chain writes it, e.g. `32:80,48:64`.
    pub train: String,
    /// Every shaft, the input first.
    pub shafts: Vec<TrainShaft>,
    /// Every mesh, the input stage's first.
    pub meshes: Vec<TrainMesh>,
}

impl ValidTrain {
    /// The train's shafts and meshes at the input's speed and torque.
    pub fn kinematics(&self) -> TrainKinematics {
        let s = self.scenario();
        let teeth = s.stage_teeth();
        let train = s.gear_train();
        let n_in = s.operating.speed_rpm;
        let shafts = (0..=teeth.len())
            .map(|k| {
                let ratio = s.stage_speed_ratio(k);
                TrainShaft {
                    shaft: k,
                    name: train.shaft_name(k),
                    speed_rpm: n_in * ratio,
                    ratio,
                }
            })
            .collect();
        let meshes = teeth
            .iter()
            .enumerate()
            .map(|(i, [d, g])| {
                let r = s.stage_speed_ratio(i);
                TrainMesh {
                    stage: i + 1,
                    driving_teeth: *d,
                    driven_teeth: *g,
                    frequency_hz: f64::from(*d) * n_in * r / 60.0,
                    input_order: f64::from(*d) * r,
                    pinion_torque_n_m: s.operating.pinion_torque / r,
                }
            })
            .collect();
        TrainKinematics {
            train: train.to_string(),
            shafts,
            meshes,
        }
    }

    /// Speed of stage `i`'s driving shaft over the input's [-].
    pub fn stage_ratio(&self, i: usize) -> f64 {
        self.scenario().stage_speed_ratio(i)
    }

    /// Input-shaft `revolutions` as revolutions of stage `i`'s pinion [-].
    fn stage_revolutions(&self, i: usize, revolutions: &[f64]) -> Vec<f64> {
        let r = self.stage_ratio(i);
        revolutions.iter().map(|x| x * r).collect()
    }

    /// Every stage's wear with checkpoints at input-shaft `revolutions`, each stage at its own
    /// torque and speed: quasi-static, or with `wear.load_model = dynamic` every stage's loads
    /// from the train's dynamics ([`ValidTrain::wear_runs_dynamic`]).
    pub fn wear_runs(&self, revolutions: &[f64]) -> Result<TrainWear, GearwearError> {
        self.wear_runs_unless(revolutions, &AtomicBool::new(false))?
            .ok_or_else(stopped)
    }

    /// [`ValidTrain::wear_runs`] that stops once `stop` is set (`None`: stopped): between the
    /// stages' wear runs, between dynamic-load wear steps and inside their train simulations.
    pub fn wear_runs_unless(
        &self,
        revolutions: &[f64],
        stop: &AtomicBool,
    ) -> Result<Option<TrainWear>, GearwearError> {
        if self.is_dynamic_wear() {
            return Ok(self
                .wear_runs_dynamic_unless(revolutions, stop)?
                .map(|(w, _)| w));
        }
        let mut stages = Vec::new();
        for (i, v) in self.stages().iter().enumerate() {
            if stop.load(Ordering::Relaxed) {
                return Ok(None);
            }
            stages.push(v.wear_run(&self.stage_revolutions(i, revolutions))?);
        }
        Ok(Some(TrainWear {
            revolutions: revolutions.to_vec(),
            stages,
        }))
    }

    /// True when the scenario asks for dynamic-load wear.
    fn is_dynamic_wear(&self) -> bool {
        self.scenario().wear.load_model == crate::scenario::WearLoadModel::Dynamic
    }

    /// Dynamic-load wear of a train (docs/model.md §21.2; Ding & Kahraman 2007 for one pair):
    /// the stages wear in step (the stage furthest behind in input revolutions takes the next
    /// wear step), and before the first step and whenever a stage has taken
    /// `wear.dynamic_update_steps` steps since, the **train** is simulated at every stage's
    /// present worn state — each duty-cycle block at its torque and speed — and each stage's
    /// Archard update takes its mesh's pair forces binned by engagement position, as one
    /// stage's dynamic-load wear does from its own dynamics. Returns the wear and the number
    /// of updates.
    pub fn wear_runs_dynamic(
        &self,
        revolutions: &[f64],
    ) -> Result<(TrainWear, usize), GearwearError> {
        self.wear_runs_dynamic_unless(revolutions, &AtomicBool::new(false))?
            .ok_or_else(stopped)
    }

    /// [`ValidTrain::wear_runs_dynamic`] that stops once `stop` is set (`None`: stopped).
    fn wear_runs_dynamic_unless(
        &self,
        revolutions: &[f64],
        stop: &AtomicBool,
    ) -> Result<Option<(TrainWear, usize)>, GearwearError> {
        let mut sims = Vec::new();
        for (i, v) in self.stages().iter().enumerate() {
            let own = self.stage_revolutions(i, revolutions);
            sims.push(WearSimulation::new(v.pair(), v.scenario(), &own)?);
        }
        let Some(updates) = self.run_dynamic(&mut sims, stop)? else {
            return Ok(None);
        };
        let stages = sims
            .into_iter()
            .zip(self.stages())
            .map(|(sim, v)| {
                let mut r = sim.finish();
                r.warnings.push(train_dynamic_wear_note(updates));
                with_validation_warnings(v, r)
            })
            .collect();
        Ok(Some((
            TrainWear {
                revolutions: revolutions.to_vec(),
                stages,
            },
            updates,
        )))
    }

    /// The load cases of a train's dynamic-load wear: the train itself, or one train per
    /// duty-cycle block at the block's input torque and speed.
    fn dynamic_cases(&self) -> Result<Vec<ValidTrain>, GearwearError> {
        if self.scenario().wear.duty_cycle.is_empty() {
            return Ok(vec![self.clone()]);
        }
        duty_scenarios(self.scenario())
            .iter()
            .map(|c| Ok(c.validate_train()?))
            .collect()
    }

    /// Runs `units` (one wear run per stage) to their ends in step with the train's dynamic
    /// loads ([`ValidTrain::wear_runs_dynamic`]); returns the number of dynamic updates.
    fn run_dynamic<W: StageWear>(
        &self,
        units: &mut [W],
        stop: &AtomicBool,
    ) -> Result<Option<usize>, GearwearError> {
        let every = (self.scenario().wear.dynamic_update_steps as usize).max(1);
        let cases = self.dynamic_cases()?;
        let ratios: Vec<f64> = (0..units.len()).map(|i| self.stage_ratio(i)).collect();
        let input = |u: &W, i: usize| u.sim().revolutions() / ratios[i];
        let mut done = vec![false; units.len()];
        let mut since = vec![usize::MAX; units.len()];
        let mut updates = 0;
        while let Some(i) = (0..units.len())
            .filter(|&i| !done[i])
            .min_by(|&a, &b| input(&units[a], a).total_cmp(&input(&units[b], b)))
        {
            if stop.load(Ordering::Relaxed) {
                return Ok(None);
            }
            if since[i] >= every {
                let Some(forces) = self.train_pair_forces(&cases, units, updates == 0, stop)?
                else {
                    return Ok(None);
                };
                for (u, f) in units.iter_mut().zip(forces) {
                    u.sim_mut().set_load_override(Some(f));
                }
                since.fill(0);
                updates += 1;
            }
            since[i] += 1;
            done[i] = units[i].advance()?;
        }
        Ok(Some(updates))
    }

    /// Every stage's mean pair force at each engagement node, per load case (per stage, per
    /// case): the train of each case simulated at the stages' present worn states (`first`:
    /// unworn) over its transient and two turns of its slowest driving shaft at the
    /// integration rate, each mesh's pair forces binned by its driving gear's angle.
    fn train_pair_forces<W: StageWear>(
        &self,
        cases: &[ValidTrain],
        units: &[W],
        first: bool,
        stop: &AtomicBool,
    ) -> Result<Option<Vec<Vec<Vec<f64>>>>, GearwearError> {
        let n = units.len();
        let mut out = vec![Vec::with_capacity(cases.len()); n];
        for (b, case) in cases.iter().enumerate() {
            let cps = units
                .iter()
                .zip(case.stages())
                .map(|(u, v)| {
                    if first {
                        unworn(v)
                    } else {
                        Ok(u.sim().snapshot_at_block(b))
                    }
                })
                .collect::<Result<Vec<_>, _>>()?;
            let problem = case.problem(&cps.iter().collect::<Vec<_>>())?;
            let s0 = case.stages()[0].scenario();
            let slowest = (0..n)
                .map(|k| case.stage_ratio(k))
                .fold(f64::INFINITY, f64::min);
            let rev_s = 60.0 / s0.operating.speed_rpm;
            let opts = case.options(
                Some(2.0 * rev_s / slowest),
                Some(1.0 / s0.numerics.time_step),
            );
            let Some(r) = finish_unless(TrainRun::new(problem, &opts)?, stop)? else {
                return Ok(None);
            };
            for (k, m) in r.meshes.iter().enumerate() {
                out[k].push(binned_pair_forces(
                    &m.driving_angle_rad,
                    &m.pair_force_n,
                    &case.stages()[k],
                    &cps[k],
                    units[k].sim().engagement_nodes(),
                ));
            }
        }
        Ok(Some(out))
    }

    /// The wear life of every stage to the depth `limit_m` [m], for at most `max_revolutions`
    /// input-shaft revolutions, and the first stage (its gear and tooth) to reach it. With
    /// dynamic-load wear the stages wear in step under the train's dynamic loads
    /// ([`ValidTrain::wear_runs_dynamic`]), each until its own limit.
    pub fn wear_life(
        &self,
        limit_m: f64,
        max_revolutions: f64,
    ) -> Result<TrainLife, GearwearError> {
        let stages: Vec<WearLife> = if self.is_dynamic_wear() {
            let mut runs = Vec::new();
            for (i, v) in self.stages().iter().enumerate() {
                let r = self.stage_ratio(i);
                runs.push(
                    WearLifeRun::new(v, &[], limit_m, max_revolutions * r)?.without_own_loads(),
                );
            }
            let updates = self
                .run_dynamic(&mut runs, &AtomicBool::new(false))?
                .ok_or_else(stopped)?;
            runs.into_iter()
                .map(|run| {
                    let mut life = run.finish();
                    life.wear.warnings.push(train_dynamic_wear_note(updates));
                    life
                })
                .collect()
        } else {
            self.stages()
                .iter()
                .enumerate()
                .map(|(i, v)| v.wear_life(&[], limit_m, max_revolutions * self.stage_ratio(i)))
                .collect::<Result<_, _>>()?
        };
        let mut first: Option<TrainLifeEnd> = None;
        for (i, life) in stages.iter().enumerate() {
            let r = self.stage_ratio(i);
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
        self.worn_problem_unless(revolutions, &AtomicBool::new(false))?
            .ok_or_else(stopped)
    }

    /// [`ValidTrain::worn_problem`] whose wear stops once `stop` is set (`None`: stopped).
    fn worn_problem_unless(
        &self,
        revolutions: f64,
        stop: &AtomicBool,
    ) -> Result<Option<(TrainWear, TrainProblem)>, GearwearError> {
        if revolutions <= 0.0 {
            let wear = TrainWear {
                revolutions: vec![0.0],
                stages: Vec::new(),
            };
            return Ok(Some((wear, self.healthy_problem()?)));
        }
        let Some(wear) = self.wear_runs_unless(&[revolutions], stop)? else {
            return Ok(None);
        };
        let cps: Vec<&WearCheckpoint> = wear
            .stages
            .iter()
            .map(|w| w.checkpoints.last())
            .collect::<Option<Vec<_>>>()
            .ok_or_else(|| GearwearError::Failed("a stage's wear run gave no checkpoint".into()))?;
        let problem = self.problem(&cps)?;
        Ok(Some((wear, problem)))
    }

    /// Simulates the train at the stages' worn states after `revolutions` input-shaft
    /// revolutions of wear (0: unworn): returns the wear and the signals.
    pub fn simulate(
        &self,
        revolutions: f64,
        opts: &DynamicsOptions,
    ) -> Result<(TrainWear, TrainResult), GearwearError> {
        self.simulate_unless(revolutions, opts, &AtomicBool::new(false))?
            .ok_or_else(stopped)
    }

    /// [`ValidTrain::simulate`] that stops once `stop` is set (`None`: stopped): in the wear
    /// before it ([`ValidTrain::wear_runs_unless`]) or between slices of the dynamics.
    pub fn simulate_unless(
        &self,
        revolutions: f64,
        opts: &DynamicsOptions,
        stop: &AtomicBool,
    ) -> Result<Option<(TrainWear, TrainResult)>, GearwearError> {
        let Some((wear, problem)) = self.worn_problem_unless(revolutions, stop)? else {
            return Ok(None);
        };
        let Some(mut r) = finish_unless(TrainRun::new(problem, opts)?, stop)? else {
            return Ok(None);
        };
        for v in self.stages() {
            r.warnings.extend(v.warnings().iter().cloned());
        }
        Ok(Some((wear, r)))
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
        self.rig_unless(
            revolutions,
            sensors,
            tach_shaft,
            settings,
            &AtomicBool::new(false),
        )?
        .ok_or_else(stopped)
    }

    /// [`ValidTrain::rig`] that stops between slices of the dynamics once `stop` is set
    /// (`None`: stopped).
    pub fn rig_unless(
        &self,
        revolutions: f64,
        sensors: &[crate::rig::TrainSensor],
        tach_shaft: usize,
        settings: &crate::rig::RigSettings,
        stop: &AtomicBool,
    ) -> Result<Option<(TrainResult, Vec<crate::rig::RigRecording>)>, GearwearError> {
        let s = self.scenario();
        let opts = self.options(
            None,
            Some(s.numerics.output_rate.max(2.0 * settings.sample_rate_hz)),
        );
        let Some((_, signals)) = self.simulate_unless(revolutions, &opts, stop)? else {
            return Ok(None);
        };
        let teeth = s.stage_teeth();
        let recs = crate::rig::record_train(&signals, &teeth, sensors, tach_shaft, settings)?;
        Ok(Some((signals, recs)))
    }

    /// The modes of the unworn train.
    pub fn modes(&self) -> Result<Vec<TrainMode>, GearwearError> {
        Ok(crate::dynamics::train_modes(&self.healthy_problem()?))
    }
}

/// One stage's wear in a train's dynamic-load run: a wear run to checkpoints or a life run.
trait StageWear {
    /// Its wear simulation.
    fn sim(&self) -> &WearSimulation;
    /// Its wear simulation, to set the loads.
    fn sim_mut(&mut self) -> &mut WearSimulation;
    /// One wear step; true when the stage's run is over.
    fn advance(&mut self) -> Result<bool, GearwearError>;
}

impl StageWear for WearSimulation {
    fn sim(&self) -> &WearSimulation {
        self
    }
    fn sim_mut(&mut self) -> &mut WearSimulation {
        self
    }
    fn advance(&mut self) -> Result<bool, GearwearError> {
        Ok(self.step()?)
    }
}

impl StageWear for WearLifeRun {
    fn sim(&self) -> &WearSimulation {
        WearLifeRun::sim(self)
    }
    fn sim_mut(&mut self) -> &mut WearSimulation {
        WearLifeRun::sim_mut(self)
    }
    fn advance(&mut self) -> Result<bool, GearwearError> {
        self.step()
    }
}

/// The note a train's dynamic-load wear leaves with every stage's result.
fn train_dynamic_wear_note(updates: usize) -> crate::error::Warning {
    crate::error::Warning {
        kind: "dynamic_wear",
        message: format!(
            "dynamic-load wear from the train's dynamics: every stage's pair forces were simulated {updates} times (whenever a stage had taken wear.dynamic_update_steps steps)"
        ),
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
