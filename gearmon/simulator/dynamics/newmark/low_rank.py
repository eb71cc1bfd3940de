"""The compiled Newmark step loop of an assembly: constant matrices plus rank-2 terms (numba).

Solves a :class:`~gearmon.simulator.dynamics.newmark.problem.LowRankProblem` (the reference is
:func:`gearmon.simulator.dynamics.newmark.reference.low_rank_reference`). Every step is the
average-acceleration equilibrium at the new node solved for the acceleration,

    (A0 + U D U^T) a1 = base,   A0 = M + h/2 C0 + h^2/4 K0,   D = blockdiag(h^2/4 K_m + h/2 C_m),

with ``U`` the terms' 2 n_terms columns. For the uniform step, ``A0^-1``, ``W = A0^-1 U`` and
``G = U^T W`` are computed once and the push-through identity

    a1 = y - W (I + D G)^-1 D U^T y,   y = A0^-1 base,

leaves one n x n product and a (2 n_terms) x (2 n_terms) solve per step: the structure is
constant plus one low-rank term per mesh (or breathing crack), whatever the number of DOFs
the assembly keeps. Split steps at contact switches factor their own ``A0`` by Cholesky (a
diagonal ``A0``, modal coordinates, by division). The
backlash region of a rank-one term changes only its block of ``D`` and an offset, so the
active-set iteration repeats only the small solve.

Compiled with ``cache=True``.

References
----------
Newmark, N. M. (1959). J. Eng. Mech. Div. ASCE 85(EM3), 67-94.
Chopra, A. K. (2017). Dynamics of Structures, 5th ed., sec. 5.4.
Hager, W. W. (1989). Updating the inverse of a matrix. SIAM Rev. 31(2), 221-239.
doi:10.1137/1031049 (the Sherman-Morrison-Woodbury identity).
"""

from __future__ import annotations

import numpy as np
from numba import njit

from gearmon.simulator import jit_cache
from gearmon.simulator.bearings import kernel as bk
from gearmon.simulator.dynamics.newmark import common
from gearmon.simulator.dynamics.newmark.common import (
    backlash_nb,
    cholesky_solve,
    gauss_solve,
    region_nb,
    write_selected,
)
from gearmon.simulator.dynamics.newmark.problem import (
    MAX_NEWTON,
    NEWTON_ATOL,
    NEWTON_RTOL_FAST,
    LowRankProblem,
    LowRankResult,
)

__all__ = ["integrate"]

jit_cache.guard(__file__, common.__file__, bk.__file__)


@njit(cache=True)
def _term_forces(i, q, qd, u, col, kk, cc, e, e_dot, back, out):  # pragma: no cover - compiled
    """Each term's force pair at node ``i`` into ``out`` (n_terms x 2)."""
    n = q.size
    for m in range(kk.shape[1]):
        i0, i1 = col[m, 0], col[m, 1]
        d0 = 0.0
        d1 = 0.0
        r0 = 0.0
        r1 = 0.0
        for r in range(n):
            d0 += u[r, i0] * q[r]
            r0 += u[r, i0] * qd[r]
            if i1 >= 0:
                d1 += u[r, i1] * q[r]
                r1 += u[r, i1] * qd[r]
        d0 -= e[i, m]
        r0 -= e_dot[i, m]
        if back[m] > 0.0:
            d0 = backlash_nb(d0, back[m])[0]
        out[m, 0] = kk[i, m, 0] * d0 + kk[i, m, 1] * d1 + cc[i, m, 0] * r0 + cc[i, m, 1] * r1
        out[m, 1] = kk[i, m, 1] * d0 + kk[i, m, 2] * d1 + cc[i, m, 1] * r0 + cc[i, m, 2] * r1


@njit(cache=True)
def _jumps(k_left, k_right, c_left, c_right):  # pragma: no cover - compiled
    """Nodes where a term's stiffness or damping jumps (left and right limits differ)."""
    out = np.zeros(k_left.shape[0], dtype=np.bool_)
    for i in range(k_left.shape[0]):
        for m in range(k_left.shape[1]):
            for k in range(3):
                if k_right[i, m, k] != k_left[i, m, k] or c_right[i, m, k] != c_left[i, m, k]:
                    out[i] = True
    return out


@njit(cache=True)
def _kernel(
    t, mass, c0, k0, u, k_left, k_right, c_left, c_right, e, e_dot, force_coef, force_basis,
    out_index, select, q0, qd0, col, jumps, back, limit, h_uniform, a0inv, w_uni, g_uni, minv,
    diagonal, diag_a0, combine, outmat, out_blocks, has_b, b_params, b_jitter, b_theta, b_col,
    values, dte, mforce,
):  # fmt: skip  # pragma: no cover - compiled
    n = q0.size
    nt = k_left.shape[1]
    rr = u.shape[1]  # the active columns (a rank-one term has one)
    nsteps = t.size - 1
    nf = force_basis.shape[0]
    q = q0.copy()
    qd = qd0.copy()
    qdd = np.zeros(n)
    qn = np.zeros(n)
    vs = np.zeros(n)
    f = np.zeros(n)
    base = np.zeros(n)
    y = np.zeros(n)
    fr = np.zeros((nt, 2))
    w = w_uni.copy()
    g = g_uni.copy()
    w_is_uniform = True
    amat = np.zeros((n, n))
    rhs = np.zeros((n, 1 + rr))
    sol = np.zeros((n, 1 + rr))
    dmat = np.zeros((rr, rr))
    small = np.zeros((rr, rr))
    zb = np.zeros(rr)
    xs = np.zeros(rr)
    ud = np.zeros(rr)  # U^T u*
    uv = np.zeros(rr)  # U^T v*
    uy = np.zeros(rr)  # U^T y
    rs = np.zeros(rr)
    xx = np.zeros(rr)
    region = np.ones(nt, dtype=np.int64)
    b_work = bk.new_work(int(b_params[bk.P_Z]))
    b_out = np.zeros(bk.N_OUT)
    b0, b1 = b_col[0], b_col[1]
    cb = b_params[bk.P_DAMP] if has_b else 0.0
    dk = np.zeros(2)  # the bearing's linearisation point: deflection and its rate
    dkv = np.zeros(2)
    za = np.zeros(2)  # U_b^T a of the last iterate
    any_back = False
    for m in range(nt):
        if back[m] > 0.0:
            any_back = True
    for i in range(nsteps + 1):
        if i == 0 or jumps[i]:  # acceleration from the equilibrium with the values after the jump
            _term_forces(i, q, qd, u, col, k_right, c_right, e, e_dot, back, fr)
            for r in range(n):
                s = 0.0
                for jj in range(nf):
                    s += force_coef[i, jj] * force_basis[jj, r]
                if diagonal:
                    s -= c0[r, r] * qd[r] + k0[r, r] * q[r]
                else:
                    for k in range(n):
                        s -= c0[r, k] * qd[k] + k0[r, k] * q[k]
                for m in range(nt):
                    s -= u[r, col[m, 0]] * fr[m, 0]
                    if col[m, 1] >= 0:
                        s -= u[r, col[m, 1]] * fr[m, 1]
                f[r] = s
            if has_b:  # the bearing's force on the journal, at this state
                d0 = 0.0
                d1 = 0.0
                v0 = 0.0
                v1 = 0.0
                for r in range(n):
                    d0 += u[r, b0] * q[r]
                    d1 += u[r, b1] * q[r]
                    v0 += u[r, b0] * qd[r]
                    v1 += u[r, b1] * qd[r]
                bk.element_state_nb(b_theta[i], b_params, b_jitter, b_work)
                bk.forces_nb(d0, d1, v0, v1, b_work, b_params, b_out)
                for r in range(n):
                    f[r] += u[r, b0] * b_out[bk.OUT_FX] + u[r, b1] * b_out[bk.OUT_FY]
            for r in range(n):
                if diag_a0:  # a diagonal mass
                    qdd[r] = minv[r, r] * f[r]
                    continue
                s = 0.0
                for k in range(n):
                    s += minv[r, k] * f[k]
                qdd[r] = s
        if i == nsteps:
            break
        j = i + 1
        h = t[j] - t[i]
        uniform = abs(h - h_uniform) <= 1e-9 * h_uniform
        if uniform:
            h = h_uniform
        hh = 0.25 * h * h
        hc = 0.5 * h
        for c in range(rr):
            ud[c] = 0.0
            uv[c] = 0.0
        # one pass: the force, the predictors, U^T of them and (diagonal matrices) the base
        for r in range(n):
            s = 0.0
            for jj in range(nf):
                s += force_coef[j, jj] * force_basis[jj, r]
            a_r = q[r] + h * qd[r] + hh * qdd[r]
            b_r = qd[r] + hc * qdd[r]
            f[r] = s
            qn[r] = a_r
            vs[r] = b_r
            if diagonal:
                base[r] = s - c0[r, r] * b_r - k0[r, r] * a_r
            for c in range(rr):
                ud[c] += u[r, c] * a_r
                uv[c] += u[r, c] * b_r
        if not diagonal:
            for r in range(n):
                s = f[r]
                for k in range(n):
                    s -= c0[r, k] * vs[k] + k0[r, k] * qn[k]
                base[r] = s
        if any_back:  # the regions at the predictor start the active-set iteration
            for m in range(nt):
                if back[m] > 0.0:
                    region[m] = region_nb(ud[col[m, 0]] - e[j, m], back[m])
        # y = A0^-1 base (without the terms) and U^T y, W = A0^-1 U and G = U^T W
        for c in range(rr):
            uy[c] = 0.0
        if uniform:
            if diag_a0:  # modal coordinates: A0 is diagonal
                for r in range(n):
                    y_r = a0inv[r, r] * base[r]
                    y[r] = y_r
                    for c in range(rr):
                        uy[c] += u[r, c] * y_r
            else:
                for r in range(n):
                    s = 0.0
                    for k in range(n):
                        s += a0inv[r, k] * base[k]
                    y[r] = s
                    for c in range(rr):
                        uy[c] += u[r, c] * s
            if not w_is_uniform:  # back from a split step: the uniform W and G
                for r in range(n):
                    for c in range(rr):
                        w[r, c] = w_uni[r, c]
                for a in range(rr):
                    for c in range(rr):
                        g[a, c] = g_uni[a, c]
                w_is_uniform = True
        elif diag_a0:  # a split step in modal coordinates: its A0 is diagonal too
            w_is_uniform = False
            for r in range(n):
                inv = 1.0 / (mass[r, r] + hc * c0[r, r] + hh * k0[r, r])
                y_r = inv * base[r]
                y[r] = y_r
                for c in range(rr):
                    w[r, c] = inv * u[r, c]
                    uy[c] += u[r, c] * y_r
        else:
            w_is_uniform = False
            for r in range(n):
                for k in range(n):
                    amat[r, k] = mass[r, k] + hc * c0[r, k] + hh * k0[r, k]
                rhs[r, 0] = base[r]
                for c in range(rr):
                    rhs[r, 1 + c] = u[r, c]
            cholesky_solve(amat, rhs, sol)
            for r in range(n):
                y[r] = sol[r, 0]
                for c in range(rr):
                    w[r, c] = sol[r, 1 + c]
                    uy[c] += u[r, c] * sol[r, 0]
        if not uniform:  # the split step's G = U^T W
            for a in range(rr):
                for c in range(rr):
                    s = 0.0
                    for r in range(n):
                        s += u[r, a] * w[r, c]
                    g[a, c] = s
        scalar = rr == 1 and not any_back and not has_b
        if has_b:  # the bearing at the new angle; its first linearisation from the last a
            bk.element_state_nb(b_theta[j], b_params, b_jitter, b_work)
            za[0] = 0.0
            za[1] = 0.0
            for r in range(n):
                za[0] += u[r, b0] * qdd[r]
                za[1] += u[r, b1] * qdd[r]
            for c in range(2):
                dk[c] = ud[b_col[c]] + hh * za[c]
                dkv[c] = uv[b_col[c]] + hc * za[c]
        if scalar:  # one rank-one linear term: Sherman-Morrison in scalars
            ka, ca = k_left[j, 0, 0], c_left[j, 0, 0]
            d00 = hh * ka + hc * ca
            xs[0] = -(ka * (ud[0] - e[j, 0]) + ca * (uv[0] - e_dot[j, 0]))
            zb[0] = uy[0] + g[0, 0] * xs[0]
            xx[0] = d00 * zb[0] / (1.0 + d00 * g[0, 0])
        for _it in range(0 if scalar else (MAX_NEWTON if has_b else 20)):
            # D and the terms' part of the right-hand side at the predictors, U q_t with
            # q_t = -(K (U^T u* - E) + off + C (U^T v* - E'))
            for m in range(nt):
                ka, kb, kc = k_left[j, m, 0], k_left[j, m, 1], k_left[j, m, 2]
                off = 0.0
                if back[m] > 0.0:
                    ka = ka * abs(region[m])
                    off = -ka * region[m] * back[m]
                ca, cb, cc2 = c_left[j, m, 0], c_left[j, m, 1], c_left[j, m, 2]
                i0, i1 = col[m, 0], col[m, 1]
                d0 = ud[i0] - e[j, m]
                r0 = uv[i0] - e_dot[j, m]
                dmat[i0, i0] = hh * ka + hc * ca
                if i1 >= 0:
                    d1 = ud[i1]
                    r1 = uv[i1]
                    dmat[i0, i1] = hh * kb + hc * cb
                    dmat[i1, i0] = hh * kb + hc * cb
                    dmat[i1, i1] = hh * kc + hc * cc2
                    xs[i0] = -(ka * d0 + kb * d1 + off + ca * r0 + cb * r1)
                    xs[i1] = -(kb * d0 + kc * d1 + cb * r0 + cc2 * r1)
                else:
                    xs[i0] = -(ka * d0 + off + ca * r0)
            if has_b:  # the bearing linearised about (dk, dkv): f - K_t (d - dk) - c_b (v - dkv)
                bk.forces_nb(dk[0], dk[1], dkv[0], dkv[1], b_work, b_params, b_out)
                kxx, kxy, kyy = b_out[bk.OUT_KXX], b_out[bk.OUT_KXY], b_out[bk.OUT_KYY]
                dmat[b0, b0] = hh * kxx + hc * cb
                dmat[b0, b1] = hh * kxy
                dmat[b1, b0] = hh * kxy
                dmat[b1, b1] = hh * kyy + hc * cb
                e0 = ud[b0] - dk[0]
                e1 = ud[b1] - dk[1]
                xs[b0] = b_out[bk.OUT_FX] - (kxx * e0 + kxy * e1) - cb * (uv[b0] - dkv[0])
                xs[b1] = b_out[bk.OUT_FY] - (kxy * e0 + kyy * e1) - cb * (uv[b1] - dkv[1])
            # without D the solution is y + W q_t, with U^T of it zb = U^T y + G q_t; with D,
            # a = y + W q_t - W x where (I + D G) x = D zb (D is block diagonal)
            for a in range(rr):
                s = uy[a]
                for c in range(rr):
                    s += g[a, c] * xs[c]
                zb[a] = s
            if rr == 1:
                xx[0] = dmat[0, 0] * zb[0] / (1.0 + dmat[0, 0] * g[0, 0])
            else:
                for a in range(rr):
                    for c in range(rr):
                        small[a, c] = 1.0 if a == c else 0.0
                    rs[a] = 0.0
                for m in range(nt):
                    for a in (col[m, 0], col[m, 1]):
                        if a < 0:
                            continue
                        for k in (col[m, 0], col[m, 1]):
                            if k < 0:
                                continue
                            rs[a] += dmat[a, k] * zb[k]
                            for c in range(rr):
                                small[a, c] += dmat[a, k] * g[k, c]
                if has_b:
                    for a in (b0, b1):
                        for k in (b0, b1):
                            rs[a] += dmat[a, k] * zb[k]
                            for c in range(rr):
                                small[a, c] += dmat[a, k] * g[k, c]
                gauss_solve(small, rs, xx)
            if not any_back and not has_b:
                break
            same = True
            if has_b:  # Newton: U_b^T a of this iterate against the last
                for c in range(2):
                    ic = b_col[c]
                    s = zb[ic]
                    for k in range(rr):
                        s -= g[ic, k] * xx[k]
                    if _it == 0 or abs(s - za[c]) > NEWTON_RTOL_FAST * abs(s) + NEWTON_ATOL:
                        same = False
                    za[c] = s
                    dk[c] = ud[ic] + hh * s
                    dkv[c] = uv[ic] + hc * s
            # the regions at the new node: U^T a = zb - G x
            for m in range(nt):
                if back[m] > 0.0:
                    i0 = col[m, 0]
                    s = zb[i0]
                    for c in range(rr):
                        s -= g[i0, c] * xx[c]
                    new = region_nb(ud[i0] + hh * s - e[j, m], back[m])
                    if new != region[m]:
                        same = False
                        region[m] = new
            if same:
                break
        bad = False
        for r in range(n):
            s = y[r]
            for c in range(rr):
                s += w[r, c] * (xs[c] - xx[c])
            qdd[r] = s
            q[r] = qn[r] + hh * s
            qd[r] = vs[r] + hc * s
            if not (abs(q[r]) <= limit):
                bad = True
        if bad:
            return j
        o = out_index[j]
        if o >= 0:
            if combine:
                for c in range(outmat.shape[0]):
                    s = 0.0
                    if out_blocks[0]:
                        for k in range(n):
                            s += outmat[c, k] * q[k]
                    if out_blocks[1]:
                        for k in range(n):
                            s += outmat[c, n + k] * qd[k]
                    if out_blocks[2]:
                        for k in range(n):
                            s += outmat[c, 2 * n + k] * qdd[k]
                    values[o, c] = s
            else:
                write_selected(o, q, qd, qdd, select, values)
            # U^T q = ud + hh U^T a and U^T q' = uv + hc U^T a, U^T a = zb - G x
            for m in range(nt):
                i0, i1 = col[m, 0], col[m, 1]
                ua0 = zb[i0]
                for c in range(rr):
                    ua0 -= g[i0, c] * xx[c]
                d0 = ud[i0] + hh * ua0
                r0 = uv[i0] + hc * ua0 - e_dot[j, m]
                d1 = 0.0
                r1 = 0.0
                if i1 >= 0:
                    ua1 = zb[i1]
                    for c in range(rr):
                        ua1 -= g[i1, c] * xx[c]
                    d1 = ud[i1] + hh * ua1
                    r1 = uv[i1] + hc * ua1
                dte[o, m] = d0
                d0 -= e[j, m]
                if back[m] > 0.0:
                    d0 = backlash_nb(d0, back[m])[0]
                mforce[o, m] = (
                    k_left[j, m, 0] * d0 + k_left[j, m, 1] * d1
                    + c_left[j, m, 0] * r0 + c_left[j, m, 1] * r1
                )  # fmt: skip
    return 0


def _active_columns(p: LowRankProblem) -> tuple[np.ndarray, np.ndarray]:
    """The columns of ``U`` that act, and each term's (first, second) column among them (-1:
    the term is rank one: its second column is zero or its ``b``, ``c`` entries are always 0)."""
    keep = []
    col = np.full((p.n_terms, 2), -1, dtype=np.int64)
    for m in range(p.n_terms):
        col[m, 0] = len(keep)
        keep.append(2 * m)
        second = p.u[:, 2 * m + 1]
        blocks = (p.k_left, p.k_right, p.c_left, p.c_right)
        # the cheap test first: a zero column (a spur mesh, a dashpot) needs no scan of the grid
        if np.any(second) and any(np.any(b[:, m, 1:]) for b in blocks):
            col[m, 1] = len(keep)
            keep.append(2 * m + 1)
    return np.ascontiguousarray(p.u[:, keep], dtype=np.float64), col


def integrate(p: LowRankProblem, *, h_uniform: float, out: tuple | None = None) -> LowRankResult:
    """Integrate an assembly's problem with the compiled kernel.

    Parameters
    ----------
    p : LowRankProblem
    h_uniform : float
        The step [s] most steps have.
    out : (values, dte, force), optional
        Arrays to write into.

    Returns
    -------
    LowRankResult
        Node 0 is not written (:mod:`~gearmon.simulator.dynamics.newmark.solver` writes it).

    References
    ----------
    Newmark (1959); Hager (1989), see the module docstring.
    """
    n_terms = p.n_terms
    if out is None:
        out = (
            np.zeros((p.n_out, p.n_recorded)),
            np.zeros((p.n_out, n_terms)),
            np.zeros((p.n_out, n_terms)),
        )
    values, dte, force = out
    f64 = np.float64
    mass = np.ascontiguousarray(p.mass, dtype=f64)
    c0 = np.ascontiguousarray(p.c0, dtype=f64)
    k0 = np.ascontiguousarray(p.k0, dtype=f64)
    u, col = _active_columns(p)
    n = p.q0.size
    has_b = p.bearing is not None
    if has_b:  # the bearing's two columns after the terms'
        b_col = np.array([u.shape[1], u.shape[1] + 1], dtype=np.int64)
        u = np.ascontiguousarray(np.column_stack([u, p.bearing_columns]), dtype=f64)
        b_params = np.ascontiguousarray(p.bearing.params, dtype=f64)
        b_jitter = np.ascontiguousarray(p.bearing.jitter, dtype=f64)
        b_theta = np.ascontiguousarray(p.bearing.theta, dtype=f64)
    else:
        b_col = np.zeros(2, dtype=np.int64)
        b_params = np.zeros(bk.N_PARAMS)
        b_jitter = np.zeros((1, 1))
        b_theta = np.zeros(1)
    outmat = np.zeros((0, 3 * n)) if p.output is None else p.output
    outmat = np.ascontiguousarray(outmat, dtype=f64)
    h = float(h_uniform)
    diagonal = not np.any(c0 - np.diag(np.diag(c0))) and not np.any(k0 - np.diag(np.diag(k0)))
    a0inv = np.linalg.inv(mass + 0.5 * h * c0 + 0.25 * h * h * k0)
    w_uni = a0inv @ u
    g_uni = u.T @ w_uni
    arrays = [
        np.ascontiguousarray(a, dtype=f64)
        for a in (p.t, mass, c0, k0, u, p.k_left, p.k_right, p.c_left, p.c_right, p.e, p.e_dot,
                  p.force_coef, p.force_basis)
    ]  # fmt: skip
    k_left, k_right, c_left, c_right = arrays[5:9]
    status = _kernel(
        *arrays,
        np.ascontiguousarray(p.out_index, dtype=np.int64),
        np.ascontiguousarray(p.select, dtype=np.int64),
        np.ascontiguousarray(p.q0, dtype=f64),
        np.ascontiguousarray(p.qd0, dtype=f64),
        col,
        _jumps(k_left, k_right, c_left, c_right),
        np.ascontiguousarray(p.backlash, dtype=f64),
        float(p.limit),
        h,
        np.ascontiguousarray(a0inv),
        np.ascontiguousarray(w_uni),
        np.ascontiguousarray(g_uni),
        np.ascontiguousarray(np.linalg.inv(mass)),
        diagonal,
        diagonal and not np.any(mass - np.diag(np.diag(mass))),
        p.output is not None,
        outmat,
        np.array([np.any(outmat[:, k * n : (k + 1) * n]) for k in range(3)]),
        has_b,
        b_params,
        b_jitter,
        b_theta,
        b_col,
        values,
        dte,
        force,
    )
    return LowRankResult(values, dte, force, int(status))
