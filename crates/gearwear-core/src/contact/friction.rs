//! EHL friction coefficient of Xu, Kahraman, Anderson & Maddock (2007) (docs/model.md §6):
//!
//! μ = e^f · P_h^b2 · |SR|^b3 · V_e^b6 · ν0^b7 · R^b8,
//! f = b1 + b4 |SR| P_h log10(ν0) + b5 e^(−|SR| P_h log10 ν0) + b9 e^S
//!
//! The regression is valid only in its own units: P_h [GPa], V_e [m/s], ν0 [cP = mPa·s],
//! R [m], S [µm]. [`xu2007`] takes SI values and converts at this boundary. μ → 0 as
//! |SR| → 0 (as |SR|^1.036), so the reversal at the pitch point is continuous; the direction
//! of the friction force comes from the sign of the sliding velocity, not from μ.

const B: [f64; 9] = [
    -8.916465, 1.03303, 1.036077, -0.354068, 2.812084, -0.100601, 0.752755, -0.390958, 0.620305,
];

/// Inputs of the friction regression, in SI units.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FrictionInput {
    /// Slide-to-roll ratio SR = 2(U1 − U2)/(U1 + U2) [-].
    pub slide_to_roll: f64,
    /// Maximum Hertz pressure P_h [Pa].
    pub hertz_pressure_pa: f64,
    /// Entraining velocity V_e [m/s].
    pub entraining_speed: f64,
    /// Dynamic viscosity at inlet temperature ν0 [Pa·s].
    pub viscosity_pa_s: f64,
    /// Effective radius of curvature R [m].
    pub radius_m: f64,
    /// Composite RMS roughness S [m].
    pub roughness_m: f64,
}

/// Friction coefficient of Xu et al. 2007 [-] for SI inputs (converted to GPa, cP, µm here).
/// With `max_abs_sr` set, |SR| is clamped to it (the regression's fitted range of SR is not
/// published; the default pair reaches |SR| ≈ 1.4 at the ends of contact).
pub fn xu2007(i: &FrictionInput, max_abs_sr: Option<f64>) -> f64 {
    let mut sr = i.slide_to_roll.abs();
    if let Some(m) = max_abs_sr {
        sr = sr.min(m);
    }
    if sr == 0.0 || i.hertz_pressure_pa <= 0.0 {
        return 0.0;
    }
    let ph = i.hertz_pressure_pa * 1e-9; // GPa
    let nu = i.viscosity_pa_s * 1e3; // cP
    let s = i.roughness_m * 1e6; // µm
    let l = nu.log10();
    let f = B[0] + B[3] * sr * ph * l + B[4] * (-sr * ph * l).exp() + B[8] * s.exp();
    f.exp()
        * ph.powf(B[1])
        * sr.powf(B[2])
        * i.entraining_speed.powf(B[5])
        * nu.powf(B[6])
        * i.radius_m.powf(B[7])
}

#[cfg(test)]
mod tests {
    use super::*;

    fn point(sr: f64) -> FrictionInput {
        FrictionInput {
            slide_to_roll: sr,
            hertz_pressure_pa: 0.9e9,
            entraining_speed: 4.0,
            viscosity_pa_s: 0.030,
            radius_m: 4.5e-3,
            roughness_m: 0.5e-6,
        }
    }

    /// Units pinned at one input point: μ evaluated by hand from the formula with P_h = 0.9
    /// GPa, SR = 0.5, V_e = 4 m/s, ν0 = 30 cP, R = 4.5 mm, S = 0.5 µm.
    #[test]
    fn units_pinned_at_one_point() {
        let (ph, sr, ve, nu, r, s): (f64, f64, f64, f64, f64, f64) =
            (0.9, 0.5, 4.0, 30.0, 4.5e-3, 0.5);
        let l = nu.log10();
        let f = -8.916465 - 0.354068 * sr * ph * l
            + 2.812084 * (-sr * ph * l).exp()
            + 0.620305 * s.exp();
        let hand = f.exp()
            * ph.powf(1.03303)
            * sr.powf(1.036077)
            * ve.powf(-0.100601)
            * nu.powf(0.752755)
            * r.powf(-0.390958);
        let mu = xu2007(&point(0.5), None);
        assert!((mu - hand).abs() < 1e-12 * hand);
        // typical gear-oil inputs give μ of a few hundredths (docs/model.md §9.3)
        assert!(mu > 0.01 && mu < 0.1, "μ = {mu}");
    }

    #[test]
    fn vanishes_at_the_pitch_point_and_is_continuous() {
        assert_eq!(xu2007(&point(0.0), None), 0.0);
        let a = xu2007(&point(1e-6), None);
        assert!(a > 0.0 && a < 1e-6);
        // even in |SR|: the sign of the force comes from the sliding direction
        assert_eq!(xu2007(&point(-0.3), None), xu2007(&point(0.3), None));
        // the clamp limits |SR|
        assert_eq!(xu2007(&point(1.4), Some(1.0)), xu2007(&point(1.0), None));
    }
}
