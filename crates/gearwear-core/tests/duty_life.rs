//! Duty cycles and wear life (docs/model.md §18).

use gearwear_core::Scenario;
use gearwear_core::pipeline::validate;
use gearwear_core::scenario::DutyBlock;

fn depths(s: &Scenario, revs: &[f64]) -> Vec<Vec<f64>> {
    let r = validate(s).unwrap().wear_run(revs).unwrap();
    r.checkpoints
        .iter()
        .map(|c| {
            c.pinion
                .depth_m
                .iter()
                .chain(&c.gear.depth_m)
                .copied()
                .collect()
        })
        .collect()
}

fn block(torque: f64, fraction: f64) -> DutyBlock {
    DutyBlock {
        pinion_torque: torque,
        speed_rpm: 1500.0,
        fraction,
    }
}

/// A duty cycle of one block at the operating point gives the plain run, bit for bit.
#[test]
fn one_block_equals_the_plain_run() {
    let plain = Scenario::default();
    let mut one = Scenario::default();
    one.wear.duty_cycle = vec![block(plain.operating.pinion_torque, 1.0)];
    let revs = [0.0, 5e5, 1e6];
    assert_eq!(depths(&plain, &revs), depths(&one, &revs));
}

/// Half the revolutions at 30 N·m and half at 120 N·m: in the early, linear phase (before the
/// worn profile moves load between the pairs) Archard's depth is the blend of the two loads'
/// depths within 2 %, and at every flank point it lies between them.
#[test]
fn a_two_load_cycle_blends_its_blocks() {
    let revs = [0.0, 1e5];
    let at = |t: f64| {
        let mut s = Scenario::default();
        s.operating.pinion_torque = t;
        depths(&s, &revs)[1].clone()
    };
    let (lo, hi) = (at(30.0), at(120.0));
    let mut mix = Scenario::default();
    mix.wear.duty_cycle = vec![block(30.0, 0.5), block(120.0, 0.5)];
    let m = depths(&mix, &revs)[1].clone();
    let max = hi.iter().fold(0.0f64, |a, &b| a.max(b));
    for ((a, b), c) in lo.iter().zip(&hi).zip(&m) {
        let blend = 0.5 * (a + b);
        assert!((c - blend).abs() <= 0.02 * max, "{c} vs blend {blend}");
        assert!(*c >= a.min(*b) - 1e-12 * max && *c <= a.max(*b) + 1e-12 * max);
    }
}

/// Fractions that do not add to 1 are refused naming the duty cycle.
#[test]
fn fractions_must_add_to_one() {
    let mut s = Scenario::default();
    s.wear.duty_cycle = vec![block(30.0, 0.5), block(120.0, 0.4)];
    let e = validate(&s).unwrap_err().to_string();
    assert!(e.contains("wear.duty_cycle"), "{e}");
    s.wear.duty_cycle = vec![block(-3.0, 1.0)];
    let e = validate(&s).unwrap_err().to_string();
    assert!(e.contains("wear.duty_cycle[0].pinion_torque"), "{e}");
}

/// The life to a depth limit matches the depth trend of a run's checkpoints interpolated
/// linearly to that depth (within 1 %: the trend is smooth on the checkpoint spacing), and
/// barely depends on the checkpoints recorded on the way (they cut the adaptive steps).
#[test]
fn life_matches_the_interpolated_checkpoint_trend() {
    let s = Scenario::default();
    let v = validate(&s).unwrap();
    let revs: Vec<f64> = (0..=12).map(|i| f64::from(i) * 2.5e5).collect();
    let run = v.wear_run(&revs).unwrap();
    let limit = 20e-6;
    let depth: Vec<f64> = run.checkpoints.iter().map(|c| c.deepest_m()).collect();
    let k = depth
        .iter()
        .position(|&d| d >= limit)
        .expect("limit reached within 3e6");
    let f = (limit - depth[k - 1]) / (depth[k] - depth[k - 1]);
    let trend = revs[k - 1] + f * (revs[k] - revs[k - 1]);
    let life = v.wear_life(&[0.0, 1e6], limit, 1e8).unwrap();
    let n = life.life_revolutions.unwrap();
    assert!((n / trend - 1.0).abs() < 0.01, "life {n} vs trend {trend}");
    assert_eq!(
        life.wear.checkpoints.len(),
        2,
        "checkpoints below the life are kept"
    );
    let again = v
        .wear_life(&[0.0], limit, 1e8)
        .unwrap()
        .life_revolutions
        .unwrap();
    // the checkpoints cut the adaptive steps, which moves the life by far less than a step
    assert!((again / n - 1.0).abs() < 5e-3, "{again} vs {n}");
    // not reached within a short run, and a limit beyond the tooth is refused
    assert!(
        v.wear_life(&[0.0], limit, 1e5)
            .unwrap()
            .life_revolutions
            .is_none()
    );
    assert!(v.wear_life(&[0.0], 1.0, 1e8).is_err());
}
