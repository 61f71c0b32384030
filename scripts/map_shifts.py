"""The shift of detection delays between two detection-time maps of the same grid (`vibrissa map
--out A.csv`, `--out B.csv`): for each delay column (τ of the total torque, τ of the band-passed
torque), over the cells that both maps detect, the median shift A − B, the 90th percentile and the
largest |A − B| (ms), and how many cells only one of the maps detects. Standard library only.

    python3 scripts/map_shifts.py exact-30.csv fem-30.csv
"""
import csv
import statistics
import sys


def load(path):
    with open(path, newline="") as f:
        rows = list(csv.reader(line for line in f if not line.startswith("#")))
    header, cells = rows[0], {}
    for r in rows[1:]:
        cells[(r[0], r[1])] = [None if x.lower() in ("", "nan") else float(x) for x in r[2:]]
    return header[2:], cells


def main():
    if len(sys.argv) != 3:
        sys.exit("usage: map_shifts.py A.csv B.csv")
    names, a = load(sys.argv[1])
    _, b = load(sys.argv[2])
    if a.keys() != b.keys():
        sys.exit("the two maps are not of the same grid")
    for k, name in enumerate(names):
        shifts = [1e3 * (a[c][k] - b[c][k]) for c in a if a[c][k] is not None and b[c][k] is not None]
        one = sum(1 for c in a if (a[c][k] is None) != (b[c][k] is None))
        if not shifts:
            print(f"{name}: no cell detected by both; {one} by one only")
            continue
        size = sorted(abs(x) for x in shifts)
        p90 = size[round(0.9 * (len(size) - 1))]
        print(
            f"{name}: both detect {len(shifts)}, median shift {statistics.median(shifts):+.3f} ms, "
            f"90th pct of |shift| {p90:.3f} ms, worst {size[-1]:.2f} ms, one only {one}"
        )


if __name__ == "__main__":
    main()
