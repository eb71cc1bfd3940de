"""The labels and metadata a simulated :class:`~gearmon.simulator.simulation.record.Record` carries.

Every scenario parameter (defaults spelled out), the labels a dataset or classifier needs
(``condition``, ``faults``, ``load_kind``, ``crack_severity`` of the deepest crack,
``bearing_defect``, crack gear, tooth, depth in percent and mm, angle and case,
fluctuation amplitude and frequency, speed), the seed, the gearmon version, and what the run
found (natural frequencies, settling time, internal rate, decimation).

Bearings: ``bearings`` lists one dict per rolling bearing (the pinion's first; empty without
one), each with the keys of the single-bearing ``bearing`` entry (gear, defect, loads,
stiffness, damping, fault frequencies, the jitter's seed as the run drew it). ``bearing`` is
``None`` without a bearing, that same dict (plus the Newton iterations) with one, and with a
bearing on each gear a summary ``{"gear": "both", "count": 2, "newton_iterations_mean": ...,
"newton_iterations_max": ...}``.
"""

from __future__ import annotations

import functools
import math
from typing import TYPE_CHECKING, Any

from gearmon import __version__
from gearmon.simulator.cracks.tooth import resolve_crack
from gearmon.simulator.dynamics.supports import JITTER_STREAM
from gearmon.simulator.geometry import HelicalPair
from gearmon.simulator.scenario import Scenario
from gearmon.simulator.simulation import acquisition

if TYPE_CHECKING:
    from gearmon.simulator.simulation.plan import Plan

__all__ = [
    "SEVERITY_CLASSES",
    "SEVERITY_EDGES_PERCENT",
    "bearing_defect",
    "condition",
    "crack_labels",
    "crack_severity",
    "drivetrain_metadata",
    "faults",
    "metadata",
    "rig_metadata",
]

#: crack-severity classes, in order of depth
SEVERITY_CLASSES = ("none", "incipient", "moderate", "severe")
#: their half-open depth bins [edge_k, edge_k+1) of the crack depth 100 q / (2 q0) [%] (the
#: datasets issue's classes: none [0, 5), incipient [5, 25), moderate [25, 50), severe [50, 100])
SEVERITY_EDGES_PERCENT = (0.0, 5.0, 25.0, 50.0, 100.0)


def faults(scenario: Scenario) -> list[str]:
    """The faults present, in the order ``crack``, ``shaft_crack``, ``bearing``.

    ``condition`` is ``healthy``, the single fault, or ``compound`` for two or more; this list
    tells the compound records apart (tooth crack + bearing: ``["crack", "bearing"]``; shaft
    crack + bearing: ``["shaft_crack", "bearing"]``). A shaft crack of depth ratio 0 is no fault,
    nor is a rolling bearing without a defect (a healthy nonlinear support); which bearing has the
    defect is in the ``bearings`` metadata (``gear``, ``defect_location``).
    """
    shaft = scenario.section("shaft_crack")
    return [
        name
        for name, present in (
            ("crack", bool(scenario.cracks)),
            ("shaft_crack", shaft is not None and shaft.depth_ratio > 0),
            ("bearing", any(b.defect is not None for b in scenario.bearings)),
        )
        if present
    ]


def crack_severity(depth_percent: float) -> str:
    """The severity class of a crack depth [%]: the bin of :data:`SEVERITY_EDGES_PERCENT` it is in.

    Examples
    --------
    >>> [crack_severity(d) for d in (0.0, 4.99, 5.0, 24.9, 25.0, 50.0, 70.0)]
    ['none', 'none', 'incipient', 'incipient', 'moderate', 'severe', 'severe']
    """
    d = float(depth_percent)
    if not 0.0 <= d <= SEVERITY_EDGES_PERCENT[-1]:
        raise ValueError(f"crack depth_percent must be in [0, 100], got {d:g}")
    for name, high in zip(SEVERITY_CLASSES, SEVERITY_EDGES_PERCENT[1:], strict=True):
        if d < high:
            return name
    return SEVERITY_CLASSES[-1]  # 100 % closes the last bin


def bearing_defect(scenario: Scenario) -> str:
    """``none``, or the defect location of the scenario's rolling bearings (``outer``, ``inner``,
    ``element``; two different ones joined by ``+`` in alphabetical order)."""
    found = sorted({b.defect.location for b in scenario.bearings if b.defect is not None})
    return "+".join(found) if found else "none"


def condition(scenario: Scenario) -> str:
    """``healthy``, ``crack``, ``shaft_crack``, ``bearing``, or ``compound`` (two or more faults)."""
    found = faults(scenario)
    if not found:
        return "healthy"
    return found[0] if len(found) == 1 else "compound"


@functools.lru_cache(maxsize=256)
def _resolved(pair: Any, crack: Any) -> Any:
    # a dataset draws many records per crack set: resolve each (pair, crack) once (~2 ms each)
    return resolve_crack(crack, pair.gear(0 if crack.gear == "pinion" else 1).outline)


def crack_labels(pair: Any, cracks: Any) -> dict[str, list]:
    """Per-crack labels, resolved on the tooth (a crack given in mm also gets its percent)."""
    out: dict[str, list] = {
        "crack_gear": [],
        "crack_tooth": [],
        "crack_depth_percent": [],
        "crack_depth_mm": [],
        "crack_angle_deg": [],
        "crack_case": [],
    }
    for c in cracks:
        geom = _resolved(pair, c)
        out["crack_gear"].append(c.gear)
        out["crack_tooth"].append(int(c.tooth))
        out["crack_depth_percent"].append(float(geom.percent))
        out["crack_depth_mm"].append(float(geom.depth_mm))
        out["crack_angle_deg"].append(None if c.angle_deg is None else float(c.angle_deg))
        out["crack_case"].append(None if geom.case is None else int(geom.case))
    return out


def metadata(scenario: Scenario, plan: Plan) -> dict[str, Any]:
    """The record's metadata: every parameter, the labels, what the run found (module docstring)."""
    op = scenario.section("operation")
    load = scenario.section("load")
    sensor = scenario.section("sensor")
    cracks = scenario.cracks
    shaft = scenario.section("shaft_crack")
    m = plan.model
    listed = [
        _bearing_entry(m, plan, sensor, brg, bm)
        for brg, bm in zip(scenario.bearings, plan.bearings, strict=True)
    ]
    meta_bearing = None
    if len(listed) == 1:
        meta_bearing = dict(listed[0])
    elif len(listed) == 2:
        meta_bearing = {"gear": "both", "count": 2}
    per_crack = crack_labels(scenario.gear_pair, cracks)
    return {
        "scenario": scenario.name,
        "condition": condition(scenario),
        "faults": faults(scenario),
        "load_kind": load.kind,
        "crack_severity": crack_severity(max(per_crack["crack_depth_percent"], default=0.0)),
        "bearing_defect": bearing_defect(scenario),
        **per_crack,
        "shaft_crack_depth_ratio": None if shaft is None else shaft.depth_ratio,
        "fluctuation_amplitude_nm": load.amplitude_nm if load.kind == "cosine" else 0.0,
        "fluctuation_frequency_hz": load.frequency_hz if load.kind == "cosine" else 0.0,
        "input_speed_rpm": list(op.speed_range_rpm),
        "load_torque_nm": op.load_torque_nm,
        "seed": int(sensor.seed),
        "gearmon_version": __version__,
        "signal_name": plan.channel_names[0],
        "sample_rate_hz": float(sensor.sample_rate_hz),
        "internal_rate_hz": plan.fs_internal,
        "settling_time_s": plan.settling_time,
        "natural_frequencies_hz": [float(f) for f in plan.natural_frequencies],
        "mean_mesh_stiffness_n_m": plan.tvms.mean(),
        "mesh_damping_ratio": m.mesh_damping_ratio,
        "equivalent_mass_kg": m.equivalent_mass,
        "masses_kg": list(m.bodies.mass),
        "inertias_kg_m2": list(m.bodies.inertia),
        "bodies_source": m.bodies.source,
        "support_stiffness_n_m": list(m.support_stiffness),
        "support_damping_ns_m": list(m.support_damping),
        "input_shaft_stiffness_nm_rad": m.shaft_stiffness,
        "input_shaft_damping_nms_rad": m.shaft_damping,
        "decimation": _decimation(sensor, plan.factor),
        "parameters": scenario.to_dict(),
        "bearing": meta_bearing,
        "bearings": listed,
    }


def rig_metadata(
    scenario: Scenario,
    *,
    signal_name: str,
    internal_rate_hz: float,
    factor: int,
    radial_stiffness: float,
    damping: float,
    newton_iterations: tuple[float, int],
) -> dict[str, Any]:
    """The metadata of a ``[bearing_rig]`` record: the keys of :func:`metadata` that a rig has
    (no crack, no gear, a constant load: ``crack_severity`` is ``none``, ``load_torque_nm`` 0),
    the bearing entry, and the rig's own values under ``rig``."""
    rig = scenario.section("bearing_rig")
    sensor = scenario.section("sensor")
    brg = scenario.bearings[0]
    entry = _bearing_dict(
        brg, sensor, radial_load=float(rig.radial_load_n), load_angle_deg=270.0,  # along -y
        radial_stiffness=float(radial_stiffness), damping=float(damping),
        shaft_hz=rig.shaft_speed_rpm / 60.0, journal=None, stream=JITTER_STREAM,
    )  # fmt: skip
    return {
        "scenario": scenario.name,
        "condition": condition(scenario),
        "faults": faults(scenario),
        "load_kind": "constant",
        "crack_severity": SEVERITY_CLASSES[0],
        "bearing_defect": bearing_defect(scenario),
        **crack_labels(None, ()),
        "shaft_crack_depth_ratio": None,
        "fluctuation_amplitude_nm": 0.0,
        "fluctuation_frequency_hz": 0.0,
        "input_speed_rpm": [rig.shaft_speed_rpm, rig.shaft_speed_rpm],
        "load_torque_nm": 0.0,
        "seed": int(sensor.seed),
        "gearmon_version": __version__,
        "signal_name": signal_name,
        "sample_rate_hz": float(sensor.sample_rate_hz),
        "internal_rate_hz": float(internal_rate_hz),
        "settling_time_s": float(rig.settling_time_s),
        "natural_frequencies_hz": [float(brg.housing_frequency_hz)],
        "rig": {
            "journal_mass_kg": float(rig.journal_mass_kg),
            "radial_load_n": float(rig.radial_load_n),
            "housing_frequency_hz": float(brg.housing_frequency_hz),
        },
        "decimation": _decimation(sensor, factor),
        "parameters": scenario.to_dict(),
        "bearing": {
            **entry,
            "newton_iterations_mean": newton_iterations[0],
            "newton_iterations_max": newton_iterations[1],
        },
        "bearings": [entry],
    }


def drivetrain_metadata(
    scenario: Scenario, machine: Any, plan: Any, *, signal_name: str, factor: int
) -> dict[str, Any]:
    """The metadata of a ``[drivetrain]`` record: the keys of :func:`metadata` a drivetrain has
    (its cracks resolved on the first stage; the rolling bearing's entry when it has one, the
    other bearings linear; a constant load), and the machine's own values under
    ``drivetrain`` (each mesh's frequency and mean stiffness, the DOFs integrated)."""
    op = scenario.section("operation")
    sensor = scenario.section("sensor")
    dt = scenario.section("drivetrain")
    shaft = scenario.section("shaft_crack")
    first = machine.meshes[0].pair
    if isinstance(first, HelicalPair):  # its cracks are the transverse slices'
        first = first.transverse()
    per_crack = crack_labels(first, scenario.cracks)
    entry = None
    if scenario.bearings:
        b = plan.bearing
        entry = _bearing_dict(
            scenario.bearings[0], sensor, radial_load=b["radial_load"],
            load_angle_deg=b["load_angle_deg"], radial_stiffness=b["radial_stiffness"],
            damping=b["damping"], shaft_hz=op.speed_range_rpm[0] / 60.0, journal=None,
            stream=JITTER_STREAM,
        )  # fmt: skip
        entry["node"] = "input shaft bearing at the sensor (seed 002's node 5)"
    speed = op.speed_range_rpm[0] * 2.0 * math.pi / 60.0
    return {
        "scenario": scenario.name,
        "condition": condition(scenario),
        "faults": faults(scenario),
        "load_kind": "constant",
        "crack_severity": crack_severity(max(per_crack["crack_depth_percent"], default=0.0)),
        "bearing_defect": bearing_defect(scenario),
        **per_crack,
        "shaft_crack_depth_ratio": None if shaft is None else shaft.depth_ratio,
        "fluctuation_amplitude_nm": 0.0,
        "fluctuation_frequency_hz": 0.0,
        "input_speed_rpm": list(op.speed_range_rpm),
        "load_torque_nm": op.load_torque_nm,
        "seed": int(sensor.seed),
        "gearmon_version": __version__,
        "signal_name": signal_name,
        "sample_rate_hz": float(sensor.sample_rate_hz),
        "internal_rate_hz": float(plan.fs_internal),
        "settling_time_s": float(dt.settling_time_s),
        "natural_frequencies_hz": [float(f) for f in plan.natural_frequencies],
        "drivetrain": {
            "machine": dt.machine,
            "refine": int(dt.refine),
            "dofs_integrated": int(plan.problem.mass.shape[0]),
            "gyroscopic": bool(dt.gyroscopic),
            "meshes": [
                {
                    "name": m.name,
                    "teeth": list(m.pair.teeth),
                    "mesh_frequency_hz": m.mesh_frequency(speed),
                    "mean_mesh_stiffness_n_m": m.tvms.mean(),
                }
                for m in machine.meshes
            ],
            "shaft_cracks": [
                {
                    "nodes": [c.node_1, c.node_2],
                    "depth_mm": 1e3 * c.depth,
                    "depth_ratio": c.depth / c.crack.element.outer_diameter,
                    "shaft_diameter_mm": 1e3 * c.crack.element.outer_diameter,
                    "breathing": c.crack.breathing,
                    "open_stiffness_loss": list(c.crack.open_stiffness),
                }
                for c in machine.shaft_cracks
            ],
        },
        "decimation": _decimation(sensor, factor),
        "parameters": scenario.to_dict(),
        "bearing": entry,
        "bearings": [] if entry is None else [entry],
    }


def _bearing_entry(m: Any, plan: Plan, sensor: Any, brg: Any, bm: Any) -> dict:
    """The metadata of one bearing (``bm`` its BearingModel, with the jitter stream it drew)."""
    fr = plan.speed.omega0 / (2 * math.pi) * (1.0 if bm.gear == 0 else m.ratio)
    journal = None  # the flexible pinion shaft of a [shaft_crack] between pinion and bearing
    if "pinion_journal_x" in m.dof:
        jx = m.index("pinion_journal_x")
        journal = {
            "mass_kg": float(m.mass[jx]),
            "shaft_stiffness_n_m": float(-m.k0[m.index("pinion_x"), jx]),
        }
    return _bearing_dict(
        brg, sensor, radial_load=bm.radial_load, load_angle_deg=bm.load_angle_deg,
        radial_stiffness=bm.arrays.radial_stiffness, damping=bm.arrays.damping, shaft_hz=fr,
        journal=journal, stream=bm.jitter_stream,
    )  # fmt: skip


def _bearing_dict(
    brg: Any,
    sensor: Any,
    *,
    radial_load: float,
    load_angle_deg: float,
    radial_stiffness: float,
    damping: float,
    shaft_hz: float,
    journal: dict | None,
    stream: int,
) -> dict:
    """One bearing's metadata entry (gear records and rig records alike)."""
    fq = brg.frequencies()
    fr = shaft_hz
    return {
        "gear": brg.gear,
        "defect_location": None if brg.defect is None else brg.defect.location,
        "radial_load_n": radial_load,
        "load_angle_deg": load_angle_deg,
        "radial_stiffness_n_m": radial_stiffness,
        "damping_ns_m": damping,
        "housing_stiffness_n_m": brg.housing_stiffness,
        "housing_damping_ns_m": brg.housing_damping,
        "shaft_frequency_hz": fr,
        "bpfo_hz": fq.bpfo * fr,
        "bpfi_hz": fq.bpfi * fr,
        "bsf_hz": fq.bsf * fr,
        "ftf_hz": fq.ftf * fr,
        "journal": journal,
        "jitter_seed": (
            f"numpy SeedSequence({int(sensor.seed)}).spawn({stream + 1})[{stream}] "
            f"([sensor] seed, child {stream})"
        ),
    }


def _decimation(sensor: Any, factor: int) -> dict:
    """The anti-alias filter and decimation of a record."""
    return {
        "factor": int(factor),
        "passband_hz": acquisition.PASSBAND * sensor.sample_rate_hz,
        "stopband_hz": acquisition.STOPBAND * sensor.sample_rate_hz,
        "attenuation_db": acquisition.ATTENUATION_DB,
    }
