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
//!
//! Merges: a neighbour that comes onto the line nearly tangentially (two tips that meet) leaves one
//! ridge where both lie, and the line found after the gap may be either whisker. A crossing passes
//! the neighbour from one side of the line to the other; a merge shows it on one side only, seen
//! approaching from clearly apart to within 2σ + 1 px, where two blurred lines become one ridge
//! (`neighbour_distance`, `Meeting`). Then the trace ends at the last good point rather than run on
//! along the other whisker.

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

/// On which sides of the line a neighbour was seen (`Follower::crowded`): left and right of the
/// tangent on the screen.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
struct Sides {
    left: bool,
    right: bool,
}

impl Sides {
    const NONE: Sides = Sides {
        left: false,
        right: false,
    };

    fn any(self) -> bool {
        self.left || self.right
    }

    /// On one side only.
    fn one(self) -> bool {
        self.left != self.right
    }

    fn or(self, o: Sides) -> Sides {
        Sides {
            left: self.left || o.left,
            right: self.right || o.right,
        }
    }
}

/// What the neighbour check saw beside the line (`Follower::crowded`).
#[derive(Debug, Clone, Copy, PartialEq)]
struct Beside {
    /// The sides on which a neighbour's bump exceeds the threshold.
    sides: Sides,
    /// No bump over half the threshold: the next step may skip the check (`Follower::follow`).
    calm: bool,
    /// The line's contrast over the levels 3σ + 1 px to either side is under half `min_contrast`
    /// (past the tip, or no line here): nothing is taken as crowded, nor calm.
    faded: bool,
}

impl Beside {
    /// Nothing measured: the window left the region (or the mask).
    const UNSEEN: Beside = Beside {
        sides: Sides::NONE,
        calm: false,
        faded: false,
    };
    /// No contrast left: past the tip, or no line here.
    const FADED: Beside = Beside {
        faded: true,
        ..Beside::UNSEEN
    };
}

/// What was seen of a neighbour beside a gap (`Follower::follow`): whether it came onto the line
/// from clearly apart, seen approaching, rather than one already close where the gap began (near
/// the base of a pad, whose whiskers leave the face side by side and fan out) or a bump that is no
/// ridge of its own (a shadow, the face's edge: no second maximum at all).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
struct Meeting {
    /// Its distance across the line when first seen in the gap (pixels).
    first: Option<f64>,
    /// The least distance it was seen at (pixels).
    closest: Option<f64>,
    /// Where it was last seen (pixels).
    last: Option<f64>,
    /// First seen `margin` or more beyond `merge`, then closer than `merge`, or seen within
    /// `merge + margin` and then no longer apart from the line.
    met: bool,
}

impl Meeting {
    /// Whether a sighting can still change the outcome: not met yet, and not first seen within
    /// `apart` (`merge + margin` of [`Meeting::see`]), too close to come onto the line from apart
    /// (where only another line seen farther could restart it; not looked for).
    fn open(&self, apart: f64) -> bool {
        !self.met && self.first.is_none_or(|f| f >= apart)
    }

    /// One sighting: the neighbour's distance, None where no second ridge was found; `jump`, the
    /// most its distance may change from one sighting to the next (two steps at 45°): a greater
    /// change is another line (farther or nearer), seen from here as a first sighting.
    fn see(&mut self, d: Option<f64>, merge: f64, margin: f64, jump: f64) {
        let other = matches!((d, self.last), (Some(d), Some(l)) if (d - l).abs() > jump);
        if d.is_some() {
            self.last = d;
        }
        let Some(first) = self.first.filter(|_| !other) else {
            self.first = d;
            self.closest = d;
            return;
        };
        if first < merge + margin {
            return;
        }
        match d {
            Some(d) => {
                self.closest = Some(self.closest.map_or(d, |c| c.min(d)));
                self.met |= d < merge;
            }
            None => self.met |= self.closest.is_some_and(|c| c < merge + margin),
        }
    }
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
        // A neighbour was seen during the gap in progress, and on which sides.
        let mut gap_crowded = false;
        let mut gap_sides = Sides::NONE;
        // A neighbour seen on one side in the gap: how far it was first seen, and whether it met the
        // line after (`neighbour_distance`, `Meeting`).
        let mut gap_near = Meeting::default();
        // The last good point from which a crowded gap was traced again (once each).
        let mut retraced: Option<usize> = None;
        // The last neighbour check found the line calm (`crowded`): the next step skips it.
        let mut calm = false;
        // The last neighbour check found no contrast left (past the tip): the next one measures
        // the contrast first.
        let mut faded = false;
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
            let beside = if c.x.len() > settle && !skip {
                let b = self.crowded(qx, qy, pred_normal, faded);
                calm = b.calm;
                faded = b.faded;
                b.sides
            } else {
                calm = false;
                faded = false;
                Sides::NONE
            };
            let crowded = beside.any();
            // A crowded point is refused whatever the correction finds (`good` below): no Newton.
            // (The check has evaluated the jet at the point, so it is inside the region; a later
            // Newton point leaving it would have been an `Edge` rather than a refusal, met by the
            // gap's next steps instead.)
            let step = if crowded && !tolerate {
                Step::Refused
            } else {
                self.correct_along(qx, qy, pred_normal, reach, true)
            };
            gap_crowded = (gap_crowded && gap_from.is_some()) || crowded;
            gap_sides = if gap_from.is_some() {
                gap_sides.or(beside)
            } else {
                gap_near = Meeting::default();
                beside
            };
            if !crowded {
                tolerate = false;
            }
            let good = match step {
                Step::Line(_, _, s) => s >= opt.min_strength * reference && (!crowded || tolerate),
                _ => false,
            };
            // Where the neighbour beside a gap (or the gap it opens) lies, to tell a merge: at the
            // gap's first step, then every other step (the measurement costs about three steps'
            // neighbour checks; a neighbour coming in at up to 45° moves by 2 px between two), and
            // not once the gap has seen both sides (a crossing), nor once the meeting is decided.
            let opening = gap_from.is_none() && !good;
            let every_other = gap_from.is_some_and(|g| (c.x.len() - g) % 2 == 0);
            let (merge, margin) = (self.merge_px(), 2.0 * self.kernel.sigma());
            if beside.one()
                && gap_sides.one()
                && (opening || every_other)
                && gap_near.open(merge + margin)
            {
                let d = self.neighbour_distance(qx, qy, pred_normal, beside.left);
                gap_near.see(d, merge, margin, 2.0 * h);
            }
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
                // The first point's tangent is the Hessian's line direction there, not the 1 px
                // chord from the base: by a blurred end (a whisker's cut end) the two points are
                // biased across the line by ~0.1 px, the chord off by degrees, and the next frame
                // predicts its first turns from these tangents: from the cut ends of a rendered
                // pad, a third of the whisking frames were refused at the second point and ended
                // at ~10 px (none now).
                if m == 1
                    && let Some(t) = self.base_direction(c.x[n], c.y[n], theta)
                {
                    theta = t;
                }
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
                    let continues =
                        (at_b - c.theta[b]).abs() <= opt.max_recover_turn_deg.to_radians();
                    if continues && gap_sides.one() && gap_near.met {
                        // A neighbour seen on one side only, coming onto the line, then one line:
                        // the two have merged (a crossing passes from one side to the other), and
                        // which whisker goes on cannot be told. The trace ends at the last good
                        // point.
                        c.x.truncate(g + 1);
                        c.y.truncate(g + 1);
                        c.theta.truncate(g + 1);
                        return Some(c);
                    }
                    if continues {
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
    ///
    /// `near_first`: measure the contrast (two levels) before the bumps (four more), which it makes
    /// unneeded where it has faded; for a step after one past the tip, where the six levels at once
    /// would mostly be wasted. The levels, and so the outcome, are the same either way
    /// (`Kernel::levels` gives each level's bits).
    fn crowded(&mut self, x: f64, y: f64, (nx, ny): (f64, f64), near_first: bool) -> Beside {
        let s = self.kernel.sigma();
        let Some(on) = self.jet(x, y) else {
            return Beside::UNSEEN;
        };
        let at = |d: f64| (x + d * nx, y + d * ny);
        let near = [at(3.0 * s + 1.0), at(-(3.0 * s + 1.0))];
        let far = [
            at(5.0 * s + 1.0),
            at(7.0 * s + 1.0),
            at(-(5.0 * s + 1.0)),
            at(-(7.0 * s + 1.0)),
        ];
        // Past the tip (no contrast left) there is nothing to protect: not crowded (nor calm: the
        // check goes on at every step).
        let faded =
            |l0: f64, l3: f64| -self.sign * (on.i - 0.5 * (l0 + l3)) < 0.5 * self.opt.min_contrast;
        let l = if near_first {
            let Some([l0, l3]) = self.kernel.levels(self.frame, self.roi, near) else {
                return Beside::UNSEEN;
            };
            if faded(l0, l3) {
                return Beside::FADED;
            }
            let Some([l1, l2, l4, l5]) = self.kernel.levels(self.frame, self.roi, far) else {
                return Beside::UNSEEN;
            };
            [l0, l1, l2, l3, l4, l5]
        } else {
            let [n0, n1] = near;
            let [f0, f1, f2, f3] = far;
            let Some(l) = self
                .kernel
                .levels(self.frame, self.roi, [n0, f0, f1, n1, f2, f3])
            else {
                return Beside::UNSEEN;
            };
            l
        };
        if faded(l[0], l[3]) {
            return Beside::FADED;
        }
        let contrast = -self.sign * (on.i - 0.5 * (l[0] + l[3]));
        let bumps = [l[1] - 0.5 * (l[0] + l[2]), l[4] - 0.5 * (l[3] + l[5])];
        let bump = bumps[0].abs().max(bumps[1].abs());
        let limit = self.opt.max_asymmetry * contrast;
        let sides = Sides {
            left: bumps[0].abs() > limit,
            right: bumps[1].abs() > limit,
        };
        Beside {
            sides,
            calm: bump <= 0.5 * limit,
            faded: false,
        }
    }

    /// The distance under which a neighbour beside the line has met it (2σ + 1 px): two blurred
    /// lines this close are one ridge, or nearly, and which goes on past the meeting cannot be told.
    fn merge_px(&self) -> f64 {
        2.0 * self.kernel.sigma() + 1.0
    }

    /// How far across the unit normal (nx, ny) (to its left on the screen if `left`, else to its
    /// right) the nearest other line lies: the first maximum of the whisker's signed level beyond the
    /// dip between the two lines, on levels 1 px apart (eight at a time, `Kernel::levels`) out to
    /// 10σ + 1 px, past the `crowded` check's reach, refined by the parabola through the three
    /// levels about it (the blurred profiles are ≥ 2σ wide). None when there is no such maximum:
    /// the two blurred profiles are one (the lines have met), or no line is there.
    fn neighbour_distance(
        &mut self,
        x: f64,
        y: f64,
        (nx, ny): (f64, f64),
        left: bool,
    ) -> Option<f64> {
        const BATCH: usize = 8;
        let side = if left { 1.0 } else { -1.0 };
        let reach = 10.0 * self.kernel.sigma() + 1.0;
        // −sign × level: largest on a line of either polarity.
        let mut u: Vec<f64> = Vec::with_capacity(3 * BATCH);
        // The point may lie off the ridge (coasting): past the line's own maximum, down into the
        // dip, then up to the neighbour's maximum.
        let (mut fallen, mut rising) = (false, false);
        let mut i = 1;
        while (u.len() as f64) < reach {
            let base = u.len();
            let points: [(f64, f64); BATCH] = std::array::from_fn(|k| {
                let d = side * (base + k) as f64;
                (x + d * nx, y + d * ny)
            });
            let l = self.kernel.levels(self.frame, self.roi, points)?;
            u.extend(l.iter().map(|l| -self.sign * l));
            while i < u.len() {
                let (last, now) = (u[i - 1], u[i]);
                if rising && now < last {
                    let before = u[i - 2];
                    let curv = before - 2.0 * last + now;
                    let shift = if curv < 0.0 {
                        (0.5 * (before - now) / curv).clamp(-1.0, 1.0)
                    } else {
                        0.0
                    };
                    return Some((i - 1) as f64 + shift);
                }
                fallen |= now < last;
                rising = fallen && now > last;
                i += 1;
            }
        }
        None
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
