//! Archard wear and quasi-static contact: shape of the wear profile, linearity, convergence,
//! a hand calculation of one pass, load sharing, pass counting for unequal teeth.

use gearwear_core::contact::{OperatingPoint, analyse_contact, effective_modulus};
use gearwear_core::geometry::{FlankWear, GearPair};
use gearwear_core::scenario::Scenario;
use gearwear_core::stiffness::{ToothModel, TvmsOptions};
use gearwear_core::wear::{WearError, WearSimulation};
use gearwear_core::{GearwearError, ScenarioError, wear_run};
use std::f64::consts::PI;

/// The stiffness models of an unworn pinion and gear tooth of `pair`.
fn unworn_teeth(s: &Scenario, pair: &GearPair, o: &TvmsOptions) -> (ToothModel, ToothModel) {
    use gearwear_core::geometry::Member;
    let none = FlankWear::none();
    let w = pair.face_width;
    let tooth = |g, m| ToothModel::new(g, &none, &s.material, w, o, m).unwrap();
    (
        tooth(&pair.pinion, Member::Pinion),
        tooth(&pair.gear, Member::Gear),
    )
}

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

#[test]
fn zero_at_the_pitch_point_and_peaks_on_the_dedenda() {
    for preset in ["default", "bgu-17-38"] {
        let s = Scenario::preset(preset).unwrap();
        let r = wear_run(&s, &[5e5]).unwrap();
        let c = &r.checkpoints[0];
        let pitch_roll = s.gear.pressure_angle_deg.to_radians().tan();
        for (name, f) in [("pinion", &c.pinion), ("gear", &c.gear)] {
            let w = f.as_flank_wear();
            let at_pitch = w.depth_at(pitch_roll);
            assert!(
                at_pitch < 0.05 * f.max_depth_m,
                "{preset} {name}: {at_pitch} at the pitch point vs max {}",
                f.max_depth_m
            );
            // the peak is on the dedendum (below the pitch point), in the lower quarter of the
            // active flank, i.e. near the start of the active profile
            let (lo, hi) = (f.roll[0], f.roll[f.roll.len() - 1]);
            assert!(
                f.max_at_roll < pitch_roll,
                "{preset} {name}: peak at {} above pitch {pitch_roll}",
                f.max_at_roll
            );
            assert!(
                f.max_at_roll < lo + 0.25 * (hi - lo),
                "{preset} {name}: peak at {} not near the SAP {lo}",
                f.max_at_roll
            );
            // the addendum wears too, less
            let add_max = f
                .roll
                .iter()
                .zip(&f.depth_m)
                .filter(|(t, _)| **t > pitch_roll)
                .map(|(_, h)| *h)
                .fold(0.0, f64::max);
            assert!(add_max > 0.0 && add_max < f.max_depth_m, "{preset} {name}");
        }
        if preset == "default" {
            // 1:1: the two dedendum peaks are equal by symmetry
            assert!(rel(c.gear.max_depth_m, c.pinion.max_depth_m) < 1e-2);
        } else {
            // reduction 17/38: a gear tooth is loaded 17/38 times per pinion revolution, so the
            // pinion dedendum wears most; the gear dedendum has the second peak
            assert!(
                c.pinion.max_depth_m > 1.5 * c.gear.max_depth_m,
                "{} vs {}",
                c.pinion.max_depth_m,
                c.gear.max_depth_m
            );
        }
    }
}

#[test]
fn small_wear_is_linear_in_k_and_in_revolutions() {
    let run = |k: f64, n: f64| {
        let mut s = Scenario::default();
        s.wear.coefficient = k;
        wear_run(&s, &[n]).unwrap().checkpoints[0]
            .pinion
            .max_depth_m
    };
    let base = run(1e-19, 1e5);
    assert!(base > 0.0);
    assert!(rel(run(2e-19, 1e5), 2.0 * base) < 0.02);
    assert!(rel(run(1e-19, 2e5), 2.0 * base) < 0.02);
}

#[test]
fn depth_never_decreases_and_the_step_bound_converges() {
    let revs = [0.0, 5e5, 1e6, 2e6, 3e6];
    let r = wear_run(&Scenario::default(), &revs).unwrap();
    assert_eq!(r.checkpoints.len(), 5);
    for w in r.checkpoints.windows(2) {
        for (a, b) in w[0].pinion.depth_m.iter().zip(&w[1].pinion.depth_m) {
            assert!(b >= a);
        }
        for (a, b) in w[0].gear.depth_m.iter().zip(&w[1].gear.depth_m) {
            assert!(b >= a);
        }
        // the loaded (quasi-static, with deviations) tangent stiffness drops as wear unloads
        // pairs, and F/δ from the unworn position drops with it
        assert!(w[1].loaded.tangent.mean <= w[0].loaded.tangent.mean);
        assert!(w[1].loaded.unloaded_fraction >= w[0].loaded.unloaded_fraction);
        assert!(w[1].loaded.force_over_te_mean < w[0].loaded.force_over_te_mean);
        // and the worn beams are (slightly) softer
        assert!(w[1].geometric.summary.mean < w[0].geometric.summary.mean);
    }
    let max_depth = |bound: f64| {
        let mut s = Scenario::default();
        s.wear.max_depth_step = bound;
        s.wear.max_revolution_step = 1e10; // the ceiling, ≫ the 3e6 horizon: the depth bound alone sets the steps
        wear_run(&s, &[3e6]).unwrap().checkpoints[0]
            .pinion
            .max_depth_m
    };
    let (h1, h2) = (max_depth(0.5e-6), max_depth(0.25e-6));
    assert!(rel(h1, h2) < 0.02, "{h1} vs {h2}");
}

/// One pass at one point of the healthy default pair in the single-contact zone, by hand:
/// F = T/r_b1, R1 = r_b1 t1, R2 = r_b2 t2, E* = E/(2(1−ν²)), a_h = √(4FR′/(πWE*)),
/// p = 2F/(π a_h W), S1 = 2 a_h |U1−U2|/U1, S2 = 2 a_h |U1−U2|/U2, Δh = k p S.
#[test]
fn hand_calculation_of_one_pass() {
    for preset in ["default", "bgu-17-38"] {
        let s = Scenario::preset(preset).unwrap();
        let pair = GearPair::new(&s.gear);
        let n = s.numerics.tvms_points as usize;
        let t = pair.mesh_period();
        let j =
            ((pair.contact_ratio - 1.0 + (2.0 - pair.contact_ratio) * 0.37) * n as f64) as usize;
        let theta = j as f64 * t / n as f64;
        assert!(
            theta > t * (pair.contact_ratio - 1.0) && theta < t,
            "single zone"
        );
        let (t1, t2) = pair.rolls_at(theta);
        let f = s.operating.pinion_torque / pair.pinion.base_radius;
        let (r1, r2) = (pair.pinion.base_radius * t1, pair.gear.base_radius * t2);
        let req = r1 * r2 / (r1 + r2);
        let (e, nu, w) = (
            s.material.youngs_modulus,
            s.material.poisson_ratio,
            s.gear.face_width,
        );
        let e_star = e / (2.0 * (1.0 - nu * nu));
        assert!(rel(effective_modulus(e, nu), e_star) < 1e-15);
        let a = (4.0 * f * req / (PI * w * e_star)).sqrt();
        let p = 2.0 * f / (PI * a * w);
        let w1 = s.operating.speed_rpm * 2.0 * PI / 60.0;
        let w2 = w1 * f64::from(s.gear.teeth_pinion) / f64::from(s.gear.teeth_gear);
        let (u1, u2) = (w1 * r1, w2 * r2);
        let s1 = 2.0 * a * (u1 - u2).abs() / u1;
        let s2 = 2.0 * a * (u1 - u2).abs() / u2;
        let k = s.wear.coefficient;
        // contact analysis
        let none = FlankWear::none();
        let o = TvmsOptions::from_scenario(&s);
        let (tp, tg) = unworn_teeth(&s, &pair, &o);
        let op = OperatingPoint {
            normal_force: f,
            pinion_speed: w1,
        };
        let c = analyse_contact(&pair, &s.material, &tp, &tg, &none, &none, &op, n);
        let pc = &c.engagement[j];
        assert!(rel(pc.force_n, f) < 1e-12);
        assert!(rel(pc.half_width_m, a) < 1e-6 && rel(pc.p_max_pa, p) < 1e-6);
        assert!(rel(pc.sliding_pinion_m, s1) < 1e-6 && rel(pc.sliding_gear_m, s2) < 1e-6);
        // one step of N revolutions: h_p = N k p S1; the gear point is loaded z1/z2 times per
        // pinion revolution: h_g = N (z1/z2) k p S2
        let mut one = s.clone();
        one.wear.max_revolution_step = 1e12;
        one.wear.max_depth_step = 1.0;
        let nrev = 1000.0;
        let r = WearSimulation::run(&pair, &one, &[nrev]).unwrap();
        let cp = &r.checkpoints[0];
        assert_eq!(cp.steps, 1);
        let jl = cp.pinion.depth_m.len();
        assert!(
            rel(cp.pinion.depth_m[j], nrev * k * p * s1) < 1e-6,
            "{preset} pinion"
        );
        let ratio = f64::from(s.gear.teeth_pinion) / f64::from(s.gear.teeth_gear);
        assert!(
            rel(cp.gear.depth_m[jl - 1 - j], nrev * ratio * k * p * s2) < 1e-6,
            "{preset} gear"
        );
        assert!((cp.gear.roll[jl - 1 - j] - t2).abs() < 1e-12);
    }
}

#[test]
fn load_sharing_follows_stiffness_and_deviation() {
    let s = Scenario::default();
    let pair = GearPair::new(&s.gear);
    let n = 400;
    let o = TvmsOptions::default();
    let none = FlankWear::none();
    let tp = ToothModel::new(
        &pair.pinion,
        &none,
        &s.material,
        0.016,
        &o,
        gearwear_core::geometry::Member::Pinion,
    )
    .unwrap();
    let op = OperatingPoint {
        normal_force: 2100.0,
        pinion_speed: 157.0,
    };
    let c = analyse_contact(&pair, &s.material, &tp, &tp, &none, &none, &op, n);
    let i = 50; // double contact: pairs j = 50 and 450
    let (a, b) = (&c.engagement[i], &c.engagement[i + n]);
    assert!(
        rel(
            a.force_n / b.force_n,
            a.stiffness_n_per_m / b.stiffness_n_per_m
        ) < 1e-12
    );
    assert!(rel(a.force_n + b.force_n, 2100.0) < 1e-12);
    assert_eq!(c.loaded_pairs[i], 2);
    // a 40 µm deviation on the pinion flank where pair `a` touches: it carries nothing
    let t = a.roll_pinion;
    let bump = FlankWear {
        roll: vec![t - 0.02, t - 0.01, t + 0.01, t + 0.02],
        depth_m: vec![0.0, 40e-6, 40e-6, 0.0],
    };
    let c = analyse_contact(&pair, &s.material, &tp, &tp, &bump, &none, &op, n);
    assert_eq!(c.engagement[i].force_n, 0.0);
    assert!(rel(c.engagement[i + n].force_n, 2100.0) < 1e-12);
    assert_eq!(c.loaded_pairs[i], 1);
    // the tangent and the effective stiffness are then the loaded pair's stiffness
    for k in [
        c.tangent_stiffness_n_per_m[i],
        c.effective_stiffness_n_per_m[i],
    ] {
        assert!(rel(k, c.engagement[i + n].stiffness_n_per_m) < 1e-12);
    }
}

/// What each loaded stiffness measures: without deviations the tangent and the effective
/// stiffness are the beam TVMS at every position (an identity of F_j = k_j δ); a uniform
/// deviation on every pair (a uniform wear depth, which changes nothing dynamically) leaves
/// both unchanged and only shifts the static transmission error, while F/δ from the unworn
/// position falls — which is why it is not reported as a stiffness.
#[test]
fn tangent_and_effective_stiffness_ignore_a_uniform_deviation() {
    let s = Scenario::default();
    let pair = GearPair::new(&s.gear);
    let o = TvmsOptions::from_scenario(&s);
    let none = FlankWear::none();
    let (tp, tg) = unworn_teeth(&s, &pair, &o);
    let op = OperatingPoint {
        normal_force: 2100.0,
        pinion_speed: 157.0,
    };
    let n = o.points;
    let healthy = analyse_contact(&pair, &s.material, &tp, &tg, &none, &none, &op, n);
    let beam =
        gearwear_core::stiffness::mesh_stiffness(&pair, &s.material, &none, &none, &o).unwrap();
    let rel = |a: f64, b: f64| (a - b).abs() / b.abs();
    for i in 0..n {
        let k = beam.k_n_per_m[i];
        assert!(
            rel(healthy.tangent_stiffness_n_per_m[i], k) < 1e-12,
            "tangent at {i}"
        );
        assert!(
            rel(healthy.effective_stiffness_n_per_m[i], k) < 1e-12,
            "effective at {i}"
        );
        assert!(
            rel(healthy.force_over_te_n_per_m[i], k) < 1e-12,
            "F/δ at {i}"
        );
    }
    // a uniform 10 µm deviation of every contact point of the pinion flank (its tooth model
    // unworn: only the deviation changes)
    let uniform = FlankWear::uniform(0.0, pair.pinion.tip_roll(), 10e-6);
    let shifted = analyse_contact(&pair, &s.material, &tp, &tg, &uniform, &none, &op, n);
    for i in 0..n {
        assert!(
            rel(
                shifted.tangent_stiffness_n_per_m[i],
                healthy.tangent_stiffness_n_per_m[i]
            ) < 1e-12
        );
        assert!(
            rel(
                shifted.effective_stiffness_n_per_m[i],
                healthy.effective_stiffness_n_per_m[i]
            ) < 1e-9
        );
        assert!(
            rel(
                shifted.transmission_error_m[i] - 10e-6,
                healthy.transmission_error_m[i]
            ) < 1e-9
        );
        assert!(shifted.force_over_te_n_per_m[i] < 0.5 * healthy.force_over_te_n_per_m[i]);
    }
}

#[test]
fn bad_input_is_rejected_with_the_field_named() {
    let mut s = Scenario::default();
    s.wear.coefficient = -1e-17;
    match wear_run(&s, &[1e6]) {
        Err(GearwearError::Scenario(ScenarioError::Invalid(p))) => {
            assert!(p.iter().any(|p| p.field == "wear.coefficient"))
        }
        other => panic!("{other:?}"),
    }
    let s = Scenario::default();
    assert!(matches!(
        wear_run(&s, &[]),
        Err(GearwearError::Wear(WearError::BadCheckpoints(_)))
    ));
    let e = wear_run(&s, &[1e5, f64::NAN]).unwrap_err();
    assert!(e.to_string().contains("revs[1]"), "{e}");
    let e = wear_run(&s, &[-1.0]).unwrap_err();
    assert!(e.to_string().contains("revs[0]"), "{e}");
    assert!(e.is_input_error());
    let mut s = Scenario::default();
    s.operating.speed_rpm = f64::INFINITY;
    assert!(wear_run(&s, &[1e5]).is_err());
}
