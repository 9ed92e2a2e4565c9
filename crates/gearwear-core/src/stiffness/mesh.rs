//! Assembly of the time-varying mesh stiffness (docs/model.md §3.6): per tooth pair the Hertz,
//! bending, shear, axial and fillet-foundation compliances of both teeth in series,
//! 1/k_j = 1/k_h + Σ_{pinion, gear} (1/k_b + 1/k_s + 1/k_a + 1/k_f), and over the pairs in
//! contact in parallel, k_m(θ) = Σ_j k_j.
//!
//! One pair is evaluated over its whole engagement θ ∈ [0, ε·T) (T = 2π/z1, pinion angle from
//! its start of contact) on the grid θ_j = j·T/N; the mesh stiffness at θ_i (i < N) is the sum
//! of the pair values at θ_i + k·T for every k with θ_i + k·T < ε·T. So the mesh stiffness and
//! the per-pair components come from one table and agree exactly.

use super::beam::{BeamCompliance, BeamTable};
use super::foundation::SainsotCoefficients;
use super::hertz::hertz_stiffness;
use crate::error::Warning;
use crate::geometry::{FlankWear, GearGeometry, GearPair, Member, ProfileSlices};
use crate::scenario::{BeamModulus, MaterialParams, Scenario, WornFlanks};

/// Options of the mesh-stiffness calculation.
#[derive(Debug, Clone, PartialEq)]
pub struct TvmsOptions {
    /// Mesh positions per mesh period N [-] (default 400).
    pub points: usize,
    /// Involute slices per tooth in the beam integrals [-] (default 600).
    pub slices: usize,
    /// Modulus of the bending and axial terms.
    pub beam_modulus: BeamModulus,
    /// Include the Sainsot fillet-foundation compliance (default true).
    pub foundation: bool,
    /// Which flanks the wear thins (default the loaded flank only).
    pub flanks: WornFlanks,
}

impl Default for TvmsOptions {
    fn default() -> Self {
        Self {
            points: 400,
            slices: 600,
            beam_modulus: BeamModulus::PlaneStress,
            foundation: true,
            flanks: WornFlanks::Loaded,
        }
    }
}

impl TvmsOptions {
    /// The options a scenario asks for.
    pub fn from_scenario(s: &Scenario) -> Self {
        Self {
            points: s.numerics.tvms_points as usize,
            slices: s.numerics.profile_slices as usize,
            beam_modulus: s.material.beam_modulus,
            foundation: true,
            flanks: s.wear.flanks,
        }
    }
}

/// Errors of the stiffness calculation.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum TvmsError {
    /// The wear depth removes the whole tooth thickness somewhere.
    #[error(
        "the {which} tooth is worn through at radius {radius_mm:.2} mm (roll parameter t = {roll:.3}): the wear removes the whole tooth section there"
    )]
    WornThrough {
        /// The worn member.
        which: Member,
        /// Roll parameter of the first node without material [-].
        roll: f64,
        /// Its radius r_b √(1 + t²) [mm].
        radius_mm: f64,
    },
}

/// Compliances of one tooth for a unit normal force at one contact point [m/N].
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize, serde::Deserialize)]
pub struct ToothCompliance {
    /// Bending, shear and axial terms of the sliced beam.
    pub beam: BeamCompliance,
    /// Fillet-foundation term 1/k_f (0 when disabled) [m/N].
    pub foundation: f64,
}

impl ToothCompliance {
    /// Sum of the four terms [m/N].
    pub fn total(&self) -> f64 {
        self.beam.bending + self.beam.shear + self.beam.axial + self.foundation
    }
}

/// Compliances of one tooth pair at one mesh position [m/N].
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize, serde::Deserialize)]
pub struct PairCompliance {
    /// Hertz contact 1/k_h [m/N].
    pub hertz: f64,
    /// Pinion tooth.
    pub pinion: ToothCompliance,
    /// Gear tooth.
    pub gear: ToothCompliance,
}

impl PairCompliance {
    /// 1/k_j [m/N].
    pub fn total(&self) -> f64 {
        self.hertz + self.pinion.total() + self.gear.total()
    }

    /// Pair stiffness k_j [N/m].
    pub fn stiffness(&self) -> f64 {
        1.0 / self.total()
    }
}

/// Precomputed stiffness model of one (possibly worn) tooth: slice integrals and Sainsot
/// coefficients, queried per contact point. A wear simulation keeps one per gear and
/// [`ToothModel::rewear`]s it each step: the unworn slices and their normals are computed
/// once, the integrals are accumulated again into the same buffers.
#[derive(Debug, Clone)]
pub struct ToothModel {
    geometry: GearGeometry,
    which: Member,
    slices: ProfileSlices,
    /// Which flanks wear.
    flanks: WornFlanks,
    /// The loaded flank's distances from the centreline after the last
    /// [`ToothModel::rewear`] [m].
    half: Vec<f64>,
    /// The coast flank's distances [m] (unworn unless both flanks wear).
    coast: Vec<f64>,
    wear: FlankWear,
    beam: BeamTable,
    sainsot: SainsotCoefficients,
    youngs: f64,
    width: f64,
    foundation: bool,
}

/// The first node where the wear removes the whole section: the loaded flank reaches the coast
/// flank (X_d + X_c ≤ 0) when only it wears, the centreline (X_d ≤ 0) when both do.
fn worn_through(drive: &[f64], unworn: &[f64], flanks: WornFlanks) -> Option<usize> {
    drive.iter().zip(unworn).position(|(&xd, &x)| {
        let thickness = match flanks {
            WornFlanks::Loaded => xd + x,
            WornFlanks::Both => xd,
        };
        thickness.is_nan() || thickness <= 0.0
    })
}

/// A contact point on a tooth's flank whose geometry does not change with wear (the unworn
/// involute point, its normal and its place in the slice table), computed once by
/// [`ToothModel::flank_point`] and evaluated at any wear depth by
/// [`ToothModel::compliance_at`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FlankPoint {
    /// Roll parameter t [-].
    pub roll: f64,
    x: f64,
    y: f64,
    sin_cos: (f64, f64),
    node: usize,
}

impl ToothModel {
    /// Builds the model of one tooth of `gear` with flank `wear`.
    pub fn new(
        gear: &GearGeometry,
        wear: &FlankWear,
        material: &MaterialParams,
        width: f64,
        opts: &TvmsOptions,
        which: Member,
    ) -> Result<Self, TvmsError> {
        let slices = gear.profile_slices(opts.slices);
        let e = material.youngs_modulus;
        let nu = material.poisson_ratio;
        let e_beam = match opts.beam_modulus {
            BeamModulus::PlaneStress => e,
            BeamModulus::PlaneStrain => e / (1.0 - nu * nu),
        };
        let g = e / (2.0 * (1.0 + nu));
        let mut half = Vec::new();
        slices.worn_into(wear, &mut half);
        if let Some(i) = worn_through(&half, &slices.unworn.half_thickness_m, opts.flanks) {
            let roll = slices.unworn.roll[i];
            return Err(TvmsError::WornThrough {
                which,
                roll,
                radius_mm: 1e3 * gear.base_radius * (1.0 + roll * roll).sqrt(),
            });
        }
        let coast = match opts.flanks {
            WornFlanks::Loaded => slices.unworn.half_thickness_m.clone(),
            WornFlanks::Both => half.clone(),
        };
        Ok(Self {
            geometry: gear.clone(),
            which,
            beam: BeamTable::with_sides(
                slices.unworn.height_m.clone(),
                &half,
                &coast,
                e_beam,
                g,
                width,
            ),
            half,
            coast,
            flanks: opts.flanks,
            slices,
            wear: wear.clone(),
            sainsot: SainsotCoefficients::new(gear),
            youngs: e,
            width,
            foundation: opts.foundation,
        })
    }

    /// The same tooth with new flank `wear` (a wear step): half-thicknesses and slice
    /// integrals again, in the model's own buffers. A tooth worn through is an error and
    /// leaves the model as it was.
    pub fn rewear(&mut self, wear: &FlankWear) -> Result<(), TvmsError> {
        let mut half = std::mem::take(&mut self.half);
        self.slices.worn_into(wear, &mut half);
        if let Some(i) = worn_through(&half, &self.slices.unworn.half_thickness_m, self.flanks) {
            let roll = self.slices.unworn.roll[i];
            self.half = half;
            self.slices.worn_into(&self.wear, &mut self.half);
            return Err(TvmsError::WornThrough {
                which: self.which,
                roll,
                radius_mm: 1e3 * self.geometry.base_radius * (1.0 + roll * roll).sqrt(),
            });
        }
        if self.flanks == WornFlanks::Both {
            self.coast.clone_from(&half);
        }
        self.beam.rebuild(&half, &self.coast);
        self.half = half;
        self.wear.roll.clone_from(&wear.roll);
        self.wear.depth_m.clone_from(&wear.depth_m);
        Ok(())
    }

    /// The same tooth with a straight root crack on the loaded side (docs/model.md §17; Tian
    /// 2004, Chen & Shao 2011): of depth `q_fraction`·h_c at `angle_rad` ν to the centre line,
    /// starting at the root section (the model's lowest slice, half-thickness h_c); above it
    /// the loaded side of every slice reaches at most h_q = h_c − q sin ν from the centre line,
    /// so the section's area, second moment and centroid are those of X_c + min(X_d, h_q).
    /// Hertz and foundation terms are kept.
    pub fn cracked(&self, q_fraction: f64, angle_rad: f64) -> Result<Self, TvmsError> {
        let mut t = self.clone();
        let hc = t.half.first().copied().unwrap_or(0.0);
        let hq = hc * (1.0 - q_fraction * angle_rad.sin());
        if !(hq.is_finite() && hq > -hc) {
            return Err(TvmsError::WornThrough {
                which: self.which,
                roll: 0.0,
                radius_mm: 1e3 * self.geometry.root_radius,
            });
        }
        for x in &mut t.half {
            *x = x.min(hq);
        }
        t.beam.rebuild(&t.half, &t.coast);
        Ok(t)
    }

    /// The straight root crack of [`ToothModel::cracked`] as a line in the tooth's frame
    /// (x across toward the loaded flank, y along the centre line from the gear centre, as
    /// [`crate::geometry::GearGeometry::tooth_outline`]) [m]: from the loaded side of the root
    /// section (X = h_c at the model's lowest slice) a length q = `q_fraction`·h_c toward the
    /// centre line and the root, at ν = `angle_rad` to the centre line, so it ends
    /// h_q = h_c − q sin ν from the centre line (docs/model.md §17; Chen & Shao 2011).
    pub fn crack_line(&self, q_fraction: f64, angle_rad: f64) -> [[f64; 2]; 2] {
        let hc = self.half.first().copied().unwrap_or(0.0);
        let y0 = self.slices.unworn.height_m.first().copied().unwrap_or(0.0);
        let q = q_fraction * hc;
        [
            [hc, y0],
            [hc - q * angle_rad.sin(), y0 - q * angle_rad.cos()],
        ]
    }

    /// The flank wear of the last [`ToothModel::rewear`].
    pub fn wear(&self) -> &FlankWear {
        &self.wear
    }

    /// The contact point at roll parameter `t` [-] (see [`FlankPoint`]).
    #[inline]
    pub fn flank_point(&self, t: f64) -> FlankPoint {
        let ((x, y), sin_cos) = self.geometry.flank_point_and_normal(t);
        FlankPoint {
            roll: t,
            x,
            y,
            sin_cos,
            node: self.beam.node_below(y),
        }
    }

    /// Compliances for a unit normal force at `p` on the flank worn `depth` [m] deep there:
    /// contact point (X_c, Y_c) of the worn flank, X_c = X − h/cos ψ.
    #[inline]
    pub fn compliance_at(&self, p: &FlankPoint, depth: f64) -> ToothCompliance {
        let xc = p.x - depth / p.sin_cos.1;
        let coast = match self.flanks {
            WornFlanks::Loaded => p.x,
            WornFlanks::Both => xc,
        };
        let beam = self.beam.compliance_from(p.node, xc, coast, p.y, p.sin_cos);
        let foundation = if self.foundation {
            self.sainsot.compliance(
                xc,
                p.y,
                p.sin_cos,
                self.geometry.root_radius,
                self.youngs,
                self.width,
            )
        } else {
            0.0
        };
        ToothCompliance { beam, foundation }
    }

    /// Sainsot coefficients of this tooth.
    pub fn sainsot(&self) -> &SainsotCoefficients {
        &self.sainsot
    }

    /// Compliances for a unit normal force at the flank point with roll parameter t [-]:
    /// contact point (X_c, Y_c) of the (worn) flank, load angle α1 = t − α2.
    #[inline]
    pub fn compliance(&self, t: f64) -> ToothCompliance {
        self.compliance_at(&self.flank_point(t), self.wear.depth_at(t))
    }
}

/// One tooth pair over its whole engagement, on the grid θ_j = j·T/N.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct PairEngagement {
    /// Pinion angle from the pair's start of contact θ_j [rad].
    pub angle_rad: Vec<f64>,
    /// Pinion roll parameter of the contact point [-].
    pub roll_pinion: Vec<f64>,
    /// Gear roll parameter of the contact point [-].
    pub roll_gear: Vec<f64>,
    /// Component compliances [m/N].
    pub compliance: Vec<PairCompliance>,
    /// Pair stiffness k_j [N/m].
    pub k_n_per_m: Vec<f64>,
}

/// Summary values of a mesh-stiffness curve [N/m].
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct TvmsSummary {
    /// Minimum over the single-contact zone [N/m].
    pub single_min: f64,
    /// Maximum over the single-contact zone [N/m].
    pub single_max: f64,
    /// Minimum over the multiple-contact zone [N/m].
    pub double_min: f64,
    /// Maximum over the multiple-contact zone [N/m].
    pub double_max: f64,
    /// Mean over one mesh period [N/m].
    pub mean: f64,
}

/// Mesh stiffness over one mesh period with the per-pair components.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct MeshStiffness {
    /// Pinion angle from the start of contact of the entering pair, θ_i = i·T/N [rad].
    pub angle_rad: Vec<f64>,
    /// Mesh stiffness k_m(θ_i) [N/m].
    pub k_n_per_m: Vec<f64>,
    /// Number of pairs in contact at θ_i [-].
    pub pairs_in_contact: Vec<u8>,
    /// Mesh period T = 2π/z1 [rad].
    pub period_rad: f64,
    /// Contact ratio ε [-].
    pub contact_ratio: f64,
    /// Hertz stiffness k_h [N/m].
    pub hertz_n_per_m: f64,
    /// One pair over its engagement.
    pub engagement: PairEngagement,
    /// Summary values.
    pub summary: TvmsSummary,
    /// Validity warnings (e.g. Sainsot coefficients outside their fitted range).
    pub warnings: Vec<Warning>,
}

impl MeshStiffness {
    /// Mesh stiffness at any pinion angle θ [rad] (periodic, linear interpolation) [N/m].
    pub fn at(&self, theta: f64) -> f64 {
        let n = self.k_n_per_m.len();
        let x = (theta / self.period_rad).rem_euclid(1.0) * n as f64;
        let i = (x.floor() as usize).min(n - 1);
        let w = x - i as f64;
        (1.0 - w) * self.k_n_per_m[i] + w * self.k_n_per_m[(i + 1) % n]
    }
}

/// Time-varying mesh stiffness of `pair` with flank wear on the pinion and gear teeth.
pub fn mesh_stiffness(
    pair: &GearPair,
    material: &MaterialParams,
    wear_pinion: &FlankWear,
    wear_gear: &FlankWear,
    opts: &TvmsOptions,
) -> Result<MeshStiffness, TvmsError> {
    let w = pair.face_width;
    let pin = ToothModel::new(&pair.pinion, wear_pinion, material, w, opts, Member::Pinion)?;
    let gear = ToothModel::new(&pair.gear, wear_gear, material, w, opts, Member::Gear)?;
    Ok(mesh_stiffness_of(pair, material, &pin, &gear, opts))
}

/// [`mesh_stiffness`] of two tooth models already built (a wear simulation's own).
pub fn mesh_stiffness_of(
    pair: &GearPair,
    material: &MaterialParams,
    pin: &ToothModel,
    gear: &ToothModel,
    opts: &TvmsOptions,
) -> MeshStiffness {
    let w = pair.face_width;
    let kh = hertz_stiffness(material.youngs_modulus, material.poisson_ratio, w);
    let n = opts.points.max(2);
    let period = pair.mesh_period();
    let eps = pair.contact_ratio;
    let dtheta = period / n as f64;
    let j_len = ((eps * n as f64).ceil() as usize).max(1);
    let mut eng = PairEngagement {
        angle_rad: Vec::with_capacity(j_len),
        roll_pinion: Vec::with_capacity(j_len),
        roll_gear: Vec::with_capacity(j_len),
        compliance: Vec::with_capacity(j_len),
        k_n_per_m: Vec::with_capacity(j_len),
    };
    for j in 0..j_len {
        let theta = j as f64 * dtheta;
        let (t1, t2) = pair.rolls_at(theta);
        let c = PairCompliance {
            hertz: 1.0 / kh,
            pinion: pin.compliance(t1),
            gear: gear.compliance(t2),
        };
        eng.angle_rad.push(theta);
        eng.roll_pinion.push(t1);
        eng.roll_gear.push(t2);
        eng.k_n_per_m.push(c.stiffness());
        eng.compliance.push(c);
    }
    let mut k = vec![0.0; n];
    let mut count = vec![0u8; n];
    for (i, (ki, ci)) in k.iter_mut().zip(count.iter_mut()).enumerate() {
        let mut j = i;
        while j < j_len {
            *ki += eng.k_n_per_m[j];
            *ci += 1;
            j += n;
        }
    }
    let summary = summarise(&k, &count);
    let mut warnings = pin.sainsot().range_warnings(Member::Pinion);
    warnings.extend(gear.sainsot().range_warnings(Member::Gear));
    if !opts.foundation {
        warnings.retain(|w| w.kind != "sainsot_range");
    }
    MeshStiffness {
        angle_rad: (0..n).map(|i| i as f64 * dtheta).collect(),
        k_n_per_m: k,
        pairs_in_contact: count,
        period_rad: period,
        contact_ratio: eps,
        hertz_n_per_m: kh,
        engagement: eng,
        summary,
        warnings,
    }
}

fn summarise(k: &[f64], count: &[u8]) -> TvmsSummary {
    let mut s = TvmsSummary {
        single_min: f64::INFINITY,
        single_max: f64::NEG_INFINITY,
        double_min: f64::INFINITY,
        double_max: f64::NEG_INFINITY,
        mean: k.iter().sum::<f64>() / k.len() as f64,
    };
    for (&v, &c) in k.iter().zip(count) {
        if c == 1 {
            s.single_min = s.single_min.min(v);
            s.single_max = s.single_max.max(v);
        } else if c >= 2 {
            s.double_min = s.double_min.min(v);
            s.double_max = s.double_max.max(v);
        }
    }
    // A zone that does not occur (ε ≥ 2 has no single zone) reports NaN-free zeros.
    for v in [
        &mut s.single_min,
        &mut s.single_max,
        &mut s.double_min,
        &mut s.double_max,
    ] {
        if !v.is_finite() {
            *v = 0.0;
        }
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The drawn crack is the crack the stiffness model cuts: it starts on the loaded side of
    /// the root section, has the length q·h_c at ν to the centre line, and ends at the
    /// distance h_q from the centre line to which [`ToothModel::cracked`] cuts every section.
    #[test]
    fn crack_line_ends_where_the_cracked_sections_are_cut() {
        let s = crate::scenario::Scenario::default();
        let v = s.validate().unwrap();
        let pair = v.pair();
        let opts = TvmsOptions::from_scenario(&s);
        let none = FlankWear::none();
        let t = ToothModel::new(
            &pair.pinion,
            &none,
            &s.material,
            pair.face_width,
            &opts,
            Member::Pinion,
        )
        .unwrap();
        let hc = t.half[0];
        for (q, nu_deg) in [(0.25, 45.0), (0.6, 30.0), (0.9, 70.0)] {
            let nu = f64::to_radians(nu_deg);
            let [a, b] = t.crack_line(q, nu);
            let cut = t.cracked(q, nu).unwrap();
            let hq = cut.half.iter().fold(0.0f64, |m, &x| m.max(x));
            assert_eq!(a, [hc, t.slices.unworn.height_m[0]]);
            assert!((b[0] - hq).abs() < 1e-12 * hc, "{} vs {hq}", b[0]);
            let len = (a[0] - b[0]).hypot(a[1] - b[1]);
            assert!((len - q * hc).abs() < 1e-12 * hc);
            assert!(((a[0] - b[0]).atan2(a[1] - b[1]) - nu).abs() < 1e-9);
            // toward the root: the end lies below the start
            assert!(b[1] < a[1]);
        }
    }
}
