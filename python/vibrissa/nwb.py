"""NWB files of a session's whisker tracking and mechanics, with pynwb's core types only.

:func:`write` stores what :func:`vibrissa.trace` or :func:`vibrissa.torque` return (and the
trackers' readers, :mod:`vibrissa.readers`) as the field's NWB files do:

- ``processing["behavior"]["WhiskerAngle"]``: a ``CompassDirection`` holding one ``SpatialSeries``
  ``angle`` (radians, shape (frames, whiskers)), its ``reference_frame`` stated;
- ``processing["behavior"]["WhiskerMechanics"]``: a ``BehavioralTimeSeries`` with ``curvature``
  (unit ``1/m``) and ``torque`` (``N*m``), shape (frames, whiskers);
- ``processing["behavior"]["WhiskerCenterlines"]``: a ``BehavioralTimeSeries`` with one
  ``TimeSeries`` per whisker, ``centerline_<k>`` of shape (frames, points, 2) holding (x, y) in
  pixels — with a pixel size, unit ``meters`` and ``conversion`` the pixel size, so that any NWB
  reader gets metres by data × conversion; NaN past the end of a curve;
- ``intervals["contacts"]``: contact onsets and releases (``start_time``, ``stop_time``, the
  whisker, and the detection delays when known);
- ``processing["behavior"]["WhiskerParameters"]``: a table of each whisker's b, α, E, ρ, ζ,
  s_tip, and the pipeline's settings as JSON in each series' ``comments``.

All series are regularly sampled (``rate`` + ``starting_time``). ndx-whisk is not used: it pins
pynwb < 3.
"""

from __future__ import annotations

import json
import os
import uuid
from dataclasses import dataclass, field
from datetime import datetime, timezone
from typing import Any, Dict, List, Optional, Sequence, Tuple, Union

import numpy as np

__all__ = ["write", "read", "Session"]

_ANGLE_FRAME = ("0 rad along the image's +x axis (columns, to the right); angles grow "
                "counter-clockwise as the image is displayed (its y axis pointing down); the base "
                "angle of each whisker, fitted over the first pixels of arc from its base")


def _pynwb():
    try:
        import pynwb
    except ImportError as e:  # pragma: no cover - optional dependency
        raise ImportError("vibrissa.nwb needs pynwb: pip install 'vibrissa[nwb]'") from e
    return pynwb


def _contacts_rows(contacts) -> List[Dict[str, float]]:
    """Rows (start, stop, whisker, taus) from pairs, dicts or a DetectionReport."""
    from .detection import DetectionReport

    rows = []
    if contacts is None:
        return rows
    if isinstance(contacts, DetectionReport):
        raise ValueError("invalid contacts: a DetectionReport has no releases; give "
                         "contacts=[(onset, release), ...] and detections=report")
    for c in contacts:
        if isinstance(c, dict):
            start, stop = float(c["start_time"]), float(c["stop_time"])
            whisker = int(c.get("whisker", 0))
        else:
            start, stop = float(c[0]), float(c[1])
            whisker = int(c[2]) if len(c) > 2 else 0
        if not (np.isfinite(start) and np.isfinite(stop) and stop >= start):
            raise ValueError(f"invalid contact ({start}, {stop}): a release at or after its onset")
        rows.append({"start_time": start, "stop_time": stop, "whisker": whisker})
    return rows


def write(path: Union[str, os.PathLike], result, *, subject_id: str, species: str,
          session_start_time: datetime, session_description: str,
          identifier: Optional[str] = None, subject_description: Optional[str] = None,
          age: Optional[str] = None, sex: str = "U", experimenter: Optional[Sequence[str]] = None,
          lab: Optional[str] = None, institution: Optional[str] = None, whisker=None,
          contacts=None, detections=None, starting_time: float = 0.0,
          overwrite: bool = False) -> None:
    """Writes ``result`` (a :class:`vibrissa.Traced`) to the NWB file ``path``.

    ``subject_id``, ``species`` (Latin binomial, e.g. ``"Rattus norvegicus"``),
    ``session_start_time`` (a timezone-aware datetime) and ``session_description`` are required:
    NWB's best practices ask for a ``Subject`` and real descriptions. ``whisker`` (one or a list,
    one per traced whisker) stores the parameters the torque was computed with. ``contacts`` are
    (onset, release[, whisker]) pairs in s; ``detections`` (a :class:`vibrissa.DetectionReport` of
    the same onsets) adds τ_M and τ_M̃ to them. The file is written to a temporary name and renamed,
    so an interrupted write never leaves a partial file; an existing file is refused unless
    ``overwrite``.

    >>> import os, tempfile, vibrissa
    >>> from datetime import datetime, timezone
    >>> d = tempfile.mkdtemp()
    >>> _ = vibrissa.render_pad({"width": 140, "height": 60, "frames": 3, "whisker": [
    ...     {"base": [10.0, 30.0], "angle_deg": 5.0, "length_px": 110.0}]}, os.path.join(d, "p.tif"))
    >>> t = vibrissa.trace(vibrissa.open_video(os.path.join(d, "p.tif"), fps=500), [(10, 30)],
    ...                    pixel_size=60e-6, whisker="rat-c1")
    >>> vibrissa.nwb.write(os.path.join(d, "s.nwb"), t, subject_id="rat-1",
    ...     species="Rattus norvegicus", session_start_time=datetime(2017, 1, 9, tzinfo=timezone.utc),
    ...     session_description="A rendered whisker, traced at 500 fps.", whisker="rat-c1")
    >>> back = vibrissa.nwb.read(os.path.join(d, "s.nwb"))
    >>> back.torque_Nm.shape, back.fps
    ((1, 3), 500.0)
    """
    pynwb = _pynwb()
    from hdmf.common import DynamicTable, VectorData
    from pynwb import NWBHDF5IO, NWBFile, TimeSeries
    from pynwb.behavior import BehavioralTimeSeries, CompassDirection, SpatialSeries
    from pynwb.epoch import TimeIntervals
    from pynwb.file import Subject

    from . import __version__
    from ._core import Whisker

    path = os.fspath(path)
    if os.path.exists(path) and not overwrite:
        raise FileExistsError(f"{path} exists: pass overwrite=True to replace it")
    if not isinstance(session_start_time, datetime) or session_start_time.tzinfo is None:
        raise ValueError("invalid session_start_time: a timezone-aware datetime is required "
                         "(e.g. datetime(2017, 1, 9, 14, 0, tzinfo=timezone.utc))")
    for name, v in (("subject_id", subject_id), ("species", species),
                    ("session_description", session_description)):
        if not isinstance(v, str) or not v.strip():
            raise ValueError(f"invalid {name} = {v!r}: a non-empty string is required")
    fps = getattr(result, "fps", None)
    if not fps or not np.isfinite(fps) or fps <= 0:
        raise ValueError("invalid fps: the result has no frame rate; open the video with "
                         "open_video(path, fps=...) (NWB series need their sampling rate)")
    angle = np.asarray(result.angle_deg, dtype=np.float64)
    nw, nf = angle.shape
    settings = dict(getattr(result, "settings", {}) or {})
    settings["vibrissa"] = __version__
    comments = json.dumps(settings, sort_keys=True, default=str)
    start = float(starting_time) + float(result.frame[0]) / fps if nf else float(starting_time)

    nwbfile = NWBFile(
        session_description=session_description,
        identifier=identifier or str(uuid.uuid4()),
        session_start_time=session_start_time,
        experimenter=list(experimenter) if experimenter else None,
        lab=lab, institution=institution,
        source_script=f"vibrissa {__version__} (Python package vibrissa.nwb)",
        source_script_file_name="vibrissa/nwb.py",
        subject=Subject(subject_id=subject_id, species=species, sex=sex, age=age,
                        description=subject_description),
    )
    behavior = nwbfile.create_processing_module(
        name="behavior", description="Whisker tracking and mechanics computed by vibrissa "
        "(Claverie et al. 2017): base angle, curvature, base torque, centerlines")
    compass = CompassDirection(name="WhiskerAngle")
    compass.add_spatial_series(SpatialSeries(
        name="angle", data=np.radians(angle).T, unit="radians", reference_frame=_ANGLE_FRAME,
        description=f"Base angle of each of the {nw} whiskers (columns), in radians.",
        comments=comments, rate=float(fps), starting_time=start))
    behavior.add(compass)
    mech = BehavioralTimeSeries(name="WhiskerMechanics")
    if result.curvature_per_m is not None:
        mech.add_timeseries(TimeSeries(
            name="curvature", data=np.asarray(result.curvature_per_m).T, unit="1/m",
            description="Curvature of each whisker (columns) at the measuring arc from its base "
            "(settings in comments), signed counter-clockwise positive as displayed.",
            comments=comments, rate=float(fps), starting_time=start))
    if result.torque_Nm is not None:
        mech.add_timeseries(TimeSeries(
            name="torque", data=np.asarray(result.torque_Nm).T, unit="N*m",
            description="Bending moment EI(s)*(kappa - kappa_ref) at the measuring arc of each "
            "whisker (columns): the base torque of Eq. 2 of Claverie et al. 2017.",
            comments=comments, rate=float(fps), starting_time=start))
    if mech.time_series:
        behavior.add(mech)
    lines = BehavioralTimeSeries(name="WhiskerCenterlines")
    px = getattr(result, "pixel_size_m", None)
    for k in range(nw):
        xy = np.stack([np.asarray(result.x_px[k]), np.asarray(result.y_px[k])], axis=-1)
        lines.add_timeseries(TimeSeries(
            name=f"centerline_{k}", data=xy,
            unit="meters" if px else "pixels", conversion=float(px) if px else 1.0,
            description=f"Centerline of whisker {k}: (x, y) image coordinates (pixel centres at "
            f"integers, x right, y down) of points every {settings.get('spacing_px', 1.0)} px of "
            "arc from the base; NaN past the end of the traced curve.",
            comments=comments, rate=float(fps), starting_time=start))
    behavior.add(lines)
    whiskers = whisker if isinstance(whisker, (list, tuple)) else (
        [whisker] * nw if whisker is not None else [])
    if whiskers:
        if len(whiskers) != nw:
            raise ValueError(f"invalid whisker: {len(whiskers)} given for {nw} traced whiskers")
        cols = {"b_m": "base radius b (m)", "alpha": "conicity alpha (rad)",
                "E_Pa": "Young's modulus E (Pa)", "rho_kg_m3": "density rho (kg/m^3)",
                "zeta": "modal damping ratio zeta", "s_tip": "tip truncation s_tip"}
        vals = {c: [] for c in cols}
        for w in whiskers:
            w = w if isinstance(w, Whisker) else Whisker.preset(w)
            for c, v in zip(cols, (w.b, w.alpha, w.E, w.rho, w.zeta, w.s_tip)):
                vals[c].append(float(v))
        table = DynamicTable(
            name="WhiskerParameters",
            description="The conical whisker model of each traced whisker (Claverie et al. 2017, "
            "Table 1), one row per whisker in the order of the series' columns.",
            columns=[VectorData(name=c, description=d, data=vals[c]) for c, d in cols.items()])
        behavior.add(table)
    rows = _contacts_rows(contacts)
    if rows:
        ti = TimeIntervals(name="contacts", description="Whisker-object contacts: onset "
                           "(start_time) and release (stop_time) in s.")
        ti.add_column(name="whisker", description="index of the whisker (series column)")
        taus = None
        if detections is not None:
            taus = detections.detections
            if len(taus) != len(rows):
                raise ValueError(f"invalid detections: {len(taus)} for {len(rows)} contacts")
            ti.add_column(name="tau_total_s", description="detection delay of the total torque, "
                          "tau_M (s, NaN: undetected), section 3.4")
            ti.add_column(name="tau_filtered_s", description="detection delay of the band-passed "
                          "torque, tau_M~ (s, NaN: undetected), section 3.4")
        for i, r in enumerate(rows):
            extra = {}
            if taus is not None:
                t = taus[i]
                extra = {"tau_total_s": np.nan if t.tau_total_s is None else t.tau_total_s,
                         "tau_filtered_s": np.nan if t.tau_filtered_s is None else t.tau_filtered_s}
            ti.add_row(start_time=r["start_time"], stop_time=r["stop_time"],
                       whisker=r["whisker"], **extra)
        nwbfile.add_time_intervals(ti)
    folder = os.path.dirname(os.path.abspath(path))
    # A hidden temporary name that still ends in .nwb (pynwb warns otherwise), renamed when done.
    tmp = os.path.join(folder, f".{os.path.basename(path)}.{uuid.uuid4().hex}.partial.nwb")
    try:
        with NWBHDF5IO(tmp, "w") as io:
            io.write(nwbfile)
        os.replace(tmp, path)
    finally:
        if os.path.exists(tmp):
            os.remove(tmp)


@dataclass(frozen=True)
class Session:
    """What :func:`read` gives back: arrays of shape (whiskers, frames) as in :class:`Traced`."""

    time_s: np.ndarray = field(repr=False)
    angle_deg: np.ndarray = field(repr=False)
    curvature_per_m: Optional[np.ndarray] = field(repr=False)
    torque_Nm: Optional[np.ndarray] = field(repr=False)
    x_px: Optional[np.ndarray] = field(repr=False)
    y_px: Optional[np.ndarray] = field(repr=False)
    fps: float
    pixel_size_m: Optional[float]
    subject_id: str
    species: str
    contacts: List[Dict[str, float]]
    whiskers: List[Dict[str, float]]
    settings: Dict[str, Any]


def read(path: Union[str, os.PathLike]) -> Session:
    """Reads a file written by :func:`write` back into numpy arrays."""
    _pynwb()
    from pynwb import NWBHDF5IO

    with NWBHDF5IO(os.fspath(path), "r") as io:
        f = io.read()
        behavior = f.processing["behavior"]
        angle = behavior["WhiskerAngle"].spatial_series["angle"]
        fps = float(angle.rate)
        t0 = float(angle.starting_time)
        a = np.degrees(np.asarray(angle.data[:])).T
        nw, nf = a.shape
        curv = torque = None
        if "WhiskerMechanics" in behavior.data_interfaces:
            ts = behavior["WhiskerMechanics"].time_series
            if "curvature" in ts:
                curv = np.asarray(ts["curvature"].data[:]).T
            if "torque" in ts:
                torque = np.asarray(ts["torque"].data[:]).T
        x = y = None
        px = None
        if "WhiskerCenterlines" in behavior.data_interfaces:
            ts = behavior["WhiskerCenterlines"].time_series
            curves = [np.asarray(ts[f"centerline_{k}"].data[:]) for k in range(nw)]
            c0 = ts["centerline_0"]
            px = float(c0.conversion) if c0.unit == "meters" else None
            x = np.stack([c[..., 0] for c in curves])
            y = np.stack([c[..., 1] for c in curves])
        contacts = []
        if f.intervals is not None and "contacts" in f.intervals:
            df = f.intervals["contacts"].to_dataframe()
            contacts = df.to_dict("records")
        whiskers = []
        if "WhiskerParameters" in behavior.data_interfaces:
            whiskers = behavior["WhiskerParameters"].to_dataframe().to_dict("records")
        settings = json.loads(angle.comments) if angle.comments and angle.comments != "no comments" else {}
        return Session(time_s=t0 + np.arange(nf) / fps, angle_deg=a, curvature_per_m=curv,
                       torque_Nm=torque, x_px=x, y_px=y, fps=fps, pixel_size_m=px,
                       subject_id=f.subject.subject_id, species=f.subject.species,
                       contacts=contacts, whiskers=whiskers, settings=settings)
