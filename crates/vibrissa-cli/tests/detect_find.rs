//! `vibrissa detect` without `--onsets` (issue 13, part 3): the contacts of a simulated whisking run
//! against an object are found in its torque, and match the simulator's own contact events within
//! the detectors' delays; the delays equal those of `detect --onsets` given the true onsets (a second
//! implementation: the first crossing after a known onset).

mod common;

use common::{csv_column, temp_dir, vibrissa};
use serde_json::Value;
use std::path::{Path, PathBuf};

const FS: f64 = 25_000.0;

/// The approach experiment of Fig. 8A (examples/approach-H1.toml: rat C1 whisking at 15 Hz, 10°,
/// the wedge arriving at 0.18 s and stopping where it is met at 5°), at 25 kHz, without the plot:
/// the torque table and the contact events of the simulator.
fn simulate(dir: &Path) -> PathBuf {
    let text = std::fs::read_to_string(
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples/approach-H1.toml"),
    )
    .unwrap();
    let text = text
        .replace("rate_hz = 50000", "rate_hz = 25000")
        .replace("plot = true", "plot = false");
    let exp = dir.join("approach.toml");
    std::fs::write(&exp, text).unwrap();
    let out = dir.join("sim");
    vibrissa(&[
        "simulate",
        exp.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ])
    .ok();
    out
}

/// The simulator's contacts, bounces grouped as the paper's contacts are: a contact that starts
/// less than a quarter whisking period (1/60 s) after the last detachment continues the previous
/// one. (onset, end = its last detachment).
fn true_contacts(events: &Value) -> Vec<(f64, f64)> {
    let mut out: Vec<(f64, f64)> = Vec::new();
    let mut last_detach = f64::NEG_INFINITY;
    for e in events.as_array().unwrap() {
        let t = e["time_s"].as_f64().unwrap();
        match e["kind"].as_str().unwrap() {
            "contact" if out.is_empty() || t - last_detach >= 1.0 / 60.0 => out.push((t, f64::NAN)),
            "contact" => {}
            _ => {
                last_detach = t;
                out.last_mut().unwrap().1 = t;
            }
        }
    }
    out
}

fn join(x: impl Iterator<Item = f64>) -> String {
    x.map(|v| format!("{v:?}")).collect::<Vec<_>>().join(",")
}

#[test]
fn contacts_found_in_a_simulated_run_match_the_simulated_contacts() {
    let dir = temp_dir();
    let dir = dir.path();
    let sim = simulate(dir);
    let csv = sim.join("simulation.csv");
    let events: Value =
        serde_json::from_str(&std::fs::read_to_string(sim.join("events.json")).unwrap()).unwrap();
    let truth = true_contacts(&events);
    assert!(truth.len() >= 5, "{truth:?}");
    let onsets = join(truth.iter().map(|c| c.0));
    let ends = join(truth.iter().map(|c| c.1));
    let table = dir.join("contacts.csv");
    // Free whisking from 10 ms (after the filter's start-up) to 0.14 s, before the wedge arrives.
    let common = [
        "detect",
        csv.to_str().unwrap(),
        "--rate",
        "25kHz",
        "--free-from",
        "10ms",
        "--free-until",
        "0.14",
        "--json",
    ];
    let found = vibrissa(
        &[
            &common[..],
            &[
                "--true-onsets",
                &onsets,
                "--true-ends",
                &ends,
                "--csv",
                table.to_str().unwrap(),
            ],
        ]
        .concat(),
    )
    .json();
    let known = vibrissa(&[&common[..], &["--onsets", &onsets, "--ends", &ends]].concat()).json();
    // One σ for both modes.
    assert_eq!(found["sigma_w"], known["sigma_w_Nm"]);
    assert_eq!(found["sigma_filtered"], known["sigma_filtered_Nm"]);

    let list = |key: &str| found[key].as_array().unwrap().clone();
    let (total, filtered) = (list("contacts_total"), list("contacts_filtered"));
    // The delay of the contact found after each true onset, by detector.
    let delay_of = |found: &[Value], onset: f64| {
        found
            .iter()
            .find(|c| c["true_onset_s"].as_f64() == Some(onset))
            .map(|c| c["delay_s"].as_f64().unwrap())
    };
    for (k, &(onset, end)) in truth.iter().enumerate() {
        let d = &known["detections"][k];
        for (found, tau) in [
            (&total, &d["tau_total_s"]),
            (&filtered, &d["tau_filtered_s"]),
        ] {
            let delay = delay_of(found, onset);
            // The same delay as the first crossing after the known onset, or undetected in both.
            match (delay, tau.as_f64()) {
                (Some(a), Some(b)) => assert!((a - b).abs() < 1e-9, "contact {k}: {a} vs {b}"),
                (None, None) => {}
                other => panic!("contact {k} at {onset} s: found {other:?}"),
            }
            if let Some(a) = delay {
                assert!(a >= 0.0 && onset + a < end, "contact {k}: delay {a}");
            }
        }
        // The band-passed detector finds every contact but the first graze (1 ms long, whose
        // vibration crosses just after the wedge has let go) within about a millisecond of its
        // onset (Fig. 9C: τ_M̃ of a few ms at most).
        if k > 0 {
            let a = delay_of(&filtered, onset).expect("found by M~");
            assert!(a < 1.5e-3, "contact {k}: τ_M̃ = {a}");
        }
    }
    // M stays over its threshold no longer than the whisker touches the wedge: a matched contact's
    // release comes before the true contact's end (to the sample).
    for c in &total {
        if let Some(onset) = c["true_onset_s"].as_f64() {
            let end = truth.iter().find(|t| t.0 == onset).unwrap().1;
            let release = c["release_s"].as_f64().unwrap();
            assert!(release <= end + 1.0 / FS, "{c} vs end {end}");
            assert!(release > c["onset_s"].as_f64().unwrap());
        }
    }
    // Nothing is found while the wedge is still out of reach.
    for c in total.iter().chain(&filtered) {
        assert!(c["onset_s"].as_f64().unwrap() >= truth[0].0, "{c}");
    }
    // As many missed as `detect --onsets` leaves undetected.
    for (key, tau) in [
        ("missed_total", "tau_total_s"),
        ("missed_filtered", "tau_filtered_s"),
    ] {
        let undetected = (0..truth.len())
            .filter(|&k| known["detections"][k][tau].is_null())
            .count();
        assert_eq!(found[key].as_u64(), Some(undetected as u64), "{key}");
    }

    // The CSV holds the same contacts, M's then M~'s.
    let onsets_csv = csv_column(&table, "onset_s");
    let all: Vec<f64> = total
        .iter()
        .chain(&filtered)
        .map(|c| c["onset_s"].as_f64().unwrap())
        .collect();
    assert_eq!(onsets_csv, all);
    let text = std::fs::read_to_string(&table).unwrap();
    assert!(text.starts_with("detector,onset_s,release_s,duration_s,peak,true_onset_s,delay_s\n"));
    let delays = csv_column(&table, "delay_s");
    let matched = delays.iter().filter(|d| d.is_finite()).count();
    let json_matched = total
        .iter()
        .chain(&filtered)
        .filter(|c| !c["delay_s"].is_null())
        .count();
    assert_eq!(matched, json_matched);
    assert_eq!(
        text.lines().filter(|l| l.starts_with("M~,")).count(),
        filtered.len()
    );
}

#[test]
fn bad_input_without_onsets_exits_2_naming_the_flag() {
    let dir = temp_dir();
    let dir = dir.path();
    let csv = dir.join("run.csv");
    let mut text = String::from("time_s,torque_Nm\n");
    for i in 0..5000 {
        let t = i as f64 / FS;
        text.push_str(&format!(
            "{t:?},{:?}\n",
            1e-7 * (2.0 * std::f64::consts::PI * 15.0 * t).sin()
        ));
    }
    std::fs::write(&csv, text).unwrap();
    let c = csv.to_str().unwrap();
    let base = ["detect", c, "--rate", "25kHz"];
    let with = |extra: &[&'static str]| [&base[..], extra].concat();
    let cases: [(Vec<&str>, &[&str]); 6] = [
        (with(&[]), &["--onsets"]),
        (
            with(&["--free-until", "0.1", "--hold", "-1ms"]),
            &["--hold"],
        ),
        (
            with(&["--free-until", "0.1", "--hold-filtered", "nan"]),
            &["--hold-filtered"],
        ),
        (
            with(&["--free-until", "0.1", "--true-onsets", "0.15,0.12"]),
            &["--true-onsets", "increasing"],
        ),
        (
            with(&[
                "--free-until",
                "0.1",
                "--true-onsets",
                "0.15",
                "--true-ends",
                "0.16,0.17",
            ]),
            &["--true-ends"],
        ),
        (
            with(&["--free-until", "0.1", "--csv", "out.txt"]),
            &["out.txt", ".csv"],
        ),
    ];
    for (args, names) in cases {
        let err = vibrissa(&args).usage_error();
        for n in names {
            assert!(err.contains(n), "{args:?}: '{n}' not in: {err}");
        }
    }
    // A clean record of free whisking: no contact, and the table is written with its header only.
    let out = dir.join("none.csv");
    let v = vibrissa(
        &[
            &base[..],
            &[
                "--free-until",
                "0.1",
                "--csv",
                out.to_str().unwrap(),
                "--json",
            ],
        ]
        .concat(),
    )
    .json();
    assert_eq!(v["contacts_total"].as_array().unwrap().len(), 0);
    assert_eq!(v["contacts_filtered"].as_array().unwrap().len(), 0);
    assert_eq!(std::fs::read_to_string(&out).unwrap().lines().count(), 1);
}

/// A column named `…_per_m` (a curvature from `trace`) is in 1/m, not in m: the summary says so.
#[test]
fn a_curvature_column_is_reported_in_inverse_units() {
    let dir = temp_dir();
    let path = dir.path().join("c.csv");
    let mut text = String::from("time_s,w0_curvature_per_m\n");
    for i in 0..2000 {
        let t = i as f64 / 1000.0;
        let step = if t > 1.2 { 5.0 } else { 0.0 };
        text += &format!(
            "{t},{}\n",
            (2.0 * std::f64::consts::PI * 15.0 * t).sin() + step
        );
    }
    std::fs::write(&path, text).unwrap();
    let out = vibrissa(&[
        "detect",
        path.to_str().unwrap(),
        "--rate",
        "1000",
        "--column",
        "w0_curvature_per_m",
        "--free-until",
        "1",
        "--band",
        "1:200",
    ])
    .ok();
    assert!(out.stdout.contains(" 1/m"), "{}", out.stdout);
}
