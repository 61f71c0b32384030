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

mod events;
pub mod exact;
pub mod experiments;
mod prepare;
pub mod program;
mod runner;
pub mod system;

pub use exact::{ExactOptions, Geometry, PointLoad, Pole};
use prepare::PreparedKey;
pub use prepare::{Prepared, prepare};
pub use program::{BaseMotion, Object, Piece, Side};
use runner::Runner;

use crate::error::{Error, Result};
use crate::fem::Modulus;
use crate::whisker::Whisker;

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
    /// The paper's linear geometry (default) or large deflections ([`exact`]).
    pub geometry: Geometry,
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
            geometry: Geometry::Linear,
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

/// How many contacts in `events` last less than `min_duration` (s) — touched and let go again at
/// once, as a contact that chatters does (docs/simulator.md, "1° whisking": the exact engine at 260
/// segments or more with the default ρ∞, in that case) — and how many contacts there are: (brief,
/// all). A contact lasts from its onset to the next detachment of the same object; one never let go
/// is not brief.
pub fn brief_contacts(events: &[Event], min_duration: f64) -> (usize, usize) {
    let mut all = 0;
    let mut brief = 0;
    for (i, e) in events.iter().enumerate() {
        if e.kind != EventKind::Contact {
            continue;
        }
        all += 1;
        let end = events[i + 1..]
            .iter()
            .find(|d| d.object == e.object && d.kind == EventKind::Detach);
        if end.is_some_and(|d| d.time - e.time < min_duration) {
            brief += 1;
        }
    }
    (brief, all)
}

/// The warning a front end prints when most of many contacts chatter: 20 contacts or more, over half
/// of them lasting less than two output samples at `rate` (Hz) ([`brief_contacts`]), or None. Then
/// the event list and the sampled contact force are not the physics: docs/simulator.md, "1°
/// whisking" (the exact engine with the default ρ∞ chattered from 260 segments on in that case).
pub fn chatter_warning(events: &[Event], rate: f64) -> Option<String> {
    let (brief, all) = brief_contacts(events, 2.0 / rate);
    (all >= 20 && 2 * brief > all).then(|| {
        format!(
            "{brief} of the {all} contacts last less than two output samples (touched and let go \
             again at once): the event list and the contact force are not meaningful here \
             (docs/simulator.md, \"1° whisking\"; with geometry = \"exact\" and more than about \
             250 segments, set model.spectral_radius = 0.5)"
        )
    })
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

/// Runs an experiment.
pub fn simulate(exp: &Experiment) -> Result<Simulation> {
    match &exp.model.geometry {
        Geometry::Linear => simulate_prepared(&prepare(exp)?, exp),
        Geometry::Exact(options) => exact::run(exp, options),
    }
}

/// Runs an experiment on a model prepared by [`prepare`] for the same whisker, model options
/// (a modulus profile must be the same function object, see [`Modulus`]'s `PartialEq`), output rate
/// and object distances; an error otherwise.
pub fn simulate_prepared(prepared: &Prepared, exp: &Experiment) -> Result<Simulation> {
    if let Geometry::Exact(options) = &exp.model.geometry {
        return exact::run(exp, options);
    }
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

#[cfg(test)]
mod tests;
