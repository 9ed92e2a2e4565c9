//! The per-pair mesh tables of one worn state over the engagement (stiffness, deviation,
//! friction coefficient and moment arms), and their packed form for the time loop.

use crate::contact::ContactAnalysis;
use crate::contact::friction::{FrictionInput, xu2007};
use crate::error::Warning;
use crate::scenario::{FrictionModel, Scenario};
use crate::stiffness::MeshStiffness;

/// Most pairs in contact at once that the model tracks (ε < 4).
pub const MAX_PAIRS: usize = 4;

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
    /// Engagement angle of the first node [rad]: 0, or before the start of contact A with
    /// extended tooth contact (docs/model.md §4.1), −n·T/N for n nodes before A.
    pub start: f64,
    /// Nodes before A (0 without extended contact) [-]: node `before + j` is node j of the
    /// theoretical path (the faults' rows are on that path).
    pub before: usize,
    /// Nodes after E (0 without extended contact) [-].
    pub after: usize,
    /// Pair stiffness k_j [N/m].
    pub stiffness: Vec<f64>,
    /// Profile deviation e_j [m].
    pub deviation: Vec<f64>,
    /// Friction coefficient μ_j at the quasi-static load of the pair [-] (for reports; the
    /// time loop evaluates `mu_intercept` + `mu_slope`·F at the instantaneous load).
    pub mu: Vec<f64>,
    /// μ linearised in the pair force at each node, μ(F) ≈ μ₀ + μ₁ F: the intercept μ₀ [-]
    /// (see [`MeshTables::mu_slope`]).
    pub mu_intercept: Vec<f64>,
    /// The slope μ₁ [1/N]: the secant of the Xu 2007 μ between half and one and a half times
    /// the pair's reference load, through μ at that load. The dynamics evaluate it at the
    /// instantaneous pair force held inside that interval ([`MeshTables::mu_at`]).
    pub mu_slope: Vec<f64>,
    /// The reference load F_s of each node [N]: the pair's quasi-static load, or half the
    /// total load for a pair that carries none statically.
    pub mu_reference_force: Vec<f64>,
    /// Sliding direction λ_j = sign(U_p − U_g) [-].
    pub lambda: Vec<f64>,
    /// Friction moment arm on the pinion R1 = r_b1 t1 [m].
    pub arm_pinion: Vec<f64>,
    /// Friction moment arm on the gear R2 = r_b2 t2 [m].
    pub arm_gear: Vec<f64>,
    /// The pair's load in the quasi-static state F_j [N]: a pair that carries load there but
    /// none dynamically has lost contact.
    pub static_force: Vec<f64>,
    /// Mean mesh stiffness k̄_m [N/m].
    pub mean_stiffness: f64,
    /// Comparison mode: a constant mesh stiffness [N/m], no deviations, no friction.
    pub constant_mesh_stiffness: Option<f64>,
    /// Single-tooth faults on the same grid, and the tooth counts [pinion, gear] they are
    /// counted against (docs/model.md §17); empty for identical teeth.
    pub faults: Vec<crate::stiffness::faults::ToothFault>,
    /// Teeth of pinion and gear [-] (for the faults' mesh cycles).
    pub teeth: [u32; 2],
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
        // the nodes before A, the path's, those after E (docs/model.md §4.1)
        let ext = contact.extended.as_ref();
        let eng: Vec<&crate::contact::PairContact> = ext
            .into_iter()
            .flat_map(|x| x.before.iter())
            .chain(contact.engagement.iter())
            .chain(ext.into_iter().flat_map(|x| x.after.iter()))
            .collect();
        let before = ext.map_or(0, |x| x.before.len());
        let stiffness: Vec<f64> = ext
            .into_iter()
            .flat_map(|x| x.before.iter().map(|c| c.stiffness_n_per_m))
            .chain(mesh.engagement.k_n_per_m.iter().copied())
            .chain(
                ext.into_iter()
                    .flat_map(|x| x.after.iter().map(|c| c.stiffness_n_per_m)),
            )
            .collect();
        let dtheta = mesh.period_rad / mesh.k_n_per_m.len() as f64;
        let width = s.gear.face_width;
        let e_star =
            crate::contact::effective_modulus(s.material.youngs_modulus, s.material.poisson_ratio);
        let mu_at = |c: &crate::contact::PairContact, p_max: f64| match friction {
            FrictionMode::Off => 0.0,
            FrictionMode::Constant(m) => m,
            FrictionMode::Xu2007 => xu2007(
                &FrictionInput {
                    slide_to_roll: c.slide_to_roll,
                    hertz_pressure_pa: p_max,
                    entraining_speed: c.entraining_speed,
                    viscosity_pa_s: s.lubricant.viscosity,
                    radius_m: c.radius_pinion_m * c.radius_gear_m
                        / (c.radius_pinion_m + c.radius_gear_m),
                    roughness_m: s.lubricant.roughness_rms,
                },
                (s.lubricant.slide_to_roll_clamp > 0.0).then_some(s.lubricant.slide_to_roll_clamp),
            ),
        };
        let mu: Vec<f64> = eng.iter().map(|c| mu_at(c, c.p_max_pa)).collect();
        // μ(F) ≈ μ₀ + μ₁F through μ at the reference load F_s, slope the secant over
        // [F_s/2, 3F_s/2]
        let (mut mu_intercept, mut mu_slope, mut mu_reference_force) =
            (Vec::new(), Vec::new(), Vec::new());
        for &c in &eng {
            let r_eq = c.radius_pinion_m * c.radius_gear_m / (c.radius_pinion_m + c.radius_gear_m);
            let f_ref = if c.force_n > 0.0 {
                c.force_n
            } else {
                0.5 * contact.normal_force
            };
            let mu_f = |f: f64| {
                mu_at(
                    c,
                    crate::contact::hertz_line_contact(f, r_eq, width, e_star).1,
                )
            };
            let slope = if f_ref > 0.0 {
                (mu_f(1.5 * f_ref) - mu_f(0.5 * f_ref)) / f_ref
            } else {
                0.0
            };
            mu_intercept.push(mu_f(f_ref) - slope * f_ref);
            mu_slope.push(slope);
            mu_reference_force.push(f_ref);
        }
        Self {
            dtheta,
            period: mesh.period_rad,
            engagement: mesh.contact_ratio * mesh.period_rad,
            start: -(before as f64) * dtheta,
            before,
            after: ext.map_or(0, |x| x.after.len()),
            stiffness,
            deviation: eng.iter().map(|c| c.deviation_m).collect(),
            mu,
            mu_intercept,
            mu_slope,
            mu_reference_force,
            lambda: eng
                .iter()
                .map(|c| (c.rolling_speed_pinion - c.rolling_speed_gear).signum())
                .collect(),
            arm_pinion: eng.iter().map(|c| c.radius_pinion_m).collect(),
            arm_gear: eng.iter().map(|c| c.radius_gear_m).collect(),
            static_force: eng.iter().map(|c| c.force_n).collect(),
            mean_stiffness: mesh.summary.mean,
            constant_mesh_stiffness: None,
            faults: Vec::new(),
            teeth: [0, 0],
        }
    }

    /// Nodes of the theoretical path of contact, ⌈εN⌉ [-] (the tables' nodes without those
    /// before A and after E).
    pub fn path_nodes(&self) -> usize {
        self.stiffness.len() - self.before - self.after
    }

    /// μ at node `j` for a pair force `f` [N]: μ₀ + μ₁ f with f held inside [F_s/2, 3F_s/2]
    /// (the secant's interval: no extrapolation, so μ stays between two values of the
    /// regression and never turns negative) [-]. The time loop evaluates the same expression.
    pub fn mu_at(&self, j: usize, f: f64) -> f64 {
        let fs = self.mu_reference_force.get(j).copied().unwrap_or(0.0);
        let fc = f.max(0.5 * fs).min(1.5 * fs);
        self.mu_intercept.get(j).copied().unwrap_or(self.mu[j])
            + self.mu_slope.get(j).copied().unwrap_or(0.0) * fc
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

    /// The tables with single-tooth faults of a pair with `teeth` = [pinion, gear].
    pub fn with_faults(
        mut self,
        faults: Vec<crate::stiffness::faults::ToothFault>,
        teeth: [u32; 2],
    ) -> Self {
        self.faults = faults;
        self.teeth = teeth;
        self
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

/// Per-pair tables packed for the time loop (rows [k, e, λ, λR1, λR2, μ₀, μ₁, F_s] per grid
/// node, in N/m, m, -, m, m, -, 1/N, N — one 64-byte row; node j at engagement angle
/// j/inv_dtheta [rad]; μ(F) = μ₀ + μ₁F with F held inside [F_s/2, 3F_s/2]). Serialisable so
/// another integrator can be given exactly the same system (`gearwear integrate --problem`).
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct PackedTables {
    pub(super) nodes: Vec<[f64; 8]>,
    pub(super) inv_dtheta: f64,
    pub(super) period: f64,
    pub(super) inv_period: f64,
    pub(super) engagement: f64,
    /// Engagement angle of node 0 [rad] (≤ 0; < 0 with extended contact).
    pub(super) start: f64,
    /// Engagement angle past the last node's reach: εT, or the end of the extension [rad].
    pub(super) end: f64,
    pub(super) inv_inertia: [f64; 4],
    pub(super) inv_mass: [f64; 2],
    pub(super) load_torque: f64,
    pub(super) damping_per_stiffness: f64,
    /// Per node: the pair carries load in the quasi-static state.
    pub(super) static_loaded: Vec<bool>,
    /// Mesh phases θ_p mod T [rad] in (0, T] where a pair enters (T) or leaves (ε T mod T)
    /// contact: the jumps of the mesh stiffness, where the integrator splits its step.
    pub(super) events: Vec<f64>,
    /// Single-tooth faults, if any (docs/model.md §17).
    pub(super) faults: Option<PackedFaults>,
    /// Nodes outside the theoretical path (extended contact): steps are also split where a
    /// pair first touches or parts.
    pub(super) extended: bool,
}

/// Single-tooth faults for the time loop: the pair of mesh cycle n has pinion tooth
/// n mod z₁ and gear tooth n mod z₂; a faulty tooth's row holds (stiffness factor, added
/// deviation [m]) per grid node.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct PackedFaults {
    pub(super) teeth: [i64; 2],
    /// Table nodes before the theoretical path's first (extended contact): node i takes the
    /// rows' node i − `before`, held at the rows' ends outside them.
    pub(super) before: usize,
    /// Per pinion tooth: its row, or `u32::MAX` for a healthy tooth.
    pub(super) pinion: Vec<u32>,
    /// Per gear tooth: its row, or `u32::MAX`.
    pub(super) gear: Vec<u32>,
    pub(super) rows: Vec<Vec<[f64; 2]>>,
}

impl PackedFaults {
    /// Packs `t`'s faults (None without any).
    pub(super) fn new(t: &MeshTables) -> Option<Self> {
        if t.faults.is_empty() || t.teeth[0] == 0 || t.teeth[1] == 0 {
            return None;
        }
        let mut out = Self {
            teeth: [i64::from(t.teeth[0]), i64::from(t.teeth[1])],
            before: t.before,
            pinion: vec![u32::MAX; t.teeth[0] as usize],
            gear: vec![u32::MAX; t.teeth[1] as usize],
            rows: Vec::new(),
        };
        for f in &t.faults {
            let slot = match f.member {
                crate::geometry::Member::Pinion => out.pinion.get_mut(f.tooth as usize),
                crate::geometry::Member::Gear => out.gear.get_mut(f.tooth as usize),
            };
            if let Some(slot) = slot {
                *slot = out.rows.len() as u32;
                out.rows.push(
                    f.stiffness_factor
                        .iter()
                        .zip(&f.deviation_m)
                        .map(|(&k, &e)| [k, e])
                        .collect(),
                );
            }
        }
        Some(out)
    }

    /// Applies the faults of the teeth in contact in mesh cycle `n` at grid node `i` with
    /// weight `w` toward node i + 1 to the pair's stiffness `k` and deviation `e`.
    #[inline(always)]
    pub(super) fn apply(&self, n: i64, i: usize, w: f64, k: &mut f64, e: &mut f64) {
        let tp = n.rem_euclid(self.teeth[0]) as usize;
        let tg = n.rem_euclid(self.teeth[1]) as usize;
        for r in [self.pinion[tp], self.gear[tg]] {
            if r != u32::MAX {
                let row = &self.rows[r as usize];
                let last = row.len() - 1;
                let i = i.saturating_sub(self.before);
                let (a, b) = (row[i.min(last)], row[(i + 1).min(last)]);
                *k *= a[0] + w * (b[0] - a[0]);
                *e += a[1] + w * (b[1] - a[1]);
            }
        }
    }
}
