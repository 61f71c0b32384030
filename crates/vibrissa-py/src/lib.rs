//! `vibrissa._core`: the PyO3 extension module under the Python package `vibrissa`.
//!
//! Each function here is a thin, typed door into the Rust library: it converts numpy arrays and
//! Python numbers to the library's types, releases the GIL for the computation (`py.detach`), and
//! hands back numpy arrays and dicts. The Python package (python/vibrissa) gives them the field's
//! idiom: keyword arguments, dataclasses, docstrings with the paper's equations. No physics is
//! written here, and none is written in Python.

use pyo3::prelude::*;

mod convert;
mod dynamics;
mod map;
mod render;
mod reproduce;
mod signal;
mod simulate;
mod trackers;
mod video;
mod whisker;

/// The extension module.
#[pymodule]
fn _core(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    whisker::register(m)?;
    dynamics::register(m)?;
    signal::register(m)?;
    map::register(m)?;
    render::register(m)?;
    reproduce::register(m)?;
    simulate::register(m)?;
    trackers::register(m)?;
    video::register(m)?;
    Ok(())
}
