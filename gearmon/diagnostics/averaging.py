"""Segment-averaged spectra in bounded memory: segmenting, the Welch amplitude spectrum and PSD.

A long record is cut into segments of ``nperseg`` samples starting every ``hop`` samples (hop =
nperseg - round(overlap nperseg), as :func:`gearmon.diagnostics.io.window_samples`); only whole
segments are used, a last partial one is dropped (Welch 1967; :func:`scipy.signal.welch` with its
defaults ``boundary=None, padded=False``). The segments come from an in-memory array or from a
file streamed by :func:`gearmon.diagnostics.io.stream_windows`, so memory is one parsing block, one
segment and one batch of at most :data:`BATCH_SAMPLES` samples, whatever the file size. The
segments are processed in batches of a fixed number of segments, so the result does not depend on
how the file is read (the same floats are added in the same order): the streamed and in-memory
results are identical.

Averaged amplitude spectrum (Welch)
-----------------------------------
Each segment's one-sided, amplitude-correct spectrum ``A_j`` is that of
:func:`gearmon.diagnostics.spectra.amplitude_spectrum` (the same window and scaling, computed by
that function); the average is the root mean square over the K segments,

    amplitude_k = sqrt( (1/K) sum_j A_jk^2 ),

so a steady sine of amplitude A on a bin still reads A (each segment reads A), and noise is
averaged in power, as in Welch's method. In scipy's terms ``amplitude_k^2 = c_k P_k`` with ``P``
the output of ``scipy.signal.welch(x, fs, window=w, nperseg=n, noverlap=n - hop,
scaling="spectrum", detrend=...)`` and ``c_k = 2`` except ``c = 1`` at 0 Hz and at fs / 2. The
one-sided PSD [unit^2/Hz] is returned too; it equals ``welch(..., scaling="density")``.

Detrending: ``detrend="none"`` (default, as the single-shot spectrum, whose 0 Hz bin reads the
mean) or ``"constant"`` (each segment's mean removed before windowing, scipy's default).

The averaged squared envelope spectrum, built on the same segmenting, is in
:mod:`gearmon.diagnostics.averaged_envelope`.

References
----------
Welch, P. D. (1967). The use of fast Fourier transform for the estimation of power spectra: a
method based on time averaging over short, modified periodograms. IEEE Trans. Audio
Electroacoust. 15(2), 70-73. doi:10.1109/TAU.1967.1161901
Heinzel, G., Rudiger, A. & Schilling, R. (2002). Spectrum and spectral density estimation by the
DFT, including a comprehensive list of window functions. Max-Planck-Institut report.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Iterator
from dataclasses import dataclass

import numpy as np

from gearmon.diagnostics.io import (
    Signal,
    SignalStream,
    open_signal,
    stream_windows,
    window_samples,
)
from gearmon.diagnostics.spectra import Spectrum, amplitude_spectrum
from gearmon.errors import (
    ParameterError,
    SignalError,
    check_choice,
    check_positive,
    check_range,
)

__all__ = [
    "BATCH_SAMPLES",
    "DETRENDS",
    "AveragedSpectrum",
    "WindowTooLong",
    "averaged_spectrum",
    "leading_excerpt",
    "stream_spectrum",
]

#: segments are transformed in batches of max(1, BATCH_SAMPLES // nperseg) segments (2 MB)
BATCH_SAMPLES = 1 << 18
#: detrending of each segment before windowing
DETRENDS = ("none", "constant")


class WindowTooLong(ParameterError):
    """The segment is longer than the signal; ``window_s`` and ``length_s`` [s] say by how much."""

    def __init__(self, window_s: float, n: int, total: int, fs: float) -> None:
        self.window_s = window_s
        self.length_s = total / fs
        self.n = n
        self.total = total
        super().__init__(
            f"window_s must be in (0, {self.length_s:.6g}] s (the signal's length, {total} "
            f"samples), got {window_s:.6g} s ({n} samples)"
        )


@dataclass(frozen=True)
class AveragedSpectrum:
    """Segment-averaged (Welch) amplitude spectrum and PSD.

    Attributes
    ----------
    spectrum : Spectrum
        RMS-averaged amplitude spectrum [signal units]: a steady sine of amplitude A on a bin
        reads A. ``spectrum.n_samples`` is the segment length; ``spectrum.window_values`` the
        window (so :func:`gearmon.diagnostics.spectra.find_peaks` corrects scalloping as usual).
    psd : numpy.ndarray [shape=(nperseg // 2 + 1,)]
        One-sided power spectral density [unit^2/Hz] (``scipy.signal.welch`` density scaling).
    n_segments : int
        Segments averaged.
    overlap : float
        Requested overlap fraction (the hop is nperseg - round(overlap nperseg)).
    hop : int
        Samples between segment starts.
    detrend : str
        ``"none"`` or ``"constant"``.
    n_total : int
        Samples of the signal (all read, including a dropped partial segment).
    std : float
        Square root of the mean over segments of each segment's variance [signal units] (the
        signal's standard deviation for a stationary signal; used for the sideband level factor).
    """

    spectrum: Spectrum
    psd: np.ndarray
    n_segments: int
    overlap: float
    hop: int
    detrend: str
    n_total: int
    std: float

    @property
    def frequency(self) -> np.ndarray:
        """Bin frequencies [Hz]."""
        return self.spectrum.frequency

    @property
    def amplitude(self) -> np.ndarray:
        """RMS-averaged amplitude [signal units]."""
        return self.spectrum.amplitude

    @property
    def fs(self) -> float:
        """Sampling rate [Hz]."""
        return self.spectrum.fs

    @property
    def nperseg(self) -> int:
        """Samples per segment."""
        return self.spectrum.n_samples

    def to_frame(self):
        """A pandas DataFrame with columns ``frequency_hz``, ``amplitude`` and ``psd``."""
        import pandas as pd

        return pd.DataFrame(
            {"frequency_hz": self.frequency, "amplitude": self.amplitude, "psd": self.psd}
        )


# -------------------------------------------------------------------------------- segmenting


def _check_overlap(overlap: float) -> float:
    return check_range("overlap", overlap, 0.0, 1.0, high_inclusive=False)


def _array_batches(x, fs: float, nperseg: int, overlap: float) -> tuple[Iterator, int, int]:
    """Batches of segments of an in-memory 1-D signal, and (hop, n_total)."""
    a = np.asarray(x, dtype=np.float64)
    if a.ndim != 1:
        raise SignalError(f"signal must be one-dimensional, got shape {a.shape}")
    if int(nperseg) != nperseg or nperseg < 2:
        raise ParameterError(f"nperseg must be an integer >= 2, got {nperseg}")
    n = int(nperseg)
    hop = max(1, n - round(_check_overlap(overlap) * n))
    if n > a.size:
        raise ParameterError(f"nperseg must be in [2, {a.size}] (the signal's length), got {n}")
    frames = np.lib.stride_tricks.sliding_window_view(a, n)[::hop]
    per = max(1, BATCH_SAMPLES // n)
    return (frames[i : i + per] for i in range(0, frames.shape[0], per)), hop, a.size


class _Counted:
    """A SignalStream seen through a counter of the samples its blocks deliver."""

    def __init__(self, stream: SignalStream) -> None:
        self._stream = stream
        self.total = 0

    def __getattr__(self, name: str):
        return getattr(self._stream, name)

    def blocks(self) -> Iterator[np.ndarray]:
        for b in self._stream.blocks():
            self.total += b.size
            yield b


def _stream_batches(stream: SignalStream, window_s: float, overlap: float):
    """Batches of segments (fixed count per batch) cut by stream_windows; a WindowTooLong if none."""
    window_s = check_positive("window_s [s]", window_s)
    overlap = _check_overlap(overlap)
    counted = _Counted(stream)
    info: dict[str, int] = {}

    def gen() -> Iterator[np.ndarray]:
        batch: list[np.ndarray] = []
        per = 0
        produced = 0
        windows: Iterable[Signal] = stream_windows(counted, window_s=window_s, overlap=overlap)  # type: ignore[arg-type]
        try:
            for w in windows:
                if not per:
                    info["n"], info["hop"] = window_samples(window_s, stream.fs, overlap)
                    per = max(1, BATCH_SAMPLES // info["n"])
                batch.append(w.x)
                produced += 1
                if len(batch) == per:
                    yield np.stack(batch)
                    batch = []
        except SignalError:
            # stream_windows raises after the whole stream when no segment fits
            if produced == 0 and math.isfinite(stream.fs) and counted.total > 0:
                n = round(window_s * stream.fs)
                if n > counted.total:
                    raise WindowTooLong(window_s, n, counted.total, stream.fs) from None
            raise
        if batch:
            yield np.stack(batch)
        info["total"] = counted.total

    return gen(), info


# ---------------------------------------------------------------------------- Welch spectrum


class _SpectrumSum:
    """Running sums of squared segment amplitude spectra (and segment variances)."""

    def __init__(self, fs: float, window: str, detrend: str) -> None:
        self.fs = fs
        self.window = window
        self.detrend = check_choice("detrend", detrend, DETRENDS)
        self.sum_sq: np.ndarray | None = None
        self.var_sum = 0.0
        self.count = 0
        self.last: Spectrum | None = None

    def add(self, frames: np.ndarray) -> None:
        if self.detrend == "constant":
            frames = frames - frames.mean(axis=-1, keepdims=True)
        s = amplitude_spectrum(frames, self.fs, window=self.window)
        sq = np.sum(s.amplitude**2, axis=0)
        self.sum_sq = sq if self.sum_sq is None else self.sum_sq + sq
        self.var_sum += float(np.sum(np.var(frames, axis=-1)))
        self.count += frames.shape[0]
        self.last = s

    def result(self, overlap: float, hop: int, n_total: int) -> AveragedSpectrum:
        assert self.last is not None and self.sum_sq is not None
        s = self.last
        amp = np.sqrt(self.sum_sq / self.count)
        w = s.window_values
        # amplitude^2 = c_k |X|^2 / (sum w)^2 and PSD = c_k |X|^2 / (2 or 1) / (fs sum w^2)
        psd = amp**2 * w.sum() ** 2 / (self.fs * np.sum(w**2)) / 2.0
        psd[0] *= 2.0
        if s.nfft % 2 == 0:
            psd[-1] *= 2.0
        spec = Spectrum(s.frequency, amp, s.window, s.fs, s.n_samples, s.nfft, w)
        std = math.sqrt(self.var_sum / self.count)
        return AveragedSpectrum(spec, psd, self.count, overlap, hop, self.detrend, n_total, std)


def averaged_spectrum(
    x: np.ndarray,
    fs: float,
    *,
    nperseg: int,
    overlap: float = 0.5,
    window: str = "hann",
    detrend: str = "none",
) -> AveragedSpectrum:
    """Welch-averaged, amplitude-correct spectrum of an in-memory signal.

    Parameters
    ----------
    x : array_like [shape=(n,)]
        Signal [any unit], finite.
    fs : float
        Sampling rate [Hz].
    nperseg : int
        Samples per segment, in [2, n]; the resolution is fs / nperseg.
    overlap : float
        Fraction of a segment shared with the next, in [0, 1).
    window : str
        One of :data:`gearmon.diagnostics.spectra.WINDOWS`.
    detrend : {'none', 'constant'}
        Mean removal per segment.

    Returns
    -------
    AveragedSpectrum

    References
    ----------
    Welch (1967), IEEE Trans. Audio Electroacoust. 15(2), 70-73. doi:10.1109/TAU.1967.1161901

    Examples
    --------
    >>> t = np.arange(10_000) / 1000.0
    >>> r = averaged_spectrum(2.0 * np.sin(2 * np.pi * 50 * t), 1000.0, nperseg=1000)
    >>> r.n_segments, float(r.frequency[r.amplitude.argmax()]), round(float(r.amplitude.max()), 9)
    (19, 50.0, 2.0)
    """
    fs = check_positive("fs [Hz]", fs, error=SignalError)
    batches, hop, total = _array_batches(x, fs, nperseg, overlap)
    acc = _SpectrumSum(fs, window, detrend)
    for b in batches:
        acc.add(b)
    return acc.result(float(overlap), hop, total)


def stream_spectrum(
    stream: SignalStream,
    *,
    window_s: float,
    overlap: float = 0.5,
    window: str = "hann",
    detrend: str = "none",
) -> AveragedSpectrum:
    """Welch-averaged, amplitude-correct spectrum of an opened signal file, in bounded memory.

    Identical to :func:`averaged_spectrum` of the whole signal with ``nperseg = round(window_s
    fs)``, whatever the file's parsing block size.

    Parameters
    ----------
    stream : SignalStream
        From :func:`gearmon.diagnostics.io.open_signal` (read once).
    window_s : float
        Segment length [s] (> 0, at most the signal's length).
    overlap, window, detrend
        As in :func:`averaged_spectrum`.

    Returns
    -------
    AveragedSpectrum

    Raises
    ------
    WindowTooLong
        If the signal is shorter than one segment.

    References
    ----------
    Welch (1967), IEEE Trans. Audio Electroacoust. 15(2), 70-73. doi:10.1109/TAU.1967.1161901
    """
    check_choice("detrend", detrend, DETRENDS)
    batches, info = _stream_batches(stream, window_s, overlap)
    acc: _SpectrumSum | None = None
    for b in batches:
        if acc is None:
            acc = _SpectrumSum(stream.fs, window, detrend)
        acc.add(b)
    assert acc is not None  # stream_windows raises when no segment fits
    return acc.result(float(overlap), info["hop"], info["total"])


# ----------------------------------------------------------------------------------- excerpt


def leading_excerpt(
    path,
    *,
    duration_s: float,
    fs: float | None = None,
    column: str | int | None = None,
    time_column: str | int | None = None,
) -> Signal:
    """The first ``duration_s`` seconds of a signal file (the whole file if shorter).

    Reads only the parsing blocks needed, so memory is bounded by the excerpt. For the steps of
    an analysis that need a contiguous record (kurtogram band selection, bearing diagnosis) when
    the rest is streamed.

    Parameters
    ----------
    path : str or path-like
        Signal file (see :func:`gearmon.diagnostics.io.read_signal`).
    duration_s : float
        Excerpt length [s] (> 0).
    fs, column, time_column
        As in :func:`gearmon.diagnostics.io.read_signal`.

    Returns
    -------
    Signal
    """
    duration_s = check_positive("duration_s [s]", duration_s)
    stream = open_signal(path, fs=fs, column=column, time_column=time_column)
    parts: list[np.ndarray] = []
    have = 0
    blocks = stream.blocks()
    for b in blocks:
        need = round(duration_s * stream.fs)
        parts.append(b[: need - have])
        have += parts[-1].size
        if have >= need:
            break
    blocks.close()
    return Signal(np.concatenate(parts), stream.fs, stream.name, stream.source)
