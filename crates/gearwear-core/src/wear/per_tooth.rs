//! Wear that differs tooth by tooth where faults and pitch errors change the load
//! (docs/model.md §17.1).
//!
//! The representative flank of [`super::WearSimulation`] wears under the healthy teeth's
//! quasi-static load sharing. A tooth with a fault (its pair stiffness scaled by the fault's
//! factor, its deviation moved by a pitch error, [`ToothFault`]) carries a different share of
//! the load in double contact, and so wears at a different rate. Here every tooth k of each
//! gear keeps its own depth difference d_k(j) from the representative flank, at each
//! engagement node j, and per wear step:
//!
//! 1. over the hunting period (H = lcm(z₁, z₂) mesh cycles; the pair of cycle n has pinion
//!    tooth n mod z₁ and gear tooth n mod z₂, the pair at engagement node i + mN at mesh
//!    position i of cycle n entered in cycle n − m — as in the dynamics), the quasi-static
//!    load sharing of docs/model.md §4 with each pair's stiffness k_j·f_p·f_g and deviation
//!    e_j + e_p + e_g + d_p + d_g;
//! 2. Archard's increment per pass in line contact is linear in the pair force:
//!    p_max · 2a = 4F/(πW) (Hertz, §5.1), so Δh = k_w · c_p · 4F/(πW) · |U₁ − U₂|/U
//!    (c_p = 1 for p_max, π/4 for the mean pressure), and each tooth's difference grows by
//!    that increment at its own force minus the one at the representative force, summed
//!    over its passes in the hunting period and divided by the H/z₁ pinion revolutions the
//!    period lasts;
//! 3. the differences enter the next step's sharing as deviations (a tooth that has worn
//!    more carries less: the feedback that evens out a pitch error), and the dynamics as
//!    further per-tooth deviations.
//!
//! The differences act as deviations only: the beam stiffness of every tooth is thinned by
//! the representative depth. Under dynamic-load wear the representative flank takes the
//! dynamic forces, and each tooth the dynamic force scaled by its quasi-static share over the
//! representative one. The explicit step stays below 1/λ of the feedback (a difference decays
//! at most at λ = k_w c_p (4/(πW)) k_j |U₁ − U₂| (1/U₁ + (z₁/z₂)/U₂) per revolution).

use crate::contact::PairContact;
use crate::geometry::{GearPair, Member};
use crate::stiffness::faults::ToothFault;

/// Largest number of load-sharing solutions per wear step (hunting-period mesh cycles × mesh
/// positions × duty-cycle blocks): beyond it the teeth wear alike, with a warning (bounds the
/// time of one step).
pub const MAX_SOLUTIONS_PER_STEP: usize = 4_000_000;

/// The wear depth of one tooth beyond the representative flank's [m], at the engagement
/// nodes of the contact grid (node j: the tooth's flank point in contact at engagement angle
/// j·T/N; for the gear this runs from its tip down, the reverse of its flank tables).
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct ToothWear {
    /// The gear of the tooth.
    pub member: Member,
    /// Tooth number, 0-based [-].
    pub tooth: u32,
    /// Depth difference per engagement node [m] (positive: worn more than the
    /// representative flank).
    pub depth_difference_m: Vec<f64>,
}

impl ToothWear {
    /// The largest difference in magnitude, with its sign [m].
    pub fn extreme_m(&self) -> f64 {
        self.depth_difference_m
            .iter()
            .copied()
            .fold(0.0, |m: f64, d| if d.abs() > m.abs() { d } else { m })
    }
}

/// Per-tooth state of a wear run with teeth that differ.
#[derive(Debug, Clone)]
pub(crate) struct PerTooth {
    teeth: [usize; 2],
    /// Mesh cycles of the hunting period H [-].
    cycles: usize,
    /// Mesh positions per period N [-].
    points: usize,
    /// Per gear (0 pinion, 1 gear), per tooth, per node: stiffness factor, deviation [m].
    factor: [Vec<Vec<f64>>; 2],
    deviation: [Vec<Vec<f64>>; 2],
    /// Per gear, per tooth, per node: depth difference [m] and its rate [m/rev].
    pub(crate) difference: [Vec<Vec<f64>>; 2],
    rate: [Vec<Vec<f64>>; 2],
    /// Largest decay rate of a difference under its own feedback this step, λ [1/rev]: the
    /// explicit Euler step stays below 1/λ (no oscillation).
    lambda: f64,
    /// Buffers of one position: the pairs able to carry (k, e), and every pair in contact
    /// (node, pinion tooth, gear tooth, k, e).
    buf: Vec<(f64, f64)>,
    slots: Vec<(usize, usize, usize, f64, f64)>,
    /// The pairs outside the path at one position (before A?, node, pinion tooth, gear
    /// tooth, representative force [N]) and their (k, e).
    outside: Vec<(bool, usize, usize, usize, f64)>,
    outside_ke: Vec<(f64, f64)>,
}

/// Linear interpolation weights from points at rolls `facing` (any order) onto the nodes at
/// `rolls`: (node, lower point, upper point, weight of the upper) for every node at or above
/// `from` and below the highest facing roll [-]; nodes between `from` (the path's end, where
/// the sweep starts) and the lowest facing roll take the lowest point's value.
pub(crate) fn sweep_weights(
    facing: &[f64],
    rolls: &[f64],
    from: f64,
) -> Vec<(usize, usize, usize, f64)> {
    let mut order: Vec<usize> = (0..facing.len()).collect();
    order.sort_by(|&a, &b| facing[a].total_cmp(&facing[b]));
    let mut out = Vec::new();
    let Some(&first) = order.first() else {
        return out;
    };
    for (j, &t) in rolls.iter().enumerate() {
        let i = order.partition_point(|&k| facing[k] <= t);
        if i == 0 {
            if t >= from {
                out.push((j, first, first, 0.0));
            }
            continue;
        }
        if i == order.len() {
            continue;
        }
        let (lo, hi) = (order[i - 1], order[i]);
        let (a, b) = (facing[lo], facing[hi]);
        let w = if b > a { (t - a) / (b - a) } else { 0.0 };
        out.push((j, lo, hi, w));
    }
    out
}

/// The largest `per_tooth[g][k][j] + common[g][j]` over both gears, every tooth k and
/// engagement node j (at least 0), with `common` the representative values in the flank
/// tables' order — the pinion's the engagement order, the gear's its reverse.
fn largest_sum(per_tooth: &[Vec<Vec<f64>>; 2], common: [&[f64]; 2]) -> f64 {
    let mut max: f64 = 0.0;
    for row in &per_tooth[0] {
        for (d, c) in row.iter().zip(common[0]) {
            max = max.max(d + c);
        }
    }
    for row in &per_tooth[1] {
        for (d, c) in row.iter().zip(common[1].iter().rev()) {
            max = max.max(d + c);
        }
    }
    max
}

impl PerTooth {
    /// The per-tooth state for `faults` (one row a tooth, as [`fault_tables`] gives them;
    /// none: `Ok(None)`) of `pair` on `nodes` engagement nodes with `points` positions a mesh
    /// period and `blocks` load cases a step (duty-cycle blocks; 0 counts as 1); `Err` with the
    /// number of solutions a step would take when it exceeds [`MAX_SOLUTIONS_PER_STEP`].
    ///
    /// [`fault_tables`]: crate::stiffness::faults::fault_tables
    pub(crate) fn new(
        faults: &[ToothFault],
        pair: &GearPair,
        points: usize,
        nodes: usize,
        blocks: usize,
    ) -> Result<Option<Self>, usize> {
        let cycles = pair.hunting_cycles() as usize;
        if faults.is_empty() || cycles == 0 {
            return Ok(None);
        }
        let z = [pair.pinion.teeth as usize, pair.gear.teeth as usize];
        let work = cycles.saturating_mul(points).saturating_mul(blocks.max(1));
        if work > MAX_SOLUTIONS_PER_STEP {
            return Err(work);
        }
        let table = |value: f64| -> [Vec<Vec<f64>>; 2] {
            [
                vec![vec![value; nodes]; z[0]],
                vec![vec![value; nodes]; z[1]],
            ]
        };
        let mut s = Self {
            teeth: z,
            cycles,
            points,
            factor: table(1.0),
            deviation: table(0.0),
            difference: table(0.0),
            rate: table(0.0),
            lambda: 0.0,
            buf: Vec::with_capacity(4),
            slots: Vec::with_capacity(4),
            outside: Vec::with_capacity(4),
            outside_ke: Vec::with_capacity(4),
        };
        for f in faults {
            debug_assert_eq!(
                f.stiffness_factor.len(),
                nodes,
                "fault rows on the wear grid"
            );
            let g = match f.member {
                Member::Pinion => 0,
                Member::Gear => 1,
            };
            let k = f.tooth as usize;
            if k < z[g] {
                s.factor[g][k].clone_from(&f.stiffness_factor);
                s.deviation[g][k].clone_from(&f.deviation_m);
            }
        }
        Ok(Some(s))
    }

    /// Clears the rates before a step's blocks are added.
    pub(crate) fn clear_rates(&mut self) {
        for g in &mut self.rate {
            for row in g {
                row.iter_mut().for_each(|r| *r = 0.0);
            }
        }
        self.lambda = 0.0;
    }

    /// Adds `share` × the rates of the difference [m per pinion revolution] under the
    /// representative contact `eng` (engagement nodes, with its pair stiffness, deviation,
    /// force, rolling speeds) at total normal load `force` [N]; `per_newton` = k_w c_p
    /// 4/(πW) [m/N] (step 2 of the module docs). With `dynamic` (dynamic-load wear: the
    /// representative pair force per node [N]) a tooth carries the dynamic force scaled by
    /// its quasi-static share over the representative one, and its difference is taken from
    /// the dynamic representative force.
    pub(crate) fn add_rates(
        &mut self,
        eng: &[PairContact],
        ext: Option<&crate::contact::ExtendedEngagement>,
        force: f64,
        per_newton: f64,
        share: f64,
        dynamic: Option<&[f64]>,
    ) {
        let (n, j_len) = (self.points, eng.len());
        if force <= 0.0 || n == 0 {
            return;
        }
        let z = self.teeth;
        // each tooth's passes over the H/z₁ pinion revolutions of the period
        let per_rev = share * z[0] as f64 / self.cycles as f64;
        // the feedback's decay rate at node j: a pair's force falls by at most k_j per metre
        // of its own deviation, which wears at per_newton·slip·(1/U₁ + (z₁/z₂)/U₂) per newton
        // and revolution (the pinion tooth passes once a revolution, the gear tooth z₁/z₂ times)
        let gear_passes = z[0] as f64 / z[1] as f64;
        let mut lambda: f64 = 0.0;
        for (j, c) in eng.iter().enumerate() {
            let scale = match dynamic {
                Some(fd) if c.force_n > 0.0 => (fd[j] / c.force_n).max(1.0),
                _ => 1.0,
            };
            let slip = (c.rolling_speed_pinion - c.rolling_speed_gear).abs();
            lambda = lambda.max(
                scale
                    * per_newton
                    * c.stiffness_n_per_m
                    * slip
                    * (1.0 / c.rolling_speed_pinion + gear_passes / c.rolling_speed_gear),
            );
        }
        // a node outside the path: depth per pass per_newton·F on the facing flank (§4.1)
        for c in ext
            .into_iter()
            .flat_map(|x| x.before.iter().chain(&x.after))
        {
            lambda = lambda.max(per_newton * c.stiffness_n_per_m);
        }
        self.lambda += share * lambda;
        // the flank nodes the tip corners sweep outside the path: before A the pinion's
        // (facing rolls of the nodes before A), after E the gear's (docs/model.md §4.1)
        let (nb, na) = ext.map_or((0, 0), |x| (x.before.len(), x.after.len()));
        let sweeps = ext.map(|x| {
            let facing_p: Vec<f64> = x.before.iter().map(|p| p.roll_pinion).collect();
            let facing_g: Vec<f64> = x.after.iter().map(|p| p.roll_gear).collect();
            let rp: Vec<f64> = eng.iter().map(|c| c.roll_pinion).collect();
            let rg: Vec<f64> = eng.iter().map(|c| c.roll_gear).collect();
            // from the path's ends, A on the pinion and E on the gear
            let (from_p, from_g) = (rp[0] - 1e-12, rg[rg.len() - 1] - 1e-12);
            (
                sweep_weights(&facing_p, &rp, from_p),
                sweep_weights(&facing_g, &rg, from_g),
            )
        });
        let (mut d_before, mut d_after, mut tooth_after) =
            (vec![0.0; nb], vec![0.0; na], vec![0usize; na]);
        for cycle in 0..self.cycles {
            // the pair entering next cycle: the one before A at every position of this cycle
            let ahead = (cycle + 1) % self.cycles;
            let tp_ahead = ahead % z[0];
            d_before.iter_mut().for_each(|d| *d = 0.0);
            d_after.iter_mut().for_each(|d| *d = 0.0);
            for i in 0..n.min(j_len) {
                // the pairs in contact at position i: node i + mN entered m cycles ago
                self.slots.clear();
                self.buf.clear();
                for (m, j) in (i..j_len).step_by(n).enumerate() {
                    let c = (cycle + self.cycles - m % self.cycles) % self.cycles;
                    let (tp, tg) = (c % z[0], c % z[1]);
                    let k =
                        eng[j].stiffness_n_per_m * self.factor[0][tp][j] * self.factor[1][tg][j];
                    let e = eng[j].deviation_m
                        + self.deviation[0][tp][j]
                        + self.deviation[1][tg][j]
                        + self.difference[0][tp][j]
                        + self.difference[1][tg][j];
                    self.slots.push((j, tp, tg, k, e));
                    if k > 0.0 {
                        self.buf.push((k, e));
                    }
                }
                // pairs outside the path (extended contact, docs/model.md §4.1) share the
                // load with the faults and differences of their end node
                self.outside.clear();
                if let Some(x) = ext {
                    let n_pre = x.before.len();
                    if n - i <= n_pre {
                        let a = n_pre - (n - i);
                        self.outside
                            .push((true, a, tp_ahead, ahead % z[1], x.before[a].force_n));
                    }
                    let mut jj = i;
                    while jj < j_len + x.after.len() {
                        if jj >= j_len {
                            let m = jj / n;
                            let c = (cycle + self.cycles - m % self.cycles) % self.cycles;
                            let a = jj - j_len;
                            self.outside
                                .push((false, a, c % z[0], c % z[1], x.after[a].force_n));
                        }
                        jj += n;
                    }
                    for o in &self.outside {
                        let (node, j) = if o.0 {
                            (&x.before[o.1], 0)
                        } else {
                            (&x.after[o.1], j_len - 1)
                        };
                        let (tp, tg) = (o.2, o.3);
                        let k =
                            node.stiffness_n_per_m * self.factor[0][tp][j] * self.factor[1][tg][j];
                        let e = node.deviation_m
                            + self.deviation[0][tp][j]
                            + self.deviation[1][tg][j]
                            + self.difference[0][tp][j]
                            + self.difference[1][tg][j];
                        if k > 0.0 {
                            self.buf.push((k, e));
                        }
                        // keep (k, e) for the force once δ is known
                        self.outside_ke.push((k, e));
                    }
                }
                // no pair able to carry (a chipped tip in single contact): no force
                let delta = (!self.buf.is_empty())
                    .then(|| crate::contact::solve_load_sharing(&mut self.buf, force));
                for (o, &(k, e)) in self.outside.iter().zip(&self.outside_ke) {
                    let f = match delta {
                        Some(d) if k > 0.0 => (k * (d - e)).max(0.0),
                        _ => 0.0,
                    };
                    // the difference the corner's sweep makes on the facing flank
                    if o.0 {
                        d_before[o.1] = f - o.4;
                    } else {
                        d_after[o.1] = f - o.4;
                        tooth_after[o.1] = o.3;
                    }
                }
                self.outside_ke.clear();
                for &(j, tp, tg, k, e) in &self.slots {
                    let f = match delta {
                        Some(d) if k > 0.0 => (k * (d - e)).max(0.0),
                        _ => 0.0,
                    };
                    let c = &eng[j];
                    // the tooth's force and the representative one it differs from
                    let (f, reference) = match dynamic {
                        None => (f, c.force_n),
                        Some(fd) if k <= 0.0 => (0.0, fd[j]),
                        Some(fd) if c.force_n > 0.0 => (f * fd[j] / c.force_n, fd[j]),
                        // statically unloaded there: the dynamic force plus its own share
                        Some(fd) => (fd[j] + f, fd[j]),
                    };
                    let dh = per_rev
                        * per_newton
                        * (f - reference)
                        * (c.rolling_speed_pinion - c.rolling_speed_gear).abs();
                    self.rate[0][tp][j] += dh / c.rolling_speed_pinion;
                    self.rate[1][tg][j] += dh / c.rolling_speed_gear;
                }
            }
            // a corner's sweep slides each facing flank point over by the band 2a_h: depth
            // per pass k·p·2a_h = per_newton·F, the pinion's under the pair entering next,
            // the gear's under the pair of each node after E
            if let Some((sb, sa)) = &sweeps {
                let c = per_rev * per_newton;
                for &(j, lo, hi, w) in sb {
                    self.rate[0][tp_ahead][j] += c * ((1.0 - w) * d_before[lo] + w * d_before[hi]);
                }
                for &(j, lo, hi, w) in sa {
                    self.rate[1][tooth_after[lo]][j] += c * (1.0 - w) * d_after[lo];
                    self.rate[1][tooth_after[hi]][j] += c * w * d_after[hi];
                }
            }
        }
    }

    /// The longest explicit Euler step the differences' feedback allows without oscillating,
    /// 1/λ [pinion revolutions] (infinite before any rate is added).
    pub(crate) fn stable_step(&self) -> f64 {
        if self.lambda > 0.0 {
            1.0 / self.lambda
        } else {
            f64::INFINITY
        }
    }

    /// The largest wear rate of any tooth, its representative rate `common` (per gear, in the
    /// flank tables' order) plus its difference rate [m/rev].
    pub(crate) fn max_rate(&self, common: [&[f64]; 2]) -> f64 {
        largest_sum(&self.rate, common)
    }

    /// The deepest point of any tooth, its representative depth `common` (per gear, in the
    /// flank tables' order) plus its difference [m].
    pub(crate) fn max_depth(&self, common: [&[f64]; 2]) -> f64 {
        largest_sum(&self.difference, common)
    }

    /// Advances the differences by `dn` pinion revolutions at the present rates.
    pub(crate) fn advance(&mut self, dn: f64) {
        for g in 0..2 {
            for (d, r) in self.difference[g].iter_mut().zip(&self.rate[g]) {
                for (a, b) in d.iter_mut().zip(r) {
                    *a += dn * b;
                }
            }
        }
    }

    /// The teeth whose depth differs from the representative flank's.
    pub(crate) fn differences(&self) -> Vec<ToothWear> {
        let mut out = Vec::new();
        for (g, member) in [(0, Member::Pinion), (1, Member::Gear)] {
            for (k, d) in self.difference[g].iter().enumerate() {
                if d.iter().any(|&x| x != 0.0) {
                    out.push(ToothWear {
                        member,
                        tooth: k as u32,
                        depth_difference_m: d.clone(),
                    });
                }
            }
        }
        out
    }
}
