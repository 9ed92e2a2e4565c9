//! Extended tooth contact: the separation of a pair outside its theoretical path of contact
//! (docs/model.md §4.1).
//!
//! Before the start of contact A the driven gear's tip corner approaches the pinion's flank,
//! after the end E the pinion's tip corner leaves the gear's flank. Under load the teeth in
//! contact deflect by δ, so a pair whose rigid separation g is smaller than δ already (still)
//! touches and carries k_j·(δ − e_j − g) (Munro, Morrish & Palmer 1999; Ma, Zeng, Feng & Wen
//! 2015–2016 "extended tooth contact").
//!
//! **The separation**, exactly for rigid involute teeth with sharp tip corners: the involutes of
//! one base circle (radius r_b) are parallel curves, a point P lies on the involute of
//! parameter ψ(P) = arg P − inv(arccos(r_b/|P|)) (angles about that gear's centre, in a frame
//! where both flanks' normals point along the line of action), and two such involutes are
//! r_b·Δψ apart along their common normal. Rotating the flank's gear by Δ moves its flank by
//! r_b·Δ along that normal, which is the change of the mesh deflection δ = r_b1θ_p − r_b2θ_g.
//! So the gap in the units of δ is g = r_b·(ψ_flank − ψ(P)) with P the mating tip corner:
//!
//! * before A (engagement angle θ < 0): P the gear's tip corner, the flank the pinion's, r_b1;
//! * after E (θ > εT): P the pinion's tip corner, the flank the gear's, r_b2 (the gap the
//!   gear's rotation closes; the pinion's closes it with the arm of that normal about O1,
//!   which differs from r_b1 by a factor 1 − O(g/ρ) — second order in the small gap).
//!
//! Both are zero at A and E and grow with the square of the roll distance s beyond them:
//! g ≈ ½ℓ²(1/ρ₁ + 1/ρ₂) with ℓ the corner's distance from the line of action (tested). The
//! extension ends where the flank point facing the corner leaves the flank's involute (its
//! roll below the flank's lowest involute point).

use crate::geometry::{GearPair, involute};

/// Which end of the path of contact.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PathEnd {
    /// Before the start of contact A: the gear's tip corner against the pinion's flank.
    Approach,
    /// After the end of contact E: the pinion's tip corner against the gear's flank.
    Recess,
}

/// The rigid separation of a pair at engagement angle `theta` [rad] (pinion rotation from the
/// start of contact A; < 0 before A, > εT after E): the gap in the units of the mesh
/// deflection δ [m], with the roll of the flank point facing the corner on the flank's own
/// involute (pinion roll before A, gear roll after E) [-]. `None` inside the path (0 ≤ θ ≤ εT)
/// and where the facing point is not on the flank's involute.
pub fn separation(pair: &GearPair, theta: f64) -> Option<(f64, f64)> {
    let rb1 = pair.pinion.base_radius;
    let rb2 = pair.gear.base_radius;
    let n1n2 = pair.loa.n1n2;
    let s = pair.loa.start + rb1 * theta;
    let end = if theta < 0.0 {
        PathEnd::Approach
    } else if s > pair.loa.end {
        PathEnd::Recess
    } else {
        return None;
    };
    // frame: O1 = (0, 0), line of action y = r_b1 from N1 = (0, r_b1) in +x, O2 = (n1n2, r_b1 + r_b2);
    // Q the line-of-action point the (extended) conjugate flanks pass through
    let o2 = [n1n2, rb1 + rb2];
    let q = [s, rb1];
    let psi = |p: [f64; 2], o: [f64; 2], rb: f64| {
        let (dx, dy) = (p[0] - o[0], p[1] - o[1]);
        let r = dx.hypot(dy);
        dy.atan2(dx) - involute((rb / r).min(1.0).acos())
    };
    let corner = |o: [f64; 2], rb: f64, ra: f64, psi_flank: f64| {
        let a = psi_flank + involute((rb / ra).min(1.0).acos());
        [o[0] + ra * a.cos(), o[1] + ra * a.sin()]
    };
    // the roll of the flank point facing P: P = T + L·d on the tangent to the flank's base
    // circle, the facing point at L − g along it
    let facing_roll = |p: [f64; 2], o: [f64; 2], rb: f64, g: f64| {
        let l = ((p[0] - o[0]).powi(2) + (p[1] - o[1]).powi(2) - rb * rb)
            .max(0.0)
            .sqrt();
        (l - g) / rb
    };
    let (g, roll, lowest) = match end {
        PathEnd::Approach => {
            let psi2 = psi(q, o2, rb2);
            let p = corner(o2, rb2, pair.gear.tip_radius, psi2);
            let g = rb1 * (psi(q, [0.0, 0.0], rb1) - psi(p, [0.0, 0.0], rb1));
            (
                g,
                facing_roll(p, [0.0, 0.0], rb1, g),
                pair.pinion.lowest_involute_roll(),
            )
        }
        PathEnd::Recess => {
            let psi1 = psi(q, [0.0, 0.0], rb1);
            let p = corner([0.0, 0.0], rb1, pair.pinion.tip_radius, psi1);
            let g = rb2 * (psi(q, o2, rb2) - psi(p, o2, rb2));
            (
                g,
                facing_roll(p, o2, rb2, g),
                pair.gear.lowest_involute_roll(),
            )
        }
    };
    (g.is_finite() && roll >= lowest).then_some((g.max(0.0), roll))
}

/// The end of the path an engagement angle lies beyond (None inside it).
pub fn path_end(pair: &GearPair, theta: f64) -> Option<PathEnd> {
    if theta < 0.0 {
        Some(PathEnd::Approach)
    } else if pair.loa.start + pair.pinion.base_radius * theta > pair.loa.end {
        Some(PathEnd::Recess)
    } else {
        None
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scenario::Scenario;

    fn pair(z1: u32, z2: u32, m: f64) -> GearPair {
        let mut s = Scenario::default();
        s.gear.teeth_pinion = z1;
        s.gear.teeth_gear = z2;
        s.gear.module = m;
        s.gear.pressure_angle_deg = 20.0;
        s.gear.profile_shift_pinion = 0.0;
        s.gear.profile_shift_gear = 0.0;
        GearPair::new(&s.gear)
    }

    #[test]
    fn zero_at_the_ends_and_none_inside() {
        let p = pair(20, 40, 2e-3);
        let theta_e = p.contact_ratio * p.mesh_period();
        assert!(separation(&p, 0.5 * theta_e).is_none());
        let (g, _) = separation(&p, -1e-9).unwrap();
        assert!(g < 1e-12, "{g}");
        let (g, _) = separation(&p, theta_e + 1e-9).unwrap();
        assert!(g < 1e-12, "{g}");
    }
}
