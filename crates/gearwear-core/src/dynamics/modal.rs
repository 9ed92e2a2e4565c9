//! Natural frequencies of the 8-DOF model linearised about the mean mesh stiffness k̄_m
//! (no friction, no damping): M q̈ + K q = 0 with M = diag(J_m, J_p, J_g, J_L, m_p, m_p, m_g,
//! m_g) over [θ_m, θ_p, θ_g, θ_L, x_p, y_p, x_g, y_g]; K holds the couplings, the bearings and
//! the mesh k̄_m b bᵀ, b = ∂δ/∂q = [0, r_bp, −r_bg, 0, 0, 1, 0, −1]. Solved as the symmetric
//! problem M^(−1/2) K M^(−1/2) with nalgebra's symmetric eigen-decomposition. With a speed
//! regulator (or free shafts) the drivetrain has one rigid-body mode at 0 Hz; with a prescribed
//! motor speed θ_m is fixed and the problem has 7 DOFs.

use nalgebra::{DMatrix, SymmetricEigen};

use crate::dynamics::DynamicsProblem;
use crate::scenario::DriveModel;

/// DOF names in the order of the mode-shape vectors.
pub const DOF_NAMES: [&str; 8] = ["θ_m", "θ_p", "θ_g", "θ_L", "x_p", "y_p", "x_g", "y_g"];

/// One mode.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Mode {
    /// Natural frequency [Hz].
    pub frequency_hz: f64,
    /// Mode shape (mass-normalised) over [`DOF_NAMES`] (0 for a fixed θ_m).
    pub shape: [f64; 8],
}

/// Modes sorted by frequency; rigid-body modes (below 1e-3 Hz) are left out.
pub fn modes(p: &DynamicsProblem) -> Vec<Mode> {
    let [rbp, rbg] = p.base_radius;
    let mass = [
        p.inertia[0],
        p.inertia[1],
        p.inertia[2],
        p.inertia[3],
        p.mass[0],
        p.mass[0],
        p.mass[1],
        p.mass[1],
    ];
    let mut k = DMatrix::<f64>::zeros(8, 8);
    let mut spring = |i: usize, j: usize, c: f64| {
        k[(i, i)] += c;
        k[(j, j)] += c;
        k[(i, j)] -= c;
        k[(j, i)] -= c;
    };
    spring(0, 1, p.coupling_stiffness[0]);
    spring(2, 3, p.coupling_stiffness[1]);
    for (i, kb) in [
        (4, p.bearing_stiffness[0]),
        (5, p.bearing_stiffness[0]),
        (6, p.bearing_stiffness[1]),
        (7, p.bearing_stiffness[1]),
    ] {
        k[(i, i)] += kb;
    }
    let b = [0.0, rbp, -rbg, 0.0, 0.0, 1.0, 0.0, -1.0];
    let km = p.tables.mean_stiffness;
    for i in 0..8 {
        for j in 0..8 {
            k[(i, j)] += km * b[i] * b[j];
        }
    }
    let dofs: Vec<usize> = match p.drive {
        DriveModel::PrescribedMotorSpeed => (1..8).collect(),
        DriveModel::SpeedRegulator => (0..8).collect(),
    };
    let n = dofs.len();
    let a = DMatrix::<f64>::from_fn(n, n, |i, j| {
        k[(dofs[i], dofs[j])] / (mass[dofs[i]] * mass[dofs[j]]).sqrt()
    });
    let eig = SymmetricEigen::new(a);
    let mut out: Vec<Mode> = (0..n)
        .filter_map(|c| {
            let lambda = eig.eigenvalues[c];
            let f = lambda.max(0.0).sqrt() / std::f64::consts::TAU;
            if f < 1e-3 {
                return None;
            }
            let mut shape = [0.0; 8];
            for (r, &d) in dofs.iter().enumerate() {
                shape[d] = eig.eigenvectors[(r, c)] / mass[d].sqrt();
            }
            Some(Mode {
                frequency_hz: f,
                shape,
            })
        })
        .collect();
    out.sort_by(|a, b| a.frequency_hz.total_cmp(&b.frequency_hz));
    out
}
