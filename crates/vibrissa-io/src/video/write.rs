//! One writer for every output format, chosen by the extension, each written atomically (a
//! temporary file beside the target, renamed into place once complete):
//!
//! | extension | format | depths | needs FFmpeg |
//! |---|---|---|---|
//! | `.cih`, `.mraw` | Photron MRAW + text header (`NAME.cih` and `NAME.mraw`) | 8, 12, 16 | no |
//! | `.cihx` | Photron MRAW + XML header | 8, 12, 16 | no |
//! | `.tif`, `.tiff` | multi-page grey TIFF | 8, 16 | no |
//! | `.seq` | Norpix StreamPix sequence | 8, 16 | no |
//! | `.avi`, `.mkv`, `.mov` | lossless FFV1 ([`super::ffmpeg::writer`]; ≤ 1000 fps but `.mov`) | 8, 12, 16 | yes |

use super::{Frame, VideoFormat, VideoMetadata, ffmpeg, mraw, seq, tiff};
use crate::error::IoError;
use std::path::{Path, PathBuf};

/// The output extensions [`write_video`] knows, for messages.
pub const OUTPUT_EXTENSIONS: &str = ".cih, .cihx, .mraw, .tif, .tiff, .seq, .avi, .mkv or .mov";

/// What [`write_video`] wrote.
#[derive(Debug, Clone, PartialEq)]
pub struct Written {
    /// The format written.
    pub format: VideoFormat,
    /// Frames written.
    pub frames: usize,
    /// The files, the one to open first (the header of an MRAW pair).
    pub files: Vec<PathBuf>,
}

/// The format [`write_video`] writes for `path`'s extension, if it writes one.
pub fn output_format(path: &Path) -> Option<VideoFormat> {
    match crate::table::extension(path).as_deref()? {
        "cih" | "cihx" | "mraw" => Some(VideoFormat::Mraw),
        "tif" | "tiff" => Some(VideoFormat::Tiff),
        "seq" => Some(VideoFormat::Seq),
        "avi" | "mkv" | "mov" => Some(VideoFormat::Ffmpeg),
        _ => None,
    }
}

/// True when `path`'s extension names a format [`write_video`] writes.
pub fn is_video_output(path: &Path) -> bool {
    output_format(path).is_some()
}

/// Writes `frames` in the format `path`'s extension names (see the module's table). `meta` gives
/// the size, depth, rate, exposure, pixel size and comment, as far as the format stores them; the
/// frame count is the number of frames written. The first error of `frames` aborts the write and
/// leaves no file.
pub fn write_video(
    path: &Path,
    meta: &VideoMetadata,
    frames: impl IntoIterator<Item = Result<Frame, IoError>>,
) -> Result<Written, IoError> {
    let ext = crate::table::extension(path);
    if let Some(format) = output_format(path) {
        format
            .check_bit_depth(meta.bit_depth)
            .map_err(|source| IoError::Invalid {
                path: path.to_path_buf(),
                source,
            })?;
    }
    let single = |format, frames| Written {
        format,
        frames,
        files: vec![path.to_path_buf()],
    };
    match ext.as_deref() {
        Some("mraw" | "cih" | "cihx") => {
            let header = if ext.as_deref() == Some("cihx") {
                path.to_path_buf()
            } else {
                path.with_extension("cih")
            };
            let m = mraw::write_mraw_frames(&header, meta, frames)?;
            Ok(Written {
                format: VideoFormat::Mraw,
                frames: m.frames,
                files: vec![header.clone(), header.with_extension("mraw")],
            })
        }
        Some("tif" | "tiff") => {
            let n = tiff::write_tiff_frames(path, meta.bit_depth, frames)?;
            Ok(single(VideoFormat::Tiff, n))
        }
        Some("seq") => {
            let m = seq::write_seq(path, meta, frames)?;
            Ok(single(VideoFormat::Seq, m.frames))
        }
        Some("avi" | "mkv" | "mov") => {
            let m = ffmpeg::write_ffv1(path, meta, frames)?;
            Ok(single(VideoFormat::Ffmpeg, m.frames))
        }
        _ => Err(IoError::Extension {
            path: path.to_path_buf(),
            expected: OUTPUT_EXTENSIONS,
        }),
    }
}
