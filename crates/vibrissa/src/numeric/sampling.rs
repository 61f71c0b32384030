//! The clock of a uniformly sampled trace and the one rule that turns a time into a sample index.
//!
//! Sample i is at tᵢ = `start_s` + i/fs. A time that falls on a sample up to the rounding of that
//! formula (within [`TOLERANCE_SAMPLES`] of a sample) counts as on it, so that a window given in
//! seconds selects the same samples whether its ends were computed as i/fs, as a sum of durations or
//! typed by a user.

use crate::error::{Error, Result};

/// How close (in samples) a time must be to a sample to count as falling on it.
pub const TOLERANCE_SAMPLES: f64 = 1e-6;

/// A uniformly sampled trace's clock.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sampling {
    /// Sampling rate fs (Hz), > 0.
    pub fs: f64,
    /// Time of the first sample (s).
    pub start_s: f64,
}

impl Sampling {
    /// The clock of samples at `fs` Hz starting at `start_s` seconds.
    pub fn new(fs: f64, start_s: f64) -> Self {
        Self { fs, start_s }
    }

    /// The time of sample `i` (s).
    pub fn time(&self, i: usize) -> f64 {
        self.start_s + i as f64 / self.fs
    }

    /// The position of time `t` on the sample grid, (t − start)·fs (fractional; may be negative or
    /// past the end).
    pub fn position(&self, t: f64) -> f64 {
        (t - self.start_s) * self.fs
    }

    /// The index of the first sample at or after `t` (as a float: may be negative or past the end).
    pub fn index_at_or_after(&self, t: f64) -> f64 {
        (self.position(t) - TOLERANCE_SAMPLES).ceil()
    }

    /// The index of the first sample strictly after `t` (a sample on `t` is not after it).
    pub fn index_after(&self, t: f64) -> f64 {
        self.index_at_or_before(t) + 1.0
    }

    /// The index of the last sample at or before `t`.
    pub fn index_at_or_before(&self, t: f64) -> f64 {
        (self.position(t) + TOLERANCE_SAMPLES).floor()
    }
}

/// Largest number of samples of one series computed in memory (a shock, a whisking run, rendered
/// profiles): 5·10⁷, 400 MB of f64 per column.
pub const MAX_SERIES_SAMPLES: f64 = 5.0e7;

/// The highest sampling or frame rate taken (Hz): 100 MHz, ten times the fastest high-speed
/// cameras (10 Mfps); beyond it a rate is a typing mistake, and its sample counts overflow.
pub const MAX_RATE_HZ: f64 = 1.0e8;

/// Checks a sampling rate `name` (Hz): finite, > 0 and at most [`MAX_RATE_HZ`].
pub fn check_rate(name: &str, rate: f64) -> Result<f64> {
    if rate.is_finite() && rate > 0.0 && rate <= MAX_RATE_HZ {
        Ok(rate)
    } else {
        Err(Error::invalid(
            name,
            rate,
            format!("in (0, {MAX_RATE_HZ:e}] Hz"),
        ))
    }
}

/// The number of samples, `round(duration·rate) + 1`, of a series of `duration` seconds at `rate` Hz,
/// which must span at least `min_intervals` sampling intervals and hold at most
/// [`MAX_SERIES_SAMPLES`]. Errors name `rate` or `duration` and their range.
pub fn series_length(duration: f64, rate: f64, min_intervals: usize) -> Result<usize> {
    check_rate("rate", rate)?;
    let intervals = (duration * rate).round();
    if !(duration.is_finite()
        && duration > 0.0
        && intervals >= min_intervals as f64
        && duration * rate <= MAX_SERIES_SAMPLES)
    {
        let shortest = if min_intervals > 0 {
            format!(
                "at least {min_intervals} sampling intervals ({:e} s at {rate} Hz)",
                min_intervals as f64 / rate
            )
        } else {
            "> 0 s".to_string()
        };
        return Err(Error::invalid(
            "duration",
            duration,
            format!("finite, {shortest} and at most {MAX_SERIES_SAMPLES:e} samples"),
        ));
    }
    Ok(intervals as usize + 1)
}

/// A time interval [start_s, end_s) in seconds, on the time axis of a trace.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TimeWindow {
    /// Start (s), included.
    pub start_s: f64,
    /// End (s), excluded.
    pub end_s: f64,
}

impl TimeWindow {
    /// The window [start_s, end_s).
    pub fn new(start_s: f64, end_s: f64) -> Self {
        Self { start_s, end_s }
    }
}

/// Checks that every sample of `x` (clock `sampling`) is finite, naming the first that is not and
/// its time.
pub fn require_finite(name: &str, x: &[f64], sampling: Sampling) -> Result<()> {
    match x.iter().position(|v| !v.is_finite()) {
        None => Ok(()),
        Some(i) => Err(Error::invalid(
            name,
            format!("{} at sample {i} (t = {} s)", x[i], sampling.time(i)),
            "finite numbers",
        )),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn times_on_a_sample_up_to_rounding_count_as_on_it() {
        let s = Sampling::new(50_000.0, 0.0);
        // 0.18 s is sample 9000; 0.18 computed as a sum lands a few ulps off it.
        let t = 0.1 + 0.08;
        assert_eq!(s.index_at_or_after(t), 9000.0);
        assert_eq!(s.index_at_or_before(t), 9000.0);
        assert_eq!(s.index_after(t), 9001.0);
        // Between samples: the neighbours.
        let mid = 0.18 + 0.4 / 50_000.0;
        assert_eq!(s.index_at_or_after(mid), 9001.0);
        assert_eq!(s.index_at_or_before(mid), 9000.0);
        assert_eq!(s.index_after(mid), 9001.0);
        // Before the start: negative.
        assert_eq!(s.index_at_or_after(-1e-4), -5.0);
        assert_eq!(s.time(9000), 0.18);
    }

    #[test]
    fn non_finite_samples_are_named() {
        let e = require_finite("torque", &[0.0, f64::NAN], Sampling::new(10.0, 1.0)).unwrap_err();
        assert!(e.to_string().contains("torque") && e.to_string().contains("t = 1.1 s"));
    }
}
