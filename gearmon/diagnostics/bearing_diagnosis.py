"""Bearing diagnosis from squared envelope spectra: outer, inner, element or none, with evidence.

The call is made from thresholded evidence, never from the largest line alone.

Evidence for one family (BPFO, BPFI or 2 BSF) in one squared envelope spectrum (SES):

1. **Comb search with slip.** Rolling elements slip, so the true fault frequency is f' = f0 (1 + s)
   with |s| <= ``slip`` (default 2 %). For every candidate f' on a grid finer than a bin, the
   harmonics k f' (k = 1..``harmonics``) are read (largest bin within +- max(2 bins, 0.3 % of k f'))
   and f' is the candidate maximising sum_k clip(SNR_k, 0, 20 dB), so one strong stray line cannot
   outweigh a consistent family.
2. **Noise floor.** ``SNR = 20 log10(line / floor)``, the floor being the median of the SES over
   k f0 +- f0 / 2 (the median ignores the few bins of lines). A harmonic is *found* when its
   SNR >= ``snr_db`` (default 10 dB: for Gaussian noise a bin exceeds its local median by 10 dB
   with probability about 1e-3).
3. **Sidebands.** For BPFI the lines at k f' +- f_shaft (the defect passes through the load zone
   once a revolution); for 2 BSF at k f' +- FTF' (the ball goes round with the cage), FTF' = FTF f' / f0;
   read within +- max(2 bins, 2 % of the spacing) and *found* at the same SNR threshold; a
   sideband counts only beside a harmonic that is itself found (modulation sidebands come with
   their carrier).
4. **Shared lines.** Some lines belong to two families (for the SKF 6205, 3 BPFO = 10.75 x and
   2 BPFI = 10.83 x shaft; 4 BPFO is 1.4 % from 3 x 2 BSF). Families are taken strongest first
   (summed SNR of their found harmonics); a detected family claims its harmonic lines and n f' up
   to twice the harmonics searched, each also +- f_shaft, and a claimed line does not count for a later family
   (:func:`resolve_shared`).
5. **Family detected** when at least two harmonics are found, or the fundamental and at least
   two sidebands (of any harmonic) are found. Its score is the sum of the clipped SNR [dB] of the
   harmonics found plus half that of the sidebands found.

Combination over strategies (:func:`diagnose_bearing`): the SES is computed for several
pre-processing and band choices (:func:`default_strategies`): ``cpw-full``, cepstral
pre-whitening and the full band (the best openConMo method); ``ar-kurtogram``, the fast-kurtogram
band of the AR residual, guarded (at least :func:`~gearmon.diagnostics.kurtogram.bearing_min_bandwidth`
wide, not the full band, 3/4 below the anti-aliasing roll-off); ``cpw-mid`` and ``cpw-high``,
pre-whitening with the bands [fs/8, 5 fs/16] and [5 fs/16, roll-off]. A family is *confirmed* when it is detected in at least ``min_agreement`` (default 2)
strategies, and its score is its mean score over those strategies. The call is the confirmed
family with the highest score (``outer`` for BPFO, ``inner`` for BPFI, ``element`` for 2 BSF), or
``none``; but ``undetermined`` when no family is confirmed and some family cannot be seen in any
strategy's spectrum (:func:`family_observability`: its fundamental within
:data:`~gearmon.diagnostics.envelope.MIN_LINE_BINS` bins of 0 Hz, or its second harmonic, and its
sidebands, above the spectrum): ``none`` then would claim a healthy bearing that was never
checked. The reasons are in the ``unobservable`` of :class:`BearingDiagnosis`. Requiring
agreement guards against a chance alignment in one spectrum; the multiple strategies guard
against one band missing the resonance.

References
----------
Randall, R. B. & Antoni, J. (2011). Rolling element bearing diagnostics - a tutorial. MSSP 25(2),
485-520, sections 2 and 5. doi:10.1016/j.ymssp.2010.07.017

Smith, W. A. & Randall, R. B. (2015). Rolling element bearing diagnostics using the Case Western
Reserve University data: a benchmark study. MSSP 64-65, 100-131. doi:10.1016/j.ymssp.2015.04.021

Borghesani, P. et al. (2013). MSSP 36(2), 370-384. doi:10.1016/j.ymssp.2012.11.001
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace

import numpy as np

from gearmon.core.kinematics import BearingFrequencies
from gearmon.diagnostics.envelope import (
    MIN_SIDEBAND_BINS,
    EnvelopeOptions,
    EnvelopeResult,
    family_frequencies,
    line_observability,
    linear_prediction_residual,
    squared_envelope_spectrum,
)
from gearmon.diagnostics.kurtogram import (
    bearing_min_bandwidth,
    fast_kurtogram,
    rolloff_frequency,
    select_band,
)
from gearmon.errors import ParameterError, check_integer, check_positive

__all__ = [
    "BearingDiagnosis",
    "FamilyEvidence",
    "Line",
    "StrategyEvidence",
    "default_strategies",
    "diagnose_bearing",
    "evaluate_ses",
    "family_evidence",
    "family_observability",
    "resolve_shared",
]

#: family name in the SES -> fault called
FAULTS = {"bpfo": "outer", "bpfi": "inner", "bsf2": "element"}
SNR_CLIP_DB = 20.0


@dataclass(frozen=True)
class Line:
    """A line searched for: ``kind`` ('harmonic', 'lower', 'upper'), order k, where, how strong."""

    kind: str
    harmonic: int
    expected_hz: float
    frequency_hz: float
    amplitude: float
    snr_db: float
    found: bool
    shared: bool = False

    @property
    def counted(self) -> bool:
        """Found and not explained by a stronger family."""
        return self.found and not self.shared


@dataclass(frozen=True)
class FamilyEvidence:
    """Evidence for one fault family in one SES.

    Attributes
    ----------
    family : str
        ``bpfo``, ``bpfi`` or ``bsf2``.
    fault : str
        ``outer``, ``inner`` or ``element``.
    nominal_hz : float
        Kinematic fault frequency (no slip) [Hz].
    fundamental_hz : float
        Fundamental f' found by the comb search [Hz].
    lines : tuple of Line
        Harmonics then sidebands.
    harmonics_found, sidebands_found : int
    detected : bool
    score : float
        Sum of the clipped SNR [dB] of the harmonics found plus half that of the sidebands found.
    unobservable : str
        Why this spectrum cannot show the family (:func:`family_observability`; no line is then
        searched), or ``""``.
    """

    family: str
    fault: str
    nominal_hz: float
    fundamental_hz: float
    lines: tuple[Line, ...]
    harmonics_found: int
    sidebands_found: int
    detected: bool
    score: float
    unobservable: str = ""

    def to_dict(self) -> dict:
        """JSON-ready form."""
        return {
            "family": self.family,
            "fault": self.fault,
            "nominal_hz": self.nominal_hz,
            "fundamental_hz": self.fundamental_hz,
            "harmonics_found": self.harmonics_found,
            "sidebands_found": self.sidebands_found,
            "detected": self.detected,
            "score": self.score,
            "unobservable": self.unobservable or None,
            "lines": [
                {
                    "kind": ln.kind,
                    "harmonic": ln.harmonic,
                    "expected_hz": ln.expected_hz,
                    "frequency_hz": ln.frequency_hz,
                    "amplitude": ln.amplitude,
                    "snr_db": ln.snr_db if np.isfinite(ln.snr_db) else None,
                    "found": ln.found,
                    "shared": ln.shared,
                }
                for ln in self.lines
            ],
        }


def _read(freq: np.ndarray, amp: np.ndarray, f: float, tol: float) -> tuple[float, float]:
    df = freq[1] - freq[0]
    i0 = max(int(np.ceil((f - tol) / df)), 0)
    i1 = min(int(np.floor((f + tol) / df)) + 1, freq.size)
    if i1 <= i0:
        return f, 0.0
    i = i0 + int(np.argmax(amp[i0:i1]))
    return float(freq[i]), float(amp[i])


def _floor(freq: np.ndarray, amp: np.ndarray, f: float, half_width: float) -> float:
    sel = (freq >= f - half_width) & (freq <= f + half_width) & (freq > 0)
    return float(np.median(amp[sel])) if np.any(sel) else float("nan")


def _snr_db(a: float, floor: float) -> float:
    if not (floor > 0) or not (a > 0):
        return float("-inf") if floor > 0 else float("nan")
    return float(20.0 * np.log10(a / floor))


def family_observability(
    ses: EnvelopeResult, nominal_hz: float, sideband_hz: float, *, slip: float = 0.02
) -> str:
    """Why ``ses`` cannot show a fault family, or ``""`` when it can.

    A family is detected from two harmonics, or from its fundamental and two sidebands
    (:func:`family_evidence`), so it can be seen when its fundamental is readable and either its
    second harmonic or a sideband pair is (:func:`~gearmon.diagnostics.envelope.line_observability`,
    with the slip; sidebands at least
    :data:`~gearmon.diagnostics.envelope.MIN_SIDEBAND_BINS` bins apart).

    Examples
    --------
    >>> import numpy as np
    >>> from gearmon.diagnostics.envelope import EnvelopeResult
    >>> f = np.arange(0, 200.5, 0.5)  # a 2 s record, the SES up to 200 Hz
    >>> ses = EnvelopeResult((0.0, 500.0), 1000.0, "none", f, np.ones_like(f), (), ())
    >>> family_observability(ses, 107.4, 0.0)
    'its 2nd harmonic 219.1 Hz is above the spectrum (up to 200 Hz) and it has no sidebands'
    >>> family_observability(ses, 60.0, 30.0)
    ''
    """
    df = ses.resolution_hz
    top = float(ses.frequency[-1])
    f_hi = nominal_hz * (1 + slip)
    why = line_observability(nominal_hz * (1 - slip), df, top) or line_observability(f_hi, df, top)
    if why:
        return f"its fundamental {nominal_hz:.4g} Hz is {why}"
    second = line_observability(2 * f_hi, df, top)
    if not second:
        return ""
    if sideband_hz <= 0:
        return f"its 2nd harmonic {2 * f_hi:.4g} Hz is {second} and it has no sidebands"
    if sideband_hz < MIN_SIDEBAND_BINS * df:
        return (
            f"its 2nd harmonic {2 * f_hi:.4g} Hz is {second} and its sidebands "
            f"({sideband_hz:.4g} Hz apart) are within {MIN_SIDEBAND_BINS} resolution bins"
        )
    upper = line_observability(f_hi + sideband_hz, df, top)
    if upper:
        return f"its 2nd harmonic {2 * f_hi:.4g} Hz and its upper sideband are {second}"
    return ""


def family_evidence(
    ses: EnvelopeResult,
    family: str,
    nominal_hz: float,
    sideband_hz: float,
    *,
    harmonics: int = 3,
    slip: float = 0.02,
    snr_db: float = 10.0,
) -> FamilyEvidence:
    """Evidence for one fault family in one SES (rule in the module docstring).

    Parameters
    ----------
    ses : EnvelopeResult
        Squared envelope spectrum; it must extend to at least ``harmonics`` x the fault frequency.
    family : str
        ``bpfo``, ``bpfi`` or ``bsf2``.
    nominal_hz : float
        Kinematic fault frequency [Hz].
    sideband_hz : float
        Expected sideband spacing [Hz] (0 for none).
    harmonics : int
        Harmonics searched.
    slip : float
        Largest relative deviation of the fault frequency from ``nominal_hz``.
    snr_db : float
        Detection threshold over the local median floor [dB].

    References
    ----------
    The comb search, noise floor and detection rule are this module's own (module docstring),
    built on the fault signatures of
    Randall, R. B. & Antoni, J. (2011). MSSP 25(2), 485-520. doi:10.1016/j.ymssp.2010.07.017
    """
    freq, amp = ses.frequency, ses.amplitude
    df = float(freq[1] - freq[0])
    f0 = check_positive("fault frequency [Hz]", nominal_hz)
    floors = [_floor(freq, amp, k * f0, f0 / 2.0) for k in range(1, harmonics + 1)]

    def tol(f: float) -> float:
        return max(2.0 * df, 0.003 * f)

    step = df / (2.0 * harmonics)
    cands = np.arange(f0 * (1 - slip), f0 * (1 + slip) + step, step)
    best_f, best_obj = f0, -np.inf
    for fc in cands:
        obj = 0.0
        for k in range(1, harmonics + 1):
            _, a = _read(freq, amp, k * fc, tol(k * fc))
            obj += float(np.clip(_snr_db(a, floors[k - 1]), 0.0, SNR_CLIP_DB))
        if obj > best_obj + 1e-9:
            best_f, best_obj = float(fc), obj
    lines: list[Line] = []
    for k in range(1, harmonics + 1):
        fk, a = _read(freq, amp, k * best_f, tol(k * best_f))
        s = _snr_db(a, floors[k - 1])
        lines.append(Line("harmonic", k, k * best_f, fk, a, s, bool(s >= snr_db)))
    if sideband_hz > 0:
        spacing = sideband_hz * (best_f / f0 if family == "bsf2" else 1.0)
        for k in range(1, harmonics + 1):
            centre = lines[k - 1].frequency_hz
            for kind, sgn in (("lower", -1.0), ("upper", 1.0)):
                fe = centre + sgn * spacing
                fk, a = _read(freq, amp, fe, max(2.0 * df, 0.02 * spacing))
                s = _snr_db(a, floors[k - 1])
                lines.append(Line(kind, k, fe, fk, a, s, bool(s >= snr_db)))
    return _tally(family, f0, best_f, tuple(lines))


def _tally(family: str, f0: float, best_f: float, lines: tuple[Line, ...]) -> FamilyEvidence:
    h = [ln for ln in lines if ln.kind == "harmonic" and ln.counted]
    carriers = {ln.harmonic for ln in h}
    sb = [ln for ln in lines if ln.kind != "harmonic" and ln.counted and ln.harmonic in carriers]
    fund = any(ln.harmonic == 1 for ln in h)
    detected = len(h) >= 2 or (fund and len(sb) >= 2)
    score = sum(ln.snr_db for ln in h) + 0.5 * sum(ln.snr_db for ln in sb)
    return FamilyEvidence(
        family=family,
        fault=FAULTS[family],
        nominal_hz=f0,
        fundamental_hz=best_f,
        lines=lines,
        harmonics_found=len(h),
        sidebands_found=len(sb),
        detected=detected,
        score=float(score) if detected else 0.0,
    )


def _strength(ev: FamilyEvidence) -> float:
    return sum(ln.snr_db for ln in ev.lines if ln.kind == "harmonic" and ln.found)


def resolve_shared(
    families: tuple[FamilyEvidence, ...], shaft_hz: float, *, tolerance_hz: float
) -> tuple[FamilyEvidence, ...]:
    """Do not count a line that a stronger detected family already explains.

    Families are taken in decreasing order of the summed SNR of their found harmonics; each
    detected family claims its harmonics (the lines found, else k f') and n f' up to twice the
    harmonics searched, each also +- f_shaft; a line of a
    later family within ``tolerance_hz`` (or 0.3 %) of a claimed frequency is marked ``shared``
    and the later family is tallied again without it.

    References
    ----------
    This package's own rule (a line explained by a stronger family is not evidence for another);
    no published reference.
    """
    order = sorted(range(len(families)), key=lambda i: -_strength(families[i]))
    claimed: list[float] = []
    out: list[FamilyEvidence | None] = [None] * len(families)
    for i in order:
        ev = families[i]
        if claimed and not ev.unobservable:
            cl = np.asarray(claimed)
            lines = tuple(
                Line(
                    ln.kind,
                    ln.harmonic,
                    ln.expected_hz,
                    ln.frequency_hz,
                    ln.amplitude,
                    ln.snr_db,
                    ln.found,
                    bool(
                        np.any(
                            np.abs(cl - ln.frequency_hz)
                            <= max(tolerance_hz, 0.003 * ln.frequency_hz)
                        )
                    ),
                )
                for ln in ev.lines
            )
            ev = _tally(ev.family, ev.nominal_hz, ev.fundamental_hz, lines)
        out[i] = ev
        if ev.detected:
            h = [ln for ln in ev.lines if ln.kind == "harmonic"]
            centres = [ln.frequency_hz if ln.found else ln.expected_hz for ln in h]
            centres += [n * ev.fundamental_hz for n in range(len(h) + 1, 2 * len(h) + 1)]
            claimed.extend(c + m * shaft_hz for c in centres for m in (-1, 0, 1))
    return tuple(e for e in out if e is not None)


@dataclass(frozen=True)
class StrategyEvidence:
    """One pre-processing/band strategy: its name, band [Hz], the SES peaks and per-family evidence."""

    name: str
    band_hz: tuple[float, float]
    ses: EnvelopeResult = field(repr=False)
    families: tuple[FamilyEvidence, ...]


@dataclass(frozen=True)
class BearingDiagnosis:
    """The call and the evidence behind it.

    Attributes
    ----------
    fault : str
        ``outer``, ``inner``, ``element``, ``none``, or ``undetermined`` (no family confirmed
        and some family unobservable in every strategy: see ``unobservable``).
    scores : dict
        Family fault -> combined score (0 when not confirmed).
    agreement : dict
        Family fault -> number of strategies in which it was detected.
    strategies : tuple of StrategyEvidence
    snr_db, slip, min_agreement : float, float, int
        The rule's parameters.
    unobservable : dict
        Family fault -> why no strategy's spectrum can show it (absent when some can).
    """

    fault: str
    scores: dict[str, float]
    agreement: dict[str, int]
    strategies: tuple[StrategyEvidence, ...]
    snr_db: float
    slip: float
    min_agreement: int
    unobservable: dict[str, str] = field(default_factory=dict)

    def to_dict(self) -> dict:
        """JSON-ready form of the call and its evidence."""
        return {
            "fault": self.fault,
            "scores": self.scores,
            "agreement": self.agreement,
            "unobservable": self.unobservable,
            "rule": {
                "snr_db": self.snr_db,
                "slip": self.slip,
                "min_agreement": self.min_agreement,
            },
            "strategies": [
                {
                    "name": s.name,
                    "band_hz": list(s.band_hz),
                    "families": [f.to_dict() for f in s.families],
                }
                for s in self.strategies
            ],
        }


def _bearing(options: EnvelopeOptions) -> tuple[BearingFrequencies, float]:
    """The bearing and inner-race shaft speed [Hz] of ``options``, which a diagnosis needs."""
    if options.bearing is None:
        raise ParameterError(
            "bearing diagnosis needs options.bearing, the kinematic multipliers "
            "(gearmon.core.kinematics.bearing_frequencies), got None"
        )
    assert options.shaft_hz is not None  # EnvelopeOptions requires it with a bearing
    return options.bearing, options.shaft_hz


def evaluate_ses(
    ses: EnvelopeResult, options: EnvelopeOptions, *, snr_db: float = 10.0
) -> tuple[FamilyEvidence, ...]:
    """Evidence for the three fault families (BPFO, BPFI, 2 BSF) in one SES.

    Of ``options`` it uses ``bearing`` and ``shaft_hz`` [Hz] (both required), ``harmonics`` and
    ``slip`` [-]; ``snr_db`` [dB] is the detection threshold of :func:`family_evidence`.

    References
    ----------
    Randall, R. B. & Antoni, J. (2011). MSSP 25(2), 485-520. doi:10.1016/j.ymssp.2010.07.017
    """
    bearing, shaft_hz = _bearing(options)
    freqs = family_frequencies(bearing, shaft_hz)
    fams = []
    for fam in FAULTS:
        f0, spacing = freqs[fam]
        why = family_observability(ses, f0, spacing, slip=options.slip)
        if why:
            fams.append(FamilyEvidence(fam, FAULTS[fam], f0, f0, (), 0, 0, False, 0.0, why))
            continue
        ev = family_evidence(
            ses, fam, f0, spacing, harmonics=options.harmonics, slip=options.slip, snr_db=snr_db
        )
        fams.append(ev)
    return resolve_shared(tuple(fams), shaft_hz, tolerance_hz=2.0 * ses.resolution_hz)


def default_strategies(
    x: np.ndarray,
    fs: float,
    bearing: BearingFrequencies,
    shaft_hz: float,
    *,
    residual: np.ndarray | None = None,
) -> list[tuple[str, np.ndarray, str, tuple[float, float]]]:
    """``(name, signal, preprocess, band)`` of the default strategies (see module docstring);
    ``residual``: ``x``'s AR residual (:func:`~gearmon.diagnostics.envelope.linear_prediction_residual`)
    when the caller has it already.

    References
    ----------
    Borghesani, P. et al. (2013). MSSP 36(2), 370-384 (CPW). Sawalhi, N. et al. (2007). MSSP 21(6),
    2616-2633 (AR + kurtogram). Antoni, J. (2007). MSSP 21(1), 108-124.
    """
    nyq = fs / 2.0
    top = min(nyq, rolloff_frequency(x, fs))
    res = linear_prediction_residual(x) if residual is None else residual
    kg = fast_kurtogram(res, fs)
    choice = select_band(
        kg,
        min_bandwidth_hz=bearing_min_bandwidth(bearing, shaft_hz),
        max_frequency_hz=rolloff_frequency(x, fs),
    )
    return [
        ("cpw-full", x, "cpw", (0.0, nyq)),
        ("ar-kurtogram", res, "none", choice.band_hz),
        ("cpw-mid", x, "cpw", (nyq / 4.0, 5.0 * nyq / 8.0)),
        ("cpw-high", x, "cpw", (5.0 * nyq / 8.0, max(top, 0.75 * nyq))),
    ]


def diagnose_bearing(
    x: np.ndarray,
    fs: float,
    *,
    options: EnvelopeOptions,
    snr_db: float = 10.0,
    min_agreement: int | None = None,
    residual: np.ndarray | None = None,
) -> BearingDiagnosis:
    """Call ``outer``, ``inner``, ``element`` or ``none`` from envelope evidence.

    Parameters
    ----------
    x : ndarray, shape (n,)
        Vibration signal [any unit].
    fs : float
        Sampling rate [Hz].
    options : EnvelopeOptions
        ``bearing`` (kinematic multipliers, :func:`gearmon.core.kinematics.bearing_frequencies`)
        and ``shaft_hz`` (speed of the shaft carrying the inner race [Hz]) are required.
        ``band``: use only this band (one strategy, ``min_agreement`` 1) with
        ``preprocess_method`` instead of the default strategies (which set their own band and
        pre-processing). ``harmonics`` (>= 2 here) of each family are searched within ``slip``.
        Each strategy's SES takes the window, ``fmin`` and ``n_peaks`` of ``options``; its
        ``fmax`` is set to (harmonics + 1/2) times the highest fault frequency.
    snr_db : float
        Detection threshold over the local median floor [dB].
    min_agreement : int, optional
        Strategies that must detect a family; default 2 (1 with ``band``).
    residual : ndarray, shape (n,), optional
        ``x``'s AR residual, when the caller has computed it (the default strategies need it).

    Returns
    -------
    BearingDiagnosis

    References
    ----------
    Randall, R. B. & Antoni, J. (2011). MSSP 25(2), 485-520. doi:10.1016/j.ymssp.2010.07.017
    """
    fs = check_positive("fs [Hz]", fs)
    bearing, shaft_hz = _bearing(options)
    harmonics = check_integer("harmonics", options.harmonics, 2)
    x = np.asarray(x, dtype=float)
    fmax = (harmonics + 0.5) * max(bearing.bpfi, 2.0 * bearing.bsf, bearing.bpfo) * shaft_hz
    if options.band is not None:
        pre = options.preprocess_method
        plan = [(f"{pre}-given", x, pre, options.band_for(fs))]
        need = 1 if min_agreement is None else int(min_agreement)
    else:
        plan = default_strategies(x, fs, bearing, shaft_hz, residual=residual)
        need = 2 if min_agreement is None else int(min_agreement)
    if not 1 <= need <= len(plan):
        raise ParameterError(f"min_agreement must be in [1, {len(plan)}], got {need}")
    strategies = []
    for name, sig, pre, b in plan:
        opts = replace(options, band=b, preprocess_method=pre, fmax=min(fmax, fs / 2.0))
        ses = squared_envelope_spectrum(sig, fs, options=opts)
        fams = evaluate_ses(ses, opts, snr_db=snr_db)
        strategies.append(StrategyEvidence(name, ses.band_hz, ses, fams))
    scores, agreement = {}, {}
    for fam, fault in FAULTS.items():
        ev = [f for s in strategies for f in s.families if f.family == fam and f.detected]
        agreement[fault] = len(ev)
        scores[fault] = float(np.mean([f.score for f in ev])) if len(ev) >= need else 0.0
    unobservable = {}
    for fam, fault in FAULTS.items():
        evs = [f for s in strategies for f in s.families if f.family == fam]
        if all(f.unobservable for f in evs):
            unobservable[fault] = f"{fam.upper()} ({fault}): {evs[0].unobservable}"
    best = max(scores, key=lambda k: scores[k])
    if scores[best] > 0:
        call = best
    else:
        call = "undetermined" if unobservable else "none"
    return BearingDiagnosis(
        fault=call,
        scores=scores,
        agreement=agreement,
        strategies=tuple(strategies),
        snr_db=snr_db,
        slip=options.slip,
        min_agreement=need,
        unobservable=unobservable,
    )
