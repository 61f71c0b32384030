//! The deflection wave after a shock (§3.3.1, Fig. 5): the deflection U(s,t) − U(s,0), the position of
//! its minimum (the wave front, black disks of Fig. 5C–D) over time.
//!
//! One implementation of the front position, [`minimum_position`], serves modal profiles
//! ([`shock_front_track`]) and measured ones (tracked videos, [`crate::track::front_position`]).

use crate::dynamics::shock::Shock;
use crate::error::{Error, Result};
use crate::numeric::extremum::minimum_position;

/// One point of a front track.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FrontPoint {
    /// Time after the shock (s).
    pub time: f64,
    /// Front coordinate s.
    pub s: f64,
    /// Distance of the front from the base, L(1 − s) (m) (Fig. 5E's ordinate).
    pub distance: f64,
}

/// The front of a modal shock response at the given times (> 0), the deflection sampled on `points`
/// values of s in [ε, 1]. (The whisker is straight at the shock, so U(s,0) = 0.)
pub fn shock_front_track(
    shock: &Shock,
    length: f64,
    times: &[f64],
    points: usize,
) -> Result<Vec<FrontPoint>> {
    if !(3..=1_000_000).contains(&points) {
        return Err(Error::invalid("points", points, "in [3, 1000000]"));
    }
    let eps = shock.contact();
    let s = crate::numeric::grid::linspace(eps, 1.0, points);
    let grid = shock.profile_grid(&s)?;
    let mut out = Vec::with_capacity(times.len());
    for &t in times {
        if !(t.is_finite() && t > 0.0) {
            return Err(Error::invalid(
                "time",
                t,
                "finite and > 0 s (after the shock)",
            ));
        }
        let u = grid.at(t);
        if let Some(sf) = minimum_position(&s, &u) {
            out.push(FrontPoint {
                time: t,
                s: sf,
                distance: length * (1.0 - sf),
            });
        }
    }
    Ok(out)
}

/// The front of a fixed-whisker shock as a camera at `rate` (Hz) would follow it: one point per frame
/// after the shock, for at most twice the time the scale speed α√(E/ρ) takes to cross the contact
/// distance d0 (and at most 400 frames), stopped once the front is closer to the base than
/// `stop_fraction`·d0. Shared by `vibrissa wavefront` and the reproduction report.
pub fn camera_front_track(
    shock: &Shock,
    whisker: &crate::Whisker,
    rate: f64,
    points: usize,
    stop_fraction: f64,
) -> Result<Vec<FrontPoint>> {
    if !(rate.is_finite() && rate > 0.0) {
        return Err(Error::invalid("rate", rate, "finite and > 0 Hz"));
    }
    if !(stop_fraction.is_finite() && stop_fraction > 0.0 && stop_fraction < 1.0) {
        return Err(Error::invalid("stop_fraction", stop_fraction, "in (0, 1)"));
    }
    let d0 = whisker.distance_from_contact(shock.contact());
    let horizon = (2.0 * d0 / whisker.wave_speed_scale()).min(400.0 / rate);
    let frames = ((horizon * rate).ceil() as usize).max(3);
    let times: Vec<f64> = (1..=frames).map(|k| k as f64 / rate).collect();
    let mut track = shock_front_track(shock, whisker.length(), &times, points)?;
    if let Some(cut) = track.iter().position(|q| q.distance < stop_fraction * d0) {
        track.truncate(cut);
    }
    Ok(track)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Whisker;
    use crate::dynamics::shock::ShockKind;

    #[test]
    fn front_travels_from_the_contact_to_the_base_at_the_scale_speed() {
        // The front leaves the contact and moves towards the base; its speed is of the order of the
        // dimensional scale α√(E/ρ) (§3.3.1) — here within a factor 2 to 5 above it.
        for (w, eps) in [(Whisker::artificial(), 0.21), (Whisker::rat_c1(), 0.19)] {
            let sh = Shock::new(&w, eps, ShockKind::Fixed { velocity: 0.99 }, 120).unwrap();
            let d0 = w.distance_from_contact(eps);
            let tscale = d0 / w.wave_speed_scale();
            let times: Vec<f64> = (1..=10).map(|k| k as f64 * 0.01 * tscale).collect();
            let track = shock_front_track(&sh, w.length(), &times, 600).unwrap();
            assert_eq!(track.len(), 10);
            for p in track.windows(2) {
                assert!(p[1].distance < p[0].distance + 1e-4 * d0, "{track:?}");
            }
            assert!(track[0].distance < d0);
            let speed = (track[0].distance - track[9].distance) / (track[9].time - track[0].time);
            let ratio = speed / w.wave_speed_scale();
            assert!(
                ratio > 2.0 && ratio < 5.0,
                "speed {speed} m/s = {ratio} × α√(E/ρ)"
            );
        }
    }
}
