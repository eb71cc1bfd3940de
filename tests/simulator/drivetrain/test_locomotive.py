"""Seed 003's locomotive drive: its pair, modes and reduction, statics, the shaft crack's
sidebands under both breathing laws, and why its Table 4 is not ours (a linear model)."""

from __future__ import annotations

import math

import numpy as np
import pytest
import scipy.linalg
from numpy.testing import assert_allclose

from gearmon.errors import ScenarioError
from gearmon.simulator.cracks.shaft import ShaftCrack
from gearmon.simulator.drivetrain.locomotive import (
    LOCOMOTIVE,
    locomotive_drive,
    locomotive_pair,
    wheel_rail_stiffness,
)
from gearmon.simulator.drivetrain.two_stage import two_stage_gearbox
from gearmon.simulator.elements.reduction import craig_bampton
from gearmon.simulator.simulation.drivetrain import simulate_drivetrain

RPM = 2096.0
SPEED = RPM * 2 * math.pi / 60
FR = RPM / 60
FM = 17 * FR
AXLE_TORQUE = 3000.0 * 105 / 17


def crack_50(breathing: str = "mayes_davies") -> ShaftCrack:
    return ShaftCrack(shaft_diameter_mm=120, span_mm=400, depth_ratio=50 / 120,
                      breathing=breathing)  # fmt: skip


@pytest.fixture(scope="module")
def drive():
    return locomotive_drive()


def test_seed_003s_pair_speed_and_wheel_rail_contact(drive):
    """Seed 003 Table 1's pair at a' = 554.395 mm (ratio 6.176); 2096 rpm gives its fr 34.9 Hz
    and fm 593.9 Hz, and 80 km/h on 1.25 m wheels; Zhai's Hertz law at 122.6 kN per wheel
    gives 1.52e9 N/m, Mindlin's tangential ratio 0.824 of it; the shaft crack's keys must be
    the machine's, or the error names the key and both values."""
    pair = locomotive_pair()
    assert pair.centre_distance * 1e3 == pytest.approx(554.395, abs=5e-4)
    assert 105 / 17 == pytest.approx(6.176, abs=5e-4)
    assert drive.meshes[0].mesh_frequency(SPEED) == pytest.approx(593.9, abs=0.05)
    wheel_hz = FR * 17 / 105
    assert wheel_hz * math.pi * LOCOMOTIVE["wheel_diameter"] * 3.6 == pytest.approx(80, abs=0.1)
    k_t, k_n = wheel_rail_stiffness()
    assert k_n == pytest.approx(1.52e9, rel=0.005)
    assert k_t / k_n == pytest.approx(1.4 / 1.7, rel=1e-12)
    with pytest.raises(
        ScenarioError, match=r"shaft_crack span_mm must be 400 \(the locom.*got 300"
    ):
        locomotive_drive(shaft_crack=ShaftCrack(shaft_diameter_mm=120, span_mm=300,
                                                depth_ratio=0.25))  # fmt: skip
    with pytest.raises(ScenarioError, match=r"shaft_crack shaft_diameter_mm must be 16\.7"):
        two_stage_gearbox(shaft_crack=crack_50())


def test_modes_converged_and_kept_by_the_reduction(drive):
    """Refining every element twice moves the first 20 modes (39.2 Hz ... 1.07 kHz) by under
    1e-3 (measured 6.4e-4); the default reduction (3 max(3 fm, fs / 2) = 30 kHz: 137 -> 123
    DOFs) keeps them within 0.5 % of the full model's (measured 2.8e-6)."""
    f_full, _ = drive.modes(20)
    fine, _ = locomotive_drive(refine=2).modes(20)
    assert np.max(np.abs(fine / f_full - 1)) < 1e-3
    m, k, _ = drive.structure()
    km = k + drive.mean_mesh_stiffness()
    red = craig_bampton(m, k, drive.boundary(), cutoff_hz=drive.default_cutoff(SPEED, 20e3))
    t = red.transformation
    w2 = scipy.linalg.eigh(t.T @ km @ t, t.T @ m @ t, eigvals_only=True)[:20]
    assert (m.shape[0], t.shape[1]) == (137, 123)
    assert np.max(np.abs(np.sqrt(w2) / (2 * math.pi) / f_full - 1)) < 0.005


def test_statics_helical_mesh_force_and_pinion_bearings(drive):
    """The axle torque at mean mesh stiffness: the normal mesh force is T / (r_b2 cos beta_b)
    (to 1e-9); the pinion shaft's bearings carry its transverse part F_n cos(beta_b) along +n
    (to 1e-9): across n a couple from the axial force's tilting moment F_n sin(beta_b) r_b1
    over the 400 mm span, along n the lever rule about the moving load centre, which the
    shafts' misalignment under load shifts off the mesh plane (both to 1e-6)."""
    a = drive.assembly
    _, k, _ = drive.structure()
    km = k + drive.mean_mesh_stiffness()
    f = np.zeros(km.shape[0])
    f[drive._free_index(drive.output_node, "theta_z")] = AXLE_TORQUE  # against the -z spin
    q = np.zeros(5 * a.n_nodes)
    q[a.free] = np.linalg.solve(km, f)
    mesh = drive.meshes[0]
    s0, s1, _ = mesh.mean_moments()
    u = drive.mesh_columns()
    force = s0 * float(u[:, 0] @ q[a.free]) + s1 * float(u[:, 1] @ q[a.free])
    beta_b = mesh.element.base_helix_angle
    rb1, rb2 = mesh.element.base_radii
    assert force == pytest.approx(AXLE_TORQUE / (rb2 * math.cos(beta_b)), rel=1e-9)
    housing = a.n_nodes - 1
    k_b = LOCOMOTIVE["bearing_stiffness"]
    reactions = []
    for b in LOCOMOTIVE["pinion_bearings"]:
        rel = q[[a.dof(b, "u_x"), a.dof(b, "u_y")]]
        if b == LOCOMOTIVE["pinion_bearings"][0]:
            rel = rel - q[[a.dof(housing, "u_x"), a.dof(housing, "u_y")]]
        reactions.append(-k_b * rel)
    n = mesh.element.direction[:2]
    assert_allclose(sum(reactions), force * math.cos(beta_b) * n, atol=1e-9 * force)
    # the axial force at the base circle tilts the pinion in the plane of its lever arm
    # (across n): a couple of reactions +-M / span, M = F_a r_b1; along n they are equal
    moment = force * math.sin(beta_b) * rb1
    across = np.array([-n[1], n[0]])
    diff = reactions[1] - reactions[0]
    assert abs(float(diff @ across)) * 0.4 / 2 == pytest.approx(moment, rel=1e-6)
    # along n the transverse force acts at the load centre zeta_c = (S1 d0 + S2 d1) / F_n from
    # the mesh plane (z = 0.3 m), which the shafts' bending misalignment moves
    _, s1, s2 = mesh.mean_moments()
    d0, d1 = float(u[:, 0] @ q[a.free]), float(u[:, 1] @ q[a.free])
    zeta_c = (s1 * d0 + s2 * d1) / force
    r_b_along = float(reactions[1] @ n)
    assert r_b_along * 0.4 == pytest.approx(force * math.cos(beta_b) * (0.2 + zeta_c), rel=1e-6)
    assert 1e-3 < zeta_c < 0.085  # measured +4.6 mm, inside the 170 mm face


def test_the_record_is_linear_in_the_torque(drive):
    """No backlash, linear bearings, an uncalibrated TVMS: every excitation scales with the
    load, so the record at 2000 N m is twice the 1000 N m record to 1e-9 of its peak. Seed
    003's Table 4 (RMS 2.45 / 2.93 / 4.06 m/s^2 at 1000 / 2000 / 3000 N m: 1 : 1.20 : 1.66) is
    not proportional; its track irregularities excite the housing whatever the torque."""
    kw = {"speed_rpm": RPM, "duration_s": 0.02, "settling_time_s": 0.01}
    one = simulate_drivetrain(drive, load_torque_nm=AXLE_TORQUE / 3, **kw)
    two = simulate_drivetrain(drive, load_torque_nm=2 * AXLE_TORQUE / 3, **kw)
    y1, y2 = one.channels["housing_y_acceleration"], two.channels["housing_y_acceleration"]
    assert np.max(np.abs(y2 - 2 * y1)) < 1e-9 * np.max(np.abs(y2))


def _amp(x: np.ndarray, f: float, fs: float = 20e3) -> float:
    win = np.hanning(x.size)
    spec = np.abs(np.fft.rfft((x - x.mean()) * win)) * 2 / win.sum()
    i = int(np.argmin(np.abs(np.fft.rfftfreq(x.size, 1 / fs) - f)))
    return float(spec[i - 1 : i + 2].max())


@pytest.fixture(scope="module")
def breathing_records():
    kw = {"speed_rpm": RPM, "load_torque_nm": AXLE_TORQUE, "duration_s": 0.5}
    return {
        law: simulate_drivetrain(
            locomotive_drive(shaft_crack=None if law == "healthy" else crack_50(law)), **kw
        ).channels["housing_y_acceleration"]
        for law in ("healthy", "mayes_davies", "cos2")
    }


@pytest.mark.slow
def test_the_two_breathing_laws_sidebands(breathing_records):
    """0.5 s at the housing, 50 mm crack (a / D = 0.417), 3000 N m. Healthy: no fr sidebands
    (3.3e-5 of the fm line, the window's leakage). Mayes & Davies (open once per revolution):
    fm +- fr nearly as strong as fm +- 2 fr (odd / even 0.66, measured), the seed's reported
    fm +- fr. Seed 003's own cos^2(phi) (closed twice per revolution): the even sidebands only,
    up to the weak odd ones the rotating anisotropy leaves (odd / even 0.021)."""
    rec = breathing_records
    odd = {k: _amp(y, FM - FR) + _amp(y, FM + FR) for k, y in rec.items()}
    even = {k: _amp(y, FM - 2 * FR) + _amp(y, FM + 2 * FR) for k, y in rec.items()}
    line = _amp(rec["healthy"], FM)
    assert odd["healthy"] + even["healthy"] < 1e-4 * line
    assert odd["mayes_davies"] > 0.5 * even["mayes_davies"] > 0.01 * line
    assert odd["cos2"] < 0.15 * even["cos2"]
    assert even["cos2"] > 0.01 * line


@pytest.mark.slow
def test_a_shaft_crack_in_the_two_stage_gearbox():
    """The same [shaft_crack] in seed 002's input shaft (16.7 mm over 160 mm, pinion at 40 mm;
    a / D = 0.4 at the pinion): sidebands 900 +- 25 Hz rise above the healthy gearbox's (which
    has none, every tooth alike), measured 0.3 s."""
    kw = {"speed_rpm": 1500.0, "load_torque_nm": 100.0, "duration_s": 0.3}
    sc = ShaftCrack(shaft_diameter_mm=16.7, span_mm=160, depth_ratio=0.4)
    y_h, y_c = (
        simulate_drivetrain(two_stage_gearbox(shaft_crack=c), **kw).channels[
            "housing_y_acceleration"
        ]
        for c in (None, sc)
    )
    side = {k: _amp(y, 875.0) + _amp(y, 925.0) for k, y in (("h", y_h), ("c", y_c))}
    assert side["c"] > 10 * side["h"]


@pytest.mark.parametrize("refine", [1, 2, 3])
def test_a_crack_at_a_node_takes_the_element_after_it(refine):
    """At the pinion (0.1 + 0.2 m = 0.30000000000000004 in floating point) the crack goes into
    the element that starts at the pinion node, at s = 0, whatever the rounding: the two sides
    differ by 12 % of the crack's added deflection (the helical mesh couple acts at the node),
    so the side is a rule, not an accident; crack_position_mm = 260 lands inside its element."""
    drive = locomotive_drive(refine=refine, shaft_crack=crack_50())
    (c,) = drive.shaft_cracks
    pinion = LOCOMOTIVE["pinion_node"] * refine
    assert (c.node_1, c.node_2, c.crack.position) == (pinion, pinion + 1, 0.0)
    inside = ShaftCrack(shaft_diameter_mm=120, span_mm=400, depth_ratio=0.25,
                        crack_position_mm=260.0)  # fmt: skip
    (c,) = locomotive_drive(refine=refine, shaft_crack=inside).shaft_cracks
    le = 0.05 / refine
    assert c.node_1 == math.floor(0.36 / le) and c.crack.position == pytest.approx(
        0.36 - c.node_1 * le, abs=1e-12
    )


@pytest.mark.slow
def test_reduced_record_against_the_full_model(drive):
    """30 ms after 20 ms of settling, both at 1.8 MHz (the full model's 137 DOFs, dense):
    the default reduction (cut-off 3 max(3 fm, fs / 2) = 30 kHz, 123 DOFs) gives the housing
    RMS within 1 % (measured +0.08 % y, +0.02 % x); the two-stage gearbox's factor 2 (20 kHz,
    101 DOFs) would not (+2.0 % y): why this machine carries its own factor."""
    import dataclasses

    kw = {"speed_rpm": RPM, "load_torque_nm": AXLE_TORQUE, "duration_s": 0.03,
          "settling_time_s": 0.02, "factor": 90,
          "outputs": [("housing_y", 2), ("housing_x", 2)]}  # fmt: skip
    full = simulate_drivetrain(drive, reduce=False, modal=False, **kw)
    red = simulate_drivetrain(drive, **kw)
    coarse = simulate_drivetrain(dataclasses.replace(drive, cutoff_factor=2.0), **kw)
    assert (full.plan.problem.mass.shape[0], red.plan.problem.mass.shape[0]) == (137, 123)

    def rms(rec, c):
        return float(np.sqrt(np.mean(rec.channels[c] ** 2)))

    for c in ("housing_y_acceleration", "housing_x_acceleration"):
        assert rms(red, c) / rms(full, c) == pytest.approx(1.0, abs=0.01), c
    y = "housing_y_acceleration"
    assert rms(coarse, y) / rms(full, y) > 1.015
