//! `vibrissa wavefront`: the deflection wave front after a shock (§3.3.1, Fig. 5E) and its speed.

use crate::cli_error::usage;
use crate::output::{emit, num};
use crate::whisker_arg::WhiskerArgs;
use serde_json::json;
use std::path::PathBuf;
use vibrissa::dynamics::shock::{Shock, ShockKind};
use vibrissa::dynamics::wavefront::camera_front_track;
use vibrissa::fit::wave_speed::{WindowedSpeed, wave_speed_in};
use vibrissa_io::{Table, write_table};

/// Flags of `vibrissa wavefront`.
#[derive(clap::Args)]
pub struct Args {
    #[command(flatten)]
    whisker: WhiskerArgs,
    /// Contact coordinate epsilon in (s_tip, 1) of the fixed-whisker shock.
    #[arg(long, value_parser = crate::units::number)]
    contact: f64,
    /// Object velocity V (m/s; `99cm/s`).
    #[arg(long, value_parser = crate::units::velocity)]
    velocity: f64,
    /// Number of clamped-pinned modes.
    #[arg(long, default_value_t = 150)]
    modes: usize,
    /// Points of the s grid on which the minimum is searched.
    #[arg(long, default_value_t = 800)]
    points: usize,
    /// Time step of the track (Hz; the camera rate, `25kHz`).
    #[arg(long, default_value = "25kHz", value_parser = crate::units::frequency)]
    rate: f64,
    /// Fit window FROM:TO in s after the shock (`0.1ms:1ms`); default: the whole track.
    #[arg(long, value_name = "FROM:TO")]
    window: Option<String>,
    /// Stop the track when the front is closer to the base than this fraction of the contact distance.
    #[arg(long, default_value_t = 0.3, value_parser = crate::units::number)]
    stop_fraction: f64,
    /// Write the track (time_s, front_m, front_s) as a table.
    #[arg(long, value_name = "FILE")]
    out: Option<PathBuf>,
    /// Plot the front track and the fitted line (PNG or SVG).
    #[arg(long, value_name = "FILE")]
    plot: Option<PathBuf>,
    /// Print a JSON summary.
    #[arg(long)]
    json: bool,
}

pub fn run(a: &Args) -> anyhow::Result<()> {
    crate::args::check_outputs(&[a.out.as_deref(), a.plot.as_deref()])?;
    let w = a.whisker.load()?;
    vibrissa::numeric::sampling::check_rate("rate", a.rate)?;
    if !(a.stop_fraction.is_finite() && a.stop_fraction > 0.0 && a.stop_fraction < 1.0) {
        return Err(usage(format!(
            "invalid stop-fraction = {}: must be in (0, 1)",
            a.stop_fraction
        )));
    }
    let shock = Shock::new(
        &w,
        a.contact,
        ShockKind::Fixed {
            velocity: a.velocity,
        },
        a.modes,
    )?;
    let d0 = w.distance_from_contact(shock.contact());
    let track = camera_front_track(&shock, &w, a.rate, a.points, a.stop_fraction)?;
    let (from, to) = match &a.window {
        None => (0.0, f64::INFINITY),
        Some(text) => {
            let (x, y) = text
                .split_once(':')
                .ok_or_else(|| usage(format!("invalid window '{text}': expected FROM:TO")))?;
            let p = |v: &str| {
                crate::units::time(v).map_err(|e| usage(format!("invalid window '{text}': {e}")))
            };
            (p(x)?, p(y)?)
        }
    };
    let time: Vec<f64> = track.iter().map(|p| p.time).collect();
    let front: Vec<f64> = track.iter().map(|p| p.distance).collect();
    let WindowedSpeed {
        fit,
        time: t,
        early,
        late,
        ..
    } = wave_speed_in(&time, &front, (from, to))?;
    if let Some(path) = &a.out {
        let table = Table::new()
            .with("time_s", track.iter().map(|p| p.time).collect())
            .with("front_m", track.iter().map(|p| p.distance).collect())
            .with("front_s", track.iter().map(|p| p.s).collect());
        write_table(path, &table)?;
    }
    if let Some(path) = &a.plot {
        use vibrissa_io::plot::{LinePlot, Series, save_line_plot};
        let mut p = LinePlot::new(
            "Wave front (Fig. 5E)",
            "time after the shock (ms)",
            "front distance to the base (mm)",
        );
        p.series.push(Series::points(
            "front",
            track.iter().map(|p| p.time * 1e3).collect(),
            track.iter().map(|p| p.distance * 1e3).collect(),
        ));
        p.series.push(Series::line(
            &format!("fit {:.2} m/s", fit.speed),
            t.iter().map(|t| t * 1e3).collect(),
            t.iter().map(|&t| fit.line.predict(t) * 1e3).collect(),
        ));
        save_line_plot(path, &p)?;
    }
    let v = json!({
        "speed_m_per_s": num(fit.speed),
        "speed_m_per_s_stderr": num(fit.speed_stderr),
        "speed_early_m_per_s": num(early),
        "speed_late_m_per_s": num(late),
        "wave_speed_scale_m_per_s": num(w.wave_speed_scale()),
        "fit_window_s": [num(t.first().copied().unwrap_or(f64::NAN)), num(t.last().copied().unwrap_or(f64::NAN))],
        "contact_distance_m": num(d0),
        "track": track.iter().map(|p| json!({"time_s": num(p.time), "front_m": num(p.distance)})).collect::<Vec<_>>(),
    });
    let text = format!(
        "wave front from d = {:.2} mm, {} points fitted over {:.3}–{:.3} ms\n\
         speed               {:.3} ± {:.3} m/s (alpha sqrt(E/rho) = {:.3} m/s)\n\
         first / second half {:.3} / {:.3} m/s\n",
        d0 * 1e3,
        t.len(),
        t.first().copied().unwrap_or(f64::NAN) * 1e3,
        t.last().copied().unwrap_or(f64::NAN) * 1e3,
        fit.speed,
        fit.speed_stderr,
        w.wave_speed_scale(),
        early,
        late
    );
    emit(a.json, &v, &text)
}
