//! `vibrissa detect`: the two contact detectors of §3.4 on a torque trace: σ_w and σ_M̃ from free
//! whisking, and per contact onset τ_M (M > kσ_w) and τ_M̃ (M̃ > kσ_M̃), or undetected.

use crate::output::{emit, num};
use crate::trace_arg::TraceArgs;
use serde_json::{Value, json};
use vibrissa::Error;
use vibrissa::detect::{Contact, Crossing, DetectionConfig, NoiseMeasure, detect_contacts};
use vibrissa::numeric::sampling::TimeWindow;

/// Flags of `vibrissa detect`.
#[derive(clap::Args)]
pub struct Args {
    #[command(flatten)]
    trace: TraceArgs,
    /// Contact onsets (s), comma-separated: 0.18,0.25 or 180ms,250ms.
    #[arg(long, value_name = "T1,T2,...", value_delimiter = ',', required = true, value_parser = crate::units::time, allow_hyphen_values = true)]
    onsets: Vec<f64>,
    /// Contact ends (s), one per onset: a contact not detected before it ends is undetected.
    #[arg(long, value_name = "E1,E2,...", value_delimiter = ',', value_parser = crate::units::time, allow_hyphen_values = true)]
    ends: Vec<f64>,
    /// Start of the free-whisking window (s); default: the first sample. The causal filter starts
    /// from rest: if the record starts with an offset, begin after its transient (~10 ms at 80 Hz).
    #[arg(long, value_name = "T", value_parser = crate::units::time, allow_hyphen_values = true)]
    free_from: Option<f64>,
    /// End of the free-whisking window (s); default: the first onset. σ is measured over the whole
    /// whisking cycles that fit in the window.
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
    /// Print a JSON summary.
    #[arg(long)]
    json: bool,
}

fn opt(x: Option<f64>) -> Value {
    x.map_or(Value::Null, num)
}

pub fn run(a: &Args) -> anyhow::Result<()> {
    let tr = a.trace.load()?;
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
    let config = DetectionConfig {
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
    };
    let rep = detect_contacts(&tr.x, tr.fs, tr.t0, &contacts, &config)?;
    let u = &tr.unit;
    let v = json!({
        "sigma_w_Nm": num(rep.sigma_w),
        "sigma_filtered_Nm": num(rep.sigma_filtered),
        "threshold_factor": num(a.threshold),
        "filled_samples": tr.filled,
        "comparison": if a.abs { "abs" } else { "signed" },
        "noise_measure": if a.peak_amplitude { "peak_amplitude" } else { "std" },
        "free_window_s": [num(free.start_s), num(free.end_s)],
        "whisking_frequency_hz": num(a.frequency),
        "filter": {
            "order": a.filter.order,
            "band_hz": [num(a.filter.band.0), num(a.filter.band.1)],
            "zero_phase": a.filter.zero_phase,
        },
        "detections": rep.detections.iter().map(|d| json!({
            "onset_s": num(d.onset_s),
            "tau_total_s": opt(d.tau_total_s),
            "tau_filtered_s": opt(d.tau_filtered_s),
        })).collect::<Vec<_>>(),
    });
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
