//! `vibrissa map` run as a user runs it, on a coarse 6 × 6 grid with few modes: the paper's
//! qualitative result (Fig. 10), resumption, shards, and bad input (exit status 2 naming the flag).

use std::path::{Path, PathBuf};
use std::process::Command;

fn temp_dir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("vibrissa-cli-map-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn vibrissa(args: &[&str]) -> (i32, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_vibrissa"))
        .args(args)
        .output()
        .expect("the binary runs");
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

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

fn run_map(out: &Path, extra: &[&str]) -> (i32, String, String) {
    let mut a = map_args(out);
    a.extend(extra.iter().map(|s| s.to_string()));
    let refs: Vec<&str> = a.iter().map(|s| s.as_str()).collect();
    vibrissa(&refs)
}

#[test]
fn filtered_detection_is_more_complete_and_flatter() {
    // §3.4, Fig. 10: the band-passed torque detects at least as many contacts as the total torque
    // (fewer white zones) and its delays vary less with (ε, φ_c/φ0).
    let d = temp_dir("paper");
    let out = d.join("map.csv");
    let plot = d.join("map.png");
    let (code, stdout, stderr) = run_map(&out, &["--json", "--plot", plot.to_str().unwrap()]);
    assert_eq!(code, 0, "{stderr}");
    let v: serde_json::Value = serde_json::from_str(&stdout).unwrap();
    let ft = v["detected_fraction_total"].as_f64().unwrap();
    let ff = v["detected_fraction_filtered"].as_f64().unwrap();
    assert!(ff >= ft && ff > 0.9, "{v}");
    // Some contacts near the end of the protraction escape the total-torque detector.
    assert!(ft < 1.0, "{v}");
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
    std::fs::remove_dir_all(&d).unwrap();
}

#[test]
fn resume_and_shards_give_the_uninterrupted_file() {
    let d = temp_dir("resume");
    let whole = d.join("whole.csv");
    assert_eq!(run_map(&whole, &[]).0, 0);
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
        format!("{}\n{}\n{}", rows[17], rows[5], cut),
    )
    .unwrap();
    let (code, stdout, stderr) = run_map(&out, &["--json"]);
    assert_eq!(code, 0, "{stderr}");
    let v: serde_json::Value = serde_json::from_str(&stdout).unwrap();
    assert_eq!(v["computed"], 32, "{v}");
    assert_eq!(std::fs::read_to_string(&out).unwrap(), reference);
    assert!(!d.join("resumed.csv.partial").exists());

    // Resumed rows are reused, not recomputed: a doctored row survives.
    let doctored = d.join("doctored.csv");
    let fields: Vec<&str> = rows[3].split(',').collect();
    let fake = format!("{},{},0.125,0.25", fields[0], fields[1]);
    std::fs::write(d.join("doctored.csv.partial"), format!("{fake}\n")).unwrap();
    assert_eq!(run_map(&doctored, &[]).0, 0);
    let text = std::fs::read_to_string(&doctored).unwrap();
    assert_eq!(text.lines().nth(4).unwrap(), fake);

    // Three shards, concatenated in order without their headers, are the whole map.
    let mut joined = String::from("contact,phase,tau_total_s,tau_filtered_s\n");
    for i in 1..=3 {
        let p = d.join(format!("shard{i}.csv"));
        let (code, _, stderr) = run_map(&p, &["--shard", &format!("{i}/3")]);
        assert_eq!(code, 0, "{stderr}");
        let t = std::fs::read_to_string(&p).unwrap();
        joined.extend(t.lines().skip(1).map(|l| format!("{l}\n")));
    }
    assert_eq!(joined, reference);
    std::fs::remove_dir_all(&d).unwrap();
}

#[test]
fn bad_input_names_the_flag() {
    let d = temp_dir("bad");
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
        let (code, _, stderr) = vibrissa(&a);
        assert_eq!(code, 2, "{extra:?}: {stderr}");
        assert!(stderr.contains(flag), "{extra:?}: {stderr}");
    }
    let (code, _, stderr) = vibrissa(&["map", "--whisker", "rat-c1", "--out", o, "--shard", "x"]);
    assert_eq!(code, 2);
    assert!(stderr.contains("--shard"), "{stderr}");
    assert!(!out.exists());
    std::fs::remove_dir_all(&d).unwrap();
}
