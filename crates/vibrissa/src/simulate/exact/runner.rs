//! The time stepping of the exact-geometry simulator: the generalized-α method with Newton's
//! iteration at each step, the contacts, the damping, and the sampled outputs.

use super::chain::{Chain, Kinematics, SweepWork, Tridiagonal, resolve, solve};
use super::contact::{Foot, foot, foot_on_segment};
use super::{ExactOptions, MAX_ELEMENTS, MAX_STEP, PointLoad, Pole, base_at};
use crate::elastica::Rod;
use crate::error::{Error, Result};
use crate::simulate::{Event, EventKind, Experiment, Profiles, Simulation, Start, program::Piece};
use nalgebra::{DMatrix, DVector};
use num_complex::Complex64;

/// Regula falsi iterations to place an onset.
const ONSET_ITERATIONS: usize = 8;

/// An onset is placed where the penetration is at most this fraction of the full step's.
const ONSET_DEPTH: f64 = 1e-3;

/// Contact events within one time step before the run is refused as chattering.
const MAX_STALLED: usize = 200;

/// Newton iterations per step before the step is refused.
const MAX_NEWTON: usize = 30;

/// The shortest step that a failed Newton iteration is halved to, as a fraction of the step.
const MIN_STEP_FRACTION: f64 = 1.0 / 64.0;

/// Newton iterations after which a contact's foot that alternates at a corner of the chain is kept
/// on one segment's line for the rest of the iteration. At a corner (a pole in the wedge of a node,
/// or just past it) the nearest point jumps between the node, with its mean normal, and a segment
/// (the next one, or the inside of the node's own segment): the gap's gradient is discontinuous
/// there and the iteration can cycle between the two without converging (seen at 30° whisking
/// against a pole at 70 % of the length, where the whisker is bent hard, between node and next
/// segment; with ζ = 0 in `examples/whisking-pole-exact.toml` at 0.1999 s, between node 49 and the
/// inside of segment 49, where the run stopped before the own segment was counted). On one
/// segment's line the gap is smooth; the foot it converges to is within the corner's kink angle of
/// the nearest point. Iterations that converge before it, or with no foot alternating, are
/// unchanged.
const LOCK_AFTER: usize = 4;

/// The most energy a step may create, as a fraction of the energy at its start plus the work done
/// on the whisker during it (the base's, a moving pole's, the dead loads', by the trapezoidal
/// rule). The equations of motion create none: the elastic and inertial forces conserve it, the
/// damping and the integrator's ρ∞ take it away, a frictionless contact with a fixed pole does no
/// work. A converged Newton iteration that creates more has found another root of the step's
/// equations, far from the start (seen at 30° whisking and with ζ = 0: a whipping tip whose contact
/// foot jumped 15 segments in one step, the energy up 10⁷-fold; a foot kept on a segment's line,
/// [`LOCK_AFTER`], that hid a penetration of the next segment, released as +24 % of the energy in
/// the next step); the step is then refused and taken in halves ([`Run::step`]). Not counted: the
/// modal damping, which acts relative to the base's quasi-static motion and so exchanges some
/// power with the base, and the trapezoidal rule's error; together they were at most 1.2·10⁻³ of
/// the energy per step in `examples/whisking-pole-exact.toml`, 2.7·10⁻³ (either sign) with ζ = 0.
const ENERGY_TOLERANCE: f64 = 1e-2;

/// Convergence of Newton's iteration: the largest angle correction (rad).
const ANGLE_TOLERANCE: f64 = 1e-12;

/// Convergence of Newton's iteration: the largest gap of a contact, in segment lengths.
const GAP_TOLERANCE: f64 = 1e-10;

/// The generalized-α coefficients for the spectral radius ρ∞ (Chung & Hulbert 1993).
#[derive(Debug, Clone, Copy)]
struct Alpha {
    am: f64,
    af: f64,
    gamma: f64,
    beta: f64,
}

impl Alpha {
    fn new(rho: f64) -> Self {
        let am = (2.0 * rho - 1.0) / (rho + 1.0);
        let af = rho / (rho + 1.0);
        let gamma = 0.5 + af - am;
        let beta = 0.25 * (gamma + 0.5) * (gamma + 0.5);
        Alpha {
            am,
            af,
            gamma,
            beta,
        }
    }
}

/// A pole during the run.
#[derive(Debug, Clone)]
struct PoleState {
    pole: Pole,
    /// +1: the pole stands on the +n side of the whisker, −1 on the −n side.
    side: f64,
    /// Whether the contact holds (the constraint g = 0 is enforced).
    contact: bool,
    /// Its force (N), positive while pushing; the Lagrange multiplier of the constraint.
    force: f64,
    /// During one Newton iteration: the segment whose line the foot is kept on, once the nearest
    /// point has been seen to alternate (see [`LOCK_AFTER`]); `None` otherwise.
    lock: Option<usize>,
    /// The gap (m) that the held contact keeps: the residual one of its located onset (the onset's
    /// state is left on the penetrating side, by at most a small fraction of a step's
    /// penetration). Holding g = 0 instead would close it within the next step, at a speed
    /// ∝ 1/dt: an impulse that creates energy, and more the shorter the step.
    offset: f64,
}

/// A contact at one evaluation: where its foot is.
#[derive(Debug, Clone, Copy)]
struct Push {
    pole: usize,
    foot: Foot,
}

/// The modal damping C = Y diag(c) Yᵀ (Y = MΦ over the damped modes of the current set of held
/// contacts), acting on θ̇ − φ̇Ψ₀: the velocity relative to the quasi-static motion that the base's
/// rotation gives with those contacts held (Ψ₀ = 1, the rigid rotation, when none is).
#[derive(Debug, Clone)]
struct Damping {
    y: DMatrix<f64>,
    /// The damped modes Φ (n × kept, Φᵀ M Φ = 1 at the set's configuration) and their ω² (rad²/s²),
    /// for the damping's part of the Newton matrix.
    phi: DMatrix<f64>,
    omega2: Vec<f64>,
    c: Vec<f64>,
    lift: Vec<f64>,
    /// β_K of the stiffness-proportional part β_K·K(θ̇ − φ̇1) (s), which damps every mode above
    /// the frequency limit ω_max at ζᵢ = ζ·ωᵢ/ω_max ≥ ζ (the linear simulator has no modes there:
    /// its basis stops at that limit). The modal part is reduced so that each kept mode has
    /// exactly ζ.
    stiffness: f64,
}

/// What the damping is made from: ζ and the modes kept.
#[derive(Debug, Clone, Copy)]
struct DampingSpec {
    zeta: f64,
    max_frequency: f64,
    max_modes: usize,
}

/// Why Newton's iteration of a step found no solution.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Failure {
    /// No convergence within [`MAX_NEWTON`] iterations, or a correction that is not finite.
    Diverged,
    /// Converged to a state that creates energy ([`ENERGY_TOLERANCE`]).
    Refused,
}

/// A state to step again from.
#[derive(Debug, Clone)]
struct Saved {
    t: f64,
    theta: Vec<f64>,
    omega: Vec<f64>,
    acc: Vec<f64>,
    pseudo: Vec<f64>,
    trend: Option<Vec<f64>>,
    poles: Vec<PoleState>,
}

fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(a, b)| a * b).sum()
}

struct Run<'a> {
    exp: &'a Experiment,
    chain: Chain,
    alpha: Alpha,
    dt: f64,
    base: Vec<Piece>,
    poles: Vec<PoleState>,
    damping: Option<Damping>,
    damping_spec: Option<DampingSpec>,
    /// The damping of each contact set met so far, keyed by its (pole, foot segment) pairs: a
    /// whisker that bounces on a pole returns to the same few sets, whose modes are computed once.
    damping_sets: std::collections::BTreeMap<Vec<(usize, usize)>, Damping>,
    // State at the last accepted step.
    t: f64,
    theta: Vec<f64>,
    omega: Vec<f64>,
    acc: Vec<f64>,
    pseudo: Vec<f64>,
    /// θ̈'s rate of change over the last step (rad/s³), the predictor of the next step's Newton
    /// iteration; `None` after an event (the history restarts).
    trend: Option<Vec<f64>>,
    // Work space.
    kin: Kinematics,
    force: Vec<f64>,
    residual: Vec<f64>,
    work: SweepWork,
    pushes: Vec<Push>,
    /// The external forces at the nodes (N) of the last evaluation's residual.
    ext: Vec<[f64; 2]>,
    /// The right-hand side −R of Newton's sweep.
    rhs: Vec<f64>,
    /// The modal damping's work vectors: θ̇ − φ̇Ψ₀ (n), its modal amplitudes and the Newton
    /// correction's projections (kept modes), the modal forces (n).
    relative: DVector<f64>,
    modal: DVector<f64>,
    projection: DVector<f64>,
    modal_force: DVector<f64>,
    /// The energy (J) and the power of the external forces (W) at the current state, once known
    /// (the start of the next step's energy check, [`ENERGY_TOLERANCE`]).
    start_energy: Option<(f64, f64)>,
    /// The dead loads with the segment and fraction of it where each acts.
    loads: Vec<(PointLoad, usize, f64)>,
}

/// The segment that holds arc length `sigma` and the fraction of it before the point.
fn split(sigma: f64, h: f64, n: usize) -> (usize, f64) {
    let seg = ((sigma / h).floor() as usize).min(n - 1);
    (seg, (sigma / h - seg as f64).clamp(0.0, 1.0))
}

/// Adds `force` at the point `t` of segment `seg` to the node forces (its virtual work: (1 − t) on
/// the segment's start node, none when that is the clamped base, t on its end node).
fn add_at(ext: &mut [[f64; 2]], seg: usize, t: f64, force: [f64; 2]) {
    if seg > 0 {
        ext[seg - 1][0] += (1.0 - t) * force[0];
        ext[seg - 1][1] += (1.0 - t) * force[1];
    }
    ext[seg][0] += t * force[0];
    ext[seg][1] += t * force[1];
}

/// Runs an experiment with exact geometry.
pub(crate) fn run(exp: &Experiment, opts: &ExactOptions) -> Result<Simulation> {
    let mut run = Run::new(exp, opts)?;
    run.go()
}

impl<'a> Run<'a> {
    fn new(exp: &'a Experiment, opts: &ExactOptions) -> Result<Self> {
        opts.validate()?;
        let w = &exp.whisker;
        let model = &exp.model;
        crate::numeric::sampling::check_rate("rate", exp.rate)?;
        super::super::prepare::output_intervals(exp)?;
        if !(2..=MAX_ELEMENTS).contains(&model.elements) {
            return Err(Error::invalid(
                "elements",
                model.elements,
                format!("in [2, {MAX_ELEMENTS}] with geometry = exact"),
            ));
        }
        if model.follicle.is_some() {
            return Err(Error::invalid(
                "follicle",
                "an elastic follicle",
                "none with geometry = exact (a rigid clamp)",
            ));
        }
        let rod = Rod::whisker(w, model.modulus.clone(), opts.rest)?;
        let l = w.length();
        let chain = Chain::new(
            &rod,
            |sigma| w.linear_density(1.0 - sigma / l),
            model.elements,
        );
        let substeps = opts
            .substeps
            .unwrap_or_else(|| ((1.0 / exp.rate) / MAX_STEP).ceil().max(1.0) as usize);
        let dt = 1.0 / (exp.rate * substeps as f64);
        let poles = match &opts.poles {
            Some(p) => p.clone(),
            None => exp
                .objects
                .iter()
                .map(Pole::from_object)
                .collect::<Result<_>>()?,
        };
        if poles.len() > super::super::MAX_OBJECTS {
            return Err(Error::invalid(
                "objects",
                poles.len(),
                format!("at most {}", super::super::MAX_OBJECTS),
            ));
        }
        let length = rod.length();
        for (i, load) in opts.loads.iter().enumerate() {
            load.validate(i, length)?;
        }
        let mut states = Vec::with_capacity(poles.len());
        for (i, p) in poles.iter().enumerate() {
            p.validate(opts.pole_label(), i)?;
            states.push(PoleState {
                pole: *p,
                side: p.side.sign(),
                contact: false,
                force: 0.0,
                lock: None,
                offset: 0.0,
            });
        }
        let base = exp.base.pieces()?;
        let n = chain.n;
        let h_of = chain.h;
        let zeta = w.damping_ratio();
        let max_f = model.max_frequency.unwrap_or(exp.rate / 2.0);
        let damping_spec = (zeta > 0.0).then_some(DampingSpec {
            zeta,
            max_frequency: max_f,
            max_modes: model.max_modes,
        });
        let damping = damping_spec.map(|d| damping(&chain, &chain.psi, &[], d));
        let mut run = Run {
            exp,
            chain,
            alpha: Alpha::new(opts.spectral_radius),
            dt,
            base,
            poles: states,
            damping,
            damping_spec,
            damping_sets: Default::default(),
            t: 0.0,
            theta: vec![0.0; n],
            omega: vec![0.0; n],
            acc: vec![0.0; n],
            pseudo: vec![0.0; n],
            trend: None,
            kin: Kinematics::new(n),
            force: vec![0.0; n],
            residual: vec![0.0; n],
            work: SweepWork::new(n),
            pushes: Vec::new(),
            ext: vec![[0.0; 2]; n],
            rhs: vec![0.0; n],
            relative: DVector::zeros(n),
            modal: DVector::zeros(0),
            projection: DVector::zeros(0),
            modal_force: DVector::zeros(n),
            start_energy: None,
            loads: opts
                .loads
                .iter()
                .map(|l| {
                    let (segment, t) = split(l.arc, h_of, n);
                    (*l, segment, t)
                })
                .collect(),
        };
        run.initial_state(opts.pole_label())?;
        Ok(run)
    }

    /// θ, θ̇ at t = 0 (rigid with the base, plus the linearized steady state of its sinusoid for
    /// [`Start::Steady`]) and the accelerations that satisfy the equations of motion there.
    fn initial_state(&mut self, label: &str) -> Result<()> {
        let [phi, rate, _] = base_at(&self.base, 0.0);
        let n = self.chain.n;
        for i in 0..n {
            self.theta[i] = phi + self.chain.psi[i];
            self.omega[i] = rate;
        }
        let first = self.base[0];
        if self.exp.model.start == Start::Steady && first.omega > 0.0 && first.sine.norm() > 0.0 {
            let u = self.steady_sinusoid(first.sine, first.omega);
            for ((th, om), ui) in self.theta.iter_mut().zip(&mut self.omega).zip(&u) {
                *th += ui.im;
                *om += first.omega * ui.re;
            }
        }
        // Sides and overlaps at t = 0.
        self.kin
            .update(self.chain.h, &self.theta, &self.omega, &self.acc);
        for j in 0..self.poles.len() {
            let f = self.foot_of(j);
            let p = &mut self.poles[j];
            if f.on_whisker && p.side * f.gap < 0.0 {
                let (at, _) = p.pole.at(0.0);
                return Err(Error::invalid(
                    format!("{label} {} position", j + 1),
                    format!("({}, {}) m", at[0], at[1]),
                    "clear of the whisker at t = 0, on its side",
                ));
            }
            if !f.on_whisker && f.gap != 0.0 {
                p.side = f.gap.signum();
            }
        }
        self.consistent_accelerations();
        Ok(())
    }

    /// The forced steady state Ũ of the chain linearized at its rest shape, for the base angle
    /// Im[Φ e^{iΩt}]: (K − Ω²M₀ + iΩC) Ũ = Ω² M₀ 1 Φ (θ = φ + ψ + Im[Ũ e^{iΩt}]).
    fn steady_sinusoid(&self, amplitude: Complex64, omega: f64) -> Vec<Complex64> {
        let n = self.chain.n;
        let m0 = mass_at_rest(&self.chain);
        let k = stiffness_matrix(&self.chain);
        let c = match &self.damping {
            Some(d) => {
                &d.y * DMatrix::from_diagonal(&DVector::from_vec(d.c.clone())) * d.y.transpose()
                    + &k * d.stiffness
            }
            None => DMatrix::zeros(n, n),
        };
        let a = DMatrix::from_fn(n, n, |i, j| {
            Complex64::new(k[(i, j)] - omega * omega * m0[(i, j)], omega * c[(i, j)])
        });
        let rhs = DVector::from_fn(n, |i, _| {
            let row: f64 = (0..n).map(|j| m0[(i, j)]).sum();
            amplitude * (omega * omega * row)
        });
        let u = a
            .lu()
            .solve(&rhs)
            .expect("the damped or off-resonance chain is regular");
        u.iter().copied().collect()
    }

    /// The foot of pole `j` on the chain of the current kinematics, at time `t`.
    fn foot_at(&self, j: usize, t: f64) -> Foot {
        let (at, _) = self.poles[j].pole.at(t);
        let k = &self.kin;
        match self.poles[j].lock {
            Some(c) => foot_on_segment(at, &k.pos, &k.cos, &k.sin, self.chain.h, c),
            None => foot(at, &k.pos, &k.cos, &k.sin, self.chain.h),
        }
    }

    /// The foot of pole `j` at the current state.
    fn foot_of(&self, j: usize) -> Foot {
        self.foot_at(j, self.t)
    }

    /// Penetration of pole `j` at the current state when its foot is on the whisker.
    fn depth_of(&self, j: usize) -> Option<f64> {
        let f = self.foot_of(j);
        f.on_whisker.then(|| -self.poles[j].side * f.gap)
    }

    /// Fills the kinematics, the contacts and the residual at (t, θ, θ̇, θ̈), the contact forces
    /// being the poles' current multipliers.
    fn evaluate(&mut self, t: f64, theta: &[f64], omega: &[f64], acc: &[f64]) {
        self.locate(t, theta, omega, acc);
        self.residual_at(t, theta, omega);
    }

    /// The first part of [`Run::evaluate`]: the kinematics and the held contacts' feet
    /// (`self.pushes`), all that the convergence test and the energy check of a step read.
    fn locate(&mut self, t: f64, theta: &[f64], omega: &[f64], acc: &[f64]) {
        self.kin.update(self.chain.h, theta, omega, acc);
        self.pushes.clear();
        for j in 0..self.poles.len() {
            if !self.poles[j].contact {
                continue;
            }
            let f = self.foot_at(j, t);
            if !f.on_whisker {
                continue;
            }
            self.pushes.push(Push { pole: j, foot: f });
        }
    }

    /// The second part of [`Run::evaluate`], after [`Run::locate`] at the same (t, θ, θ̇, θ̈): the
    /// residual R (`self.residual`) and eᵢ·Fᵢ (`self.force`) for the geometric term, with the feet
    /// that `locate` found.
    fn residual_at(&mut self, t: f64, theta: &[f64], omega: &[f64]) {
        let n = self.chain.n;
        let h = self.chain.h;
        let [phi, rate, _] = base_at(&self.base, t);
        // External forces at the nodes: a pushing pole's −s·λ·n_c at its foot.
        let ext = &mut self.ext;
        ext.fill([0.0; 2]);
        for push in &self.pushes {
            let p = &self.poles[push.pole];
            let f = push.foot;
            let nv = f.normal;
            let force = [-p.side * p.force * nv[0], -p.side * p.force * nv[1]];
            add_at(ext, f.segment, f.t, force);
        }
        for &(load, seg, frac) in &self.loads {
            add_at(ext, seg, frac, load.at(t));
        }
        let ch = &self.chain;
        ch.elastic_force(theta, phi, &mut self.force);
        if let Some(d) = &self.damping {
            // C (θ̇ − φ̇Ψ₀): Y (c ∘ Yᵀ(θ̇ − φ̇Ψ₀)).
            for ((r, w), l) in self.relative.iter_mut().zip(omega).zip(&d.lift) {
                *r = w - rate * l;
            }
            if self.modal.len() != d.c.len() {
                self.modal = DVector::zeros(d.c.len());
            }
            d.y.tr_mul_to(&self.relative, &mut self.modal);
            for (m, c) in self.modal.iter_mut().zip(&d.c) {
                *m *= c;
            }
            self.modal_force.gemm(1.0, &d.y, &self.modal, 0.0);
            let f = &self.modal_force;
            // β_K K (θ̇ − φ̇1): joint j's moment rate k_j (θ̇_j − θ̇_{j−1}), θ̇₋₁ = φ̇.
            let rate_moment = |j: usize| {
                let prev = if j == 0 { rate } else { omega[j - 1] };
                d.stiffness * ch.k[j] * (omega[j] - prev)
            };
            let mut here = rate_moment(0);
            for i in 0..n {
                let next = if i + 1 < n { rate_moment(i + 1) } else { 0.0 };
                self.force[i] += f[i] + here - next;
                here = next;
            }
        }
        // Fᵢ = Σ_{k≥i} (m_k a_k − f_k); Rᵢ = h nᵢ·Fᵢ + ∂V/∂θᵢ + Dᵢ.
        let ext = &self.ext;
        let mut tail = [0.0; 2];
        for i in (0..n).rev() {
            let m = ch.mass[i];
            tail[0] += m * self.kin.acc[i][0] - ext[i][0];
            tail[1] += m * self.kin.acc[i][1] - ext[i][1];
            let nv = self.kin.normal(i);
            self.residual[i] = h * (nv[0] * tail[0] + nv[1] * tail[1]) + self.force[i];
            // Keep eᵢ·Fᵢ for the geometric term of the Newton matrix.
            self.force[i] = self.kin.cos[i] * tail[0] + self.kin.sin[i] * tail[1];
        }
    }

    /// Advances one step of length `dt` with the contacts of `self.poles` held: Newton's method on
    /// the accelerations and the contact multipliers (the constraints g = 0 at the step's end).
    /// Where Newton's iteration fails — a step too long for the motion, as when a hard-pressed
    /// whisker snaps along its pole toward the tip — the step is taken as two half steps, down to
    /// [`MIN_STEP_FRACTION`] of the output's step; an error beyond.
    fn step(&mut self, dt: f64) -> Result<()> {
        let start = match self.start_energy {
            Some(e) => e,
            None => {
                let (theta, omega, acc) =
                    (self.theta.clone(), self.omega.clone(), self.acc.clone());
                self.evaluate(self.t, &theta, &omega, &acc);
                let [phi, ..] = base_at(&self.base, self.t);
                (
                    self.energy(&self.theta, phi),
                    self.power(&self.theta, self.t),
                )
            }
        };
        let forces: Vec<f64> = self.poles.iter().map(|p| p.force).collect();
        // From the extrapolated start; if that fails, from the last accelerations, as without a
        // trend (the multipliers reset to theirs); if that does not converge either, with the
        // mass matrix alone in Newton's matrix (`rates` false: another path to the step's
        // solution, which converged in some states of hard-pressed, undamped contacts where the
        // full inertial derivative did not). A solution refused for the energy it creates is not
        // sought again that way: the same solution would be found.
        if self.trend.is_some() && self.newton(dt, true, true, start).is_ok() {
            return Ok(());
        }
        for (p, f) in self.poles.iter_mut().zip(&forces) {
            p.force = *f;
        }
        let result = match self.newton(dt, false, true, start) {
            Err(Failure::Diverged) => {
                for (p, f) in self.poles.iter_mut().zip(&forces) {
                    p.force = *f;
                }
                self.newton(dt, false, false, start)
            }
            other => other,
        };
        match result {
            Ok(()) => Ok(()),
            Err(_) if dt > MIN_STEP_FRACTION * self.dt => {
                for (p, f) in self.poles.iter_mut().zip(&forces) {
                    p.force = *f;
                }
                self.trend = None;
                self.step(0.5 * dt)?;
                self.step(0.5 * dt)
            }
            Err(_) => Err(Error::Numerical {
                context: "exact simulator",
                detail: format!(
                    "Newton's iteration found no solution (converged, creating no energy) at t = {} s, \
                     even in steps of 1/64: try more elements (a whisker bent hard or slipping off a \
                     pole needs its tip resolved), more numerical dissipation (model.spectral_radius \
                     below 0.8, e.g. 0.5), a damping ratio ζ > 0, or more substeps \
                     (docs/simulator.md, \"Hard-pressed whiskers\")",
                    self.t + dt
                ),
            }),
        }
    }

    /// Newton's iteration of [`Run::step`], started from the last accelerations, or from their
    /// linear extrapolation (`predict`); `start` is the energy and the external power at the
    /// step's start ([`ENERGY_TOLERANCE`]). With `rates`, Newton's matrix holds the inertial
    /// forces' whole derivative ([`Kinematics::include_rates`]), else the mass matrix alone:
    /// the same solution, to the same tolerance.
    fn newton(
        &mut self,
        dt: f64,
        predict: bool,
        rates: bool,
        start: (f64, f64),
    ) -> std::result::Result<(), Failure> {
        let Alpha {
            am,
            af,
            gamma,
            beta,
        } = self.alpha;
        let n = self.chain.n;
        let h = self.chain.h;
        let t1 = self.t + dt;
        let cq = dt * dt * beta * (1.0 - af) / (1.0 - am);
        // The predictor: θ̈ extrapolated linearly from the last step (only the starting point of
        // Newton's iteration, which converges to the same solution from any nearby start).
        let mut a_true = match self.trend.as_ref().filter(|_| predict) {
            Some(rate) => self.acc.iter().zip(rate).map(|(a, r)| a + dt * r).collect(),
            None => self.acc.clone(),
        };
        let mut theta = vec![0.0; n];
        let mut omega = vec![0.0; n];
        let mut pseudo = vec![0.0; n];
        let mut x = vec![0.0_f64; n];
        let mut b = Tridiagonal {
            diag: vec![0.0; n],
            off: vec![0.0; n],
        };
        // The feet at the last two evaluations (older first): pole, segment, at its end node.
        let mut history: [Vec<(usize, usize, bool)>; 2] = [Vec::new(), Vec::new()];
        let mut gaps: Vec<f64> = Vec::with_capacity(self.poles.len());
        // The damping correction's factor per mode, the same for the whole step (made at the
        // first solve: none for a step that converges at once).
        let mut factors: Vec<f64> = Vec::new();
        for iteration in 0..MAX_NEWTON {
            for i in 0..n {
                pseudo[i] =
                    ((1.0 - af) * a_true[i] + af * self.acc[i] - am * self.pseudo[i]) / (1.0 - am);
                theta[i] = self.theta[i]
                    + dt * self.omega[i]
                    + dt * dt * ((0.5 - beta) * self.pseudo[i] + beta * pseudo[i]);
                omega[i] =
                    self.omega[i] + dt * ((1.0 - gamma) * self.pseudo[i] + gamma * pseudo[i]);
            }
            // The kinematics and feet first: the convergence test needs no residual, so the
            // step's last evaluation (at the accepted state) computes none.
            self.locate(t1, &theta, &omega, &a_true);
            // A foot that alternates at a corner (node c and segment c + 1, or node c and the inside
            // of its own segment c, …) is kept on a segment's line from then on: the segment of the
            // foot inside one, or the current one (the feet are recorded only from the two
            // iterations before the check: no work in the iterations that converge early).
            if iteration + 2 >= LOCK_AFTER {
                let feet: Vec<(usize, usize, bool)> = self
                    .pushes
                    .iter()
                    .map(|p| (p.pole, p.foot.segment, p.foot.t == 1.0))
                    .collect();
                if iteration >= LOCK_AFTER {
                    for &(j, c, node) in &feet {
                        let seen = |h: &Vec<(usize, usize, bool)>| {
                            h.iter().find(|f| f.0 == j).map(|f| (f.1, f.2))
                        };
                        if let (Some(a), Some(b)) = (seen(&history[0]), seen(&history[1]))
                            && a == (c, node)
                            && b != a
                            && b.0.abs_diff(c) <= 1
                            && self.poles[j].lock.is_none()
                        {
                            self.poles[j].lock = Some(if node && !b.1 { b.0 } else { c });
                        }
                    }
                }
                history.swap(0, 1);
                history[1] = feet;
            }
            gaps.clear();
            gaps.extend(
                self.pushes
                    .iter()
                    .map(|p| p.foot.gap - self.poles[p.pole].offset),
            );
            if iteration > 0
                && x.iter().all(|d| d.abs() <= ANGLE_TOLERANCE)
                && gaps.iter().all(|g| g.abs() <= GAP_TOLERANCE * h)
            {
                let [phi1, ..] = base_at(&self.base, t1);
                let (e1, p1) = (self.energy(&theta, phi1), self.power(&theta, t1));
                let (e0, p0) = start;
                let work = 0.5 * dt * (p0 + p1);
                let created = e1 - e0 - work;
                if created > ENERGY_TOLERANCE * (e0 + 0.5 * dt * (p0.abs() + p1.abs())) {
                    self.unlock();
                    return Err(Failure::Refused);
                }
                self.start_energy = Some((e1, p1));
                self.t = t1;
                self.theta = theta;
                self.omega = omega;
                // A short step (an onset located, a remainder) gives no trend worth extrapolating.
                self.trend = (dt >= 0.5 * self.dt).then(|| {
                    a_true
                        .iter()
                        .zip(&self.acc)
                        .map(|(a, b)| (a - b) / dt)
                        .collect()
                });
                self.acc = a_true;
                self.pseudo = pseudo;
                self.unlock();
                return Ok(());
            }
            self.residual_at(t1, &theta, &omega);
            // B: the joint springs and the geometric term −h eᵢ·Fᵢ.
            let ch = &self.chain;
            // The stiffness-proportional damping's part, through θ̇ = θ̇(θ): × (1 + β_Kγ/(β dt)).
            let viscous = self
                .damping
                .as_ref()
                .map_or(0.0, |d| d.stiffness * gamma / (beta * dt));
            for i in 0..n {
                let next = if i + 1 < n { ch.k[i + 1] } else { 0.0 };
                b.diag[i] = (1.0 + viscous) * (ch.k[i] + next) - h * self.force[i];
                b.off[i] = -(1.0 + viscous) * next;
            }
            for (r, res) in self.rhs.iter_mut().zip(&self.residual) {
                *r = -res;
            }
            // The inertial forces' derivative with θ̇ and θ̈ tied to θ by the step (their
            // centripetal part too: Newton's iteration then converges faster than linearly).
            if rates {
                self.kin
                    .include_rates(cq, gamma / (beta * dt), &omega, &a_true);
            }
            solve(
                &self.kin,
                &ch.mass,
                h,
                1.0 / cq,
                &b,
                &self.rhs,
                &mut self.work,
                &mut x,
            );
            if factors.is_empty() {
                factors = self.damping_factors(gamma / (beta * dt), cq, viscous);
            }
            self.damping_correction(&factors, &mut x);
            if !self.pushes.is_empty() {
                self.contact_correction(&b, &factors, &gaps, &mut x);
            }
            if x.iter().any(|d| !d.is_finite()) {
                break;
            }
            for i in 0..n {
                a_true[i] += x[i] / cq;
            }
        }
        self.unlock();
        Err(Failure::Diverged)
    }

    /// Lets every contact's foot go back to the nearest point ([`LOCK_AFTER`]).
    fn unlock(&mut self) {
        for p in &mut self.poles {
            p.lock = None;
        }
    }

    /// The contacts' part of the Newton step. With J the Newton matrix, x₀ = J⁻¹(−R) and
    /// vⱼ = J⁻¹Gⱼ, the step is Δθ = x₀ + Σⱼ μⱼ vⱼ with Σⱼ (G_k·vⱼ) μⱼ = −g_k − G_k·x₀ (the
    /// linearized constraints), and the multipliers change by Δλⱼ = sⱼ μⱼ.
    fn contact_correction(
        &mut self,
        b: &Tridiagonal,
        factors: &[f64],
        gaps: &[f64],
        x: &mut [f64],
    ) {
        let n = self.chain.n;
        let h = self.chain.h;
        let m = self.pushes.len();
        let g: Vec<Vec<f64>> = self.pushes.iter().map(|p| self.gradient(&p.foot)).collect();
        let mut v = vec![vec![0.0; n]; m];
        // The Newton matrix of the step's own solve, just made (`newton`): its sweep is reused.
        for (gi, vi) in g.iter().zip(v.iter_mut()) {
            resolve(&self.kin, h, b, gi, &mut self.work, vi);
            self.damping_correction(factors, vi);
        }
        let s = DMatrix::from_fn(m, m, |k, j| dot(&g[k], &v[j]));
        let rhs = DVector::from_fn(m, |k, _| -gaps[k] - dot(&g[k], x));
        if let Some(mu) = s.lu().solve(&rhs) {
            for (j, vj) in v.iter().enumerate() {
                for i in 0..n {
                    x[i] += vj[i] * mu[j];
                }
                let pole = &mut self.poles[self.pushes[j].pole];
                pole.force += pole.side * mu[j];
            }
        }
    }

    /// The modal damping's part of the Newton matrix, J + r·Y D Yᵀ (r = ∂θ̇/∂θ = γ/(β dt),
    /// D = diag(c)), applied to x = J⁻¹ρ by Woodbury's identity with J⁻¹Y ≈ Φ diag(zᵢ),
    /// zᵢ = 1/(1/c_q + (1 + v)ωᵢ²) — exact for the chain linearized where the set's modes were
    /// computed (J Φ = MΦ/c_q + (1 + v)KΦ there, v the stiffness damping's factor): x ← x − Φ
    /// diag(zᵢ rcᵢ/(1 + zᵢ rcᵢ)) Yᵀx. Newton's iteration converges to the same solution with or
    /// without it (the residual is exact); with it, in fewer iterations, since the modal damping
    /// is then no longer missing from the matrix. `factors` are the step's
    /// zᵢ rcᵢ/(1 + zᵢ rcᵢ) ([`Run::damping_factors`]).
    fn damping_correction(&mut self, factors: &[f64], x: &mut [f64]) {
        let Some(d) = &self.damping else { return };
        let n = x.len();
        let proj = &mut self.projection;
        if proj.len() != d.c.len() {
            *proj = DVector::zeros(d.c.len());
        }
        d.y.tr_mul_to(&nalgebra::DVectorView::from_slice(x, n), proj);
        for (p, f) in proj.iter_mut().zip(factors) {
            *p *= f;
        }
        nalgebra::DVectorViewMut::from_slice(x, n).gemv(-1.0, &d.phi, proj, 1.0);
    }

    /// The factors zᵢ rcᵢ/(1 + zᵢ rcᵢ) of [`Run::damping_correction`], one per damped mode, for the
    /// step's r = γ/(β dt), c_q and stiffness damping factor v (none without damping).
    fn damping_factors(&self, rate: f64, cq: f64, viscous: f64) -> Vec<f64> {
        let Some(d) = &self.damping else {
            return Vec::new();
        };
        d.c.iter()
            .zip(&d.omega2)
            .map(|(&c, &w2)| {
                let z = 1.0 / (1.0 / cq + (1.0 + viscous) * w2);
                z * rate * c / (1.0 + z * rate * c)
            })
            .collect()
    }

    /// The contact's constraint gradient G = ∂g/∂θ = −ν·∂r_foot/∂θ (the foot held at its material
    /// point; the motion of the foot along the curve does not change g to first order): −h ν·nᵢ
    /// before the foot's segment c, −t·h ν·n_c on it, 0 beyond.
    fn gradient(&self, f: &Foot) -> Vec<f64> {
        let h = self.chain.h;
        let c = f.segment;
        let nu = f.normal;
        (0..self.chain.n)
            .map(|i| {
                let weight = match i.cmp(&c) {
                    std::cmp::Ordering::Less => 1.0,
                    std::cmp::Ordering::Equal => f.t,
                    std::cmp::Ordering::Greater => return 0.0,
                };
                let ni = self.kin.normal(i);
                -h * weight * (ni[0] * nu[0] + ni[1] * nu[1])
            })
            .collect()
    }

    /// θ̈ (and the contact forces) that satisfy the equations of motion at the current (t, θ, θ̇):
    /// M θ̈ = −R(θ̈ = 0) + Σ sⱼλⱼGⱼ with Gⱼ·θ̈ = 0 for the held contacts (their accelerations along
    /// the constraint, the curvature terms neglected), a contact that would pull let go; the
    /// generalized-α history restarts from it.
    fn consistent_accelerations(&mut self) {
        let n = self.chain.n;
        let h = self.chain.h;
        let zero_acc = vec![0.0; n];
        let (theta, omega) = (self.theta.clone(), self.omega.clone());
        for p in &mut self.poles {
            p.force = 0.0;
        }
        self.evaluate(self.t, &theta, &omega, &zero_acc);
        if let Some(spec) = self.damping_spec {
            let key: Vec<(usize, usize)> = self
                .pushes
                .iter()
                .map(|p| (p.pole, p.foot.segment))
                .collect();
            let d = match self.damping_sets.get(&key) {
                Some(d) => d.clone(),
                None => {
                    let g: Vec<Vec<f64>> =
                        self.pushes.iter().map(|p| self.gradient(&p.foot)).collect();
                    let d = damping(&self.chain, &theta, &g, spec);
                    self.damping_sets.insert(key, d.clone());
                    d
                }
            };
            self.damping = Some(d);
            self.evaluate(self.t, &theta, &omega, &zero_acc);
        }
        let zero = Tridiagonal {
            diag: vec![0.0; n],
            off: vec![0.0; n],
        };
        let mut a0 = vec![0.0; n];
        let r: Vec<f64> = self.residual.iter().map(|r| -r).collect();
        solve(
            &self.kin,
            &self.chain.mass,
            h,
            1.0,
            &zero,
            &r,
            &mut self.work,
            &mut a0,
        );
        let m = self.pushes.len();
        if m > 0 {
            let g: Vec<Vec<f64>> = self.pushes.iter().map(|p| self.gradient(&p.foot)).collect();
            let mut w = vec![vec![0.0; n]; m];
            // The mass matrix of the solve for a0 above: its sweep is reused.
            for (gi, wi) in g.iter().zip(w.iter_mut()) {
                resolve(&self.kin, h, &zero, gi, &mut self.work, wi);
            }
            let s = DMatrix::from_fn(m, m, |k, j| dot(&g[k], &w[j]));
            let rhs = DVector::from_fn(m, |k, _| -dot(&g[k], &a0));
            if let Some(mu) = s.lu().solve(&rhs) {
                for j in 0..m {
                    let pole = &mut self.poles[self.pushes[j].pole];
                    let lambda = pole.side * mu[j];
                    if lambda > 0.0 || !pole.pole.release {
                        pole.force = lambda;
                        for i in 0..n {
                            a0[i] += w[j][i] * mu[j];
                        }
                    }
                }
            }
        }
        self.acc.clone_from(&a0);
        self.pseudo.clone_from(&a0);
        self.trend = None;
        self.evaluate(self.t, &theta, &omega, &a0);
        self.start_energy = None;
    }

    fn saved(&self) -> Saved {
        Saved {
            t: self.t,
            theta: self.theta.clone(),
            omega: self.omega.clone(),
            acc: self.acc.clone(),
            pseudo: self.pseudo.clone(),
            trend: self.trend.clone(),
            poles: self.poles.clone(),
        }
    }

    fn restore(&mut self, s: &Saved) {
        self.t = s.t;
        self.theta.clone_from(&s.theta);
        self.omega.clone_from(&s.omega);
        self.acc.clone_from(&s.acc);
        self.pseudo.clone_from(&s.pseudo);
        self.trend.clone_from(&s.trend);
        self.poles.clone_from(&s.poles);
        self.start_energy = None;
    }

    /// Steps to `target` (s): each onset is located and made a plastic impact; a contact whose
    /// force would pull, or whose foot left the whisker past its tip, is let go at the step's end.
    fn advance_to(&mut self, target: f64, events: &mut Vec<Event>) -> Result<()> {
        // Events without a step's progress: a contact that chatters faster than it can be
        // followed is an error, never an endless loop.
        let (mut stalled, mut since) = (0usize, self.t);
        loop {
            if self.t > since + 0.5 * self.dt {
                (stalled, since) = (0, self.t);
            } else {
                stalled += 1;
                if stalled > MAX_STALLED {
                    return Err(Error::Numerical {
                        context: "exact simulator",
                        detail: format!(
                            "a contact chatters: {MAX_STALLED} contact events within one step at \
                             t = {} s (try fewer substeps or a larger spectral_radius)",
                            self.t
                        ),
                    });
                }
            }
            // A remainder below a thousandth of a step is absorbed into the step before it (a
            // tiny step makes the Newton matrix β′M ∝ 1/dt² and the multipliers meaningless).
            let remaining = target - self.t;
            if remaining <= 1e-3 * self.dt {
                break;
            }
            let dt = if remaining < 1.001 * self.dt {
                remaining
            } else {
                self.dt.min(remaining - 1e-3 * self.dt)
            };
            let saved = self.saved();
            self.step(dt)?;
            let release = (0..self.poles.len()).find(|&j| {
                let p = &self.poles[j];
                p.contact && (p.pole.release && p.force < 0.0 || !self.foot_of(j).on_whisker)
            });
            if let Some(j) = release {
                // Let go at the step's end (the event placed where the force, interpolated
                // linearly between the steps, vanished); the step is not taken again, so a
                // force that pulls lasts at most one step.
                let (f0, f1) = (saved.poles[j].force.max(0.0), self.poles[j].force);
                let frac = if f1 < 0.0 { f0 / (f0 - f1) } else { 1.0 };
                self.record(j, EventKind::Detach, events);
                if let Some(e) = events.last_mut() {
                    e.time = saved.t + frac * dt;
                }
                self.poles[j].contact = false;
                self.poles[j].force = 0.0;
                self.consistent_accelerations();
                continue;
            }
            let onset = (0..self.poles.len())
                .find(|&j| !self.poles[j].contact && self.depth_of(j).is_some_and(|d| d > 0.0));
            if let Some(j) = onset {
                self.locate_onset(j, &saved, dt)?;
                self.impact(j, events);
                continue;
            }
            self.update_sides();
        }
        Ok(())
    }

    /// From `saved` (pole `j` clear), steps to the time at which it first penetrates by at most a
    /// small fraction of its penetration at the end of the full step `dt` (regula falsi on the
    /// penetration; the state left is on the penetrating side).
    fn locate_onset(&mut self, j: usize, saved: &Saved, dt: f64) -> Result<()> {
        let full = self.depth_of(j).expect("an onset penetrates");
        self.restore(saved);
        let (theta, omega, acc) = (self.theta.clone(), self.omega.clone(), self.acc.clone());
        self.kin.update(self.chain.h, &theta, &omega, &acc);
        let d0 = self.depth_of(j).unwrap_or(-full);
        if d0 >= 0.0 {
            // Already touching at the step's start (it was just let go): the impact is there.
            return Ok(());
        }
        let (mut lo, mut d_lo) = (0.0, d0);
        let (mut hi, mut d_hi) = (dt, full);
        for _ in 0..ONSET_ITERATIONS {
            if d_hi <= ONSET_DEPTH * full || hi - lo <= 1e-6 * dt {
                break;
            }
            let frac = lo + (hi - lo) * (-d_lo / (d_hi - d_lo)).clamp(0.05, 0.95);
            self.restore(saved);
            self.step(frac)?;
            match self.depth_of(j) {
                Some(d) if d > 0.0 => (hi, d_hi) = (frac, d),
                d => (lo, d_lo) = (frac, d.unwrap_or(d_lo).min(0.0)),
            }
        }
        self.restore(saved);
        self.step(hi)
    }

    /// The perfectly plastic impact of pole `j`, as in the linear simulator: the whisker's velocity
    /// changes by the impulse along the contact's constraint gradient G that brings the gap rate
    /// to zero (Gauss's principle: θ̇ ← θ̇ − M⁻¹Gᵀ (G θ̇ + n_c·Ṗ)/(G M⁻¹ Gᵀ)); the contact then
    /// holds and the accelerations are made consistent.
    fn impact(&mut self, j: usize, events: &mut Vec<Event>) {
        let n = self.chain.n;
        let h = self.chain.h;
        let f = self.foot_of(j);
        let (_, pole_velocity) = self.poles[j].pole.at(self.t);
        let g = self.gradient(&f);
        let nc = f.normal;
        let [phi, ..] = base_at(&self.base, self.t);
        let before = self.energy(&self.theta, phi);
        // dg/dt = G·θ̇ + ν·Ṗ; the pole closes in while s·dg/dt < 0.
        let rate = dot(&g, &self.omega) + nc[0] * pole_velocity[0] + nc[1] * pole_velocity[1];
        if self.poles[j].side * rate < 0.0 {
            let zero = Tridiagonal {
                diag: vec![0.0; n],
                off: vec![0.0; n],
            };
            let mut minv_g = vec![0.0; n];
            solve(
                &self.kin,
                &self.chain.mass,
                h,
                1.0,
                &zero,
                &g,
                &mut self.work,
                &mut minv_g,
            );
            let mu = rate / dot(&g, &minv_g);
            for (w, m) in self.omega.iter_mut().zip(&minv_g) {
                *w -= mu * m;
            }
        }
        self.poles[j].contact = true;
        self.poles[j].offset = f.gap;
        self.consistent_accelerations();
        let after = self.energy(&self.theta, phi);
        self.record(j, EventKind::Contact, events);
        if let Some(e) = events.last_mut() {
            e.energy_change = after - before;
        }
    }

    /// Records an event of pole `j` at the current state.
    fn record(&self, j: usize, kind: EventKind, events: &mut Vec<Event>) {
        let h = self.chain.h;
        let f = self.foot_of(j);
        let start = if f.segment == 0 {
            [0.0, 0.0]
        } else {
            self.kin.pos[f.segment - 1]
        };
        let point = [
            start[0] + f.t * h * self.kin.cos[f.segment],
            start[1] + f.t * h * self.kin.sin[f.segment],
        ];
        let arc = (f.segment as f64 + f.t) * h;
        let [phi, ..] = base_at(&self.base, self.t);
        events.push(Event {
            kind,
            object: j,
            time: self.t,
            angle: phi,
            distance: point[0].hypot(point[1]),
            contact: 1.0 - arc / self.exp.whisker.length(),
            // U is −(the component along the base's normal (−sin φ, cos φ)).
            position: point[0] * phi.sin() - point[1] * phi.cos(),
            energy_change: 0.0,
        });
    }

    /// The side of each pole whose foot is off the whisker (not yet reached, or slipped past).
    fn update_sides(&mut self) {
        for j in 0..self.poles.len() {
            if self.poles[j].contact {
                continue;
            }
            let f = self.foot_of(j);
            if !f.on_whisker && f.gap != 0.0 {
                self.poles[j].side = f.gap.signum();
            }
        }
    }

    /// The base torque (N·m): the moment of the clamp on the whisker, positive against protraction
    /// (docs/model.md §2).
    fn torque(&self) -> f64 {
        let [phi, ..] = base_at(&self.base, self.t);
        self.chain.clamp_moment(&self.theta, phi)
    }

    fn go(&mut self) -> Result<Simulation> {
        let exp = self.exp;
        let samples = (exp.duration * exp.rate).round() as usize;
        let w = &exp.whisker;
        let ei_base = w.bending_stiffness_base() * exp.model.modulus.at(1.0);
        let np = self.poles.len();
        let mut out = Simulation {
            elements: self.chain.n,
            force: vec![Vec::with_capacity(samples + 1); np],
            ..Default::default()
        };
        let mut snapshots: Vec<(usize, f64)> = exp.snapshots.iter().copied().enumerate().collect();
        snapshots.sort_by(|a, b| a.1.total_cmp(&b.1));
        let mut next_snapshot = 0;
        let mut profiles = vec![Vec::new(); exp.snapshots.len()];
        for sample in 0..=samples {
            let t = sample as f64 / exp.rate;
            if sample > 0 {
                while next_snapshot < snapshots.len() && snapshots[next_snapshot].1 < t {
                    let target = snapshots[next_snapshot].1;
                    if target > self.t {
                        self.advance_to(target, &mut out.events)?;
                    }
                    profiles[snapshots[next_snapshot].0] = self.profile(exp.profile_points);
                    next_snapshot += 1;
                }
                self.advance_to(t, &mut out.events)?;
            }
            while next_snapshot < snapshots.len() && snapshots[next_snapshot].1 <= t {
                profiles[snapshots[next_snapshot].0] = self.profile(exp.profile_points);
                next_snapshot += 1;
            }
            let [phi, ..] = base_at(&self.base, t);
            let torque = self.torque();
            out.time.push(t);
            out.angle.push(phi);
            out.torque.push(torque);
            out.curvature.push(torque / ei_base);
            for (j, f) in out.force.iter_mut().enumerate() {
                let held = self.pushes.iter().any(|p| p.pole == j);
                f.push(if held { self.poles[j].force } else { 0.0 });
            }
            if exp.energy {
                out.energy.push(self.energy(&self.theta, phi));
                out.power.push(self.power(&self.theta, t));
            }
        }
        if !exp.snapshots.is_empty() {
            let s_tip = w.s_tip();
            let m = exp.profile_points;
            out.profiles = Profiles {
                s: (0..m)
                    .map(|i| s_tip + (1.0 - s_tip) * i as f64 / (m - 1) as f64)
                    .collect(),
                time: exp.snapshots.clone(),
                displacement: profiles,
            };
        }
        Ok(out)
    }

    /// The power (W) of the external forces on the whisker at the current state (the kinematics
    /// and contacts of the last evaluation, at time `t`): the clamp's moment on the turning base,
    /// each held pole's force −s·λ·ν on the moving pole's point, the dead loads on their material
    /// points. The energy balance: d(kinetic + bending)/dt = this power − the damping's losses.
    fn power(&self, theta: &[f64], t: f64) -> f64 {
        let [phi, rate, _] = base_at(&self.base, t);
        let mut power = self.chain.clamp_moment(theta, phi) * rate;
        for p in &self.pushes {
            let pole = &self.poles[p.pole];
            let nv = p.foot.normal;
            let (_, v) = pole.pole.at(t);
            power += -pole.side * pole.force * (nv[0] * v[0] + nv[1] * v[1]);
        }
        for &(load, seg, frac) in &self.loads {
            let f = load.at(t);
            let v0 = if seg == 0 {
                [0.0, 0.0]
            } else {
                self.kin.vel[seg - 1]
            };
            let v1 = self.kin.vel[seg];
            for k in 0..2 {
                power += f[k] * ((1.0 - frac) * v0[k] + frac * v1[k]);
            }
        }
        power
    }

    /// Kinetic + bending energy (J) at the angles `theta` (the velocities of the last evaluation).
    fn energy(&self, theta: &[f64], phi: f64) -> f64 {
        let kinetic: f64 = (0..self.chain.n)
            .map(|k| {
                let v = self.kin.vel[k];
                0.5 * self.chain.mass[k] * (v[0] * v[0] + v[1] * v[1])
            })
            .sum();
        kinetic + self.chain.bending_energy(theta, phi)
    }

    /// U(s) at the current state: the displacement normal to the base's direction, in the base's
    /// frame, relative to the rest shape there (the linear model's U for small deflections), at
    /// `points` values of s uniform on [s_tip, 1].
    fn profile(&self, points: usize) -> Vec<f64> {
        let w = &self.exp.whisker;
        let (l, s_tip) = (w.length(), w.s_tip());
        let h = self.chain.h;
        let n = self.chain.n;
        let [phi, ..] = base_at(&self.base, self.t);
        let (sp, cp) = phi.sin_cos();
        (0..points)
            .map(|i| {
                let s = s_tip + (1.0 - s_tip) * i as f64 / (points - 1).max(1) as f64;
                let sigma = (l * (1.0 - s)).clamp(0.0, n as f64 * h);
                let seg = ((sigma / h).floor() as usize).min(n - 1);
                let frac = sigma / h - seg as f64;
                let start = if seg == 0 {
                    [0.0, 0.0]
                } else {
                    self.kin.pos[seg - 1]
                };
                let p = [
                    start[0] + frac * h * self.kin.cos[seg],
                    start[1] + frac * h * self.kin.sin[seg],
                ];
                // Rest chain point at the same arc length, rotated by φ.
                let mut rest = [0.0; 2];
                for k in 0..seg {
                    rest[0] += h * self.chain.psi[k].cos();
                    rest[1] += h * self.chain.psi[k].sin();
                }
                rest[0] += frac * h * self.chain.psi[seg].cos();
                rest[1] += frac * h * self.chain.psi[seg].sin();
                // In the base frame: rotate p by −φ.
                let local_y = -sp * p[0] + cp * p[1];
                -(local_y - rest[1])
            })
            .collect()
    }
}

/// M₀, the chain's mass matrix at its rest shape (any rigid rotation of it).
fn mass_at_rest(chain: &Chain) -> DMatrix<f64> {
    mass_matrix(chain, &chain.psi)
}

/// M(θ), the chain's mass matrix: M_ij = h² cos(θᵢ − θ_j) Σ_{k≥max(i,j)} m_k.
fn mass_matrix(chain: &Chain, theta: &[f64]) -> DMatrix<f64> {
    let n = chain.n;
    let mut tail = vec![0.0; n];
    let mut acc = 0.0;
    for k in (0..n).rev() {
        acc += chain.mass[k];
        tail[k] = acc;
    }
    let h2 = chain.h * chain.h;
    DMatrix::from_fn(n, n, |i, j| {
        h2 * (theta[i] - theta[j]).cos() * tail[i.max(j)]
    })
}

/// K, the chain's (constant) stiffness matrix.
fn stiffness_matrix(chain: &Chain) -> DMatrix<f64> {
    let n = chain.n;
    let mut k = DMatrix::zeros(n, n);
    for i in 0..n {
        let next = if i + 1 < n { chain.k[i + 1] } else { 0.0 };
        k[(i, i)] = chain.k[i] + next;
        if i + 1 < n {
            k[(i, i + 1)] = -next;
            k[(i + 1, i)] = -next;
        }
    }
    k
}

/// The chain's clamped modes at rest (K φ = ω² M₀ φ, φᵀM₀φ = 1), ascending, with ω (rad/s).
#[cfg(test)]
pub(super) fn modes_at_rest(chain: &Chain) -> (Vec<f64>, DMatrix<f64>) {
    let m0 = mass_at_rest(chain);
    let k = stiffness_matrix(chain);
    let l = m0
        .clone()
        .cholesky()
        .expect("the mass matrix is positive definite")
        .l();
    let linv = l
        .clone()
        .try_inverse()
        .expect("a Cholesky factor is invertible");
    let a = &linv * k * linv.transpose();
    let a = (&a + a.transpose()) * 0.5;
    let eig = a.symmetric_eigen();
    let mut order: Vec<usize> = (0..eig.eigenvalues.len()).collect();
    order.sort_by(|&i, &j| eig.eigenvalues[i].total_cmp(&eig.eigenvalues[j]));
    let omega = order
        .iter()
        .map(|&i| eig.eigenvalues[i].max(0.0).sqrt())
        .collect();
    let vecs = DMatrix::from_fn(m0.nrows(), order.len(), |r, c| {
        eig.eigenvectors[(r, order[c])]
    });
    (omega, linv.transpose() * vecs)
}

/// The damping of the chain at θ with the contacts of constraint gradients `g` held: the modes of
/// the chain linearized there (K, M(θ)) in the null space of the gradients, those below the
/// frequency limit damped at ζ, as the linear simulator damps the modes of each set of contacts.
fn damping(chain: &Chain, theta: &[f64], g: &[Vec<f64>], spec: DampingSpec) -> Damping {
    let n = chain.n;
    let m = mass_matrix(chain, theta);
    let k = stiffness_matrix(chain);
    let ones = DVector::from_element(n, 1.0);
    // The null space of the gradients (an orthonormal basis N, n × (n − c)) and the lifting
    // Ψ₀ = 1 − K⁻¹Gᵀ(GK⁻¹Gᵀ)⁻¹G1: the static shape of a unit base rotation with the contacts held
    // (K1 is the clamp's reaction alone, so the correction is the contacts' static response).
    let (basis, lift) = if g.is_empty() {
        (DMatrix::identity(n, n), ones)
    } else {
        let gm = DMatrix::from_fn(g.len(), n, |r, c| g[r][c]);
        let svd = gm.transpose().svd(true, false);
        let u = svd.u.expect("asked for U");
        // The projector I − UUᵀ onto the null space: its eigenvectors of eigenvalue 1.
        let projector = DMatrix::<f64>::identity(n, n) - &u * u.transpose();
        let eig = projector.symmetric_eigen();
        let keep: Vec<usize> = (0..n).filter(|&i| eig.eigenvalues[i] > 0.5).collect();
        let basis = DMatrix::from_fn(n, keep.len(), |r, c| eig.eigenvectors[(r, keep[c])]);
        let kinv_gt = k
            .clone()
            .lu()
            .solve(&gm.transpose())
            .expect("the clamped chain's stiffness is regular");
        let s = &gm * &kinv_gt;
        let mu = s.lu().solve(&(&gm * &ones)).expect("independent contacts");
        (basis, ones - kinv_gt * mu)
    };
    let kr = basis.transpose() * &k * &basis;
    let mr = basis.transpose() * &m * &basis;
    let l = mr
        .cholesky()
        .expect("the mass matrix is positive definite")
        .l();
    let linv = l.try_inverse().expect("a Cholesky factor is invertible");
    let a = &linv * kr * linv.transpose();
    let a = (&a + a.transpose()) * 0.5;
    let eig = a.symmetric_eigen();
    let mut order: Vec<usize> = (0..eig.eigenvalues.len()).collect();
    order.sort_by(|&i, &j| eig.eigenvalues[i].total_cmp(&eig.eigenvalues[j]));
    let omega: Vec<f64> = order
        .iter()
        .map(|&i| eig.eigenvalues[i].max(0.0).sqrt())
        .collect();
    let kept = omega
        .iter()
        .take(spec.max_modes)
        .take_while(|w| **w <= 2.0 * std::f64::consts::PI * spec.max_frequency)
        .count();
    let vecs = DMatrix::from_fn(eig.eigenvectors.nrows(), kept, |r, c| {
        eig.eigenvectors[(r, order[c])]
    });
    let phi = &basis * (linv.transpose() * vecs);
    // ζᵢ = β_Kωᵢ/2 from the stiffness part reaches ζ at the limit and grows beyond it; below it the
    // modal part makes up the rest, never negative (so the Newton matrix, which leaves the modal
    // part out, only underestimates a positive damping and Newton's iteration still converges).
    let stiffness = 2.0 * spec.zeta / (2.0 * std::f64::consts::PI * spec.max_frequency);
    Damping {
        y: m * &phi,
        phi,
        omega2: omega[..kept].iter().map(|w| w * w).collect(),
        c: omega[..kept]
            .iter()
            .map(|w| 2.0 * spec.zeta * w - stiffness * w * w)
            .collect(),
        lift: lift.iter().copied().collect(),
        stiffness,
    }
}
