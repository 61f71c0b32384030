"""Contact detection (§3.4): the two detectors on a torque record, and maps of their delays over
contact ε × phase φ_c/φ0 (Fig. 10), whole, by shard, or spread over a Dask cluster."""

from __future__ import annotations

import math
import os
from dataclasses import dataclass, field
from typing import Any, Dict, List, Optional, Sequence, Tuple, Union

import numpy as np

from . import _core
from ._core import Whisker
from ._results import Table, _pandas
from .mechanics import PAPER_AMPLITUDE_RAD, _whisker

__all__ = ["Detection", "DetectionReport", "detect", "DetectionMap", "detection_map", "sweep"]


@dataclass(frozen=True)
class Detection:
    """One contact: its onset (s) and the delays τ_M (total torque) and τ_M̃ (band-passed torque),
    in s, ``None`` when undetected."""

    onset_s: float
    tau_total_s: Optional[float]
    tau_filtered_s: Optional[float]


@dataclass(frozen=True)
class DetectionReport:
    """Both detectors on one record: the thresholds' σ (free whisking) and one row per contact."""

    sigma_w: float
    sigma_filtered: float
    detections: List[Detection]
    filtered: np.ndarray = field(repr=False)

    def to_pandas(self):
        """One row per contact: onset_s, tau_total_s, tau_filtered_s (NaN where undetected)."""
        nan = float("nan")
        return _pandas().DataFrame({
            "onset_s": [d.onset_s for d in self.detections],
            "tau_total_s": [nan if d.tau_total_s is None else d.tau_total_s for d in self.detections],
            "tau_filtered_s": [nan if d.tau_filtered_s is None else d.tau_filtered_s
                               for d in self.detections],
        })


def detect(torque, fs: float, onsets: Sequence[float], *, t0: float = 0.0,
           ends: Optional[Sequence[float]] = None,
           free_window: Optional[Tuple[float, float]] = None,
           whisking_frequency: float = 15.0, band: Tuple[float, float] = (80.0, 1000.0),
           order: int = 1, zero_phase: bool = False, threshold: float = 3.0,
           absolute: bool = False, peak_amplitude: bool = False,
           window: Optional[float] = None) -> DetectionReport:
    """The paper's two detectors (§3.4) on a torque record sampled at ``fs`` (Hz), first sample at
    ``t0`` (s), as ``vibrissa detect``.

    σ_w of M and σ_M̃ of the band-passed M̃ (Butterworth of ``order`` on ``band``, causal unless
    ``zero_phase``) are measured over whole whisking cycles (1/``whisking_frequency``) of
    ``free_window`` = [start, end) s (default: from ``t0`` to the first onset). For each onset,
    τ_M is the delay until M > k·σ_w and τ_M̃ until M̃ > k·σ_M̃, k = ``threshold``; the search
    stops at the contact's end (``ends``), after ``window`` s, or at the end of the record.
    ``absolute`` compares |M|; ``peak_amplitude`` measures σ as half the peak-to-peak swing.

    >>> import numpy as np, vibrissa
    >>> t = np.arange(25000) / 50e3
    >>> m = 1e-7 * np.sin(2 * np.pi * 15 * t) + 5e-5 * np.clip(t - 0.4, 0, None)   # a ramp at 0.4 s
    >>> r = vibrissa.detect(m, 50e3, [0.4], free_window=(0.0, 0.4))
    >>> r.detections[0].tau_total_s is not None and r.detections[0].tau_total_s < 0.01
    True
    """
    x = np.ascontiguousarray(np.asarray(torque, dtype=np.float64))
    if x.ndim != 1:
        raise ValueError(f"invalid torque: a 1-D array is expected, got shape {x.shape}")
    on = [float(t) for t in onsets]
    if not on:
        raise ValueError("invalid onsets = []: at least one contact onset (s) is needed")
    if free_window is None:
        free_window = (float(t0), min(on))
    d = _core.detect(x, float(fs), float(t0), on, None if ends is None else [float(e) for e in ends],
                     (float(free_window[0]), float(free_window[1])), float(whisking_frequency),
                     (float(band[0]), float(band[1])), int(order), bool(zero_phase),
                     float(threshold), bool(absolute), bool(peak_amplitude),
                     None if window is None else float(window))
    return DetectionReport(sigma_w=d["sigma_w"], sigma_filtered=d["sigma_filtered"],
                           detections=[Detection(**r) for r in d["detections"]],
                           filtered=d["filtered"])


@dataclass(frozen=True)
class DetectionMap(Table):
    """A detection map (Fig. 10): one row per cell, contact-major as ``vibrissa map`` writes it.

    ``tau_total_s`` (τ_M) and ``tau_filtered_s`` (τ_M̃) are NaN where the contact is undetected.
    """

    contact: np.ndarray = field(repr=False)
    phase: np.ndarray = field(repr=False)
    tau_total_s: np.ndarray = field(repr=False)
    tau_filtered_s: np.ndarray = field(repr=False)
    sigma_w: float = float("nan")
    sigma_filtered: float = float("nan")
    _columns = ("contact", "phase", "tau_total_s", "tau_filtered_s")

    def __len__(self) -> int:
        return len(self.contact)

    def to_csv(self, path: Union[str, os.PathLike]) -> None:
        """Writes the map exactly as ``vibrissa map --out`` does (same bytes; atomically)."""
        _core.write_map_csv(os.fspath(path), self.contact, self.phase, self.tau_total_s,
                            self.tau_filtered_s)

    def grid(self, column: str = "tau_filtered_s") -> Tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(contacts, phases, values) with values of shape (len contacts, len phases), for
        ``pcolormesh``; the map must be whole (not a shard)."""
        contacts = np.unique(self.contact)
        phases = np.unique(self.phase)
        if len(contacts) * len(phases) != len(self):
            raise ValueError("grid(): the map is not a whole rectangular grid (a shard?)")
        return contacts, phases, np.asarray(getattr(self, column)).reshape(len(contacts), len(phases))


def _triple(v, name: str) -> Tuple[float, float, int]:
    try:
        start, end, count = v
    except (TypeError, ValueError):
        raise ValueError(f"invalid {name} = {v!r}: must be (start, end, count)") from None
    if isinstance(count, bool) or not float(count).is_integer() or count < 1:
        raise ValueError(f"invalid {name} count = {count!r}: must be an integer >= 1")
    return float(start), float(end), int(count)


#: The keyword arguments of :func:`detection_map` besides the grid, with its defaults.
_MAP_DEFAULTS = dict(engine="modal", elements=100, modes=20, rate=50e3, frequency=15.0,
                     amplitude=PAPER_AMPLITUDE_RAD, band=(80.0, 1000.0), order=1, threshold=3.0,
                     window=None, noise=0.0, seed=0)


def _map_args(whisker, contact, phase, engine, elements, modes, rate, frequency, amplitude, band,
              order, threshold, window, noise, seed):
    return dict(
        whisker=_whisker(whisker), contact=_triple(contact, "contact"),
        phase=_triple(phase, "phase"), engine=str(engine), elements=int(elements),
        modes=int(modes), rate=float(rate), frequency=float(frequency),
        amplitude=float(amplitude), band=(float(band[0]), float(band[1])), order=int(order),
        threshold=float(threshold), window=None if window is None else float(window),
        noise=float(noise), seed=int(seed))


def _from_core(d: Dict[str, Any]) -> DetectionMap:
    return DetectionMap(contact=d["contact"], phase=d["phase"], tau_total_s=d["tau_total_s"],
                        tau_filtered_s=d["tau_filtered_s"], sigma_w=d["sigma_w"],
                        sigma_filtered=d["sigma_filtered"])


def detection_map(whisker, *, contact=(0.1, 0.9, 41), phase=(-0.95, 0.95, 39),
                  engine: str = "modal", elements: int = 100, modes: int = 20,
                  rate: float = 50e3, frequency: float = 15.0,
                  amplitude: float = PAPER_AMPLITUDE_RAD,
                  band: Tuple[float, float] = (80.0, 1000.0), order: int = 1,
                  threshold: float = 3.0, window: Optional[float] = None, noise: float = 0.0,
                  seed: int = 0, shard: Optional[Tuple[int, int]] = None) -> DetectionMap:
    """Detection delays τ_M and τ_M̃ over contacts ε × phases φ_c/φ0 (§3.4, Fig. 10), as
    ``vibrissa map`` with the same defaults (the paper's: 15 Hz, 10°, first-order 80–1000 Hz
    causal band-pass, k = 3, 20 + 20 modes at 50 kHz).

    ``contact`` and ``phase`` are (start, end, count) grids, inclusive; ``engine`` is ``"modal"``
    (the paper's model) or ``"fem"`` (the time-domain simulator, ``elements`` finite elements).
    ``noise`` is the RMS of white sensor noise (N·m) seeded by ``seed``; ``shard=(i, n)``
    computes the i-th of n contiguous blocks of cells (the CLI's ``--shard i/n``).

    >>> import vibrissa
    >>> m = vibrissa.detection_map("rat-c1", contact=(0.3, 0.7, 2), phase=(-0.5, 0.5, 2), modes=8)
    >>> len(m), bool(np.all(m.tau_filtered_s[~np.isnan(m.tau_filtered_s)] >= 0))
    (4, True)
    """
    args = _map_args(whisker, contact, phase, engine, elements, modes, rate, frequency, amplitude,
                     band, order, threshold, window, noise, seed)
    if shard is not None:
        i, n = shard
        shard = (int(i), int(n))
    return _from_core(_core.detection_map(shard=shard, **args))


def _shard_task(args: Dict[str, Any], i: int, n: int) -> Dict[str, Any]:
    # Runs on a worker: plain arrays back, so that the result pickles without the package's types.
    d = _core.detection_map(shard=(i, n), **args)
    return {k: d[k] for k in ("contact", "phase", "index", "tau_total_s", "tau_filtered_s",
                              "sigma_w", "sigma_filtered")}


def sweep(whisker, *, contact=(0.1, 0.9, 41), phase=(-0.95, 0.95, 39), client=None,
          shards: Optional[int] = None, **kwargs):
    """A detection map spread over a Dask cluster: the grid is cut into ``shards`` contiguous
    blocks (the rule of ``vibrissa map --shard i/n``), each computed by a worker, and the blocks
    are gathered into the map :func:`detection_map` gives on one machine (the same numbers: each
    cell keeps its index, hence its noise stream).

    ``client`` is a ``dask.distributed.Client`` (default: the current one); ``shards`` defaults to
    four per worker thread. ``whisker`` may be a list of whiskers (a parameter sweep): the result is
    then a list of maps, one per whisker, all shards of all whiskers running at once. The other
    keyword arguments are those of :func:`detection_map`.

    >>> import vibrissa
    >>> from dask.distributed import Client
    >>> with Client(processes=False, n_workers=1, threads_per_worker=2, dashboard_address=None) as c:
    ...     m = vibrissa.sweep("rat-c1", contact=(0.3, 0.7, 2), phase=(-0.5, 0.5, 3), modes=8,
    ...                        client=c, shards=3)
    >>> len(m), m.grid()[2].shape
    (6, (2, 3))
    """
    try:
        from dask.distributed import default_client
    except ImportError as e:  # pragma: no cover - optional dependency
        raise ImportError("sweep() needs dask.distributed: pip install 'vibrissa[dask]'") from e
    if "shard" in kwargs:
        raise ValueError("invalid shard: sweep() makes the shards itself (give shards=n)")
    client = client if client is not None else default_client()
    many = isinstance(whisker, (list, tuple))
    whiskers = list(whisker) if many else [whisker]
    if shards is None:
        threads = sum(client.nthreads().values()) or 1
        shards = 4 * threads
    shards = int(shards)
    if shards < 1:
        raise ValueError(f"invalid shards = {shards}: must be >= 1")
    unknown = set(kwargs) - set(_MAP_DEFAULTS)
    if unknown:
        raise TypeError(f"sweep() got unexpected keyword arguments: {sorted(unknown)}")
    settings = {**_MAP_DEFAULTS, **kwargs}
    jobs = []
    for w in whiskers:
        args = _map_args(w, contact, phase, **settings)
        n = min(shards, args["contact"][2] * args["phase"][2])
        jobs.append([client.submit(_shard_task, args, i, n, pure=False) for i in range(1, n + 1)])
    maps = []
    for futures in jobs:
        parts = client.gather(futures)
        cat = {k: np.concatenate([p[k] for p in parts])
               for k in ("contact", "phase", "index", "tau_total_s", "tau_filtered_s")}
        if not np.all(np.diff(cat["index"]) == 1):
            raise RuntimeError("sweep(): the gathered shards do not tile the grid")
        maps.append(DetectionMap(contact=cat["contact"], phase=cat["phase"],
                                 tau_total_s=cat["tau_total_s"],
                                 tau_filtered_s=cat["tau_filtered_s"],
                                 sigma_w=parts[0]["sigma_w"],
                                 sigma_filtered=parts[0]["sigma_filtered"]))
    return maps if many else maps[0]
