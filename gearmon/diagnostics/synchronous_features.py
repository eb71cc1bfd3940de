"""Features of a tooth crack, from a record, its sample rate and the pinion speed only.

A root crack on one pinion tooth softens the mesh while that tooth is in contact, once per
pinion revolution. Its signature is synchronous with the pinion, so everything here is
computed on the pinion's time-synchronous average (TSA), where the mesh harmonics, the crack's
once-per-revolution modulation and the pinion orders add coherently, and noise, the gear's
orders and bearing impulses (not synchronous with the pinion) fall as 1 / sqrt(N) with N
revolutions (McFadden 1987). The features are ratios, so that they depend as little as possible
on the load, the speed and the sensor's gain:

- ``log_rms`` and the time-domain shape of the raw record: ``kurtosis``, ``skewness``,
  ``crest_factor``, ``impulse_factor`` (:func:`gearmon.diagnostics.indicators.time_indicators`);
- the classic metrics of the TSA (Lebold et al. 2000): ``fm0``, ``fm4`` (kurtosis of the
  difference signal), ``m6a``, ``m8a``, ``na4`` (kurtosis of the residual, normalised by its own
  variance: no baseline is known at prediction), ``energy_ratio``, ``nb4`` (kurtosis of the
  envelope of the band around the first mesh harmonic);
- crests of the residual and difference signals;
- per tooth: the TSA cut into z1 tooth periods; ``tooth_rms_ratio`` and ``tooth_peak_ratio``
  are the largest over the median per-tooth RMS and peak of the difference signal,
  ``tooth_residual_ratio`` the same RMS ratio on the residual (one tooth unlike the others,
  whichever tooth and whatever the start angle);
- per mesh harmonic k = 1..5 (those below the angular Nyquist order): ``sideband_ratio_k``,
  the summed amplitudes of the sidebands k z1 +- n, n = 1..3, over the harmonic's amplitude
  (a once-per-revolution modulation spreads the mesh line into its sidebands), and
  ``mesh_k``, the harmonic's amplitude over the TSA's RMS;
- ``synchronous_fraction``: the TSA's variance over the record's (how much of the signal is
  pinion-synchronous);
- ``shaft_hz``, the speed itself (the signature's shape changes with the mesh frequency
  relative to the structure's modes).

Angular resampling: the record is upsampled four times by zero-padding its FFT (band-limited,
exact for a periodic record), then read at the angles of M equal steps per revolution by
linear interpolation, M the smallest power of two >= fs / f_shaft (or one M for all records).
Linear reading on the 4x grid errs by about (pi f / (4 fs))^2 / 2 of a component at f: 0.5 %
at fs / 8, 1.9 % at fs / 4, 7.7 % at fs / 2 (tested); the features are ratios read the same
way for every record. At constant speed; a record with a run-up needs a tachometer (not
taken here).

References
----------
McFadden, P. D. (1987). Mech. Syst. Signal Process. 1(1), 83-95. doi:10.1016/0888-3270(87)90085-9
Lebold, M. et al. (2000). Review of vibration analysis methods for gearbox diagnostics and
prognostics. Proc. 54th MFPT Society Meeting, 623-634.
Zakrajsek, J. J., Townsend, D. P. & Decker, H. J. (1993). An analysis of gear fault detection
methods as applied to pitting fatigue failure data. NASA TM-105950.
"""

from __future__ import annotations

import math

import numpy as np

from gearmon.diagnostics.indicators import time_indicators
from gearmon.diagnostics.tsa import separate_components
from gearmon.errors import SignalError

__all__ = [
    "CRACK_FEATURE_NAMES",
    "MESH_HARMONICS",
    "TEMPLATE_FEATURE_NAMES",
    "UPSAMPLE",
    "crack_features",
    "fit_templates",
    "samples_per_revolution",
    "template_statistics",
]

#: mesh harmonics whose sidebands and amplitude are features
MESH_HARMONICS = 5
#: upsampling factor of the FFT interpolation before the angular resampling
UPSAMPLE = 4
#: sidebands k z +- n, n = 1..SIDEBANDS, summed per harmonic
SIDEBANDS = 3

CRACK_FEATURE_NAMES: tuple[str, ...] = (
    "log_rms",
    "kurtosis",
    "skewness",
    "crest_factor",
    "impulse_factor",
    "fm0",
    "fm4",
    "m6a",
    "m8a",
    "na4",
    "nb4",
    "energy_ratio",
    "residual_crest",
    "difference_crest",
    "tooth_rms_ratio",
    "tooth_peak_ratio",
    "tooth_residual_ratio",
    *(f"sideband_ratio_{k}" for k in range(1, MESH_HARMONICS + 1)),
    *(f"mesh_{k}" for k in range(1, MESH_HARMONICS + 1)),
    "synchronous_fraction",
    "shaft_hz",
)


#: the statistics of :func:`template_statistics`
TEMPLATE_FEATURE_NAMES = ("template_snr", "template_correlation")


def _kurt(y: np.ndarray, k: int = 4) -> float:
    d = y - y.mean()
    v = float(np.mean(d * d))
    return float(np.mean(d**k)) / v ** (k / 2) if v > 0 else math.nan


def _crest(y: np.ndarray) -> float:
    r = float(np.sqrt(np.mean(y * y)))
    return float(np.max(np.abs(y))) / r if r > 0 else math.nan


def samples_per_revolution(fs: float, f: float) -> int:
    """M, the smallest power of two >= fs / f: angular samples per revolution of a shaft at f."""
    return int(2 ** math.ceil(math.log2(fs / f - 1e-9)))


def _tsa(x: np.ndarray, fs: float, f: float, m: int | None = None) -> np.ndarray:
    """The pinion's TSA: FFT upsampling, linear reading at M angles per revolution, mean."""
    n = x.size
    n_rev = math.floor(n / fs * f * (1 - 1e-12))
    if n_rev < 1:
        raise SignalError(
            f"record of {n / fs:.6g} s is shorter than one pinion revolution ({1 / f:.6g} s)"
        )
    m = samples_per_revolution(fs, f) if m is None else int(m)
    up = np.fft.irfft(np.fft.rfft(x), n * UPSAMPLE) * UPSAMPLE
    pos = (np.arange(n_rev * m) / m) * (fs * UPSAMPLE / f)  # positions on the upsampled grid
    pos = np.minimum(pos, up.size - 1)
    grid = np.interp(pos, np.arange(up.size, dtype=np.float64), up)
    return grid.reshape(n_rev, m).mean(axis=0)


def _record_features(
    x: np.ndarray, fs: float, f: float, z: int, m: int | None
) -> tuple[list[float], np.ndarray]:
    avg = _tsa(x, fs, f, m)
    m = avg.size
    if MESH_HARMONICS * z + SIDEBANDS > m // 2:
        harmonics = max(0, (m // 2 - SIDEBANDS) // z)
    else:
        harmonics = MESH_HARMONICS
    if harmonics < 1:
        raise SignalError(
            f"the sample rate {fs:g} Hz does not resolve the mesh order {z} + {SIDEBANDS} "
            f"sidebands on the TSA ({m} samples per revolution)"
        )
    reg, res, diff = separate_components(avg, z)
    amp = np.abs(np.fft.rfft(avg)) * 2.0 / m
    mesh_sum = float(amp[z::z].sum())
    std = float(np.std(avg))
    # per tooth: z periods of the TSA (m / z samples each, not whole: bins by angle)
    tooth = np.minimum((np.arange(m) * z) // m, z - 1)
    counts = np.bincount(tooth, minlength=z)

    def per_tooth_rms(y: np.ndarray) -> np.ndarray:
        return np.sqrt(np.bincount(tooth, weights=y * y, minlength=z) / counts)

    t_rms = per_tooth_rms(diff)
    t_res = per_tooth_rms(res)
    t_peak = np.zeros(z)
    np.maximum.at(t_peak, tooth, np.abs(diff))
    # envelope of the band z +- z/2 orders (NB4's signal)
    h = max(1, z // 2 - 1)
    spec = np.fft.fft(avg)
    q = np.fft.fftfreq(m, 1.0 / m)
    env = np.abs(np.fft.ifft(np.where((q >= z - h) & (q <= z + h), 2.0 * spec, 0.0)))
    sb, mesh = [], []
    for k in range(1, MESH_HARMONICS + 1):
        if k > harmonics:
            sb.append(math.nan)
            mesh.append(math.nan)
            continue
        c = k * z
        side = float(amp[c - SIDEBANDS : c].sum() + amp[c + 1 : c + SIDEBANDS + 1].sum())
        sb.append(side / amp[c] if amp[c] > 0 else math.nan)
        mesh.append(float(amp[c]) / std if std > 0 else math.nan)
    rms_reg = float(np.sqrt(np.mean(reg * reg)))
    var_x = float(np.var(x))
    feats = [
        float(np.ptp(avg)) / mesh_sum if mesh_sum > 0 else math.nan,
        _kurt(diff),
        _kurt(diff, 6),
        _kurt(diff, 8),
        _kurt(res),
        _kurt(env),
        float(np.sqrt(np.mean(diff * diff))) / rms_reg if rms_reg > 0 else math.nan,
        _crest(res),
        _crest(diff),
        float(t_rms.max() / np.median(t_rms)) if np.median(t_rms) > 0 else math.nan,
        float(t_peak.max() / np.median(t_peak)) if np.median(t_peak) > 0 else math.nan,
        float(t_res.max() / np.median(t_res)) if np.median(t_res) > 0 else math.nan,
        *sb,
        *mesh,
        float(np.var(avg)) / var_x if var_x > 0 else math.nan,
    ]
    return feats, diff


def crack_features(
    signals: np.ndarray,
    fs: float,
    shaft_hz: np.ndarray | float,
    teeth: int,
    *,
    samples_per_rev: int | None = None,
    difference: bool = False,
) -> np.ndarray | tuple[np.ndarray, np.ndarray]:
    """The crack features (:data:`CRACK_FEATURE_NAMES`, module docstring) of each record.

    Parameters
    ----------
    signals : array_like [shape=(n_records, n_samples)] or (n_samples,)
        Records of one sample rate [any unit; acceleration for the classifier].
    fs : float
        Sample rate [Hz].
    shaft_hz : float or array_like [shape=(n_records,)]
        Pinion (input) shaft speed of each record [Hz], constant over the record.
    teeth : int
        Pinion teeth z1.
    samples_per_rev : int, optional
        M of every record's TSA (default: :func:`samples_per_revolution` of each record's speed).
    difference : bool
        Also return each record's TSA difference signal (needs one M for all records).

    Returns
    -------
    numpy.ndarray [shape=(n_records, len(CRACK_FEATURE_NAMES))]
        NaN where a feature is undefined (a constant record, a harmonic above Nyquist).
    numpy.ndarray [shape=(n_records, M)]
        With ``difference``: the difference signals (Lebold et al. 2000) of the records' TSAs.

    Examples
    --------
    >>> fs, f = 20000.0, 25.0
    >>> t = np.arange(20000) / fs
    >>> x = np.sin(2 * np.pi * 36 * f * t) * (1 + 0.2 * np.cos(2 * np.pi * f * t))
    >>> F = crack_features(x, fs, f, 36)
    >>> i = CRACK_FEATURE_NAMES.index("sideband_ratio_1")
    >>> round(float(F[0, i]), 3)  # sidebands 0.1 + 0.1 of a unit mesh line
    0.2
    """
    a = np.asarray(signals, dtype=np.float64)
    if a.ndim == 1:
        a = a[None, :]
    if a.ndim != 2 or a.shape[1] < 2:
        raise SignalError(f"records must be a 2-D array (records x samples), got shape {a.shape}")
    if not np.all(np.isfinite(a)):
        raise SignalError("records contain NaN or inf")
    if not (math.isfinite(fs) and fs > 0):
        raise SignalError(f"fs must be in (0, inf) Hz, got {fs!r}")
    speeds = np.broadcast_to(np.asarray(shaft_hz, dtype=np.float64), (a.shape[0],))
    if not np.all(np.isfinite(speeds) & (speeds > 0)):
        raise SignalError("shaft speeds must be in (0, inf) Hz")
    z = int(teeth)
    t = time_indicators(a, axis=1, detrend_kind="constant")
    with np.errstate(divide="ignore"):
        log_rms = np.where(t.rms > 0, np.log10(np.where(t.rms > 0, t.rms, 1.0)), np.nan)
    head = np.column_stack([log_rms, t.kurtosis, t.skewness, t.crest_factor, t.impulse_factor])
    if difference and samples_per_rev is None:
        raise SignalError("difference signals need one samples_per_rev for every record")
    done = [
        _record_features(row - row.mean(), float(fs), float(f), z, samples_per_rev)
        for row, f in zip(a, speeds, strict=True)
    ]
    out = np.hstack([head, np.array([d[0] for d in done]), speeds[:, None]])
    if difference:
        return out, np.array([d[1] for d in done])
    return out


def _aligned_mean(diff: np.ndarray, spec: np.ndarray, iterations: int = 3) -> np.ndarray:
    """The unit-norm mean of the rows of ``diff``, each circularly shifted to best match it:
    started from each row's largest local energy (one tooth period), refined by
    cross-correlation with the running mean."""
    m = diff.shape[1]
    w = max(3, m // 36) | 1
    kernel = np.ones(w) / w
    half = w // 2
    local = np.array([np.convolve(np.r_[r[-half:], r, r[:half]], kernel, "valid") for r in diff**2])
    shifts = np.argmax(local, axis=1)
    for it in range(iterations + 1):
        t = np.mean([np.roll(r, -s) for r, s in zip(diff, shifts, strict=True)], axis=0)
        if it == iterations:
            break
        xc = np.fft.irfft(spec * np.conj(np.fft.rfft(t))[None, :], n=m, axis=1)
        shifts = np.argmax(xc, axis=1)
    norm_t = np.linalg.norm(t)
    return t / norm_t if norm_t > 0 else t


def fit_templates(
    diff: np.ndarray, shaft_hz: np.ndarray, *, bin_hz: float = 50.0 / 60.0, least: int = 5
) -> tuple[np.ndarray, np.ndarray]:
    """The crack's signature in the TSA difference signal, learnt from cracked records.

    The signature of a root crack keeps its shape from 5 to 50 % depth (correlation of the
    noise-free signatures above 0.97: ``benchmarks/bench_ideal_detector.py``) but not its
    position (the cracked tooth and the start angle are unknown) nor, across speeds, its
    angular extent (the structure's response is fixed in time). So the records are binned by
    speed (``bin_hz``, default 50 rpm) and, per bin of at least ``least`` records, the
    difference signals are aligned (each shifted to its largest local energy, then three rounds
    of cross-correlation with their running mean) and averaged.

    Parameters
    ----------
    diff : numpy.ndarray [shape=(n, M)]
        Difference signals of clearly cracked records.
    shaft_hz : numpy.ndarray [shape=(n,)]
        Their pinion speeds [Hz].

    Returns
    -------
    centres : numpy.ndarray [shape=(k,)]
        The speed bins' mean speeds [Hz].
    templates : numpy.ndarray [shape=(k, M)]
        Unit-norm templates.
    """
    d = np.asarray(diff, dtype=np.float64)
    f = np.asarray(shaft_hz, dtype=np.float64)
    if d.ndim != 2 or d.shape[0] != f.size or d.shape[0] < least:
        raise SignalError(f"templates need at least {least} difference signals with their speeds")
    bins = np.floor((f - f.min()) / bin_hz).astype(int)
    centres, temps = [], []
    for b in np.unique(bins):
        sel = bins == b
        if np.count_nonzero(sel) < least:
            continue
        centres.append(float(f[sel].mean()))
        temps.append(_aligned_mean(d[sel], np.fft.rfft(d[sel], axis=1)))
    if not temps:  # too few per bin: one template of all
        centres, temps = [float(f.mean())], [_aligned_mean(d, np.fft.rfft(d, axis=1))]
    return np.array(centres), np.array(temps)


def template_statistics(
    diff: np.ndarray, shaft_hz: np.ndarray, centres: np.ndarray, templates: np.ndarray
) -> np.ndarray:
    """The best match of each difference signal with the template of the nearest speed.

    A matched filter with unknown position (a generalised likelihood-ratio test over all
    circular shifts): ``template_snr`` is the largest circular cross-correlation over its
    robust noise level (median absolute value / 0.6745 over the shifts);
    ``template_correlation`` the same largest value over the signal's norm.

    Returns
    -------
    numpy.ndarray [shape=(n, 2)]
        Columns :data:`TEMPLATE_FEATURE_NAMES`.
    """
    d = np.asarray(diff, dtype=np.float64)
    f = np.asarray(shaft_hz, dtype=np.float64)
    k = np.argmin(np.abs(f[:, None] - np.asarray(centres)[None, :]), axis=1)
    xc = np.fft.irfft(
        np.fft.rfft(d, axis=1) * np.conj(np.fft.rfft(templates, axis=1))[k], n=d.shape[1], axis=1
    )
    best = xc.max(axis=1)
    noise = np.median(np.abs(xc), axis=1) / 0.6745
    norm_d = np.linalg.norm(d, axis=1)
    with np.errstate(divide="ignore", invalid="ignore"):
        return np.column_stack(
            [np.where(noise > 0, best / noise, np.nan), np.where(norm_d > 0, best / norm_d, np.nan)]
        )
