"""Filters and spectra in scipy.signal's idiom (§3.4, Fig. 8C–D), computed by the Rust library.

``butter`` designs a digital Butterworth filter as second-order sections (scipy's ``sos`` layout,
shape (n_sections, 6), rows ``[b0, b1, b2, a0, a1, a2]``); ``sosfilt`` filters causally from rest
(the paper's detector: a mechanoreceptor cannot look ahead), ``sosfiltfilt`` forward and backward;
``welch`` and ``spectrogram`` use a periodic Hann window. The results equal scipy.signal's on the
same arguments to rounding (the test suite checks it).

>>> import numpy as np
>>> from vibrissa import signal
>>> sos = signal.butter(1, [80, 1000], "bandpass", fs=25000)   # the paper's band-pass
>>> sos.shape
(1, 6)
>>> y = signal.sosfilt(sos, np.ones(1000))
>>> bool(abs(y[-1]) < 0.01)     # a band-pass rejects a constant
True
"""

from __future__ import annotations

from typing import Optional, Sequence, Tuple, Union

import numpy as np

from . import _core

__all__ = ["butter", "sosfilt", "sosfiltfilt", "welch", "spectrogram"]

_BTYPES = {"low": "lowpass", "lowpass": "lowpass", "high": "highpass", "highpass": "highpass",
           "band": "bandpass", "bandpass": "bandpass", "bp": "bandpass", "lp": "lowpass",
           "hp": "highpass"}


def _vector(x, name: str) -> np.ndarray:
    a = np.asarray(x, dtype=np.float64)
    if a.ndim != 1:
        raise ValueError(f"invalid {name}: a 1-D array is expected, got shape {a.shape}")
    return np.ascontiguousarray(a)


def butter(N: int, Wn: Union[float, Sequence[float]], btype: str = "low", *,
           fs: Optional[float] = None, output: str = "sos") -> np.ndarray:
    """Digital Butterworth filter of order ``N`` as second-order sections:
    ``scipy.signal.butter(N, Wn, btype, output='sos', fs=fs)``.

    ``Wn`` is the cut-off (Hz, with ``fs``) or the pair [low, high] for ``btype="bandpass"``;
    without ``fs`` frequencies are normalized, 1 being the Nyquist frequency (scipy's convention).
    Only ``output="sos"`` is offered: the (b, a) form loses accuracy at high orders.

    >>> from vibrissa import signal
    >>> signal.butter(1, [80, 1000], "bandpass", fs=25000).round(6).tolist()   # §3.4's filter
    [[0.104046, 0.0, -0.104046, 1.0, -1.787363, 0.791908]]
    """
    if output != "sos":
        raise ValueError(f"invalid output = {output!r}: only 'sos' is offered")
    if btype not in _BTYPES:
        raise ValueError(f"invalid btype = {btype!r}: must be 'lowpass', 'highpass' or 'bandpass'")
    cut = [float(w) for w in np.atleast_1d(np.asarray(Wn, dtype=np.float64))]
    return _core.butter(int(N), cut, _BTYPES[btype], 2.0 if fs is None else float(fs))


def _sos(sos) -> np.ndarray:
    a = np.ascontiguousarray(np.asarray(sos, dtype=np.float64))
    if a.ndim != 2 or a.shape[1] != 6:
        raise ValueError(f"invalid sos: shape (n_sections, 6) expected, got {a.shape}")
    return a


def sosfilt(sos, x) -> np.ndarray:
    """``scipy.signal.sosfilt(sos, x)``: causal filtering from rest (zero initial state).

    >>> import numpy as np
    >>> from vibrissa import signal
    >>> y = signal.sosfilt(signal.butter(2, 100, "lowpass", fs=1000), np.ones(200))
    >>> round(float(y[-1]), 6)     # a low-pass passes a constant
    1.0
    """
    return _core.sosfilt(_sos(sos), _vector(x, "x"))


def sosfiltfilt(sos, x) -> np.ndarray:
    """``scipy.signal.sosfiltfilt(sos, x)`` with scipy's default odd padding: zero phase.

    >>> import numpy as np
    >>> from vibrissa import signal
    >>> x = np.sin(2 * np.pi * 5 * np.arange(1000) / 1000)
    >>> y = signal.sosfiltfilt(signal.butter(2, 50, "lowpass", fs=1000), x)
    >>> int(np.argmax(y[:300])) == int(np.argmax(x[:300]))      # no delay
    True
    """
    return _core.sosfiltfilt(_sos(sos), _vector(x, "x"))


def welch(x, fs: float = 1.0, nperseg: int = 256, noverlap: Optional[int] = None,
          nfft: Optional[int] = None) -> Tuple[np.ndarray, np.ndarray]:
    """Welch's power spectral density: ``scipy.signal.welch(x, fs, window='hann', nperseg=…,
    noverlap=…, nfft=…)`` (constant detrend, one-sided, density). Returns (f, Pxx).

    >>> import numpy as np
    >>> from vibrissa import signal
    >>> f, p = signal.welch(np.sin(2 * np.pi * 50 * np.arange(4096) / 1000), fs=1000, nperseg=256)
    >>> float(f[np.argmax(p)])
    50.78125"""
    return _core.welch(_vector(x, "x"), float(fs), int(nperseg),
                       None if noverlap is None else int(noverlap),
                       None if nfft is None else int(nfft))


def spectrogram(x, fs: float = 1.0, nperseg: int = 256, noverlap: Optional[int] = None,
                nfft: Optional[int] = None) -> Tuple[np.ndarray, np.ndarray, np.ndarray]:
    """``scipy.signal.spectrogram(x, fs, window='hann', nperseg=…, noverlap=…, nfft=…)``
    (default noverlap = nperseg // 8, density). Returns (f, t, Sxx), Sxx of shape (len f, len t).
    Note: scipy's own default window is Tukey(0.25); pass ``window='hann'`` to scipy to compare.

    >>> import numpy as np
    >>> from vibrissa import signal
    >>> f, t, sxx = signal.spectrogram(np.random.default_rng(0).standard_normal(2048), fs=1000,
    ...                                nperseg=128)
    >>> sxx.shape == (len(f), len(t)), len(f)
    (True, 65)"""
    return _core.spectrogram(_vector(x, "x"), float(fs), int(nperseg),
                             None if noverlap is None else int(noverlap),
                             None if nfft is None else int(nfft))
