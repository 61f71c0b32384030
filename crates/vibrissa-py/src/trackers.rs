//! The outputs of the field's trackers — Janelia whisk's `.whiskers`/`.measurements`, DeepLabCut's
//! per-node CSV tables — measured as `vibrissa trace --from-whisk/--from-dlc` measures them: the
//! arrays of a trace (vibrissa_io::traced), so that torque and detection follow as for a video.

use crate::convert::{invalid, io_err, lib_err};
use crate::whisker::PyWhisker;
use numpy::{IntoPyArray, PyArrayMethods};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use std::path::PathBuf;
use vibrissa::trace::{
    CurvatureAt, CurvatureTorque, Identity, Interpolation, MeasureOptions, Traced,
};
use vibrissa_io::traced::{Packing, TracedCurves, traced_arrays};

/// Where the curvature is measured: an arc `[S]` (a fit over `window` px) or an interval `[S0, S1]`.
pub fn curvature_at(at: &[f64], window: f64) -> PyResult<CurvatureAt> {
    match at {
        [s] => Ok(CurvatureAt::Point {
            arc_px: *s,
            window_px: window,
        }),
        [a, b] => Ok(CurvatureAt::Interval {
            from_px: *a,
            to_px: *b,
        }),
        _ => Err(invalid(
            "at",
            format!("{} values", at.len()),
            "an arc S or an interval (S0, S1) in px from the base",
        )),
    }
}

fn options(spacing: f64, at: &[f64], window: f64, interpolation: &str) -> PyResult<MeasureOptions> {
    let curvature_at = curvature_at(at, window)?;
    if !(spacing.is_finite() && spacing > 0.0) {
        return Err(invalid("spacing", spacing, "finite and > 0 px"));
    }
    let m = MeasureOptions {
        spacing_px: spacing,
        curvature_at,
        interpolation: match interpolation {
            "linear" => Interpolation::Linear,
            "spline" => Interpolation::Spline,
            other => {
                return Err(invalid(
                    "interpolation",
                    format!("'{other}'"),
                    "'linear' or 'spline'",
                ));
            }
        },
        ..MeasureOptions::default()
    };
    m.check().map_err(lib_err)?;
    Ok(m)
}

/// The arrays of the trace schema as a dict of numpy arrays shaped as in the NPZ file.
#[allow(clippy::too_many_arguments)]
fn packed<'py>(
    py: Python<'py>,
    rows: &[Vec<Traced>],
    frames: &[u64],
    base_px: Vec<[f64; 2]>,
    opt: &MeasureOptions,
    fps: Option<f64>,
    pixel_size: Option<f64>,
    whisker: Option<PyWhisker>,
    reference: Option<(u64, u64)>,
) -> PyResult<Bound<'py, PyDict>> {
    let nw = base_px.len();
    let torque = match whisker {
        None => None,
        Some(w) => {
            let px = pixel_size.ok_or_else(|| {
                invalid(
                    "pixel_size",
                    "None",
                    "the pixel size (m) when a whisker is given",
                )
            })?;
            Some(CurvatureTorque::new(&w.0, opt.curvature_at.arc_px(), px).map_err(lib_err)?)
        }
    };
    let first = frames.first().copied().unwrap_or(0);
    let (r0, r1) = reference.unwrap_or((first, first + 1));
    let kappa_ref: Vec<f64> = (0..nw)
        .map(|k| {
            CurvatureTorque::reference(
                frames
                    .iter()
                    .zip(rows)
                    .filter(|(f, _)| (r0..r1).contains(*f))
                    .map(|(_, r)| r[k].curvature_per_px),
            )
        })
        .collect();
    if torque.is_some()
        && let Some(k) = kappa_ref.iter().position(|c| !c.is_finite())
    {
        return Err(invalid(
            "reference",
            format!("{r0}..{r1}"),
            &format!("frames of the file where whisker {k} has a curvature"),
        ));
    }
    let curves = TracedCurves::from_rows(
        rows,
        Packing {
            frame: frames.iter().map(|&f| f as f64).collect(),
            time_s: frames
                .iter()
                .map(|&f| fps.map_or(f64::NAN, |r| f as f64 / r))
                .collect(),
            base_px,
            spacing_px: opt.spacing_px,
            pixel_size_m: pixel_size,
            torque: torque.map(|t| (t, kappa_ref.as_slice())),
            curvature_arc_px: Some(opt.curvature_at.arc_px()),
        },
    );
    arrays_dict(py, &curves)
}

/// The arrays of the trace schema (vibrissa_io::traced, the NPZ of `vibrissa trace`) as a dict
/// of numpy arrays of the NPZ's shapes.
pub fn arrays_dict<'py>(py: Python<'py>, curves: &TracedCurves) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    for a in traced_arrays(curves) {
        let v = a.data.into_pyarray(py).reshape(a.shape.as_slice())?;
        d.set_item(a.name, v)?;
    }
    Ok(d)
}

/// Whiskers of a whisk `.whiskers` file named by their bases (or whisk labels with the
/// `.measurements`), measured in every frame.
#[pyfunction]
#[pyo3(signature = (path, measurements, bases, max_distance, labels, spacing, at, window, interpolation, fps, pixel_size, whisker, reference))]
#[allow(clippy::too_many_arguments)]
fn read_whisk<'py>(
    py: Python<'py>,
    path: PathBuf,
    measurements: Option<PathBuf>,
    bases: Vec<(f64, f64)>,
    max_distance: f64,
    labels: Vec<i64>,
    spacing: f64,
    at: Vec<f64>,
    window: f64,
    interpolation: &str,
    fps: Option<f64>,
    pixel_size: Option<f64>,
    whisker: Option<PyWhisker>,
    reference: Option<(u64, u64)>,
) -> PyResult<Bound<'py, PyDict>> {
    use vibrissa_io::whisk::{
        has_labels, join_measurements, measure_whiskers, read_measurements, read_whiskers,
    };
    let opt = options(spacing, &at, window, interpolation)?;
    let segments = read_whiskers(&path).map_err(io_err)?;
    let rows = measurements
        .as_deref()
        .map(read_measurements)
        .transpose()
        .map_err(io_err)?;
    let joined = join_measurements(
        &path,
        &segments,
        measurements.as_deref().zip(rows.as_deref()),
    )
    .map_err(io_err)?;
    let identities: Vec<Identity> = match (bases.is_empty(), labels.is_empty()) {
        (false, true) => {
            if !(max_distance.is_finite() && max_distance > 0.0) {
                return Err(invalid("max_distance", max_distance, "finite and > 0 px"));
            }
            bases
                .iter()
                .map(|&(x, y)| Identity::Base {
                    x,
                    y,
                    max_distance_px: max_distance,
                })
                .collect()
        }
        (true, false) => {
            if let Some(l) = labels.iter().find(|&&l| l < 0) {
                return Err(invalid("labels", l, ">= 0 (whisk's identity of a whisker)"));
            }
            if !rows.as_deref().is_some_and(has_labels) {
                return Err(invalid(
                    "labels",
                    "given",
                    "used with a .measurements file that whisk's classify has labelled",
                ));
            }
            labels.iter().map(|&l| Identity::Label(l)).collect()
        }
        _ => {
            return Err(invalid(
                "bases/labels",
                "both or neither",
                "either bases=[(x, y), ...] or labels=[n, ...] (with measurements)",
            ));
        }
    };
    let base_px: Vec<[f64; 2]> = identities
        .iter()
        .map(|id| match *id {
            Identity::Base { x, y, .. } => [x, y],
            Identity::Label(_) => [f64::NAN; 2],
        })
        .collect();
    let m = py
        .detach(|| measure_whiskers(&path, &segments, &joined, &identities, &opt))
        .map_err(io_err)?;
    let d = packed(
        py, &m.rows, &m.frames, base_px, &opt, fps, pixel_size, whisker, reference,
    )?;
    d.set_item("segments", segments.len())?;
    Ok(d)
}

/// Whiskers of a DeepLabCut CSV table, each a chain of nodes (names in order, base first, or a
/// prefix such as `w1_`), measured in every frame.
#[pyfunction]
#[pyo3(signature = (path, nodes, individual, min_likelihood, spacing, at, window, interpolation, fps, pixel_size, whisker, reference))]
#[allow(clippy::too_many_arguments)]
fn read_dlc<'py>(
    py: Python<'py>,
    path: PathBuf,
    nodes: Vec<String>,
    individual: Option<String>,
    min_likelihood: f64,
    spacing: f64,
    at: Vec<f64>,
    window: f64,
    interpolation: &str,
    fps: Option<f64>,
    pixel_size: Option<f64>,
    whisker: Option<PyWhisker>,
    reference: Option<(u64, u64)>,
) -> PyResult<Bound<'py, PyDict>> {
    use vibrissa_io::dlc::{NodeChain, measure_chains, read_dlc_csv};
    let opt = options(spacing, &at, window, interpolation)?;
    if !(min_likelihood.is_finite() && (0.0..=1.0).contains(&min_likelihood)) {
        return Err(invalid("min_likelihood", min_likelihood, "in [0, 1]"));
    }
    if nodes.is_empty() {
        return Err(invalid(
            "nodes",
            "[]",
            "one chain of node names (or a prefix) per whisker",
        ));
    }
    let table = read_dlc_csv(&path).map_err(io_err)?;
    let chains: Vec<Vec<usize>> = nodes
        .iter()
        .map(|n| table.chain(&NodeChain::parse(n), individual.as_deref(), &path))
        .collect::<Result<_, _>>()
        .map_err(io_err)?;
    let (rows, _dropped) = py
        .detach(|| measure_chains(&path, &table, &chains, min_likelihood, &opt))
        .map_err(io_err)?;
    let base_px = vec![[f64::NAN; 2]; chains.len()];
    packed(
        py,
        &rows,
        &table.frames,
        base_px,
        &opt,
        fps,
        pixel_size,
        whisker,
        reference,
    )
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(read_whisk, m)?)?;
    m.add_function(wrap_pyfunction!(read_dlc, m)?)?;
    Ok(())
}
