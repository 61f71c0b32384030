//! Exact conical eigenmodes of Eq. 5, (s⁴V'')'' = μ² s² V, for any contact position and any number of
//! modes (§2.3.1, §2.3.2).
//!
//! Two boundary problems:
//! - [`Boundary::ClampedPinned`] on [ε, 1]: V(1) = V'(1) = 0, V(ε) = V''(ε) = 0 — a whisker pinned by a
//!   point contact at s = ε (the shock modes of Eq. 6);
//! - [`Boundary::ClampedFree`] on [s_tip, 1]: V(1) = V'(1) = 0, V''(s_tip) = V'''(s_tip) = 0 — a whisker
//!   in air (Eq. 9–11); for s_tip = 0 the complete cone, regular at its tip.
//!
//! The solution is the closed form V = s⁻¹[C₁J₂(z) + C₂Y₂(z) + C₃I₂(z) + C₄K₂(z)], z = 2√(μs), with
//! exponentially scaled Bessel functions so that nothing overflows at large ε or high μ; eigenvalues are
//! bracketed on a grid finer than their asymptotic spacing, so none is skipped (module `conical`).
//! Modes are normalized by ∫ s² V² ds = 1 over their domain, with V''(1) > 0. The integrals the dynamics
//! need are exact boundary terms: ∫ s²V ds, ∫ s²(1 − s)V ds and the projection of a quasi-static shape.
//! An independent discretization (finite elements) is in [`crate::fem`] for cross-checks.

mod basis;
mod bessel;
mod conical;

use crate::error::{Error, Result};
use crate::numeric::quadrature::gauss_legendre;
use crate::statics::QuasiStaticShape;
use basis::{EndValues, Point};
use bessel::KINDS;
use conical::{EndCondition, Problem};

/// Largest number of modes one call computes.
pub const MAX_MODES: usize = 20_000;

/// The boundary conditions of an eigenproblem (clamped at the base s = 1 in both).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Boundary {
    /// Pinned at the contact s = ε (V = V'' = 0), domain [ε, 1], ε in (0, 1).
    ClampedPinned {
        /// Contact coordinate ε.
        contact: f64,
    },
    /// Free at the tip s = s_tip (V'' = V''' = 0), domain [s_tip, 1], s_tip in [0, 1).
    ClampedFree {
        /// Tip coordinate s_tip (0: the complete cone).
        tip: f64,
    },
}

impl Boundary {
    /// The left end of the domain (ε or s_tip).
    pub fn start(&self) -> f64 {
        match *self {
            Boundary::ClampedPinned { contact } => contact,
            Boundary::ClampedFree { tip } => tip,
        }
    }

    fn validate(&self) -> Result<()> {
        match *self {
            Boundary::ClampedPinned { contact }
                if !(contact.is_finite() && contact > 0.0 && contact < 1.0) =>
            {
                Err(Error::invalid("contact", contact, "in (0, 1)"))
            }
            Boundary::ClampedFree { tip } if !(tip.is_finite() && (0.0..1.0).contains(&tip)) => {
                Err(Error::invalid("tip", tip, "in [0, 1)"))
            }
            _ => Ok(()),
        }
    }
}

/// One normalized eigenmode V_i(s) with its eigenvalue μ_i = kω_i.
#[derive(Debug, Clone, Copy)]
pub struct Mode {
    eig: conical::Eigen,
    a: f64,
}

impl Mode {
    /// The dimensionless eigenvalue μ = kω (the frequency is [`crate::Whisker::frequency_hz`]).
    pub fn mu(&self) -> f64 {
        self.eig.mu
    }

    /// V''(1), the base curvature of the normalized mode (> 0 by convention).
    pub fn d2_base(&self) -> f64 {
        self.eig.base.d2
    }

    /// The domain [a, 1] of the mode.
    pub fn domain(&self) -> (f64, f64) {
        (self.a, 1.0)
    }

    /// V, V', V'', V''' at s in the domain.
    pub fn derivatives(&self, s: f64) -> Result<[f64; 4]> {
        if !(s.is_finite() && s >= self.a && s <= 1.0) {
            return Err(Error::invalid("s", s, format!("in [{}, 1]", self.a)));
        }
        if s == 0.0 {
            // Only the complete cone reaches s = 0; use its regular limit.
            let e = EndValues::regular_tip(self.eig.mu, &self.eig.coef, 2.0 * self.eig.mu.sqrt());
            let c = &self.eig.coef;
            let ci = c[2] * (-2.0 * self.eig.mu.sqrt()).exp();
            let d3 = (-c[0] + ci) * self.eig.mu.powi(4) / 120.0;
            return Ok([e.v, e.d1, e.d2, d3]);
        }
        let p = Point::new(s, self.eig.mu, self.eig.za, self.eig.singular)?;
        let mut out = [0.0; 4];
        for kind in KINDS {
            let c = self.eig.coef[kind as usize];
            if c != 0.0 {
                for (n, o) in out.iter_mut().enumerate() {
                    *o += c * p.deriv(kind, n);
                }
            }
        }
        Ok(out)
    }

    /// V(s).
    pub fn value(&self, s: f64) -> Result<f64> {
        Ok(self.derivatives(s)?[0])
    }

    /// ∫ₐ¹ s² V ds = [(s⁴V'')']ₐ¹/μ² (Eq. 5 integrated once; exact).
    pub fn integral_s2(&self) -> f64 {
        (self.eig.base.shear - self.eig.end.shear) / (self.eig.mu * self.eig.mu)
    }

    /// ∫ₐ¹ s²(1 − s) V ds, the projection of the rigid rotation (1 − s) of Eq. 8 and 11:
    /// [(1 − s)(s⁴V'')' + s⁴V'']ₐ¹/μ² (exact).
    pub fn integral_s2_lever(&self) -> f64 {
        let (b, e) = (&self.eig.base, &self.eig.end);
        (b.moment - (1.0 - self.a) * e.shear - e.moment) / (self.eig.mu * self.eig.mu)
    }

    /// ∫ₐ¹ s² Φ V ds for a solution Φ of Eq. 4 (a quasi-static shape, Table 2): since (s⁴Φ'')'' = 0,
    /// it is the boundary term [Φ(s⁴V'')' − Φ's⁴V'' + V's⁴Φ'' − V(s⁴Φ'')']ₐ¹/μ² (exact). Needs a > 0
    /// where Φ has 1/s terms.
    pub fn project_quasi_static(&self, shape: &QuasiStaticShape) -> Result<f64> {
        let bt = |s: f64, e: &EndValues| {
            shape.value(s) * e.shear - shape.d1(s) * e.moment + e.d1 * shape.moment(s)
                - e.v * shape.shear()
        };
        let top = bt(1.0, &self.eig.base);
        let bottom = if self.a > 0.0 {
            bt(self.a, &self.eig.end)
        } else if shape.c_inv == 0.0 && shape.c_inv2 == 0.0 {
            0.0 // s⁴ terms vanish at the regular tip; Φ is linear
        } else {
            return Err(Error::invalid(
                "shape",
                "singular at s = 0",
                "a shape finite at the tip of the complete cone",
            ));
        };
        Ok((top - bottom) / (self.eig.mu * self.eig.mu))
    }

    /// ∫ₐ¹ s² f(s) V(s) ds for any shape f, by Gauss–Legendre quadrature on panels of equal phase
    /// (√s uniform, one panel per half-wavelength of the mode and 16 nodes each).
    pub fn project(&self, f: impl Fn(f64) -> f64) -> Result<f64> {
        let (u0, u1) = (self.a.sqrt(), 1.0);
        let phase = 2.0 * self.eig.mu.sqrt() * (u1 - u0);
        let panels = ((phase / std::f64::consts::PI).ceil() as usize + 2).max(4);
        let (x, w) = gauss_legendre(16);
        let mut sum = 0.0;
        let du = (u1 - u0) / panels as f64;
        for p in 0..panels {
            let c = u0 + (p as f64 + 0.5) * du;
            for (xi, wi) in x.iter().zip(&w) {
                let u = c + 0.5 * du * xi;
                let s = u * u;
                // ds = 2u du
                sum += wi * 0.5 * du * 2.0 * u * s * s * f(s) * self.value(s)?;
            }
        }
        Ok(sum)
    }

    /// ∫ₐ¹ s² V² ds computed by quadrature (a check of the normalization; 1 up to rounding).
    pub fn norm_by_quadrature(&self) -> Result<f64> {
        let (u0, u1) = (self.a.sqrt(), 1.0);
        let phase = 2.0 * self.eig.mu.sqrt() * (u1 - u0);
        let panels = ((phase / std::f64::consts::PI).ceil() as usize + 2).max(4);
        let (x, w) = gauss_legendre(16);
        let du = (u1 - u0) / panels as f64;
        let mut sum = 0.0;
        for p in 0..panels {
            let c = u0 + (p as f64 + 0.5) * du;
            for (xi, wi) in x.iter().zip(&w) {
                let u = c + 0.5 * du * xi;
                let s = u * u;
                let v = self.value(s)?;
                sum += wi * 0.5 * du * 2.0 * u * s * s * v * v;
            }
        }
        Ok(sum)
    }
}

/// The first N eigenmodes of one boundary problem, sorted by eigenvalue.
#[derive(Debug, Clone)]
pub struct ModeSet {
    boundary: Boundary,
    modes: Vec<Mode>,
}

impl ModeSet {
    /// Computes the first `count` modes (1 ≤ count ≤ [`MAX_MODES`]) of `boundary`.
    pub fn new(boundary: Boundary, count: usize) -> Result<Self> {
        boundary.validate()?;
        if count == 0 || count > MAX_MODES {
            return Err(Error::invalid(
                "count of modes",
                count,
                format!("in [1, {MAX_MODES}]"),
            ));
        }
        let problem = match boundary {
            Boundary::ClampedPinned { contact } => Problem {
                a: contact,
                end: EndCondition::Pinned,
            },
            Boundary::ClampedFree { tip } => Problem {
                a: tip,
                end: EndCondition::Free,
            },
        };
        let roots = problem.roots(count)?;
        let modes = roots
            .into_iter()
            .map(|x| {
                Ok(Mode {
                    eig: problem.eigen(x)?,
                    a: problem.a,
                })
            })
            .collect::<Result<Vec<_>>>()?;
        Ok(ModeSet { boundary, modes })
    }

    /// The boundary problem.
    pub fn boundary(&self) -> Boundary {
        self.boundary
    }

    /// The modes, by ascending eigenvalue.
    pub fn modes(&self) -> &[Mode] {
        &self.modes
    }

    /// Number of modes.
    pub fn len(&self) -> usize {
        self.modes.len()
    }

    /// Always false: a mode set holds at least one mode.
    pub fn is_empty(&self) -> bool {
        self.modes.is_empty()
    }

    /// The eigenvalues μ_i.
    pub fn mus(&self) -> Vec<f64> {
        self.modes.iter().map(Mode::mu).collect()
    }
}

#[cfg(test)]
mod tests;
