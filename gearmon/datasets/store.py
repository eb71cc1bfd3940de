"""The dataset directory: its files, how shards are written and checked, and how it is read.

A dataset made by :func:`gearmon.datasets.generate.generate` is a directory::

    dataset.json          what the dataset is: the recipe (text and SHA-256), the base
                          scenario's SHA-256, the records selected (``--limit``), shard size,
                          format and sample type. Written first: a resumed run checks it.
    shards/shard-000000.npy   the signals of records [0, shard_records): a 2-D array, one row per
                          record (or ``.parquet``: one row per record, a ``signal`` list column)
    shards/shard-000000.json  that shard's metadata rows, its warnings, and the SHA-256 of the
                          signal file: a shard is finished when the two agree
    metadata.parquet      one row per record, in index order: every varied value (columns named
                          by their scenario path), the labels, the seed, the group
    manifest.json         the dataset.json entries, the signal (name, unit, rate, samples), counts
                          per label, every shard with its SHA-256, the warnings per kind
    README.md             a short dataset card

Every file is written under a temporary name and renamed (:mod:`gearmon.core.files`), so an
interrupted run leaves whole shards or none; the same command resumes it.

:func:`load` reads a finished dataset: :class:`Dataset` with ``metadata`` (a DataFrame, index
order), ``signals`` (a lazy 2-D array over the shards, memory-mapped for ``.npy``) and
``batches`` for data larger than memory.
"""

from __future__ import annotations

import contextlib
import json
import os
import shutil
from collections.abc import Iterator, Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd
import pyarrow as pa
import pyarrow.parquet as pq

from gearmon.core.files import atomic_path, atomic_write, path_status
from gearmon.core.records import plain, sha256_of
from gearmon.errors import DatasetError

__all__ = [
    "DATASET_FILE",
    "MANIFEST_FILE",
    "METADATA_FILE",
    "OWN_FILES",
    "Dataset",
    "ShardedSignals",
    "clear_directory",
    "load",
    "open_directory",
    "read_json",
    "shard_name",
    "shard_status",
    "write_json",
    "write_signals",
]

DATASET_FILE = "dataset.json"
MANIFEST_FILE = "manifest.json"
METADATA_FILE = "metadata.parquet"
CARD_FILE = "README.md"
SHARDS = "shards"
#: the files a dataset directory may hold besides its shards (a directory with others is not
#: a dataset, and is never written into)
OWN_FILES = (DATASET_FILE, MANIFEST_FILE, METADATA_FILE, CARD_FILE, SHARDS)


def open_directory(d: Path) -> list[str]:
    """The entries of a dataset directory about to be written (created when missing, with an
    existing parent); a path that is not a directory, or a directory holding files that are not
    a dataset's, is refused (a DatasetError naming it): a dataset is never written among other
    files."""
    st = path_status(d, error=DatasetError, what="dataset directory")
    if st is None:
        if not d.parent.is_dir():
            raise DatasetError(f"dataset directory {str(d)!r}: its parent does not exist")
        if not os.access(d.parent, os.W_OK):
            raise DatasetError(f"dataset directory {str(d)!r}: cannot create it (no write access)")
        d.mkdir()
        return []
    if not d.is_dir():
        raise DatasetError(f"dataset directory {str(d)!r} exists and is not a directory")
    if not os.access(d, os.W_OK):
        raise DatasetError(f"dataset directory {str(d)!r}: no write access")
    entries = [p.name for p in d.iterdir()]
    foreign = [e for e in entries if e not in OWN_FILES and not e.startswith(".")]
    if foreign:
        raise DatasetError(
            f"dataset directory {str(d)!r} holds other files ({', '.join(sorted(foreign)[:3])}"
            f"{', ...' if len(foreign) > 3 else ''}): not a gearmon dataset; choose a new or "
            "empty directory"
        )
    return entries


def clear_directory(d: Path) -> None:
    """Remove a dataset directory's own files (:data:`OWN_FILES`), nothing else."""
    for e in OWN_FILES:
        p = d / e
        if p.is_dir() and not p.is_symlink():
            shutil.rmtree(p)
        elif p.exists() or p.is_symlink():
            p.unlink()


def shard_name(shard: int, fmt: str) -> str:
    """The signal file of shard number ``shard`` (``shard-000012.npy``)."""
    return f"shard-{shard:06d}.{fmt}"


def read_json(path: Path, what: str) -> dict[str, Any]:
    """A JSON file of the dataset (a DatasetError naming it when missing or damaged)."""
    try:
        with open(path, encoding="utf-8") as fh:
            data = json.load(fh)
    except FileNotFoundError:
        raise DatasetError(f"{str(path)!r}: no {what}") from None
    except (OSError, UnicodeDecodeError, json.JSONDecodeError) as exc:
        raise DatasetError(f"{str(path)!r}: cannot read the {what}: {exc}") from None
    if not isinstance(data, dict):
        raise DatasetError(f"{str(path)!r}: the {what} is not a JSON object")
    return data


def write_json(path: Path, data: Mapping[str, Any]) -> None:
    """Write ``data`` as JSON, atomically (replacing the dataset's own file)."""
    with atomic_write(path, "w", overwrite=True, encoding="utf-8") as fh:
        json.dump(plain(data), fh, indent=1, allow_nan=False)
        fh.write("\n")


def write_signals(path: Path, signals: np.ndarray, fmt: str) -> str:
    """Write a shard's signals (rows = records) atomically; return the file's SHA-256."""
    with atomic_path(path, overwrite=True) as tmp:
        if fmt == "npy":
            with open(tmp, "wb") as fh:
                np.save(fh, np.ascontiguousarray(signals), allow_pickle=False)
        else:
            n = signals.shape[1]
            flat = pa.array(np.ascontiguousarray(signals).ravel())
            column = pa.FixedSizeListArray.from_arrays(flat, n)
            pq.write_table(pa.table({"signal": column}), tmp)
    return sha256_of(path)


def shard_status(directory: Path, shard: int, fmt: str, identity: Mapping[str, Any]) -> dict | None:
    """The sidecar of a finished shard, or ``None`` if the shard must be (re)made: missing,
    written for another dataset, or its signal file not the one the sidecar names."""
    data = directory / SHARDS / shard_name(shard, fmt)
    side = data.with_suffix(".json")
    if not side.is_file() or not data.is_file():
        return None
    try:
        meta = read_json(side, "shard metadata")
    except DatasetError:
        return None
    if meta.get("identity") != dict(identity) or meta.get("sha256") != sha256_of(data):
        return None
    return meta


# ---------------------------------------------------------------- reading
class ShardedSignals:
    """The records' signals as one lazy 2-D array (rows = records, index order) over the shards.

    ``len``, ``shape``, ``dtype``; indexing by an integer (one record), a slice, an integer array
    or a boolean mask (a new array of those rows, read shard by shard); ``numpy.asarray`` reads
    all. ``.npy`` shards are memory-mapped: only the rows asked for are read.
    """

    def __init__(
        self, files: Sequence[Path], rows: Sequence[int], n_samples: int, dtype: str, fmt: str
    ) -> None:
        self._files = list(files)
        self._fmt = fmt
        self._starts = np.concatenate([[0], np.cumsum(rows)]).astype(np.int64)
        self.shape = (int(self._starts[-1]), int(n_samples))
        self.dtype = np.dtype(dtype)
        self._cache: dict[int, np.ndarray] = {}

    def __len__(self) -> int:
        return self.shape[0]

    def _shard(self, k: int) -> np.ndarray:
        arr = self._cache.get(k)
        if arr is None:
            path = self._files[k]
            try:
                if self._fmt == "npy":
                    arr = np.load(path, mmap_mode="r", allow_pickle=False)
                else:
                    col = pq.read_table(path, columns=["signal"]).column("signal").combine_chunks()
                    arr = col.values.to_numpy().reshape(len(col), -1)
            except Exception as exc:  # a damaged file fails however numpy or pyarrow fails
                raise DatasetError(f"{str(path)!r}: cannot read the shard: {exc}") from None
            want = (int(self._starts[k + 1] - self._starts[k]), self.shape[1])
            if arr.shape != want or arr.dtype != self.dtype:
                raise DatasetError(
                    f"{str(path)!r}: shard holds {arr.shape} {arr.dtype}, the manifest says "
                    f"{want} {self.dtype}"
                )
            if self._fmt == "npy":  # memory maps are cheap to keep; parquet shards are read again
                self._cache[k] = arr
        return arr

    def _rows(self, rows: np.ndarray) -> np.ndarray:
        out = np.empty((rows.size, self.shape[1]), self.dtype)
        shard = np.searchsorted(self._starts, rows, side="right") - 1
        for k in np.unique(shard):
            sel = shard == k
            out[sel] = self._shard(int(k))[rows[sel] - self._starts[k]]
        return out

    def __getitem__(self, item: Any) -> np.ndarray:
        n = self.shape[0]
        if isinstance(item, int | np.integer) and not isinstance(item, bool):
            i = int(item) + (n if item < 0 else 0)
            if not 0 <= i < n:
                raise IndexError(f"record {item} out of range for {n} records")
            return np.array(self._rows(np.array([i]))[0])
        if isinstance(item, slice):
            return self._rows(np.arange(n)[item])
        rows = np.asarray(item)
        if rows.dtype == bool:
            if rows.shape != (n,):
                raise IndexError(f"boolean index must have {n} entries, got {rows.shape}")
            rows = np.flatnonzero(rows)
        rows = rows.astype(np.int64)
        if rows.size and (rows.min() < -n or rows.max() >= n):
            raise IndexError(f"record index out of range for {n} records")
        return self._rows(np.where(rows < 0, rows + n, rows))

    def __array__(self, dtype=None, copy=None) -> np.ndarray:
        out = self[:]
        return out if dtype is None else out.astype(dtype)


@dataclass(frozen=True)
class Dataset:
    """A finished dataset directory (:func:`load`).

    Attributes
    ----------
    directory : Path
    manifest : dict
        ``manifest.json``: recipe, signal, counts, shards.
    metadata : pandas.DataFrame
        One row per record in index order (``index`` the recipe's record index).
    signals : ShardedSignals
        One row per record, aligned with ``metadata``.
    """

    directory: Path
    manifest: dict[str, Any]
    metadata: pd.DataFrame
    signals: ShardedSignals

    @property
    def fs(self) -> float:
        """Sample rate of the signals [Hz]."""
        return float(self.manifest["signal"]["sample_rate_hz"])

    @property
    def signal_name(self) -> str:
        """The recorded channel with its unit suffix (``pinion_housing_acceleration_m_s2``)."""
        return str(self.manifest["signal"]["name"])

    def __len__(self) -> int:
        return len(self.metadata)

    def batches(self, size: int = 256) -> Iterator[tuple[pd.DataFrame, np.ndarray]]:
        """``(metadata rows, signals)`` of ``size`` records at a time, in index order."""
        if isinstance(size, bool) or not isinstance(size, int) or size < 1:
            raise DatasetError(f"batch size must be an integer >= 1, got {size!r}")
        for start in range(0, len(self), size):
            stop = min(start + size, len(self))
            yield self.metadata.iloc[start:stop], self.signals[start:stop]


def _dataset_dir(directory: str | os.PathLike[str]) -> Path:
    d = Path(directory)
    st = path_status(d, error=DatasetError, what="dataset directory")
    if st is None:
        raise DatasetError(f"dataset directory {str(d)!r}: no such directory")
    if not d.is_dir():
        raise DatasetError(f"dataset directory {str(d)!r} is not a directory")
    return d


def load(directory: str | os.PathLike[str], *, verify: bool = False) -> Dataset:
    """Read a finished dataset directory (module docstring).

    Parameters
    ----------
    directory : str or path-like
    verify : bool
        Check every shard's SHA-256 against the manifest (reads every byte once).

    Raises
    ------
    DatasetError
        Not a dataset, an unfinished one (resume it with the same ``gearmon dataset generate``),
        a missing or damaged shard.
    """
    d = _dataset_dir(directory)
    if not (d / MANIFEST_FILE).is_file():
        if (d / DATASET_FILE).is_file():
            how = "generate"
            with contextlib.suppress(DatasetError, AttributeError):
                ident = read_json(d / DATASET_FILE, "dataset description").get("identity") or {}
                how = "import" if str(ident.get("recipe", "")).startswith("import:") else how
            raise DatasetError(
                f"dataset {str(d)!r} is not finished (no manifest.json): run the same "
                f"gearmon dataset {how} command again to complete it"
            )
        raise DatasetError(f"{str(d)!r} is not a gearmon dataset (no manifest.json)")
    manifest = read_json(d / MANIFEST_FILE, "manifest")
    try:
        fmt = manifest["format"]
        shards = manifest["shards"]
        sig = manifest["signal"]
        files = [d / SHARDS / s["file"] for s in shards]
        rows = [int(s["records"]) for s in shards]
        n_samples, dtype = int(sig["samples"]), str(manifest["dtype"])
    except (KeyError, TypeError, ValueError) as exc:
        raise DatasetError(f"{str(d / MANIFEST_FILE)!r}: damaged manifest ({exc})") from None
    for f, s in zip(files, shards, strict=True):
        if not f.is_file():
            raise DatasetError(f"dataset {str(d)!r}: shard {s['file']} is missing")
        if verify and sha256_of(f) != s["sha256"]:
            raise DatasetError(f"dataset {str(d)!r}: shard {s['file']} does not match its checksum")
    try:
        meta = pq.read_table(d / METADATA_FILE).to_pandas()
    except Exception as exc:
        raise DatasetError(f"{str(d / METADATA_FILE)!r}: cannot read: {exc}") from None
    if len(meta) != sum(rows):
        raise DatasetError(
            f"dataset {str(d)!r}: metadata has {len(meta)} rows, the shards {sum(rows)} records"
        )
    return Dataset(d, manifest, meta, ShardedSignals(files, rows, n_samples, dtype, fmt))


def info(directory: str | os.PathLike[str]) -> dict[str, Any]:
    """What a dataset directory holds, finished or not: recipe, records, shards, counts."""
    d = _dataset_dir(directory)
    if (d / MANIFEST_FILE).is_file():
        m = read_json(d / MANIFEST_FILE, "manifest")
        size = sum(
            (d / SHARDS / s["file"]).stat().st_size
            for s in m.get("shards", [])
            if (d / SHARDS / s["file"]).is_file()
        )
        return {"finished": True, "directory": str(d), **m, "bytes": size}
    if not (d / DATASET_FILE).is_file():
        raise DatasetError(f"{str(d)!r} is not a gearmon dataset (no dataset.json)")
    ident = read_json(d / DATASET_FILE, "dataset description")
    fmt = ident.get("format", "npy")
    done = sorted((d / SHARDS).glob(f"shard-*.{fmt}")) if (d / SHARDS).is_dir() else []
    return {"finished": False, "directory": str(d), **ident, "shards_written": len(done)}
