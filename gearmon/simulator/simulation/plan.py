"""The plan of a run: the model, its supports, the step grid and the Newmark problem of a scenario.

:func:`plan_run` goes through named steps:

1. ``_tables``: the scenario's tables (``[operation]`` and ``[sensor]`` are required);
2. the TVMS over one period of the pinion angle, tabulated between contact switches
   (:func:`gearmon.simulator.stiffness.table.tvms_table`; cached per gear pair, stiffness options,
   cracks and load);
3. ``_supports``: the lumped model (:mod:`gearmon.simulator.dynamics.model`) with its
   supports: linear, a breathing shaft crack in series with the pinion's support, and the
   nonlinear rolling bearings (:func:`gearmon.simulator.dynamics.supports.attach_bearings`);
4. ``_modes``: the natural frequencies and the settling time ``ln(1000) / sigma_min`` of the
   slowest mode at the mean mesh stiffness (of the linearised model with bearings), unless
   ``[dynamics] settling_time_s`` is given;
5. ``_internal_rate``: ``D fs`` with at least ``steps_per_mesh_period`` steps per mesh period,
   ``steps_per_mode_period`` per period of the highest mode and 10 per housing period;
6. the step grid (:func:`gearmon.simulator.dynamics.grid.step_grid`): a node at every contact
   switch (times known from the imposed speed), and at each node the load, the motor speed, the
   mesh error and the mesh stiffness and damping;
7. ``_shaft_increment``, ``_initial_state``: the breathing shaft's stiffness increment
   at each node and the static equilibrium the run starts from;
8. ``_channels``, ``_reduced_dofs``, ``_couplings``: what is recorded, the DOFs that
   stay at rest and are left out, and the bearings as the kernels see them.

With bearings the jitter of each is drawn from a child of ``SeedSequence([sensor] seed)`` (the
noise uses the root stream): child 1 for one bearing or the pinion's, child 2 for the gear's
(:func:`gearmon.simulator.dynamics.supports.jitter_rng`); the default sensor is the housing of the
bearing with a defect (the pinion's when both or neither have one). A ``[shaft_crack]`` (always
in the pinion shaft) with the bearing on the pinion: the shaft becomes a spring between the pinion
and a journal (two DOFs, 18/35 of the shaft's mass) that the bearing carries
(:func:`gearmon.simulator.dynamics.supports.with_journal`): shaft and bearing in series, as on
linear supports, where the two springs are condensed into one. A ``[shaft_crack]`` with two
bearings is refused.
"""

from __future__ import annotations

import math
import os
import warnings
from dataclasses import dataclass
from typing import Any

import numpy as np

from gearmon.core.units import rpm_to_hz, rpm_to_rad_s
from gearmon.errors import GearmonWarning, ScenarioError, SimulationError
from gearmon.simulator.cracks.shaft import (
    ShaftStiffness,
    journal_mass,
    shaft_stiffness,
    support_increment,
)
from gearmon.simulator.dynamics import grid
from gearmon.simulator.dynamics.model import GearModel, build_model
from gearmon.simulator.dynamics.newmark.problem import BearingCoupling, NewmarkProblem
from gearmon.simulator.dynamics.supports import (
    BearingModel,
    attach_bearings,
    default_housing,
    static_state,
    with_journal,
)
from gearmon.simulator.scenario import Scenario
from gearmon.simulator.sections import (
    EXTRA_CHANNELS,
    LOCATIONS,
    QUANTITIES,
    Dynamics,
    Operation,
    Sensor,
)
from gearmon.simulator.simulation import acquisition
from gearmon.simulator.simulation.record import UNITS
from gearmon.simulator.stiffness.table import PiecewiseTVMS, tvms_table

__all__ = [
    "MAX_STEPS",
    "MEMORY_MARGIN",
    "MIN_MESH_HARMONICS",
    "SETTLING_TOLERANCE",
    "WORKSPACE",
    "Plan",
    "default_max_memory",
    "memory_estimate",
    "physical_memory",
    "plan_run",
]

#: the settling time lets the slowest mode decay to this fraction of its initial amplitude
SETTLING_TOLERANCE = 1e-3
#: longest settling run accepted [s]; beyond, the model is (nearly) undamped
MAX_SETTLING_S = 10.0
#: default limit on the internal steps of one run: about 15 s of linear-support integration and
#: 13 GiB of step grid; a larger run is refused before it starts (``max_steps``, ``--max-steps``)
MAX_STEPS = 1e8
#: fewest mesh harmonics a record's pass band should hold (FM0 and the sidebands read several)
MIN_MESH_HARMONICS = 3
#: factor on the memory estimate's terms, for what they leave out (small arrays, rounding)
MEMORY_MARGIN = 1.1


class Workspace:
    """Work arrays kept between runs: repeated records of one size touch no fresh memory.

    Not thread-safe: a process simulates one record at a time with it (:func:`~gearmon.simulator.simulation.run.simulate` uses the
    module's :data:`WORKSPACE`; dataset workers are processes).
    """

    def __init__(self) -> None:
        self._arrays: dict[str, np.ndarray] = {}

    def get(self, name: str, shape: tuple[int, ...], dtype=np.float64) -> np.ndarray:
        """An array of ``shape`` and ``dtype`` named ``name``, reusing the memory of the last."""
        size = int(np.prod(shape))
        a = self._arrays.get(name)
        if a is None or a.size < size or a.dtype != dtype:
            a = np.empty(size, dtype=dtype)
            self._arrays[name] = a
        return a[:size].reshape(shape)


WORKSPACE = Workspace()


@dataclass(frozen=True)
class Plan:
    """The step grid and the arrays of one run (exposed for tests and benchmarks).

    Attributes
    ----------
    problem : NewmarkProblem
        What the Newmark kernel integrates.
    model : GearModel
        The model (with its bearings' housings and journal DOFs).
    tvms : PiecewiseTVMS
        The mesh stiffness used.
    speed : SpeedProfile
        The imposed motor speed.
    factor : int
        Decimation factor D: internal rate over output rate.
    fs_internal : float
        Internal rate [Hz].
    n_out : int
        Output samples.
    first_row : int
        Result row of output sample 0 (the rows before are the decimator's margin).
    settling_time : float
        Time simulated before the record [s].
    natural_frequencies : ndarray
        Undamped natural frequencies at the mean mesh stiffness [Hz].
    channel_names, channel_units : tuple of str
        Recorded channels (``<location>_<quantity>_<unit>``) and their units.
    differentiate : tuple of int
        Per channel: order of the finite difference of the selected displacement (0, 1, 2).
    bearings : tuple of BearingModel
        The rolling bearings (the pinion's first); empty on linear supports.
    """

    problem: NewmarkProblem
    model: GearModel
    tvms: PiecewiseTVMS
    speed: grid.SpeedProfile
    factor: int
    fs_internal: float
    n_out: int
    first_row: int
    settling_time: float
    natural_frequencies: np.ndarray
    channel_names: tuple[str, ...]
    channel_units: tuple[str, ...]
    differentiate: tuple[int, ...] = ()
    bearings: tuple[BearingModel, ...] = ()


@dataclass(frozen=True)
class _Tables:
    operation: Operation
    sensor: Sensor
    dynamics: Dynamics
    load: Any
    shaft_crack: Any
    backlash_m: float


def _tables(scenario: Scenario) -> _Tables:
    """The tables a run reads, with the cross-table checks."""
    op = scenario.section("operation")
    sensor = scenario.section("sensor")
    if op is None or sensor is None:
        raise ScenarioError("a simulation needs the [operation] and [sensor] tables")
    shaft = scenario.section("shaft_crack")
    if len(scenario.bearings) == 2 and shaft is not None:
        raise ScenarioError(
            "[shaft_crack] with a bearing on both gears is not supported; give one [bearing] "
            "(or remove the [shaft_crack])"
        )
    return _Tables(
        operation=op,
        sensor=sensor,
        dynamics=scenario.section("dynamics"),
        load=scenario.section("load"),
        shaft_crack=shaft,
        backlash_m=scenario.section("backlash").half_width,
    )


def _supports(
    scenario: Scenario, tab: _Tables
) -> tuple[GearModel, tuple[BearingModel, ...], ShaftStiffness | None, bool]:
    """The model with its supports: ``(model, bearings, shaft stiffness, shaft on a journal)``.

    A cracked pinion shaft on linear supports is condensed with the support in series; with the
    pinion's bearing it becomes a spring to a journal the bearing carries.
    """
    pair, dyn, shaft = scenario.gear_pair, tab.dynamics, tab.shaft_crack
    bearings = scenario.bearings
    on_journal = shaft is not None and len(bearings) == 1 and bearings[0].gear == "pinion"
    shaft_k = None
    k_pinion = None
    if shaft is not None:
        shaft_k = shaft_stiffness(shaft, pair.youngs_modulus, pair.poisson_ratio)
        if not on_journal:
            k_pinion = 1.0 / (1.0 / shaft_k.closed + 1.0 / dyn.support_stiffness_n_m)
    model = build_model(pair, dyn, pinion_support_stiffness=k_pinion)
    if on_journal:
        model = with_journal(
            model,
            gear=0,
            shaft_stiffness=shaft_k.closed,
            journal_mass=journal_mass(shaft, dyn.density_kg_m3),
        )
    w_max = rpm_to_rad_s(max(tab.operation.speed_range_rpm))
    bms = attach_bearings(
        model,
        bearings,
        load_torque=tab.operation.load_torque_nm,
        pinion_angle_end=w_max * (MAX_SETTLING_S + 1.0 + tab.sensor.duration_s),
        seed=tab.sensor.seed,
    )
    if bms:
        model = bms[0].model
    return model, bms, shaft_k, on_journal


def _modes(linear: GearModel, k_mean: float, dyn: Dynamics) -> tuple[np.ndarray, float]:
    """Natural frequencies [Hz] and settling time [s] of the (linearised) model at ``k_mean``."""
    fn = linear.natural_frequencies(k_mean)
    t_settle = (
        dyn.settling_time_s
        if dyn.settling_time_s is not None
        else linear.settling_time(k_mean, tolerance=SETTLING_TOLERANCE)
    )
    if not math.isfinite(t_settle) or t_settle > MAX_SETTLING_S:
        raise ScenarioError(
            f"settling time {t_settle:.3g} s is too long (is the model undamped?); "
            "give [dynamics] settling_time_s"
        )
    return fn, float(t_settle)


def _internal_rate(scenario: Scenario, tab: _Tables, fn: np.ndarray) -> tuple[int, str]:
    """Decimation factor D: steps per mesh period, per period of the highest mode and per
    housing period (10) at least as ``[dynamics]`` asks; and what sets it, in words."""
    fs = float(tab.sensor.sample_rate_hz)
    dyn = tab.dynamics
    w_max = rpm_to_rad_s(max(tab.operation.speed_range_rpm))
    f_mesh_max = w_max / (2 * math.pi) * scenario.gear_pair.teeth[0]
    rules = [
        (1, "the sample rate"),
        (
            math.ceil(dyn.steps_per_mesh_period * f_mesh_max / fs - 1e-9),
            f"the mesh frequency {f_mesh_max:.4g} Hz ([operation] input_speed_rpm "
            f"{max(tab.operation.speed_range_rpm):g}) x [dynamics] steps_per_mesh_period "
            f"{dyn.steps_per_mesh_period}",
        ),
        (
            math.ceil(dyn.steps_per_mode_period * fn[-1] / fs - 1e-9),
            f"the highest natural frequency {fn[-1]:.4g} Hz (from the stiffnesses and masses: "
            f"[dynamics], [bearing]) x [dynamics] steps_per_mode_period "
            f"{dyn.steps_per_mode_period}",
        ),
        *(
            (
                math.ceil(10.0 * brg.housing_frequency_hz / fs - 1e-9),
                f"[bearing] housing_frequency_hz {brg.housing_frequency_hz:g} x 10",
            )
            for brg in scenario.bearings
        ),
    ]
    factor, why = max(rules, key=lambda r: r[0])  # the first of equal rules
    return factor, why


def _check_sample_rate(scenario: Scenario, tab: _Tables) -> None:
    """Warn when the record's pass band holds fewer than :data:`MIN_MESH_HARMONICS` harmonics of
    the mesh frequency (at the highest speed): the gear indicators read them."""
    fs = float(tab.sensor.sample_rate_hz)
    rpm = max(tab.operation.speed_range_rpm)
    f_mesh = rpm_to_hz(rpm) * scenario.gear_pair.teeth[0]
    band = acquisition.PASSBAND * fs
    n = math.floor(band / f_mesh)
    if n < MIN_MESH_HARMONICS:
        warnings.warn(
            f"[sensor] sample_rate_hz {fs:g} keeps {n} harmonic(s) of the mesh frequency "
            f"{f_mesh:.4g} Hz ({rpm:g} rev/min) in its pass band (up to {band:.4g} Hz); "
            f"the gear indicators want at least {MIN_MESH_HARMONICS}: give at least "
            f"{math.ceil(MIN_MESH_HARMONICS * f_mesh / acquisition.PASSBAND):g} Hz",
            GearmonWarning,
            stacklevel=3,
        )


def memory_estimate(
    n_nodes: int, n_rows: int, n_selected: int, n_channels: int, n_bearings: int, shaft: bool
) -> int:
    """Peak memory [bytes] of a run: the step grid, the kernel's outputs, the channels.

    Per node: the grid's ten float arrays and its int index (88 B), the shaft angles and cage
    tables of the bearings (24 B for the first, 8 B for the second), the breathing shaft's
    increments and the Cholesky path's arrays (52 B). Per internal output row: the selected
    components, the DTE and the mesh force (8 B each), and each channel three times (its
    difference, the stacked copy and the decimator's work); plus 10 % (:data:`MEMORY_MARGIN`) for
    what these terms leave out. Against ``tracemalloc``'s peak of 1 s records of the library
    (linear supports, one and two bearings, shaft crack with and without a bearing, backlash)
    it is 9-25 % high (``tests/simulator/simulation/test_budget.py``).
    """
    per_node = 88 + (24 if n_bearings >= 1 else 0) + (8 if n_bearings >= 2 else 0)
    per_node += 52 if shaft else 0
    per_row = 8 * (n_selected + 2) + 24 * n_channels
    return int(MEMORY_MARGIN * (n_nodes * per_node + n_rows * per_row))


def physical_memory() -> int | None:
    """The machine's physical memory [bytes] (``os.sysconf``), ``None`` where it is unknown."""
    try:
        return int(os.sysconf("SC_PAGE_SIZE")) * int(os.sysconf("SC_PHYS_PAGES"))
    except (AttributeError, OSError, ValueError):  # not POSIX, or not reported
        return None


def default_max_memory() -> int:
    """Default memory limit of a run [bytes]: half the physical memory, 8 GiB where unknown."""
    total = physical_memory()
    return total // 2 if total else 8 * 2**30


def _check_budget(
    n_nodes: int, memory: int, factor: int, why: str, tab: _Tables, t_settle: float,
    max_steps: float, max_memory: float,
) -> None:  # fmt: skip
    """Refuse a run whose steps or memory exceed the limits, before any large array exists."""
    fs = float(tab.sensor.sample_rate_hz)
    cause = (
        f"[sensor] duration_s {tab.sensor.duration_s:g} s + settling {t_settle:.3g} s at the "
        f"internal rate {factor * fs:.4g} Hz = {factor} x [sensor] sample_rate_hz {fs:g}, "
        f"set by {why}"
    )
    if n_nodes > max_steps:
        raise SimulationError(
            f"the run needs {n_nodes:.3g} internal steps, more than max_steps {max_steps:.3g} "
            f"(--max-steps): {cause}"
        )
    if memory > max_memory:
        raise SimulationError(
            f"the run needs about {_gib(memory)}, more than max_memory {_gib(max_memory)} "
            f"(--max-memory): {n_nodes:.3g} internal steps, {cause}"
        )


def _gib(n: float) -> str:
    return f"{n / 2**30:.3g} GiB" if n >= 2**30 else f"{n / 2**20:.3g} MiB"


def _shaft_increment(
    shaft_k: ShaftStiffness | None, on_journal: bool, dyn: Dynamics, theta: np.ndarray
) -> np.ndarray | None:
    """The breathing shaft's stiffness increments (kxx, kxy, kyy) [N/m] at each node."""
    if shaft_k is None:
        return None
    if on_journal:  # the shaft's own increment, pinion to journal
        return shaft_k.matrix(theta) - shaft_k.closed * np.array([1.0, 0.0, 1.0])
    return support_increment(shaft_k, dyn.support_stiffness_n_m, theta)[1]


def _shaft_angles(model: GearModel, bms: tuple[BearingModel, ...], theta: np.ndarray) -> tuple:
    """Each bearing's shaft angle [rad] at each node: its cage follows its own shaft."""
    return tuple(np.array(theta, dtype=float) * (1.0 if b.gear == 0 else model.ratio) for b in bms)


def _initial_state(
    model: GearModel,
    bms: tuple[BearingModel, ...],
    k_mean: float,
    g: grid.StepGrid,
    backlash: float,
    shaft_angles: tuple,
) -> np.ndarray:
    """The static equilibrium [m, rad] under the first node's load at the mean mesh stiffness."""
    offset = g.e[0] + backlash
    if not bms:
        return model.static_state(k_mean, float(g.force_coef[0, 0]), offset=offset)
    th0 = tuple(float(x[0]) for x in shaft_angles)
    return static_state(bms, k_mean, float(g.force_coef[0, 0]), offset, th0)


def _channels(
    model: GearModel, sensor: Sensor, bearing_gear: str | None
) -> tuple[list[str], list[int], list[int]]:
    """Channel names, the state component each is computed from, and its derivative order.

    Velocity and acceleration channels are finite differences of the displacement: the
    acceleration jumps at every contact switch, and point samples of a discontinuous signal alias
    (each jump's time is quantised to the grid, which realigns with the mesh every few mesh
    periods: false lines at 100 Hz multiples and a 30 % error on the first mesh harmonic for the
    seed pair). The second difference of the displacement is the exact triangle-weighted mean of
    the acceleration over two steps, jumps included at their true times, and the displacement is
    the integrator's most accurate output (the velocity carries about 3e-4 of the largest
    acceleration line as grid artefacts); :func:`acquisition.decimate` then divides the
    difference's response out in the pass band.
    """
    location = sensor.location
    if location is None:
        location = "pinion_y" if bearing_gear is None else f"{bearing_gear}_housing"
    wanted = [f"{location}_{sensor.quantity}"]
    wanted += [c for c in sensor.channels if c not in ("dte", "mesh_force") and c not in wanted]
    names, select, differentiate = [], [], []
    for w in wanted:
        loc, q = w.rsplit("_", 1)
        dof = f"{loc}_y" if loc.endswith("_housing") else loc  # housing: along the line of action
        if dof not in model.dof:
            if loc.endswith("_housing"):
                raise ScenarioError(
                    f"sensor location {loc!r} needs a [bearing] with gear = {loc[:-8]!r}"
                )
            raise ScenarioError(f"sensor location {loc!r} is not a DOF of this model (rigid input)")
        kind = LOCATIONS[loc][1]
        names.append(f"{loc}_{q}_{UNITS[(kind, q)]}")
        select.append(model.index(dof))  # the displacement
        differentiate.append(QUANTITIES.index(q))
    return names, select, differentiate


def _reduced_dofs(
    model: GearModel, bms: tuple[BearingModel, ...], select: list[int], enabled: bool
) -> tuple[np.ndarray, list[int]]:
    """The DOFs integrated and the recorded columns renumbered into them.

    DOFs with a diagonal support, no mesh coupling, no load and no bearing (x1, x2 without a
    shaft crack) stay exactly at rest: they are left out, unless one is recorded.
    """
    keep = np.arange(model.n)
    if not enabled:
        return keep, select
    free = [
        i
        for i in range(model.n)
        if model.v[i] != 0.0
        or np.any(model.force_basis[:, i] != 0.0)
        or np.any(np.delete(model.k0[i], i) != 0.0)
        or np.any(np.delete(model.c0[i], i) != 0.0)
        or any(i in b.index for b in bms)
    ]
    if not all(sel % model.n in free for sel in select):
        return keep, select
    keep = np.array(free)
    pos = {int(d): j for j, d in enumerate(keep)}
    return keep, [(sel // model.n) * keep.size + pos[sel % model.n] for sel in select]


def _couplings(
    bms: tuple[BearingModel, ...], shaft_angles: tuple, keep: np.ndarray, on_journal: bool
) -> tuple[BearingCoupling, ...]:
    """The bearings as the kernels see them, their DOF indices renumbered into ``keep``."""
    where = {int(d): j for j, d in enumerate(keep)}
    return tuple(
        BearingCoupling(
            params=b.arrays.params,
            jitter=b.arrays.jitter,
            theta=th,
            index=np.array([where[i] for i in b.index], dtype=np.int64),
            dk_journal=on_journal,
        )
        for b, th in zip(bms, shaft_angles, strict=True)
    )


def plan_run(
    scenario: Scenario,
    *,
    tvms: PiecewiseTVMS | None = None,
    compiled: bool = True,
    reduce: bool = True,
    reuse_buffers: bool = False,
    max_steps: float = MAX_STEPS,
    max_memory: float | None = None,
) -> Plan:
    """Build the model, the grid and every time series of a run of ``scenario``.

    Parameters
    ----------
    scenario : Scenario
        Needs ``[operation]`` and ``[sensor]``; uses every other table it has.
    tvms : PiecewiseTVMS, optional
        Use this mesh stiffness instead of computing it from the scenario.
    compiled : bool
        Fill the step grid with the compiled pass (default) or with numpy insertions (the
        reference the tests compare it with).
    reduce : bool
        Leave out the DOFs that stay exactly at rest (the x translations when there is no shaft
        crack and they are not recorded); they are decoupled, so the others are unchanged.
    reuse_buffers : bool
        Fill the module's work arrays (:data:`WORKSPACE`) instead of new ones (no page faults on
        repeated runs); the plan is then only valid until the next such call.
        :func:`gearmon.simulator.simulation.run.simulate` uses it.
    max_steps : float
        Refuse a run of more internal steps (default :data:`MAX_STEPS`, 1e8).
    max_memory : float, optional
        Refuse a run whose estimated peak memory (:func:`memory_estimate`) is larger [bytes];
        default :func:`default_max_memory`, half the physical memory.

    Returns
    -------
    Plan

    Raises
    ------
    SimulationError
        The run exceeds ``max_steps`` or ``max_memory`` (the message names what sets the
        internal rate), checked before the step grid is built.

    References
    ----------
    Seeds 000/001 sec. 3; Sawalhi & Randall (2008), MSSP 22(8), 1924-1951 (bearings).
    """
    tab = _tables(scenario)
    pair, op, sensor, dyn = scenario.gear_pair, tab.operation, tab.sensor, tab.dynamics
    _check_sample_rate(scenario, tab)
    if tvms is None:
        tvms = tvms_table(
            pair,
            scenario.section("stiffness"),
            scenario.cracks,
            # nominal tangential load at the gear's reference circle [N] (ISO's low-load factor)
            tangential_load=op.load_torque_nm / pair.gear(1).rp,
        )
    model, bms, shaft_k, on_journal = _supports(scenario, tab)
    k_mean = tvms.mean()
    fn, t_settle = _modes(bms[0].linear if bms else model, k_mean, dyn)
    factor, why = _internal_rate(scenario, tab, fn)

    fs = float(sensor.sample_rate_hz)
    n_out = round(sensor.duration_s * fs)
    fs_int = factor * fs
    h = 1.0 / fs_int
    pad = acquisition.margin(factor)
    k_start = math.ceil(t_settle * fs_int) + pad  # internal samples before t = 0
    n_uni = k_start + (n_out - 1) * factor + pad + 1
    rpm0, rpm1 = op.speed_range_rpm
    speed = grid.SpeedProfile(
        rpm_to_rad_s(rpm0),
        rpm_to_rad_s(rpm1),
        n_out / fs,
        math.radians(op.initial_pinion_angle_deg),
    )
    first, last = grid.switch_range(tvms, speed, -k_start * h, (n_uni - 1 - k_start) * h)
    n_nodes = n_uni + (last - first)
    names, select, differentiate = _channels(model, sensor, default_housing(scenario.bearings))
    n_channels = len(names) + sum(c in sensor.channels for c in EXTRA_CHANNELS)
    memory = memory_estimate(
        n_nodes, n_uni - (k_start - pad), len(select), n_channels, len(bms),
        shaft_k is not None,
    )  # fmt: skip
    _check_budget(
        n_nodes, memory, factor, why, tab, t_settle, max_steps,
        default_max_memory() if max_memory is None else max_memory,
    )  # fmt: skip
    g = grid.step_grid(
        tvms,
        speed,
        grid.load_params(op.load_torque_nm, tab.load),
        grid.mesh_error_params(
            dyn.mesh_error_mean_um, dyn.mesh_error_amplitude_um, dyn.mesh_error_phase_deg,
            pair.teeth[0],
        ),
        2.0 * model.mesh_damping_ratio * math.sqrt(model.equivalent_mass),
        h=h,
        n_uniform=n_uni,
        zero_index=k_start,
        first_row=k_start - pad,
        compiled=compiled,
        buffers=WORKSPACE.get if (reuse_buffers and compiled) else None,
    )  # fmt: skip

    dk = _shaft_increment(shaft_k, on_journal, dyn, g.theta)
    angles = _shaft_angles(model, bms, g.theta)
    q0 = _initial_state(model, bms, k_mean, g, tab.backlash_m, angles)
    keep, select = _reduced_dofs(model, bms, select, reduce and dk is None)
    ix = np.ix_(keep, keep)
    problem = NewmarkProblem(
        t=g.t,
        mass=model.mass[keep],
        c0=model.c0[ix],
        k0=model.k0[ix],
        v=model.v[keep],
        k_left=g.k_left,
        k_right=g.k_right,
        c_left=g.c_left,
        c_right=g.c_right,
        e=g.e,
        e_dot=g.e_dot,
        force_coef=g.force_coef,
        force_basis=model.force_basis[:, keep],
        out_index=g.out_index,
        select=np.asarray(select, dtype=np.int64),
        q0=q0[keep],
        qd0=np.zeros(keep.size),
        dk=dk,
        backlash=tab.backlash_m,
        limit=max(1e3 * float(np.max(np.abs(q0))), 1e-3),
        n_out=n_uni - (k_start - pad),
        bearings=_couplings(bms, angles, keep, on_journal),
    )
    return Plan(
        problem=problem,
        model=model,
        tvms=tvms,
        speed=speed,
        factor=factor,
        fs_internal=fs_int,
        n_out=n_out,
        first_row=pad,
        settling_time=t_settle,
        natural_frequencies=fn,
        channel_names=tuple(names),
        channel_units=tuple(n.rsplit("_", 1)[-1] for n in names),
        differentiate=tuple(differentiate),
        bearings=bms,
    )
