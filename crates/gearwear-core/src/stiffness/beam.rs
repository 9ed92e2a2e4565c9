//! Bending, shear and axial compliance of one tooth in the **sliced form** (docs/model.md §3.1):
//! the tooth is a non-uniform cantilever clamped at the root of the beam model; for a section at
//! height y with half-thickness X(y), A = 2XW and I = (2/3)X³W, and for a unit normal force at
//! the contact point (X_c, Y_c) with load angle α1
//!
//! * 1/k_b = ∫ [(Y_c − y) cos α1 − X_c sin α1]² / (E′ I(y)) dy
//! * 1/k_s = ∫ 1.2 cos² α1 / (G A(y)) dy
//! * 1/k_a = ∫ sin² α1 / (E′ A(y)) dy
//!
//! integrated from the root to Y_c. Because the lever arm is linear in y, the bending integral
//! splits into three moments ∫ y′ⁿ/(E′I) dy (n = 0, 1, 2) that do not depend on the contact
//! point; they are accumulated once per tooth (trapezoid rule over the slices) so each contact
//! point costs one binary search. Any half-thickness profile works, so worn teeth use the same
//! code.

use crate::geometry::ToothProfile;

/// Beam compliances of one tooth for a unit normal force [m/N].
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize)]
pub struct BeamCompliance {
    /// Bending 1/k_b [m/N].
    pub bending: f64,
    /// Shear 1/k_s [m/N].
    pub shear: f64,
    /// Axial compression 1/k_a [m/N].
    pub axial: f64,
}

/// Cumulative slice integrals of one tooth, built once, queried per contact point.
#[derive(Debug, Clone)]
pub struct BeamTable {
    y: Vec<f64>,
    /// y of the first node: y′ = y − y_ref keeps the moment sums well conditioned.
    y_ref: f64,
    c0: Vec<f64>,
    c1: Vec<f64>,
    c2: Vec<f64>,
    ca: Vec<f64>,
    /// Integrands at the nodes.
    node: Vec<[f64; 4]>,
    e_beam: f64,
    shear_modulus: f64,
    width: f64,
}

impl BeamTable {
    /// Accumulates the integrals over the slices of `profile`.
    ///
    /// * `e_beam`: E′ of the bending/axial terms [Pa]; `shear_modulus`: G [Pa]; `width`: W [m].
    pub fn new(profile: &ToothProfile, e_beam: f64, shear_modulus: f64, width: f64) -> Self {
        let y = profile.height_m.clone();
        let n = y.len();
        let y_ref = y.first().copied().unwrap_or(0.0);
        let mut c0 = vec![0.0; n];
        let mut c1 = vec![0.0; n];
        let mut c2 = vec![0.0; n];
        let mut ca = vec![0.0; n];
        let node: Vec<[f64; 4]> = (0..n)
            .map(|i| integrands(y[i] - y_ref, profile.half_thickness_m[i], width))
            .collect();
        for i in 1..n {
            let (prev, cur) = (node[i - 1], node[i]);
            let dy = y[i] - y[i - 1];
            c0[i] = c0[i - 1] + 0.5 * dy * (prev[0] + cur[0]);
            c1[i] = c1[i - 1] + 0.5 * dy * (prev[1] + cur[1]);
            c2[i] = c2[i - 1] + 0.5 * dy * (prev[2] + cur[2]);
            ca[i] = ca[i - 1] + 0.5 * dy * (prev[3] + cur[3]);
        }
        Self {
            y,
            y_ref,
            c0,
            c1,
            c2,
            ca,
            node,
            e_beam,
            shear_modulus,
            width,
        }
    }

    /// Compliances for a unit normal force at the flank point (X_c, Y_c) [m] with load angle
    /// α1 (Tian angle, docs/model.md §2) given as `(sin α1, cos α1)` [-].
    pub fn compliance(&self, xc: f64, yc: f64, (s, c): (f64, f64)) -> BeamCompliance {
        let n = self.y.len();
        if n < 2 {
            return BeamCompliance::default();
        }
        // last node at or below Y_c
        let i = self.y.partition_point(|&v| v <= yc).clamp(1, n) - 1;
        let yp = yc - self.y_ref;
        let yi = self.y[i] - self.y_ref;
        let dy = (yp - yi).max(0.0);
        let fi = self.integrand_at(i);
        let fc = integrands(yp, xc, self.width);
        let i0 = self.c0[i] + 0.5 * dy * (fi[0] + fc[0]);
        let i1 = self.c1[i] + 0.5 * dy * (fi[1] + fc[1]);
        let i2 = self.c2[i] + 0.5 * dy * (fi[2] + fc[2]);
        let ia = self.ca[i] + 0.5 * dy * (fi[3] + fc[3]);
        // lever arm (Y_c − y) cos α1 − X_c sin α1 = B − y′ cos α1
        let b = yp * c - xc * s;
        let bending = (b * b * i0 - 2.0 * b * c * i1 + c * c * i2) / self.e_beam;
        BeamCompliance {
            bending,
            shear: 1.2 * c * c * ia / self.shear_modulus,
            axial: s * s * ia / self.e_beam,
        }
    }

    fn integrand_at(&self, i: usize) -> [f64; 4] {
        self.node[i]
    }
}

/// Integrands per unit E′ (bending moments) and per unit area factor at height y′ with
/// half-thickness X: [1/I, y′/I, y′²/I, 1/A] with I = (2/3)X³W, A = 2XW.
fn integrands(yp: f64, x: f64, w: f64) -> [f64; 4] {
    let inv_i = 1.5 / (x * x * x * w);
    [inv_i, yp * inv_i, yp * yp * inv_i, 0.5 / (x * w)]
}
