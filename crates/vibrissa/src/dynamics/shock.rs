//! Shock response of a whisker hit at s = ε (§2.3.1, Eq. 3, 6, 7): the quasi-static profile of
//! Table 2 plus the clamped–pinned modes excited by the velocity jump at the contact.
//!
//! U(s,t) = A·t·Φ(s) + Σᵢ qᵢ(t) Vᵢ(s) for t ≥ 0, with qᵢ(t) = −A·cᵢ·Gᵢ(t) (Eq. 6), cᵢ = ∫ₑ¹ s² Ū Vᵢ ds
//! and Gᵢ the damped Green's function of Eq. 7, where
//! - fixed whisker: Φ = [`QuasiStaticShape::fixed`], A = V, Ū = Φ (the whisker is at rest before);
//! - rotating whisker: Φ = [`QuasiStaticShape::rotating`], A = Lγ, and either Ū = Φ + (1 − s)
//!   ([`RotationStart::Moving`], the default: the whisker is in rigid rotation U = −Lγt(1 − s) when it
//!   meets the object, so the velocity jump is the difference of the two profiles), or Ū = Φ
//!   ([`RotationStart::AtRest`], Eq. 6 read literally: a whisker at rest whose base starts turning at t = 0).
//!
//! The base torque is M = EI(1)/L²·∂²U/∂s²(1) (Eq. 2). Signs follow docs/model.md: the contact pushes the
//! whisker towards +U and the quasi-static torque is positive.

use crate::dynamics::oscillator::{Oscillator, modal_oscillators};
use crate::error::{Error, Result};
use crate::modes::{Boundary, ModeSet};
use crate::statics::QuasiStaticShape;
use crate::whisker::Whisker;

/// How the rotating whisker moves before it meets the object.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum RotationStart {
    /// In rigid rotation at γ (the physical experiment).
    #[default]
    Moving,
    /// At rest; the base starts turning at t = 0 (Eq. 6 read literally).
    AtRest,
}

/// The two shock experiments of Fig. 1C.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ShockKind {
    /// Fixed base; the object moves at `velocity` (m/s) and hits the whisker at s = ε.
    Fixed {
        /// Object velocity V (m/s), > 0.
        velocity: f64,
    },
    /// The base turns at `angular_velocity` (rad/s) against a fixed object at s = ε.
    Rotating {
        /// γ = dφ/dt (rad/s), > 0.
        angular_velocity: f64,
        /// State before the contact.
        start: RotationStart,
    },
}

/// A computed shock response.
#[derive(Debug, Clone)]
pub struct Shock {
    whisker: Whisker,
    contact: f64,
    kind: ShockKind,
    amplitude: f64,
    shape: QuasiStaticShape,
    modes: ModeSet,
    osc: Vec<Oscillator>,
    coef: Vec<f64>,
}

/// A shock response sampled on a uniform time grid (t = 0 is the shock).
#[derive(Debug, Clone, Default)]
pub struct ShockSeries {
    /// Sample times (s).
    pub time: Vec<f64>,
    /// Total base torque M (N·m).
    pub torque: Vec<f64>,
    /// Quasi-static part M_qs (N·m).
    pub torque_qs: Vec<f64>,
    /// Dynamic part M − M_qs (N·m).
    pub torque_dyn: Vec<f64>,
    /// Base curvature C = M/EI (1/m).
    pub curvature: Vec<f64>,
    /// Exact dM/dt of the truncated modal sum (N·m/s).
    pub torque_rate_exact: Vec<f64>,
}

impl ShockKind {
    /// The speed that ΔṀ is divided by to compare shocks (Fig. 7: ΔṀ/V): the object's velocity V
    /// for the fixed whisker, γ·L for the rotating one (m/s).
    pub fn contact_speed(&self, whisker: &Whisker) -> f64 {
        match *self {
            ShockKind::Fixed { velocity } => velocity,
            ShockKind::Rotating {
                angular_velocity, ..
            } => angular_velocity * whisker.length(),
        }
    }
}

impl ShockSeries {
    /// The dynamic signature Ṁ+, Ṁ−, ΔṀ (Fig. 6–7) of the series, sampled at `rate` (Hz), over
    /// every sample after the shock that has a central difference, and dM/dt itself: by central
    /// differences of the torque as from a video, or the modal sum's exact derivative (`exact`).
    ///
    /// # Errors
    /// As [`crate::signal::shock_metrics::shock_metrics`] (a series too short for the window).
    pub fn signature(
        &self,
        rate: f64,
        exact: bool,
    ) -> Result<(crate::signal::shock_metrics::ShockMetrics, Vec<f64>)> {
        use crate::signal::shock_metrics::{
            ShockWindow, shock_metrics, shock_metrics_from_derivative,
        };
        if self.time.len() < 3 {
            return Err(Error::invalid(
                "duration",
                format!("{} samples", self.time.len()),
                "at least 3 samples (a central difference after the shock)",
            ));
        }
        let sampling = crate::numeric::sampling::Sampling {
            fs: rate,
            start_s: self.time[0],
        };
        let window = ShockWindow {
            onset_s: 0.0,
            duration_s: self.time[self.time.len() - 2],
        };
        if exact {
            Ok((
                shock_metrics_from_derivative(&self.torque_rate_exact, sampling, window)?,
                self.torque_rate_exact.clone(),
            ))
        } else {
            Ok((
                shock_metrics(&self.torque, sampling, window)?,
                crate::signal::central_difference(&self.torque, rate),
            ))
        }
    }
}

/// The fastest object a shock takes (m/s): a hundred times the paper's fastest (0.99 m/s, Fig. 5);
/// beyond it the linear, small-slope model of Eq. 6 means nothing.
pub const MAX_VELOCITY: f64 = 100.0;
/// The fastest base rotation a shock takes (rad/s): 10⁴ rad/s, a rigid-tip speed of hundreds of m/s.
pub const MAX_ANGULAR_VELOCITY: f64 = 1.0e4;

impl Shock {
    /// The response of `whisker` (its ζ is the modal damping) to a shock at ε with `count` modes.
    pub fn new(whisker: &Whisker, contact: f64, kind: ShockKind, count: usize) -> Result<Self> {
        let eps = whisker.check_contact(contact)?;
        let (amplitude, shape, lever) = match kind {
            ShockKind::Fixed { velocity } => {
                if !(velocity.is_finite() && velocity > 0.0 && velocity <= MAX_VELOCITY) {
                    return Err(Error::invalid(
                        "velocity",
                        velocity,
                        format!("in (0, {MAX_VELOCITY}] m/s"),
                    ));
                }
                (velocity, QuasiStaticShape::fixed(eps), false)
            }
            ShockKind::Rotating {
                angular_velocity,
                start,
            } => {
                if !(angular_velocity.is_finite()
                    && angular_velocity > 0.0
                    && angular_velocity <= MAX_ANGULAR_VELOCITY)
                {
                    return Err(Error::invalid(
                        "angular_velocity",
                        angular_velocity,
                        format!("in (0, {MAX_ANGULAR_VELOCITY}] rad/s"),
                    ));
                }
                let a = whisker.length() * angular_velocity;
                (
                    a,
                    QuasiStaticShape::rotating(eps),
                    start == RotationStart::Moving,
                )
            }
        };
        let modes = ModeSet::new(Boundary::ClampedPinned { contact: eps }, count)?;
        let osc = modal_oscillators(whisker, modes.modes());
        let coef = modes
            .modes()
            .iter()
            .map(|m| {
                Ok(m.project_quasi_static(&shape)?
                    + if lever { m.integral_s2_lever() } else { 0.0 })
            })
            .collect::<Result<Vec<_>>>()?;
        Ok(Shock {
            whisker: *whisker,
            contact: eps,
            kind,
            amplitude,
            shape,
            modes,
            osc,
            coef,
        })
    }

    /// The contact coordinate ε.
    pub fn contact(&self) -> f64 {
        self.contact
    }
    /// The experiment.
    pub fn kind(&self) -> ShockKind {
        self.kind
    }
    /// The clamped–pinned modes used.
    pub fn modes(&self) -> &ModeSet {
        &self.modes
    }
    /// The modal amplitudes per unit A: q_i(t) = −A·cᵢ·Gᵢ(t).
    pub fn coefficients(&self) -> &[f64] {
        &self.coef
    }

    /// dM_qs/dt (N·m/s): the quasi-static torque rate of Table 2 times V (or γ).
    pub fn torque_rate_qs(&self) -> f64 {
        self.whisker.torque_per_d2u() * self.amplitude * self.shape.d2(1.0)
    }

    /// Quasi-static base torque M_qs(t) (0 before the shock).
    pub fn torque_qs(&self, t: f64) -> f64 {
        if t <= 0.0 {
            0.0
        } else {
            self.torque_rate_qs() * t
        }
    }

    /// Dynamic part of the base torque, EI/L²·Σ qᵢ(t)Vᵢ''(1).
    pub fn torque_dyn(&self, t: f64) -> f64 {
        if t <= 0.0 {
            return 0.0;
        }
        let sum: f64 = self
            .modes
            .modes()
            .iter()
            .zip(&self.osc)
            .zip(&self.coef)
            .map(|((m, o), c)| c * o.green(t) * m.d2_base())
            .sum();
        -self.whisker.torque_per_d2u() * self.amplitude * sum
    }

    /// Total base torque M(t) = M_qs + M_dyn (N·m).
    pub fn torque(&self, t: f64) -> f64 {
        self.torque_qs(t) + self.torque_dyn(t)
    }

    /// Exact time derivative of the truncated modal torque (N·m/s). Its extremes grow with the mode count
    /// (docs/model.md): use a sampled derivative to compare with measurements.
    pub fn torque_rate_exact(&self, t: f64) -> f64 {
        if t < 0.0 {
            return 0.0;
        }
        let sum: f64 = self
            .modes
            .modes()
            .iter()
            .zip(&self.osc)
            .zip(&self.coef)
            .map(|((m, o), c)| c * o.green_rate(t) * m.d2_base())
            .sum();
        self.torque_rate_qs() - self.whisker.torque_per_d2u() * self.amplitude * sum
    }

    /// Base curvature C(t) = M(t)/EI(1) (1/m).
    pub fn curvature(&self, t: f64) -> f64 {
        self.torque(t) / self.whisker.bending_stiffness_base()
    }

    /// Displacement U(s, t) (m) at s in [ε, 1].
    pub fn profile(&self, s: f64, t: f64) -> Result<f64> {
        if t <= 0.0 {
            return Ok(0.0);
        }
        let mut u = self.amplitude * t * self.shape.value(s);
        for ((m, o), c) in self.modes.modes().iter().zip(&self.osc).zip(&self.coef) {
            u -= self.amplitude * c * o.green(t) * m.value(s)?;
        }
        Ok(u)
    }

    /// Precomputes the mode shapes on a grid of s in [ε, 1], so that whole profiles U(s, t) at many
    /// times cost one matrix–vector product each ([`ProfileGrid::at`]).
    pub fn profile_grid(&self, s: &[f64]) -> Result<ProfileGrid<'_>> {
        let mut values = Vec::with_capacity(s.len() * self.coef.len());
        for &x in s {
            for m in self.modes.modes() {
                values.push(m.value(x)?);
            }
        }
        Ok(ProfileGrid {
            shock: self,
            s: s.to_vec(),
            values,
        })
    }

    /// Samples at `rate` (Hz) for `duration` (s); the first sample is at t = −offset/rate, so `offset` in
    /// [0, 1) places the shock between two frames as a camera would.
    pub fn sample(&self, rate: f64, duration: f64, offset: f64) -> Result<ShockSeries> {
        // Two sampling intervals at least: the shock's dM/dt is a central difference, which needs
        // a sample on each side.
        let n = crate::numeric::sampling::series_length(duration, rate, 2)?;
        if !(offset.is_finite() && (0.0..1.0).contains(&offset)) {
            return Err(Error::invalid("offset", offset, "in [0, 1) frame"));
        }
        let mut out = ShockSeries::default();
        let ei = self.whisker.bending_stiffness_base();
        for j in 0..n {
            let t = (j as f64 - offset) / rate;
            let (qs, dy) = (self.torque_qs(t), self.torque_dyn(t));
            out.time.push(t);
            out.torque.push(qs + dy);
            out.torque_qs.push(qs);
            out.torque_dyn.push(dy);
            out.curvature.push((qs + dy) / ei);
            out.torque_rate_exact.push(self.torque_rate_exact(t));
        }
        Ok(out)
    }
}

/// Mode shapes of a [`Shock`] tabulated on a grid of s.
#[derive(Debug, Clone)]
pub struct ProfileGrid<'a> {
    shock: &'a Shock,
    s: Vec<f64>,
    values: Vec<f64>,
}

impl ProfileGrid<'_> {
    /// The grid of s.
    pub fn s(&self) -> &[f64] {
        &self.s
    }

    /// U(s, t) on the grid (m); zero before the shock.
    pub fn at(&self, t: f64) -> Vec<f64> {
        let sh = self.shock;
        let n = sh.coef.len();
        if t <= 0.0 {
            return vec![0.0; self.s.len()];
        }
        let q: Vec<f64> = sh
            .osc
            .iter()
            .zip(&sh.coef)
            .map(|(o, c)| -sh.amplitude * c * o.green(t))
            .collect();
        self.s
            .iter()
            .enumerate()
            .map(|(j, &x)| {
                let row = &self.values[j * n..(j + 1) * n];
                sh.amplitude * t * sh.shape.value(x)
                    + row.iter().zip(&q).map(|(v, q)| v * q).sum::<f64>()
            })
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn initial_velocity_jump_is_reproduced_by_the_modal_sum() {
        // At t = 0⁺ the whisker is straight and U̇ = AΦ − A Σ cᵢVᵢ must equal the velocity of the state
        // before the shock (0 for the fixed whisker, the rigid rotation for the moving rotating one), in
        // the L²(s² ds) sense: the residual norm decreases as modes are added.
        let w = Whisker::artificial();
        for kind in [
            ShockKind::Fixed { velocity: 0.689 },
            ShockKind::Rotating {
                angular_velocity: 2.0,
                start: RotationStart::Moving,
            },
            ShockKind::Rotating {
                angular_velocity: 2.0,
                start: RotationStart::AtRest,
            },
        ] {
            let mut residuals = Vec::new();
            for n in [10, 40, 160] {
                let sh = Shock::new(&w, 0.44, kind, n).unwrap();
                let (x, wq) = crate::numeric::quadrature::gauss_legendre(200);
                let a = sh.amplitude;
                let before = |s: f64| match kind {
                    ShockKind::Rotating {
                        start: RotationStart::Moving,
                        ..
                    } => -a * (1.0 - s),
                    _ => 0.0,
                };
                let mut r2 = 0.0;
                for (xi, wi) in x.iter().zip(&wq) {
                    let s = 0.44 + 0.56 * (xi + 1.0) / 2.0;
                    let mut v = a * sh.shape.value(s);
                    for (m, c) in sh.modes.modes().iter().zip(&sh.coef) {
                        v -= a * c * m.value(s).unwrap();
                    }
                    r2 += wi * 0.28 * s * s * (v - before(s)).powi(2);
                }
                residuals.push(r2.sqrt() / a);
            }
            // The fixed shape is 1 at ε where every mode vanishes, so the expansion converges in L² like
            // N^{-1/2} (a boundary mismatch); require at least N^{-0.4} per factor 4 in N.
            let factor = 4f64.powf(0.4);
            assert!(
                residuals[0] > factor * residuals[1] && residuals[1] > factor * residuals[2],
                "{kind:?}: {residuals:?}"
            );
            assert!(residuals[2] < 0.02, "{kind:?}: {residuals:?}");
        }
    }

    #[test]
    fn linear_in_velocity_and_positive_quasi_static_torque() {
        let w = Whisker::artificial();
        let a = Shock::new(&w, 0.44, ShockKind::Fixed { velocity: 0.5 }, 30).unwrap();
        let b = Shock::new(&w, 0.44, ShockKind::Fixed { velocity: 1.0 }, 30).unwrap();
        for t in [1e-4, 4.5e-4, 2e-3, 7e-3] {
            assert!((b.torque(t) - 2.0 * a.torque(t)).abs() < 1e-12 * b.torque(t).abs().max(1e-12));
        }
        assert!(a.torque_rate_qs() > 0.0);
        let expect = crate::statics::torque_rate_fixed(&w, 0.44).unwrap() * 0.5;
        assert!((a.torque_rate_qs() / expect - 1.0).abs() < 1e-12);
        // Damped: long after the shock the torque returns to the quasi-static one.
        let late = 2.0 / (w.damping_ratio() * w.angular_frequency(a.modes().mus()[0]));
        assert!((a.torque(late) / a.torque_qs(late) - 1.0).abs() < 0.02);
    }

    #[test]
    fn torque_converges_with_mode_count() {
        // The modal series of the base torque converges: 40 and 160 modes agree closely at t > 0.
        let w = Whisker::artificial();
        let a = Shock::new(&w, 0.44, ShockKind::Fixed { velocity: 0.689 }, 40).unwrap();
        let b = Shock::new(&w, 0.44, ShockKind::Fixed { velocity: 0.689 }, 160).unwrap();
        let scale = b.torque_qs(5e-3);
        for t in [2e-4, 5e-4, 1e-3, 3e-3, 5e-3] {
            assert!(
                (a.torque(t) - b.torque(t)).abs() < 1e-3 * scale,
                "t={t}: {} vs {}",
                a.torque(t),
                b.torque(t)
            );
        }
    }
}
