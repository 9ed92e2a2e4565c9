//! The worn-thickness hook of the geometry and its effect on the stiffness terms.

use gearwear_core::geometry::{FlankWear, GearPair};
use gearwear_core::scenario::Scenario;
use gearwear_core::stiffness::{ToothModel, TvmsOptions, mesh_stiffness};

#[test]
fn zero_wear_returns_the_healthy_profile() {
    let s = Scenario::default();
    let pair = GearPair::new(&s.gear);
    let healthy = pair.pinion.tooth_profile(600, &FlankWear::none());
    let zero = FlankWear {
        roll: vec![0.0, 0.3, 0.6],
        depth_m: vec![0.0; 3],
    };
    let p = pair.pinion.tooth_profile(600, &zero);
    assert_eq!(healthy, p);
    // and the healthy nodes lie on the involute: X = r sin β at every node
    for (&t, (&x, &y)) in p
        .roll
        .iter()
        .zip(p.half_thickness_m.iter().zip(&p.height_m))
        .skip(100)
    {
        let (xe, ye) = pair.pinion.flank_point(t);
        assert_eq!((x, y), (xe, ye));
        // the polar form of the involute (docs/model.md §2), evaluated independently of the
        // expanded Cartesian form the code uses: equal to rounding (1e-14 of the radius, a few
        // hundred ulps of the angles' sines)
        let g = &pair.pinion;
        let r = g.base_radius * (1.0 + t * t).sqrt();
        let beta = g.half_base_angle - (t - t.atan());
        assert!((x - r * beta.sin()).abs() < 1e-14 * r, "X at t = {t}");
        assert!((y - r * beta.cos()).abs() < 1e-14 * r, "Y at t = {t}");
    }
}

/// A synthetic depth h(t) moves each flank node inward by h/cos ψ at the same height.
#[test]
fn synthetic_depth_thins_the_tooth_by_h_over_cos_psi() {
    let s = Scenario::default();
    let pair = GearPair::new(&s.gear);
    let g = &pair.pinion;
    let wear = FlankWear {
        roll: vec![0.1, 0.35, 0.6],
        depth_m: vec![20e-6, 0.0, 10e-6],
    };
    let healthy = g.tooth_profile(300, &FlankWear::none());
    let worn = g.tooth_profile(300, &wear);
    for i in 0..healthy.roll.len() {
        let t = healthy.roll[i];
        let expect = healthy.half_thickness_m[i] - wear.depth_at(t) / g.normal_angle(t).cos();
        assert!((worn.half_thickness_m[i] - expect).abs() < 1e-15);
        assert_eq!(worn.height_m[i], healthy.height_m[i]);
    }
    assert!((wear.depth_at(0.225) - 10e-6).abs() < 1e-18);
    assert_eq!(wear.depth_at(0.05), 0.0);
}

/// A uniform depth over the active flank raises every tooth compliance term (bending, shear,
/// axial, foundation) at every contact point, so every component's stiffness drops, and the
/// mesh stiffness drops with it.
#[test]
fn uniform_depth_lowers_every_component_stiffness() {
    let s = Scenario::default();
    let pair = GearPair::new(&s.gear);
    let g = &pair.pinion;
    let opts = TvmsOptions::default();
    let wear = FlankWear::uniform(0.0, g.tip_roll(), 30e-6);
    let h = ToothModel::new(
        g,
        &FlankWear::none(),
        &s.material,
        0.016,
        &opts,
        gearwear_core::geometry::Member::Pinion,
    )
    .unwrap();
    let w = ToothModel::new(
        g,
        &wear,
        &s.material,
        0.016,
        &opts,
        gearwear_core::geometry::Member::Pinion,
    )
    .unwrap();
    for k in 0..=10 {
        let (t, _) = pair.rolls_at(pair.contact_ratio * pair.mesh_period() * k as f64 / 10.0);
        let (a, b) = (h.compliance(t), w.compliance(t));
        assert!(b.beam.bending > a.beam.bending, "bending at t {t}");
        assert!(b.beam.shear > a.beam.shear, "shear at t {t}");
        assert!(b.beam.axial > a.beam.axial, "axial at t {t}");
        assert!(b.foundation > a.foundation, "foundation at t {t}");
    }
    let none = FlankWear::none();
    let m0 = mesh_stiffness(&pair, &s.material, &none, &none, &opts).unwrap();
    let m1 = mesh_stiffness(&pair, &s.material, &wear, &wear, &opts).unwrap();
    assert!(m1.summary.mean < m0.summary.mean);
}

#[test]
fn wear_through_the_tooth_is_an_error() {
    let s = Scenario::default();
    let pair = GearPair::new(&s.gear);
    let wear = FlankWear::uniform(0.0, 1.0, 5e-3);
    let none = FlankWear::none();
    let e = mesh_stiffness(&pair, &s.material, &wear, &none, &TvmsOptions::default()).unwrap_err();
    assert!(e.to_string().contains("pinion"), "{e}");
}
