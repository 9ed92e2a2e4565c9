//! What a dynamic run records: the output signals and the power balance.

use super::*;
use crate::error::Warning;

/// Sampled output of a simulation.
#[derive(Debug, Clone, PartialEq, Default, serde::Serialize, serde::Deserialize)]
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
    /// Largest total mesh force at any integration step of the kept record, not only at the
    /// output samples (the dynamic factor's peak) [N].
    pub mesh_force_max_n: f64,
    /// Per-pair mesh forces [N].
    pub pair_force_n: Vec<[f64; MAX_PAIRS]>,
    /// Total friction force [N].
    pub friction_force_n: Vec<f64>,
    /// Load-weighted friction coefficient μ(t) [-].
    pub mu: Vec<f64>,
    /// Mesh stiffness k_m(t): Σ k_j over the pairs carrying load at that instant [N/m].
    pub k_mesh_n_per_m: Vec<f64>,
    /// Pinion speed [rad/s].
    pub speed_pinion: Vec<f64>,
    /// Gear speed [rad/s].
    pub speed_gear: Vec<f64>,
    /// Mean powers over the kept record.
    pub power: PowerBalance,
    /// Fraction of samples where a pair that carries load in the quasi-static state at that
    /// position carries none (dynamic loss of contact; a pair that wear keeps apart also
    /// statically is not counted) [-].
    pub contact_loss_fraction: f64,
    /// Integration steps taken [-].
    pub steps: usize,
    /// Validity warnings.
    pub warnings: Vec<Warning>,
}

impl DynamicsResult {
    /// The record's sampled vectors of one value a sample (all but the per-pair forces), in a
    /// fixed order: for code that treats them alike (reserving, packing for the browser's
    /// worker).
    pub fn sample_vectors_mut(&mut self) -> [&mut Vec<f64>; 13] {
        [
            &mut self.time_s,
            &mut self.pinion_angle_rad,
            &mut self.accel_pinion_y,
            &mut self.accel_gear_y,
            &mut self.accel_pinion_x,
            &mut self.accel_gear_x,
            &mut self.dte_m,
            &mut self.mesh_force_n,
            &mut self.friction_force_n,
            &mut self.mu,
            &mut self.k_mesh_n_per_m,
            &mut self.speed_pinion,
            &mut self.speed_gear,
        ]
    }

    /// Mean pinion speed over the record, from its first and last samples: revolutions per
    /// second [Hz] (`None` for fewer than two samples or no time between them).
    pub fn mean_pinion_revolutions_per_s(&self) -> Option<f64> {
        let n = self.pinion_angle_rad.len().min(self.time_s.len());
        if n < 2 {
            return None;
        }
        let (a, t) = (&self.pinion_angle_rad, &self.time_s);
        let span_t = t[n - 1] - t[0];
        (span_t > 0.0).then(|| (a[n - 1] - a[0]) / std::f64::consts::TAU / span_t)
    }
}

/// Mean powers over the kept record [W] (input = output + dissipated + stored-energy drift).
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize, serde::Deserialize)]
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
