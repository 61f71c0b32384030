//! `vibrissa whisk`: free whisking in air (Eq. 8–11) — base torque and the threshold σ_w.

use crate::output::{emit, num};
use crate::whisker_arg::WhiskerArgs;
use serde_json::json;
use std::path::PathBuf;
use vibrissa::dynamics::whisking::{FreeWhisking, Whisking};
use vibrissa_io::{Table, write_table};

/// Flags of `vibrissa whisk`.
#[derive(clap::Args)]
pub struct Args {
    #[command(flatten)]
    whisker: WhiskerArgs,
    /// Whisking frequency f_w (Hz; `15Hz`).
    #[arg(long, default_value = "15", value_parser = crate::units::frequency)]
    frequency: f64,
    /// Whisking amplitude phi0 (rad; `10deg`).
    #[arg(long, default_value = "10deg", value_parser = crate::units::angle)]
    amplitude: f64,
    /// Number of clamped-free modes.
    #[arg(long, default_value_t = 20)]
    modes: usize,
    /// Duration of the written series (s; `1s`, `200ms`), from rest at t = 0.
    #[arg(long, default_value = "1", value_parser = crate::units::time)]
    duration: f64,
    /// Sampling rate of the written series (Hz; `50kHz`).
    #[arg(long, default_value = "50kHz", value_parser = crate::units::frequency)]
    rate: f64,
    /// Whisk against a point object at this contact coordinate epsilon in (s_tip, 1) (needs --phase).
    #[arg(long, value_parser = crate::units::number, requires = "phase")]
    contact: Option<f64>,
    /// Contact phase R = phi_c/phi0 in (-1, 1): the object is met when the base angle passes phi_c in
    /// protraction (steady whisking).
    #[arg(long, value_parser = crate::units::number, requires = "contact", allow_hyphen_values = true)]
    phase: Option<f64>,
    /// Write time_s, angle_rad, torque_Nm (with --contact also torque_filtered_Nm, in_contact) as a table.
    #[arg(long, value_name = "FILE")]
    out: Option<PathBuf>,
    /// Plot the base torque over --duration (PNG or SVG; with --contact also the band-passed torque).
    #[arg(long, value_name = "FILE")]
    plot: Option<PathBuf>,
    /// Print a JSON summary.
    #[arg(long)]
    json: bool,
}

pub fn run(a: &Args) -> anyhow::Result<()> {
    crate::args::check_outputs(&[a.out.as_deref(), a.plot.as_deref()])?;
    // --rate and --duration are checked even when no series is written.
    let n = vibrissa::numeric::sampling::series_length(a.duration, a.rate, 0)?;
    if a.contact.is_some() {
        return run_contact(a);
    }
    let w = a.whisker.load()?;
    let whisking = Whisking {
        amplitude: a.amplitude,
        frequency: a.frequency,
        phase: 0.0,
    };
    let fw = FreeWhisking::new(&w, whisking, a.modes)?;
    if a.out.is_some() || a.plot.is_some() {
        let t: Vec<f64> = (0..n).map(|j| j as f64 / a.rate).collect();
        let torque: Vec<f64> = t.iter().map(|&t| fw.torque(t)).collect();
        if let Some(path) = &a.plot {
            use vibrissa_io::plot::{LinePlot, Series, save_line_plot};
            let mut p = LinePlot::new("Free whisking in air", "time (s)", "base torque (N m)");
            p.series.push(Series::line(
                "M (from rest at t = 0)",
                t.clone(),
                torque.clone(),
            ));
            p.hlines = vec![fw.sigma_w(), -fw.sigma_w()];
            save_line_plot(path, &p)?;
        }
        if let Some(path) = &a.out {
            let table = Table::new()
                .with("time_s", t.clone())
                .with("angle_rad", t.iter().map(|&t| whisking.angle(t)).collect())
                .with("torque_Nm", torque);
            write_table(path, &table)?;
        }
    }
    let rigid = fw.rigid_amplitude();
    let f1 = w.frequency_hz(fw.modes().mus()[0]);
    let v = json!({
        "sigma_w_Nm": num(fw.sigma_w()),
        "amplitude_Nm": num(fw.steady_amplitude()),
        "rigid_inertia_amplitude_Nm": num(rigid),
        "first_free_frequency_hz": num(f1),
        "frequency_hz": num(a.frequency),
        "amplitude_rad": num(a.amplitude),
        "modes": a.modes,
    });
    let text = format!(
        "free whisking at {} Hz, {:.4} rad ({} modes, first resonance {f1:.1} Hz)\n\
         sigma_w (std over steady cycles)  {:.4e} N m\n\
         steady amplitude                  {:.4e} N m\n\
         rigid-body I_base*phi0*Omega^2    {rigid:.4e} N m\n",
        a.frequency,
        a.amplitude,
        a.modes,
        fw.sigma_w(),
        fw.steady_amplitude()
    );
    emit(a.json, &v, &text)
}

/// Whisking against an object (§3.4): the modal engine with contacts and releases, from steady free
/// whisking at the start of a protraction (φ = −φ0), for --duration.
fn run_contact(a: &Args) -> anyhow::Result<()> {
    use vibrissa::dynamics::contact::{EventKind, WhiskingContact};
    use vibrissa::signal::filter::FilterSpec;
    let w = a.whisker.load()?;
    let (eps, r) = (a.contact.unwrap_or(f64::NAN), a.phase.unwrap_or(f64::NAN));
    let whisking = Whisking {
        amplitude: a.amplitude,
        frequency: a.frequency,
        phase: 0.0,
    };
    let (run, t0) = WhiskingContact::trial(&w, whisking, eps, r, a.modes, a.duration, a.rate)?;
    let filtered = FilterSpec::default().apply(&run.torque, a.rate)?;
    let fw = FreeWhisking::new(&w, whisking, a.modes)?;
    if let Some(path) = &a.out {
        let table = Table::new()
            .with("time_s", run.time.clone())
            .with("angle_rad", run.angle.clone())
            .with("torque_Nm", run.torque.clone())
            .with("torque_filtered_Nm", filtered.clone())
            .with("in_contact", run.in_contact.clone());
        write_table(path, &table)?;
    }
    if let Some(path) = &a.plot {
        use vibrissa_io::plot::{LinePlot, Series, save_line_plot};
        let mut p = LinePlot::new(
            "Whisking against an object",
            "time (s)",
            "base torque (N m)",
        );
        p.series
            .push(Series::line("M", run.time.clone(), run.torque.clone()));
        p.series.push(Series::line(
            "band-passed M",
            run.time.clone(),
            filtered.clone(),
        ));
        p.vlines = run
            .events
            .iter()
            .filter(|e| e.kind == EventKind::Contact)
            .map(|e| e.time)
            .collect();
        save_line_plot(path, &p)?;
    }
    let events: Vec<serde_json::Value> = run
        .events
        .iter()
        .map(|e| {
            json!({
                "kind": match e.kind { EventKind::Contact => "contact", EventKind::Detach => "detach" },
                "time_s": num(e.time),
                "angle_rad": num(e.angle),
            })
        })
        .collect();
    let peak = run.torque.iter().cloned().fold(f64::NEG_INFINITY, f64::max);
    let v = json!({
        "sigma_w_Nm": num(fw.sigma_w()),
        "amplitude_Nm": num(fw.steady_amplitude()),
        "contact": num(eps),
        "phase": num(r),
        "start_s": num(t0),
        "peak_torque_Nm": num(peak),
        "events": events,
    });
    let mut text = format!(
        "whisking at {} Hz, {:.4} rad against an object at epsilon = {eps}, phi_c/phi0 = {r} ({} modes)\n\
         sigma_w {:.4e} N m, peak torque {peak:.4e} N m\n",
        a.frequency,
        a.amplitude,
        a.modes,
        fw.sigma_w()
    );
    for e in &run.events {
        text.push_str(&format!(
            "  {:?} at t = {:.6} s, phi = {:.5} rad\n",
            e.kind, e.time, e.angle
        ));
    }
    emit(a.json, &v, &text)
}
