//! From a traced centre line to the field's quantities: points at a fixed arc spacing from the
//! base, the traced length, the base angle and the curvature at an arc length or averaged over an arc
//! interval (the practice of Knutsen et al. 2008 and Pammer et al. 2013, J. Neurosci.: a fit over a
//! stretch of the whisker near its base).
//!
//! Fits are done in the frame of the stretch's chord (x along it), on the graph Y(X): a quadratic for
//! the base angle and for κ at one arc length, a quartic for the mean curvature over an interval,
//! (θ(S₁) − θ(S₀))/(S₁ − S₀) with θ = atan Y′ (exact through fourth order in the arc's sagitta).
//!
//! The same measurement serves the tracer's curves and any polyline of points from the base toward
//! the tip ([`measure_polyline`]: another tracker's centre lines, Janelia whisk's segments, a chain of
//! DeepLabCut nodes). A dense polyline (points about a pixel apart) is resampled along its straight
//! pieces; a sparse one (nodes tens of pixels apart) is better first drawn as the cubic spline through
//! its nodes ([`Interpolation::Spline`]), since straight pieces put the whole turn of the curve at the
//! nodes.

use super::Traced;
use crate::error::{Error, Result};

/// Where the curvature is measured.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum CurvatureAt {
    /// κ at arc length S (pixels from the base), from a quadratic over [S − w/2, S + w/2].
    Point {
        /// S (pixels).
        arc_px: f64,
        /// The fit window w (pixels).
        window_px: f64,
    },
    /// The mean curvature over [S₀, S₁] (pixels from the base).
    Interval {
        /// S₀ (pixels).
        from_px: f64,
        /// S₁ (pixels).
        to_px: f64,
    },
}

impl CurvatureAt {
    /// The arc (pixels from the base) the curvature stands for: S, or the middle of [S₀, S₁] (where
    /// the stiffness EI(s) of the torque is taken).
    pub fn arc_px(&self) -> f64 {
        match *self {
            CurvatureAt::Point { arc_px, .. } => arc_px,
            CurvatureAt::Interval { from_px, to_px } => 0.5 * (from_px + to_px),
        }
    }
}

/// How the points between a polyline's vertices are drawn before it is resampled.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Interpolation {
    /// Straight pieces between the vertices (a dense polyline: the tracer's curves, whisk's segments).
    #[default]
    Linear,
    /// The cubic spline through the vertices in their chord-length parameter, its end pieces
    /// parabolas (the second derivative of the first and last pieces equal to their neighbours'),
    /// exact for a parabola, within O(h⁴) of a smooth curve with nodes h apart (sparse nodes: a chain
    /// of DeepLabCut body parts).
    Spline,
}

/// What is measured on a centre line and how: the output spacing, the arc of the base angle's fit,
/// where the curvature is taken, and how the points between vertices are drawn.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MeasureOptions {
    /// Output spacing of the points along the arc (pixels); default 1.
    pub spacing_px: f64,
    /// Arc from the base over which the base angle is fitted (pixels); default 20.
    pub angle_span_px: f64,
    /// Where the curvature is measured; default the mean over 5..55 px from the base.
    pub curvature_at: CurvatureAt,
    /// Between the vertices; default straight pieces.
    pub interpolation: Interpolation,
}

impl Default for MeasureOptions {
    fn default() -> Self {
        MeasureOptions {
            spacing_px: 1.0,
            angle_span_px: 20.0,
            curvature_at: CurvatureAt::Interval {
                from_px: 5.0,
                to_px: 55.0,
            },
            interpolation: Interpolation::Linear,
        }
    }
}

/// The longest polyline measured (pixels): longer is not a whisker in an image.
pub const MAX_POLYLINE_PX: f64 = 1e5;

/// The most points a measured polyline is resampled to (length / spacing).
pub const MAX_POLYLINE_POINTS: f64 = 1e7;

impl MeasureOptions {
    /// Checks the spacing, the angle span and the arc of the curvature; the error names the
    /// parameter and its valid range.
    pub fn check(&self) -> Result<()> {
        let pos = |name: &str, v: f64, hi: f64| {
            if v.is_finite() && v > 0.0 && v <= hi {
                Ok(())
            } else {
                Err(Error::invalid(name, v, format!("in (0, {hi}]")))
            }
        };
        pos("spacing", self.spacing_px, 1000.0)?;
        pos("angle span", self.angle_span_px, 1e4)?;
        match self.curvature_at {
            CurvatureAt::Point { arc_px, window_px } => {
                if !(arc_px.is_finite() && arc_px >= 0.0) {
                    return Err(Error::invalid("at", arc_px, "an arc length ≥ 0 px"));
                }
                pos("curvature window", window_px, 1e4)?;
            }
            CurvatureAt::Interval { from_px, to_px } => {
                if !(from_px.is_finite() && to_px.is_finite() && from_px >= 0.0 && to_px > from_px)
                {
                    return Err(Error::invalid(
                        "at",
                        format!("{from_px}:{to_px}"),
                        "S0:S1 with 0 ≤ S0 < S1 (px)",
                    ));
                }
            }
        }
        Ok(())
    }
}

/// The measurement of a centre line given as a polyline of points from the base toward the tip
/// (pixels, pixel centres at integer coordinates, x right and y down): the same points at a fixed
/// arc spacing, traced length, base angle and curvature as [`super::Tracer`] gives for a traced
/// curve (`bridged_px` = 0, `lost` only for an empty polyline). Curvature beyond the polyline's
/// length, or an angle of fewer than three points, is NaN.
///
/// # Errors
/// [`Error::InvalidParameter`] for options out of range, `x` and `y` of different lengths, a point
/// that is not finite, a polyline longer than [`MAX_POLYLINE_PX`] or one that would be resampled to
/// more than [`MAX_POLYLINE_POINTS`] points.
///
/// ```
/// use vibrissa::trace::{measure_polyline, MeasureOptions};
/// // A straight whisker at 30° (counter-clockwise on the screen: y decreases), 80 px long.
/// let (x, y): (Vec<f64>, Vec<f64>) = (0..=80)
///     .map(|i| (10.0 + i as f64 * 30f64.to_radians().cos(), 90.0 - i as f64 * 0.5))
///     .unzip();
/// let m = measure_polyline(&x, &y, &MeasureOptions::default()).unwrap();
/// assert!((m.angle_deg - 30.0).abs() < 1e-9);
/// assert!((m.length_px - 80.0).abs() < 1e-9);
/// assert!(m.curvature_per_px.abs() < 1e-9);
/// ```
pub fn measure_polyline(x: &[f64], y: &[f64], opt: &MeasureOptions) -> Result<Traced> {
    opt.check()?;
    if x.len() != y.len() {
        return Err(Error::invalid(
            "polyline",
            format!("{} x and {} y", x.len(), y.len()),
            "as many x as y",
        ));
    }
    if let Some(i) = (0..x.len()).find(|&i| !(x[i].is_finite() && y[i].is_finite())) {
        return Err(Error::invalid(
            format!("polyline point {i}"),
            format!("{},{}", x[i], y[i]),
            "finite pixel coordinates",
        ));
    }
    let length = arc_lengths(x, y).last().copied().unwrap_or(0.0);
    if length > MAX_POLYLINE_PX {
        return Err(Error::invalid(
            "polyline length",
            length,
            format!("≤ {MAX_POLYLINE_PX} px"),
        ));
    }
    if length / opt.spacing_px > MAX_POLYLINE_POINTS {
        return Err(Error::invalid(
            "spacing",
            opt.spacing_px,
            format!(
                "≥ {} px for a polyline of {length} px (at most {MAX_POLYLINE_POINTS} points)",
                length / MAX_POLYLINE_POINTS
            ),
        ));
    }
    if x.is_empty() {
        return Ok(Traced::lost());
    }
    Ok(match opt.interpolation {
        Interpolation::Linear => measure_points(x, y, opt),
        Interpolation::Spline => {
            // Pieces of ≤ 0.1 px: their chords miss the spline by ≤ κ·0.1²/8 px.
            let (dx, dy) = spline_points(x, y, 0.1);
            measure_points(&dx, &dy, opt)
        }
    })
}

/// Points at the spacing, length, base angle and curvature of a polyline of at least one point,
/// between its vertices in straight pieces (the one measurement of traced and given curves).
pub(crate) fn measure_points(x: &[f64], y: &[f64], opt: &MeasureOptions) -> Traced {
    let (rx, ry) = resample(x, y, opt.spacing_px);
    let length_px = arc_lengths(x, y).last().copied().unwrap_or(0.0);
    let angle_deg = base_angle_deg(&rx, &ry, opt.spacing_px, opt.angle_span_px);
    let curvature_per_px = curvature(&rx, &ry, opt.spacing_px, opt.curvature_at);
    Traced {
        x: rx,
        y: ry,
        length_px,
        angle_deg,
        curvature_per_px,
        bridged_px: 0.0,
        lost: false,
    }
}

/// The cubic spline through the vertices (consecutive repeats dropped) in their chord-length
/// parameter, drawn as points at most `step` apart in the parameter; fewer than three distinct
/// vertices are returned as they are.
fn spline_points(x: &[f64], y: &[f64], step: f64) -> (Vec<f64>, Vec<f64>) {
    let (mut vx, mut vy) = (vec![x[0]], vec![y[0]]);
    for i in 1..x.len() {
        let (px, py) = (vx[vx.len() - 1], vy[vy.len() - 1]);
        if (x[i] - px).hypot(y[i] - py) > 1e-9 {
            vx.push(x[i]);
            vy.push(y[i]);
        }
    }
    let n = vx.len();
    if n < 3 {
        return (vx, vy);
    }
    let t = arc_lengths(&vx, &vy);
    let h: Vec<f64> = t.windows(2).map(|w| w[1] - w[0]).collect();
    let (mx, my) = (spline_moments(&h, &vx), spline_moments(&h, &vy));
    let (mut ox, mut oy) = (Vec::new(), Vec::new());
    for i in 0..n - 1 {
        let m = (h[i] / step).ceil().max(1.0) as usize;
        for j in 0..m {
            let u = j as f64 / m as f64 * h[i];
            ox.push(spline_at(&vx, &mx, &h, i, u));
            oy.push(spline_at(&vy, &my, &h, i, u));
        }
    }
    ox.push(vx[n - 1]);
    oy.push(vy[n - 1]);
    (ox, oy)
}

/// Second derivatives M at the knots of the cubic spline through `v` with knot steps `h`:
/// h₍ᵢ₋₁₎Mᵢ₋₁ + 2(h₍ᵢ₋₁₎ + hᵢ)Mᵢ + hᵢMᵢ₊₁ = 6(Δᵢ/hᵢ − Δᵢ₋₁/hᵢ₋₁) inside, M₀ = M₁ and
/// Mₙ₋₁ = Mₙ₋₂ at the ends (parabolic end pieces); the tridiagonal system by Thomas' algorithm.
fn spline_moments(h: &[f64], v: &[f64]) -> Vec<f64> {
    let n = v.len();
    let (mut a, mut b, mut c, mut r) = (vec![0.0; n], vec![0.0; n], vec![0.0; n], vec![0.0; n]);
    b[0] = 1.0;
    c[0] = -1.0;
    for i in 1..n - 1 {
        a[i] = h[i - 1];
        b[i] = 2.0 * (h[i - 1] + h[i]);
        c[i] = h[i];
        r[i] = 6.0 * ((v[i + 1] - v[i]) / h[i] - (v[i] - v[i - 1]) / h[i - 1]);
    }
    a[n - 1] = -1.0;
    b[n - 1] = 1.0;
    for i in 1..n {
        let f = a[i] / b[i - 1];
        b[i] -= f * c[i - 1];
        r[i] -= f * r[i - 1];
    }
    let mut m = vec![0.0; n];
    m[n - 1] = r[n - 1] / b[n - 1];
    for i in (0..n - 1).rev() {
        m[i] = (r[i] - c[i] * m[i + 1]) / b[i];
    }
    m
}

/// The spline of knots `v`, moments `m`, steps `h` on piece i at parameter u ∈ [0, hᵢ].
fn spline_at(v: &[f64], m: &[f64], h: &[f64], i: usize, u: f64) -> f64 {
    let hi = h[i];
    let w = hi - u;
    (m[i] * w.powi(3) + m[i + 1] * u.powi(3)) / (6.0 * hi)
        + (v[i] / hi - m[i] * hi / 6.0) * w
        + (v[i + 1] / hi - m[i + 1] * hi / 6.0) * u
}

/// Cumulative chord lengths of a polyline.
pub(crate) fn arc_lengths(x: &[f64], y: &[f64]) -> Vec<f64> {
    let mut a = Vec::with_capacity(x.len());
    let mut s = 0.0;
    for i in 0..x.len() {
        if i > 0 {
            s += (x[i] - x[i - 1]).hypot(y[i] - y[i - 1]);
        }
        a.push(s);
    }
    a
}

/// Points at arcs 0, `spacing`, 2·`spacing`, … ≤ the polyline's length, linear between its vertices.
pub(crate) fn resample(x: &[f64], y: &[f64], spacing: f64) -> (Vec<f64>, Vec<f64>) {
    let a = arc_lengths(x, y);
    let len = *a.last().unwrap_or(&0.0);
    if x.is_empty() {
        return (Vec::new(), Vec::new());
    }
    let n = (len / spacing + 1e-9).floor() as usize;
    let (mut ox, mut oy) = (Vec::with_capacity(n + 1), Vec::with_capacity(n + 1));
    let mut k = 0;
    for j in 0..=n {
        let s = j as f64 * spacing;
        while k + 2 < a.len() && a[k + 1] < s {
            k += 1;
        }
        if a.len() == 1 {
            ox.push(x[0]);
            oy.push(y[0]);
            continue;
        }
        let d = a[k + 1] - a[k];
        let t = if d > 0.0 {
            ((s - a[k]) / d).clamp(0.0, 1.0)
        } else {
            0.0
        };
        ox.push(x[k] + t * (x[k + 1] - x[k]));
        oy.push(y[k] + t * (y[k + 1] - y[k]));
    }
    (ox, oy)
}

/// Least-squares polynomial of degree `deg` through (t, v), t scaled by `scale`: coefficients of
/// (t/scale)^k. None when singular.
fn polyfit(t: &[f64], v: &[f64], deg: usize, scale: f64) -> Option<Vec<f64>> {
    let m = deg + 1;
    if t.len() < m {
        return None;
    }
    let mut a = vec![0.0; m * m];
    let mut b = vec![0.0; m];
    for (&ti, &vi) in t.iter().zip(v) {
        let u = ti / scale;
        let mut pw = vec![1.0; 2 * m];
        for k in 1..2 * m {
            pw[k] = pw[k - 1] * u;
        }
        for r in 0..m {
            b[r] += pw[r] * vi;
            for c in 0..m {
                a[r * m + c] += pw[r + c];
            }
        }
    }
    // Gaussian elimination with partial pivoting (m ≤ 5).
    for col in 0..m {
        let piv =
            (col..m).max_by(|&i, &j| a[i * m + col].abs().total_cmp(&a[j * m + col].abs()))?;
        if a[piv * m + col].abs() < 1e-12 {
            return None;
        }
        if piv != col {
            for c in 0..m {
                a.swap(col * m + c, piv * m + c);
            }
            b.swap(col, piv);
        }
        for r in col + 1..m {
            let f = a[r * m + col] / a[col * m + col];
            for c in col..m {
                a[r * m + c] -= f * a[col * m + c];
            }
            b[r] -= f * b[col];
        }
    }
    let mut x = vec![0.0; m];
    for r in (0..m).rev() {
        let s: f64 = (r + 1..m).map(|c| a[r * m + c] * x[c]).sum();
        x[r] = (b[r] - s) / a[r * m + r];
    }
    Some(x)
}

/// The graph Y(X) of points in the frame of the chord from the first to the last: (X, Y, the chord
/// angle on the screen).
fn chord_frame(x: &[f64], y: &[f64]) -> Option<(Vec<f64>, Vec<f64>, f64)> {
    let n = x.len();
    let (dx, dy) = (x[n - 1] - x[0], y[n - 1] - y[0]);
    let len = dx.hypot(dy);
    if len == 0.0 {
        return None;
    }
    // Screen axes: Y up, so the screen vector is (dx, −dy); the chord frame's X along it.
    let (c, s) = (dx / len, -dy / len);
    let (mut xs, mut ys) = (Vec::with_capacity(n), Vec::with_capacity(n));
    for i in 0..n {
        let (u, v) = (x[i] - x[0], -(y[i] - y[0]));
        xs.push(u * c + v * s);
        ys.push(-u * s + v * c);
    }
    Some((xs, ys, s.atan2(c)))
}

/// Derivative of Σ c_k (X/scale)^k at X.
fn dpoly(c: &[f64], x: f64, scale: f64) -> (f64, f64) {
    let u = x / scale;
    let (mut d1, mut d2) = (0.0, 0.0);
    for (k, &ck) in c.iter().enumerate().skip(1) {
        d1 += k as f64 * ck * u.powi(k as i32 - 1) / scale;
        if k >= 2 {
            d2 += (k * (k - 1)) as f64 * ck * u.powi(k as i32 - 2) / (scale * scale);
        }
    }
    (d1, d2)
}

/// The base angle (degrees, counter-clockwise from +x on the screen) of points at spacing from
/// the base: the tangent at the first point of a quadratic fitted over the first `span_px`.
pub(crate) fn base_angle_deg(x: &[f64], y: &[f64], spacing: f64, span_px: f64) -> f64 {
    let n = ((span_px / spacing).round() as usize + 1).min(x.len());
    if n < 3 {
        return f64::NAN;
    }
    let Some((xs, ys, chord)) = chord_frame(&x[..n], &y[..n]) else {
        return f64::NAN;
    };
    let scale = xs[n - 1].abs().max(1e-9);
    let Some(c) = polyfit(&xs, &ys, 2, scale) else {
        return f64::NAN;
    };
    let (d1, _) = dpoly(&c, xs[0], scale);
    (chord + d1.atan()).to_degrees()
}

/// The curvature (1/px, positive counter-clockwise on the screen) of points at `spacing` from the
/// base; NaN when the trace is shorter than the arc asked.
pub(crate) fn curvature(x: &[f64], y: &[f64], spacing: f64, at: CurvatureAt) -> f64 {
    let len = (x.len().max(1) - 1) as f64 * spacing;
    let index = |s: f64| (s / spacing).round() as usize;
    match at {
        CurvatureAt::Point { arc_px, window_px } => {
            if x.len() < 3 || arc_px > len + 1e-9 {
                return f64::NAN;
            }
            let lo = (arc_px - 0.5 * window_px).max(0.0);
            let hi = (arc_px + 0.5 * window_px).min(len);
            let (i0, i1) = (index(lo), index(hi).min(x.len() - 1));
            if i1 < i0 + 2 {
                return f64::NAN;
            }
            let Some((xs, ys, _)) = chord_frame(&x[i0..=i1], &y[i0..=i1]) else {
                return f64::NAN;
            };
            let scale = xs[xs.len() - 1].abs().max(1e-9);
            let Some(c) = polyfit(&xs, &ys, 2, scale) else {
                return f64::NAN;
            };
            let k = index(arc_px).clamp(i0, i1) - i0;
            let (d1, d2) = dpoly(&c, xs[k], scale);
            d2 / (1.0 + d1 * d1).powf(1.5)
        }
        CurvatureAt::Interval { from_px, to_px } => {
            if to_px > len + 1e-9 || x.len() < 3 {
                return f64::NAN;
            }
            let (i0, i1) = (index(from_px), index(to_px).min(x.len() - 1));
            if i1 < i0 + 2 {
                return f64::NAN;
            }
            let Some((xs, ys, _)) = chord_frame(&x[i0..=i1], &y[i0..=i1]) else {
                return f64::NAN;
            };
            let deg = if i1 - i0 >= 8 { 4 } else { 2 };
            let scale = xs[xs.len() - 1].abs().max(1e-9);
            let Some(c) = polyfit(&xs, &ys, deg, scale) else {
                return f64::NAN;
            };
            let (d0, _) = dpoly(&c, xs[0], scale);
            let (d1, _) = dpoly(&c, xs[xs.len() - 1], scale);
            (d1.atan() - d0.atan()) / ((i1 - i0) as f64 * spacing)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn arc(k: f64, th0: f64, n: usize, h: f64) -> (Vec<f64>, Vec<f64>) {
        // A circular arc from (3, 40) at angle th0 (screen), points every h of arc.
        (0..n)
            .map(|i| {
                let a = i as f64 * h;
                let th = th0 + k * a;
                // ∫cos, −∫sin in closed form.
                let (x, y) = if k == 0.0 {
                    (a * th0.cos(), -a * th0.sin())
                } else {
                    ((th.sin() - th0.sin()) / k, (th.cos() - th0.cos()) / k)
                };
                (3.0 + x, 40.0 + y)
            })
            .unzip()
    }

    /// Points at arcs 0, h, 2h, … ≤ `len` on the circle of radius `r` through (x0, y0) with tangent
    /// `th0` (screen, counter-clockwise), bending counter-clockwise (`ccw`) or clockwise: the centre
    /// at distance r on the left (right) normal, the points at angles θ0 ± a/r around it.
    fn circle(r: f64, th0: f64, ccw: bool, h: f64, len: f64) -> (Vec<f64>, Vec<f64>) {
        let (x0, y0) = (200.0, 150.0);
        let sg = if ccw { 1.0 } else { -1.0 };
        // Y up: the left normal of (cos θ, sin θ) is (−sin θ, cos θ).
        let (cx, cy) = (-sg * r * th0.sin(), sg * r * th0.cos());
        let n = (len / h + 1e-9).floor() as usize;
        (0..=n)
            .map(|i| {
                let th = th0 + sg * i as f64 * h / r;
                let (px, py) = (cx + sg * r * th.sin(), cy - sg * r * th.cos());
                (x0 + px, y0 - py)
            })
            .unzip()
    }

    #[test]
    fn a_polyline_on_a_circle_gives_its_radius_and_angle() {
        let opt = MeasureOptions::default();
        for (r, th0_deg, ccw) in [
            (150.0, 40.0, true),
            (150.0, 40.0, false),
            (400.0, -130.0, true),
        ] {
            let th0 = f64::to_radians(th0_deg);
            let k = if ccw { 1.0 / r } else { -1.0 / r };
            // Dense points (1 px, whisk's spacing), straight pieces.
            let (x, y) = circle(r, th0, ccw, 1.0, 120.0);
            assert!((x[0] - 200.0).abs() < 1e-9 && (y[0] - 150.0).abs() < 1e-9);
            let m = measure_polyline(&x, &y, &opt).unwrap();
            // Chords of a 1-px arc: 2r·sin(1/2r) each.
            let chords = 120.0 * 2.0 * r * (0.5 / r).sin();
            assert!((m.length_px - chords).abs() < 1e-9, "{}", m.length_px);
            assert!(
                (m.angle_deg - th0_deg).abs() < 0.05,
                "{} vs {th0_deg}",
                m.angle_deg
            );
            assert!(
                (m.curvature_per_px - k).abs() < 0.01 * k.abs(),
                "{} vs {k}",
                m.curvature_per_px
            );
            // Points at arcs 0, 1, … ≤ the chords' length (just under 120 px).
            assert!(!m.lost && m.x.len() == 120, "{}", m.x.len());
            // One arc, a quadratic over 20 px.
            let at = MeasureOptions {
                curvature_at: CurvatureAt::Point {
                    arc_px: 40.0,
                    window_px: 20.0,
                },
                ..opt
            };
            let p = measure_polyline(&x, &y, &at).unwrap();
            assert!(
                (p.curvature_per_px - k).abs() < 0.01 * k.abs(),
                "{}",
                p.curvature_per_px
            );
            // Sparse nodes (DeepLabCut's body parts 15 px apart) through the spline.
            let (x, y) = circle(r, th0, ccw, 15.0, 120.0);
            let spline = MeasureOptions {
                interpolation: Interpolation::Spline,
                ..opt
            };
            let s = measure_polyline(&x, &y, &spline).unwrap();
            let lin = measure_polyline(&x, &y, &opt).unwrap();
            eprintln!(
                "r {r}: nodes 15 px apart: spline κ {:.3} %, angle {:.3}°; straight κ {:.3} %, angle {:.3}°",
                100.0 * (s.curvature_per_px / k - 1.0),
                s.angle_deg - th0_deg,
                100.0 * (lin.curvature_per_px / k - 1.0),
                lin.angle_deg - th0_deg
            );
            assert!((s.length_px - 120.0).abs() < 0.01, "{}", s.length_px);
            assert!((s.angle_deg - th0_deg).abs() < 0.05, "{}", s.angle_deg);
            assert!(
                (s.curvature_per_px - k).abs() < 0.01 * k.abs(),
                "{}",
                s.curvature_per_px
            );
        }
    }

    #[test]
    fn a_straight_polyline_gives_its_angle() {
        // Direction (cos θ, −sin θ) on the screen: θ counter-clockwise from +x as displayed.
        for th_deg in [0.0, 30.0, 90.0, 135.0, 179.0, -45.0, -100.0] {
            let th = f64::to_radians(th_deg);
            let (x, y): (Vec<f64>, Vec<f64>) = (0..=12)
                .map(|i| {
                    (
                        50.0 + 7.0 * i as f64 * th.cos(),
                        60.0 - 7.0 * i as f64 * th.sin(),
                    )
                })
                .unzip();
            for interpolation in [Interpolation::Linear, Interpolation::Spline] {
                let opt = MeasureOptions {
                    interpolation,
                    ..MeasureOptions::default()
                };
                let m = measure_polyline(&x, &y, &opt).unwrap();
                assert!(
                    (m.angle_deg - th_deg).abs() < 1e-6,
                    "{} vs {th_deg}",
                    m.angle_deg
                );
                assert!((m.length_px - 84.0).abs() < 1e-6);
                assert!(m.curvature_per_px.abs() < 1e-9);
            }
        }
    }

    #[test]
    fn bad_polylines_are_refused_and_short_ones_are_nan() {
        let opt = MeasureOptions::default();
        assert!(measure_polyline(&[1.0, 2.0], &[1.0], &opt).is_err());
        assert!(measure_polyline(&[1.0, f64::NAN], &[1.0, 2.0], &opt).is_err());
        assert!(measure_polyline(&[0.0, 2e5], &[0.0, 0.0], &opt).is_err());
        let bad = MeasureOptions {
            spacing_px: 0.0,
            ..opt
        };
        assert!(measure_polyline(&[0.0, 1.0], &[0.0, 0.0], &bad).is_err());
        assert!(measure_polyline(&[], &[], &opt).unwrap().lost);
        // 30 px: the default curvature (5..55 px) is beyond it, the angle is not.
        let (x, y): (Vec<f64>, Vec<f64>) = (0..=30).map(|i| (i as f64, 5.0)).unzip();
        let m = measure_polyline(&x, &y, &opt).unwrap();
        assert!(m.curvature_per_px.is_nan() && m.angle_deg.abs() < 1e-9);
    }

    #[test]
    fn resample_keeps_the_spacing() {
        let (x, y) = arc(0.0, 0.4, 11, 2.0);
        let (rx, ry) = resample(&x, &y, 0.5);
        assert_eq!(rx.len(), 41);
        for i in 1..rx.len() {
            let d = (rx[i] - rx[i - 1]).hypot(ry[i] - ry[i - 1]);
            assert!((d - 0.5).abs() < 1e-12);
        }
    }

    #[test]
    fn circle_gives_its_angle_and_curvature() {
        // κ = ±1/70 px⁻¹ at base angle 25°: the fits give both back.
        for k in [1.0 / 70.0, -1.0 / 70.0, 0.0] {
            let th0 = 25f64.to_radians();
            let (x, y) = arc(k, th0, 101, 1.0);
            let ang = base_angle_deg(&x, &y, 1.0, 10.0);
            assert!((ang - 25.0).abs() < 0.01, "κ {k}: angle {ang}");
            let m = curvature(
                &x,
                &y,
                1.0,
                CurvatureAt::Interval {
                    from_px: 10.0,
                    to_px: 60.0,
                },
            );
            // The quartic misses the X⁶ term of the circle: < 1 % of κ over a 50 px arc at R = 70 px.
            assert!((m - k).abs() < 1e-2 * k.abs() + 1e-9, "{m} vs {k}");
            let p = curvature(
                &x,
                &y,
                1.0,
                CurvatureAt::Point {
                    arc_px: 30.0,
                    window_px: 20.0,
                },
            );
            // The quadratic over 20 px misses the circle's X⁴ term: < 1 % of κ at R = 70 px.
            assert!((p - k).abs() < 1e-2 * k.abs() + 1e-9, "{p} vs {k}");
        }
        // Asked beyond the trace: NaN.
        let (x, y) = arc(0.01, 0.0, 20, 1.0);
        let far = CurvatureAt::Interval {
            from_px: 5.0,
            to_px: 40.0,
        };
        assert!(curvature(&x, &y, 1.0, far).is_nan());
    }
}
