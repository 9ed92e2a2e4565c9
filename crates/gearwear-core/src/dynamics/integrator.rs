//! The fixed-step RK4 integrator of the 8-DOF model (docs/model.md §7): resumable runs, steps
//! split at the contact jumps, each sub-step on the contact branch of its midpoint, outputs
//! through the anti-alias filter; and the run's errors and cost limits.

use super::dof::{GEAR, GEAR_X, GEAR_Y, LOAD, MOTOR, PINION, PINION_X, PINION_Y, vel};
use super::problem::Branch;
use super::*;
use crate::dynamics::decimation::antialias_taps;
use crate::error::Warning;

/// Errors of the dynamic simulation.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum DynamicsError {
    /// The state became non-finite or exploded.
    #[error(
        "dynamics diverged at t = {time_s:.6} s: time step too large ({time_step:.3e} s) for this system; lower numerics.time_step"
    )]
    Diverged {
        /// Time of detection [s].
        time_s: f64,
        /// Step used [s].
        time_step: f64,
    },
    /// Bad run settings.
    #[error("{field} = {value}: must be {allowed}")]
    BadSetting {
        /// Name of the setting.
        field: &'static str,
        /// Value given.
        value: f64,
        /// Allowed range in words.
        allowed: &'static str,
    },
    /// The run would take far too long: more integration steps than [`MAX_INTEGRATION_STEPS`].
    #[error(
        "the run needs {steps:.3e} integration steps (transient + duration over numerics.time_step), about {estimate_s:.0} s of computing; the limit is {limit:.1e} steps: raise numerics.time_step or shorten the run"
    )]
    TooCostly {
        /// Steps the run would take [-].
        steps: f64,
        /// Estimated computing time at [`SECONDS_PER_STEP`] [s].
        estimate_s: f64,
        /// The limit, [`MAX_INTEGRATION_STEPS`] [-].
        limit: f64,
    },
}

impl DynamicsError {
    /// True for errors of the settings (as opposed to a run that failed).
    pub fn is_input_error(&self) -> bool {
        !matches!(self, DynamicsError::Diverged { .. })
    }
}

/// Most integration steps one run may take [-] (2·10⁸: about 50 s of computing natively,
/// [`SECONDS_PER_STEP`]); a run asking for more is refused before it starts.
pub const MAX_INTEGRATION_STEPS: f64 = 2e8;

/// Computing time of one integration step of the default pair, natively on one core [s]
/// (1 s of simulated time, 400 000 steps, takes about 97 ms: `cargo bench --bench dynamics`).
/// For cost estimates only.
pub const SECONDS_PER_STEP: f64 = 2.5e-7;

/// Checks a run's settings (step, kept and transient durations, output rate) and its cost: the
/// integration steps times `cost_factor` (the meshes of a train) against
/// [`MAX_INTEGRATION_STEPS`].
pub(super) fn check_options(o: &DynamicsOptions, cost_factor: f64) -> Result<(), DynamicsError> {
    let dt = o.time_step;
    if !(dt.is_finite() && dt > 0.0 && dt <= 1e-3) {
        return Err(DynamicsError::BadSetting {
            field: "numerics.time_step",
            value: dt,
            allowed: "in (0, 1e-3] s",
        });
    }
    if !(o.duration.is_finite() && o.duration > 0.0 && o.duration <= 100.0) {
        return Err(DynamicsError::BadSetting {
            field: "duration",
            value: o.duration,
            allowed: "in (0, 100] s",
        });
    }
    if !(o.transient.is_finite() && o.transient >= 0.0 && o.transient <= 100.0) {
        return Err(DynamicsError::BadSetting {
            field: "transient",
            value: o.transient,
            allowed: "in [0, 100] s",
        });
    }
    if !(o.output_rate.is_finite() && o.output_rate > 0.0) {
        return Err(DynamicsError::BadSetting {
            field: "numerics.output_rate",
            value: o.output_rate,
            allowed: "> 0 Hz",
        });
    }
    let steps = o.integration_steps() * cost_factor;
    if steps > MAX_INTEGRATION_STEPS {
        return Err(DynamicsError::TooCostly {
            steps,
            estimate_s: steps * SECONDS_PER_STEP,
            limit: MAX_INTEGRATION_STEPS,
        });
    }
    Ok(())
}

/// The output's decimation: every D-th step is a sample, D = step rate / output rate (at least
/// 1), with the warning when the output rate exceeds the integration rate.
pub(super) fn output_every(o: &DynamicsOptions) -> (usize, Vec<Warning>) {
    let dt = o.time_step;
    let every = ((1.0 / (o.output_rate * dt)).round() as usize).max(1);
    let mut warnings = Vec::new();
    if 1.0 / (o.output_rate * dt) < 0.5 {
        warnings.push(Warning {
            kind: "output_rate",
            message: format!(
                "output rate {} Hz exceeds the integration rate; sampling every step ({:.0} Hz)",
                o.output_rate,
                1.0 / dt
            ),
        });
    }
    (every, warnings)
}

/// The output accelerations' FIR on the step velocities for decimation by `every`: the
/// anti-alias filter ([`antialias_taps`]) folded with the fourth-order central difference
/// [8(v₊₁ − v₋₁) − (v₊₂ − v₋₂)]/12 (times Δt), 2H + 5 taps; and H + 2, the steps after an
/// output step at which its filtered value can be formed.
pub(super) fn output_taps(every: usize) -> (Vec<f64>, usize) {
    let aa = antialias_taps(every);
    let half = (aa.len() - 1) / 2 + 2;
    let stencil = [1.0 / 12.0, -8.0 / 12.0, 0.0, 8.0 / 12.0, -1.0 / 12.0];
    let mut taps = vec![0.0f64; aa.len() + 4];
    for (i, a) in aa.iter().enumerate() {
        for (j, d) in stencil.iter().enumerate() {
            taps[i + j] += a * d;
        }
    }
    (taps, half)
}

/// The checks [`DynamicsRun::new`] makes before a run — the settings, the cost limit, a mesh
/// table of at least two nodes — without setting a run up (the periodic solve's caller checks
/// the same limits).
pub fn check_run(p: &DynamicsProblem, o: &DynamicsOptions) -> Result<(), DynamicsError> {
    check_options(o, 1.0)?;
    let nodes = p.tables.stiffness.len();
    if nodes < 2 {
        return Err(DynamicsError::BadSetting {
            field: "numerics.tvms_points",
            value: nodes as f64,
            allowed: "enough for 2 table nodes",
        });
    }
    Ok(())
}

/// Integrates the problem from its static equilibrium.
pub fn simulate(p: &DynamicsProblem, o: &DynamicsOptions) -> Result<DynamicsResult, DynamicsError> {
    simulate_from(p, o, p.equilibrium())
}

/// Integrates the problem from state `s0`.
pub fn simulate_from(
    p: &DynamicsProblem,
    o: &DynamicsOptions,
    s0: State,
) -> Result<DynamicsResult, DynamicsError> {
    let mut run = DynamicsRun::new(p.clone(), o, s0)?;
    while !run.advance(usize::MAX)? {}
    Ok(run.finish())
}

/// A simulation that can be advanced a few steps at a time and resumed (the web app runs one
/// slice per frame so the page never waits for a whole run): [`DynamicsRun::new`] checks the
/// settings and sets the run up, [`DynamicsRun::advance`] integrates up to a given number of
/// steps, [`DynamicsRun::finish`] hands over the result. Advancing in slices of any size gives
/// the same result, bit for bit, as one call.
#[derive(Debug, Clone)]
pub struct DynamicsRun {
    problem: DynamicsProblem,
    pk: PackedTables,
    /// State before step `step` [SI, see [`State`]].
    s: State,
    /// Next step to take [-].
    step: usize,
    dt: f64,
    n_transient: usize,
    every: usize,
    total: usize,
    total_ext: usize,
    /// FIR on the step velocities giving the output accelerations, times Δt [-].
    taps: Vec<f64>,
    half: usize,
    /// Four mirrored rings of 2L step velocities.
    ring: Vec<Vec<f64>>,
    limit_speed: f64,
    tl: f64,
    power: PowerBalance,
    n_power: usize,
    lost: usize,
    done: bool,
    split_at_events: bool,
    /// The lock of Δt to the mesh, when asked for ([`DynamicsOptions::mesh_locked_step`]).
    lock: Option<MeshLock>,
    r: DynamicsResult,
}

impl DynamicsRun {
    /// Checks the settings and prepares a run of `p` from state `s0`.
    pub fn new(p: DynamicsProblem, o: &DynamicsOptions, s0: State) -> Result<Self, DynamicsError> {
        check_options(o, 1.0)?;
        let dt = o.time_step;
        let (every, warnings) = output_every(o);
        let n_transient = (o.transient / dt).round() as usize;
        let n_keep = ((o.duration / dt).round() as usize).max(1);
        let n_out = n_keep / every + 1;
        let mut r = DynamicsResult {
            sample_rate_hz: 1.0 / (every as f64 * dt),
            warnings,
            ..DynamicsResult::default()
        };
        for v in r.sample_vectors_mut() {
            v.reserve_exact(n_out);
        }
        r.pair_force_n.reserve_exact(n_out);
        let pk = p.packed();
        if pk.nodes.len() < 2 {
            return Err(DynamicsError::BadSetting {
                field: "numerics.tvms_points",
                value: pk.nodes.len() as f64,
                allowed: "enough for 2 table nodes",
            });
        }
        let total = n_transient + n_keep;
        // output accelerations: the anti-alias FIR (core::decimation) applied to the
        // fourth-order central difference of the step velocities,
        // a_n = [8(v_{n+1} − v_{n−1}) − (v_{n+2} − v_{n−2})]/(12Δt), both folded into one FIR
        // of 2H + 5 taps on the velocities, centred on each output step. A point sample of the
        // acceleration would put each stiffness jump (a jump of the mesh force, so of the
        // acceleration) on the step grid, a timing error of up to half a step that does not
        // repeat from tooth to tooth unless the grid is locked to the mesh, and then adds up
        // coherently; the velocities are continuous and carry each jump at the split-step
        // instant it happened. The ring holds the last 2H + 5 step velocities; the filtered
        // value of output step c is formed H + 2 steps later, so the run goes H + 2 steps past
        // the last output.
        let (taps, half) = output_taps(every);
        // four channels, each a mirrored ring of 2L (every value written at i and i + L) so
        // the L most recent values are always one contiguous slice
        let ring = vec![vec![0.0f64; 2 * taps.len()]; 4];
        Ok(Self {
            limit_speed: 10.0 * p.speed.abs() + 100.0,
            tl: p.load_torque(),
            problem: p,
            pk,
            s: s0,
            step: 0,
            dt,
            n_transient,
            every,
            total,
            total_ext: total + half,
            taps,
            half,
            ring,
            power: PowerBalance::default(),
            n_power: 0,
            lost: 0,
            done: false,
            split_at_events: o.split_at_events,
            lock: o.mesh_locked_step.then_some(MeshLock {
                mark: 0.0,
                steps: 0,
                refine_from: usize::MAX,
            }),
            r,
        })
    }

    /// The state after the steps taken so far [SI, see [`State`]]: after the run, the state
    /// to continue from (a speed sweep starts its next point there).
    pub fn state(&self) -> &State {
        &self.s
    }

    /// The problem being integrated.
    pub fn problem(&self) -> &DynamicsProblem {
        &self.problem
    }

    /// Fraction of the run's steps taken [-] (0 to 1).
    pub fn fraction_done(&self) -> f64 {
        if self.done {
            1.0
        } else {
            self.step as f64 / (self.total_ext + 1) as f64
        }
    }

    /// Integrates up to `max_steps` RK4 steps (docs/model.md §7 equations of motion); `Ok(true)`
    /// once the run is complete.
    pub fn advance(&mut self, max_steps: usize) -> Result<bool, DynamicsError> {
        if self.done {
            return Ok(true);
        }
        let p = &self.problem;
        let pk = &self.pk;
        let r = &mut self.r;
        let ring = &mut self.ring;
        let taps = &self.taps;
        let (mut dt, every, half, n_transient, total, total_ext) = (
            self.dt,
            self.every,
            self.half,
            self.n_transient,
            self.total,
            self.total_ext,
        );
        let ring_len = taps.len();
        let mut s = self.s;
        let (mut k1, mut k2, mut k3, mut k4) = (
            [0.0; 2 * DOF],
            [0.0; 2 * DOF],
            [0.0; 2 * DOF],
            [0.0; 2 * DOF],
        );
        let mut mv = MeshValues::default();
        let split = self.split_at_events;
        let (mut lost, mut n_power, mut power) = (self.lost, self.n_power, self.power);
        let tl = self.tl;
        let limit_speed = self.limit_speed;
        let end = self.step.saturating_add(max_steps.max(1));
        let mut step = self.step;
        let mut lock = self.lock;
        while step < end {
            if let Some(l) = &mut lock {
                dt = l.step_at(step, n_transient, s[PINION], s[vel(PINION)], dt, pk.period);
                if step == n_transient {
                    r.sample_rate_hz = 1.0 / (every as f64 * dt);
                }
            }
            let own = Branch::at(pk, s[PINION]);
            p.rhs_on(pk, &s, &mut k1, &mut mv, false, &own);
            if step <= total && step >= n_transient {
                r.mesh_force_max_n = r.mesh_force_max_n.max(mv.mesh_force);
            }
            if step == 0 {
                // history before the start: the first velocity, extended back at the first
                // acceleration (so the filtered acceleration starts at it)
                for (r, &c) in ring.iter_mut().zip(&OUTPUT_CHANNELS) {
                    for back in 1..ring_len {
                        let v = s[vel(c)] - back as f64 * dt * k1[vel(c)];
                        let slot = ring_len - back;
                        r[slot] = v;
                        r[slot + ring_len] = v;
                    }
                }
            }
            let slot = step % ring_len;
            for (r, &c) in ring.iter_mut().zip(&OUTPUT_CHANNELS) {
                r[slot] = s[vel(c)];
                r[slot + ring_len] = s[vel(c)];
            }
            if step <= total && step >= n_transient && (step - n_transient).is_multiple_of(every) {
                let mut ds = [0.0; 2 * DOF];
                p.rhs_on(pk, &s, &mut ds, &mut mv, true, &own);
                r.time_s.push((step - n_transient) as f64 * dt);
                r.pinion_angle_rad.push(s[PINION]);
                r.dte_m.push(mv.delta);
                r.mesh_force_n.push(mv.mesh_force);
                r.pair_force_n.push(mv.pair_force);
                r.friction_force_n.push(mv.friction_force);
                r.mu.push(mv.mu_eff);
                r.k_mesh_n_per_m.push(mv.k_mesh);
                r.speed_pinion.push(s[vel(PINION)]);
                r.speed_gear.push(s[vel(GEAR)]);
                // contact lost: a pair that carries load in the quasi-static state at this
                // position carries none at this instant
                let lost_now = if p.tables.constant_mesh_stiffness.is_some() {
                    mv.pair_force[0] <= 0.0
                } else {
                    let last = pk.static_loaded.len().saturating_sub(1);
                    (0..own.pairs).any(|k| {
                        let theta = s[PINION] - own.origin + k as f64 * pk.period;
                        let x = ((theta - pk.start) * pk.inv_dtheta).round().max(0.0) as usize;
                        pk.static_loaded[x.min(last)] && mv.pair_force[k] <= 0.0
                    })
                };
                if lost_now {
                    lost += 1;
                }
                power.input_w += mv.motor_torque * s[vel(MOTOR)];
                power.output_w += tl * s[vel(LOAD)];
                power.damping_w += mv.damping_power;
                power.friction_w -= mv.friction_power;
                power.mesh_w += mv.mesh_power;
                n_power += 1;
            }
            if step >= half {
                let c = step - half;
                if c <= total && c >= n_transient && (c - n_transient).is_multiple_of(every) {
                    // ring slot of step c − H + m is (c − H + m) mod L = (step + 1 + m) mod L:
                    // the window starts at (step + 1) mod L and runs on contiguously in the
                    // mirror
                    let start = (step + 1) % ring_len;
                    let mut f = [0.0f64; 4];
                    for (q, r) in ring.iter().enumerate() {
                        f[q] = dot(taps, &r[start..start + ring_len]) / dt;
                    }
                    r.accel_pinion_x.push(f[0]);
                    r.accel_pinion_y.push(f[1]);
                    r.accel_gear_x.push(f[2]);
                    r.accel_gear_y.push(f[3]);
                }
            }
            if step == total_ext {
                self.done = true;
                break;
            }
            // one RK4 step of dt, split where a pair enters or leaves contact inside it (at
            // most four sub-steps), so each stiffness jump falls on a sub-step boundary; each
            // sub-step is integrated on the contact branch of its midpoint, so all four RK4
            // stages see one smooth right-hand side even when the predicted boundary misses the
            // jump (by the truncation error of the prediction, ≈ jerk·h³/(6ω)): that keeps the
            // method's order through the jumps. A pinion at rest or running backwards (no
            // prediction) and a step holding more than three jumps take each stage on its own
            // branch, as without the split.
            take_step(
                p,
                pk,
                &mut s,
                dt,
                split,
                own,
                [&mut k1, &mut k2, &mut k3, &mut k4],
                &mut mv,
            );
            if step.is_multiple_of(64) {
                let bad = s.iter().any(|x| !x.is_finite())
                    || s[vel(PINION)].abs() > limit_speed
                    || (p.base_radius[0] * s[PINION] - p.base_radius[1] * s[GEAR] + s[PINION_Y]
                        - s[GEAR_Y])
                        .abs()
                        > 1e-2;
                if bad {
                    return Err(DynamicsError::Diverged {
                        time_s: step as f64 * dt,
                        time_step: dt,
                    });
                }
            }
            step += 1;
        }
        self.step = step;
        self.s = s;
        self.dt = dt;
        self.lock = lock;
        (self.lost, self.n_power, self.power) = (lost, n_power, power);
        Ok(self.done)
    }

    /// The sampled result (call after [`DynamicsRun::advance`] returned `Ok(true)`; earlier,
    /// the record holds the samples so far).
    pub fn finish(self) -> DynamicsResult {
        let mut r = self.r;
        let mut power = self.power;
        if self.n_power > 0 {
            let n = self.n_power as f64;
            power.input_w /= n;
            power.output_w /= n;
            power.damping_w /= n;
            power.friction_w /= n;
            power.mesh_w /= n;
        }
        r.power = power;
        r.contact_loss_fraction = self.lost as f64 / r.time_s.len().max(1) as f64;
        r.steps = self.total;
        r
    }
}

/// One RK4 step of `dt` [s] from `s` (in place) given k1 = f(s) on the state's own contact
/// branch `own`: split where a pair enters or leaves contact inside it (at most four
/// sub-steps) when `split`, so each stiffness jump falls on a sub-step boundary, each sub-step
/// on the contact branch of its midpoint (docs/model.md §7, Integrator). The transient run and
/// the periodic solve ([`crate::dynamics::periodic`]) take their steps here, so both integrate
/// the same discrete map.
#[inline(always)]
#[allow(clippy::too_many_arguments)]
pub(super) fn take_step(
    p: &DynamicsProblem,
    pk: &PackedTables,
    s: &mut State,
    dt: f64,
    split: bool,
    own: Branch,
    [k1, k2, k3, k4]: [&mut State; 4],
    mv: &mut MeshValues,
) {
    if split && s[vel(PINION)] > 0.0 {
        let mut rest = dt;
        let mut current = own;
        for sub in 0..4 {
            let e = next_event(
                pk,
                s[vel(PINION)],
                s[PINION] - current.origin,
                k1[vel(PINION)],
                rest,
            );
            let (mut h, crossing) = match e.at {
                Some(t) if sub < 3 => (t, false),
                Some(_) => (rest, true),
                None => (rest, false),
            };
            // extended contact: a pair's first touch (or parting) inside the sub-step
            // is a kink of the force and a jump of its damping term, at a deflection no
            // phase gives: split there too (predicted linearly over the sub-step)
            let mut touch = None;
            if pk.extended
                && sub < 3
                && !crossing
                && let Some((t, k, entering)) = next_touch(p, pk, s, &current, h)
            {
                h = t;
                touch = Some((k, entering));
            }
            let branch = if crossing {
                None
            } else if e.at.is_none() && !e.near {
                // no jump up to the end of the sub-step: the branch of its start
                Some(current)
            } else {
                let mut b = Branch::at(
                    pk,
                    s[PINION] + 0.5 * h * s[vel(PINION)] + 0.125 * h * h * k1[vel(PINION)],
                );
                if b.same_as(&current, pk) {
                    (b.held_in, b.held_out) = (current.held_in, current.held_out);
                }
                Some(b)
            };
            if let Some(b) = &branch
                && !b.same_as(&current, pk)
            {
                p.rhs_on(pk, s, k1, mv, false, b);
            }
            rk4(
                p,
                pk,
                s,
                h,
                k1,
                [&mut *k2, &mut *k3, &mut *k4],
                mv,
                branch.as_ref(),
            );
            let last = h >= rest;
            rest -= h;
            if last {
                break;
            }
            current = Branch::at(pk, s[PINION]);
            // after a predicted touch (parting) the pair is in (out of) contact for
            // the whole next sub-step
            if let Some((k, entering)) = touch
                && k < current.pairs
            {
                let bit = 1u8 << k;
                if entering {
                    current.held_in |= bit;
                } else {
                    current.held_out |= bit;
                }
            }
            p.rhs_on(pk, s, k1, mv, false, &current);
        }
    } else {
        rk4(p, pk, s, dt, k1, [&mut *k2, &mut *k3, &mut *k4], mv, None);
    }
}

/// The degrees of freedom whose accelerations are output, in the order of the rings.
const OUTPUT_CHANNELS: [usize; 4] = [PINION_X, PINION_Y, GEAR_X, GEAR_Y];

/// The lock of the step to the mesh in two stages inside the transient (docs/model.md §7):
/// the mean pinion speed over the transient's second quarter sets the steps a mesh cycle and
/// Δt; the speed over whole mesh cycles of its second half, on the locked grid, refines Δt
/// (the friction losses, so the speed, depend slightly on where the grid falls in the mesh
/// cycle). A transient under 8 steps locks at its end on the present speed.
#[derive(Debug, Clone, Copy)]
struct MeshLock {
    /// Pinion angle at the start of the running speed measurement [rad].
    mark: f64,
    /// Steps a mesh cycle once locked (0 before) [-].
    steps: usize,
    /// Step at which the second, refining speed measurement starts (after the first lock) [-].
    refine_from: usize,
}

impl MeshLock {
    /// The step [s] to take from `step` on: `dt` unless the lock changes it there, given the
    /// pinion angle `theta` [rad] and speed `omega` [rad/s] before the step, the transient's
    /// `n_transient` steps and the mesh `period` [rad].
    fn step_at(
        &mut self,
        step: usize,
        n_transient: usize,
        theta: f64,
        omega: f64,
        dt: f64,
        period: f64,
    ) -> f64 {
        if n_transient < 8 {
            if step == n_transient
                && let Some((m, locked)) = mesh_locked_step(dt, period, omega)
            {
                self.steps = m;
                return locked;
            }
            return dt;
        }
        let (q1, q2) = (n_transient / 4, n_transient / 2);
        let mut dt = dt;
        if step == q1 {
            self.mark = theta;
        }
        if step == q2 {
            let w = (theta - self.mark) / ((q2 - q1) as f64 * dt);
            if let Some((m, locked)) = mesh_locked_step(dt, period, w) {
                dt = locked;
                self.steps = m;
                let whole = (n_transient - q2) / m;
                if whole >= 1 {
                    self.refine_from = n_transient - whole * m;
                }
            }
        }
        if step == self.refine_from {
            self.mark = theta;
        }
        if step == n_transient && self.refine_from < n_transient {
            let w = (theta - self.mark) / ((n_transient - self.refine_from) as f64 * dt);
            let refined = period / (w * self.steps as f64);
            if refined.is_finite() && (refined / dt - 1.0).abs() < 1e-3 {
                dt = refined;
            }
        }
        dt
    }
}

/// The step nearest `dt` [s] that makes one mesh cycle (`period` [rad] of pinion angle at
/// `mean_speed` [rad/s]) a whole number m of steps: (m, Δt′ = T/(ω̄ m)), m = round(T/(ω̄ Δt));
/// `None` when the speed is not positive or Δt′ would differ from Δt by more than 1 % (fewer
/// than 50 steps a mesh cycle), where the step is kept as given. Only the integration grid is
/// locked, not the output samples: with a whole number N of output samples a mesh cycle, the
/// anti-alias filter's residue of mesh harmonic N − h would fold exactly onto harmonic h and
/// add up coherently (measured on the default pair at 20 kHz output: 1× 3.5 % high).
pub(crate) fn mesh_locked_step(dt: f64, period: f64, mean_speed: f64) -> Option<(usize, f64)> {
    let t_mesh = period / mean_speed;
    if !(t_mesh.is_finite() && t_mesh > 0.0) {
        return None;
    }
    let m = (t_mesh / dt).round().max(1.0);
    let locked = t_mesh / m;
    ((locked / dt - 1.0).abs() <= 0.01).then_some((m as usize, locked))
}

/// One classical RK4 step of size `h` from `s` (in place), given k1 = f(s), with every stage
/// on `branch` (or, for `None`, on the contact branch of the stage's own state).
#[inline(always)]
#[allow(clippy::too_many_arguments)]
fn rk4(
    p: &DynamicsProblem,
    pk: &PackedTables,
    s: &mut State,
    h: f64,
    k1: &State,
    [k2, k3, k4]: [&mut State; 3],
    mv: &mut MeshValues,
    branch: Option<&Branch>,
) {
    #[inline(always)]
    fn stage(
        p: &DynamicsProblem,
        pk: &PackedTables,
        x: &State,
        k: &mut State,
        mv: &mut MeshValues,
        branch: Option<&Branch>,
    ) {
        match branch {
            Some(b) => p.rhs_on(pk, x, k, mv, false, b),
            None => p.rhs(pk, x, k, mv, false),
        }
    }
    let mut tmp = [0.0; 2 * DOF];
    for i in 0..16 {
        tmp[i] = s[i] + 0.5 * h * k1[i];
    }
    stage(p, pk, &tmp, k2, mv, branch);
    for i in 0..16 {
        tmp[i] = s[i] + 0.5 * h * k2[i];
    }
    stage(p, pk, &tmp, k3, mv, branch);
    for i in 0..16 {
        tmp[i] = s[i] + h * k3[i];
    }
    stage(p, pk, &tmp, k4, mv, branch);
    for i in 0..16 {
        s[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
    }
}

/// The first time [s] within `horizon` at which a pair of `branch` touches or parts — its
/// compression δ − e_j crosses zero — predicted from the state's δ, δ̇ and e_j at the start and
/// at the end of the horizon (the pinion at its present speed), with that pair's index and
/// whether it enters; `None` if none does (pairs the branch holds are skipped, and crossings
/// within 10⁻⁶ of the horizon of either end). Extended contact (docs/model.md §4.1).
#[inline(always)]
fn next_touch(
    p: &DynamicsProblem,
    pk: &PackedTables,
    s: &State,
    branch: &Branch,
    horizon: f64,
) -> Option<(f64, usize, bool)> {
    let [rbp, rbg] = p.base_radius;
    let delta = rbp * s[PINION] - rbg * s[GEAR] + s[PINION_Y] - s[GEAR_Y];
    let ddelta = rbp * s[vel(PINION)] - rbg * s[vel(GEAR)] + s[vel(PINION_Y)] - s[vel(GEAR_Y)];
    next_touch_of(
        pk,
        branch,
        s[PINION],
        s[vel(PINION)],
        delta,
        ddelta,
        horizon,
    )
}

/// [`next_touch`] of one mesh given its driving gear's angle `theta` [rad] and speed `w`
/// [rad/s] and its deflection `delta` [m] and rate `ddelta` [m/s] (a mesh of a gear train).
#[inline(always)]
pub(super) fn next_touch_of(
    pk: &PackedTables,
    branch: &Branch,
    theta: f64,
    w: f64,
    delta: f64,
    ddelta: f64,
    horizon: f64,
) -> Option<(f64, usize, bool)> {
    let ahead = theta + w * horizon;
    let mut best: Option<(f64, usize, bool)> = None;
    for k in 0..branch.pairs {
        if (branch.held_in | branch.held_out) & (1u8 << k) != 0 {
            continue;
        }
        let c0 = delta - super::problem::pair_deviation(pk, branch, theta, k);
        let c1 = delta + ddelta * horizon - super::problem::pair_deviation(pk, branch, ahead, k);
        if (c0 > 0.0) == (c1 > 0.0) {
            continue;
        }
        let t = horizon * c0 / (c0 - c1);
        if t > 1e-6 * horizon && t < horizon * (1.0 - 1e-6) && best.is_none_or(|b| t < b.0) {
            best = Some((t, k, c0 <= 0.0));
        }
    }
    best
}

/// The next stiffness jump ahead of a state, from [`next_event`].
#[derive(Debug, Clone, Copy)]
pub(super) struct NextEvent {
    /// Time to it [s], if it comes within the horizon (and not within `near`).
    pub(super) at: Option<f64>,
    /// A jump lies within 1e-6 of the horizon's reach ahead: the state is on the point of
    /// crossing it (a previous sub-step landed just short of it).
    pub(super) near: bool,
}

/// The next stiffness jump (a pair entering or leaving contact) ahead of state `s` at mesh
/// phase `phi` = θ_p mod T [rad], if it comes within `horizon` [s], predicted from the pinion
/// speed ω and acceleration α [rad/s²]: the root of ω t + α t²/2 = φ_e − θ_p mod T,
/// t = 2d/(ω + √(ω² + 2αd)). Jumps closer than 1e-6 of the horizon's reach are not returned
/// but flagged as `near`. For ω ≤ 0 nothing is predicted.
#[inline(always)]
pub(super) fn next_event(
    pk: &PackedTables,
    w: f64,
    phi: f64,
    accel: f64,
    horizon: f64,
) -> NextEvent {
    let mut out = NextEvent {
        at: None,
        near: false,
    };
    if pk.events.is_empty() || w.is_nan() || w <= 0.0 {
        return out;
    }
    let near = 1e-6 * w * horizon;
    for &e in &pk.events {
        let mut d = e - phi;
        if d <= 0.0 {
            d += pk.period;
        } else if d > pk.period {
            // φ < 0 before the start of contact (extended contact)
            d -= pk.period;
        }
        if d <= near {
            out.near = true;
            continue;
        }
        let disc = w * w + 2.0 * accel * d;
        if disc > 0.0 {
            let t = 2.0 * d / (w + disc.sqrt());
            if t < horizon {
                out.at = Some(out.at.map_or(t, |b: f64| b.min(t)));
            }
        }
    }
    out
}

/// Σ a_i b_i with eight independent partial sums (lets the compiler keep several
/// multiply-adds in flight instead of one dependent chain).
#[inline]
pub(super) fn dot(a: &[f64], b: &[f64]) -> f64 {
    let mut acc = [0.0f64; 8];
    let (ca, cb) = (a.chunks_exact(8), b.chunks_exact(8));
    let (ra, rb) = (ca.remainder(), cb.remainder());
    for (x, y) in ca.zip(cb) {
        for k in 0..8 {
            acc[k] += x[k] * y[k];
        }
    }
    let tail: f64 = ra.iter().zip(rb).map(|(x, y)| x * y).sum();
    acc.iter().sum::<f64>() + tail
}
