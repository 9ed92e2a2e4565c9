//! Hertzian contact stiffness of a tooth pair, load-independent form of Yang & Sun
//! (docs/model.md §3.2): k_h = π E W / (4 (1 − ν²)) for two gears of the same material.

/// Hertz contact stiffness k_h [N/m]; `youngs` E [Pa], `poisson` ν [-], `width` W [m].
pub fn hertz_stiffness(youngs: f64, poisson: f64, width: f64) -> f64 {
    std::f64::consts::PI * youngs * width / (4.0 * (1.0 - poisson * poisson))
}
