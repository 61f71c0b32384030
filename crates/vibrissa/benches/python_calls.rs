//! The Rust side of the Python overhead figures (issue 15, part 6): exactly the library calls that
//! `vibrissa.modes`, `vibrissa.shock` and `vibrissa.detection_map` make, so that
//! `python python/bench/overhead.py` (which times the same calls through Python) can be compared
//! with them. Run: `cargo bench -p vibrissa --bench python_calls`; figures in docs/performance.md.

use criterion::{Criterion, criterion_group, criterion_main};
use std::hint::black_box;
use vibrissa::Whisker;
use vibrissa::dynamics::shock::{Shock, ShockKind};
use vibrissa::map::{DetectionMap, Grid, MapConfig};
use vibrissa::modes::{Boundary, ModeSet};
use vibrissa::numeric::grid::linspace;

fn bench(c: &mut Criterion) {
    let rat = Whisker::rat_c1();
    c.bench_function("modes rat-c1 clamped-pinned eps=0.44 n=30", |b| {
        b.iter(|| {
            ModeSet::new(
                Boundary::ClampedPinned {
                    contact: black_box(0.44),
                },
                30,
            )
            .unwrap()
        })
    });
    let art = Whisker::artificial();
    c.bench_function("shock artificial eps=0.44 n=50 10ms 25kHz + metrics", |b| {
        b.iter(|| {
            let s = Shock::new(
                &art,
                black_box(0.44),
                ShockKind::Fixed { velocity: 0.689 },
                50,
            )
            .unwrap();
            let series = s.sample(25e3, 0.01, 0.0).unwrap();
            let (m, d) = series.signature(25e3, false).unwrap();
            black_box((series, m, d))
        })
    });
    let grid = Grid {
        contacts: linspace(0.1, 0.9, 100),
        phases: linspace(-0.95, 0.95, 100),
    };
    let cells = grid.cells();
    let mut g = c.benchmark_group("map");
    g.sample_size(10);
    g.bench_function("python-equivalent rat-c1 100x100 n=20+20 50kHz", |b| {
        b.iter(|| {
            let m = DetectionMap::new(&rat, MapConfig::paper()).unwrap();
            for e in [0.1, 0.9] {
                m.check_cell(e, 0.0).unwrap();
            }
            m.compute(&cells, &|_| ()).unwrap()
        })
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
