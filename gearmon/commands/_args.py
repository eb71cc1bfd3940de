"""Argument types the subcommands share: numbers checked against a range as they are parsed.

``argparse`` calls these on the text of an option; a value outside its range is an argument
error, printed on one line naming the option, the allowed range and the value, with exit status
2 (:class:`gearmon.cli` turns parser errors into that). Standard library only, so building the
parser imports nothing heavy.
"""

from __future__ import annotations

import argparse
import math

#: sample rates accepted from the command line [Hz]
FS_RANGE = (1.0, 1e8)
#: shaft speeds accepted from the command line [rev/min]
RPM_RANGE = (1e-3, 1e6)
#: gear teeth accepted from the command line (fewer than 5 cannot form an involute pair)
TEETH_RANGE = (5, 10_000)


def _interval(low, high, low_open, high_open, integer) -> str:
    lb = "(" if low_open or low is None else "["
    rb = ")" if high_open or high is None else "]"
    lo = "-inf" if low is None else f"{low:g}"
    hi = "inf" if high is None else f"{high:g}"
    return f"{'an integer in' if integer else 'in'} {lb}{lo}, {hi}{rb}"


def number(
    low: float | None = None,
    high: float | None = None,
    *,
    low_open: bool = False,
    high_open: bool = False,
    integer: bool = False,
):
    """An argparse ``type`` accepting a finite number (an integer with ``integer``) in a range.

    Examples
    --------
    >>> number(0, 1, high_open=True)("0.5")
    0.5
    >>> number(0, 1, high_open=True)("1")
    Traceback (most recent call last):
    ...
    argparse.ArgumentTypeError: must be in [0, 1), got 1
    """
    allowed = _interval(low, high, low_open, high_open, integer)

    def parse(text: str) -> float | int:
        try:
            value = float(text)
        except ValueError:
            raise argparse.ArgumentTypeError(
                f"must be {'an integer' if integer else 'a number'}, got {text!r}"
            ) from None
        ok = math.isfinite(value)
        if integer and ok and value != int(value):
            ok = False
        if ok and low is not None:
            ok = value > low if low_open else value >= low
        if ok and high is not None:
            ok = value < high if high_open else value <= high
        if not ok:
            raise argparse.ArgumentTypeError(f"must be {allowed}, got {text}")
        return int(value) if integer else value

    parse.__name__ = "integer" if integer else "number"
    return parse


_SIZE_UNITS = {"": 1, "k": 2**10, "m": 2**20, "g": 2**30, "t": 2**40}


def memory_size(text: str) -> int:
    """An argparse ``type`` for an amount of memory: bytes, or a number with K, M, G or T
    (binary multiples; ``KiB``, ``MB`` ... read the same).

    Examples
    --------
    >>> memory_size("512M"), memory_size("1.5GiB"), memory_size("1048576")
    (536870912, 1610612736, 1048576)
    """
    t = text.strip().lower().removesuffix("ib").removesuffix("b")
    unit = t[-1:] if t[-1:] in _SIZE_UNITS and t[-1:] else ""
    try:
        value = float(t[: len(t) - len(unit)]) * _SIZE_UNITS[unit]
    except ValueError:
        raise argparse.ArgumentTypeError(
            f"must be an amount of memory such as 8G, 512M or 1000000 (bytes), got {text!r}"
        ) from None
    if not (math.isfinite(value) and 2**20 <= value <= 2**50):
        raise argparse.ArgumentTypeError(f"must be in [1M, 1024T], got {text}")
    return int(value)


#: common option types
sample_rate = number(*FS_RANGE)
rpm = number(*RPM_RANGE)
teeth = number(*TEETH_RANGE, integer=True)
overlap = number(0.0, 1.0, high_open=True)
seconds = number(0.0, 1e7, low_open=True)
frequency = number(0.0, 1e8, low_open=True)
count = number(1, 100_000, integer=True)


def add_signal_arguments(p: argparse.ArgumentParser, *, fs_help: str | None = None) -> None:
    """The signal file and how to read it: ``SIGNAL``, ``--fs``, ``--column``, ``--time-column``."""
    p.add_argument(
        "signal", metavar="SIGNAL", help="signal file: CSV, .npy, .parquet or MATLAB .mat"
    )
    p.add_argument(
        "--fs",
        type=sample_rate,
        metavar="HZ",
        help=fs_help
        or f"sampling rate [Hz], in [{FS_RANGE[0]:g}, {FS_RANGE[1]:g}] (default: from the "
        "time column; both given must agree)",
    )
    p.add_argument(
        "--column",
        help="signal column, by name or 0-based index (default: the record's primary channel, "
        "or the only column that is not time; a file with several must name one)",
    )
    p.add_argument(
        "--time-column",
        metavar="NAME",
        help="time column, by name or index, in s (time_s), ms (time_ms) or us (time_us); "
        "'none' ignores a time column (default: time_s, time_ms, time_us or time)",
    )


def add_gear_arguments(p: argparse.ArgumentParser, *, rpm_help: str) -> None:
    """``--rpm`` and ``--teeth Z1 Z2`` with their ranges."""
    p.add_argument(
        "--rpm", type=rpm, help=f"{rpm_help} [rev/min], in ({RPM_RANGE[0]:g}, {RPM_RANGE[1]:g}]"
    )
    p.add_argument(
        "--teeth",
        type=teeth,
        nargs=2,
        metavar=("Z1", "Z2"),
        help=f"pinion and gear teeth, integers in [{TEETH_RANGE[0]}, {TEETH_RANGE[1]}]",
    )
