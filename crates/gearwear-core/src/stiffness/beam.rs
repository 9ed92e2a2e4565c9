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
        Self::with_half_thickness(
            profile.height_m.clone(),
            &profile.half_thickness_m,
            e_beam,
            shear_modulus,
            width,
        )
    }

    /// [`BeamTable::new`] from the node heights `y` [m] and half-thicknesses `half` [m].
    pub fn with_half_thickness(
        y: Vec<f64>,
        half: &[f64],
        e_beam: f64,
        shear_modulus: f64,
        width: f64,
    ) -> Self {
        let mut t = Self {
            y_ref: y.first().copied().unwrap_or(0.0),
            y,
            c0: Vec::new(),
            c1: Vec::new(),
            c2: Vec::new(),
            ca: Vec::new(),
            node: Vec::new(),
            e_beam,
            shear_modulus,
            width,
        };
        t.rebuild(half);
        t
    }

    /// Accumulates the integrals again for new half-thicknesses at the same heights (a worn
    /// tooth's next wear step), reusing the table's buffers.
    ///
    /// Panics if `half` does not have one value per height (a caller bug).
    pub fn rebuild(&mut self, half: &[f64]) {
        let n = self.y.len();
        assert_eq!(half.len(), n, "one half-thickness per height");
        let (y, y_ref, w) = (&self.y, self.y_ref, self.width);
        self.node.clear();
        self.node
            .extend((0..n).map(|i| integrands(y[i] - y_ref, half[i], w)));
        for c in [&mut self.c0, &mut self.c1, &mut self.c2, &mut self.ca] {
            c.clear();
            c.resize(n, 0.0);
        }
        let node = &self.node;
        for i in 1..n {
            let (prev, cur) = (node[i - 1], node[i]);
            let dy = y[i] - y[i - 1];
            self.c0[i] = self.c0[i - 1] + 0.5 * dy * (prev[0] + cur[0]);
            self.c1[i] = self.c1[i - 1] + 0.5 * dy * (prev[1] + cur[1]);
            self.c2[i] = self.c2[i - 1] + 0.5 * dy * (prev[2] + cur[2]);
            self.ca[i] = self.ca[i - 1] + 0.5 * dy * (prev[3] + cur[3]);
        }
    }

    /// Compliances for a unit normal force at the flank point (X_c, Y_c) [m] with load angle
    /// α1 (Tian angle, docs/model.md §2) given as `(sin α1, cos α1)` [-].
    #[inline]
    pub fn compliance(&self, xc: f64, yc: f64, sc: (f64, f64)) -> BeamCompliance {
        if self.y.len() < 2 {
            return BeamCompliance::default();
        }
        self.compliance_from(self.node_below(yc), xc, yc, sc)
    }

    /// Index of the last node at or below height `yc` [m] (at least 0, at most n − 1): fixed
    /// for a contact point, so a caller that evaluates the same points again keeps it.
    #[inline]
    pub fn node_below(&self, yc: f64) -> usize {
        let n = self.y.len();
        self.y.partition_point(|&v| v <= yc).clamp(1, n.max(1)) - 1
    }

    /// [`BeamTable::compliance`] with the node below the contact point already known
    /// ([`BeamTable::node_below`]).
    #[inline]
    pub fn compliance_from(
        &self,
        i: usize,
        xc: f64,
        yc: f64,
        (s, c): (f64, f64),
    ) -> BeamCompliance {
        if self.y.len() < 2 {
            return BeamCompliance::default();
        }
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
