"""Recordings as numpy frames (against independent decodings: numpy on the .seq layout, FFmpeg
itself for an .mp4) and whiskers traced in them (against a rendered pad's true centre lines)."""

import math
import shutil
import subprocess
import warnings

import numpy as np
import pytest

import vibrissa

SCENE = """
width = 200
height = 140
frames = 3
[[whisker]]
base = [14.0, 40.0]
angle_deg = -10.0
length_px = 160.0
curvature_per_px = 0.002
half_width_px = [1.5, 0.8]
amplitude_deg = 4.0
frequency_hz = 25.0
[[whisker]]
base = [14.0, 100.0]
angle_deg = 20.0
length_px = 150.0
curvature_per_px = -0.002
half_width_px = [1.5, 0.8]
"""


def _seq_by_numpy(path):
    # StreamPix header version 5 (docs of the format, as pims reads it): CImageInfo at byte 548
    # (width, height, bit depth, real bit depth, image bytes, format), AllocatedFrames at 572,
    # TrueImageSize at 580, FrameRate (double) at 584; images from byte 8192, one per TrueImageSize.
    raw = np.fromfile(path, dtype=np.uint8)
    i32 = lambda off: int(np.frombuffer(raw[off:off + 4].tobytes(), "<u4")[0])
    w, h, bits, nbytes = i32(548), i32(552), i32(556), i32(564)
    count, true_size = i32(572), i32(580)
    fps = float(np.frombuffer(raw[584:592].tobytes(), "<f8")[0])
    dtype = np.uint8 if bits == 8 else np.dtype("<u2")
    frames = [np.frombuffer(raw[8192 + k * true_size: 8192 + k * true_size + nbytes].tobytes(),
                            dtype).reshape(h, w) for k in range(count)]
    return frames, fps


def test_a_seq_file_reads_as_numpy_decodes_it(shared_testdata):
    path = shared_testdata / "norpix" / "pims_sample_norpix6.seq"
    frames, fps = _seq_by_numpy(path)
    v = vibrissa.open_video(path)
    assert len(v) == len(frames) == 6 and v.shape == (32, 36) and v.fps == fps == 10.0
    for k, f in enumerate(frames):
        assert v[k].dtype == np.uint8
        np.testing.assert_array_equal(v[k], f)
    np.testing.assert_array_equal(v[-1], frames[-1])
    stack = v[1:4]
    assert stack.shape == (3, 32, 36)
    np.testing.assert_array_equal(stack[2], frames[3])
    assert sum(1 for _ in v) == 6
    with pytest.raises(IndexError):
        v[6]
    deep = vibrissa.open_video(shared_testdata / "norpix" / "de_celeritas_256x128_top.seq")
    ref, _ = _seq_by_numpy(shared_testdata / "norpix" / "de_celeritas_256x128_top.seq")
    assert deep[0].dtype == np.uint16
    np.testing.assert_array_equal(deep[4], ref[4])


def test_an_mp4_frame_is_what_ffmpeg_decodes(shared_testdata):
    if not shutil.which("ffmpeg"):
        pytest.skip("skipped: ffmpeg is not installed")
    path = shared_testdata / "whiskiwrap" / "test_video_10s.mp4"
    v = vibrissa.open_video(path)
    h, w = v.shape
    raw = subprocess.run(["ffmpeg", "-v", "error", "-i", str(path), "-vf", r"select=eq(n\,7)",
                          "-frames:v", "1", "-f", "rawvideo", "-pix_fmt", "gray", "-"],
                         check=True, capture_output=True).stdout
    np.testing.assert_array_equal(v[7], np.frombuffer(raw, np.uint8).reshape(h, w))
    assert v.fps and v.fps > 0


def test_missing_and_unreadable_files(tmp_path):
    with pytest.raises(OSError):
        vibrissa.open_video(tmp_path / "absent.seq")
    bad = tmp_path / "bad.seq"
    bad.write_bytes(b"\xed\xfe" + b"\0" * 100)
    with pytest.raises((ValueError, OSError)):
        vibrissa.open_video(bad)


def _segment_distance(p, a, b):
    d = b - a
    t = np.clip(np.dot(p - a, d) / np.dot(d, d), 0, 1)
    return np.hypot(*(p - a - t * d))


def test_a_rendered_pad_is_traced_back_to_its_centre_lines(tmp_path, cli):
    (tmp_path / "pad.toml").write_text(SCENE)
    subprocess.run([cli, "render", "--pad", "pad.toml", "--polarity", "dark", "--out", "pad.tif"],
                   cwd=tmp_path, check=True, capture_output=True)
    truth = np.load(tmp_path / "pad-truth.npz")
    v = vibrissa.open_video(tmp_path / "pad.tif", fps=500)
    t = vibrissa.trace(v, [(14, 40), (14, 100)], pixel_size=30e-6, whisker="rat-c1")
    assert t.angle_deg.shape == (2, 3) and t.polarity == "dark"
    np.testing.assert_allclose(t.time_s, np.arange(3) / 500)
    for k in range(2):
        for j in range(3):
            tx, ty = truth["x_px"][k, j], truth["y_px"][k, j]
            pts = np.column_stack([tx, ty])[np.isfinite(tx)]
            worst = 0.0
            for p in np.column_stack([t.x_px[k, j], t.y_px[k, j]]):
                if np.isfinite(p[0]):
                    worst = max(worst, min(_segment_distance(p, pts[i], pts[i + 1])
                                           for i in range(len(pts) - 1)))
            assert worst < 1.0, (k, j, worst)
    # The torque: EI(s)·(κ − κ_ref)/pixel at the middle of the default 5..55 px arc, by numpy.
    w = vibrissa.Whisker.preset("rat-c1")
    s = 1 - 30.0 * 30e-6 / w.length
    kref = t.curvature_per_px[:, :1]
    expected = w.E * math.pi * w.b ** 4 / 4 * s ** 4 * (t.curvature_per_px - kref) / 30e-6
    np.testing.assert_allclose(t.torque_Nm, expected, rtol=1e-12, atol=1e-18)
    again = vibrissa.torque(t, w, reference=0)
    np.testing.assert_array_equal(again.torque_Nm, t.torque_Nm)
    # The same traces as the program's.
    subprocess.run([cli, "trace", "pad.tif", "--fps", "500", "--base", "14,40", "--base", "14,100",
                    "--pixel-size", "3e-5", "-o", "cli.npz"], cwd=tmp_path, check=True,
                   capture_output=True)
    c = np.load(tmp_path / "cli.npz")
    for name in ("x_px", "angle_deg", "curvature_per_px", "curvature_per_m", "length_px"):
        np.testing.assert_array_equal(getattr(t, name), c[name], err_msg=name)
    df = t.to_pandas()
    assert len(df) == 6 and {"angle_deg", "torque_Nm"} <= set(df.columns)
    with pytest.raises(ValueError, match="bases"):
        vibrissa.trace(v, [])
    with pytest.raises(ValueError, match="polarity"):
        vibrissa.trace(v, [(14, 40)], polarity="grey")


def test_a_face_mask_ends_the_traces_at_its_edge(tmp_path, cli):
    # The first whisker (base 14,40, 160 px toward +x) with the columns x >= 80 masked: every
    # traced point's nearest pixel is unmasked (x < 79.5), where unmasked it runs past x = 150.
    (tmp_path / "pad.toml").write_text(SCENE)
    subprocess.run([cli, "render", "--pad", "pad.toml", "--polarity", "dark", "--out", "pad.tif"],
                   cwd=tmp_path, check=True, capture_output=True)
    v = vibrissa.open_video(tmp_path / "pad.tif", fps=500)
    mask = np.zeros((140, 200), dtype=bool)
    mask[:, 80:] = True
    assert np.nanmax(vibrissa.trace(v, [(14, 40)]).x_px) > 150
    # Masking more than half the frame (here 120 of 200 columns) is warned of, as by `trace --mask`.
    with pytest.warns(UserWarning, match="60 % of the frame.*inverted"):
        end = np.nanmax(vibrissa.trace(v, [(14, 40)], mask=mask).x_px)
    assert 77 < end < 79.5, end
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # a smaller mask: no warning
        small = mask.copy()
        small[:, :150] = False
        assert np.nanmax(vibrissa.trace(v, [(14, 40)], mask=small).x_px) < 149.5
    # Any nonzero value masks; the seed-line mode stops there too.
    with pytest.warns(UserWarning, match="inverted"):
        p = vibrissa.trace(v, seed_line=[(40, 10), (40, 130)],
                           mask=mask.astype(np.float32) * 0.5)
    assert 77 < np.nanmax(p.x_px) < 79.5
    with pytest.raises(ValueError, match="mask"):
        vibrissa.trace(v, [(14, 40)], mask=mask[:, :100])
    with pytest.raises(ValueError, match="base"):
        vibrissa.trace(v, [(14, 40)], mask=~mask)


def _polyline_distance(px, py, tx, ty):
    """Distance of each finite point (px, py) to the polyline (tx, ty) (its finite vertices)."""
    ok = np.isfinite(tx)
    a = np.column_stack([tx[ok][:-1], ty[ok][:-1]])
    d = np.column_stack([tx[ok][1:], ty[ok][1:]]) - a
    p = np.column_stack([px, py])[np.isfinite(px)]
    t = np.clip(((p[:, None, :] - a[None]) * d[None]).sum(-1) / (d * d).sum(-1)[None], 0.0, 1.0)
    return np.hypot(*np.moveaxis(p[:, None, :] - a[None] - t[..., None] * d[None], -1, 0)).min(1)


def test_a_seed_line_finds_the_pad_and_traces_it_onto_its_centre_lines(tmp_path, cli):
    # The whole-pad mode: a vertical line at x = 40 crosses both whiskers of SCENE (at y ≈ 35 and
    # ≈ 109); without bases every whisker crossing it in frame 0 is reported, in order along the
    # line. Against the renderer's true centre lines: RMS normal distance < 0.1 px and no point
    # off by 1 px (docs/video.md measures 0.008–0.055 px RMS for this mode on rendered pads; a
    # base overshooting the true end by half a pixel counts in full here), the base within 1 px of
    # the true one and 95–105 % of the true length (issue 13's "≥ 95 % traced").
    (tmp_path / "pad.toml").write_text(SCENE)
    truth = vibrissa.render_pad(tmp_path / "pad.toml", tmp_path / "pad.tif", polarity="dark")
    v = vibrissa.open_video(tmp_path / "pad.tif", fps=500)
    line = [(40, 10), (40, 135)]
    t = vibrissa.trace(v, seed_line=line)
    assert t.x_px.shape[:2] == (2, 3) and t.polarity == "dark"
    assert t.settings["seed_line"] == [[40.0, 10.0], [40.0, 135.0]]
    np.testing.assert_array_equal(t.lost, 0.0)
    for k in range(2):
        assert np.hypot(*(t.base_px[k] - [truth.x_px[k, 0, 0], truth.y_px[k, 0, 0]])) < 1.0, k
        for j in range(3):
            dist = _polyline_distance(t.x_px[k, j], t.y_px[k, j], truth.x_px[k, j], truth.y_px[k, j])
            rms = float(np.sqrt(np.mean(dist ** 2)))
            assert rms < 0.1 and dist.max() < 1.0, (k, j, rms, dist.max())
            assert 0.95 <= t.length_px[k, j] / truth.length_px[k, j] <= 1.05, (k, j)
    # The program's NPZ for the same file and settings, array for array.
    subprocess.run([cli, "trace", "pad.tif", "--fps", "500", "--seed-line", "40,10:40,135",
                    "-o", "cli.npz"], cwd=tmp_path, check=True, capture_output=True)
    c = np.load(tmp_path / "cli.npz")
    for name in ("x_px", "y_px", "arc_px", "base_px", "length_px", "angle_deg", "curvature_per_px",
                 "lost", "frame", "time_s"):
        np.testing.assert_array_equal(getattr(t, name), c[name], err_msg=name)
    # With bases (the second whisker only), a gate and a whisker's torque: as the program again.
    b = vibrissa.trace(v, [(14, 100)], seed_line=line, max_motion=6, directions=0,
                       whisker="rat-c1", pixel_size=3e-5)
    # The same curve as the second of all (arrays are as long as the longest whisker traced).
    n = b.x_px.shape[2]
    np.testing.assert_array_equal(b.x_px[0], t.x_px[1, :, :n])
    assert np.all(np.isnan(t.x_px[1, :, n:]))
    subprocess.run([cli, "trace", "pad.tif", "--fps", "500", "--seed-line", "40,10:40,135",
                    "--base", "14,100", "--max-motion", "6", "--direction", "0", "--whisker",
                    "rat-c1", "--pixel-size", "3e-5", "-o", "b.npz"], cwd=tmp_path, check=True,
                   capture_output=True)
    c = np.load(tmp_path / "b.npz")
    for name in ("x_px", "base_px", "curvature_per_m", "torque_Nm"):
        np.testing.assert_array_equal(getattr(b, name), c[name], err_msg=name)
    # The CLI's rules, as ValueErrors naming the parameter and its range.
    for kwargs, name in (({"seed_line": line, "max_motion": 0}, r"max_motion.*\(0, 100\]"),
                         ({"seed_line": line, "max_motion": 150}, r"max_motion.*\(0, 100\]"),
                         ({"bases": [(14, 40)], "max_motion": 6}, "max_motion.*seed_line"),
                         ({"seed_line": [(40, 10)]}, "seed_line.*two"),
                         ({"seed_line": line, "directions": [0, 5]}, "directions.*one"),
                         ({"seed_line": line, "whisker": "rat-c1", "pixel_size": 3e-5}, "bases"),
                         ({"seed_line": [(40, 10, 1)]}, "seed_line"),
                         ({}, "bases.*seed_line")):
        with pytest.raises(ValueError, match=name):
            vibrissa.trace(v, **kwargs)


def test_track_recovers_a_rendered_shock_and_equals_the_program(tmp_path, cli):
    # A shock at ε = 0.44 rendered as the paper's camera sees it (25 kfps, 60 µm/px), tracked as
    # §2.2 does: the base curvature against the modal truth written beside the recording (the
    # clamped cubic's own bias is ~22 %, docs/video.md), and the program's track value for value.
    import json

    r = json.loads(subprocess.run(
        [cli, "render", "--whisker", "artificial", "--shock", "--contact", "0.44", "--velocity",
         "0.689", "--duration", "4ms", "--before", "2", "--offset", "0.5", "--out", "shock.cih", "--truth",
         "truth.csv", "--json"], cwd=tmp_path, check=True, capture_output=True, text=True).stdout)
    bx, by = r["base"]
    x1 = int(bx + 0.9 * 0.56 * 0.6e-3 / 8.1e-3 / 60e-6)
    roi = (int(bx), 0, x1, r["height"])
    t = vibrissa.track(tmp_path / "shock.cih", (bx, by), "+x", roi, half_window=27,
                       whisker="artificial")
    assert t.pixel_size_m == pytest.approx(60e-6) and t.fps == 25000.0
    truth = np.genfromtxt(tmp_path / "truth.csv", delimiter=",", names=True)
    after = truth["time_s"] > 0.2e-3
    err = t.curvature_per_m[after] - truth["curvature_per_m"][after]
    rel = np.sqrt(np.sum(err ** 2) / np.sum(truth["curvature_per_m"][after] ** 2))
    assert rel < 0.35, rel
    w = vibrissa.Whisker.preset("artificial")
    np.testing.assert_allclose(t.torque_Nm, w.ei_base * t.curvature_per_m, rtol=1e-15)
    subprocess.run([cli, "track", "shock.cih", "--base", f"{bx},{by}", "--direction", "+x",
                    "--roi", ",".join(map(str, roi)), "--half-window", "27", "--whisker",
                    "artificial", "--out", "p.npz"], cwd=tmp_path, check=True, capture_output=True)
    c = np.load(tmp_path / "p.npz")
    np.testing.assert_array_equal(t.curvature_per_m, c["curvature_per_m"])
    np.testing.assert_array_equal(t.U_m, c["U_m"])
    with pytest.raises(ValueError, match="direction"):
        vibrissa.track(tmp_path / "shock.cih", (bx, by), "up", roi)
    with pytest.raises(ValueError, match="reference"):
        vibrissa.track(tmp_path / "shock.cih", (bx, by), "+x", roi, reference=(5, 3))


def test_render_pad_is_the_programs_render(tmp_path, cli):
    (tmp_path / "pad.toml").write_text(SCENE)
    subprocess.run([cli, "render", "--pad", "pad.toml", "--polarity", "dark", "--seed", "3",
                    "--out", "cli.tif"], cwd=tmp_path, check=True, capture_output=True)
    truth = vibrissa.render_pad(tmp_path / "pad.toml", tmp_path / "py.tif", polarity="dark", seed=3)
    assert (tmp_path / "py.tif").read_bytes() == (tmp_path / "cli.tif").read_bytes()
    c = np.load(tmp_path / "cli-truth.npz")
    for name in ("x_px", "angle_deg", "curvature_per_px", "length_px"):
        np.testing.assert_array_equal(getattr(truth, name), c[name], err_msg=name)
    with pytest.raises(ValueError, match="frames"):
        vibrissa.render_pad({"width": 10, "height": 10, "frames": 0, "whisker": []}, tmp_path / "x.tif")
    with pytest.raises(ValueError, match="polarity"):
        vibrissa.render_pad(tmp_path / "pad.toml", tmp_path / "y.tif", polarity="grey")


def test_render_is_the_programs_render_and_tracks_back_to_its_truth(tmp_path, cli):
    import csv

    w = vibrissa.Whisker.preset("artificial")
    args = ["--contact", "0.44", "--velocity", "0.689", "--duration", "2ms", "--before", "2",
            "--offset", "0.5", "--direction", "-y"]
    subprocess.run([cli, "render", "--whisker", "artificial", "--shock", *args, "--out", "cli.tif",
                    "--truth", "cli.csv"], cwd=tmp_path, check=True, capture_output=True)
    r = vibrissa.render(w, tmp_path / "py.tif", contact=0.44, velocity=0.689, duration=2e-3,
                        before=2, offset=0.5, direction="-y")
    assert (tmp_path / "py.tif").read_bytes() == (tmp_path / "cli.tif").read_bytes()
    with open(tmp_path / "cli.csv") as f:
        rows = list(csv.DictReader(f))
    for name in ("time_s", "curvature_per_m", "torque_Nm"):
        np.testing.assert_array_equal(r.columns()[name], [float(x[name]) for x in rows], name)
    assert r.to_pandas().shape == (r.frames, 3)

    # The quasi-static push, tracked as §2.2 does: the base curvature grows as Table 2's rate
    # times V t (the tracker's clamped cubic reads it within its ~22 % bias, docs/video.md).
    q = vibrissa.render(w, tmp_path / "push.cih", contact=0.44, velocity=0.689,
                        motion="quasi-static", duration=2e-3, before=2)
    rate = vibrissa.statics(w, contact=0.44).curvature_rate * 0.689
    np.testing.assert_allclose(q.curvature_per_m, rate * np.maximum(q.time_s, 0.0), rtol=1e-12)
    bx, by = q.base
    x1 = int(bx + 0.9 * 0.56 * w.length / 60e-6)
    t = vibrissa.track(tmp_path / "push.cih", (bx, by), "+x", (int(bx), 0, x1, q.height),
                       half_window=27, whisker=w)
    late = q.time_s > 1e-3
    ratio = t.curvature_per_m[late] / q.curvature_per_m[late]
    assert np.all((ratio > 0.6) & (ratio < 1.4)), ratio

    # Profiles drawn as given: a mapping, an NPZ path, and the program's --profiles, byte for byte.
    s = np.linspace(1.0, 0.44, 200)
    time = np.arange(4) / 5000.0
    u = np.outer(time, 0.3e-3 * (1.0 - s) ** 2)
    np.savez(tmp_path / "p.npz", s=s, time_s=time, U_m=u)
    subprocess.run([cli, "render", "--whisker", "artificial", "--profiles", "p.npz", "--out",
                    "pc.tif"], cwd=tmp_path, check=True, capture_output=True)
    p = vibrissa.render(w, tmp_path / "pp.tif", profiles=tmp_path / "p.npz")
    assert (tmp_path / "pp.tif").read_bytes() == (tmp_path / "pc.tif").read_bytes()
    assert p.fps == pytest.approx(5000.0) and p.curvature_per_m is None
    vibrissa.render(w, tmp_path / "pm.tif", profiles={"s": s, "time_s": time, "U_m": u})
    assert (tmp_path / "pm.tif").read_bytes() == (tmp_path / "pc.tif").read_bytes()

    with pytest.raises(ValueError, match="motion"):
        vibrissa.render(w, tmp_path / "x.tif", contact=0.4, velocity=0.5, motion="wobble")
    with pytest.raises(ValueError, match="duration"):
        vibrissa.render(w, tmp_path / "x.tif", contact=0.4, velocity=0.5, duration=0.0)
    with pytest.raises(ValueError, match="contact"):
        vibrissa.render(w, tmp_path / "x.tif", contact=1.5, velocity=0.5)
    with pytest.raises(ValueError, match="U_m"):
        vibrissa.render(w, tmp_path / "x.tif", profiles={"s": s, "time_s": time})
    with pytest.raises(ValueError, match="fps"):
        vibrissa.render(w, tmp_path / "x.tif", profiles={"s": s, "time_s": time[[0, 1, 3]],
                                                         "U_m": u[:3]})
    assert not (tmp_path / "x.tif").exists()


def test_track_with_the_whisking_correction_recovers_a_contact_bend(tmp_path, cli):
    # As the CLI's test of --whisking-reference: a slow twin (0.5 Hz) and a fast recording (15 Hz,
    # a contact bend U = q a² from 0.1 s on) of a rigidly whisking whisker, drawn without noise;
    # the correction removes the rigid motion, so C = U''(base) is 0 in free air and 2q after.
    w = vibrissa.Whisker.preset("artificial")
    s = 1.0 - 0.18 * np.arange(80) / 79.0
    a = w.length * (1.0 - s)
    q = 1.25
    rigid = lambda om, t: a * np.tan(0.05 * np.sin(om * t + 0.3))  # noqa: E731
    ts, tf = np.arange(100) * 0.02, np.arange(200) * 1e-3
    slow_u = np.array([rigid(2 * np.pi * 0.5, t) for t in ts])
    fast_u = np.array([rigid(2 * np.pi * 15.0, t) + (q * a * a if t >= 0.1 else 0.0) for t in tf])
    quiet = dict(size=(240, 90), base=(10.0, 45.0), full_well=0.0, read_noise=0.0)
    vibrissa.render(w, tmp_path / "slow.cih", profiles={"s": s, "time_s": ts, "U_m": slow_u}, **quiet)
    vibrissa.render(w, tmp_path / "fast.cih", profiles={"s": s, "time_s": tf, "U_m": fast_u}, **quiet)
    args = dict(half_window=27, whisker=w)
    slow = vibrissa.track(tmp_path / "slow.cih", (10, 45), "+x", (10, 0, 225, 90), **args)
    fast = vibrissa.track(tmp_path / "fast.cih", (10, 45), "+x", (10, 0, 225, 90), **args,
                          whisking_reference=slow, free_until=0.1)
    expect = np.where(tf >= 0.1, 2 * q, 0.0)
    assert np.max(np.abs(fast.curvature_per_m - expect)) < 0.15
    # The same through the program, with the slow twin's NPZ.
    roi = ["--roi", "10,0,225,90", "--half-window", "27", "--whisker", "artificial"]
    run = lambda *x: subprocess.run([cli, "track", *x, "--base", "10,45", "--direction", "+x",  # noqa: E731
                                     *roi], cwd=tmp_path, check=True, capture_output=True)
    run("slow.cih", "--out", "slow.npz")
    run("fast.cih", "--whisking-reference", "slow.npz", "--free-until", "100ms", "--out", "fast.npz")
    np.testing.assert_array_equal(fast.curvature_per_m, np.load(tmp_path / "fast.npz")["curvature_per_m"])
    by_path = vibrissa.track(tmp_path / "fast.cih", (10, 45), "+x", (10, 0, 225, 90), **args,
                             whisking_reference=tmp_path / "slow.npz", free_until=0.1)
    np.testing.assert_array_equal(by_path.curvature_per_m, fast.curvature_per_m)
    with pytest.raises(ValueError, match="whisking"):
        vibrissa.track(tmp_path / "fast.cih", (10, 45), "+x", (10, 0, 225, 90), half_window=27,
                       whisking_reference=slow, free_until=0.1)
    with pytest.raises(ValueError, match="free_until"):
        vibrissa.track(tmp_path / "fast.cih", (10, 45), "+x", (10, 0, 225, 90), **args,
                       whisking_reference=slow)


def test_track_defaults_are_the_programs(tmp_path, cli):
    # The matched window and local level by default, as `vibrissa track`; a number of pixels
    # keeps the paper's plain barycenter. Against the program, value for value, both ways.
    import json

    w = vibrissa.Whisker.preset("rat-c1")
    r = vibrissa.render(w, tmp_path / "push.tif", contact=0.4, velocity=0.5, motion="quasi-static",
                        duration=1e-3, before=2, fps=10_000, seed=1)
    bx, by = r.base
    roi = (int(bx), 0, int(bx) + 300, r.height)
    for kwargs, flags in (({}, []), ({"half_window": 4}, ["--half-window", "4"])):
        t = vibrissa.track(tmp_path / "push.tif", (bx, by), "+x", roi, whisker=w, pixel_size=60e-6,
                           **kwargs)
        out = tmp_path / f"t{len(flags)}.npz"
        js = json.loads(subprocess.run(
            [cli, "track", "push.tif", "--base", f"{bx},{by}", "--direction", "+x", "--roi",
             ",".join(map(str, roi)), "--whisker", "rat-c1", "--pixel-size", "60um", *flags,
             "--out", out.name, "--json"], cwd=tmp_path, check=True, capture_output=True,
            text=True).stdout)
        assert t.half_window == js["half_window"]
        np.testing.assert_array_equal(t.positions_px, np.load(out)["y_px"])
    assert t.half_window == 4
    with pytest.raises(ValueError, match="half_window"):
        vibrissa.track(tmp_path / "push.tif", (bx, by), "+x", roi, half_window="wide")
    with pytest.raises(ValueError, match="level"):
        vibrissa.track(tmp_path / "push.tif", (bx, by), "+x", roi, level="median")
