"""Readers of whisk's and DeepLabCut's outputs: against whisk's own decoding and measurements of a
real clip (../shared/testdata/whisk), and nodes placed on circles of known radius."""

import json
import math
import subprocess

import numpy as np
import pytest

import vibrissa


def test_whisk_clip_is_measured_as_whisk_measured_it(shared_testdata, tmp_path, cli):
    d = shared_testdata / "whisk"
    ref = json.loads((d / "clip_reference.json").read_text())
    seg = ref["frame0_segments"][0]
    meas = ref["frame0_measurements"][0]
    base = meas["follicle"]
    t = vibrissa.read_whisk(d / "clip.whiskers", d / "clip.measurements", bases=[base], fps=500,
                            pixel_size=30e-6, whisker="rat-c1")
    assert t.settings["segments"] == ref["segments"]
    assert t.angle_deg.shape == (1, ref["frames"])
    np.testing.assert_array_equal(t.frame, np.arange(ref["frames"]))
    # Frame 0: the segment whose end is at the base, its length as whisk measured it (the arc of
    # its polyline; whisk rounds to 6 decimals).
    assert t.length_px[0, 0] == pytest.approx(meas["length"], rel=1e-5)
    x = np.asarray(seg["x"], dtype=float)
    y = np.asarray(seg["y"], dtype=float)
    assert t.length_px[0, 0] == pytest.approx(np.hypot(np.diff(x), np.diff(y)).sum(), rel=1e-5)
    # Torque: EI(s)·(κ − κ_ref)/pixel at the middle of 5..55 px, κ_ref of frame 0.
    w = vibrissa.Whisker.preset("rat-c1")
    s = 1 - 30 * 30e-6 / w.length
    ei = w.E * math.pi * (w.b * s) ** 4 / 4
    ok = np.isfinite(t.curvature_per_px[0])
    np.testing.assert_allclose(t.torque_Nm[0, ok],
                               ei * (t.curvature_per_px[0, ok] - t.curvature_per_px[0, 0]) / 30e-6,
                               rtol=1e-12, atol=1e-18)
    assert np.isnan(t.angle_deg[0]).sum() > 0      # frames where no segment end is near the base
    # The program's trace --from-whisk gives the same arrays.
    subprocess.run([cli, "trace", "--from-whisk", str(d / "clip.whiskers"), "--measurements",
                    str(d / "clip.measurements"), "--base", f"{base[0]},{base[1]}", "--fps", "500",
                    "--pixel-size", "3e-5", "--whisker", "rat-c1", "-o", "w.npz"],
                   cwd=tmp_path, check=True, capture_output=True)
    c = np.load(tmp_path / "w.npz")
    for name in ("x_px", "length_px", "angle_deg", "curvature_per_px", "torque_Nm", "time_s"):
        np.testing.assert_array_equal(getattr(t, name), c[name], err_msg=name)
    with pytest.raises(ValueError, match="labels"):
        vibrissa.read_whisk(d / "clip.whiskers", d / "clip.measurements", labels=[0])


def _dlc_csv(path, radius, frames=4, nodes=10, step=12.0):
    header = ["scorer", "bodyparts", "coords"]
    cols = [[], [], []]
    for n in range(nodes):
        for c in ("x", "y", "likelihood"):
            cols[0].append("DLC_resnet50_whiskers")
            cols[1].append(f"w1_{n}")
            cols[2].append(c)
    lines = [",".join([h] + c) for h, c in zip(header, cols)]
    for f in range(frames):
        r = radius * (1 + 0.1 * f)
        vals = []
        for n in range(nodes):
            th = n * step / r          # arc n·step from the base at the circle's lowest point
            vals += [f"{100 + r * math.sin(th):.6f}", f"{300 - r * (1 - math.cos(th)):.6f}", "0.99"]
        lines.append(",".join([str(f)] + vals))
    path.write_text("\n".join(lines) + "\n")


def test_dlc_nodes_on_a_circle_give_its_curvature(tmp_path):
    p = tmp_path / "whiskers.csv"
    _dlc_csv(p, radius=200.0)
    t = vibrissa.read_dlc(p, "w1_", fps=100, at=(5.0, 80.0))
    assert t.angle_deg.shape == (1, 4)
    expected = 1 / (200.0 * (1 + 0.1 * np.arange(4)))
    np.testing.assert_allclose(np.abs(t.curvature_per_px[0]), expected, rtol=2e-3)
    np.testing.assert_allclose(t.time_s, np.arange(4) / 100)
    np.testing.assert_allclose(t.angle_deg[0], 0.0, atol=0.3)
    with pytest.raises(ValueError, match="min_likelihood"):
        vibrissa.read_dlc(p, "w1_", min_likelihood=2)
    with pytest.raises(ValueError):
        vibrissa.read_dlc(p, "w9_")


def test_dlc_hdf5_tables_read_as_their_csv(tmp_path):
    pandas = pytest.importorskip("pandas")
    pytest.importorskip("tables")
    # A DeepLabCut table as DeepLabCut keeps it: MultiIndex columns scorer/bodyparts/coords, the
    # HDF5 key df_with_missing; the same table as CSV (DeepLabCut's own to_csv) gives the same curves.
    radius, step, nodes, frames = 250.0, 12.0, 9, 3
    cols = pandas.MultiIndex.from_product(
        [["DLC_resnet50"], [f"w1_{n}" for n in range(nodes)], ["x", "y", "likelihood"]],
        names=["scorer", "bodyparts", "coords"])
    rows = []
    for f in range(frames):
        vals = []
        for n in range(nodes):
            th = n * step / radius
            vals += [100 + radius * math.sin(th), 300 - radius * (1 - math.cos(th)), 0.95]
        rows.append(vals)
    df = pandas.DataFrame(rows, columns=cols)
    df.to_hdf(tmp_path / "t.h5", key="df_with_missing", mode="w")
    df.to_csv(tmp_path / "t.csv")
    a = vibrissa.read_dlc(tmp_path / "t.h5", "w1_", at=(5.0, 80.0))
    b = vibrissa.read_dlc(tmp_path / "t.csv", "w1_", at=(5.0, 80.0))
    np.testing.assert_array_equal(a.curvature_per_px, b.curvature_per_px)
    np.testing.assert_allclose(np.abs(a.curvature_per_px[0]), 1 / radius, rtol=2e-3)
    bad = pandas.DataFrame([[1.0]], columns=pandas.MultiIndex.from_tuples([("a", "b")]))
    bad.to_hdf(tmp_path / "bad.h5", key="x", mode="w")
    with pytest.raises(ValueError, match="not a DeepLabCut table"):
        vibrissa.read_dlc(tmp_path / "bad.h5", "w1_")
