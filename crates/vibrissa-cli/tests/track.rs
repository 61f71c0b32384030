//! `vibrissa track` on a synthetic recording written with the MRAW writer: a Gaussian-profile
//! whisker along +x bending as y = 40 + c2(t)·a², whose sub-pixel positions and base curvature
//! 2·c2/p (pixel size p) are known exactly.

mod common;

use common::{temp_dir, vibrissa};
use std::path::Path;
use vibrissa_io::video::{Frame, VideoFormat, VideoMetadata, mraw};

const W: usize = 300;
const H: usize = 80;
const BASE_X: f64 = 10.0;
const PIXEL: f64 = 60e-6;

fn c2_of(k: usize) -> f64 {
    k as f64 * 4e-5
}

fn centre(k: usize, x: f64) -> Option<f64> {
    let a = x - BASE_X;
    (a >= 0.0).then_some(40.0 + c2_of(k) * a * a)
}

/// A frame of a Gaussian-profile line (σ = 1.6 px, 200 above a level of 12) at y = line(x).
fn render_line(line: impl Fn(f64) -> Option<f64>) -> Frame {
    let mut px = Vec::with_capacity(W * H);
    for y in 0..H {
        for x in 0..W {
            let g =
                line(x as f64).map_or(0.0, |c| (-(y as f64 - c).powi(2) / (2.0 * 1.6 * 1.6)).exp());
            px.push((12.0 + 200.0 * g).round() as u16);
        }
    }
    Frame::from_pixels(W, H, px).unwrap()
}

fn render(k: usize) -> Frame {
    render_line(|x| centre(k, x))
}

fn array(npz: &mut ndarray_npy::NpzReader<std::fs::File>, name: &str) -> ndarray::ArrayD<f64> {
    npz.by_name(name).unwrap_or_else(|e| panic!("{name}: {e}"))
}

#[test]
fn track_recovers_positions_and_base_curvature() {
    let dir = temp_dir();
    let dir = dir.path();
    let cih = dir.join("bend.cih");
    let mut meta = VideoMetadata::new(VideoFormat::Mraw, W, H, 0, 8);
    meta.fps = Some(1000.0);
    mraw::write_mraw(&cih, &meta, (0..6).map(render)).unwrap();
    let out = dir.join("profiles.npz");
    let plot = dir.join("profiles.png");
    let summary = vibrissa(&[
        "track",
        cih.to_str().unwrap(),
        "--base",
        "10,40",
        "--direction",
        "+x",
        "--roi",
        "10,0,300,80",
        "--pixel-size",
        "60um",
        "--reference",
        "0",
        "--whisker",
        "artificial",
        "--out",
        out.to_str().unwrap(),
        "--json",
        "--plot",
        plot.to_str().unwrap(),
    ])
    .json();
    assert_eq!(summary["frames"], 6);
    let mut npz = ndarray_npy::NpzReader::new(std::fs::File::open(&out).unwrap()).unwrap();
    let x = array(&mut npz, "x_px");
    let y = array(&mut npz, "y_px");
    assert_eq!(x.shape(), &[290]);
    assert_eq!(y.shape(), &[6, 290]);
    // Positions within 0.03 px of the drawn centre wherever the line is inside the frame.
    for k in 0..6 {
        for (j, &xc) in x.iter().enumerate() {
            let c = centre(k, xc).unwrap();
            if c < 74.0 {
                let e = y[[k, j]] - c;
                assert!(e.abs() < 0.03, "frame {k}, x {xc}: error {e} px");
            }
        }
    }
    let t = array(&mut npz, "time_s");
    assert!((t[[5]] - 0.005).abs() < 1e-15);
    let c = array(&mut npz, "curvature_per_m");
    let m = array(&mut npz, "torque_Nm");
    let ei = vibrissa::Whisker::artificial().bending_stiffness_base();
    assert!(c[[0]].abs() < 1.0, "reference frame: C = {}", c[[0]]);
    for k in 1..6 {
        // The parabola leaves the frame (y > 74) in the later frames: those columns are NaN and the
        // fit uses the rest. C = 2·c2/p within 2 %.
        let exact = 2.0 * c2_of(k) / PIXEL;
        assert!(
            (c[[k]] / exact - 1.0).abs() < 0.02,
            "frame {k}: C = {}, expected {exact}",
            c[[k]]
        );
        assert!((m[[k]] - ei * c[[k]]).abs() <= 1e-12 * m[[k]].abs());
    }
    let s = array(&mut npz, "s");
    assert_eq!(s[[0]], 1.0);
    let u = array(&mut npz, "U_m");
    assert_eq!(u.shape()[0], 6);
    // --plot: the profiles, C(t) and M(t) as decodable PNG images.
    for name in [
        "profiles.png",
        "profiles-curvature.png",
        "profiles-torque.png",
    ] {
        let bytes = std::fs::read(dir.join(name)).unwrap();
        assert_eq!(&bytes[..8], b"\x89PNG\r\n\x1a\n", "{name}");
        let img = image::load_from_memory(&bytes).unwrap();
        assert!(img.width() > 100 && img.height() > 100, "{name}");
    }
}

#[test]
fn track_refuses_bad_flags_with_status_2() {
    let dir = temp_dir();
    let dir = dir.path();
    let cih = dir.join("b.cih");
    mraw::write_mraw(
        &cih,
        &VideoMetadata::new(VideoFormat::Mraw, W, H, 0, 8),
        (0..2).map(render),
    )
    .unwrap();
    let out = dir.join("p.npz");
    let run = |extra: &[&str]| {
        let mut args = vec![
            "track",
            cih.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
        ];
        args.extend_from_slice(extra);
        vibrissa(&args)
    };
    for (extra, needle) in [
        (
            &[
                "--base",
                "10,40",
                "--direction",
                "up",
                "--roi",
                "10,0,300,80",
            ][..],
            "direction",
        ),
        (
            &["--base", "10", "--direction", "+x", "--roi", "10,0,300,80"][..],
            "--base",
        ),
        (
            &[
                "--base",
                "10,40",
                "--direction",
                "+x",
                "--roi",
                "10,0,400,80",
            ][..],
            "roi",
        ),
        (
            &[
                "--base",
                "10,40",
                "--direction",
                "+x",
                "--roi",
                "10,0,300,80",
                "--whisker",
                "artificial",
            ][..],
            "--pixel-size",
        ),
        (
            &[
                "--base",
                "10,40",
                "--direction",
                "+x",
                "--roi",
                "10,0,300,80",
                "--reference",
                "5..9",
            ][..],
            "--reference",
        ),
    ] {
        let err = run(extra).usage_error();
        assert!(err.contains(needle), "{extra:?}: {err}");
    }
    assert!(!out.exists());
}

#[test]
fn track_follows_the_wave_front_of_a_shock() {
    // A straight whisker (the profile at the shock, frame 0) and a dip of 2 px (σ = 8 px) moving
    // toward the base by 30 px per frame: the front is the dip's centre.
    let dip = |k: usize| 250.0 - 30.0 * k as f64;
    let frame = |k: usize| {
        render_line(|x| {
            let dip = if k == 0 {
                0.0
            } else {
                2.0 * (-(x - dip(k)).powi(2) / 128.0).exp()
            };
            (x >= BASE_X).then_some(40.0 - dip)
        })
    };
    let dir = temp_dir();
    let dir = dir.path();
    let cih = dir.join("shock.cih");
    let mut meta = VideoMetadata::new(VideoFormat::Mraw, W, H, 0, 8);
    meta.fps = Some(20_000.0);
    meta.pixel_size_m = Some(PIXEL);
    mraw::write_mraw(&cih, &meta, (0..6).map(frame)).unwrap();
    let out = dir.join("front.npz");
    vibrissa(&[
        "track",
        cih.to_str().unwrap(),
        "--base",
        "10,40",
        "--direction",
        "+x",
        "--roi",
        "10,0,300,80",
        "--shock",
        "0",
        "--out",
        out.to_str().unwrap(),
    ])
    .ok();
    let mut npz = ndarray_npy::NpzReader::new(std::fs::File::open(&out).unwrap()).unwrap();
    let pos = array(&mut npz, "front_arc_m");
    let t = array(&mut npz, "front_time_s");
    assert_eq!(pos.shape(), &[6]);
    for k in 1..6 {
        // Arc length exceeds x − x_base by < 0.1 px over the dip's flanks; the pixel scale comes
        // from the header (Pixel Size(m)).
        let expected = (dip(k) - BASE_X) * PIXEL;
        assert!(
            (pos[[k]] - expected).abs() < 0.3 * PIXEL,
            "frame {k}: {} vs {expected}",
            pos[[k]]
        );
        assert!((t[[k]] - k as f64 / 20_000.0).abs() < 1e-15);
    }
}

/// `--background median` on a whisker that does not move subtracts the whisker itself: `track`
/// says so on stderr (and in `background_contrast_kept`); on a whisker that moves across the frame
/// the median is the background and nothing is said.
#[test]
fn a_median_background_that_removes_the_whisker_is_warned_about() {
    let dir = temp_dir();
    let dir = dir.path();
    let mut meta = VideoMetadata::new(VideoFormat::Mraw, W, H, 0, 8);
    meta.fps = Some(1000.0);
    let still = dir.join("still.cih");
    mraw::write_mraw(&still, &meta, (0..9).map(|_| render(0))).unwrap();
    let moving = dir.join("moving.cih");
    mraw::write_mraw(
        &moving,
        &meta,
        (0..9).map(|k| render_line(move |x| (x >= BASE_X).then_some(12.0 + 6.0 * k as f64))),
    )
    .unwrap();
    let track = |video: &Path| {
        let out = dir.join("out.npz");
        vibrissa(&[
            "track",
            video.to_str().unwrap(),
            "--base",
            "10,40",
            "--direction",
            "+x",
            "--background",
            "median",
            "--out",
            out.to_str().unwrap(),
            "--json",
        ])
        .ok()
    };
    let run = track(&still);
    assert!(
        run.stderr.contains("warning") && run.stderr.contains("--background median"),
        "{}",
        run.stderr
    );
    let v: serde_json::Value = serde_json::from_str(&run.stdout).unwrap();
    // The line (200 grey levels above 12) is gone; what is left is rounding, far below half.
    assert!(v["background_contrast_kept"].as_f64().unwrap() < 0.1, "{v}");
    let run = track(&moving);
    assert!(!run.stderr.contains("warning"), "{}", run.stderr);
    let v: serde_json::Value = serde_json::from_str(&run.stdout).unwrap();
    assert!(v["background_contrast_kept"].as_f64().unwrap() > 0.9, "{v}");
    // The window matched to the line's section (σ = 1.6 px: a quarter of its height 2.7 px away).
    assert_eq!(v["half_window"].as_u64(), Some(3), "{v}");
    for bad in ["0", "wide", "-2"] {
        let err = vibrissa(&[
            "track",
            still.to_str().unwrap(),
            "--base",
            "10,40",
            "--direction",
            "+x",
            "--half-window",
            bad,
            "--out",
            dir.join("bad.npz").to_str().unwrap(),
        ])
        .usage_error();
        assert!(err.contains("--half-window"), "{bad}: {err}");
    }
}
