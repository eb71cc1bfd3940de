"""Newmark-beta integration of the gear-pair equations: the problem and the pure-numpy reference.

The equations of motion of the lumped model (:mod:`gearmon.simulator.model`) are, with the mesh
deflection ``delta = v^T q - e(t)`` and the mesh force ``F = k(t) g(delta) + c(t) delta'`` acting
along ``v`` (the line of action),

    M q'' + C0 q' + (K0 + dK(t)) q + v F = f(t),

where ``M`` is diagonal, ``C0`` and ``K0`` are the constant support, shaft and drive matrices, ``dK``
the optional time-varying pinion-support block of a breathing shaft crack, ``k`` and ``c`` the mesh
stiffness and damping and ``g`` the backlash function of seed 004 eq. (4) (identity when backlash is
off; the damping term stays active in the dead zone, as in seed 004 eq. 1). Newmark's
average-acceleration rule (gamma = 1/2, beta = 1/4) is applied to the equilibrium at each new node,
solved for the new acceleration:

    (M + h/2 C + h^2/4 K) a1 = f1 - C (v0 + h/2 a0) - K (u0 + h v0 + h^2/4 a0),

which, unlike the displacement form, stays well conditioned for the short split steps at contact
switches. The mesh term is a rank-one update of the constant iteration matrix (solved by
Sherman-Morrison in the compiled kernel) and the piecewise-linear ``g`` is handled by a Newton
(active-set) iteration on the contact region.

The step grid is uniform except where a tooth pair enters or leaves contact: those steps are split
at the switch time, and the acceleration is re-evaluated from the equilibrium with the stiffness
after the jump, which keeps the method second order despite the discontinuous mesh stiffness.

:func:`integrate_reference` is the readable, slow reference (a dense solve per step) that the
tests compare the compiled kernel of :mod:`gearmon.simulator.newmark_numba` against.

References
----------
Newmark, N. M. (1959). A method of computation for structural dynamics. J. Eng. Mech. Div.
ASCE 85(EM3), 67-94.
Chopra, A. K. (2017). Dynamics of Structures, 5th ed., Pearson, sec. 5.4 and 16.3.
Sherman, J. & Morrison, W. J. (1950). Adjustment of an inverse matrix corresponding to a change in
one element of a given matrix. Ann. Math. Statist. 21(1), 124-127. doi:10.1214/aoms/1177729893
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np

#: status codes returned by the kernels
OK = 0


@dataclass(frozen=True)
class NewmarkProblem:
    """Everything a Newmark kernel needs, as arrays over the ``N + 1`` nodes of the step grid.

    Attributes
    ----------
    t : ndarray, shape (N + 1,)
        Node times [s], increasing.
    mass : ndarray, shape (n,)
        Diagonal of the mass matrix [kg, kg m^2].
    c0, k0 : ndarray, shape (n, n)
        Constant damping [N s/m ...] and stiffness [N/m ...] matrices.
    v : ndarray, shape (n,)
        Mesh direction: ``delta = v @ q - e`` [m].
    k_left, k_right : ndarray, shape (N + 1,)
        Mesh stiffness [N/m] at each node as the limit from the left (end of the step that arrives)
        and from the right (start of the step that leaves); they differ only at contact switches.
    c_left, c_right : ndarray, shape (N + 1,)
        Mesh damping [N s/m], likewise.
    e, e_dot : ndarray, shape (N + 1,)
        Mesh error [m] and its rate [m/s].
    force_coef : ndarray, shape (N + 1, m)
        Coefficients of the external force: ``f(t_i) = force_coef[i] @ force_basis``.
    force_basis : ndarray, shape (m, n)
    dk : ndarray, shape (N + 1, 3) or None
        Breathing-shaft increments (kxx, kxy, kyy) [N/m] added to the (0, 1) block (DOFs x1, y1).
    backlash : float
        Half-width ``b`` [m] of the backlash dead zone; 0 disables the nonlinearity.
    out_index : ndarray of int, shape (N + 1,)
        Row of the output arrays a node is written to, -1 for nodes not written.
    select : ndarray of int
        Columns recorded: indices into the concatenation ``[q, q', q'']`` (length 3n).
    q0, qd0 : ndarray, shape (n,)
        Initial displacement and velocity.
    limit : float
        A displacement magnitude beyond which the run is declared divergent.
    bearing : BearingCoupling, tuple of two BearingCoupling, or None
        A nonlinear rolling bearing between a gear and its housing
        (:mod:`gearmon.simulator.newmark_bearing`), or one on each gear
        (:mod:`gearmon.simulator.newmark_two_bearings`); ``None``: linear supports only.
    """

    t: np.ndarray
    mass: np.ndarray
    c0: np.ndarray
    k0: np.ndarray
    v: np.ndarray
    k_left: np.ndarray
    k_right: np.ndarray
    c_left: np.ndarray
    c_right: np.ndarray
    e: np.ndarray
    e_dot: np.ndarray
    force_coef: np.ndarray
    force_basis: np.ndarray
    out_index: np.ndarray
    select: np.ndarray
    q0: np.ndarray
    qd0: np.ndarray
    dk: np.ndarray | None = None
    backlash: float = 0.0
    limit: float = 1.0
    n_out: int = field(default=-1)
    bearing: Any = None

    def __post_init__(self) -> None:
        if self.n_out < 0:
            object.__setattr__(self, "n_out", int(np.max(self.out_index)) + 1)


@dataclass(frozen=True)
class NewmarkResult:
    """Recorded output of a Newmark run.

    Attributes
    ----------
    values : ndarray, shape (n_out, len(select))
        The selected components of ``[q, q', q'']`` at the written nodes.
    dte : ndarray, shape (n_out,)
        Dynamic transmission error ``v @ q`` [m] (mesh deflection plus the mesh error).
    mesh_force : ndarray, shape (n_out,)
        Mesh force ``k g(delta) + c delta'`` [N].
    status : int
        0 when the run completed; otherwise the 1-based index of the step that diverged.
    newton_iterations : ndarray of int, shape (n_out,) or None
        Newton iterations of each written step (runs with a bearing only).
    """

    values: np.ndarray
    dte: np.ndarray
    mesh_force: np.ndarray
    status: int
    newton_iterations: np.ndarray | None = None


def backlash_g(delta: float, b: float) -> tuple[float, int]:
    """Backlash function g of seed 004 eq. (4) and its region (-1, 0, +1).

    ``g = delta - b`` for ``delta > b``, ``0`` for ``|delta| <= b``, ``delta + b`` for ``delta < -b``;
    with ``b = 0`` (backlash off) ``g = delta``.

    Examples
    --------
    >>> backlash_g(3.0, 1.0), backlash_g(0.5, 1.0), backlash_g(-2.0, 1.0)
    ((2.0, 1), (0.0, 0), (-1.0, -1))
    """
    if b <= 0.0:
        return delta, 1
    if delta > b:
        return delta - b, 1
    if delta < -b:
        return delta + b, -1
    return 0.0, 0


def integrate_reference(p: NewmarkProblem, *, h_uniform: float | None = None) -> NewmarkResult:
    """Integrate ``p`` with dense linear solves at every step (slow, readable reference).

    Parameters
    ----------
    p : NewmarkProblem
    h_uniform : float, optional
        The grid's uniform step [s]: steps within 1e-9 of it use exactly this value (as the
        compiled kernel does), removing the round-off of ``t[i + 1] - t[i]``.

    Returns
    -------
    NewmarkResult

    References
    ----------
    Newmark (1959); Chopra (2017), sec. 5.4 (average-acceleration method) and sec. 16.3
    (Newton-Raphson iteration for nonlinear systems).
    """
    if p.bearing is not None:
        from gearmon.simulator import newmark_bearing_reference

        return newmark_bearing_reference.integrate_reference(p, h_uniform=h_uniform)
    t = p.t
    mmat = np.diag(p.mass)
    vv = np.outer(p.v, p.v)
    b = float(p.backlash)
    values = np.zeros((p.n_out, p.select.size))
    dte = np.zeros(p.n_out)
    force = np.zeros(p.n_out)

    def kmat(i: int) -> np.ndarray:
        k = p.k0.copy()
        if p.dk is not None:
            k[0, 0] += p.dk[i, 0]
            k[0, 1] += p.dk[i, 1]
            k[1, 0] += p.dk[i, 1]
            k[1, 1] += p.dk[i, 2]
        return k

    def mesh_force(i, q, qd, k, c):
        g, _ = backlash_g(p.v @ q - p.e[i], b)
        return k * g + c * (p.v @ qd - p.e_dot[i])

    def accel(i, q, qd):
        f = p.force_coef[i] @ p.force_basis
        fm = mesh_force(i, q, qd, p.k_right[i], p.c_right[i])
        return (f - p.c0 @ qd - kmat(i) @ q - p.v * fm) / p.mass

    def record(i, q, qd, qdd):
        j = p.out_index[i]
        if j >= 0:
            values[j] = np.concatenate([q, qd, qdd])[p.select]
            dte[j] = p.v @ q
            force[j] = mesh_force(i, q, qd, p.k_left[i], p.c_left[i])

    q = p.q0.astype(float).copy()
    qd = p.qd0.astype(float).copy()
    qdd = accel(0, q, qd)
    record(0, q, qd, qdd)
    for i in range(t.size - 1):
        h = t[i + 1] - t[i]
        if h_uniform is not None and p.dk is None and abs(h - h_uniform) <= 1e-9 * h_uniform:
            h = h_uniform
        if i > 0 and (p.k_right[i] != p.k_left[i] or p.c_right[i] != p.c_left[i]):
            qdd = accel(i, q, qd)  # restart after a stiffness jump
        j = i + 1
        k, c = p.k_left[j], p.c_left[j]
        f = p.force_coef[j] @ p.force_basis
        # acceleration form: (M + h/2 C + h^2/4 K) a1 = f - C v* - K u*
        u_star = q + h * qd + h * h / 4 * qdd
        v_star = qd + h / 2 * qdd
        kj = kmat(j)
        base = f - p.c0 @ v_star - kj @ u_star
        a0 = mmat + h / 2 * p.c0 + h * h / 4 * kj
        du, dv = p.v @ u_star, p.v @ v_star
        # Newton (active-set) iteration on the region of the piecewise-linear g
        _, region = backlash_g(du - p.e[j], b)
        for _ in range(20):
            slope = abs(region) if b > 0 else 1.0
            s = k * slope * h * h / 4 + c * h / 2
            rhs = base - p.v * (k * slope * (du - p.e[j] - region * b) + c * (dv - p.e_dot[j]))
            a_new = np.linalg.solve(a0 + s * vv, rhs)
            _, new_region = backlash_g(du + h * h / 4 * (p.v @ a_new) - p.e[j], b)
            if new_region == region or b <= 0:
                break
            region = new_region
        qdd = a_new
        q = u_star + h * h / 4 * a_new
        qd = v_star + h / 2 * a_new
        if not np.all(np.isfinite(q)) or np.max(np.abs(q)) > p.limit:
            return NewmarkResult(values, dte, force, i + 1)
        record(j, q, qd, qdd)
    return NewmarkResult(values, dte, force, OK)
