//! Grey frames streamed out of FFmpeg: `ffmpeg -i file:PATH -map 0:v:0 -fps_mode passthrough
//! -f rawvideo -pix_fmt gray pipe:1` (or `gray16le`-layout words for deeper streams, see
//! [`Probe::grey_format`]), read one frame at a time from the pipe. Every decoded frame comes out
//! once, in order (passthrough: no frame repeated or dropped to make a constant rate). Colour streams
//! are converted by FFmpeg (the luma of a YUV stream).
//!
//! Seeking to frame K restarts the decoder with `-vf select=gte(n\,K)`: exact for any container,
//! at the cost of decoding the frames before K. The child process is killed and reaped when the
//! reader is dropped or restarted: no zombie, no decoder left running.

use super::probe::{Probe, probe};
use super::{Programs, file_url, last_words, passthrough_args, spawn_error};
use crate::error::IoError;
use crate::video::{Frame, FrameSource, VideoFormat, VideoMetadata, format_error};
use std::io::Read;
use std::path::{Path, PathBuf};
use std::process::{Child, ChildStdout, Stdio};
use std::thread::JoinHandle;

/// Error output kept from a decoder (its end: the last messages say what failed).
const STDERR_KEPT: usize = 16 * 1024;

/// A video read through FFmpeg, frame by frame.
#[derive(Debug)]
pub struct FfmpegReader {
    pub(crate) meta: VideoMetadata,
    path: PathBuf,
    programs: Programs,
    pix_fmt: &'static str,
    passthrough: [&'static str; 2],
    decoder: Option<Decoder>,
    next: usize,
    bytes: Vec<u8>,
}

/// A running `ffmpeg` writing raw frames into a pipe.
#[derive(Debug)]
struct Decoder {
    child: Child,
    stdout: ChildStdout,
    stderr: Option<JoinHandle<Vec<u8>>>,
    /// Index of the next frame the pipe delivers.
    position: usize,
}

impl Drop for Decoder {
    fn drop(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
        if let Some(h) = self.stderr.take() {
            let _ = h.join();
        }
    }
}

impl Decoder {
    /// Waits for the decoder to exit; returns whether it succeeded and its last error messages.
    fn finish(&mut self) -> (bool, String) {
        let ok = self.child.wait().is_ok_and(|s| s.success());
        let err = self
            .stderr
            .take()
            .and_then(|h| h.join().ok())
            .unwrap_or_default();
        (ok, last_words(&err))
    }
}

/// Reads into `buf` until it is full or the pipe ends; returns the bytes read.
fn fill(r: &mut impl Read, buf: &mut [u8]) -> std::io::Result<usize> {
    let mut got = 0;
    while got < buf.len() {
        match r.read(&mut buf[got..]) {
            Ok(0) => break,
            Ok(n) => got += n,
            Err(e) if e.kind() == std::io::ErrorKind::Interrupted => {}
            Err(e) => return Err(e),
        }
    }
    Ok(got)
}

impl FfmpegReader {
    /// Opens `path` with the programs of [`Programs::locate`].
    pub fn open(path: &Path) -> Result<Self, IoError> {
        Self::open_with(path, Programs::locate())
    }

    /// Opens `path` with the given programs: probes it (and counts its frames by decoding when the
    /// container does not give them); decoding starts at the first [`FrameSource::read_frame`].
    pub fn open_with(path: &Path, programs: Programs) -> Result<Self, IoError> {
        let (p, counted) = probe(&programs, path)?;
        // `ffmpeg` itself must run too (ffprobe may be found without it); its version picks the
        // passthrough option.
        let version = Programs::command(&programs.ffmpeg)
            .arg("-version")
            .stdin(Stdio::null())
            .output()
            .map_err(|e| spawn_error(path, &programs.ffmpeg, e))?;
        let first_line = String::from_utf8_lossy(&version.stdout)
            .lines()
            .next()
            .unwrap_or("")
            .to_string();
        let passthrough = passthrough_args(super::parse_version(&first_line));
        let meta = metadata(&p, counted);
        let (pix_fmt, _, _) = p.grey_format();
        Ok(FfmpegReader {
            meta,
            path: path.to_path_buf(),
            programs,
            pix_fmt,
            passthrough,
            decoder: None,
            next: 0,
            bytes: Vec::new(),
        })
    }

    /// The process id of the running decoder, if one is running (it starts at the first read and
    /// ends when the reader is dropped).
    pub fn decoder_pid(&self) -> Option<u32> {
        self.decoder.as_ref().map(|d| d.child.id())
    }

    /// Starts a decoder whose first frame out is frame `first`.
    fn start(&self, first: usize) -> Result<Decoder, IoError> {
        let mut cmd = self.programs.ffmpeg_command();
        cmd.arg("-i")
            .arg(file_url(&self.path))
            .args(["-map", "0:v:0", "-an", "-sn", "-dn"]);
        if first > 0 {
            cmd.arg("-vf").arg(format!("select=gte(n\\,{first})"));
        }
        cmd.args(self.passthrough)
            .args(["-f", "rawvideo", "-pix_fmt", self.pix_fmt, "pipe:1"])
            .stdin(Stdio::null())
            .stdout(Stdio::piped())
            .stderr(Stdio::piped());
        let mut child = cmd
            .spawn()
            .map_err(|e| spawn_error(&self.path, &self.programs.ffmpeg, e))?;
        let stdout = child.stdout.take().expect("stdout is piped");
        let mut stderr = child.stderr.take().expect("stderr is piped");
        let drain = std::thread::spawn(move || {
            // Drained to its end so that FFmpeg never blocks on a full error pipe; the end is kept.
            let mut kept = Vec::new();
            let mut buf = [0u8; 4096];
            while let Ok(n) = stderr.read(&mut buf) {
                if n == 0 {
                    break;
                }
                kept.extend_from_slice(&buf[..n]);
                if kept.len() > 2 * STDERR_KEPT {
                    kept.drain(..kept.len() - STDERR_KEPT);
                }
            }
            kept
        });
        Ok(Decoder {
            child,
            stdout,
            stderr: Some(drain),
            position: first,
        })
    }
}

/// The metadata of a probed stream.
fn metadata(p: &Probe, counted: bool) -> VideoMetadata {
    let (pix_fmt, bits, effective) = p.grey_format();
    let mut m = VideoMetadata::new(
        VideoFormat::Ffmpeg,
        p.width,
        p.height,
        p.frames.unwrap_or(0),
        bits,
    );
    m.effective_bit_depth = effective;
    m.fps = p.fps;
    m.frames_counted = counted;
    m.codec = Some(format!("{}, {} in {}", p.codec, p.pix_fmt, p.container));
    m.comment = p.comment.clone();
    if !p.pix_fmt.starts_with("gray") {
        m.notes.push(format!(
            "the {} stream is read as {bits}-bit grey (FFmpeg's conversion to {pix_fmt}: the \
             luma of a YUV stream, a weighted sum of an RGB one)",
            p.pix_fmt
        ));
        m.color_type = Some(p.pix_fmt.clone());
    }
    m
}

impl FrameSource for FfmpegReader {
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
        let (w, h, frames) = (self.meta.width, self.meta.height, self.meta.frames);
        if self.next >= frames {
            return Ok(false);
        }
        if self.decoder.as_ref().map(|d| d.position) != Some(self.next) {
            // Stop the old decoder before starting the new one.
            self.decoder = None;
            self.decoder = Some(self.start(self.next)?);
        }
        let wide = self.meta.bit_depth > 8;
        let d = self.decoder.as_mut().expect("started above");
        let got = if wide {
            self.bytes.resize(2 * w * h, 0);
            fill(&mut d.stdout, &mut self.bytes)
        } else {
            fill(&mut d.stdout, frame.reset_u8(w, h))
        }
        .map_err(|e| IoError::os(&self.path, e))?;
        let want = if wide { 2 * w * h } else { w * h };
        if got < want {
            let (ok, why) = d.finish();
            self.decoder = None;
            let i = self.next;
            return Err(format_error(
                &self.path,
                match (ok, got) {
                    (false, _) => format!("FFmpeg failed at frame {i}: {why}"),
                    (true, 0) => format!(
                        "FFmpeg decoded {i} frames, but the {} says {frames} (a damaged or \
                         truncated file?)",
                        if self.meta.frames_counted {
                            "count"
                        } else {
                            "container"
                        }
                    ),
                    (true, _) => {
                        format!("FFmpeg's frame {i} is incomplete ({got} of {want} bytes)")
                    }
                },
            ));
        }
        if wide {
            let out = frame.reset_u16(w, h);
            for (o, b) in out.iter_mut().zip(self.bytes.chunks_exact(2)) {
                *o = u16::from_le_bytes([b[0], b[1]]);
            }
        }
        d.position += 1;
        self.next += 1;
        Ok(true)
    }
}
