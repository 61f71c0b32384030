//! `vibrissa map` run as a user runs it, on a coarse 6 × 6 grid with few modes: the paper's
//! qualitative result (Fig. 10), resumption, shards, and bad input (exit status 2 naming the flag).

mod common;

use common::{Run, butterworth_gain, temp_dir, vibrissa, vibrissa_with_env};
use std::path::Path;

/// The coarse map's flags, writing to `out`.
fn map_args(out: &Path) -> Vec<String> {
    [
        "map",
        "--whisker",
        "rat-c1",
        "--contact",
        "0.2:0.9:6",
        "--phase",
        "-0.9:0.9:6",
        "--modes",
        "8",
        "--rate",
        "25kHz",
        "--out",
    ]
    .iter()
    .map(|s| s.to_string())
    .chain([out.display().to_string()])
    .collect()
}

/// Runs the coarse map with extra flags; an extra `--contact` or `--phase` replaces the coarse one.
fn run_map(out: &Path, extra: &[&str]) -> Run {
    let mut a = map_args(out);
    for flag in ["--contact", "--phase", "--rate"] {
        if extra.contains(&flag) {
            if let Some(i) = a.iter().position(|x| x == flag) {
                a.drain(i..i + 2);
            }
        }
    }
    a.extend(extra.iter().map(|s| s.to_string()));
    let refs: Vec<&str> = a.iter().map(|s| s.as_str()).collect();
    vibrissa(&refs)
}

#[test]
fn filtered_detection_is_more_complete_and_flatter() {
    // §3.4, Fig. 10: "The number of undetected contacts (white zones in Figure 10) is larger in the
    // case of the τ_M map than in the case of the τ_M̃ map", and the dynamical detection "gives an
    // almost flat distribution of detection times" (here: a smaller spread of τ).
    let d = temp_dir();
    let d = d.path();
    let out = d.join("map.csv");
    let plot = d.join("map.png");
    let v = run_map(&out, &["--json", "--plot", plot.to_str().unwrap()]).json();
    let ft = v["detected_fraction_total"].as_f64().unwrap();
    let ff = v["detected_fraction_filtered"].as_f64().unwrap();
    assert!(ff > ft, "{v}");
    let st = v["tau_total"]["std_s"].as_f64().unwrap();
    let sf = v["tau_filtered"]["std_s"].as_f64().unwrap();
    let it = v["tau_total"]["iqr_s"].as_f64().unwrap();
    let itf = v["tau_filtered"]["iqr_s"].as_f64().unwrap();
    assert!(sf < st && itf < it, "{v}");
    assert!(v["sigma_w_Nm"].as_f64().unwrap() > 0.0);
    let text = std::fs::read_to_string(&out).unwrap();
    let lines: Vec<&str> = text.lines().collect();
    assert_eq!(lines[0], "contact,phase,tau_total_s,tau_filtered_s");
    assert_eq!(lines.len(), 37);
    // An undetected cell is an empty field.
    assert!(lines.iter().any(|l| l.contains(",,") || l.ends_with(',')));
    assert!(d.join("map_total.png").exists() && d.join("map_filtered.png").exists());
    assert!(!d.join("map.csv.partial").exists());
}

#[test]
fn resume_and_shards_give_the_uninterrupted_file() {
    let d = temp_dir();
    let d = d.path();
    let whole = d.join("whole.csv");
    let v = run_map(&whole, &["--json"]).json();
    let settings = format!("# settings: {}", v["settings"].as_str().unwrap());
    let reference = std::fs::read_to_string(&whole).unwrap();
    let rows: Vec<&str> = reference.lines().skip(1).collect();

    // Interrupted: a few rows in the output, others in the sidecar in completion order, the last
    // one cut in the middle.
    let out = d.join("resumed.csv");
    std::fs::write(
        &out,
        format!(
            "{}\n{}\n{}\n",
            reference.lines().next().unwrap(),
            rows[0],
            rows[1]
        ),
    )
    .unwrap();
    let cut = &rows[20][..rows[20].len() / 2];
    std::fs::write(
        d.join("resumed.csv.partial"),
        format!("{settings}\n{}\n{}\n{}", rows[17], rows[5], cut),
    )
    .unwrap();
    let v = run_map(&out, &["--json"]).json();
    assert_eq!(v["computed"], 32, "{v}");
    assert_eq!(std::fs::read_to_string(&out).unwrap(), reference);
    assert!(!d.join("resumed.csv.partial").exists());

    // Resumed rows are reused, not recomputed: a doctored row survives.
    let doctored = d.join("doctored.csv");
    let fields: Vec<&str> = rows[3].split(',').collect();
    let fake = format!("{},{},0.125,0.25", fields[0], fields[1]);
    std::fs::write(
        d.join("doctored.csv.partial"),
        format!("{settings}\n{fake}\n"),
    )
    .unwrap();
    run_map(&doctored, &[]).ok();
    let text = std::fs::read_to_string(&doctored).unwrap();
    assert_eq!(text.lines().nth(4).unwrap(), fake);

    // Three shards, concatenated in order without their headers, are the whole map.
    let mut joined = String::from("contact,phase,tau_total_s,tau_filtered_s\n");
    for i in 1..=3 {
        let p = d.join(format!("shard{i}.csv"));
        run_map(&p, &["--shard", &format!("{i}/3")]).ok();
        let t = std::fs::read_to_string(&p).unwrap();
        joined.extend(t.lines().skip(1).map(|l| format!("{l}\n")));
    }
    assert_eq!(joined, reference);

    // docs/cluster.md's merge step: the shards' rows in any order, then the whole map's command
    // resumes from them, computes nothing and writes the map in grid order.
    let merged = d.join("merged.csv");
    let mut any_order = String::from("contact,phase,tau_total_s,tau_filtered_s\n");
    for i in [3, 1, 2] {
        let t = std::fs::read_to_string(d.join(format!("shard{i}.csv"))).unwrap();
        any_order.extend(t.lines().skip(1).map(|l| format!("{l}\n")));
    }
    std::fs::write(&merged, any_order).unwrap();
    let v = run_map(&merged, &["--json"]).json();
    assert_eq!(v["computed"], 0, "{v}");
    assert_eq!(std::fs::read_to_string(&merged).unwrap(), reference);
}

#[test]
fn bad_input_names_the_flag() {
    let d = temp_dir();
    let d = d.path();
    let out = d.join("m.csv");
    let o = out.to_str().unwrap();
    let cases: [(&[&str], &str); 6] = [
        (&["--phase", "-1:0.5:3"], "--phase"),
        (&["--phase", "0:1.2:3"], "--phase"),
        (&["--contact", "0.01:0.5:3"], "--contact"),
        (&["--contact", "0.5:1:3"], "--contact"),
        (&["--shard", "0/3"], "--shard"),
        (&["--shard", "4/3"], "--shard"),
    ];
    for (extra, flag) in cases {
        let mut a = vec![
            "map",
            "--whisker",
            "rat-c1",
            "--modes",
            "4",
            "--rate",
            "25kHz",
            "--out",
            o,
        ];
        a.extend_from_slice(extra);
        let stderr = vibrissa(&a).usage_error();
        assert!(stderr.contains(flag), "{extra:?}: {stderr}");
    }
    let stderr =
        vibrissa(&["map", "--whisker", "rat-c1", "--out", o, "--shard", "x"]).usage_error();
    assert!(stderr.contains("--shard"), "{stderr}");
    assert!(!out.exists());
}

/// A map's CSV rows as (τ_M, τ_M̃), `None` where undetected.
type Taus = Vec<(Option<f64>, Option<f64>)>;

/// The summary of a coarse map run with extra flags, and its CSV rows.
fn summary_and_rows(d: &Path, name: &str, extra: &[&str]) -> (serde_json::Value, Taus) {
    let out = d.join(format!("{name}.csv"));
    let mut a = extra.to_vec();
    a.push("--json");
    let v = run_map(&out, &a).json();
    let text = std::fs::read_to_string(&out).unwrap();
    let opt = |f: &str| (!f.is_empty()).then(|| f.parse::<f64>().unwrap());
    let rows = text
        .lines()
        .skip(1)
        .map(|l| {
            let f: Vec<&str> = l.split(',').collect();
            (opt(f[2]), opt(f[3]))
        })
        .collect();
    (v, rows)
}

#[test]
fn band_and_order_set_the_filtered_threshold_by_the_filter_gain_at_f_w() {
    // Free whisking is a 15 Hz sinusoid: σ_M̃/σ_w is the filter's gain at 15 Hz.
    let d = temp_dir();
    let d = d.path();
    for (extra, lo, hi, n) in [
        (&[][..], 80.0, 1000.0, 1),
        (&["--band", "100:900"][..], 100.0, 900.0, 1),
        (&["--order", "2"][..], 80.0, 1000.0, 2),
        (&["--band", "40:2000", "--order", "3"][..], 40.0, 2000.0, 3),
    ] {
        let (v, _) = summary_and_rows(d, "b", extra);
        let ratio = v["sigma_filtered_Nm"].as_f64().unwrap() / v["sigma_w_Nm"].as_f64().unwrap();
        let expect = butterworth_gain(15.0, lo, hi, n, 25e3);
        assert!(
            (ratio / expect - 1.0).abs() < 0.01,
            "{extra:?}: {ratio} vs {expect}"
        );
        assert_eq!(v["order"], n, "{v}");
        assert_eq!(v["band_hz"][0].as_f64(), Some(lo));
    }
}

#[test]
fn a_lower_threshold_detects_every_cell_no_later_and_a_window_cuts_late_detections() {
    let d = temp_dir();
    let d = d.path();
    let (base, rows) = summary_and_rows(d, "k3", &[]);
    let (low, rows_low) = summary_and_rows(d, "k15", &["--threshold", "1.5"]);
    assert_eq!(low["threshold"].as_f64(), Some(1.5));
    // The first crossing of a lower level is never later (same σ, same traces).
    let mut earlier = 0;
    for (a, b) in rows.iter().zip(&rows_low) {
        for (x, y) in [(a.0, b.0), (a.1, b.1)] {
            if let Some(x) = x {
                let y = y.expect("detected at k = 3, so at k = 1.5");
                assert!(y <= x, "{y} > {x}");
                earlier += usize::from(y < x);
            }
        }
    }
    assert!(earlier > 0, "a lower threshold changed nothing");
    assert!(low["detected_fraction_total"].as_f64() >= base["detected_fraction_total"].as_f64());
    // A 2 ms window keeps the detections up to 2 ms and drops the later ones.
    let (_, rows_w) = summary_and_rows(d, "w", &["--window", "2ms"]);
    let mut cut = 0;
    for (a, b) in rows.iter().zip(&rows_w) {
        for (x, y) in [(a.0, b.0), (a.1, b.1)] {
            match x {
                Some(x) if x <= 2e-3 => assert_eq!(y, Some(x)),
                Some(_) => {
                    assert_eq!(y, None);
                    cut += 1;
                }
                None => assert_eq!(y, None),
            }
        }
    }
    assert!(
        cut > 0,
        "no detection later than 2 ms to cut: the test would not test the window"
    );
}

#[test]
fn sensor_noise_adds_in_quadrature_to_sigma_w_and_is_seeded() {
    let d = temp_dir();
    let d = d.path();
    let (clean, _) = summary_and_rows(d, "clean", &[]);
    let noise = 3e-8;
    let (a, _) = summary_and_rows(d, "a", &["--noise", "3e-8", "--seed", "5"]);
    let sw = clean["sigma_w_Nm"].as_f64().unwrap();
    let expect = (sw * sw + noise * noise).sqrt();
    // 4 cycles at 25 kHz: ~6700 noise samples, so the variance is estimated to ~2 %.
    let got = a["sigma_w_Nm"].as_f64().unwrap();
    assert!((got / expect - 1.0).abs() < 0.03, "{got} vs {expect}");
    assert_eq!(a["noise_Nm"].as_f64(), Some(noise));
    let text = |n: &str| std::fs::read_to_string(d.join(format!("{n}.csv"))).unwrap();
    let (_, _) = summary_and_rows(d, "b", &["--noise", "3e-8", "--seed", "5"]);
    assert_eq!(text("a"), text("b"), "same seed, same bytes");
    let (_, _) = summary_and_rows(d, "c", &["--noise", "3e-8", "--seed", "6"]);
    assert_ne!(text("a"), text("c"), "another seed, other noise");
}

#[test]
fn resume_refuses_files_of_other_settings() {
    let d = temp_dir();
    let d = d.path();
    let out = d.join("m.csv");
    let v = run_map(
        &out,
        &["--json", "--contact", "0.3:0.8:2", "--phase", "-0.5:0.5:2"],
    )
    .json();
    let settings = v["settings"].as_str().unwrap().to_string();
    let reference = std::fs::read_to_string(&out).unwrap();
    let row = reference.lines().nth(1).unwrap().to_string();
    std::fs::remove_file(&out).unwrap();
    let partial = d.join("m.csv.partial");
    let grid = ["--contact", "0.3:0.8:2", "--phase", "-0.5:0.5:2"];
    // Each changed setting is named in the error, and nothing is written.
    for (extra, flag) in [
        (&["--band", "100:900"][..], "--band"),
        (&["--order", "2"][..], "--order"),
        (&["--threshold", "2"][..], "--threshold"),
        (&["--noise", "1e-8"][..], "--noise"),
        (&["--tip", "0.1"][..], "--whisker"),
        (&["--contact", "0.3:0.8:3"][..], "--contact"),
    ] {
        std::fs::write(&partial, format!("# settings: {settings}\n{row}\n")).unwrap();
        let mut a: Vec<&str> = if flag == "--contact" {
            grid[2..].to_vec()
        } else {
            grid.to_vec()
        };
        a.extend_from_slice(extra);
        let stderr = run_map(&out, &a).usage_error();
        assert!(
            stderr.contains(flag) && stderr.contains("different settings"),
            "{extra:?}: {stderr}"
        );
        assert!(!out.exists());
    }
    // A sidecar without the settings line (another program's) is refused too.
    std::fs::write(&partial, format!("{row}\n")).unwrap();
    let stderr = run_map(&out, &grid).usage_error();
    assert!(stderr.contains("no settings line"), "{stderr}");
    // A finished file of another grid is not resumed into this one.
    std::fs::remove_file(&partial).unwrap();
    std::fs::write(&out, &reference).unwrap();
    let stderr = run_map(&out, &["--contact", "0.3:0.9:2", "--phase", "-0.5:0.5:2"]).usage_error();
    assert!(stderr.contains("not in this map's grid"), "{stderr}");
    assert_eq!(std::fs::read_to_string(&out).unwrap(), reference);
    // The same settings resume (nothing left to compute).
    let v = run_map(
        &out,
        &["--json", "--contact", "0.3:0.8:2", "--phase", "-0.5:0.5:2"],
    )
    .json();
    assert_eq!(v["computed"], 0, "{v}");
}

#[test]
fn the_map_file_is_the_same_with_one_and_two_threads() {
    let d = temp_dir();
    let d = d.path();
    let mut files = Vec::new();
    for n in ["1", "2"] {
        let out = d.join(format!("t{n}.csv"));
        let mut a = map_args(&out);
        a.extend(["--noise".to_string(), "2e-8".to_string()]);
        let refs: Vec<&str> = a.iter().map(String::as_str).collect();
        vibrissa_with_env(&refs, &[("RAYON_NUM_THREADS", n)]).ok();
        files.push(std::fs::read(&out).unwrap());
    }
    assert_eq!(files[0], files[1]);
}

/// `--engine fem`: the simulator's map has the same thresholds as the modal one (both the steady free
/// whisking of the same cone), the paper's qualitative result (the band-passed detector detects at
/// least as many cells), refuses sensor noise, and its partial files are not resumed by the modal
/// engine (the engine is part of the settings).
#[test]
fn the_fem_engine_gives_the_modal_thresholds_and_the_papers_ordering() {
    let d = temp_dir();
    let d = d.path();
    let fem = [
        "--engine",
        "fem",
        "--elements",
        "30",
        "--contact",
        "0.3:0.7:3",
        "--phase",
        "-0.6:0.6:3",
    ];
    let (vf, rows) = summary_and_rows(d, "fem", &fem);
    let (vm, _) = summary_and_rows(
        d,
        "modal",
        &["--contact", "0.3:0.7:3", "--phase", "-0.6:0.6:3"],
    );
    let s = |v: &serde_json::Value, k: &str| v[k].as_f64().unwrap();
    assert!((s(&vf, "sigma_w_Nm") / s(&vm, "sigma_w_Nm") - 1.0).abs() < 2e-2);
    let total = rows.iter().filter(|r| r.0.is_some()).count();
    let filtered = rows.iter().filter(|r| r.1.is_some()).count();
    assert_eq!(rows.len(), 9);
    assert!(filtered >= total && filtered > 0, "{filtered} vs {total}");
    let err = run_map(
        &d.join("noisy.csv"),
        &["--engine", "fem", "--noise", "1e-8"],
    )
    .usage_error();
    assert!(err.contains("--noise"), "{err}");
    // A partial file of the fem engine is refused by a modal run on the same grid, naming --engine.
    let settings = vf["settings"].as_str().unwrap().to_string();
    let fem_csv = std::fs::read_to_string(d.join("fem.csv")).unwrap();
    let row = fem_csv.lines().nth(1).unwrap().to_string();
    let out = d.join("mixed.csv");
    std::fs::write(
        d.join("mixed.csv.partial"),
        format!("# settings: {settings}\n{row}\n"),
    )
    .unwrap();
    let err = run_map(&out, &["--contact", "0.3:0.7:3", "--phase", "-0.6:0.6:3"]).usage_error();
    assert!(err.contains("--engine"), "{err}");
}

/// `--engine exact`: at 1° of whisking (small deflections) its thresholds are the fem engine's (the
/// same cone's steady free whisking; 0.5 % for the chain's discretization at 16 segments is not
/// enough, 2 %), it detects the cells the fem engine detects, a rest curvature is part of its
/// settings (a partial file of the straight whisker is not resumed by a curved one), and the flags
/// that do not apply are refused naming them.
#[test]
fn the_exact_engine_gives_the_fem_thresholds_at_small_amplitude() {
    let d = temp_dir();
    let d = d.path();
    let common = [
        "--amplitude",
        "1deg",
        "--contact",
        "0.4:0.7:2",
        "--phase",
        "-0.5:0.5:2",
    ];
    let with = |engine: &[&'static str]| -> Vec<&str> {
        engine.iter().chain(common.iter()).copied().collect()
    };
    let (ve, exact) = summary_and_rows(
        d,
        "exact",
        &with(&["--engine", "exact", "--elements", "16"]),
    );
    let (vf, fem) = summary_and_rows(d, "fem", &with(&["--engine", "fem", "--elements", "30"]));
    let s = |v: &serde_json::Value, k: &str| v[k].as_f64().unwrap();
    assert!((s(&ve, "sigma_w_Nm") / s(&vf, "sigma_w_Nm") - 1.0).abs() < 2e-2);
    assert_eq!(exact.len(), 4);
    for (a, b) in exact.iter().zip(&fem) {
        assert_eq!(
            (a.0.is_some(), a.1.is_some()),
            (b.0.is_some(), b.1.is_some())
        );
    }
    assert!(exact.iter().all(|r| r.1.is_some()), "{exact:?}");
    // A sidecar of the straight whisker's run is refused by a curved one (the settings differ).
    let settings = ve["settings"].as_str().unwrap().to_string();
    assert!(settings.contains("rest_curvature=0"), "{settings}");
    let row = std::fs::read_to_string(d.join("exact.csv"))
        .unwrap()
        .lines()
        .nth(1)
        .unwrap()
        .to_string();
    let out = d.join("curved.csv");
    std::fs::write(
        d.join("curved.csv.partial"),
        format!("# settings: {settings}\n{row}\n"),
    )
    .unwrap();
    let mut curved = with(&["--engine", "exact", "--elements", "16"]);
    curved.extend(["--rest-curvature", "20"]);
    let err = run_map(&out, &curved).usage_error();
    assert!(err.contains("rest_curvature"), "{err}");
    for (extra, named) in [
        (&["--rest-curvature", "20"][..], "--rest-curvature"),
        (
            &["--engine", "fem", "--rest-curvature", "20"][..],
            "--rest-curvature",
        ),
        (&["--engine", "exact", "--noise", "1e-8"][..], "--noise"),
        (&["--spectral-radius", "0.5"][..], "--spectral-radius"),
        (
            &["--engine", "exact", "--spectral-radius", "1.5"][..],
            "spectral-radius",
        ),
        (&["--engine", "exact", "--elements", "1"][..], "elements"),
        (
            &["--engine", "exact", "--rest-curvature", "nan"][..],
            "rest-curvature",
        ),
    ] {
        let err = run_map(&d.join("bad.csv"), extra).usage_error();
        assert!(err.contains(named), "{extra:?}: {err}");
    }
}

/// At 30° of whisking, a pole at ε = 0.3 met at R = −0.6 bends rat C1 hard (48° of protraction are
/// left after the touch) until it snaps along the pole toward its tip and slips off. With 40
/// segments the tip folds there by more than 90° from one segment to the next (its bend is not
/// resolved) and no step down to 1/64 conserves energy: the run stops with an error that names the
/// remedies (docs/simulator.md, "Hard-pressed whiskers"). With 80 segments it runs with the default
/// ρ∞, and so does 40 with `--spectral-radius 0.5`; in both the filtered detection delay — reached
/// about 1 ms after the touch, when the whisker has turned only ~3° past it — is the fem engine's
/// (linear geometry, another simulator) within 0.1 ms.
#[test]
fn the_exact_engine_follows_a_hard_pressed_whisker_at_30_degrees() {
    let d = temp_dir();
    let d = d.path();
    let cell = |engine: &'static str, extra: &[&'static str]| -> Vec<&'static str> {
        let mut a = vec![
            "--engine",
            engine,
            "--amplitude",
            "30deg",
            "--contact",
            "0.3:0.3:1",
            "--phase",
            "-0.6:-0.6:1",
        ];
        a.extend_from_slice(extra);
        a
    };
    let (_, fem) = summary_and_rows(
        d,
        "fem",
        &cell("fem", &["--elements", "40", "--rate", "50kHz"]),
    );
    let f = fem[0].1.unwrap();
    for rate in ["25kHz", "50kHz"] {
        let stops = run_map(
            &d.join(format!("stops-{rate}.csv")),
            &cell("exact", &["--elements", "40", "--rate", rate]),
        );
        assert!(
            stops.code != 0 && !stops.stderr.contains("panicked"),
            "40 segments at {rate}: {stops:?}"
        );
        for remedy in ["more elements", "spectral_radius"] {
            assert!(stops.stderr.contains(remedy), "{}", stops.stderr);
        }
    }
    for (name, extra) in [
        ("fine", &["--elements", "80", "--rate", "25kHz"][..]),
        (
            "damped",
            &[
                "--elements",
                "40",
                "--rate",
                "25kHz",
                "--spectral-radius",
                "0.5",
            ][..],
        ),
    ] {
        let (v, rows) = summary_and_rows(d, name, &cell("exact", extra));
        let settings = v["settings"].as_str().unwrap();
        assert!(
            !extra.contains(&"--spectral-radius") || settings.contains("spectral_radius=0.5"),
            "{settings}"
        );
        let e = rows[0].1.unwrap();
        assert!(
            e > 0.0 && (e - f).abs() < 1e-4,
            "{name}: exact {e} s, fem {f} s"
        );
    }
}
