"""scikit-learn transformers: vibration records in rows -> one column per indicator or feature.

:class:`CrackFeatures` turns records with their pinion speed into the crack features of
:mod:`gearmon.diagnostics.synchronous_features` (the classifier's input: only the signal, its
sample rate and the speed, what ``gearmon predict`` is given).

:class:`BearingFeatures` turns records with their shaft speed into the bearing-defect features
of :mod:`gearmon.diagnostics.bearing_features` (envelope evidence per strategy and fault family).

:class:`IndicatorExtractor` turns a 2-D array of records (one signal per row, all sampled at
``fs``) into the time-domain indicators of :mod:`gearmon.diagnostics.indicators` and,
optionally, the gear metrics of :mod:`gearmon.diagnostics.gear_metrics`, so it can open a
:class:`sklearn.pipeline.Pipeline` that classifies crack severity.

Per-record speed: with ``indicators="gear"`` the input (pinion) shaft speed [Hz] is either one
number for every record (``shaft_hz=25.0``) or read per record from a metadata column of a
pandas DataFrame (``speed_column="shaft_hz"``): that column is removed before the remaining
columns are taken as the samples. ``teeth=(z1, z2)`` is required in gear mode.

This is the only module of gearmon.diagnostics that imports scikit-learn.

Estimator checks
----------------
The time-domain configuration (``indicators="time"``) passes
:func:`sklearn.utils.estimator_checks.parametrize_with_checks` (run in the test suite). The
gear configuration cannot: those checks fit on small random arrays (down to one or a few
samples per row, e.g. ``check_fit2d_1feature``, ``check_fit2d_1sample``, and ~10 columns in most
others) that cannot hold one shaft revolution at any physical sampling rate, so the TSA
rightly raises; and with ``speed_column`` the input must be a DataFrame, which the checks'
plain arrays are not.
"""

from __future__ import annotations

import numpy as np
from sklearn.base import BaseEstimator, TransformerMixin
from sklearn.utils.validation import check_is_fitted, validate_data

from gearmon.core.kinematics import WHEELS, bearing_frequencies
from gearmon.diagnostics.bearing_features import BEARING_FEATURE_NAMES, bearing_features
from gearmon.diagnostics.gear_metrics import GEAR_METRIC_NAMES, gear_metrics_from_signal
from gearmon.diagnostics.indicators import INDICATOR_NAMES, time_indicators
from gearmon.diagnostics.synchronous_features import (
    CRACK_FEATURE_NAMES,
    TEMPLATE_FEATURE_NAMES,
    crack_features,
    fit_templates,
    samples_per_revolution,
    template_statistics,
)
from gearmon.errors import ParameterError, check_choice, check_positive

__all__ = ["BearingFeatures", "CrackFeatures", "IndicatorExtractor", "TemplateMatch", "with_speed"]


class IndicatorExtractor(TransformerMixin, BaseEstimator):
    """Time-domain indicators (and optionally gear metrics) of each record (row).

    Parameters
    ----------
    fs : float
        Sampling rate of every record [Hz]. Required (checked in ``fit``).
    indicators : {"time", "gear"}
        ``"time"``: the ten time-domain indicators; ``"gear"``: those plus the gear metrics
        (FM0, FM4, NA4, NB4, M6A, M8A, energy ratio, SI, SLF) of each record's TSA.
    shaft_hz : float, optional
        Input (pinion) shaft speed [Hz] of every record (gear mode, unless ``speed_column``).
    teeth : tuple of int, optional
        (z1, z2) (gear mode).
    shaft : {"pinion", "gear"}
        Shaft whose TSA feeds the gear metrics.
    speed_column : str, optional
        Name of a DataFrame column holding each record's input shaft speed [Hz].
    detrend : {None, "constant", "linear"}
        Detrending of each record before the time-domain indicators (None: as given).

    Attributes
    ----------
    n_features_in_ : int
        Samples per record seen in ``fit``.
    feature_names_in_ : numpy.ndarray
        Column names when fitted on a DataFrame (speed column excluded).
    feature_names_out_ : numpy.ndarray
        Output column names.

    Examples
    --------
    >>> X = np.random.default_rng(0).standard_normal((4, 2000))
    >>> ext = IndicatorExtractor(fs=1000.0).set_output(transform="pandas")
    >>> df = ext.fit_transform(X)
    >>> df.shape, list(df.columns[:3])
    ((4, 10), ['rms', 'std', 'skewness'])
    """

    def __init__(
        self,
        fs: float | None = None,
        indicators: str = "time",
        shaft_hz: float | None = None,
        teeth: tuple[int, int] | None = None,
        shaft: str = "pinion",
        speed_column: str | None = None,
        detrend: str | None = None,
    ) -> None:
        self.fs = fs
        self.indicators = indicators
        self.shaft_hz = shaft_hz
        self.teeth = teeth
        self.shaft = shaft
        self.speed_column = speed_column
        self.detrend = detrend

    def _split(self, X):
        """(samples, speeds or None) from the input, removing the metadata column."""
        if self.speed_column is None:
            return X, None
        cols = getattr(X, "columns", None)
        if cols is None or self.speed_column not in cols:
            raise ParameterError(
                f"speed_column {self.speed_column!r} needs a pandas DataFrame holding that column"
            )
        speeds = np.asarray(X[self.speed_column], dtype=np.float64)
        return X.drop(columns=[self.speed_column]), speeds

    def _check_params(self) -> None:
        if self.fs is None:
            raise ParameterError("IndicatorExtractor fs [Hz] must be given")
        check_positive("IndicatorExtractor fs [Hz]", self.fs)
        check_choice("IndicatorExtractor indicators", self.indicators, ("time", "gear"))
        check_choice("IndicatorExtractor shaft", self.shaft, WHEELS)
        if self.detrend is not None:
            check_choice("IndicatorExtractor detrend", self.detrend, ("constant", "linear"))
        if self.indicators == "gear":
            if self.teeth is None:
                raise ParameterError(
                    "IndicatorExtractor teeth (z1, z2) are required for gear metrics"
                )
            if self.shaft_hz is None and self.speed_column is None:
                raise ParameterError(
                    "IndicatorExtractor needs shaft_hz or speed_column for gear metrics"
                )
            if self.shaft_hz is not None:
                check_positive("IndicatorExtractor shaft_hz", self.shaft_hz)

    def fit(self, X, y=None):
        """Validate the parameters and the input; remember the layout. ``y`` is ignored."""
        self._check_params()
        samples, _ = self._split(X)
        validate_data(self, samples, reset=True, dtype=np.float64)
        names = list(INDICATOR_NAMES)
        if self.indicators == "gear":
            names += list(GEAR_METRIC_NAMES)
        self.feature_names_out_ = np.asarray(names, dtype=object)
        return self

    def transform(self, X):
        """Indicators of each row [shape=(n_records, n_indicators)]."""
        check_is_fitted(self, "feature_names_out_")
        samples, speeds = self._split(X)
        a = validate_data(self, samples, reset=False, dtype=np.float64)
        t = time_indicators(a, axis=1, detrend_kind=self.detrend)
        cols = [np.asarray(getattr(t, n), dtype=np.float64) for n in INDICATOR_NAMES]
        out = np.column_stack(cols)
        if self.indicators == "gear":
            if speeds is None:
                speeds = np.full(a.shape[0], float(self.shaft_hz))
            rows = []
            for row, f in zip(a, speeds, strict=True):  # one TSA per record
                m = gear_metrics_from_signal(
                    row, self.fs, shaft_hz=float(f), teeth=tuple(self.teeth), shaft=self.shaft
                ).as_dict()
                rows.append([m[n] for n in GEAR_METRIC_NAMES])
            g = np.array(rows)
            out = np.hstack([out, g])
        return out

    def get_feature_names_out(self, input_features=None):
        """Names of the output columns (the indicators)."""
        check_is_fitted(self, "feature_names_out_")
        return self.feature_names_out_.copy()


def with_speed(signals: np.ndarray, shaft_hz: np.ndarray | float) -> np.ndarray:
    """The input of :class:`CrackFeatures`: each record's pinion speed [Hz] in column 0, its
    samples after it [shape=(n_records, 1 + n_samples)]."""
    a = np.asarray(signals, dtype=np.float64)
    if a.ndim == 1:
        a = a[None, :]
    speeds = np.broadcast_to(np.asarray(shaft_hz, dtype=np.float64), (a.shape[0],))
    return np.hstack([speeds[:, None], a])


class CrackFeatures(TransformerMixin, BaseEstimator):
    """The crack features of each record (:data:`~gearmon.diagnostics.synchronous_features.CRACK_FEATURE_NAMES`).

    Input rows are ``[shaft_hz, x_0, ..., x_{n-1}]`` (:func:`with_speed`): the pinion speed [Hz]
    and the samples of one record, all at ``fs``. Nothing else about a record reaches the
    features, so a model trained on them can be applied to any signal with its speed.

    Parameters
    ----------
    fs : float
        Sample rate [Hz] of every record.
    teeth : int
        Pinion teeth z1.
    difference : bool
        Append each record's TSA difference signal (``samples_per_rev_`` columns) for
        :class:`TemplateMatch`.
    samples_per_rev : int, optional
        M of every TSA; default the smallest power of two >= fs / (slowest speed seen in
        ``fit``).

    Attributes
    ----------
    samples_per_rev_ : int
        The M in use.

    Examples
    --------
    >>> fs = 20000.0
    >>> t = np.arange(20000) / fs
    >>> X = with_speed(np.sin(2 * np.pi * 900 * t) + 0.01 * np.cos(2 * np.pi * 25 * t), 25.0)
    >>> CrackFeatures(fs=fs, teeth=36).fit_transform(X).shape
    (1, 29)
    """

    def __init__(
        self,
        fs: float | None = None,
        teeth: int | None = None,
        difference: bool = False,
        samples_per_rev: int | None = None,
    ) -> None:
        self.fs = fs
        self.teeth = teeth
        self.difference = difference
        self.samples_per_rev = samples_per_rev

    def fit(self, X, y=None):
        """Check the parameters and the layout, fix M from the slowest speed; ``y`` is ignored."""
        if self.fs is None or self.teeth is None:
            raise ParameterError("CrackFeatures needs fs [Hz] and teeth (z1)")
        check_positive("CrackFeatures fs [Hz]", self.fs)
        if int(self.teeth) != self.teeth or self.teeth < 1:
            raise ParameterError(
                f"CrackFeatures teeth must be a positive integer, got {self.teeth!r}"
            )
        a = validate_data(self, X, reset=True, dtype=np.float64)
        slowest = float(np.min(a[:, 0]))
        check_positive("CrackFeatures shaft speed [Hz] (column 0)", slowest)
        m = self.samples_per_rev
        self.samples_per_rev_ = (
            samples_per_revolution(float(self.fs), slowest) if m is None else int(m)
        )
        names = list(CRACK_FEATURE_NAMES)
        if self.difference:
            names += [f"difference_{i}" for i in range(self.samples_per_rev_)]
        self.feature_names_out_ = np.asarray(names, dtype=object)
        return self

    def transform(self, X):
        """Features of each row [shape=(n_records, n_features)] (and the difference signals)."""
        check_is_fitted(self, "feature_names_out_")
        a = validate_data(self, X, reset=False, dtype=np.float64)
        out = crack_features(
            a[:, 1:], float(self.fs), a[:, 0], int(self.teeth),
            samples_per_rev=self.samples_per_rev_, difference=bool(self.difference),
        )  # fmt: skip
        return np.hstack(out) if self.difference else out

    def get_feature_names_out(self, input_features=None):
        """Names of the output columns."""
        check_is_fitted(self, "feature_names_out_")
        return self.feature_names_out_.copy()


class TemplateMatch(TransformerMixin, BaseEstimator):
    """Learn the crack's signature from the training records; score every record against it.

    Input: :class:`CrackFeatures` with ``difference=True`` (the features, then the TSA
    difference signal). ``fit`` takes the records whose label is one of ``strong`` (or, for a
    numeric target, at least ``strong_depth_percent``) and builds one template per speed bin
    (:func:`~gearmon.diagnostics.synchronous_features.fit_templates`); ``transform`` returns the
    features followed by :data:`~gearmon.diagnostics.synchronous_features.TEMPLATE_FEATURE_NAMES`
    (:func:`~gearmon.diagnostics.synchronous_features.template_statistics`), the difference
    signal dropped. With fewer than 5 such records the two columns are NaN.

    Parameters
    ----------
    strong : tuple of str
        Labels of clearly cracked records (default the moderate and severe classes).
    strong_depth_percent : float
        For a numeric target (crack depth [%]): the least depth of a template record.
    bin_rpm : float
        Width of the speed bins [rev/min].
    """

    def __init__(
        self,
        strong: tuple[str, ...] = ("moderate", "severe"),
        strong_depth_percent: float = 25.0,
        bin_rpm: float = 50.0,
    ) -> None:
        self.strong = strong
        self.strong_depth_percent = strong_depth_percent
        self.bin_rpm = bin_rpm

    _N = len(CRACK_FEATURE_NAMES)
    _SPEED = CRACK_FEATURE_NAMES.index("shaft_hz")

    def fit(self, X, y=None):
        """Templates from the rows of strongly cracked records (needs ``y``)."""
        a = validate_data(self, X, reset=True, dtype=np.float64, ensure_all_finite="allow-nan")
        if a.shape[1] <= self._N:
            raise ParameterError("TemplateMatch needs CrackFeatures(difference=True) before it")
        if y is None:
            raise ParameterError("TemplateMatch learns its templates from labels: fit(X, y)")
        labels = np.asarray(y)
        if labels.dtype.kind in "fiu":
            strong = labels >= float(self.strong_depth_percent)
        else:
            strong = np.isin(labels.astype(str), list(self.strong))
        self.centres_hz_ = np.zeros(0)
        self.templates_ = np.zeros((0, a.shape[1] - self._N))
        if np.count_nonzero(strong) >= 5:
            self.centres_hz_, self.templates_ = fit_templates(
                a[strong, self._N :], a[strong, self._SPEED], bin_hz=float(self.bin_rpm) / 60.0
            )
        self.feature_names_out_ = np.asarray(
            [*CRACK_FEATURE_NAMES, *TEMPLATE_FEATURE_NAMES], dtype=object
        )
        return self

    def transform(self, X):
        """The features and the two template statistics [shape=(n, 31)]."""
        check_is_fitted(self, "feature_names_out_")
        a = validate_data(self, X, reset=False, dtype=np.float64, ensure_all_finite="allow-nan")
        if self.templates_.shape[0] == 0:
            stats = np.full((a.shape[0], len(TEMPLATE_FEATURE_NAMES)), np.nan)
        else:
            stats = template_statistics(
                a[:, self._N :], a[:, self._SPEED], self.centres_hz_, self.templates_
            )
        return np.hstack([a[:, : self._N], stats])

    def get_feature_names_out(self, input_features=None):
        """Names of the output columns."""
        check_is_fitted(self, "feature_names_out_")
        return self.feature_names_out_.copy()


class BearingFeatures(TransformerMixin, BaseEstimator):
    """The bearing-defect features of each record (:data:`~gearmon.diagnostics.bearing_features.BEARING_FEATURE_NAMES`).

    Input rows are ``[shaft_hz, x_0, ..., x_{n-1}]`` (:func:`with_speed`): the speed of the shaft
    carrying the bearing's inner race [Hz] and the samples of one record at ``fs``. Nothing is
    learnt: any record length is accepted, so a model applies to windows of another length.

    Parameters
    ----------
    fs : float
        Sample rate [Hz].
    elements : int
        Rolling elements Z.
    element_diameter_mm, pitch_diameter_mm : float
        Element and pitch diameters [mm].
    contact_angle_deg : float
        Contact angle [deg].

    Examples
    --------
    >>> fs = 12000.0
    >>> x = np.random.default_rng(0).standard_normal(12000)
    >>> f = BearingFeatures(fs=fs, elements=9, element_diameter_mm=7.94, pitch_diameter_mm=39.04)
    >>> f.fit_transform(with_speed(x, 29.95)).shape
    (1, 69)
    """

    def __init__(
        self,
        fs: float | None = None,
        elements: int | None = None,
        element_diameter_mm: float | None = None,
        pitch_diameter_mm: float | None = None,
        contact_angle_deg: float = 0.0,
    ) -> None:
        self.fs = fs
        self.elements = elements
        self.element_diameter_mm = element_diameter_mm
        self.pitch_diameter_mm = pitch_diameter_mm
        self.contact_angle_deg = contact_angle_deg

    def _bearing(self):
        if None in (self.fs, self.elements, self.element_diameter_mm, self.pitch_diameter_mm):
            raise ParameterError(
                "BearingFeatures needs fs [Hz], elements, element_diameter_mm and pitch_diameter_mm"
            )
        check_positive("BearingFeatures fs [Hz]", self.fs)
        return bearing_frequencies(
            int(self.elements),
            float(self.element_diameter_mm) * 1e-3,
            float(self.pitch_diameter_mm) * 1e-3,
            np.deg2rad(float(self.contact_angle_deg)),
        )

    @staticmethod
    def _rows(X) -> np.ndarray:
        a = np.asarray(X, dtype=np.float64)
        if a.ndim != 2 or a.shape[1] < 2:
            raise ParameterError(
                f"BearingFeatures takes rows [shaft_hz, samples...], got {a.shape}"
            )
        return a

    def fit(self, X, y=None):
        """Check the parameters and the layout; ``y`` is ignored."""
        self._bearing()
        self._rows(X)
        self.feature_names_out_ = np.asarray(BEARING_FEATURE_NAMES, dtype=object)
        return self

    def transform(self, X):
        """Features of each row [shape=(n_records, len(BEARING_FEATURE_NAMES))]."""
        check_is_fitted(self, "feature_names_out_")
        brg = self._bearing()
        a = self._rows(X)
        return np.vstack([bearing_features(r[1:], float(self.fs), float(r[0]), brg) for r in a])

    def get_feature_names_out(self, input_features=None):
        """Names of the output columns."""
        check_is_fitted(self, "feature_names_out_")
        return self.feature_names_out_.copy()
