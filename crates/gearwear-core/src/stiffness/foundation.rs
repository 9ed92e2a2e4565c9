//! Fillet-foundation (gear body) compliance of Sainsot, Velex & Duverger 2004 (docs/model.md §3.5):
//!
//! 1/k_f = (cos² α_m / (E W)) · [ L* (u_f/S_f)² + M* (u_f/S_f) + P* (1 + Q* tan² α_m) ]
//!
//! with u_f = Y_c − X_c tan α_m − r_f (where the line of the normal force crosses the tooth
//! centreline, measured from the root circle), S_f = 2 r_f θ_f, h_f = r_f / r_int, and each
//! coefficient X* = A/θ_f² + B h_f² + C h_f/θ_f + D/θ_f + E h_f + F.

use crate::error::Warning;
use crate::geometry::{GearGeometry, Member};

/// Polynomial coefficients [A, B, C, D, E, F] of L*, M*, P*, Q* (Sainsot 2004, Table 1).
const COEFFS: [[f64; 6]; 4] = [
    [-5.574e-5, -1.9986e-3, -2.3015e-4, 4.7702e-3, 0.0271, 6.8045],
    [60.111e-5, 28.100e-3, -83.431e-4, -9.9256e-3, 0.1624, 0.9086],
    [-50.952e-5, 185.50e-3, 0.0538e-4, 53.300e-3, 0.2895, 0.9236],
    [
        -6.2042e-5, 9.0889e-3, -4.0964e-4, 7.8297e-3, -0.1472, 0.6904,
    ],
];

/// Ranges of L*, M*, P*, Q* over the fitted data (as checked by ROSS's `poly_limits`).
const FITTED: [(&str, f64, f64); 4] = [
    ("L*", 6.82, 6.94),
    ("M*", 1.08, 3.29),
    ("P*", 2.56, 13.47),
    ("Q*", 0.141, 0.62),
];

/// The four Sainsot coefficients of one gear.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct SainsotCoefficients {
    /// L* [-].
    pub l: f64,
    /// M* [-].
    pub m: f64,
    /// P* [-].
    pub p: f64,
    /// Q* [-].
    pub q: f64,
    /// θ_f, half tooth angle at the root circle [rad].
    pub theta_f: f64,
    /// h_f = r_f / r_int [-].
    pub h_f: f64,
}

impl SainsotCoefficients {
    /// Evaluates X* = A/θ_f² + B h_f² + C h_f/θ_f + D/θ_f + E h_f + F for one gear.
    pub fn new(gear: &GearGeometry) -> Self {
        let theta_f = gear.root_half_angle;
        let h_f = gear.root_radius / gear.bore_radius;
        let x = |c: &[f64; 6]| {
            c[0] / (theta_f * theta_f)
                + c[1] * h_f * h_f
                + c[2] * h_f / theta_f
                + c[3] / theta_f
                + c[4] * h_f
                + c[5]
        };
        Self {
            l: x(&COEFFS[0]),
            m: x(&COEFFS[1]),
            p: x(&COEFFS[2]),
            q: x(&COEFFS[3]),
            theta_f,
            h_f,
        }
    }

    /// A warning for each coefficient outside the range of the fitted data, naming the gear.
    pub fn range_warnings(&self, which: Member) -> Vec<Warning> {
        [self.l, self.m, self.p, self.q]
            .iter()
            .zip(FITTED)
            .filter(|(v, (_, lo, hi))| !(**v >= *lo && **v <= *hi))
            .map(|(v, (name, lo, hi))| Warning {
                kind: "sainsot_range",
                message: format!(
                    "{which}: Sainsot fillet-foundation coefficient {name} = {v:.4} is outside its fitted range [{lo}, {hi}] (θ_f = {:.4} rad, h_f = r_f/r_int = {:.3}); the foundation compliance is extrapolated",
                    self.theta_f, self.h_f
                ),
            })
            .collect()
    }

    /// Foundation compliance 1/k_f [m/N] for a unit normal force at flank point (X_c, Y_c) [m]
    /// with load angle α_m given as `(sin α_m, cos α_m)` [-]; `youngs` E [Pa], `width` W [m],
    /// `root_radius` r_f [m].
    pub fn compliance(
        &self,
        xc: f64,
        yc: f64,
        (sin_a, cos_a): (f64, f64),
        root_radius: f64,
        youngs: f64,
        width: f64,
    ) -> f64 {
        let tan_a = sin_a / cos_a;
        let u_f = yc - xc * tan_a - root_radius;
        let s_f = 2.0 * root_radius * self.theta_f;
        let r = u_f / s_f;
        cos_a * cos_a / (youngs * width)
            * (self.l * r * r + self.m * r + self.p * (1.0 + self.q * tan_a * tan_a))
    }
}
