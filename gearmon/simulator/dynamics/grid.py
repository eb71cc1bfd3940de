"""The time grid of a run and what the equations need at each node: load, speed, mesh error, TVMS.

Each of these is written once, as a compiled function over arrays, and used both by the
compiled fill of the step grid (:func:`step_grid`) and by the numpy-facing functions the rest of
the package calls:

- the **load torque** on the gear (:func:`load_torque_into`, :func:`load_torque`): constant
  ``T_0``; cosine fluctuation ``T_0 + A cos(2 pi f_L t)`` (seed 000 sec. 4.2); a step
  ``T_0 + dT H(t - t_s)``;
- the **imposed speed** (:class:`SpeedProfile`, :func:`speed_angle_into` and its rate and
  acceleration): constant or a linear run-up from ``Omega_0`` to ``Omega_1`` over the record
  ``[0, T]`` (held constant outside it);
- the **mesh error** ``e(t) = e_m + e_r sin(z1 theta + phase)`` and its rate
  (:func:`mesh_error_into`);
- the **mesh stiffness** between contact switches
  (:func:`gearmon.simulator.stiffness.table.tvms_at`).

Times are measured from the start of the record (negative during the settling run).

The step grid is uniform at the internal rate, with a node inserted at every contact switch
(times known from the imposed speed) so that the integrator never steps across a stiffness
jump; at a switch node the left and right limits of the mesh stiffness and damping differ.
:func:`step_grid` builds it in one compiled pass; ``compiled=False`` builds the same grid with
numpy insertions (the independent reference of the node placement the tests compare with).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numba import njit

from gearmon.simulator import jit_cache
from gearmon.simulator.sections import LOAD_KINDS, Load
from gearmon.simulator.stiffness import table as tvms_table
from gearmon.simulator.stiffness.table import PiecewiseTVMS, tvms_at

jit_cache.guard(__file__, tvms_table.__file__)  # the grid fill calls tvms_at

__all__ = [
    "SpeedProfile",
    "StepGrid",
    "load_params",
    "load_torque",
    "load_torque_into",
    "mesh_error_into",
    "mesh_error_params",
    "speed_acceleration_into",
    "speed_angle_into",
    "speed_rate_into",
    "step_grid",
    "switch_range",
]


# ---------------------------------------------------------------- the physics (compiled)
# Each quantity is one compiled function over arrays, its loop-invariant case (the load kind, a
# constant speed, a zero mesh error) chosen outside its loop: the compiled grid fill and the
# numpy-facing functions below both call these.
@njit(cache=True)
def load_torque_into(t, load, out):  # pragma: no cover - compiled
    """``out[i]`` = the load torque on the gear [N m] at ``t[i]`` [s] (``load``: :func:`load_params`)."""
    kind = load[0]
    if kind == 1.0:  # cosine
        for i in range(t.size):
            out[i] = load[1] + load[2] * np.cos(2.0 * np.pi * load[3] * t[i])
    elif kind == 2.0:  # step
        for i in range(t.size):
            out[i] = load[1] + load[4] if t[i] >= load[5] else load[1]
    else:
        for i in range(t.size):
            out[i] = load[1]


@njit(cache=True)
def speed_angle_into(t, speed, out):  # pragma: no cover - compiled
    """``out[i]`` = the motor angle Theta(t[i]) [rad]; ``speed = (w0, alpha, duration, theta0)``:
    ``theta0 + w0 t`` before the record, the run-up over ``[0, duration]``, then the end speed."""
    w0, alpha, duration, theta0 = speed[0], speed[1], speed[2], speed[3]
    if alpha == 0.0:
        for i in range(t.size):
            out[i] = theta0 + w0 * t[i]
        return
    end = w0 * duration + 0.5 * alpha * duration * duration
    w1 = w0 + alpha * duration
    for i in range(t.size):
        ti = t[i]
        if ti <= 0.0:
            out[i] = theta0 + w0 * ti
        elif ti >= duration:
            out[i] = theta0 + end + w1 * (ti - duration)
        else:
            out[i] = theta0 + w0 * ti + 0.5 * alpha * ti * ti


@njit(cache=True)
def speed_rate_into(t, speed, out):  # pragma: no cover - compiled
    """``out[i]`` = the motor speed Theta'(t[i]) [rad/s]."""
    w0, alpha, duration = speed[0], speed[1], speed[2]
    for i in range(t.size):
        out[i] = w0 if alpha == 0.0 else w0 + alpha * min(max(t[i], 0.0), duration)


@njit(cache=True)
def speed_acceleration_into(t, speed, out):  # pragma: no cover - compiled
    """``out[i]`` = the motor acceleration Theta''(t[i]) [rad/s^2]: alpha during the run-up."""
    alpha, duration = speed[1], speed[2]
    for i in range(t.size):
        ti = t[i]
        out[i] = alpha if (alpha != 0.0 and ti >= 0.0 and ti < duration) else 0.0


@njit(cache=True)
def mesh_error_into(theta, omega, error, e, e_dot):  # pragma: no cover - compiled
    """Mesh error ``e[i]`` [m] and its rate ``e_dot[i]`` [m/s] at pinion angles ``theta`` [rad]
    and speeds ``omega`` [rad/s] (read only for a nonzero amplitude; ``omega`` may be ``e_dot``).

    ``error = (e_m, e_r, phase, z1)``: ``e = e_m + e_r sin(z1 theta + phase)``.
    """
    if error[1] != 0.0:
        for i in range(theta.size):
            arg = error[3] * theta[i] + error[2]
            om = omega[i]
            e[i] = error[0] + error[1] * np.sin(arg)
            e_dot[i] = error[1] * error[3] * om * np.cos(arg)
    else:
        for i in range(theta.size):
            e[i] = error[0]
            e_dot[i] = 0.0


def _apply(fun, t, p: np.ndarray) -> np.ndarray:
    t = np.asarray(t, dtype=float)
    out = np.empty(t.shape)
    fun(np.ascontiguousarray(t).reshape(-1), p, out.reshape(-1))
    return out


# ---------------------------------------------------------------- load
def load_params(load_torque_nm: float, load: Load | None = None) -> np.ndarray:
    """The load history as the compiled functions read it: (kind, T_0, A, f, dT, t_s).

    ``kind`` is the position of ``load.kind`` in :data:`gearmon.simulator.sections.LOAD_KINDS`.
    """
    ld = load or Load()
    return np.array(
        [
            float(LOAD_KINDS.index(ld.kind)),
            float(load_torque_nm),
            ld.amplitude_nm,
            ld.frequency_hz,
            ld.step_nm,
            ld.step_time_s,
        ]
    )


def load_torque(t: np.ndarray, load_torque_nm: float, load: Load | None = None) -> np.ndarray:
    """Load torque on the gear [N m] at times ``t`` [s].

    Examples
    --------
    >>> load_torque(np.array([0.0, 0.05]), 250.0, Load(kind="cosine", amplitude_nm=25, frequency_hz=10))
    array([275., 225.])
    """
    return _apply(load_torque_into, t, load_params(load_torque_nm, load))


# ---------------------------------------------------------------- speed
class SpeedProfile:
    """Motor angle Theta(t) [rad], speed [rad/s] and acceleration [rad/s^2]: constant or run-up.

    Parameters
    ----------
    omega0, omega1 : float
        Speed at the start and at the end of the record [rad/s].
    duration : float
        Record length T [s]; the speed ramps linearly over ``[0, T]``.
    theta0 : float
        Theta(0) [rad], the angle at the first sample of the record (``[operation]``
        ``initial_pinion_angle_deg``); default 0.
    """

    def __init__(self, omega0: float, omega1: float, duration: float, theta0: float = 0.0) -> None:
        self.omega0 = float(omega0)
        self.omega1 = float(omega1)
        self.duration = float(duration)
        self.theta0 = float(theta0)
        self.alpha = (self.omega1 - self.omega0) / self.duration

    @property
    def params(self) -> np.ndarray:
        """``(omega0, alpha, duration, theta0)``, as the compiled functions read them."""
        return np.array([self.omega0, self.alpha, self.duration, self.theta0])

    @property
    def constant(self) -> bool:
        """Whether the speed is constant."""
        return self.alpha == 0.0

    def angle(self, t: np.ndarray) -> np.ndarray:
        """Theta(t) [rad] (:func:`speed_angle_into`)."""
        return _apply(speed_angle_into, t, self.params)

    def speed(self, t: np.ndarray) -> np.ndarray:
        """Theta'(t) [rad/s] (:func:`speed_rate_into`)."""
        return _apply(speed_rate_into, t, self.params)

    def acceleration(self, t: np.ndarray) -> np.ndarray:
        """Theta''(t) [rad/s^2] (:func:`speed_acceleration_into`)."""
        return _apply(speed_acceleration_into, t, self.params)

    def time_of_angle(self, theta: np.ndarray) -> np.ndarray:
        """Inverse of :meth:`angle`: the time [s] at which Theta reaches ``theta`` [rad]."""
        theta = np.asarray(theta, dtype=float) - self.theta0
        if self.constant:
            return theta / self.omega0
        w0, alpha, duration = self.omega0, self.alpha, self.duration
        # the end angle and speed as speed_angle_into computes them, so the two are inverses
        end = w0 * duration + 0.5 * alpha * duration * duration
        w1 = w0 + alpha * duration
        # stable root of 0.5 a t^2 + w0 t - theta = 0
        th = np.clip(theta, 0.0, end)
        mid = 2.0 * th / (w0 + np.sqrt(w0**2 + 2.0 * alpha * th))
        return np.where(
            theta < 0.0,
            theta / w0,
            np.where(theta > end, duration + (theta - end) / w1, mid),
        )


# ---------------------------------------------------------------- the step grid
def switch_range(
    tvms: PiecewiseTVMS, speed: SpeedProfile, t_first: float, t_last: float
) -> tuple[int, int]:
    """The TVMS segments at the first and the last node, ``(first, last)``: the run crosses the
    ``last - first`` contact switches in between (each a node of the grid, unless it falls on a
    uniform node). Cheap: a run can be sized before any array is made."""
    ends = np.array([t_first, t_last])
    segments = tvms.segment(speed.angle(ends))
    return int(segments[0]), int(segments[1])


@dataclass(frozen=True)
class StepGrid:
    """The nodes of a run and the time series of the equations at each node.

    Attributes
    ----------
    t : ndarray, shape (N + 1,)
        Node times [s].
    theta : ndarray, shape (N + 1,)
        Pinion (motor) angle [rad] at each node; the switch angle exactly at a switch node.
    k_left, k_right, c_left, c_right : ndarray, shape (N + 1,)
        Mesh stiffness [N/m] and damping [N s/m], limits from the left and from the right.
    e, e_dot : ndarray, shape (N + 1,)
        Mesh error [m] and its rate [m/s].
    force_coef : ndarray, shape (N + 1, 2)
        Load torque [N m] and motor acceleration [rad/s^2] (the coefficients of the model's
        force basis).
    out_index : ndarray of int, shape (N + 1,)
        Output row of each uniform node from ``first_row`` on, -1 elsewhere.
    """

    t: np.ndarray
    theta: np.ndarray
    k_left: np.ndarray
    k_right: np.ndarray
    c_left: np.ndarray
    c_right: np.ndarray
    e: np.ndarray
    e_dot: np.ndarray
    force_coef: np.ndarray
    out_index: np.ndarray


@njit(cache=True)
def _fill(
    t0, h, n_uni, first_row, sw_t, sw_seg, sw_node, first_seg, speed, load, error,
    damping_factor, period, breaks, ends, values,
    t, k_left, k_right, c_left, c_right, e, e_dot, force_coef, out_index, theta_out,
):  # fmt: skip  # pragma: no cover - compiled
    """Fill every per-node array of a run in one pass.

    ``sw_node[j]`` is -1 for a switch inserted between uniform nodes, or the uniform index it
    coincides with. ``speed = (w0, alpha, duration, theta0)`` (:attr:`SpeedProfile.params`), ``load`` from
    :func:`load_params`, ``error = (e_m, e_r, phase, z1)``.
    """
    nb = breaks.size
    n_sw = sw_t.size
    jsw = 0
    seg = first_seg
    node = 0
    for k in range(n_uni):
        tk = t0 + k * h
        # inserted switches before this uniform node
        while jsw < n_sw and sw_node[jsw] < 0 and sw_t[jsw] < tk:
            t[node] = sw_t[jsw]
            k_right[node] = -1.0 - sw_seg[jsw]  # marker: right segment
            k_left[node] = -1.0 - (sw_seg[jsw] - 1)
            out_index[node] = -1
            seg = sw_seg[jsw]
            node += 1
            jsw += 1
        t[node] = tk
        out_index[node] = k - first_row if k >= first_row else -1
        if jsw < n_sw and sw_node[jsw] == k:
            seg = sw_seg[jsw]
            k_right[node] = -1.0 - seg
            k_left[node] = -1.0 - (seg - 1)
            jsw += 1
        else:
            k_right[node] = -1.0 - seg
            k_left[node] = -1.0 - seg
        node += 1
    # the motor angle at every node, then the switch angle exactly at the switch nodes
    speed_angle_into(t[:node], speed, theta_out)
    for i in range(node):
        sr = int(-1.0 - k_right[i])
        sl = int(-1.0 - k_left[i])
        if sr != sl:
            nper = sr // nb
            theta_out[i] = nper * period + breaks[sr - nper * nb]
        th = theta_out[i]
        kv = tvms_at(th, sr, period, breaks, ends, values)
        cv = damping_factor * np.sqrt(kv)
        k_right[i] = kv
        c_right[i] = cv
        if sr != sl:
            kv = tvms_at(th, sl, period, breaks, ends, values)
            cv = damping_factor * np.sqrt(kv)
        k_left[i] = kv
        c_left[i] = cv
    if error[1] != 0.0:
        speed_rate_into(t[:node], speed, e_dot)  # the speed, read in place by the mesh error
    mesh_error_into(theta_out[:node], e_dot, error, e, e_dot)
    load_torque_into(t[:node], load, force_coef[:node, 0])
    speed_acceleration_into(t[:node], speed, force_coef[:node, 1])
    return node


def step_grid(
    tvms: PiecewiseTVMS,
    speed: SpeedProfile,
    load: np.ndarray,
    error: np.ndarray,
    damping_factor: float,
    *,
    h: float,
    n_uniform: int,
    zero_index: int,
    first_row: int,
    compiled: bool = True,
    buffers=None,
) -> StepGrid:
    """The step grid of a run: uniform nodes ``(k - zero_index) h`` plus one at each switch.

    Parameters
    ----------
    tvms : PiecewiseTVMS
        Mesh stiffness between switches.
    speed : SpeedProfile
        Imposed motor speed.
    load : ndarray
        Load history (:func:`load_params`).
    error : ndarray
        Mesh error ``(e_m [m], e_r [m], phase [rad], z1)``.
    damping_factor : float
        Mesh damping per sqrt of the mesh stiffness, ``2 zeta sqrt(m_e)`` [kg^0.5 / s].
    h : float
        The uniform step [s].
    n_uniform : int
        Number of uniform nodes.
    zero_index : int
        The uniform node at t = 0 (the start of the record; earlier nodes are the settling run).
    first_row : int
        The uniform node written to output row 0 (rows follow one per uniform node).
    compiled : bool
        One compiled pass (default), or numpy insertions (the reference).
    buffers : callable, optional
        ``buffers(name, shape, dtype)`` returning work arrays to fill (compiled only); new
        arrays when omitted.

    Returns
    -------
    StepGrid
    """
    t0 = -zero_index * h
    first, last = switch_range(tvms, speed, t0, (n_uniform - 1 - zero_index) * h)
    sw_seg = np.arange(first + 1, last + 1)
    sw_t = speed.time_of_angle(tvms.break_angle(sw_seg))
    pos = (sw_t - t0) / h
    near = np.rint(pos).astype(np.int64)
    coincide = np.abs(pos - near) < 1e-6
    if compiled:
        n_nodes = n_uniform + int(np.count_nonzero(~coincide))
        get = buffers or (lambda name, shape, dtype=np.float64: np.empty(shape, dtype))
        names = ("t", "k_left", "k_right", "c_left", "c_right", "e", "e_dot", "theta")
        t, k_left, k_right, c_left, c_right, e, e_dot, theta = (
            get(name, (n_nodes,), np.float64) for name in names
        )
        force_coef = get("force_coef", (n_nodes, 2), np.float64)
        out_index = get("out_index", (n_nodes,), np.int64)
        _fill(
            t0, h, n_uniform, first_row, sw_t, sw_seg, np.where(coincide, near, -1), first,
            speed.params, load, error, damping_factor,
            tvms.period, tvms.breaks, tvms.ends, tvms.values,
            t, k_left, k_right, c_left, c_right, e, e_dot, force_coef, out_index, theta,
        )  # fmt: skip
        return StepGrid(t, theta, k_left, k_right, c_left, c_right, e, e_dot, force_coef, out_index)
    t_uni = (np.arange(n_uniform) - zero_index) * h
    ins_t = sw_t[~coincide]
    ins_at = np.searchsorted(t_uni, ins_t)
    t = np.insert(t_uni, ins_at, ins_t)
    is_uni = np.insert(np.ones(n_uniform, bool), ins_at, False)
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
    c_right = damping_factor * np.sqrt(k_right)
    c_left = damping_factor * np.sqrt(k_left)
    e = np.empty(t.size)
    e_dot = np.empty(t.size)
    mesh_error_into(theta, speed.speed(t), error, e, e_dot)
    force_coef = np.stack([_apply(load_torque_into, t, load), speed.acceleration(t)], axis=1)
    out_index = np.full(t.size, -1, dtype=np.int64)
    rows = uni_idx[first_row:]
    out_index[rows] = np.arange(rows.size)
    return StepGrid(t, theta, k_left, k_right, c_left, c_right, e, e_dot, force_coef, out_index)


def mesh_error_params(mean_um: float, amplitude_um: float, phase_deg: float, z1: int) -> np.ndarray:
    """``(e_m [m], e_r [m], phase [rad], z1)`` for :func:`mesh_error_into` from the ``[dynamics]``
    keys ``mesh_error_mean_um``, ``mesh_error_amplitude_um``, ``mesh_error_phase_deg``."""
    return np.array([mean_um * 1e-6, amplitude_um * 1e-6, math.radians(phase_deg), float(z1)])
