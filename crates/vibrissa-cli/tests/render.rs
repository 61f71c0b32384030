//! `vibrissa render` and `vibrissa torque` as a user runs them: a shock rendered, read back by
//! `video info`, tracked by `track`, its torque recomputed by `torque`; profiles from an NPZ; bad
//! input refused with status 2.

mod common;

use common::{csv_column, temp_dir, vibrissa};
use std::path::Path;

/// The JSON summary of a run that must succeed.
#[track_caller]
fn ok_json(args: &[&str]) -> serde_json::Value {
    vibrissa(args).json()
}

fn npz(path: &Path, name: &str) -> ndarray::ArrayD<f64> {
    let mut r = ndarray_npy::NpzReader::new(std::fs::File::open(path).unwrap()).unwrap();
    r.by_name(name).unwrap()
}

#[test]
fn rendered_shock_is_read_tracked_and_its_torque_recovered() {
    let dir = temp_dir();
    let dir = dir.path();
    let cih = dir.join("shock.cih");
    let truth = dir.join("truth.csv");
    let p = |x: &Path| x.to_str().unwrap().to_string();
    let r = ok_json(&[
        "render",
        "--whisker",
        "artificial",
        "--shock",
        "--contact",
        "0.44",
        "--velocity",
        "0.689",
        "--duration",
        "4ms",
        "--before",
        "2",
        "--offset",
        "0.5",
        "--out",
        &p(&cih),
        "--truth",
        &p(&truth),
        "--json",
    ]);
    // 2 frames before, 100 after the shock, 101 + 2 in all.
    assert_eq!(r["frames"], 103);
    assert_eq!(r["direction"], "+x");
    let (w, h) = (r["width"].as_u64().unwrap(), r["height"].as_u64().unwrap());
    let base = [
        r["base"][0].as_f64().unwrap(),
        r["base"][1].as_f64().unwrap(),
    ];
    // The header read back.
    let info = ok_json(&["video", "info", &p(&cih), "--json"]);
    assert_eq!(info["frames"], 103);
    assert_eq!(info["bit_depth"], 8);
    assert_eq!(info["fps"], 25000.0);
    assert_eq!(
        (info["width"].as_u64(), info["height"].as_u64()),
        (Some(w), Some(h))
    );

    // Track from the base to 90 % of the way to the contact (691 px at 60 µm/px).
    let x1 = (base[0] + 0.9 * 0.56 * 0.6e-3 / 8.1e-3 / 60e-6) as u64;
    let out = dir.join("profiles.npz");
    ok_json(&[
        "track",
        &p(&cih),
        "--base",
        &format!("{},{}", base[0], base[1]),
        "--direction",
        "+x",
        "--roi",
        &format!("{},0,{x1},{h}", base[0] as u64),
        "--half-window",
        "27",
        "--whisker",
        "artificial",
        "--out",
        &p(&out),
        "--json",
    ]);
    let c = npz(&out, "curvature_per_m");
    let t_truth = csv_column(&truth, "time_s");
    let c_truth = csv_column(&truth, "curvature_per_m");
    assert_eq!(c.len(), t_truth.len());
    // Over the frames after the shock, the RMS error of the tracked C is within 35 % of the RMS of
    // the modal truth: the clamped cubic's own bias is ~22 % and the camera noise adds a few % (see
    // docs/video.md); a wrong sign, scale or pixel size would be ≥ 50 % off.
    let (mut e2, mut t2) = (0.0, 0.0);
    for k in 0..c.len() {
        if t_truth[k] > 0.2e-3 {
            assert!(c[[k]].is_finite(), "frame {k}");
            e2 += (c[[k]] - c_truth[k]).powi(2);
            t2 += c_truth[k].powi(2);
        }
    }
    assert!(
        (e2 / t2).sqrt() < 0.35,
        "relative RMS error {}",
        (e2 / t2).sqrt()
    );
    // `vibrissa torque` on the tracked profiles recomputes the same C and M from y_px (base,
    // direction and pixel size read from the file).
    let table = dir.join("torque.csv");
    let plot = dir.join("torque.png");
    let s = ok_json(&[
        "torque",
        &p(&out),
        "--whisker",
        "artificial",
        "--out",
        &p(&table),
        "--plot",
        &p(&plot),
        "--json",
    ]);
    assert_eq!(s["frames"], 103);
    let c2 = csv_column(&table, "curvature_per_m");
    let m2 = csv_column(&table, "torque_Nm");
    let t2 = csv_column(&table, "time_s");
    let ei = vibrissa::Whisker::artificial().bending_stiffness_base();
    for k in 0..c.len() {
        assert!(
            (c2[k] - c[[k]]).abs() <= 1e-9 * c[[k]].abs().max(1.0),
            "frame {k}"
        );
        assert!((m2[k] - ei * c2[k]).abs() <= 1e-12 * m2[k].abs().max(1e-12));
        assert!((t2[k] - k as f64 / 25000.0).abs() < 1e-12);
    }
    for name in ["torque.png", "torque-curvature.png"] {
        let bytes = std::fs::read(dir.join(name)).unwrap();
        assert_eq!(&bytes[..8], b"\x89PNG\r\n\x1a\n", "{name}");
    }
    // A calibration K scales M only; a smoothing of 1 pixel changes C a little.
    let table3 = dir.join("torque3.npz");
    ok_json(&[
        "torque",
        &p(&out),
        "--whisker",
        "artificial",
        "--calibration",
        "2e-3",
        "--reference",
        "0..2",
        "--out",
        &p(&table3),
        "--json",
    ]);
    let m3 = npz(&table3, "torque_Nm");
    let c3 = npz(&table3, "curvature_per_m");
    for k in 0..c.len() {
        assert!((m3[[k]] - 2e-3 * c3[[k]]).abs() <= 1e-12 * m3[[k]].abs().max(1e-15));
    }
}

#[test]
fn render_draws_profiles_from_an_npz() {
    // A straight whisker displaced by 3 pixels in the second snapshot: the barycenter of a column
    // moves by 3 pixels; written as 16-bit TIFF and as MRAW + CIHX.
    let dir = temp_dir();
    let dir = dir.path();
    let prof = dir.join("p.npz");
    let n = 50;
    let s: Vec<f64> = (0..n)
        .map(|k| 1.0 - 0.2 * k as f64 / (n - 1) as f64)
        .collect();
    let u: Vec<f64> = (0..2 * n)
        .map(|i| if i < n { 0.0 } else { 3.0 * 60e-6 })
        .collect();
    {
        let mut w = ndarray_npy::NpzWriter::new(std::fs::File::create(&prof).unwrap());
        w.add_array("time_s", &ndarray::arr1(&[0.0, 1e-3])).unwrap();
        w.add_array("s", &ndarray::Array1::from(s)).unwrap();
        w.add_array("U_m", &ndarray::Array2::from_shape_vec((2, n), u).unwrap())
            .unwrap();
        w.finish().unwrap();
    }
    let tif = dir.join("v.tif");
    let p = |x: &Path| x.to_str().unwrap().to_string();
    let r = ok_json(&[
        "render",
        "--whisker",
        "artificial",
        "--profiles",
        &p(&prof),
        "--size",
        "120x60",
        "--base",
        "5,25",
        "--bit-depth",
        "16",
        "--full-well",
        "0",
        "--read-noise",
        "0",
        "--out",
        &p(&tif),
        "--json",
    ]);
    assert_eq!(r["frames"], 2);
    assert_eq!(r["fps"], 1000.0);
    let frames = dir.join("f.npy");
    vibrissa(&[
        "video",
        "export",
        &p(&tif),
        "--frames",
        "0..2",
        "--out",
        &p(&frames),
    ])
    .ok();
    let a: ndarray::ArrayD<u16> = ndarray_npy::read_npy(&frames).unwrap();
    assert_eq!(a.shape(), &[2, 60, 120]);
    let bary = |f: usize, x: usize| {
        let bg = (0.05f64 * 65535.0).round();
        let (mut s0, mut s1) = (0.0, 0.0);
        for y in 0..60 {
            let v = a[[f, y, x]] as f64 - bg;
            s0 += v;
            s1 += v * y as f64;
        }
        s1 / s0
    };
    for x in [20, 60, 100] {
        assert!((bary(0, x) - 25.0).abs() < 0.01, "{}", bary(0, x));
        assert!((bary(1, x) - 28.0).abs() < 0.01, "{}", bary(1, x));
    }
    // The same as MRAW with an XML header, 12-bit, a dark whisker.
    let cihx = dir.join("v.cihx");
    ok_json(&[
        "render",
        "--whisker",
        "artificial",
        "--profiles",
        &p(&prof),
        "--bit-depth",
        "12",
        "--polarity",
        "dark",
        "--out",
        &p(&cihx),
        "--json",
    ]);
    let info = ok_json(&["video", "info", &p(&cihx), "--json"]);
    assert_eq!(info["bit_depth"], 12);
    assert_eq!(info["frames"], 2);
}

#[test]
fn render_and_torque_refuse_bad_input_with_status_2() {
    let dir = temp_dir();
    let dir = dir.path();
    let p = |x: &Path| x.to_str().unwrap().to_string();
    let out = p(&dir.join("v.cih"));
    let shock = [
        "render",
        "--whisker",
        "artificial",
        "--shock",
        "--velocity",
        "0.689",
    ];
    let with = |extra: &[&str]| -> Vec<String> {
        let mut v: Vec<String> = shock.iter().map(|s| s.to_string()).collect();
        for (flag, default) in [("--contact", "0.44"), ("--duration", "0.2ms")] {
            if !extra.contains(&flag) {
                v.extend([flag.to_string(), default.to_string()]);
            }
        }
        v.extend(extra.iter().map(|s| s.to_string()));
        v
    };
    let run = |args: Vec<String>| {
        let v: Vec<&str> = args.iter().map(String::as_str).collect();
        vibrissa(&v)
    };
    for (extra, needle) in [
        (vec!["--bit-depth", "10", "--out", &out], "--bit-depth"),
        (vec!["--blur=-1", "--out", &out], "blur"),
        (vec!["--duration", "10s", "--out", &out], "5e7"),
        (vec!["--contact", "1.5", "--out", &out], "contact"),
        (vec!["--whisker-level", "2", "--out", &out], "whisker level"),
        (
            vec!["--size", "0x10", "--base", "1,1", "--out", &out],
            "size",
        ),
        (vec!["--out", &p(&dir.join("v.mp4"))], "--out"),
        // FFV1 in AVI holds at most 1000 fps (the default is 25 kHz): the message names .mov.
        (vec!["--out", &p(&dir.join("v.avi"))], ".mov"),
        (
            vec!["--bit-depth", "12", "--out", &p(&dir.join("v.tif"))],
            "12",
        ),
    ] {
        let err = run(with(&extra)).usage_error();
        assert!(err.contains(needle), "{extra:?}: {err}");
    }
    // No source.
    vibrissa(&["render", "--whisker", "artificial", "--out", &out]).usage_error();
    // An NPZ whose U_m does not match s.
    let bad = dir.join("bad.npz");
    {
        let mut w = ndarray_npy::NpzWriter::new(std::fs::File::create(&bad).unwrap());
        w.add_array("time_s", &ndarray::arr1(&[0.0, 1e-3])).unwrap();
        w.add_array("s", &ndarray::arr1(&[1.0, 0.9, 0.8])).unwrap();
        w.add_array("U_m", &ndarray::Array2::<f64>::zeros((2, 2)))
            .unwrap();
        w.finish().unwrap();
    }
    let err = vibrissa(&[
        "render",
        "--whisker",
        "artificial",
        "--profiles",
        &p(&bad),
        "--out",
        &out,
    ])
    .usage_error();
    assert!(err.contains("U_m"), "{err}");
    // torque: a file that is not tracked profiles, a bad reference, no whisker.
    let err = vibrissa(&[
        "torque",
        &p(&bad),
        "--whisker",
        "artificial",
        "--out",
        &p(&dir.join("t.csv")),
    ])
    .usage_error();
    assert!(err.contains("x_px"), "{err}");
    vibrissa(&["torque", &p(&bad), "--out", &p(&dir.join("t.csv"))]).usage_error();
}

/// A tracked-profiles NPZ as `vibrissa track` writes it, for a whisker along +x from base (10, 40):
/// y_px(t, x) = 40 + across(t, a) with a = x − 10 pixels.
fn tracked_npz(path: &Path, times: &[f64], across: impl Fn(f64, f64) -> f64) {
    let lines: Vec<f64> = (10..211).map(f64::from).collect();
    let mut y = Vec::new();
    for &t in times {
        for &x in &lines {
            y.push(40.0 + across(t, x - 10.0));
        }
    }
    let mut w = ndarray_npy::NpzWriter::new(std::fs::File::create(path).unwrap());
    w.add_array("x_px", &ndarray::Array1::from(lines.clone()))
        .unwrap();
    w.add_array(
        "y_px",
        &ndarray::Array2::from_shape_vec((times.len(), lines.len()), y).unwrap(),
    )
    .unwrap();
    let frames: Vec<f64> = (0..times.len()).map(|i| i as f64).collect();
    w.add_array("frame", &ndarray::Array1::from(frames))
        .unwrap();
    w.add_array("time_s", &ndarray::Array1::from(times.to_vec()))
        .unwrap();
    w.add_array("base_px", &ndarray::arr1(&[10.0, 40.0]))
        .unwrap();
    w.add_array("direction", &ndarray::arr1(&[1.0, 0.0]))
        .unwrap();
    w.add_array("pixel_size_m", &ndarray::arr1(&[60e-6]))
        .unwrap();
    w.finish().unwrap();
}

#[test]
fn torque_with_the_whisking_correction_recovers_a_contact_bend() {
    // A whisker in rigid rotation, φ(t) = 0.05 sin(ωt + 0.3) (slow twin at 0.5 Hz, fast recording at
    // 15 Hz), touching an object from t = 0.1 s on, which adds U = q a² (C = 2q = 2.5 /m). The
    // correction of §2.2 removes the rigid motion: C ≈ 0 in free air and 2.5 /m in contact;
    // without it the rotation leaks into C.
    let dir = temp_dir();
    let dir = dir.path();
    let (slow, fast) = (dir.join("slow.npz"), dir.join("fast.npz"));
    let pixel = 60e-6;
    let q = 1.25; // 1/m
    let rigid = |w: f64, t: f64, a: f64| a * (0.05 * (w * t + 0.3).sin()).tan();
    let ws = 2.0 * std::f64::consts::PI * 0.5;
    let wf = 2.0 * std::f64::consts::PI * 15.0;
    let ts: Vec<f64> = (0..100).map(|i| i as f64 * 0.02).collect();
    tracked_npz(&slow, &ts, |t, a| rigid(ws, t, a));
    let tf: Vec<f64> = (0..200).map(|i| i as f64 * 1e-3).collect();
    tracked_npz(&fast, &tf, |t, a| {
        let bend = if t >= 0.1 {
            q * (a * pixel).powi(2) / pixel
        } else {
            0.0
        };
        rigid(wf, t, a) + bend
    });
    let p = |x: &Path| x.to_str().unwrap().to_string();
    let out = dir.join("c.csv");
    ok_json(&[
        "torque",
        &p(&fast),
        "--whisker",
        "artificial",
        "--whisking-reference",
        &p(&slow),
        "--free-until",
        "0.1",
        "--out",
        &p(&out),
        "--json",
    ]);
    let c = csv_column(&out, "curvature_per_m");
    let t = csv_column(&out, "time_s");
    for k in 0..c.len() {
        let expect = if t[k] >= 0.1 { 2.0 * q } else { 0.0 };
        assert!(
            (c[k] - expect).abs() < 0.1,
            "t {}: C = {} vs {expect}",
            t[k],
            c[k]
        );
    }
    // Without the correction (reference: frame 0) the rotation shows as a curvature.
    let plain = dir.join("plain.csv");
    ok_json(&[
        "torque",
        &p(&fast),
        "--whisker",
        "artificial",
        "--out",
        &p(&plain),
        "--json",
    ]);
    let c0 = csv_column(&plain, "curvature_per_m");
    let worst = c0
        .iter()
        .zip(&t)
        .map(|(c, &t)| (c - if t >= 0.1 { 2.0 * q } else { 0.0 }).abs())
        .fold(0.0f64, f64::max);
    assert!(worst > 1.0, "{worst}");
    // Bad: the slow twin on other lines, too few free frames, both --reference and the correction.
    let err = vibrissa(&[
        "torque",
        &p(&fast),
        "--whisker",
        "artificial",
        "--whisking-reference",
        &p(&slow),
        "--free-until",
        "0.002",
        "--out",
        &p(&out),
    ])
    .usage_error();
    assert!(err.contains("free-until"), "{err}");
    vibrissa(&[
        "torque",
        &p(&fast),
        "--whisker",
        "artificial",
        "--whisking-reference",
        &p(&slow),
        "--free-until",
        "0.1",
        "--reference",
        "0",
        "--out",
        &p(&out),
    ])
    .usage_error();
    let _ = vibrissa(&[
        "torque",
        &p(&fast),
        "--whisker",
        "artificial",
        "--free-until",
        "0.1",
        "--out",
        &p(&out),
    ])
    .usage_error();
}

/// Writes profiles U(s, t) = across(t, a) (m, a = arc from the base in m) for `vibrissa render`.
fn profiles_npz(path: &Path, times: &[f64], s: &[f64], across: impl Fn(f64, f64) -> f64) {
    let l = vibrissa::Whisker::artificial().length();
    let mut u = Vec::new();
    for &t in times {
        for &x in s {
            u.push(across(t, l * (1.0 - x)));
        }
    }
    let mut w = ndarray_npy::NpzWriter::new(std::fs::File::create(path).unwrap());
    w.add_array("time_s", &ndarray::Array1::from(times.to_vec()))
        .unwrap();
    w.add_array("s", &ndarray::Array1::from(s.to_vec()))
        .unwrap();
    w.add_array(
        "U_m",
        &ndarray::Array2::from_shape_vec((times.len(), s.len()), u).unwrap(),
    )
    .unwrap();
    w.finish().unwrap();
}

#[test]
fn track_with_the_whisking_correction_on_rendered_videos() {
    // The slow twin (0.5 Hz) and the fast recording (15 Hz, a contact bend U = q a² from 0.1 s on)
    // rendered without noise, both tracked; the fast one with --whisking-reference gives C ≈ 0 in
    // free air and 2q in contact.
    let dir = temp_dir();
    let dir = dir.path();
    let p = |x: &Path| x.to_str().unwrap().to_string();
    let s: Vec<f64> = (0..80).map(|k| 1.0 - 0.18 * k as f64 / 79.0).collect();
    let q = 1.25;
    let rigid = |w: f64, t: f64, a: f64| a * (0.05 * (w * t + 0.3).sin()).tan();
    let ws = 2.0 * std::f64::consts::PI * 0.5;
    let wf = 2.0 * std::f64::consts::PI * 15.0;
    let ts: Vec<f64> = (0..100).map(|i| i as f64 * 0.02).collect();
    let tf: Vec<f64> = (0..200).map(|i| i as f64 * 1e-3).collect();
    let (slow_p, fast_p) = (dir.join("slow_p.npz"), dir.join("fast_p.npz"));
    profiles_npz(&slow_p, &ts, &s, |t, a| rigid(ws, t, a));
    profiles_npz(&fast_p, &tf, &s, |t, a| {
        rigid(wf, t, a) + if t >= 0.1 { q * a * a } else { 0.0 }
    });
    let mut tracked = Vec::new();
    for (name, prof) in [("slow", &slow_p), ("fast", &fast_p)] {
        let video = dir.join(format!("{name}.cih"));
        ok_json(&[
            "render",
            "--whisker",
            "artificial",
            "--profiles",
            &p(prof),
            "--size",
            "240x90",
            "--base",
            "10,45",
            "--full-well",
            "0",
            "--read-noise",
            "0",
            "--out",
            &p(&video),
            "--json",
        ]);
        tracked.push(video);
    }
    let track_args = |video: &Path, out: &Path| -> Vec<String> {
        [
            "track",
            &p(video),
            "--base",
            "10,45",
            "--direction",
            "+x",
            "--roi",
            "10,0,225,90",
            "--half-window",
            "27",
            "--whisker",
            "artificial",
            "--out",
            &p(out),
            "--json",
        ]
        .iter()
        .map(|x| x.to_string())
        .collect()
    };
    let slow_npz = dir.join("slow.npz");
    let args = track_args(&tracked[0], &slow_npz);
    ok_json(&args.iter().map(String::as_str).collect::<Vec<_>>());
    let fast_npz = dir.join("fast.npz");
    let mut args = track_args(&tracked[1], &fast_npz);
    args.extend(
        [
            "--whisking-reference",
            &p(&slow_npz),
            "--free-until",
            "100ms",
        ]
        .iter()
        .map(|x| x.to_string()),
    );
    ok_json(&args.iter().map(String::as_str).collect::<Vec<_>>());
    let c = npz(&fast_npz, "curvature_per_m");
    for k in 0..200 {
        let expect = if tf[k] >= 0.1 { 2.0 * q } else { 0.0 };
        assert!(
            (c[[k]] - expect).abs() < 0.15,
            "t {}: C = {} vs {expect}",
            tf[k],
            c[[k]]
        );
    }
    // Without --whisker the correction cannot make a curvature: status 2.
    let mut args = track_args(&tracked[1], &fast_npz);
    let i = args.iter().position(|a| a == "--whisker").unwrap();
    args.drain(i..i + 2);
    args.extend(
        [
            "--whisking-reference",
            &p(&slow_npz),
            "--free-until",
            "100ms",
        ]
        .iter()
        .map(|x| x.to_string()),
    );
    vibrissa(&args.iter().map(String::as_str).collect::<Vec<_>>()).usage_error();
}

#[test]
fn quasi_static_push_is_tracked_back_to_table_2() {
    // U = V t Φ(s) (Table 2, fixed whisker, ε = 0.6): the base curvature is V t Φ''(1)/L², linear in
    // t. Tracked, C(t)/truth is the cubic fit's factor on Φ itself (computed here without any
    // image) for every frame: to 1 % without noise (8-bit rounding alone); within 8 % through the
    // noisy 8-bit camera (its noise shrinks |C| by a few %, docs/video.md).
    let dir = temp_dir();
    let dir = dir.path();
    let p = |x: &Path| x.to_str().unwrap().to_string();
    let w = vibrissa::Whisker::artificial();
    let shape = vibrissa::statics::QuasiStaticShape::fixed(0.6);
    let rate = vibrissa::statics::curvature_rate(&w, vibrissa::statics::Setup::Fixed, 0.6).unwrap();
    for (noise, tol) in [
        (["--full-well", "0", "--read-noise", "0"], 0.01),
        (["--seed", "3", "--read-noise", "1"], 0.08),
    ] {
        let cih = dir.join("qs.cih");
        let truth = dir.join("truth.csv");
        let mut args = vec![
            "render",
            "--whisker",
            "artificial",
            "--quasi-static",
            "--contact",
            "0.6",
            "--velocity",
            "0.5",
            "--duration",
            "2ms",
            "--before",
            "1",
            "--json",
        ];
        args.extend(noise);
        let (cs, ts) = (p(&cih), p(&truth));
        args.extend(["--out", &cs, "--truth", &ts]);
        let r = ok_json(&args);
        let base = [
            r["base"][0].as_f64().unwrap(),
            r["base"][1].as_f64().unwrap(),
        ];
        let h = r["height"].as_u64().unwrap();
        let arc_px = w.length() * 0.4 / 60e-6;
        let x1 = (base[0] + 0.9 * arc_px) as u64;
        let out = dir.join("p.npz");
        ok_json(&[
            "track",
            &cs,
            "--base",
            &format!("{},{}", base[0], base[1]),
            "--direction",
            "+x",
            "--roi",
            &format!("{},0,{x1},{h}", base[0] as u64),
            "--half-window",
            "27",
            "--whisker",
            "artificial",
            "--out",
            &p(&out),
            "--json",
        ]);
        let c = npz(&out, "curvature_per_m");
        let ct = csv_column(&truth, "curvature_per_m");
        let t = csv_column(&truth, "time_s");
        // The truth is Table 2's closed-form rate times the indentation V t.
        for k in 0..t.len() {
            assert!((ct[k] - 0.5 * rate * t[k].max(0.0)).abs() < 1e-9 * ct[k].abs().max(1e-9));
        }
        // The cubic's factor on Φ, on the tracked grid (1-px steps to the last tracked column).
        let a: Vec<f64> = (0..=(x1 - 1 - base[0] as u64))
            .map(|k| k as f64 * 60e-6)
            .collect();
        let phi: Vec<f64> = a
            .iter()
            .map(|&x| shape.value(1.0 - x / w.length()))
            .collect();
        let fit = vibrissa::track::ClampedCubic::fit(&a, &vibrissa::track::sliding_mean(&phi, 10))
            .unwrap();
        let factor = fit.base_curvature() / (shape.d2(1.0) / w.length().powi(2));
        for k in 0..t.len() {
            if t[k] > 0.3e-3 {
                let ratio = c[[k]] / ct[k];
                assert!(
                    (ratio / factor - 1.0).abs() < tol,
                    "{noise:?} t {}: tracked/truth {ratio}, cubic factor {factor}",
                    t[k]
                );
            }
        }
    }
}

#[test]
fn torque_refuses_a_direction_along_the_other_axis() {
    let dir = temp_dir();
    let dir = dir.path();
    let f = dir.join("t.npz");
    tracked_npz(&f, &[0.0, 1e-3], |_, _| 0.0);
    let p = |x: &Path| x.to_str().unwrap().to_string();
    let out = p(&dir.join("c.csv"));
    let err = vibrissa(&[
        "torque",
        &p(&f),
        "--whisker",
        "artificial",
        "--direction",
        "+y",
        "--out",
        &out,
    ])
    .usage_error();
    assert!(err.contains("direction"), "{err}");
    // The right axis, the other way: the base then lies past every line, nothing in front of it.
    vibrissa(&[
        "torque",
        &p(&f),
        "--whisker",
        "artificial",
        "--direction",
        "-x",
        "--out",
        &out,
    ])
    .usage_error();
}
