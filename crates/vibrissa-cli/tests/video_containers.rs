//! `vibrissa video info|export`, `render` and `track` on the containers beyond Photron and TIFF:
//! Norpix `.seq` (the real StreamPix files, and rendered ones) and videos through FFmpeg (the real
//! MPEG-4 recordings, rendered lossless FFV1), the `--fps` override, and the exit status 2 with an
//! installation hint when FFmpeg is missing. Tests that need FFmpeg say "skipped: ffmpeg not found"
//! and pass without it.

mod common;

use common::{Run, have_ffmpeg, shared_testdata, temp_dir, vibrissa};
use std::path::Path;
use std::process::Command;

/// Runs `vibrissa ARGS` with the environment variables `env` set.
fn vibrissa_env(args: &[&str], env: &[(&str, &str)]) -> Run {
    let out = Command::new(env!("CARGO_BIN_EXE_vibrissa"))
        .args(args)
        .envs(env.iter().copied())
        .env("RUST_BACKTRACE", "0")
        .output()
        .expect("run the vibrissa binary");
    Run {
        code: out.status.code().unwrap_or(-1),
        stdout: String::from_utf8_lossy(&out.stdout).into_owned(),
        stderr: String::from_utf8_lossy(&out.stderr).into_owned(),
    }
}

fn p(x: &Path) -> String {
    x.to_str().unwrap().to_string()
}

#[test]
fn video_info_on_real_seq_files_follows_the_header_and_notes_the_traps() {
    let test = "video_info_on_real_seq_files_follows_the_header_and_notes_the_traps";
    let Some(dir) = shared_testdata("norpix", test) else {
        return;
    };
    // README: de_test.seq, 64 × 64, 16 bits (12 real), AllocatedFrames 10 of 15 slots, 30 fps,
    // identical time stamps.
    let r = vibrissa(&["video", "info", &p(&dir.join("de_test.seq")), "--json"]);
    assert!(
        r.stderr.contains("note:") && r.stderr.contains("extra slots"),
        "{}",
        r.stderr
    );
    let v = r.json();
    assert_eq!(v["format"], "seq");
    assert_eq!(
        (v["width"].as_u64(), v["height"].as_u64()),
        (Some(64), Some(64))
    );
    assert_eq!(v["frames"], 10);
    assert_eq!(
        (v["bit_depth"].as_u64(), v["effective_bit_depth"].as_u64()),
        (Some(16), Some(12))
    );
    assert_eq!(v["fps"], 30.0);
    assert_eq!(v["fps_source"], "file");
    assert!(
        v["notes"].to_string().contains("identical"),
        "{}",
        v["notes"]
    );
    // --fps overrides StreamPix's suggested rate.
    let v = vibrissa(&[
        "video",
        "info",
        &p(&dir.join("de_test.seq")),
        "--fps",
        "25kHz",
        "--json",
    ])
    .json();
    assert_eq!(v["fps"], 25000.0);
    assert_eq!(v["fps_source"], "--fps");
    assert!((v["duration_s"].as_f64().unwrap() - 10.0 / 25000.0).abs() < 1e-12);
    // The text form.
    let r = vibrissa(&["video", "info", &p(&dir.join("pims_sample_norpix6.seq"))]).ok();
    assert!(r.stdout.contains("36 x 32 pixels"), "{}", r.stdout);
    assert!(
        r.stdout.contains("10 Hz (stored in the file)"),
        "{}",
        r.stdout
    );
    assert!(
        r.stdout.contains("time stamps     2015-07-01"),
        "{}",
        r.stdout
    );
    // Export: frames × height × width uint16, the stored values (≤ 4095 for 12 real bits).
    let out = temp_dir();
    let npy = out.path().join("f.npy");
    vibrissa(&[
        "video",
        "export",
        &p(&dir.join("de_celeritas_256x128_top.seq")),
        "--frames",
        "1..4",
        "--out",
        &p(&npy),
    ])
    .ok();
    let a: ndarray::ArrayD<u16> = ndarray_npy::read_npy(&npy).unwrap();
    assert_eq!(a.shape(), &[3, 128, 256]);
    assert!(a.iter().all(|&v| v <= 4095));
    // Frame 1's first pixel, decoded by hand: slot 1 starts at 8192 + 73728 (TrueImageSize).
    let b = std::fs::read(dir.join("de_celeritas_256x128_top.seq")).unwrap();
    let at = 8192 + 73728;
    assert_eq!(a[[0, 0, 0]], u16::from_le_bytes([b[at], b[at + 1]]));
    let last = at + 2 * (127 * 256 + 255);
    assert_eq!(a[[0, 127, 255]], u16::from_le_bytes([b[last], b[last + 1]]));
}

#[test]
fn video_info_on_real_mp4_and_the_fps_override() {
    let test = "video_info_on_real_mp4_and_the_fps_override";
    let Some(dir) = shared_testdata("whiskiwrap", test) else {
        return;
    };
    if !have_ffmpeg(test) {
        return;
    }
    let mp4 = p(&dir.join("test_video2.mp4"));
    // README: 320 × 240, 1800 frames at the stored 30 fps.
    let v = vibrissa(&["video", "info", &mp4, "--json"]).json();
    assert_eq!(v["format"], "ffmpeg");
    assert_eq!(
        (v["width"].as_u64(), v["height"].as_u64()),
        (Some(320), Some(240))
    );
    assert_eq!(v["frames"], 1800);
    assert_eq!(v["fps"], 30.0);
    assert_eq!(v["duration_s"], 60.0);
    assert_eq!(v["frames_counted"], false);
    assert!(
        v["codec"].as_str().unwrap().starts_with("mpeg4, yuv420p"),
        "{}",
        v["codec"]
    );
    // The true rate of a high-speed camera replaces the container's 30 fps.
    let v = vibrissa(&["video", "info", &mp4, "--fps", "500", "--json"]).json();
    assert_eq!(v["fps"], 500.0);
    assert_eq!(v["fps_source"], "--fps");
    assert!((v["duration_s"].as_f64().unwrap() - 3.6).abs() < 1e-12);
    let r = vibrissa(&["video", "info", &mp4, "--fps", "0"]);
    assert!(r.usage_error().contains("fps"));
    // Export of frames 10..12: 2 × 240 × 320 uint8.
    let out = temp_dir();
    let npy = out.path().join("f.npy");
    vibrissa(&[
        "video",
        "export",
        &mp4,
        "--frames",
        "10..12",
        "--out",
        &p(&npy),
    ])
    .ok();
    let a: ndarray::ArrayD<u8> = ndarray_npy::read_npy(&npy).unwrap();
    assert_eq!(a.shape(), &[2, 240, 320]);
}

#[test]
fn video_missing_ffmpeg_exits_2_and_says_how_to_install_it() {
    let dir = temp_dir();
    let mp4 = dir.path().join("clip.mp4");
    std::fs::write(&mp4, b"\0\0\0\x18ftypmp42 not a real video").unwrap();
    let env = [
        ("VIBRISSA_FFMPEG", "/nonexistent/ffmpeg"),
        ("VIBRISSA_FFPROBE", "/nonexistent/ffprobe"),
    ];
    let err = vibrissa_env(&["video", "info", &p(&mp4)], &env).usage_error();
    assert!(err.contains("apt-get install ffmpeg"), "{err}");
    assert!(err.contains("https://ffmpeg.org"), "{err}");
    assert!(err.contains("VIBRISSA_FFMPEG"), "{err}");
    assert!(!err.contains("stack backtrace"), "{err}");
    let npz = p(&dir.path().join("t.npz"));
    let track = [
        "track",
        &p(&mp4),
        "--base",
        "1,1",
        "--direction",
        "+x",
        "--roi",
        "1,0,4,4",
        "--out",
        &npz,
    ];
    let err = vibrissa_env(&track, &env).usage_error();
    assert!(err.contains("apt-get install ffmpeg"), "{err}");
    // The native formats need no FFmpeg: render a .seq and read it with FFmpeg "missing".
    let seq = p(&dir.path().join("r.seq"));
    let r = render(&seq, &env);
    assert_eq!(r.code, 0, "{}", r.stderr);
    let v: serde_json::Value = serde_json::from_str(&r.stdout).unwrap();
    assert_eq!(v["frames"], 7);
    let info = vibrissa_env(&["video", "info", &seq, "--json"], &env);
    assert_eq!(info.code, 0, "{}", info.stderr);
    let v: serde_json::Value = serde_json::from_str(&info.stdout).unwrap();
    assert_eq!(
        (v["format"].as_str(), v["frames"].as_u64()),
        (Some("seq"), Some(7))
    );
    // Writing FFV1 without FFmpeg: exit 2, the same hint, no file left.
    let avi = dir.path().join("r.avi");
    let r = render(&p(&avi), &env);
    assert_eq!(r.code, 2, "{}", r.stderr);
    assert!(r.stderr.contains("apt-get install ffmpeg"), "{}", r.stderr);
    assert!(!avi.exists());
}

/// `vibrissa render` of a quasi-static push (7 frames of 1 kHz, no noise) into `out`.
fn render(out: &str, env: &[(&str, &str)]) -> Run {
    vibrissa_env(
        &[
            "render",
            "--whisker",
            "artificial",
            "--quasi-static",
            "--contact",
            "0.6",
            "--velocity",
            "0.5",
            "--duration",
            "5ms",
            "--before",
            "1",
            "--fps",
            "1kHz",
            "--full-well",
            "0",
            "--read-noise",
            "0",
            "--out",
            out,
            "--json",
        ],
        env,
    )
}

#[test]
fn render_writes_seq_and_ffv1_that_track_reads_like_mraw() {
    let dir = temp_dir();
    let mut outs = vec!["r.cih", "r.seq"];
    if have_ffmpeg("render_writes_seq_and_ffv1_that_track_reads_like_mraw (FFV1 part)") {
        outs.extend(["r.avi", "r.mkv", "r.mov"]);
    }
    let mut curvatures: Vec<(String, Vec<f64>)> = Vec::new();
    for name in outs {
        let out = p(&dir.path().join(name));
        let r = render(&out, &[]);
        assert_eq!(r.code, 0, "{name}: {}", r.stderr);
        let v: serde_json::Value = serde_json::from_str(&r.stdout).unwrap();
        assert_eq!(v["frames"], 7, "{name}");
        let (bx, h) = (
            v["base"][0].as_f64().unwrap(),
            v["height"].as_u64().unwrap(),
        );
        let base = format!("{bx},{}", v["base"][1]);
        // Tracked over 90 % of the arc to the contact (at s = 0.6: 40 % of L), at 60 µm/px.
        let arc_px = vibrissa::Whisker::artificial().length() * 0.4 / 60e-6;
        let roi = format!("{},0,{},{h}", bx as u64, (bx + 0.9 * arc_px) as u64);
        let info = vibrissa(&["video", "info", &out, "--json"]).json();
        assert_eq!(info["frames"], 7, "{name}");
        assert_eq!(info["width"], v["width"], "{name}");
        assert_eq!(info["fps"], 1000.0, "{name}");
        let npz = dir.path().join(format!("{name}.npz"));
        vibrissa(&[
            "track",
            &out,
            "--base",
            &base,
            "--direction",
            "+x",
            "--roi",
            &roi,
            "--half-window",
            "27",
            "--whisker",
            "artificial",
            "--pixel-size",
            "60um",
            "--out",
            &p(&npz),
            "--json",
        ])
        .ok();
        let mut z = ndarray_npy::NpzReader::new(std::fs::File::open(&npz).unwrap()).unwrap();
        let c: ndarray::Array1<f64> = z.by_name("curvature_per_m").unwrap();
        let t: ndarray::Array1<f64> = z.by_name("time_s").unwrap();
        assert!((t[6] - t[0] - 6e-3).abs() < 1e-12, "{name}: {t}");
        curvatures.push((name.to_string(), c.to_vec()));
    }
    // Lossless containers: the very same frames, so the very same profiles.
    let (_, reference) = &curvatures[0];
    assert!(reference.iter().any(|c| c.abs() > 0.1), "{reference:?}");
    for (name, c) in &curvatures[1..] {
        assert_eq!(c, reference, "{name} tracked differently from the MRAW");
    }
    // Formats that cannot hold the recording are refused before rendering.
    let err = vibrissa(&[
        "render",
        "--whisker",
        "artificial",
        "--quasi-static",
        "--contact",
        "0.6",
        "--velocity",
        "0.5",
        "--out",
        &p(&dir.path().join("x.mp4")),
    ])
    .usage_error();
    assert!(err.contains(".seq") && err.contains(".avi"), "{err}");
    let err = vibrissa(&[
        "render",
        "--whisker",
        "artificial",
        "--quasi-static",
        "--contact",
        "0.6",
        "--velocity",
        "0.5",
        "--bit-depth",
        "12",
        "--out",
        &p(&dir.path().join("x.seq")),
    ])
    .usage_error();
    assert!(err.contains("12"), "{err}");
}
