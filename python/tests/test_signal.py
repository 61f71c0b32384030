"""vibrissa.signal against scipy.signal on the same inputs."""

import numpy as np
import pytest
from scipy import signal as ss

from vibrissa import signal


@pytest.mark.parametrize("order, wn, btype, fs", [
    (1, [80, 1000], "bandpass", 25000), (4, [80, 1000], "bandpass", 50000),
    (3, 200, "lowpass", 10000), (2, 0.3, "highpass", None), (5, [0.1, 0.4], "bandpass", None),
])
def test_butter_is_scipys(order, wn, btype, fs):
    ours = signal.butter(order, wn, btype, fs=fs)
    ref = ss.butter(order, wn, btype, output="sos", fs=fs)
    assert ours.shape == ref.shape
    np.testing.assert_allclose(ours, ref, rtol=1e-12, atol=1e-15)


def test_the_papers_filter_coefficients():
    # CRATES.md's reference: butter(1, [80, 1000], 'band', fs=25000).
    sos = signal.butter(1, [80, 1000], "band", fs=25000)
    np.testing.assert_allclose(sos[0, :3], [0.1040457793877401, 0, -0.1040457793877401], atol=1e-15)
    np.testing.assert_allclose(sos[0, 3:], [1, -1.7873626087261565, 0.7919084412245201], atol=1e-15)


def test_filtering_is_scipys():
    rng = np.random.default_rng(7)
    x = rng.standard_normal(5000) + np.sin(np.arange(5000) * 0.01)
    sos = ss.butter(3, [80, 1000], "bandpass", output="sos", fs=25000)
    np.testing.assert_allclose(signal.sosfilt(sos, x), ss.sosfilt(sos, x), rtol=1e-10, atol=1e-12)
    np.testing.assert_allclose(signal.sosfiltfilt(sos, x), ss.sosfiltfilt(sos, x), rtol=1e-9,
                               atol=1e-11)
    # A strided view is read as the values it shows.
    np.testing.assert_allclose(signal.sosfilt(sos, x[::2]), ss.sosfilt(sos, x[::2]), atol=1e-12)


def test_spectra_are_scipys_with_a_hann_window():
    rng = np.random.default_rng(3)
    x = np.sin(2 * np.pi * 150 * np.arange(4096) / 5000) + 0.1 * rng.standard_normal(4096)
    f, p = signal.welch(x, fs=5000, nperseg=512)
    fr, pr = ss.welch(x, fs=5000, window="hann", nperseg=512)
    np.testing.assert_allclose(f, fr)
    np.testing.assert_allclose(p, pr, rtol=1e-10, atol=1e-18)
    f, t, sxx = signal.spectrogram(x, fs=5000, nperseg=256, nfft=512)
    fr, tr, sr = ss.spectrogram(x, fs=5000, window="hann", nperseg=256, nfft=512)
    np.testing.assert_allclose(f, fr)
    np.testing.assert_allclose(t, tr)
    np.testing.assert_allclose(sxx, sr, rtol=1e-10, atol=1e-18)


def test_bad_arguments_name_themselves():
    with pytest.raises(ValueError, match="order"):
        signal.butter(0, 100, "lowpass", fs=1000)
    with pytest.raises(ValueError, match="cut-off"):
        signal.butter(1, 600, "lowpass", fs=1000)
    with pytest.raises(ValueError, match="btype"):
        signal.butter(1, 100, "notch", fs=1000)
    with pytest.raises(ValueError, match="sos"):
        signal.sosfilt(np.ones((1, 5)), np.ones(10))
    with pytest.raises(ValueError, match="a0"):
        signal.sosfilt([[1, 0, 0, 2, 0, 0]], np.ones(10))
    with pytest.raises(ValueError, match="noverlap"):
        signal.welch(np.ones(100), fs=1, nperseg=10, noverlap=10)
