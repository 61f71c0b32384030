//! Progress of long work on stderr: a bar redrawn in place on a terminal; elsewhere (a log file of
//! `nohup` or of a cluster's job, a pipe) a plain line now and then, without escape codes: at each
//! tenth of the work, but no two lines closer than [`DEFAULT_LINE_SECONDS`] (whichever is rarer),
//! so that a run of an hour writes about ten lines and a run of a few seconds none; a report that
//! has begun ends with its 100 % line. The global
//! `--quiet` silences both; [`ENV_LINE_SECONDS`] sets the least time between two lines.

use std::io::{IsTerminal, Write};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Mutex, OnceLock};
use std::time::{Duration, Instant};

/// The environment variable giving the least time (s) between two plain progress lines.
pub const ENV_LINE_SECONDS: &str = "VIBRISSA_PROGRESS_SECONDS";
/// The least time between two plain progress lines when [`ENV_LINE_SECONDS`] is unset (s).
pub const DEFAULT_LINE_SECONDS: f64 = 10.0;
/// The largest value of [`ENV_LINE_SECONDS`] (s): a day.
pub const MAX_LINE_SECONDS: f64 = 86_400.0;

static QUIET: AtomicBool = AtomicBool::new(false);
static LINE_EVERY: OnceLock<Duration> = OnceLock::new();

/// Reads the settings once, before any command runs: `quiet` (the `--quiet` flag) and
/// [`ENV_LINE_SECONDS`], which must be a number of seconds in 0..=[`MAX_LINE_SECONDS`].
pub fn init(quiet: bool) -> anyhow::Result<()> {
    QUIET.store(quiet, Ordering::Relaxed);
    let every = match std::env::var(ENV_LINE_SECONDS) {
        Err(std::env::VarError::NotPresent) => DEFAULT_LINE_SECONDS,
        Ok(text) => parse_seconds(&text)?,
        Err(std::env::VarError::NotUnicode(_)) => return Err(bad_seconds("(not text)")),
    };
    // Set once, from main; a second call (none today) keeps the first value.
    let _ = LINE_EVERY.set(Duration::from_secs_f64(every));
    Ok(())
}

fn bad_seconds(text: &str) -> anyhow::Error {
    crate::cli_error::usage(format!(
        "invalid {ENV_LINE_SECONDS}={text}: must be a number of seconds in 0..={MAX_LINE_SECONDS}"
    ))
}

fn parse_seconds(text: &str) -> anyhow::Result<f64> {
    match text.trim().parse::<f64>() {
        Ok(s) if (0.0..=MAX_LINE_SECONDS).contains(&s) => Ok(s),
        _ => Err(bad_seconds(text)),
    }
}

/// Whether `--quiet` was given.
pub fn quiet() -> bool {
    QUIET.load(Ordering::Relaxed)
}

/// The progress of `total` units of work (frames, cells), counted by [`Progress::inc`]. It may be
/// shared between threads.
pub struct Progress {
    shown: Shown,
}

impl std::fmt::Debug for Progress {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let shown = match &self.shown {
            Shown::Hidden => "hidden",
            Shown::Bar(_) => "a bar",
            Shown::Lines(_) => "lines",
        };
        f.debug_struct("Progress").field("shown", &shown).finish()
    }
}

enum Shown {
    Hidden,
    Bar(indicatif::ProgressBar),
    Lines(Mutex<Lines>),
}

/// The state of the plain lines.
struct Lines {
    /// What is counted, e.g. "vibrissa track" and "frames".
    what: String,
    unit: &'static str,
    total: u64,
    done: u64,
    start: Instant,
    /// When the last line was printed (the start before the first).
    last: Instant,
    /// Tenths of the work reported so far.
    tenths: u64,
    every: Duration,
}

impl Progress {
    /// The progress of `total` `unit`s of `what` (a command, "vibrissa track"): a bar on a terminal,
    /// plain lines elsewhere, nothing with `--quiet`, nothing when `shown` is false (short work).
    pub fn new(what: &str, total: u64, unit: &'static str, shown: bool) -> Progress {
        let shown = if !shown || quiet() || total == 0 {
            Shown::Hidden
        } else if std::io::stderr().is_terminal() {
            let bar = indicatif::ProgressBar::new(total);
            bar.set_style(
                indicatif::ProgressStyle::with_template(&format!(
                    "{{bar:40}} {{pos}}/{{len}} {unit}, {{eta}} left"
                ))
                .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
            );
            Shown::Bar(bar)
        } else {
            let now = Instant::now();
            let every = LINE_EVERY
                .get()
                .copied()
                .unwrap_or(Duration::from_secs_f64(DEFAULT_LINE_SECONDS));
            Shown::Lines(Mutex::new(Lines {
                what: what.to_string(),
                unit,
                total,
                done: 0,
                start: now,
                last: now,
                tenths: 0,
                every,
            }))
        };
        Progress { shown }
    }

    /// Counts `n` more units done.
    pub fn inc(&self, n: u64) {
        match &self.shown {
            Shown::Hidden => {}
            Shown::Bar(bar) => bar.inc(n),
            Shown::Lines(lines) => {
                let mut l = lines.lock().unwrap_or_else(|e| e.into_inner());
                l.done = (l.done + n).min(l.total);
                let tenths = l.done * 10 / l.total;
                let now = Instant::now();
                if tenths > l.tenths && now.duration_since(l.last) >= l.every {
                    l.tenths = tenths;
                    l.last = now;
                    let text = l.line(now);
                    // A closed stderr (the reader of a pipe gone) must not stop the work.
                    let _ = writeln!(std::io::stderr(), "{text}");
                }
            }
        }
    }

    /// Ends the report: clears the bar; after plain lines, prints the last one (100 %) if the
    /// least time between lines held it back, so that a log shows the work's end.
    pub fn finish(&self) {
        match &self.shown {
            Shown::Hidden => {}
            Shown::Bar(bar) => bar.finish_and_clear(),
            Shown::Lines(lines) => {
                let l = lines.lock().unwrap_or_else(|e| e.into_inner());
                if l.tenths > 0 && l.tenths < 10 && l.done == l.total {
                    let _ = writeln!(std::io::stderr(), "{}", l.line(Instant::now()));
                }
            }
        }
    }
}

impl Lines {
    /// `vibrissa track: 30 % (9831 of 32768 frames), 2 min 10 s elapsed, about 5 min 3 s left`.
    fn line(&self, now: Instant) -> String {
        let elapsed = now.duration_since(self.start);
        let mut text = format!(
            "{}: {} % ({} of {} {}), {} elapsed",
            self.what,
            self.done * 100 / self.total,
            self.done,
            self.total,
            self.unit,
            human(elapsed)
        );
        if self.done < self.total && self.done > 0 {
            let left = elapsed.mul_f64((self.total - self.done) as f64 / self.done as f64);
            text.push_str(&format!(", about {} left", human(left)));
        }
        text
    }
}

/// A duration as `42 s`, `12 min 5 s` or `3 h 2 min`.
fn human(d: Duration) -> String {
    let s = d.as_secs();
    match s {
        0..60 => format!("{s} s"),
        60..3600 => format!("{} min {} s", s / 60, s % 60),
        _ => format!("{} h {} min", s / 3600, (s % 3600) / 60),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn durations_read_as_people_write_them() {
        assert_eq!(human(Duration::from_secs(0)), "0 s");
        assert_eq!(human(Duration::from_millis(59_999)), "59 s");
        assert_eq!(human(Duration::from_secs(725)), "12 min 5 s");
        assert_eq!(human(Duration::from_secs(3 * 3600 + 125)), "3 h 2 min");
    }

    #[test]
    fn the_interval_must_be_a_number_of_seconds_in_range() {
        assert_eq!(parse_seconds("0").unwrap(), 0.0);
        assert_eq!(parse_seconds(" 2.5 ").unwrap(), 2.5);
        for bad in ["-1", "nan", "inf", "1e9", "", "ten"] {
            let e = parse_seconds(bad).unwrap_err().to_string();
            assert!(
                e.contains(ENV_LINE_SECONDS) && e.contains("86400"),
                "{bad}: {e}"
            );
        }
    }

    #[test]
    fn a_line_gives_the_share_done_and_the_time_left_in_proportion() {
        let start = Instant::now();
        let l = Lines {
            what: "vibrissa track".into(),
            unit: "frames",
            total: 1000,
            done: 250,
            start,
            last: start,
            tenths: 2,
            every: Duration::ZERO,
        };
        // A quarter done in 60 s: three quarters left take 180 s at the same pace.
        assert_eq!(
            l.line(start + Duration::from_secs(60)),
            "vibrissa track: 25 % (250 of 1000 frames), 1 min 0 s elapsed, about 3 min 0 s left"
        );
    }
}
