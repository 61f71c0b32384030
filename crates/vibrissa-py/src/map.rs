//! Detection maps τ_M, τ_M̃ over contact ε × phase φ_c/φ₀ (§3.4, Fig. 10), whole or by shard, and
//! the map file that `vibrissa map` writes.

use crate::convert::{arr, invalid, lib_err, nan_if_none, samples};
use crate::whisker::{PyWhisker, py_dict};
use numpy::PyReadonlyArray1;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use vibrissa::dynamics::whisking::Whisking;
use vibrissa::map::fem::FemDetectionMap;
use vibrissa::map::{Cell, CellResult, DetectionEngine, DetectionMap, Grid, MapConfig};
use vibrissa::numeric::grid::linspace;
use vibrissa::signal::filter::{Band, FilterSpec};

/// A map over `contacts` × `phases` (or its shard `i/n`), with the CLI's settings (`vibrissa map`).
#[pyfunction]
#[pyo3(signature = (whisker, contact, phase, engine, elements, modes, rate, frequency, amplitude, band, order, threshold, window, noise, seed, shard))]
#[allow(clippy::too_many_arguments)]
fn detection_map<'py>(
    py: Python<'py>,
    whisker: PyWhisker,
    contact: (f64, f64, usize),
    phase: (f64, f64, usize),
    engine: &str,
    elements: usize,
    modes: usize,
    rate: f64,
    frequency: f64,
    amplitude: f64,
    band: (f64, f64),
    order: usize,
    threshold: f64,
    window: Option<f64>,
    noise: f64,
    seed: u64,
    shard: Option<(usize, usize)>,
) -> PyResult<Bound<'py, PyDict>> {
    let w = whisker.0;
    let config = MapConfig {
        whisking: Whisking {
            amplitude,
            frequency,
            phase: 0.0,
        },
        n_free: modes,
        n_pinned: modes,
        rate,
        filter: FilterSpec {
            order,
            band: Band::Bandpass(band.0, band.1),
            zero_phase: false,
        },
        factor: threshold,
        max_delay_s: window,
        noise_rms: noise,
        seed,
    };
    // The grid of `vibrissa map --contact START:END:COUNT --phase …`, value for value.
    for (name, count) in [("contact", contact.2), ("phase", phase.2)] {
        if count == 0 {
            return Err(invalid(
                name,
                "(start, end, 0)",
                "(start, end, count) with count >= 1",
            ));
        }
    }
    let grid = Grid {
        contacts: linspace(contact.0, contact.1, contact.2),
        phases: linspace(phase.0, phase.1, phase.2),
    };
    if grid.len() > 10_000_000 {
        return Err(invalid(
            "contact/phase",
            format!("{} cells", grid.len()),
            "at most 1e7 cells",
        ));
    }
    let cells: Vec<Cell> = match shard {
        None => grid.cells(),
        Some((i, n)) => grid.shard(i, n).map_err(lib_err)?,
    };
    let (rows, sigma_w, sigma_filtered) = py
        .detach(|| -> vibrissa::Result<(Vec<CellResult>, f64, f64)> {
            let map: Box<dyn DetectionEngine> = match engine {
                "fem" => {
                    if noise != 0.0 {
                        return Err(vibrissa::Error::invalid(
                            "noise",
                            noise,
                            "0 with engine='fem' (noise is modelled by the modal engine only)",
                        ));
                    }
                    Box::new(FemDetectionMap::new(&w, config, elements)?)
                }
                "modal" => Box::new(DetectionMap::new(&w, config)?),
                other => {
                    return Err(vibrissa::Error::invalid(
                        "engine",
                        format!("'{other}'"),
                        "'modal' or 'fem'",
                    ));
                }
            };
            map.check_grid(&grid, 0.5 * (1.0 + w.s_tip()))?;
            let rows = map.compute(&cells, &|_| {})?;
            Ok((rows, map.sigma_w(), map.sigma_filtered()))
        })
        .map_err(lib_err)?;
    let d = py_dict(py)?;
    d.set_item(
        "contact",
        arr(py, rows.iter().map(|r| r.cell.contact).collect()),
    )?;
    d.set_item(
        "phase",
        arr(py, rows.iter().map(|r| r.cell.phase).collect()),
    )?;
    d.set_item(
        "index",
        numpy::IntoPyArray::into_pyarray(
            rows.iter().map(|r| r.cell.index).collect::<Vec<u64>>(),
            py,
        ),
    )?;
    d.set_item(
        "tau_total_s",
        arr(
            py,
            rows.iter().map(|r| nan_if_none(r.tau_total_s)).collect(),
        ),
    )?;
    d.set_item(
        "tau_filtered_s",
        arr(
            py,
            rows.iter().map(|r| nan_if_none(r.tau_filtered_s)).collect(),
        ),
    )?;
    d.set_item("sigma_w", sigma_w)?;
    d.set_item("sigma_filtered", sigma_filtered)?;
    Ok(d)
}

/// Writes a map table exactly as `vibrissa map` does (atomically; NaN: undetected, an empty field).
#[pyfunction]
fn write_map_csv(
    py: Python<'_>,
    path: std::path::PathBuf,
    contact: PyReadonlyArray1<'_, f64>,
    phase: PyReadonlyArray1<'_, f64>,
    tau_total_s: PyReadonlyArray1<'_, f64>,
    tau_filtered_s: PyReadonlyArray1<'_, f64>,
) -> PyResult<()> {
    let (c, p, t, f) = (
        samples(&contact),
        samples(&phase),
        samples(&tau_total_s),
        samples(&tau_filtered_s),
    );
    if !(p.len() == c.len() && t.len() == c.len() && f.len() == c.len()) {
        return Err(invalid(
            "columns",
            format!("lengths {}, {}, {}, {}", c.len(), p.len(), t.len(), f.len()),
            "four columns of the same length",
        ));
    }
    let some = |v: f64| if v.is_nan() { None } else { Some(v) };
    let rows: Vec<CellResult> = (0..c.len())
        .map(|k| CellResult {
            cell: Cell {
                contact: c[k],
                phase: p[k],
                index: k as u64,
            },
            tau_total_s: some(t[k]),
            tau_filtered_s: some(f[k]),
        })
        .collect();
    py.detach(|| vibrissa_io::map_table::write_map(&path, &rows))
        .map_err(crate::convert::io_err)
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(detection_map, m)?)?;
    m.add_function(wrap_pyfunction!(write_map_csv, m)?)?;
    Ok(())
}
