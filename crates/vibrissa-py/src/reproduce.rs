//! The paper's model-side figures and numbers into a report folder (`vibrissa reproduce`).

use crate::convert::{invalid, io_err, lib_err};
use pyo3::prelude::*;
use std::path::PathBuf;
use vibrissa::reproduce::Figure;
use vibrissa_io::reproduction::{ReproductionError, write_reproduction};

/// Writes the report of `only` (figure names; None: all) into `out`, coarse with `quick`; returns
/// summary.json's text, index.html and every file written.
#[pyfunction]
#[pyo3(signature = (out, only, quick))]
fn reproduce(
    py: Python<'_>,
    out: PathBuf,
    only: Option<Vec<String>>,
    quick: bool,
) -> PyResult<(String, String, Vec<String>)> {
    let figures: Vec<Figure> = match only {
        None => Figure::ALL.to_vec(),
        Some(names) => {
            let mut figs = Vec::new();
            for n in &names {
                match Figure::from_name(n.trim()) {
                    Some(f) => figs.push(f),
                    None => {
                        let known: Vec<&str> = Figure::ALL.iter().map(|f| f.name()).collect();
                        return Err(invalid(
                            "only",
                            format!("'{n}'"),
                            &format!("figure names among {}", known.join(", ")),
                        ));
                    }
                }
            }
            if figs.is_empty() {
                return Err(invalid("only", "[]", "at least one figure name"));
            }
            figs.sort();
            figs.dedup();
            figs
        }
    };
    let done = py
        .detach(|| write_reproduction(&out, &figures, quick, &|_, _, _| {}))
        .map_err(|e| match e {
            ReproductionError::Io(e) => io_err(e),
            ReproductionError::Library(e) => lib_err(e),
        })?;
    Ok((
        done.summary.to_string(),
        done.index.display().to_string(),
        done.files.iter().map(|f| f.display().to_string()).collect(),
    ))
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(reproduce, m)?)?;
    Ok(())
}
