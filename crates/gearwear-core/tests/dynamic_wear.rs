//! Dynamic-load wear (docs/model.md §18): at a very low speed the dynamic pair forces are the
//! quasi-static ones and so is the wear; near a resonance they are not.

use gearwear_core::Scenario;
use gearwear_core::pipeline::validate;

/// Largest depth on either gear at each checkpoint [m].
fn depths(r: &gearwear_core::wear::WearResult) -> Vec<f64> {
    r.checkpoints.iter().map(|c| c.deepest_m()).collect()
}

fn compare(speed: f64) -> (Vec<f64>, Vec<f64>, usize) {
    let mut s = Scenario::default();
    s.modification.tip_relief_amount = validate(&s).unwrap().design_tip_relief_m();
    s.operating.speed_rpm = speed;
    let v = validate(&s).unwrap();
    let revs = [0.0, 5e5, 1e6];
    let q = depths(&v.wear_run(&revs).unwrap());
    let (d, updates) = v.wear_run_dynamic(&revs, 10).unwrap();
    (q, depths(&d), updates)
}

/// With the design relief (so that no stiffness jump rings at every entry into contact, which
/// an ideal involute does at any speed), at 300 rpm the dynamic-load wear equals the
/// quasi-static wear within 5 % (measured +1.1 % at 10⁶ revolutions); at 15 400 rpm, where f_m
/// meets the 4879 Hz mode, the depths differ by more than that (measured +29 %). The scenario
/// key selects it for every run (`wear.load_model = dynamic`).
#[test]
fn dynamic_wear_matches_quasi_static_when_slow_and_not_at_resonance() {
    let (q, d, updates) = compare(300.0);
    let (q2, d2, _) = compare(15_400.0);
    assert!(updates >= 2);
    for (a, b) in q.iter().zip(&d).skip(1) {
        assert!(
            (b / a - 1.0).abs() < 0.05,
            "slow: quasi-static {a} dynamic {b}"
        );
    }
    let (a, b) = (q2[2], d2[2]);
    assert!(
        (b / a - 1.0).abs() > 0.05,
        "resonance: quasi-static {a} dynamic {b}"
    );
}

/// `wear.load_model = dynamic` makes the plain wear run the dynamic one.
#[test]
fn the_scenario_key_selects_dynamic_wear() {
    let mut s = Scenario::default();
    s.modification.tip_relief_amount = 8e-6;
    s.operating.speed_rpm = 15_400.0;
    s.wear.load_model = gearwear_core::scenario::WearLoadModel::Dynamic;
    let v = validate(&s).unwrap();
    let a = v.wear_run(&[0.0, 5e5]).unwrap();
    let (b, _) = v.wear_run_dynamic(&[0.0, 5e5], 10).unwrap();
    assert_eq!(depths(&a), depths(&b));
    assert!(a.warnings.iter().any(|w| w.kind == "dynamic_wear"));
}

/// The wear life follows the scenario's load model: with dynamic-load wear at 300 rpm (design
/// relief) the life to 5 µm lies within 5 % of the quasi-static life, as the depths do; its
/// depth trace rises from (0, 0) to (life, limit) without falling.
#[test]
fn wear_life_under_dynamic_loads() {
    let mut s = Scenario::default();
    s.modification.tip_relief_amount = validate(&s).unwrap().design_tip_relief_m();
    s.operating.speed_rpm = 300.0;
    let limit = 5e-6;
    let quasi = validate(&s).unwrap().wear_life(&[0.0], limit, 1e8).unwrap();
    s.wear.load_model = gearwear_core::scenario::WearLoadModel::Dynamic;
    let dynamic = validate(&s).unwrap().wear_life(&[0.0], limit, 1e8).unwrap();
    let (a, b) = (
        quasi.life_revolutions.unwrap(),
        dynamic.life_revolutions.unwrap(),
    );
    assert!((b / a - 1.0).abs() < 0.05, "quasi-static {a} dynamic {b}");
    assert!(
        dynamic
            .wear
            .warnings
            .iter()
            .any(|w| w.kind == "dynamic_wear")
    );
    assert!(!quasi.wear.warnings.iter().any(|w| w.kind == "dynamic_wear"));
    for l in [&quasi, &dynamic] {
        assert_eq!(l.trace.first(), Some(&(0.0, 0.0)));
        assert_eq!(l.trace.last(), Some(&(l.life_revolutions.unwrap(), limit)));
        assert!(
            l.trace
                .windows(2)
                .all(|w| w[1].0 >= w[0].0 && w[1].1 >= w[0].1)
        );
    }
}

/// The run-cost estimate counts dynamic-load wear's simulations: nothing for quasi-static
/// wear; for dynamic-load wear one simulation per `dynamic_update_steps` wear steps counted
/// from the revolution-step limit, which is no more than the updates the run makes (the
/// depth-limited steps come on top: a lower bound).
#[test]
fn run_cost_counts_the_dynamic_updates() {
    use gearwear_core::pipeline::{RunCost, dynamics_options};
    let mut s = Scenario::default();
    s.modification.tip_relief_amount = 8e-6;
    s.operating.speed_rpm = 15_400.0;
    s.wear.horizon_revolutions = 1e6;
    let opts = dynamics_options(&s, None, None);
    let plain = RunCost::new(3, &opts);
    assert_eq!(plain.with_dynamic_wear(&s), plain);
    s.wear.load_model = gearwear_core::scenario::WearLoadModel::Dynamic;
    let dynamic = plain.with_dynamic_wear(&s);
    let per_update = (s.numerics.transient_revolutions + 2.0) * 60.0
        / s.operating.speed_rpm
        / s.numerics.time_step;
    let estimated = (dynamic.integration_steps - plain.integration_steps) / per_update;
    assert!(
        (estimated - estimated.round()).abs() < 1e-6 && estimated >= 2.0,
        "{estimated}"
    );
    assert!(dynamic.estimated_seconds > plain.estimated_seconds);
    let (_, updates) = validate(&s)
        .unwrap()
        .wear_run_dynamic(&[0.0, 1e6], s.wear.dynamic_update_steps as usize)
        .unwrap();
    assert!(
        estimated.round() as usize <= updates,
        "estimated {estimated} vs run {updates}"
    );
    // under a duty cycle each update simulates every block at its own speed
    s.wear.duty_cycle = vec![block(300.0, 0.5), block(15_400.0, 0.5)];
    let cycle = plain.with_dynamic_wear(&s);
    let steps_at =
        |rpm: f64| (s.numerics.transient_revolutions + 2.0) * 60.0 / rpm / s.numerics.time_step;
    let blocks = (cycle.integration_steps - plain.integration_steps)
        / (steps_at(300.0) + steps_at(15_400.0));
    assert!(
        (blocks - estimated.round()).abs() < 1e-6,
        "{blocks} vs {estimated}"
    );
}

fn relieved_at(speed: f64) -> Scenario {
    let mut s = Scenario::default();
    s.modification.tip_relief_amount = validate(&s).unwrap().design_tip_relief_m();
    s.operating.speed_rpm = speed;
    s.wear.load_model = gearwear_core::scenario::WearLoadModel::Dynamic;
    s
}

fn block(speed_rpm: f64, fraction: f64) -> gearwear_core::scenario::DutyBlock {
    gearwear_core::scenario::DutyBlock {
        pinion_torque: Scenario::default().operating.pinion_torque,
        speed_rpm,
        fraction,
    }
}

/// Under dynamic-load wear a duty cycle of one block at the operating point gives the plain
/// dynamic run bit for bit: the block's dynamics are the operating point's.
#[test]
fn one_block_under_dynamic_loads_equals_the_plain_run() {
    let plain = relieved_at(15_400.0);
    let mut one = plain.clone();
    one.wear.duty_cycle = vec![block(15_400.0, 1.0)];
    let revs = [0.0, 5e5];
    let a = validate(&plain).unwrap().wear_run(&revs).unwrap();
    let b = validate(&one).unwrap().wear_run(&revs).unwrap();
    for (x, y) in a.checkpoints.iter().zip(&b.checkpoints) {
        assert_eq!(x.pinion.depth_m, y.pinion.depth_m);
        assert_eq!(x.gear.depth_m, y.gear.depth_m);
    }
}

/// Under dynamic-load wear each duty-cycle block wears with its own dynamics: half the
/// revolutions at 300 rpm and half at 15 400 rpm (f_m at the 4879 Hz mode) give, early on,
/// the blend of the two speeds' dynamic-load depths (within 2 % of the deepest point), and
/// differ from the quasi-static duty cycle's (where speed changes nothing) by more than 5 % of
/// it somewhere along the flanks.
#[test]
fn duty_blocks_wear_with_their_own_dynamics() {
    let revs = [0.0, 3e5];
    let depth = |s: &Scenario| -> Vec<f64> {
        let c = &validate(s).unwrap().wear_run(&revs).unwrap().checkpoints[1];
        c.pinion
            .depth_m
            .iter()
            .chain(&c.gear.depth_m)
            .copied()
            .collect()
    };
    let (slow, fast) = (depth(&relieved_at(300.0)), depth(&relieved_at(15_400.0)));
    let mut mix = relieved_at(1500.0);
    mix.wear.duty_cycle = vec![block(300.0, 0.5), block(15_400.0, 0.5)];
    let m = depth(&mix);
    let mut qs = mix.clone();
    qs.wear.load_model = gearwear_core::scenario::WearLoadModel::QuasiStatic;
    let q = depth(&qs);
    let max = fast.iter().chain(&slow).fold(0.0f64, |a, &b| a.max(b));
    let mut worst: f64 = 0.0;
    for ((a, b), c) in slow.iter().zip(&fast).zip(&m) {
        worst = worst.max((c - 0.5 * (a + b)).abs() / max);
    }
    let apart = |x: &[f64], y: &[f64]| {
        x.iter()
            .zip(y)
            .map(|(a, b)| (a - b).abs())
            .fold(0.0f64, f64::max)
            / max
    };
    // the two speeds wear differently (measured 22 % of the deepest), so a blend within 2 %
    // (measured < 1e-4) takes both blocks' dynamics; the quasi-static cycle differs (24 %)
    assert!(apart(&slow, &fast) > 0.1, "{}", apart(&slow, &fast));
    assert!(worst < 0.02, "{worst}");
    assert!(apart(&m, &q) > 0.05, "{}", apart(&m, &q));
}
