"""The paper's model (§2.3): statics (Table 2), exact conical eigenmodes (Eq. 5), shocks (Eq. 6–7,
Fig. 6–7), the deflection wave front (§3.3.1, Fig. 5) and whisking, free (Eq. 8–11) and against an
object (§3.4). Every number is computed by the Rust library; this module names and checks the
arguments and packs the results.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import List, Optional, Tuple

import numpy as np

from . import _core
from ._core import Whisker
from ._results import Table, from_dict

__all__ = [
    "Statics",
    "statics",
    "Modes",
    "modes",
    "Shock",
    "shock",
    "shock_profiles",
    "Wavefront",
    "wavefront",
    "FreeWhisking",
    "WhiskingRun",
    "ContactEvent",
    "whisk",
]

#: The paper's whisking amplitude φ0 = 10° (§3.4), in rad.
PAPER_AMPLITUDE_RAD = math.radians(10.0)


def _whisker(w) -> Whisker:
    if isinstance(w, Whisker):
        return w
    if isinstance(w, str):
        return Whisker.preset(w)
    raise TypeError(f"whisker must be a vibrissa.Whisker or a preset name, not {type(w).__name__}")


@dataclass(frozen=True)
class Statics:
    """Quasi-static rates of a contact (Table 2): torque and base-curvature rates per metre of
    indentation (fixed whisker) or per radian of rotation (rotating whisker)."""

    contact: float
    distance_m: float
    torque_rate: float
    curvature_rate: float
    x: float
    master_ordinate: Optional[float] = None


def statics(whisker, experiment: str = "fixed", *, contact: Optional[float] = None,
            distance: Optional[float] = None) -> Statics:
    """Quasi-static base torque and curvature rates of a point contact (Eq. 4, Table 2, Eq. 12).

    ``experiment`` is ``"fixed"`` (the object pushes the whisker sideways: N·m per m) or
    ``"rotating"`` (the base turns against the object: N·m per rad). Give the contact as
    ``contact`` = ε = 1 − d/L in (s_tip, 1) or as the radial ``distance`` d (m) from the base.

    >>> import vibrissa
    >>> w = vibrissa.Whisker.preset("artificial")
    >>> r = vibrissa.statics(w, "fixed", contact=0.44)
    >>> r.torque_rate > 0      # Table 2: the torque of a contact is positive
    True
    >>> round(r.x, 2)          # x = d/L = 1 - ε
    0.56
    """
    w = _whisker(whisker)
    if (contact is None) == (distance is None):
        raise ValueError("invalid contact/distance: give exactly one of contact=ε or distance=d (m)")
    eps = contact if contact is not None else w.contact_from_distance(distance)
    return from_dict(Statics, _core.statics_rates(w, experiment, eps))


@dataclass(frozen=True)
class Modes(Table):
    """Exact eigenmodes V_i of the conical beam (Eq. 5), normalized by ∫ s² V_i² ds = 1.

    ``mu`` holds the dimensionless eigenvalues μ_i = kω_i, ``frequency_hz`` f_i = μ_i/(2πk).
    """

    boundary: str
    start: float
    k_s: float
    mu: np.ndarray
    frequency_hz: np.ndarray
    d2_base: np.ndarray
    integral_s2: np.ndarray
    integral_s2_lever: np.ndarray
    _set: object = field(repr=False, compare=False, default=None)
    _columns = ("mu", "frequency_hz", "d2_base", "integral_s2", "integral_s2_lever")

    def __len__(self) -> int:
        return len(self.mu)

    def shapes(self, s, derivative: int = 0) -> np.ndarray:
        """V_i(s) on the grid ``s`` (or its ``derivative``-th s-derivative, 1 to 3): shape
        (count, len(s)). ``s`` must lie in the domain [start, 1]."""
        s = np.ascontiguousarray(s, dtype=np.float64).ravel()
        return self._set.shapes(s, int(derivative))


def modes(whisker, boundary: str = "clamped-pinned", contact: Optional[float] = None,
          count: int = 10) -> Modes:
    """The first ``count`` exact conical eigenmodes (Eq. 5) of ``whisker``.

    ``boundary`` is ``"clamped-pinned"`` (a contact at ``contact`` = ε: modes on [ε, 1]) or
    ``"clamped-free"`` (whisking in air: modes on [s_tip, 1]).

    >>> import vibrissa
    >>> m = vibrissa.modes(vibrissa.Whisker.preset("rat-c1"), "clamped-pinned", contact=0.44, count=3)
    >>> bool(np.all(np.diff(m.mu) > 0))
    True
    >>> m.shapes([0.44, 1.0]).shape     # V_i vanishes at both ends of [ε, 1]
    (3, 2)
    """
    w = _whisker(whisker)
    if isinstance(count, bool) or not isinstance(count, (int, np.integer)) or count < 1:
        raise ValueError(f"invalid count = {count!r}: must be an integer >= 1")
    s = _core.modes(w, boundary, contact, int(count))
    return Modes(
        boundary=boundary,
        start=s.domain()[0],
        k_s=w.k,
        mu=s.mu(),
        frequency_hz=s.frequency_hz(),
        d2_base=s.d2_base(),
        integral_s2=s.integral_s2(),
        integral_s2_lever=s.integral_s2_lever(),
        _set=s,
    )


@dataclass(frozen=True)
class Shock(Table):
    """The base torque after a shock (Eq. 6–7) sampled at the camera rate, and its dynamic
    signature Ṁ+, Ṁ−, ΔṀ (Fig. 6–7)."""

    contact: float
    torque_rate: float
    delta_mdot: float
    mdot_plus: float
    mdot_minus: float
    t_mdot_plus: float
    t_mdot_minus: float
    delta_mdot_per_contact_speed: float
    time_s: np.ndarray = field(repr=False)
    torque_Nm: np.ndarray = field(repr=False)
    torque_qs_Nm: np.ndarray = field(repr=False)
    torque_dyn_Nm: np.ndarray = field(repr=False)
    curvature_per_m: np.ndarray = field(repr=False)
    mdot_Nm_per_s: np.ndarray = field(repr=False)
    _columns = ("time_s", "torque_Nm", "torque_qs_Nm", "torque_dyn_Nm", "curvature_per_m",
                "mdot_Nm_per_s")


def _shock_args(experiment, velocity, angular_velocity, rotation_start):
    if experiment not in ("fixed", "rotating"):
        raise ValueError(f"invalid experiment = {experiment!r}: must be 'fixed' or 'rotating'")
    return experiment, velocity, angular_velocity, rotation_start


def shock(whisker, *, contact: float, experiment: str = "fixed", velocity: Optional[float] = None,
          angular_velocity: Optional[float] = None, rotation_start: str = "moving",
          modes: int = 50, duration: float = 10e-3, rate: float = 25e3, offset: float = 0.0,
          derivative: str = "central") -> Shock:
    """The base torque M(t) = M_qs(t) + M_dyn(t) after a shock at ε (Eq. 6–7), as ``vibrissa shock``.

    ``experiment="fixed"``: an object moving at ``velocity`` V (m/s) hits the fixed whisker;
    ``"rotating"``: the base turns at ``angular_velocity`` (rad/s) against a fixed object
    (``rotation_start`` ``"moving"`` or ``"at-rest"``). ``modes`` clamped-pinned modes, sampled at
    ``rate`` (Hz) for ``duration`` (s), the shock ``offset`` (fraction of a frame) after a sample.
    dM/dt by central differences (``derivative="central"``, as from a video) or exactly.

    >>> import vibrissa
    >>> r = vibrissa.shock("artificial", contact=0.44, velocity=0.689, rate=25e3)
    >>> r.delta_mdot > 0 and r.mdot_plus > r.mdot_minus
    True
    """
    w = _whisker(whisker)
    e, v, g, rs = _shock_args(experiment, velocity, angular_velocity, rotation_start)
    d = _core.shock(w, e, float(contact), v, g, rs, int(modes), float(duration), float(rate),
                    float(offset), derivative)
    return from_dict(Shock, d)


def shock_profiles(whisker, s, times, *, contact: float, experiment: str = "fixed",
                   velocity: Optional[float] = None, angular_velocity: Optional[float] = None,
                   rotation_start: str = "moving", modes: int = 50) -> np.ndarray:
    """Deflection profiles U(s, t) (m) of a shock on the grid ``s`` (in [ε, 1]) at ``times`` (s
    after the shock): shape (len(times), len(s)). The wave of Fig. 5 travels in them.

    >>> import numpy as np, vibrissa
    >>> U = vibrissa.shock_profiles("artificial", np.linspace(0.44, 1, 5), [0.0, 1e-3],
    ...                             contact=0.44, velocity=0.689)
    >>> U.shape, float(abs(U[0]).max())        # straight at the shock
    ((2, 5), 0.0)"""
    w = _whisker(whisker)
    e, v, g, rs = _shock_args(experiment, velocity, angular_velocity, rotation_start)
    s = np.ascontiguousarray(s, dtype=np.float64).ravel()
    t = np.ascontiguousarray(times, dtype=np.float64).ravel()
    return _core.shock_profiles(w, e, float(contact), v, g, rs, int(modes), s, t)


@dataclass(frozen=True)
class Wavefront(Table):
    """The front of the deflection wave after a shock (§3.3.1, Fig. 5E) and its fitted speed, with
    the speeds of the first and second halves of the points fitted (equal for a straight front)."""

    speed: float
    speed_stderr: float
    speed_early: float
    speed_late: float
    wave_speed_scale: float
    contact_distance_m: float
    time_s: np.ndarray = field(repr=False)
    front_m: np.ndarray = field(repr=False)
    front_s: np.ndarray = field(repr=False)
    _columns = ("time_s", "front_m", "front_s")


def wavefront(whisker, *, contact: float, velocity: float, modes: int = 150, points: int = 800,
              rate: float = 25e3, stop_fraction: float = 0.3,
              window: Optional[Tuple[float, float]] = None) -> Wavefront:
    """The deflection wave front of a fixed-whisker shock as a camera at ``rate`` follows it, and
    the speed of a line fitted over ``window`` = (from, to) s (default: the whole track), as
    ``vibrissa wavefront``. The paper compares it with α√(E/ρ) (``wave_speed_scale``).

    >>> import vibrissa
    >>> f = vibrissa.wavefront("rat-c1", contact=0.2, velocity=0.99, modes=40, points=300)
    >>> 0.3 < f.speed / f.wave_speed_scale < 3
    True"""
    w = _whisker(whisker)
    win = None if window is None else (float(window[0]), float(window[1]))
    d = _core.wavefront(w, float(contact), float(velocity), int(modes), int(points), float(rate),
                        float(stop_fraction), win)
    return from_dict(Wavefront, d)


@dataclass(frozen=True)
class FreeWhisking(Table):
    """Free whisking in air (Eq. 8–11): σ_w, the steady torque amplitude, the rigid-body
    reference I_base·φ0·Ω², and with a duration the torque from rest."""

    sigma_w: float
    amplitude: float
    rigid_inertia_amplitude: float
    first_free_frequency_hz: float
    time_s: Optional[np.ndarray] = field(default=None, repr=False)
    angle_rad: Optional[np.ndarray] = field(default=None, repr=False)
    torque_Nm: Optional[np.ndarray] = field(default=None, repr=False)
    _columns = ("time_s", "angle_rad", "torque_Nm")


@dataclass(frozen=True)
class ContactEvent:
    """A contact onset or release: ``kind`` is ``"contact"`` or ``"detach"``."""

    kind: str
    time_s: float
    angle_rad: float


@dataclass(frozen=True)
class WhiskingRun(Table):
    """Whisking against an object (§3.4): torque, band-passed torque M̃, contact state, events."""

    sigma_w: float
    amplitude: float
    start_s: float
    events: List[ContactEvent]
    time_s: np.ndarray = field(repr=False)
    angle_rad: np.ndarray = field(repr=False)
    torque_Nm: np.ndarray = field(repr=False)
    torque_filtered_Nm: np.ndarray = field(repr=False)
    in_contact: np.ndarray = field(repr=False)
    _columns = ("time_s", "angle_rad", "torque_Nm", "torque_filtered_Nm", "in_contact")


def whisk(whisker, *, frequency: float = 15.0, amplitude: float = PAPER_AMPLITUDE_RAD,
          modes: int = 20, duration: Optional[float] = None, rate: float = 50e3,
          contact: Optional[float] = None, phase: Optional[float] = None,
          band: Tuple[float, float] = (80.0, 1000.0), order: int = 1):
    """Whisking φ(t) = φ0 sin(2π f_w t) (Eq. 8), as ``vibrissa whisk``.

    Without ``contact``: free whisking in air (Eq. 8–11) → :class:`FreeWhisking` (σ_w is the
    standard deviation of the steady torque; with ``duration`` the torque from rest, sampled at
    ``rate``). With ``contact`` = ε and ``phase`` = φ_c/φ0 in (−1, 1): against an object met in
    protraction, from steady whisking at the start of a protraction, for ``duration`` (default
    1 s) → :class:`WhiskingRun`, with M̃ band-passed by a causal Butterworth of ``order`` on
    ``band`` (§3.4).

    >>> import math, vibrissa
    >>> w = vibrissa.Whisker.preset("rat-c1")
    >>> slow = vibrissa.whisk(w, frequency=2)     # far below the first resonance (44 Hz)
    >>> rigid = w.inertia_base * math.radians(10) * (2 * math.pi * 2) ** 2   # I·φ0·Ω²
    >>> abs(slow.amplitude / rigid - 1) < 0.01
    True
    """
    w = _whisker(whisker)
    if contact is None:
        if phase is not None:
            raise ValueError("invalid phase: phase (φ_c/φ0) needs contact=ε")
        d = _core.whisk_free(w, float(frequency), float(amplitude), int(modes),
                             None if duration is None else float(duration), float(rate))
        return from_dict(FreeWhisking, d)
    if phase is None:
        raise ValueError("invalid phase = None: whisking against an object needs phase=φ_c/φ0 in (-1, 1)")
    d = _core.whisk_contact(w, float(contact), float(phase), float(frequency), float(amplitude),
                            int(modes), 1.0 if duration is None else float(duration), float(rate),
                            (float(band[0]), float(band[1])), int(order))
    events = [ContactEvent(**e) for e in d.pop("events")]
    return from_dict(WhiskingRun, d, events=events)
