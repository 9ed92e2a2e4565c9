//! Bending, shear and axial compliance of one tooth in the **sliced form** (docs/model.md §3.1,
//! §3.7): the tooth is a non-uniform cantilever clamped at the root of the beam model. A section
//! at height y reaches X_d(y) from the centreline on the loaded (drive) side and X_c(y) on the
//! coast side (equal on an unworn tooth; wear thins the loaded side only). With its thickness
//! T = X_d + X_c, area A = T W, second moment I = T³ W / 12 about its own centroid, which lies
//! x̄ = (X_d − X_c)/2 from the centreline toward the loaded flank, and a unit normal force at
//! the contact point (X_p, Y_c) on the loaded flank with load angle α1,
//!
//! * 1/k_b = ∫ [(Y_c − y) cos α1 − (X_p − x̄(y)) sin α1]² / (E′ I(y)) dy
//! * 1/k_s = ∫ 1.2 cos² α1 / (G A(y)) dy
//! * 1/k_a = ∫ sin² α1 / (E′ A(y)) dy
//!
//! integrated from the root to Y_c. The lever arm is B − y′ cos α1 + x̄(y) sin α1 with
//! B = Y′_c cos α1 − X_p sin α1, so the bending integral splits into six moments
//! ∫ {1, y′, y′², x̄, x̄ y′, x̄²}/(E′I) dy that do not depend on the contact point; they are
//! accumulated once per tooth (trapezoid rule over the slices) so each contact point costs one
//! binary search. On a symmetric section x̄ = 0 and the three x̄ moments vanish exactly.

use crate::geometry::ToothProfile;

/// Beam compliances of one tooth for a unit normal force [m/N].
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize, serde::Deserialize)]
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
    /// Cumulative integrals of the [`integrands`] from the first node.
    cum: Vec<[f64; CHANNELS]>,
    /// Integrands at the nodes.
    node: Vec<[f64; CHANNELS]>,
    /// Channels in use: 7 on an asymmetric section, 4 on a symmetric one (the x̄ moments are
    /// then zero and not accumulated).
    channels: usize,
    e_beam: f64,
    shear_modulus: f64,
    width: f64,
}

/// Integrands per node: [1/I, y′/I, y′²/I, 1/A, x̄/I, x̄y′/I, x̄²/I].
const CHANNELS: usize = 7;

impl BeamTable {
    /// Accumulates the integrals over the slices of `profile`.
    ///
    /// * `e_beam`: E′ of the bending/axial terms [Pa]; `shear_modulus`: G [Pa]; `width`: W [m].
    pub fn new(profile: &ToothProfile, e_beam: f64, shear_modulus: f64, width: f64) -> Self {
        Self::with_sides(
            profile.height_m.clone(),
            &profile.half_thickness_m,
            &profile.coast_half_thickness_m,
            e_beam,
            shear_modulus,
            width,
        )
    }

    /// [`BeamTable::new`] from the node heights `y` [m] and the distances of the loaded
    /// (`drive`) and `coast` flanks from the centreline [m].
    pub fn with_sides(
        y: Vec<f64>,
        drive: &[f64],
        coast: &[f64],
        e_beam: f64,
        shear_modulus: f64,
        width: f64,
    ) -> Self {
        let mut t = Self {
            y_ref: y.first().copied().unwrap_or(0.0),
            y,
            cum: Vec::new(),
            node: Vec::new(),
            channels: CHANNELS,
            e_beam,
            shear_modulus,
            width,
        };
        t.rebuild(drive, coast);
        t
    }

    /// Accumulates the integrals again for new flank distances at the same heights (a worn
    /// tooth's next wear step), reusing the table's buffers.
    ///
    /// Panics if `drive` or `coast` does not have one value per height (a caller bug).
    pub fn rebuild(&mut self, drive: &[f64], coast: &[f64]) {
        let n = self.y.len();
        assert!(
            drive.len() == n && coast.len() == n,
            "one flank distance per height"
        );
        let (y, y_ref, w) = (&self.y, self.y_ref, self.width);
        self.channels = if drive == coast { 4 } else { CHANNELS };
        let kn = self.channels;
        self.node.clear();
        self.node
            .extend((0..n).map(|i| integrands(y[i] - y_ref, drive[i], coast[i], w)));
        self.cum.clear();
        self.cum.resize(n, [0.0; CHANNELS]);
        let node = &self.node;
        for i in 1..n {
            let (prev, cur) = (node[i - 1], node[i]);
            let dy = y[i] - y[i - 1];
            let mut c = self.cum[i - 1];
            for k in 0..kn {
                c[k] += 0.5 * dy * (prev[k] + cur[k]);
            }
            self.cum[i] = c;
        }
    }

    /// Compliances for a unit normal force at the point of the loaded flank at height `yc`
    /// [m], `xd` [m] from the centreline, where the coast flank is `xc` [m] from it, with load
    /// angle α1 (Tian angle, docs/model.md §2) given as `(sin α1, cos α1)` [-].
    #[inline]
    pub fn compliance(&self, xd: f64, xc: f64, yc: f64, sc: (f64, f64)) -> BeamCompliance {
        if self.y.len() < 2 {
            return BeamCompliance::default();
        }
        self.compliance_from(self.node_below(yc), xd, xc, yc, sc)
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
        xd: f64,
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
        let fi = self.node[i];
        let fc = integrands(yp, xd, xc, self.width);
        let mut m = self.cum[i];
        // an asymmetric contact point on a symmetric table still adds its own x̄ moments
        let kn = if xd != xc { CHANNELS } else { self.channels };
        for k in 0..kn {
            m[k] += 0.5 * dy * (fi[k] + fc[k]);
        }
        // lever arm (Y_c − y) cos α1 − (X_p − x̄) sin α1 = B − y′ cos α1 + x̄ sin α1
        let b = yp * c - xd * s;
        let bending = (b * b * m[0] - 2.0 * b * c * m[1] + c * c * m[2] + 2.0 * b * s * m[4]
            - 2.0 * c * s * m[5]
            + s * s * m[6])
            / self.e_beam;
        BeamCompliance {
            bending,
            shear: 1.2 * c * c * m[3] / self.shear_modulus,
            axial: s * s * m[3] / self.e_beam,
        }
    }
}

/// Integrands at height y′ of a section reaching `xd` and `xc` from the centreline:
/// [1/I, y′/I, y′²/I, 1/A, x̄/I, x̄y′/I, x̄²/I] with X̄ = (xd + xc)/2 (half the thickness),
/// I = (2/3)X̄³W, A = 2X̄W and x̄ = (xd − xc)/2; on a symmetric section X̄ = X and x̄ = 0
/// exactly.
fn integrands(yp: f64, xd: f64, xc: f64, w: f64) -> [f64; CHANNELS] {
    let half = 0.5 * (xd + xc);
    let bar = 0.5 * (xd - xc);
    let inv_i = 1.5 / (half * half * half * w);
    [
        inv_i,
        yp * inv_i,
        yp * yp * inv_i,
        0.5 / (half * w),
        bar * inv_i,
        bar * yp * inv_i,
        bar * bar * inv_i,
    ]
}
