//! The readers of the field's trackers' outputs: Janelia whisk's `.whiskers`/`.measurements`
//! against the independent decoding `clip_reference.json` beside the sample files (kept in
//! `../shared/testdata/whisk/`, skipped when absent), and DeepLabCut's CSV tables written here in
//! the layout DeepLabCut documents.

mod common;

use common::{shared_testdata, temp_dir};
use serde_json::Value;
use std::collections::BTreeMap;
use vibrissa_io::dlc::{NodeChain, read_dlc_csv};
use vibrissa_io::whisk::{read_measurements, read_whiskers};

fn close(a: f64, b: f64, tol: f64) -> bool {
    (a - b).abs() <= tol
}

fn numbers(v: &Value) -> Vec<f64> {
    v.as_array()
        .expect("an array")
        .iter()
        .map(|x| x.as_f64().expect("a number"))
        .collect()
}

#[test]
fn whisk_files_match_their_independent_decoding() {
    let Some(dir) = shared_testdata("whisk", "whisk_files_match_their_independent_decoding") else {
        return;
    };
    let reference: Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("clip_reference.json")).unwrap())
            .unwrap();
    let segments = read_whiskers(&dir.join("clip.whiskers")).unwrap();
    assert_eq!(
        segments.len() as u64,
        reference["segments"].as_u64().unwrap()
    );
    let mut per_frame: BTreeMap<i32, usize> = BTreeMap::new();
    for s in &segments {
        *per_frame.entry(s.frame).or_default() += 1;
    }
    assert_eq!(
        per_frame.len() as u64,
        reference["frames"].as_u64().unwrap()
    );
    assert_eq!(
        i64::from(*per_frame.keys().next().unwrap()),
        reference["first_frame"].as_i64().unwrap()
    );
    assert_eq!(
        i64::from(*per_frame.keys().next_back().unwrap()),
        reference["last_frame"].as_i64().unwrap()
    );
    let expected: BTreeMap<i32, usize> = reference["segments_per_frame"]
        .as_object()
        .unwrap()
        .iter()
        .map(|(k, v)| (k.parse().unwrap(), v.as_u64().unwrap() as usize))
        .collect();
    assert_eq!(per_frame, expected);

    // Every field of frame 0's segments (points rounded to 4 decimals in the JSON).
    let first: Vec<_> = segments.iter().filter(|s| s.frame == 0).collect();
    let ref0 = reference["frame0_segments"].as_array().unwrap();
    assert_eq!(first.len(), ref0.len());
    for (s, r) in first.iter().zip(ref0) {
        assert_eq!(i64::from(s.id), r["id"].as_i64().unwrap());
        assert_eq!(s.x.len() as u64, r["n"].as_u64().unwrap());
        for (name, got) in [
            ("x", &s.x),
            ("y", &s.y),
            ("thick", &s.thick),
            ("score", &s.score),
        ] {
            let want = numbers(&r[name]);
            assert_eq!(got.len(), want.len(), "segment {} {name}", s.id);
            for (i, (&g, &w)) in got.iter().zip(&want).enumerate() {
                assert!(
                    close(f64::from(g), w, 5e-5 + 1e-7 * w.abs()),
                    "segment {} {name}[{i}]: {g} vs {w}",
                    s.id
                );
            }
        }
    }

    let rows = read_measurements(&dir.join("clip.measurements")).unwrap();
    assert_eq!(
        rows.len() as u64,
        reference["measurements_rows"].as_u64().unwrap()
    );
    // One row per segment, each naming a segment of the whiskers file.
    for m in &rows {
        assert!(
            segments
                .iter()
                .any(|s| s.frame == m.frame && s.id == m.segment_id),
            "row {} names no segment",
            m.row
        );
    }
    let ref_rows = reference["frame0_measurements"].as_array().unwrap();
    let frame0: Vec<_> = rows.iter().filter(|m| m.frame == 0).collect();
    assert_eq!(frame0.len(), ref_rows.len());
    for r in ref_rows {
        let wid = r["wid"].as_i64().unwrap();
        let m = frame0
            .iter()
            .find(|m| i64::from(m.segment_id) == wid)
            .unwrap_or_else(|| panic!("no row for segment {wid} of frame 0"));
        // length, score, angle and curvature rounded to 6 decimals or 6 significant digits.
        for (got, name) in [
            (m.length_px(), "length"),
            (m.score(), "score"),
            (m.angle_deg(), "angle_deg"),
            (m.curvature(), "curvature"),
        ] {
            let want = r[name].as_f64().unwrap();
            assert!(
                close(got, want, 1e-6 * want.abs() + 1e-8),
                "segment {wid} {name}: {got} vs {want}"
            );
        }
        for (got, name) in [(m.follicle(), "follicle"), (m.tip(), "tip")] {
            let want = numbers(&r[name]);
            for i in 0..2 {
                assert!(
                    close(got[i], want[i], 5e-5),
                    "segment {wid} {name}: {got:?} vs {want:?}"
                );
            }
        }
        let face = numbers(&r["face"]);
        assert_eq!(
            [f64::from(m.face[0]), f64::from(m.face[1])],
            [face[0], face[1]]
        );
        assert_eq!(m.face_axis.to_string(), r["face_axis"].as_str().unwrap());
    }
}

#[test]
fn damaged_whisk_files_are_named_errors() {
    let Some(dir) = shared_testdata("whisk", "damaged_whisk_files_are_named_errors") else {
        return;
    };
    let tmp = temp_dir();
    let whiskers = std::fs::read(dir.join("clip.whiskers")).unwrap();
    let measurements = std::fs::read(dir.join("clip.measurements")).unwrap();
    let p = tmp.path().join("cut.whiskers");
    for cut in [13, 100, whiskers.len() / 2, whiskers.len() - 1] {
        std::fs::write(&p, &whiskers[..cut]).unwrap();
        let e = read_whiskers(&p).unwrap_err().to_string();
        assert!(e.contains("cut.whiskers"), "{e}");
        assert!(e.contains("truncated") || e.contains("claims"), "{e}");
    }
    let q = tmp.path().join("cut.measurements");
    for cut in [10, 20, measurements.len() / 2, measurements.len() - 1] {
        std::fs::write(&q, &measurements[..cut]).unwrap();
        let e = read_measurements(&q).unwrap_err().to_string();
        assert!(e.contains("cut.measurements"), "{e}");
    }
    // One file for the other: the magic found is named.
    let e = read_whiskers(&dir.join("clip.measurements"))
        .unwrap_err()
        .to_string();
    assert!(e.contains("magic found: 'measv3'"), "{e}");
    let e = read_measurements(&dir.join("clip.whiskers"))
        .unwrap_err()
        .to_string();
    assert!(e.contains("magic found: 'bwhiskbin1'"), "{e}");
}

/// A DeepLabCut table of `rows` frames in the layout DeepLabCut writes (pandas' multi-index
/// header), for the body parts `parts` of the `individuals` (a 4-row header when given).
fn dlc_csv(
    parts: &[&str],
    individuals: Option<&[&str]>,
    rows: usize,
    value: impl Fn(usize, &str, &str, usize) -> String,
) -> String {
    let scorer = "DLC_resnet50_whiskersMay1shuffle1_100000";
    let inds: Vec<&str> = individuals.map_or(vec![""], |i| i.to_vec());
    let mut cols: Vec<(&str, &str, &str)> = Vec::new();
    for ind in &inds {
        for p in parts {
            for c in ["x", "y", "likelihood"] {
                cols.push((ind, p, c));
            }
        }
    }
    let line = |head: &str, f: &dyn Fn(&(&str, &str, &str)) -> String| {
        let mut l = head.to_string();
        for c in &cols {
            l.push(',');
            l.push_str(&f(c));
        }
        l.push('\n');
        l
    };
    let mut s = line("scorer", &|_| scorer.to_string());
    if individuals.is_some() {
        s += &line("individuals", &|c| c.0.to_string());
    }
    s += &line("bodyparts", &|c| c.1.to_string());
    s += &line("coords", &|c| c.2.to_string());
    for r in 0..rows {
        s += &line(&r.to_string(), &|c| {
            let k = parts.iter().position(|p| *p == c.1).unwrap();
            value(r, c.0, c.2, k)
        });
    }
    s
}

#[test]
fn dlc_tables_give_chains_of_nodes() {
    let tmp = temp_dir();
    // Nodes w1_0 … w1_10 (numeric order differs from the text order), plus a nose.
    let parts: Vec<String> = (0..=10)
        .map(|k| format!("w1_{k}"))
        .chain(["nose".to_string()])
        .collect();
    let parts_ref: Vec<&str> = parts.iter().map(String::as_str).collect();
    let csv = dlc_csv(&parts_ref, None, 3, |r, _, c, k| match c {
        "x" => format!("{}", 100.0 + 10.0 * k as f64 + r as f64),
        "y" => format!("{}", 50.0 + k as f64),
        // Node 4 of frame 1 unsure.
        _ => if r == 1 && k == 4 { "0.1" } else { "0.99" }.to_string(),
    });
    let p = tmp.path().join("video1DLC_resnet50.csv");
    std::fs::write(&p, csv).unwrap();
    let t = read_dlc_csv(&p).unwrap();
    assert_eq!(t.frames, vec![0, 1, 2]);
    assert_eq!(t.nodes.len(), 12);
    assert!(t.individuals().is_empty());
    let chain = t.chain(&NodeChain::parse("w1_"), None, &p).unwrap();
    let names: Vec<&str> = chain
        .iter()
        .map(|&k| t.nodes[k].bodypart.as_str())
        .collect();
    assert_eq!(names[..3], ["w1_0", "w1_1", "w1_2"]);
    assert_eq!(names[10], "w1_10");
    let (x, y) = t.polyline(&chain, 0, 0.6);
    assert_eq!(x.len(), 11);
    assert_eq!((x[10], y[10]), (200.0, 60.0));
    // Frame 1: node 4 dropped under the threshold, kept above it.
    let (x, _) = t.polyline(&chain, 1, 0.6);
    assert_eq!(x.len(), 10);
    assert!(!x.contains(&141.0));
    assert_eq!(t.polyline(&chain, 1, 0.05).0.len(), 11);
    // Names in the order given.
    let named = t.chain(&NodeChain::parse("w1_3,w1_1"), None, &p).unwrap();
    assert_eq!(t.polyline(&named, 0, 0.0).0, vec![130.0, 110.0]);
    let e = t
        .chain(&NodeChain::parse("w1_3,w9_1"), None, &p)
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("no body part 'w9_1'") && e.contains("nose"),
        "{e}"
    );
    assert!(t.chain(&NodeChain::parse("w2_"), None, &p).is_err());
}

#[test]
fn multi_animal_tables_need_the_individual() {
    let tmp = temp_dir();
    let csv = dlc_csv(
        &["c1_0", "c1_1", "c1_2"],
        Some(&["mouse1", "mouse2"]),
        2,
        |r, ind, c, k| match c {
            "x" => format!(
                "{}",
                if ind == "mouse1" { 10.0 } else { 500.0 } + 20.0 * k as f64
            ),
            "y" => format!("{}", 30.0 + r as f64),
            // mouse2's node 1 unassigned in frame 1: an empty field.
            _ if ind == "mouse2" && r == 1 && k == 1 => String::new(),
            _ => "1.0".into(),
        },
    );
    let p = tmp.path().join("ma.csv");
    std::fs::write(&p, csv).unwrap();
    let t = read_dlc_csv(&p).unwrap();
    assert_eq!(t.individuals(), vec!["mouse1", "mouse2"]);
    let e = t
        .chain(&NodeChain::parse("c1_"), None, &p)
        .unwrap_err()
        .to_string();
    assert!(e.contains("several individuals"), "{e}");
    let m2 = t
        .chain(&NodeChain::parse("c1_"), Some("mouse2"), &p)
        .unwrap();
    assert_eq!(t.polyline(&m2, 0, 0.5).0, vec![500.0, 520.0, 540.0]);
    assert_eq!(t.polyline(&m2, 1, 0.5).0, vec![500.0, 540.0]);
    assert!(t.chain(&NodeChain::parse("c1_"), Some("rat"), &p).is_err());
}

#[test]
fn tables_that_are_not_dlc_output_are_refused() {
    let tmp = temp_dir();
    let p = tmp.path().join("bad.csv");
    for (text, needle) in [
        ("time_s,torque_Nm\n0,1\n", "not 'scorer'"),
        (
            "scorer,s,s\nbodyparts,a,a\ncoords,x,z\n0,1,2\n",
            "coordinate 'z'",
        ),
        (
            "scorer,s,s\nbodyparts,a,a\ncoords,x,y\nlabeled-data/v/img001.png,1,2\n",
            "not a frame number",
        ),
        (
            "scorer,s,s,s\nbodyparts,a,a,a\ncoords,x,y,likelihood\n0,1,two,1\n",
            "'two' is not a number",
        ),
        ("scorer,s,s\nbodyparts,a,a\n", "coords"),
    ] {
        std::fs::write(&p, text).unwrap();
        let e = read_dlc_csv(&p).unwrap_err().to_string();
        assert!(e.contains("bad.csv") && e.contains(needle), "{e}");
    }
}
