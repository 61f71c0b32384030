//! `vibrissa modes`: exact conical eigenmodes (Eq. 5) of a whisker, with frequencies and shapes.

use crate::cli_error::usage;
use crate::output::{emit, num};
use crate::whisker_arg::WhiskerArgs;
use serde_json::json;
use std::path::PathBuf;
use vibrissa::modes::{Boundary, ModeSet};
use vibrissa_io::{Table, write_table};

/// Which boundary problem.
#[derive(clap::ValueEnum, Clone, Copy, Debug)]
pub enum BoundaryArg {
    /// Clamped at the base, pinned at the contact (needs --contact).
    ClampedPinned,
    /// Clamped at the base, free at the tip (the whisker in air).
    ClampedFree,
}

/// Flags of `vibrissa modes`.
#[derive(clap::Args)]
pub struct Args {
    #[command(flatten)]
    whisker: WhiskerArgs,
    /// The boundary conditions.
    #[arg(long, value_enum)]
    boundary: BoundaryArg,
    /// Contact coordinate epsilon in (s_tip, 1), for clamped-pinned.
    #[arg(long, value_parser = crate::units::number)]
    contact: Option<f64>,
    /// Number of modes.
    #[arg(long, default_value_t = 10)]
    count: usize,
    /// Write the eigenvalues and frequencies as a table (.csv, .npy, .npz).
    #[arg(long, value_name = "FILE")]
    out: Option<PathBuf>,
    /// Write the mode shapes V_i(s) on a grid of s as a table (.csv, .npy, .npz).
    #[arg(long, value_name = "FILE")]
    shapes: Option<PathBuf>,
    /// Number of grid points for --shapes.
    #[arg(long, default_value_t = 201)]
    points: usize,
    /// Print a JSON summary.
    #[arg(long)]
    json: bool,
}

pub fn run(a: &Args) -> anyhow::Result<()> {
    crate::args::check_outputs(&[a.out.as_deref(), a.shapes.as_deref()])?;
    let w = a.whisker.load()?;
    let boundary = match a.boundary {
        BoundaryArg::ClampedPinned => {
            let eps = a
                .contact
                .ok_or_else(|| usage("--boundary clamped-pinned needs --contact EPS"))?;
            Boundary::ClampedPinned {
                contact: w.check_contact(eps)?,
            }
        }
        BoundaryArg::ClampedFree => {
            if a.contact.is_some() {
                return Err(usage(
                    "--contact applies to --boundary clamped-pinned only (use --tip for the free end)",
                ));
            }
            Boundary::ClampedFree { tip: w.s_tip() }
        }
    };
    if a.shapes.is_some() && !(2..=1_000_000).contains(&a.points) {
        return Err(usage(format!(
            "invalid points = {}: must be in [2, 1000000]",
            a.points
        )));
    }
    let set = ModeSet::new(boundary, a.count)?;
    let modes = set.modes();
    let rows: Vec<serde_json::Value> = modes
        .iter()
        .enumerate()
        .map(|(i, m)| {
            json!({
                "index": i + 1,
                "mu": num(m.mu()),
                "frequency_hz": num(w.frequency_hz(m.mu())),
                "d2_base": num(m.d2_base()),
                "integral_s2": num(m.integral_s2()),
                "integral_s2_lever": num(m.integral_s2_lever()),
            })
        })
        .collect();
    if let Some(path) = &a.out {
        let t = Table::new()
            .with("index", (1..=modes.len()).map(|i| i as f64).collect())
            .with("mu", modes.iter().map(|m| m.mu()).collect())
            .with(
                "frequency_hz",
                modes.iter().map(|m| w.frequency_hz(m.mu())).collect(),
            )
            .with("d2_base", modes.iter().map(|m| m.d2_base()).collect())
            .with(
                "integral_s2",
                modes.iter().map(|m| m.integral_s2()).collect(),
            )
            .with(
                "integral_s2_lever",
                modes.iter().map(|m| m.integral_s2_lever()).collect(),
            );
        write_table(path, &t)?;
    }
    if let Some(path) = &a.shapes {
        let s0 = boundary.start();
        let s = vibrissa::numeric::grid::linspace(s0, 1.0, a.points);
        let mut t = Table::new().with("s", s.clone());
        for (i, m) in modes.iter().enumerate() {
            let v = s
                .iter()
                .map(|&x| m.value(x))
                .collect::<Result<Vec<_>, _>>()?;
            t = t.with(&format!("V{}", i + 1), v);
        }
        write_table(path, &t)?;
    }
    let (kind, start) = match boundary {
        Boundary::ClampedPinned { contact } => ("clamped-pinned", contact),
        Boundary::ClampedFree { tip } => ("clamped-free", tip),
    };
    let v = json!({ "boundary": kind, "start": num(start), "k_s": num(w.k()), "modes": rows });
    let mut text = format!(
        "{kind} on [{start}, 1], k = {:.6e} s\n  i            mu    frequency (Hz)     V''(1)\n",
        w.k()
    );
    for (i, m) in modes.iter().enumerate() {
        text.push_str(&format!(
            "{:>3} {:>13.6} {:>17.6} {:>10.4e}\n",
            i + 1,
            m.mu(),
            w.frequency_hz(m.mu()),
            m.d2_base()
        ));
    }
    emit(a.json, &v, &text)
}
