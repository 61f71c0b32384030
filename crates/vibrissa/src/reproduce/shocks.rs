//! Fig. 5E, 6 and 7: the fixed-whisker shocks of the artificial whisker (and the wave fronts of
//! both presets), sampled at the camera rate with their metrics.

use super::*;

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
