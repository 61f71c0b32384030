//! `vibrissa torque`: the base curvature C(t) and torque M = K·C (§2.2, §3.1) from the profiles that
//! `vibrissa track` wrote, with the same reference, smoothing and calibration options, and the
//! whisking-experiment correction of §2.2 (second bullet) shared with `track`.

use crate::cli_error::usage;
use crate::output::{emit, num};
use crate::whisker_arg::WhiskerArgs;
use serde_json::json;
use std::path::{Path, PathBuf};
use vibrissa::track::{
    Axis, CurvatureModel, Direction, Geometry, ProfileSeries, PulsationRanges, WhiskingCorrection,
    arc_profile, mean_profile,
};
use vibrissa_io::plot::{LinePlot, Series, save_line_plot};
use vibrissa_io::{Table, npz_array, read_npz, write_table};

/// The whisking correction's flags (on `track` and `torque`).
#[derive(clap::Args, Debug, Clone)]
pub struct WhiskingArgs {
    /// Whisking correction (§2.2): the tracked profiles (an NPZ of `vibrissa track`, same region,
    /// base and direction) of the slow twin recording, whose sine amplitude per s is the rigid motion.
    #[arg(long, value_name = "SLOW.npz", requires = "free_until")]
    pub whisking_reference: Option<PathBuf>,
    /// Whisking correction: the fast recording is in free air before this time (s; `40ms`); its sine
    /// fits there give the pulsation and phase per s.
    #[arg(long, value_name = "T", value_parser = crate::units::time, requires = "whisking_reference")]
    pub free_until: Option<f64>,
    /// Whisking correction: nominal whisking frequencies of the slow and fast recordings (Hz), each
    /// searched within ±30 %.
    #[arg(long, value_name = "SLOW,FAST", default_value = "0.5,15")]
    pub whisking_hz: String,
}

/// Tracked profiles as `vibrissa track` writes them.
pub struct Tracked {
    /// The lines tracked (columns along x, rows along y), consecutive.
    pub lines: std::ops::Range<usize>,
    /// The axis the lines run along: X when `x_px` lists them (a whisker along x).
    pub axis: Axis,
    /// Positions across, rows × lines (pixels).
    pub positions: Vec<f64>,
    /// Frame number of each row.
    pub frames: Vec<f64>,
    /// Time of each row (s), when the recording had a rate.
    pub time_s: Option<Vec<f64>>,
    /// The base (pixels), when recorded.
    pub base: Option<[f64; 2]>,
    /// The direction, when recorded.
    pub direction: Option<Direction>,
    /// The pixel size (m), when known.
    pub pixel_size_m: Option<f64>,
}

impl Tracked {
    /// Number of rows (frames).
    pub fn rows(&self) -> usize {
        self.frames.len()
    }
}

/// The `direction` array of a tracked NPZ: the unit vector from the base toward the tip.
pub fn direction_vector(d: Direction) -> [f64; 2] {
    let s = if d.increasing { 1.0 } else { -1.0 };
    match d.axis {
        Axis::X => [s, 0.0],
        Axis::Y => [0.0, s],
    }
}

/// Reads a tracked-profiles NPZ.
pub fn read_tracked(path: &Path) -> anyhow::Result<Tracked> {
    let arrays = read_npz(path)?;
    let bad = |d: String| usage(format!("{}: {d}", path.display()));
    let find = |n: &str| arrays.iter().find(|a| a.name == n);
    let direction = match find("direction").map(|a| a.data.as_slice()) {
        None => None,
        Some([dx, dy]) => Some(match (*dx, *dy) {
            (x, y) if x == 1.0 && y == 0.0 => Direction::parse("+x")?,
            (x, y) if x == -1.0 && y == 0.0 => Direction::parse("-x")?,
            (x, y) if x == 0.0 && y == 1.0 => Direction::parse("+y")?,
            (x, y) if x == 0.0 && y == -1.0 => Direction::parse("-y")?,
            _ => return Err(bad(format!("direction [{dx}, {dy}] is not an image axis"))),
        }),
        Some(_) => return Err(bad("direction must hold 2 values".into())),
    };
    // The 1-d one of x_px / y_px lists the lines, the 2-d one holds the positions.
    let (xa, ya) = (
        npz_array(&arrays, "x_px", path)?,
        npz_array(&arrays, "y_px", path)?,
    );
    let (lines_a, pos_a) = match (xa.shape.len(), ya.shape.len()) {
        (1, 2) => (xa, ya),
        (2, 1) => (ya, xa),
        _ => {
            return Err(bad(
                "expected x_px and y_px of `vibrissa track`: one 1-d (the lines), one 2-d (frames x lines)"
                    .into(),
            ));
        }
    };
    if let Some(d) = direction {
        let expect = if d.axis == Axis::X { "x_px" } else { "y_px" };
        if lines_a.name != expect {
            return Err(bad(format!(
                "direction along {} but the lines are {}",
                expect, lines_a.name
            )));
        }
    }
    let n = lines_a.data.len();
    let first = lines_a.data.first().copied().unwrap_or(f64::NAN);
    let consecutive = n > 0
        && first >= 0.0
        && first.fract() == 0.0
        && lines_a
            .data
            .iter()
            .enumerate()
            .all(|(k, &l)| l == first + k as f64);
    if !consecutive || pos_a.shape[1] != n {
        return Err(bad(format!(
            "{} must list consecutive whole lines and {} be frames x {n}",
            lines_a.name, pos_a.name
        )));
    }
    let rows = pos_a.shape[0];
    let frames = match find("frame") {
        Some(f) if f.data.len() == rows => f.data.clone(),
        Some(_) => return Err(bad(format!("frame must hold {rows} values"))),
        None => (0..rows).map(|i| i as f64).collect(),
    };
    let time_s = match find("time_s") {
        Some(t) if t.data.len() == rows => Some(t.data.clone()),
        Some(_) => return Err(bad(format!("time_s must hold {rows} values"))),
        None => None,
    };
    let base = match find("base_px").map(|a| a.data.as_slice()) {
        None => None,
        Some([x, y]) if x.is_finite() && y.is_finite() => Some([*x, *y]),
        Some(_) => return Err(bad("base_px must hold 2 finite values".into())),
    };
    let pixel_size_m = find("pixel_size_m").and_then(|a| a.data.first().copied());
    let start = first as usize;
    Ok(Tracked {
        lines: start..start + n,
        axis: if lines_a.name == "x_px" {
            Axis::X
        } else {
            Axis::Y
        },
        positions: pos_a.data.clone(),
        frames,
        time_s,
        base,
        direction,
        pixel_size_m,
    })
}

/// The arc-length grid (1 pixel steps, from the base to the farthest line) of `lines`.
pub fn grid_px(geometry: &Geometry, lines: std::ops::Range<usize>) -> anyhow::Result<Vec<f64>> {
    let far = lines
        .map(|l| geometry.along(l))
        .fold(f64::NEG_INFINITY, f64::max);
    if far.is_nan() || far < 1.0 {
        return Err(usage(
            "the tracked lines do not reach in front of the base in the direction of the tip",
        ));
    }
    Ok((0..=far.floor() as usize).map(|k| k as f64).collect())
}

/// Profiles (pixels across, on `grid`) of every row of `t`.
pub fn profiles_of(t: &Tracked, geometry: &Geometry, grid: &[f64]) -> Vec<Vec<f64>> {
    let n = t.lines.len();
    t.positions
        .chunks(n.max(1))
        .map(|row| {
            let mut p = Vec::new();
            arc_profile(geometry, t.lines.clone(), row, grid, &mut p);
            p
        })
        .collect()
}

/// The displacement (pixels) of each profile after the whisking correction: the sine fits of the
/// slow twin `slow` and of the free-air rows of `profiles` (time < `free_until`), then
/// U = y − c_fast − a_slow sin(ω_fast t + φ_fast) ([`WhiskingCorrection`]).
pub fn whisking_displacements(
    w: &WhiskingArgs,
    geometry: &Geometry,
    lines: std::ops::Range<usize>,
    grid: &[f64],
    times: &[f64],
    profiles: &[Vec<f64>],
) -> anyhow::Result<Vec<Vec<f64>>> {
    let (Some(path), Some(free_until)) = (&w.whisking_reference, w.free_until) else {
        return Err(usage(
            "the whisking correction needs --whisking-reference and --free-until",
        ));
    };
    let hz: Vec<f64> = w
        .whisking_hz
        .split(',')
        .map(|p| p.trim().parse::<f64>())
        .collect::<Result<_, _>>()
        .ok()
        .filter(|v: &Vec<f64>| v.len() == 2 && v.iter().all(|x| x.is_finite() && *x > 0.0))
        .ok_or_else(|| {
            usage(format!(
                "invalid --whisking-hz '{}': expected SLOW,FAST in Hz, both > 0",
                w.whisking_hz
            ))
        })?;
    let slow = read_tracked(path)?;
    if slow.lines != lines {
        return Err(usage(format!(
            "{}: the slow reference tracks lines {}..{}, not {}..{} like the recording",
            path.display(),
            slow.lines.start,
            slow.lines.end,
            lines.start,
            lines.end
        )));
    }
    let slow_t = slow.time_s.clone().ok_or_else(|| {
        usage(format!(
            "{}: the slow reference has no time_s (track it with --fps)",
            path.display()
        ))
    })?;
    let slow_p: Vec<f64> = profiles_of(&slow, geometry, grid).concat();
    let free: Vec<usize> = (0..times.len())
        .filter(|&i| times[i] < free_until)
        .collect();
    if free.len() < 4 {
        return Err(usage(format!(
            "invalid --free-until {free_until}: only {} frames before it, at least 4 needed for the sine fits",
            free.len()
        )));
    }
    let free_t: Vec<f64> = free.iter().map(|&i| times[i]).collect();
    let free_p: Vec<f64> = free
        .iter()
        .flat_map(|&i| profiles[i].iter().copied())
        .collect();
    let corr = WhiskingCorrection::new(
        ProfileSeries {
            times_s: &slow_t,
            values: &slow_p,
            positions: grid.len(),
        },
        ProfileSeries {
            times_s: &free_t,
            values: &free_p,
            positions: grid.len(),
        },
        PulsationRanges::around(hz[0], hz[1], 0.3),
    )?;
    Ok(profiles
        .iter()
        .zip(times)
        .map(|(p, &t)| {
            let mut out = Vec::new();
            corr.displacement(t, p, &mut out);
            out
        })
        .collect())
}

/// Flags of `vibrissa torque`.
#[derive(clap::Args)]
pub struct Args {
    /// Tracked profiles: the NPZ written by `vibrissa track`.
    #[arg(value_name = "PROFILES.npz")]
    profiles: PathBuf,
    /// Whisker (preset or TOML): L for s, and K = E·pi·b^4/4 unless --calibration.
    #[arg(long, value_name = "PRESET|FILE")]
    whisker: String,
    /// K of M = K·C (N·m²) from a calibration (§3.1).
    #[arg(long, value_name = "K", value_parser = crate::units::number)]
    calibration: Option<f64>,
    /// Sliding-window smoothing of U (pixels; §2.2 uses 10).
    #[arg(long, default_value_t = 10)]
    smooth: usize,
    /// Reference (unconstrained) profile: a frame FRAME, or the mean of frames A..B (frame numbers
    /// of the file). Default: its first frame. Not used with the whisking correction.
    #[arg(long, value_name = "FRAME|A..B")]
    reference: Option<String>,
    /// Pixel size (m, or 60um). Default: the file's pixel_size_m.
    #[arg(long, value_parser = crate::units::length)]
    pixel_size: Option<f64>,
    /// Base X,Y (pixels). Default: the file's base_px.
    #[arg(long, value_name = "X,Y")]
    base: Option<String>,
    /// Direction toward the tip (+x, -x, +y, -y). Default: the file's direction.
    #[arg(long, allow_hyphen_values = true)]
    direction: Option<String>,
    /// Frame rate (Hz) when the file has no time_s.
    #[arg(long, value_parser = crate::units::frequency)]
    fps: Option<f64>,
    #[command(flatten)]
    whisking: WhiskingArgs,
    /// Output table (.csv, .npy or .npz): time_s (or frame), curvature_per_m, torque_Nm.
    #[arg(long)]
    out: PathBuf,
    /// Plot M(t) to FILE and C(t) to FILE-curvature (PNG or SVG by extension).
    #[arg(long, value_name = "FILE")]
    plot: Option<PathBuf>,
    /// Print a JSON summary.
    #[arg(long)]
    json: bool,
}

/// Rows of `frames` whose frame number lies in the reference `text` (FRAME or A..B, B excluded).
fn reference_rows(text: &str, frames: &[f64]) -> anyhow::Result<Vec<usize>> {
    let bad = || {
        usage(format!(
            "invalid --reference '{text}': FRAME or A..B with frames of the file ({}..{})",
            frames.first().copied().unwrap_or(0.0),
            frames.last().map_or(0.0, |f| f + 1.0)
        ))
    };
    let (a, b) = match text.split_once("..") {
        Some((a, b)) => (
            a.trim().parse::<f64>().map_err(|_| bad())?,
            b.trim().parse::<f64>().map_err(|_| bad())?,
        ),
        None => {
            let a = text.trim().parse::<f64>().map_err(|_| bad())?;
            (a, a + 1.0)
        }
    };
    let rows: Vec<usize> = (0..frames.len())
        .filter(|&i| frames[i] >= a && frames[i] < b)
        .collect();
    if rows.is_empty() {
        return Err(bad());
    }
    Ok(rows)
}

fn numbers2(flag: &str, text: &str) -> anyhow::Result<[f64; 2]> {
    let v: Vec<f64> = text
        .split(',')
        .map(|p| p.trim().parse::<f64>())
        .collect::<Result<_, _>>()
        .map_err(|_| usage(format!("invalid --{flag} '{text}': expected X,Y")))?;
    match v.as_slice() {
        [x, y] if x.is_finite() && y.is_finite() => Ok([*x, *y]),
        _ => Err(usage(format!("invalid --{flag} '{text}': expected X,Y"))),
    }
}

pub fn run(a: &Args) -> anyhow::Result<()> {
    let t = read_tracked(&a.profiles)?;
    if t.rows() == 0 {
        return Err(usage(format!("{}: no frames", a.profiles.display())));
    }
    let whisker = WhiskerArgs {
        whisker: a.whisker.clone(),
        tip: None,
        zeta: None,
    }
    .load()?;
    let base = match &a.base {
        Some(b) => numbers2("base", b)?,
        None => t.base.ok_or_else(|| {
            usage("the file records no base_px (an older `vibrissa track`): give --base X,Y")
        })?,
    };
    let direction = match &a.direction {
        Some(d) => Direction::parse(d)?,
        None => t.direction.ok_or_else(|| {
            usage("the file records no direction: give --direction (+x, -x, +y or -y)")
        })?,
    };
    if t.axis != direction.axis {
        return Err(usage(format!(
            "invalid --direction {}: the file tracked a whisker along the other image axis",
            a.direction.as_deref().unwrap_or("")
        )));
    }
    let pixel = a
        .pixel_size
        .or(t.pixel_size_m)
        .ok_or_else(|| usage("give --pixel-size (the file records none)"))?;
    let model = CurvatureModel::new(&whisker, pixel, a.smooth, a.calibration)?;
    let geometry = Geometry {
        base_x: base[0],
        base_y: base[1],
        direction,
    };
    let grid = grid_px(&geometry, t.lines.clone())?;
    let profiles = profiles_of(&t, &geometry, &grid);
    let times: Option<Vec<f64>> = match (&t.time_s, a.fps) {
        (Some(ts), _) => Some(ts.clone()),
        (None, Some(f)) if f.is_finite() && f > 0.0 => {
            Some(t.frames.iter().map(|&i| i / f).collect())
        }
        (None, Some(f)) => return Err(usage(format!("invalid --fps {f}: must be > 0 Hz"))),
        (None, None) => None,
    };
    let whisking = a.whisking.whisking_reference.is_some();
    let (reference, displacements) = if whisking {
        if a.reference.is_some() {
            return Err(usage(
                "--reference is not used with the whisking correction (the sine fits are the reference)",
            ));
        }
        let ts = times
            .as_ref()
            .ok_or_else(|| usage("the whisking correction needs times: give --fps"))?;
        let d = whisking_displacements(
            &a.whisking,
            &geometry,
            t.lines.clone(),
            &grid,
            ts,
            &profiles,
        )?;
        (vec![0.0; grid.len()], d)
    } else {
        let rows = match &a.reference {
            Some(r) => reference_rows(r, &t.frames)?,
            None => vec![0],
        };
        let r = mean_profile(rows.iter().map(|&i| profiles[i].as_slice()));
        (r, profiles)
    };
    let (mut curvature, mut torque) = (Vec::new(), Vec::new());
    for p in &displacements {
        let bc = model.analyse(&grid, &reference, p);
        curvature.push(bc.curvature_per_m);
        torque.push(bc.torque_nm);
    }
    let (x_name, x) = match &times {
        Some(ts) => ("time_s", ts.clone()),
        None => ("frame", t.frames.clone()),
    };
    let table = Table::new()
        .with(x_name, x.clone())
        .with("curvature_per_m", curvature.clone())
        .with("torque_Nm", torque.clone());
    write_table(&a.out, &table)?;
    if let Some(path) = &a.plot {
        let label = if times.is_some() { "time (s)" } else { "frame" };
        let pm = LinePlot::new("Base torque M = K C", label, "M (N m)").with(Series::line(
            "M",
            x.clone(),
            torque.clone(),
        ));
        save_line_plot(path, &pm)?;
        let stem = path.file_stem().unwrap_or_default().to_string_lossy();
        let name = match path.extension() {
            Some(e) => format!("{stem}-curvature.{}", e.to_string_lossy()),
            None => format!("{stem}-curvature"),
        };
        let pc = LinePlot::new("Base curvature", label, "C (1/m)").with(Series::line(
            "C",
            x,
            curvature.clone(),
        ));
        save_line_plot(&path.with_file_name(name), &pc)?;
    }
    let max_abs = curvature
        .iter()
        .filter(|c| c.is_finite())
        .fold(f64::NAN, |m: f64, c| m.max(c.abs()));
    let fitted = curvature.iter().filter(|c| c.is_finite()).count();
    let v = json!({
        "out": a.out.display().to_string(),
        "frames": t.rows(),
        "fitted_frames": fitted,
        "pixel_size_m": num(pixel),
        "stiffness_Nm2": num(model.stiffness_nm2),
        "whisking_correction": whisking,
        "max_abs_curvature_per_m": num(max_abs),
        "max_abs_torque_Nm": num(max_abs * model.stiffness_nm2.abs()),
    });
    let text = format!(
        "{} frames ({fitted} fitted), K = {:.4e} N m^2, max |C| = {max_abs:.4e} 1/m -> {}\n",
        t.rows(),
        model.stiffness_nm2,
        a.out.display()
    );
    emit(a.json, &v, &text)
}
