//! The time-domain simulator (Fig. 1C, Fig. 8A) on an experiment file's keys (`vibrissa simulate`).

use crate::convert::{arr, arr2, io_err, lib_err};
use crate::whisker::py_dict;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};
use std::path::PathBuf;
use vibrissa::simulate::{EventKind, chatter_warning, simulate};
use vibrissa_io::experiment_toml::{parse_experiment, read_experiment};

/// Runs an experiment given as a TOML file (`path`) or as the keys of one, in JSON (`keys_json`,
/// relative paths anchored at `origin`). Returns the columns of simulation.csv, the events and the
/// profiles.
#[pyfunction]
#[pyo3(signature = (path = None, keys_json = None, origin = None))]
fn simulate_experiment<'py>(
    py: Python<'py>,
    path: Option<PathBuf>,
    keys_json: Option<String>,
    origin: Option<PathBuf>,
) -> PyResult<Bound<'py, PyDict>> {
    let file = match (path, keys_json) {
        (Some(p), None) => read_experiment(&p),
        (None, Some(j)) => {
            // The keys as the TOML text they stand for, so that one parser checks both.
            let keys: serde_json::Value = serde_json::from_str(&j)
                .map_err(|e| crate::convert::invalid("experiment", e, "a dict of TOML keys"))?;
            let text = toml::Value::try_from(keys)
                .and_then(|v| toml::to_string(&v))
                .map_err(|e| {
                    crate::convert::invalid(
                        "experiment",
                        e,
                        "a dict of an experiment file's keys (no None values)",
                    )
                })?;
            parse_experiment(
                &text,
                &origin.unwrap_or_else(|| PathBuf::from("<experiment>.toml")),
            )
        }
        _ => {
            return Err(crate::convert::invalid(
                "experiment",
                "both or neither of a path and a text",
                "a TOML path or a dict of its keys",
            ));
        }
    }
    .map_err(io_err)?;
    let exp = file.experiment;
    let sim = py.detach(|| simulate(&exp)).map_err(lib_err)?;
    let d = py_dict(py)?;
    // The CLI's chatter warning (`simulate::chatter_warning`), raised as a Python warning by the
    // wrapper.
    d.set_item("warning", chatter_warning(&sim.events, exp.rate))?;
    d.set_item("time_s", arr(py, sim.time))?;
    d.set_item("angle_rad", arr(py, sim.angle))?;
    d.set_item("torque_Nm", arr(py, sim.torque))?;
    d.set_item("curvature_per_m", arr(py, sim.curvature))?;
    let forces = PyList::empty(py);
    for f in sim.force {
        forces.append(arr(py, f))?;
    }
    d.set_item("contact_force_N", forces)?;
    if !sim.energy.is_empty() {
        d.set_item("energy_J", arr(py, sim.energy))?;
        d.set_item("power_W", arr(py, sim.power))?;
    }
    let events = PyList::empty(py);
    for e in &sim.events {
        let ev = PyDict::new(py);
        ev.set_item(
            "kind",
            match e.kind {
                EventKind::Contact => "contact",
                EventKind::Detach => "detach",
            },
        )?;
        ev.set_item("object", e.object + 1)?;
        ev.set_item("time_s", e.time)?;
        ev.set_item("angle_rad", e.angle)?;
        ev.set_item("distance_m", e.distance)?;
        ev.set_item("contact_s", e.contact)?;
        ev.set_item("position_m", e.position)?;
        ev.set_item("energy_change_J", e.energy_change)?;
        events.append(ev)?;
    }
    d.set_item("events", events)?;
    let p = sim.profiles;
    if !p.time.is_empty() {
        let cols = p.s.len();
        d.set_item("profile_s", arr(py, p.s))?;
        d.set_item("profile_time_s", arr(py, p.time))?;
        d.set_item("profile_U_m", arr2(py, &p.displacement, cols)?)?;
    }
    d.set_item("elements", sim.elements)?;
    Ok(d)
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(simulate_experiment, m)?)?;
    Ok(())
}
