//! Synthetic high-speed video of a whisker (§2.1.2, §2.2): a displacement profile U(s) drawn as the
//! paper's camera would record it (Photron APX-RS, 8-bit, ~60 µm per pixel, bright whisker on a dark
//! background), to test the tracking pipeline end to end against the mechanics' own truth.
//!
//! The image model, for a whisker whose base sits at pixel (`base_x`, `base_y`) and whose tip points
//! along `direction` (an image axis):
//! - the centre line: the point at arc length a = L(1 − s) from the base lies at
//!   `along(a) = ∫₀ᵃ √(1 − U'(a')²) da'` (inextensible) and `across = U(a)`, both divided by the pixel
//!   size; U counts toward increasing y for a whisker along x (increasing x along y), the tracker's
//!   convention (`track::profile`);
//! - the section: an opaque strip of half-width r(s) = b·s (the cone of §2.3, `Whisker`), perpendicular
//!   to the centre line, blurred by an isotropic Gaussian of standard deviation `blur_px` (the optics);
//! - the pixel value: the area integral of the blurred strip over the pixel. Across the whisker it is
//!   exact (a closed form of the integral of erf); along it, the midpoint rule over `oversample`
//!   sub-lines per pixel. The blur along the whisker is neglected (the width varies by b·α per unit
//!   length), and the strip ends sharply at the last s of the profile;
//! - the levels: background + (whisker − background)·coverage, as fractions of the full scale, so a
//!   whisker level below the background gives a dark whisker on a bright field;
//! - the noise: Poisson shot noise with `full_well_electrons` at full scale (0: none), then Gaussian
//!   read noise of `read_noise_dn` stored units, from a ChaCha8 generator seeded by `seed` with the frame
//!   number as its stream, so that every frame is reproducible on its own;
//! - the quantization: rounded and clamped to 0..=2^bits − 1 with 8, 12 or 16 bits.

pub mod curve;
pub mod experiment;
mod noise;
pub mod pad;
mod section;

pub use curve::{Centerline, CurvatureLaw};
pub use experiment::{
    FrameProfiles, Layout, Motion, Timing, Truth, default_levels, fixed_experiment,
};
pub use pad::{Face, PadFrame, PadRenderer, PadScene, PadWhisker, WhiskerShape};

use crate::error::{Error, Result};
use crate::track::{Axis, Direction, Frame};
use crate::whisker::Whisker;
use section::strip_primitive;

/// The camera and the lighting.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Camera {
    /// Frame width (columns).
    pub width: usize,
    /// Frame height (rows).
    pub height: usize,
    /// Size of a pixel in the object plane (m); the paper's setup: ~60 µm.
    pub pixel_size_m: f64,
    /// Bits per sample: 8 (the APX-RS of §2.1.2), 12 or 16.
    pub bit_depth: u32,
    /// Standard deviation of the Gaussian optical blur (pixels), ≥ 0.
    pub blur_px: f64,
    /// Level of the background, as a fraction of the full scale, in [0, 1].
    pub background: f64,
    /// Level of the whisker (fully covered pixel), fraction of the full scale in [0, 1]; below the
    /// background for a dark whisker on a bright field.
    pub whisker: f64,
    /// Photo-electrons at full scale, for the Poisson shot noise; 0 for none.
    pub full_well_electrons: f64,
    /// Standard deviation of the Gaussian read noise (stored units), ≥ 0.
    pub read_noise_dn: f64,
    /// Seed of the noise.
    pub seed: u64,
    /// Sub-lines per pixel along the whisker (midpoint rule), ≥ 1.
    pub oversample: usize,
}

impl Camera {
    /// The paper's camera (§2.1.2): 8-bit, 60 µm per pixel, a bright whisker (85 % of full scale) on
    /// a dark background (5 %), a 1-pixel blur, a 10 000-electron full well and 1 unit of read noise.
    pub fn paper(width: usize, height: usize) -> Self {
        Camera {
            width,
            height,
            pixel_size_m: 60e-6,
            bit_depth: 8,
            blur_px: 1.0,
            background: 0.05,
            whisker: 0.85,
            full_well_electrons: 10_000.0,
            read_noise_dn: 1.0,
            seed: 0,
            oversample: 4,
        }
    }

    /// The largest stored value, 2^bits − 1.
    pub fn max_value(&self) -> u16 {
        ((1u32 << self.bit_depth) - 1) as u16
    }

    fn check(&self) -> Result<()> {
        let frac = |name: &str, v: f64| {
            if (0.0..=1.0).contains(&v) {
                Ok(())
            } else {
                Err(Error::invalid(name, v, "in [0, 1] of the full scale"))
            }
        };
        if self.width == 0 || self.height == 0 || self.width.saturating_mul(self.height) > 1 << 28 {
            return Err(Error::invalid(
                "frame size",
                format!("{}x{}", self.width, self.height),
                "WxH with W, H ≥ 1 and at most 2^28 pixels",
            ));
        }
        crate::track::profile::check_pixel_size(self.pixel_size_m)?;
        if ![8, 12, 16].contains(&self.bit_depth) {
            return Err(Error::invalid("bit depth", self.bit_depth, "8, 12 or 16"));
        }
        if !(self.blur_px.is_finite() && (0.0..=100.0).contains(&self.blur_px)) {
            return Err(Error::invalid("blur", self.blur_px, "in [0, 100] pixels"));
        }
        frac("background level", self.background)?;
        frac("whisker level", self.whisker)?;
        if !(self.full_well_electrons.is_finite()
            && (0.0..=1.0e8).contains(&self.full_well_electrons))
        {
            return Err(Error::invalid(
                "full well",
                self.full_well_electrons,
                "in [0, 1e8] electrons (0: no shot noise)",
            ));
        }
        if !(self.read_noise_dn.is_finite() && (0.0..=65535.0).contains(&self.read_noise_dn)) {
            return Err(Error::invalid(
                "read noise",
                self.read_noise_dn,
                "in [0, 65535] stored units (the 16-bit full scale)",
            ));
        }
        if !(1..=64).contains(&self.oversample) {
            return Err(Error::invalid("oversample", self.oversample, "in 1..=64"));
        }
        Ok(())
    }
}

/// Where the whisker sits in the image.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Placement {
    /// Base column (pixels, pixel centres at integers).
    pub base_x: f64,
    /// Base row (pixels).
    pub base_y: f64,
    /// From the base toward the tip, along an image axis.
    pub direction: Direction,
}

/// Draws frames of one whisker, profile after profile, on a fixed grid of s.
#[derive(Debug, Clone)]
pub struct Renderer {
    camera: Camera,
    placement: Placement,
    /// Arc length from the base of the grid samples (pixels), increasing.
    arc_px: Vec<f64>,
    /// Half-width b·s of the whisker at the grid samples (pixels).
    half_width_px: Vec<f64>,
    /// Order of the caller's samples along the arc.
    order: Vec<usize>,
}

impl Renderer {
    /// A renderer of `whisker` seen by `camera` at `placement`, for profiles given at `s` (the
    /// dimensionless coordinate of §2.3, 1 at the base): distinct values in (0, 1], at least two, in
    /// any order.
    pub fn new(whisker: &Whisker, camera: Camera, placement: Placement, s: &[f64]) -> Result<Self> {
        camera.check()?;
        let (w, h) = (camera.width as f64, camera.height as f64);
        let p = placement;
        if !(p.base_x.is_finite()
            && p.base_y.is_finite()
            && p.base_x.abs() <= 4.0 * (w + h)
            && p.base_y.abs() <= 4.0 * (w + h))
        {
            return Err(Error::invalid(
                "base",
                format!("{},{}", p.base_x, p.base_y),
                "finite pixel coordinates near the frame",
            ));
        }
        if s.len() < 2 || s.iter().any(|v| !(v.is_finite() && *v > 0.0 && *v <= 1.0)) {
            return Err(Error::invalid(
                "s",
                format!("{} values", s.len()),
                "at least 2 values in (0, 1]",
            ));
        }
        let mut order: Vec<usize> = (0..s.len()).collect();
        order.sort_by(|&i, &j| s[j].total_cmp(&s[i]));
        if order.windows(2).any(|k| s[k[0]] == s[k[1]]) {
            return Err(Error::invalid("s", "repeated values", "distinct values"));
        }
        let l = whisker.length();
        let px = camera.pixel_size_m;
        let arc_px = order.iter().map(|&i| l * (1.0 - s[i]) / px).collect();
        let half_width_px = order
            .iter()
            .map(|&i| whisker.base_radius() * s[i] / px)
            .collect();
        Ok(Renderer {
            camera,
            placement,
            arc_px,
            half_width_px,
            order,
        })
    }

    /// The camera.
    pub fn camera(&self) -> &Camera {
        &self.camera
    }

    /// Checks that `u_m` can be drawn: one finite displacement (m) per s, with |dU/da| < 1.
    pub fn check_profile(&self, u_m: &[f64]) -> Result<()> {
        self.centre_line(u_m).map(|_| ())
    }

    /// The centre line of `u_m` in pixels relative to the base: (along, across) per grid sample.
    fn centre_line(&self, u_m: &[f64]) -> Result<(Vec<f64>, Vec<f64>)> {
        let cam = &self.camera;
        if u_m.len() != self.order.len() || u_m.iter().any(|u| !u.is_finite()) {
            return Err(Error::invalid(
                "U",
                format!("{} values", u_m.len()),
                format!("{} finite displacements (m), one per s", self.order.len()),
            ));
        }
        let n = self.order.len();
        let across: Vec<f64> = self
            .order
            .iter()
            .map(|&i| u_m[i] / cam.pixel_size_m)
            .collect();
        let mut along = vec![0.0; n];
        // The first sample may lie away from the base: straight from the base to it.
        along[0] = {
            let a0 = self.arc_px[0];
            (a0 * a0 - across[0] * across[0]).max(0.0).sqrt()
        };
        for k in 1..n {
            let da = self.arc_px[k] - self.arc_px[k - 1];
            let dv = across[k] - across[k - 1];
            if dv.abs() >= da {
                return Err(Error::invalid(
                    "U",
                    format!("slope {:.3} near s sample {k}", dv / da),
                    "|dU/da| < 1: the whisker must run along the image axis",
                ));
            }
            along[k] = along[k - 1] + (da * da - dv * dv).sqrt();
        }
        Ok((along, across))
    }

    /// The noise-free pixel values (fractions of the full scale, before quantization) of the whisker
    /// deflected by `u_m` (m, one value per s of [`Renderer::new`]), row by row.
    pub fn intensity(&self, u_m: &[f64]) -> Result<Vec<f64>> {
        let cam = &self.camera;
        let (along, across) = self.centre_line(u_m)?;
        let n = along.len();
        let (lines, span) = match self.placement.direction.axis {
            Axis::X => (cam.width, cam.height),
            Axis::Y => (cam.height, cam.width),
        };
        let (base_line, base_across) = match self.placement.direction.axis {
            Axis::X => (self.placement.base_x, self.placement.base_y),
            Axis::Y => (self.placement.base_y, self.placement.base_x),
        };
        let sign = if self.placement.direction.increasing {
            1.0
        } else {
            -1.0
        };
        let sigma = cam.blur_px;
        let m = cam.oversample;
        let mut coverage = vec![0.0f64; lines * span];
        let mut seg = 0usize;
        let mut column = vec![0.0f64; span];
        for line in 0..lines {
            column.iter_mut().for_each(|c| *c = 0.0);
            for j in 0..m {
                // Sub-line at `x` (along the axis, from the base, in pixels).
                let pos = line as f64 - 0.5 + (j as f64 + 0.5) / m as f64;
                let x = sign * (pos - base_line);
                if x < along[0] || x > along[n - 1] {
                    continue;
                }
                while seg + 2 < n && along[seg + 1] < x {
                    seg += 1;
                }
                while seg > 0 && along[seg] > x {
                    seg -= 1;
                }
                let (x0, x1) = (along[seg], along[seg + 1]);
                let t = ((x - x0) / (x1 - x0)).clamp(0.0, 1.0);
                let v = base_across + across[seg] + t * (across[seg + 1] - across[seg]);
                let r = self.half_width_px[seg]
                    + t * (self.half_width_px[seg + 1] - self.half_width_px[seg]);
                let slope = (across[seg + 1] - across[seg]) / (x1 - x0);
                let cos = 1.0 / slope.hypot(1.0);
                // Pixels that can see the strip: within r/cos + 8σ + 1 of the centre.
                let reach = r / cos + 8.0 * sigma + 1.0;
                let lo = (v - reach).floor().max(0.0) as usize;
                let hi = ((v + reach).ceil() + 1.0).clamp(0.0, span as f64) as usize;
                for (p, c) in column.iter_mut().enumerate().take(hi).skip(lo) {
                    let (e0, e1) = ((p as f64 - 0.5 - v) * cos, (p as f64 + 0.5 - v) * cos);
                    *c += (strip_primitive(e1, r, sigma) - strip_primitive(e0, r, sigma)) / cos;
                }
            }
            for (p, c) in column.iter().enumerate() {
                let (x, y) = match self.placement.direction.axis {
                    Axis::X => (line, p),
                    Axis::Y => (p, line),
                };
                coverage[y * cam.width + x] = c / m as f64;
            }
        }
        Ok(coverage
            .into_iter()
            .map(|c| cam.background + (cam.whisker - cam.background) * c.clamp(0.0, 1.0))
            .collect())
    }

    /// Frame number `index` (the noise stream) of the whisker deflected by `u_m`: [`Renderer::intensity`],
    /// then shot and read noise and quantization.
    pub fn render(&self, u_m: &[f64], index: u64, out: &mut Frame) -> Result<()> {
        let level = self.intensity(u_m)?;
        noise::expose(&self.camera, level, index, out)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn placement() -> Placement {
        Placement {
            base_x: 5.0,
            base_y: 20.0,
            direction: Direction::parse("+x").unwrap(),
        }
    }

    fn grid(n: usize, s_min: f64) -> Vec<f64> {
        (0..n)
            .map(|k| 1.0 - (1.0 - s_min) * k as f64 / (n - 1) as f64)
            .collect()
    }

    #[test]
    fn blurred_strip_conserves_the_whisker_area() {
        // Summed over a column, the coverage of a straight whisker is its width 2r in pixels (the blur
        // moves light, never creates it), and its barycenter is the centre line.
        let w = Whisker::artificial();
        let mut cam = Camera::paper(40, 80);
        cam.oversample = 1;
        cam.background = 0.0;
        cam.whisker = 1.0;
        for (blur, y0) in [(0.0, 30.3), (1.0, 40.0), (2.7, 41.77)] {
            cam.blur_px = blur;
            let s = grid(50, 0.9);
            let mut p = placement();
            p.base_y = y0;
            let r = Renderer::new(&w, cam, p, &s).unwrap();
            let img = r.intensity(&vec![0.0; s.len()]).unwrap();
            for x in [8usize, 20, 30] {
                let col: Vec<f64> = (0..80).map(|y| img[y * 40 + x]).collect();
                let sum: f64 = col.iter().sum();
                let arc = (x as f64 - 5.0) * 60e-6;
                let width = 2.0 * w.base_radius() * (1.0 - arc / w.length()) / 60e-6;
                assert!(
                    (sum - width).abs() < 1e-9 * width,
                    "blur {blur} x {x}: {sum} vs {width}"
                );
                let bary: f64 = col
                    .iter()
                    .enumerate()
                    .map(|(y, c)| y as f64 * c)
                    .sum::<f64>()
                    / sum;
                // Binning a sharp strip moves its barycenter by up to 1/(8r) px (the sawtooth of
                // round(y) − y averaged over the strip); a blur of σ ≥ 1 px makes it ~e^(−2π²σ²).
                let tol = if blur == 0.0 {
                    1.0 / (8.0 * width / 2.0)
                } else {
                    1e-6
                };
                assert!((bary - y0).abs() < tol, "blur {blur}: {bary} vs {y0}");
            }
        }
    }

    #[test]
    fn opaque_strip_covers_exactly_its_pixels() {
        // Without blur, a pixel fully inside the strip is 1, outside 0, and an edge pixel the covered
        // fraction: a strip of half-width 2.25 px centred at y = 10.5 covers rows 9..=12 fully and
        // 1/4 of rows 8 and 13 (edges at 8.25 and 12.75; row k spans k ± ½).
        let w = Whisker::artificial();
        let mut cam = Camera::paper(20, 24);
        cam.blur_px = 0.0;
        cam.background = 0.0;
        cam.whisker = 1.0;
        cam.oversample = 1;
        cam.pixel_size_m = w.base_radius() / 2.25;
        // A short stretch near the base, where r = 2.25·s px ≈ 2.25.
        let s = [1.0, 1.0 - 1e-9];
        let p = Placement {
            base_x: 3.0,
            base_y: 10.5,
            direction: Direction::parse("-x").unwrap(),
        };
        let r = Renderer::new(&w, cam, p, &s).unwrap();
        let img = r.intensity(&[0.0, 0.0]).unwrap();
        let col: Vec<f64> = (0..24).map(|y| img[y * 20 + 3]).collect();
        let expect = |y: usize| match y {
            9..=12 => 1.0,
            8 | 13 => 0.25,
            _ => 0.0,
        };
        for (y, c) in col.iter().enumerate() {
            assert!((c - expect(y)).abs() < 1e-6, "row {y}: {c}");
        }
        // Columns behind the base (the tip points to −x, so x > 3) and beyond the tip stay dark.
        assert!(img[10 * 20 + 5] == 0.0 && img[10 * 20 + 1] == 0.0);
    }

    #[test]
    fn displacement_moves_the_barycenter_by_u_over_the_pixel_size() {
        // A parabola U = c·a²: the intensity barycenter of each column sits at base_y + U/pixel to
        // a small fraction of a pixel (limited by the straight-line steps of the grid and the tilt).
        let w = Whisker::artificial();
        let mut cam = Camera::paper(200, 60);
        cam.background = 0.0;
        cam.whisker = 1.0;
        let s = grid(400, 0.8);
        let c = 2.0; // 1/m: U = 0.15 mm ≈ 2.5 px at 8.7 mm from the base
        let u: Vec<f64> = s
            .iter()
            .map(|&x| c * (w.length() * (1.0 - x)).powi(2))
            .collect();
        let r = Renderer::new(&w, cam, placement(), &s).unwrap();
        let img = r.intensity(&u).unwrap();
        for x in [20usize, 80, 150] {
            let col: Vec<f64> = (0..60).map(|y| img[y * 200 + x]).collect();
            let sum: f64 = col.iter().sum();
            let bary: f64 = col
                .iter()
                .enumerate()
                .map(|(y, c)| y as f64 * c)
                .sum::<f64>()
                / sum;
            let a = (x as f64 - 5.0) * 60e-6;
            let expect = 20.0 + c * a * a / 60e-6;
            assert!((bary - expect).abs() < 0.02, "x {x}: {bary} vs {expect}");
        }
    }

    #[test]
    fn noise_has_the_requested_statistics_and_is_deterministic() {
        // A uniform field (no whisker in view): the mean is the level, the variance is the shot noise
        // level·full_well electrons rescaled, plus the read noise; same seed and frame → same bytes,
        // another frame → other noise.
        let w = Whisker::artificial();
        let mut cam = Camera::paper(200, 200);
        cam.bit_depth = 16;
        cam.background = 0.25;
        cam.full_well_electrons = 1.0e4;
        cam.read_noise_dn = 30.0;
        let p = Placement {
            base_x: -1000.0,
            base_y: 100.0,
            direction: Direction::parse("-x").unwrap(),
        };
        let s = grid(10, 0.5);
        let r = Renderer::new(&w, cam, p, &s).unwrap();
        let (mut a, mut b, mut c) = (Frame::default(), Frame::default(), Frame::default());
        r.render(&[0.0; 10], 3, &mut a).unwrap();
        r.render(&[0.0; 10], 3, &mut b).unwrap();
        r.render(&[0.0; 10], 4, &mut c).unwrap();
        assert_eq!(a, b);
        assert_ne!(a, c);
        let v: Vec<f64> = a.pixels().iter().map(|p| p as f64).collect();
        let n = v.len() as f64;
        let mean = v.iter().sum::<f64>() / n;
        let var = v.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (n - 1.0);
        let g = 65535.0 / 1.0e4; // stored units per electron
        let expect_var = 0.25 * 1.0e4 * g * g + 30.0 * 30.0 + 1.0 / 12.0;
        let expect_mean = 0.25 * 65535.0;
        // 40 000 samples: the mean to ~4 standard errors, the variance to ~5 % (σ of the estimate
        // is √(2/n) ≈ 0.7 %).
        assert!(
            (mean - expect_mean).abs() < 4.0 * (expect_var / n).sqrt(),
            "{mean}"
        );
        assert!(
            (var / expect_var - 1.0).abs() < 0.05,
            "{var} vs {expect_var}"
        );
    }

    #[test]
    fn quantization_and_polarity() {
        // Noise-free 12-bit frames: the background is round(level·4095) and a dark whisker darkens
        // the field where it lies.
        let w = Whisker::artificial();
        let mut cam = Camera::paper(60, 40);
        cam.bit_depth = 12;
        cam.full_well_electrons = 0.0;
        cam.read_noise_dn = 0.0;
        cam.background = 0.8;
        cam.whisker = 0.15;
        let s = grid(20, 0.95);
        let r = Renderer::new(&w, cam, placement(), &s).unwrap();
        let mut f = Frame::default();
        r.render(&[0.0; 20], 0, &mut f).unwrap();
        assert_eq!(f.get(30, 2), (0.8f64 * 4095.0).round() as u16);
        assert_eq!(f.get(30, 20), (0.15f64 * 4095.0).round() as u16);
    }

    #[test]
    fn bad_input_is_refused() {
        let w = Whisker::artificial();
        let cam = Camera::paper(60, 40);
        let s = grid(20, 0.95);
        let mut bad = cam;
        bad.bit_depth = 10;
        assert!(Renderer::new(&w, bad, placement(), &s).is_err());
        let mut bad = cam;
        bad.blur_px = f64::NAN;
        assert!(Renderer::new(&w, bad, placement(), &s).is_err());
        let mut bad = cam;
        bad.width = 0;
        assert!(Renderer::new(&w, bad, placement(), &s).is_err());
        assert!(Renderer::new(&w, cam, placement(), &[1.0]).is_err());
        assert!(Renderer::new(&w, cam, placement(), &[1.0, 1.0]).is_err());
        assert!(Renderer::new(&w, cam, placement(), &[1.0, 1.2]).is_err());
        let r = Renderer::new(&w, cam, placement(), &s).unwrap();
        assert!(r.intensity(&[0.0; 3]).is_err());
        let mut u = vec![0.0; 20];
        u[3] = f64::NAN;
        assert!(r.intensity(&u).is_err());
        // A slope ≥ 1 cannot be drawn along an axis.
        let steep: Vec<f64> = s.iter().map(|x| 2.0 * w.length() * (1.0 - x)).collect();
        assert!(r.intensity(&steep).is_err());
    }
}
