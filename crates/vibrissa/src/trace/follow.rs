//! Following one whisker from its base: predict the next centre-line point one step along the
//! tangent (turning by the curvature expected there: the previous frame's at the same arc, else the
//! recent trace's), correct it across the line to the ridge (Newton on n·∇I = 0, `ridge`), and accept
//! it only if it is a line point that continues the curve: the right polarity and enough strength, a
//! Hessian normal within a few degrees of the predicted one, a line rather than a junction (|λ₂| small
//! beside |λ₁|), an offset of a fraction of a pixel from the prediction, and no other line beside it.
//!
//! Crossings: the blurred profile of another whisker pulls the ridge toward it from ~7 px away
//! (measured: 0.2 px at 4.6 px, 1.5 px at the junction, before the other checks refuse anything), so
//! the trace watches the smoothed levels beside the line (3σ + 1, 5σ + 1 and 7σ + 1 px to each side:
//! on a background that varies linearly across the line the middle one is the mean of the others,
//! a neighbour's profile bends them, `crowded`). When a neighbour is seen, the trace coasts on the
//! tangent and curvature of a parabola fitted to its last `fit_span_px`. The line is taken back after
//! `recover_steps` line points in a row, alone, within `recover_reach_px` of the coasted curve and
//! turning by at most `max_recover_turn_deg` from it (direction continuity: a whisker does not turn at
//! a crossing); the bridge is then redrawn as the cubic Hermite curve between the two good points and
//! their tangents. A gap longer than `max_gap_px` ends the trace at the last good point, unless a
//! neighbour was seen in it (a dense pad, a whisker running alongside): then the stretch is traced
//! again from the last good point, with the neighbour's pull.

use super::TraceOptions;
use super::ridge::{Jet, Kernel};
use crate::numeric::angle::wrap;
use crate::track::{Frame, Roi};

/// A followed centre line: ridge points about one step apart from the base, their tangent angles
/// (radians on the screen), and how many of them were bridged.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Curve {
    /// Columns (pixels).
    pub x: Vec<f64>,
    /// Rows (pixels).
    pub y: Vec<f64>,
    /// Tangent angles, counter-clockwise from +x on the screen (rad).
    pub theta: Vec<f64>,
    /// Points drawn across a gap rather than measured.
    pub bridged: usize,
}

/// The tangent angle and curvature at point `g` of a parabola fitted by least squares to the
/// points `g − span ..= g`, in the frame of the tangent at `g` (u = a + b·s + c·s² across it:
/// θ = θ_g + atan b, κ = 2c / (1 + b²)^{3/2}, counter-clockwise positive on the screen).
fn end_fit(c: &Curve, g: usize, span: usize) -> Option<(f64, f64)> {
    if span < 4 || g < span {
        return None;
    }
    let phi = c.theta[g];
    let (cp, sp) = (phi.cos(), phi.sin());
    let (mut m, mut r) = ([[0.0; 3]; 3], [0.0; 3]);
    for i in g - span..=g {
        let (dx, dy) = (c.x[i] - c.x[g], -(c.y[i] - c.y[g]));
        let (s, u) = (dx * cp + dy * sp, -dx * sp + dy * cp);
        let p = [1.0, s, s * s];
        for j in 0..3 {
            for k in 0..3 {
                m[j][k] += p[j] * p[k];
            }
            r[j] += p[j] * u;
        }
    }
    let [_, b, q] = crate::numeric::linear::solve3(m, r)?;
    Some((phi + b.atan(), 2.0 * q / (1.0 + b * b).powf(1.5)))
}

/// Newton's last correction across the line (pixels) before it stops: the point is then within
/// ~10⁻⁴ px of the ridge (after a correction d the error is of order d²·I‴/2I″ across the line,
/// and I‴ ≈ 0 at the centre of a symmetric profile), and the line checks use the jet at most this
/// far from it. 0.02 px rather than 10⁻³ px: most steps stop after the jet at the predicted point
/// and its one correction, without a second jet.
const NEWTON_TOL_PX: f64 = 0.02;

fn unit(theta: f64) -> (f64, f64) {
    (theta.cos(), -theta.sin())
}

/// Left normal on the screen of the tangent at `theta`, in image axes.
fn normal(theta: f64) -> (f64, f64) {
    (-theta.sin(), -theta.cos())
}

/// Why a point was refused.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Step {
    /// A line point: where, its strength.
    Line(f64, f64, f64),
    /// Not a line point here.
    Refused,
    /// The window leaves the region.
    Edge,
}

pub(crate) struct Follower<'a> {
    pub kernel: &'a mut Kernel,
    pub frame: &'a Frame,
    pub roi: &'a Roi,
    /// Pixels no traced point may lie on (a face mask): the trace ends there, as at the region's
    /// edge.
    pub mask: Option<&'a super::Mask>,
    pub opt: &'a TraceOptions,
    /// −1 for a bright whisker (a maximum across it: nᵀHn < 0), +1 for a dark one.
    pub sign: f64,
    /// The last jet evaluated and where (the predicted point is evaluated by the correction and
    /// again by the neighbour check).
    pub memo: Option<(f64, f64, Option<Jet>)>,
    /// Check the contrast of the start point against its surroundings (a base given by a user);
    /// false for a start already found as a line point (a pad's detections, `pad`, where the
    /// neighbours 4–5 px away stand where the surroundings are measured).
    pub check_start: bool,
    /// cos(`opt.max_normal_deg`), the strict check's bound on the Hessian's normal (computed once
    /// rather than at every step).
    min_normal_cos: f64,
}

impl<'a> Follower<'a> {
    /// A follower on `frame` with no jet evaluated yet.
    pub(crate) fn new(
        kernel: &'a mut Kernel,
        frame: &'a Frame,
        roi: &'a Roi,
        mask: Option<&'a super::Mask>,
        opt: &'a TraceOptions,
        sign: f64,
        check_start: bool,
    ) -> Self {
        Follower {
            kernel,
            frame,
            roi,
            mask,
            opt,
            sign,
            memo: None,
            check_start,
            min_normal_cos: opt.max_normal_deg.to_radians().cos(),
        }
    }
}

impl Follower<'_> {
    pub(crate) fn jet(&mut self, x: f64, y: f64) -> Option<Jet> {
        if self.mask.is_some_and(|m| m.covers(x, y)) {
            return None;
        }
        if let Some((mx, my, j)) = self.memo
            && mx == x
            && my == y
        {
            return j;
        }
        let j = self.kernel.jet(self.frame, self.roi, x, y);
        self.memo = Some((x, y, j));
        j
    }

    /// The smoothed level at (x, y) (the `i` of its jet).
    pub(crate) fn level(&mut self, x: f64, y: f64) -> Option<f64> {
        self.kernel.level(self.frame, self.roi, x, y)
    }

    /// Newton across the line from (x, y) along the normal of `theta`, within `reach` px.
    fn correct(&mut self, x: f64, y: f64, theta: f64, reach: f64, strict: bool) -> Step {
        self.correct_along(x, y, normal(theta), reach, strict)
    }

    /// [`Follower::correct`] along the unit normal (nx, ny) (image axes) of the tangent.
    fn correct_along(
        &mut self,
        x: f64,
        y: f64,
        (nx, ny): (f64, f64),
        reach: f64,
        strict: bool,
    ) -> Step {
        let (mut qx, mut qy) = (x, y);
        let mut off = 0.0;
        let mut last = None;
        for _ in 0..5 {
            let Some(j) = self.jet(qx, qy) else {
                return Step::Edge;
            };
            let (d1, d2) = (j.d1(nx, ny), j.d2(nx, ny));
            if self.sign * d2 <= 0.0 {
                return Step::Refused;
            }
            let d = (-d1 / d2).clamp(-0.5, 0.5);
            qx += d * nx;
            qy += d * ny;
            off += d;
            last = Some(j);
            if off.abs() > reach {
                return Step::Refused;
            }
            if d.abs() < NEWTON_TOL_PX {
                break;
            }
        }
        let Some(j) = last else {
            return Step::Refused;
        };
        let (l1, l2, (ex, ey)) = j.eigen();
        let strength = self.sign * j.d2(nx, ny);
        if self.sign * l1 <= 0.0 {
            return Step::Refused;
        }
        if strict {
            let cos = (ex * nx + ey * ny).abs();
            if cos < self.min_normal_cos {
                return Step::Refused;
            }
            if l2.abs() > self.opt.max_anisotropy * l1.abs() {
                return Step::Refused;
            }
        }
        Step::Line(qx, qy, strength)
    }

    /// The line point nearest (x, y) across the normal of `theta`, within `reach` px: (x, y,
    /// strength), or None.
    pub(crate) fn line_point(
        &mut self,
        x: f64,
        y: f64,
        theta: f64,
        reach: f64,
    ) -> Option<(f64, f64, f64)> {
        match self.correct(x, y, theta, reach, false) {
            Step::Line(x, y, s) => Some((x, y, s)),
            _ => None,
        }
    }

    /// The tangent angle at the base: the Hessian's line direction, the orientation nearest `hint`.
    pub fn base_direction(&mut self, x: f64, y: f64, hint: f64) -> Option<f64> {
        let j = self.jet(x, y)?;
        let (_, _, (ex, ey)) = j.eigen();
        // Tangent on the screen ⟂ the normal: image normal (ex, ey) → screen (ex, −ey).
        let t = (-ey).atan2(ex) + std::f64::consts::FRAC_PI_2;
        let d = |a: f64| wrap(a - hint).abs();
        let best = if d(t) <= d(t + std::f64::consts::PI) {
            t
        } else {
            t + std::f64::consts::PI
        };
        Some(best)
    }

    /// Follows the whisker from (x0, y0) leaving at `theta0`; `prev` is the previous frame's curve.
    /// None when no line point is found at the base.
    pub(crate) fn follow(
        &mut self,
        x0: f64,
        y0: f64,
        theta0: f64,
        prev: Option<&Curve>,
    ) -> Option<Curve> {
        let opt = self.opt;
        let h = opt.step_px;
        let (bx, by, s0) = match self.correct(x0, y0, theta0, opt.base_reach_px, false) {
            Step::Line(x, y, s) => (x, y, s),
            _ => return None,
        };
        // The base must stand out of its surroundings: the smoothed level on the line against the
        // mean of the levels 3σ + 1 px to either side.
        if self.check_start && self.contrast(bx, by, theta0)? < opt.min_contrast {
            return None;
        }
        let mut c = Curve {
            x: vec![bx],
            y: vec![by],
            theta: vec![theta0],
            bridged: 0,
        };
        let mut strengths = vec![s0];
        let mut reference = s0;
        let mut theta = theta0;
        let mut kappa = 0.0f64;
        // The bridge in progress: index of the last good point, points since.
        let mut gap_from: Option<usize> = None;
        let mut pending: Vec<(f64, f64)> = Vec::new();
        // A neighbour has lain beside the line for longer than a gap: its pull is tolerated (the
        // points are measured, slightly biased) until the line stands alone again.
        let mut tolerate = false;
        // A neighbour was seen during the gap in progress.
        let mut gap_crowded = false;
        // The last good point from which a crowded gap was traced again (once each).
        let mut retraced: Option<usize> = None;
        // The last neighbour check found the line calm (`crowded`): the next step skips it.
        let mut calm = false;
        // Enough trace behind to coast on before a neighbour may stop the measurement.
        let settle = 2 * opt.chord_steps;
        let max_steps = (opt.max_length_px / h).ceil() as usize;
        let (mut px, mut py) = (bx, by);
        for _ in 0..max_steps {
            // The turn expected over this step (from the previous frame's curve at this arc).
            let i = c.x.len() - 1;
            let turn = match prev {
                Some(p) if i + 1 < p.theta.len() => {
                    let t = p.theta[i + 1] - p.theta[i];
                    wrap(t)
                }
                _ => kappa * h,
            };
            let mid = theta + 0.5 * turn;
            let (tx, ty) = unit(mid);
            let (qx, qy) = (px + h * tx, py + h * ty);
            let pred_theta = theta + turn;
            let pred_normal = normal(pred_theta);
            let reach = if gap_from.is_some() {
                opt.recover_reach_px
            } else {
                opt.max_offset_px
            };
            // Another whisker near the line (a crossing ahead, a neighbour alongside) pulls the
            // ridge toward it long before the junction: coast along the prediction instead. (Before
            // the correction, which starts from the jet at the same point, kept in `memo`.)
            //
            // A neighbour's bump grows over several steps as it comes within the levels' reach
            // (they look 5–12 px out, and a crossing approaches by at most one step's length):
            // after a step whose bumps were under half the threshold the next step takes it as
            // calm and skips the check (six levels, over half the evaluations of a step), unless
            // a gap is being bridged or a neighbour's pull tolerated. A neighbour is then seen one
            // step later at worst, still far outside the ~7 px where its pull starts.
            let skip = calm && gap_from.is_none() && !tolerate;
            let crowded = if c.x.len() > settle && !skip {
                let (crowded, quiet) = self.crowded(qx, qy, pred_normal);
                calm = quiet;
                crowded
            } else {
                calm = false;
                false
            };
            let step = self.correct_along(qx, qy, pred_normal, reach, true);
            gap_crowded = (gap_crowded && gap_from.is_some()) || crowded;
            if !crowded {
                tolerate = false;
            }
            let good = match step {
                Step::Line(_, _, s) => s >= opt.min_strength * reference && (!crowded || tolerate),
                _ => false,
            };
            if let (true, Step::Line(x, y, s), None) = (good, step, gap_from) {
                c.x.push(x);
                c.y.push(y);
                strengths.push(s);
                if strengths.len() <= 5 {
                    reference = strengths.iter().sum::<f64>() / strengths.len() as f64;
                }
                px = x;
                py = y;
            } else {
                if matches!(step, Step::Edge) && gap_from.is_none() {
                    break;
                }
                // Across a gap the trace coasts along the prediction; the line points found
                // meanwhile wait in `pending` until enough of them agree with it.
                c.x.push(qx);
                c.y.push(qy);
                px = qx;
                py = qy;
                match (good, step) {
                    (true, Step::Line(x, y, _)) => pending.push((x, y)),
                    _ => pending.clear(),
                }
            }
            let n = c.x.len() - 1;
            // Tangent: the chord over the last m good steps, advanced to its end by the curvature.
            let m = n.min(opt.chord_steps);
            let chord = (-(c.y[n] - c.y[n - m])).atan2(c.x[n] - c.x[n - m]);
            let chord = theta + wrap(chord - theta);
            if good && gap_from.is_none() {
                if n >= 2 * m && m > 0 {
                    let back = (-(c.y[n - m] - c.y[n - 2 * m])).atan2(c.x[n - m] - c.x[n - 2 * m]);
                    let d = chord - back;
                    let k = wrap(d) / (m as f64 * h);
                    kappa = k.clamp(-opt.max_curvature_per_px, opt.max_curvature_per_px);
                }
                theta = chord + kappa * 0.5 * m as f64 * h;
            } else {
                theta = pred_theta;
            }
            c.theta.push(theta);
            match gap_from {
                None if !good => {
                    gap_from = Some(n - 1);
                    pending.clear();
                    // Coast on the tangent and curvature of a parabola fitted to the last
                    // `fit_span_px` of the trace (the chords' estimate is too noisy to coast on
                    // for tens of pixels), re-predicting this step from the last good point.
                    let span = (opt.fit_span_px / h).round() as usize;
                    if let Some((t, k)) = end_fit(&c, n - 1, span) {
                        kappa = k.clamp(-opt.max_curvature_per_px, opt.max_curvature_per_px);
                        let turn = match prev {
                            Some(p) if n < p.theta.len() => {
                                let t = p.theta[n] - p.theta[n - 1];
                                wrap(t)
                            }
                            _ => kappa * h,
                        };
                        let (tx, ty) = unit(t + 0.5 * turn);
                        let (gx, gy) = (c.x[n - 1], c.y[n - 1]);
                        (px, py) = (gx + h * tx, gy + h * ty);
                        (c.x[n], c.y[n]) = (px, py);
                        theta = t + turn;
                        c.theta[n - 1] = t;
                        c.theta[n] = theta;
                    }
                }
                Some(g) if pending.len() >= opt.recover_steps => {
                    // The line is back if its direction continues the coasting one (a whisker
                    // does not turn at a crossing; a merged or other line does): the chord of the
                    // points found, taken back to the first of them, b, by the curvature.
                    let k = pending.len();
                    let b = n + 1 - k;
                    let ((fx, fy), (lx, ly)) = (pending[0], pending[k - 1]);
                    let ch = (-(ly - fy)).atan2(lx - fx);
                    let ch = c.theta[b] + wrap(ch - c.theta[b]);
                    let half = 0.5 * (k - 1) as f64 * h;
                    let at_b = ch - kappa * half;
                    if (at_b - c.theta[b]).abs() <= opt.max_recover_turn_deg.to_radians() {
                        for (j, &(x, y)) in pending.iter().enumerate() {
                            c.x[b + j] = x;
                            c.y[b + j] = y;
                            c.theta[b + j] = at_b + kappa * j as f64 * h;
                        }
                        (px, py, theta) = (lx, ly, c.theta[n]);
                        self.hermite(&mut c, g, b);
                        c.bridged += b - g - 1;
                        gap_from = None;
                        pending.clear();
                    } else {
                        pending.remove(0);
                    }
                }
                _ => {}
            }
            if let Some(g) = gap_from
                && (n - g) as f64 * h > opt.max_gap_px
            {
                if gap_crowded && retraced != Some(g) {
                    retraced = Some(g);
                    // A neighbour alongside (a dense pad) rather than a crossing: measure beside
                    // it, from the last good point, with its pull.
                    c.x.truncate(g + 1);
                    c.y.truncate(g + 1);
                    c.theta.truncate(g + 1);
                    (px, py, theta) = (c.x[g], c.y[g], c.theta[g]);
                    gap_from = None;
                    tolerate = true;
                    continue;
                }
                c.x.truncate(g + 1);
                c.y.truncate(g + 1);
                c.theta.truncate(g + 1);
                self.extend_to_end(&mut c);
                return Some(c);
            }
            if matches!(step, Step::Edge) {
                break;
            }
        }
        if let Some(g) = gap_from {
            c.x.truncate(g + 1);
            c.y.truncate(g + 1);
            c.theta.truncate(g + 1);
            self.extend_to_end(&mut c);
        }
        Some(c)
    }

    /// Whether another line lies beside the predicted point (x, y), and whether the line is calm
    /// there: no bump over half the threshold (what lets the next step skip the check,
    /// `follow`). Across the unit normal (nx, ny), on each side, the smoothed levels at d₁ = 3σ + 1,
    /// d₂ = 5σ + 1 and d₃ = 7σ + 1 px, out of the line's own blurred profile: on any background
    /// that varies linearly across the line (a gradient, the edge of a vignette or of the face seen
    /// from afar) the middle one is the mean of the other two, while a neighbour's blurred profile
    /// 2–15 px away bends them. Crowded when |I(d₂) − ½(I(d₁) + I(d₃))| exceeds `max_asymmetry` of
    /// the line's contrast over I(±d₁).
    fn crowded(&mut self, x: f64, y: f64, (nx, ny): (f64, f64)) -> (bool, bool) {
        let s = self.kernel.sigma();
        let Some(on) = self.jet(x, y) else {
            return (false, false);
        };
        let at = |d: f64| (x + d * nx, y + d * ny);
        let mut points = [(0.0, 0.0); 6];
        for (k, side) in [1.0, -1.0].into_iter().enumerate() {
            points[3 * k] = at(side * (3.0 * s + 1.0));
            points[3 * k + 1] = at(side * (5.0 * s + 1.0));
            points[3 * k + 2] = at(side * (7.0 * s + 1.0));
        }
        let Some(l) = self.kernel.levels(self.frame, self.roi, points) else {
            return (false, false);
        };
        let bumps = [l[1] - 0.5 * (l[0] + l[2]), l[4] - 0.5 * (l[3] + l[5])];
        let near = [l[0], l[3]];
        // Past the tip (no contrast left) there is nothing to protect: not crowded (nor calm: the
        // check goes on at every step).
        let contrast = -self.sign * (on.i - 0.5 * (near[0] + near[1]));
        if contrast < 0.5 * self.opt.min_contrast {
            return (false, false);
        }
        let bump = bumps[0].abs().max(bumps[1].abs());
        let limit = self.opt.max_asymmetry * contrast;
        (bump > limit, bump <= 0.5 * limit)
    }

    /// The contrast of the line at (x, y) across the normal of `theta`: the smoothed level on it
    /// against the mean of the levels 3σ + 1 px to either side, signed by the polarity.
    fn contrast(&mut self, x: f64, y: f64, theta: f64) -> Option<f64> {
        let (nx, ny) = normal(theta);
        let d = 3.0 * self.kernel.sigma() + 1.0;
        let on = self.level(x, y)?;
        let left = self.level(x + d * nx, y + d * ny)?;
        let right = self.level(x - d * nx, y - d * ny)?;
        Some(-self.sign * (on - 0.5 * (left + right)))
    }

    /// Past the last line point, the whisker's end: where the contrast along the tangent falls to
    /// half its value at the last point (the end of a blurred line is at half its plateau, Φ(0) = ½),
    /// each point corrected across the line, at most 3σ + 4 px further.
    fn extend_to_end(&mut self, c: &mut Curve) {
        let h = self.opt.step_px;
        let n = c.x.len() - 1;
        let (mut px, mut py, theta) = (c.x[n], c.y[n], c.theta[n]);
        // The plateau: the contrast 2σ + 2 px before the last point, out of the end's blur.
        let back = n.saturating_sub(((2.0 * self.kernel.sigma() + 2.0) / h).ceil() as usize);
        let Some(c0) = self.contrast(c.x[back], c.y[back], c.theta[back]) else {
            return;
        };
        let Some(mut prev) = self.contrast(px, py, theta) else {
            return;
        };
        if c0 <= 0.0 || prev < 0.5 * c0 {
            return;
        }
        let (tx, ty) = unit(theta);
        let steps = ((3.0 * self.kernel.sigma() + 4.0) / h).ceil() as usize;
        for _ in 0..steps {
            let (mut qx, mut qy) = (px + h * tx, py + h * ty);
            if let Step::Line(x, y, _) = self.correct(qx, qy, theta, self.opt.max_offset_px, false)
            {
                qx = x;
                qy = y;
            }
            if self.mask.is_some_and(|m| m.covers(qx, qy)) {
                return;
            }
            let Some(cq) = self.contrast(qx, qy, theta) else {
                return;
            };
            if cq < 0.5 * c0 {
                // The half-contrast point between the last two points.
                let f = ((prev - 0.5 * c0) / (prev - cq)).clamp(0.0, 1.0);
                c.x.push(px + f * (qx - px));
                c.y.push(py + f * (qy - py));
                c.theta.push(theta);
                return;
            }
            c.x.push(qx);
            c.y.push(qy);
            c.theta.push(theta);
            px = qx;
            py = qy;
            prev = cq;
        }
    }

    /// Points g+1..b of `c` on the cubic Hermite curve from point g to point b with their tangents.
    fn hermite(&self, c: &mut Curve, g: usize, b: usize) {
        let (ax, ay, bx, by) = (c.x[g], c.y[g], c.x[b], c.y[b]);
        let len = (bx - ax).hypot(by - ay);
        let (tax, tay) = unit(c.theta[g]);
        let (tbx, tby) = unit(c.theta[b]);
        let k = b - g;
        for j in 1..k {
            let t = j as f64 / k as f64;
            let (t2, t3) = (t * t, t * t * t);
            let (h00, h10, h01, h11) = (
                2.0 * t3 - 3.0 * t2 + 1.0,
                t3 - 2.0 * t2 + t,
                -2.0 * t3 + 3.0 * t2,
                t3 - t2,
            );
            c.x[g + j] = h00 * ax + h10 * len * tax + h01 * bx + h11 * len * tbx;
            c.y[g + j] = h00 * ay + h10 * len * tay + h01 * by + h11 * len * tby;
        }
    }
}
