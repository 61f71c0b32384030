//! The harness shared by the CLI tests: the `vibrissa` binary run as a user runs it, temporary
//! folders that are removed when the test ends, and the real recordings kept beside the project
//! (`../shared/testdata/`), which a test skips — saying so on stderr — when they are absent.
//!
//! `VIBRISSA_SHARED_TESTDATA=DIR` reads the recordings from DIR instead; set it to a folder that
//! does not exist (`VIBRISSA_SHARED_TESTDATA=/nonexistent cargo test`) to check that the suite
//! passes as on a fresh clone, every skip printed (`-- --nocapture` shows them).
#![allow(dead_code)] // each test binary uses its own part of the harness

pub mod commands;

use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};

/// What one run of the program gave.
#[derive(Debug)]
pub struct Run {
    /// The exit status (-1 when killed by a signal).
    pub code: i32,
    /// Standard output, as text.
    pub stdout: String,
    /// Standard error, as text.
    pub stderr: String,
}

impl Run {
    /// Asserts exit status 0 and returns the run.
    #[track_caller]
    pub fn ok(self) -> Run {
        assert_eq!(self.code, 0, "expected success, stderr: {}", self.stderr);
        self
    }

    /// Asserts exit status 2 (bad input), a message on stderr and no panic; returns stderr.
    #[track_caller]
    pub fn usage_error(self) -> String {
        assert_eq!(
            self.code, 2,
            "expected exit status 2 (bad input), stdout: {} stderr: {}",
            self.stdout, self.stderr
        );
        assert!(!self.stderr.contains("panicked"), "panic: {}", self.stderr);
        assert!(!self.stderr.trim().is_empty(), "no message on stderr");
        self.stderr
    }

    /// Standard output parsed as JSON (asserting success first).
    #[track_caller]
    pub fn json(self) -> serde_json::Value {
        let run = self.ok();
        serde_json::from_str(&run.stdout)
            .unwrap_or_else(|e| panic!("stdout is not JSON ({e}): {}", run.stdout))
    }
}

/// Runs `vibrissa ARGS` in the current folder.
pub fn vibrissa(args: &[&str]) -> Run {
    run(Command::new(env!("CARGO_BIN_EXE_vibrissa")).args(args))
}

/// Runs `vibrissa ARGS` in `dir` (relative paths resolve there).
pub fn vibrissa_in(dir: &Path, args: &[&str]) -> Run {
    run(Command::new(env!("CARGO_BIN_EXE_vibrissa"))
        .current_dir(dir)
        .args(args))
}

/// Runs `vibrissa ARGS` in the current folder with extra environment variables (e.g.
/// `RAYON_NUM_THREADS`).
pub fn vibrissa_with_env(args: &[&str], env: &[(&str, &str)]) -> Run {
    let mut cmd = Command::new(env!("CARGO_BIN_EXE_vibrissa"));
    cmd.args(args);
    for (k, v) in env {
        cmd.env(k, v);
    }
    run(&mut cmd)
}

fn run(cmd: &mut Command) -> Run {
    // The CLI must format its own errors: a backtrace in a message would be a defect.
    let out = cmd
        .env("RUST_BACKTRACE", "0")
        .output()
        .expect("run the vibrissa binary");
    Run {
        code: out.status.code().unwrap_or(-1),
        stdout: String::from_utf8_lossy(&out.stdout).into_owned(),
        stderr: String::from_utf8_lossy(&out.stderr).into_owned(),
    }
}

/// A fresh temporary folder, removed with everything in it when the value is dropped.
pub fn temp_dir() -> tempfile::TempDir {
    tempfile::Builder::new()
        .prefix("vibrissa-test-")
        .tempdir()
        .expect("create a temporary folder")
}

/// The environment variable that replaces the folder of real recordings (`../shared/testdata`
/// beside the project): `VIBRISSA_SHARED_TESTDATA=/nonexistent cargo test` runs the suite as a
/// fresh clone of the project alone would, every test of a real recording skipped.
pub const SHARED_TESTDATA_VAR: &str = "VIBRISSA_SHARED_TESTDATA";

/// The folder `<testdata>/<name>` — `<testdata>` being `../shared/testdata` beside the project, or
/// the folder named by [`SHARED_TESTDATA_VAR`] when it is set — or `None`, after saying on stderr
/// that `test` is skipped, when that folder is absent (a clone of the project alone).
pub fn shared_testdata(name: &str, test: &str) -> Option<PathBuf> {
    let root = std::env::var_os(SHARED_TESTDATA_VAR).map_or_else(
        || Path::new(env!("CARGO_MANIFEST_DIR")).join("../../../shared/testdata"),
        PathBuf::from,
    );
    let dir = root.join(name);
    if dir.is_dir() {
        Some(dir)
    } else {
        eprintln!(
            "skipped {test}: the real recordings of {} are absent (they are kept beside the \
             project, never in it; {SHARED_TESTDATA_VAR} overrides the folder)",
            dir.display()
        );
        None
    }
}

/// A column of a CSV file with a header row, by name.
#[track_caller]
pub fn csv_column(path: &Path, name: &str) -> Vec<f64> {
    let text =
        std::fs::read_to_string(path).unwrap_or_else(|e| panic!("read {}: {e}", path.display()));
    let mut lines = text.lines().filter(|l| !l.starts_with('#'));
    let header: Vec<&str> = lines.next().expect("a header row").split(',').collect();
    let k = header
        .iter()
        .position(|h| *h == name)
        .unwrap_or_else(|| panic!("no column {name} in {header:?}"));
    lines
        .map(|l| {
            let field = l.split(',').nth(k).expect("a field");
            if field.is_empty() {
                f64::NAN
            } else {
                field.parse().expect("a number")
            }
        })
        .collect()
}

/// |H(f)| of the digital Butterworth band-pass of order n on [lo, hi] at rate fs, from the analog
/// prototype through the bilinear transform with prewarping: Ω = 2fs·tan(πf/fs),
/// |H| = 1/√(1 + ((Ω² − Ω_lo·Ω_hi)/((Ω_hi − Ω_lo)Ω))^(2n)) (Oppenheim & Schafer, §7.1; scipy.signal.butter).
pub fn butterworth_gain(f: f64, lo: f64, hi: f64, n: i32, fs: f64) -> f64 {
    let w = |f: f64| 2.0 * fs * (std::f64::consts::PI * f / fs).tan();
    let (x, a, b) = (w(f), w(lo), w(hi));
    let r = (x * x - a * b) / ((b - a) * x);
    1.0 / (1.0 + r.powi(2 * n)).sqrt()
}

/// Runs `vibrissa ARGS` in `dir` with extra environment variables.
pub fn vibrissa_in_env(dir: &Path, args: &[&str], env: &[(&str, &str)]) -> Run {
    let mut cmd = Command::new(env!("CARGO_BIN_EXE_vibrissa"));
    cmd.current_dir(dir).args(args);
    for (k, v) in env {
        cmd.env(k, v);
    }
    run(&mut cmd)
}

/// Whether `ffmpeg` and `ffprobe` run from PATH; if not, says on stderr that `test` was skipped.
pub fn have_ffmpeg(test: &str) -> bool {
    let runs = |p: &str| {
        Command::new(p)
            .arg("-version")
            .stdout(Stdio::null())
            .stderr(Stdio::null())
            .status()
            .is_ok_and(|s| s.success())
    };
    let ok = runs("ffmpeg") && runs("ffprobe");
    if !ok {
        eprintln!("skipped {test}: ffmpeg not found");
    }
    ok
}
