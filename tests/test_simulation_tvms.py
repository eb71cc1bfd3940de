"""The TVMS the dynamics uses: the scenario's stiffness options reach it, with ISO's load."""

from __future__ import annotations

from numpy.testing import assert_allclose

from gearmon.simulator.dynamics_config import Operation, Sensor
from gearmon.simulator.iso6336 import iso6336_stiffness
from gearmon.simulator.scenario import StiffnessOptions, load_scenario
from gearmon.simulator.scenario_tvms import scenario_tvms


def _scenario(load_torque_nm: float, calibration: str):
    s = load_scenario("healthy")
    return s.replace(
        stiffness=StiffnessOptions(method="B", calibration=calibration),
        operation=Operation(input_speed_rpm=1500.0, load_torque_nm=load_torque_nm),
        sensor=Sensor(sample_rate_hz=20_000.0, duration_s=0.1),
    )


def test_iso_calibration_uses_the_operating_load():
    pair = load_scenario("healthy").gear_pair
    # 250 N m on the gear: F_t = 250 / rp2 = 3704 N, 309 N/mm > 100 N/mm: no low-load factor
    full = scenario_tvms(_scenario(250.0, "iso6336"))
    assert_allclose(full.mean(), iso6336_stiffness(pair).k_mean, rtol=2e-3)
    # 20 N m: F_t / b = 24.7 N/mm < 100 N/mm: c' scaled by (24.7 / 100)^0.25 (ISO 6336-1)
    low = scenario_tvms(_scenario(20.0, "iso6336"))
    f_t = 20.0 / pair.gear(1).rp
    iso_low = iso6336_stiffness(pair, load=f_t)
    assert iso_low.load_factor < 0.75
    assert_allclose(low.mean(), iso_low.k_mean, rtol=2e-3)
    # without calibration the load does not matter
    raw_a = scenario_tvms(_scenario(250.0, "none")).mean()
    raw_b = scenario_tvms(_scenario(20.0, "none")).mean()
    assert_allclose(raw_a, raw_b, rtol=1e-12)
