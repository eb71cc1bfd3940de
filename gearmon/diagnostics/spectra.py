"""Spectra of vibration signals: amplitude spectrum, PSD, spectrogram, zoom and peak finding.

Amplitude scaling (one-sided, amplitude-correct)
-------------------------------------------------
With a window w of N samples, ``X_k = sum_n w_n x_n exp(-2 pi i k n / N_fft)`` and

    amplitude_k = c_k |X_k| / sum_n w_n,    c_k = 2 except c = 1 at 0 Hz and at fs / 2,

so a sine ``A sin(2 pi f t + phi)`` whose frequency falls on a bin reads exactly ``A``, whatever
the window (dividing by sum w is the coherent-gain correction, sum w / N being the window's
coherent gain). Between bins the reading drops by the window's scalloping loss (up to 15 % for
Hann, 0.11 % for the flat-top window): use ``window="flattop"`` to read amplitudes directly, or
:func:`find_peaks`, which corrects it. Noise is not amplitude-correct in this scaling: use
:func:`psd` for broadband levels.

Peak interpolation
------------------
:func:`find_peaks` fits a parabola through the log amplitude of the three bins around each
local maximum (Gaussian interpolation, Grandke 1983), which gives the fractional bin offset
delta; the amplitude is then the bin value divided by the window's own normalised response at
delta, ``|sum w_n exp(-2 pi i delta n / N)| / sum w_n``, computed from the window itself.
Measured bias for a pure sine (1 s, fs 1 kHz, 100 Hz, 21 offsets across one bin; the error
includes leakage from the negative-frequency image): Hann frequency within 0.016 bin and
amplitude within 0.7 %; Blackman-Harris 0.003 bin and 0.08 %; flat-top 0.14 bin (its main lobe
is flat on purpose) and 0.07 %. Use Blackman-Harris or flat-top when amplitudes matter.

References
----------
Harris, F. J. (1978). On the use of windows for harmonic analysis with the discrete Fourier
transform. Proc. IEEE 66(1), 51-83. doi:10.1109/PROC.1978.10837
Heinzel, G., Rudiger, A. & Schilling, R. (2002). Spectrum and spectral density estimation by
the DFT, including a comprehensive list of window functions. Max-Planck-Institut report.
Grandke, T. (1983). Interpolation algorithms for discrete Fourier transforms of weighted
signals. IEEE Trans. Instrum. Meas. 32(2), 350-355. doi:10.1109/TIM.1983.4315077
Welch, P. D. (1967). The use of fast Fourier transform for the estimation of power spectra.
IEEE Trans. Audio Electroacoust. 15(2), 70-73. doi:10.1109/TAU.1967.1161901
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from gearmon.diagnostics.io import check_band, check_duration
from gearmon.errors import SignalError, check_choice, check_positive

__all__ = [
    "WINDOWS",
    "Peaks",
    "PowerSpectrum",
    "Spectrogram",
    "Spectrum",
    "amplitude_spectrum",
    "find_peaks",
    "peak_near",
    "psd",
    "spectrogram",
    "zoom",
]

#: windows accepted by name (scipy.signal.get_window names; "boxcar" is rectangular)
WINDOWS = ("hann", "hamming", "blackman", "blackmanharris", "flattop", "boxcar")


def _window(name: str, n: int) -> np.ndarray:
    check_choice("window", name, WINDOWS, error=SignalError)
    from scipy.signal import get_window

    return get_window(name, n, fftbins=True)


def _prepare(x, fs: float, axis: int) -> tuple[np.ndarray, float]:
    fs = check_positive("fs [Hz]", fs, error=SignalError)
    a = np.moveaxis(np.asarray(x, dtype=np.float64), axis, -1)
    if a.ndim == 0 or a.shape[-1] < 2:
        raise SignalError(
            f"signal needs at least 2 samples along axis {axis}, got shape {np.shape(x)}"
        )
    if not np.all(np.isfinite(a)):
        raise SignalError("signal contains NaN or inf")
    return a, fs


@dataclass(frozen=True)
class Spectrum:
    """One-sided amplitude spectrum.

    Attributes
    ----------
    frequency : numpy.ndarray [shape=(m,)]
        Bin frequencies [Hz].
    amplitude : numpy.ndarray [shape=(..., m)]
        Amplitude [signal units]: a sine of amplitude A on a bin reads A.
    window : str
        Window name.
    fs : float
        Sampling rate [Hz].
    n_samples : int
        Samples analysed (window length).
    nfft : int
        FFT length (>= n_samples with zero padding).
    window_values : numpy.ndarray
        The window itself (used by :func:`find_peaks` for its amplitude correction).
    """

    frequency: np.ndarray
    amplitude: np.ndarray
    window: str
    fs: float
    n_samples: int
    nfft: int
    window_values: np.ndarray

    @property
    def resolution_hz(self) -> float:
        """Bin spacing [Hz]: fs / nfft, or the grid step of a zoomed spectrum."""
        if self.frequency.size > 1:
            return float(self.frequency[1] - self.frequency[0])
        return self.fs / self.nfft

    def between(self, low: float, high: float) -> Spectrum:
        """The bins with low <= f <= high [Hz] (no new resolution; see :func:`zoom`)."""
        sel = (self.frequency >= low) & (self.frequency <= high)
        return Spectrum(
            self.frequency[sel],
            self.amplitude[..., sel],
            self.window,
            self.fs,
            self.n_samples,
            self.nfft,
            self.window_values,
        )

    def to_frame(self):
        """A pandas DataFrame with columns ``frequency_hz`` and ``amplitude`` (1-D spectra)."""
        import pandas as pd

        return pd.DataFrame({"frequency_hz": self.frequency, "amplitude": self.amplitude})


def amplitude_spectrum(
    x: np.ndarray,
    fs: float,
    *,
    window: str = "hann",
    nfft: int | None = None,
    resolution_hz: float | None = None,
    axis: int = -1,
) -> Spectrum:
    """One-sided, amplitude-correct spectrum of ``x`` (see the module docstring for the scaling).

    Parameters
    ----------
    x : array_like [shape=(..., n)]
        Signal [any unit], finite.
    fs : float
        Sampling rate [Hz].
    window : str
        One of :data:`WINDOWS`.
    nfft : int, optional
        FFT length >= n (zero padding interpolates the spectrum, no new resolution).
    resolution_hz : float, optional
        Required frequency resolution [Hz]: the signal must last at least 1 / resolution_hz.
    axis : int
        Time axis.

    Returns
    -------
    Spectrum

    References
    ----------
    Heinzel, Rudiger & Schilling (2002); Harris (1978), Proc. IEEE 66(1), 51-83.

    Examples
    --------
    >>> t = np.arange(1000) / 1000.0
    >>> s = amplitude_spectrum(3.0 * np.sin(2 * np.pi * 50 * t), 1000.0)
    >>> float(s.frequency[s.amplitude.argmax()]), round(float(s.amplitude.max()), 9)
    (50.0, 3.0)
    """
    a, fs = _prepare(x, fs, axis)
    n = a.shape[-1]
    if resolution_hz is not None:
        res = check_positive("resolution [Hz]", resolution_hz, error=SignalError)
        check_duration(n / fs, 1.0 / res, what=f"the requested resolution of {res:g} Hz")
    nfft = n if nfft is None else int(nfft)
    if nfft < n:
        raise SignalError(f"nfft must be >= the number of samples {n}, got {nfft}")
    w = _window(window, n)
    spec = np.abs(np.fft.rfft(a * w, n=nfft, axis=-1)) / w.sum()
    spec[..., 1:] *= 2.0
    if nfft % 2 == 0:
        spec[..., -1] /= 2.0
    return Spectrum(np.fft.rfftfreq(nfft, 1.0 / fs), spec, window, fs, n, nfft, w)


@dataclass(frozen=True)
class PowerSpectrum:
    """Welch power spectral density.

    Attributes
    ----------
    frequency : numpy.ndarray
        [Hz].
    psd : numpy.ndarray
        One-sided power spectral density [unit^2/Hz]; its integral over frequency is the
        signal's mean square.
    window : str
    fs : float
        [Hz].
    nperseg : int
        Samples per Welch segment.
    """

    frequency: np.ndarray
    psd: np.ndarray
    window: str
    fs: float
    nperseg: int

    def to_frame(self):
        """A pandas DataFrame with columns ``frequency_hz`` and ``psd``."""
        import pandas as pd

        return pd.DataFrame({"frequency_hz": self.frequency, "psd": self.psd})


def psd(
    x: np.ndarray,
    fs: float,
    *,
    window: str = "hann",
    nperseg: int | None = None,
    overlap: float = 0.5,
    axis: int = -1,
) -> PowerSpectrum:
    """Welch PSD (segment averaging, mean removal per segment) via :func:`scipy.signal.welch`.

    Parameters
    ----------
    x, fs, window, axis
        As in :func:`amplitude_spectrum`.
    nperseg : int, optional
        Segment length; default min(n, 4096).
    overlap : float
        Fraction of a segment shared with the next, in [0, 1).

    References
    ----------
    Welch (1967), IEEE Trans. Audio Electroacoust. 15(2), 70-73. doi:10.1109/TAU.1967.1161901
    """
    from scipy.signal import welch

    a, fs = _prepare(x, fs, axis)
    n = a.shape[-1]
    nper = min(n, 4096) if nperseg is None else int(nperseg)
    if not 2 <= nper <= n:
        raise SignalError(f"nperseg must be in [2, {n}], got {nper}")
    if not 0 <= overlap < 1:
        raise SignalError(f"overlap must be in [0, 1), got {overlap}")
    w = _window(window, nper)
    f, p = welch(a, fs, window=w, nperseg=nper, noverlap=int(overlap * nper), axis=-1)
    return PowerSpectrum(f, p, window, fs, nper)


@dataclass(frozen=True)
class Spectrogram:
    """Short-time amplitude spectra.

    Attributes
    ----------
    time : numpy.ndarray [shape=(k,)]
        Centre of each frame [s].
    frequency : numpy.ndarray [shape=(m,)]
        [Hz].
    amplitude : numpy.ndarray [shape=(k, m)]
        Amplitude-scaled as :func:`amplitude_spectrum`.
    window : str
    fs : float
    nperseg : int
    """

    time: np.ndarray
    frequency: np.ndarray
    amplitude: np.ndarray
    window: str
    fs: float
    nperseg: int


def spectrogram(
    x: np.ndarray, fs: float, *, nperseg: int, overlap: float = 0.5, window: str = "hann"
) -> Spectrogram:
    """Amplitude spectra of overlapping frames of a 1-D signal (frames that fit wholly).

    Each frame is scaled as :func:`amplitude_spectrum`, so a steady sine reads its amplitude in
    every frame.
    """
    a, fs = _prepare(x, fs, -1)
    if a.ndim != 1:
        raise SignalError(f"spectrogram takes a 1-D signal, got shape {a.shape}")
    if not 2 <= nperseg <= a.size:
        raise SignalError(f"nperseg must be in [2, {a.size}], got {nperseg}")
    if not 0 <= overlap < 1:
        raise SignalError(f"overlap must be in [0, 1), got {overlap}")
    hop = max(1, nperseg - int(overlap * nperseg))
    frames = np.lib.stride_tricks.sliding_window_view(a, nperseg)[::hop]
    s = amplitude_spectrum(frames, fs, window=window)
    centres = (np.arange(frames.shape[0]) * hop + nperseg / 2) / fs
    return Spectrogram(centres, s.frequency, s.amplitude, window, fs, nperseg)


def zoom(
    x: np.ndarray,
    fs: float,
    band: tuple[float, float],
    *,
    points: int = 2001,
    window: str = "hann",
) -> Spectrum:
    """Amplitude spectrum evaluated on a fine grid over ``band`` (chirp-z zoom FFT).

    The DFT of the windowed signal is evaluated at ``points`` frequencies from ``band[0]`` to
    ``band[1]`` [Hz] by :func:`scipy.signal.zoom_fft`, with the same amplitude scaling as
    :func:`amplitude_spectrum`. The true resolution is still about fs / n (the record length);
    the fine grid reads peaks between the FFT bins without zero padding the whole spectrum.

    References
    ----------
    Rabiner, L. R., Schafer, R. W. & Rader, C. M. (1969). The chirp z-transform algorithm.
    IEEE Trans. Audio Electroacoust. 17(2), 86-92. doi:10.1109/TAU.1969.1162034
    """
    from scipy.signal import zoom_fft

    a, fs = _prepare(x, fs, -1)
    lo, hi = check_band(band, fs)
    if int(points) < 2:
        raise SignalError(f"zoom points must be >= 2, got {points}")
    w = _window(window, a.shape[-1])
    spec = np.abs(zoom_fft(a * w, [lo, hi], m=int(points), fs=fs, endpoint=True, axis=-1))
    spec = 2.0 * spec / w.sum()
    f = np.linspace(lo, hi, int(points))
    spec[..., f == 0] /= 2.0
    nfft = round(fs / (f[1] - f[0]))
    return Spectrum(f, spec, window, fs, a.shape[-1], nfft, w)


@dataclass(frozen=True)
class Peaks:
    """Interpolated spectral peaks, largest first.

    Attributes
    ----------
    frequency : numpy.ndarray
        [Hz].
    amplitude : numpy.ndarray
        Scalloping-corrected amplitude [signal units].
    """

    frequency: np.ndarray
    amplitude: np.ndarray

    def to_list(self) -> list[dict[str, float]]:
        """``[{"frequency_hz": f, "amplitude": a}, ...]``, largest first."""
        return [
            {"frequency_hz": float(f), "amplitude": float(a)}
            for f, a in zip(self.frequency, self.amplitude, strict=True)
        ]


def _window_response(w: np.ndarray, delta: np.ndarray, nfft: float) -> np.ndarray:
    """|W(delta)| / W(0) of window ``w`` at fractional-bin offsets ``delta`` (bins of nfft)."""
    n = np.arange(w.size)
    # one offset at a time: memory of one window, not len(delta) x window (GBs for long records)
    resp = [abs(np.dot(np.exp(-2j * np.pi * d * n / nfft), w)) for d in np.ravel(delta)]
    return np.asarray(resp, dtype=np.float64).reshape(np.shape(delta)) / w.sum()


def _interpolate(spec: Spectrum, k: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    amp = np.asarray(spec.amplitude)
    if amp.ndim != 1:
        raise SignalError(f"peak finding needs a 1-D spectrum, got shape {amp.shape}")
    k = np.asarray(k, dtype=int)
    inner = (k > 0) & (k < amp.size - 1)
    delta = np.zeros(k.size)
    tiny = np.finfo(float).tiny
    if inner.any():
        ki = k[inner]
        la, lb, lc = (np.log(np.maximum(amp[j], tiny)) for j in (ki - 1, ki, ki + 1))
        den = la - 2 * lb + lc
        with np.errstate(divide="ignore", invalid="ignore"):
            d = np.where(den < 0, 0.5 * (la - lc) / den, 0.0)
        delta[inner] = np.clip(d, -0.5, 0.5)
    df = spec.resolution_hz
    freq = spec.frequency[k] + delta * df
    # the grid is that of a DFT of length fs / df (zero padded when df < fs / n)
    corr = _window_response(spec.window_values, delta, spec.fs / df)
    return freq, amp[k] / corr


def find_peaks(
    spec: Spectrum,
    *,
    count: int = 10,
    band: tuple[float, float] | None = None,
    min_amplitude: float = 0.0,
) -> Peaks:
    """The ``count`` largest local maxima of an amplitude spectrum, interpolated.

    Parameters
    ----------
    spec : Spectrum
        A 1-D amplitude spectrum.
    count : int
        Maximum number of peaks returned.
    band : (float, float), optional
        Only peaks with low <= f <= high [Hz].
    min_amplitude : float
        Ignore peaks below this amplitude.

    Returns
    -------
    Peaks
        Largest first; frequencies and amplitudes interpolated as described in the module
        docstring.

    References
    ----------
    Grandke (1983), IEEE Trans. Instrum. Meas. 32(2), 350-355. doi:10.1109/TIM.1983.4315077
    """
    amp = np.asarray(spec.amplitude)
    if amp.ndim != 1:
        raise SignalError(f"peak finding needs a 1-D spectrum, got shape {amp.shape}")
    if amp.size < 3:
        return Peaks(np.empty(0), np.empty(0))
    is_max = np.zeros(amp.size, bool)
    is_max[1:-1] = (amp[1:-1] > amp[:-2]) & (amp[1:-1] >= amp[2:])
    if band is not None:
        lo, hi = check_band(band, spec.fs)
        is_max &= (spec.frequency >= lo) & (spec.frequency <= hi)
    k = np.flatnonzero(is_max & (amp >= min_amplitude))
    k = k[np.argsort(amp[k])[::-1][: int(count)]]
    f, a = _interpolate(spec, k)
    order = np.argsort(a)[::-1]
    return Peaks(f[order], a[order])


def peak_near(spec: Spectrum, frequency: float, tolerance_hz: float) -> tuple[float, float]:
    """The largest bin within ``frequency +- tolerance_hz`` [Hz], interpolated.

    Returns ``(frequency [Hz], amplitude)``. When no bin lies in the interval (a tolerance below
    half a bin), the nearest bin is used.
    """
    f = spec.frequency
    sel = np.flatnonzero(np.abs(f - frequency) <= tolerance_hz)
    if sel.size == 0:
        sel = np.array([int(np.argmin(np.abs(f - frequency)))])
    k = sel[np.argmax(np.asarray(spec.amplitude)[sel])]
    fi, ai = _interpolate(spec, np.array([k]))
    return float(fi[0]), float(ai[0])
