"""Scenario files: TOML in, validated frozen dataclasses out.

A scenario file describes one simulated case. Each TOML table maps to a frozen dataclass whose
field names are exactly the table's keys (the registry of tables and the metadata of every key:
:mod:`gearmon.simulator.sections`), so the file and the Python API read the same::

    [gear_pair]                 -> Scenario.gear_pair        (GearPair)
    [[crack]], zero or more     -> Scenario.cracks           (tuple of Crack)
    [bearing] or [[bearing]]    -> Scenario.bearings         (tuple of Bearing, pinion first)
    [stiffness], [operation], [load], [sensor], [dynamics], [shaft_crack], [backlash]
                                -> Scenario.section("operation") ...

or, for a bearing test rig instead of gears, ``[bearing_rig]`` with one ``[bearing]`` and a
``[sensor]``; or, for a finite-element drivetrain of the library, ``[drivetrain]`` with
``[operation]``, ``[sensor]``, ``[[crack]]`` (its first stage) and ``[stiffness]`` (no
``[gear_pair]`` in either; :attr:`Scenario.kind` tells the three apart).

Rules, the same for every table:

- an unknown key is rejected, naming the nearest valid key;
- a missing required key is rejected, naming it;
- TOML arrays become tuples;
- values are checked by the dataclass itself against the key's metadata, with messages that
  name the parameter, the value and the allowed range;
- a top-level ``base = "other.toml"`` loads that file first and the tables of this file
  override it key by key (``[[crack]]`` and ``[[bearing]]`` arrays are replaced, not merged; a
  ``[bearing]`` table over a base's ``[[bearing]]`` array is an error; a file setting
  ``load_torque_nm`` does not inherit the base's ``input_torque_nm``, which checked the base's
  load); ``base`` may name a file
  (relative to the file that names it) or a library scenario; other paths written in a file
  (any key ending in ``_file``) resolve relative to that file.

Scenario files ship inside the package (``simulator/scenarios/`` of the repository, installed as
``gearmon/scenarios``), so :func:`load_scenario` finds them by name (``"healthy"``) as well as
by path.

This module imports the modules that define the tables (geometry, cracks, bearings, sections),
so the registry is complete once it is imported.
"""

from __future__ import annotations

import dataclasses
import stat
import tomllib
from collections.abc import Mapping
from dataclasses import dataclass, field
from importlib import resources
from pathlib import Path
from typing import Any

from gearmon.core.files import path_status
from gearmon.core.kinematics import BEARING_GEOMETRY
from gearmon.errors import ScenarioError, nearest
from gearmon.simulator import sections
from gearmon.simulator.bearings.bearing import Bearing, order_bearings
from gearmon.simulator.cracks.shaft import ShaftCrack
from gearmon.simulator.cracks.tooth import Crack, check_crack_teeth
from gearmon.simulator.geometry import GearPair

__all__ = [
    "Scenario",
    "available_bearings",
    "available_scenarios",
    "build_section",
    "find_scenario",
    "load_bearing",
    "load_scenario",
    "merge_tables",
    "read_toml",
    "scenario_dir",
    "scenario_from_dict",
    "scenario_tables",
]

#: the table classes this module's imports register (kept for the reader; the registry is the
#: source of truth, :func:`gearmon.simulator.sections.table_specs`)
_TABLE_CLASSES = (GearPair, Crack, Bearing, ShaftCrack)
#: the keys a bearing file must give (load_bearing): the geometry the kinematics need, but the
#: contact angle (0 unless stated: deep-groove ball and cylindrical roller bearings)
REQUIRED_GEOMETRY = BEARING_GEOMETRY[:3]
#: top-level keys that are not tables
TOP_LEVEL_KEYS = ("base", "description", "name")

_SUFFIX = ".toml"


@dataclass(frozen=True)
class Scenario:
    """A validated scenario: the gear pair, its cracks and bearings, and the other tables.

    Attributes
    ----------
    name : str
        The file's stem, or the ``name`` key.
    gear_pair : GearPair or None
        The ``[gear_pair]`` table; ``None`` for a ``[bearing_rig]`` or ``[drivetrain]``
        scenario.
    cracks : tuple of Crack
        The ``[[crack]]`` tables, in file order.
    bearings : tuple of Bearing
        The ``[bearing]`` table or ``[[bearing]]`` tables, the pinion's first (empty: linear
        supports).
    path : Path or None
        The file the scenario came from.
    description : str
        The ``description`` key, if any.

    Every other table is read with :meth:`section`.
    """

    name: str
    gear_pair: GearPair | None = None
    cracks: tuple[Crack, ...] = ()
    bearings: tuple[Bearing, ...] = ()
    path: Path | None = None
    description: str = ""
    _tables: Mapping[str, Any] = field(default_factory=dict, repr=False)

    def __post_init__(self) -> None:
        # the checks that span tables live here, so a scenario built in code or by replace()
        # is held to the same rules as one read from a file
        rig = "bearing_rig" in self._tables
        drive = "drivetrain" in self._tables
        if sum((rig, drive, self.gear_pair is not None)) > 1:
            raise ScenarioError(
                "a scenario has one of [gear_pair], [bearing_rig] (a bearing test rig) and "
                "[drivetrain] (a finite-element machine)"
            )
        if not (rig or drive) and not isinstance(self.gear_pair, GearPair):
            raise ScenarioError(
                f"gear_pair must be a GearPair, got {type(self.gear_pair).__name__}"
            )
        object.__setattr__(self, "cracks", tuple(self.cracks))
        for c in self.cracks:
            if not isinstance(c, Crack):
                raise ScenarioError(f"cracks must hold Crack tables, got {type(c).__name__}")
        object.__setattr__(self, "bearings", order_bearings(self.bearings))
        for name, value in self._tables.items():
            spec = _single_table(name)
            if not isinstance(value, spec.cls):
                raise ScenarioError(
                    f"[{name}] must be a {spec.cls.__name__} table, got {type(value).__name__}"
                )
        if rig:
            self._check_rig()
            return
        if drive:
            self._check_drivetrain()
            return
        check_crack_teeth(self.cracks, self.gear_pair.teeth, where="[[crack]]", error=ScenarioError)
        sensor = self._tables.get("sensor")
        if sensor is not None:
            named = [sensor.location, *(c.rsplit("_", 1)[0] for c in sensor.channels)]
            named += [c for c in sensor.channels if c in sections.DRIVETRAIN_MESH_CHANNELS]
            for c in named:
                drive = (c in sections.DRIVETRAIN_LOCATIONS or c in sections.DRIVETRAIN_MESH_CHANNELS
                         or (c is not None and sections.NODE_SENSOR.fullmatch(c)))  # fmt: skip
                if drive:
                    raise ScenarioError(
                        f"sensor {c!r} is a [drivetrain]'s; a gear pair records "
                        + ", ".join(sections.LOCATIONS)
                    )
        operation = self._tables.get("operation")
        if operation is not None:
            operation.check_torques(self.gear_pair.teeth)

    def _check_rig(self) -> None:
        """The rules of a ``[bearing_rig]`` scenario: one bearing, no gear tables."""
        gear_tables = [n for n in self._tables if n not in sections.RIG_TABLES]
        if self.cracks:
            gear_tables.insert(0, "crack")
        if gear_tables:
            raise ScenarioError(
                f"a [bearing_rig] scenario has no gears: remove [{gear_tables[0]}] (its tables: "
                + ", ".join(f"[{t}]" for t in sections.RIG_TABLES)
                + ")"
            )
        if len(self.bearings) != 1 or self.bearings[0].gear != "pinion":
            raise ScenarioError(
                "a [bearing_rig] scenario needs exactly one [bearing] (gear = 'pinion', the "
                f"rig's journal), got {len(self.bearings)}"
            )
        self._check_sensor_on("bearing rig", sections.RIG_LOCATIONS)

    def _check_drivetrain(self) -> None:
        """The rules of a ``[drivetrain]`` scenario: the machine's own tables only, one speed."""
        extra = [n for n in self._tables if n not in sections.DRIVETRAIN_TABLES]
        if extra:
            raise ScenarioError(
                f"a [drivetrain] scenario has its machine's gears and bearings: remove "
                f"[{extra[0]}] (its tables: "
                + ", ".join(f"[{t}]" for t in sections.DRIVETRAIN_TABLES)
                + ")"
            )
        if len(self.bearings) > 1 or any(b.gear != "pinion" for b in self.bearings):
            raise ScenarioError(
                "a [drivetrain] takes one [bearing], gear = 'pinion' (the input shaft's bearing "
                f"at the sensor), got {[b.gear for b in self.bearings]}"
            )
        operation = self._tables.get("operation")
        if operation is not None:
            lo, hi = operation.speed_range_rpm
            if lo != hi:
                raise ScenarioError(
                    f"operation input_speed_rpm must be one speed for a [drivetrain] (run-ups "
                    f"are not modelled there yet), got [{lo:g}, {hi:g}]"
                )
            if operation.input_torque_nm is not None:
                raise ScenarioError(
                    "operation input_torque_nm is not used by a [drivetrain] (the motor imposes "
                    "the speed; give load_torque_nm, the output torque): remove it"
                )
        self._check_sensor_on(
            "drivetrain", sections.DRIVETRAIN_LOCATIONS, sections.DRIVETRAIN_MESH_CHANNELS,
            nodes=True,
        )  # fmt: skip

    def _check_sensor_on(
        self,
        what: str,
        locations: tuple[str, ...],
        others: tuple[str, ...] = (),
        *,
        nodes: bool = False,
    ) -> None:
        """The ``[sensor]`` of a scenario without a gear pair records its own ``locations``
        (location, and ``<location>_<quantity>`` channels) and channels ``others`` only, and
        with ``nodes`` any ``node_<k>_<dof>`` (a drivetrain's; the machine checks k)."""
        sensor = self._tables.get("sensor")
        if sensor is None:
            return
        names = [*locations, *([sections.NODE_SENSOR_NAME] if nodes else [])]

        def on(loc: str) -> bool:
            return loc in locations or (nodes and bool(sections.NODE_SENSOR.fullmatch(loc)))

        if sensor.location is not None and not on(sensor.location):
            raise ScenarioError(
                f"sensor location {sensor.location!r} is not on the {what}; choose from "
                + ", ".join(names)
            )
        for c in sensor.channels:
            if c not in others and not on(c.rsplit("_", 1)[0]):
                raise ScenarioError(
                    f"sensor channels entry {c!r} is not on the {what}; it records "
                    + ", ".join([*(f"{loc}_<quantity>" for loc in names), *others])
                )

    @property
    def _own_tables(self) -> tuple[str, ...] | None:
        """The tables of a scenario without a gear pair (``None``: a gear pair has them all)."""
        if self.gear_pair is not None:
            return None
        return sections.DRIVETRAIN_TABLES if "drivetrain" in self._tables else sections.RIG_TABLES

    @property
    def kind(self) -> str:
        """``"gear_pair"`` (a spur pair and its supports), ``"bearing_rig"`` (a bearing test
        rig, :class:`~gearmon.simulator.sections.BearingRig`) or ``"drivetrain"`` (a
        finite-element machine, :class:`~gearmon.simulator.sections.DrivetrainTable`)."""
        if self.gear_pair is not None:
            return "gear_pair"
        return "drivetrain" if "drivetrain" in self._tables else "bearing_rig"

    def section(self, name: str) -> Any:
        """The ``[name]`` table: the file's, else its defaults, else ``None``.

        A table whose every key has a default (``[stiffness]``, ``[load]``, ``[dynamics]``,
        ``[backlash]``) reads as its defaults when the file has none; a table with required
        keys (``[operation]``, ``[sensor]``, ``[shaft_crack]``) is ``None`` when absent.

        Examples
        --------
        >>> s = load_scenario("healthy")
        >>> s.section("operation").load_torque_nm, s.section("shaft_crack")
        (250.0, None)
        >>> s.section("load").kind
        'constant'
        """
        spec = _single_table(name)
        value = self._tables.get(name)
        own = self._own_tables
        if value is None and own is not None and name not in own:
            return None  # a rig or a drivetrain has no gear-pair tables, not even their defaults
        return spec.defaults() if value is None else value

    def replace(self, **changes: Any) -> Scenario:
        """A copy with fields (``cracks=(...)``) or tables (``sensor=Sensor(...)``) replaced.

        A table given as ``None`` is removed.
        """
        fields = {f.name for f in dataclasses.fields(self)} - {"_tables"}
        direct = {k: v for k, v in changes.items() if k in fields}
        tables = dict(self._tables)
        for name, value in changes.items():
            if name in fields:
                continue
            _single_table(name)
            if value is None:
                tables.pop(name, None)
            else:
                tables[name] = value
        return dataclasses.replace(self, _tables=tables, **direct)

    def to_dict(self) -> dict[str, Any]:
        """Every table with every key, defaults filled in, as plain Python values (metadata).

        Tables read by :meth:`section` appear when the file has them or they have defaults;
        ``crack`` and ``bearing`` are lists (possibly empty).
        """
        out: dict[str, Any] = {"name": self.name}
        if self.description:
            out["description"] = self.description
        for spec in sections.table_specs():
            own = self._own_tables
            if own is not None and spec.name not in own:
                continue
            if spec.attribute is not None:
                value = getattr(self, spec.attribute)
            else:
                value = self.section(spec.name)
            if value is None:
                continue
            out[spec.name] = _as_plain(value)
        return out


def _single_table(name: str) -> sections.TableSpec:
    """The spec of a table read with :meth:`Scenario.section`, or a ScenarioError."""
    spec = sections.table_spec(name)
    if spec is None:
        singles = [s.name for s in sections.table_specs() if s.attribute is None]
        hint = nearest(name, singles)
        extra = f" (did you mean {hint!r}?)" if hint else ""
        raise ScenarioError(f"unknown scenario table {name!r}{extra}; tables: {', '.join(singles)}")
    if spec.attribute is not None:
        raise ScenarioError(
            f"scenario table {name!r} is the attribute Scenario.{spec.attribute}, not a section"
        )
    return spec


def _as_plain(obj: Any) -> Any:
    if dataclasses.is_dataclass(obj) and not isinstance(obj, type):
        return {f.name: _as_plain(getattr(obj, f.name)) for f in dataclasses.fields(obj)}
    if isinstance(obj, tuple | list):
        return [_as_plain(v) for v in obj]
    if isinstance(obj, Mapping):
        return {k: _as_plain(v) for k, v in obj.items()}
    return obj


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


def _library(packaged: str, source: str) -> Path:
    """A data directory that ships in the wheel as ``gearmon/<packaged>`` and lives in the
    repository as ``simulator/<source>`` (an editable install)."""
    inside = resources.files("gearmon") / packaged
    if inside.is_dir():
        return Path(str(inside))
    return Path(__file__).resolve().parents[2] / "simulator" / source


def scenario_dir() -> Path:
    """The directory of the scenario library that ships with gearmon.

    In an installed wheel it is ``gearmon/scenarios``; in a source checkout (editable install)
    the repository's ``simulator/scenarios``.
    """
    return _library("scenarios", "scenarios")


def bearing_dir() -> Path:
    """The directory of the bearing files that ship with gearmon (``skf6205``, ...)."""
    return _library("bearing_library", "bearings")


def _names(root: Path) -> list[str]:
    if not root.is_dir():
        return []
    return sorted(p.relative_to(root).with_suffix("").as_posix() for p in root.rglob("*.toml"))


def available_scenarios() -> list[str]:
    """Names of the scenarios in the library (``load_scenario`` accepts each)."""
    return _names(scenario_dir())


def available_bearings() -> list[str]:
    """Names of the bearing files in the library (``load_bearing`` accepts each)."""
    return _names(bearing_dir())


def _kind(p: Path, what: str) -> str | None:
    """``"file"``, ``"dir"``, ``"other"`` or ``None`` (missing) for a path a user gave."""
    st = path_status(p, error=ScenarioError, what=what)
    if st is None:
        return None
    return "dir" if stat.S_ISDIR(st.st_mode) else "file" if stat.S_ISREG(st.st_mode) else "other"


def _find(path_or_name: str | Path, root: Path, names: list[str], what: str) -> Path:
    p = Path(path_or_name)
    kind = _kind(p, what)
    if kind == "dir":
        raise ScenarioError(f"{what} {str(p)!r} is a directory, not a TOML file")
    if kind == "other":
        raise ScenarioError(f"{what} {str(p)!r} is not a regular file (a FIFO, device or socket)")
    if kind == "file":
        return p
    name = str(path_or_name)
    if not name.endswith(_SUFFIX) or not p.is_absolute():
        stem = name[: -len(_SUFFIX)] if name.endswith(_SUFFIX) else name
        if stem in names:  # a library name: never a path that climbs out of the library
            return root / f"{stem}{_SUFFIX}"
    hint = nearest(Path(name).stem, names)
    extra = f" (did you mean {hint!r}?)" if hint else ""
    raise ScenarioError(
        f"{what} {name!r} is neither a file nor in the library{extra}; "
        f"library: {', '.join(names) if names else 'empty'}"
    )


def find_scenario(path_or_name: str | Path) -> Path:
    """Resolve a scenario given by path or by library name (``"healthy"``, ``"crack_50"``)."""
    return _find(path_or_name, scenario_dir(), available_scenarios(), "scenario")


def _read_toml(path: Path, seen: tuple[Path, ...] = ()) -> dict[str, Any]:
    path = path.resolve()
    if path in seen:
        chain = " -> ".join(str(p) for p in (*seen, path))
        raise ScenarioError(f"scenario base files form a loop: {chain}")
    data = read_toml(path)
    base = data.pop("base", None)
    _resolve_paths(data, path.parent)
    if base is None:
        return data
    if not isinstance(base, str):
        raise ScenarioError(f"{path}: base must be a file name, got {base!r}")
    parent = _read_toml(_base_file(base, path), (*seen, path))
    parent.pop("name", None)
    return merge_tables(parent, data)


def _base_file(base: str, naming: Path) -> Path:
    """The file a ``base`` key names: a file beside the naming file (or an absolute path), else
    the library scenario of that name; never a file of the working directory."""
    beside = naming.parent / base
    if _kind(beside, f"{naming}: base") == "file" and beside.resolve() != naming:
        return beside.resolve()
    stem = base[: -len(_SUFFIX)] if base.endswith(_SUFFIX) else base
    candidate = scenario_dir() / f"{stem}{_SUFFIX}"
    if stem in available_scenarios() and candidate.resolve() != naming:
        return candidate
    names = available_scenarios()
    hint = nearest(Path(stem).stem, names)
    extra = f" (did you mean {hint!r}?)" if hint else ""
    raise ScenarioError(
        f"{naming}: base {base!r} is neither a file beside it nor a library scenario{extra}"
    )


def scenario_tables(path_or_name: str | Path) -> tuple[Path, dict[str, Any]]:
    """The file of a scenario (path or library name) and its tables, its base files merged in.

    The plain TOML values, paths of ``*_file`` keys made absolute: what
    :func:`scenario_from_dict` validates (``load_scenario`` is the two together).
    """
    path = find_scenario(path_or_name)
    return path, _read_toml(path)


def read_toml(path: str | Path) -> dict[str, Any]:
    """The tables of a TOML file; a file that cannot be read or parsed is a ScenarioError.

    The one reader of gearmon's TOML files (scenarios, bearing files): a directory, a missing
    or unreadable file, bytes that are not UTF-8 text and TOML syntax errors each get one line
    naming the file.
    """
    p = Path(path)
    kind = _kind(p, "TOML file")
    if kind == "dir":
        raise ScenarioError(f"{str(p)!r} is a directory, not a TOML file")
    if kind == "other":
        raise ScenarioError(f"{str(p)!r} is not a regular file (a FIFO, device or socket)")
    try:
        with open(p, "rb") as fh:
            raw = fh.read(16 << 20)
            if fh.read(1):
                raise ScenarioError(f"{str(p)!r} is over 16 MiB: not a scenario file")
    except FileNotFoundError:
        raise ScenarioError(f"{str(p)!r}: no such file") from None
    except OSError as exc:
        raise ScenarioError(f"cannot read {str(p)!r}: {exc.strerror}") from None
    if b"\x00" in raw:
        raise ScenarioError(f"{str(p)!r} is a binary file, not TOML text")
    try:
        text = raw.decode("utf-8")
    except UnicodeDecodeError as exc:
        raise ScenarioError(
            f"{str(p)!r} is not UTF-8 text (byte {exc.start}: {raw[exc.start : exc.start + 1]!r}); "
            "TOML files are UTF-8"
        ) from None
    try:
        return tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise ScenarioError(f"{p}: not valid TOML: {exc}") from None
    except RecursionError:
        raise ScenarioError(f"{p}: not valid TOML: nested too deeply") from None


def _resolve_paths(data: dict[str, Any], root: Path) -> None:
    for key, value in data.items():
        if isinstance(value, dict):
            _resolve_paths(value, root)
        elif isinstance(value, list) and value and all(isinstance(v, dict) for v in value):
            for v in value:
                _resolve_paths(v, root)
        elif isinstance(value, str) and key.endswith("_file"):
            data[key] = str((root / value).resolve())


#: keys that only check another key of their table: not inherited when the file sets that key
_CHECK_KEYS = {"operation": {"input_torque_nm": "load_torque_nm"}}


def merge_tables(base: dict[str, Any], over: dict[str, Any]) -> dict[str, Any]:
    """The tables of a file over those of its ``base`` file: the rules of the module docstring.

    Tables merge key by key (sub-tables too); ``[[array]]`` tables and plain values of ``over``
    replace the base's; a ``[table]`` over a base's ``[[table]]`` array is an error; a key that
    only checks another (``input_torque_nm``) is not inherited when ``over`` sets the key it
    checks. Neither argument is modified.
    """
    out = dict(base)
    for key, value in over.items():
        if isinstance(value, dict) and isinstance(out.get(key), dict):
            inherited = dict(out[key])
            for check, checked in _CHECK_KEYS.get(key, {}).items():
                if checked in value and check not in value:
                    inherited.pop(check, None)  # the base's check was of the base's value
            out[key] = merge_tables(inherited, value)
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
    """Validate a scenario given as nested dicts (the parsed TOML) and build it.

    Parameters
    ----------
    tables : mapping
        Table name -> table (a mapping, or a list of mappings for ``[[array]]`` tables), plus
        the top-level keys ``name`` and ``description``.
    name : str
        The scenario's name when ``tables`` has none.
    path : Path, optional
        The file it came from (for messages and the metadata).

    Returns
    -------
    Scenario
    """
    tables = dict(tables)
    where = f"{path}" if path else name
    specs = {s.name: s for s in sections.table_specs()}
    for key, value in tables.items():
        if key in TOP_LEVEL_KEYS:
            continue
        spec = specs.get(key)
        if spec is None:
            hint = nearest(key, [*specs, *TOP_LEVEL_KEYS])
            extra = f" (did you mean {hint!r}?)" if hint else ""
            raise ScenarioError(f"{where}: unknown table or key {key!r}{extra}")
        if spec.form == "array" and isinstance(value, Mapping):
            raise ScenarioError(f"{where}: write [[{key}]] (an array of tables), not [{key}]")
        if spec.form == "table" and isinstance(value, list):
            raise ScenarioError(f"{where}: write [{key}] (one table), not [[{key}]]")
    attributes: dict[str, Any] = {}
    singles: dict[str, Any] = {}
    for key, spec in specs.items():
        if key not in tables:
            if spec.required and not {"bearing_rig", "drivetrain"} & set(tables):
                raise ScenarioError(
                    f"{where}: missing table [{key}] (or [bearing_rig], a bearing test rig, or "
                    "[drivetrain], a finite-element machine)"
                )
            continue
        value = tables[key]
        if spec.form == "table" or (spec.form == "table_or_array" and not isinstance(value, list)):
            built: Any = build_section(spec.cls, value, f"[{key}]")
            if spec.attribute is not None and spec.form != "table":
                built = (built,)
        else:
            built = _build_array(spec, value, where)
        if spec.attribute is None:
            singles[key] = built
        else:
            attributes[spec.attribute] = built
    return Scenario(
        name=str(tables.get("name", name)),
        path=path,
        description=str(tables.get("description", "")),
        _tables=singles,
        **attributes,
    )


def _build_array(spec: sections.TableSpec, items: Any, where: str) -> tuple[Any, ...]:
    """The ``[[name]]`` tables of ``spec``: a list of tables, at most ``spec.max_items``."""
    key = spec.name
    if not isinstance(items, list):
        raise ScenarioError(f"{where}: [[{key}]] must be an array of tables")
    most = spec.max_items
    if most is not None and len(items) > most:  # none is allowed: to_dict writes an empty list
        raise ScenarioError(f"{where}: [[{key}]] must have at most {most} tables, got {len(items)}")
    built = tuple(
        build_section(spec.cls, item, f"[[{key}]] #{i + 1}") for i, item in enumerate(items)
    )
    if key == "bearing":
        order_bearings(built)  # one per gear: raises naming the duplicate's gear key
    return built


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
    path, tables = scenario_tables(path_or_name)
    return scenario_from_dict(tables, name=path.stem, path=path)


def load_bearing(path_or_name: str | Path) -> Bearing:
    """The ``[bearing]`` table of a TOML file, or of a library bearing file by name.

    Parameters
    ----------
    path_or_name : str or Path
        A TOML file with a ``[bearing]`` table (a scenario file has one), or a name from
        :func:`available_bearings` (``"skf6205"``). Other tables of the file are ignored.

    Returns
    -------
    Bearing
        Checked as every scenario table is (unknown keys named, ranges in mm and deg).

    Examples
    --------
    >>> b = load_bearing("skf6205")
    >>> b.elements, b.element_diameter_mm, round(b.frequencies().bpfo, 4)
    (9, 7.94, 3.5848)
    """
    path = _find(path_or_name, bearing_dir(), available_bearings(), "bearing file")
    data = read_toml(path)
    table = data.get("bearing")
    if isinstance(table, list):
        raise ScenarioError(f"{path}: give one [bearing] table, not [[bearing]] tables")
    if not isinstance(table, Mapping):
        raise ScenarioError(f"{path}: no [bearing] table")
    bearing = build_section(Bearing, table, f"[bearing] of {path}")
    for required in REQUIRED_GEOMETRY:  # a bearing file states its geometry, never a default
        if required not in table:
            raise ScenarioError(f"[bearing] of {path} is missing required key {required!r}")
    return bearing
