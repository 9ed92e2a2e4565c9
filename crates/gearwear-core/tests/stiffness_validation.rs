//! Validation of the potential-energy mesh stiffness against independent references:
//! ISO/TR 6336-30 example 1, the closed forms of Tian / Chen & Shao, analytic limits and
//! symmetry.

use gearwear_core::geometry::{FlankWear, GearPair};
use gearwear_core::scenario::{GearParams, MaterialParams, Scenario};
use gearwear_core::stiffness::closed_form::healthy_tooth_compliance;
use gearwear_core::stiffness::iso6336::{Iso6336Input, iso6336_stiffness};
use gearwear_core::stiffness::{ToothModel, TvmsOptions, hertz_stiffness, mesh_stiffness};
use std::f64::consts::PI;

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

/// ISO/TR 6336-30:2017 example 1 (m_n 8 mm, z 17/103, x 0.145/0, β 15.8°, b 100 mm,
/// h_fP = 1.4 m_n): c′_th = 17.8558 and c′ = 12.3705 N/(mm·µm), printed to 4 decimals, so the
/// tolerance is 1e-3 absolute (rounding of the last printed digit plus margin).
#[test]
fn iso_tr_6336_30_example_1() {
    let input = Iso6336Input {
        teeth: [17.0, 103.0],
        profile_shift: [0.145, 0.0],
        helix_angle: 15.8_f64.to_radians(),
        pressure_angle: 20_f64.to_radians(),
        rack_dedendum_coeff: 1.4,
        c_m: 0.8,
        c_r: 1.0,
        contact_ratio: 1.5, // not used by c′_th, c′
        face_width: 0.1,
    };
    let s = iso6336_stiffness(&input);
    assert!(
        (s.c_prime_th - 17.8558).abs() < 1e-3,
        "c'_th = {}",
        s.c_prime_th
    );
    assert!((s.c_prime - 12.3705).abs() < 1e-3, "c' = {}", s.c_prime);
    assert!(
        (s.virtual_teeth[0] - 18.905).abs() < 1e-3,
        "z_n1 = {}",
        s.virtual_teeth[0]
    );
    assert!(
        (s.virtual_teeth[1] - 114.543).abs() < 1e-3,
        "z_n2 = {}",
        s.virtual_teeth[1]
    );
}

/// The sliced integrals over the true involute agree with the closed forms in the
/// integration angle within 0.5 % (the bound; the trapezoid error with the default
/// 600 slices is ~1e-4) for bending, shear and axial terms at several contact points, for a
/// 19-tooth gear (root circle below the base circle: block term) and a 62-tooth gear (root
/// circle above the base circle: upper limit α5).
#[test]
fn sliced_form_matches_closed_forms_on_both_root_branches() {
    let mat = MaterialParams::default();
    let opts = TvmsOptions::default();
    for z in [19u32, 62] {
        let p = GearParams {
            teeth_pinion: z,
            teeth_gear: z,
            ..GearParams::default()
        };
        let pair = GearPair::new(&p);
        let g = &pair.pinion;
        if z == 19 {
            assert!(g.root_radius < g.base_radius);
        } else {
            assert!(g.root_radius > g.base_radius);
        }
        let model = ToothModel::new(
            g,
            &FlankWear::none(),
            &mat,
            p.face_width,
            &opts,
            gearwear_core::geometry::Member::Pinion,
        )
        .unwrap();
        let (t_lo, _) = pair.rolls_at(0.0);
        let (t_hi, _) = pair.rolls_at(pair.contact_ratio * pair.mesh_period());
        for k in 0..=6 {
            let t = t_lo + (t_hi - t_lo) * k as f64 / 6.0;
            let a1 = g.normal_angle(t);
            let sliced = model.compliance(t).beam;
            let closed = healthy_tooth_compliance(
                g,
                a1,
                mat.youngs_modulus,
                mat.poisson_ratio,
                mat.youngs_modulus,
                p.face_width,
            );
            assert!(
                rel(sliced.bending, closed.bending) < 5e-3,
                "z {z} t {t}: bending {sliced:?} vs {closed:?}"
            );
            assert!(rel(sliced.shear, closed.shear) < 5e-3, "z {z} t {t}: shear");
            if a1.abs() > 1e-3 {
                assert!(rel(sliced.axial, closed.axial) < 5e-3, "z {z} t {t}: axial");
            }
        }
    }
}

/// Regression values for α1 = 0.30 rad on the 19-tooth m 3.2 tooth (1/k_b = 3.1504e-10,
/// 1/k_s = 6.9647e-10, 1/k_a = 2.1360e-11 m/N, five digits), computed for the project's physics
/// notes from the closed forms of Tian / Chen & Shao with an independent implementation — not
/// a published value (the independent references are the closed-form comparison above, the
/// ISO/TR 6336-30 example and ROSS's doctest value below): agreement to 1e-4 relative.
#[test]
fn physics_reference_compliances_of_the_19_tooth_tooth() {
    let mat = MaterialParams::default();
    let p = GearParams::default();
    let pair = GearPair::new(&p);
    let g = &pair.pinion;
    let model = ToothModel::new(
        g,
        &FlankWear::none(),
        &mat,
        p.face_width,
        &TvmsOptions::default(),
        gearwear_core::geometry::Member::Pinion,
    )
    .unwrap();
    let c = model.compliance(0.30 + g.half_base_angle).beam;
    assert!(rel(c.bending, 3.1504e-10) < 1e-4, "{c:?}");
    assert!(rel(c.shear, 6.9647e-10) < 1e-4, "{c:?}");
    assert!(rel(c.axial, 2.1360e-11) < 1e-4, "{c:?}");
}

/// Convergence: the trapezoid rule over the slices is second order (error ratio ≈ 4 when the
/// slices double) and the Richardson estimate of the error at the default 600 slices is below
/// 1e-4 relative.
#[test]
fn slice_convergence() {
    let mat = MaterialParams::default();
    let p = GearParams::default();
    let pair = GearPair::new(&p);
    let g = &pair.pinion;
    let t = 0.2 + g.half_base_angle;
    let c = |n: usize| {
        let o = TvmsOptions {
            slices: n,
            ..TvmsOptions::default()
        };
        ToothModel::new(
            g,
            &FlankWear::none(),
            &mat,
            p.face_width,
            &o,
            gearwear_core::geometry::Member::Pinion,
        )
        .unwrap()
        .compliance(t)
        .beam
        .bending
    };
    let (a, b, cc) = (c(150), c(300), c(600));
    assert!(((b - cc) / 3.0).abs() / cc < 1e-4);
    // error ratio ≈ 4 for a second-order rule
    let ratio = (a - b) / (b - cc);
    assert!(ratio > 3.0 && ratio < 5.0, "observed ratio {ratio}");
}

/// Hertz stiffness k_h = π E W / (4(1 − ν²)); for E 206.8 GPa, W 16 mm, ν 0.3 this is
/// 2.856e9 N/m (docs/model.md §11, printed to 4 digits).
#[test]
fn hertz_formula() {
    let k = hertz_stiffness(2.068e11, 0.3, 0.016);
    assert!(rel(k, PI * 2.068e11 * 0.016 / (4.0 * 0.91)) < 1e-14);
    assert!(rel(k, 2.856e9) < 2e-4);
}

/// Contact ratio from the line-of-action points equals the textbook formula written out here
/// independently, and the published value ε = 1.5437 of the 19/19 pair (4 decimals).
#[test]
fn contact_ratio_against_analytic_formula() {
    let eps = |z1: f64, z2: f64, m: f64, a_deg: f64| {
        let a = a_deg.to_radians();
        let (ra1, ra2) = (m * z1 / 2.0 + m, m * z2 / 2.0 + m);
        let (rb1, rb2) = (m * z1 / 2.0 * a.cos(), m * z2 / 2.0 * a.cos());
        ((ra1.powi(2) - rb1.powi(2)).sqrt() + (ra2.powi(2) - rb2.powi(2)).sqrt()
            - m * (z1 + z2) / 2.0 * a.sin())
            / (PI * m * a.cos())
    };
    for (z1, z2, m, a) in [
        (19u32, 19u32, 3.2e-3, 20.0),
        (17, 38, 3e-3, 20.0),
        (25, 80, 5e-3, 25.0),
    ] {
        let p = GearParams {
            teeth_pinion: z1,
            teeth_gear: z2,
            module: m,
            pressure_angle_deg: a,
            ..GearParams::default()
        };
        let pair = GearPair::new(&p);
        let e = eps(f64::from(z1), f64::from(z2), m, a);
        assert!(
            rel(pair.contact_ratio, e) < 1e-12,
            "{z1}/{z2}: {} vs {e}",
            pair.contact_ratio
        );
    }
    let pair = GearPair::new(&GearParams::default());
    assert!((pair.contact_ratio - 1.5437).abs() < 1e-4);
}

/// For a 1:1 pair, swapping pinion and gear about the middle of the path of contact leaves
/// the pair stiffness unchanged, so the mesh stiffness is symmetric about the middle of the
/// single-contact zone θ = εT/2 (pair level: 1e-9 relative; interpolated mesh curve: 1e-3,
/// the linear-interpolation error on the 400-point grid).
#[test]
fn one_to_one_mesh_stiffness_is_symmetric() {
    let s = Scenario::default();
    let pair = GearPair::new(&s.gear);
    let none = FlankWear::none();
    let opts = TvmsOptions::default();
    let mesh = mesh_stiffness(&pair, &s.material, &none, &none, &opts).unwrap();
    let t = mesh.period_rad;
    let mid = pair.contact_ratio * t / 2.0;
    let pin = ToothModel::new(
        &pair.pinion,
        &none,
        &s.material,
        0.016,
        &opts,
        gearwear_core::geometry::Member::Pinion,
    )
    .unwrap();
    let kpair = |theta: f64| {
        let (t1, t2) = pair.rolls_at(theta);
        1.0 / (1.0 / mesh.hertz_n_per_m + pin.compliance(t1).total() + pin.compliance(t2).total())
    };
    let half_single = (2.0 - pair.contact_ratio) * t / 2.0;
    for k in 1..=9 {
        let x = half_single * k as f64 / 10.0;
        assert!(rel(kpair(mid + x), kpair(mid - x)) < 1e-9);
        assert!(rel(mesh.at(mid + x), mesh.at(mid - x)) < 1e-3, "x {x}");
    }
    // the double zone is stiffer than the single zone
    assert!(mesh.summary.double_min > mesh.summary.single_max);
}

/// ISO 6336 c′_th·b as a plausibility band for the single-contact stiffness of the default
/// pair: docs/model.md §9.2 expects the potential-energy value a few percent below; we accept
/// 0.85–1.0 of c′_th·b. Without the fillet foundation the stiffness roughly doubles.
#[test]
fn default_pair_against_iso_reference() {
    let s = Scenario::default();
    let r = gearwear_core::stiffness_report(&s).unwrap();
    let cth_b = r.iso.c_prime_th * s.gear.face_width * 1e3 * 1e6;
    let ratio = r.mesh.summary.single_max / cth_b;
    assert!(
        ratio > 0.85 && ratio < 1.0,
        "single max / c'_th b = {ratio}"
    );
    let pair = GearPair::new(&s.gear);
    let none = FlankWear::none();
    let rigid = mesh_stiffness(
        &pair,
        &s.material,
        &none,
        &none,
        &TvmsOptions {
            foundation: false,
            ..TvmsOptions::default()
        },
    )
    .unwrap();
    let f = rigid.summary.mean / r.mesh.summary.mean;
    assert!(f > 1.5 && f < 2.5, "no-foundation / with = {f}");
}

/// An external anchor: the doctest of ROSS 2.3.0 (`ross/gear_element.py`) gives a maximum mesh
/// stiffness of 4.2979·10⁸ N/m for its 62/62 pair (module 2 mm, 20° pressure angle, face width
/// 20 mm, bore radius 17.5 mm, E 2.11·10¹¹ Pa, ν 0.3). ROSS takes the fillet half-angle θ_f of
/// the Sainsot term with the gear addendum instead of the cutter addendum and drops the
/// −X_c tan α_m term of its lever arm (docs/model.md §3.5); on the default pair those choices
/// put ROSS's k_m 2.2–3.6 % above gearwear's (the peer comparison in the README). Here
/// gearwear gives 4.458·10⁸ N/m, 3.7 % above ROSS: agreement is asked within 5 %, either way.
#[test]
fn ross_doctest_pair_maximum_mesh_stiffness() {
    let mut s = gearwear_core::Scenario::default();
    s.gear.teeth_pinion = 62;
    s.gear.teeth_gear = 62;
    s.gear.module = 2e-3;
    s.gear.pressure_angle_deg = 20.0;
    s.gear.face_width = 0.02;
    s.gear.bore_radius_pinion = 17.5e-3;
    s.gear.bore_radius_gear = 17.5e-3;
    s.material.youngs_modulus = 2.11e11;
    s.material.poisson_ratio = 0.3;
    let r = gearwear_core::stiffness_report(&s).unwrap();
    let max = r
        .mesh
        .k_n_per_m
        .iter()
        .copied()
        .fold(f64::NEG_INFINITY, f64::max);
    let ross = 4.2979e8;
    eprintln!(
        "62/62: gearwear k_m max {max:.5e} N/m, ROSS {ross:.5e} (ratio {:.4})",
        ross / max
    );
    assert!(
        rel(max, ross) < 0.05,
        "gearwear {max:e} against ROSS {ross:e}"
    );
}
