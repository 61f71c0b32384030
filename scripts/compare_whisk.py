#!/usr/bin/env python3
"""vibrissa's whole-pad mode (`trace --seed-line`) against Janelia whisk's segments on the same frames.

../shared/testdata/whisk/clip.whiskers holds whisk's segments (its `trace`, default parameters) of
frames 1000-1059 of ../shared/testdata/whiskiwrap/test_video2.mp4 (whisk's frames 0-59; see the
folder's README). For every whisk segment longer than --min-length px that crosses the seed line, the
vibrissa curve of the same frame that crosses the line nearest to it (within --match px along the
line) is its match; the RMS normal distance of the matched curve's points to the segment is taken
over the part where the two overlap (points whose nearest point on the segment is not one of its
ends). Two vibrissa runs: one over the 60 frames (whiskers picked in the first frame and linked, what
`vibrissa trace --seed-line` writes), and one per frame (every whisker crossing the line in that
frame, detection and tracing without the linking). Needs the vibrissa package (pip install ./python).

    python3 scripts/compare_whisk.py [--shared ../shared/testdata] [--json]
"""

import argparse
import json
import os
import struct
import sys

import numpy as np

import vibrissa


def read_whiskers(path):
    """whisk's bwhiskbin1 file: [(frame, id, x, y)], decoded from the format (README of the folder)."""
    raw = open(path, "rb").read()
    if raw[:11] != b"bwhiskbin1\0":
        sys.exit(f"{path}: not a bwhiskbin1 file")
    off, segs = 12, []
    while off + 12 <= len(raw) - 4:
        sid, frame, n = struct.unpack_from("<iii", raw, off)
        off += 12
        a = np.frombuffer(raw, "<f4", 4 * n, off).reshape(4, n).astype(np.float64)
        off += 16 * n
        segs.append((frame, sid, a[0], a[1]))
    if struct.unpack_from("<i", raw, off)[0] != len(segs):
        sys.exit(f"{path}: segment count does not match")
    return segs


def crossing(x, y, line):
    """Where the polyline (x, y) first crosses the seed line (a polyline): the arc along the seed
    line of the crossing, or None."""
    ok = np.isfinite(x)
    x, y = x[ok], y[ok]
    arc0 = 0.0
    for (ax, ay), (bx, by) in zip(line[:-1], line[1:]):
        dx, dy = bx - ax, by - ay
        seg = np.hypot(dx, dy)
        side = (x - ax) * dy - (y - ay) * dx
        for i in range(len(x) - 1):
            if side[i] == 0 or side[i] * side[i + 1] < 0:
                t = side[i] / (side[i] - side[i + 1]) if side[i] != side[i + 1] else 0.0
                px, py = x[i] + t * (x[i + 1] - x[i]), y[i] + t * (y[i + 1] - y[i])
                u = ((px - ax) * dx + (py - ay) * dy) / seg
                if 0.0 <= u <= seg:
                    return arc0 + u
        arc0 += seg
    return None


def overlap_distances(px, py, sx, sy):
    """Normal distance of each point (px, py) to the polyline (sx, sy), for the points whose nearest
    point on it is not one of its two ends; and the mean vector from those nearest points to the
    points (px, x then y)."""
    ok = np.isfinite(px)
    p = np.column_stack([px[ok], py[ok]])
    a = np.column_stack([sx[:-1], sy[:-1]])
    d = np.column_stack([sx[1:], sy[1:]]) - a
    dd = np.maximum((d * d).sum(-1), 1e-12)
    t = np.clip(((p[:, None, :] - a[None]) * d[None]).sum(-1) / dd[None], 0.0, 1.0)
    dist = np.hypot(*np.moveaxis(p[:, None, :] - a[None] - t[..., None] * d[None], -1, 0))
    j = dist.argmin(1)
    best = dist[np.arange(len(p)), j]
    tj = t[np.arange(len(p)), j]
    end = ((j == 0) & (tj <= 0.0)) | ((j == len(a) - 1) & (tj >= 1.0))
    near = a[j] + tj[:, None] * d[j]
    offset = (p - near)[~end].mean(0) if np.any(~end) else np.full(2, np.nan)
    return best[~end], offset


def compare(segs, curves_of_frame, line, min_length, match):
    """Counts and RMS distances of the whisk segments (longer than min_length, crossing the line)
    against vibrissa's curves of the same frame."""
    rows = []
    for frame, sid, sx, sy in segs:
        length = float(np.sum(np.hypot(np.diff(sx), np.diff(sy))))
        c = crossing(sx, sy, line)
        if length <= min_length or c is None:
            continue
        best = None
        for k, (x, y) in enumerate(curves_of_frame(frame)):
            cv = crossing(x, y, line)
            if cv is not None and abs(cv - c) <= match and (best is None or abs(cv - c) < best[0]):
                best = (abs(cv - c), k, x, y)
        row = {"frame": frame, "segment": sid, "length_px": length, "matched": best is not None}
        if best is not None:
            d, mean = overlap_distances(best[2], best[3], sx, sy)
            row.update(offset_px=best[0], overlap_points=int(len(d)), mean_xy_px=mean.tolist(),
                       rms_px=float(np.sqrt(np.mean(d ** 2))) if len(d) else float("nan"))
        rows.append(row)
    return rows


def summary(rows):
    m = [r for r in rows if r["matched"] and r["overlap_points"] > 0]
    rms = np.array([r["rms_px"] for r in m])
    return {"segments": len(rows), "matched": sum(r["matched"] for r in rows),
            "rms_px_median": float(np.median(rms)) if len(rms) else None,
            "rms_px_90th": float(np.percentile(rms, 90)) if len(rms) else None,
            "rms_px_max": float(rms.max()) if len(rms) else None,
            "overlap_points_median": float(np.median([r["overlap_points"] for r in m])) if m else None,
            # vibrissa minus whisk, averaged per segment then over segments: a common bias (a
            # half-pixel convention, say) would show here; its spread is the per-segment scatter.
            "mean_xy_px": np.mean([r["mean_xy_px"] for r in m], 0).tolist() if m else None,
            "sd_xy_px": np.std([r["mean_xy_px"] for r in m], 0).tolist() if m else None}


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--shared", default=os.path.join(here, "..", "..", "shared", "testdata"))
    ap.add_argument("--seed-line", default="60,150:60,239")
    ap.add_argument("--direction", type=float, default=0.0)
    ap.add_argument("--min-contrast", type=float, default=5.0)
    ap.add_argument("--max-motion", type=float, default=15.0)
    ap.add_argument("--min-length", type=float, default=50.0)
    ap.add_argument("--match", type=float, default=2.0, help="px along the seed line")
    ap.add_argument("--json", action="store_true")
    a = ap.parse_args()
    line = [tuple(float(v) for v in p.split(",")) for p in a.seed_line.split(":")]
    segs = read_whiskers(os.path.join(a.shared, "whisk", "clip.whiskers"))
    first = 1000  # whisk's frame 0 (README of the folder)
    nframes = max(f for f, *_ in segs) + 1
    video = vibrissa.open_video(os.path.join(a.shared, "whiskiwrap", "test_video2.mp4"))
    opts = dict(seed_line=line, directions=a.direction, min_contrast=a.min_contrast,
                max_motion=a.max_motion)
    linked = vibrissa.trace(video, frames=(first, first + nframes), **opts)
    out = {"linked": {"whiskers": linked.whiskers}, "per_frame": {}}
    out["linked"].update(summary(compare(
        segs, lambda f: [(linked.x_px[k, f], linked.y_px[k, f]) for k in range(linked.whiskers)],
        line, a.min_length, a.match)))
    per = {}
    for f in range(nframes):
        try:
            t = vibrissa.trace(video, frames=(first + f, first + f + 1), **opts)
            per[f] = [(t.x_px[k, 0], t.y_px[k, 0]) for k in range(t.whiskers)]
        except ValueError:  # no whisker crosses the line in that frame
            per[f] = []
    out["per_frame"]["whiskers_per_frame_median"] = float(np.median([len(v) for v in per.values()]))
    rows = compare(segs, lambda f: per[f], line, a.min_length, a.match)
    out["per_frame"].update(summary(rows))
    out["settings"] = vars(a)
    if a.json:
        print(json.dumps(out, indent=1))
        return
    for name in ("linked", "per_frame"):
        print(name, json.dumps(out[name]))
    for r in rows:
        print({k: (round(float(v), 3) if isinstance(v, (float, np.floating)) else v)
               for k, v in r.items()})


if __name__ == "__main__":
    main()
