//! Speed of the exact conical eigen solve (issue target: 30 clamped–pinned modes at one ε well under 5 ms).
//! Run: `cargo bench -p vibrissa --bench modes`.

use criterion::{Criterion, criterion_group, criterion_main};
use std::hint::black_box;
use vibrissa::modes::{Boundary, ModeSet};

fn bench(c: &mut Criterion) {
    for eps in [0.44, 0.98] {
        c.bench_function(&format!("modes clamped-pinned eps={eps} n=30"), |b| {
            b.iter(|| {
                ModeSet::new(
                    Boundary::ClampedPinned {
                        contact: black_box(eps),
                    },
                    30,
                )
                .unwrap()
            })
        });
    }
    c.bench_function("modes clamped-free tip=0.05 n=30", |b| {
        b.iter(|| {
            ModeSet::new(
                Boundary::ClampedFree {
                    tip: black_box(0.05),
                },
                30,
            )
            .unwrap()
        })
    });
    c.bench_function("modes clamped-pinned eps=0.44 n=200", |b| {
        b.iter(|| {
            ModeSet::new(
                Boundary::ClampedPinned {
                    contact: black_box(0.44),
                },
                200,
            )
            .unwrap()
        })
    });
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(20);
    targets = bench
}
criterion_main!(benches);
