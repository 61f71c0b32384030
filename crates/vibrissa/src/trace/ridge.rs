//! The ridge detector at the whisker's scale (Steger, "An unbiased detector of curvilinear
//! structures", IEEE PAMI 20:113, 1998): the image convolved with a Gaussian of standard deviation σ
//! and its first and second derivatives, evaluated at any sub-pixel point (the sampled convolution
//! Σᵢⱼ I(i, j)·g(x − i)·g(y − j) and its derivatives in x and y). A line point is where the first
//! derivative across the line vanishes, n·∇I = 0, with a second derivative nᵀHn of the polarity's
//! sign; n is the Hessian's eigenvector of largest |λ|.

use crate::track::{Frame, Pixels, Roi, Sample};

/// The smoothed image and its derivatives at a point (stored units, per pixel and pixel²).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Jet {
    /// The smoothed level I.
    pub i: f64,
    /// ∂I/∂x.
    pub ix: f64,
    /// ∂I/∂y.
    pub iy: f64,
    /// ∂²I/∂x².
    pub ixx: f64,
    /// ∂²I/∂x∂y.
    pub ixy: f64,
    /// ∂²I/∂y².
    pub iyy: f64,
}

impl Jet {
    /// The derivative along the unit vector (nx, ny).
    pub fn d1(&self, nx: f64, ny: f64) -> f64 {
        self.ix * nx + self.iy * ny
    }
    /// The second derivative along the unit vector (nx, ny), nᵀHn.
    pub fn d2(&self, nx: f64, ny: f64) -> f64 {
        self.ixx * nx * nx + 2.0 * self.ixy * nx * ny + self.iyy * ny * ny
    }
    /// The Hessian's eigenvalues (λ₁, λ₂) with |λ₁| ≥ |λ₂| and the unit eigenvector of λ₁.
    pub fn eigen(&self) -> (f64, f64, (f64, f64)) {
        let (a, b, c) = (self.ixx, self.ixy, self.iyy);
        let mean = 0.5 * (a + c);
        let r = (0.25 * (a - c) * (a - c) + b * b).sqrt();
        let (l1, l2) = if mean >= 0.0 {
            (mean + r, mean - r)
        } else {
            (mean - r, mean + r)
        };
        // (b, l1 − a) or (l1 − c, b), whichever is longer, is an eigenvector of l1.
        // (Squared lengths and a square root rather than `hypot`, whose guard against overflow
        // costs more than the rest of this function: image levels are nowhere near overflow.)
        let (v1, v2) = ((b, l1 - a), (l1 - c, b));
        let (n1, n2) = (v1.0 * v1.0 + v1.1 * v1.1, v2.0 * v2.0 + v2.1 * v2.1);
        let (v, n) = if n1 >= n2 { (v1, n1) } else { (v2, n2) };
        let n = n.sqrt();
        if n == 0.0 {
            (l1, l2, (1.0, 0.0))
        } else {
            (l1, l2, (v.0 / n, v.1 / n))
        }
    }
}

/// Gaussian derivative weights at σ, reused between evaluations.
#[derive(Debug, Clone)]
pub struct Kernel {
    sigma: f64,
    radius: i64,
    wx: [Vec<f64>; 3],
    wy: [Vec<f64>; 3],
    /// exp(−m²/2σ²) for m = −radius..=radius: the part of each tap that does not depend on the
    /// sub-pixel position (None when σ is so small that the factorisation would overflow).
    taps: Option<Vec<f64>>,
    /// The window's columns weighed down the rows by g, g', g'' (vertical pass, one per column).
    cols: [Vec<f64>; 3],
    /// The smoothing's vertical weights in f32 and the columns they weigh, for the levels
    /// ([`Kernel::level`]).
    wy32: Vec<f32>,
    cols32: Vec<f32>,
    /// The CPU has AVX2: the evaluation is also compiled for it ([`Kernel::eval_avx2`]).
    avx2: bool,
}

impl Kernel {
    /// The kernel of standard deviation `sigma` (pixels), truncated at ⌈4σ⌉.
    pub fn new(sigma: f64) -> Self {
        let radius = (4.0 * sigma).ceil().max(1.0) as i64;
        let n = (2 * radius + 1) as usize;
        let z = || vec![0.0; n];
        let s2 = sigma * sigma;
        // exp(m·f/σ²) for |m| ≤ radius, |f| ≤ ½ is computed as a power of exp(f/σ²): keep it (and
        // its inverse) well inside the range of f64.
        let taps = (0.5 * radius as f64 / s2 < 300.0).then(|| {
            (0..n)
                .map(|k| {
                    let m = k as f64 - radius as f64;
                    (-0.5 * m * m / s2).exp()
                })
                .collect()
        });
        Kernel {
            sigma,
            radius,
            wx: [z(), z(), z()],
            wy: [z(), z(), z()],
            taps,
            cols: [z(), z(), z()],
            wy32: vec![0.0; n],
            cols32: vec![0.0; n],
            avx2: has_avx2(),
        }
    }

    /// σ (pixels).
    pub fn sigma(&self) -> f64 {
        self.sigma
    }

    /// The window's reach from its centre (pixels).
    pub fn radius(&self) -> i64 {
        self.radius
    }

    /// g, g', g'' (or g alone, `derivatives` false) at the taps around `c`, the first tap at
    /// `start` = round(c) − radius. The Gaussian of tap m = k − radius, at d = m − f from c
    /// (f = c − round(c)), is factored as exp(−f²/2σ²)·exp(f/σ²)^m·exp(−m²/2σ²): two
    /// exponentials per axis instead of one per tap, and one for the level alone (equal to a few
    /// ulp; test `factored_taps_are_the_per_tap_definition`).
    #[inline(always)]
    fn weights(&self, w: &mut [Vec<f64>; 3], start: i64, c: f64, derivatives: bool) {
        let sigma = self.sigma;
        let s2 = sigma * sigma;
        let norm = 1.0 / ((2.0 * std::f64::consts::PI).sqrt() * sigma);
        let n = w[0].len();
        let r = self.radius as usize;
        match &self.taps {
            Some(taps) => {
                let f = c - (start + self.radius) as f64;
                // The common factor norm·exp(−f²/2σ²) of every tap cancels in the smoothing's
                // normalisation below: the level alone leaves it out (one exponential fewer).
                let g0 = if derivatives {
                    norm * (-0.5 * f * f / s2).exp()
                } else {
                    1.0
                };
                let up = (f / s2).exp();
                let down = 1.0 / up;
                let mut e = g0;
                for k in r..n {
                    w[0][k] = e * taps[k];
                    e *= up;
                }
                let mut e = g0 * down;
                for k in (0..r).rev() {
                    w[0][k] = e * taps[k];
                    e *= down;
                }
            }
            None => {
                for (k, g) in w[0].iter_mut().enumerate() {
                    let d = (start + k as i64) as f64 - c;
                    *g = norm * (-0.5 * d * d / s2).exp();
                }
            }
        }
        if derivatives {
            let inv = 1.0 / s2;
            let d0 = start as f64 - c;
            let (g, rest) = w.split_at_mut(1);
            let (w1, w2) = rest.split_at_mut(1);
            for (k, ((g, a), b)) in g[0]
                .iter()
                .zip(w1[0].iter_mut())
                .zip(w2[0].iter_mut())
                .enumerate()
            {
                let d = d0 + k as f64;
                // Derivatives with respect to the evaluation point c: ∂/∂c g(i − c).
                *a = g * d * inv;
                *b = g * (d * d * inv - 1.0) * inv;
            }
        }
        // The truncated taps leak a uniform level into the derivatives (a bias that moves with the
        // sub-pixel position): make the smoothing sum to 1 and the derivative taps to 0.
        let s0 = 1.0 / w[0].iter().sum::<f64>();
        w[0].iter_mut().for_each(|v| *v *= s0);
        if derivatives {
            let inv_n = 1.0 / n as f64;
            for wd in w.iter_mut().skip(1) {
                let m = wd.iter().sum::<f64>() * inv_n;
                wd.iter_mut().for_each(|v| *v -= m);
            }
        }
    }

    /// The first tap of the window around (x, y), or None when it leaves `roi`.
    fn window(&self, roi: &Roi, x: f64, y: f64) -> Option<(i64, i64)> {
        if !(x.is_finite() && y.is_finite()) {
            return None;
        }
        let (cx, cy) = (round(x), round(y));
        let r = self.radius;
        let (x0, y0) = (cx - r, cy - r);
        if x0 < roi.x0 as i64
            || y0 < roi.y0 as i64
            || cx + r >= roi.x1 as i64
            || cy + r >= roi.y1 as i64
        {
            return None;
        }
        Some((x0, y0))
    }

    /// The derivatives of the smoothed `frame` at (x, y), or None when the window leaves `roi`.
    pub fn jet(&mut self, frame: &Frame, roi: &Roi, x: f64, y: f64) -> Option<Jet> {
        let (x0, y0) = self.window(roi, x, y)?;
        Some(self.eval(frame, x0, y0, x, y))
    }

    /// The smoothed level of `frame` at (x, y) alone, or None when the window leaves `roi`: the
    /// `i` of [`Kernel::jet`] to within (n + 2)·2⁻²⁴ of the window's largest pixel (n taps), its
    /// vertical pass being summed in f32 (eight AVX2 lanes where the jet has four; exact pixels,
    /// the weights rounded to f32). What the neighbour and contrast checks compare to thresholds
    /// of whole grey levels; the jet, which places the points, stays in f64.
    pub fn level(&mut self, frame: &Frame, roi: &Roi, x: f64, y: f64) -> Option<f64> {
        let (x0, y0) = self.window(roi, x, y)?;
        Some(self.level_from(frame, x0, y0, x, y))
    }

    /// The smoothed levels of `frame` at `N` ≤ 8 points at once (each the [`Kernel::level`] there,
    /// to the bit), or None when a window leaves `roi`. The tap weights of the 2N axes are computed
    /// side by side, one axis per vector lane (each lane the same operations in the same order as
    /// `weights`), instead of one axis after the other in dependent chains of 13 multiplications and
    /// additions: what the neighbour check's six levels per step cost most (`follow::crowded`).
    pub fn levels<const N: usize>(
        &mut self,
        frame: &Frame,
        roi: &Roi,
        points: [(f64, f64); N],
    ) -> Option<[f64; N]> {
        let mut starts = [(0i64, 0i64); N];
        for (s, &(x, y)) in starts.iter_mut().zip(&points) {
            *s = self.window(roi, x, y)?;
        }
        if N > AXES / 2 || self.wx[0].len() > LANES || self.taps.is_none() {
            let mut out = [0.0; N];
            for (o, (&(x, y), &(x0, y0))) in out.iter_mut().zip(points.iter().zip(&starts)) {
                *o = self.level_from(frame, x0, y0, x, y);
            }
            return Some(out);
        }
        #[cfg(target_arch = "x86_64")]
        if self.avx2 {
            // SAFETY: `avx2` is set only when the CPU reports AVX2 (`has_avx2`).
            return Some(unsafe { self.levels_avx2(frame, &points, &starts) });
        }
        Some(self.levels_inline(frame, &points, &starts))
    }

    /// [`Kernel::levels_inline`] compiled for AVX2 (see [`Kernel::eval_avx2`]).
    ///
    /// # Safety
    /// The CPU must have AVX2.
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2")]
    unsafe fn levels_avx2<const N: usize>(
        &mut self,
        frame: &Frame,
        points: &[(f64, f64); N],
        starts: &[(i64, i64); N],
    ) -> [f64; N] {
        self.levels_inline(frame, points, starts)
    }

    /// The levels at `points` whose windows start at `starts`: N ≤ AXES / 2, a window of at most
    /// `LANES` taps, factored taps (checked by [`Kernel::levels`]).
    #[inline(always)]
    fn levels_inline<const N: usize>(
        &mut self,
        frame: &Frame,
        points: &[(f64, f64); N],
        starts: &[(i64, i64); N],
    ) -> [f64; N] {
        let n = self.wx[0].len();
        let r = self.radius as usize;
        let s2 = self.sigma * self.sigma;
        // Lane l < N: the x axis of point l; N + l: its y axis; the lanes past 2N are unused.
        let mut f = [0.0f64; AXES];
        for (l, (&(x, y), &(x0, y0))) in points.iter().zip(starts).enumerate() {
            f[l] = x - (x0 + self.radius) as f64;
            f[N + l] = y - (y0 + self.radius) as f64;
        }
        // As in `weights` without derivatives: the common factor of the taps left out.
        let g0 = [1.0f64; AXES];
        let (mut up, mut down) = ([0.0f64; AXES], [0.0f64; AXES]);
        for l in 0..2 * N {
            up[l] = (f[l] / s2).exp();
            down[l] = 1.0 / up[l];
        }
        // w[k][l]: tap k of axis l, as `weights` makes it.
        let taps = self.taps.as_deref().unwrap_or(&[]);
        let mut w = [[0.0f64; AXES]; LANES];
        let mut e = g0;
        for k in r..n {
            for l in 0..AXES {
                w[k][l] = e[l] * taps[k];
                e[l] *= up[l];
            }
        }
        for l in 0..AXES {
            e[l] = g0[l] * down[l];
        }
        for k in (0..r).rev() {
            for l in 0..AXES {
                w[k][l] = e[l] * taps[k];
                e[l] *= down[l];
            }
        }
        let mut sum = [0.0f64; AXES];
        for row in &w[..n] {
            for l in 0..AXES {
                sum[l] += row[l];
            }
        }
        for s in &mut sum {
            *s = 1.0 / *s;
        }
        let mut out = [0.0; N];
        for (l, (o, &(x0, y0))) in out.iter_mut().zip(starts).enumerate() {
            for (k, row) in w[..n].iter().enumerate() {
                self.wx[0][k] = row[l] * sum[l];
                self.wy32[k] = (row[N + l] * sum[N + l]) as f32;
            }
            *o = self.smooth(frame, x0 as usize, y0 as usize);
        }
        out
    }

    /// The level at (x, y), whose window starts at (x0, y0), through the AVX2 build of the same
    /// code where the CPU has it ([`Kernel::level`]).
    fn level_from(&mut self, frame: &Frame, x0: i64, y0: i64, x: f64, y: f64) -> f64 {
        #[cfg(target_arch = "x86_64")]
        if self.avx2 {
            // SAFETY: `avx2` is set only when the CPU reports AVX2 (`has_avx2`).
            return unsafe { self.level_avx2(frame, x0, y0, x, y) };
        }
        self.level_inline(frame, x0, y0, x, y)
    }

    /// [`Kernel::level_inline`] compiled for AVX2 (see [`Kernel::eval_avx2`]).
    ///
    /// # Safety
    /// The CPU must have AVX2.
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2")]
    unsafe fn level_avx2(&mut self, frame: &Frame, x0: i64, y0: i64, x: f64, y: f64) -> f64 {
        self.level_inline(frame, x0, y0, x, y)
    }

    #[inline(always)]
    fn level_inline(&mut self, frame: &Frame, x0: i64, y0: i64, x: f64, y: f64) -> f64 {
        let mut wx = std::mem::take(&mut self.wx);
        let mut wy = std::mem::take(&mut self.wy);
        self.weights(&mut wx, x0, x, false);
        self.weights(&mut wy, y0, y, false);
        for (a, &b) in self.wy32.iter_mut().zip(&wy[0]) {
            *a = b as f32;
        }
        self.wx = wx;
        self.wy = wy;
        self.smooth(frame, x0 as usize, y0 as usize)
    }

    /// The smoothing over the window from (x0, y0) by `wx[0]` across and `wy32` down: each
    /// column's f32 sum Σⱼ wⱼ·Iⱼ added row after row from 0 (every row read `LANES` wide where the
    /// window fits the lanes, as [`Kernel::convolve_lanes`]; the same operations, column by column,
    /// in the general loop), then the f64 sum across the columns.
    #[inline(always)]
    fn smooth(&mut self, frame: &Frame, x0: usize, y0: usize) -> f64 {
        match frame.pixels() {
            Pixels::U8(p) => self.smooth_pixels(p, frame.width(), x0, y0),
            Pixels::U16(p) => self.smooth_pixels(p, frame.width(), x0, y0),
        }
    }

    #[inline(always)]
    fn smooth_pixels<T: Sample>(&mut self, p: &[T], width: usize, x0: usize, y0: usize) -> f64 {
        let n = self.wx[0].len();
        if n <= LANES && (y0 + n - 1) * width + x0 + LANES <= p.len() {
            self.smooth_lanes(p, width, x0, y0)
        } else {
            self.smooth_any(p, width, x0, y0)
        }
    }

    /// [`Kernel::smooth`] for windows of at most `LANES` columns.
    #[inline(always)]
    fn smooth_lanes<T: Sample>(&self, p: &[T], width: usize, x0: usize, y0: usize) -> f64 {
        let n = self.wx[0].len();
        let mut c = [0.0f32; LANES];
        for j in 0..n {
            let start = (y0 + j) * width + x0;
            let Some(row) = p.get(start..start + LANES) else {
                // Unreachable: the caller checked the last row.
                break;
            };
            let mut v = [0.0f32; LANES];
            for (v, s) in v.iter_mut().zip(row) {
                *v = s.value() as f32;
            }
            let a = self.wy32[j];
            for k in 0..LANES {
                c[k] += a * v[k];
            }
        }
        across(&self.wx[0], &c)
    }

    /// [`Kernel::smooth`] for any window.
    #[inline(always)]
    fn smooth_any<T: Sample>(&mut self, p: &[T], width: usize, x0: usize, y0: usize) -> f64 {
        let n = self.wx[0].len();
        let mut c = std::mem::take(&mut self.cols32);
        c.fill(0.0);
        for (j, &a) in self.wy32.iter().enumerate() {
            let row = &p[(y0 + j) * width + x0..(y0 + j) * width + x0 + n];
            for (c, s) in c.iter_mut().zip(row) {
                *c += a * s.value() as f32;
            }
        }
        let out = across(&self.wx[0], &c);
        self.cols32 = c;
        out
    }

    /// The jet at (x, y), whose window starts at (x0, y0), through the AVX2 build of the same code
    /// where the CPU has it.
    fn eval(&mut self, frame: &Frame, x0: i64, y0: i64, x: f64, y: f64) -> Jet {
        #[cfg(target_arch = "x86_64")]
        if self.avx2 {
            // SAFETY: `avx2` is set only when the CPU reports AVX2 (`has_avx2`).
            return unsafe { self.eval_avx2(frame, x0, y0, x, y) };
        }
        self.eval_inline(frame, x0, y0, x, y)
    }

    /// [`Kernel::eval_inline`] compiled for AVX2: four f64 lanes instead of baseline x86-64's two.
    /// No fused multiply-add (not enabled; Rust never contracts a·b + c by itself), and the
    /// vectorised loops are lane by lane (one column, one tap each), so every value is the same
    /// sequence of IEEE operations as in the baseline build: the same bits on every machine
    /// (test `avx2_and_baseline_builds_agree_to_the_bit`).
    ///
    /// # Safety
    /// The CPU must have AVX2.
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2")]
    unsafe fn eval_avx2(&mut self, frame: &Frame, x0: i64, y0: i64, x: f64, y: f64) -> Jet {
        self.eval_inline(frame, x0, y0, x, y)
    }

    #[inline(always)]
    fn eval_inline(&mut self, frame: &Frame, x0: i64, y0: i64, x: f64, y: f64) -> Jet {
        let mut wx = std::mem::take(&mut self.wx);
        let mut wy = std::mem::take(&mut self.wy);
        self.weights(&mut wx, x0, x, true);
        self.weights(&mut wy, y0, y, true);
        self.wx = wx;
        self.wy = wy;
        let (x0, y0) = (x0 as usize, y0 as usize);
        match frame.pixels() {
            Pixels::U8(p) => self.convolve(p, frame.width(), x0, y0),
            Pixels::U16(p) => self.convolve(p, frame.width(), x0, y0),
        }
    }

    /// The separable convolution over the window from (x0, y0): down each column by the vertical
    /// weights first (g, g', g''), the columns side by side so that the inner loop runs along a row
    /// of pixels, then across by the horizontal weights.
    #[inline(always)]
    fn convolve<T: Sample>(&mut self, p: &[T], width: usize, x0: usize, y0: usize) -> Jet {
        let n = self.wx[0].len();
        // The window's last row read LANES wide must stay inside the frame's buffer.
        if n <= LANES && (y0 + n - 1) * width + x0 + LANES <= p.len() {
            self.convolve_lanes(p, width, x0, y0)
        } else {
            self.convolve_any(p, width, x0, y0)
        }
    }

    /// [`Kernel::convolve`] for any window.
    #[inline(always)]
    fn convolve_any<T: Sample>(&mut self, p: &[T], width: usize, x0: usize, y0: usize) -> Jet {
        let n = self.wx[0].len();
        let [c0, c1, c2] = &mut self.cols;
        let (c0, c1, c2) = (&mut c0[..n], &mut c1[..n], &mut c2[..n]);
        c0.fill(0.0);
        c1.fill(0.0);
        c2.fill(0.0);
        let [v0, v1, v2] = &self.wy;
        for j in 0..n {
            let row = &p[(y0 + j) * width + x0..(y0 + j) * width + x0 + n];
            let (a0, a1, a2) = (v0[j], v1[j], v2[j]);
            for (((c0, c1), c2), v) in c0.iter_mut().zip(c1.iter_mut()).zip(c2.iter_mut()).zip(row)
            {
                let v = v.value() as f64;
                *c0 += a0 * v;
                *c1 += a1 * v;
                *c2 += a2 * v;
            }
        }
        jet_of_columns(&self.wx, c0, c1, c2)
    }

    /// [`Kernel::convolve`] for windows of at most `LANES` columns (σ ≤ 1.5 px: 13): the columns'
    /// sums held in fixed arrays (registers, not memory) and every row read `LANES` pixels wide
    /// (the columns past the window are summed and not used). The same operations in the same
    /// order as the general loop: each column's sum is Σⱼ wⱼ·Iⱼ added row after row from 0, the
    /// dot products across the columns are the same sequential sums.
    #[inline(always)]
    fn convolve_lanes<T: Sample>(&self, p: &[T], width: usize, x0: usize, y0: usize) -> Jet {
        let n = self.wx[0].len();
        let [v0, v1, v2] = &self.wy;
        let (mut c0, mut c1, mut c2) = ([0.0f64; LANES], [0.0f64; LANES], [0.0f64; LANES]);
        for j in 0..n {
            let start = (y0 + j) * width + x0;
            let Some(row) = p.get(start..start + LANES) else {
                // Unreachable: the caller checked the last row.
                break;
            };
            let mut v = [0.0f64; LANES];
            for (v, s) in v.iter_mut().zip(row) {
                *v = s.value() as f64;
            }
            let (a0, a1, a2) = (v0[j], v1[j], v2[j]);
            for k in 0..LANES {
                c0[k] += a0 * v[k];
                c1[k] += a1 * v[k];
                c2[k] += a2 * v[k];
            }
        }
        jet_of_columns(&self.wx, &c0[..n], &c1[..n], &c2[..n])
    }
}

/// Columns of the fixed-width evaluation ([`Kernel::convolve_lanes`]): the 13 taps of σ ≤ 1.5 px
/// (radius ⌈4σ⌉ = 6) and up to 16, four AVX2 or eight SSE2 registers of f64.
const LANES: usize = 16;

/// Axes whose tap weights [`Kernel::levels`] computes side by side: two per point, up to 8 points
/// (four AVX2 registers of f64 per tap).
const AXES: usize = 16;

/// `x.round() as i64` (half away from zero) for |x| < 2⁶³, without the call to libm's `round`
/// that baseline x86-64 (no SSE4.1) makes: the truncation and the fraction x − trunc(x) are exact.
#[inline(always)]
fn round(x: f64) -> i64 {
    // From 2⁵² on every f64 is an integer (and the cast saturates far out); NaN gives 0 below,
    // as the cast.
    if x.abs() >= 4_503_599_627_370_496.0 {
        return x as i64;
    }
    let t = x as i64;
    let f = x - t as f64;
    if f >= 0.5 {
        t + 1
    } else if f <= -0.5 {
        t - 1
    } else {
        t
    }
}

/// Whether the CPU has AVX2 (never on other architectures).
fn has_avx2() -> bool {
    #[cfg(target_arch = "x86_64")]
    {
        std::arch::is_x86_feature_detected!("avx2")
    }
    #[cfg(not(target_arch = "x86_64"))]
    {
        false
    }
}

/// The level from the window's columns weighed down the rows (`c`, f32; the columns past the
/// weights `w` are not used), across them by `w`: the sequential f64 sum.
#[inline(always)]
fn across(w: &[f64], c: &[f32]) -> f64 {
    w.iter().zip(c).map(|(w, &c)| w * c as f64).sum::<f64>()
}

/// The jet from the window's columns weighed down the rows by g, g', g'' (`c0`, `c1`, `c2`),
/// across them by the horizontal weights `wx`.
fn jet_of_columns(wx: &[Vec<f64>; 3], c0: &[f64], c1: &[f64], c2: &[f64]) -> Jet {
    let [w0, w1, w2] = wx;
    let dot = |a: &[f64], b: &[f64]| a.iter().zip(b).map(|(x, y)| x * y).sum::<f64>();
    Jet {
        i: dot(w0, c0),
        ix: dot(w1, c0),
        ixx: dot(w2, c0),
        iy: dot(w0, c1),
        ixy: dot(w1, c1),
        iyy: dot(w0, c2),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn round_is_the_standard_rounding() {
        let mut x = -40.0f64;
        while x < 40.0 {
            for v in [
                x,
                x + 0.5,
                -(x + 0.5),
                x + 0.5 - 1e-15,
                x.next_up(),
                x.next_down(),
            ] {
                assert_eq!(round(v), v.round() as i64, "{v}");
            }
            x += 0.037;
        }
        for v in [
            0.49999999999999994,
            -0.49999999999999994,
            2.5,
            -2.5,
            1e300,
            -1e300,
            4.6e15,
            f64::NAN,
        ] {
            assert_eq!(round(v), v.round() as i64, "{v}");
        }
    }

    #[test]
    fn derivatives_of_a_quadratic_image() {
        // I = 3x² − 2xy + y² + 5x (+ 3000): the smoothed image of a quadratic is the quadratic plus a
        // constant, so the derivatives at any point are those of the polynomial (up to the kernel's
        // truncation at 4σ: ~1 % on the second moments).
        let (w, h) = (40, 40);
        let px: Vec<u16> = (0..w * h)
            .map(|i| {
                let (x, y) = ((i % w) as f64 - 20.0, (i / w) as f64 - 20.0);
                (3.0 * x * x - 2.0 * x * y + y * y + 5.0 * x + 3000.0) as u16
            })
            .collect();
        let f = Frame::from_pixels(w, h, px).unwrap();
        let roi = Roi::new(0, 0, w, h, w, h).unwrap();
        let mut k = Kernel::new(1.5);
        let (x, y) = (21.3, 18.6);
        let j = k.jet(&f, &roi, x, y).unwrap();
        let (u, v) = (x - 20.0, y - 20.0);
        let tol = |e: f64| (2e-2 * e.abs()).max(2e-2);
        let value = 3.0 * u * u - 2.0 * u * v + v * v + 5.0 * u + 3000.0;
        // Smoothing adds σ²·(∂²I/∂x² + ∂²I/∂y²)/2 = 1.5²·4 to a quadratic.
        assert!((j.i - (value + 2.25 * 4.0)).abs() < 1.0, "{j:?}");
        assert!(
            (j.ix - (6.0 * u - 2.0 * v + 5.0)).abs() < tol(6.0 * u),
            "{j:?}"
        );
        assert!((j.iy - (-2.0 * u + 2.0 * v)).abs() < tol(2.0), "{j:?}");
        assert!((j.ixx - 6.0).abs() < tol(6.0), "{j:?}");
        assert!((j.ixy + 2.0).abs() < tol(2.0), "{j:?}");
        assert!((j.iyy - 2.0).abs() < tol(2.0), "{j:?}");
        // Near the border the window leaves the region.
        assert!(k.jet(&f, &roi, 2.0, 20.0).is_none());
    }

    /// The taps around `c` by the definition: every tap's Gaussian and derivatives from its own
    /// exponential, normalised as `weights` says (the first tap and the three weights).
    fn reference_taps(sigma: f64, c: f64) -> (i64, [Vec<f64>; 3]) {
        let r = (4.0 * sigma).ceil().max(1.0) as i64;
        let start = c.round() as i64 - r;
        let s2 = sigma * sigma;
        let mut w = [Vec::new(), Vec::new(), Vec::new()];
        for k in 0..(2 * r + 1) {
            let d = (start + k) as f64 - c;
            let g = (-0.5 * d * d / s2).exp() / ((2.0 * std::f64::consts::PI).sqrt() * sigma);
            w[0].push(g);
            w[1].push(g * d / s2);
            w[2].push(g * (d * d / s2 - 1.0) / s2);
        }
        let n = w[0].len() as f64;
        let s0: f64 = w[0].iter().sum();
        w[0].iter_mut().for_each(|v| *v /= s0);
        for wd in w.iter_mut().skip(1) {
            let m = wd.iter().sum::<f64>() / n;
            wd.iter_mut().for_each(|v| *v -= m);
        }
        (start, w)
    }

    #[test]
    fn factored_taps_are_the_per_tap_definition() {
        // The factorisation exp(−f²/2σ²)·exp(f/σ²)^m·exp(−m²/2σ²) against one exponential per
        // tap, with and without the common factor that the level leaves out; σ from the smallest
        // useful to a wide one, and a tiny σ whose factorisation would overflow.
        for sigma in [0.04, 0.5, 1.0, 1.5, 2.7, 6.0] {
            let k = Kernel::new(sigma);
            let scale = 1.0 / sigma.min(1.0).powi(2);
            for c in [30.0, 29.5, 31.49, 30.37, 28.81, 31.5, 30.4999] {
                let (start, e) = reference_taps(sigma, c);
                let n = e[0].len();
                for derivatives in [true, false] {
                    let mut w = [vec![0.0; n], vec![0.0; n], vec![0.0; n]];
                    k.weights(&mut w, start, c, derivatives);
                    let orders = if derivatives { 3 } else { 1 };
                    for (got, want) in w.iter().zip(&e).take(orders) {
                        for (a, b) in got.iter().zip(want) {
                            assert!(
                                (a - b).abs() <= 1e-13 * scale,
                                "σ {sigma} at {c}: {a} vs {b}"
                            );
                        }
                    }
                }
            }
        }
    }

    /// The jet by the definition: the taps of `reference_taps` summed over the window in the plain
    /// double loop.
    #[allow(clippy::needless_range_loop)]
    fn reference_jet(f: &Frame, sigma: f64, x: f64, y: f64) -> Jet {
        let ((sx, wx), (sy, wy)) = (reference_taps(sigma, x), reference_taps(sigma, y));
        let mut j = Jet::default();
        for a in 0..wy[0].len() {
            for b in 0..wx[0].len() {
                let v = f.get((sx + b as i64) as usize, (sy + a as i64) as usize) as f64;
                j.i += wy[0][a] * wx[0][b] * v;
                j.ix += wy[0][a] * wx[1][b] * v;
                j.ixx += wy[0][a] * wx[2][b] * v;
                j.iy += wy[1][a] * wx[0][b] * v;
                j.ixy += wy[1][a] * wx[1][b] * v;
                j.iyy += wy[2][a] * wx[0][b] * v;
            }
        }
        j
    }

    #[test]
    fn factored_taps_and_separable_passes_match_the_definition() {
        // A textured 8-bit image; σ from the smallest useful to a wide one, and a tiny σ whose
        // factorisation would overflow (the direct exponentials then).
        let (w, h) = (60, 60);
        let px: Vec<u8> = (0..w * h)
            .map(|i| ((i * 7919 + (i / w) * 104_729) % 251) as u8)
            .collect();
        let f = Frame::from_pixels_u8(w, h, px).unwrap();
        let roi = Roi::new(0, 0, w, h, w, h).unwrap();
        for sigma in [0.04, 0.5, 1.0, 1.5, 2.7, 6.0] {
            let mut k = Kernel::new(sigma);
            // At σ = 0.04 the taps 1 px away underflow: only points near a pixel have a level.
            let points: &[(f64, f64)] = if sigma < 0.1 {
                &[(30.0, 30.0), (30.1, 29.95)]
            } else {
                &[(30.0, 30.0), (29.5, 31.49), (30.37, 28.81), (31.5, 30.5)]
            };
            for &(x, y) in points {
                let j = k.jet(&f, &roi, x, y).unwrap();
                let e = reference_jet(&f, sigma, x, y);
                let scale = 255.0 / sigma.min(1.0).powi(2);
                for (a, b) in [
                    (j.i, e.i),
                    (j.ix, e.ix),
                    (j.iy, e.iy),
                    (j.ixx, e.ixx),
                    (j.ixy, e.ixy),
                    (j.iyy, e.iyy),
                ] {
                    assert!(
                        (a - b).abs() <= 1e-11 * scale,
                        "σ {sigma} at {x},{y}: {j:?} vs {e:?}"
                    );
                }
                // The level alone is the jet's, to the f32 pass's bound: each column's sum of n
                // weighed pixels (weights summing to 1) and the weights' own rounding, ≤ (n + 2)
                // units of 2⁻²⁴ of the largest pixel.
                let n = k.wx[0].len() as f64;
                let bound = (n + 2.0) * f32::EPSILON as f64 / 2.0 * 255.0 + 1e-11 * 255.0;
                let l = k.level(&f, &roi, x, y).unwrap();
                assert!((l - e.i).abs() <= bound, "σ {sigma}: {l} vs {}", e.i);
            }
        }
    }

    /// The bits of a jet, for comparisons that must be exact.
    fn bits(j: &Jet) -> [u64; 6] {
        [j.i, j.ix, j.iy, j.ixx, j.ixy, j.iyy].map(f64::to_bits)
    }

    #[test]
    fn fixed_width_and_avx2_paths_give_the_general_loops_bits() {
        // The fixed-width columns and the AVX2 build are the same operations in the same order as
        // the general loops over the window: equal to the bit, for 8- and 16-bit frames, σ whose
        // window fits the lanes and σ whose window does not.
        let (w, h) = (48, 40);
        let a: Vec<u8> = (0..w * h)
            .map(|i| ((i * 7919 + (i / w) * 104_729) % 251) as u8)
            .collect();
        let b: Vec<u16> = a.iter().map(|&v| v as u16 * 257 + 3).collect();
        let frames = [
            Frame::from_pixels_u8(w, h, a).unwrap(),
            Frame::from_pixels(w, h, b).unwrap(),
        ];
        let roi = Roi::new(0, 0, w, h, w, h).unwrap();
        for f in &frames {
            for sigma in [0.7, 1.5, 1.9] {
                let mut k = Kernel::new(sigma);
                for &(x, y) in &[(20.0, 20.0), (19.37, 21.62), (24.5, 17.49)] {
                    let (x0, y0) = k.window(&roi, x, y).unwrap();
                    let general = |k: &mut Kernel, derivatives: bool| {
                        let mut wx = std::mem::take(&mut k.wx);
                        let mut wy = std::mem::take(&mut k.wy);
                        k.weights(&mut wx, x0, x, derivatives);
                        k.weights(&mut wy, y0, y, derivatives);
                        k.wx = wx;
                        k.wy = wy;
                        for (a, &b) in k.wy32.iter_mut().zip(&k.wy[0]) {
                            *a = b as f32;
                        }
                        let (x0, y0) = (x0 as usize, y0 as usize);
                        match (f.pixels(), derivatives) {
                            (Pixels::U8(p), true) => k.convolve_any(p, w, x0, y0),
                            (Pixels::U16(p), true) => k.convolve_any(p, w, x0, y0),
                            (Pixels::U8(p), false) => Jet {
                                i: k.smooth_any(p, w, x0, y0),
                                ..Jet::default()
                            },
                            (Pixels::U16(p), false) => Jet {
                                i: k.smooth_any(p, w, x0, y0),
                                ..Jet::default()
                            },
                        }
                    };
                    let (jet, level) = (general(&mut k, true), general(&mut k, false).i);
                    for avx2 in [false, has_avx2()] {
                        k.avx2 = avx2;
                        assert_eq!(
                            bits(&k.jet(f, &roi, x, y).unwrap()),
                            bits(&jet),
                            "σ {sigma}"
                        );
                        let l = k.level(f, &roi, x, y).unwrap();
                        assert_eq!(l.to_bits(), level.to_bits(), "σ {sigma}");
                    }
                }
            }
        }
    }

    #[test]
    fn levels_at_once_are_each_levels_bits() {
        let (w, h) = (48, 40);
        let px: Vec<u8> = (0..w * h)
            .map(|i| ((i * 7919 + (i / w) * 104_729) % 251) as u8)
            .collect();
        let f = Frame::from_pixels_u8(w, h, px).unwrap();
        let roi = Roi::new(0, 0, w, h, w, h).unwrap();
        let points = [
            (20.0, 20.0),
            (19.37, 21.62),
            (24.5, 17.49),
            (17.01, 22.98),
            (22.6, 19.5),
            (21.25, 20.75),
        ];
        // σ 1.5: the lanes; σ 1.9 (17 taps) and 0.04 (taps not factored): one level after another.
        for sigma in [0.7, 1.5, 1.9, 0.04] {
            let mut k = Kernel::new(sigma);
            for avx2 in [false, has_avx2()] {
                k.avx2 = avx2;
                let all = k.levels(&f, &roi, points).unwrap();
                for (&(x, y), l) in points.iter().zip(all) {
                    let one = k.level(&f, &roi, x, y).unwrap();
                    assert_eq!(l.to_bits(), one.to_bits(), "σ {sigma} at {x},{y}");
                }
                // Two and four at once (the neighbour check past the tip, `follow::crowded`):
                // the same bits as all six.
                let [a, b, c, d, e, g] = points;
                let two = k.levels(&f, &roi, [a, d]).unwrap();
                let four = k.levels(&f, &roi, [b, c, e, g]).unwrap();
                let split = [two[0], four[0], four[1], two[1], four[2], four[3]];
                assert_eq!(split.map(f64::to_bits), all.map(f64::to_bits), "σ {sigma}");
            }
            // One window outside the region: None, as `level` there.
            let mut out = points;
            out[3] = (0.0, 20.0);
            assert!(k.levels(&f, &roi, out).is_none());
        }
    }

    #[test]
    fn eigen_decomposition() {
        // H = [[−4, 1], [1, −1]]: λ = (−5 ± √(9 + 4))/2; the eigenvector of the largest |λ|.
        let j = Jet {
            ixx: -4.0,
            ixy: 1.0,
            iyy: -1.0,
            ..Jet::default()
        };
        let (l1, l2, (nx, ny)) = j.eigen();
        let s = 13f64.sqrt();
        assert!((l1 - (-5.0 - s) / 2.0).abs() < 1e-12 && (l2 - (-5.0 + s) / 2.0).abs() < 1e-12);
        // H n = λ₁ n.
        assert!((-4.0 * nx + ny - l1 * nx).abs() < 1e-12);
        assert!((nx - ny - l1 * ny).abs() < 1e-12);
        assert!((j.d2(nx, ny) - l1).abs() < 1e-12);
    }
}
