//! Experiment files of `vibrissa simulate`: a whisker, a base motion, objects, the discretization and
//! the outputs, in TOML with the unit in each key's name. Unknown keys are errors that name the key;
//! out-of-range values are errors that name the key and the valid range.
//!
//! ```toml
//! duration_s = 0.6
//! rate_hz = 50000
//!
//! [whisker]            # preset = "rat-c1" | "artificial", or file = "w.toml", or b, alpha, E, rho, …
//! preset = "rat-c1"
//! zeta = 0.041         # optional: modal damping ratio (0 for checks)
//!
//! [base]               # motion = "fixed" | "rotation" | "whisking" | "table"
//! motion = "whisking"
//! amplitude_deg = 10
//! frequency_hz = 15
//! phase_deg = 0
//!
//! [[object]]           # a point object (the paper's wedge), any number
//! distance_m = 0.0207  # radial distance from the base
//! side = "protraction" # or "retraction"
//! angle_deg = 13       # where the rigid whisker meets it (or position_m, the lateral position)
//! velocity_m_s = 0.006 # optional: moves from start_s until stop_angle_deg (or stop_m)
//! start_s = 0
//! stop_angle_deg = 5
//! release = true       # optional: false holds the contact once made (the paper's shock model)
//!
//! [[pole]]             # geometry = "exact" only, instead of [[object]]: a pole at its true
//! x_m = 0.0256         # position in the plane (the base at the origin, the rest whisker's base
//! y_m = 0.0045         # tangent along +x, protraction toward +y)
//! vx_m_per_s = 0.0     # optional: its velocity from start_s until stop_s (default fixed)
//! vy_m_per_s = -0.006
//! start_s = 0
//! stop_s = 0.2         # optional: after start_s (default: moves to the end of the run)
//! side = "protraction" # or "retraction": the side of the whisker it stands on
//! release = true       # optional, as for [[object]]
//!
//! [[load]]             # geometry = "exact" only: a dead load (a force of fixed direction) at a
//! arc_m = 0.037        # material point, arc length from the base (m), in (0, whisker's length]
//! fx_N = 0.0           # the force (N), in the frame of [[pole]]; optional, default 0
//! fy_N = 20e-6
//! ramp_s = 0.02        # optional: rises as a raised cosine over ramp_s, then held (default 0)
//!
//! [model]              # optional
//! elements = 100
//! max_frequency_hz = 25000   # default: rate_hz/2
//! start = "steady"     # or "rest"
//! modulus_tip_ratio = 1.0    # E(tip)/E(base), linear in s (Quist et al. 2011 report a base-to-tip change)
//! follicle_stiffness_nm_per_rad = 1e-4   # optional: an elastic follicle instead of the clamp
//! follicle_damping_nms_per_rad = 0.0     # its dashpot (applied mode by mode)
//! geometry = "linear"  # or "exact": large deflections, objects at their true positions
//!                      # (docs/simulator.md); with "exact" only:
//! rest_curvature_per_m = 0.0   # a rest shape y = a·x² (a > 0 bends toward protraction)
//! spectral_radius = 0.8        # numerical dissipation ρ∞ of the time integrator, in [0, 1]
//! substeps = 1                 # time steps per output sample (default: steps of at most 40 µs)
//!
//! [output]             # optional
//! format = "csv"       # or "npy"
//! profiles_s = [0.01, 0.02]
//! profile_points = 101
//! plot = true
//! ```
//! `rotation` takes `angle_deg` (before it starts), `velocity_deg_s`, `start_s`; `fixed` takes
//! `angle_deg`; `table` takes `file`, a CSV with columns `time_s, angle_rad` (relative paths are
//! relative to the experiment file).
//!
//! `[[object]]` and `[[pole]]` do not mix in one file (the order of their force columns and
//! events would be ambiguous): with `geometry = "exact"` each `[[object]]` becomes a pole where the
//! rigid whisker meets it ([`vibrissa::simulate::Pole::from_object`]), each `[[pole]]` is one as
//! given; a pole must be clear of the whisker at t = 0, on its side (checked when the run starts).

use crate::error::IoError;
use crate::table::read_csv;
use crate::whisker_toml::{WhiskerSpec, read_whisker, tip_from_keys};
use serde::Deserialize;
use std::path::{Path, PathBuf};
use vibrissa::Whisker;
use vibrissa::dynamics::whisking::Whisking;
use vibrissa::elastica::RestShape;
use vibrissa::fem::Modulus;
use vibrissa::simulate::{
    BaseMotion, ExactOptions, Experiment, Follicle, Geometry, Model, Object, PointLoad, Pole, Side,
    Start,
};

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct File {
    duration_s: f64,
    rate_hz: f64,
    whisker: WhiskerSection,
    base: BaseSection,
    #[serde(default)]
    object: Vec<ObjectSection>,
    #[serde(default)]
    pole: Vec<PoleSection>,
    #[serde(default)]
    load: Vec<LoadSection>,
    #[serde(default)]
    model: ModelSection,
    #[serde(default)]
    output: OutputSection,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct WhiskerSection {
    preset: Option<String>,
    file: Option<PathBuf>,
    b: Option<f64>,
    alpha: Option<f64>,
    #[serde(rename = "E")]
    young: Option<f64>,
    rho: Option<f64>,
    zeta: Option<f64>,
    tip_radius: Option<f64>,
    length: Option<f64>,
    s_tip: Option<f64>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct BaseSection {
    motion: String,
    angle_deg: Option<f64>,
    velocity_deg_s: Option<f64>,
    start_s: Option<f64>,
    amplitude_deg: Option<f64>,
    frequency_hz: Option<f64>,
    phase_deg: Option<f64>,
    file: Option<PathBuf>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct ObjectSection {
    distance_m: f64,
    side: Option<String>,
    angle_deg: Option<f64>,
    position_m: Option<f64>,
    velocity_m_s: Option<f64>,
    start_s: Option<f64>,
    stop_angle_deg: Option<f64>,
    stop_m: Option<f64>,
    release: Option<bool>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct PoleSection {
    x_m: f64,
    y_m: f64,
    vx_m_per_s: Option<f64>,
    vy_m_per_s: Option<f64>,
    start_s: Option<f64>,
    stop_s: Option<f64>,
    side: Option<String>,
    release: Option<bool>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
#[allow(non_snake_case)]
struct LoadSection {
    arc_m: f64,
    fx_N: Option<f64>,
    fy_N: Option<f64>,
    ramp_s: Option<f64>,
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
struct ModelSection {
    elements: Option<usize>,
    max_frequency_hz: Option<f64>,
    max_modes: Option<usize>,
    event_step_s: Option<f64>,
    start: Option<String>,
    modulus_tip_ratio: Option<f64>,
    follicle_stiffness_nm_per_rad: Option<f64>,
    follicle_damping_nms_per_rad: Option<f64>,
    geometry: Option<String>,
    rest_curvature_per_m: Option<f64>,
    spectral_radius: Option<f64>,
    substeps: Option<usize>,
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
struct OutputSection {
    format: Option<String>,
    #[serde(default)]
    profiles_s: Vec<f64>,
    profile_points: Option<usize>,
    plot: Option<bool>,
}

/// Table format of the outputs.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum TableFormat {
    /// Comma-separated values with a header.
    Csv,
    /// A 2-D float64 NumPy array, columns in the order of the CSV header.
    Npy,
}

impl TableFormat {
    /// The file extension.
    pub fn extension(self) -> &'static str {
        match self {
            TableFormat::Csv => "csv",
            TableFormat::Npy => "npy",
        }
    }
}

/// What to write, besides the table and the events.
#[derive(Debug, Clone, PartialEq)]
pub struct Outputs {
    /// Table format.
    pub format: TableFormat,
    /// Whether to draw the torque (and angle, forces) plot.
    pub plot: bool,
}

/// A parsed experiment file.
#[derive(Debug, Clone)]
pub struct ExperimentFile {
    /// The experiment, ready for [`vibrissa::simulate::simulate`].
    pub experiment: Experiment,
    /// The outputs asked for.
    pub outputs: Outputs,
}

fn invalid(origin: &Path, name: &str, value: impl std::fmt::Display, expected: &str) -> IoError {
    IoError::Invalid {
        path: origin.to_path_buf(),
        source: vibrissa::Error::invalid(name, value, expected),
    }
}

fn unused(origin: &Path, key: &str, motion: &str) -> IoError {
    IoError::Format {
        path: origin.to_path_buf(),
        detail: format!("key base.{key} is not used by motion = \"{motion}\""),
    }
}

fn required(origin: &Path, key: &str, what: &str) -> IoError {
    IoError::Format {
        path: origin.to_path_buf(),
        detail: format!("missing key {key} ({what})"),
    }
}

/// Reads an experiment file.
pub fn read_experiment(path: &Path) -> Result<ExperimentFile, IoError> {
    let text = std::fs::read_to_string(path).map_err(|e| IoError::os(path, e))?;
    parse_experiment(&text, path)
}

/// Parses an experiment from TOML text; `origin` names it in messages and anchors relative paths.
pub fn parse_experiment(text: &str, origin: &Path) -> Result<ExperimentFile, IoError> {
    let file: File = toml::from_str(text).map_err(|e| IoError::Format {
        path: origin.to_path_buf(),
        detail: format!("not a valid experiment file: {}", e.message()),
    })?;
    let dir = origin.parent().unwrap_or(Path::new("."));
    let whisker = whisker(&file.whisker, origin, dir)?;
    let base = base(&file.base, origin, dir)?;
    let objects = file
        .object
        .iter()
        .enumerate()
        .map(|(i, o)| object(o, i, origin))
        .collect::<Result<Vec<_>, _>>()?;
    let poles = file
        .pole
        .iter()
        .enumerate()
        .map(|(i, p)| pole(p, i, origin))
        .collect::<Result<Vec<_>, _>>()?;
    if !poles.is_empty() && !objects.is_empty() {
        return Err(IoError::Format {
            path: origin.to_path_buf(),
            detail: "give [[object]] or [[pole]] entries, not both (with geometry = \"exact\" \
                     each [[object]] becomes a pole where the rigid whisker meets it)"
                .into(),
        });
    }
    let m = &file.model;
    let mut model = Model::default();
    if let Some(n) = m.elements {
        if !(1..=vibrissa::fem::mesh::MAX_ELEMENTS).contains(&n) {
            return Err(invalid(
                origin,
                "model.elements",
                n,
                &format!("in [1, {}]", vibrissa::fem::mesh::MAX_ELEMENTS),
            ));
        }
        model.elements = n;
    }
    model.max_frequency = m.max_frequency_hz;
    if let Some(n) = m.max_modes {
        model.max_modes = n;
    }
    model.event_step = m.event_step_s;
    model.start = match m.start.as_deref() {
        None | Some("steady") => Start::Steady,
        Some("rest") => Start::Rest,
        Some(other) => {
            return Err(invalid(
                origin,
                "model.start",
                other,
                "\"steady\" or \"rest\"",
            ));
        }
    };
    if let Some(r) = m.modulus_tip_ratio {
        if !(r.is_finite() && r > 0.0) {
            return Err(invalid(
                origin,
                "model.modulus_tip_ratio",
                r,
                "finite and > 0",
            ));
        }
        if r != 1.0 {
            model.modulus = Modulus::profile(move |s| r + (1.0 - r) * s);
        }
    }
    match (
        m.follicle_stiffness_nm_per_rad,
        m.follicle_damping_nms_per_rad,
    ) {
        (None, None) => {}
        (Some(k), c) => {
            model.follicle = Some(Follicle {
                stiffness: k,
                damping: c.unwrap_or(0.0),
            })
        }
        (None, Some(_)) => {
            return Err(required(
                origin,
                "model.follicle_stiffness_nm_per_rad",
                "a follicle dashpot needs the follicle's spring",
            ));
        }
    }
    model.geometry = match m.geometry.as_deref() {
        None | Some("linear") => {
            let exact_only = [
                (
                    "model.rest_curvature_per_m",
                    m.rest_curvature_per_m.is_some(),
                ),
                ("model.spectral_radius", m.spectral_radius.is_some()),
                ("model.substeps", m.substeps.is_some()),
                ("[[pole]]", !poles.is_empty()),
                ("[[load]]", !file.load.is_empty()),
            ];
            if let Some((key, _)) = exact_only.iter().find(|(_, given)| *given) {
                return Err(required(
                    origin,
                    "model.geometry = \"exact\"",
                    &format!("{key} applies to the exact geometry only"),
                ));
            }
            Geometry::Linear
        }
        Some("exact") => {
            let rest = match m.rest_curvature_per_m {
                None => RestShape::Straight,
                Some(a) => RestShape::parabola(a).map_err(|_| {
                    invalid(
                        origin,
                        "model.rest_curvature_per_m",
                        a,
                        "finite (the a of y = a·x², in 1/m)",
                    )
                })?,
            };
            let defaults = ExactOptions::default();
            Geometry::Exact(ExactOptions {
                rest,
                poles: (!poles.is_empty()).then_some(poles),
                spectral_radius: m.spectral_radius.unwrap_or(defaults.spectral_radius),
                substeps: m.substeps,
                loads: file
                    .load
                    .iter()
                    .enumerate()
                    .map(|(i, l)| load(l, i, origin))
                    .collect::<Result<_, _>>()?,
            })
        }
        Some(other) => {
            return Err(invalid(
                origin,
                "model.geometry",
                other,
                "\"linear\" or \"exact\"",
            ));
        }
    };
    let o = &file.output;
    let format = match o.format.as_deref() {
        None | Some("csv") => TableFormat::Csv,
        Some("npy") => TableFormat::Npy,
        Some(other) => {
            return Err(invalid(
                origin,
                "output.format",
                other,
                "\"csv\" or \"npy\"",
            ));
        }
    };
    let experiment = Experiment {
        whisker,
        base,
        objects,
        duration: file.duration_s,
        rate: file.rate_hz,
        model,
        snapshots: o.profiles_s.clone(),
        profile_points: o.profile_points.unwrap_or(101),
        energy: false,
    };
    Ok(ExperimentFile {
        experiment,
        outputs: Outputs {
            format,
            plot: o.plot.unwrap_or(false),
        },
    })
}

fn whisker(w: &WhiskerSection, origin: &Path, dir: &Path) -> Result<Whisker, IoError> {
    let inline = w.b.is_some() || w.alpha.is_some() || w.young.is_some() || w.rho.is_some();
    let sources = [w.preset.is_some(), w.file.is_some(), inline];
    if sources.iter().filter(|&&x| x).count() != 1 {
        return Err(IoError::Format {
            path: origin.to_path_buf(),
            detail: "the [whisker] section needs exactly one of preset, file, or the parameters b, alpha, E, rho".into(),
        });
    }
    let lib = |e: vibrissa::Error| IoError::Invalid {
        path: origin.to_path_buf(),
        source: e,
    };
    let tip = tip_from_keys(w.tip_radius, w.length, w.s_tip, "whisker.").map_err(lib)?;
    let mut out = if let Some(name) = &w.preset {
        Whisker::preset(name).map_err(lib)?
    } else if let Some(f) = &w.file {
        if tip.is_some() {
            return Err(IoError::Format {
                path: origin.to_path_buf(),
                detail: "whisker.file: give the tip in the whisker file itself".into(),
            });
        }
        read_whisker(&dir.join(f))?
    } else {
        let need = |v: Option<f64>, k: &str| {
            v.ok_or_else(|| {
                required(
                    origin,
                    &format!("whisker.{k}"),
                    "an inline whisker needs b, alpha, E, rho",
                )
            })
        };
        WhiskerSpec {
            b: need(w.b, "b")?,
            alpha: need(w.alpha, "alpha")?,
            young: need(w.young, "E")?,
            rho: need(w.rho, "rho")?,
            zeta: w.zeta,
            tip_radius: w.tip_radius,
            length: w.length,
            s_tip: w.s_tip,
        }
        .to_whisker()
        .map_err(lib)?
    };
    if w.preset.is_some()
        && let Some(t) = tip
    {
        out = out.with_tip(t).map_err(lib)?;
    }
    if let Some(z) = w.zeta {
        out = out.with_zeta(z).map_err(lib)?;
    }
    Ok(out)
}

fn base(b: &BaseSection, origin: &Path, dir: &Path) -> Result<BaseMotion, IoError> {
    let keys: [(&str, bool); 7] = [
        ("angle_deg", b.angle_deg.is_some()),
        ("velocity_deg_s", b.velocity_deg_s.is_some()),
        ("start_s", b.start_s.is_some()),
        ("amplitude_deg", b.amplitude_deg.is_some()),
        ("frequency_hz", b.frequency_hz.is_some()),
        ("phase_deg", b.phase_deg.is_some()),
        ("file", b.file.is_some()),
    ];
    let allowed: &[&str] = match b.motion.as_str() {
        "fixed" => &["angle_deg"],
        "rotation" => &["angle_deg", "velocity_deg_s", "start_s"],
        "whisking" => &["amplitude_deg", "frequency_hz", "phase_deg"],
        "table" => &["file"],
        other => {
            return Err(invalid(
                origin,
                "base.motion",
                other,
                "\"fixed\", \"rotation\", \"whisking\" or \"table\"",
            ));
        }
    };
    if let Some((k, _)) = keys.iter().find(|(k, set)| *set && !allowed.contains(k)) {
        return Err(unused(origin, k, &b.motion));
    }
    let rad = f64::to_radians;
    Ok(match b.motion.as_str() {
        "fixed" => BaseMotion::Fixed {
            angle: rad(b.angle_deg.unwrap_or(0.0)),
        },
        "rotation" => BaseMotion::Rotation {
            angle: rad(b.angle_deg.unwrap_or(0.0)),
            velocity: rad(b.velocity_deg_s.ok_or_else(|| {
                required(
                    origin,
                    "base.velocity_deg_s",
                    "the rotation's angular velocity",
                )
            })?),
            start: b.start_s.unwrap_or(0.0),
        },
        "whisking" => {
            let w = Whisking {
                amplitude: rad(b.amplitude_deg.unwrap_or(10.0)),
                frequency: b.frequency_hz.unwrap_or(15.0),
                phase: rad(b.phase_deg.unwrap_or(0.0)),
            };
            w.validate().map_err(|e| match e {
                vibrissa::Error::InvalidParameter {
                    name,
                    value,
                    expected,
                } => invalid(origin, &format!("base.{name}"), value, &expected),
                other => IoError::Invalid {
                    path: origin.to_path_buf(),
                    source: other,
                },
            })?;
            BaseMotion::Whisking(w)
        }
        _ => {
            let f = b.file.as_ref().ok_or_else(|| {
                required(origin, "base.file", "a CSV with columns time_s, angle_rad")
            })?;
            let path = dir.join(f);
            let t = read_csv(&path)?;
            BaseMotion::Table {
                time: t.require("time_s", &path)?.to_vec(),
                angle: t.require("angle_rad", &path)?.to_vec(),
            }
        }
    })
}

/// The `side` key of an object or a pole (default protraction).
fn side(side: Option<&str>, key: &str, origin: &Path) -> Result<Side, IoError> {
    match side {
        None | Some("protraction") => Ok(Side::Protraction),
        Some("retraction") => Ok(Side::Retraction),
        Some(other) => Err(invalid(
            origin,
            key,
            other,
            "\"protraction\" or \"retraction\"",
        )),
    }
}

/// `v` when finite, else the error naming `key` (its unit in the valid range).
fn finite(origin: &Path, key: &str, v: f64, unit: &str) -> Result<f64, IoError> {
    if v.is_finite() {
        Ok(v)
    } else {
        Err(invalid(origin, key, v, &format!("finite ({unit})")))
    }
}

/// A `[[load]]` entry; its arc is checked against the whisker's length when the run starts.
fn load(l: &LoadSection, i: usize, origin: &Path) -> Result<PointLoad, IoError> {
    let key = |k: &str| format!("load[{}].{k}", i + 1);
    let finite = |v: f64, k: &str, unit: &str| finite(origin, &key(k), v, unit);
    if !(l.arc_m.is_finite() && l.arc_m > 0.0) {
        return Err(invalid(
            origin,
            &key("arc_m"),
            l.arc_m,
            "finite and > 0 m (at most the whisker's length)",
        ));
    }
    let ramp = l.ramp_s.unwrap_or(0.0);
    if !(ramp.is_finite() && ramp >= 0.0) {
        return Err(invalid(origin, &key("ramp_s"), ramp, "finite and ≥ 0 s"));
    }
    Ok(PointLoad {
        arc: l.arc_m,
        force: [
            finite(l.fx_N.unwrap_or(0.0), "fx_N", "N")?,
            finite(l.fy_N.unwrap_or(0.0), "fy_N", "N")?,
        ],
        ramp,
    })
}

fn pole(p: &PoleSection, i: usize, origin: &Path) -> Result<Pole, IoError> {
    let key = |k: &str| format!("pole[{}].{k}", i + 1);
    let side = side(p.side.as_deref(), &key("side"), origin)?;
    let finite = |v: f64, k: &str, unit: &str| finite(origin, &key(k), v, unit);
    let x = finite(p.x_m, "x_m", "m")?;
    let y = finite(p.y_m, "y_m", "m")?;
    let vx = finite(p.vx_m_per_s.unwrap_or(0.0), "vx_m_per_s", "m/s")?;
    let vy = finite(p.vy_m_per_s.unwrap_or(0.0), "vy_m_per_s", "m/s")?;
    let start = p.start_s.unwrap_or(0.0);
    if !(start.is_finite() && start >= 0.0) {
        return Err(invalid(origin, &key("start_s"), start, "finite and ≥ 0 s"));
    }
    if let Some(stop) = p.stop_s {
        if vx == 0.0 && vy == 0.0 {
            return Err(IoError::Format {
                path: origin.to_path_buf(),
                detail: format!(
                    "{} needs {} or {}",
                    key("stop_s"),
                    key("vx_m_per_s"),
                    key("vy_m_per_s")
                ),
            });
        }
        if !(stop.is_finite() && stop > start) {
            return Err(invalid(
                origin,
                &key("stop_s"),
                stop,
                &format!("finite and after start_s = {start} s"),
            ));
        }
    }
    Ok(Pole {
        position: [x, y],
        velocity: [vx, vy],
        start,
        stop: p.stop_s,
        side,
        release: p.release.unwrap_or(true),
    })
}

fn object(o: &ObjectSection, i: usize, origin: &Path) -> Result<Object, IoError> {
    let key = |k: &str| format!("object[{}].{k}", i + 1);
    let side = side(o.side.as_deref(), &key("side"), origin)?;
    if !(o.distance_m.is_finite() && o.distance_m > 0.0) {
        return Err(invalid(
            origin,
            &key("distance_m"),
            o.distance_m,
            "finite and > 0 m",
        ));
    }
    let d = o.distance_m;
    // Lateral position from the rigid-contact angle: y = −d·φ (small deflections).
    let lateral = |angle: Option<f64>, pos: Option<f64>, a: &str, p: &str| match (angle, pos) {
        (Some(_), Some(_)) => Err(IoError::Format {
            path: origin.to_path_buf(),
            detail: format!("give {} or {}, not both", key(a), key(p)),
        }),
        (Some(deg), None) => Ok(Some(-d * deg.to_radians())),
        (None, Some(y)) => Ok(Some(y)),
        (None, None) => Ok(None),
    };
    let position =
        lateral(o.angle_deg, o.position_m, "angle_deg", "position_m")?.ok_or_else(|| {
            required(
                origin,
                &key("angle_deg"),
                "or position_m: where the object stands",
            )
        })?;
    let stop = lateral(o.stop_angle_deg, o.stop_m, "stop_angle_deg", "stop_m")?;
    let velocity = o.velocity_m_s.unwrap_or(0.0);
    if stop.is_some() && velocity == 0.0 {
        return Err(IoError::Format {
            path: origin.to_path_buf(),
            detail: format!("{} needs {}", key("stop"), key("velocity_m_s")),
        });
    }
    Ok(Object {
        distance: d,
        side,
        position,
        velocity,
        start: o.start_s.unwrap_or(0.0),
        stop,
        release: o.release.unwrap_or(true),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn parse(text: &str) -> Result<ExperimentFile, IoError> {
        parse_experiment(text, Path::new("exp.toml"))
    }

    #[test]
    fn parses_an_approach_experiment() {
        let e = parse(
            r#"
duration_s = 0.5
rate_hz = 20000
[whisker]
preset = "rat-c1"
zeta = 0.02
[base]
motion = "whisking"
amplitude_deg = 10
[[object]]
distance_m = 0.0207
angle_deg = 13
velocity_m_s = 0.006
stop_angle_deg = 5
[output]
format = "npy"
profiles_s = [0.1]
"#,
        )
        .unwrap();
        let x = &e.experiment;
        assert_eq!(x.whisker.damping_ratio(), 0.02);
        assert_eq!(x.objects.len(), 1);
        let o = x.objects[0];
        assert!((o.position + 0.0207 * 13f64.to_radians()).abs() < 1e-15);
        assert!((o.stop.unwrap() + 0.0207 * 5f64.to_radians()).abs() < 1e-15);
        assert_eq!(e.outputs.format, TableFormat::Npy);
        assert_eq!(x.snapshots, vec![0.1]);
        match x.base {
            BaseMotion::Whisking(w) => assert_eq!(w.frequency, 15.0),
            _ => panic!("whisking expected"),
        }
    }

    #[test]
    fn errors_name_the_key() {
        let base = "duration_s = 1\nrate_hz = 1000\n[whisker]\npreset = \"rat-c1\"\n";
        let msg = |extra: &str| parse(&format!("{base}{extra}")).unwrap_err().to_string();
        assert!(
            msg("[base]\nmotion = \"fixed\"\nfrequency_hz = 3\n").contains("base.frequency_hz")
        );
        assert!(msg("[base]\nmotion = \"spin\"\n").contains("base.motion"));
        assert!(msg("[base]\nmotion = \"fixed\"\ncolour = 1\n").contains("colour"));
        assert!(
            msg("[base]\nmotion = \"fixed\"\n[[object]]\ndistance_m = -1\nangle_deg = 1\n")
                .contains("object[1].distance_m")
        );
        assert!(
            msg("[base]\nmotion = \"whisking\"\nfrequency_hz = -2\n").contains("base.frequency")
        );
        assert!(msg("[base]\nmotion = \"rotation\"\n").contains("base.velocity_deg_s"));
    }

    const EXACT: &str = "duration_s = 0.03\nrate_hz = 5000\n[whisker]\npreset = \"rat-c1\"\n\
                         [base]\nmotion = \"whisking\"\namplitude_deg = 20\n";

    /// A `[[pole]]` written at the position, velocity and stop that `Pole::from_object` computes
    /// for an `[[object]]` (numbers printed in shortest round-trip form, so the file holds the
    /// same bits) is that pole, and the exact simulator gives the same torque and force, bit for
    /// bit; the run meets the pole (the comparison is not of two free whiskings).
    #[test]
    fn a_pole_where_from_object_puts_an_object_runs_bit_for_bit_the_same() {
        use vibrissa::simulate::simulate;
        let model = "[model]\ngeometry = \"exact\"\nelements = 12\n";
        let with_object = parse(&format!(
            "{EXACT}[[object]]\ndistance_m = 0.026\nangle_deg = 10\nvelocity_m_s = 0.3\n\
             start_s = 0.002\nstop_angle_deg = 8\n{model}"
        ))
        .unwrap()
        .experiment;
        let p = Pole::from_object(&with_object.objects[0]).unwrap();
        assert!(p.stop.is_some() && p.velocity[1] != 0.0, "{p:?}");
        let with_pole = parse(&format!(
            "{EXACT}[[pole]]\nx_m = {:?}\ny_m = {:?}\nvx_m_per_s = {:?}\nvy_m_per_s = {:?}\n\
             start_s = {:?}\nstop_s = {:?}\nside = \"protraction\"\n{model}",
            p.position[0],
            p.position[1],
            p.velocity[0],
            p.velocity[1],
            p.start,
            p.stop.unwrap()
        ))
        .unwrap()
        .experiment;
        match &with_pole.model.geometry {
            Geometry::Exact(o) => assert_eq!(o.poles, Some(vec![p])),
            g => panic!("exact geometry expected, got {g:?}"),
        }
        assert!(with_pole.objects.is_empty());
        let a = simulate(&with_object).unwrap();
        let b = simulate(&with_pole).unwrap();
        let bits = |x: &[f64]| x.iter().map(|v| v.to_bits()).collect::<Vec<_>>();
        assert_eq!(bits(&a.torque), bits(&b.torque));
        assert_eq!(bits(&a.force[0]), bits(&b.force[0]));
        assert!(a.force[0].iter().any(|&f| f > 0.0), "the pole is never met");
    }

    /// Bad `[[pole]]` entries are refused naming the key and its valid values.
    #[test]
    fn bad_poles_are_refused_naming_the_key() {
        let exact = "[model]\ngeometry = \"exact\"\n";
        let cases = [
            ("[[pole]]\nx_m = 0.02\ny_m = 0.004\n", "", "[[pole]]"),
            ("[[pole]]\nx_m = nan\ny_m = 0.004\n", exact, "pole[1].x_m"),
            ("[[pole]]\nx_m = 0.02\ny_m = inf\n", exact, "pole[1].y_m"),
            (
                "[[pole]]\nx_m = 0.02\ny_m = 0.004\nvy_m_per_s = -1\nstart_s = 0.1\nstop_s = 0.1\n",
                exact,
                "pole[1].stop_s",
            ),
            (
                "[[pole]]\nx_m = 0.02\ny_m = 0.004\nstop_s = 0.1\n",
                exact,
                "pole[1].stop_s needs",
            ),
            (
                "[[pole]]\nx_m = 0.02\ny_m = 0.004\nstart_s = -1\n",
                exact,
                "pole[1].start_s",
            ),
            (
                "[[pole]]\nx_m = 0.02\ny_m = 0.004\nside = \"up\"\n",
                exact,
                "pole[1].side",
            ),
            ("[[pole]]\nx_m = 0.02\n", exact, "y_m"),
            ("[[pole]]\nx_m = 0.02\ny_m = 0.004\nz_m = 0\n", exact, "z_m"),
            (
                "[[pole]]\nx_m = 0.02\ny_m = 0.004\n[[object]]\ndistance_m = 0.02\nangle_deg = 5\n",
                exact,
                "not both",
            ),
        ];
        for (i, (pole, model, key)) in cases.iter().enumerate() {
            let err = parse(&format!("{EXACT}{pole}{model}")).unwrap_err();
            let msg = err.to_string();
            assert!(msg.contains(key), "case {i}: {msg}");
            assert!(err.is_invalid_input(), "case {i}: {msg}");
        }
    }

    /// A `[[load]]` is the library's dead load with the file's numbers; bad ones are refused naming
    /// the key, and so is an arc beyond the whisker (found when the run starts, by the library).
    #[test]
    fn loads_are_read_and_bad_ones_refused_naming_the_key() {
        let exact = "[model]\ngeometry = \"exact\"\n";
        let e = parse(&format!(
            "{EXACT}[[load]]\narc_m = 0.03\nfy_N = 2e-5\nramp_s = 0.01\n{exact}"
        ))
        .unwrap();
        let Geometry::Exact(opts) = &e.experiment.model.geometry else {
            panic!("exact geometry expected");
        };
        assert_eq!(
            opts.loads,
            vec![PointLoad {
                arc: 0.03,
                force: [0.0, 2e-5],
                ramp: 0.01
            }]
        );
        let cases = [
            ("[[load]]\narc_m = 0.03\n", "", "[[load]]"),
            ("[[load]]\narc_m = 0\n", exact, "load[1].arc_m"),
            (
                "[[load]]\narc_m = 0.03\nfx_N = nan\n",
                exact,
                "load[1].fx_N",
            ),
            (
                "[[load]]\narc_m = 0.03\nramp_s = -1\n",
                exact,
                "load[1].ramp_s",
            ),
            ("[[load]]\nfy_N = 1e-5\n", exact, "arc_m"),
        ];
        for (i, (load, model, key)) in cases.iter().enumerate() {
            let err = parse(&format!("{EXACT}{load}{model}")).unwrap_err();
            let msg = err.to_string();
            assert!(msg.contains(key), "case {i}: {msg}");
            assert!(err.is_invalid_input(), "case {i}: {msg}");
        }
        let beyond = parse(&format!("{EXACT}[[load]]\narc_m = 0.05\n{exact}")).unwrap();
        let msg = vibrissa::simulate::simulate(&beyond.experiment)
            .unwrap_err()
            .to_string();
        assert!(msg.contains("load 1 arc"), "{msg}");
    }
}
