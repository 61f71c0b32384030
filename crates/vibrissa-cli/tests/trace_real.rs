//! `vibrissa trace` on a real recording (issue 13, part 5): the longest whisker of WhiskiWrap's
//! `test_video2.mp4` (a head-fixed mouse, back-lit, MPEG-4, 320 × 240; see
//! `../shared/testdata/whiskiwrap/README.md`), over frames 40..100, where the pad moves slowly and
//! the whisker was checked by eye on the frames and on the `--plot` overlays (docs/video.md, "On
//! real data"): visible in every one of these frames, about 200 px long, running toward +x from its
//! base at (50, 193), under the pole's tip. And the whole-pad mode (`--seed-line`) over all 300
//! frames of `test_video_10s.mp4` (640 × 480), against properties that do not come from the
//! tracer's output. Skipped (and said so) without the recordings or FFmpeg.

mod common;

use common::{have_ffmpeg, shared_testdata, temp_dir, vibrissa_in};
use ndarray::ArrayD;
use ndarray_npy::NpzReader;

fn load(path: &std::path::Path, name: &str) -> ArrayD<f64> {
    let mut npz = NpzReader::new(std::fs::File::open(path).unwrap()).unwrap();
    npz.by_name(name).unwrap()
}

#[test]
fn the_longest_whisker_of_a_real_recording_is_followed_without_jumps() {
    let test = "the_longest_whisker_of_a_real_recording_is_followed_without_jumps";
    let Some(data) = shared_testdata("whiskiwrap", test) else {
        return;
    };
    if !have_ffmpeg(test) {
        return;
    }
    let dir = temp_dir();
    let video = data.join("test_video2.mp4");
    vibrissa_in(
        dir.path(),
        &[
            "trace",
            video.to_str().unwrap(),
            "--base",
            "50,193",
            "--direction",
            "0",
            "--base-follow",
            "15",
            "--frames",
            "40..100",
            "-o",
            "t.npz",
        ],
    )
    .ok();
    let npz = dir.path().join("t.npz");
    let (lost, length, angle) = (
        load(&npz, "lost"),
        load(&npz, "length_px"),
        load(&npz, "angle_deg"),
    );
    let (x, y) = (load(&npz, "x_px"), load(&npz, "y_px"));
    let frames = lost.shape()[1];
    assert_eq!(frames, 60);
    // Visible in every frame (checked by eye): traced in at least 90 % of them.
    let traced = (0..frames).filter(|&i| lost[[0, i]] < 0.5).count();
    assert!(traced * 10 >= frames * 9, "traced in {traced} of {frames}");
    // The whisker points toward +x from a face on the left: its base angle stays within the
    // range a mouse's whisker sweeps (±60° about the image axis it lies along here).
    for i in 0..frames {
        let a = angle[[0, i]];
        assert!(a.is_nan() || a.abs() < 60.0, "frame {i}: angle {a}");
    }
    // Half of its visible ~200 px at least, in the median frame.
    let mut l: Vec<f64> = (0..frames)
        .map(|i| length[[0, i]])
        .filter(|v| v.is_finite())
        .collect();
    l.sort_by(f64::total_cmp);
    assert!(l[l.len() / 2] >= 100.0, "median length {}", l[l.len() / 2]);
    // The same whisker from frame to frame: its point 20 px and 50 px from the base moves by
    // less than 2 px between consecutive traced frames (its neighbours lie 4–5 px away there, so a
    // jump to one would move it by more; the pad moves slowly in these frames).
    for a in [20, 50] {
        for i in 1..frames {
            let (x0, y0, x1, y1) = (
                x[[0, i - 1, a]],
                y[[0, i - 1, a]],
                x[[0, i, a]],
                y[[0, i, a]],
            );
            if [x0, y0, x1, y1].iter().all(|v| v.is_finite()) {
                let d = (x1 - x0).hypot(y1 - y0);
                assert!(
                    d < 2.0,
                    "arc {a}: frame {} -> {}: moved {d:.2} px",
                    i - 1,
                    i
                );
            }
        }
    }
}

/// Where the curve (x, y) first crosses the horizontal line y = `line_y` going down the curve (the
/// x of the crossing, interpolated), if it does.
fn crossing_x(x: &[f64], y: &[f64], line_y: f64) -> Option<f64> {
    let n = y.iter().take_while(|v| v.is_finite()).count();
    (1..n).find_map(|i| {
        let (a, b) = (y[i - 1] - line_y, y[i] - line_y);
        (a <= 0.0 && b > 0.0).then(|| x[i - 1] + (x[i] - x[i - 1]) * (-a / (b - a)))
    })
}

#[test]
fn the_whole_pad_of_a_real_recording_is_found_on_its_seed_line() {
    // test_video_10s: whiskers hang from the face at the top left; the seed line y = 150 from
    // x = 95 to 265 crosses the pad ~20–40 px below the face (and not the bar, which lies to the
    // right of x = 300 at that height); --direction -90 (down the screen) is the outward side.
    // The settings of docs/video.md, "Whole pads". All 300 frames (a few seconds in the dev build).
    let test = "the_whole_pad_of_a_real_recording_is_found_on_its_seed_line";
    let Some(data) = shared_testdata("whiskiwrap", test) else {
        return;
    };
    if !have_ffmpeg(test) {
        return;
    }
    let (line_y, line_x0, line_x1) = (150.0, 95.0, 265.0);
    let (width, height) = (640.0, 480.0);
    let dir = temp_dir();
    let video = data.join("test_video_10s.mp4");
    vibrissa_in(
        dir.path(),
        &[
            "trace",
            video.to_str().unwrap(),
            "--seed-line",
            "95,150:265,150",
            "--direction",
            "-90",
            "--min-contrast",
            "5",
            "--max-motion",
            "15",
            "-o",
            "pad.npz",
        ],
    )
    .ok();
    let npz = dir.path().join("pad.npz");
    let (x, y, arc) = (load(&npz, "x_px"), load(&npz, "y_px"), load(&npz, "arc_px"));
    let (length, lost) = (load(&npz, "length_px"), load(&npz, "lost"));
    let (nw, nf, np) = (x.shape()[0], x.shape()[1], x.shape()[2]);
    assert_eq!(nf, 300);
    // By eye about ten whiskers cross the line in frame 0 (some faint): at least 3 found, and no
    // more than are there.
    assert!((3..=12).contains(&nw), "{nw} whiskers");
    let mut traced = vec![0usize; nw];
    for k in 0..nw {
        for j in 0..nf {
            let xs: Vec<f64> = (0..np).map(|i| x[[k, j, i]]).collect();
            let ys: Vec<f64> = (0..np).map(|i| y[[k, j, i]]).collect();
            let n = xs.iter().take_while(|v| v.is_finite()).count();
            // NaN exactly where lost: no points, no length; else the points are a prefix of the
            // arc grid that ends within one spacing of the length, NaN after.
            assert!(
                xs[n..].iter().chain(&ys[n..]).all(|v| v.is_nan()),
                "{k} {j}"
            );
            assert!(ys[..n].iter().all(|v| v.is_finite()), "{k} {j}");
            if lost[[k, j]] > 0.5 {
                assert!(
                    n == 0 && length[[k, j]].is_nan(),
                    "whisker {k} frame {j} lost"
                );
                continue;
            }
            traced[k] += 1;
            let l = length[[k, j]];
            assert!(n > 0 && l.is_finite(), "whisker {k} frame {j}: length {l}");
            assert!(
                arc[n - 1] <= l + 1e-9 && (n == np || l < arc[n]),
                "{k} {j}: {l}"
            );
            // Every point inside the frame (pixel centres at integers).
            for i in 0..n {
                assert!(
                    (-0.5..=width - 0.5).contains(&xs[i]) && (-0.5..=height - 0.5).contains(&ys[i]),
                    "whisker {k} frame {j}: point ({}, {}) outside the frame",
                    xs[i],
                    ys[i]
                );
            }
            // Found on the seed line: its base (first point) on the face's side of the line, its
            // tip on the outer side, and it crosses the line within the line's extent.
            assert!(ys[0] <= line_y + 0.5, "{k} {j}: base at y = {}", ys[0]);
            assert!(
                ys[n - 1] >= line_y - 0.5,
                "{k} {j}: tip at y = {}",
                ys[n - 1]
            );
            let c = crossing_x(&xs, &ys, line_y);
            assert!(
                c.is_some_and(|c| (line_x0 - 1.0..=line_x1 + 1.0).contains(&c)),
                "whisker {k} frame {j}: crossing {c:?}"
            );
        }
    }
    // Different whiskers are different curves: in every frame their crossings of the line stand
    // apart by more than a whisker's width (2 px; the detector merges maxima within 1 px, and a
    // whisker taken twice would cross at the same place), in the order of the first frame (the
    // linking keeps the order along the line).
    for j in 0..nf {
        let cross: Vec<(usize, f64)> = (0..nw)
            .filter(|&k| lost[[k, j]] < 0.5)
            .map(|k| {
                let xs: Vec<f64> = (0..np).map(|i| x[[k, j, i]]).collect();
                let ys: Vec<f64> = (0..np).map(|i| y[[k, j, i]]).collect();
                (k, crossing_x(&xs, &ys, line_y).unwrap())
            })
            .collect();
        for w in cross.windows(2) {
            assert!(
                w[1].1 - w[0].1 > 2.0,
                "frame {j}: whiskers {} and {} cross the line at {:.2} and {:.2}",
                w[0].0,
                w[1].0,
                w[0].1,
                w[1].1
            );
        }
    }
    // The longest whisker (by its median traced length, ~180 px) is visible in every frame
    // (looked at on --plot and --overlay frames, through the whisking bout of frames 56–125): it
    // is found in at least two thirds of the frames. The bout moves the whiskers by more than
    // the gate between frames, where the mode loses them (docs/video.md: 255 of 300 measured).
    let median = |k: usize| {
        let mut v: Vec<f64> = (0..nf)
            .map(|j| length[[k, j]])
            .filter(|l| l.is_finite())
            .collect();
        v.sort_by(f64::total_cmp);
        v.get(v.len() / 2).copied().unwrap_or(0.0)
    };
    let longest = (0..nw)
        .max_by(|&a, &b| median(a).total_cmp(&median(b)))
        .unwrap();
    eprintln!(
        "pad: {nw} whiskers, traced in {traced:?} of {nf} frames; the longest ({longest}, median \
         {:.0} px) in {}",
        median(longest),
        traced[longest]
    );
    assert!(
        median(longest) > 150.0,
        "longest median {}",
        median(longest)
    );
    assert!(
        traced[longest] * 3 >= nf * 2,
        "the longest whisker traced in {} of {nf} frames",
        traced[longest]
    );
}
