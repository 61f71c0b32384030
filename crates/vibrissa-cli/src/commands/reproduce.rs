//! `vibrissa reproduce`: the model side of the paper (Table 2, Fig. 4D–10A–B and its headline
//! numbers) and, beyond it, the linear model's range against the elastica (`validity`), from the
//! built-in presets, as figures (PNG and SVG) with their data beside them (CSV, SI units in the
//! column names), `index.html`, `report.md` and `summary.json`. The report is written by
//! `vibrissa_io::reproduction`; this command parses the flags and shows the progress.

use crate::cli_error::usage;
use anyhow::Context;
use indicatif::{ProgressBar, ProgressStyle};
use std::io::IsTerminal;
use std::path::PathBuf;
use vibrissa::reproduce::Figure;
use vibrissa_io::reproduction::write_reproduction;

/// Flags of `vibrissa reproduce`.
#[derive(clap::Args)]
pub struct Args {
    /// Folder of the report (created if missing).
    #[arg(long, default_value = "report", value_name = "DIR")]
    out: PathBuf,
    /// Only these figures, a comma list of table2, fig4d, fig5e, fig6ab, fig6cd, fig7, fig8, fig9,
    /// fig10, validity, fig10-exact (default: all).
    #[arg(long, value_name = "LIST")]
    only: Option<String>,
    /// Coarse sweeps and fewer modes (a few seconds in a debug build).
    #[arg(long)]
    quick: bool,
}

/// The figures named by `--only`, in the paper's order; unknown names are a usage error naming them.
fn selected(only: Option<&str>) -> anyhow::Result<Vec<Figure>> {
    let Some(list) = only else {
        return Ok(Figure::ALL.to_vec());
    };
    let mut figs = Vec::new();
    let mut unknown = Vec::new();
    for name in list.split(',').map(str::trim).filter(|s| !s.is_empty()) {
        match Figure::from_name(name) {
            Some(f) => figs.push(f),
            None => unknown.push(name.to_string()),
        }
    }
    if !unknown.is_empty() {
        let known: Vec<&str> = Figure::ALL.iter().map(|f| f.name()).collect();
        return Err(usage(format!(
            "--only: unknown figure(s) {}; known: {}",
            unknown.join(", "),
            known.join(", ")
        )));
    }
    if figs.is_empty() {
        return Err(usage("--only: the list names no figure"));
    }
    figs.sort();
    figs.dedup();
    Ok(figs)
}

fn progress_bar() -> ProgressBar {
    if !std::io::stderr().is_terminal() || crate::progress::quiet() {
        return ProgressBar::hidden();
    }
    let bar = ProgressBar::new(0);
    if let Ok(style) = ProgressStyle::with_template("{bar:30} {pos}/{len} {msg} [{elapsed}]") {
        bar.set_style(style);
    }
    bar
}

pub fn run(a: &Args) -> anyhow::Result<()> {
    let figs = selected(a.only.as_deref())?;
    if a.out.exists() && !a.out.is_dir() {
        return Err(crate::cli_error::usage(format!(
            "invalid --out {}: must be a folder (it is a file)",
            a.out.display()
        )));
    }
    // Created here too so that the error names what failed, as it did before the writer moved.
    std::fs::create_dir_all(&a.out)
        .with_context(|| format!("creating the report folder {}", a.out.display()))?;
    let bar = progress_bar();
    let written = write_reproduction(&a.out, &figs, a.quick, &|done, total, stage| {
        bar.set_length(total);
        bar.set_position(done);
        bar.set_message(stage.to_string());
    })?;
    bar.finish_and_clear();
    println!(
        "report written to {} (open {})",
        a.out.display(),
        written.index.display()
    );
    Ok(())
}
