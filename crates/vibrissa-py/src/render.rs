//! Synthetic recordings as the paper's camera records them (§2.1.2): one whisker drawn from
//! profiles or from the fixed-whisker experiment, with its true base curvature and torque
//! (`vibrissa render`), and whisker pads with their true centre lines (`vibrissa render --pad`).

use crate::convert::{arr, invalid, io_err, lib_err, samples};
use crate::whisker::PyWhisker;
use numpy::{PyReadonlyArray1, PyReadonlyArray2};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use std::path::PathBuf;
use vibrissa::render::{
    Camera, FrameProfiles, Layout, Motion, PadRenderer, Renderer, Timing, default_levels,
    fixed_experiment,
};
use vibrissa::track::{Direction, Frame, Polarity};
use vibrissa_io::pad_scene::{pad_truth, parse_pad_scene, read_pad_scene};
use vibrissa_io::video::VideoMetadata;
use vibrissa_io::video::write::write_video;

/// The polarity named `name`.
fn polarity(name: &str) -> PyResult<Polarity> {
    match name {
        "bright" => Ok(Polarity::Bright),
        "dark" => Ok(Polarity::Dark),
        other => Err(invalid(
            "polarity",
            format!("'{other}'"),
            "'bright' or 'dark'",
        )),
    }
}

/// The paper's camera with the given optics, depth and noise (full well, read noise, seed); the
/// frame size and levels are the caller's.
fn camera_of(
    pixel_size: f64,
    bit_depth: u32,
    blur: f64,
    (full_well, read_noise, seed): (f64, f64, u64),
    oversample: usize,
) -> Camera {
    Camera {
        pixel_size_m: pixel_size,
        bit_depth,
        blur_px: blur,
        full_well_electrons: full_well,
        read_noise_dn: read_noise,
        seed,
        oversample,
        ..Camera::paper(1, 1)
    }
}

/// Renders one whisker into the video file `out`: the profiles `(s, time_s, U_m)` when given, else
/// the fixed-whisker experiment at `contact` and `velocity` (`motion` "shock" or "quasi-static").
/// Returns the frame's size and base, the file to open (`header`) and, for an experiment, the
/// truth per frame (`time_s`, `curvature_per_m`, `torque_Nm`).
#[pyfunction]
#[pyo3(signature = (whisker, out, s, time_s, u_m, contact, velocity, motion, modes, duration, before, offset, fps, pixel_size, size, base, direction_name, blur, bit_depth, polarity_name, background_level, whisker_level, full_well, read_noise, seed, oversample))]
#[allow(clippy::too_many_arguments)]
fn render<'py>(
    py: Python<'py>,
    whisker: &PyWhisker,
    out: PathBuf,
    s: Option<PyReadonlyArray1<'py, f64>>,
    time_s: Option<PyReadonlyArray1<'py, f64>>,
    u_m: Option<PyReadonlyArray2<'py, f64>>,
    contact: Option<f64>,
    velocity: Option<f64>,
    motion: &str,
    modes: usize,
    duration: f64,
    before: usize,
    offset: f64,
    fps: Option<f64>,
    pixel_size: f64,
    size: Option<(usize, usize)>,
    base: Option<(f64, f64)>,
    direction_name: &str,
    blur: f64,
    bit_depth: u32,
    polarity_name: &str,
    background_level: Option<f64>,
    whisker_level: Option<f64>,
    full_well: f64,
    read_noise: f64,
    seed: u64,
    oversample: usize,
) -> PyResult<Bound<'py, PyDict>> {
    let w = whisker.0;
    let (bg, wh) = default_levels(polarity(polarity_name)?);
    let direction = Direction::parse(direction_name).map_err(lib_err)?;
    let (profiles, truth) = match (s, time_s, u_m) {
        (Some(s), Some(t), Some(u)) => {
            let u = u.as_array();
            let flat: Vec<f64> = u.iter().copied().collect();
            let p = FrameProfiles::new(
                samples(&s).into_owned(),
                samples(&t).into_owned(),
                &flat,
                fps,
            )
            .map_err(lib_err)?;
            (p, None)
        }
        (None, None, None) => {
            let (Some(eps), Some(v)) = (contact, velocity) else {
                return Err(invalid(
                    "contact, velocity",
                    "None",
                    "both given for an experiment (or profiles given)",
                ));
            };
            let motion = match motion {
                "shock" => Motion::Shock { modes },
                "quasi-static" => Motion::QuasiStatic,
                other => {
                    return Err(invalid(
                        "motion",
                        format!("'{other}'"),
                        "'shock' or 'quasi-static'",
                    ));
                }
            };
            let timing = Timing {
                fps: fps.unwrap_or(Timing::default_shock().fps),
                before,
                duration_s: duration,
                offset,
            };
            let (p, t) = py
                .detach(|| fixed_experiment(&w, eps, v, motion, timing, pixel_size))
                .map_err(lib_err)?;
            (p, Some(t))
        }
        _ => {
            return Err(invalid(
                "profiles",
                "incomplete",
                "s, time_s and U_m together",
            ));
        }
    };
    let layout = match size {
        Some((width, height)) => Layout::sized(width, height, base.map(|(x, y)| [x, y]), direction),
        None if base.is_some() => {
            return Err(invalid("base", "given without size", "given with size"));
        }
        None => Layout::fit(&w, &profiles, pixel_size, blur, direction).map_err(lib_err)?,
    };
    let camera = layout.camera(Camera {
        background: background_level.unwrap_or(bg),
        whisker: whisker_level.unwrap_or(wh),
        ..camera_of(
            pixel_size,
            bit_depth,
            blur,
            (full_well, read_noise, seed),
            oversample,
        )
    });
    let renderer = Renderer::new(&w, camera, layout.placement, &profiles.s).map_err(lib_err)?;
    profiles.check(&renderer).map_err(lib_err)?;
    let p = layout.placement;
    let meta = VideoMetadata::synthetic(
        &camera,
        profiles.fps,
        "vibrissa.render (synthetic)",
        format!(
            "whisker base at {},{} direction {direction_name}",
            p.base_x, p.base_y
        ),
    );
    let written = py.detach(|| {
        let frames = profiles.u_m.iter().enumerate().map(|(k, u)| {
            let mut f = Frame::default();
            renderer
                .render(u, k as u64, &mut f)
                .map(|()| f)
                .map_err(|e| vibrissa_io::IoError::Invalid {
                    path: out.clone(),
                    source: e,
                })
        });
        write_video(&out, &meta, frames).map_err(io_err)
    })?;
    let d = PyDict::new(py);
    d.set_item("header", written.files[0].display().to_string())?;
    d.set_item("frames", written.frames)?;
    d.set_item("width", layout.width)?;
    d.set_item("height", layout.height)?;
    d.set_item("base", (p.base_x, p.base_y))?;
    d.set_item("fps", profiles.fps)?;
    if let Some(truth) = truth {
        let t = &profiles.time_s;
        d.set_item(
            "curvature_per_m",
            arr(py, t.iter().map(|&x| truth.curvature(x)).collect()),
        )?;
        d.set_item(
            "torque_Nm",
            arr(py, t.iter().map(|&x| truth.torque(x)).collect()),
        )?;
    }
    d.set_item("time_s", arr(py, profiles.time_s))?;
    Ok(d)
}

/// Renders a pad scene (a TOML file, or its keys as JSON) into the video file `out` (format by
/// extension) and returns the true centre lines in the trace schema, with `header`, the file to
/// open (the .cihx of an MRAW pair).
#[pyfunction]
#[pyo3(signature = (out, path, keys_json, polarity_name, fps, pixel_size, bit_depth, blur, full_well, read_noise, seed, oversample, background_level, whisker_level))]
#[allow(clippy::too_many_arguments)]
fn render_pad<'py>(
    py: Python<'py>,
    out: PathBuf,
    path: Option<PathBuf>,
    keys_json: Option<String>,
    polarity_name: &str,
    fps: f64,
    pixel_size: f64,
    bit_depth: u32,
    blur: f64,
    full_well: f64,
    read_noise: f64,
    seed: u64,
    oversample: usize,
    background_level: Option<f64>,
    whisker_level: Option<f64>,
) -> PyResult<Bound<'py, PyDict>> {
    let file = match (path, keys_json) {
        (Some(p), None) => read_pad_scene(&p),
        (None, Some(j)) => {
            let keys: serde_json::Value = serde_json::from_str(&j)
                .map_err(|e| invalid("scene", e, "a dict of a pad scene's keys"))?;
            let text = toml::Value::try_from(keys)
                .and_then(|v| toml::to_string(&v))
                .map_err(|e| invalid("scene", e, "a dict of a pad scene's keys (no None)"))?;
            parse_pad_scene(&text, std::path::Path::new("<scene>.toml"))
        }
        _ => {
            return Err(invalid(
                "scene",
                "both or neither of a path and keys",
                "a TOML path or a dict of its keys",
            ));
        }
    }
    .map_err(io_err)?;
    let (bg, wh) = default_levels(polarity(polarity_name)?);
    if !(fps.is_finite() && fps > 0.0) {
        return Err(invalid("fps", fps, "finite and > 0 Hz"));
    }
    let camera = Camera {
        width: file.width,
        height: file.height,
        background: background_level.unwrap_or(bg),
        whisker: whisker_level.unwrap_or(wh),
        ..camera_of(
            pixel_size,
            bit_depth,
            blur,
            (full_well, read_noise, seed),
            oversample,
        )
    };
    let renderer = PadRenderer::new(file.scene(camera, fps)).map_err(lib_err)?;
    let (truth, header) = py.detach(|| -> PyResult<_> {
        let truth = pad_truth(&renderer, file.frames, fps, pixel_size).map_err(lib_err)?;
        let frames = (0..file.frames).map(|k| {
            let mut f = Frame::default();
            renderer.render(k as u64, &mut f).map(|()| f).map_err(|e| {
                vibrissa_io::IoError::Invalid {
                    path: out.clone(),
                    source: e,
                }
            })
        });
        let meta = VideoMetadata::synthetic(
            &renderer.scene().camera,
            fps,
            "vibrissa.render_pad (synthetic)",
            format!("whisker pad of {} whiskers", file.whiskers.len()),
        );
        let w = write_video(&out, &meta, frames).map_err(io_err)?;
        Ok((truth, w.files[0].clone()))
    })?;
    let d = crate::trackers::arrays_dict(py, &truth)?;
    d.set_item("header", header.display().to_string())?;
    Ok(d)
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(render, m)?)?;
    m.add_function(wrap_pyfunction!(render_pad, m)?)?;
    Ok(())
}
