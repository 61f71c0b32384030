"""The paper's model-side figures and numbers, regenerated from the built-in presets into a report
folder — ``vibrissa reproduce``: figures (PNG and SVG) with their data (CSV), ``index.html``,
``report.md`` and ``summary.json``, the paper's values beside ours."""

from __future__ import annotations

import json
import os
from dataclasses import dataclass, field
from typing import Any, Dict, List, Optional, Sequence, Union

from . import _core

__all__ = ["Report", "reproduce", "FIGURES"]

#: The figure names ``only`` takes, in the paper's order, then ``validity`` (beyond the paper: where
#: the linear model holds, against the large-deflection elastica).
FIGURES = ("table2", "fig4d", "fig5e", "fig6ab", "fig6cd", "fig7", "fig8", "fig9", "fig10",
           "validity")


@dataclass(frozen=True)
class Report:
    """A written report: ``summary`` (what summary.json holds), ``index`` (index.html's path) and
    every file written."""

    summary: Dict[str, Any]
    index: str
    files: List[str] = field(repr=False)


def reproduce(out_dir: Union[str, os.PathLike] = "report", *, only: Optional[Sequence[str]] = None,
              quick: bool = False) -> Report:
    """Regenerates the paper's figures (all, or the names in ``only``: table2, fig4d, fig5e,
    fig6ab, fig6cd, fig7, fig8, fig9, fig10, validity, fig10-exact) into ``out_dir``; ``quick``
    uses coarse sweeps and fewer modes (the report says so). The same files, byte for byte, as ``vibrissa reproduce``.

    >>> import tempfile, vibrissa
    >>> r = vibrissa.reproduce(tempfile.mkdtemp(), only=["table2"], quick=True)
    >>> r.index.endswith("index.html"), any(f.endswith(".csv") for f in r.files)
    (True, True)
    """
    if isinstance(only, str):
        only = [s for s in only.split(",") if s.strip()]
    text, index, files = _core.reproduce(os.fspath(out_dir),
                                         None if only is None else [str(s) for s in only],
                                         bool(quick))
    return Report(summary=json.loads(text), index=index, files=files)
