//! Composite Gauss–Legendre quadrature (used by the closed-form reference integrals).

/// Nodes and weights of the 5-point Gauss–Legendre rule on [−1, 1].
const GL5: [(f64, f64); 5] = [
    (0.0, 0.568_888_888_888_888_9),
    (-0.538_469_310_105_683_1, 0.478_628_670_499_366_5),
    (0.538_469_310_105_683_1, 0.478_628_670_499_366_5),
    (-0.906_179_845_938_664, 0.236_926_885_056_189_1),
    (0.906_179_845_938_664, 0.236_926_885_056_189_1),
];

/// ∫_a^b f(x) dx by the 5-point Gauss–Legendre rule on `panels` equal panels
/// (exact for polynomials of degree ≤ 9 on each panel).
pub fn gauss_legendre(f: impl Fn(f64) -> f64, a: f64, b: f64, panels: usize) -> f64 {
    let panels = panels.max(1);
    let h = (b - a) / panels as f64;
    let mut sum = 0.0;
    for k in 0..panels {
        let mid = a + (k as f64 + 0.5) * h;
        for (x, w) in GL5 {
            sum += w * f(mid + 0.5 * h * x);
        }
    }
    0.5 * h * sum
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn integrates_polynomials_and_sine() {
        let p = gauss_legendre(|x| x.powi(9) - 3.0 * x * x, -1.0, 2.0, 1);
        let exact = (2f64.powi(10) - 1.0) / 10.0 - (8.0 + 1.0);
        assert!((p - exact).abs() < 1e-12 * exact.abs());
        let s = gauss_legendre(f64::sin, 0.0, std::f64::consts::PI, 8);
        assert!((s - 2.0).abs() < 1e-12);
    }
}
