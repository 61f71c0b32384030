//! `vibrissa trace` on a real recording (issue 13, part 5): the longest whisker of WhiskiWrap's
//! `test_video2.mp4` (a head-fixed mouse, back-lit, MPEG-4, 320 × 240; see
//! `../shared/testdata/whiskiwrap/README.md`), over frames 40..100, where the pad moves slowly and
//! the whisker was checked by eye on the frames and on the `--plot` overlays (docs/video.md, "On
//! real data"): visible in every one of these frames, about 200 px long, running toward +x from its
//! base at (50, 193), under the pole's tip. Skipped (and said so) without the recording or FFmpeg.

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
