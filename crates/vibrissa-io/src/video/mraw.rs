//! Photron MRAW frames: a headerless file of N·W·H samples, frame after frame, row after row.
//!
//! - 8 bits: one byte per pixel.
//! - 16 bits: little-endian u16 per pixel (the significant bits on the header's `EffectiveBit Side`).
//! - 12 bits, packed: two pixels in three bytes, most significant bits first,
//!   p0 = b0 << 4 | b1 >> 4, p1 = (b1 & 0xF) << 8 | b2, continuous across rows and frames (a frame of
//!   an odd number of pixels starts in the middle of a byte).
//!
//! The file must hold exactly ⌈N·W·H·bits/8⌉ bytes; any other size is refused before reading.

use super::cih;
use super::{Frame, FrameSource, VideoFormat, VideoMetadata, format_error};
use crate::error::IoError;
use std::fs::File;
use std::io::{Read, Seek, SeekFrom};
use std::path::{Path, PathBuf};
use vibrissa::track::Pixels;

/// Number of bytes of `pixels` samples of `bits` bits (12-bit samples packed), or None on overflow.
pub fn byte_len(pixels: u64, bits: u32) -> Option<u64> {
    pixels.checked_mul(bits as u64).map(|b| b.div_ceil(8))
}

/// A Photron recording, read frame by frame. 8-bit frames are their bytes: the file is mapped
/// into memory (`MappedFile`) and each frame views its bytes there, without a copy.
pub struct MrawReader {
    pub(crate) meta: VideoMetadata,
    mraw_path: PathBuf,
    file: File,
    next: usize,
    bytes: Vec<u8>,
    map: Option<super::MappedFile>,
}

impl std::fmt::Debug for MrawReader {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("MrawReader")
            .field("meta", &self.meta)
            .field("mraw_path", &self.mraw_path)
            .field("next", &self.next)
            .field("mapped", &self.map.is_some())
            .finish()
    }
}

impl MrawReader {
    /// Opens a recording from its header (`NAME.cih` / `NAME.cihx`, frames in `NAME.mraw`) or from
    /// `NAME.mraw` (header `NAME.cihx`, else `NAME.cih`).
    pub fn open(path: &Path) -> Result<Self, IoError> {
        let is_mraw = crate::table::extension(path).as_deref() == Some("mraw");
        let (header_path, mraw_path) = if is_mraw {
            let x = path.with_extension("cihx");
            let t = path.with_extension("cih");
            let h = if x.is_file() {
                x
            } else if t.is_file() {
                t
            } else {
                return Err(format_error(
                    path,
                    format!(
                        "no header beside it: expected {} or {}",
                        x.display(),
                        t.display()
                    ),
                ));
            };
            (h, path.to_path_buf())
        } else {
            (path.to_path_buf(), path.with_extension("mraw"))
        };
        let meta = cih::read_header(&header_path)?;
        let file = File::open(&mraw_path).map_err(|e| IoError::os(&mraw_path, e))?;
        let actual = file
            .metadata()
            .map_err(|e| IoError::os(&mraw_path, e))?
            .len();
        let expected = payload_len(&meta);
        if expected != Some(actual) {
            let expected = expected.map_or("more than 2^64".to_string(), |e| e.to_string());
            return Err(format_error(
                &mraw_path,
                format!(
                    "size is {actual} bytes, but the header {} describes {} frames of {}×{} pixels at \
                     {} bits = {expected} bytes (truncated or mismatched recording)",
                    header_path.display(),
                    meta.frames,
                    meta.width,
                    meta.height,
                    meta.bit_depth
                ),
            ));
        }
        let map = if meta.bit_depth == 8 {
            super::MappedFile::new(&file)
        } else {
            None
        };
        Ok(MrawReader {
            meta,
            mraw_path,
            file,
            next: 0,
            bytes: Vec::new(),
            map,
        })
    }
}

impl FrameSource for MrawReader {
    fn metadata(&self) -> &VideoMetadata {
        &self.meta
    }

    fn path(&self) -> &Path {
        &self.mraw_path
    }

    fn seek(&mut self, index: usize) -> Result<(), IoError> {
        self.next = index;
        Ok(())
    }

    fn read_frame(&mut self, frame: &mut Frame) -> Result<bool, IoError> {
        let m = &self.meta;
        if self.next >= m.frames {
            return Ok(false);
        }
        let (start, end) = frame_bytes(m, self.next);
        if let Some(map) = &mut self.map {
            // The size was checked against the header when the file was opened.
            *frame = map
                .frame(m.width, m.height, start as usize)
                .map_err(|e| format_error(&self.mraw_path, e.to_string()))?;
            self.next += 1;
            return Ok(true);
        }
        // 8-bit frames are their bytes: read straight into the frame's buffer.
        let direct = m.bit_depth == 8;
        let buffer = if direct {
            frame.reset_u8(m.width, m.height)
        } else {
            self.bytes.resize((end - start) as usize, 0);
            &mut self.bytes
        };
        let read = self
            .file
            .seek(SeekFrom::Start(start))
            .and_then(|_| self.file.read_exact(buffer));
        if let Err(e) = read {
            return Err(if e.kind() == std::io::ErrorKind::UnexpectedEof {
                format_error(
                    &self.mraw_path,
                    format!("frame {} is truncated (the file shrank?)", self.next),
                )
            } else {
                IoError::os(&self.mraw_path, e)
            });
        }
        if !direct {
            decode_frame(m, self.next, &self.bytes, frame);
        }
        self.next += 1;
        Ok(true)
    }
}

/// The size of the `.mraw` payload that `meta` describes (⌈N·W·H·bits/8⌉ bytes), or None when it
/// exceeds 2^64: the reader refuses any file of another size before reading a frame.
pub fn payload_len(meta: &VideoMetadata) -> Option<u64> {
    (meta.width as u64)
        .checked_mul(meta.height as u64)
        .and_then(|p| p.checked_mul(meta.frames as u64))
        .and_then(|p| byte_len(p, meta.bit_depth))
}

/// The byte range `start..end` of the payload holding frame `index` of a recording whose size
/// [`payload_len`] accepted (for 12 bits, the whole 3-byte pairs that hold its samples).
pub fn frame_bytes(meta: &VideoMetadata, index: usize) -> (u64, u64) {
    let n = (meta.width * meta.height) as u64;
    let first = index as u64 * n;
    match meta.bit_depth {
        12 => ((first / 2) * 3, (first + n).saturating_mul(12).div_ceil(8)),
        b => {
            let s = first * (b as u64 / 8);
            (s, s + n * (b as u64 / 8))
        }
    }
}

/// Decodes frame `index` from `bytes`, the range [`frame_bytes`] gives, into `frame`.
///
/// # Panics
/// When `bytes` is not that range's length (the reader reads exactly it).
pub fn decode_frame(meta: &VideoMetadata, index: usize, bytes: &[u8], frame: &mut Frame) {
    let (start, end) = frame_bytes(meta, index);
    assert_eq!(
        bytes.len() as u64,
        end - start,
        "the bytes of frame {index}"
    );
    let (w, h) = (meta.width, meta.height);
    match meta.bit_depth {
        8 => frame.reset_u8(w, h).copy_from_slice(bytes),
        16 => {
            let out = frame.reset_u16(w, h);
            for (o, b) in out.iter_mut().zip(bytes.chunks_exact(2)) {
                *o = u16::from_le_bytes([b[0], b[1]]);
            }
        }
        _ => {
            let first = index as u64 * (w * h) as u64;
            unpack12(bytes, (first % 2) as usize, frame.reset_u16(w, h))
        }
    }
}

/// Unpacks 12-bit samples from `bytes` (which start on a pair boundary) into `out`, skipping the first
/// `skip` (0 or 1) samples.
pub fn unpack12(bytes: &[u8], skip: usize, out: &mut [u16]) {
    let sample = |j: usize| -> u16 {
        let g = 3 * (j / 2);
        if j % 2 == 0 {
            (bytes[g] as u16) << 4 | (bytes[g + 1] as u16) >> 4
        } else {
            ((bytes[g + 1] & 0x0F) as u16) << 8 | bytes[g + 2] as u16
        }
    };
    let n = out.len();
    let mut i = 0;
    if skip == 1 && n > 0 {
        out[0] = sample(1);
        i = 1;
    }
    // Whole pairs from here on: pixel i of `out` is sample i + skip.
    let pairs = (n - i) / 2;
    let base = 3 * ((i + skip) / 2);
    for (k, chunk) in bytes[base..base + 3 * pairs].chunks_exact(3).enumerate() {
        out[i + 2 * k] = (chunk[0] as u16) << 4 | (chunk[1] as u16) >> 4;
        out[i + 2 * k + 1] = ((chunk[1] & 0x0F) as u16) << 8 | chunk[2] as u16;
    }
    i += 2 * pairs;
    if i < n {
        out[i] = sample(i + skip);
    }
}

/// Packs 12-bit samples, continuing across calls (frames): whole pairs are written at once, an odd
/// sample waits for the next call or for [`Pack12::finish`].
#[derive(Debug, Default)]
pub struct Pack12 {
    pending: Option<u16>,
}

impl Pack12 {
    /// Appends the packed bytes of `samples` (each ≤ 4095) to `out`.
    pub fn push(&mut self, samples: impl IntoIterator<Item = u16>, out: &mut Vec<u8>) {
        let mut it = samples.into_iter();
        if let Some(p) = self.pending.take() {
            match it.next() {
                Some(q) => push_pair(p, q, out),
                None => {
                    self.pending = Some(p);
                    return;
                }
            }
        }
        loop {
            match (it.next(), it.next()) {
                (Some(p), Some(q)) => push_pair(p, q, out),
                (Some(p), None) => {
                    self.pending = Some(p);
                    return;
                }
                _ => return,
            }
        }
    }

    /// The last odd sample, in two bytes (its low nibble in the high half of the second).
    pub fn finish(self, out: &mut Vec<u8>) {
        if let Some(p) = self.pending {
            out.push((p >> 4) as u8);
            out.push(((p & 0x0F) << 4) as u8);
        }
    }
}

fn push_pair(p: u16, q: u16, out: &mut Vec<u8>) {
    out.push((p >> 4) as u8);
    out.push((((p & 0x0F) << 4) | (q >> 8)) as u8);
    out.push((q & 0xFF) as u8);
}

/// Writes `frames` as `NAME.mraw` with a header `cih_path` (both atomically, the frames first): the
/// text form for `NAME.cih`, the plain-XML form ([`cih::format_cihx_xml`]) for `NAME.cihx`. `meta` gives the size, depth (8, 12 or 16), rate, exposure and pixel
/// size; its frame count is replaced by the number of frames written. Every frame must have the
/// size of `meta` and values that fit its depth. Frames are written as they come (streaming).
pub fn write_mraw(
    cih_path: &Path,
    meta: &VideoMetadata,
    frames: impl IntoIterator<Item = Frame>,
) -> Result<VideoMetadata, IoError> {
    write_mraw_frames(cih_path, meta, frames.into_iter().map(Ok))
}

/// [`write_mraw`] of frames that may fail to come (read from another recording): the first error
/// aborts the write and leaves no file.
pub fn write_mraw_frames(
    cih_path: &Path,
    meta: &VideoMetadata,
    frames: impl IntoIterator<Item = Result<Frame, IoError>>,
) -> Result<VideoMetadata, IoError> {
    let invalid = |source| IoError::Invalid {
        path: cih_path.to_path_buf(),
        source,
    };
    VideoFormat::Mraw
        .check_bit_depth(meta.bit_depth)
        .map_err(invalid)?;
    if meta.width == 0 || meta.height == 0 {
        return Err(invalid(vibrissa::Error::invalid(
            "frame size",
            format!("{}×{}", meta.width, meta.height),
            "at least 1×1",
        )));
    }
    let mraw_path = cih_path.with_extension("mraw");
    let max = meta.max_value();
    let mut bad: Option<IoError> = None;
    let mut count = 0usize;
    crate::atomic::write_atomic(&mraw_path, |w| {
        let mut buf = Vec::new();
        let mut pack = Pack12::default();
        for f in frames {
            let f = match f {
                Ok(f) => f,
                Err(e) => {
                    bad = Some(e);
                    return Err(std::io::Error::other("reading a frame failed"));
                }
            };
            if (f.width(), f.height()) != (meta.width, meta.height) {
                bad = Some(invalid(vibrissa::Error::invalid(
                    format!("size of frame {count}"),
                    format!("{}×{}", f.width(), f.height()),
                    format!("{}×{} like the recording", meta.width, meta.height),
                )));
                return Err(std::io::Error::other("bad frame"));
            }
            if let Some(v) = f.pixels().iter().find(|&v| v > max) {
                bad = Some(invalid(vibrissa::Error::invalid(
                    format!("pixel of frame {count}"),
                    v,
                    format!("≤ {max} for {}-bit samples", meta.bit_depth),
                )));
                return Err(std::io::Error::other("bad frame"));
            }
            buf.clear();
            match meta.bit_depth {
                8 => match f.pixels() {
                    Pixels::U8(p) => buf.extend_from_slice(p),
                    // Checked ≤ 255 above.
                    p => buf.extend(p.iter().map(|v| v as u8)),
                },
                16 => buf.extend(f.pixels().iter().flat_map(|v| v.to_le_bytes())),
                _ => pack.push(f.pixels().iter(), &mut buf),
            }
            w.write_all(&buf)?;
            count += 1;
        }
        buf.clear();
        pack.finish(&mut buf);
        w.write_all(&buf)
    })
    .map_err(|e| bad.take().unwrap_or(e))?;
    if count == 0 {
        let _ = std::fs::remove_file(&mraw_path);
        return Err(invalid(vibrissa::Error::invalid(
            "frames",
            0,
            "at least one frame",
        )));
    }
    let mut out = meta.clone();
    out.format = VideoFormat::Mraw;
    out.frames = count;
    let header = if crate::table::extension(cih_path).as_deref() == Some("cihx") {
        cih::format_cihx_xml(&out)
    } else {
        cih::format_cih_text(&out)
    };
    crate::atomic::write_bytes_atomic(cih_path, header.as_bytes())?;
    Ok(out)
}
