//! `vibrissa trace --from-whisk` and `--from-dlc`: the curves that Janelia whisk or DeepLabCut drew,
//! measured as traced curves are (`vibrissa::trace::measure_polyline`), each whisker found in every
//! frame by its base or label (whisk, `vibrissa::trace::identity`) or as a chain of nodes
//! (DeepLabCut). A whisker missing in a frame is NaN in that frame's row (`lost` = 1).

use super::{
    Args, InterpolateArg, Measured, bases, mean_curvature, measure_options, torque_factor,
};
use crate::cli_error::usage;
use serde_json::json;
use std::ops::Range;
use std::path::Path;
use vibrissa::trace::{CurvatureTorque, Identity, Interpolation, MeasureOptions, Traced};
use vibrissa_io::dlc::{NodeChain, measure_chains, read_dlc_csv};
use vibrissa_io::whisk::{
    has_labels, join_measurements, measure_whiskers, read_measurements, read_whiskers,
};

fn interpolation(a: &Args, default: Interpolation) -> Interpolation {
    match a.interpolate {
        None => default,
        Some(InterpolateArg::Linear) => Interpolation::Linear,
        Some(InterpolateArg::Spline) => Interpolation::Spline,
    }
}

/// Frame numbers `FRAME`, `A..B`, `A..` or `..B` (B excluded) among the file's `first..end`.
fn frame_numbers(flag: &str, text: &str, first: u64, end: u64) -> anyhow::Result<Range<u64>> {
    let bad = || {
        usage(format!(
            "invalid --{flag} '{text}': FRAME or A..B with frame numbers of the file, \
             {first} <= A < B <= {end} (B excluded)"
        ))
    };
    let parse = |s: &str, default: u64| -> anyhow::Result<u64> {
        let s = s.trim();
        if s.is_empty() {
            Ok(default)
        } else {
            s.parse().map_err(|_| bad())
        }
    };
    let r = match text.split_once("..") {
        Some((a, b)) => parse(a, first)?..parse(b, end)?,
        None => {
            let a = parse(text, u64::MAX)?;
            a..a.saturating_add(1)
        }
    };
    if r.start < first || r.start >= r.end || r.end > end {
        return Err(bad());
    }
    Ok(r)
}

/// The rate (`--fps`) and pixel size (`--pixel-size`) given for files that store neither.
fn rate_and_pixel(a: &Args) -> anyhow::Result<(Option<f64>, Option<f64>)> {
    if let Some(f) = a.fps
        && !(f.is_finite() && f > 0.0)
    {
        return Err(usage(format!("invalid --fps {f}: must be > 0 Hz")));
    }
    if let Some(p) = a.pixel_size
        && !(p.is_finite() && p > 0.0)
    {
        return Err(usage(format!("invalid --pixel-size {p}: must be > 0 m")));
    }
    Ok((a.fps, a.pixel_size))
}

/// `m` (its source's part: bases, pixel, torque factor, summary) completed with the output rows,
/// their frames and times and the reference κ, from the measured rows of every frame of a file
/// (`frames[i]` the frame number of `all[i]`).
fn assemble(
    a: &Args,
    all: Vec<Vec<Traced>>,
    frames: &[u64],
    mut m: Measured,
) -> anyhow::Result<Measured> {
    let first = frames.iter().copied().min().unwrap_or(0);
    let end = frames.iter().copied().max().map_or(0, |f| f + 1);
    let range = match &a.frames {
        Some(t) => frame_numbers("frames", t, first, end)?,
        None => first..end,
    };
    let nw = m.base_px.len();
    if m.torque.is_some() {
        let text = a.reference.clone().unwrap_or_else(|| first.to_string());
        let rr = frame_numbers("reference", &text, first, end)?;
        let k = mean_curvature(
            frames
                .iter()
                .zip(&all)
                .filter(|(f, _)| rr.contains(f))
                .map(|(_, r)| r.as_slice()),
            nw,
        );
        if let Some(w) = k.iter().position(|c| !c.is_finite()) {
            return Err(usage(format!(
                "invalid --reference '{text}': whisker {w} has no curvature in those frames \
                 (missing, or shorter than --at {}): choose frames where it is found",
                a.at
            )));
        }
        m.kappa_ref = k;
    }
    let (fps, _) = rate_and_pixel(a)?;
    for (f, r) in frames.iter().zip(all) {
        if range.contains(f) {
            m.rows.push(r);
            m.frame.push(*f as f64);
            m.time_s.push(fps.map_or(f64::NAN, |r| *f as f64 / r));
        }
    }
    if m.rows.is_empty() {
        return Err(usage(format!(
            "invalid --frames '{}': no frame of the file in it",
            a.frames.as_deref().unwrap_or("")
        )));
    }
    Ok(m)
}

/// The source's part of a [`Measured`]; [`assemble`] adds the rows.
fn source(
    base_px: Vec<[f64; 2]>,
    opt: &MeasureOptions,
    torque: Option<CurvatureTorque>,
    pixel: Option<f64>,
    summary: serde_json::Map<String, serde_json::Value>,
    headline: String,
) -> Measured {
    Measured {
        rows: Vec::new(),
        frame: Vec::new(),
        time_s: Vec::new(),
        base_px,
        pixel,
        kappa_ref: Vec::new(),
        torque,
        at: opt.curvature_at,
        summary,
        headline,
    }
}

/// The whiskers of a whisk `.whiskers` file, by base or label.
pub(super) fn from_whisk(a: &Args, path: &Path) -> anyhow::Result<Measured> {
    let opt = measure_options(a, interpolation(a, Interpolation::Linear))?;
    let (_, pixel) = rate_and_pixel(a)?;
    let torque = torque_factor(a, opt.curvature_at, pixel, "whisk files record none")?;
    let segments = read_whiskers(path)?;
    if segments.is_empty() {
        return Err(usage(format!("{}: no segments", path.display())));
    }
    let measurements = a
        .measurements
        .as_deref()
        .map(read_measurements)
        .transpose()?;
    let labels = join_measurements(
        path,
        &segments,
        a.measurements.as_deref().zip(measurements.as_deref()),
    )?;
    let identities: Vec<Identity> = if !a.label.is_empty() {
        if let Some(l) = a.label.iter().find(|&&l| l < 0) {
            return Err(usage(format!(
                "invalid --label {l}: must be ≥ 0 (whisk's identity of a whisker; −1 is not one)"
            )));
        }
        let rows = measurements.as_deref().unwrap_or_default();
        if !has_labels(rows) {
            return Err(usage(format!(
                "--label: {} carries no whisk labels (every state is 0, as whisk's measure \
                 leaves it): run whisk's classify first, or name the whiskers by --base X,Y",
                a.measurements.as_deref().unwrap_or(path).display()
            )));
        }
        a.label.iter().map(|&l| Identity::Label(l)).collect()
    } else if !a.base.is_empty() {
        if !(a.max_distance.is_finite() && a.max_distance > 0.0) {
            return Err(usage(format!(
                "invalid --max-distance {}: must be > 0 px",
                a.max_distance
            )));
        }
        bases(a)?
            .into_iter()
            .map(|[x, y]| Identity::Base {
                x,
                y,
                max_distance_px: a.max_distance,
            })
            .collect()
    } else {
        return Err(usage(
            "--from-whisk: name each whisker by --base X,Y (the segment whose end is nearest), or \
             by --label N with --measurements",
        ));
    };
    let base_px: Vec<[f64; 2]> = identities
        .iter()
        .map(|id| match *id {
            Identity::Base { x, y, .. } => [x, y],
            Identity::Label(_) => [f64::NAN; 2],
        })
        .collect();
    let nw = identities.len();
    let measured = measure_whiskers(path, &segments, &labels, &identities, &opt)?;
    let (first, last) = (
        measured.frames.first().copied().unwrap_or(0),
        measured.frames.last().copied().unwrap_or(0),
    );
    let (all, frames, mut distances) = (measured.rows, measured.frames, measured.distances_px);
    let median = |v: &mut Vec<f64>| {
        v.retain(|d| d.is_finite());
        v.sort_by(f64::total_cmp);
        v.get(v.len() / 2).copied().unwrap_or(f64::NAN)
    };
    let mut summary = serde_json::Map::new();
    summary.insert("source".into(), json!("whisk"));
    summary.insert("segments".into(), json!(segments.len()));
    summary.insert(
        "identity".into(),
        json!(if a.label.is_empty() { "base" } else { "label" }),
    );
    summary.insert(
        "median_base_distance_px".into(),
        serde_json::Value::Array(
            distances
                .iter_mut()
                .map(|d| crate::output::num(median(d)))
                .collect(),
        ),
    );
    let headline = format!(
        "measured {nw} whisker(s) in whisk's {} segments of frames {first}..={last} of {} -> {}\n",
        segments.len(),
        path.display(),
        a.out.display()
    );
    let m = source(base_px, &opt, torque, pixel, summary, headline);
    assemble(a, all, &frames, m)
}

/// The whiskers of a DeepLabCut table, each a chain of nodes.
pub(super) fn from_dlc(a: &Args, path: &Path) -> anyhow::Result<Measured> {
    let opt = measure_options(a, interpolation(a, Interpolation::Spline))?;
    let (_, pixel) = rate_and_pixel(a)?;
    if !(a.min_likelihood.is_finite() && (0.0..=1.0).contains(&a.min_likelihood)) {
        return Err(usage(format!(
            "invalid --min-likelihood {}: must be in [0, 1]",
            a.min_likelihood
        )));
    }
    if a.nodes.is_empty() {
        return Err(usage(
            "--from-dlc: give each whisker's nodes, base first: --nodes NAME,NAME,… or a prefix \
             such as --nodes w1_ (repeat per whisker)",
        ));
    }
    let torque = torque_factor(a, opt.curvature_at, pixel, "DeepLabCut tables record none")?;
    let table = read_dlc_csv(path)?;
    if table.frames.is_empty() {
        return Err(usage(format!("{}: no frames", path.display())));
    }
    let chains: Vec<Vec<usize>> = a
        .nodes
        .iter()
        .map(|n| table.chain(&NodeChain::parse(n), a.individual.as_deref(), path))
        .collect::<Result<_, _>>()?;
    let nw = chains.len();
    let (all, dropped) = measure_chains(path, &table, &chains, a.min_likelihood, &opt)?;
    let mut summary = serde_json::Map::new();
    summary.insert("source".into(), json!("deeplabcut"));
    summary.insert(
        "nodes".into(),
        json!(chains.iter().map(Vec::len).collect::<Vec<_>>()),
    );
    summary.insert("dropped_nodes".into(), json!(dropped));
    let headline = format!(
        "measured {nw} whisker(s) as chains of DeepLabCut nodes in {} frames of {} -> {}\n",
        table.frames.len(),
        path.display(),
        a.out.display()
    );
    let m = source(
        vec![[f64::NAN; 2]; nw],
        &opt,
        torque,
        pixel,
        summary,
        headline,
    );
    assemble(a, all, &table.frames, m)
}
