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

/// The wave speed fitted over the points of a track within a time window, with the speeds of
/// the two halves of those points (the front is straight when they agree, Fig. 5E).
#[derive(Debug, Clone, PartialEq)]
pub struct WindowedSpeed {
    /// The fit over the window.
    pub fit: WaveSpeed,
    /// The times (s) of the points fitted.
    pub time: Vec<f64>,
    /// Their front positions (m).
    pub front: Vec<f64>,
    /// The speed fitted over the first half of the points (at least 3; NaN when it cannot be).
    pub early: f64,
    /// The speed fitted over the second half.
    pub late: f64,
}

/// [`wave_speed`] of the points of (`time`, `front`) with `from ≤ time ≤ to`, and its halves.
pub fn wave_speed_in(time: &[f64], front: &[f64], (from, to): (f64, f64)) -> Result<WindowedSpeed> {
    let (t, d): (Vec<f64>, Vec<f64>) = time
        .iter()
        .zip(front)
        .filter(|(t, _)| **t >= from && **t <= to)
        .map(|(t, d)| (*t, *d))
        .unzip();
    let fit = wave_speed(&t, &d)?;
    let n = t.len();
    let half = n / 2;
    let speed = |r: std::ops::Range<usize>| {
        wave_speed(&t[r.clone()], &d[r])
            .map(|f| f.speed)
            .unwrap_or(f64::NAN)
    };
    Ok(WindowedSpeed {
        fit,
        early: speed(0..half.max(3).min(n)),
        late: speed(half.min(n.saturating_sub(3))..n),
        time: t,
        front: d,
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

    #[test]
    fn a_window_fits_only_its_points_and_halves_show_a_bend() {
        // A front at 30 m/s until 1 ms, then 10 m/s: the window before the bend fits 30 m/s with
        // equal halves; a window across it gives a late half slower than the early one.
        let t: Vec<f64> = (0..50).map(|i| i as f64 * 4e-5).collect();
        let x: Vec<f64> = t
            .iter()
            .map(|&s| 0.06 - 30.0 * s.min(1e-3) - 10.0 * (s - 1e-3).max(0.0))
            .collect();
        let w = wave_speed_in(&t, &x, (0.0, 1e-3)).unwrap();
        assert_eq!(w.time.len(), 26);
        assert!((w.fit.speed - 30.0).abs() < 1e-9 && (w.early - 30.0).abs() < 1e-9);
        assert!((w.late - 30.0).abs() < 1e-9);
        let all = wave_speed_in(&t, &x, (0.0, f64::INFINITY)).unwrap();
        assert!(
            all.early > 25.0 && all.late < 15.0,
            "{} {}",
            all.early,
            all.late
        );
        assert!(wave_speed_in(&t, &x, (1.0, 2.0)).is_err());
    }
}
