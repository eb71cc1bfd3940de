"""The scenario tables: one registry, the metadata of every key, and the plain tables.

A scenario file is a set of TOML tables; each maps to a frozen dataclass whose field names are
exactly the table's keys. This module owns

- the **registry** (:func:`register`, :func:`table_specs`): which table names exist, their
  class, whether a table is written once (``[operation]``), as an array (``[[crack]]``) or either
  (``[bearing]`` / ``[[bearing]]``), and the :class:`~gearmon.simulator.scenario.Scenario`
  attribute an always-present table lands in. Tables whose class lives with its physics
  (``GearPair`` in :mod:`~gearmon.simulator.geometry`, ``Crack`` and ``ShaftCrack`` in
  :mod:`~gearmon.simulator.cracks`, ``Bearing`` in :mod:`~gearmon.simulator.bearings`) register
  themselves there; :mod:`~gearmon.simulator.scenario` imports those modules, so the registry is
  complete whenever a scenario is read;
- the **key metadata** (:func:`key`, :class:`KeySpec`): unit, default, allowed range or
  choices, meaning and source of every key, kept in the dataclass field. :func:`check_keys`
  validates a table from it, and the documentation's scenario reference is generated from it,
  so the checks and the documentation cannot disagree;
- the **plain tables**: ``[stiffness]``, ``[operation]``, ``[load]``, ``[sensor]``,
  ``[dynamics]``, ``[backlash]``.

It imports only :mod:`gearmon.errors` and :mod:`gearmon.core`.
"""

from __future__ import annotations

import dataclasses
import functools
import math
import numbers
import re
from collections.abc import Callable, Iterator
from dataclasses import dataclass
from typing import Any

from gearmon.errors import GearmonError, ScenarioError, check_choice, check_range, nearest

__all__ = [
    "CALIBRATIONS",
    "DRIVETRAIN_LOCATIONS",
    "DRIVETRAIN_MACHINES",
    "DRIVETRAIN_MESH_CHANNELS",
    "DRIVETRAIN_TABLES",
    "EXTRA_CHANNELS",
    "LOAD_KINDS",
    "LOCATIONS",
    "QUANTITIES",
    "RIG_LOCATIONS",
    "RIG_TABLES",
    "STIFFNESS_METHODS",
    "Backlash",
    "BearingRig",
    "DrivetrainTable",
    "Dynamics",
    "KeySpec",
    "Load",
    "Operation",
    "Sensor",
    "StiffnessOptions",
    "TableSpec",
    "check_keys",
    "check_value",
    "key",
    "key_specs",
    "register",
    "table_spec",
    "table_specs",
]

_META = "gearmon"


# ---------------------------------------------------------------- key metadata
@dataclass(frozen=True)
class KeySpec:
    """What a table key means and which values it takes.

    Attributes
    ----------
    unit : str
        Unit of the value as written in the file (``"mm"``, ``"N m"``, ``"-"`` for a pure
        number, ``""`` for text and flags).
    doc : str
        One-line meaning.
    source : str
        Where the default comes from (a reference), empty when the default is a plain choice.
    kind : {"float", "int", "bool", "str", "table", "any"}
        Type of one value; ``"table"`` a sub-table, ``"any"`` checked by the table itself.
    low, high : float or None
        Bounds of a number; ``None`` for an open end.
    low_inclusive, high_inclusive : bool
        Whether each bound is allowed.
    choices : tuple of str or None
        The allowed words of a text key.
    items : int or None
        ``None`` a single value; ``n`` a list of exactly ``n`` values.
    items_name : str
        What the list holds, for messages and the documentation (``"[pinion, gear]"``).
    subtable : type or None
        With ``kind="table"``: the dataclass of the sub-table (``[bearing.defect]``).
    scalar_or_items : bool
        With ``items``: a single value is allowed too (``input_speed_rpm = 1500`` or
        ``[1200, 1800]``).
    optional : bool
        ``None`` is allowed even where the default is not ``None``. A key whose default is
        ``None`` may be left out (it then means "derived": ``doc`` says from what) unless
        ``required``.
    required : bool
        The key must be given although its default is ``None`` (the default only lets the
        table check it and say so in its own words, not the dataclass's).
    bounds : str
        The range in words where it depends on other keys (``"(0, span_mm)"``); the table
        checks it. Replaces the static ``low``/``high`` text.
    pattern : re.Pattern or None
        With ``choices``: words matching it are allowed too (``node_<k>_<dof>``).
    pattern_name : str
        The pattern in words, for messages and the documentation.
    """

    unit: str
    doc: str
    source: str = ""
    kind: str = "float"
    low: float | None = None
    high: float | None = None
    low_inclusive: bool = True
    high_inclusive: bool = True
    choices: tuple[str, ...] | None = None
    items: int | None = None
    scalar_or_items: bool = False
    optional: bool = False
    items_name: str = "[pinion, gear]"
    subtable: Any = None
    required: bool = False
    bounds: str = ""
    pattern: re.Pattern | None = None
    pattern_name: str = ""

    def allowed(self) -> str:
        """The allowed values in words (for messages and the documentation)."""
        if self.choices is not None:
            words = [repr(c) for c in self.choices]
            return " | ".join(words + ([self.pattern_name] if self.pattern is not None else []))
        if self.kind == "bool":
            return "true | false"
        if self.kind in ("str", "table", "any"):
            return ""
        if self.bounds:
            return self.bounds
        lb = "[" if self.low_inclusive and self.low is not None else "("
        rb = "]" if self.high_inclusive and self.high is not None else ")"
        lo = "-inf" if self.low is None else f"{self.low:g}"
        hi = "inf" if self.high is None else f"{self.high:g}"
        text = f"{lb}{lo}, {hi}{rb}"
        return f"integer in {text}" if self.kind == "int" else text


def key(default: Any = dataclasses.MISSING, **spec: Any) -> Any:
    """A dataclass field carrying its :class:`KeySpec` (``unit``, ``doc``, ``source``, range...).

    ``default`` is the value when the key is left out (no default: the key is required).
    """
    return dataclasses.field(default=default, metadata={_META: KeySpec(**spec)})


def key_specs(cls: type) -> Iterator[tuple[dataclasses.Field, KeySpec]]:
    """The fields of a table class that carry a :class:`KeySpec`, in file order."""
    for f in dataclasses.fields(cls):
        spec = f.metadata.get(_META)
        if spec is not None:
            yield f, spec


def check_value(name: str, spec: KeySpec, value: Any, error: type[GearmonError]) -> Any:
    """One value of a key against its :class:`KeySpec` (type, choices, range); the value as the
    table stores it (an ``int`` for an integer key). Raises ``error`` naming ``name``, the value
    and the allowed range."""
    if spec.choices is not None:
        if spec.pattern is not None and isinstance(value, str) and spec.pattern.fullmatch(value):
            return value
        if spec.pattern is not None and value not in spec.choices:
            raise error(f"{name} must be one of {spec.allowed()}, got {value!r}")
        return check_choice(name, value, spec.choices, error=error)
    if spec.kind == "bool":
        if not isinstance(value, bool):
            raise error(f"{name} must be true or false, got {value!r}")
        return value
    if spec.kind == "str":
        if not isinstance(value, str):
            raise error(f"{name} must be text, got {value!r}")
        return value
    if isinstance(value, bool) or not isinstance(value, numbers.Real):
        kind = f"an integer in {spec.allowed()[11:]}" if spec.kind == "int" else "a number"
        raise error(f"{name} must be {kind}, got {value!r}")
    whole = math.isfinite(value) and value == int(value)
    if spec.kind == "int" and not whole:
        raise error(f"{name} must be an {spec.allowed()}, got {value!r}")
    try:
        v = check_range(
            name,
            value,
            spec.low,
            spec.high,
            low_inclusive=spec.low_inclusive,
            high_inclusive=spec.high_inclusive,
            error=error,
        )
    except GearmonError:
        if spec.kind != "int":
            raise
        raise error(f"{name} must be an {spec.allowed()}, got {value!r}") from None
    return int(value) if spec.kind == "int" else v


def check_keys(table: Any) -> None:
    """Validate and normalise every key of ``table`` that carries a :class:`KeySpec`.

    Numbers are checked against their range and stored as ``float`` (``int`` for integer keys),
    lists become tuples of the stated length, words are checked against their choices. Messages
    name the table and the key (``operation load_torque_nm must be in [0, inf), got -1``), in
    the table's error class (``ERROR``, default :class:`~gearmon.errors.ScenarioError`).
    """
    label = getattr(type(table), "LABEL", type(table).__name__)
    error = getattr(type(table), "ERROR", ScenarioError)
    for f, spec in key_specs(type(table)):
        value = getattr(table, f.name)
        name = f"{label} {f.name}"
        if value is None:
            if (f.default is None or spec.optional) and not spec.required:
                continue
            allowed = spec.allowed()
            allowed = f"an {allowed}" if allowed.startswith("integer") else allowed
            raise error(f"{name} is required" + (f": {allowed}" if allowed else ""))
        if spec.kind in ("table", "any"):
            continue
        if spec.items is not None and not (spec.scalar_or_items and not _is_list(value)):
            if not _is_list(value) or len(value) != spec.items:
                what = spec.items_name if spec.items == 2 else f"a list of {spec.items}"
                alt = "a number or " if spec.scalar_or_items else ""
                raise error(f"{name} must be {alt}{what}, got {_show(value)}")
            norm = tuple(check_value(name, spec, v, error) for v in value)
        else:
            norm = check_value(name, spec, value, error)
        object.__setattr__(table, f.name, norm)


def _is_list(value: Any) -> bool:
    return isinstance(value, list | tuple)


def _show(value: Any) -> str:
    return str(list(value)) if _is_list(value) else repr(value)


# ---------------------------------------------------------------- the registry
@dataclass(frozen=True)
class TableSpec:
    """A registered scenario table.

    Attributes
    ----------
    name : str
        The TOML table name (``"operation"``).
    cls : type
        Its frozen dataclass.
    form : {"table", "array", "table_or_array"}
        Written ``[name]`` once, ``[[name]]`` zero or more times, or either.
    max_items : int or None
        Most ``[[name]]`` tables allowed (``None``: any number).
    attribute : str or None
        The :class:`~gearmon.simulator.scenario.Scenario` field it lands in (``gear_pair``,
        ``cracks``, ``bearings``); ``None``: read with ``Scenario.section(name)``.
    required : bool
        The scenario must have it (``[gear_pair]``).
    """

    name: str
    cls: type
    form: str = "table"
    max_items: int | None = None
    attribute: str | None = None
    required: bool = False

    @property
    def has_defaults(self) -> bool:
        """Every key has a default: an absent table means all defaults."""
        return _defaults(self.cls) is not None

    def defaults(self) -> Any:
        """The table with every key at its default (one shared frozen instance), or ``None``
        when a key is required."""
        return _defaults(self.cls)


@functools.cache
def _defaults(cls: type) -> Any:
    complete = all(
        f.default is not dataclasses.MISSING or f.default_factory is not dataclasses.MISSING
        for f in dataclasses.fields(cls)
        if f.init
    )
    return cls() if complete else None


_REGISTRY: dict[str, TableSpec] = {}


def register(
    name: str,
    *,
    form: str = "table",
    max_items: int | None = None,
    attribute: str | None = None,
    required: bool = False,
) -> Callable[[type], type]:
    """Class decorator: make the dataclass the table ``[name]`` of scenario files.

    Parameters as the attributes of :class:`TableSpec`. The class gets ``LABEL`` (how messages
    name the table) unless it sets one.
    """
    check_choice("table form", form, ("table", "array", "table_or_array"))

    def deco(cls: type) -> type:
        if name in _REGISTRY and _REGISTRY[name].cls is not cls:
            raise ValueError(f"scenario table {name!r} is registered twice")
        _REGISTRY[name] = TableSpec(name, cls, form, max_items, attribute, required)
        if "LABEL" not in cls.__dict__:
            cls.LABEL = name
        return cls

    return deco


def table_specs() -> tuple[TableSpec, ...]:
    """Every registered table, in registration order (import
    :mod:`gearmon.simulator.scenario` first for the complete set)."""
    return tuple(_REGISTRY.values())


def table_spec(name: str) -> TableSpec | None:
    """The registered table ``name``, or ``None``."""
    return _REGISTRY.get(name)


# ---------------------------------------------------------------- the plain tables
LOCATIONS: dict[str, tuple[int, str]] = {
    # name -> (index in the 6-DOF vector x1, y1, phi1, x2, y2, phi2, kind)
    "pinion_x": (0, "linear"),
    "pinion_y": (1, "linear"),
    "pinion_rotation": (2, "angular"),
    "gear_x": (3, "linear"),
    "gear_y": (4, "linear"),
    "gear_rotation": (5, "angular"),
    # housing (y, along the line of action) at the bearing of that gear: needs a [bearing] on it
    # (the housing DOFs follow the six above; the model's DOF names locate them)
    "pinion_housing": (6, "linear"),
    "gear_housing": (6, "linear"),
}
#: the sensor locations of a ``[drivetrain]``: the housing at the input shaft's bearing (seed
#: 002's accelerometer on the end cover at node 5), x (along the centre lines) and y
DRIVETRAIN_LOCATIONS = ("housing_x", "housing_y")
#: a [drivetrain] sensor at any node and DOF of its machine: ``node_<k>_<dof>``, k the 0-based
#: node (the machine's module lists them), dof one of u_x, u_y, theta_x, theta_y, theta_z
NODE_SENSOR = re.compile(r"node_(0|[1-9][0-9]*)_(u_x|u_y|theta_x|theta_y|theta_z)")
NODE_SENSOR_NAME = "node_<k>_<u_x|u_y|theta_x|theta_y|theta_z>"
QUANTITIES = ("displacement", "velocity", "acceleration")
EXTRA_CHANNELS = ("dte", "mesh_force")
#: a [drivetrain]'s mesh channels: each stage's dynamic transmission error [m] and mesh force [N]
DRIVETRAIN_MESH_CHANNELS = (
    "stage_1_dte",
    "stage_1_mesh_force",
    "stage_2_dte",
    "stage_2_mesh_force",
)
#: load histories; the position is the code the compiled step-grid fill reads
LOAD_KINDS = ("constant", "cosine", "step")
#: potential-energy methods of :func:`gearmon.simulator.stiffness.tooth.tooth_compliance`
STIFFNESS_METHODS = ("A", "B")
#: scalings of the TVMS by :func:`gearmon.simulator.stiffness.mesh.mesh_stiffness`
CALIBRATIONS = ("none", "iso6336")


@register("stiffness")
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

    method: str = key(
        "B",
        unit="",
        kind="str",
        choices=STIFFNESS_METHODS,
        doc="potential energy method: A traditional, B with the root-to-base segment",
        source="seeds 000/001 (method B)",
    )
    calibration: str = key(
        "none",
        unit="",
        kind="str",
        choices=CALIBRATIONS,
        doc="scale the TVMS by ISO 6336-1 c_gamma b / k_mean(healthy)",
    )
    coupling: bool = key(
        False,
        unit="",
        kind="bool",
        doc="tooth-to-tooth coupling through the gear bodies in double contact (seed 002 sec. 3)",
    )

    def __post_init__(self) -> None:
        check_keys(self)


@register("operation")
@dataclass(frozen=True)
class Operation:
    """``[operation]``: the imposed speed and the load.

    Parameters
    ----------
    input_speed_rpm : float or (float, float)
        Pinion (motor) speed [rev/min]; a pair ``[start, end]`` is a linear run-up over the record.
    load_torque_nm : float
        Mean load torque on the gear [N m].
    input_torque_nm : float, optional
        Driving torque [N m]; only checked: it must equal ``load_torque_nm * z1 / z2`` within 1 %
        (the motor imposes the speed, so the driving torque follows from the load).
    initial_pinion_angle_deg : float
        Pinion (motor) angle at the first sample of the record [deg], in [0, 360): which tooth
        pair is in mesh, and where the cracked tooth is, when the record starts. 0 is the
        stiffness engine's angle origin (pinion tooth 0 entering contact).
    """

    input_speed_rpm: float | tuple[float, float] = key(
        unit="rev/min",
        low=0.0,
        low_inclusive=False,
        items=2,
        scalar_or_items=True,
        items_name="[start, end]",
        doc="pinion (motor) speed; [start, end] is a linear run-up over the record",
    )
    load_torque_nm: float = key(unit="N m", low=0.0, doc="mean load torque on the gear")
    input_torque_nm: float | None = key(
        None,
        unit="N m",
        low=0.0,
        low_inclusive=False,
        doc="driving torque, only checked: load_torque_nm z1 / z2 within 1 %",
    )
    initial_pinion_angle_deg: float = key(
        0.0,
        unit="deg",
        low=0.0,
        high=360.0,
        high_inclusive=False,
        doc="pinion angle at the first sample of the record (0: the stiffness engine's origin)",
        source="a choice: datasets draw it, so a record does not always start at the same "
        "mesh phase",
    )

    def __post_init__(self) -> None:
        check_keys(self)

    @property
    def speed_range_rpm(self) -> tuple[float, float]:
        """``(start, end)`` speed [rev/min]; equal for a constant speed."""
        s = self.input_speed_rpm
        return (float(s[0]), float(s[1])) if isinstance(s, tuple) else (float(s), float(s))

    def check_torques(self, teeth: tuple[int, int]) -> None:
        """Raise unless ``input_torque_nm`` (when given) is ``load_torque_nm z1/z2`` within 1 %."""
        if self.input_torque_nm is None:
            return
        expected = self.load_torque_nm * teeth[0] / teeth[1]
        if not math.isclose(self.input_torque_nm, expected, rel_tol=0.01):
            raise ScenarioError(
                f"operation input_torque_nm must be load_torque_nm * z1 / z2 = {expected:.6g} "
                f"within 1 %, got {self.input_torque_nm:.6g}"
            )


@register("load")
@dataclass(frozen=True)
class Load:
    """``[load]``: the load torque history on top of ``load_torque_nm``.

    ``constant``: T_L = T_0; ``cosine``: T_L = T_0 + amplitude_nm cos(2 pi frequency_hz t) (seed 000
    sec. 4.2); ``step``: T_L = T_0 + step_nm for t >= step_time_s (t = 0 at the start of the record).
    The history itself is :func:`gearmon.simulator.dynamics.grid.load_torque`.
    """

    kind: str = key(
        "constant",
        unit="",
        kind="str",
        choices=LOAD_KINDS,
        doc="constant; cosine T_0 + A cos(2 pi f t) (seed 000 sec. 4.2); step T_0 + dT for t >= t_s",
    )
    amplitude_nm: float = key(0.0, unit="N m", low=0.0, doc="cosine amplitude A")
    frequency_hz: float = key(0.0, unit="Hz", low=0.0, doc="cosine frequency f (> 0 for cosine)")
    step_nm: float = key(0.0, unit="N m", doc="step dT")
    step_time_s: float = key(0.0, unit="s", low=0.0, doc="step time t_s from the record start")

    def __post_init__(self) -> None:
        check_keys(self)
        if self.kind == "cosine" and not self.frequency_hz > 0.0:
            raise ScenarioError(
                f"load frequency_hz must be in (0, inf) for kind 'cosine', got {self.frequency_hz:g}"
            )


@register("sensor")
@dataclass(frozen=True)
class Sensor:
    """``[sensor]``: what is recorded and how.

    Parameters
    ----------
    sample_rate_hz : float
        Output sample rate [Hz], at most 100 kHz (required: never defaulted).
    duration_s : float
        Record length [s] after the start-up transient.
    quantity : str
        ``displacement`` [m], ``velocity`` [m/s] or ``acceleration`` [m/s^2] (rad for rotations).
    location : str or None
        One of :data:`LOCATIONS`; default (``None``) ``pinion_y`` (y along the line of action), or
        ``<gear>_housing`` (the housing acceleration at the bearing) when a ``[bearing]`` is
        present; with a bearing on each gear (``[[bearing]]``) the housing of the one with a
        defect, the pinion's when both or neither have one.
    noise_snr_db : float, optional
        Additive Gaussian noise with 10 log10(var(signal) / var(noise)) = noise_snr_db.
    noise_rms_si : float, optional
        Additive Gaussian noise of this standard deviation [the primary channel's SI unit]
        instead (a background whose level does not follow the signal's); not with
        ``noise_snr_db``.
    seed : int
        Seed of the noise generator (and, through its children, of the bearing jitter).
    tachometer : bool
        Add a once-per-revolution pinion tachometer channel (5 V pulse, 10 % of a revolution).
    channels : tuple of str
        Extra channels: ``dte``, ``mesh_force`` or ``<location>_<quantity>``.
    """

    sample_rate_hz: float = key(
        unit="Hz", low=100.0, high=100e3, doc="output sample rate (required: never defaulted)"
    )
    duration_s: float = key(
        unit="s", low=0.0, low_inclusive=False, doc="record length after the start-up transient"
    )
    quantity: str = key(
        "acceleration",
        unit="",
        kind="str",
        choices=QUANTITIES,
        doc="displacement [m], velocity [m/s] or acceleration [m/s^2] (rad for rotations)",
    )
    location: str | None = key(
        None,
        unit="",
        kind="str",
        choices=tuple(LOCATIONS) + DRIVETRAIN_LOCATIONS,
        pattern=NODE_SENSOR,
        pattern_name=NODE_SENSOR_NAME,
        doc="DOF recorded; default pinion_y, or the (faulty) bearing's housing with a "
        "[bearing]; a [drivetrain]'s housing_x or housing_y (default), or any node and DOF "
        "of its machine (node_6_u_y)",
    )
    noise_snr_db: float | None = key(
        None,
        unit="dB",
        low=-60.0,
        high=200.0,
        doc="additive Gaussian noise at this SNR, 10 log10(var(signal) / var(noise)); none if absent",
    )
    noise_rms_si: float | None = key(
        None,
        unit="SI",
        low=0.0,
        doc="additive Gaussian noise of this standard deviation, in the primary channel's SI "
        "unit (m/s^2, m/s or m); instead of noise_snr_db",
        source="a choice: a background of its own level, as a machine's other vibration is, "
        "independent of the fault's",
    )
    seed: int = key(
        0, unit="", kind="int", low=0, doc="seed of the noise; its children seed the bearing jitter"
    )
    tachometer: bool = key(
        False, unit="", kind="bool", doc="add a once-per-revolution pinion tachometer channel [V]"
    )
    channels: tuple[str, ...] = key(
        (),
        unit="",
        kind="any",
        doc="extra channels: dte, mesh_force or <location>_<quantity>; a [drivetrain]'s "
        "stage_<k>_dte and stage_<k>_mesh_force, and node_<k>_<dof>_<quantity>",
    )

    def __post_init__(self) -> None:
        check_keys(self)
        if self.noise_snr_db is not None and self.noise_rms_si is not None:
            raise ScenarioError(
                "sensor takes noise_snr_db or noise_rms_si (a noise relative to the signal or "
                "of its own level), not both"
            )
        chans = self.channels
        if not isinstance(chans, list | tuple):
            raise ScenarioError(f"sensor channels must be a list of names, got {chans!r}")
        chans = tuple(chans)
        locations = (*LOCATIONS, *DRIVETRAIN_LOCATIONS)
        allowed = EXTRA_CHANNELS + DRIVETRAIN_MESH_CHANNELS
        allowed += tuple(f"{loc}_{q}" for loc in locations for q in QUANTITIES)
        for c in chans:
            loc, _, q = c.rpartition("_") if isinstance(c, str) else ("", "", "")
            if c in allowed or (NODE_SENSOR.fullmatch(loc) and q in QUANTITIES):
                continue  # a [drivetrain] node's displacement, velocity or acceleration
            hint = nearest(str(c), allowed)
            raise ScenarioError(
                "sensor channels entry must be dte, mesh_force or <location>_<quantity> "
                f"(locations {' | '.join(locations)}; quantities {' | '.join(QUANTITIES)}), "
                "or a [drivetrain]'s stage_<k>_dte, stage_<k>_mesh_force or "
                f"node_<k>_<dof>_<quantity>, got {c!r}"
                + (f" (did you mean {hint!r}?)" if hint else "")
            )
        object.__setattr__(self, "channels", chans)


_SUPPORT_SOURCE = (
    "Chaari, Fakhfakh & Haddar (2009), Eur. J. Mech. A/Solids 28(3), 461-468, "
    "doi:10.1016/j.euromechsol.2008.07.007; Mohammed, Rantatalo & Aidanpaa (2013), Eng. Fail. "
    "Anal. 34, 235-251 (seed 001's own table was lost in extraction)"
)


@register("dynamics")
@dataclass(frozen=True)
class Dynamics:
    """``[dynamics]``: the lumped model's parameters, each default with its source.

    Masses ``mass_kg`` = (m1, m2) [kg] and inertias ``inertia_kg_m2`` = (I1, I2) [kg m^2] default to
    discs of the root and bore radii at ``density_kg_m3`` (seed 001 does not list them). The
    internal rate is the smallest multiple of the output rate with at least
    ``steps_per_mesh_period`` steps per mesh period and ``steps_per_mode_period`` steps per period
    of the highest natural frequency. The default 17 gives 200 kHz for the seed pair at 20 kHz
    output, where the dynamic transmission error is within 1 % RMS of a converged (8x finer)
    solution (benchmarks/bench_dynamics.py: 0.9 %). The mesh error is
    e(t) = e_m + e_r sin(2 pi f_m t + phase); seed 000's values were lost, so it is off by default.
    """

    support_stiffness_n_m: float = key(
        1e8,
        unit="N/m",
        low=0.0,
        low_inclusive=False,
        doc="radial stiffness of each gear's (bearing) support, x and y",
        source=_SUPPORT_SOURCE,
    )
    support_damping_ns_m: float | None = key(
        None,
        unit="N s/m",
        low=0.0,
        doc="support damping; default from support_damping_ratio",
    )
    support_damping_ratio: float = key(
        0.05,
        unit="-",
        low=0.0,
        high=1.0,
        doc="modal damping ratio of each support mode, c = 2 zeta sqrt(k m)",
        source="assumed (not in the seeds), mid-range of the usual 0.02-0.1 of bearing supports",
    )
    mass_kg: tuple[float, float] | None = key(
        None,
        unit="kg",
        low=0.0,
        low_inclusive=False,
        items=2,
        doc="[pinion, gear] masses; default discs between root and bore radius",
    )
    inertia_kg_m2: tuple[float, float] | None = key(
        None,
        unit="kg m^2",
        low=0.0,
        low_inclusive=False,
        items=2,
        doc="[pinion, gear] polar inertias; default discs between root and bore radius",
    )
    density_kg_m3: float = key(
        7850.0, unit="kg/m^3", low=0.0, low_inclusive=False, doc="density of the disc bodies",
        source="steel",
    )  # fmt: skip
    input_shaft_stiffness_nm_rad: float | None = key(
        None,
        unit="N m/rad",
        low=0.0,
        low_inclusive=False,
        doc="torsional stiffness of the input shaft; default G pi d^4 / (32 L) of a solid shaft "
        "of the pinion bore diameter",
        source="Timoshenko & Goodier (1970), Theory of Elasticity, ch. 10",
    )
    input_shaft_length_mm: float = key(
        100.0,
        unit="mm",
        low=0.0,
        low_inclusive=False,
        doc="length L of the input shaft (for its default stiffness)",
        source="assumed (not in the seeds): a short coupling shaft; sets the drive-line mode only",
    )
    input_shaft_damping_ratio: float = key(
        0.05, unit="-", low=0.0, high=1.0, doc="damping ratio of the drive-line mode",
        source="assumed (not in the seeds), as support_damping_ratio",
    )  # fmt: skip
    mesh_damping_ratio: float = key(
        0.07,
        unit="-",
        low=0.0,
        high=1.0,
        doc="mesh damping c_m = 2 zeta sqrt(k m_e)",
        source="seeds 000/001 give 0.03-0.17; Kahraman & Singh (1990), J. Sound Vib. 142(1), "
        "49-75, use 0.07",
    )
    mesh_error_mean_um: float = key(0.0, unit="um", doc="mean mesh error e_m")
    mesh_error_amplitude_um: float = key(
        0.0, unit="um", low=0.0, doc="mesh error amplitude e_r at the mesh frequency"
    )
    mesh_error_phase_deg: float = key(0.0, unit="deg", doc="phase of the mesh error")
    rigid_input: bool = key(
        False, unit="", kind="bool", doc="the pinion follows the motor exactly (5 DOF)"
    )
    settling_time_s: float | None = key(
        None,
        unit="s",
        low=0.0,
        doc="time simulated before the record; default ln(1000) / sigma_min of the slowest mode",
    )
    steps_per_mesh_period: int = key(
        64, unit="", kind="int", low=4, high=1e5, doc="least internal steps per mesh period",
        source="a floor: the mode rule binds in every library scenario (10 vs 3 steps per sample)",
    )  # fmt: skip
    steps_per_mode_period: int = key(
        17,
        unit="",
        kind="int",
        low=2,
        high=1e4,
        doc="least internal steps per period of the highest mode",
        source="0.9 % DTE error against an 8x finer solution (benchmarks/bench_dynamics.py)",
    )

    def __post_init__(self) -> None:
        check_keys(self)


@register("backlash")
@dataclass(frozen=True)
class Backlash:
    """``[backlash]``: dead zone of half-width ``half_width_um`` (seed 004 eq. 4)."""

    half_width_um: float = key(
        0.0, unit="um", low=0.0, doc="half-width b of the backlash dead zone (seed 004 eq. 4)"
    )
    enabled: bool = key(True, unit="", kind="bool", doc="apply the backlash function")

    def __post_init__(self) -> None:
        check_keys(self)

    @property
    def half_width(self) -> float:
        """The half-width in effect [m]: 0 when disabled."""
        return self.half_width_um * 1e-6 if self.enabled else 0.0


#: the tables a ``[bearing_rig]`` scenario may have (every other table describes the gears)
RIG_TABLES = ("bearing_rig", "bearing", "sensor")
#: the sensor locations of the rig: its journal (the ``pinion`` node, x and y) and the housing
#: (y, the direction of the radial load)
RIG_LOCATIONS = ("pinion_housing", "pinion_x", "pinion_y")


@register("bearing_rig")
@dataclass(frozen=True)
class BearingRig:
    """``[bearing_rig]``: a bearing test rig instead of a gear pair.

    A journal of mass ``journal_mass_kg`` under a constant radial load, turning at
    ``shaft_speed_rpm`` in the scenario's one ``[bearing]`` (the nonlinear rolling bearing,
    with its defect if any), whose outer race sits in the housing mode of that table
    (``housing_frequency_hz``, ``housing_damping_ratio``, ``housing_mass_kg``): the rig of
    :func:`gearmon.simulator.bearings.rig.simulate_bearing_rig`, after Sawalhi & Randall (2008).
    A scenario with this table has no ``[gear_pair]``, ``[[crack]]`` or other gear table; its
    ``[sensor]`` records the housing (default) or the journal.

    Parameters
    ----------
    shaft_speed_rpm : float
        Shaft (inner-ring) speed [rev/min].
    radial_load_n : float
        Constant radial load on the journal [N], along -y.
    journal_mass_kg : float
        Mass of the journal [kg].
    min_internal_rate_hz : float
        Least integration rate [Hz]; the rate is the smallest multiple of the output rate at
        or above this and 20 x the housing frequency.
    settling_time_s : float
        Simulated and discarded before the record [s]: the journal and the housing start at
        their static equilibrium, so only the first impacts' ring-down is left out.
    """

    shaft_speed_rpm: float = key(
        unit="rev/min", low=0.0, low_inclusive=False, high=60_000.0,
        doc="shaft (inner-ring) speed",
    )  # fmt: skip
    radial_load_n: float = key(
        1000.0, unit="N", low=0.0, low_inclusive=False, high=1e6,
        doc="constant radial load on the journal, along -y",
        source="assumed (the CWRU rig's bearing load is not published): about the static "
        "load of a 2 hp motor's rotor and coupling on its drive-end bearing",
    )  # fmt: skip
    journal_mass_kg: float = key(
        0.5, unit="kg", low=0.0, low_inclusive=False,
        doc="mass of the journal on the bearing",
        source="assumed: about the seed pinion's disc mass (the rig's default)",
    )  # fmt: skip
    min_internal_rate_hz: float = key(
        200e3, unit="Hz", low=10e3, high=10e6,
        doc="least integration rate (also at least 20 x the housing frequency)",
        source="convergence at 12 kHz out, 3 kHz housing, inner defect: waveform 1.2 %, RMS "
        "0.3 % from a 4x finer rate (17 % and 1 % at 100 kHz); "
        "tests/simulator/simulation/test_rig_scenario.py",
    )  # fmt: skip
    settling_time_s: float = key(
        0.02, unit="s", low=0.0, high=10.0,
        doc="simulated and discarded before the record",
        source="a choice: 20 ms is 40 housing time constants at 3 kHz and 5 % damping",
    )  # fmt: skip

    def __post_init__(self) -> None:
        check_keys(self)


#: the tables a ``[drivetrain]`` scenario may have (its cracks are on the first stage)
DRIVETRAIN_TABLES = (
    "drivetrain", "operation", "sensor", "crack", "stiffness", "bearing", "shaft_crack",
)  # fmt: skip
#: the library's finite-element machines (:mod:`gearmon.simulator.drivetrain`)
DRIVETRAIN_MACHINES = ("two_stage", "locomotive")


@register("drivetrain")
@dataclass(frozen=True)
class DrivetrainTable:
    """``[drivetrain]``: a finite-element drivetrain of the library instead of a gear pair.

    The machine is built by :mod:`gearmon.simulator.drivetrain` (``two_stage``: seed 002's
    two-stage gearbox, :func:`gearmon.simulator.drivetrain.two_stage.two_stage_gearbox`;
    ``locomotive``: seed 003's helical drive,
    :func:`gearmon.simulator.drivetrain.locomotive.locomotive_drive`), reduced by Craig-Bampton
    and integrated by the assembly engine at a constant input speed (``[operation]
    input_speed_rpm``, one value) and output torque (``load_torque_nm``: the second stage's gear
    or the locomotive's axle). Its ``[[crack]]`` tables crack the first pair (``gear =
    "pinion"``: the input shaft's pinion); ``[stiffness]`` sets the TVMS; one ``[bearing]``
    (``gear = "pinion"``) makes the input shaft's bearing at the sensor (seed 002's node 5, the
    locomotive's motor-side pinion bearing) the nonlinear rolling bearing, with its defect, the
    others staying linear; a ``[shaft_crack]`` is a breathing crack in the input shaft between
    its bearings (its shaft keys state the machine's: 16.7 mm over 160 mm with the pinion at 40
    mm for ``two_stage``, 120 mm over 400 mm with the pinion at 200 mm for ``locomotive``). No
    ``[gear_pair]``, ``[load]`` or ``[dynamics]``: the machine defines them.

    Parameters
    ----------
    machine : str
        The library machine.
    refine : int
        Each of the machine's shaft elements cut into this many (a convergence check).
    settling_time_s : float
        Simulated and discarded before the record [s].
    gyroscopic : bool
        Add the gyroscopic terms at the input speed (dense: slower).
    """

    machine: str = key(
        unit="", kind="str", choices=DRIVETRAIN_MACHINES,
        doc="the library machine (two_stage: seed 002's two-stage gearbox; locomotive: seed "
        "003's helical drive)",
    )  # fmt: skip
    refine: int = key(
        1, unit="", kind="int", low=1, high=8,
        doc="each shaft element cut into this many",
        source="1 keeps seed 002's 12/8/9 elements (refining 2x moves the first 5 modes by "
        "under 3e-5)",
    )  # fmt: skip
    settling_time_s: float = key(
        0.05, unit="s", low=0.0, high=10.0,
        doc="simulated and discarded before the record",
        source="a choice: the slowest mode (208 Hz, 2 % Rayleigh damping) decays by 1/e in "
        "38 ms; the run starts from the static state at mean mesh stiffness",
    )  # fmt: skip
    gyroscopic: bool = key(
        False, unit="", kind="bool",
        doc="add the gyroscopic terms at the input speed",
        source="off: at 1500 rpm they move the housing RMS by 0.3 %",
    )  # fmt: skip

    def __post_init__(self) -> None:
        check_keys(self)
