//! The time derivative of a uniformly sampled signal, as an experiment computes it from a torque
//! sampled at the camera rate (§3.3.2: dM/dt of Fig. 6B).

/// Central differences (x[i+1] − x[i−1])·fs/2 inside, one-sided first differences at both ends;
/// `fs` is the sampling rate (Hz). The result has the length of `x` (empty for fewer than 2 samples).
pub fn central_difference(x: &[f64], fs: f64) -> Vec<f64> {
    let n = x.len();
    if n < 2 {
        return Vec::new();
    }
    let mut d = Vec::with_capacity(n);
    d.push((x[1] - x[0]) * fs);
    for i in 1..n - 1 {
        d.push((x[i + 1] - x[i - 1]) * fs / 2.0);
    }
    d.push((x[n - 1] - x[n - 2]) * fs);
    d
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn exact_on_quadratics_inside() {
        // Central differences are exact for polynomials of degree ≤ 2.
        let fs = 1000.0;
        let x: Vec<f64> = (0..50)
            .map(|i| (i as f64 / fs).powi(2) * 3.0 + 2.0 * i as f64 / fs)
            .collect();
        let d = central_difference(&x, fs);
        for (i, v) in d.iter().enumerate().take(49).skip(1) {
            let t = i as f64 / fs;
            assert!((v - (6.0 * t + 2.0)).abs() < 1e-9);
        }
        assert!(central_difference(&[1.0], fs).is_empty());
    }
}
