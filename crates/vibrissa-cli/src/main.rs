//! The `vibrissa` program: parses flags, calls the library, writes the results.
//!
//! Exit status: 0 on success, 2 for bad input (a flag, a value out of range, a malformed file),
//! 1 for a failure while computing or writing.

mod args;
mod cli_error;
mod commands;
mod output;
mod progress;
mod trace_arg;
mod units;
mod whisker_arg;

use clap::{CommandFactory, FromArgMatches, Parser, Subcommand};
use std::process::ExitCode;

/// Whisker mechanics and contact detection after Claverie et al. 2017 (Front. Behav. Neurosci. 10:251).
#[derive(Parser)]
#[command(name = "vibrissa", version, about, long_about = None, propagate_version = true)]
struct Cli {
    /// No progress report on stderr (the bar on a terminal, elsewhere a plain line at each tenth
    /// of a long run, at most one every 10 s or VIBRISSA_PROGRESS_SECONDS), and no "wrote" line;
    /// warnings, notes and errors are still printed.
    #[arg(long, short = 'q', global = true)]
    quiet: bool,
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Print a whisker's parameters and derived quantities (L, k, EI, mass, inertia).
    Whisker(commands::whisker::Args),
    /// Quasi-static base-torque and curvature rates of a shock experiment (Table 2, Eq. 12-13).
    Statics(commands::statics::Args),
    /// Large deflections: the quasi-static elastica rotated against a frictionless pole, and where
    /// the linear model holds (--validity-map).
    Elastica(commands::elastica::Args),
    /// Exact conical eigenmodes (Eq. 5): eigenvalues, frequencies, shapes.
    Modes(commands::modes::Args),
    /// Free whisking in air (Eq. 8-11): base torque and the threshold sigma_w.
    Whisk(commands::whisk::Args),
    /// Base torque after a shock (Eq. 6-7) and the dynamic signature of Fig. 6-7.
    Shock(commands::shock::Args),
    /// Run a time-domain experiment from a TOML file: base motion, objects, contacts and releases (FEM).
    Simulate(commands::simulate::Args),
    /// The deflection wave front after a shock and its speed (Fig. 5).
    Wavefront(commands::wavefront::Args),
    /// Fits and calibration from measured tables: K, Table 2 law, damping, shocks, wave speed (§3.1-3.3).
    Fit(commands::fit::Args),
    /// Contact detection against the free-whisking threshold: sigma_w, sigma_M~, tau_M, tau_M~ (§3.4).
    Detect(commands::detect::Args),
    /// Maps of the detection times tau_M and tau_M~ over contact x phase of the protraction (Fig. 10).
    Map(Box<commands::map::Args>),
    /// PSD after contacts and in free whisking, peak frequencies, spectrogram (Fig. 8C-D).
    Spectrum(commands::spectrum::Args),
    /// Inspect a high-speed recording (Photron MRAW/CIH/CIHX, TIFF, images) or export its frames.
    Video(commands::video::Args),
    /// Track the whisker in a recording: sub-pixel profiles, and with --whisker U(s,t), C(t), M(t) (§2.2).
    Track(Box<commands::track::Args>),
    /// Trace whiskers of a pad as curves in any orientation: points, length, angle, curvature, torque.
    Trace(Box<commands::trace::Args>),
    /// Render a synthetic high-speed recording of a deflected whisker (MRAW/CIH/CIHX or TIFF).
    Render(Box<commands::render::Args>),
    /// Base curvature C(t) and torque M = K C from tracked profiles (the NPZ of `vibrissa track`).
    Torque(Box<commands::torque::Args>),
    /// Reproduce the paper's model-side figures and numbers into a report (HTML, markdown, JSON).
    Reproduce(commands::reproduce::Args),
}

/// Every subcommand, at every depth, reads a negative value (`--contact -0.2`, `--amplitude
/// -10deg`, `--noise -1e-9`) as the value of its flag, to be checked (and refused with its valid
/// range where negative is meaningless) by the command, instead of clap's "unexpected argument
/// '-0'": negative numbers anywhere, and any value of a flag that is not a path (they carry units,
/// `-10deg`, or several numbers, `--size -1x-1`, `--base -3,4`). A path flag still refuses a value
/// starting with '-', so that `--out --json` is an error and not a file named "--json".
fn numbers_may_be_negative(cmd: clap::Command) -> clap::Command {
    let path = std::any::TypeId::of::<std::path::PathBuf>();
    cmd.allow_negative_numbers(true)
        .mut_args(move |a| {
            if a.get_action().takes_values()
                && !a.is_positional()
                && a.get_value_parser().type_id() != path
                && a.get_value_parser().possible_values().is_none()
            {
                a.allow_hyphen_values(true)
            } else {
                a
            }
        })
        .mut_subcommands(numbers_may_be_negative)
}

fn main() -> ExitCode {
    let matches = numbers_may_be_negative(Cli::command()).get_matches();
    let cli = Cli::from_arg_matches(&matches).unwrap_or_else(|e| e.exit());
    let result = progress::init(cli.quiet).and_then(|()| match &cli.command {
        Command::Whisker(a) => commands::whisker::run(a),
        Command::Statics(a) => commands::statics::run(a),
        Command::Elastica(a) => commands::elastica::run(a),
        Command::Modes(a) => commands::modes::run(a),
        Command::Whisk(a) => commands::whisk::run(a),
        Command::Shock(a) => commands::shock::run(a),
        Command::Simulate(a) => commands::simulate::run(a),
        Command::Wavefront(a) => commands::wavefront::run(a),
        Command::Fit(a) => commands::fit::run(a),
        Command::Detect(a) => commands::detect::run(a),
        Command::Map(a) => commands::map::run(a),
        Command::Spectrum(a) => commands::spectrum::run(a),
        Command::Video(a) => commands::video::run(a),
        Command::Track(a) => commands::track::run(a),
        Command::Trace(a) => commands::trace::run(a),
        Command::Render(a) => commands::render::run(a),
        Command::Torque(a) => commands::torque::run(a),
        Command::Reproduce(a) => commands::reproduce::run(a),
    });
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("vibrissa: error: {}", cli_error::describe(&e));
            ExitCode::from(cli_error::exit_code(&e))
        }
    }
}
