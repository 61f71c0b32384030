//! Which whisker of frame k is which whisker of frame k − 1, for whiskers found afresh in every
//! frame ([`super::pad`]): an optimal order-preserving assignment between the whiskers known so far
//! and the detections of the frame, both in order along the seed line.
//!
//! Why not the Hungarian algorithm: the whiskers of one pad keep their order along the seed line (at
//! the seed line, near the face, neighbours do not pass through each other), and an assignment that
//! keeps the order of two sorted lists, with whiskers on either side left unmatched, is a
//! shortest path through the n × m grid of the two lists (the dynamic program of sequence alignment,
//! [`order_matching`], O(n·m)), exact for that constraint; the Hungarian algorithm minimises the
//! same cost over all permutations, of which the order-preserving ones are a tiny part, and would
//! have to be told about the order by penalties.
//!
//! The cost of a pair is the distance between the two curves once the motion common to the whole
//! pad is taken out: a pad that moves as a whole by more than the neighbours' spacing (a head that
//! shifts, a whisking bout at a low frame rate) moves every whisker alike. It is found in two passes:
//! 1. every pair's displacement along the seed line δu and turn δθ at the crossing is a candidate
//!    common motion (δu within `max_pad_motion_px`, δθ within `max_pad_turn_deg`); under each, the
//!    pairs cost the RMS distance, over the arc ℓ = `match_arc_px` beyond the crossing, between the
//!    two curves' tangent lines, a = (δu_ij − δu)·sin φ across and b = δθ_ij − δθ in turn:
//!    √(a² + a·b·ℓ + b²ℓ²/3). To the total of each candidate's order-preserving assignment is added
//!    the same distance between the candidate and the pad's motion of the frame before (a = δu −
//!    δu′, b = δθ − δθ′, at most the gate): a pad whose motion changes costs as one whisker crossing
//!    the line at right angles moving so, and a pad that kept moving is expected to move on. The
//!    least total is kept, and the common motion becomes the median δu and δθ of its pairs. The
//!    first transition has no motion before it: there every candidate within one gate of the best
//!    is carried one frame ahead ([`Linker::link_ahead`]), and the one whose two transitions cost
//!    least together is kept;
//! 2. under that motion, each pair costs the RMS distance from the detection's points (every 2 px
//!    within ℓ of the crossing, on both sides) to the known curve moved by it (shifted along the seed
//!    line by δu, turned about its crossing by δθ) and continued straight beyond its ends (where it
//!    was not traced, its faint tip say), and the final assignment is made on that cost.
//!
//! A pair is allowed only within the gate `max_motion_px` (the largest motion of a whisker relative
//! to the pad between two frames); a whisker left unmatched costs the gate, so that any allowed pair
//! is better than two unmatched whiskers. A known whisker without a match is lost in that frame
//! (NaN, flagged) and keeps its last curve, which the next frames' assignments compare with, so that
//! it is found again when it comes back; a detection without a match is a new whisker.

use super::follow::Curve;
use super::pad::{Detection, SeedLine};
use crate::error::{Error, Result};
use crate::numeric::angle::wrap;

/// How detections are linked from frame to frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LinkOptions {
    /// The gate: the largest motion of a whisker relative to the pad between two frames, as the RMS
    /// distance between its curves near the seed line (pixels); default 15.
    pub max_motion_px: f64,
    /// The largest motion of the whole pad along the seed line between two frames (pixels);
    /// default 30.
    pub max_pad_motion_px: f64,
    /// The largest turn of the whole pad between two frames (degrees); default 30.
    pub max_pad_turn_deg: f64,
    /// Arc on each side of the crossing over which curves are compared (pixels); default 30.
    pub match_arc_px: f64,
}

impl Default for LinkOptions {
    fn default() -> Self {
        LinkOptions {
            max_motion_px: 15.0,
            max_pad_motion_px: 30.0,
            max_pad_turn_deg: 30.0,
            match_arc_px: 30.0,
        }
    }
}

impl LinkOptions {
    pub(crate) fn check(&self) -> Result<()> {
        let within = |name: &str, v: f64, hi: f64, unit: &str| {
            if v.is_finite() && v > 0.0 && v <= hi {
                Ok(())
            } else {
                Err(Error::invalid(name, v, format!("in (0, {hi}] {unit}")))
            }
        };
        within("max motion", self.max_motion_px, 1000.0, "px")?;
        within("max pad motion", self.max_pad_motion_px, 1000.0, "px")?;
        within("max pad turn", self.max_pad_turn_deg, 180.0, "degrees")?;
        within("match arc", self.match_arc_px, 1000.0, "px")
    }
}

/// The order-preserving assignment of least cost between two ordered lists of `n` and `m` items:
/// pairs (i, j) with i and j increasing together, each item in one pair at most, `cost(i, j)` the
/// cost of a pair (None: not allowed) and `unmatched` the cost of each item left out. Returns the
/// partner in the second list of each item of the first (None: unmatched) and the total cost. Ties
/// go to leaving the first list's item out, then the second's, then the pair, scanned from the end:
/// the result depends on the costs alone.
///
/// ```
/// use vibrissa::trace::link::order_matching;
/// // 0 ↔ 1 and 1 ↔ 2 cost 0; every other pair 5; leaving an item out costs 1.
/// let (m, total) = order_matching(2, 3, |i, j| Some(if j == i + 1 { 0.0 } else { 5.0 }), 1.0);
/// assert_eq!(m, vec![Some(1), Some(2)]);
/// assert_eq!(total, 1.0);
/// ```
pub fn order_matching(
    n: usize,
    m: usize,
    cost: impl Fn(usize, usize) -> Option<f64>,
    unmatched: f64,
) -> (Vec<Option<usize>>, f64) {
    let w = m + 1;
    let mut dp = vec![0.0f64; (n + 1) * w];
    for i in 0..=n {
        for j in 0..=m {
            if i == 0 && j == 0 {
                continue;
            }
            let mut best = f64::INFINITY;
            if i > 0 {
                best = best.min(dp[(i - 1) * w + j] + unmatched);
            }
            if j > 0 {
                best = best.min(dp[i * w + j - 1] + unmatched);
            }
            if i > 0
                && j > 0
                && let Some(c) = cost(i - 1, j - 1)
            {
                best = best.min(dp[(i - 1) * w + j - 1] + c);
            }
            dp[i * w + j] = best;
        }
    }
    let mut out = vec![None; n];
    let (mut i, mut j) = (n, m);
    while i > 0 || j > 0 {
        let here = dp[i * w + j];
        if i > 0 && dp[(i - 1) * w + j] + unmatched == here {
            i -= 1;
        } else if j > 0 && dp[i * w + j - 1] + unmatched == here {
            j -= 1;
        } else {
            out[i - 1] = Some(j - 1);
            i -= 1;
            j -= 1;
        }
    }
    (out, dp[n * w + m])
}

/// What is kept of a whisker between frames: where it crossed the seed line and its curve near the
/// crossing, as last seen.
#[derive(Debug, Clone, PartialEq)]
struct Known {
    u: f64,
    theta: f64,
    /// The crossing point.
    cx: f64,
    cy: f64,
    /// Its points within the compared arc of the crossing.
    x: Vec<f64>,
    y: Vec<f64>,
}

/// The RMS distance, over the arc `ell` from a crossing, between a straight line and the same line
/// moved by `a` across it and turned by `b` (radians) about the crossing: √(a² + a·b·ℓ + b²ℓ²/3).
fn tangent_distance(a: f64, b: f64, ell: f64) -> f64 {
    (a * a + a * b * ell + b * b * ell * ell / 3.0)
        .max(0.0)
        .sqrt()
}

/// The points of `c` within `arc` (pixels of arc) of point `k`.
fn window(c: &Curve, k: usize, arc: f64) -> (Vec<f64>, Vec<f64>) {
    let (mut lo, mut hi) = (k, k);
    let mut s = 0.0;
    while lo > 0 && s < arc {
        s += (c.x[lo] - c.x[lo - 1]).hypot(c.y[lo] - c.y[lo - 1]);
        lo -= 1;
    }
    s = 0.0;
    while hi + 1 < c.x.len() && s < arc {
        s += (c.x[hi + 1] - c.x[hi]).hypot(c.y[hi + 1] - c.y[hi]);
        hi += 1;
    }
    (c.x[lo..=hi].to_vec(), c.y[lo..=hi].to_vec())
}

/// Distance from (px, py) to the polyline (x, y) continued beyond both ends along its end
/// segments: where a whisker was not traced (its faint tip, say), the straight continuation of its
/// curve is the best guess of where it lies.
fn to_polyline(x: &[f64], y: &[f64], px: f64, py: f64) -> f64 {
    if x.len() == 1 {
        return (px - x[0]).hypot(py - y[0]);
    }
    let last = x.len() - 2;
    let mut best = f64::INFINITY;
    for k in 0..=last {
        let (dx, dy) = (x[k + 1] - x[k], y[k + 1] - y[k]);
        let l2 = dx * dx + dy * dy;
        let raw = if l2 > 0.0 {
            ((px - x[k]) * dx + (py - y[k]) * dy) / l2
        } else {
            0.0
        };
        let lo = if k == 0 { f64::NEG_INFINITY } else { 0.0 };
        let hi = if k == last { f64::INFINITY } else { 1.0 };
        let t = raw.clamp(lo, hi);
        best = best.min((px - x[k] - t * dx).hypot(py - y[k] - t * dy));
    }
    best
}

fn median(v: &mut [f64]) -> f64 {
    v.sort_by(f64::total_cmp);
    let n = v.len();
    if n % 2 == 1 {
        v[n / 2]
    } else {
        0.5 * (v[n / 2 - 1] + v[n / 2])
    }
}

/// The whiskers known so far and the assignment of each frame's detections to them.
#[derive(Debug, Clone)]
pub struct Linker {
    options: LinkOptions,
    seed: SeedLine,
    known: Vec<Known>,
    /// The pad's common motion (δu, δθ) found between the last two frames: the prediction of the
    /// next one. None before the second frame (the first transition, which looks one frame ahead
    /// when it can, [`Linker::link_ahead`]); zero after a frame without a pair.
    last_motion: Option<(f64, f64)>,
    /// Frames linked so far.
    frames: usize,
}

impl Linker {
    /// A linker of detections on `seed_line`, knowing no whisker yet.
    pub fn new(seed_line: &[[f64; 2]], options: LinkOptions) -> Result<Self> {
        options.check()?;
        if seed_line.len() < 2 {
            return Err(Error::invalid(
                "seed line",
                format!("{} point(s)", seed_line.len()),
                "at least two points",
            ));
        }
        Ok(Linker {
            options,
            seed: SeedLine::new(seed_line),
            known: Vec::new(),
            last_motion: None,
            frames: 0,
        })
    }

    /// Whiskers known so far (each an identity, numbered in the order they were first seen).
    pub fn known(&self) -> usize {
        self.known.len()
    }

    fn remember(&self, d: &Detection) -> Known {
        let (x, y) = window(&d.curve, d.crossing, self.options.match_arc_px);
        let (cx, cy) = d.crossing_point();
        Known {
            u: d.u,
            theta: d.theta,
            cx,
            cy,
            x,
            y,
        }
    }

    /// The identity of each of `detections` (in order along the seed line): the number of the known
    /// whisker it continues, or a new number for a new whisker (numbers count up from the known
    /// ones). The known whiskers matched take the detections' curves.
    pub fn link(&mut self, detections: &[Detection]) -> Vec<usize> {
        self.link_ahead(detections, None)
    }

    /// As [`Linker::link`], given the detections of the frame after (`next`), which the first
    /// transition uses: with no motion of a frame before to predict from, a regular pad moving by
    /// more than half its spacing is ambiguous between two frames (a shift by one spacing less
    /// pairs as well), but not over three, where the alias makes the pad's motion jump. Each
    /// candidate of the first pass within one gate of the best is carried to the next frame, and
    /// the one whose two transitions cost least together (the second's change of motion included)
    /// is kept. `next` is used only there, from the first frame (with detections) to the second,
    /// so that a caller passing frames in batches of three or more gets the same result with any
    /// batch length; elsewhere, and when the first frame has no detection, the first transition
    /// takes no motion as its prior.
    pub fn link_ahead(
        &mut self,
        detections: &[Detection],
        next: Option<&[Detection]>,
    ) -> Vec<usize> {
        let gate = self.options.max_motion_px;
        let (ki, di) = self.orders(detections);
        let (n, m) = (ki.len(), di.len());
        let assigned = if n == 0 || m == 0 {
            None
        } else {
            match (self.last_motion, next) {
                (None, Some(next)) if self.frames == 1 && !next.is_empty() => {
                    self.look_ahead(&ki, &di, detections, next)
                }
                (prior, _) => self
                    .first_pass(&ki, &di, detections, Some(prior.unwrap_or((0.0, 0.0))))
                    .map(|(_, first)| self.second_pass(&ki, &di, detections, first, gate)),
            }
        };
        let (matching, motion) = assigned.unwrap_or_else(|| (vec![None; n], None));
        self.commit(&ki, &di, detections, matching, motion)
    }

    /// The known whiskers and `detections`, each in order along the seed line.
    fn orders(&self, detections: &[Detection]) -> (Vec<usize>, Vec<usize>) {
        let mut ki: Vec<usize> = (0..self.known.len()).collect();
        ki.sort_by(|&a, &b| self.known[a].u.total_cmp(&self.known[b].u).then(a.cmp(&b)));
        let mut di: Vec<usize> = (0..detections.len()).collect();
        di.sort_by(|&a, &b| detections[a].u.total_cmp(&detections[b].u).then(a.cmp(&b)));
        (ki, di)
    }

    /// The assignment and common motion (pass 2 of the first pass's candidate) whose two
    /// transitions, this one and the next (to `next`), cost least together; None when no
    /// candidate pairs anything.
    #[allow(clippy::type_complexity)]
    fn look_ahead(
        &self,
        ki: &[usize],
        di: &[usize],
        det: &[Detection],
        next: &[Detection],
    ) -> Option<(Vec<Option<usize>>, Option<(f64, f64)>)> {
        let gate = self.options.max_motion_px;
        let tried: Vec<(f64, Vec<Option<usize>>)> = self
            .candidates(ki, di, det, None)
            .into_iter()
            .map(|c| self.under(ki, di, det, c))
            .collect();
        let least = tried.iter().map(|t| t.0).fold(f64::INFINITY, f64::min);
        let mut best: Option<(f64, Vec<Option<usize>>, Option<(f64, f64)>)> = None;
        for (total, mt) in tried {
            if total > least + gate {
                continue;
            }
            let (matching, motion) = self.second_pass(ki, di, det, mt, gate);
            if motion.is_none() {
                continue;
            }
            let mut trial = self.clone();
            trial.commit(ki, di, det, matching.clone(), motion);
            let (nk, nd) = trial.orders(next);
            let after = trial
                .first_pass(&nk, &nd, next, trial.last_motion)
                .map_or(gate * (nk.len() + nd.len()) as f64, |(t, _)| t);
            let both = total + after;
            if best.as_ref().is_none_or(|b| both < b.0) {
                best = Some((both, matching, motion));
            }
        }
        best.map(|(_, matching, motion)| (matching, motion))
    }

    /// Takes the assignment: the known whiskers matched take their detections' curves, the others
    /// move with the pad, and the detections left over are new whiskers. Returns the identities.
    fn commit(
        &mut self,
        ki: &[usize],
        di: &[usize],
        detections: &[Detection],
        matching: Vec<Option<usize>>,
        motion: Option<(f64, f64)>,
    ) -> Vec<usize> {
        let m = di.len();
        self.frames += 1;
        if !ki.is_empty() {
            self.last_motion = Some(motion.unwrap_or((0.0, 0.0)));
        }
        // A whisker not seen moves with the pad, so that it is looked for where the pad took it.
        if let Some((du, dt)) = motion {
            for (a, j) in matching.iter().enumerate() {
                if j.is_none() {
                    self.known[ki[a]] = self.moved(&self.known[ki[a]], du, dt);
                }
            }
        }
        let mut ids = vec![usize::MAX; m];
        for (a, j) in matching.iter().enumerate() {
            if let Some(j) = *j {
                ids[di[j]] = ki[a];
            }
        }
        for (j, id) in ids.iter_mut().enumerate() {
            let k = self.remember(&detections[j]);
            if *id == usize::MAX {
                *id = self.known.len();
                self.known.push(k);
            } else {
                self.known[*id] = k;
            }
        }
        ids
    }

    /// `k` turned by `dt` (radians, counter-clockwise on the screen) about its crossing, then
    /// shifted by `du` along the seed line.
    fn moved(&self, k: &Known, du: f64, dt: f64) -> Known {
        let (_, _, tx, ty) = self.seed.at(k.u);
        let (c, s) = (dt.cos(), dt.sin());
        let (x, y): (Vec<f64>, Vec<f64>) =
            k.x.iter()
                .zip(&k.y)
                .map(|(&x, &y)| {
                    let (dx, dy) = (x - k.cx, -(y - k.cy));
                    let (rx, ry) = (c * dx - s * dy, s * dx + c * dy);
                    (k.cx + rx + du * tx, k.cy - ry + du * ty)
                })
                .unzip();
        Known {
            u: k.u + du,
            theta: wrap(k.theta + dt),
            cx: k.cx + du * tx,
            cy: k.cy + du * ty,
            x,
            y,
        }
    }

    /// δu and δθ of the pair (known whisker `ki[a]`, detection `di[j]`), and sin φ of the crossing
    /// (the whisker against the seed line).
    fn pair(
        &self,
        ki: &[usize],
        di: &[usize],
        det: &[Detection],
        a: usize,
        j: usize,
    ) -> (f64, f64, f64) {
        let (k, d) = (&self.known[ki[a]], &det[di[j]]);
        let (_, _, tx, ty) = self.seed.at(d.u);
        let (ex, ey) = (d.theta.cos(), -d.theta.sin());
        let sin_phi = (ex * ty - ey * tx).abs();
        (d.u - k.u, wrap(d.theta - k.theta), sin_phi)
    }

    /// The candidate common motions of pass 1: every pair's (δu, δθ) within the pad's limits, no
    /// motion, and `prior`; within 0.25 px and 0.25° of one another, one.
    fn candidates(
        &self,
        ki: &[usize],
        di: &[usize],
        det: &[Detection],
        prior: Option<(f64, f64)>,
    ) -> Vec<(f64, f64)> {
        let o = self.options;
        let max_turn = o.max_pad_turn_deg.to_radians();
        let mut candidates = vec![(0.0, 0.0)];
        candidates.extend(prior);
        for a in 0..ki.len() {
            for j in 0..di.len() {
                let (du, dt, _) = self.pair(ki, di, det, a, j);
                if du.abs() <= o.max_pad_motion_px && dt.abs() <= max_turn {
                    candidates.push((du, dt));
                }
            }
        }
        candidates.sort_by(|p, q| p.0.total_cmp(&q.0).then(p.1.total_cmp(&q.1)));
        candidates
            .dedup_by(|p, q| (p.0 - q.0).abs() < 0.25 && (p.1 - q.1).abs() < 0.25f64.to_radians());
        candidates
    }

    /// Pass 1 under the common motion `(du, dt)`: the order-preserving assignment on the tangent
    /// lines' distances, and its total.
    fn under(
        &self,
        ki: &[usize],
        di: &[usize],
        det: &[Detection],
        (du, dt): (f64, f64),
    ) -> (f64, Vec<Option<usize>>) {
        let (gate, ell) = (self.options.max_motion_px, self.options.match_arc_px);
        let cost = |a: usize, j: usize| {
            let (u, t, s) = self.pair(ki, di, det, a, j);
            let c = tangent_distance((u - du) * s, wrap(t - dt), ell);
            (c <= gate).then_some(c)
        };
        let (mt, total) = order_matching(ki.len(), di.len(), cost, gate);
        (total, mt)
    }

    /// Pass 1: the least total over the candidates, a change from `prior` (the pad's motion of the
    /// frame before) costing as one whisker's motion would, and its assignment; None when there is
    /// no candidate. `prior` None: no such cost.
    fn first_pass(
        &self,
        ki: &[usize],
        di: &[usize],
        det: &[Detection],
        prior: Option<(f64, f64)>,
    ) -> Option<(f64, Vec<Option<usize>>)> {
        let (gate, ell) = (self.options.max_motion_px, self.options.match_arc_px);
        let mut best: Option<(f64, Vec<Option<usize>>)> = None;
        for c in self.candidates(ki, di, det, prior) {
            let (total, mt) = self.under(ki, di, det, c);
            // A change of the pad's motion costs as one whisker's motion would (at most the gate).
            // Without it, a pad of whiskers at a regular spacing is ambiguous: a shift by one
            // spacing less pairs each whisker with its neighbour's detection as well, and when one
            // whisker at each end goes undetected (one leaving the line, one entering) as many are
            // left out. That alias won on a rendered whisking pad (8 frames a cycle) and on a real
            // recording standing still (test_video2 of WhiskiWrap, one whisker detected of three):
            // every name passed to a neighbour.
            let change = prior.map_or(0.0, |(pu, pt)| {
                tangent_distance(c.0 - pu, wrap(c.1 - pt), ell).min(gate)
            });
            let total = total + change;
            if best.as_ref().is_none_or(|b| total < b.0) {
                best = Some((total, mt));
            }
        }
        best
    }

    /// Pass 2: the common motion, the median δu and δθ of pass 1's pairs (`first`), and the
    /// assignment on the curves themselves under it; the motion None when `first` has no pair.
    #[allow(clippy::type_complexity)]
    fn second_pass(
        &self,
        ki: &[usize],
        di: &[usize],
        det: &[Detection],
        first: Vec<Option<usize>>,
        gate: f64,
    ) -> (Vec<Option<usize>>, Option<(f64, f64)>) {
        let ell = self.options.match_arc_px;
        let (mut us, mut ts): (Vec<f64>, Vec<f64>) = first
            .iter()
            .enumerate()
            .filter_map(|(a, j)| j.map(|j| self.pair(ki, di, det, a, j)))
            .map(|(u, t, _)| (u, t))
            .unzip();
        if us.is_empty() {
            return (first, None);
        }
        let (du, dt) = (median(&mut us), median(&mut ts));
        let curve_cost = |a: usize, j: usize| {
            let d = &det[di[j]];
            let moved = self.moved(&self.known[ki[a]], du, dt);
            let (mx, my) = (&moved.x, &moved.y);
            let (wx, wy) = window(&d.curve, d.crossing, ell);
            // The known curve is continued straight beyond its ends (`to_polyline`): measured to
            // its end points instead, a whisker traced longer in this frame than in the last (its
            // tip faint there) paid for the arc not seen before, and a short neighbour's
            // detection paired cheaper (the last whiskers of a rendered whisking pad,
            // docs/video.md).
            let mut ss = 0.0;
            let mut count = 0;
            for q in (0..wx.len()).step_by(2) {
                let e = to_polyline(mx, my, wx[q], wy[q]);
                ss += e * e;
                count += 1;
            }
            let rms = (ss / count as f64).sqrt();
            (rms <= gate).then_some(rms)
        };
        (
            order_matching(ki.len(), di.len(), curve_cost, gate).0,
            Some((du, dt)),
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every order-preserving partial matching of 0..n with 0..m, by recursion: the least total.
    fn brute(
        i: usize,
        j: usize,
        n: usize,
        m: usize,
        cost: &dyn Fn(usize, usize) -> Option<f64>,
        unmatched: f64,
    ) -> f64 {
        if i == n || j == m {
            return unmatched * ((n - i) + (m - j)) as f64;
        }
        let mut best = unmatched + brute(i + 1, j, n, m, cost, unmatched);
        best = best.min(unmatched + brute(i, j + 1, n, m, cost, unmatched));
        if let Some(c) = cost(i, j) {
            best = best.min(c + brute(i + 1, j + 1, n, m, cost, unmatched));
        }
        best
    }

    #[test]
    fn order_matching_is_the_least_order_preserving_assignment() {
        // Random costs (some pairs forbidden) on lists of up to 5 × 5: the dynamic program's total
        // equals the least over every order-preserving matching, and its pairs are increasing,
        // allowed, and add up to that total.
        let mut state = 0x2545_f491_4f6c_dd1du64;
        let mut next = || {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            (state >> 11) as f64 / (1u64 << 53) as f64
        };
        for _ in 0..300 {
            let n = (next() * 6.0) as usize;
            let m = (next() * 6.0) as usize;
            let costs: Vec<Option<f64>> = (0..n * m)
                .map(|_| {
                    let v = next() * 3.0;
                    (next() > 0.3).then_some(v)
                })
                .collect();
            let unmatched = next() * 2.0;
            let cost = |i: usize, j: usize| costs[i * m + j];
            let (mt, total) = order_matching(n, m, cost, unmatched);
            let expect = brute(0, 0, n, m, &cost, unmatched);
            assert!((total - expect).abs() < 1e-9, "{total} vs {expect}");
            let pairs: Vec<(usize, usize)> = mt
                .iter()
                .enumerate()
                .filter_map(|(i, j)| j.map(|j| (i, j)))
                .collect();
            assert!(pairs.windows(2).all(|w| w[0].1 < w[1].1));
            let sum: f64 = pairs.iter().map(|&(i, j)| cost(i, j).unwrap()).sum::<f64>()
                + unmatched * ((n - pairs.len()) + (m - pairs.len())) as f64;
            assert!((sum - total).abs() < 1e-9);
        }
    }

    #[test]
    fn a_pad_that_stands_still_is_not_moved_onto_a_neighbour() {
        // Three whiskers along +x crossing the seed line x = 70 at y = 193, 212 and 224 (frame 0 of
        // the WhiskiWrap recording test_video2), then a frame where only the first is detected, where
        // it was, with the default gate (15 px). A shift of the pad by −19 px pairs whisker 1 with that
        // detection at no cost, leaving as many whiskers out as no motion does; the detection is
        // whisker 0's, and the whiskers not seen stay where they were.
        let seed = [[70.0, 140.0], [70.0, 239.0]];
        let mut l = Linker::new(&seed, LinkOptions::default()).unwrap();
        let at = |y: f64| straight(70.0, y, 0.0, 60, 25);
        assert_eq!(l.link(&[at(193.0), at(212.0), at(224.0)]), vec![0, 1, 2]);
        assert_eq!(l.link(&[at(193.0)]), vec![0]);
        assert_eq!(l.link(&[at(193.0), at(224.0)]), vec![0, 2]);
        assert_eq!(l.link(&[at(193.0), at(212.0), at(224.0)]), vec![0, 1, 2]);
        // Moving together by 6 px, the three keep their names.
        assert_eq!(l.link(&[at(187.0), at(206.0), at(218.0)]), vec![0, 1, 2]);
    }

    #[test]
    fn a_regular_pad_moving_by_more_than_half_its_spacing_keeps_its_names() {
        // Ten straight whiskers 7 px apart along the seed line; the pad moves by +1.6 px, then by
        // +4.4 px (more than half the spacing) while the last whisker leaves the line. Shifting by
        // 4.4 − 7 = −2.6 px instead pairs each detection with the next whisker up as well, leaving
        // one out as the true motion does; the motion of the frame before tells them apart.
        let seed = [[60.0, 0.0], [60.0, 200.0]];
        let mut l = Linker::new(&seed, LinkOptions::default()).unwrap();
        let pad = |shift: f64, count: usize| -> Vec<Detection> {
            (0..count)
                .map(|k| straight(60.0, 30.0 + 7.0 * k as f64 + shift, 0.0, 60, 25))
                .collect()
        };
        assert_eq!(l.link(&pad(0.0, 10)), (0..10).collect::<Vec<_>>());
        assert_eq!(l.link(&pad(1.6, 10)), (0..10).collect::<Vec<_>>());
        assert_eq!(l.link(&pad(6.0, 9)), (0..9).collect::<Vec<_>>());
        assert_eq!(l.link(&pad(9.8, 10)), (0..10).collect::<Vec<_>>());
    }

    #[test]
    fn a_first_transition_faster_than_half_the_spacing_keeps_its_names_looking_ahead() {
        // Ten straight whiskers 7 px apart; between frames 0 and 1 the pad moves by +4.4 px (more
        // than half the spacing) while the last whisker leaves the line, then by +3.5 px. Two
        // frames alone cannot tell +4.4 from 4.4 − 7 = −2.6 px (each detection pairs with the next
        // whisker up, one whisker left out either way), and with no motion before, the smaller
        // shift wins. Over three frames the alias makes the motion jump from −2.6 to +3.5 px.
        let seed = [[60.0, 0.0], [60.0, 200.0]];
        let pad = |shift: f64, count: usize| -> Vec<Detection> {
            (0..count)
                .map(|k| straight(60.0, 30.0 + 7.0 * k as f64 + shift, 0.0, 60, 25))
                .collect()
        };
        let (f0, f1, f2) = (pad(0.0, 10), pad(4.4, 9), pad(7.9, 9));
        let mut l = Linker::new(&seed, LinkOptions::default()).unwrap();
        assert_eq!(l.link_ahead(&f0, Some(&f1)), (0..10).collect::<Vec<_>>());
        assert_eq!(l.link_ahead(&f1, Some(&f2)), (0..9).collect::<Vec<_>>());
        assert_eq!(l.link_ahead(&f2, None), (0..9).collect::<Vec<_>>());
        // Without the frame after, the first transition takes the alias: every name slides by one.
        let mut blind = Linker::new(&seed, LinkOptions::default()).unwrap();
        blind.link(&f0);
        assert_eq!(blind.link(&f1), (1..10).collect::<Vec<_>>());
    }

    #[test]
    fn a_whisker_traced_longer_than_in_the_frame_before_keeps_its_name() {
        // Ten straight whiskers 7 px apart; the last one traced only 6 px on each side of the seed
        // line in frame 0 (its tip faint). In frame 1 the pad moves by +1 px, the last whisker is
        // traced 25 px and more on each side, and a short new whisker enters 7 px beyond it. Its
        // detection, all beside the last whisker's short curve (7 px away), must not win over the
        // whisker's own detection, which lies on that curve where the two overlap.
        let seed = [[60.0, 0.0], [60.0, 200.0]];
        let mut l = Linker::new(&seed, LinkOptions::default()).unwrap();
        let at = |k: usize, shift: f64, len: usize, crossing: usize| {
            straight(60.0, 30.0 + 7.0 * k as f64 + shift, 0.0, len, crossing)
        };
        let mut f0: Vec<Detection> = (0..9).map(|k| at(k, 0.0, 60, 25)).collect();
        f0.push(at(9, 0.0, 13, 6));
        assert_eq!(l.link(&f0), (0..10).collect::<Vec<_>>());
        let mut f1: Vec<Detection> = (0..10).map(|k| at(k, 1.0, 60, 25)).collect();
        f1.push(at(10, 1.0, 13, 6));
        assert_eq!(l.link(&f1), (0..11).collect::<Vec<_>>());
    }

    fn straight(x0: f64, y0: f64, angle_deg: f64, len: usize, crossing: usize) -> Detection {
        let t = angle_deg.to_radians();
        let (ex, ey) = (t.cos(), -t.sin());
        let k = crossing as f64;
        Detection {
            curve: Curve {
                x: (0..len).map(|i| x0 + (i as f64 - k) * ex).collect(),
                y: (0..len).map(|i| y0 + (i as f64 - k) * ey).collect(),
                theta: vec![t; len],
                bridged: 0,
            },
            crossing,
            u: y0,
            theta: t,
            strength: 1.0,
        }
    }

    #[test]
    fn a_pad_that_moves_by_more_than_its_spacing_keeps_its_identities() {
        // Seven straight whiskers 5 px apart on a vertical seed line (x = 20, u = y), fanned out by
        // 4° each: the whole pad shifts by 12 px along the seed line and turns by 8° between frames.
        // The nearest detection of each whisker is then a neighbour's; the assignment keeps each one.
        let seed = [[20.0, 0.0], [20.0, 200.0]];
        let mut l = Linker::new(&seed, LinkOptions::default()).unwrap();
        let frame = |shift: f64, turn: f64| -> Vec<Detection> {
            (0..7)
                .map(|k| {
                    straight(
                        20.0,
                        60.0 + 5.0 * k as f64 + shift,
                        -12.0 + 4.0 * k as f64 + turn,
                        60,
                        15,
                    )
                })
                .collect()
        };
        assert_eq!(l.link(&frame(0.0, 0.0)), (0..7).collect::<Vec<_>>());
        assert_eq!(l.link(&frame(12.0, 8.0)), (0..7).collect::<Vec<_>>());
        assert_eq!(l.link(&frame(-1.0, -6.0)), (0..7).collect::<Vec<_>>());
        // A whisker missing in a frame is lost there (the others keep their numbers), and found
        // again by the same assignment when it comes back.
        let mut f = frame(4.0, 0.0);
        f.remove(3);
        assert_eq!(l.link(&f), vec![0, 1, 2, 4, 5, 6]);
        assert_eq!(l.link(&frame(10.0, 2.0)), (0..7).collect::<Vec<_>>());
        assert_eq!(l.known(), 7);
        // A detection far from every known whisker is a new one.
        let mut f = frame(10.0, 2.0);
        f.push(straight(20.0, 170.0, 50.0, 60, 15));
        assert_eq!(l.link(&f), (0..8).collect::<Vec<_>>());
    }
}
