//! The `fzg-c` preset against the FZG type C gears' standard geometry (DIN ISO 14635-1: z 16/24,
//! m 4.5 mm, α 20°, x 0.1817/0.1715, a 91.5 mm, d_a 82.46/118.36 mm). The reference contact
//! ratio is computed here from the standard's printed tip diameters by the closed form of
//! ISO 21771 (ε_α = (√(r_a1² − r_b1²) + √(r_a2² − r_b2²) − a_w sin α_w) / (π m cos α)), not by
//! the model's geometry; it gives 1.44, the value the FZG literature prints.

use gearwear_core::geometry::GearPair;
use gearwear_core::scenario::{FZG_LOAD_STAGES_NM, Scenario};

/// Working centre distance within 1 µm of 91.5 mm, tip diameters within 0.01 mm (the
/// standard's printed digits), the contact ratio within 0.002 of the closed form from the
/// standard's tip diameters, the path A–E of the same length, and the preset validates.
#[test]
fn the_fzg_c_preset_has_the_standard_geometry() {
    let s = Scenario::preset("fzg-c").unwrap();
    s.validate().unwrap();
    let p = GearPair::new(&s.gear);
    assert!(
        (p.centre_distance - 0.0915).abs() < 1e-6,
        "{}",
        p.centre_distance
    );
    assert!(
        (2.0 * p.pinion.tip_radius - 0.08246).abs() < 1e-5,
        "{}",
        p.pinion.tip_radius
    );
    assert!(
        (2.0 * p.gear.tip_radius - 0.11836).abs() < 1e-5,
        "{}",
        p.gear.tip_radius
    );
    let m = 4.5e-3;
    let alpha = 20f64.to_radians();
    let (rb1, rb2) = (0.5 * m * 16.0 * alpha.cos(), 0.5 * m * 24.0 * alpha.cos());
    let (ra1, ra2) = (0.5 * 0.08246, 0.5 * 0.11836);
    // working pressure angle from the centre distance: a cos α = a_w cos α_w
    let aw: f64 = 0.0915;
    let alpha_w = (0.5 * m * 40.0 * alpha.cos() / aw).acos();
    let path = (ra1 * ra1 - rb1 * rb1).sqrt() + (ra2 * ra2 - rb2 * rb2).sqrt() - aw * alpha_w.sin();
    let eps = path / (std::f64::consts::PI * m * alpha.cos());
    println!(
        "ε_α reference {eps:.4}, model {:.4}; path {path:.6} m",
        p.contact_ratio
    );
    assert!((eps - 1.44).abs() < 0.005, "{eps}");
    assert!(
        (p.contact_ratio - eps).abs() < 2e-3,
        "{} against {eps}",
        p.contact_ratio
    );
    assert!((p.working_pressure_angle - alpha_w).abs() < 1e-4);
    assert_eq!(s.operating.pinion_torque, FZG_LOAD_STAGES_NM[6]);
    assert!(FZG_LOAD_STAGES_NM.windows(2).all(|w| w[1] > w[0]));
}
