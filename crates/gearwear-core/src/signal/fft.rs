//! FFT plans built once and reused (rustfft's planner → plan → process): one planner per
//! thread keeps every plan it made, so a spectrum or an order spectrum of a length seen
//! before costs only the transform.

use rustfft::num_complex::Complex;
use rustfft::{Fft, FftPlanner};
use std::cell::RefCell;
use std::sync::Arc;

thread_local! {
    static PLANNER: RefCell<FftPlanner<f64>> = RefCell::new(FftPlanner::new());
}

/// The forward plan of length `n` (cached per thread).
pub fn forward(n: usize) -> Arc<dyn Fft<f64>> {
    PLANNER.with(|p| p.borrow_mut().plan_fft_forward(n))
}

/// The inverse (unnormalised) plan of length `n` (cached per thread).
pub fn inverse(n: usize) -> Arc<dyn Fft<f64>> {
    PLANNER.with(|p| p.borrow_mut().plan_fft_inverse(n))
}

/// Transforms `buf` in place with the cached forward plan of its length.
pub fn forward_in_place(buf: &mut [Complex<f64>]) {
    forward(buf.len()).process(buf);
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The cached plan gives the DFT of a naive sum (the oracle), and a second call reuses it.
    #[test]
    fn cached_plans_match_a_naive_dft() {
        let n = 48;
        let x: Vec<Complex<f64>> = (0..n)
            .map(|i| Complex::new((i as f64 * 0.37).sin() + 0.1 * i as f64, 0.0))
            .collect();
        for _ in 0..2 {
            let mut buf = x.clone();
            forward_in_place(&mut buf);
            for (k, b) in buf.iter().enumerate() {
                let naive: Complex<f64> = x
                    .iter()
                    .enumerate()
                    .map(|(i, v)| {
                        v * Complex::from_polar(
                            1.0,
                            -std::f64::consts::TAU * (i * k) as f64 / n as f64,
                        )
                    })
                    .sum();
                assert!((b - naive).norm() < 1e-9, "{k}: {b} vs {naive}");
            }
        }
        assert!(Arc::ptr_eq(&forward(n), &forward(n)));
    }
}
