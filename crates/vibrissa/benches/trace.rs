//! Tracing throughput (issue 13, part 6): 5 whiskers of a rendered pad (curved, one pair crossing)
//! in 640×480 8-bit frames under the paper's noise, a batch of 64 frames traced in order (each from
//! the previous frame's curves), in parallel over the whiskers. Rendering and decoding are excluded.
//! Per frame too (the tracer on a stream), five whiskers and one. Threads: `RAYON_NUM_THREADS`.
//! And the ridge kernel alone: a jet, and the six levels of a step's neighbour check.
//! Run: `cargo bench -p vibrissa --bench trace`.

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use std::hint::black_box;
use vibrissa::render::{Camera, CurvatureLaw, PadRenderer, PadScene, PadWhisker, WhiskerShape};
use vibrissa::trace::ridge::Kernel;
use vibrissa::trace::{Seed, TraceOptions, Tracer};
use vibrissa::track::{Frame, Roi};

const BATCH: u64 = 64;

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
            tip_half_width_px: 0.75,
        },
        amplitude_deg: 8.0,
        frequency_hz: 20.0,
        phase_deg: 0.0,
        curvature_amplitude_per_px: 0.0005,
    }
}

fn bench(c: &mut Criterion) {
    let mut camera = Camera::paper(640, 480);
    camera.background = 0.8;
    camera.whisker = 0.1;
    let scene = PadScene {
        camera,
        fps: 1000.0,
        gradient: [0.1, 0.0],
        vignette: 0.2,
        whiskers: vec![
            whisker(120.0, 100.0, 10.0, 320.0, -0.002),
            whisker(120.0, 180.0, 5.0, 360.0, -0.001),
            whisker(120.0, 260.0, -10.0, 380.0, 0.001),
            whisker(120.0, 340.0, 20.0, 340.0, 0.0015),
            whisker(120.0, 420.0, 15.0, 300.0, 0.002),
        ],
        face: None,
    };
    let r = PadRenderer::new(scene).unwrap();
    let frames: Vec<Frame> = (0..BATCH)
        .map(|i| {
            let mut f = Frame::default();
            r.render(i, &mut f).unwrap();
            f
        })
        .collect();
    // Each base 3 px into its whisker along the base tangent: from the rendered base itself, the
    // whisker's square-cut, blurred end, the trace ended after ~10 px in a third of the frames
    // (measured 2026-12-17: 93–125 of 320 per whisker), and the benchmark timed that. (Mended
    // since: the first point's tangent, `trace::follow`; from the cut ends every trace is whole now.
    // The seeds stay 3 px in, so that the figures of docs/performance.md compare.)
    let seeds: Vec<Seed> = r
        .shapes(0)
        .iter()
        .map(|s| {
            let a = s.angle_deg.to_radians();
            Seed {
                base_x: s.base_x + 3.0 * a.cos(),
                base_y: s.base_y - 3.0 * a.sin(),
                direction_deg: Some(s.angle_deg),
            }
        })
        .collect();
    let mut g = c.benchmark_group("trace");
    g.throughput(Throughput::Elements(BATCH));
    g.sample_size(10);
    g.bench_function("pad_5_whiskers_640x480_batch64", |b| {
        b.iter(|| {
            let mut t = Tracer::new(&seeds, TraceOptions::default(), 640, 480).unwrap();
            black_box(t.trace_batch(black_box(&frames)).unwrap());
        })
    });
    // One frame at a time, as a tracer runs on a stream: the tracer has traced frame 0 and traces
    // frame 1 again and again (each call starts from the curves of the call before, which are
    // frame 1's own after the first call), all five whiskers and the first one alone.
    g.throughput(Throughput::Elements(1));
    g.bench_function("pad_5_whiskers_640x480_per_frame", |b| {
        let mut t = Tracer::new(&seeds, TraceOptions::default(), 640, 480).unwrap();
        t.trace(&frames[0]).unwrap();
        b.iter(|| black_box(t.trace(black_box(&frames[1])).unwrap()))
    });
    g.bench_function("pad_1_whisker_640x480_per_frame", |b| {
        let mut t = Tracer::new(&seeds[..1], TraceOptions::default(), 640, 480).unwrap();
        t.trace(&frames[0]).unwrap();
        b.iter(|| black_box(t.trace(black_box(&frames[1])).unwrap()))
    });
    g.finish();

    // The ridge kernel alone (σ 1.5 px, 13 × 13 taps), at points along the first whisker of
    // frame 0: a jet (what places each point) and six levels at once (the neighbour check of a
    // step, `follow::crowded`): the two evaluations that take most of a trace.
    let roi = Roi::new(0, 0, 640, 480, 640, 480).unwrap();
    let along: Vec<(f64, f64)> = (0..64)
        .map(|i| {
            let a = 10f64.to_radians();
            (
                120.0 + 3.3 * i as f64 * a.cos(),
                100.0 - 3.3 * i as f64 * a.sin() + 0.37,
            )
        })
        .collect();
    let mut g = c.benchmark_group("ridge");
    g.throughput(Throughput::Elements(along.len() as u64));
    g.bench_function("jet_64_points", |b| {
        let mut k = Kernel::new(1.5);
        b.iter(|| {
            for &(x, y) in &along {
                black_box(k.jet(&frames[0], &roi, black_box(x), y));
            }
        })
    });
    g.bench_function("levels_6_at_64_points", |b| {
        let mut k = Kernel::new(1.5);
        b.iter(|| {
            for &(x, y) in &along {
                let p = [5.5, 8.5, 11.5, -5.5, -8.5, -11.5].map(|d| (x, y + d));
                black_box(k.levels(&frames[0], &roi, black_box(p)));
            }
        })
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
