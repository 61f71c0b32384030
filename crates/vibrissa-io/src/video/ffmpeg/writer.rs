//! Lossless FFV1 video through FFmpeg: frames are piped as raw grey samples into
//! `ffmpeg -f rawvideo -pix_fmt gray -video_size WxH -framerate FPS -i pipe:0 -c:v ffv1 …`, which
//! writes `.avi`, `.mkv` or `.mov` into a temporary file, renamed into place when FFmpeg succeeded.
//!
//! - Samples: `gray` for 8-bit recordings; 16-bit words `gray10le`/`gray12le`/`gray14le` when the
//!   significant bits are 10, 12 or 14 on the low side (12-bit MRAW samples, say), else `gray16le`.
//!   FFV1 keeps every value: the reader returns the very samples written.
//! - FFV1 version 3 with a CRC per slice (the archival setting) for frames of at least 16×16 pixels;
//!   version 1 for smaller ones, which FFmpeg 5.1's version-3 slices garble.
//! - Rates: FFmpeg's AVI muxer rounds video above 1000 fps to a 1/600 s time base and Matroska
//!   counts time in ms, so `.avi` and `.mkv` are refused above 1000 fps (the message points to
//!   `.mov`, `.seq`, `.cih`); `.mov` keeps any rate (its track time scale is the rate's own).
//! - `-fflags +bitexact`: no version string in the file, so the same frames give the same bytes.

use super::{Programs, file_url, last_words, spawn_error};
use crate::error::IoError;
use crate::video::{Frame, VideoFormat, VideoMetadata, format_error};
use std::io::{Read, Write};
use std::path::Path;
use std::process::Stdio;
use vibrissa::track::Pixels;

/// Containers written, by extension, with FFmpeg's muxer name and the highest rate each holds.
pub const CONTAINERS: &[(&str, &str, f64)] = &[
    ("avi", "avi", 1000.0),
    ("mkv", "matroska", 1000.0),
    ("mov", "mov", f64::INFINITY),
];

/// The grey format written for `meta`, and the largest sample value it holds.
pub fn sample_format(meta: &VideoMetadata) -> (&'static str, u16) {
    use crate::video::BitSide;
    if meta.bit_depth == 8 {
        return ("gray", 255);
    }
    match (meta.effective_bit_depth, meta.effective_bit_side) {
        (10, BitSide::Lower) => ("gray10le", 1023),
        (12, BitSide::Lower) => ("gray12le", 4095),
        (14, BitSide::Lower) => ("gray14le", 16383),
        _ => ("gray16le", u16::MAX),
    }
}

/// Writes frames as lossless FFV1 in `path` (`.avi`, `.mkv`, `.mov`), atomically, streaming, with
/// the programs of [`Programs::locate`]; returns the metadata written (its frame count replaced).
pub fn write_ffv1(
    path: &Path,
    meta: &VideoMetadata,
    frames: impl IntoIterator<Item = Result<Frame, IoError>>,
) -> Result<VideoMetadata, IoError> {
    write_ffv1_with(path, meta, frames, &Programs::locate())
}

/// [`write_ffv1`] with the given programs. `meta` gives the size, the depth (8, 12 or 16 bits, the
/// significant bits choosing the sample format), the rate (required) and a `comment` tag. Every frame
/// must have the size of `meta` and values that fit its sample format; the first error of `frames`
/// aborts the write and leaves no file.
pub fn write_ffv1_with(
    path: &Path,
    meta: &VideoMetadata,
    frames: impl IntoIterator<Item = Result<Frame, IoError>>,
    programs: &Programs,
) -> Result<VideoMetadata, IoError> {
    let invalid = |source| IoError::Invalid {
        path: path.to_path_buf(),
        source,
    };
    let ext = crate::table::extension(path);
    let Some(&(_, muxer, max_fps)) = CONTAINERS.iter().find(|c| Some(c.0) == ext.as_deref()) else {
        return Err(IoError::Extension {
            path: path.to_path_buf(),
            expected: ".avi, .mkv or .mov (FFV1)",
        });
    };
    VideoFormat::Ffmpeg
        .check_bit_depth(meta.bit_depth)
        .map_err(invalid)?;
    if meta.width == 0 || meta.height == 0 || meta.width > 1 << 16 || meta.height > 1 << 16 {
        return Err(invalid(vibrissa::Error::invalid(
            "frame size",
            format!("{}×{}", meta.width, meta.height),
            "from 1×1 to 65536×65536",
        )));
    }
    let fps = match meta.fps {
        Some(f) if f.is_finite() && f > 0.0 && f <= max_fps => f,
        Some(f) if f.is_finite() && f > 0.0 => {
            return Err(invalid(vibrissa::Error::invalid(
                "fps",
                f,
                format!(
                    "at most {max_fps} fps in .{} (FFmpeg's {muxer} muxer cannot time faster \
                     frames): write .mov (FFV1 at any rate), .seq, .cih or .tif instead",
                    ext.as_deref().unwrap_or("")
                ),
            )));
        }
        other => {
            return Err(invalid(vibrissa::Error::invalid(
                "fps",
                other.map_or("none".to_string(), |f| f.to_string()),
                "a finite rate > 0 Hz (a video container needs one)",
            )));
        }
    };
    let (pix_fmt, max) = sample_format(meta);
    let (w, h) = (meta.width, meta.height);
    let level: &[&str] = if w >= 16 && h >= 16 {
        &["-level", "3", "-slicecrc", "1"]
    } else {
        &["-level", "1"]
    };
    let mut bad: Option<IoError> = None;
    let mut count = 0usize;
    crate::atomic::write_atomic_path(path, |tmp| {
        let mut cmd = programs.ffmpeg_command();
        cmd.args(["-f", "rawvideo", "-pix_fmt", pix_fmt])
            .args(["-video_size", &format!("{w}x{h}")])
            .args(["-framerate", &fps.to_string()])
            .args(["-i", "pipe:0", "-map", "0:v", "-c:v", "ffv1"])
            .args(level)
            .args(["-g", "1", "-pix_fmt", pix_fmt])
            .args(["-fflags", "+bitexact", "-flags:v", "+bitexact"]);
        if let Some(c) = meta.comment.as_deref().filter(|c| !c.is_empty()) {
            cmd.arg("-metadata").arg(format!("comment={c}"));
        }
        cmd.args(["-f", muxer, "-y"])
            .arg(file_url(tmp))
            .stdin(Stdio::piped())
            .stdout(Stdio::null())
            .stderr(Stdio::piped());
        let mut child = cmd
            .spawn()
            .map_err(|e| spawn_error(path, &programs.ffmpeg, e))?;
        let mut stdin = child.stdin.take().expect("stdin is piped");
        let mut stderr = child.stderr.take().expect("stderr is piped");
        let drain = std::thread::spawn(move || {
            let mut all = Vec::new();
            let _ = stderr.read_to_end(&mut all);
            all
        });
        let mut buf = Vec::new();
        let mut pipe_broke = false;
        for f in frames {
            let f = match f {
                Ok(f) => f,
                Err(e) => {
                    bad = Some(e);
                    break;
                }
            };
            if (f.width(), f.height()) != (w, h) {
                bad = Some(invalid(vibrissa::Error::invalid(
                    format!("size of frame {count}"),
                    format!("{}×{}", f.width(), f.height()),
                    format!("{w}×{h} like the recording"),
                )));
                break;
            }
            if let Some(v) = f.pixels().iter().find(|&v| v > max) {
                bad = Some(invalid(vibrissa::Error::invalid(
                    format!("pixel of frame {count}"),
                    v,
                    format!("≤ {max} for {pix_fmt} samples"),
                )));
                break;
            }
            buf.clear();
            match f.pixels() {
                Pixels::U8(p) if pix_fmt == "gray" => buf.extend_from_slice(p),
                // Checked ≤ 255 above.
                p if pix_fmt == "gray" => buf.extend(p.iter().map(|v| v as u8)),
                p => buf.extend(p.iter().flat_map(|v| v.to_le_bytes())),
            }
            if stdin.write_all(&buf).is_err() {
                // FFmpeg stopped reading: its own message says why (below).
                pipe_broke = true;
                break;
            }
            count += 1;
        }
        if bad.is_some() || count == 0 && !pipe_broke {
            let _ = child.kill();
        }
        drop(stdin);
        let status = child.wait().map_err(|e| IoError::os(path, e));
        let messages = drain.join().unwrap_or_default();
        if let Some(e) = bad.take() {
            return Err(e);
        }
        if count == 0 && !pipe_broke {
            return Err(invalid(vibrissa::Error::invalid(
                "frames",
                0,
                "at least one frame",
            )));
        }
        if !status?.success() || pipe_broke {
            return Err(format_error(
                path,
                format!("FFmpeg could not write it: {}", last_words(&messages)),
            ));
        }
        Ok(())
    })?;
    let mut out = meta.clone();
    out.format = crate::video::VideoFormat::Ffmpeg;
    out.frames = count;
    Ok(out)
}
