use super::*;
use crate::Whisker;
use crate::detect::{Contact, Crossing, detection_time};
use crate::dynamics::contact::{InitialState, ObjectPlacement, WhiskingContact};
use crate::dynamics::whisking::{FreeWhisking, Whisking};
use crate::numeric::grid::linspace;
use crate::signal::FilterSpec;

fn coarse() -> MapConfig {
    MapConfig {
        n_free: 8,
        n_pinned: 8,
        rate: 25e3,
        ..MapConfig::paper()
    }
}

#[test]
fn thresholds_match_the_closed_form_sigma_w() {
    let w = Whisker::rat_c1();
    let m = DetectionMap::new(&w, coarse()).unwrap();
    let fw = FreeWhisking::new(&w, Whisking::paper(), 8).unwrap();
    // Whole cycles of 1666.67 samples are rounded to whole samples: ~1e-4 relative.
    assert!((m.sigma_w() / fw.sigma_w() - 1.0).abs() < 1e-3);
    // The first-order band-pass passes 15 Hz at |H| ≈ 0.18 (80 Hz low cut-off).
    let r = m.sigma_filtered() / m.sigma_w();
    assert!(r > 0.1 && r < 0.3, "{r}");
}

#[test]
fn moving_the_object_is_building_anew() {
    let w = Whisker::rat_c1();
    let wk = Whisking::paper();
    let mut a =
        WhiskingContact::new(&w, wk, 0.5, 0.0, ObjectPlacement::SteadyContact, 8, 8).unwrap();
    a.set_contact_angle(0.1, ObjectPlacement::SteadyContact)
        .unwrap();
    let b = WhiskingContact::new(&w, wk, 0.5, 0.1, ObjectPlacement::SteadyContact, 8, 8).unwrap();
    let t = b.next_rigid_contact_time(0.0) - 1e-3;
    let ra = a.run(t, InitialState::Steady, 0.01, 20e3).unwrap();
    let rb = b.run(t, InitialState::Steady, 0.01, 20e3).unwrap();
    assert_eq!(ra.torque, rb.torque);
    assert_eq!(ra.events, rb.events);
    assert!(
        a.set_contact_angle(1.0, ObjectPlacement::SteadyContact)
            .is_err()
    );
}

#[test]
fn the_probe_gives_the_full_run_result() {
    // A cell detected late by the total torque (beyond the probe) and an undetected one.
    let w = Whisker::rat_c1();
    let m = DetectionMap::new(&w, coarse()).unwrap();
    for (eps, r) in [(0.3, 0.0), (0.5, 0.9), (0.8, -0.6)] {
        let cell = Cell {
            contact: eps,
            phase: r,
            index: 0,
        };
        let got = m.cell(cell).unwrap();
        // Reference: one run to the end of the contact, searched by detect::detection_time.
        let e = WhiskingContact::new(
            &w,
            Whisking::paper(),
            eps,
            r * Whisking::paper().amplitude,
            ObjectPlacement::SteadyContact,
            8,
            8,
        )
        .unwrap();
        let fs = 25e3;
        let t_e = e.next_rigid_contact_time(0.0) - 0.5 / fs;
        let run = e.run(t_e, InitialState::Steady, 0.07, fs).unwrap();
        let on = run.events[0].time;
        let end = run.events.get(1).map(|e| e.time);
        let n_pre = (m.warm_up() as f64 * fs / 15.0).ceil() as usize;
        let mut trace: Vec<f64> = (0..n_pre)
            .map(|j| m.steady_torque(t_e - (n_pre - j) as f64 / fs))
            .collect();
        trace.extend_from_slice(&run.torque);
        let filt = FilterSpec::default().apply(&trace, fs).unwrap();
        let c = Contact {
            onset_s: on,
            end_s: end,
        };
        let tt = detection_time(
            &trace[n_pre..],
            fs,
            t_e,
            c,
            3.0 * m.sigma_w(),
            Crossing::Signed,
            None,
        )
        .unwrap();
        let tf = detection_time(
            &filt[n_pre..],
            fs,
            t_e,
            c,
            3.0 * m.sigma_filtered(),
            Crossing::Signed,
            None,
        )
        .unwrap();
        assert_eq!((got.tau_total_s, got.tau_filtered_s), (tt, tf), "{eps} {r}");
    }
}

#[test]
fn same_results_with_one_and_two_threads_and_with_noise() {
    let w = Whisker::rat_c1();
    let grid = Grid {
        contacts: linspace(0.3, 0.8, 3),
        phases: linspace(-0.8, 0.8, 3),
    };
    let cells = grid.cells();
    let cfg = MapConfig {
        noise_rms: 2e-8,
        seed: 7,
        ..coarse()
    };
    let m = DetectionMap::new(&w, cfg).unwrap();
    let on = |n: usize| {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(n)
            .build()
            .unwrap();
        pool.install(|| m.compute(&cells, &|_| ()).unwrap())
    };
    let (a, b) = (on(1), on(2));
    let bits = |v: &[CellResult]| {
        v.iter()
            .map(|r| {
                (
                    r.tau_total_s.map(f64::to_bits),
                    r.tau_filtered_s.map(f64::to_bits),
                )
            })
            .collect::<Vec<_>>()
    };
    assert_eq!(bits(&a), bits(&b));
    // A cell's result does not depend on which other cells are computed with it (shards).
    let alone = m.cell(cells[4]).unwrap();
    assert_eq!(alone, a[4]);
    // Noise raises the thresholds: σ_w² ≈ σ_w,clean² + noise².
    let clean = DetectionMap::new(&w, coarse()).unwrap();
    let expect = (clean.sigma_w().powi(2) + 4e-16).sqrt();
    assert!((m.sigma_w() / expect - 1.0).abs() < 0.05, "{}", m.sigma_w());
}

#[test]
fn a_cell_trace_is_free_whisking_then_the_contact_and_gives_the_cell_result() {
    let w = Whisker::rat_c1();
    let m = DetectionMap::new(&w, coarse()).unwrap();
    let fs = 25e3;
    // Near the end of the protraction (Fig. 9, contact 1) and early in it (contact 2).
    for (phase, after) in [(0.8, 0.03), (-0.5, 0.06)] {
        let cell = Cell {
            contact: 0.45,
            phase,
            index: 0,
        };
        let tr = m.trace(cell, after).unwrap();
        assert_eq!(tr.result, m.cell(cell).unwrap());
        assert_eq!(tr.time.len(), tr.torque.len());
        assert!((tr.time[1] - tr.time[0] - 1.0 / fs).abs() < 1e-12);
        // Before the onset: Eq. 11's steady torque, evaluated directly (not through c₁, c₂).
        let fw = FreeWhisking::new(&w, Whisking::paper(), 8).unwrap();
        let amp = fw.steady_amplitude();
        for (t, x) in tr.time.iter().zip(&tr.torque).step_by(37) {
            if *t < tr.onset_s - 1e-3 {
                assert!((x - fw.torque_steady(*t)).abs() < 1e-9 * amp, "t = {t}");
            }
        }
        // The contact ends when φ falls back to φ_c: (π − 2 asin R)/Ω after the onset.
        let expect = (std::f64::consts::PI - 2.0 * phase.asin()) / Whisking::paper().omega();
        let end = tr.end_s.unwrap();
        assert!(((end - tr.onset_s) / expect - 1.0).abs() < 0.05, "{end}");
        // τ is the delay of the first sample after the onset above k·σ, read off the trace.
        let first_above = |x: &[f64], level: f64| {
            tr.time
                .iter()
                .zip(x)
                .find(|(t, v)| **t >= tr.onset_s && **t < end && **v > level)
                .map(|(t, _)| t - tr.onset_s)
        };
        let tf = first_above(&tr.filtered, 3.0 * m.sigma_filtered());
        let tt = first_above(&tr.torque, 3.0 * m.sigma_w());
        let close = |a: Option<f64>, b: Option<f64>| match (a, b) {
            (Some(a), Some(b)) => (a - b).abs() < 1e-9,
            (None, None) => true,
            _ => false,
        };
        assert!(
            close(tf, tr.result.tau_filtered_s),
            "{tf:?} {:?}",
            tr.result
        );
        assert!(close(tt, tr.result.tau_total_s), "{tt:?} {:?}", tr.result);
    }
    let bad = Cell {
        contact: 0.45,
        phase: 0.0,
        index: 0,
    };
    assert!(m.trace(bad, 0.0).is_err());
    assert!(m.trace(bad, f64::NAN).is_err());
}

#[test]
fn summary_statistics() {
    let s = TauSummary::of([Some(1.0), None, Some(3.0), Some(2.0), Some(4.0)]);
    assert_eq!(s.detected, 4);
    assert!((s.detected_fraction - 0.8).abs() < 1e-15);
    assert!((s.median_s - 2.5).abs() < 1e-15);
    assert!((s.iqr_s - 1.5).abs() < 1e-15);
    assert!((s.std_s - 1.25f64.sqrt()).abs() < 1e-15);
    assert!(TauSummary::of([None]).median_s.is_nan());
}

#[test]
fn shards_cover_the_grid_once_in_order() {
    let grid = Grid {
        contacts: linspace(0.2, 0.8, 7),
        phases: linspace(-0.5, 0.5, 3),
    };
    for n in [1, 2, 3, 5, 21, 22] {
        let merged: Vec<Cell> = (1..=n).flat_map(|i| grid.shard(i, n).unwrap()).collect();
        assert_eq!(merged, grid.cells(), "n = {n}");
        let sizes: Vec<usize> = (1..=n).map(|i| grid.shard(i, n).unwrap().len()).collect();
        let (lo, hi) = (sizes.iter().min().unwrap(), sizes.iter().max().unwrap());
        assert!(hi - lo <= 1, "n = {n}: {sizes:?}");
    }
    for (i, n) in [(0, 3), (4, 3), (1, 0)] {
        assert!(grid.shard(i, n).unwrap_err().is_invalid_input());
    }
}
