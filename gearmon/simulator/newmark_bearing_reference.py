"""The dense numpy reference of :mod:`gearmon.simulator.newmark_bearing` and the coupling data.

:func:`integrate_reference` solves the same average-acceleration steps as the compiled
Newton/Woodbury kernel, with dense full-size Newton iterations on the whole state and the numpy
bearing functions (:func:`gearmon.simulator.bearing_kernel.element_state`,
:func:`gearmon.simulator.bearing_kernel.contact`): slow, simple, and the oracle the tests compare
the compiled loop with. :class:`BearingCoupling` is the bearing part of a
:class:`~gearmon.simulator.newmark.NewmarkProblem`.

References
----------
Newmark, N. M. (1959). J. Eng. Mech. Div. ASCE 85(EM3), 67-94.
Chopra, A. K. (2017). Dynamics of Structures, 5th ed., sec. 16.3 (Newton iterations in Newmark's
method).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from gearmon.simulator import bearing_kernel as bk
from gearmon.simulator.newmark import NewmarkProblem, NewmarkResult, backlash_g

MAX_NEWTON = 50
#: Newton stops when the update of z = U^T a is below NEWTON_RTOL |z| + NEWTON_ATOL [m/s^2]
#: (the absolute part, h^2/4 x 1e-6 ~ 1e-17 m at 200 kHz, is below the round-off of the
#: dense reference's residual)
NEWTON_RTOL = 1e-11
NEWTON_ATOL = 1e-6


@dataclass(frozen=True)
class BearingCoupling:
    """The bearing part of a :class:`~gearmon.simulator.newmark.NewmarkProblem`.

    Attributes
    ----------
    params, jitter : ndarray
        Kernel arrays (:func:`gearmon.simulator.bearings.kernel_arrays`).
    theta : ndarray, shape (N + 1,)
        Shaft (inner-race) angle of the supported gear at each node [rad].
    index : ndarray of int, shape (4,)
        Positions of (gear x, gear y, housing x, housing y) in ``q`` (journal x, y in place of
        the gear's with a journal).
    dk_journal : bool
        The shaft-crack increment ``p.dk`` acts between ``q[0:2]`` (pinion x, y) and the journal
        ``q[index[0:2]]``; ``False``: from ``q[0:2]`` to ground.
    """

    params: np.ndarray
    jitter: np.ndarray
    theta: np.ndarray
    index: np.ndarray
    dk_journal: bool = False


def _u_matrix(n: int, v: np.ndarray, index: np.ndarray) -> np.ndarray:
    u = np.zeros((n, 3))
    u[:, 0] = v
    gx, gy, hx, hy = (int(i) for i in index)
    u[gx, 1], u[hx, 1], u[gy, 2], u[hy, 2] = 1.0, -1.0, 1.0, -1.0
    return u


def _dk_directions(n: int, bc: BearingCoupling) -> np.ndarray:
    """``P`` (n x 2) with the shaft-crack stiffness ``P dK P^T``: pinion x/y (minus the journal's)."""
    pk = np.zeros((n, 2))
    pk[0, 0] = pk[1, 1] = 1.0
    if bc.dk_journal:
        pk[int(bc.index[0]), 0] = pk[int(bc.index[1]), 1] = -1.0
    return pk


# ---------------------------------------------------------------- numpy reference
def integrate_reference(p: NewmarkProblem, *, h_uniform: float | None = None) -> NewmarkResult:
    """Integrate ``p`` (with ``p.bearing``) by dense Newton iterations on the full state (slow).

    References
    ----------
    Newmark (1959); Chopra (2017), sec. 16.3.
    """
    bc: BearingCoupling = p.bearing
    n = p.mass.size
    mmat = np.diag(p.mass)
    b = float(p.backlash)
    cb = bc.params[bk.P_DAMP]
    um = _u_matrix(n, p.v, bc.index)
    pb = um[:, 1:]
    values = np.zeros((p.n_out, p.select.size))
    dte = np.zeros(p.n_out)
    force = np.zeros(p.n_out)
    iters = np.zeros(p.n_out, dtype=np.int64)
    pk = _dk_directions(n, bc)

    def kdk(i):  # the shaft crack's stiffness increment at node i, n x n
        if p.dk is None:
            return np.zeros((n, n))
        d = p.dk[i]
        return pk @ np.array([[d[0], d[1]], [d[1], d[2]]]) @ pk.T

    def state(i):
        _, c, s, d = bk.element_state(float(bc.theta[i]), bc.params, bc.jitter)
        return c, s, d

    def nonlinear(i, q, qd, k, c, st):
        g, region = backlash_g(p.v @ q - p.e[i], b)
        fm = k * g + c * (p.v @ qd - p.e_dot[i])
        u, ud = pb.T @ q, pb.T @ qd
        out = bk.contact(u[0], u[1], ud[0], ud[1], *st, bc.params)
        return fm, abs(region) if b > 0 else 1.0, out

    def accel(i, q, qd):
        f = p.force_coef[i] @ p.force_basis
        fm, _, out = nonlinear(i, q, qd, p.k_right[i], p.c_right[i], state(i))
        rhs = f - p.c0 @ qd - (p.k0 + kdk(i)) @ q - p.v * fm + pb @ out[[bk.OUT_FX, bk.OUT_FY]]
        return rhs / p.mass

    def record(i, q, qd, qdd, it):
        j = p.out_index[i]
        if j >= 0:
            values[j] = np.concatenate([q, qd, qdd])[p.select]
            dte[j] = p.v @ q
            g, _ = backlash_g(p.v @ q - p.e[i], b)
            force[j] = p.k_left[i] * g + p.c_left[i] * (p.v @ qd - p.e_dot[i])
            iters[j] = it

    q = p.q0.astype(float).copy()
    qd = p.qd0.astype(float).copy()
    qdd = accel(0, q, qd)
    record(0, q, qd, qdd, 0)
    for i in range(p.t.size - 1):
        h = p.t[i + 1] - p.t[i]
        if h_uniform is not None and abs(h - h_uniform) <= 1e-9 * h_uniform:
            h = h_uniform
        if i > 0 and (p.k_right[i] != p.k_left[i] or p.c_right[i] != p.c_left[i]):
            qdd = accel(i, q, qd)
        j = i + 1
        k, c = p.k_left[j], p.c_left[j]
        f = p.force_coef[j] @ p.force_basis
        hh, hc = h * h / 4, h / 2
        u_star = q + h * qd + hh * qdd
        v_star = qd + hc * qdd
        kj = p.k0 + kdk(j)
        a0 = mmat + hc * p.c0 + hh * kj
        base = f - p.c0 @ v_star - kj @ u_star
        st = state(j)
        a = qdd.copy()
        done = False
        it = 0
        while it < MAX_NEWTON:
            it += 1
            fm, slope, out = nonlinear(j, u_star + hh * a, v_star + hc * a, k, c, st)
            fb = out[[bk.OUT_FX, bk.OUT_FY]]
            r = a0 @ a - base + p.v * fm - pb @ fb
            kt = np.array([[out[bk.OUT_KXX], out[bk.OUT_KXY]], [out[bk.OUT_KXY], out[bk.OUT_KYY]]])
            jac = a0 + (k * slope * hh + c * hc) * np.outer(p.v, p.v)
            jac += pb @ (hh * kt + hc * cb * np.eye(2)) @ pb.T
            da = np.linalg.solve(jac, r)
            a = a - da
            if np.max(np.abs(um.T @ da)) <= NEWTON_RTOL * np.max(np.abs(um.T @ a)) + NEWTON_ATOL:
                done = True
                break
        q = u_star + hh * a
        qd = v_star + hc * a
        qdd = a
        if not done or not np.all(np.isfinite(q)) or np.max(np.abs(q)) > p.limit:
            return NewmarkResult(values, dte, force, j, iters)
        record(j, q, qd, qdd, it)
    return NewmarkResult(values, dte, force, 0, iters)
