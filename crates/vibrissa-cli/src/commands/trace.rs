//! `vibrissa trace`: every whisker of a pad followed as a curve in every frame of a recording, from
//! its base point (ridge tracing, `vibrissa::trace`): points at a fixed arc spacing, the traced
//! length, the base angle and the curvature, and with a whisker the base torque EI(s)·Δκ.

use crate::args::{VideoArg, parse_frame_range};
use crate::args::{numbers, numbers_sep};
use crate::cli_error::usage;
use crate::output::{emit, num};
use crate::whisker_arg::WhiskerArgs;
use serde_json::json;
use std::path::PathBuf;
use vibrissa::trace::{CurvatureAt, Seed, TorqueGauge, TraceOptions, Traced, Tracer};
use vibrissa::track::{Polarity, Roi};
use vibrissa_io::video::FrameSource;
use vibrissa_io::{NamedArray, Table, write_npz, write_table};

/// Polarity of the whiskers.
#[derive(clap::ValueEnum, Clone, Copy, Debug)]
pub enum PolarityArg {
    /// From the image at the bases.
    Auto,
    /// Dark whiskers on a bright (back-lit) background.
    Dark,
    /// Bright whiskers on a dark background (the paper's lighting).
    Bright,
}

/// Flags of `vibrissa trace`.
#[derive(clap::Args)]
pub struct Args {
    #[command(flatten)]
    video: VideoArg,
    /// Base (follicle end) of a whisker, X,Y in pixels (pixel centres at integers): a point on the
    /// whisker near the face. Repeat for each whisker.
    #[arg(long, value_name = "X,Y", required = true)]
    base: Vec<String>,
    /// Rough direction from the base toward the tip (degrees, counter-clockwise from +x as the
    /// image is displayed): once for all whiskers or once per --base. Default: found from the image.
    #[arg(long, value_name = "DEG", allow_hyphen_values = true)]
    direction: Vec<String>,
    /// Whiskers darker or brighter than the background.
    #[arg(long, value_enum, default_value = "auto")]
    polarity: PolarityArg,
    /// Arc-length spacing of the output points (pixels).
    #[arg(long, default_value_t = 1.0, value_parser = crate::units::number)]
    spacing: f64,
    /// Curvature at arc S from the base, or averaged over S0:S1 (pixels).
    #[arg(long, value_name = "S|S0:S1", default_value = "5:55")]
    at: String,
    /// Fit window of the curvature at one arc length (pixels).
    #[arg(long, default_value_t = 20.0, value_parser = crate::units::number)]
    window: f64,
    /// Scale of the ridge detector, the Gaussian σ (pixels): about the whisker's half-width.
    #[arg(long, default_value_t = 1.5, value_parser = crate::units::number)]
    sigma: f64,
    /// Least contrast of a whisker at its base (stored units). Default: 4 % of the full scale.
    #[arg(long, value_parser = crate::units::number)]
    min_contrast: Option<f64>,
    /// Region searched, X0,Y0,X1,Y1 (pixels, X1 and Y1 excluded). Default: the whole frame.
    #[arg(long, value_name = "X0,Y0,X1,Y1")]
    roi: Option<String>,
    /// Frames to trace, A..B (B excluded). Default: all.
    #[arg(long, value_name = "A..B")]
    frames: Option<String>,
    /// Size of a pixel in the object plane (m, or 60um): adds curvature_per_m. Default: the
    /// header's calibration, if any.
    #[arg(long, value_parser = crate::units::length)]
    pixel_size: Option<f64>,
    /// Whisker (preset or TOML): adds torque_Nm = EI(s)·(κ − κ_ref) at the arc of --at.
    #[arg(long, value_name = "PRESET|FILE")]
    whisker: Option<String>,
    /// Reference (unloaded) frames of the torque: FRAME or A..B (mean curvature). Default: 0.
    #[arg(
        long,
        value_name = "FRAME|A..B",
        default_value = "0",
        requires = "whisker"
    )]
    reference: String,
    /// Output .npz file.
    #[arg(short, long)]
    out: PathBuf,
    /// Also write the per-frame table (length, angle, curvature per whisker) as CSV.
    #[arg(long, value_name = "FILE.csv")]
    csv: Option<PathBuf>,
    /// Print a JSON summary.
    #[arg(long)]
    json: bool,
}

fn roi(text: &str, width: usize, height: usize) -> anyhow::Result<Roi> {
    let v: [f64; 4] = numbers("roi", text)?;
    if v.iter().any(|x| *x < 0.0 || x.fract() != 0.0) {
        return Err(usage(format!(
            "invalid --roi '{text}': expected non-negative whole pixels"
        )));
    }
    let [x0, y0, x1, y1] = v.map(|x| x as usize);
    Ok(Roi::new(x0, y0, x1, y1, width, height)?)
}

fn degrees(text: &str) -> anyhow::Result<f64> {
    let t = text.trim();
    let t = t.strip_suffix("deg").unwrap_or(t).trim();
    t.parse::<f64>()
        .ok()
        .filter(|v| v.is_finite())
        .ok_or_else(|| usage(format!("invalid --direction '{text}': expected degrees")))
}

fn curvature_at(text: &str, window: f64) -> anyhow::Result<CurvatureAt> {
    if text.contains(':') {
        let [a, b] = numbers_sep::<2>("at", text, ':')?;
        Ok(CurvatureAt::Interval {
            from_px: a,
            to_px: b,
        })
    } else {
        let [s] = numbers::<1>("at", text)?;
        Ok(CurvatureAt::Point {
            arc_px: s,
            window_px: window,
        })
    }
}

/// Traces frames `range` of `src` in batches; `each(index, traces)`.
fn trace_range(
    src: &mut dyn FrameSource,
    tracer: &mut Tracer,
    range: std::ops::Range<usize>,
    mut each: impl FnMut(usize, Vec<Traced>),
) -> anyhow::Result<()> {
    crate::args::for_each_batch(src, range, |first, frames| {
        for (k, row) in tracer.trace_batch(frames)?.into_iter().enumerate() {
            each(first + k, row);
        }
        Ok(())
    })
}

pub fn run(a: &Args) -> anyhow::Result<()> {
    let mut src = a.video.open()?;
    let meta = src.metadata().clone();
    let n_frames = meta.frames;
    let range = match &a.frames {
        Some(t) => parse_frame_range(t, n_frames)?,
        None if n_frames > 0 => 0..n_frames,
        None => return Err(usage("the recording has no frames")),
    };
    let dirs: Vec<f64> = a
        .direction
        .iter()
        .map(|d| degrees(d))
        .collect::<anyhow::Result<_>>()?;
    if !(dirs.len() <= 1 || dirs.len() == a.base.len()) {
        return Err(usage(format!(
            "invalid --direction: give it once, or once per --base ({} bases, {} directions)",
            a.base.len(),
            dirs.len()
        )));
    }
    let seeds: Vec<Seed> = a
        .base
        .iter()
        .enumerate()
        .map(|(k, b)| {
            let [x, y] = numbers::<2>("base", b)?;
            Ok(Seed {
                base_x: x,
                base_y: y,
                direction_deg: dirs.get(k).or(dirs.first()).copied(),
            })
        })
        .collect::<anyhow::Result<_>>()?;
    if !(a.spacing.is_finite() && a.spacing > 0.0) {
        return Err(usage(format!(
            "invalid --spacing {}: must be > 0 px",
            a.spacing
        )));
    }
    let options = TraceOptions {
        sigma_px: a.sigma,
        polarity: match a.polarity {
            PolarityArg::Auto => None,
            PolarityArg::Dark => Some(Polarity::Dark),
            PolarityArg::Bright => Some(Polarity::Bright),
        },
        min_contrast: a.min_contrast.unwrap_or(0.04 * meta.max_value() as f64),
        spacing_px: a.spacing,
        curvature_at: curvature_at(&a.at, a.window)?,
        roi: a
            .roi
            .as_deref()
            .map(|r| roi(r, meta.width, meta.height))
            .transpose()?,
        ..TraceOptions::default()
    };
    let mut tracer = Tracer::new(&seeds, options, meta.width, meta.height)?;
    let pixel = a.pixel_size.or(meta.pixel_size_m);
    // The arc of the curvature, for EI(s).
    let arc_used_px = match options.curvature_at {
        CurvatureAt::Point { arc_px, .. } => arc_px,
        CurvatureAt::Interval { from_px, to_px } => 0.5 * (from_px + to_px),
    };
    let gauge = match &a.whisker {
        Some(w) => {
            let whisker = WhiskerArgs {
                whisker: w.clone(),
                tip: None,
                zeta: None,
            }
            .load()?;
            let px =
                pixel.ok_or_else(|| usage("--whisker needs --pixel-size (the header has none)"))?;
            Some(TorqueGauge::new(&whisker, arc_used_px, px)?)
        }
        None => None,
    };

    let nw = seeds.len();
    let mut rows: Vec<Vec<Traced>> = Vec::with_capacity(range.len());
    trace_range(src.as_mut(), &mut tracer, range.clone(), |_, row| {
        rows.push(row)
    })?;
    let polarity = tracer.polarity();

    // Reference curvature per whisker: a fresh tracer over the reference frames.
    let kappa_ref: Vec<f64> = if gauge.is_some() {
        let rr = parse_frame_range(&a.reference, n_frames).map_err(|_| {
            usage(format!(
                "invalid --reference '{}': FRAME or A..B within 0..{n_frames}",
                a.reference
            ))
        })?;
        let mut t = Tracer::new(&seeds, options, meta.width, meta.height)?;
        let mut seen: Vec<Vec<f64>> = vec![Vec::new(); nw];
        trace_range(src.as_mut(), &mut t, rr, |_, row| {
            for (s, tr) in seen.iter_mut().zip(&row) {
                s.push(tr.curvature_per_px);
            }
        })?;
        seen.into_iter().map(TorqueGauge::reference).collect()
    } else {
        Vec::new()
    };

    let nf = rows.len();
    let points = rows.iter().flatten().map(|t| t.x.len()).max().unwrap_or(0);
    let mut x_px = vec![f64::NAN; nw * nf * points];
    let mut y_px = vec![f64::NAN; nw * nf * points];
    let per = |f: &dyn Fn(&Traced) -> f64| -> Vec<f64> {
        let mut v = vec![f64::NAN; nw * nf];
        for (j, row) in rows.iter().enumerate() {
            for (k, t) in row.iter().enumerate() {
                v[k * nf + j] = f(t);
            }
        }
        v
    };
    for (j, row) in rows.iter().enumerate() {
        for (k, t) in row.iter().enumerate() {
            let o = (k * nf + j) * points;
            x_px[o..o + t.x.len()].copy_from_slice(&t.x);
            y_px[o..o + t.y.len()].copy_from_slice(&t.y);
        }
    }
    let length = per(&|t| t.length_px);
    let angle = per(&|t| t.angle_deg);
    let curv = per(&|t| t.curvature_per_px);
    let lost = per(&|t| if t.lost { 1.0 } else { 0.0 });
    let bridged = per(&|t| t.bridged_px);
    let frame: Vec<f64> = range.clone().map(|i| i as f64).collect();
    let time_s: Vec<f64> = range
        .clone()
        .map(|i| meta.time_s(i).unwrap_or(f64::NAN))
        .collect();
    let arr = |name: &str, shape: Vec<usize>, data: Vec<f64>| NamedArray {
        name: name.into(),
        shape,
        data,
    };
    let mut arrays = vec![
        arr("x_px", vec![nw, nf, points], x_px),
        arr("y_px", vec![nw, nf, points], y_px),
        arr(
            "arc_px",
            vec![points],
            (0..points).map(|i| i as f64 * a.spacing).collect(),
        ),
        arr(
            "base_px",
            vec![nw, 2],
            seeds.iter().flat_map(|s| [s.base_x, s.base_y]).collect(),
        ),
        arr("length_px", vec![nw, nf], length.clone()),
        arr("angle_deg", vec![nw, nf], angle.clone()),
        arr("curvature_per_px", vec![nw, nf], curv.clone()),
        arr("lost", vec![nw, nf], lost.clone()),
        arr("bridged_px", vec![nw, nf], bridged),
        arr("frame", vec![nf], frame.clone()),
        arr("time_s", vec![nf], time_s.clone()),
    ];
    let curv_m: Option<Vec<f64>> = pixel.map(|p| curv.iter().map(|c| c / p).collect());
    if let Some(c) = &curv_m {
        arrays.push(arr("curvature_per_m", vec![nw, nf], c.clone()));
    }
    let torque: Option<Vec<f64>> = gauge.map(|g| {
        (0..nw * nf)
            .map(|i| g.torque(curv[i], kappa_ref[i / nf.max(1)]))
            .collect()
    });
    if let Some(t) = &torque {
        arrays.push(arr("torque_Nm", vec![nw, nf], t.clone()));
    }
    write_npz(&a.out, &arrays)?;
    if let Some(path) = &a.csv {
        let mut table = Table::new()
            .with("frame", frame.clone())
            .with("time_s", time_s.clone());
        for k in 0..nw {
            let col = |v: &[f64]| v[k * nf..(k + 1) * nf].to_vec();
            table = table
                .with(&format!("w{k}_length_px"), col(&length))
                .with(&format!("w{k}_angle_deg"), col(&angle))
                .with(&format!("w{k}_curvature_per_px"), col(&curv))
                .with(&format!("w{k}_lost"), col(&lost));
            if let Some(c) = &curv_m {
                table = table.with(&format!("w{k}_curvature_per_m"), col(c));
            }
            if let Some(t) = &torque {
                table = table.with(&format!("w{k}_torque_Nm"), col(t));
            }
        }
        write_table(path, &table)?;
    }

    let lost_frames: Vec<usize> = (0..nw)
        .map(|k| {
            lost[k * nf..(k + 1) * nf]
                .iter()
                .filter(|&&l| l > 0.5)
                .count()
        })
        .collect();
    let median_length: Vec<f64> = (0..nw)
        .map(|k| {
            let mut v: Vec<f64> = length[k * nf..(k + 1) * nf]
                .iter()
                .copied()
                .filter(|l| l.is_finite())
                .collect();
            v.sort_by(f64::total_cmp);
            v.get(v.len() / 2).copied().unwrap_or(f64::NAN)
        })
        .collect();
    let pol = match polarity {
        Some(Polarity::Dark) => "dark",
        Some(Polarity::Bright) => "bright",
        None => "unknown",
    };
    let v = json!({
        "out": a.out.display().to_string(),
        "frames": nf,
        "whiskers": nw,
        "polarity": pol,
        "points": points,
        "lost_frames": lost_frames,
        "median_length_px": median_length.iter().map(|&l| num(l)).collect::<Vec<_>>(),
    });
    let mut text = format!(
        "traced {nw} whisker(s) in {nf} frames ({pol} on {}) -> {}\n",
        if pol == "dark" { "bright" } else { "dark" },
        a.out.display()
    );
    for k in 0..nw {
        text += &format!(
            "whisker {k}: median length {:.1} px, lost in {} frame(s)\n",
            median_length[k], lost_frames[k]
        );
    }
    emit(a.json, &v, &text)
}
