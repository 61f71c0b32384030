//! The spectra of a whisking run (Fig. 8C–D): the PSD of the base torque over a short window after
//! each contact onset (14.7 ms in the paper), averaged over contacts, beside the PSD of the
//! free-whisking phase; their peak frequencies (f_w in free whisking, f0 after the contacts); and the
//! spectrogram of the whole run.

use crate::error::{Error, Result, require_positive};
use crate::numeric::sampling::{Sampling, TimeWindow, require_finite};
use crate::numeric::sine_fit::SineFit;
use crate::signal::spectral::{Spectrogram, spectrogram, welch_nfft};

/// How the spectra of a run are computed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RunSpectraConfig {
    /// The free-whisking phase (s), before any contact.
    pub free_window: TimeWindow,
    /// Length of the window after each onset (s); the paper's 14.7 ms by default.
    pub contact_window_s: f64,
    /// Welch segment length for the free phase (samples); `None`: the whole free phase as one
    /// segment (the best resolution of f_w).
    pub free_nperseg: Option<usize>,
    /// The contact peak f0 is searched at and above this frequency (Hz), so that the whisking and
    /// quasi-static content below it is not taken for the vibration (default 80 Hz, the filter's low
    /// cut-off: the shock vibrations lie above 100 Hz, §3.4).
    pub f0_min_hz: f64,
    /// Spectrogram segment length (samples); `None`: the contact window's length. Segments overlap
    /// by 7/8.
    pub spectrogram_nperseg: Option<usize>,
}

impl RunSpectraConfig {
    /// The paper's settings (14.7 ms windows, f0 searched above 80 Hz) for a free-whisking window.
    pub fn paper(free_window: TimeWindow) -> Self {
        Self {
            free_window,
            contact_window_s: crate::conditions::CONTACT_PSD_WINDOW_S,
            free_nperseg: None,
            f0_min_hz: 80.0,
            spectrogram_nperseg: None,
        }
    }
}

/// The spectra of a run, on one frequency grid.
#[derive(Debug, Clone, PartialEq)]
pub struct RunSpectra {
    /// Frequencies (Hz), k·fs/nfft for k = 0..=nfft/2, with nfft the power of two at least as long
    /// as the longest segment (every segment is zero-padded to nfft).
    pub f: Vec<f64>,
    /// Welch PSD of the free-whisking phase ((unit of x)²/Hz).
    pub free_psd: Vec<f64>,
    /// Hann periodogram of each contact window, averaged over contacts ((unit of x)²/Hz); `None`
    /// without onsets.
    pub contact_psd: Option<Vec<f64>>,
    /// The whisking frequency f_w (Hz): the frequency of the least-squares sinusoid fitted to the
    /// free phase, searched within ±50 % of the highest local maximum of `free_psd` above 0 Hz;
    /// `None` when the PSD has no interior maximum or the fit fails.
    pub f_w: Option<f64>,
    /// Highest local maximum of `contact_psd` at or above `f0_min_hz` (Hz): the vibration
    /// frequency f0.
    pub f0: Option<f64>,
    /// Spectrogram of the whole run; its times are on the trace's time axis (s).
    pub spectrogram: Spectrogram,
}

/// The frequency of the highest local maximum of `p` (p[k−1] < p[k] ≥ p[k+1]) at or above `f_min`.
/// A local maximum, not the largest value, so that the flank of a stronger low-frequency lobe (the
/// quasi-static ramp of a contact) reaching past `f_min` is not taken for a peak.
fn peak(f: &[f64], p: &[f64], f_min: f64) -> Option<f64> {
    (1..p.len().saturating_sub(1))
        .filter(|&k| f[k] >= f_min && p[k - 1] < p[k] && p[k] >= p[k + 1])
        .max_by(|&a, &b| p[a].total_cmp(&p[b]))
        .map(|k| f[k])
}

/// The spectra of a run `x` sampled at `fs` (Hz) with its first sample at `t0` (s), for contacts at
/// `onsets` (s), as in Fig. 8C–D. Each contact window holds round(contact_window_s·fs) samples from
/// the first sample at or after its onset.
///
/// # Errors
/// [`Error::InvalidParameter`] for non-finite samples, a bad `fs` or window, a free phase shorter
/// than 2 samples, or an onset whose window does not fit in the trace.
pub fn run_spectra(
    x: &[f64],
    fs: f64,
    t0: f64,
    onsets: &[f64],
    config: &RunSpectraConfig,
) -> Result<RunSpectra> {
    require_positive("fs", fs)?;
    require_positive("contact window", config.contact_window_s)?;
    let clock = Sampling::new(fs, t0);
    require_finite("signal", x, clock)?;
    let n = x.len() as f64;
    let t_last = t0 + (n - 1.0) / fs;
    let TimeWindow { start_s, end_s } = config.free_window;
    let i0 = clock.index_at_or_after(start_s).max(0.0);
    let i1 = clock.index_at_or_after(end_s).min(n);
    // A window past the end of the trace (by more than a sample) is a mistake, not clipped.
    let beyond = end_s > t_last + 1.5 / fs || start_s < t0 - 0.5 / fs;
    if !(start_s.is_finite() && end_s.is_finite()) || beyond || i1 - i0 < 2.0 {
        return Err(Error::invalid(
            "free-whisking window",
            format!("[{start_s}, {end_s}) s"),
            format!("an interval of at least 2 samples inside the trace [{t0}, {t_last}] s"),
        ));
    }
    let free = &x[i0 as usize..i1 as usize];
    let nc = (config.contact_window_s * fs).round() as usize;
    if nc < 2 {
        return Err(Error::invalid(
            "contact window",
            config.contact_window_s,
            format!("at least 2 samples (≥ {} s)", 2.0 / fs),
        ));
    }
    let mut windows = Vec::with_capacity(onsets.len());
    for &on in onsets {
        let j = clock.index_at_or_after(on);
        if !(on.is_finite() && j >= 0.0 && j + nc as f64 <= n) {
            return Err(Error::invalid(
                "onset",
                on,
                format!(
                    "a time whose {} s window fits in the trace [{t0}, {t_last}] s",
                    config.contact_window_s
                ),
            ));
        }
        windows.push(&x[j as usize..j as usize + nc]);
    }
    let free_nperseg = match config.free_nperseg {
        Some(k) if !(2..=free.len()).contains(&k) => {
            return Err(Error::invalid(
                "free nperseg",
                k,
                format!("in [2, {}] (the free window's samples)", free.len()),
            ));
        }
        Some(k) => k,
        None => free.len(),
    };
    let nfft = free_nperseg.max(nc).next_power_of_two();
    let (f, free_psd) = welch_nfft(free, fs, free_nperseg, None, Some(nfft))?;
    let contact_psd = if windows.is_empty() {
        None
    } else {
        let mut acc = vec![0.0; f.len()];
        for w in &windows {
            let (_, p) = welch_nfft(w, fs, nc, None, Some(nfft))?;
            acc.iter_mut().zip(&p).for_each(|(a, v)| *a += v);
        }
        let m = windows.len() as f64;
        acc.iter_mut().for_each(|a| *a /= m);
        Some(acc)
    };
    // The PSD's highest interior maximum locates the whisking, but a free phase of a few cycles
    // resolves its frequency only to about ±2/T (the Hann window's main lobe): f_w is measured by a
    // least-squares sine fit of the free phase, its frequency searched within ±50 % of that maximum.
    let f_w = peak(&f, &free_psd, f[1]).and_then(|f_peak| {
        let t: Vec<f64> = (0..free.len())
            .map(|i| clock.time(i0 as usize + i))
            .collect();
        let w = 2.0 * std::f64::consts::PI * f_peak;
        SineFit::fit(&t, free, 0.5 * w, 1.5 * w)
            .ok()
            .map(|fit| fit.omega / (2.0 * std::f64::consts::PI))
    });
    let f0 = contact_psd
        .as_ref()
        .and_then(|p| peak(&f, p, config.f0_min_hz));
    let sp = match config.spectrogram_nperseg {
        Some(sp) if !(2..=x.len()).contains(&sp) => {
            return Err(Error::invalid(
                "nperseg",
                sp,
                format!("in [2, {}] (the trace's samples)", x.len()),
            ));
        }
        Some(sp) => sp,
        None => nc.min(x.len()),
    };
    let step = (sp / 8).max(1);
    let mut spec = spectrogram(x, fs, sp, Some(sp - step), None)?;
    spec.t.iter_mut().for_each(|t| *t += t0);
    Ok(RunSpectra {
        f,
        free_psd,
        contact_psd,
        f_w,
        f0,
        spectrogram: spec,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    // Whisking at 15 Hz throughout, and at each onset a contact ramp and a damped 300 Hz vibration
    // (decay 5 ms): the
    // free phase whisks at f_w = 15 Hz (measured by the sine fit) and the contact windows peak at
    // f0 = 300 Hz to within the resolution of the window (Hann main lobe ±136 Hz for 14.7 ms, but a
    // pure damped tone peaks within a few Hz).
    #[test]
    fn recovers_whisking_and_vibration_frequencies() {
        let fs = 25_000.0;
        let t0 = 1.0;
        let onsets = [1.25, 1.33, 1.41];
        let x: Vec<f64> = (0..12_500)
            .map(|i| {
                let t = t0 + i as f64 / fs;
                let mut v = 1e-7 * (2.0 * PI * 15.0 * t).sin();
                for &on in &onsets {
                    if t >= on {
                        let s = t - on;
                        // A contact ramp stronger than the vibration, as in a measured torque.
                        v += 2e-5 * s + 3e-7 * (-s / 5e-3).exp() * (2.0 * PI * 300.0 * s).sin();
                    }
                }
                v
            })
            .collect();
        let cfg = RunSpectraConfig::paper(TimeWindow::new(1.0, 1.2));
        let r = run_spectra(&x, fs, t0, &onsets, &cfg).unwrap();
        assert_eq!(r.f.len(), 8192 / 2 + 1);
        // A pure 15 Hz sine over 3 cycles: the sine fit recovers it to rounding, where the PSD's
        // maximum alone is only within its ±2/T = ±10 Hz main lobe.
        let f_w = r.f_w.unwrap();
        assert!((f_w - 15.0).abs() <= 1e-6, "f_w = {f_w}");
        let f0 = r.f0.unwrap();
        assert!((f0 - 300.0).abs() < 15.0, "f0 = {f0}");
        // The contact PSD at f0 dwarfs the free PSD there (the vibration is absent in free whisking).
        let k = r.f.iter().position(|&f| f == f0).unwrap();
        assert!(r.contact_psd.as_ref().unwrap()[k] > 1e3 * r.free_psd[k]);
        // Spectrogram times are on the trace's axis, and its strongest high-frequency cell after
        // the first onset is near 300 Hz.
        let s = &r.spectrogram;
        assert!(s.t[0] > t0 && *s.t.last().unwrap() < t0 + 0.5);
        let j = s.t.iter().position(|&t| t > 1.26).unwrap();
        let (ipk, _) = s
            .sxx
            .iter()
            .enumerate()
            .filter(|(i, _)| s.f[*i] >= 80.0)
            .map(|(i, row)| (i, row[j]))
            .max_by(|a, b| a.1.total_cmp(&b.1))
            .unwrap();
        assert!((s.f[ipk] - 300.0).abs() < 70.0, "{}", s.f[ipk]);
        // An onset whose window runs past the end is an error naming the onset.
        let e = run_spectra(&x, fs, t0, &[1.495], &cfg).unwrap_err();
        assert!(e.to_string().contains("onset"), "{e}");
        // Without onsets there is no contact PSD.
        let r = run_spectra(&x, fs, t0, &[], &cfg).unwrap();
        assert!(r.contact_psd.is_none() && r.f0.is_none());
    }
}
