"""The time-domain finite-element simulator (Fig. 1C, Fig. 8A): any base motion, fixed and moving
objects, contacts and releases, on the keys of ``vibrissa simulate``'s experiment files
(docs/simulator.md)."""

from __future__ import annotations

import json
import os
import warnings
from dataclasses import dataclass, field
from typing import Any, Dict, List, Optional, Union

import numpy as np

from . import _core
from ._results import Table

__all__ = ["Event", "Simulation", "simulate"]


@dataclass(frozen=True)
class Event:
    """A contact onset (``kind="contact"``) or detachment (``"detach"``) of object ``object``
    (1-based, in the file's order)."""

    kind: str
    object: int
    time_s: float
    angle_rad: float
    distance_m: float
    contact_s: float
    position_m: float
    energy_change_J: float


@dataclass(frozen=True)
class Simulation(Table):
    """A simulated run: the columns of ``simulation.csv`` and the events of ``events.json``."""

    time_s: np.ndarray = field(repr=False)
    angle_rad: np.ndarray = field(repr=False)
    torque_Nm: np.ndarray = field(repr=False)
    curvature_per_m: np.ndarray = field(repr=False)
    contact_force_N: np.ndarray = field(repr=False)
    events: List[Event] = field(default_factory=list)
    elements: int = 0
    energy_J: Optional[np.ndarray] = field(default=None, repr=False)
    power_W: Optional[np.ndarray] = field(default=None, repr=False)
    profile_s: Optional[np.ndarray] = field(default=None, repr=False)
    profile_time_s: Optional[np.ndarray] = field(default=None, repr=False)
    profile_U_m: Optional[np.ndarray] = field(default=None, repr=False)

    def columns(self) -> Dict[str, np.ndarray]:
        """The columns of ``simulation.csv``, in its order and with its names."""
        out = {"time_s": self.time_s, "angle_rad": self.angle_rad, "torque_Nm": self.torque_Nm,
               "curvature_per_m": self.curvature_per_m}
        n = len(self.contact_force_N)
        for i, f in enumerate(self.contact_force_N):
            out["contact_force_N" if n == 1 else f"contact_force_N_{i + 1}"] = f
        return out

    def onsets(self) -> np.ndarray:
        """Times (s) of the contact onsets, for :func:`vibrissa.detect`."""
        return np.array([e.time_s for e in self.events if e.kind == "contact"])

    def ends(self) -> np.ndarray:
        """Times (s) of the detachments, in the order of the onsets they end."""
        return np.array([e.time_s for e in self.events if e.kind == "detach"])


def _plain(v):
    if isinstance(v, dict):
        return {str(k): _plain(x) for k, x in v.items()}
    if isinstance(v, (list, tuple, np.ndarray)):
        return [_plain(x) for x in v]
    if isinstance(v, (np.floating, np.integer, np.bool_)):
        return v.item()
    if isinstance(v, os.PathLike):
        return os.fspath(v)
    return v


def simulate(experiment: Union[str, os.PathLike, Dict[str, Any]], *,
             origin: Union[str, os.PathLike, None] = None) -> Simulation:
    """Runs an experiment: the path of a TOML file, or a dict of the same keys
    (``{"duration_s": 0.6, "rate_hz": 50000, "whisker": {"preset": "rat-c1"}, "base": {…},
    "object": [{…}]}``; relative file names are taken from ``origin``'s folder, default the current
    one). The same parser checks both, so an unknown key or an out-of-range value raises a
    ``ValueError`` naming it.

    >>> import vibrissa
    >>> run = vibrissa.simulate({"duration_s": 0.005, "rate_hz": 50000,
    ...     "whisker": {"preset": "artificial"}, "base": {"motion": "fixed"},
    ...     "object": [{"distance_m": 0.04, "position_m": -1e-4, "velocity_m_s": 0.86}]})
    >>> [e.kind for e in run.events][:1], len(run.time_s)
    (['contact'], 251)"""
    if isinstance(experiment, dict):
        keys = json.dumps(_plain(experiment))
        where = os.path.join(os.fspath(origin) if origin is not None else os.getcwd(),
                             "<experiment>.toml")
        d = _core.simulate_experiment(keys_json=keys, origin=where)
    else:
        d = _core.simulate_experiment(path=os.fspath(experiment))
    warning = d.pop("warning")
    if warning is not None:
        warnings.warn(warning, stacklevel=2)
    forces = d.pop("contact_force_N")
    length = len(d["time_s"])
    force = np.vstack(forces) if forces else np.zeros((0, length))
    events = [Event(**e) for e in d.pop("events")]
    return Simulation(contact_force_N=force, events=events, **d)
