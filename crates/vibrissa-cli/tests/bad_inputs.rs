//! Every subcommand's integer flags, absurdly large numbers and path arguments (issue 14, part 1):
//! each bad value is refused with exit status 2, a message naming the flag (or the path given), no
//! "panicked", and no file left behind. The number flags' negative, zero, NaN and infinite values
//! are in bad_numbers.rs.

mod common;

use common::commands::*;
use common::{temp_dir, vibrissa_in};
use std::path::Path;

/// The inputs the commands read, made by the program itself in `dir`: a rendered recording
/// (`in.tif`), its tracked profiles (`p.npz`) and traced curves (`t.npz`), and a whisking-with-
/// contact torque series (`sig.csv`).
fn make_inputs(dir: &Path) {
    std::fs::write(
        dir.join("pad.toml"),
        "width = 120\nheight = 60\nframes = 24\n[[whisker]]\nbase = [5.0, 30.0]\nangle_deg = 3.0\n\
         length_px = 100.0\ncurvature_per_px = 0.002\namplitude_deg = 5.0\nfrequency_hz = 40.0\n",
    )
    .unwrap();
    vibrissa_in(dir, &["render", "--pad", "pad.toml", "--out", "in.tif"]).ok();
    vibrissa_in(
        dir,
        &[
            "track",
            "in.tif",
            "--fps",
            "500",
            "--base",
            "5,30",
            "--direction",
            "+x",
            "--roi",
            "5,0,110,60",
            "--polarity",
            "bright",
            "--pixel-size",
            "30um",
            "--out",
            "p.npz",
        ],
    )
    .ok();
    vibrissa_in(
        dir,
        &[
            "trace",
            "in.tif",
            "--fps",
            "500",
            "--base",
            "5,30",
            "--pixel-size",
            "30um",
            "-o",
            "t.npz",
        ],
    )
    .ok();
    vibrissa_in(
        dir,
        &[
            "whisk",
            "--whisker",
            "rat-c1",
            "--contact",
            "0.5",
            "--phase",
            "0.2",
            "--duration",
            "0.2",
            "--out",
            "sig.csv",
        ],
    )
    .ok();
}

/// Integers too large for any type (clap refuses them), not numbers, fractions and negatives:
/// refused by every integer flag.
const NOT_COUNTS: &[&str] = &["-1", "99999999999999999999", "abc", "2.5", ""];

/// (command and its valid flags, the integer flag under test, the name the message must carry,
/// its bad values beyond [`NOT_COUNTS`]: zero where it is meaningless, past its upper bound).
const INTEGER_CASES: &[(&[&str], &str, &str, &[&str])] = &[
    (
        &["modes", "--whisker", "rat-c1", "--boundary", "clamped-free"],
        "--count",
        "count",
        &["0", "20001", "1000000000"],
    ),
    (
        &[
            "modes",
            "--whisker",
            "rat-c1",
            "--boundary",
            "clamped-free",
            "--shapes",
            "s.csv",
        ],
        "--points",
        "points",
        &["0", "1", "1000001"],
    ),
    (
        &["whisk", "--whisker", "rat-c1", "--duration", "0.05"],
        "--modes",
        "modes",
        &["0", "1000000000"],
    ),
    (SHOCK, "--modes", "modes", &["0", "1000000000"]),
    (WAVEFRONT, "--modes", "modes", &["0", "1000000000"]),
    (WAVEFRONT, "--points", "points", &["0", "2", "1000000000"]),
    (ELASTICA, "--steps", "steps", &["0", "7", "100001"]),
    (DETECT, "--order", "order", &["0", "17", "1000000000"]),
    (DETECT, "--fill-gaps", "fill-gaps", &[]),
    (SPECTRUM, "--nperseg", "nperseg", &["0", "1", "1000000000"]),
    (SPECTRUM, "--fill-gaps", "fill-gaps", &[]),
    (MAP_DEFAULT_MODES, "--modes", "modes", &["0", "1000000000"]),
    (
        &[
            "map",
            "--whisker",
            "rat-c1",
            "--contact",
            "0.3:0.5:2",
            "--phase",
            "-0.5:0.5:2",
            "--engine",
            "fem",
            "--out",
            "m.csv",
        ],
        "--elements",
        "elements",
        &["0", "1001", "1000000000"],
    ),
    (MAP, "--order", "order", &["0", "17"]),
    (MAP, "--seed", "seed", &[]),
    (RENDER, "--modes", "modes", &["0", "1000000000"]),
    (RENDER, "--before", "before", &["1000000000"]),
    (
        RENDER,
        "--bit-depth",
        "bit depth",
        &["0", "10", "1000000000"],
    ),
    (
        RENDER,
        "--oversample",
        "oversample",
        &["0", "65", "1000000000"],
    ),
    (RENDER, "--seed", "seed", &[]),
    (TORQUE, "--smooth", "smooth", &["100001", "1000000000"]),
    (
        &[
            "torque",
            "../t.npz",
            "--whisker",
            "rat-c1",
            "--out",
            "tq.csv",
        ],
        "--curve",
        "curve",
        &["1", "1000000000"],
    ),
    (
        TRACK,
        "--half-window",
        "half-window",
        &["100001", "1000000000"],
    ),
    (TRACK, "--smooth", "smooth", &["100001", "1000000000"]),
    (TRACK, "--shock", "shock", &["24", "1000000000"]),
];

/// Integers written in a flag's text: ranges of frames, grids, shards, sizes.
const INTEGER_TEXT_CASES: &[(&[&str], &str, &str, &[&str])] = &[
    (
        TRACK,
        "--frames",
        "frames",
        &["5..2", "0..25", "0..1000000000", "-1..3", "a..b", "3..3"],
    ),
    (
        TRACK,
        "--reference",
        "reference",
        &["24", "1000000000", "-1", "x"],
    ),
    (
        TRACE,
        "--frames",
        "frames",
        &["5..2", "0..1000000000", "-1..3", "a..b"],
    ),
    (
        &["video", "export", "../in.tif", "--out", "e.npy"],
        "--frames",
        "frames",
        &["5..2", "0..1000000000", "-3", "x"],
    ),
    (
        RENDER,
        "--size",
        "size",
        &[
            "0x0",
            "-1x-1",
            "1000000000x1000000000",
            "abcxabc",
            "99999999999999999999x9",
        ],
    ),
    (
        MAP,
        "--shard",
        "shard",
        &["0/2", "3/2", "1/0", "-1/2", "a/b", "1/99999999999999999999"],
    ),
    (
        &[
            "map",
            "--whisker",
            "rat-c1",
            "--phase",
            "-0.5:0.5:2",
            "--modes",
            "4",
            "--out",
            "m.csv",
        ],
        "--contact",
        "contact",
        &["0.3:0.5:0", "0.3:0.5:-1", "0.3:0.5:100000000", "0.3:0.5:x"],
    ),
    (
        &["elastica", "--whisker", "rat-c1", "--pole", "2cm,0.3cm"],
        "--angle",
        "angle",
        &["0:0.1:1", "0:0.1:1000000000", "0:0.1:-2"],
    ),
];

/// Numbers with no meaning this large (or overflowing what they size): refused with their range.
const HUGE_CASES: &[(&[&str], &str, &str)] = &[
    (
        &["shock", "--whisker", "artificial", "--contact", "0.44"],
        "--velocity",
        "velocity",
    ),
    (
        &[
            "shock",
            "--whisker",
            "artificial",
            "--contact",
            "0.44",
            "--experiment",
            "rotating",
        ],
        "--angular-velocity",
        "angular",
    ),
    (SHOCK, "--rate", "rate"),
    (SHOCK, "--duration", "duration"),
    (
        &[
            "shock",
            "--whisker",
            "artificial",
            "--contact",
            "0.44",
            "--velocity",
            "0.5",
            "--profiles",
            "pr.csv",
        ],
        "--profile-times",
        "profile-times",
    ),
    (
        &["whisk", "--whisker", "rat-c1"],
        "--frequency",
        "frequency",
    ),
    (&["whisk", "--whisker", "rat-c1"], "--rate", "rate"),
    (&["whisk", "--whisker", "rat-c1"], "--duration", "duration"),
    (
        &["wavefront", "--whisker", "rat-c1", "--contact", "0.2"],
        "--velocity",
        "velocity",
    ),
    (WAVEFRONT, "--rate", "rate"),
    (ELASTICA, "--rest-curvature", "rest_curvature"),
    (
        &["elastica", "--whisker", "rat-c1", "--pole", "2cm,0.3cm"],
        "--angle",
        "angle",
    ),
    (
        &[
            "statics",
            "--whisker",
            "artificial",
            "--experiment",
            "fixed",
        ],
        "--distance",
        "distance",
    ),
    (DETECT, "--threshold", "threshold"),
    (
        &["detect", "../sig.csv", "--onsets", "0.1372"],
        "--rate",
        "rate",
    ),
    (SPECTRUM, "--fmax", "fmax"),
    (SPECTRUM, "--free-until", "free-whisking window"),
    (MAP, "--rate", "rate"),
    (MAP, "--frequency", "frequency"),
    (MAP, "--threshold", "threshold"),
    (MAP, "--noise", "noise"),
    (
        &[
            "render",
            "--whisker",
            "artificial",
            "--shock",
            "--contact",
            "0.44",
            "--out",
            "r.tif",
        ],
        "--velocity",
        "velocity",
    ),
    (RENDER, "--pixel-size", "pixel size"),
    (RENDER, "--fps", "fps"),
    (RENDER, "--full-well", "full well"),
    (RENDER, "--read-noise", "read noise"),
    (RENDER, "--duration", "duration"),
    (TORQUE, "--calibration", "calibration"),
    (TORQUE, "--pixel-size", "pixel size"),
    (TORQUE, "--fps", "fps"),
    (
        &[
            "track",
            "../in.tif",
            "--base",
            "5,30",
            "--direction",
            "+x",
            "--out",
            "p.npz",
        ],
        "--fps",
        "fps",
    ),
    (
        &[
            "track",
            "../in.tif",
            "--fps",
            "500",
            "--base",
            "5,30",
            "--direction",
            "+x",
            "--roi",
            "5,0,110,60",
            "--whisker",
            "rat-c1",
            "--out",
            "p.npz",
        ],
        "--pixel-size",
        "pixel size",
    ),
    (TRACK, "--min-contrast", "min-contrast"),
    (TRACK, "--calibration", "calibration"),
    (TRACE, "--direction", "direction"),
    (TRACE, "--window", "window"),
    (TRACE, "--min-contrast", "min contrast"),
    (
        &["video", "export", "../in.tif", "--out", "e.npy"],
        "--fps",
        "fps",
    ),
];

/// Runs `args` in the empty folder `work` (inputs are in its parent) and asserts a refusal naming
/// `name`, and that nothing was left in `work`.
#[track_caller]
fn refused(work: &Path, args: &[&str], name: &str) {
    let err = refusal(work, args);
    assert!(
        err.contains(name) && !err.contains("unexpected argument"),
        "{args:?}: the message does not name {name}: {err}"
    );
    let left: Vec<_> = std::fs::read_dir(work)
        .unwrap()
        .map(|e| e.unwrap().path())
        .collect();
    assert!(left.is_empty(), "{args:?}: left {left:?} behind");
}

/// Runs `args` in `work`, asserts exit status 2 with a message and no panic, returns the message.
#[track_caller]
fn refusal(work: &Path, args: &[&str]) -> String {
    let run = vibrissa_in(work, args);
    assert!(
        run.code == 2 && !run.stderr.contains("panicked") && !run.stderr.trim().is_empty(),
        "{args:?}: exit {}, stdout: {} stderr: {}",
        run.code,
        run.stdout,
        run.stderr
    );
    run.stderr
}

fn setup() -> (tempfile::TempDir, std::path::PathBuf) {
    let dir = temp_dir();
    make_inputs(dir.path());
    let work = dir.path().join("work");
    std::fs::create_dir(&work).unwrap();
    (dir, work)
}

#[test]
fn integer_flags_refuse_zero_negative_huge_and_non_numbers() {
    let (_dir, work) = setup();
    let mut tried = 0;
    for (base, flag, name, values) in INTEGER_CASES {
        for v in NOT_COUNTS.iter().chain(values.iter()) {
            let mut args = base.to_vec();
            args.extend([*flag, *v]);
            // clap names the flag as `--flag`; the commands name it as the parameter.
            let err = refusal(&work, &args);
            assert!(
                err.contains(name) || err.contains(flag),
                "{args:?}: the message names neither {name} nor {flag}: {err}"
            );
            assert!(
                std::fs::read_dir(&work).unwrap().next().is_none(),
                "{args:?}: left a file"
            );
            tried += 1;
        }
    }
    for (base, flag, name, values) in INTEGER_TEXT_CASES {
        for v in *values {
            let mut args = base.to_vec();
            args.extend([*flag, *v]);
            refused(&work, &args, name);
            tried += 1;
        }
    }
    eprintln!("{tried} bad integer values refused");
    assert!(tried >= 180, "{tried}");
}

#[test]
fn absurdly_large_numbers_are_refused_with_their_range() {
    let (_dir, work) = setup();
    for (base, flag, name) in HUGE_CASES {
        for v in ["1e300", "1e12"] {
            let mut args = base.to_vec();
            args.extend([*flag, v]);
            refused(&work, &args, name);
        }
    }
    // The range is given: the velocity's upper bound, which the refusal states.
    let mut args = HUGE_CASES[0].0.to_vec();
    args.extend(["--velocity", "1e300"]);
    let err = refusal(&work, &args);
    assert!(err.contains("100"), "{err}");
    // And the largest valid values still run (the bounds do not cut into the domain).
    let mut args = HUGE_CASES[0].0.to_vec();
    args.extend(["--velocity", "100"]);
    vibrissa_in(&work, &args).ok();
}

/// The commands that read a file, `{}` standing for the path under test.
const READERS: &[&[&str]] = &[
    &["whisker", "--whisker", "{}"],
    &["simulate", "{}", "--out", "sim"],
    &["detect", "{}", "--rate", "50kHz", "--onsets", "0.1372"],
    &["spectrum", "{}", "--rate", "50kHz", "--onsets", "0.1372"],
    &["fit", "calibration", "{}"],
    &[
        "fit",
        "quasistatic",
        "{}",
        "--free",
        "E",
        "--whisker",
        "rat-c1",
    ],
    &["fit", "damping", "{}"],
    &["fit", "shocks", "{}"],
    &["fit", "wavefront", "{}"],
    &["video", "info", "{}"],
    &["video", "export", "{}", "--out", "e.npy"],
    &[
        "track",
        "{}",
        "--fps",
        "500",
        "--base",
        "5,30",
        "--direction",
        "+x",
        "--roi",
        "5,0,110,60",
        "--out",
        "p.npz",
    ],
    &[
        "trace", "{}", "--fps", "500", "--base", "5,30", "-o", "t.npz",
    ],
    &[
        "trace",
        "--from-whisk",
        "{}",
        "--base",
        "5,30",
        "-o",
        "t.npz",
    ],
    &["trace", "--from-dlc", "{}", "--nodes", "w1_", "-o", "t.npz"],
    &["render", "--pad", "{}", "--out", "r.tif"],
    &[
        "render",
        "--profiles",
        "{}",
        "--whisker",
        "rat-c1",
        "--out",
        "r.tif",
    ],
    &["torque", "{}", "--whisker", "rat-c1", "--out", "tq.csv"],
    &[
        "torque",
        "../p.npz",
        "--whisker",
        "rat-c1",
        "--whisking-reference",
        "{}",
        "--free-until",
        "0.02",
        "--out",
        "tq.csv",
    ],
    &[
        "statics",
        "--whisker",
        "{}",
        "--experiment",
        "fixed",
        "--contact",
        "0.5",
    ],
];

fn with_path(args: &[&str], path: &str) -> Vec<String> {
    args.iter().map(|a| a.replace("{}", path)).collect()
}

/// The user the unreadable-file cases run as when the tests run as root: `nobody`.
const NOBODY: &str = "65534";

/// How to run the program without the privilege to read the chmod-000 file `locked`: as it is when
/// the tests cannot read it themselves (not root), else as the user nobody through
/// `setpriv --reuid=65534 --regid=65534 --clear-groups` (util-linux) when that runs here and
/// cannot read it either; `None` when neither (the cases are then skipped, saying so on stderr).
fn unprivileged(locked: &Path) -> Option<Vec<String>> {
    if std::fs::read(locked).is_err() {
        return Some(Vec::new());
    }
    let prefix: Vec<String> = [
        "setpriv",
        &format!("--reuid={NOBODY}"),
        &format!("--regid={NOBODY}"),
        "--clear-groups",
        "--",
    ]
    .iter()
    .map(|s| s.to_string())
    .collect();
    let runs = |program: &str, arg: &Path| {
        std::process::Command::new(&prefix[0])
            .args(&prefix[1..])
            .arg(program)
            .arg(arg)
            .stdout(std::process::Stdio::null())
            .stderr(std::process::Stdio::null())
            .status()
            .is_ok_and(|s| s.success())
    };
    // The program runs as nobody, and nobody cannot read the file (cat fails on it).
    let program = env!("CARGO_BIN_EXE_vibrissa");
    (runs(program, Path::new("--version")) && !runs("cat", locked)).then_some(prefix)
}

/// Makes `dir` and everything in it readable by every user (and `work` writable), so that a
/// command run as another user reaches the inputs; `locked` is then made unreadable (chmod 000).
fn open_to_all(dir: &Path, work: &Path, locked: &Path) {
    use std::os::unix::fs::PermissionsExt;
    let set = |p: &Path, mode| std::fs::set_permissions(p, std::fs::Permissions::from_mode(mode));
    set(dir, 0o755).unwrap();
    for e in std::fs::read_dir(dir).unwrap() {
        let p = e.unwrap().path();
        set(&p, if p.is_dir() { 0o755 } else { 0o644 }).unwrap();
    }
    set(work, 0o777).unwrap();
    set(locked, 0o000).unwrap();
}

#[test]
fn missing_empty_folder_and_unreadable_inputs_are_refused() {
    let (dir, work) = setup();
    std::fs::write(dir.path().join("empty"), b"").unwrap();
    std::fs::create_dir(dir.path().join("folder")).unwrap();
    let locked = dir.path().join("locked");
    std::fs::write(&locked, std::fs::read(dir.path().join("sig.csv")).unwrap()).unwrap();
    open_to_all(dir.path(), &work, &locked);
    // chmod 000 does not stop root (CAP_DAC_OVERRIDE): as root the unreadable case runs as nobody.
    let unprivileged = unprivileged(&locked);
    match &unprivileged {
        None => eprintln!(
            "skipped the unreadable-file cases: this test runs with the privilege to read a \
             chmod-000 file (root), and `setpriv --reuid={NOBODY}` cannot run the program here"
        ),
        Some(p) if !p.is_empty() => eprintln!(
            "the unreadable-file cases run as the user {NOBODY} (the test runs as root): {}",
            p.join(" ")
        ),
        Some(_) => {}
    }
    let mut kinds = vec!["../missing.csv", "../empty", "../folder"];
    if unprivileged.is_some() {
        kinds.push("../locked");
    }
    let mut tried = 0;
    for args in READERS {
        for path in &kinds {
            let args = with_path(args, path);
            let args: Vec<&str> = args.iter().map(String::as_str).collect();
            let err = match (&unprivileged, *path) {
                (Some(prefix), "../locked") if !prefix.is_empty() => {
                    refusal_as(prefix, &work, &args)
                }
                _ => refusal(&work, &args),
            };
            let file = path.trim_start_matches("../");
            assert!(
                err.contains(file),
                "{args:?}: the message does not name {file}: {err}"
            );
            if *path == "../locked" {
                assert!(
                    err.to_lowercase().contains("permission denied"),
                    "{args:?}: the message does not say why: {err}"
                );
            }
            assert!(
                std::fs::read_dir(&work).unwrap().next().is_none(),
                "{args:?}: left a file"
            );
            tried += 1;
        }
    }
    eprintln!("{tried} bad input paths refused");
    assert!(tried >= if unprivileged.is_some() { 80 } else { 60 });
}

/// [`refusal`] with the program run through `prefix` (`setpriv … --`).
#[track_caller]
fn refusal_as(prefix: &[String], work: &Path, args: &[&str]) -> String {
    let out = std::process::Command::new(&prefix[0])
        .args(&prefix[1..])
        .arg(env!("CARGO_BIN_EXE_vibrissa"))
        .args(args)
        .current_dir(work)
        .env("RUST_BACKTRACE", "0")
        .output()
        .unwrap();
    let (code, stderr) = (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    );
    assert!(
        code == 2 && !stderr.contains("panicked") && !stderr.trim().is_empty(),
        "{args:?} as {NOBODY}: exit {code}, stderr: {stderr}"
    );
    stderr
}

/// Commands writing one file, `{}` standing for its path.
const WRITERS: &[&[&str]] = &[
    &[
        "modes",
        "--whisker",
        "rat-c1",
        "--boundary",
        "clamped-free",
        "--out",
        "{}",
    ],
    &[
        "modes",
        "--whisker",
        "rat-c1",
        "--boundary",
        "clamped-free",
        "--shapes",
        "{}",
    ],
    &[
        "whisk",
        "--whisker",
        "rat-c1",
        "--duration",
        "0.05",
        "--out",
        "{}",
    ],
    &[
        "whisk",
        "--whisker",
        "rat-c1",
        "--duration",
        "0.05",
        "--plot",
        "{}.png",
    ],
    &[
        "shock",
        "--whisker",
        "artificial",
        "--contact",
        "0.44",
        "--velocity",
        "0.5",
        "--out",
        "{}",
    ],
    &[
        "shock",
        "--whisker",
        "artificial",
        "--contact",
        "0.44",
        "--velocity",
        "0.5",
        "--plot",
        "{}.png",
    ],
    &[
        "shock",
        "--whisker",
        "artificial",
        "--contact",
        "0.44",
        "--velocity",
        "0.5",
        "--profiles",
        "{}",
        "--profile-times",
        "1e-4",
    ],
    &[
        "wavefront",
        "--whisker",
        "rat-c1",
        "--contact",
        "0.2",
        "--velocity",
        "1",
        "--out",
        "{}",
    ],
    &[
        "elastica",
        "--whisker",
        "rat-c1",
        "--pole",
        "2cm,0.3cm",
        "--angle",
        "10deg",
        "--shape",
        "{}",
    ],
    &[
        "elastica",
        "--whisker",
        "rat-c1",
        "--pole",
        "2cm,0.3cm",
        "--angle",
        "10deg",
        "--plot",
        "{}.png",
    ],
    &[
        "spectrum",
        "../sig.csv",
        "--rate",
        "50kHz",
        "--onsets",
        "0.1372",
        "--out",
        "{}",
    ],
    &[
        "spectrum",
        "../sig.csv",
        "--rate",
        "50kHz",
        "--onsets",
        "0.1372",
        "--plot",
        "{}.png",
    ],
    &[
        "map",
        "--whisker",
        "rat-c1",
        "--contact",
        "0.3:0.5:2",
        "--phase",
        "-0.5:0.5:2",
        "--modes",
        "4",
        "--out",
        "{}",
    ],
    &[
        "render",
        "--whisker",
        "artificial",
        "--shock",
        "--contact",
        "0.44",
        "--velocity",
        "0.689",
        "--out",
        "{}.tif",
    ],
    &["render", "--pad", "../pad.toml", "--out", "{}.tif"],
    &["torque", "../p.npz", "--whisker", "rat-c1", "--out", "{}"],
    &[
        "track",
        "../in.tif",
        "--fps",
        "500",
        "--base",
        "5,30",
        "--direction",
        "+x",
        "--roi",
        "5,0,110,60",
        "--polarity",
        "bright",
        "--pixel-size",
        "30um",
        "--out",
        "{}.npz",
    ],
    &[
        "trace",
        "../in.tif",
        "--fps",
        "500",
        "--base",
        "5,30",
        "-o",
        "{}.npz",
    ],
    &[
        "trace",
        "../in.tif",
        "--fps",
        "500",
        "--base",
        "5,30",
        "-o",
        "t.npz",
        "--csv",
        "{}",
    ],
    &["video", "export", "../in.tif", "--out", "{}.npy"],
    &["fit", "calibration", "../tq.csv", "--plot", "{}.png"],
];

#[test]
fn an_output_in_a_missing_folder_is_refused_before_the_work() {
    let (dir, work) = setup();
    // The table fit reads: curvature and torque of the tracked profiles.
    vibrissa_in(
        dir.path(),
        &["torque", "p.npz", "--whisker", "rat-c1", "--out", "tq.csv"],
    )
    .ok();
    let out = "nowhere/out.csv";
    for args in WRITERS {
        let args = with_path(args, out);
        let args: Vec<&str> = args.iter().map(String::as_str).collect();
        let err = refusal(&work, &args);
        assert!(
            err.contains("nowhere/out"),
            "{args:?}: the message does not name the path: {err}"
        );
        assert!(
            std::fs::read_dir(&work).unwrap().next().is_none(),
            "{args:?}: left a file"
        );
    }
    // A folder output given where a file is: refused, the file untouched.
    std::fs::write(work.join("taken"), b"x").unwrap();
    let err = vibrissa_in(
        &work,
        &["reproduce", "--only", "table2", "--quick", "--out", "taken"],
    )
    .usage_error();
    assert!(err.contains("taken"), "{err}");
    let experiment = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples/approach-H2.toml");
    let err = vibrissa_in(
        &work,
        &["simulate", experiment.to_str().unwrap(), "--out", "taken"],
    )
    .usage_error();
    assert!(err.contains("taken"), "{err}");
    assert_eq!(std::fs::read(work.join("taken")).unwrap(), b"x");
}
