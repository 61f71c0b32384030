//! High-speed recordings, read frame by frame (§2.1.2, §2.2): Photron MRAW with a `.cih` or `.cihx`
//! header, multi-page TIFF, Norpix StreamPix `.seq`, folders or globs of PNG/TIFF images, and any
//! video FFmpeg decodes. Every reader streams: it holds one frame (and one buffer of raw bytes) at a
//! time, never the whole recording.
//!
//! - [`cih`]: the Photron headers (`.cih` text, `.cihx` container or plain XML) → [`VideoMetadata`].
//! - [`HeaderError`]: what is wrong with a Photron or `.seq` header, with variants a caller can
//!   match (a missing field, a bad value, an unsupported depth or colour, a truncated header).
//! - [`mraw`]: the raw frames (8-bit, 16-bit little-endian, 12-bit packed) and an MRAW + CIH writer.
//! - [`tiff`]: multi-page 8/16-bit grey TIFF, reader and writer.
//! - [`seq`]: Norpix StreamPix sequences (uncompressed 8/16-bit monochrome), reader and writer.
//! - [`ffmpeg`]: `.mp4`, `.avi`, `.mov`, `.mkv`, … through the user's `ffmpeg`/`ffprobe`, reader and
//!   a lossless FFV1 writer.
//! - [`sequence`]: numbered images in natural order (`frame2` before `frame10`).
//! - [`export`]: a range of frames as a `.npy` array of the stored values.
//! - [`write`]: one writer for every output format, chosen by the extension.
//!
//! [`open_video`] picks the reader from the path (its extension, else its first bytes).

pub mod cih;
pub mod export;
pub mod ffmpeg;
mod header_error;
pub mod mraw;
pub mod seq;
pub mod sequence;
pub mod tiff;
pub mod write;

use crate::error::IoError;
pub use header_error::HeaderError;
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
    /// A Norpix StreamPix sequence (`.seq`).
    Seq,
    /// A video decoded by FFmpeg (`.mp4`, `.avi`, `.mov`, `.mkv`, …).
    Ffmpeg,
}

impl VideoFormat {
    /// The sample depths (bits) the format stores: 8, 12 (packed) and 16 for MRAW and FFV1, 8 and
    /// 16 for TIFF, image files and `.seq` (12-bit samples are stored there in 16 bits). The one
    /// rule of the readers and the writers.
    pub fn bit_depths(self) -> &'static [u32] {
        match self {
            VideoFormat::Mraw | VideoFormat::Ffmpeg => &[8, 12, 16],
            VideoFormat::Tiff | VideoFormat::ImageSequence | VideoFormat::Seq => &[8, 16],
        }
    }

    /// Checks that the format stores `bits` per sample; the error names `bit_depth` and the depths
    /// it stores (and where 12 bits can go).
    pub fn check_bit_depth(self, bits: u32) -> Result<u32, vibrissa::Error> {
        if self.bit_depths().contains(&bits) {
            return Ok(bits);
        }
        let expected = if self.bit_depths().contains(&12) {
            format!("8, 12 or 16 for {}", self.name())
        } else {
            format!(
                "8 or 16 for {} (12-bit samples: write .cih, .cihx, .mraw, .avi, .mkv or .mov)",
                self.name()
            )
        };
        Err(vibrissa::Error::invalid("bit_depth", bits, expected))
    }

    /// A short lower-case name (`mraw`, `tiff`, `image-sequence`, `seq`, `ffmpeg`).
    pub fn name(self) -> &'static str {
        match self {
            VideoFormat::Mraw => "mraw",
            VideoFormat::Tiff => "tiff",
            VideoFormat::ImageSequence => "image-sequence",
            VideoFormat::Seq => "seq",
            VideoFormat::Ffmpeg => "ffmpeg",
        }
    }

    /// True when `--fps` may replace the rate the file stores: a container's rate (high-speed
    /// recordings are often re-encoded at 30 fps) and StreamPix's suggested `FrameRate`. A Photron
    /// header's record rate is the camera's own, and a contradicting `--fps` is refused.
    pub fn rate_can_be_overridden(self) -> bool {
        matches!(self, VideoFormat::Seq | VideoFormat::Ffmpeg)
    }
}

/// Where [`VideoMetadata::fps`] came from.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FpsSource {
    /// The file: a camera header, StreamPix's `FrameRate`, or the container's average rate.
    File,
    /// The caller ([`OpenOptions::fps`], the CLI's `--fps`).
    Given,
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
    /// Where `fps` came from (None when there is no rate).
    pub fps_source: Option<FpsSource>,
    /// True when `frames` was counted by reading the file (decoding the stream, or from the file's
    /// size) because its header or container does not give it.
    pub frames_counted: bool,
    /// Time stamp of each frame (s on the recorder's clock, since 1970-01-01 without a time zone),
    /// where the file stores them (`.seq`). Informative: [`VideoMetadata::time_s`] counts from `fps`.
    pub timestamps_s: Option<Vec<f64>>,
    /// The stream's codec and pixel format (FFmpeg: `mpeg4, yuv420p`), and the container's names.
    pub codec: Option<String>,
    /// What the reader noticed and handled, one sentence each (extra frame slots ignored, identical
    /// time stamps, a stored rate that the time stamps contradict), for the user to see.
    pub notes: Vec<String>,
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
            fps_source: None,
            frames_counted: false,
            timestamps_s: None,
            codec: None,
            notes: Vec::new(),
        }
    }

    /// The header of a recording drawn by vibrissa's renderer with `camera` at `fps` (one frame of
    /// exposure): the frame size, depth and pixel size of the camera, `source` as the camera's
    /// name (`vibrissa render (synthetic)`) and `comment` (where the whisker is).
    pub fn synthetic(
        camera: &vibrissa::render::Camera,
        fps: f64,
        source: &str,
        comment: String,
    ) -> Self {
        let mut m = Self::new(
            VideoFormat::Mraw,
            camera.width,
            camera.height,
            0,
            camera.bit_depth,
        );
        m.fps = Some(fps);
        m.exposure_s = Some(1.0 / fps);
        m.pixel_size_m = Some(camera.pixel_size_m);
        m.camera = Some(source.into());
        m.comment = Some(comment);
        m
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

/// A recording read frame by frame. `Send`, so that [`for_each_batch`] can read the next frames on
/// a second thread.
pub trait FrameSource: std::fmt::Debug + Send {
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
    /// Frame rate (Hz). For formats that store none (TIFF, image sequences) it is the rate; for
    /// containers and `.seq` files ([`VideoFormat::rate_can_be_overridden`]) it replaces the stored
    /// rate; a Photron header that gives a different rate is refused rather than silently re-timed.
    pub fps: Option<f64>,
}

/// Container extensions handed to FFmpeg without looking at their content.
pub const FFMPEG_EXTENSIONS: &[&str] = &[
    "mp4", "m4v", "mov", "avi", "mkv", "webm", "mj2", "mjp2", "mpg", "mpeg", "m2ts", "mts", "ts",
    "wmv", "asf", "flv", "ogv", "mxf", "3gp", "nut", "y4m", "gif",
];

/// What the first bytes of a file say it is.
fn sniff(path: &Path) -> Option<VideoFormat> {
    use std::io::Read;
    let mut head = [0u8; 8];
    let mut f = std::fs::File::open(path).ok()?;
    let n = f.read(&mut head).ok()?;
    let head = &head[..n];
    if head.starts_with(&seq::MAGIC.to_le_bytes()) {
        Some(VideoFormat::Seq)
    } else if head.starts_with(b"II*\0") || head.starts_with(b"MM\0*") || head.starts_with(b"II+\0")
    {
        Some(VideoFormat::Tiff)
    } else if head.starts_with(b"\x89PNG") {
        Some(VideoFormat::ImageSequence)
    } else {
        None
    }
}

/// Opens a recording by its path:
/// - `NAME.cih`, `NAME.cihx` or `NAME.mraw`: Photron MRAW (the header and `NAME.mraw` side by side;
///   for `NAME.mraw` the header `NAME.cihx`, else `NAME.cih`);
/// - `NAME.tif`, `NAME.tiff`: a multi-page TIFF;
/// - `NAME.seq`: a Norpix StreamPix sequence;
/// - a folder, or a pattern with `*` or `?` in its file name, or a single `.png`: an image sequence;
/// - a container of [`FFMPEG_EXTENSIONS`] (`.mp4`, `.avi`, `.mov`, `.mkv`, …): through FFmpeg, which
///   must be installed ([`IoError::FfmpegMissing`] otherwise);
/// - any other file: by its first bytes (`.seq`, TIFF, PNG), else through FFmpeg when it is there.
pub fn open_video(path: &Path, options: &OpenOptions) -> Result<Box<dyn FrameSource>, IoError> {
    if let Some(fps) = options.fps
        && let Err(source) = vibrissa::numeric::sampling::check_rate("fps", fps)
    {
        return Err(IoError::Invalid {
            path: path.to_path_buf(),
            source,
        });
    }
    let ext = crate::table::extension(path);
    fn boxed<R: FrameSource + 'static>(
        mut reader: R,
        meta: impl FnOnce(&mut R) -> &mut VideoMetadata,
        fps: Option<f64>,
        path: &Path,
    ) -> Result<Box<dyn FrameSource>, IoError> {
        let m = meta(&mut reader);
        if m.fps.is_some() && m.fps_source.is_none() {
            m.fps_source = Some(FpsSource::File);
        }
        if let Some(fps) = fps {
            match m.fps {
                Some(h)
                    if (h - fps).abs() > 1e-9 * h.abs() && !m.format.rate_can_be_overridden() =>
                {
                    return Err(IoError::Invalid {
                        path: path.to_path_buf(),
                        source: vibrissa::Error::invalid(
                            "fps",
                            fps,
                            format!("the header's rate {h} Hz (or leave --fps out)"),
                        ),
                    });
                }
                _ => {
                    m.fps = Some(fps);
                    m.fps_source = Some(FpsSource::Given);
                }
            }
        }
        Ok(Box::new(reader))
    }
    let fps = options.fps;
    let by_content = |format: Option<VideoFormat>| -> Result<Box<dyn FrameSource>, IoError> {
        match format {
            Some(VideoFormat::Seq) => {
                boxed(seq::SeqReader::open(path)?, |r| &mut r.meta, fps, path)
            }
            Some(VideoFormat::Tiff) => {
                boxed(tiff::TiffReader::open(path)?, |r| &mut r.meta, fps, path)
            }
            Some(VideoFormat::ImageSequence) => boxed(
                sequence::SequenceReader::open(path)?,
                |r| &mut r.meta,
                fps,
                path,
            ),
            _ => boxed(
                ffmpeg::FfmpegReader::open(path)?,
                |r| &mut r.meta,
                fps,
                path,
            ),
        }
    };
    match ext.as_deref() {
        Some("cih" | "cihx" | "mraw") => {
            boxed(mraw::MrawReader::open(path)?, |r| &mut r.meta, fps, path)
        }
        Some("tif" | "tiff") if !sequence::is_pattern(path) => {
            boxed(tiff::TiffReader::open(path)?, |r| &mut r.meta, fps, path)
        }
        Some("seq") if !sequence::is_pattern(path) => by_content(Some(VideoFormat::Seq)),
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
        Some(e) if FFMPEG_EXTENSIONS.contains(&e) => by_content(Some(VideoFormat::Ffmpeg)),
        _ => match sniff(path) {
            Some(format) => by_content(Some(format)),
            // Anything else may still be a video FFmpeg knows; without FFmpeg, say what is read.
            None => match by_content(None) {
                Err(IoError::FfmpegMissing { .. }) => Err(IoError::Extension {
                    path: path.to_path_buf(),
                    expected: ".cih, .cihx, .mraw, .tif, .tiff, .seq, .png, a folder or a glob of \
                               images, or a video FFmpeg decodes (.mp4, .avi, .mov, .mkv, …; FFmpeg \
                               is not installed)",
                }),
                other => other,
            },
        },
    }
}

/// Frames read and worked on at once by [`for_each_batch`]'s callers (`vibrissa track`, `trace`):
/// memory holds two batches (one worked on, the next being read), whatever the recording's length.
pub const FRAME_BATCH: usize = 64;

/// A recording's file mapped into memory, read-only, for readers whose frames are stored bytes
/// (8-bit MRAW, uncompressed 8-bit TIFF pages): frames view their bytes in the page cache
/// ([`Frame::from_shared_u8`]) instead of copying them out.
///
/// The mapped pages are the page cache's own, but they count in the program's resident memory
/// while mapped: as frames are read in order, the pages more than [`KEEP_MAPPED_FRAMES`] frames
/// behind the one read are unmapped again (`MADV_DONTNEED`), so that the resident memory stays that
/// of a few batches, whatever the file's length.
pub(crate) struct MappedFile {
    map: std::sync::Arc<memmap2::Mmap>,
    /// The bytes before this offset have been unmapped from the process.
    released: usize,
}

/// Frames kept mapped behind the one read last: the two batches of [`FRAME_BATCH`] that
/// [`for_each_batch`] holds. An older frame still in use would only be mapped again when read (the
/// same bytes, from the page cache): the choice costs time, never correctness.
pub(crate) const KEEP_MAPPED_FRAMES: usize = 2 * FRAME_BATCH;

impl MappedFile {
    /// Maps `file`; None when it cannot be mapped (an empty file, a file system without mappings):
    /// the reader then reads.
    pub(crate) fn new(file: &std::fs::File) -> Option<Self> {
        // SAFETY: the mapping is read-only and the frames only read it. What no mapping can prevent
        // is another process changing the file while it is read: rewritten bytes would show in the
        // frames, and a truncation would end the program with SIGBUS. A recording under analysis
        // is not being rewritten (the readers check its size against its header when they open it).
        let map = unsafe { memmap2::Mmap::map(file) }.ok()?;
        #[cfg(unix)]
        let _ = map.advise(memmap2::Advice::Sequential);
        Some(MappedFile {
            map: std::sync::Arc::new(map),
            released: 0,
        })
    }

    /// The `width × height` 8-bit frame whose bytes start at `start`, after unmapping the pages of
    /// the frames more than [`KEEP_MAPPED_FRAMES`] before it.
    pub(crate) fn frame(
        &mut self,
        width: usize,
        height: usize,
        start: usize,
    ) -> Result<Frame, vibrissa::Error> {
        let keep_from = start.saturating_sub(KEEP_MAPPED_FRAMES.saturating_mul(width * height));
        if keep_from < self.released {
            // A step back (a seek): what is read again is mapped again, and released again later.
            self.released = keep_from;
        } else if keep_from > self.released {
            #[cfg(unix)]
            {
                // SAFETY: on a read-only shared file mapping, MADV_DONTNEED only drops the process's
                // page table entries: reading those bytes again maps them again from the page cache,
                // with the same content (and a frame still viewing them reads them as before).
                let _ = unsafe {
                    self.map.unchecked_advise_range(
                        memmap2::UncheckedAdvice::DontNeed,
                        self.released,
                        keep_from - self.released,
                    )
                };
            }
            self.released = keep_from;
        }
        let bytes: vibrissa::track::SharedBytes = self.map.clone();
        Frame::from_shared_u8(width, height, bytes, start)
    }
}

/// `range` as frames of `source`: an error naming `frames` unless 0 ≤ A ≤ B ≤ its frame count.
fn check_range(source: &dyn FrameSource, range: &std::ops::Range<usize>) -> Result<(), IoError> {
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
    Ok(())
}

/// Frame `i` was not there to read: the recording ended before its header said.
fn missing_frame(path: &Path, i: usize) -> IoError {
    format_error(
        path,
        format!("frame {i} is missing (the recording ended early)"),
    )
}

/// Reads frames `range` of `source` in order, calling `each(index, frame)` with one reused buffer.
pub fn for_each_frame(
    source: &mut dyn FrameSource,
    range: std::ops::Range<usize>,
    mut each: impl FnMut(usize, &Frame) -> Result<(), IoError>,
) -> Result<(), IoError> {
    check_range(source, &range)?;
    let mut frame = Frame::default();
    source.seek(range.start)?;
    for i in range {
        if !source.read_frame(&mut frame)? {
            return Err(missing_frame(source.path(), i));
        }
        each(i, &frame)?;
    }
    Ok(())
}

/// Reads frames `range` of `source` in order, in batches of `batch` frames (the last may be
/// shorter), calling `each(index of the first, frames)` on the calling thread while a second thread
/// reads the next batch: decoding overlaps the work on the frames. Two batches of reused frame
/// buffers are held, whatever the recording's length (no allocation per frame once they are
/// filled). The first error — of the reader, as in [`for_each_frame`], or of `each` — stops both and
/// is returned; a batch of 0 is read as 1.
pub fn for_each_batch<E: From<IoError>>(
    source: &mut dyn FrameSource,
    range: std::ops::Range<usize>,
    batch: usize,
    mut each: impl FnMut(usize, &[Frame]) -> Result<(), E>,
) -> Result<(), E> {
    use std::sync::mpsc::sync_channel;
    check_range(source, &range)?;
    if range.is_empty() {
        return Ok(());
    }
    let batch = batch.max(1);
    // Full batches go to the caller, emptied ones back to the reader: two buffers in all.
    let (full_tx, full_rx) = sync_channel::<Result<(usize, Vec<Frame>), IoError>>(1);
    let (empty_tx, empty_rx) = sync_channel::<Vec<Frame>>(2);
    for _ in 0..2 {
        empty_tx
            .send(Vec::with_capacity(batch))
            .expect("the channel holds two buffers");
    }
    // Everything is moved into the scope: when the caller's work fails, its receiver and its
    // sender of empty buffers are dropped at once, which stops a reader waiting on either.
    std::thread::scope(move |scope| {
        scope.spawn(move || {
            let mut read = || -> Result<(), IoError> {
                source.seek(range.start)?;
                let mut first = range.start;
                while first < range.end {
                    let last = (first + batch).min(range.end);
                    // The caller stopped (an error of its own): nothing more to read.
                    let Ok(mut frames) = empty_rx.recv() else {
                        return Ok(());
                    };
                    frames.resize_with(last - first, Frame::default);
                    for (i, frame) in (first..last).zip(frames.iter_mut()) {
                        if !source.read_frame(frame)? {
                            return Err(missing_frame(source.path(), i));
                        }
                    }
                    if full_tx.send(Ok((first, frames))).is_err() {
                        return Ok(());
                    }
                    first = last;
                }
                Ok(())
            };
            if let Err(e) = read() {
                // The caller may have stopped already; then the error has no one to go to.
                let _ = full_tx.send(Err(e));
            }
        });
        // Ends when the reader has sent its last batch (or its error) and dropped its sender.
        for got in full_rx.iter() {
            let (first, frames) = got?;
            each(first, &frames)?;
            // The reader may be done; a buffer it no longer needs is dropped here.
            let _ = empty_tx.send(frames);
        }
        Ok(())
    })
}

/// Frames `range` of `source`, in order, as owned frames for a writer ([`write::write_video`]); an
/// invalid range or a frame that cannot be read ends the iteration with its error.
pub fn frames_of(
    source: &mut dyn FrameSource,
    range: std::ops::Range<usize>,
) -> impl Iterator<Item = Result<Frame, IoError>> + '_ {
    let mut failed = match check_range(source, &range) {
        Err(e) => Some(e),
        Ok(()) => source.seek(range.start).err(),
    };
    let mut indices = range;
    let mut done = false;
    std::iter::from_fn(move || {
        if done {
            return None;
        }
        if let Some(e) = failed.take() {
            done = true;
            return Some(Err(e));
        }
        let i = indices.next()?;
        let mut frame = Frame::default();
        let r = match source.read_frame(&mut frame) {
            Ok(true) => Ok(frame),
            Ok(false) => Err(missing_frame(source.path(), i)),
            Err(e) => Err(e),
        };
        done = r.is_err();
        Some(r)
    })
}

pub(crate) fn format_error(path: &Path, detail: impl Into<String>) -> IoError {
    IoError::Format {
        path: path.to_path_buf(),
        detail: detail.into(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::path::PathBuf;

    /// `frames` frames of 3×2 pixels whose first pixel is the frame's index; it stops after
    /// `ends_after` of them (a recording shorter than its header says).
    #[derive(Debug)]
    struct Counting {
        meta: VideoMetadata,
        next: usize,
        ends_after: usize,
        path: PathBuf,
    }

    impl Counting {
        fn new(frames: usize, ends_after: usize) -> Self {
            Counting {
                meta: VideoMetadata::new(VideoFormat::Tiff, 3, 2, frames, 8),
                next: 0,
                ends_after,
                path: PathBuf::from("counting"),
            }
        }
    }

    impl FrameSource for Counting {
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
            if self.next >= self.ends_after.min(self.meta.frames) {
                return Ok(false);
            }
            let px = frame.reset_u8(3, 2);
            px.fill(0);
            px[0] = self.next as u8;
            self.next += 1;
            Ok(true)
        }
    }

    #[test]
    fn batches_cover_the_range_in_order() {
        for (range, batch) in [
            (0..10, 3),
            (4..9, 64),
            (2..3, 1),
            (0..12, 4),
            (5..5, 2),
            (0..4, 0),
        ] {
            let mut src = Counting::new(12, usize::MAX);
            let mut seen = Vec::new();
            for_each_batch(&mut src, range.clone(), batch, |first, frames| {
                assert!(!frames.is_empty() && frames.len() <= batch.max(1));
                for (k, f) in frames.iter().enumerate() {
                    seen.push((first + k, f.get(0, 0) as usize));
                }
                Ok::<(), IoError>(())
            })
            .unwrap();
            let expected: Vec<_> = range.clone().map(|i| (i, i)).collect();
            assert_eq!(seen, expected, "{range:?} in batches of {batch}");
        }
        let e = for_each_batch(&mut Counting::new(12, 12), 3..13, 4, |_, _| {
            Ok::<(), IoError>(())
        });
        assert!(e.unwrap_err().to_string().contains("3..13"));
    }

    #[test]
    fn the_first_error_of_either_side_stops_both() {
        // The recording ends early: the batches before the gap are handed over, then its error.
        let mut src = Counting::new(20, 7);
        let mut handed = Vec::new();
        let e = for_each_batch(&mut src, 0..20, 3, |first, frames| {
            handed.push((first, frames.len()));
            Ok::<(), IoError>(())
        })
        .unwrap_err();
        assert!(e.to_string().contains("frame 7 is missing"), "{e}");
        assert_eq!(handed, [(0, 3), (3, 3)]);
        // The caller fails on its second batch: that error comes back and the reader stops (the
        // call returns at all, and with the caller's error).
        let mut src = Counting::new(1000, usize::MAX);
        let mut calls = 0;
        let e = for_each_batch(&mut src, 0..1000, 2, |first, _| {
            calls += 1;
            if first == 2 {
                Err(format_error(Path::new("x"), "stop here"))
            } else {
                Ok(())
            }
        })
        .unwrap_err();
        assert!(e.to_string().contains("stop here"), "{e}");
        assert_eq!(calls, 2);
        // It read at most the two batches in flight beyond the failing one.
        assert!(src.next <= 10, "{}", src.next);
    }
}
