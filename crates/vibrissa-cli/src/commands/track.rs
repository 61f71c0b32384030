//! `vibrissa track`: the whisker's profile in every frame of a recording (§2.2) and, for a given
//! whisker, the displacement U(s, t), the base curvature C(t) and the base torque M = K·C (§3.1).

use crate::args::{VideoArg, parse_frame_range};
use crate::args::{numbers, roi, sibling};
use crate::cli_error::usage;
use crate::output::{emit, num};
use crate::whisker_arg::WhiskerArgs;
use serde_json::json;
use std::path::{Path, PathBuf};
use vibrissa::track::{
    BackgroundChoice, BarycenterOptions, CurvatureModel, Direction, Polarity, Roi, TrackConfig,
    TrackRun, TrackedProfiles, Tracker, WhiskerInImage, WhiskingReference,
};
use vibrissa_io::NamedArray;
use vibrissa_io::plot::{LinePlot, Series, save_line_plot};

/// Profiles drawn by --plot.
const PLOT_PROFILES: usize = 5;

/// Bright whisker on dark, or dark on bright.
#[derive(clap::ValueEnum, Clone, Copy, Debug)]
pub enum PolarityArg {
    /// Bright whisker on a dark background (reflection lighting, as in the paper).
    Bright,
    /// Dark whisker on a bright background.
    Dark,
}

/// The level under the barycenter.
#[derive(clap::ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum LevelArg {
    /// The local background beside the window; the window centred on the estimate.
    Local,
    /// The window's lowest pixel; the window fixed on the brightest pixel (§2.2's plain barycenter).
    WindowMin,
}

/// Flags of `vibrissa track`.
#[derive(clap::Args)]
pub struct Args {
    #[command(flatten)]
    video: VideoArg,
    /// Whisker base in the image, X,Y (pixels, pixel centres at integers).
    #[arg(long, value_name = "X,Y")]
    base: String,
    /// Direction from the base toward the tip: +x, -x, +y or -y.
    #[arg(long, allow_hyphen_values = true)]
    direction: String,
    /// Region searched, X0,Y0,X1,Y1 (pixels, X1 and Y1 excluded). Default: the whole frame.
    #[arg(long, value_name = "X0,Y0,X1,Y1")]
    roi: Option<String>,
    /// Size of a pixel in the object plane (m, or 60um); default: the header's calibration.
    #[arg(long, value_parser = crate::units::length)]
    pixel_size: Option<f64>,
    /// Frames to track, A..B (B excluded). Default: all.
    #[arg(long, value_name = "A..B")]
    frames: Option<String>,
    /// Reference (unconstrained) profile: a frame FRAME, or the mean of frames A..B. Default: 0.
    #[arg(long, value_name = "FRAME|A..B", default_value = "0")]
    reference: String,
    /// Whisker brighter (bright) or darker (dark) than the background.
    #[arg(long, value_enum, default_value = "bright")]
    polarity: PolarityArg,
    /// Background removed first: none, median (of 25 frames spread over the tracked range) or the
    /// index of a dark frame without the whisker.
    #[arg(long, default_value = "none")]
    background: String,
    /// Half-width of the barycenter window (pixels), or auto: matched to the whisker's section in
    /// the first reference frame (the distance at which it falls to 10 % of its contrast).
    #[arg(long, value_name = "N|auto", default_value = "auto")]
    half_window: String,
    /// The level under the barycenter: local (the mean of the pixels beside the window, a Gaussian
    /// window centred on the estimate) or window-min (the window's lowest pixel, the paper's plain
    /// barycenter). Default: local with --half-window auto, window-min with a given half-window.
    #[arg(long, value_enum)]
    level: Option<LevelArg>,
    /// Least rise of the whisker above its surroundings, in stored pixel units. Default: 5 % of the
    /// full scale (13 for 8-bit, 205 for 12-bit).
    #[arg(long, value_parser = crate::units::number)]
    min_contrast: Option<f64>,
    /// Sliding-window smoothing of U (pixels; §2.2 uses 10).
    #[arg(long, default_value_t = 10)]
    smooth: usize,
    /// Whisker (preset or TOML): adds s, U_m, curvature_per_m and torque_Nm to the output.
    #[arg(long, value_name = "PRESET|FILE")]
    whisker: Option<String>,
    /// K of M = K·C (N·m²) from a calibration (§3.1); default: E·π·b⁴/4 of the whisker.
    #[arg(long, value_name = "K", value_parser = crate::units::number, requires = "whisker")]
    calibration: Option<f64>,
    /// Frame of the shock: adds the deflection wave front (§3.3.1), the position of the minimum of
    /// profile(t) − profile(shock) for each frame from the shock on (front_frame, front_arc_m or
    /// front_arc_px, front_time_s).
    #[arg(long, value_name = "FRAME")]
    shock: Option<usize>,
    #[command(flatten)]
    whisking: crate::args::WhiskingArgs,
    /// Output .npz file.
    #[arg(long)]
    out: PathBuf,
    /// Plot (PNG or SVG by extension): up to 5 profiles spread over the tracked frames and, with
    /// --whisker, the base curvature C(t) and torque M(t) beside it, in FILE-curvature.EXT and
    /// FILE-torque.EXT.
    #[arg(long, value_name = "FILE")]
    plot: Option<PathBuf>,
    /// Print a JSON summary.
    #[arg(long)]
    json: bool,
}

/// The --plot files: the profiles (transverse position against arc length from the base), and
/// C(t) and M(t) when a whisker was given.
fn plots(
    path: &Path,
    profiles: &[(usize, Vec<f64>)],
    grid_px: &[f64],
    pixel_m: Option<f64>,
    times: &[f64],
    t_label: &str,
    base: Option<(&[f64], &[f64])>,
) -> anyhow::Result<()> {
    let (scale, unit) = match pixel_m {
        Some(p) => (p * 1e3, "mm"),
        None => (1.0, "px"),
    };
    let arc: Vec<f64> = grid_px.iter().map(|g| g * scale).collect();
    let mut p = LinePlot::new(
        "Whisker profiles",
        &format!("arc length from the base ({unit})"),
        &format!("transverse position ({unit})"),
    );
    for (i, prof) in profiles {
        let y = prof.iter().map(|v| v * scale).collect();
        p = p.with(Series::line(&format!("frame {i}"), arc.clone(), y));
    }
    save_line_plot(path, &p)?;
    if let Some((c, m)) = base {
        let pc = LinePlot::new("Base curvature", t_label, "C (1/m)").with(Series::line(
            "C",
            times.to_vec(),
            c.to_vec(),
        ));
        save_line_plot(&sibling(path, "curvature"), &pc)?;
        let pm = LinePlot::new("Base torque M = K C", t_label, "M (N m)").with(Series::line(
            "M",
            times.to_vec(),
            m.to_vec(),
        ));
        save_line_plot(&sibling(path, "torque"), &pm)?;
    }
    Ok(())
}

pub fn run(a: &Args) -> anyhow::Result<()> {
    crate::args::check_outputs(&[Some(a.out.as_path()), a.plot.as_deref()])?;
    crate::args::check_window("smooth", a.smooth)?;
    if let Some(c) = a.min_contrast
        && !(c.is_finite() && (0.0..=65535.0).contains(&c))
    {
        return Err(usage(format!(
            "invalid --min-contrast {c}: must be in [0, 65535] stored units (16-bit full scale)"
        )));
    }
    let mut src = a.video.open()?;
    let meta = src.metadata().clone();
    let n_frames = meta.frames;
    let range = match &a.frames {
        Some(t) => parse_frame_range(t, n_frames)?,
        None => 0..n_frames,
    };
    let [bx, by] = numbers::<2>("base", &a.base)?;
    let direction = Direction::parse(&a.direction)?;
    let polarity = match a.polarity {
        PolarityArg::Bright => Polarity::Bright,
        PolarityArg::Dark => Polarity::Dark,
    };
    let (half_window, matched_window) = match a.half_window.trim() {
        "auto" => (5, true),
        t => match t.parse::<usize>() {
            Ok(h) if h >= 1 => {
                crate::args::check_window("half-window", h)?;
                (h, false)
            }
            _ => {
                return Err(usage(format!(
                    "invalid --half-window '{t}': auto or a whole number of pixels >= 1"
                )));
            }
        },
    };
    let level = a.level.unwrap_or(if matched_window {
        LevelArg::Local
    } else {
        LevelArg::WindowMin
    });
    let config = TrackConfig {
        roi: match &a.roi {
            Some(t) => roi(t, meta.width, meta.height)?,
            None => Roi::new(0, 0, meta.width, meta.height, meta.width, meta.height)?,
        },
        geometry: WhiskerInImage {
            base_x: bx,
            base_y: by,
            direction,
        },
        barycenter: BarycenterOptions {
            polarity,
            half_window,
            min_contrast: a.min_contrast.unwrap_or(0.05 * meta.max_value() as f64),
            local_level: level == LevelArg::Local,
        },
    };
    // Region and geometry checked before any frame is read.
    Tracker::new(config, meta.width, meta.height)?;
    let model = match &a.whisker {
        Some(w) => {
            let whisker = WhiskerArgs {
                whisker: w.clone(),
                tip: None,
                zeta: None,
            }
            .load()?;
            let pixel = a
                .pixel_size
                .or(meta.pixel_size_m)
                .ok_or_else(|| usage("give --pixel-size (the header has no pixel calibration)"))?;
            Some(CurvatureModel::new(
                &whisker,
                pixel,
                a.smooth,
                a.calibration,
            )?)
        }
        None => None,
    };
    let background = match a.background.as_str() {
        "none" => BackgroundChoice::None,
        "median" => BackgroundChoice::Median,
        t => match t.parse::<usize>() {
            Ok(i) if i < n_frames => BackgroundChoice::Frame(i),
            _ => {
                return Err(usage(format!(
                    "invalid --background '{t}': none, median or a frame index below {n_frames}"
                )));
            }
        },
    };
    // The reference profile: one frame or the mean of a range.
    let ref_range = parse_frame_range(&a.reference, n_frames).map_err(|_| {
        usage(format!(
            "invalid --reference '{}': FRAME or A..B within 0..{n_frames}",
            a.reference
        ))
    })?;
    if let Some(k) = a.shock
        && !range.contains(&k)
    {
        return Err(usage(format!(
            "invalid --shock {k}: must be a tracked frame, in {}..{}",
            range.start, range.end
        )));
    }
    let whisking = a
        .whisking
        .load()?
        .map(|(settings, slow)| WhiskingReference { settings, slow });
    if whisking.is_some() && model.is_none() {
        return Err(usage(
            "the whisking correction (--whisking-reference) needs --whisker",
        ));
    }
    if whisking.is_some() && meta.fps.is_none() {
        return Err(usage(
            "the whisking correction needs the frame rate: give --fps",
        ));
    }
    let is_whisking = whisking.is_some();
    let pixel = a.pixel_size.or(meta.pixel_size_m);
    // Frames whose profile is plotted: up to PLOT_PROFILES spread over the range.
    let plotted: Vec<usize> = match &a.plot {
        Some(_) => {
            let k = PLOT_PROFILES.min(range.len());
            (0..k).map(|j| range.start + j * range.len() / k).collect()
        }
        None => Vec::new(),
    };
    let request = TrackRun {
        config,
        frames: range.clone(),
        reference: ref_range.clone(),
        background,
        model,
        shock: a.shock,
        whisking,
        fps: meta.fps,
        pixel_size_m: pixel,
        keep_profiles: plotted,
        matched_window,
    };
    let out = request
        .run::<anyhow::Error>(meta.width, meta.height, n_frames, &mut |r, sink| {
            crate::args::for_each_batch("vibrissa track", src.as_mut(), r, |first, frames| {
                sink(first, frames)
            })
        })
        .map_err(|e| {
            if is_whisking && e.downcast_ref::<vibrissa::Error>().is_some() {
                usage(format!(
                    "the whisking correction (--whisking-reference, --free-until): {e}"
                ))
            } else {
                e
            }
        })?;
    if out.background_removed_whisker() {
        eprintln!(
            "warning: --background median removed {:.0} % of the whisker's contrast (a whisker that \
             barely moves is part of its own median): the positions are mostly noise; give a frame \
             without the whisker (--background FRAME) or --background none",
            100.0 * (1.0 - out.contrast_kept.unwrap_or(0.0).max(0.0))
        );
    }
    let (out_half_window, out_contrast_kept) = (out.half_window, out.contrast_kept);
    let lines = out.lines.len();
    let grid = out.grid_px.clone();
    let (curvature, torque) = (out.curvature_per_m.clone(), out.torque_nm.clone());

    let nf = range.len();
    let tracked_fraction = out.tracked_fraction;
    let arr = |name: &str, shape: Vec<usize>, data: Vec<f64>| NamedArray {
        name: name.into(),
        shape,
        data,
    };
    let mut arrays = vibrissa_io::tracked::tracked_arrays(TrackedProfiles {
        lines: out.lines.clone(),
        axis: direction.axis,
        positions: out.positions,
        frames: range.clone().map(|i| i as f64).collect(),
        time_s: meta
            .fps
            .map(|_| range.clone().filter_map(|i| meta.time_s(i)).collect()),
        base: Some([bx, by]),
        direction: Some(direction),
        pixel_size_m: pixel,
    });
    if let Some(m) = &model {
        arrays.push(arr("arc_m", vec![grid.len()], m.arc_m(&grid)));
        arrays.push(arr("s", vec![grid.len()], m.s(&grid)));
        arrays.push(arr("U_m", vec![nf, grid.len()], out.u_m));
        arrays.push(arr("curvature_per_m", vec![nf], curvature.clone()));
        arrays.push(arr("torque_Nm", vec![nf], torque.clone()));
    }
    if a.shock.is_some() {
        let nfront = out.front_frame.len();
        if meta.fps.is_some() {
            let t = out
                .front_frame
                .iter()
                .filter_map(|&i| meta.time_s(i as usize))
                .collect();
            arrays.push(arr("front_time_s", vec![nfront], t));
        }
        arrays.push(arr("front_frame", vec![nfront], out.front_frame));
        let name = if pixel.is_some() {
            "front_arc_m"
        } else {
            "front_arc_px"
        };
        arrays.push(arr(name, vec![nfront], out.front_arc));
    }
    vibrissa_io::write_npz(&a.out, &arrays)?;
    if let Some(path) = &a.plot {
        let times: Vec<f64> = range
            .clone()
            .map(|i| meta.time_s(i).unwrap_or(i as f64))
            .collect();
        let t_label = if meta.fps.is_some() {
            "time (s)"
        } else {
            "frame"
        };
        plots(
            path,
            &out.profiles,
            &grid,
            model.as_ref().map(|m| m.pixel_size_m).or(pixel),
            &times,
            t_label,
            model
                .as_ref()
                .map(|_| (curvature.as_slice(), torque.as_slice())),
        )?;
    }

    let fraction = tracked_fraction;
    let mut v = json!({
        "out": a.out.display().to_string(),
        "frames": nf,
        "first_frame": range.start,
        "lines": lines,
        "tracked_fraction": num(fraction),
        "half_window": out_half_window,
        "level": if level == LevelArg::Local { "local" } else { "window-min" },
        "background_contrast_kept": out_contrast_kept.map_or(serde_json::Value::Null, num),
        "reference": format!("{}..{}", ref_range.start, ref_range.end),
        "arrays": arrays.iter().map(|x| x.name.clone()).collect::<Vec<_>>(),
    });
    let mut text = format!(
        "tracked {nf} frames x {lines} lines ({:.1} % with a whisker) -> {}\n\
         barycenter: half-window {out_half_window} px{}, {} level\n",
        100.0 * fraction,
        a.out.display(),
        if matched_window { " (matched)" } else { "" },
        if level == LevelArg::Local {
            "local"
        } else {
            "window-min"
        },
    );
    if let Some(m) = &model {
        let finite: Vec<f64> = curvature
            .iter()
            .copied()
            .filter(|c| c.is_finite())
            .collect();
        // NaN (null in JSON) when no frame had enough of the whisker for a fit.
        let max_abs = finite.iter().fold(f64::NAN, |s, c| s.max(c.abs()));
        v["pixel_size_m"] = num(m.pixel_size_m);
        v["stiffness_Nm2"] = num(m.stiffness_nm2);
        v["max_abs_curvature_per_m"] = num(max_abs);
        text.push_str(&format!(
            "pixel size {:.4e} m, K = {:.4e} N m^2, max |C| = {max_abs:.4e} 1/m\n",
            m.pixel_size_m, m.stiffness_nm2
        ));
    }
    emit(a.json, &v, &text)
}
