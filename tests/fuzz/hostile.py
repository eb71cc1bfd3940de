"""Hypothesis strategies for hostile input: table files, scenario tables, command lines.

Each strategy mixes the valid with the broken: most examples should get past the first check
and fail (or pass) deeper, where the escapes hide. Shared by the fuzz tests of this folder.

The number of examples per test is :data:`EXAMPLES`: 200 by default (``make test``), more with
``GEARMON_FUZZ_EXAMPLES`` (``make fuzz`` sets 5000). Examples are derandomised (the same ones
on every run, so CI cannot flake) unless ``GEARMON_FUZZ_SEED`` asks for a fresh draw.
"""

from __future__ import annotations

import io
import math
import os
import warnings

import numpy as np
from hypothesis import HealthCheck, settings
from hypothesis import strategies as st

from gearmon.errors import GearmonError, GearmonWarning

#: examples per fuzz test
EXAMPLES = int(os.environ.get("GEARMON_FUZZ_EXAMPLES", "200"))

FUZZ = settings(
    max_examples=EXAMPLES,
    deadline=None,
    derandomize="GEARMON_FUZZ_SEED" not in os.environ,
    database=None,
    suppress_health_check=[HealthCheck.too_slow, HealthCheck.function_scoped_fixture,
                           HealthCheck.filter_too_much, HealthCheck.data_too_large],
)  # fmt: skip

# ---------------------------------------------------------------- words and numbers
NAMES = st.sampled_from(
    ["time_s", "time", "time_ms", "time_us", "acc", "x", "0", "1", "", " ", "rms", "kurtosis",
     "pinion_y_acceleration_m_s2", "tachometer_v", "naïve", "a,b", '"q"', "time_s ", "\t", "é"]
) | st.text(max_size=8)  # fmt: skip

FLOATS = st.one_of(
    st.floats(allow_nan=True, allow_infinity=True),
    st.floats(-1e3, 1e3),
    st.sampled_from([0.0, -0.0, 1e-300, 1e300, 1e308, -1e308, 5e-324, 1.0, 20000.0]),
)


def number_text() -> st.SearchStrategy[str]:
    """A cell: numbers in many spellings, and what is not a number."""
    return st.one_of(
        FLOATS.map(repr),
        st.integers(-(10**30), 10**30).map(str),
        st.sampled_from(["", " ", "nan", "NaN", "inf", "-inf", "1e999", "0x10", "1,5", "1.5.5",
                         "--1", "+1", "1_000", "١٢", "∞", "null", "True", '"1"', "1e", ".", "-"]),
        st.text(max_size=6),
    )  # fmt: skip


@st.composite
def csv_text(draw) -> bytes:
    """CSV-ish bytes: a header or none, a separator, ragged rows, odd encodings and bytes."""
    sep = draw(st.sampled_from([",", ";", "\t", " ", "|"]))
    ncol = draw(st.integers(1, 4))
    lines = []
    if draw(st.booleans()):
        lines.append(sep.join(draw(st.lists(NAMES, min_size=ncol, max_size=ncol))))
    nrow = draw(st.integers(0, 40))
    regular = draw(st.booleans())
    for _ in range(nrow):
        n = ncol if regular else draw(st.integers(0, ncol + 2))
        if regular and draw(st.integers(0, 9)) == 0:
            cells = [draw(number_text()) for _ in range(n)]
        else:
            cells = [repr(draw(st.floats(-1e3, 1e3))) for _ in range(n)]
        lines.append(sep.join(cells))
    text = draw(st.sampled_from(["\n", "\r\n", "\r"])).join(lines)
    encoding = draw(st.sampled_from(["utf-8", "utf-8", "utf-8-sig", "utf-16", "latin-1"]))
    data = text.encode(encoding, errors="replace")
    tail = draw(st.sampled_from([b"", b"\n", b"\x00", b"\xff\xfe", b"\n\n\n"]))
    return data + tail


@st.composite
def npy_bytes(draw) -> bytes:
    """``.npy`` files of any dtype and shape, sometimes truncated or corrupted."""
    dtype = draw(st.sampled_from(["<f8", "<f4", "<i8", "<i2", "|b1", "<c16", "<U3", "|S2",
                                  "<M8[s]", ">f8", "|O"]))  # fmt: skip
    shape = draw(st.sampled_from([(), (0,), (7,), (5, 2), (3, 0), (2, 2, 2), (1, 5), (40,)]))
    size = int(np.prod(shape)) if shape else 1
    values = draw(st.lists(FLOATS, min_size=size, max_size=size))
    with np.errstate(all="ignore"):
        raw = np.array(values if values else [], dtype=float).reshape(shape)
        if dtype == "|O":
            arr = np.array([object()] * size, dtype=object).reshape(shape) if size else raw
        elif dtype in ("<U3", "|S2"):
            arr = raw.astype(str).astype(dtype)
        elif dtype.startswith("<i") or dtype == "|b1" or dtype.startswith("<M8"):
            arr = np.nan_to_num(raw, nan=0.0, posinf=0.0, neginf=0.0).clip(-1e4, 1e4).astype(dtype)
        else:
            arr = raw.astype(dtype)
    buf = io.BytesIO()
    np.save(buf, arr, allow_pickle=True)
    data = buf.getvalue()
    cut = draw(st.sampled_from(["whole", "whole", "truncate", "flip"]))
    if cut == "truncate":
        data = data[: draw(st.integers(0, len(data)))]
    elif cut == "flip" and data:
        i = draw(st.integers(0, len(data) - 1))
        data = data[:i] + bytes([data[i] ^ 0xFF]) + data[i + 1 :]
    return data


@st.composite
def parquet_bytes(draw) -> bytes:
    """Parquet files with odd column types, names and nulls; sometimes truncated."""
    import pyarrow as pa
    import pyarrow.parquet as pq

    n = draw(st.integers(0, 30))
    ncol = draw(st.integers(0, 3))
    cols = {}
    for j in range(ncol):
        kind = draw(st.sampled_from(["float", "float", "int", "str", "null", "bool", "list"]))
        name = draw(NAMES) or f"c{j}"
        if kind == "float":
            cols[name] = pa.array(draw(st.lists(st.one_of(FLOATS, st.none()), min_size=n, max_size=n)),
                                  type=pa.float64())  # fmt: skip
        elif kind == "int":
            cols[name] = pa.array(draw(st.lists(st.integers(-100, 100), min_size=n, max_size=n)))
        elif kind == "str":
            cols[name] = pa.array(draw(st.lists(st.text(max_size=3), min_size=n, max_size=n)))
        elif kind == "bool":
            cols[name] = pa.array(draw(st.lists(st.booleans(), min_size=n, max_size=n)))
        elif kind == "list":
            cols[name] = pa.array([[1.0, 2.0]] * n)
        else:
            cols[name] = pa.nulls(n)
    try:
        table = pa.table(cols) if cols else pa.table({})
    except (pa.ArrowInvalid, ValueError):  # duplicate names the constructor itself refuses
        table = pa.table({"x": pa.array([1.0] * n)})
    buf = io.BytesIO()
    pq.write_table(table, buf)
    data = buf.getvalue()
    if draw(st.integers(0, 3)) == 0:
        data = data[: draw(st.integers(0, len(data)))]
    return data


@st.composite
def mat_bytes(draw) -> bytes:
    """MATLAB v4/v5 files of odd variables (vectors, matrices, scalars, text, cells, complex,
    empty); sometimes truncated or with a v7.3 (HDF5) signature."""
    import scipy.io

    variables = {}
    for j in range(draw(st.integers(0, 4))):
        kind = draw(st.sampled_from(["vector", "vector", "matrix", "scalar", "text", "complex",
                                     "empty", "int", "cell"]))  # fmt: skip
        n = draw(st.integers(1, 30))
        name = f"{draw(st.sampled_from(['X', 'DE', 'a', 'RPM']))}{j}"
        values = np.array(draw(st.lists(FLOATS, min_size=n, max_size=n)))
        if kind == "vector":
            variables[name] = values[:, None] if draw(st.booleans()) else values[None, :]
        elif kind == "matrix":
            variables[name] = np.vstack([values, values[::-1]])
        elif kind == "scalar":
            variables[name] = float(values[0])
        elif kind == "text":
            variables[name] = draw(st.text(max_size=5))
        elif kind == "complex":
            variables[name] = values + 1j
        elif kind == "int":
            variables[name] = np.arange(n, dtype=np.int16)
        elif kind == "cell":
            variables[name] = np.array([values, "x"], dtype=object)
        else:
            variables[name] = np.zeros((0, 1))
    buf = io.BytesIO()
    scipy.io.savemat(
        buf,
        variables,
        format=draw(st.sampled_from(["5", "4"]))
        if all(isinstance(v, np.ndarray) and v.dtype.kind == "f" for v in variables.values())
        else "5",
    )
    data = buf.getvalue()
    cut = draw(st.integers(0, 4))
    if cut == 0:
        data = data[: draw(st.integers(0, len(data)))]
    elif cut == 1:
        data = data[:512].ljust(512, b" ") + b"\x89HDF\r\n\x1a\n" + data[520:]
    return data


def junk_bytes() -> st.SearchStrategy[bytes]:
    """What is not a table at all: binary garbage, empty, a lone BOM, UTF-16 text."""
    return st.one_of(
        st.binary(max_size=200),
        st.sampled_from([b"", b"\xef\xbb\xbf", "t,x\n0,1\n".encode("utf-16"), b"\x00" * 64,
                         b"PAR1", b"\x93NUMPY", b"\x93NUMPY\x01\x00\x10\x00{'descr': '<f8'"]),
    )  # fmt: skip


# ---------------------------------------------------------------- scenario tables
def toml_value() -> st.SearchStrategy:
    """A value as TOML gives it: numbers, words, flags, lists and tables, some absurd."""
    scalar = st.one_of(
        st.integers(-(10**6), 10**6),
        st.sampled_from([0, 1, 2, 5, 36, 90, -1, 10**20]),
        FLOATS.filter(lambda v: not math.isnan(v)) | st.just(float("nan")),
        st.booleans(),
        st.sampled_from(["pinion", "gear", "A", "B", "none", "iso6336", "cosine", "step",
                         "outer", "inner", "element", "mayes_davies", "acceleration", "x"]),
        st.text(max_size=5),
    )  # fmt: skip
    return st.recursive(
        scalar,
        lambda inner: (
            st.lists(inner, max_size=3) | st.dictionaries(st.text(max_size=5), inner, max_size=2)
        ),
        max_leaves=6,
    )


def strict(call):
    """Run ``call``; the package's errors are an answer (``None``), anything else escapes, and
    every warning but the package's own is an error."""
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        warnings.simplefilter("ignore", GearmonWarning)
        try:
            return call()
        except GearmonError:
            return None
