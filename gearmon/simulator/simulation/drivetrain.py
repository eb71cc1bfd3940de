"""The record of a finite-element drivetrain: integrate its plan, decimate its channels.

:func:`simulate_drivetrain` plans the run
(:meth:`gearmon.simulator.drivetrain.model.Drivetrain.plan`, with the decimation filter's margin), integrates it with the assembly engine
(:func:`gearmon.simulator.dynamics.newmark.solver.integrate`) and decimates each sensor's acceleration
and each mesh's DTE and force to the output rate with the anti-alias filter of every gearmon
record (:func:`gearmon.simulator.simulation.acquisition.decimate`). Constant speed and load; not
yet reachable from scenario files.

References
----------
Newmark, N. M. (1959). J. Eng. Mech. Div. ASCE 85(EM3), 67-94.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from gearmon.errors import ScenarioError, SimulationError
from gearmon.simulator.cracks.tooth import check_crack_teeth
from gearmon.simulator.drivetrain.locomotive import locomotive_drive, locomotive_pair
from gearmon.simulator.drivetrain.model import Drivetrain, StepPlan
from gearmon.simulator.drivetrain.two_stage import stage_1_pair, two_stage_gearbox
from gearmon.simulator.dynamics.newmark import integrate
from gearmon.simulator.dynamics.supports import JITTER_STREAM, jitter_rng
from gearmon.simulator.scenario import Scenario
from gearmon.simulator.sections import DRIVETRAIN_MESH_CHANNELS, NODE_SENSOR, QUANTITIES
from gearmon.simulator.simulation import acquisition
from gearmon.simulator.simulation.labels import drivetrain_metadata
from gearmon.simulator.simulation.record import CHANNEL_UNITS, UNITS, Record

#: the library's machines by their ``[drivetrain] machine`` name: (builder, first-stage pair)
MACHINES = {
    "two_stage": (two_stage_gearbox, stage_1_pair),
    "locomotive": (locomotive_drive, locomotive_pair),
}

__all__ = ["DrivetrainRecord", "simulate_drivetrain", "simulate_drivetrain_scenario"]


@dataclass(frozen=True)
class DrivetrainRecord:
    """A drivetrain record at the output rate.

    Attributes
    ----------
    time : ndarray, shape (n,)
        [s] from 0.
    channels : dict
        Sensor accelerations [m/s^2], and ``<mesh>_dte`` [m] and ``<mesh>_force`` [N].
    plan : StepPlan
        What was integrated (rates, modes, the problem).
    """

    time: np.ndarray
    channels: dict[str, np.ndarray]
    plan: StepPlan


def simulate_drivetrain(
    drivetrain: Drivetrain,
    *,
    speed_rpm: float,
    load_torque_nm: float,
    duration_s: float = 1.0,
    sample_rate_hz: float = 20e3,
    reduce: bool = True,
    factor: int | None = None,
    settling_time_s: float = 0.05,
    modal: bool = True,
    gyroscopic: bool = False,
    outputs: list[tuple[str, int]] | None = None,
    max_steps: float = math.inf,
    max_memory: float = math.inf,
    bearing_rng: Any = 0,
) -> DrivetrainRecord:
    """Simulate ``drivetrain`` at constant speed and load.

    Parameters
    ----------
    drivetrain : Drivetrain
    speed_rpm, load_torque_nm : float
        Input speed [rpm] and output torque [N m].
    duration_s, sample_rate_hz : float
        Record length [s] and rate [Hz].
    reduce : bool
        Craig-Bampton reduction (default) or the full model.
    factor : int, optional
        Internal rate over the output rate; default from the highest mode kept.
    settling_time_s : float
        Run before t = 0 [s].
    modal, gyroscopic : bool
        As :meth:`~gearmon.simulator.drivetrain.model.Drivetrain.plan`.
    outputs : list of (str, int), optional
        Recorded sensor channels, as :meth:`~gearmon.simulator.drivetrain.model.Drivetrain.plan`.
    max_steps, max_memory : float
        Limits checked before the run, as :meth:`~gearmon.simulator.drivetrain.model.Drivetrain.plan`.
    bearing_rng : numpy.random.Generator, int or None
        Seed of a rolling bearing's element jitter.

    Returns
    -------
    DrivetrainRecord

    References
    ----------
    See the module docstring.
    """
    plan = drivetrain.plan(
        speed_rpm=speed_rpm, load_torque_nm=load_torque_nm, duration_s=duration_s,
        sample_rate_hz=sample_rate_hz, reduce=reduce, factor=factor,
        settling_time_s=settling_time_s, margin=acquisition.margin, modal=modal,
        gyroscopic=gyroscopic, outputs=outputs, max_steps=max_steps, max_memory=max_memory,
        bearing_rng=bearing_rng,
    )  # fmt: skip
    res = integrate(plan.problem)
    if res.status:
        raise SimulationError(
            f"the drivetrain run diverged at step {res.status} of {plan.problem.t.size - 1}"
        )
    n_out = round(duration_s * sample_rate_hz)
    n_mesh = len(drivetrain.meshes)  # the terms after them are the supports' dashpots
    rows = np.vstack([res.values.T, res.dte[:, :n_mesh].T, res.force[:, :n_mesh].T])
    out = acquisition.decimate(rows, plan.factor, n_out)
    names = list(plan.channels)
    names += [f"{m.name}_dte" for m in drivetrain.meshes]
    names += [f"{m.name}_force" for m in drivetrain.meshes]
    return DrivetrainRecord(
        time=np.arange(n_out) / sample_rate_hz,
        channels=dict(zip(names, out, strict=True)),
        plan=plan,
    )


def _node_dof(machine: Drivetrain, name: str, node: int, dof: str) -> tuple[int, str]:
    """``(node, dof)`` of a ``node_<k>_<dof>`` sensor, checked against the machine."""
    a = machine.assembly
    if node >= a.n_nodes:
        raise ScenarioError(
            f"sensor node_{node}_{dof}: the {name} machine has nodes 0 to {a.n_nodes - 1}"
        )
    if a.dof(node, dof) in a.fixed:
        raise ScenarioError(f"sensor node_{node}_{dof}: that DOF is fixed in the {name} machine")
    return node, dof


def simulate_drivetrain_scenario(
    scenario: Scenario, *, max_steps: float = math.inf, max_memory: float = math.inf
) -> Record:
    """The record of a ``[drivetrain]`` scenario.

    The machine of ``[drivetrain] machine`` is built with the scenario's stage-1 cracks,
    ``[stiffness]`` options and ``[operation]`` torque and initial angle, simulated at its
    speed (:func:`simulate_drivetrain`), and made a record as a gear record is: the primary
    channel ``<location>_<quantity>_<unit>`` (default the housing y acceleration) and any
    extra ``[sensor] channels`` (other housing DOFs and quantities; any node's DOF,
    ``node_<k>_<dof>``, in m or rad; each stage's ``stage_<k>_dte_m`` and
    ``stage_<k>_mesh_force_n``), the sensor's noise and tachometer
    (:func:`gearmon.simulator.simulation.acquisition.add_sensor_outputs`), the metadata
    (:func:`gearmon.simulator.simulation.labels.drivetrain_metadata`).

    Parameters
    ----------
    scenario : Scenario
        A scenario of kind ``"drivetrain"``.
    max_steps, max_memory : float
        Refuse a run of more internal steps or bytes (about) before it starts.

    Returns
    -------
    Record

    References
    ----------
    See the module docstring.
    """
    if scenario.kind != "drivetrain":
        raise TypeError(f"takes a [drivetrain] scenario, got {scenario.kind!r}")
    dt = scenario.section("drivetrain")
    op = scenario.section("operation")
    sensor = scenario.section("sensor")
    if op is None or sensor is None:
        raise ScenarioError(
            f"a [drivetrain] scenario needs [{'operation' if op is None else 'sensor'}]"
        )
    build, first_stage = MACHINES[dt.machine]
    check_crack_teeth(
        scenario.cracks, first_stage().teeth, where="[[crack]] (stage 1)", error=ScenarioError
    )
    machine = build(
        cracks=scenario.cracks,
        stiffness=scenario.section("stiffness"),
        load_torque_nm=op.load_torque_nm,
        refine=dt.refine,
        initial_angle=math.radians(op.initial_pinion_angle_deg),
        bearing=scenario.bearings[0] if scenario.bearings else None,
        shaft_crack=scenario.section("shaft_crack"),
    )
    location = sensor.location or "housing_y"
    wanted = [f"{location}_{sensor.quantity}"]
    wanted += [c for c in sensor.channels if c not in wanted and c not in DRIVETRAIN_MESH_CHANNELS]
    meshes = [c for c in sensor.channels if c in DRIVETRAIN_MESH_CHANNELS]
    outputs = []
    for w in wanted:
        loc, q = w.rsplit("_", 1)
        outputs.append((loc, QUANTITIES.index(q)))
        node = NODE_SENSOR.fullmatch(loc)
        if node is not None:
            machine.sensors[loc] = _node_dof(machine, dt.machine, int(node[1]), node[2])
    rpm = op.speed_range_rpm[0]
    rec = simulate_drivetrain(
        machine, speed_rpm=rpm, load_torque_nm=op.load_torque_nm,
        duration_s=float(sensor.duration_s), sample_rate_hz=float(sensor.sample_rate_hz),
        settling_time_s=float(dt.settling_time_s), gyroscopic=bool(dt.gyroscopic),
        outputs=outputs, max_steps=max_steps, max_memory=max_memory,
        bearing_rng=jitter_rng(sensor.seed, JITTER_STREAM),
    )  # fmt: skip
    channels = {}
    for loc, k in outputs:
        kind = "angular" if machine.sensors[loc][1].startswith("theta") else "linear"
        channels[f"{loc}_{QUANTITIES[k]}_{UNITS[(kind, QUANTITIES[k])]}"] = rec.channels[
            f"{loc}_{QUANTITIES[k]}"
        ]
    for c in meshes:  # stage_<k>_dte [m], stage_<k>_mesh_force [N], from the integrator
        stage = "_".join(c.split("_")[:2])  # "stage_<k>"
        kind = c[len(stage) + 1 :]  # "dte" | "mesh_force"
        recorded = f"{stage}_{'dte' if kind == 'dte' else 'force'}"
        channels[f"{c}_{CHANNEL_UNITS[kind]}"] = rec.channels[recorded]
    primary = next(iter(channels))
    acquisition.add_sensor_outputs(channels, primary, sensor, lambda t: rpm / 60.0 * t)
    meta = drivetrain_metadata(
        scenario, machine, rec.plan, signal_name=primary, factor=rec.plan.factor
    )
    return Record(
        signal=channels[primary], fs=float(sensor.sample_rate_hz), channels=channels, metadata=meta
    )
