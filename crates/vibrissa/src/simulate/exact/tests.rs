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
    let (b, l, rho) = (w.base_radius(), w.length(), w.density());
    Chain::new(
        &rod,
        move |s| rho * std::f64::consts::PI * (b * (1.0 - s / l)).powi(2),
        n,
    )
}

/// The O(n) sweep against a dense solve of the same matrix β′M(θ) + B, M_ij = h² nᵢ·n_j Σ_{k≥max} m_k.
#[test]
fn the_sweep_solves_the_dense_system() {
    let w = Whisker::rat_c1();
    let ch = chain(&w, 37, RestShape::Straight);
    let n = ch.n;
    let theta: Vec<f64> = (0..n).map(|i| 0.3 * (i as f64 * 0.7).sin() + 0.01 * i as f64).collect();
    let mut kin = Kinematics::new(n);
    kin.update(ch.h, &theta, &vec![0.0; n], &vec![0.0; n]);
    let beta = 3.7e8;
    let b = Tridiagonal {
        diag: (0..n).map(|i| ch.k[i] * (2.0 + 0.1 * (i as f64).cos())).collect(),
        off: (0..n).map(|i| -0.7 * ch.k[i]).collect(),
    };
    let r: Vec<f64> = (0..n).map(|i| ((i * 7 % 11) as f64 - 5.0) * 1e-6).collect();
    let mut x = vec![0.0; n];
    solve(&kin, &ch.mass, ch.h, beta, &b, &r, &mut SweepWork::new(n), &mut x);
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
        assert!((x[i] - dense[i]).abs() <= 1e-9 * scale, "{i}: {} vs {}", x[i], dense[i]);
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

/// At 1° of whisking against an object, the exact geometry is the paper's linear model: the base
/// torque agrees with the linear simulator's (modal, fixed s_c, plastic impacts) within 1 % of its
/// peak, over the whole run (free whisking, onset, contact, release).
#[test]
fn small_whisking_against_an_object_agrees_with_the_linear_simulator() {
    use crate::simulate::{Experiment, Object, simulate};
    let w = Whisker::rat_c1();
    let d = 0.4 * w.real_length();
    let exp = Experiment::new(
        w,
        whisking(1f64.to_radians(), 15.0),
        vec![Object::fixed_at_angle(d, 0.5f64.to_radians())],
        0.1,
        25_000.0,
    );
    let linear = simulate(&exp).unwrap();
    let ex = simulate(&exact(exp, ExactOptions::default())).unwrap();
    let peak = linear.torque.iter().fold(0.0_f64, |m, t| m.max(t.abs()));
    let worst = linear
        .torque
        .iter()
        .zip(&ex.torque)
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f64::max);
    eprintln!("peak {peak:e}, worst {worst:e}, ratio {}", worst / peak);
    for k in 0..25 {
        let r = k * 100..(k + 1) * 100;
        let e = r.clone().map(|i| (linear.torque[i] - ex.torque[i]).abs()).fold(0.0, f64::max);
        let m = r.clone().map(|i| linear.torque[i].abs()).fold(0.0, f64::max);
        eprintln!("{:.3} err {:.4} lin {:.4}", k as f64 * 0.004, e / peak, m / peak);
    }
    eprintln!("events lin {:?}\nexact {:?}", linear.events.iter().map(|e| (e.kind, e.time)).collect::<Vec<_>>(), ex.events.iter().map(|e| (e.kind, e.time)).collect::<Vec<_>>());
    assert!(worst <= 0.01 * peak, "worst {worst:e} of peak {peak:e}");
}

#[test]
#[ignore = "diagnostic"]
fn diag_variants() {
    use crate::simulate::{Experiment, Object, simulate};
    let w = Whisker::rat_c1();
    let d = 0.4 * w.real_length();
    let base = Experiment::new(
        w,
        whisking(1f64.to_radians(), 15.0),
        vec![Object::fixed_at_angle(d, 0.5f64.to_radians())],
        0.1,
        25_000.0,
    );
    let cmp = |a: &crate::simulate::Simulation, b: &crate::simulate::Simulation, label: &str| {
        let peak = a.torque.iter().fold(0.0_f64, |m, t| m.max(t.abs()));
        let on: Vec<f64> = (0..25).map(|k| (k*100..(k+1)*100).map(|i| (a.torque[i]-b.torque[i]).abs()).fold(0.0, f64::max)/peak).collect();
        eprintln!("{label}: {:.4?}", on);
    };
    let mut short = base.clone();
    short.duration = 0.0766;
    let r = simulate(&exact(short.clone(), ExactOptions { substeps: Some(8), ..Default::default() })).unwrap();
    eprintln!("events {:?}", r.events.iter().map(|e| (e.kind, e.time, e.contact)).collect::<Vec<_>>());
    let n = r.time.len();
    for i in (n - 60)..n { eprintln!("t {:.6} M {:e} F {:e}", r.time[i], r.torque[i], r.force[0][i]); }
    let lin = simulate(&base).unwrap();
    let mut l2 = base.clone();
    l2.model.elements = 200;
    let lin200 = simulate(&l2).unwrap();
    cmp(&lin, &lin200, "linear 100 vs 200 elements");
    let ex8 = simulate(&exact(base.clone(), ExactOptions { substeps: Some(8), ..Default::default() })).unwrap();
    let ex32 = simulate(&exact(base.clone(), ExactOptions { substeps: Some(32), ..Default::default() })).unwrap();
    cmp(&ex8, &ex32, "exact dt/8 vs dt/32");
    cmp(&lin, &ex32, "linear vs exact dt/32");
    cmp(&lin, &ex8, "linear vs exact dt/8");
    let ex8r = simulate(&exact(base.clone(), ExactOptions { substeps: Some(8), spectral_radius: 1.0, ..Default::default() })).unwrap();
    cmp(&lin, &ex8r, "linear vs exact dt/8 rho 1");
}
