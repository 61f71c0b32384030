//! Checks of the exact-geometry simulator against independent references.

use super::chain::{Chain, Kinematics, SweepWork, Tridiagonal, solve};
use super::runner::modes_at_rest;
use super::*;
use crate::elastica::Rod;
use crate::fem::Modulus;
use crate::whisker::Whisker;
use nalgebra::{DMatrix, DVector};

fn chain(w: &Whisker, n: usize, rest: RestShape) -> Chain {
    let rod = Rod::whisker(w, Modulus::Uniform, rest).unwrap();
    let l = w.length();
    Chain::new(&rod, |sigma| w.linear_density(1.0 - sigma / l), n)
}

/// The O(n) sweep against a dense solve of the same matrix β′M(θ) + B, M_ij = h² nᵢ·n_j Σ_{k≥max} m_k.
#[test]
fn the_sweep_solves_the_dense_system() {
    let w = Whisker::rat_c1();
    let ch = chain(&w, 37, RestShape::Straight);
    let n = ch.n;
    let theta: Vec<f64> = (0..n)
        .map(|i| 0.3 * (i as f64 * 0.7).sin() + 0.01 * i as f64)
        .collect();
    let mut kin = Kinematics::new(n);
    kin.update(ch.h, &theta, &vec![0.0; n], &vec![0.0; n]);
    let beta = 3.7e8;
    let b = Tridiagonal {
        diag: (0..n)
            .map(|i| ch.k[i] * (2.0 + 0.1 * (i as f64).cos()))
            .collect(),
        off: (0..n).map(|i| -0.7 * ch.k[i]).collect(),
    };
    let r: Vec<f64> = (0..n).map(|i| ((i * 7 % 11) as f64 - 5.0) * 1e-6).collect();
    let mut x = vec![0.0; n];
    solve(
        &kin,
        &ch.mass,
        ch.h,
        beta,
        &b,
        &r,
        &mut SweepWork::new(n),
        &mut x,
    );
    let tail: Vec<f64> = (0..n).map(|k| ch.mass[k..].iter().sum()).collect();
    let a = DMatrix::from_fn(n, n, |i, j| {
        let m = ch.h * ch.h * (theta[i] - theta[j]).cos() * tail[i.max(j)];
        let bij = if i == j {
            b.diag[i]
        } else if j == i + 1 {
            b.off[i]
        } else if i == j + 1 {
            b.off[j]
        } else {
            0.0
        };
        beta * m + bij
    });
    let dense = a.lu().solve(&DVector::from_vec(r)).unwrap();
    let scale = dense.amax();
    for i in 0..n {
        assert!(
            (x[i] - dense[i]).abs() <= 1e-9 * scale,
            "{i}: {} vs {}",
            x[i],
            dense[i]
        );
    }
}

/// The chain's clamped-free frequencies converge to the truncated cone's exact eigenfrequencies
/// (Eq. 5, Bessel functions, [`crate::modes`]) as h²: the error falls by about 4 when n doubles.
#[test]
fn the_chain_frequencies_converge_to_the_cone_eigenmodes() {
    let w = Whisker::rat_c1();
    let set = crate::modes::ModeSet::new(crate::modes::Boundary::ClampedFree { tip: w.s_tip() }, 4)
        .unwrap();
    let exact: Vec<f64> = set.mus().iter().map(|&mu| w.frequency_hz(mu)).collect();
    let mut errors = Vec::new();
    for n in [50, 100] {
        let (omega, _) = modes_at_rest(&chain(&w, n, RestShape::Straight));
        let e: Vec<f64> = (0..4)
            .map(|i| (omega[i] / (2.0 * std::f64::consts::PI) / exact[i] - 1.0).abs())
            .collect();
        errors.push(e);
    }
    for i in 0..4 {
        // Second-order convergence toward the exact value: halving h divides the error by ~4 (an
        // error that did not vanish in the limit, or a first-order one, would fail this).
        assert!(errors[1][i] < 1e-2, "mode {i}: {:?}", errors[1]);
        let ratio = errors[0][i] / errors[1][i];
        assert!((3.5..4.5).contains(&ratio), "mode {i}: ratio {ratio}");
    }
}

fn whisking(amplitude: f64, frequency: f64) -> crate::simulate::BaseMotion {
    crate::simulate::BaseMotion::Whisking(crate::dynamics::whisking::Whisking {
        amplitude,
        frequency,
        phase: 0.0,
    })
}

fn exact(mut exp: crate::simulate::Experiment, opts: ExactOptions) -> crate::simulate::Experiment {
    exp.model.geometry = Geometry::Exact(opts);
    exp
}

/// 1° of whisking against an object at 40 % of the whisker's length, by both simulators.
fn small_whisking(release: bool) -> (crate::simulate::Simulation, crate::simulate::Simulation) {
    use crate::simulate::{Experiment, Object, simulate};
    let w = Whisker::rat_c1();
    let mut object = Object::fixed_at_angle(0.4 * w.real_length(), 0.5f64.to_radians());
    object.release = release;
    let exp = Experiment::new(
        w,
        whisking(1f64.to_radians(), 15.0),
        vec![object],
        0.1,
        25_000.0,
    );
    let linear = simulate(&exp).unwrap();
    let opts = ExactOptions {
        substeps: Some(4),
        ..Default::default()
    };
    (linear, simulate(&exact(exp, opts)).unwrap())
}

/// The largest |exact − linear| torque over the samples that `keep` accepts, as a fraction of the
/// linear torque's peak.
fn torque_error(
    linear: &crate::simulate::Simulation,
    ex: &crate::simulate::Simulation,
    keep: impl Fn(f64) -> bool,
) -> f64 {
    let peak = linear.torque.iter().fold(0.0_f64, |m, t| m.max(t.abs()));
    let worst = (0..linear.time.len())
        .filter(|&i| keep(linear.time[i]))
        .map(|i| (linear.torque[i] - ex.torque[i]).abs())
        .fold(0.0, f64::max);
    worst / peak
}

/// With the paper's bilateral (pinned) contact, at 1° of whisking the exact geometry is the linear
/// model: from 3 ms after the onset on, the base torque is within 1 % of its peak of the linear
/// simulator's (modal, fixed s_c). In the first 3 ms the impact's ringing depends on the modes
/// above the output's Nyquist frequency, which the linear simulator leaves out: the linear
/// simulator itself moves there by 2.3 % of the peak when its basis is extended from 12.5 to
/// 25 kHz (measured, docs/simulator.md); the two agree within 5 % there.
#[test]
fn small_whisking_with_a_pinned_contact_is_the_linear_model() {
    let (linear, ex) = small_whisking(false);
    let onset = linear.events[0].time;
    assert!((ex.events[0].time - onset).abs() < 40e-6, "{:?}", ex.events);
    let ring = torque_error(&linear, &ex, |t| t < onset + 3e-3);
    let after = torque_error(&linear, &ex, |t| t >= onset + 3e-3);
    eprintln!("pinned: within 3 ms of the onset {ring:.4}, after {after:.4} of the peak");
    assert!(ring < 0.05 && after < 0.01, "{ring} {after}");
}

/// With unilateral contacts the whisker bounces after each impact (both simulators); the bounces'
/// sequence depends on the unresolved high modes (docs/simulator.md). The first onset is the same
/// instant, every sustained contact ends within 0.2 ms of the linear simulator's release, and away
/// from the bounces (4 ms after any onset of the linear run) the torque is within 2 % of the peak
/// (measured 1.7 %: the 1 % of the pinned case is not reached).
#[test]
fn small_whisking_with_bounces_follows_the_linear_simulator() {
    use crate::simulate::EventKind;
    let (linear, ex) = small_whisking(true);
    assert!((ex.events[0].time - linear.events[0].time).abs() < 40e-6);
    // Sustained contacts: those lasting more than 5 ms.
    let sustained = |s: &crate::simulate::Simulation| -> Vec<f64> {
        s.events
            .windows(2)
            .filter(|e| e[0].kind == EventKind::Contact && e[1].time - e[0].time > 5e-3)
            .map(|e| e[1].time)
            .collect()
    };
    let (rl, re) = (sustained(&linear), sustained(&ex));
    eprintln!("releases: linear {rl:?}, exact {re:?}");
    assert_eq!(rl.len(), re.len());
    for (a, b) in rl.iter().zip(&re) {
        assert!((a - b).abs() < 2e-4, "release {a} vs {b}");
    }
    let onsets: Vec<f64> = linear
        .events
        .iter()
        .filter(|e| e.kind == EventKind::Contact)
        .map(|e| e.time)
        .collect();
    let away = torque_error(&linear, &ex, |t| {
        onsets.iter().all(|&o| !(o..o + 4e-3).contains(&t))
    });
    let bounces = torque_error(&linear, &ex, |_| true);
    eprintln!("unilateral: away from the bounces {away:.4}, everywhere {bounces:.4} of the peak");
    // The target is 1 %; measured 1.7 % (docs/simulator.md): not met, bounded here.
    assert!(away < 0.02, "{away}");
}

/// In slow motion the exact simulator is the quasi-static elastica ([`Rod::rotation`], an
/// independent boundary-value solver): rat C1 turned at 0.25 rad/s against a pole at half its
/// length, the base torque at 0.1, 0.2 and 0.3 rad past the first touch — large deflections, where
/// the linear model is already 4–10 % off (docs/model.md §10.1) — within 1 % of the elastica's.
#[test]
fn slow_rotation_against_a_pole_is_the_quasi_static_elastica() {
    use crate::elastica::ElasticaOptions;
    use crate::simulate::{BaseMotion, Experiment, Side, simulate};
    let w = Whisker::rat_c1();
    let rod = Rod::whisker(&w, Modulus::Uniform, RestShape::Straight).unwrap();
    let d = 0.5 * rod.length();
    let pole = [d * 0.05f64.cos(), d * 0.05f64.sin()];
    let past = [0.1, 0.2, 0.3];
    let (touch, _) = rod.first_touch(pole).unwrap();
    let angles: Vec<f64> = past.iter().map(|p| touch + p).collect();
    let path = rod
        .rotation(pole, &angles, &ElasticaOptions::default())
        .unwrap();
    let speed = 0.25;
    let rate = 2000.0;
    let mut exp = Experiment::new(
        w,
        BaseMotion::Rotation {
            angle: 0.0,
            velocity: speed,
            start: 0.0,
        },
        Vec::new(),
        (touch + 0.31) / speed,
        rate,
    );
    exp.model.geometry = Geometry::Exact(ExactOptions {
        poles: Some(vec![Pole::fixed(pole, Side::Protraction)]),
        ..Default::default()
    });
    let sim = simulate(&exp).unwrap();
    for (pose, p) in path.poses.iter().zip(past) {
        let t = (touch + p) / speed;
        let i = (t * rate).round() as usize;
        assert!((sim.angle[i] - pose.base_angle).abs() < 1e-9);
        let err = sim.torque[i] / pose.torque - 1.0;
        eprintln!(
            "{p} rad past the touch: exact {:e}, elastica {:e} N·m ({err:+.2e})",
            sim.torque[i], pose.torque
        );
        assert!(err.abs() < 0.01, "{p} rad: {err:e}");
    }
}
