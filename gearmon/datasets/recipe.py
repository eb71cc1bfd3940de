"""Dataset recipes: a base scenario, what varies, in which strata, from which seed.

A recipe is a TOML file (``datasets/*.toml`` ships with gearmon and is found by name, like the
scenario library)::

    name = "crack_severity"
    scenario = "scenarios/crack_severity.toml"   # base: a path beside the recipe or a library name
    seed = 20261217                               # master seed
    shard_records = 100                           # records per shard file
    format = "npy"                                # npy (memory-mapped) | parquet
    dtype = "float32"                             # float32 | float64

    [group_by]                                    # cross-validation groups: bin widths
    "operation.input_speed_rpm" = 100.0
    "operation.load_torque_nm" = 50.0
    "load.amplitude_nm / operation.load_torque_nm" = 0.05

    [vary]                                        # every record
    "operation.input_speed_rpm" = { uniform = [1200, 1800] }
    "load.amplitude_nm" = { uniform = [0.0, 0.2], times = "operation.load_torque_nm" }
    "crack[0].tooth" = { integers = [0, 35] }
    "bearing.defect" = { present = 0.2 }
    "bearing.defect.location" = { choice = ["outer", "inner", "element"] }

    [[stratum]]                                   # class-balanced sets
    name = "incipient"
    n_records = 1000
    vary = { "crack[0].depth_percent" = { uniform = [5, 25] } }

**Paths** are dotted scenario keys: ``table.key``, ``table[i].key`` for ``[[table]]`` arrays
(``crack[0].depth_percent``; ``i`` may be one past the base's last table, which adds one),
``table.key.subkey`` for sub-tables (``bearing.defect.width_mm``), or a whole table
(``crack = []``: no crack). A value is fixed (a number, text, a list) or a draw:

- ``{ uniform = [low, high] }``: uniform in [low, high); ``{ loguniform = [low, high] }``;
- ``{ integers = [low, high] }``: an integer in [low, high], both included;
- ``{ choice = [a, b, ...], weights = [...] }``: one of the values (weights default equal);
- ``{ grid = [a, b, ...] }``: the records of a stratum walk the Cartesian product of its
  grids in order (record ``j`` takes point ``j`` modulo the product's size);
- ``{ present = p }``: a sub-table or table exists with probability ``p`` (its keys' draws are
  made either way, so the other draws do not depend on it);
- ``times = "other.path"`` on a draw multiplies it by that path's value in the same record
  (a derived value: a fluctuation amplitude as a fraction of the load).

A stratum's ``vary`` replaces the recipe's ``vary`` key by key.

**Seeds.** Record ``i``'s draws come from ``numpy.random.SeedSequence(seed, spawn_key=(i, k))``,
``k`` a fixed hash of the path, so a record depends on its index and the recipe only: the same
recipe gives the same records on any number of workers, and adding a path to a recipe leaves
the other paths' draws unchanged. ``[sensor] seed`` (noise and bearing jitter) is record ``i``'s
:func:`record_seed` unless the recipe sets it.

**Consistency.** Keys a draw would make inconsistent are dropped the way a scenario file that
overrides a base drops them (a drawn ``load_torque_nm`` drops the base's ``input_torque_nm``,
which only checked the base's load): the records are exactly what
:meth:`Recipe.scenario_file` writes, a plain scenario file over the base, and
``gearmon simulate`` of that file gives the same record.

Errors (:class:`gearmon.errors.DatasetError`) name the recipe, the key and the allowed values:
unknown paths and keys, ranges outside a key's allowed range, empty grids and choices.
"""

from __future__ import annotations

import copy
import dataclasses
import hashlib
import itertools
import math
import re
import zlib
from collections.abc import Mapping
from dataclasses import dataclass, field
from importlib import resources
from pathlib import Path
from typing import Any

import numpy as np
import tomli_w

from gearmon.errors import DatasetError, GearmonError, nearest
from gearmon.simulator import sections
from gearmon.simulator.scenario import (
    Scenario,
    merge_tables,
    read_toml,
    scenario_from_dict,
    scenario_tables,
)

__all__ = [
    "DEFAULT_GROUP_BY",
    "DRAW_KINDS",
    "FORMATS",
    "Recipe",
    "Stratum",
    "available_recipes",
    "find_recipe",
    "load_recipe",
    "recipe_dir",
    "record_seed",
]

#: the draw kinds a ``vary`` value may be (besides a fixed value)
DRAW_KINDS = ("uniform", "loguniform", "integers", "choice", "grid", "present")
#: signal shard formats
FORMATS = ("npy", "parquet")
DTYPES = ("float32", "float64")
#: cross-validation bins when a recipe gives no ``[group_by]``: 100 rpm (a gear pair's or a
#: bearing rig's shaft) x 50 N m x 5 %
#: fluctuation (the datasets issue); bins over paths the recipe does not vary are left out
DEFAULT_GROUP_BY = {
    "operation.input_speed_rpm": 100.0,
    "bearing_rig.shaft_speed_rpm": 100.0,
    "operation.load_torque_nm": 50.0,
    "load.amplitude_nm / operation.load_torque_nm": 0.05,
}
TOP_KEYS = (
    "name",
    "description",
    "scenario",
    "seed",
    "shard_records",
    "format",
    "dtype",
    "group_by",
    "vary",
    "stratum",
)
_PATH = re.compile(
    r"^(?P<table>[a-z_]+)(?:\[(?P<index>\d+)\])?(?:\.(?P<key>[a-z_0-9]+))?(?:\.(?P<sub>[a-z_0-9]+))?$"
)
_SUFFIX = ".toml"


# ---------------------------------------------------------------- paths
@dataclass(frozen=True)
class _Path:
    """A parsed scenario path: ``table[index].key.sub``."""

    text: str
    table: str
    index: int | None
    key: str | None
    sub: str | None
    spec: Any  # KeySpec of the leaf key, or None for a table or sub-table

    @property
    def is_table(self) -> bool:
        """Whether the path names a whole table or sub-table (not one key)."""
        return self.spec is None


def _parse_path(text: str, where: str) -> _Path:
    m = _PATH.match(text)
    if not m:
        raise DatasetError(
            f"{where}: {text!r} is not a scenario path (table.key, table[i].key, table.key.sub)"
        )
    table, index, key_, sub = m["table"], m["index"], m["key"], m["sub"]
    tspec = sections.table_spec(table)
    if tspec is None:
        names = [s.name for s in sections.table_specs()]
        hint = nearest(table, names)
        extra = f" (did you mean {hint!r}?)" if hint else ""
        raise DatasetError(f"{where}: {text!r}: unknown scenario table {table!r}{extra}")
    if index is not None and tspec.form == "table":
        raise DatasetError(f"{where}: {text!r}: [{table}] is one table, not an array: no [i]")
    if tspec.form == "array" and key_ is not None and index is None:
        raise DatasetError(f"{where}: {text!r}: [[{table}]] is an array: write {table}[i].{key_}")
    if key_ is None:
        return _Path(text, table, None if index is None else int(index), None, None, None)
    specs = dict((f.name, s) for f, s in sections.key_specs(tspec.cls))
    if key_ not in specs:
        hint = nearest(key_, specs)
        extra = f" (did you mean {hint!r}?)" if hint else ""
        raise DatasetError(f"{where}: {text!r}: unknown key {key_!r} in [{table}]{extra}")
    spec = specs[key_]
    if sub is None:
        leaf = None if spec.kind == "table" else spec
        return _Path(text, table, None if index is None else int(index), key_, None, leaf)
    if spec.kind != "table" or spec.subtable is None:
        raise DatasetError(f"{where}: {text!r}: {table}.{key_} is a value, not a sub-table")
    subspecs = dict((f.name, s) for f, s in sections.key_specs(spec.subtable))
    if sub not in subspecs:
        hint = nearest(sub, subspecs)
        extra = f" (did you mean {hint!r}?)" if hint else ""
        raise DatasetError(f"{where}: {text!r}: unknown key {sub!r} in [{table}.{key_}]{extra}")
    return _Path(text, table, None if index is None else int(index), key_, sub, subspecs[sub])


# ---------------------------------------------------------------- draws
@dataclass(frozen=True)
class _Draw:
    """One ``vary`` entry: a fixed value or a draw of one kind."""

    path: _Path
    kind: str  # "fixed" or one of DRAW_KINDS
    args: Any
    weights: tuple[float, ...] | None = None
    times: _Path | None = None

    @property
    def stream(self) -> int:
        """The path's stream number in every record's seed sequence (a fixed hash)."""
        return zlib.crc32(self.path.text.encode())


def _parse_draw(path: _Path, value: Any, where: str) -> _Draw:
    name = f"{where} {path.text!r}"
    if not isinstance(value, Mapping):
        if path.is_table and not isinstance(value, list | Mapping):
            raise DatasetError(f"{name} names a table: give a table, a list of tables or a draw")
        if path.spec is not None:
            _check_fixed(path, value, name)
        return _Draw(path, "fixed", copy.deepcopy(value))
    if path.is_table and not any(k in value for k in DRAW_KINDS):
        return _Draw(path, "fixed", copy.deepcopy(dict(value)))
    kinds = [k for k in value if k in DRAW_KINDS]
    extra = [k for k in value if k not in (*DRAW_KINDS, "weights", "times")]
    if extra:
        hint = nearest(extra[0], [*DRAW_KINDS, "weights", "times"])
        more = f" (did you mean {hint!r}?)" if hint else ""
        raise DatasetError(
            f"{name}: unknown draw key {extra[0]!r}{more}; draws: {', '.join(DRAW_KINDS)}"
        )
    if len(kinds) != 1:
        raise DatasetError(
            f"{name}: give exactly one of {', '.join(DRAW_KINDS)}, got {kinds or 'none'}"
        )
    kind = kinds[0]
    args = value[kind]
    if kind == "present":
        if not path.is_table:
            raise DatasetError(f"{name}: present applies to a table or sub-table, not to a key")
        if isinstance(args, bool) or not isinstance(args, int | float) or not 0.0 <= args <= 1.0:
            raise DatasetError(f"{name}: present must be a probability in [0, 1], got {args!r}")
        args = float(args)
    elif path.is_table:
        raise DatasetError(f"{name} names a table: only present or a fixed table applies")
    elif kind in ("uniform", "loguniform", "integers"):
        if not (isinstance(args, list) and len(args) == 2 and all(_is_number(a) for a in args)):
            raise DatasetError(f"{name}: {kind} must be [low, high] (two numbers), got {args!r}")
        lo, hi = float(args[0]), float(args[1])
        if not lo <= hi or (kind != "integers" and lo == hi):
            raise DatasetError(f"{name}: {kind} needs low < high, got [{lo:g}, {hi:g}]")
        if kind == "loguniform" and lo <= 0:
            raise DatasetError(f"{name}: loguniform needs 0 < low, got {lo:g}")
        if kind == "integers" and (lo != int(lo) or hi != int(hi)):
            raise DatasetError(f"{name}: integers must be [low, high] whole numbers, got {args!r}")
        args = (int(lo), int(hi)) if kind == "integers" else (lo, hi)
    elif kind in ("choice", "grid"):
        if not isinstance(args, list) or not args:
            raise DatasetError(f"{name}: {kind} must be a non-empty list of values, got {args!r}")
        args = tuple(copy.deepcopy(args))
    weights = value.get("weights")
    if weights is not None:
        if kind != "choice":
            raise DatasetError(f"{name}: weights apply to choice only")
        if (
            not isinstance(weights, list)
            or len(weights) != len(args)
            or not all(_is_number(w) and w >= 0 for w in weights)
            or not sum(weights) > 0
        ):
            raise DatasetError(
                f"{name}: weights must be {len(args)} numbers >= 0 with a positive sum, got {weights!r}"
            )
        weights = tuple(float(w) / sum(weights) for w in weights)
    times = value.get("times")
    times_path = None
    if times is not None:
        if kind not in ("uniform", "loguniform", "integers", "choice", "grid"):
            raise DatasetError(f"{name}: times applies to a numeric draw")
        if not isinstance(times, str):
            raise DatasetError(f"{name}: times must name a scenario path, got {times!r}")
        times_path = _parse_path(times, f"{name} times")
        if times_path.is_table:
            raise DatasetError(f"{name}: times must name a key, got the table {times!r}")
    draw = _Draw(path, kind, args, weights, times_path)
    if times_path is None:
        _check_support(draw, name)
    return draw


def _is_number(v: Any) -> bool:
    return isinstance(v, int | float) and not isinstance(v, bool) and math.isfinite(v)


def _check_fixed(path: _Path, value: Any, name: str) -> None:
    spec = path.spec
    values = value if (spec.items is not None and isinstance(value, list)) else [value]
    for v in values:
        if isinstance(v, list | Mapping) and spec.kind != "any":
            raise DatasetError(f"{name} must be a {spec.kind} value, got {value!r}")
        if spec.kind != "any" and v is not None:
            try:
                sections.check_value(path.text, spec, v, DatasetError)
            except GearmonError as exc:
                raise DatasetError(f"{name}: {exc}") from None


def _check_support(draw: _Draw, name: str) -> None:
    """The values a draw can take lie in its key's allowed range (an impossible range is an
    error before any record is made)."""
    spec = draw.path.spec
    if spec is None or spec.kind == "any":
        return
    if draw.kind in ("uniform", "loguniform"):
        lo, hi = draw.args
        # [low, high): high itself is never drawn
        candidates = [lo, float(np.nextafter(hi, lo))]
    elif draw.kind == "integers":
        candidates = list(draw.args)
    else:
        candidates = list(draw.args)
    for v in candidates:
        try:
            sections.check_value(draw.path.text, spec, v, DatasetError)
        except GearmonError as exc:
            raise DatasetError(f"{name} {draw.kind} {list(draw.args)}: {exc}") from None


def _draw_value(d: _Draw, rng: np.random.Generator, grid_value: Any) -> Any:
    if d.kind == "fixed":
        return copy.deepcopy(d.args)
    if d.kind == "grid":
        return copy.deepcopy(grid_value)
    if d.kind == "uniform":
        return float(rng.uniform(d.args[0], d.args[1]))
    if d.kind == "loguniform":
        return float(math.exp(rng.uniform(math.log(d.args[0]), math.log(d.args[1]))))
    if d.kind == "integers":
        return int(rng.integers(d.args[0], d.args[1], endpoint=True))
    if d.kind == "choice":
        i = int(rng.choice(len(d.args), p=None if d.weights is None else list(d.weights)))
        return copy.deepcopy(d.args[i])
    if d.kind == "present":
        return bool(rng.random() < d.args)
    raise AssertionError(d.kind)  # pragma: no cover - parse_draw admits only these


# ---------------------------------------------------------------- recipes
@dataclass(frozen=True)
class Stratum:
    """One ``[[stratum]]``: a name, its record count and its draws (the recipe's ``vary`` with
    the stratum's own entries in place of the recipe's)."""

    name: str
    n_records: int
    draws: tuple[_Draw, ...]
    start: int  # index of its first record

    @property
    def grid(self) -> list[tuple]:
        """The points of the Cartesian product of its grids (one empty point without grids)."""
        grids = [d.args for d in self.draws if d.kind == "grid"]
        return list(itertools.product(*grids))


@dataclass(frozen=True)
class Recipe:
    """A validated dataset recipe (module docstring): read with :func:`load_recipe`.

    Attributes
    ----------
    name, description : str
    path : Path
        The recipe file.
    text : str
        Its text; ``sha256`` is its hash (a dataset records both).
    base_path : Path
        The base scenario file.
    seed : int
        The master seed.
    shard_records : int
        Records per shard file.
    format, dtype : str
        Shard format (:data:`FORMATS`) and sample type.
    group_by : dict
        Cross-validation bin widths by path (or ``"a / b"`` ratio of two paths).
    strata : tuple of Stratum
    """

    name: str
    path: Path
    text: str
    base_path: Path
    seed: int
    shard_records: int
    format: str
    dtype: str
    group_by: Mapping[str, float]
    strata: tuple[Stratum, ...]
    description: str = ""
    _base: Mapping[str, Any] = field(default_factory=dict, repr=False)

    @property
    def sha256(self) -> str:
        """SHA-256 of the recipe's text (its base scenario's text is hashed too:
        :meth:`identity`)."""
        return hashlib.sha256(self.text.encode()).hexdigest()

    @property
    def n_records(self) -> int:
        """Records of the whole recipe (the sum over the strata)."""
        return sum(s.n_records for s in self.strata)

    @property
    def paths(self) -> list[str]:
        """Every varied path, recipe order, each once."""
        seen: dict[str, None] = {}
        for s in self.strata:
            for d in s.draws:
                seen.setdefault(d.path.text, None)
        return list(seen)

    def identity(self) -> dict[str, Any]:
        """What makes two datasets the same: the recipe's and the base scenario's hashes."""
        base = hashlib.sha256(self.base_path.read_bytes()).hexdigest()
        return {"recipe_sha256": self.sha256, "base_scenario_sha256": base}

    def stratum_of(self, index: int) -> Stratum:
        """The stratum record ``index`` belongs to."""
        self._check_index(index)
        for s in self.strata:
            if index < s.start + s.n_records:
                return s
        raise AssertionError(index)  # pragma: no cover

    def _check_index(self, index: int) -> None:
        if isinstance(index, bool) or not isinstance(index, int | np.integer):
            raise DatasetError(f"record index must be an integer, got {index!r}")
        if not 0 <= index < self.n_records:
            raise DatasetError(
                f"record index must be in [0, {self.n_records - 1}] for recipe {self.name!r}, got {index}"
            )

    def select(self, limit: int | None = None) -> np.ndarray:
        """The record indices of a run: all, or ``limit`` of them taken from every stratum in
        proportion (the first records of each, so a limited run's records are those of the full
        run)."""
        if limit is None or limit >= self.n_records:
            return np.arange(self.n_records)
        if isinstance(limit, bool) or not isinstance(limit, int) or limit < 1:
            raise DatasetError(f"limit must be an integer in [1, {self.n_records}], got {limit!r}")
        # largest remainders: counts proportional to the strata, summing to limit
        exact = np.array([s.n_records * limit / self.n_records for s in self.strata])
        counts = np.floor(exact).astype(int)
        order = np.argsort(-(exact - counts), kind="stable")
        counts[order[: limit - counts.sum()]] += 1
        return np.concatenate(
            [s.start + np.arange(c) for s, c in zip(self.strata, counts, strict=True)]
        )

    def values(self, index: int) -> dict[str, Any]:
        """Record ``index``'s value of every varied path (``present`` paths as true/false)."""
        stratum = self.stratum_of(index)
        j = index - stratum.start
        grid = stratum.grid
        point = iter(grid[j % len(grid)])
        out: dict[str, Any] = {}
        pending: list[_Draw] = []
        for d in stratum.draws:
            rng = np.random.default_rng(
                np.random.SeedSequence(self.seed, spawn_key=(int(index), d.stream))
            )
            out[d.path.text] = _draw_value(d, rng, next(point) if d.kind == "grid" else None)
            if d.times is not None:
                pending.append(d)
        for d in pending:
            other = self._value_of(d.times.text, out)
            if not _is_number(other):
                raise DatasetError(
                    f"recipe {self.name!r}: {d.path.text!r} times {d.times.text!r}: "
                    f"{d.times.text!r} is {other!r}, not a number"
                )
            out[d.path.text] = out[d.path.text] * other
        return out

    def _value_of(self, path: str, drawn: Mapping[str, Any]) -> Any:
        if path in drawn:
            return drawn[path]
        p = _parse_path(path, f"recipe {self.name!r}")
        table = self._base.get(p.table)
        if isinstance(table, list):
            table = table[p.index or 0] if len(table) > (p.index or 0) else None
        value = None if table is None else table.get(p.key)
        if p.sub is not None and isinstance(value, Mapping):
            value = value.get(p.sub)
        if value is None:  # the key's default
            spec = sections.table_spec(p.table)
            default = next(f.default for f in dataclasses.fields(spec.cls) if f.name == p.key)
            value = default if p.sub is None else None
        return value

    def overrides(self, index: int) -> dict[str, Any]:
        """The tables record ``index`` writes over the base scenario (plain TOML values).

        Single tables carry only the keys the recipe sets; ``[[array]]`` tables are written
        whole (a scenario file replaces a base's arrays), the base's tables with the drawn keys
        in place.
        """
        return self._overrides(index, self.values(index))

    def _overrides(self, index: int, values: Mapping[str, Any]) -> dict[str, Any]:
        stratum = self.stratum_of(index)
        over: dict[str, Any] = {}
        absent: list[_Path] = []
        for d in stratum.draws:
            p, v = d.path, values[d.path.text]
            if d.kind == "present":
                if not v:
                    absent.append(p)
                continue
            _set(over, self._base, p, v)
        if "sensor.seed" not in values:
            sensor = over.setdefault("sensor", {})
            sensor["seed"] = record_seed(self.seed, index)
        for p in absent:
            _remove(over, p)
        return over

    def scenario(self, index: int) -> Scenario:
        """Record ``index``'s scenario: the base with :meth:`overrides` merged in."""
        return self._scenario(index, self.values(index), f"record {index}")

    def _scenario(self, index: int, values: Mapping[str, Any], what: str) -> Scenario:
        tables = merge_tables(dict(self._base), self._overrides(index, values))
        tables["name"] = f"{self.name}-{index:06d}"
        try:
            return scenario_from_dict(tables, name=tables["name"], path=None)
        except GearmonError as exc:
            raise DatasetError(f"recipe {self.name!r} {what}: {exc}") from None

    def scenario_file(self, index: int) -> str:
        """Record ``index`` as a plain scenario file (TOML text): ``base`` = the recipe's base
        scenario (absolute path) and :meth:`overrides`. ``gearmon simulate`` of it gives the
        record."""
        doc = {
            "base": str(self.base_path),
            "name": f"{self.name}-{index:06d}",
            "description": f"record {index} of dataset recipe {self.name!r} ({self.path.name})",
            **self.overrides(index),
        }
        return tomli_w.dumps(doc)

    def group(self, values: Mapping[str, Any]) -> str:
        """The cross-validation group of a record's varied values: its bin of every
        ``group_by`` entry, as text (``"operation.input_speed_rpm=14|..."``)."""
        parts = []
        for key_, width in self.group_by.items():
            if "/" in key_:
                a, b = (x.strip() for x in key_.split("/"))
                v = _scalar(self._value_of(a, values)) / _scalar(self._value_of(b, values))
            else:
                v = _scalar(self._value_of(key_, values))
            parts.append(f"{key_}={math.floor(v / width)}")
        return "|".join(parts) or "all"  # no bins: one group


def _scalar(v: Any) -> float:
    """A number of a path's value: the mean of a [start, end] pair (a run-up's speed)."""
    if isinstance(v, list | tuple):
        return float(np.mean(v))
    if v is None:
        return 0.0
    return float(v)


def _set(over: dict, base: Mapping, p: _Path, value: Any) -> None:
    tspec = sections.table_spec(p.table)
    base_value = base.get(p.table)
    if p.key is None and p.index is None:  # a whole table: crack = [] or sensor = {...}
        over[p.table] = copy.deepcopy(value)
        return
    as_list = tspec.form == "array" or p.index is not None or isinstance(base_value, list)
    if as_list:
        items = over.get(p.table)
        if items is None:
            if isinstance(base_value, Mapping):
                items = [copy.deepcopy(dict(base_value))]
            else:
                items = copy.deepcopy(list(base_value or []))
            over[p.table] = items
        i = p.index or 0
        if i > len(items):
            raise DatasetError(
                f"{p.text!r}: [[{p.table}]] #{i + 1} needs #{len(items) + 1} first "
                f"(the base and the recipe give {len(items)})"
            )
        if i == len(items):
            items.append({})
        table = items[i]
    else:
        table = over.setdefault(p.table, {})
    if p.key is None:  # table[i] = {...}: the whole table
        table.clear()
        table.update(copy.deepcopy(value))
        return
    if p.sub is None:
        table[p.key] = (
            copy.deepcopy(value)
            if not isinstance(value, Mapping)
            else _merged(table.get(p.key), value)
        )
    else:
        sub = table.get(p.key)
        sub = dict(sub) if isinstance(sub, Mapping) else {}
        sub[p.sub] = copy.deepcopy(value)
        table[p.key] = sub


def _merged(old: Any, new: Mapping) -> dict:
    out = dict(old) if isinstance(old, Mapping) else {}
    out.update(copy.deepcopy(dict(new)))
    return out


def _remove(over: dict, p: _Path) -> None:
    """Drop a table or sub-table a ``present`` draw left out."""
    target = over.get(p.table)
    if p.key is None and p.index is None:
        over.pop(p.table, None)
        return
    if isinstance(target, list):
        i = p.index or 0
        if p.key is None:
            if i < len(target):
                del target[i]
            return
        target = target[i] if i < len(target) else None
    if isinstance(target, dict):
        target.pop(p.key, None)


# ---------------------------------------------------------------- files
def _library() -> Path:
    inside = resources.files("gearmon") / "dataset_recipes"
    if inside.is_dir():
        return Path(str(inside))
    return Path(__file__).resolve().parents[2] / "datasets"


def recipe_dir() -> Path:
    """The directory of the recipes that ship with gearmon (``datasets/`` of the repository,
    installed as ``gearmon/dataset_recipes``)."""
    return _library()


def available_recipes() -> list[str]:
    """Names of the recipes in the library (``load_recipe`` accepts each)."""
    root = recipe_dir()
    return sorted(p.stem for p in root.glob("*.toml")) if root.is_dir() else []


def find_recipe(path_or_name: str | Path) -> Path:
    """A recipe given by path or by library name (``"crack_severity"``, ``"demo"``)."""
    p = Path(path_or_name)
    if p.is_file():
        return p
    stem = p.name[: -len(_SUFFIX)] if p.name.endswith(_SUFFIX) else p.name
    names = available_recipes()
    if str(path_or_name) in (stem, f"{stem}{_SUFFIX}") and stem in names:
        return recipe_dir() / f"{stem}{_SUFFIX}"
    if p.exists():
        raise DatasetError(f"recipe {str(p)!r} is not a regular file")
    hint = nearest(stem, names)
    extra = f" (did you mean {hint!r}?)" if hint else ""
    raise DatasetError(
        f"recipe {str(path_or_name)!r} is neither a file nor in the library{extra}; "
        f"library: {', '.join(names) or 'empty'}"
    )


def record_seed(seed: int, index: int) -> int:
    """Record ``index``'s ``[sensor] seed`` under master seed ``seed``: 63 bits of
    ``SeedSequence(seed, spawn_key=(index,))``."""
    state = np.random.SeedSequence(seed, spawn_key=(int(index),)).generate_state(2, np.uint32)
    return int((int(state[0]) << 32 | int(state[1])) & ((1 << 63) - 1))


def _int(data: Mapping, key_: str, default: Any, low: int, high: int, where: str) -> int:
    v = data.get(key_, default)
    if isinstance(v, bool) or not isinstance(v, int) or not low <= v <= high:
        raise DatasetError(f"{where}: {key_} must be an integer in [{low}, {high}], got {v!r}")
    return int(v)


def _word(data: Mapping, key_: str, default: str, choices: tuple[str, ...], where: str) -> str:
    v = data.get(key_, default)
    if v not in choices:
        raise DatasetError(f"{where}: {key_} must be one of {', '.join(choices)}, got {v!r}")
    return str(v)


def _draws(table: Any, where: str) -> dict[str, _Draw]:
    if table is None:
        return {}
    if not isinstance(table, Mapping):
        raise DatasetError(f"{where} must be a table of scenario paths, got {table!r}")
    return {str(k): _parse_draw(_parse_path(str(k), where), v, where) for k, v in table.items()}


def load_recipe(path_or_name: str | Path) -> Recipe:
    """Read and validate a recipe (module docstring), by path or library name.

    Every path and draw is checked against the scenario tables' key metadata, and the first
    record of every stratum is built, so a recipe that loads makes records.

    Examples
    --------
    >>> r = load_recipe("demo")
    >>> r.n_records, [s.name for s in r.strata]
    (160, ['none_healthy', 'none_crack', 'incipient', 'moderate', 'severe'])
    """
    path = find_recipe(path_or_name)
    try:
        data = read_toml(path)
    except GearmonError as exc:
        raise DatasetError(str(exc)) from None
    text = path.read_text(encoding="utf-8")
    where = f"recipe {path.name}"
    for k in data:
        if k not in TOP_KEYS:
            hint = nearest(k, TOP_KEYS)
            extra = f" (did you mean {hint!r}?)" if hint else ""
            raise DatasetError(f"{where}: unknown key {k!r}{extra}; keys: {', '.join(TOP_KEYS)}")
    base_name = data.get("scenario")
    if not isinstance(base_name, str):
        raise DatasetError(
            f"{where}: scenario must name the base scenario (a file beside the recipe or a library name)"
        )
    beside = path.parent / base_name
    try:
        base_path, base = scenario_tables(beside if beside.is_file() else base_name)
        base_path = base_path.resolve()
        scenario_from_dict(base, name=base_path.stem, path=base_path)
    except GearmonError as exc:
        raise DatasetError(f"{where}: base scenario: {exc}") from None
    seed = _int(data, "seed", None, 0, 2**63 - 1, where)
    shard = _int(data, "shard_records", 100, 1, 100_000, where)
    fmt = _word(data, "format", "npy", FORMATS, where)
    dtype = _word(data, "dtype", "float32", DTYPES, where)
    name = data.get("name", path.stem)
    if not isinstance(name, str) or not re.fullmatch(r"[A-Za-z0-9_.-]+", name):
        raise DatasetError(f"{where}: name must be letters, digits, _ . -, got {name!r}")
    common = _draws(data.get("vary"), f"{where} [vary]")
    raw_strata = data.get("stratum")
    if raw_strata is None:
        raw_strata = [{"name": "all"}]
    if not isinstance(raw_strata, list) or not all(isinstance(s, Mapping) for s in raw_strata):
        raise DatasetError(f"{where}: write [[stratum]] tables")
    strata = []
    start = 0
    names: set[str] = set()
    for k, raw in enumerate(raw_strata):
        sw = f"{where} [[stratum]] #{k + 1}"
        for key_ in raw:
            if key_ not in ("name", "n_records", "vary"):
                hint = nearest(key_, ("name", "n_records", "vary"))
                extra = f" (did you mean {hint!r}?)" if hint else ""
                raise DatasetError(
                    f"{sw}: unknown key {key_!r}{extra}; keys: name, n_records, vary"
                )
        sname = raw.get("name", f"stratum_{k + 1}")
        if not isinstance(sname, str) or sname in names:
            raise DatasetError(f"{sw}: name must be a text unique among the strata, got {sname!r}")
        names.add(sname)
        own = _draws(raw.get("vary"), f"{sw} vary")
        # a stratum that sets a whole table (crack = []) replaces the recipe's draws inside it
        whole = [d.path for d in own.values() if d.path.key is None]
        draws = {
            k: d
            for k, d in common.items()
            if not any(
                d.path.table == w.table and (w.index is None or d.path.index == w.index)
                for w in whole
            )
        }
        draws.update(own)
        points = math.prod(len(d.args) for d in draws.values() if d.kind == "grid")
        n = raw.get("n_records", points if any(d.kind == "grid" for d in draws.values()) else None)
        if n is None:
            raise DatasetError(f"{sw}: n_records is required (no grid gives a count)")
        n = _int({"n_records": n}, "n_records", None, 1, 10_000_000, sw)
        strata.append(Stratum(sname, n, tuple(draws.values()), start))
        start += n
    group_by = data.get("group_by")
    if group_by is None:
        varied = {d.path.text for s in strata for d in s.draws if d.kind != "fixed"}
        group_by = {k: w for k, w in DEFAULT_GROUP_BY.items() if k.split("/")[0].strip() in varied}
    if not isinstance(group_by, Mapping):
        raise DatasetError(f"{where}: [group_by] must map scenario paths to bin widths")
    for k, w in group_by.items():
        for part in str(k).split("/"):
            _parse_path(part.strip(), f"{where} [group_by]")
        if not _is_number(w) or w <= 0:
            raise DatasetError(
                f"{where} [group_by] {k!r} must be a bin width in (0, inf), got {w!r}"
            )
    recipe = Recipe(
        name=name,
        path=path.resolve(),
        text=text,
        base_path=base_path,
        seed=seed,
        shard_records=shard,
        format=fmt,
        dtype=dtype,
        group_by={str(k): float(w) for k, w in group_by.items()},
        strata=tuple(strata),
        description=str(data.get("description", "")),
        _base=base,
    )
    for s in recipe.strata:  # a recipe that loads makes records: try one of each stratum
        _check_removable(recipe, s)
        recipe.scenario(s.start)
        recipe.group(recipe.values(s.start))
        _check_extremes(recipe, s)
    return recipe


def _check_extremes(recipe: Recipe, stratum: Stratum) -> None:
    """Build the stratum's first record with each draw at each end of its range (or each of its
    choices) in turn: a range the scenario refuses somewhere (a tooth beyond the pair's teeth)
    is an error now, not in a worker an hour later."""
    first = recipe.values(stratum.start)
    for d in stratum.draws:
        if d.times is not None or d.kind in ("fixed", "present"):
            continue
        if d.kind in ("uniform", "loguniform"):
            ends = [d.args[0], float(np.nextafter(d.args[1], d.args[0]))]
        elif all(_is_number(a) for a in d.args):
            ends = [min(d.args), max(d.args)]
        else:
            ends = list({repr(a): a for a in d.args}.values())
        for v in ends:
            values = {**first, d.path.text: v}
            recipe._scenario(
                stratum.start, values, f"stratum {stratum.name!r} {d.path.text!r} = {v!r}"
            )


def _check_removable(recipe: Recipe, stratum: Stratum) -> None:
    for d in stratum.draws:
        if d.kind != "present":
            continue
        p = d.path
        table = recipe._base.get(p.table)
        if isinstance(table, list):
            table = table[p.index or 0] if len(table) > (p.index or 0) else None
        present = (
            table is not None if p.key is None else isinstance(table, Mapping) and p.key in table
        )
        if present:
            raise DatasetError(
                f"recipe {recipe.path.name}: {p.text!r} present: the base scenario "
                f"{recipe.base_path.name} sets it, so a record cannot leave it out; "
                "remove it from the base"
            )
