//! `vibrissa detect`: the two contact detectors of §3.4 on a torque trace: σ_w and σ_M̃ from free
//! whisking, and per contact onset τ_M (M > kσ_w) and τ_M̃ (M̃ > kσ_M̃), or undetected. Without
//! `--onsets`, the contacts are found: every onset and release of M > kσ_w and of M̃ > kσ_M̃ after the
//! free-whisking window (`vibrissa::detect::events`), with their delays when `--true-onsets` are given.

use crate::output::{emit, num};
use crate::trace_arg::TraceArgs;
use serde_json::{Value, json};
use vibrissa::Error;
use vibrissa::detect::events::{FindConfig, FoundContact, find_contacts, match_truth};
use vibrissa::detect::{Contact, Crossing, DetectionConfig, NoiseMeasure, detect_contacts};
use vibrissa::numeric::sampling::TimeWindow;
use vibrissa_io::contacts::{ContactRow, write_contacts_csv};

/// Flags of `vibrissa detect`.
#[derive(clap::Args)]
pub struct Args {
    #[command(flatten)]
    trace: TraceArgs,
    /// Contact onsets (s), comma-separated: 0.18,0.25 or 180ms,250ms. Without it the contacts are
    /// found in the record after the free-whisking window (--free-until is then required).
    #[arg(long, value_name = "T1,T2,...", value_delimiter = ',', required_unless_present = "free_until", value_parser = crate::units::time, allow_hyphen_values = true)]
    onsets: Vec<f64>,
    /// Contact ends (s), one per onset: a contact not detected before it ends is undetected.
    #[arg(long, value_name = "E1,E2,...", value_delimiter = ',', value_parser = crate::units::time, allow_hyphen_values = true)]
    ends: Vec<f64>,
    /// Start of the free-whisking window (s); default: the first sample. The causal filter starts
    /// from rest: if the record starts with an offset, begin after its transient (~10 ms at 80 Hz).
    #[arg(long, value_name = "T", value_parser = crate::units::time, allow_hyphen_values = true)]
    free_from: Option<f64>,
    /// End of the free-whisking window (s); default: the first onset. σ is measured over the whole
    /// whisking cycles that fit in the window; without --onsets, contacts are searched after it.
    #[arg(long, value_name = "T", value_parser = crate::units::time, allow_hyphen_values = true)]
    free_until: Option<f64>,
    /// Whisking frequency f_w (Hz).
    #[arg(long, value_name = "F", default_value = "15", value_parser = crate::units::frequency, allow_hyphen_values = true)]
    frequency: f64,
    #[command(flatten)]
    filter: crate::args::FilterArgs,
    /// Threshold factor k: a contact is detected when M > k·σ.
    #[arg(long, value_name = "K", default_value = "3", value_parser = crate::units::number, allow_hyphen_values = true)]
    threshold: f64,
    /// Compare |M| instead of M with the threshold.
    #[arg(long)]
    abs: bool,
    /// Measure σ as the peak amplitude (max − min)/2 instead of the standard deviation.
    #[arg(long)]
    peak_amplitude: bool,
    /// Search at most this long after each onset (s).
    #[arg(long, value_name = "T", value_parser = crate::units::time, allow_hyphen_values = true)]
    window: Option<f64>,
    /// Without --onsets: crossings of M separated by at most this long under the threshold are one
    /// contact (s; the bounces of one impact). Default: a quarter whisking period.
    #[arg(long, value_name = "T", value_parser = crate::units::time, allow_hyphen_values = true, conflicts_with = "onsets")]
    hold: Option<f64>,
    /// Without --onsets: the same for the band-passed M~ (s; the ringing of one impact). Default:
    /// one period of the band's centre frequency sqrt(LOW*HIGH) (3.5 ms for 80:1000).
    #[arg(long, value_name = "T", value_parser = crate::units::time, allow_hyphen_values = true, conflicts_with = "onsets")]
    hold_filtered: Option<f64>,
    /// Without --onsets: subtract the mean of the free-whisking window first, so that the threshold
    /// applies to the change from free whisking (a curvature column, a torque with an offset).
    #[arg(long, conflicts_with = "onsets")]
    baseline: bool,
    /// Without --onsets: the known onsets (s), to report each found contact's detection delay.
    #[arg(long, value_name = "T1,T2,...", value_delimiter = ',', value_parser = crate::units::time, allow_hyphen_values = true, conflicts_with = "onsets")]
    true_onsets: Vec<f64>,
    /// Without --onsets: the known contacts' ends, one per true onset.
    #[arg(long, value_name = "E1,E2,...", value_delimiter = ',', value_parser = crate::units::time, allow_hyphen_values = true, requires = "true_onsets")]
    true_ends: Vec<f64>,
    /// Without --onsets: write the contacts found as a CSV table (detector, onset, release, ...).
    #[arg(long, value_name = "FILE.csv", conflicts_with = "onsets")]
    csv: Option<std::path::PathBuf>,
    /// Print a JSON summary.
    #[arg(long)]
    json: bool,
}

fn opt(x: Option<f64>) -> Value {
    x.map_or(Value::Null, num)
}

fn config(a: &Args, free: TimeWindow) -> DetectionConfig {
    DetectionConfig {
        free_window: free,
        whisking_frequency_hz: a.frequency,
        filter: a.filter.spec(),
        factor: a.threshold,
        crossing: if a.abs {
            Crossing::Absolute
        } else {
            Crossing::Signed
        },
        noise: if a.peak_amplitude {
            NoiseMeasure::PeakAmplitude
        } else {
            NoiseMeasure::StdDev
        },
        max_delay_s: a.window,
    }
}

/// The settings shared by both modes' JSON summaries.
fn settings_json(a: &Args, free: TimeWindow) -> Value {
    json!({
        "threshold_factor": num(a.threshold),
        "comparison": if a.abs { "abs" } else { "signed" },
        "noise_measure": if a.peak_amplitude { "peak_amplitude" } else { "std" },
        "free_window_s": [num(free.start_s), num(free.end_s)],
        "whisking_frequency_hz": num(a.frequency),
        "filter": {
            "order": a.filter.order,
            "band_hz": [num(a.filter.band.0), num(a.filter.band.1)],
            "zero_phase": a.filter.zero_phase,
        },
    })
}

pub fn run(a: &Args) -> anyhow::Result<()> {
    let tr = a.trace.load()?;
    if a.onsets.is_empty() {
        return find(a, &tr);
    }
    if !a.ends.is_empty() && a.ends.len() != a.onsets.len() {
        return Err(Error::invalid(
            "--ends",
            format!("{} values", a.ends.len()),
            format!("one end per onset ({} values)", a.onsets.len()),
        )
        .into());
    }
    let first_onset = a.onsets.iter().copied().fold(f64::INFINITY, f64::min);
    let free = TimeWindow::new(
        a.free_from.unwrap_or(tr.t0),
        a.free_until.unwrap_or(first_onset),
    );
    let contacts: Vec<Contact> = a
        .onsets
        .iter()
        .enumerate()
        .map(|(i, &onset_s)| Contact {
            onset_s,
            end_s: a.ends.get(i).copied(),
        })
        .collect();
    let config = config(a, free);
    let rep = detect_contacts(&tr.x, tr.fs, tr.t0, &contacts, &config)?;
    let u = &tr.unit;
    let mut v = settings_json(a, free);
    v["sigma_w_Nm"] = num(rep.sigma_w);
    v["sigma_filtered_Nm"] = num(rep.sigma_filtered);
    v["filled_samples"] = json!(tr.filled);
    v["detections"] = rep
        .detections
        .iter()
        .map(|d| {
            json!({
                "onset_s": num(d.onset_s),
                "tau_total_s": opt(d.tau_total_s),
                "tau_filtered_s": opt(d.tau_filtered_s),
            })
        })
        .collect();
    let show =
        |t: Option<f64>| t.map_or("undetected".to_string(), |t| format!("{:.3} ms", t * 1e3));
    let mut text = format!(
        "free whisking     [{}, {}) s at f_w = {} Hz\n\
         sigma_w           {:.6e} {u}\n\
         sigma_filtered    {:.6e} {u}  (order-{} {}-{} Hz band-pass{})\n\
         threshold         {} sigma{}\n\
         onset (s)     tau_M          tau_M~\n",
        free.start_s,
        free.end_s,
        a.frequency,
        rep.sigma_w,
        rep.sigma_filtered,
        a.filter.order,
        a.filter.band.0,
        a.filter.band.1,
        if a.filter.zero_phase {
            ", zero phase"
        } else {
            ""
        },
        a.threshold,
        if a.abs { " on |M|" } else { "" },
    );
    for d in &rep.detections {
        text.push_str(&format!(
            "{:<13} {:<14} {}\n",
            d.onset_s,
            show(d.tau_total_s),
            show(d.tau_filtered_s)
        ));
    }
    emit(a.json, &v, &text)
}

/// `detect` without `--onsets`: the contacts found after the free-whisking window.
fn find(a: &Args, tr: &crate::trace_arg::Trace) -> anyhow::Result<()> {
    let free_until = a
        .free_until
        .expect("clap requires --free-until without --onsets");
    if !a.true_ends.is_empty() && a.true_ends.len() != a.true_onsets.len() {
        return Err(Error::invalid(
            "--true-ends",
            format!("{} values", a.true_ends.len()),
            format!("one end per true onset ({} values)", a.true_onsets.len()),
        )
        .into());
    }
    let free = TimeWindow::new(a.free_from.unwrap_or(tr.t0), free_until);
    let detection = config(a, free);
    let mut cfg = FindConfig::new(detection);
    cfg.subtract_free_mean = a.baseline;
    for (flag, given, hold) in [
        ("--hold", a.hold, &mut cfg.hold_total_s),
        ("--hold-filtered", a.hold_filtered, &mut cfg.hold_filtered_s),
    ] {
        if let Some(h) = given {
            if !(h.is_finite() && h >= 0.0) {
                return Err(Error::invalid(flag, h, "finite and >= 0 (s)").into());
            }
            *hold = h;
        }
    }
    let found = find_contacts(&tr.x, tr.fs, tr.t0, &cfg)?;
    let truth: Vec<Contact> = a
        .true_onsets
        .iter()
        .enumerate()
        .map(|(i, &onset_s)| Contact {
            onset_s,
            end_s: a.true_ends.get(i).copied(),
        })
        .collect();
    let truth_flag = |e: vibrissa::Error| match e {
        vibrissa::Error::InvalidParameter {
            value, expected, ..
        } => Error::invalid("--true-onsets/--true-ends", value, expected),
        e => e,
    };
    // For each found contact, the known onset it detects.
    let detected = |list: &[FoundContact]| -> anyhow::Result<Vec<Option<f64>>> {
        let mut of = vec![None; list.len()];
        if !truth.is_empty() {
            let hits = match_truth(list, &truth, a.window).map_err(truth_flag)?;
            for (c, hit) in truth.iter().zip(hits) {
                if let Some(k) = hit {
                    of[k] = Some(c.onset_s);
                }
            }
        }
        Ok(of)
    };
    let lists = [
        ("M", &found.total, detected(&found.total)?),
        ("M~", &found.filtered, detected(&found.filtered)?),
    ];
    let mut rows = Vec::new();
    for (name, list, truths) in &lists {
        for (c, t) in list.iter().zip(truths) {
            rows.push(ContactRow {
                detector: name,
                onset_s: c.onset_s,
                release_s: c.release_s,
                peak: c.peak,
                true_onset_s: *t,
                delay_s: t.map(|t| c.onset_s - t),
            });
        }
    }
    if let Some(path) = &a.csv {
        write_contacts_csv(path, &rows)?;
    }
    let as_json = |name: &str| -> Vec<Value> {
        rows.iter()
            .filter(|r| r.detector == name)
            .map(|r| {
                json!({
                    "onset_s": num(r.onset_s),
                    "release_s": opt(r.release_s),
                    "duration_s": opt(r.release_s.map(|e| e - r.onset_s)),
                    "peak": num(r.peak),
                    "true_onset_s": opt(r.true_onset_s),
                    "delay_s": opt(r.delay_s),
                })
            })
            .collect()
    };
    let missed =
        |k: usize| (!truth.is_empty()).then(|| truth.len() - lists[k].2.iter().flatten().count());
    let mut v = settings_json(a, free);
    v["sigma_w"] = num(found.sigma_w);
    v["sigma_filtered"] = num(found.sigma_filtered);
    v["unit"] = json!(tr.unit);
    v["baseline"] = num(found.baseline);
    v["filled_samples"] = json!(tr.filled);
    v["hold_total_s"] = num(cfg.hold_total_s);
    v["hold_filtered_s"] = num(cfg.hold_filtered_s);
    v["search_from_s"] = num(found.search_from_s);
    v["contacts_total"] = json!(as_json("M"));
    v["contacts_filtered"] = json!(as_json("M~"));
    v["true_onsets_s"] = json!(truth.iter().map(|c| num(c.onset_s)).collect::<Vec<_>>());
    v["missed_total"] = json!(missed(0));
    v["missed_filtered"] = json!(missed(1));
    if let Some(p) = &a.csv {
        v["csv"] = json!(p.display().to_string());
    }
    let u = &tr.unit;
    let mut text = format!(
        "free whisking     [{}, {}) s at f_w = {} Hz; search from {} s\n\
         hold              {:.3} ms (M), {:.3} ms (M~)\n\
         sigma_w           {:.6e} {u}\n\
         sigma_filtered    {:.6e} {u}\n",
        free.start_s,
        free.end_s,
        a.frequency,
        found.search_from_s,
        cfg.hold_total_s * 1e3,
        cfg.hold_filtered_s * 1e3,
        found.sigma_w,
        found.sigma_filtered,
    );
    for (name, list, _) in &lists {
        text.push_str(&format!(
            "{} contacts where {name} > {} sigma{}\n",
            list.len(),
            a.threshold,
            if a.abs { " (|value|)" } else { "" }
        ));
    }
    text.push_str("detector  onset (s)      release (s)    delay (ms)\n");
    for r in &rows {
        text.push_str(&format!(
            "{:<9} {:<14.6} {:<14} {}\n",
            r.detector,
            r.onset_s,
            r.release_s
                .map_or("(open)".to_string(), |e| format!("{e:.6}")),
            r.delay_s
                .map_or("-".to_string(), |d| format!("{:.3}", d * 1e3)),
        ));
    }
    emit(a.json, &v, &text)
}
