//! Test-only reference for the eigenvalues of Eq. 5: the roots of the exact characteristic determinant
//! built from Bessel functions (Kirchhoff's solution of the cone), found by scan and bisection.

use crate::fem::Boundary;
use complex_bessel::{besseli_scaled, besselj, besselk_scaled, bessely};
use num_complex::Complex;

/// Independent reference: the general solution of Eq. 5 is V = s⁻¹ Z₂(z), z = 2√(μs), Z ∈ {J, Y, I, K}
/// (Kirchhoff's cone), and d/dx[x^(−n/2) Z_n(2√x)] = ∓x^(−(n+1)/2) Z_{n+1}(2√x) (− for J, Y, K; + for
/// I). So, up to row factors, V^(m)(s) ↦ [(−1)ᵐJ_{2+m}, (−1)ᵐY_{2+m}, I_{2+m}, (−1)ᵐK_{2+m}](z).
/// I is scaled by e^(−z₁) and K by e^(z_a) per column, so the determinant stays finite.
fn row(m: u32, z: f64, z1: f64, za: f64, complete: bool) -> Vec<f64> {
    let n = 2.0 + m as f64;
    let c = Complex::new(z, 0.0);
    let sg = if m % 2 == 0 { 1.0 } else { -1.0 };
    let j = besselj(n, c).unwrap().re;
    let i = besseli_scaled(n, c).unwrap().re * (z - z1).exp();
    if complete {
        return vec![sg * j, i];
    }
    let y = bessely(n, c).unwrap().re;
    let k = besselk_scaled(n, c).unwrap().re * (za - z).exp();
    vec![sg * j, sg * y, i, sg * k]
}

fn det(mut a: Vec<Vec<f64>>) -> f64 {
    let n = a.len();
    let mut d = 1.0;
    for c in 0..n {
        let p = (c..n)
            .max_by(|&x, &y| a[x][c].abs().total_cmp(&a[y][c].abs()))
            .unwrap();
        if p != c {
            a.swap(p, c);
            d = -d;
        }
        d *= a[c][c];
        let (top, bottom) = a.split_at_mut(c + 1);
        let pivot = &top[c];
        for row in bottom.iter_mut() {
            let f = row[c] / pivot[c];
            for (x, p) in row[c..].iter_mut().zip(&pivot[c..]) {
                *x -= f * p;
            }
        }
    }
    d
}

/// The characteristic determinant of the clamped base and the condition at a, as a function of μ.
fn characteristic(a: f64, boundary: Boundary, mu: f64) -> f64 {
    let z1 = 2.0 * mu.sqrt();
    let za = 2.0 * (mu * a).sqrt();
    if a == 0.0 {
        // J₂(z)I₃(z) + I₂(z)J₃(z) = 0 (Kirchhoff's complete cone).
        return det(vec![row(0, z1, z1, 0.0, true), row(1, z1, z1, 0.0, true)]);
    }
    let (ma, mb) = match boundary {
        Boundary::Pinned => (0, 2),
        Boundary::Free => (2, 3),
    };
    det(vec![
        row(0, z1, z1, za, false),
        row(1, z1, z1, za, false),
        row(ma, za, z1, za, false),
        row(mb, za, z1, za, false),
    ])
}

/// The first `count` roots μ of the characteristic determinant, by a scan in z₁ = 2√μ with steps
/// well below the root spacing π/(1 − √a) and bisection to machine precision.
pub(crate) fn bessel_roots(a: f64, boundary: Boundary, count: usize) -> Vec<f64> {
    let f = |z1: f64| characteristic(a, boundary, z1 * z1 / 4.0);
    let step = 0.02 * std::f64::consts::PI / (1.0 - a.sqrt());
    let mut roots = Vec::new();
    let (mut lo, mut flo) = (step, f(step));
    while roots.len() < count {
        let hi = lo + step;
        let fhi = f(hi);
        if flo == 0.0 || flo.signum() != fhi.signum() {
            let (mut x0, mut x1, mut f0) = (lo, hi, flo);
            for _ in 0..200 {
                let xm = 0.5 * (x0 + x1);
                if xm <= x0 || xm >= x1 {
                    break;
                }
                let fm = f(xm);
                if fm.signum() == f0.signum() {
                    (x0, f0) = (xm, fm);
                } else {
                    x1 = xm;
                }
            }
            let z = 0.5 * (x0 + x1);
            roots.push(z * z / 4.0);
        }
        (lo, flo) = (hi, fhi);
    }
    roots
}
