//! The discretized whisker under one set of constraints: the clamped base plus the objects in
//! contact, each pinning the value dof of its node. For each such set the simulator needs the
//! static lifting shapes Φ_c (the response of Eq. 4 to a unit value of each prescribed coordinate),
//! the eigenmodes of the constrained problem (Eq. 5 with interior pins) and the couplings
//! cᵢ_c = VᵢᵀMΦ_c, from which the modal equations, the generalized reaction forces and the energy
//! follow (see [`crate::simulate`] for the equations).

use crate::error::{Error, Result};
use crate::fem::assembly::Assembly;
use crate::fem::eigen::{restricted_eigen, restricted_eigen_below};
use crate::fem::mesh::{Mesh, NODE_DOFS};
use faer::{Mat, Side as FaerSide};

/// The mesh of [s_tip, 1] with `elements` elements graded as [`Mesh::graded`], with a node moved
/// onto (or inserted at) each object coordinate; returns the mesh and the node index of each object.
pub fn mesh_with_objects(a: f64, elements: usize, objects: &[f64]) -> Result<(Mesh, Vec<usize>)> {
    let graded = Mesh::graded(a, elements)?;
    let mut nodes = graded.nodes().to_vec();
    // Nodes already holding an object (never moved again); the ends are never moved either.
    let mut locked = vec![false; nodes.len()];
    locked[0] = true;
    *locked.last_mut().expect("a mesh has nodes") = true;
    for &s in objects {
        let j = nodes.partition_point(|&x| x < s);
        if nodes[j] == s {
            locked[j] = true;
            continue;
        }
        // Move the nearest free node there if it is within a quarter of the element; else insert.
        let (left, right) = (nodes[j - 1], nodes[j]);
        let h = right - left;
        if !locked[j] && right - s < 0.25 * h {
            nodes[j] = s;
            locked[j] = true;
        } else if !locked[j - 1] && s - left < 0.25 * h {
            nodes[j - 1] = s;
            locked[j - 1] = true;
        } else {
            nodes.insert(j, s);
            locked.insert(j, true);
        }
    }
    let mesh = Mesh::from_nodes(nodes)?;
    let index = objects
        .iter()
        .map(|&s| {
            mesh.nodes()
                .iter()
                .position(|&x| x == s)
                .expect("object node was placed")
        })
        .collect::<Vec<_>>();
    for i in 0..index.len() {
        for j in 0..i {
            if index[i] == index[j] {
                return Err(Error::invalid(
                    format!("objects {} and {}", j + 1, i + 1),
                    "the same radial distance",
                    "at distinct radial distances",
                ));
            }
        }
    }
    Ok((mesh, index))
}

/// The common Galerkin subspace of all constraint sets (a component-mode synthesis): the static
/// liftings of the whisker with every object pinned — Ψ₀ (unit base slope) and Ψ_k (unit displacement
/// at object k's node) — and the clamped–free modes Vᵢ below the cut-off, made to vanish at the object
/// nodes, Wᵢ = Vᵢ − Σ_k Vᵢ(s_k)Ψ_k. The span holds the rigid rotation and every static solution with
/// point forces at the objects, so each constraint set's liftings are exact; and because every set
/// lives in the same space, a release keeps the state exactly and an onset is the exact plastic impact
/// of the discretized system — contact forces and gaps are consistent, which keeps contact from
/// chattering. Coordinates: x₀ = U'(1) = Lφ, x_{1+k} = U(s_k), then the amplitudes of the Wᵢ.
#[derive(Debug, Clone)]
pub struct ReducedModel {
    /// The basis vectors (full nodal vectors), in the order of the coordinates.
    pub basis: Vec<Vec<f64>>,
    /// TᵀKT.
    pub stiffness: Mat<f64>,
    /// TᵀMT.
    pub mass: Mat<f64>,
    /// Number of clamped–free modes in the basis.
    pub free_modes: usize,
    /// The largest μ of those modes.
    pub highest_mu: f64,
    /// The prescribed base coordinate: 0 (U'(1), clamped base) or the last one (the follicle's anchor).
    pub base: usize,
    /// The follicle dashpot c̃ = c_f L/EI(1) (s), 0 without follicle.
    pub follicle_damping: f64,
}

/// An elastic follicle in the reduced model's units: stiffness κ = k_f L/EI(1) and dashpot
/// c̃ = c_f L/EI(1) (s), for a rotational spring k_f (N·m/rad) and dashpot c_f (N·m·s/rad) between the
/// whisker's base slope and the prescribed angle.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FollicleUnits {
    /// κ.
    pub stiffness: f64,
    /// c̃.
    pub damping: f64,
}

/// Product of a banded FEM matrix (half-bandwidth 5) with a vector.
fn banded_mat_vec(a: &Mat<f64>, v: &[f64]) -> Vec<f64> {
    let n = v.len();
    (0..n)
        .map(|i| {
            let (lo, hi) = (i.saturating_sub(6), (i + 6).min(n));
            (lo..hi).map(|j| a[(i, j)] * v[j]).sum()
        })
        .collect()
}

fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

/// Static liftings of (K, n × n dense symmetric): for each dof in `prescribed`, the solution of K u = 0
/// on the free dofs with u = 1 at that dof and 0 at the other prescribed and at the `held` dofs.
fn liftings(k: &Mat<f64>, prescribed: &[usize], held: &[usize]) -> Result<Vec<Vec<f64>>> {
    let n = k.nrows();
    let mut constrained: Vec<usize> = prescribed.iter().chain(held).copied().collect();
    constrained.sort_unstable();
    let free: Vec<usize> = (0..n)
        .filter(|d| constrained.binary_search(d).is_err())
        .collect();
    let nf = free.len();
    let mut rhs = Mat::from_fn(nf, prescribed.len(), |i, c| -k[(free[i], prescribed[c])]);
    if nf > 0 {
        let kff = Mat::from_fn(nf, nf, |i, j| k[(free[i], free[j])]);
        let llt = kff.llt(FaerSide::Lower).map_err(|e| Error::Numerical {
            context: "simulate (Cholesky of the constrained stiffness)",
            detail: format!("{e:?}"),
        })?;
        let l = llt.L();
        l.solve_lower_triangular_in_place(&mut rhs);
        l.transpose().solve_upper_triangular_in_place(&mut rhs);
    }
    Ok((0..prescribed.len())
        .map(|c| {
            let mut v = vec![0.0; n];
            for (i, &d) in free.iter().enumerate() {
                v[d] = rhs[(i, c)];
            }
            v[prescribed[c]] = 1.0;
            v
        })
        .collect())
}

impl ReducedModel {
    /// The subspace for objects at the mesh nodes `object_nodes`, with the clamped–free modes
    /// selected by `select`. With a `follicle`, the base slope x₀ becomes free and a last coordinate,
    /// the anchor g = Lφ, is tied to it by the spring ½κ(x₀ − g)² (the anchor has no mass; it is always
    /// prescribed).
    pub fn new(
        mesh: &Mesh,
        asm: &Assembly,
        object_nodes: &[usize],
        select: ModeSelection,
        follicle: Option<FollicleUnits>,
    ) -> Result<Self> {
        let n = mesh.n_dofs();
        let base_value = n - NODE_DOFS;
        let base_slope = n - NODE_DOFS + 1;
        let mut prescribed = vec![base_slope];
        prescribed.extend(object_nodes.iter().map(|&j| NODE_DOFS * j));
        let psi = liftings(&asm.stiffness, &prescribed, &[base_value])?;
        let free: Vec<usize> = (0..n)
            .filter(|&d| d != base_value && d != base_slope)
            .collect();
        let want = select.max_modes.clamp(1, free.len());
        let (mu_all, vec_all) = restricted_eigen_below(asm, &free, want, select.max_mu)?;
        let kept = mu_all.len();
        let mut basis = psi.clone();
        for v in vec_all.into_iter().take(kept) {
            let mut w = v.clone();
            for (k, &j) in object_nodes.iter().enumerate() {
                let a = v[NODE_DOFS * j];
                for (x, p) in w.iter_mut().zip(&psi[k + 1]) {
                    *x -= a * p;
                }
            }
            basis.push(w);
        }
        let m = basis.len();
        let kb: Vec<Vec<f64>> = basis
            .iter()
            .map(|b| banded_mat_vec(&asm.stiffness, b))
            .collect();
        let mb: Vec<Vec<f64>> = basis.iter().map(|b| banded_mat_vec(&asm.mass, b)).collect();
        let mut stiffness = Mat::from_fn(m, m, |i, j| {
            0.5 * (dot(&basis[i], &kb[j]) + dot(&basis[j], &kb[i]))
        });
        let mut mass = Mat::from_fn(m, m, |i, j| {
            0.5 * (dot(&basis[i], &mb[j]) + dot(&basis[j], &mb[i]))
        });
        let (mut base, mut follicle_damping) = (0, 0.0);
        if let Some(f) = follicle {
            let grow = |a: &Mat<f64>| {
                Mat::from_fn(
                    m + 1,
                    m + 1,
                    |i, j| {
                        if i < m && j < m { a[(i, j)] } else { 0.0 }
                    },
                )
            };
            stiffness = grow(&stiffness);
            mass = grow(&mass);
            stiffness[(0, 0)] += f.stiffness;
            stiffness[(0, m)] -= f.stiffness;
            stiffness[(m, 0)] -= f.stiffness;
            stiffness[(m, m)] += f.stiffness;
            basis.push(vec![0.0; basis[0].len()]);
            base = m;
            follicle_damping = f.damping;
        }
        Ok(ReducedModel {
            basis,
            stiffness,
            mass,
            free_modes: kept,
            highest_mu: mu_all[kept - 1],
            base,
            follicle_damping,
        })
    }

    /// Number of coordinates.
    pub fn len(&self) -> usize {
        self.basis.len()
    }

    /// True when there are no coordinates (never).
    pub fn is_empty(&self) -> bool {
        self.basis.is_empty()
    }

    /// The full nodal vector of reduced coordinates x.
    pub fn expand(&self, x: &[f64]) -> Vec<f64> {
        let n = self.basis[0].len();
        let mut u = vec![0.0; n];
        for (xi, b) in x.iter().zip(&self.basis) {
            for (u, b) in u.iter_mut().zip(b) {
                *u += xi * b;
            }
        }
        u
    }
}

/// The reduced whisker under one set of active contacts.
#[derive(Debug, Clone)]
pub struct ConstrainedSystem {
    /// The prescribed coordinates: the base (U'(1) = Lφ, or the follicle's anchor), then x_{1+k} of
    /// each active object.
    pub prescribed: Vec<usize>,
    /// Object index of each prescribed coordinate after the base (`prescribed[c + 1]`).
    pub objects: Vec<usize>,
    /// Lifting shapes Φ_c in reduced coordinates.
    pub lift: Vec<Vec<f64>>,
    /// Static reactions s_cd = Φ_cᵀKΦ_d.
    pub stiff: Vec<Vec<f64>>,
    /// Lifting masses Φ_cᵀMΦ_d.
    pub lift_mass: Vec<Vec<f64>>,
    /// Residual masses Φ_cᵀMΦ_d − Σᵢ cᵢ_c cᵢ_d (zero up to rounding when all modes of the set are kept).
    pub residual_mass: Vec<Vec<f64>>,
    /// Dimensionless eigenvalues μᵢ of the modes.
    pub mu: Vec<f64>,
    /// Mode vectors Vᵢ in reduced coordinates (vᵀMv = 1).
    pub vectors: Vec<Vec<f64>>,
    /// MVᵢ (for projections qᵢ = (MVᵢ)ᵀw).
    pub mass_vectors: Vec<Vec<f64>>,
    /// Couplings c[i][c] = VᵢᵀMΦ_c.
    pub coupling: Vec<Vec<f64>>,
}

/// Which clamped–free modes enter the reduced basis: those with μ ≤ `max_mu`, at most `max_modes`,
/// at least one.
#[derive(Debug, Clone, Copy)]
pub struct ModeSelection {
    /// Largest dimensionless eigenvalue kept.
    pub max_mu: f64,
    /// Largest number of modes kept.
    pub max_modes: usize,
}

impl ConstrainedSystem {
    /// The reduced system with the base slope and the coordinates of the objects `active` (indices
    /// into the model's objects) prescribed; all its modes are kept.
    pub fn new(model: &ReducedModel, active: &[usize]) -> Result<Self> {
        let m = model.len();
        let mut prescribed = vec![model.base];
        prescribed.extend(active.iter().map(|&o| 1 + o));
        let objects = active.to_vec();
        let k = &model.stiffness;
        let mm = &model.mass;
        let lift = liftings(k, &prescribed, &[])?;
        let free: Vec<usize> = (0..m).filter(|d| !prescribed.contains(d)).collect();
        let mat_vec = |a: &Mat<f64>, v: &[f64]| -> Vec<f64> {
            (0..m)
                .map(|i| (0..m).map(|j| a[(i, j)] * v[j]).sum())
                .collect()
        };
        let k_lift: Vec<Vec<f64>> = lift.iter().map(|p| mat_vec(k, p)).collect();
        let m_lift: Vec<Vec<f64>> = lift.iter().map(|p| mat_vec(mm, p)).collect();
        let np = prescribed.len();
        let stiff: Vec<Vec<f64>> = (0..np)
            .map(|c| (0..np).map(|d| dot(&lift[c], &k_lift[d])).collect())
            .collect();
        let lift_mass: Vec<Vec<f64>> = (0..np)
            .map(|c| (0..np).map(|d| dot(&lift[c], &m_lift[d])).collect())
            .collect();
        let (mu, vectors) = if free.is_empty() {
            (Vec::new(), Vec::new())
        } else {
            let asm = Assembly {
                stiffness: k.clone(),
                mass: mm.clone(),
            };
            restricted_eigen(&asm, &free, free.len())?
        };
        let mass_vectors: Vec<Vec<f64>> = vectors.iter().map(|v| mat_vec(mm, v)).collect();
        let coupling: Vec<Vec<f64>> = mass_vectors
            .iter()
            .map(|mv| lift.iter().map(|p| dot(mv, p)).collect())
            .collect();
        let residual_mass = (0..np)
            .map(|c| {
                (0..np)
                    .map(|d| lift_mass[c][d] - coupling.iter().map(|ci| ci[c] * ci[d]).sum::<f64>())
                    .collect()
            })
            .collect();
        Ok(ConstrainedSystem {
            prescribed,
            objects,
            lift,
            stiff,
            lift_mass,
            residual_mass,
            mu,
            vectors,
            mass_vectors,
            coupling,
        })
    }

    /// Number of modes.
    pub fn modes(&self) -> usize {
        self.mu.len()
    }
}
