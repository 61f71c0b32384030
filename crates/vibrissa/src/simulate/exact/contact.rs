//! Frictionless point objects (poles) against the deformed chain: where a pole meets the whisker
//! and how far it is from it.
//!
//! The pole at P is matched to the segment whose foot point r_c + t·h·e_c (t ∈ [0, 1]) is nearest;
//! when the pole lies in the wedge of a convex node (no foot point inside any segment) the foot is
//! that node. The signed gap along the foot's normal is g = ν·(P − foot); the pole stands on side
//! `s` (+1 ahead of the whisker in protraction, on the +n side), and penetrates by δ = −s·g. A held
//! contact keeps g = 0 and pushes along −s·ν (the runner's Lagrange multiplier); since the gap is
//! measured at the nearest point, the contact point slides freely (no friction).
//!
//! The side of a pole is kept while its foot lies on the whisker and updated when it does not
//! (the whisker has slipped off the pole past its tip, or not yet reached it): a pole is never
//! pulled through the whisker.

/// Where a pole stands relative to the chain: the nearest point of the polyline (the foot), inside
/// a segment or at a node.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct Foot {
    /// Segment of the foot point (for a node: the segment that ends there).
    pub segment: usize,
    /// Fraction t ∈ [0, 1] along it.
    pub t: f64,
    /// The unit normal ν along which the gap is measured and the pole pushes: the segment's normal
    /// n_c inside a segment; at a node, the mean of its two segments' normals.
    pub normal: [f64; 2],
    /// Signed gap ν·(P − foot) (m).
    pub gap: f64,
    /// Whether the foot lies on the whisker (false beyond its tip or behind its base).
    pub on_whisker: bool,
}

/// The foot of the pole `p` on the chain: `pos` the node positions (end of each segment), `cos`,
/// `sin` the segment directions, `h` the segment length. A pole that projects inside a segment
/// has its foot there (the nearest such segment); one in the wedge outside a convex node (it
/// projects beyond the end of one segment and before the start of the next) has its foot at the
/// node, the gap measured along the node's mean normal. The gap is continuous where it vanishes
/// (at a node, every candidate's gap is 0 for a pole on it), which is where the contact holds it.
pub(super) fn foot(p: [f64; 2], pos: &[[f64; 2]], cos: &[f64], sin: &[f64], h: f64) -> Foot {
    let n = pos.len();
    let start = |c: usize| if c == 0 { [0.0, 0.0] } else { pos[c - 1] };
    let mut best: Option<(f64, Foot)> = None;
    let mut consider = |dist2: f64, f: Foot| {
        if best.is_none_or(|(b, _)| dist2 < b) {
            best = Some((dist2, f));
        }
    };
    for c in 0..n {
        let s0 = start(c);
        let d = [p[0] - s0[0], p[1] - s0[1]];
        let along = (d[0] * cos[c] + d[1] * sin[c]) / h;
        let normal = [-sin[c], cos[c]];
        let gap = d[0] * normal[0] + d[1] * normal[1];
        if (0.0..=1.0).contains(&along) {
            consider(
                gap * gap,
                Foot {
                    segment: c,
                    t: along,
                    normal,
                    gap,
                    on_whisker: true,
                },
            );
        } else if c == 0 && along < 0.0 || c == n - 1 && along > 1.0 {
            // Behind the base or beyond the tip: off the whisker.
            let end = if along < 0.0 { 0.0 } else { 1.0 };
            let off = (along - end) * h;
            consider(
                gap * gap + off * off,
                Foot {
                    segment: c,
                    t: end,
                    normal,
                    gap,
                    on_whisker: false,
                },
            );
        }
        if c + 1 < n {
            // The node at the end of segment c, when the pole lies in its convex wedge.
            let v = pos[c];
            let d = [p[0] - v[0], p[1] - v[1]];
            let beyond = d[0] * cos[c] + d[1] * sin[c] > 0.0;
            let before = d[0] * cos[c + 1] + d[1] * sin[c + 1] < 0.0;
            if beyond && before {
                let mean = [-sin[c] - sin[c + 1], cos[c] + cos[c + 1]];
                let m = mean[0].hypot(mean[1]);
                let normal = [mean[0] / m, mean[1] / m];
                consider(
                    d[0] * d[0] + d[1] * d[1],
                    Foot {
                        segment: c,
                        t: 1.0,
                        normal,
                        gap: d[0] * normal[0] + d[1] * normal[1],
                        on_whisker: true,
                    },
                );
            }
        }
    }
    best.expect("a chain has segments").1
}

/// The foot of the pole `p` on the line of segment `c`, t not clamped to [0, 1]: the gap is then a
/// smooth function of the configuration, which Newton's iteration needs where the nearest point
/// alternates between a node and the next segment (the runner's `LOCK_AFTER`).
pub(super) fn foot_on_segment(
    p: [f64; 2],
    pos: &[[f64; 2]],
    cos: &[f64],
    sin: &[f64],
    h: f64,
    c: usize,
) -> Foot {
    let s0 = if c == 0 { [0.0, 0.0] } else { pos[c - 1] };
    let d = [p[0] - s0[0], p[1] - s0[1]];
    let normal = [-sin[c], cos[c]];
    Foot {
        segment: c,
        t: (d[0] * cos[c] + d[1] * sin[c]) / h,
        normal,
        gap: d[0] * normal[0] + d[1] * normal[1],
        on_whisker: true,
    }
}
