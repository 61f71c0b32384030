//! The `vibrissa` program: parses flags, calls the library, writes the results.
//!
//! Exit status: 0 on success, 2 for bad input (a flag, a value out of range, a malformed file),
//! 1 for a failure while computing or writing.

mod cli_error;
mod commands;
mod output;
mod units;
mod whisker_arg;

use clap::{Parser, Subcommand};
use std::process::ExitCode;

/// Whisker mechanics and contact detection after Claverie et al. 2017 (Front. Behav. Neurosci. 10:251).
#[derive(Parser)]
#[command(name = "vibrissa", version, about, long_about = None, propagate_version = true)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Print a whisker's parameters and derived quantities (L, k, EI, mass, inertia).
    Whisker(commands::whisker::Args),
    /// Quasi-static base-torque and curvature rates of a shock experiment (Table 2, Eq. 12-13).
    Statics(commands::statics::Args),
    /// Inspect a high-speed recording (Photron MRAW/CIH/CIHX, TIFF, images) or export its frames.
    Video(commands::video::Args),
    /// Track the whisker in a recording: sub-pixel profiles, and with --whisker U(s,t), C(t), M(t) (§2.2).
    Track(Box<commands::track::Args>),
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match &cli.command {
        Command::Whisker(a) => commands::whisker::run(a),
        Command::Statics(a) => commands::statics::run(a),
        Command::Video(a) => commands::video::run(a),
        Command::Track(a) => commands::track::run(a),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("vibrissa: error: {}", cli_error::describe(&e));
            ExitCode::from(cli_error::exit_code(&e))
        }
    }
}
