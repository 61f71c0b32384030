//! `vibrissa spectrum`: the spectra of a whisking run (Fig. 8C–D): the PSD over a short window after
//! each contact onset, averaged over contacts, beside the PSD of free whisking, their peaks f_w and
//! f0, and the spectrogram of the run.

use crate::output::{emit, num};
use crate::trace_arg::TraceArgs;
use serde_json::{Value, json};
use std::path::PathBuf;
use vibrissa::numeric::sampling::TimeWindow;
use vibrissa::signal::{RunSpectraConfig, run_spectra};
use vibrissa_io::Table;
use vibrissa_io::plot::{Heatmap, LinePlot, Series, save_heatmap, save_line_plot};

/// Flags of `vibrissa spectrum`.
#[derive(clap::Args)]
pub struct Args {
    #[command(flatten)]
    trace: TraceArgs,
    /// Contact onsets (s), comma-separated.
    #[arg(long, value_name = "T1,T2,...", value_delimiter = ',', value_parser = crate::units::time, allow_hyphen_values = true)]
    onsets: Vec<f64>,
    /// Start of the free-whisking phase (s); default: the first sample.
    #[arg(long, value_name = "T", value_parser = crate::units::time, allow_hyphen_values = true)]
    free_from: Option<f64>,
    /// End of the free-whisking phase (s); default: the first onset, or the end of the record.
    #[arg(long, value_name = "T", value_parser = crate::units::time, allow_hyphen_values = true)]
    free_until: Option<f64>,
    /// Length of the window after each onset (s).
    #[arg(long, value_name = "T", default_value = "14.7ms", value_parser = crate::units::time, allow_hyphen_values = true)]
    window: f64,
    /// The band whose cut-offs are marked on the PSD plot (Hz); f0 is searched above its low end.
    #[arg(long, value_name = "LOW:HIGH", default_value = "80:1000", value_parser = crate::args::band)]
    band: (f64, f64),
    /// Spectrogram segment length (samples); default: the window's length.
    #[arg(long, value_name = "N")]
    nperseg: Option<usize>,
    /// Highest frequency drawn in the plots (Hz).
    #[arg(long, value_name = "F", default_value = "2kHz", value_parser = crate::units::frequency, allow_hyphen_values = true)]
    fmax: f64,
    /// Write the PSDs as a table (.csv, .npy, .npz): frequency_Hz, psd_free_*, psd_contact_*.
    #[arg(long, value_name = "FILE")]
    out: Option<PathBuf>,
    /// Plot the PSDs (.png or .svg).
    #[arg(long, value_name = "FILE")]
    plot: Option<PathBuf>,
    /// Plot the spectrogram of the run (.png or .svg), in log scale, with the onsets marked.
    #[arg(long, value_name = "FILE")]
    spectrogram: Option<PathBuf>,
    /// Print a JSON summary.
    #[arg(long)]
    json: bool,
}

pub fn run(a: &Args) -> anyhow::Result<()> {
    crate::args::check_outputs(&[
        a.out.as_deref(),
        a.plot.as_deref(),
        a.spectrogram.as_deref(),
    ])?;
    let tr = a.trace.load()?;
    let max = vibrissa::numeric::sampling::MAX_RATE_HZ;
    if !(a.fmax.is_finite() && a.fmax > 0.0 && a.fmax <= max) {
        return Err(
            vibrissa::Error::invalid("--fmax", a.fmax, format!("in (0, {max:e}] Hz")).into(),
        );
    }
    let first_onset = a.onsets.iter().copied().fold(f64::INFINITY, f64::min);
    let free_end = a.free_until.unwrap_or(if first_onset.is_finite() {
        first_onset
    } else {
        tr.t_end() + 1.0 / tr.fs
    });
    let free = TimeWindow::new(a.free_from.unwrap_or(tr.t0), free_end);
    let mut config = RunSpectraConfig::paper(free);
    config.contact_window_s = a.window;
    config.f0_min_hz = a.band.0;
    config.spectrogram_nperseg = a.nperseg;
    let r = run_spectra(&tr.x, tr.fs, tr.t0, &a.onsets, &config)?;

    let u = if tr.unit.is_empty() {
        String::new()
    } else {
        format!("{}2_", tr.unit)
    };
    if let Some(path) = &a.out {
        let mut t = Table::new()
            .with("frequency_Hz", r.f.clone())
            .with(&format!("psd_free_{u}per_Hz"), r.free_psd.clone());
        if let Some(c) = &r.contact_psd {
            t = t.with(&format!("psd_contact_{u}per_Hz"), c.clone());
        }
        vibrissa_io::write_table(path, &t)?;
    }
    let psd_unit = if tr.unit.is_empty() {
        "1/Hz".to_string()
    } else {
        format!("{}²/Hz", tr.unit)
    };
    let shown = |f: &f64| *f > 0.0 && *f <= a.fmax;
    if let Some(path) = &a.plot {
        let pick = |p: &[f64]| -> (Vec<f64>, Vec<f64>) {
            r.f.iter()
                .zip(p)
                .filter(|(f, _)| shown(f))
                .map(|(f, v)| (*f, *v))
                .unzip()
        };
        let mut plot = LinePlot::new(
            "Power spectral density of the base signal",
            "frequency (Hz)",
            &format!("PSD ({psd_unit})"),
        );
        let (f, p) = pick(&r.free_psd);
        plot = plot.with(Series::line("free whisking", f, p));
        if let Some(c) = &r.contact_psd {
            let (f, p) = pick(c);
            plot = plot.with(Series::line(
                &format!(
                    "{:.1} ms after contact (mean of {})",
                    a.window * 1e3,
                    a.onsets.len()
                ),
                f,
                p,
            ));
        }
        plot.log_y = true;
        plot.vlines = vec![a.band.0, a.band.1];
        save_line_plot(path, &plot)?;
    }
    if let Some(path) = &a.spectrogram {
        let s = &r.spectrogram;
        let rows: Vec<usize> = (0..s.f.len()).filter(|&i| s.f[i] <= a.fmax).collect();
        let z: Vec<f64> = rows
            .iter()
            .flat_map(|&i| s.sxx[i].iter().copied())
            .collect();
        let mut map = Heatmap::new(
            "Spectrogram",
            "time (s)",
            "frequency (Hz)",
            &format!("PSD ({psd_unit})"),
            s.t.clone(),
            rows.iter().map(|&i| s.f[i]).collect(),
            z,
        );
        map.log_z = true;
        map.vlines = a.onsets.clone();
        save_heatmap(path, &map)?;
    }
    let df = r.f.get(1).copied().unwrap_or(f64::NAN);
    let v: Value = json!({
        "f_w_hz": r.f_w.map_or(Value::Null, num),
        "f0_hz": r.f0.map_or(Value::Null, num),
        "contacts": a.onsets.len(),
        "window_s": num(a.window),
        "free_window_s": [num(free.start_s), num(free.end_s)],
        "frequency_step_hz": num(df),
    });
    let peak = |f: Option<f64>| f.map_or("none".to_string(), |f| format!("{f:.1} Hz"));
    let f0 = peak(r.f0);
    let text = format!(
        "free whisking   [{}, {}) s, PSD peak f_w = {}\n\
         contacts        {} windows of {:.2} ms, PSD peak f0 = {f0} (searched above {} Hz)\n\
         frequency step  {:.3} Hz\n",
        free.start_s,
        free.end_s,
        peak(r.f_w),
        a.onsets.len(),
        a.window * 1e3,
        a.band.0,
        df
    );
    emit(a.json, &v, &text)
}
