"""The dense numpy reference of :mod:`gearmon.simulator.newmark_bearing` and the coupling data.

:func:`integrate_reference` solves the same average-acceleration steps as the compiled
Newton/Woodbury kernel, with dense full-size Newton iterations on the whole state and the numpy
bearing functions (:func:`gearmon.simulator.bearing_kernel.element_state`,
:func:`gearmon.simulator.bearing_kernel.contact`): slow, simple, and the oracle the tests compare
the compiled loop with. :class:`BearingCoupling` is the bearing part of a
:class:`~gearmon.simulator.newmark.NewmarkProblem`: one coupling, or a tuple of two when both
gears run on rolling bearings (``n_b = 2``; the nonlinear unknowns are then ``z = U^T a`` with
``U = [v, p_x^(1), p_y^(1), p_x^(2), p_y^(2)]``, r = 1 + 2 n_b columns).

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


def couplings(
    bearing: BearingCoupling | tuple[BearingCoupling, ...],
) -> tuple[BearingCoupling, ...]:
    """The bearing couplings of a problem as a tuple (one or two)."""
    return tuple(bearing) if isinstance(bearing, tuple | list) else (bearing,)


def _u_matrix(n: int, v: np.ndarray, indices: list[np.ndarray]) -> np.ndarray:
    """``U = [v, p_x^(1), p_y^(1), ...]`` (n x (1 + 2 n_b))."""
    u = np.zeros((n, 1 + 2 * len(indices)))
    u[:, 0] = v
    for b_, index in enumerate(indices):
        gx, gy, hx, hy = (int(i) for i in index)
        cx, cy = 1 + 2 * b_, 2 + 2 * b_
        u[gx, cx], u[hx, cx], u[gy, cy], u[hy, cy] = 1.0, -1.0, 1.0, -1.0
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
    bcs = couplings(p.bearing)
    bc = bcs[0]  # the one a shaft crack's journal may belong to
    n = p.mass.size
    mmat = np.diag(p.mass)
    b = float(p.backlash)
    um = _u_matrix(n, p.v, [c.index for c in bcs])
    pb = um[:, 1:]
    nb2 = pb.shape[1]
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

    def state(i):  # per bearing: cos, sin, depth of its elements at its shaft's angle
        out = []
        for c_ in bcs:
            _, c, s, d = bk.element_state(float(c_.theta[i]), c_.params, c_.jitter)
            out.append((c, s, d))
        return out

    def nonlinear(i, q, qd, k, c, st):
        g, region = backlash_g(p.v @ q - p.e[i], b)
        fm = k * g + c * (p.v @ qd - p.e_dot[i])
        u, ud = pb.T @ q, pb.T @ qd
        outs = [
            bk.contact(u[2 * j], u[2 * j + 1], ud[2 * j], ud[2 * j + 1], *st[j], c_.params)
            for j, c_ in enumerate(bcs)
        ]
        return fm, abs(region) if b > 0 else 1.0, outs

    def bearing_forces(outs):  # stacked (f_x, f_y) of every bearing
        return np.concatenate([out[[bk.OUT_FX, bk.OUT_FY]] for out in outs])

    def bearing_tangent(outs, hh, hc):  # block diagonal h^2/4 K_t + h/2 c_b I
        d = np.zeros((nb2, nb2))
        for j, out in enumerate(outs):
            kt = np.array([[out[bk.OUT_KXX], out[bk.OUT_KXY]], [out[bk.OUT_KXY], out[bk.OUT_KYY]]])
            d[2 * j : 2 * j + 2, 2 * j : 2 * j + 2] = hh * kt + hc * bcs[j].params[
                bk.P_DAMP
            ] * np.eye(2)
        return d

    def accel(i, q, qd):
        f = p.force_coef[i] @ p.force_basis
        fm, _, outs = nonlinear(i, q, qd, p.k_right[i], p.c_right[i], state(i))
        rhs = f - p.c0 @ qd - (p.k0 + kdk(i)) @ q - p.v * fm + pb @ bearing_forces(outs)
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
            fm, slope, outs = nonlinear(j, u_star + hh * a, v_star + hc * a, k, c, st)
            r = a0 @ a - base + p.v * fm - pb @ bearing_forces(outs)
            jac = a0 + (k * slope * hh + c * hc) * np.outer(p.v, p.v)
            jac += pb @ bearing_tangent(outs, hh, hc) @ pb.T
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
