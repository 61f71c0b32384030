"""The shared cases of vibrissa's exact simulator and PyElastica's Cosserat rod (issue 16, item 3).

Runs one case on PyElastica (Gazzola lab, github.com/GazzolaLab/PyElastica) and writes its record
as JSON: the base moment and the tip's displacement every 40 us, the fitted free-vibration
frequencies, the settings, and the CPU time. README.md beside this file says how to install and
run it, and which records exist.

The whisker is vibrissa's `rat-c1` preset: a truncated cone of base radius b = 88 um, taper
alpha = 1.8e-3 (L = b/alpha = 48.9 mm), s_tip = 0.05 (real length l = 46.4 mm), E = 3.3 GPa,
rho = 1100 kg/m^3, clamped at the base, undamped. The cases (all planar, in the x-y plane):

- `free`, `curved`: free vibration after a smooth base rotation of 0.01 rad (the base angle
  follows vibrissa's C1 cubic Hermite interpolation of the table `pulse_table()`: a raised-cosine
  velocity pulse of 4 ms), straight or with the rest parabola y = a x^2, a = 15 /m; 60 ms by default (the records in results/ are of 30 ms).
- `push`: base fixed; a dead force (0, F(t)) at the node at 0.8 l, F rising as a raised cosine
  from 0 to 20 uN over 20 ms and held; 30 ms; a large deflection (tens of degrees).
- `contact`: the base rotates by 0.38 rad (raised-cosine velocity over 20 ms, the same C1 Hermite
  interpolation of the table `ramp_table()` as vibrissa's) and is held, against a fixed
  frictionless pole at (32 mm, 0), on the rest whisker (touching at t = 0, at zero speed): the
  whisker is pressed and slides along the pole by about 1.8 mm toward the tip; 30 ms. The pole is
  vibrissa's: a point, the contact on the centreline (`PointPole`, a penalty on the nearest point
  of the polyline; see its docstring for the law, k and nu, and why not PyElastica's
  RodCylinderContact as it is). The record has the contact force and its arc length too.

The rod: n elements of length h over [0, l], plus a clamp element of length h/10 on [-h/10, 0]
whose directors and both nodes follow the base, so that the first bending joint (Voronoi node)
sits at the base, as vibrissa's clamp joint; the base moment is the couple of that joint. Element
radii are the cone's at the element midpoints. Moduli: bending E I; stretch E A and shear
(27/28) G A with G = E/3 (PyElastica's defaults), multiplied by `--stiff` (1 by default; no record with
another factor was made, so that stiffer changes nothing is not checked). Units inside: mm, ms, mg (so that the tip's
E I is not below PyElastica's absolute tolerance); the JSON is in SI.
"""

import argparse
import importlib.metadata
import json
import math
import os
import sys
import time as clock

import numba
import numpy as np

import elastica as ea
from elastica.boundary_conditions import ConstraintBase
from elastica.external_forces import NoForces
from elastica.timestepper.symplectic_steppers import PositionVerlet

# rat-c1 (crates/vibrissa/src/whisker.rs), in mm, ms, mg: E in mN/mm^2 = 1e3 Pa, rho in mg/mm^3.
B = 88e-3
ALPHA = 1.8e-3
E = 3.3e9 / 1e3
RHO = 1.1e3 / 1e3
S_TIP = 0.05
L = B / ALPHA
ELL = L * (1.0 - S_TIP)

PULSE = 0.01  # rad
PULSE_TIME = 4.0  # ms
PUSH_FORCE = 20e-6 * 1e3  # 20 uN in mN
PUSH_RAMP = 20.0  # ms
PUSH_AT = 0.8  # of l
SAMPLE = 0.04  # ms (25 kHz)
CONTACT_ANGLE = 0.38  # rad
CONTACT_RAMP = 20.0  # ms
POLE = (32.0, 0.0)  # mm


def raised_cosine(total, duration):
    """Times (ms) and angles (rad) of a base rotation by `total` with a raised-cosine velocity over
    `duration`: phi = P (t/T - sin(2 pi t/T)/(2 pi)) at 41 times over [0, T], then two rows held at P
    (so the interpolant's end slope is 0)."""
    n = 40
    t = [duration * i / n for i in range(n + 1)]
    phi = [total * (x / duration - math.sin(2 * math.pi * x / duration) / (2 * math.pi)) for x in t]
    dt = duration / n
    t += [duration + dt, duration + 2 * dt]
    phi += [total, total]
    return t, phi


def pulse_table():
    """The base pulse: PULSE rad over PULSE_TIME ms, tabulated every 0.1 ms."""
    return raised_cosine(PULSE, PULSE_TIME)


def ramp_table():
    """The contact case's base rotation: CONTACT_ANGLE = 0.38 rad over CONTACT_RAMP = 20 ms,
    tabulated every 0.5 ms."""
    return raised_cosine(CONTACT_ANGLE, CONTACT_RAMP)


class Hermite:
    """vibrissa's BaseMotion::Table: C1 cubic Hermite, slopes the centred differences (one-sided
    at the ends), held at the first/last value outside the table (simulate/program.rs)."""

    def __init__(self, t, y):
        self.t, self.y = np.array(t), np.array(y)
        n = len(t)

        def slope(i):
            a, b = (0, 1) if i == 0 else ((n - 2, n - 1) if i == n - 1 else (i - 1, i + 1))
            return (y[b] - y[a]) / (t[b] - t[a])

        self.m = np.array([slope(i) for i in range(n)])

    def __call__(self, x):
        """(phi, phi', phi'') at x."""
        t, y, m = self.t, self.y, self.m
        if x < t[0]:
            return y[0], 0.0, 0.0
        if x >= t[-1]:
            return y[-1], 0.0, 0.0
        i = min(int(np.searchsorted(t, x, side="right")) - 1, len(t) - 2)
        h = t[i + 1] - t[i]
        d = (y[i + 1] - y[i]) / h
        c2 = (3 * d - 2 * m[i] - m[i + 1]) / h
        c3 = (m[i] + m[i + 1] - 2 * d) / (h * h)
        u = x - t[i]
        return (y[i] + u * (m[i] + u * (c2 + u * c3)), m[i] + u * (2 * c2 + 3 * u * c3), 2 * c2 + 6 * u * c3)


def parabola_point(a, sigma):
    """(x, y, psi) on y = a x^2 at arc length sigma (mm) from the vertex (a in 1/mm)."""
    if a == 0.0:
        return sigma, 0.0, 0.0
    target = 4 * a * sigma
    tt = target / 2
    for _ in range(60):  # Newton on t sqrt(1+t^2) + asinh t = 4 a sigma (increasing, f' = 2 sqrt(1+t^2))
        f = tt * math.sqrt(1 + tt * tt) + math.asinh(tt) - target
        tt -= f / (2 * math.sqrt(1 + tt * tt))
    x = tt / (2 * a)
    return x, a * x * x, math.atan(tt)


def directors_of(psi):
    """Directors (rows d1, d2, d3) of an element at tangent angle psi in the x-y plane: d1 = z."""
    c, s = math.cos(psi), math.sin(psi)
    # d2 = d3 x d1.
    return np.array([[0.0, 0.0, 1.0], [s, -c, 0.0], [c, s, 0.0]])


class Sim(ea.BaseSystemCollection, ea.Constraints, ea.Forcing, ea.Contact):
    pass


class MovingClamp(ConstraintBase):
    """Nodes 0 and 1 and element 0 follow the base angle phi(t) about node 1 (the origin)."""

    def __init__(self, p0, p1, d0, *, base, clamp_length, **kwargs):
        super().__init__(**kwargs)
        self.base, self.h0 = base, clamp_length
        self.phi, self.directors = 0.0, directors_of(0.0)

    def constrain_values(self, system, time):
        rod = system
        phi, _, _ = self.base(time)
        if phi != self.phi:
            self.phi, self.directors = phi, directors_of(phi)
        rod.position_collection[:, 1] = 0.0
        rod.position_collection[:, 0] = [-self.h0 * math.cos(phi), -self.h0 * math.sin(phi), 0.0]
        rod.director_collection[..., 0] = self.directors

    def constrain_rates(self, system, time):
        rod = system
        phi, rate, _ = self.base(time)
        rod.velocity_collection[:, 1] = 0.0
        rod.velocity_collection[:, 0] = [self.h0 * math.sin(phi) * rate, -self.h0 * math.cos(phi) * rate, 0.0]
        rod.omega_collection[:, 0] = [rate, 0.0, 0.0]


class NodeForce(NoForces):
    """A dead force (0, F(t), 0) at one node, F = F_max (1 - cos(pi t / T))/2 for t < T, then F_max."""

    def __init__(self, node, force, ramp):
        super().__init__()
        self.node, self.force, self.ramp = node, force, ramp

    def apply_forces(self, system, time=0.0):
        rod = system
        f = self.force * (0.5 - 0.5 * math.cos(math.pi * time / self.ramp) if time < self.ramp else 1.0)
        rod.external_forces[1, self.node] += f


@numba.njit(cache=True)
def _nearest(pos, p):
    """The nearest point to p (x, y) of the polyline of nodes 1.. (the clamp element 0 left out):
    its segment j (nodes j, j + 1), the fraction t along it, the gap (p - q).n_left (>= 0 with the
    pole on the whisker's counterclockwise side) and the distance |p - q|."""
    best, bj, bt = 1e300, 1, 0.0
    for j in range(1, pos.shape[1] - 1):
        ex, ey = pos[0, j + 1] - pos[0, j], pos[1, j + 1] - pos[1, j]
        t = ((p[0] - pos[0, j]) * ex + (p[1] - pos[1, j]) * ey) / (ex * ex + ey * ey)
        t = min(max(t, 0.0), 1.0)
        dx, dy = p[0] - pos[0, j] - t * ex, p[1] - pos[1, j] - t * ey
        d2 = dx * dx + dy * dy
        if d2 < best:
            best, bj, bt = d2, j, t
    ex, ey = pos[0, bj + 1] - pos[0, bj], pos[1, bj + 1] - pos[1, bj]
    dx, dy = p[0] - pos[0, bj] - bt * ex, p[1] - pos[1, bj] - bt * ey
    gap = (-ey * dx + ex * dy) / math.sqrt(ex * ex + ey * ey)
    return bj, bt, gap, math.sqrt(best)


@numba.njit(cache=True)
def _pole_force(pos, vel, p, k, nu, out):
    """Adds the pole's penalty force to `out` (nodes); returns (force, segment, t)."""
    j, t, gap, d = _nearest(pos, p)
    if gap >= 0.0:
        return 0.0, j, t
    ux, uy = (p[0] - pos[0, j] - t * (pos[0, j + 1] - pos[0, j])) / d, \
        (p[1] - pos[1, j] - t * (pos[1, j + 1] - pos[1, j])) / d
    vn = ((1 - t) * vel[0, j] + t * vel[0, j + 1]) * ux + ((1 - t) * vel[1, j] + t * vel[1, j + 1]) * uy
    f = max(k * d - nu * vn, 0.0)
    out[0, j] += (1 - t) * f * ux
    out[1, j] += (1 - t) * f * uy
    out[0, j + 1] += t * f * ux
    out[1, j + 1] += t * f * uy
    return f, j, t


class PointPole(NoForces):
    """A fixed frictionless point pole at p = (x, y) (mm), as vibrissa's (a point on the centreline,
    no radius), by a penalty on the nearest point q of the rod's centreline polyline (the clamp
    element left out). When the whisker has passed the pole (gap (p - q).n_left < 0, n_left the
    segment's normal toward +y at rest), the force f = max(k |p - q| - nu v_n, 0) acts on the rod
    along (p - q)/|p - q| at q, split between the segment's two nodes in the ratio of the arcs
    (1 - t, t: the virtual work of a point force on the straight segment), v_n the normal velocity
    of the rod at q toward the pole side; no friction, no pull.

    Why not PyElastica's RodCylinderContact (elastica/contact_forces.py and _contact_functions.py,
    1.0.0) as it is: (1) its gap is the distance between the rod element's segment and the
    cylinder's axis minus (rod radius + cylinder radius), the rod radius the element's (the cone's,
    changing along the whisker as the contact slides); vibrissa's pole is a point on the centreline;
    (2) it takes each element's segment from the element's *midpoint* along its edge (x1 = midpoint,
    e1 = edge), i.e. half an element toward the tip of where the element is; (3) it puts half of
    each element's force on each of its two nodes whatever the foot's position, which moves the
    force's point of application by up to h/2 along the whisker (an error of the lever, up to
    h/(2 s_c) of the base moment, 0.7 % at 100 elements here, in a sawtooth as the contact slides
    over the nodes). The law here keeps its penalty form (k times the penetration, a normal damping
    nu, only while penetrating) and removes the three."""

    def __init__(self, position, k, nu):
        super().__init__()
        self.p, self.k, self.nu = np.array(position, dtype=np.float64), float(k), float(nu)

    def apply_forces(self, system, time=0.0):
        _pole_force(system.position_collection, system.velocity_collection, self.p, self.k, self.nu,
                    system.external_forces)

    def state(self, rod):
        """(force (mN), arc length of the foot (mm) or nan) at the rod's current state."""
        scratch = np.zeros_like(rod.position_collection)
        f, j, t = _pole_force(rod.position_collection, rod.velocity_collection, self.p, self.k, self.nu,
                              scratch)
        h = float(rod.rest_lengths[1])
        return f, ((j - 1 + t) * h if f > 0.0 else math.nan)


def build(n, a, stiff, base, push, pole=None):
    """The rod of n elements (+ the clamp element), rest parabola a (1/mm), its simulator; `pole`
    a PointPole or None."""
    h = ELL / n
    h0 = h / 10
    pts = [(-h0, 0.0, 0.0)] + [parabola_point(a, k * h) for k in range(n + 1)]
    position = np.array([[p[0], p[1], 0.0] for p in pts]).T
    chords = position[:, 1:] - position[:, :-1]
    psi = np.arctan2(chords[1], chords[0])
    directors = np.stack([directors_of(p) for p in psi], axis=-1)
    sigma_mid = np.concatenate(([-h0 / 2], (np.arange(n) + 0.5) * h))
    radius = B * (1.0 - sigma_mid / L)
    rod = ea.CosseratRod.straight_rod(
        n + 1, np.zeros(3), np.array([1.0, 0.0, 0.0]), np.array([0.0, 0.0, 1.0]), ELL + h0, radius, RHO,
        youngs_modulus=E, shear_modulus=E / 3.0, position=position, directors=directors)
    rod.shear_matrix *= stiff
    rod.rest_kappa[:] = rod.kappa  # the rest shape is the initial shape
    sim = Sim()
    sim.append(rod)
    sim.constrain(rod).using(MovingClamp, base=base, clamp_length=h0,
                             constrained_position_idx=(0, 1), constrained_director_idx=(0,))
    if push:
        node = round(PUSH_AT * n) + 1
        sim.add_forcing_to(rod).using(NodeForce, node=node, force=PUSH_FORCE, ramp=PUSH_RAMP)
    if isinstance(pole, PointPole):
        sim.add_forcing_to(rod).using(PointPole, position=pole.p, k=pole.k, nu=pole.nu)
    elif pole is not None:
        # PyElastica's own RodCylinderContact (`--law cylinder`): a rigid cylinder of radius
        # r_pole along z, its axis at the pole's x and at r_rod(pole) + r_pole above the rest
        # centreline (touching it at t = 0), held fixed.
        k, nu, r_pole = pole
        r_rod = B * (1.0 - POLE[0] / L)
        cyl = ea.Cylinder(np.array([POLE[0], POLE[1] + r_rod + r_pole, -0.5]), np.array([0.0, 0.0, 1.0]),
                          np.array([1.0, 0.0, 0.0]), 1.0, r_pole, 1e6)
        sim.append(cyl)
        sim.constrain(cyl).using(ea.FixedConstraint, constrained_position_idx=(0,),
                                 constrained_director_idx=(0,))
        sim.detect_contact_between(rod, cyl).using(ea.RodCylinderContact, k=k, nu=nu)
    sim.finalize()
    # Rigid with the base at t = 0 (angle 0, rate phi'(0)), as vibrissa's initial state.
    _, rate, _ = base(0.0)
    rod.velocity_collection[0] = -rate * rod.position_collection[1]
    rod.velocity_collection[1] = rate * rod.position_collection[0]
    rod.omega_collection[0] = rate
    return sim, rod


def tip_u(rod, rest_tip, phi):
    """vibrissa's profile U at the tip: minus the base-frame y of the tip relative to its rest."""
    x, y = rod.position_collection[0, -1], rod.position_collection[1, -1]
    local_y = -math.sin(phi) * x + math.cos(phi) * y
    return -(local_y - rest_tip[1])


def fit_frequencies(t, u, count):
    """Frequencies (Hz) of u(t) = sum_k A_k cos(w_k t) + B_k sin(w_k t) + c, least squares
    (variable projection), started from the peaks of the zero-padded spectrum."""
    from scipy.optimize import least_squares
    from scipy.signal import find_peaks

    dt = t[1] - t[0]
    pad = 16 * len(u)
    spec = np.abs(np.fft.rfft((u - u.mean()) * np.hanning(len(u)), pad))
    freq = np.fft.rfftfreq(pad, dt)
    peaks, _ = find_peaks(spec)
    peaks = sorted(peaks[np.argsort(spec[peaks])[::-1][: count + 2]])
    guess = np.array(freq[peaks][: count + 2])

    def design(f):
        cols = [np.ones_like(t)]
        for fk in f:
            cols += [np.cos(2 * np.pi * fk * t), np.sin(2 * np.pi * fk * t)]
        return np.array(cols).T

    def resid(f):
        a = design(f)
        coef, *_ = np.linalg.lstsq(a, u, rcond=None)
        return a @ coef - u

    sol = least_squares(resid, guess, x_scale=guess, xtol=1e-14, ftol=1e-14, gtol=1e-14)
    f = np.sort(sol.x)
    rms = float(np.sqrt(np.mean(sol.fun ** 2)) / np.sqrt(np.mean((u - u.mean()) ** 2)))
    return [float(x) for x in f[:count]], [float(x) for x in f], rms


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("case", choices=["free", "curved", "push", "contact"])
    p.add_argument("--elements", type=int, default=100)
    p.add_argument("--stiff", type=float, default=1.0, help="factor on the shear and stretch stiffness")
    p.add_argument("--dt", type=float, default=4e-9, help="time step (s) at --stiff 1; divided by sqrt(stiff)")
    p.add_argument("--duration", type=float, default=None, help="simulated time (s)")
    p.add_argument("--curvature", type=float, default=15.0, help="a of the rest parabola (1/m), case curved")
    p.add_argument("--k", type=float, default=50.0, help="the pole's penalty stiffness (N/m), case contact")
    p.add_argument("--nu", type=float, default=2e-4, help="the pole's normal damping (N s/m), case contact")
    p.add_argument("--law", choices=["point", "cylinder"], default="point",
                   help="case contact: the point pole (PointPole) or PyElastica's RodCylinderContact")
    p.add_argument("--pole-radius", type=float, default=10e-6, help="the cylinder's radius (m), --law cylinder")
    p.add_argument("--save-every", type=int, default=25, help="samples (of 40 us) between partial saves")
    p.add_argument("--out", required=True)
    args = p.parse_args()

    a = args.curvature * 1e-3 if args.case == "curved" else 0.0
    push = args.case == "push"
    contact = args.case == "contact"
    if push:
        base = lambda t: (0.0, 0.0, 0.0)  # noqa: E731
    else:
        base = Hermite(*(ramp_table() if contact else pulse_table()))
    duration = (args.duration or (0.03 if push or contact else 0.06)) * 1e3
    dt = args.dt * 1e3 / math.sqrt(args.stiff)
    # k: N/m = mN/mm; nu: N s/m = 1e-3 mN/(mm/ms).
    pole = None
    if contact and args.law == "point":
        pole = PointPole(POLE, args.k, args.nu * 1e3)
    elif contact:
        pole = (args.k, args.nu * 1e3, args.pole_radius * 1e3)
    sim, rod = build(args.elements, a, args.stiff, base, push, pole)
    rest_tip = rod.position_collection[:2, -1].copy()
    per_sample = round(SAMPLE / dt)
    dt = SAMPLE / per_sample
    samples = round(duration / SAMPLE)
    stepper = PositionVerlet()
    rec = {"time_s": [], "angle_rad": [], "torque_Nm": [], "tip_u_m": [], "tip_x_m": [], "tip_y_m": []}
    if contact and args.law == "point":
        rec.update({"contact_force_N": [], "contact_arc_m": []})

    def record(t):
        phi = base(t)[0]
        rec["time_s"].append(t * 1e-3)
        rec["angle_rad"].append(phi)
        # The clamp's moment on the whisker (counterclockwise positive, vibrissa's torque): minus the
        # couple of the base joint (internal couple about d1 = z), mN mm -> N m.
        rec["torque_Nm"].append(-float(rod.internal_couple[0, 0]) * 1e-6)
        rec["tip_u_m"].append(tip_u(rod, rest_tip, phi) * 1e-3)
        rec["tip_x_m"].append(float(rod.position_collection[0, -1]) * 1e-3)
        rec["tip_y_m"].append(float(rod.position_collection[1, -1]) * 1e-3)
        if contact and args.law == "point":
            f, arc = pole.state(rod)
            rec["contact_force_N"].append(f * 1e-3)
            rec["contact_arc_m"].append(arc * 1e-3)

    def result(cpu, done):
        simulated = rec["time_s"][-1] * 1e3
        out = {
            "case": args.case,
            "complete": done,
            "pyelastica_version": importlib.metadata.version("pyelastica"),
            "numpy_version": np.__version__,
            "elements": args.elements,
            "clamp_element_m": ELL / args.elements / 10 * 1e-3,
            "stiff": args.stiff,
            "dt_s": dt * 1e-3,
            "steps": (len(rec["time_s"]) - 1) * per_sample,
            "rest_curvature_per_m": a * 1e3,
            **({"pole_m": [POLE[0] * 1e-3, POLE[1] * 1e-3], "contact_k_N_per_m": args.k,
                "contact_nu_Ns_per_m": args.nu, "angle_rad_held": CONTACT_ANGLE,
                "ramp_s": CONTACT_RAMP * 1e-3, "contact_law": args.law,
                **({"pole_radius_m": args.pole_radius} if args.law == "cylinder" else {})} if contact else {}),
            "cpu_s": cpu,
            "cpu_s_per_simulated_ms": cpu / simulated if simulated > 0 else None,
            "command": " ".join(sys.argv),
            **rec,
        }
        if done and not push and not contact and simulated > 20.0:
            tt = np.array(rec["time_s"])
            keep = tt > 5e-3
            f3, fall, rms = fit_frequencies(tt[keep], np.array(rec["tip_u_m"])[keep], 3)
            out.update({"frequencies_hz": f3, "fitted_frequencies_hz": fall, "fit_relative_rms": rms})
        return out

    def write(out):
        # Atomic: a reader sees the previous record or this one, never half of one.
        with open(args.out + ".tmp", "w") as fh:
            json.dump(out, fh)
        os.replace(args.out + ".tmp", args.out)

    t = 0.0
    # At rest at t = 0 the internal couple is 0, as the record's first torque.
    start = clock.process_time()
    record(t)
    for s in range(samples):
        for _ in range(per_sample):
            t = stepper.step(sim, t, dt)
        t = (s + 1) * SAMPLE
        record(t)
        if not np.all(np.isfinite(rod.position_collection)):
            sys.exit(f"unstable at t = {t} ms: reduce --dt")
        if (s + 1) % args.save_every == 0:
            # Long runs keep what they have: the partial record says "complete": false.
            write(result(clock.process_time() - start, False))
    out = result(clock.process_time() - start, True)
    write(out)
    summary = {k: v for k, v in out.items() if not isinstance(v, list) or k.endswith("hz")}
    print(json.dumps(summary, indent=1))


if __name__ == "__main__":
    main()
