"""NWB files: written with pynwb's core types, read back, and checked by nwbinspector."""

from datetime import datetime, timezone

import numpy as np
import pytest

import vibrissa

pynwb = pytest.importorskip("pynwb")


def _traced(nw=2, nf=50, points=30, fps=500.0, px=60e-6):
    rng = np.random.default_rng(0)
    arc = np.arange(points, dtype=float)
    ang = 10 + rng.standard_normal((nw, nf))
    x = 100 + arc[None, None, :] * np.cos(np.radians(ang))[..., None]
    y = 50 + arc[None, None, :] * np.sin(np.radians(ang))[..., None]
    x[0, 3, 20:] = np.nan
    y[0, 3, 20:] = np.nan
    curv = 1e-3 * rng.standard_normal((nw, nf))
    t = vibrissa.Traced(
        x_px=x, y_px=y, arc_px=arc, base_px=np.array([[100.0, 50.0]] * nw),
        length_px=np.full((nw, nf), points - 1.0), angle_deg=ang, curvature_per_px=curv,
        lost=np.zeros((nw, nf)), bridged_px=np.zeros((nw, nf)), frame=np.arange(nf, dtype=float),
        time_s=np.arange(nf) / fps, fps=fps, pixel_size_m=px,
        settings={"source": "synthetic", "at_px": [5.0, 25.0], "spacing_px": 1.0})
    return vibrissa.torque(t, "rat-c1", reference=(0, 10))


def _write(path, traced, **kw):
    vibrissa.nwb.write(
        path, traced, subject_id="rat-7", species="Rattus norvegicus", sex="M", age="P60D",
        session_start_time=datetime(2017, 1, 9, 14, 0, tzinfo=timezone.utc),
        session_description="Whisking against a pole, C-row whiskers traced at 500 fps.",
        institution="Laboratoire Jean Perrin", lab="Wandersman", experimenter=["Doe, Jane"],
        whisker="rat-c1", **kw)


def test_a_session_round_trips(tmp_path):
    tr = _traced()
    rep = vibrissa.DetectionReport(sigma_w=1.0, sigma_filtered=0.5, filtered=np.zeros(1),
                                   detections=[vibrissa.Detection(0.02, 0.001, None)])
    path = tmp_path / "session.nwb"
    _write(path, tr, contacts=[(0.02, 0.05, 1)], detections=rep)
    back = vibrissa.nwb.read(path)
    np.testing.assert_allclose(back.angle_deg, tr.angle_deg, rtol=1e-13)
    np.testing.assert_array_equal(back.curvature_per_m, tr.curvature_per_m)
    np.testing.assert_array_equal(back.torque_Nm, tr.torque_Nm)
    np.testing.assert_array_equal(back.x_px, tr.x_px)
    np.testing.assert_allclose(back.time_s, tr.time_s, rtol=1e-15, atol=1e-15)
    assert back.pixel_size_m == 60e-6 and back.fps == 500.0
    assert back.contacts[0]["start_time"] == 0.02 and back.contacts[0]["whisker"] == 1
    assert back.contacts[0]["tau_total_s"] == 0.001 and np.isnan(back.contacts[0]["tau_filtered_s"])
    assert back.whiskers[0]["b_m"] == 88e-6
    assert back.settings["at_px"] == [5.0, 25.0]
    with pytest.raises(FileExistsError):
        _write(path, tr)


def test_nwbinspector_finds_no_critical_issue_nor_violation(tmp_path):
    nwbinspector = pytest.importorskip("nwbinspector")
    path = tmp_path / "session.nwb"
    _write(path, _traced(), contacts=[(0.02, 0.05)])
    messages = list(nwbinspector.inspect_nwbfile(nwbfile_path=str(path)))
    bad = [m for m in messages if m.importance.name in ("CRITICAL", "BEST_PRACTICE_VIOLATION",
                                                        "PYNWB_VALIDATION", "ERROR")]
    assert not bad, "\n".join(f"{m.importance.name}: {m.check_function_name}: {m.message}"
                              for m in bad)


def test_write_refuses_what_nwb_needs(tmp_path):
    tr = _traced()
    with pytest.raises(ValueError, match="session_start_time"):
        vibrissa.nwb.write(tmp_path / "a.nwb", tr, subject_id="r", species="Rattus norvegicus",
                           session_start_time=datetime(2017, 1, 9), session_description="x y z")
    import dataclasses
    with pytest.raises(ValueError, match="fps"):
        _write(tmp_path / "b.nwb", dataclasses.replace(tr, fps=None))
    assert not list(tmp_path.iterdir())
