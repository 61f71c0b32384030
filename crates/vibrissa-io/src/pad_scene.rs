//! Pad scene files of `vibrissa render --pad` (docs/video.md): the frame size and count, the
//! illumination, an optional face and the whiskers (base, angle, length, curvature law, widths,
//! whisking), in TOML; and the true centre lines of a rendered pad in the trace schema
//! ([`crate::traced`]), so that a trace can be compared with them key for key.
//!
//! ```toml
//! width = 220
//! height = 170
//! frames = 4            # default 1
//! gradient = [0.1, -0.05]
//! vignette = 0.15
//! [face]                # optional: an ellipse the whiskers grow from
//! center = [-20.0, 85.0]
//! radius = [32.0, 60.0]
//! [[whisker]]
//! base = [14.0, 50.0]
//! angle_deg = -12.0
//! length_px = 170.0
//! curvature_per_px = 0.002          # optional: κ at the base, and its slope along the arc
//! curvature_slope_per_px2 = 0.0
//! half_width_px = [1.5, 0.8]        # at the base and at the tip (default [1.5, 0.75])
//! amplitude_deg = 4.0               # optional whisking: amplitude, frequency, phase, κ swing
//! frequency_hz = 25.0
//! ```

use crate::error::IoError;
use crate::traced::TracedCurves;
use serde::Deserialize;
use std::path::Path;
use vibrissa::render::{
    Camera, CurvatureLaw, Face, PadRenderer, PadScene, PadWhisker, WhiskerShape,
};

/// Arc spacing of the true centre lines (pixels), the default of `vibrissa trace`.
pub const TRUTH_SPACING_PX: f64 = 1.0;

/// Largest frame count of a scene.
pub const MAX_FRAMES: usize = 1_000_000;

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct SceneFile {
    width: usize,
    height: usize,
    #[serde(default = "one")]
    frames: usize,
    #[serde(default)]
    gradient: [f64; 2],
    #[serde(default)]
    vignette: f64,
    face: Option<FaceFile>,
    whisker: Vec<WhiskerFile>,
}

fn one() -> usize {
    1
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct FaceFile {
    center: [f64; 2],
    radius: [f64; 2],
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct WhiskerFile {
    base: [f64; 2],
    angle_deg: f64,
    length_px: f64,
    #[serde(default)]
    curvature_per_px: f64,
    #[serde(default)]
    curvature_slope_per_px2: f64,
    /// Half-widths at the base and at the tip (pixels).
    #[serde(default = "half_widths")]
    half_width_px: [f64; 2],
    #[serde(default)]
    amplitude_deg: f64,
    #[serde(default)]
    frequency_hz: f64,
    #[serde(default)]
    phase_deg: f64,
    #[serde(default)]
    curvature_amplitude_per_px: f64,
}

fn half_widths() -> [f64; 2] {
    [1.5, 0.75]
}

/// A parsed scene: everything but the camera and the rate, which the caller chooses.
#[derive(Debug, Clone, PartialEq)]
pub struct PadSceneFile {
    /// Frame size (pixels).
    pub width: usize,
    /// Frame size (pixels).
    pub height: usize,
    /// Frames to render.
    pub frames: usize,
    /// Illumination gradient across the frame (fractions of the level per frame width, height).
    pub gradient: [f64; 2],
    /// Darkening toward the corners (fraction).
    pub vignette: f64,
    /// The face, if any.
    pub face: Option<Face>,
    /// The whiskers.
    pub whiskers: Vec<PadWhisker>,
}

impl PadSceneFile {
    /// The scene seen by `camera` (its size replaced by the scene's) at `fps`.
    pub fn scene(&self, mut camera: Camera, fps: f64) -> PadScene {
        camera.width = self.width;
        camera.height = self.height;
        PadScene {
            camera,
            fps,
            gradient: self.gradient,
            vignette: self.vignette,
            whiskers: self.whiskers.clone(),
            face: self.face,
        }
    }
}

/// Parses a scene from TOML text; `origin` names it in messages.
///
/// # Errors
/// [`IoError::Format`] for a key that is unknown, missing or of the wrong type, and a frame count
/// outside 1..=[`MAX_FRAMES`] (the renderer checks the values when it is built).
pub fn parse_pad_scene(text: &str, origin: &Path) -> Result<PadSceneFile, IoError> {
    let file: SceneFile = toml::from_str(text).map_err(|e| IoError::Format {
        path: origin.to_path_buf(),
        detail: format!("not a pad scene: {}", e.message()),
    })?;
    if file.frames == 0 || file.frames > MAX_FRAMES {
        return Err(IoError::Format {
            path: origin.to_path_buf(),
            detail: format!(
                "invalid frames {}: must be in 1..={MAX_FRAMES}",
                file.frames
            ),
        });
    }
    Ok(PadSceneFile {
        width: file.width,
        height: file.height,
        frames: file.frames,
        gradient: file.gradient,
        vignette: file.vignette,
        face: file.face.map(|f| Face {
            center_x: f.center[0],
            center_y: f.center[1],
            radius_x: f.radius[0],
            radius_y: f.radius[1],
        }),
        whiskers: file
            .whisker
            .iter()
            .map(|w| PadWhisker {
                shape: WhiskerShape {
                    base_x: w.base[0],
                    base_y: w.base[1],
                    angle_deg: w.angle_deg,
                    length_px: w.length_px,
                    curvature: CurvatureLaw {
                        base_per_px: w.curvature_per_px,
                        slope_per_px2: w.curvature_slope_per_px2,
                    },
                    base_half_width_px: w.half_width_px[0],
                    tip_half_width_px: w.half_width_px[1],
                },
                amplitude_deg: w.amplitude_deg,
                frequency_hz: w.frequency_hz,
                phase_deg: w.phase_deg,
                curvature_amplitude_per_px: w.curvature_amplitude_per_px,
            })
            .collect(),
    })
}

/// Reads a scene file.
///
/// # Errors
/// As [`parse_pad_scene`], and the file's [`IoError::Os`].
pub fn read_pad_scene(path: &Path) -> Result<PadSceneFile, IoError> {
    let text = std::fs::read_to_string(path).map_err(|e| IoError::os(path, e))?;
    parse_pad_scene(&text, path)
}

/// The true centre lines of frames 0..`frames` of `renderer` in the trace schema: points every
/// [`TRUTH_SPACING_PX`], the true length and base angle, and the mean curvature over 5..55 px (the
/// default interval of `vibrissa trace --at`), in 1/m with `pixel_size_m`; times from `fps`.
///
/// # Errors
/// The renderer's, for a frame whose shapes are invalid.
pub fn pad_truth(
    renderer: &PadRenderer,
    frames: usize,
    fps: f64,
    pixel_size_m: f64,
) -> vibrissa::Result<TracedCurves> {
    let (from, to) = (5.0, 55.0);
    let mut lines = Vec::with_capacity(frames);
    for j in 0..frames {
        lines.push(renderer.truth(j as u64)?);
    }
    let nw = lines.first().map_or(0, |t| t.centerlines.len());
    let nf = frames;
    let points = lines
        .iter()
        .flat_map(|t| t.centerlines.iter())
        .map(|c| c.resample(TRUTH_SPACING_PX).len())
        .max()
        .unwrap_or(0);
    let mut x_px = vec![f64::NAN; nw * nf * points];
    let mut y_px = vec![f64::NAN; nw * nf * points];
    let (mut length, mut angle, mut curv) =
        (vec![0.0; nw * nf], vec![0.0; nw * nf], vec![0.0; nw * nf]);
    let mut base_px = vec![[f64::NAN; 2]; nw];
    for (j, t) in lines.iter().enumerate() {
        let shapes = renderer.shapes(j as u64);
        for (k, c) in t.centerlines.iter().enumerate() {
            let o = (k * nf + j) * points;
            for (i, (x, y)) in c.resample(TRUTH_SPACING_PX).into_iter().enumerate() {
                x_px[o + i] = x;
                y_px[o + i] = y;
            }
            length[k * nf + j] = c.length_px();
            angle[k * nf + j] = shapes[k].angle_deg;
            curv[k * nf + j] = c.mean_curvature(from, to);
            base_px[k] = [shapes[k].base_x, shapes[k].base_y];
        }
    }
    let frame: Vec<f64> = (0..nf).map(|j| j as f64).collect();
    Ok(TracedCurves {
        whiskers: nw,
        time_s: frame.iter().map(|j| j / fps).collect(),
        frame,
        points,
        arc_px: (0..points).map(|i| i as f64 * TRUTH_SPACING_PX).collect(),
        x_px,
        y_px,
        base_px,
        length_px: length,
        angle_deg: angle,
        curvature_per_m: Some(curv.iter().map(|c| c / pixel_size_m).collect()),
        curvature_per_px: curv,
        lost: vec![0.0; nw * nf],
        bridged_px: vec![0.0; nw * nf],
        torque_nm: None,
        pixel_size_m: Some(pixel_size_m),
        curvature_arc_px: Some(0.5 * (from + to)),
    })
}
