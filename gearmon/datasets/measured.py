"""Datasets of measured records: the user's signal files and a labels table, in the format of
generated datasets, so that ``gearmon train`` and ``gearmon predict`` work on real data too.

The labels table (CSV with a header) has one row per file: ``file`` (a path relative to the
directory of files, which it may not leave), ``speed_rpm`` (the speed of the input shaft, or of
the shaft carrying the bearing, [rev/min]) and the labels: any of ``crack_severity``,
``bearing_defect``, ``condition`` (text) and ``crack_depth_percent`` (a number), or a column
``label`` that takes the name ``target`` says; optionally ``group``, the cross-validation group
(default: the file, so that windows of one file never fall on both sides of a fold). Every file
is read like any gearmon signal (CSV, ``.npy``, Parquet, MATLAB ``.mat``; ``column`` chooses the
channel, ``fs`` the rate when the file has no time column), converted to m/s^2 (``unit``: ``g``
or ``m/s2``, default the column's unit suffix) and cut into whole windows of ``window_s``; each
window is one record of the dataset (``metadata``: ``file``, ``window``, ``start_s``, the
labels). A file shorter than one window, a label outside its vocabulary, or a file of another
sample rate is an error naming it.

The directory written has the layout of :mod:`gearmon.datasets.store` (``dataset.json``,
``shards/``, ``metadata.parquet``, ``manifest.json``, ``README.md``), with the recipe replaced
by the labels table (its SHA-256 and each file's are the dataset's identity), every file written
atomically, the manifest last; an existing dataset is replaced only with ``overwrite``, but an
interrupted import of the same inputs (no manifest yet) is simply made again by the same
command.
"""

from __future__ import annotations

import hashlib
import math
import os
from collections.abc import Mapping
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd
import pyarrow as pa
import pyarrow.parquet as pq

from gearmon import __version__
from gearmon.core.files import atomic_path, atomic_write
from gearmon.core.formats import read_text_table
from gearmon.core.records import sha256_of
from gearmon.core.units import STANDARD_GRAVITY, quantity_of
from gearmon.datasets import store
from gearmon.diagnostics.io import read_signal
from gearmon.errors import DatasetError, GearmonError
from gearmon.simulator.simulation.labels import SEVERITY_CLASSES

__all__ = ["LABEL_COLUMNS", "import_records"]

#: the label columns a labels table may have, and the values each takes (None: a number)
LABEL_COLUMNS: dict[str, tuple[str, ...] | None] = {
    "crack_severity": SEVERITY_CLASSES,
    "bearing_defect": ("none", "outer", "inner", "element"),
    "condition": ("healthy", "crack", "shaft_crack", "bearing", "compound"),
    "crack_depth_percent": None,
}
SIGNAL_NAME = "measured_acceleration_m_s2"
SHARD_RECORDS = 64


def _speed(text: str, where: str) -> float:
    try:
        v = float(text)
    except ValueError:
        v = math.nan
    if not (math.isfinite(v) and 0.0 < v <= 1e6):
        raise DatasetError(f"{where}: speed_rpm must be a number in (0, 1e6], got {text!r}")
    return v


def _label(column: str, text: str, where: str) -> Any:
    allowed = LABEL_COLUMNS[column]
    if allowed is None:
        try:
            v = float(text)
        except ValueError:
            v = math.nan
        if not (math.isfinite(v) and 0.0 <= v <= 100.0):
            raise DatasetError(f"{where}: {column} must be a number in [0, 100], got {text!r}")
        return v
    if text not in allowed:
        raise DatasetError(f"{where}: {column} must be one of {', '.join(allowed)}, got {text!r}")
    return text


def _inside(root: Path, name: str, where: str) -> Path:
    if not name:
        raise DatasetError(f"{where}: empty file name")
    p = (root / name).resolve()
    if not p.is_relative_to(root.resolve()):
        raise DatasetError(f"{where}: file {name!r} is outside the directory {str(root)!r}")
    return p


def _prepare(d: Path, identity: Mapping[str, Any], overwrite: bool) -> None:
    """Make ``d`` ready: new, empty, an unfinished import of the same inputs (made again), or
    with ``overwrite`` any dataset."""
    entries = store.open_directory(d)
    unfinished = (
        (d / store.DATASET_FILE).is_file()
        and not (d / store.MANIFEST_FILE).is_file()
        and store.read_json(d / store.DATASET_FILE, "dataset description").get("identity")
        == dict(identity)
    )
    if entries and not (overwrite or unfinished):
        raise DatasetError(f"dataset directory {str(d)!r} holds a dataset; use --overwrite")
    store.clear_directory(d)


def import_records(
    files: str | os.PathLike[str],
    labels: str | os.PathLike[str],
    output: str | os.PathLike[str],
    *,
    fs: float | None = None,
    column: str | int | None = None,
    unit: str | None = None,
    window_s: float = 1.0,
    target: str = "condition",
    bearing: Mapping[str, Any] | None = None,
    teeth: tuple[int, int] | None = None,
    overwrite: bool = False,
) -> dict[str, Any]:
    """Build a dataset directory from measured files and a labels table (module docstring).

    Parameters
    ----------
    files : str or path-like
        The directory the table's ``file`` entries are relative to.
    labels : str or path-like
        The labels table (CSV).
    output : str or path-like
        The dataset directory (new or empty, or with ``overwrite`` a dataset to replace).
    fs : float, optional
        Sample rate [Hz] of files without a time column.
    column : str or int, optional
        The channel of every file (name or 0-based index).
    unit : {"g", "m/s2"}, optional
        Unit of the signals; default the column's unit suffix.
    window_s : float
        Record length [s]: each file gives its whole windows.
    target : str
        The name the table's ``label`` column takes (one of :data:`LABEL_COLUMNS`).
    bearing : mapping, optional
        The bearing's ``elements``, ``element_diameter_mm``, ``pitch_diameter_mm``,
        ``contact_angle_deg`` (a ``bearing_defect`` model needs them).
    teeth : (int, int), optional
        The gear pair's teeth (a crack model needs them).
    overwrite : bool
        Replace a dataset in ``output``.

    Returns
    -------
    dict
        The manifest.
    """
    root = Path(files)
    if not root.is_dir():
        raise DatasetError(f"directory of files {str(root)!r}: not a directory")
    if target not in LABEL_COLUMNS:
        raise DatasetError(f"target must be one of {', '.join(LABEL_COLUMNS)}, got {target!r}")
    if unit not in (None, "g", "m/s2"):
        raise DatasetError(f"unit must be g or m/s2, got {unit!r}")
    if not (isinstance(window_s, int | float) and 0.0 < window_s <= 1e5):
        raise DatasetError(f"window_s must be in (0, 1e5] s, got {window_s!r}")
    table = read_text_table(labels, required=("file", "speed_rpm"), what="labels table")
    cols = list(table[0])
    if "label" in cols and target in cols:
        raise DatasetError(f"labels table has both 'label' and {target!r}: keep one")
    label_cols = [c for c in cols if c in LABEL_COLUMNS or c == "label"]
    if not label_cols:
        raise DatasetError(
            f"labels table has no label column; give 'label' or one of {', '.join(LABEL_COLUMNS)}"
        )
    unknown = [c for c in cols if c not in ("file", "speed_rpm", "group", *label_cols)]
    if unknown:
        raise DatasetError(
            f"labels table column {unknown[0]!r} is not file, speed_rpm, group, label or one of "
            + ", ".join(LABEL_COLUMNS)
        )
    lab = Path(labels).name
    rows: list[dict[str, Any]] = []
    windows: list[np.ndarray] = []
    rate = None
    digest = hashlib.sha256(Path(labels).read_bytes())
    for line, entry in enumerate(table, start=2):
        where = f"{lab} row {line - 1}"
        path = _inside(root, entry["file"], where)
        try:
            sig = read_signal(path, fs=fs, column=column)
        except GearmonError as exc:
            raise DatasetError(f"{where}: {exc}") from None
        said = quantity_of(sig.name)
        u = unit or (None if said is None else said[1])
        if said is not None and said[0] != "acceleration":
            raise DatasetError(f"{where}: column {sig.name!r} is not an acceleration ({said[0]})")
        if u not in ("g", "m/s2"):
            raise DatasetError(f"{where}: column {sig.name!r} names no unit: give --unit g or m/s2")
        if rate is None:
            rate = sig.fs
        elif not math.isclose(sig.fs, rate, rel_tol=1e-9):
            raise DatasetError(
                f"{where}: {entry['file']} is sampled at {sig.fs:g} Hz, the first file at "
                f"{rate:g} Hz: one dataset has one sample rate"
            )
        n = round(window_s * sig.fs)
        k = sig.x.size // n
        if n < 2 or k < 1:
            raise DatasetError(
                f"{where}: {entry['file']} ({sig.x.size / sig.fs:g} s) is shorter than one "
                f"window of {window_s:g} s"
            )
        digest.update(sha256_of(path).encode())
        x = sig.x[: k * n].reshape(k, n) * (STANDARD_GRAVITY if u == "g" else 1.0)
        speed = _speed(entry["speed_rpm"], where)
        labs = {
            (target if c == "label" else c): _label(target if c == "label" else c, entry[c], where)
            for c in label_cols
        }
        for j in range(k):
            rows.append(
                {
                    "index": len(rows),
                    "file": entry["file"],
                    "window": j,
                    "start_s": j * n / sig.fs,
                    "group": entry.get("group") or entry["file"],
                    "speed_rpm": speed,
                    "sample_rate_hz": sig.fs,
                    **labs,
                }
            )
        windows.append(x.astype(np.float32))
    assert rate is not None
    signals = np.vstack(windows)
    d = Path(output).absolute()
    identity = {
        "recipe": f"import:{lab}",
        "recipe_sha256": digest.hexdigest(),
        "window_s": float(window_s),
        "column": None if column is None else str(column),
    }
    _prepare(d, identity, overwrite)
    store.write_json(d / store.DATASET_FILE, {"identity": identity, "gearmon_version": __version__})
    (d / store.SHARDS).mkdir(exist_ok=True)
    shards = []
    for s, start in enumerate(range(0, len(rows), SHARD_RECORDS)):
        part = signals[start : start + SHARD_RECORDS]
        path = d / store.SHARDS / store.shard_name(s, "npy")
        sha = store.write_signals(path, part, "npy")
        shards.append(
            {"file": path.name, "records": len(part), "first_index": start, "sha256": sha}
        )
    frame = pd.DataFrame(rows)
    with atomic_path(d / store.METADATA_FILE, overwrite=True) as tmp:
        pq.write_table(pa.Table.from_pandas(frame, preserve_index=False), tmp)
    present = [c for c in LABEL_COLUMNS if c in frame and LABEL_COLUMNS[c] is not None]
    manifest = {
        "identity": identity,
        "recipe": f"import:{lab}",
        "description": f"measured records of {root.name} labelled by {lab}",
        "gearmon_version": __version__,
        "records": len(rows),
        "format": "npy",
        "dtype": "float32",
        "signal": {
            "name": SIGNAL_NAME,
            "samples": int(signals.shape[1]),
            "sample_rate_hz": float(rate),
        },
        "machine": {
            "kind": "measured",
            "teeth": [] if teeth is None else [int(t) for t in teeth],
            "bearings": [] if bearing is None else [{"gear": "pinion", **dict(bearing)}],
        },
        "group_by": {},
        "groups": int(frame["group"].nunique()),
        "counts": {
            c: {str(k): int(v) for k, v in frame[c].value_counts().sort_index().items()}
            for c in present
        },
        "warnings": {},
        "shards": shards,
    }
    store.write_json(d / store.MANIFEST_FILE, manifest)
    with atomic_write(d / store.CARD_FILE, "w", overwrite=True, encoding="utf-8") as fh:
        fh.write(
            f"# Measured dataset `{lab}`\n\n- {len(rows)} windows of {window_s:g} s at "
            f"{rate:g} Hz from {len(table)} files of `{root}`, in m/s^2 ({SIGNAL_NAME})\n"
            f"- cross-validation groups: {manifest['groups']} (the table's group, else the file)\n"
            + "".join(
                f"- {c}: " + ", ".join(f"{k} {v}" for k, v in manifest["counts"][c].items()) + "\n"
                for c in present
            )
        )
    return manifest
