//! `vibrissa video`: what a recording is (`info`) and its frames as a NumPy array (`export`), for
//! every format `vibrissa_io::video::open_video` reads (MRAW, TIFF, images, `.seq`, FFmpeg videos).

use crate::args::{VideoArg, parse_frame_range};
use crate::output::{emit, num};
use crate::progress::Progress;
use serde_json::json;
use std::path::PathBuf;
use vibrissa_io::video::{self, BitSide, FpsSource, FrameSource};

/// Flags of `vibrissa video`.
#[derive(clap::Args)]
pub struct Args {
    #[command(subcommand)]
    command: VideoCommand,
}

#[derive(clap::Subcommand)]
enum VideoCommand {
    /// Size, frame count, bit depth, rate, exposure and pixel scale of a recording.
    Info(InfoArgs),
    /// Write frames A..B as a frames × height × width uint8/uint16 .npy array of the stored values.
    Export(ExportArgs),
}

#[derive(clap::Args)]
struct InfoArgs {
    #[command(flatten)]
    video: VideoArg,
    /// Print a JSON summary.
    #[arg(long)]
    json: bool,
}

#[derive(clap::Args)]
struct ExportArgs {
    #[command(flatten)]
    video: VideoArg,
    /// Frames to export, A..B (B excluded, counted from 0 = the first stored frame); A.. or ..B for
    /// open ends. Default: all.
    #[arg(long, value_name = "A..B")]
    frames: Option<String>,
    /// The output .npy file.
    #[arg(long)]
    out: PathBuf,
}

pub fn run(a: &Args) -> anyhow::Result<()> {
    match &a.command {
        VideoCommand::Info(a) => info(a),
        VideoCommand::Export(a) => export(a),
    }
}

fn info(a: &InfoArgs) -> anyhow::Result<()> {
    let src = a.video.open()?;
    let m = src.metadata();
    let side = match m.effective_bit_side {
        BitSide::Lower => "lower",
        BitSide::Higher => "higher",
    };
    let opt = |x: Option<f64>| x.map_or(serde_json::Value::Null, num);
    let fps_source = m.fps_source.map(|s| match s {
        FpsSource::File => "file",
        FpsSource::Given => "--fps",
    });
    let stamps = m.timestamps_s.as_deref().unwrap_or(&[]);
    let v = json!({
        "path": src.path().display().to_string(),
        "format": m.format.name(),
        "width": m.width,
        "height": m.height,
        "frames": m.frames,
        "bit_depth": m.bit_depth,
        "effective_bit_depth": m.effective_bit_depth,
        "effective_bit_side": side,
        "fps": opt(m.fps),
        "duration_s": opt(m.fps.map(|f| m.frames as f64 / f)),
        "start_frame": m.start_frame,
        "exposure_s": opt(m.exposure_s),
        "pixel_size_m": opt(m.pixel_size_m),
        "camera": m.camera,
        "color_type": m.color_type,
        "date": m.date,
        "comment": m.comment,
        "fps_source": fps_source,
        "frames_counted": m.frames_counted,
        "codec": m.codec,
        "first_timestamp_s": stamps.first().map(|&t| num(t)),
        "last_timestamp_s": stamps.last().map(|&t| num(t)),
        "notes": m.notes,
    });
    let or_none = |x: Option<String>| x.unwrap_or_else(|| "(none)".into());
    let text = format!(
        "file            {}\nformat          {}\nframes          {}\nsize            {} x {} pixels\n\
         bit depth       {} ({} effective, {side} side)\nframe rate      {}\nstart frame     {}\n\
         exposure        {}\npixel size      {}\ncamera          {}\n",
        src.path().display(),
        m.format.name(),
        m.frames,
        m.width,
        m.height,
        m.bit_depth,
        m.effective_bit_depth,
        or_none(m.fps.map(|f| format!(
            "{f} Hz ({})",
            match m.fps_source {
                Some(FpsSource::Given) => "from --fps",
                _ => "stored in the file",
            }
        ))),
        m.start_frame,
        or_none(m.exposure_s.map(|e| format!("{e:.6e} s"))),
        or_none(m.pixel_size_m.map(|p| format!("{p:.6e} m"))),
        or_none(m.camera.clone()),
    );
    let mut text = text;
    if m.frames_counted {
        text.push_str(
            "                (frames counted: the file's header or container gives none)\n",
        );
    }
    if let Some(c) = &m.codec {
        text.push_str(&format!("codec           {c}\n"));
    }
    if let Some(last) = stamps.last() {
        text.push_str(&format!(
            "time stamps     {} .. {} ({} frames, recorder's clock)\n",
            m.date.as_deref().unwrap_or("?"),
            vibrissa_io::video::seq::civil_time(*last),
            stamps.len()
        ));
    }
    emit(a.json, &v, &text)
}

fn export(a: &ExportArgs) -> anyhow::Result<()> {
    let mut src = a.video.open()?;
    let n = src.metadata().frames;
    let range = match &a.frames {
        Some(t) => parse_frame_range(t, n)?,
        None => 0..n,
    };
    let progress = Progress::new(
        "vibrissa video export",
        range.len() as u64,
        "frames",
        range.len() > crate::args::LONG_RUN_FRAMES,
    );
    let mut counted = Counted {
        src: src.as_mut(),
        progress: &progress,
    };
    let shape = video::export::export_npy(&mut counted, range.clone(), &a.out)?;
    progress.finish();
    let dtype = if src.metadata().bit_depth > 8 {
        "uint16"
    } else {
        "uint8"
    };
    if crate::progress::quiet() {
        return Ok(());
    }
    eprintln!(
        "wrote {} ({dtype}, {} x {} x {}: frames {}..{})",
        a.out.display(),
        shape[0],
        shape[1],
        shape[2],
        range.start,
        range.end
    );
    Ok(())
}

/// A recording whose frames read are counted by a progress report.
#[derive(Debug)]
struct Counted<'a> {
    src: &'a mut dyn FrameSource,
    progress: &'a Progress,
}

impl FrameSource for Counted<'_> {
    fn metadata(&self) -> &video::VideoMetadata {
        self.src.metadata()
    }
    fn path(&self) -> &std::path::Path {
        self.src.path()
    }
    fn seek(&mut self, index: usize) -> Result<(), vibrissa_io::IoError> {
        self.src.seek(index)
    }
    fn read_frame(
        &mut self,
        frame: &mut vibrissa::track::Frame,
    ) -> Result<bool, vibrissa_io::IoError> {
        let read = self.src.read_frame(frame)?;
        if read {
            self.progress.inc(1);
        }
        Ok(read)
    }
}
