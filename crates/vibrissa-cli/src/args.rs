//! Flag groups and value parsers that several commands share, and the one rule for naming the
//! files a command writes beside its output.

use crate::cli_error::usage;
use std::ops::Range;
use std::path::{Path, PathBuf};
use vibrissa::signal::filter::{Band, FilterSpec};
use vibrissa::track::{Roi, TrackedProfiles, WhiskingSettings};
use vibrissa_io::tracked::read_tracked;
use vibrissa_io::video::{self, FrameSource, OpenOptions};

/// A band `LOW:HIGH` of frequencies, each with an optional unit (`80:1000`, `80Hz:1kHz`).
pub fn band(s: &str) -> Result<(f64, f64), String> {
    let (lo, hi) = s
        .split_once(':')
        .ok_or_else(|| format!("'{s}' is not LOW:HIGH (Hz), e.g. 80:1000"))?;
    Ok((crate::units::frequency(lo)?, crate::units::frequency(hi)?))
}

/// The filter flags shared by `detect` and `spectrum`.
#[derive(clap::Args, Debug, Clone)]
pub struct FilterArgs {
    /// Pass band of the Butterworth band-pass, LOW:HIGH (Hz).
    #[arg(long, value_name = "LOW:HIGH", default_value = "80:1000", value_parser = band)]
    pub band: (f64, f64),
    /// Order of the Butterworth band-pass.
    #[arg(long, value_name = "N", default_value_t = 1)]
    pub order: usize,
    /// Filter forward and backward (zero phase) instead of causally.
    #[arg(long)]
    pub zero_phase: bool,
}

impl FilterArgs {
    /// The filter these flags describe (checked when it is designed).
    pub fn spec(&self) -> FilterSpec {
        FilterSpec {
            order: self.order,
            band: Band::Bandpass(self.band.0, self.band.1),
            zero_phase: self.zero_phase,
        }
    }
}

/// `--roi X0,Y0,X1,Y1` (whole pixels) of a `width` × `height` recording (`track`, `trace`).
pub(crate) fn roi(text: &str, width: usize, height: usize) -> anyhow::Result<Roi> {
    let v: [f64; 4] = numbers("roi", text)?;
    if v.iter().any(|x| *x < 0.0 || x.fract() != 0.0) {
        return Err(usage(format!(
            "invalid --roi '{text}': expected non-negative whole pixels"
        )));
    }
    let [x0, y0, x1, y1] = v.map(|x| x as usize);
    Ok(Roi::new(x0, y0, x1, y1, width, height)?)
}

/// N numbers separated by commas (a flag's value such as `--base 40,300`).
pub(crate) fn numbers<const N: usize>(flag: &str, text: &str) -> anyhow::Result<[f64; N]> {
    numbers_sep(flag, text, ',')
}

/// N finite numbers separated by `sep`; the error names the flag.
pub(crate) fn numbers_sep<const N: usize>(
    flag: &str,
    text: &str,
    sep: char,
) -> anyhow::Result<[f64; N]> {
    let parts: Vec<&str> = text.split(sep).map(str::trim).collect();
    let bad = || {
        usage(format!(
            "invalid --{flag} '{text}': expected {N} numbers separated by '{sep}'"
        ))
    };
    if parts.len() != N {
        return Err(bad());
    }
    let mut out = [0.0; N];
    for (o, p) in out.iter_mut().zip(parts) {
        *o = p
            .parse::<f64>()
            .ok()
            .filter(|v| v.is_finite())
            .ok_or_else(bad)?;
    }
    Ok(out)
}

/// The whisking correction's flags (on `track` and `torque`).
#[derive(clap::Args, Debug, Clone)]
pub struct WhiskingArgs {
    /// Whisking correction (§2.2): the tracked profiles (an NPZ of `vibrissa track`, same region,
    /// base and direction) of the slow twin recording, whose sine amplitude per s is the rigid motion.
    #[arg(long, value_name = "SLOW.npz", requires = "free_until")]
    pub whisking_reference: Option<PathBuf>,
    /// Whisking correction: the fast recording is in free air before this time (s; `40ms`); its sine
    /// fits there give the pulsation and phase per s.
    #[arg(long, value_name = "T", value_parser = crate::units::time, requires = "whisking_reference")]
    pub free_until: Option<f64>,
    /// Whisking correction: nominal whisking frequencies of the slow and fast recordings (Hz), each
    /// searched within ±30 %.
    #[arg(long, value_name = "SLOW,FAST", default_value = "0.5,15")]
    pub whisking_hz: String,
}

impl WhiskingArgs {
    /// The correction's settings and its slow reference, when `--whisking-reference` is given.
    pub fn load(&self) -> anyhow::Result<Option<(WhiskingSettings, TrackedProfiles)>> {
        let (Some(path), Some(free_until)) = (&self.whisking_reference, self.free_until) else {
            return Ok(None);
        };
        let [slow_hz, fast_hz] = numbers::<2>("whisking-hz", &self.whisking_hz)?;
        let slow = read_tracked(path)?;
        Ok(Some((
            WhiskingSettings {
                free_until_s: free_until,
                slow_hz,
                fast_hz,
            },
            slow,
        )))
    }
}

/// `dir/name.ext` → `dir/name-suffix.ext`: the name of a file written beside `path` (a second plot,
/// say), the same rule for every command.
pub fn sibling(path: &Path, suffix: &str) -> PathBuf {
    let stem = path.file_stem().unwrap_or_default().to_string_lossy();
    let name = match path.extension() {
        Some(e) => format!("{stem}-{suffix}.{}", e.to_string_lossy()),
        None => format!("{stem}-{suffix}"),
    };
    path.with_file_name(name)
}

/// The recording and how to open it, shared by the video commands, `track` and `trace`.
#[derive(clap::Args, Debug, Clone)]
pub struct VideoArg {
    /// A Photron header or frames (.cih, .cihx, .mraw), a multi-page TIFF, a Norpix StreamPix .seq,
    /// a folder of PNG/TIFF images, a pattern such as 'shots/frame*.png', or any video FFmpeg
    /// decodes (.mp4, .avi, .mov, .mkv, .mj2, …; needs ffmpeg and ffprobe on PATH, or
    /// VIBRISSA_FFMPEG / VIBRISSA_FFPROBE).
    #[arg(value_name = "VIDEO")]
    pub video: PathBuf,
    /// Frame rate (Hz, or with a unit: 25kHz, 25kfps): the rate of formats that store none (TIFF,
    /// images), and the true rate of a video or .seq whose stored one is a playback rate
    /// (high-speed recordings are often stored at 30 fps). A Photron header's rate is the camera's:
    /// a different --fps is refused.
    #[arg(long, value_parser = crate::units::frequency)]
    pub fps: Option<f64>,
}

impl VideoArg {
    /// Opens the recording; what the reader noticed (extra frame slots, identical time stamps, a
    /// colour stream read as grey) is printed on stderr, one `note:` line each.
    pub fn open(&self) -> anyhow::Result<Box<dyn FrameSource>> {
        let src = video::open_video(&self.video, &OpenOptions { fps: self.fps })?;
        for n in &src.metadata().notes {
            eprintln!("note: {}: {n}", self.video.display());
        }
        Ok(src)
    }
}

/// Checks, before any work, that each output's folder exists, so that a command writing several
/// files does not leave the first behind when the last cannot be written (and fails at once
/// rather than after a long computation). The error names the path.
pub fn check_outputs(paths: &[Option<&Path>]) -> anyhow::Result<()> {
    for p in paths.iter().flatten() {
        let parent = match p.parent() {
            Some(d) if !d.as_os_str().is_empty() => d,
            _ => Path::new("."),
        };
        if !parent.is_dir() {
            return Err(anyhow::Error::new(vibrissa_io::IoError::Os {
                path: p.to_path_buf(),
                source: std::io::Error::new(
                    std::io::ErrorKind::NotFound,
                    format!("its folder {} does not exist", parent.display()),
                ),
            }));
        }
        if p.is_dir() {
            return Err(usage(format!("{}: is a folder, not a file", p.display())));
        }
    }
    Ok(())
}

/// The widest window in pixels a flag takes (`--smooth`, `--half-window`): wider than any frame.
pub const MAX_WINDOW_PX: usize = 100_000;

/// Checks a window in pixels, `--flag N`: at most [`MAX_WINDOW_PX`].
pub fn check_window(flag: &str, n: usize) -> anyhow::Result<()> {
    if n > MAX_WINDOW_PX {
        return Err(usage(format!(
            "invalid --{flag} {n}: must be in 0..={MAX_WINDOW_PX} pixels"
        )));
    }
    Ok(())
}

/// Parses `A..B`, `A..`, `..B` or `A` (one frame) against a recording of `n` frames.
pub fn parse_frame_range(text: &str, n: usize) -> anyhow::Result<Range<usize>> {
    let bad = || {
        usage(format!(
            "invalid --frames '{text}': must be A..B with 0 <= A < B <= {n} (B excluded), A.. or ..B"
        ))
    };
    let parse = |s: &str, default: usize| -> anyhow::Result<usize> {
        let s = s.trim();
        if s.is_empty() {
            Ok(default)
        } else {
            s.parse().map_err(|_| bad())
        }
    };
    let r = match text.split_once("..") {
        Some((a, b)) => parse(a, 0)?..parse(b, n)?,
        None => {
            let a = parse(text, usize::MAX)?;
            a..a.saturating_add(1)
        }
    };
    if r.start >= r.end || r.end > n {
        return Err(bad());
    }
    Ok(r)
}

/// Frames read and processed at once: memory holds two batches of this many frames (one processed,
/// the next being read), whatever the recording's length.
pub const FRAME_BATCH: usize = video::FRAME_BATCH;

/// Frame ranges longer than this have their progress shown (shorter ones end too soon to need it).
pub const LONG_RUN_FRAMES: usize = 4 * FRAME_BATCH;

/// Reads frames `range` of `src` in batches of [`FRAME_BATCH`] and hands each batch to
/// `batch(first_index, frames)` (which may process it in parallel). The frames of long recordings
/// are counted on stderr as `what` ("vibrissa track"): a bar on a terminal, plain lines elsewhere
/// ([`crate::progress`]). The first error of `batch` stops the reading and is returned.
pub fn for_each_batch(
    what: &str,
    src: &mut dyn FrameSource,
    range: Range<usize>,
    mut batch: impl FnMut(usize, &[vibrissa::track::Frame]) -> anyhow::Result<()>,
) -> anyhow::Result<()> {
    let bar = crate::progress::Progress::new(
        what,
        range.len() as u64,
        "frames",
        range.len() > LONG_RUN_FRAMES,
    );
    // The next batch is decoded on a second thread while this one is processed.
    video::for_each_batch(src, range, FRAME_BATCH, |first, frames| {
        batch(first, frames)?;
        bar.inc(frames.len() as u64);
        anyhow::Ok(())
    })?;
    bar.finish();
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn frame_ranges() {
        assert_eq!(parse_frame_range("2..5", 10).unwrap(), 2..5);
        assert_eq!(parse_frame_range("..3", 10).unwrap(), 0..3);
        assert_eq!(parse_frame_range("7..", 10).unwrap(), 7..10);
        assert_eq!(parse_frame_range("4", 10).unwrap(), 4..5);
        for bad in ["5..2", "0..11", "a..b", "3..3", "10", ""] {
            assert!(parse_frame_range(bad, 10).is_err(), "{bad}");
        }
    }
}
