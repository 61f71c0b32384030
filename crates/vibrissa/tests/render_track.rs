//! End to end: a rendered shock video, tracked, gives back the modal base curvature and torque
//! (issue 5, item 5). See `support/shock_video.rs` for what is compared.

#[path = "support/shock_video.rs"]
mod shock_video;

use shock_video::{Noise, run};

#[test]
fn rendered_shock_is_tracked_back_to_the_modal_curvature() {
    // Eight frames from 0.2 ms to 3 ms after the shock, through the paper's 8-bit camera with its
    // shot and read noise.
    let frames = [5, 12, 20, 30, 40, 52, 64, 75];
    let e = run(
        &frames,
        Noise {
            full_well: 10_000.0,
            read_dn: 1.0,
        },
        8,
        1.0,
        7,
    );
    eprintln!(
        "method bias {:.4}, video error {:.4}, total {:.4}\n{:?}\n{:?}\n{:?}",
        e.method(),
        e.video(),
        e.total(),
        e.truth,
        e.fit_exact,
        e.tracked
    );
    // Every frame is tracked and gives a finite curvature of the right sign once the quasi-static
    // part dominates (t ≥ 0.8 ms).
    for (i, (&c, &t)) in e.tracked.iter().zip(&e.truth).enumerate() {
        assert!(c.is_finite(), "frame {}: {c}", frames[i]);
        if e.time_s[i] >= 0.8e-3 {
            assert!(c * t > 0.0, "frame {}: tracked {c} vs truth {t}", frames[i]);
        }
    }
    // Bounds (measured errors in docs/video.md): imaging and tracking add little to the cubic fit
    // of the exact profile, and the whole pipeline stays within the method's own bias of the modal
    // truth. A wrong pixel scale, sign, reference or radius would break both by far more.
    assert!(e.video() < 0.05, "video error {}", e.video());
    assert!(
        e.total() < e.method() + 0.05,
        "total {} method {}",
        e.total(),
        e.method()
    );
}
