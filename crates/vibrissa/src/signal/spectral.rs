//! Power spectral densities (Welch 1967) and spectrograms of sampled signals (Fig. 8C–D), on the
//! `realfft` real-to-complex FFT.
//!
//! Both follow scipy.signal's `_spectral_helper` exactly: segments of `nperseg` samples every
//! `nperseg − noverlap` samples (no boundary extension, no padding of the last segment), the mean of
//! each segment removed (`detrend='constant'`), a periodic Hann window w, an FFT of `nfft` points
//! (zero-padded when `nfft > nperseg`), and the one-sided density
//!
//! P(f_k) = c_k |Σ_n w_n (x_n − x̄) e^{−2πikn/nfft}|² / (fs Σ_n w_n²),   f_k = k·fs/nfft,
//!
//! with c_k = 2 except at f = 0 and, for even `nfft`, at fs/2 (c_k = 1). Units: the square of the
//! signal's unit per Hz (N²·m²/Hz for a torque in N·m). By Parseval, Σ_k P(f_k)·fs/nfft equals the
//! mean over segments of Σ_n (w_n (x_n − x̄))² / Σ_n w_n², which is the variance for a window much
//! longer than the signal's periods.

use crate::error::{Error, Result, require_positive};
use realfft::RealFftPlanner;

/// The periodic Hann window of length n, w_k = ½(1 − cos(2πk/n)): scipy's `get_window('hann', n)`.
pub fn hann_periodic(n: usize) -> Vec<f64> {
    (0..n)
        .map(|k| 0.5 - 0.5 * (2.0 * std::f64::consts::PI * k as f64 / n as f64).cos())
        .collect()
}

/// Validated segmenting of one spectral estimate.
struct Plan {
    nperseg: usize,
    step: usize,
    nfft: usize,
    window: Vec<f64>,
    scale: f64,
}

impl Plan {
    fn new(
        len: usize,
        fs: f64,
        nperseg: usize,
        noverlap: Option<usize>,
        default_overlap: fn(usize) -> usize,
        nfft: Option<usize>,
    ) -> Result<Self> {
        require_positive("fs", fs)?;
        if len == 0 {
            return Err(Error::invalid("signal length", 0, "at least 1 sample"));
        }
        if nperseg == 0 {
            return Err(Error::invalid("nperseg", 0, "at least 1 sample"));
        }
        // scipy warns and shortens the segment to the signal when nperseg > len(x).
        let nperseg = nperseg.min(len);
        let noverlap = noverlap.unwrap_or(default_overlap(nperseg));
        if noverlap >= nperseg {
            return Err(Error::invalid(
                "noverlap",
                noverlap,
                format!("less than nperseg = {nperseg}"),
            ));
        }
        let nfft = nfft.unwrap_or(nperseg);
        if nfft < nperseg {
            return Err(Error::invalid(
                "nfft",
                nfft,
                format!("at least nperseg = {nperseg}"),
            ));
        }
        let window = hann_periodic(nperseg);
        let scale = 1.0 / (fs * window.iter().map(|w| w * w).sum::<f64>());
        Ok(Self {
            nperseg,
            step: nperseg - noverlap,
            nfft,
            window,
            scale,
        })
    }

    /// Start indices of the segments: scipy's (len − noverlap) // step segments.
    fn starts(&self, len: usize) -> impl Iterator<Item = usize> + '_ {
        let noverlap = self.nperseg - self.step;
        let count = (len - noverlap) / self.step;
        (0..count).map(move |k| k * self.step)
    }

    fn frequencies(&self, fs: f64) -> Vec<f64> {
        (0..self.nfft / 2 + 1)
            .map(|k| k as f64 * fs / self.nfft as f64)
            .collect()
    }

    /// The one-sided density of each segment, in segment order.
    fn segment_densities(&self, x: &[f64]) -> Result<Vec<Vec<f64>>> {
        let mut planner = RealFftPlanner::<f64>::new();
        let fft = planner.plan_fft_forward(self.nfft);
        let mut input = fft.make_input_vec();
        let mut spectrum = fft.make_output_vec();
        let nf = self.nfft / 2 + 1;
        let mut out = Vec::new();
        for start in self.starts(x.len()) {
            let seg = &x[start..start + self.nperseg];
            let mean = seg.iter().sum::<f64>() / self.nperseg as f64;
            input.iter_mut().for_each(|v| *v = 0.0);
            for ((v, s), w) in input.iter_mut().zip(seg).zip(&self.window) {
                *v = (s - mean) * w;
            }
            fft.process(&mut input, &mut spectrum)
                .map_err(|e| Error::Numerical {
                    context: "FFT",
                    detail: e.to_string(),
                })?;
            let mut p: Vec<f64> = spectrum.iter().map(|c| c.norm_sqr() * self.scale).collect();
            let last_doubled = if self.nfft % 2 == 0 { nf - 1 } else { nf };
            for v in p.iter_mut().take(last_doubled).skip(1) {
                *v *= 2.0;
            }
            out.push(p);
        }
        Ok(out)
    }
}

/// Welch's power spectral density of `x` sampled at `fs` (Hz): scipy's
/// `welch(x, fs, window='hann', nperseg=nperseg, noverlap=noverlap)` with its defaults
/// (`noverlap = nperseg // 2`, `detrend='constant'`, one-sided, `scaling='density'`, mean of the
/// segments). Returns (f, Pxx): f in Hz (nperseg/2 + 1 values from 0 to fs/2), Pxx in
/// (unit of x)²/Hz. As scipy does, `nperseg` larger than `x` is shortened to `x.len()`.
///
/// # Errors
/// [`Error::InvalidParameter`] for an empty `x`, `nperseg = 0`, `noverlap ≥ nperseg`, or a bad `fs`.
pub fn welch(
    x: &[f64],
    fs: f64,
    nperseg: usize,
    noverlap: Option<usize>,
) -> Result<(Vec<f64>, Vec<f64>)> {
    welch_nfft(x, fs, nperseg, noverlap, None)
}

/// [`welch`] with each windowed segment zero-padded to `nfft ≥ nperseg` points (scipy's `nfft`):
/// the same density sampled on the finer grid f_k = k·fs/nfft (k = 0..=nfft/2). `None` means
/// `nfft = nperseg`.
///
/// # Errors
/// As [`welch`], and for `nfft < nperseg`.
pub fn welch_nfft(
    x: &[f64],
    fs: f64,
    nperseg: usize,
    noverlap: Option<usize>,
    nfft: Option<usize>,
) -> Result<(Vec<f64>, Vec<f64>)> {
    let plan = Plan::new(x.len(), fs, nperseg, noverlap, |n| n / 2, nfft)?;
    let segments = plan.segment_densities(x)?;
    let mut pxx = vec![0.0; plan.nfft / 2 + 1];
    for p in &segments {
        for (a, v) in pxx.iter_mut().zip(p) {
            *a += v;
        }
    }
    let count = segments.len() as f64;
    pxx.iter_mut().for_each(|v| *v /= count);
    Ok((plan.frequencies(fs), pxx))
}

/// A spectrogram: the density of successive segments, scipy's (f, t, Sxx).
#[derive(Debug, Clone, PartialEq)]
pub struct Spectrogram {
    /// Frequencies (Hz), nfft/2 + 1 values from 0 to fs/2.
    pub f: Vec<f64>,
    /// Segment centres (s), measured from the first sample: (nperseg/2 + k·step)/fs.
    pub t: Vec<f64>,
    /// Density, `sxx[i][j]` at frequency `f[i]` and time `t[j]` (scipy's shape (len f, len t)), in
    /// (unit of x)²/Hz.
    pub sxx: Vec<Vec<f64>>,
}

/// The spectrogram of `x` sampled at `fs` (Hz): scipy's
/// `spectrogram(x, fs, window='hann', nperseg=nperseg, noverlap=noverlap, nfft=nfft)` (default
/// `noverlap = nperseg // 8`, `detrend='constant'`, one-sided, `scaling='density'`, `mode='psd'`).
/// Note that scipy's own default window is a Tukey(0.25) window; vibrissa uses the Hann window of
/// [`welch`] so that a spectrogram column and a Welch segment agree.
///
/// # Errors
/// As [`welch_nfft`].
pub fn spectrogram(
    x: &[f64],
    fs: f64,
    nperseg: usize,
    noverlap: Option<usize>,
    nfft: Option<usize>,
) -> Result<Spectrogram> {
    let plan = Plan::new(x.len(), fs, nperseg, noverlap, |n| n / 8, nfft)?;
    let segments = plan.segment_densities(x)?;
    let t: Vec<f64> = plan
        .starts(x.len())
        .map(|s| (plan.nperseg as f64 / 2.0 + s as f64) / fs)
        .collect();
    let f = plan.frequencies(fs);
    let sxx = (0..f.len())
        .map(|i| segments.iter().map(|p| p[i]).collect())
        .collect();
    Ok(Spectrogram { f, t, sxx })
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    fn assert_rel(got: f64, want: f64, tol: f64) {
        assert!(
            (got - want).abs() <= tol * want.abs().max(1e-300),
            "{got} vs {want}"
        );
    }

    /// x[n] = 2 sin(2π·50 n/fs) + 0.5 sin(2π·123 n/fs) + 0.1 n/fs, n = 0..999, fs = 1000 Hz.
    fn reference_signal() -> Vec<f64> {
        let fs = 1000.0;
        (0..1000)
            .map(|n| {
                let t = n as f64 / fs;
                2.0 * (2.0 * PI * 50.0 * t).sin() + 0.5 * (2.0 * PI * 123.0 * t).sin() + 0.1 * t
            })
            .collect()
    }

    // scipy 1.17.1: f, P = scipy.signal.welch(x, 1000.0, nperseg=128), then P[[0, 1, 6, 7, 16, 64]];
    // and welch(x, 1000.0, nperseg=100, noverlap=30, nfft=255), P[[0, 1, 13, 31, 127]].
    // Relative tolerance 1e-10 (the smallest values, ~1e-13, are rounding noise and checked loosely).
    #[test]
    fn welch_matches_scipy() {
        let x = reference_signal();
        let (f, p) = welch(&x, 1000.0, 128, None).unwrap();
        assert_eq!(f.len(), 65);
        assert_eq!(f[7], 54.6875);
        let want = [
            (0, 0.0004397876988909512),
            (1, 0.00018689659986942134),
            (6, 0.1385372938870892),
            (7, 0.1060759799921795),
            (16, 0.00979640285179413),
        ];
        for (i, w) in want {
            assert_rel(p[i], w, 1e-10);
        }
        assert!(p[64] < 1e-11);
        let (f, p) = welch_nfft(&x, 1000.0, 100, Some(30), Some(255)).unwrap();
        assert_eq!(f.len(), 128);
        assert_rel(f[13], 50.98039215686274, 1e-14);
        for (i, w) in [
            (0, 4.0849647167869726e-06),
            (1, 1.038809542047389e-05),
            (13, 0.13171726407356688),
            (31, 0.008117834970258097),
        ] {
            assert_rel(p[i], w, 1e-10);
        }
    }

    // scipy 1.17.1: f, t, S = scipy.signal.spectrogram(x, 1000.0, window='hann', nperseg=64, noverlap=48);
    // S.shape = (33, 59), t[0] = 0.032, t[1] = 0.048, t[-1] = 0.96, and S[i, j] below.
    #[test]
    fn spectrogram_matches_scipy() {
        let x = reference_signal();
        let s = spectrogram(&x, 1000.0, 64, Some(48), None).unwrap();
        assert_eq!((s.f.len(), s.t.len()), (33, 59));
        assert_rel(s.t[0], 0.032, 1e-14);
        assert_rel(s.t[1], 0.048, 1e-14);
        assert_rel(s.t[58], 0.96, 1e-14);
        for (i, j, w) in [
            (0, 0, 0.00018868730286983744),
            (3, 0, 0.08109882720393966),
            (3, 5, 0.08105487205373073),
            (8, 20, 0.00524259172498637),
            (1, 58, 3.655249582433754e-05),
        ] {
            assert_rel(s.sxx[i][j], w, 1e-10);
        }
    }

    // A sinusoid of amplitude A at a bin frequency: the peak sits at that bin, and by Parseval the
    // integral of the density equals Σ(w x)²/Σw² per segment (exact), which is A²/2 for a window of
    // many periods (to the window's leakage of the mean, here < 1e-3 relative).
    #[test]
    fn sinusoid_peak_and_power() {
        let fs = 2048.0;
        let a = 3.0;
        let f0 = 200.0; // bin 50 of nperseg = 512
        let x: Vec<f64> = (0..8192)
            .map(|n| a * (2.0 * PI * f0 * n as f64 / fs + 0.3).sin())
            .collect();
        let nperseg = 512;
        let (f, p) = welch(&x, fs, nperseg, None).unwrap();
        let k = p
            .iter()
            .enumerate()
            .max_by(|a, b| a.1.total_cmp(b.1))
            .unwrap()
            .0;
        assert_eq!(f[k], f0);
        let df = fs / nperseg as f64;
        let power: f64 = p.iter().sum::<f64>() * df;
        // Exact Parseval identity, segment by segment.
        let w = hann_periodic(nperseg);
        let sw2: f64 = w.iter().map(|v| v * v).sum();
        let step = nperseg / 2;
        let nseg = (x.len() - step) / step;
        let mut direct = 0.0;
        for s in 0..nseg {
            let seg = &x[s * step..s * step + nperseg];
            let m = seg.iter().sum::<f64>() / nperseg as f64;
            direct += seg
                .iter()
                .zip(&w)
                .map(|(v, wi)| ((v - m) * wi).powi(2))
                .sum::<f64>()
                / sw2;
        }
        direct /= nseg as f64;
        assert_rel(power, direct, 1e-12);
        assert_rel(power, a * a / 2.0, 1e-3);
    }

    #[test]
    fn bad_parameters_are_errors() {
        let x = reference_signal();
        assert!(welch(&[], 1000.0, 8, None).is_err());
        assert!(welch(&x, 1000.0, 0, None).is_err());
        assert!(welch(&x, 1000.0, 64, Some(64)).is_err());
        assert!(welch(&x, -1.0, 64, None).is_err());
        assert!(welch_nfft(&x, 1000.0, 64, None, Some(32)).is_err());
        // nperseg longer than the signal is shortened, as scipy does.
        let (f, _) = welch(&x[..10], 1000.0, 64, None).unwrap();
        assert_eq!(f.len(), 6);
    }
}
