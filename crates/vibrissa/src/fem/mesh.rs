//! The mesh of [a, 1] for the quintic Hermite elements, graded to the local wavelength of the cone
//! (Eq. 5: local wavenumber √(μ/s), so element length ∝ √s), and the evaluation of a nodal field.

use crate::error::{Error, Result};
use crate::fem::element::shape;

/// Degrees of freedom per node: V, V', V'' (in this order; node j owns dofs 3j, 3j + 1, 3j + 2).
pub const NODE_DOFS: usize = 3;

/// Largest element count accepted: the eigen solve is dense, and 1000 elements already make
/// 3003 degrees of freedom.
pub const MAX_ELEMENTS: usize = 1000;

/// Elements per mode requested, for [`Mesh::elements_for_modes`]. The graded mesh is uniform in the
/// phase z = 2√(μs) of Eq. 5's solutions, and mode N spans about (N + 1)π of it, so a fixed number of
/// elements per mode keeps mode N's error fixed. At 5(N + 2) elements the first N eigenvalues are
/// within 6e-10 relative (measured for N = 1, 3, 10, 30 at ε = 0.44, 0.98 pinned and a = 0, 0.05
/// free); denser meshes gain little, as the rounding of K grows as n⁴.
pub const ELEMENTS_PER_MODE: usize = 5;

/// Fewest elements chosen automatically.
pub const MIN_AUTO_ELEMENTS: usize = 12;

/// Nodes a = s₀ < s₁ < … < sₙ = 1 on the normalized cone.
#[derive(Debug, Clone, PartialEq)]
pub struct Mesh {
    nodes: Vec<f64>,
}

impl Mesh {
    /// `n_elements` elements on [a, 1] with nodes sⱼ = (√a + (1 − √a) j/n)², so that the element length
    /// grows as √s like the local wavelength of Eq. 5 (and the mesh is uniform in z = 2√(μs)).
    /// a in [0, 1), n_elements in [1, [`MAX_ELEMENTS`]].
    pub fn graded(a: f64, n_elements: usize) -> Result<Self> {
        let a = check_start(a)?;
        check_elements(n_elements)?;
        let ra = a.sqrt();
        let mut nodes: Vec<f64> = (0..=n_elements)
            .map(|j| (ra + (1.0 - ra) * j as f64 / n_elements as f64).powi(2))
            .collect();
        nodes[0] = a;
        nodes[n_elements] = 1.0;
        Ok(Self { nodes })
    }

    /// A mesh from given nodes: strictly increasing, the first in [0, 1), the last equal to 1, with
    /// between 1 and [`MAX_ELEMENTS`] elements.
    pub fn from_nodes(nodes: Vec<f64>) -> Result<Self> {
        if nodes.len() < 2 {
            return Err(Error::invalid(
                "mesh nodes",
                nodes.len(),
                "at least 2 nodes",
            ));
        }
        check_start(nodes[0])?;
        check_elements(nodes.len() - 1)?;
        if nodes[nodes.len() - 1] != 1.0 {
            return Err(Error::invalid(
                "last mesh node",
                nodes[nodes.len() - 1],
                "equal to 1 (the base)",
            ));
        }
        if let Some(w) = nodes
            .windows(2)
            .find(|w| w[1].partial_cmp(&w[0]) != Some(std::cmp::Ordering::Greater))
        {
            return Err(Error::invalid(
                "mesh nodes",
                format!("{} then {}", w[0], w[1]),
                "strictly increasing",
            ));
        }
        Ok(Self { nodes })
    }

    /// The automatic element count for the first `count` modes: max([`MIN_AUTO_ELEMENTS`],
    /// [`ELEMENTS_PER_MODE`]·(count + 2)), at most [`MAX_ELEMENTS`].
    pub fn elements_for_modes(count: usize) -> usize {
        (ELEMENTS_PER_MODE * (count + 2)).clamp(MIN_AUTO_ELEMENTS, MAX_ELEMENTS)
    }

    /// The nodes s₀ = a, …, sₙ = 1.
    pub fn nodes(&self) -> &[f64] {
        &self.nodes
    }

    /// The start a of the domain [a, 1].
    pub fn start(&self) -> f64 {
        self.nodes[0]
    }

    /// Number of elements.
    pub fn n_elements(&self) -> usize {
        self.nodes.len() - 1
    }

    /// Number of degrees of freedom before boundary conditions, 3(n + 1).
    pub fn n_dofs(&self) -> usize {
        NODE_DOFS * self.nodes.len()
    }

    /// The element holding s (an element's right node belongs to it, s = a to the first), or an error
    /// when s is outside [a, 1].
    pub fn element_of(&self, s: f64) -> Result<usize> {
        let a = self.start();
        if !(s >= a && s <= 1.0) {
            return Err(Error::invalid("s", s, format!("in [{a}, 1] (the mesh)")));
        }
        let j = self.nodes.partition_point(|&x| x < s);
        Ok(j.saturating_sub(1))
    }

    /// The `order`-th s-derivative (0 to 3: V, V', V'', V''') at s of the field whose nodal values
    /// are `dofs` (length [`Mesh::n_dofs`]). V''' is discontinuous at the nodes: there the value of
    /// the element on the left is given (on the right at s = a).
    pub fn evaluate(&self, dofs: &[f64], s: f64, order: usize) -> Result<f64> {
        if dofs.len() != self.n_dofs() {
            return Err(Error::invalid(
                "nodal vector length",
                dofs.len(),
                format!("{} (3 per node)", self.n_dofs()),
            ));
        }
        if order > 3 {
            return Err(Error::invalid("derivative order", order, "0, 1, 2 or 3"));
        }
        let e = self.element_of(s)?;
        let (s0, s1) = (self.nodes[e], self.nodes[e + 1]);
        let h = s1 - s0;
        let n = shape(h, (s - s0) / h, order);
        let local = &dofs[NODE_DOFS * e..NODE_DOFS * e + 6];
        Ok(n.iter().zip(local).map(|(n, u)| n * u).sum())
    }
}

fn check_start(a: f64) -> Result<f64> {
    if a.is_finite() && (0.0..1.0).contains(&a) {
        Ok(a)
    } else {
        Err(Error::invalid("a (start of the domain)", a, "in [0, 1)"))
    }
}

fn check_elements(n: usize) -> Result<()> {
    if (1..=MAX_ELEMENTS).contains(&n) {
        Ok(())
    } else {
        Err(Error::invalid(
            "element count",
            n,
            format!("in [1, {MAX_ELEMENTS}]"),
        ))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn graded_mesh_spans_the_domain_with_length_growing_as_sqrt_s() {
        for &a in &[0.0, 0.05, 0.44, 0.98] {
            let m = Mesh::graded(a, 20).unwrap();
            assert_eq!(m.nodes()[0], a);
            assert_eq!(m.nodes()[20], 1.0);
            // Uniform in √s.
            let d: Vec<f64> = m
                .nodes()
                .windows(2)
                .map(|w| w[1].sqrt() - w[0].sqrt())
                .collect();
            for x in &d {
                assert!((x - d[0]).abs() < 1e-12);
            }
        }
        assert!(Mesh::graded(1.0, 10).is_err());
        assert!(Mesh::graded(-0.1, 10).is_err());
        assert!(Mesh::graded(0.3, 0).is_err());
        assert!(Mesh::from_nodes(vec![0.2, 0.1, 1.0]).is_err());
        assert!(Mesh::from_nodes(vec![0.2, 0.9]).is_err());
    }

    #[test]
    fn evaluates_a_quintic_exactly_and_rejects_points_outside() {
        let m = Mesh::graded(0.1, 7).unwrap();
        let p = |s: f64| {
            [
                s.powi(5) - 2.0 * s * s,
                5.0 * s.powi(4) - 4.0 * s,
                20.0 * s.powi(3) - 4.0,
                60.0 * s * s,
            ]
        };
        let dofs: Vec<f64> = m.nodes().iter().flat_map(|&s| p(s)[..3].to_vec()).collect();
        for i in 0..=50 {
            let s = 0.1 + 0.9 * i as f64 / 50.0;
            for d in 0..4 {
                let v = m.evaluate(&dofs, s, d).unwrap();
                assert!((v - p(s)[d]).abs() < 1e-10 * (1.0 + p(s)[d].abs()));
            }
        }
        assert!(m.evaluate(&dofs, 0.05, 0).is_err());
        assert!(m.evaluate(&dofs, f64::NAN, 0).is_err());
        assert!(m.evaluate(&dofs, 0.5, 4).is_err());
        assert!(m.evaluate(&dofs[1..], 0.5, 0).is_err());
    }
}
