//! The whisker's position across each line of the image, with sub-pixel resolution, as the
//! intensity barycenter (§2.2): for a whisker along x, in each column of the region of interest, the
//! brightest pixel is found, then the barycenter of the intensities in a window of ±`half_window`
//! pixels around it, above a level: the window's lowest value (the paper's plain barycenter), or —
//! the default — the local background, the mean of the pixels just beyond the window on both sides,
//! with a Gaussian window that follows the estimate. A column whose peak does not rise
//! `min_contrast` above that level holds no whisker and gives NaN: it is flagged, never guessed.
//!
//! Why: above the window's minimum, every background pixel of the window has a positive weight
//! (its noise above the lowest noise sample), which pulls the barycenter toward the window's centre,
//! the brightest pixel; a window wider than the whisker holds more of them. Above the true
//! background level the noise weighs zero on average; a smooth window centred on the estimate
//! weighs a symmetric section symmetrically (no pull toward a pixel) and gives the noise of the
//! section's flanks little weight. [`matched_half_window`] sizes the window to the section.

use super::{Background, Frame, Pixels, Polarity, Sample};
use crate::error::{Error, Result};

/// The image axis the whisker runs along.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Axis {
    /// Along x: one position (a y) per column.
    X,
    /// Along y: one position (an x) per row.
    Y,
}

/// The whisker's direction from its base toward its tip, along an image axis.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Direction {
    /// The axis.
    pub axis: Axis,
    /// True when the tip lies toward increasing coordinates (`+x`, `+y`).
    pub increasing: bool,
}

impl Direction {
    /// Parses `+x`, `-x`, `+y` or `-y` (`x` alone means `+x`).
    pub fn parse(text: &str) -> Result<Self> {
        let t = text.trim().to_ascii_lowercase();
        let (increasing, axis) = match t.as_str() {
            "+x" | "x" => (true, Axis::X),
            "-x" => (false, Axis::X),
            "+y" | "y" => (true, Axis::Y),
            "-y" => (false, Axis::Y),
            _ => return Err(Error::invalid("direction", text, "one of +x, -x, +y, -y")),
        };
        Ok(Direction { axis, increasing })
    }
}

/// A rectangle of pixels, columns `x0..x1` and rows `y0..y1` (ends excluded).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Roi {
    /// First column.
    pub x0: usize,
    /// First row.
    pub y0: usize,
    /// One past the last column.
    pub x1: usize,
    /// One past the last row.
    pub y1: usize,
}

impl Roi {
    /// A region checked against a `width × height` frame: non-empty and inside it.
    pub fn new(
        x0: usize,
        y0: usize,
        x1: usize,
        y1: usize,
        width: usize,
        height: usize,
    ) -> Result<Self> {
        if x0 >= x1 || y0 >= y1 || x1 > width || y1 > height {
            return Err(Error::invalid(
                "roi",
                format!("{x0},{y0},{x1},{y1}"),
                format!("X0,Y0,X1,Y1 with 0 ≤ X0 < X1 ≤ {width} and 0 ≤ Y0 < Y1 ≤ {height}"),
            ));
        }
        Ok(Roi { x0, y0, x1, y1 })
    }

    /// The lines tracked for a whisker along `axis`: the columns (X) or the rows (Y).
    pub fn lines(&self, axis: Axis) -> std::ops::Range<usize> {
        match axis {
            Axis::X => self.x0..self.x1,
            Axis::Y => self.y0..self.y1,
        }
    }
}

/// How to find the whisker across a line.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BarycenterOptions {
    /// Bright whisker on dark, or dark on bright.
    pub polarity: Polarity,
    /// Half-width of the barycenter window around the extreme pixel (pixels).
    pub half_window: usize,
    /// Least rise of the peak above the level, in stored units, for a line to hold a whisker.
    pub min_contrast: f64,
    /// The level and the weights of the barycenter: when true, above the local background (the
    /// mean of the `half_window + 1` pixels beyond ±`half_window` on each side), with a Gaussian
    /// weight of standard deviation `half_window`/2 centred on the estimate and moved onto it pass
    /// after pass (at most [`CENTRING_PASSES`]); when false (or when the region leaves fewer than two
    /// pixels beside the window), the paper's plain barycenter: uniform weights over ±`half_window`
    /// around the brightest pixel, above the window's lowest value.
    pub local_level: bool,
}

impl Default for BarycenterOptions {
    fn default() -> Self {
        BarycenterOptions {
            polarity: Polarity::Bright,
            half_window: 5,
            min_contrast: 10.0,
            local_level: true,
        }
    }
}

/// Passes, at most, of the windowed barycenter; it stops earlier once a pass moves the estimate by
/// less than 1e-4 px.
pub const CENTRING_PASSES: usize = 8;

/// The windowed barycenter of `signal(i) − level` in `lo..hi`: with the Gaussian weight
/// g_i = exp(−(i − c)²/2s²), s = h/2, over |i − c| ≤ 3s + 1, each pass moves the estimate to
/// c + 2·Σ g_i w_i (i − c)/Σ g_i w_i (the windowed position of SExtractor, Bertin & Arnouts 1996: for
/// a Gaussian section of standard deviation s it lands on the centre in one pass; for any symmetric
/// section the centre is its fixed point), starting from `peak`. NaN without weight or when the
/// estimate leaves the window around the peak.
///
/// The weights cost one `exp` a pass: with c = p + δ (p the peak) and j = i − p,
/// exp(k(j − δ)²) = exp(kj²)·rʲ·exp(kδ²) with r = exp(−2kδ); exp(kj²) is tabulated, rʲ is a running
/// product, and the common factor exp(kδ²) cancels in the ratio (it is positive, so the sign test of
/// Σ g_i w_i is unchanged). Against the direct weights: the same positions (7e-15 px at most in the test).
fn centred_centroid(
    signal: impl Fn(usize) -> f32,
    peak: usize,
    lo: usize,
    hi: usize,
    window: &GaussianWindow,
    level: f64,
) -> f64 {
    let GaussianWindow {
        h,
        reach,
        k,
        ref at_integers,
    } = *window;
    let mut c = peak as f64;
    for _ in 0..CENTRING_PASSES {
        let first = ceil(c - reach).max(lo as f64) as usize;
        let last = (floor(c + reach).min(hi as f64 - 1.0)).max(first as f64) as usize;
        let delta = c - peak as f64;
        let r = (-2.0 * k * delta).exp();
        // rʲ at the first pixel, j = first − peak (negative on the left of the peak).
        let j0 = first as i64 - peak as i64;
        let mut rj = r.powi(j0 as i32);
        let (mut sum_w, mut sum_wd) = (0.0f64, 0.0f64);
        for i in first..=last {
            let d = i as f64 - c;
            let g = at_integers[i.abs_diff(peak)] * rj;
            rj *= r;
            let w = g * (signal(i) as f64 - level);
            sum_w += w;
            sum_wd += w * d;
        }
        if sum_w.is_nan() || sum_w <= 0.0 {
            return f64::NAN;
        }
        let step = 2.0 * sum_wd / sum_w;
        let next = c + step;
        if !(next.is_finite() && (next - peak as f64).abs() <= h as f64 + 0.5) {
            return f64::NAN;
        }
        c = next;
        if step.abs() < 1e-4 {
            break;
        }
    }
    c
}

/// ⌈x⌉ for |x| < 2⁶³, in integer arithmetic: the baseline x86-64 target has no rounding
/// instruction, and `f64::ceil` is a call into the C library there.
#[inline(always)]
fn ceil(x: f64) -> f64 {
    let t = x as i64 as f64;
    if t < x { t + 1.0 } else { t }
}

/// ⌊x⌋ for |x| < 2⁶³, as [`ceil`].
#[inline(always)]
fn floor(x: f64) -> f64 {
    let t = x as i64 as f64;
    if t > x { t - 1.0 } else { t }
}

/// The Gaussian weight of [`centred_centroid`] for a half-window `h`: standard deviation
/// s = max(h/2, 0.5), taps within `reach` = 3s + 1 of the estimate, exp(`k`·d²) with k = −1/2s², and
/// that weight at the whole distances 0, 1, … from the peak that a window can reach (the estimate
/// stays within h + 1/2 of the peak, so ⌊reach + h + 1/2⌋).
#[derive(Debug, Clone)]
struct GaussianWindow {
    h: usize,
    reach: f64,
    k: f64,
    at_integers: Vec<f64>,
}

impl GaussianWindow {
    fn new(h: usize) -> Self {
        let sw = (h as f64 / 2.0).max(0.5);
        let reach = 3.0 * sw + 1.0;
        let k = -0.5 / (sw * sw);
        let at_integers = (0..=(reach + h as f64 + 0.5).floor() as usize)
            .map(|j| {
                let d = j as f64;
                (k * d * d).exp()
            })
            .collect();
        GaussianWindow {
            h,
            reach,
            k,
            at_integers,
        }
    }
}

/// The position across one line: the barycenter around `peak` in `lo..hi` (the region's extent
/// along the line) as `options` say (`window` made for `options.half_window`), or NaN.
fn locate(
    signal: impl Fn(usize) -> f32,
    peak: usize,
    lo: usize,
    hi: usize,
    options: &BarycenterOptions,
    window: &GaussianWindow,
) -> f64 {
    let h = options.half_window;
    let wlo = peak.saturating_sub(h).max(lo);
    let whi = peak.saturating_add(h).saturating_add(1).min(hi);
    if options.local_level {
        // The flanks: h + 1 pixels beyond the window on each side, inside the region.
        let left = peak.saturating_sub(2 * h + 2).max(lo)..wlo;
        let right = whi..peak.saturating_add(2 * h + 3).min(hi);
        let n = left.len() + right.len();
        if n >= 2 {
            // The left flank, then the right one: the order of the additions of a chained sum.
            let sum = left.map(|i| signal(i) as f64).sum::<f64>();
            let level = right.fold(sum, |a, i| a + signal(i) as f64) / n as f64;
            let rise = signal(peak) as f64 - level;
            if rise.is_nan() || rise < options.min_contrast || rise <= 0.0 {
                return f64::NAN;
            }
            return centred_centroid(signal, peak, lo, hi, window, level);
        }
    }
    centroid(signal, wlo, whi, options.min_contrast)
}

/// The half-window matched to the whisker's section in `frame` (minus `background`): in each line
/// of `roi` whose brightest pixel (for the polarity) rises at least `min_contrast` above the line's
/// median, the distance from that pixel to the first pixel on either side below a quarter of the
/// rise (the larger of the two); the median of these distances over the lines, at least 2. `None`
/// when no line holds a whisker. For a Gaussian section of σ px this is about 1.7σ rounded up (3
/// for the paper's rat whiskers), so that the windowed barycenter's weight (σ = half-window/2)
/// matches the section; for a flat strip of half-width r, about r + 1.
///
/// # Errors
/// As [`barycenters`] for a region or background that does not fit the frame.
pub fn matched_half_window(
    frame: &Frame,
    background: Option<&Background>,
    roi: &Roi,
    axis: Axis,
    polarity: Polarity,
    min_contrast: f64,
) -> Result<Option<usize>> {
    let stats = line_stats(frame, background, roi, axis, polarity)?;
    let mut extents: Vec<usize> = stats
        .iter()
        .filter(|s| s.rise >= min_contrast && s.rise > 0.0)
        .map(|s| s.extent)
        .collect();
    if extents.is_empty() {
        return Ok(None);
    }
    extents.sort_unstable();
    Ok(Some(extents[extents.len() / 2].max(2)))
}

/// The median over the lines of `roi` of the rise of the brightest pixel (for the polarity) above
/// the line's median, in `frame` minus `background`: the whisker's contrast, in stored units (NaN
/// for an empty region). Compared with and without a background, it says how much of the whisker
/// the background removed.
///
/// # Errors
/// As [`barycenters`].
pub fn median_contrast(
    frame: &Frame,
    background: Option<&Background>,
    roi: &Roi,
    axis: Axis,
    polarity: Polarity,
) -> Result<f64> {
    let mut rises: Vec<f64> = line_stats(frame, background, roi, axis, polarity)?
        .iter()
        .map(|s| s.rise)
        .collect();
    if rises.is_empty() {
        return Ok(f64::NAN);
    }
    rises.sort_by(f64::total_cmp);
    Ok(rises[rises.len() / 2])
}

/// One line's section: the rise of its extreme pixel above the line's median, and how far the
/// section reaches (pixels to the first one below a quarter of the rise, the larger side).
struct LineStat {
    rise: f64,
    extent: usize,
}

fn line_stats(
    frame: &Frame,
    background: Option<&Background>,
    roi: &Roi,
    axis: Axis,
    polarity: Polarity,
) -> Result<Vec<LineStat>> {
    check_sizes(frame, background, roi)?;
    let sign = match polarity {
        Polarity::Bright => 1.0,
        Polarity::Dark => -1.0,
    };
    let value = |x: usize, y: usize| {
        let b = background.map_or(0.0, |b| b.row(y)[x] as f64);
        sign * (frame.get(x, y) as f64 - b)
    };
    let mut out = Vec::new();
    let mut line = Vec::new();
    for l in roi.lines(axis) {
        line.clear();
        match axis {
            Axis::X => line.extend((roi.y0..roi.y1).map(|y| value(l, y))),
            Axis::Y => line.extend((roi.x0..roi.x1).map(|x| value(x, l))),
        }
        let mut sorted = line.clone();
        sorted.sort_by(f64::total_cmp);
        let median = sorted[sorted.len() / 2];
        let (peak, &top) = line
            .iter()
            .enumerate()
            .max_by(|a, b| a.1.total_cmp(b.1).then(b.0.cmp(&a.0)))
            .expect("a non-empty region");
        let rise = top - median;
        let floor = median + 0.25 * rise;
        let reach = |step: isize| {
            let mut d = 1usize;
            loop {
                let i = peak as isize + step * d as isize;
                if i < 0 || i >= line.len() as isize || line[i as usize] < floor {
                    return d;
                }
                d += 1;
            }
        };
        out.push(LineStat {
            rise,
            extent: reach(-1).max(reach(1)),
        });
    }
    Ok(out)
}

fn check_sizes(frame: &Frame, background: Option<&Background>, roi: &Roi) -> Result<()> {
    if roi.x1 > frame.width() || roi.y1 > frame.height() {
        return Err(Error::invalid(
            "roi",
            format!("{},{},{},{}", roi.x0, roi.y0, roi.x1, roi.y1),
            format!("inside the {}×{} frame", frame.width(), frame.height()),
        ));
    }
    if let Some(b) = background
        && (b.width(), b.height()) != (frame.width(), frame.height())
    {
        return Err(Error::invalid(
            "background size",
            format!("{}×{}", b.width(), b.height()),
            format!("{}×{} like the frames", frame.width(), frame.height()),
        ));
    }
    Ok(())
}

/// The barycenter of `signal(i)` for `i` in `lo..hi` above its minimum there, or NaN when the peak
/// rises less than `min_contrast` above it.
fn centroid(signal: impl Fn(usize) -> f32, lo: usize, hi: usize, min_contrast: f64) -> f64 {
    let mut floor = f32::INFINITY;
    let mut peak = f32::NEG_INFINITY;
    for i in lo..hi {
        let s = signal(i);
        floor = floor.min(s);
        peak = peak.max(s);
    }
    let rise = (peak - floor) as f64;
    if rise.is_nan() || rise < min_contrast || peak <= floor {
        return f64::NAN;
    }
    let (mut sw, mut swi) = (0.0f64, 0.0f64);
    for i in lo..hi {
        let w = (signal(i) - floor) as f64;
        sw += w;
        swi += w * i as f64;
    }
    swi / sw
}

/// Locates the whisker in each line of `roi` (columns for [`Axis::X`], rows for [`Axis::Y`]) of
/// `frame`, minus `background` when given; `out[k]` is the sub-pixel coordinate across line
/// `roi.lines(axis).start + k` (a y for X, an x for Y; pixel centres at integers), NaN where no
/// whisker. `out` is resized to the number of lines.
pub fn barycenters(
    frame: &Frame,
    background: Option<&Background>,
    roi: &Roi,
    axis: Axis,
    options: &BarycenterOptions,
    out: &mut Vec<f64>,
) -> Result<()> {
    check_sizes(frame, background, roi)?;
    let width = frame.width();
    match frame.pixels() {
        Pixels::U8(p) => barycenters_in(
            p,
            width,
            background,
            roi,
            axis,
            options,
            out,
            column_peaks_u8,
        ),
        Pixels::U16(p) => barycenters_in(
            p,
            width,
            background,
            roi,
            axis,
            options,
            out,
            column_peaks_integer,
        ),
    }
    Ok(())
}

/// The integer column-peak search of one storage (`column_peaks_integer`, or `column_peaks_u8` for
/// bytes).
type ColumnPeaks<P> = fn(&[P], usize, &Roi, Polarity, &mut [usize]);

/// [`barycenters`] on the checked pixels of a `width`-column frame, in either storage, with the
/// column-peak search `peaks` of that storage.
#[allow(clippy::too_many_arguments)]
fn barycenters_in<P: Sample>(
    pixels: &[P],
    width: usize,
    background: Option<&Background>,
    roi: &Roi,
    axis: Axis,
    options: &BarycenterOptions,
    out: &mut Vec<f64>,
    peaks: ColumnPeaks<P>,
) {
    let window = GaussianWindow::new(options.half_window);
    let sign: f32 = match options.polarity {
        Polarity::Bright => 1.0,
        Polarity::Dark => -1.0,
    };
    let signal_at = |x: usize, y: usize| -> f32 {
        let v = pixels[y * width + x].value() as f32;
        let b = background.map_or(0.0, |b| b.row(y)[x]);
        sign * (v - b)
    };
    out.clear();
    match axis {
        Axis::X => {
            let n = roi.x1 - roi.x0;
            let mut arg = vec![roi.y0; n];
            match background {
                // The usual case: stored integers compared as integers (no background to subtract).
                None if roi.y1 - roi.y0 <= 1 << 16 => {
                    peaks(pixels, width, roi, options.polarity, &mut arg)
                }
                _ => column_peaks_float(pixels, width, background, roi, sign, &mut arg),
            }
            for (i, &peak) in arg.iter().enumerate() {
                let x = roi.x0 + i;
                out.push(locate(
                    |y| signal_at(x, y),
                    peak,
                    roi.y0,
                    roi.y1,
                    options,
                    &window,
                ));
            }
        }
        Axis::Y => {
            for y in roi.y0..roi.y1 {
                let mut peak = roi.x0;
                let mut best = f32::NEG_INFINITY;
                for x in roi.x0..roi.x1 {
                    let s = signal_at(x, y);
                    if s > best {
                        best = s;
                        peak = x;
                    }
                }
                out.push(locate(
                    |x| signal_at(x, y),
                    peak,
                    roi.x0,
                    roi.x1,
                    options,
                    &window,
                ));
            }
        }
    }
}

/// The row of the first maximum of `sign·(frame − background)` in each column of `roi`, into
/// `arg` (one per column), for pixels of a `width`-column frame.
fn column_peaks_float<P: Sample>(
    pixels: &[P],
    width: usize,
    background: Option<&Background>,
    roi: &Roi,
    sign: f32,
    arg: &mut [usize],
) {
    let n = roi.x1 - roi.x0;
    let mut best = vec![f32::NEG_INFINITY; n];
    let mut sig = vec![0.0f32; n];
    for y in roi.y0..roi.y1 {
        // Two simple loops that the compiler vectorizes: the row's signal, then the running
        // maximum of each column.
        let row = &pixels[y * width + roi.x0..y * width + roi.x1];
        match background {
            Some(b) => {
                let bg = &b.row(y)[roi.x0..roi.x1];
                for ((s, &v), &b) in sig.iter_mut().zip(row).zip(bg) {
                    *s = sign * (v.value() as f32 - b);
                }
            }
            None => {
                for (s, &v) in sig.iter_mut().zip(row) {
                    *s = sign * v.value() as f32;
                }
            }
        }
        for ((b, a), &s) in best.iter_mut().zip(arg.iter_mut()).zip(&sig) {
            let better = s > *b;
            *b = if better { s } else { *b };
            *a = if better { y } else { *a };
        }
    }
}

/// [`column_peaks_float`] without a background, on the stored integers: the same first maximum
/// (`sign·v` and `v` or `!v` order the samples alike), found in 16-bit lanes. The region must be at
/// most 2¹⁶ rows high. 8-bit samples are widened to 16 bits, where `!v` orders them as it does in 8.
fn column_peaks_integer<P: Sample>(
    pixels: &[P],
    width: usize,
    roi: &Roi,
    polarity: Polarity,
    arg: &mut [usize],
) {
    let n = roi.x1 - roi.x0;
    // `!v` reverses the order of u16 values: the brightest of `!v` is the darkest of `v`.
    let flip: u16 = match polarity {
        Polarity::Bright => 0,
        Polarity::Dark => u16::MAX,
    };
    // Row y0 is the first candidate of every column (as with a best of −∞), so a best of 0 at
    // row offset 0 is the same start: later rows replace it only when strictly brighter.
    let mut best = vec![0u16; n];
    let mut rel = vec![0u16; n];
    for (k, y) in (roi.y0..roi.y1).enumerate() {
        let row = &pixels[y * width + roi.x0..y * width + roi.x1];
        let k = k as u16;
        for ((b, a), &v) in best.iter_mut().zip(rel.iter_mut()).zip(row) {
            // Branch-free lane selects (a mask of all ones where the sample is brighter), which the
            // compiler turns into 16-bit vector compares and blends.
            let s = v.value() ^ flip;
            let mask = ((s > *b) as u16).wrapping_neg();
            *b = (*b & !mask) | (s & mask);
            *a = (*a & !mask) | (k & mask);
        }
    }
    for (a, &r) in arg.iter_mut().zip(&rel) {
        *a = roi.y0 + r as usize;
    }
}

/// [`column_peaks_integer`] for 8-bit samples, in byte lanes (16 to a baseline x86-64 vector, twice
/// as many as 16-bit lanes, and one byte read per pixel): the rows are taken in blocks of at most 256,
/// each block's first maximum kept as a byte value and a byte row offset, and a block replaces the
/// columns' best only where it is strictly brighter, so the row found is the first maximum of the
/// whole column, as in 16 bits. `255 − v` (`v ^ 0xFF`) orders bytes as `!v` orders them widened.
fn column_peaks_u8(pixels: &[u8], width: usize, roi: &Roi, polarity: Polarity, arg: &mut [usize]) {
    let n = roi.x1 - roi.x0;
    let flip: u8 = match polarity {
        Polarity::Bright => 0,
        Polarity::Dark => u8::MAX,
    };
    // The best so far and its row: row y0 with 0 to start, as in `column_peaks_integer`.
    let mut best = vec![0u8; n];
    arg[..n].fill(roi.y0);
    let mut block_best = vec![0u8; n];
    let mut block_rel = vec![0u8; n];
    let mut start = roi.y0;
    while start < roi.y1 {
        let end = (start + 256).min(roi.y1);
        block_best.fill(0);
        block_rel.fill(0);
        for (k, y) in (start..end).enumerate() {
            let row = &pixels[y * width + roi.x0..y * width + roi.x1];
            let k = k as u8;
            for ((b, a), &v) in block_best.iter_mut().zip(block_rel.iter_mut()).zip(row) {
                // max then compare (pmaxub, pcmpeqb): a mask of all ones where the sample is
                // strictly brighter than the block's best.
                let s = v ^ flip;
                let m = s.max(*b);
                let mask = ((m != *b) as u8).wrapping_neg();
                *b = m;
                *a = (*a & !mask) | (k & mask);
            }
        }
        for ((b, a), (&bb, &br)) in best
            .iter_mut()
            .zip(arg.iter_mut())
            .zip(block_best.iter().zip(&block_rel))
        {
            // A block that starts at row y0 with a best of 0 keeps offset 0: the same start.
            if bb > *b || start == roi.y0 {
                *b = bb;
                *a = start + br as usize;
            }
        }
        start = end;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{Rng, SeedableRng};

    /// The first row of the largest `sign·v` in each column of `roi`, by its definition.
    fn first_extreme(px: &[u8], width: usize, roi: &Roi, polarity: Polarity) -> Vec<usize> {
        (roi.x0..roi.x1)
            .map(|x| {
                let key = |y: usize| {
                    let v = px[y * width + x] as i32;
                    if polarity == Polarity::Bright { v } else { -v }
                };
                let mut best = roi.y0;
                for y in roi.y0..roi.y1 {
                    if key(y) > key(best) {
                        best = y;
                    }
                }
                best
            })
            .collect()
    }

    #[test]
    fn byte_lanes_find_the_first_extreme_of_each_column_across_row_blocks() {
        // Heights around the 256-row block of the byte search, few grey levels (many ties, also
        // between blocks), extremes in a late block only, and the full 0..=255 range.
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(3);
        for &(height, levels) in &[
            (1usize, 256u16),
            (255, 4),
            (256, 3),
            (257, 2),
            (600, 5),
            (700, 256),
        ] {
            let width = 53;
            let mut px: Vec<u8> = (0..width * height)
                .map(|_| rng.random_range(0..levels) as u8)
                .collect();
            // A column whose only extremes sit in the last block, and one that is flat.
            for y in 0..height {
                px[y * width + 7] = if y + 3 >= height { 255 } else { 100 };
                px[y * width + 8] = 42;
            }
            for roi in [
                Roi::new(0, 0, width, height, width, height).unwrap(),
                Roi::new(5, height / 3, width - 2, height, width, height).unwrap(),
            ] {
                for polarity in [Polarity::Bright, Polarity::Dark] {
                    let expected = first_extreme(&px, width, &roi, polarity);
                    let mut got = vec![usize::MAX; roi.x1 - roi.x0];
                    column_peaks_u8(&px, width, &roi, polarity, &mut got);
                    assert_eq!(got, expected, "{height} rows, {polarity:?}, {roi:?}");
                    // The 16-bit search on the same values agrees.
                    let wide: Vec<u16> = px.iter().map(|&v| v as u16).collect();
                    let mut wide_got = vec![usize::MAX; roi.x1 - roi.x0];
                    column_peaks_integer(&wide, width, &roi, polarity, &mut wide_got);
                    assert_eq!(wide_got, expected, "u16, {height} rows, {polarity:?}");
                }
            }
        }
    }

    #[test]
    fn integer_ceil_and_floor_match_the_library() {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(5);
        let specials = [
            0.0,
            -0.0,
            0.5,
            -0.5,
            1.0,
            -1.0,
            3.0 - 1e-12,
            1e15 + 0.5,
            -7.25,
        ];
        let random = (0..20_000).map(|_| rng.random_range(-70_000.0..70_000.0));
        for x in specials.into_iter().chain(random) {
            // Equal values (±0 compare equal; a sign of zero is lost by the `as usize` after them).
            assert_eq!(ceil(x), x.ceil(), "{x}");
            assert_eq!(floor(x), x.floor(), "{x}");
        }
    }

    #[test]
    fn the_weight_table_is_the_gaussian_at_whole_distances() {
        for h in [1, 2, 3, 5, 8, 27] {
            let w = GaussianWindow::new(h);
            let sw = (h as f64 / 2.0).max(0.5);
            for (j, &g) in w.at_integers.iter().enumerate() {
                let d = j as f64;
                assert_eq!(
                    g.to_bits(),
                    (-0.5 / (sw * sw) * d * d).exp().to_bits(),
                    "h {h}"
                );
            }
            // Far enough for a window around an estimate h + 1/2 from the peak.
            let far = (3.0 * sw + 1.0) + h as f64 + 0.5;
            assert_eq!(w.at_integers.len(), far.floor() as usize + 1);
        }
    }

    /// [`centred_centroid`] with its weights computed one `exp` each, by their definition.
    fn centred_centroid_direct(s: &[f32], peak: usize, h: usize, level: f64) -> f64 {
        let sw = (h as f64 / 2.0).max(0.5);
        let reach = 3.0 * sw + 1.0;
        let mut c = peak as f64;
        for _ in 0..CENTRING_PASSES {
            let first = (c - reach).ceil().max(0.0) as usize;
            let last = ((c + reach).floor().min(s.len() as f64 - 1.0)) as usize;
            let (mut sw0, mut sw1) = (0.0, 0.0);
            for (i, &v) in s.iter().enumerate().take(last + 1).skip(first) {
                let d = i as f64 - c;
                let w = (-d * d / (2.0 * sw * sw)).exp() * (v as f64 - level);
                sw0 += w;
                sw1 += w * d;
            }
            if sw0 <= 0.0 {
                return f64::NAN;
            }
            let step = 2.0 * sw1 / sw0;
            if (c + step - peak as f64).abs() > h as f64 + 0.5 {
                return f64::NAN;
            }
            c += step;
            if step.abs() < 1e-4 {
                break;
            }
        }
        c
    }

    #[test]
    fn the_running_product_weights_give_the_direct_positions() {
        // Sections of several widths, off-centre by up to a pixel, with noise and asymmetric flanks,
        // so that the estimate walks several passes away from the peak.
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(11);
        let mut compared = 0;
        for trial in 0..400 {
            let h = [1usize, 2, 3, 5, 8][trial % 5];
            let sigma = 0.5 + rng.random_range(0.0..1.0) * h as f64;
            let centre = 40.0 + rng.random_range(-1.0..1.0);
            let s: Vec<f32> = (0..81)
                .map(|i| {
                    let d = i as f64 - centre;
                    let tilt = if d > 0.0 { 0.3 * d } else { 0.0 };
                    (20.0
                        + 100.0 * (-d * d / (2.0 * sigma * sigma)).exp()
                        + tilt
                        + rng.random_range(-3.0..3.0)) as f32
                })
                .collect();
            let peak = (0..s.len()).max_by(|&a, &b| s[a].total_cmp(&s[b])).unwrap();
            let window = GaussianWindow::new(h);
            let fast = centred_centroid(|i| s[i], peak, 0, s.len(), &window, 20.0);
            let direct = centred_centroid_direct(&s, peak, h, 20.0);
            assert_eq!(fast.is_nan(), direct.is_nan(), "trial {trial}");
            if direct.is_finite() {
                assert!(
                    (fast - direct).abs() < 1e-9,
                    "trial {trial}: {fast} {direct}"
                );
                compared += 1;
            }
        }
        assert!(compared > 300, "{compared}");
    }
}
