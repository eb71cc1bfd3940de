"""Numeric table files, CSV, NumPy ``.npy``, Parquet and MATLAB ``.mat``: their layout and their
columns in blocks.

The one reader of these formats: :mod:`gearmon.diagnostics.io` builds signals (whole or
streamed) on :func:`read_blocks`, and :meth:`gearmon.simulator.simulation.record.Record.load` reads a
record's channels with :func:`read_columns`.

Layout (:class:`Layout`): the format comes from the suffix (``.npy``; ``.parquet`` or ``.pq``;
``.mat``; anything else is CSV). A CSV may have a header row or not (a first row that is not all numbers
is the header; without one the columns are named ``"0"``, ``"1"``, ...), and use ``,``, ``;`` or
a tab as the separator; with ``;`` a decimal comma (``0,25``) is recognised. A ``.npy`` file holds
a 1-D or 2-D numeric array (columns ``"0"``, ``"1"``, ...); a Parquet file names its columns. A
MATLAB v4-v7 ``.mat`` file (read with :func:`scipy.io.loadmat`; v7.3, which is HDF5, is refused
with a message) has one column per numeric vector variable, named as the variable
(``X097_DE_time``), and ``name[j]`` per column of a matrix; its 1 x 1 numeric variables
(``X097RPM``) are in ``Layout.scalars``; text, cells and structs are ignored.

Blocks: :func:`read_blocks` yields the requested columns as float64 arrays in blocks of about
:data:`BLOCK_BYTES` of CSV text or :data:`BLOCK_ROWS` rows, so memory stays bounded whatever the
file size. CSV text is parsed by pandas' C reader in chunks; a conversion error is explained by
re-scanning the file as text, so the message names the row, the line and the column.
:func:`check_values` raises for a missing or non-finite value with the same precision. Every
problem is a :class:`gearmon.errors.SignalError` whose message names the file.
"""

from __future__ import annotations

import math
import os
import re
import stat
import warnings
from collections.abc import Iterator, Sequence
from pathlib import Path

import numpy as np

from gearmon.core.files import path_status
from gearmon.errors import SignalError

__all__ = [
    "BLOCK_BYTES",
    "BLOCK_ROWS",
    "SUFFIX_KINDS",
    "TEXT_TABLE_BYTES",
    "Layout",
    "check_values",
    "is_number",
    "read_blocks",
    "read_columns",
    "read_text_table",
]

#: bytes of CSV text (about) per parsed block
BLOCK_BYTES = 8 << 20
#: rows per block for .npy and Parquet
BLOCK_ROWS = 1 << 20

#: file suffix -> format (any other suffix is CSV)
SUFFIX_KINDS = {".npy": "npy", ".parquet": "parquet", ".pq": "parquet", ".mat": "mat"}
#: the first bytes of a MATLAB v7.3 file's HDF5 superblock (after its 512-byte user block)
_HDF5_SIGNATURE = b"\x89HDF\r\n\x1a\n"

#: one column of a block: float64 values and the mask of missing values (None when none is)
Column = tuple[np.ndarray, np.ndarray | None]


def is_number(text: str, decimal: str = ".") -> bool:
    """Whether ``text`` (quotes and spaces stripped) reads as a number with this decimal mark.

    Examples
    --------
    >>> is_number(" 0,25", ","), is_number("0,25"), is_number("acc")
    (True, False, False)
    """
    t = text.strip().strip('"').strip("'")
    if decimal == ",":
        t = t.replace(",", ".")
    try:
        float(t)
    except ValueError:
        return False
    return True


def _head_text(path: Path, nbytes: int = 65536) -> str:
    """The first ``nbytes`` of a CSV as text; binary, UTF-16 and non-UTF-8 bytes refused."""
    try:
        with open(path, "rb") as fh:
            raw = fh.read(nbytes)
    except OSError as exc:
        raise SignalError(f"{path}: cannot read: {exc.strerror}") from None
    if raw[:2] in (b"\xff\xfe", b"\xfe\xff") or raw[:4] in (
        b"\xff\xfe\x00\x00",
        b"\x00\x00\xfe\xff",
    ):
        raise SignalError(f"{path}: UTF-16 or UTF-32 text; save the CSV as UTF-8")
    if b"\x00" in raw:
        raise SignalError(f"{path}: a binary file (NUL bytes), not CSV text")
    try:
        return raw.decode("utf-8-sig")
    except UnicodeDecodeError as exc:
        if exc.start >= len(raw) - 3 and len(raw) == nbytes:  # a character cut by the read
            return raw[: exc.start].decode("utf-8-sig")
        raise SignalError(
            f"{path}: not UTF-8 text (byte {exc.start}: {raw[exc.start : exc.start + 1]!r}); "
            "save the CSV as UTF-8"
        ) from None


class Layout:
    """How a table file is laid out: format, columns, header, separator, decimal mark.

    Attributes
    ----------
    path : pathlib.Path
    kind : {"csv", "npy", "parquet", "mat"}
    columns : tuple of str
        Column names in file order.
    header : bool
        Whether a CSV has a header row.
    delimiter, decimal : str
        CSV separator and decimal mark.
    """

    def __init__(self, path: str | os.PathLike[str]) -> None:
        self.path = Path(path)
        st = path_status(self.path, error=SignalError, what="signal file")
        if st is None:
            raise SignalError(f"{self.path}: no such file")
        if stat.S_ISDIR(st.st_mode):
            raise SignalError(f"{self.path}: is a directory, not a signal file")
        if not stat.S_ISREG(st.st_mode):
            raise SignalError(f"{self.path}: not a regular file (a FIFO, device or socket)")
        if not os.access(self.path, os.R_OK):
            raise SignalError(f"{self.path}: cannot read: permission denied")
        suffix = self.path.suffix.lower()
        self.kind = SUFFIX_KINDS.get(suffix, "csv")
        self.header = False
        self.delimiter = ","
        self.decimal = "."
        self.columns: tuple[str, ...] = ()
        getattr(self, f"_inspect_{self.kind}")()

    def where(self, row: int) -> str:
        """'row r (line l)' for a data row of a CSV, 'row r' otherwise."""
        if self.kind == "csv":
            return f"row {row} (line {row + 1 + int(self.header)})"
        return f"row {row}"

    def _inspect_csv(self) -> None:
        text = _head_text(self.path)
        lines = [ln for ln in text.splitlines()]
        first = next((ln for ln in lines if ln.strip()), None)
        if first is None:
            raise SignalError(f"{self.path}: file is empty")
        if ";" in first:
            self.delimiter = ";"
        elif "," not in first and "\t" in first:
            self.delimiter = "\t"
        fields = [f.strip().strip('"').strip("'") for f in first.split(self.delimiter)]
        data_line = first
        self.header = not all(is_number(f, ",") for f in fields)
        if self.header:
            rest = [ln for ln in lines[lines.index(first) + 1 :] if ln.strip()]
            if not rest:
                raise SignalError(f"{self.path}: file has a header but no data rows")
            data_line = rest[0]
            seen: dict[str, int] = {}
            for f in fields:
                seen[f] = seen.get(f, 0) + 1
            dupes = [f for f, k in seen.items() if k > 1]
            if dupes:
                raise SignalError(
                    f"{self.path}: duplicate column names in the header: "
                    f"{', '.join(repr(d) for d in dupes)}; give every column its own name"
                )
            if any(f == "" for f in fields):
                raise SignalError(
                    f"{self.path}: the header has an empty column name (column "
                    f"{fields.index('')}); name every column"
                )
            self.columns = tuple(fields)
            n_data = len(data_line.split(self.delimiter))
            if n_data > len(fields):  # pandas would drop the extra fields of this first row
                raise SignalError(
                    f"{self.path}: line {lines.index(data_line) + 1} has {n_data} fields where "
                    f"{len(fields)} were expected (separator {self.delimiter!r})"
                )
        else:
            self.columns = tuple(str(i) for i in range(len(fields)))
        if self.delimiter == ";" and re.search(r"(^|;)\s*-?\d*,\d", data_line):
            self.decimal = ","

    def _inspect_npy(self) -> None:
        try:
            arr = np.load(self.path, mmap_mode="r", allow_pickle=False)
        except Exception as exc:  # a corrupted header fails however numpy's parser fails
            raise SignalError(f"{self.path}: cannot read as .npy: {exc}") from None
        if arr.ndim not in (1, 2) or arr.dtype.kind not in "iuf":
            raise SignalError(
                f"{self.path}: .npy must hold a 1-D or 2-D numeric array, "
                f"got shape {arr.shape} dtype {arr.dtype}"
            )
        if arr.size == 0:
            raise SignalError(f"{self.path}: file is empty")
        self.array = arr
        self.columns = tuple(str(i) for i in range(1 if arr.ndim == 1 else arr.shape[1]))

    def _inspect_mat(self) -> None:
        import scipy.io

        with open(self.path, "rb") as fh:
            head = fh.read(520)
        if head[512:520] == _HDF5_SIGNATURE or head[:8] == _HDF5_SIGNATURE:
            raise SignalError(
                f"{self.path}: a MATLAB v7.3 (HDF5) file; gearmon reads MATLAB v4-v7 .mat files "
                "(save it with -v7)"
            )
        try:
            data = scipy.io.loadmat(self.path, squeeze_me=False, mat_dtype=False)
        except Exception as exc:  # a corrupted file fails however scipy's parser fails
            raise SignalError(f"{self.path}: cannot read as a MATLAB .mat file: {exc}") from None
        arrays: dict[str, np.ndarray] = {}
        self.scalars: dict[str, float] = {}
        for name, value in data.items():
            if name.startswith("__") or not isinstance(value, np.ndarray):
                continue
            if value.dtype.kind not in "iuf" or value.ndim != 2 or value.size == 0:
                continue  # text, cells, structs, N-D arrays: not signals
            if value.size == 1:
                self.scalars[name] = float(value.ravel()[0])
            elif 1 in value.shape:
                arrays[name] = value.ravel()
            else:  # a matrix: one column per channel (the longer side is time)
                m = value if value.shape[0] >= value.shape[1] else value.T
                for j in range(m.shape[1]):
                    arrays[f"{name}[{j}]"] = m[:, j]
        if not arrays:
            found = ", ".join(sorted(self.scalars)) or "none"
            raise SignalError(f"{self.path}: no numeric vector in the .mat file (scalars: {found})")
        self.mat = arrays
        self.columns = tuple(arrays)

    def _inspect_parquet(self) -> None:
        import pyarrow.parquet as pq

        try:
            self.parquet = pq.ParquetFile(self.path)
        except Exception as exc:
            raise SignalError(f"{self.path}: cannot read as Parquet: {exc}") from None
        if self.parquet.metadata.num_rows == 0:
            raise SignalError(f"{self.path}: file is empty")
        names = list(self.parquet.schema_arrow.names)
        dupes = sorted({n for n in names if names.count(n) > 1})
        if dupes:
            raise SignalError(
                f"{self.path}: duplicate column names: {', '.join(repr(d) for d in dupes)}"
            )
        self.columns = tuple(names)

    def resolve(self, column: str | int, role: str) -> str:
        """The column name for a user's name or 0-based index; ``role`` names it in the error."""
        if isinstance(column, str) and column in self.columns:
            return column
        try:
            idx = int(column)
        except (TypeError, ValueError):
            idx = None
        if idx is not None and 0 <= idx < len(self.columns) and str(idx) == str(column).strip():
            return self.columns[idx]
        avail = ", ".join(repr(c) for c in self.columns)
        raise SignalError(
            f"{self.path}: unknown {role} {column!r}; available columns (by name or 0-based "
            f"index): {avail}"
        )


def read_blocks(
    lay: Layout, columns: Sequence[str], *, nan_text: bool = False
) -> Iterator[tuple[Column, ...]]:
    """Yield ``columns`` of the file in consecutive blocks, one ``(values, nulls)`` per column.

    Parameters
    ----------
    lay : Layout
        The file.
    columns : sequence of str
        Column names (of ``lay.columns``).
    nan_text : bool
        Read the words ``nan``, ``NaN``, ``NA`` and ``null`` of a CSV as missing values (by
        default they are non-numeric text).

    Yields
    ------
    tuple of (ndarray, ndarray or None)
        For each column, in the order asked, its float64 values in this block and the mask of
        missing values (None when no value is missing). Values are not yet checked for NaN or
        inf: see :func:`check_values`.
    """
    if lay.kind == "csv":
        return _csv_blocks(lay, list(columns), nan_text)
    reader = {"npy": _npy_blocks, "parquet": _parquet_blocks, "mat": _mat_blocks}[lay.kind]
    return reader(lay, list(columns))


def check_values(lay: Layout, column: str, values: np.ndarray, nulls, row0: int) -> None:
    """Raise SignalError for the first missing or non-finite value of a block.

    ``row0`` is the data row (0-based, header excluded) of ``values[0]``; the message names the
    file, the row (and the line of a CSV) and the column.
    """
    if nulls is not None and nulls.any():
        r = row0 + int(np.flatnonzero(nulls)[0])
        raise SignalError(f"{lay.path}: missing value at {lay.where(r)}, column {column!r}")
    bad = ~np.isfinite(values)
    if bad.any():
        i = int(np.flatnonzero(bad)[0])
        raise SignalError(
            f"{lay.path}: {float(values[i])!r} (NaN or inf) at {lay.where(row0 + i)}, "
            f"column {column!r}"
        )


def read_columns(
    path: str | os.PathLike[str], *, allow_missing: bool = False
) -> dict[str, np.ndarray]:
    """Every column of a numeric table file, as float64 arrays in file order.

    Parameters
    ----------
    path : str or path-like
        CSV, ``.npy``, Parquet or ``.mat`` file (layouts in the module docstring).
    allow_missing : bool
        Keep missing, NaN and inf values (missing ones as NaN) instead of refusing them: for
        tables of results whose undefined values are written as NaN (indicator tables).

    Returns
    -------
    dict of str to ndarray
        Column name -> values, shape (n_rows,).

    Raises
    ------
    SignalError
        For an empty or unreadable file, a non-numeric value, a missing, NaN or inf value
        (unless ``allow_missing``; naming the row, the line of a CSV and the column), a row with
        the wrong number of fields.

    Examples
    --------
    >>> import tempfile, pathlib
    >>> f = pathlib.Path(tempfile.mkdtemp()) / "t.csv"
    >>> _ = f.write_text("time_s;acc\\n0,000;1,5\\n0,001;-0,5\\n")
    >>> {k: v.tolist() for k, v in read_columns(f).items()}
    {'time_s': [0.0, 0.001], 'acc': [1.5, -0.5]}
    """
    lay = Layout(path)
    parts: list[list[np.ndarray]] = [[] for _ in lay.columns]
    row0 = 0
    for block in read_blocks(lay, lay.columns, nan_text=allow_missing):
        for name, (values, nulls), acc in zip(lay.columns, block, parts, strict=True):
            if allow_missing:
                if nulls is not None and nulls.any():
                    values = np.where(nulls, np.nan, values)
            else:
                check_values(lay, name, values, nulls, row0)
            acc.append(values)
        row0 += block[0][0].size
    if row0 == 0:
        raise SignalError(f"{lay.path}: file has no data rows")
    return {
        name: np.concatenate(acc) if len(acc) != 1 else acc[0]
        for name, acc in zip(lay.columns, parts, strict=True)
    }


# ------------------------------------------------------------------------------ block readers


#: the words read as missing values with ``nan_text`` (what numpy, pandas and JSON tools write)
NAN_WORDS = ("nan", "NaN", "NAN", "NA", "null")


def _csv_reader(lay: Layout, cols: list[str], dtype, chunk_rows: int, nan_text: bool = False):
    """A chunked pandas C-engine reader of ``cols`` (no NA guessing; blank lines kept)."""
    import pandas as pd

    return pd.read_csv(
        lay.path,
        sep=lay.delimiter,
        header=0 if lay.header else None,
        names=list(lay.columns),
        index_col=False,
        # all columns are parsed (no usecols) so that a line with extra fields is an error
        dtype={c: dtype for c in cols},
        decimal=lay.decimal,
        keep_default_na=False,
        na_values=(["", *NAN_WORDS] if nan_text else [""]) if dtype is not str else None,
        skip_blank_lines=False,
        engine="c",
        chunksize=chunk_rows,
        encoding="utf-8-sig",
        quotechar='"',
    )


def _csv_blocks(lay: Layout, cols: list[str], nan_text: bool) -> Iterator[tuple[Column, ...]]:
    import pandas as pd

    chunk_rows = max(1024, BLOCK_BYTES // (8 * max(1, len(lay.columns))))
    try:
        # the reader closes its file when the block loop ends, also on an error or when the
        # consumer stops early (a generator closed by the garbage collector)
        with _csv_reader(lay, cols, np.float64, chunk_rows, nan_text) as reader:
            yield from _csv_chunks(reader, cols, lay)
    except UnicodeDecodeError as exc:
        raise SignalError(
            f"{lay.path}: not UTF-8 text (at byte {exc.start} of a block); save the CSV as UTF-8"
        ) from None
    except pd.errors.ParserError as exc:
        m = re.search(r"Expected (\d+) fields in line (\d+), saw (\d+)", str(exc))
        if m:
            raise SignalError(
                f"{lay.path}: line {m.group(2)} has {m.group(3)} fields where {m.group(1)} were "
                f"expected (separator {lay.delimiter!r})"
            ) from None
        raise SignalError(f"{lay.path}: cannot parse as CSV: {exc}") from None
    except (ValueError, TypeError) as exc:
        _explain_csv_error(lay, cols, exc)


def _csv_chunks(reader, cols: list[str], lay: Layout) -> Iterator[tuple[Column, ...]]:
    import pandas as pd

    while True:
        # a row pandas would cut short or drop is an error, never a warning (and the filter is
        # changed only while pandas parses, not while the consumer holds a block)
        with warnings.catch_warnings():
            warnings.simplefilter("error", pd.errors.ParserWarning)
            try:
                chunk = next(reader)
            except StopIteration:
                return
            except pd.errors.ParserWarning as w:
                raise SignalError(f"{lay.path}: rows do not match the header: {w}") from None
        out = []
        for c in cols:
            v = chunk[c].to_numpy(dtype=np.float64)
            # na_values=[""]: NaN here means an empty field (literal nan/inf text fails the
            # float conversion and is explained below)
            n = np.isnan(v)
            out.append((v, n if n.any() else None))
        yield tuple(out)


def _explain_csv_error(lay: Layout, cols: list[str], exc: Exception) -> None:
    """Re-scan the file as text (in chunks) to name the row and column of a conversion error."""
    import pandas as pd

    try:
        with _csv_reader(lay, cols, str, 1 << 16) as reader:
            _scan_text(lay, cols, reader, 0)
    except SignalError:
        raise  # the scan found the row and column
    except (pd.errors.ParserError, UnicodeDecodeError, ValueError):
        pass  # the text scan fails too: the first error is the one to report
    raise SignalError(f"{lay.path}: cannot parse as CSV: {exc}") from None


def _scan_text(lay: Layout, cols: list[str], reader, row0: int) -> None:
    for chunk in reader:
        for col in cols:
            for i, v in enumerate(chunk[col].tolist()):
                text = "" if v is None or (isinstance(v, float) and v != v) else str(v).strip()
                if text == "":
                    raise SignalError(
                        f"{lay.path}: missing value at {lay.where(row0 + i)}, column {col!r}"
                    ) from None
                if not is_number(text, lay.decimal):
                    raise SignalError(
                        f"{lay.path}: non-numeric value {text!r} at {lay.where(row0 + i)}, "
                        f"column {col!r}"
                    ) from None
                val = float(text.replace(",", ".") if lay.decimal == "," else text)
                if not math.isfinite(val):
                    raise SignalError(
                        f"{lay.path}: {val!r} (NaN or inf) at {lay.where(row0 + i)}, column {col!r}"
                    ) from None
        row0 += len(chunk)


def _npy_blocks(lay: Layout, cols: list[str]) -> Iterator[tuple[Column, ...]]:
    arr = lay.array
    idx = [lay.columns.index(c) for c in cols]
    for start in range(0, arr.shape[0], BLOCK_ROWS):
        blk = arr[start : start + BLOCK_ROWS]
        yield tuple(
            (np.array(blk if arr.ndim == 1 else blk[:, i], dtype=np.float64), None) for i in idx
        )


def _mat_blocks(lay: Layout, cols: list[str]) -> Iterator[tuple[Column, ...]]:
    sizes = {c: lay.mat[c].size for c in cols}
    if len(set(sizes.values())) > 1:
        shown = ", ".join(f"{c!r} ({n} values)" for c, n in sizes.items())
        raise SignalError(f"{lay.path}: the variables {shown} differ in length; read one at a time")
    n = next(iter(sizes.values()))
    for start in range(0, n, BLOCK_ROWS):
        yield tuple(
            (np.array(lay.mat[c][start : start + BLOCK_ROWS], dtype=np.float64), None) for c in cols
        )


def _parquet_blocks(lay: Layout, cols: list[str]) -> Iterator[tuple[Column, ...]]:
    import pyarrow as pa

    schema = lay.parquet.schema_arrow
    for c in cols:
        typ = schema.field(c).type
        if not (pa.types.is_floating(typ) or pa.types.is_integer(typ)):
            raise SignalError(f"{lay.path}: column {c!r} has type {typ}, not a number")
    for batch in lay.parquet.iter_batches(batch_size=BLOCK_ROWS, columns=cols):
        yield tuple(_batch_column(batch, c) for c in cols)


def _batch_column(batch, col: str) -> Column:
    """(values, nulls) of one column of a pyarrow record batch, without importing pandas."""
    import pyarrow as pa

    a = batch.column(col)
    nulls = None
    if a.null_count:
        nulls = np.zeros(len(a), bool)
        nulls[np.asarray(a.is_null().to_pylist(), dtype=bool)] = True
        a = a.fill_null(0)
    a = a.cast(pa.float64())
    return np.asarray(a.to_numpy(zero_copy_only=True), dtype=np.float64), nulls


#: the largest text table :func:`read_text_table` reads [bytes]
TEXT_TABLE_BYTES = 16 << 20


def read_text_table(
    path: str | os.PathLike[str], *, required: Sequence[str] = (), what: str = "table"
) -> list[dict[str, str]]:
    """The rows of a small CSV table of text (a labels table), each a dict of column -> text.

    The layout is :class:`Layout`'s (separator, header; binary, UTF-16 and non-UTF-8 files
    refused); the table must have a header naming every ``required`` column, at most
    :data:`TEXT_TABLE_BYTES`, and every row as many fields as the header. Fields are stripped
    of blanks and quotes; an empty row is skipped.

    Raises
    ------
    SignalError
        Naming the file, and the line of a bad row.
    """
    import csv

    lay = Layout(path)
    if lay.kind != "csv":
        raise SignalError(f"{lay.path}: a {what} is a CSV text file, not {lay.kind}")
    if not lay.header:
        raise SignalError(f"{lay.path}: the {what} needs a header row naming its columns")
    missing = [c for c in required if c not in lay.columns]
    if missing:
        raise SignalError(
            f"{lay.path}: the {what} has no column {missing[0]!r}; its columns: "
            + ", ".join(repr(c) for c in lay.columns)
        )
    if lay.path.stat().st_size > TEXT_TABLE_BYTES:
        raise SignalError(f"{lay.path}: over {TEXT_TABLE_BYTES >> 20} MiB: not a {what}")
    try:
        text = lay.path.read_bytes().decode("utf-8-sig")
    except UnicodeDecodeError as exc:
        raise SignalError(f"{lay.path}: not UTF-8 text (byte {exc.start})") from None
    rows = []
    reader = csv.reader(text.splitlines(), delimiter=lay.delimiter)
    header_seen = False
    for line, fields in enumerate(reader, start=1):
        if not any(f.strip() for f in fields):
            continue
        fields = [f.strip().strip('"').strip("'") for f in fields]
        if not header_seen:
            header_seen = True
            continue
        if len(fields) != len(lay.columns):
            raise SignalError(
                f"{lay.path}: line {line} has {len(fields)} fields where the header has "
                f"{len(lay.columns)} (separator {lay.delimiter!r})"
            )
        rows.append(dict(zip(lay.columns, fields, strict=True)))
    if not rows:
        raise SignalError(f"{lay.path}: the {what} has a header but no rows")
    return rows
