//! Wear that differs tooth by tooth where faults change the load (docs/model.md §17.1).
//!
//! References: the first step against the two-spring load sharing written out here and
//! Archard's increment per pass in line contact, Δh = k_w · p_max · 2a · |U₁ − U₂|/U with
//! p_max · 2a = 4F/(πW) (Hertz) — analytic, independent of the code's loop over the
//! hunting period; the pitch error's end state against the analytic limit of equal wear
//! rates (equal shares, so equal effective deviations of the pairs in double contact).

use gearwear_core::Scenario;
use gearwear_core::geometry::Member;
use gearwear_core::pipeline::{dynamics_options, simulate_state, validate};
use gearwear_core::scenario::{Fault, FaultGear, FaultKind};
use gearwear_core::stiffness::faults::fault_tables;
use gearwear_core::wear::{ToothWear, WearCheckpoint};

fn with_fault(kind: FaultKind, size: f64) -> Scenario {
    let mut s = Scenario::default();
    s.faults.push(Fault {
        gear: FaultGear::Pinion,
        tooth: 3,
        kind,
        size,
        ..Fault::default()
    });
    s
}

fn difference(cp: &WearCheckpoint, member: Member, tooth: u32) -> Option<&ToothWear> {
    cp.teeth
        .iter()
        .find(|t| t.member == member && t.tooth == tooth)
}

/// One wear step of 1000 revolutions from the unworn default pair with a crack of 0.5 h_c on
/// pinion tooth 3 (19/19 teeth: pinion tooth k always meets gear tooth k): the cracked pair's
/// share in double contact is F·f k_a/(f k_a + k_b) with its fault factor f, its neighbour
/// carries the rest, and each tooth's depth beyond the representative flank is Archard's
/// increment at that force minus the one at the representative share (relative 1e-9). In
/// single contact the pair carries F whatever its stiffness: no difference. Only the teeth of
/// cycles 2, 3 and 4 differ; the representative flank's own depth is Archard's increment at
/// the healthy share (the code's Hertz path, 1e-9).
#[test]
fn first_step_follows_the_two_springs_and_archard() {
    // the two springs of the theoretical path: no pair outside it (docs/model.md §4.1)
    let mut s = with_fault(FaultKind::Crack, 0.5);
    s.contact.extended = false;
    let v = validate(&s).unwrap();
    let revs = 1000.0;
    let r = v.wear_run(&[0.0, revs]).unwrap();
    let (cp0, cp1) = (&r.checkpoints[0], &r.checkpoints[1]);
    assert_eq!(cp1.steps, 1, "one step");
    let eng = &cp0.contact.engagement;
    let (n, j_len) = (cp0.contact.points, eng.len());
    let pair = v.pair();
    let f = &fault_tables(pair, &s, j_len, pair.mesh_period() / n as f64).unwrap()[0];
    assert_eq!((f.member, f.tooth), (Member::Pinion, 3));
    let force = cp0.contact.normal_force;
    let per_newton = s.wear.coefficient * 4.0 / (std::f64::consts::PI * s.gear.face_width) * revs;
    let dh_pinion = |j: usize, fj: f64| {
        let c = &eng[j];
        per_newton * fj * (c.rolling_speed_pinion - c.rolling_speed_gear).abs()
            / c.rolling_speed_pinion
    };
    let close = |a: f64, b: f64, what: &str| {
        assert!(
            (a - b).abs() <= 1e-9 * b.abs().max(1e-12),
            "{what}: {a:e} vs {b:e}"
        );
    };
    let d3 = difference(cp1, Member::Pinion, 3).expect("tooth 3 differs");
    let d2 = difference(cp1, Member::Pinion, 2).expect("tooth 2 differs");
    let mut checked = (0, 0);
    for j in 0..j_len {
        // the representative flank: Archard at the healthy share
        close(
            cp1.pinion.depth_m[j],
            dh_pinion(j, eng[j].force_n),
            "representative",
        );
        if j < n && j + n < j_len {
            // cycle 3's pair at j shares with cycle 2's at j + N
            let (ka, kb) = (
                eng[j].stiffness_n_per_m * f.stiffness_factor[j],
                eng[j + n].stiffness_n_per_m,
            );
            assert!(eng[j].deviation_m == 0.0 && eng[j + n].deviation_m == 0.0);
            let fa = force * ka / (ka + kb);
            close(
                d3.depth_difference_m[j],
                dh_pinion(j, fa) - dh_pinion(j, eng[j].force_n),
                "cracked",
            );
            close(
                d2.depth_difference_m[j + n],
                dh_pinion(j + n, force - fa) - dh_pinion(j + n, eng[j + n].force_n),
                "neighbour",
            );
            checked.0 += 1;
        } else if j >= j_len - n && j < n {
            let d = d3.depth_difference_m[j];
            assert!(
                d.abs() <= 1e-12 * dh_pinion(j, force),
                "single contact j = {j}: {d:e}"
            );
            checked.1 += 1;
        }
    }
    assert!(checked.0 > 100 && checked.1 > 50, "{checked:?}");
    // where the crack matters most (load near the tip) the cracked tooth wears less
    assert!(d3.depth_difference_m.iter().any(|&d| d < 0.0));
    let mut differing: Vec<(Member, u32)> = cp1.teeth.iter().map(|t| (t.member, t.tooth)).collect();
    differing.sort_by_key(|&(m, t)| (m == Member::Gear, t));
    let expect: Vec<(Member, u32)> = [Member::Pinion, Member::Gear]
        .into_iter()
        .flat_map(|m| [2, 3, 4].map(|t| (m, t)))
        .collect();
    assert_eq!(differing, expect);
}

/// The largest gap of effective deviation between the two pairs in double contact in the
/// cycles of pinion tooth 3 (proud by −`pitch`: it enters sharing with tooth 2, leaves
/// sharing with tooth 4), signed so that the unworn gap is +|pitch|: a negative value is an
/// overshoot (the proud tooth worn past its neighbours) [m].
fn pitch_gap(cp: &WearCheckpoint, pitch: f64) -> f64 {
    let n = cp.contact.points;
    let j_len = cp.contact.engagement.len();
    let d =
        |m: Member, k: u32, j: usize| difference(cp, m, k).map_or(0.0, |t| t.depth_difference_m[j]);
    let e = |k: u32, j: usize| {
        let p = if k == 3 { pitch } else { 0.0 };
        p + d(Member::Pinion, k, j) + d(Member::Gear, k, j)
    };
    // entering: tooth 2 (old, i + N) minus tooth 3 (new, i); leaving: 4 (new) minus 3 (old)
    (0..n)
        .filter(|&i| i + n < j_len)
        .flat_map(|i| [e(2, i + n) - e(3, i), e(4, i) - e(3, i + n)])
        .max_by(|a, b| a.abs().total_cmp(&b.abs()))
        .unwrap_or(0.0)
}

/// A pinion tooth 5 µm proud (pitch fault −5 µm: it meets its mate early) carries more of the
/// load in double contact and wears more there; the feedback drives the effective deviations
/// of the two pairs in double contact together — the analytic end state of equal wear rates —
/// to within 5 % of the error by 3·10⁶ revolutions (measured 0.4 %), the gap (signed: no
/// overshoot) shrinking at every checkpoint; in single contact the tooth carries F whatever
/// its deviation and wears as the representative flank.
#[test]
fn wear_evens_out_a_pitch_error_where_the_load_is_shared() {
    // single and double contact of the theoretical path (docs/model.md §4.1)
    let mut s = with_fault(FaultKind::Pitch, -5e-6);
    s.contact.extended = false;
    let v = validate(&s).unwrap();
    let r = v.wear_run(&[0.0, 1e5, 1e6, 3e6]).unwrap();
    let n = r.checkpoints[0].contact.points;
    let j_len = r.checkpoints[0].contact.engagement.len();
    let gaps: Vec<f64> = r
        .checkpoints
        .iter()
        .map(|cp| pitch_gap(cp, -5e-6))
        .collect();
    assert!((gaps[0] - 5e-6).abs() < 1e-15, "{gaps:?}");
    for w in gaps.windows(2) {
        assert!(w[1] < w[0] && w[1] >= 0.0, "the gap shrinks: {gaps:?}");
    }
    assert!(gaps[3] < 0.05 * 5e-6, "{gaps:?}");
    let last = r.checkpoints.last().unwrap();
    let d3 = difference(last, Member::Pinion, 3).unwrap();
    assert!(
        d3.extreme_m() > 2e-6,
        "tooth 3 worn more: {:e}",
        d3.extreme_m()
    );
    for j in (j_len - n)..n {
        assert!(
            d3.depth_difference_m[j].abs() < 1e-15,
            "single contact j = {j}"
        );
    }
}

/// Identical teeth keep one representative flank (no per-tooth rows), and a hunting period
/// too long to share out every step (101/103 teeth: 10 403 mesh cycles × 400 positions)
/// says so in a warning and wears the teeth alike instead of taking minutes a step.
#[test]
fn identical_teeth_and_long_hunting_periods_wear_alike() {
    let r = validate(&Scenario::default())
        .unwrap()
        .wear_run(&[0.0, 1e6])
        .unwrap();
    assert!(r.checkpoints.iter().all(|c| c.teeth.is_empty()));
    let mut s = with_fault(FaultKind::Pitch, 5e-6);
    s.gear.teeth_pinion = 101;
    s.gear.teeth_gear = 103;
    s.gear.module = 1e-3;
    let r = validate(&s).unwrap().wear_run(&[0.0, 1e5]).unwrap();
    let w = r
        .warnings
        .iter()
        .find(|w| w.kind == "per_tooth_wear")
        .expect("warning");
    assert!(w.message.contains("10403 mesh cycles"), "{}", w.message);
    assert!(r.checkpoints.iter().all(|c| c.teeth.is_empty()));
}

/// The differences enter the dynamics as per-tooth deviations: the proud tooth's cycle,
/// whose peak mesh force stands out above the other cycles' (the early, unshared contact of
/// the step), stands out by less than half as much once that tooth has worn in (measured
/// 747 N → 215 N at 3·10⁶ revolutions, against the same worn state with the teeth worn alike).
#[test]
fn worn_in_pitch_error_eases_its_cycle() {
    // the proud tooth's step is that of contact on the theoretical path alone: with extended
    // contact (docs/model.md §4.1) the proud tooth's cycle does not stand out at all
    // (measured −22 N against the median cycle), so there is nothing to wear in
    let mut s = with_fault(FaultKind::Pitch, -5e-6);
    s.contact.extended = false;
    let v = validate(&s).unwrap();
    let r = v.wear_run(&[3e6]).unwrap();
    let excess = |cp: &WearCheckpoint| {
        let st = simulate_state(&v, cp, &dynamics_options(&s, None, Some(400_000.0))).unwrap();
        let period = std::f64::consts::TAU / 19.0;
        let mut peak = [0.0f64; 19];
        for (t, f) in st
            .signals
            .pinion_angle_rad
            .iter()
            .zip(&st.signals.mesh_force_n)
        {
            let n = ((t / period).floor() as i64).rem_euclid(19) as usize;
            peak[n] = peak[n].max(*f);
        }
        let mut others: Vec<f64> = (0..19)
            .filter(|&n| !(2..=4).contains(&n))
            .map(|n| peak[n])
            .collect();
        others.sort_by(f64::total_cmp);
        peak[3] - others[others.len() / 2]
    };
    let worn = &r.checkpoints[0];
    assert!(!worn.teeth.is_empty());
    let mut alike = worn.clone();
    alike.teeth.clear();
    let (with, without) = (excess(worn), excess(&alike));
    assert!(without > 300.0, "the step stands out: {without}");
    assert!(with < 0.5 * without, "{with} vs {without}");
}

/// Over a hunting period longer than a revolution (the 17/38 preset: 646 mesh cycles, 38
/// pinion revolutions; gcd 1) each gear tooth meets each pinion tooth once: after one step
/// from the unworn state with a crack on pinion tooth 3, every gear tooth carries the same
/// difference, and it is the sum of the pinion teeth's differences at the same contact scaled
/// by the passes and the sliding — Δh_g(j) = Σ_k Δh_p,k(j) · (U₁/U₂)(j) / z₂ (relative 1e-9;
/// a pinion tooth passes every pinion revolution, a gear tooth meets a given pinion tooth
/// once in 38); the cracked tooth's own difference is the two-spring share's Archard increment
/// (1e-9), which fixes the absolute pass count.
#[test]
fn hunting_period_shares_out_the_passes() {
    let mut s = Scenario::preset("bgu-17-38").unwrap();
    // the pass relation of pairs on the theoretical path: outside it (docs/model.md §4.1) a
    // tip corner wears the facing flank and not itself
    s.contact.extended = false;
    s.faults.push(Fault {
        gear: FaultGear::Pinion,
        tooth: 3,
        kind: FaultKind::Crack,
        size: 0.5,
        ..Fault::default()
    });
    let v = validate(&s).unwrap();
    let r = v.wear_run(&[0.0, 100.0]).unwrap();
    let (cp0, cp1) = (&r.checkpoints[0], &r.checkpoints[1]);
    let eng = &cp0.contact.engagement;
    let p3 = difference(cp1, Member::Pinion, 3).unwrap();
    let g0 = difference(cp1, Member::Gear, 0).unwrap();
    let mut checked = 0;
    for tg in 0..38 {
        let g = difference(cp1, Member::Gear, tg).expect("every gear tooth");
        for j in 0..eng.len() {
            let (a, b) = (g.depth_difference_m[j], g0.depth_difference_m[j]);
            assert!((a - b).abs() <= 1e-9 * b.abs() + 1e-20, "gear {tg} j {j}");
        }
    }
    for (j, c) in eng.iter().enumerate() {
        let sum: f64 = (0..17)
            .filter_map(|k| difference(cp1, Member::Pinion, k))
            .map(|t| t.depth_difference_m[j])
            .sum();
        let expect = sum * c.rolling_speed_pinion / c.rolling_speed_gear / 38.0;
        let a = g0.depth_difference_m[j];
        assert!(
            (a - expect).abs() <= 1e-9 * expect.abs() + 1e-20,
            "j {j}: {a:e} vs {expect:e}"
        );
        if p3.depth_difference_m[j] != 0.0 {
            checked += 1;
        }
    }
    assert!(checked > 50, "{checked}");
    // and the absolute size (the passes per revolution, z₁/H × H/z₁ = 1): where the cracked
    // pair enters, sharing with its healthy predecessor at j + N, the two-spring share with
    // the deviations and Archard's increment over the 100 revolutions (relative 1e-9)
    let (n, j_len) = (cp0.contact.points, eng.len());
    let pair = v.pair();
    let f = &fault_tables(pair, &s, j_len, pair.mesh_period() / n as f64).unwrap()[0];
    let per_newton = s.wear.coefficient * 4.0 / (std::f64::consts::PI * s.gear.face_width);
    let mut shared = 0;
    for j in (0..n).filter(|&j| j + n < j_len) {
        let (a, b) = (&eng[j], &eng[j + n]);
        let (ka, kb) = (
            a.stiffness_n_per_m * f.stiffness_factor[j],
            b.stiffness_n_per_m,
        );
        let delta =
            (cp0.contact.normal_force + ka * a.deviation_m + kb * b.deviation_m) / (ka + kb);
        if delta <= a.deviation_m.max(b.deviation_m) {
            continue; // one pair alone carries: not the two-spring case
        }
        let fa = ka * (delta - a.deviation_m);
        let slip = (a.rolling_speed_pinion - a.rolling_speed_gear).abs();
        let expect = 100.0 * per_newton * (fa - a.force_n) * slip / a.rolling_speed_pinion;
        let got = p3.depth_difference_m[j];
        assert!(
            (got - expect).abs() <= 1e-9 * expect.abs() + 1e-20,
            "j {j}: {got:e} vs {expect:e}"
        );
        shared += 1;
    }
    assert!(shared > 50, "{shared}");
}

/// The wear life counts the deepest tooth: a chipped pinion tooth (0.3 of the addendum) leaves
/// its neighbour the whole load where the tip is missing, and that tooth reaches a 20 µm limit
/// well before identical teeth would; at the life its deepest point — representative depth
/// plus its own difference — is the limit.
#[test]
fn wear_life_counts_the_deepest_tooth() {
    let life = |s: &Scenario| {
        validate(s)
            .unwrap()
            .wear_life(&[0.0], 20e-6, 1e8)
            .unwrap()
            .life_revolutions
            .expect("a life")
    };
    let healthy = life(&Scenario::default());
    let chipped = with_fault(FaultKind::Chip, 0.3);
    let short = life(&chipped);
    assert!(short < 0.9 * healthy, "{short:e} vs {healthy:e}");
    let v = validate(&chipped).unwrap();
    let cp = &v.wear_run(&[short]).unwrap().checkpoints[0];
    let j_len = cp.pinion.depth_m.len();
    let deepest = cp
        .teeth
        .iter()
        .flat_map(|t| {
            t.depth_difference_m
                .iter()
                .enumerate()
                .map(move |(j, d)| match t.member {
                    Member::Pinion => cp.pinion.depth_m[j] + d,
                    Member::Gear => cp.gear.depth_m[j_len - 1 - j] + d,
                })
        })
        .fold(0.0, f64::max);
    // the life is interpolated within a step of at most 0.5 µm
    assert!((deepest - 20e-6).abs() < 0.5e-6, "{deepest:e}");
}

/// The deep-wear warning (10 % of the half-thickness at the pitch circle) watches the deepest
/// tooth: a gear tooth 1 mm proud carries the whole load wherever it shares, and by 8·10⁶
/// revolutions its mate is worn past the bound (measured 314 µm against 251 µm) while the
/// representative flank (58 µm) and identical teeth stay below it.
#[test]
fn the_deep_wear_warning_watches_the_deepest_tooth() {
    let mut s = Scenario::default();
    s.faults.push(Fault {
        gear: FaultGear::Gear,
        tooth: 18,
        kind: FaultKind::Pitch,
        size: -1e-3,
        ..Fault::default()
    });
    let deep = |s: &Scenario| {
        let r = validate(s).unwrap().wear_run(&[0.0, 8e6]).unwrap();
        r.warnings.iter().any(|w| w.kind == "deep_wear")
    };
    assert!(deep(&s));
    assert!(!deep(&Scenario::default()));
}

/// A stiff feedback — a wear coefficient 200 times the default under a light load (0.5 N·m),
/// where steps sized by the depth increment and the revolution limit alone are far longer than
/// the differences' own decay time (without the 1/λ bound the gap stalls and chatters at
/// 0.37–0.43 µm, 8 % of the error, from 10⁶ revolutions on) — still evens out the 5 µm pitch
/// error: the signed gap never grows and never turns negative (to round-off, 1e-15 m), and is
/// below 1 % of the error by 10⁶ revolutions (measured 3·10⁻²¹ m).
#[test]
fn a_stiff_feedback_does_not_overshoot() {
    let mut s = with_fault(FaultKind::Pitch, -5e-6);
    // the two-spring end state (equal deviations of the pairs in double contact) is that of
    // the theoretical path; with extended contact (docs/model.md §4.1) the corner's sweep of
    // the facing flank shifts it by 4·10⁻⁴ of the error (measured −1.9 nm)
    s.contact.extended = false;
    s.wear.coefficient *= 200.0;
    s.operating.pinion_torque = 0.5;
    let v = validate(&s).unwrap();
    let r = v.wear_run(&[0.0, 1e4, 1e5, 1e6]).unwrap();
    let gaps: Vec<f64> = r
        .checkpoints
        .iter()
        .map(|cp| pitch_gap(cp, -5e-6))
        .collect();
    let round_off = 1e-15;
    for w in gaps.windows(2) {
        assert!(w[1] <= w[0] + round_off && w[1] >= -round_off, "{gaps:?}");
    }
    assert!(gaps[3].abs() < 0.01 * 5e-6, "{gaps:?}");
}

/// Under dynamic-load wear a chipped tooth's mate still wears nothing where the tip is
/// missing (the tooth's force there is zero, not the dynamic representative force minus the
/// quasi-static one): its depth, representative plus difference, stays at zero (1e-12 of the
/// deepest point) at every node where the chip leaves the pair out of contact.
#[test]
fn dynamic_loads_keep_a_chipped_tip_unworn() {
    let mut s = with_fault(FaultKind::Chip, 0.3);
    s.modification.tip_relief_amount = validate(&s).unwrap().design_tip_relief_m();
    s.operating.speed_rpm = 15_400.0;
    s.wear.load_model = gearwear_core::scenario::WearLoadModel::Dynamic;
    let v = validate(&s).unwrap();
    let cp = v.wear_run(&[0.0, 5e5]).unwrap().checkpoints.remove(1);
    let j_len = cp.contact.engagement.len();
    let pair = v.pair();
    let dtheta = pair.mesh_period() / cp.contact.points as f64;
    let f = &fault_tables(pair, &s, j_len, dtheta).unwrap()[0];
    let mate = difference(&cp, Member::Gear, 3).expect("the chipped tooth's mate differs");
    let deepest = cp.deepest(Member::Gear).0;
    let mut out_of_contact = 0;
    for j in 0..j_len {
        if f.stiffness_factor[j] == 0.0 {
            let h = cp.gear.depth_m[j_len - 1 - j] + mate.depth_difference_m[j];
            assert!(h.abs() < 1e-12 * deepest, "node {j}: {h:e}");
            out_of_contact += 1;
        }
    }
    assert!(out_of_contact > 10, "{out_of_contact}");
}

/// A duty-cycle block's worn state for its dynamics is analysed at the block's own load, also
/// right after a checkpoint (where the step records instead of analysing the blocks).
#[test]
fn a_blocks_snapshot_is_at_its_own_load() {
    use gearwear_core::scenario::DutyBlock;
    use gearwear_core::wear::WearSimulation;
    let mut s = Scenario::default();
    let block = |t: f64| DutyBlock {
        pinion_torque: t,
        speed_rpm: 1500.0,
        fraction: 0.5,
    };
    s.wear.duty_cycle = vec![block(30.0), block(120.0)];
    let v = validate(&s).unwrap();
    let mut sim = WearSimulation::new(v.pair(), &s, &[0.0, 1e5]).unwrap();
    sim.step().unwrap(); // records the checkpoint at 0
    let rb = v.pair().pinion.base_radius;
    for (b, t) in [(0, 30.0), (1, 120.0)] {
        let f = sim.snapshot_at_block(b).contact.normal_force;
        assert!((f - t / rb).abs() < 1e-9 * f, "block {b}: {f} N");
    }
    let f = sim.snapshot().contact.normal_force;
    assert!((f - 60.0 / rb).abs() < 1e-9 * f, "operating point: {f} N");
}

/// The wear CSV lists, after the representative flanks, every differing tooth's own depth at
/// the same flank points: representative plus difference (the gear's differences turned from
/// engagement order to its flank's root-to-tip order), and its deepest row is the
/// checkpoint's deepest tooth.
#[test]
fn the_wear_csv_lists_the_teeth_that_differ() {
    let s = with_fault(FaultKind::Pitch, -5e-6);
    let cp = validate(&s)
        .unwrap()
        .wear_run(&[1e6])
        .unwrap()
        .checkpoints
        .remove(0);
    let csv = gearwear_core::io::export::wear_csv(&cp);
    let mut lines = csv.lines().skip(1);
    assert_eq!(
        lines.next(),
        Some("flank,roll_parameter,radius_m,depth_m,tooth")
    );
    let rows: Vec<Vec<&str>> = lines.map(|l| l.split(',').collect()).collect();
    let n = cp.pinion.depth_m.len();
    assert_eq!(rows.len(), 2 * n + cp.teeth.len() * n);
    for (member, name) in [(Member::Pinion, "pinion"), (Member::Gear, "gear")] {
        let deepest_row = rows
            .iter()
            .filter(|r| r[0] == name && r[4] != "all")
            .map(|r| (r[3].parse::<f64>().unwrap(), r[4].parse::<u32>().unwrap()))
            .fold((0.0, 0), |a, b| if b.0 > a.0 { b } else { a });
        let (h, tooth) = cp.deepest(member);
        assert_eq!(Some(deepest_row.1), tooth, "{name}");
        assert!(
            (deepest_row.0 - h).abs() <= 1e-12 * h,
            "{name}: {} vs {h}",
            deepest_row.0
        );
    }
}
