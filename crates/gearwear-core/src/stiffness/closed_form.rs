//! Closed-form potential-energy compliances of a **healthy** tooth in the integration angle α
//! (Tian 2004; Wu, Zuo & Parey 2008; Chen & Shao 2011 — docs/model.md §3.2–3.4).
//!
//! These are an independent reference for the sliced form of [`super::beam`]: the integrands
//! are written in α (α from −α1 at the contact point to α2 at the base circle, or to
//! α5 = α2 − √((r_f/r_b)² − 1) when r_f > r_b), h(α) = sin α + (α2 − α) cos α, and the block
//! below the base circle (r_f < r_b) is added in closed form. Plane stress (E′ = E) as in the
//! sources; pass E′ in `e_beam` for plane strain.

use super::beam::BeamCompliance;
use crate::geometry::GearGeometry;
use crate::stiffness::quadrature::gauss_legendre;

/// Bending, shear and axial compliance [m/N] of a healthy tooth of `gear` for a unit normal
/// force at load angle α1 [rad]; `youngs` E [Pa] (shear term), `poisson` ν [-], `e_beam` E′
/// [Pa] (bending and axial terms), `width` W [m].
pub fn healthy_tooth_compliance(
    gear: &GearGeometry,
    alpha1: f64,
    youngs: f64,
    poisson: f64,
    e_beam: f64,
    width: f64,
) -> BeamCompliance {
    let a2 = gear.half_base_angle;
    let rb = gear.base_radius;
    let rf = gear.root_radius;
    let (s1, c1) = alpha1.sin_cos();
    let h = |a: f64| a.sin() + (a2 - a) * a.cos();
    let upper = if rf < rb {
        a2
    } else {
        a2 - ((rf / rb).powi(2) - 1.0).sqrt()
    };
    let panels = 64;
    let ew = e_beam * width;
    // 1/k_b = ∫ 3{1 + cos α1[(α2 − α) sin α − cos α]}² (α2 − α) cos α / (2 E W h³) dα
    let mut kb = gauss_legendre(
        |a| {
            let brace = 1.0 + c1 * ((a2 - a) * a.sin() - a.cos());
            3.0 * brace * brace * (a2 - a) * a.cos() / (2.0 * ew * h(a).powi(3))
        },
        -alpha1,
        upper,
        panels,
    );
    // 1/k_s = ∫ 1.2 (1+ν) (α2 − α) cos α cos² α1 / (E W h) dα   (1.2(1+ν)/E = 0.6/G)
    let gw = youngs * width;
    let mut ks = gauss_legendre(
        |a| 1.2 * (1.0 + poisson) * (a2 - a) * a.cos() * c1 * c1 / (gw * h(a)),
        -alpha1,
        upper,
        panels,
    );
    // 1/k_a = ∫ (α2 − α) cos α sin² α1 / (2 E W h) dα
    let mut ka = gauss_legendre(
        |a| (a2 - a) * a.cos() * s1 * s1 / (2.0 * ew * h(a)),
        -alpha1,
        upper,
        panels,
    );
    if rf < rb {
        // Block below the base circle (docs/model.md §3.3).
        let a3 = (rb * a2.sin() / rf).asin();
        let kappa = a2.cos() - (rf / rb) * a3.cos();
        let sa2 = a2.sin();
        kb += ((1.0 - (rf / rb) * c1 * a3.cos()).powi(3) - (1.0 - c1 * a2.cos()).powi(3))
            / (2.0 * ew * c1 * sa2.powi(3));
        ks += 1.2 * (1.0 + poisson) * c1 * c1 * kappa / (gw * sa2);
        ka += s1 * s1 * kappa / (2.0 * ew * sa2);
    }
    BeamCompliance {
        bending: kb,
        shear: ks,
        axial: ka,
    }
}
