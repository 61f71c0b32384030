//! Traced curves drawn over the frames they were traced in, so that a person can check the tracking
//! by eye (`vibrissa trace --plot`, `--overlay`): a colour PNG per frame (each whisker in its colour
//! of [`COLOURS`]), a strip of such frames side by side, or grey frames for a lossless video.
//!
//! A curve is drawn as the pixels its polyline passes through: every segment between consecutive
//! finite points is sampled at most a quarter pixel apart and each sample marks the pixel whose
//! centre is nearest (pixel centres at integer coordinates, the trace's convention). Every other
//! pixel keeps the frame's value (8-bit frames as they are, deeper ones scaled to 0–255).

use crate::error::IoError;
use crate::write_bytes_atomic;
use vibrissa::track::Frame;

/// The colours of whiskers 0, 1, 2, … (repeating), as RGB.
pub const COLOURS: [[u8; 3]; 6] = [
    [255, 40, 40],
    [40, 230, 40],
    [60, 120, 255],
    [255, 210, 0],
    [255, 0, 255],
    [0, 230, 230],
];

/// The pixels a polyline passes through, inside `width × height`, in order along it, each once
/// (see the module's rule). Non-finite points break the line.
pub fn curve_pixels(x: &[f64], y: &[f64], width: usize, height: usize) -> Vec<(usize, usize)> {
    let mut out: Vec<(usize, usize)> = Vec::new();
    let mut seen = std::collections::HashSet::new();
    let mut mark = |px: f64, py: f64| {
        let (cx, cy) = (px.round(), py.round());
        if cx >= 0.0 && cy >= 0.0 && cx < width as f64 && cy < height as f64 {
            let p = (cx as usize, cy as usize);
            if seen.insert(p) {
                out.push(p);
            }
        }
    };
    let n = x.len().min(y.len());
    for i in 0..n {
        let (x1, y1) = (x[i], y[i]);
        if !(x1.is_finite() && y1.is_finite()) {
            continue;
        }
        mark(x1, y1);
        if i + 1 < n && x[i + 1].is_finite() && y[i + 1].is_finite() {
            let (dx, dy) = (x[i + 1] - x1, y[i + 1] - y1);
            let steps = (4.0 * dx.abs().max(dy.abs())).ceil().min(1e6) as usize;
            for s in 1..steps {
                let t = s as f64 / steps as f64;
                mark(x1 + t * dx, y1 + t * dy);
            }
        }
    }
    out
}

/// A stored value as 8 bits: v·255/max rounded (unchanged for 8-bit frames, max = 255).
fn grey8(v: u16, max_value: u16) -> u8 {
    if max_value == 255 {
        v.min(255) as u8
    } else {
        ((v.min(max_value) as f64) * 255.0 / max_value.max(1) as f64).round() as u8
    }
}

/// An RGB image (row-major, 3 bytes a pixel).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Rgb {
    /// Columns.
    pub width: usize,
    /// Rows.
    pub height: usize,
    /// The pixels, `3·(y·width + x)` onward.
    pub data: Vec<u8>,
}

/// `frame` in grey (stored values up to `max_value`) with each curve (x, y) drawn in its colour.
pub fn overlay_rgb(frame: &Frame, max_value: u16, curves: &[(&[f64], &[f64])]) -> Rgb {
    let (w, h) = (frame.width(), frame.height());
    let mut data = Vec::with_capacity(w * h * 3);
    for y in 0..h {
        for x in 0..w {
            let g = grey8(frame.get(x, y), max_value);
            data.extend_from_slice(&[g, g, g]);
        }
    }
    for (k, (cx, cy)) in curves.iter().enumerate() {
        let c = COLOURS[k % COLOURS.len()];
        for (x, y) in curve_pixels(cx, cy, w, h) {
            data[3 * (y * w + x)..3 * (y * w + x) + 3].copy_from_slice(&c);
        }
    }
    Rgb {
        width: w,
        height: h,
        data,
    }
}

/// `frame` with every curve drawn in the stored value `value` (for a grey video).
pub fn overlay_grey(frame: &Frame, value: u16, curves: &[(&[f64], &[f64])]) -> Frame {
    let (w, h) = (frame.width(), frame.height());
    let mut px: Vec<u16> = frame.pixels().iter().collect();
    for (cx, cy) in curves {
        for (x, y) in curve_pixels(cx, cy, w, h) {
            px[y * w + x] = value;
        }
    }
    Frame::from_pixels(w, h, px).expect("the frame's own size")
}

/// Images of one height (the first's) side by side, left to right; an empty list gives an empty
/// image.
pub fn strip(images: &[Rgb]) -> Rgb {
    let height = images.first().map_or(0, |i| i.height);
    let width: usize = images.iter().map(|i| i.width).sum();
    let mut data = Vec::with_capacity(width * height * 3);
    for y in 0..height {
        for im in images {
            data.extend_from_slice(&im.data[3 * y * im.width..3 * (y + 1) * im.width]);
        }
    }
    Rgb {
        width,
        height,
        data,
    }
}

/// Saves `image` as a PNG, atomically.
///
/// # Errors
/// [`IoError::Extension`] unless `path` ends in `.png`; [`IoError::Format`] when it cannot be
/// encoded; the file system's errors.
pub fn save_png(path: &std::path::Path, image: &Rgb) -> Result<(), IoError> {
    if crate::table::extension(path).as_deref() != Some("png") {
        return Err(IoError::Extension {
            path: path.to_path_buf(),
            expected: ".png",
        });
    }
    let mut png = Vec::new();
    image::ImageEncoder::write_image(
        image::codecs::png::PngEncoder::new(&mut png),
        &image.data,
        image.width as u32,
        image.height as u32,
        image::ExtendedColorType::Rgb8,
    )
    .map_err(|e| IoError::Format {
        path: path.to_path_buf(),
        detail: e.to_string(),
    })?;
    write_bytes_atomic(path, &png)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_diagonal_is_drawn_through_the_pixels_it_crosses_and_nowhere_else() {
        let f = Frame::from_pixels_u8(20, 10, (0..200).map(|i| (i % 200) as u8).collect()).unwrap();
        // From (2, 2) to (8, 5): slope 1/2; every sample's nearest pixel, each once.
        let (x, y) = ([2.0, 8.0], [2.0, 5.0]);
        let px = curve_pixels(&x, &y, 20, 10);
        assert_eq!(px.first(), Some(&(2, 2)));
        assert_eq!(px.last(), Some(&(8, 5)));
        for &(cx, cy) in &px {
            // Within half a pixel (in y, the line's minor axis) of the line y = 2 + (x − 2)/2.
            let yl = 2.0 + (cx as f64 - 2.0) / 2.0;
            assert!((cy as f64 - yl).abs() <= 0.5 + 1e-9, "{cx},{cy}");
        }
        // Every column 2..=8 is crossed.
        for cx in 2..=8 {
            assert!(px.iter().any(|p| p.0 == cx), "column {cx}");
        }
        let img = overlay_rgb(&f, 255, &[(&x, &y)]);
        for yy in 0..10 {
            for xx in 0..20 {
                let p = &img.data[3 * (yy * 20 + xx)..3 * (yy * 20 + xx) + 3];
                if px.contains(&(xx, yy)) {
                    assert_eq!(p, COLOURS[0]);
                } else {
                    let g = f.get(xx, yy) as u8;
                    assert_eq!(p, [g, g, g]);
                }
            }
        }
        // A NaN breaks the line; points outside the frame are not drawn.
        let gap = curve_pixels(&[0.0, 1.0, f64::NAN, 5.0, 30.0], &[0.0; 5], 20, 10);
        assert!(gap.contains(&(1, 0)) && gap.contains(&(5, 0)));
        assert!(!gap.contains(&(3, 0)));
        assert!(gap.iter().all(|p| p.0 < 20));
        // Deeper frames are scaled to 8 bits.
        assert_eq!(grey8(4095, 4095), 255);
        assert_eq!(grey8(2048, 4095), 128);
    }
}
