"""Readers of the field's trackers' outputs, so that their users get curvature, torque and contact
detection from vibrissa without re-tracking (docs/trackers.md). Each returns a
:class:`vibrissa.Traced`, the arrays ``vibrissa trace`` gives for a video, so that
:func:`vibrissa.torque`, :func:`vibrissa.detect` and :func:`vibrissa.nwb.write` follow as usual.

- :func:`read_whisk`: Janelia whisk's binary ``.whiskers`` (``bwhiskbin1``) and, optionally, its
  ``.measurements`` (``measv3``). whisk's segments carry no identity until its ``classify`` step:
  name each whisker by a base point (the segment whose end is nearest, within ``max_distance``),
  or by whisk's label with a classified measurements file.
- :func:`read_dlc`: DeepLabCut's per-node CSV table (the 3-row header, or the 4-row multi-animal
  one); each whisker is a chain of nodes, base first (names, or a prefix such as ``"w1_"`` whose
  numbered nodes are taken in order). Nodes under ``min_likelihood`` are dropped. DeepLabCut's HDF5
  tables (``.h5``, pandas' HDFStore as DeepLabCut writes them) are read with pandas and PyTables
  (``pip install pandas tables``) and handed over in the CSV layout DeepLabCut itself writes.

Frames are the files' own frame numbers; times need ``fps`` (the files record none), metres need
``pixel_size``.
"""

from __future__ import annotations

import os
from typing import Optional, Sequence, Tuple, Union

import numpy as np

from . import _core
from .mechanics import _whisker
from .video import Traced, _from_arrays

__all__ = ["read_whisk", "read_dlc"]


class _hdf_as_csv:
    """A DeepLabCut HDF5 table written, for the reader, as the CSV DeepLabCut writes of it."""

    def __init__(self, path):
        self.path = os.fspath(path)
        self.tmp = None

    def __enter__(self):
        import tempfile

        try:
            import pandas
        except ImportError as e:  # pragma: no cover - optional dependency
            raise ImportError("reading DeepLabCut .h5 tables needs pandas and PyTables: "
                              "pip install pandas tables") from e
        df = pandas.read_hdf(self.path)
        names = list(df.columns.names)
        if names not in (["scorer", "bodyparts", "coords"],
                         ["scorer", "individuals", "bodyparts", "coords"]):
            raise ValueError(f"{self.path}: not a DeepLabCut table (column levels {names}, "
                             "expected scorer[, individuals], bodyparts, coords)")
        df = df.copy()
        df.index.name = None
        fd, self.tmp = tempfile.mkstemp(suffix=".csv")
        os.close(fd)
        df.to_csv(self.tmp)
        return self.tmp

    def __exit__(self, *exc):
        if self.tmp and os.path.exists(self.tmp):
            os.remove(self.tmp)
        return False


def _at(at) -> list:
    return [float(a) for a in np.atleast_1d(np.asarray(at, dtype=np.float64))]


def _reference(reference) -> Optional[Tuple[int, int]]:
    if reference is None:
        return None
    if isinstance(reference, (int, np.integer)):
        return (int(reference), int(reference) + 1)
    a, b = reference
    return (int(a), int(b))


def read_whisk(whiskers: Union[str, os.PathLike], measurements: Union[str, os.PathLike, None] = None,
               *, bases: Optional[Sequence[Tuple[float, float]]] = None,
               labels: Optional[Sequence[int]] = None, max_distance: float = 10.0,
               spacing: float = 1.0, at=(5.0, 55.0), window: float = 20.0,
               interpolation: str = "linear", fps: Optional[float] = None,
               pixel_size: Optional[float] = None, whisker=None, reference=None) -> Traced:
    """Whiskers of a whisk ``.whiskers`` file measured in every frame, as ``vibrissa trace
    --from-whisk``: named by ``bases`` [(x, y), …] or by whisk ``labels`` (with a classified
    ``measurements`` file), each assigned segment oriented from its base end and measured (points
    every ``spacing`` px, base angle, curvature at or over ``at``; ``interpolation`` ``"linear"``
    between whisk's points or ``"spline"``). A whisker without a segment in a frame is NaN there.
    With ``whisker`` and ``pixel_size`` the torque EI(s)·(κ − κ_ref), κ_ref over the file frames
    ``reference`` (a frame or (start, stop); default the first frame).

    A whisk file of one frame and one straight segment, written here byte by byte:

    >>> import os, struct, tempfile, vibrissa
    >>> path = os.path.join(tempfile.mkdtemp(), "one.whiskers")
    >>> xs = [float(i) for i in range(40)]
    >>> body = struct.pack("<3i", 0, 0, 40) + struct.pack("<40f", *xs) + struct.pack("<40f", *[20.0] * 40)
    >>> body += struct.pack("<40f", *[1.0] * 40) + struct.pack("<40f", *[100.0] * 40)
    >>> with open(path, "wb") as f:
    ...     _ = f.write(b"bwhiskbin1\\0\\0" + body + struct.pack("<i", 1))
    >>> t = vibrissa.read_whisk(path, bases=[(0, 20)])
    >>> float(t.length_px[0, 0]), round(float(t.angle_deg[0, 0]), 9)
    (39.0, 0.0)"""
    d = _core.read_whisk(os.fspath(whiskers),
                         None if measurements is None else os.fspath(measurements),
                         [(float(x), float(y)) for x, y in (bases or [])], float(max_distance),
                         [int(l) for l in (labels or [])], float(spacing), _at(at), float(window),
                         interpolation, None if fps is None else float(fps),
                         None if pixel_size is None else float(pixel_size),
                         None if whisker is None else _whisker(whisker), _reference(reference))
    settings = {"source": os.fspath(whiskers), "tracker": "whisk", "spacing_px": spacing,
                "at_px": _at(at), "window_px": window, "interpolation": interpolation,
                "segments": int(d["segments"])}
    return _from_arrays(d, fps, settings)


def read_dlc(table: Union[str, os.PathLike], nodes: Sequence[str], *,
             individual: Optional[str] = None, min_likelihood: float = 0.6,
             spacing: float = 1.0, at=(5.0, 55.0), window: float = 20.0,
             interpolation: str = "spline", fps: Optional[float] = None,
             pixel_size: Optional[float] = None, whisker=None, reference=None) -> Traced:
    """Whiskers of a DeepLabCut CSV table, one chain of ``nodes`` per whisker (a string of names
    ``"a,b,c"`` base first, or a prefix ``"w1_"``), as ``vibrissa trace --from-dlc``: nodes under
    ``min_likelihood`` dropped, the rest joined by a cubic spline (``interpolation="spline"``,
    the default: DeepLabCut's nodes are sparse) and measured as a traced curve.

    >>> import os, tempfile, vibrissa
    >>> path = os.path.join(tempfile.mkdtemp(), "dlc.csv")
    >>> rows = ["scorer" + ",net" * 9, "bodyparts" + "".join(f",w{i},w{i},w{i}" for i in range(3)),
    ...         "coords" + ",x,y,likelihood" * 3, "0,10,50,0.99,30,50,0.99,50,50,0.99"]
    >>> _ = open(path, "w").write("\\n".join(rows) + "\\n")
    >>> t = vibrissa.read_dlc(path, "w0,w1,w2", at=10.0, window=10.0)
    >>> float(t.length_px[0, 0]), float(t.angle_deg[0, 0])
    (40.0, 0.0)"""
    if isinstance(nodes, str):
        nodes = [nodes]
    if os.fspath(table).lower().endswith((".h5", ".hdf5")):
        with _hdf_as_csv(table) as csv_path:
            return read_dlc(csv_path, nodes, individual=individual, min_likelihood=min_likelihood,
                            spacing=spacing, at=at, window=window, interpolation=interpolation,
                            fps=fps, pixel_size=pixel_size, whisker=whisker, reference=reference)
    d = _core.read_dlc(os.fspath(table), [str(n) for n in nodes], individual,
                       float(min_likelihood), float(spacing), _at(at), float(window), interpolation,
                       None if fps is None else float(fps),
                       None if pixel_size is None else float(pixel_size),
                       None if whisker is None else _whisker(whisker), _reference(reference))
    settings = {"source": os.fspath(table), "tracker": "deeplabcut", "nodes": list(nodes),
                "min_likelihood": min_likelihood, "spacing_px": spacing, "at_px": _at(at),
                "window_px": window, "interpolation": interpolation}
    return _from_arrays(d, fps, settings)
