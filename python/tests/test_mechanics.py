"""Shocks, the wave front, whisking and the simulator through Python, against limits and
invariants of the linear model that do not come from vibrissa's own output."""

import math
import pathlib
import warnings

import numpy as np
import pytest
from scipy import integrate

import vibrissa

ROOT = pathlib.Path(__file__).resolve().parents[2]


def _unit_load_rate(w, eps):
    L, d = w.length, w.distance_from_contact(eps)
    flex, _ = integrate.quad(lambda x: (d - x) ** 2 / (w.ei_base * (1 - x / L) ** 4), 0, d)
    return d / flex


def test_a_heavily_damped_shock_settles_on_the_quasi_static_torque():
    # With ζ = 0.6 the vibrations die within a few periods: M(t) → (M/δ)·V·t (Table 2).
    w = vibrissa.Whisker.preset("artificial").with_zeta(0.6)
    v, eps = 0.5, 0.44
    r = vibrissa.shock(w, contact=eps, velocity=v, duration=0.05, rate=20e3)
    late = r.time_s > 0.04
    expected = _unit_load_rate(w, eps) * v * r.time_s[late]
    np.testing.assert_allclose(r.torque_Nm[late], expected, rtol=2e-3)
    np.testing.assert_allclose(r.torque_Nm, r.torque_qs_Nm + r.torque_dyn_Nm, rtol=1e-12, atol=1e-18)


def test_the_dynamic_signature_is_linear_in_the_velocity():
    w = vibrissa.Whisker.preset("artificial")
    a = vibrissa.shock(w, contact=0.44, velocity=0.3)
    b = vibrissa.shock(w, contact=0.44, velocity=0.6)
    assert b.delta_mdot == pytest.approx(2 * a.delta_mdot, rel=1e-12)
    assert b.delta_mdot_per_contact_speed == pytest.approx(a.delta_mdot_per_contact_speed, rel=1e-12)
    df = a.to_pandas()
    assert list(df.columns)[:2] == ["time_s", "torque_Nm"] and len(df) == len(a.time_s)


def test_profiles_start_straight_and_are_pinned_at_the_contact():
    w = vibrissa.Whisker.preset("artificial")
    eps = 0.44
    s = np.linspace(eps, 1.0, 50)
    U = vibrissa.shock_profiles(w, s, [0.0, 1e-3], contact=eps, velocity=0.689)
    assert U.shape == (2, 50)
    assert np.abs(U[0]).max() < 1e-12
    # The object has moved by V·t at the contact; the base is clamped.
    assert U[1, 0] == pytest.approx(-0.689 * 1e-3, rel=1e-6) or U[1, 0] == pytest.approx(0.689e-3, rel=1e-6)
    assert abs(U[1, -1]) < 1e-12


def test_the_wave_front_travels_at_the_cone_speed_scale():
    # §3.3.1: the front speed is of the order of α√(E/ρ) (Fig. 5E: a constant speed).
    w = vibrissa.Whisker.preset("rat-c1")
    f = vibrissa.wavefront(w, contact=0.2, velocity=0.99, modes=60, points=400)
    assert f.wave_speed_scale == pytest.approx(w.alpha * math.sqrt(w.E / w.rho))
    assert 0.3 < f.speed / f.wave_speed_scale < 3
    assert np.all(np.diff(f.time_s) > 0)
    # The halves of the fit, by numpy's own least squares on the points of the track.
    n = len(f.time_s) // 2
    for part, speed in ((slice(0, max(n, 3)), f.speed_early), (slice(min(n, len(f.time_s) - 3), None), f.speed_late)):
        slope = np.polyfit(f.time_s[part], f.front_m[part], 1)[0]
        assert speed == pytest.approx(abs(slope), rel=1e-9)


def test_free_whisking_is_rigid_far_below_resonance():
    # The rat C1's first clamped-free mode is near 44 Hz: at 2 Hz the whisker turns as a rigid
    # body (torque I·φ0·Ω²); at 15 Hz the flexible whisker needs more torque, less than a single
    # mode's amplification 1/(1 − (f/f1)²) would give.
    w = vibrissa.Whisker.preset("rat-c1")
    phi0 = math.radians(10)
    slow = vibrissa.whisk(w, frequency=2, amplitude=phi0)
    assert slow.amplitude == pytest.approx(w.inertia_base * phi0 * (2 * math.pi * 2) ** 2, rel=0.01)
    r = vibrissa.whisk(w, frequency=15, amplitude=phi0, duration=0.2)
    rigid = w.inertia_base * phi0 * (2 * math.pi * 15) ** 2
    one_mode = rigid / (1 - (15 / r.first_free_frequency_hz) ** 2)
    assert rigid < r.amplitude < one_mode
    assert len(r.time_s) == len(r.torque_Nm) == 10001    # both ends of [0, 0.2] s


def test_whisking_against_an_object_contacts_at_the_phase():
    w = vibrissa.Whisker.preset("rat-c1")
    phi0 = math.radians(10)
    run = vibrissa.whisk(w, contact=0.5, phase=0.3, duration=0.1)
    first = next(e for e in run.events if e.kind == "contact")
    # ObjectPlacement::SteadyContact: the first contact happens when φ passes φ_c in protraction.
    assert first.angle_rad == pytest.approx(0.3 * phi0, abs=1e-6)
    assert run.in_contact.max() == 1.0
    with pytest.raises(ValueError, match="phase"):
        vibrissa.whisk(w, contact=0.5, phase=1.2)
    with pytest.raises(ValueError, match="phase"):
        vibrissa.whisk(w, contact=0.5)


def test_simulate_takes_a_file_or_the_same_keys():
    keys = {"duration_s": 0.01, "rate_hz": 50000, "whisker": {"preset": "artificial"},
            "base": {"motion": "fixed"},
            "object": [{"distance_m": 0.04074, "position_m": -1e-4, "velocity_m_s": 0.86}],
            "output": {"plot": True}}
    a = vibrissa.simulate(keys)
    b = vibrissa.simulate(ROOT / "examples" / "fixed-shock-fast.toml")
    np.testing.assert_array_equal(a.torque_Nm, b.torque_Nm)
    assert [e.kind for e in a.events][:1] == ["contact"]
    assert list(a.to_pandas().columns) == ["time_s", "angle_rad", "torque_Nm", "curvature_per_m",
                                           "contact_force_N"]
    with pytest.raises(ValueError, match="duraton_s|unknown field"):
        vibrissa.simulate({**keys, "duraton_s": 1})


def test_contacts_that_chatter_are_warned_of():
    # As `vibrissa simulate` warns (the rule is the library's `simulate::chatter_warning`): 1° of
    # whisking against a pole met at 0.5°, 400 segments, the default ρ∞ (docs/simulator.md, "1°
    # whisking": from the first onset at 5.6 ms the pressed contact is let go and met again at
    # every step). The run above, one impact, does not warn.
    keys = {"duration_s": 0.008, "rate_hz": 25000, "whisker": {"preset": "rat-c1"},
            "base": {"motion": "whisking", "amplitude_deg": 1, "frequency_hz": 15},
            "object": [{"distance_m": 0.02, "angle_deg": 0.5}],
            "model": {"geometry": "exact", "elements": 400, "substeps": 4}}
    with pytest.warns(UserWarning, match="contacts last less than two output samples"):
        run = vibrissa.simulate(keys)
    assert sum(e.kind == "contact" for e in run.events) >= 20
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        vibrissa.simulate(ROOT / "examples" / "fixed-shock-fast.toml")


def test_detect_is_the_threshold_crossing_numpy_and_scipy_find():
    # Free whisking as a 15 Hz sine, then a contact at t_c adding a ramp (quasi-static loading) and
    # a 300 Hz ring: τ_M and τ_M̃ recomputed with numpy and scipy.signal from §3.4's definitions.
    from scipy import signal as ss

    fs, fw, A = 50e3, 15.0, 1e-7
    t = np.arange(int(0.5 * fs)) / fs
    tc = 0.3 + 3.3e-4
    x = A * np.sin(2 * np.pi * fw * t)
    after = t >= tc
    x[after] += 4e-6 * (t[after] - tc) + 2e-8 * np.sin(2 * np.pi * 300 * (t[after] - tc))
    rep = vibrissa.detect(x, fs, [tc], free_window=(0.0, 0.2))
    cycles = int(0.2 * fw)
    n = int(round(cycles * fs / fw))
    sigma_w = np.std(x[:n])
    assert rep.sigma_w == pytest.approx(sigma_w, rel=1e-9)
    xf = ss.sosfilt(ss.butter(1, [80, 1000], "bandpass", output="sos", fs=fs), x)
    sigma_f = np.std(xf[:n])
    assert rep.sigma_filtered == pytest.approx(sigma_f, rel=1e-9)
    first = lambda y, s: t[after][np.argmax(y[after] > 3 * s)] - tc
    assert rep.detections[0].tau_total_s == pytest.approx(first(x, sigma_w), abs=1e-12)
    assert rep.detections[0].tau_filtered_s == pytest.approx(first(xf, sigma_f), abs=1e-12)
    with pytest.raises(ValueError, match="onset"):
        vibrissa.detect(x, fs, [10.0], free_window=(0.0, 0.2))
