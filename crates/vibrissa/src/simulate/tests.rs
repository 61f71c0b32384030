//! Checks of the simulator against independent results: the modal shock response (Eq. 6–7, closed-form
//! Bessel modes), the closed-form free whisking (Eq. 11), Table 2's quasi-static rates and shapes, the
//! energy balance, and refinement in mesh and output step.

use super::*;
use crate::Tip;
use crate::dynamics::shock::{Shock, ShockKind};
use crate::dynamics::whisking::{FreeWhisking, Whisking};
use crate::fem::Modulus;
use crate::fem::assembly::Assembly;
use crate::fem::mesh::Mesh;
use crate::signal::filter::{Band, butter, sosfiltfilt};
use crate::statics::{self, QuasiStaticShape};
use system::{ConstrainedSystem, ModeSelection, ReducedModel};

fn experiment(
    whisker: Whisker,
    base: BaseMotion,
    objects: Vec<Object>,
    duration: f64,
    rate: f64,
) -> Experiment {
    Experiment::new(whisker, base, objects, duration, rate)
}

/// An indenter at distance d moving at V from the whisker's rest line.
fn indenter(d: f64, v: f64, release: bool) -> Object {
    Object {
        distance: d,
        side: Side::Protraction,
        position: 0.0,
        velocity: v,
        start: 0.0,
        stop: None,
        release,
    }
}

fn max_abs(x: &[f64]) -> f64 {
    x.iter().fold(0.0, |m, v| m.max(v.abs()))
}

/// The reduced basis (all-pinned liftings + clamped–free modes) holds the clamped–pinned problem:
/// the modes of the pinned set converge to the exact roots of Eq. 5 (closed-form Bessel modes) for a
/// whisker truncated at the contact and pinned at its tip. With 60 free modes the first 10 are
/// checked to 3e-5 relative.
#[test]
fn pinned_modes_of_the_reduced_basis_are_the_exact_contact_modes() {
    let eps = 0.44;
    let w = Whisker::artificial()
        .with_tip(Tip::Truncation(eps))
        .unwrap();
    let mesh_nodes = system::mesh_with_objects(eps, 100, &[eps]).unwrap();
    let asm = Assembly::new(&mesh_nodes.0, &Modulus::Uniform).unwrap();
    let select = ModeSelection {
        max_mu: f64::INFINITY,
        max_modes: 60,
    };
    let reduced = ReducedModel::new(&mesh_nodes.0, &asm, &mesh_nodes.1, select, None).unwrap();
    let pinned = ConstrainedSystem::new(&reduced, &[0]).unwrap();
    let exact =
        crate::modes::ModeSet::new(crate::modes::Boundary::ClampedPinned { contact: eps }, 10)
            .unwrap()
            .mus();
    for (i, mu) in exact.iter().enumerate() {
        let rel = (pinned.mu[i] / mu - 1.0).abs();
        assert!(rel < 3e-5, "mode {i}: {} vs {mu} ({rel:e})", pinned.mu[i]);
    }
    let _ = w;
}

/// The paper's contact model drops the whisker beyond the contact (Eq. 5–6 on [ε, 1]); a whisker
/// truncated at ε and pinned at its tip is that model. With its default basis (clamped–free modes
/// below the output Nyquist frequency) the simulator's torque is compared with the converged modal
/// series (80 Bessel modes, exact integrals), both low-passed at the Nyquist frequency of the paper's
/// camera (12.5 kHz for 25 kfps; zero-phase, 4th order): the base-curvature series converges slowly at
/// high frequency, the band-limited torque does not. Fixed and rotating whiskers, to 5e-3 of the peak.
#[test]
fn band_limited_torque_agrees_with_the_modal_shock_response() {
    let eps = 0.44;
    let full = Whisker::artificial();
    let w = full.with_tip(Tip::Truncation(eps)).unwrap();
    let d = w.real_length();
    let rate = 100_000.0;
    let cases = [
        (
            BaseMotion::Fixed { angle: 0.0 },
            indenter(d, 0.689, false),
            ShockKind::Fixed { velocity: 0.689 },
        ),
        (
            BaseMotion::Rotation {
                angle: 0.0,
                velocity: 1.5,
                start: 0.0,
            },
            indenter(d, 0.0, false),
            ShockKind::Rotating {
                angular_velocity: 1.5,
                start: crate::dynamics::shock::RotationStart::Moving,
            },
        ),
    ];
    for (base, object, kind) in cases {
        let sim = simulate(&experiment(w, base, vec![object], 0.006, rate)).unwrap();
        assert_eq!(sim.events.len(), 1);
        assert_eq!(sim.events[0].kind, EventKind::Contact);
        assert_eq!(sim.events[0].time, 0.0);
        let shock = Shock::new(&full, eps, kind, 80).unwrap();
        let modal: Vec<f64> = sim.time.iter().map(|&t| shock.torque(t)).collect();
        let sos = butter(4, Band::Lowpass(12_500.0), rate).unwrap();
        let a = sosfiltfilt(&sos, &sim.torque).unwrap();
        let b = sosfiltfilt(&sos, &modal).unwrap();
        let scale = max_abs(&b);
        // Away from the filter's end transients (the ramp does not start from a steady state).
        let n = a.len();
        let err = (n / 10..n - n / 10)
            .map(|i| (a[i] - b[i]).abs())
            .fold(0.0, f64::max);
        assert!(
            err < 5e-3 * scale,
            "{kind:?}: band-limited error {err:e} of {scale:e}"
        );
    }
}

/// Free whisking in air against the closed-form steady state of Eq. 11 (30 Bessel modes), to 1e-3 of the
/// amplitude (5e-5 seen in a first exploration at 50 kHz).
#[test]
fn free_whisking_agrees_with_the_closed_form() {
    let w = Whisker::rat_c1();
    let wk = Whisking {
        phase: 0.3,
        ..Whisking::paper()
    };
    let sim = simulate(&experiment(
        w,
        BaseMotion::Whisking(wk),
        vec![],
        0.1,
        10_000.0,
    ))
    .unwrap();
    let fw = FreeWhisking::new(&w, wk, 30).unwrap();
    let amp = fw.steady_amplitude();
    for (t, m) in sim.time.iter().zip(&sim.torque) {
        assert!((m - fw.torque_steady(*t)).abs() < 1e-3 * amp, "t = {t}");
    }
    assert!(sim.events.is_empty());
    // From rest the transient rings on top of the steady state, and decays.
    let mut e = experiment(w, BaseMotion::Whisking(wk), vec![], 0.1, 10_000.0);
    e.model.start = Start::Rest;
    let rest = simulate(&e).unwrap();
    for (t, m) in rest.time.iter().zip(&rest.torque) {
        assert!((m - fw.torque(*t)).abs() < 1e-3 * amp, "from rest, t = {t}");
    }
}

/// Slow indentation is quasi-static: the torque rises at Table 2's rate (with the part beyond the
/// contact unloaded), the force times the lever arm d is the torque, and the profile is the fixed
/// shape of Table 2 (a straight line beyond the contact). Likewise for the rotating whisker.
#[test]
fn slow_contacts_follow_table2() {
    let w = Whisker::artificial();
    let eps = 0.44;
    let d = w.distance_from_contact(eps);
    let v = 1e-4;
    // Held contacts: the impact at t = 0 rings, and a unilateral contact would bounce at first.
    let mut e = experiment(
        w,
        BaseMotion::Fixed { angle: 0.0 },
        vec![indenter(d, v, false)],
        0.2,
        1000.0,
    );
    e.snapshots = vec![0.2];
    e.profile_points = 41;
    let sim = simulate(&e).unwrap();
    let rate = statics::torque_rate_fixed(&w, eps).unwrap();
    let n = sim.time.len() - 1;
    let (t, m, f) = (sim.time[n], sim.torque[n], sim.force[0][n]);
    assert!(
        (m / (rate * v * t) - 1.0).abs() < 1e-3,
        "{m} vs {}",
        rate * v * t
    );
    assert!((f * d / m - 1.0).abs() < 1e-3, "lever arm: {f}·{d} vs {m}");
    assert_eq!(sim.events.len(), 1);
    let shape = QuasiStaticShape::fixed(eps);
    let p = &sim.profiles;
    assert_eq!(p.time, vec![0.2]);
    let y = v * 0.2;
    for (s, u) in p.s.iter().zip(&p.displacement[0]) {
        let expected = if *s >= eps {
            y * shape.value(*s)
        } else {
            y * (1.0 + shape.d1(eps) * (s - eps))
        };
        assert!(
            (u - expected).abs() < 2e-3 * y,
            "s = {s}: {u} vs {expected}"
        );
    }
    // The rotating whisker against a fixed object.
    let gamma = 0.01;
    let e = experiment(
        w,
        BaseMotion::Rotation {
            angle: 0.0,
            velocity: gamma,
            start: 0.0,
        },
        vec![indenter(d, 0.0, false)],
        0.2,
        1000.0,
    );
    let sim = simulate(&e).unwrap();
    let rate = statics::torque_rate_rotating(&w, eps).unwrap();
    let n = sim.time.len() - 1;
    assert!((sim.torque[n] / (rate * gamma * sim.time[n]) - 1.0).abs() < 1e-3);
}

/// Whisking against a fixed object: successive contacts, each followed by a release; the first
/// contact near the angle where the rigid whisker meets the object (inertia shifts it a little), the
/// force zero in air and non-negative in contact.
#[test]
fn whisking_against_an_object_touches_and_lets_go() {
    let w = Whisker::rat_c1();
    let wk = Whisking::paper();
    let phi_c = 0.5 * wk.amplitude;
    let e = experiment(
        w,
        BaseMotion::Whisking(wk),
        vec![Object::fixed_at_angle(0.026, phi_c)],
        0.2,
        20_000.0,
    );
    let sim = simulate(&e).unwrap();
    let ev = &sim.events;
    assert!(ev.len() >= 4, "{ev:?}");
    assert_eq!(ev[0].kind, EventKind::Contact);
    assert!(
        (ev[0].angle / phi_c - 1.0).abs() < 0.2,
        "first contact at {}",
        ev[0].angle
    );
    for pair in ev.windows(2) {
        assert_ne!(pair[0].kind, pair[1].kind, "events alternate");
        assert!(pair[1].time > pair[0].time);
    }
    // Contact intervals repeat at the whisking period.
    let onsets: Vec<f64> = ev
        .iter()
        .filter(|e| e.kind == EventKind::Contact && e.angle < 0.6 * wk.amplitude)
        .map(|e| e.time)
        .collect();
    assert!(onsets.len() >= 2);
    let period = 1.0 / wk.frequency;
    assert!(((onsets[onsets.len() - 1] - onsets[0]) / period).fract() < 0.05);
    assert!(
        sim.force[0]
            .iter()
            .all(|&f| f >= -1e-9 * max_abs(&sim.force[0]))
    );
}

/// With ζ = 0 the mechanical energy changes by the work of the base and of the objects (the power
/// integrated by the trapezoidal rule) and by the jumps at the events. Modes are kept below rate/40 so
/// that the power is resolved by the samples; checked to 1e-3 of the largest energy.
#[test]
fn energy_balance_at_zero_damping() {
    let w = Whisker::rat_c1().with_zeta(0.0).unwrap();
    let wk = Whisking::paper();
    let rate = 200_000.0;
    let mut e = experiment(
        w,
        BaseMotion::Whisking(wk),
        vec![Object {
            velocity: 0.02,
            stop: Some(-0.026 * 0.3 * wk.amplitude),
            ..Object::fixed_at_angle(0.026, 0.9 * wk.amplitude)
        }],
        0.12,
        rate,
    );
    e.model.max_frequency = Some(rate / 40.0);
    e.model.elements = 30;
    e.energy = true;
    let sim = simulate(&e).unwrap();
    assert!(sim.events.len() >= 2, "{:?}", sim.events);
    let dt = 1.0 / rate;
    let work: f64 = sim.power.windows(2).map(|p| 0.5 * (p[0] + p[1]) * dt).sum();
    let jumps: f64 = sim.events.iter().map(|e| e.energy_change).sum();
    let de = sim.energy[sim.energy.len() - 1] - sim.energy[0];
    let scale = max_abs(&sim.energy);
    assert!(
        (de - work - jumps).abs() < 1e-3 * scale,
        "ΔE {de:e}, work {work:e}, jumps {jumps:e}, scale {scale:e}"
    );
}

/// The time integration is exact: on the same event-check grid, the output rate changes nothing but
/// where the solution is sampled (same torque at common times, same event times).
#[test]
fn output_rate_does_not_change_the_solution() {
    let w = Whisker::rat_c1();
    let wk = Whisking::paper();
    let run = |rate: f64| {
        let mut e = experiment(
            w,
            BaseMotion::Whisking(wk),
            vec![Object::fixed_at_angle(0.0207, 0.4 * wk.amplitude)],
            0.1,
            rate,
        );
        e.model.max_frequency = Some(4000.0);
        e.model.elements = 40;
        e.model.event_step = Some(1.0 / 40_000.0);
        simulate(&e).unwrap()
    };
    let (a, b) = (run(10_000.0), run(40_000.0));
    assert_eq!(a.events.len(), b.events.len());
    for (x, y) in a.events.iter().zip(&b.events) {
        assert!((x.time - y.time).abs() < 1e-10, "{} vs {}", x.time, y.time);
    }
    let scale = max_abs(&a.torque);
    for (i, m) in a.torque.iter().enumerate() {
        assert!((m - b.torque[4 * i]).abs() < 1e-7 * scale, "sample {i}");
    }
}

/// Mesh refinement: the torque after a shock on the full whisker (the outer part included), with the
/// modes below 20 kHz, converges at a high order (quintic elements: modes as h⁶, eigenvalues as h⁸).
#[test]
fn converges_under_mesh_refinement() {
    let w = Whisker::artificial();
    let d = w.distance_from_contact(0.44);
    let run = |n: usize| {
        let mut e = experiment(
            w,
            BaseMotion::Fixed { angle: 0.0 },
            vec![indenter(d, 0.5, false)],
            0.002,
            20_000.0,
        );
        e.model.elements = n;
        e.model.max_frequency = Some(8000.0);
        simulate(&e).unwrap().torque
    };
    let runs: Vec<Vec<f64>> = [8, 16, 32, 64].iter().map(|&n| run(n)).collect();
    let diff = |a: &[f64], b: &[f64]| {
        a.iter()
            .zip(b)
            .map(|(x, y)| (x - y).abs())
            .fold(0.0, f64::max)
    };
    let e1 = diff(&runs[0], &runs[3]);
    let e2 = diff(&runs[1], &runs[3]);
    let e3 = diff(&runs[2], &runs[3]);
    assert!(
        e2 < e1 / 16.0 && e3 < e2 / 16.0,
        "errors {e1:e} {e2:e} {e3:e}"
    );
}

/// A tabulated φ(t) sampled from the sinusoid at 20 kHz gives the sinusoid's torque (the cubic Hermite
/// interpolation errs as h³ in φ̈).
#[test]
fn tabulated_base_motion_matches_the_program() {
    let w = Whisker::rat_c1();
    let wk = Whisking::paper();
    let time: Vec<f64> = (0..=2000).map(|i| i as f64 / 20_000.0).collect();
    let angle: Vec<f64> = time.iter().map(|&t| wk.angle(t)).collect();
    let mut a = experiment(w, BaseMotion::Whisking(wk), vec![], 0.1, 10_000.0);
    a.model.start = Start::Rest;
    let mut b = a.clone();
    b.base = BaseMotion::Table { time, angle };
    let (a, b) = (simulate(&a).unwrap(), simulate(&b).unwrap());
    let scale = max_abs(&a.torque);
    let err = a
        .torque
        .iter()
        .zip(&b.torque)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max);
    assert!(err < 2e-2 * scale, "{err:e} of {scale:e}");
}

#[test]
fn bad_input_names_the_parameter() {
    let w = Whisker::rat_c1();
    let base = BaseMotion::Fixed { angle: 0.0 };
    let name = |e: Experiment| match simulate(&e) {
        Err(Error::InvalidParameter { name, .. }) => name,
        other => panic!("expected an invalid parameter, got {other:?}"),
    };
    assert_eq!(
        name(experiment(w, base.clone(), vec![], -1.0, 1e3)),
        "duration"
    );
    assert_eq!(name(experiment(w, base.clone(), vec![], 1.0, 0.0)), "rate");
    let far = Object::fixed_at_angle(1.0, 0.0);
    assert_eq!(
        name(experiment(w, base.clone(), vec![far], 1.0, 1e3)),
        "object 1 distance"
    );
    let inside = Object {
        position: 0.001,
        ..Object::fixed_at_angle(0.02, 0.0)
    };
    assert_eq!(
        name(experiment(w, base.clone(), vec![inside], 1.0, 1e3)),
        "object 1 position"
    );
    let mut e = experiment(w, base, vec![], 1.0, 1e3);
    e.snapshots = vec![2.0];
    e.profile_points = 10;
    assert_eq!(name(e), "snapshot time 1");
}

/// A Young's modulus varying along the whisker (Quist et al. 2011), against the quasi-static solution
/// of (e s⁴U'')'' = 0 computed independently: the moment m(s) = e s⁴U'' is linear, zero at the pinned
/// contact ε, and U(ε) = ∫_ε^1 (s − ε)U''(s) ds = 1 fixes it: U''(1) = (1 − ε)/∫_ε^1 (s − ε)²/(e s⁴) ds
/// (Gauss–Legendre, 64 points). For e ≡ 1 this is Table 2's fixed rate.
#[test]
fn varying_modulus_changes_the_quasi_static_rate_as_the_beam_equation_says() {
    let w = Whisker::artificial();
    let eps = 0.44;
    let d = w.distance_from_contact(eps);
    let ratio = 0.4;
    let e = move |s: f64| ratio + (1.0 - ratio) * s;
    let (x, wt) = crate::numeric::quadrature::gauss_legendre(64);
    let integral: f64 = x
        .iter()
        .zip(&wt)
        .map(|(&xi, &wi)| {
            // The rule is on [−1, 1].
            let s = eps + 0.5 * (1.0 - eps) * (xi + 1.0);
            0.5 * wi * (1.0 - eps) * (s - eps).powi(2) / (e(s) * s.powi(4))
        })
        .sum();
    let d2u = (1.0 - eps) / integral;
    let v = 1e-4;
    let mut exp = experiment(
        w,
        BaseMotion::Fixed { angle: 0.0 },
        vec![indenter(d, v, false)],
        0.2,
        1000.0,
    );
    exp.model.modulus = Modulus::profile(e);
    let sim = simulate(&exp).unwrap();
    let n = sim.time.len() - 1;
    let expected = w.torque_per_d2u() * d2u * v * sim.time[n];
    assert!(
        (sim.torque[n] / expected - 1.0).abs() < 1e-3,
        "{} vs {expected}",
        sim.torque[n]
    );
    // And it differs from the uniform whisker's rate by much more than that.
    let uniform = statics::torque_rate_fixed(&w, eps).unwrap() * v * sim.time[n];
    assert!((sim.torque[n] / uniform - 1.0).abs() > 0.05);
}

/// The elastic follicle, against three limits: a very stiff one is the clamp; a very soft one turns
/// the whisker as a rigid rod on a torsional spring, f = √(k_f/I_base)/2π; and quasi-statically the
/// follicle's compliance adds in series with the whisker's, M/y = 1/(1/r + d/k_f) with r Table 2's
/// fixed rate (the moment balance M = F·d holds at the base).
#[test]
fn elastic_follicle_limits() {
    let w = Whisker::artificial();
    let eps = 0.44;
    let d = w.distance_from_contact(eps);
    let ei_l = w.bending_stiffness_base() / w.length();
    let push = |follicle: Option<Follicle>, release: bool| {
        let mut e = experiment(
            w,
            BaseMotion::Fixed { angle: 0.0 },
            vec![indenter(d, 1e-4, release)],
            0.2,
            1000.0,
        );
        e.model.follicle = follicle;
        simulate(&e).unwrap()
    };
    let clamped = push(None, false);
    let stiff = push(
        Some(Follicle {
            stiffness: 1e7 * ei_l,
            damping: 0.0,
        }),
        false,
    );
    let n = clamped.time.len() - 1;
    assert!((stiff.torque[n] / clamped.torque[n] - 1.0).abs() < 1e-4);
    // Series compliance.
    let kf = 0.5 * ei_l;
    let soft = push(
        Some(Follicle {
            stiffness: kf,
            damping: 0.0,
        }),
        false,
    );
    let r = statics::torque_rate_fixed(&w, eps).unwrap();
    let y = 1e-4 * soft.time[n];
    let expected = y / (1.0 / r + d / kf);
    assert!(
        (soft.torque[n] / expected - 1.0).abs() < 1e-3,
        "{} vs {expected}",
        soft.torque[n]
    );
    assert!((soft.force[0][n] * d / soft.torque[n] - 1.0).abs() < 1e-3);
    // A soft follicle: the lowest free mode is the rigid rod on the spring.
    let kf = 1e-4 * ei_l;
    let mesh = Mesh::graded(w.s_tip(), 100).unwrap();
    let asm = Assembly::new(&mesh, &Modulus::Uniform).unwrap();
    let select = ModeSelection {
        max_mu: f64::INFINITY,
        max_modes: 20,
    };
    let scale = w.length() / w.bending_stiffness_base();
    let units = system::FollicleUnits {
        stiffness: kf * scale,
        damping: 0.0,
    };
    let reduced = ReducedModel::new(&mesh, &asm, &[], select, Some(units)).unwrap();
    let free = ConstrainedSystem::new(&reduced, &[]).unwrap();
    let f0 = w.frequency_hz(free.mu[0]);
    let rod = (kf / w.rotational_inertia_base()).sqrt() / (2.0 * std::f64::consts::PI);
    assert!((f0 / rod - 1.0).abs() < 1e-3, "{f0} vs {rod}");
}

/// A prepared model runs other motions of the same whisker and objects exactly as a fresh run, and
/// refuses an experiment it was not prepared for.
#[test]
fn a_prepared_model_is_reused_and_checked() {
    let w = Whisker::rat_c1();
    let wk = Whisking::paper();
    let make = |angle: f64| {
        experiment(
            w,
            BaseMotion::Whisking(wk),
            vec![Object::fixed_at_angle(0.02, angle)],
            0.05,
            10_000.0,
        )
    };
    let prep = prepare(&make(0.05)).unwrap();
    let other = make(0.08);
    let a = simulate_prepared(&prep, &other).unwrap();
    let b = simulate(&other).unwrap();
    assert_eq!(a.torque, b.torque);
    assert_eq!(a.events.len(), b.events.len());
    let mut far = make(0.05);
    far.objects[0].distance = 0.03;
    assert!(simulate_prepared(&prep, &far).is_err());
    // Another modulus profile is another model (the key once ignored it).
    let mut stiffer = make(0.05);
    stiffer.model.modulus = crate::fem::Modulus::profile(|s| 1.0 + 0.5 * s);
    assert!(simulate_prepared(&prep, &stiffer).is_err());
    let prep_stiff = prepare(&stiffer).unwrap();
    let mut same_profile = make(0.08);
    same_profile.model.modulus = stiffer.model.modulus.clone();
    assert!(simulate_prepared(&prep_stiff, &same_profile).is_ok());
}

/// An event of `kind` on `object` at `time`, its other fields 0 (for the event-list tests).
fn event(kind: EventKind, object: usize, time: f64) -> Event {
    Event {
        kind,
        object,
        time,
        angle: 0.0,
        distance: 0.0,
        contact: 0.0,
        position: 0.0,
        energy_change: 0.0,
    }
}

/// Brief contacts counted by their definition: onset to the same object's next detachment, two
/// objects interleaved, one contact never let go.
#[test]
fn brief_contacts_are_those_let_go_within_the_duration() {
    let ev = event;
    use EventKind::{Contact, Detach};
    let events = [
        ev(Contact, 0, 1.0),
        ev(Contact, 1, 1.00001),
        ev(Detach, 0, 1.00002), // object 0: 20 µs, brief
        ev(Contact, 0, 1.5),
        ev(Detach, 1, 1.6),     // object 1: 0.6 s
        ev(Detach, 0, 1.50005), // object 0: 50 µs, brief at 80 µs, not at 40 µs
        ev(Contact, 1, 2.0),    // never let go
    ];
    assert_eq!(brief_contacts(&events, 80e-6), (2, 4));
    assert_eq!(brief_contacts(&events, 40e-6), (1, 4));
    assert_eq!(brief_contacts(&[], 1.0), (0, 0));
}

/// The chatter warning: at least 20 contacts, more than half of them shorter than two samples.
#[test]
fn chatter_is_warned_of_when_most_of_many_contacts_are_brief() {
    let ev = |kind, time| event(kind, 0, time);
    // `n` contacts of which `brief` last 30 µs and the others 1 ms, at 25 kHz (two samples: 80 µs).
    let run = |n: usize, brief: usize| -> Vec<Event> {
        (0..n)
            .flat_map(|i| {
                let t = i as f64 * 0.01;
                let d = if i < brief { 30e-6 } else { 1e-3 };
                [ev(EventKind::Contact, t), ev(EventKind::Detach, t + d)]
            })
            .collect()
    };
    let w = chatter_warning(&run(20, 11), 25e3).unwrap();
    assert!(
        w.starts_with("11 of the 20 contacts") && w.contains("spectral_radius"),
        "{w}"
    );
    assert!(chatter_warning(&run(20, 10), 25e3).is_none()); // half, not most
    assert!(chatter_warning(&run(19, 19), 25e3).is_none()); // too few to say
    // "Brief" is in samples: at 1.5 kHz two samples are 1.33 ms, and the 1 ms contacts are brief.
    assert!(chatter_warning(&run(20, 0), 25e3).is_none());
    assert!(chatter_warning(&run(20, 0), 1.5e3).is_some());
}
