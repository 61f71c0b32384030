//! The damping ratio from a free relaxation (§3.3.3): after a detachment the base torque decays as
//! M(t) = A e^{−ζω(t−t₀)} cos(√(1−ζ²) ω (t−t₀) + φ) + M₀, the response of one damped mode (cf. Eq. 7);
//! the paper finds ζ = 0.041 ± 0.002.

use super::{Estimate, check_pair, lm_converged};
use crate::error::{Error, Result};
use levenberg_marquardt::{LeastSquaresProblem, LevenbergMarquardt};
use nalgebra::{DMatrix, DVector, Dyn, Matrix3, Owned, Vector3};
use std::f64::consts::PI;

/// A damped cosine fitted to a free relaxation.
#[derive(Debug, Clone, PartialEq)]
pub struct DampingFit {
    /// Damping ratio ζ with its standard error.
    pub zeta: Estimate,
    /// Undamped angular frequency ω (rad/s); the oscillation is at ω√(1−ζ²).
    pub omega: Estimate,
    /// Amplitude A (N·m) at t₀.
    pub amplitude: Estimate,
    /// Phase φ (rad, in (−π, π]) at t₀.
    pub phase: Estimate,
    /// Offset M₀ (N·m).
    pub offset: Estimate,
    /// t₀: the time of the first sample (s), the origin of A and φ.
    pub t0: f64,
    /// The starting point's ζ, from the log-decrement of the cycle amplitudes.
    pub zeta_log_decrement: f64,
    /// The starting point's damped angular frequency (rad/s), from the mean period between the
    /// upward zero crossings.
    pub omega_d_crossings: f64,
    /// Residuals M − fit (N·m), in input order.
    pub residuals: Vec<f64>,
    /// Residual standard deviation √(Σr²/(n − 5)) (N·m).
    pub residual_std: f64,
    /// Degrees of freedom n − 5.
    pub dof: usize,
    /// Levenberg–Marquardt function evaluations.
    pub evaluations: usize,
}

impl DampingFit {
    /// The five estimates in the order A, ζ, ω, φ, M₀.
    pub fn estimates(&self) -> [Estimate; 5] {
        [
            self.amplitude,
            self.zeta,
            self.omega,
            self.phase,
            self.offset,
        ]
    }
    /// The fitted M(t) (N·m).
    pub fn predict(&self, t: f64) -> f64 {
        let (z, w) = (self.zeta.value, self.omega.value);
        let tau = t - self.t0;
        self.amplitude.value
            * (-z * w * tau).exp()
            * ((1.0 - z * z).sqrt() * w * tau + self.phase.value).cos()
            + self.offset.value
    }
}

/// Fits M(t) = A e^{−ζωτ} cos(√(1−ζ²)ωτ + φ) + M₀, τ = t − t₀ (t₀ the first time), to a torque
/// `torque` (N·m) at strictly increasing times `time` (s).
///
/// Starting point, robust to noise and to an unknown offset:
/// 1. noise level σₙ from the median absolute second difference; a hysteresis h = max(3σₙ, 2 % of the
///    range) about the offset estimate (the mean, then the mean over whole cycles);
/// 2. upward zero crossings, counted only when the signal goes from below −h to above +h, located by
///    linear interpolation: the damped frequency ω_d = 2π/(mean period);
/// 3. the log-decrement: the line through ln(half the peak-to-peak amplitude) of each cycle above 2h
///    vs time gives ζω;
/// 4. A, φ and M₀ by linear least squares at that ζ and ω.
///
/// Then Levenberg–Marquardt on (A, ζ, ω, φ, M₀) scaled to order 1, with the analytic Jacobian.
/// Standard errors: cov = s²(JᵀJ)⁻¹ at the optimum, s² = Σr²/(n − 5) (white noise assumed; correlated
/// noise, from smoothing say, makes them too small).
///
/// Needs at least 10 finite samples holding at least two oscillation periods above the noise.
pub fn fit_damping(time: &[f64], torque: &[f64]) -> Result<DampingFit> {
    check_pair("time", time, "torque", torque, 10)?;
    if let Some(i) = time.windows(2).position(|w| w[1] <= w[0]) {
        return Err(Error::invalid(
            format!("time[{}]", i + 1),
            time[i + 1],
            format!("strictly increasing (> time[{i}] = {})", time[i]),
        ));
    }
    let t0 = time[0];
    let tau: Vec<f64> = time.iter().map(|t| t - t0).collect();
    let guess = starting_point(&tau, torque)?;
    let n = torque.len();
    let ascale = guess.amplitude.abs().max(f64::MIN_POSITIVE);
    let w0 = guess.omega;
    let problem = Problem {
        u: tau.iter().map(|t| t * w0).collect(),
        y: torque.iter().map(|m| m / ascale).collect(),
        p: DVector::from_vec(vec![
            guess.amplitude / ascale,
            guess.zeta,
            1.0,
            guess.phase,
            guess.offset / ascale,
        ]),
    };
    let (problem, report) = LevenbergMarquardt::new().minimize(problem);
    if !lm_converged(&report.termination) {
        return Err(Error::Numerical {
            context: "damping fit",
            detail: format!("Levenberg-Marquardt stopped: {:?}", report.termination),
        });
    }
    let p = problem.p.clone();
    let (r, jac) = match (problem.residuals_at(&p), problem.jacobian()) {
        (Some(r), Some(j)) => (r, j),
        _ => {
            return Err(Error::Numerical {
                context: "damping fit",
                detail: format!("the optimum has ζ = {} outside [0, 1)", p[1]),
            });
        }
    };
    let dof = n - 5;
    let rss: f64 = r.iter().map(|v| v * v).sum();
    let s2 = rss / dof as f64;
    let inv = (jac.transpose() * &jac)
        .try_inverse()
        .ok_or(Error::Numerical {
            context: "damping fit",
            detail: "singular Jacobian: the data do not determine all five parameters".into(),
        })?;
    let units = [ascale, 1.0, w0, 1.0, ascale];
    let est = |i: usize, name: &'static str| Estimate {
        name,
        value: p[i] * units[i],
        stderr: (s2 * inv[(i, i)]).sqrt() * units[i],
    };
    let (mut amplitude, mut phase) = (est(0, "A_Nm"), est(3, "phi_rad"));
    if amplitude.value < 0.0 {
        amplitude.value = -amplitude.value;
        phase.value += PI;
    }
    phase.value = crate::numeric::angle::wrap(phase.value);
    Ok(DampingFit {
        zeta: est(1, "zeta"),
        omega: est(2, "omega_rad_per_s"),
        amplitude,
        phase,
        offset: est(4, "offset_Nm"),
        t0,
        zeta_log_decrement: guess.zeta,
        omega_d_crossings: guess.omega_d,
        residuals: r.iter().map(|v| v * ascale).collect(),
        residual_std: s2.sqrt() * ascale,
        dof,
        evaluations: report.number_of_evaluations,
    })
}

struct Guess {
    amplitude: f64,
    zeta: f64,
    omega: f64,
    omega_d: f64,
    phase: f64,
    offset: f64,
}

/// Steps 1–4 of [`fit_damping`]'s starting point.
fn starting_point(tau: &[f64], y: &[f64]) -> Result<Guess> {
    let n = y.len();
    let (lo, hi) = y
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
            (a.min(*v), b.max(*v))
        });
    let mut d2: Vec<f64> = (1..n - 1)
        .map(|i| (y[i + 1] - 2.0 * y[i] + y[i - 1]).abs())
        .collect();
    d2.sort_by(f64::total_cmp);
    let noise = 1.4826 * d2[d2.len() / 2] / 6f64.sqrt();
    let h = (3.0 * noise).max(0.02 * (hi - lo));
    let no_oscillation = || {
        Error::invalid(
            "torque",
            "fewer than two oscillation periods above the noise",
            "a free relaxation holding at least two periods (upward zero crossings)",
        )
    };
    if hi <= lo {
        return Err(no_oscillation());
    }
    let mut offset = y.iter().sum::<f64>() / n as f64;
    let mut crossings = Vec::new();
    for pass in 0..2 {
        crossings = upward_crossings(tau, y, offset, h);
        if crossings.len() < 2 {
            return Err(no_oscillation());
        }
        if pass == 0 {
            // The mean over whole cycles is a better offset than the mean of a partial cycle.
            let (a, b) = (crossings[0], crossings[crossings.len() - 1]);
            let inside: Vec<f64> = tau
                .iter()
                .zip(y)
                .filter(|(t, _)| **t >= a && **t <= b)
                .map(|(_, v)| *v)
                .collect();
            if !inside.is_empty() {
                offset = inside.iter().sum::<f64>() / inside.len() as f64;
            }
        }
    }
    let cycles = crossings.len() - 1;
    // Late cycles barely above the hysteresis may be skipped, giving intervals of 2T, 3T: the period is
    // the mean of the intervals within 30 % of their median.
    let mut intervals: Vec<f64> = crossings.windows(2).map(|w| w[1] - w[0]).collect();
    intervals.sort_by(f64::total_cmp);
    let median = intervals[intervals.len() / 2];
    let good: Vec<f64> = intervals
        .iter()
        .copied()
        .filter(|d| (d / median - 1.0).abs() < 0.3)
        .collect();
    let period = good.iter().sum::<f64>() / good.len() as f64;
    let omega_d = 2.0 * PI / period;
    // Log-decrement over the cycles whose amplitude stands above the hysteresis.
    let (mut tc, mut la) = (Vec::new(), Vec::new());
    for k in 0..cycles {
        let (a, b) = (crossings[k], crossings[k + 1]);
        let (mut mx, mut mn) = (f64::NEG_INFINITY, f64::INFINITY);
        for (t, v) in tau.iter().zip(y) {
            if *t >= a && *t <= b {
                mx = mx.max(*v);
                mn = mn.min(*v);
            }
        }
        let amp = 0.5 * (mx - mn);
        if amp > 2.0 * h {
            tc.push(0.5 * (a + b));
            la.push(amp.ln());
        }
    }
    let sigma = if tc.len() >= 3 {
        super::linear::fit_line(&tc, &la).map_or(0.0, |f| -f.slope)
    } else if tc.len() == 2 {
        (la[0] - la[1]) / (tc[1] - tc[0])
    } else {
        0.0
    };
    let sigma = sigma.max(0.0);
    let omega = (sigma * sigma + omega_d * omega_d).sqrt();
    let zeta = (sigma / omega).min(0.9);
    // A, φ, M₀ by linear least squares on e^{−στ}cos(ω_d τ), e^{−στ}sin(ω_d τ), 1.
    let mut ata = Matrix3::zeros();
    let mut aty = Vector3::zeros();
    for (t, v) in tau.iter().zip(y) {
        let e = (-sigma * t).exp();
        let row = Vector3::new(e * (omega_d * t).cos(), e * (omega_d * t).sin(), 1.0);
        ata += row * row.transpose();
        aty += row * *v;
    }
    let sol = ata
        .try_inverse()
        .map(|m| m * aty)
        .ok_or_else(no_oscillation)?;
    let (pc, qs) = (sol[0], sol[1]);
    Ok(Guess {
        amplitude: (pc * pc + qs * qs).sqrt(),
        zeta,
        omega,
        omega_d,
        phase: (-qs).atan2(pc),
        offset: sol[2],
    })
}

/// Times of the upward crossings of `offset`, each counted once the signal has been below
/// offset − h and then rises above offset + h; located at the last crossing of the offset before that,
/// by linear interpolation.
fn upward_crossings(tau: &[f64], y: &[f64], offset: f64, h: f64) -> Vec<f64> {
    let mut out = Vec::new();
    let mut armed = false;
    for i in 0..y.len() {
        let v = y[i] - offset;
        if v < -h {
            armed = true;
        } else if armed && v > h {
            armed = false;
            let mut j = i;
            while j > 0 && y[j - 1] - offset > 0.0 {
                j -= 1;
            }
            if j > 0 {
                let (a, b) = (y[j - 1] - offset, y[j] - offset);
                out.push(tau[j - 1] + (tau[j] - tau[j - 1]) * (-a) / (b - a));
            }
        }
    }
    out
}

/// Residuals y − f(u; a, ζ, w, φ, c) of the scaled model f = a e^{−ζwu} cos(√(1−ζ²) w u + φ) + c,
/// u = ω₀τ, y = M/A₀.
struct Problem {
    u: Vec<f64>,
    y: Vec<f64>,
    p: DVector<f64>,
}

impl Problem {
    fn valid(p: &DVector<f64>) -> bool {
        p[1] > -1.0 && p[1] < 1.0 && p[2] > 0.0 && p.iter().all(|v| v.is_finite())
    }

    fn residuals_at(&self, p: &DVector<f64>) -> Option<Vec<f64>> {
        if !Self::valid(p) {
            return None;
        }
        let (a, z, w, phi, c) = (p[0], p[1], p[2], p[3], p[4]);
        let wd = (1.0 - z * z).sqrt() * w;
        Some(
            self.u
                .iter()
                .zip(&self.y)
                .map(|(u, y)| y - (a * (-z * w * u).exp() * (wd * u + phi).cos() + c))
                .collect(),
        )
    }
}

impl LeastSquaresProblem<f64, Dyn, Dyn> for Problem {
    type ResidualStorage = Owned<f64, Dyn>;
    type JacobianStorage = Owned<f64, Dyn, Dyn>;
    type ParameterStorage = Owned<f64, Dyn>;

    fn set_params(&mut self, x: &DVector<f64>) {
        self.p.copy_from(x);
    }

    fn params(&self) -> DVector<f64> {
        self.p.clone()
    }

    fn residuals(&self) -> Option<DVector<f64>> {
        Some(match self.residuals_at(&self.p) {
            Some(r) => DVector::from_vec(r),
            // Outside ζ ∈ (−1, 1), ω > 0: a huge finite χ² rejects the step.
            None => DVector::from_element(self.y.len(), 1e100),
        })
    }

    fn jacobian(&self) -> Option<DMatrix<f64>> {
        if !Self::valid(&self.p) {
            return None;
        }
        let (a, z, w, phi) = (self.p[0], self.p[1], self.p[2], self.p[3]);
        let sq = (1.0 - z * z).sqrt();
        let mut jac = DMatrix::zeros(self.u.len(), 5);
        for (i, u) in self.u.iter().enumerate() {
            let e = (-z * w * u).exp();
            let th = sq * w * u + phi;
            let (c, s) = (th.cos(), th.sin());
            // ∂f/∂(a, ζ, w, φ, c); the residual is y − f.
            jac[(i, 0)] = -(e * c);
            jac[(i, 1)] = -(a * e * w * u * (-c + s * z / sq));
            jac[(i, 2)] = a * e * u * (z * c + sq * s);
            jac[(i, 3)] = a * e * s;
            jac[(i, 4)] = -1.0;
        }
        Some(jac)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fit::test_support::{binomial_tolerance, normal_rng};
    use rand_distr::{Distribution, Normal};

    /// A relaxation like §3.3.3's: ζ = 0.041, f = 150 Hz, 15 cycles at 10 kHz, an offset and a phase.
    fn relaxation(noise: f64, seed: u64) -> (Vec<f64>, Vec<f64>) {
        let (a, z, w, phi, c) = (2e-5, 0.041, 2.0 * PI * 150.0, 0.7, 3e-6);
        let mut rng = normal_rng(seed);
        let nd = Normal::new(0.0, noise * a).unwrap();
        let t: Vec<f64> = (0..1000).map(|i| 0.01 + i as f64 / 10_000.0).collect();
        let m = t
            .iter()
            .map(|t| {
                let tau = t - 0.01;
                a * (-z * w * tau).exp() * ((1.0 - z * z).sqrt() * w * tau + phi).cos()
                    + c
                    + nd.sample(&mut rng)
            })
            .collect();
        (t, m)
    }

    #[test]
    fn recovers_the_relaxation() {
        let (t, m) = relaxation(0.02, 1);
        let f = fit_damping(&t, &m).unwrap();
        assert!(
            (f.zeta.value - 0.041).abs() < 4.0 * f.zeta.stderr,
            "{:?}",
            f.zeta
        );
        assert!(f.zeta.stderr < 0.002);
        let w = 2.0 * PI * 150.0;
        assert!(
            (f.omega.value - w).abs() < 4.0 * f.omega.stderr,
            "{:?}",
            f.omega
        );
        assert!((f.phase.value - 0.7).abs() < 4.0 * f.phase.stderr);
        assert!((f.amplitude.value - 2e-5).abs() < 4.0 * f.amplitude.stderr);
        assert!((f.offset.value - 3e-6).abs() < 4.0 * f.offset.stderr);
        // The starting point is already close: within 30 % in ζ and 2 % in ω_d.
        assert!(
            (f.zeta_log_decrement / 0.041 - 1.0).abs() < 0.3,
            "{}",
            f.zeta_log_decrement
        );
        assert!((f.omega_d_crossings / w - 1.0).abs() < 0.02, "{f:?}");
        assert!((f.residual_std / (0.02 * 2e-5) - 1.0).abs() < 0.1);
        assert!((f.predict(t[10]) - (m[10] - f.residuals[10])).abs() < 1e-15);
    }

    /// 400 noisy relaxations (5 % noise): ±1σ covers ζ and ω with probability 0.68 (995 degrees of
    /// freedom: Student's and Gauss's coverages agree to 1e-4).
    #[test]
    fn standard_errors_have_the_right_coverage() {
        let reps = 400;
        let (mut cz, mut cw) = (0, 0);
        let w = 2.0 * PI * 150.0;
        for seed in 0..reps {
            let (t, m) = relaxation(0.05, 100 + seed as u64);
            let f = fit_damping(&t, &m).unwrap();
            cz += usize::from((f.zeta.value - 0.041).abs() < f.zeta.stderr);
            cw += usize::from((f.omega.value - w).abs() < f.omega.stderr);
        }
        let p = 0.6827;
        let tol = binomial_tolerance(p, reps);
        for c in [cz, cw] {
            let frac = c as f64 / reps as f64;
            eprintln!("coverage {frac:.3} (expected {p:.3})");
            assert!((frac - p).abs() < tol, "coverage {frac} vs {p} ± {tol}");
        }
    }

    /// A harder case: 700 Hz at 25 kHz (36 samples a cycle), 6 cycles, 10 % noise, a phase of −2.5 rad
    /// and an offset larger than the amplitude.
    #[test]
    fn few_cycles_and_strong_noise() {
        let (a, z, w, phi, c) = (1e-5, 0.041, 2.0 * PI * 700.0, -2.5, 3e-5);
        let mut rng = normal_rng(77);
        let nd = Normal::new(0.0, 0.1 * a).unwrap();
        let t: Vec<f64> = (0..215).map(|i| i as f64 / 25_000.0).collect();
        let m: Vec<f64> = t
            .iter()
            .map(|t| {
                a * (-z * w * t).exp() * ((1.0 - z * z).sqrt() * w * t + phi).cos()
                    + c
                    + nd.sample(&mut rng)
            })
            .collect();
        let f = fit_damping(&t, &m).unwrap();
        assert!(
            (f.zeta.value - z).abs() < 4.0 * f.zeta.stderr,
            "{:?}",
            f.zeta
        );
        assert!(
            (f.omega.value - w).abs() < 4.0 * f.omega.stderr,
            "{:?}",
            f.omega
        );
        assert!(
            (f.phase.value - phi).abs() < 4.0 * f.phase.stderr,
            "{:?}",
            f.phase
        );
    }

    #[test]
    fn bad_input_is_a_clear_error() {
        let t: Vec<f64> = (0..100).map(|i| i as f64 * 1e-4).collect();
        let e = fit_damping(&t[..5], &[0.0; 5]).unwrap_err();
        assert!(e.to_string().contains(">= 10"), "{e}");
        let e = fit_damping(&t, &vec![1.0; 100]).unwrap_err();
        assert!(e.to_string().contains("oscillation"), "{e}");
        let mut t2 = t.clone();
        t2[50] = t2[49];
        let m: Vec<f64> = t.iter().map(|x| (1000.0 * x).sin()).collect();
        let e = fit_damping(&t2, &m).unwrap_err();
        assert!(e.to_string().contains("time[50]"), "{e}");
        let mut m2 = m.clone();
        m2[7] = f64::NAN;
        let e = fit_damping(&t, &m2).unwrap_err();
        assert!(e.to_string().contains("torque[7]"), "{e}");
        // A monotonic decay has no upward crossing of its mean.
        let decay: Vec<f64> = t.iter().map(|x| (-300.0 * x).exp()).collect();
        let e = fit_damping(&t, &decay).unwrap_err();
        assert!(e.to_string().contains("oscillation"), "{e}");
    }
}
