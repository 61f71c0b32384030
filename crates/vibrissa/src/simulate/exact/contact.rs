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

use super::chain::Kinematics;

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

/// The part of the gap's acceleration that does not depend on θ̈, for the gap measured from the
/// line of segment `c` ([`foot_on_segment`]), g = n_c·(P − r_{c−1}): g̈ = G·θ̈ + q at the
/// kinematics `kin` (θ, with `omega` = θ̇), the pole at `p` moving at `p_velocity` with no
/// acceleration (fixed, or at a constant velocity). Differentiating twice, with ṅ_c = −θ̇_c e_c,
/// ė_c = θ̇_c n_c and r̈_{c−1} = Σ_{i<c} h(θ̈ᵢnᵢ − θ̇ᵢ²eᵢ):
/// q = −θ̇_c² g − 2θ̇_c e_c·(Ṗ − ṙ_{c−1}) + h Σ_{i<c} θ̇ᵢ² n_c·eᵢ.
/// For a foot at a node (its gap along the corner's mean normal) this is its segment's line, the
/// corner's kink left out.
pub(super) fn gap_velocity_term(
    p: [f64; 2],
    p_velocity: [f64; 2],
    kin: &Kinematics,
    omega: &[f64],
    h: f64,
    c: usize,
) -> f64 {
    let (start, start_velocity) = if c == 0 {
        ([0.0, 0.0], [0.0, 0.0])
    } else {
        (kin.pos[c - 1], kin.vel[c - 1])
    };
    let (e, n) = ([kin.cos[c], kin.sin[c]], kin.normal(c));
    let w = omega[c];
    let gap = n[0] * (p[0] - start[0]) + n[1] * (p[1] - start[1]);
    let slide =
        e[0] * (p_velocity[0] - start_velocity[0]) + e[1] * (p_velocity[1] - start_velocity[1]);
    let centripetal: f64 = (0..c)
        .map(|i| omega[i].powi(2) * (n[0] * kin.cos[i] + n[1] * kin.sin[i]))
        .sum();
    -w * w * gap - 2.0 * w * slide + h * centripetal
}

#[cfg(test)]
mod tests {
    use super::*;

    /// g̈ = G·θ̈ + q against the second difference of the gap along a motion
    /// θ(τ) = θ + θ̇τ + θ̈τ²/2 of a bent chain, the pole moving at a constant velocity: G from its
    /// definition (∂g/∂θᵢ = −h n_c·nᵢ before segment c, −t h on it).
    #[test]
    fn the_gap_acceleration_is_its_second_difference() {
        let (n, h) = (9usize, 0.01);
        let theta0: Vec<f64> = (0..n)
            .map(|i| 0.3 * (i as f64 * 0.7).sin() + 0.05 * i as f64)
            .collect();
        let omega: Vec<f64> = (0..n).map(|i| 2.0 * (1.0 + i as f64 * 1.3).cos()).collect();
        let alpha: Vec<f64> = (0..n).map(|i| 40.0 * (0.4 * i as f64).sin()).collect();
        let kin_at = |tau: f64| {
            let th: Vec<f64> = (0..n)
                .map(|i| theta0[i] + omega[i] * tau + 0.5 * alpha[i] * tau * tau)
                .collect();
            let mut k = Kinematics {
                cos: vec![0.0; n],
                sin: vec![0.0; n],
                pos: vec![[0.0; 2]; n],
                vel: vec![[0.0; 2]; n],
                acc: vec![[0.0; 2]; n],
            };
            k.update(h, &th, &vec![0.0; n], &vec![0.0; n]);
            k
        };
        let k0 = kin_at(0.0);
        let zero = vec![0.0; n];
        let mut kv = k0.clone();
        kv.update(h, &theta0, &omega, &zero);
        for c in [0usize, 3, 8] {
            // A pole a little off the middle of segment c, moving.
            let s0 = if c == 0 { [0.0, 0.0] } else { k0.pos[c - 1] };
            let p0 = [
                s0[0] + 0.4 * h * k0.cos[c] - 0.002 * k0.sin[c],
                s0[1] + 0.4 * h * k0.sin[c] + 0.002 * k0.cos[c],
            ];
            let pv = [0.03, -0.05];
            let gap = |tau: f64| {
                let k = kin_at(tau);
                let p = [p0[0] + pv[0] * tau, p0[1] + pv[1] * tau];
                foot_on_segment(p, &k.pos, &k.cos, &k.sin, h, c).gap
            };
            let d = 1e-4;
            let fd = (gap(d) - 2.0 * gap(0.0) + gap(-d)) / (d * d);
            let f = foot_on_segment(p0, &k0.pos, &k0.cos, &k0.sin, h, c);
            let g_dot_alpha: f64 = (0..=c)
                .map(|i| {
                    let weight = if i < c { 1.0 } else { f.t };
                    let ni = k0.normal(i);
                    -h * weight * (ni[0] * f.normal[0] + ni[1] * f.normal[1]) * alpha[i]
                })
                .sum();
            let q = gap_velocity_term(p0, pv, &kv, &omega, h, c);
            let ours = g_dot_alpha + q;
            assert!(
                q.abs() > 1e-3 * fd.abs().max(1e-9),
                "c {c}: a velocity term to test ({q})"
            );
            assert!(
                (ours - fd).abs() < 1e-6 * fd.abs().max(1e-3),
                "c {c}: {ours} against {fd}"
            );
        }
    }
}
