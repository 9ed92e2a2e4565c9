//! Quasi-static contact analysis along the line of action (docs/model.md §4, §5.1–5.2).
//!
//! For each mesh position the pairs in contact share the normal load through their stiffnesses
//! and their profile deviations e_j (wear of both flanks at the contact points, measured along
//! the line of action — the flank normal of an involute at its contact point):
//!
//! F_j = k_j · max(δ − e_j, 0),  Σ F_j = F
//!
//! solved exactly for the mesh deflection δ (static transmission error) by adding pairs in
//! order of increasing deviation (at most one pass over the pairs: no iteration limit needed).
//! Per pair: Hertz line contact with the effective modulus E* (1/E* = (1−ν²)/E + (1−ν²)/E),
//! radii of curvature R1 = r_b1 t1 and R2 = r_b2 t2, rolling speeds U = ω R, slide-to-roll ratio
//! SR = 2(U1 − U2)/(U1 + U2), entraining speed V_e = (U1 + U2)/2, and the sliding distance of
//! each flank point while it crosses the contact band (single-point observation):
//! S1 = 2 a_h |U1 − U2|/U1, S2 = 2 a_h |U2 − U1|/U2.
//!
//! Radii of curvature and speeds are those of the unworn involute (the wear depths, tens of µm,
//! change them by well under 1 %).

use crate::geometry::{FlankWear, GearPair};
use crate::scenario::MaterialParams;
use crate::stiffness::{FlankPoint, ToothModel};

/// Effective modulus of two gears of the same material, E* = E / (2(1 − ν²)) [Pa].
pub fn effective_modulus(youngs: f64, poisson: f64) -> f64 {
    youngs / (2.0 * (1.0 - poisson * poisson))
}

/// Hertz line contact: half-width a_h = √(4 F R′/(π W E*)) [m] and peak pressure
/// p_max = 2F/(π a_h W) [Pa] for load `force` F [N], equivalent radius `r_eq` R′ [m], width W
/// [m] and effective modulus E* [Pa] (docs/model.md §5.1). Zero load gives (0, 0).
pub fn hertz_line_contact(force: f64, r_eq: f64, width: f64, e_star: f64) -> (f64, f64) {
    if force <= 0.0 {
        return (0.0, 0.0);
    }
    let a = (4.0 * force * r_eq / (std::f64::consts::PI * width * e_star)).sqrt();
    (a, 2.0 * force / (std::f64::consts::PI * a * width))
}

/// Load and kinematics of one tooth pair at one position of its engagement.
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize, serde::Deserialize)]
pub struct PairContact {
    /// Pinion angle from the pair's start of contact θ [rad].
    pub angle_rad: f64,
    /// Pinion roll parameter t1 [-].
    pub roll_pinion: f64,
    /// Gear roll parameter t2 [-].
    pub roll_gear: f64,
    /// Pair stiffness k_j of the (worn) teeth [N/m].
    pub stiffness_n_per_m: f64,
    /// Profile deviation e_j = h_pinion(t1) + h_gear(t2) [m].
    pub deviation_m: f64,
    /// Normal load carried F_j [N].
    pub force_n: f64,
    /// Hertz half-width a_h [m].
    pub half_width_m: f64,
    /// Peak Hertz pressure p_max [Pa].
    pub p_max_pa: f64,
    /// Radius of curvature of the pinion flank R1 [m].
    pub radius_pinion_m: f64,
    /// Radius of curvature of the gear flank R2 [m].
    pub radius_gear_m: f64,
    /// Rolling speed of the pinion surface U1 [m/s].
    pub rolling_speed_pinion: f64,
    /// Rolling speed of the gear surface U2 [m/s].
    pub rolling_speed_gear: f64,
    /// Slide-to-roll ratio SR = 2(U1 − U2)/(U1 + U2) [-].
    pub slide_to_roll: f64,
    /// Entraining speed V_e = (U1 + U2)/2 [m/s].
    pub entraining_speed: f64,
    /// Sliding distance seen by the pinion flank point per pass S1 [m].
    pub sliding_pinion_m: f64,
    /// Sliding distance seen by the gear flank point per pass S2 [m].
    pub sliding_gear_m: f64,
}

/// The operating point of a quasi-static analysis.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OperatingPoint {
    /// Total normal load along the line of action F = T_p / r_b1 [N].
    pub normal_force: f64,
    /// Pinion angular speed ω1 [rad/s].
    pub pinion_speed: f64,
}

/// Quasi-static contact over one mesh period.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct ContactAnalysis {
    /// One pair over its whole engagement, on the grid θ_j = j·T/N; at mesh position i the
    /// pairs in contact are the entries j = i, i + N, i + 2N, …
    pub engagement: Vec<PairContact>,
    /// Mesh positions θ_i = i·T/N [rad].
    pub angle_rad: Vec<f64>,
    /// Static transmission error (mesh deflection along the line of action) δ(θ_i) [m].
    pub transmission_error_m: Vec<f64>,
    /// Tangent (incremental) loaded stiffness dF/dδ = Σ k_j over the pairs carrying load at
    /// θ_i [N/m]: what the dynamic model linearises about (docs/model.md §3.7, §4).
    pub tangent_stiffness_n_per_m: Vec<f64>,
    /// Effective (secant) stiffness F / (δ − min_j e_j), the load over the elastic approach
    /// measured from first contact of the pairs in contact at θ_i [N/m].
    pub effective_stiffness_n_per_m: Vec<f64>,
    /// F/δ with δ measured from the unworn kinematic position [N/m]. Not a stiffness: a
    /// uniform wear depth lowers it as much as real wear (kept for comparison only).
    pub force_over_te_n_per_m: Vec<f64>,
    /// Pairs carrying load at θ_i [-].
    pub loaded_pairs: Vec<u8>,
    /// Pairs geometrically in contact at θ_i (with or without load) [-].
    pub pairs_in_contact: Vec<u8>,
    /// Mesh positions per period N [-].
    pub points: usize,
    /// Mesh period T [rad].
    pub period_rad: f64,
    /// Total normal load F [N].
    pub normal_force: f64,
    /// The pairs outside the theoretical path (extended tooth contact, §4.1), when the plan
    /// has them ([`ContactPlan::with_extended_contact`]).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub extended: Option<ExtendedEngagement>,
}

/// The engagement nodes outside the theoretical path of contact (docs/model.md §4.1): before
/// the start A at θ = −n·T/N, n = `before.len()` … 1 (earliest first), and after the end E
/// at θ = (J + a)·T/N, a = 0 …, J the theoretical path's node count. Each node's
/// `deviation_m` includes its rigid separation g; its stiffness is that of the flank point
/// facing the tip corner with the corner's tooth loaded at its tip; its radii and speeds are
/// those of the nearest node of the theoretical path (a sharp tip corner has no radius of
/// curvature of its own: its Hertz pressure is not modelled).
#[derive(Debug, Clone, PartialEq, Default, serde::Serialize, serde::Deserialize)]
pub struct ExtendedEngagement {
    /// Nodes before A, earliest first.
    pub before: Vec<PairContact>,
    /// Rigid separation g of each node before A [m].
    pub separation_before_m: Vec<f64>,
    /// Nodes after E, in order.
    pub after: Vec<PairContact>,
    /// Rigid separation g of each node after E [m].
    pub separation_after_m: Vec<f64>,
}

impl ExtendedEngagement {
    /// Normal load carried outside the theoretical path summed over the nodes before A and
    /// after E [N] (over one mesh period each node is one position's pair).
    pub fn carried_force(&self) -> (f64, f64) {
        (
            self.before.iter().map(|c| c.force_n).sum(),
            self.after.iter().map(|c| c.force_n).sum(),
        )
    }
}

/// One node outside the theoretical path in a [`ContactPlan`].
#[derive(Debug, Clone)]
struct ExtendedNode {
    /// Kinematics (those of the nearest theoretical node, the node's own angle).
    base: PairContact,
    pinion: FlankPoint,
    gear: FlankPoint,
    /// Theoretical nodes whose wear depths thin the pinion and gear teeth here.
    node_pinion: usize,
    node_gear: usize,
    /// Rolls at which the profile deviation (wear, relief) is taken.
    roll_pinion: f64,
    roll_gear: f64,
    separation: f64,
}

/// Solves F_j = k_j max(δ − e_j, 0), Σ F_j = F for δ, with `pairs` = (k_j, e_j) (reordered
/// in place by increasing deviation). Returns δ [m]; `force` must be > 0 and every k_j > 0.
pub fn solve_load_sharing(pairs: &mut [(f64, f64)], force: f64) -> f64 {
    pairs.sort_by(|a, b| a.1.total_cmp(&b.1));
    let (mut sk, mut ske) = (0.0, 0.0);
    let mut delta = f64::INFINITY;
    for rank in 0..pairs.len() {
        let (k, e) = pairs[rank];
        sk += k;
        ske += k * e;
        delta = (force + ske) / sk;
        // the next pair is reached only if the deflection exceeds its deviation
        if pairs.get(rank + 1).is_none_or(|next| delta <= next.1) {
            break;
        }
    }
    delta
}

/// Runs the quasi-static analysis over one mesh period at `points` positions.
///
/// `pinion` and `gear` are the stiffness models of the (worn) teeth, `wear_*` the flank wear
/// that gives the profile deviations.
#[allow(clippy::too_many_arguments)]
pub fn analyse_contact(
    pair: &GearPair,
    material: &MaterialParams,
    pinion: &ToothModel,
    gear: &ToothModel,
    wear_pinion: &FlankWear,
    wear_gear: &FlankWear,
    op: &OperatingPoint,
    points: usize,
) -> ContactAnalysis {
    let plan = ContactPlan::new(pair, material, pinion, gear, op, points);
    let mut out = plan.empty();
    plan.analyse_into(
        pinion,
        gear,
        |_, t| pinion.wear().depth_at(t),
        |_, t| gear.wear().depth_at(t),
        |t1, t2| wear_pinion.depth_at(t1) + wear_gear.depth_at(t2),
        &mut out,
    );
    out
}

/// The parts of the quasi-static contact analysis that do not change with wear — mesh
/// positions, contact rolls, the flank points of both teeth ([`FlankPoint`]), radii of
/// curvature and rolling speeds — computed once, so a wear step only evaluates compliances,
/// shares the load and updates the Hertz values, into buffers it reuses.
#[derive(Debug, Clone)]
pub struct ContactPlan {
    n: usize,
    dtheta: f64,
    period: f64,
    kh: f64,
    e_star: f64,
    face_width: f64,
    normal_force: f64,
    pinion: Vec<FlankPoint>,
    gear: Vec<FlankPoint>,
    /// Kinematics of each engagement point (load fields zero).
    base: Vec<PairContact>,
    /// Nodes before A (earliest first) and after E (extended contact; empty without).
    before: Vec<ExtendedNode>,
    after: Vec<ExtendedNode>,
}

impl ContactPlan {
    /// The plan of `pair` at `points` mesh positions per period; `pinion` and `gear` give the
    /// slice tables the flank points are placed in (any wear: the places do not change).
    pub fn new(
        pair: &GearPair,
        material: &MaterialParams,
        pinion: &ToothModel,
        gear: &ToothModel,
        op: &OperatingPoint,
        points: usize,
    ) -> Self {
        let n = points.max(2);
        let period = pair.mesh_period();
        let dtheta = period / n as f64;
        let j_len = ((pair.contact_ratio * n as f64).ceil() as usize).max(1);
        let w1 = op.pinion_speed;
        let w2 = w1 * f64::from(pair.pinion.teeth) / f64::from(pair.gear.teeth);
        let (rb1, rb2) = (pair.pinion.base_radius, pair.gear.base_radius);
        let mut plan = Self {
            n,
            dtheta,
            period,
            kh: crate::stiffness::hertz_stiffness(
                material.youngs_modulus,
                material.poisson_ratio,
                pair.face_width,
            ),
            e_star: effective_modulus(material.youngs_modulus, material.poisson_ratio),
            face_width: pair.face_width,
            normal_force: op.normal_force,
            pinion: Vec::with_capacity(j_len),
            gear: Vec::with_capacity(j_len),
            base: Vec::with_capacity(j_len),
            before: Vec::new(),
            after: Vec::new(),
        };
        for j in 0..j_len {
            let theta = j as f64 * dtheta;
            let (t1, t2) = pair.rolls_at(theta);
            plan.pinion.push(pinion.flank_point(t1));
            plan.gear.push(gear.flank_point(t2));
            let (r1, r2) = (rb1 * t1, rb2 * t2);
            let (u1, u2) = (w1 * r1, w2 * r2);
            plan.base.push(PairContact {
                angle_rad: theta,
                roll_pinion: t1,
                roll_gear: t2,
                radius_pinion_m: r1,
                radius_gear_m: r2,
                rolling_speed_pinion: u1,
                rolling_speed_gear: u2,
                slide_to_roll: 2.0 * (u1 - u2) / (u1 + u2),
                entraining_speed: 0.5 * (u1 + u2),
                ..PairContact::default()
            });
        }
        plan
    }

    /// An analysis to fill with [`ContactPlan::analyse_into`].
    pub fn empty(&self) -> ContactAnalysis {
        ContactAnalysis {
            engagement: Vec::new(),
            angle_rad: Vec::new(),
            transmission_error_m: Vec::new(),
            tangent_stiffness_n_per_m: Vec::new(),
            effective_stiffness_n_per_m: Vec::new(),
            force_over_te_n_per_m: Vec::new(),
            loaded_pairs: Vec::new(),
            pairs_in_contact: Vec::new(),
            points: self.n,
            period_rad: self.period,
            normal_force: self.normal_force,
            extended: None,
        }
    }

    /// The plan with extended tooth contact (docs/model.md §4.1): nodes before the start of
    /// contact A and after its end E, each with the rigid separation g of the tip corner from
    /// the mating flank ([`super::extended::separation`]), as far as g stays below four times
    /// the deflection of the single pair at A under the plan's load (4·F/k_A: the dynamic
    /// deflection rarely reaches more) and the facing point on the flank's involute, and at
    /// most half a mesh period on each side (less where ε is so large that the extended
    /// engagement would exceed four mesh periods, the most pairs the dynamics track). `pinion` and `gear` as in [`ContactPlan::new`].
    pub fn with_extended_contact(
        mut self,
        pair: &GearPair,
        pinion: &ToothModel,
        gear: &ToothModel,
    ) -> Self {
        let j_len = self.base.len();
        if j_len == 0 || self.normal_force <= 0.0 {
            return self;
        }
        let k_a = 1.0
            / (1.0 / self.kh
                + pinion.compliance_at(&self.pinion[0], 0.0).total()
                + gear.compliance_at(&self.gear[0], 0.0).total());
        let cap = 4.0 * self.normal_force / k_a;
        // at most half a mesh period a side, and the whole engagement within the dynamics'
        // four pairs in contact (ε + both sides < 4)
        let room = ((4.0 - pair.contact_ratio) * 0.5 * self.n as f64)
            .floor()
            .max(0.0) as usize;
        let max_nodes = (self.n / 2).min(room.saturating_sub(1));
        let ratio = f64::from(pair.pinion.teeth) / f64::from(pair.gear.teeth);
        let (t1a, t2a) = (self.base[0].roll_pinion, self.base[0].roll_gear);
        let last = &self.base[j_len - 1];
        let (t1e, t2e) = (last.roll_pinion, last.roll_gear);
        // the theoretical node nearest to a pinion roll (nodes are T/N apart in t1 and
        // T/N·z1/z2 in t2)
        let node_of_t1 =
            |t1: f64| (((t1 - t1a) / self.dtheta).round().max(0.0) as usize).min(j_len - 1);
        let node_of_t2 = |t2: f64| {
            (((t2a - t2) / (self.dtheta * ratio)).round().max(0.0) as usize).min(j_len - 1)
        };
        let tip_gear = pair.gear.tip_roll();
        let tip_pinion = pair.pinion.tip_roll();
        for b in 1..=max_nodes {
            let theta = -(b as f64) * self.dtheta;
            let Some((g, t1)) = super::extended::separation(pair, theta) else {
                break;
            };
            if g > cap {
                break;
            }
            let t1 = t1.min(t1e);
            self.before.push(ExtendedNode {
                base: PairContact {
                    angle_rad: theta,
                    roll_pinion: t1,
                    roll_gear: tip_gear,
                    ..self.base[0]
                },
                pinion: pinion.flank_point(t1),
                gear: gear.flank_point(tip_gear),
                node_pinion: node_of_t1(t1),
                node_gear: 0,
                roll_pinion: t1,
                roll_gear: t2a,
                separation: g,
            });
        }
        self.before.reverse();
        for a in 0..max_nodes {
            let theta = (j_len + a) as f64 * self.dtheta;
            let Some((g, t2)) = super::extended::separation(pair, theta) else {
                break;
            };
            if g > cap {
                break;
            }
            let t2 = t2.min(t2a);
            self.after.push(ExtendedNode {
                base: PairContact {
                    angle_rad: theta,
                    roll_pinion: tip_pinion,
                    roll_gear: t2,
                    ..*last
                },
                pinion: pinion.flank_point(tip_pinion),
                gear: gear.flank_point(t2),
                node_pinion: j_len - 1,
                node_gear: node_of_t2(t2),
                roll_pinion: t1e,
                roll_gear: t2.max(t2e),
                separation: g,
            });
        }
        self
    }

    /// Nodes before A and after E (0, 0 without extended contact) [-].
    pub fn extended_nodes(&self) -> (usize, usize) {
        (self.before.len(), self.after.len())
    }

    /// The analysis with the teeth `pinion` and `gear`, written into `out` (its buffers
    /// reused). At engagement point j with rolls (t1, t2): `depth_pinion(j, t1)` and
    /// `depth_gear(j, t2)` are the wear depths that thin the teeth [m], `deviation(t1, t2)`
    /// the profile deviation e_j of the pair [m].
    pub fn analyse_into(
        &self,
        pinion: &ToothModel,
        gear: &ToothModel,
        depth_pinion: impl Fn(usize, f64) -> f64,
        depth_gear: impl Fn(usize, f64) -> f64,
        deviation: impl Fn(f64, f64) -> f64,
        out: &mut ContactAnalysis,
    ) {
        let n = self.n;
        let j_len = self.base.len();
        out.engagement.clear();
        out.engagement
            .extend(self.base.iter().enumerate().map(|(j, b)| {
                let (t1, t2) = (b.roll_pinion, b.roll_gear);
                let c = 1.0 / self.kh
                    + pinion
                        .compliance_at(&self.pinion[j], depth_pinion(j, t1))
                        .total()
                    + gear.compliance_at(&self.gear[j], depth_gear(j, t2)).total();
                PairContact {
                    stiffness_n_per_m: 1.0 / c,
                    deviation_m: deviation(t1, t2),
                    ..*b
                }
            }));
        let extended = !(self.before.is_empty() && self.after.is_empty());
        if extended {
            let node = |x: &ExtendedNode| {
                let c = 1.0 / self.kh
                    + pinion
                        .compliance_at(&x.pinion, depth_pinion(x.node_pinion, x.roll_pinion))
                        .total()
                    + gear
                        .compliance_at(&x.gear, depth_gear(x.node_gear, x.roll_gear))
                        .total();
                PairContact {
                    stiffness_n_per_m: 1.0 / c,
                    deviation_m: deviation(x.roll_pinion, x.roll_gear) + x.separation,
                    ..x.base
                }
            };
            let ext = out.extended.get_or_insert_with(ExtendedEngagement::default);
            ext.before.clear();
            ext.before.extend(self.before.iter().map(node));
            ext.after.clear();
            ext.after.extend(self.after.iter().map(node));
            ext.separation_before_m.clear();
            ext.separation_before_m
                .extend(self.before.iter().map(|x| x.separation));
            ext.separation_after_m.clear();
            ext.separation_after_m
                .extend(self.after.iter().map(|x| x.separation));
        } else {
            out.extended = None;
        }
        for v in [
            &mut out.transmission_error_m,
            &mut out.tangent_stiffness_n_per_m,
            &mut out.effective_stiffness_n_per_m,
            &mut out.force_over_te_n_per_m,
        ] {
            v.clear();
            v.resize(n, 0.0);
        }
        for v in [&mut out.loaded_pairs, &mut out.pairs_in_contact] {
            v.clear();
            v.resize(n, 0);
        }
        let eng = &mut out.engagement;
        let n_pre = self.before.len();
        let total = n_pre + j_len + self.after.len();
        // node J of the engagement extended both ways: before A, the path, after E
        let mut ext_nodes = out.extended.as_mut();
        let mut buf: Vec<(f64, f64)> = Vec::with_capacity(6);
        for i in 0..n {
            buf.clear();
            let first = if extended { (i + n_pre) % n } else { i };
            let mut jj = first;
            while jj < total {
                let c = pair_at(eng, ext_nodes.as_deref_mut(), n_pre, j_len, jj);
                buf.push((c.stiffness_n_per_m, c.deviation_m));
                jj += n;
            }
            let first_contact = buf.iter().map(|p| p.1).fold(f64::INFINITY, f64::min);
            let delta = solve_load_sharing(&mut buf, self.normal_force);
            out.transmission_error_m[i] = delta;
            out.force_over_te_n_per_m[i] = self.normal_force / delta;
            out.effective_stiffness_n_per_m[i] = self.normal_force / (delta - first_contact);
            let mut jj = first;
            while jj < total {
                if (n_pre..n_pre + j_len).contains(&jj) {
                    out.pairs_in_contact[i] += 1;
                }
                let c = pair_at(eng, ext_nodes.as_deref_mut(), n_pre, j_len, jj);
                c.force_n = (c.stiffness_n_per_m * (delta - c.deviation_m)).max(0.0);
                if c.force_n > 0.0 {
                    out.loaded_pairs[i] += 1;
                    out.tangent_stiffness_n_per_m[i] += c.stiffness_n_per_m;
                }
                let r_eq =
                    c.radius_pinion_m * c.radius_gear_m / (c.radius_pinion_m + c.radius_gear_m);
                let (a, p) = hertz_line_contact(c.force_n, r_eq, self.face_width, self.e_star);
                c.half_width_m = a;
                c.p_max_pa = p;
                let slip = (c.rolling_speed_pinion - c.rolling_speed_gear).abs();
                c.sliding_pinion_m = 2.0 * a * slip / c.rolling_speed_pinion;
                c.sliding_gear_m = 2.0 * a * slip / c.rolling_speed_gear;
                jj += n;
            }
        }
        out.angle_rad.clear();
        out.angle_rad.extend((0..n).map(|i| i as f64 * self.dtheta));
        out.points = n;
        out.period_rad = self.period;
        out.normal_force = self.normal_force;
    }
}

/// Node `jj` of the engagement extended both ways (`n_pre` nodes before A, the `j_len` of
/// the path, then those after E).
#[inline]
fn pair_at<'a>(
    eng: &'a mut [PairContact],
    ext: Option<&'a mut ExtendedEngagement>,
    n_pre: usize,
    j_len: usize,
    jj: usize,
) -> &'a mut PairContact {
    match ext {
        Some(x) if jj < n_pre => &mut x.before[jj],
        Some(x) if jj >= n_pre + j_len => &mut x.after[jj - n_pre - j_len],
        _ => &mut eng[jj - n_pre],
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn load_sharing_without_and_with_deviation() {
        // equal deviations: F_j ∝ k_j
        let d = solve_load_sharing(&mut [(2e8, 0.0), (1e8, 0.0)], 3000.0);
        assert!((d - 1e-5).abs() < 1e-18);
        // a deviation larger than the deflection: that pair carries nothing
        let d = solve_load_sharing(&mut [(2e8, 0.0), (1e8, 50e-6)], 3000.0);
        assert!((d - 1.5e-5).abs() < 1e-18);
        // a small deviation: both carry, F = Σ k_j(δ − e_j)
        let d = solve_load_sharing(&mut [(2e8, 0.0), (1e8, 3e-6)], 3000.0);
        let f = 2e8 * d + 1e8 * (d - 3e-6);
        assert!((f - 3000.0).abs() < 1e-9 && d > 3e-6);
    }
}
