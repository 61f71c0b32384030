//! `vibrissa video info|export` run as a user would, on the real Photron recordings and on broken
//! files: values from the headers, pixels decoded by hand from the raw bytes, exit status 2 with a
//! clear message for bad input.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};
use vibrissa_io::video::{Frame, VideoFormat, VideoMetadata, mraw};

const PHOTRON: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/../../../shared/testdata/photron/"
);

fn photron(name: &str) -> PathBuf {
    let dir = Path::new(PHOTRON);
    assert!(
        dir.is_dir(),
        "the Photron test recordings are missing: expected the folder {} (shared/testdata/photron \
         beside the project)",
        dir.display()
    );
    dir.join(name)
}

fn temp_dir(test: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("vibrissa-cli-video-{test}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn vibrissa(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_vibrissa"))
        .args(args)
        .output()
        .expect("run vibrissa")
}

fn json(out: &Output) -> serde_json::Value {
    assert!(
        out.status.success(),
        "failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).expect("JSON on stdout")
}

/// Runs a command that must fail on bad input: exit status 2, one line naming the problem.
fn refused(args: &[&str], needle: &str) {
    let out = vibrissa(args);
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{args:?}: {err}");
    assert!(
        err.contains(needle),
        "{args:?}: expected '{needle}' in: {err}"
    );
    assert!(!err.contains("panicked"), "{err}");
}

#[test]
fn video_info_json_of_the_real_recordings() {
    let beam = photron("beam.cihx");
    let v = json(&vibrissa(&[
        "video",
        "info",
        beam.to_str().unwrap(),
        "--json",
    ]));
    assert_eq!(v["width"], 1024);
    assert_eq!(v["height"], 80);
    assert_eq!(v["frames"], 4);
    assert_eq!(v["bit_depth"], 16);
    assert_eq!(v["effective_bit_depth"], 12);
    assert_eq!(v["fps"], 50000.0);
    assert_eq!(v["exposure_s"], 5e-6);
    assert_eq!(v["format"], "mraw");
    let ball = photron("ball_12bit.cihx");
    let v = json(&vibrissa(&[
        "video",
        "info",
        ball.to_str().unwrap(),
        "--json",
    ]));
    assert_eq!(
        (&v["width"], &v["height"], &v["frames"], &v["bit_depth"]),
        (&384.into(), &384.into(), &15.into(), &12.into())
    );
    assert_eq!(v["fps"], 30000.0);
    assert_eq!(v["start_frame"], 52);
    // The text form names the same numbers.
    let out = vibrissa(&["video", "info", ball.to_str().unwrap()]);
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(
        text.contains("384 x 384") && text.contains("30000 Hz"),
        "{text}"
    );
}

#[test]
fn video_export_holds_the_stored_values() {
    let dir = temp_dir("export");
    let out = dir.join("frames.npy");
    let ball = photron("ball_12bit.cihx");
    let o = vibrissa(&[
        "video",
        "export",
        ball.to_str().unwrap(),
        "--frames",
        "6..8",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let file = std::fs::File::open(&out).unwrap();
    let a: ndarray::Array3<u16> = ndarray_npy::ReadNpyExt::read_npy(file).unwrap();
    assert_eq!(a.shape(), &[2, 384, 384]);
    // Frame 7, pixels (200, 123) and (201, 123): bytes 33 12 ad of ball_12bit.mraw at 1619436
    // unpack to 0x331 = 817 and 0x2ad = 685.
    assert_eq!((a[[1, 123, 200]], a[[1, 123, 201]]), (817, 685));

    // An 8-bit recording exports as uint8.
    let cih = dir.join("small.cih");
    let frames: Vec<Frame> = (0..3u16)
        .map(|k| Frame::from_pixels(4, 2, (0..8u16).map(|i| i * 10 + k).collect()).unwrap())
        .collect();
    mraw::write_mraw(
        &cih,
        &VideoMetadata::new(VideoFormat::Mraw, 4, 2, 0, 8),
        frames,
    )
    .unwrap();
    let out8 = dir.join("small.npy");
    let o = vibrissa(&[
        "video",
        "export",
        cih.to_str().unwrap(),
        "--out",
        out8.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let a: ndarray::Array3<u8> =
        ndarray_npy::ReadNpyExt::read_npy(std::fs::File::open(&out8).unwrap()).unwrap();
    assert_eq!(a.shape(), &[3, 2, 4]);
    assert_eq!(a[[2, 1, 3]], 72);
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn video_bad_files_exit_2_with_a_clear_message() {
    let dir = temp_dir("bad");
    // Truncated MRAW: the real header beside half of its frames.
    std::fs::copy(photron("beam.cihx"), dir.join("beam.cihx")).unwrap();
    let raw = std::fs::read(photron("beam.mraw")).unwrap();
    std::fs::write(dir.join("beam.mraw"), &raw[..raw.len() / 2]).unwrap();
    let p = dir.join("beam.cihx");
    refused(
        &["video", "info", p.to_str().unwrap()],
        "truncated or mismatched",
    );
    refused(&["video", "info", p.to_str().unwrap()], "655360 bytes");
    // Garbage CIHX.
    let g = dir.join("garbage.cihx");
    std::fs::write(
        &g,
        b"\x00\x01\x02 definitely not a header \xff\xfe".repeat(20),
    )
    .unwrap();
    refused(
        &["video", "info", g.to_str().unwrap()],
        "not a Photron header",
    );
    // A CIHX whose table of contents points past the end of the file.
    let mut bytes = std::fs::read(photron("ball_12bit.cihx")).unwrap();
    bytes[0x11c..0x124].copy_from_slice(&u64::MAX.to_le_bytes());
    let t = dir.join("toc.cihx");
    std::fs::write(&t, bytes).unwrap();
    refused(&["video", "info", t.to_str().unwrap()], "runs past the end");
    // Missing file, bad range, wrong output type.
    let missing = dir.join("nothing.cihx");
    refused(
        &["video", "info", missing.to_str().unwrap()],
        "nothing.cihx",
    );
    let ball = photron("ball_12bit.cihx");
    let out = dir.join("f.npy");
    refused(
        &[
            "video",
            "export",
            ball.to_str().unwrap(),
            "--frames",
            "10..20",
            "--out",
            out.to_str().unwrap(),
        ],
        "invalid --frames '10..20'",
    );
    let csv = dir.join("f.csv");
    refused(
        &[
            "video",
            "export",
            ball.to_str().unwrap(),
            "--out",
            csv.to_str().unwrap(),
        ],
        ".npy",
    );
    assert!(!out.exists() && !csv.exists());
    std::fs::remove_dir_all(&dir).unwrap();
}
