//! The background removed before locating the whisker (§2.2): a dark frame taken without the
//! whisker, or the per-pixel median of frames spread over the recording (suited to a moving
//! whisker: a still one is part of its own median). Polarity says whether the whisker is brighter
//! than its background (reflection lighting, §2.1.2) or darker (back lighting).

use super::Frame;
use crate::error::{Error, Result};

/// Whether the whisker is brighter or darker than its background.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Polarity {
    /// A bright whisker on a dark background (the paper's reflection lighting).
    #[default]
    Bright,
    /// A dark whisker on a bright background (back lighting).
    Dark,
}

/// A per-pixel background level, in the frames' stored units.
#[derive(Debug, Clone, PartialEq)]
pub struct Background {
    width: usize,
    height: usize,
    values: Vec<f32>,
}

impl Background {
    /// A dark frame (the scene without the whisker) as the background.
    pub fn from_frame(frame: &Frame) -> Self {
        Background {
            width: frame.width(),
            height: frame.height(),
            values: frame.pixels().iter().map(f32::from).collect(),
        }
    }

    /// The per-pixel median of `frames` (for an even count, the mean of the two middle values).
    /// All frames must have one size; at least one frame.
    pub fn median(frames: &[Frame]) -> Result<Self> {
        let Some(first) = frames.first() else {
            return Err(Error::invalid("background frames", 0, "at least one frame"));
        };
        let (w, h) = (first.width(), first.height());
        if let Some(f) = frames.iter().find(|f| (f.width(), f.height()) != (w, h)) {
            return Err(Error::invalid(
                "background frame size",
                format!("{}×{}", f.width(), f.height()),
                format!("{w}×{h} like the first frame"),
            ));
        }
        let n = frames.len();
        let mut column = vec![0u16; n];
        let values = (0..w * h)
            .map(|i| {
                for (c, f) in column.iter_mut().zip(frames) {
                    *c = f.pixels().at(i);
                }
                column.sort_unstable();
                if n % 2 == 1 {
                    column[n / 2] as f32
                } else {
                    (column[n / 2 - 1] as f32 + column[n / 2] as f32) / 2.0
                }
            })
            .collect();
        Ok(Background {
            width: w,
            height: h,
            values,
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
    /// Row `y` of the background.
    pub fn row(&self, y: usize) -> &[f32] {
        &self.values[y * self.width..(y + 1) * self.width]
    }
}
