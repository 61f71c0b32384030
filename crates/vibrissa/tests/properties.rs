//! Properties of the physics over its whole domain (issue 14, part 4), by proptest: random
//! whiskers within the documented ranges, contacts ε ∈ [0.02, 0.98], tips s_tip ∈ [0, 0.9].
//! Each property is an identity of the model that holds whatever the parameters, not a value
//! computed before: eigenvalues increasing with the asymptotic spacing of Eq. 5's Bessel form,
//! modes normalized and orthogonal, the Table 2 rates positive and scaling as E·b⁴ at fixed L, the
//! shock response linear in the object's speed, and the Butterworth band-pass at −3 dB at its
//! corners.

use proptest::prelude::*;
use vibrissa::dynamics::shock::{Shock, ShockKind};
use vibrissa::modes::{Boundary, ModeSet};
use vibrissa::signal::filter::{Band, butter, sosfreqz};
use vibrissa::statics::{self, Setup};
use vibrissa::{Tip, Whisker};

fn whisker(b: f64, alpha: f64, young: f64, rho: f64) -> Whisker {
    Whisker::new(b, alpha, young, rho, 0.041, Tip::Truncation(0.05)).unwrap()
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
    prop_assert!(
        (spacing / asymptotic - 1.0).abs() < 0.05,
        "spacing {spacing} vs {asymptotic}"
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
    #![proptest_config(ProptestConfig::with_cases(24))]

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
