//! The NPZ schema of tracked profiles, as `vibrissa track` writes them and `vibrissa torque` reads
//! them (one definition for both).
//!
//! Keys (units in the names):
//! - `x_px` and `y_px`: the 1-d one lists the tracked lines (consecutive whole numbers: columns for a
//!   whisker along x, `x_px`), the 2-d one holds the positions across, frames × lines (pixels, pixel
//!   centres at integer coordinates, NaN where untracked);
//! - `frame` (frames): the frame number of each row;
//! - `base_px` (2): the base X, Y; `direction` (2): the unit vector from the base toward the tip,
//!   along an image axis;
//! - optional: `pixel_size_m` (1), `time_s` (frames).
//!
//! `vibrissa track` adds its results after these (`arc_m`, `s`, `U_m`, `curvature_per_m`,
//! `torque_Nm`, the wave front's `front_*`); readers ignore keys they do not know.

use crate::error::IoError;
use crate::table::{NamedArray, npz_array, read_npz};
use std::path::Path;
use vibrissa::track::{Axis, TrackedProfiles, direction_of_vector, direction_vector};

/// The arrays of the schema for `t`, in the order `vibrissa track` writes them; `t`'s values move
/// into them (the positions of a long recording are its largest output: they are not copied).
pub fn tracked_arrays(t: TrackedProfiles) -> Vec<NamedArray> {
    let (line_name, pos_name) = match t.axis {
        Axis::X => ("x_px", "y_px"),
        Axis::Y => ("y_px", "x_px"),
    };
    let arr = |name: &str, shape: Vec<usize>, data: Vec<f64>| NamedArray {
        name: name.into(),
        shape,
        data,
    };
    let (rows, lines) = (t.rows(), t.lines.len());
    let mut out = vec![
        arr(
            line_name,
            vec![lines],
            t.lines.clone().map(|l| l as f64).collect(),
        ),
        arr(pos_name, vec![rows, lines], t.positions),
        arr("frame", vec![rows], t.frames),
    ];
    if let Some(b) = t.base {
        out.push(arr("base_px", vec![2], b.to_vec()));
    }
    if let Some(d) = t.direction {
        out.push(arr("direction", vec![2], direction_vector(d).to_vec()));
    }
    if let Some(p) = t.pixel_size_m {
        out.push(arr("pixel_size_m", vec![1], vec![p]));
    }
    if let Some(ts) = t.time_s {
        out.push(arr("time_s", vec![rows], ts));
    }
    out
}

/// Reads tracked profiles from an NPZ of the schema.
///
/// # Errors
/// [`IoError::Os`] when the file cannot be read, [`IoError::Format`] naming the key that breaks
/// the schema.
pub fn read_tracked(path: &Path) -> Result<TrackedProfiles, IoError> {
    let arrays = read_npz(path)?;
    tracked_from_arrays(&arrays, path)
}

/// Tracked profiles from the arrays of an NPZ (`origin` names the file in errors).
pub fn tracked_from_arrays(
    arrays: &[NamedArray],
    origin: &Path,
) -> Result<TrackedProfiles, IoError> {
    let bad = |detail: String| IoError::Format {
        path: origin.to_path_buf(),
        detail,
    };
    let find = |n: &str| arrays.iter().find(|a| a.name == n);
    let direction = match find("direction").map(|a| a.data.as_slice()) {
        None => None,
        Some(&[dx, dy]) => Some(
            direction_of_vector([dx, dy])
                .ok_or_else(|| bad(format!("direction [{dx}, {dy}] is not an image axis")))?,
        ),
        Some(_) => return Err(bad("direction must hold 2 values".into())),
    };
    // The 1-d one of x_px / y_px lists the lines, the 2-d one holds the positions.
    let (xa, ya) = (
        npz_array(arrays, "x_px", origin)?,
        npz_array(arrays, "y_px", origin)?,
    );
    let (lines_a, pos_a) = match (xa.shape.len(), ya.shape.len()) {
        (1, 2) => (xa, ya),
        (2, 1) => (ya, xa),
        _ => {
            return Err(bad(
                "expected x_px and y_px of `vibrissa track`: one 1-d (the lines), one 2-d (frames x lines)"
                    .into(),
            ));
        }
    };
    let axis = if lines_a.name == "x_px" {
        Axis::X
    } else {
        Axis::Y
    };
    if let Some(d) = direction
        && d.axis != axis
    {
        let expect = if d.axis == Axis::X { "x_px" } else { "y_px" };
        return Err(bad(format!(
            "direction along {} but the lines are {}",
            expect, lines_a.name
        )));
    }
    let n = lines_a.data.len();
    let first = lines_a.data.first().copied().unwrap_or(f64::NAN);
    let consecutive = n > 0
        && first >= 0.0
        && first.fract() == 0.0
        && lines_a
            .data
            .iter()
            .enumerate()
            .all(|(k, &l)| l == first + k as f64);
    if !consecutive || pos_a.shape[1] != n {
        return Err(bad(format!(
            "{} must list consecutive whole lines and {} be frames x {n}",
            lines_a.name, pos_a.name
        )));
    }
    let rows = pos_a.shape[0];
    let frames = match find("frame") {
        Some(f) if f.data.len() == rows => f.data.clone(),
        Some(_) => return Err(bad(format!("frame must hold {rows} values"))),
        None => (0..rows).map(|i| i as f64).collect(),
    };
    let time_s = match find("time_s") {
        Some(t) if t.data.len() == rows => Some(t.data.clone()),
        Some(_) => return Err(bad(format!("time_s must hold {rows} values"))),
        None => None,
    };
    let base = match find("base_px").map(|a| a.data.as_slice()) {
        None => None,
        Some(&[x, y]) if x.is_finite() && y.is_finite() => Some([x, y]),
        Some(_) => return Err(bad("base_px must hold 2 finite values".into())),
    };
    let pixel_size_m = find("pixel_size_m").and_then(|a| a.data.first().copied());
    let start = first as usize;
    Ok(TrackedProfiles {
        lines: start..start + n,
        axis,
        positions: pos_a.data.clone(),
        frames,
        time_s,
        base,
        direction,
        pixel_size_m,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use vibrissa::track::Direction;

    fn sample() -> TrackedProfiles {
        TrackedProfiles {
            lines: 3..6,
            axis: Axis::Y,
            positions: vec![1.0, 2.0, f64::NAN, 4.0, 5.0, 6.0],
            frames: vec![10.0, 11.0],
            time_s: Some(vec![0.1, 0.2]),
            base: Some([7.0, 2.0]),
            direction: Some(Direction::parse("+y").unwrap()),
            pixel_size_m: Some(6e-5),
        }
    }

    #[test]
    fn the_schema_round_trips_through_its_arrays() {
        let t = sample();
        let back = tracked_from_arrays(&tracked_arrays(t.clone()), Path::new("t.npz")).unwrap();
        assert_eq!(back.lines, t.lines);
        assert_eq!(back.axis, t.axis);
        assert_eq!(back.frames, t.frames);
        assert_eq!(back.time_s, t.time_s);
        assert_eq!(back.base, t.base);
        assert_eq!(back.direction, t.direction);
        assert_eq!(back.pixel_size_m, t.pixel_size_m);
        assert!(back.positions[2].is_nan());
        assert_eq!(back.positions[5], 6.0);
    }

    #[test]
    fn a_direction_across_the_lines_is_refused() {
        let mut t = sample();
        t.direction = Some(Direction::parse("+x").unwrap());
        let e = tracked_from_arrays(&tracked_arrays(t.clone()), Path::new("t.npz")).unwrap_err();
        assert!(e.to_string().contains("direction along x_px"), "{e}");
    }
}
