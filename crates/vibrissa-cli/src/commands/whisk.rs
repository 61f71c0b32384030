//! `vibrissa whisk`: free whisking in air (Eq. 8–11) — base torque and the threshold σ_w.

use crate::cli_error::usage;
use crate::output::{emit, num};
use crate::whisker_arg::WhiskerArgs;
use serde_json::json;
use std::path::PathBuf;
use vibrissa::whisking::{FreeWhisking, Whisking};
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
    /// Write time_s, angle_rad, torque_Nm as a table (.csv, .npy, .npz).
    #[arg(long, value_name = "FILE")]
    out: Option<PathBuf>,
    /// Print a JSON summary.
    #[arg(long)]
    json: bool,
}

pub fn run(a: &Args) -> anyhow::Result<()> {
    let w = a.whisker.load()?;
    let whisking = Whisking {
        amplitude: a.amplitude,
        frequency: a.frequency,
        phase: 0.0,
    };
    let fw = FreeWhisking::new(&w, whisking, a.modes)?;
    if let Some(path) = &a.out {
        if !(a.rate.is_finite() && a.rate > 0.0) {
            return Err(usage(format!(
                "invalid rate = {}: must be finite and > 0 Hz",
                a.rate
            )));
        }
        if !(a.duration.is_finite() && a.duration > 0.0 && a.duration * a.rate <= 5e7) {
            return Err(usage(format!(
                "invalid duration = {}: must be > 0 s and at most 5e7 samples",
                a.duration
            )));
        }
        let n = (a.duration * a.rate).round() as usize + 1;
        let t: Vec<f64> = (0..n).map(|j| j as f64 / a.rate).collect();
        let table = Table::new()
            .with("time_s", t.clone())
            .with("angle_rad", t.iter().map(|&t| whisking.angle(t)).collect())
            .with("torque_Nm", t.iter().map(|&t| fw.torque(t)).collect());
        write_table(path, &table)?;
    }
    let rigid = w.rotational_inertia_base() * a.amplitude * whisking.omega().powi(2);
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
