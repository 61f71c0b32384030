"""Writes the CSV record that vibrissa's test reads from a JSON record of compare.py.

    python record_csv.py results/free-100.json results/free-100.csv [--every 0.0002]

Keeps the samples every `--every` seconds (0.2 ms by default: the JSON has one every 40 us) and puts
the run's settings in `#` comment lines at the top, so the file says where it comes from.
"""

import argparse
import json

KEYS = ["time_s", "angle_rad", "torque_Nm", "tip_u_m", "tip_x_m", "tip_y_m"]
# Case contact: the pole's force (N) and the arc length of its foot from the base (m; nan when free).
CONTACT_KEYS = ["contact_force_N", "contact_arc_m"]


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("json")
    p.add_argument("csv")
    p.add_argument("--every", type=float, default=2e-4)
    a = p.parse_args()
    d = json.load(open(a.json))
    if not d.get("complete", True):
        raise SystemExit(f"{a.json} is a partial record (complete = false)")
    step = d["time_s"][1] - d["time_s"][0]
    stride = max(1, round(a.every / step))
    lines = [f"# PyElastica {d['pyelastica_version']} (numpy {d['numpy_version']}), "
             f"scripts/cosserat/compare.py, case {d['case']}",
             f"# command: {d['command']}",
             f"# elements {d['elements']}, dt {d['dt_s']:.3e} s, stiff {d['stiff']}, "
             f"rest curvature {d['rest_curvature_per_m']} /m, CPU {d['cpu_s']:.0f} s"]
    keys = KEYS + (CONTACT_KEYS if "contact_force_N" in d else [])
    if "contact_k_N_per_m" in d:
        lines.append(f"# pole at ({d['pole_m'][0]}, {d['pole_m'][1]}) m, penalty k {d['contact_k_N_per_m']} N/m, "
                     f"nu {d['contact_nu_Ns_per_m']} N s/m; base to {d['angle_rad_held']} rad over "
                     f"{d['ramp_s']} s, held")
        if d.get("contact_law") == "cylinder":
            lines.append(f"# law cylinder: PyElastica's RodCylinderContact, cylinder radius {d['pole_radius_m']} m, "
                         "its axis above the pole by the rod's radius there plus its own (touching the surface)")
    if "frequencies_hz" in d:
        lines.append("# fitted frequencies (Hz) of tip_u after 5 ms: "
                     + ", ".join(f"{f:.4f}" for f in d["fitted_frequencies_hz"]))
    lines.append(",".join(keys))
    for i in range(0, len(d["time_s"]), stride):
        lines.append(",".join(f"{d[k][i]:.9e}" for k in keys))
    with open(a.csv + ".tmp", "w") as fh:
        fh.write("\n".join(lines) + "\n")
    import os

    os.replace(a.csv + ".tmp", a.csv)


if __name__ == "__main__":
    main()
