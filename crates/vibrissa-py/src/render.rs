//! Synthetic recordings of a whisker pad as the paper's camera records them (§2.1.2), with their
//! true centre lines (`vibrissa render --pad`).

use crate::convert::{invalid, io_err, lib_err};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use std::path::PathBuf;
use vibrissa::render::{Camera, PadRenderer};
use vibrissa::track::Frame;
use vibrissa_io::pad_scene::{pad_truth, parse_pad_scene, read_pad_scene};
use vibrissa_io::video::write::write_video;
use vibrissa_io::video::{VideoFormat, VideoMetadata};

/// Renders a pad scene (a TOML file, or its keys as JSON) into the video file `out` (format by
/// extension) and returns the true centre lines in the trace schema, with `header`, the file to
/// open (the .cihx of an MRAW pair).
#[pyfunction]
#[pyo3(signature = (out, path, keys_json, polarity, fps, pixel_size, bit_depth, blur, full_well, read_noise, seed, oversample, background_level, whisker_level))]
#[allow(clippy::too_many_arguments)]
fn render_pad<'py>(
    py: Python<'py>,
    out: PathBuf,
    path: Option<PathBuf>,
    keys_json: Option<String>,
    polarity: &str,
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
    let (bg, wh) = match polarity {
        "bright" => (0.05, 0.85),
        "dark" => (0.80, 0.10),
        other => {
            return Err(invalid(
                "polarity",
                format!("'{other}'"),
                "'bright' or 'dark'",
            ));
        }
    };
    if !(fps.is_finite() && fps > 0.0) {
        return Err(invalid("fps", fps, "finite and > 0 Hz"));
    }
    let camera = Camera {
        pixel_size_m: pixel_size,
        bit_depth,
        blur_px: blur,
        background: background_level.unwrap_or(bg),
        whisker: whisker_level.unwrap_or(wh),
        full_well_electrons: full_well,
        read_noise_dn: read_noise,
        seed,
        oversample,
        ..Camera::paper(file.width, file.height)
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
        let mut meta = VideoMetadata::new(VideoFormat::Mraw, file.width, file.height, 0, bit_depth);
        meta.fps = Some(fps);
        meta.exposure_s = Some(1.0 / fps);
        meta.pixel_size_m = Some(pixel_size);
        meta.camera = Some("vibrissa.render_pad (synthetic)".into());
        meta.comment = Some(format!("whisker pad of {} whiskers", file.whiskers.len()));
        let w = write_video(&out, &meta, frames).map_err(io_err)?;
        Ok((truth, w.files[0].clone()))
    })?;
    let d = crate::trackers::arrays_dict(py, &truth)?;
    d.set_item("header", header.display().to_string())?;
    Ok(d)
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(render_pad, m)?)?;
    Ok(())
}
