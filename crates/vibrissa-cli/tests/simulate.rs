//! `vibrissa simulate` as a user runs it: every example of examples/ parses and runs (short versions),
//! the outputs have the documented columns and files, and bad files fail with exit 2 naming the key.

mod common;

use common::{temp_dir, vibrissa};
use std::path::{Path, PathBuf};

fn examples() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples")
}

/// Each example named in the issue exists; each runs when shortened (duration and rate replaced so
/// the test stays fast), and writes the table with the documented header and the events.
#[test]
fn every_example_runs() {
    let names = [
        "fixed-shock-slow",
        "fixed-shock-fast",
        "rotating",
        "free-whisking",
        "approach-H1",
        "approach-H2",
        "approach-H3",
        "whisking-pole-exact",
        "moving-pole-exact",
    ];
    for name in names {
        let text = std::fs::read_to_string(examples().join(format!("{name}.toml")))
            .unwrap_or_else(|e| panic!("{name}: {e}"));
        let short: String = text
            .lines()
            .map(|l| {
                if l.starts_with("duration_s") {
                    "duration_s = 0.02".to_string()
                } else if l.starts_with("rate_hz") {
                    "rate_hz = 5000".to_string()
                } else if l.starts_with("profiles_s") {
                    "profiles_s = [0.01]".to_string()
                } else {
                    l.to_string()
                }
            })
            .collect::<Vec<_>>()
            .join("\n");
        let dir = temp_dir();
        let dir = dir.path();
        let exp = dir.join("exp.toml");
        std::fs::write(&exp, short).unwrap();
        let out = dir.join("out");
        let summary = vibrissa(&[
            "simulate",
            exp.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
            "--json",
        ])
        .json();
        assert_eq!(summary["samples"], 101, "{name}");
        let csv = std::fs::read_to_string(out.join("simulation.csv")).unwrap();
        let header = csv.lines().next().unwrap();
        let expected = if name == "free-whisking" {
            "time_s,angle_rad,torque_Nm,curvature_per_m"
        } else {
            "time_s,angle_rad,torque_Nm,curvature_per_m,contact_force_N"
        };
        assert_eq!(header, expected, "{name}");
        assert_eq!(csv.lines().count(), 102, "{name}");
        let events: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(out.join("events.json")).unwrap())
                .unwrap();
        assert!(events.is_array());
        assert!(out.join("plot.png").exists(), "{name}: plot");
        if name.starts_with("fixed-shock") {
            assert!(out.join("profiles.npz").exists(), "{name}: profiles");
        }
    }
}

/// The fast shock: the indenter meets the whisker at 0.1 mm / 0.86 m/s = 0.116 ms, the first event.
#[test]
fn the_fast_shock_contact_is_where_the_indenter_arrives() {
    let dir = temp_dir();
    let dir = dir.path();
    let out = dir.join("out");
    vibrissa(&[
        "simulate",
        examples().join("fixed-shock-fast.toml").to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ])
    .ok();
    let events: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("events.json")).unwrap()).unwrap();
    let first = &events[0];
    assert_eq!(first["kind"], "contact");
    let t = first["time_s"].as_f64().unwrap();
    assert!((t - 1e-4 / 0.86).abs() < 1e-9, "{t}");
}

#[test]
fn bad_experiment_files_exit_2_naming_the_key() {
    let dir = temp_dir();
    let dir = dir.path();
    let cases = [
        (
            "duration_s = 1\nrate_hz = 1000\n[whisker]\npreset = \"rat-c1\"\n[base]\nmotion = \"fixed\"\nspeed = 3\n",
            "speed",
        ),
        (
            "duration_s = 1\nrate_hz = 1000\n[whisker]\npreset = \"rat-c2\"\n[base]\nmotion = \"fixed\"\n",
            "rat-c2",
        ),
        (
            "duration_s = 1\nrate_hz = 1000\n[whisker]\npreset = \"rat-c1\"\n[base]\nmotion = \"fixed\"\n[[object]]\ndistance_m = 0.5\nangle_deg = 1\n",
            "object 1 distance",
        ),
        (
            "duration_s = -1\nrate_hz = 1000\n[whisker]\npreset = \"rat-c1\"\n[base]\nmotion = \"fixed\"\n",
            "duration",
        ),
        (
            "duration_s = 1\nrate_hz = 1000\n[whisker]\npreset = \"rat-c1\"\n[base]\nmotion = \"table\"\nfile = \"missing.csv\"\n",
            "missing.csv",
        ),
        (
            "duration_s = 1\nrate_hz = 1000\n[whisker]\npreset = \"rat-c1\"\n[base]\nmotion = \"fixed\"\n[model]\ngeometry = \"bent\"\n",
            "model.geometry",
        ),
        (
            "duration_s = 1\nrate_hz = 1000\n[whisker]\npreset = \"rat-c1\"\n[base]\nmotion = \"fixed\"\n[model]\nrest_curvature_per_m = 20\n",
            "model.rest_curvature_per_m",
        ),
        (
            "duration_s = 1\nrate_hz = 1000\n[whisker]\npreset = \"rat-c1\"\n[base]\nmotion = \"fixed\"\n[model]\ngeometry = \"exact\"\nspectral_radius = 2\n",
            "spectral_radius",
        ),
        // A [[pole]] with the linear geometry.
        (
            "duration_s = 1\nrate_hz = 1000\n[whisker]\npreset = \"rat-c1\"\n[base]\nmotion = \"fixed\"\n[[pole]]\nx_m = 0.02\ny_m = 0.004\n",
            "[[pole]] applies to the exact geometry only",
        ),
        // A pole on the wrong side of the straight whisker at t = 0 (below it, standing for
        // protraction), and one below the curved rest shape y = 20 x² (0.008 m at x = 0.02 m).
        (
            "duration_s = 0.01\nrate_hz = 1000\n[whisker]\npreset = \"rat-c1\"\n[base]\nmotion = \"fixed\"\n[[pole]]\nx_m = 0.02\ny_m = -0.001\n[model]\ngeometry = \"exact\"\nelements = 10\n",
            "pole 1 position",
        ),
        (
            "duration_s = 0.01\nrate_hz = 1000\n[whisker]\npreset = \"rat-c1\"\n[base]\nmotion = \"fixed\"\n[[pole]]\nx_m = 0.02\ny_m = 0.004\n[model]\ngeometry = \"exact\"\nelements = 10\nrest_curvature_per_m = 20\n",
            "pole 1 position",
        ),
        (
            "duration_s = 0.01\nrate_hz = 1000\n[whisker]\npreset = \"rat-c1\"\n[base]\nmotion = \"fixed\"\n[[pole]]\nx_m = 0.02\ny_m = 0.004\nvx_m_per_s = 1\nstart_s = 0.5\nstop_s = 0.2\n[model]\ngeometry = \"exact\"\n",
            "pole[1].stop_s",
        ),
    ];
    for (i, (text, key)) in cases.iter().enumerate() {
        let exp = dir.join(format!("bad{i}.toml"));
        std::fs::write(&exp, text).unwrap();
        let err = vibrissa(&[
            "simulate",
            exp.to_str().unwrap(),
            "--out",
            dir.join("out").to_str().unwrap(),
        ])
        .usage_error();
        assert!(err.contains(key), "case {i}: {err}");
    }
}

/// A run whose contacts mostly last less than two samples says so on stderr: 1° of whisking
/// against a pole at 2 cm (about 0.4 ℓ) met at 0.5°, 400 segments, `substeps = 4`, the default ρ∞ = 0.8
/// (docs/simulator.md, "1° whisking": the pressed contact is let go and met again at every step
/// from the first onset at 5.6 ms; over 8 ms, 99 of its 100 contacts); the damped 20° example
/// over 0.2 s does not warn. (The undamped 20° example chattered too, with the bits of the exact
/// engine before the Newton matrix held the centripetal terms: its bounces are chaotic, and with
/// other round-off half of its contacts are brief, not most.)
#[test]
fn contacts_that_chatter_are_warned_of() {
    let text = std::fs::read_to_string(examples().join("whisking-pole-exact.toml")).unwrap();
    let damped: String = text
        .lines()
        .map(|l| {
            if l.starts_with("duration_s") {
                "duration_s = 0.2"
            } else if l.starts_with("plot") {
                "plot = false"
            } else {
                l
            }
        })
        .collect::<Vec<_>>()
        .join("\n");
    let chatter = "duration_s = 0.008\nrate_hz = 25000\n[whisker]\npreset = \"rat-c1\"\n\
                   [base]\nmotion = \"whisking\"\namplitude_deg = 1\nfrequency_hz = 15\n\
                   [[object]]\ndistance_m = 0.02\nangle_deg = 0.5\n\
                   [model]\ngeometry = \"exact\"\nelements = 400\nsubsteps = 4\n\
                   [output]\nplot = false\n";
    let dir = temp_dir();
    let dir = dir.path();
    for (name, text, warned) in [
        ("1 deg, 400 segments", chatter, true),
        ("damped", &damped, false),
    ] {
        let exp = dir.join("exp.toml");
        std::fs::write(&exp, text).unwrap();
        let out = dir.join("out");
        let run = vibrissa(&[
            "simulate",
            exp.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
        ])
        .ok();
        assert_eq!(
            run.stderr
                .contains("contacts last less than two output samples"),
            warned,
            "{name}: {}",
            run.stderr
        );
    }
}
