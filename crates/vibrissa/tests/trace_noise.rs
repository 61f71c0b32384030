//! The error of `trace` against the rendered truth as the sensor noise grows, both polarities (issue
//! 13, part 5): the table of docs/video.md. Heavy (renders and traces 2 × 6 × 8 frames of 320×240),
//! so ignored by default:
//! `cargo test --workspace --release --test trace_noise -- --ignored --nocapture`.

use vibrissa::render::{Camera, CurvatureLaw, PadRenderer, PadScene, PadWhisker, WhiskerShape};
use vibrissa::trace::{Seed, TraceOptions, Tracer};
use vibrissa::track::Frame;

fn whisker(x: f64, y: f64, angle: f64, len: f64, k: f64) -> PadWhisker {
    PadWhisker {
        shape: WhiskerShape {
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
        },
        amplitude_deg: 6.0,
        frequency_hz: 30.0,
        phase_deg: 0.0,
        curvature_amplitude_per_px: 0.001,
    }
}

#[test]
#[ignore]
fn error_against_noise_both_polarities() {
    println!(
        "| polarity | read noise (DN) | full well (e⁻) | contrast/noise | RMS normal error (px) | worst (px) | length traced | lost |"
    );
    println!("|---|---|---|---|---|---|---|---|");
    for dark in [false, true] {
        for (read, well) in [
            (0.0, 0.0),
            (1.0, 10_000.0),
            (2.0, 10_000.0),
            (4.0, 10_000.0),
            (8.0, 10_000.0),
            (16.0, 10_000.0),
        ] {
            let mut camera = Camera::paper(320, 240);
            camera.read_noise_dn = read;
            camera.full_well_electrons = well;
            if dark {
                camera.background = 0.8;
                camera.whisker = 0.1;
            }
            let scene = PadScene {
                camera,
                fps: 1000.0,
                gradient: if dark { [0.1, 0.0] } else { [0.0, 0.0] },
                vignette: if dark { 0.2 } else { 0.0 },
                whiskers: vec![
                    whisker(20.0, 60.0, -10.0, 250.0, 0.002),
                    whisker(20.0, 120.0, 5.0, 260.0, -0.0015),
                    whisker(20.0, 190.0, 15.0, 240.0, 0.001),
                ],
                face: None,
            };
            let r = PadRenderer::new(scene).unwrap();
            let seeds: Vec<Seed> = r
                .shapes(0)
                .iter()
                .map(|s| Seed {
                    base_x: s.base_x,
                    base_y: s.base_y,
                    direction_deg: None,
                })
                .collect();
            let mut t = Tracer::new(&seeds, TraceOptions::default(), 320, 240).unwrap();
            let (mut ss, mut n, mut worst, mut frac, mut lost, mut m) = (0.0, 0, 0.0f64, 0.0, 0, 0);
            for j in 0..8u64 {
                let mut f = Frame::default();
                r.render(j, &mut f).unwrap();
                let truth = r.truth(j).unwrap();
                for (k, tr) in t.trace(&f).unwrap().iter().enumerate() {
                    let line = &truth.centerlines[k];
                    m += 1;
                    if tr.lost {
                        lost += 1;
                        continue;
                    }
                    frac += tr.length_px / line.length_px();
                    let mut a = 0.0;
                    for (&x, &y) in tr.x.iter().zip(&tr.y) {
                        let (arc, u) = line.nearest(x, y, a);
                        a = arc;
                        let d = if arc > line.length_px() {
                            let (ex, ey, _) = line.at(line.length_px());
                            (x - ex).hypot(y - ey)
                        } else {
                            u.abs()
                        };
                        ss += d * d;
                        worst = worst.max(d);
                        n += 1;
                    }
                }
            }
            let contrast = 0.7 * 255.0;
            let noise = (read * read
                + if well > 0.0 {
                    0.5 * 255.0 * 255.0 / well
                } else {
                    0.0
                }
                + 1.0 / 12.0)
                .sqrt();
            println!(
                "| {} | {read} | {well} | {:.0} | {:.4} | {:.3} | {:.3} | {lost}/{m} |",
                if dark {
                    "dark on bright"
                } else {
                    "bright on dark"
                },
                contrast / noise,
                (ss / n.max(1) as f64).sqrt(),
                worst,
                frac / (m - lost).max(1) as f64
            );
        }
    }
}
