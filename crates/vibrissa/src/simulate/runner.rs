//! The runner of one experiment: the modal state between events advanced exactly sample to sample,
//! the outputs (torque, forces, energy, profiles) and the main loop; the events are in
//! [`super::events`].

use super::prepare::{Observation, Particular, Prepared, SetData, build_set, output_intervals};
use super::{Experiment, Profiles, SetInfo, Simulation, Start, program};
use crate::error::{Error, Result};
use crate::fem::mesh::Mesh;
use crate::simulate::system::ReducedModel;
use crate::whisker::Whisker;
use num_complex::Complex64;
use std::collections::BTreeMap;
use std::rc::Rc;

pub(super) struct Runner<'a> {
    pub(super) exp: &'a Experiment,
    pub(super) whisker: &'a Whisker,
    pub(super) k2: f64,
    pub(super) zeta: f64,
    pub(super) dt: f64,
    pub(super) substeps: usize,
    pub(super) mesh: &'a Mesh,
    pub(super) reduced: &'a ReducedModel,
    pub(super) nodes: &'a [usize],
    pub(super) contact: &'a [f64],
    pub(super) base_pieces: Vec<program::Piece>,
    pub(super) object_pieces: Vec<Vec<program::Piece>>,
    pub(super) cache: BTreeMap<u64, Rc<SetData>>,
    // State.
    pub(super) set: Rc<SetData>,
    pub(super) t: f64,
    pub(super) z: Vec<Complex64>,
    pub(super) part: Vec<Particular>,
    pub(super) base_piece: usize,
    pub(super) object_piece: Vec<usize>,
}

impl<'a> Runner<'a> {
    pub(super) fn new(prep: &'a Prepared, exp: &'a Experiment) -> Result<Self> {
        let w = &exp.whisker;
        output_intervals(exp)?;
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
    pub(super) fn set_for(&mut self, mask: u64) -> Result<Rc<SetData>> {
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
    pub(super) fn prescribed(&self, t: f64) -> Vec<[f64; 3]> {
        let mut out = Vec::with_capacity(self.set.sys.prescribed.len());
        out.push(self.base_pieces[self.base_piece].eval(t));
        for &o in &self.set.sys.objects {
            out.push(self.object_pieces[o][self.object_piece[o]].eval(t));
        }
        out
    }

    /// The lateral position y(t) of object o.
    pub(super) fn object_position(&self, o: usize, t: f64) -> f64 {
        self.object_pieces[o][self.object_piece[o]].eval(t)[0]
    }

    /// The particular solutions of the current set on the current base piece. Only the base has
    /// accelerations within a piece (objects move at piecewise-constant velocity).
    pub(super) fn particulars(&self) -> Vec<Particular> {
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
    pub(super) fn modal_state(&self, t: f64, z: &[Complex64]) -> (Vec<f64>, Vec<f64>) {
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
    pub(super) fn advanced(&self, t: f64) -> Vec<Complex64> {
        let h = t - self.t;
        self.z
            .iter()
            .zip(&self.set.lambda)
            .map(|(z, l)| z * (l * h).exp())
            .collect()
    }

    pub(super) fn observe(&self, t: f64, z: &[Complex64]) -> Observation {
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
    pub(super) fn energy_power(&self, t: f64, z: &[Complex64], obs: &Observation) -> (f64, f64) {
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
    pub(super) fn coordinates(&self, t: f64, z: &[Complex64]) -> (Vec<f64>, Vec<f64>) {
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
    pub(super) fn set_state(&mut self, q: &[f64], qd: &[f64]) {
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

    pub(super) fn record_profile(&self, profiles: &mut Profiles) -> Result<()> {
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

    pub(super) fn run(&mut self) -> Result<Simulation> {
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
}
