//! Dynamics of a gear train of n spur stages (docs/model.md §21.1): the eight-degree-of-freedom
//! model of §7 repeated per stage and joined by torsional shafts.
//!
//! * Degrees of freedom (2 + 6n): the motor θ_m and the load θ_L; per stage i its driving gear
//!   θ_d,i and driven gear θ_g,i, and the translations x_d, y_d, x_g, y_g of the two gears on
//!   their bearings (y along the stage's line of action, x along its friction direction). Each
//!   gear has its own bearing: two gears on one shaft are not coupled in translation (the
//!   shaft's lateral compliance between them is taken as large against the bearings').
//! * Mesh i: δ_i = r_bd,i θ_d,i − r_bg,i θ_g,i + y_d,i − y_g,i, with the stage's own tables
//!   (TVMS with wear, relief, faults and per-tooth rows, extended contact, friction), pairs and
//!   contact loss exactly as in the one-stage model ([`super::DynamicsProblem`]).
//! * Shafts: the input coupling k_c1 (motor → d,1), the shaft k_s,i from g,i to d,i+1, the
//!   output coupling k_c2 (g,n → load); torque t = k (θ_a − θ_b) + c (θ̇_a − θ̇_b).
//!   J_d,i θ̈_d,i = t_{i−1} − r_bd ΣF + M_d;  J_g,i θ̈_g,i = r_bg ΣF + M_g − t_i;
//!   J_m θ̈_m = T_m − t_0;  J_L θ̈_L = t_n − T_L, T_L = T_1 Π z_g,i/z_d,i; translations as in §7.
//! * Drive: the speed regulator T_m = T_1 + K_ω(ω_ref − θ̇_m), or a prescribed motor speed.
//!
//! **Integrator**: the one-stage model's fixed-step RK4, with a step split at the earliest
//! stiffness jump or first touch (parting) of any mesh, each sub-step on every mesh's contact
//! branch of its midpoint (docs/model.md §7): one train of one stage integrates the same
//! equations in the same order as the one-stage model. The lock of the step to the mesh is not
//! available for a train (the meshes' periods differ); it is ignored with a warning.

use super::integrator::{NextEvent, dot, next_event, next_touch_of};
use super::problem::Branch;
use super::*;
use crate::error::Warning;
use crate::scenario::{DriveModel, MAX_STAGES};

/// A gear train's physical system (SI units): its stages, each the one-stage problem of that
/// stage at its operating point, and the shafts between them.
#[derive(Debug, Clone, PartialEq)]
pub struct TrainProblem {
    /// The stages, input first: each stage's tables, base radii, tooth numbers, gear inertias
    /// (`inertia[1]`, `inertia[2]`), masses, bearings, mesh damping, torque and speed.
    pub stages: Vec<DynamicsProblem>,
    /// Motor inertia J_m [kg·m²].
    pub inertia_motor: f64,
    /// Load inertia J_L [kg·m²].
    pub inertia_load: f64,
    /// Torsional stiffness of the n + 1 shafts: input coupling, the shafts between the stages,
    /// output coupling [N·m/rad].
    pub shaft_stiffness: Vec<f64>,
    /// Their torsional damping [N·m·s/rad].
    pub shaft_damping: Vec<f64>,
    /// Input torque T_1 on the first driving gear [N·m].
    pub input_torque: f64,
    /// Reference input speed ω_ref [rad/s].
    pub speed: f64,
    /// Drive model.
    pub drive: DriveModel,
    /// Speed-regulator gain K_ω [N·m·s/rad].
    pub regulator_gain: f64,
}

/// Index of the motor rotation in a train's state [-].
pub const TRAIN_MOTOR: usize = 0;
/// Index of the load rotation in a train's state [-].
pub const TRAIN_LOAD: usize = 1;

/// Index of stage `i`'s first coordinate (θ_d; then θ_g, x_d, y_d, x_g, y_g) [-].
pub const fn stage_dof(i: usize) -> usize {
    2 + 6 * i
}

impl TrainProblem {
    /// The train of `stages` (each built by [`DynamicsProblem::new`] from the stage's
    /// one-stage scenario, `Scenario::stage_scenario`), with the motor, load, couplings, drive
    /// and operating point of the first stage's problem and the shafts between stages from
    /// each later stage's input coupling.
    ///
    /// # Panics
    /// With no stage (a train has at least one; [`TrainRun::new`] refuses more than four).
    pub fn new(stages: Vec<DynamicsProblem>) -> Self {
        let first = &stages[0];
        let last = &stages[stages.len() - 1];
        let mut k = vec![first.coupling_stiffness[0]];
        let mut c = vec![first.coupling_damping[0]];
        for s in &stages[1..] {
            k.push(s.coupling_stiffness[0]);
            c.push(s.coupling_damping[0]);
        }
        k.push(last.coupling_stiffness[1]);
        c.push(last.coupling_damping[1]);
        Self {
            inertia_motor: first.inertia[0],
            inertia_load: last.inertia[3],
            shaft_stiffness: k,
            shaft_damping: c,
            input_torque: first.pinion_torque,
            speed: first.speed,
            drive: first.drive,
            regulator_gain: first.regulator_gain,
            stages,
        }
    }

    /// Degrees of freedom 2 + 6n [-].
    pub fn dof(&self) -> usize {
        stage_dof(self.stages.len())
    }

    /// Overall ratio of output to input speed Π z_d,i/z_g,i [-].
    pub fn speed_ratio(&self) -> f64 {
        self.stages
            .iter()
            .map(|s| s.teeth[0] / s.teeth[1])
            .product()
    }

    /// Load torque T_L = T_1 Π z_g,i/z_d,i [N·m].
    pub fn load_torque(&self) -> f64 {
        self.stages
            .iter()
            .fold(self.input_torque, |t, s| t * s.teeth[1] / s.teeth[0])
    }

    /// Static-equilibrium state (each stage at its static deflection at θ_d = 0 for the first
    /// stage; the later stages where the shafts' twist puts them), every shaft at its
    /// reference speed: positions then rates, [`TrainProblem::dof`] each.
    pub fn equilibrium(&self) -> Vec<f64> {
        let n = self.dof();
        let mut s = vec![0.0; 2 * n];
        let mut theta = 0.0; // driving gear of the stage
        let mut w = self.speed;
        s[TRAIN_MOTOR] = self.input_torque / self.shaft_stiffness[0];
        s[n + TRAIN_MOTOR] = w;
        for (i, p) in self.stages.iter().enumerate() {
            let b = stage_dof(i);
            let [rbp, rbg] = p.base_radius;
            let f = p.pinion_torque / rbp;
            let yp = -f / p.bearing_stiffness[0];
            let yg = f / p.bearing_stiffness[1];
            if i > 0 {
                theta -= p.pinion_torque / self.shaft_stiffness[i];
            }
            let thg = (rbp * theta + yp - yg - p.static_deflection) / rbg;
            s[b] = theta;
            s[b + 1] = thg;
            s[b + 3] = yp;
            s[b + 5] = yg;
            s[n + b] = w;
            w *= p.teeth[0] / p.teeth[1];
            s[n + b + 1] = w;
            theta = thg;
        }
        let k = self.stages.len();
        s[TRAIN_LOAD] = theta - self.load_torque() / self.shaft_stiffness[k];
        s[n + TRAIN_LOAD] = w;
        s
    }

    /// Right-hand side ds/dt of the 2(2 + 6n) first-order equations on the given contact
    /// branches (`None`: each mesh's branch at its own angle), filling each mesh's values in
    /// `m` (the full set when `full`).
    #[inline(always)]
    fn rhs(
        &self,
        pks: &[PackedTables],
        s: &[f64],
        ds: &mut [f64],
        m: &mut [MeshValues; MAX_STAGES],
        full: bool,
        branches: &[Option<Branch>; MAX_STAGES],
    ) {
        let n = self.dof();
        let (q, v) = s.split_at(n);
        ds[..n].copy_from_slice(v);
        let shaft = |i: usize, a: usize, b: usize| {
            self.shaft_stiffness[i] * (q[a] - q[b]) + self.shaft_damping[i] * (v[a] - v[b])
        };
        let last = self.stages.len();
        // the shaft torques t_0 … t_n
        let mut t = [0.0; MAX_STAGES + 1];
        t[0] = shaft(0, TRAIN_MOTOR, stage_dof(0));
        for (i, ti) in t.iter_mut().enumerate().take(last).skip(1) {
            *ti = shaft(i, stage_dof(i - 1) + 1, stage_dof(i));
        }
        t[last] = shaft(last, stage_dof(last - 1) + 1, TRAIN_LOAD);
        for (i, p) in self.stages.iter().enumerate() {
            let pk = &pks[i];
            let b = stage_dof(i);
            let [rbp, rbg] = p.base_radius;
            let delta = rbp * q[b] - rbg * q[b + 1] + q[b + 3] - q[b + 5];
            let ddelta = rbp * v[b] - rbg * v[b + 1] + v[b + 3] - v[b + 5];
            let mv = &mut m[i];
            let br = branches[i].unwrap_or_else(|| Branch::at(pk, q[b]));
            let (sum_f, sum_ff, mom_p, mom_g, km, mu_f, k_pair) =
                p.mesh_forces(pk, &br, q[b], delta, ddelta, full, mv);
            if full {
                for f in mv.pair_force.iter_mut().skip(k_pair) {
                    *f = 0.0;
                }
            }
            let [_, ijp, ijg, _] = pk.inv_inertia;
            let [imp, img] = pk.inv_mass;
            let [kp, kg] = p.bearing_stiffness;
            let [cp, cg] = p.bearing_damping;
            ds[n + b] = (t[i] - rbp * sum_f + mom_p) * ijp;
            ds[n + b + 1] = (rbg * sum_f + mom_g - t[i + 1]) * ijg;
            ds[n + b + 2] = (-sum_ff - cp * v[b + 2] - kp * q[b + 2]) * imp;
            ds[n + b + 3] = (-sum_f - cp * v[b + 3] - kp * q[b + 3]) * imp;
            ds[n + b + 4] = (sum_ff - cg * v[b + 4] - kg * q[b + 4]) * img;
            ds[n + b + 5] = (sum_f - cg * v[b + 5] - kg * q[b + 5]) * img;
            mv.mesh_force = sum_f;
            if full {
                mv.delta = delta;
                mv.friction_force = sum_ff;
                mv.mu_eff = if sum_f > 0.0 { mu_f / sum_f } else { 0.0 };
                mv.k_mesh = km;
            }
        }
        let tm = match self.drive {
            DriveModel::SpeedRegulator => {
                self.input_torque + self.regulator_gain * (self.speed - v[TRAIN_MOTOR])
            }
            DriveModel::PrescribedMotorSpeed => 0.0,
        };
        ds[n + TRAIN_MOTOR] = match self.drive {
            DriveModel::SpeedRegulator => (tm - t[0]) * pks[0].inv_inertia[0],
            DriveModel::PrescribedMotorSpeed => 0.0,
        };
        // the last stage's own load torque T_n z_g,n/z_d,n is the train's T_L
        let tl = pks[last - 1].load_torque;
        ds[n + TRAIN_LOAD] = (t[last] - tl) * pks[last - 1].inv_inertia[3];
    }
}

/// One mesh's sampled outputs in a train's run.
#[derive(Debug, Clone, PartialEq, Default, serde::Serialize)]
pub struct MeshSeries {
    /// Dynamic transmission error δ_i [m].
    pub dte_m: Vec<f64>,
    /// Total mesh force [N].
    pub mesh_force_n: Vec<f64>,
    /// Largest total mesh force at any integration step of the kept record [N].
    pub mesh_force_max_n: f64,
    /// Mesh stiffness of the loaded pairs [N/m].
    pub k_mesh_n_per_m: Vec<f64>,
    /// Load-weighted friction coefficient [-].
    pub mu: Vec<f64>,
    /// Fraction of samples with a quasi-statically loaded pair out of contact [-].
    pub contact_loss_fraction: f64,
    /// Angle of the mesh's driving gear [rad], the engagement position of its pairs.
    pub driving_angle_rad: Vec<f64>,
    /// Normal force of each tooth pair, as the one-stage model's
    /// `DynamicsResult::pair_force_n` [N].
    pub pair_force_n: Vec<[f64; MAX_PAIRS]>,
}

/// Accelerations of one stage's two gear bodies on their bearings [m/s²].
#[derive(Debug, Clone, PartialEq, Default, serde::Serialize)]
pub struct BearingAccelerations {
    /// ẍ of the driving gear.
    pub pinion_x: Vec<f64>,
    /// ÿ of the driving gear (along the stage's line of action).
    pub pinion_y: Vec<f64>,
    /// ẍ of the driven gear.
    pub gear_x: Vec<f64>,
    /// ÿ of the driven gear.
    pub gear_y: Vec<f64>,
}

/// Sampled output of a train's simulation.
#[derive(Debug, Clone, PartialEq, Default, serde::Serialize)]
pub struct TrainResult {
    /// Sample times from the end of the transient [s].
    pub time_s: Vec<f64>,
    /// Output sampling rate [Hz].
    pub sample_rate_hz: f64,
    /// Angle of each of the n + 1 shafts (0: the input, carrying the first driving gear; i:
    /// the shaft of stage i's driven gear), unwrapped [rad].
    pub shaft_angle_rad: Vec<Vec<f64>>,
    /// Speed of each shaft [rad/s].
    pub shaft_speed_rad_s: Vec<Vec<f64>>,
    /// Per mesh, input first.
    pub meshes: Vec<MeshSeries>,
    /// Per stage, the bearing accelerations.
    pub bearings: Vec<BearingAccelerations>,
    /// Integration steps taken [-].
    pub steps: usize,
    /// Validity warnings.
    pub warnings: Vec<Warning>,
}

impl TrainResult {
    /// Mean speed of shaft `k` over the record [rev/s] (`None` without two samples).
    pub fn mean_shaft_revolutions_per_s(&self, k: usize) -> Option<f64> {
        let a = self.shaft_angle_rad.get(k)?;
        let n = a.len().min(self.time_s.len());
        if n < 2 || self.time_s[n - 1] <= self.time_s[0] {
            return None;
        }
        Some((a[n - 1] - a[0]) / std::f64::consts::TAU / (self.time_s[n - 1] - self.time_s[0]))
    }
}

/// A train's simulation in slices, as [`DynamicsRun`] for one stage.
#[derive(Debug, Clone)]
pub struct TrainRun {
    problem: TrainProblem,
    pks: Vec<PackedTables>,
    s: Vec<f64>,
    step: usize,
    dt: f64,
    n_transient: usize,
    every: usize,
    total: usize,
    total_ext: usize,
    taps: Vec<f64>,
    half: usize,
    /// Mirrored rings of the step velocities of the 4n bearing coordinates.
    ring: Vec<Vec<f64>>,
    lost: Vec<usize>,
    done: bool,
    split_at_events: bool,
    r: TrainResult,
}

/// Integrates a train from its static equilibrium (docs/model.md §21.1).
pub fn simulate_train(p: &TrainProblem, o: &DynamicsOptions) -> Result<TrainResult, DynamicsError> {
    let mut run = TrainRun::new(p.clone(), o)?;
    while !run.advance(usize::MAX)? {}
    Ok(run.finish())
}

impl TrainRun {
    /// Checks the settings and prepares a run of `p` from its static equilibrium.
    pub fn new(p: TrainProblem, o: &DynamicsOptions) -> Result<Self, DynamicsError> {
        if p.stages.is_empty() || p.stages.len() > MAX_STAGES {
            return Err(DynamicsError::BadSetting {
                field: "stages",
                value: p.stages.len() as f64,
                allowed: "1 to 4 stages",
            });
        }
        let steps_factor = p.stages.len() as f64;
        super::integrator::check_options(o, steps_factor)?;
        let dt = o.time_step;
        let (every, mut warnings) = super::integrator::output_every(o);
        if o.mesh_locked_step {
            warnings.push(Warning {
                kind: "mesh_locked_step",
                message: "numerics.mesh_locked_step is not available for a gear train (the meshes' periods differ): the step is not locked".into(),
            });
        }
        let n_transient = (o.transient / dt).round() as usize;
        let n_keep = ((o.duration / dt).round() as usize).max(1);
        let mut pks: Vec<PackedTables> = p.stages.iter().map(|s| s.packed()).collect();
        // the motor, the load and the load torque as the train's fields give them (the right-
        // hand side reads them from the first and last stages' packed tables)
        let k_last = pks.len() - 1;
        pks[0].inv_inertia[0] = 1.0 / p.inertia_motor;
        pks[k_last].inv_inertia[3] = 1.0 / p.inertia_load;
        pks[k_last].load_torque = p.load_torque();
        if pks.iter().any(|pk| pk.nodes.len() < 2) {
            return Err(DynamicsError::BadSetting {
                field: "numerics.tvms_points",
                value: 1.0,
                allowed: "enough for 2 table nodes",
            });
        }
        let (taps, half) = super::integrator::output_taps(every);
        let k = p.stages.len();
        let ring = vec![vec![0.0f64; 2 * taps.len()]; 4 * k];
        let total = n_transient + n_keep;
        let r = TrainResult {
            sample_rate_hz: 1.0 / (every as f64 * dt),
            warnings,
            shaft_angle_rad: vec![Vec::new(); k + 1],
            shaft_speed_rad_s: vec![Vec::new(); k + 1],
            meshes: vec![MeshSeries::default(); k],
            bearings: vec![BearingAccelerations::default(); k],
            ..TrainResult::default()
        };
        Ok(Self {
            s: p.equilibrium(),
            problem: p,
            pks,
            step: 0,
            dt,
            n_transient,
            every,
            total,
            total_ext: total + half,
            taps,
            half,
            ring,
            lost: vec![0; k],
            done: false,
            split_at_events: o.split_at_events,
            r,
        })
    }

    /// The problem being integrated.
    pub fn problem(&self) -> &TrainProblem {
        &self.problem
    }

    /// Fraction of the run's steps taken [-].
    pub fn fraction_done(&self) -> f64 {
        if self.done {
            1.0
        } else {
            self.step as f64 / (self.total_ext + 1) as f64
        }
    }

    /// Integrates up to `max_steps` steps; `Ok(true)` once the run is complete.
    pub fn advance(&mut self, max_steps: usize) -> Result<bool, DynamicsError> {
        if self.done {
            return Ok(true);
        }
        let p = &self.problem;
        let pks = &self.pks;
        let k = p.stages.len();
        let n = p.dof();
        let dt = self.dt;
        let ring_len = self.taps.len();
        let mut s = std::mem::take(&mut self.s);
        let mut k1 = vec![0.0; 2 * n];
        let mut ks = [vec![0.0; 2 * n], vec![0.0; 2 * n], vec![0.0; 2 * n]];
        let mut tmp = vec![0.0; 2 * n];
        let mut mv = [MeshValues::default(); MAX_STAGES];
        let limit_speed = 10.0 * p.speed.abs() + 100.0;
        let end = self.step.saturating_add(max_steps.max(1));
        let driving = |i: usize| stage_dof(i);
        let channel = |c: usize| n + stage_dof(c / 4) + [2, 3, 4, 5][c % 4];
        while self.step < end {
            let step = self.step;
            let mut own = [None; MAX_STAGES];
            for (i, o) in own.iter_mut().enumerate().take(k) {
                *o = Some(Branch::at(&pks[i], s[driving(i)]));
            }
            p.rhs(pks, &s, &mut k1, &mut mv, false, &own);
            let keep = step <= self.total && step >= self.n_transient;
            if keep {
                for (m, v) in self.r.meshes.iter_mut().zip(&mv) {
                    m.mesh_force_max_n = m.mesh_force_max_n.max(v.mesh_force);
                }
            }
            if step == 0 {
                for (c, r) in self.ring.iter_mut().enumerate() {
                    let d = channel(c);
                    for back in 1..ring_len {
                        let v = s[d] - back as f64 * dt * k1[d];
                        r[ring_len - back] = v;
                        r[2 * ring_len - back] = v;
                    }
                }
            }
            let slot = step % ring_len;
            for (c, r) in self.ring.iter_mut().enumerate() {
                let d = channel(c);
                r[slot] = s[d];
                r[slot + ring_len] = s[d];
            }
            if keep && (step - self.n_transient).is_multiple_of(self.every) {
                p.rhs(pks, &s, &mut ks[0], &mut mv, true, &own);
                self.r.time_s.push((step - self.n_transient) as f64 * dt);
                for j in 0..=k {
                    let d = if j == 0 {
                        driving(0)
                    } else {
                        driving(j - 1) + 1
                    };
                    self.r.shaft_angle_rad[j].push(s[d]);
                    self.r.shaft_speed_rad_s[j].push(s[n + d]);
                }
                for i in 0..k {
                    let m = &mut self.r.meshes[i];
                    let v = &mv[i];
                    m.dte_m.push(v.delta);
                    m.mesh_force_n.push(v.mesh_force);
                    m.k_mesh_n_per_m.push(v.k_mesh);
                    m.mu.push(v.mu_eff);
                    m.driving_angle_rad.push(s[driving(i)]);
                    m.pair_force_n.push(v.pair_force);
                    let pk = &pks[i];
                    let lost_now = if p.stages[i].tables.constant_mesh_stiffness.is_some() {
                        v.pair_force[0] <= 0.0
                    } else {
                        let b = own[i].unwrap_or_else(|| Branch::at(pk, s[driving(i)]));
                        let last = pk.static_loaded.len().saturating_sub(1);
                        (0..b.pairs).any(|j| {
                            let theta = s[driving(i)] - b.origin + j as f64 * pk.period;
                            let x = ((theta - pk.start) * pk.inv_dtheta).round().max(0.0) as usize;
                            pk.static_loaded[x.min(last)] && v.pair_force[j] <= 0.0
                        })
                    };
                    if lost_now {
                        self.lost[i] += 1;
                    }
                }
            }
            if step >= self.half {
                let c = step - self.half;
                if c <= self.total
                    && c >= self.n_transient
                    && (c - self.n_transient).is_multiple_of(self.every)
                {
                    let start = (step + 1) % ring_len;
                    for (ch, r) in self.ring.iter().enumerate() {
                        let a = dot(&self.taps, &r[start..start + ring_len]) / dt;
                        let b = &mut self.r.bearings[ch / 4];
                        match ch % 4 {
                            0 => b.pinion_x.push(a),
                            1 => b.pinion_y.push(a),
                            2 => b.gear_x.push(a),
                            _ => b.gear_y.push(a),
                        }
                    }
                }
            }
            if step == self.total_ext {
                self.done = true;
                break;
            }
            if self.split_at_events {
                let mut rest = dt;
                let mut current = own;
                let max_sub = 3 * k + 1;
                for sub in 0..max_sub {
                    let final_sub = sub + 1 == max_sub;
                    let mut ev: [NextEvent; MAX_STAGES] = [NextEvent {
                        at: None,
                        near: false,
                    }; MAX_STAGES];
                    let mut h = rest;
                    for i in 0..k {
                        let Some(b) = current[i] else { continue };
                        let d = driving(i);
                        ev[i] = next_event(&pks[i], s[n + d], s[d] - b.origin, k1[n + d], rest);
                        if let Some(t) = ev[i].at
                            && !final_sub
                        {
                            h = h.min(t);
                        }
                    }
                    let mut touch = None;
                    if !final_sub {
                        for i in 0..k {
                            let (pk, Some(b)) = (&pks[i], &current[i]) else {
                                continue;
                            };
                            if !pk.extended || s[n + driving(i)] <= 0.0 {
                                continue;
                            }
                            let d = driving(i);
                            let [rbp, rbg] = p.stages[i].base_radius;
                            let delta = rbp * s[d] - rbg * s[d + 1] + s[d + 3] - s[d + 5];
                            let ddelta =
                                rbp * s[n + d] - rbg * s[n + d + 1] + s[n + d + 3] - s[n + d + 5];
                            if let Some((t, j, entering)) =
                                next_touch_of(pk, b, s[d], s[n + d], delta, ddelta, h)
                            {
                                h = t;
                                touch = Some((i, j, entering));
                            }
                        }
                    }
                    let mut branch = [None; MAX_STAGES];
                    let mut changed = false;
                    for i in 0..k {
                        let d = driving(i);
                        let Some(cur) = current[i] else { continue };
                        branch[i] = if s[n + d] <= 0.0 || (final_sub && ev[i].at.is_some()) {
                            None
                        } else if ev[i].at.is_none_or(|t| t > h) && !ev[i].near {
                            Some(cur)
                        } else {
                            let mut b = Branch::at(
                                &pks[i],
                                s[d] + 0.5 * h * s[n + d] + 0.125 * h * h * k1[n + d],
                            );
                            if b.same_as(&cur, &pks[i]) {
                                (b.held_in, b.held_out) = (cur.held_in, cur.held_out);
                            }
                            Some(b)
                        };
                        if branch[i].is_none_or(|b| !b.same_as(&cur, &pks[i])) {
                            changed = true;
                        }
                    }
                    if changed {
                        p.rhs(pks, &s, &mut k1, &mut mv, false, &branch);
                    }
                    rk4_train(p, pks, &mut s, h, &k1, &mut ks, &mut tmp, &mut mv, &branch);
                    let last = h >= rest;
                    rest -= h;
                    if last {
                        break;
                    }
                    for (i, c) in current.iter_mut().enumerate().take(k) {
                        *c = Some(Branch::at(&pks[i], s[driving(i)]));
                    }
                    if let Some((i, j, entering)) = touch
                        && let Some(c) = &mut current[i]
                        && j < c.pairs
                    {
                        let bit = 1u8 << j;
                        if entering {
                            c.held_in |= bit;
                        } else {
                            c.held_out |= bit;
                        }
                    }
                    p.rhs(pks, &s, &mut k1, &mut mv, false, &current);
                }
            } else {
                let free = [None; MAX_STAGES];
                rk4_train(p, pks, &mut s, dt, &k1, &mut ks, &mut tmp, &mut mv, &free);
            }
            if step.is_multiple_of(64) {
                let bad = s.iter().any(|x| !x.is_finite())
                    || s[n + driving(0)].abs() > limit_speed
                    || p.stages.iter().enumerate().any(|(i, st)| {
                        let d = driving(i);
                        let [rbp, rbg] = st.base_radius;
                        (rbp * s[d] - rbg * s[d + 1] + s[d + 3] - s[d + 5]).abs() > 1e-2
                    });
                if bad {
                    // the state stays (a second advance reports the divergence again)
                    self.s = s;
                    return Err(DynamicsError::Diverged {
                        time_s: step as f64 * dt,
                        time_step: dt,
                    });
                }
            }
            self.step += 1;
        }
        self.s = s;
        Ok(self.done)
    }

    /// The sampled result.
    pub fn finish(self) -> TrainResult {
        let mut r = self.r;
        let samples = r.time_s.len().max(1) as f64;
        for (m, lost) in r.meshes.iter_mut().zip(&self.lost) {
            m.contact_loss_fraction = *lost as f64 / samples;
        }
        r.steps = self.total;
        r
    }
}

#[allow(clippy::too_many_arguments)]
#[inline(always)]
fn rk4_train(
    p: &TrainProblem,
    pks: &[PackedTables],
    s: &mut [f64],
    h: f64,
    k1: &[f64],
    [k2, k3, k4]: &mut [Vec<f64>; 3],
    tmp: &mut [f64],
    mv: &mut [MeshValues; MAX_STAGES],
    branch: &[Option<Branch>; MAX_STAGES],
) {
    let n = s.len();
    let (k2, k3, k4) = (&mut k2[..n], &mut k3[..n], &mut k4[..n]);
    let (tmp, k1) = (&mut tmp[..n], &k1[..n]);
    for ((t, x), k) in tmp.iter_mut().zip(s.iter()).zip(k1) {
        *t = x + 0.5 * h * k;
    }
    p.rhs(pks, tmp, k2, mv, false, branch);
    for ((t, x), k) in tmp.iter_mut().zip(s.iter()).zip(k2.iter()) {
        *t = x + 0.5 * h * k;
    }
    p.rhs(pks, tmp, k3, mv, false, branch);
    for ((t, x), k) in tmp.iter_mut().zip(s.iter()).zip(k3.iter()) {
        *t = x + h * k;
    }
    p.rhs(pks, tmp, k4, mv, false, branch);
    let h6 = h / 6.0;
    for ((((x, a), b), c), d) in s
        .iter_mut()
        .zip(k1)
        .zip(k2.iter())
        .zip(k3.iter())
        .zip(k4.iter())
    {
        *x += h6 * (a + 2.0 * b + 2.0 * c + d);
    }
}

/// One mode of a train.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct TrainMode {
    /// Natural frequency [Hz].
    pub frequency_hz: f64,
    /// Mass-normalised shape over the train's coordinates (θ_m, θ_L, then per stage θ_d,
    /// θ_g, x_d, y_d, x_g, y_g; 0 for a fixed θ_m).
    pub shape: Vec<f64>,
    /// Share of the mode's strain energy in each mesh, k̄_i (b_iᵀφ)² / φᵀKφ [-].
    pub mesh_energy_share: Vec<f64>,
}

/// Mass and stiffness matrices of the train linearised about each mesh's mean stiffness k̄_i
/// (no friction, no damping): M diagonal, K from the shafts, the bearings and k̄_i b_i b_iᵀ with
/// b_i = ∂δ_i/∂q (docs/model.md §21.1). Also the b_i.
#[allow(clippy::type_complexity)]
pub fn train_matrices(p: &TrainProblem) -> (Vec<f64>, Vec<Vec<f64>>, Vec<(f64, Vec<f64>)>) {
    let n = p.dof();
    let mut mass = vec![0.0; n];
    mass[TRAIN_MOTOR] = p.inertia_motor;
    mass[TRAIN_LOAD] = p.inertia_load;
    let mut k = vec![vec![0.0; n]; n];
    let spring = |k: &mut Vec<Vec<f64>>, i: usize, j: usize, c: f64| {
        k[i][i] += c;
        k[j][j] += c;
        k[i][j] -= c;
        k[j][i] -= c;
    };
    let last = p.stages.len();
    spring(&mut k, TRAIN_MOTOR, stage_dof(0), p.shaft_stiffness[0]);
    for i in 1..last {
        spring(
            &mut k,
            stage_dof(i - 1) + 1,
            stage_dof(i),
            p.shaft_stiffness[i],
        );
    }
    spring(
        &mut k,
        stage_dof(last - 1) + 1,
        TRAIN_LOAD,
        p.shaft_stiffness[last],
    );
    let mut meshes = Vec::new();
    for (i, s) in p.stages.iter().enumerate() {
        let b = stage_dof(i);
        mass[b] = s.inertia[1];
        mass[b + 1] = s.inertia[2];
        mass[b + 2] = s.mass[0];
        mass[b + 3] = s.mass[0];
        mass[b + 4] = s.mass[1];
        mass[b + 5] = s.mass[1];
        for (d, kb) in [
            (b + 2, s.bearing_stiffness[0]),
            (b + 3, s.bearing_stiffness[0]),
            (b + 4, s.bearing_stiffness[1]),
            (b + 5, s.bearing_stiffness[1]),
        ] {
            k[d][d] += kb;
        }
        let mut v = vec![0.0; n];
        v[b] = s.base_radius[0];
        v[b + 1] = -s.base_radius[1];
        v[b + 3] = 1.0;
        v[b + 5] = -1.0;
        let km = s.tables.mean_stiffness;
        for r in 0..n {
            for c in 0..n {
                k[r][c] += km * v[r] * v[c];
            }
        }
        meshes.push((km, v));
    }
    (mass, k, meshes)
}

/// The train's modes sorted by frequency, rigid-body modes left out (below 1e-3 Hz, or an
/// eigenvalue under 10⁻¹² of the largest: zero to the solver's rounding); solved as
/// the symmetric problem M^(−1/2) K M^(−1/2) (nalgebra), θ_m fixed under a prescribed motor
/// speed.
pub fn train_modes(p: &TrainProblem) -> Vec<TrainMode> {
    use nalgebra::{DMatrix, SymmetricEigen};
    let (mass, k, meshes) = train_matrices(p);
    let n = mass.len();
    let dofs: Vec<usize> = match p.drive {
        DriveModel::PrescribedMotorSpeed => (1..n).collect(),
        DriveModel::SpeedRegulator => (0..n).collect(),
    };
    let m = dofs.len();
    let a = DMatrix::<f64>::from_fn(m, m, |i, j| {
        k[dofs[i]][dofs[j]] / (mass[dofs[i]] * mass[dofs[j]]).sqrt()
    });
    let eig = SymmetricEigen::new(a);
    let top = eig.eigenvalues.iter().fold(0.0f64, |a, &b| a.max(b));
    let mut out: Vec<TrainMode> = (0..m)
        .filter_map(|c| {
            let lambda = eig.eigenvalues[c];
            let f = lambda.max(0.0).sqrt() / std::f64::consts::TAU;
            if f < 1e-3 || lambda < 1e-12 * top {
                return None;
            }
            let mut shape = vec![0.0; n];
            for (r, &d) in dofs.iter().enumerate() {
                shape[d] = eig.eigenvectors[(r, c)] / mass[d].sqrt();
            }
            let total: f64 = (0..n)
                .map(|r| shape[r] * (0..n).map(|c| k[r][c] * shape[c]).sum::<f64>())
                .sum();
            let mesh_energy_share = meshes
                .iter()
                .map(|(km, b)| {
                    let d: f64 = b.iter().zip(&shape).map(|(x, y)| x * y).sum();
                    km * d * d / total
                })
                .collect();
            Some(TrainMode {
                frequency_hz: f,
                shape,
                mesh_energy_share,
            })
        })
        .collect();
    out.sort_by(|a, b| a.frequency_hz.total_cmp(&b.frequency_hz));
    out
}

/// Names of a train's coordinates in the order of [`TrainMode::shape`]: θ_m, θ_L, then per
/// stage i (from 1) θ_d,i, θ_g,i, x_d,i, y_d,i, x_g,i, y_g,i.
pub fn train_dof_names(stages: usize) -> Vec<String> {
    let mut v = vec!["θ_m".to_string(), "θ_L".to_string()];
    for i in 1..=stages {
        for n in ["θ_d", "θ_g", "x_d", "y_d", "x_g", "y_g"] {
            v.push(format!("{n}{i}"));
        }
    }
    v
}
