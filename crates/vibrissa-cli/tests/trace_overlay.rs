//! `vibrissa trace --plot` and `--overlay`: the traced curves drawn on the frames, checked pixel by
//! pixel against the frames themselves (read back from the TIFF) and the traced points of the NPZ:
//! the pixels under the curve carry the whisker's colour, every pixel at least 1.5 px from the traced
//! polyline equals the frame.

mod common;

use common::{have_ffmpeg, temp_dir, vibrissa_in};
use ndarray::ArrayD;
use ndarray_npy::NpzReader;
use std::path::Path;

const SCENE: &str = r#"
width = 160
height = 120
frames = 5

[[whisker]]
base = [12.0, 40.0]
angle_deg = -10.0
length_px = 120.0
curvature_per_px = 0.003
half_width_px = [1.5, 0.8]
amplitude_deg = 5.0
frequency_hz = 25.0

[[whisker]]
base = [12.0, 90.0]
angle_deg = 15.0
length_px = 110.0
curvature_per_px = -0.002
half_width_px = [1.5, 0.8]
"#;

/// Whisker colours 0 and 1 of `vibrissa_io::overlay::COLOURS`, as the help of --plot names them
/// (red, green).
const RED: [u8; 3] = [255, 40, 40];
const GREEN: [u8; 3] = [40, 230, 40];

fn load(path: &Path, name: &str) -> ArrayD<f64> {
    let mut npz = NpzReader::new(std::fs::File::open(path).unwrap()).unwrap();
    npz.by_name(name).unwrap()
}

/// The frames of a recording, read by `vibrissa video export` into a `.npy` of 8-bit samples.
fn frames_of(dir: &Path, video: &str) -> Vec<image::GrayImage> {
    let npy = dir.join(format!("{video}.npy"));
    vibrissa_in(
        dir,
        &["video", "export", video, "--out", npy.to_str().unwrap()],
    )
    .ok();
    let a: ndarray::Array3<u8> =
        ndarray_npy::ReadNpyExt::read_npy(std::fs::File::open(&npy).unwrap()).unwrap();
    let (n, h, w) = a.dim();
    (0..n)
        .map(|j| {
            let v: Vec<u8> = a.index_axis(ndarray::Axis(0), j).iter().copied().collect();
            image::GrayImage::from_raw(w as u32, h as u32, v).unwrap()
        })
        .collect()
}

/// Distance from (px, py) to the polyline through the finite points (x, y).
fn polyline_distance(px: f64, py: f64, x: &[f64], y: &[f64]) -> f64 {
    let pts: Vec<(f64, f64)> = x
        .iter()
        .zip(y)
        .filter(|p| p.0.is_finite() && p.1.is_finite())
        .map(|(&a, &b)| (a, b))
        .collect();
    let mut best = f64::INFINITY;
    for w in pts.windows(2) {
        let ((ax, ay), (bx, by)) = (w[0], w[1]);
        let (dx, dy) = (bx - ax, by - ay);
        let t =
            (((px - ax) * dx + (py - ay) * dy) / (dx * dx + dy * dy).max(1e-12)).clamp(0.0, 1.0);
        best = best.min((px - ax - t * dx).hypot(py - ay - t * dy));
    }
    if pts.len() == 1 {
        best = (px - pts[0].0).hypot(py - pts[0].1);
    }
    best
}

/// Checks one drawn frame: its size, the colour at each traced point's pixel, the frame's grey
/// 1.5 px or more away from every curve.
fn check_drawn(img: &image::RgbImage, frame: &image::GrayImage, curves: &[(Vec<f64>, Vec<f64>)]) {
    assert_eq!(img.dimensions(), frame.dimensions());
    let colours = [RED, GREEN];
    let mut coloured = 0;
    for (k, (x, y)) in curves.iter().enumerate() {
        for (&px, &py) in x.iter().zip(y) {
            if !px.is_finite() {
                continue;
            }
            let p = img.get_pixel(px.round() as u32, py.round() as u32).0;
            // Where two curves pass through one pixel the later one is drawn.
            assert!(
                p == colours[k] || colours.contains(&p),
                "whisker {k} at ({px}, {py}): {p:?}"
            );
            coloured += 1;
        }
    }
    assert!(coloured > 150, "{coloured} traced points");
    let mut kept = 0;
    for (xx, yy, p) in img.enumerate_pixels() {
        let far = curves
            .iter()
            .all(|(x, y)| polyline_distance(xx as f64, yy as f64, x, y) >= 1.5);
        if far {
            let g = frame.get_pixel(xx, yy).0[0];
            assert_eq!(p.0, [g, g, g], "pixel ({xx}, {yy})");
            kept += 1;
        }
    }
    assert!(kept > 160 * 120 / 2);
}

fn curves_of(npz: &Path, frame: usize) -> Vec<(Vec<f64>, Vec<f64>)> {
    let (x, y) = (load(npz, "x_px"), load(npz, "y_px"));
    (0..x.shape()[0])
        .map(|k| {
            let n = x.shape()[2];
            (
                (0..n).map(|i| x[[k, frame, i]]).collect(),
                (0..n).map(|i| y[[k, frame, i]]).collect(),
            )
        })
        .collect()
}

#[test]
fn plotted_frames_show_the_traced_curves_over_the_frame() {
    let dir = temp_dir();
    let d = dir.path();
    std::fs::write(d.join("pad.toml"), SCENE).unwrap();
    vibrissa_in(d, &["render", "--pad", "pad.toml", "--out", "pad.tif"]).ok();
    std::fs::create_dir(d.join("plots")).unwrap();
    let t = vibrissa_in(
        d,
        &[
            "trace",
            "pad.tif",
            "--base",
            "12,40",
            "--base",
            "12,90",
            "-o",
            "traced.npz",
            "--plot",
            "0,3",
            "--plot-to",
            "plots",
            "--overlay",
            "strip.png",
            "--json",
        ],
    )
    .json();
    let drawn: Vec<String> = t["drawn"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_str().unwrap().to_string())
        .collect();
    assert_eq!(drawn.len(), 3, "{drawn:?}");
    let pages = frames_of(d, "pad.tif");
    let npz = d.join("traced.npz");
    for j in [0, 3] {
        let img = image::open(d.join(format!("plots/frame-{j:06}.png")))
            .unwrap()
            .to_rgb8();
        check_drawn(&img, &pages[j], &curves_of(&npz, j));
    }
    // The strip: the 5 frames side by side (fewer than 8), each drawn.
    let strip = image::open(d.join("strip.png")).unwrap().to_rgb8();
    assert_eq!(strip.dimensions(), (5 * 160, 120));
    for (j, page) in pages.iter().enumerate() {
        let part = image::imageops::crop_imm(&strip, 160 * j as u32, 0, 160, 120).to_image();
        check_drawn(&part, page, &curves_of(&npz, j));
    }
    // A prefix instead of a folder; a frame that was not traced is refused.
    vibrissa_in(
        d,
        &[
            "trace",
            "pad.tif",
            "--base",
            "12,40",
            "-o",
            "t2.npz",
            "--plot",
            "4",
            "--plot-to",
            "check",
        ],
    )
    .ok();
    assert!(d.join("check-000004.png").is_file());
    let err = vibrissa_in(
        d,
        &[
            "trace", "pad.tif", "--base", "12,40", "-o", "t3.npz", "--frames", "0..3", "--plot",
            "4",
        ],
    )
    .usage_error();
    assert!(err.contains("--plot"), "{err}");
    let err = vibrissa_in(
        d,
        &[
            "trace",
            "pad.tif",
            "--base",
            "12,40",
            "-o",
            "t4.npz",
            "--overlay",
            "over.txt",
        ],
    )
    .usage_error();
    assert!(err.contains("--overlay"), "{err}");
}

#[test]
fn the_overlay_video_is_the_frames_with_the_curves_in_white_or_black() {
    let dir = temp_dir();
    let d = dir.path();
    std::fs::write(d.join("pad.toml"), SCENE).unwrap();
    vibrissa_in(d, &["render", "--pad", "pad.toml", "--out", "pad.tif"]).ok();
    // A TIFF overlay needs no FFmpeg; the FFV1 .avi is lossless, so it reads back the same (a video
    // container needs a frame rate, which the TIFF does not store: --fps).
    let mut outs = vec!["over.tif"];
    if have_ffmpeg("the_overlay_video_is_the_frames_with_the_curves_in_white_or_black (.avi)") {
        outs.push("over.avi");
    }
    for out in outs {
        vibrissa_in(
            d,
            &[
                "trace",
                "pad.tif",
                "--fps",
                "500",
                "--base",
                "12,40",
                "--base",
                "12,90",
                "-o",
                "traced.npz",
                "--overlay",
                out,
            ],
        )
        .ok();
        // Both read back through `video export`.
        let drawn = frames_of(d, out);
        let frames = frames_of(d, "pad.tif");
        assert_eq!(drawn.len(), 5, "{out}");
        let npz = d.join("traced.npz");
        for j in 0..5 {
            let curves = curves_of(&npz, j);
            // The whiskers are bright (the renderer's default): the curves are black.
            for (x, y) in &curves {
                for (&px, &py) in x.iter().zip(y) {
                    if px.is_finite() {
                        let v = drawn[j].get_pixel(px.round() as u32, py.round() as u32).0[0];
                        assert_eq!(v, 0, "{out} frame {j} at ({px}, {py})");
                    }
                }
            }
            for (xx, yy, p) in drawn[j].enumerate_pixels() {
                if curves
                    .iter()
                    .all(|(x, y)| polyline_distance(xx as f64, yy as f64, x, y) >= 1.5)
                {
                    assert_eq!(p.0, frames[j].get_pixel(xx, yy).0, "{out} ({xx}, {yy})");
                }
            }
        }
    }
}
