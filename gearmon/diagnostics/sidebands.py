"""Mesh harmonics and their sidebands k fm +- n f: amplitudes, SER, sideband index and level factor.

A spur pair with pinion (input) shaft frequency f1 and teeth (z1, z2) meshes at fm = z1 f1; the
gear shaft turns at f2 = f1 z1 / z2. A local tooth fault modulates the mesh vibration once per
revolution of its shaft, which puts sidebands at k fm +- n f1 (pinion) or k fm +- n f2 (gear)
around each mesh harmonic k (seed 003; Randall 1982). Other modulations (a load fluctuating at
10 Hz in seed 000's variable-load case, beside the 25 Hz pinion-fault sidebands) are analysed
at once by passing their frequencies as ``modulations``.

Each expected line is read from the amplitude spectrum (:mod:`gearmon.diagnostics.spectra`) as
the largest bin within ``tolerance_hz`` of its expected frequency, interpolated (scalloping
corrected). The default tolerance is two bins, capped at 0.4 times the smallest modulation
frequency so that a search never reaches the neighbouring sideband.

Indicators (per modulation source, on the spectrum of the signal given, usually a TSA):

- **SER**, sideband energy ratio (Hanna et al. 2011): the sum of the amplitudes of the first
  ``sidebands`` sidebands on each side of mesh harmonic k divided by the amplitude of that
  harmonic (six sidebands, n = 1..3, in the original). Reported per harmonic; ``ser`` is that
  of the fundamental.
- **SI**, sideband index (Zakrajsek, Townsend & Decker 1993; Lebold et al. 2000): the mean of
  the two first-order sidebands about the fundamental mesh frequency, (A(fm - f) + A(fm + f)) / 2
  [signal units].
- **SLF**, sideband level factor (Lebold et al. 2000): the sum of the two first-order sidebands
  about the fundamental divided by the standard deviation of the signal, (A(fm - f) +
  A(fm + f)) / std(x) [-].

References
----------
Hanna, J., Hatch, C., Kalb, M., Weiss, A. & Luo, H. (2011). Detection of wind turbine gear tooth
defects using sideband energy ratio. China Wind Power 2011, Beijing (GE Bently Nevada).
Zakrajsek, J. J., Townsend, D. P. & Decker, H. J. (1993). An analysis of gear fault detection
methods as applied to pitting fatigue failure data. NASA TM-105950.
Lebold, M., McClintic, K., Campbell, R., Byington, C. & Maynard, K. (2000). Review of vibration
analysis methods for gearbox diagnostics and prognostics. Proc. 54th MFPT Society Meeting,
623-634.
Randall, R. B. (1982). A new method of modeling gear faults. J. Mech. Des. 104(2), 259-267.
doi:10.1115/1.3256334
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from gearmon.core.kinematics import gear_frequencies
from gearmon.diagnostics.io import check_duration
from gearmon.diagnostics.spectra import Spectrum, amplitude_spectrum, peak_near
from gearmon.errors import SignalError, check_positive

__all__ = ["Line", "SidebandAnalysis", "sideband_analysis", "sideband_lines"]


@dataclass(frozen=True)
class Line:
    """One expected spectral line and what was found near it.

    Attributes
    ----------
    harmonic : int
        Mesh harmonic k (1 = fm).
    source : str
        ``"mesh"`` for the harmonic itself, ``"pinion"``, ``"gear"`` or ``"mod <f> Hz"``.
    order : int
        Signed sideband order n (0 for the harmonic).
    expected_hz : float
        k fm + n f [Hz].
    frequency_hz : float
        Interpolated frequency of the largest bin within the tolerance [Hz].
    amplitude : float
        Its amplitude [signal units].
    """

    harmonic: int
    source: str
    order: int
    expected_hz: float
    frequency_hz: float
    amplitude: float


@dataclass(frozen=True)
class SidebandAnalysis:
    """Mesh harmonics, sidebands and the sideband indicators of one signal.

    Attributes
    ----------
    mesh_hz, pinion_hz, gear_hz : float
        Mesh and shaft frequencies [Hz].
    modulations : dict of str to float
        Modulation sources analysed and their frequencies [Hz] (``pinion``, ``gear``, extra).
    lines : tuple of Line
        Harmonics (``source == "mesh"``) then sidebands.
    ser : dict of str to float
        SER of the fundamental per source.
    ser_by_harmonic : dict of str to tuple of float
        SER of each harmonic (k = 1, 2, ...) per source.
    sideband_index : dict of str to float
        SI per source [signal units].
    sideband_level_factor : dict of str to float
        SLF per source [-].
    tolerance_hz : float
        Search half-width used [Hz].
    spectrum : Spectrum
        The amplitude spectrum the lines were read from.
    """

    mesh_hz: float
    pinion_hz: float
    gear_hz: float
    modulations: dict[str, float]
    lines: tuple[Line, ...]
    ser: dict[str, float]
    ser_by_harmonic: dict[str, tuple[float, ...]]
    sideband_index: dict[str, float]
    sideband_level_factor: dict[str, float]
    tolerance_hz: float
    spectrum: Spectrum

    def harmonics(self) -> tuple[Line, ...]:
        """The mesh-harmonic lines (k = 1, 2, ...)."""
        return tuple(ln for ln in self.lines if ln.source == "mesh")

    def line(self, harmonic: int, source: str = "mesh", order: int = 0) -> Line:
        """The line k fm + n f of ``source``."""
        for ln in self.lines:
            if (ln.harmonic, ln.source, ln.order) == (harmonic, source, order):
                return ln
        raise SignalError(f"no line for harmonic {harmonic}, source {source!r}, order {order}")

    def to_frame(self):
        """All lines as a pandas DataFrame, one row per line."""
        import pandas as pd

        return pd.DataFrame([ln.__dict__ for ln in self.lines])

    def as_dict(self) -> dict:
        """JSON-ready summary: frequencies, lines and indicators."""
        return {
            "mesh_hz": self.mesh_hz,
            "pinion_hz": self.pinion_hz,
            "gear_hz": self.gear_hz,
            "modulations_hz": dict(self.modulations),
            "tolerance_hz": self.tolerance_hz,
            "lines": [dict(ln.__dict__) for ln in self.lines],
            "ser": dict(self.ser),
            "ser_by_harmonic": {k: list(v) for k, v in self.ser_by_harmonic.items()},
            "sideband_index": dict(self.sideband_index),
            "sideband_level_factor": dict(self.sideband_level_factor),
        }


def sideband_analysis(
    x: np.ndarray,
    fs: float,
    *,
    shaft_hz: float,
    teeth: tuple[int, int],
    harmonics: int = 3,
    sidebands: int = 3,
    modulations: tuple[float, ...] = (),
    tolerance_hz: float | None = None,
    window: str = "hann",
) -> SidebandAnalysis:
    """Read mesh harmonics and sidebands from the amplitude spectrum of ``x``.

    Parameters
    ----------
    x : array_like [shape=(n,)]
        Signal [any unit] (raw, or better a TSA of the shaft of interest).
    fs : float
        Sampling rate [Hz].
    shaft_hz : float
        Input (pinion) shaft rotation frequency [Hz].
    teeth : (int, int)
        Teeth (z1, z2) of the pinion and the gear.
    harmonics : int
        Mesh harmonics analysed, k = 1..harmonics (those with lines above Nyquist are dropped).
    sidebands : int
        Sideband orders n = 1..sidebands on each side.
    modulations : tuple of float
        Further modulation frequencies [Hz] analysed like the shafts (e.g. a 10 Hz load).
    tolerance_hz : float, optional
        Search half-width around each expected line [Hz] (default two bins, see module doc).
    window : str
        Spectrum window (see :data:`gearmon.diagnostics.spectra.WINDOWS`).

    Returns
    -------
    SidebandAnalysis

    References
    ----------
    Hanna et al. (2011) for SER; Zakrajsek, Townsend & Decker (1993), NASA TM-105950, and Lebold
    et al. (2000) for SI and SLF.

    Examples
    --------
    A 900 Hz mesh tone amplitude-modulated 20 % by the 25 Hz pinion shaft:

    >>> fs = 10_000.0
    >>> t = np.arange(20_000) / fs
    >>> x = (1 + 0.2 * np.cos(2 * np.pi * 25 * t)) * np.cos(2 * np.pi * 900 * t)
    >>> r = sideband_analysis(x, fs, shaft_hz=25.0, teeth=(36, 90), harmonics=1)
    >>> round(r.ser["pinion"], 4), round(r.sideband_index["pinion"], 4)
    (0.2, 0.1)
    """
    a = np.asarray(x, dtype=np.float64)
    if a.ndim != 1:
        raise SignalError(f"sideband analysis takes a 1-D signal, got shape {a.shape}")
    return sideband_lines(
        amplitude_spectrum(a, fs, window=window),
        std=float(np.std(a)),
        shaft_hz=shaft_hz,
        teeth=teeth,
        harmonics=harmonics,
        sidebands=sidebands,
        modulations=modulations,
        tolerance_hz=tolerance_hz,
    )


def sideband_lines(
    spec: Spectrum,
    *,
    std: float,
    shaft_hz: float,
    teeth: tuple[int, int],
    harmonics: int = 3,
    sidebands: int = 3,
    modulations: tuple[float, ...] = (),
    tolerance_hz: float | None = None,
) -> SidebandAnalysis:
    """Read mesh harmonics and sidebands from a given amplitude spectrum (see :func:`sideband_analysis`).

    For a spectrum that is not that of one whole signal, e.g. the segment-averaged spectrum of
    :mod:`gearmon.diagnostics.averaging`; the resolution requirement (two periods of the slowest
    modulation) applies to the analysed length ``spec.n_samples / spec.fs``.

    Parameters
    ----------
    spec : Spectrum
        One-sided amplitude spectrum (:func:`gearmon.diagnostics.spectra.amplitude_spectrum`).
    std : float
        Standard deviation of the signal [signal units], the denominator of the SLF.
    shaft_hz, teeth, harmonics, sidebands, modulations, tolerance_hz
        As in :func:`sideband_analysis`.

    Returns
    -------
    SidebandAnalysis

    References
    ----------
    As :func:`sideband_analysis`.
    """
    fs = spec.fs
    f = gear_frequencies(shaft_hz, teeth)
    fm, f1, f2 = f["mesh_hz"], f["pinion_shaft_hz"], f["gear_shaft_hz"]
    nyq = fs / 2.0
    if fm + f1 >= nyq:
        raise SignalError(
            f"mesh frequency {fm:g} Hz and its first sidebands are not below the Nyquist "
            f"frequency {nyq:g} Hz (fs {fs:g} Hz)"
        )
    sources = {"pinion": f1, "gear": f2}
    for fmod in modulations:
        v = check_positive("modulation frequency [Hz]", fmod, error=SignalError)
        sources[f"mod {v:g} Hz"] = v
    if int(harmonics) < 1 or int(sidebands) < 1:
        raise SignalError(f"harmonics and sidebands must be >= 1, got {harmonics}, {sidebands}")
    slowest = min(sources.values())
    check_duration(
        spec.n_samples / fs,
        2.0 / slowest,
        what=f"two periods of the slowest modulation ({slowest:g} Hz) needed to resolve its sidebands",
    )
    tol = 2.0 * spec.resolution_hz if tolerance_hz is None else float(tolerance_hz)
    tol = min(tol, 0.4 * slowest)

    lines: list[Line] = []
    kmax = int(harmonics)
    while kmax > 1 and kmax * fm + f1 >= nyq:
        kmax -= 1

    def read(k: int, src: str, n: int, fexp: float) -> Line:
        fr, am = peak_near(spec, fexp, tol)
        return Line(k, src, n, fexp, fr, am)

    carriers = {k: read(k, "mesh", 0, k * fm) for k in range(1, kmax + 1)}
    lines.extend(carriers.values())
    ser_h: dict[str, tuple[float, ...]] = {}
    si: dict[str, float] = {}
    slf: dict[str, float] = {}
    for src, fmod in sources.items():
        sers = []
        for k in range(1, kmax + 1):
            total = 0.0
            for n in range(1, int(sidebands) + 1):
                for sign in (-1, 1):
                    fexp = k * fm + sign * n * fmod
                    if 0 < fexp < nyq:
                        ln = read(k, src, sign * n, fexp)
                        lines.append(ln)
                        total += ln.amplitude
            carrier = carriers[k].amplitude
            sers.append(total / carrier if carrier > 0 else float("nan"))
        ser_h[src] = tuple(sers)
        lo = next(ln for ln in lines if (ln.harmonic, ln.source, ln.order) == (1, src, -1))
        hi = next(ln for ln in lines if (ln.harmonic, ln.source, ln.order) == (1, src, 1))
        si[src] = 0.5 * (lo.amplitude + hi.amplitude)
        slf[src] = (lo.amplitude + hi.amplitude) / std if std > 0 else float("nan")
    return SidebandAnalysis(
        mesh_hz=fm,
        pinion_hz=f1,
        gear_hz=f2,
        modulations=sources,
        lines=tuple(lines),
        ser={k: v[0] for k, v in ser_h.items()},
        ser_by_harmonic=ser_h,
        sideband_index=si,
        sideband_level_factor=slf,
        tolerance_hz=tol,
        spectrum=spec,
    )
