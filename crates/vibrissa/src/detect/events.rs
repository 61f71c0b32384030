//! Contacts found in a record whose onsets are not known (§3.4 run forward over a whole recording):
//! after a free-whisking calibration window, every interval where the total torque M exceeds kσ_w, and
//! every interval where the band-passed torque M̃ exceeds kσ_M̃, with the same σ, filter and threshold
//! as [`super::detect_contacts`]. Crossings closer together than a hold time are one contact (the
//! bounces of one impact for M, the half-periods of its ringing for M̃); a contact's release is the
//! first sample after its last supra-threshold sample.
//!
//! - [`threshold_intervals`]: the intervals of one signal above one level (the pure core).
//! - [`find_contacts`]: both detectors of the paper on one trace, σ from its free-whisking window.
//! - [`match_truth`]: the detection delay of each found contact against known onsets, when there are.
//!
//! What the two detectors' releases mean differs: M stays above kσ_w while the object pushes the whisker,
//! so its release is the detachment (to within the time M takes to fall back under the threshold); M̃
//! is a band-pass of M and falls back under kσ_M̃ once the impact's vibration has rung down, so its
//! release ends the onset's burst, not the contact. A detachment also rings, and is then found by M̃
//! as a contact of its own unless it comes within the hold time of the onset's burst.

use super::{Crossing, DetectionConfig, noise_level};
use crate::error::{Error, Result, require_positive};
use crate::numeric::sampling::{Sampling, require_finite};
use crate::signal::filter::Band;

/// One interval of a signal above its threshold.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FoundContact {
    /// Time of the first sample above the threshold (s).
    pub onset_s: f64,
    /// Time of the first sample after the last one above the threshold (s); `None` when the signal
    /// is still above it at the end of the record.
    pub release_s: Option<f64>,
    /// The largest value compared with the threshold over the interval (x, or |x| with
    /// [`Crossing::Absolute`]), in the signal's unit.
    pub peak: f64,
}

/// The intervals where x (or |x|) exceeds `level` among samples `from..` of `x` (sample i at
/// t0 + i/fs): each starts at a sample above the level and ends at the first sample below it that is
/// followed by at least `hold` samples at or below the level (or by the end of the record). Two runs
/// above the level separated by at most `hold` samples at or below it are one interval.
///
/// # Errors
/// [`Error::InvalidParameter`] for a `fs` that is not finite and positive, a level that is not finite
/// and ≥ 0, a non-finite sample, or `from` beyond the record.
pub fn threshold_intervals(
    x: &[f64],
    fs: f64,
    t0: f64,
    from: usize,
    level: f64,
    crossing: Crossing,
    hold: usize,
) -> Result<Vec<FoundContact>> {
    require_positive("fs", fs)?;
    if !(level.is_finite() && level >= 0.0) {
        return Err(Error::invalid("threshold level", level, "finite and >= 0"));
    }
    if from > x.len() {
        return Err(Error::invalid(
            "search start",
            from,
            format!("a sample index within the record, at most {}", x.len()),
        ));
    }
    require_finite("signal", x, Sampling::new(fs, t0))?;
    let time = |i: usize| t0 + i as f64 / fs;
    let value = |v: f64| match crossing {
        Crossing::Signed => v,
        Crossing::Absolute => v.abs(),
    };
    let mut out: Vec<FoundContact> = Vec::new();
    // The open interval: its first and last samples above the level, and its peak.
    let mut open: Option<(usize, usize, f64)> = None;
    for (i, &v) in x.iter().enumerate().skip(from) {
        let v = value(v);
        if v > level {
            open = Some(match open {
                Some((first, _, peak)) => (first, i, peak.max(v)),
                None => (i, i, v),
            });
        } else if let Some((first, last, peak)) = open
            && i - last > hold
        {
            out.push(FoundContact {
                onset_s: time(first),
                release_s: Some(time(last + 1)),
                peak,
            });
            open = None;
        }
    }
    if let Some((first, last, peak)) = open {
        out.push(FoundContact {
            onset_s: time(first),
            release_s: (last + 1 < x.len()).then(|| time(last + 1)),
            peak,
        });
    }
    Ok(out)
}

/// How contacts are searched for in a record.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FindConfig {
    /// The detectors' settings: free-whisking window (σ is measured there, and the search starts at
    /// its end), f_w, filter, factor k, signed or absolute comparison, σ measure. `max_delay_s` bounds
    /// the delay [`match_truth`] accepts.
    pub detection: DetectionConfig,
    /// Crossings of M separated by at most this long below kσ_w are one contact (s, ≥ 0).
    pub hold_total_s: f64,
    /// Crossings of M̃ separated by at most this long below kσ_M̃ are one contact (s, ≥ 0).
    pub hold_filtered_s: f64,
    /// Subtract the mean of the free-whisking window from the signal first, so that the threshold
    /// applies to the change from free whisking (for a curvature, or a torque with an offset); the
    /// paper's torque is zero at rest and needs no baseline.
    pub subtract_free_mean: bool,
}

impl FindConfig {
    /// The detectors of `detection` with the default holds: a quarter whisking period for M (the
    /// bounces of one impact, as [`crate::simulate::experiments::contact_intervals`] groups them),
    /// and one period of the pass band's centre frequency for M̃ (√(f₁f₂), 283 Hz for 80–1000 Hz:
    /// the half-periods of the impact's ringing, when M̃ dips under the threshold, are one contact,
    /// while a new impact a few ms after the ringing has died is a new one); no baseline.
    pub fn new(detection: DetectionConfig) -> Self {
        let centre = match detection.filter.band {
            Band::Bandpass(lo, hi) => (lo * hi).sqrt(),
            Band::Lowpass(f) | Band::Highpass(f) => f,
        };
        FindConfig {
            hold_total_s: 0.25 / detection.whisking_frequency_hz,
            hold_filtered_s: 1.0 / centre,
            detection,
            subtract_free_mean: false,
        }
    }

    /// [`FindConfig::new`] of the paper's detectors ([`DetectionConfig::paper`]).
    pub fn paper(free_window: crate::numeric::sampling::TimeWindow) -> Self {
        Self::new(DetectionConfig::paper(free_window))
    }
}

/// Both detectors of §3.4 run over a whole record.
#[derive(Debug, Clone, PartialEq)]
pub struct FoundContacts {
    /// The baseline subtracted (the free window's mean; 0 without [`FindConfig::subtract_free_mean`]).
    pub baseline: f64,
    /// σ_w of the signal over the free window's whole whisking cycles.
    pub sigma_w: f64,
    /// σ_M̃ of the band-passed signal over the same samples.
    pub sigma_filtered: f64,
    /// Time from which contacts are searched: the first sample after the free window (s).
    pub search_from_s: f64,
    /// The intervals of M above kσ_w.
    pub total: Vec<FoundContact>,
    /// The intervals of M̃ above kσ_M̃.
    pub filtered: Vec<FoundContact>,
}

/// Finds the contacts of a record `x` (sampled at `fs` Hz, first sample at `t0` s) without knowing
/// their onsets: σ_w and σ_M̃ over the whole whisking cycles of the free window (as
/// [`super::detect_contacts`]), then [`threshold_intervals`] of M at kσ_w and of M̃ = filter(M) at
/// kσ_M̃ from the end of the free window on, with the holds of `config`. The filter runs over the
/// whole record, so that its start-up transient has passed by the end of the free window.
///
/// # Errors
/// [`Error::InvalidParameter`] for a non-finite sample, a bad `fs`, factor, hold, filter or window.
pub fn find_contacts(x: &[f64], fs: f64, t0: f64, config: &FindConfig) -> Result<FoundContacts> {
    require_positive("fs", fs)?;
    if !t0.is_finite() {
        return Err(Error::invalid("start time", t0, "finite"));
    }
    let d = &config.detection;
    require_positive("threshold factor", d.factor)?;
    for (name, h) in [
        ("hold of M", config.hold_total_s),
        ("hold of M̃", config.hold_filtered_s),
    ] {
        if !(h.is_finite() && h >= 0.0) {
            return Err(Error::invalid(name, h, "finite and >= 0 s"));
        }
    }
    require_finite("signal", x, Sampling::new(fs, t0))?;
    let range = super::whole_cycles(x.len(), fs, t0, d.free_window, d.whisking_frequency_hz)?;
    let baseline = if config.subtract_free_mean {
        x[range.clone()].iter().sum::<f64>() / range.len() as f64
    } else {
        0.0
    };
    let m: Vec<f64> = x.iter().map(|v| v - baseline).collect();
    let filtered = d.filter.apply(&m, fs)?;
    let sigma = |s: &[f64]| noise_level(s, fs, t0, d.free_window, d.whisking_frequency_hz, d.noise);
    let sigma_w = sigma(&m)?;
    let sigma_filtered = sigma(&filtered)?;
    // The first sample after the free window (its end is excluded).
    let from = (Sampling::new(fs, t0)
        .index_at_or_after(d.free_window.end_s)
        .max(0.0) as usize)
        .min(x.len());
    let find = |s: &[f64], sig: f64, hold_s: f64| {
        let hold = (hold_s * fs).round() as usize;
        threshold_intervals(s, fs, t0, from, d.factor * sig, d.crossing, hold)
    };
    Ok(FoundContacts {
        baseline,
        sigma_w,
        sigma_filtered,
        search_from_s: t0 + from as f64 / fs,
        total: find(&m, sigma_w, config.hold_total_s)?,
        filtered: find(&filtered, sigma_filtered, config.hold_filtered_s)?,
    })
}

/// For each known contact (onsets in increasing order, with their ends when known), the index of
/// the found contact that detects it: the first one whose onset is at or after the true onset, before
/// the true contact's end, before the next true onset, and at most `max_delay_s` after the onset
/// (when given); `None` when none is. The detection delay is then `found[k].onset_s − truth.onset_s`,
/// the τ of [`super::detection_time`] when the signal is below the threshold at the true onset. Each
/// found contact detects at most one known contact.
///
/// # Errors
/// [`Error::InvalidParameter`] for onsets that are not finite and increasing, an end not after its
/// onset, or a `max_delay_s` that is not finite and > 0.
pub fn match_truth(
    found: &[FoundContact],
    truth: &[super::Contact],
    max_delay_s: Option<f64>,
) -> Result<Vec<Option<usize>>> {
    if let Some(w) = max_delay_s {
        require_positive("detection window", w)?;
    }
    for (k, c) in truth.iter().enumerate() {
        if !c.onset_s.is_finite() || (k > 0 && c.onset_s <= truth[k - 1].onset_s) {
            return Err(Error::invalid(
                "true onsets",
                c.onset_s,
                "finite times in increasing order",
            ));
        }
        if let Some(end) = c.end_s
            && !(end.is_finite() && end > c.onset_s)
        {
            return Err(Error::invalid(
                "true contact end",
                end,
                format!("a time after its onset {} s", c.onset_s),
            ));
        }
    }
    let mut next = 0; // found contacts before this one are taken or too early
    Ok(truth
        .iter()
        .enumerate()
        .map(|(k, c)| {
            let mut limit = truth.get(k + 1).map_or(f64::INFINITY, |n| n.onset_s);
            if let Some(end) = c.end_s {
                limit = limit.min(end);
            }
            if let Some(w) = max_delay_s {
                limit = limit.min(c.onset_s + w + 1e-12);
            }
            while next < found.len() && found[next].onset_s < c.onset_s {
                next += 1;
            }
            let hit = (next < found.len() && found[next].onset_s < limit).then_some(next);
            if hit.is_some() {
                next += 1;
            }
            hit
        })
        .collect())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::detect::{Contact, detect_contacts};
    use crate::numeric::sampling::TimeWindow;
    use std::f64::consts::PI;

    #[test]
    fn intervals_of_a_known_square_signal() {
        // Above 0.5 at samples 10..20 and 23..30 (a gap of 3 samples), and 60..: with a hold of 3 the
        // first two runs are one interval, with a hold of 2 they are two.
        let x: Vec<f64> = (0..80)
            .map(|i| {
                if (10..20).contains(&i) || (23..30).contains(&i) || i >= 60 {
                    1.0 + i as f64 / 100.0
                } else {
                    0.0
                }
            })
            .collect();
        let fs = 1000.0;
        let one = threshold_intervals(&x, fs, 0.5, 0, 0.5, Crossing::Signed, 3).unwrap();
        assert_eq!(one.len(), 2);
        assert!((one[0].onset_s - 0.510).abs() < 1e-12);
        assert!((one[0].release_s.unwrap() - 0.530).abs() < 1e-12);
        assert!((one[0].peak - 1.29).abs() < 1e-12);
        assert!((one[1].onset_s - 0.560).abs() < 1e-12);
        assert_eq!(one[1].release_s, None, "still above at the end");
        let two = threshold_intervals(&x, fs, 0.5, 0, 0.5, Crossing::Signed, 2).unwrap();
        assert_eq!(two.len(), 3);
        assert!((two[0].release_s.unwrap() - 0.520).abs() < 1e-12);
        assert!((two[1].onset_s - 0.523).abs() < 1e-12);
        // Searching from sample 15 starts inside the first run.
        let late = threshold_intervals(&x, fs, 0.5, 15, 0.5, Crossing::Signed, 3).unwrap();
        assert!((late[0].onset_s - 0.515).abs() < 1e-12);
        // Negative values cross only with |x|.
        let neg: Vec<f64> = x.iter().map(|v| -v).collect();
        assert!(
            threshold_intervals(&neg, fs, 0.0, 0, 0.5, Crossing::Signed, 3)
                .unwrap()
                .is_empty()
        );
        assert_eq!(
            threshold_intervals(&neg, fs, 0.0, 0, 0.5, Crossing::Absolute, 3)
                .unwrap()
                .len(),
            2
        );
        // Bad input.
        assert!(threshold_intervals(&x, fs, 0.0, 81, 0.5, Crossing::Signed, 3).is_err());
        assert!(threshold_intervals(&x, fs, 0.0, 0, f64::NAN, Crossing::Signed, 3).is_err());
        let mut y = x.clone();
        y[5] = f64::NAN;
        assert!(threshold_intervals(&y, fs, 0.0, 0, 0.5, Crossing::Signed, 3).is_err());
    }

    /// Whisking at 15 Hz plus three contacts, each a ramp r·(t − t_on) held for 40 ms and then
    /// released (the torque drops back to the whisking), with a damped 300 Hz burst at the onset:
    /// the analytic signal of `detect`'s own tests, now with the onsets unknown to the detector.
    fn whisking_with_contacts(t: f64, onsets: &[f64], ramps: &[f64]) -> f64 {
        let mut v = 1e-7 * (2.0 * PI * 15.0 * t).sin();
        for (&o, &r) in onsets.iter().zip(ramps) {
            let s = t - o;
            if (0.0..0.04).contains(&s) {
                v += r * s + 1.2e-7 * (-s / 3e-3).exp() * (2.0 * PI * 300.0 * s).sin();
            }
        }
        v
    }

    #[test]
    fn found_contacts_match_the_known_ones_and_their_delays() {
        let fs = 25_000.0;
        let onsets = [0.2, 0.3, 0.4];
        // Fast ramps: M crosses 3σ_w (≈ 2.1e-7 N·m) within a few ms and stays above until the release.
        let ramps = [2e-5, 3e-5, 2.5e-5];
        let x: Vec<f64> = (0..12_500)
            .map(|j| whisking_with_contacts(j as f64 / fs, &onsets, &ramps))
            .collect();
        let config = FindConfig::paper(TimeWindow::new(0.0, 0.2));
        let found = find_contacts(&x, fs, 0.0, &config).unwrap();
        // σ as `detect_contacts` measures it (the same window and filter).
        let truth: Vec<Contact> = onsets
            .iter()
            .map(|&o| Contact {
                onset_s: o,
                end_s: Some(o + 0.04),
            })
            .collect();
        let known = detect_contacts(&x, fs, 0.0, &truth, &config.detection).unwrap();
        assert_eq!(found.sigma_w, known.sigma_w);
        assert_eq!(found.sigma_filtered, known.sigma_filtered);
        assert_eq!(found.total.len(), 3, "{:?}", found.total);
        let hits = match_truth(&found.total, &truth, None).unwrap();
        let level = 3.0 * found.sigma_w;
        for (k, (&o, &r)) in onsets.iter().zip(&ramps).enumerate() {
            let f = found.total[hits[k].unwrap()];
            // The delay is the τ_M of `detect_contacts`, to rounding of the sample times.
            let tau = known.detections[k].tau_total_s.unwrap();
            assert!((f.onset_s - o - tau).abs() < 1e-9, "{f:?} vs τ = {tau}");
            // Analytically, M > level once r·s exceeds level minus the whisking and burst terms
            // (each at most 1e-7 and 1.2e-7): s within [(level − 2.2e-7)/r, (level + 2.2e-7)/r].
            let delay = f.onset_s - o;
            assert!(
                delay >= (level - 2.2e-7) / r - 1.0 / fs
                    && delay <= (level + 2.2e-7) / r + 1.0 / fs,
                "contact {k}: {delay}"
            );
            // Released at the step down at o + 40 ms, to the sample.
            assert!(
                (f.release_s.unwrap() - (o + 0.04)).abs() <= 1.0 / fs + 1e-9,
                "{f:?}"
            );
            // The peak is the torque just before the release.
            assert!((f.peak - r * 0.04).abs() < 2.5e-7, "{f:?}");
        }
        // The band-passed detector finds each onset within a quarter period of the burst (0.83 ms),
        // again the τ_M̃ of `detect_contacts`; the steps down at the releases ring as well.
        let hits = match_truth(&found.filtered, &truth, Some(0.25 / 300.0)).unwrap();
        for (k, &o) in onsets.iter().enumerate() {
            let f = found.filtered[hits[k].expect("each onset found by M̃")];
            let tau = known.detections[k].tau_filtered_s.unwrap();
            assert!((f.onset_s - o - tau).abs() < 1e-9, "{f:?} vs τ̃ = {tau}");
        }
        // Nothing before the first contact: the free window's whisking stays under 3σ.
        assert!(found.total[0].onset_s >= 0.2 && found.filtered[0].onset_s >= 0.2);
        assert!((found.search_from_s - 0.2).abs() < 1e-12);
    }

    #[test]
    fn a_record_of_free_whisking_holds_no_contact() {
        // A pure sinusoid has |x| ≤ A = √2 σ < 3σ: never above the threshold.
        let fs = 5000.0;
        let x: Vec<f64> = (0..5000)
            .map(|i| 2e-7 * (2.0 * PI * 15.0 * i as f64 / fs).sin() + 8e-7)
            .collect();
        let mut config = FindConfig::paper(TimeWindow::new(0.0, 0.4));
        config.subtract_free_mean = true;
        let found = find_contacts(&x, fs, 0.0, &config).unwrap();
        assert!((found.baseline - 8e-7).abs() < 1e-12);
        assert!(found.total.is_empty(), "{:?}", found.total);
        // Without the baseline the signal, at least 6e-7 > 3σ_w = 4.2e-7, is "in contact" throughout.
        config.subtract_free_mean = false;
        let found = find_contacts(&x, fs, 0.0, &config).unwrap();
        assert_eq!(found.total.len(), 1);
        assert_eq!(found.total[0].release_s, None);
    }

    #[test]
    fn matching_takes_each_found_contact_once_within_the_limits() {
        let f = |on: f64| FoundContact {
            onset_s: on,
            release_s: None,
            peak: 1.0,
        };
        let found = [f(0.05), f(0.11), f(0.12), f(0.31)];
        let truth = [
            Contact::at(0.1),
            Contact {
                onset_s: 0.2,
                end_s: Some(0.3),
            },
            Contact::at(0.3),
        ];
        // 0.11 detects 0.1; nothing in [0.2, 0.3); 0.31 detects 0.3 (0.12 is a second crossing of the
        // first contact and 0.05 precedes every onset).
        assert_eq!(
            match_truth(&found, &truth, None).unwrap(),
            vec![Some(1), None, Some(3)]
        );
        assert_eq!(
            match_truth(&found, &truth, Some(0.005)).unwrap(),
            vec![None, None, None]
        );
        assert!(match_truth(&found, &[Contact::at(0.2), Contact::at(0.1)], None).is_err());
        assert!(match_truth(&found, &truth, Some(0.0)).is_err());
    }
}
