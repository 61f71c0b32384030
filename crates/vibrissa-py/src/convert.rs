//! Errors and arrays across the language boundary.

use numpy::{IntoPyArray, PyArray1, PyArray2, PyArrayMethods, PyReadonlyArray1};
use pyo3::exceptions::{PyOSError, PyRuntimeError, PyValueError};
use pyo3::prelude::*;
use std::borrow::Cow;

/// The library's errors as Python exceptions: bad input is a `ValueError` (its message names the
/// parameter, the value and the valid range), a numerical failure a `RuntimeError`.
pub fn lib_err(e: vibrissa::Error) -> PyErr {
    if e.is_invalid_input() {
        PyValueError::new_err(e.to_string())
    } else {
        PyRuntimeError::new_err(e.to_string())
    }
}

/// File errors: a missing or unreadable file is an `OSError`; a file whose content or a value in it
/// is wrong, or an unsupported extension, a `ValueError`.
pub fn io_err(e: vibrissa_io::IoError) -> PyErr {
    use vibrissa_io::IoError;
    match &e {
        IoError::Os { .. } | IoError::FfmpegMissing { .. } => PyOSError::new_err(e.to_string()),
        _ => PyValueError::new_err(e.to_string()),
    }
}

/// A `ValueError` naming `name`, its value and what it must be (the library's wording).
pub fn invalid(name: &str, value: impl std::fmt::Display, expected: &str) -> PyErr {
    lib_err(vibrissa::Error::invalid(name, value, expected))
}

/// The samples of a 1-D float array: borrowed when it is contiguous (no copy), copied otherwise.
pub fn samples<'a>(a: &'a PyReadonlyArray1<'_, f64>) -> Cow<'a, [f64]> {
    match a.as_slice() {
        Ok(s) => Cow::Borrowed(s),
        Err(_) => Cow::Owned(a.as_array().iter().copied().collect()),
    }
}

/// A vector as a 1-D numpy array (the vector's buffer is moved, not copied).
pub fn arr<'py>(py: Python<'py>, v: Vec<f64>) -> Bound<'py, PyArray1<f64>> {
    v.into_pyarray(py)
}

/// Rows of equal length as a 2-D numpy array of shape (rows, columns).
pub fn arr2<'py>(
    py: Python<'py>,
    rows: &[Vec<f64>],
    columns: usize,
) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let mut flat = Vec::with_capacity(rows.len() * columns);
    for r in rows {
        if r.len() != columns {
            return Err(PyRuntimeError::new_err("rows of unequal length"));
        }
        flat.extend_from_slice(r);
    }
    flat.into_pyarray(py).reshape([rows.len(), columns])
}

/// `None` for an undetected delay, else the value (NaN never leaves as a delay).
pub fn nan_if_none(v: Option<f64>) -> f64 {
    v.unwrap_or(f64::NAN)
}
