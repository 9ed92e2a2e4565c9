//! The periodic steady state of the constant-speed dynamics by shooting (docs/model.md §7.3,
//! physics reference §27): the response a transient integration reaches after its decay,
//! found directly.
//!
//! * **Period.** The excitation (stiffness, deviations, friction tables) is a function of the
//!   pinion angle θ_p, and the equations have no explicit time: the steady response is a
//!   *relative* periodic orbit, x(t + T) = x(t) + s, with the shift s adding Θ to θ_m and θ_p
//!   and Θ z_p/z_g to θ_g and θ_L (the deflections are unchanged) and Θ = n·2π/z_p: n = 1 mesh
//!   cycle when all teeth are alike, n = z_p (z_g) when only pinion (gear) teeth differ, n =
//!   lcm(z_p, z_g), the hunting period, when both do. T itself is unknown: with the speed
//!   regulator the mean speed sits below ω_ref by the losses over K_ω.
//! * **Shooting.** Unknowns: the 16 states at t = 0 less θ_p (the phase condition θ_p(0) = 0;
//!   with a prescribed motor speed also θ̇_m(0) = ω_ref), and T. Residual R = φ_T(x₀) − x₀ − s
//!   (with the prescribed speed the identically zero θ̇_m row dropped). φ_T integrates m steps
//!   of Δt′ = T/m with the transient run's own step ([`super::integrator`]'s `take_step`:
//!   RK4, split at the contact jumps), so both solvers integrate the same discrete map. Newton
//!   on the scaled residual (positions over the static mesh deflection δ_s, rates over δ_s
//!   times the mesh circular frequency), the Jacobian by forward differences (17
//!   trajectories: the 16 columns of the monodromy matrix M = ∂φ_T/∂x₀ and the T column),
//!   reused while each iteration shrinks the residual at least fourfold (chord steps),
//!   recomputed otherwise; steps halved while they do not lower the residual.
//!   Contact loss makes φ_T piecewise smooth: Newton with those safeguards converges there in
//!   more iterations (tests: heavy wear with contact loss).
//! * **Converged** when the largest scaled residual is below [`PeriodicOptions::tolerance`]
//!   (10⁻⁸: a DTE mismatch of 10⁻⁸ δ_s over a period, far below the RK4 error of the step).
//! * **Stability**: the Floquet multipliers are the eigenvalues of M; the flow direction's
//!   multiplier 1 (and, with a prescribed motor speed, the speed's) is excluded; the orbit
//!   is stable when the largest other |μ| is below 1. M is taken at the orbit (recomputed
//!   there when the Jacobian in use was formed far from it or the orbit loses contact).
//! * **Hunting period.** Shooting n mesh periods with a full Jacobian costs 17 n periods an
//!   iteration. Instead: the mesh-periodic orbit of the pair with all teeth alike (faults
//!   and tooth differences removed) first, then chord iterations over the n-cycle period with
//!   the Jacobian of the mean pair's monodromy raised to the n-th power (the linearised
//!   one-cycle maps differ only where a faulty tooth meshes); one trajectory of n cycles an
//!   iteration.
//! * **Cost guard.** The solve stops, and says so, when it would spend more integration steps
//!   than [`PeriodicOptions::max_steps`] (by default the transient run's own), or a period
//!   longer than that: the caller then integrates the transient
//!   (the pipeline's `StateRun` does so automatically).
//!
//! The record ([`PeriodicOrbit::record`]) is built from the stored states of one period: the
//! output samples are every D-th step of the periodic grid (D as the transient's), wrapped
//! around the period with the shift added to the angles; the accelerations through the same
//! anti-alias FIR on the step velocities (periodic, so no start-up history is needed); the
//! other outputs, powers and contact loss exactly as the transient records them. m is chosen
//! so that the period is not a whole number of output samples (the filter's residue would fold
//! coherently onto the mesh harmonics, as with the locked step).

use super::dof::{GEAR, GEAR_X, GEAR_Y, LOAD, MOTOR, PINION, PINION_X, PINION_Y, vel};
use super::integrator::{check_options, output_every, output_taps, take_step};
use super::problem::Branch;
use super::*;
use crate::scenario::DriveModel;
use nalgebra::{DMatrix, DVector};

/// Settings of the periodic solve. `Default`: 16 Newton iterations, tolerance 10⁻⁸, no step
/// budget of its own (the caller's, see [`PeriodicOptions::max_steps`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PeriodicOptions {
    /// Most Newton (chord) iterations [-].
    pub max_iterations: usize,
    /// Largest scaled residual of a converged orbit [-] (positions over the static mesh
    /// deflection, rates over it times the mesh circular frequency).
    pub tolerance: f64,
    /// Most integration steps the solve may spend, all trajectories together [-]; past it
    /// the solve gives up ([`PeriodicFailure::TooCostly`]). `f64::INFINITY`: no limit.
    pub max_steps: f64,
}

impl Default for PeriodicOptions {
    fn default() -> Self {
        Self {
            max_iterations: 16,
            tolerance: 1e-8,
            max_steps: f64::INFINITY,
        }
    }
}

/// Why no periodic orbit was returned (the transient integration is then the answer).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum PeriodicFailure {
    /// Newton did not reach the tolerance.
    #[error(
        "the periodic solve did not converge ({iterations} iterations, residual {residual:.1e})"
    )]
    NotConverged {
        /// Iterations taken [-].
        iterations: usize,
        /// Last scaled residual [-].
        residual: f64,
    },
    /// The orbit found is unstable: the transient would leave it.
    #[error("the periodic orbit is unstable (Floquet multiplier |μ| = {multiplier:.4})")]
    Unstable {
        /// Largest non-neutral Floquet multiplier's modulus [-].
        multiplier: f64,
    },
    /// The solve would spend more steps than allowed.
    #[error(
        "a periodic solve of this period ({mesh_cycles} mesh cycles) would cost more than the transient integration"
    )]
    TooCostly {
        /// The period in mesh cycles [-].
        mesh_cycles: u64,
    },
    /// A trajectory diverged (the transient integration reports it as an error).
    #[error("a shooting trajectory diverged")]
    Diverged,
    /// Not a case for shooting (no pinion rotation, a problem without a mesh table).
    #[error("{0}")]
    NotApplicable(&'static str),
}

/// Figures of a converged periodic solve.
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize, serde::Deserialize)]
pub struct PeriodicStats {
    /// Newton (chord) iterations: trajectories over the period at the iterates [-].
    pub iterations: usize,
    /// Jacobians formed by finite differences [-].
    pub jacobians: usize,
    /// Integration steps spent, all trajectories [-].
    pub steps: usize,
    /// Largest scaled residual at the orbit [-].
    pub residual: f64,
    /// Largest modulus of the Floquet multipliers other than the neutral ones [-] (< 1:
    /// stable); for a hunting period, of the mean-tooth orbit's monodromy to the n-th power
    /// unless the period's own was formed.
    pub floquet_max: f64,
    /// The period in mesh cycles n [-].
    pub mesh_cycles: u64,
    /// The period T [s].
    pub period_s: f64,
}

/// A converged periodic orbit: the states on its step grid over one period.
#[derive(Debug, Clone)]
pub struct PeriodicOrbit {
    /// Figures of the solve.
    pub stats: PeriodicStats,
    /// Step Δt′ = T/M [s].
    pub time_step: f64,
    /// States at the M + 1 grid points of one period (the last is the first plus the shift).
    states: Vec<State>,
    shift: State,
    every: usize,
    warm: WarmStart,
}

/// The period of `p` in mesh cycles: 1 for identical teeth, z_p or z_g when only the pinion's
/// or the gear's teeth differ, lcm(z_p, z_g) when both do (physics reference §27).
pub fn period_mesh_cycles(p: &DynamicsProblem) -> u64 {
    let t = &p.tables;
    if t.faults.is_empty() {
        return 1;
    }
    let [zp, zg] = t.teeth.map(u64::from);
    let pinion = t
        .faults
        .iter()
        .any(|f| f.member == crate::geometry::Member::Pinion);
    let gear = t
        .faults
        .iter()
        .any(|f| f.member == crate::geometry::Member::Gear);
    match (pinion, gear) {
        (true, true) => lcm(zp, zg),
        (true, false) => zp,
        (false, true) => zg,
        (false, false) => 1,
    }
}

fn lcm(a: u64, b: u64) -> u64 {
    let (mut x, mut y) = (a, b);
    while y != 0 {
        (x, y) = (y, x % y);
    }
    a.checked_div(x).map_or(0, |q| q * b)
}

/// The shooting problem's fixed parts: scales, unknowns, rows, the shift of one period.
struct Shooting<'a> {
    p: &'a DynamicsProblem,
    pk: PackedTables,
    split: bool,
    /// Steps a period [-].
    m: usize,
    shift: State,
    /// Scale of each state component [rad, m, rad/s, m/s].
    sc: State,
    /// Scale of the period [s].
    sc_t: f64,
    /// Free state components (the unknowns besides T).
    free: Vec<usize>,
    /// Residual rows kept.
    rows: Vec<usize>,
    /// Steps spent so far, against `budget`.
    spent: usize,
    budget: f64,
    limit_speed: f64,
    /// Keep the grid states of each iterate's trajectory (the hunting period's: the orbit's
    /// are then at hand without integrating it once more).
    keep: bool,
}

impl<'a> Shooting<'a> {
    fn new(
        p: &'a DynamicsProblem,
        o: &DynamicsOptions,
        cycles: u64,
        m: usize,
        budget: f64,
    ) -> Self {
        let [rbp, rbg] = p.base_radius;
        let big_theta = cycles as f64 * std::f64::consts::TAU / p.teeth[0];
        let ratio = p.teeth[0] / p.teeth[1];
        let mut shift = [0.0; 2 * DOF];
        shift[MOTOR] = big_theta;
        shift[PINION] = big_theta;
        shift[GEAR] = big_theta * ratio;
        shift[LOAD] = big_theta * ratio;
        let k = p
            .tables
            .constant_mesh_stiffness
            .unwrap_or(p.tables.mean_stiffness);
        let ds = (p.pinion_torque.abs() / rbp / k).max(1e-9);
        let wm = p.mesh_frequency() * std::f64::consts::TAU;
        let mut sc = [0.0; 2 * DOF];
        for (i, r) in [(MOTOR, rbp), (PINION, rbp), (GEAR, rbg), (LOAD, rbg)] {
            sc[i] = ds / r;
        }
        for i in [PINION_X, PINION_Y, GEAR_X, GEAR_Y] {
            sc[i] = ds;
        }
        for i in 0..DOF {
            sc[vel(i)] = sc[i] * wm;
        }
        let prescribed = p.drive == DriveModel::PrescribedMotorSpeed;
        let free = (0..2 * DOF)
            .filter(|&i| i != PINION && !(prescribed && i == vel(MOTOR)))
            .collect();
        let rows = (0..2 * DOF)
            .filter(|&i| !(prescribed && i == vel(MOTOR)))
            .collect();
        Self {
            p,
            pk: p.packed(),
            split: o.split_at_events,
            m,
            shift,
            sc,
            sc_t: ds / (rbp * p.speed.abs().max(1e-9)),
            free,
            rows,
            spent: 0,
            budget,
            limit_speed: 10.0 * p.speed.abs() + 100.0,
            keep: false,
        }
    }

    /// Neutral Floquet multipliers: the flow's, and the motor speed's when prescribed.
    fn neutral(&self) -> usize {
        2 * DOF + 1 - self.free.len()
    }

    /// φ_T(x₀): `m` steps of T/m from `x0`; the states on the grid into `keep` when given.
    fn trajectory(
        &mut self,
        x0: &State,
        period: f64,
        mut keep: Option<&mut Vec<State>>,
    ) -> Result<State, PeriodicFailure> {
        if self.spent as f64 + self.m as f64 > self.budget {
            return Err(PeriodicFailure::TooCostly {
                mesh_cycles: (self.shift[PINION] * self.p.teeth[0] / std::f64::consts::TAU).round()
                    as u64,
            });
        }
        let (p, pk) = (self.p, &self.pk);
        let dt = period / self.m as f64;
        let mut s = *x0;
        let (mut k1, mut k2, mut k3, mut k4) = (
            [0.0; 2 * DOF],
            [0.0; 2 * DOF],
            [0.0; 2 * DOF],
            [0.0; 2 * DOF],
        );
        let mut mv = MeshValues::default();
        if let Some(k) = keep.as_deref_mut() {
            k.clear();
            k.reserve_exact(self.m + 1);
        }
        for step in 0..self.m {
            if let Some(k) = keep.as_deref_mut() {
                k.push(s);
            }
            let own = Branch::at(pk, s[PINION]);
            p.rhs_on(pk, &s, &mut k1, &mut mv, false, &own);
            take_step(
                p,
                pk,
                &mut s,
                dt,
                self.split,
                own,
                [&mut k1, &mut k2, &mut k3, &mut k4],
                &mut mv,
            );
            if step % 64 == 63 {
                let [rbp, rbg] = p.base_radius;
                let bad = s.iter().any(|x| !x.is_finite())
                    || s[vel(PINION)].abs() > self.limit_speed
                    || (rbp * s[PINION] - rbg * s[GEAR] + s[PINION_Y] - s[GEAR_Y]).abs() > 1e-2;
                if bad {
                    return Err(PeriodicFailure::Diverged);
                }
            }
        }
        if s.iter().any(|x| !x.is_finite()) {
            return Err(PeriodicFailure::Diverged);
        }
        if let Some(k) = keep {
            k.push(s);
        }
        self.spent += self.m;
        Ok(s)
    }

    /// The scaled residual (R_i / scale_i over the kept rows) of the end state `end` of a
    /// trajectory from `x0`.
    fn residual(&self, x0: &State, end: &State) -> DVector<f64> {
        DVector::from_iterator(
            self.rows.len(),
            self.rows
                .iter()
                .map(|&i| (end[i] - x0[i] - self.shift[i]) / self.sc[i]),
        )
    }

    /// The monodromy matrix M = ∂φ_T/∂x₀ (16 × 16, scaled: column j over scale_j, row i over
    /// scale_i, which leaves its eigenvalues) and ∂φ_T/∂T (scaled by the scale of T), by
    /// forward differences of 10⁻⁶ scales around (x0, T) whose trajectory ends at `end`.
    fn jacobian(
        &mut self,
        x0: &State,
        period: f64,
        end: &State,
    ) -> Result<(DMatrix<f64>, DVector<f64>), PeriodicFailure> {
        let h = 1e-6;
        let n = 2 * DOF;
        let mut m = DMatrix::zeros(n, n);
        for j in 0..n {
            let mut x = *x0;
            x[j] += h * self.sc[j];
            let e = self.trajectory(&x, period, None)?;
            for i in 0..n {
                m[(i, j)] = (e[i] - end[i]) / (h * self.sc[i]);
            }
        }
        let e = self.trajectory(x0, period + h * self.sc_t, None)?;
        let dt = DVector::from_iterator(n, (0..n).map(|i| (e[i] - end[i]) / (h * self.sc[i])));
        Ok((m, dt))
    }

    /// The Newton matrix ∂R/∂(free states, T), scaled, from the scaled monodromy `m` and
    /// ∂φ/∂T `dt`.
    fn newton_matrix(&self, m: &DMatrix<f64>, dt: &DVector<f64>) -> DMatrix<f64> {
        let (nr, nc) = (self.rows.len(), self.free.len() + 1);
        DMatrix::from_fn(nr, nc, |r, c| {
            let i = self.rows[r];
            if c < self.free.len() {
                let j = self.free[c];
                m[(i, j)] - if i == j { 1.0 } else { 0.0 }
            } else {
                dt[i]
            }
        })
    }

    /// (x₀, T) moved by the scaled Newton step `d` times `lambda`.
    fn moved(&self, x0: &State, period: f64, d: &DVector<f64>, lambda: f64) -> (State, f64) {
        let mut x = *x0;
        for (c, &j) in self.free.iter().enumerate() {
            x[j] += lambda * d[c] * self.sc[j];
        }
        (x, period + lambda * d[self.free.len()] * self.sc_t)
    }

    /// The Newton step `d` from (x, T), halved while it does not lower the residual below
    /// `norm` (at most five tries, each a trajectory counted in `iterations`): the accepted
    /// trial, or `None`.
    fn line_search(
        &mut self,
        x: &State,
        t: f64,
        d: &DVector<f64>,
        norm: f64,
        iterations: &mut usize,
    ) -> Result<Option<Trial>, PeriodicFailure> {
        let mut lambda = 1.0;
        for _ in 0..5 {
            let (xt, tt) = self.moved(x, t, d, lambda);
            let mut states = Vec::new();
            let keep = self.keep;
            let et = self.trajectory(&xt, tt, keep.then_some(&mut states))?;
            *iterations += 1;
            let rt = self.residual(&xt, &et);
            if rt.amax() < norm {
                return Ok(Some(Trial {
                    x: xt,
                    t: tt,
                    end: et,
                    r: rt,
                    lambda,
                    states,
                }));
            }
            lambda *= 0.5;
        }
        Ok(None)
    }

    /// The largest Floquet multiplier's modulus of the scaled monodromy `m`, the neutral
    /// ones (nearest 1) left out.
    fn floquet_max(&self, m: &DMatrix<f64>) -> f64 {
        let ev = m.clone().complex_eigenvalues();
        let mut d: Vec<(f64, f64)> = ev
            .iter()
            .map(|z| (((z.re - 1.0).powi(2) + z.im * z.im).sqrt(), z.norm()))
            .collect();
        d.sort_by(|a, b| a.0.total_cmp(&b.0));
        d.iter()
            .skip(self.neutral())
            .map(|x| x.1)
            .fold(0.0, f64::max)
    }
}

/// An accepted Newton trial: the iterate, its trajectory's end, scaled residual, the step
/// fraction taken and (when kept) the grid states.
struct Trial {
    x: State,
    t: f64,
    end: State,
    r: DVector<f64>,
    lambda: f64,
    states: Vec<State>,
}

/// What one shooting solve ends with.
struct Shot {
    x0: State,
    period: f64,
    /// Scaled monodromy at (or near) the orbit and ∂φ/∂T.
    m: DMatrix<f64>,
    dt: DVector<f64>,
    iterations: usize,
    jacobians: usize,
    residual: f64,
    /// The Jacobian in use was formed at the orbit's trajectory or with a residual below 10⁻².
    m_at_orbit: bool,
    /// Largest ratio of successive residuals over the accepted steps (0 when the start was
    /// already converged) [-].
    max_contraction: f64,
    /// The grid states of the orbit's trajectory, when the shooting keeps them.
    states: Vec<State>,
}

/// What a converged solve hands the solve of a neighbouring state (the next wear checkpoint:
/// continuation over wear, docs/model.md §7.3): its orbit's start and period, the scaled
/// monodromy and ∂φ/∂T of the mesh-cycle orbit (for a hunting period, those of its mean-tooth
/// orbit).
#[derive(Debug, Clone, PartialEq)]
pub struct WarmStart {
    x0: State,
    period: f64,
    m: DMatrix<f64>,
    dt: DVector<f64>,
}

/// Newton–chord iterations from (x0, T) with the Jacobian `j0` (formed here when `None`).
fn newton(
    sh: &mut Shooting,
    x0: State,
    period: f64,
    j0: Option<(DMatrix<f64>, DVector<f64>)>,
    po: &PeriodicOptions,
    allow_jacobian: bool,
) -> Result<Shot, PeriodicFailure> {
    let (mut x, mut t) = (x0, period);
    let mut kept = Vec::new();
    let mut end = sh.trajectory(&x, t, sh.keep.then_some(&mut kept))?;
    let mut r = sh.residual(&x, &end);
    let mut norm = r.amax();
    let mut iterations = 1;
    let mut jacobians = 0;
    let mut max_contraction: f64 = 0.0;
    let (mut m, mut dtv, mut fresh, mut formed_at) = match j0 {
        Some((m, d)) => (m, d, false, f64::INFINITY),
        None => {
            let (m, d) = sh.jacobian(&x, t, &end)?;
            jacobians += 1;
            (m, d, true, norm)
        }
    };
    let mut jm = sh.newton_matrix(&m, &dtv);
    let mut lu = jm.clone().lu();
    while norm > po.tolerance {
        if iterations >= po.max_iterations {
            return Err(PeriodicFailure::NotConverged {
                iterations,
                residual: norm,
            });
        }
        let Some(d) = lu.solve(&(-&r)) else {
            return Err(PeriodicFailure::NotConverged {
                iterations,
                residual: norm,
            });
        };
        let contraction;
        match sh.line_search(&x, t, &d, norm, &mut iterations)? {
            Some(Trial {
                x: xt,
                t: tt,
                end: et,
                r: rt,
                lambda,
                states,
            }) => {
                if sh.keep {
                    kept = states;
                }
                contraction = rt.amax() / norm;
                max_contraction = max_contraction.max(contraction);
                // Broyden's update of the chord matrix along the step taken (the secant
                // condition J Δu = Δr), so chord iterations speed up as they go
                let du = &d * lambda;
                let dr = &rt - &r;
                let uu = du.dot(&du);
                if uu > 0.0 {
                    jm += (&dr - &jm * &du) * du.transpose() / uu;
                    lu = jm.clone().lu();
                }
                (x, t, end, r) = (xt, tt, et, rt);
                norm = r.amax();
            }
            None if !fresh && allow_jacobian => {
                contraction = 1.0;
                max_contraction = 1.0;
            }
            None => {
                return Err(PeriodicFailure::NotConverged {
                    iterations,
                    residual: norm,
                });
            }
        }
        fresh = false;
        if contraction > 0.25 && norm > po.tolerance && allow_jacobian {
            let (mm, d) = sh.jacobian(&x, t, &end)?;
            (m, dtv, fresh, formed_at) = (mm, d, true, norm);
            jacobians += 1;
            jm = sh.newton_matrix(&m, &dtv);
            lu = jm.clone().lu();
        }
    }
    Ok(Shot {
        x0: x,
        period: t,
        m,
        dt: dtv,
        iterations,
        jacobians,
        residual: norm,
        m_at_orbit: formed_at < 1e-2,
        max_contraction,
        states: kept,
    })
}

/// Steps of one mesh cycle on the periodic grid, and the output decimation D: m = the
/// nearest whole number to T₀/Δt (T₀ = 2π/(z_p ω_ref)), moved by one where n·m would be a
/// whole number of output samples.
fn grid(p: &DynamicsProblem, o: &DynamicsOptions, cycles: u64) -> (usize, usize) {
    let t0 = std::f64::consts::TAU / (p.teeth[0] * p.speed);
    let (every, _) = output_every(o);
    let mut m = ((t0 / o.time_step).round() as usize).max(8);
    if (cycles as usize * m).is_multiple_of(every) {
        m += 1;
    }
    (m, every)
}

/// The periodic steady state of `p` at the settings `o` (step, output rate, kept duration,
/// step splitting), or why there is none (module docs). `o`'s cost guards apply as to the
/// transient run.
pub fn solve_periodic(
    p: &DynamicsProblem,
    o: &DynamicsOptions,
    po: &PeriodicOptions,
) -> Result<PeriodicOrbit, PeriodicFailure> {
    solve_periodic_from(p, o, po, None)
}

/// [`solve_periodic`] from the initial guess `guess` (a state with θ_p = 0, e.g. the orbit of
/// a neighbouring speed: natural-parameter continuation) instead of the static equilibrium.
pub fn solve_periodic_from(
    p: &DynamicsProblem,
    o: &DynamicsOptions,
    po: &PeriodicOptions,
    guess: Option<State>,
) -> Result<PeriodicOrbit, PeriodicFailure> {
    solve_periodic_warm(p, o, po, guess, None)
}

/// [`solve_periodic_from`] with the solve of a neighbouring state as its start when `warm` is
/// given (a wear checkpoint's neighbour: continuation over wear): Newton starts at that orbit
/// with its monodromy as chord matrix, re-formed only where the chord steps contract less than
/// fourfold. The stability figure is then that monodromy's when the chord steps contracted at
/// least twentyfold each (the two monodromies differ by less than a twentieth) and its largest
/// multiplier is below 0.95; otherwise the monodromy is re-formed at the orbit and checked
/// there.
pub fn solve_periodic_warm(
    p: &DynamicsProblem,
    o: &DynamicsOptions,
    po: &PeriodicOptions,
    guess: Option<State>,
    warm: Option<&WarmStart>,
) -> Result<PeriodicOrbit, PeriodicFailure> {
    check_options(o, 1.0).map_err(|_| PeriodicFailure::NotApplicable("bad run settings"))?;
    if p.speed.is_nan() || p.speed <= 0.0 || p.packed().nodes.len() < 2 {
        return Err(PeriodicFailure::NotApplicable(
            "no positive speed or no mesh table",
        ));
    }
    let cycles = period_mesh_cycles(p);
    let (m1, every) = grid(p, o, cycles);
    let mesh_steps = cycles as f64 * m1 as f64;
    // a hunting period a few times over, plus the mean orbit, within the budget; the stored
    // states within 2·10⁵ (25 MB)
    if (cycles > 1 && 3.0 * mesh_steps + 20.0 * m1 as f64 > po.max_steps) || mesh_steps > 2e5 {
        return Err(PeriodicFailure::TooCostly {
            mesh_cycles: cycles,
        });
    }
    // the mesh-periodic orbit of the pair with all teeth alike
    let mean = if cycles > 1 {
        let mut q = p.clone();
        q.tables.faults.clear();
        q
    } else {
        p.clone()
    };
    let mut sh = Shooting::new(&mean, o, 1, m1, po.max_steps);
    let shot = mean_orbit(&mut sh, po, guess, warm)?;
    if cycles == 1 {
        mesh_cycle_orbit(&mut sh, shot, every)
    } else {
        hunting_orbit(p, o, po, &sh, shot, cycles, every)
    }
}

/// Stage 1: the mesh-cycle orbit of `sh`'s problem by Newton, from the neighbour's orbit and
/// monodromy `warm`, else from `guess` (θ_p set to 0) or the static equilibrium with a
/// Jacobian formed at the start.
fn mean_orbit(
    sh: &mut Shooting,
    po: &PeriodicOptions,
    guess: Option<State>,
    warm: Option<&WarmStart>,
) -> Result<Shot, PeriodicFailure> {
    match warm {
        Some(w) if w.m.nrows() == 2 * DOF => newton(
            sh,
            w.x0,
            w.period,
            Some((w.m.clone(), w.dt.clone())),
            po,
            true,
        ),
        _ => {
            let x_start = match guess {
                Some(mut g) if g.iter().all(|x| x.is_finite()) => {
                    g[PINION] = 0.0;
                    g
                }
                _ => sh.p.equilibrium_at_phase_zero(),
            };
            let t1 = std::f64::consts::TAU / (sh.p.teeth[0] * sh.p.speed);
            newton(sh, x_start, t1, None, po, true)
        }
    }
}

/// The solve's figures of `shot` after `spent` steps, stability figure `floquet`, period of
/// `cycles` mesh cycles.
fn stats_of(shot: &Shot, spent: usize, floquet: f64, cycles: u64) -> PeriodicStats {
    PeriodicStats {
        iterations: shot.iterations,
        jacobians: shot.jacobians,
        steps: spent,
        residual: shot.residual,
        floquet_max: floquet,
        mesh_cycles: cycles,
        period_s: shot.period,
    }
}

/// Stage 2 when all teeth are alike: the orbit's states over one mesh cycle and its Floquet
/// check — the monodromy in use kept when it was formed near the orbit, or when it is the
/// neighbour's and the chord steps showed the two close (every step contracting twentyfold)
/// with its largest multiplier below 0.95; re-formed at the orbit otherwise, and always when
/// the orbit loses contact.
fn mesh_cycle_orbit(
    sh: &mut Shooting,
    mut shot: Shot,
    every: usize,
) -> Result<PeriodicOrbit, PeriodicFailure> {
    let near = shot.m_at_orbit || (shot.jacobians == 0 && shot.max_contraction <= 0.05);
    let mut states = Vec::new();
    let end = sh.trajectory(&shot.x0, shot.period, Some(&mut states))?;
    let loses = loses_contact(sh, &states);
    let mut at_orbit = false;
    if !near || loses {
        shot.m = sh.jacobian(&shot.x0, shot.period, &end)?.0;
        shot.jacobians += 1;
        at_orbit = true;
    }
    let mut f = sh.floquet_max(&shot.m);
    if f >= 0.95 && !at_orbit && !shot.m_at_orbit {
        shot.m = sh.jacobian(&shot.x0, shot.period, &end)?.0;
        shot.jacobians += 1;
        f = sh.floquet_max(&shot.m);
    }
    if f >= 1.0 {
        return Err(PeriodicFailure::Unstable { multiplier: f });
    }
    Ok(PeriodicOrbit {
        time_step: shot.period / sh.m as f64,
        stats: stats_of(&shot, sh.spent, f, 1),
        states,
        shift: sh.shift,
        every,
        warm: WarmStart {
            x0: shot.x0,
            period: shot.period,
            m: shot.m,
            dt: shot.dt,
        },
    })
}

/// Stage 2 when teeth differ: chord iterations over the `cycles`-cycle period of `p` from the
/// mean-tooth orbit `mean` of `sh` (closer than the neighbouring checkpoint's hunting orbit:
/// the wear between two checkpoints moves the orbit more than the faulty teeth do), with the
/// mean orbit's monodromy to the n-th power as chord matrix; the stability figure |μ₁|ⁿ.
#[allow(clippy::too_many_arguments)]
fn hunting_orbit(
    p: &DynamicsProblem,
    o: &DynamicsOptions,
    po: &PeriodicOptions,
    sh: &Shooting,
    mean: Shot,
    cycles: u64,
    every: usize,
) -> Result<PeriodicOrbit, PeriodicFailure> {
    let f = sh.floquet_max(&mean.m).powi(cycles as i32);
    let n = cycles as usize;
    let mn = mean.m.pow(n as u32);
    let mut hs = Shooting::new(p, o, cycles, sh.m * n, po.max_steps - sh.spent as f64);
    hs.keep = true;
    let hunt = newton(
        &mut hs,
        mean.x0,
        mean.period * n as f64,
        Some((mn, mean.dt.clone())),
        po,
        false,
    )?;
    if f >= 1.0 {
        return Err(PeriodicFailure::Unstable { multiplier: f });
    }
    let mut stats = stats_of(&hunt, sh.spent + hs.spent, f, cycles);
    stats.iterations += mean.iterations;
    stats.jacobians += mean.jacobians;
    Ok(PeriodicOrbit {
        time_step: hunt.period / (sh.m * n) as f64,
        stats,
        states: hunt.states,
        shift: hs.shift,
        every,
        warm: WarmStart {
            x0: mean.x0,
            period: mean.period,
            m: mean.m,
            dt: mean.dt,
        },
    })
}

/// True when a pair that carries load in the quasi-static state carries none at some grid
/// state of `states` (the orbit loses contact: φ_T is only piecewise smooth there).
fn loses_contact(sh: &Shooting, states: &[State]) -> bool {
    let (p, pk) = (sh.p, &sh.pk);
    let mut ds = [0.0; 2 * DOF];
    let mut mv = MeshValues::default();
    states
        .iter()
        .any(|s| lost_contact(p, pk, s, &mut ds, &mut mv))
}

/// Whether state `s` has lost contact, as the transient run counts it (a pair loaded in the
/// quasi-static state at this position carries no force); fills `mv` with the full mesh
/// values.
fn lost_contact(
    p: &DynamicsProblem,
    pk: &PackedTables,
    s: &State,
    ds: &mut State,
    mv: &mut MeshValues,
) -> bool {
    let own = Branch::at(pk, s[PINION]);
    p.rhs_on(pk, s, ds, mv, true, &own);
    if p.tables.constant_mesh_stiffness.is_some() {
        return mv.pair_force[0] <= 0.0;
    }
    let last = pk.static_loaded.len().saturating_sub(1);
    (0..own.pairs).any(|k| {
        let theta = s[PINION] - own.origin + k as f64 * pk.period;
        let x = ((theta - pk.start) * pk.inv_dtheta).round().max(0.0) as usize;
        pk.static_loaded[x.min(last)] && mv.pair_force[k] <= 0.0
    })
}

impl DynamicsProblem {
    /// The static-equilibrium state with θ_p = 0 exactly (the shooting's phase condition).
    fn equilibrium_at_phase_zero(&self) -> State {
        let mut s = self.equilibrium();
        s[PINION] = 0.0;
        s
    }
}

impl PeriodicOrbit {
    /// What the solve of a neighbouring state starts from ([`solve_periodic_warm`]).
    pub fn warm_start(&self) -> &WarmStart {
        &self.warm
    }

    /// The orbit's state at t = 0, θ_p = 0 [SI, see [`State`]].
    pub fn start(&self) -> State {
        self.states[0]
    }

    /// The acceleration of degree of freedom `dof` over one period as the output records
    /// it, but without aliasing, as its DFT over the M grid points: the periodic step
    /// velocities' DFT V_h (rustfft), times the response R(ω_h) = Σ_j taps_j e^{iω_h (j −
    /// H)Δt′}/Δt′ of the transient run's output FIR (anti-alias filter folded with the
    /// fourth-order central difference; `half` = H), zero from the output Nyquist frequency
    /// 1/(2DΔt′) on (D = `every`). The transient's decimated FIR output also folds what its
    /// filter leaves above that frequency back onto the band; a periodic response allows the
    /// alias-free record.
    fn acceleration_spectrum(
        &self,
        dof: usize,
        taps: &[f64],
        half: usize,
        every: usize,
    ) -> Vec<rustfft::num_complex::Complex<f64>> {
        use rustfft::num_complex::Complex;
        let mm = self.steps_per_period();
        let dt = self.time_step;
        let mut buf: Vec<Complex<f64>> = self.states[..mm]
            .iter()
            .map(|s| Complex::new(s[vel(dof)], 0.0))
            .collect();
        rustfft::FftPlanner::new()
            .plan_fft_forward(mm)
            .process(&mut buf);
        let nyquist = 0.5 / (every as f64 * dt);
        for (h, b) in buf.iter_mut().enumerate() {
            let hs = if h <= mm / 2 {
                h as f64
            } else {
                h as f64 - mm as f64
            };
            let f = hs / (mm as f64 * dt);
            if f.abs() >= nyquist {
                *b = Complex::new(0.0, 0.0);
                continue;
            }
            let w = std::f64::consts::TAU * f * dt;
            let resp: Complex<f64> = taps
                .iter()
                .enumerate()
                .map(|(j, &a)| Complex::from_polar(a, w * (j as f64 - half as f64)))
                .sum();
            *b *= resp / dt;
        }
        buf
    }

    /// The acceleration of degree of freedom `dof` [m/s²] at the M grid points of one period
    /// ([`PeriodicOrbit::acceleration_spectrum`] transformed back).
    fn periodic_acceleration(
        &self,
        dof: usize,
        taps: &[f64],
        half: usize,
        every: usize,
    ) -> Vec<f64> {
        let mm = self.steps_per_period();
        let mut buf = self.acceleration_spectrum(dof, taps, half, every);
        rustfft::FftPlanner::new()
            .plan_fft_inverse(mm)
            .process(&mut buf);
        buf.iter().map(|z| z.re / mm as f64).collect()
    }

    /// Amplitudes of mesh harmonics 1..=`count` of the acceleration of degree of freedom
    /// `dof` [m/s²]: 2|A_{hn}|/M of its spectrum over the period of n mesh cycles
    /// ([`PeriodicOrbit::acceleration_spectrum`]), the exact Fourier coefficients of the
    /// periodic record. Order tracking a finite record instead leaks the large high harmonics
    /// into 1×–3× through its ends (a few per cent on the default pair at 20 kHz, varying with
    /// where the record starts: docs/model.md §7.3).
    pub fn mesh_harmonics(&self, dof: usize, count: usize) -> Vec<f64> {
        let (taps, half) = output_taps(self.every);
        let a = self.acceleration_spectrum(dof, &taps, half, self.every);
        let mm = self.steps_per_period();
        let n = self.stats.mesh_cycles as usize;
        (1..=count)
            .map(|h| a.get(h * n).map_or(0.0, |z| 2.0 * z.norm() / mm as f64))
            .collect()
    }

    /// Grid steps of one period M [-].
    pub fn steps_per_period(&self) -> usize {
        self.states.len() - 1
    }

    /// The state at grid step `c` of the unrolled orbit (wrapped into the stored period, the
    /// shift added once per period).
    fn state_at(&self, c: usize) -> State {
        let mm = self.steps_per_period();
        let (wraps, k) = (c / mm, c % mm);
        let mut s = self.states[k];
        for (x, d) in s.iter_mut().zip(&self.shift) {
            *x += wraps as f64 * d;
        }
        s
    }

    /// The record over `o.duration` from the orbit, sampled and filtered as the transient run
    /// records its kept part (module docs); `r.steps` holds the steps the solve spent.
    pub fn record(&self, p: &DynamicsProblem, o: &DynamicsOptions) -> DynamicsResult {
        let pk = p.packed();
        let dt = self.time_step;
        let every = self.every;
        let mm = self.steps_per_period();
        let n_keep = ((o.duration / dt).round() as usize).max(1);
        let (_, warnings) = output_every(o);
        let mut r = DynamicsResult {
            sample_rate_hz: 1.0 / (every as f64 * dt),
            warnings,
            steps: self.stats.steps,
            ..DynamicsResult::default()
        };
        let (taps, half) = output_taps(every);
        // the step velocities of one period, per output channel
        let accel: Vec<Vec<f64>> = [PINION_X, PINION_Y, GEAR_X, GEAR_Y]
            .iter()
            .map(|&c| self.periodic_acceleration(c, &taps, half, every))
            .collect();
        let (mut ds, mut mv) = ([0.0; 2 * DOF], MeshValues::default());
        let mut power = PowerBalance::default();
        let (mut lost, mut n) = (0usize, 0usize);
        let tl = p.load_torque();
        let mut c = 0;
        while c <= n_keep {
            let s = self.state_at(c);
            if lost_contact(p, &pk, &s, &mut ds, &mut mv) {
                lost += 1;
            }
            r.time_s.push(c as f64 * dt);
            r.pinion_angle_rad.push(s[PINION]);
            r.dte_m.push(mv.delta);
            r.mesh_force_n.push(mv.mesh_force);
            r.pair_force_n.push(mv.pair_force);
            r.friction_force_n.push(mv.friction_force);
            r.mu.push(mv.mu_eff);
            r.k_mesh_n_per_m.push(mv.k_mesh);
            r.speed_pinion.push(s[vel(PINION)]);
            r.speed_gear.push(s[vel(GEAR)]);
            power.input_w += mv.motor_torque * s[vel(MOTOR)];
            power.output_w += tl * s[vel(LOAD)];
            power.damping_w += mv.damping_power;
            power.friction_w -= mv.friction_power;
            power.mesh_w += mv.mesh_power;
            n += 1;
            let f = [0, 1, 2, 3].map(|q| accel[q][c % mm]);
            r.accel_pinion_x.push(f[0]);
            r.accel_pinion_y.push(f[1]);
            r.accel_gear_x.push(f[2]);
            r.accel_gear_y.push(f[3]);
            c += every;
        }
        // the largest total mesh force at any grid step of the kept record
        let mut k1 = [0.0; 2 * DOF];
        for s in &self.states[..mm.min(n_keep + 1)] {
            p.rhs_on(&pk, s, &mut k1, &mut mv, false, &Branch::at(&pk, s[PINION]));
            r.mesh_force_max_n = r.mesh_force_max_n.max(mv.mesh_force);
        }
        if n > 0 {
            let nf = n as f64;
            power.input_w /= nf;
            power.output_w /= nf;
            power.damping_w /= nf;
            power.friction_w /= nf;
            power.mesh_w /= nf;
        }
        r.power = power;
        r.contact_loss_fraction = lost as f64 / r.time_s.len().max(1) as f64;
        r
    }
}
