//! Fits of the dynamic signature (§3.3.2, Fig. 6C–D): ΔṀ = ρV through the origin, and the delay τ's
//! mean, spread and standard error.

use super::check_count;
use super::check_finite;
use super::linear::{LinearFit, through_origin_named};
use crate::error::Result;

/// Fits ΔṀ = ρ·V through the origin over shocks at velocities `velocity` (m/s) with amplitudes
/// `delta_mdot` (N·m/s); the slope ρ is in N (paper: ρ = 3.94 ± 0.07 N at ε = 0.44, Fig. 6C).
///
/// The model predicts ΔṀ ∝ V because the mode amplitudes of Eq. 6 are proportional to V. Needs at least
/// 2 finite pairs, velocities not all zero.
pub fn fit_delta_mdot_vs_velocity(velocity: &[f64], delta_mdot: &[f64]) -> Result<LinearFit> {
    through_origin_named(velocity, delta_mdot, "velocity", "delta_mdot")
}

/// The mean of the delays τ (s) over shocks, with their spread and the standard error of the mean
/// (paper: τ = (4.5 ± 0.4)·10⁻⁴ s, independent of V, Fig. 6D).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DelayStatistics {
    /// Number of delays.
    pub count: usize,
    /// Mean τ̄ = Στ/n (s).
    pub mean: f64,
    /// Sample standard deviation √(Σ(τ − τ̄)²/(n − 1)) (s): the spread of single shocks.
    pub std_dev: f64,
    /// Standard error of the mean, std_dev/√n (s).
    pub stderr: f64,
}

/// Mean, standard deviation and standard error of the delays `tau` (s); needs at least 2 finite values.
pub fn delay_statistics(tau: &[f64]) -> Result<DelayStatistics> {
    check_count("tau", tau.len(), 2)?;
    check_finite("tau", tau)?;
    let n = tau.len() as f64;
    let mean = tau.iter().sum::<f64>() / n;
    let std_dev = (tau.iter().map(|t| (t - mean).powi(2)).sum::<f64>() / (n - 1.0)).sqrt();
    Ok(DelayStatistics {
        count: tau.len(),
        mean,
        std_dev,
        stderr: std_dev / n.sqrt(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fit::test_support::{binomial_tolerance, coverage_t, normal_rng};
    use rand_distr::{Distribution, Normal};

    /// Velocities of Fig. 6C (0.1–1 m/s), ρ = 3.94 N, scatter of 5 % of the largest ΔṀ: repeated
    /// experiments recover ρ, and the standard error covers with Student's probability.
    #[test]
    fn rho_and_its_standard_error() {
        let v: Vec<f64> = (1..=10).map(|i| 0.1 * i as f64).collect();
        let (rho, reps) = (3.94, 1000);
        let noise = Normal::new(0.0, 0.05 * rho).unwrap();
        let mut rng = normal_rng(6);
        let mut covered = 0;
        for _ in 0..reps {
            let dm: Vec<f64> = v.iter().map(|x| rho * x + noise.sample(&mut rng)).collect();
            let f = fit_delta_mdot_vs_velocity(&v, &dm).unwrap();
            assert!((f.slope - rho).abs() < 5.0 * f.slope_stderr);
            covered += usize::from((f.slope - rho).abs() < f.slope_stderr);
        }
        let p = coverage_t(v.len() - 1);
        let frac = covered as f64 / reps as f64;
        eprintln!("coverage {frac:.3} (expected {p:.3})");
        assert!(
            (frac - p).abs() < binomial_tolerance(p, reps),
            "{frac} vs {p}"
        );
    }

    #[test]
    fn delay_statistics_closed_form() {
        let s = delay_statistics(&[4e-4, 5e-4, 4.5e-4]).unwrap();
        assert!((s.mean - 4.5e-4).abs() < 1e-18);
        assert!((s.std_dev - 0.5e-4).abs() < 1e-18);
        assert!((s.stderr - 0.5e-4 / 3f64.sqrt()).abs() < 1e-18);
        assert!(delay_statistics(&[1e-4]).is_err());
        let e = delay_statistics(&[1e-4, f64::INFINITY]).unwrap_err();
        assert!(e.to_string().contains("tau[1]"), "{e}");
    }
}
