//! `vibrissa elastica`: the quasi-static planar elastica of the whisker rotated against a
//! frictionless pole (large deflections, sliding contact, rest curvature, slip; issue 16), and the
//! map of where the linear model (Table 2's rotating law) holds.

use crate::cli_error::usage;
use crate::output::{emit, num};
use crate::units::{Dim, parse};
use crate::whisker_arg::WhiskerArgs;
use serde_json::{Value, json};
use std::path::PathBuf;
use vibrissa::Whisker;
use vibrissa::elastica::{
    ElasticaOptions, LinearValidity, Phase, Pose, RestShape, Rod, RotationPath, linear_validity,
};
use vibrissa::fem::Modulus;
use vibrissa_io::plot::{LinePlot, Series, save_line_plot};
use vibrissa_io::validity::{map_table, slip_reason_name, thresholds_json};
use vibrissa_io::{Table, write_table};

/// Flags of `vibrissa elastica`.
#[derive(clap::Args)]
pub struct Args {
    #[command(flatten)]
    whisker: WhiskerArgs,
    /// The pole's position X,Y (m, or with units: `2cm,0.3cm`), with the base at the origin and the
    /// rest whisker's base tangent along +x at angle 0.
    #[arg(
        long,
        value_name = "X,Y",
        allow_hyphen_values = true,
        required_unless_present = "validity_map"
    )]
    pole: Option<String>,
    /// The base angle (rad, or `10deg`; counterclockwise, toward +y), or N angles A0:A1:N evenly
    /// from A0 to A1.
    #[arg(
        long,
        value_name = "A|A0:A1:N",
        allow_hyphen_values = true,
        required_unless_present = "validity_map"
    )]
    angle: Option<String>,
    /// Rest curvature: the a of the rest shape y = a x^2 (1/m); a > 0 bends toward +y, 0 is straight.
    #[arg(long, value_name = "A", default_value = "0", value_parser = crate::units::number, allow_hyphen_values = true)]
    rest_curvature: f64,
    /// Young's modulus varying linearly along s: E(tip)/E(base) = R at the virtual tip s = 0,
    /// e(s) = R + (1 - R) s (the experiment files' `model.modulus_tip_ratio`); finite and > 0.
    #[arg(long, value_name = "R", default_value = "1", value_parser = crate::units::number)]
    modulus_tip_ratio: f64,
    /// Runge-Kutta steps from the base to the contact, in 8..=100000.
    #[arg(long, default_value_t = 256)]
    steps: usize,
    /// Write the deformed shapes as CSV (angle_rad, arc_m, x_m, y_m, tangent_rad; one block per angle).
    #[arg(long, value_name = "OUT.csv")]
    shape: Option<PathBuf>,
    /// Plot the deformed shapes and the pole (PNG or SVG).
    #[arg(long, value_name = "OUT.png")]
    plot: Option<PathBuf>,
    /// Instead of one pole: the map of M_elastica/M_linear over (d/L, rotation past the first touch)
    /// for the whisker's straight cone (CSV: d_over_L, rotation_rad, torque_ratio), and the rotations
    /// at which the linear model's error passes 5 % and 10 %.
    #[arg(long, value_name = "OUT.csv", conflicts_with_all = ["pole", "angle", "shape", "plot"])]
    validity_map: Option<PathBuf>,
    /// Print a JSON summary.
    #[arg(long)]
    json: bool,
}

/// The pole distances d/L of the validity map.
const MAP_D: [f64; 18] = [
    0.05, 0.1, 0.15, 0.2, 0.25, 0.3, 0.35, 0.4, 0.45, 0.5, 0.55, 0.6, 0.65, 0.7, 0.75, 0.8, 0.85,
    0.9,
];
/// The rotations of the validity map: 0.005 to 0.6 rad in steps of 0.005.
const MAP_ROTATIONS: usize = 120;
const MAP_STEP: f64 = 0.005;
/// Most angles of one run.
const MAX_ANGLES: usize = 100_000;

pub fn run(a: &Args) -> anyhow::Result<()> {
    crate::args::check_outputs(&[
        a.shape.as_deref(),
        a.plot.as_deref(),
        a.validity_map.as_deref(),
    ])?;
    let w = a.whisker.load()?;
    let options = ElasticaOptions {
        steps: a.steps,
        ..ElasticaOptions::default()
    };
    options.validate()?;
    if let Some(path) = &a.validity_map {
        return run_validity(a, &w, &options, path);
    }
    let pole = parse_pole(a.pole.as_deref().unwrap_or_default())?;
    let (angles, range) = parse_angles(a.angle.as_deref().unwrap_or_default())?;
    let rest = RestShape::parabola(a.rest_curvature)?;
    let r = a.modulus_tip_ratio;
    if !(r.is_finite() && r > 0.0) {
        return Err(usage(format!(
            "invalid --modulus-tip-ratio {r}: must be finite and > 0 (E(tip)/E(base))"
        )));
    }
    let modulus = if r == 1.0 {
        Modulus::Uniform
    } else {
        Modulus::profile(move |s| r + (1.0 - r) * s)
    };
    let rod = Rod::whisker(&w, modulus, rest)?;
    let path = rod.rotation(pole, &angles, &options)?;
    if let Some(out) = &a.shape {
        write_table(out, &shape_table(&path))?;
    }
    if let Some(out) = &a.plot {
        save_line_plot(out, &shape_plot(&path))?;
    }
    let (v, text) = summary(&path, range);
    emit(a.json, &v, &text)
}

/// `X,Y`, each a length.
fn parse_pole(text: &str) -> anyhow::Result<[f64; 2]> {
    let parts: Vec<&str> = text.split(',').collect();
    let bad = || {
        usage(format!(
            "invalid --pole '{text}': expected X,Y (two lengths in m, or with units)"
        ))
    };
    if parts.len() != 2 {
        return Err(bad());
    }
    let x = parse(parts[0], Dim::Length).map_err(|_| bad())?;
    let y = parse(parts[1], Dim::Length).map_err(|_| bad())?;
    if !(x.is_finite() && y.is_finite()) {
        return Err(bad());
    }
    Ok([x, y])
}

/// `A` or `A0:A1:N`; true for a range.
fn parse_angles(text: &str) -> anyhow::Result<(Vec<f64>, bool)> {
    let parts: Vec<&str> = text.split(':').collect();
    let angle = |t: &str| -> anyhow::Result<f64> {
        match parse(t, Dim::Angle) {
            Ok(v) if v.is_finite() && v.abs() <= std::f64::consts::PI => Ok(v),
            _ => Err(usage(format!(
                "invalid --angle '{text}': '{t}' is not an angle in [-π, π] rad (or with a unit: 10deg)"
            ))),
        }
    };
    match parts.as_slice() {
        [one] => Ok((vec![angle(one)?], false)),
        [a0, a1, n] => {
            let (a0, a1) = (angle(a0)?, angle(a1)?);
            let n: usize = match n.trim().parse() {
                Ok(n) if (2..=MAX_ANGLES).contains(&n) => n,
                _ => {
                    return Err(usage(format!(
                        "invalid --angle '{text}': N = '{n}' must be an integer in 2..={MAX_ANGLES}"
                    )));
                }
            };
            let step = (a1 - a0) / (n - 1) as f64;
            Ok(((0..n).map(|k| a0 + k as f64 * step).collect(), true))
        }
        _ => Err(usage(format!(
            "invalid --angle '{text}': expected one angle A or a range A0:A1:N"
        ))),
    }
}

fn phase_name(p: Phase) -> &'static str {
    match p {
        Phase::Free => "free",
        Phase::Contact => "contact",
        Phase::Slipped => "slipped",
    }
}

/// The per-angle quantities of a pose: angle, torque, F_x, F_y, contact force, arc, s (NaN when
/// not in contact), and slipped.
fn pose_values(p: &Pose) -> ([f64; 7], bool) {
    let c = p.contact.as_ref();
    (
        [
            p.base_angle,
            p.torque,
            p.base_force[0],
            p.base_force[1],
            c.map_or(0.0, |c| c.force),
            c.map_or(f64::NAN, |c| c.arc),
            c.map_or(f64::NAN, |c| c.s),
        ],
        p.phase == Phase::Slipped,
    )
}

const KEYS: [&str; 7] = [
    "angle_rad",
    "torque_Nm",
    "force_x_N",
    "force_y_N",
    "contact_force_N",
    "contact_arc_m",
    "contact_s",
];

fn summary(path: &RotationPath, range: bool) -> (Value, String) {
    let rows: Vec<([f64; 7], bool)> = path.poses.iter().map(pose_values).collect();
    let mut v = json!({
        "pole_m": [num(path.pole[0]), num(path.pole[1])],
        "first_touch_rad": num(path.first_touch),
        "first_touch_arc_m": num(path.first_touch_arc),
        "slip": path.slip.map_or(Value::Null, |s| json!({
            "angle_rad": num(s.angle),
            "reason": slip_reason_name(s.reason),
            "torque_Nm": num(s.torque),
            "contact_arc_m": num(s.contact.arc),
            "contact_s": num(s.contact.s),
        })),
    });
    for (k, key) in KEYS.iter().enumerate() {
        v[*key] = if range {
            Value::Array(rows.iter().map(|r| num(r.0[k])).collect())
        } else {
            num(rows[0].0[k])
        };
    }
    let phases: Vec<Value> = path
        .poses
        .iter()
        .map(|p| phase_name(p.phase).into())
        .collect();
    let slipped: Vec<Value> = rows.iter().map(|r| r.1.into()).collect();
    let energy: Vec<Value> = path.poses.iter().map(|p| num(p.energy)).collect();
    if range {
        v["slipped"] = Value::Array(slipped);
        v["phase"] = Value::Array(phases);
        v["energy_J"] = Value::Array(energy);
    } else {
        v["slipped"] = slipped[0].clone();
        v["phase"] = phases[0].clone();
        v["energy_J"] = energy[0].clone();
    }
    let mut text = format!(
        "pole ({:.6e}, {:.6e}) m: first touch at {:.6} rad, arc {:.6e} m\n",
        path.pole[0], path.pole[1], path.first_touch, path.first_touch_arc
    );
    match path.slip {
        Some(s) => text.push_str(&format!(
            "slip at {:.6} rad ({}), contact arc {:.6e} m, torque {:.6e} N m\n",
            s.angle,
            slip_reason_name(s.reason),
            s.contact.arc,
            s.torque
        )),
        None => text.push_str("no slip within the traced rotation\n"),
    }
    text.push_str("angle_rad  phase    torque_Nm     force_x_N     force_y_N     contact_N     contact_arc_m  contact_s\n");
    for (r, p) in rows.iter().zip(&path.poses) {
        let [a, m, fx, fy, fc, arc, s] = r.0;
        text.push_str(&format!(
            "{a:<10.6} {:<8} {m:<13.6e} {fx:<13.6e} {fy:<13.6e} {fc:<13.6e} {arc:<14.6e} {s:.6}\n",
            phase_name(p.phase)
        ));
    }
    (v, text)
}

fn shape_table(path: &RotationPath) -> Table {
    let mut cols: [Vec<f64>; 5] = Default::default();
    for p in &path.poses {
        for q in &p.shape {
            for (c, x) in cols
                .iter_mut()
                .zip([p.base_angle, q.arc, q.x, q.y, q.angle])
            {
                c.push(x);
            }
        }
    }
    let [a, s, x, y, t] = cols;
    Table::new()
        .with("angle_rad", a)
        .with("arc_m", s)
        .with("x_m", x)
        .with("y_m", y)
        .with("tangent_rad", t)
}

/// Most shapes drawn in one plot (evenly chosen among the angles).
const PLOT_SHAPES: usize = 12;

fn shape_plot(path: &RotationPath) -> LinePlot {
    let mut p = LinePlot::new("Elastica against a frictionless pole", "x (m)", "y (m)");
    let n = path.poses.len();
    let picks: Vec<usize> = if n <= PLOT_SHAPES {
        (0..n).collect()
    } else {
        (0..PLOT_SHAPES)
            .map(|k| k * (n - 1) / (PLOT_SHAPES - 1))
            .collect()
    };
    for k in picks {
        let pose = &path.poses[k];
        p.series.push(Series::line(
            &format!("{:.4} rad ({})", pose.base_angle, phase_name(pose.phase)),
            pose.shape.iter().map(|q| q.x).collect(),
            pose.shape.iter().map(|q| q.y).collect(),
        ));
    }
    p.series.push(Series::points(
        "pole",
        vec![path.pole[0]],
        vec![path.pole[1]],
    ));
    p
}

fn run_validity(
    a: &Args,
    w: &Whisker,
    options: &ElasticaOptions,
    out: &std::path::Path,
) -> anyhow::Result<()> {
    if a.rest_curvature != 0.0 || a.modulus_tip_ratio != 1.0 {
        return Err(usage(
            "--validity-map compares with the linear model of the straight, uniform cone: leave \
             --rest-curvature at 0 and --modulus-tip-ratio at 1",
        ));
    }
    let hi = 1.0 - w.s_tip();
    let d: Vec<f64> = MAP_D.iter().copied().filter(|x| *x < hi).collect();
    let rotations: Vec<f64> = (1..=MAP_ROTATIONS).map(|k| k as f64 * MAP_STEP).collect();
    let map = linear_validity(w, &d, &rotations, options)?;
    write_table(out, &map_table(&map))?;
    let (v, text) = validity_summary(&map);
    emit(a.json, &v, &text)
}

fn validity_summary(map: &LinearValidity) -> (Value, String) {
    let v = thresholds_json(map);
    let cell = |x: Option<f64>| x.map_or("-".to_string(), |x| format!("{x:.4}"));
    let mut text = String::from("d/L    rotation at 5 % (rad)  at 10 % (rad)  slip (rad)\n");
    for r in &map.rows {
        text.push_str(&format!(
            "{:<6.3} {:<22} {:<14} {}\n",
            r.d_over_l,
            cell(r.rotation_at_error[0]),
            cell(r.rotation_at_error[1]),
            r.slip.map_or("-".to_string(), |s| format!(
                "{:.4} ({})",
                s.0,
                slip_reason_name(s.1)
            ))
        ));
    }
    (v, text)
}
