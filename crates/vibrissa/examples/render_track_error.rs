//! The error of the video pipeline against the modal truth as a function of the camera noise
//! (docs/video.md): `cargo run --release -p vibrissa --example render_track_error`.
//!
//! A fixed-whisker shock (artificial whisker, ε = 0.44, V = 0.689 m/s) rendered at 25 kfps and
//! 60 µm per pixel in 8 bits, tracked, and the base curvature compared with the modal C(t) over the
//! frames 0.2–4 ms after the shock. Prints a markdown table.

#[path = "../tests/support/shock_video.rs"]
mod shock_video;

use shock_video::{Noise, run};

fn main() {
    let frames: Vec<usize> = (5..=100).step_by(5).collect();
    println!(
        "| full well (e⁻) | read noise (DN) | contrast / σ_background | method bias | video error | total error | max abs C error (1/m) |"
    );
    println!("|---|---|---|---|---|---|---|");
    for (full_well, read_dn) in [
        (0.0, 0.0),
        (10_000.0, 1.0),
        (2_000.0, 2.0),
        (500.0, 4.0),
        (200.0, 8.0),
        (100.0, 16.0),
    ] {
        let mut video = Vec::new();
        let mut total = Vec::new();
        let mut method = 0.0;
        let mut max_abs = 0.0f64;
        for seed in 0..3 {
            let e = run(&frames, Noise { full_well, read_dn }, 8, 1.0, seed);
            video.push(e.video());
            total.push(e.total());
            method = e.method();
            for (a, b) in e.tracked.iter().zip(&e.truth) {
                max_abs = max_abs.max((a - b).abs());
            }
        }
        let mean = |v: &[f64]| v.iter().sum::<f64>() / v.len() as f64;
        // Noise σ of the background in DN: shot noise of 5 % of full scale, and the read noise.
        let sigma = if full_well > 0.0 {
            (0.05 * full_well * (255.0 / full_well).powi(2) + read_dn * read_dn).sqrt()
        } else {
            read_dn
        };
        let contrast = 0.80 * 255.0;
        let snr = if sigma > 0.0 {
            format!("{:.0}", contrast / sigma)
        } else {
            "∞".into()
        };
        println!(
            "| {full_well:.0} | {read_dn:.0} | {snr} | {:.1} % | {:.2} % | {:.1} % | {max_abs:.3} |",
            100.0 * method,
            100.0 * mean(&video),
            100.0 * mean(&total),
        );
    }
}
