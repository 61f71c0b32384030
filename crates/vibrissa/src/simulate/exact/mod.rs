//! The simulator with exact geometry (issue 16, item 3): large deflections of the whisker, an
//! optional rest curvature, and poles at their true positions in the plane, met and slid along by
//! the deformed whisker. `geometry = "exact"` in an experiment file; [`Geometry::Exact`] here.
//!
//! # Model
//! The planar inextensible Euler–Bernoulli (Kirchhoff) rod of the quasi-static elastica
//! ([`crate::elastica`]), now with its inertia: arc length σ ∈ [0, ℓ], ℓ = L(1 − s_tip), bending
//! stiffness EI(σ) = E(s)π(b·s)⁴/4, linear density ρπ(b·s)², s = 1 − σ/L, rest shape ψ(σ) (straight,
//! or the parabola y = a·x² of the literature), clamped at the follicle (the origin) to the angle
//! φ(t) of the base motion. Frame: the rest whisker's base tangent along +x at φ = 0, angles
//! counterclockwise (protraction toward +y), as in `vibrissa elastica`. Rotary inertia and shear are
//! neglected (Euler–Bernoulli, as Eq. 1).
//!
//! # Discretization ([`chain`])
//! n rigid segments (`Model::elements`, 100 by default) with absolute angles θᵢ, rotational springs
//! of the exact cell compliance at the nodes, masses lumped at the nodes. The bending energy is
//! exactly quadratic in the angles, so the geometric nonlinearity is all in the kinematics; the
//! discretization converges as h² (tested against the conical eigenfrequencies and the elastica).
//!
//! # Contacts ([`contact`])
//! Frictionless poles. Each pole finds its foot on the deformed chain (the nearest point of the
//! polyline); its signed gap g along the normal there must stay ≥ 0. A contact is a constraint
//! g = 0 with its force as Lagrange multiplier λ, normal to the whisker at the foot, which slides
//! freely along it (the foot is recomputed at every evaluation: no friction). Onset: the step in
//! which a pole penetrates is taken again to the instant of touch (regula falsi on the
//! penetration, to 10⁻³ of the step's), and there the impact is perfectly plastic, as in the
//! linear simulator: the velocity jumps by the impulse along the constraint gradient G that brings
//! the gap rate to zero (Gauss's principle, M⁻¹Gᵀ). Release: at the end of a step whose force
//! pulls (λ < 0; not for `release = false`, the pinned contact of the paper's Eq. 6), or when the
//! foot passes the tip (the whisker slips off). Contacts that chatter faster than the step (200
//! events within one step) stop the run with an error.
//!
//! # Dead loads
//! [`PointLoad`]: a force of fixed direction at a material point (arc σ_F), rising as a raised
//! cosine and held. It enters the equations of motion as node forces by its virtual work on the
//! rigid segment that holds σ_F (split in the ratio of the arcs), and through them the geometric
//! term of the Newton matrix; it needs no constraint. Checked against PyElastica's large push and
//! by the energy balance (`tests.rs`).
//!
//! # Damping
//! As the linear simulator: modal, ζ of the whisker on every mode of the current set of held
//! contacts, below `max_frequency` (default the output Nyquist frequency), acting on the velocity
//! relative to the quasi-static motion of the base's rotation with those contacts held. The modes
//! are those of the chain linearized at the configuration where the set first began (K and M(θ) in
//! the null space of the contacts' gradients), computed once per set of (pole, segment of the
//! contact point) and reused when the whisker returns to it (bounces, whisking cycles). Above
//! `max_frequency`, where the linear simulator has no modes, a stiffness-proportional part
//! β_K·K damps each mode at ζ·ω/ω_max (the modal part is reduced below the limit so that each kept
//! mode has exactly ζ). With ζ = 0 nothing is damped but the integrator's ρ∞.
//!
//! # Time integration ([`runner`])
//! The generalized-α method (Chung & Hulbert 1993, in the form of Arnold & Brüls 2007 for
//! nonlinear systems): second order, unconditionally stable, with the high-frequency spectral radius
//! ρ∞ (`spectral_radius`, 0.8 by default) controlling the numerical dissipation of the modes that
//! the step cannot resolve. Each step solves the equations of motion at the step's end by Newton's
//! method on the accelerations; the Newton matrix β′M(θ) + K + (geometric terms), M(θ) with the
//! centripetal terms of the step's θ̇(θ) (`Kinematics::include_rates`), is solved in O(n) by an
//! articulated-body sweep, each active contact adds a rank-one term and the modal damping a
//! low-rank one (Woodbury); where that iteration does not converge, it is tried again with the mass
//! matrix alone before the step is halved. A step is accepted only if the iteration converges to a state that
//! creates no energy (beyond 1 % of the step's start energy and work: another root of the step's
//! equations, far from the start, is refused); a refused step is taken again as two half steps,
//! down to 1/64 of the output step. A held contact keeps the small gap left by its located onset
//! rather than closing it within one step (which would be an impulse that creates energy ∝ 1/dt).
//!
//! # Limits
//! Planar only, no friction, point poles (no radius), one contact point per pole, Euler–Bernoulli
//! (no rotary inertia, no shear), rigid clamp (no follicle), uniform or varying E as the linear
//! simulator; contacts are checked at the steps (a graze shorter than a step can be missed); a
//! release is placed at the instant where the force, interpolated linearly over its step, vanished,
//! but the state is let go at the step's end. The bounces after an impact depend on the modes above
//! `max_frequency`, as the linear simulator's do on its truncation (docs/simulator.md).

mod chain;
mod contact;
mod runner;
#[cfg(test)]
mod tests;

use super::program::{Object, Side, piece_at};
use crate::elastica::RestShape;
use crate::error::{Error, Result};

/// Geometry of the simulator.
#[derive(Debug, Clone, Default, PartialEq)]
pub enum Geometry {
    /// The paper's linear model: small deflections, objects at fixed s_c = 1 − d/L.
    #[default]
    Linear,
    /// Large deflections, rest curvature, poles at their true positions ([`ExactOptions`]).
    Exact(ExactOptions),
}

/// Options of the exact-geometry simulator.
#[derive(Debug, Clone, PartialEq)]
pub struct ExactOptions {
    /// The rest shape of the whisker.
    pub rest: RestShape,
    /// The poles; `None` takes them from the experiment's objects ([`Pole::from_object`]).
    pub poles: Option<Vec<Pole>>,
    /// High-frequency spectral radius ρ∞ of the generalized-α method, in [0, 1]. With more than
    /// about 250 segments, 0.5: at 0.8 the chain's highest modes, rung by a plastic impact, make a
    /// pressed contact let go and touch again at every step (docs/simulator.md, 1° whisking: from
    /// 260 segments on in that case).
    pub spectral_radius: f64,
    /// Time steps per output sample; `None`: the fewest that keep the step ≤ [`MAX_STEP`].
    pub substeps: Option<usize>,
    /// Dead loads on the whisker (forces of fixed direction at material points).
    pub loads: Vec<PointLoad>,
}

/// The default longest time step (s): 40 µs, the output step at 25 kHz.
pub const MAX_STEP: f64 = 40e-6;

/// The most segments of the exact simulator (its damping modes are a dense eigenproblem).
pub const MAX_ELEMENTS: usize = 2000;

impl Default for ExactOptions {
    fn default() -> Self {
        ExactOptions {
            rest: RestShape::Straight,
            poles: None,
            spectral_radius: 0.8,
            substeps: None,
            loads: Vec::new(),
        }
    }
}

/// A point object at its true position in the plane (m), fixed or moving at a constant velocity from
/// `start` until `stop`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Pole {
    /// Position (x, y) before it moves (m).
    pub position: [f64; 2],
    /// Velocity once moving (m/s).
    pub velocity: [f64; 2],
    /// When it starts moving (s), ≥ 0.
    pub start: f64,
    /// When it stops (s), > `start`; `None`: never.
    pub stop: Option<f64>,
    /// The side of the whisker it stands on: [`Side::Protraction`] ahead of the whisker in
    /// protraction (counterclockwise), pushing it clockwise.
    pub side: Side,
    /// Whether a contact may end (unilateral, the default). `false` holds the whisker on the pole
    /// once touched, pulling if need be (the paper's bilateral contact of Eq. 6), while the contact
    /// point still slides; it ends only if the whisker slips off past its tip.
    pub release: bool,
}

impl Pole {
    /// A fixed pole at `position`.
    pub fn fixed(position: [f64; 2], side: Side) -> Self {
        Pole {
            position,
            velocity: [0.0, 0.0],
            start: 0.0,
            stop: None,
            side,
            release: true,
        }
    }

    /// The pole of a linear-model object: at the radial distance d, where the rigid whisker meets
    /// it at the base angle φ_c = −y/d (y its lateral position), i.e. at d(cos φ_c, sin φ_c); its
    /// lateral motion (along U, which is −y at φ = 0) becomes a motion along −y of the same speed and
    /// duration.
    pub fn from_object(o: &Object) -> Result<Self> {
        let pieces = o.pieces()?;
        let phi = -o.position / o.distance;
        let moving = o.velocity != 0.0;
        let stop = if moving && pieces.len() > 1 {
            let last = pieces[pieces.len() - 1];
            (last.poly[1] == 0.0 && last.t0 > o.start).then_some(last.t0)
        } else {
            None
        };
        Ok(Pole {
            position: [o.distance * phi.cos(), o.distance * phi.sin()],
            velocity: [0.0, -o.velocity],
            start: o.start,
            stop,
            side: o.side,
            release: o.release,
        })
    }

    /// Position and velocity at t.
    pub fn at(&self, t: f64) -> ([f64; 2], [f64; 2]) {
        let end = self.stop.unwrap_or(f64::INFINITY);
        let moving = t > self.start && t < end;
        let travel = (t.min(end) - self.start).max(0.0);
        let p = [
            self.position[0] + self.velocity[0] * travel,
            self.position[1] + self.velocity[1] * travel,
        ];
        (p, if moving { self.velocity } else { [0.0, 0.0] })
    }

    /// Checks the numbers of the `i`-th pole; `label` names it in errors ("pole" when given as
    /// poles, "object" when made from an experiment's objects).
    fn validate(&self, label: &str, i: usize) -> Result<()> {
        let name = |what: &str| format!("{label} {} {what}", i + 1);
        for v in self.position.iter().chain(&self.velocity) {
            if !v.is_finite() {
                return Err(Error::invalid(name("position/velocity"), v, "finite"));
            }
        }
        if !(self.start.is_finite() && self.start >= 0.0) {
            return Err(Error::invalid(
                name("start"),
                self.start,
                "finite and ≥ 0 s",
            ));
        }
        if let Some(s) = self.stop
            && !(s.is_finite() && s > self.start)
        {
            return Err(Error::invalid(
                name("stop"),
                s,
                format!("finite and after its start {} s", self.start),
            ));
        }
        Ok(())
    }
}

/// A dead load: a force of fixed direction and size in the plane, acting at a material point of the
/// whisker (a probe that pushes it, a weight), rising as a raised cosine from 0 over `ramp` and then
/// held: F(t) = F·(1 − cos(πt/T))/2 for t < T. It is the load of the "large-amplitude push" shared
/// with the Cosserat-rod code (docs/simulator.md); its virtual work splits it between the two nodes
/// of its segment in the ratio of the arc lengths, which is exact for the rigid segment.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PointLoad {
    /// Arc length from the base (m), in (0, ℓ].
    pub arc: f64,
    /// The held force (x, y) (N), in the frame of the poles.
    pub force: [f64; 2],
    /// Duration of the rise (s), ≥ 0 (0: applied at once).
    pub ramp: f64,
}

impl PointLoad {
    /// The force at t (N).
    pub fn at(&self, t: f64) -> [f64; 2] {
        let f = if t >= self.ramp {
            1.0
        } else if t <= 0.0 {
            0.0
        } else {
            0.5 - 0.5 * (std::f64::consts::PI * t / self.ramp).cos()
        };
        [f * self.force[0], f * self.force[1]]
    }

    fn validate(&self, i: usize, length: f64) -> Result<()> {
        let name = |what: &str| format!("load {} {what}", i + 1);
        if !(self.arc.is_finite() && self.arc > 0.0 && self.arc <= length) {
            return Err(Error::invalid(
                name("arc"),
                self.arc,
                format!("in (0, {length}] m (the whisker's length)"),
            ));
        }
        if !self.force.iter().all(|f| f.is_finite()) {
            return Err(Error::invalid(
                name("force"),
                format!("{:?}", self.force),
                "finite",
            ));
        }
        if !(self.ramp.is_finite() && self.ramp >= 0.0) {
            return Err(Error::invalid(name("ramp"), self.ramp, "finite and ≥ 0 s"));
        }
        Ok(())
    }
}

impl ExactOptions {
    /// What a pole is called in errors: "pole" when [`ExactOptions::poles`] gives them, "object"
    /// when they are made from the experiment's objects.
    fn pole_label(&self) -> &'static str {
        if self.poles.is_some() {
            "pole"
        } else {
            "object"
        }
    }

    fn validate(&self) -> Result<()> {
        if !(0.0..=1.0).contains(&self.spectral_radius) {
            return Err(Error::invalid(
                "spectral_radius",
                self.spectral_radius,
                "in [0, 1]",
            ));
        }
        if let Some(s) = self.substeps
            && !(1..=1000).contains(&s)
        {
            return Err(Error::invalid("substeps", s, "in [1, 1000]"));
        }
        Ok(())
    }
}

pub(super) use runner::run;

/// The piece of the base motion at t (shared with the runner).
fn base_at(pieces: &[super::Piece], t: f64) -> [f64; 3] {
    pieces[piece_at(pieces, t)].eval(t)
}
