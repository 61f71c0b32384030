//! The whisker's position across each line of the image, with sub-pixel resolution, as the
//! intensity barycenter (§2.2): for a whisker along x, in each column of the region of interest, the
//! brightest pixel is found, then the barycenter of the intensities in a window of ±`half_window`
//! pixels around it, above the window's lowest level. A column whose peak does not rise
//! `min_contrast` above that level holds no whisker and gives NaN: it is flagged, never guessed.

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
    /// Least rise of the peak above the window's lowest level, in stored units, for a line to hold a
    /// whisker.
    pub min_contrast: f64,
}

impl Default for BarycenterOptions {
    fn default() -> Self {
        BarycenterOptions {
            polarity: Polarity::Bright,
            half_window: 5,
            min_contrast: 10.0,
        }
    }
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
    match frame.pixels() {
        Pixels::U8(p) => barycenters_in(p, frame.width(), background, roi, axis, options, out),
        Pixels::U16(p) => barycenters_in(p, frame.width(), background, roi, axis, options, out),
    }
    Ok(())
}

/// [`barycenters`] on the checked pixels of a `width`-column frame, in either storage.
fn barycenters_in<P: Sample>(
    pixels: &[P],
    width: usize,
    background: Option<&Background>,
    roi: &Roi,
    axis: Axis,
    options: &BarycenterOptions,
    out: &mut Vec<f64>,
) {
    let sign: f32 = match options.polarity {
        Polarity::Bright => 1.0,
        Polarity::Dark => -1.0,
    };
    let h = options.half_window;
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
                    column_peaks_integer(pixels, width, roi, options.polarity, &mut arg)
                }
                _ => column_peaks_float(pixels, width, background, roi, sign, &mut arg),
            }
            for (i, &peak) in arg.iter().enumerate() {
                let lo = peak.saturating_sub(h).max(roi.y0);
                let hi = peak.saturating_add(h).saturating_add(1).min(roi.y1);
                let x = roi.x0 + i;
                out.push(centroid(|y| signal_at(x, y), lo, hi, options.min_contrast));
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
                let lo = peak.saturating_sub(h).max(roi.x0);
                let hi = peak.saturating_add(h).saturating_add(1).min(roi.x1);
                out.push(centroid(|x| signal_at(x, y), lo, hi, options.min_contrast));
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
