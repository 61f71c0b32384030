//! Shocks (Eq. 6–7, Fig. 6–7), the deflection wave front (§3.3.1, Fig. 5) and whisking, free
//! (Eq. 8–11) and against an object (§3.4).

use crate::convert::{arr, arr2, invalid, lib_err};
use crate::whisker::{PyWhisker, py_dict};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};
use vibrissa::dynamics::contact::{EventKind, WhiskingContact};
use vibrissa::dynamics::shock::{RotationStart, Shock, ShockKind};
use vibrissa::dynamics::wavefront::camera_front_track;
use vibrissa::dynamics::whisking::{FreeWhisking, Whisking};
use vibrissa::numeric::sampling::series_length;

fn shock_kind(
    experiment: &str,
    velocity: Option<f64>,
    angular_velocity: Option<f64>,
    rotation_start: &str,
) -> PyResult<ShockKind> {
    match (experiment, velocity, angular_velocity) {
        ("fixed", Some(v), None) => Ok(ShockKind::Fixed { velocity: v }),
        ("rotating", None, Some(g)) => Ok(ShockKind::Rotating {
            angular_velocity: g,
            start: match rotation_start {
                "moving" => RotationStart::Moving,
                "at-rest" => RotationStart::AtRest,
                other => {
                    return Err(invalid(
                        "rotation_start",
                        format!("'{other}'"),
                        "'moving' or 'at-rest'",
                    ));
                }
            },
        }),
        ("fixed", _, _) => Err(invalid(
            "velocity",
            "missing or with angular_velocity",
            "the object's velocity V (m/s) alone for experiment='fixed'",
        )),
        ("rotating", _, _) => Err(invalid(
            "angular_velocity",
            "missing or with velocity",
            "the base's angular velocity (rad/s) alone for experiment='rotating'",
        )),
        (other, _, _) => Err(invalid(
            "experiment",
            format!("'{other}'"),
            "'fixed' or 'rotating'",
        )),
    }
}

/// The base torque after a shock, sampled as a camera would (`vibrissa shock`).
#[pyfunction]
#[pyo3(signature = (whisker, experiment, contact, velocity, angular_velocity, rotation_start, modes, duration, rate, offset, derivative))]
#[allow(clippy::too_many_arguments)]
fn shock<'py>(
    py: Python<'py>,
    whisker: PyWhisker,
    experiment: &str,
    contact: f64,
    velocity: Option<f64>,
    angular_velocity: Option<f64>,
    rotation_start: &str,
    modes: usize,
    duration: f64,
    rate: f64,
    offset: f64,
    derivative: &str,
) -> PyResult<Bound<'py, PyDict>> {
    let w = whisker.0;
    let kind = shock_kind(experiment, velocity, angular_velocity, rotation_start)?;
    let exact = match derivative {
        "central" => false,
        "exact" => true,
        other => {
            return Err(invalid(
                "derivative",
                format!("'{other}'"),
                "'central' or 'exact'",
            ));
        }
    };
    let (shock, series, metrics, mdot) = py
        .detach(|| -> vibrissa::Result<_> {
            let shock = Shock::new(&w, contact, kind, modes)?;
            let series = shock.sample(rate, duration, offset)?;
            let (metrics, mdot) = series.signature(rate, exact)?;
            Ok((shock, series, metrics, mdot))
        })
        .map_err(lib_err)?;
    let speed = kind.contact_speed(&w);
    let d = py_dict(py)?;
    d.set_item("contact", shock.contact())?;
    d.set_item("torque_rate", shock.torque_rate_qs())?;
    d.set_item("delta_mdot", metrics.delta_mdot)?;
    d.set_item("mdot_plus", metrics.mdot_plus)?;
    d.set_item("mdot_minus", metrics.mdot_minus)?;
    d.set_item("t_mdot_plus", metrics.t_plus)?;
    d.set_item("t_mdot_minus", metrics.t_minus)?;
    d.set_item("delta_mdot_per_contact_speed", metrics.delta_mdot / speed)?;
    d.set_item("time_s", arr(py, series.time))?;
    d.set_item("torque_Nm", arr(py, series.torque))?;
    d.set_item("torque_qs_Nm", arr(py, series.torque_qs))?;
    d.set_item("torque_dyn_Nm", arr(py, series.torque_dyn))?;
    d.set_item("curvature_per_m", arr(py, series.curvature))?;
    d.set_item("mdot_Nm_per_s", arr(py, mdot))?;
    Ok(d)
}

/// Deflection profiles U(s, t) (m) of a shock at the given times: shape (len(times), len(s)).
#[pyfunction]
#[pyo3(signature = (whisker, experiment, contact, velocity, angular_velocity, rotation_start, modes, s, times))]
#[allow(clippy::too_many_arguments)]
fn shock_profiles<'py>(
    py: Python<'py>,
    whisker: PyWhisker,
    experiment: &str,
    contact: f64,
    velocity: Option<f64>,
    angular_velocity: Option<f64>,
    rotation_start: &str,
    modes: usize,
    s: numpy::PyReadonlyArray1<'py, f64>,
    times: numpy::PyReadonlyArray1<'py, f64>,
) -> PyResult<Bound<'py, numpy::PyArray2<f64>>> {
    let w = whisker.0;
    let kind = shock_kind(experiment, velocity, angular_velocity, rotation_start)?;
    let s = crate::convert::samples(&s);
    let times = crate::convert::samples(&times);
    if let Some(t) = times.iter().find(|t| !(t.is_finite() && **t >= 0.0)) {
        return Err(invalid("times", t, "finite and >= 0 s"));
    }
    let rows = py
        .detach(|| -> vibrissa::Result<Vec<Vec<f64>>> {
            let shock = Shock::new(&w, contact, kind, modes)?;
            let grid = shock.profile_grid(&s)?;
            Ok(times.iter().map(|&t| grid.at(t)).collect())
        })
        .map_err(lib_err)?;
    arr2(py, &rows, s.len())
}

/// The wave front of a fixed-whisker shock as a camera at `rate` follows it, and its speed fit
/// (`vibrissa wavefront`).
#[pyfunction]
#[pyo3(signature = (whisker, contact, velocity, modes, points, rate, stop_fraction, window))]
#[allow(clippy::too_many_arguments)]
fn wavefront<'py>(
    py: Python<'py>,
    whisker: PyWhisker,
    contact: f64,
    velocity: f64,
    modes: usize,
    points: usize,
    rate: f64,
    stop_fraction: f64,
    window: Option<(f64, f64)>,
) -> PyResult<Bound<'py, PyDict>> {
    let w = whisker.0;
    let (from, to) = window.unwrap_or((0.0, f64::INFINITY));
    let (track, fit) = py
        .detach(|| -> vibrissa::Result<_> {
            let shock = Shock::new(&w, contact, ShockKind::Fixed { velocity }, modes)?;
            let track = camera_front_track(&shock, &w, rate, points, stop_fraction)?;
            let time: Vec<f64> = track.iter().map(|p| p.time).collect();
            let front: Vec<f64> = track.iter().map(|p| p.distance).collect();
            let fit = vibrissa::fit::wave_speed::wave_speed_in(&time, &front, (from, to))?;
            Ok((track, fit))
        })
        .map_err(lib_err)?;
    let d = py_dict(py)?;
    d.set_item("time_s", arr(py, track.iter().map(|p| p.time).collect()))?;
    d.set_item(
        "front_m",
        arr(py, track.iter().map(|p| p.distance).collect()),
    )?;
    d.set_item("front_s", arr(py, track.iter().map(|p| p.s).collect()))?;
    d.set_item("speed", fit.fit.speed)?;
    d.set_item("speed_stderr", fit.fit.speed_stderr)?;
    d.set_item("speed_early", fit.early)?;
    d.set_item("speed_late", fit.late)?;
    d.set_item("wave_speed_scale", w.wave_speed_scale())?;
    d.set_item("contact_distance_m", w.distance_from_contact(contact))?;
    Ok(d)
}

/// Free whisking in air (Eq. 8–11): σ_w, the steady amplitude, the rigid-body reference and,
/// when `duration` is given, the torque from rest sampled at `rate` (`vibrissa whisk`).
#[pyfunction]
#[pyo3(signature = (whisker, frequency, amplitude, modes, duration, rate))]
fn whisk_free<'py>(
    py: Python<'py>,
    whisker: PyWhisker,
    frequency: f64,
    amplitude: f64,
    modes: usize,
    duration: Option<f64>,
    rate: f64,
) -> PyResult<Bound<'py, PyDict>> {
    let w = whisker.0;
    let whisking = Whisking {
        amplitude,
        frequency,
        phase: 0.0,
    };
    let (fw, series) = py
        .detach(|| -> vibrissa::Result<_> {
            let fw = FreeWhisking::new(&w, whisking, modes)?;
            let series = match duration {
                None => None,
                Some(d) => {
                    let n = series_length(d, rate, 0)?;
                    let t: Vec<f64> = (0..n).map(|j| j as f64 / rate).collect();
                    let angle: Vec<f64> = t.iter().map(|&t| whisking.angle(t)).collect();
                    let torque: Vec<f64> = t.iter().map(|&t| fw.torque(t)).collect();
                    Some((t, angle, torque))
                }
            };
            Ok((fw, series))
        })
        .map_err(lib_err)?;
    let d = py_dict(py)?;
    d.set_item("sigma_w", fw.sigma_w())?;
    d.set_item("amplitude", fw.steady_amplitude())?;
    d.set_item("rigid_inertia_amplitude", fw.rigid_amplitude())?;
    d.set_item(
        "first_free_frequency_hz",
        w.frequency_hz(fw.modes().mus()[0]),
    )?;
    if let Some((t, angle, torque)) = series {
        d.set_item("time_s", arr(py, t))?;
        d.set_item("angle_rad", arr(py, angle))?;
        d.set_item("torque_Nm", arr(py, torque))?;
    }
    Ok(d)
}

/// Whisking against an object at ε met at φ_c = phase·φ0 in protraction, from steady free whisking
/// at the start of a protraction (§3.4, `vibrissa whisk --contact`).
#[pyfunction]
#[pyo3(signature = (whisker, contact, phase, frequency, amplitude, modes, duration, rate, band, order))]
#[allow(clippy::too_many_arguments)]
fn whisk_contact<'py>(
    py: Python<'py>,
    whisker: PyWhisker,
    contact: f64,
    phase: f64,
    frequency: f64,
    amplitude: f64,
    modes: usize,
    duration: f64,
    rate: f64,
    band: (f64, f64),
    order: usize,
) -> PyResult<Bound<'py, PyDict>> {
    use vibrissa::signal::filter::{Band, FilterSpec};
    let w = whisker.0;
    let whisking = Whisking {
        amplitude,
        frequency,
        phase: 0.0,
    };
    let filter = FilterSpec {
        order,
        band: Band::Bandpass(band.0, band.1),
        zero_phase: false,
    };
    let (run, filtered, fw, t0) = py
        .detach(|| -> vibrissa::Result<_> {
            let (run, t0) =
                WhiskingContact::trial(&w, whisking, contact, phase, modes, duration, rate)?;
            let filtered = filter.apply(&run.torque, rate)?;
            let fw = FreeWhisking::new(&w, whisking, modes)?;
            Ok((run, filtered, fw, t0))
        })
        .map_err(lib_err)?;
    let d = py_dict(py)?;
    d.set_item("sigma_w", fw.sigma_w())?;
    d.set_item("amplitude", fw.steady_amplitude())?;
    d.set_item("start_s", t0)?;
    let events = PyList::empty(py);
    for e in &run.events {
        let ev = PyDict::new(py);
        ev.set_item(
            "kind",
            match e.kind {
                EventKind::Contact => "contact",
                EventKind::Detach => "detach",
            },
        )?;
        ev.set_item("time_s", e.time)?;
        ev.set_item("angle_rad", e.angle)?;
        events.append(ev)?;
    }
    d.set_item("events", events)?;
    d.set_item("time_s", arr(py, run.time))?;
    d.set_item("angle_rad", arr(py, run.angle))?;
    d.set_item("torque_Nm", arr(py, run.torque))?;
    d.set_item("torque_filtered_Nm", arr(py, filtered))?;
    d.set_item("in_contact", arr(py, run.in_contact))?;
    Ok(d)
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(shock, m)?)?;
    m.add_function(wrap_pyfunction!(shock_profiles, m)?)?;
    m.add_function(wrap_pyfunction!(wavefront, m)?)?;
    m.add_function(wrap_pyfunction!(whisk_free, m)?)?;
    m.add_function(wrap_pyfunction!(whisk_contact, m)?)?;
    Ok(())
}
