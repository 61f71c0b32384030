"""Python-side timings of the calls of crates/vibrissa/benches/python_calls.rs, and of tracing 200
frames through Python against the `vibrissa trace` program on the same file (issue 15, part 6).

Run with the package installed in release (pip install ./python) and the release program built
(cargo build --release), on an otherwise idle machine:

    python python/bench/overhead.py [path/to/vibrissa]

Each figure is the median and the minimum of repeated calls (time.perf_counter).
"""

import os
import pathlib
import statistics
import subprocess
import sys
import tempfile
import time

import vibrissa


def timed(f, repeat):
    out = []
    for _ in range(repeat):
        t = time.perf_counter()
        f()
        out.append(time.perf_counter() - t)
    return statistics.median(out), min(out)


def row(name, f, repeat):
    med, lo = timed(f, repeat)
    print(f"| {name} | {med * 1e3:.3f} ms | {lo * 1e3:.3f} ms |", flush=True)


SCENE = """
width = 320
height = 240
frames = 200
[[whisker]]
base = [20.0, 60.0]
angle_deg = -5.0
length_px = 260.0
curvature_per_px = 0.002
half_width_px = [1.5, 0.8]
amplitude_deg = 6.0
frequency_hz = 20.0
[[whisker]]
base = [20.0, 120.0]
angle_deg = 5.0
length_px = 260.0
curvature_per_px = -0.001
half_width_px = [1.5, 0.8]
amplitude_deg = 6.0
frequency_hz = 20.0
[[whisker]]
base = [20.0, 180.0]
angle_deg = 15.0
length_px = 240.0
curvature_per_px = 0.0015
half_width_px = [1.5, 0.8]
"""


def main():
    cli = os.path.abspath(sys.argv[1]) if len(sys.argv) > 1 else str(
        pathlib.Path(__file__).resolve().parents[2] / "target" / "release" / "vibrissa")
    rat = vibrissa.Whisker.preset("rat-c1")
    print("| call through Python | median | min |\n|---|---|---|")
    row("modes rat-c1 clamped-pinned eps=0.44 n=30",
        lambda: vibrissa.modes(rat, "clamped-pinned", contact=0.44, count=30), 200)
    row("shock artificial eps=0.44 n=50 10ms 25kHz",
        lambda: vibrissa.shock("artificial", contact=0.44, velocity=0.689, modes=50), 200)
    row("detection_map rat-c1 100x100 (paper settings)",
        lambda: vibrissa.detection_map(rat, contact=(0.1, 0.9, 100), phase=(-0.95, 0.95, 100)), 10)
    with tempfile.TemporaryDirectory() as d:
        d = pathlib.Path(d)
        (d / "pad.toml").write_text(SCENE)
        subprocess.run([cli, "render", "--pad", "pad.toml", "--out", "pad.tif"], cwd=d,
                       check=True, capture_output=True)
        bases = [(20, 60), (20, 120), (20, 180)]
        row("trace 3 whiskers, 200 frames 320x240 (TIFF), Python",
            lambda: vibrissa.trace(d / "pad.tif", bases, pixel_size=30e-6), 10)
        args = [cli, "trace", "pad.tif", "--fps", "500", "--pixel-size", "30um", "-o", "t.npz"]
        for b in bases:
            args += ["--base", f"{b[0]},{b[1]}"]
        row("trace 3 whiskers, 200 frames 320x240 (TIFF), `vibrissa trace` (incl. process start, NPZ)",
            lambda: subprocess.run(args, cwd=d, check=True, capture_output=True), 10)
        # The paper's tracking (§2.2) of a rendered shock: 8 ms at 25 kfps, 201 frames of 712 x 60.
        subprocess.run([cli, "render", "--whisker", "artificial", "--shock", "--contact", "0.44",
                        "--velocity", "0.689", "--duration", "8ms", "--out", "shock.cih"], cwd=d,
                       check=True, capture_output=True)
        roi = (10, 0, 632, 60)
        row("track 201 frames 712x60 (MRAW) with a whisker, Python",
            lambda: vibrissa.track(d / "shock.cih", (10, 24), "+x", roi, half_window=27,
                                   whisker="artificial"), 10)
        targs = [cli, "track", "shock.cih", "--base", "10,24", "--direction", "+x", "--roi",
                 "10,0,632,60", "--half-window", "27", "--whisker", "artificial", "--out", "p.npz"]
        row("track 201 frames 712x60 (MRAW) with a whisker, `vibrissa track` (incl. process start, NPZ)",
            lambda: subprocess.run(targs, cwd=d, check=True, capture_output=True), 10)


if __name__ == "__main__":
    main()
