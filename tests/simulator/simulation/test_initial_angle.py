"""``[operation] initial_pinion_angle_deg``: the record starts at that pinion angle.

A check with a closed form: the pinion has 36 identical teeth but one cracked. Starting the
record one tooth pitch (10 deg) later with the crack on tooth ``j + 1`` is the same motion as
starting at 0 with the crack on tooth ``j``: the gear's teeth are all healthy, so which of them
meets the pinion does not matter. The two records agree to rounding; a record started at a
different angle does not.
"""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from gearmon.errors import ScenarioError
from gearmon.simulator import Operation, Sensor, load_scenario, simulate
from gearmon.simulator.dynamics.grid import SpeedProfile


def _record(tooth: int, angle_deg: float, speed=1500.0):
    s = load_scenario("crack_50")
    op = dataclasses.replace(
        s.section("operation"), initial_pinion_angle_deg=angle_deg, input_speed_rpm=speed
    )
    sensor = Sensor(sample_rate_hz=20_000.0, duration_s=0.08, quantity="displacement")
    cracks = (dataclasses.replace(s.cracks[0], tooth=tooth),)
    return simulate(s.replace(operation=op, sensor=sensor, cracks=cracks)).signal


@pytest.mark.parametrize("speed", [1500.0, (1200.0, 1800.0)])
def test_one_tooth_later_is_the_next_tooth(speed):
    a = _record(0, 0.0, speed)
    b = _record(1, 10.0, speed)
    scale = np.max(np.abs(a - a.mean()))
    assert np.max(np.abs(a - b)) < 1e-6 * scale
    c = _record(0, 10.0, speed)  # same start, crack one tooth off: the crack meets later
    assert np.max(np.abs(a - c)) > 1e-2 * scale


def test_default_is_zero_and_range_is_checked():
    assert Operation(input_speed_rpm=1500, load_torque_nm=250).initial_pinion_angle_deg == 0.0
    for bad in (-1.0, 360.0):
        with pytest.raises(ScenarioError, match=r"initial_pinion_angle_deg.*\[0, 360\)"):
            Operation(input_speed_rpm=1500, load_torque_nm=250, initial_pinion_angle_deg=bad)


def test_time_of_angle_inverts_angle_with_an_offset():
    for w1 in (150.0, 190.0):
        sp = SpeedProfile(150.0, w1, 0.5, theta0=1.3)
        t = np.linspace(-0.2, 0.8, 101)
        assert np.allclose(sp.time_of_angle(sp.angle(t)), t, atol=1e-12)
        assert sp.angle(np.array([0.0]))[0] == 1.3
