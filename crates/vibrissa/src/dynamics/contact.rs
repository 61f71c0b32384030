//! Whisking against a fixed point object (§3.4, Fig. 9–10): the whisker whisks in air (clamped–free
//! modes on [s_tip, 1]), meets the object at s = ε when its point there reaches the object, stays pinned
//! (clamped–pinned modes on [ε, 1]) while the contact pushes, and is released when it would pull; it may
//! touch again on the next cycle.
//!
//! At each change of boundary condition the displacement and velocity fields are projected onto the new
//! modes exactly: every projection integral is a boundary term, because both the modes and the
//! quasi-static shapes solve Eq. 5 or Eq. 4 on each piece. In particular, for a pinned mode V and a free
//! mode W, (μ² − ν²)∫ₑ¹ s²VW ds = −B(V, W)(ε) with B the bilinear concomitant (the clamped base adds
//! nothing). Between events the base acceleration keeps forcing the modes, integrated exactly
//! ([`Oscillator::advance`]).
//!
//! Model choices (docs/model.md): as in the paper's contact modes, the part of the whisker beyond the
//! contact, [s_tip, ε], carries no load while pinned; at release it is given the straight continuation
//! of the displacement and velocity at ε (what a massless outer part would do). The object sits at
//! U = −L(1 − ε)φ_c (where the rigid whisker meets it at φ = φ_c); contact begins when the whisker's
//! point at ε reaches it (vibration included), and ends when the quasi-static contact force, which is
//! proportional to φ − φ_c, changes sign (the modal series of the contact force does not converge
//! pointwise, so it cannot decide a release).

use crate::dynamics::oscillator::{Oscillator, Sine, modal_oscillators, whisking_forcing};
use crate::dynamics::whisking::Whisking;
use crate::error::{Error, Result};
use crate::modes::{Boundary, Mode, ModeSet};
use crate::statics::QuasiStaticShape;
use crate::whisker::Whisker;
use num_complex::Complex64;

/// Kind of a contact event.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum EventKind {
    /// The whisker meets the object.
    Contact,
    /// The whisker leaves the object.
    Detach,
}

/// A change of boundary condition.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ContactEvent {
    /// What happened.
    pub kind: EventKind,
    /// When (s).
    pub time: f64,
    /// Base angle φ then (rad).
    pub angle: f64,
}

/// How the run starts.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum InitialState {
    /// At rest relative to the base (u = u̇ = 0) at the start time.
    Rest,
    /// In steady-state free whisking (the transient from an infinitely old start has decayed).
    Steady,
}

/// Where the object is put, from the contact angle φ_c.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum ObjectPlacement {
    /// Where the whisker in steady free whisking is when the base angle passes φ_c in protraction: the
    /// first contact of a steady run happens exactly at φ = φ_c (the paper's "angle at contact").
    #[default]
    SteadyContact,
    /// Where the rigid (undeformed) whisker meets it at φ = φ_c: U = −L(1 − ε)φ_c; inertia makes the
    /// real contact a little later in the protraction.
    Rigid,
}

/// A sampled run.
#[derive(Debug, Clone, Default)]
pub struct WhiskingRun {
    /// Sample times (s).
    pub time: Vec<f64>,
    /// Base angle φ (rad).
    pub angle: Vec<f64>,
    /// Base torque M (N·m).
    pub torque: Vec<f64>,
    /// 1 while in contact, 0 in air.
    pub in_contact: Vec<f64>,
    /// Contact onsets and releases, in time order.
    pub events: Vec<ContactEvent>,
}

#[derive(Debug, Clone, Copy, PartialEq)]
enum Phase {
    Free,
    Pinned,
}

/// The whisking-against-an-object engine for one whisker, whisking program and object.
#[derive(Debug, Clone)]
pub struct WhiskingContact {
    whisker: Whisker,
    whisking: Whisking,
    eps: f64,
    phi_c: f64,
    u_obj: f64,
    free: ModeSet,
    pinned: ModeSet,
    free_osc: Vec<Oscillator>,
    pin_osc: Vec<Oscillator>,
    free_force: Vec<Sine>,
    pin_force: Vec<Sine>,
    /// O[i·n_f + j] = ∫ₑ¹ s² Vᵢ Wⱼ ds (pinned i, free j).
    overlap: Vec<f64>,
    /// ∫ₑ¹ s²(1 − s)Vᵢ, ∫ s²ΦVᵢ, ∫ s²ΨVᵢ for the pinned modes.
    pin_lever: Vec<f64>,
    pin_phi: Vec<f64>,
    pin_psi: Vec<f64>,
    /// V'ᵢ(ε) for the release continuation.
    pin_slope: Vec<f64>,
    /// Wⱼ(ε) for the contact test.
    free_at_eps: Vec<f64>,
    /// Boundary values of the free modes at ε and at the tip, for projections over sub-intervals.
    free_end_eps: Vec<Ends>,
    free_end_tip: Vec<Ends>,
    /// Boundary values of the free modes at the clamped base (value and slope exactly 0 there).
    free_end_base: Vec<Ends>,
    phi: QuasiStaticShape,
    psi: QuasiStaticShape,
}

fn check_angle(angle: f64, whisking: Whisking) -> Result<()> {
    if angle.is_finite() && angle.abs() < whisking.amplitude {
        Ok(())
    } else {
        Err(Error::invalid(
            "angle",
            angle,
            format!("in (−φ0, φ0) = (−{0}, {0}) rad", whisking.amplitude),
        ))
    }
}

/// (V, V', s⁴V'', (s⁴V'')') of a mode at a point.
#[derive(Debug, Clone, Copy)]
struct Ends {
    v: f64,
    d1: f64,
    moment: f64,
    shear: f64,
}

fn ends(mode: &Mode, s: f64) -> Result<Ends> {
    let d = mode.derivatives(s)?;
    Ok(Ends {
        v: d[0],
        d1: d[1],
        moment: s.powi(4) * d[2],
        shear: 4.0 * s.powi(3) * d[2] + s.powi(4) * d[3],
    })
}

/// ∫ s² Φ W over [a, b] for a solution Φ of Eq. 4 and a mode W (eigenvalue μ): boundary terms only.
fn project_piece(shape: &QuasiStaticShape, mu: f64, a: f64, ea: &Ends, b: f64, eb: &Ends) -> f64 {
    let term = |s: f64, e: &Ends| {
        if s == 0.0 {
            // Regular tip of the complete cone: only linear shapes are projected there; s⁴ terms vanish.
            return e.d1 * 0.0 - e.v * shape.shear();
        }
        shape.value(s) * e.shear - shape.d1(s) * e.moment + e.d1 * shape.moment(s)
            - e.v * shape.shear()
    };
    (term(b, eb) - term(a, ea)) / (mu * mu)
}

impl WhiskingContact {
    /// The engine for `whisker` whisking as `whisking` against an object at s = `contact` that the rigid
    /// whisker meets at the base angle `angle` = φ_c (rad, in (−φ₀, φ₀)), with `n_free` clamped–free and
    /// `n_pinned` clamped–pinned modes, the object placed as `placement` says.
    pub fn new(
        whisker: &Whisker,
        whisking: Whisking,
        contact: f64,
        angle: f64,
        placement: ObjectPlacement,
        n_free: usize,
        n_pinned: usize,
    ) -> Result<Self> {
        whisking.validate()?;
        let free = ModeSet::new(
            Boundary::ClampedFree {
                tip: whisker.s_tip(),
            },
            n_free,
        )?;
        Self::with_free_modes(
            whisker, whisking, contact, angle, placement, &free, n_pinned,
        )
    }

    /// The trial of §3.4 (`vibrissa whisk --contact --phase`): `whisker` whisking as `whisking`
    /// (its own phase 0) against an object at s = `contact` placed at the phase `phase` =
    /// φ_c/φ₀ in (−1, 1) of the protraction, where the whisker in steady free whisking meets it
    /// ([`ObjectPlacement::SteadyContact`]), with `modes` clamped–free and clamped–pinned modes;
    /// run from the start of a protraction in steady free whisking for `duration` s at `rate` Hz.
    pub fn trial(
        whisker: &Whisker,
        whisking: Whisking,
        contact: f64,
        phase: f64,
        modes: usize,
        duration: f64,
        rate: f64,
    ) -> Result<(WhiskingRun, f64)> {
        if !(phase.is_finite() && phase > -1.0 && phase < 1.0) {
            return Err(Error::invalid("phase", phase, "in (-1, 1) (phi_c/phi0)"));
        }
        let whisking = Whisking {
            phase: 0.0,
            ..whisking
        };
        let engine = Self::new(
            whisker,
            whisking,
            contact,
            phase * whisking.amplitude,
            ObjectPlacement::SteadyContact,
            modes,
            modes,
        )?;
        let t0 = whisking.protraction_start();
        Ok((engine.run(t0, InitialState::Steady, duration, rate)?, t0))
    }

    /// As [`WhiskingContact::new`] with the clamped–free modes given (computed once and shared by
    /// several contacts, as the maps of Fig. 10 do): `free` must be the set of
    /// `Boundary::ClampedFree { tip: whisker.s_tip() }`.
    ///
    /// # Errors
    /// As [`WhiskingContact::new`], and [`Error::InvalidParameter`] (`free modes`) for a set of
    /// another boundary.
    pub fn with_free_modes(
        whisker: &Whisker,
        whisking: Whisking,
        contact: f64,
        angle: f64,
        placement: ObjectPlacement,
        free: &ModeSet,
        n_pinned: usize,
    ) -> Result<Self> {
        whisking.validate()?;
        let eps = whisker.check_contact(contact)?;
        check_angle(angle, whisking)?;
        if free.boundary()
            != (Boundary::ClampedFree {
                tip: whisker.s_tip(),
            })
        {
            return Err(Error::invalid(
                "free modes",
                format!("{:?}", free.boundary()),
                format!("the clamped-free modes of tip {}", whisker.s_tip()),
            ));
        }
        let free = free.clone();
        let pinned = ModeSet::new(Boundary::ClampedPinned { contact: eps }, n_pinned)?;
        let l = whisker.length();
        let phi = QuasiStaticShape::fixed(eps);
        let psi = QuasiStaticShape::rotating(eps);
        let free_end_eps = free
            .modes()
            .iter()
            .map(|m| ends(m, eps))
            .collect::<Result<Vec<_>>>()?;
        let free_end_tip = free
            .modes()
            .iter()
            .map(|m| ends(m, whisker.s_tip()))
            .collect::<Result<Vec<_>>>()?;
        let free_end_base = free
            .modes()
            .iter()
            .map(|m| {
                ends(m, 1.0).map(|e| Ends {
                    v: 0.0,
                    d1: 0.0,
                    ..e
                })
            })
            .collect::<Result<Vec<_>>>()?;
        let pin_end = pinned
            .modes()
            .iter()
            .map(|m| ends(m, eps))
            .collect::<Result<Vec<_>>>()?;
        let mut overlap = Vec::with_capacity(n_pinned * free.len());
        for (vi, ve) in pinned.modes().iter().zip(&pin_end) {
            for (wj, we) in free.modes().iter().zip(&free_end_eps) {
                let den = vi.mu().powi(2) - wj.mu().powi(2);
                let b = we.v * ve.shear + ve.d1 * we.moment;
                overlap.push(if den.abs() > 1e-9 * vi.mu().powi(2) {
                    -b / den
                } else {
                    vi.project(|s| wj.value(s).unwrap_or(f64::NAN))?
                });
            }
        }
        let pin_phi = pinned
            .modes()
            .iter()
            .map(|m| m.project_quasi_static(&phi))
            .collect::<Result<Vec<_>>>()?;
        let pin_psi = pinned
            .modes()
            .iter()
            .map(|m| m.project_quasi_static(&psi))
            .collect::<Result<Vec<_>>>()?;
        let mut engine = WhiskingContact {
            whisker: *whisker,
            whisking,
            eps,
            phi_c: angle,
            u_obj: 0.0,
            free_osc: modal_oscillators(whisker, free.modes()),
            pin_osc: modal_oscillators(whisker, pinned.modes()),
            free_force: whisking_forcing(whisker, &whisking, free.modes()),
            pin_force: pin_psi
                .iter()
                .map(|p| whisking.acceleration_sine(-l * p))
                .collect(),
            overlap,
            pin_lever: pinned.modes().iter().map(Mode::integral_s2_lever).collect(),
            pin_slope: pin_end.iter().map(|e| e.d1).collect(),
            free_at_eps: free_end_eps.iter().map(|e| e.v).collect(),
            pin_phi,
            pin_psi,
            free_end_eps,
            free_end_tip,
            free_end_base,
            free,
            pinned,
            phi,
            psi,
        };
        engine.place(angle, placement);
        Ok(engine)
    }

    /// Moves the object so that it is met at the base angle `angle` = φ_c (rad, in (−φ₀, φ₀)), placed
    /// as `placement` says; everything that depends only on the whisker, the whisking and ε (the
    /// modes, their overlaps and projections) is kept, so one engine serves a whole row of φ_c.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] (`angle`) outside (−φ₀, φ₀).
    pub fn set_contact_angle(&mut self, angle: f64, placement: ObjectPlacement) -> Result<()> {
        check_angle(angle, self.whisking)?;
        self.place(angle, placement);
        Ok(())
    }

    fn place(&mut self, angle: f64, placement: ObjectPlacement) {
        self.phi_c = angle;
        self.u_obj = -self.whisker.length() * (1.0 - self.eps) * angle;
        if placement == ObjectPlacement::SteadyContact {
            let t = self.next_rigid_contact_time(0.0);
            let q: Vec<f64> = self
                .free_osc
                .iter()
                .zip(&self.free_force)
                .map(|(o, f)| o.steady(f, t).0)
                .collect();
            self.u_obj += self.gap(t, &q);
        }
    }

    /// The contact coordinate ε.
    pub fn contact(&self) -> f64 {
        self.eps
    }
    /// The contact angle φ_c (rad).
    pub fn contact_angle(&self) -> f64 {
        self.phi_c
    }
    /// The whisking program.
    pub fn whisking(&self) -> Whisking {
        self.whisking
    }
    /// The time of the first protraction through φ_c at or after `t` (rigid whisker).
    pub fn next_rigid_contact_time(&self, t: f64) -> f64 {
        let w = &self.whisking;
        let period = 1.0 / w.frequency;
        // Protraction: φ̇ > 0, so Ωt + ψ = asin(φ_c/φ₀) mod 2π.
        let theta = (self.phi_c / w.amplitude).asin();
        let t0 = (theta - w.phase) / w.omega();
        t0 + ((t - t0) / period).ceil() * period
    }

    /// Advances every mode of one set from (q, v) at t0 to t, into `out`.
    fn advance(
        set: (&[Oscillator], &[Sine]),
        t0: f64,
        (q, v): (&[f64], &[f64]),
        t: f64,
        out: (&mut [f64], &mut [f64]),
    ) {
        let (osc, force) = set;
        for k in 0..osc.len() {
            let (a, b) = osc[k].advance(&force[k], t0, q[k], v[k], t - t0);
            out.0[k] = a;
            out.1[k] = b;
        }
    }

    /// U(ε, t) − U_obj in air (> 0 before the contact).
    fn gap(&self, t: f64, q: &[f64]) -> f64 {
        let rigid = -self.whisker.length() * (1.0 - self.eps) * self.whisking.angle(t);
        rigid
            + q.iter()
                .zip(&self.free_at_eps)
                .map(|(q, w)| q * w)
                .sum::<f64>()
            - self.u_obj
    }

    /// Projects the free state at t onto the pinned modes.
    fn to_pinned(&self, t: f64, qf: &[f64], vf: &[f64], qp: &mut [f64], vp: &mut [f64]) {
        let l = self.whisker.length();
        let (phi, dphi) = (self.whisking.angle(t), self.whisking.angular_velocity(t));
        let nf = qf.len();
        for i in 0..qp.len() {
            let row = &self.overlap[i * nf..(i + 1) * nf];
            let oq: f64 = row.iter().zip(qf).map(|(o, q)| o * q).sum();
            let ov: f64 = row.iter().zip(vf).map(|(o, v)| o * v).sum();
            qp[i] = -l * phi * self.pin_lever[i] + oq
                - self.u_obj * self.pin_phi[i]
                - l * phi * self.pin_psi[i];
            vp[i] = -l * dphi * self.pin_lever[i] + ov - l * dphi * self.pin_psi[i];
        }
    }

    /// Projects the pinned state at t (plus the straight continuation beyond ε) onto the free modes.
    fn to_free(&self, t: f64, qp: &[f64], vp: &[f64], qf: &mut [f64], vf: &mut [f64]) {
        let l = self.whisker.length();
        let (phi, dphi) = (self.whisking.angle(t), self.whisking.angular_velocity(t));
        let eps = self.eps;
        let tip = self.whisker.s_tip();
        let nf = qf.len();
        // Slope at ε of the pinned field and of its velocity.
        let slope = self.u_obj * self.phi.d1(eps)
            + l * phi * self.psi.d1(eps)
            + qp.iter()
                .zip(&self.pin_slope)
                .map(|(q, d)| q * d)
                .sum::<f64>();
        let vslope = l * dphi * self.psi.d1(eps)
            + vp.iter()
                .zip(&self.pin_slope)
                .map(|(v, d)| v * d)
                .sum::<f64>();
        // On [ε, 1]: U − U_qs_free = u_obj Φ + LφΨ + Lφ(1 − s) + Σ qᵢVᵢ. On [tip, ε]: the straight line
        // u_obj + slope (s − ε) + Lφ(1 − s). Velocities alike with u̇_obj = 0.
        let line = |u0: f64, du: f64, rot: f64| QuasiStaticShape {
            c_inv: 0.0,
            c_inv2: 0.0,
            c_lin: du - rot,
            c_const: u0 - du * eps + rot,
        };
        let lever = QuasiStaticShape {
            c_inv: 0.0,
            c_inv2: 0.0,
            c_lin: -1.0,
            c_const: 1.0,
        };
        let outer_q = line(self.u_obj, slope, l * phi);
        let outer_v = line(0.0, vslope, l * dphi);
        for j in 0..nf {
            let w = &self.free.modes()[j];
            let mu = w.mu();
            let (we, wt, wb) = (
                &self.free_end_eps[j],
                &self.free_end_tip[j],
                &self.free_end_base[j],
            );
            let inner = |shape: &QuasiStaticShape| project_piece(shape, mu, eps, we, 1.0, wb);
            let outer = |shape: &QuasiStaticShape| project_piece(shape, mu, tip, wt, eps, we);
            let col_q: f64 = (0..qp.len())
                .map(|i| self.overlap[i * nf + j] * qp[i])
                .sum();
            let col_v: f64 = (0..vp.len())
                .map(|i| self.overlap[i * nf + j] * vp[i])
                .sum();
            qf[j] = self.u_obj * inner(&self.phi)
                + l * phi * (inner(&self.psi) + inner(&lever))
                + col_q
                + outer(&outer_q);
            vf[j] = l * dphi * (inner(&self.psi) + inner(&lever)) + col_v + outer(&outer_v);
        }
    }

    /// Runs from `t0` for `duration` s, sampled at `rate` Hz (the first sample at t0). The run starts
    /// in air and the whisker must not be beyond the object then.
    ///
    /// Between events each mode is q(t) = Im[P·e^{iΩt}] + Re[A·e^{λ(t − t_event)}] (steady phasor plus
    /// free pole, [`Oscillator::free_amplitude`]); on the uniform sample grid both exponentials advance
    /// by one complex multiplication per step. Events are located by Brent's method on the exact state.
    pub fn run(
        &self,
        t0: f64,
        start: InitialState,
        duration: f64,
        rate: f64,
    ) -> Result<WhiskingRun> {
        let n = crate::numeric::sampling::series_length(duration, rate, 0)?;
        let (nf, np) = (self.free.len(), self.pinned.len());
        let mut qf = vec![0.0; nf];
        let mut vf = vec![0.0; nf];
        if start == InitialState::Steady {
            for k in 0..nf {
                let (q, v) = self.free_osc[k].steady(&self.free_force[k], t0);
                qf[k] = q;
                vf[k] = v;
            }
        }
        if self.gap(t0, &qf) <= 0.0 {
            return Err(Error::invalid(
                "start",
                t0,
                "a time when the whisker is in air, before the object",
            ));
        }
        let dt = 1.0 / rate;
        let omega = self.whisking.omega();
        let free = PhaseModes::new(&self.free_osc, &self.free_force, omega, dt);
        let pin = PhaseModes::new(&self.pin_osc, &self.pin_force, omega, dt);
        let free_m: Vec<f64> = self.free.modes().iter().map(Mode::d2_base).collect();
        let pin_m: Vec<f64> = self.pinned.modes().iter().map(Mode::d2_base).collect();
        let k_torque = self.whisker.torque_per_d2u();
        let l = self.whisker.length();
        let qs_obj = self.u_obj * self.phi.d2(1.0);

        let mut phase = Phase::Free;
        let mut t_ev = t0;
        let (mut qp, mut vp) = (vec![0.0; np], vec![0.0; np]);
        let mut prop = free.start(t_ev, &qf, &vf, t0);
        let mut out = WhiskingRun::default();
        out.time.reserve(n);
        out.torque.reserve(n);
        let mut t_prev = t0;
        let mut g_prev = self.gap(t0, &qf);
        let (mut qa, mut va) = (vec![0.0; nf.max(np)], vec![0.0; nf.max(np)]);
        // φ(t) once per sample, reused by the contact and release tests and the output (the same
        // value as evaluating it again, and a third of the sines).
        let mut angle_prev = (f64::NAN, 0.0);
        for k in 0..n {
            let t = t0 + k as f64 * dt;
            let angle_t = self.whisking.angle(t);
            if k > 0 {
                match phase {
                    Phase::Free => free.step(&mut prop),
                    Phase::Pinned => pin.step(&mut prop),
                }
            }
            // Handle every event in (t_prev, t].
            loop {
                let te = match phase {
                    Phase::Free => {
                        let g1 = free.value(&prop, &self.free_at_eps)
                            - l * (1.0 - self.eps) * angle_t
                            - self.u_obj;
                        if k > 0 && g_prev > 0.0 && g1 <= 0.0 {
                            let g = |x: f64| {
                                let (mut q, mut v) = (vec![0.0; nf], vec![0.0; nf]);
                                Self::advance(
                                    (&self.free_osc, &self.free_force),
                                    t_ev,
                                    (&qf, &vf),
                                    x,
                                    (&mut q, &mut v),
                                );
                                Ok(self.gap(x, &q))
                            };
                            let ga = g(t_prev)?;
                            Some(if ga > 0.0 {
                                crate::numeric::roots::brent(g, t_prev, t, ga, g1.min(g(t)?))?
                            } else {
                                t_prev
                            })
                        } else {
                            g_prev = g1;
                            None
                        }
                    }
                    Phase::Pinned => {
                        let h = |x: f64| Ok(self.whisking.angle(x) - self.phi_c);
                        let h0 = if angle_prev.0 == t_prev {
                            angle_prev.1 - self.phi_c
                        } else {
                            h(t_prev)?
                        };
                        let h1 = angle_t - self.phi_c;
                        if h0 > 0.0 && h1 <= 0.0 {
                            Some(crate::numeric::roots::brent(h, t_prev, t, h0, h1)?)
                        } else {
                            None
                        }
                    }
                };
                let Some(te) = te else { break };
                match phase {
                    Phase::Free => {
                        Self::advance(
                            (&self.free_osc, &self.free_force),
                            t_ev,
                            (&qf, &vf),
                            te,
                            (&mut qa[..nf], &mut va[..nf]),
                        );
                        self.to_pinned(te, &qa[..nf], &va[..nf], &mut qp, &mut vp);
                        phase = Phase::Pinned;
                        prop = pin.start(te, &qp, &vp, t);
                        out.events.push(ContactEvent {
                            kind: EventKind::Contact,
                            time: te,
                            angle: self.whisking.angle(te),
                        });
                    }
                    Phase::Pinned => {
                        Self::advance(
                            (&self.pin_osc, &self.pin_force),
                            t_ev,
                            (&qp, &vp),
                            te,
                            (&mut qa[..np], &mut va[..np]),
                        );
                        self.to_free(te, &qa[..np], &va[..np], &mut qf, &mut vf);
                        phase = Phase::Free;
                        prop = free.start(te, &qf, &vf, t);
                        g_prev = self.gap(te, &qf);
                        out.events.push(ContactEvent {
                            kind: EventKind::Detach,
                            time: te,
                            angle: self.whisking.angle(te),
                        });
                    }
                }
                t_ev = te;
                t_prev = te;
            }
            let angle = angle_t;
            angle_prev = (t, angle_t);
            let m = match phase {
                Phase::Free => k_torque * free.value(&prop, &free_m),
                Phase::Pinned => {
                    k_torque * (qs_obj + l * angle * self.psi.d2(1.0) + pin.value(&prop, &pin_m))
                }
            };
            out.time.push(t);
            out.angle.push(angle);
            out.torque.push(m);
            out.in_contact
                .push(if phase == Phase::Pinned { 1.0 } else { 0.0 });
            t_prev = t;
        }
        Ok(out)
    }
}

/// The modes of one phase in complex form, for uniform-step sampling.
struct PhaseModes {
    /// Steady phasors P = F·H·e^{iψ}.
    p: Vec<Complex64>,
    /// Poles λ and their one-step factors e^{λΔt}.
    pole: Vec<Complex64>,
    step: Vec<Complex64>,
    osc: Vec<Oscillator>,
    omega: f64,
    /// e^{iΩΔt}.
    rot: Complex64,
}

/// The propagated state: free parts A·e^{λ(t − t_event)} and the forcing phase e^{iΩt} at the current sample.
struct Propagation {
    free: Vec<Complex64>,
    rot: Complex64,
}

impl PhaseModes {
    fn new(osc: &[Oscillator], force: &[Sine], omega: f64, dt: f64) -> Self {
        let p = osc
            .iter()
            .zip(force)
            .map(|(o, f)| f.amplitude * o.receptance(f.omega) * Complex64::from_polar(1.0, f.phase))
            .collect();
        let pole: Vec<Complex64> = osc.iter().map(Oscillator::pole).collect();
        let step = pole.iter().map(|l| (l * dt).exp()).collect();
        PhaseModes {
            p,
            pole,
            step,
            osc: osc.to_vec(),
            omega,
            rot: Complex64::from_polar(1.0, omega * dt),
        }
    }

    /// The propagation at sample time t of the state (q, v) held at t_ev.
    fn start(&self, t_ev: f64, q: &[f64], v: &[f64], t: f64) -> Propagation {
        let free = (0..self.osc.len())
            .map(|k| {
                self.osc[k].free_amplitude(self.p[k], self.omega, t_ev, q[k], v[k])
                    * (self.pole[k] * (t - t_ev)).exp()
            })
            .collect();
        Propagation {
            free,
            rot: Complex64::from_polar(1.0, self.omega * t),
        }
    }

    fn step(&self, s: &mut Propagation) {
        for (z, f) in s.free.iter_mut().zip(&self.step) {
            *z *= f;
        }
        s.rot *= self.rot;
    }

    /// Σ wₖ qₖ at the current sample.
    fn value(&self, s: &Propagation, w: &[f64]) -> f64 {
        w.iter()
            .zip(&self.p)
            .zip(&s.free)
            .map(|((w, p), z)| w * ((p * s.rot).im + z.re))
            .sum()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dynamics::whisking::FreeWhisking;

    #[test]
    fn overlaps_match_quadrature() {
        let w = Whisker::rat_c1();
        let e = WhiskingContact::new(
            &w,
            Whisking::paper(),
            0.4,
            0.0,
            ObjectPlacement::Rigid,
            8,
            8,
        )
        .unwrap();
        for i in [0, 3, 7] {
            for j in [0, 2, 7] {
                let vi = &e.pinned.modes()[i];
                let wj = &e.free.modes()[j];
                let q = vi.project(|s| wj.value(s).unwrap()).unwrap();
                assert!(
                    (e.overlap[i * 8 + j] - q).abs() < 1e-10,
                    "O[{i}][{j}] = {} vs {q}",
                    e.overlap[i * 8 + j]
                );
            }
        }
    }

    #[test]
    fn before_contact_it_is_free_whisking() {
        let w = Whisker::rat_c1();
        let wk = Whisking::paper();
        let e = WhiskingContact::new(&w, wk, 0.5, 0.15, ObjectPlacement::Rigid, 12, 12).unwrap();
        let fw = FreeWhisking::new(&w, wk, 12).unwrap();
        let run = e.run(0.0, InitialState::Rest, 0.004, 50e3).unwrap();
        assert!(run.events.is_empty());
        for (t, m) in run.time.iter().zip(&run.torque) {
            assert!((m - fw.torque(*t)).abs() < 1e-12 * fw.steady_amplitude().max(1e-30) + 1e-20);
        }
    }

    #[test]
    fn contact_onset_conserves_the_field_and_the_projected_energy_converges() {
        // At the onset the pinned expansion must reproduce the free displacement field on [ε, 1]:
        // its L²(s²) error and the kinetic-energy mismatch of the projected velocity shrink with the
        // number of pinned modes.
        let w = Whisker::rat_c1();
        let wk = Whisking::paper();
        let mut errors = Vec::new();
        for np in [10, 40, 160] {
            let e = WhiskingContact::new(&w, wk, 0.5, 0.0, ObjectPlacement::SteadyContact, 12, np)
                .unwrap();
            // With this placement the steady whisker meets the object exactly at the rigid contact time.
            let t = e.next_rigid_contact_time(0.0);
            let nf = 12;
            let (mut qf, mut vf) = (vec![0.0; nf], vec![0.0; nf]);
            for k in 0..nf {
                let (q, v) = e.free_osc[k].steady(&e.free_force[k], t);
                qf[k] = q;
                vf[k] = v;
            }
            let (mut qp, mut vp) = (vec![0.0; np], vec![0.0; np]);
            e.to_pinned(t, &qf, &vf, &mut qp, &mut vp);
            let l = w.length();
            let (phi, dphi) = (wk.angle(t), wk.angular_velocity(t));
            let (x, wq) = crate::numeric::quadrature::gauss_legendre(300);
            let (mut err_u, mut norm_u, mut e_true, mut e_proj) = (0.0, 0.0, 0.0, 0.0);
            for (xi, wi) in x.iter().zip(&wq) {
                let s = 0.5 + 0.25 * (xi + 1.0);
                let wgt = wi * 0.25 * s * s;
                let free_u = -l * phi * (1.0 - s)
                    + (0..nf)
                        .map(|j| qf[j] * e.free.modes()[j].value(s).unwrap())
                        .sum::<f64>();
                let free_v = -l * dphi * (1.0 - s)
                    + (0..nf)
                        .map(|j| vf[j] * e.free.modes()[j].value(s).unwrap())
                        .sum::<f64>();
                let pin_u = e.u_obj * e.phi.value(s)
                    + l * phi * e.psi.value(s)
                    + (0..np)
                        .map(|i| qp[i] * e.pinned.modes()[i].value(s).unwrap())
                        .sum::<f64>();
                let pin_v = l * dphi * e.psi.value(s)
                    + (0..np)
                        .map(|i| vp[i] * e.pinned.modes()[i].value(s).unwrap())
                        .sum::<f64>();
                err_u += wgt * (free_u - pin_u).powi(2);
                norm_u += wgt * free_u.powi(2);
                e_true += wgt * free_v.powi(2);
                e_proj += wgt * pin_v.powi(2);
            }
            errors.push(((err_u / norm_u).sqrt(), (e_proj / e_true - 1.0).abs()));
        }
        // The difference field vanishes at ε and satisfies the clamp, so only its curvature at ε differs
        // from the pinned modes': fast L² convergence.
        assert!(
            errors[0].0 > 2.0 * errors[1].0
                && errors[1].0 > 2.0 * errors[2].0
                && errors[2].0 < 1e-3,
            "{errors:?}"
        );
        // The velocity at ε is stopped by the object, which no pinned mode can represent pointwise: the
        // kinetic energy of the projection converges in L² like 1/N.
        assert!(
            errors[0].1 > 3.0 * errors[1].1
                && errors[1].1 > 3.0 * errors[2].1
                && errors[2].1 < 5e-3,
            "{errors:?}"
        );
    }

    #[test]
    fn contacts_and_releases_every_cycle() {
        let w = Whisker::rat_c1();
        let wk = Whisking::paper();
        let e = WhiskingContact::new(&w, wk, 0.6, 0.05, ObjectPlacement::SteadyContact, 16, 16)
            .unwrap();
        let run = e
            .run(-0.25 / wk.frequency, InitialState::Steady, 0.2, 20e3)
            .unwrap();
        let contacts: Vec<&ContactEvent> = run
            .events
            .iter()
            .filter(|e| e.kind == EventKind::Contact)
            .collect();
        let detaches: Vec<&ContactEvent> = run
            .events
            .iter()
            .filter(|e| e.kind == EventKind::Detach)
            .collect();
        // 0.2 s at 15 Hz holds three protractions through φ_c.
        assert_eq!(contacts.len(), 3, "{:?}", run.events);
        assert!(detaches.len() >= 2);
        // The first contact of a steady run is at φ_c exactly; later ones meet a whisker still ringing
        // from its release (the free vibration decays in 1/(ζω₁) ≈ 90 ms, more than a whisking cycle).
        assert!(
            (contacts[0].angle - 0.05).abs() < 1e-9,
            "first contact at φ = {}",
            contacts[0].angle
        );
        for c in &contacts {
            assert!(
                (c.angle - 0.05).abs() < 0.05 && c.angle < 0.05 + 0.05,
                "contact at φ = {}",
                c.angle
            );
        }
        // In contact the torque rises far above the free-whisking level (§3.4).
        let fw = FreeWhisking::new(&w, wk, 16).unwrap();
        let peak = run.torque.iter().cloned().fold(0.0, f64::max);
        assert!(
            peak > 5.0 * fw.sigma_w(),
            "{peak} vs σ_w = {}",
            fw.sigma_w()
        );
    }
}
