//! Outputs that survive a kill (issue 14, part 3): long commands (map, simulate, render, trace,
//! track) killed with SIGKILL at seeded random moments leave under each output's final name either
//! nothing or the complete file (the bytes of an uninterrupted run), never a partial one; a killed
//! map resumes to the same file.

mod common;

use common::{temp_dir, vibrissa_in};
use std::path::Path;
use std::process::{Command, Stdio};
use std::time::Instant;

/// A command and the files it writes (relative to its folder).
struct Case {
    args: &'static [&'static str],
    outputs: &'static [&'static str],
}

const CASES: &[Case] = &[
    Case {
        args: &[
            "map",
            "--whisker",
            "rat-c1",
            "--contact",
            "0.2:0.8:6",
            "--phase",
            "-0.8:0.8:8",
            "--modes",
            "10",
            "--rate",
            "25kHz",
            "--out",
            "map.csv",
        ],
        outputs: &["map.csv"],
    },
    Case {
        args: &["simulate", "approach.toml", "--out", "sim"],
        outputs: &["sim/simulation.csv", "sim/events.json", "sim/plot.png"],
    },
    Case {
        args: &["render", "--pad", "pad.toml", "--out", "pad.tif"],
        outputs: &["pad.tif", "pad-truth.npz"],
    },
    Case {
        args: &[
            "trace",
            "in.tif",
            "--fps",
            "500",
            "--base",
            "10,60",
            "--pixel-size",
            "30um",
            "--whisker",
            "rat-c1",
            "-o",
            "t.npz",
            "--csv",
            "t.csv",
        ],
        outputs: &["t.npz", "t.csv"],
    },
    Case {
        args: &[
            "track",
            "in.tif",
            "--fps",
            "500",
            "--base",
            "10,60",
            "--direction",
            "+x",
            "--roi",
            "10,0,220,120",
            "--polarity",
            "bright",
            "--whisker",
            "rat-c1",
            "--pixel-size",
            "30um",
            "--out",
            "p.npz",
        ],
        outputs: &["p.npz"],
    },
];

const SCENE: &str = "width = 240\nheight = 120\nframes = 80\n[[whisker]]\nbase = [10.0, 60.0]\n\
                     angle_deg = 3.0\nlength_px = 200.0\ncurvature_per_px = 0.001\n\
                     amplitude_deg = 5.0\nfrequency_hz = 20.0\n";

fn prepare(dir: &Path, case: &Case) {
    let examples = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples");
    std::fs::copy(examples.join("approach-H2.toml"), dir.join("approach.toml")).unwrap();
    std::fs::write(dir.join("pad.toml"), SCENE).unwrap();
    // The recording that trace and track read (the same scene, under another name).
    if case.args.contains(&"in.tif") {
        vibrissa_in(dir, &["render", "--pad", "pad.toml", "--out", "in.tif"]).ok();
    }
}

/// A small deterministic generator of delays (no dependency needed for a test's seeds).
struct Lcg(u64);
impl Lcg {
    fn next_fraction(&mut self) -> f64 {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (self.0 >> 11) as f64 / (1u64 << 53) as f64
    }
}

#[test]
fn a_kill_at_any_moment_leaves_nothing_or_the_whole_file() {
    let mut rng = Lcg(2026);
    for case in CASES {
        let reference = temp_dir();
        prepare(reference.path(), case);
        let start = Instant::now();
        vibrissa_in(reference.path(), case.args).ok();
        let full = start.elapsed();
        let mut interrupted = 0;
        // Kills until three have interrupted a run (a kill after the end checks the finished
        // files too); each miss halves the range of the delays, so a slower reference run on a
        // loaded machine does not make the test miss the runs.
        let mut scale = 0.9;
        for kill in 0..12 {
            if interrupted >= 3 {
                break;
            }
            let dir = temp_dir();
            prepare(dir.path(), case);
            let delay = full.mul_f64(rng.next_fraction() * scale);
            let mut child = Command::new(env!("CARGO_BIN_EXE_vibrissa"))
                .current_dir(dir.path())
                .args(case.args)
                .stdout(Stdio::null())
                .stderr(Stdio::null())
                .spawn()
                .unwrap();
            std::thread::sleep(delay);
            if child.try_wait().unwrap().is_none() {
                interrupted += 1;
            } else {
                scale *= 0.5;
            }
            let _ = child.kill(); // SIGKILL; it may have finished already
            child.wait().unwrap();
            for out in case.outputs {
                let p = dir.path().join(out);
                if p.exists() {
                    let want = std::fs::read(reference.path().join(out)).unwrap();
                    assert!(
                        std::fs::read(&p).unwrap() == want,
                        "{:?} killed after {delay:?} (kill {kill}): {out} is partial",
                        case.args[0]
                    );
                }
            }
            if case.args[0] == "map" {
                // Resumed from what the killed run saved: the uninterrupted file.
                vibrissa_in(dir.path(), case.args).ok();
                let want = std::fs::read(reference.path().join("map.csv")).unwrap();
                assert!(std::fs::read(dir.path().join("map.csv")).unwrap() == want);
            }
        }
        assert!(
            interrupted >= 3,
            "{:?}: only {interrupted} kills interrupted it",
            case.args[0]
        );
    }
}

/// The writers of the second test: they read inputs made once (hard-linked into each run's
/// folder), and every file they leave that is not an input is an output.
const READER_CASES: &[&[&str]] = &[
    &[
        "torque",
        "p.npz",
        "--whisker",
        "rat-c1",
        "--out",
        "tq.csv",
        "--plot",
        "tq.png",
    ],
    &[
        "reproduce",
        "--quick",
        "--only",
        "table2,fig4d,fig6ab",
        "--out",
        "report",
    ],
    &["video", "export", "in.tif", "--out", "frames.npy"],
    &[
        "fit",
        "calibration",
        "cal.csv",
        "--whisker",
        "rat-c1",
        "--plot",
        "fit.png",
    ],
];

/// Every file under `dir` (relative paths), temporary files (`.NAME.tmpPID`) included.
fn files(dir: &Path) -> Vec<std::path::PathBuf> {
    let mut out = Vec::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        for e in std::fs::read_dir(&d).unwrap() {
            let p = e.unwrap().path();
            if p.is_dir() {
                stack.push(p);
            } else {
                out.push(p.strip_prefix(dir).unwrap().to_path_buf());
            }
        }
    }
    out.sort();
    out
}

#[test]
fn torque_reproduce_export_and_fit_killed_leave_nothing_or_the_whole_file() {
    // The inputs, made once: a rendered recording, its tracked profiles, and a calibration table of
    // 200 000 rows (so that the fit runs long enough to be killed while it reads and plots).
    let inputs = temp_dir();
    std::fs::write(inputs.path().join("pad.toml"), SCENE).unwrap();
    vibrissa_in(
        inputs.path(),
        &["render", "--pad", "pad.toml", "--out", "in.tif"],
    )
    .ok();
    vibrissa_in(
        inputs.path(),
        &[
            "track",
            "in.tif",
            "--fps",
            "500",
            "--base",
            "10,60",
            "--direction",
            "+x",
            "--roi",
            "10,0,220,120",
            "--polarity",
            "bright",
            "--pixel-size",
            "30um",
            "--out",
            "p.npz",
        ],
    )
    .ok();
    let mut cal = String::from("curvature_per_m,torque_Nm\n");
    for i in 0..200_000 {
        let c = i as f64 * 1e-3;
        cal.push_str(&format!(
            "{c},{}\n",
            1.5e-7 * c * (1.0 + 1e-3 * (i as f64).sin())
        ));
    }
    std::fs::write(inputs.path().join("cal.csv"), cal).unwrap();
    let input_names = ["in.tif", "p.npz", "cal.csv"];
    let link = |dir: &Path| {
        for n in input_names {
            std::fs::hard_link(inputs.path().join(n), dir.join(n)).unwrap();
        }
    };
    let mut rng = Lcg(14);
    let mut survived = 0;
    for args in READER_CASES {
        let reference = temp_dir();
        link(reference.path());
        let start = Instant::now();
        vibrissa_in(reference.path(), args).ok();
        let full = start.elapsed();
        let written: Vec<_> = files(reference.path())
            .into_iter()
            .filter(|p| !input_names.iter().any(|n| p == Path::new(n)))
            .collect();
        assert!(!written.is_empty(), "{args:?} wrote nothing");
        let (mut interrupted, mut scale) = (0, 0.9);
        for kill in 0..16 {
            if interrupted >= 3 {
                break;
            }
            let dir = temp_dir();
            link(dir.path());
            let delay = full.mul_f64(rng.next_fraction() * scale);
            let mut child = Command::new(env!("CARGO_BIN_EXE_vibrissa"))
                .current_dir(dir.path())
                .args(*args)
                .stdout(Stdio::null())
                .stderr(Stdio::null())
                .spawn()
                .unwrap();
            std::thread::sleep(delay);
            if child.try_wait().unwrap().is_none() {
                interrupted += 1;
            } else {
                scale *= 0.5;
            }
            let _ = child.kill();
            child.wait().unwrap();
            for p in files(dir.path()) {
                let name = p.file_name().unwrap().to_string_lossy();
                if input_names.iter().any(|n| p == Path::new(n)) || name.starts_with('.') {
                    continue; // an input, or a temporary file: not a final name
                }
                let want = std::fs::read(reference.path().join(&p)).unwrap_or_else(|_| {
                    panic!("{args:?} killed after {delay:?} (kill {kill}) left {p:?}, which an uninterrupted run does not write")
                });
                assert!(
                    std::fs::read(dir.path().join(&p)).unwrap() == want,
                    "{args:?} killed after {delay:?} (kill {kill}): {p:?} is partial"
                );
            }
            survived += 1;
        }
        assert!(
            interrupted >= 3,
            "{args:?}: only {interrupted} kills interrupted it"
        );
    }
    eprintln!("{survived} kills of torque, reproduce, video export and fit survived");
}
