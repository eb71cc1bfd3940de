"""``simulate(scenario) -> Record``: mesh stiffness -> lumped model -> Newmark -> sensor signal.

The pipeline:

1. the TVMS over one period of the pinion angle, tabulated between contact switches
   (:mod:`gearmon.simulator.scenario_tvms`; cached per gear pair, stiffness options and cracks);
2. the 6-DOF (or 5-DOF) model (:mod:`gearmon.simulator.model`), its natural frequencies and the
   settling time ``ln(1000) / sigma_min`` of its slowest mode at the mean mesh stiffness, unless
   ``[dynamics] settling_time_s`` is given;
3. a step grid at the internal rate ``D fs`` (D chosen so that there are at least
   ``steps_per_mesh_period`` steps per mesh period and ``steps_per_mode_period`` per period of the
   highest mode) with a node inserted at every contact switch (times known from the imposed speed);
4. Newmark integration from the static equilibrium, over the settling time and the record
   (:mod:`gearmon.simulator.newmark_numba`);
5. low-pass and decimation to ``fs`` (:mod:`gearmon.simulator.acquisition`), noise, tachometer.

With a ``[bearing]`` table the chosen gear's linear x/y support is replaced by the nonlinear rolling
bearing and two housing DOFs are added (:mod:`gearmon.simulator.bearing_support`); the modes and the
settling time come from its linearisation at the operating load, the grid keeps at least 10 steps per
housing period, and the step is a Newton iteration on the mesh and bearing forces
(:mod:`gearmon.simulator.newmark_bearing`). The element jitter is drawn from child 1 of
``SeedSequence([sensor] seed)`` (the noise uses the root stream); the default sensor is then the
housing acceleration at the bearing (``<gear>_housing``, along y).

With ``[[bearing]]`` tables on both gears both x/y supports are replaced and four housing DOFs
added; the pinion bearing's jitter keeps child 1 and the gear bearing's is child 2; the default
sensor is the housing of the bearing with a defect (the pinion's when both or neither have one,
:func:`gearmon.simulator.bearing_support.default_housing`); the step solves five nonlinear unknowns
(:mod:`gearmon.simulator.newmark_two_bearings`). A ``[shaft_crack]`` with two bearings is refused.

A ``[shaft_crack]`` (always in the pinion shaft) with the bearing on the pinion: the shaft becomes a
spring between the pinion and a journal (two DOFs, 18/35 of the shaft's mass) that the bearing
carries, the uncracked stiffness in the constant matrices and the breathing increment
``K_shaft(theta) - K_closed`` between pinion and journal
(:func:`gearmon.simulator.bearing_support.with_journal`): shaft and bearing in series, as on linear
supports, where the two springs are condensed into one. With the bearing on the gear the pinion's
linear support is the usual series combination and the increment acts on the pinion's x/y.

A run whose state becomes non-finite or grows beyond 1000 times the static deflection raises
:class:`gearmon.errors.SimulationError` naming the scenario; nothing is returned or written.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from gearmon.errors import ScenarioError, SimulationError
from gearmon.simulator import acquisition
from gearmon.simulator.dynamics_config import LOCATIONS, QUANTITIES, Dynamics, Load, Sensor
from gearmon.simulator.loads import SpeedProfile, load_torque
from gearmon.simulator.mesh_table import PiecewiseTVMS
from gearmon.simulator.model import GearModel, build_model
from gearmon.simulator.newmark import NewmarkProblem
from gearmon.simulator.record import UNITS, Record
from gearmon.simulator.record_metadata import metadata as _metadata
from gearmon.simulator.record_metadata import section as _section
from gearmon.simulator.scenario_tvms import scenario_tvms

SETTLING_TOLERANCE = 1e-3


class _Workspace:
    """Work arrays kept between runs: repeated records of one size touch no fresh memory."""

    def __init__(self) -> None:
        self._arrays: dict[str, np.ndarray] = {}

    def get(self, name: str, shape: tuple[int, ...], dtype=np.float64) -> np.ndarray:
        size = int(np.prod(shape))
        a = self._arrays.get(name)
        if a is None or a.size < size or a.dtype != dtype:
            a = np.empty(size, dtype=dtype)
            self._arrays[name] = a
        return a[:size].reshape(shape)


_WORKSPACE = _Workspace()


@dataclass(frozen=True)
class Plan:
    """The step grid and the arrays of one run (exposed for tests and benchmarks)."""

    problem: NewmarkProblem
    model: GearModel
    tvms: PiecewiseTVMS
    speed: SpeedProfile
    factor: int
    fs_internal: float
    n_out: int
    first_row: int
    settling_time: float
    natural_frequencies: np.ndarray
    channel_names: tuple[str, ...]
    channel_units: tuple[str, ...]
    #: per channel: order of the finite difference of the selected displacement (0, 1, 2)
    differentiate: tuple[int, ...] = ()
    #: BearingModel when the scenario has one bearing; a tuple of two (pinion's, gear's) with a
    #: bearing on each gear
    bearing: Any = None


def _as_tuple(x: Any) -> tuple:
    return x if isinstance(x, tuple) else (x,)


def _channel_select(
    model: GearModel, sensor: Sensor, bearing_gear: str | None = None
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


def plan_run(
    scenario: Any,
    *,
    tvms: PiecewiseTVMS | None = None,
    compiled: bool = True,
    reduce: bool = True,
    reuse_buffers: bool = False,
) -> Plan:
    """Build the model, the grid and every time series of a run of ``scenario``.

    Parameters
    ----------
    scenario : Scenario
        Needs ``gear_pair``, ``operation``, ``sensor``; uses ``dynamics``, ``load``,
        ``shaft_crack``, ``backlash``, ``stiffness``, ``cracks`` when present.
    tvms : PiecewiseTVMS, optional
        Use this mesh stiffness instead of computing it from the scenario.
    compiled : bool
        Fill the per-node arrays with the compiled loop (default) or with numpy (the reference
        the tests compare it with).
    reduce : bool
        Leave out the DOFs that stay exactly at rest (the x translations when there is no shaft
        crack and they are not recorded); they are decoupled, so the others are unchanged.
    reuse_buffers : bool
        Fill the module's work arrays instead of new ones (no page faults on repeated runs); the
        plan is then only valid until the next such call. :func:`simulate` uses it.
    """
    from gearmon.simulator.shaft_crack import shaft_stiffness, support_increment

    pair = scenario.gear_pair
    op = _section(scenario, "operation")
    sensor = _section(scenario, "sensor")
    if op is None or sensor is None:
        raise ScenarioError("a simulation needs the [operation] and [sensor] tables")
    dyn = _section(scenario, "dynamics") or Dynamics()
    load = _section(scenario, "load") or Load()
    shaft = _section(scenario, "shaft_crack")
    backlash = _section(scenario, "backlash")
    from gearmon.simulator.bearings import bearing_tuple

    bearings = bearing_tuple(_section(scenario, "bearing"))
    bearing = bearings[0] if len(bearings) == 1 else None  # the single-bearing path
    if len(bearings) == 2 and shaft is not None:
        raise ScenarioError(
            "[shaft_crack] with a bearing on both gears is not supported; give one [bearing] "
            "(or remove the [shaft_crack])"
        )
    op.check_torques(pair.teeth)
    if tvms is None:
        tvms = scenario_tvms(scenario)

    shaft_k = None
    k_pinion = None
    # shaft crack in the pinion shaft and the pinion on the bearing: shaft between pinion and journal
    on_journal = shaft is not None and bearing is not None and bearing.gear == "pinion"
    if shaft is not None:
        shaft_k = shaft_stiffness(shaft, pair.youngs_modulus, pair.poisson_ratio)
        if not on_journal:
            k_pinion = 1.0 / (1.0 / shaft_k.closed + 1.0 / dyn.support_stiffness_n_m)
    model = build_model(pair, dyn, pinion_support_stiffness=k_pinion)
    if on_journal:
        from gearmon.simulator.bearing_support import with_journal
        from gearmon.simulator.shaft_crack import journal_mass

        model = with_journal(
            model,
            gear=0,
            shaft_stiffness=shaft_k.closed,
            journal_mass=journal_mass(shaft, dyn.density_kg_m3),
        )
    bm = None
    if bearing is not None:
        from gearmon.simulator.bearing_support import bearing_model, jitter_rng

        rate = 1.0 if bearing.gear == "pinion" else model.ratio
        w_max = max(op.speed_range_rpm) * 2 * math.pi / 60
        bm = bearing_model(
            model,
            bearing,
            load_torque=op.load_torque_nm,
            shaft_angle_end=rate * w_max * (11.0 + sensor.duration_s),  # settling <= 10 s
            rng=jitter_rng(sensor.seed),
        )
        model = bm.model
    elif bearings:  # a bearing on each gear (the pinion's first)
        from gearmon.simulator.bearing_support import both_gears

        w_max = max(op.speed_range_rpm) * 2 * math.pi / 60
        end = w_max * (11.0 + sensor.duration_s)
        bm = both_gears(model, bearings, load_torque=op.load_torque_nm, pinion_angle_end=end,
                        seed=sensor.seed)  # fmt: skip
        model = bm[0].model
    linear = model if bm is None else (bm[0] if isinstance(bm, tuple) else bm).linear
    k_mean = tvms.mean()
    fn = linear.natural_frequencies(k_mean)
    t_settle = (
        dyn.settling_time_s
        if dyn.settling_time_s is not None
        else linear.settling_time(k_mean, tolerance=SETTLING_TOLERANCE)
    )
    if not math.isfinite(t_settle) or t_settle > 10.0:
        raise ScenarioError(
            f"settling time {t_settle:.3g} s is too long (is the model undamped?); "
            "give [dynamics] settling_time_s"
        )

    fs = float(sensor.sample_rate_hz)
    n_out = round(sensor.duration_s * fs)
    z1 = pair.teeth[0]
    rpm0, rpm1 = op.speed_range_rpm
    w0, w1 = rpm0 * 2 * math.pi / 60, rpm1 * 2 * math.pi / 60
    f_mesh_max = max(w0, w1) / (2 * math.pi) * z1
    factor = max(
        1,
        math.ceil(dyn.steps_per_mesh_period * f_mesh_max / fs - 1e-9),
        math.ceil(dyn.steps_per_mode_period * fn[-1] / fs - 1e-9),
        0 if bearing is None else math.ceil(10.0 * bearing.housing_frequency_hz / fs - 1e-9),
        *(math.ceil(10.0 * brg.housing_frequency_hz / fs - 1e-9) for brg in bearings),
    )
    fs_int = factor * fs
    h = 1.0 / fs_int
    pad = acquisition.margin(factor)
    k_start = math.ceil(t_settle * fs_int) + pad  # internal samples before t = 0
    n_uni = k_start + (n_out - 1) * factor + pad + 1
    t_uni = (np.arange(n_uni) - k_start) * h
    speed = SpeedProfile(w0, w1, n_out / fs)

    # ---- nodes at the contact switches ----
    first = int(tvms.segment(speed.angle(t_uni[:1]))[0])
    last = int(tvms.segment(speed.angle(t_uni[-1:]))[0])
    sw_seg = np.arange(first + 1, last + 1)
    sw_t = speed.time_of_angle(tvms.break_angle(sw_seg))
    pos = (sw_t - t_uni[0]) / h
    near = np.rint(pos).astype(np.int64)
    coincide = np.abs(pos - near) < 1e-6
    e_m = dyn.mesh_error_mean_um * 1e-6
    e_r = dyn.mesh_error_amplitude_um * 1e-6
    ph = math.radians(dyn.mesh_error_phase_deg)
    if compiled:
        from gearmon.simulator.newmark_numba import fill_grid

        n_nodes = n_uni + int(np.count_nonzero(~coincide))
        buf = _WORKSPACE if reuse_buffers else _Workspace()
        t, k_left, k_right, c_left, c_right, e, e_dot, theta = (
            buf.get(name, (n_nodes,))
            for name in ("t", "k_left", "k_right", "c_left", "c_right", "e", "e_dot", "theta")
        )
        force_coef = buf.get("force_coef", (n_nodes, 2))
        out_index = buf.get("out_index", (n_nodes,), np.int64)
        kind = {"constant": 0.0, "cosine": 1.0, "step": 2.0}[load.kind]
        fill_grid(
            float(t_uni[0]), h, n_uni, k_start - pad, sw_t, sw_seg,
            np.where(coincide, near, -1), first,
            np.array([speed.omega0, speed.alpha, speed.duration]),
            np.array([kind, op.load_torque_nm, load.amplitude_nm, load.frequency_hz,
                      load.step_nm, load.step_time_s]),
            np.array([e_m, e_r, ph, float(z1)]),
            2.0 * model.mesh_damping_ratio * math.sqrt(model.equivalent_mass),
            tvms.period, tvms.breaks, tvms.ends, tvms.values,
            t, k_left, k_right, c_left, c_right, e, e_dot, force_coef, out_index, theta,
        )  # fmt: skip
    else:
        ins_t = sw_t[~coincide]
        ins_at = np.searchsorted(t_uni, ins_t)
        t = np.insert(t_uni, ins_at, ins_t)
        is_uni = np.insert(np.ones(n_uni, bool), ins_at, False)
        seg_right = np.insert(tvms.segment(speed.angle(t_uni)), ins_at, sw_seg[~coincide])
        uni_idx = np.flatnonzero(is_uni)
        seg_right[uni_idx[near[coincide]]] = sw_seg[coincide]
        seg_left = seg_right.copy()
        switch_nodes = np.concatenate([uni_idx[near[coincide]], np.flatnonzero(~is_uni)])
        seg_left[switch_nodes] -= 1
        theta = speed.angle(t)
        theta[switch_nodes] = tvms.break_angle(seg_right[switch_nodes])
        k_right = tvms.evaluate(theta, seg_right)
        k_left = k_right.copy()
        k_left[switch_nodes] = tvms.evaluate(theta[switch_nodes], seg_left[switch_nodes])
        c_right = model.mesh_damping(k_right)
        c_left = model.mesh_damping(k_left)
        arg = z1 * theta + ph
        e = e_m + e_r * np.sin(arg)
        e_dot = e_r * z1 * speed.speed(t) * np.cos(arg)
        force_coef = np.stack(
            [load_torque(t, op.load_torque_nm, load), speed.acceleration(t)], axis=1
        )
        out_index = np.full(t.size, -1, dtype=np.int64)
        rows = uni_idx[k_start - pad :]
        out_index[rows] = np.arange(rows.size)

    dk = None
    if shaft_k is not None and on_journal:  # the shaft's own increment, pinion to journal
        dk = shaft_k.matrix(theta) - shaft_k.closed * np.array([1.0, 0.0, 1.0])
    elif shaft_k is not None:
        _, dk = support_increment(shaft_k, dyn.support_stiffness_n_m, theta)

    b = 0.0
    if backlash is not None and backlash.enabled:
        b = backlash.half_width_um * 1e-6
    theta_b = None
    if bm is None:
        q0 = model.static_state(k_mean, float(force_coef[0, 0]), offset=e[0] + b)
    else:  # each cage follows its own shaft
        from gearmon.simulator.bearing_support import static_state

        thetas = tuple(np.array(theta, dtype=float) * (1.0 if x.gear == 0 else model.ratio)
                       for x in _as_tuple(bm))  # fmt: skip
        theta_b = thetas if isinstance(bm, tuple) else thetas[0]
        th0 = tuple(float(x[0]) for x in thetas) if isinstance(bm, tuple) else float(thetas[0][0])
        q0 = static_state(bm, k_mean, float(force_coef[0, 0]), e[0] + b, th0)
    limit = max(1e3 * float(np.max(np.abs(q0))), 1e-3)

    from gearmon.simulator.bearing_support import default_housing

    names, select, differentiate = _channel_select(model, sensor, default_housing(bearings))
    keep = np.arange(model.n)
    if dk is None and reduce:
        # DOFs with a diagonal support, no mesh coupling and no load (x1, x2 without a shaft
        # crack) stay exactly at rest: integrate the others only, unless one is recorded
        free = [
            i
            for i in range(model.n)
            if model.v[i] != 0.0
            or np.any(model.force_basis[:, i] != 0.0)
            or np.any(np.delete(model.k0[i], i) != 0.0)
            or np.any(np.delete(model.c0[i], i) != 0.0)
            or (bm is not None and any(i in b_.index for b_ in _as_tuple(bm)))
        ]
        if all(sel % model.n in free for sel in select):
            keep = np.array(free)
            pos = {int(d): j for j, d in enumerate(keep)}
            select = [(sel // model.n) * keep.size + pos[sel % model.n] for sel in select]
    ix = np.ix_(keep, keep)
    coupling = None
    if bm is not None:
        from gearmon.simulator.newmark_bearing_reference import BearingCoupling

        where = {int(d): j for j, d in enumerate(keep)}
        coupling = tuple(
            BearingCoupling(
                params=b_.arrays.params,
                jitter=b_.arrays.jitter,
                theta=th,
                index=np.array([where[i] for i in b_.index], dtype=np.int64),
                dk_journal=on_journal,
            )
            for b_, th in zip(_as_tuple(bm), _as_tuple(theta_b), strict=True)
        )
        if len(coupling) == 1:
            coupling = coupling[0]
    problem = NewmarkProblem(
        t=t,
        mass=model.mass[keep],
        c0=model.c0[ix],
        k0=model.k0[ix],
        v=model.v[keep],
        k_left=k_left,
        k_right=k_right,
        c_left=c_left,
        c_right=c_right,
        e=e,
        e_dot=e_dot,
        force_coef=force_coef,
        force_basis=model.force_basis[:, keep],
        out_index=out_index,
        select=np.asarray(select, dtype=np.int64),
        q0=q0[keep],
        qd0=np.zeros(keep.size),
        dk=dk,
        backlash=b,
        limit=limit,
        n_out=n_uni - (k_start - pad),
        bearing=coupling,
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
        settling_time=float(t_settle),
        natural_frequencies=fn,
        channel_names=tuple(names),
        channel_units=tuple(n.rsplit("_", 1)[-1] for n in names),
        differentiate=tuple(differentiate),
        bearing=bm,
    )


def run_plan(
    plan: Plan, *, name: str = "scenario", reference: bool = False, reuse_buffers: bool = False
):
    """Integrate a plan; return the internal-rate result rows (raises on divergence)."""
    from gearmon.simulator import newmark, newmark_numba

    p = plan.problem
    if reference:
        res = newmark.integrate_reference(p)
    else:
        out = None
        if reuse_buffers:
            out = (
                _WORKSPACE.get("values", (p.n_out, p.select.size)),
                _WORKSPACE.get("dte", (p.n_out,)),
                _WORKSPACE.get("mesh_force", (p.n_out,)),
            )
        res = newmark_numba.integrate(p, h_uniform=1.0 / plan.fs_internal, out=out)
    if res.status != 0 or not (np.all(np.isfinite(res.values)) and np.all(np.isfinite(res.dte))):
        t_bad = float(p.t[min(res.status, p.t.size - 1)]) if res.status else float("nan")
        raise SimulationError(
            f"simulation of scenario {name!r} diverged at t = {t_bad:.6g} s "
            f"(state beyond {p.limit:.3g} or not finite); no record written"
        )
    return res


def _difference(x: np.ndarray, fs: float, order: int) -> np.ndarray:
    """``x`` (order 0), its central first difference (1) or its second difference (2) [per s^k].

    The end samples repeat their neighbours; they lie in the decimator's margin.
    """
    if order == 0:
        return x
    out = np.empty_like(x)
    mid = out[1:-1]
    if order == 1:
        np.subtract(x[2:], x[:-2], out=mid)
        mid *= 0.5 * fs
    else:  # in place: no temporaries on the ~200k internal samples of a record
        np.add(x[2:], x[:-2], out=mid)
        mid -= x[1:-1]
        mid -= x[1:-1]
        mid *= fs * fs
    out[0], out[-1] = out[1], out[-2]
    return out


def simulate(scenario: Any, *, tvms: PiecewiseTVMS | None = None) -> Record:
    """Simulate the vibration record described by ``scenario``.

    Parameters
    ----------
    scenario : Scenario
        What :func:`gearmon.simulator.scenario.load_scenario` returns (or any object with the
        attributes ``gear_pair``, ``stiffness``, ``cracks``, ``operation``, ``load``, ``sensor``,
        ``dynamics``, ``shaft_crack``, ``backlash``; absent optional sections ``None``).
    tvms : PiecewiseTVMS, optional
        Mesh stiffness to use instead of the scenario's (tests, studies of the excitation).

    Returns
    -------
    Record
        Primary channel ``<location>_<quantity>_<unit>``; extra channels as requested
        (``dte_m``, ``mesh_force_n``, other DOFs, ``tachometer_v``); the metadata.

    Raises
    ------
    SimulationError
        When the integration diverges.

    References
    ----------
    Seed 000/001 sec. 3-4; Newmark (1959); Chopra (2017), sec. 5.4.
    """
    name = str(getattr(scenario, "name", "scenario"))
    plan = plan_run(scenario, tvms=tvms, reuse_buffers=True)
    res = run_plan(plan, name=name, reuse_buffers=True)
    sensor = _section(scenario, "sensor")
    fs_int = plan.fs_internal
    cols = [
        _difference(res.values[:, i], fs_int, order) for i, order in enumerate(plan.differentiate)
    ]
    box = list(plan.differentiate)
    names = list(plan.channel_names)
    if "dte" in sensor.channels:
        cols.append(res.dte)
        names.append("dte_m")
        box.append(0)
    if "mesh_force" in sensor.channels:
        cols.append(res.mesh_force)
        names.append("mesh_force_n")
        box.append(0)
    data = acquisition.decimate(np.stack(cols), plan.factor, plan.n_out, derivative=box)
    channels = {nm: data[i] for i, nm in enumerate(names)}
    primary = names[0]
    if sensor.noise_snr_db is not None:
        channels[primary] = acquisition.add_noise(
            channels[primary], sensor.noise_snr_db, rng=int(sensor.seed)
        )
    if sensor.tachometer:
        t_out = np.arange(plan.n_out) / sensor.sample_rate_hz
        turns = plan.speed.angle(t_out) / (2 * math.pi)
        channels["tachometer_v"] = np.where(turns - np.floor(turns) < 0.1, 5.0, 0.0)
    metadata = _metadata(scenario, plan)
    if res.newton_iterations is not None:
        it = res.newton_iterations[plan.first_row :]
        metadata["bearing"]["newton_iterations_mean"] = float(np.mean(it))
        metadata["bearing"]["newton_iterations_max"] = int(np.max(it))
    return Record(
        signal=channels[primary],
        fs=float(sensor.sample_rate_hz),
        channels=channels,
        metadata=metadata,
    )
