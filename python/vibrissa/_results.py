"""Small result types: frozen dataclasses whose array fields can become a pandas DataFrame."""

from __future__ import annotations

import dataclasses
from typing import Any, Dict, Sequence

import numpy as np


def _pandas():
    try:
        import pandas
    except ImportError as e:  # pragma: no cover - pandas is an optional dependency
        raise ImportError(
            "to_pandas() needs pandas: pip install 'vibrissa[pandas]' (or pip install pandas)"
        ) from e
    return pandas


class Table:
    """A result with per-sample columns (``_columns``) that turn into a DataFrame."""

    _columns: Sequence[str] = ()

    def columns(self) -> Dict[str, np.ndarray]:
        """The per-sample columns, named as in the CLI's CSV files, as numpy arrays."""
        return {name: getattr(self, name) for name in self._columns}

    def to_pandas(self):
        """The per-sample columns as a ``pandas.DataFrame`` (columns named as in the CLI's CSV)."""
        return _pandas().DataFrame(self.columns())


def from_dict(cls, d: Dict[str, Any], **extra):
    """An instance of the dataclass ``cls`` from the fields of ``d`` that it declares."""
    names = {f.name for f in dataclasses.fields(cls)}
    kwargs = {k: v for k, v in d.items() if k in names}
    kwargs.update(extra)
    return cls(**kwargs)
