//! High-speed recordings, read frame by frame (§2.1.2, §2.2): Photron MRAW with a `.cih` or `.cihx`
//! header, multi-page TIFF, and folders or globs of PNG/TIFF images. Every reader streams: it holds one
//! frame (and one buffer of raw bytes) at a time, never the whole recording.
//!
//! - [`cih`]: the Photron headers (`.cih` text, `.cihx` container or plain XML) → [`VideoMetadata`].
//! - [`mraw`]: the raw frames (8-bit, 16-bit little-endian, 12-bit packed) and an MRAW + CIH writer.
//! - [`tiff`]: multi-page 8/16-bit grey TIFF, reader and writer.
//! - [`sequence`]: numbered images in natural order (`frame2` before `frame10`).
//! - [`export`]: a range of frames as a `.npy` array of the stored values.
//!
//! [`open_video`] picks the reader from the path.

pub mod cih;
pub mod export;
pub mod mraw;
pub mod sequence;
pub mod tiff;

use crate::error::IoError;
use std::path::Path;
pub use vibrissa::track::Frame;

/// The container a recording came from.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum VideoFormat {
    /// Photron MRAW frames with a CIH/CIHX header.
    Mraw,
    /// A multi-page TIFF file.
    Tiff,
    /// A folder or glob of single images (PNG or TIFF).
    ImageSequence,
}

impl VideoFormat {
    /// A short lower-case name (`mraw`, `tiff`, `image-sequence`).
    pub fn name(self) -> &'static str {
        match self {
            VideoFormat::Mraw => "mraw",
            VideoFormat::Tiff => "tiff",
            VideoFormat::ImageSequence => "image-sequence",
        }
    }
}

/// Which bits of a 16-bit sample carry an image of fewer effective bits (Photron's `EffectiveBit Side`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum BitSide {
    /// The low bits: a 12-bit image in 16-bit samples holds values 0..=4095.
    Lower,
    /// The high bits: the values are multiples of 2^(16 − effective bits).
    Higher,
}

/// What a recording is: its size, sampling and optics. Readers return the stored sample values
/// unchanged, whatever `effective_bit_depth` and `effective_bit_side` say.
#[derive(Debug, Clone, PartialEq)]
pub struct VideoMetadata {
    /// The container.
    pub format: VideoFormat,
    /// Columns per frame.
    pub width: usize,
    /// Rows per frame.
    pub height: usize,
    /// Number of frames.
    pub frames: usize,
    /// Bits per stored sample: 8, 12 (packed, MRAW only) or 16.
    pub bit_depth: u32,
    /// Significant bits of each sample (≤ `bit_depth`).
    pub effective_bit_depth: u32,
    /// Where the significant bits sit in a sample.
    pub effective_bit_side: BitSide,
    /// Frame rate (Hz), when the file or the caller gives one.
    pub fps: Option<f64>,
    /// Camera number of the first stored frame (0 when the format has none; negative before a trigger).
    pub start_frame: i64,
    /// Exposure time of one frame (s).
    pub exposure_s: Option<f64>,
    /// Size of one pixel in the object plane (m), when the header is calibrated.
    pub pixel_size_m: Option<f64>,
    /// The camera's model name.
    pub camera: Option<String>,
    /// The header's colour type (`Mono`, `Raw`): only single-channel recordings are read.
    pub color_type: Option<String>,
    /// Recording date as the header writes it.
    pub date: Option<String>,
    /// The header's comment.
    pub comment: Option<String>,
}

impl VideoMetadata {
    /// Metadata of a monochrome recording with nothing but its size and depth known.
    pub fn new(format: VideoFormat, width: usize, height: usize, frames: usize, bits: u32) -> Self {
        VideoMetadata {
            format,
            width,
            height,
            frames,
            bit_depth: bits,
            effective_bit_depth: bits,
            effective_bit_side: BitSide::Lower,
            fps: None,
            start_frame: 0,
            exposure_s: None,
            pixel_size_m: None,
            camera: None,
            color_type: Some("Mono".into()),
            date: None,
            comment: None,
        }
    }

    /// The largest value a stored sample can take (255, 4095 or 65535).
    pub fn max_value(&self) -> u16 {
        if self.bit_depth >= 16 {
            u16::MAX
        } else {
            ((1u32 << self.bit_depth) - 1) as u16
        }
    }

    /// Time of frame `index` (counted from the first stored frame) in s, from `fps`.
    pub fn time_s(&self, index: usize) -> Option<f64> {
        self.fps.map(|f| index as f64 / f)
    }
}

/// A recording read frame by frame.
pub trait FrameSource: std::fmt::Debug {
    /// Size, depth and timing of the recording.
    fn metadata(&self) -> &VideoMetadata;
    /// The file (or folder, or pattern) it reads.
    fn path(&self) -> &Path;
    /// Makes frame `index` the next one [`FrameSource::read_frame`] returns.
    fn seek(&mut self, index: usize) -> Result<(), IoError>;
    /// Reads the next frame into `frame` (resized to the recording's size); `Ok(false)` after the last.
    fn read_frame(&mut self, frame: &mut Frame) -> Result<bool, IoError>;
}

/// Choices for [`open_video`].
#[derive(Debug, Clone, Default)]
pub struct OpenOptions {
    /// Frame rate (Hz) for formats that store none (TIFF, image sequences). A recording whose header
    /// gives a different rate is refused rather than silently re-timed.
    pub fps: Option<f64>,
}

/// Opens a recording by its path:
/// - `NAME.cih`, `NAME.cihx` or `NAME.mraw`: Photron MRAW (the header and `NAME.mraw` side by side;
///   for `NAME.mraw` the header `NAME.cihx`, else `NAME.cih`);
/// - `NAME.tif`, `NAME.tiff`: a multi-page TIFF;
/// - a folder, or a pattern with `*` or `?` in its file name, or a single `.png`: an image sequence.
pub fn open_video(path: &Path, options: &OpenOptions) -> Result<Box<dyn FrameSource>, IoError> {
    if let Some(fps) = options.fps
        && !(fps.is_finite() && fps > 0.0)
    {
        return Err(IoError::Invalid {
            path: path.to_path_buf(),
            source: vibrissa::Error::invalid("fps", fps, "finite and > 0 Hz"),
        });
    }
    let ext = crate::table::extension(path);
    fn boxed<R: FrameSource + 'static>(
        mut reader: R,
        meta: impl FnOnce(&mut R) -> &mut VideoMetadata,
        fps: Option<f64>,
        path: &Path,
    ) -> Result<Box<dyn FrameSource>, IoError> {
        if let Some(fps) = fps {
            let m = meta(&mut reader);
            match m.fps {
                Some(h) if (h - fps).abs() > 1e-9 * h.abs() => {
                    return Err(IoError::Invalid {
                        path: path.to_path_buf(),
                        source: vibrissa::Error::invalid(
                            "fps",
                            fps,
                            format!("the header's rate {h} Hz (or leave --fps out)"),
                        ),
                    });
                }
                _ => m.fps = Some(fps),
            }
        }
        Ok(Box::new(reader))
    }
    let fps = options.fps;
    match ext.as_deref() {
        Some("cih" | "cihx" | "mraw") => {
            boxed(mraw::MrawReader::open(path)?, |r| &mut r.meta, fps, path)
        }
        Some("tif" | "tiff") if !sequence::is_pattern(path) => {
            boxed(tiff::TiffReader::open(path)?, |r| &mut r.meta, fps, path)
        }
        _ if path.is_dir() || sequence::is_pattern(path) || ext.as_deref() == Some("png") => boxed(
            sequence::SequenceReader::open(path)?,
            |r| &mut r.meta,
            fps,
            path,
        ),
        _ if !path.exists() => Err(IoError::os(
            path,
            std::io::Error::new(std::io::ErrorKind::NotFound, "no such file or folder"),
        )),
        _ => Err(IoError::Extension {
            path: path.to_path_buf(),
            expected: ".cih, .cihx, .mraw, .tif, .tiff, .png, a folder or a glob of images",
        }),
    }
}

/// Reads frames `range` of `source` in order, calling `each(index, frame)` with one reused buffer.
pub fn for_each_frame(
    source: &mut dyn FrameSource,
    range: std::ops::Range<usize>,
    mut each: impl FnMut(usize, &Frame) -> Result<(), IoError>,
) -> Result<(), IoError> {
    let n = source.metadata().frames;
    if range.start > range.end || range.end > n {
        return Err(IoError::Invalid {
            path: source.path().to_path_buf(),
            source: vibrissa::Error::invalid(
                "frames",
                format!("{}..{}", range.start, range.end),
                format!("a range A..B with 0 ≤ A ≤ B ≤ {n}"),
            ),
        });
    }
    let mut frame = Frame::default();
    source.seek(range.start)?;
    for i in range {
        if !source.read_frame(&mut frame)? {
            return Err(format_error(
                source.path(),
                format!("frame {i} is missing (the recording ended early)"),
            ));
        }
        each(i, &frame)?;
    }
    Ok(())
}

pub(crate) fn format_error(path: &Path, detail: impl Into<String>) -> IoError {
    IoError::Format {
        path: path.to_path_buf(),
        detail: detail.into(),
    }
}
