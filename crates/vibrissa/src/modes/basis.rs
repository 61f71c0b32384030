//! The closed-form solutions of Eq. 5 and the quantities built from them.
//!
//! (s⁴V'')'' = μ² s² V has the four solutions V = s⁻¹ Z₂(z), z = 2√(μs), Z ∈ {J, Y, I, K}
//! (substitute and use the Bessel recurrences; `tests::solutions_satisfy_eq5` checks it numerically).
//! With σ = −1 for J, Y, K and +1 for I, and τ = −1 for K and +1 otherwise, repeated use of
//! d/dz[z^{−ν}Z_ν] = σ z^{−ν}Z_{ν+1} and d/dz[z^{ν}Z_ν] = τ z^{ν}Z_{ν−1} gives, per solution,
//!
//! - V⁽ⁿ⁾(s) = σⁿ μ^{n/2} s^{−(n+2)/2} Z_{n+2}(z),
//! - the bending moment s⁴V'' = μ s² Z₄(z) and the shear (s⁴V'')' = τ μ^{3/2} s^{3/2} Z₃(z),
//! - and their derivatives with respect to μ at fixed s (used by the normalization):
//!   ∂_μV = Z₂/(μs) + σZ₃/√(μs), ∂_μV' = 2σZ₃/(√μ s^{3/2}) + Z₄/s,
//!   ∂_μ(s⁴V'') = −s²Z₄ + τ√μ s^{5/2}Z₃, ∂_μ(s⁴V'')' = μ s² Z₂.
//!
//! Exponential scaling: the I and K solutions are carried as e^{z−z₁}·(e^{−z}I) and e^{z_a−z}·(e^{z}K),
//! where z₁ = 2√μ is the base and z_a = 2√(μa) the other end; both factors are ≤ 1 on [a, 1], so no
//! value overflows however large μ is.

use super::bessel::{KINDS, Kind, Orders, orders};
use crate::error::Result;

/// The Bessel values of the four solutions at one point, with their scaling factors.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Point {
    pub s: f64,
    pub mu: f64,
    pub ord: Orders,
    /// Exponential factor of each kind at this point (1 for J and Y).
    pub scale: [f64; 4],
}

impl Point {
    /// Evaluates at s in [a, 1] for eigenvalue μ; `za` = 2√(μa); `singular` keeps Y and K.
    pub(crate) fn new(s: f64, mu: f64, za: f64, singular: bool) -> Result<Self> {
        let z1 = 2.0 * mu.sqrt();
        let z = 2.0 * (mu * s).sqrt();
        let ord = orders(z, singular)?;
        let scale = [
            1.0,
            1.0,
            (z - z1).exp(),
            if singular { (za - z).exp() } else { 0.0 },
        ];
        Ok(Point { s, mu, ord, scale })
    }

    #[inline]
    fn zv(&self, kind: Kind, nu: usize) -> f64 {
        self.ord.get(kind, nu) * self.scale[kind as usize]
    }

    /// The n-th derivative (n ≤ 3) of the solution of a kind: σⁿ μ^{n/2} s^{−(n+2)/2} Z_{n+2}.
    pub(crate) fn deriv(&self, kind: Kind, n: usize) -> f64 {
        let sig = if n % 2 == 1 { kind.sigma() } else { 1.0 };
        sig * self.mu.powf(n as f64 / 2.0)
            * self.s.powf(-((n + 2) as f64) / 2.0)
            * self.zv(kind, n + 2)
    }

    /// The entry of the characteristic matrix for the condition V⁽ⁿ⁾ = 0 at this point: the derivative
    /// without its positive factor μ^{n/2} s^{−(n+2)/2}, which does not change the roots.
    pub(crate) fn condition(&self, kind: Kind, n: usize) -> f64 {
        let sig = if n % 2 == 1 { kind.sigma() } else { 1.0 };
        sig * self.zv(kind, n + 2)
    }

    /// Bending-moment term s⁴V''.
    pub(crate) fn moment(&self, kind: Kind) -> f64 {
        self.mu * self.s * self.s * self.zv(kind, 4)
    }

    /// Shear term (s⁴V'')'.
    pub(crate) fn shear(&self, kind: Kind) -> f64 {
        kind.tau() * (self.mu * self.s).powf(1.5) * self.zv(kind, 3)
    }

    /// ∂_μ of (V, V', s⁴V'', (s⁴V'')') at fixed s and fixed coefficients.
    pub(crate) fn mu_derivatives(&self, kind: Kind) -> [f64; 4] {
        let (s, mu) = (self.s, self.mu);
        let (sig, tau) = (kind.sigma(), kind.tau());
        let (z2, z3, z4) = (self.zv(kind, 2), self.zv(kind, 3), self.zv(kind, 4));
        let rms = (mu * s).sqrt();
        [
            z2 / (mu * s) + sig * z3 / rms,
            2.0 * sig * z3 / (mu.sqrt() * s.powf(1.5)) + z4 / s,
            -s * s * z4 + tau * mu.sqrt() * s.powf(2.5) * z3,
            mu * s * s * z2,
        ]
    }
}

/// End values of a combination of solutions: V, V', V'', s⁴V'', (s⁴V'')' and their μ-derivatives.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub(crate) struct EndValues {
    pub v: f64,
    pub d1: f64,
    pub d2: f64,
    pub moment: f64,
    pub shear: f64,
    /// ∂_μ of (V, V', s⁴V'', (s⁴V'')').
    pub dmu: [f64; 4],
}

impl EndValues {
    pub(crate) fn of(point: &Point, coef: &[f64; 4]) -> Self {
        let mut e = EndValues::default();
        for kind in KINDS {
            let c = coef[kind as usize];
            if c == 0.0 {
                continue;
            }
            e.v += c * point.deriv(kind, 0);
            e.d1 += c * point.deriv(kind, 1);
            e.d2 += c * point.deriv(kind, 2);
            e.moment += c * point.moment(kind);
            e.shear += c * point.shear(kind);
            let dm = point.mu_derivatives(kind);
            for (o, d) in e.dmu.iter_mut().zip(dm) {
                *o += c * d;
            }
        }
        e
    }

    /// The regular end of the complete cone, s → 0: V⁽ⁿ⁾ → (σⁿC_J + C_I) μ^{n+1}/(n+2)! from the leading
    /// term (z/2)^ν/ν! of J_ν and I_ν, and every term carrying s⁴ vanishes.
    pub(crate) fn regular_tip(mu: f64, coef: &[f64; 4], z1: f64) -> Self {
        // I is carried as e^{z − z₁}·(e^{−z}I), so at z = 0 its coefficient carries e^{−z₁}.
        let ci = coef[Kind::I as usize] * (-z1).exp();
        let cj = coef[Kind::J as usize];
        EndValues {
            v: (cj + ci) * mu / 2.0,
            d1: (-cj + ci) * mu * mu / 6.0,
            d2: (cj + ci) * mu.powi(3) / 24.0,
            ..Default::default()
        }
    }

    /// The bilinear concomitant B(V, W) = W(s⁴V'')' − W's⁴V'' + V's⁴W'' − V(s⁴W'')' with W = ∂_μV.
    pub(crate) fn concomitant(&self) -> f64 {
        self.dmu[0] * self.shear - self.dmu[1] * self.moment + self.d1 * self.dmu[2]
            - self.v * self.dmu[3]
    }
}
