//! The discretized rod: a chain of `n` rigid segments of length h = ℓ/n, each with its absolute
//! tangent angle θᵢ, joined by rotational springs at the nodes (the discrete elastic rod in the
//! plane), with the rod's mass lumped at the nodes.
//!
//! - Nodes: r₀ = 0 (the follicle, fixed), r_k = Σ_{i≤k} h eᵢ with eᵢ = (cos θᵢ, sin θᵢ); node k
//!   carries the mass ρ∫A over its cell [σ_k − h/2, σ_k + h/2] ∩ [0, ℓ] (the base half-cell's mass
//!   stays with the fixed base).
//! - Joints: joint j (at node j, arc length jh) turns segment j−1 into segment j (joint 0 turns the
//!   clamp's tangent φ(t) into segment 0). Its stiffness is the exact compliance of its cell,
//!   k_j = 1/∫dσ/EI(σ) over [jh − h/2, jh + h/2] ∩ [0, ℓ] (the clamp's cell is [0, h/2]), so a
//!   uniform bending moment gives the continuous rod's rotation exactly.
//! - Bending energy V = ½ Σ_j k_j (θ_j − θ_{j−1} − Δ_j)² with θ₋₁ ≡ φ(t) and Δ_j the rest turning of
//!   the joint (from the rest tangent ψ(σ) at the segments' midpoints). V is exactly quadratic in the
//!   angles: the only nonlinearity of the planar elastica is the kinematics r(θ).
//!
//! Lagrange's equations of the chain are, for each segment i,
//!
//! h nᵢ·Fᵢ + ∂V/∂θᵢ + Dᵢ = 0,  Fᵢ = Σ_{k≥i} (m_k a_k − f_k),
//!
//! with nᵢ = ∂eᵢ/∂θᵢ, a_k the node accelerations, f_k the external (contact) forces at the nodes
//! and D the damping. Fᵢ is the force that segment i transmits, so the equation is the moment
//! balance of the chain beyond node i about that node.

use crate::elastica::Rod;
use crate::numeric::quadrature::gauss_legendre_on;

/// Gauss points per cell for the stiffness and mass integrals.
const CELL_POINTS: usize = 6;

/// The chain's constant data.
#[derive(Debug, Clone)]
pub(super) struct Chain {
    /// Segments n.
    pub n: usize,
    /// Segment length h (m).
    pub h: f64,
    /// Joint stiffness k_j (N·m/rad), joint j before segment j (joint 0: the clamp).
    pub k: Vec<f64>,
    /// Rest turning Δ_j of joint j (rad).
    pub rest: Vec<f64>,
    /// Rest angle ψᵢ of segment i in the base frame (rad).
    pub psi: Vec<f64>,
    /// Mass m_k of node k + 1 (kg), the end node of segment k.
    pub mass: Vec<f64>,
}

impl Chain {
    /// The chain of `n` segments of `rod`, of linear density `density(σ)` (kg/m).
    pub fn new(rod: &Rod, density: impl Fn(f64) -> f64, n: usize) -> Chain {
        let len = rod.length();
        let h = len / n as f64;
        let integrate = |a: f64, b: f64, f: &dyn Fn(f64) -> f64| -> f64 {
            let (x, w) = gauss_legendre_on(CELL_POINTS, a, b);
            x.iter().zip(&w).map(|(&x, &w)| w * f(x)).sum()
        };
        let k = (0..n)
            .map(|j| {
                let a = (j as f64 - 0.5).max(0.0) * h;
                let b = (j as f64 + 0.5) * h;
                1.0 / integrate(a, b, &|s| 1.0 / rod.bending_stiffness(s))
            })
            .collect();
        let psi: Vec<f64> = (0..n)
            .map(|i| rod.rest().angle((i as f64 + 0.5) * h))
            .collect();
        let rest = (0..n)
            .map(|j| if j == 0 { psi[0] } else { psi[j] - psi[j - 1] })
            .collect();
        let mass = (0..n)
            .map(|k| {
                let a = (k as f64 + 0.5) * h;
                let b = ((k as f64 + 1.5) * h).min(len);
                integrate(a, b, &density)
            })
            .collect();
        Chain {
            n,
            h,
            k,
            rest,
            psi,
            mass,
        }
    }

    /// ∂V/∂θᵢ for all segments, the clamp at angle `phi`.
    pub fn elastic_force(&self, theta: &[f64], phi: f64, out: &mut [f64]) {
        let n = self.n;
        // Moment of joint j: k_j (θ_j − θ_{j−1} − Δ_j).
        let moment = |j: usize| {
            let prev = if j == 0 { phi } else { theta[j - 1] };
            self.k[j] * (theta[j] - prev - self.rest[j])
        };
        let mut here = moment(0);
        for (i, o) in out.iter_mut().enumerate().take(n) {
            let next = if i + 1 < n { moment(i + 1) } else { 0.0 };
            *o = here - next;
            here = next;
        }
    }

    /// The bending energy V (J).
    pub fn bending_energy(&self, theta: &[f64], phi: f64) -> f64 {
        (0..self.n)
            .map(|j| {
                let prev = if j == 0 { phi } else { theta[j - 1] };
                let d = theta[j] - prev - self.rest[j];
                0.5 * self.k[j] * d * d
            })
            .sum()
    }

    /// The moment the clamp exerts on the whisker (N·m, counterclockwise positive):
    /// −k₀(θ₀ − φ − Δ₀).
    pub fn clamp_moment(&self, theta: &[f64], phi: f64) -> f64 {
        -self.k[0] * (theta[0] - phi - self.rest[0])
    }
}

/// The largest angle change (rad) that [`Kinematics::update`] turns the last cos θᵢ, sin θᵢ by
/// ([`turned`]) instead of calling sin_cos: its series' first neglected terms, δ⁵/120 and δ⁶/720,
/// are below 10⁻²² there, far under the rounding of the result (~10⁻¹⁶).
const TURN_LIMIT: f64 = 1e-4;

/// Turns in a row after which [`Kinematics::update`] computes cos θᵢ, sin θᵢ afresh, so that the
/// rounding errors of [`turned`] (an ulp or two each) cannot add up.
const TURNS_IN_A_ROW: u8 = 8;

/// (sin(θ + δ), cos(θ + δ)) from s = sin θ, c = cos θ and a small δ (|δ| ≤ [`TURN_LIMIT`]), by the
/// addition theorem with the Taylor series of sin δ and cos δ to δ⁴.
pub(super) fn turned(s: f64, c: f64, d: f64) -> (f64, f64) {
    let d2 = d * d;
    let sd = d * (1.0 - d2 / 6.0);
    let cd = 1.0 - d2 * (0.5 - d2 / 24.0);
    (s * cd + c * sd, c * cd - s * sd)
}

/// The chain's configuration-dependent quantities at one (θ, θ̇, θ̈).
#[derive(Debug, Clone, Default)]
pub(super) struct Kinematics {
    /// cos θᵢ, sin θᵢ.
    pub cos: Vec<f64>,
    pub sin: Vec<f64>,
    /// Node positions r_k (end of segment k), velocities, accelerations.
    pub pos: Vec<[f64; 2]>,
    pub vel: Vec<[f64; 2]>,
    pub acc: Vec<[f64; 2]>,
    /// The vectors uᵢ of [`solve`]'s node displacements y_k = Σ_{i≤k} h uᵢ xᵢ: the normals nᵢ
    /// after [`Kinematics::update`] (the mass matrix), or those of [`Kinematics::include_rates`].
    pub lever: Vec<[f64; 2]>,
    /// The angles θᵢ of `cos`, `sin` (NaN before the first update), and how many times in a row
    /// each pair was turned ([`turned`]) rather than computed.
    angle: Vec<f64>,
    turns: Vec<u8>,
}

impl Kinematics {
    pub fn new(n: usize) -> Self {
        Kinematics {
            cos: vec![0.0; n],
            sin: vec![0.0; n],
            pos: vec![[0.0; 2]; n],
            vel: vec![[0.0; 2]; n],
            acc: vec![[0.0; 2]; n],
            lever: vec![[0.0; 2]; n],
            angle: vec![f64::NAN; n],
            turns: vec![0; n],
        }
    }

    /// Fills the positions, velocities and accelerations of the nodes. Where an angle moved by at
    /// most [`TURN_LIMIT`] since the last update (the late iterations of Newton's method), its
    /// cos and sin are turned by the change ([`turned`]) rather than computed again.
    pub fn update(&mut self, h: f64, theta: &[f64], omega: &[f64], alpha: &[f64]) {
        let (mut p, mut v, mut a) = ([0.0; 2], [0.0; 2], [0.0; 2]);
        for i in 0..theta.len() {
            let d = theta[i] - self.angle[i];
            let (s, c) = if d.abs() <= TURN_LIMIT && self.turns[i] < TURNS_IN_A_ROW {
                self.turns[i] += 1;
                turned(self.sin[i], self.cos[i], d)
            } else {
                self.turns[i] = 0;
                theta[i].sin_cos()
            };
            self.angle[i] = theta[i];
            self.cos[i] = c;
            self.sin[i] = s;
            // eᵢ = (c, s), nᵢ = (−s, c); ṙ gains h nᵢ θ̇ᵢ, r̈ gains h (nᵢ θ̈ᵢ − eᵢ θ̇ᵢ²).
            let w2 = omega[i] * omega[i];
            p = [p[0] + h * c, p[1] + h * s];
            v = [v[0] - h * s * omega[i], v[1] + h * c * omega[i]];
            a = [
                a[0] - h * (s * alpha[i] + c * w2),
                a[1] + h * (c * alpha[i] - s * w2),
            ];
            self.pos[i] = p;
            self.vel[i] = v;
            self.acc[i] = a;
            self.lever[i] = [-s, c];
        }
    }

    /// Makes [`solve`]'s matrix the derivative of the inertial forces h nᵢ·Σ_{k≥i} m_k a_k along
    /// a path on which θ̇ and θ̈ follow θ as in a generalized-α step (dθ̇ = r dθ, dθ̈ = dθ/c_q, at
    /// the θ̇ = `omega`, θ̈ = `alpha` of the last [`Kinematics::update`]), divided by β′ = 1/c_q,
    /// the derivative of the left nᵢ aside (the caller's geometric term −h eᵢ·Fᵢ): the node
    /// accelerations a_k = Σ_{i≤k} h (nᵢθ̈ᵢ − eᵢθ̇ᵢ²) change by Σ_{i≤k} h uᵢ dθᵢ/c_q with
    /// uᵢ = nᵢ(1 − c_q θ̇ᵢ²) − eᵢ c_q (2rθ̇ᵢ + θ̈ᵢ). The mass matrix alone (uᵢ = nᵢ) leaves out
    /// the centripetal terms, a relative error ~2γ dt θ̇ᵢ that made Newton's iteration converge
    /// linearly at that rate.
    pub fn include_rates(&mut self, cq: f64, rate: f64, omega: &[f64], alpha: &[f64]) {
        for i in 0..self.lever.len() {
            let (c, s) = (self.cos[i], self.sin[i]);
            let along = 1.0 - cq * omega[i] * omega[i];
            let across = cq * (2.0 * rate * omega[i] + alpha[i]);
            self.lever[i] = [-s * along - c * across, c * along - s * across];
        }
    }

    /// The normal nᵢ of segment i.
    pub fn normal(&self, i: usize) -> [f64; 2] {
        [-self.sin[i], self.cos[i]]
    }
}

/// The tridiagonal part B of the Newton matrix: diagonal `diag` and off-diagonal `off`
/// (`off[i]` couples segments i and i + 1).
#[derive(Debug, Clone)]
pub(super) struct Tridiagonal {
    pub diag: Vec<f64>,
    pub off: Vec<f64>,
}

/// Work space of [`solve`].
#[derive(Debug, Clone)]
pub(super) struct SweepWork {
    alpha: Vec<[f64; 2]>,
    gamma: Vec<f64>,
    delta: Vec<f64>,
    /// The pivots and the coupling vectors of the sweep from the tip: what [`resolve`] reuses.
    pivot: Vec<f64>,
    coupling: Vec<[f64; 2]>,
}

impl SweepWork {
    pub fn new(n: usize) -> Self {
        SweepWork {
            alpha: vec![[0.0; 2]; n],
            gamma: vec![0.0; n],
            delta: vec![0.0; n],
            pivot: vec![0.0; n],
            coupling: vec![[0.0; 2]; n],
        }
    }
}

/// Solves (β′M(θ) + B) x = r in O(n), M(θ) the chain's mass matrix M_ij = h² nᵢ·n_j Σ_{k≥max(i,j)} m_k
/// (or its generalization M_ij = h² nᵢ·u_j Σ_{k≥max(i,j)} m_k with the `kin.lever` vectors u_j of
/// [`Kinematics::include_rates`]; u = n after [`Kinematics::update`]).
///
/// M = Hᵀ m U, with (Hx)_k = Σ_{i≤k} h nᵢ xᵢ and (Ux)_k = Σ_{i≤k} h uᵢ xᵢ the node displacements;
/// writing y = Ux and Zᵢ = Σ_{k≥i} β′m_k y_k, the system is h nᵢ·Zᵢ + (Bx)ᵢ = rᵢ with
/// y_k = y_{k−1} + h u_k x_k and Zᵢ = Z_{i+1} + β′mᵢyᵢ. A sweep from the tip expresses Z_{i+1} and
/// x_{i+1} as affine functions of (yᵢ, xᵢ) — the articulated-body recursion — and a sweep from the
/// base (y₋₁ = 0, x₋₁ = 0) gives x.
// The sweep's inputs are distinct arrays of one solve; a struct would only rename them.
#[allow(clippy::too_many_arguments)]
pub(super) fn solve(
    kin: &Kinematics,
    mass: &[f64],
    h: f64,
    beta: f64,
    b: &Tridiagonal,
    r: &[f64],
    work: &mut SweepWork,
    x: &mut [f64],
) {
    let n = r.len();
    // Z_{i+1} = P y_i + q x_i + c;  x_{i+1} = α·y_i + γ x_i + δ.
    let mut p = [[0.0; 2]; 2];
    let mut q = [0.0; 2];
    let mut c = [0.0; 2];
    let (mut a_next, mut g_next, mut d_next) = ([0.0; 2], 0.0, 0.0);
    for i in (0..n).rev() {
        let nv = kin.normal(i);
        let uv = kin.lever[i];
        let bm = beta * mass[i];
        let pt = [[p[0][0] + bm, p[0][1]], [p[1][0], p[1][1] + bm]];
        let o = if i + 1 < n { b.off[i] } else { 0.0 };
        // P̃ u and P̃ᵀ n.
        let ptn = [
            pt[0][0] * uv[0] + pt[0][1] * uv[1],
            pt[1][0] * uv[0] + pt[1][1] * uv[1],
        ];
        let pttn = [
            pt[0][0] * nv[0] + pt[1][0] * nv[1],
            pt[0][1] * nv[0] + pt[1][1] * nv[1],
        ];
        let dd = h * h * (nv[0] * ptn[0] + nv[1] * ptn[1])
            + h * (nv[0] * q[0] + nv[1] * q[1])
            + b.diag[i]
            + o * g_next
            + o * h * (a_next[0] * uv[0] + a_next[1] * uv[1]);
        let u = [h * pttn[0] + o * a_next[0], h * pttn[1] + o * a_next[1]];
        let konst = h * (nv[0] * c[0] + nv[1] * c[1]) + o * d_next;
        let alpha = [-u[0] / dd, -u[1] / dd];
        let gamma = if i > 0 { -b.off[i - 1] / dd } else { 0.0 };
        let delta = (r[i] - konst) / dd;
        let w = [h * ptn[0] + q[0], h * ptn[1] + q[1]];
        p = [
            [pt[0][0] + w[0] * alpha[0], pt[0][1] + w[0] * alpha[1]],
            [pt[1][0] + w[1] * alpha[0], pt[1][1] + w[1] * alpha[1]],
        ];
        q = [w[0] * gamma, w[1] * gamma];
        c = [c[0] + w[0] * delta, c[1] + w[1] * delta];
        work.alpha[i] = alpha;
        work.gamma[i] = gamma;
        work.delta[i] = delta;
        work.pivot[i] = dd;
        work.coupling[i] = w;
        (a_next, g_next, d_next) = (alpha, gamma, delta);
    }
    from_the_base(kin, h, work, x);
}

/// Solves the system of the last [`solve`] made with `work` (the same kinematics, masses, β′ and
/// B) for another right-hand side `r`: only the sweep's affine parts depend on r, so the pivots and
/// couplings are reused — the same operations on them, so the same bits as [`solve`]. Used for the
/// contacts' columns J⁻¹G of a Newton step and of the consistent accelerations.
pub(super) fn resolve(
    kin: &Kinematics,
    h: f64,
    b: &Tridiagonal,
    r: &[f64],
    work: &mut SweepWork,
    x: &mut [f64],
) {
    let n = r.len();
    let mut c = [0.0; 2];
    let mut d_next = 0.0;
    for i in (0..n).rev() {
        let nv = kin.normal(i);
        let o = if i + 1 < n { b.off[i] } else { 0.0 };
        let konst = h * (nv[0] * c[0] + nv[1] * c[1]) + o * d_next;
        let delta = (r[i] - konst) / work.pivot[i];
        let w = work.coupling[i];
        c = [c[0] + w[0] * delta, c[1] + w[1] * delta];
        work.delta[i] = delta;
        d_next = delta;
    }
    from_the_base(kin, h, work, x);
}

/// The sweep from the base of [`solve`] (y₋₁ = 0, x₋₁ = 0, y_k = y_{k−1} + h u_k x_k).
fn from_the_base(kin: &Kinematics, h: f64, work: &SweepWork, x: &mut [f64]) {
    let n = x.len();
    let (mut y, mut xp) = ([0.0; 2], 0.0);
    for (i, xo) in x.iter_mut().enumerate().take(n) {
        let a = work.alpha[i];
        let xi = a[0] * y[0] + a[1] * y[1] + work.gamma[i] * xp + work.delta[i];
        let uv = kin.lever[i];
        y = [y[0] + h * uv[0] * xi, y[1] + h * uv[1] * xi];
        *xo = xi;
        xp = xi;
    }
}
