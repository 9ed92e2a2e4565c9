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
    // at the tip, a depth that takes the loaded flank 1.5 half-thicknesses in leaves half the
    // section when only that flank wears, and nothing when both do
    use gearwear_core::scenario::WornFlanks;
    let g = &pair.pinion;
    let t = g.tip_roll();
    let h = 1.5 * g.flank_point(t).0 * g.normal_angle(t).cos();
    let tip = FlankWear {
        roll: vec![t - 0.02, t - 0.01, t + 0.01],
        depth_m: vec![0.0, h, h],
    };
    let opts = |flanks| TvmsOptions {
        flanks,
        ..TvmsOptions::default()
    };
    assert!(mesh_stiffness(&pair, &s.material, &tip, &none, &opts(WornFlanks::Loaded)).is_ok());
    assert!(mesh_stiffness(&pair, &s.material, &tip, &none, &opts(WornFlanks::Both)).is_err());
}

/// Analytic limit: a straight cantilever strip reaching `a` from the centreline on the loaded
/// side and `b` on the coast side (an asymmetric section of constant thickness). With T = a + b,
/// I = W T³/12, A = W T, centroid x̄ = (a − b)/2, and a unit load at (a, L) at angle α:
/// 1/k_b = [c² L³/3 − c s (a − x̄) L² + s² (a − x̄)² L] / (E I), 1/k_s = 1.2 c² L/(G A),
/// 1/k_a = s² L/(E A). The sliced table must give these (its trapezoid rule is exact for the
/// shear and axial terms and second-order for bending: 20 000 slices, 1e-7).
#[test]
fn asymmetric_strip_matches_the_closed_form() {
    use gearwear_core::geometry::ToothProfile;
    use gearwear_core::stiffness::BeamTable;
    let (a, b, l, w, e, g) = (1.2e-3, 2.0e-3, 6e-3, 0.016, 2.068e11, 7.95e10);
    let n = 20_000;
    let height: Vec<f64> = (0..=n).map(|i| l * i as f64 / n as f64).collect();
    let p = ToothProfile {
        half_thickness_m: vec![a; n + 1],
        coast_half_thickness_m: vec![b; n + 1],
        roll: vec![0.0; n + 1],
        root_height_m: 0.0,
        height_m: height,
    };
    let table = BeamTable::new(&p, e, g, w);
    for alpha in [0.0f64, 0.3, 0.6] {
        let (s, c) = alpha.sin_cos();
        let got = table.compliance(a, b, l, (s, c));
        let t = a + b;
        let (i, area, xbar) = (w * t * t * t / 12.0, w * t, 0.5 * (a - b));
        let arm = a - xbar;
        let bending =
            (c * c * l * l * l / 3.0 - c * s * arm * l * l + s * s * arm * arm * l) / (e * i);
        let shear = 1.2 * c * c * l / (g * area);
        let axial = s * s * l / (e * area);
        assert!(
            (got.bending / bending - 1.0).abs() < 1e-7,
            "bending at α {alpha}"
        );
        assert!(
            (got.shear / shear - 1.0).abs() < 1e-12,
            "shear at α {alpha}"
        );
        if alpha > 0.0 {
            assert!(
                (got.axial / axial - 1.0).abs() < 1e-12,
                "axial at α {alpha}"
            );
        }
    }
    // the symmetric strip (a = b) is the classical one: no centroid term
    let sym = ToothProfile {
        coast_half_thickness_m: vec![a; n + 1],
        ..p
    };
    let table = BeamTable::new(&sym, e, g, w);
    let (s, c) = 0.3f64.sin_cos();
    let i = w * (2.0 * a).powi(3) / 12.0;
    let bending = (c * c * l * l * l / 3.0 - c * s * a * l * l + s * s * a * a * l) / (e * i);
    assert!((table.compliance(a, a, l, (s, c)).bending / bending - 1.0).abs() < 1e-7);
}

/// Only the loaded flank wears by default: the coast flank keeps its involute. The section
/// properties then lose half as much as when both flanks thin (first order: A falls by
/// h/(2X) instead of h/X, so the shear and axial compliances rise half as much), but the load
/// still acts at the worn contact point, which moves inward by the full depth either way, and
/// the centroid moves by h/2 only where the section is worn (not in the unworn block below the
/// base circle, where the bending moment is largest): so the bending and fillet-foundation
/// losses are more than half, and so is the whole tooth's.
#[test]
fn one_flank_wear_halves_the_section_losses() {
    use gearwear_core::geometry::Member;
    use gearwear_core::scenario::WornFlanks;
    let s = Scenario::default();
    let pair = GearPair::new(&s.gear);
    let g = &pair.pinion;
    let wear = FlankWear::uniform(0.0, g.tip_roll(), 5e-6);
    let slices = g.profile_slices(600);
    let loaded = slices.worn(&wear, WornFlanks::Loaded);
    let both = slices.worn(&wear, WornFlanks::Both);
    assert_eq!(
        loaded.coast_half_thickness_m,
        slices.unworn.half_thickness_m
    );
    assert_eq!(both.coast_half_thickness_m, both.half_thickness_m);
    assert_eq!(loaded.half_thickness_m, both.half_thickness_m);

    let model = |flanks: WornFlanks, w: &FlankWear| {
        let opts = TvmsOptions {
            flanks,
            ..TvmsOptions::default()
        };
        ToothModel::new(g, w, &s.material, 0.016, &opts, Member::Pinion).unwrap()
    };
    let h = model(WornFlanks::Loaded, &FlankWear::none());
    let (l, b) = (
        model(WornFlanks::Loaded, &wear),
        model(WornFlanks::Both, &wear),
    );
    for t in [0.2, 0.3, 0.4, 0.5] {
        let (c0, cl, cb) = (h.compliance(t), l.compliance(t), b.compliance(t));
        let ratio = |f: fn(&gearwear_core::stiffness::ToothCompliance) -> f64| {
            (f(&cl) - f(&c0)) / (f(&cb) - f(&c0))
        };
        let shear = ratio(|c| c.beam.shear);
        let axial = ratio(|c| c.beam.axial);
        let bending = ratio(|c| c.beam.bending);
        let foundation = ratio(|c| c.foundation);
        assert!((shear - 0.5).abs() < 0.005, "shear at t {t}: {shear}");
        assert!((axial - 0.5).abs() < 0.005, "axial at t {t}: {axial}");
        assert!(
            bending > 0.5 && bending < 1.0,
            "bending at t {t}: {bending}"
        );
        // the foundation term sees only the contact point: the same either way
        assert!(
            (foundation - 1.0).abs() < 1e-9,
            "foundation at t {t}: {foundation}"
        );
    }

    let mut both_s = s.clone();
    both_s.wear.flanks = WornFlanks::Both;
    let drop = |sc: &Scenario| {
        let r = gearwear_core::wear_run(sc, &[0.0, 3e6]).unwrap();
        let (a, b) = (&r.checkpoints[0], &r.checkpoints[1]);
        1.0 - b.geometric.summary.mean / a.geometric.summary.mean
    };
    let (d_loaded, d_both) = (drop(&s), drop(&both_s));
    assert!(d_loaded > 0.0 && d_both > d_loaded, "{d_loaded} {d_both}");
    let r = d_loaded / d_both;
    assert!(
        (0.5..1.0).contains(&r),
        "3e6 rev: {d_loaded:e} / {d_both:e} = {r}"
    );
    eprintln!("mean beam TVMS loss at 3e6 rev: loaded flank {d_loaded:e}, both flanks {d_both:e}");
}

/// The worn tooth is drawn with one worn flank: the left (coast) side of the outline is the
/// unworn one, the right (loaded) side moves inward.
#[test]
fn the_worn_outline_has_one_worn_flank() {
    use gearwear_core::scenario::WornFlanks;
    let s = Scenario::default();
    let pair = GearPair::new(&s.gear);
    let g = &pair.pinion;
    let wear = FlankWear::uniform(0.0, g.tip_roll(), 20e-6);
    let healthy = g.tooth_outline(40, None);
    let worn = g.tooth_outline(40, Some((&wear, 10.0, WornFlanks::Loaded)));
    let both = g.tooth_outline(40, Some((&wear, 10.0, WornFlanks::Both)));
    assert_eq!(healthy.len(), worn.len());
    let n = healthy.len();
    let half = (n - 7) / 2;
    for i in 0..half {
        assert_eq!(worn[i], healthy[i], "left flank point {i}");
        assert!(both[i][0] > healthy[i][0] || healthy[i][0] == both[i][0]);
    }
    let right = &worn[n - half..];
    let right_h = &healthy[n - half..];
    assert!(right.iter().zip(right_h).any(|(a, b)| a[0] < b[0] - 1e-6));
}

/// Heavy wear (0.3 mm over the loaded flank, as 850 µm-class states reach) drawn at the app's
/// ×50 puts the worn flank across the tooth centre line (the outline folds: the bug the Wear
/// view showed); at `largest_exaggeration(0.5)` every worn flank point keeps at least half of
/// its unworn distance from the centre line, and an unworn flank has no limit.
#[test]
fn largest_exaggeration_keeps_the_drawn_flank_inside_the_tooth() {
    let s = Scenario::default();
    let pair = GearPair::new(&s.gear);
    let g = &pair.pinion;
    let (t0, t1) = (g.lowest_involute_roll(), g.tip_roll());
    let n = 50;
    let wear = FlankWear {
        roll: (0..=n)
            .map(|i| t0 + (t1 - t0) * i as f64 / n as f64)
            .collect(),
        depth_m: vec![0.3e-3; n + 1],
    };
    // the outline: the left flank (fillet, then 61 involute points) mirrored, 7 tip-land
    // points, then the right (loaded) flank from its tip down: its first 61 points are involute
    let right_x = |f: f64| -> Vec<f64> {
        let o = g.tooth_outline(
            60,
            Some((&wear, f, gearwear_core::scenario::WornFlanks::Loaded)),
        );
        let l = (o.len() - 7) / 2;
        o[l + 7..l + 7 + 61].iter().map(|p| p[0]).collect()
    };
    assert!(right_x(50.0).iter().any(|&x| x < 0.0), "×50 should cross");
    let cap = g.largest_exaggeration(&wear, 0.5);
    assert!(cap > 1.0 && cap < 50.0, "{cap}");
    let healthy = right_x(0.0);
    for (x, x0) in right_x(cap).iter().zip(&healthy) {
        assert!(*x >= 0.5 * x0 - 1e-9, "{x} vs {x0}");
    }
    assert_eq!(
        g.largest_exaggeration(&FlankWear::none(), 0.5),
        f64::INFINITY
    );
}
