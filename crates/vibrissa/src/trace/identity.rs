//! Which of a frame's traced segments is which whisker, when the tracker that drew them gives them
//! no lasting identity (Janelia whisk numbers its segments afresh in every frame).
//!
//! A whisker is named by its base point, as for [`super::Tracer`]: in each frame, the segment whose
//! end nearest the base is the closest (within the base's largest distance) is that whisker, oriented
//! from that end. Each segment is one whisker at most: the (base, segment) pairs are taken in order of
//! increasing distance, a pair whose base or segment is already matched being skipped. A whisker is
//! named instead by a label when the tracker classified its segments (whisk's `classify` writes the
//! identity in the measurements' `state`, ≥ 0 for a whisker); the segment is then oriented from the
//! end nearest its follicle, if the tracker gave one. A whisker without a segment, or whose label two
//! segments carry, is missing in that frame: None, never the nearest other segment.

/// One segment of a frame: its points as the tracker stored them, and what the tracker said of it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Candidate<'a> {
    /// Columns (pixels), in the tracker's order.
    pub x: &'a [f64],
    /// Rows (pixels).
    pub y: &'a [f64],
    /// The tracker's identity of the segment (whisk's `state` after `classify`), if any.
    pub label: Option<i64>,
    /// The tracker's follicle end (pixels), if any.
    pub follicle: Option<[f64; 2]>,
}

/// How a whisker is recognised in every frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Identity {
    /// The segment with an end nearest (x, y), within `max_distance_px`.
    Base {
        /// Column of the base (pixels).
        x: f64,
        /// Row of the base (pixels).
        y: f64,
        /// Largest distance from the base to the segment's end (pixels).
        max_distance_px: f64,
    },
    /// The one segment carrying this label.
    Label(i64),
}

/// The segment found for a whisker in one frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Assignment {
    /// Index of the segment among the frame's candidates.
    pub candidate: usize,
    /// The whisker runs from the segment's last point (its points are to be read backwards).
    pub reversed: bool,
    /// Distance from the base (or the follicle, for a label) to the segment's first point after
    /// orientation (pixels); NaN for a label without a follicle.
    pub distance_px: f64,
}

impl Assignment {
    /// The segment's points oriented from the whisker's base.
    pub fn points(&self, c: &Candidate<'_>) -> (Vec<f64>, Vec<f64>) {
        let (mut x, mut y) = (c.x.to_vec(), c.y.to_vec());
        if self.reversed {
            x.reverse();
            y.reverse();
        }
        (x, y)
    }
}

/// The nearer end of `c` to (px, py): (distance, whether it is the last point). None for an empty
/// segment.
fn nearer_end(c: &Candidate<'_>, px: f64, py: f64) -> Option<(f64, bool)> {
    let n = c.x.len().min(c.y.len());
    if n == 0 {
        return None;
    }
    let d0 = (c.x[0] - px).hypot(c.y[0] - py);
    let d1 = (c.x[n - 1] - px).hypot(c.y[n - 1] - py);
    if !(d0.is_finite() || d1.is_finite()) {
        return None;
    }
    // The first end on a tie, and whichever is finite.
    Some(if d1 < d0 || d0.is_nan() {
        (d1, true)
    } else {
        (d0, false)
    })
}

/// The segment of each whisker in one frame (None: missing in that frame), by the rule of the
/// module: labels first, then bases in order of increasing distance, each segment used once.
///
/// ```
/// use vibrissa::trace::{assign, Candidate, Identity};
/// let (ax, ay) = ([50.0, 30.0, 10.0], [40.0, 40.0, 40.0]); // drawn tip first
/// let (bx, by) = ([12.0, 30.0], [80.0, 90.0]);
/// let frame = [
///     Candidate { x: &ax, y: &ay, label: None, follicle: None },
///     Candidate { x: &bx, y: &by, label: None, follicle: None },
/// ];
/// let near = Identity::Base { x: 11.0, y: 41.0, max_distance_px: 5.0 };
/// let far = Identity::Base { x: 200.0, y: 10.0, max_distance_px: 5.0 };
/// let found = assign(&frame, &[near, far]);
/// assert_eq!(found[0].unwrap().candidate, 0);
/// assert!(found[0].unwrap().reversed);
/// assert!(found[1].is_none());
/// ```
pub fn assign(candidates: &[Candidate<'_>], identities: &[Identity]) -> Vec<Option<Assignment>> {
    let mut out: Vec<Option<Assignment>> = vec![None; identities.len()];
    let mut used = vec![false; candidates.len()];
    for (k, id) in identities.iter().enumerate() {
        let Identity::Label(label) = *id else {
            continue;
        };
        let mut with: Vec<usize> = (0..candidates.len())
            .filter(|&j| candidates[j].label == Some(label))
            .collect();
        if with.len() != 1 {
            continue;
        }
        let j = with.remove(0);
        let c = &candidates[j];
        let (distance_px, reversed) = match c.follicle {
            Some([fx, fy]) => nearer_end(c, fx, fy).unwrap_or((f64::NAN, false)),
            None => (f64::NAN, false),
        };
        if c.x.is_empty() {
            continue;
        }
        used[j] = true;
        out[k] = Some(Assignment {
            candidate: j,
            reversed,
            distance_px,
        });
    }
    let mut pairs: Vec<(f64, usize, usize, bool)> = Vec::new();
    for (k, id) in identities.iter().enumerate() {
        let Identity::Base {
            x,
            y,
            max_distance_px,
        } = *id
        else {
            continue;
        };
        for (j, c) in candidates.iter().enumerate() {
            if used[j] {
                continue;
            }
            if let Some((d, reversed)) = nearer_end(c, x, y)
                && d <= max_distance_px
            {
                pairs.push((d, k, j, reversed));
            }
        }
    }
    pairs.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)).then(a.2.cmp(&b.2)));
    for (d, k, j, reversed) in pairs {
        if out[k].is_some() || used[j] {
            continue;
        }
        used[j] = true;
        out[k] = Some(Assignment {
            candidate: j,
            reversed,
            distance_px: d,
        });
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn cand<'a>(x: &'a [f64], y: &'a [f64]) -> Candidate<'a> {
        Candidate {
            x,
            y,
            label: None,
            follicle: None,
        }
    }

    #[test]
    fn each_segment_is_one_whisker_at_most() {
        // Two bases near the same end: the nearer base takes it, the other one its own segment.
        let (ax, ay) = ([10.0, 60.0], [10.0, 10.0]);
        let (bx, by) = ([10.0, 60.0], [20.0, 30.0]);
        let frame = [cand(&ax, &ay), cand(&bx, &by)];
        let b = |x, y| Identity::Base {
            x,
            y,
            max_distance_px: 15.0,
        };
        let found = assign(&frame, &[b(10.0, 14.0), b(10.0, 11.0)]);
        assert_eq!(found[1].unwrap().candidate, 0);
        assert_eq!(found[0].unwrap().candidate, 1);
        assert!((found[0].unwrap().distance_px - 6.0).abs() < 1e-12);
        // Only one segment: the farther base is missing rather than given the taken one.
        let found = assign(&frame[..1], &[b(10.0, 14.0), b(10.0, 11.0)]);
        assert!(found[0].is_none());
        assert_eq!(found[1].unwrap().candidate, 0);
    }

    #[test]
    fn labels_select_and_orient_by_the_follicle() {
        let (ax, ay) = ([90.0, 50.0, 10.0], [5.0, 5.0, 5.0]);
        let (bx, by) = ([10.0, 90.0], [50.0, 50.0]);
        let frame = [
            Candidate {
                x: &ax,
                y: &ay,
                label: Some(2),
                follicle: Some([10.0, 5.0]),
            },
            Candidate {
                x: &bx,
                y: &by,
                label: Some(-1),
                follicle: Some([10.0, 50.0]),
            },
        ];
        let found = assign(&frame, &[Identity::Label(2), Identity::Label(0)]);
        let a = found[0].unwrap();
        assert_eq!((a.candidate, a.reversed), (0, true));
        assert_eq!(a.points(&frame[0]).0, vec![10.0, 50.0, 90.0]);
        assert!(found[1].is_none());
        // A label carried twice is ambiguous: missing.
        let twice = [frame[0], frame[0]];
        assert!(assign(&twice, &[Identity::Label(2)])[0].is_none());
    }
}
