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

/// A sweep up and a sweep down (each point continuing from the end state of its neighbour)
/// agree where no pair loses contact: the relieved pair at 60 N·m over 14 000–17 000 rpm,
/// across the 15 407 rpm resonance. Tolerances: K_v and RMS DTE within 0.5 %, 1× within 2 %
/// (the 20-revolution record's leakage; measured differences below 0.2 %).
#[test]
fn sweeps_up_and_down_agree_without_contact_loss() {
    use gearwear_core::pipeline::map::MapSweep;
    let s = relieved();
    let v = validate(&s).unwrap();
    let o = MapOptions {
        speeds_rpm: (0..=6).map(|i| 14_000.0 + 500.0 * f64::from(i)).collect(),
        sweep: MapSweep::UpDown,
        ..MapOptions::default()
    };
    let m = operating_map(&v, &o, |_, _| {}).unwrap();
    assert_eq!(m.points.len(), 7);
    assert_eq!(m.points_down.len(), 7);
    for (u, d) in m.points.iter().zip(&m.points_down) {
        assert_eq!(u.speed_rpm, d.speed_rpm);
        assert_eq!(u.contact_loss_fraction, 0.0, "{} rpm", u.speed_rpm);
        assert_eq!(d.contact_loss_fraction, 0.0, "{} rpm", d.speed_rpm);
        let rel = |a: f64, b: f64| (a - b).abs() / b.abs();
        assert!(
            rel(u.dynamic_factor, d.dynamic_factor) < 5e-3,
            "{u:?} {d:?}"
        );
        assert!(rel(u.dte_rms_m, d.dte_rms_m) < 5e-3, "{u:?} {d:?}");
        assert!(
            rel(u.harmonics_gear_y[0], d.harmonics_gear_y[0]) < 2e-2,
            "{u:?} {d:?}"
        );
    }
}

/// Continuation carries the state: with no transient at all, the second point of a sweep up
/// (15 000 → 15 100 rpm) starts near its steady state and its 1× lies much closer to a
/// 40-revolution-transient reference than the same point started from static equilibrium
/// (measured errors 0.09 % against 0.9 %).
#[test]
fn continuation_starts_near_the_steady_state() {
    use gearwear_core::pipeline::map::MapSweep;
    let one_x = |tr: f64, sweep: MapSweep| {
        let mut s = relieved();
        s.numerics.transient_revolutions = tr;
        // the transient run's continuation (the periodic solve starts from the neighbour's
        // orbit instead and converges either way)
        s.numerics.solver = gearwear_core::scenario::DynamicsSolver::Transient;
        let v = validate(&s).unwrap();
        let o = MapOptions {
            speeds_rpm: vec![15_000.0, 15_100.0],
            sweep,
            ..MapOptions::default()
        };
        operating_map(&v, &o, |_, _| {}).unwrap().points[1].harmonics_gear_y[0]
    };
    let reference = one_x(40.0, MapSweep::Independent);
    let cold = (one_x(0.0, MapSweep::Independent) - reference).abs();
    let warm = (one_x(0.0, MapSweep::Up) - reference).abs();
    assert!(
        warm < 0.3 * cold,
        "continued error {warm} vs from equilibrium {cold} (reference {reference})"
    );
}

/// The app's map on all cores (`OperatingMapRun::parallel`, lanes advanced side by side in
/// slices) is the map of one point after another and of the CLI's `operating_map_parallel`,
/// exactly — independent points and an up-and-down sweep, two torques — and its progress
/// counts every point once.
#[test]
fn the_map_on_all_cores_is_the_map_one_after_another() {
    use gearwear_core::pipeline::map::{
        MapSweep, MapWear, OperatingMapRun, operating_map_parallel,
    };
    let mut s = Scenario::default();
    s.numerics.transient_revolutions = 2.0;
    s.numerics.analysis_revolutions = 2.0;
    let v = validate(&s).unwrap();
    for sweep in [MapSweep::Independent, MapSweep::UpDown] {
        let o = MapOptions {
            speeds_rpm: vec![1000.0, 2500.0, 4000.0],
            torques: vec![30.0, 90.0],
            sweep,
            ..MapOptions::default()
        };
        let one = operating_map(&v, &o, |_, _| {}).unwrap();
        let mut run = OperatingMapRun::parallel(&v, &o, MapWear::At(o.revolutions)).unwrap();
        while !run.advance(5_000).unwrap() {
            let (done, total) = run.points();
            assert!(done <= total && run.fraction_done() <= 1.0);
        }
        assert_eq!(
            run.points(),
            (
                run.points().1,
                if sweep == MapSweep::UpDown { 12 } else { 6 }
            )
        );
        let all = run.finish().unwrap();
        assert_eq!(all, one, "{sweep:?}");
        assert_eq!(
            operating_map_parallel(&v, &o, || {}).unwrap(),
            one,
            "{sweep:?}"
        );
    }
}

/// The map on the periodic solver, each speed's shooting started from the neighbouring
/// speed's orbit (natural-parameter continuation). Without contact loss (the unworn pair at
/// 20 N·m over 14 000–17 000 rpm, across the 15 407 rpm resonance) every point is a stable
/// periodic orbit and the sweeps up and down are one branch (1× equal to 10⁻⁶). With heavy
/// wear (k = 3·10⁻¹⁶, 3·10⁶ rev) the teeth part most of the time there: near the resonance
/// the period-one orbit Newton finds is unstable (|μ| up to 2) or not found, and those points
/// are integrated by the transient instead, as their solver says; no point reports an unstable
/// periodic orbit.
#[test]
fn the_map_follows_stable_orbits_and_falls_back_where_they_are_unstable() {
    use gearwear_core::pipeline::map::MapSweep;
    let run = |k: f64, revs: f64, torque: f64| {
        let mut s = Scenario::default();
        s.wear.coefficient = k;
        s.operating.pinion_torque = torque;
        let v = validate(&s).unwrap();
        let o = MapOptions {
            speeds_rpm: (0..=6).map(|i| 14_000.0 + 500.0 * f64::from(i)).collect(),
            revolutions: revs,
            sweep: MapSweep::UpDown,
            ..MapOptions::default()
        };
        operating_map(&v, &o, |_, _| {}).unwrap()
    };
    let m = run(5e-17, 0.0, 20.0);
    for (u, d) in m.points.iter().zip(&m.points_down) {
        assert!(
            u.solver == "periodic" && d.solver == "periodic",
            "{u:?} {d:?}"
        );
        assert!(u.floquet_max.is_some_and(|f| f < 1.0), "{u:?}");
        let (a, b) = (u.harmonics_gear_y[0], d.harmonics_gear_y[0]);
        assert!((a - b).abs() < 1e-6 * b, "{u:?} {d:?}");
    }
    let m = run(3e-16, 3e6, 60.0);
    let all: Vec<_> = m.points.iter().chain(&m.points_down).collect();
    for p in &all {
        match p.solver {
            "periodic" => assert!(p.floquet_max.is_some_and(|f| f < 1.0), "{p:?}"),
            other => assert_eq!((other, p.floquet_max), ("transient", None)),
        }
    }
    assert!(all.iter().any(|p| p.solver == "transient"), "{all:?}");
    assert!(all.iter().all(|p| p.contact_loss_fraction > 0.3), "{all:?}");
}
