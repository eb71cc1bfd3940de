"""The assembly engine (constant matrices plus rank-2 terms): today's records, its reference,
energy, order, and solve_ivp as the oracle on a geared finite-element model."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest
import scipy.linalg
from numpy.testing import assert_allclose
from scipy.integrate import solve_ivp

from gearmon.simulator.dynamics.newmark import integrate, integrate_reference
from gearmon.simulator.dynamics.newmark.problem import LowRankProblem
from gearmon.simulator.elements.assembly import Assembly
from gearmon.simulator.elements.mesh import GearMesh
from gearmon.simulator.elements.shaft import RigidDisc, ShaftElement
from gearmon.simulator.scenario import load_scenario
from gearmon.simulator.simulation import plan_run

R1, R2 = 0.028, 0.07
HELICAL = GearMesh(base_radii=(R1, R2), base_helix_angle=math.radians(8.0), face_width=0.03)


@pytest.mark.parametrize("name", ["healthy", "crack_50", "backlash", "shaft_crack"])
def test_lumped_records_through_the_assembly_engine(name):
    """The lumped pair's problem as an assembly's (the mesh one rank-one term with its
    backlash, a breathing shaft crack's block a second): the same records as today's kernels
    (measured within 3.2e-13 of each channel's peak; the DTE 4.2e-12, the mesh force 5.6e-12)."""
    p = plan_run(load_scenario(name)).problem
    a = integrate(p)
    b = integrate(LowRankProblem.from_newmark(p))
    assert a.status == b.status == 0
    scale = np.abs(a.values).max(axis=0)
    assert np.all(np.abs(a.values - b.values).max(axis=0) <= 1e-9 * scale)
    assert_allclose(b.dte[:, 0], a.dte, rtol=0, atol=1e-9 * np.abs(a.dte).max())
    assert_allclose(b.force[:, 0], a.mesh_force, rtol=0, atol=1e-9 * np.abs(a.mesh_force).max())


def geared_assembly(*, free_rotation: bool = False):
    """Two shafts of three Timoshenko elements (0.1 m, 30 and 40 mm), bearings at their ends,
    pinion and gear discs at nodes 1 and 6, a load disc at node 7; the pinion shaft's node 0
    on a torsional spring (the motor's shaft) unless ``free_rotation``."""
    a = Assembly(8)
    for i in range(3):
        a.add_shaft(i, i + 1, ShaftElement(0.1 / 3, 0.03))
        a.add_shaft(4 + i, 5 + i, ShaftElement(0.1 / 3, 0.04), spin=-0.4)
    for node in (0, 3, 4, 7):
        a.add_support(node, ["u_x", "u_y"], 2e8)
    if not free_rotation:
        a.add_support(0, ["theta_z"], 2e4)
    a.add_disc(1, RigidDisc.solid(2 * R1 / math.cos(0.35), 0.03))
    a.add_disc(6, RigidDisc.solid(2 * R2 / math.cos(0.35), 0.03), spin=-0.4)
    a.add_disc(7, RigidDisc(3.0, 0.0, 0.05), spin=-0.4)
    return a


def low_rank_problem(a: Assembly, t, moments, *, c_mesh=0.0, force=None, q0=None, qd0=None):
    """The assembly with the helical mesh (nodes 1, 6) as a LowRankProblem; ``moments`` the
    (N + 1, 3) stiffness moments on the grid (continuous: left = right)."""
    m, k = a.mass(), a.stiffness()
    n, nodes = m.shape[0], t.size
    cmesh = np.zeros((nodes, 1, 3))
    cmesh[:, 0, 0] = c_mesh
    kk = moments.reshape(nodes, 1, 3)
    f = np.zeros((nodes, 1)) if force is None else force.reshape(nodes, 1)
    basis = np.zeros((1, n))
    basis[0, list(a.free).index(a.dof(0, "theta_z"))] = 1.0
    return LowRankProblem(
        t=t, mass=m, c0=a.damping(), k0=k, u=a.mesh_columns(1, 6, HELICAL),
        k_left=kk, k_right=kk, c_left=cmesh, c_right=cmesh,
        e=np.zeros((nodes, 1)), e_dot=np.zeros((nodes, 1)),
        force_coef=f, force_basis=basis, out_index=np.arange(nodes),
        select=np.arange(3 * n), q0=np.zeros(n) if q0 is None else q0,
        qd0=np.zeros(n) if qd0 is None else qd0, limit=1.0,
    )  # fmt: skip


def test_energy_is_conserved_with_a_constant_helical_mesh():
    """Free rotation, no damping or forcing, a constant rank-2 helical mesh: the energy
    1/2 q'^T M q' + 1/2 q^T K q stays within 1e-10 over 1e5 steps (round-off only; measured
    8.9e-13 on 40 DOFs)."""
    a = geared_assembly(free_rotation=True)
    n_steps, h = 100_000, 2e-6
    t = np.arange(n_steps + 1) * h
    s0 = 4e8
    moments = np.tile([s0, s0 * 2e-3, s0 * 1e-4], (t.size, 1))
    n = a.mass().shape[0]
    rng = np.random.default_rng(3)
    p = low_rank_problem(a, t, moments, q0=rng.normal(0, 1e-6, n), qd0=rng.normal(0, 1e-3, n))
    keep = np.arange(0, t.size, 1000)
    out = np.full(t.size, -1)
    out[keep] = np.arange(keep.size)
    p = dataclasses.replace(p, out_index=out, n_out=keep.size)
    res = integrate(p)
    assert res.status == 0
    q, qd = res.values[:, :n], res.values[:, n : 2 * n]
    k_full = a.stiffness() + helical_stiffness(a, moments[0])
    energy = 0.5 * np.einsum("ij,jk,ik->i", qd, a.mass(), qd)
    energy += 0.5 * np.einsum("ij,jk,ik->i", q, k_full, q)
    assert_allclose(energy, energy[0], rtol=1e-10)


def helical_stiffness(a: Assembly, moments) -> np.ndarray:
    u = a.mesh_columns(1, 6, HELICAL)
    s0, s1, s2 = moments
    return u @ np.array([[s0, s1], [s1, s2]]) @ u.T


def _smooth_case(h: float, t_end: float = 0.05):
    """A forced run with a smoothly varying mesh (k(t) = k0 (1 + 0.3 sin(2 pi 400 t))), mesh
    damping and Rayleigh damping of the shafts."""
    a = geared_assembly()
    t = np.arange(round(t_end / h) + 1) * h
    k0 = 4e8
    kt = k0 * (1.0 + 0.3 * np.sin(2 * np.pi * 400.0 * t))
    moments = np.stack([kt, kt * 2e-3, kt * 1e-4], axis=1)
    torque = 20.0 * (1.0 - np.cos(2 * np.pi * 150.0 * t))
    m, k = a.mass(), a.stiffness()
    p = low_rank_problem(a, t, moments, c_mesh=800.0, force=torque)
    p = dataclasses.replace(p, c0=1e-6 * k + 5.0 * m)  # Rayleigh damping
    return a, p


def test_newmark_converges_at_second_order_on_the_assembly():
    """DTE errors against a step 16x finer fall 4x per halving: 3.3e-5, 8.0e-6, 1.9e-6 of the
    peak at h = 4, 2, 1 us (measured ratios 4.04, 4.20)."""
    ref_h = 2.5e-7
    _, ref = _smooth_case(ref_h)
    rres = integrate(ref)
    errs = []
    for h in (4e-6, 2e-6, 1e-6):
        _, p = _smooth_case(h)
        res = integrate(p)
        stride = round(h / ref_h)
        errs.append(np.abs(res.dte[:, 0] - rres.dte[::stride, 0]).max())
    ratios = [errs[0] / errs[1], errs[1] / errs[2]]
    assert ratios == pytest.approx([4.0, 4.0], rel=0.1)


@pytest.mark.slow
def test_assembly_engine_against_solve_ivp():
    """Radau (rtol 1e-9) on 50 ms of the forced geared assembly (40 DOFs, time-varying helical
    mesh, Rayleigh and mesh damping): the mesh's DTE within 1e-5 of its peak at h = 1 us
    (measured 2.0e-6)."""
    _, p = _smooth_case(1e-6)
    res = integrate(p)
    m, k, c = p.mass, p.k0, p.c0
    u = p.u
    minv = np.linalg.inv(m)
    n = m.shape[0]
    torque = lambda tt: 20.0 * (1.0 - np.cos(2 * np.pi * 150.0 * tt))  # noqa: E731
    basis = p.force_basis[0]

    def rhs(tt, y):
        q, qd = y[:n], y[n:]
        kt = 4e8 * (1.0 + 0.3 * np.sin(2 * np.pi * 400.0 * tt))
        kb = np.array([[kt, kt * 2e-3], [kt * 2e-3, kt * 1e-4]])
        fm = kb @ (u.T @ q) + np.array([[800.0, 0.0], [0.0, 0.0]]) @ (u.T @ qd)
        acc = minv @ (torque(tt) * basis - c @ qd - k @ q - u @ fm)
        return np.concatenate([qd, acc])

    sol = solve_ivp(rhs, (0.0, 0.05), np.zeros(2 * n), method="Radau", rtol=1e-9, atol=1e-14,
                    t_eval=p.t[::50])  # fmt: skip
    dte_ivp = u[:, 0] @ sol.y[:n]
    err = np.abs(res.dte[::50, 0] - dte_ivp).max() / np.abs(dte_ivp).max()
    assert err < 1e-5, err


@pytest.mark.parametrize("modal", [False, True])
def test_compiled_kernel_equals_its_reference_with_every_feature(modal):
    """Two terms (the helical mesh and a rank-one spur mesh with backlash), contact switches
    (k_left != k_right), split steps, mesh errors and a time-varying force: compiled and dense
    reference agree to 1e-9 of each channel's range, in physical coordinates and in the
    structure's modal ones (diagonal M, C and K: the compiled kernel's diagonal paths for the
    uniform steps, the split steps and the re-equilibration after a jump)."""
    a = geared_assembly()
    h = 2e-6
    base_t = np.arange(2001) * h
    # split a few steps (the grid of a contact switch)
    t = np.sort(np.concatenate([base_t, base_t[100:2000:97] + 0.37 * h]))
    nodes = t.size
    n = a.mass().shape[0]
    jump = (np.arange(nodes) % 53 == 0).astype(float)
    k_l = np.zeros((nodes, 2, 3))
    k_l[:, 0] = np.stack(
        [4e8 * (1 + 0.2 * np.sin(3e3 * t)), 8e5 * np.ones(nodes), 4e4 * np.ones(nodes)], 1
    )
    k_l[:, 1, 0] = 2e8
    k_r = k_l.copy()
    k_r[:, 0, 0] *= 1.0 - 0.1 * jump
    c_l = np.zeros((nodes, 2, 3))
    c_l[:, :, 0] = 500.0
    spur = GearMesh(base_radii=(0.05, 0.05), line_of_action_deg=30.0)
    u = np.column_stack([a.mesh_columns(1, 6, HELICAL), a.mesh_columns(2, 5, spur)])
    e = np.zeros((nodes, 2))
    e[:, 1] = 8e-6 * np.sin(2e3 * t)
    ed = np.zeros((nodes, 2))
    ed[:, 1] = 1.6e-2 * np.cos(2e3 * t)
    basis = np.zeros((1, n))
    basis[0, list(a.free).index(a.dof(0, "theta_z"))] = 1.0
    rng = np.random.default_rng(5)
    mass, k0 = a.mass(), a.stiffness()
    if modal:
        w2, phi = scipy.linalg.eigh(k0, mass)
        mass, k0 = np.eye(n), np.diag(w2)
        u, basis = phi.T @ u, basis @ phi
    p = LowRankProblem(
        t=t, mass=mass, c0=1e-6 * k0, k0=k0, u=u,
        k_left=k_l, k_right=k_r, c_left=c_l, c_right=c_l, e=e, e_dot=ed,
        force_coef=(30.0 * (1 + np.sin(4e3 * t))).reshape(-1, 1), force_basis=basis,
        out_index=np.arange(nodes), select=np.arange(3 * n), q0=rng.normal(0, 1e-7, n),
        qd0=np.zeros(n), backlash=np.array([0.0, 2e-6]), limit=1.0,
    )  # fmt: skip
    x = integrate(p, h_uniform=h)
    y = integrate_reference(p, h_uniform=h)
    assert x.status == y.status == 0
    scale = np.ptp(y.values, axis=0) + 1e-300
    assert np.all(np.abs(x.values - y.values).max(axis=0) <= 1e-9 * scale)
    assert_allclose(x.force, y.force, rtol=0, atol=1e-9 * np.ptp(y.force))
    # the backlash term runs on its drive flank and in its dead zone (the active set changes)
    gap = y.dte[:, 1] - e[:, 1]
    assert np.any(gap > 2e-6) and np.any(np.abs(gap) < 2e-6)


def test_refusals():
    a = geared_assembly()
    t = np.arange(3) * 1e-6
    p = low_rank_problem(a, t, np.tile([1e8, 1e5, 1e2], (3, 1)))
    with pytest.raises(ValueError, match="2 columns per term"):
        dataclasses.replace(p, u=p.u[:, :1])
    with pytest.raises(ValueError, match="rank one"):
        dataclasses.replace(p, backlash=np.array([1e-6]))


def test_the_rolling_bearing_in_the_engine_equals_its_reference():
    """A nonlinear rolling bearing with an outer-race defect between the pinion shaft's end and
    a housing mass, beside a spur mesh: the compiled Newton step against the dense reference
    (full-size Newton, the numpy bearing functions) over 3000 steps, to 1e-9 / 1e-9 / 1e-8 of
    each displacement / velocity / acceleration range (measured 1.5e-11 / 7.5e-11 / 2.6e-10:
    the compiled loop stops Newton at 1e-8 of z, the reference at 1e-11)."""
    from gearmon.simulator.bearings.arrays import kernel_arrays
    from gearmon.simulator.bearings.bearing import Bearing
    from gearmon.simulator.dynamics.newmark.problem import BearingCoupling

    mesh = GearMesh(base_radii=(R1, R2))
    a = Assembly(9)
    for i in range(3):
        a.add_shaft(i, i + 1, ShaftElement(0.1 / 3, 0.03))
        a.add_shaft(4 + i, 5 + i, ShaftElement(0.1 / 3, 0.04), spin=-0.4)
    for node in (3, 4, 7):
        a.add_support(node, ["u_x", "u_y"], 2e8)
    a.add_support(0, ["theta_z"], 2e4)
    a.add_disc(1, RigidDisc.solid(2 * R1 / math.cos(0.35), 0.03))
    a.add_disc(6, RigidDisc.solid(2 * R2 / math.cos(0.35), 0.03), spin=-0.4)
    a.add_disc(7, RigidDisc(3.0, 0.0, 0.05), spin=-0.4)
    a.add_disc(8, RigidDisc(1.0, 0.0, 0.0))  # the housing
    a.fix(8, ["theta_x", "theta_y", "theta_z"])
    k_h = (2 * math.pi * 5000) ** 2
    a.add_support(8, ["u_x", "u_y"], k_h, 2 * 0.05 * math.sqrt(k_h))
    n = a.mass().shape[0]
    h = 2e-6
    t = np.arange(3001) * h
    nodes = t.size
    kk = np.zeros((nodes, 1, 3))
    kk[:, 0, 0] = 4e8 * (1 + 0.2 * np.sign(np.sin(2 * np.pi * 900 * t)))
    cc = np.zeros((nodes, 1, 3))
    cc[:, 0, 0] = 500.0
    free = list(a.free)
    ub = np.zeros((n, 2))
    for c, d in enumerate(("u_x", "u_y")):
        ub[free.index(a.dof(0, d)), c] = 1.0
        ub[free.index(a.dof(8, d)), c] = -1.0
    brg = Bearing(gear="pinion", defect={"location": "outer", "width_mm": 1.0, "depth_um": 20.0})
    omega = 2 * np.pi * 25
    arr = kernel_arrays(brg, shaft_angle_end=omega * t[-1] + 1, radial_load=1000.0, rng=3)
    coupling = BearingCoupling(
        params=arr.params, jitter=arr.jitter, theta=omega * t, index=np.zeros(4, dtype=np.int64)
    )
    basis = np.zeros((2, n))
    basis[0, free.index(a.dof(7, "theta_z"))] = -1.0
    basis[1, free.index(a.dof(0, "u_y"))] = -1.0  # a radial load on the journal
    p = LowRankProblem(
        t=t, mass=a.mass(), c0=1e-6 * a.stiffness() + a.damping(), k0=a.stiffness(),
        u=a.mesh_columns(1, 6, mesh), k_left=kk, k_right=kk, c_left=cc, c_right=cc,
        e=np.zeros((nodes, 1)), e_dot=np.zeros((nodes, 1)),
        force_coef=np.column_stack([np.full(nodes, 50.0), np.full(nodes, 1000.0)]),
        force_basis=basis, out_index=np.arange(nodes), select=np.arange(3 * n),
        q0=np.zeros(n), qd0=np.zeros(n), limit=1.0, bearing=coupling, bearing_columns=ub,
    )  # fmt: skip
    x = integrate(p, h_uniform=h)
    y = integrate_reference(p, h_uniform=h)
    assert x.status == y.status == 0
    scale = np.ptp(y.values, axis=0) + 1e-300
    worst = np.abs(x.values - y.values).max(axis=0) / scale
    assert np.all(worst <= np.repeat([1e-9, 1e-9, 1e-8], n)), worst.max()
    # the journal is loaded into the rolling elements: it moves down in the clearance and beyond
    deflection = ub.T @ y.values[:, :n].T
    assert deflection[1].min() < -2.5e-6  # past the 2.5 um half clearance
    with pytest.raises(ValueError, match="needs its columns"):
        dataclasses.replace(p, bearing_columns=None)
