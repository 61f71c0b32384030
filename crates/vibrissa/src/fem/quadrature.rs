//! Gauss–Legendre quadrature on [0, 1], used to integrate the element matrices of Eq. 5 exactly:
//! the crate's rule ([`crate::quadrature::gauss_legendre`]) mapped from [−1, 1].

/// Nodes (ascending) and weights of the `n`-point Gauss–Legendre rule on [0, 1]; exact for polynomials
/// of degree ≤ 2n − 1.
pub(crate) fn gauss_legendre(n: usize) -> (Vec<f64>, Vec<f64>) {
    let (x, w) = crate::quadrature::gauss_legendre(n);
    (
        x.iter().map(|x| 0.5 * (x + 1.0)).collect(),
        w.iter().map(|w| 0.5 * w).collect(),
    )
}
