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
//! Frictionless poles: each pole finds its foot on the deformed chain, and a penetration δ is
//! resisted by a penalty force k_c·δ normal to the segment (k_c = `penalty` × the whisker's own
//! point stiffness at the pole's distance, so the pole penetrates by 1/`penalty` of the deflection;
//! 10⁴ by default: torque errors of order 10⁻⁴). The contact point slides freely; the whisker slips
//! off when the foot passes its tip. Unlike the linear simulator, the impact is not an instantaneous
//! plastic jump: the penalty contact is elastic and its very fast oscillation is removed by the
//! integrator's numerical dissipation within a few steps (impact losses appear in the energy
//! record; [`crate::simulate::Event::energy_change`] is 0 here).
//!
//! # Damping
//! The linear simulator's modal damping, on the chain's clamped-free modes linearized at the rest
//! shape: the damping force C(θ̇ − φ̇) with C = M₀Φ diag(2ζωᵢ) ΦᵀM₀ over the modes below
//! `max_frequency` (default the output Nyquist frequency), so each such mode has the damping ratio ζ
//! of the whisker at small amplitude and a rigid rotation is not damped. It is not re-derived for
//! each set of contacts as the linear simulator's is (the two agree when ζ = 0).
//!
//! # Time integration ([`runner`])
//! The generalized-α method (Chung & Hulbert 1993, in the form of Arnold & Brüls 2007 for
//! nonlinear systems): second order, unconditionally stable, with the high-frequency spectral radius
//! ρ∞ (`spectral_radius`, 0.8 by default) controlling the numerical dissipation of the modes that
//! the step cannot resolve. Each step solves the equations of motion at the step's end by Newton's
//! method on the accelerations; the Newton matrix β′M(θ) + K + (geometric terms) is solved in O(n)
//! by an articulated-body sweep, and each active contact adds a rank-one term (Woodbury).
//!
//! # Limits
//! Planar only, no friction, point poles (no radius), one contact point per pole, Euler–Bernoulli
//! (no rotary inertia, no shear), rigid clamp (no follicle), no pinned contacts (`release = false`),
//! contacts found at the steps (a graze shorter than a step can be missed; events are placed by
//! linear interpolation of the penetration between steps).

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
    /// High-frequency spectral radius ρ∞ of the generalized-α method, in [0, 1].
    pub spectral_radius: f64,
    /// Time steps per output sample; `None`: the fewest that keep the step ≤ [`MAX_STEP`].
    pub substeps: Option<usize>,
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

    fn validate(&self, i: usize) -> Result<()> {
        let name = |what: &str| format!("object {} {what}", i + 1);
        for v in self.position.iter().chain(&self.velocity) {
            if !v.is_finite() {
                return Err(Error::invalid(name("position/velocity"), v, "finite"));
            }
        }
        if !(self.start.is_finite() && self.start >= 0.0) {
            return Err(Error::invalid(name("start"), self.start, "finite and ≥ 0 s"));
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

impl ExactOptions {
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
