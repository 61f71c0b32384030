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

/// Renders `shapes` in a `width` × `height` scene of each polarity, traces `frames` frames, and
/// calls `check(dark, frame, whisker, trace, true centre lines of the frame)` for every trace.
fn each_trace(
    shapes: &[WhiskerShape],
    (width, height): (usize, usize),
    frames: u64,
    mut check: impl FnMut(bool, usize, usize, &Traced, &[Centerline]),
) {
    for dark in [false, true] {
        let (out, r) = run(
            scene(dark, shapes.to_vec(), width, height),
            frames,
            TraceOptions::default(),
        );
        for (j, frame) in out.iter().enumerate() {
            let truth = r.truth(j as u64).unwrap();
            for (k, t) in frame.iter().enumerate() {
                check(dark, j, k, t, &truth.centerlines);
            }
        }
    }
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
    each_trace(&shapes, (200, 170), 2, |dark, j, k, t, lines| {
        let line = &lines[k];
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
    });
}

/// Each trace against its own true centre line, over `frames` frames of both polarities: RMS and
/// worst normal distance, and the fraction of the length traced, per whisker and frame.
fn crossing_errors(
    shapes: &[WhiskerShape],
    width: usize,
    frames: u64,
) -> Vec<(bool, u64, usize, f64, f64, f64, f64)> {
    let mut rows = Vec::new();
    each_trace(shapes, (width, 170), frames, |dark, j, k, t, lines| {
        let (rms, worst, frac) = errors(t, &lines[k]);
        eprintln!(
            "dark {dark} frame {j} whisker {k}: rms {rms:.4} worst {worst:.3} length {frac:.3} bridged {}",
            t.bridged_px
        );
        rows.push((dark, j as u64, k, rms, worst, frac, t.bridged_px));
    });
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

/// The distance from (x, y) to the nearest point of a centre line (on points 0.25 px apart).
fn distance_to(line: &Centerline, x: f64, y: f64) -> f64 {
    let n = (line.length_px() / 0.25).ceil() as usize;
    (0..=n)
        .map(|i| {
            let (cx, cy, _) = line.at((i as f64 * 0.25).min(line.length_px()));
            (x - cx).hypot(y - cy)
        })
        .fold(f64::INFINITY, f64::min)
}

#[test]
fn whiskers_whose_tips_merge_are_not_swapped() {
    // Two whiskers 40° apart at the base bend toward each other until the tip of the lower one
    // (arc 150) runs onto the upper one nearly tangentially (1.5 px apart 10 px before its tip,
    // 3 px apart 20 px before). Where they meet the image holds one ridge, and the line found past
    // it may be either whisker: each trace stops before the meeting rather than run on along the
    // other (before the merge check, the lower one's trace ran on along the upper one's tip, 5–6 px
    // off its own line and 3–4 % too long). Every traced point lies nearer its own centre line
    // than the other's; the upper trace's last points (its end found along the tangent, 3σ + 4 px
    // at most, with no contrast falling to mark it) are pulled toward the meeting neighbour by up
    // to 0.9 px (measured 0.65–0.88 px in these 6 frames; its RMS 0.09–0.12 px with them, 0.04–0.06 px
    // worst without that end), the lower trace within 0.03 px.
    let shapes = vec![
        shape(15.0, 60.0, -15.0, 150.0, 0.002),
        shape(15.0, 120.0, 25.0, 150.0, -0.002),
        shape(15.0, 150.0, 5.0, 120.0, 0.001),
    ];
    each_trace(&shapes, (190, 170), 3, |dark, j, k, t, lines| {
        let own = &lines[k];
        let (rms, worst, frac) = errors(t, own);
        eprintln!(
            "dark {dark} frame {j} whisker {k}: rms {rms:.4} worst {worst:.3} length {frac:.3} bridged {}",
            t.bridged_px
        );
        assert!(
            !t.lost && frac >= 0.5,
            "whisker {k}: length fraction {frac}"
        );
        assert!(frac <= 1.03, "whisker {k}: length fraction {frac}");
        assert!(worst < 1.0, "whisker {k} left its line by {worst} px");
        assert!(rms <= 0.15, "whisker {k}: rms {rms}");
        for (&x, &y) in t.x.iter().zip(&t.y) {
            let mine = distance_to(own, x, y);
            for (m, other) in lines.iter().enumerate() {
                if m != k {
                    let theirs = distance_to(other, x, y);
                    assert!(
                        mine < theirs,
                        "whisker {k}: ({x:.1}, {y:.1}) {mine:.2} px from its line, \
                         {theirs:.2} px from whisker {m}'s"
                    );
                }
            }
        }
    });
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
fn a_whisker_seeded_at_its_cut_end_is_traced_whole_while_it_whisks() {
    // The rendered base is the whisker's square-cut, blurred end. Its first two ridge points are
    // biased across the line there, and the 1 px chord between them was the first tangent, off by
    // degrees; the next frame predicted its first turns from it, and in a third of the whisking
    // frames its second point was refused and the trace ended at ~10 px. Every frame whole now.
    let mut s = scene(
        true,
        vec![shape(40.0, 160.0, 10.0, 320.0, -0.002)],
        460,
        220,
    );
    s.fps = 1000.0;
    s.whiskers[0].amplitude_deg = 8.0;
    s.whiskers[0].frequency_hz = 20.0;
    s.whiskers[0].curvature_amplitude_per_px = 0.0005;
    let (out, r) = run(s, 24, TraceOptions::default());
    for (j, frame) in out.iter().enumerate() {
        let line = &r.truth(j as u64).unwrap().centerlines[0];
        let (rms, _, frac) = errors(&frame[0], line);
        assert!(
            rms <= 0.05 && frac >= 0.95,
            "frame {j}: rms {rms} length {frac}"
        );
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

/// The detections of one rendered frame against the truth: for each true whisker, the detection
/// whose crossing lies nearest its centre line (within 1 px), its RMS and worst normal distance and
/// the fraction of the length traced; None for a whisker not found. Also the number of detections.
#[allow(clippy::type_complexity)]
fn pad_errors(
    scene: PadScene,
    seed_line: Vec<[f64; 2]>,
    opt: TraceOptions,
) -> (Vec<Option<(f64, f64, f64)>>, usize) {
    let r = PadRenderer::new(scene).unwrap();
    let cam = r.scene().camera;
    let mut f = Frame::default();
    r.render(0, &mut f).unwrap();
    let truth = r.truth(0).unwrap();
    let roi = Roi::new(0, 0, cam.width, cam.height, cam.width, cam.height).unwrap();
    let pad = PadOptions::new(seed_line);
    let polarity = pad::find_polarity(&f, &roi, None, &opt, &pad);
    let (dets, _) = pad::detect(&f, &roi, None, &opt, &pad, polarity, None);
    let rows = truth
        .centerlines
        .iter()
        .map(|line| {
            let near = dets
                .iter()
                .map(|d| {
                    let (x, y) = d.crossing_point();
                    (line.nearest(x, y, 0.0).1.abs(), d)
                })
                .filter(|(u, _)| *u < 1.0)
                .min_by(|a, b| a.0.total_cmp(&b.0))?;
            Some(errors(&near.1.measure(&opt), line))
        })
        .collect();
    (rows, dets.len())
}

/// A fan of `n` whiskers from bases `spacing` px apart on a vertical line at x = 20, their angles
/// `fan` degrees apart about 0, slightly curved.
fn fan(n: usize, spacing: f64, fan: f64, y0: f64, half_width: f64) -> Vec<WhiskerShape> {
    (0..n)
        .map(|k| {
            // Counter-clockwise on the screen is up: the top whisker (smallest y) turns up.
            let a = -fan * (k as f64 - 0.5 * (n - 1) as f64);
            // Curved alike, the upper ones more: the fan opens all along.
            let kappa = 0.003 - 0.0005 * k as f64;
            let mut s = shape(
                20.0,
                y0 + spacing * k as f64,
                a,
                120.0 + 5.0 * k as f64,
                kappa,
            );
            s.base_half_width_px = half_width;
            s.tip_half_width_px = 0.5 * half_width;
            s
        })
        .collect()
}

#[test]
fn every_whisker_of_a_pad_is_found_on_the_seed_line() {
    // Six curved whiskers fanning out from the face 7 px apart, a vertical seed line 12 px from
    // their bases: each is found once, traced from its base to its tip within the accuracy of a
    // lone whisker (0.05 px RMS, ≥ 95 % of its length), in both polarities.
    for dark in [false, true] {
        let s = scene(dark, fan(6, 7.0, 5.0, 65.0, 1.5), 170, 180);
        let (rows, found) = pad_errors(
            s,
            vec![[32.0, 10.0], [32.0, 170.0]],
            TraceOptions::default(),
        );
        assert_eq!(found, 6, "dark {dark}: {found} detections");
        for (k, r) in rows.iter().enumerate() {
            let (rms, worst, frac) =
                r.unwrap_or_else(|| panic!("dark {dark}: whisker {k} not found"));
            eprintln!("dark {dark} whisker {k}: rms {rms:.4} worst {worst:.3} length {frac:.3}");
            assert!(rms <= 0.05, "dark {dark} whisker {k}: rms {rms}");
            assert!(
                (0.95..=1.03).contains(&frac),
                "dark {dark} whisker {k}: length {frac}"
            );
        }
    }
}

#[test]
fn whiskers_4_to_5_px_apart_on_the_seed_line_are_all_found() {
    // Bases 4 px apart, fanned by 1.5°: 4.3 px apart where the seed line crosses them, 12 px from
    // the bases, and never more than 8 px apart within 140 px; whiskers 2 px wide at the base and
    // σ = 1 px (about their half-width, Steger's σ ≥ w/√3). Each is found, on its own line, to its
    // tip. The inner three lie within 0.05 px RMS of the truth; the two outer ones, pulled by their
    // one neighbour (the pulls of an inner whisker's two neighbours cancel), within 0.06 px
    // (measured 0.045–0.055; at σ = 1.5 px the pull is 0.25–0.28 px).
    for dark in [false, true] {
        let s = scene(dark, fan(5, 4.0, 1.5, 60.0, 1.0), 170, 140);
        let opt = TraceOptions {
            sigma_px: 1.0,
            ..TraceOptions::default()
        };
        let (rows, found) = pad_errors(s, vec![[32.0, 10.0], [32.0, 130.0]], opt);
        assert_eq!(found, 5, "dark {dark}: {found} detections");
        for (k, r) in rows.iter().enumerate() {
            let (rms, worst, frac) =
                r.unwrap_or_else(|| panic!("dark {dark}: whisker {k} not found"));
            eprintln!(
                "dense dark {dark} whisker {k}: rms {rms:.4} worst {worst:.3} length {frac:.3}"
            );
            let bound = if k == 0 || k == 4 { 0.06 } else { 0.05 };
            assert!(rms <= bound, "dark {dark} whisker {k}: rms {rms}");
            assert!(
                (0.95..=1.03).contains(&frac),
                "dark {dark} whisker {k}: length {frac}"
            );
        }
    }
}

#[test]
fn a_pad_moving_by_more_than_its_spacing_keeps_every_identity() {
    // The pad of six whiskers 7–8 px apart on the seed line moves as a whole by 10, −12 and 9 px
    // between frames (more than the spacing: each whisker lands nearer a neighbour's last place
    // than its own) and turns by a few degrees: every whisker is reported in every frame, on its own
    // true centre line (no swap: within 0.1 px RMS, where a neighbour lies 7 px away).
    let moves = [(0.0, 0.0), (10.0, 3.0), (-2.0, -2.0), (7.0, 1.0)];
    let mut frames = Vec::new();
    let mut truths = Vec::new();
    for &(dy, turn) in &moves {
        let mut shapes = fan(6, 7.0, 5.0, 65.0, 1.5);
        for s in &mut shapes {
            s.base_y += dy;
            s.angle_deg += turn;
        }
        let r = PadRenderer::new(scene(true, shapes, 170, 200)).unwrap();
        let mut f = Frame::default();
        r.render(0, &mut f).unwrap();
        frames.push(f);
        truths.push(r.truth(0).unwrap());
    }
    let pad = PadOptions::new(vec![[32.0, 10.0], [32.0, 190.0]]);
    let mut t = PadTracer::new(
        pad,
        TraceOptions::default(),
        LinkOptions::default(),
        &[],
        170,
        200,
    )
    .unwrap();
    let rows = t.trace_batch(&frames).unwrap();
    for (i, row) in rows.iter().enumerate() {
        assert_eq!(row.len(), 6, "frame {i}");
        for (k, tr) in row.iter().enumerate() {
            assert!(!tr.lost, "frame {i}: whisker {k} lost");
            let (rms, _, frac) = errors(tr, &truths[i].centerlines[k]);
            assert!(
                rms < 0.1 && frac > 0.9,
                "frame {i} whisker {k}: rms {rms} length {frac}"
            );
        }
    }
    // Whiskers chosen by a point near each base: the same curves, in the order of the points.
    let pad = PadOptions::new(vec![[32.0, 10.0], [32.0, 190.0]]);
    let bases = [[21.0, 86.0], [20.0, 66.0]];
    let mut t = PadTracer::new(
        pad,
        TraceOptions::default(),
        LinkOptions::default(),
        &bases,
        170,
        200,
    )
    .unwrap();
    let chosen = t.trace_batch(&frames).unwrap();
    for (i, row) in chosen.iter().enumerate() {
        assert_eq!(row[0].x, rows[i][3].x);
        assert_eq!(row[1].x, rows[i][0].x);
    }
}

#[test]
fn a_face_mask_ends_the_traces_where_it_begins() {
    // One straight whisker from (10, 40) along +x, 100 px long, in a 140 × 80 frame, and a mask
    // over the columns x ≥ 60. Followed from its base, the trace ends on the last pixel before
    // the mask (its nearest pixel column 59: x < 59.5), 49 px from the base, where without the
    // mask it runs to the tip; found from a seed line at x = 40, it runs back to the base and out
    // to the mask alike.
    let sh = [shape(10.0, 40.0, 0.0, 100.0, 0.0)];
    let r = PadRenderer::new(scene(false, sh.to_vec(), 140, 80)).unwrap();
    let mut f = Frame::default();
    r.render(0, &mut f).unwrap();
    let cols = |keep: fn(usize) -> bool| -> Mask {
        Mask::new(140, 80, (0..80).flat_map(|_| (0..140).map(keep)).collect()).unwrap()
    };
    let mask = cols(|x| x >= 60);
    let far_end = |t: &Traced| {
        t.x.iter()
            .copied()
            .filter(|x| x.is_finite())
            .fold(f64::MIN, f64::max)
    };
    let opt = TraceOptions::default();
    let free = Tracer::new(&seeds(&sh), opt, 140, 80)
        .unwrap()
        .trace(&f)
        .unwrap();
    assert!(free[0].length_px > 95.0, "{}", free[0].length_px);
    let mut t = Tracer::new(&seeds(&sh), opt, 140, 80)
        .unwrap()
        .with_mask(mask.clone())
        .unwrap();
    let got = t.trace(&f).unwrap();
    let end = far_end(&got[0]);
    assert!(end > 58.0 && end < 59.5, "{end}");
    assert!(
        (got[0].length_px - 49.0).abs() < 1.5,
        "{}",
        got[0].length_px
    );

    let line = PadOptions::new(vec![[40.0, 5.0], [40.0, 75.0]]);
    let pad = |mask: Mask| {
        PadTracer::new(line.clone(), opt, LinkOptions::default(), &[], 140, 80)
            .unwrap()
            .with_mask(mask)
            .unwrap()
    };
    let rows = pad(mask).trace_batch(std::slice::from_ref(&f)).unwrap();
    let end = far_end(&rows[0][0]);
    assert!(end > 58.0 && end < 59.5, "{end}");
    // A mask over the base's side (x ≤ 20): the trace from the seed line stops at x > 20.5.
    let rows = pad(cols(|x| x <= 20))
        .trace_batch(std::slice::from_ref(&f))
        .unwrap();
    let start = rows[0][0].x[0];
    assert!(start > 20.5 && start < 22.0, "{start}");

    // A masked base, and a mask of another size, are refused by name.
    let e = Tracer::new(&seeds(&sh), opt, 140, 80)
        .unwrap()
        .with_mask(cols(|x| x < 30));
    assert!(e.unwrap_err().to_string().contains("base"));
    let small = Mask::new(10, 10, vec![false; 100]).unwrap();
    let e = Tracer::new(&seeds(&sh), opt, 140, 80)
        .unwrap()
        .with_mask(small);
    assert!(e.unwrap_err().to_string().contains("mask"));
    assert!(Mask::new(3, 3, vec![true; 8]).is_err());
}
