//! `vibrissa shock`: the base torque after a shock (Eq. 6–7) and the quantities of Fig. 6B–7.

use crate::cli_error::usage;
use crate::output::{emit, num};
use crate::whisker_arg::WhiskerArgs;
use serde_json::json;
use std::path::PathBuf;
use vibrissa::dynamics::shock::{RotationStart, Shock, ShockKind};
use vibrissa_io::{Table, write_table};

/// Which shock experiment.
#[derive(clap::ValueEnum, Clone, Copy, Debug)]
pub enum ExperimentArg {
    /// Fixed base, object moving at --velocity.
    Fixed,
    /// Base turning at --angular-velocity against a fixed object.
    Rotating,
}

/// How dM/dt is computed.
#[derive(clap::ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum DerivativeArg {
    /// Central differences of M sampled at --rate, as a camera measurement (default).
    Central,
    /// The exact derivative of the truncated modal sum (its extremes grow with --modes).
    Exact,
}

/// State of the rotating whisker before the contact.
#[derive(clap::ValueEnum, Clone, Copy, Debug)]
pub enum StartArg {
    /// In rigid rotation (the physical experiment).
    Moving,
    /// At rest, the base starting to turn at t = 0 (Eq. 6 read literally).
    AtRest,
}

/// Flags of `vibrissa shock`.
#[derive(clap::Args)]
pub struct Args {
    #[command(flatten)]
    whisker: WhiskerArgs,
    /// The experiment.
    #[arg(long, value_enum, default_value = "fixed")]
    experiment: ExperimentArg,
    /// Contact coordinate epsilon in (s_tip, 1).
    #[arg(long, value_parser = crate::units::number)]
    contact: f64,
    /// Object velocity V for the fixed whisker (m/s; `68.9cm/s`).
    #[arg(long, value_parser = crate::units::velocity)]
    velocity: Option<f64>,
    /// Base angular velocity gamma for the rotating whisker (rad/s; `20deg/s`).
    #[arg(long, value_parser = crate::units::angular_velocity)]
    angular_velocity: Option<f64>,
    /// Rotating whisker: moving (default) or at rest before the contact.
    #[arg(long, value_enum, default_value = "moving")]
    rotation_start: StartArg,
    /// Number of clamped-pinned modes.
    #[arg(long, default_value_t = 50)]
    modes: usize,
    /// Duration after the shock (s; `10ms`).
    #[arg(long, default_value = "10ms", value_parser = crate::units::time)]
    duration: f64,
    /// Sampling (camera) rate (Hz; `25kHz`).
    #[arg(long, default_value = "25kHz", value_parser = crate::units::frequency)]
    rate: f64,
    /// Where the shock falls between two frames, as a fraction of a frame in [0, 1).
    #[arg(long, default_value_t = 0.0, value_parser = crate::units::number)]
    offset: f64,
    /// How dM/dt is computed.
    #[arg(long, value_enum, default_value = "central")]
    derivative: DerivativeArg,
    /// Write the time series (.csv, .npy, .npz).
    #[arg(long, value_name = "FILE")]
    out: Option<PathBuf>,
    /// Plot the torque (and, beside it as NAME-dmdt.EXT, dM/dt) to a PNG or SVG file.
    #[arg(long, value_name = "FILE")]
    plot: Option<PathBuf>,
    /// Write profiles U(s,t) at --profile-times as a table (s, then one column per time).
    #[arg(long, value_name = "FILE", requires = "profile_times")]
    profiles: Option<PathBuf>,
    /// Times after the shock for --profiles, comma-separated (`0.1ms,0.5ms,2ms`).
    #[arg(long, value_name = "T1,T2,...", value_delimiter = ',', value_parser = crate::units::time)]
    profile_times: Vec<f64>,
    /// Print a JSON summary.
    #[arg(long)]
    json: bool,
}

pub fn run(a: &Args) -> anyhow::Result<()> {
    crate::args::check_outputs(&[a.out.as_deref(), a.plot.as_deref(), a.profiles.as_deref()])?;
    // Checked before anything is computed or written, so that a bad time leaves no file.
    for &time in &a.profile_times {
        if !(time.is_finite() && time >= 0.0 && time <= a.duration) {
            return Err(usage(format!(
                "invalid --profile-times {time}: must be in [0, {}] s (the --duration)",
                a.duration
            )));
        }
    }
    let w = a.whisker.load()?;
    let kind = match a.experiment {
        ExperimentArg::Fixed => {
            if a.angular_velocity.is_some() {
                return Err(usage(
                    "--angular-velocity is for --experiment rotating; the fixed whisker takes --velocity",
                ));
            }
            ShockKind::Fixed {
                velocity: a
                    .velocity
                    .ok_or_else(|| usage("--experiment fixed needs --velocity V"))?,
            }
        }
        ExperimentArg::Rotating => {
            if a.velocity.is_some() {
                return Err(usage(
                    "--velocity is for --experiment fixed; the rotating whisker takes --angular-velocity",
                ));
            }
            ShockKind::Rotating {
                angular_velocity: a
                    .angular_velocity
                    .ok_or_else(|| usage("--experiment rotating needs --angular-velocity W"))?,
                start: match a.rotation_start {
                    StartArg::Moving => RotationStart::Moving,
                    StartArg::AtRest => RotationStart::AtRest,
                },
            }
        }
    };
    let shock = Shock::new(&w, a.contact, kind, a.modes)?;
    let series = shock.sample(a.rate, a.duration, a.offset)?;
    let (metrics, mdot) = series.signature(a.rate, matches!(a.derivative, DerivativeArg::Exact))?;
    if let Some(path) = &a.plot {
        use vibrissa_io::plot::{LinePlot, Series, save_line_plot};
        let ms: Vec<f64> = series.time.iter().map(|t| t * 1e3).collect();
        let mut p = LinePlot::new(
            "Base torque after the shock",
            "time after the shock (ms)",
            "base torque (N m)",
        );
        p.series
            .push(Series::line("M", ms.clone(), series.torque.clone()));
        p.series
            .push(Series::line("M_qs", ms.clone(), series.torque_qs.clone()));
        save_line_plot(path, &p)?;
        let mut q = LinePlot::new(
            "dM/dt after the shock",
            "time after the shock (ms)",
            "dM/dt (N m/s)",
        );
        q.series.push(Series::line("dM/dt", ms, mdot.clone()));
        q.vlines = vec![metrics.t_plus * 1e3, metrics.t_minus * 1e3];
        save_line_plot(&crate::args::sibling(path, "dmdt"), &q)?;
    }
    if let Some(path) = &a.profiles {
        let eps = shock.contact();
        let s = vibrissa::numeric::grid::linspace(eps, 1.0, 201);
        let grid = shock.profile_grid(&s)?;
        let mut t = Table::new().with("s", s.clone());
        for &time in &a.profile_times {
            t = t.with(&format!("U_m_at_{time:e}_s"), grid.at(time));
        }
        write_table(path, &t)?;
    }
    if let Some(path) = &a.out {
        let t = Table::new()
            .with("time_s", series.time.clone())
            .with("torque_Nm", series.torque.clone())
            .with("torque_qs_Nm", series.torque_qs.clone())
            .with("torque_dyn_Nm", series.torque_dyn.clone())
            .with("dtorque_dt_Nm_per_s", mdot)
            .with("curvature_per_m", series.curvature.clone());
        write_table(path, &t)?;
    }
    let speed = kind.contact_speed(&w);
    let v = json!({
        "delta_mdot_Nm_per_s": num(metrics.delta_mdot),
        "mdot_plus_Nm_per_s": num(metrics.mdot_plus),
        "mdot_minus_Nm_per_s": num(metrics.mdot_minus),
        "t_mdot_plus_s": num(metrics.t_plus),
        "t_mdot_minus_s": num(metrics.t_minus),
        "torque_rate": num(shock.torque_rate_qs()),
        "delta_mdot_per_contact_speed_N": num(metrics.delta_mdot / speed),
        "contact": num(shock.contact()),
        "modes": a.modes,
        "rate_hz": num(a.rate),
        "offset_frames": num(a.offset),
        "derivative": format!("{:?}", a.derivative).to_lowercase(),
    });
    let text = format!(
        "shock at epsilon = {} ({} modes, {} derivative at {} Hz)\n\
         dM_qs/dt           {:.5e} N m/s\n\
         Mdot+              {:.5e} N m/s at t = {:.4} ms\n\
         Mdot-              {:.5e} N m/s at t = {:.4} ms\n\
         Delta Mdot         {:.5e} N m/s  (/ contact speed: {:.4} N)\n",
        shock.contact(),
        a.modes,
        format!("{:?}", a.derivative).to_lowercase(),
        a.rate,
        shock.torque_rate_qs(),
        metrics.mdot_plus,
        metrics.t_plus * 1e3,
        metrics.mdot_minus,
        metrics.t_minus * 1e3,
        metrics.delta_mdot,
        metrics.delta_mdot / speed,
    );
    emit(a.json, &v, &text)
}
