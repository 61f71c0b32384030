//! Every whisker of a pad in one frame, found afresh in each frame (per-frame detection, as Janelia
//! whisk traces all the segments of a frame before it tells them apart): the whiskers that cross a
//! seed line — a polyline drawn across the pad a little away from the face, where the whiskers
//! stand apart — are the ridge maxima along it at the whisker's scale, and each one is traced from
//! its crossing in both directions with the ridge follower ([`super::follow`]): toward the face to
//! its base, outward to its tip. Which detection is which whisker from frame to frame is the
//! business of [`super::link`].
//!
//! Along the seed line, every `sample_px` the Hessian of the smoothed frame (σ of the tracer) gives
//! the line strength sign·λ₁ (λ₁ the eigenvalue of largest magnitude, sign +1 for dark whiskers and
//! −1 for bright ones), kept where the point is a line rather than a blob (|λ₂| ≤ max_anisotropy·|λ₁|)
//! and the line crosses the seed line at `min_crossing_deg` or more. A whisker is a local maximum of
//! that strength of at least `min_strength` of the strongest one on the line, standing out of its
//! surroundings: on each side, the smoothed level on it against the brightest (dark whiskers) or
//! darkest (bright ones) level within 3σ + 1 px, the two sides together at least `min_contrast`
//! and each at least a quarter of it (between neighbours 4 px apart the background shows only
//! through their blur: measured 4–8 grey levels of a whisker's 85 on a rendered pad, where the
//! follower's fixed 3σ + 1 px would land on the neighbour; the foot of an edge, a face's border,
//! has no contrast on its dark side). The maximum is then moved across the line to the ridge (Newton on
//! n·∇I = 0, within a pixel), and two maxima that land within a pixel of each other are one.

use super::follow::{Curve, Follower};
use super::ridge::Kernel;
use super::{Mask, TraceOptions, Traced};
use crate::error::{Error, Result};
use crate::track::{Frame, Polarity, Roi};

/// How the whiskers of a pad are found in each frame.
#[derive(Debug, Clone, PartialEq)]
pub struct PadOptions {
    /// The seed line: its vertices (pixels, x then y), at least two, crossing every whisker to
    /// trace, a little away from the face (10–30 px, where neighbours stand 4 px apart or more).
    pub seed_line: Vec<[f64; 2]>,
    /// Rough direction from the face toward the tips (degrees, counter-clockwise from +x on the
    /// screen); None: the side of the seed line on which the whiskers of the first frame are
    /// longer.
    pub outward_deg: Option<f64>,
    /// Spacing of the strength samples along the seed line (pixels); default 0.25.
    pub sample_px: f64,
    /// Smallest angle between a whisker and the seed line (degrees); default 20.
    pub min_crossing_deg: f64,
}

impl PadOptions {
    /// Options for `seed_line`, the rest default.
    pub fn new(seed_line: Vec<[f64; 2]>) -> Self {
        PadOptions {
            seed_line,
            outward_deg: None,
            sample_px: 0.25,
            min_crossing_deg: 20.0,
        }
    }

    pub(crate) fn check(&self) -> Result<()> {
        if self.seed_line.len() < 2 {
            return Err(Error::invalid(
                "seed line",
                format!("{} point(s)", self.seed_line.len()),
                "at least two points X0,Y0:X1,Y1",
            ));
        }
        if let Some(p) = self
            .seed_line
            .iter()
            .find(|p| !p.iter().all(|v| v.is_finite()))
        {
            return Err(Error::invalid(
                "seed line",
                format!("{},{}", p[0], p[1]),
                "finite pixel coordinates",
            ));
        }
        if self.seed_line.windows(2).any(|w| {
            let [a, b] = [w[0], w[1]];
            (b[0] - a[0]).hypot(b[1] - a[1]) < 1.0
        }) {
            return Err(Error::invalid(
                "seed line",
                "two consecutive points less than 1 px apart",
                "consecutive points at least 1 px apart",
            ));
        }
        if let Some(d) = self.outward_deg
            && !(d.is_finite() && d.abs() <= 360.0)
        {
            return Err(Error::invalid("direction", d, "in [-360, 360] degrees"));
        }
        if !(self.sample_px.is_finite() && self.sample_px > 0.0 && self.sample_px <= 2.0) {
            return Err(Error::invalid(
                "seed sample",
                self.sample_px,
                "in (0, 2] px",
            ));
        }
        if !(self.min_crossing_deg.is_finite() && (0.0..90.0).contains(&self.min_crossing_deg)) {
            return Err(Error::invalid(
                "min crossing angle",
                self.min_crossing_deg,
                "in [0, 90) degrees",
            ));
        }
        Ok(())
    }
}

/// The seed line as a polyline with its arc lengths.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct SeedLine {
    points: Vec<[f64; 2]>,
    arcs: Vec<f64>,
}

impl SeedLine {
    pub(crate) fn new(points: &[[f64; 2]]) -> Self {
        let mut arcs = vec![0.0];
        for w in points.windows(2) {
            let a = arcs[arcs.len() - 1];
            arcs.push(a + (w[1][0] - w[0][0]).hypot(w[1][1] - w[0][1]));
        }
        SeedLine {
            points: points.to_vec(),
            arcs,
        }
    }

    pub(crate) fn length(&self) -> f64 {
        self.arcs[self.arcs.len() - 1]
    }

    /// The point at arc `u` and the unit tangent there (image axes).
    pub(crate) fn at(&self, u: f64) -> (f64, f64, f64, f64) {
        let n = self.points.len();
        let k = match self.arcs.iter().position(|&a| a > u) {
            Some(0) => 0,
            Some(k) => k - 1,
            None => n - 2,
        }
        .min(n - 2);
        let ([x0, y0], [x1, y1]) = (self.points[k], self.points[k + 1]);
        let len = self.arcs[k + 1] - self.arcs[k];
        let f = (u - self.arcs[k]) / len;
        let (tx, ty) = ((x1 - x0) / len, (y1 - y0) / len);
        (x0 + f * (x1 - x0), y0 + f * (y1 - y0), tx, ty)
    }

    /// The arc of the point of the line nearest (x, y).
    pub(crate) fn project(&self, x: f64, y: f64) -> f64 {
        let mut best = (f64::INFINITY, 0.0);
        for (k, w) in self.points.windows(2).enumerate() {
            let ([x0, y0], [x1, y1]) = (w[0], w[1]);
            let len = self.arcs[k + 1] - self.arcs[k];
            let (tx, ty) = ((x1 - x0) / len, (y1 - y0) / len);
            let t = ((x - x0) * tx + (y - y0) * ty).clamp(0.0, len);
            let d = (x - x0 - t * tx).hypot(y - y0 - t * ty);
            if d < best.0 {
                best = (d, self.arcs[k] + t);
            }
        }
        best.1
    }
}

/// One whisker found in one frame.
#[derive(Debug, Clone, PartialEq)]
pub struct Detection {
    /// Its centre line from the base (the end toward the face) to the tip, points about a step
    /// apart.
    pub curve: Curve,
    /// Index in `curve` of the point where it crosses the seed line.
    pub crossing: usize,
    /// Arc along the seed line of the crossing (pixels from its first point).
    pub u: f64,
    /// Tangent angle at the crossing, toward the tip (radians, counter-clockwise on the screen).
    pub theta: f64,
    /// Line strength at the crossing (sign·nᵀHn).
    pub strength: f64,
}

impl Detection {
    /// The crossing point (pixels).
    pub fn crossing_point(&self) -> (f64, f64) {
        (self.curve.x[self.crossing], self.curve.y[self.crossing])
    }

    /// The measured curve (points at the spacing, length, base angle, curvature).
    pub fn measure(&self, opt: &TraceOptions) -> Traced {
        let mut t = super::measure::measure_points(&self.curve.x, &self.curve.y, &opt.measure());
        t.bridged_px = self.curve.bridged as f64 * opt.step_px;
        t
    }
}

/// A whisker's two halves from its crossing, before the outward side is known.
struct Halves {
    u: f64,
    strength: f64,
    /// Toward the seed line's positive side (the tangent turned by +90° in image axes) and away.
    plus: Option<Curve>,
    minus: Option<Curve>,
    /// The line's tangent at the crossing toward the positive side (screen radians).
    theta_plus: f64,
}

fn screen_angle(ex: f64, ey: f64) -> f64 {
    (-ey).atan2(ex)
}

/// Which side of the seed line is outward: +1 (the tangent turned by +90° in image axes) or −1.
pub(crate) fn side_of(pad: &PadOptions, seed: &SeedLine) -> Option<f64> {
    let d = pad.outward_deg?.to_radians();
    let (ex, ey) = (d.cos(), -d.sin());
    let (_, _, tx, ty) = seed.at(0.5 * seed.length());
    Some(if ex * -ty + ey * tx >= 0.0 { 1.0 } else { -1.0 })
}

/// The polarity of the whiskers on the seed line: the sign of the Hessian's strongest eigenvalue
/// summed over the tenth of the samples where it is largest in magnitude.
pub(crate) fn find_polarity(
    frame: &Frame,
    roi: &Roi,
    mask: Option<&Mask>,
    opt: &TraceOptions,
    pad: &PadOptions,
) -> Polarity {
    let seed = SeedLine::new(&pad.seed_line);
    let mut k = Kernel::new(opt.sigma_px);
    let n = (seed.length() / pad.sample_px).floor() as usize + 1;
    let mut l: Vec<f64> = (0..n)
        .filter_map(|i| {
            let (x, y, _, _) = seed.at(i as f64 * pad.sample_px);
            if mask.is_some_and(|m| m.covers(x, y)) {
                return None;
            }
            k.jet(frame, roi, x, y).map(|j| j.eigen().0)
        })
        .collect();
    l.sort_by(|a, b| b.abs().total_cmp(&a.abs()));
    let top = l.len().div_ceil(10);
    if l[..top].iter().sum::<f64>() > 0.0 {
        Polarity::Dark
    } else {
        Polarity::Bright
    }
}

/// The crossings of the seed line and both halves of each whisker, in order along the line.
fn halves(
    frame: &Frame,
    roi: &Roi,
    mask: Option<&Mask>,
    opt: &TraceOptions,
    pad: &PadOptions,
    sign: f64,
) -> Vec<Halves> {
    let seed = SeedLine::new(&pad.seed_line);
    let mut kernel = Kernel::new(opt.sigma_px);
    let n = (seed.length() / pad.sample_px).floor() as usize + 1;
    let cos_min = pad.min_crossing_deg.to_radians().cos();
    // Line strength and normal at every sample (NaN: not a line crossing here).
    let samples: Vec<(f64, f64, f64)> = (0..n)
        .map(|i| {
            let (x, y, tx, ty) = seed.at(i as f64 * pad.sample_px);
            if mask.is_some_and(|m| m.covers(x, y)) {
                return (f64::NAN, 0.0, 0.0);
            }
            let Some(j) = kernel.jet(frame, roi, x, y) else {
                return (f64::NAN, 0.0, 0.0);
            };
            let (l1, l2, (nx, ny)) = j.eigen();
            let s = sign * l1;
            // The line's tangent (−ny, nx) against the seed line's.
            let along = (-ny * tx + nx * ty).abs();
            if s > 0.0 && l2.abs() <= opt.max_anisotropy * l1.abs() && along <= cos_min {
                (s, nx, ny)
            } else {
                (f64::NAN, 0.0, 0.0)
            }
        })
        .collect();
    let strongest = samples
        .iter()
        .map(|s| s.0)
        .filter(|s| s.is_finite())
        .fold(0.0f64, f64::max);
    let mut f = Follower::new(&mut kernel, frame, roi, mask, opt, sign, false);
    let reach = 3.0 * opt.sigma_px + 1.0;
    let mut found: Vec<(f64, f64, f64, f64, f64)> = Vec::new();
    for i in 0..n {
        let s = samples[i].0;
        let before = if i > 0 { samples[i - 1].0 } else { f64::NAN };
        let after = if i + 1 < n {
            samples[i + 1].0
        } else {
            f64::NAN
        };
        // A local maximum (the first of a flat top), NaN neighbours counting as lower.
        let peak = s.is_finite()
            && (before.is_nan() || before < s)
            && (after.is_nan() || after <= s)
            && s >= opt.min_strength * strongest;
        if !peak {
            continue;
        }
        let (x, y, _, _) = seed.at(i as f64 * pad.sample_px);
        let (nx, ny) = (samples[i].1, samples[i].2);
        // The line's normal as a tangent angle: the tangent is the normal turned by −90° on the
        // image, (−ny, nx).
        let theta = screen_angle(-ny, nx);
        let Some((qx, qy, strength)) = f.line_point(x, y, theta, 1.0) else {
            continue;
        };
        // Contrast: the level on the line against the extreme level within 3σ + 1 px to each side.
        let Some(on) = f.level(qx, qy) else {
            continue;
        };
        let mut sides = [f64::NEG_INFINITY; 2];
        for (k, side) in [1.0, -1.0].into_iter().enumerate() {
            let mut d = 0.5;
            while d <= reach {
                if let Some(l) = f.level(qx + side * d * nx, qy + side * d * ny) {
                    sides[k] = sides[k].max(sign * (l - on));
                }
                d += 0.5;
            }
        }
        if sides[0] + sides[1] < opt.min_contrast
            || sides[0].min(sides[1]) < 0.25 * opt.min_contrast
        {
            continue;
        }
        let u = seed.project(qx, qy);
        // The same ridge reached from two samples: keep the stronger.
        if let Some(last) = found.last_mut()
            && (last.0 - qx).hypot(last.1 - qy) < 1.0
        {
            if strength > last.2 {
                *last = (qx, qy, strength, u, theta);
            }
            continue;
        }
        found.push((qx, qy, strength, u, theta));
    }
    found
        .into_iter()
        .map(|(x, y, strength, u, theta)| {
            // Orient the tangent toward the seed line's positive side.
            let (_, _, tx, ty) = seed.at(u);
            let (ex, ey) = (theta.cos(), -theta.sin());
            let theta_plus = if ex * -ty + ey * tx >= 0.0 {
                theta
            } else {
                theta + std::f64::consts::PI
            };
            let start = f.base_direction(x, y, theta_plus).unwrap_or(theta_plus);
            let plus = f.follow(x, y, start, None);
            let minus = f.follow(x, y, start + std::f64::consts::PI, None);
            Halves {
                u,
                strength,
                plus,
                minus,
                theta_plus: start,
            }
        })
        .collect()
}

/// Every whisker crossing the seed line of `pad` in `frame`, in order along the seed line, each
/// traced from its base to its tip; `outward` the side of the seed line toward the tips (+1: the
/// seed line's tangent turned by +90° in image axes, −1 the other) or None to take the side on
/// which the traced halves are longer in total. Returns the detections and the side used.
pub fn detect(
    frame: &Frame,
    roi: &Roi,
    mask: Option<&Mask>,
    opt: &TraceOptions,
    pad: &PadOptions,
    polarity: Polarity,
    outward: Option<f64>,
) -> (Vec<Detection>, f64) {
    let sign = match polarity {
        Polarity::Bright => -1.0,
        Polarity::Dark => 1.0,
    };
    let hs = halves(frame, roi, mask, opt, pad, sign);
    let len = |c: &Option<Curve>| c.as_ref().map_or(0, |c| c.x.len());
    let side = outward.unwrap_or_else(|| {
        let (p, m) = hs
            .iter()
            .fold((0, 0), |(p, m), h| (p + len(&h.plus), m + len(&h.minus)));
        if p >= m { 1.0 } else { -1.0 }
    });
    let out = hs
        .into_iter()
        .filter_map(|h| {
            let (inner, outer, theta) = if side > 0.0 {
                (h.minus, h.plus, h.theta_plus)
            } else {
                (h.plus, h.minus, h.theta_plus + std::f64::consts::PI)
            };
            // Both halves start at the ridge point of the crossing; the outer one must leave it.
            let outer = outer?;
            let inner = inner.unwrap_or_else(|| Curve {
                x: vec![outer.x[0]],
                y: vec![outer.y[0]],
                theta: vec![outer.theta[0] + std::f64::consts::PI],
                bridged: 0,
            });
            let k = inner.x.len() - 1;
            let mut c = Curve {
                x: inner.x[1..].iter().rev().copied().collect(),
                y: inner.y[1..].iter().rev().copied().collect(),
                theta: inner.theta[1..]
                    .iter()
                    .rev()
                    .map(|t| t + std::f64::consts::PI)
                    .collect(),
                bridged: inner.bridged + outer.bridged,
            };
            c.x.extend_from_slice(&outer.x);
            c.y.extend_from_slice(&outer.y);
            c.theta.extend_from_slice(&outer.theta);
            Some(Detection {
                curve: c,
                crossing: k,
                u: h.u,
                theta: crate::numeric::angle::wrap(theta),
                strength: h.strength,
            })
        })
        .collect();
    (out, side)
}

/// The whiskers of a pad through a recording: every whisker found afresh in each frame
/// ([`detect`], in parallel over the frames), then linked to the whiskers of the frames before
/// ([`super::link::Linker`], in order). The whiskers reported are fixed by the first frame: the
/// detected whisker nearest each base point given, or every whisker detected in it, in order along
/// the seed line.
#[derive(Debug, Clone)]
pub struct PadTracer {
    options: TraceOptions,
    pad: PadOptions,
    roi: Roi,
    width: usize,
    height: usize,
    polarity: Option<Polarity>,
    side: Option<f64>,
    linker: super::link::Linker,
    bases: Vec<[f64; 2]>,
    /// The identities reported, and each one's base in the first frame.
    selected: Option<Vec<(usize, [f64; 2])>>,
    mask: Option<std::sync::Arc<Mask>>,
}

/// Largest distance from a base point given to the whisker chosen for it in the first frame
/// (pixels).
pub const MAX_BASE_DISTANCE_PX: f64 = 10.0;

impl PadTracer {
    /// A tracer of the pad crossing `pad.seed_line` in `width × height` frames; `bases` (possibly
    /// empty) choose the whiskers reported.
    pub fn new(
        pad: PadOptions,
        options: TraceOptions,
        link: super::link::LinkOptions,
        bases: &[[f64; 2]],
        width: usize,
        height: usize,
    ) -> Result<Self> {
        options.check()?;
        pad.check()?;
        let roi = match options.roi {
            Some(r) => Roi::new(r.x0, r.y0, r.x1, r.y1, width, height)?,
            None => Roi::new(0, 0, width, height, width, height)?,
        };
        if let Some(b) = bases.iter().find(|b| !b.iter().all(|v| v.is_finite())) {
            return Err(Error::invalid(
                "base",
                format!("{},{}", b[0], b[1]),
                "finite pixel coordinates",
            ));
        }
        let linker = super::link::Linker::new(&pad.seed_line, link)?;
        Ok(PadTracer {
            side: side_of(&pad, &SeedLine::new(&pad.seed_line)),
            polarity: options.polarity,
            options,
            pad,
            roi,
            width,
            height,
            linker,
            bases: bases.to_vec(),
            selected: None,
            mask: None,
        })
    }

    /// The same tracer with a face mask ([`Mask`]) of the frames' size.
    pub fn with_mask(mut self, mask: Mask) -> Result<Self> {
        mask.check_size(self.width, self.height)?;
        self.mask = Some(std::sync::Arc::new(mask));
        Ok(self)
    }

    /// The polarity used (None before the first frame when it is found from the image).
    pub fn polarity(&self) -> Option<Polarity> {
        self.polarity
    }

    /// The base (inner end, in the first frame) of each whisker reported; None before the first
    /// frame.
    pub fn bases(&self) -> Option<Vec<[f64; 2]>> {
        self.selected
            .as_ref()
            .map(|s| s.iter().map(|&(_, b)| b).collect())
    }

    /// Whiskers known so far, reported or not.
    pub fn known(&self) -> usize {
        self.linker.known()
    }

    /// Every reported whisker in `frames`, in order: one row per frame, NaN and `lost` where a
    /// whisker has no detection linked to it.
    pub fn trace_batch(&mut self, frames: &[Frame]) -> Result<Vec<Vec<Traced>>> {
        use rayon::prelude::*;
        for f in frames {
            if (f.width(), f.height()) != (self.width, self.height) {
                return Err(Error::invalid(
                    "frame size",
                    format!("{}x{}", f.width(), f.height()),
                    format!("{}x{} as the tracer's", self.width, self.height),
                ));
            }
        }
        let Some(first) = frames.first() else {
            return Ok(Vec::new());
        };
        let polarity = *self.polarity.get_or_insert_with(|| {
            find_polarity(
                first,
                &self.roi,
                self.mask.as_deref(),
                &self.options,
                &self.pad,
            )
        });
        let (opt, pad, roi, mask) = (&self.options, &self.pad, &self.roi, self.mask.as_deref());
        if self.side.is_none() {
            self.side = Some(detect(first, roi, mask, opt, pad, polarity, None).1);
        }
        let side = self.side;
        let found: Vec<Vec<Detection>> = frames
            .par_iter()
            .map(|f| detect(f, roi, mask, opt, pad, polarity, side).0)
            .collect();
        let mut rows = Vec::with_capacity(frames.len());
        for (k, dets) in found.iter().enumerate() {
            // The first transition looks at the third frame (`link_ahead`), which the first batch
            // holds unless the range is shorter.
            let ids = self
                .linker
                .link_ahead(dets, found.get(k + 1).map(Vec::as_slice));
            if self.selected.is_none() {
                self.selected = Some(self.select(dets, &ids)?);
            }
            let selected = self.selected.as_ref().map_or(&[][..], Vec::as_slice);
            rows.push(
                selected
                    .iter()
                    .map(|&(id, _)| {
                        ids.iter()
                            .position(|&i| i == id)
                            .map_or_else(Traced::lost, |j| dets[j].measure(opt))
                    })
                    .collect(),
            );
        }
        Ok(rows)
    }

    /// The whiskers reported, chosen in the first frame.
    fn select(&self, dets: &[Detection], ids: &[usize]) -> Result<Vec<(usize, [f64; 2])>> {
        let base = |d: &Detection| [d.curve.x[0], d.curve.y[0]];
        if self.bases.is_empty() {
            if dets.is_empty() {
                return Err(Error::invalid(
                    "seed line",
                    "no whisker crossing it in the first frame",
                    "a line across the whiskers, a little away from the face",
                ));
            }
            return Ok(dets.iter().zip(ids).map(|(d, &id)| (id, base(d))).collect());
        }
        let mut out: Vec<(usize, [f64; 2])> = Vec::new();
        for b in &self.bases {
            let nearest = dets
                .iter()
                .enumerate()
                .map(|(j, d)| {
                    let dist = d
                        .curve
                        .x
                        .iter()
                        .zip(&d.curve.y)
                        .map(|(x, y)| (x - b[0]).hypot(y - b[1]))
                        .fold(f64::INFINITY, f64::min);
                    (dist, j)
                })
                .min_by(|p, q| p.0.total_cmp(&q.0).then(p.1.cmp(&q.1)));
            let Some((dist, j)) = nearest.filter(|(d, _)| *d <= MAX_BASE_DISTANCE_PX) else {
                return Err(Error::invalid(
                    "base",
                    format!("{},{}", b[0], b[1]),
                    format!(
                        "within {MAX_BASE_DISTANCE_PX} px of a whisker crossing the seed line in \
                         the first frame ({} found)",
                        dets.len()
                    ),
                ));
            };
            if out.iter().any(|&(id, _)| id == ids[j]) {
                return Err(Error::invalid(
                    "base",
                    format!("{},{}", b[0], b[1]),
                    format!(
                        "a point of its own whisker (the whisker {dist:.1} px away is another base's)"
                    ),
                ));
            }
            out.push((ids[j], base(&dets[j])));
        }
        Ok(out)
    }
}
