//! The time-domain simulator of the paper's experiments (Fig. 1C, Fig. 8A): the linear Euler–Bernoulli
//! cone of Eq. 1 on [s_tip, 1] discretized by finite elements ([`crate::fem`]), clamped at the base to a
//! prescribed angle φ(t), against point objects that touch, push and let go.
//!
//! # Equations
//! The quintic Hermite discretization of Eq. 1 is K u + k² M ü = f (K, M from [`crate::fem::Assembly`],
//! u the nodal vector of U in metres, k the timescale of Eq. 1, f the reactions at constrained dofs).
//! Between two events the constraints are fixed: the base holds U(1) = 0, U'(1) = g₀ = Lφ(t), and each
//! object in contact holds the value dof of its node at its lateral position g_c = y_c(t). Then
//!
//! u = Σ_c g_c(t) Φ_c + Σᵢ qᵢ(t) Vᵢ,
//!
//! with Φ_c the static liftings (Eq. 4 with a unit value of g_c and zero for the others) and Vᵢ the
//! M-normalized eigenmodes of the constrained problem (Eq. 5 with interior pins). Because KΦ_c vanishes
//! on the free dofs, the modal equations decouple exactly:
//!
//! q̈ᵢ + 2ζωᵢq̇ᵢ + ωᵢ²qᵢ = −Σ_c cᵢ_c g̈_c(t),  cᵢ_c = VᵢᵀMΦ_c,  ωᵢ = μᵢ/k,
//!
//! the finite-element counterpart of Eq. 6–7 and Eq. 11. **Damping** is modal: each kept mode of each
//! constraint set has the damping ratio ζ of the whisker (0 for checks); it acts on the modal
//! coordinates, i.e. on the motion relative to the quasi-static liftings, as in the paper's model.
//! The motions are piecewise (cubic polynomial + sinusoid, [`program`]), so on each piece the forcing is
//! a line plus a sinusoid and qᵢ(t) = particular + Re[Aᵢ e^{λᵢ(t − t₀)}] exactly (no time-stepping error);
//! outputs are advanced sample to sample by the complex factors e^{λᵢΔt}.
//!
//! **Forces.** The generalized force that the constraint c exerts on the whisker, conjugate to g_c, is
//! Q_c = Φ_cᵀ(Ku + k²Mü + damping) = Σ_d s_cd g_d + k² Σ_d R_cd g̈_d − Σᵢ μᵢ² cᵢ_c qᵢ,
//! with s_cd = Φ_cᵀKΦ_d the static reactions and R_cd = Φ_cᵀMΦ_d − Σᵢ cᵢ_c cᵢ_d the inertia of the
//! liftings beyond the kept modes. The base torque (Eq. 2) is M = EI(1)/L²·Q₀ (Q₀ = U''(1) in the static
//! case, the superconvergent reaction of [`crate::fem::FemField::base_moment`]) and the contact force
//! EI(1)/L³·Q_c. These are exactly the forces whose power changes the energy of the discretized,
//! truncated system: dE/dt = Σ_c Q_c ġ_c − Σᵢ 2ζωᵢ k² q̇ᵢ² (tested).
//!
//! **Events.** An object not in contact is reached when the gap side·(U(s_c) − y_c) becomes negative;
//! an object in contact is released when its force side·Q_c would pull. Both are located between
//! output samples by regula falsi on the exact solution. At an onset the velocity of the contact point
//! jumps to the object's (a perfectly plastic impact): the new modal state is the M-orthogonal projection
//! of the old one (Gauss's principle), which loses the impact energy reported with the event. A graze
//! that enters and leaves the object between two samples is not seen.
//!
//! **Truncation.** Each constraint set keeps its modes below `max_frequency` (default: the output
//! Nyquist frequency rate/2) — the high discrete modes of the mesh are not physical and alias at the
//! output rate. The liftings carry the static response exactly; the residual masses R carry the
//! inertia of the dropped modes.
//!
//! **Geometry.** Small deflections, as in the paper: each object acts at the fixed coordinate
//! s_c = 1 − d/L, and lateral positions are measured along U.

pub mod experiments;
pub mod program;
pub mod system;

pub use program::{BaseMotion, Object, Piece, Side};

use crate::error::{Error, Result};
use crate::fem::Modulus;
use crate::fem::assembly::Assembly;
use crate::fem::mesh::Mesh;
use crate::whisker::Whisker;
use num_complex::Complex64;
use std::collections::BTreeMap;
use std::rc::Rc;
use system::{ConstrainedSystem, ModeSelection, ReducedModel, mesh_with_objects};

/// Largest number of objects of one experiment.
pub const MAX_OBJECTS: usize = 16;

/// Largest number of output samples of one run (2·10⁸: 40 min at 50 kHz).
pub const MAX_SAMPLES: usize = 200_000_000;

/// How a run starts.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Start {
    /// In the forced steady state of the base motion at t = 0 (for whisking: the transient from an
    /// infinitely old start has decayed; for a fixed or not-yet-moving base: at rest).
    #[default]
    Steady,
    /// Moving rigidly with the base at t = 0: no deformation relative to the liftings (qᵢ = q̇ᵢ = 0).
    Rest,
}

/// Discretization and modelling options.
#[derive(Debug, Clone)]
pub struct Model {
    /// Quintic Hermite elements on [s_tip, 1] (a node is added at each object); 100 by default.
    pub elements: usize,
    /// Highest modal frequency kept (Hz); `None`: the output Nyquist frequency rate/2.
    pub max_frequency: Option<f64>,
    /// Most modes kept per constraint set.
    pub max_modes: usize,
    /// The longest step between two event checks (s); `None`: a quarter period of the highest mode
    /// of the basis. The check step is the output step divided by the smallest integer that makes it
    /// no longer than this; contacts or bounces shorter than it may be missed.
    pub event_step: Option<f64>,
    /// The initial state.
    pub start: Start,
    /// Young's modulus relative to its base value along the whisker (default uniform).
    pub modulus: Modulus,
    /// An elastic follicle instead of the rigid clamp (default none).
    pub follicle: Option<Follicle>,
}

/// An elastic follicle (§4.2): a rotational spring and dashpot between the whisker's base and the
/// prescribed angle φ(t), instead of the rigid clamp. The base stays fixed in position. The torque is
/// then the one the follicle transmits, k_f(φ − θ_base) (plus the dashpot). The dashpot is applied
/// mode by mode (its diagonal part in each set's modes, ζᵢ = ζ + c_f L V₀ᵢ²/(2EI(1)kμᵢ) with V₀ᵢ the
/// mode's base slope): exact for one mode, an approximation when it couples modes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Follicle {
    /// Rotational stiffness k_f (N·m/rad), > 0.
    pub stiffness: f64,
    /// Rotational damping c_f (N·m·s/rad), ≥ 0.
    pub damping: f64,
}

impl Default for Model {
    fn default() -> Self {
        Model {
            elements: 100,
            max_frequency: None,
            max_modes: 400,
            event_step: None,
            start: Start::Steady,
            modulus: Modulus::Uniform,
            follicle: None,
        }
    }
}

/// One simulated experiment.
#[derive(Debug, Clone)]
pub struct Experiment {
    /// The whisker (its ζ is the modal damping ratio).
    pub whisker: Whisker,
    /// The base motion.
    pub base: BaseMotion,
    /// The point objects.
    pub objects: Vec<Object>,
    /// Duration (s).
    pub duration: f64,
    /// Output sampling rate (Hz).
    pub rate: f64,
    /// Discretization options.
    pub model: Model,
    /// Times (s) of the profile snapshots U(s, t).
    pub snapshots: Vec<f64>,
    /// Points of each profile snapshot (uniform in s on [s_tip, 1]).
    pub profile_points: usize,
    /// Also record the mechanical energy and the power of the base and the objects.
    pub energy: bool,
}

impl Experiment {
    /// An experiment with the default [`Model`], no profile snapshots and no energy record.
    pub fn new(
        whisker: Whisker,
        base: BaseMotion,
        objects: Vec<Object>,
        duration: f64,
        rate: f64,
    ) -> Self {
        Experiment {
            whisker,
            base,
            objects,
            duration,
            rate,
            model: Model::default(),
            snapshots: Vec::new(),
            profile_points: 0,
            energy: false,
        }
    }
}

/// What happened at an event: the kinds of the modal engine ([`crate::dynamics::contact::EventKind`]); a
/// detachment here is decided by the contact force (it would pull).
pub use crate::dynamics::contact::EventKind;

/// A contact onset or detachment.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Event {
    /// What happened.
    pub kind: EventKind,
    /// The object (index in [`Experiment::objects`]).
    pub object: usize,
    /// When (s).
    pub time: f64,
    /// Base angle then (rad).
    pub angle: f64,
    /// Radial distance of the contact from the base (m).
    pub distance: f64,
    /// Contact coordinate s_c = 1 − d/L.
    pub contact: f64,
    /// Lateral position of the contact point then (m).
    pub position: f64,
    /// Change of mechanical energy at the event (J). At an onset: the plastic impact, a loss when the
    /// whisker runs into a resting object, a gain when a moving object hits a resting whisker (the
    /// object's impulse does work); at both kinds, the energy of the motion the new set's kept modes
    /// cannot carry (the truncation of the projection).
    pub energy_change: f64,
}

/// Profiles U(s, t) at the snapshot times.
#[derive(Debug, Clone, Default)]
pub struct Profiles {
    /// s of the points.
    pub s: Vec<f64>,
    /// Snapshot times (s).
    pub time: Vec<f64>,
    /// U (m), one row per snapshot.
    pub displacement: Vec<Vec<f64>>,
}

/// A constraint set met during the run and its discretization.
#[derive(Debug, Clone, PartialEq)]
pub struct SetInfo {
    /// Objects in contact.
    pub objects: Vec<usize>,
    /// Modes kept.
    pub modes: usize,
    /// Frequency of the highest kept mode (Hz).
    pub highest_frequency: f64,
}

/// The sampled output of a run.
#[derive(Debug, Clone, Default)]
pub struct Simulation {
    /// Sample times (s).
    pub time: Vec<f64>,
    /// Base angle φ (rad).
    pub angle: Vec<f64>,
    /// Base torque M (N·m), Eq. 2, positive in retraction.
    pub torque: Vec<f64>,
    /// Base curvature C = M/EI(1) (1/m).
    pub curvature: Vec<f64>,
    /// Contact force of each object (N), positive while it pushes, 0 when not in contact.
    pub force: Vec<Vec<f64>>,
    /// Mechanical energy (J) (when [`Experiment::energy`]).
    pub energy: Vec<f64>,
    /// Power delivered by the base and the objects (W) (when [`Experiment::energy`]).
    pub power: Vec<f64>,
    /// Contact onsets and detachments in time order.
    pub events: Vec<Event>,
    /// Profile snapshots.
    pub profiles: Profiles,
    /// Elements of the mesh.
    pub elements: usize,
    /// The constraint sets met.
    pub sets: Vec<SetInfo>,
}

/// A constraint set with its time constants.
#[derive(Debug, Clone)]
struct SetData {
    sys: ConstrainedSystem,
    mask: u64,
    /// ωᵢ (rad/s).
    omega: Vec<f64>,
    /// ζᵢ (the whisker's, plus the follicle dashpot's share).
    zeta: Vec<f64>,
    /// Poles λᵢ = −ζωᵢ + iωᵢ√(1 − ζ²).
    lambda: Vec<Complex64>,
    /// e^{λᵢΔt} for one output step.
    step: Vec<Complex64>,
    /// Vᵢ at each object's node [object][mode].
    node_mode: Vec<Vec<f64>>,
    /// Φ_c at each object's node [object][c].
    node_lift: Vec<Vec<f64>>,
    /// Weights of qᵢ in Q_c: −μᵢ² cᵢ_c, [c][mode].
    force_weight: Vec<Vec<f64>>,
    /// Position of each object among the prescribed coordinates (c), if active.
    slot: Vec<Option<usize>>,
}

/// Particular solution of one mode on the current base piece: c0 + c1 (t − t0) + Im[S e^{iΩt}].
#[derive(Debug, Clone, Copy, Default)]
struct Particular {
    c0: f64,
    c1: f64,
    s: Complex64,
}

/// The values that decide events and the outputs, at one instant.
#[derive(Debug, Clone)]
struct Observation {
    /// Generalized forces Q_c of the prescribed coordinates.
    q_force: Vec<f64>,
    /// side·(U(s_c) − y) for each object not in contact (NaN when in contact).
    gap: Vec<f64>,
}

/// The part of a run that depends only on the whisker, the model, the output rate and the objects'
/// distances: the mesh, the reduced basis (the costly dense eigen solve) and the free set. Build it
/// once with [`prepare`] and run many experiments that differ in their motions with
/// [`simulate_prepared`] (the detection maps' `--engine fem` does, one per contact ε).
#[derive(Debug, Clone)]
pub struct Prepared {
    key: PreparedKey,
    mesh: Mesh,
    reduced: ReducedModel,
    nodes: Vec<usize>,
    contact: Vec<f64>,
    /// The event-check step: the output step divided by `substeps`.
    dt: f64,
    substeps: usize,
    free_set: SetData,
}

/// What a [`Prepared`] model was built for.
#[derive(Debug, Clone, PartialEq)]
struct PreparedKey {
    whisker: Whisker,
    elements: usize,
    max_frequency: Option<f64>,
    max_modes: usize,
    event_step: Option<f64>,
    follicle: Option<Follicle>,
    modulus: Modulus,
    rate: f64,
    distances: Vec<f64>,
}

impl PreparedKey {
    fn of(exp: &Experiment) -> Self {
        PreparedKey {
            whisker: exp.whisker,
            elements: exp.model.elements,
            max_frequency: exp.model.max_frequency,
            max_modes: exp.model.max_modes,
            event_step: exp.model.event_step,
            follicle: exp.model.follicle,
            modulus: exp.model.modulus.clone(),
            rate: exp.rate,
            distances: exp.objects.iter().map(|o| o.distance).collect(),
        }
    }
}

struct Runner<'a> {
    exp: &'a Experiment,
    whisker: &'a Whisker,
    k2: f64,
    zeta: f64,
    dt: f64,
    substeps: usize,
    mesh: &'a Mesh,
    reduced: &'a ReducedModel,
    nodes: &'a [usize],
    contact: &'a [f64],
    base_pieces: Vec<program::Piece>,
    object_pieces: Vec<Vec<program::Piece>>,
    cache: BTreeMap<u64, Rc<SetData>>,
    // State.
    set: Rc<SetData>,
    t: f64,
    z: Vec<Complex64>,
    part: Vec<Particular>,
    base_piece: usize,
    object_piece: Vec<usize>,
}

/// Runs an experiment.
pub fn simulate(exp: &Experiment) -> Result<Simulation> {
    simulate_prepared(&prepare(exp)?, exp)
}

/// Runs an experiment on a model prepared by [`prepare`] for the same whisker, model options
/// (a modulus profile must be the same function object, see [`Modulus`]'s `PartialEq`), output rate
/// and object distances; an error otherwise.
pub fn simulate_prepared(prepared: &Prepared, exp: &Experiment) -> Result<Simulation> {
    if prepared.key != PreparedKey::of(exp) {
        return Err(Error::invalid(
            "experiment",
            "another whisker, model, rate or object distances",
            "those the model was prepared for",
        ));
    }
    let mut runner = Runner::new(prepared, exp)?;
    runner.run()
}

/// Builds the model of an experiment (see [`Prepared`]): validates the whisker, model, rate and
/// objects, meshes, assembles, solves the clamped–free eigenproblem and builds the reduced basis.
pub fn prepare(exp: &Experiment) -> Result<Prepared> {
    let w = &exp.whisker;
    check_positive("rate", exp.rate, "Hz")?;
    if exp.objects.len() > MAX_OBJECTS {
        return Err(Error::invalid(
            "objects",
            exp.objects.len(),
            format!("at most {MAX_OBJECTS}"),
        ));
    }
    let max_frequency = exp.model.max_frequency.unwrap_or(0.5 * exp.rate);
    check_positive("max_frequency", max_frequency, "Hz")?;
    if exp.model.max_modes == 0 {
        return Err(Error::invalid("max_modes", 0, "at least 1"));
    }
    // Objects anywhere on the real whisker, the tip included (an object at the tip of a whisker
    // truncated at ε is the paper's contact model of Eq. 5–6, which drops the part beyond ε).
    let real = w.real_length();
    let contact = exp
        .objects
        .iter()
        .enumerate()
        .map(|(i, o)| {
            if o.distance.is_finite() && o.distance > 0.0 && o.distance <= real {
                Ok((1.0 - o.distance / w.length()).max(w.s_tip()))
            } else {
                Err(Error::invalid(
                    format!("object {} distance", i + 1),
                    o.distance,
                    format!("in (0, {real}] m (the whisker's real length)"),
                ))
            }
        })
        .collect::<Result<Vec<f64>>>()?;
    let (mesh, nodes) = mesh_with_objects(w.s_tip(), exp.model.elements, &contact)?;
    let asm = Assembly::new(&mesh, &exp.model.modulus)?;
    let k = w.k();
    let select = ModeSelection {
        max_mu: 2.0 * std::f64::consts::PI * max_frequency * k,
        max_modes: exp.model.max_modes,
    };
    let follicle = match exp.model.follicle {
        None => None,
        Some(f) => {
            check_positive("follicle stiffness", f.stiffness, "N·m/rad")?;
            if !(f.damping.is_finite() && f.damping >= 0.0) {
                return Err(Error::invalid(
                    "follicle damping",
                    f.damping,
                    "finite and ≥ 0 N·m·s/rad",
                ));
            }
            let scale = w.length() / w.bending_stiffness_base();
            Some(system::FollicleUnits {
                stiffness: f.stiffness * scale,
                damping: f.damping * scale,
            })
        }
    };
    let reduced = ReducedModel::new(&mesh, &asm, &nodes, select, follicle)?;
    // Events are looked for at four checks per period of the highest mode of the basis (at least
    // one per output sample, see `Model::event_step`), so that contacts and bounces shorter than
    // the output step are seen.
    let f_high = reduced.highest_mu / (2.0 * std::f64::consts::PI * k);
    let check = match exp.model.event_step {
        Some(h) => check_positive("event_step", h, "s")?,
        None => 0.25 / f_high,
    };
    let substeps = ((1.0 / (exp.rate * check)).ceil().max(1.0) as usize).min(1024);
    let dt = 1.0 / (exp.rate * substeps as f64);
    let free_set = build_set(&reduced, exp.objects.len(), (k, w.damping_ratio(), dt), 0)?;
    Ok(Prepared {
        key: PreparedKey::of(exp),
        mesh,
        reduced,
        nodes,
        contact,
        dt,
        substeps,
        free_set,
    })
}

fn check_positive(name: &str, v: f64, unit: &str) -> Result<f64> {
    if v.is_finite() && v > 0.0 {
        Ok(v)
    } else {
        Err(Error::invalid(name, v, format!("finite and > 0 {unit}")))
    }
}

impl<'a> Runner<'a> {
    fn new(prep: &'a Prepared, exp: &'a Experiment) -> Result<Self> {
        let w = &exp.whisker;
        check_positive("duration", exp.duration, "s")?;
        let samples = (exp.duration * exp.rate).round();
        if !(samples >= 1.0 && samples < MAX_SAMPLES as f64) {
            return Err(Error::invalid(
                "duration × rate",
                samples,
                format!("in [1, {MAX_SAMPLES}) samples"),
            ));
        }
        if exp.profile_points < 2 && !exp.snapshots.is_empty() {
            return Err(Error::invalid(
                "profile_points",
                exp.profile_points,
                "at least 2",
            ));
        }
        for (i, &t) in exp.snapshots.iter().enumerate() {
            if !(t.is_finite() && (0.0..=exp.duration).contains(&t)) {
                return Err(Error::invalid(
                    format!("snapshot time {}", i + 1),
                    t,
                    format!("in [0, {}] s (the duration)", exp.duration),
                ));
            }
        }
        let l = w.length();
        let base_pieces: Vec<_> = exp.base.pieces()?.iter().map(|p| p.scaled(l)).collect();
        let object_pieces = exp
            .objects
            .iter()
            .enumerate()
            .map(|(i, o)| {
                o.pieces().map_err(|e| match e {
                    Error::InvalidParameter {
                        name,
                        value,
                        expected,
                    } => Error::InvalidParameter {
                        name: format!("{name} (object {})", i + 1),
                        value,
                        expected,
                    },
                    other => other,
                })
            })
            .collect::<Result<Vec<_>>>()?;
        let k = w.k();
        let n_obj = exp.objects.len();
        let free_set = Rc::new(prep.free_set.clone());
        let mut runner = Runner {
            exp,
            whisker: w,
            k2: k * k,
            zeta: w.damping_ratio(),
            dt: prep.dt,
            substeps: prep.substeps,
            mesh: &prep.mesh,
            reduced: &prep.reduced,
            nodes: &prep.nodes,
            contact: &prep.contact,
            base_pieces,
            object_pieces,
            cache: BTreeMap::new(),
            set: free_set.clone(),
            t: 0.0,
            z: Vec::new(),
            part: Vec::new(),
            base_piece: 0,
            object_piece: vec![0; n_obj],
        };
        runner.cache.insert(0, free_set);
        Ok(runner)
    }

    /// The constraint set of the objects in `mask`, built once.
    fn set_for(&mut self, mask: u64) -> Result<Rc<SetData>> {
        if let Some(s) = self.cache.get(&mask) {
            return Ok(s.clone());
        }
        let data = Rc::new(build_set(
            self.reduced,
            self.nodes.len(),
            (self.k2.sqrt(), self.zeta, self.dt),
            mask,
        )?);
        self.cache.insert(mask, data.clone());
        Ok(data)
    }

    /// (g, ġ, g̈) of each prescribed coordinate of the current set at t.
    fn prescribed(&self, t: f64) -> Vec<[f64; 3]> {
        let mut out = Vec::with_capacity(self.set.sys.prescribed.len());
        out.push(self.base_pieces[self.base_piece].eval(t));
        for &o in &self.set.sys.objects {
            out.push(self.object_pieces[o][self.object_piece[o]].eval(t));
        }
        out
    }

    /// The lateral position y(t) of object o.
    fn object_position(&self, o: usize, t: f64) -> f64 {
        self.object_pieces[o][self.object_piece[o]].eval(t)[0]
    }

    /// The particular solutions of the current set on the current base piece. Only the base has
    /// accelerations within a piece (objects move at piecewise-constant velocity).
    fn particulars(&self) -> Vec<Particular> {
        let p = &self.base_pieces[self.base_piece];
        let set = &self.set;
        (0..set.sys.modes())
            .map(|i| {
                let (w, z) = (set.omega[i], set.zeta[i]);
                let c = set.sys.coupling[i][0];
                // Forcing −c g̈ = α + β τ + Im[c Ω² P e^{iΩt}].
                let alpha = -c * 2.0 * p.poly[2];
                let beta = -c * 6.0 * p.poly[3];
                let c1 = beta / (w * w);
                let c0 = (alpha - 2.0 * z * w * c1) / (w * w);
                let s = if p.omega == 0.0 {
                    Complex64::new(0.0, 0.0)
                } else {
                    let h = 1.0 / Complex64::new(w * w - p.omega * p.omega, 2.0 * z * w * p.omega);
                    h * c * p.omega * p.omega * p.sine
                };
                Particular { c0, c1, s }
            })
            .collect()
    }

    /// The modal state (qᵢ, q̇ᵢ) at t for homogeneous amplitudes `z` valid at t.
    fn modal_state(&self, t: f64, z: &[Complex64]) -> (Vec<f64>, Vec<f64>) {
        let p = &self.base_pieces[self.base_piece];
        let e = Complex64::from_polar(1.0, p.omega * t);
        let tau = t - p.t0;
        let mut q = Vec::with_capacity(z.len());
        let mut qd = Vec::with_capacity(z.len());
        for ((zi, pi), li) in z.iter().zip(&self.part).zip(&self.set.lambda) {
            let se = pi.s * e;
            q.push(zi.re + pi.c0 + pi.c1 * tau + se.im);
            qd.push((li * zi).re + pi.c1 + p.omega * se.re);
        }
        (q, qd)
    }

    /// Homogeneous amplitudes advanced from self.t to t exactly.
    fn advanced(&self, t: f64) -> Vec<Complex64> {
        let h = t - self.t;
        self.z
            .iter()
            .zip(&self.set.lambda)
            .map(|(z, l)| z * (l * h).exp())
            .collect()
    }

    fn observe(&self, t: f64, z: &[Complex64]) -> Observation {
        let set = &self.set;
        let p = &self.base_pieces[self.base_piece];
        let e = Complex64::from_polar(1.0, p.omega * t);
        let tau = t - p.t0;
        let g = self.prescribed(t);
        let np = g.len();
        let mut q_force: Vec<f64> = (0..np)
            .map(|c| {
                (0..np)
                    .map(|d| {
                        set.sys.stiff[c][d] * g[d][0]
                            + self.k2 * set.sys.residual_mass[c][d] * g[d][2]
                    })
                    .sum()
            })
            .collect();
        let n_obj = self.nodes.len();
        let inactive: Vec<usize> = (0..n_obj).filter(|&o| set.slot[o].is_none()).collect();
        let mut u_node: Vec<f64> = inactive
            .iter()
            .map(|&o| (0..np).map(|c| set.node_lift[o][c] * g[c][0]).sum())
            .collect();
        for (i, (zi, pi)) in z.iter().zip(&self.part).enumerate() {
            let q = zi.re + pi.c0 + pi.c1 * tau + (pi.s * e).im;
            for (c, f) in q_force.iter_mut().enumerate() {
                *f += set.force_weight[c][i] * q;
            }
            for (u, &o) in u_node.iter_mut().zip(&inactive) {
                *u += set.node_mode[o][i] * q;
            }
        }
        let mut gap = vec![f64::NAN; n_obj];
        for (u, &o) in u_node.iter().zip(&inactive) {
            gap[o] = self.exp.objects[o].side.sign() * (u - self.object_position(o, t));
        }
        Observation { q_force, gap }
    }

    /// Mechanical energy (dimensionless, × EI/L³ for J) and the power Σ Q_c ġ_c.
    fn energy_power(&self, t: f64, z: &[Complex64], obs: &Observation) -> (f64, f64) {
        let set = &self.set;
        let g = self.prescribed(t);
        let (q, qd) = self.modal_state(t, z);
        let np = g.len();
        let mut e = 0.0;
        for c in 0..np {
            for d in 0..np {
                e += 0.5 * set.sys.stiff[c][d] * g[c][0] * g[d][0];
                e += 0.5 * self.k2 * set.sys.lift_mass[c][d] * g[c][1] * g[d][1];
            }
        }
        for i in 0..q.len() {
            let m2 = set.sys.mu[i] * set.sys.mu[i];
            let cross: f64 = (0..np).map(|c| set.sys.coupling[i][c] * g[c][1]).sum();
            e += 0.5 * m2 * q[i] * q[i] + 0.5 * self.k2 * (qd[i] * qd[i] + 2.0 * qd[i] * cross);
        }
        let power = (0..np).map(|c| obs.q_force[c] * g[c][1]).sum();
        (e, power)
    }

    /// The reduced coordinates x and their rates at t (z valid at t).
    fn coordinates(&self, t: f64, z: &[Complex64]) -> (Vec<f64>, Vec<f64>) {
        let n = self.reduced.len();
        let g = self.prescribed(t);
        let (q, qd) = self.modal_state(t, z);
        let mut u = vec![0.0; n];
        let mut v = vec![0.0; n];
        for (c, phi) in self.set.sys.lift.iter().enumerate() {
            for j in 0..n {
                u[j] += g[c][0] * phi[j];
                v[j] += g[c][1] * phi[j];
            }
        }
        for (i, vec) in self.set.sys.vectors.iter().enumerate() {
            for j in 0..n {
                u[j] += q[i] * vec[j];
                v[j] += qd[i] * vec[j];
            }
        }
        (u, v)
    }

    /// Sets the homogeneous amplitudes so that the modal state at self.t is (q, q̇).
    fn set_state(&mut self, q: &[f64], qd: &[f64]) {
        self.part = self.particulars();
        let t = self.t;
        let p = &self.base_pieces[self.base_piece];
        let e = Complex64::from_polar(1.0, p.omega * t);
        let tau = t - p.t0;
        let set = &self.set;
        self.z = (0..set.sys.modes())
            .map(|i| {
                let pi = self.part[i];
                let se = pi.s * e;
                let qh = q[i] - (pi.c0 + pi.c1 * tau + se.im);
                let vh = qd[i] - (pi.c1 + p.omega * se.re);
                let l = set.lambda[i];
                // Re[z] = qh, Re[λz] = λ_r qh − λ_i Im[z] = vh.
                Complex64::new(qh, (l.re * qh - vh) / l.im)
            })
            .collect();
    }

    /// Switches to the constraint set `mask` at self.t, projecting the state (Gauss's principle).
    fn switch(&mut self, mask: u64) -> Result<()> {
        let (u, v) = self.coordinates(self.t, &self.z);
        self.set = self.set_for(mask)?;
        let g = self.prescribed(self.t);
        let n = u.len();
        let mut w = u;
        let mut wd = v;
        for (c, phi) in self.set.sys.lift.iter().enumerate() {
            for j in 0..n {
                w[j] -= g[c][0] * phi[j];
                wd[j] -= g[c][1] * phi[j];
            }
        }
        let dot = |a: &[f64], b: &[f64]| a.iter().zip(b).map(|(x, y)| x * y).sum::<f64>();
        let q: Vec<f64> = self
            .set
            .sys
            .mass_vectors
            .iter()
            .map(|mv| dot(mv, &w))
            .collect();
        let qd: Vec<f64> = self
            .set
            .sys
            .mass_vectors
            .iter()
            .map(|mv| dot(mv, &wd))
            .collect();
        self.set_state(&q, &qd);
        Ok(())
    }

    /// The next time after self.t at which a program changes piece (or a snapshot is due).
    fn next_break(&self, snapshots: &[f64], next_snapshot: usize) -> f64 {
        let mut t = self.base_pieces[self.base_piece].t1;
        for (o, pieces) in self.object_pieces.iter().enumerate() {
            t = t.min(pieces[self.object_piece[o]].t1);
        }
        if let Some(&s) = snapshots.get(next_snapshot) {
            t = t.min(s);
        }
        t
    }

    /// Moves every program whose piece ends at or before self.t to its next piece, applying the
    /// velocity jumps of the prescribed coordinates as jumps of the modal velocities.
    fn apply_breaks(&mut self) {
        let t = self.t;
        let before = self.prescribed(t);
        let (q, mut qd) = self.modal_state(t, &self.z);
        let mut changed = false;
        while self.base_pieces[self.base_piece].t1 <= t {
            self.base_piece += 1;
            changed = true;
        }
        for o in 0..self.object_pieces.len() {
            while self.object_pieces[o][self.object_piece[o]].t1 <= t {
                self.object_piece[o] += 1;
                changed = true;
            }
        }
        if !changed {
            return;
        }
        let after = self.prescribed(t);
        for (i, v) in qd.iter_mut().enumerate() {
            for c in 0..after.len() {
                *v -= self.set.sys.coupling[i][c] * (after[c][1] - before[c][1]);
            }
        }
        self.set_state(&q, &qd);
    }

    /// Finds the first root in (self.t, t1] of the event functions that are negative at t1.
    fn locate(&self, t1: f64, candidates: &[(usize, bool)]) -> (f64, usize, bool) {
        let value = |t: f64, o: usize, is_release: bool| -> f64 {
            let obs = self.observe(t, &self.advanced(t));
            if is_release {
                let c = self.set.slot[o].expect("active object");
                self.exp.objects[o].side.sign() * obs.q_force[c]
            } else {
                obs.gap[o]
            }
        };
        // If no candidate is negative at t1 on re-evaluation (the sample-to-sample recurrence and the
        // direct exponential differ by rounding), the first one fires at t1.
        let mut best = (t1, candidates[0].0, candidates[0].1);
        for &(o, rel) in candidates {
            let (a, b) = (self.t, t1.min(best.0));
            let fa = value(a, o, rel);
            let fb = value(b, o, rel);
            if fb >= 0.0 {
                continue;
            }
            if fa < 0.0 {
                // Negative already: the event is now.
                best = (self.t, o, rel);
                break;
            }
            let (_, b) = crate::numeric::roots::illinois(|t| value(t, o, rel), a, b, fa, fb, 1e-13);
            if b <= best.0 {
                best = (b, o, rel);
            }
        }
        best
    }

    fn record_profile(&self, profiles: &mut Profiles) -> Result<()> {
        let (x, _) = self.coordinates(self.t, &self.z);
        let u = self.reduced.expand(&x);
        let row = profiles
            .s
            .iter()
            .map(|&s| self.mesh.evaluate(&u, s, 0))
            .collect::<Result<Vec<f64>>>()?;
        profiles.time.push(self.t);
        profiles.displacement.push(row);
        Ok(())
    }

    fn run(&mut self) -> Result<Simulation> {
        let exp = self.exp;
        let w = self.whisker;
        let n_samples = (exp.duration * exp.rate).round() as usize + 1;
        let n_obj = exp.objects.len();
        let ei_l2 = w.torque_per_d2u();
        let ei_l3 = ei_l2 / w.length();
        let ei = w.bending_stiffness_base();
        let mut snapshots = exp.snapshots.clone();
        snapshots.sort_by(f64::total_cmp);
        let mut profiles = Profiles::default();
        let a = w.s_tip();
        profiles.s = crate::numeric::grid::linspace(a, 1.0, exp.profile_points.max(2));
        if snapshots.is_empty() {
            profiles.s.clear();
        }
        let mut next_snapshot = 0;

        let mut out = Simulation {
            force: vec![Vec::with_capacity(n_samples); n_obj],
            elements: self.mesh.n_elements(),
            ..Simulation::default()
        };
        // Initial state in the free set.
        self.t = 0.0;
        self.set_state(
            &vec![0.0; self.set.sys.modes()],
            &vec![0.0; self.set.sys.modes()],
        );
        if exp.model.start == Start::Steady {
            self.z = vec![Complex64::new(0.0, 0.0); self.set.sys.modes()];
        }
        self.apply_breaks();
        // Objects touching (or inside) the whisker at t = 0.
        let obs = self.observe(0.0, &self.z);
        // Touching within 1e-12 L counts as in contact; deeper is an error.
        let tol = 1e-12 * w.length();
        let mut mask = 0u64;
        for (o, g) in obs.gap.iter().enumerate() {
            if *g < -tol {
                return Err(Error::invalid(
                    format!("object {} position", o + 1),
                    exp.objects[o].position,
                    format!(
                        "outside the whisker at t = 0 (it starts {:.3e} m inside it)",
                        -g
                    ),
                ));
            }
            if *g <= tol {
                mask |= 1 << o;
            }
        }
        let mut events = Vec::new();
        if mask != 0 {
            self.event_switch(mask, &mut events, ei_l3)?;
        }
        let mut same_instant = 0usize;
        let mut last_event_time = f64::NEG_INFINITY;
        // Grazes: an object that touches and lets go at the same instant (zero relative velocity and
        // zero force, where the signs are rounding) is left free for one event-check step.
        let mut graze_until = vec![f64::NEG_INFINITY; n_obj];
        for n in 0..n_samples {
            let tn = n as f64 / exp.rate;
            // Advance from self.t to tn by event-check steps, handling breaks and events on the way.
            let t_prev = if n == 0 {
                0.0
            } else {
                (n - 1) as f64 / exp.rate
            };
            let mut sub = 1;
            loop {
                if self.t >= tn {
                    break;
                }
                let ts = if sub >= self.substeps {
                    tn
                } else {
                    t_prev + (tn - t_prev) * sub as f64 / self.substeps as f64
                };
                if self.t >= ts {
                    sub += 1;
                    continue;
                }
                while next_snapshot < snapshots.len() && snapshots[next_snapshot] <= self.t {
                    self.record_profile(&mut profiles)?;
                    next_snapshot += 1;
                }
                let tb = self.next_break(&snapshots, next_snapshot);
                let t_end = tb.min(ts);
                let full_step = t_end == ts && (ts - self.t - self.dt).abs() < 1e-9 * self.dt;
                let z_end: Vec<Complex64> = if full_step {
                    self.z
                        .iter()
                        .zip(&self.set.step)
                        .map(|(z, r)| z * r)
                        .collect()
                } else {
                    self.advanced(t_end)
                };
                let obs = self.observe(t_end, &z_end);
                let mut candidates = Vec::new();
                for (o, &grazing_until) in graze_until.iter().enumerate() {
                    match self.set.slot[o] {
                        Some(c) => {
                            if exp.objects[o].release
                                && exp.objects[o].side.sign() * obs.q_force[c] < 0.0
                            {
                                candidates.push((o, true));
                            }
                        }
                        None => {
                            if obs.gap[o] < 0.0 && t_end > grazing_until {
                                candidates.push((o, false));
                            }
                        }
                    }
                }
                if candidates.is_empty() {
                    self.t = t_end;
                    self.z = z_end;
                    if t_end == tb {
                        self.apply_breaks();
                    }
                    continue;
                }
                let (te, o, release) = self.locate(t_end, &candidates);
                self.z = self.advanced(te);
                self.t = te;
                if te - last_event_time <= 1e-12 * (1.0 + te) {
                    same_instant += 1;
                    if same_instant > 64 {
                        return Err(Error::Numerical {
                            context: "simulate (contact events)",
                            detail: format!(
                                "object {} chatters at t = {te} s: contact and release at the same instant",
                                o + 1
                            ),
                        });
                    }
                } else {
                    same_instant = 0;
                }
                last_event_time = te;
                if same_instant >= 2 && !release {
                    // A graze: stay free for one check step; a real penetration is caught after it.
                    graze_until[o] = te + self.dt;
                    continue;
                }
                let new_mask = if release {
                    self.set.mask & !(1u64 << o)
                } else {
                    self.set.mask | 1u64 << o
                };
                self.event_switch(new_mask, &mut events, ei_l3)?;
                if self.t >= tb {
                    self.apply_breaks();
                }
            }
            while next_snapshot < snapshots.len() && snapshots[next_snapshot] <= self.t + 1e-12 {
                self.record_profile(&mut profiles)?;
                next_snapshot += 1;
            }
            // Record sample n at self.t = tn.
            let obs = self.observe(tn, &self.z);
            let q0 = obs.q_force[0];
            out.time.push(tn);
            out.angle
                .push(self.base_pieces[self.base_piece].eval(tn)[0] / w.length());
            out.torque.push(ei_l2 * q0);
            out.curvature.push(ei_l2 * q0 / ei);
            for o in 0..n_obj {
                let f = match self.set.slot[o] {
                    Some(c) => exp.objects[o].side.sign() * ei_l3 * obs.q_force[c],
                    None => 0.0,
                };
                out.force[o].push(f);
            }
            if exp.energy {
                let (e, p) = self.energy_power(tn, &self.z, &obs);
                out.energy.push(ei_l3 * e);
                out.power.push(ei_l3 * p);
            }
        }
        out.events = events;
        out.profiles = profiles;
        out.sets = self
            .cache
            .values()
            .map(|s| SetInfo {
                objects: s.sys.objects.clone(),
                modes: s.sys.modes(),
                highest_frequency: s.omega.last().copied().unwrap_or(0.0)
                    / (2.0 * std::f64::consts::PI),
            })
            .collect();
        Ok(out)
    }

    /// Switches to `mask` at self.t and records the events (one per object whose state changed).
    fn event_switch(&mut self, mask: u64, events: &mut Vec<Event>, ei_l3: f64) -> Result<()> {
        let old = self.set.mask;
        let t = self.t;
        let obs = self.observe(t, &self.z);
        let (e0, _) = self.energy_power(t, &self.z, &obs);
        self.switch(mask)?;
        let obs = self.observe(t, &self.z);
        let (e1, _) = self.energy_power(t, &self.z, &obs);
        let angle = self.base_pieces[self.base_piece].eval(t)[0] / self.whisker.length();
        for o in 0..self.nodes.len() {
            let (was, is) = (old >> o & 1 == 1, mask >> o & 1 == 1);
            if was == is {
                continue;
            }
            events.push(Event {
                kind: if is {
                    EventKind::Contact
                } else {
                    EventKind::Detach
                },
                object: o,
                time: t,
                angle,
                distance: self.exp.objects[o].distance,
                contact: self.contact[o],
                position: self.object_position(o, t),
                energy_change: ei_l3 * (e1 - e0),
            });
        }
        Ok(())
    }
}

/// Builds the constraint set of the objects in `mask` (bit o for object o) in the reduced model, with
/// its time constants for the timescale k, damping ratio ζ and output step Δt (`time` = (k, ζ, Δt)).
fn build_set(
    reduced: &ReducedModel,
    n_objects: usize,
    time: (f64, f64, f64),
    mask: u64,
) -> Result<SetData> {
    let (k, zeta, dt) = time;
    let active: Vec<usize> = (0..n_objects).filter(|i| mask >> i & 1 == 1).collect();
    let sys = ConstrainedSystem::new(reduced, &active)?;
    let omega: Vec<f64> = sys.mu.iter().map(|m| m / k).collect();
    // The follicle dashpot's diagonal share: V₀ᵢ c̃ V₀ᵢ q̇ᵢ / k² = 2Δζᵢωᵢ q̇ᵢ.
    let zetas: Vec<f64> = sys
        .mu
        .iter()
        .zip(&sys.vectors)
        .map(|(mu, v)| zeta + reduced.follicle_damping * v[0] * v[0] / (2.0 * k * mu))
        .collect();
    if let Some(z) = zetas.iter().find(|z| z.is_nan() || **z >= 1.0) {
        return Err(Error::invalid(
            "follicle damping",
            format!("a modal damping ratio of {z}"),
            "small enough that every mode stays underdamped (ζ < 1)",
        ));
    }
    let lambda: Vec<Complex64> = omega
        .iter()
        .zip(&zetas)
        .map(|(&w, &z)| Complex64::new(-z * w, w * (1.0 - z * z).sqrt()))
        .collect();
    let step = lambda.iter().map(|l| (l * dt).exp()).collect();
    // U at object o's node is the coordinate x_{1+o}.
    let node_mode = (0..n_objects)
        .map(|o| sys.vectors.iter().map(|v| v[1 + o]).collect())
        .collect();
    let node_lift = (0..n_objects)
        .map(|o| sys.lift.iter().map(|p| p[1 + o]).collect())
        .collect();
    let force_weight = (0..sys.prescribed.len())
        .map(|c| {
            sys.mu
                .iter()
                .zip(&sys.coupling)
                .map(|(m, ci)| -m * m * ci[c])
                .collect()
        })
        .collect();
    let mut slot = vec![None; n_objects];
    for (c, &o) in sys.objects.iter().enumerate() {
        slot[o] = Some(c + 1);
    }
    Ok(SetData {
        sys,
        mask,
        omega,
        zeta: zetas,
        lambda,
        step,
        node_mode,
        node_lift,
        force_weight,
        slot,
    })
}

#[cfg(test)]
mod tests;
