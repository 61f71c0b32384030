//! The deflection-wave speed (§3.3.1, Fig. 5E): a straight line through the wave-front positions.

use super::linear::{LinearFit, line_named};
use crate::error::Result;

/// The speed of a wave front from its positions over time.
#[derive(Debug, Clone, PartialEq)]
pub struct WaveSpeed {
    /// |slope| of front vs time (m/s) (paper: 33 ± 2 m/s artificial, 13 ± 1 m/s real whisker).
    pub speed: f64,
    /// Its standard error (m/s).
    pub speed_stderr: f64,
    /// The line front = slope·t + intercept itself; the slope is negative for a front moving toward the
    /// base when `front` is its distance to the base.
    pub line: LinearFit,
}

/// Fits front = v·t + x₀ to the front positions `front` (m) at times `time` (s) and returns |v| with its
/// standard error. A plain function of (t, front), shared by the video pipeline and the modal
/// wave-front code. Needs at least 3 finite points with two distinct times.
pub fn wave_speed(time: &[f64], front: &[f64]) -> Result<WaveSpeed> {
    let line = line_named(time, front, "time", "front")?;
    Ok(WaveSpeed {
        speed: line.slope.abs(),
        speed_stderr: line.slope_stderr,
        line,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fit::test_support::{binomial_tolerance, coverage_t, normal_rng};
    use rand_distr::{Distribution, Normal};

    /// Fig. 5E-like data: a front leaving d = 5.8 cm toward the base at 33 m/s, seen at 25 000 fps for
    /// 1.2 ms, located to ±0.6 mm (about ten 60 µm pixels).
    #[test]
    fn recovers_the_speed_with_correct_errors() {
        let t: Vec<f64> = (0..30).map(|i| i as f64 / 25_000.0).collect();
        let noise = Normal::new(0.0, 0.6e-3).unwrap();
        let mut rng = normal_rng(5);
        let (reps, mut covered) = (1000, 0);
        for _ in 0..reps {
            let x: Vec<f64> = t
                .iter()
                .map(|s| 0.058 - 33.0 * s + noise.sample(&mut rng))
                .collect();
            let w = wave_speed(&t, &x).unwrap();
            assert!(w.line.slope < 0.0);
            assert!((w.speed - 33.0).abs() < 5.0 * w.speed_stderr);
            covered += usize::from((w.speed - 33.0).abs() < w.speed_stderr);
        }
        let p = coverage_t(t.len() - 2);
        let frac = covered as f64 / reps as f64;
        eprintln!("coverage {frac:.3} (expected {p:.3})");
        assert!(
            (frac - p).abs() < binomial_tolerance(p, reps),
            "{frac} vs {p}"
        );
        let e = wave_speed(&[1e-4; 4], &[0.01, 0.02, 0.03, 0.04]).unwrap_err();
        assert!(e.to_string().contains("time"), "{e}");
    }
}
