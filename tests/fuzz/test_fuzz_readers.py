"""Fuzz the readers: every table reader, the signal reader and its streams, the record and
baseline readers, with generated hostile files.

Property: a reader returns what it promises (float64 columns of one length, finite values; a
signal with a finite positive rate) or raises one of the package's own errors. Any other
exception, and any warning that is not a :class:`~gearmon.errors.GearmonWarning` (a numpy or
pandas warning would reach the user's terminal), fails the test.
"""

from __future__ import annotations

import itertools
import math

import numpy as np
import pytest
from hostile import FUZZ, csv_text, junk_bytes, mat_bytes, npy_bytes, parquet_bytes, strict
from hypothesis import given
from hypothesis import strategies as st

from gearmon.core import formats
from gearmon.diagnostics import io
from gearmon.diagnostics.relative import read_baseline_table

_COUNTER = itertools.count()
# a file left open (a reader not closed on an error) is reported when collected: make it fail
pytestmark = [
    pytest.mark.slow,  # 200 examples each in make test (GEARMON_FUZZ_EXAMPLES); make fuzz: 5000
    pytest.mark.filterwarnings("error::ResourceWarning"),
    pytest.mark.filterwarnings("error::pytest.PytestUnraisableExceptionWarning"),
]


@pytest.fixture(scope="module")
def folder(tmp_path_factory):
    return tmp_path_factory.mktemp("fuzz_readers")


def _file(folder, suffix: str, data: bytes):
    path = folder / f"f{next(_COUNTER)}{suffix}"
    path.write_bytes(data)
    return path


FILES = st.one_of(
    st.tuples(st.sampled_from([".csv", ".txt", ".dat"]), csv_text()),
    st.tuples(st.just(".npy"), npy_bytes()),
    st.tuples(st.sampled_from([".parquet", ".pq"]), parquet_bytes()),
    st.tuples(st.just(".mat"), mat_bytes()),
    st.tuples(st.sampled_from([".csv", ".npy", ".parquet", ".mat"]), junk_bytes()),
)
COLUMNS = st.one_of(
    st.none(), st.integers(-2, 5), st.sampled_from(["acc", "x", "0", "1", "time_s", "nope"])
)
TIME_COLUMNS = st.one_of(
    st.none(), st.integers(-1, 3), st.sampled_from(["time_s", "time", "none", "acc"])
)
RATES = st.one_of(
    st.none(), st.sampled_from([1000.0, 20000.0, 1e-300, 1e308, -5.0, 0.0, math.nan, math.inf])
)


@FUZZ
@given(file=FILES)
def test_read_columns(folder, file):
    path = _file(folder, *file)
    cols = strict(lambda: formats.read_columns(path))
    if cols is not None:
        assert cols and len({v.size for v in cols.values()}) == 1
        for v in cols.values():
            assert v.dtype == np.float64 and np.all(np.isfinite(v))
    kept = strict(lambda: formats.read_columns(path, allow_missing=True))
    if kept is not None:
        assert all(v.dtype == np.float64 for v in kept.values())


@FUZZ
@given(file=FILES, fs=RATES, column=COLUMNS, time_column=TIME_COLUMNS)
def test_read_signal(folder, file, fs, column, time_column):
    path = _file(folder, *file)
    sig = strict(lambda: io.read_signal(path, fs=fs, column=column, time_column=time_column))
    if sig is not None:
        assert sig.x.dtype == np.float64 and sig.x.ndim == 1 and sig.x.size >= 1
        assert np.all(np.isfinite(sig.x))
        assert math.isfinite(sig.fs) and sig.fs > 0


@FUZZ
@given(
    file=FILES,
    fs=RATES,
    column=COLUMNS,
    window_s=st.sampled_from([0.001, 0.01, 1.0, 1e-9, 1e9]),
    overlap=st.sampled_from([0.0, 0.5, 0.99, 1.0, -0.1]),
)
def test_streamed_windows(folder, file, fs, column, window_s, overlap):
    path = _file(folder, *file)

    def stream():
        s = io.open_signal(path, fs=fs, column=column)
        n = sum(b.size for b in s.blocks())
        wins = list(io.stream_windows(io.open_signal(path, fs=fs, column=column),
                                      window_s=window_s, overlap=overlap))  # fmt: skip
        return n, wins

    out = strict(stream)
    if out is not None:
        n, wins = out
        assert n >= 1
        for w in wins:
            assert np.all(np.isfinite(w.x)) and w.x.size >= 1


@FUZZ
@given(file=FILES, as_json=st.booleans(), text=st.text(max_size=80))
def test_baseline_tables(folder, file, as_json, text):
    path = _file(folder, ".json", text.encode()) if as_json else _file(folder, *file)
    table = strict(lambda: read_baseline_table(path))
    if table is not None:
        assert table and all(math.isfinite(v) for v in table.values())


@FUZZ
@given(
    data=st.one_of(csv_text(), junk_bytes()),
    sidecar=st.one_of(st.text(max_size=200), st.binary(max_size=60)),
)
def test_records_and_sidecars(folder, data, sidecar):
    from gearmon.core.records import read_record

    path = _file(folder, ".csv", data)
    side = path.with_suffix(".json")
    side.write_bytes(sidecar.encode() if isinstance(sidecar, str) else sidecar)
    out = strict(lambda: read_record(path))
    if out is not None:
        cols, meta = out
        assert isinstance(meta, dict) and cols


@FUZZ
@given(
    data=st.one_of(csv_text(), junk_bytes()),
    required=st.sampled_from([(), ("file",), ("file", "speed_rpm"), ("0",)]),
)
def test_text_tables(folder, data, required):
    path = _file(folder, ".csv", data)
    rows = strict(lambda: formats.read_text_table(path, required=required))
    if rows is not None:
        assert rows and all(set(r) == set(rows[0]) for r in rows)
        assert all(c in rows[0] for c in required)
        assert all(isinstance(v, str) for r in rows for v in r.values())
