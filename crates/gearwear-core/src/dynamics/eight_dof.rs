//! Eight-degree-of-freedom spur-gear dynamics (docs/model.md §7): motor, pinion, gear and load
//! rotations θ_m, θ_p, θ_g, θ_L, and pinion and gear translations x_p, y_p, x_g, y_g (y along
//! the line of action, x along the sliding-friction direction).
//!
//! * Mesh deflection along the line of action: δ = r_bp θ_p − r_bg θ_g + y_p − y_g.
//! * Per pair j in contact (δ > e_j): F_j = max(k_j (δ − e_j) + c_j δ̇, 0), with the worn pair
//!   stiffness k_j and the wear deviation e_j of the checkpoint, and c_j = c_m k_j / k̄_m so the
//!   pairs together give the mesh damping c_m = 2 ζ_m √(k̄_m m_e),
//!   m_e = J_p J_g / (J_p r_bg² + J_g r_bp²). Contact loss is allowed.
//! * Friction per pair F_f,j = μ_j F_j λ_j, λ_j = sign(U_p − U_g); moment −F_f,j R1,j on the
//!   pinion and +F_f,j R2,j on the gear (this sign makes friction dissipate,
//!   P = −μ F |U_p − U_g|), force −F_f,j on the pinion body and +F_f,j on the gear body in x.
//! * J_m θ̈_m = T_m − k_c1(θ_m − θ_p) − c_c1(θ̇_m − θ̇_p)
//!   J_p θ̈_p = k_c1(θ_m − θ_p) + c_c1(θ̇_m − θ̇_p) − r_bp ΣF_j − Σ F_f,j R1,j
//!   J_g θ̈_g = r_bg ΣF_j + Σ F_f,j R2,j − k_c2(θ_g − θ_L) − c_c2(θ̇_g − θ̇_L)
//!   J_L θ̈_L = k_c2(θ_g − θ_L) + c_c2(θ̇_g − θ̇_L) − T_L
//!   m_p ÿ_p + c_p ẏ_p + k_p y_p = −ΣF_j,  m_g ÿ_g + c_g ẏ_g + k_g y_g = +ΣF_j
//!   m_p ẍ_p + c_p ẋ_p + k_p x_p = −ΣF_f,j,  m_g ẍ_g + c_g ẋ_g + k_g x_g = +ΣF_f,j
//! * Drive: speed regulator T_m = T_L z_p/z_g + K_ω(ω_ref − θ̇_m) (default), or a prescribed
//!   motor speed (θ̈_m = 0).
//!
//! The mesh position is the pinion angle itself: θ_p mod T (T = 2π/z1) from the start of contact
//! of a pair, so speed fluctuations move the stiffness excitation as they should.
//!
//! **Integrator**: classical fixed-step Runge–Kutta 4 with the per-pair tables (stiffness,
//! deviation, friction coefficient, moment arms) interpolated linearly in the engagement angle.
//! Fixed steps keep the cost per simulated second predictable (no step rejections at the
//! stiffness jumps and contact-loss kinks, where an adaptive method would shrink its step), the
//! output comes out at exact multiples of the step, and the design order (4) is verified on a
//! smooth case by the test suite. The mesh stiffness jumps where a pair enters or leaves
//! contact; a step that contains such a jump is split there (the crossing time predicted from
//! the pinion speed and acceleration, `numerics.split_steps_at_contact`) and each sub-step is
//! integrated on the contact branch of its midpoint, so no RK4 stage straddles a jump (the
//! error falls 16× per halved step in the convergence test) — without the split the
//! time-step error through the jumps is first order. The step must resolve the highest natural frequency
//! (a warning is given below 20 steps per period); a diverging state is reported as an error.
//!
//! **Outputs**: every D-th step is an output sample (D = step rate / output rate). The
//! accelerations pass through the anti-alias FIR of [`crate::dynamics::decimation`] first (flat to
//! 0.35 f_o, 80 dB down from 0.65 f_o), so the stiffness-jump content far above the output
//! band does not fold onto the mesh harmonics; the other outputs (angles, speeds, δ, forces, μ,
//! k_m) are point samples.
//!
//! **Friction table**: μ_j is evaluated from the Xu 2007 regression at the quasi-static Hertz
//! pressure of the pair at each engagement point (not at the instantaneous dynamic load), which
//! keeps transcendental functions out of the time loop; with the dynamic load within a few
//! percent of the static one, μ (≈ linear in P_h) changes by the same few percent.

use crate::contact::ContactAnalysis;
use crate::contact::friction::{FrictionInput, xu2007};
use crate::dynamics::decimation::antialias_taps;
use crate::error::Warning;
use crate::geometry::GearPair;
use crate::scenario::{DriveModel, FrictionModel, Scenario};
use crate::stiffness::MeshStiffness;
use dof::{GEAR, GEAR_X, GEAR_Y, LOAD, MOTOR, PINION, PINION_X, PINION_Y, vel};

/// Most pairs in contact at once that the model tracks (ε < 4).
pub const MAX_PAIRS: usize = 4;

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

/// Friction used in the dynamic model.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum FrictionMode {
    /// Xu 2007 regression, tabulated over the engagement.
    Xu2007,
    /// A constant coefficient.
    Constant(f64),
    /// No friction.
    Off,
}

/// Per-pair tables over the engagement θ ∈ [0, ε T) on the grid j·T/N.
#[derive(Debug, Clone, PartialEq)]
pub struct MeshTables {
    /// Grid spacing T/N [rad].
    pub dtheta: f64,
    /// Mesh period T [rad].
    pub period: f64,
    /// Engagement length ε T [rad].
    pub engagement: f64,
    /// Pair stiffness k_j [N/m].
    pub stiffness: Vec<f64>,
    /// Profile deviation e_j [m].
    pub deviation: Vec<f64>,
    /// Friction coefficient μ_j [-].
    pub mu: Vec<f64>,
    /// Sliding direction λ_j = sign(U_p − U_g) [-].
    pub lambda: Vec<f64>,
    /// Friction moment arm on the pinion R1 = r_b1 t1 [m].
    pub arm_pinion: Vec<f64>,
    /// Friction moment arm on the gear R2 = r_b2 t2 [m].
    pub arm_gear: Vec<f64>,
    /// Mean mesh stiffness k̄_m [N/m].
    pub mean_stiffness: f64,
    /// Comparison mode: a constant mesh stiffness [N/m], no deviations, no friction.
    pub constant_mesh_stiffness: Option<f64>,
}

impl MeshTables {
    /// Tables from a (worn) state: pair stiffness from `mesh`, deviations, pressure and
    /// kinematics from the quasi-static `contact` analysis at the same grid.
    pub fn new(
        s: &Scenario,
        mesh: &MeshStiffness,
        contact: &ContactAnalysis,
        friction: FrictionMode,
    ) -> Self {
        let eng = &contact.engagement;
        let mu = eng
            .iter()
            .map(|c| match friction {
                FrictionMode::Off => 0.0,
                FrictionMode::Constant(m) => m,
                FrictionMode::Xu2007 => xu2007(
                    &FrictionInput {
                        slide_to_roll: c.slide_to_roll,
                        hertz_pressure_pa: c.p_max_pa,
                        entraining_speed: c.entraining_speed,
                        viscosity_pa_s: s.lubricant.viscosity,
                        radius_m: c.radius_pinion_m * c.radius_gear_m
                            / (c.radius_pinion_m + c.radius_gear_m),
                        roughness_m: s.lubricant.roughness_rms,
                    },
                    (s.lubricant.slide_to_roll_clamp > 0.0)
                        .then_some(s.lubricant.slide_to_roll_clamp),
                ),
            })
            .collect();
        Self {
            dtheta: mesh.period_rad / mesh.k_n_per_m.len() as f64,
            period: mesh.period_rad,
            engagement: mesh.contact_ratio * mesh.period_rad,
            stiffness: mesh.engagement.k_n_per_m.clone(),
            deviation: eng.iter().map(|c| c.deviation_m).collect(),
            mu,
            lambda: eng
                .iter()
                .map(|c| (c.rolling_speed_pinion - c.rolling_speed_gear).signum())
                .collect(),
            arm_pinion: eng.iter().map(|c| c.radius_pinion_m).collect(),
            arm_gear: eng.iter().map(|c| c.radius_gear_m).collect(),
            mean_stiffness: mesh.summary.mean,
            constant_mesh_stiffness: None,
        }
    }

    /// A warning when the Xu 2007 regression is used at large slide-to-roll ratios (its fitted
    /// range is not published; |SR| > 1 is treated as extrapolation), saying whether |SR| was
    /// clamped.
    pub fn friction_warning(s: &Scenario, contact: &ContactAnalysis) -> Option<Warning> {
        if s.lubricant.friction_model != FrictionModel::Xu2007 {
            return None;
        }
        let max_sr = contact
            .engagement
            .iter()
            .map(|c| c.slide_to_roll.abs())
            .fold(0.0, f64::max);
        if max_sr <= 1.0 {
            return None;
        }
        let clamp = s.lubricant.slide_to_roll_clamp;
        Some(Warning {
            kind: "xu_range",
            message: if clamp > 0.0 {
                format!(
                    "Xu 2007 friction: |SR| reaches {max_sr:.2}; clamped to {clamp} (lubricant.slide_to_roll_clamp)"
                )
            } else {
                format!(
                    "Xu 2007 friction extrapolated: |SR| reaches {max_sr:.2} near the ends of contact (fitted range not published; set lubricant.slide_to_roll_clamp to clamp)"
                )
            },
        })
    }

    /// Comparison mode: the mesh acts as one spring of constant stiffness `k_mesh` [N/m]
    /// (F = max(k δ + c_m δ̇, 0)), without deviations and without friction — the reference
    /// case with no parametric excitation.
    pub fn with_constant_mesh_stiffness(mut self, k_mesh: f64) -> Self {
        self.constant_mesh_stiffness = Some(k_mesh);
        self.mean_stiffness = k_mesh;
        self
    }
}

/// Run settings of one simulation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DynamicsOptions {
    /// Integration step Δt [s].
    pub time_step: f64,
    /// Output sampling rate [Hz] (rounded to a whole number of steps per sample).
    pub output_rate: f64,
    /// Simulated time kept in the output, after the transient [s].
    pub duration: f64,
    /// Simulated time discarded first [s].
    pub transient: f64,
    /// Split a step where a pair enters or leaves contact (see [`DynamicsRun::advance`]).
    pub split_at_events: bool,
}

impl DynamicsOptions {
    /// Integration steps of one run, (transient + duration) / Δt [-].
    pub fn integration_steps(&self) -> f64 {
        (self.transient + self.duration) / self.time_step
    }
}

/// The physical system of one simulation (SI units).
#[derive(Debug, Clone, PartialEq)]
pub struct DynamicsProblem {
    /// Mesh tables of the state.
    pub tables: MeshTables,
    /// Base radii r_bp, r_bg [m].
    pub base_radius: [f64; 2],
    /// Tooth numbers z_p, z_g [-].
    pub teeth: [f64; 2],
    /// Inertias J_m, J_p, J_g, J_L [kg·m²].
    pub inertia: [f64; 4],
    /// Masses m_p, m_g [kg].
    pub mass: [f64; 2],
    /// Coupling stiffness k_c1, k_c2 [N·m/rad].
    pub coupling_stiffness: [f64; 2],
    /// Coupling damping c_c1, c_c2 [N·m·s/rad].
    pub coupling_damping: [f64; 2],
    /// Bearing stiffness of pinion and gear [N/m].
    pub bearing_stiffness: [f64; 2],
    /// Bearing damping of pinion and gear [N·s/m].
    pub bearing_damping: [f64; 2],
    /// Mesh damping c_m [N·s/m].
    pub mesh_damping: f64,
    /// Pinion torque T_p [N·m] (load torque T_L = T_p z_g/z_p).
    pub pinion_torque: f64,
    /// Reference pinion speed ω_ref [rad/s].
    pub speed: f64,
    /// Drive model.
    pub drive: DriveModel,
    /// Speed-regulator gain K_ω [N·m·s/rad].
    pub regulator_gain: f64,
    /// Static transmission error at θ_p = 0 (equilibrium start) [m].
    pub static_deflection: f64,
}

impl DynamicsProblem {
    /// The system of scenario `s` around the state `tables`, starting from the static
    /// deflection `static_deflection` [m] (the quasi-static transmission error at θ = 0).
    pub fn new(s: &Scenario, pair: &GearPair, tables: MeshTables, static_deflection: f64) -> Self {
        let y = &s.system;
        let (rbp, rbg) = (pair.pinion.base_radius, pair.gear.base_radius);
        let me = y.inertia_pinion * y.inertia_gear
            / (y.inertia_pinion * rbg * rbg + y.inertia_gear * rbp * rbp);
        let cm = 2.0 * y.mesh_damping_ratio * (tables.mean_stiffness * me).sqrt();
        Self {
            base_radius: [rbp, rbg],
            teeth: [f64::from(pair.pinion.teeth), f64::from(pair.gear.teeth)],
            inertia: [
                y.inertia_motor,
                y.inertia_pinion,
                y.inertia_gear,
                y.inertia_load,
            ],
            mass: [y.mass_pinion, y.mass_gear],
            coupling_stiffness: [y.coupling_stiffness_input, y.coupling_stiffness_output],
            coupling_damping: [y.coupling_damping_input, y.coupling_damping_output],
            bearing_stiffness: [y.bearing_stiffness_pinion, y.bearing_stiffness_gear],
            bearing_damping: [y.bearing_damping_pinion, y.bearing_damping_gear],
            mesh_damping: cm,
            pinion_torque: s.operating.pinion_torque,
            speed: s.operating.speed_rpm * std::f64::consts::TAU / 60.0,
            drive: s.operating.drive,
            regulator_gain: s.operating.regulator_gain,
            static_deflection,
            tables,
        }
    }

    /// Friction mode a scenario asks for.
    pub fn friction_mode(s: &Scenario) -> FrictionMode {
        match s.lubricant.friction_model {
            FrictionModel::Xu2007 => FrictionMode::Xu2007,
            FrictionModel::Constant => FrictionMode::Constant(s.lubricant.constant_friction),
        }
    }

    /// Load torque T_L = T_p z_g / z_p [N·m].
    pub fn load_torque(&self) -> f64 {
        self.pinion_torque * self.teeth[1] / self.teeth[0]
    }

    /// Mesh frequency at the reference speed f_m = z_p ω/(2π) [Hz].
    pub fn mesh_frequency(&self) -> f64 {
        self.teeth[0] * self.speed / std::f64::consts::TAU
    }

    /// The static-equilibrium state at θ_p = 0, all shafts at the reference speed.
    pub fn equilibrium(&self) -> State {
        let [rbp, rbg] = self.base_radius;
        let f = self.pinion_torque / rbp;
        let yp = -f / self.bearing_stiffness[0];
        let yg = f / self.bearing_stiffness[1];
        let thp = 0.0;
        let thm = self.pinion_torque / self.coupling_stiffness[0];
        let thg = (rbp * thp + yp - yg - self.static_deflection) / rbg;
        let thl = thg - self.load_torque() / self.coupling_stiffness[1];
        let wg = self.speed * self.teeth[0] / self.teeth[1];
        let mut s = [0.0; 2 * DOF];
        s[MOTOR] = thm;
        s[PINION] = thp;
        s[GEAR] = thg;
        s[LOAD] = thl;
        s[PINION_Y] = yp;
        s[GEAR_Y] = yg;
        s[vel(MOTOR)] = self.speed;
        s[vel(PINION)] = self.speed;
        s[vel(GEAR)] = wg;
        s[vel(LOAD)] = wg;
        s
    }

    /// The per-pair tables packed for the time loop: one cache-friendly row per grid node.
    pub fn packed(&self) -> PackedTables {
        let t = &self.tables;
        let nodes = (0..t.stiffness.len())
            .map(|i| {
                let ml = t.mu[i] * t.lambda[i];
                [
                    t.stiffness[i],
                    t.deviation[i],
                    ml,
                    ml * t.arm_pinion[i],
                    ml * t.arm_gear[i],
                    t.mu[i],
                ]
            })
            .collect();
        PackedTables {
            nodes,
            inv_dtheta: 1.0 / t.dtheta,
            period: t.period,
            inv_period: 1.0 / t.period,
            engagement: t.engagement,
            inv_inertia: self.inertia.map(|j| 1.0 / j),
            inv_mass: self.mass.map(|m| 1.0 / m),
            load_torque: self.load_torque(),
            damping_per_stiffness: self.mesh_damping / t.mean_stiffness,
            events: if t.constant_mesh_stiffness.is_some() {
                Vec::new()
            } else {
                let exit = t.engagement - t.period * (t.engagement / t.period).floor();
                let mut e = vec![t.period];
                if exit > 1e-9 * t.period && exit < t.period * (1.0 - 1e-9) {
                    e.push(exit);
                }
                e
            },
        }
    }

    /// Right-hand side ds/dt of the 16 first-order equations; fills `m` with the mesh values
    /// (and, when `full`, the power terms used for the balance).
    #[inline(always)]
    pub fn rhs(
        &self,
        pk: &PackedTables,
        s: &State,
        ds: &mut State,
        m: &mut MeshValues,
        full: bool,
    ) {
        self.rhs_on(pk, s, ds, m, full, &Branch::at(pk, s[PINION]));
    }

    /// [`DynamicsProblem::rhs`] on a given contact branch: the pairs of `branch` are taken
    /// as in contact at engagement angles θ_p − φ₀ + jT even where a stage lies slightly
    /// outside their engagement (by the error of the predicted crossing; the tables are then
    /// extrapolated linearly), so every RK4 stage of a sub-step sees the same smooth
    /// right-hand side.
    #[inline(always)]
    fn rhs_on(
        &self,
        pk: &PackedTables,
        s: &State,
        ds: &mut State,
        m: &mut MeshValues,
        full: bool,
        branch: &Branch,
    ) {
        let [rbp, rbg] = self.base_radius;
        let q = &s[..DOF];
        let v = &s[DOF..];
        let delta = rbp * q[PINION] - rbg * q[GEAR] + q[PINION_Y] - q[GEAR_Y];
        let ddelta = rbp * v[PINION] - rbg * v[GEAR] + v[PINION_Y] - v[GEAR_Y];
        let last = pk.nodes.len() - 1;
        let cscale = pk.damping_per_stiffness;
        let (mut sum_f, mut sum_ff, mut mom_p, mut mom_g, mut km, mut mu_f) =
            (0.0, 0.0, 0.0, 0.0, 0.0, 0.0);
        let mut k_pair = 0;
        if let Some(k) = self.tables.constant_mesh_stiffness {
            if delta > 0.0 {
                sum_f = (k * delta + self.mesh_damping * ddelta).max(0.0);
            }
            km = k;
            m.pair_force[0] = sum_f;
            k_pair = 1;
        } else {
            let mut theta = q[PINION] - branch.origin;
            while k_pair < branch.pairs {
                // node below θ, clamped to the table (w < 0 or > 1 extrapolates the end
                // interval; `as usize` saturates negative values at 0)
                let x = theta * pk.inv_dtheta;
                let i = (x as usize).min(last.saturating_sub(1));
                let w = x - i as f64;
                let (a, b) = (&pk.nodes[i], &pk.nodes[i + 1]);
                let k = a[0] + w * (b[0] - a[0]);
                let e = a[1] + w * (b[1] - a[1]);
                let comp = delta - e;
                let f = if comp > 0.0 {
                    (k * (comp + cscale * ddelta)).max(0.0)
                } else {
                    0.0
                };
                if f > 0.0 {
                    sum_f += f;
                    sum_ff += f * (a[2] + w * (b[2] - a[2]));
                    mom_p -= f * (a[3] + w * (b[3] - a[3]));
                    mom_g += f * (a[4] + w * (b[4] - a[4]));
                }
                if full {
                    km += k;
                    mu_f += f * (a[5] + w * (b[5] - a[5]));
                    m.pair_force[k_pair] = f;
                }
                k_pair += 1;
                theta += pk.period;
            }
        }
        if full {
            for p in m.pair_force.iter_mut().skip(k_pair) {
                *p = 0.0;
            }
        }
        let [ijm, ijp, ijg, ijl] = pk.inv_inertia;
        let [kc1, kc2] = self.coupling_stiffness;
        let [cc1, cc2] = self.coupling_damping;
        let t_c1 = kc1 * (q[MOTOR] - q[PINION]) + cc1 * (v[MOTOR] - v[PINION]);
        let t_c2 = kc2 * (q[GEAR] - q[LOAD]) + cc2 * (v[GEAR] - v[LOAD]);
        let tl = pk.load_torque;
        let tm = match self.drive {
            DriveModel::SpeedRegulator => {
                self.pinion_torque + self.regulator_gain * (self.speed - v[MOTOR])
            }
            DriveModel::PrescribedMotorSpeed => 0.0,
        };
        ds[..8].copy_from_slice(v);
        ds[vel(MOTOR)] = match self.drive {
            DriveModel::SpeedRegulator => (tm - t_c1) * ijm,
            DriveModel::PrescribedMotorSpeed => 0.0,
        };
        ds[vel(PINION)] = (t_c1 - rbp * sum_f + mom_p) * ijp;
        ds[vel(GEAR)] = (rbg * sum_f + mom_g - t_c2) * ijg;
        ds[vel(LOAD)] = (t_c2 - tl) * ijl;
        let [imp, img] = pk.inv_mass;
        let [kp, kg] = self.bearing_stiffness;
        let [cp, cg] = self.bearing_damping;
        ds[vel(PINION_X)] = (-sum_ff - cp * v[PINION_X] - kp * q[PINION_X]) * imp;
        ds[vel(PINION_Y)] = (-sum_f - cp * v[PINION_Y] - kp * q[PINION_Y]) * imp;
        ds[vel(GEAR_X)] = (sum_ff - cg * v[GEAR_X] - kg * q[GEAR_X]) * img;
        ds[vel(GEAR_Y)] = (sum_f - cg * v[GEAR_Y] - kg * q[GEAR_Y]) * img;
        if !full {
            return;
        }
        m.delta = delta;
        m.mesh_force = sum_f;
        m.friction_force = sum_ff;
        m.mu_eff = if sum_f > 0.0 { mu_f / sum_f } else { 0.0 };
        m.k_mesh = km;
        m.motor_torque = match self.drive {
            DriveModel::SpeedRegulator => tm,
            // the torque the prescribed motor must deliver is what the coupling transmits
            DriveModel::PrescribedMotorSpeed => t_c1,
        };
        m.friction_power =
            mom_p * v[PINION] + mom_g * v[GEAR] - sum_ff * v[PINION_X] + sum_ff * v[GEAR_X];
        m.mesh_power = sum_f * ddelta;
        m.damping_power = cc1 * (v[MOTOR] - v[PINION]).powi(2)
            + cc2 * (v[GEAR] - v[LOAD]).powi(2)
            + cp * (v[PINION_X] * v[PINION_X] + v[PINION_Y] * v[PINION_Y])
            + cg * (v[GEAR_X] * v[GEAR_X] + v[GEAR_Y] * v[GEAR_Y]);
    }
}

/// Per-pair tables packed for the time loop (rows [k, e, μλ, μλR1, μλR2, μ] per grid node,
/// in N/m, m, -, m, m, -; node j at engagement angle j/inv_dtheta [rad]). Serialisable so
/// another integrator can be given exactly the same system (`gearwear integrate --problem`).
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct PackedTables {
    nodes: Vec<[f64; 6]>,
    inv_dtheta: f64,
    period: f64,
    inv_period: f64,
    engagement: f64,
    inv_inertia: [f64; 4],
    inv_mass: [f64; 2],
    load_torque: f64,
    damping_per_stiffness: f64,
    /// Mesh phases θ_p mod T [rad] in (0, T] where a pair enters (T) or leaves (ε T mod T)
    /// contact: the jumps of the mesh stiffness, where the integrator splits its step.
    events: Vec<f64>,
}

/// State [θ_m, θ_p, θ_g, θ_L, x_p, y_p, x_g, y_g, then their rates] (rad, m, rad/s, m/s),
/// addressed by the names of [`dof`].
pub type State = [f64; 2 * DOF];

/// Degrees of freedom of the model [-].
pub const DOF: usize = 8;

/// Named positions in the [`State`]: the coordinate of a degree of freedom at its index,
/// its rate at [`vel`]`(index)`.
pub mod dof {
    /// Motor rotation θ_m [rad].
    pub const MOTOR: usize = 0;
    /// Pinion rotation θ_p [rad].
    pub const PINION: usize = 1;
    /// Gear rotation θ_g [rad].
    pub const GEAR: usize = 2;
    /// Load rotation θ_L [rad].
    pub const LOAD: usize = 3;
    /// Pinion translation x_p (friction direction) [m].
    pub const PINION_X: usize = 4;
    /// Pinion translation y_p (line of action) [m].
    pub const PINION_Y: usize = 5;
    /// Gear translation x_g [m].
    pub const GEAR_X: usize = 6;
    /// Gear translation y_g [m].
    pub const GEAR_Y: usize = 7;

    /// Position of the rate of degree of freedom `i` in the state.
    pub const fn vel(i: usize) -> usize {
        i + super::DOF
    }
}

/// Mesh quantities evaluated with the right-hand side.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct MeshValues {
    /// Mesh deflection δ (dynamic transmission error along the line of action) [m].
    pub delta: f64,
    /// Total mesh force ΣF_j [N].
    pub mesh_force: f64,
    /// Per-pair mesh force F_j, pairs ordered by engagement angle [N].
    pub pair_force: [f64; MAX_PAIRS],
    /// Total friction force ΣF_f,j (signed) [N].
    pub friction_force: f64,
    /// Load-weighted friction coefficient Σ μ_j F_j / ΣF_j [-].
    pub mu_eff: f64,
    /// Mesh stiffness of the pairs in contact Σ k_j [N/m].
    pub k_mesh: f64,
    /// Motor torque T_m [N·m].
    pub motor_torque: f64,
    /// Power of the friction forces (≤ 0: dissipated) [W].
    pub friction_power: f64,
    /// Power into the mesh ΣF_j δ̇ [W].
    pub mesh_power: f64,
    /// Power dissipated in coupling and bearing dampers [W].
    pub damping_power: f64,
}

/// Sampled output of a simulation.
#[derive(Debug, Clone, PartialEq, Default, serde::Serialize)]
pub struct DynamicsResult {
    /// Sample times, from the end of the transient [s].
    pub time_s: Vec<f64>,
    /// Output sampling rate actually used [Hz].
    pub sample_rate_hz: f64,
    /// Pinion angle θ_p (unwrapped) [rad].
    pub pinion_angle_rad: Vec<f64>,
    /// ÿ_p [m/s²].
    pub accel_pinion_y: Vec<f64>,
    /// ÿ_g [m/s²].
    pub accel_gear_y: Vec<f64>,
    /// ẍ_p [m/s²].
    pub accel_pinion_x: Vec<f64>,
    /// ẍ_g [m/s²].
    pub accel_gear_x: Vec<f64>,
    /// Dynamic transmission error δ [m].
    pub dte_m: Vec<f64>,
    /// Total mesh force [N].
    pub mesh_force_n: Vec<f64>,
    /// Per-pair mesh forces [N].
    pub pair_force_n: Vec<[f64; MAX_PAIRS]>,
    /// Total friction force [N].
    pub friction_force_n: Vec<f64>,
    /// Load-weighted friction coefficient μ(t) [-].
    pub mu: Vec<f64>,
    /// Mesh stiffness k_m(t) [N/m].
    pub k_mesh_n_per_m: Vec<f64>,
    /// Pinion speed [rad/s].
    pub speed_pinion: Vec<f64>,
    /// Gear speed [rad/s].
    pub speed_gear: Vec<f64>,
    /// Mean powers over the kept record.
    pub power: PowerBalance,
    /// Fraction of samples with fewer loaded pairs than pairs in geometric contact [-].
    pub contact_loss_fraction: f64,
    /// Integration steps taken [-].
    pub steps: usize,
    /// Validity warnings.
    pub warnings: Vec<Warning>,
}

/// Mean powers over the kept record [W] (input = output + dissipated + stored-energy drift).
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize)]
pub struct PowerBalance {
    /// Motor power T_m θ̇_m [W].
    pub input_w: f64,
    /// Load power T_L θ̇_L [W].
    pub output_w: f64,
    /// Coupling and bearing damping [W].
    pub damping_w: f64,
    /// Friction dissipation (positive) [W].
    pub friction_w: f64,
    /// Net power into the mesh springs and dampers [W].
    pub mesh_w: f64,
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
    taps: Vec<f64>,
    half: usize,
    /// Four mirrored rings of 2L step accelerations.
    ring: Vec<Vec<f64>>,
    limit_speed: f64,
    tl: f64,
    power: PowerBalance,
    n_power: usize,
    lost: usize,
    done: bool,
    split_at_events: bool,
    r: DynamicsResult,
}

impl DynamicsRun {
    /// Checks the settings and prepares a run of `p` from state `s0`.
    pub fn new(p: DynamicsProblem, o: &DynamicsOptions, s0: State) -> Result<Self, DynamicsError> {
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
        let steps = o.integration_steps();
        if steps > MAX_INTEGRATION_STEPS {
            return Err(DynamicsError::TooCostly {
                steps,
                estimate_s: steps * SECONDS_PER_STEP,
                limit: MAX_INTEGRATION_STEPS,
            });
        }
        let mut warnings = Vec::new();
        let every = ((1.0 / (o.output_rate * dt)).round() as usize).max(1);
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
        let n_transient = (o.transient / dt).round() as usize;
        let n_keep = ((o.duration / dt).round() as usize).max(1);
        let n_out = n_keep / every + 1;
        let mut r = DynamicsResult {
            sample_rate_hz: 1.0 / (every as f64 * dt),
            warnings,
            ..DynamicsResult::default()
        };
        for v in [
            &mut r.time_s,
            &mut r.pinion_angle_rad,
            &mut r.accel_pinion_y,
            &mut r.accel_gear_y,
            &mut r.accel_pinion_x,
            &mut r.accel_gear_x,
            &mut r.dte_m,
            &mut r.mesh_force_n,
            &mut r.friction_force_n,
            &mut r.mu,
            &mut r.k_mesh_n_per_m,
            &mut r.speed_pinion,
            &mut r.speed_gear,
        ] {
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
        // anti-alias FIR on the accelerations (core::decimation), centred on each output step:
        // the ring holds the last 2H+1 step accelerations; the filtered value of output step c
        // is formed H steps later, so the run goes H steps past the last output.
        let taps = antialias_taps(every);
        let half = (taps.len() - 1) / 2;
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
            r,
        })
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
        let (dt, every, half, n_transient, total, total_ext) = (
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
        while step < end {
            let own = Branch::at(pk, s[PINION]);
            p.rhs_on(pk, &s, &mut k1, &mut mv, false, &own);
            let acc = [
                k1[vel(PINION_X)],
                k1[vel(PINION_Y)],
                k1[vel(GEAR_X)],
                k1[vel(GEAR_Y)],
            ];
            if step == 0 {
                // history before the start: the first value
                for (r, a) in ring.iter_mut().zip(acc) {
                    r.iter_mut().for_each(|v| *v = a);
                }
            }
            let slot = step % ring_len;
            for (r, a) in ring.iter_mut().zip(acc) {
                r[slot] = a;
                r[slot + ring_len] = a;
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
                let in_contact = if p.tables.constant_mesh_stiffness.is_some() {
                    1
                } else {
                    own.pairs
                };
                let loaded = mv.pair_force.iter().filter(|&&f| f > 0.0).count();
                if loaded < in_contact {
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
                        f[q] = dot(taps, &r[start..start + ring_len]);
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
            if split && s[vel(PINION)] > 0.0 {
                let mut rest = dt;
                let mut current = own;
                for sub in 0..4 {
                    let e = next_event(pk, &s, s[PINION] - current.origin, k1[vel(PINION)], rest);
                    let (h, crossing) = match e.at {
                        Some(t) if sub < 3 => (t, false),
                        Some(_) => (rest, true),
                        None => (rest, false),
                    };
                    let branch = if crossing {
                        None
                    } else if e.at.is_none() && !e.near {
                        // no jump up to the end of the sub-step: the branch of its start
                        Some(current)
                    } else {
                        Some(Branch::at(
                            pk,
                            s[PINION] + 0.5 * h * s[vel(PINION)] + 0.125 * h * h * k1[vel(PINION)],
                        ))
                    };
                    if let Some(b) = &branch
                        && !b.same_as(&current, pk)
                    {
                        p.rhs_on(pk, &s, &mut k1, &mut mv, false, b);
                    }
                    rk4(
                        p,
                        pk,
                        &mut s,
                        h,
                        &k1,
                        [&mut k2, &mut k3, &mut k4],
                        &mut mv,
                        branch.as_ref(),
                    );
                    let last = h >= rest;
                    rest -= h;
                    if last {
                        break;
                    }
                    current = Branch::at(pk, s[PINION]);
                    p.rhs_on(pk, &s, &mut k1, &mut mv, false, &current);
                }
            } else {
                rk4(
                    p,
                    pk,
                    &mut s,
                    dt,
                    &k1,
                    [&mut k2, &mut k3, &mut k4],
                    &mut mv,
                    None,
                );
            }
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

/// The tooth pairs an RK4 (sub-)step treats as in contact: the newest pair is at engagement
/// angle θ_p − `origin` [rad], and pairs j = 0..`pairs` at θ_p − `origin` + jT.
#[derive(Debug, Clone, Copy)]
struct Branch {
    origin: f64,
    pairs: usize,
}

impl Branch {
    /// The same pairs in contact (the origins of one branch computed at two angles differ by
    /// rounding, those of neighbouring branches by a mesh period T).
    #[inline(always)]
    fn same_as(&self, other: &Branch, pk: &PackedTables) -> bool {
        self.pairs == other.pairs && (self.origin - other.origin).abs() < 0.5 * pk.period
    }

    /// The branch at pinion angle `theta` [rad]: pairs with θ_p mod T + jT < εT (§3.6).
    #[inline(always)]
    fn at(pk: &PackedTables, theta: f64) -> Self {
        let phi = mesh_phase(pk, theta);
        let mut pairs = 0;
        let mut t = phi;
        while t < pk.engagement && pairs < MAX_PAIRS {
            pairs += 1;
            t += pk.period;
        }
        Self {
            origin: theta - phi,
            pairs,
        }
    }
}

/// Mesh phase θ_p mod T [rad] in [0, T]; truncation instead of floor() (a libm call on
/// baseline x86-64), fixed up for negative angles.
#[inline(always)]
fn mesh_phase(pk: &PackedTables, theta: f64) -> f64 {
    let mut phi = theta - pk.period * ((theta * pk.inv_period) as i64 as f64);
    if phi < 0.0 {
        phi += pk.period;
    }
    phi
}

/// The next stiffness jump ahead of a state, from [`next_event`].
#[derive(Debug, Clone, Copy)]
struct NextEvent {
    /// Time to it [s], if it comes within the horizon (and not within `near`).
    at: Option<f64>,
    /// A jump lies within 1e-6 of the horizon's reach ahead: the state is on the point of
    /// crossing it (a previous sub-step landed just short of it).
    near: bool,
}

/// The next stiffness jump (a pair entering or leaving contact) ahead of state `s` at mesh
/// phase `phi` = θ_p mod T [rad], if it comes within `horizon` [s], predicted from the pinion
/// speed ω and acceleration α [rad/s²]: the root of ω t + α t²/2 = φ_e − θ_p mod T,
/// t = 2d/(ω + √(ω² + 2αd)). Jumps closer than 1e-6 of the horizon's reach are not returned
/// but flagged as `near`. For ω ≤ 0 nothing is predicted.
#[inline(always)]
fn next_event(pk: &PackedTables, s: &State, phi: f64, accel: f64, horizon: f64) -> NextEvent {
    let w = s[vel(PINION)];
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
fn dot(a: &[f64], b: &[f64]) -> f64 {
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
