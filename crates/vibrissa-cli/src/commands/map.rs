//! `vibrissa map`: the detection-time maps τ_M(ε, φ_c/φ₀) and τ_M̃(ε, φ_c/φ₀) of Fig. 10 (§3.4).
//!
//! The CSV has one row per cell, contact-major (all phases of the first contact, then the next):
//! `contact,phase,tau_total_s,tau_filtered_s`, an undetected cell having an empty τ field.
//! `--shard i/n` (1 ≤ i ≤ n) computes the i-th of n contiguous blocks of cells, so that the shards'
//! files, concatenated without their headers in shard order, are the whole map's file.
//! Resumption: the rows already in `--out` and in its sidecar `OUT.partial` (appended and flushed
//! row by row while computing) are kept as they are and only the missing cells are computed; the
//! final file is written atomically and the sidecar removed. The sidecar's first line records the
//! settings of its run (`# settings: whisker=…;contact=…;…`, everything a cell's result depends on):
//! a sidecar written with other settings, or without that line, is refused (exit status 2, naming
//! the settings that differ), and so is an `--out` file holding a row outside the current grid.
//! `--engine exact` adds `rest_curvature` to the settings line, and `spectral_radius` when given (the
//! other engines' lines are as before).

use crate::cli_error::usage;
use crate::output::{emit, num};
use crate::whisker_arg::WhiskerArgs;
use anyhow::Context;
use serde_json::json;
use std::path::{Path, PathBuf};
use vibrissa::dynamics::whisking::Whisking;
use vibrissa::elastica::RestShape;
use vibrissa::map::exact::ExactDetectionMap;
use vibrissa::map::fem::FemDetectionMap;
use vibrissa::map::{Cell, CellResult, DetectionEngine, DetectionMap, Grid, MapConfig, TauSummary};
use vibrissa::numeric::grid::linspace;
use vibrissa::simulate::ExactOptions;
use vibrissa_io::map_table;
use vibrissa_io::plot::{Heatmap, save_heatmap};
use vibrissa_io::table::format_number;

/// `START:END:COUNT`: COUNT evenly spaced values from START to END inclusive.
fn range(s: &str) -> Result<(f64, f64, usize), String> {
    let parts: Vec<&str> = s.split(':').collect();
    if parts.len() != 3 {
        return Err(format!("'{s}' is not START:END:COUNT, e.g. 0.1:0.9:41"));
    }
    let a = crate::units::number(parts[0])?;
    let b = crate::units::number(parts[1])?;
    let n: usize = parts[2]
        .trim()
        .parse()
        .map_err(|_| format!("'{}' is not a count of values", parts[2]))?;
    if n == 0 || n > 100_000 {
        return Err(format!("count {n} must be in 1..=100000"));
    }
    if n > 1 && (b <= a || b.is_nan() || a.is_nan()) {
        return Err(format!("END {b} must be above START {a}"));
    }
    Ok((a, b, n))
}

/// `i/n` with 1 ≤ i ≤ n.
fn shard(s: &str) -> Result<(usize, usize), String> {
    let (i, n) = s
        .split_once('/')
        .ok_or_else(|| format!("'{s}' is not i/n, e.g. 1/4"))?;
    let i: usize = i.trim().parse().map_err(|_| format!("'{s}' is not i/n"))?;
    let n: usize = n.trim().parse().map_err(|_| format!("'{s}' is not i/n"))?;
    if n == 0 || i == 0 || i > n {
        return Err(format!("'{s}': need 1 <= i <= n"));
    }
    Ok((i, n))
}

fn torque(s: &str) -> Result<f64, String> {
    crate::units::parse(s, crate::units::Dim::Torque)
}

/// Flags of `vibrissa map`.
#[derive(clap::Args)]
pub struct Args {
    #[command(flatten)]
    whisker: WhiskerArgs,
    /// Contacts ε: START:END:COUNT, inside (s_tip, 1).
    #[arg(long, value_name = "START:END:COUNT", default_value = "0.1:0.9:41", value_parser = range, allow_hyphen_values = true)]
    contact: (f64, f64, usize),
    /// Phases R = phi_c/phi0: START:END:COUNT, inside (-1, 1) (-1: start of the protraction).
    #[arg(long, value_name = "START:END:COUNT", default_value = "-0.95:0.95:39", value_parser = range, allow_hyphen_values = true)]
    phase: (f64, f64, usize),
    /// Number of clamped-free and of clamped-pinned modes (modal engine).
    #[arg(long, default_value_t = 20)]
    modes: usize,
    /// The whisking-with-contact engine: `modal` (the paper's model, Eq. 6-11: the part beyond the
    /// contact dropped, contact held until phi returns to phi_c), `fem` (the time-domain simulator:
    /// the whole whisker, unilateral plastic contacts with bounces; no --noise; see docs/simulator.md)
    /// or `exact` (the simulator with exact geometry: large deflections, the object a pole at its true
    /// position, sliding frictionless contact, optional --rest-curvature; no --noise).
    #[arg(long, default_value = "modal", value_parser = ["modal", "fem", "exact"])]
    engine: String,
    /// Finite elements of the fem engine (segments of the exact engine).
    #[arg(long, default_value_t = 100)]
    elements: usize,
    /// Rest curvature of the exact engine: the a of the rest shape y = a x^2 (1/m; a > 0 bends toward
    /// protraction), as `vibrissa elastica --rest-curvature` and `rest_curvature_per_m`. Default 0
    /// (straight).
    #[arg(long, value_name = "A", value_parser = crate::units::number, allow_hyphen_values = true)]
    rest_curvature: Option<f64>,
    /// Numerical dissipation ρ∞ of the exact engine's time integrator, in [0, 1], as
    /// `spectral_radius` of experiment files (default 0.8). Where a hard-pressed whisker slipping
    /// off the pole stops a cell, more `--elements` (80 at 30°) or a lower ρ∞ (0.5) runs it
    /// (docs/simulator.md, "Hard-pressed whiskers").
    #[arg(long, value_name = "RHO", value_parser = crate::units::number)]
    spectral_radius: Option<f64>,
    /// Sampling rate of the torque (Hz; `50kHz`).
    #[arg(long, default_value = "50kHz", value_parser = crate::units::frequency)]
    rate: f64,
    /// Whisking frequency f_w (Hz).
    #[arg(long, default_value = "15", value_parser = crate::units::frequency)]
    frequency: f64,
    /// Whisking amplitude phi0 (rad; `10deg`).
    #[arg(long, default_value = "10deg", value_parser = crate::units::angle)]
    amplitude: f64,
    /// The band-pass of M~ (a detector is causal: --zero-phase is refused).
    #[command(flatten)]
    filter: crate::args::FilterArgs,
    /// Threshold factor k: detected when M > k sigma.
    #[arg(long, default_value = "3", value_parser = crate::units::number, allow_hyphen_values = true)]
    threshold: f64,
    /// Longest detection delay searched after the onset (s; `20ms`); default: until the contact ends.
    #[arg(long, value_parser = crate::units::time, allow_hyphen_values = true)]
    window: Option<f64>,
    /// RMS of white sensor noise added to the torque (N m; `2e-8`), seeded by --seed.
    #[arg(long, default_value = "0", value_parser = torque, allow_hyphen_values = true)]
    noise: f64,
    /// Seed of the noise.
    #[arg(long, default_value_t = 0)]
    seed: u64,
    /// Compute only the i-th of n contiguous blocks of cells (1 <= i <= n).
    #[arg(long, value_name = "i/n", value_parser = shard)]
    shard: Option<(usize, usize)>,
    /// The map's table (.csv); resumed if it or OUT.partial holds rows.
    #[arg(long, value_name = "FILE")]
    out: PathBuf,
    /// Heatmaps: `map.png` writes map_total.png and map_filtered.png (colour in ms, white: undetected).
    #[arg(long, value_name = "FILE")]
    plot: Option<PathBuf>,
    /// Print a JSON summary.
    #[arg(long)]
    json: bool,
}

/// Everything a cell's result depends on, as `key=value` pairs joined by `;` (floats in shortest
/// round-trip form, so that equal strings mean equal settings).
fn settings(a: &Args, w: &vibrissa::Whisker) -> String {
    let f = |x: f64| format_number(x);
    let r = |x: (f64, f64, usize)| format!("{}:{}:{}", f(x.0), f(x.1), x.2);
    let mut pairs = vec![
        ("whisker", map_table::whisker_setting(w)),
        ("contact", r(a.contact)),
        ("phase", r(a.phase)),
        ("modes", a.modes.to_string()),
        ("engine", a.engine.clone()),
        ("elements", a.elements.to_string()),
        ("rate", f(a.rate)),
        ("frequency", f(a.frequency)),
        ("amplitude", f(a.amplitude)),
        (
            "band",
            format!("{}:{}", f(a.filter.band.0), f(a.filter.band.1)),
        ),
        ("order", a.filter.order.to_string()),
        ("threshold", f(a.threshold)),
        ("window", a.window.map(f).unwrap_or_else(|| "none".into())),
        ("noise", f(a.noise)),
        ("seed", a.seed.to_string()),
    ];
    // Only the exact engine has a rest shape (the other engines' settings lines are unchanged, so
    // their checkpoints stay valid).
    if a.engine == "exact" {
        pairs.push(("rest_curvature", f(a.rest_curvature.unwrap_or(0.0))));
        // Only when given, so that the checkpoints of the default stay valid.
        if let Some(rho) = a.spectral_radius {
            pairs.push(("spectral_radius", f(rho)));
        }
    }
    map_table::settings_line(&pairs)
}

pub fn run(a: &Args) -> anyhow::Result<()> {
    let w = a.whisker.load()?;
    let config = MapConfig {
        whisking: Whisking {
            amplitude: a.amplitude,
            frequency: a.frequency,
            phase: 0.0,
        },
        n_free: a.modes,
        n_pinned: a.modes,
        rate: a.rate,
        filter: a.filter.spec(),
        factor: a.threshold,
        max_delay_s: a.window,
        noise_rms: a.noise,
        seed: a.seed,
    };
    let grid = Grid {
        contacts: linspace(a.contact.0, a.contact.1, a.contact.2),
        phases: linspace(a.phase.0, a.phase.1, a.phase.2),
    };
    if grid.len() > 10_000_000 {
        return Err(usage(format!("{} cells: at most 1e7", grid.len())));
    }
    if vibrissa_io::table::extension(&a.out).as_deref() != Some("csv") {
        return Err(usage(format!(
            "--out {}: must be a .csv file",
            a.out.display()
        )));
    }
    if a.plot.is_some() && a.shard.is_some() {
        return Err(usage(
            "--plot needs the whole map: not with --shard (plot the merged file)",
        ));
    }
    if a.rest_curvature.is_some() && a.engine != "exact" {
        return Err(usage(format!(
            "--rest-curvature applies to --engine exact only (not {})",
            a.engine
        )));
    }
    if a.spectral_radius.is_some() && a.engine != "exact" {
        return Err(usage(format!(
            "--spectral-radius applies to --engine exact only (not {})",
            a.engine
        )));
    }
    if a.engine != "modal" && a.noise != 0.0 {
        return Err(usage(format!(
            "--noise is only modelled by the modal engine (not with --engine {})",
            a.engine
        )));
    }
    let map: Box<dyn DetectionEngine> = match a.engine.as_str() {
        "fem" => {
            if !(1..=vibrissa::fem::mesh::MAX_ELEMENTS).contains(&a.elements) {
                return Err(usage(format!(
                    "invalid elements = {}: must be in [1, {}]",
                    a.elements,
                    vibrissa::fem::mesh::MAX_ELEMENTS
                )));
            }
            Box::new(FemDetectionMap::new(&w, config, a.elements)?)
        }
        "exact" => {
            let max = vibrissa::simulate::exact::MAX_ELEMENTS;
            if !(2..=max).contains(&a.elements) {
                return Err(usage(format!(
                    "invalid elements = {}: must be in [2, {max}] with --engine exact",
                    a.elements
                )));
            }
            let rest = RestShape::parabola(a.rest_curvature.unwrap_or(0.0)).map_err(|_| {
                usage(format!(
                    "invalid rest-curvature = {}: must be finite (the a of y = a x^2, in 1/m)",
                    a.rest_curvature.unwrap_or(0.0)
                ))
            })?;
            let defaults = ExactOptions::default();
            let spectral_radius = a.spectral_radius.unwrap_or(defaults.spectral_radius);
            if !(0.0..=1.0).contains(&spectral_radius) {
                return Err(usage(format!(
                    "invalid spectral-radius = {spectral_radius}: must be in [0, 1]"
                )));
            }
            let options = ExactOptions {
                rest,
                spectral_radius,
                ..defaults
            };
            Box::new(ExactDetectionMap::new(&w, config, a.elements, options)?)
        }
        _ => Box::new(DetectionMap::new(&w, config)?),
    };
    // The grid's corners before any work (exit 2 naming the flag: --contact or --phase).
    map.check_grid(&grid, 0.5 * (1.0 + w.s_tip()))
        .map_err(|e| match &e {
            vibrissa::Error::InvalidParameter { name, .. } => usage(format!("--{name}: {e}")),
            _ => e.into(),
        })?;
    let cells: Vec<Cell> = match a.shard {
        None => grid.cells(),
        Some((i, n)) => grid.shard(i, n)?,
    };

    let partial = PathBuf::from(format!("{}.partial", a.out.display()));
    let current = settings(a, &w);
    map_table::check_checkpoint(&partial, &current)?;
    let mut done = map_table::Rows::new();
    map_table::read_rows(&a.out, &mut done)?;
    // A finished file of another grid (or shard) is not this map's: refuse rather than mix.
    let wanted: std::collections::HashSet<(u64, u64)> = cells
        .iter()
        .map(|c| map_table::key(c.contact, c.phase))
        .collect();
    if let Some(&(c, r)) = done.keys().find(|k| !wanted.contains(k)) {
        return Err(usage(format!(
            "cannot resume from {}: it holds the cell contact = {}, phase = {}, which is not in \
             this map's grid (--contact, --phase, --shard); use another --out or remove it",
            a.out.display(),
            f64::from_bits(c),
            f64::from_bits(r)
        )));
    }
    map_table::read_rows(&partial, &mut done)?;
    let todo: Vec<Cell> = cells
        .iter()
        .filter(|c| !done.contains_key(&map_table::key(c.contact, c.phase)))
        .copied()
        .collect();

    if !todo.is_empty() {
        let checkpoint = map_table::Checkpoint::open(&partial, &current)?;
        let bar = crate::progress::Progress::new("vibrissa map", todo.len() as u64, "cells", true);
        let on_done = |r: &CellResult| {
            checkpoint.append(r);
            bar.inc(1);
        };
        let results = map.compute(&todo, &on_done)?;
        bar.finish();
        checkpoint.finish()?;
        for r in results {
            done.insert(
                map_table::key(r.cell.contact, r.cell.phase),
                (r.tau_total_s, r.tau_filtered_s),
            );
        }
    }

    let rows: Vec<CellResult> = cells
        .iter()
        .map(|&cell| {
            let (t, f) = done[&map_table::key(cell.contact, cell.phase)];
            CellResult {
                cell,
                tau_total_s: t,
                tau_filtered_s: f,
            }
        })
        .collect();
    map_table::write_map(&a.out, &rows)?;
    if partial.exists() {
        std::fs::remove_file(&partial)
            .with_context(|| format!("cannot remove {}", partial.display()))?;
    }

    if let Some(p) = &a.plot {
        plot(p, &grid, &rows)?;
    }

    let total = TauSummary::of(rows.iter().map(|r| r.tau_total_s));
    let filtered = TauSummary::of(rows.iter().map(|r| r.tau_filtered_s));
    let stats = |s: &TauSummary| {
        json!({
            "detected": s.detected,
            "median_s": num(s.median_s),
            "iqr_s": num(s.iqr_s),
            "std_s": num(s.std_s),
        })
    };
    let v = json!({
        "cells": rows.len(),
        "computed": todo.len(),
        "detected_fraction_total": num(total.detected_fraction),
        "detected_fraction_filtered": num(filtered.detected_fraction),
        "tau_total": stats(&total),
        "tau_filtered": stats(&filtered),
        "sigma_w_Nm": num(map.sigma_w()),
        "sigma_filtered_Nm": num(map.sigma_filtered()),
        "threshold": a.threshold,
        "band_hz": [a.filter.band.0, a.filter.band.1],
        "order": a.filter.order,
        "noise_Nm": num(a.noise),
        "modes": a.modes,
        "rate_hz": num(a.rate),
        "settings": current,
    });
    let ms = |x: f64| x * 1e3;
    let text = format!(
        "{} cells ({} computed), sigma_w = {:.4e} N m, sigma_M~ = {:.4e} N m\n\
         total torque   : detected {:.3}, median {:.3} ms, IQR {:.3} ms, std {:.3} ms\n\
         filtered torque: detected {:.3}, median {:.3} ms, IQR {:.3} ms, std {:.3} ms\n",
        rows.len(),
        todo.len(),
        map.sigma_w(),
        map.sigma_filtered(),
        total.detected_fraction,
        ms(total.median_s),
        ms(total.iqr_s),
        ms(total.std_s),
        filtered.detected_fraction,
        ms(filtered.median_s),
        ms(filtered.iqr_s),
        ms(filtered.std_s),
    );
    emit(a.json, &v, &text)
}

/// `map.png` → `map_total.png`, `map_filtered.png`, one colour range (ms) for both.
fn plot(path: &Path, grid: &Grid, rows: &[CellResult]) -> anyhow::Result<()> {
    let stem = path
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_else(|| "map".into());
    let ext = path
        .extension()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_else(|| "png".into());
    let dir = path.parent().unwrap_or(Path::new(""));
    let (nc, np) = (grid.contacts.len(), grid.phases.len());
    // x = ε (nx = nc), y = R (ny = np): z[ip * nc + ic]; rows are contact-major (ic * np + ip).
    let z = |pick: fn(&CellResult) -> Option<f64>| {
        let mut z = vec![f64::NAN; nc * np];
        for (k, r) in rows.iter().enumerate() {
            let (ic, ip) = (k / np, k % np);
            z[ip * nc + ic] = pick(r).map_or(f64::NAN, |t| t * 1e3);
        }
        z
    };
    let zt = z(|r| r.tau_total_s);
    let zf = z(|r| r.tau_filtered_s);
    let finite = zt.iter().chain(&zf).copied().filter(|v| v.is_finite());
    let (lo, hi) = finite.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
        (a.min(v), b.max(v))
    });
    let range = if lo.is_finite() {
        Some((lo, if hi > lo { hi } else { lo + 1e-3 }))
    } else {
        None
    };
    for (name, title, z) in [
        ("total", "tau_M: M > k sigma_w", zt),
        ("filtered", "tau_M~: M~ > k sigma_M~", zf),
    ] {
        let mut h = Heatmap::new(
            title,
            "contact epsilon",
            "phi_c / phi0",
            "tau (ms)",
            grid.contacts.clone(),
            grid.phases.clone(),
            z,
        );
        h.z_range = range;
        save_heatmap(&dir.join(format!("{stem}_{name}.{ext}")), &h)?;
    }
    Ok(())
}
