"""Synthetic recordings of a whisker pad as the paper's camera records them (§2.1.2: 8-bit frames
with blur, photon and read noise), with their true centre lines — ``vibrissa render --pad``."""

from __future__ import annotations

import json
import os
from typing import Any, Dict, Optional, Union

from . import _core
from .experiments import _plain
from .video import Traced, _from_arrays

__all__ = ["render_pad"]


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
