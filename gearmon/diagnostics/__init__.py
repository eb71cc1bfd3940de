"""Diagnostics on measured or simulated vibration signals: spectra, sidebands, TSA, indicators.

Submodules (each imported only when first used, so ``import gearmon.diagnostics`` stays cheap):

- :mod:`~gearmon.diagnostics.io`: reading CSV / ``.npy`` / Parquet signals, whole or in windows.
- :mod:`~gearmon.diagnostics.indicators`: time-domain indicators (RMS, kurtosis, crest factor...).
- :mod:`~gearmon.diagnostics.spectra`: amplitude spectrum, PSD, spectrogram, zoom, peaks.
- :mod:`~gearmon.diagnostics.averaging`, :mod:`~gearmon.diagnostics.averaged_envelope`:
  segment-averaged (Welch) spectrum and SES, in memory or streamed in bounded memory.
- :mod:`~gearmon.diagnostics.sidebands`: mesh harmonics and shaft sidebands, SER, SI, SLF.
- :mod:`~gearmon.diagnostics.tsa`: time-synchronous averaging; regular, residual, difference.
- :mod:`~gearmon.diagnostics.gear_metrics`: FM0, FM4, NA4, NB4, M6A, M8A, energy ratio.
- :mod:`~gearmon.diagnostics.relative`: relative increments against a healthy baseline.
- :mod:`~gearmon.diagnostics.trending`: indicators and gear metrics of a signal file, whole or
  per window in bounded memory, against a healthy baseline (what ``gearmon indicators`` runs).
- :mod:`~gearmon.diagnostics.xcorr`: normalised cross-correlation with lag.
- :mod:`~gearmon.diagnostics.synchronous_features`: pinion-synchronous features of a tooth crack
  from a record and its speed (the crack-severity classifier's input).
- :mod:`~gearmon.diagnostics.features`: the scikit-learn transformers ``IndicatorExtractor``,
  ``CrackFeatures`` and ``BearingFeatures``.
- :mod:`~gearmon.diagnostics.plots`: matplotlib figures.
- :mod:`~gearmon.diagnostics.envelope`, :mod:`~gearmon.diagnostics.kurtogram`,
  :mod:`~gearmon.diagnostics.bearing_diagnosis`: envelope analysis and bearing diagnosis;
  :mod:`~gearmon.diagnostics.bearing_features`: its evidence as a bearing-defect classifier's
  features.

The diagnostics never import :mod:`gearmon.simulator`.

Every name is one thing whatever the import order: a submodule name (``envelope``,
``kurtogram``, ``gear_metrics``, ...) is always the submodule, even before it has been imported,
and no exported function shares a submodule's name (the envelope function is
``hilbert_envelope``, the kurtogram ``fast_kurtogram``, the gear metrics of a signal
``gear_metrics_from_signal``).
"""

from __future__ import annotations

import importlib

#: public name -> submodule that defines it
_EXPORTS: dict[str, str] = {
    # io
    "Signal": "io",
    "SignalStream": "io",
    "read_signal": "io",
    "iter_windows": "io",
    "open_signal": "io",
    "check_band": "io",
    # indicators
    "Indicators": "indicators",
    "time_indicators": "indicators",
    "INDICATOR_NAMES": "indicators",
    # spectra
    "Spectrum": "spectra",
    "amplitude_spectrum": "spectra",
    "psd": "spectra",
    "spectrogram": "spectra",
    "zoom": "spectra",
    "find_peaks": "spectra",
    # averaging
    "averaged_spectrum": "averaging",
    "stream_spectrum": "averaging",
    "averaged_envelope_spectrum": "averaged_envelope",
    "stream_envelope_spectrum": "averaged_envelope",
    # sidebands
    "sideband_analysis": "sidebands",
    "SidebandAnalysis": "sidebands",
    # tsa
    "synchronous_average": "tsa",
    "SynchronousAverage": "tsa",
    # gear metrics
    "GearMetrics": "gear_metrics",
    "gear_metrics_from_signal": "gear_metrics",
    "metrics_from_average": "gear_metrics",
    # indicators of a signal file, whole or per window, against a baseline
    "FileIndicators": "trending",
    "file_indicators": "trending",
    # relative, xcorr
    "relative_increment": "relative",
    "cross_correlation": "xcorr",
    "CrossCorrelation": "xcorr",
    # features (imports scikit-learn)
    "IndicatorExtractor": "features",
    "CrackFeatures": "features",
    "BearingFeatures": "features",
    "crack_features": "synchronous_features",
    # envelope analysis and bearing diagnosis (another module set)
    "EnvelopeOptions": "envelope",
    "hilbert_envelope": "envelope",
    "squared_envelope_spectrum": "envelope",
    "fast_kurtogram": "kurtogram",
    "diagnose_bearing": "bearing_diagnosis",
}

#: the public submodules: as package attributes these names are always the submodule
_SUBMODULES: tuple[str, ...] = (
    "averaged_envelope",
    "averaging",
    "bearing_diagnosis",
    "bearing_features",
    "bearing_signals",
    "envelope",
    "envelope_plots",
    "features",
    "gear_metrics",
    "indicators",
    "io",
    "kurtogram",
    "plots",
    "prewhitening",
    "relative",
    "sidebands",
    "spectra",
    "synchronous_features",
    "trending",
    "tsa",
    "xcorr",
)

__all__ = sorted(_EXPORTS)


def __getattr__(name: str):
    if name in _SUBMODULES:  # importing a submodule binds it as the package attribute
        return importlib.import_module(f"gearmon.diagnostics.{name}")
    module = _EXPORTS.get(name)
    if module is None:
        raise AttributeError(f"module 'gearmon.diagnostics' has no attribute {name!r}")
    try:
        mod = importlib.import_module(f"gearmon.diagnostics.{module}")
    except ModuleNotFoundError as exc:
        if exc.name == f"gearmon.diagnostics.{module}":
            raise AttributeError(
                f"gearmon.diagnostics.{name} is not available (module {module}.py is missing)"
            ) from None
        raise
    value = getattr(mod, name)
    globals()[name] = value
    return value


def __dir__() -> list[str]:
    return sorted(set(globals()) | set(__all__) | set(_SUBMODULES))
