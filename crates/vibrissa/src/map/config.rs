//! The settings of a map, the thresholds σ_w and σ_M̃ (§3.4), the warm-up before each onset, and
//! the parts of a cell that every engine shares.

use crate::detect::{NoiseMeasure, noise_level};
use crate::dynamics::whisking::Whisking;
use crate::error::{Error, Result};
use crate::numeric::sampling::TimeWindow;
use crate::signal::filter::{Band, FilterSpec, Sos, sosfilt};

/// Whole whisking cycles over which σ_w and σ_M̃ are measured.
pub const SIGMA_CYCLES: usize = 4;
/// The warm-up before each onset lasts at least this many time constants 1/(2πf_low) of the filter.
pub const WARM_UP_TIME_CONSTANTS: f64 = 10.0;

/// The settings of a map (the paper's with [`MapConfig::paper`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MapConfig {
    /// The whisking program (paper: 15 Hz, 10°).
    pub whisking: Whisking,
    /// Number of clamped–free modes (whisking in air).
    pub n_free: usize,
    /// Number of clamped–pinned modes (in contact).
    pub n_pinned: usize,
    /// Sampling rate of the torque (Hz).
    pub rate: f64,
    /// The filter that makes M̃ (paper: first order, 80–1000 Hz, causal).
    pub filter: FilterSpec,
    /// Threshold factor k (paper: 3).
    pub factor: f64,
    /// Longest detection delay searched (s); `None`: until the contact ends.
    pub max_delay_s: Option<f64>,
    /// RMS of the white sensor noise added to the torque (N·m); 0 for none.
    pub noise_rms: f64,
    /// Seed of the noise.
    pub seed: u64,
}

/// The largest threshold factor k taken: at k = 1000 no contact of the linear model is detected.
pub const MAX_THRESHOLD_FACTOR: f64 = 1000.0;
/// The largest sensor noise taken (N·m): 1 N·m, 10⁵ times the whisker's torques (µN·m).
pub const MAX_NOISE_NM: f64 = 1.0;

impl MapConfig {
    /// The paper's settings (§3.4): 15 Hz and 10° whisking, first-order 80–1000 Hz causal band-pass,
    /// k = 3, no noise; 20 + 20 modes at 50 kHz.
    pub fn paper() -> Self {
        MapConfig {
            whisking: Whisking::paper(),
            n_free: 20,
            n_pinned: 20,
            rate: 50e3,
            filter: FilterSpec::default(),
            factor: 3.0,
            max_delay_s: None,
            noise_rms: 0.0,
            seed: 0,
        }
    }
}

impl MapConfig {
    /// Checks the settings every engine needs: whisking, rate (finite, at least twice f_w), a causal
    /// filter, the threshold factor, the window and the noise level.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] naming the setting.
    pub fn validate(&self) -> Result<()> {
        let c = self;
        c.whisking.validate()?;
        crate::numeric::sampling::check_rate("rate", c.rate)?;
        if c.filter.zero_phase {
            return Err(Error::invalid(
                "filter",
                "zero-phase",
                "causal (a detector cannot look ahead)",
            ));
        }
        if !(c.factor.is_finite() && c.factor > 0.0 && c.factor <= MAX_THRESHOLD_FACTOR) {
            return Err(Error::invalid(
                "threshold",
                c.factor,
                format!("in (0, {MAX_THRESHOLD_FACTOR}]"),
            ));
        }
        if let Some(w) = c.max_delay_s {
            if !(w.is_finite() && w > 0.0) {
                return Err(Error::invalid("window", w, "finite and > 0 s"));
            }
        }
        if !(c.noise_rms.is_finite() && (0.0..=MAX_NOISE_NM).contains(&c.noise_rms)) {
            return Err(Error::invalid(
                "noise",
                c.noise_rms,
                format!("in [0, {MAX_NOISE_NM}] N·m"),
            ));
        }
        if c.whisking.frequency * 2.0 > c.rate {
            return Err(Error::invalid(
                "rate",
                c.rate,
                "at least twice the whisking frequency",
            ));
        }
        Ok(())
    }

    /// The times of the threshold trace: `n_warm` warm-up cycles, then [`SIGMA_CYCLES`] whole cycles,
    /// sampled at the rate from t = 0.
    pub(crate) fn threshold_times(&self, n_warm: usize) -> Vec<f64> {
        let total = (n_warm + SIGMA_CYCLES) as f64 / self.whisking.frequency;
        let n = (total * self.rate).ceil() as usize + 2;
        (0..n).map(|i| i as f64 / self.rate).collect()
    }

    /// σ_w and σ_M̃ (§3.4) from a steady free-whisking `torque` sampled at
    /// [`MapConfig::threshold_times`]: the standard deviations over the whole cycles after the warm-up,
    /// of the torque and of its causal filtering by `sos`.
    pub(crate) fn thresholds(
        &self,
        torque: &[f64],
        sos: &Sos,
        n_warm: usize,
    ) -> Result<(f64, f64)> {
        let period = 1.0 / self.whisking.frequency;
        let total = (n_warm + SIGMA_CYCLES) as f64 * period;
        let filtered = sosfilt(sos, torque);
        let window = TimeWindow::new(n_warm as f64 * period, total + 0.5 / self.rate);
        let f = self.whisking.frequency;
        let sigma = |x: &[f64]| noise_level(x, self.rate, 0.0, window, f, NoiseMeasure::StdDev);
        Ok((sigma(torque)?, sigma(&filtered)?))
    }
}

/// Checks a cell's phase R = φ_c/φ₀: in (−1, 1).
pub(crate) fn check_phase(phase: f64) -> Result<()> {
    if phase.is_finite() && phase > -1.0 && phase < 1.0 {
        Ok(())
    } else {
        Err(Error::invalid("phase", phase, "in (−1, 1) (φ_c/φ0)"))
    }
}

/// How long after its onset a cell's contact is searched (s): until the rigid whisker leaves the
/// object, φ falling back to φ_c at phase π − asin(R) after asin(R), or the window if shorter.
pub(crate) fn contact_span(phase: f64, whisking: &Whisking, max_delay_s: Option<f64>) -> f64 {
    let theta = phase.asin();
    let contact_len = (std::f64::consts::PI - 2.0 * theta) / whisking.omega();
    match max_delay_s {
        Some(win) => contact_len.min(win),
        None => contact_len,
    }
}

/// The steady free-whisking torque M_ss(t) = a·sin(Ωt + ψ) + b·cos(Ωt + ψ) (N·m): linear in φ, it is a
/// sinusoid at the whisking frequency.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SteadyTorque {
    /// a (N·m).
    pub sin: f64,
    /// b (N·m).
    pub cos: f64,
}

impl SteadyTorque {
    /// M_ss(t) under the whisking program `w` (its Ω and ψ).
    pub fn at(&self, w: &Whisking, t: f64) -> f64 {
        let x = w.omega() * t + w.phase;
        self.sin * x.sin() + self.cos * x.cos()
    }
}

/// The whole-cycle warm-up before each onset: at least one whisking cycle and at least
/// [`WARM_UP_TIME_CONSTANTS`] time constants of the filter's lowest cut-off.
pub fn warm_up_cycles(whisking: &Whisking, filter: &FilterSpec) -> usize {
    let f_low = match filter.band {
        Band::Lowpass(f) | Band::Highpass(f) | Band::Bandpass(f, _) => f,
    };
    let tau = 1.0 / (2.0 * std::f64::consts::PI * f_low.max(f64::MIN_POSITIVE));
    ((WARM_UP_TIME_CONSTANTS * tau * whisking.frequency).ceil() as usize).clamp(1, 1000)
}
