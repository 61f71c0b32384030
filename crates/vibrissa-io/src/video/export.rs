//! Frames of a recording as one NumPy array, frames × height × width, of `uint8` (8-bit recordings)
//! or `uint16` (12- and 16-bit), holding exactly the stored sample values. The `.npy` file is written
//! frame by frame (its header first, then the C-order data), so memory does not grow with the range.

use super::{FrameSource, for_each_frame};
use crate::error::IoError;
use std::ops::Range;
use std::path::Path;

/// The `.npy` (format 1.0) header of a C-order array of `descr` (`|u1`, `<u2`) and `shape`, padded
/// so that the data starts on a 64-byte boundary.
pub fn npy_header(descr: &str, shape: &[usize]) -> Vec<u8> {
    let dims: Vec<String> = shape.iter().map(|d| d.to_string()).collect();
    let shape = match dims.len() {
        1 => format!("({},)", dims[0]),
        _ => format!("({})", dims.join(", ")),
    };
    let mut dict = format!("{{'descr': '{descr}', 'fortran_order': False, 'shape': {shape}, }}");
    let unpadded = 10 + dict.len() + 1;
    dict.push_str(&" ".repeat(unpadded.next_multiple_of(64) - unpadded));
    dict.push('\n');
    let mut out = b"\x93NUMPY\x01\x00".to_vec();
    out.extend_from_slice(&(dict.len() as u16).to_le_bytes());
    out.extend_from_slice(dict.as_bytes());
    out
}

/// Writes frames `range` of `source` to the `.npy` file `out`, atomically; returns the array's shape.
pub fn export_npy(
    source: &mut dyn FrameSource,
    range: Range<usize>,
    out: &Path,
) -> Result<[usize; 3], IoError> {
    if crate::table::extension(out).as_deref() != Some("npy") {
        return Err(IoError::Extension {
            path: out.to_path_buf(),
            expected: ".npy",
        });
    }
    let m = source.metadata().clone();
    let shape = [range.len(), m.height, m.width];
    let wide = m.bit_depth > 8;
    let mut failure: Option<IoError> = None;
    crate::atomic::write_atomic(out, |w| {
        w.write_all(&npy_header(if wide { "<u2" } else { "|u1" }, &shape))?;
        let mut buf = Vec::new();
        let r = for_each_frame(source, range, |_, f| {
            buf.clear();
            if wide {
                buf.extend(f.pixels().iter().flat_map(|v| v.to_le_bytes()));
            } else {
                buf.extend(f.pixels().iter().map(|v| v as u8));
            }
            w.write_all(&buf).map_err(|e| IoError::os(out, e))
        });
        r.map_err(|e| {
            failure = Some(e);
            std::io::Error::other("reading frames failed")
        })
    })
    .map_err(|e| failure.take().unwrap_or(e))?;
    Ok(shape)
}
