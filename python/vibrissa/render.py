"""Synthetic recordings as the paper's camera records them (§2.1.2: 8-bit frames with blur,
photon and read noise): one whisker drawn from profiles or from the fixed-whisker experiment, with
its true base curvature and torque (``vibrissa render``), and whisker pads with their true centre
lines (``vibrissa render --pad``)."""

from __future__ import annotations

import json
import os
from dataclasses import dataclass, field
from typing import Any, Dict, Mapping, Optional, Tuple, Union

import numpy as np

from . import _core
from ._core import Whisker
from ._results import Table
from .experiments import _plain
from .video import Traced, _from_arrays

__all__ = ["Rendered", "render", "render_pad"]


@dataclass(frozen=True)
class Rendered(Table):
    """A rendered recording: ``header`` is the file to open (the ``.cihx`` of an MRAW pair), the
    frame's size and the whisker's base (pixels); for an experiment, the truth per frame that
    tracking the recording should give back (``vibrissa render --truth``)."""

    header: str
    frames: int
    width: int
    height: int
    base: Tuple[float, float]
    fps: float
    time_s: np.ndarray = field(repr=False)
    curvature_per_m: Optional[np.ndarray] = field(default=None, repr=False)
    torque_Nm: Optional[np.ndarray] = field(default=None, repr=False)

    def columns(self) -> Dict[str, np.ndarray]:
        """The truth's columns (``time_s``, ``curvature_per_m``, ``torque_Nm``), as in the CSV
        of ``vibrissa render --truth``; only ``time_s`` for drawn profiles."""
        out = {"time_s": self.time_s}
        if self.curvature_per_m is not None:
            out["curvature_per_m"] = self.curvature_per_m
            out["torque_Nm"] = self.torque_Nm
        return out


def _profiles_of(profiles: Any) -> Tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(s, time_s, U_m) of a :class:`Simulation` with profiles, a mapping with those keys (the
    NPZ of ``vibrissa simulate --profiles``, as ``np.load`` gives it) or an NPZ path."""
    if isinstance(profiles, (str, os.PathLike)):
        with np.load(os.fspath(profiles)) as z:
            return _profiles_of({k: z[k] for k in ("s", "time_s", "U_m") if k in z})
    if isinstance(profiles, Mapping):
        missing = [k for k in ("s", "time_s", "U_m") if k not in profiles]
        if missing:
            raise ValueError(f"invalid profiles: missing {', '.join(missing)}; must have s, "
                             "time_s and U_m (time_s x s)")
        s, t, u = profiles["s"], profiles["time_s"], profiles["U_m"]
    elif getattr(profiles, "profile_U_m", None) is not None:
        s, t, u = profiles.profile_s, profiles.profile_time_s, profiles.profile_U_m
    else:
        raise ValueError("invalid profiles: must be a Simulation with profiles, a mapping of s, "
                         "time_s and U_m, or an NPZ path")
    s = np.ascontiguousarray(s, dtype=np.float64)
    t = np.ascontiguousarray(t, dtype=np.float64)
    u = np.ascontiguousarray(u, dtype=np.float64)
    if s.ndim != 1 or t.ndim != 1 or u.shape != (t.size, s.size):
        raise ValueError(f"invalid profiles: U_m has shape {u.shape}, must be time_s x s = "
                         f"({t.size}, {s.size}) with 1-d s and time_s")
    return s, t, u


def render(whisker: Whisker, out: Union[str, os.PathLike], *, contact: Optional[float] = None,
           velocity: Optional[float] = None, motion: str = "shock", profiles: Any = None,
           modes: int = 40, duration: float = 4e-3, before: int = 5, offset: float = 0.0,
           fps: Optional[float] = None, pixel_size: float = 60e-6,
           size: Optional[Tuple[int, int]] = None, base: Optional[Tuple[float, float]] = None,
           direction: str = "+x", blur: float = 1.0, bit_depth: int = 8,
           polarity: str = "bright", background_level: Optional[float] = None,
           whisker_level: Optional[float] = None, full_well: float = 10_000.0,
           read_noise: float = 1.0, seed: int = 0, oversample: int = 4) -> Rendered:
    """Renders one whisker into the video file ``out`` (format by extension: ``.tif``, ``.cihx``
    or ``.cih`` (MRAW), ``.seq``, ``.avi``/``.mkv``/``.mov`` through FFmpeg), as
    ``vibrissa render`` does: the fixed-whisker experiment of §2.1.2 at ``contact`` ε and
    ``velocity`` V (m/s) — ``motion="shock"``, the modal response of Eq. 6–7 with ``modes``
    modes, or ``"quasi-static"``, the push U = V·t·Φ(s) of Table 2 — recorded from ``before``
    frames before the contact for ``duration`` s at ``fps`` (default 25 kHz), the contact
    ``offset`` of a frame after a frame; or given ``profiles`` (a :class:`Simulation` run with
    profiles, a mapping or NPZ with ``s``, ``time_s``, ``U_m``; ``fps`` defaults to 1/spacing of
    ``time_s``). The frame fits the whisker unless ``size`` = (W, H) is given (``base`` = (x, y),
    default 10 px in from the edge); the tip points along ``direction`` (``+x``, ``-x``, ``+y``,
    ``-y``). The camera is the paper's unless told otherwise (60 µm per pixel, 8 bits, a 1-px
    blur, shot and read noise, a bright whisker on a dark field).

    Returns a :class:`Rendered` with, for an experiment, the true base curvature (1/m) and
    torque (N·m) per frame.

    >>> import os, tempfile, vibrissa
    >>> w = vibrissa.Whisker.preset("rat-c1")
    >>> d = tempfile.mkdtemp()
    >>> r = vibrissa.render(w, os.path.join(d, "push.tif"), contact=0.4, velocity=0.5,
    ...                     motion="quasi-static", duration=1e-3, fps=10_000)
    >>> r.frames, r.width, r.height, float(r.time_s[5])  # 5 before, 10 after, the contact; 0.6 L
    (16, 509, 40, 0.0)
    >>> rate = vibrissa.statics(w, contact=0.4).torque_rate  # Table 2, N*m per m of push
    >>> bool(abs(r.torque_Nm[-1] - 0.5 * r.time_s[-1] * rate) < 1e-12 * r.torque_Nm[-1])
    True
    """
    if not isinstance(whisker, Whisker):
        raise ValueError(f"invalid whisker = {whisker!r}: must be a vibrissa.Whisker")
    s = t = u = None
    if profiles is not None:
        if contact is not None or velocity is not None:
            raise ValueError("invalid profiles: give profiles or contact and velocity, not both")
        s, t, u = _profiles_of(profiles)
    opt = lambda v: None if v is None else float(v)  # noqa: E731
    d = _core.render(whisker, os.fspath(out), s, t, u, opt(contact), opt(velocity), motion,
                     int(modes), float(duration), int(before), float(offset), opt(fps),
                     float(pixel_size), None if size is None else (int(size[0]), int(size[1])),
                     None if base is None else (float(base[0]), float(base[1])), direction,
                     float(blur), int(bit_depth), polarity, opt(background_level),
                     opt(whisker_level), float(full_well), float(read_noise), int(seed),
                     int(oversample))
    return Rendered(header=d["header"], frames=int(d["frames"]), width=int(d["width"]),
                    height=int(d["height"]), base=tuple(d["base"]), fps=float(d["fps"]),
                    time_s=d["time_s"], curvature_per_m=d.get("curvature_per_m"),
                    torque_Nm=d.get("torque_Nm"))


def render_pad(scene: Union[str, os.PathLike, Dict[str, Any]], out: Union[str, os.PathLike], *,
               polarity: str = "bright", fps: float = 500.0, pixel_size: float = 60e-6,
               bit_depth: int = 8, blur: float = 1.0, full_well: float = 10_000.0,
               read_noise: float = 1.0, seed: int = 0, oversample: int = 4,
               background_level: Optional[float] = None,
               whisker_level: Optional[float] = None) -> Traced:
    """Renders a pad scene (a TOML file, or a dict of its keys: ``width``, ``height``,
    ``frames``, ``gradient``, ``vignette``, ``face``, ``whisker`` = [{``base``, ``angle_deg``,
    ``length_px``, ``curvature_per_px``, ``half_width_px``, ``amplitude_deg``,
    ``frequency_hz``, …}], docs/video.md) into the video file ``out`` (format by extension:
    ``.tif``, ``.cihx`` (MRAW), ``.seq``, ``.avi``/``.mkv``/``.mov`` through FFmpeg), with the
    camera of the paper unless told otherwise. Returns the true centre lines as a
    :class:`Traced` (curvature: the mean over 5..55 px from the base, as :func:`trace` measures).

    >>> import os, tempfile, vibrissa
    >>> d = tempfile.mkdtemp()
    >>> scene = {"width": 120, "height": 60, "frames": 2,
    ...          "whisker": [{"base": [10.0, 30.0], "angle_deg": 5.0, "length_px": 100.0,
    ...                       "curvature_per_px": 0.002}]}
    >>> truth = vibrissa.render_pad(scene, os.path.join(d, "pad.tif"))
    >>> truth.angle_deg.shape, round(float(truth.angle_deg[0, 0]), 6)
    ((1, 2), 5.0)
    """
    if isinstance(scene, dict):
        d = _core.render_pad(os.fspath(out), None, json.dumps(_plain(scene)), polarity, float(fps),
                             float(pixel_size), int(bit_depth), float(blur), float(full_well),
                             float(read_noise), int(seed), int(oversample),
                             None if background_level is None else float(background_level),
                             None if whisker_level is None else float(whisker_level))
    else:
        d = _core.render_pad(os.fspath(out), os.fspath(scene), None, polarity, float(fps),
                             float(pixel_size), int(bit_depth), float(blur), float(full_well),
                             float(read_noise), int(seed), int(oversample),
                             None if background_level is None else float(background_level),
                             None if whisker_level is None else float(whisker_level))
    header = d.pop("header")
    return _from_arrays(d, float(fps), {"source": "render_pad", "video": header,
                                        "polarity": polarity})
