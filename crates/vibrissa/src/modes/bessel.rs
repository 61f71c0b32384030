//! Bessel functions of orders 2 to 5 at a real argument: J_ν and Y_ν from `libm` (FreeBSD msun's j0, j1,
//! y0, y1, jn), e^{−z}I_ν and e^{z}K_ν from Amos' algorithm (`complex-bessel`). Amos is accurate
//! everywhere but costs 1–5 µs per call for J and Y, several times libm's; I and K have no scaled libm
//! counterpart.

use crate::error::{Error, Result};
use complex_bessel::{Scaling, besseli_seq_into, besselk_seq_into};
use num_complex::Complex;

/// The four kinds of solution of the cone's equation, V = s⁻¹ Z₂(2√(μs)).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Kind {
    J = 0,
    Y = 1,
    I = 2,
    K = 3,
}

pub(crate) const KINDS: [Kind; 4] = [Kind::J, Kind::Y, Kind::I, Kind::K];

impl Kind {
    /// σ in d/dz[z^{−ν}Z_ν] = σ z^{−ν}Z_{ν+1}: −1 for J, Y, K; +1 for I.
    pub(crate) fn sigma(self) -> f64 {
        if self == Kind::I { 1.0 } else { -1.0 }
    }
    /// τ in d/dz[z^{ν}Z_ν] = τ z^{ν}Z_{ν−1}: +1 for J, Y, I; −1 for K.
    pub(crate) fn tau(self) -> f64 {
        if self == Kind::K { -1.0 } else { 1.0 }
    }
}

/// Z_ν(z) for ν = 2, 3, 4, 5 and the four kinds; I and K exponentially scaled.
#[derive(Debug, Clone, Copy, Default)]
pub(crate) struct Orders {
    /// `z[kind][ν − 2]`.
    pub z: [[f64; 4]; 4],
}

impl Orders {
    /// Z_ν of a kind, ν in 2..=5 (I as e^{−z}I, K as e^{z}K).
    #[inline]
    pub(crate) fn get(&self, kind: Kind, nu: usize) -> f64 {
        self.z[kind as usize][nu - 2]
    }
}

/// Evaluates the orders 2..=5 at z > 0. With `singular = false`, Y and K are not computed (left 0):
/// the complete cone keeps only the solutions regular at the tip.
pub(crate) fn orders(z: f64, singular: bool) -> Result<Orders> {
    if !(z.is_finite() && z > 0.0) {
        return Err(Error::Numerical {
            context: "Bessel functions",
            detail: format!("argument z = {z}"),
        });
    }
    let arg = Complex::new(z, 0.0);
    let amos = |kind: Kind,
                r: std::result::Result<complex_bessel::SeqInfo, complex_bessel::Error>,
                buf: &[Complex<f64>; 4]|
     -> Result<[f64; 4]> {
        r.map_err(|e| Error::Numerical {
            context: "Bessel functions",
            detail: format!("{kind:?}: {e:?} at z = {z}"),
        })?;
        Ok(buf.map(|b| b.re))
    };
    let mut out = Orders::default();
    let mut buf = [Complex::new(0.0, 0.0); 4];
    out.z[Kind::J as usize] = j_orders(z);
    let r = besseli_seq_into(2.0, arg, Scaling::Exponential, &mut buf);
    out.z[Kind::I as usize] = amos(Kind::I, r, &buf)?;
    if singular {
        out.z[Kind::Y as usize] = y_orders(z);
        let r = besselk_seq_into(2.0, arg, Scaling::Exponential, &mut buf);
        out.z[Kind::K as usize] = amos(Kind::K, r, &buf)?;
    }
    Ok(out)
}

/// J₂..J₅: upward recurrence J_{ν+1} = (2ν/z)J_ν − J_{ν−1} from J₀, J₁ where it is stable (ν < z);
/// below, libm's `jn`, which recurs downward.
fn j_orders(z: f64) -> [f64; 4] {
    if z > 6.0 {
        let (mut jm, mut j) = (libm::j0(z), libm::j1(z));
        let mut out = [0.0; 4];
        for (nu, o) in (1..5).zip(out.iter_mut()) {
            let next = 2.0 * nu as f64 / z * j - jm;
            jm = j;
            j = next;
            *o = j;
        }
        out
    } else {
        [
            libm::jn(2, z),
            libm::jn(3, z),
            libm::jn(4, z),
            libm::jn(5, z),
        ]
    }
}

/// Y₂..Y₅ by upward recurrence from Y₀, Y₁ (always stable: Y_ν grows with ν).
fn y_orders(z: f64) -> [f64; 4] {
    let (mut ym, mut y) = (libm::y0(z), libm::y1(z));
    let mut out = [0.0; 4];
    for (nu, o) in (1..5).zip(out.iter_mut()) {
        let next = 2.0 * nu as f64 / z * y - ym;
        ym = y;
        y = next;
        *o = y;
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use complex_bessel::{besselj, bessely};

    #[test]
    fn libm_orders_agree_with_amos() {
        for &z in &[0.01, 0.3, 2.0, 5.9, 6.1, 17.0, 250.0, 9000.0] {
            let (j, y) = (j_orders(z), y_orders(z));
            for nu in 2..=5 {
                let a = besselj(nu as f64, Complex::new(z, 0.0)).unwrap().re;
                let b = bessely(nu as f64, Complex::new(z, 0.0)).unwrap().re;
                // Absolute error relative to the envelope √(2/(πz)) near zeros, relative elsewhere.
                let env = (2.0 / (std::f64::consts::PI * z)).sqrt().min(1.0);
                assert!(
                    (j[nu - 2] - a).abs() <= 1e-13 * a.abs().max(env),
                    "J{nu}({z}): {} vs {a}",
                    j[nu - 2]
                );
                assert!(
                    (y[nu - 2] - b).abs() <= 1e-13 * b.abs().max(env),
                    "Y{nu}({z}): {} vs {b}",
                    y[nu - 2]
                );
            }
        }
    }
}
