//! The planar inextensible rod of the elastica: its length, its bending stiffness EI(σ) along the
//! arc length σ from the base, and its rest shape — the whisker's cone (§2.3, EI = E(s)π(b·s)⁴/4
//! with s = 1 − σ/L) or a uniform rod (the classical elastica, for checks).
//!
//! The geometry is shared by the quasi-static problems of this module; the rod equations
//! (Kirchhoff) integrate in scaled units: lengths over ℓ, moments over EI(0)/ℓ, forces over
//! EI(0)/ℓ², which keeps every unknown of order one whatever the whisker.

use super::rest_shape::RestShape;
use crate::error::{Error, Result};
use crate::fem::Modulus;
use crate::whisker::Whisker;

/// How EI varies along the rod.
#[derive(Debug, Clone)]
enum Section {
    /// The whisker's cone: EI(σ) = Eπ(b·s)⁴/4·e(s), s = 1 − σ/L.
    Cone { whisker: Whisker, modulus: Modulus },
    /// EI constant.
    Uniform,
}

/// A planar inextensible Euler–Bernoulli (Kirchhoff) rod clamped at σ = 0: length ℓ, bending
/// stiffness EI(σ) > 0 on [0, ℓ], rest shape (its curvature κ₀ along σ). No shear, no stretching.
#[derive(Debug, Clone)]
pub struct Rod {
    length: f64,
    base_stiffness: f64,
    section: Section,
    rest: RestShape,
}

/// The steepest rest parabola taken: its slope 2aℓ at the far end at most this (atan 10 = 84°);
/// beyond it the rest shape folds back on itself within the rod and the continuation cannot follow.
pub const MAX_REST_SLOPE: f64 = 10.0;

/// Checks that a parabola's a keeps its slope within [`MAX_REST_SLOPE`] over a rod of `length` m.
fn check_rest(rest: &RestShape, length: f64) -> Result<()> {
    if let RestShape::Parabola { a } = *rest
        && (2.0 * a * length).abs() > MAX_REST_SLOPE
    {
        let max = MAX_REST_SLOPE / (2.0 * length);
        return Err(Error::invalid(
            "rest_curvature",
            a,
            format!(
                "in [-{max}, {max}] 1/m for this {length} m rod (a slope 2aℓ of at most {MAX_REST_SLOPE} at its end)"
            ),
        ));
    }
    Ok(())
}

/// Sample points at which a modulus profile is checked to be finite and > 0 on the whisker.
const MODULUS_CHECKS: usize = 65;

impl Rod {
    /// The real whisker: arc length σ in [0, ℓ] with ℓ = L(1 − s_tip) (`Whisker::real_length`),
    /// EI(σ) = EI(1)·s⁴·e(s) (the cone of radius b·s, `Whisker::bending_stiffness_base` = Eπb⁴/4)
    /// with e the relative modulus along s ([`Modulus::Uniform`], or a [`Modulus::profile`] as in
    /// the simulator), and the rest shape.
    ///
    /// # Errors
    /// s_tip = 0 (a complete cone has EI = 0 at its tip, where a contact would be singular), or a
    /// modulus that is not finite and > 0 on [s_tip, 1].
    pub fn whisker(whisker: &Whisker, modulus: Modulus, rest: RestShape) -> Result<Self> {
        let s_tip = whisker.s_tip();
        if s_tip <= 0.0 {
            return Err(Error::invalid(
                "s_tip",
                s_tip,
                "in (0, 1) for the elastica (a complete cone has EI = 0 at its tip)",
            ));
        }
        for i in 0..MODULUS_CHECKS {
            let s = s_tip + (1.0 - s_tip) * i as f64 / (MODULUS_CHECKS - 1) as f64;
            let e = modulus.at(s);
            if !(e.is_finite() && e > 0.0) {
                return Err(Error::invalid(
                    format!("modulus e(s) at s = {s}"),
                    e,
                    "finite and > 0 on the whisker",
                ));
            }
        }
        check_rest(&rest, whisker.real_length())?;
        let base_stiffness = whisker.bending_stiffness_base() * modulus.at(1.0);
        Ok(Rod {
            length: whisker.real_length(),
            base_stiffness,
            section: Section::Cone {
                whisker: *whisker,
                modulus,
            },
            rest,
        })
    }

    /// A uniform rod of length ℓ (m) and bending stiffness EI (N·m²), both finite and > 0.
    pub fn uniform(length: f64, stiffness: f64, rest: RestShape) -> Result<Self> {
        for (name, v) in [("length", length), ("EI", stiffness)] {
            if !(v.is_finite() && v > 0.0) {
                return Err(Error::invalid(name, v, "finite and > 0"));
            }
        }
        Ok(Rod {
            length,
            base_stiffness: stiffness,
            section: Section::Uniform,
            rest,
        })
    }

    /// The length ℓ (m).
    pub fn length(&self) -> f64 {
        self.length
    }

    /// The rest shape.
    pub fn rest(&self) -> &RestShape {
        &self.rest
    }

    /// The whisker of a cone rod.
    pub fn cone(&self) -> Option<&Whisker> {
        match &self.section {
            Section::Cone { whisker, .. } => Some(whisker),
            Section::Uniform => None,
        }
    }

    /// EI(σ) (N·m²) at the arc length σ (m) from the base.
    pub fn bending_stiffness(&self, sigma: f64) -> f64 {
        self.base_stiffness * self.stiffness_ratio(sigma / self.length)
    }

    /// EI(0) (N·m²), the stiffness at the base.
    pub fn base_stiffness(&self) -> f64 {
        self.base_stiffness
    }

    /// The normalized coordinate of the arc length σ (m): s = 1 − σ/L for the cone (the paper's s,
    /// 1 at the base), 1 − σ/ℓ for a uniform rod.
    pub fn normalized(&self, sigma: f64) -> f64 {
        match &self.section {
            Section::Cone { whisker, .. } => 1.0 - sigma / whisker.length(),
            Section::Uniform => 1.0 - sigma / self.length,
        }
    }

    /// EI(σ̂ℓ)/EI(0) at the scaled arc length σ̂ = σ/ℓ.
    pub(crate) fn stiffness_ratio(&self, sigma_hat: f64) -> f64 {
        match &self.section {
            Section::Cone { whisker, modulus } => {
                let s = 1.0 - sigma_hat * self.length / whisker.length();
                whisker.bending_stiffness_base() * s.powi(4) * modulus.at(s) / self.base_stiffness
            }
            Section::Uniform => 1.0,
        }
    }

    /// The scaled rest curvature κ₀ℓ at the rest tangent angle ψ.
    pub(crate) fn rest_curvature_hat(&self, psi: f64) -> f64 {
        self.rest.curvature_at_angle(psi) * self.length
    }

    /// Largest scaled arc length at which the equations may be evaluated (a contact searched
    /// slightly past the tip, to locate where it reaches the tip): halfway from the tip to the
    /// virtual tip of the cone, half a length past a uniform rod.
    pub(crate) fn max_arc_hat(&self) -> f64 {
        match &self.section {
            Section::Cone { whisker, .. } => {
                (1.0 - 0.5 * whisker.s_tip()) * whisker.length() / self.length
            }
            Section::Uniform => 1.5,
        }
    }

    /// The scaled arc length of node k of n on [start, end] (scaled): geometric in s for the cone
    /// (steps ∝ s, the scale on which EI ∝ s⁴ varies), uniform otherwise. Smooth in start and end.
    pub(crate) fn node(&self, start: f64, end: f64, k: usize, n: usize) -> f64 {
        let f = k as f64 / n as f64;
        match &self.section {
            Section::Cone { whisker, .. } => {
                let c = self.length / whisker.length();
                let (s0, s1) = (1.0 - start * c, 1.0 - end * c);
                (1.0 - s0 * (s1 / s0).powf(f)) / c
            }
            Section::Uniform => start + (end - start) * f,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cone_stiffness_is_the_whiskers() {
        let w = Whisker::rat_c1();
        let rod = Rod::whisker(&w, Modulus::Uniform, RestShape::Straight).unwrap();
        assert_eq!(rod.length(), w.real_length());
        let sigma = 0.3 * w.length();
        let ei = w.youngs_modulus() * std::f64::consts::PI * (w.base_radius() * 0.7).powi(4) / 4.0;
        assert!((rod.bending_stiffness(sigma) / ei - 1.0).abs() < 1e-13);
        // A modulus halving toward the tip: e(s) = 0.5 + 0.5 s.
        let rod =
            Rod::whisker(&w, Modulus::profile(|s| 0.5 + 0.5 * s), RestShape::Straight).unwrap();
        assert!((rod.bending_stiffness(sigma) / (ei * 0.85) - 1.0).abs() < 1e-13);
        assert!((rod.normalized(sigma) - 0.7).abs() < 1e-14);
        // Geometric nodes: the ends, and s in geometric progression.
        let (a, b) = (0.1, 0.9);
        assert!(
            (rod.node(a, b, 0, 8) - a).abs() < 1e-15 && (rod.node(a, b, 8, 8) - b).abs() < 1e-14
        );
        let s = |k| rod.normalized(rod.node(a, b, k, 8) * rod.length());
        assert!((s(2) / s(1) - s(1) / s(0)).abs() < 1e-13);
    }

    #[test]
    fn invalid_rods_are_refused() {
        let w = Whisker::rat_c1()
            .with_tip(crate::Tip::Truncation(0.0))
            .unwrap();
        let e = Rod::whisker(&w, Modulus::Uniform, RestShape::Straight).unwrap_err();
        assert!(e.to_string().contains("s_tip"), "{e}");
        let e = Rod::whisker(
            &Whisker::rat_c1(),
            Modulus::profile(|s| s - 0.5),
            RestShape::Straight,
        )
        .unwrap_err();
        assert!(e.to_string().contains("modulus"), "{e}");
        assert!(Rod::uniform(-1.0, 1.0, RestShape::Straight).is_err());
        assert!(Rod::uniform(1.0, f64::NAN, RestShape::Straight).is_err());
    }
}
