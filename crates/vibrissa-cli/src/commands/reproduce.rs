//! `vibrissa reproduce`: the model side of the paper (Table 2, Fig. 4D–7 and its headline numbers)
//! from the built-in presets, as figures (PNG and SVG), `index.html`, `report.md` and `summary.json`.

use crate::cli_error::usage;
use crate::output::num;
use anyhow::Context;
use indicatif::{ProgressBar, ProgressStyle};
use serde_json::json;
use std::io::IsTerminal;
use std::path::{Path, PathBuf};
use vibrissa::reproduce::{self, Comparison, Figure, Parameters, Tolerance};
use vibrissa_io::plot::{LinePlot, Series, save_line_plot};
use vibrissa_io::report::{Panel, Report, Row, Section, write_report};
use vibrissa_io::write_bytes_atomic;

/// Flags of `vibrissa reproduce`.
#[derive(clap::Args)]
pub struct Args {
    /// Folder of the report (created if missing).
    #[arg(long, default_value = "report", value_name = "DIR")]
    out: PathBuf,
    /// Only these figures, a comma list of table2, fig4d, fig5e, fig6ab, fig6cd, fig7 (default: all).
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

fn progress(steps: u64) -> ProgressBar {
    if !std::io::stderr().is_terminal() {
        return ProgressBar::hidden();
    }
    let bar = ProgressBar::new(steps);
    if let Ok(style) = ProgressStyle::with_template("{bar:30} {pos}/{len} {msg} [{elapsed}]") {
        bar.set_style(style);
    }
    bar
}

/// Saves `plot` as `<name>.png` and `<name>.svg` in `dir` and returns the report panel.
fn save(dir: &Path, name: &str, caption: &str, plot: &LinePlot) -> anyhow::Result<Panel> {
    let png_file = format!("{name}.png");
    let svg_file = format!("{name}.svg");
    save_line_plot(&dir.join(&png_file), plot)?;
    save_line_plot(&dir.join(&svg_file), plot)?;
    let png = std::fs::read(dir.join(&png_file))
        .with_context(|| format!("reading back {}", dir.join(&png_file).display()))?;
    Ok(Panel {
        caption: caption.to_string(),
        png_file,
        svg_file,
        png,
    })
}

fn scaled(v: &[f64], k: f64) -> Vec<f64> {
    v.iter().map(|x| x * k).collect()
}

/// The plots of one figure, and the text of its section.
fn figure_section(dir: &Path, fig: Figure, p: &Parameters) -> anyhow::Result<Section> {
    let mut s = Section::default();
    match fig {
        Figure::Table2 => {
            let curves = reproduce::table2(p)?;
            s.title = "Table 2: quasi-static torque rates vs d".into();
            s.paragraphs.push(
                "dM_qs/d(Vt) = (3Eπb⁴/4)(1/d² − α/(db)) (fixed whisker) and dM_qs/dφ = (3Eπb⁴/4)(1/d − α/b) \
                 (rotating whisker) of Table 2, for both presets over d = 0.06–0.9 L. The paper's Fig. 4A–C \
                 fit these laws to measurements; here they are the model only."
                    .into(),
            );
            let mut fixed = LinePlot::new(
                "Table 2, fixed whisker",
                "distance to the base d (cm)",
                "dM_qs/d(Vt) (N·m/m)",
            );
            let mut rot = LinePlot::new(
                "Table 2, rotating whisker",
                "distance to the base d (cm)",
                "dM_qs/dφ (N·m/rad)",
            );
            fixed.log_y = true;
            rot.log_y = true;
            for c in &curves {
                let d = scaled(&c.distance, 100.0);
                fixed = fixed.with(Series::line(c.whisker, d.clone(), c.rate_fixed.clone()));
                rot = rot.with(Series::line(c.whisker, d, c.rate_rotating.clone()));
            }
            s.panels.push(save(
                dir,
                "table2-fixed",
                "dM_qs/d(Vt) vs d, fixed whisker (log scale)",
                &fixed,
            )?);
            s.panels.push(save(
                dir,
                "table2-rotating",
                "dM_qs/dφ vs d, rotating whisker (log scale)",
                &rot,
            )?);
        }
        Figure::Fig4d => {
            let m = reproduce::fig4d(p)?;
            s.title = "Fig. 4D: the master curve".into();
            s.paragraphs.push(
                "Eq. 12: 4/(3Eπ(αb)²)·dM_qs/d(Vt) vs x = d/L. The model points of both whiskers fall on \
                 1/x² − 1/x by construction (the paper's figure shows measured points)."
                    .into(),
            );
            let mut plot = LinePlot::new(
                "Fig. 4D, master curve (Eq. 12)",
                "x = d/L (1)",
                "4/(3Eπ(αb)²)·dM_qs/d(Vt) (1)",
            )
            .with(Series::line("1/x² − 1/x", m.x.clone(), m.curve.clone()));
            plot.log_y = true;
            for pts in &m.points {
                plot = plot.with(Series::points(
                    &format!("{} (model)", pts.whisker),
                    pts.x.clone(),
                    pts.ordinate.clone(),
                ));
            }
            s.panels
                .push(save(dir, "fig4d", "Master curve with model points", &plot)?);
        }
        Figure::Fig5e => {
            let fronts = reproduce::fig5e(p)?;
            s.title = "Fig. 5E: wave-front distance to the base".into();
            let mut plot = LinePlot::new(
                "Fig. 5E, wave front after a shock (V = 0.99 m/s)",
                "time after the shock t (ms)",
                "front distance to the base (cm)",
            );
            for f in &fronts {
                s.paragraphs.push(format!(
                    "{}: ε = {}, camera {} Hz, {} front positions (minimum of U(s,t)); fitted speed \
                     {:.2} ± {:.2} m/s (α√(E/ρ) = {:.2} m/s).",
                    f.whisker,
                    f.contact,
                    f.rate,
                    f.time.len(),
                    f.fit.speed,
                    f.fit.speed_stderr,
                    f.scale
                ));
                let t = scaled(&f.time, 1e3);
                plot = plot.with(Series::points(
                    &format!("{} front", f.whisker),
                    t.clone(),
                    scaled(&f.distance, 100.0),
                ));
                let line: Vec<f64> = f
                    .time
                    .iter()
                    .map(|&x| f.fit.line.predict(x) * 100.0)
                    .collect();
                plot = plot.with(Series::line(
                    &format!("{} fit, {:.1} m/s", f.whisker, f.fit.speed),
                    t,
                    line,
                ));
            }
            s.panels.push(save(
                dir,
                "fig5e",
                "Front distance to the base vs time, with the fitted lines",
                &plot,
            )?);
        }
        Figure::Fig6ab => {
            let tr = reproduce::fig6ab(p)?;
            s.title = "Fig. 6A–B: torque and dM/dt after a shock".into();
            s.paragraphs.push(format!(
                "Artificial whisker, ε = {}, V = {} m/s, {} modes, sampled at {} Hz; dM/dt by central \
                 differences. Ṁ+ = {:.4} N·m/s at {:.3} ms, Ṁ− = {:.4} N·m/s at {:.3} ms, ΔṀ = {:.4} N·m/s.",
                p.contact_fig6,
                p.velocity_fig6ab,
                p.shock_modes,
                p.rate_artificial,
                tr.metrics.mdot_plus,
                tr.metrics.t_plus * 1e3,
                tr.metrics.mdot_minus,
                tr.metrics.t_minus * 1e3,
                tr.metrics.delta_mdot
            ));
            let t = scaled(&tr.time, 1e3);
            let a = LinePlot::new(
                "Fig. 6A, base torque (ε = 0.44, V = 68.9 cm/s)",
                "time after the shock t (ms)",
                "base torque (µN·m)",
            )
            .with(Series::line("M", t.clone(), scaled(&tr.torque, 1e6)))
            .with(Series::line("M_qs", t.clone(), scaled(&tr.torque_qs, 1e6)));
            let mut b = LinePlot::new(
                "Fig. 6B, dM/dt (central differences at 25 kHz)",
                "time after the shock t (ms)",
                "dM/dt (N·m/s)",
            )
            .with(Series::line("dM/dt", t, tr.mdot.clone()));
            b.vlines = vec![tr.metrics.t_plus * 1e3, tr.metrics.t_minus * 1e3];
            s.panels.push(save(
                dir,
                "fig6a",
                "Base torque and its quasi-static part",
                &a,
            )?);
            s.panels.push(save(
                dir,
                "fig6b",
                "dM/dt; dashed lines at t(Ṁ+) and t(Ṁ−)",
                &b,
            )?);
        }
        Figure::Fig6cd => {
            let sw = reproduce::fig6cd(p)?;
            s.title = "Fig. 6C–D: ΔṀ and the delays vs V".into();
            s.paragraphs.push(format!(
                "Artificial whisker, ε = {}, {} velocities; ΔṀ = ρV through the origin gives ρ = {:.4} ± {:.1e} N \
                 (paper: 3.94 ± 0.07 N). The model is linear in V, so the delays do not depend on V.",
                p.contact_fig6,
                sw.velocity.len(),
                sw.fit.slope,
                sw.fit.slope_stderr
            ));
            let dm: Vec<f64> = sw.metrics.iter().map(|m| m.delta_mdot).collect();
            let fit: Vec<f64> = sw.velocity.iter().map(|&v| sw.fit.predict(v)).collect();
            let c = LinePlot::new(
                "Fig. 6C, ΔṀ vs V (ε = 0.44)",
                "object velocity V (m/s)",
                "ΔṀ (N·m/s)",
            )
            .with(Series::points("ΔṀ (model)", sw.velocity.clone(), dm))
            .with(Series::line(
                &format!("ρV, ρ = {:.3} N", sw.fit.slope),
                sw.velocity.clone(),
                fit,
            ));
            let tp: Vec<f64> = sw.metrics.iter().map(|m| m.t_plus * 1e3).collect();
            let tm: Vec<f64> = sw.metrics.iter().map(|m| m.t_minus * 1e3).collect();
            let d = LinePlot::new(
                "Fig. 6D, delays vs V (ε = 0.44)",
                "object velocity V (m/s)",
                "delay after the shock (ms)",
            )
            .with(Series::points("t(Ṁ+)", sw.velocity.clone(), tp))
            .with(Series::points("t(Ṁ−)", sw.velocity.clone(), tm));
            s.panels
                .push(save(dir, "fig6c", "ΔṀ vs V with the fit ρV", &c)?);
            s.panels
                .push(save(dir, "fig6d", "t(Ṁ+) and t(Ṁ−) vs V", &d)?);
        }
        Figure::Fig7 => {
            let sw = reproduce::fig7(p)?;
            s.title = "Fig. 7: ΔṀ, Ṁ+, Ṁ− and the delays vs ε".into();
            s.paragraphs.push(format!(
                "Artificial whisker, V = {} m/s, {} contacts, dM/dt by central differences at {} Hz.",
                p.velocity_fig57,
                sw.contact.len(),
                p.rate_artificial
            ));
            let get = |f: fn(&vibrissa::shock_metrics::ShockMetrics) -> f64| -> Vec<f64> {
                sw.metrics.iter().map(f).collect()
            };
            let a = LinePlot::new(
                "Fig. 7A, V = 0.99 m/s",
                "contact ε (1)",
                "dM/dt extremes (N·m/s)",
            )
            .with(Series::line(
                "ΔṀ",
                sw.contact.clone(),
                get(|m| m.delta_mdot),
            ))
            .with(Series::line("Ṁ+", sw.contact.clone(), get(|m| m.mdot_plus)))
            .with(Series::line(
                "Ṁ−",
                sw.contact.clone(),
                get(|m| m.mdot_minus),
            ));
            let b = LinePlot::new(
                "Fig. 7B, V = 0.99 m/s",
                "contact ε (1)",
                "delay after the shock (ms)",
            )
            .with(Series::line(
                "t(Ṁ+)",
                sw.contact.clone(),
                get(|m| m.t_plus * 1e3),
            ))
            .with(Series::line(
                "t(Ṁ−)",
                sw.contact.clone(),
                get(|m| m.t_minus * 1e3),
            ));
            s.panels.push(save(dir, "fig7a", "ΔṀ, Ṁ+ and Ṁ− vs ε", &a)?);
            s.panels
                .push(save(dir, "fig7b", "t(Ṁ+) and t(Ṁ−) vs ε", &b)?);
        }
    }
    Ok(s)
}

/// A value in a readable unit for the table.
fn show(x: f64, unit: &str) -> String {
    match unit {
        "s" => format!("{:.3} ms", x * 1e3),
        "N·m²" => format!("{:.3}·10⁻⁴ N·m²", x * 1e4),
        "N·m" => format!("{x:.3e} N·m"),
        "1" => format!("{x:.3}"),
        u => format!("{x:.3} {u}"),
    }
}

fn row(c: &Comparison) -> Row {
    let paper = match c.tolerance {
        Tolerance::ErrorBar(e) => match c.unit {
            "s" => format!("{:.2} ± {:.2} ms", c.paper * 1e3, e * 1e3),
            "N·m²" => format!("({:.1} ± {:.1})·10⁻⁴ N·m²", c.paper * 1e4, e * 1e4),
            "1" => format!("{} ± {}", c.paper, e),
            u => format!("{} ± {} {u}", c.paper, e),
        },
        Tolerance::Factor(_) => format!("~{}", show(c.paper, c.unit)),
        Tolerance::Rounding(_) => format!("{} (expected)", show(c.paper, c.unit)),
    };
    let verdict = match (c.agrees(), c.tolerance) {
        (true, Tolerance::ErrorBar(_)) => "agrees within the error bar".to_string(),
        (false, Tolerance::ErrorBar(e)) => format!(
            "does not agree: {:+.1} error bars off",
            (c.ours - c.paper) / e
        ),
        (true, Tolerance::Factor(f)) => format!("agrees (within a factor {f} of “~”)"),
        (false, Tolerance::Factor(f)) => {
            format!("does not agree (more than a factor {f} from “~”)")
        }
        (true, Tolerance::Rounding(_)) => "agrees to the printed digits".to_string(),
        (false, Tolerance::Rounding(_)) => "does not agree to the printed digits".to_string(),
    };
    Row {
        quantity: c.quantity.clone(),
        paper,
        ours: show(c.ours, c.unit),
        verdict,
        note: c.note.clone(),
    }
}

fn summary(rows: &[Comparison], p: &Parameters, figs: &[Figure], quick: bool) -> serde_json::Value {
    let values: serde_json::Map<String, serde_json::Value> = rows
        .iter()
        .map(|r| (r.key.to_string(), num(r.ours)))
        .collect();
    json!({
        "quick": quick,
        "figures": figs.iter().map(|f| f.name()).collect::<Vec<_>>(),
        "values": values,
        "rows": rows.iter().map(|r| json!({
            "key": r.key,
            "quantity": r.quantity,
            "unit": r.unit,
            "paper": num(r.paper),
            "tolerance_kind": r.tolerance.kind(),
            "tolerance": num(r.tolerance.value()),
            "ours": num(r.ours),
            "agrees": r.agrees(),
        })).collect::<Vec<_>>(),
        "parameters": p.describe().into_iter().map(|(k, v)| json!({"name": k, "value": v})).collect::<Vec<_>>(),
    })
}

pub fn run(a: &Args) -> anyhow::Result<()> {
    let figs = selected(a.only.as_deref())?;
    let p = if a.quick {
        Parameters::quick()
    } else {
        Parameters::full()
    };
    std::fs::create_dir_all(&a.out)
        .with_context(|| format!("creating the report folder {}", a.out.display()))?;
    let bar = progress(figs.len() as u64 + 2);
    bar.set_message("paper numbers");
    let comparisons = reproduce::comparisons(&p)?;
    let rows: Vec<Row> = comparisons.iter().map(row).collect();
    bar.inc(1);
    let mut sections = Vec::new();
    for &f in &figs {
        bar.set_message(f.name());
        sections.push(figure_section(&a.out, f, &p)?);
        bar.inc(1);
    }
    bar.set_message("report");
    let tau = &comparisons[..2];
    let matches: Vec<&str> = tau
        .iter()
        .filter(|c| c.agrees())
        .map(|c| {
            if c.key.contains("plus") {
                "t(Ṁ+)"
            } else {
                "t(Ṁ−)"
            }
        })
        .collect();
    let tau_text = match matches.as_slice() {
        [] => "Neither t(Ṁ+) nor t(Ṁ−) matches the paper's τ within its error bar.".to_string(),
        [one] => format!("Of the two delays, {one} matches the paper's τ within its error bar."),
        _ => "Both t(Ṁ+) and t(Ṁ−) match the paper's τ within its error bar.".to_string(),
    };
    let disagree = comparisons.iter().filter(|c| !c.agrees()).count();
    sections.push(Section {
        title: "Fig. 8–10: whisking against an object and detection maps".into(),
        paragraphs: vec![
            "Absent in this version. Fig. 8B–D (base torque, PSD and spectrogram of whisking against an \
             object), Fig. 9 (detection against the free-whisking threshold) and Fig. 10 (maps of τ_M and \
             τ_M̃ over ε and φ_c/φ0) need the detection maps and the time-domain simulator, which are being \
             built. Only σ_w and f0, which come from the eigenmodes and Eq. 11 alone, are in the table above."
                .into(),
        ],
        panels: Vec::new(),
    });
    let report = Report {
        title: "vibrissa: reproduction of Claverie et al. 2017 (model side)".into(),
        intro: vec![
            "Every figure and number below is computed by vibrissa from the built-in presets of Table 1 \
             (no fitted or tuned parameter); the paper's values are given beside ours, each with the \
             verdict of whether we agree within the paper's error bar. Where we do not, the table says so."
                .into(),
            format!(
                "{} of {} rows do not agree. {tau_text} Run: {}.",
                disagree,
                comparisons.len(),
                if a.quick {
                    "--quick (coarse sweeps, fewer modes)"
                } else {
                    "full"
                }
            ),
        ],
        parameters: p.describe(),
        rows,
        sections,
    };
    write_report(&a.out, &report)?;
    let json = serde_json::to_string_pretty(&summary(&comparisons, &p, &figs, a.quick))?;
    write_bytes_atomic(&a.out.join("summary.json"), format!("{json}\n").as_bytes())?;
    bar.inc(1);
    bar.finish_and_clear();
    println!(
        "report written to {} (open {})",
        a.out.display(),
        a.out.join("index.html").display()
    );
    Ok(())
}
