//! Operating maps (docs/model.md §19).

use gearwear_core::Scenario;
use gearwear_core::pipeline::map::{MapOptions, operating_map};
use gearwear_core::pipeline::validate;

fn relieved() -> Scenario {
    let mut s = Scenario::default();
    s.modification.tip_relief_amount = validate(&s).unwrap().design_tip_relief_m();
    s
}

/// With the design relief (so that the stiffness jumps do not dominate the peak force), the
/// dynamic factor over 14 000–17 000 rpm peaks within one speed step of the predicted speed
/// where the mesh frequency meets the 4879 Hz mode (15 407 rpm, from the modal analysis, an
/// independent computation), and so does the 1× harmonic; at 300 rpm K_v is within 10 % of
/// the quasi-static 1 (measured 1.07).
#[test]
fn dynamic_factor_peaks_at_the_predicted_resonance() {
    let s = relieved();
    let v = validate(&s).unwrap();
    let step = 250.0;
    let o = MapOptions {
        speeds_rpm: (0..=12).map(|i| 14_000.0 + step * f64::from(i)).collect(),
        ..MapOptions::default()
    };
    let m = operating_map(&v, &o, |_, _| {}).unwrap();
    let r = m
        .resonances
        .iter()
        .find(|r| r.harmonic == 1)
        .expect("a 1× resonance in range");
    let peak = |f: &dyn Fn(&gearwear_core::pipeline::map::MapPoint) -> f64| {
        m.points
            .iter()
            .max_by(|a, b| f(a).total_cmp(&f(b)))
            .unwrap()
            .speed_rpm
    };
    let kv = peak(&|p| p.dynamic_factor);
    let h1 = peak(&|p| p.harmonics_gear_y[0]);
    assert!(
        (kv - r.speed_rpm).abs() <= step,
        "K_v peak {kv} vs resonance {}",
        r.speed_rpm
    );
    assert!(
        (h1 - r.speed_rpm).abs() <= step,
        "1× peak {h1} vs resonance {}",
        r.speed_rpm
    );
    let slow = MapOptions {
        speeds_rpm: vec![300.0],
        ..MapOptions::default()
    };
    for p in operating_map(&v, &slow, |_, _| {}).unwrap().points {
        assert!(
            (p.dynamic_factor - 1.0).abs() < 0.1,
            "{} rpm: {}",
            p.speed_rpm,
            p.dynamic_factor
        );
    }
}

/// A grid of torques and speeds comes back torque by torque, speeds fastest, and bad ranges
/// are refused.
#[test]
fn map_grid_order_and_bad_input() {
    let v = validate(&Scenario::default()).unwrap();
    let o = MapOptions {
        speeds_rpm: vec![1000.0, 2000.0],
        torques: vec![30.0, 90.0],
        ..MapOptions::default()
    };
    let mut calls = 0;
    let m = operating_map(&v, &o, |_, _| calls += 1).unwrap();
    assert_eq!(calls, 4);
    let got: Vec<(f64, f64)> = m
        .points
        .iter()
        .map(|p| (p.pinion_torque, p.speed_rpm))
        .collect();
    assert_eq!(
        got,
        vec![
            (30.0, 1000.0),
            (30.0, 2000.0),
            (90.0, 1000.0),
            (90.0, 2000.0)
        ]
    );
    for bad in [vec![], vec![-5.0], vec![f64::NAN]] {
        let o = MapOptions {
            speeds_rpm: bad,
            ..MapOptions::default()
        };
        assert!(operating_map(&v, &o, |_, _| {}).is_err());
    }
}
