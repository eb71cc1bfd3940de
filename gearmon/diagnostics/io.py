"""Vibration signals from CSV, NumPy ``.npy``, Parquet and MATLAB ``.mat`` files, whole or in
windows.

A signal file holds one or more numeric columns, optionally with a time column; the formats and
their layouts (header or not, separator, decimal comma) are read by :mod:`gearmon.core.formats`.
The sampling rate comes from ``fs`` or from a uniform time column: ``time_s`` [s], ``time_ms``
[ms] or ``time_us`` [us] (any case), or a bare ``time`` read as seconds with a warning that
states the rate it gives (a ``time`` column in ms would otherwise give a rate 1000 times too
low), or the column named by ``time_column``. When both ``fs`` and a time column are there they
must agree within :data:`TIME_RTOL`; ``time_column="none"`` ignores the time column. ``fs`` is
never defaulted. Columns are chosen by name or by 0-based index (``column=2`` or
``column="2"``); a headerless file names its columns ``"0"``, ``"1"``, ... Without ``column``
the signal column is the record's primary channel (named by the metadata file beside a record
written by gearmon), else the only column that is not time; a file with several such columns
must name one (nothing is chosen silently).

:func:`read_signal` loads a whole signal in memory. :func:`iter_windows` streams a file of any
size in fixed-length windows (bounded memory: one parsing block plus one window), and
:func:`open_signal` gives the raw stream of blocks for single-pass statistics.

Every problem raises :class:`gearmon.errors.SignalError` with a message that names the file, and
where it applies the data row (0-based, header excluded), the line of the file (1-based) and the
column: missing or non-numeric values, NaN or inf, a non-uniform time column, an empty file, a
missing sampling rate, an unknown column.
"""

from __future__ import annotations

import math
import os
import warnings
from collections.abc import Iterator
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from gearmon.core.formats import Layout, check_values, read_blocks
from gearmon.core.records import read_sidecar
from gearmon.errors import (
    GearmonWarning,
    ParameterError,
    SignalError,
    check_positive,
    check_range,
)

__all__ = [
    "TIME_COLUMNS",
    "TIME_RTOL",
    "Signal",
    "SignalStream",
    "check_band",
    "check_duration",
    "iter_windows",
    "open_signal",
    "read_signal",
    "stream_windows",
    "window_samples",
]

#: names recognised as the time column (compared case-insensitively), in order of preference,
#: with the unit of each in seconds (a bare ``time`` is read as seconds, with a warning)
TIME_COLUMNS = {"time_s": 1.0, "time_ms": 1e-3, "time_us": 1e-6, "time": 1.0}
#: relative tolerance on each sampling interval of a time column against the nominal interval
TIME_RTOL = 1e-2


@dataclass(frozen=True)
class Signal:
    """One sampled signal (a whole file or one window of it).

    Attributes
    ----------
    x : numpy.ndarray
        Samples, float64, 1-D [signal units, e.g. m/s^2].
    fs : float
        Sampling rate [Hz].
    name : str
        Column name the samples came from.
    source : str
        File the samples came from (``""`` for an in-memory signal).
    start_s : float
        Time of the first sample from the start of the file [s] (0 for a whole file).
    """

    x: np.ndarray
    fs: float
    name: str = "x"
    source: str = ""
    start_s: float = 0.0

    def __post_init__(self) -> None:
        x = np.ascontiguousarray(self.x, dtype=np.float64)
        if x.ndim != 1:
            raise SignalError(f"signal x must be 1-D, got shape {x.shape}")
        object.__setattr__(self, "x", x)
        object.__setattr__(self, "fs", check_positive("fs [Hz]", self.fs, error=SignalError))

    @property
    def n(self) -> int:
        """Number of samples."""
        return int(self.x.size)

    @property
    def duration_s(self) -> float:
        """Length of the signal, n / fs [s]."""
        return self.x.size / self.fs


def check_band(band: tuple[float, float], fs: float, *, name: str = "band") -> tuple[float, float]:
    """Return ``(low, high)`` [Hz] if ``0 <= low < high <= fs / 2``, else raise ParameterError.

    Examples
    --------
    >>> check_band((500, 1200), 10_000)
    (500.0, 1200.0)
    >>> check_band((500, 6000), 10_000)
    Traceback (most recent call last):
    ...
    gearmon.errors.ParameterError: band high edge must be at most the Nyquist frequency 5000 Hz, got 6000 Hz
    """
    try:
        lo, hi = (float(b) for b in band)
    except (TypeError, ValueError):
        raise ParameterError(f"{name} must be two numbers (lo, hi) [Hz], got {band!r}") from None
    nyq = fs / 2.0
    if not (math.isfinite(lo) and math.isfinite(hi)):
        raise ParameterError(f"{name} edges must be finite, got ({lo:g}, {hi:g}) Hz")
    if lo < 0:
        raise ParameterError(f"{name} low edge must be >= 0 Hz, got {lo:g} Hz")
    if not lo < hi:
        raise ParameterError(
            f"{name} low edge must be below the high edge, got ({lo:g}, {hi:g}) Hz"
        )
    if hi > nyq * (1 + 1e-12):
        raise ParameterError(
            f"{name} high edge must be at most the Nyquist frequency {nyq:g} Hz, got {hi:g} Hz"
        )
    return lo, hi


def check_duration(duration_s: float, required_s: float, *, what: str) -> None:
    """Raise SignalError if a signal or window of ``duration_s`` [s] is shorter than ``required_s``.

    ``what`` says what needs the length, e.g. ``"one pinion revolution for TSA"``.

    Examples
    --------
    >>> check_duration(0.02, 0.04, what="one pinion revolution (25 Hz) for TSA")
    Traceback (most recent call last):
    ...
    gearmon.errors.SignalError: window of 0.02 s is shorter than one pinion revolution (25 Hz) for TSA (0.04 s)
    """
    if duration_s < required_s * (1 - 1e-9):
        raise SignalError(
            f"window of {duration_s:.6g} s is shorter than {what} ({required_s:.6g} s)"
        )


def window_samples(window_s: float, fs: float, overlap: float = 0.0) -> tuple[int, int]:
    """Samples per window, round(window_s fs), and the hop between window starts.

    The hop is ``n - round(overlap n)``, at least 1.
    """
    w = check_positive("window [s]", window_s, error=SignalError)
    ov = check_range("overlap", overlap, 0.0, 1.0, high_inclusive=False, error=SignalError)
    n = round(w * fs)
    if n < 2:
        raise SignalError(f"window of {w:g} s holds {n} samples at fs {fs:g} Hz; need at least 2")
    return n, max(1, n - round(ov * n))


class SignalStream:
    """A signal file opened for streaming: its chosen column, sampling rate and blocks.

    Use :func:`open_signal` to make one. :meth:`blocks` yields validated float64 arrays of the
    signal column in file order (once); with a time column, its uniformity is checked block by
    block.

    Attributes
    ----------
    source : str
        The file.
    name : str
        Name of the signal column.
    fs : float
        Sampling rate [Hz] (from ``fs`` or from the time column).
    columns : tuple of str
        All column names of the file.
    time_name : str or None
        The time column used for fs, None when fs was given or there is none.
    """

    def __init__(
        self,
        source: str,
        name: str,
        fs: float,
        columns: tuple[str, ...],
        time_name: str | None,
        time_scale: float = 1.0,
        fs_given: float | None = None,
    ) -> None:
        self.source = source
        self.name = name
        self.fs = fs
        self.columns = columns
        self.time_name = time_name
        self.time_scale = time_scale
        self.fs_given = fs_given
        self._gen: Iterator[np.ndarray] | None = None
        self._first: list[np.ndarray] = []
        self._used = False

    def __repr__(self) -> str:
        return (
            f"SignalStream(source={self.source!r}, name={self.name!r}, fs={self.fs!r}, "
            f"time_name={self.time_name!r})"
        )

    def blocks(self) -> Iterator[np.ndarray]:
        """Yield the signal column in consecutive blocks (float64, validated); only once."""
        if self._used:
            raise SignalError(f"{self.source}: a SignalStream can be read only once")
        self._used = True
        while self._first:
            yield self._first.pop(0)
        if self._gen is not None:
            yield from self._gen


def _time_column(lay: Layout, time_column: str | int | None) -> tuple[str | None, float]:
    """The time column's name (or None) and its unit [s]."""
    if time_column is not None and str(time_column).strip().lower() == "none":
        return None, 1.0
    if time_column is not None:
        name = lay.resolve(time_column, "time column")
        return name, TIME_COLUMNS.get(name.lower(), 1.0)
    if not (lay.header or lay.kind in ("parquet", "mat")):
        return None, 1.0
    lower = {c.lower(): c for c in lay.columns}
    for t, scale in TIME_COLUMNS.items():
        if t in lower:
            return lower[t], scale
    return None, 1.0


def _signal_column(
    lay: Layout, column: str | int | None, tname: str | None, exclude: tuple = ()
) -> str:
    """The signal column: the one asked, a record's primary channel, or the only candidate."""
    if column is not None:
        name = lay.resolve(column, "column")
        if name == tname:
            raise SignalError(f"{lay.path}: column {name!r} is the time column")
        return name
    others = {lay.resolve(c, "column") for c in exclude}
    rest = [c for c in lay.columns if c != tname and c not in others]
    if not rest:
        raise SignalError(f"{lay.path}: no signal column besides the time column {tname!r}")
    if len(rest) == 1:
        return rest[0]
    primary = _record_primary(lay.path)
    if primary in rest:
        return primary
    shown = ", ".join(repr(c) for c in rest[:8]) + (", ..." if len(rest) > 8 else "")
    raise SignalError(
        f"{lay.path}: {len(rest)} signal columns ({shown}); choose one with --column "
        "(by name or 0-based index)"
    )


def _record_primary(path: Path) -> str | None:
    """The primary channel a gearmon record's metadata file names, if there is one beside it."""

    side = path.with_suffix(".json")
    if path.suffix.lower() == ".json" or not side.is_file():
        return None
    try:
        return read_sidecar(path, verify=False).get("signal_name")
    except SignalError:
        return None


def open_signal(
    path: str | os.PathLike[str],
    *,
    fs: float | None = None,
    column: str | int | None = None,
    time_column: str | int | None = None,
    exclude: tuple = (),
) -> SignalStream:
    """Open a signal file for streaming; choose the column and establish the sampling rate.

    Parameters
    ----------
    path : str or path-like
        CSV (any other suffix), ``.npy``, ``.parquet`` / ``.pq`` or ``.mat`` file.
    fs : float, optional
        Sampling rate [Hz]. With a time column too, the two must agree within
        :data:`TIME_RTOL`.
    column : str or int, optional
        Signal column by name or 0-based index; default as the module docstring says.
    time_column : str or int, optional
        Time column by name or index (unit from its name: ``_s``, ``_ms``, ``_us``; else
        seconds); ``"none"`` ignores any time column; default the first of
        :data:`TIME_COLUMNS` present.
    exclude : tuple of str or int
        Columns that are not candidates for the default signal column (a tachometer).

    Returns
    -------
    SignalStream
    """
    p = Path(path)
    lay = Layout(p)
    tname, scale = _time_column(lay, time_column)
    name = _signal_column(lay, column, tname, tuple(exclude))
    fs_given = None
    if fs is not None:
        fs_given = check_range("fs [Hz]", fs, 0.0, None, low_inclusive=False, error=SignalError)
    elif tname is None:
        raise SignalError(
            f"{p}: sampling rate missing: the file has no time column "
            f"({' or '.join(TIME_COLUMNS)}); pass fs (--fs HZ) or name the time column "
            "(--time-column NAME)"
        )
    stream = SignalStream(
        str(p), name, fs_given if fs_given is not None else float("nan"), lay.columns, tname,
        scale, fs_given,
    )  # fmt: skip
    cols = [name] if tname is None else [name, tname]
    gen = _validated(stream, lay, read_blocks(lay, cols))
    if tname is not None:
        # Look ahead to the first block to learn fs from the time column (and check --fs).
        first = next(gen, None)
        if first is None:
            raise SignalError(f"{p}: file is empty")
        stream._first = [first]
    stream._gen = gen
    return stream


def _settle_fs(stream: SignalStream, fs_time: float) -> None:
    """The rate from the time column, checked against a given ``fs``; a bare ``time`` warns."""
    if not (math.isfinite(fs_time) and fs_time > 0):
        raise SignalError(
            f"{stream.source}: time column {stream.time_name!r} gives no sampling rate"
        )
    if stream.fs_given is not None:
        if abs(fs_time - stream.fs_given) > TIME_RTOL * stream.fs_given:
            raise SignalError(
                f"{stream.source}: fs {stream.fs_given:.6g} Hz contradicts the time column "
                f"{stream.time_name!r} ({fs_time:.6g} Hz); give one of them (--time-column none "
                "ignores the column)"
            )
        stream.fs = stream.fs_given
        return
    if stream.time_name.lower() not in TIME_COLUMNS or stream.time_name.lower() == "time":
        warnings.warn(
            f"{stream.source}: time column {stream.time_name!r} has no unit suffix; read as "
            f"seconds, it gives fs {fs_time:.6g} Hz (name it time_s, time_ms or time_us, or "
            "give --fs)",
            GearmonWarning,
            stacklevel=4,
        )
    stream.fs = fs_time


def _validated(stream: SignalStream, lay: Layout, raw: Iterator[tuple]) -> Iterator[np.ndarray]:
    """Check each raw block of (values, nulls) columns; learn fs from the time column."""
    p = stream.source
    row0 = 0
    t_prev = None
    dt = None
    pending_t: list[np.ndarray] = []
    pending_x: list[np.ndarray] = []
    any_rows = False
    for block in raw:
        (x, xnull), (t, tnull) = block[0], block[1] if len(block) > 1 else (None, None)
        n = x.size
        if n == 0:
            continue
        any_rows = True
        check_values(lay, stream.name, x, xnull, row0)
        if t is not None:
            check_values(lay, stream.time_name, t, tnull, row0)
            if stream.time_scale != 1.0:
                t = t * stream.time_scale
            if dt is None:
                pending_t.append(t)
                pending_x.append(x)
                tt = np.concatenate(pending_t)
                if tt.size < 2:
                    row0 += n
                    continue
                dt = float(np.median(np.diff(tt)))
                if not dt > 0:
                    raise SignalError(f"{p}: time column {stream.time_name!r} is not increasing")
                t, x = tt, np.concatenate(pending_x)
                row0 -= tt.size - n
                n = tt.size
            steps = np.diff(t) if t_prev is None else np.diff(t, prepend=t_prev)
            off = 1 if t_prev is None else 0
            dev = np.abs(steps - dt) > TIME_RTOL * dt
            if dev.any():
                i = int(np.flatnonzero(dev)[0])
                raise SignalError(
                    f"{p}: time column {stream.time_name!r} is not uniform: step "
                    f"{steps[i]:.6g} s at {lay.where(row0 + i + off)} differs from the nominal "
                    f"{dt:.6g} s by more than {TIME_RTOL:g} (relative); resample the signal or "
                    "pass fs (--fs) to ignore the time column"
                )
            if t_prev is None:
                # nominal interval: the least-squares slope of the first block (more precise
                # than the median of rounded steps)
                i = np.arange(t.size, dtype=np.float64)
                dt = float(np.polyfit(i, t, 1)[0]) if t.size > 2 else float(t[1] - t[0])
                _settle_fs(stream, 1.0 / dt)
            t_prev = t[-1]
        row0 += n
        yield x
    if not any_rows:
        raise SignalError(f"{p}: file has no data rows")
    if pending_t and dt is None:
        raise SignalError(f"{p}: one data row is not enough to learn fs from the time column")


# ----------------------------------------------------------------------------------- public


def read_signal(
    path: str | os.PathLike[str],
    *,
    fs: float | None = None,
    column: str | int | None = None,
    time_column: str | int | None = None,
    exclude: tuple = (),
) -> Signal:
    """Read one column of a signal file into memory.

    Parameters
    ----------
    path : str or path-like
        CSV, ``.npy``, Parquet or ``.mat`` file (see the module docstring for the accepted
        layouts).
    fs, column, time_column, exclude
        As in :func:`open_signal`.

    Returns
    -------
    Signal

    Examples
    --------
    >>> import tempfile, pathlib
    >>> f = pathlib.Path(tempfile.mkdtemp()) / "s.csv"
    >>> _ = f.write_text("time_s;acc\\n0,000;1,5\\n0,001;-0,5\\n0,002;2,0\\n")
    >>> s = read_signal(f)
    >>> s.name, round(s.fs, 6), s.x.tolist()
    ('acc', 1000.0, [1.5, -0.5, 2.0])
    """
    stream = open_signal(path, fs=fs, column=column, time_column=time_column, exclude=exclude)
    parts = list(stream.blocks())
    x = np.concatenate(parts) if len(parts) != 1 else parts[0]
    return Signal(x, stream.fs, stream.name, stream.source)


def iter_windows(
    path: str | os.PathLike[str],
    *,
    window_s: float,
    overlap: float = 0.0,
    fs: float | None = None,
    column: str | int | None = None,
    time_column: str | int | None = None,
) -> Iterator[Signal]:
    """Stream a signal file in windows of ``window_s`` seconds, in bounded memory.

    Windows hold round(window_s fs) samples and start every ``hop`` samples, hop = n -
    round(overlap n). Only whole windows are produced: a last partial window is dropped (as in
    Welch's method). A file shorter than one window raises SignalError. Memory is one parsing
    block (8 MB of text, or 2^20 rows) plus one window, whatever the file size.

    Parameters
    ----------
    path, fs, column, time_column
        As in :func:`read_signal`.
    window_s : float
        Window length [s].
    overlap : float
        Fraction of a window shared with the next, in [0, 1).

    Yields
    ------
    Signal
        Each window, with ``start_s`` its start time [s] from the beginning of the file.
    """
    stream = open_signal(path, fs=fs, column=column, time_column=time_column)
    yield from stream_windows(stream, window_s=window_s, overlap=overlap)


def stream_windows(
    stream: SignalStream, *, window_s: float, overlap: float = 0.0
) -> Iterator[Signal]:
    """Cut an opened :class:`SignalStream` into windows (see :func:`iter_windows`)."""
    blocks = stream.blocks()
    first = next(blocks, None)  # fs is known once the first block is read
    n, hop = window_samples(window_s, stream.fs, overlap)
    buf = np.empty(0) if first is None else first
    start = 0  # sample index of buf[0]
    produced = 0
    total = buf.size

    def cut(buf: np.ndarray, start: int):
        nonlocal produced
        i = 0
        while i + n <= buf.size:
            produced += 1
            yield Signal(
                buf[i : i + n].copy(),
                stream.fs,
                stream.name,
                stream.source,
                (start + i) / stream.fs,
            )
            i += hop
        return i

    while True:
        i = yield from cut(buf, start)
        buf, start = buf[i:], start + i
        nxt = next(blocks, None)
        if nxt is None:
            break
        total += nxt.size
        buf = np.concatenate([buf, nxt])
    if produced == 0:
        raise SignalError(
            f"{stream.source}: signal of {total / stream.fs:.6g} s ({total} samples) is shorter "
            f"than one window of {window_s:g} s ({n} samples)"
        )
