//! Whiskers of a pad traced as curves, in any orientation: from a base (follicle) point per
//! whisker, a ridge detector at the whisker's scale ([`ridge`], Steger 1998) followed step by step
//! along the tangent until the contrast vanishes ([`follow`]), with the previous frame's curve as the
//! guess of the next, then points at a fixed arc spacing, the traced length, the base angle and the
//! curvature ([`measure`]). A whisker that cannot be found is NaN in that frame, never guessed.
//!
//! Centre lines that another tracker drew are measured the same way ([`measure_polyline`]); the
//! unlabelled segments of a frame (Janelia whisk's) are told apart by their base or label
//! ([`identity`]); the base torque of a curvature change is [`torque`].
//!
//! Conventions: pixel centres at integer coordinates, x right and y down; angles counter-clockwise
//! from +x as the image is displayed; curvature κ = dθ/ds, positive for a whisker bending
//! counter-clockwise on the screen.
//!
//! ```
//! use vibrissa::render::{Camera, CurvatureLaw, PadRenderer, PadScene, PadWhisker, WhiskerShape};
//! use vibrissa::trace::{Seed, TraceOptions, Tracer};
//! use vibrissa::track::Frame;
//! let mut camera = Camera::paper(120, 80);
//! camera.seed = 1;
//! let shape = WhiskerShape {
//!     base_x: 10.0, base_y: 40.0, angle_deg: 10.0, length_px: 90.0,
//!     curvature: CurvatureLaw { base_per_px: 0.004, slope_per_px2: 0.0 },
//!     base_half_width_px: 1.5, tip_half_width_px: 1.0,
//! };
//! let scene = PadScene { camera, fps: 500.0, gradient: [0.0; 2], vignette: 0.0,
//!                        whiskers: vec![PadWhisker::still(shape)], face: None };
//! let mut frame = Frame::default();
//! PadRenderer::new(scene).unwrap().render(0, &mut frame).unwrap();
//! let seeds = [Seed { base_x: 10.0, base_y: 40.0, direction_deg: None }];
//! let mut tracer = Tracer::new(&seeds, TraceOptions::default(), 120, 80).unwrap();
//! let traced = tracer.trace(&frame).unwrap();
//! assert!(traced[0].length_px > 80.0);
//! assert!((traced[0].angle_deg - 10.0).abs() < 1.0);
//! ```

pub mod follow;
pub mod identity;
pub mod link;
pub mod measure;
pub mod pad;
pub mod ridge;
pub mod torque;

pub use follow::Curve;
pub use identity::{Assignment, Candidate, Identity, assign};
pub use link::{LinkOptions, Linker};
pub use measure::{CurvatureAt, Interpolation, MeasureOptions, measure_polyline};
pub use pad::{Detection, PadOptions, PadTracer};
pub use torque::CurvatureTorque;

use crate::error::{Error, Result};
use crate::track::{Frame, Polarity, Roi};
use follow::Follower;
use ridge::Kernel;

/// Pixels that no whisker is traced on: a face mask. A traced point whose nearest pixel is masked
/// ends the trace there, as the edge of the region does, and no whisker is looked for on a masked
/// pixel (the bases of [`Tracer`], the seed line of [`PadTracer`]). The ridge detector's window may
/// still reach into the mask by 3σ, so a mask drawn a few pixels beyond the face keeps the face's
/// edge out of the traces.
#[derive(Debug, Clone, PartialEq)]
pub struct Mask {
    width: usize,
    height: usize,
    masked: Vec<bool>,
}

impl Mask {
    /// A mask of `width × height` pixels, row by row (`masked[y · width + x]`, true: masked).
    pub fn new(width: usize, height: usize, masked: Vec<bool>) -> Result<Self> {
        if width == 0 || height == 0 || masked.len() != width * height {
            return Err(Error::invalid(
                "mask",
                format!("{} values for {width}x{height}", masked.len()),
                "width x height values, both at least 1",
            ));
        }
        Ok(Mask {
            width,
            height,
            masked,
        })
    }

    /// Its size, width × height.
    pub fn size(&self) -> (usize, usize) {
        (self.width, self.height)
    }

    /// Whether the pixel nearest (x, y) is masked (false outside the mask's frame).
    pub fn covers(&self, x: f64, y: f64) -> bool {
        let (i, j) = (x.round(), y.round());
        if !(i >= 0.0 && j >= 0.0 && i < self.width as f64 && j < self.height as f64) {
            return false;
        }
        self.masked[j as usize * self.width + i as usize]
    }

    /// The fraction of the pixels masked.
    pub fn fraction(&self) -> f64 {
        self.masked.iter().filter(|&&m| m).count() as f64 / self.masked.len() as f64
    }

    /// Checks that the mask is of `width × height` frames.
    pub(crate) fn check_size(&self, width: usize, height: usize) -> Result<()> {
        if (self.width, self.height) != (width, height) {
            return Err(Error::invalid(
                "mask",
                format!("{}x{}", self.width, self.height),
                format!("{width}x{height}, the frames' size"),
            ));
        }
        Ok(())
    }
}

/// A whisker to trace: its base and, optionally, a rough direction toward the tip.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Seed {
    /// Base column (pixels): a point on the whisker near its follicle.
    pub base_x: f64,
    /// Base row (pixels).
    pub base_y: f64,
    /// Rough direction from the base toward the tip (degrees, counter-clockwise from +x on the
    /// screen); None: the line's direction at the base, toward the longer trace.
    pub direction_deg: Option<f64>,
}

/// How to trace and what to measure.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TraceOptions {
    /// σ of the ridge detector (pixels): about the whisker's half-width or more (Steger: σ ≥ w/√3
    /// for a line of half-width w); default 1.5.
    pub sigma_px: f64,
    /// Step along the tangent (pixels); default 1.
    pub step_px: f64,
    /// Whisker brighter or darker than the background; None: from the image at the bases.
    pub polarity: Option<Polarity>,
    /// Least ridge strength, as a fraction of the strength near the base; default 0.25.
    pub min_strength: f64,
    /// Least contrast of the whisker at its base over its surroundings (stored units); default 10.
    pub min_contrast: f64,
    /// Largest correction across the line from the predicted point (pixels); default 0.2.
    pub max_offset_px: f64,
    /// Largest correction at the base point, from the given base or the last base found (pixels);
    /// default 3.
    pub base_reach_px: f64,
    /// How far the base may move from the given base over the recording (pixels): each frame's
    /// base is sought from the previous frame's, along the normal of the whisker's tangent at the
    /// base in the first frame (the base line), so that the trace stays on a whisker whose base
    /// moves with the pad (a real recording: 15 px took 25 % of WhiskiWrap's test_video2 where 19 % were
    /// traced from the fixed base); 0: always from the given base, the default (on rendered pads,
    /// whose bases stay put, following made the trace worse at 4 DN of noise).
    pub base_follow_px: f64,
    /// Largest correction when the ridge comes back after a gap (pixels); default 0.75.
    pub recover_reach_px: f64,
    /// Largest angle between the Hessian's normal and the predicted normal (degrees); default 10.
    pub max_normal_deg: f64,
    /// Largest |λ₂|/|λ₁| of a line point (a junction or crossing is above); default 0.5.
    pub max_anisotropy: f64,
    /// Largest difference of the levels on the two sides of the line, as a fraction of its
    /// contrast, before a neighbour is taken to pull the ridge and the trace coasts; default 0.15.
    pub max_asymmetry: f64,
    /// Longest gap bridged along the prediction (pixels of arc); default 60.
    pub max_gap_px: f64,
    /// Arc of the trace before a gap whose fitted parabola gives the direction and curvature to
    /// coast on (pixels); default 30.
    pub fit_span_px: f64,
    /// Good steps needed after a gap before it is bridged; default 6.
    pub recover_steps: usize,
    /// Largest difference between the direction of the line found after a gap and the direction
    /// coasted along (degrees); default 2.
    pub max_recover_turn_deg: f64,
    /// Steps of the chord that gives the tangent; default 8.
    pub chord_steps: usize,
    /// Largest curvature expected (1/px); default 0.1.
    pub max_curvature_per_px: f64,
    /// Longest trace (pixels); default 10 000.
    pub max_length_px: f64,
    /// Output spacing of the points along the arc (pixels); default 1.
    pub spacing_px: f64,
    /// Arc from the base over which the base angle is fitted (pixels); default 20.
    pub angle_span_px: f64,
    /// Where the curvature is measured; default the mean over 5..55 px from the base.
    pub curvature_at: CurvatureAt,
    /// Region searched; None: the whole frame.
    pub roi: Option<Roi>,
}

impl Default for TraceOptions {
    fn default() -> Self {
        TraceOptions {
            sigma_px: 1.5,
            step_px: 1.0,
            polarity: None,
            min_strength: 0.25,
            min_contrast: 10.0,
            max_offset_px: 0.2,
            base_reach_px: 3.0,
            base_follow_px: 0.0,
            recover_reach_px: 0.75,
            max_normal_deg: 10.0,
            max_anisotropy: 0.5,
            max_asymmetry: 0.15,
            max_gap_px: 60.0,
            fit_span_px: 30.0,
            recover_steps: 6,
            max_recover_turn_deg: 2.0,
            chord_steps: 8,
            max_curvature_per_px: 0.1,
            max_length_px: 10_000.0,
            spacing_px: 1.0,
            angle_span_px: 20.0,
            curvature_at: CurvatureAt::Interval {
                from_px: 5.0,
                to_px: 55.0,
            },
            roi: None,
        }
    }
}

impl TraceOptions {
    fn check(&self) -> Result<()> {
        let pos = |name: &str, v: f64, hi: f64| {
            if v.is_finite() && v > 0.0 && v <= hi {
                Ok(())
            } else {
                Err(Error::invalid(name, v, format!("in (0, {hi}]")))
            }
        };
        self.measure().check()?;
        pos("sigma", self.sigma_px, 20.0)?;
        pos("step", self.step_px, 10.0)?;
        pos("max offset", self.max_offset_px, 10.0)?;
        pos("base reach", self.base_reach_px, 50.0)?;
        if !(self.base_follow_px.is_finite() && (0.0..=1000.0).contains(&self.base_follow_px)) {
            return Err(Error::invalid(
                "base follow",
                self.base_follow_px,
                "in [0, 1000] px",
            ));
        }
        pos("recover reach", self.recover_reach_px, 10.0)?;
        pos("max normal angle", self.max_normal_deg, 90.0)?;
        pos("max anisotropy", self.max_anisotropy, 1.0)?;
        pos("max gap", self.max_gap_px, 1000.0)?;
        pos("max asymmetry", self.max_asymmetry, 10.0)?;
        pos("max recover turn", self.max_recover_turn_deg, 90.0)?;
        pos("fit span", self.fit_span_px, 1000.0)?;
        pos("max curvature", self.max_curvature_per_px, 10.0)?;
        pos("max length", self.max_length_px, 1e6)?;
        if !(self.min_strength.is_finite() && (0.0..1.0).contains(&self.min_strength)) {
            return Err(Error::invalid(
                "min strength",
                self.min_strength,
                "in [0, 1)",
            ));
        }
        if !(self.min_contrast.is_finite() && (0.0..=65535.0).contains(&self.min_contrast)) {
            return Err(Error::invalid(
                "min contrast",
                self.min_contrast,
                "in [0, 65535] stored units",
            ));
        }
        if self.recover_steps == 0 || self.chord_steps == 0 {
            return Err(Error::invalid(
                "recover steps, chord steps",
                format!("{}, {}", self.recover_steps, self.chord_steps),
                "≥ 1",
            ));
        }
        Ok(())
    }

    /// What is measured on the traced curves: the spacing, angle span and curvature arc of these
    /// options, between the followed points in straight pieces.
    pub fn measure(&self) -> MeasureOptions {
        MeasureOptions {
            spacing_px: self.spacing_px,
            angle_span_px: self.angle_span_px,
            curvature_at: self.curvature_at,
            interpolation: Interpolation::Linear,
        }
    }
}

/// One whisker in one frame.
#[derive(Debug, Clone, PartialEq)]
pub struct Traced {
    /// Columns of the points at arcs 0, spacing, 2·spacing, … ≤ the traced length (pixels).
    pub x: Vec<f64>,
    /// Rows of the points (pixels).
    pub y: Vec<f64>,
    /// Traced arc length (pixels); NaN when lost.
    pub length_px: f64,
    /// Base angle (degrees); NaN when lost.
    pub angle_deg: f64,
    /// Curvature at the arc asked (1/px); NaN when lost or traced shorter.
    pub curvature_per_px: f64,
    /// Arc bridged across gaps (crossings) rather than measured (pixels).
    pub bridged_px: f64,
    /// No line point found at the base.
    pub lost: bool,
}

impl Traced {
    /// A whisker not found in a frame: no points, NaN measures, `lost`.
    pub fn lost() -> Self {
        Traced {
            x: Vec::new(),
            y: Vec::new(),
            length_px: f64::NAN,
            angle_deg: f64::NAN,
            curvature_per_px: f64::NAN,
            bridged_px: f64::NAN,
            lost: true,
        }
    }
}

/// Traces whiskers frame after frame, each frame starting from the previous frame's curves.
#[derive(Debug, Clone)]
pub struct Tracer {
    seeds: Vec<Seed>,
    options: TraceOptions,
    roi: Roi,
    width: usize,
    height: usize,
    polarity: Option<Polarity>,
    /// The tangent at the base found once per whisker (radians), when no direction is given.
    directions: Vec<Option<f64>>,
    previous: Vec<Option<Curve>>,
    /// The last base found per whisker.
    anchors: Vec<Option<Anchor>>,
    mask: Option<std::sync::Arc<Mask>>,
}

impl Tracer {
    /// A tracer of the whiskers at `seeds` in `width × height` frames.
    pub fn new(seeds: &[Seed], options: TraceOptions, width: usize, height: usize) -> Result<Self> {
        options.check()?;
        let roi = match options.roi {
            Some(r) => Roi::new(r.x0, r.y0, r.x1, r.y1, width, height)?,
            None => Roi::new(0, 0, width, height, width, height)?,
        };
        if seeds.is_empty() {
            return Err(Error::invalid("base", "none", "at least one --base X,Y"));
        }
        for s in seeds {
            let inside = s.base_x >= roi.x0 as f64
                && s.base_x <= roi.x1 as f64 - 1.0
                && s.base_y >= roi.y0 as f64
                && s.base_y <= roi.y1 as f64 - 1.0;
            if !inside {
                return Err(Error::invalid(
                    "base",
                    format!("{},{}", s.base_x, s.base_y),
                    format!(
                        "a point inside the region {},{},{},{}",
                        roi.x0, roi.y0, roi.x1, roi.y1
                    ),
                ));
            }
            if let Some(d) = s.direction_deg
                && !(d.is_finite() && d.abs() <= 360.0)
            {
                return Err(Error::invalid("direction", d, "in [-360, 360] degrees"));
            }
        }
        Ok(Tracer {
            seeds: seeds.to_vec(),
            options,
            roi,
            width,
            height,
            polarity: options.polarity,
            directions: seeds
                .iter()
                .map(|s| s.direction_deg.map(f64::to_radians))
                .collect(),
            previous: vec![None; seeds.len()],
            anchors: vec![None; seeds.len()],
            mask: None,
        })
    }

    /// The same tracer with a face mask ([`Mask`]) of the frames' size; no base may be masked.
    pub fn with_mask(mut self, mask: Mask) -> Result<Self> {
        mask.check_size(self.width, self.height)?;
        if let Some(s) = self.seeds.iter().find(|s| mask.covers(s.base_x, s.base_y)) {
            return Err(Error::invalid(
                "base",
                format!("{},{}", s.base_x, s.base_y),
                "a point outside the mask (the whisker's base just beyond the face)",
            ));
        }
        self.mask = Some(std::sync::Arc::new(mask));
        Ok(self)
    }

    /// The options.
    pub fn options(&self) -> &TraceOptions {
        &self.options
    }

    /// The polarity used (None before the first frame when it is found from the image).
    pub fn polarity(&self) -> Option<Polarity> {
        self.polarity
    }

    fn check_frame(&self, frame: &Frame) -> Result<()> {
        if (frame.width(), frame.height()) != (self.width, self.height) {
            return Err(Error::invalid(
                "frame size",
                format!("{}x{}", frame.width(), frame.height()),
                format!("{}x{} as the tracer's", self.width, self.height),
            ));
        }
        Ok(())
    }

    /// The polarity from the sign of the Hessian's strongest eigenvalue at the bases, summed.
    fn find_polarity(&self, frame: &Frame) -> Polarity {
        let mut k = Kernel::new(self.options.sigma_px);
        let sum: f64 = self
            .seeds
            .iter()
            .filter_map(|s| k.jet(frame, &self.roi, s.base_x, s.base_y))
            .map(|j| j.eigen().0)
            .sum();
        if sum > 0.0 {
            Polarity::Dark
        } else {
            Polarity::Bright
        }
    }

    /// Traces every whisker in `frame` (in parallel over the whiskers).
    pub fn trace(&mut self, frame: &Frame) -> Result<Vec<Traced>> {
        let mut out = self.trace_batch(std::slice::from_ref(frame))?;
        Ok(out.pop().unwrap_or_default())
    }

    /// Traces every whisker in `frames`, in order (each frame from the previous one's curves), in
    /// parallel over the whiskers: one row of traces per frame.
    pub fn trace_batch(&mut self, frames: &[Frame]) -> Result<Vec<Vec<Traced>>> {
        for f in frames {
            self.check_frame(f)?;
        }
        let Some(first) = frames.first() else {
            return Ok(Vec::new());
        };
        let polarity = match self.polarity {
            Some(p) => p,
            None => self.find_polarity(first),
        };
        self.polarity = Some(polarity);
        let sign = match polarity {
            Polarity::Bright => -1.0,
            Polarity::Dark => 1.0,
        };
        let (opt, roi, mask) = (self.options, self.roi, self.mask.as_deref());
        let mut columns: Vec<Vec<Traced>> =
            vec![vec![Traced::lost(); frames.len()]; self.seeds.len()];
        let chains = self
            .seeds
            .iter()
            .zip(self.previous.iter_mut().zip(self.directions.iter_mut()))
            .zip(self.anchors.iter_mut().zip(columns.iter_mut()));
        rayon::scope(|scope| {
            for ((&seed, (prev, dir)), (anchor, out)) in chains {
                let chain = Chain {
                    seed,
                    prev,
                    dir,
                    anchor,
                    kernel: Kernel::new(opt.sigma_px),
                    opt: &opt,
                    roi: &roi,
                    mask,
                    sign,
                };
                scope.spawn(move |s| chain.run(s, frames, out));
            }
        });
        Ok((0..frames.len())
            .map(|i| columns.iter().map(|c| c[i].clone()).collect())
            .collect())
    }
}

/// Frames traced by one task of a whisker's chain: small enough that an idle thread can take the
/// rest of a chain over (five whiskers on two cores would otherwise split 3 : 2), large enough to
/// keep the tasks' overhead small.
const CHAIN_FRAMES: usize = 8;

/// One whisker through a batch of frames, in order, `CHAIN_FRAMES` at a time: each piece is a
/// task that spawns the next, so that the whiskers' chains move between threads where the work is
/// uneven, while each whisker still sees its frames one after the other (the results do not
/// depend on the threads).
struct Chain<'a> {
    seed: Seed,
    prev: &'a mut Option<Curve>,
    dir: &'a mut Option<f64>,
    anchor: &'a mut Option<Anchor>,
    kernel: Kernel,
    opt: &'a TraceOptions,
    roi: &'a Roi,
    mask: Option<&'a Mask>,
    sign: f64,
}

impl<'a> Chain<'a> {
    fn run<'s>(mut self, scope: &rayon::Scope<'s>, frames: &'s [Frame], out: &'s mut [Traced])
    where
        'a: 's,
    {
        let k = CHAIN_FRAMES.min(frames.len());
        let (now, later) = frames.split_at(k);
        let (out_now, out_later) = out.split_at_mut(k);
        for (frame, slot) in now.iter().zip(out_now) {
            let mut f = Follower::new(
                &mut self.kernel,
                frame,
                self.roi,
                self.mask,
                self.opt,
                self.sign,
                true,
            );
            let curve = trace_one(&mut f, self.seed, self.dir, self.prev.as_ref(), self.anchor);
            *slot = measure_curve(curve.as_ref(), self.opt);
            *self.prev = curve.filter(|c| c.x.len() > 1);
        }
        if !later.is_empty() {
            scope.spawn(move |s| self.run(s, later, out_later));
        }
    }
}

/// Where the base of a whisker was found last, as its distance from the given base along the base
/// line: the normal of the whisker's tangent at the base in the first frame it was found (so that
/// the base moves across the whisker, never along it).
#[derive(Debug, Clone, Copy, PartialEq)]
struct Anchor {
    /// Signed distance from the given base along `(nx, ny)` (pixels).
    offset: f64,
    /// The base line's unit normal, in image axes.
    nx: f64,
    ny: f64,
}

/// One whisker in one frame: from the previous curve's base tangent, else the direction given or
/// found once (the longer of the two orientations of the line at the base). The base is sought
/// from the point of the base line where it was found last (`anchor`, within `base_follow_px` of
/// the given base), else from the given base.
fn trace_one(
    f: &mut Follower<'_>,
    seed: Seed,
    dir: &mut Option<f64>,
    prev: Option<&Curve>,
    anchor: &mut Option<Anchor>,
) -> Option<Curve> {
    let (x, y) = anchor.map_or((seed.base_x, seed.base_y), |a| {
        (seed.base_x + a.offset * a.nx, seed.base_y + a.offset * a.ny)
    });
    let curve = if let Some(p) = prev {
        let t = p.theta.get(1).copied().unwrap_or(p.theta[0]);
        let start = f.base_direction(x, y, t).unwrap_or(t);
        f.follow(x, y, start, Some(p))
    } else {
        match *dir {
            Some(d) => {
                let start = f.base_direction(x, y, d).unwrap_or(d);
                f.follow(x, y, start, None)
            }
            None => {
                let t = f.base_direction(x, y, 0.0)?;
                let a = f.follow(x, y, t, None);
                let b = f.follow(x, y, t + std::f64::consts::PI, None);
                let len = |c: &Option<Curve>| c.as_ref().map_or(0, |c| c.x.len());
                let best = if len(&b) > len(&a) { b } else { a };
                if let Some(c) = &best
                    && c.x.len() > 5
                {
                    *dir = Some(c.theta[1]);
                }
                best
            }
        }
    };
    let follow = f.opt.base_follow_px;
    if let Some(c) = &curve
        && c.x.len() > 1
        && follow > 0.0
    {
        let (nx, ny) =
            anchor.map_or_else(|| (-c.theta[0].sin(), -c.theta[0].cos()), |a| (a.nx, a.ny));
        let offset = (c.x[0] - seed.base_x) * nx + (c.y[0] - seed.base_y) * ny;
        if offset.abs() <= follow {
            *anchor = Some(Anchor { offset, nx, ny });
        }
    }
    curve
}

/// Points at the output spacing, length, base angle and curvature of a followed curve.
fn measure_curve(curve: Option<&Curve>, opt: &TraceOptions) -> Traced {
    let Some(c) = curve else {
        return Traced::lost();
    };
    let mut t = measure::measure_points(&c.x, &c.y, &opt.measure());
    t.bridged_px = c.bridged as f64 * opt.step_px;
    t
}

/// Either mode of `vibrissa trace`: each whisker followed from its base ([`Tracer`]), or the whole
/// pad found on a seed line in every frame and linked across frames ([`PadTracer`]); what the CLI
/// and the Python package drive alike.
#[derive(Debug, Clone)]
pub enum AnyTracer {
    /// Each whisker followed from its base point.
    Follow(Tracer),
    /// The whole pad, from a seed line.
    Pad(PadTracer),
}

impl AnyTracer {
    /// The next frames of the recording, in order: one row of whiskers per frame.
    pub fn trace_batch(&mut self, frames: &[Frame]) -> Result<Vec<Vec<Traced>>> {
        match self {
            AnyTracer::Follow(t) => t.trace_batch(frames),
            AnyTracer::Pad(t) => t.trace_batch(frames),
        }
    }

    /// The polarity used, once known (chosen from the first frame when automatic).
    pub fn polarity(&self) -> Option<Polarity> {
        match self {
            AnyTracer::Follow(t) => t.polarity(),
            AnyTracer::Pad(t) => t.polarity(),
        }
    }

    /// The same tracer with a face mask ([`Tracer::with_mask`], [`PadTracer::with_mask`]).
    pub fn with_mask(self, mask: Mask) -> Result<Self> {
        Ok(match self {
            AnyTracer::Follow(t) => AnyTracer::Follow(t.with_mask(mask)?),
            AnyTracer::Pad(t) => AnyTracer::Pad(t.with_mask(mask)?),
        })
    }
}

#[cfg(test)]
mod tests;
