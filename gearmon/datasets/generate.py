"""Generate a recipe's records into a dataset directory, on one process, many, or a cluster.

The work is cut into shards of ``shard_records`` consecutive selected records. A shard is one
task: it builds each record's scenario from the recipe
(:meth:`~gearmon.datasets.recipe.Recipe.scenario`), simulates it, and writes the shard's signal
file and its metadata sidecar into the directory. The tasks run

- in this process (``jobs=1``),
- on ``jobs`` local worker processes (joblib's loky backend: processes, because the
  simulation's work buffers are per process), or
- on a dask.distributed cluster (``scheduler=ADDRESS``, or a ``distributed.Client``), the
  workers writing their shards into the directory (a shared file system on a cluster).

The client (this process) writes ``dataset.json`` first and the metadata table, manifest and
card last. Each worker pins BLAS to one thread. A record depends on its index and the recipe
only (:mod:`gearmon.datasets.recipe`), and a shard on its indices only, so the dataset is the
same, bit for bit, whatever the number or kind of workers.

An interrupted run (killed, a worker lost) leaves whole shards only (each written under a
temporary name and renamed); running the same command again keeps the finished shards (their
sidecar names their checksum and the dataset's identity) and makes the rest. A different recipe
into the same directory is refused unless ``overwrite``, which also makes the same dataset afresh
(after a change of the simulator, say) instead of resuming it.

Warnings that repeat per record (a detached tooth at 70 % depth) are counted per kind and
reported once each at the end, with the count and one example.
"""

from __future__ import annotations

import collections
import json
import logging
import os
import re
import sys
import time
import warnings
from collections.abc import Callable, Iterable, Mapping
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd
import pyarrow as pa
import pyarrow.parquet as pq
from threadpoolctl import threadpool_limits

from gearmon import __version__
from gearmon.core.files import atomic_path, atomic_write
from gearmon.core.records import plain
from gearmon.datasets import store
from gearmon.datasets.recipe import Recipe
from gearmon.errors import DatasetError, GearmonError, GearmonWarning
from gearmon.simulator.simulation.labels import SEVERITY_CLASSES, crack_severity
from gearmon.simulator.simulation.run import simulate
from gearmon.simulator.simulation.warm import warm_up

__all__ = ["DatasetWarning", "generate", "make_shard", "record_row"]

log = logging.getLogger("gearmon")

#: the label columns of the metadata table (besides the varied values)
LABELS = (
    "condition",
    "faults",
    "load_kind",
    "crack_severity",
    "crack_depth_percent",
    "bearing_defect",
)


class DatasetWarning(GearmonWarning):
    """A warning of the records of a dataset, counted per kind (:func:`generate`)."""


def _kind(message: str) -> str:
    """A warning's kind: its text with the numbers taken out."""
    return re.sub(r"-?\d+(\.\d+)?(e[-+]?\d+)?", "#", message)


def record_row(recipe: Recipe, index: int, meta: Mapping[str, Any]) -> dict[str, Any]:
    """One record's row of the metadata table: index, stratum, seed, group, every varied value
    (scalars; lists and tables as JSON text), labels, operating values."""
    values = recipe.values(index)
    depths = [d for d in meta["crack_depth_percent"] if d is not None]
    depth = max(depths, default=0.0)
    speed = float(np.mean(meta["input_speed_rpm"]))
    torque = float(meta["load_torque_nm"])
    row: dict[str, Any] = {
        "index": int(index),
        "stratum": recipe.stratum_of(index).name,
        "seed": int(meta["seed"]),
        "group": recipe.group(values),
        "condition": meta["condition"],
        "faults": "+".join(meta["faults"]) or "none",
        "load_kind": meta["load_kind"],
        "crack_severity": crack_severity(depth),
        "crack_depth_percent": float(depth),
        "bearing_defect": meta["bearing_defect"],
        "speed_rpm": speed,
        "load_torque_nm": torque,
        "fluctuation_fraction": (
            float(meta["fluctuation_amplitude_nm"]) / torque if torque > 0 else 0.0
        ),
        "sample_rate_hz": float(meta["sample_rate_hz"]),
    }
    for path, v in values.items():
        if isinstance(v, bool | int | float | str):
            row[path] = v
        else:
            row[path] = json.dumps(plain(v))
    return row


def make_shard(
    recipe: Recipe, shard: int, indices: list[int], directory: str, identity: Mapping[str, Any]
) -> dict[str, Any]:
    """Simulate the records ``indices`` of ``recipe`` and write them as shard ``shard`` of the
    dataset in ``directory`` (``identity``: its ``dataset.json`` entry); return the shard's
    sidecar (rows, checksum, warnings).

    The task every worker runs; BLAS is pinned to one thread while it runs.
    """
    d = Path(directory)
    rows: list[dict[str, Any]] = []
    counts: collections.Counter[str] = collections.Counter()
    examples: dict[str, str] = {}
    signals: np.ndarray | None = None
    name = None
    with threadpool_limits(1):
        for k, index in enumerate(indices):
            scenario = recipe.scenario(int(index))
            with warnings.catch_warnings(record=True) as caught:
                warnings.simplefilter("always")
                try:
                    rec = simulate(scenario)
                except GearmonError as exc:
                    raise DatasetError(f"recipe {recipe.name!r} record {index}: {exc}") from None
            seen = set()  # counted once per record, however often the record warned
            for w in caught:
                text = f"{w.category.__name__}: {w.message}"
                kind = _kind(text)
                if kind not in seen:
                    seen.add(kind)
                    counts[kind] += 1
                    examples.setdefault(kind, f"record {index}: {text}")
            if signals is None:
                signals = np.empty((len(indices), rec.signal.size), dtype=recipe.dtype)
                name = rec.signal_name
            elif rec.signal.size != signals.shape[1]:
                raise DatasetError(
                    f"recipe {recipe.name!r} record {index}: {rec.signal.size} samples, the "
                    f"shard's first record {signals.shape[1]}: a recipe must not vary the "
                    "duration or the sample rate"
                )
            signals[k] = rec.signal
            rows.append(record_row(recipe, int(index), rec.metadata))
    assert signals is not None
    path = d / store.SHARDS / store.shard_name(shard, recipe.format)
    sha = store.write_signals(path, signals, recipe.format)
    sidecar = {
        "shard": shard,
        "file": path.name,
        "records": len(indices),
        "indices": [int(i) for i in indices],
        "samples": int(signals.shape[1]),
        "signal_name": name,
        "sha256": sha,
        "identity": dict(identity),
        "rows": rows,
        "warnings": {k: {"count": c, "example": examples[k]} for k, c in counts.items()},
    }
    store.write_json(path.with_suffix(".json"), sidecar)
    return sidecar


def _identity(recipe: Recipe, limit: int | None) -> dict[str, Any]:
    return {
        **recipe.identity(),
        "recipe": recipe.name,
        "limit": limit,
        "shard_records": recipe.shard_records,
        "format": recipe.format,
        "dtype": recipe.dtype,
    }


def _prepare(d: Path, recipe: Recipe, identity: dict[str, Any], overwrite: bool) -> bool:
    """Check the directory; return whether it holds a run of this dataset to resume."""
    entries = store.open_directory(d)
    if not entries:
        return False
    if (d / store.DATASET_FILE).is_file():
        old = store.read_json(d / store.DATASET_FILE, "dataset description").get("identity")
        if old == identity and not overwrite:
            return True  # the same dataset: resume it (with overwrite: generate it afresh)
        if not overwrite:
            what = (
                "another recipe"
                if (old or {}).get("recipe_sha256") != identity["recipe_sha256"]
                else "other settings"
            )
            raise DatasetError(
                f"dataset directory {str(d)!r} holds a dataset of {what} "
                f"({(old or {}).get('recipe')!r}); use --overwrite to replace it"
            )
    elif not overwrite and any(e in store.OWN_FILES for e in entries):
        raise DatasetError(f"dataset directory {str(d)!r} holds a damaged dataset; use --overwrite")
    store.clear_directory(d)  # overwrite: this directory's own dataset files only
    return False


def _progress(total: int, show: bool | None):
    if show is None:
        show = sys.stderr.isatty()
    if not show:
        return None
    from tqdm import tqdm

    return tqdm(total=total, unit="record", desc="gearmon dataset", file=sys.stderr, leave=True)


def _run_local(tasks: list, recipe: Recipe, d: Path, ident: dict, jobs: int) -> Iterable[dict]:
    if jobs == 1:
        for shard, idx in tasks:
            yield make_shard(recipe, shard, idx, str(d), ident)
        return
    from joblib import Parallel, delayed

    par = Parallel(
        n_jobs=jobs, backend="loky", return_as="generator_unordered", inner_max_num_threads=1
    )
    yield from par(delayed(make_shard)(recipe, shard, idx, str(d), ident) for shard, idx in tasks)


def _run_dask(tasks: list, recipe: Recipe, d: Path, ident: dict, scheduler: Any) -> Iterable[dict]:
    from distributed import Client, as_completed

    own = not isinstance(scheduler, Client)
    try:
        client = Client(scheduler) if own else scheduler
    except OSError as exc:
        raise DatasetError(f"scheduler {scheduler!r}: cannot connect: {exc}") from None
    try:
        futures = [
            client.submit(
                make_shard,
                recipe,
                shard,
                idx,
                str(d),
                ident,
                pure=False,
                key=f"gearmon-shard-{shard}-{os.getpid()}",
            )
            for shard, idx in tasks
        ]
        for fut in as_completed(futures):
            yield fut.result()
    finally:
        if own:
            client.close()


def generate(
    recipe: Recipe,
    directory: str | os.PathLike[str],
    *,
    jobs: int = 1,
    scheduler: Any = None,
    limit: int | None = None,
    overwrite: bool = False,
    progress: bool | None = None,
    on_shard: Callable[[dict], None] | None = None,
) -> dict[str, Any]:
    """Generate ``recipe``'s records into ``directory`` (module docstring); return the manifest.

    Parameters
    ----------
    recipe : Recipe
    directory : str or path-like
        A new or empty directory, or one holding an unfinished run of the same recipe, limit and
        settings (resumed), or (with ``overwrite``) a dataset to replace.
    jobs : int
        Local worker processes (1: this process).
    scheduler : str or distributed.Client, optional
        A dask.distributed scheduler address (``tcp://host:8786``) or client: run the shards
        on its workers instead.
    limit : int, optional
        Only this many records, taken from every stratum in proportion
        (:meth:`~gearmon.datasets.recipe.Recipe.select`).
    overwrite : bool
        Replace the dataset in ``directory``: one of another recipe or other settings, or this
        one's, generated afresh instead of resumed.
    progress : bool, optional
        A tqdm bar on stderr; default: when stderr is a terminal.
    on_shard : callable, optional
        Called with each finished shard's sidecar (in completion order).

    Returns
    -------
    dict
        The manifest (also written as ``manifest.json``).
    """
    if isinstance(jobs, bool) or not isinstance(jobs, int) or jobs < 1:
        raise DatasetError(f"jobs must be an integer >= 1, got {jobs!r}")
    # absolute: worker processes (loky reuses its workers across calls, dask's run elsewhere)
    # need not share this process's working directory
    d = Path(directory).absolute()
    selected = recipe.select(limit)
    identity = _identity(recipe, None if limit is None or limit >= recipe.n_records else int(limit))
    resume = _prepare(d, recipe, identity, overwrite)
    started = time.perf_counter()
    if not resume:
        (d / store.SHARDS).mkdir(exist_ok=True)
        store.write_json(
            d / store.DATASET_FILE,
            {"identity": identity, "recipe_text": recipe.text, "gearmon_version": __version__},
        )
    (d / store.SHARDS).mkdir(exist_ok=True)
    k = recipe.shard_records
    tasks = [
        (s, [int(i) for i in selected[s * k : (s + 1) * k]]) for s in range(-(-selected.size // k))
    ]
    done: dict[int, dict] = {}
    for shard, _ in tasks:
        meta = store.shard_status(d, shard, recipe.format, identity)
        if meta is not None:
            done[shard] = meta
    todo = [t for t in tasks if t[0] not in done]
    if resume and done:
        log.info("resuming: %d of %d shards already finished", len(done), len(tasks))
    bar = _progress(selected.size, progress)
    if bar is not None:
        bar.update(sum(m["records"] for m in done.values()))
    try:
        if todo:
            if jobs > 1 or scheduler is not None:
                warm_up()  # compile or load the kernels once, before the workers all do
            results = (
                _run_dask(todo, recipe, d, identity, scheduler)
                if scheduler is not None
                else _run_local(todo, recipe, d, identity, min(jobs, len(todo)))
            )
            for meta in results:
                done[meta["shard"]] = meta
                if bar is not None:
                    bar.update(meta["records"])
                if on_shard is not None:
                    on_shard(meta)
    finally:
        if bar is not None:
            bar.close()
    manifest = _finish(d, recipe, identity, [done[s] for s, _ in tasks])
    log.info(
        "%d records in %d shards written to %s (%.1f s)",
        selected.size, len(tasks), d, time.perf_counter() - started,
    )  # fmt: skip
    return manifest


def _finish(d: Path, recipe: Recipe, identity: dict, shards: list[dict]) -> dict[str, Any]:
    rows = [r for s in shards for r in s["rows"]]
    frame = pd.DataFrame(rows)
    table = pa.Table.from_pandas(frame, preserve_index=False)
    with atomic_path(d / store.METADATA_FILE, overwrite=True) as tmp:
        pq.write_table(table, tmp)
    samples = {s["samples"] for s in shards}
    names = {s["signal_name"] for s in shards}
    if len(samples) != 1 or len(names) != 1:
        raise DatasetError(
            f"dataset {str(d)!r}: shards disagree on the signal ({samples}, {names})"
        )
    merged: dict[str, dict[str, Any]] = {}
    for s in shards:
        for kind, w in s["warnings"].items():
            m = merged.setdefault(kind, {"count": 0, "example": w["example"]})
            m["count"] += w["count"]
    counts = {
        col: {str(k): int(v) for k, v in frame[col].value_counts().sort_index().items()}
        for col in ("condition", "crack_severity", "bearing_defect", "load_kind", "stratum")
    }
    first = recipe.scenario(int(shards[0]["indices"][0]))
    machine = {
        "teeth": [] if first.gear_pair is None else list(first.gear_pair.teeth),
        "kind": first.kind,
        "bearings": [{"gear": b.gear, **b.geometry()} for b in first.bearings],
    }
    manifest = {
        "identity": identity,
        "recipe": recipe.name,
        "description": recipe.description,
        "gearmon_version": __version__,
        "records": len(rows),
        "format": recipe.format,
        "dtype": recipe.dtype,
        "signal": {
            "name": names.pop(),
            "samples": samples.pop(),
            "sample_rate_hz": float(frame["sample_rate_hz"].iloc[0]),
        },
        "machine": machine,
        "severity_classes": list(SEVERITY_CLASSES),
        "group_by": dict(recipe.group_by),
        "groups": int(frame["group"].nunique()),
        "counts": counts,
        "warnings": merged,
        "shards": [
            {
                "file": s["file"],
                "records": s["records"],
                "first_index": s["indices"][0],
                "sha256": s["sha256"],
            }
            for s in shards
        ],
    }
    for w in merged.values():
        warnings.warn(
            f"{w['count']} of {len(rows)} records warned: {w['example']}",
            DatasetWarning,
            stacklevel=3,
        )
    store.write_json(d / store.MANIFEST_FILE, manifest)
    with atomic_write(d / store.CARD_FILE, "w", overwrite=True, encoding="utf-8") as fh:
        fh.write(_card(recipe, manifest))
    return manifest


def _card(recipe: Recipe, m: dict[str, Any]) -> str:
    sig = m["signal"]
    lines = [
        f"# Dataset `{recipe.name}`",
        "",
        recipe.description or "(no description)",
        "",
        f"- {m['records']} records of {sig['samples']} samples at {sig['sample_rate_hz']:g} Hz "
        f"({sig['samples'] / sig['sample_rate_hz']:g} s), channel `{sig['name']}`, {m['dtype']}, "
        f"{len(m['shards'])} {m['format']} shards",
        f"- made by gearmon {m['gearmon_version']} from recipe `{recipe.path.name}` "
        f"(SHA-256 {m['identity']['recipe_sha256'][:16]}...), base scenario "
        f"`{recipe.base_path.name}`, master seed {recipe.seed}",
        f"- cross-validation groups: {m['groups']} bins of "
        + ", ".join(f"{k} by {w:g}" for k, w in m["group_by"].items()),
        "",
        "| label | counts |",
        "|---|---|",
    ]
    for col, c in m["counts"].items():
        lines.append(f"| {col} | " + ", ".join(f"{k}: {v}" for k, v in c.items()) + " |")
    lines += [
        "",
        "Load it with `gearmon.datasets.load(directory)`; `metadata.parquet` has one row per record",
        "(the varied values by scenario path, the labels, the seed); each record is reproduced by",
        "`gearmon dataset scenario RECIPE INDEX` and `gearmon simulate`.",
        "",
    ]
    return "\n".join(lines)
