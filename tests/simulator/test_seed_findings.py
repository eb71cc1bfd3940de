"""Seed findings on the library scenarios (``simulator/scenarios/``), measured with gearmon.diagnostics.

Complements ``tests/test_simulate.py``, which checks the physics on scenario objects built in
Python with a plain numpy FFT. Here the records come from the shipped TOML files through
``load_scenario`` and are measured with the diagnostics package, and the tests pin what that
file does not: every library file simulates, the reason the indicators are taken on the
displacement minus its mean, the small-crack insensitivity of seed 000 sec. 4.3, the linearity
behind the variable-load trend of sec. 4.2 (and where it departs from the seed), and the growth
of the shaft-crack sidebands with depth (seed 003).

Seed pair at 1500 rpm: pinion 25 Hz, gear 10 Hz, mesh 900 Hz.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest
from numpy.testing import assert_allclose

from gearmon.diagnostics.indicators import time_indicators
from gearmon.diagnostics.relative import relative_increment
from gearmon.diagnostics.sidebands import sideband_analysis
from gearmon.simulator.scenario import available_scenarios, load_scenario
from gearmon.simulator.simulation import simulate

FR, TEETH = 25.0, (36, 90)
DEPTHS = (10, 25, 50, 70)
KEYS = ("rms", "kurtosis", "shape_factor", "impulse_factor", "crest_factor")


def _run(name: str):
    return simulate(load_scenario(name))


def _short(name: str, duration: float = 0.2):
    sc = load_scenario(name)
    sensor = dataclasses.replace(sc.section("sensor"), duration_s=duration)
    return sc, simulate(sc.replace(sensor=sensor))


def _indicators(x) -> dict[str, float]:
    d = time_indicators(x, detrend_kind="constant").as_dict()
    return {k: d[k] for k in KEYS}


@pytest.fixture(scope="module")
def stable():
    return {d: _run("healthy" if d == 0 else f"crack_{d}") for d in (0, *DEPTHS)}


@pytest.fixture(scope="module")
def increments(stable):
    base = _indicators(stable[0].signal)
    return {d: relative_increment(_indicators(stable[d].signal), base) for d in DEPTHS}


@pytest.mark.parametrize("name", available_scenarios())
def test_every_library_scenario_loads_and_simulates(name):
    sc, rec = _short(name)
    assert rec.signal.size == round(0.2 * rec.fs)
    assert np.all(np.isfinite(rec.signal)) and np.std(rec.signal) > 0
    for ch in rec.channels.values():
        assert np.all(np.isfinite(ch))
    md = rec.metadata
    if sc.kind == "drivetrain":  # seed 002's and 003's machines (test_drivetrain_scenario)
        bearing = any(b.defect is not None for b in sc.bearings)
        shaft = sc.section("shaft_crack") is not None
        expected = ("compound" if sc.cracks else "bearing") if bearing else None
        fault = "crack" if sc.cracks else "shaft_crack" if shaft else "healthy"
        assert md["condition"] == (expected or fault)
        speed = 2096.0 if sc.section("drivetrain").machine == "locomotive" else 1500.0
        assert md["load_kind"] == "constant" and md["input_speed_rpm"] == [speed, speed]
        return
    shaft = sc.section("shaft_crack")
    if any(b.defect is not None for b in sc.bearings):
        cracked_shaft = shaft is not None and shaft.depth_ratio > 0
        expected = "compound" if sc.cracks or cracked_shaft else "bearing"
    else:
        expected = "crack" if sc.cracks else "shaft_crack" if shaft else "healthy"
    assert md["condition"] == expected
    assert md["load_kind"] == sc.section("load").kind
    assert md["input_speed_rpm"] == [1500.0, 1500.0]
    # the seed's 100 N m input for 250 N m load (z1/z2 = 0.4) passes the loader's check
    op = sc.section("operation")
    assert math.isclose(op.input_torque_nm, op.load_torque_nm * 36 / 90, rel_tol=1e-2)


def test_static_deflection_pins_raw_factors_near_one(stable):
    """Why seed 000 sec. 4.3 indicators are taken on the displacement minus its mean."""
    x = stable[0].signal
    # static deflection on the 1e8 N/m supports: 250 N m / r_b2 / 1e8 = 39.4 um
    rb2 = load_scenario("healthy").gear_pair.gear(1).rb
    assert_allclose(-np.mean(x), 250.0 / rb2 / 1e8, rtol=1e-2)
    raw = time_indicators(x)
    assert abs(raw.shape_factor - 1.0) < 1e-3
    assert raw.crest_factor < 1.1 and raw.impulse_factor < 1.1
    # on the raw signal even the 70 % crack leaves the shape factor within 1e-3 of the healthy one
    assert abs(time_indicators(stable[70].signal).shape_factor / raw.shape_factor - 1) < 1e-3


def test_indicator_increments_grow_with_depth(increments):
    """RMS, kurtosis, impulse and crest factors grow over 10 -> 25 -> 50 -> 70 %; the shape factor
    is flat below 50 % (within 1e-3 of the healthy value, its sign and order there are numerical
    detail) and grows from 25 to 50 to 70 %."""
    table = np.array([[increments[d][k] for k in KEYS] for d in DEPTHS])
    grow = [KEYS.index(k) for k in ("rms", "kurtosis", "impulse_factor", "crest_factor")]
    assert np.all(np.diff(table[:, grow], axis=0) > 0), table
    shape = table[:, KEYS.index("shape_factor")]
    assert np.all(np.abs(shape[:2]) < 1e-3) and np.all(np.diff(shape[1:]) > 0), shape
    assert np.all(table[2:] > 0)  # above the healthy value from 50 % on


def test_small_cracks_leave_energy_indicators_flat(increments):
    """Seed 000 sec. 4.3: 'when the crack depth is small, the trend of each indicator is stable'.

    True for RMS, kurtosis and shape factor (below 1 % up to 25 %; kurtosis and shape factor are
    even a few 1e-4 below the healthy value at 10 %), not for the peak-based impulse and crest
    factors, which follow the single largest impact and move first.
    """
    for d in (10, 25):
        for k in ("rms", "kurtosis", "shape_factor"):
            assert abs(increments[d][k]) < 1e-2, (d, k, increments[d][k])
        for k in ("impulse_factor", "crest_factor"):
            assert increments[d][k] > 3e-2, (d, k, increments[d][k])
    # and the steep rise past the tooth centreline: kurtosis x 10 from 50 to 70 %
    assert increments[70]["kurtosis"] > 10 * increments[50]["kurtosis"]


@pytest.fixture(scope="module")
def variable():
    out = {}
    for amp in (25, 50, 75):
        rec = _run(f"variable_load_crack_50_a{amp}")
        out[amp] = sideband_analysis(
            rec.signal - rec.signal.mean(), rec.fs, shaft_hz=FR, teeth=TEETH, harmonics=5
        )
    return out


def _mean_sb(a, source, orders, *, relative=True):
    vals = [
        a.line(k, source, s * n).amplitude / (a.line(k).amplitude if relative else 1.0)
        for k in (3, 4, 5)
        for n in orders
        for s in (-1, 1)
    ]
    return float(np.mean(vals))


def test_variable_load_sidebands_are_linear_in_the_amplitude(variable):
    """Seed 000 sec. 4.2 on the library series (A = 25, 50, 75 N m about 250 N m).

    The mesh stays loaded, so the response is linear in the load: the 10 Hz load sidebands have
    the amplitude-modulation ratio A / (2 T0) to their harmonic, and the 25 Hz fault sidebands
    (orders 1 and 3; order 2, 50 Hz, is the 5th 10 Hz sideband) keep the same absolute amplitude,
    so they fall relative to the load sidebands as 1 / A. The seed reports that the fault
    sidebands themselves decrease: our model does not reproduce that absolute decrease.
    """
    amps = np.array([25.0, 50.0, 75.0])
    load_sb = np.array([_mean_sb(variable[a], "gear", (1,)) for a in (25, 50, 75)])  # 10 Hz
    assert_allclose(load_sb, amps / (2 * 250.0), rtol=2e-2)
    fault_abs = np.array(
        [_mean_sb(variable[a], "pinion", (1, 3), relative=False) for a in (25, 50, 75)]
    )
    assert_allclose(fault_abs, fault_abs[0], rtol=1e-2)
    ratio = np.array([_mean_sb(variable[a], "pinion", (1, 3)) for a in (25, 50, 75)]) / load_sb
    assert np.all(np.diff(ratio) < 0)
    assert_allclose(ratio * amps, ratio[0] * amps[0], rtol=2e-2)


def test_healthy_variable_load_has_load_but_no_fault_sidebands():
    """The healthy pair under fluctuation: 10 Hz sidebands (seed 000 sec. 4.2.1 sees none; the
    load amplitude-modulates the mesh deflection), but no 25 Hz ones."""
    rec = _run("variable_load_healthy")
    a = sideband_analysis(
        rec.signal - rec.signal.mean(), rec.fs, shaft_hz=FR, teeth=TEETH, harmonics=5
    )
    assert_allclose(_mean_sb(a, "gear", (1,)), 50.0 / (2 * 250.0), rtol=2e-2)
    assert _mean_sb(a, "pinion", (1, 3)) < 1e-6


def test_shaft_crack_sidebands_grow_with_depth():
    """Seed 003: sidebands fm +- n fr grow with the shaft-crack depth (library files a/D 0.2, 0.4,
    0.5, Mayes-Davies breathing), read on the recorded pinion y displacement."""
    first, second = [], []
    for name in ("shaft_crack_20", "shaft_crack", "shaft_crack_50"):
        rec = _run(name)
        x = rec.channels["pinion_y_displacement_m"]
        a = sideband_analysis(x - x.mean(), rec.fs, shaft_hz=FR, teeth=TEETH, harmonics=3)
        first.append(np.mean([a.line(k, "pinion", s).amplitude / a.line(k).amplitude
                              for k in (1, 2, 3) for s in (-1, 1)]))  # fmt: skip
        second.append(np.mean([a.line(k, "pinion", 2 * s).amplitude / a.line(k).amplitude
                               for k in (1, 2, 3) for s in (-1, 1)]))  # fmt: skip
    assert np.all(np.diff(first) > 0) and np.all(np.diff(second) > 0)
    assert first[0] > 1e-3


@pytest.mark.slow
def test_crack_angle_study_at_fixed_length():
    """Seed 000 sec. 4.3: at a fixed crack length (2.1 mm, the 45 deg / 50 % crack) the
    indicators change little at small angles and grow past 45 deg, kurtosis the fastest."""
    base = _indicators(_run("healthy").signal)
    names = ("crack_50_angle_15", "crack_50_angle_30", "crack_50", "crack_50_angle_60",
             "crack_50_angle_75")  # fmt: skip
    table = np.array([[relative_increment(_indicators(_run(n).signal), base)[k] for k in KEYS]
                      for n in names])  # fmt: skip
    assert np.all(np.diff(table[:, [0, 1, 3, 4]], axis=0) > 0)  # RMS, kurtosis, impulse, crest
    assert np.all(np.abs(table[0, :3]) < 1e-2)  # 15 deg: RMS, kurtosis, shape within 1 %
    assert np.argmax(table[-1]) == KEYS.index("kurtosis")
