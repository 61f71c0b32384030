//! Properties of the physics over its whole domain (issue 14, part 4), by proptest: random
//! whiskers within the documented ranges, contacts ε ∈ [0.02, 0.98], tips s_tip ∈ [0, 0.9].
//! Each property is an identity of the model that holds whatever the parameters, not a value
//! computed before: eigenvalues increasing with the asymptotic spacing of Eq. 5's Bessel form,
//! modes normalized and orthogonal, the Table 2 rates positive and scaling as E·b⁴ at fixed L, the
//! shock response linear in the object's speed, the Butterworth band-pass at −3 dB at its
//! corners, up to 100 modes with the highest ones normalized and orthogonal, and the simulator's
//! energy balance at ζ = 0 through contacts.

use proptest::prelude::*;
use vibrissa::dynamics::shock::{Shock, ShockKind};
use vibrissa::dynamics::whisking::Whisking;
use vibrissa::modes::{Boundary, ModeSet};
use vibrissa::signal::filter::{Band, butter, sosfreqz};
use vibrissa::simulate::{BaseMotion, Experiment, Object, simulate};
use vibrissa::statics::{self, Setup};
use vibrissa::{Tip, Whisker};

fn whisker(b: f64, alpha: f64, young: f64, rho: f64) -> Whisker {
    Whisker::new(b, alpha, young, rho, 0.041, Tip::Truncation(0.05)).unwrap()
}

/// How far the last spacing of √μ may be from its asymptote π/(2(1 − √a)) at the n-th eigenvalue
/// μ: the Bessel functions' phases depart from their asymptotic form by O(1/x) at the tip end's
/// argument x = 2√(μa) and at the base's 2√μ, so the spacing's relative error falls as 1/x² and
/// as 1/μ ∝ 1/n² (√μ ≈ nπ/(2(1 − √a))). Allowed: 3/x² + 1/n², constants set above every case of
/// a probe over a ∈ [1e-6, 0.9], 6 to 100 modes, by a margin of 1.5 or more: the error reaches 8 %
/// at 6 modes and a ≈ 0.01 (the asymptote is not reached there), 8.5e-3 at 60 modes and a = 1e-4
/// (x ≈ 2), 6e-6 at 60 modes and a = 0.88.
fn spacing_tolerance(n: usize, mu: f64, a: f64) -> f64 {
    3.0 / (4.0 * mu * a) + 1.0 / (n * n) as f64
}

/// Fixed seeds: the same cases on every run (a failure is reproduced by running the test again).
fn config(cases: u32, seed: u64) -> ProptestConfig {
    ProptestConfig {
        cases,
        rng_seed: proptest::test_runner::RngSeed::Fixed(seed),
        ..ProptestConfig::default()
    }
}

fn check_modes(set: &ModeSet, start: f64) -> Result<(), TestCaseError> {
    let mu = set.mus();
    for w in mu.windows(2) {
        prop_assert!(w[0].is_finite() && w[1] > w[0], "not increasing: {mu:?}");
    }
    // V = s⁻¹Z₂(2√(μs)): consecutive roots of the characteristic equation are π apart in the
    // phase 2√μ(1 − √a), so √μ_{i+1} − √μ_i → π/(2(1 − √a)).
    let n = mu.len();
    let spacing = mu[n - 1].sqrt() - mu[n - 2].sqrt();
    let asymptotic = std::f64::consts::PI / (2.0 * (1.0 - start.sqrt()));
    let tol = spacing_tolerance(n, mu[n - 1], start);
    prop_assert!(
        (spacing / asymptotic - 1.0).abs() < tol,
        "spacing {spacing} vs {asymptotic} (tolerance {tol})"
    );
    let modes = set.modes();
    for (i, m) in modes.iter().enumerate().take(4) {
        let norm = m.norm_by_quadrature().unwrap();
        prop_assert!((norm - 1.0).abs() < 1e-8, "mode {i}: ∫s²V² = {norm}");
        for (j, other) in modes.iter().enumerate().take(4) {
            if j != i {
                let dot = m.project(|s| other.value(s).unwrap()).unwrap();
                prop_assert!(dot.abs() < 1e-8, "modes {i}, {j}: ∫s²ViVj = {dot}");
            }
        }
    }
    Ok(())
}

proptest! {
    #![proptest_config(config(24, 14))]

    #[test]
    fn clamped_pinned_modes_are_ordered_normalized_orthogonal(eps in 0.02f64..0.98, count in 6usize..60) {
        let set = ModeSet::new(Boundary::ClampedPinned { contact: eps }, count).unwrap();
        check_modes(&set, eps)?;
    }

    #[test]
    fn clamped_free_modes_are_ordered_normalized_orthogonal(tip in 0.0f64..0.9, count in 6usize..60) {
        let set = ModeSet::new(Boundary::ClampedFree { tip }, count).unwrap();
        // The free end's phase starts at the tip (a complete cone: at 0).
        check_modes(&set, tip)?;
    }

    #[test]
    fn quasi_static_rates_are_positive_and_scale_as_e_b4(
        b in 1e-5f64..2e-3, alpha in 1e-3f64..0.1, young in 1e6f64..1e11, rho in 100.0f64..1e4,
        eps in 0.1f64..0.9, k in 0.5f64..2.0,
    ) {
        let w = whisker(b, alpha, young, rho);
        for setup in [Setup::Fixed, Setup::Rotating] {
            let r = statics::torque_rate(&w, setup, eps).unwrap();
            prop_assert!(r > 0.0 && r.is_finite());
            // E → kE: k times the torque. b, α → kb, kα (same L, same ε geometry): k⁴ times.
            let stiffer = statics::torque_rate(&whisker(b, alpha, k * young, rho), setup, eps).unwrap();
            prop_assert!((stiffer / r / k - 1.0).abs() < 1e-10);
            let ka = (k * alpha).min(0.1);
            let kb = b * ka / alpha;
            let thicker = statics::torque_rate(&whisker(kb, ka, young, rho), setup, eps).unwrap();
            let f = kb / b;
            prop_assert!((thicker / r / f.powi(4) - 1.0).abs() < 1e-10, "{thicker} {r} {f}");
        }
    }

    #[test]
    fn the_shock_response_is_linear_in_the_speed(eps in 0.1f64..0.9, v in 0.05f64..2.0, k in 0.2f64..5.0) {
        let w = Whisker::artificial();
        let a = Shock::new(&w, eps, ShockKind::Fixed { velocity: v }, 20).unwrap().sample(25e3, 2e-3, 0.3).unwrap();
        let b = Shock::new(&w, eps, ShockKind::Fixed { velocity: k * v }, 20).unwrap().sample(25e3, 2e-3, 0.3).unwrap();
        let scale = a.torque.iter().fold(0.0f64, |m, x| m.max(x.abs()));
        prop_assert!(scale > 0.0);
        for (x, y) in a.torque.iter().zip(&b.torque) {
            prop_assert!((y - k * x).abs() <= 1e-12 * k * scale, "{y} vs {}", k * x);
        }
    }

    #[test]
    fn band_pass_corners_are_at_minus_3_db(order in 1usize..8, lo in 10.0f64..2000.0, ratio in 1.5f64..8.0, fs in 10e3f64..100e3) {
        let hi = (lo * ratio).min(0.45 * fs);
        prop_assume!(hi > 1.2 * lo);
        let sos = butter(order, Band::Bandpass(lo, hi), fs).unwrap();
        for h in sosfreqz(&sos, &[lo, hi], fs) {
            prop_assert!((h.norm() - std::f64::consts::FRAC_1_SQRT_2).abs() < 1e-9, "|H| = {}", h.norm());
        }
    }
}

/// The highest modes of a set of `count`: ∫s²V² = 1 and mutually orthogonal, and the last spacing of
/// √μ at its asymptote π/(2(1 − √a)) within [`spacing_tolerance`].
fn check_top_modes(set: &ModeSet, start: f64) -> Result<(), TestCaseError> {
    let mu = set.mus();
    prop_assert!(mu.iter().all(|m| m.is_finite() && *m > 0.0));
    for w in mu.windows(2) {
        prop_assert!(w[1] > w[0], "not increasing: {w:?}");
    }
    let n = mu.len();
    let spacing = mu[n - 1].sqrt() - mu[n - 2].sqrt();
    let asymptotic = std::f64::consts::PI / (2.0 * (1.0 - start.sqrt()));
    let tol = spacing_tolerance(n, mu[n - 1], start);
    prop_assert!(
        (spacing / asymptotic - 1.0).abs() < tol,
        "spacing {spacing} vs {asymptotic} (tolerance {tol})"
    );
    let modes = set.modes();
    let top = [n - 1, n - 2, n / 2];
    for &i in &top {
        let norm = modes[i].norm_by_quadrature().unwrap();
        prop_assert!(
            norm.is_finite() && (norm - 1.0).abs() < 1e-9,
            "mode {i}: ∫s²V² = {norm}"
        );
        for &j in &top {
            if j != i {
                let dot = modes[i].project(|s| modes[j].value(s).unwrap()).unwrap();
                prop_assert!(dot.abs() < 1e-9, "modes {i}, {j}: ∫s²ViVj = {dot}");
            }
        }
    }
    Ok(())
}

/// Shrunk by proptest from a random run (tip = 0.02836, 6 modes): the last spacing 7.6 % below the
/// asymptote, where the old check allowed 5 %; at x = 2√(μa) ≈ 3.9 the asymptotic regime is not
/// reached, and the tolerance of [`spacing_tolerance`] says so.
#[test]
fn regression_few_clamped_free_modes_near_a_small_tip() {
    let tip = 0.02835814914750024;
    let set = ModeSet::new(Boundary::ClampedFree { tip }, 6).unwrap();
    check_modes(&set, tip).unwrap();
    let mu = set.mus();
    let spacing = mu[5].sqrt() - mu[4].sqrt();
    let asymptotic = std::f64::consts::PI / (2.0 * (1.0 - tip.sqrt()));
    // Still below the asymptote, approached from below as for every tip of the probe.
    assert!(spacing < asymptotic && spacing > 0.9 * asymptotic);
}

/// Trapezoidal quadrature of `p` sampled every `dt`, and a bound on its error: the rule's error on
/// an interval is −dt³p''/12, with dt²p'' ≈ the second difference Δ²p, so a smooth p is within
/// Σ dt|Δ²p|/12; across a jump of p (an impact between two samples) the error is at most dt|Δp|/2
/// while Δ²p there is ≈ |Δp| at two neighbouring samples — the bound Σ dt|Δ²p|/2 covers both.
fn trapezoid_with_bound(p: &[f64], dt: f64) -> (f64, f64) {
    let integral = p.windows(2).map(|w| 0.5 * (w[0] + w[1]) * dt).sum();
    let bound = p
        .windows(3)
        .map(|w| (w[0] - 2.0 * w[1] + w[2]).abs())
        .sum::<f64>()
        * dt
        / 2.0;
    (integral, bound)
}

proptest! {
    #![proptest_config(config(12, 141414))]

    /// Up to 100 modes (the closed-form Bessel solver stays accurate far beyond: at 200 modes the
    /// highest are normalized to 1e-13 for ε, s_tip in [0.02, 0.98]).
    #[test]
    fn up_to_100_modes_stay_ordered_normalized_orthogonal(
        eps in 0.02f64..0.98, tip in 0.0f64..0.9, count in 60usize..=100,
    ) {
        let pinned = ModeSet::new(Boundary::ClampedPinned { contact: eps }, count).unwrap();
        check_top_modes(&pinned, eps)?;
        let free = ModeSet::new(Boundary::ClampedFree { tip }, count).unwrap();
        check_top_modes(&free, tip)?;
    }

    /// With ζ = 0 the mechanical energy (kinetic + potential) changes only by the work of the base
    /// and of the objects and by the jumps at the events (a plastic onset, where the prescribed base
    /// may also do impulsive work; a release keeps it), whatever the whisker and the object: ΔE = ∫P dt + Σ jumps. The time integration is
    /// closed form between events (exact), so the only error is the trapezoidal quadrature of the
    /// sampled power, second order in the step: bounded from the samples by
    /// [`trapezoid_with_bound`], plus 1e-9 of the largest energy for rounding.
    #[test]
    fn energy_is_conserved_through_contacts_at_zero_damping(
        // The documented ranges of the whisker (as for the Table 2 rates above).
        b in 1e-5f64..2e-3, alpha in 1e-3f64..0.1, young in 1e6f64..1e11, rho in 100.0f64..1e4,
        d_frac in 0.4f64..0.8, meet in 0.3f64..0.9, v in 0.0f64..0.05,
    ) {
        let w = Whisker::new(b, alpha, young, rho, 0.0, Tip::Truncation(0.05)).unwrap().with_zeta(0.0).unwrap();
        let wk = Whisking::paper();
        let rate = 100_000.0;
        let d = d_frac * w.real_length();
        let mut e = Experiment::new(
            w,
            BaseMotion::Whisking(wk),
            vec![Object { velocity: v, stop: Some(-d * 0.1 * wk.amplitude), ..Object::fixed_at_angle(d, meet * wk.amplitude) }],
            0.08,
            rate,
        );
        // Modes below rate/40: the power's fastest oscillations (twice the highest mode) have 20
        // samples per period, where the quadrature bound is tight.
        e.model.max_frequency = Some(rate / 40.0);
        e.model.elements = 24;
        e.energy = true;
        let sim = simulate(&e).unwrap();
        prop_assert!(sim.energy.iter().chain(&sim.power).all(|x| x.is_finite()));
        let (work, bound) = trapezoid_with_bound(&sim.power, 1.0 / rate);
        let jumps: f64 = sim.events.iter().map(|ev| ev.energy_change).sum();
        let de = sim.energy[sim.energy.len() - 1] - sim.energy[0];
        let scale = sim.energy.iter().fold(0.0f64, |m, x| m.max(x.abs()));
        prop_assert!(
            (de - work - jumps).abs() <= bound + 1e-9 * scale,
            "ΔE {de:e}, work {work:e}, jumps {jumps:e}, bound {bound:e}, scale {scale:e}, events {}",
            sim.events.len()
        );
    }
}
