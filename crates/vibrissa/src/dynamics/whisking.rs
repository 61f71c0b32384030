//! Free whisking in air (§2.3.2, Eq. 8–11): the base angle φ(t) = φ₀ sin(2πf_w t + ψ) drives the
//! clamped–free modes through the inertia of the whisker.
//!
//! With U > 0 against protraction (docs/model.md), the rigid rotation is U_qs = −Lφ(t)(1 − s) (Eq. 8 with
//! the sign of Table 2's base condition ∂U/∂s(1) = Lφ), so Ü_qs = −Lφ̈(1 − s) and each mode obeys
//! q̈ᵢ + 2ζωᵢq̇ᵢ + ωᵢ²qᵢ = −∫ s²Ü_qs Vᵢ ds = L bᵢ φ̈(t), bᵢ = ∫ s²(1 − s)Vᵢ ds — Eq. 11 with its printed
//! sign. Starting from rest relative to the base at t = 0 (u = u̇ = 0), qᵢ is the exact forced response
//! ([`Oscillator::advance`]): transient plus steady state, no quadrature. The base torque is
//! M = EI(1)/L²·Σ qᵢVᵢ''(1); far below the first resonance it tends to +I_base·φ̈.

use crate::dynamics::oscillator::{Oscillator, Sine, modal_oscillators, whisking_forcing};
use crate::error::{Error, Result};
use crate::modes::{Boundary, ModeSet};
use crate::whisker::Whisker;
use std::f64::consts::PI;

/// A sinusoidal whisking program φ(t) = φ₀ sin(2πf_w t + ψ).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Whisking {
    /// Amplitude φ₀ (rad), in (0, π/2).
    pub amplitude: f64,
    /// Whisking frequency f_w (Hz), > 0.
    pub frequency: f64,
    /// Phase ψ (rad).
    pub phase: f64,
}

/// The fastest whisking taken (Hz): 40 times a rat's fastest (about 25 Hz).
pub const MAX_FREQUENCY_HZ: f64 = 1000.0;

impl Whisking {
    /// The paper's whisking: 15 Hz, 10° (§2.1.3), phase 0.
    pub fn paper() -> Self {
        Whisking {
            amplitude: crate::conditions::WHISKING_AMPLITUDE_DEG.to_radians(),
            frequency: crate::conditions::WHISKING_FREQUENCY_HZ,
            phase: 0.0,
        }
    }

    /// Checks the ranges.
    pub fn validate(&self) -> Result<()> {
        if !(self.amplitude.is_finite() && self.amplitude > 0.0 && self.amplitude < PI / 2.0) {
            return Err(Error::invalid(
                "amplitude",
                self.amplitude,
                "in (0, π/2) rad",
            ));
        }
        if !(self.frequency.is_finite()
            && self.frequency > 0.0
            && self.frequency <= MAX_FREQUENCY_HZ)
        {
            return Err(Error::invalid(
                "frequency",
                self.frequency,
                format!("in (0, {MAX_FREQUENCY_HZ}] Hz"),
            ));
        }
        if !self.phase.is_finite() {
            return Err(Error::invalid("phase", self.phase, "finite"));
        }
        Ok(())
    }

    /// Ω = 2πf_w (rad/s).
    pub fn omega(&self) -> f64 {
        2.0 * PI * self.frequency
    }
    /// φ(t).
    pub fn angle(&self, t: f64) -> f64 {
        self.amplitude * (self.omega() * t + self.phase).sin()
    }
    /// φ̇(t).
    pub fn angular_velocity(&self, t: f64) -> f64 {
        self.amplitude * self.omega() * (self.omega() * t + self.phase).cos()
    }
    /// φ̈(t).
    pub fn angular_acceleration(&self, t: f64) -> f64 {
        -self.amplitude * self.omega().powi(2) * (self.omega() * t + self.phase).sin()
    }
    /// The last time t ≤ 0 (s) at which a protraction starts, φ = −φ₀ and φ̇ = 0 (Ωt + ψ ≡ −π/2):
    /// −1/(4f_w) for ψ = 0.
    pub fn protraction_start(&self) -> f64 {
        let turns = 0.25 + self.phase / (2.0 * PI);
        -(turns - turns.floor()) / self.frequency
    }

    /// φ̈(t) as a [`Sine`] scaled by `factor`.
    pub fn acceleration_sine(&self, factor: f64) -> Sine {
        Sine {
            amplitude: -factor * self.amplitude * self.omega().powi(2),
            omega: self.omega(),
            phase: self.phase,
        }
    }
}

/// Free whisking of a whisker in air with its clamped–free modes.
#[derive(Debug, Clone)]
pub struct FreeWhisking {
    whisker: Whisker,
    whisking: Whisking,
    modes: ModeSet,
    osc: Vec<Oscillator>,
    force: Vec<Sine>,
}

impl FreeWhisking {
    /// Free whisking of `whisker` (tip s_tip, damping ζ from it) with `count` modes.
    pub fn new(whisker: &Whisker, whisking: Whisking, count: usize) -> Result<Self> {
        whisking.validate()?;
        let modes = ModeSet::new(
            Boundary::ClampedFree {
                tip: whisker.s_tip(),
            },
            count,
        )?;
        let osc = modal_oscillators(whisker, modes.modes());
        let force = whisking_forcing(whisker, &whisking, modes.modes());
        Ok(FreeWhisking {
            whisker: *whisker,
            whisking,
            modes,
            osc,
            force,
        })
    }

    /// Amplitude of the torque of the rigid whisker, I_base·φ₀·Ω² (N·m): the limit of the steady
    /// amplitude far below the first resonance.
    pub fn rigid_amplitude(&self) -> f64 {
        self.whisker.rotational_inertia_base()
            * self.whisking.amplitude
            * self.whisking.omega().powi(2)
    }

    /// The clamped–free modes.
    pub fn modes(&self) -> &ModeSet {
        &self.modes
    }
    /// The whisking program.
    pub fn whisking(&self) -> Whisking {
        self.whisking
    }
    /// The whisker.
    pub fn whisker(&self) -> &Whisker {
        &self.whisker
    }

    /// Modal state (qᵢ, q̇ᵢ) at t ≥ 0, from rest relative to the base at t = 0.
    pub fn state(&self, t: f64) -> Vec<(f64, f64)> {
        self.osc
            .iter()
            .zip(&self.force)
            .map(|(o, f)| o.advance(f, 0.0, 0.0, 0.0, t))
            .collect()
    }

    /// Base torque M(t) (N·m) from rest at t = 0 (transient and steady state).
    pub fn torque(&self, t: f64) -> f64 {
        let sum: f64 = self
            .state(t)
            .iter()
            .zip(self.modes.modes())
            .map(|((q, _), m)| q * m.d2_base())
            .sum();
        self.whisker.torque_per_d2u() * sum
    }

    /// Steady-state base torque (N·m): what remains once the transient has decayed.
    pub fn torque_steady(&self, t: f64) -> f64 {
        let sum: f64 = self
            .osc
            .iter()
            .zip(&self.force)
            .zip(self.modes.modes())
            .map(|((o, f), m)| o.steady(f, t).0 * m.d2_base())
            .sum();
        self.whisker.torque_per_d2u() * sum
    }

    /// Peak amplitude of the steady-state torque (N·m): |EI/L²·Σ Vᵢ''(1) Fᵢ Hᵢ| (a sum of phasors).
    pub fn steady_amplitude(&self) -> f64 {
        // M_ss is a pure sinusoid at Ω: its amplitude is the norm of (M_ss(t), M_ss(t + T/4)).
        let quarter = 0.25 / self.whisking.frequency;
        self.torque_steady(0.0).hypot(self.torque_steady(quarter))
    }

    /// σ_w: the standard deviation of the steady-state torque over whole cycles (amplitude/√2), the
    /// mechanical threshold of §3.4.
    pub fn sigma_w(&self) -> f64 {
        self.steady_amplitude() / std::f64::consts::SQRT_2
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn slow_whisking_is_rigid_body_inertia() {
        // Far below the first resonance the whisker turns rigidly: M = +I_base·φ̈ (sign: docs/model.md).
        let w = Whisker::rat_c1();
        let slow = Whisking {
            amplitude: 0.17,
            frequency: 0.5,
            phase: 0.0,
        };
        let fw = FreeWhisking::new(&w, slow, 60).unwrap();
        let expect = w.rotational_inertia_base() * slow.amplitude * slow.omega().powi(2);
        assert!(
            (fw.steady_amplitude() / expect - 1.0).abs() < 1e-3,
            "{} vs {expect}",
            fw.steady_amplitude()
        );
        let t = 0.3;
        let m = fw.torque_steady(t);
        let rigid = w.rotational_inertia_base() * slow.angular_acceleration(t);
        assert!((m - rigid).abs() < 2e-3 * expect, "{m} vs {rigid}");
    }

    #[test]
    fn a_protraction_starts_at_the_minimum_angle() {
        for phase in [0.0, 0.7, -2.0, 3.0 * PI, -0.5 * PI] {
            let w = Whisking {
                amplitude: 0.2,
                frequency: 15.0,
                phase,
            };
            let t = w.protraction_start();
            assert!(t <= 0.0 && t > -1.0 / w.frequency, "{phase}: {t}");
            assert!(
                (w.angle(t) + w.amplitude).abs() < 1e-12,
                "{phase}: {}",
                w.angle(t)
            );
            assert!(w.angular_acceleration(t) > 0.0);
        }
        assert_eq!(Whisking::paper().protraction_start(), -0.25 / 15.0);
    }

    #[test]
    fn paper_order_of_magnitude_for_rat_c1() {
        // §3.4: free whisking at 15 Hz and 10° gives base-torque modulations σ_w ~ 1e-7 N·m.
        let fw = FreeWhisking::new(&Whisker::rat_c1(), Whisking::paper(), 20).unwrap();
        let s = fw.sigma_w();
        assert!(s > 3e-8 && s < 3e-7, "{s}");
    }

    #[test]
    fn closed_form_matches_integrated_modal_odes() {
        // Semi-implicit small-step integration of the modal ODEs from rest, summed into the torque.
        let w = Whisker::rat_c1();
        let fw = FreeWhisking::new(&w, Whisking::paper(), 4).unwrap();
        let t_end = 0.05;
        let n = 400_000;
        let h = t_end / n as f64;
        let mut torque = 0.0;
        for ((o, f), m) in fw.osc.iter().zip(&fw.force).zip(fw.modes.modes()) {
            let (mut q, mut v) = (0.0f64, 0.0f64);
            for k in 0..n {
                let t = (k as f64 + 0.5) * h;
                // velocity Verlet-like midpoint step
                let acc = |q: f64, v: f64, t: f64| {
                    f.amplitude * (f.omega * t + f.phase).sin()
                        - 2.0 * o.zeta * o.omega * v
                        - o.omega * o.omega * q
                };
                let a1 = acc(q, v, t - 0.5 * h);
                let vh = v + 0.5 * h * a1;
                let qn = q + h * vh;
                let a2 = acc(qn, vh, t + 0.5 * h);
                v = vh + 0.5 * h * a2;
                q = qn;
            }
            torque += q * m.d2_base();
        }
        torque *= w.torque_per_d2u();
        let exact = fw.torque(t_end);
        assert!(
            (torque - exact).abs() < 1e-4 * fw.steady_amplitude(),
            "{torque} vs {exact}"
        );
    }
}
