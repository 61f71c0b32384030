//! `vibrissa render`: a synthetic high-speed recording of a deflected whisker (§2.1.2, §2.2), from
//! profiles U(s, t) in an NPZ file (the simulator's snapshots), from the modal shock response
//! (Eq. 6–7) or from the quasi-static push of Table 2, written as MRAW + CIH/CIHX, multi-page TIFF,
//! StreamPix `.seq` or lossless FFV1 (`.avi`, `.mkv`, `.mov`), to test `vibrissa track` end to end.

use crate::cli_error::usage;
use crate::output::{emit, num};
use crate::whisker_arg::WhiskerArgs;
use serde_json::json;
use std::path::{Path, PathBuf};
use vibrissa::Whisker;
use vibrissa::render::{
    Camera, FrameProfiles, Layout, Motion, Renderer, Timing, Truth, default_levels,
    fixed_experiment,
};
use vibrissa::track::{Direction, Frame, Polarity};
use vibrissa_io::video::{VideoMetadata, write};
use vibrissa_io::{Table, write_table};

/// Bright whisker on dark, or dark on bright.
#[derive(clap::ValueEnum, Clone, Copy, Debug)]
pub enum PolarityArg {
    /// Bright whisker (85 % of full scale) on a dark background (5 %), as in the paper.
    Bright,
    /// Dark whisker (10 %) on a bright background (80 %), as in back-lit videos.
    Dark,
}

impl From<PolarityArg> for Polarity {
    fn from(p: PolarityArg) -> Self {
        match p {
            PolarityArg::Bright => Polarity::Bright,
            PolarityArg::Dark => Polarity::Dark,
        }
    }
}

/// Flags of `vibrissa render`.
#[derive(clap::Args)]
pub struct Args {
    /// A preset (`artificial`, `rat-c1`) or a TOML file with b, alpha, E, rho [, zeta, tip_radius | length | s_tip].
    /// Needed for --profiles, --shock and --quasi-static.
    #[arg(long, value_name = "PRESET|FILE")]
    whisker: Option<String>,
    /// Override the tip truncation s_tip in [0, 1).
    #[arg(long, value_name = "S", value_parser = crate::units::number)]
    tip: Option<f64>,
    /// Override the damping ratio zeta in [0, 1).
    #[arg(long, value_name = "ZETA", value_parser = crate::units::number)]
    zeta: Option<f64>,
    /// Draw a whisker pad from a scene file instead (TOML: frame size, frames, gradient,
    /// vignette, face and [[whisker]] tables; see docs/video.md); the camera, noise and polarity
    /// come from the flags. The true centre lines go to --truth (default NAME-truth.npz beside --out).
    #[arg(long, value_name = "SCENE.toml", conflicts_with_all = ["profiles", "shock", "quasi_static"])]
    pad: Option<PathBuf>,
    /// FrameProfiles to draw: an NPZ with time_s (T), s (N, 1 at the base) and U_m (T x N, m).
    #[arg(long, value_name = "FILE.npz", conflicts_with = "shock")]
    profiles: Option<PathBuf>,
    /// Draw the fixed-whisker shock response (Eq. 6-7) at --contact and --velocity instead.
    #[arg(long, requires_all = ["contact", "velocity"])]
    shock: bool,
    /// Draw the quasi-static fixed-whisker push U = V t Phi(s) of Table 2 (no dynamics) at
    /// --contact and --velocity instead (same timing flags as --shock).
    #[arg(long, requires_all = ["contact", "velocity"], conflicts_with_all = ["shock", "profiles"])]
    quasi_static: bool,
    /// --shock, --quasi-static: contact coordinate epsilon in (s_tip, 1).
    #[arg(long, value_parser = crate::units::number)]
    contact: Option<f64>,
    /// --shock, --quasi-static: object velocity V (m/s; `68.9cm/s`).
    #[arg(long, value_parser = crate::units::velocity)]
    velocity: Option<f64>,
    /// --shock: number of clamped-pinned modes.
    #[arg(long, default_value_t = 40)]
    modes: usize,
    /// --shock, --quasi-static: duration recorded after the shock (s; `4ms`).
    #[arg(long, default_value = "4ms", value_parser = crate::units::time)]
    duration: f64,
    /// --shock, --quasi-static: frames recorded before the contact (the straight reference).
    #[arg(long, default_value_t = 5)]
    before: usize,
    /// --shock, --quasi-static: where the contact falls between two frames, as a fraction of a frame in [0, 1).
    #[arg(long, default_value_t = 0.0, value_parser = crate::units::number)]
    offset: f64,
    /// Frame rate (Hz; `25kHz`). Default: 25 kHz for --shock, 1/spacing of time_s for --profiles.
    #[arg(long, value_parser = crate::units::frequency)]
    fps: Option<f64>,
    /// Size of a pixel in the object plane (m; `60um`).
    #[arg(long, default_value = "60um", value_parser = crate::units::length)]
    pixel_size: f64,
    /// Frame size WxH (pixels). Default: the whisker's extent plus a 10-pixel margin.
    #[arg(long, value_name = "WxH")]
    size: Option<String>,
    /// Whisker base in the image, X,Y (pixels). Default: 10 pixels in from the frame's edge.
    #[arg(long, value_name = "X,Y", requires = "size")]
    base: Option<String>,
    /// Direction from the base toward the tip: +x, -x, +y or -y.
    #[arg(long, default_value = "+x", allow_hyphen_values = true)]
    direction: String,
    /// Standard deviation of the Gaussian optical blur (pixels).
    #[arg(long, default_value_t = 1.0, value_parser = crate::units::number)]
    blur: f64,
    /// Bits per sample: 8, 12 or 16 (12-bit in MRAW and FFV1 only).
    #[arg(long, default_value_t = 8)]
    bit_depth: u32,
    /// Bright whisker on dark (the paper) or dark on bright.
    #[arg(long, value_enum, default_value = "bright")]
    polarity: PolarityArg,
    /// Background level as a fraction of full scale (overrides the polarity's default).
    #[arg(long, value_parser = crate::units::number)]
    background_level: Option<f64>,
    /// Whisker level as a fraction of full scale (overrides the polarity's default).
    #[arg(long, value_parser = crate::units::number)]
    whisker_level: Option<f64>,
    /// Photo-electrons at full scale for the Poisson shot noise (0: none).
    #[arg(long, default_value_t = 10_000.0, value_parser = crate::units::number)]
    full_well: f64,
    /// Gaussian read noise (standard deviation in stored units; 0: none).
    #[arg(long, default_value_t = 1.0, value_parser = crate::units::number)]
    read_noise: f64,
    /// Seed of the noise (the same seed gives the same bytes).
    #[arg(long, default_value_t = 0)]
    seed: u64,
    /// Sub-lines per pixel along the whisker (area sampling).
    #[arg(long, default_value_t = 4)]
    oversample: usize,
    /// Output: NAME.mraw or NAME.cih (MRAW + text header), NAME.cihx (MRAW + XML header), NAME.tif,
    /// NAME.seq (Norpix StreamPix), or lossless FFV1 in NAME.avi, NAME.mkv (at most 1000 fps) or
    /// NAME.mov (any rate) through FFmpeg.
    #[arg(long)]
    out: PathBuf,
    /// --shock or --quasi-static: also write the truth (time_s, curvature_per_m, torque_Nm) per
    /// frame (.csv, .npy, .npz); --pad: the true centre lines (.npz, the keys of `vibrissa trace`).
    #[arg(long, value_name = "FILE")]
    truth: Option<PathBuf>,
    /// Print a JSON summary.
    #[arg(long)]
    json: bool,
}

/// The profiles of an NPZ file (`time_s`, `s`, `U_m`; the simulator's `--profiles` output).
fn from_npz(path: &Path, fps: Option<f64>) -> anyhow::Result<FrameProfiles> {
    let f = vibrissa_io::profiles::read_profiles(path).map_err(|e| match e {
        vibrissa_io::IoError::Format { .. } => usage(e.to_string()),
        other => other.into(),
    })?;
    FrameProfiles::new(f.s, f.time_s, &f.u_m, fps).map_err(|e| {
        // The frame rate is the one thing a flag can supply.
        let hint = match &e {
            vibrissa::Error::InvalidParameter { name, .. } if name == "fps" => " (give --fps)",
            _ => "",
        };
        usage(format!("{}: {e}{hint}", path.display()))
    })
}

/// FrameProfiles of the fixed-whisker experiment at --contact and --velocity: the modal shock response or
/// the quasi-static push, sampled at the camera rate from --before frames before the contact.
fn from_experiment(a: &Args, w: &Whisker) -> anyhow::Result<(FrameProfiles, Truth)> {
    let (Some(eps), Some(v)) = (a.contact, a.velocity) else {
        return Err(usage(
            "--shock and --quasi-static need --contact and --velocity",
        ));
    };
    let motion = if a.shock {
        Motion::Shock { modes: a.modes }
    } else {
        Motion::QuasiStatic
    };
    let timing = Timing {
        fps: a.fps.unwrap_or(Timing::default_shock().fps),
        before: a.before,
        duration_s: a.duration,
        offset: a.offset,
    };
    Ok(fixed_experiment(w, eps, v, motion, timing, a.pixel_size)?)
}

pub fn run(a: &Args) -> anyhow::Result<()> {
    crate::args::check_outputs(&[Some(a.out.as_path()), a.truth.as_deref()])?;
    // The output format, from the extension, before any work.
    if !write::is_video_output(&a.out) {
        return Err(usage(format!(
            "invalid --out '{}': expected {}",
            a.out.display(),
            write::OUTPUT_EXTENSIONS
        )));
    }
    if let Some(format) = write::output_format(&a.out)
        && let Err(e) = format.check_bit_depth(a.bit_depth)
    {
        return Err(usage(format!("--bit-depth: {e}")));
    }
    let px = a.pixel_size;
    if !(px.is_finite() && px > 0.0) {
        return Err(usage(format!("invalid --pixel-size {px}: must be > 0 m")));
    }
    if let Some(scene) = &a.pad {
        return run_pad(a, scene);
    }
    let Some(name) = &a.whisker else {
        return Err(usage(
            "give --whisker PRESET|FILE (for --profiles, --shock or --quasi-static), or --pad SCENE.toml",
        ));
    };
    let w = WhiskerArgs {
        whisker: name.clone(),
        tip: a.tip,
        zeta: a.zeta,
    }
    .load()?;
    let (profiles, truth) = match (&a.profiles, a.shock || a.quasi_static) {
        (Some(p), _) => (from_npz(p, a.fps)?, None),
        (None, true) => {
            let (p, t) = from_experiment(a, &w)?;
            (p, Some(t))
        }
        (None, false) => {
            return Err(usage("give --profiles FILE.npz, --shock or --quasi-static"));
        }
    };
    if a.truth.is_some() && truth.is_none() {
        return Err(usage("--truth needs --shock or --quasi-static"));
    }
    let direction = Direction::parse(&a.direction)?;
    let (bg_default, wh_default) = default_levels(a.polarity.into());
    let px = a.pixel_size;
    let layout = match (&a.size, &a.base) {
        (Some(t), b) => {
            let [sw, sh] = crate::args::numbers_sep::<2>("size", &t.to_ascii_lowercase(), 'x')?;
            if sw < 1.0 || sh < 1.0 || sw.fract() != 0.0 || sh.fract() != 0.0 {
                return Err(usage(format!(
                    "invalid --size '{t}': expected WxH with whole W, H >= 1"
                )));
            }
            let base = match b {
                Some(b) => Some(crate::args::numbers_sep::<2>("base", b, ',')?),
                None => None,
            };
            Layout::sized(sw as usize, sh as usize, base, direction)
        }
        (None, _) => Layout::fit(&w, &profiles, px, a.blur, direction)?,
    };
    let (width, height) = (layout.width, layout.height);
    let base = [layout.placement.base_x, layout.placement.base_y];
    let camera = layout.camera(Camera {
        pixel_size_m: px,
        bit_depth: a.bit_depth,
        blur_px: a.blur,
        background: a.background_level.unwrap_or(bg_default),
        whisker: a.whisker_level.unwrap_or(wh_default),
        full_well_electrons: a.full_well,
        read_noise_dn: a.read_noise,
        seed: a.seed,
        oversample: a.oversample,
        ..Camera::paper(1, 1)
    });
    let renderer = Renderer::new(&w, camera, layout.placement, &profiles.s)?;
    profiles
        .check(&renderer)
        .map_err(|e| usage(e.to_string()))?;

    let frames = (0..profiles.u_m.len()).map(|k| {
        let mut f = Frame::default();
        // Checked above: rendering a checked profile cannot fail.
        renderer
            .render(&profiles.u_m[k], k as u64, &mut f)
            .map(|()| f)
            .unwrap_or_default()
    });
    let meta = VideoMetadata::synthetic(
        &camera,
        profiles.fps,
        "vibrissa render (synthetic)",
        format!(
            "whisker base at {},{} direction {}",
            base[0], base[1], a.direction
        ),
    );
    let (written, header) = write_frames(&a.out, &meta, frames)?;
    if let (Some(path), Some(sh)) = (&a.truth, &truth) {
        let t = profiles.time_s.clone();
        let table = Table::new()
            .with("time_s", t.clone())
            .with(
                "curvature_per_m",
                t.iter().map(|&x| sh.curvature(x)).collect(),
            )
            .with("torque_Nm", t.iter().map(|&x| sh.torque(x)).collect());
        write_table(path, &table)?;
    }
    let v = json!({
        "out": a.out.display().to_string(),
        "header": header.display().to_string(),
        "frames": written,
        "width": width,
        "height": height,
        "bit_depth": a.bit_depth,
        "fps": num(profiles.fps),
        "pixel_size_m": num(px),
        "base": [num(base[0]), num(base[1])],
        "direction": a.direction,
    });
    let text = format!(
        "rendered {written} frames of {width}x{height} ({}-bit, {} fps, {:.1} um/px) -> {}\n\
         whisker base at {},{} toward {}\n",
        a.bit_depth,
        profiles.fps,
        px * 1e6,
        a.out.display(),
        base[0],
        base[1],
        a.direction
    );
    emit(a.json, &v, &text)
}

/// Writes `frames` to `out` in the format of its extension ([`write::write_video`]). Returns the
/// frames written and the file to open (the header of an MRAW pair).
fn write_frames(
    out: &Path,
    meta: &VideoMetadata,
    frames: impl Iterator<Item = Frame>,
) -> anyhow::Result<(usize, PathBuf)> {
    let w = write::write_video(out, meta, frames.map(Ok))?;
    Ok((w.frames, w.files[0].clone()))
}

/// `vibrissa render --pad SCENE.toml`: the pad's frames and, beside them, the true centre lines.
fn run_pad(a: &Args, scene_path: &Path) -> anyhow::Result<()> {
    use vibrissa::render::PadRenderer;
    use vibrissa_io::pad_scene::{pad_truth, read_pad_scene};
    let file = read_pad_scene(scene_path).map_err(|e| match e {
        vibrissa_io::IoError::Format { .. } => usage(e.to_string()),
        other => other.into(),
    })?;
    let (bg_default, wh_default) = default_levels(a.polarity.into());
    let camera = Camera {
        width: file.width,
        height: file.height,
        pixel_size_m: a.pixel_size,
        bit_depth: a.bit_depth,
        blur_px: a.blur,
        background: a.background_level.unwrap_or(bg_default),
        whisker: a.whisker_level.unwrap_or(wh_default),
        full_well_electrons: a.full_well,
        read_noise_dn: a.read_noise,
        seed: a.seed,
        oversample: a.oversample,
    };
    let fps = a.fps.unwrap_or(500.0);
    let scene = file.scene(camera, fps);
    let renderer = PadRenderer::new(scene)?;
    let truth_path = match &a.truth {
        Some(p) => p.clone(),
        None => {
            let stem = a.out.file_stem().unwrap_or_default().to_string_lossy();
            a.out.with_file_name(format!("{stem}-truth.npz"))
        }
    };
    if vibrissa_io::table::extension(&truth_path).as_deref() != Some("npz") {
        return Err(usage(format!(
            "invalid --truth '{}': a pad's truth is an .npz file",
            truth_path.display()
        )));
    }
    // The truth first (cheap, and it checks every frame's shapes).
    let (nw, nf) = (file.whiskers.len(), file.frames);
    let truth = pad_truth(&renderer, nf, fps, a.pixel_size)?;

    let frames = (0..nf).map(|k| {
        let mut f = Frame::default();
        // The scene was checked by PadRenderer::new and every frame's truth above.
        renderer
            .render(k as u64, &mut f)
            .map(|()| f)
            .unwrap_or_default()
    });
    let meta = VideoMetadata::synthetic(
        &renderer.scene().camera,
        fps,
        "vibrissa render --pad (synthetic)",
        format!("whisker pad of {nw} whiskers"),
    );
    let (written, header) = write_frames(&a.out, &meta, frames)?;
    vibrissa_io::write_npz(&truth_path, &vibrissa_io::traced::traced_arrays(&truth))?;
    let v = json!({
        "out": a.out.display().to_string(),
        "header": header.display().to_string(),
        "truth": truth_path.display().to_string(),
        "frames": written,
        "whiskers": nw,
        "width": file.width,
        "height": file.height,
        "bit_depth": a.bit_depth,
        "fps": num(fps),
    });
    let text = format!(
        "rendered {written} frames of {}x{} ({}-bit, {fps} fps), {nw} whiskers -> {}\n\
         true centre lines -> {}\n",
        file.width,
        file.height,
        a.bit_depth,
        a.out.display(),
        truth_path.display()
    );
    emit(a.json, &v, &text)
}
