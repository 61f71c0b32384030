//! The tracer against rendered pads, whose centre lines are known by construction (`render::pad`).

use super::*;
use crate::render::{
    Camera, Centerline, CurvatureLaw, PadRenderer, PadScene, PadWhisker, WhiskerShape,
};

fn shape(x: f64, y: f64, angle: f64, len: f64, k: f64) -> WhiskerShape {
    WhiskerShape {
        base_x: x,
        base_y: y,
        angle_deg: angle,
        length_px: len,
        curvature: CurvatureLaw {
            base_per_px: k,
            slope_per_px2: 0.0,
        },
        base_half_width_px: 1.5,
        tip_half_width_px: 0.8,
    }
}

/// The paper's camera (8-bit, 10 000 e⁻ full well, 1 DN read noise) with the levels of a polarity.
fn scene(dark: bool, whiskers: Vec<WhiskerShape>, w: usize, h: usize) -> PadScene {
    let mut camera = Camera::paper(w, h);
    camera.seed = 3;
    let (mut gradient, mut vignette) = ([0.0, 0.0], 0.0);
    if dark {
        camera.background = 0.8;
        camera.whisker = 0.1;
        gradient = [0.15, -0.1];
        vignette = 0.2;
    }
    PadScene {
        camera,
        fps: 500.0,
        gradient,
        vignette,
        whiskers: whiskers.into_iter().map(PadWhisker::still).collect(),
        face: None,
    }
}

/// RMS and largest normal distance of the traced points to a true centre line, and the fraction of
/// its length traced.
fn errors(t: &Traced, truth: &Centerline) -> (f64, f64, f64) {
    let mut ss = 0.0;
    let mut worst = 0.0f64;
    let mut a = 0.0;
    let mut n = 0;
    for (&x, &y) in t.x.iter().zip(&t.y) {
        let (arc, u) = truth.nearest(x, y, a);
        a = arc;
        // Beyond the tip the distance is to the end point, not across.
        let d = if arc > truth.length_px() {
            let (ex, ey, _) = truth.at(truth.length_px());
            (x - ex).hypot(y - ey)
        } else {
            u.abs()
        };
        ss += d * d;
        worst = worst.max(d);
        n += 1;
    }
    (
        (ss / n.max(1) as f64).sqrt(),
        worst,
        t.length_px / truth.length_px(),
    )
}

fn seeds(shapes: &[WhiskerShape]) -> Vec<Seed> {
    shapes
        .iter()
        .map(|s| Seed {
            base_x: s.base_x,
            base_y: s.base_y,
            direction_deg: None,
        })
        .collect()
}

fn run(scene: PadScene, frames: u64, options: TraceOptions) -> (Vec<Vec<Traced>>, PadRenderer) {
    let r = PadRenderer::new(scene).unwrap();
    let cam = r.scene().camera;
    let shapes = r.shapes(0);
    let mut tracer = Tracer::new(&seeds(&shapes), options, cam.width, cam.height).unwrap();
    let fs: Vec<Frame> = (0..frames)
        .map(|i| {
            let mut f = Frame::default();
            r.render(i, &mut f).unwrap();
            f
        })
        .collect();
    (tracer.trace_batch(&fs).unwrap(), r)
}

#[test]
fn curved_whiskers_at_any_angle_both_polarities() {
    // Three curved, tapered whiskers at −35°, 20° and 100°, under the paper's noise: the traced
    // centre lines lie within 0.05 px RMS of the truth and cover ≥ 95 % of its length, in both
    // polarities; the base angle and the mean curvature come back too.
    let shapes = vec![
        shape(20.0, 40.0, -35.0, 110.0, 0.006),
        shape(25.0, 120.0, 20.0, 140.0, -0.004),
        shape(185.0, 160.0, 95.0, 60.0, 0.008),
    ];
    for dark in [false, true] {
        let (out, r) = run(
            scene(dark, shapes.clone(), 200, 170),
            2,
            TraceOptions::default(),
        );
        for (j, frame) in out.iter().enumerate() {
            let truth = r.truth(j as u64).unwrap();
            for (k, t) in frame.iter().enumerate() {
                let line = &truth.centerlines[k];
                let (rms, worst, frac) = errors(t, line);
                eprintln!(
                    "dark {dark} frame {j} whisker {k}: rms {rms:.4} worst {worst:.3} length {frac:.3} \
                     angle {:.3} κ {:.5}",
                    t.angle_deg, t.curvature_per_px
                );
                assert!(!t.lost);
                assert!(rms <= 0.05, "rms {rms}");
                assert!((0.95..=1.03).contains(&frac), "length fraction {frac}");
                // The base is cut square in the render: its blurred end biases the first pixels (~0.5°).
                assert!(
                    (t.angle_deg - shapes[k].angle_deg).abs() < 1.0,
                    "{}",
                    t.angle_deg
                );
                let kt = line.mean_curvature(5.0, 55.0);
                assert!(
                    (t.curvature_per_px - kt).abs() < 0.1 * kt.abs(),
                    "κ {} vs {kt}",
                    t.curvature_per_px
                );
            }
        }
    }
}

/// Each trace against its own true centre line, over `frames` frames of both polarities: RMS and
/// worst normal distance, and the fraction of the length traced, per whisker and frame.
fn crossing_errors(
    shapes: &[WhiskerShape],
    width: usize,
    frames: u64,
) -> Vec<(bool, u64, usize, f64, f64, f64, f64)> {
    let mut rows = Vec::new();
    for dark in [false, true] {
        let (out, r) = run(
            scene(dark, shapes.to_vec(), width, 170),
            frames,
            TraceOptions::default(),
        );
        for (j, frame) in out.iter().enumerate() {
            let truth = r.truth(j as u64).unwrap();
            for (k, t) in frame.iter().enumerate() {
                let (rms, worst, frac) = errors(t, &truth.centerlines[k]);
                eprintln!(
                    "dark {dark} frame {j} whisker {k}: rms {rms:.4} worst {worst:.3} length {frac:.3} bridged {}",
                    t.bridged_px
                );
                rows.push((dark, j as u64, k, rms, worst, frac, t.bridged_px));
            }
        }
    }
    rows
}

#[test]
fn a_crossing_whisker_is_never_taken() {
    // Two whiskers crossing at 37° in their middle (and a third running near them): each trace
    // stays on its own whisker through the crossing, to its tip, within the accuracy of a lone
    // whisker, and the stretch bridged across the crossing is reported.
    let shapes = vec![
        shape(15.0, 60.0, -15.0, 170.0, 0.0005),
        shape(15.0, 120.0, 25.0, 170.0, -0.0005),
        shape(15.0, 150.0, 5.0, 120.0, 0.001),
    ];
    for (_, _, k, rms, worst, frac, bridged) in crossing_errors(&shapes, 200, 3) {
        assert!(worst < 0.1, "whisker {k} left its line by {worst} px");
        assert!(rms <= 0.05, "whisker {k}: rms {rms}");
        assert!(
            (0.95..=1.03).contains(&frac),
            "whisker {k}: length fraction {frac}"
        );
        // The crossing is bridged (≈ 2 × 9 px / sin 37° of arc), the lone whisker is not.
        if k < 2 {
            assert!(
                (15.0..45.0).contains(&bridged),
                "whisker {k}: bridged {bridged}"
            );
        } else {
            assert_eq!(bridged, 0.0);
        }
    }
}

#[test]
#[ignore = "fails: two tips that meet at 6° and end together (arc 150 of both) are one line in the \
            image; in 4 of 6 frames one trace runs on along the other's tip (up to 6 px off, 4 % \
            too long)"]
fn whiskers_whose_tips_merge_are_not_swapped() {
    // Two whiskers 40° apart at the base, bending toward each other until they meet at their tips
    // nearly tangentially: each trace may stop before the merge, but never runs onto the other.
    let shapes = vec![
        shape(15.0, 60.0, -15.0, 150.0, 0.002),
        shape(15.0, 120.0, 25.0, 150.0, -0.002),
        shape(15.0, 150.0, 5.0, 120.0, 0.001),
    ];
    for (_, _, k, _, worst, frac, _) in crossing_errors(&shapes, 190, 3) {
        assert!(worst < 0.1, "whisker {k} left its line by {worst} px");
        assert!(frac <= 1.03, "whisker {k}: length fraction {frac}");
    }
}

#[test]
fn whisking_is_followed_from_frame_to_frame() {
    // A whisker sweeping ±20° at 50 Hz, filmed at 1 kHz: the base angle follows the truth.
    let mut s = scene(
        false,
        vec![shape(30.0, 130.0, 10.0, 120.0, 0.005)],
        170,
        160,
    );
    s.fps = 1000.0;
    s.whiskers[0].amplitude_deg = 20.0;
    s.whiskers[0].frequency_hz = 50.0;
    s.whiskers[0].curvature_amplitude_per_px = 0.002;
    let (out, r) = run(s, 8, TraceOptions::default());
    for (j, frame) in out.iter().enumerate() {
        let truth = r.shapes(j as u64)[0];
        let line = &r.truth(j as u64).unwrap().centerlines[0];
        let (rms, _, frac) = errors(&frame[0], line);
        assert!(
            rms <= 0.05 && frac >= 0.95,
            "frame {j}: rms {rms} length {frac}"
        );
        assert!((frame[0].angle_deg - truth.angle_deg).abs() < 1.0);
    }
}

#[test]
fn a_missing_whisker_is_lost_not_guessed() {
    // A base where no whisker is: NaN length, angle and curvature, flagged lost; the other whisker
    // is traced as usual. A whisker shorter than the curvature interval has a NaN curvature.
    let shapes = vec![
        shape(20.0, 30.0, 0.0, 100.0, 0.0),
        shape(20.0, 70.0, 0.0, 40.0, 0.0),
    ];
    let r = PadRenderer::new(scene(false, shapes, 140, 100)).unwrap();
    let mut f = Frame::default();
    r.render(0, &mut f).unwrap();
    let mut seeds = seeds(&r.shapes(0));
    seeds.push(Seed {
        base_x: 60.0,
        base_y: 90.0,
        direction_deg: Some(0.0),
    });
    let mut t = Tracer::new(&seeds, TraceOptions::default(), 140, 100).unwrap();
    let out = t.trace(&f).unwrap();
    assert!(!out[0].lost && out[0].length_px > 95.0);
    assert!(!out[1].lost && out[1].curvature_per_px.is_nan());
    assert!(out[2].lost && out[2].length_px.is_nan() && out[2].angle_deg.is_nan());
    assert!(out[2].x.is_empty());
}

#[test]
fn bad_options_are_refused() {
    let s = [Seed {
        base_x: 5.0,
        base_y: 5.0,
        direction_deg: None,
    }];
    let o = TraceOptions {
        sigma_px: 0.0,
        ..TraceOptions::default()
    };
    assert!(Tracer::new(&s, o, 50, 50).is_err());
    let o = TraceOptions {
        curvature_at: CurvatureAt::Interval {
            from_px: 10.0,
            to_px: 5.0,
        },
        ..TraceOptions::default()
    };
    assert!(Tracer::new(&s, o, 50, 50).is_err());
    assert!(Tracer::new(&[], TraceOptions::default(), 50, 50).is_err());
    let far = [Seed {
        base_x: 80.0,
        base_y: 5.0,
        direction_deg: None,
    }];
    assert!(Tracer::new(&far, TraceOptions::default(), 50, 50).is_err());
    let mut t = Tracer::new(&s, TraceOptions::default(), 50, 50).unwrap();
    assert!(t.trace(&Frame::new(40, 50)).is_err());
}
