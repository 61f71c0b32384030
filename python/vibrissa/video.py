"""Recordings as numpy frames, and whiskers traced in them as curves, with their angle, curvature
and base torque (§2.2; `vibrissa trace`).

Any FFmpeg-readable video (FFmpeg must be installed), StreamPix ``.seq``, Photron MRAW
(``.cih``/``.cihx``), multi-page TIFF and image folders are read; frames are the stored samples
(uint8, or uint16 for deeper recordings), shape (height, width), pixel centres at integer
coordinates with x to the right and y down.
"""

from __future__ import annotations

import os
import warnings
from dataclasses import dataclass, field
from typing import Dict, Iterator, Optional, Sequence, Tuple, Union

import numpy as np

from . import _core
from ._results import _pandas
from .mechanics import _whisker

__all__ = ["Video", "open_video", "Tracked", "track", "Traced", "trace", "torque"]


class Video:
    """An open recording: ``len(video)`` frames, ``video[i]`` a frame, ``video[a:b]`` a stack of
    shape (frames, height, width), iteration over frames; ``fps`` (Hz, None when the file has no
    rate), ``shape`` (height, width), ``metadata`` (the header).

    A ``Video`` reads through one file handle (or FFmpeg process): use it from one thread.
    """

    def __init__(self, path: Union[str, os.PathLike], fps: Optional[float] = None):
        self._path = os.fspath(path)
        self._v = _core._Video(self._path, None if fps is None else float(fps))
        self._meta = self._v.metadata()

    @property
    def metadata(self) -> Dict[str, object]:
        """The header: format, size, bit depth, rate, exposure, pixel size, camera, notes."""
        return dict(self._meta)

    @property
    def fps(self) -> Optional[float]:
        """Frame rate (Hz), or None when the file stores none (give ``fps=`` to open_video)."""
        return self._meta["fps"]

    @property
    def shape(self) -> Tuple[int, int]:
        """(height, width) of a frame, in pixels."""
        return (self._meta["height"], self._meta["width"])

    @property
    def pixel_size(self) -> Optional[float]:
        """Size of a pixel in the object plane (m), when the header is calibrated."""
        return self._meta["pixel_size_m"]

    @property
    def path(self) -> str:
        return self._path

    def __len__(self) -> int:
        return self._meta["frames"]

    def __getitem__(self, index):
        n = len(self)
        if isinstance(index, slice):
            idx = range(*index.indices(n))
            frames = [self._v.read(i) for i in idx]
            if not frames:
                dtype = np.uint8 if self._meta["bit_depth"] <= 8 else np.uint16
                return np.zeros((0,) + self.shape, dtype=dtype)
            return np.stack(frames)
        if isinstance(index, (int, np.integer)) and not isinstance(index, bool):
            i = int(index)
            if i < 0:
                i += n
            if not 0 <= i < n:
                raise IndexError(f"frame {index} out of range: the recording has {n} frames")
            return self._v.read(i)
        raise TypeError(f"frame indices must be integers or slices, not {type(index).__name__}")

    def __iter__(self) -> Iterator[np.ndarray]:
        for i in range(len(self)):
            yield self._v.read(i)

    def time_s(self) -> np.ndarray:
        """Time of each frame (s) from the frame rate (NaN without one)."""
        fps = self.fps
        return np.arange(len(self)) / fps if fps else np.full(len(self), np.nan)

    def __repr__(self) -> str:
        return (f"Video({self._path!r}, frames={len(self)}, shape={self.shape}, fps={self.fps}, "
                f"bit_depth={self._meta['bit_depth']})")


def open_video(path: Union[str, os.PathLike], fps: Optional[float] = None) -> Video:
    """Opens a recording by its path (``.mp4``/``.avi``/``.mov``/… through FFmpeg, ``.seq``,
    ``.cih``/``.cihx``/``.mraw``, ``.tif``, a folder or a pattern of images). ``fps`` gives the rate
    of files that store none, or replaces a container's.

    >>> import os, tempfile, vibrissa
    >>> path = os.path.join(tempfile.mkdtemp(), "pad.tif")
    >>> _ = vibrissa.render_pad({"width": 64, "height": 32, "frames": 3, "whisker": [
    ...     {"base": [4.0, 16.0], "angle_deg": 0.0, "length_px": 50.0}]}, path)
    >>> v = vibrissa.open_video(path, fps=500)
    >>> len(v), v.shape, v[0].dtype.name, v[0:2].shape
    (3, (32, 64), 'uint8', (2, 32, 64))
    """
    return Video(path, fps)


@dataclass(frozen=True)
class Tracked:
    """One whisker tracked as the paper does (§2.2, ``vibrissa track``): the sub-pixel position of
    the whisker across each line (column for ``direction="+x"``) of each frame, shape (frames,
    lines), and with a whisker the displacement ``U_m`` (frames, grid), the base curvature
    ``curvature_per_m`` and torque ``torque_Nm`` (M = K·C, §3.1) of each frame."""

    positions_px: np.ndarray = field(repr=False)
    lines: Tuple[int, int]
    frame: np.ndarray = field(repr=False)
    time_s: np.ndarray = field(repr=False)
    reference_px: np.ndarray = field(repr=False)
    grid_px: np.ndarray = field(repr=False)
    tracked_fraction: float
    half_window: int = 0
    background_contrast_kept: Optional[float] = None
    pixel_size_m: Optional[float] = None
    fps: Optional[float] = None
    arc_m: Optional[np.ndarray] = field(default=None, repr=False)
    s: Optional[np.ndarray] = field(default=None, repr=False)
    U_m: Optional[np.ndarray] = field(default=None, repr=False)
    curvature_per_m: Optional[np.ndarray] = field(default=None, repr=False)
    torque_Nm: Optional[np.ndarray] = field(default=None, repr=False)
    stiffness_Nm2: Optional[float] = None
    front_frame: Optional[np.ndarray] = field(default=None, repr=False)
    front_arc: Optional[np.ndarray] = field(default=None, repr=False)

    def to_pandas(self):
        """One row per frame: frame, time_s and, with a whisker, curvature_per_m and torque_Nm."""
        cols = {"frame": self.frame, "time_s": self.time_s}
        if self.curvature_per_m is not None:
            cols["curvature_per_m"] = self.curvature_per_m
            cols["torque_Nm"] = self.torque_Nm
        return _pandas().DataFrame(cols)


def track(video, base: Tuple[float, float], direction: str, roi: Tuple[int, int, int, int], *,
          polarity: str = "bright", half_window: Union[int, str] = "auto",
          level: Optional[str] = None, min_contrast: Optional[float] = None,
          smooth: int = 10, whisker=None, pixel_size: Optional[float] = None,
          calibration: Optional[float] = None, frames=None, reference=0,
          background: Union[None, str, int] = None, shock: Optional[int] = None,
          whisking_reference=None, free_until: Optional[float] = None,
          whisking_hz: Tuple[float, float] = (0.5, 15.0)) -> Tracked:
    """The paper's tracking (§2.2), as ``vibrissa track``: in each frame, across each line of
    ``roi`` = (x0, y0, x1, y1) (x1, y1 excluded) from the ``base`` (x, y) toward ``direction``
    (``"+x"``, ``"-x"``, ``"+y"``, ``"-y"``), the barycenter of the whisker's intensity within
    ``half_window`` px of its extreme pixel (``polarity`` ``"bright"`` or ``"dark"``; lines whose
    contrast is below ``min_contrast``, default 5 % of full scale, hold no whisker). As the CLI:
    ``half_window="auto"`` (the default) matches the window to the whisker's width in the first
    reference frame and implies ``level="local"`` (the background level beside the window, a
    Gaussian-weighted barycenter re-centred on its estimate); a number of pixels keeps the paper's
    plain barycenter (``level="window-min"``) unless ``level="local"`` is given. The window used is
    ``half_window`` of the result; with ``background="median"``, ``background_contrast_kept`` is the
    fraction of the whisker's contrast the median left (below 0.5 it removed the whisker itself).

    With ``whisker`` and a pixel size: U = (profile − reference)·pixel size, smoothed over
    ``smooth`` px, a cubic clamped at the base fitted, C = U''(base) and M = K·C with K =
    ``calibration`` (N·m², §3.1) or EI(base). ``reference`` is a frame or (start, stop) of the
    unconstrained whisker; ``background`` ``"median"`` or a frame index without the whisker is
    removed first; ``shock`` (a frame) adds the deflection wave front after it (§3.3.1).

    The whisking correction (§2.2, second bullet; ``--whisking-reference``): with
    ``whisking_reference`` (the :class:`Tracked` slow twin recording, same ``roi``, base and
    direction, or the NPZ of ``vibrissa track`` on it) and ``free_until`` (s, the recording is in
    free air before it), the rigid whisking motion is removed before U: sine fits per line of the
    slow twin (its amplitude) and of the free-air frames (pulsation and phase), searched within
    ±30 % of ``whisking_hz`` = (slow, fast) Hz.

    The frames needed are read into memory first (frames × width × height samples).

    >>> import os, tempfile, vibrissa
    >>> path = os.path.join(tempfile.mkdtemp(), "line.tif")
    >>> _ = vibrissa.render_pad({"width": 200, "height": 60, "frames": 3, "whisker": [
    ...     {"base": [10.0, 30.0], "angle_deg": 0.0, "length_px": 180.0,
    ...      "curvature_per_px": 0.001}]}, path)
    >>> t = vibrissa.track(path, (10, 30), "+x", (10, 0, 180, 60), whisker="artificial",
    ...                    pixel_size=60e-6)
    >>> t.positions_px.shape[0], t.tracked_fraction > 0.9
    (3, True)
    """
    v = video if isinstance(video, Video) else open_video(video)
    n = len(v)
    start, stop = _range(frames, n, "frames")
    ref = _range(reference, n, "reference")
    if isinstance(half_window, str):
        if half_window != "auto":
            raise ValueError(f"invalid half_window = {half_window!r}: must be 'auto' or a whole "
                             "number of pixels >= 1")
        hw = None
    else:
        hw = int(half_window)
        if hw < 1:
            raise ValueError(f"invalid half_window = {hw}: must be 'auto' or a whole number of "
                             "pixels >= 1")
    if level not in (None, "local", "window-min"):
        raise ValueError(f"invalid level = {level!r}: must be None, 'local' or 'window-min'")
    local = None if level is None else level == "local"
    d = v._v.track((float(base[0]), float(base[1])), str(direction), tuple(int(r) for r in roi),
                   polarity, hw, local, None if min_contrast is None else float(min_contrast),
                   int(smooth), None if whisker is None else _whisker(whisker),
                   None if pixel_size is None else float(pixel_size),
                   None if calibration is None else float(calibration), start, stop, ref,
                   None if background is None else str(background),
                   None if shock is None else int(shock), *_whisking(whisking_reference),
                   None if free_until is None else float(free_until),
                   (float(whisking_hz[0]), float(whisking_hz[1])))
    return Tracked(fps=v.fps, **d)


def _whisking(ref):
    """The slow twin of the whisking correction as the extension takes it: (path, positions,
    lines, times)."""
    if ref is None:
        return None, None, None, None
    if isinstance(ref, (str, os.PathLike)):
        return os.fspath(ref), None, None, None
    if isinstance(ref, Tracked):
        return (None, np.ascontiguousarray(ref.positions_px, dtype=np.float64),
                (int(ref.lines[0]), int(ref.lines[1])),
                np.ascontiguousarray(ref.time_s, dtype=np.float64))
    raise ValueError(f"invalid whisking_reference = {type(ref).__name__}: must be a Tracked "
                     "result or the path of an NPZ of `vibrissa track`")


@dataclass(frozen=True)
class Traced:
    """Whiskers traced in frames (``vibrissa trace``'s NPZ arrays): whisker-major arrays of shape
    (whiskers, frames) — ``angle_deg``, ``length_px``, ``curvature_per_px`` (and ``_per_m`` with a
    pixel size), ``torque_Nm`` (with a whisker) — and the curves ``x_px``, ``y_px`` of shape
    (whiskers, frames, points) at arcs ``arc_px`` from the base (NaN past a curve's end)."""

    x_px: np.ndarray = field(repr=False)
    y_px: np.ndarray = field(repr=False)
    arc_px: np.ndarray = field(repr=False)
    base_px: np.ndarray = field(repr=False)
    length_px: np.ndarray = field(repr=False)
    angle_deg: np.ndarray = field(repr=False)
    curvature_per_px: np.ndarray = field(repr=False)
    lost: np.ndarray = field(repr=False)
    bridged_px: np.ndarray = field(repr=False)
    frame: np.ndarray = field(repr=False)
    time_s: np.ndarray = field(repr=False)
    fps: Optional[float] = None
    pixel_size_m: Optional[float] = None
    curvature_per_m: Optional[np.ndarray] = field(default=None, repr=False)
    torque_Nm: Optional[np.ndarray] = field(default=None, repr=False)
    curvature_ref_per_px: Optional[np.ndarray] = field(default=None, repr=False)
    polarity: Optional[str] = None
    settings: Dict[str, object] = field(default_factory=dict)

    @property
    def whiskers(self) -> int:
        return self.angle_deg.shape[0]

    def to_pandas(self):
        """One row per frame and whisker: frame, time_s, whisker (0-based), angle_deg, length_px,
        curvature (and torque_Nm), as ``vibrissa trace --csv``."""
        nw, nf = self.angle_deg.shape
        cols = {"frame": np.tile(self.frame, nw), "time_s": np.tile(self.time_s, nw),
                "whisker": np.repeat(np.arange(nw), nf),
                "angle_deg": self.angle_deg.ravel(), "length_px": self.length_px.ravel(),
                "curvature_per_px": self.curvature_per_px.ravel()}
        if self.curvature_per_m is not None:
            cols["curvature_per_m"] = self.curvature_per_m.ravel()
        if self.torque_Nm is not None:
            cols["torque_Nm"] = self.torque_Nm.ravel()
        return _pandas().DataFrame(cols)


def _range(v, n: int, name: str) -> Tuple[int, int]:
    if v is None:
        return (0, n)
    if isinstance(v, (int, np.integer)):
        return (int(v), int(v) + 1)
    if isinstance(v, range):
        return (v.start, v.stop)
    try:
        a, b = v
    except (TypeError, ValueError):
        raise ValueError(f"invalid {name} = {v!r}: a frame index, (start, stop) or a range") from None
    return (int(a), int(b))


def trace(video, bases: Optional[Sequence[Tuple[float, float]]] = None, *,
          seed_line: Optional[Sequence[Tuple[float, float]]] = None,
          max_motion: Optional[float] = None,
          directions: Union[None, float, Sequence[float]] = None, polarity: str = "auto",
          sigma: float = 1.5, spacing: float = 1.0,
          at: Union[float, Tuple[float, float]] = (5.0, 55.0), window: float = 20.0,
          min_contrast: Optional[float] = None, roi: Optional[Tuple[int, int, int, int]] = None,
          frames=None, whisker=None, pixel_size: Optional[float] = None,
          reference=0, mask=None) -> Traced:
    """Every whisker of a pad followed as a curve in every frame, from its base point (ridge
    tracing, Steger 1998), as ``vibrissa trace``: points every ``spacing`` px of arc, the traced
    length, the base angle (degrees counter-clockwise from +x as displayed) and the curvature at the
    arc ``at`` px from the base (a fit over ``window`` px) or averaged over ``at`` = (S0, S1).

    ``video`` is a :class:`Video` or a path; ``bases`` one (x, y) per whisker; ``directions`` a
    rough direction toward the tip (degrees; one for all or one per whisker, default: from the
    image); ``polarity`` ``"dark"``, ``"bright"`` or ``"auto"``; ``frames`` (start, stop) or a
    range. With ``whisker`` (and a pixel size, from ``pixel_size`` or the header) the base torque
    EI(s)·(κ − κ_ref) at the measuring arc (Eq. 2), κ_ref the mean over the ``reference`` frames.
    ``mask`` (an array of the frames' (height, width), nonzero where masked) is a face mask, as
    ``trace --mask``: no whisker is traced onto a masked pixel, and no base may be masked (a
    ``UserWarning`` when it covers more than half the frame: is it inverted?).

    The whole-pad mode (``vibrissa trace --seed-line``): with ``seed_line`` = [(x0, y0), (x1, y1),
    …], a polyline drawn across the pad 10–30 px from the face, every whisker crossing it is found
    afresh in each frame, traced to its base and its tip, and linked to the whiskers of the frame
    before (the pad's common motion removed, the order along the line kept); a whisker that moved
    more than ``max_motion`` px (RMS, in (0, 100], default 15) relative to the pad is lost (NaN) in
    that frame. ``bases`` is optional there: it picks the detected whisker nearest each point in the
    first frame (within 10 px), else every whisker detected then is reported, in order along the
    line; ``base_px`` holds each one's inner end in the first frame. ``directions`` is then one
    value, the outward side (default: the side where the first frame's traces are longer); a
    ``whisker`` needs ``bases`` (the reference frames are traced afresh and must pick the same
    whiskers).

    >>> import os, tempfile, vibrissa
    >>> path = os.path.join(tempfile.mkdtemp(), "pad.tif")
    >>> truth = vibrissa.render_pad({"width": 140, "height": 60, "frames": 2, "whisker": [
    ...     {"base": [10.0, 30.0], "angle_deg": 8.0, "length_px": 110.0,
    ...      "curvature_per_px": 0.002}]}, path)
    >>> t = vibrissa.trace(path, [(10, 30)], pixel_size=60e-6, whisker="rat-c1")
    >>> bool(abs(t.angle_deg[0, 0] - 8.0) < 1.0), t.torque_Nm.shape
    (True, (1, 2))

    The same whisker found by a seed line across it, 20 px from its base:

    >>> p = vibrissa.trace(path, seed_line=[(30, 5), (30, 55)])
    >>> p.whiskers, bool(abs(p.angle_deg[0, 0] - 8.0) < 1.0)
    (1, True)
    >>> bool(abs(p.base_px[0, 0] - 10.0) < 2.0 and abs(p.base_px[0, 1] - 30.0) < 2.0)
    True
    """
    v = video if isinstance(video, Video) else open_video(video)
    n = len(v)
    start, stop = _range(frames, n, "frames")
    ref = _range(reference, n, "reference")
    if directions is not None and not isinstance(directions, (list, tuple, np.ndarray)):
        directions = [float(directions)]
    at_list = [float(a) for a in np.atleast_1d(np.asarray(at, dtype=np.float64))]
    pts = _points(bases, "bases")
    line = None if seed_line is None else _points(seed_line, "seed_line")
    if mask is not None:
        mask = np.asarray(mask) != 0
        if mask.size and mask.mean() > 0.5:
            warnings.warn(f"mask covers {100 * mask.mean():.0f} % of the frame: masked pixels are "
                          "the nonzero ones (the face); is it inverted?", stacklevel=2)
    d = v._v.trace(pts, None if directions is None else [float(a) for a in directions],
                   polarity, float(sigma), float(spacing), at_list, float(window),
                   None if min_contrast is None else float(min_contrast),
                   None if roi is None else tuple(int(r) for r in roi),
                   start, stop, None if whisker is None else _whisker(whisker),
                   None if pixel_size is None else float(pixel_size), ref, line,
                   None if max_motion is None else float(max_motion),
                   None if mask is None else np.ascontiguousarray(mask, dtype=np.uint8))
    settings = {"source": v.path, "sigma_px": sigma, "spacing_px": spacing, "at_px": at_list,
                "window_px": window, "polarity": d.get("polarity"), "reference": list(ref)}
    if line is not None:
        settings["seed_line"] = [list(p) for p in line]
        settings["max_motion_px"] = max_motion
    return _from_arrays(d, v.fps, settings)


def _points(points, name: str):
    """(x, y) pairs as floats, or a ValueError naming ``name``."""
    if points is None:
        return []
    try:
        return [(float(x), float(y)) for x, y in points]
    except (TypeError, ValueError):
        raise ValueError(f"invalid {name} = {points!r}: must be a sequence of (x, y) points "
                         "in pixels") from None


def _from_arrays(d, fps, settings) -> "Traced":
    """A Traced from the arrays of the trace schema (the NPZ keys of ``vibrissa trace``)."""
    d = dict(d)
    d.pop("segments", None)
    d.pop("curvature_arc_px", None)
    px = d.pop("pixel_size_m", None)
    return Traced(fps=fps, pixel_size_m=None if px is None else float(np.asarray(px).ravel()[0]),
                  settings=settings, **d)


def torque(traced: Traced, whisker, *, at: Union[float, Tuple[float, float], None] = None,
           pixel_size: Optional[float] = None, reference=0) -> Traced:
    """The base torque EI(s)·(κ − κ_ref) (N·m, Eq. 2) of traced whiskers, at the arc where their
    curvature was measured (``at``: default the trace's), κ_ref the mean curvature over the
    ``reference`` frames (an index or (start, stop) into the traced frames). Returns a copy of
    ``traced`` with ``torque_Nm`` set.

    >>> import os, tempfile, vibrissa
    >>> path = os.path.join(tempfile.mkdtemp(), "pad.tif")
    >>> _ = vibrissa.render_pad({"width": 140, "height": 60, "frames": 2, "whisker": [
    ...     {"base": [10.0, 30.0], "angle_deg": 0.0, "length_px": 110.0}]}, path)
    >>> t = vibrissa.torque(vibrissa.trace(path, [(10, 30)]), "rat-c1", pixel_size=60e-6)
    >>> float(t.torque_Nm[0, 0])                  # the reference frame itself
    0.0"""
    import dataclasses

    px = pixel_size if pixel_size is not None else traced.pixel_size_m
    if px is None:
        raise ValueError("invalid pixel_size = None: the pixel size (m) is needed for a torque")
    at = traced.settings.get("at_px") if at is None else at
    if at is None:
        raise ValueError("invalid at = None: the arc (px) where the curvature was measured")
    a = np.atleast_1d(np.asarray(at, dtype=np.float64))
    arc = float(a[0]) if len(a) == 1 else 0.5 * float(a[0] + a[1])
    nf = traced.curvature_per_px.shape[1]
    ref = _range(reference, nf, "reference")
    c = np.ascontiguousarray(traced.curvature_per_px, dtype=np.float64)
    m, kref = _core.torque_from_curvature(_whisker(whisker), c, arc, float(px), ref)
    return dataclasses.replace(traced, torque_Nm=m, curvature_ref_per_px=kref, pixel_size_m=px,
                               curvature_per_m=c / px)
