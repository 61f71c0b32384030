//! The model side of the paper, figure by figure, from the built-in presets (Table 1): the data of
//! Table 2, Fig. 4D, 5E, 6A–D, 7, 9 and 10A–B, and the paper's headline numbers beside ours
//! ([`comparisons`]). Fig. 9 and 10 come from the modal whisking-with-contact engine through the
//! detection map ([`crate::map`]); Fig. 8B–D from the time-domain simulator ([`fig8`]).
//!
//! Every number is computed here from the whisker model (no value is copied from the paper except the
//! paper's own values in [`Comparison::paper`], which are what we compare against). The module returns
//! data; plotting and writing the report are the io layer's and the CLI's.
//!
//! ```
//! use vibrissa::reproduce::{Parameters, comparisons};
//! let rows = comparisons(&Parameters::quick()).unwrap();
//! assert!(rows.iter().all(|r| r.ours.is_finite()));
//! ```

use crate::error::{Error, Result};

pub mod fig8;
use crate::dynamics::shock::{Shock, ShockKind};
use crate::dynamics::wavefront::camera_front_track;
use crate::dynamics::whisking::{FreeWhisking, Whisking};
use crate::fit::{LinearFit, WaveSpeed, delay_statistics, fit_delta_mdot_vs_velocity, wave_speed};
use crate::map::{Cell, CellResult, DetectionMap, Grid, MapConfig, TauSummary};
use crate::modes::{Boundary, ModeSet};
use crate::numeric::grid::linspace;
use crate::numeric::sampling::Sampling;
use crate::signal::central_difference;
use crate::signal::shock_metrics::{ShockMetrics, ShockWindow, shock_metrics};
use crate::statics;
use crate::whisker::Whisker;

/// The figures this module reproduces, by the names the CLI takes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Figure {
    /// Table 2: dM_qs/d(Vt) and dM_qs/dφ vs d for both whiskers.
    Table2,
    /// Fig. 4D: the Eq. 12 master curve with both whiskers' points.
    Fig4d,
    /// Fig. 5E: the wave-front distance to the base vs time and its speed, both whiskers.
    Fig5e,
    /// Fig. 6A–B: torque, its quasi-static part and dM/dt after a shock.
    Fig6ab,
    /// Fig. 6C–D: ΔṀ and the delays vs V, with ΔṀ = ρV.
    Fig6cd,
    /// Fig. 7: ΔṀ, Ṁ+, Ṁ− and the delays vs ε.
    Fig7,
    /// Fig. 8B–D: the whisking approach at H1–H3 from the simulator: torque, contact PSD, spectrogram.
    Fig8,
    /// Fig. 9: normalized total and band-passed torque around two contacts, with the 3σ line.
    Fig9,
    /// Fig. 10A–B: the detection-time maps τ_M and τ_M̃ over ε × φ_c/φ0.
    Fig10,
}

impl Figure {
    /// Every figure, in the paper's order.
    pub const ALL: [Figure; 9] = [
        Figure::Table2,
        Figure::Fig4d,
        Figure::Fig5e,
        Figure::Fig6ab,
        Figure::Fig6cd,
        Figure::Fig7,
        Figure::Fig8,
        Figure::Fig9,
        Figure::Fig10,
    ];

    /// The name the CLI takes (`table2`, `fig4d`, …).
    pub fn name(self) -> &'static str {
        match self {
            Figure::Table2 => "table2",
            Figure::Fig4d => "fig4d",
            Figure::Fig5e => "fig5e",
            Figure::Fig6ab => "fig6ab",
            Figure::Fig6cd => "fig6cd",
            Figure::Fig7 => "fig7",
            Figure::Fig8 => "fig8",
            Figure::Fig9 => "fig9",
            Figure::Fig10 => "fig10",
        }
    }

    /// The figure of a name, if any (case-insensitive).
    pub fn from_name(name: &str) -> Option<Figure> {
        Figure::ALL
            .into_iter()
            .find(|f| f.name().eq_ignore_ascii_case(name.trim()))
    }
}

/// Everything a reproduction run depends on besides the presets (SI units).
#[derive(Debug, Clone, PartialEq)]
pub struct Parameters {
    /// Clamped–pinned modes of the shocks whose base torque is sampled (Fig. 6–7).
    pub shock_modes: usize,
    /// Clamped–pinned modes of the wave-front shocks (Fig. 5E): the front is a short-wavelength feature.
    pub front_modes: usize,
    /// Points of the s grid on which the front (minimum of U) is searched.
    pub front_points: usize,
    /// Camera rate of the artificial whisker's experiments (Hz): 25 000 fps (Fig. 5–7).
    pub rate_artificial: f64,
    /// Camera rate of the real whisker's wave-front experiment (Hz): 6000 fps (Fig. 5B).
    pub rate_real: f64,
    /// The front track stops when the front is closer to the base than this fraction of d.
    pub front_stop_fraction: f64,
    /// Contact of the artificial whisker's wave-front shock (Fig. 5A: ε = 0.21).
    pub front_contact_artificial: f64,
    /// Contact of the real whisker's wave-front shock (Fig. 5B: ε = 0.19).
    pub front_contact_real: f64,
    /// Object velocity of the wave-front shocks and of Fig. 7 (m/s): 0.99.
    pub velocity_fig57: f64,
    /// Contact of Fig. 6 (ε = 0.44).
    pub contact_fig6: f64,
    /// Object velocity of Fig. 6A–B (m/s): 0.689.
    pub velocity_fig6ab: f64,
    /// Duration of the sampled torque after the shock, also the metrics window (s).
    pub shock_duration: f64,
    /// Object velocities of Fig. 6C–D (m/s).
    pub velocities: Vec<f64>,
    /// Contacts ε of Fig. 7.
    pub contacts: Vec<f64>,
    /// Number of distances of the Table 2 curves.
    pub statics_points: usize,
    /// Number of model points per whisker on the Fig. 4D master curve.
    pub master_points: usize,
    /// The whisking of σ_w (15 Hz, 10°).
    pub whisking: Whisking,
    /// Clamped–free modes of free whisking.
    pub whisking_modes: usize,
    /// Distances d of the whisking experiment's contacts H1–H3 (m) for f0 (Fig. 8A).
    pub f0_distances: [f64; 3],
    /// Modes (clamped–free and clamped–pinned each) of the detection map and of Fig. 9.
    pub map_modes: usize,
    /// Sampling rate of the whisking-with-contact torque (Hz).
    pub map_rate: f64,
    /// Contacts ε of the Fig. 10 grid: (start, end, count).
    pub map_contacts: (f64, f64, usize),
    /// Phases φ_c/φ0 of the Fig. 10 grid: (start, end, count).
    pub map_phases: (f64, f64, usize),
    /// Distance d of the Fig. 9 object from the base (m): H2 of Fig. 8A.
    pub fig9_distance: f64,
    /// Phases φ_c/φ0 of the two Fig. 9 contacts: near the end of the protraction (the paper's
    /// undetected contact ①) and early in it.
    pub fig9_phases: [f64; 2],
    /// The simulated approach runs of Fig. 8B–D.
    pub fig8: fig8::Fig8Parameters,
}

impl Parameters {
    /// The full run: the paper's conditions on fine sweeps.
    pub fn full() -> Self {
        Parameters {
            shock_modes: 50,
            front_modes: 150,
            front_points: 800,
            rate_artificial: 25_000.0,
            rate_real: 6_000.0,
            front_stop_fraction: 0.3,
            front_contact_artificial: 0.21,
            front_contact_real: 0.19,
            velocity_fig57: 0.99,
            contact_fig6: 0.44,
            velocity_fig6ab: 0.689,
            shock_duration: 10e-3,
            velocities: linspace(0.2, 1.2, 11),
            contacts: linspace(0.1, 0.85, 16),
            statics_points: 120,
            master_points: 12,
            whisking: Whisking::paper(),
            whisking_modes: 20,
            f0_distances: crate::conditions::APPROACH_DISTANCES_M,
            map_modes: 20,
            map_rate: 50e3,
            map_contacts: (0.1, 0.9, 41),
            map_phases: (-0.95, 0.95, 39),
            fig9_distance: crate::conditions::APPROACH_DISTANCES_M[1],
            fig9_phases: [0.8, -0.5],
            fig8: fig8::Fig8Parameters::paper(),
        }
    }

    /// Coarse sweeps and fewer modes, for a run of a few seconds in a debug build.
    pub fn quick() -> Self {
        Parameters {
            shock_modes: 30,
            front_modes: 80,
            front_points: 300,
            velocities: linspace(0.2, 1.2, 3),
            contacts: linspace(0.1, 0.85, 4),
            statics_points: 30,
            master_points: 5,
            whisking_modes: 10,
            map_modes: 8,
            map_rate: 25e3,
            map_contacts: (0.15, 0.9, 8),
            map_phases: (-0.9, 0.9, 8),
            fig8: fig8::Fig8Parameters::quick(),
            ..Parameters::full()
        }
    }

    /// The parameters as (name, value) lines for a report.
    pub fn describe(&self) -> Vec<(String, String)> {
        let list = |v: &[f64]| {
            v.iter()
                .map(|x| format!("{x:.3}"))
                .collect::<Vec<_>>()
                .join(", ")
        };
        vec![
            (
                "whiskers".into(),
                "presets `artificial` and `rat-c1` (Table 1, ζ = 0.041, s_tip = 0.05)".into(),
            ),
            (
                "shock modes (Fig. 6–7)".into(),
                self.shock_modes.to_string(),
            ),
            (
                "wave-front modes (Fig. 5E)".into(),
                self.front_modes.to_string(),
            ),
            (
                "wave-front s grid".into(),
                format!("{} points", self.front_points),
            ),
            (
                "camera rates".into(),
                format!(
                    "{} Hz (artificial), {} Hz (rat C1)",
                    self.rate_artificial, self.rate_real
                ),
            ),
            (
                "wave-front shocks".into(),
                format!(
                    "ε = {} (artificial), ε = {} (rat C1), V = {} m/s; track stops at {} d",
                    self.front_contact_artificial,
                    self.front_contact_real,
                    self.velocity_fig57,
                    self.front_stop_fraction
                ),
            ),
            (
                "Fig. 6A–B shock".into(),
                format!(
                    "ε = {}, V = {} m/s, artificial whisker",
                    self.contact_fig6, self.velocity_fig6ab
                ),
            ),
            (
                "dM/dt".into(),
                format!(
                    "central differences at {} Hz; window (0, {}] s after the shock",
                    self.rate_artificial, self.shock_duration
                ),
            ),
            ("Fig. 6C–D velocities (m/s)".into(), list(&self.velocities)),
            (
                "Fig. 7 contacts ε".into(),
                format!("{} (V = {} m/s)", list(&self.contacts), self.velocity_fig57),
            ),
            (
                "free whisking (σ_w)".into(),
                format!(
                    "rat C1, {} Hz, {:.1}°, {} clamped–free modes",
                    self.whisking.frequency,
                    self.whisking.amplitude.to_degrees(),
                    self.whisking_modes
                ),
            ),
            (
                "whisking against an object (Fig. 9–10)".into(),
                format!(
                    "rat C1, {} Hz, {:.1}°, {} + {} modes, {} Hz; causal first-order 80–1000 Hz band-pass; \
                     threshold 3σ with σ from free whisking (§3.4)",
                    self.whisking.frequency,
                    self.whisking.amplitude.to_degrees(),
                    self.map_modes,
                    self.map_modes,
                    self.map_rate
                ),
            ),
            (
                "Fig. 10 grid".into(),
                format!(
                    "ε = {}–{} ({} values) × φ_c/φ0 = {}–{} ({} values)",
                    self.map_contacts.0,
                    self.map_contacts.1,
                    self.map_contacts.2,
                    self.map_phases.0,
                    self.map_phases.1,
                    self.map_phases.2
                ),
            ),
            (
                "Fig. 9 contacts".into(),
                format!(
                    "object at d = {} cm (H2), φ_c/φ0 = {} and {}",
                    self.fig9_distance * 100.0,
                    self.fig9_phases[0],
                    self.fig9_phases[1]
                ),
            ),
            (
                "Fig. 8 approach (simulator)".into(),
                format!(
                    "rat C1, H = {} cm, wedge from {:.0}° to {:.0}°, in reach at {} s; {} s at {} Hz, {} elements",
                    list(&self.fig8.distances.map(|d| d * 100.0)),
                    self.fig8.approach.0.to_degrees(),
                    self.fig8.approach.2.to_degrees(),
                    self.fig8.approach.1,
                    self.fig8.duration,
                    self.fig8.rate,
                    self.fig8.elements
                ),
            ),
            (
                "f0 contacts (H1–H3)".into(),
                format!(
                    "d = {} cm, rat C1, first clamped–pinned mode",
                    list(&self.f0_distances.map(|d| d * 100.0))
                ),
            ),
        ]
    }
}

/// The quasi-static rates of one whisker over d (Table 2).
#[derive(Debug, Clone, PartialEq)]
pub struct StaticsCurves {
    /// Preset name.
    pub whisker: &'static str,
    /// Distances d from the base (m).
    pub distance: Vec<f64>,
    /// dM_qs/d(Vt) of the fixed whisker (N·m/m).
    pub rate_fixed: Vec<f64>,
    /// dM_qs/dφ of the rotating whisker (N·m/rad).
    pub rate_rotating: Vec<f64>,
}

/// Model points on the Eq. 12 master curve, for one whisker.
#[derive(Debug, Clone, PartialEq)]
pub struct MasterPoints {
    /// Preset name.
    pub whisker: &'static str,
    /// x = d/L.
    pub x: Vec<f64>,
    /// 4/(3Eπ(αb)²)·dM_qs/d(Vt).
    pub ordinate: Vec<f64>,
}

/// Fig. 4D: the master curve and both whiskers' model points.
#[derive(Debug, Clone, PartialEq)]
pub struct MasterCurve {
    /// x = d/L of the curve.
    pub x: Vec<f64>,
    /// 1/x² − 1/x.
    pub curve: Vec<f64>,
    /// The points of each whisker.
    pub points: Vec<MasterPoints>,
}

/// The wave front of one whisker's shock (Fig. 5E).
#[derive(Debug, Clone, PartialEq)]
pub struct Front {
    /// Preset name.
    pub whisker: &'static str,
    /// Contact ε.
    pub contact: f64,
    /// Camera rate of the track (Hz).
    pub rate: f64,
    /// Times after the shock (s).
    pub time: Vec<f64>,
    /// Distance of the front to the base (m).
    pub distance: Vec<f64>,
    /// The straight-line fit and its speed.
    pub fit: WaveSpeed,
    /// The dimensional scale α√(E/ρ) (m/s).
    pub scale: f64,
}

/// A shock's torque sampled at the camera rate (Fig. 6A–B).
#[derive(Debug, Clone, PartialEq)]
pub struct ShockTrace {
    /// Times (s), 0 at the shock.
    pub time: Vec<f64>,
    /// Base torque M (N·m).
    pub torque: Vec<f64>,
    /// Its quasi-static part M_qs (N·m).
    pub torque_qs: Vec<f64>,
    /// dM/dt by central differences (N·m/s).
    pub mdot: Vec<f64>,
    /// Ṁ+, Ṁ−, ΔṀ and their delays.
    pub metrics: ShockMetrics,
}

/// Fig. 6C–D: the shock metrics vs object velocity.
#[derive(Debug, Clone, PartialEq)]
pub struct VelocitySweep {
    /// V (m/s).
    pub velocity: Vec<f64>,
    /// The metrics at each V.
    pub metrics: Vec<ShockMetrics>,
    /// ΔṀ = ρV through the origin (slope ρ in N).
    pub fit: LinearFit,
}

/// Fig. 7: the shock metrics vs contact.
#[derive(Debug, Clone, PartialEq)]
pub struct ContactSweep {
    /// ε.
    pub contact: Vec<f64>,
    /// The metrics at each ε.
    pub metrics: Vec<ShockMetrics>,
}

/// Table 2 for both presets.
pub fn table2(p: &Parameters) -> Result<Vec<StaticsCurves>> {
    presets()
        .into_iter()
        .map(|(name, w)| {
            let x = linspace(0.06, 0.9, p.statics_points.max(2));
            let distance: Vec<f64> = x.iter().map(|x| x * w.length()).collect();
            let mut rate_fixed = Vec::with_capacity(x.len());
            let mut rate_rotating = Vec::with_capacity(x.len());
            for &d in &distance {
                let eps = w.contact_from_distance(d)?;
                rate_fixed.push(statics::torque_rate_fixed(&w, eps)?);
                rate_rotating.push(statics::torque_rate_rotating(&w, eps)?);
            }
            Ok(StaticsCurves {
                whisker: name,
                distance,
                rate_fixed,
                rate_rotating,
            })
        })
        .collect()
}

/// Fig. 4D: the master curve, and the model's fixed-whisker rates of both presets scaled by Eq. 12.
pub fn fig4d(p: &Parameters) -> Result<MasterCurve> {
    let x = linspace(0.06, 0.95, 200);
    let curve = x.iter().map(|&x| statics::master_curve(x)).collect();
    let points = presets()
        .into_iter()
        .map(|(name, w)| {
            let xs = linspace(0.1, 0.9, p.master_points.max(2));
            let ordinate = xs
                .iter()
                .map(|x| {
                    let eps = w.contact_from_distance(x * w.length())?;
                    Ok(statics::master_ordinate(
                        &w,
                        statics::torque_rate_fixed(&w, eps)?,
                    ))
                })
                .collect::<Result<Vec<_>>>()?;
            Ok(MasterPoints {
                whisker: name,
                x: xs,
                ordinate,
            })
        })
        .collect::<Result<Vec<_>>>()?;
    Ok(MasterCurve { x, curve, points })
}

/// The front of one preset's shock, tracked one camera frame at a time until it is within
/// `front_stop_fraction`·d of the base (at most twice the time α√(E/ρ) takes to cross d, or 400
/// frames), and its fitted speed; the procedure of `vibrissa wavefront`.
fn front(
    p: &Parameters,
    name: &'static str,
    w: &Whisker,
    contact: f64,
    rate: f64,
) -> Result<Front> {
    let shock = Shock::new(
        w,
        contact,
        ShockKind::Fixed {
            velocity: p.velocity_fig57,
        },
        p.front_modes,
    )?;
    let track = camera_front_track(&shock, w, rate, p.front_points, p.front_stop_fraction)?;
    let time: Vec<f64> = track.iter().map(|q| q.time).collect();
    let distance: Vec<f64> = track.iter().map(|q| q.distance).collect();
    let fit = wave_speed(&time, &distance)?;
    Ok(Front {
        whisker: name,
        contact,
        rate,
        time,
        distance,
        fit,
        scale: w.wave_speed_scale(),
    })
}

/// Fig. 5E: the fronts of both presets (artificial ε = 0.21 at 25 kHz, real ε = 0.19 at 6 kHz).
pub fn fig5e(p: &Parameters) -> Result<Vec<Front>> {
    Ok(vec![
        front(
            p,
            "artificial",
            &Whisker::artificial(),
            p.front_contact_artificial,
            p.rate_artificial,
        )?,
        front(
            p,
            "rat-c1",
            &Whisker::rat_c1(),
            p.front_contact_real,
            p.rate_real,
        )?,
    ])
}

/// The artificial whisker's fixed-whisker shock at ε, V sampled at the camera rate, with its metrics
/// over the window (0, shock_duration].
pub fn shock_trace(p: &Parameters, contact: f64, velocity: f64) -> Result<ShockTrace> {
    let w = Whisker::artificial();
    let shock = Shock::new(&w, contact, ShockKind::Fixed { velocity }, p.shock_modes)?;
    // Two frames past the window, so that its last sample has a central difference.
    let series = shock.sample(
        p.rate_artificial,
        p.shock_duration + 2.0 / p.rate_artificial,
        0.0,
    )?;
    let sampling = Sampling {
        fs: p.rate_artificial,
        start_s: series.time[0],
    };
    let window = ShockWindow {
        onset_s: 0.0,
        duration_s: p.shock_duration,
    };
    let metrics = shock_metrics(&series.torque, sampling, window)?;
    let mdot = central_difference(&series.torque, p.rate_artificial);
    Ok(ShockTrace {
        time: series.time,
        torque: series.torque,
        torque_qs: series.torque_qs,
        mdot,
        metrics,
    })
}

/// Fig. 6A–B: the shock at ε = 0.44, V = 68.9 cm/s.
pub fn fig6ab(p: &Parameters) -> Result<ShockTrace> {
    shock_trace(p, p.contact_fig6, p.velocity_fig6ab)
}

/// Fig. 6C–D: the metrics at ε = 0.44 over the velocities, and ΔṀ = ρV.
pub fn fig6cd(p: &Parameters) -> Result<VelocitySweep> {
    let metrics = p
        .velocities
        .iter()
        .map(|&v| shock_trace(p, p.contact_fig6, v).map(|s| s.metrics))
        .collect::<Result<Vec<_>>>()?;
    let dm: Vec<f64> = metrics.iter().map(|m| m.delta_mdot).collect();
    let fit = fit_delta_mdot_vs_velocity(&p.velocities, &dm)?;
    Ok(VelocitySweep {
        velocity: p.velocities.clone(),
        metrics,
        fit,
    })
}

/// Fig. 7: the metrics at V = 0.99 m/s over the contacts.
pub fn fig7(p: &Parameters) -> Result<ContactSweep> {
    let metrics = p
        .contacts
        .iter()
        .map(|&e| shock_trace(p, e, p.velocity_fig57).map(|s| s.metrics))
        .collect::<Result<Vec<_>>>()?;
    Ok(ContactSweep {
        contact: p.contacts.clone(),
        metrics,
    })
}

/// The map settings of Fig. 9 and 10: the paper's (§3.4: first-order 80–1000 Hz causal band-pass,
/// k = 3, no noise) with the run's whisking, modes and rate.
pub fn map_config(p: &Parameters) -> MapConfig {
    MapConfig {
        whisking: p.whisking,
        n_free: p.map_modes,
        n_pinned: p.map_modes,
        rate: p.map_rate,
        ..MapConfig::paper()
    }
}

/// The contact ε of the Fig. 9 object (rat C1 at d = `fig9_distance`).
///
/// # Errors
/// [`Error::InvalidParameter`] if the distance is not on the whisker.
pub fn fig9_contact(p: &Parameters) -> Result<f64> {
    Whisker::rat_c1().contact_from_distance(p.fig9_distance)
}

/// One contact of Fig. 9, times relative to its onset.
#[derive(Debug, Clone, PartialEq)]
pub struct NormalizedContact {
    /// φ_c/φ0 of the contact.
    pub phase: f64,
    /// Time from the onset (s): from one whisking period before to 0.9 period after.
    pub time: Vec<f64>,
    /// M/σ_w.
    pub torque: Vec<f64>,
    /// M̃/σ_M̃.
    pub filtered: Vec<f64>,
    /// End of the contact from the onset (s).
    pub end_s: Option<f64>,
    /// τ_M (s), `None` when undetected.
    pub tau_total_s: Option<f64>,
    /// τ_M̃ (s), `None` when undetected.
    pub tau_filtered_s: Option<f64>,
}

/// Fig. 9: rat C1 whisking against an object at H2, two contacts normalized by their free-whisking
/// thresholds (§3.4: detected when M/σ_w > 3, resp. M̃/σ_M̃ > 3).
#[derive(Debug, Clone, PartialEq)]
pub struct Fig9 {
    /// Contact ε of the object.
    pub contact: f64,
    /// σ_w (N·m).
    pub sigma_w: f64,
    /// σ_M̃ (N·m).
    pub sigma_filtered: f64,
    /// The threshold factor k (3).
    pub factor: f64,
    /// The contacts, in the order of [`Parameters::fig9_phases`].
    pub contacts: Vec<NormalizedContact>,
}

/// Fig. 9 from the map's pipeline ([`DetectionMap::trace`]), so its τ are the Fig. 10 map's.
///
/// # Errors
/// A library error of the engine or of the settings.
pub fn fig9(p: &Parameters) -> Result<Fig9> {
    let w = Whisker::rat_c1();
    let map = DetectionMap::new(&w, map_config(p))?;
    let contact = fig9_contact(p)?;
    let period = 1.0 / p.whisking.frequency;
    let contacts = p
        .fig9_phases
        .iter()
        .map(|&phase| {
            let tr = map.trace(
                Cell {
                    contact,
                    phase,
                    index: 0,
                },
                0.9 * period,
            )?;
            let keep: Vec<usize> = (0..tr.time.len())
                .filter(|&i| tr.time[i] >= tr.onset_s - period)
                .collect();
            Ok(NormalizedContact {
                phase,
                time: keep.iter().map(|&i| tr.time[i] - tr.onset_s).collect(),
                torque: keep.iter().map(|&i| tr.torque[i] / map.sigma_w()).collect(),
                filtered: keep
                    .iter()
                    .map(|&i| tr.filtered[i] / map.sigma_filtered())
                    .collect(),
                end_s: tr.end_s.map(|e| e - tr.onset_s),
                tau_total_s: tr.result.tau_total_s,
                tau_filtered_s: tr.result.tau_filtered_s,
            })
        })
        .collect::<Result<Vec<_>>>()?;
    Ok(Fig9 {
        contact,
        sigma_w: map.sigma_w(),
        sigma_filtered: map.sigma_filtered(),
        factor: map.config().factor,
        contacts,
    })
}

/// Fig. 10A–B: τ_M and τ_M̃ over the grid, with their summaries.
#[derive(Debug, Clone, PartialEq)]
pub struct Fig10 {
    /// The grid (ε × φ_c/φ0).
    pub grid: Grid,
    /// One result per cell, contact-major ([`Grid::cells`]).
    pub cells: Vec<CellResult>,
    /// σ_w (N·m).
    pub sigma_w: f64,
    /// σ_M̃ (N·m).
    pub sigma_filtered: f64,
    /// Summary of τ_M.
    pub total: TauSummary,
    /// Summary of τ_M̃.
    pub filtered: TauSummary,
}

/// Fig. 10A–B: the detection map of rat C1 at the run's settings ([`map_config`]).
///
/// # Errors
/// A library error of the engine or of the settings.
pub fn fig10(p: &Parameters) -> Result<Fig10> {
    let w = Whisker::rat_c1();
    let map = DetectionMap::new(&w, map_config(p))?;
    let (c, r) = (p.map_contacts, p.map_phases);
    let grid = Grid {
        contacts: linspace(c.0, c.1, c.2),
        phases: linspace(r.0, r.1, r.2),
    };
    let cells = map.compute(&grid.cells(), &|_| ())?;
    Ok(Fig10 {
        total: TauSummary::of(cells.iter().map(|c| c.tau_total_s)),
        filtered: TauSummary::of(cells.iter().map(|c| c.tau_filtered_s)),
        sigma_w: map.sigma_w(),
        sigma_filtered: map.sigma_filtered(),
        grid,
        cells,
    })
}

/// How agreement with a paper value is judged.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Tolerance {
    /// |ours − paper| ≤ the paper's error bar (same unit as the value).
    ErrorBar(f64),
    /// The paper gives an order of magnitude (“~”): ours within this factor of it, either way.
    Factor(f64),
    /// The paper gives a rounded value: |ours − paper| ≤ half a unit of its last digit (this value).
    Rounding(f64),
    /// The paper states an inequality without a number: ours > this bound (a number the
    /// inequality implies, e.g. 1 for a ratio, or another of our values).
    Above(f64),
    /// The paper states an inequality without a number: ours < this bound.
    Below(f64),
}

impl Tolerance {
    /// Whether `ours` agrees with the paper's value `paper` (None: the paper gives no number,
    /// which only an inequality can judge).
    pub fn agrees(self, paper: Option<f64>, ours: f64) -> bool {
        match (self, paper) {
            (Tolerance::ErrorBar(e) | Tolerance::Rounding(e), Some(p)) => (ours - p).abs() <= e,
            (Tolerance::Factor(f), Some(p)) => {
                p > 0.0 && ours > 0.0 && (ours / p).max(p / ours) <= f
            }
            (Tolerance::Above(b), _) => ours > b,
            (Tolerance::Below(b), _) => ours < b,
            (_, None) => false,
        }
    }

    /// The numeric size of the tolerance (error bar, factor or half unit) or the inequality's bound.
    pub fn value(self) -> f64 {
        match self {
            Tolerance::ErrorBar(e)
            | Tolerance::Factor(e)
            | Tolerance::Rounding(e)
            | Tolerance::Above(e)
            | Tolerance::Below(e) => e,
        }
    }

    /// A short name of the kind: `error bar`, `factor`, `rounding`, `above`, `below`.
    pub fn kind(self) -> &'static str {
        match self {
            Tolerance::ErrorBar(_) => "error bar",
            Tolerance::Factor(_) => "factor",
            Tolerance::Rounding(_) => "rounding",
            Tolerance::Above(_) => "above",
            Tolerance::Below(_) => "below",
        }
    }
}

/// One of the paper's numbers (or statements) beside ours.
#[derive(Debug, Clone, PartialEq)]
pub struct Comparison {
    /// A stable machine name (`tau_t_minus_s`, …): the key of the report's summary.json.
    pub key: &'static str,
    /// What it is, in words.
    pub quantity: String,
    /// The unit of `paper`, `ours` and the tolerance (SI, or `1` for ratios).
    pub unit: &'static str,
    /// The paper's value; None where the paper states an inequality without a number (the
    /// tolerance then holds the bound).
    pub paper: Option<f64>,
    /// How agreement is judged.
    pub tolerance: Tolerance,
    /// Ours, computed from the presets.
    pub ours: f64,
    /// Where the paper's value is, and how ours is computed.
    pub note: String,
}

impl Comparison {
    /// Whether ours agrees with the paper within the tolerance.
    pub fn agrees(&self) -> bool {
        self.tolerance.agrees(self.paper, self.ours)
    }
}

/// The two presets with their names.
fn presets() -> [(&'static str, Whisker); 2] {
    [
        ("artificial", Whisker::artificial()),
        ("rat-c1", Whisker::rat_c1()),
    ]
}

/// The figures' data that the paper's numbers are read from, each computed once (by
/// [`Computed::of`]): the rows of [`comparisons_of`] that need a figure are there only when it is.
#[derive(Debug, Clone, Default)]
pub struct Computed {
    /// Fig. 5E: the wave fronts of both whiskers.
    pub fig5e: Option<Vec<Front>>,
    /// Fig. 6C–D: the velocity sweep.
    pub fig6cd: Option<VelocitySweep>,
    /// Fig. 8: the simulated approaches at H1–H3.
    pub fig8: Option<Vec<fig8::ApproachRun>>,
    /// Fig. 10: the detection maps.
    pub fig10: Option<Fig10>,
}

impl Computed {
    /// The data of those of Fig. 5E, 6C–D, 8 and 10 that are in `figures`.
    ///
    /// # Errors
    /// A library error of a computation.
    pub fn of(p: &Parameters, figures: &[Figure]) -> Result<Self> {
        let has = |f: Figure| figures.contains(&f);
        Ok(Computed {
            fig5e: has(Figure::Fig5e).then(|| fig5e(p)).transpose()?,
            fig6cd: has(Figure::Fig6cd).then(|| fig6cd(p)).transpose()?,
            fig8: has(Figure::Fig8).then(|| fig8::fig8(&p.fig8)).transpose()?,
            fig10: has(Figure::Fig10).then(|| fig10(p)).transpose()?,
        })
    }
}

/// The paper's headline numbers beside the model's, for every figure: τ and ΔṀ/V at ε = 0.44
/// (Fig. 6C–D), the wave speeds and their ratio (Fig. 5E, §3.3.1), σ_w (§3.4), K vs Eπb⁴/4 (§3.1),
/// f0 at H1–H3 (Fig. 8C) and the comparison of the two detectors on the Fig. 10 map (§3.4).
///
/// # Errors
/// A library error of a computation, or [`Error::Numerical`] if a value comes out non-finite.
pub fn comparisons(p: &Parameters) -> Result<Vec<Comparison>> {
    comparisons_of(p, &Computed::of(p, &Figure::ALL)?)
}

/// The rows of [`comparisons`] that `data` holds the figures of, in the same order; the rows that
/// need no figure (the expected speed ratio, σ_w, K, f0 of the pinned modes) always.
///
/// # Errors
/// As [`comparisons`].
pub fn comparisons_of(p: &Parameters, data: &Computed) -> Result<Vec<Comparison>> {
    let art = Whisker::artificial();
    let rat = Whisker::rat_c1();
    let sigma_w = FreeWhisking::new(&rat, p.whisking, p.whisking_modes)?.sigma_w();
    let mut rows = Vec::new();
    if let Some(sweep) = &data.fig6cd {
        let t_plus: Vec<f64> = sweep.metrics.iter().map(|m| m.t_plus).collect();
        let t_minus: Vec<f64> = sweep.metrics.iter().map(|m| m.t_minus).collect();
        let tau_plus = delay_statistics(&t_plus)?.mean;
        let tau_minus = delay_statistics(&t_minus)?.mean;
        let v_range = format!(
            "mean over V = {:.2}–{:.2} m/s",
            p.velocities.first().copied().unwrap_or(f64::NAN),
            p.velocities.last().copied().unwrap_or(f64::NAN)
        );
        rows.extend([
            Comparison {
                key: "tau_t_mdot_plus_s",
                quantity: format!("τ as t(Ṁ+), artificial, ε = {}", p.contact_fig6),
                unit: "s",
                paper: Some(4.5e-4),
                tolerance: Tolerance::ErrorBar(0.4e-4),
                ours: tau_plus,
                note: format!("Fig. 6D; ours: time of the largest dM/dt at 25 kHz, {v_range}"),
            },
            Comparison {
                key: "tau_t_mdot_minus_s",
                quantity: format!("τ as t(Ṁ−), artificial, ε = {}", p.contact_fig6),
                unit: "s",
                paper: Some(4.5e-4),
                tolerance: Tolerance::ErrorBar(0.4e-4),
                ours: tau_minus,
                note: format!("Fig. 6D; ours: time of the smallest dM/dt at 25 kHz, {v_range}"),
            },
            Comparison {
                key: "delta_mdot_per_velocity_N",
                quantity: format!("ρ of ΔṀ = ρV, artificial, ε = {}", p.contact_fig6),
                unit: "N",
                paper: Some(3.94),
                tolerance: Tolerance::ErrorBar(0.07),
                ours: sweep.fit.slope,
                note:
                    "Fig. 6C; ours: fit through the origin of ΔṀ(V) from central differences at 25 kHz"
                        .into(),
            },
        ]);
    }
    if let Some(fronts) = &data.fig5e {
        let (va, vr) = (fronts[0].fit.speed, fronts[1].fit.speed);
        rows.extend([
            Comparison {
                key: "wave_speed_artificial_m_per_s",
                quantity: format!(
                    "V_w, artificial, ε = {}, V = {} m/s",
                    p.front_contact_artificial, p.velocity_fig57
                ),
                unit: "m/s",
                paper: Some(33.0),
                tolerance: Tolerance::ErrorBar(2.0),
                ours: va,
                note: format!(
                    "Fig. 5E; ours: line through the modal front (minimum of U) at 25 kHz, {} points",
                    fronts[0].time.len()
                ),
            },
            Comparison {
                key: "wave_speed_rat_c1_m_per_s",
                quantity: format!(
                    "V_w, rat C1, ε = {}, V = {} m/s",
                    p.front_contact_real, p.velocity_fig57
                ),
                unit: "m/s",
                paper: Some(13.0),
                tolerance: Tolerance::ErrorBar(1.0),
                ours: vr,
                note: format!(
                    "Fig. 5E; ours: line through the modal front at 6 kHz, {} points",
                    fronts[1].time.len()
                ),
            },
            Comparison {
                key: "wave_speed_ratio_measured",
                quantity: "V_w artificial / V_w rat C1 (measured)".into(),
                unit: "1",
                paper: Some(2.5),
                tolerance: Tolerance::ErrorBar(0.3),
                ours: va / vr,
                note: "§3.3.1; ours: ratio of the two fitted model speeds".into(),
            },
        ]);
    }
    rows.extend([
        Comparison {
            key: "wave_speed_ratio_expected",
            quantity: "α√(E/ρ) artificial / rat C1 (expected ratio)".into(),
            unit: "1",
            paper: Some(2.7),
            tolerance: Tolerance::Rounding(0.05),
            ours: art.wave_speed_scale() / rat.wave_speed_scale(),
            note: "§3.3.1, from Table 1; ours: the same scale from the presets".into(),
        },
        Comparison {
            key: "sigma_w_rat_c1_Nm",
            quantity: format!(
                "σ_w, rat C1, {} Hz, {:.0}° free whisking",
                p.whisking.frequency,
                p.whisking.amplitude.to_degrees()
            ),
            unit: "N·m",
            paper: Some(1e-7),
            tolerance: Tolerance::Factor(2.0),
            ours: sigma_w,
            note: format!(
                "§3.4 (“~10⁻⁷ N m”); ours: steady-state σ of Eq. 11, {} clamped–free modes",
                p.whisking_modes
            ),
        },
        Comparison {
            key: "k_artificial_Nm2",
            quantity: "K of M = K·C vs Eπb⁴/4, artificial".into(),
            unit: "N·m²",
            paper: Some(1.8e-4),
            tolerance: Tolerance::ErrorBar(0.1e-4),
            ours: art.bending_stiffness_base(),
            note: "Fig. 3A (measured K); ours: Eπb⁴/4 of the preset (E = 1.19 GPa, b = 600 µm)"
                .into(),
        },
    ]);
    for (i, (&d, h)) in p.f0_distances.iter().zip(["H1", "H2", "H3"]).enumerate() {
        let eps = rat.contact_from_distance(d)?;
        let modes = ModeSet::new(Boundary::ClampedPinned { contact: eps }, 1)?;
        let f0 = rat.frequency_hz(modes.modes()[0].mu());
        rows.push(Comparison {
            key: ["f0_h1_hz", "f0_h2_hz", "f0_h3_hz"][i],
            quantity: format!("f0, rat C1 pinned at {h} (d = {:.2} cm)", d * 100.0),
            unit: "Hz",
            paper: Some(300.0),
            tolerance: Tolerance::Factor(2.0),
            ours: f0,
            note: "§3.4, Fig. 8C–D (“around 300 Hz”); ours: first clamped–pinned mode".into(),
        });
    }
    let approach = data.fig8.as_deref().unwrap_or_default();
    for (i, (r, h)) in approach.iter().zip(["H1", "H2", "H3"]).enumerate() {
        rows.push(Comparison {
            key: ["f0_sim_h1_hz", "f0_sim_h2_hz", "f0_sim_h3_hz"][i],
            quantity: format!(
                "f0 after simulated contacts at {h} (d = {:.2} cm)",
                r.distance * 100.0
            ),
            unit: "Hz",
            paper: Some(300.0),
            tolerance: Tolerance::Factor(2.0),
            ours: r.spectra.f0.unwrap_or(f64::NAN),
            note: format!(
                "Fig. 8C (“around 300 Hz”, decreasing with d); ours: peak above 80 Hz of the PSD over \
                 14.7 ms after each of {} simulated contacts (finite elements, whole whisker)",
                r.onsets.len()
            ),
        });
    }
    if let Some(map) = &data.fig10 {
        let grid = format!(
            "{} × {} grid of ε × φ_c/φ0, rat C1",
            map.grid.contacts.len(),
            map.grid.phases.len()
        );
        rows.push(Comparison {
            key: "detected_fraction_total",
            quantity: "detected fraction, total torque (M > 3σ_w), Fig. 10A".into(),
            unit: "1",
            paper: None,
            tolerance: Tolerance::Below(map.filtered.detected_fraction),
            ours: map.total.detected_fraction,
            note: format!(
                "§3.4: “The number of undetected contacts (white zones in Figure 10) is larger in the case \
                 of the τ_M map than in the case of the τ_M̃ map” (no number given): the bound is our \
                 band-passed fraction; ours: {grid}"
            ),
        });
        rows.push(Comparison {
            key: "detected_fraction_filtered",
            quantity: "detected fraction, band-passed torque (M̃ > 3σ_M̃), Fig. 10B".into(),
            unit: "1",
            paper: None,
            tolerance: Tolerance::Above(map.total.detected_fraction),
            ours: map.filtered.detected_fraction,
            note: format!(
                "§3.4 (as above; abstract: “faster and more robust”): the bound is our \
                 total-torque fraction; ours: {grid}"
            ),
        });
        rows.push(Comparison {
            key: "tau_median_filtered_over_total",
            quantity: "median τ_M̃ / median τ_M (detected cells)".into(),
            unit: "1",
            paper: None,
            tolerance: Tolerance::Below(1.0),
            ours: map.filtered.median_s / map.total.median_s,
            note: format!(
                "abstract: detection on the vibrational signal “is faster”; ours: medians {:.3} ms and \
                 {:.3} ms, {grid}",
                map.filtered.median_s * 1e3,
                map.total.median_s * 1e3
            ),
        });
        rows.push(Comparison {
            key: "tau_iqr_filtered_over_total",
            quantity: "IQR of τ_M̃ / IQR of τ_M (detected cells)".into(),
            unit: "1",
            paper: None,
            tolerance: Tolerance::Below(1.0),
            ours: map.filtered.iqr_s / map.total.iqr_s,
            note: format!(
                "§3.4: “the dynamical detection gives an almost flat distribution of detection times … in \
                 contrast with the total torque”; ours: IQRs {:.3} ms and {:.3} ms, {grid}",
                map.filtered.iqr_s * 1e3,
                map.total.iqr_s * 1e3
            ),
        });
    }
    if let Some(r) = rows.iter().find(|r| !r.ours.is_finite()) {
        return Err(Error::Numerical {
            context: "reproduce::comparisons",
            detail: format!("{} came out as {}", r.key, r.ours),
        });
    }
    Ok(rows)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_round_trip() {
        for f in Figure::ALL {
            assert_eq!(Figure::from_name(f.name()), Some(f));
        }
        assert_eq!(Figure::from_name(" FIG7 "), Some(Figure::Fig7));
        assert_eq!(Figure::from_name("fig8"), Some(Figure::Fig8));
        assert_eq!(Figure::from_name("fig11"), None);
    }

    #[test]
    fn tolerances_judge_as_documented() {
        assert!(Tolerance::ErrorBar(0.1).agrees(Some(1.0), 1.09));
        assert!(!Tolerance::ErrorBar(0.1).agrees(Some(1.0), 1.11));
        assert!(Tolerance::Factor(2.0).agrees(Some(1.0), 0.5));
        assert!(!Tolerance::Factor(2.0).agrees(Some(1.0), 2.01));
        assert!(!Tolerance::Factor(2.0).agrees(Some(1.0), -1.0));
        // A value needs the paper's number; an inequality needs only its bound.
        assert!(!Tolerance::ErrorBar(0.1).agrees(None, 1.0));
        assert!(Tolerance::Below(1.0).agrees(None, 0.9));
        assert!(!Tolerance::Above(1.0).agrees(None, 0.9));
    }

    #[test]
    fn model_figures_follow_the_physics() {
        let p = Parameters::quick();
        // Eq. 12: the scaled model rates of both whiskers fall on the master curve.
        let m = fig4d(&p).unwrap();
        for pts in &m.points {
            for (x, y) in pts.x.iter().zip(&pts.ordinate) {
                let c = statics::master_curve(*x);
                assert!((y / c - 1.0).abs() < 1e-9, "{} at x = {x}", pts.whisker);
            }
        }
        // Fig. 6C: the model is linear, so ΔṀ = ρV holds exactly and the delays do not depend on V.
        let s = fig6cd(&p).unwrap();
        assert!(s.fit.r_squared > 1.0 - 1e-12, "{:?}", s.fit);
        assert!(s.metrics.windows(2).all(|w| w[0].t_plus == w[1].t_plus));
        // Fig. 6A: the quasi-static torque rate is Table 2's at ε = 0.44.
        let t = fig6ab(&p).unwrap();
        let expect = statics::torque_rate_fixed(&Whisker::artificial(), 0.44).unwrap() * 0.689;
        let i = t.time.len() - 1;
        assert!((t.torque_qs[i] / t.time[i] / expect - 1.0).abs() < 1e-9);
    }
}
