"""Seed 002's two-stage gearbox: topology, reduction, statics and its record."""

from __future__ import annotations

import math

import numpy as np
import pytest
import scipy.linalg
from numpy.testing import assert_allclose

from gearmon.errors import ParameterError
from gearmon.simulator.cracks.tooth import Crack
from gearmon.simulator.drivetrain.two_stage import TWO_STAGE_NODES, two_stage_gearbox
from gearmon.simulator.elements.reduction import craig_bampton
from gearmon.simulator.simulation.drivetrain import simulate_drivetrain

SPEED = 1500.0 * 2 * math.pi / 60


@pytest.fixture(scope="module")
def gearbox():
    return two_stage_gearbox()


def test_topology_is_seed_002s(gearbox):
    """Seed 002's node numbers (1-based): gears at 7, 16, 20, 29; 33 nodes with the housing;
    stage 1 meshes at 900 Hz and stage 2 at 270 Hz at 1500 rpm (36 x 25 Hz, 27 x 10 Hz)."""
    s1, s2 = gearbox.meshes
    assert (s1.pinion_node + 1, s1.gear_node + 1) == (7, 16)
    assert (s2.pinion_node + 1, s2.gear_node + 1) == (20, 29)
    assert gearbox.assembly.n_nodes == TWO_STAGE_NODES["housing"]
    assert [m.mesh_frequency(SPEED) for m in gearbox.meshes] == pytest.approx([900.0, 270.0])
    assert gearbox.output_spin == pytest.approx(36 / 90 * 27 / 30)
    with pytest.raises(ParameterError, match="refine must be an integer >= 1"):
        two_stage_gearbox(refine=0)


def test_reduction_keeps_the_first_twenty_modes(gearbox):
    """Craig-Bampton at the default cut-off (2 max(3 x 900 Hz, fs / 2) = 20 kHz at 20 kHz):
    162 -> 53 DOFs, the first 20 modes at mean mesh stiffness within 0.5 % of the full
    model's (measured 0.072 %); the issue's floor, 10 kHz (46 DOFs), 0.38 %; 5 kHz (40 DOFs)
    1.4 %. Refining the elements twice moves the first five modes by under 3e-5: seed 002's
    mesh is converged."""
    f_full, _ = gearbox.modes(20)
    m, k, _ = gearbox.structure()
    km = k + gearbox.mean_mesh_stiffness()
    errors = {}
    for cut in (gearbox.default_cutoff(SPEED, 20e3), 10e3, 5e3):
        red = craig_bampton(m, k, gearbox.boundary(), cutoff_hz=cut)
        t = red.transformation
        w2 = scipy.linalg.eigh(t.T @ km @ t, t.T @ m @ t, eigvals_only=True)[:20]
        errors[cut] = (t.shape[1], np.max(np.abs(np.sqrt(w2) / (2 * math.pi) / f_full - 1)))
    assert errors[20e3][0] == 53 and errors[20e3][1] < 0.005
    assert errors[20e3][1] < errors[10e3][1] < errors[5e3][1]
    fine, _ = two_stage_gearbox(refine=2).modes(5)
    assert_allclose(fine, f_full[:5], rtol=3e-5)


@pytest.mark.slow
def test_reduced_record_against_the_full_model(gearbox):
    """50 ms at 1500 rpm, 100 N m, both at the reduced model's internal rate (460 kHz): the
    housing and DTE RMS of the reduced model within 1 % of the full model's (measured -0.7 %
    housing, -0.06 / -0.4 % DTE; against the full model at its own 2.48 MHz over 0.1 s:
    -0.4 % and +0.04 / -0.4 %). The stage-2 mesh force, with more high-frequency content, is
    3.8 % low and not held to 1 %."""
    kw = {"speed_rpm": 1500.0, "load_torque_nm": 100.0, "duration_s": 0.05,
          "settling_time_s": 0.03}  # fmt: skip
    red = simulate_drivetrain(gearbox, **kw)
    full = simulate_drivetrain(gearbox, reduce=False, factor=red.plan.factor, **kw)
    assert red.plan.problem.mass.shape[0] == 53 and full.plan.problem.mass.shape[0] == 162
    for name in ("housing_x_acceleration", "housing_y_acceleration", "stage_1_dte", "stage_2_dte"):
        ratio = np.std(red.channels[name]) / np.std(full.channels[name])
        assert ratio == pytest.approx(1.0, abs=0.01), name


def test_statics_mesh_forces_and_bearing_reactions(gearbox):
    """A 100 N m output torque at mean mesh stiffness: the stage-2 mesh force is T / r_b4 and
    stage 1's F_2 r_b3 / r_b2 (to 1e-9); each shaft's bearing reactions balance the mesh
    forces on it (to 1e-9 of the force)."""
    a = gearbox.assembly
    _, k, _ = gearbox.structure()
    km = k + gearbox.mean_mesh_stiffness()
    f = np.zeros(km.shape[0])
    f[gearbox._free_index(gearbox.output_node, "theta_z")] = -100.0
    q = np.zeros(5 * a.n_nodes)
    q[a.free] = np.linalg.solve(km, f)
    u = gearbox.mesh_columns()
    forces = [
        mesh.tvms.mean() * float(u[:, 2 * j] @ q[a.free]) for j, mesh in enumerate(gearbox.meshes)
    ]
    s1, s2 = gearbox.meshes
    f2 = 100.0 / s2.pair.gear(1).rb
    assert forces[1] == pytest.approx(f2, rel=1e-9)
    assert forces[0] == pytest.approx(f2 * s2.pair.gear(0).rb / s1.pair.gear(1).rb, rel=1e-9)
    # bearing reactions (force on the shaft: -k (u - u_housing)) against the mesh forces
    housing = a.n_nodes - 1

    def reaction(b: int) -> np.ndarray:
        node = b - 1
        rel = q[[a.dof(node, "u_x"), a.dof(node, "u_y")]]
        if b == 5:
            rel = rel - q[[a.dof(housing, "u_x"), a.dof(housing, "u_y")]]
        return -1e8 * rel

    n1, n2 = (m.element.direction[:2] for m in gearbox.meshes)
    input_r = reaction(5) + reaction(13)
    inter_r = reaction(14) + reaction(22)
    output_r = reaction(23) + reaction(31)
    # the gear pushes the pinion back along -n: the pinion shaft's bearings push along +n
    assert_allclose(input_r, forces[0] * n1, atol=1e-9 * forces[0])
    assert_allclose(inter_r, -forces[0] * n1 + forces[1] * n2, atol=1e-9 * forces[0])
    assert_allclose(output_r, -forces[1] * n2, atol=1e-9 * forces[1])


@pytest.fixture(scope="module")
def records(gearbox):
    kw = {"speed_rpm": 1500.0, "load_torque_nm": 100.0, "duration_s": 0.4}
    cracked = two_stage_gearbox(
        cracks=[Crack(gear="pinion", tooth=0, depth_percent=45.0, angle_deg=45.0)]
    )
    return simulate_drivetrain(gearbox, **kw), simulate_drivetrain(cracked, **kw)


def _amplitude(x: np.ndarray, fs: float, f: float) -> float:
    win = np.hanning(x.size)
    spec = np.abs(np.fft.rfft((x - x.mean()) * win)) * 2 / win.sum()
    freqs = np.fft.rfftfreq(x.size, 1 / fs)
    return float(spec[np.argmin(np.abs(freqs - f))])


@pytest.mark.slow
def test_the_housing_hears_both_meshes_and_the_crack(records):
    """0.4 s at node 5's housing: the 900 Hz and 270 Hz mesh lines stand 2.2e4 and 2.8e3
    times above the spectrum's median (measured); a 45 % crack on the stage-1 pinion raises the
    input-shaft sidebands 900 +- 25 Hz 94-fold (a healthy pair has none: every tooth alike) and
    leaves the stage-2 line within 0.03 %."""
    healthy, cracked = records
    fs = 20e3
    y_h, y_c = (
        healthy.channels["housing_y_acceleration"],
        cracked.channels["housing_y_acceleration"],
    )
    floor = np.median(np.abs(np.fft.rfft((y_h - y_h.mean()) * np.hanning(y_h.size))))
    floor *= 2 / np.hanning(y_h.size).sum()
    for f in (900.0, 270.0):
        assert _amplitude(y_h, fs, f) > 20 * floor
    side_h = _amplitude(y_h, fs, 875.0) + _amplitude(y_h, fs, 925.0)
    side_c = _amplitude(y_c, fs, 875.0) + _amplitude(y_c, fs, 925.0)
    assert side_c > 3 * side_h
    assert _amplitude(y_c, fs, 270.0) == pytest.approx(_amplitude(y_h, fs, 270.0), rel=0.1)


@pytest.mark.slow
def test_the_outer_race_defect_shows_bpfo_at_node_5():
    """two_stage_bearing_outer against the same gearbox with a healthy rolling bearing, 1 s:
    the squared envelope (2-8 kHz) at BPFO = 3.05 x 25 Hz = 76.3 Hz is 27 times the healthy
    bearing's (measured 894 against 33), its second harmonic 57 times (839 against 15)."""
    import dataclasses

    import scipy.signal

    from gearmon.simulator import load_scenario, simulate

    outer = load_scenario("two_stage_bearing_outer")
    healthy_brg = dataclasses.replace(outer.bearings[0], defect=None)
    records = {
        "outer": simulate(outer),
        "healthy": simulate(outer.replace(bearings=(healthy_brg,))),
    }
    bpfo = records["outer"].metadata["bearing"]["bpfo_hz"]
    assert bpfo == pytest.approx(76.316, abs=1e-3)
    sos = scipy.signal.butter(4, [2000, 8000], btype="band", fs=20e3, output="sos")
    lines = {}
    for name, rec in records.items():
        env = np.abs(scipy.signal.hilbert(scipy.signal.sosfiltfilt(sos, rec.signal))) ** 2
        w = np.hanning(env.size)
        spec = np.abs(np.fft.rfft((env - env.mean()) * w)) * 2 / w.sum()
        freq = np.fft.rfftfreq(env.size, 1 / 20e3)
        lines[name] = [spec[np.abs(freq - k * bpfo) < 1.5].max() for k in (1, 2)]
    assert lines["outer"][0] > 10 * lines["healthy"][0]
    assert lines["outer"][1] > 10 * lines["healthy"][1]
    assert records["outer"].metadata["faults"] == ["bearing"]


def test_the_reduction_is_cached_by_the_matrices(gearbox):
    """A second plan of the same machine reuses its Craig-Bampton and modal basis (the same
    read-only arrays, so the same problem to the bit); a different machine (its elements cut
    in two) gets its own."""
    from gearmon.simulator.drivetrain import model

    kw = {"speed_rpm": 1500.0, "load_torque_nm": 100.0, "duration_s": 0.01,
          "sample_rate_hz": 20e3}  # fmt: skip
    first = gearbox.plan(**kw)
    count = len(model._BASES)
    again = two_stage_gearbox().plan(**kw)
    assert len(model._BASES) == count
    assert np.array_equal(first.transformation, again.transformation)
    assert np.array_equal(first.problem.k_left, again.problem.k_left)
    cached = next(iter(model._BASES.values()))[0]
    assert not cached.flags.writeable
    finer = two_stage_gearbox(refine=2).plan(**kw)
    assert finer.transformation.shape[0] != first.transformation.shape[0]
