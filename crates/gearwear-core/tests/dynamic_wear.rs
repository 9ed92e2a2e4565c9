//! Dynamic-load wear (docs/model.md §18): at a very low speed the dynamic pair forces are the
//! quasi-static ones and so is the wear; near a resonance they are not.

use gearwear_core::Scenario;
use gearwear_core::pipeline::validate;

/// Largest depth on either gear at each checkpoint [m].
fn depths(r: &gearwear_core::wear::WearResult) -> Vec<f64> {
    r.checkpoints
        .iter()
        .map(|c| c.pinion.max_depth_m.max(c.gear.max_depth_m))
        .collect()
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
