//! Progress of long runs when stderr is not a terminal (issue 14, part 6): a log file of `nohup` or of
//! a cluster's job gets plain lines, without escape codes, at each tenth of the work and no two
//! closer than `VIBRISSA_PROGRESS_SECONDS` (10 s by default, 0 here so that a short run prints its
//! lines); `--quiet` silences them. Here stderr is a pipe, as under `nohup` or SLURM.

mod common;

use common::{temp_dir, vibrissa_in, vibrissa_in_env};
use std::path::Path;

const W: usize = 64;
const H: usize = 48;
const FRAMES: usize = 640;

/// A Photron recording of `FRAMES` dark frames with a bright horizontal line at row 24 (an 8-bit
/// `.cih` + `.mraw`), long enough for a progress report (more than 256 frames).
fn recording(dir: &Path) {
    std::fs::write(
        dir.join("rec.cih"),
        format!(
            "#Camera Information Header\nRecord Rate(fps) : 1000\nImage Width : {W}\n\
             Image Height : {H}\nTotal Frame : {FRAMES}\nColor Type : Mono\nColor Bit : 8\n\
             File Format : MRaw\nEffectiveBit Depth : 8\nEffectiveBit Side : Lower\n"
        ),
    )
    .unwrap();
    let mut frame = vec![10u8; W * H];
    for y in 22..27 {
        let v = [60u8, 150, 220, 150, 60][y - 22];
        frame[y * W..(y + 1) * W].fill(v);
    }
    std::fs::write(dir.join("rec.mraw"), frame.repeat(FRAMES)).unwrap();
}

/// The progress lines of `stderr` that start with `what`, as (percent, done, total).
fn progress_lines(stderr: &str, what: &str) -> Vec<(u64, u64, u64)> {
    stderr
        .lines()
        .filter_map(|l| l.strip_prefix(what)?.strip_prefix(": "))
        .map(|rest| {
            // "30 % (192 of 640 frames), 0 s elapsed, about 1 s left"
            let pct: u64 = rest.split(" % (").next().unwrap().parse().unwrap();
            let counts = rest.split(" % (").nth(1).unwrap();
            let mut words = counts.split(' ');
            let done: u64 = words.next().unwrap().parse().unwrap();
            assert_eq!(words.next(), Some("of"), "{rest}");
            let total: u64 = words.next().unwrap().parse().unwrap();
            (pct, done, total)
        })
        .collect()
}

/// Checks the report of `total` units: at most one line per tenth (ten at most), the share done
/// growing to 100 %, each share the count's (floored), and no escape code anywhere on stderr.
#[track_caller]
fn check_report(stderr: &str, what: &str, total: u64) {
    assert!(
        !stderr.contains('\x1b') && !stderr.contains('\r'),
        "escape codes or carriage returns on a pipe: {stderr:?}"
    );
    let lines = progress_lines(stderr, what);
    assert!(
        !lines.is_empty() && lines.len() <= 10,
        "{} progress lines: {stderr}",
        lines.len()
    );
    let mut last_tenth = 0;
    for &(pct, done, t) in &lines {
        assert_eq!(t, total, "{stderr}");
        assert_eq!(pct, done * 100 / total, "{stderr}");
        // Each line reports a tenth not reported before.
        assert!(done * 10 / total > last_tenth, "{stderr}");
        last_tenth = done * 10 / total;
    }
    assert_eq!(
        lines.last().unwrap().1,
        total,
        "the last line is the end: {stderr}"
    );
}

const EVERY_TENTH: &[(&str, &str)] = &[("VIBRISSA_PROGRESS_SECONDS", "0")];

const TRACK: &[&str] = &[
    "track",
    "rec.cih",
    "--base",
    "0,24",
    "--direction",
    "+x",
    "--roi",
    "0,0,64,48",
    "--polarity",
    "bright",
    "--out",
    "p.npz",
];

#[test]
fn track_and_export_report_their_progress_in_plain_lines_on_a_pipe() {
    let dir = temp_dir();
    recording(dir.path());
    let run = vibrissa_in_env(dir.path(), TRACK, EVERY_TENTH).ok();
    check_report(&run.stderr, "vibrissa track", FRAMES as u64);

    let export = ["video", "export", "rec.cih", "--out", "f.npy"];
    let run = vibrissa_in_env(dir.path(), &export, EVERY_TENTH).ok();
    check_report(&run.stderr, "vibrissa video export", FRAMES as u64);

    // A range of 256 frames or fewer ends too soon to need a report.
    let mut short = TRACK.to_vec();
    short.extend(["--frames", "0..256"]);
    let run = vibrissa_in_env(dir.path(), &short, EVERY_TENTH).ok();
    assert!(
        progress_lines(&run.stderr, "vibrissa track").is_empty(),
        "{}",
        run.stderr
    );
}

#[test]
fn trace_and_map_report_their_progress_too() {
    let dir = temp_dir();
    recording(dir.path());
    let trace = [
        "trace",
        "rec.cih",
        "--base",
        "0,24",
        "--polarity",
        "bright",
        "-o",
        "t.npz",
    ];
    let run = vibrissa_in_env(dir.path(), &trace, EVERY_TENTH).ok();
    check_report(&run.stderr, "vibrissa trace", FRAMES as u64);

    let map = [
        "map",
        "--whisker",
        "rat-c1",
        "--contact",
        "0.3:0.7:3",
        "--phase",
        "-0.5:0.5:4",
        "--modes",
        "4",
        "--rate",
        "20kHz",
        "--out",
        "map.csv",
    ];
    let run = vibrissa_in_env(dir.path(), &map, EVERY_TENTH).ok();
    check_report(&run.stderr, "vibrissa map", 12);
}

#[test]
fn quiet_silences_the_progress_and_a_bad_interval_is_refused() {
    let dir = temp_dir();
    recording(dir.path());
    let mut quiet = vec!["--quiet"];
    quiet.extend_from_slice(TRACK);
    let run = vibrissa_in_env(dir.path(), &quiet, EVERY_TENTH).ok();
    assert!(
        progress_lines(&run.stderr, "vibrissa track").is_empty(),
        "{}",
        run.stderr
    );
    // The flag is global: after the subcommand too; export's "wrote" line goes with it.
    let export = ["video", "export", "rec.cih", "--out", "f.npy", "-q"];
    let run = vibrissa_in_env(dir.path(), &export, EVERY_TENTH).ok();
    assert_eq!(run.stderr, "", "--quiet leaves nothing on stderr here");
    // Without --quiet the same export says what it wrote (the line --quiet removed).
    let run = vibrissa_in(dir.path(), &export[..5]).ok();
    assert!(run.stderr.contains("wrote f.npy"), "{}", run.stderr);

    for bad in ["-1", "nan", "1e9", "soon"] {
        let stderr =
            vibrissa_in_env(dir.path(), TRACK, &[("VIBRISSA_PROGRESS_SECONDS", bad)]).usage_error();
        assert!(
            stderr.contains("VIBRISSA_PROGRESS_SECONDS") && stderr.contains("0..=86400"),
            "{bad}: {stderr}"
        );
    }
}
