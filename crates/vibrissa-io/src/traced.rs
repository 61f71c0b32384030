//! The NPZ schema of traced curves, as `vibrissa trace` writes them (from a video, a whisk file or a
//! DeepLabCut table) and `vibrissa torque` reads them (one definition for both).
//!
//! Keys (units in the names; W whiskers, F frames, P points per curve):
//! - `x_px`, `y_px` (W × F × P): the points at arcs `arc_px` (P) from the base, NaN beyond the
//!   traced length and where the whisker is missing;
//! - `base_px` (W × 2): the base given for each whisker (NaN when the whisker was named otherwise:
//!   a whisk label, a DeepLabCut chain);
//! - `length_px`, `angle_deg`, `curvature_per_px`, `lost` (1 where the whisker is missing),
//!   `bridged_px` (W × F);
//! - `frame`, `time_s` (F; NaN times without a frame rate);
//! - optional: `curvature_per_m` and `torque_Nm` (W × F), `pixel_size_m` (1), `curvature_arc_px`
//!   (1: the arc from the base the curvature stands for, its point or the middle of its interval).
//!
//! Readers ignore keys they do not know.

use crate::error::IoError;
use crate::table::{NamedArray, npz_array, read_npz};
use std::path::Path;
use vibrissa::trace::{CurvatureTorque, Traced};

/// What goes with measured curves into [`TracedCurves::from_rows`] besides the measurements.
#[derive(Debug, Clone)]
pub struct Packing<'a> {
    /// The frame numbers (F).
    pub frame: Vec<f64>,
    /// Their times (s; NaN without a rate).
    pub time_s: Vec<f64>,
    /// The base given per whisker (NaN when none was).
    pub base_px: Vec<[f64; 2]>,
    /// Arc spacing of the points (pixels).
    pub spacing_px: f64,
    /// The pixel size (m): adds `curvature_per_m`.
    pub pixel_size_m: Option<f64>,
    /// The torque factor and each whisker's reference curvature (1/px): adds `torque_Nm`.
    pub torque: Option<(CurvatureTorque, &'a [f64])>,
    /// The arc the curvature stands for (pixels from the base).
    pub curvature_arc_px: Option<f64>,
}

/// Traced curves of W whiskers over F frames (arrays whisker-major: index k·F + j).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct TracedCurves {
    /// W.
    pub whiskers: usize,
    /// The frame numbers (F).
    pub frame: Vec<f64>,
    /// The times of the frames (s; NaN without a frame rate).
    pub time_s: Vec<f64>,
    /// Points per curve P.
    pub points: usize,
    /// The arcs of the points (pixels from the base, P).
    pub arc_px: Vec<f64>,
    /// Columns of the points (W × F × P).
    pub x_px: Vec<f64>,
    /// Rows of the points (W × F × P).
    pub y_px: Vec<f64>,
    /// The base given per whisker (NaN when none was).
    pub base_px: Vec<[f64; 2]>,
    /// Traced length (W × F).
    pub length_px: Vec<f64>,
    /// Base angle (W × F).
    pub angle_deg: Vec<f64>,
    /// Curvature (W × F).
    pub curvature_per_px: Vec<f64>,
    /// 1 where the whisker is missing (W × F).
    pub lost: Vec<f64>,
    /// Arc bridged across gaps (W × F).
    pub bridged_px: Vec<f64>,
    /// Curvature in 1/m (W × F), with a pixel size.
    pub curvature_per_m: Option<Vec<f64>>,
    /// Base torque (W × F), with a whisker.
    pub torque_nm: Option<Vec<f64>>,
    /// The pixel size (m), when known.
    pub pixel_size_m: Option<f64>,
    /// The arc the curvature stands for (pixels from the base), when recorded.
    pub curvature_arc_px: Option<f64>,
}

impl TracedCurves {
    /// The schema's arrays of `rows` (one per frame, each one [`Traced`] per whisker, in the order
    /// of `packing.base_px`): points padded with NaN to the longest curve, per-whisker values
    /// whisker-major, κ in 1/m with a pixel size, and the torque EI(s)·(κ − κ_ref) with a factor.
    pub fn from_rows(rows: &[Vec<Traced>], packing: Packing<'_>) -> TracedCurves {
        let nw = packing.base_px.len();
        let nf = rows.len();
        let points = rows.iter().flatten().map(|t| t.x.len()).max().unwrap_or(0);
        let mut x_px = vec![f64::NAN; nw * nf * points];
        let mut y_px = vec![f64::NAN; nw * nf * points];
        for (j, row) in rows.iter().enumerate() {
            for (k, t) in row.iter().enumerate().take(nw) {
                let o = (k * nf + j) * points;
                x_px[o..o + t.x.len()].copy_from_slice(&t.x);
                y_px[o..o + t.y.len()].copy_from_slice(&t.y);
            }
        }
        let per = |f: &dyn Fn(&Traced) -> f64| -> Vec<f64> {
            let mut v = vec![f64::NAN; nw * nf];
            for (j, row) in rows.iter().enumerate() {
                for (k, t) in row.iter().enumerate().take(nw) {
                    v[k * nf + j] = f(t);
                }
            }
            v
        };
        let curv = per(&|t| t.curvature_per_px);
        let curvature_per_m = packing
            .pixel_size_m
            .map(|p| curv.iter().map(|c| c / p).collect());
        let torque_nm = packing.torque.map(|(t, kappa_ref)| {
            (0..nw * nf)
                .map(|i| t.torque_nm(curv[i], kappa_ref[i / nf.max(1)]))
                .collect()
        });
        TracedCurves {
            whiskers: nw,
            frame: packing.frame,
            time_s: packing.time_s,
            points,
            arc_px: (0..points).map(|i| i as f64 * packing.spacing_px).collect(),
            x_px,
            y_px,
            base_px: packing.base_px,
            length_px: per(&|t| t.length_px),
            angle_deg: per(&|t| t.angle_deg),
            curvature_per_px: curv,
            lost: per(&|t| if t.lost { 1.0 } else { 0.0 }),
            bridged_px: per(&|t| t.bridged_px),
            curvature_per_m,
            torque_nm,
            pixel_size_m: packing.pixel_size_m,
            curvature_arc_px: packing.curvature_arc_px,
        }
    }

    /// F.
    pub fn frames(&self) -> usize {
        self.frame.len()
    }

    /// The F values of whisker `k` of a W × F array.
    pub fn row<'a>(&self, values: &'a [f64], k: usize) -> &'a [f64] {
        let f = self.frames();
        &values[k * f..(k + 1) * f]
    }
}

/// The arrays of the schema for `t`, in the order `vibrissa trace` writes them.
pub fn traced_arrays(t: &TracedCurves) -> Vec<NamedArray> {
    let (w, f, p) = (t.whiskers, t.frames(), t.points);
    let arr = |name: &str, shape: Vec<usize>, data: Vec<f64>| NamedArray {
        name: name.into(),
        shape,
        data,
    };
    let mut out = vec![
        arr("x_px", vec![w, f, p], t.x_px.clone()),
        arr("y_px", vec![w, f, p], t.y_px.clone()),
        arr("arc_px", vec![p], t.arc_px.clone()),
        arr(
            "base_px",
            vec![w, 2],
            t.base_px.iter().flat_map(|b| *b).collect(),
        ),
        arr("length_px", vec![w, f], t.length_px.clone()),
        arr("angle_deg", vec![w, f], t.angle_deg.clone()),
        arr("curvature_per_px", vec![w, f], t.curvature_per_px.clone()),
        arr("lost", vec![w, f], t.lost.clone()),
        arr("bridged_px", vec![w, f], t.bridged_px.clone()),
        arr("frame", vec![f], t.frame.clone()),
        arr("time_s", vec![f], t.time_s.clone()),
    ];
    if let Some(c) = &t.curvature_per_m {
        out.push(arr("curvature_per_m", vec![w, f], c.clone()));
    }
    if let Some(m) = &t.torque_nm {
        out.push(arr("torque_Nm", vec![w, f], m.clone()));
    }
    if let Some(px) = t.pixel_size_m {
        out.push(arr("pixel_size_m", vec![1], vec![px]));
    }
    if let Some(a) = t.curvature_arc_px {
        out.push(arr("curvature_arc_px", vec![1], vec![a]));
    }
    out
}

/// True when `arrays` are traced curves (a 3-d `x_px`), not the tracked profiles of `vibrissa track`.
pub fn is_traced(arrays: &[NamedArray]) -> bool {
    arrays
        .iter()
        .any(|a| a.name == "x_px" && a.shape.len() == 3)
}

/// Reads traced curves from an NPZ of the schema.
///
/// # Errors
/// [`IoError::Os`] when the file cannot be read, [`IoError::Format`] naming the key that breaks
/// the schema.
pub fn read_traced(path: &Path) -> Result<TracedCurves, IoError> {
    traced_from_arrays(&read_npz(path)?, path)
}

/// Traced curves from the arrays of an NPZ (`origin` names the file in errors).
pub fn traced_from_arrays(arrays: &[NamedArray], origin: &Path) -> Result<TracedCurves, IoError> {
    let bad = |detail: String| IoError::Format {
        path: origin.to_path_buf(),
        detail,
    };
    let x = npz_array(arrays, "x_px", origin)?;
    let [w, f, p] = x.shape[..] else {
        return Err(bad(format!(
            "x_px has shape {:?}, expected whiskers x frames x points (the NPZ of `vibrissa trace`)",
            x.shape
        )));
    };
    let shaped = |name: &str, shape: &[usize]| -> Result<Vec<f64>, IoError> {
        let a = npz_array(arrays, name, origin)?;
        if a.shape != shape {
            return Err(bad(format!(
                "{name} has shape {:?}, expected {shape:?}",
                a.shape
            )));
        }
        Ok(a.data.clone())
    };
    let optional = |name: &str, shape: &[usize]| -> Result<Option<Vec<f64>>, IoError> {
        match arrays.iter().any(|a| a.name == name) {
            true => shaped(name, shape).map(Some),
            false => Ok(None),
        }
    };
    let one =
        |name: &str| -> Result<Option<f64>, IoError> { Ok(optional(name, &[1])?.map(|v| v[0])) };
    let wf = [w, f];
    let base = shaped("base_px", &[w, 2])?;
    Ok(TracedCurves {
        whiskers: w,
        frame: shaped("frame", &[f])?,
        time_s: shaped("time_s", &[f])?,
        points: p,
        arc_px: shaped("arc_px", &[p])?,
        x_px: x.data.clone(),
        y_px: shaped("y_px", &[w, f, p])?,
        base_px: base.chunks_exact(2).map(|c| [c[0], c[1]]).collect(),
        length_px: shaped("length_px", &wf)?,
        angle_deg: shaped("angle_deg", &wf)?,
        curvature_per_px: shaped("curvature_per_px", &wf)?,
        lost: shaped("lost", &wf)?,
        bridged_px: shaped("bridged_px", &wf)?,
        curvature_per_m: optional("curvature_per_m", &wf)?,
        torque_nm: optional("torque_Nm", &wf)?,
        pixel_size_m: one("pixel_size_m")?,
        curvature_arc_px: one("curvature_arc_px")?,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_schema_round_trips_through_its_arrays() {
        let t = TracedCurves {
            whiskers: 2,
            frame: vec![4.0, 5.0, 6.0],
            time_s: vec![f64::NAN; 3],
            points: 2,
            arc_px: vec![0.0, 1.0],
            x_px: (0..12).map(f64::from).collect(),
            y_px: (0..12).map(|v| f64::from(v) * 2.0).collect(),
            base_px: vec![[1.0, 2.0], [f64::NAN, f64::NAN]],
            length_px: vec![1.0; 6],
            angle_deg: vec![10.0; 6],
            curvature_per_px: vec![1e-3, 2e-3, 3e-3, 4e-3, 5e-3, f64::NAN],
            lost: vec![0.0, 0.0, 0.0, 0.0, 0.0, 1.0],
            bridged_px: vec![0.0; 6],
            curvature_per_m: None,
            torque_nm: Some(vec![0.5; 6]),
            pixel_size_m: Some(3e-5),
            curvature_arc_px: Some(30.0),
        };
        let arrays = traced_arrays(&t);
        assert!(is_traced(&arrays));
        let back = traced_from_arrays(&arrays, Path::new("t.npz")).unwrap();
        assert_eq!(back.row(&back.curvature_per_px, 0), &[1e-3, 2e-3, 3e-3]);
        assert_eq!(back.torque_nm, t.torque_nm);
        assert_eq!(
            (back.pixel_size_m, back.curvature_arc_px),
            (Some(3e-5), Some(30.0))
        );
        assert_eq!(back.x_px, t.x_px);
        assert!(back.base_px[1][0].is_nan() && back.curvature_per_m.is_none());
        // A wrong shape is named.
        let mut broken = arrays.clone();
        broken[4].shape = vec![3, 2];
        let e = traced_from_arrays(&broken, Path::new("t.npz")).unwrap_err();
        assert!(e.to_string().contains("length_px has shape"), "{e}");
    }
}
