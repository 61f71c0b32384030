//! Memory bounded by the work, not the file (issue 14, part 6): `vibrissa track` on a 32 GiB
//! Photron recording (a sparse file made by the test, with a valid `.cih` header) reads its frames
//! in batches, so that its peak resident memory stays far below the file's size; and a header that
//! claims more frames than the file holds is refused before any frame is read.

mod common;

use common::temp_dir;
use std::path::Path;
use std::process::{Command, Stdio};

const WIDTH: usize = 1024;
const HEIGHT: usize = 1024;
/// 32 GiB of 8-bit frames.
const FRAMES: usize = 32 * 1024;

/// Writes `NAME.cih` claiming `frames` frames and a sparse `NAME.mraw` of `stored` frames.
fn recording(dir: &Path, frames: usize, stored: usize) -> std::path::PathBuf {
    let cih = dir.join("rec.cih");
    std::fs::write(
        &cih,
        format!(
            "#Camera Information Header\nRecord Rate(fps) : 10000\nImage Width : {WIDTH}\n\
             Image Height : {HEIGHT}\nTotal Frame : {frames}\nColor Type : Mono\nColor Bit : 8\n\
             File Format : MRaw\nEffectiveBit Depth : 8\nEffectiveBit Side : Lower\n"
        ),
    )
    .unwrap();
    let mraw = std::fs::File::create(dir.join("rec.mraw")).unwrap();
    // A hole: no block is written, the file reads as zeros.
    mraw.set_len((WIDTH * HEIGHT * stored) as u64).unwrap();
    cih
}

/// Runs `vibrissa ARGS` in `dir` and returns its exit status, stderr and peak resident memory
/// (bytes): VmHWM of /proc/PID/status, polled until the process ends (VmHWM only grows, so the
/// last value read is the peak up to then; what is missed is the last poll interval).
fn run_measured(dir: &Path, args: &[&str]) -> (i32, String, u64) {
    let mut child = Command::new(env!("CARGO_BIN_EXE_vibrissa"))
        .current_dir(dir)
        .args(args)
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let status = format!("/proc/{}/status", child.id());
    let mut peak_kib = 0u64;
    loop {
        if let Ok(text) = std::fs::read_to_string(&status)
            && let Some(line) = text.lines().find(|l| l.starts_with("VmHWM:"))
        {
            let kib: u64 = line.split_whitespace().nth(1).unwrap().parse().unwrap();
            peak_kib = peak_kib.max(kib);
        }
        if child.try_wait().unwrap().is_some() {
            break;
        }
        std::thread::sleep(std::time::Duration::from_millis(2));
    }
    let out = child.wait_with_output().unwrap();
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stderr).into_owned(),
        peak_kib * 1024,
    )
}

#[test]
fn tracking_a_32_gib_recording_holds_a_batch_of_frames_not_the_file() {
    if !Path::new("/proc/self/status").exists() {
        eprintln!("skipped: no /proc to read the child's peak memory from");
        return;
    }
    let dir = temp_dir();
    recording(dir.path(), FRAMES, FRAMES);
    let size = std::fs::metadata(dir.path().join("rec.mraw"))
        .unwrap()
        .len();
    assert_eq!(size, 32 << 30);
    let frames = 128;
    let track = |range: &str| {
        run_measured(
            dir.path(),
            &[
                "track",
                "rec.cih",
                "--base",
                "0,512",
                "--direction",
                "+x",
                "--roi",
                "0,0,1024,1024",
                "--polarity",
                "bright",
                "--frames",
                range,
                "--out",
                "p.npz",
            ],
        )
    };
    let (code, stderr, peak) = track(&format!("0..{frames}"));
    assert_eq!(code, 0, "{stderr}");
    // What the work needs: a batch of FRAME_BATCH = 64 frames of 1 MiB as read, the same as the
    // tracker's copies, and the tracked profiles (frames × lines × a few f64 arrays), plus the
    // program itself: well under 512 MiB, whereas the file is 32 GiB.
    assert!(peak < 512 << 20, "peak resident memory {} MiB", peak >> 20);
    // Four times the frames, further into the file: the batch is the same, so the peak grows by
    // the output only (384 more frames × 1024 lines × 8 B × a few arrays ≪ 64 MiB).
    let (code, stderr, peak_more) = track(&format!("{}..{}", FRAMES - 4 * frames, FRAMES));
    assert_eq!(code, 0, "{stderr}");
    assert!(
        peak_more < peak + (64 << 20),
        "peak {} MiB for {frames} frames, {} MiB for 4×",
        peak >> 20,
        peak_more >> 20
    );
    eprintln!(
        "track of a {} GiB recording: peak resident memory {} MiB ({frames} frames), {} MiB ({} frames)",
        size >> 30,
        peak >> 20,
        peak_more >> 20,
        4 * frames
    );
}

#[test]
fn a_header_claiming_more_frames_than_the_file_holds_is_refused_before_reading() {
    let dir = temp_dir();
    recording(dir.path(), FRAMES + 1, FRAMES);
    let (code, stderr, _) = run_measured(
        dir.path(),
        &[
            "track",
            "rec.cih",
            "--base",
            "0,512",
            "--direction",
            "+x",
            "--roi",
            "0,0,1024,1024",
            "--polarity",
            "bright",
            "--out",
            "p.npz",
        ],
    );
    assert_eq!(code, 2, "{stderr}");
    assert!(
        stderr.contains(&format!("{} frames", FRAMES + 1)) && stderr.contains("truncated"),
        "{stderr}"
    );
    assert!(!stderr.contains("panicked"));
    assert!(!dir.path().join("p.npz").exists());
    // The same for a header claiming fewer (a file with frames the header does not describe).
    recording(dir.path(), FRAMES - 1, FRAMES);
    let (code, stderr, _) = run_measured(dir.path(), &["video", "info", "rec.cih"]);
    assert_eq!(code, 2, "{stderr}");
}
