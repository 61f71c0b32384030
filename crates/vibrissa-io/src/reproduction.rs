//! The reproduction report of `vibrissa reproduce` (and of the Python `vibrissa.reproduce`): the
//! model side of the paper (Table 2, Fig. 4D–7, 9, 10A–B and its headline numbers) from the built-in
//! presets, and beyond the paper the linear model's range against the elastica (`validity`), as
//! figures (PNG and SVG) with their data beside them (CSV, SI units in the column names),
//! `index.html`, `report.md` and `summary.json`, all written by [`write_reproduction`].

use crate::plot::{Heatmap, LinePlot, Series, save_heatmap, save_line_plot};
use crate::report::{Panel, Report, Row, Section, write_report};
use crate::{IoError, Table, write_bytes_atomic, write_table};
use serde_json::json;
use std::path::{Path, PathBuf};
use vibrissa::Whisker;
use vibrissa::reproduce::fig8::ApproachRun;
use vibrissa::reproduce::{self, Comparison, Figure, Parameters, Tolerance};

/// A failure to write the reproduction: a file, or a computation of the library.
#[derive(Debug, thiserror::Error)]
pub enum ReproductionError {
    /// A file could not be written (or read back).
    #[error("{0}")]
    Io(#[from] IoError),
    /// A computation refused its parameters or failed.
    #[error("{0}")]
    Library(#[from] vibrissa::Error),
}

impl ReproductionError {
    /// True when the problem is the user's input (see [`IoError::is_invalid_input`] and
    /// [`vibrissa::Error::is_invalid_input`]).
    pub fn is_invalid_input(&self) -> bool {
        match self {
            ReproductionError::Io(e) => e.is_invalid_input(),
            ReproductionError::Library(e) => e.is_invalid_input(),
        }
    }
}

/// What [`write_reproduction`] wrote.
#[derive(Debug, Clone)]
pub struct ReproductionSummary {
    /// The content of `summary.json`: the run, the figures, every compared value, the detection map
    /// and the parameters.
    pub summary: serde_json::Value,
    /// The report's page to open, `<out>/index.html`.
    pub index: PathBuf,
    /// Every file written, in the order written (figures, data, `index.html`, `report.md`,
    /// `summary.json`).
    pub files: Vec<PathBuf>,
}

/// Writes the report of `figures` (written in the order given; [`Figure::ALL`] for all of them) into
/// `out` (created if missing), with the quick presets ([`Parameters::quick`]: coarse sweeps, fewer
/// modes) when `quick` is set, else the paper's ([`Parameters::full`]).
///
/// `progress(done, total, stage)` is called before each stage (`stage` names it: "paper numbers",
/// a figure's name, "report") and once at the end with `done == total` and `stage == "done"`.
pub fn write_reproduction(
    out: &Path,
    figures: &[Figure],
    quick: bool,
    progress: &dyn Fn(u64, u64, &str),
) -> Result<ReproductionSummary, ReproductionError> {
    let p = if quick {
        Parameters::quick()
    } else {
        Parameters::full()
    };
    std::fs::create_dir_all(out).map_err(|e| IoError::os(out, e))?;
    let total = figures.len() as u64 + 2;
    let mut done = 0;
    progress(done, total, "paper numbers");
    // Each figure's data once, and only the figures asked for; the paper's numbers of those.
    let data = reproduce::Computed::of(&p, figures)?;
    let comparisons = reproduce::comparisons_of(&p, &data)?;
    let rows: Vec<Row> = comparisons.iter().map(row).collect();
    done += 1;
    let mut w = Writer {
        dir: out,
        files: Vec::new(),
    };
    let mut sections = Vec::new();
    for &f in figures {
        progress(done, total, f.name());
        sections.push(figure_section(&mut w, f, &p, &data)?);
        done += 1;
    }
    progress(done, total, "report");
    // The two delays of Fig. 6D, when it was computed.
    let matches: Vec<&str> = [
        ("tau_t_mdot_plus_s", "t(Ṁ+)"),
        ("tau_t_mdot_minus_s", "t(Ṁ−)"),
    ]
    .into_iter()
    .filter(|(key, _)| comparisons.iter().any(|c| c.key == *key && c.agrees()))
    .map(|(_, name)| name)
    .collect();
    let has_tau = comparisons.iter().any(|c| c.key == "tau_t_mdot_plus_s");
    let tau_text = match (has_tau, matches.as_slice()) {
        (false, _) => String::new(),
        (true, []) => {
            " Neither t(Ṁ+) nor t(Ṁ−) matches the paper's τ within its error bar.".to_string()
        }
        (true, [one]) => {
            format!(" Of the two delays, {one} matches the paper's τ within its error bar.")
        }
        (true, _) => " Both t(Ṁ+) and t(Ṁ−) match the paper's τ within its error bar.".to_string(),
    };
    let disagree = comparisons.iter().filter(|c| !c.agrees()).count();
    let report = Report {
        title: "vibrissa: reproduction of Claverie et al. 2017 (model side)".into(),
        intro: vec![
            "Every figure and number below is computed by vibrissa from the built-in presets of Table 1 \
             (no fitted or tuned parameter); the paper's values are given beside ours, each with the \
             verdict of whether we agree within the paper's error bar. Where we do not, the table says so."
                .into(),
            format!(
                "{} of {} rows do not agree.{tau_text} Run: {}.",
                disagree,
                comparisons.len(),
                if quick {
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
    write_report(out, &report)?;
    let index = out.join("index.html");
    w.files.push(index.clone());
    w.files.push(out.join("report.md"));
    let summary = summary(
        &comparisons,
        &p,
        figures,
        quick,
        data.fig10.as_ref(),
        data.validity.as_ref(),
        data.exact_detection.as_ref(),
    );
    let path = out.join("summary.json");
    let json = serde_json::to_string_pretty(&summary).map_err(|e| IoError::Format {
        path: path.clone(),
        detail: e.to_string(),
    })?;
    write_bytes_atomic(&path, format!("{json}\n").as_bytes())?;
    w.files.push(path);
    progress(total, total, "done");
    Ok(ReproductionSummary {
        summary,
        index,
        files: w.files,
    })
}

/// The report folder and the files written into it so far.
struct Writer<'a> {
    dir: &'a Path,
    files: Vec<PathBuf>,
}

impl Writer<'_> {
    /// Draws a figure as `<name>.png` and `<name>.svg` with `draw(path)` and returns the report
    /// panel (the PNG read back to embed it).
    fn save_panel(
        &mut self,
        name: &str,
        caption: &str,
        draw: impl Fn(&Path) -> Result<(), IoError>,
    ) -> Result<Panel, IoError> {
        let png_file = format!("{name}.png");
        let svg_file = format!("{name}.svg");
        let png_path = self.dir.join(&png_file);
        let svg_path = self.dir.join(&svg_file);
        draw(&png_path)?;
        self.files.push(png_path.clone());
        draw(&svg_path)?;
        self.files.push(svg_path);
        let png = std::fs::read(&png_path).map_err(|e| IoError::os(&png_path, e))?;
        Ok(Panel {
            caption: caption.to_string(),
            png_file,
            svg_file,
            png,
        })
    }

    /// Saves `plot` as `<name>.png` and `<name>.svg` and returns the report panel.
    fn save(&mut self, name: &str, caption: &str, plot: &LinePlot) -> Result<Panel, IoError> {
        self.save_panel(name, caption, |p| save_line_plot(p, plot))
    }

    /// Saves a heatmap as `<name>.png` and `<name>.svg` and returns the report panel.
    fn save_map(&mut self, name: &str, caption: &str, map: &Heatmap) -> Result<Panel, IoError> {
        self.save_panel(name, caption, |p| save_heatmap(p, map))
    }

    /// Writes a figure's data as `<name>.csv` (atomically) and names it in the section.
    fn data(&mut self, s: &mut Section, name: &str, table: &Table) -> Result<(), IoError> {
        let file = format!("{name}.csv");
        let path = self.dir.join(&file);
        write_table(&path, table)?;
        self.files.push(path);
        s.paragraphs.push(format!(
            "Data: {file} (columns {}).",
            table
                .columns
                .iter()
                .map(|c| c.0.as_str())
                .collect::<Vec<_>>()
                .join(", ")
        ));
        Ok(())
    }
}

fn scaled(v: &[f64], k: f64) -> Vec<f64> {
    v.iter().map(|x| x * k).collect()
}

/// The plots of one figure, and the text of its section.
fn figure_section(
    w: &mut Writer,
    fig: Figure,
    p: &Parameters,
    data: &reproduce::Computed,
) -> Result<Section, ReproductionError> {
    // Computed::of holds the data of every figure asked for.
    let missing = |f: Figure| {
        ReproductionError::Library(vibrissa::Error::Numerical {
            context: "reproduction",
            detail: format!("{} was not computed", f.name()),
        })
    };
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
            s.panels.push(w.save(
                "table2-fixed",
                "dM_qs/d(Vt) vs d, fixed whisker (log scale)",
                &fixed,
            )?);
            s.panels.push(w.save(
                "table2-rotating",
                "dM_qs/dφ vs d, rotating whisker (log scale)",
                &rot,
            )?);
            let mut t = Table::new();
            for c in &curves {
                let n = c.whisker.replace('-', "_");
                t = t
                    .with(&format!("distance_{n}_m"), c.distance.clone())
                    .with(&format!("rate_fixed_{n}_Nm_per_m"), c.rate_fixed.clone())
                    .with(
                        &format!("rate_rotating_{n}_Nm_per_rad"),
                        c.rate_rotating.clone(),
                    );
            }
            w.data(&mut s, "table2", &t)?;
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
                .push(w.save("fig4d", "Master curve with model points", &plot)?);
            w.data(
                &mut s,
                "fig4d",
                &Table::new()
                    .with("x_d_over_L", m.x.clone())
                    .with("master_curve", m.curve.clone()),
            )?;
            let mut t = Table::new();
            if let Some(first) = m.points.first() {
                t = t.with("x_d_over_L", first.x.clone());
            }
            for pts in &m.points {
                let n = pts.whisker.replace('-', "_");
                t = t.with(&format!("ordinate_{n}"), pts.ordinate.clone());
            }
            w.data(&mut s, "fig4d-points", &t)?;
        }
        Figure::Fig5e => {
            let fronts = data.fig5e.as_ref().ok_or_else(|| missing(fig))?;
            s.title = "Fig. 5E: wave-front distance to the base".into();
            let mut plot = LinePlot::new(
                &format!(
                    "Fig. 5E, wave front after a shock (V = {} m/s)",
                    p.velocity_fig57
                ),
                "time after the shock t (ms)",
                "front distance to the base (cm)",
            );
            for f in fronts {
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
            s.panels.push(w.save(
                "fig5e",
                "Front distance to the base vs time, with the fitted lines",
                &plot,
            )?);
            for f in fronts {
                let fit = f.time.iter().map(|&x| f.fit.line.predict(x)).collect();
                w.data(
                    &mut s,
                    &format!("fig5e-{}", f.whisker),
                    &Table::new()
                        .with("time_s", f.time.clone())
                        .with("front_distance_m", f.distance.clone())
                        .with("fit_distance_m", fit),
                )?;
            }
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
                &format!(
                    "Fig. 6A, base torque (ε = {}, V = {:.1} cm/s)",
                    p.contact_fig6,
                    p.velocity_fig6ab * 100.0
                ),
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
            s.panels
                .push(w.save("fig6a", "Base torque and its quasi-static part", &a)?);
            s.panels
                .push(w.save("fig6b", "dM/dt; dashed lines at t(Ṁ+) and t(Ṁ−)", &b)?);
            w.data(
                &mut s,
                "fig6ab",
                &Table::new()
                    .with("time_s", tr.time.clone())
                    .with("torque_Nm", tr.torque.clone())
                    .with("torque_qs_Nm", tr.torque_qs.clone())
                    .with("mdot_Nm_per_s", tr.mdot.clone()),
            )?;
        }
        Figure::Fig6cd => {
            let sw = data.fig6cd.as_ref().ok_or_else(|| missing(fig))?;
            s.title = "Fig. 6C–D: ΔṀ and the delays vs V".into();
            // The model is linear in V: the fit's standard error only measures rounding, so it is
            // not printed as an uncertainty.
            let exact = sw.fit.slope_stderr <= 1e-9 * sw.fit.slope.abs();
            s.paragraphs.push(format!(
                "Artificial whisker, ε = {}, {} velocities; ΔṀ = ρV through the origin gives ρ = {:.4} N{} \
                 (paper: 3.94 ± 0.07 N). The model is linear in V, so the delays do not depend on V.",
                p.contact_fig6,
                sw.velocity.len(),
                sw.fit.slope,
                if exact {
                    ", exactly: ΔṀ is proportional to V in the model".to_string()
                } else {
                    format!(" ± {:.1e} N", sw.fit.slope_stderr)
                }
            ));
            let dm: Vec<f64> = sw.metrics.iter().map(|m| m.delta_mdot).collect();
            let fit: Vec<f64> = sw.velocity.iter().map(|&v| sw.fit.predict(v)).collect();
            let c = LinePlot::new(
                &format!("Fig. 6C, ΔṀ vs V (ε = {})", p.contact_fig6),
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
                &format!("Fig. 6D, delays vs V (ε = {})", p.contact_fig6),
                "object velocity V (m/s)",
                "delay after the shock (ms)",
            )
            .with(Series::points("t(Ṁ+)", sw.velocity.clone(), tp))
            .with(Series::points("t(Ṁ−)", sw.velocity.clone(), tm));
            s.panels
                .push(w.save("fig6c", "ΔṀ vs V with the fit ρV", &c)?);
            s.panels.push(w.save("fig6d", "t(Ṁ+) and t(Ṁ−) vs V", &d)?);
            w.data(
                &mut s,
                "fig6cd",
                &metrics_table("velocity_m_per_s", &sw.velocity, &sw.metrics),
            )?;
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
            let get = |f: fn(&vibrissa::signal::shock_metrics::ShockMetrics) -> f64| -> Vec<f64> {
                sw.metrics.iter().map(f).collect()
            };
            let a = LinePlot::new(
                &format!("Fig. 7A, V = {} m/s", p.velocity_fig57),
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
                &format!("Fig. 7B, V = {} m/s", p.velocity_fig57),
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
            s.panels.push(w.save("fig7a", "ΔṀ, Ṁ+ and Ṁ− vs ε", &a)?);
            s.panels.push(w.save("fig7b", "t(Ṁ+) and t(Ṁ−) vs ε", &b)?);
            w.data(
                &mut s,
                "fig7",
                &metrics_table("contact_epsilon", &sw.contact, &sw.metrics),
            )?;
        }
        Figure::Fig8 => {
            let runs = data.fig8.as_deref().ok_or_else(|| missing(fig))?;
            fig8_section(w, p, runs, &mut s)?
        }
        Figure::Fig9 => fig9_section(w, p, &mut s)?,
        Figure::Fig10 => {
            let m = data.fig10.as_ref().ok_or_else(|| missing(fig))?;
            fig10_section(w, p, m, &mut s)?;
        }
        Figure::Validity => {
            let v = data.validity.as_ref().ok_or_else(|| missing(fig))?;
            validity_section(w, p, v, &mut s)?;
        }
        Figure::ExactDetection => {
            let e = data.exact_detection.as_ref().ok_or_else(|| missing(fig))?;
            exact_detection_section(w, p, e, &mut s)?;
        }
    }
    Ok(s)
}

/// Shock metrics over a swept variable, as table columns.
fn metrics_table(
    name: &str,
    x: &[f64],
    m: &[vibrissa::signal::shock_metrics::ShockMetrics],
) -> Table {
    let col =
        |f: fn(&vibrissa::signal::shock_metrics::ShockMetrics) -> f64| m.iter().map(f).collect();
    Table::new()
        .with(name, x.to_vec())
        .with("delta_mdot_Nm_per_s", col(|m| m.delta_mdot))
        .with("mdot_plus_Nm_per_s", col(|m| m.mdot_plus))
        .with("mdot_minus_Nm_per_s", col(|m| m.mdot_minus))
        .with("t_mdot_plus_s", col(|m| m.t_plus))
        .with("t_mdot_minus_s", col(|m| m.t_minus))
}

fn ms_text(t: Option<f64>) -> String {
    t.map_or("undetected".to_string(), |t| format!("{:.2} ms", t * 1e3))
}

/// Fig. 8B–D: the simulated approach at H1–H3: the base torque (shifted per H, as in the paper) with
/// the contact instants, the base angle, the PSD over 14.7 ms after the contacts beside the free
/// whisking PSD, and the spectrogram at H2.
fn fig8_section(
    w: &mut Writer,
    p: &Parameters,
    runs: &[ApproachRun],
    s: &mut Section,
) -> Result<(), ReproductionError> {
    let f = &p.fig8;
    s.title = "Fig. 8B–D: the whisking approach, from the time-domain simulator".into();
    s.paragraphs.push(format!(
        "Rat C1 whisks at {} Hz, {:.0}° while a point wedge at horizontal distance H approaches from where \
         the rigid whisker would meet it at {:.0}°, reaches the swept region at {} s and stops where it \
         is met at {:.0}° (Fig. 8A). Finite elements ({} elements, the whole whisker), unilateral plastic \
         contacts, small deflections (the wedge acts at radial distance H). A contact is counted as the \
         paper counts it: the bounces of one impact (contacts after less than a quarter cycle in air) \
         belong to it.",
        f.whisking.frequency,
        f.whisking.amplitude.to_degrees(),
        f.approach.0.to_degrees(),
        f.approach.1,
        f.approach.2.to_degrees(),
        f.elements
    ));
    for (r, h) in runs.iter().zip(["H1", "H2", "H3"]) {
        s.paragraphs.push(format!(
            "{h} = {:.2} cm: {} contacts (onsets {} s at φ_c = {}°; {} simulator events with the \
             bounces); f_w = {} Hz in free whisking, f0 = {} Hz after the contacts.",
            r.distance * 100.0,
            r.onsets.len(),
            r.onsets
                .iter()
                .map(|t| format!("{t:.3}"))
                .collect::<Vec<_>>()
                .join(", "),
            r.onset_angles
                .iter()
                .map(|a| format!("{:.1}", a.to_degrees()))
                .collect::<Vec<_>>()
                .join(", "),
            r.events,
            r.spectra.f_w.map_or("—".into(), |x| format!("{x:.1}")),
            r.spectra.f0.map_or("—".into(), |x| format!("{x:.0}")),
        ));
    }
    // B: torque, shifted by a multiple of the largest |M| as in the paper.
    let shift = runs
        .iter()
        .flat_map(|r| r.torque.iter())
        .fold(0.0f64, |m, x| m.max(x.abs()));
    let mut b = LinePlot::new(
        "Fig. 8B: base torque during the approach (curves shifted)",
        "time (s)",
        "base torque M (N m), shifted",
    );
    for (i, (r, h)) in runs.iter().zip(["H1", "H2", "H3"]).enumerate() {
        let off = 2.0 * shift * i as f64;
        b.series.push(Series::line(
            &format!("{h} (+{:.1e} N m)", off),
            r.time.clone(),
            r.torque.iter().map(|m| m + off).collect(),
        ));
        b.series.push(Series::points(
            &format!("contacts at {h}"),
            r.onsets.clone(),
            r.onsets
                .iter()
                .map(|t| {
                    let k = ((t * f.rate).round() as usize).min(r.torque.len() - 1);
                    r.torque[k] + off
                })
                .collect(),
        ));
    }
    s.panels.push(w.save(
        "fig8b",
        "Base torque M vs time at H1–H3, contacts marked",
        &b,
    )?);
    let mut angle = LinePlot::new(
        "Fig. 8B inset: base angle",
        "time (s)",
        "base angle φ (deg)",
    );
    if let Some(r) = runs.first() {
        angle.series.push(Series::line(
            "φ",
            r.time.clone(),
            r.angle.iter().map(|a| a.to_degrees()).collect(),
        ));
        angle.vlines = r.onsets.clone();
    }
    s.panels.push(w.save(
        "fig8b-angle",
        "Base angle φ(t) (contacts at H1 dashed)",
        &angle,
    )?);
    // C: PSDs up to 2 kHz, log scale.
    let mut c = LinePlot::new(
        "Fig. 8C: PSD over 14.7 ms after the contacts, and in free whisking",
        "frequency (Hz)",
        "log10 PSD of M (N² m²/Hz)",
    );
    c.vlines = vec![80.0, 1000.0];
    let keep = |f: &[f64], y: &[f64]| -> (Vec<f64>, Vec<f64>) {
        f.iter()
            .zip(y)
            .filter(|(f, y)| **f > 0.0 && **f <= 2000.0 && **y > 0.0)
            .map(|(f, y)| (*f, y.log10()))
            .unzip()
    };
    if let Some(r) = runs.get(1) {
        let (x, y) = keep(&r.spectra.f, &r.spectra.free_psd);
        c.series.push(Series::line("free whisking (H2 run)", x, y));
    }
    let mut table = Table::new();
    if let Some(r) = runs.first() {
        table = table.with("frequency_Hz", r.spectra.f.clone());
        table = table.with("psd_free_Nm2_per_Hz", r.spectra.free_psd.clone());
    }
    for (r, h) in runs.iter().zip(["H1", "H2", "H3"]) {
        if let Some(psd) = &r.spectra.contact_psd {
            let (x, y) = keep(&r.spectra.f, psd);
            c.series
                .push(Series::line(&format!("after contacts, {h}"), x, y));
            if table.rows() == psd.len() {
                table = table.with(&format!("psd_contact_{h}_Nm2_per_Hz"), psd.clone());
            }
        }
    }
    s.panels.push(w.save(
        "fig8c",
        "PSD after the contacts (H1–H3) and in free whisking; dashed: 80 and 1000 Hz",
        &c,
    )?);
    w.data(s, "fig8c", &table)?;
    // D: spectrogram at H2, up to 2 kHz.
    if let Some(r) = runs.get(1) {
        let sp = &r.spectra.spectrogram;
        let rows: Vec<usize> = (0..sp.f.len()).filter(|&i| sp.f[i] <= 2000.0).collect();
        let y: Vec<f64> = rows.iter().map(|&i| sp.f[i]).collect();
        let z: Vec<f64> = rows
            .iter()
            .flat_map(|&i| sp.sxx[i].iter().map(|v| v.max(1e-40)))
            .collect();
        let mut d = Heatmap::new(
            "Fig. 8D: spectrogram of M at H2",
            "time (s)",
            "frequency (Hz)",
            "PSD (N² m²/Hz)",
            sp.t.clone(),
            y,
            z,
        );
        d.log_z = true;
        d.vlines = r.onsets.clone();
        s.panels.push(w.save_map(
            "fig8d",
            "Spectrogram of M at H2 (log colour), contacts dashed",
            &d,
        )?);
    }
    let mut tb = Table::new();
    if let Some(r) = runs.first() {
        tb = tb
            .with("time_s", r.time.clone())
            .with("angle_rad", r.angle.clone());
    }
    for (r, h) in runs.iter().zip(["H1", "H2", "H3"]) {
        if tb.rows() == r.torque.len() {
            tb = tb.with(&format!("torque_{h}_Nm"), r.torque.clone());
        }
    }
    w.data(s, "fig8b", &tb)?;
    Ok(())
}

/// Fig. 9: per contact an overview (one whisking period before to 0.9 after the onset) and a close-up
/// of the first milliseconds, both normalized by the free-whisking thresholds.
fn fig9_section(w: &mut Writer, p: &Parameters, s: &mut Section) -> Result<(), ReproductionError> {
    let f = reproduce::fig9(p)?;
    s.title = "Fig. 9: normalized total and band-passed torque at a contact".into();
    s.paragraphs.push(format!(
        "Rat C1 whisking at {} Hz, {:.0}° against a fixed object at ε = {:.3} (d = {} cm, H2 of \
         Fig. 8A), from the modal whisking-with-contact engine ({} + {} modes, {} Hz). σ_w = {:.3e} N·m \
         and σ_M̃ = {:.3e} N·m are the standard deviations over whole cycles of steady free whisking \
         (§3.4), M̃ the torque through the causal first-order 80–1000 Hz Butterworth band-pass. A \
         contact is detected when M/σ_w > {k}, resp. M̃/σ_M̃ > {k} (horizontal dashed line); the \
         vertical dashed lines mark the onset (at 0) and then τ_M and τ_M̃ when detected. The paper's \
         Fig. 9 is the measured approach experiment; this is the model's counterpart for one contact at \
         a time.",
        p.whisking.frequency,
        p.whisking.amplitude.to_degrees(),
        f.contact,
        p.fig9_distance * 100.0,
        p.map_modes,
        p.map_modes,
        p.map_rate,
        f.sigma_w,
        f.sigma_filtered,
        k = f.factor
    ));
    // The paper's contact ① (§3.4): near the end of the protraction, missed by the total torque and
    // caught by the band-passed torque. Say whether ours is.
    if let Some(c) = f.contacts.first() {
        let verdict = match (c.tau_total_s, c.tau_filtered_s) {
            (None, Some(_)) => {
                "as the paper's contact ①, it is missed by the total torque and detected \
                                by the band-passed torque"
            }
            (Some(_), Some(_)) => "unlike the paper's contact ①, both detectors detect it",
            (None, None) => "unlike the paper's contact ①, neither detector detects it",
            (Some(_), None) => "unlike the paper's contact ①, only the total torque detects it",
        };
        s.paragraphs.push(format!(
            "Contact 1 is met near the end of the protraction (φ_c/φ0 = {}): {verdict}.",
            c.phase
        ));
    }
    for (i, c) in f.contacts.iter().enumerate() {
        let n = i + 1;
        s.paragraphs.push(format!(
            "Contact {n} (φ_c/φ0 = {}): τ_M {}, τ_M̃ {}; the contact lasts {}.",
            c.phase,
            ms_text(c.tau_total_s),
            ms_text(c.tau_filtered_s),
            c.end_s
                .map_or("past the plotted window".to_string(), |e| format!(
                    "{:.1} ms",
                    e * 1e3
                ))
        ));
        let t = scaled(&c.time, 1e3);
        let mut marks = vec![0.0];
        marks.extend(c.tau_total_s.map(|x| x * 1e3));
        marks.extend(c.tau_filtered_s.map(|x| x * 1e3));
        let mut whole = LinePlot::new(
            &format!(
                "Fig. 9, contact {n}: φ_c/φ0 = {}, ε = {:.3}",
                c.phase, f.contact
            ),
            "time from the contact onset (ms)",
            "normalized torque (1)",
        )
        .with(Series::line("M/σ_w", t.clone(), c.torque.clone()))
        .with(Series::line("M̃/σ_M̃", t.clone(), c.filtered.clone()));
        whole.hlines = vec![f.factor];
        whole.vlines = marks.clone();
        // The close-up: 2 ms before the onset to 3 ms after the later detection (at least 8 ms).
        let last = c
            .tau_total_s
            .into_iter()
            .chain(c.tau_filtered_s)
            .fold(5e-3, f64::max);
        let hi = (last + 3e-3) * 1e3;
        let keep: Vec<usize> = (0..t.len())
            .filter(|&j| t[j] >= -2.0 && t[j] <= hi)
            .collect();
        let pick = |v: &[f64]| keep.iter().map(|&j| v[j]).collect::<Vec<_>>();
        let mut zoom = LinePlot::new(
            &format!("Fig. 9, contact {n}, close-up"),
            "time from the contact onset (ms)",
            "normalized torque (1)",
        )
        .with(Series::line("M/σ_w", pick(&t), pick(&c.torque)))
        .with(Series::line("M̃/σ_M̃", pick(&t), pick(&c.filtered)));
        zoom.hlines = vec![f.factor];
        zoom.vlines = marks;
        s.panels.push(w.save(
            &format!("fig9-{n}"),
            &format!(
                "Contact {n}, φ_c/φ0 = {}: M/σ_w and M̃/σ_M̃, threshold {} (dashed)",
                c.phase, f.factor
            ),
            &whole,
        )?);
        s.panels.push(w.save(
            &format!("fig9-{n}-zoom"),
            &format!("Contact {n}: close-up; dotted lines at the onset, τ_M and τ_M̃"),
            &zoom,
        )?);
        w.data(
            s,
            &format!("fig9-{n}"),
            &Table::new()
                .with("time_from_onset_s", c.time.clone())
                .with("torque_over_sigma_w", c.torque.clone())
                .with("filtered_over_sigma_filtered", c.filtered.clone()),
        )?;
    }
    Ok(())
}

/// Fig. 10A–B: the maps of τ_M and τ_M̃ (ms) with one colour range, white where undetected, the
/// Fig. 9 contacts marked.
fn fig10_section(
    w: &mut Writer,
    p: &Parameters,
    m: &reproduce::Fig10,
    s: &mut Section,
) -> Result<(), ReproductionError> {
    s.title = "Fig. 10A–B: detection-time maps".into();
    let (nc, np) = (m.grid.contacts.len(), m.grid.phases.len());
    let pct = |x: f64| x * 100.0;
    s.paragraphs.push(format!(
        "τ_M (M > 3σ_w) and τ_M̃ (M̃ > 3σ_M̃) over {nc} contacts ε × {np} phases φ_c/φ0 of rat C1 whisking \
         at {} Hz, {:.0}° ({} + {} modes, {} Hz); white: undetected before the contact ends. Detected: \
         {:.1} % of the cells with the total torque, {:.1} % with the band-passed torque. Median τ_M = \
         {:.3} ms (IQR {:.3} ms), median τ_M̃ = {:.3} ms (IQR {:.3} ms). The paper's maps (§3.4): more \
         white with the total torque, and an almost flat τ_M̃. Marks: the Fig. 9 contacts.",
        p.whisking.frequency,
        p.whisking.amplitude.to_degrees(),
        p.map_modes,
        p.map_modes,
        p.map_rate,
        pct(m.total.detected_fraction),
        pct(m.filtered.detected_fraction),
        m.total.median_s * 1e3,
        m.total.iqr_s * 1e3,
        m.filtered.median_s * 1e3,
        m.filtered.iqr_s * 1e3,
    ));
    // x = ε, y = φ_c/φ0: z[ip·nc + ic]; cells are contact-major (ic·np + ip).
    let z = |pick: fn(&vibrissa::map::CellResult) -> Option<f64>| {
        let mut z = vec![f64::NAN; nc * np];
        for (k, r) in m.cells.iter().enumerate() {
            z[(k % np) * nc + k / np] = pick(r).map_or(f64::NAN, |t| t * 1e3);
        }
        z
    };
    let zt = z(|r| r.tau_total_s);
    let zf = z(|r| r.tau_filtered_s);
    let (lo, hi) = zt
        .iter()
        .chain(&zf)
        .copied()
        .filter(|v| v.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
            (a.min(v), b.max(v))
        });
    let range = lo
        .is_finite()
        .then_some((lo, if hi > lo { hi } else { lo + 1e-3 }));
    let eps9 = reproduce::fig9_contact(p)?;
    let marks = Series::points(
        "Fig. 9 contacts",
        vec![eps9; p.fig9_phases.len()],
        p.fig9_phases.to_vec(),
    );
    for (name, title, z) in [
        ("fig10a", "Fig. 10A, τ_M: M > 3σ_w", zt),
        ("fig10b", "Fig. 10B, τ_M̃: M̃ > 3σ_M̃", zf),
    ] {
        let mut h = Heatmap::new(
            title,
            "contact ε (1)",
            "φ_c/φ0 (1)",
            "τ (ms)",
            m.grid.contacts.clone(),
            m.grid.phases.clone(),
            z,
        );
        h.z_range = range;
        h.overlay = vec![marks.clone()];
        s.panels.push(w.save_map(
            name,
            &format!("{title}; colour bar in ms, white where undetected"),
            &h,
        )?);
    }
    // The map's own file format (`vibrissa map`): an undetected cell has an empty τ field.
    let path = w.dir.join("fig10.csv");
    crate::map_table::write_map(&path, &m.cells)?;
    w.files.push(path);
    s.paragraphs.push(format!(
        "Data: fig10.csv ({}, the format of `vibrissa map`: an undetected cell has an empty τ field).",
        crate::map_table::HEADER.replace(',', ", ")
    ));
    Ok(())
}

/// Beyond the paper: the detection times with exact geometry, straight and curved, beside the modal
/// map: τ maps (ms) and the shift maps (exact − modal, ms), the shifts' statistics, the CSV.
fn exact_detection_section(
    w: &mut Writer,
    p: &Parameters,
    e: &reproduce::ExactDetection,
    s: &mut Section,
) -> Result<(), ReproductionError> {
    let (nc, np) = (e.grid.contacts.len(), e.grid.phases.len());
    let fs = p.map_rate;
    s.title = "Beyond the paper: detection times with exact geometry".into();
    s.paragraphs.push(format!(
        "τ_M and τ_M̃ of rat C1 whisking at {} Hz, {:.0}° ({} Hz; the detectors of Fig. 10) on {nc} \
         contacts ε = {}–{} × {np} phases φ_c/φ0 = {}–{} — coarser than Fig. 10's grid because the \
         exact simulator costs about 0.1 s per cell — from the paper's modal engine and from the \
         exact-geometry engine (`map --engine exact`, {} segments: large deflections, the object a \
         fixed pole where the rigid whisker meets it at φ_c, sliding frictionless contact, unilateral \
         with bounces) for a straight whisker and a curved one, y = a·x² with a = {} /m (within the \
         range of parabolic fits of rat whiskers, Towal et al. 2011, Quist & Hartmann 2012; a value \
         from that range, not a measurement of C1, and not checked against those papers' tables). \
         The shift is exact − modal on the cells both detect; one sample is {:.3} ms. The shift \
         mixes two effects: the whole whisker with unilateral contacts (which the fem engine alone \
         already shows, docs/simulator.md) and the geometry.",
        p.whisking.frequency,
        p.whisking.amplitude.to_degrees(),
        fs,
        e.grid.contacts.first().copied().unwrap_or(f64::NAN),
        e.grid.contacts.last().copied().unwrap_or(f64::NAN),
        e.grid.phases.first().copied().unwrap_or(f64::NAN),
        e.grid.phases.last().copied().unwrap_or(f64::NAN),
        p.exact_map_elements,
        p.exact_rest_curvature,
        1e3 / fs,
    ));
    let ms = |x: f64| x * 1e3;
    for m in &e.exact {
        let shape = if m.rest_curvature == 0.0 {
            "straight".to_string()
        } else {
            format!("curved (a = {} /m)", m.rest_curvature)
        };
        for (name, sh) in [("τ_M", &m.total), ("τ_M̃", &m.filtered)] {
            s.paragraphs.push(format!(
                "{shape}, {name}: median shift {:.3} ms, worst {:.3} ms, {:.1} % of the {} cells both                  detect moved by more than one sample; detected only by the exact engine: {}, only by                  the modal one: {}.",
                ms(sh.median_s),
                ms(sh.worst_s),
                sh.moved_fraction * 100.0,
                sh.both,
                sh.only_here,
                sh.only_reference
            ));
        }
    }
    // x = ε, y = φ_c/φ0: z[ip·nc + ic]; cells are contact-major (ic·np + ip).
    let z = |cells: &[vibrissa::map::CellResult], total: bool| {
        let mut z = vec![f64::NAN; nc * np];
        for (k, r) in cells.iter().enumerate() {
            let t = if total {
                r.tau_total_s
            } else {
                r.tau_filtered_s
            };
            z[(k % np) * nc + k / np] = t.map_or(f64::NAN, |t| t * 1e3);
        }
        z
    };
    let heatmap = |title: &str, label: &str, z: Vec<f64>| {
        Heatmap::new(
            title,
            "contact ε (1)",
            "φ_c/φ0 (1)",
            label,
            e.grid.contacts.clone(),
            e.grid.phases.clone(),
            z,
        )
    };
    let mut table = Table::new()
        .with("contact", e.modal.iter().map(|r| r.cell.contact).collect())
        .with("phase", e.modal.iter().map(|r| r.cell.phase).collect());
    let col = |cells: &[vibrissa::map::CellResult], total: bool| -> Vec<f64> {
        cells
            .iter()
            .map(|r| {
                let t = if total {
                    r.tau_total_s
                } else {
                    r.tau_filtered_s
                };
                t.unwrap_or(f64::NAN)
            })
            .collect()
    };
    table = table
        .with("modal_tau_total_s", col(&e.modal, true))
        .with("modal_tau_filtered_s", col(&e.modal, false));
    for (total, tag, what) in [(true, "total", "τ_M"), (false, "filtered", "τ_M̃")] {
        let reference = z(&e.modal, total);
        let h = heatmap(
            &format!("modal engine (paper), {what}"),
            "τ (ms)",
            reference.clone(),
        );
        s.panels.push(w.save_map(
            &format!("fig10-exact-modal-{tag}"),
            &format!("{what} of the modal engine on this grid; white: undetected"),
            &h,
        )?);
        for m in &e.exact {
            let key = if m.rest_curvature == 0.0 {
                "straight".to_string()
            } else {
                "curved".to_string()
            };
            let shape = if m.rest_curvature == 0.0 {
                "straight whisker".to_string()
            } else {
                format!("a = {} /m", m.rest_curvature)
            };
            let zx = z(&m.cells, total);
            let diff: Vec<f64> = zx.iter().zip(&reference).map(|(a, b)| a - b).collect();
            let h = heatmap(&format!("exact geometry, {shape}, {what}"), "τ (ms)", zx);
            s.panels.push(w.save_map(
                &format!("fig10-exact-{key}-{tag}"),
                &format!(
                    "{what} of the exact engine, {shape}, {}° whisking; white: undetected",
                    p.whisking.amplitude.to_degrees()
                ),
                &h,
            )?);
            let h = heatmap(
                &format!("shift, {shape}, {what}: exact − modal"),
                "Δτ (ms)",
                diff,
            );
            s.panels.push(w.save_map(
                &format!("fig10-exact-{key}-{tag}-shift"),
                &format!("{what} exact − modal (ms), {shape}; white: undetected by either engine"),
                &h,
            )?);
            table = table.with(&format!("{key}_tau_{tag}_s"), col(&m.cells, total));
        }
    }
    w.data(s, "fig10-exact", &table)?;
    Ok(())
}

/// Beyond the paper: M_elastica/M_linear over (d/L, φ) for each preset, white past the slip, with
/// the 5 % and 10 % error curves and the slip curve over it; the map and the thresholds as CSV.
fn validity_section(
    w: &mut Writer,
    p: &Parameters,
    v: &reproduce::Validity,
    s: &mut Section,
) -> Result<(), ReproductionError> {
    use vibrissa::elastica::ERROR_LEVELS;
    let pct = |level: f64| level * 100.0;
    s.title = "Beyond the paper: where the linear model holds".into();
    let (d0, d1) = (
        p.validity_d.first().copied().unwrap_or(f64::NAN),
        p.validity_d.last().copied().unwrap_or(f64::NAN),
    );
    let (r0, r1, nr) = p.validity_rotations;
    s.paragraphs.push(format!(
        "The ratio of the base torque of the planar elastica (large deflections, the contact sliding \
         along the deformed whisker; docs/model.md §10) to Table 2's rotating-whisker law M_linear = \
         (3Eπb⁴/4)(1/d − α/b)·φ, for the straight cone of uniform modulus rotating against a \
         frictionless pole at distance d on its rest line, over {} distances d/L = {d0}–{d1} and {nr} \
         rotations φ = {r0}–{r1} rad past the first touch. White: past the slip, where the equilibrium \
         branch folds and the whisker snaps past the pole. Lines: the rotations at which \
         |M_elastica/M_linear − 1| reaches {:.0} % and {:.0} %, and the slip. The paper has no such figure: \
         its model is the linear one throughout; there is no paper value to compare with.",
        p.validity_d.len(),
        pct(ERROR_LEVELS[0]),
        pct(ERROR_LEVELS[1]),
    ));
    // Whether the two presets give the same map, measured, not assumed.
    let pd = &v.presets;
    let cells: usize = v.maps.iter().map(|m| m.map.ratio.len()).min().unwrap_or(0);
    s.paragraphs.push(if pd.mismatched == 0 && pd.ratio <= 1e-6 && pd.thresholds <= 1e-6 {
        format!(
            "The two presets give the same map: over the {cells} cells their ratios differ by at most \
             {:.1e} (relative), their 5 %, 10 % and slip rotations by at most {:.1e}. For a straight \
             cone of uniform modulus the ratio can depend only on d/L and s_tip (E and b scale out, \
             EI ∝ s⁴ is self-similar), and the presets have s_tip = {} (artificial) and {} (rat C1); \
             the panels are drawn for both.",
            pd.ratio,
            pd.thresholds,
            Whisker::artificial().s_tip(),
            Whisker::rat_c1().s_tip()
        )
    } else {
        format!(
            "The two presets give different maps: their ratios differ by up to {:.1e} (relative), \
             their 5 %, 10 % and slip rotations by up to {:.1e}, and {} cells or thresholds exist in \
             one map only.",
            pd.ratio, pd.thresholds, pd.mismatched
        )
    });
    let deg = |x: Option<f64>| {
        x.map_or("not reached before the slip".to_string(), |x| {
            format!("{x:.3} rad ({:.1}°)", x.to_degrees())
        })
    };
    let contacts: Vec<String> = v
        .contacts
        .rows
        .iter()
        .zip(["H1", "H2", "H3"])
        .map(|(r, h)| {
            format!(
                "{h} (d/L = {:.3}): 5 % at {}, 10 % at {}, slip at {}",
                r.d_over_l,
                deg(r.rotation_at_error[0]),
                deg(r.rotation_at_error[1]),
                deg(r.slip.map(|s| s.0))
            )
        })
        .collect();
    s.paragraphs.push(format!(
        "At the distances of the paper's whisking contacts (rat C1, Fig. 8A), where a contact can go on \
         rotating up to 2φ0 = {:.3} rad ({:.0}°) past its touch: {}.",
        2.0 * p.whisking.amplitude,
        2.0 * p.whisking.amplitude.to_degrees(),
        contacts.join("; ")
    ));
    // One colour range for both panels, resolving the errors up to twice the larger level (the
    // ratio falls far lower near the slip: those cells take the end colour).
    let floor = 1.0 - 2.0 * ERROR_LEVELS[1];
    let range = Some((floor, 1.0));
    for m in &v.maps {
        let map = &m.map;
        let (nd, nphi) = (map.d_over_l.len(), map.rotations.len());
        // x = d/L, y = φ: z[iφ·nd + id]; the map is d-major (id·nφ + iφ).
        let mut z = vec![f64::NAN; nd * nphi];
        for (k, &r) in map.ratio.iter().enumerate() {
            z[(k % nphi) * nd + k / nphi] = r;
        }
        let curve = |f: &dyn Fn(&vibrissa::elastica::ValidityRow) -> Option<f64>| -> Vec<f64> {
            map.rows.iter().map(|r| f(r).unwrap_or(f64::NAN)).collect()
        };
        let mut h = Heatmap::new(
            &format!("Linear model's range, {}: M_elastica / M_linear", m.whisker),
            "pole distance d/L (1)",
            "rotation past the first touch φ (rad)",
            "M_elastica / M_linear (1)",
            map.d_over_l.clone(),
            map.rotations.clone(),
            z,
        );
        h.z_range = range;
        h.overlay = vec![
            Series::line(
                &format!("{:.0} % error", pct(ERROR_LEVELS[0])),
                map.d_over_l.clone(),
                curve(&|r| r.rotation_at_error[0]),
            ),
            Series::line(
                &format!("{:.0} % error", pct(ERROR_LEVELS[1])),
                map.d_over_l.clone(),
                curve(&|r| r.rotation_at_error[1]),
            ),
            Series::line(
                "slip (fold)",
                map.d_over_l.clone(),
                curve(&|r| r.slip.map(|s| s.0)),
            ),
        ];
        let name = format!("validity-{}", m.whisker);
        s.panels.push(w.save_map(
            &name,
            &format!(
                "{}: M_elastica/M_linear over d/L × φ (colours saturate below {floor:.1}), white past \
                 the slip; lines at {:.0} % and {:.0} % error and at the slip",
                m.whisker,
                pct(ERROR_LEVELS[0]),
                pct(ERROR_LEVELS[1])
            ),
            &h,
        )?);
    }
    for m in &v.maps {
        let name = format!("validity-{}", m.whisker);
        w.data(s, &name, &crate::validity::map_table(&m.map))?;
        w.data(
            s,
            &format!("{name}-thresholds"),
            &crate::validity::thresholds_table(&m.map),
        )?;
    }
    s.paragraphs.push(
        "In the data, NaN marks a cell past the slip (torque_ratio) and a level not reached before \
         the slip (the threshold tables); summary.json holds the thresholds with the slip's reason \
         (fold or tip)."
            .into(),
    );
    Ok(())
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
    // The paper's value; rows without one are judged by an inequality alone.
    let p = c.paper.unwrap_or(f64::NAN);
    let paper = match (c.paper, c.tolerance) {
        (Some(_), Tolerance::ErrorBar(e)) => match c.unit {
            "s" => format!("{:.2} ± {:.2} ms", p * 1e3, e * 1e3),
            "N·m²" => format!("({:.1} ± {:.1})·10⁻⁴ N·m²", p * 1e4, e * 1e4),
            "1" => format!("{p} ± {e}"),
            u => format!("{p} ± {e} {u}"),
        },
        (Some(_), Tolerance::Factor(_)) => format!("~{}", show(p, c.unit)),
        (Some(_), Tolerance::Rounding(_)) => format!("{} (expected)", show(p, c.unit)),
        (Some(_), Tolerance::Above(_)) => format!("> {}", show(p, c.unit)),
        (Some(_), Tolerance::Below(_)) => format!("< {}", show(p, c.unit)),
        (None, _) => "no number (an inequality)".to_string(),
    };
    let verdict = match (c.agrees(), c.tolerance) {
        (true, Tolerance::ErrorBar(_)) => "agrees within the error bar".to_string(),
        (false, Tolerance::ErrorBar(e)) => {
            format!("does not agree: {:+.1} error bars off", (c.ours - p) / e)
        }
        (true, Tolerance::Factor(f)) => format!("agrees (within a factor {f} of “~”)"),
        (false, Tolerance::Factor(f)) => {
            format!("does not agree (more than a factor {f} from “~”)")
        }
        (true, Tolerance::Rounding(_)) => "agrees to the printed digits".to_string(),
        (false, Tolerance::Rounding(_)) => "does not agree to the printed digits".to_string(),
        (ok, Tolerance::Above(b) | Tolerance::Below(b)) => format!(
            "{} the stated inequality (ours {} {})",
            if ok {
                "agrees with"
            } else {
                "does not agree: fails"
            },
            if matches!(c.tolerance, Tolerance::Above(_)) {
                ">"
            } else {
                "<"
            },
            show(b, c.unit)
        ),
    };
    Row {
        quantity: c.quantity.clone(),
        paper,
        ours: show(c.ours, c.unit),
        verdict,
        note: c.note.clone(),
    }
}

fn summary(
    rows: &[Comparison],
    p: &Parameters,
    figs: &[Figure],
    quick: bool,
    map: Option<&reproduce::Fig10>,
    validity: Option<&reproduce::Validity>,
    exact: Option<&reproduce::ExactDetection>,
) -> serde_json::Value {
    let shift = |s: &reproduce::Shift| {
        json!({
            "median_s": num(s.median_s),
            "worst_s": num(s.worst_s),
            "moved_more_than_a_sample_fraction": num(s.moved_fraction),
            "both_detected": s.both,
            "only_exact": s.only_here,
            "only_modal": s.only_reference,
        })
    };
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
            "paper": r.paper.map(num),
            "tolerance_kind": r.tolerance.kind(),
            "tolerance": num(r.tolerance.value()),
            "ours": num(r.ours),
            "agrees": r.agrees(),
        })).collect::<Vec<_>>(),
        "detection_map": map.map(|map| json!({
            "cells": map.cells.len(),
            "contacts": map.grid.contacts.len(),
            "phases": map.grid.phases.len(),
            "sigma_w_Nm": num(map.sigma_w),
            "sigma_filtered_Nm": num(map.sigma_filtered),
            "detected_fraction_total": num(map.total.detected_fraction),
            "detected_fraction_filtered": num(map.filtered.detected_fraction),
            "tau_total_median_s": num(map.total.median_s),
            "tau_total_iqr_s": num(map.total.iqr_s),
            "tau_filtered_median_s": num(map.filtered.median_s),
            "tau_filtered_iqr_s": num(map.filtered.iqr_s),
        })),
        "validity": validity.map(|v| json!({
            "presets": v.maps.iter().map(|m| json!({
                "whisker": m.whisker,
                "thresholds": crate::validity::thresholds_json(&m.map),
            })).collect::<Vec<_>>(),
            "contacts_rat_c1": crate::validity::thresholds_json(&v.contacts),
            "preset_difference": {
                "ratio_max_relative": num(v.presets.ratio),
                "thresholds_max_relative": num(v.presets.thresholds),
                "mismatched": v.presets.mismatched,
            },
        })),
        "exact_detection": exact.map(|e| json!({
            "contacts": e.grid.contacts.len(),
            "phases": e.grid.phases.len(),
            "maps": e.exact.iter().map(|m| json!({
                "rest_curvature_per_m": num(m.rest_curvature),
                "sigma_w_Nm": num(m.sigma_w),
                "tau_total_shift": shift(&m.total),
                "tau_filtered_shift": shift(&m.filtered),
            })).collect::<Vec<_>>(),
        })),
        "parameters": p.describe().into_iter().map(|(k, v)| json!({"name": k, "value": v})).collect::<Vec<_>>(),
    })
}

/// A float for JSON: NaN and infinities become null (JSON has no such numbers).
fn num(x: f64) -> serde_json::Value {
    serde_json::Number::from_f64(x).map_or(serde_json::Value::Null, serde_json::Value::Number)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_library_error_stays_in_the_chain_and_keeps_its_input_verdict() {
        let bad = ReproductionError::from(vibrissa::Error::InvalidParameter {
            name: "contact".into(),
            value: "2".into(),
            expected: "in (0.05, 1)".into(),
        });
        assert!(bad.is_invalid_input());
        // The CLI finds the exit status by walking the source chain: the library's error must be in it.
        let source = std::error::Error::source(&bad).expect("a source");
        assert!(source.downcast_ref::<vibrissa::Error>().is_some());
        assert_eq!(bad.to_string(), source.to_string());
    }

    #[test]
    fn writes_the_selected_figures_and_lists_every_file() {
        let dir = tempfile::tempdir().unwrap();
        let out = dir.path().join("report");
        let calls = std::cell::RefCell::new(Vec::new());
        let written = write_reproduction(&out, &[Figure::Fig4d], true, &|done, total, stage| {
            calls.borrow_mut().push((done, total, stage.to_string()));
        })
        .unwrap();
        let calls = calls.into_inner();
        assert_eq!(calls.first(), Some(&(0, 3, "paper numbers".to_string())));
        assert_eq!(calls.last(), Some(&(3, 3, "done".to_string())));
        assert_eq!(written.index, out.join("index.html"));
        for f in [
            "fig4d.png",
            "fig4d.svg",
            "fig4d.csv",
            "fig4d-points.csv",
            "report.md",
        ] {
            assert!(
                written.files.contains(&out.join(f)),
                "{f}: {:?}",
                written.files
            );
        }
        assert!(
            written.files.iter().all(|f| f.is_file()),
            "{:?}",
            written.files
        );
        // The returned summary is the file's content (compared as text: parsing the file back
        // would round some floats differently).
        let on_disk = std::fs::read_to_string(out.join("summary.json")).unwrap();
        let returned = serde_json::to_string_pretty(&written.summary).unwrap();
        assert_eq!(on_disk, format!("{returned}\n"));
        assert_eq!(written.summary["figures"], json!(["fig4d"]));
    }
}
