"""From the integrator's internal rate to the requested sample rate, like an acquisition system.

The response is computed at an internal rate ``fs_int = D fs`` high enough for the highest mode.
:func:`decimate` low-passes it with a linear-phase FIR (Kaiser window) and keeps every D-th sample:

- passband ``[0, 0.45 fs]``: ripple below 1e-5 (|H| within 1 +- 1e-5, i.e. 1e-4 dB), zero phase;
- stopband from ``0.5 fs`` (the output Nyquist frequency): attenuation at least 100 dB, so nothing
  above Nyquist aliases into the record; ``0.45-0.5 fs`` is the transition band (the 0.45 fs
  passband edge of delta-sigma ADCs, e.g. Analog Devices AD7768 data sheet).

The filtering is an FFT convolution evaluated only up to the output Nyquist frequency (one long
real FFT, one short inverse): its cost does not grow with the filter length. The caller supplies ``(len(h) - 1) / 2`` internal samples of margin on each side, so
every output sample is a full, centred (zero-delay) filter output.

:func:`add_noise` adds white Gaussian noise at a prescribed signal-to-noise ratio.

References
----------
Kaiser, J. F. (1974). Nonrecursive digital filter design using the I0-sinh window function.
Proc. IEEE ISCAS, 20-23.
Oppenheim, A. V. & Schafer, R. W. (2010). Discrete-Time Signal Processing, 3rd ed., sec. 4.6 and 7.6.
"""

from __future__ import annotations

import functools
import math
from collections.abc import Callable
from typing import Any

import numpy as np
import scipy.fft
import scipy.signal

from gearmon.errors import ParameterError, check_range
from gearmon.simulator.simulation.record import CHANNEL_UNITS

__all__ = [
    "TACHOMETER_CHANNEL",
    "add_noise",
    "add_sensor_outputs",
    "decimate",
    "decimation_filter",
    "difference",
    "margin",
]

#: the tachometer channel's name (5 V for the first 10 % of every revolution)
TACHOMETER_CHANNEL = f"tachometer_{CHANNEL_UNITS['tachometer']}"
PASSBAND = 0.45  # passband edge / fs_out
STOPBAND = 0.5  # stopband edge / fs_out
ATTENUATION_DB = 100.0


@functools.lru_cache(maxsize=32)
def decimation_filter(factor: int) -> np.ndarray:
    """FIR taps (odd length, unit DC gain) of the anti-alias filter for decimation by ``factor``.

    Examples
    --------
    >>> h = decimation_filter(10)
    >>> len(h) % 2, round(float(h.sum()), 12)
    (1, 1.0)
    """
    if factor == 1:
        return np.ones(1)
    numtaps, beta = _kaiser(factor)
    cutoff = 0.5 * (PASSBAND + STOPBAND) / factor  # in units of fs_int
    h = scipy.signal.firwin(numtaps, cutoff, window=("kaiser", beta), fs=1.0)
    h.setflags(write=False)
    return h


def _kaiser(factor: int) -> tuple[int, float]:
    """Length (odd: an integer delay) and Kaiser beta of the decimation filter (Kaiser 1974)."""
    if int(factor) != factor or factor < 1:
        raise ParameterError(f"decimation factor must be an integer >= 1, got {factor}")
    width = (
        STOPBAND - PASSBAND
    ) / factor  # transition width, fraction of the internal Nyquist x 1/2
    numtaps, beta = scipy.signal.kaiserord(ATTENUATION_DB, 2.0 * width)
    return numtaps | 1, beta


def margin(factor: int) -> int:
    """Internal samples needed on each side of the record by :func:`decimate` (the filter's
    half length; computed without designing the filter)."""
    return 0 if factor == 1 else (_kaiser(factor)[0] - 1) // 2


def decimate(
    x: np.ndarray,
    factor: int,
    n_out: int,
    *,
    axis: int = -1,
    derivative: int | list[int] | tuple[int, ...] = 0,
) -> np.ndarray:
    """Low-pass and downsample ``x`` by ``factor``; ``x`` carries :func:`margin` samples each side.

    Parameters
    ----------
    x : ndarray, shape (..., margin + (n_out - 1) factor + 1 + margin)
        Signal at the internal rate.
    factor : int
        Decimation factor D.
    n_out : int
        Output samples: ``y[j]`` is the filtered value at internal sample ``margin + j D``.
    derivative : int or sequence of int
        Which finite difference the input row already is (one value, or one per row of a 2-D
        ``x``): 0 none; 1 the central first difference (x[n+1] - x[n-1]) / (2 h), response
        sinc(2 f h); 2 the second difference (x[n+1] - 2 x[n] + x[n-1]) / h^2, response
        sinc(f h)^2. That response is divided out in the pass band, so the derivative comes out
        undistorted (the correction is at most 1.7 % at the output Nyquist for D = 10).

    Returns
    -------
    ndarray, shape (..., n_out)
    """
    h = decimation_filter(factor)
    pad = (h.size - 1) // 2
    x = np.moveaxis(np.asarray(x, dtype=float), axis, -1)
    need = 2 * pad + (n_out - 1) * factor + 1
    if x.shape[-1] < need:
        raise ParameterError(f"decimate needs {need} internal samples, got {x.shape[-1]}")
    if factor == 1:
        if np.any(np.asarray(derivative)):
            raise ParameterError("decimate: derivative needs factor >= 2 (no pass band to correct)")
        return np.moveaxis(x[..., pad : pad + n_out].copy(), -1, axis)
    # FFT convolution, done in the frequency domain up to the output Nyquist frequency only: the
    # filter's stopband starts there, so the D-fold aliased copies are below the attenuation and
    # downsampling is a truncation of the spectrum (one long rfft and one short irfft)
    n_fft = factor * scipy.fft.next_fast_len(-(-(need + pad) // factor), real=True)
    spec = scipy.fft.rfft(x[..., :need], n_fft, axis=-1)
    n_keep = n_fft // (2 * factor) + 1
    spec = spec[..., :n_keep] * _filter_response(factor, n_fft)[:n_keep]
    order = np.broadcast_to(np.asarray(derivative, dtype=int), spec.shape[:-1])
    if np.any(order):
        f = np.arange(n_keep) / n_fft  # [cycles per internal sample]
        response = np.stack([np.ones(n_keep), np.sinc(2.0 * f), np.sinc(f) ** 2])
        spec = spec / response[order]
    y = scipy.fft.irfft(spec, n_fft // factor, axis=-1) / factor
    return np.moveaxis(y[..., :n_out], -1, axis)


@functools.lru_cache(maxsize=32)
def _filter_response(factor: int, n_fft: int) -> np.ndarray:
    """DFT of the centred filter shifted so that output 0 is the filtered internal sample ``pad``."""
    h = decimation_filter(factor)
    # y[i] = sum_k h[k] x[i + k] (the 'valid' convolution; h is symmetric)
    hc = np.zeros(n_fft)
    hc[: h.size] = h[::-1]
    hc = np.roll(hc, -(h.size - 1))
    out = scipy.fft.rfft(hc)
    out.setflags(write=False)
    return out


def add_noise(
    x: np.ndarray,
    snr_db: float | None = None,
    *,
    rms: float | None = None,
    rng: np.random.Generator | int | None = None,
) -> np.ndarray:
    """``x`` plus white Gaussian noise with ``10 log10(var(x) / var(noise)) = snr_db``, or of
    standard deviation ``rms`` (one of the two).

    Parameters
    ----------
    x : ndarray
        Signal (any unit).
    snr_db : float, optional
        Signal-to-noise ratio [dB].
    rms : float, optional
        Standard deviation of the noise [the unit of ``x``]: a background independent of the
        signal (a healthy machine's own vibration does not shrink with the fault's).
    rng : numpy.random.Generator, int or None
        Random generator or seed.

    Examples
    --------
    >>> x = np.sin(np.linspace(0, 200 * np.pi, 100_000))
    >>> y = add_noise(x, 20.0, rng=0)
    >>> round(float(10 * np.log10(np.var(x) / np.var(y - x))), 1)
    20.0
    """
    if (snr_db is None) == (rms is None):
        raise ParameterError("add_noise takes one of snr_db and rms")
    gen = np.random.default_rng(rng)
    if rms is not None:
        sigma = check_range("noise rms", rms, 0.0, math.inf)
    else:
        snr = check_range("noise_snr_db", snr_db, -60.0, 200.0)
        sigma = np.sqrt(np.var(x) / 10.0 ** (snr / 10.0))
    return x + sigma * gen.standard_normal(np.shape(x))


def difference(x: np.ndarray, fs: float, order: int) -> np.ndarray:
    """``x`` (order 0), its central first difference (1) or its second difference (2) [per s^k].

    What :func:`decimate` takes with ``derivative=order`` (it divides out the difference's
    response in the pass band): velocity and acceleration channels from a displacement.

    The end samples repeat their neighbours; they lie in the decimator's margin.
    """
    if order == 0:
        return x
    out = np.empty_like(x)
    mid = out[1:-1]
    if order == 1:
        np.subtract(x[2:], x[:-2], out=mid)
        mid *= 0.5 * fs
    else:  # in place: no temporaries on the ~200k internal samples of a record
        np.add(x[2:], x[:-2], out=mid)
        mid -= x[1:-1]
        mid -= x[1:-1]
        mid *= fs * fs
    out[0], out[-1] = out[1], out[-2]
    return out


def add_sensor_outputs(
    channels: dict[str, np.ndarray],
    primary: str,
    sensor: Any,
    turns: Callable[[np.ndarray], np.ndarray],
) -> None:
    """What the ``[sensor]`` adds to the decimated channels, in place: the noise on ``primary``
    (``noise_snr_db`` or ``noise_rms_si``, seeded by ``seed``) and, with ``tachometer``, a
    once-per-revolution channel (5 V for the first 10 % of each turn of ``turns(t)``, the input
    shaft's revolutions at the sample times ``t`` [s])."""
    if sensor.noise_snr_db is not None or sensor.noise_rms_si is not None:
        channels[primary] = add_noise(
            channels[primary], sensor.noise_snr_db, rms=sensor.noise_rms_si, rng=int(sensor.seed)
        )
    if sensor.tachometer:
        rev = turns(np.arange(channels[primary].size) / float(sensor.sample_rate_hz))
        channels[TACHOMETER_CHANNEL] = np.where(rev - np.floor(rev) < 0.1, 5.0, 0.0)
