//! Norpix StreamPix sequences (`.seq`), uncompressed 8/16-bit monochrome (`ImageFormat` 100): a
//! header, then one slot of `TrueImageSize` bytes per frame, holding the image row by row and right
//! after it the frame's time stamp. The layout below is StreamPix's "Sequence File Format" as the
//! public readers use it (pims `norpix_reader.py`, rosettasciio `de`), checked byte by byte against
//! the four real files of `shared/testdata/norpix` (all little-endian):
//!
//! | offset | field | type |
//! |---|---|---|
//! | 0 | magic `0xFEED` | u32 |
//! | 4 | name (`Norpix seq`, UTF-16) | 24 bytes |
//! | 28 | `Version` | i32 |
//! | 32 | `HeaderSize` (1024; the images still start at 8192 from version 5) | i32 |
//! | 36 | description (UTF-16 when `DescriptionFormat` is 0, else bytes) | 512 bytes |
//! | 548, 552 | `ImageWidth`, `ImageHeight` | u32 |
//! | 556, 560 | `ImageBitDepth` (8, 16), `ImageBitDepthReal` (significant bits, low side) | u32 |
//! | 564 | `ImageSizeBytes` = W·H·bytes per pixel | u32 |
//! | 568 | `ImageFormat` (100: monochrome) | u32 |
//! | 572 | `AllocatedFrames` (the frame count) | u32 |
//! | 580 | `TrueImageSize` (slot size: image, time stamp, padding) | u32 |
//! | 584 | `FrameRate` (StreamPix's suggested rate, Hz) | f64 |
//! | 592 | `DescriptionFormat` | i32 |
//! | 620 | `CompressionFormat` (0: none) | u32 |
//! | 660 | `BytesAlignment` (version ≥ 5) | u32 |
//!
//! Images start at byte 8192 for `Version` ≥ 5 (StreamPix 6 and later), at 1024 before. The time
//! stamp after each image is u32 seconds (since 1970, the recorder's local clock) + u16 ms + u16 µs
//! from version 5, u32 s + u16 ms before.
//!
//! Two traps of real files: the file may hold more slots than `AllocatedFrames` (the extra ones are
//! zero): the header's count is used and the extra slots noted; a header that counts *more* frames
//! than the file holds is refused before anything is read (a truncated copy). And the time stamps may
//! all be equal, or step at another rate than `FrameRate`: they are reported, noted, and
//! [`VideoMetadata::time_s`] keeps counting from `FrameRate` (or `--fps`).

use super::{Frame, FrameSource, HeaderError, VideoFormat, VideoMetadata, format_error};
use crate::error::IoError;
use std::fs::File;
use std::io::{Read, Seek, SeekFrom, Write};
use std::path::{Path, PathBuf};
use vibrissa::track::Pixels;

/// The first four bytes of a sequence, `0xFEED` as a little-endian u32.
pub const MAGIC: u32 = 0xFEED;
/// Bytes of the header that hold the fields read (and that the writer writes).
pub const HEADER_FIELDS_BYTES: usize = 1024;
/// `ImageFormat` of uncompressed monochrome images, the only one read.
pub const IMAGE_FORMAT_MONO: u32 = 100;
/// Slots are padded to a multiple of this (the alignment of every real file seen, and `BytesAlignment`
/// in the writer's header).
pub const SLOT_ALIGNMENT: u64 = 8192;

/// The fields of a sequence header that a reader needs.
#[derive(Debug, Clone, PartialEq)]
pub struct SeqHeader {
    /// Header `Version` (5 for StreamPix 6 and later).
    pub version: i32,
    /// Columns.
    pub width: u32,
    /// Rows.
    pub height: u32,
    /// Bits per stored sample (8 or 16).
    pub bit_depth: u32,
    /// Significant bits (≤ `bit_depth`; the header's 0 is read as `bit_depth`).
    pub bit_depth_real: u32,
    /// Bytes of one image (W·H·bytes per sample).
    pub image_size_bytes: u32,
    /// `ImageFormat` (100: monochrome).
    pub image_format: u32,
    /// Frames the header counts.
    pub allocated_frames: u32,
    /// Bytes of one frame's slot (image, time stamp, padding).
    pub true_image_size: u32,
    /// StreamPix's suggested frame rate (Hz; 0 when unknown).
    pub frame_rate: f64,
    /// `CompressionFormat` (0: uncompressed).
    pub compression_format: u32,
    /// The description text.
    pub description: String,
}

impl SeqHeader {
    /// Where the first image starts: 8192 bytes from version 5 on, 1024 before.
    pub fn image_offset(&self) -> u64 {
        if self.version >= 5 { 8192 } else { 1024 }
    }

    /// Bytes of a time stamp: 8 (s, ms, µs) from version 5 on, 6 (s, ms) before.
    pub fn timestamp_bytes(&self) -> u64 {
        if self.version >= 5 { 8 } else { 6 }
    }

    /// Number of whole frames (image and time stamp) a file of `file_len` bytes holds.
    pub fn slots_in(&self, file_len: u64) -> u64 {
        let need = self.image_offset() + self.image_size_bytes as u64 + self.timestamp_bytes();
        if file_len < need {
            0
        } else {
            (file_len - need) / self.true_image_size as u64 + 1
        }
    }
}

fn u32_at(b: &[u8], at: usize) -> u32 {
    u32::from_le_bytes([b[at], b[at + 1], b[at + 2], b[at + 3]])
}

fn i32_at(b: &[u8], at: usize) -> i32 {
    u32_at(b, at) as i32
}

/// Text of the description field: UTF-16 when `DescriptionFormat` is 0, else bytes up to a NUL.
fn description(bytes: &[u8], format: i32) -> String {
    let text = if format == 0 {
        let units: Vec<u16> = bytes
            .chunks_exact(2)
            .map(|c| u16::from_le_bytes([c[0], c[1]]))
            .take_while(|&u| u != 0)
            .collect();
        String::from_utf16_lossy(&units)
    } else {
        let end = bytes.iter().position(|&b| b == 0).unwrap_or(bytes.len());
        bytes[..end].iter().map(|&b| b as char).collect()
    };
    text.trim().to_string()
}

/// A name for an unsupported `ImageFormat` (StreamPix's `eHImageFormat`).
fn image_format_name(format: u32) -> &'static str {
    match format {
        101 => "monochrome Bayer",
        112..=115 => "monochrome, most significant bits first",
        131..=134 => "packed monochrome",
        200 => "BGR colour",
        300 => "planar colour",
        400 => "RGB colour",
        500 => "BGRx colour",
        600 | 610 | 700 | 800 | 900 => "YUV colour",
        905 | 906 => "packed BGR colour",
        _ => "unknown",
    }
}

/// The format named by [`HeaderError::NotAHeader`] for sequences.
const STREAMPIX: &str = "StreamPix sequence";

/// Parses and checks the first [`HEADER_FIELDS_BYTES`] of a sequence. Only uncompressed monochrome
/// images of 8 or 16 bits are accepted.
///
/// # Errors
/// [`HeaderError::Truncated`] for fewer than [`HEADER_FIELDS_BYTES`] bytes;
/// [`HeaderError::NotAHeader`] without the magic; [`HeaderError::UnsupportedColour`] for a colour
/// `ImageFormat` and [`HeaderError::Unsupported`] for another monochrome layout or compressed
/// frames; [`HeaderError::UnsupportedBitDepth`] for an `ImageBitDepth` other than 8 or 16;
/// [`HeaderError::BadValue`] naming `ImageBitDepthReal`, `ImageWidth`/`ImageHeight`,
/// `ImageSizeBytes` or `TrueImageSize` when they contradict each other.
pub fn parse_header(bytes: &[u8]) -> Result<SeqHeader, HeaderError> {
    if bytes.len() < HEADER_FIELDS_BYTES {
        return Err(HeaderError::Truncated {
            part: "StreamPix sequence header",
            len: bytes.len() as u64,
            need: HEADER_FIELDS_BYTES as u64,
        });
    }
    let magic = u32_at(bytes, 0);
    if magic != MAGIC {
        return Err(HeaderError::NotAHeader {
            format: STREAMPIX,
            reason: format!("it starts with 0x{magic:08X}, not the magic 0x{MAGIC:08X}"),
        });
    }
    let h = SeqHeader {
        version: i32_at(bytes, 28),
        width: u32_at(bytes, 548),
        height: u32_at(bytes, 552),
        bit_depth: u32_at(bytes, 556),
        bit_depth_real: match u32_at(bytes, 560) {
            0 => u32_at(bytes, 556),
            b => b,
        },
        image_size_bytes: u32_at(bytes, 564),
        image_format: u32_at(bytes, 568),
        allocated_frames: u32_at(bytes, 572),
        true_image_size: u32_at(bytes, 580),
        frame_rate: f64::from_le_bytes(bytes[584..592].try_into().expect("8 bytes")),
        compression_format: u32_at(bytes, 620),
        description: description(&bytes[36..548], i32_at(bytes, 592)),
    };
    if h.image_format != IMAGE_FORMAT_MONO {
        let name = image_format_name(h.image_format);
        let value = format!("{} ({name})", h.image_format);
        return Err(if name.ends_with("colour") {
            HeaderError::UnsupportedColour {
                field: "ImageFormat",
                value,
            }
        } else {
            HeaderError::Unsupported {
                field: "ImageFormat",
                value,
                supported: "only uncompressed monochrome images (ImageFormat 100) are read",
            }
        });
    }
    if h.compression_format != 0 {
        return Err(HeaderError::Unsupported {
            field: "CompressionFormat",
            value: format!("{} (compressed frames)", h.compression_format),
            supported: "only uncompressed sequences (CompressionFormat 0) are read",
        });
    }
    if !VideoFormat::Seq.bit_depths().contains(&h.bit_depth) {
        return Err(HeaderError::UnsupportedBitDepth {
            field: "ImageBitDepth",
            bits: h.bit_depth as u64,
            format: VideoFormat::Seq,
        });
    }
    if h.bit_depth_real > h.bit_depth {
        return Err(HeaderError::BadValue {
            field: "ImageBitDepthReal",
            value: h.bit_depth_real.to_string(),
            expected: format!("at most ImageBitDepth ({})", h.bit_depth),
        });
    }
    for (field, v) in [("ImageWidth", h.width), ("ImageHeight", h.height)] {
        if v == 0 {
            return Err(HeaderError::BadValue {
                field,
                value: "0".into(),
                expected: format!("at least 1 (the images are {}×{})", h.width, h.height),
            });
        }
    }
    let expected = h.width as u64 * h.height as u64 * (h.bit_depth as u64 / 8);
    if h.image_size_bytes as u64 != expected {
        return Err(HeaderError::BadValue {
            field: "ImageSizeBytes",
            value: h.image_size_bytes.to_string(),
            expected: format!(
                "{expected}, the bytes of {}×{} pixels at {} bits",
                h.width, h.height, h.bit_depth
            ),
        });
    }
    if (h.true_image_size as u64) < expected + h.timestamp_bytes() {
        return Err(HeaderError::BadValue {
            field: "TrueImageSize",
            value: h.true_image_size.to_string(),
            expected: format!(
                "at least {}, the bytes of an image and its time stamp",
                expected + h.timestamp_bytes()
            ),
        });
    }
    Ok(h)
}

/// A sequence, read frame by frame.
#[derive(Debug)]
pub struct SeqReader {
    pub(crate) meta: VideoMetadata,
    header: SeqHeader,
    path: PathBuf,
    file: File,
    next: usize,
    bytes: Vec<u8>,
}

/// Civil date and time of `t` s after 1970-01-01 00:00:00 (no time zone: a `.seq` stores none),
/// as `YYYY-MM-DD hh:mm:ss.uuuuuu` (the proleptic Gregorian calendar, H. Hinnant's `civil_from_days`).
pub fn civil_time(t: f64) -> String {
    let micros = (t * 1e6).round() as i64;
    let secs = micros.div_euclid(1_000_000);
    let us = micros.rem_euclid(1_000_000);
    let days = secs.div_euclid(86_400);
    let sod = secs.rem_euclid(86_400);
    let z = days + 719_468;
    let era = z.div_euclid(146_097);
    let doe = z.rem_euclid(146_097);
    let yoe = (doe - doe / 1460 + doe / 36_524 - doe / 146_096) / 365;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let d = doy - (153 * mp + 2) / 5 + 1;
    let m = if mp < 10 { mp + 3 } else { mp - 9 };
    let y = yoe + era * 400 + i64::from(m <= 2);
    format!(
        "{y:04}-{m:02}-{d:02} {:02}:{:02}:{:02}.{us:06}",
        sod / 3600,
        sod / 60 % 60,
        sod % 60
    )
}

/// The median of the positive steps between successive time stamps, or None when there are none.
fn median_step(t: &[f64]) -> Option<f64> {
    let mut steps: Vec<f64> = t.windows(2).map(|w| w[1] - w[0]).collect();
    if steps.is_empty() || steps.iter().any(|s| s.is_nan() || *s <= 0.0) {
        return None;
    }
    steps.sort_by(f64::total_cmp);
    Some(steps[steps.len() / 2])
}

impl SeqReader {
    /// Opens `path`: reads and checks the header, counts the frames the file holds, reads the time
    /// stamps (8 bytes per frame). Nothing larger than one image is ever allocated, and only after the
    /// file was found to hold it.
    pub fn open(path: &Path) -> Result<Self, IoError> {
        let mut file = File::open(path).map_err(|e| IoError::os(path, e))?;
        let len = file.metadata().map_err(|e| IoError::os(path, e))?.len();
        let mut head = Vec::with_capacity(HEADER_FIELDS_BYTES);
        (&mut file)
            .take(HEADER_FIELDS_BYTES as u64)
            .read_to_end(&mut head)
            .map_err(|e| IoError::os(path, e))?;
        let header = parse_header(&head).map_err(|source| IoError::Header {
            path: path.to_path_buf(),
            source,
        })?;
        let slots = header.slots_in(len);
        let mut notes = Vec::new();
        let frames = match header.allocated_frames as u64 {
            0 if slots > 0 => {
                notes.push(format!(
                    "the header counts no frames (AllocatedFrames 0): {slots} counted from the file's \
                     size"
                ));
                slots
            }
            0 => return Err(format_error(path, "holds no frame (AllocatedFrames is 0)")),
            n if n > slots => {
                return Err(format_error(
                    path,
                    format!(
                        "the header counts {n} frames but the file ({len} bytes) holds {slots} \
                         (frames of {} bytes from byte {}): truncated or not a whole sequence",
                        header.true_image_size,
                        header.image_offset()
                    ),
                ));
            }
            n => {
                if slots > n {
                    notes.push(format!(
                        "the file holds {slots} frame slots but the header counts {n} \
                         (AllocatedFrames): the {} extra slots are ignored",
                        slots - n
                    ));
                }
                n
            }
        };
        let frames = usize::try_from(frames)
            .map_err(|_| format_error(path, "more frames than this machine can index"))?;
        // Time stamps: right after each image.
        let mut stamps = Vec::with_capacity(frames);
        let mut raw = [0u8; 8];
        let ts_len = header.timestamp_bytes() as usize;
        for i in 0..frames as u64 {
            let at = header.image_offset()
                + i * header.true_image_size as u64
                + header.image_size_bytes as u64;
            file.seek(SeekFrom::Start(at))
                .and_then(|_| file.read_exact(&mut raw[..ts_len]))
                .map_err(|e| IoError::os(path, e))?;
            let s = u32_at(&raw, 0) as f64;
            let ms = u16::from_le_bytes([raw[4], raw[5]]) as f64;
            let us = if ts_len == 8 {
                u16::from_le_bytes([raw[6], raw[7]]) as f64
            } else {
                0.0
            };
            stamps.push(s + ms * 1e-3 + us * 1e-6);
        }
        let fps =
            (header.frame_rate.is_finite() && header.frame_rate > 0.0).then_some(header.frame_rate);
        if frames >= 2 && stamps.windows(2).all(|w| w[0] == w[1]) {
            notes.push(format!(
                "all {frames} time stamps are identical: frame times come from FrameRate (or --fps)"
            ));
        } else if let (Some(step), Some(f)) = (median_step(&stamps), fps)
            && ((1.0 / step) / f - 1.0).abs() > 0.01
        {
            notes.push(format!(
                "FrameRate says {f} Hz but the time stamps step by {:.6} s on median ({:.4} Hz): \
                 frame times come from FrameRate; give --fps to use another rate",
                step,
                1.0 / step
            ));
        }
        let mut meta = VideoMetadata::new(
            VideoFormat::Seq,
            header.width as usize,
            header.height as usize,
            frames,
            header.bit_depth,
        );
        meta.effective_bit_depth = header.bit_depth_real;
        meta.fps = fps;
        meta.frames_counted = header.allocated_frames == 0;
        meta.date = stamps.first().filter(|&&t| t > 0.0).map(|&t| civil_time(t));
        meta.comment = Some(header.description.clone()).filter(|d| !d.is_empty());
        meta.timestamps_s = Some(stamps);
        meta.notes = notes;
        Ok(SeqReader {
            meta,
            header,
            path: path.to_path_buf(),
            file,
            next: 0,
            bytes: Vec::new(),
        })
    }

    /// The header's fields.
    pub fn header(&self) -> &SeqHeader {
        &self.header
    }
}

impl FrameSource for SeqReader {
    fn metadata(&self) -> &VideoMetadata {
        &self.meta
    }

    fn path(&self) -> &Path {
        &self.path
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
        let h = &self.header;
        let at = h.image_offset() + self.next as u64 * h.true_image_size as u64;
        let (w, hgt) = (m.width, m.height);
        let read = |file: &mut File, buf: &mut [u8]| {
            file.seek(SeekFrom::Start(at))
                .and_then(|_| file.read_exact(buf))
        };
        let result = if m.bit_depth == 8 {
            read(&mut self.file, frame.reset_u8(w, hgt))
        } else {
            self.bytes.resize(h.image_size_bytes as usize, 0);
            let r = read(&mut self.file, &mut self.bytes);
            if r.is_ok() {
                let out = frame.reset_u16(w, hgt);
                for (o, b) in out.iter_mut().zip(self.bytes.chunks_exact(2)) {
                    *o = u16::from_le_bytes([b[0], b[1]]);
                }
            }
            r
        };
        if let Err(e) = result {
            return Err(if e.kind() == std::io::ErrorKind::UnexpectedEof {
                format_error(
                    &self.path,
                    format!("frame {} is truncated (the file shrank?)", self.next),
                )
            } else {
                IoError::os(&self.path, e)
            });
        }
        self.next += 1;
        Ok(true)
    }
}

/// Splits `t` (s, ≥ 0) into the `.seq` time stamp: u32 s, u16 ms, u16 µs (rounded to the µs).
fn encode_timestamp(t: f64) -> Option<[u8; 8]> {
    let micros = (t * 1e6).round();
    if !(micros >= 0.0 && micros < (u32::MAX as f64 + 1.0) * 1e6) {
        return None;
    }
    let micros = micros as u64;
    let s = (micros / 1_000_000) as u32;
    let ms = ((micros / 1000) % 1000) as u16;
    let us = (micros % 1000) as u16;
    let mut out = [0u8; 8];
    out[..4].copy_from_slice(&s.to_le_bytes());
    out[4..6].copy_from_slice(&ms.to_le_bytes());
    out[6..].copy_from_slice(&us.to_le_bytes());
    Some(out)
}

/// The header a sequence of `frames` frames of `meta`'s size and depth gets from [`write_seq`].
pub fn format_header(meta: &VideoMetadata, frames: u32) -> Vec<u8> {
    let bytes_per = (meta.bit_depth / 8) as u64;
    let image = meta.width as u64 * meta.height as u64 * bytes_per;
    let slot = (image + 8).next_multiple_of(SLOT_ALIGNMENT);
    let mut h = vec![0u8; HEADER_FIELDS_BYTES];
    let put = |h: &mut Vec<u8>, at: usize, v: u32| h[at..at + 4].copy_from_slice(&v.to_le_bytes());
    put(&mut h, 0, MAGIC);
    for (k, u) in "Norpix seq".encode_utf16().enumerate() {
        h[4 + 2 * k..6 + 2 * k].copy_from_slice(&u.to_le_bytes());
    }
    put(&mut h, 28, 5);
    put(&mut h, 32, HEADER_FIELDS_BYTES as u32);
    let text = meta.comment.as_deref().unwrap_or("");
    // 255 UTF-16 units and a terminating NUL fill the 512-byte field.
    for (k, u) in text.encode_utf16().take(255).enumerate() {
        h[36 + 2 * k..38 + 2 * k].copy_from_slice(&u.to_le_bytes());
    }
    put(&mut h, 548, meta.width as u32);
    put(&mut h, 552, meta.height as u32);
    put(&mut h, 556, meta.bit_depth);
    put(&mut h, 560, meta.effective_bit_depth.min(meta.bit_depth));
    put(&mut h, 564, image as u32);
    put(&mut h, 568, IMAGE_FORMAT_MONO);
    put(&mut h, 572, frames);
    put(&mut h, 580, slot as u32);
    h[584..592].copy_from_slice(&meta.fps.unwrap_or(0.0).to_le_bytes());
    put(&mut h, 660, SLOT_ALIGNMENT as u32);
    h
}

/// Writes frames as a StreamPix sequence (header version 5, uncompressed monochrome, slots padded
/// to 8192 bytes), atomically, streaming; returns the metadata written (its frame count replaced).
/// `meta` gives the size, the depth (8 or 16; `effective_bit_depth` becomes `ImageBitDepthReal`),
/// the rate (`FrameRate`, 0 when None) and the description (`comment`, first 255 characters). Frame
/// `i` is stamped `meta.timestamps_s[i]` when given, else `i / fps` (0 without a rate), to the µs.
/// Every frame must have the size of `meta` and values that fit its depth; the first error of
/// `frames` aborts the write and leaves no file.
pub fn write_seq(
    path: &Path,
    meta: &VideoMetadata,
    frames: impl IntoIterator<Item = Result<Frame, IoError>>,
) -> Result<VideoMetadata, IoError> {
    let invalid = |source| IoError::Invalid {
        path: path.to_path_buf(),
        source,
    };
    VideoFormat::Seq
        .check_bit_depth(meta.bit_depth)
        .map_err(invalid)?;
    let image = (meta.width as u64)
        .checked_mul(meta.height as u64)
        .and_then(|p| p.checked_mul(meta.bit_depth as u64 / 8))
        .filter(|&b| b > 0 && b + 8 + SLOT_ALIGNMENT <= u32::MAX as u64);
    let Some(image) = image else {
        return Err(invalid(vibrissa::Error::invalid(
            "frame size",
            format!("{}×{}", meta.width, meta.height),
            "at least 1×1 and under 4 GiB per image",
        )));
    };
    if let Some(f) = meta.fps
        && !(f.is_finite() && f > 0.0)
    {
        return Err(invalid(vibrissa::Error::invalid(
            "fps",
            f,
            "finite and > 0 Hz",
        )));
    }
    let slot = (image + 8).next_multiple_of(SLOT_ALIGNMENT);
    let max = meta.max_value();
    let mut bad: Option<IoError> = None;
    let mut count = 0u32;
    crate::atomic::write_atomic_seekable(path, |w| {
        let mut fail = |e: IoError| {
            bad = Some(e);
            Err(std::io::Error::other("bad frame"))
        };
        w.write_all(&format_header(meta, 0))?;
        w.write_all(&vec![0u8; 8192 - HEADER_FIELDS_BYTES])?;
        let mut buf = Vec::with_capacity(slot as usize);
        for f in frames {
            let f = match f {
                Ok(f) => f,
                Err(e) => return fail(e),
            };
            if (f.width(), f.height()) != (meta.width, meta.height) {
                return fail(invalid(vibrissa::Error::invalid(
                    format!("size of frame {count}"),
                    format!("{}×{}", f.width(), f.height()),
                    format!("{}×{} like the recording", meta.width, meta.height),
                )));
            }
            if let Some(v) = f.pixels().iter().find(|&v| v > max) {
                return fail(invalid(vibrissa::Error::invalid(
                    format!("pixel of frame {count}"),
                    v,
                    format!("≤ {max} for {}-bit samples", meta.bit_depth),
                )));
            }
            let t = match &meta.timestamps_s {
                Some(ts) => ts.get(count as usize).copied().unwrap_or(f64::NAN),
                None => meta.fps.map_or(0.0, |fps| count as f64 / fps),
            };
            let Some(stamp) = encode_timestamp(t) else {
                return fail(invalid(vibrissa::Error::invalid(
                    format!("time stamp of frame {count}"),
                    t,
                    "given for every frame, in [0, 2^32) s",
                )));
            };
            if count == u32::MAX {
                return fail(invalid(vibrissa::Error::invalid(
                    "frames",
                    "more than 2^32 − 1",
                    "at most 2^32 − 1 frames in a .seq",
                )));
            }
            buf.clear();
            match f.pixels() {
                Pixels::U8(p) if meta.bit_depth == 8 => buf.extend_from_slice(p),
                // Checked ≤ 255 above.
                p if meta.bit_depth == 8 => buf.extend(p.iter().map(|v| v as u8)),
                p => buf.extend(p.iter().flat_map(|v| v.to_le_bytes())),
            }
            buf.extend_from_slice(&stamp);
            buf.resize(slot as usize, 0);
            w.write_all(&buf)?;
            count += 1;
        }
        if count == 0 {
            return fail(invalid(vibrissa::Error::invalid(
                "frames",
                0,
                "at least one frame",
            )));
        }
        // The frame count is known now: patch AllocatedFrames.
        w.seek(SeekFrom::Start(572))?;
        w.write_all(&count.to_le_bytes())?;
        w.seek(SeekFrom::End(0))?;
        Ok(())
    })
    .map_err(|e| bad.take().unwrap_or(e))?;
    let mut out = meta.clone();
    out.format = VideoFormat::Seq;
    out.frames = count as usize;
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The header [`write_seq`] writes for 2 frames of 8×4 16-bit pixels, with `patch(bytes)` applied.
    fn header_with(patch: impl FnOnce(&mut Vec<u8>)) -> Vec<u8> {
        let mut m = VideoMetadata::new(VideoFormat::Seq, 8, 4, 2, 16);
        m.fps = Some(1000.0);
        let mut h = format_header(&m, 2);
        patch(&mut h);
        h
    }

    fn put(h: &mut [u8], at: usize, v: u32) {
        h[at..at + 4].copy_from_slice(&v.to_le_bytes());
    }

    #[test]
    fn header_errors_are_variants_naming_the_field() {
        let h = parse_header(&header_with(|_| {})).unwrap();
        assert_eq!((h.width, h.height, h.bit_depth), (8, 4, 16));
        let short = header_with(|h| h.truncate(HEADER_FIELDS_BYTES - 1));
        assert_eq!(
            parse_header(&short).unwrap_err(),
            HeaderError::Truncated {
                part: "StreamPix sequence header",
                len: HEADER_FIELDS_BYTES as u64 - 1,
                need: HEADER_FIELDS_BYTES as u64
            }
        );
        assert!(matches!(
            parse_header(&header_with(|h| put(h, 0, 0xBEEF))),
            Err(HeaderError::NotAHeader {
                format: "StreamPix sequence",
                ..
            })
        ));
        // 400 is RGB colour, 101 a monochrome Bayer mosaic (not colour, but not read either).
        assert!(matches!(
            parse_header(&header_with(|h| put(h, 568, 400))),
            Err(HeaderError::UnsupportedColour {
                field: "ImageFormat",
                ..
            })
        ));
        assert!(matches!(
            parse_header(&header_with(|h| put(h, 568, 101))),
            Err(HeaderError::Unsupported {
                field: "ImageFormat",
                ..
            })
        ));
        assert!(matches!(
            parse_header(&header_with(|h| put(h, 620, 1))),
            Err(HeaderError::Unsupported {
                field: "CompressionFormat",
                ..
            })
        ));
        assert_eq!(
            parse_header(&header_with(|h| put(h, 556, 12))).unwrap_err(),
            HeaderError::UnsupportedBitDepth {
                field: "ImageBitDepth",
                bits: 12,
                format: VideoFormat::Seq
            }
        );
        let field_of = |e: HeaderError| match e {
            HeaderError::BadValue { field, value, .. } => (field, value),
            other => panic!("{other:?}"),
        };
        let bad =
            |patch: fn(&mut Vec<u8>)| field_of(parse_header(&header_with(patch)).unwrap_err());
        assert_eq!(
            bad(|h| put(h, 560, 17)),
            ("ImageBitDepthReal", "17".to_string())
        );
        assert_eq!(bad(|h| put(h, 552, 0)), ("ImageHeight", "0".to_string()));
        // 8·4 pixels of 2 bytes are 64 bytes.
        assert_eq!(
            bad(|h| put(h, 564, 63)),
            ("ImageSizeBytes", "63".to_string())
        );
        // An image and its 8-byte time stamp (version 5) need 72 bytes.
        assert_eq!(
            bad(|h| put(h, 580, 71)),
            ("TrueImageSize", "71".to_string())
        );
        assert!(parse_header(&header_with(|h| put(h, 580, 72))).is_ok());
    }

    #[test]
    fn civil_time_of_known_instants() {
        // Python: datetime.datetime.utcfromtimestamp(...) of the same seconds.
        assert_eq!(civil_time(0.0), "1970-01-01 00:00:00.000000");
        assert_eq!(civil_time(951_782_400.0), "2000-02-29 00:00:00.000000");
        assert_eq!(
            civil_time(1_435_776_075.775_43),
            "2015-07-01 18:41:15.775430"
        );
        assert_eq!(civil_time(-1.0), "1969-12-31 23:59:59.000000");
    }

    #[test]
    fn timestamps_split_into_seconds_milliseconds_microseconds() {
        let b = encode_timestamp(1660245687.069646).unwrap();
        assert_eq!(u32_at(&b, 0), 1660245687);
        assert_eq!(u16::from_le_bytes([b[4], b[5]]), 69);
        assert_eq!(u16::from_le_bytes([b[6], b[7]]), 646);
        assert!(encode_timestamp(-1.0).is_none());
        assert!(encode_timestamp(f64::NAN).is_none());
        assert!(encode_timestamp(5e9).is_none());
    }
}
