//! The whisker: an elastic truncated cone with no intrinsic curvature (§2.3, Fig. 2A, Table 1).
//!
//! Every derived quantity (L, k, EI at the base, mass, rotational inertia, frequencies) is a method
//! of [`Whisker`] and is computed nowhere else.

use crate::error::{Error, Result, require_positive};
use std::f64::consts::PI;

/// Largest conicity accepted: the slender-beam (Euler–Bernoulli) model needs radius ≪ length,
/// and for a cone the radius-to-length ratio at any section is α itself.
pub const MAX_CONICITY: f64 = 0.1;

/// How the tip of the cone is truncated (the paper's s_tip, Fig. 2A).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Tip {
    /// The normalized coordinate of the tip, s_tip in [0, 1) (0: the complete cone).
    Truncation(f64),
    /// The radius of the tip in m, in [0, b).
    Radius(f64),
    /// The real length of the whisker in m, in (0, L]: s_tip = 1 − length/L.
    Length(f64),
}

/// A conical elastic whisker of base radius `b`, conicity `α`, Young's modulus `E`, density `ρ`,
/// modal damping ratio `ζ` and tip truncation `s_tip` (all SI).
///
/// Coordinates (§2.3): s is the distance from the virtual tip of the cone divided by L = b/α, so s = 0 at
/// the virtual tip and s = 1 at the base; the whisker occupies [s_tip, 1], and its radius is r(s) = b·s.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Whisker {
    b: f64,
    alpha: f64,
    young: f64,
    rho: f64,
    zeta: f64,
    s_tip: f64,
}

/// Tip truncation of both presets: s_tip = 0.05 (an assumption: the paper gives no tip size).
///
/// For the rat C1 (b = 88 µm) this is a tip radius of 4.4 µm (8.8 µm in diameter), the "few µm" typical
/// of rat vibrissa tips, and a real length L(1 − s_tip) = 4.64 cm. For the artificial whisker
/// (b = 600 µm) it is a tip radius of 30 µm, a moulded tip of a few tens of µm. Only free whisking
/// (the clamped–free modes) depends on it; the contact problems of the paper ignore the part of the
/// whisker beyond the contact.
pub const PRESET_S_TIP: f64 = 0.05;

/// Damping ratio of both presets, measured on a free relaxation after a detachment (§3.3.3).
pub const PRESET_ZETA: f64 = 0.041;

/// Names of the built-in presets, for messages.
pub const PRESET_NAMES: [&str; 2] = ["artificial", "rat-c1"];

impl Whisker {
    /// A whisker from its parameters, validated: b, α, E, ρ finite and > 0, α ≤ [`MAX_CONICITY`],
    /// ζ in [0, 1), and a tip that leaves s_tip in [0, 1).
    pub fn new(b: f64, alpha: f64, young: f64, rho: f64, zeta: f64, tip: Tip) -> Result<Self> {
        let b = require_positive("b", b)?;
        let alpha = require_positive("alpha", alpha)?;
        if alpha > MAX_CONICITY {
            return Err(Error::invalid(
                "alpha",
                alpha,
                format!("in (0, {MAX_CONICITY}] rad (the slender-beam model needs a thin cone)"),
            ));
        }
        let young = require_positive("E", young)?;
        let rho = require_positive("rho", rho)?;
        if !(zeta.is_finite() && (0.0..1.0).contains(&zeta)) {
            return Err(Error::invalid("zeta", zeta, "in [0, 1)"));
        }
        let length = b / alpha;
        let s_tip = match tip {
            Tip::Truncation(s) => {
                if !(s.is_finite() && (0.0..1.0).contains(&s)) {
                    return Err(Error::invalid("s_tip", s, "in [0, 1)"));
                }
                s
            }
            Tip::Radius(r) => {
                if !(r.is_finite() && r >= 0.0 && r < b) {
                    return Err(Error::invalid(
                        "tip_radius",
                        r,
                        format!("in [0, b = {b}) m"),
                    ));
                }
                r / b
            }
            Tip::Length(l) => {
                if !(l.is_finite() && l > 0.0 && l <= length) {
                    return Err(Error::invalid(
                        "length",
                        l,
                        format!("in (0, L = b/alpha = {length}] m"),
                    ));
                }
                1.0 - l / length
            }
        };
        Ok(Whisker {
            b,
            alpha,
            young,
            rho,
            zeta,
            s_tip,
        })
    }

    /// The artificial polyurethane whisker of Table 1: b = 600 µm, α = 8.1 mrad, E = 1.19 GPa,
    /// ρ = 1.14·10³ kg/m³, ζ = 0.041, s_tip = [`PRESET_S_TIP`].
    pub fn artificial() -> Self {
        Whisker {
            b: 600e-6,
            alpha: 8.1e-3,
            young: 1.19e9,
            rho: 1.14e3,
            zeta: PRESET_ZETA,
            s_tip: PRESET_S_TIP,
        }
    }

    /// The real rat C1 whisker of Table 1: b = 88 µm, α = 1.8 mrad, E = 3.3 GPa (Quist et al. 2011),
    /// ρ = 1.1·10³ kg/m³ (Hartmann et al. 2003), ζ = 0.041, s_tip = [`PRESET_S_TIP`].
    pub fn rat_c1() -> Self {
        Whisker {
            b: 88e-6,
            alpha: 1.8e-3,
            young: 3.3e9,
            rho: 1.1e3,
            zeta: PRESET_ZETA,
            s_tip: PRESET_S_TIP,
        }
    }

    /// A preset by name: `artificial` or `rat-c1` (also `rat_c1`, `c1`).
    pub fn preset(name: &str) -> Result<Self> {
        match name.to_ascii_lowercase().as_str() {
            "artificial" => Ok(Self::artificial()),
            "rat-c1" | "rat_c1" | "c1" => Ok(Self::rat_c1()),
            _ => Err(Error::invalid(
                "whisker",
                name,
                format!("one of {} or a TOML file", PRESET_NAMES.join(", ")),
            )),
        }
    }

    /// The same whisker with another damping ratio ζ in [0, 1).
    pub fn with_zeta(self, zeta: f64) -> Result<Self> {
        Self::new(
            self.b,
            self.alpha,
            self.young,
            self.rho,
            zeta,
            Tip::Truncation(self.s_tip),
        )
    }

    /// The same whisker with another tip truncation.
    pub fn with_tip(self, tip: Tip) -> Result<Self> {
        Self::new(self.b, self.alpha, self.young, self.rho, self.zeta, tip)
    }

    /// Base radius b (m).
    pub fn base_radius(&self) -> f64 {
        self.b
    }
    /// Conicity α (rad): the radius grows by α per unit length from the virtual tip.
    pub fn conicity(&self) -> f64 {
        self.alpha
    }
    /// Young's modulus E (Pa).
    pub fn youngs_modulus(&self) -> f64 {
        self.young
    }
    /// Mass density ρ (kg/m³).
    pub fn density(&self) -> f64 {
        self.rho
    }
    /// Modal damping ratio ζ (dimensionless).
    pub fn damping_ratio(&self) -> f64 {
        self.zeta
    }
    /// Normalized tip coordinate s_tip in [0, 1).
    pub fn s_tip(&self) -> f64 {
        self.s_tip
    }

    /// Length of the untruncated cone, L = b/α (m) (§2.3). All lengths along the whisker are in units of L.
    pub fn length(&self) -> f64 {
        self.b / self.alpha
    }
    /// Real (truncated) length L(1 − s_tip) (m).
    pub fn real_length(&self) -> f64 {
        self.length() * (1.0 - self.s_tip)
    }
    /// Tip radius b·s_tip (m).
    pub fn tip_radius(&self) -> f64 {
        self.b * self.s_tip
    }

    /// The timescale of Eq. 1, k = 2√(ρ/E)·L/α (s): eigenvalues μ = kω are dimensionless.
    pub fn k(&self) -> f64 {
        2.0 * (self.rho / self.young).sqrt() * self.length() / self.alpha
    }

    /// Bending stiffness at the base, E·I(s = 1) = Eπb⁴/4 (N·m²) (Eq. 2).
    pub fn bending_stiffness_base(&self) -> f64 {
        self.young * PI * self.b.powi(4) / 4.0
    }

    /// Bending stiffness of the cone at s, E·I(s) = E·I(1)·s⁴ (N·m²): the radius is b·s (Eq. 1).
    pub fn bending_stiffness(&self, s: f64) -> f64 {
        self.bending_stiffness_base() * s.powi(4)
    }

    /// Factor turning ∂²U/∂s² at the base (U in m) into the base torque: EI(1)/L² (N) (Eq. 2).
    pub fn torque_per_d2u(&self) -> f64 {
        self.bending_stiffness_base() / self.length().powi(2)
    }

    /// Mass per unit length at s, ρπ(b·s)² (kg/m): the radius is b·s (Eq. 1).
    pub fn linear_density(&self, s: f64) -> f64 {
        self.rho * PI * (self.b * s).powi(2)
    }

    /// Mass of the truncated cone, ρπb²L(1 − s_tip³)/3 (kg).
    pub fn mass(&self) -> f64 {
        self.rho * PI * self.b * self.b * self.length() * (1.0 - self.s_tip.powi(3)) / 3.0
    }

    /// Rotational inertia about the base axis (normal to the rotation plane) of the slender cone,
    /// ρπb²L³ ∫_{s_tip}^1 s²(1 − s)² ds (kg·m²); the cross-sections' own rotary inertia is neglected.
    pub fn rotational_inertia_base(&self) -> f64 {
        let prim = |s: f64| s.powi(3) / 3.0 - s.powi(4) / 2.0 + s.powi(5) / 5.0;
        self.rho * PI * self.b * self.b * self.length().powi(3) * (prim(1.0) - prim(self.s_tip))
    }

    /// Frequency (Hz) of a dimensionless eigenvalue μ: f = μ/(2πk).
    pub fn frequency_hz(&self, mu: f64) -> f64 {
        mu / (2.0 * PI * self.k())
    }

    /// Angular frequency (rad/s) of a dimensionless eigenvalue μ: ω = μ/k.
    pub fn angular_frequency(&self, mu: f64) -> f64 {
        mu / self.k()
    }

    /// Scale of the deflection-wave speed, α√(E/ρ) (m/s) (§3.3.1).
    pub fn wave_speed_scale(&self) -> f64 {
        self.alpha * (self.young / self.rho).sqrt()
    }

    /// The contact coordinate ε = 1 − d/L of a radial distance d from the base (m); d must be in (0, L(1 − s_tip)).
    pub fn contact_from_distance(&self, d: f64) -> Result<f64> {
        let max = self.real_length();
        if !(d.is_finite() && d > 0.0 && d < max) {
            return Err(Error::invalid(
                "distance",
                d,
                format!("in (0, {max}) m (the whisker's real length)"),
            ));
        }
        Ok(1.0 - d / self.length())
    }

    /// The radial distance d = L(1 − ε) (m) of a contact at ε.
    pub fn distance_from_contact(&self, eps: f64) -> f64 {
        self.length() * (1.0 - eps)
    }

    /// Checks that a contact coordinate lies on the whisker, ε in (s_tip, 1).
    pub fn check_contact(&self, eps: f64) -> Result<f64> {
        if eps.is_finite() && eps > self.s_tip && eps < 1.0 {
            Ok(eps)
        } else {
            Err(Error::invalid(
                "contact",
                eps,
                format!("in (s_tip = {}, 1)", self.s_tip),
            ))
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn table1_lengths() {
        // Table 1 gives L = 7.4 ± 0.4 cm (artificial) and 4.9 ± 0.3 cm (real) from b/α.
        assert!((Whisker::artificial().length() - 0.074).abs() < 0.4e-2);
        assert!((Whisker::rat_c1().length() - 0.049).abs() < 0.3e-2);
    }

    #[test]
    fn k_solves_eq1_scaling() {
        // Eq. 1 from EI(x) U'''' + ρA Ü = 0 with I = π(bs)⁴/4, A = π(bs)², x = Ls: k² = 4ρL⁴/(E b²).
        for w in [Whisker::artificial(), Whisker::rat_c1()] {
            let k2 = 4.0 * w.density() * w.length().powi(4)
                / (w.youngs_modulus() * w.base_radius().powi(2));
            assert!((w.k() * w.k() / k2 - 1.0).abs() < 1e-14);
        }
    }

    #[test]
    fn mass_and_inertia_by_quadrature() {
        // Independent check: midpoint sums of ρπr² dx and ρπr²(distance to base)² dx.
        let w = Whisker::rat_c1();
        let (l, n) = (w.length(), 200_000);
        let (mut m, mut i, mut by_density) = (0.0, 0.0, 0.0);
        let a = w.s_tip();
        for j in 0..n {
            let s = a + (1.0 - a) * (j as f64 + 0.5) / n as f64;
            let dm = w.density() * PI * (w.base_radius() * s).powi(2) * l * (1.0 - a) / n as f64;
            m += dm;
            i += dm * (l * (1.0 - s)).powi(2);
            by_density += w.linear_density(s) * l * (1.0 - a) / n as f64;
        }
        assert!((m / w.mass() - 1.0).abs() < 1e-8);
        assert!((by_density / w.mass() - 1.0).abs() < 1e-8);
        assert!((i / w.rotational_inertia_base() - 1.0).abs() < 1e-8);
    }

    #[test]
    fn validation_names_the_parameter() {
        let e = Whisker::new(1e-4, 0.2, 1e9, 1e3, 0.04, Tip::Truncation(0.0)).unwrap_err();
        assert!(e.to_string().contains("alpha"), "{e}");
        let e = Whisker::new(1e-4, 1e-3, -1.0, 1e3, 0.04, Tip::Truncation(0.0)).unwrap_err();
        assert!(e.to_string().contains("E = -1"), "{e}");
        let e = Whisker::new(1e-4, 1e-3, 1e9, f64::NAN, 0.04, Tip::Truncation(0.0)).unwrap_err();
        assert!(e.to_string().contains("rho"), "{e}");
        let e = Whisker::new(1e-4, 1e-3, 1e9, 1e3, 0.04, Tip::Truncation(1.0)).unwrap_err();
        assert!(e.to_string().contains("s_tip"), "{e}");
        let e = Whisker::new(1e-4, 1e-3, 1e9, 1e3, 0.04, Tip::Length(1.0)).unwrap_err();
        assert!(e.to_string().contains("length"), "{e}");
        assert!(Whisker::preset("mouse").is_err());
    }

    #[test]
    fn tip_forms_agree() {
        let w = Whisker::rat_c1();
        let a = w.with_tip(Tip::Radius(4.4e-6)).unwrap();
        let b = w.with_tip(Tip::Length(w.length() * 0.95)).unwrap();
        assert!((a.s_tip() - 0.05).abs() < 1e-12 && (b.s_tip() - 0.05).abs() < 1e-12);
    }
}
