"""Scenario files: TOML in, validated frozen dataclasses out.

A scenario file describes one simulated case. Each TOML table maps to a frozen dataclass whose
field names are exactly the table's keys, so the file and the Python API read the same::

    [gear_pair]            -> GearPair(**table)
    [stiffness]            -> StiffnessOptions(**table)
    [[crack]]              -> Crack(**table), zero or more
    [operation], [load], [sensor], [dynamics], ... -> the dynamics sections
    [bearing] or [[bearing]] -> Bearing(**table), or a tuple of one or two (one per gear)

Rules, the same for every table:

- an unknown key is rejected, naming the nearest valid key;
- a missing required key is rejected, naming it;
- TOML arrays become tuples;
- values are checked by the dataclass itself (``__post_init__``), with messages that name the
  parameter, the value and the allowed range;
- a top-level ``base = "other.toml"`` loads that file first and the tables of this file
  override it key by key (``[[crack]]`` and ``[[bearing]]`` arrays are replaced, not merged; a
  ``[bearing]`` table over a base's ``[[bearing]]`` array is an error); paths written in a
  file (``base`` and any key ending in ``_file``) resolve relative to that file.

Scenario files ship inside the package (``simulator/scenarios/`` of the repository, installed as
``gearmon/scenarios``), so :func:`load_scenario` finds them by name (``"healthy"``) as well as
by path.
"""

from __future__ import annotations

import dataclasses
import importlib
import tomllib
from collections.abc import Mapping
from dataclasses import dataclass, field
from importlib import resources
from pathlib import Path
from typing import Any

from gearmon.errors import ScenarioError, check_choice, nearest

#: table name -> (module, class). Imported lazily so a table's module is loaded only if used.
SECTION_TYPES: dict[str, tuple[str, str]] = {
    "gear_pair": ("gearmon.simulator.geometry", "GearPair"),
    "stiffness": ("gearmon.simulator.scenario", "StiffnessOptions"),
    "operation": ("gearmon.simulator.dynamics_config", "Operation"),
    "load": ("gearmon.simulator.dynamics_config", "Load"),
    "sensor": ("gearmon.simulator.dynamics_config", "Sensor"),
    "dynamics": ("gearmon.simulator.dynamics_config", "Dynamics"),
    "shaft_crack": ("gearmon.simulator.dynamics_config", "ShaftCrack"),
    "backlash": ("gearmon.simulator.dynamics_config", "Backlash"),
    "bearing": ("gearmon.simulator.bearings", "Bearing"),
}
#: tables written as TOML arrays of tables (``[[crack]]``) -> (module, class)
ARRAY_SECTION_TYPES: dict[str, tuple[str, str]] = {
    "crack": ("gearmon.simulator.cracks", "Crack"),
}
#: tables of SECTION_TYPES that may also be written as an array of tables, with at most this
#: many entries: ``[[bearing]]`` puts a bearing on each gear (the section is then a tuple)
TABLE_OR_ARRAY: dict[str, int] = {"bearing": 2}
#: top-level keys that are not tables
TOP_LEVEL_KEYS = ("base", "description", "name")

_SUFFIX = ".toml"


@dataclass(frozen=True)
class StiffnessOptions:
    """The ``[stiffness]`` table: how the time-varying mesh stiffness is computed.

    Parameters
    ----------
    method : {"A", "B"}
        ``"A"``: traditional potential energy method (Yang & Lin 1987; Tian 2004), the tooth
        integrated from max(rb, rf). ``"B"``: seed 000/001's modification, adding the straight
        segment between root and base circle where rb > rf. Default ``"B"`` (the seeds' method).
    calibration : {"none", "iso6336"}
        ``"iso6336"`` scales healthy and cracked TVMS by one factor c_gamma b / k_mean(healthy)
        (ISO 6336-1:2006 method B). Default ``"none"``.
    coupling : bool
        Tooth-to-tooth coupling of the fillet-foundation deflection in the double-contact zone
        (seed 002 section 3). Default ``False``.
    """

    method: str = "B"
    calibration: str = "none"
    coupling: bool = False

    def __post_init__(self) -> None:
        check_choice("[stiffness] method", self.method, ("A", "B"), error=ScenarioError)
        check_choice(
            "[stiffness] calibration", self.calibration, ("none", "iso6336"), error=ScenarioError
        )
        if not isinstance(self.coupling, bool):
            raise ScenarioError(
                f"[stiffness] coupling must be true or false, got {self.coupling!r}"
            )


@dataclass(frozen=True)
class Scenario:
    """A validated scenario: the gear pair, how its stiffness is computed, its faults.

    Attributes
    ----------
    name : str
        The file's stem, or the ``name`` key.
    gear_pair : GearPair
        The ``[gear_pair]`` table.
    stiffness : StiffnessOptions
        The ``[stiffness]`` table (defaults when absent).
    cracks : tuple of Crack
        The ``[[crack]]`` tables, in file order.
    sections : dict
        Every other table, validated, by table name (``"operation"``, ``"sensor"`` ...).
    tables : dict
        The merged raw tables as read (after ``base``), for the record's metadata.
    path : Path or None
        The file the scenario came from.
    description : str
        The ``description`` key, if any.
    """

    name: str
    gear_pair: Any
    stiffness: StiffnessOptions
    cracks: tuple[Any, ...]
    sections: Mapping[str, Any] = field(default_factory=dict)
    tables: Mapping[str, Any] = field(default_factory=dict)
    path: Path | None = None
    description: str = ""

    def __getattr__(self, name: str) -> Any:
        # optional tables read as attributes: scenario.operation, scenario.sensor, ... (None when
        # the file has no such table). Only called for names that are not dataclass fields.
        if name.startswith("_"):
            raise AttributeError(name)
        known = set(SECTION_TYPES) | set(ARRAY_SECTION_TYPES)
        if name in known:
            return self.sections.get(name)
        raise AttributeError(f"Scenario has no attribute {name!r}")

    def replace(self, **changes: Any) -> Scenario:
        """A copy with some fields or sections replaced (``cracks=(...)``, ``sensor=Sensor(...)``)."""
        fields = {f.name for f in dataclasses.fields(self)}
        direct = {k: v for k, v in changes.items() if k in fields}
        other = {k: v for k, v in changes.items() if k not in fields}
        for key in other:
            if key not in SECTION_TYPES:
                raise ScenarioError(f"unknown scenario section {key!r}")
        sections = {**self.sections, **other}
        return dataclasses.replace(self, sections=sections, **direct)

    def to_dict(self) -> dict[str, Any]:
        """Every table with every key, defaults filled in, as plain Python values (for metadata)."""
        out: dict[str, Any] = {"name": self.name}
        if self.description:
            out["description"] = self.description
        out["gear_pair"] = _as_plain(self.gear_pair)
        out["stiffness"] = _as_plain(self.stiffness)
        out["crack"] = [_as_plain(c) for c in self.cracks]
        for key, value in self.sections.items():
            if key in ("gear_pair", "stiffness"):
                continue
            out[key] = _as_plain(value)
        return out


def _as_plain(obj: Any) -> Any:
    if dataclasses.is_dataclass(obj) and not isinstance(obj, type):
        return {f.name: _as_plain(getattr(obj, f.name)) for f in dataclasses.fields(obj)}
    if isinstance(obj, tuple | list):
        return [_as_plain(v) for v in obj]
    if isinstance(obj, Mapping):
        return {k: _as_plain(v) for k, v in obj.items()}
    return obj


def _class(spec: tuple[str, str]) -> type:
    module, name = spec
    return getattr(importlib.import_module(module), name)


def _to_tuples(value: Any) -> Any:
    if isinstance(value, list):
        return tuple(_to_tuples(v) for v in value)
    return value


def build_section(cls: type, table: Mapping[str, Any], where: str) -> Any:
    """Instantiate dataclass ``cls`` from a TOML table, rejecting unknown and missing keys.

    Parameters
    ----------
    cls : type
        A dataclass whose field names are the table's keys.
    table : mapping
        The TOML table.
    where : str
        How to name the table in messages (``"[gear_pair]"``, ``"[[crack]] #2"``).
    """
    if not isinstance(table, Mapping):
        raise ScenarioError(f"{where} must be a table, got {table!r}")
    fields = {f.name: f for f in dataclasses.fields(cls) if f.init}
    for key in table:
        if key not in fields:
            hint = nearest(key, fields)
            extra = f" (did you mean {hint!r}?)" if hint else ""
            valid = ", ".join(fields)
            raise ScenarioError(f"unknown key {key!r} in {where}{extra}; valid keys: {valid}")
    for name, f in fields.items():
        required = f.default is dataclasses.MISSING and f.default_factory is dataclasses.MISSING
        if required and name not in table:
            raise ScenarioError(f"{where} is missing required key {name!r}")
    kwargs = {k: _to_tuples(v) for k, v in table.items()}
    try:
        return cls(**kwargs)
    except ScenarioError:
        raise
    except TypeError as exc:  # wrong value type deep inside the dataclass
        raise ScenarioError(f"{where}: {exc}") from None
    except ValueError as exc:  # GearmonError and friends: keep the message, say where
        raise type(exc)(f"{where}: {exc}") from None


def scenario_dir() -> Path:
    """The directory of the scenario library that ships with gearmon.

    In an installed wheel it is ``gearmon/scenarios``; in a source checkout (editable install)
    the repository's ``simulator/scenarios``.
    """
    packaged = resources.files("gearmon") / "scenarios"
    if packaged.is_dir():
        return Path(str(packaged))
    return Path(__file__).resolve().parents[2] / "simulator" / "scenarios"


def available_scenarios() -> list[str]:
    """Names of the scenarios in the library (``load_scenario`` accepts each)."""
    root = scenario_dir()
    if not root.is_dir():
        return []
    return sorted(p.relative_to(root).with_suffix("").as_posix() for p in root.rglob("*.toml"))


def find_scenario(path_or_name: str | Path) -> Path:
    """Resolve a scenario given by path or by library name (``"healthy"``, ``"crack_50"``)."""
    p = Path(path_or_name)
    if p.is_file():
        return p
    name = str(path_or_name)
    if not name.endswith(_SUFFIX) or not p.is_absolute():
        stem = name[: -len(_SUFFIX)] if name.endswith(_SUFFIX) else name
        candidate = scenario_dir() / f"{stem}{_SUFFIX}"
        if candidate.is_file():
            return candidate
    names = available_scenarios()
    hint = nearest(Path(name).stem, names)
    extra = f" (did you mean {hint!r}?)" if hint else ""
    raise ScenarioError(
        f"scenario {name!r} is neither a file nor a library scenario{extra}; "
        f"library: {', '.join(names) if names else 'empty'}"
    )


def _read_toml(path: Path, seen: tuple[Path, ...] = ()) -> dict[str, Any]:
    path = path.resolve()
    if path in seen:
        chain = " -> ".join(str(p) for p in (*seen, path))
        raise ScenarioError(f"scenario base files form a loop: {chain}")
    try:
        with open(path, "rb") as fh:
            data = tomllib.load(fh)
    except tomllib.TOMLDecodeError as exc:
        raise ScenarioError(f"{path}: not valid TOML: {exc}") from None
    except OSError as exc:
        raise ScenarioError(f"cannot read scenario {str(path)!r}: {exc.strerror}") from None
    _resolve_paths(data, path.parent)
    base = data.pop("base", None)
    if base is None:
        return data
    if not isinstance(base, str):
        raise ScenarioError(f"{path}: base must be a file name, got {base!r}")
    parent = _read_toml(Path(base), (*seen, path))
    parent.pop("name", None)
    return _merge(parent, data)


def _resolve_paths(data: dict[str, Any], root: Path) -> None:
    for key, value in data.items():
        if isinstance(value, dict):
            _resolve_paths(value, root)
        elif isinstance(value, list) and value and all(isinstance(v, dict) for v in value):
            for v in value:
                _resolve_paths(v, root)
        elif isinstance(value, str) and (key == "base" or key.endswith("_file")):
            data[key] = str((root / value).resolve())


def _merge(base: dict[str, Any], over: dict[str, Any]) -> dict[str, Any]:
    out = dict(base)
    for key, value in over.items():
        if isinstance(value, dict) and isinstance(out.get(key), dict):
            out[key] = _merge(out[key], value)
        elif isinstance(value, dict) and isinstance(out.get(key), list):
            raise ScenarioError(
                f"[{key}] cannot override the base file's [[{key}]] array of {len(out[key])} "
                f"table(s) key by key; write [[{key}]] tables for all of them"
            )
        else:
            out[key] = value
    return out


def scenario_from_dict(
    tables: Mapping[str, Any], *, name: str = "scenario", path: Path | None = None
) -> Scenario:
    """Validate a scenario given as nested dicts (the parsed TOML) and build it."""
    tables = dict(tables)
    where = f"{path}" if path else name
    for key, value in tables.items():
        if key in TOP_LEVEL_KEYS:
            continue
        if key not in SECTION_TYPES and key not in ARRAY_SECTION_TYPES:
            valid = [*SECTION_TYPES, *ARRAY_SECTION_TYPES, *TOP_LEVEL_KEYS]
            hint = nearest(key, valid)
            extra = f" (did you mean {hint!r}?)" if hint else ""
            raise ScenarioError(f"{where}: unknown table or key {key!r}{extra}")
        if key in ARRAY_SECTION_TYPES and isinstance(value, Mapping):
            raise ScenarioError(f"{where}: write [[{key}]] (an array of tables), not [{key}]")
    if "gear_pair" not in tables:
        raise ScenarioError(f"{where}: missing table [gear_pair]")
    sections: dict[str, Any] = {}
    for key, spec in SECTION_TYPES.items():
        if key not in tables:
            continue
        value = tables[key]
        if key in TABLE_OR_ARRAY and isinstance(value, list):
            sections[key] = _build_array(key, _class(spec), value, TABLE_OR_ARRAY[key], where)
        else:
            sections[key] = build_section(_class(spec), value, f"[{key}]")
    stiffness = sections.pop("stiffness", None) or StiffnessOptions()
    gear_pair = sections.pop("gear_pair")
    arrays: dict[str, tuple[Any, ...]] = {}
    for key, spec in ARRAY_SECTION_TYPES.items():
        items = tables.get(key, [])
        if not isinstance(items, list):
            raise ScenarioError(f"{where}: [[{key}]] must be an array of tables")
        cls = _class(spec)
        arrays[key] = tuple(
            build_section(cls, item, f"[[{key}]] #{i + 1}") for i, item in enumerate(items)
        )
    cracks = arrays.pop("crack", ())
    _check_cracks_fit(gear_pair, cracks)
    sections.update(arrays)
    return Scenario(
        name=str(tables.get("name", name)),
        gear_pair=gear_pair,
        stiffness=stiffness,
        cracks=cracks,
        sections=sections,
        tables=tables,
        path=path,
        description=str(tables.get("description", "")),
    )


def _build_array(key: str, cls: type, items: list, most: int, where: str) -> tuple[Any, ...]:
    """A ``[[key]]`` array of tables of a table type (``[[bearing]]``): 1 to ``most`` entries."""
    if not 1 <= len(items) <= most:
        raise ScenarioError(f"{where}: [[{key}]] must have 1 to {most} tables, got {len(items)}")
    built = tuple(build_section(cls, item, f"[[{key}]] #{i + 1}") for i, item in enumerate(items))
    if key == "bearing":
        from gearmon.simulator.bearings import bearing_tuple

        bearing_tuple(built)  # one per gear: raises naming the duplicate's gear key
    return built


def _check_cracks_fit(gear_pair: Any, cracks: tuple[Any, ...]) -> None:
    teeth = gear_pair.teeth
    for i, crack in enumerate(cracks):
        z = teeth[0] if crack.gear == "pinion" else teeth[1]
        if not 0 <= crack.tooth < z:
            raise ScenarioError(
                f"[[crack]] #{i + 1} tooth must be in [0, {z - 1}] for the {crack.gear} "
                f"({z} teeth), got {crack.tooth}"
            )


def load_scenario(path_or_name: str | Path) -> Scenario:
    """Read and validate a scenario file, given by path or by library name.

    Parameters
    ----------
    path_or_name : str or Path
        A TOML file, or the name of a scenario in the library (``"healthy"``); see
        :func:`available_scenarios`.

    Returns
    -------
    Scenario

    Examples
    --------
    >>> s = load_scenario("healthy")
    >>> s.gear_pair.teeth
    (36, 90)
    >>> s.cracks
    ()
    """
    path = find_scenario(path_or_name)
    tables = _read_toml(path)
    return scenario_from_dict(tables, name=path.stem, path=path)
