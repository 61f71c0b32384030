//! One grey-level image of a recording, as the camera stored it (§2.1.2: 8-bit frames of the
//! Photron APX-RS; other cameras store 12 or 16 bits).

use crate::error::{Error, Result};

/// A `width × height` grey-level image, row by row: pixel (x, y) is column x (the image x axis) of
/// row y (the image y axis, pointing down), with pixel centres at integer coordinates. Values are the
/// stored samples (8, 12 or 16 significant bits), held as `u16`.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct Frame {
    width: usize,
    height: usize,
    pixels: Vec<u16>,
}

impl Frame {
    /// A black frame of `width × height` pixels.
    pub fn new(width: usize, height: usize) -> Self {
        Frame {
            width,
            height,
            pixels: vec![0; width * height],
        }
    }

    /// A frame from its pixels, row by row; `pixels.len()` must be `width · height`.
    pub fn from_pixels(width: usize, height: usize, pixels: Vec<u16>) -> Result<Self> {
        if width.checked_mul(height) != Some(pixels.len()) {
            return Err(Error::invalid(
                "pixels",
                format!("{} values", pixels.len()),
                format!("width · height = {width} · {height} values"),
            ));
        }
        Ok(Frame {
            width,
            height,
            pixels,
        })
    }

    /// Number of columns.
    pub fn width(&self) -> usize {
        self.width
    }
    /// Number of rows.
    pub fn height(&self) -> usize {
        self.height
    }
    /// All pixels, row by row.
    pub fn pixels(&self) -> &[u16] {
        &self.pixels
    }
    /// All pixels, row by row, for writing.
    pub fn pixels_mut(&mut self) -> &mut [u16] {
        &mut self.pixels
    }
    /// Row `y` (panics if `y ≥ height`).
    pub fn row(&self, y: usize) -> &[u16] {
        &self.pixels[y * self.width..(y + 1) * self.width]
    }
    /// The pixel at column `x`, row `y` (panics outside the frame).
    pub fn get(&self, x: usize, y: usize) -> u16 {
        assert!(x < self.width && y < self.height, "pixel outside the frame");
        self.pixels[y * self.width + x]
    }
    /// Makes the frame `width × height`, reusing its buffer; the pixels are then unspecified.
    pub fn resize(&mut self, width: usize, height: usize) {
        self.width = width;
        self.height = height;
        self.pixels.resize(width * height, 0);
    }
}
