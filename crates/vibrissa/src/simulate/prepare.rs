//! Building a run's model once (the mesh, the reduced basis, the free constraint set) for many
//! experiments that differ only in their motions ([`Prepared`], [`prepare`]), and the constraint
//! sets with their time constants ([`SetData`]).

use super::system::{self, ConstrainedSystem, ModeSelection, ReducedModel, mesh_with_objects};
use super::{Experiment, Follicle, MAX_OBJECTS, MAX_SAMPLES};
use crate::error::{Error, Result};
use crate::fem::Modulus;
use crate::fem::assembly::Assembly;
use crate::fem::mesh::Mesh;
use crate::whisker::Whisker;
use num_complex::Complex64;

/// A constraint set with its time constants.
#[derive(Debug, Clone)]
pub(super) struct SetData {
    pub(super) sys: ConstrainedSystem,
    pub(super) mask: u64,
    /// ωᵢ (rad/s).
    pub(super) omega: Vec<f64>,
    /// ζᵢ (the whisker's, plus the follicle dashpot's share).
    pub(super) zeta: Vec<f64>,
    /// Poles λᵢ = −ζωᵢ + iωᵢ√(1 − ζ²).
    pub(super) lambda: Vec<Complex64>,
    /// e^{λᵢΔt} for one output step.
    pub(super) step: Vec<Complex64>,
    /// Vᵢ at each object's node [object][mode].
    pub(super) node_mode: Vec<Vec<f64>>,
    /// Φ_c at each object's node [object][c].
    pub(super) node_lift: Vec<Vec<f64>>,
    /// Weights of qᵢ in Q_c: −μᵢ² cᵢ_c, [c][mode].
    pub(super) force_weight: Vec<Vec<f64>>,
    /// Position of each object among the prescribed coordinates (c), if active.
    pub(super) slot: Vec<Option<usize>>,
}

/// Particular solution of one mode on the current base piece: c0 + c1 (t − t0) + Im[S e^{iΩt}].
#[derive(Debug, Clone, Copy, Default)]
pub(super) struct Particular {
    pub(super) c0: f64,
    pub(super) c1: f64,
    pub(super) s: Complex64,
}

/// The values that decide events and the outputs, at one instant.
#[derive(Debug, Clone)]
pub(super) struct Observation {
    /// Generalized forces Q_c of the prescribed coordinates.
    pub(super) q_force: Vec<f64>,
    /// side·(U(s_c) − y) for each object not in contact (NaN when in contact).
    pub(super) gap: Vec<f64>,
}

/// The part of a run that depends only on the whisker, the model, the output rate and the objects'
/// distances: the mesh, the reduced basis (the costly dense eigen solve) and the free set. Build it
/// once with [`prepare`] and run many experiments that differ in their motions with
/// [`simulate_prepared`] (the detection maps' `--engine fem` does, one per contact ε).
#[derive(Debug, Clone)]
pub struct Prepared {
    pub(super) key: PreparedKey,
    pub(super) mesh: Mesh,
    pub(super) reduced: ReducedModel,
    pub(super) nodes: Vec<usize>,
    pub(super) contact: Vec<f64>,
    /// The event-check step: the output step divided by `substeps`.
    pub(super) dt: f64,
    pub(super) substeps: usize,
    pub(super) free_set: SetData,
}

/// What a [`Prepared`] model was built for.
#[derive(Debug, Clone, PartialEq)]
pub(super) struct PreparedKey {
    pub(super) whisker: Whisker,
    pub(super) elements: usize,
    pub(super) max_frequency: Option<f64>,
    pub(super) max_modes: usize,
    pub(super) event_step: Option<f64>,
    pub(super) follicle: Option<Follicle>,
    pub(super) modulus: Modulus,
    pub(super) rate: f64,
    pub(super) distances: Vec<f64>,
}

impl PreparedKey {
    pub(super) fn of(exp: &Experiment) -> Self {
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

/// The number of output intervals, duration × rate, after checking the duration: in
/// [1, `MAX_SAMPLES`) (both simulators).
pub(super) fn output_intervals(exp: &Experiment) -> Result<usize> {
    check_positive("duration", exp.duration, "s")?;
    let samples = (exp.duration * exp.rate).round();
    if !(samples >= 1.0 && samples < MAX_SAMPLES as f64) {
        return Err(Error::invalid(
            "duration × rate",
            samples,
            format!("in [1, {MAX_SAMPLES}) samples"),
        ));
    }
    Ok(samples as usize)
}

pub(super) fn check_positive(name: &str, v: f64, unit: &str) -> Result<f64> {
    if v.is_finite() && v > 0.0 {
        Ok(v)
    } else {
        Err(Error::invalid(name, v, format!("finite and > 0 {unit}")))
    }
}

/// Builds the constraint set of the objects in `mask` (bit o for object o) in the reduced model, with
/// its time constants for the timescale k, damping ratio ζ and output step Δt (`time` = (k, ζ, Δt)).
pub(super) fn build_set(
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
