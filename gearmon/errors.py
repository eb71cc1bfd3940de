"""The package's one exception family and the checks that raise it.

Every bad input raises a :class:`GearmonError` (a :class:`ValueError`) whose message names the
parameter, the allowed range and the value received, on one line, e.g.
``crack depth_percent must be in [0, 100), got 120``. The CLI prints that line to stderr and
exits with status 2.
"""

from __future__ import annotations

import math
from collections.abc import Iterable

__all__ = [
    "DatasetError",
    "GearmonError",
    "GearmonWarning",
    "GeometryError",
    "OutputError",
    "ParameterError",
    "ScenarioError",
    "SignalError",
    "SimulationError",
    "check_choice",
    "check_integer",
    "check_positive",
    "check_range",
    "nearest",
]


class GearmonError(ValueError):
    """Base class of every error gearmon raises for bad input or an impossible request."""


class GearmonWarning(UserWarning):
    """Something the user should know about a result: a guess gearmon made, a number that is not
    one (the command line prints it as one ``gearmon: warning:`` line)."""


class ParameterError(GearmonError):
    """A parameter is outside its allowed range or of the wrong kind."""


class GeometryError(GearmonError):
    """A gear or bearing geometry that cannot work (cannot mesh, interferes, ...)."""


class ScenarioError(GearmonError):
    """A scenario or recipe file that cannot be read or has unknown or missing keys."""


class SignalError(GearmonError):
    """A signal or data file that cannot be analysed as asked."""


class SimulationError(GearmonError):
    """A simulation that diverged or could not be carried out."""


class DatasetError(GearmonError):
    """A dataset recipe, or a dataset directory, that cannot be used as asked (unknown keys,
    impossible ranges, another recipe's dataset, a damaged shard)."""


class OutputError(GearmonError):
    """An output file that cannot be written as asked (exists, not a regular file, no access)."""


def _fmt(value: object) -> str:
    if isinstance(value, float):
        return f"{value:.6g}"
    return repr(value) if isinstance(value, str) else str(value)


def check_range(
    name: str,
    value: float,
    low: float | None = None,
    high: float | None = None,
    *,
    low_inclusive: bool = True,
    high_inclusive: bool = True,
    error: type[GearmonError] = ParameterError,
) -> float:
    """Return ``value`` as a float if it lies in the interval, else raise ``error``.

    Parameters
    ----------
    name : str
        Name of the parameter as the user wrote it (``"crack depth_percent"``).
    value : float
        Value received.
    low, high : float or None
        Bounds of the allowed interval; ``None`` for an open end.
    low_inclusive, high_inclusive : bool
        Whether each bound belongs to the interval.

    Examples
    --------
    >>> check_range("crack depth_percent", 50.0, 0, 100, high_inclusive=False)
    50.0
    >>> check_range("crack depth_percent", 120, 0, 100, high_inclusive=False)
    Traceback (most recent call last):
    ...
    gearmon.errors.ParameterError: crack depth_percent must be in [0, 100), got 120
    """
    try:
        v = float(value)
    except (TypeError, ValueError):
        raise error(f"{name} must be a number, got {_fmt(value)}") from None
    lo_ok = low is None or (v >= low if low_inclusive else v > low)
    hi_ok = high is None or (v <= high if high_inclusive else v < high)
    if not (math.isfinite(v) and lo_ok and hi_ok):
        lb = "[" if low_inclusive and low is not None else "("
        rb = "]" if high_inclusive and high is not None else ")"
        lo_s = "-inf" if low is None else _fmt(low)
        hi_s = "inf" if high is None else _fmt(high)
        raise error(f"{name} must be in {lb}{lo_s}, {hi_s}{rb}, got {_fmt(value)}")
    return v


def check_positive(name: str, value: float, *, error: type[GearmonError] = ParameterError) -> float:
    """Return ``value`` if it is a finite number > 0, else raise ``error``."""
    return check_range(name, value, 0.0, None, low_inclusive=False, error=error)


def check_integer(
    name: str, value: object, low: int, *, error: type[GearmonError] = ParameterError
) -> int:
    """Return ``value`` as an int if it is a whole number >= ``low``, else raise ``error``.

    Examples
    --------
    >>> check_integer("harmonics", 3.0, 1)
    3
    >>> check_integer("harmonics", 0, 1)
    Traceback (most recent call last):
    ...
    gearmon.errors.ParameterError: harmonics must be an integer >= 1, got 0
    """
    try:
        whole = not isinstance(value, bool) and int(value) == value  # type: ignore[call-overload]
    except (TypeError, ValueError, OverflowError):
        whole = False
    if not whole or int(value) < low:  # type: ignore[call-overload]
        raise error(f"{name} must be an integer >= {low}, got {_fmt(value)}")
    return int(value)  # type: ignore[call-overload]


def check_choice(
    name: str, value: object, choices: Iterable[str], *, error: type[GearmonError] = ParameterError
) -> str:
    """Return ``value`` if it is one of ``choices``, else raise naming them and the nearest."""
    options = list(choices)
    if value in options:
        return str(value)
    allowed = " | ".join(repr(c) for c in options)
    hint = nearest(str(value), options)
    extra = f" (did you mean {hint!r}?)" if hint else ""
    raise error(f"{name} must be one of {allowed}, got {_fmt(value)}{extra}")


def nearest(word: str, options: Iterable[str]) -> str | None:
    """The closest of ``options`` to ``word``, or ``None`` when nothing is close."""
    import difflib  # only on the error path: keeps `import gearmon` cheap

    match = difflib.get_close_matches(word, list(options), n=1, cutoff=0.5)
    return match[0] if match else None
