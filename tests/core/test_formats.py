"""The table-file reader (gearmon.core.formats): CSV layouts, .npy, Parquet, blocks, error messages."""

from __future__ import annotations

import numpy as np
import pytest
from csv_text import write_csv
from numpy.testing import assert_allclose, assert_array_equal

from gearmon.core import formats
from gearmon.core.formats import Layout, read_blocks, read_columns
from gearmon.errors import SignalError

FS = 1000.0


@pytest.fixture
def x():
    return np.random.default_rng(0).standard_normal(257)


@pytest.mark.parametrize("sep", [",", ";", "\t"])
@pytest.mark.parametrize("header", [True, False])
def test_csv_layouts_round_trip(tmp_path, x, sep, header):
    f = write_csv(tmp_path / "s.csv", x, fs=FS, sep=sep, header=header, time=header)
    lay = Layout(f)
    # a single headerless column has no separator to detect: the default ',' stands
    assert (lay.kind, lay.header, lay.decimal) == ("csv", header, ".")
    assert lay.delimiter == (sep if header else ",")
    cols = read_columns(f)
    assert list(cols) == (["time_s", "acc"] if header else ["0"])
    assert_array_equal(cols["acc" if header else "0"], x)  # repr() round-trips float64 exactly
    if header:
        assert_allclose(cols["time_s"], np.arange(x.size) / FS, rtol=1e-15)


def test_semicolon_decimal_comma(tmp_path, x):
    f = write_csv(tmp_path / "s.csv", x, fs=FS, sep=";", decimal=",")
    assert Layout(f).decimal == ","
    assert_allclose(read_columns(f)["acc"], x, rtol=1e-15)


def test_npy_and_parquet(tmp_path, x):
    np.save(tmp_path / "a.npy", x)
    cols = read_columns(tmp_path / "a.npy")
    assert list(cols) == ["0"]
    assert_array_equal(cols["0"], x)
    t = np.arange(x.size) / FS
    np.save(tmp_path / "b.npy", np.column_stack([t, x]))
    cols = read_columns(tmp_path / "b.npy")
    assert list(cols) == ["0", "1"]
    assert_array_equal(cols["1"], x)
    pa = pytest.importorskip("pyarrow")  # a declared dependency; always present
    import pyarrow.parquet as pq

    pq.write_table(pa.table({"time_s": t, "acc": x}), tmp_path / "c.parquet")
    cols = read_columns(tmp_path / "c.parquet")
    assert list(cols) == ["time_s", "acc"]
    assert_array_equal(cols["acc"], x)


def test_blocks_cover_the_file(tmp_path, monkeypatch):
    monkeypatch.setattr(formats, "BLOCK_ROWS", 100)
    x = np.arange(1234.0)
    np.save(tmp_path / "a.npy", x)
    blocks = list(read_blocks(Layout(tmp_path / "a.npy"), ["0"]))
    assert len(blocks) == 13
    assert_array_equal(np.concatenate([b[0][0] for b in blocks]), x)
    assert all(b[0][1] is None for b in blocks)  # no missing values


def test_small_csv_blocks_read_the_same_columns(tmp_path, monkeypatch, x):
    f = write_csv(tmp_path / "s.csv", np.tile(x, 20), fs=FS)
    whole = read_columns(f)
    monkeypatch.setattr(formats, "BLOCK_BYTES", 1 << 10)
    assert len(list(read_blocks(Layout(f), ["acc"]))) > 1
    small = read_columns(f)
    for k in whole:
        assert_array_equal(small[k], whole[k])


@pytest.mark.parametrize(
    ("text", "message"),
    [
        ("", r"file is empty$"),
        ("time_s,acc\n", r"file has a header but no data rows$"),
        (
            "time_s,acc\n0,1\n0.1,abc\n",
            r"non-numeric value 'abc' at row 1 \(line 3\), column 'acc'$",
        ),
        ("acc\n1\n\n3\n", r"missing value at row 1 \(line 3\), column 'acc'$"),
        ("acc\n1\n2\nnan\n", r"nan \(NaN or inf\) at row 2 \(line 4\), column 'acc'$"),
        ("acc\n1\ninf\n", r"inf \(NaN or inf\) at row 1 \(line 3\), column 'acc'$"),
        ("a,b\n1,2\n3\n", r"missing value at row 1 \(line 3\), column 'b'$"),
        ("a,b\n1,2\n3,4,5\n", r"line 3 has 3 fields where 2 were expected \(separator ','\)$"),
    ],
)
def test_bad_csv(tmp_path, text, message):
    f = tmp_path / "bad.csv"
    f.write_text(text)
    with pytest.raises(SignalError, match=message):
        read_columns(f)


def test_bad_npy_and_parquet_and_missing_file(tmp_path):
    with pytest.raises(SignalError, match=r"none\.csv: no such file$"):
        read_columns(tmp_path / "none.csv")
    np.save(tmp_path / "s.npy", np.array(["a", "b"]))
    with pytest.raises(SignalError, match="numeric array"):
        read_columns(tmp_path / "s.npy")
    np.save(tmp_path / "n.npy", np.array([1.0, np.nan]))
    with pytest.raises(SignalError, match=r"nan \(NaN or inf\) at row 1, column '0'$"):
        read_columns(tmp_path / "n.npy")
    pa = pytest.importorskip("pyarrow")
    import pyarrow.parquet as pq

    pq.write_table(pa.table({"acc": [1.0, None, 3.0]}), tmp_path / "null.parquet")
    with pytest.raises(SignalError, match=r"missing value at row 1, column 'acc'$"):
        read_columns(tmp_path / "null.parquet")
    pq.write_table(pa.table({"acc": [1.0], "tag": ["x"]}), tmp_path / "str.parquet")
    with pytest.raises(SignalError, match=r"column 'tag' has type string, not a number$"):
        read_columns(tmp_path / "str.parquet")


def test_columns_resolve_by_name_or_index(tmp_path):
    f = tmp_path / "m.csv"
    f.write_text("time,a,b\n0,1,10\n")
    lay = Layout(f)
    assert [lay.resolve(c, "column") for c in ("b", 2, "2", " 1")] == ["b", "b", "b", "a"]
    with pytest.raises(SignalError, match=r"unknown column 'c'; available columns .*'a', 'b'$"):
        lay.resolve("c", "column")


# ---------------------------------------------------------------- hostile files
@pytest.mark.parametrize(
    ("data", "message"),
    [
        (b"\x00\x01\x02binary\xff" * 20, r"a binary file \(NUL bytes\), not CSV text$"),
        ("time_s,acc\n0,1\n".encode("utf-16"), r"UTF-16"),
        (b"time_s,acc\n0,1\n0.1,\xe9\n", r"not UTF-8"),
        (b"a,a\n1,2\n", r"duplicate column names in the header: 'a'; give every column its own name$"),
        (b"a,,b\n1,2,3\n", r"the header has an empty column name \(column 1\); name every column$"),
        (b"time_s,acc\n0.0,0.0,0.0\n", r"line 2 has 3 fields where 2 were expected \(separator ','\)$"),
        (b"\xef\xbb\xbf", r"file is empty$"),
    ],
)  # fmt: skip
def test_hostile_csv_files(tmp_path, data, message):
    f = tmp_path / "h.csv"
    f.write_bytes(data)
    with pytest.raises(SignalError, match=message):
        read_columns(f)


def test_what_is_not_a_file(tmp_path):
    import os

    with pytest.raises(SignalError, match=r"is a directory, not a signal file$"):
        read_columns(tmp_path)
    os.mkfifo(tmp_path / "q.csv")  # opening it would block: refused before
    with pytest.raises(SignalError, match=r"not a regular file \(a FIFO, device or socket\)$"):
        read_columns(tmp_path / "q.csv")
    with pytest.raises(SignalError, match="contains a NUL character"):
        read_columns(tmp_path / "a\x00.csv")
    with pytest.raises(SignalError, match="File name too long"):
        read_columns(tmp_path / ("a" * 300 + ".csv"))
    (tmp_path / "t.npy").write_bytes(
        b"\x93NUMPY\x01\x00v\x00\x84'descr': '<f8', }" + b" " * 60 + b"\n"
    )
    with pytest.raises(SignalError, match=r"cannot read as \.npy"):
        read_columns(tmp_path / "t.npy")


def test_indicator_tables_keep_their_nan_cells(tmp_path):
    f = tmp_path / "t.csv"
    f.write_text("start_s,kurtosis\n0,3.1\n1,nan\n2,\n3,NaN\n")
    with pytest.raises(SignalError, match=r"nan \(NaN or inf\) at row 1 \(line 3\)"):
        read_columns(f)
    cols = read_columns(f, allow_missing=True)
    assert np.isnan(cols["kurtosis"][1:]).all() and cols["kurtosis"][0] == 3.1


# ---------------------------------------------------------------- MATLAB .mat
def test_mat_vectors_matrices_and_scalars(tmp_path):
    import scipy.io

    from gearmon.core.formats import Layout, read_columns

    p = tmp_path / "r.mat"
    de = np.arange(10.0)
    scipy.io.savemat(
        p,
        {"X001_DE_time": de[:, None], "M": np.vstack([de, 2 * de]), "X001RPM": 1797.0, "t": "x"},
    )
    lay = Layout(p)
    assert lay.kind == "mat"
    assert lay.columns == ("X001_DE_time", "M[0]", "M[1]")
    assert lay.scalars == {"X001RPM": 1797.0}
    cols = read_columns(p)
    np.testing.assert_array_equal(cols["X001_DE_time"], de)
    np.testing.assert_array_equal(cols["M[1]"], 2 * de)


def test_mat_refusals_name_the_file(tmp_path):
    import scipy.io

    from gearmon.core.formats import Layout, read_columns

    p = tmp_path / "s.mat"
    scipy.io.savemat(p, {"rpm": 1797.0, "name": "rig"})
    with pytest.raises(SignalError, match=r"s.mat: no numeric vector .*scalars: rpm"):
        Layout(p)
    h5 = tmp_path / "v73.mat"
    h5.write_bytes(b"MATLAB 7.3 MAT-file".ljust(512, b" ") + b"\x89HDF\r\n\x1a\n" + bytes(64))
    with pytest.raises(SignalError, match=r"v7.3 .HDF5.*save it with -v7"):
        Layout(h5)
    junk = tmp_path / "junk.mat"
    junk.write_bytes(b"MATLAB 5.0 MAT-file" + bytes(200))
    with pytest.raises(SignalError, match=r"junk.mat: cannot read as a MATLAB .mat file"):
        Layout(junk)
    two = tmp_path / "two.mat"
    scipy.io.savemat(two, {"a": np.arange(5.0), "b": np.arange(7.0)})
    with pytest.raises(SignalError, match="differ in length"):
        read_columns(two)


def test_mat_signal_through_read_signal(tmp_path):
    import scipy.io

    from gearmon.diagnostics.io import read_signal

    p = tmp_path / "r.mat"
    x = np.sin(np.arange(1200) / 10.0)
    scipy.io.savemat(p, {"X1_DE_time": x[:, None], "X1_FE_time": -x[:, None], "X1RPM": 1.0})
    with pytest.raises(SignalError, match=r"2 signal columns .*--column"):
        read_signal(p, fs=12000.0)
    with pytest.raises(SignalError, match="sampling rate"):
        read_signal(p, column="X1_DE_time")
    sig = read_signal(p, fs=12000.0, column="X1_FE_time")
    np.testing.assert_array_equal(sig.x, -x)
