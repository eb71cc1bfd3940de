"""Bearing-defect features of a record: the envelope evidence of the bearing diagnosis, as numbers.

The features a bearing-defect classifier learns from are the evidence
:func:`gearmon.diagnostics.bearing_diagnosis.diagnose_bearing` weighs, kept per strategy instead
of thresholded into one call: for each default strategy (CPW full band, the guarded kurtogram
band of the AR residual, two CPW bands) and each fault family (BPFO, BPFI, 2 BSF), the family's
score, the harmonics and sidebands found, and the signal-to-floor ratio of its first two
harmonics [dB]; then each family's agreement (strategies detecting it) and combined score; then
the kurtosis and crest factor of the signal and the kurtosis of its AR residual.

Every feature is a ratio or a count: none depends on the signal's unit, gain or level, which
is what lets a model trained on simulated records be applied to a measured one (the sensor's
sensitivity, the housing's transfer and the machine's other vibration differ; the fault's
periodicity relative to its own spectrum's floor is what carries over). Line ratios are
clipped to [-10, 40] dB; a family the spectrum cannot show (its fundamental too close to 0 Hz
or its second harmonic above the band) gives NaN, which the gradient-boosted trees take
natively.

References
----------
Randall, R. B. & Antoni, J. (2011). Rolling element bearing diagnostics - a tutorial. MSSP 25(2),
485-520. doi:10.1016/j.ymssp.2010.07.017
Smith, W. A. & Randall, R. B. (2015). MSSP 64-65, 100-131. doi:10.1016/j.ymssp.2015.04.021
"""

from __future__ import annotations

import numpy as np

from gearmon.core.kinematics import BearingFrequencies
from gearmon.diagnostics.bearing_diagnosis import FAULTS, diagnose_bearing
from gearmon.diagnostics.envelope import EnvelopeOptions, linear_prediction_residual
from gearmon.diagnostics.indicators import time_indicators
from gearmon.errors import check_positive

__all__ = ["BEARING_FEATURE_NAMES", "STRATEGY_NAMES", "bearing_features"]

#: the strategies of :func:`~gearmon.diagnostics.bearing_diagnosis.default_strategies`, in order
STRATEGY_NAMES = ("cpw-full", "ar-kurtogram", "cpw-mid", "cpw-high")
_PER_FAMILY = ("score", "harmonics", "sidebands", "h1_snr_db", "h2_snr_db")
#: the feature names, in column order
BEARING_FEATURE_NAMES = (
    *(f"{s}_{f}_{k}" for s in STRATEGY_NAMES for f in FAULTS for k in _PER_FAMILY),
    *(f"{f}_agreement" for f in FAULTS),
    *(f"{f}_score" for f in FAULTS),
    "kurtosis",
    "crest_factor",
    "residual_kurtosis",
)
#: range of the line-to-floor ratios [dB]
SNR_RANGE_DB = (-10.0, 40.0)


def bearing_features(
    x: np.ndarray, fs: float, shaft_hz: float, bearing: BearingFrequencies
) -> np.ndarray:
    """The features :data:`BEARING_FEATURE_NAMES` of one record.

    Parameters
    ----------
    x : ndarray, shape (n,)
        Vibration signal [any unit].
    fs : float
        Sample rate [Hz].
    shaft_hz : float
        Speed of the shaft carrying the inner race [Hz].
    bearing : BearingFrequencies
        Kinematic multipliers (:func:`gearmon.core.kinematics.bearing_frequencies`).

    Returns
    -------
    ndarray, shape (len(BEARING_FEATURE_NAMES),)

    References
    ----------
    Randall & Antoni (2011), sections 2 and 5.
    """
    fs = check_positive("fs [Hz]", fs)
    shaft_hz = check_positive("shaft speed [Hz]", shaft_hz)
    x = np.asarray(x, dtype=np.float64)
    residual = linear_prediction_residual(x)  # once: the diagnosis's AR strategy uses it too
    diag = diagnose_bearing(
        x, fs, options=EnvelopeOptions(bearing=bearing, shaft_hz=shaft_hz), residual=residual
    )
    by_name = {s.name: s for s in diag.strategies}
    out: list[float] = []
    lo, hi = SNR_RANGE_DB
    for name in STRATEGY_NAMES:
        fams = {f.family: f for f in by_name[name].families}
        for fam in FAULTS:
            ev = fams[fam]
            if ev.unobservable:
                out.extend([np.nan] * len(_PER_FAMILY))
                continue
            snr = {ln.harmonic: ln.snr_db for ln in ev.lines if ln.kind == "harmonic"}
            out.extend(
                [
                    ev.score,
                    ev.harmonics_found,
                    ev.sidebands_found,
                    *(float(np.clip(snr.get(k, np.nan), lo, hi)) for k in (1, 2)),
                ]
            )
    out.extend(float(diag.agreement[f]) for f in FAULTS.values())
    out.extend(float(diag.scores[f]) for f in FAULTS.values())
    ind = time_indicators(x - x.mean())
    res = time_indicators(residual)
    out.extend([ind.kurtosis, ind.crest_factor, res.kurtosis])
    return np.asarray(out, dtype=np.float64)
