//! Multi-page grey TIFF recordings (8 or 16 bits per pixel, any compression the `tiff` crate reads),
//! one page per frame, read page by page; and a writer. TIFF stores no frame rate: give one with
//! [`super::OpenOptions::fps`].

use super::{Frame, FrameSource, VideoFormat, VideoMetadata, format_error};
use crate::error::IoError;
use std::fs::File;
use std::io::BufReader;
use std::path::{Path, PathBuf};
use tiff::ColorType;
use tiff::decoder::{Decoder, DecodingResult};
use vibrissa::track::Pixels;

/// A multi-page TIFF, read page by page. Uncompressed 8-bit pages are viewed in place: the file is
/// mapped into memory (`MappedFile`) and such a page's frame views its bytes there, without
/// decoding or copying; other pages go through the decoder.
pub struct TiffReader {
    pub(crate) meta: VideoMetadata,
    path: PathBuf,
    decoder: Decoder<BufReader<File>>,
    next: usize,
    /// Per page: the offset of its pixels in the file when they can be viewed in place.
    in_place: Vec<Option<u64>>,
    map: Option<super::MappedFile>,
}

impl std::fmt::Debug for TiffReader {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("TiffReader")
            .field("meta", &self.meta)
            .field("path", &self.path)
            .field("next", &self.next)
            .field("mapped", &self.map.is_some())
            .finish()
    }
}

pub(crate) fn tiff_error(path: &Path, e: tiff::TiffError) -> IoError {
    match e {
        tiff::TiffError::IoError(e) if e.kind() != std::io::ErrorKind::UnexpectedEof => {
            IoError::os(path, e)
        }
        e => format_error(path, format!("not a readable TIFF: {e}")),
    }
}

/// Bits per sample of a page, or an "unsupported" error.
pub(crate) fn grey_bits(path: &Path, page: usize, c: ColorType) -> Result<u32, IoError> {
    match c {
        ColorType::Gray(8) => Ok(8),
        ColorType::Gray(16) => Ok(16),
        other => Err(format_error(
            path,
            format!(
                "page {page}: unsupported pixel type {other:?}: only 8- or 16-bit grey images are \
                 read (no colour, no packed 12-bit)"
            ),
        )),
    }
}

impl TiffReader {
    /// Opens `path` and counts its pages (reading their directories, not their pixels); every page
    /// must have the size and depth of the first.
    pub fn open(path: &Path) -> Result<Self, IoError> {
        let file = File::open(path).map_err(|e| IoError::os(path, e))?;
        let file_len = file.metadata().map_err(|e| IoError::os(path, e))?.len();
        let map_source = file.try_clone().ok();
        let mut decoder = Decoder::new(BufReader::new(file)).map_err(|e| tiff_error(path, e))?;
        let first = page_shape(path, &mut decoder, 0)?;
        let mut in_place = vec![pixels_in_place(&mut decoder, first, file_len)];
        let mut frames = 1;
        while decoder.more_images() {
            decoder.next_image().map_err(|e| tiff_error(path, e))?;
            let shape = page_shape(path, &mut decoder, frames)?;
            in_place.push(pixels_in_place(&mut decoder, shape, file_len));
            if shape != first {
                return Err(format_error(
                    path,
                    format!(
                        "page {frames} is {}×{} at {} bits, page 0 is {}×{} at {} bits: every page \
                         of a recording must match",
                        shape.0, shape.1, shape.2, first.0, first.1, first.2
                    ),
                ));
            }
            frames += 1;
        }
        decoder.seek_to_image(0).map_err(|e| tiff_error(path, e))?;
        let meta = VideoMetadata::new(VideoFormat::Tiff, first.0, first.1, frames, first.2);
        let map = match map_source {
            Some(f) if in_place.iter().any(Option::is_some) => super::MappedFile::new(&f),
            _ => None,
        };
        Ok(TiffReader {
            meta,
            path: path.to_path_buf(),
            decoder,
            next: 0,
            in_place,
            map,
        })
    }
}

/// The offset in the file of the current page's pixels when they are stored as the frame's bytes:
/// 8-bit unsigned grey samples, black at zero, uncompressed, without predictor, in strips that follow
/// each other in the file and hold the page's rows in order (as vibrissa's writer and most
/// cameras' software store them). None for anything else: that page is decoded.
fn pixels_in_place(
    d: &mut Decoder<BufReader<File>>,
    (w, h, bits): (usize, usize, u32),
    file_len: u64,
) -> Option<u64> {
    use tiff::tags::Tag;
    if bits != 8 || d.get_chunk_type() != tiff::decoder::ChunkType::Strip {
        return None;
    }
    let mut tag = |t: Tag, default: u64| -> Option<u64> {
        d.find_tag_unsigned::<u64>(t)
            .ok()
            .map(|v| v.unwrap_or(default))
    };
    // Compression 1 (none), PhotometricInterpretation 1 (BlackIsZero), one sample per pixel stored
    // contiguously, unsigned integers (SampleFormat 1), Predictor 1 (none).
    let required = [
        (Tag::Compression, 1, 1),
        (Tag::PhotometricInterpretation, u64::MAX, 1),
        (Tag::SamplesPerPixel, 1, 1),
        (Tag::PlanarConfiguration, 1, 1),
        (Tag::SampleFormat, 1, 1),
        (Tag::Predictor, 1, 1),
    ];
    for (t, default, wanted) in required {
        if tag(t, default)? != wanted {
            return None;
        }
    }
    let rows_per_strip = tag(Tag::RowsPerStrip, h as u64)?.clamp(1, h as u64);
    let offsets = d.find_tag_unsigned_vec::<u64>(Tag::StripOffsets).ok()??;
    let counts = d
        .find_tag_unsigned_vec::<u64>(Tag::StripByteCounts)
        .ok()??;
    if offsets.len() != counts.len() || offsets.len() as u64 != (h as u64).div_ceil(rows_per_strip)
    {
        return None;
    }
    let start = *offsets.first()?;
    let mut end = start;
    for (k, (&o, &c)) in offsets.iter().zip(&counts).enumerate() {
        let rows = rows_per_strip.min(h as u64 - k as u64 * rows_per_strip);
        if o != end || c != rows * w as u64 {
            return None;
        }
        end = end.checked_add(c)?;
    }
    (end <= file_len).then_some(start)
}

fn page_shape(
    path: &Path,
    d: &mut Decoder<BufReader<File>>,
    page: usize,
) -> Result<(usize, usize, u32), IoError> {
    let (w, h) = d.dimensions().map_err(|e| tiff_error(path, e))?;
    let bits = grey_bits(path, page, d.colortype().map_err(|e| tiff_error(path, e))?)?;
    if w == 0 || h == 0 {
        return Err(format_error(
            path,
            format!("page {page} is empty ({w}×{h})"),
        ));
    }
    Ok((w as usize, h as usize, bits))
}

/// Decodes the decoder's current page into `frame`: an 8-bit page straight into the frame's
/// buffer (reused from the previous frame), a 16-bit one through the decoder's own buffer.
pub(crate) fn decode_page(
    path: &Path,
    d: &mut Decoder<BufReader<File>>,
    frame: &mut Frame,
) -> Result<(), IoError> {
    let (w, h) = d.dimensions().map_err(|e| tiff_error(path, e))?;
    let unsigned = d
        .find_tag_unsigned::<u16>(tiff::tags::Tag::SampleFormat)
        .map_err(|e| tiff_error(path, e))?
        .is_none_or(|f| f == 1);
    if unsigned && d.colortype().map_err(|e| tiff_error(path, e))? == ColorType::Gray(8) {
        let pixels = frame.reset_u8(w as usize, h as usize);
        return d.read_image_bytes(pixels).map_err(|e| tiff_error(path, e));
    }
    let img = d.read_image().map_err(|e| tiff_error(path, e))?;
    let n = w as usize * h as usize;
    let (w, h) = (w as usize, h as usize);
    match img {
        DecodingResult::U8(v) if v.len() == n => frame.reset_u8(w, h).copy_from_slice(&v),
        DecodingResult::U16(v) if v.len() == n => frame.reset_u16(w, h).copy_from_slice(&v),
        _ => {
            return Err(format_error(
                path,
                "page decoded to an unexpected pixel type or size",
            ));
        }
    }
    Ok(())
}

impl FrameSource for TiffReader {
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
        if self.next >= self.meta.frames {
            return Ok(false);
        }
        if let (Some(map), Some(start)) = (&mut self.map, self.in_place[self.next]) {
            let (w, h) = (self.meta.width, self.meta.height);
            // The page's strips were checked to lie within the file when it was opened.
            *frame = map
                .frame(w, h, start as usize)
                .map_err(|e| format_error(&self.path, e.to_string()))?;
            self.next += 1;
            return Ok(true);
        }
        self.decoder
            .seek_to_image(self.next)
            .map_err(|e| tiff_error(&self.path, e))?;
        decode_page(&self.path, &mut self.decoder, frame)?;
        if (frame.width(), frame.height()) != (self.meta.width, self.meta.height) {
            return Err(format_error(
                &self.path,
                format!("page {} changed size", self.next),
            ));
        }
        self.next += 1;
        Ok(true)
    }
}

/// Writes `frames` as an uncompressed multi-page grey TIFF of `bits` (8 or 16) bits per pixel,
/// atomically, page by page. Returns the number of pages. Every frame must have the size of the first
/// and values that fit `bits`.
pub fn write_tiff(
    path: &Path,
    bits: u32,
    frames: impl IntoIterator<Item = Frame>,
) -> Result<usize, IoError> {
    write_tiff_frames(path, bits, frames.into_iter().map(Ok))
}

/// [`write_tiff`] of frames that may fail to come (read from another recording): the first error
/// aborts the write and leaves no file.
pub fn write_tiff_frames(
    path: &Path,
    bits: u32,
    frames: impl IntoIterator<Item = Result<Frame, IoError>>,
) -> Result<usize, IoError> {
    let invalid = |source| IoError::Invalid {
        path: path.to_path_buf(),
        source,
    };
    VideoFormat::Tiff.check_bit_depth(bits).map_err(invalid)?;
    let max = ((1u32 << bits) - 1) as u16;
    let mut bad: Option<IoError> = None;
    let mut count = 0usize;
    let to_io = |e: tiff::TiffError| std::io::Error::other(e.to_string());
    crate::atomic::write_atomic_seekable(path, |w| {
        let mut enc = tiff::encoder::TiffEncoder::new(w).map_err(to_io)?;
        let mut shape = None;
        let mut bytes = Vec::new();
        let mut wide: Vec<u16> = Vec::new();
        for f in frames {
            let f = match f {
                Ok(f) => f,
                Err(e) => {
                    bad = Some(e);
                    return Err(std::io::Error::other("reading a frame failed"));
                }
            };
            let s = (f.width(), f.height());
            if *shape.get_or_insert(s) != s || s.0 == 0 || s.1 == 0 {
                bad = Some(invalid(vibrissa::Error::invalid(
                    format!("size of frame {count}"),
                    format!("{}×{}", s.0, s.1),
                    "non-empty, and the size of the first frame",
                )));
                return Err(std::io::Error::other("bad frame"));
            }
            if let Some(v) = f.pixels().iter().find(|&v| v > max) {
                bad = Some(invalid(vibrissa::Error::invalid(
                    format!("pixel of frame {count}"),
                    v,
                    format!("≤ {max} for {bits}-bit pages"),
                )));
                return Err(std::io::Error::other("bad frame"));
            }
            let (w, h) = (s.0 as u32, s.1 as u32);
            if bits == 8 {
                let page = match f.pixels() {
                    Pixels::U8(p) => p,
                    p => {
                        // Checked ≤ 255 above.
                        bytes.clear();
                        bytes.extend(p.iter().map(|v| v as u8));
                        &bytes
                    }
                };
                enc.write_image::<tiff::encoder::colortype::Gray8>(w, h, page)
                    .map_err(to_io)?;
            } else {
                let page = match f.pixels() {
                    Pixels::U16(p) => p,
                    p => {
                        wide.clear();
                        wide.extend(p.iter());
                        &wide
                    }
                };
                enc.write_image::<tiff::encoder::colortype::Gray16>(w, h, page)
                    .map_err(to_io)?;
            }
            count += 1;
        }
        if count == 0 {
            bad = Some(invalid(vibrissa::Error::invalid(
                "frames",
                0,
                "at least one frame",
            )));
            return Err(std::io::Error::other("no frame"));
        }
        Ok(())
    })
    .map_err(|e| bad.take().unwrap_or(e))?;
    Ok(count)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Frame `k` of a 300×70 test recording.
    fn page(k: usize) -> Vec<u8> {
        (0..300 * 70)
            .map(|i| ((i * 7 + k * 31) % 251) as u8)
            .collect()
    }

    #[test]
    fn uncompressed_pages_are_viewed_in_place_and_read_as_decoded() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("r.tif");
        // Pages 0 and 2 uncompressed, page 1 PackBits-compressed (decoded, not viewed).
        {
            let file = std::fs::File::create(&path).unwrap();
            let mut enc = tiff::encoder::TiffEncoder::new(file).unwrap();
            for k in 0..3 {
                let compression = if k == 1 {
                    tiff::encoder::Compression::Packbits
                } else {
                    tiff::encoder::Compression::Uncompressed
                };
                enc = enc.with_compression(compression);
                let mut image = enc
                    .new_image::<tiff::encoder::colortype::Gray8>(300, 70)
                    .unwrap();
                // Strips of 16 rows (the last of 6): several, so that their order is checked.
                if k != 1 {
                    image.rows_per_strip(16).unwrap();
                }
                image.write_data(&page(k)).unwrap();
            }
        }
        let mut r = TiffReader::open(&path).unwrap();
        assert!(r.map.is_some());
        assert_eq!(
            r.in_place.iter().map(Option::is_some).collect::<Vec<_>>(),
            [true, false, true]
        );
        // The strips of a page viewed in place: five.
        r.decoder.seek_to_image(0).unwrap();
        let strips = r
            .decoder
            .find_tag_unsigned_vec::<u64>(tiff::tags::Tag::StripOffsets)
            .unwrap()
            .unwrap();
        assert_eq!(strips.len(), 5, "{strips:?}");
        let mut frame = Frame::default();
        for k in 0..3 {
            assert!(r.read_frame(&mut frame).unwrap());
            assert_eq!(
                frame,
                Frame::from_pixels_u8(300, 70, page(k)).unwrap(),
                "page {k}"
            );
            // The decoder's own reading of the page agrees.
            let mut d = Decoder::new(BufReader::new(File::open(&path).unwrap())).unwrap();
            d.seek_to_image(k).unwrap();
            let mut decoded = Frame::default();
            decode_page(&path, &mut d, &mut decoded).unwrap();
            assert_eq!(frame, decoded, "page {k}");
        }
        assert!(!r.read_frame(&mut frame).unwrap());
    }
}
