//! Checks of the exact-geometry simulator against independent references.

use super::chain::{Chain, Kinematics, SweepWork, Tridiagonal, resolve, solve};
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

/// The O(n) sweep against a dense solve of the same matrix β′M(θ) + B, M_ij = h² nᵢ·n_j Σ_{k≥max} m_k,
/// and [`resolve`] (the sweep reused for another right-hand side) against the sweep.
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
    // A first right-hand side solved, then r by reusing its sweep: the same bits as a solve.
    let first: Vec<f64> = (0..n).map(|i| (i as f64 * 1.3).cos() * 1e-5).collect();
    let (mut work, mut x, mut reused) = (SweepWork::new(n), vec![0.0; n], vec![0.0; n]);
    solve(&kin, &ch.mass, ch.h, beta, &b, &first, &mut work, &mut x);
    resolve(&kin, ch.h, &b, &r, &mut work, &mut reused);
    solve(&kin, &ch.mass, ch.h, beta, &b, &r, &mut work, &mut x);
    for (a, b) in x.iter().zip(&reused) {
        assert_eq!(a.to_bits(), b.to_bits());
    }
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

/// With [`Kinematics::include_rates`], the sweep's matrix is the derivative of the inertial forces
/// h nᵢ·Σ_{k≥i} m_k a_k along the path dθ̇ = r dθ, dθ̈ = dθ/c_q (plus the geometric term
/// −h eᵢ·Fᵢ and springs B): checked by central differences of the node accelerations of
/// [`Kinematics::update`], at velocities where the centripetal terms matter (2γ dt θ̇ ≈ 2 %), and
/// [`resolve`] with the same bits as [`solve`] on the same matrix.
#[test]
fn the_sweep_with_rates_is_the_derivative_of_the_inertial_forces() {
    let w = Whisker::rat_c1();
    let ch = chain(&w, 29, RestShape::Straight);
    let (n, h) = (ch.n, ch.h);
    let theta0: Vec<f64> = (0..n).map(|i| 0.2 + 0.4 * (i as f64 * 0.3).sin()).collect();
    let omega0: Vec<f64> = (0..n).map(|i| 300.0 * (i as f64 * 0.5).cos()).collect();
    let alpha0: Vec<f64> = (0..n).map(|i| 2e5 * (i as f64 * 0.9).sin()).collect();
    // A generalized-α step of 40 µs at ρ∞ = 0.8: c_q = β dt²(1 − α_f)/(1 − α_m), r = γ/(β dt).
    let (dt, am, af) = (40e-6, 1.0 / 3.0, 4.0 / 9.0);
    let gamma = 0.5 + af - am;
    let beta = 0.25 * (gamma + 0.5) * (gamma + 0.5);
    let (cq, rate) = (
        beta * dt * dt * (1.0 - af) / (1.0 - am),
        gamma / (beta * dt),
    );
    // The inertial forces at θ0 + εv, θ̇ and θ̈ moved with it.
    let inertial = |v: &[f64], eps: f64| -> (Vec<f64>, Vec<f64>) {
        let th: Vec<f64> = (0..n).map(|i| theta0[i] + eps * v[i]).collect();
        let om: Vec<f64> = (0..n).map(|i| omega0[i] + eps * rate * v[i]).collect();
        let al: Vec<f64> = (0..n).map(|i| alpha0[i] + eps * v[i] / cq).collect();
        let mut kin = Kinematics::new(n);
        kin.update(h, &th, &om, &al);
        let (mut r, mut along) = (vec![0.0; n], vec![0.0; n]);
        let mut tail = [0.0; 2];
        for i in (0..n).rev() {
            tail[0] += ch.mass[i] * kin.acc[i][0];
            tail[1] += ch.mass[i] * kin.acc[i][1];
            r[i] = h * (-kin.sin[i] * tail[0] + kin.cos[i] * tail[1]);
            along[i] = kin.cos[i] * tail[0] + kin.sin[i] * tail[1];
        }
        (r, along)
    };
    let (_, along) = inertial(&vec![0.0; n], 0.0);
    // The joint springs K, and B = K − diag(h eᵢ·Fᵢ) as in Newton's matrix.
    let next = |i: usize| if i + 1 < n { ch.k[i + 1] } else { 0.0 };
    let springs = Tridiagonal {
        diag: (0..n).map(|i| ch.k[i] + next(i)).collect(),
        off: (0..n).map(|i| -next(i)).collect(),
    };
    let b = Tridiagonal {
        diag: (0..n).map(|i| springs.diag[i] - h * along[i]).collect(),
        off: springs.off.clone(),
    };
    let mut kin = Kinematics::new(n);
    kin.update(h, &theta0, &omega0, &alpha0);
    kin.include_rates(cq, rate, &omega0, &alpha0);
    let r: Vec<f64> = (0..n).map(|i| ((i * 5 % 7) as f64 - 3.0) * 1e-6).collect();
    let (mut work, mut x, mut reused) = (SweepWork::new(n), vec![0.0; n], vec![0.0; n]);
    solve(&kin, &ch.mass, h, 1.0 / cq, &b, &r, &mut work, &mut x);
    resolve(&kin, h, &b, &r, &mut work, &mut reused);
    for (a, b) in x.iter().zip(&reused) {
        assert_eq!(a.to_bits(), b.to_bits());
    }
    // J x by central differences of the inertial forces (which hold the derivative of the left nᵢ,
    // the geometric term), the springs' K x added: it must give back r.
    let scale = x.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
    let eps = 1e-4 / scale;
    let (plus, _) = inertial(&x, eps);
    let (minus, _) = inertial(&x, -eps);
    let rmax = r.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
    let mut worst = 0.0_f64;
    for i in 0..n {
        let mut jx = (plus[i] - minus[i]) / (2.0 * eps) + springs.diag[i] * x[i];
        if i > 0 {
            jx += springs.off[i - 1] * x[i - 1];
        }
        if i + 1 < n {
            jx += springs.off[i] * x[i + 1];
        }
        worst = worst.max((jx - r[i]).abs());
    }
    assert!(worst <= 1e-6 * rmax, "|Jx − r| = {worst:e}, |r| = {rmax:e}");
}

/// [`turned`] against sin_cos of the turned angle, over angles all around the circle and turns up
/// to the largest that the kinematics use (10⁻⁴ rad) and down to 10⁻¹⁵: within 3·10⁻¹⁶ (an ulp or
/// two of the values); and the kinematics' cos, sin after chains of small turns (and a fresh
/// sin_cos after each 8 turns in a row) against sin_cos.
#[test]
fn a_small_turn_of_cos_and_sin_is_their_value_at_the_turned_angle() {
    use super::chain::turned;
    let mut worst = 0.0_f64;
    for k in 0..400 {
        let theta = -7.0 + 14.0 * k as f64 / 399.0;
        let (s, c) = theta.sin_cos();
        for d in [1e-4, -1e-4, 3.7e-5, -2e-6, 1e-8, -5e-11, 1e-15] {
            // The turned angle as a float, and the turn that reaches it exactly (as in the
            // kinematics, where δ is the difference of two nearby angles: exact).
            let to = theta + d;
            let (st, ct) = turned(s, c, to - theta);
            let (se, ce) = to.sin_cos();
            worst = worst.max((st - se).abs()).max((ct - ce).abs());
        }
    }
    assert!(worst <= 3e-16, "{worst:e}");
    // Through the kinematics: 40 updates with changes below the limit, then one above it.
    let n = 5;
    let mut kin = Kinematics::new(n);
    let zero = vec![0.0; n];
    let mut theta: Vec<f64> = (0..n).map(|i| 0.3 + i as f64).collect();
    let mut drift = 0.0_f64;
    for step in 0..41 {
        let d = if step == 40 {
            0.01
        } else {
            9e-5 * (step as f64 * 0.7).sin()
        };
        for t in theta.iter_mut() {
            *t += d;
        }
        kin.update(1.0, &theta, &zero, &zero);
        for (i, t) in theta.iter().enumerate() {
            let (s, c) = t.sin_cos();
            drift = drift
                .max((kin.sin[i] - s).abs())
                .max((kin.cos[i] - c).abs());
        }
    }
    assert!(drift <= 2e-15, "{drift:e}");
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

/// 1° of whisking against an object at 40 % of the whisker's length, by both simulators (the
/// exact one with `elements` segments).
fn small_whisking(
    release: bool,
    elements: usize,
) -> (crate::simulate::Simulation, crate::simulate::Simulation) {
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
    let mut exp = exact(exp, opts);
    exp.model.elements = elements;
    (linear, simulate(&exp).unwrap())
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
    let (linear, ex) = small_whisking(false, 100);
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
/// from the bounces (4 ms after any onset of the linear run) the torque is within 1 % of the peak
/// with 200 segments (measured 0.48 %; 1.74 % with 100). What is left there is the ringing of the
/// pressed whisker after its last bounce (≈ 610 Hz), which both simulators carry with the same
/// amplitude but the chain at a frequency off by O(h²): the difference falls 3.6-fold from 100 to
/// 200 segments, while the linear simulator moves by ≤ 0.06 % from a 12.5 to a 100 kHz basis.
#[test]
fn small_whisking_with_bounces_follows_the_linear_simulator() {
    use crate::simulate::EventKind;
    let (linear, ex) = small_whisking(true, 200);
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
    // The target, 1 %.
    assert!(away < 0.01, "{away}");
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

/// A record of PyElastica's Cosserat rod (`scripts/cosserat/results/*.csv`, written by
/// `compare.py` and `record_csv.py`): rows of time (s), base angle (rad), base moment (N·m), the
/// tip's U, x, y (m).
fn pyelastica(text: &str) -> Vec<[f64; 6]> {
    text.lines()
        .filter(|l| !l.starts_with('#') && !l.starts_with("time_s"))
        .map(|l| {
            let v: Vec<f64> = l.split(',').map(|x| x.trim().parse().unwrap()).collect();
            [v[0], v[1], v[2], v[3], v[4], v[5]]
        })
        .collect()
}

/// The base pulse of the shared free-vibration case (`pulse_table()` of compare.py): a rotation of
/// 0.01 rad with a raised-cosine velocity over 4 ms, tabulated every 0.1 ms and held.
fn pulse_table() -> crate::simulate::BaseMotion {
    raised_cosine_table(0.01, 4e-3)
}

/// A base rotation by `p` (rad) with a raised-cosine velocity over `t_end` (s), as compare.py's
/// `raised_cosine` tabulates it: φ = p(t/T − sin(2πt/T)/2π) at 41 times over [0, T], then two rows
/// held at p (so that the interpolant's end slope is 0).
fn raised_cosine_table(p: f64, t_end: f64) -> crate::simulate::BaseMotion {
    let n = 40;
    let mut time: Vec<f64> = (0..=n).map(|i| t_end * i as f64 / n as f64).collect();
    let two_pi = 2.0 * std::f64::consts::PI;
    let mut angle: Vec<f64> = time
        .iter()
        .map(|&t| p * (t / t_end - (two_pi * t / t_end).sin() / two_pi))
        .collect();
    let dt = t_end / n as f64;
    time.extend([t_end + dt, t_end + 2.0 * dt]);
    angle.extend([p, p]);
    crate::simulate::BaseMotion::Table { time, angle }
}

/// The exact simulator on a shared case: rat C1 undamped, `elements` segments, 25 kHz, the tip's U
/// recorded at every row time of the reference.
fn shared_case(
    elements: usize,
    base: crate::simulate::BaseMotion,
    rest: RestShape,
    loads: Vec<PointLoad>,
    reference: &[[f64; 6]],
) -> crate::simulate::Simulation {
    use crate::simulate::{Experiment, Start, simulate};
    let w = Whisker::rat_c1().with_zeta(0.0).unwrap();
    let duration = reference.last().unwrap()[0];
    let mut exp = Experiment::new(w, base, Vec::new(), duration, 25_000.0);
    exp.model.start = Start::Rest;
    exp.model.elements = elements;
    exp.snapshots = reference.iter().map(|r| r[0]).collect();
    exp.profile_points = 2;
    exp.model.geometry = Geometry::Exact(ExactOptions {
        rest,
        loads,
        ..Default::default()
    });
    simulate(&exp).unwrap()
}

/// The largest |a − b| over the rows, as a fraction of the reference's largest |b|.
fn worst_relative(
    ours: impl Iterator<Item = f64>,
    theirs: impl Iterator<Item = f64> + Clone,
) -> f64 {
    let peak = theirs.clone().fold(0.0_f64, |m, x| m.max(x.abs()));
    ours.zip(theirs)
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f64::max)
        / peak
}

/// The shared record `name` of PyElastica and the exact simulator's run of the same case, at the
/// same resolution (`elements` elements and segments): how far its torque and its tip's U are
/// from the record's, at the record's rows.
fn against_pyelastica(
    elements: usize,
    name: &str,
    text: &str,
    base: crate::simulate::BaseMotion,
    rest: RestShape,
    loads: Vec<PointLoad>,
) -> (f64, f64) {
    let theirs = pyelastica(text);
    let sim = shared_case(elements, base, rest, loads, &theirs);
    let at = |t: f64| (t * 25_000.0).round() as usize;
    let torque = worst_relative(
        theirs.iter().map(|r| sim.torque[at(r[0])]),
        theirs.iter().map(|r| r[2]),
    );
    let tip = worst_relative(
        sim.profiles.displacement.iter().map(|u| u[0]),
        theirs.iter().map(|r| r[3]),
    );
    eprintln!(
        "{name}, {elements} elements, vs PyElastica: torque within {torque:.4}, tip U within {tip:.4} of the peak"
    );
    (torque, tip)
}

/// Against a Cosserat-rod code of the field (PyElastica 1.0.0, Gazzola et al. 2018, R. Soc. open
/// sci. 5:171628: shear and extension, rotary inertia, explicit 4 ns steps — a more general model
/// and another integrator): rat C1's free vibration after the base pulse, straight and with the
/// rest parabola a = 15 /m, undamped, the base moment and the tip's U every 0.2 ms for 30 ms, at
/// the same resolution (100 elements, and 200 for the straight whisker). The bound (2 % of the
/// peak) is set by the resolution, not by the models: each code's torque moves by more than that
/// from 100 to 200 elements
/// (docs/simulator.md, "Against a Cosserat-rod code"). The rest curvature alone moves the
/// straight whisker's torque by 30 % of its peak over these 30 ms, so the curved case checks it.
#[test]
fn free_vibration_is_the_cosserat_rods() {
    for (elements, name, text, rest) in [
        (
            100,
            "free",
            include_str!(concat!(
                env!("CARGO_MANIFEST_DIR"),
                "/../../scripts/cosserat/results/free-100.csv"
            )),
            RestShape::Straight,
        ),
        (
            200,
            "free",
            include_str!(concat!(
                env!("CARGO_MANIFEST_DIR"),
                "/../../scripts/cosserat/results/free-200.csv"
            )),
            RestShape::Straight,
        ),
        (
            100,
            "curved",
            include_str!(concat!(
                env!("CARGO_MANIFEST_DIR"),
                "/../../scripts/cosserat/results/curved-100.csv"
            )),
            RestShape::parabola(15.0).unwrap(),
        ),
    ] {
        let (torque, tip) =
            against_pyelastica(elements, name, text, pulse_table(), rest, Vec::new());
        assert!(torque < 0.02 && tip < 0.02, "{name}: {torque} {tip}");
    }
}

/// The large-amplitude push shared with PyElastica: the base fixed, a dead load of 20 µN normal to
/// the rest whisker at 0.8 of its length, rising over 20 ms and held; the tip moves by 18 mm
/// (about 40 % of the length). Torque and tip within 1 % of the peak (from 50 to 100 elements
/// vibrissa's torque moves by 0.1 % and PyElastica's by 0.26 % here: a smooth, mostly
/// quasi-static motion; measured 0.12 %).
#[test]
fn a_large_push_is_the_cosserat_rods() {
    let w = Whisker::rat_c1();
    let load = PointLoad {
        arc: 0.8 * w.real_length(),
        force: [0.0, 20e-6],
        ramp: 0.02,
    };
    let (torque, tip) = against_pyelastica(
        100,
        "push",
        include_str!(concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../../scripts/cosserat/results/push-100.csv"
        )),
        crate::simulate::BaseMotion::Fixed { angle: 0.0 },
        RestShape::Straight,
        vec![load],
    );
    assert!(torque < 0.01 && tip < 0.01, "{torque} {tip}");
}

/// A dead load's work is what the whisker gains: with the base fixed and ζ = 0 the mechanical
/// energy E(t) − E(0) equals the trapezoidal integral of the recorded power F·v of the push above,
/// within 10⁻⁴ of the largest energy (measured 4·10⁻⁶: the integrator's ρ∞ = 0.8 dissipates only
/// modes far above those that the slow push excites).
#[test]
fn a_dead_loads_work_is_the_whiskers_energy() {
    use crate::simulate::{BaseMotion, Experiment, Start, simulate};
    let w = Whisker::rat_c1().with_zeta(0.0).unwrap();
    let load = PointLoad {
        arc: 0.8 * w.real_length(),
        force: [0.0, 20e-6],
        ramp: 0.02,
    };
    let rate = 25_000.0;
    let mut exp = Experiment::new(w, BaseMotion::Fixed { angle: 0.0 }, Vec::new(), 0.03, rate);
    exp.model.start = Start::Rest;
    exp.energy = true;
    exp.model.geometry = Geometry::Exact(ExactOptions {
        loads: vec![load],
        ..Default::default()
    });
    let sim = simulate(&exp).unwrap();
    let (e, p) = (&sim.energy, &sim.power);
    let peak = e.iter().fold(0.0_f64, |m, x| m.max(x.abs()));
    let mut work = 0.0;
    let mut worst = 0.0_f64;
    for i in 1..e.len() {
        work += 0.5 * (p[i] + p[i - 1]) / rate;
        worst = worst.max((e[i] - e[0] - work).abs());
    }
    eprintln!(
        "dead load: energy balance within {:.2e} of the peak energy {peak:e} J",
        worst / peak
    );
    assert!(peak > 0.0 && worst < 1e-4 * peak, "{worst} {peak}");
}

/// The energy created over an undamped run (ζ = 0), as a fraction of its largest energy, and its
/// number of contacts. With nothing damped, the mechanical energy E(t) − E(0) equals the work done
/// on the whisker (the trapezoidal integral of the recorded power) plus the energy changes of the
/// plastic impacts (recorded at each onset, ≤ 0), less the integrator's numerical dissipation
/// (ρ∞ = 0.8, ≥ 0): so E(t) − E(0) − W(t) − Σ impacts ≤ 0 up to the trapezoidal rule's error. The
/// largest value over the samples.
fn energy_created(mut exp: crate::simulate::Experiment) -> (f64, usize) {
    use crate::simulate::{EventKind, simulate};
    exp.energy = true;
    let rate = exp.rate;
    let sim = simulate(&exact(exp, ExactOptions::default())).unwrap();
    let onsets: Vec<_> = sim
        .events
        .iter()
        .filter(|e| e.kind == EventKind::Contact)
        .collect();
    let (e, p) = (&sim.energy, &sim.power);
    let peak = e.iter().fold(0.0_f64, |m, x| m.max(x.abs()));
    assert!(peak > 0.0);
    let (mut work, mut worst) = (0.0, f64::NEG_INFINITY);
    for i in 1..e.len() {
        work += 0.5 * (p[i] + p[i - 1]) / rate;
        let t = sim.time[i];
        let impacts: f64 = onsets
            .iter()
            .filter(|o| o.time <= t)
            .map(|o| o.energy_change)
            .sum();
        worst = worst.max(e[i] - e[0] - work - impacts);
    }
    (worst / peak, onsets.len())
}

/// No energy is created through hard contacts, bounces and a slip-off, undamped (ζ = 0), within
/// 10⁻³ of the largest energy at every sample:
/// - rat C1 whisking 20° against a pole at 2.6 cm met at 10° (`examples/whisking-pole-exact.toml`,
///   100 segments, 25 kHz) over 0.25 s (174 contacts, measured −2.2·10⁻⁸; 1350 and −6·10⁻⁹ before
///   the Newton matrix held the centripetal terms: the undamped bounces are chaotic, and with
///   that round-off the run also stopped at 0.192 s until the step fell back to the mass matrix
///   alone, `Run::step`): before the energy check
///   and the onset gap of `runner.rs` this run stopped at 0.073 s, one step after a converged step
///   had raised the energy 10⁷-fold, and before a foot cycling between a node and the inside of its
///   own segment was locked (`LOCK_AFTER`), at 0.1999 s;
/// - whisking 30° against a pole at 70 % of the length met at φ_c = −18° (docs/simulator.md,
///   "Hard-pressed whiskers"; 40 segments, 50 kHz, 50 ms): the whisker bends by ~48°, snaps along
///   the pole, slips off past its tip and bounces back on it (this one conserved energy before too:
///   measured 4·10⁻⁶).
#[test]
fn undamped_contacts_and_slip_offs_create_no_energy() {
    use crate::simulate::{BaseMotion, Experiment, Object};
    let w = Whisker::rat_c1().with_zeta(0.0).unwrap();
    let twenty = Experiment::new(
        w,
        whisking(20f64.to_radians(), 15.0),
        vec![Object::fixed_at_angle(0.026, 10f64.to_radians())],
        0.25,
        25_000.0,
    );
    let slip = {
        let base = BaseMotion::Whisking(crate::dynamics::whisking::Whisking {
            amplitude: 30f64.to_radians(),
            frequency: 15.0,
            phase: -std::f64::consts::FRAC_PI_2,
        });
        let object = Object::fixed_at_angle(0.03422, -18f64.to_radians());
        let mut exp = Experiment::new(w, base, vec![object], 0.05, 50_000.0);
        exp.model.elements = 40;
        exp
    };
    for (name, exp, min_contacts) in [("20 deg", twenty, 10), ("30 deg slip-off", slip, 3)] {
        let (created, contacts) = energy_created(exp);
        eprintln!(
            "{name}, zeta = 0: energy created at most {created:.2e} of the peak ({contacts} contacts)"
        );
        assert!(contacts >= min_contacts, "{name}: {contacts} contacts");
        assert!(created < 1e-3, "{name}: {created}");
    }
}

/// The pole of the contact case shared with PyElastica (`compare.py contact`): fixed at
/// (32 mm, 0), on the rest whisker (at 0.69 of its length), ahead of it in protraction.
const CONTACT_POLE: [f64; 2] = [0.032, 0.0];

/// The base rotation of the contact case (`ramp_table()` of compare.py): 0.38 rad with a
/// raised-cosine velocity over 20 ms, tabulated every 0.5 ms, then two rows held.
fn contact_ramp() -> crate::simulate::BaseMotion {
    raised_cosine_table(0.38, 0.02)
}

/// A contact record of PyElastica: the six columns of [`pyelastica`], then the pole's force (N)
/// and the arc length of its foot on the centreline (m; NaN while the whisker is off the pole).
fn pyelastica_contact(text: &str) -> Vec<[f64; 8]> {
    text.lines()
        .filter(|l| !l.starts_with('#') && !l.starts_with("time_s"))
        .map(|l| {
            let v: Vec<f64> = l.split(',').map(|x| x.trim().parse().unwrap()).collect();
            std::array::from_fn(|i| v[i])
        })
        .collect()
}

/// The arc length from the base of the nearest point to `pole` on the exact simulator's chain,
/// rebuilt from a profile snapshot taken at its n + 1 nodes (U at s from the tip to the base,
/// straight rest whisker): in the base frame the node k is at y_k = −U, and the segment of length
/// h from node k − 1 to node k advances x by √(h² − Δy²) (inextensible, |θ − φ| < π/2).
fn foot_arc(u: &[f64], h: f64, phi: f64, pole: [f64; 2]) -> f64 {
    let n = u.len() - 1;
    let (s, c) = phi.sin_cos();
    let p = [c * pole[0] + s * pole[1], -s * pole[0] + c * pole[1]];
    let (mut x0, mut y0) = (0.0, -u[n]);
    let (mut best, mut arc) = (f64::INFINITY, f64::NAN);
    for k in 1..=n {
        let y1 = -u[n - k];
        let x1 = x0 + (h * h - (y1 - y0).powi(2)).sqrt();
        let (ex, ey) = (x1 - x0, y1 - y0);
        let t = (((p[0] - x0) * ex + (p[1] - y0) * ey) / (h * h)).clamp(0.0, 1.0);
        let d = (p[0] - x0 - t * ex).hypot(p[1] - y0 - t * ey);
        if d < best {
            (best, arc) = (d, (k as f64 - 1.0 + t) * h);
        }
        (x0, y0) = (x1, y1);
    }
    arc
}

/// The exact simulator on the contact case: rat C1 undamped, `elements` segments, 25 kHz, the
/// pole of [`CONTACT_POLE`], profiles at the chain's nodes at every row time of the reference.
fn contact_case(elements: usize, reference: &[[f64; 8]]) -> crate::simulate::Simulation {
    use crate::simulate::{Experiment, Side, Start, simulate};
    let w = Whisker::rat_c1().with_zeta(0.0).unwrap();
    let duration = reference.last().unwrap()[0];
    let mut exp = Experiment::new(w, contact_ramp(), Vec::new(), duration, 25_000.0);
    exp.model.start = Start::Rest;
    exp.model.elements = elements;
    exp.snapshots = reference.iter().map(|r| r[0]).collect();
    exp.profile_points = elements + 1;
    exp.model.geometry = Geometry::Exact(ExactOptions {
        poles: Some(vec![Pole::fixed(CONTACT_POLE, Side::Protraction)]),
        ..Default::default()
    });
    simulate(&exp).unwrap()
}

/// The centred means of `y` over windows of 2·half + 1 samples (the first and last `half` left out).
fn window_means(y: &[f64], half: usize) -> Vec<f64> {
    y.windows(2 * half + 1)
        .map(|w| w.iter().sum::<f64>() / w.len() as f64)
        .collect()
}

/// How far the exact simulator is from a contact record of PyElastica (every 40 µs), at the same
/// resolution: [0] the largest torque difference over the rows, [1] the same of the 1 ms means
/// (25 rows, centred), both as fractions of PyElastica's peak torque; from `settled` on, [2] the
/// largest difference of the 1 ms means of the contact force, as a fraction of PyElastica's
/// peak force, and [3] the largest difference of the foot's arc length, as a fraction of
/// PyElastica's slide along the pole (its largest arc less the pole's distance).
fn contact_against_pyelastica(elements: usize, name: &str, text: &str, settled: f64) -> [f64; 4] {
    let theirs = pyelastica_contact(text);
    let sim = contact_case(elements, &theirs);
    let at = |t: f64| (t * 25_000.0).round() as usize;
    let col = |k: usize| -> Vec<f64> { theirs.iter().map(|r| r[k]).collect() };
    let our_torque: Vec<f64> = theirs.iter().map(|r| sim.torque[at(r[0])]).collect();
    let torque = worst_relative(our_torque.iter().copied(), col(2).into_iter());
    let half = 12;
    let smooth = worst_relative(
        window_means(&our_torque, half).into_iter(),
        window_means(&col(2), half).into_iter(),
    );
    let first = theirs.iter().position(|r| r[0] >= settled).unwrap();
    let our_force: Vec<f64> = theirs[first..]
        .iter()
        .map(|r| sim.force[0][at(r[0])])
        .collect();
    let force = worst_relative(
        window_means(&our_force, half).into_iter(),
        window_means(&col(6)[first..], half).into_iter(),
    );
    let h = Whisker::rat_c1().real_length() / elements as f64;
    let d = CONTACT_POLE[0].hypot(CONTACT_POLE[1]);
    let slide = col(7)[first..].iter().map(|a| a - d).fold(0.0, f64::max);
    let arc = (first..theirs.len())
        .map(|i| {
            let ours = foot_arc(
                &sim.profiles.displacement[i],
                h,
                sim.angle[at(theirs[i][0])],
                CONTACT_POLE,
            );
            (ours - theirs[i][7]).abs()
        })
        .fold(0.0, f64::max)
        / slide;
    eprintln!(
        "contact, {elements} elements, vs PyElastica {name}: torque within {torque:.4} of the peak (1 ms \
         means {smooth:.4}); from {settled} s: 1 ms means of the force within {force:.4} of the \
         peak, foot within {arc:.4} of the slide {slide:e} m"
    );
    [torque, smooth, force, arc]
}

/// The contact case shared with PyElastica (`compare.py contact`, docs/simulator.md): rat C1
/// undamped, the base turned by 0.38 rad (raised-cosine velocity over 20 ms) and held for 10 ms,
/// against a fixed frictionless pole on the rest whisker at 32 mm. The whisker leaves the pole for
/// a few milliseconds (its distal part lags behind the base), meets it again gently at 5.4 ms and
/// slides along it by up to 2.1 mm toward the tip, at a deflection of 0.38 rad — at the largest base
/// moment of the quasi-static path, where the linear model is far off. PyElastica's pole is a
/// penalty on the centreline (k = 50 N/m, a normal damping 2·10⁻⁴ N·s/m), vibrissa's a constraint
/// with plastic onsets. At equal resolution, every 40 µs (measured at 50 / 100 elements):
/// - the base moment, within 2.5 % / 2.6 % of the peak (bound 4 %): the difference is all at
///   1–4 kHz, the ripple of the contact sliding over the chains' nodes and ringing after the
///   onsets, which the plastic constraint and the damped penalty excite and dissipate differently;
/// - its 1 ms means (25 samples), within 0.88 % / 0.38 % (bounds 1.5 % / 1 %);
/// - from 7 ms on (after the second onset), the 1 ms means of the contact force within
///   1.3 % / 1.0 % of the peak force (bounds 2.5 % / 2 %), and the foot's arc length within
///   0.88 % / 0.28 % of the 2.1 mm slide (bounds 2 % / 1 %; 19 µm / 6 µm).
///
/// The penalty's k: PyElastica's record at k = 200 N/m (100 elements) is held to the 100-element
/// bounds too (measured 2.6 %, 0.41 %, 1.6 %, 0.30 %); from k = 50 to 200 its torque moves by
/// 1.8 % of the peak sample by sample (the penalty's ringing) and 0.14 % in 1 ms means, its
/// force's 1 ms means by 1.8 % (that ringing, √(k/m_node)/2π ≈ 30–60 kHz by estimate, above
/// the record's 12.5 kHz Nyquist frequency, aliased into them), its foot by 0.6 µm.
#[test]
fn a_pressed_sliding_contact_is_the_cosserat_rods() {
    for (elements, name, text, bounds) in [
        (
            50,
            "contact-50",
            include_str!(concat!(
                env!("CARGO_MANIFEST_DIR"),
                "/../../scripts/cosserat/results/contact-50.csv"
            )),
            [0.04, 0.015, 0.025, 0.02],
        ),
        (
            100,
            "contact-100",
            include_str!(concat!(
                env!("CARGO_MANIFEST_DIR"),
                "/../../scripts/cosserat/results/contact-100.csv"
            )),
            [0.04, 0.01, 0.02, 0.01],
        ),
        (
            100,
            "contact-100-k200",
            include_str!(concat!(
                env!("CARGO_MANIFEST_DIR"),
                "/../../scripts/cosserat/results/contact-100-k200.csv"
            )),
            [0.04, 0.01, 0.02, 0.01],
        ),
    ] {
        let found = contact_against_pyelastica(elements, name, text, 7e-3);
        assert!(
            found.iter().zip(bounds).all(|(f, b)| *f < b),
            "{name}: {found:?}"
        );
    }
}

/// The trapezoidal mean of `y` over the rows of times `t` from `from` on.
fn mean_from(t: &[f64], y: &[f64], from: f64) -> f64 {
    let (mut area, mut span) = (0.0, 0.0);
    for i in 1..t.len() {
        if t[i - 1] >= from - 1e-12 {
            area += 0.5 * (y[i] + y[i - 1]) * (t[i] - t[i - 1]);
            span += t[i] - t[i - 1];
        }
    }
    area / span
}

/// The held state of the contact case against a third, independent reference: the quasi-static
/// elastica ([`Rod::rotation`], a boundary-value solver) at the held base angle of 0.38 rad.
/// Undamped, both dynamic codes oscillate about it through the 10 ms hold (the torque by up to a
/// quarter, in about half a period of the pressed whisker's slowest motion), so the means over
/// the hold are not the equilibrium: measured +3.46 % (vibrissa) and +3.54 % (PyElastica) of the
/// elastica's torque, −1.96 % and −2.18 % of the slide for the foot's arc; but they are the same
/// in both (within 0.08 % and 0.22 % of the slide: bounded by 0.5 % and 1 %). And the exact simulator with the
/// whisker damped (ζ = 0.1) and the base held for 200 ms settles on the elastica: torque within
/// 2·10⁻³ (measured 4.6·10⁻⁴, the chain's h² error at 100 segments) and the foot within 2 % of
/// the slide.
#[test]
fn the_held_sliding_contact_is_the_quasi_static_elastica() {
    use crate::elastica::ElasticaOptions;
    let w = Whisker::rat_c1();
    let rod = Rod::whisker(&w, Modulus::Uniform, RestShape::Straight).unwrap();
    let path = rod
        .rotation(CONTACT_POLE, &[0.38], &ElasticaOptions::default())
        .unwrap();
    let pose = &path.poses[0];
    let contact = pose.contact.unwrap();
    let slide = contact.arc - CONTACT_POLE[0];
    let h = w.real_length() / 100.0;
    let theirs = pyelastica_contact(include_str!(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../scripts/cosserat/results/contact-100.csv"
    )));
    let sim = contact_case(100, &theirs);
    let at = |t: f64| (t * 25_000.0).round() as usize;
    let t: Vec<f64> = theirs.iter().map(|r| r[0]).collect();
    let our_torque: Vec<f64> = t.iter().map(|&x| sim.torque[at(x)]).collect();
    let our_arc: Vec<f64> = (0..t.len())
        .map(|i| {
            foot_arc(
                &sim.profiles.displacement[i],
                h,
                sim.angle[at(t[i])],
                CONTACT_POLE,
            )
        })
        .collect();
    let their_torque: Vec<f64> = theirs.iter().map(|r| r[2]).collect();
    let their_arc: Vec<f64> = theirs.iter().map(|r| r[7]).collect();
    let hold = 0.02;
    let m = [
        mean_from(&t, &our_torque, hold) / pose.torque - 1.0,
        mean_from(&t, &their_torque, hold) / pose.torque - 1.0,
    ];
    let a = [
        (mean_from(&t, &our_arc, hold) - contact.arc) / slide,
        (mean_from(&t, &their_arc, hold) - contact.arc) / slide,
    ];
    eprintln!(
        "held contact vs the elastica (M {:e} N·m, arc {:e} m, slide {slide:e} m), means over the \
         hold: torque vibrissa {:+.4}, PyElastica {:+.4}; arc vibrissa {:+.4}, PyElastica {:+.4} \
         of the slide",
        pose.torque, contact.arc, m[0], m[1], a[0], a[1]
    );
    assert!(
        (m[0] - m[1]).abs() < 0.005 && (a[0] - a[1]).abs() < 0.01,
        "{m:?} {a:?}"
    );
    // Damped and held: the end state.
    use crate::simulate::{Experiment, Side, Start, simulate};
    let end = 0.2;
    let mut exp = Experiment::new(
        w.with_zeta(0.1).unwrap(),
        contact_ramp(),
        Vec::new(),
        end,
        25_000.0,
    );
    exp.model.start = Start::Rest;
    exp.snapshots = vec![end];
    exp.profile_points = 101;
    exp.model.geometry = Geometry::Exact(ExactOptions {
        poles: Some(vec![Pole::fixed(CONTACT_POLE, Side::Protraction)]),
        ..Default::default()
    });
    let damped = simulate(&exp).unwrap();
    let torque = damped.torque.last().unwrap() / pose.torque - 1.0;
    let arc =
        (foot_arc(&damped.profiles.displacement[0], h, 0.38, CONTACT_POLE) - contact.arc) / slide;
    eprintln!("damped, after {end} s: torque {torque:+.2e}, foot {arc:+.2e} of the slide");
    assert!(torque.abs() < 2e-3 && arc.abs() < 0.02, "{torque} {arc}");
}
