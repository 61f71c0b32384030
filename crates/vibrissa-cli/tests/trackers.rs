//! `vibrissa trace --from-whisk` and `--from-dlc` as a user runs them, then `torque` and `detect`
//! on what they wrote: the whisk clip of `../shared/testdata/whisk/` (skipped when absent) with the
//! identity rule and the lengths checked against the segments and against whisk's own measurement,
//! and a DeepLabCut table written here whose nodes lie on circles of known radius.

mod common;

use common::{csv_column, shared_testdata, temp_dir, vibrissa_in};
use vibrissa_io::whisk::read_whiskers;

/// Polyline length (sum of chords).
fn chords(x: &[f64], y: &[f64]) -> f64 {
    x.windows(2)
        .zip(y.windows(2))
        .map(|(a, b)| (a[1] - a[0]).hypot(b[1] - b[0]))
        .sum()
}

#[test]
fn whisk_segments_reach_torque_and_detection() {
    let Some(data) = shared_testdata("whisk", "whisk_segments_reach_torque_and_detection") else {
        return;
    };
    let dir = temp_dir();
    let whiskers = data.join("clip.whiskers");
    let w = whiskers.to_str().unwrap();
    let (bx, by, reach) = (252.7, 88.5, 10.0);
    let r = vibrissa_in(
        dir.path(),
        &[
            "trace",
            "--from-whisk",
            w,
            "--base",
            "252.7,88.5",
            "--fps",
            "5000",
            "--pixel-size",
            "50um",
            "--whisker",
            "rat-c1",
            "-o",
            "t.npz",
            "--csv",
            "t.csv",
            "--json",
        ],
    )
    .json();
    assert_eq!(r["frames"], 60);
    assert_eq!(r["source"], "whisk");
    let csv = dir.path().join("t.csv");
    let frame = csv_column(&csv, "frame");
    let length = csv_column(&csv, "w0_length_px");
    let lost = csv_column(&csv, "w0_lost");
    let time = csv_column(&csv, "time_s");
    assert_eq!(frame, (0..60).map(f64::from).collect::<Vec<_>>());
    assert!((time[7] - 7.0 / 5000.0).abs() < 1e-15);

    // The rule, from the segments: in each frame the segment with an end nearest the base, if
    // within 10 px, is the whisker, and its length the polyline's; else NaN in that very row.
    let segments = read_whiskers(&whiskers).unwrap();
    let mut missing = 0;
    for f in 0..60 {
        let best = segments
            .iter()
            .filter(|s| s.frame == f)
            .map(|s| {
                let (x, y) = s.points();
                let n = x.len() - 1;
                let d = (x[0] - bx)
                    .hypot(y[0] - by)
                    .min((x[n] - bx).hypot(y[n] - by));
                (d, chords(&x, &y))
            })
            .min_by(|a, b| a.0.total_cmp(&b.0));
        let k = f as usize;
        match best {
            Some((d, len)) if d <= reach => {
                assert!(
                    (length[k] - len).abs() < 1e-3,
                    "frame {f}: {} vs {len}",
                    length[k]
                );
                assert_eq!(lost[k], 0.0);
            }
            _ => {
                assert!(length[k].is_nan(), "frame {f}: {} should be NaN", length[k]);
                assert_eq!(lost[k], 1.0);
                missing += 1;
            }
        }
    }
    assert!(missing > 0 && missing < 20, "{missing} frames missing");
    // Frame 0's length is whisk's own measurement of that segment (its measure program).
    let reference: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(data.join("clip_reference.json")).unwrap())
            .unwrap();
    let whisk_length = reference["frame0_measurements"][0]["length"]
        .as_f64()
        .unwrap();
    assert!(
        (length[0] - whisk_length).abs() < 1e-3,
        "{} vs {whisk_length}",
        length[0]
    );

    // Torque: zero in the reference frame; M/Δκ the cone's EI at the middle of --at 5:55 (30 px =
    // 1.5 mm from the base), E π (b s)⁴ / 4 with Table 1's rat C1 (b = 88 µm, α = 1.8e-3, E = 3.3 GPa).
    let m = csv_column(&csv, "w0_torque_Nm");
    let c = csv_column(&csv, "w0_curvature_per_m");
    assert_eq!(m[0], 0.0);
    let s: f64 = 1.0 - 1.5e-3 / (88e-6 / 1.8e-3);
    let ei = 3.3e9 * std::f64::consts::PI * (88e-6 * s).powi(4) / 4.0;
    for k in 1..60 {
        if m[k].is_finite() {
            let ratio = m[k] / (c[k] - c[0]);
            assert!((ratio - ei).abs() < 1e-9 * ei, "frame {k}: {ratio} vs {ei}");
        }
    }
    let gaps = m.iter().filter(|v| v.is_nan()).count();
    assert!(gaps >= missing);

    // `torque` on the trace NPZ gives the same M(t) under the standard column names.
    vibrissa_in(
        dir.path(),
        &["torque", "t.npz", "--whisker", "rat-c1", "--out", "m.csv"],
    )
    .ok();
    let m2 = csv_column(&dir.path().join("m.csv"), "torque_Nm");
    assert_eq!(m2.len(), 60);
    for k in 0..60 {
        assert!(
            (m2[k] - m[k]).abs() <= 1e-12 * m[k].abs() || (m2[k].is_nan() && m[k].is_nan()),
            "frame {k}: {} vs {}",
            m2[k],
            m[k]
        );
    }

    // `detect` on the whisker's column: refused while frames are missing, run once the short gaps
    // are bridged (the band-pass must sit below Nyquist at 5 kHz).
    let detect = |extra: &[&str]| {
        let mut args = vec![
            "detect",
            "t.csv",
            "--rate",
            "5000",
            "--column",
            "w0_torque_Nm",
            "--onsets",
            "0.008",
            "--frequency",
            "250",
            "--json",
        ];
        args.extend_from_slice(extra);
        vibrissa_in(dir.path(), &args)
    };
    let e = detect(&[]).usage_error();
    assert!(
        e.contains("w0_torque_Nm") && e.contains("--fill-gaps"),
        "{e}"
    );
    let d = detect(&["--fill-gaps", "4"]).json();
    assert_eq!(d["filled_samples"].as_u64().unwrap() as usize, gaps);
    assert!(d["sigma_w_Nm"].as_f64().unwrap() > 0.0);
}

#[test]
fn whisk_input_errors_name_the_flag() {
    let Some(data) = shared_testdata("whisk", "whisk_input_errors_name_the_flag") else {
        return;
    };
    let dir = temp_dir();
    let w = data.join("clip.whiskers");
    let m = data.join("clip.measurements");
    let (w, m) = (w.to_str().unwrap(), m.to_str().unwrap());
    for (args, needle) in [
        (
            vec!["trace", "--from-whisk", w, "-o", "t.npz"],
            "--base X,Y",
        ),
        (
            vec![
                "trace",
                "--from-whisk",
                w,
                "--measurements",
                m,
                "--label",
                "0",
                "-o",
                "t.npz",
            ],
            "no whisk labels",
        ),
        (
            vec!["trace", "--from-whisk", w, "--label", "0", "-o", "t.npz"],
            "--measurements",
        ),
        (
            vec!["trace", "--from-whisk", m, "--base", "1,1", "-o", "t.npz"],
            "magic found: 'measv3'",
        ),
        (
            vec![
                "trace",
                "--from-whisk",
                w,
                "--base",
                "252,88",
                "--max-distance",
                "0",
                "-o",
                "t.npz",
            ],
            "--max-distance",
        ),
        (
            vec![
                "trace",
                "--from-whisk",
                w,
                "--base",
                "252,88",
                "--frames",
                "50..70",
                "-o",
                "t.npz",
            ],
            "--frames",
        ),
        (
            vec![
                "trace",
                "--from-whisk",
                w,
                "--base",
                "252,88",
                "--whisker",
                "rat-c1",
                "-o",
                "t.npz",
            ],
            "--pixel-size",
        ),
        (
            vec![
                "trace",
                "--from-whisk",
                w,
                "--base",
                "252,88",
                "--sigma",
                "2",
                "-o",
                "t.npz",
            ],
            "--sigma",
        ),
    ] {
        let e = vibrissa_in(dir.path(), &args).usage_error();
        assert!(e.contains(needle), "{args:?}: {e}");
    }
}

/// Nodes every `h` px of arc along a circle of radius `r` from (x0, y0) leaving at `th0`
/// (counter-clockwise on the screen when `ccw`): centre on the left (right) normal.
fn circle_nodes(r: f64, th0: f64, ccw: bool, h: f64, n: usize) -> Vec<(f64, f64)> {
    let (x0, y0) = (40.0, 300.0);
    let sg = if ccw { 1.0 } else { -1.0 };
    let (cx, cy) = (-sg * r * th0.sin(), sg * r * th0.cos());
    (0..n)
        .map(|i| {
            let th = th0 + sg * i as f64 * h / r;
            (x0 + cx + sg * r * th.sin(), y0 - (cy - sg * r * th.cos()))
        })
        .collect()
}

#[test]
fn dlc_chains_on_circles_give_their_curvature() {
    // Frames of a whisker labelled by 11 nodes 12 px apart (120 px): radius and bending side per
    // frame; node 5 of frame 1 is a wrong detection far away, with a low likelihood; in frame 3
    // every node is unsure (the whisker is missing there).
    let frames: [(f64, bool); 4] = [(200.0, true), (300.0, false), (150.0, true), (200.0, true)];
    let th0 = 35f64.to_radians();
    let n = 11;
    let parts: Vec<String> = (0..n).map(|k| format!("C2_{k}")).collect();
    let mut csv = String::from("scorer");
    for _ in 0..n {
        csv += ",DLC_resnet50_padMay1shuffle1_50000".repeat(3).as_str();
    }
    csv += "\nbodyparts";
    for p in &parts {
        csv += &format!(",{p},{p},{p}");
    }
    csv += "\ncoords";
    for _ in 0..n {
        csv += ",x,y,likelihood";
    }
    csv += "\n";
    for (f, &(r, ccw)) in frames.iter().enumerate() {
        csv += &f.to_string();
        for (k, (x, y)) in circle_nodes(r, th0, ccw, 12.0, n).into_iter().enumerate() {
            let (x, y, p) = match (f, k) {
                (1, 5) => (600.0, 5.0, 0.2),
                (3, _) => (x, y, 0.3),
                _ => (x, y, 0.97),
            };
            csv += &format!(",{x},{y},{p}");
        }
        csv += "\n";
    }
    let dir = temp_dir();
    std::fs::write(dir.path().join("padDLC.csv"), csv).unwrap();
    let r = vibrissa_in(
        dir.path(),
        &[
            "trace",
            "--from-dlc",
            "padDLC.csv",
            "--nodes",
            "C2_",
            "--fps",
            "1000",
            "-o",
            "d.npz",
            "--csv",
            "d.csv",
            "--json",
        ],
    )
    .json();
    assert_eq!(r["source"], "deeplabcut");
    assert_eq!(r["nodes"][0], n);
    assert_eq!(r["dropped_nodes"][0], 1 + n);
    let csv = dir.path().join("d.csv");
    let kappa = csv_column(&csv, "w0_curvature_per_px");
    let angle = csv_column(&csv, "w0_angle_deg");
    let length = csv_column(&csv, "w0_length_px");
    for (f, &(r, ccw)) in frames.iter().enumerate().take(3) {
        let k = if ccw { 1.0 / r } else { -1.0 / r };
        assert!(
            (kappa[f] - k).abs() < 0.02 * k.abs(),
            "frame {f}: κ {} vs {k}",
            kappa[f]
        );
        assert!(
            (angle[f] - 35.0).abs() < 0.3,
            "frame {f}: angle {}",
            angle[f]
        );
        assert!(
            (length[f] - 120.0).abs() < 0.1,
            "frame {f}: length {}",
            length[f]
        );
    }
    assert!(kappa[3].is_nan() && length[3].is_nan());
    assert_eq!(csv_column(&csv, "w0_lost"), vec![0.0, 0.0, 0.0, 1.0]);

    // Straight pieces between nodes 12 px apart put the turn at the nodes: a worse curvature.
    vibrissa_in(
        dir.path(),
        &[
            "trace",
            "--from-dlc",
            "padDLC.csv",
            "--nodes",
            "C2_",
            "--interpolate",
            "linear",
            "-o",
            "l.npz",
            "--csv",
            "l.csv",
        ],
    )
    .ok();
    let lin = csv_column(&dir.path().join("l.csv"), "w0_curvature_per_px");
    eprintln!("nodes 12 px apart, κ at 5:55: spline {kappa:?}, straight pieces {lin:?}");

    for (args, needle) in [
        (vec!["--nodes", "C3_"], "C3_"),
        (vec!["--nodes", "C2_0,C2_1,C2_99"], "C2_99"),
        (
            vec!["--nodes", "C2_", "--min-likelihood", "2"],
            "--min-likelihood",
        ),
        (vec!["--nodes", "C2_", "--base", "1,1"], "--base"),
        (vec![], "--nodes"),
    ] {
        let mut all = vec!["trace", "--from-dlc", "padDLC.csv", "-o", "x.npz"];
        all.extend(args.iter().copied());
        let e = vibrissa_in(dir.path(), &all).usage_error();
        assert!(e.contains(needle), "{all:?}: {e}");
    }
}

/// A point of a segment (x, y).
type Point = (f32, f32);
/// One per-point field of a segment, from its point.
type Field = fn(&Point) -> f32;
/// A segment to write: id, frame, points.
type SegmentSpec = (i32, i32, Vec<Point>);

/// A `.whiskers` file (bwhiskbin1) of `segments` (id, frame, points), in the documented layout.
fn whiskers_bytes(segments: &[SegmentSpec]) -> Vec<u8> {
    let mut b = b"bwhiskbin1\0\0".to_vec();
    for (id, frame, pts) in segments {
        for v in [*id, *frame, pts.len() as i32] {
            b.extend(v.to_le_bytes());
        }
        let fields: [Field; 4] = [|p| p.0, |p| p.1, |_| 2.0, |_| 50.0];
        for f in fields {
            for p in pts {
                b.extend(f(p).to_le_bytes());
            }
        }
    }
    b.extend((segments.len() as i32).to_le_bytes());
    b
}

/// A `.measurements` file (measv3) with one row per (frame, id, state, follicle), 8 columns.
fn measurements_bytes(rows: &[(i32, i32, i32, (f64, f64))]) -> Vec<u8> {
    let mut b = b"measv3\0\0".to_vec();
    b.extend((rows.len() as i32).to_le_bytes());
    b.extend(8i32.to_le_bytes());
    for (r, (frame, id, state, (fx, fy))) in rows.iter().enumerate() {
        for v in [r as i32, *frame, *id, *state, -100, 100, 4, 5, 0, 8] {
            b.extend(v.to_le_bytes());
        }
        b.push(b'x');
        for v in [100.0, 300.0, 0.0, 0.0, *fx, *fy, 0.0, 0.0] {
            b.extend(f64::to_le_bytes(v));
        }
        for _ in 0..8 {
            b.extend(0f64.to_le_bytes());
        }
    }
    b
}

#[test]
fn whisk_labels_select_and_orient_the_segments() {
    // Label 0: from (20, 100) along +x, stored tip first; label 1: from (20, 150) at 30° (y up
    // on the screen). Frame 1 lists them the other way round; in frame 2 label 1 is missing and a
    // segment that is not a whisker (state −1) lies where it was.
    let line = |x0: f32, y0: f32, deg: f32, reversed: bool| {
        let (c, s) = (deg.to_radians().cos(), deg.to_radians().sin());
        let mut p: Vec<(f32, f32)> = (0..=80)
            .map(|i| (x0 + i as f32 * c, y0 - i as f32 * s))
            .collect();
        if reversed {
            p.reverse();
        }
        p
    };
    let segments = vec![
        (0, 0, line(20.0, 100.0, 0.0, true)),
        (1, 0, line(20.0, 150.0, 30.0, false)),
        (0, 1, line(20.0, 150.0, 30.0, false)),
        (1, 1, line(20.0, 100.0, 0.0, true)),
        (0, 2, line(20.0, 100.0, 0.0, true)),
        (1, 2, line(20.0, 150.0, 30.0, true)),
    ];
    let rows = vec![
        (0, 0, 0, (20.0, 100.0)),
        (0, 1, 1, (20.0, 150.0)),
        (1, 0, 1, (20.0, 150.0)),
        (1, 1, 0, (20.0, 100.0)),
        (2, 0, 0, (20.0, 100.0)),
        (2, 1, -1, (20.0, 150.0)),
    ];
    let dir = temp_dir();
    std::fs::write(dir.path().join("s.whiskers"), whiskers_bytes(&segments)).unwrap();
    std::fs::write(dir.path().join("s.measurements"), measurements_bytes(&rows)).unwrap();
    let r = vibrissa_in(
        dir.path(),
        &[
            "trace",
            "--from-whisk",
            "s.whiskers",
            "--measurements",
            "s.measurements",
            "--label",
            "0",
            "--label",
            "1",
            "-o",
            "s.npz",
            "--csv",
            "s.csv",
            "--json",
        ],
    )
    .json();
    assert_eq!(r["identity"], "label");
    let csv = dir.path().join("s.csv");
    let a0 = csv_column(&csv, "w0_angle_deg");
    let a1 = csv_column(&csv, "w1_angle_deg");
    for (f, a) in a0.iter().enumerate() {
        assert!(a.abs() < 1e-3, "frame {f}: label 0 at {a}°");
    }
    assert_eq!(a0.len(), 3);
    assert!(
        (a1[0] - 30.0).abs() < 1e-3 && (a1[1] - 30.0).abs() < 1e-3,
        "{a1:?}"
    );
    assert!(a1[2].is_nan());
    assert_eq!(csv_column(&csv, "w1_lost"), vec![0.0, 0.0, 1.0]);
    // By base instead: the state −1 segment of frame 2 is then taken, from its end at the base.
    vibrissa_in(
        dir.path(),
        &[
            "trace",
            "--from-whisk",
            "s.whiskers",
            "--base",
            "21,151",
            "-o",
            "b.npz",
            "--csv",
            "b.csv",
        ],
    )
    .ok();
    let b = csv_column(&dir.path().join("b.csv"), "w0_angle_deg");
    assert!(b.iter().all(|a| (a - 30.0).abs() < 1e-3), "{b:?}");
    // Measurements of other whiskers are refused.
    std::fs::write(
        dir.path().join("o.measurements"),
        measurements_bytes(&[(7, 0, 0, (0.0, 0.0))]),
    )
    .unwrap();
    let e = vibrissa_in(
        dir.path(),
        &[
            "trace",
            "--from-whisk",
            "s.whiskers",
            "--measurements",
            "o.measurements",
            "--label",
            "0",
            "-o",
            "o.npz",
        ],
    )
    .usage_error();
    assert!(e.contains("not the measurements of these whiskers"), "{e}");
}
