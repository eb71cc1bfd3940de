"""Train a crack-severity (or bearing-defect) model on a dataset, save it safely, apply it.

The model is a scikit-learn :class:`~sklearn.pipeline.Pipeline`:

1. :class:`gearmon.diagnostics.features.CrackFeatures`: each record's pinion-synchronous
   features and TSA difference signal from its samples and its speed only (what ``predict``
   is given);
2. :class:`gearmon.diagnostics.features.TemplateMatch`: the crack's signature learnt from the
   training records of the moderate and severe classes, one template per 50 rpm of speed, and
   each record's best match with it (a matched filter over the unknown tooth and phase);
3. a :class:`~sklearn.ensemble.HistGradientBoostingClassifier` (or ``...Regressor`` for
   ``crack_depth_percent``): trees need no scaling, take NaN features (a harmonic above
   Nyquist) natively, and fit the interactions of speed and load with the features.

A ``bearing_defect`` model (:data:`FEATURE_SETS`) reads instead
:class:`gearmon.diagnostics.features.BearingFeatures`, the envelope evidence of each fault
family per strategy (level-free ratios and counts, so a model trained on simulated records
applies to measured ones), straight into the same trees.

Cross-validation is grouped (:class:`~sklearn.model_selection.StratifiedGroupKFold`, or
:class:`~sklearn.model_selection.GroupKFold` for a regression), each group one bin of the
recipe's ``group_by`` over the drawn operating values, so no test condition is seen in
training. The first stage's only fitted value is the TSA length (from the slowest speed, no
label), so it runs once per record and every fold refits the template and model stages on
its training records only: the scores of cross-validating the whole pipeline, at a fraction
of the cost.

Model files are written with skops (:func:`skops.io.dump`), never pickle: :func:`load_model`
refuses a file holding any type outside :data:`TRUSTED` (a foreign or tampered file is not
executed). The file carries what the model was trained on (:class:`ModelInfo`): gearmon
version, recipe and its hash, target and classes, feature names, the signal's quantity and
unit, the gear teeth and bearing geometry, and the trained ranges of sample rate, window length
and speed; :func:`predict_windows` refuses input outside them unless told to mark it.

References
----------
Pedregosa, F. et al. (2011). Scikit-learn: machine learning in Python. JMLR 12, 2825-2830.
Ke, G. et al. (2017). LightGBM: a highly efficient gradient boosting decision tree. NIPS 30
(the histogram method of HistGradientBoosting).
"""

from __future__ import annotations

import dataclasses
import json
import math
import os
import warnings
import zipfile
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
import skops.io as sio
from joblib import Parallel, delayed
from sklearn.base import clone
from sklearn.ensemble import HistGradientBoostingClassifier, HistGradientBoostingRegressor
from sklearn.inspection import permutation_importance
from sklearn.metrics import (
    accuracy_score,
    confusion_matrix,
    f1_score,
    mean_absolute_error,
    r2_score,
    recall_score,
)
from sklearn.model_selection import GroupKFold, StratifiedGroupKFold
from sklearn.pipeline import Pipeline
from threadpoolctl import threadpool_limits

from gearmon import __version__
from gearmon.core.files import atomic_path, check_output
from gearmon.core.kinematics import BEARING_GEOMETRY
from gearmon.core.units import STANDARD_GRAVITY, quantity_of
from gearmon.datasets.store import Dataset
from gearmon.diagnostics.bearing_features import BEARING_FEATURE_NAMES
from gearmon.diagnostics.features import BearingFeatures, CrackFeatures, TemplateMatch, with_speed
from gearmon.diagnostics.synchronous_features import (
    CRACK_FEATURE_NAMES,
    TEMPLATE_FEATURE_NAMES,
    samples_per_revolution,
)
from gearmon.errors import GearmonError, GearmonWarning

__all__ = [
    "FEATURE_SETS",
    "TARGETS",
    "TRUSTED",
    "G",
    "ModelError",
    "ModelInfo",
    "TrainedModel",
    "TrainingReport",
    "build_pipeline",
    "dataset_bearing_features",
    "dataset_features",
    "load_model",
    "predict_windows",
    "save_model",
    "train",
]

#: targets and their kind
TARGETS = {
    "crack_severity": "classification",
    "bearing_defect": "classification",
    "condition": "classification",
    "crack_depth_percent": "regression",
}
#: the features each target's model reads: the crack's (synchronous features and template) or
#: the bearing's (envelope evidence)
FEATURE_SETS = {
    "crack_severity": "crack",
    "bearing_defect": "bearing",
    "condition": "crack",
    "crack_depth_percent": "crack",
}
#: standard gravity [m/s^2] (a signal in g is converted)
G = STANDARD_GRAVITY
#: the only types a model file may hold: :func:`load_model` reads the file's skops schema and
#: refuses any other type before anything is loaded (skops itself trusts every scikit-learn
#: estimator by default; a gearmon model never holds another)
TRUSTED = frozenset(
    {
        "gearmon.diagnostics.features.BearingFeatures",
        "gearmon.diagnostics.features.CrackFeatures",
        "gearmon.diagnostics.features.TemplateMatch",
        "sklearn.pipeline.Pipeline",
        "sklearn.preprocessing._label.LabelEncoder",
        "sklearn.ensemble._hist_gradient_boosting.gradient_boosting.HistGradientBoostingClassifier",
        "sklearn.ensemble._hist_gradient_boosting.gradient_boosting.HistGradientBoostingRegressor",
        "sklearn.ensemble._hist_gradient_boosting.predictor.TreePredictor",
        "sklearn.ensemble._hist_gradient_boosting.binning._BinMapper",
        "sklearn._loss.link.Interval",
        "sklearn._loss.link.IdentityLink",
        "sklearn._loss.link.MultinomialLogit",
        "sklearn._loss.link.LogitLink",
        "sklearn._loss.loss.HalfMultinomialLoss",
        "sklearn._loss.loss.HalfBinomialLoss",
        "sklearn._loss.loss.HalfSquaredError",
        "sklearn._loss._loss.CyHalfMultinomialLoss",
        "sklearn._loss._loss.CyHalfBinomialLoss",
        "sklearn._loss._loss.CyHalfSquaredError",
        "numpy.ndarray",
        "numpy.dtype",
        "numpy.int64",
        "numpy.uint64",
        "numpy.float64",
        "numpy.random._generator.Generator",
        "numpy.random._pcg64.PCG64",
        "numpy.random.mtrand.RandomState",
        "numpy.random._mt19937.MT19937",
        "builtins.dict",
        "builtins.list",
        "builtins.tuple",
        "builtins.str",
        "builtins.int",
        "builtins.float",
        "builtins.bool",
        "builtins.NoneType",
        "builtins.slice",
    }
)


def _types_in(path: Path) -> set[str]:
    """Every ``module.class`` a skops file's schema names (read as JSON, nothing loaded)."""
    with zipfile.ZipFile(path) as z:
        schema = json.loads(z.read("schema.json"))
    found: set[str] = set()
    stack = [schema]
    while stack:
        node = stack.pop()
        if isinstance(node, dict):
            if isinstance(node.get("__class__"), str) and isinstance(node.get("__module__"), str):
                found.add(f"{node['__module__']}.{node['__class__']}")
            stack.extend(node.values())
        elif isinstance(node, list):
            stack.extend(node)
    return found


class ModelError(GearmonError):
    """A model file that cannot be used: untrusted content, another version's layout, or input
    outside what it was trained on."""


@dataclass(frozen=True)
class ModelInfo:
    """What a model was trained on (stored in the model file)."""

    target: str
    kind: str
    classes: tuple[str, ...]
    features: tuple[str, ...]
    gearmon_version: str
    recipe: str
    recipe_sha256: str
    signal_name: str
    quantity: str
    unit: str
    teeth: tuple[int, ...]
    bearings: tuple[dict, ...]
    sample_rate_hz: tuple[float, float]
    window_s: tuple[float, float]
    speed_rpm: tuple[float, float]
    n_records: int


@dataclass(frozen=True)
class TrainingReport:
    """Grouped cross-validation of a model (classification or regression figures)."""

    target: str
    kind: str
    n_records: int
    n_groups: int
    folds: int
    classes: tuple[str, ...] = ()
    cv_accuracy: float = math.nan
    cv_macro_f1: float = math.nan
    per_class_recall: Mapping[str, float] = field(default_factory=dict)
    confusion: tuple[tuple[int, ...], ...] = ()
    cv_mae: float = math.nan
    cv_r2: float = math.nan
    importance: Mapping[str, float] = field(default_factory=dict)
    predictions: Any = None  # out-of-fold predictions, in record order
    probabilities: Any = None  # out-of-fold class probabilities (columns: classes)

    def as_dict(self) -> dict[str, Any]:
        """Plain values (``--json``); the out-of-fold predictions left out."""
        d = dataclasses.asdict(self)
        d.pop("predictions")
        d.pop("probabilities")
        return d


@dataclass(frozen=True)
class TrainedModel:
    """A fitted pipeline with its :class:`ModelInfo`."""

    pipeline: Pipeline
    info: ModelInfo


def build_pipeline(
    fs: float,
    teeth: int | None = None,
    kind: str = "classification",
    seed: int = 0,
    n_records: int = 10_000,
    *,
    bearing: Mapping[str, Any] | None = None,
) -> Pipeline:
    """The model: crack features and the crack template (or, given ``bearing``, the bearing
    features), then gradient-boosted trees (module docstring).

    Parameters
    ----------
    fs : float
        Sample rate [Hz].
    teeth : int, optional
        Pinion teeth z1 (the crack features).
    kind : {"classification", "regression"}
    seed : int
        The trees' random state.
    n_records : int
        Training records: the trees' ``min_samples_leaf`` is scikit-learn's 20 from 400
        records up and n / 20 (at least 2) below, so that a small dataset (the demo's 160) still
        splits.
    bearing : mapping, optional
        The bearing's ``elements``, ``element_diameter_mm``, ``pitch_diameter_mm`` and
        ``contact_angle_deg``: a bearing-defect model
        (:class:`~gearmon.diagnostics.features.BearingFeatures`, no template).
    """
    leaf = int(max(2, min(20, n_records // 20)))
    if kind == "classification":
        model = HistGradientBoostingClassifier(
            random_state=seed, class_weight="balanced", min_samples_leaf=leaf
        )
    else:
        model = HistGradientBoostingRegressor(random_state=seed, min_samples_leaf=leaf)
    if bearing is not None:
        return Pipeline([("features", _bearing_stage(fs, bearing)), ("model", model)])
    if teeth is None:
        raise ModelError("a crack model needs the pinion's teeth")
    template = TemplateMatch() if kind == "classification" else TemplateMatch(strong=())
    return Pipeline(
        [
            ("features", CrackFeatures(fs=fs, teeth=teeth, difference=True)),
            ("template", template),
            ("model", model),
        ]
    )


def _bearing_stage(fs: float, bearing: Mapping[str, Any]) -> BearingFeatures:
    """The bearing features of a bearing's geometry (a manifest's or a model's entry)."""
    return BearingFeatures(fs=fs, **{k: bearing[k] for k in BEARING_GEOMETRY})


def _bearing_block(signals: np.ndarray, shaft_hz: np.ndarray, stage: BearingFeatures) -> np.ndarray:
    return stage.transform(with_speed(signals, shaft_hz))


def dataset_bearing_features(
    dataset: Dataset, bearing: Mapping[str, Any], *, jobs: int = 1, batch: int = 50
) -> np.ndarray:
    """The bearing features of every record of ``dataset`` (rows in index order; the speed of
    the shaft carrying the bearing is the metadata's ``speed_rpm``)."""
    hz = dataset.metadata["speed_rpm"].to_numpy(dtype=np.float64) / 60.0
    stage = _bearing_stage(dataset.fs, bearing).fit(with_speed(np.zeros((1, 2)), 1.0))
    parts = Parallel(n_jobs=jobs)(
        delayed(_bearing_block)(dataset.signals[s : s + batch], hz[s : s + batch], stage)
        for s in range(0, len(dataset), batch)
    )
    return np.vstack(parts)


def _pinion_bearing(machine: Mapping[str, Any], where: str) -> dict[str, Any]:
    """The geometry of the bearing on the input shaft (the pinion's, or a rig's only one)."""
    for b in machine.get("bearings", ()):
        if b.get("gear", "pinion") == "pinion":
            return dict(b)
    raise ModelError(
        f"dataset {where}: no rolling bearing on the input shaft (the manifest's machine "
        "bearings): a bearing_defect model reads the input shaft's bearing"
    )


def _features_block(
    signals: np.ndarray, fs: float, shaft_hz: np.ndarray, teeth: int, m: int
) -> np.ndarray:
    stage = CrackFeatures(fs=fs, teeth=teeth, difference=True, samples_per_rev=m)
    return stage.fit_transform(with_speed(signals, shaft_hz))


def dataset_features(
    dataset: Dataset, teeth: int, *, jobs: int = 1, batch: int = 200, difference: bool = False
) -> np.ndarray:
    """The crack features of every record of ``dataset`` (rows in index order), and with
    ``difference`` each record's TSA difference signal after them (the first stage's output)."""
    hz = dataset.metadata["speed_rpm"].to_numpy(dtype=np.float64) / 60.0
    m = samples_per_revolution(dataset.fs, float(hz.min()))
    parts = Parallel(n_jobs=jobs)(
        delayed(_features_block)(
            dataset.signals[s : s + batch], dataset.fs, hz[s : s + batch], teeth, m
        )
        for s in range(0, len(dataset), batch)
    )
    out = np.vstack(parts)
    return out if difference else out[:, : len(CRACK_FEATURE_NAMES)]


def train(
    dataset: Dataset,
    target: str = "crack_severity",
    *,
    folds: int = 5,
    jobs: int = 1,
    seed: int = 0,
    features: np.ndarray | None = None,
) -> tuple[TrainedModel, TrainingReport]:
    """Cross-validate and fit a model of ``target`` on ``dataset`` (module docstring).

    Parameters
    ----------
    dataset : Dataset
    target : str
        One of :data:`TARGETS`.
    folds : int
        Grouped folds (at most the number of groups).
    jobs : int
        Processes for the features.
    seed : int
        The trees' random state and the fold shuffle's.
    features : numpy.ndarray, optional
        Precomputed ``dataset_features(dataset, teeth, difference=True)`` (rows in index
        order).

    Returns
    -------
    TrainedModel, TrainingReport
    """
    # the trees on one OpenMP thread: on a loaded machine its spinning threads made a 0.6 s fit
    # take 18 s (measured on 2 cores beside a dataset run); one thread is also deterministic
    with threadpool_limits(limits=1):
        return _train(dataset, target, folds, jobs, seed, features)


def _train(dataset, target, folds, jobs, seed, features):
    if target not in TARGETS:
        raise ModelError(f"target must be one of {', '.join(TARGETS)}, got {target!r}")
    kind = TARGETS[target]
    meta = dataset.metadata
    man = dataset.manifest
    machine = man.get("machine", {})
    teeth = tuple(int(z) for z in machine.get("teeth", ()))
    family = FEATURE_SETS[target]
    bearing = None
    if family == "bearing":
        bearing = _pinion_bearing(machine, str(dataset.directory))
    elif not teeth or teeth[0] < 1:
        raise ModelError(
            f"dataset {dataset.directory}: the manifest names no gear teeth (a {target} model "
            "reads the gears)"
        )
    quantity, unit = quantity_of(dataset.signal_name) or ("unknown", "")
    if quantity != "acceleration":
        raise ModelError(
            f"dataset signal {dataset.signal_name!r} is not an acceleration: the classifier is "
            "trained on what an accelerometer measures"
        )
    y = meta[target].to_numpy()
    groups = meta["group"].to_numpy()
    n_groups = len(set(groups))
    if isinstance(folds, bool) or not isinstance(folds, int) or not 2 <= folds <= n_groups:
        raise ModelError(f"folds must be an integer in [2, {n_groups}] (the groups), got {folds!r}")
    classes: tuple[str, ...] = ()
    if kind == "classification":
        classes = tuple(sorted(set(y)))
        if len(classes) < 2:
            raise ModelError(f"target {target!r} has one class only ({classes[0]!r})")
    if family == "bearing":
        X = dataset_bearing_features(dataset, bearing, jobs=jobs) if features is None else features
        if X.shape[1] != len(BEARING_FEATURE_NAMES):
            raise ModelError(
                f"precomputed bearing features must have {len(BEARING_FEATURE_NAMES)} columns"
            )
        names = BEARING_FEATURE_NAMES
    else:
        X = (
            dataset_features(dataset, teeth[0], jobs=jobs, difference=True)
            if features is None
            else features
        )
        if X.shape[1] <= len(CRACK_FEATURE_NAMES):
            raise ModelError(
                "precomputed features must carry the difference signals (difference=True)"
            )
        names = (*CRACK_FEATURE_NAMES, *TEMPLATE_FEATURE_NAMES)
    fs = dataset.fs
    pipe = build_pipeline(
        fs, teeth[0] if teeth else None, kind, seed,
        n_records=int(len(y) * (folds - 1) / folds), bearing=bearing,
    )  # fmt: skip
    template, model = pipe.named_steps.get("template"), pipe.named_steps["model"]
    if kind == "classification":
        counts = {c: int(np.sum(y == c)) for c in classes}
        rare = min(counts, key=counts.get)
        if counts[rare] < folds:
            warnings.warn(
                f"class {rare!r} has {counts[rare]} record(s), fewer than the {folds} folds: "
                "some folds test none of it (use fewer --folds or more records)",
                GearmonWarning,
                stacklevel=3,
            )
        splitter = StratifiedGroupKFold(n_splits=folds, shuffle=True, random_state=seed)
        with warnings.catch_warnings():  # said above, in our words
            warnings.filterwarnings("ignore", "The least populated class", UserWarning)
            split = list(splitter.split(X, y, groups))
    else:
        split = GroupKFold(n_splits=folds).split(X, y, groups)
    oof = np.empty(len(y), dtype=object if kind == "classification" else np.float64)
    proba = np.zeros((len(y), len(classes))) if kind == "classification" else None
    importances = []
    for train_idx, test_idx in split:
        # the template and the trees of this fold learn from its training records only
        if template is None:
            z_train, z_test = X[train_idx], X[test_idx]
        else:
            t = clone(template).fit(X[train_idx], y[train_idx])
            z_train, z_test = t.transform(X[train_idx]), t.transform(X[test_idx])
        m = clone(model).fit(_no_empty_columns(z_train), y[train_idx])
        oof[test_idx] = m.predict(z_test)
        if proba is not None:  # columns in the order of ``classes``, whichever the fold saw
            cols = [classes.index(str(c)) for c in m.classes_]
            proba[np.ix_(test_idx, cols)] = m.predict_proba(z_test)
        imp = permutation_importance(
            m, z_test, y[test_idx], n_repeats=3, random_state=seed, n_jobs=1
        )
        importances.append(imp.importances_mean)
    imp = dict(zip(names, np.mean(importances, axis=0).tolist(), strict=True))
    imp = dict(sorted(imp.items(), key=lambda kv: -kv[1]))
    common = {
        "target": target,
        "kind": kind,
        "n_records": len(y),
        "n_groups": n_groups,
        "folds": folds,
    }
    if kind == "classification":
        labels = list(classes)
        rec = recall_score(y, oof.astype(str), labels=labels, average=None, zero_division=0)
        report = TrainingReport(
            **common,
            classes=classes,
            cv_accuracy=float(accuracy_score(y, oof.astype(str))),
            cv_macro_f1=float(f1_score(y, oof.astype(str), labels=labels, average="macro")),
            per_class_recall=dict(zip(labels, (float(r) for r in rec), strict=True)),
            confusion=tuple(
                tuple(int(v) for v in row)
                for row in confusion_matrix(y, oof.astype(str), labels=labels)
            ),
            importance=imp,
            predictions=oof.astype(str),
            probabilities=proba,
        )
    else:
        report = TrainingReport(
            **common,
            cv_mae=float(mean_absolute_error(y, oof)),
            cv_r2=float(r2_score(y, oof)),
            importance=imp,
            predictions=oof,
        )
    # the saved model: the whole pipeline fitted on every record (the first stage's M is the
    # dataset's, from its slowest record, as in dataset_features)
    hz = meta["speed_rpm"].to_numpy(dtype=np.float64) / 60.0
    pipe.named_steps["features"].fit(with_speed(dataset.signals[:1], float(hz.min())))
    if template is None:
        model.fit(_no_empty_columns(X), y)
    else:
        template.fit(X, y)
        model.fit(_no_empty_columns(template.transform(X)), y)
    speeds = meta["speed_rpm"].to_numpy(dtype=np.float64)
    window = man["signal"]["samples"] / fs
    info = ModelInfo(
        target=target,
        kind=kind,
        classes=classes,
        features=tuple(names),
        gearmon_version=__version__,
        recipe=str(man.get("recipe", "")),
        recipe_sha256=str(man["identity"]["recipe_sha256"]),
        signal_name=dataset.signal_name,
        quantity=quantity,
        unit=unit,
        teeth=teeth,
        bearings=tuple(machine.get("bearings", ())),
        sample_rate_hz=(fs, fs),
        window_s=(window, window),
        speed_rpm=(float(speeds.min()), float(speeds.max())),
        n_records=len(y),
    )
    return TrainedModel(pipe, info), report


def _no_empty_columns(z: np.ndarray) -> np.ndarray:
    """``z`` with every column that is NaN in all rows set to 0 (a constant, which the trees
    never split on, as on a column of no values). scikit-learn 1.9's histogram binning fails on
    a column of NaN only (``sliding_window_view`` of no distinct values), which a small dataset
    gives: the template columns with fewer than 5 strong records, a mesh harmonic above every
    record's Nyquist order."""
    empty = np.all(np.isnan(z), axis=0)
    if not empty.any():
        return z
    out = np.array(z, dtype=np.float64)
    out[:, empty] = 0.0
    return out


def save_model(
    model: TrainedModel, path: str | os.PathLike[str], *, overwrite: bool = False
) -> Path:
    """Write ``model`` with skops (``.skops``), atomically."""
    p = check_output(path, overwrite=overwrite, suffixes=(".skops",), what="model file")
    with atomic_path(p, overwrite=overwrite) as tmp:
        sio.dump({"pipeline": model.pipeline, "info": dataclasses.asdict(model.info)}, tmp)
    return p


def load_model(path: str | os.PathLike[str]) -> TrainedModel:
    """Read a model file, refusing any type outside :data:`TRUSTED` (nothing is executed)."""
    p = Path(path)
    if not p.is_file():
        raise ModelError(f"model file {str(p)!r}: no such file")
    try:
        types = _types_in(p)
        untrusted = sio.get_untrusted_types(file=p)
    except Exception as exc:  # not a skops file: zipfile, json or skops fail however they fail
        raise ModelError(f"{str(p)!r} is not a gearmon model file (skops): {exc}") from None
    foreign = [t for t in types | set(untrusted) if t not in TRUSTED]
    if foreign:
        raise ModelError(
            f"{str(p)!r} holds types a gearmon model never holds, refused unread: "
            + ", ".join(sorted(foreign)[:5])
        )
    try:
        data = sio.load(p, trusted=list(untrusted))
        info = data["info"]
        pipeline = data["pipeline"]
        fields = {f.name for f in dataclasses.fields(ModelInfo)}
        missing = fields - set(info)
        if missing:
            raise KeyError(", ".join(sorted(missing)))
        info = ModelInfo(
            **{k: (tuple(v) if isinstance(v, list) else v) for k, v in info.items() if k in fields}
        )
    except ModelError:
        raise
    except Exception as exc:
        raise ModelError(f"{str(p)!r}: not a gearmon model of this version ({exc})") from None
    if not isinstance(pipeline, Pipeline):
        raise ModelError(f"{str(p)!r}: holds no pipeline")
    return TrainedModel(pipeline, info)


def _in(value: float, span: tuple[float, float], rel: float = 1e-6) -> bool:
    lo, hi = span
    return lo * (1 - rel) <= value <= hi * (1 + rel)


def predict_windows(
    model: TrainedModel,
    signal: np.ndarray,
    fs: float,
    rpm: float,
    *,
    unit: str = "m/s2",
    window_s: float | None = None,
    teeth: tuple[int, int] | None = None,
    allow_out_of_range: bool = False,
) -> list[dict[str, Any]]:
    """The model's call on each whole window of ``signal``.

    Parameters
    ----------
    model : TrainedModel
    signal : array_like [shape=(n,)]
        Acceleration in ``unit``.
    fs : float
        Sample rate [Hz].
    rpm : float
        Speed of the input shaft [rev/min] (the pinion's; a bearing rig's shaft).
    unit : {"m/s2", "g"}
    window_s : float, optional
        Window length [s]; default the trained window.
    teeth : (int, int), optional
        The measured machine's teeth: refused when they differ from the trained ones.
    allow_out_of_range : bool
        Predict windows outside the trained ranges, marking them ``in_range: false``, instead of
        refusing them.

    Returns
    -------
    list of dict
        Per window: ``start_s``, ``label`` (or ``value`` for a regression), ``probabilities``
        (classification), ``in_range``.
    """
    info = model.info
    if unit not in ("m/s2", "g"):
        raise ModelError(f"unit must be m/s2 or g, got {unit!r}")
    if teeth is not None and not info.teeth:
        raise ModelError("teeth given, but the model was trained on a machine without gears")
    if teeth is not None and tuple(int(t) for t in teeth) != tuple(info.teeth):
        raise ModelError(
            f"teeth {tuple(teeth)} differ from the trained machine's {tuple(info.teeth)}"
        )
    w = info.window_s[0] if window_s is None else float(window_s)
    problems = []
    for what, value, span in (
        ("speed [rev/min]", float(rpm), info.speed_rpm),
        ("sample rate [Hz]", float(fs), info.sample_rate_hz),
        ("window [s]", w, info.window_s),
    ):
        if not _in(value, span):
            problems.append(
                f"{what} {value:g} is outside the trained range [{span[0]:g}, {span[1]:g}]"
            )
    if problems and not allow_out_of_range:
        raise ModelError("; ".join(problems) + " (--allow-out-of-range predicts and marks them)")
    x = np.asarray(signal, dtype=np.float64) * (G if unit == "g" else 1.0)
    n = round(w * fs)
    if n < 2 or x.size < n:
        raise ModelError(f"signal of {x.size / fs:g} s is shorter than one window of {w:g} s")
    k = x.size // n
    rows = x[: k * n].reshape(k, n)
    feats = model.pipeline.named_steps["features"]
    pipe = model.pipeline
    if isinstance(feats, BearingFeatures):
        if float(fs) != float(feats.fs):  # nothing learnt: the same stage at the signal's rate
            fresh = clone(feats).set_params(fs=float(fs)).fit(with_speed(rows[:1], rpm / 60.0))
            pipe = Pipeline([("features", fresh), *list(model.pipeline.steps)[1:]])
    elif n != feats.n_features_in_ - 1 or float(fs) != float(feats.fs):
        # another window length or rate than trained: a first stage of that input, with the
        # trained TSA length (the template is defined on it)
        fresh = clone(feats).set_params(fs=float(fs), samples_per_rev=feats.samples_per_rev_)
        fresh.fit(with_speed(rows[:1], rpm / 60.0))
        pipe = Pipeline([("features", fresh), *list(model.pipeline.steps)[1:]])
    X = with_speed(rows, rpm / 60.0)
    out = []
    if info.kind == "classification":
        proba = pipe.predict_proba(X)
        classes = [str(c) for c in pipe.classes_]
        for i in range(k):
            j = int(np.argmax(proba[i]))
            out.append(
                {
                    "start_s": i * n / fs,
                    "label": classes[j],
                    "probabilities": {c: float(p) for c, p in zip(classes, proba[i], strict=True)},
                    "in_range": not problems,
                }
            )
    else:
        values = pipe.predict(X)
        for i in range(k):
            out.append({"start_s": i * n / fs, "value": float(values[i]), "in_range": not problems})
    return out
