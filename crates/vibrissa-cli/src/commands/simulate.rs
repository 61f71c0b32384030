//! `vibrissa simulate EXPERIMENT.toml --out DIR`: runs a time-domain experiment (issue 4) and writes
//! the sampled signals, the contact events and, when asked, profile snapshots and a plot.

use crate::cli_error::usage;
use crate::output::{emit, num};
use serde_json::json;
use std::path::PathBuf;
use vibrissa::simulate::{EventKind, simulate};
use vibrissa_io::experiment_toml::read_experiment;
use vibrissa_io::{Table, write_bytes_atomic, write_npz, write_table};

/// Flags of `vibrissa simulate`.
#[derive(clap::Args)]
pub struct Args {
    /// The experiment file (TOML; see examples/ and docs/simulator.md).
    experiment: PathBuf,
    /// Output directory: simulation.csv (or .npy), events.json, profiles.npz, plot.png.
    #[arg(long, value_name = "DIR")]
    out: PathBuf,
    /// Also draw the plot (as the file's `output.plot = true`), PNG or SVG by this extension.
    #[arg(long, value_name = "EXT", value_parser = ["png", "svg"])]
    plot: Option<String>,
    /// Print a JSON summary.
    #[arg(long)]
    json: bool,
}

pub fn run(a: &Args) -> anyhow::Result<()> {
    let file = read_experiment(&a.experiment)?;
    let exp = &file.experiment;
    if a.out.exists() && !a.out.is_dir() {
        return Err(usage(format!(
            "invalid out = {}: must be a directory (it is a file)",
            a.out.display()
        )));
    }
    let sim = simulate(exp)?;
    // Fewer than two samples per contact, for most of many contacts: the events are not the physics.
    if let Some(w) = vibrissa::simulate::chatter_warning(&sim.events, exp.rate) {
        eprintln!("warning: {w}");
    }
    std::fs::create_dir_all(&a.out)?;
    // One force column per object or pole (`[[pole]]` entries leave `exp.objects` empty).
    let n_obj = sim.force.len();
    let mut table = Table::new()
        .with("time_s", sim.time.clone())
        .with("angle_rad", sim.angle.clone())
        .with("torque_Nm", sim.torque.clone())
        .with("curvature_per_m", sim.curvature.clone());
    for (i, f) in sim.force.iter().enumerate() {
        let name = if n_obj == 1 {
            "contact_force_N".to_string()
        } else {
            format!("contact_force_N_{}", i + 1)
        };
        table = table.with(&name, f.clone());
    }
    let table_path = a
        .out
        .join(format!("simulation.{}", file.outputs.format.extension()));
    write_table(&table_path, &table)?;
    let events: Vec<serde_json::Value> = sim
        .events
        .iter()
        .map(|e| {
            json!({
                "kind": match e.kind { EventKind::Contact => "contact", EventKind::Detach => "detach" },
                "object": e.object + 1,
                "time_s": num(e.time),
                "angle_rad": num(e.angle),
                "distance_m": num(e.distance),
                "contact_s": num(e.contact),
                "position_m": num(e.position),
                "energy_change_J": num(e.energy_change),
            })
        })
        .collect();
    let events_path = a.out.join("events.json");
    write_bytes_atomic(
        &events_path,
        format!("{}\n", serde_json::to_string_pretty(&events)?).as_bytes(),
    )?;
    let mut written = vec![
        table_path.display().to_string(),
        events_path.display().to_string(),
    ];
    let p = &sim.profiles;
    if !p.time.is_empty() {
        let path = a.out.join("profiles.npz");
        write_npz(&path, &vibrissa_io::profiles::profiles_arrays(p))?;
        written.push(path.display().to_string());
    }
    let plot_ext = a
        .plot
        .clone()
        .or_else(|| file.outputs.plot.then(|| "png".to_string()));
    if let Some(ext) = plot_ext {
        use vibrissa_io::plot::{LinePlot, Series, save_line_plot};
        let path = a.out.join(format!("plot.{ext}"));
        let mut plot = LinePlot::new(
            &format!("{} — base torque", a.experiment.display()),
            "time (s)",
            "base torque (N m)",
        );
        plot.series
            .push(Series::line("M", sim.time.clone(), sim.torque.clone()));
        plot.vlines = sim
            .events
            .iter()
            .filter(|e| e.kind == EventKind::Contact)
            .map(|e| e.time)
            .collect();
        save_line_plot(&path, &plot)?;
        written.push(path.display().to_string());
    }
    let contacts = sim
        .events
        .iter()
        .filter(|e| e.kind == EventKind::Contact)
        .count();
    let summary = json!({
        "samples": sim.time.len(),
        "elements": sim.elements,
        "contacts": contacts,
        "detachments": sim.events.len() - contacts,
        "constraint_sets": sim.sets.iter().map(|s| json!({
            "objects_in_contact": s.objects.iter().map(|o| o + 1).collect::<Vec<_>>(),
            "modes": s.modes,
            "highest_frequency_hz": num(s.highest_frequency),
        })).collect::<Vec<_>>(),
        "files": written,
    });
    let text = format!(
        "{} samples, {} contacts, {} detachments; wrote {}\n",
        sim.time.len(),
        contacts,
        sim.events.len() - contacts,
        written.join(", ")
    );
    emit(a.json, &summary, &text)
}
