//! The stages of a run on a validated scenario: stiffness report, wear run, the dynamics of
//! one worn state.

use super::{GearwearError, ValidScenario};
use crate::dynamics::{DynamicsOptions, DynamicsProblem, DynamicsResult, MeshTables};
use crate::error::Warning;
use crate::geometry::{FlankWear, GearPair};
use crate::scenario::Scenario;
use crate::signal::spectrum::mesh_harmonics;
use crate::stiffness::iso6336::{Iso6336Input, Iso6336Stiffness, iso6336_stiffness};
use crate::stiffness::{MeshStiffness, TvmsOptions, mesh_stiffness};
use crate::wear::{WearCheckpoint, WearResult, WearSimulation};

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
    /// The tip and root relief of the scenario (docs/model.md §16).
    pub relief: crate::geometry::PairRelief,
    /// The faulty teeth (gear, tooth, kind) of the scenario's `[[faults]]` (docs/model.md §17).
    pub faulty_teeth: Vec<(crate::geometry::Member, u32, &'static str)>,
    /// The root cracks of the scenario's faults: (gear, tooth, the crack as a line from its
    /// start at the root to its end, in the tooth's frame of
    /// [`crate::stiffness::ToothModel::crack_line`] [m]).
    pub cracks: Vec<(crate::geometry::Member, u32, [[f64; 2]; 2])>,
    /// The faulty teeth's factors and deviations on the engagement grid of `mesh`
    /// ([`crate::stiffness::faults::fault_tables`]); empty for identical teeth.
    pub tooth_faults: Vec<crate::stiffness::faults::ToothFault>,
    /// With faulty teeth: the mesh stiffness tooth by tooth over the hunting period
    /// (lcm(z₁, z₂) mesh cycles, at most [`BY_TOOTH_POINTS`] points), where the cycles of the
    /// faulty teeth differ from the others.
    pub by_tooth: Option<crate::stiffness::faults::ToothByTooth>,
}

/// Most points of [`StiffnessReport::by_tooth`] over the hunting period [-].
pub const BY_TOOTH_POINTS: usize = 60_000;

impl StiffnessReport {
    /// The mesh stiffness of `mesh` (e.g. a worn state's, on the same grid as the report's)
    /// tooth by tooth over the hunting period with the report's faulty teeth; None for
    /// identical teeth or a different grid.
    pub fn by_tooth_of(
        &self,
        mesh: &crate::stiffness::MeshStiffness,
    ) -> Option<crate::stiffness::faults::ToothByTooth> {
        let nodes = mesh.engagement.k_n_per_m.len();
        if self.tooth_faults.is_empty()
            || self
                .tooth_faults
                .iter()
                .any(|f| f.stiffness_factor.len() != nodes)
        {
            return None;
        }
        let cycles = self.pair.hunting_cycles().max(1);
        let per_cycle = (BY_TOOTH_POINTS / cycles as usize).clamp(8, mesh.k_n_per_m.len().max(8));
        Some(crate::stiffness::faults::mesh_stiffness_by_tooth(
            mesh,
            &self.tooth_faults,
            [self.pair.pinion.teeth, self.pair.gear.teeth],
            cycles,
            per_cycle,
        ))
    }
}

impl ValidScenario {
    /// The healthy stiffness report: geometry, mesh stiffness over one mesh period, ISO 6336.
    pub fn stiffness_report(&self) -> Result<StiffnessReport, GearwearError> {
        let (s, pair) = (self.scenario(), self.pair());
        let mut warnings = self.warnings().to_vec();
        let opts = TvmsOptions::from_scenario(s);
        let none = FlankWear::none();
        let mesh = mesh_stiffness(pair, &s.material, &none, &none, &opts)?;
        warnings.extend(mesh.warnings.iter().cloned());
        let iso = iso6336_stiffness(&Iso6336Input::from_pair(pair, &s.gear));
        let faulty_teeth = s
            .faults
            .iter()
            .map(|f| {
                use crate::scenario::{FaultGear, FaultKind};
                (
                    match f.gear {
                        FaultGear::Pinion => crate::geometry::Member::Pinion,
                        FaultGear::Gear => crate::geometry::Member::Gear,
                    },
                    f.tooth,
                    match f.kind {
                        FaultKind::Crack => "crack",
                        FaultKind::Spall => "spall",
                        FaultKind::Chip => "chip",
                        FaultKind::Pitch => "pitch error",
                    },
                )
            })
            .collect();
        let mut cracks = Vec::new();
        for f in s
            .faults
            .iter()
            .filter(|f| f.kind == crate::scenario::FaultKind::Crack)
        {
            let member = match f.gear {
                crate::scenario::FaultGear::Pinion => crate::geometry::Member::Pinion,
                crate::scenario::FaultGear::Gear => crate::geometry::Member::Gear,
            };
            let geo = match member {
                crate::geometry::Member::Pinion => &pair.pinion,
                crate::geometry::Member::Gear => &pair.gear,
            };
            let tooth = crate::stiffness::ToothModel::new(
                geo,
                &none,
                &s.material,
                pair.face_width,
                &opts,
                member,
            )?;
            cracks.push((
                member,
                f.tooth,
                tooth.crack_line(f.size, f.angle_deg.to_radians()),
            ));
        }
        let tooth_faults = crate::stiffness::faults::fault_tables(
            pair,
            s,
            mesh.engagement.k_n_per_m.len(),
            mesh.period_rad / mesh.k_n_per_m.len().max(1) as f64,
        )?;
        let mut report = StiffnessReport {
            pair: pair.clone(),
            mesh,
            iso,
            warnings,
            relief: crate::geometry::PairRelief::new(pair, &s.modification),
            faulty_teeth,
            cracks,
            tooth_faults,
            by_tooth: None,
        };
        report.by_tooth = report.by_tooth_of(&report.mesh);
        Ok(report)
    }

    /// Runs the wear simulation and records the worn states at `revolutions` (pinion
    /// revolutions). Validation warnings come first in the result's warnings.
    pub fn wear_run(&self, revolutions: &[f64]) -> Result<WearResult, GearwearError> {
        let never = std::sync::atomic::AtomicBool::new(false);
        self.wear_run_unless(revolutions, &never)
            .map(|r| r.expect("a run without a stop finishes"))
    }

    /// [`Self::wear_run`] that stops at its next wear step once `stop` is set (`Ok(None)`):
    /// what an interactive caller (Python's Ctrl-C) runs.
    pub fn wear_run_unless(
        &self,
        revolutions: &[f64],
        stop: &std::sync::atomic::AtomicBool,
    ) -> Result<Option<WearResult>, GearwearError> {
        use std::sync::atomic::Ordering;
        if self.scenario().wear.load_model == crate::scenario::WearLoadModel::Dynamic {
            let every = self.scenario().wear.dynamic_update_steps as usize;
            return Ok(self
                .wear_run_dynamic_unless(revolutions, every, stop)?
                .map(|r| r.0));
        }
        let mut sim = WearSimulation::new(self.pair(), self.scenario(), revolutions)?;
        while !sim.step()? {
            if stop.load(Ordering::Relaxed) {
                return Ok(None);
            }
        }
        Ok(Some(with_validation_warnings(self, sim.finish())))
    }

    /// The tip relief proposed for the scenario's load, F_bt/(c_γα·b) with ISO 6336-1 c_γα
    /// (docs/model.md §16) [m].
    pub fn design_tip_relief_m(&self) -> f64 {
        let (s, pair) = (self.scenario(), self.pair());
        let iso = iso6336_stiffness(&Iso6336Input::from_pair(pair, &s.gear));
        crate::stiffness::iso6336::design_relief_amount(
            &iso,
            s.operating.pinion_torque / pair.pinion.base_radius,
        )
    }

    /// Dynamic-load wear (docs/model.md §18; Ding & Kahraman 2007): the Archard update takes
    /// each flank point's pressure from the dynamic pair force at its passage — the mean over
    /// a steady record (the scenario's transient, then two revolutions at the integration
    /// rate) binned by engagement position — simulated before the first step and again every
    /// `update_every` wear steps on the worn state of the step before, and reused in between.
    /// Returns the result and the number of dynamic updates.
    pub fn wear_run_dynamic(
        &self,
        revolutions: &[f64],
        update_every: usize,
    ) -> Result<(WearResult, usize), GearwearError> {
        let never = std::sync::atomic::AtomicBool::new(false);
        self.wear_run_dynamic_unless(revolutions, update_every, &never)
            .map(|r| r.expect("a run without a stop finishes"))
    }

    /// [`Self::wear_run_dynamic`] that stops at its next wear step once `stop` is set.
    pub fn wear_run_dynamic_unless(
        &self,
        revolutions: &[f64],
        update_every: usize,
        stop: &std::sync::atomic::AtomicBool,
    ) -> Result<Option<(WearResult, usize)>, GearwearError> {
        let mut sim = WearSimulation::new(self.pair(), self.scenario(), revolutions)?;
        let mut loads = DynamicLoads::new(update_every);
        loop {
            if stop.load(std::sync::atomic::Ordering::Relaxed) {
                return Ok(None);
            }
            loads.before_step(self, &mut sim)?;
            if sim.step()? {
                break;
            }
        }
        let updates = loads.updates;
        let mut r = sim.finish();
        r.warnings.push(dynamic_wear_note(updates));
        Ok(Some((with_validation_warnings(self, r), updates)))
    }

    /// Wear life (docs/model.md §18): runs the wear until the deepest point of any tooth
    /// reaches `limit_m` [m], recording the checkpoints at `revolutions` on the way, for at
    /// most `max_revolutions` [pinion revolutions] ([`WearLifeRun`] to the end).
    pub fn wear_life(
        &self,
        revolutions: &[f64],
        limit_m: f64,
        max_revolutions: f64,
    ) -> Result<WearLife, GearwearError> {
        let mut run = WearLifeRun::new(self, revolutions, limit_m, max_revolutions)?;
        while !run.step()? {}
        Ok(run.finish())
    }

    /// The linearised problem of the unworn pair (for modes and checks).
    pub fn healthy_problem(&self) -> Result<DynamicsProblem, GearwearError> {
        let cp = WearSimulation::unworn_checkpoint(self.pair(), self.scenario())?;
        problem_of(self, &cp)
    }
}

/// The schedule of dynamic-load wear (docs/model.md §18): before the first wear step and then
/// every `every` steps, the dynamic pair forces of the present worn state (the unworn one the
/// first time) become the loads of the Archard update.
#[derive(Debug, Clone)]
pub(crate) struct DynamicLoads {
    every: usize,
    since: usize,
    /// Updates so far [-].
    pub(crate) updates: usize,
    /// The load cases simulated at each update: the scenario itself, or one validated
    /// scenario per duty-cycle block at its torque and speed (built at the first update).
    cases: Vec<ValidScenario>,
}

impl DynamicLoads {
    /// A schedule updating every `every` wear steps (at least 1).
    pub(crate) fn new(every: usize) -> Self {
        Self {
            every: every.max(1),
            since: usize::MAX,
            updates: 0,
            cases: Vec::new(),
        }
    }

    /// Call before each [`WearSimulation::step`] of `sim`.
    pub(crate) fn before_step(
        &mut self,
        v: &ValidScenario,
        sim: &mut WearSimulation,
    ) -> Result<(), GearwearError> {
        if self.since >= self.every {
            if self.cases.is_empty() {
                // each duty-cycle block's own dynamics: its torque and speed, its contact
                self.cases = if v.scenario().wear.duty_cycle.is_empty() {
                    vec![v.clone()]
                } else {
                    duty_scenarios(v.scenario())
                        .iter()
                        .map(|s| Ok(s.validate()?))
                        .collect::<Result<_, GearwearError>>()?
                };
            }
            let nodes = sim.engagement_nodes();
            let mut forces = Vec::with_capacity(self.cases.len());
            for (b, case) in self.cases.iter().enumerate() {
                // without a duty cycle, block 0's snapshot is the operating point's
                let cp = if self.updates == 0 {
                    WearSimulation::unworn_checkpoint(case.pair(), case.scenario())?
                } else {
                    sim.snapshot_at_block(b)
                };
                forces.push(dynamic_pair_forces(case, &cp, nodes)?);
            }
            sim.set_load_override(Some(forces));
            self.since = 0;
            self.updates += 1;
        }
        self.since += 1;
        Ok(())
    }
}

/// One scenario per duty-cycle block of `s`, each at the block's torque and speed with no duty
/// cycle of its own: the load cases of dynamic-load wear (one stage or a train).
pub(crate) fn duty_scenarios(s: &Scenario) -> Vec<Scenario> {
    s.wear
        .duty_cycle
        .iter()
        .map(|block| {
            let mut c = s.clone();
            c.operating.pinion_torque = block.pinion_torque;
            c.operating.speed_rpm = block.speed_rpm;
            c.wear.duty_cycle.clear();
            c
        })
        .collect()
}

/// The note a dynamic-load wear run leaves with its result.
pub(crate) fn dynamic_wear_note(updates: usize) -> Warning {
    Warning {
        kind: "dynamic_wear",
        message: format!(
            "dynamic-load wear: the dynamic pair forces were simulated {updates} times (wear.dynamic_update_steps apart)"
        ),
    }
}

/// Mean dynamic pair force at each of `nodes` engagement positions of worn state `cp` over
/// a steady record (see [`ValidScenario::wear_run_dynamic`]) [N]; positions no sample fell
/// on take their neighbours' mean.
pub fn dynamic_pair_forces(
    v: &ValidScenario,
    cp: &WearCheckpoint,
    nodes: usize,
) -> Result<Vec<f64>, GearwearError> {
    let s = v.scenario();
    let rev_s = 60.0 / s.operating.speed_rpm;
    let rate = 1.0 / s.numerics.time_step;
    let opts = dynamics_options(s, Some(2.0 * rev_s), Some(rate));
    let st = simulate_state(v, cp, &opts)?;
    let sig = &st.signals;
    Ok(binned_pair_forces(
        &sig.pinion_angle_rad,
        &sig.pair_force_n,
        v,
        cp,
        nodes,
    ))
}

/// Mean pair force [N] at each of `nodes` engagement positions of worn state `cp` of the pair
/// of `v` from a record of its driving gear's angle `angles` [rad] and its pairs' forces
/// `pair_forces` [N] (the one-stage model's `pair_force_n`): each sample's pairs binned by
/// their engagement angle; positions no sample fell on take their neighbours' mean.
pub(crate) fn binned_pair_forces(
    angles: &[f64],
    pair_forces: &[[f64; crate::dynamics::MAX_PAIRS]],
    v: &ValidScenario,
    cp: &WearCheckpoint,
    nodes: usize,
) -> Vec<f64> {
    let period = v.pair().mesh_period();
    let dtheta = period / f64::from(v.scenario().numerics.tvms_points.max(2));
    // the newest pair's engagement angle: in [θ₀, θ₀ + T), θ₀ ≤ 0 the first node's angle
    // (before the start of contact with extended contact, docs/model.md §4.1)
    let start = -(cp.contact.extended.as_ref().map_or(0, |x| x.before.len()) as f64) * dtheta;
    let (mut sum, mut cnt) = (vec![0.0; nodes], vec![0usize; nodes]);
    for (th, f) in angles.iter().zip(pair_forces) {
        let phase = (th - start).rem_euclid(period) + start;
        for (k, &fk) in f.iter().enumerate() {
            let a = (phase + k as f64 * period) / dtheta;
            let j = a.floor() as usize;
            if a >= 0.0 && j < nodes {
                sum[j] += fk;
                cnt[j] += 1;
            }
        }
    }
    let mut out: Vec<Option<f64>> = sum
        .iter()
        .zip(&cnt)
        .map(|(s, &c)| (c > 0).then(|| s / c as f64))
        .collect();
    // fill gaps from the nearest filled neighbours
    for j in 0..nodes {
        if out[j].is_none() {
            let prev = (0..j).rev().find_map(|i| out[i]);
            let next = (j + 1..nodes).find_map(|i| out[i]);
            out[j] = match (prev, next) {
                (Some(a), Some(b)) => Some(0.5 * (a + b)),
                (a, b) => a.or(b),
            };
        }
    }
    out.into_iter().map(|f| f.unwrap_or(0.0)).collect()
}

/// A wear life as a resumable run (the app steps it in its background task): the wear of
/// the scenario's load model (quasi-static, or dynamic-load with its update schedule) until
/// the deepest point of any tooth on either gear reaches the limit. The life is interpolated linearly
/// inside the step that crosses the limit (steps add at most `wear.max_depth_step`). A tooth
/// worn through ends the run with the revolutions at which it happened.
#[derive(Debug, Clone)]
pub struct WearLifeRun {
    v: ValidScenario,
    sim: WearSimulation,
    loads: Option<DynamicLoads>,
    limit_m: f64,
    max_revolutions: f64,
    life: Option<f64>,
    worn_through_at: Option<(f64, String)>,
    trace: Vec<(f64, f64)>,
    done: bool,
}

impl WearLifeRun {
    /// Checks the limits and sets the run up.
    pub fn new(
        v: &ValidScenario,
        revolutions: &[f64],
        limit_m: f64,
        max_revolutions: f64,
    ) -> Result<Self, GearwearError> {
        let pair = v.pair();
        let tooth = pair.thinner_pitch_half_thickness();
        if !(limit_m.is_finite() && limit_m > 0.0 && limit_m < tooth) {
            return Err(GearwearError::Input(format!(
                "depth limit {limit_m:e} m: must be in (0, {tooth:.4e}) m, below the thinner tooth's half-thickness at the pitch circle"
            )));
        }
        if !(max_revolutions.is_finite() && max_revolutions > 0.0 && max_revolutions <= 1e12) {
            return Err(GearwearError::Input(format!(
                "revolution limit {max_revolutions:e}: must be in (0, 1e12]"
            )));
        }
        let mut targets: Vec<f64> = revolutions
            .iter()
            .copied()
            .filter(|&r| r < max_revolutions)
            .collect();
        targets.push(max_revolutions);
        let sim = WearSimulation::new(pair, v.scenario(), &targets)?;
        let loads = (v.scenario().wear.load_model == crate::scenario::WearLoadModel::Dynamic)
            .then(|| DynamicLoads::new(v.scenario().wear.dynamic_update_steps as usize));
        Ok(Self {
            v: v.clone(),
            sim,
            loads,
            limit_m,
            max_revolutions,
            life: None,
            worn_through_at: None,
            trace: vec![(0.0, 0.0)],
            done: false,
        })
    }

    /// One wear step (with its dynamic update when one is due); `Ok(true)` when the limit,
    /// the revolution limit or a worn-through tooth ended the run.
    pub fn step(&mut self) -> Result<bool, GearwearError> {
        if self.done {
            return Ok(true);
        }
        let sim = &mut self.sim;
        if let Some(l) = &mut self.loads {
            l.before_step(&self.v, sim)?;
        }
        let (n0, d0) = (sim.revolutions(), sim.max_depth_m());
        match sim.step() {
            Ok(done) => {
                let (n1, d1) = (sim.revolutions(), sim.max_depth_m());
                if d1 >= self.limit_m {
                    let f = if d1 > d0 {
                        (self.limit_m - d0) / (d1 - d0)
                    } else {
                        1.0
                    };
                    let n = n0 + f * (n1 - n0);
                    self.life = Some(n);
                    self.trace.push((n, self.limit_m));
                    self.done = true;
                } else {
                    self.trace.push((n1, d1));
                    self.done = done;
                }
            }
            Err(crate::wear::WearError::Tvms(
                e @ crate::stiffness::TvmsError::WornThrough { .. },
            ))
            | Err(crate::wear::WearError::WornAt {
                source: e @ crate::stiffness::TvmsError::WornThrough { .. },
                ..
            }) => {
                self.worn_through_at = Some((n0, e.to_string()));
                self.done = true;
            }
            Err(e) => return Err(e.into()),
        }
        Ok(self.done)
    }

    /// The run's wear simulation.
    pub(crate) fn sim(&self) -> &WearSimulation {
        &self.sim
    }

    /// The run's wear simulation, to set its loads from outside.
    pub(crate) fn sim_mut(&mut self) -> &mut WearSimulation {
        &mut self.sim
    }

    /// The run with its dynamic loads left to the caller (a train's dynamic-load wear sets
    /// them from the train's dynamics, `ValidTrain::wear_life`): no dynamic updates of its own.
    pub(crate) fn without_own_loads(mut self) -> Self {
        self.loads = None;
        self
    }

    /// Fraction done [-]: the larger of the depth's share of the limit and the revolutions'
    /// share of the revolution limit.
    pub fn fraction_done(&self) -> f64 {
        if self.done {
            return 1.0;
        }
        (self.sim.max_depth_m() / self.limit_m)
            .max(self.sim.revolutions() / self.max_revolutions)
            .clamp(0.0, 1.0)
    }

    /// The life found.
    pub fn finish(self) -> WearLife {
        let mut wear = self.sim.finish();
        if let Some(l) = &self.loads {
            wear.warnings.push(dynamic_wear_note(l.updates));
        }
        WearLife {
            limit_m: self.limit_m,
            life_revolutions: self.life,
            worn_through_at: self.worn_through_at,
            trace: self.trace,
            wear: with_validation_warnings(&self.v, wear),
        }
    }
}

/// What [`ValidScenario::wear_life`] finds.
#[derive(Debug, Clone, PartialEq)]
pub struct WearLife {
    /// The depth limit [m].
    pub limit_m: f64,
    /// Pinion revolutions at which the deepest point of any tooth (docs/model.md §17.1) reached
    /// the limit; `None` when it did not within the revolution limit (or a tooth wore through
    /// first) [-].
    pub life_revolutions: Option<f64>,
    /// Revolutions at which a tooth wore through, with the message, if it did [-].
    pub worn_through_at: Option<(f64, String)>,
    /// The deepest depth after every wear step: (pinion revolutions [-], depth [m]), from
    /// (0, 0) to the life (or the end of the run).
    pub trace: Vec<(f64, f64)>,
    /// The checkpoints recorded on the way.
    pub wear: WearResult,
}

/// The wear result with the validation warnings and those of the unworn stiffness first.
pub(crate) fn with_validation_warnings(v: &ValidScenario, mut r: WearResult) -> WearResult {
    let mut warnings = v.warnings().to_vec();
    if let Some(first) = r.checkpoints.first() {
        warnings.extend(first.geometric.warnings.iter().cloned());
        // what a gear engineer checks first: stresses against their limits, the film
        warnings.extend(super::ContactReport::new(v.scenario(), v.pair(), first).warnings);
    }
    warnings.append(&mut r.warnings);
    r.warnings = warnings;
    r
}

/// The dynamic problem of one worn state (with the scenario's single-tooth faults).
pub fn problem_of(
    v: &ValidScenario,
    cp: &WearCheckpoint,
) -> Result<DynamicsProblem, GearwearError> {
    let s = v.scenario();
    let tables = MeshTables::new(
        s,
        &cp.geometric,
        &cp.contact,
        DynamicsProblem::friction_mode(s),
    );
    Ok(DynamicsProblem::new(
        s,
        v.pair(),
        with_faults(v, tables, &cp.teeth)?,
        cp.contact.transmission_error_m[0],
    ))
}

/// `tables` with the scenario's single-tooth faults on their grid (docs/model.md §17) and the
/// wear differences of single teeth `teeth` as further deviations (§17.1).
pub(crate) fn with_faults(
    v: &ValidScenario,
    tables: MeshTables,
    teeth: &[crate::wear::ToothWear],
) -> Result<MeshTables, GearwearError> {
    let s = v.scenario();
    if !s.has_tooth_faults() {
        return Ok(tables);
    }
    let pair = v.pair();
    // the faults' rows are on the theoretical path (held at its ends outside it)
    let nodes = tables.path_nodes();
    let mut f = crate::stiffness::faults::fault_tables(pair, s, nodes, tables.dtheta)?;
    for t in teeth {
        let row = crate::stiffness::faults::tooth_row(&mut f, t.member, t.tooth, nodes);
        // the wear's grid is the tables' own (both ⌈εN⌉ engagement nodes)
        for (e, d) in row.deviation_m.iter_mut().zip(&t.depth_difference_m) {
            *e += d;
        }
    }
    Ok(tables.with_faults(f, [pair.pinion.teeth, pair.gear.teeth]))
}

/// Validates `s` and computes its healthy stiffness report
/// ([`ValidScenario::stiffness_report`]).
pub fn stiffness_report(s: &Scenario) -> Result<StiffnessReport, GearwearError> {
    s.validate()?.stiffness_report()
}

/// Validates `s` and builds the problem of its unworn pair ([`ValidScenario::healthy_problem`]).
pub fn healthy_problem(s: &Scenario) -> Result<(GearPair, DynamicsProblem), GearwearError> {
    let v = s.validate()?;
    let p = v.healthy_problem()?;
    Ok((v.pair().clone(), p))
}

/// Validates `s` and runs its wear simulation ([`ValidScenario::wear_run`]).
pub fn wear_run(s: &Scenario, revolutions: &[f64]) -> Result<WearResult, GearwearError> {
    s.validate()?.wear_run(revolutions)
}

/// Harmonic amplitudes and signals of one worn state.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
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
    /// Which solver gave them.
    pub solver: SolverReport,
}

/// Time settings of a sweep: kept duration [s] and transient [s] (from the scenario's
/// revolution counts unless given).
pub fn dynamics_options(
    s: &Scenario,
    duration: Option<f64>,
    output_rate: Option<f64>,
) -> DynamicsOptions {
    DynamicsOptions::of(s, duration, output_rate)
}

/// Simulates one worn state (a [`StateRun`] advanced to its end).
pub fn simulate_state(
    v: &ValidScenario,
    cp: &WearCheckpoint,
    opts: &DynamicsOptions,
) -> Result<SimulatedState, GearwearError> {
    let mut run = StateRun::new(v, cp, opts)?;
    while !run.advance(usize::MAX)? {}
    Ok(run.finish())
}

/// Where a run ended: its state and reference pinion speed, for the next point of a speed
/// sweep ([`StateRun::continuing`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EndState {
    /// State [SI, see [`State`](crate::dynamics::State)].
    pub state: crate::dynamics::State,
    /// Reference pinion speed ω_ref [rad/s].
    pub speed: f64,
    /// The periodic orbit's state at θ_p = 0 when a periodic solve ended there (`state` is
    /// then the same): the next speed's solve starts from it (continuation).
    pub orbit_start: Option<crate::dynamics::State>,
}

/// Which solver gave a checkpoint's response, with the periodic solve's figures
/// (docs/model.md §7.3).
#[derive(Debug, Clone, PartialEq, Default, serde::Serialize)]
pub struct SolverReport {
    /// "periodic" or "transient".
    pub solver: &'static str,
    /// The periodic solve's figures (`None` for the transient).
    pub periodic: Option<crate::dynamics::PeriodicStats>,
    /// Why the transient was used although the periodic solver was asked for (`None`
    /// otherwise).
    pub fallback: Option<String>,
}

/// A [`SolverReport`] as read back (its name interned).
#[derive(serde::Deserialize)]
struct SolverReportText {
    solver: String,
    periodic: Option<crate::dynamics::PeriodicStats>,
    fallback: Option<String>,
}

impl<'de> serde::Deserialize<'de> for SolverReport {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let r = <SolverReportText as serde::Deserialize>::deserialize(d)?;
        Ok(Self {
            solver: crate::error::intern(r.solver),
            periodic: r.periodic,
            fallback: r.fallback,
        })
    }
}

/// A periodic solve's record, figures, orbit start, and its exact mesh harmonics 1..=5 of
/// ÿ_g and ÿ_p.
#[derive(Debug, Clone)]
struct Solved {
    record: DynamicsResult,
    stats: crate::dynamics::PeriodicStats,
    end: EndState,
    harmonics: [Vec<f64>; 2],
    warm: crate::dynamics::WarmStart,
}

/// How a [`StateRun`] computes: the transient run, or the periodic solve (done at the first
/// [`StateRun::advance`], then its record).
#[derive(Debug, Clone)]
enum Engine {
    Transient(Box<crate::dynamics::DynamicsRun>),
    Periodic(Box<PeriodicEngine>),
}

/// The periodic engine's problem, settings, fallback start, initial guess and, once solved,
/// its result.
#[derive(Debug, Clone)]
struct PeriodicEngine {
    problem: DynamicsProblem,
    opts: DynamicsOptions,
    s0: crate::dynamics::State,
    guess: Option<crate::dynamics::State>,
    /// A neighbouring checkpoint's solve to start from (continuation over wear).
    warm: Option<std::sync::Arc<crate::dynamics::WarmStart>>,
    solved: Option<Solved>,
}

/// The dynamics of one worn state as a resumable run ([`DynamicsRun`], or the periodic steady
/// state of [`crate::dynamics::solve_periodic`] with the transient run as its fallback, plus
/// the harmonics and RMS of its signals): advance it in slices of integration steps, then
/// finish it.
///
/// [`DynamicsRun`]: crate::dynamics::DynamicsRun
#[derive(Debug, Clone)]
pub struct StateRun {
    engine: Engine,
    revolutions: f64,
    friction_warning: Option<Warning>,
    samples_per_rev: usize,
    teeth: u32,
    fallback: Option<String>,
}

impl StateRun {
    /// The engine of `problem` from `s0` for `solver`; a periodic solve starts from `guess`
    /// (a state of a neighbouring orbit with θ_p = 0) when given.
    fn engine(
        solver: crate::scenario::DynamicsSolver,
        problem: DynamicsProblem,
        opts: &DynamicsOptions,
        s0: crate::dynamics::State,
        guess: Option<crate::dynamics::State>,
    ) -> Result<Engine, GearwearError> {
        Ok(match solver {
            crate::scenario::DynamicsSolver::Transient => Engine::Transient(Box::new(
                crate::dynamics::DynamicsRun::new(problem, opts, s0)?,
            )),
            crate::scenario::DynamicsSolver::Periodic => {
                // the transient's own checks and cost guard first
                crate::dynamics::check_run(&problem, opts)?;
                Engine::Periodic(Box::new(PeriodicEngine {
                    problem,
                    opts: *opts,
                    s0,
                    guess,
                    warm: None,
                    solved: None,
                }))
            }
        })
    }

    /// Builds the mesh tables of checkpoint `cp` and sets the run up from static equilibrium.
    pub fn new(
        v: &ValidScenario,
        cp: &WearCheckpoint,
        opts: &DynamicsOptions,
    ) -> Result<Self, GearwearError> {
        Self::continuing(v, cp, opts, None)
    }

    /// As [`StateRun::new`], but from the end state `from` of another run of the same pair
    /// at another speed (numerical continuation of a speed sweep, docs/model.md §19): the
    /// coordinates and the vibration velocities are kept, the shaft speeds moved by the change
    /// of the reference speed. `None` starts from static equilibrium.
    pub fn continuing(
        v: &ValidScenario,
        cp: &WearCheckpoint,
        opts: &DynamicsOptions,
        from: Option<&EndState>,
    ) -> Result<Self, GearwearError> {
        use crate::dynamics::dof::{GEAR, LOAD, MOTOR, PINION, vel};
        let (s, pair) = (v.scenario(), v.pair());
        let problem = problem_of(v, cp)?;
        let s0 = match from {
            None => problem.equilibrium(),
            Some(e) => {
                let mut x = e.state;
                let dw = problem.speed - e.speed;
                let ratio = f64::from(pair.pinion.teeth) / f64::from(pair.gear.teeth);
                x[vel(MOTOR)] += dw;
                x[vel(PINION)] += dw;
                x[vel(GEAR)] += dw * ratio;
                x[vel(LOAD)] += dw * ratio;
                x
            }
        };
        let guess = from.and_then(|e| e.orbit_start.map(|_| s0));
        Ok(Self {
            engine: Self::engine(s.numerics.solver, problem, opts, s0, guess)?,
            revolutions: cp.revolutions,
            friction_warning: MeshTables::friction_warning(s, &cp.contact),
            samples_per_rev: s.numerics.samples_per_rev as usize,
            teeth: pair.pinion.teeth,
            fallback: None,
        })
    }

    /// A run of a problem built by the caller (e.g. with a mechanism switched off) for the
    /// state at `revolutions` [pinion revolutions].
    pub(crate) fn with_problem(
        v: &ValidScenario,
        problem: DynamicsProblem,
        revolutions: f64,
        opts: &DynamicsOptions,
    ) -> Result<Self, GearwearError> {
        let s0 = problem.equilibrium();
        Ok(Self {
            engine: Self::engine(v.scenario().numerics.solver, problem, opts, s0, None)?,
            revolutions,
            friction_warning: None,
            samples_per_rev: v.scenario().numerics.samples_per_rev as usize,
            teeth: v.pair().pinion.teeth,
            fallback: None,
        })
    }

    /// Integrates up to `max_steps` steps; `Ok(true)` once the run is complete. A periodic
    /// solve is done whole at the first call (a few mesh periods' integration); where it finds
    /// no stable orbit the transient run takes over, from static equilibrium, with a note.
    pub fn advance(&mut self, max_steps: usize) -> Result<bool, GearwearError> {
        if let Engine::Periodic(e) = &mut self.engine {
            let PeriodicEngine {
                problem,
                opts,
                s0,
                guess,
                warm,
                solved,
            } = &mut **e;
            if solved.is_some() {
                return Ok(true);
            }
            let po = crate::dynamics::PeriodicOptions {
                max_steps: opts.integration_steps(),
                ..Default::default()
            };
            match crate::dynamics::solve_periodic_warm(problem, opts, &po, *guess, warm.as_deref())
            {
                Ok(orbit) => {
                    use crate::dynamics::dof::{GEAR_Y, PINION_Y};
                    *solved = Some(Solved {
                        record: orbit.record(problem, opts),
                        stats: orbit.stats,
                        end: EndState {
                            state: orbit.start(),
                            speed: problem.speed,
                            orbit_start: Some(orbit.start()),
                        },
                        harmonics: [GEAR_Y, PINION_Y].map(|d| orbit.mesh_harmonics(d, 5)),
                        warm: orbit.warm_start().clone(),
                    });
                    return Ok(true);
                }
                Err(e) => {
                    self.fallback = Some(format!("{e}: the transient integration was used"));
                    let run = crate::dynamics::DynamicsRun::new(problem.clone(), opts, *s0)?;
                    self.engine = Engine::Transient(Box::new(run));
                }
            }
        }
        match &mut self.engine {
            Engine::Transient(run) => Ok(run.advance(max_steps)?),
            Engine::Periodic(_) => Ok(true),
        }
    }

    /// The run started from the periodic solve of a neighbouring checkpoint `warm` (from
    /// [`StateRun::warm_start`] of that checkpoint's run; continuation over wear,
    /// docs/model.md §7.3). No effect on a transient run.
    pub fn with_warm(mut self, warm: Option<std::sync::Arc<crate::dynamics::WarmStart>>) -> Self {
        if let Engine::Periodic(e) = &mut self.engine {
            e.warm = warm;
        }
        self
    }

    /// What the next checkpoint's periodic solve can start from, once this run's is done.
    pub fn warm_start(&self) -> Option<std::sync::Arc<crate::dynamics::WarmStart>> {
        match &self.engine {
            Engine::Periodic(e) => e
                .solved
                .as_ref()
                .map(|s| std::sync::Arc::new(s.warm.clone())),
            Engine::Transient(_) => None,
        }
    }

    /// Fraction of the integration done [-].
    pub fn fraction_done(&self) -> f64 {
        match &self.engine {
            Engine::Transient(run) => run.fraction_done(),
            Engine::Periodic(e) => f64::from(u8::from(e.solved.is_some())),
        }
    }

    /// The state reached so far and the reference speed of the run (of a periodic solve: its
    /// orbit's state at θ_p = 0, from which the next point of a speed sweep starts).
    pub fn end_state(&self) -> EndState {
        match &self.engine {
            Engine::Transient(run) => EndState {
                state: *run.state(),
                speed: run.problem().speed,
                orbit_start: None,
            },
            Engine::Periodic(e) => e.solved.as_ref().map_or(
                EndState {
                    state: e.s0,
                    speed: e.problem.speed,
                    orbit_start: None,
                },
                |x| x.end,
            ),
        }
    }

    /// The state's signals, mesh harmonics 1..=5 (order tracking, [`mesh_harmonics`]) and RMS.
    pub fn finish(self) -> SimulatedState {
        let (mut sig, solver, exact) = match self.engine {
            Engine::Transient(run) => (
                run.finish(),
                SolverReport {
                    solver: "transient",
                    periodic: None,
                    fallback: self.fallback,
                },
                None,
            ),
            Engine::Periodic(e) => match e.solved {
                Some(x) => {
                    let Solved {
                        record,
                        stats,
                        harmonics,
                        ..
                    } = x;
                    (
                        record,
                        SolverReport {
                            solver: "periodic",
                            periodic: Some(stats),
                            fallback: None,
                        },
                        Some(harmonics),
                    )
                }
                None => (DynamicsResult::default(), SolverReport::default(), None),
            },
        };
        if let Some(f) = &solver.fallback {
            sig.warnings.push(Warning {
                kind: "periodic_fallback",
                message: f.clone(),
            });
        }
        if let Some(w) = self.friction_warning {
            sig.warnings.push(w);
        }
        let (z, per_rev) = (self.teeth, self.samples_per_rev);
        let rms = crate::signal::indicators::rms;
        let tracked = |x: &[f64]| mesh_harmonics(x, &sig.pinion_angle_rad, z, per_rev, 5);
        let [harmonics_gear_y, harmonics_pinion_y] =
            exact.unwrap_or_else(|| [tracked(&sig.accel_gear_y), tracked(&sig.accel_pinion_y)]);
        SimulatedState {
            revolutions: self.revolutions,
            harmonics_gear_y,
            harmonics_pinion_y,
            rms_gear_y: rms(&sig.accel_gear_y),
            rms_pinion_y: rms(&sig.accel_pinion_y),
            signals: sig,
            solver,
        }
    }
}
