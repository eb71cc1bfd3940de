"""``[bearing_rig]`` scenarios: the bearing test rig simulated and acquired as a record.

The rig (:func:`gearmon.simulator.bearings.rig.simulate_bearing_rig`: a journal in the nonlinear
rolling bearing, the bearing in a housing mode) is integrated at ``fs_int = D fs``, the smallest
multiple of the output rate at or above ``min_internal_rate_hz`` and 20 x the housing
frequency, for the settling time, the decimator's margins and the record. The channels are then
made as for a gear record (:mod:`gearmon.simulator.simulation.acquisition`): the displacement of
the DOF, differenced once or twice for velocity or acceleration, low-passed and decimated to
``fs``; noise at the sensor's SNR. The element jitter is drawn from the same child of the
``[sensor]`` seed as a pinion bearing's in a gear record.

References
----------
Sawalhi, N. & Randall, R. B. (2008). Simulating gear and bearing interactions in the presence
of faults, part I. MSSP 22(8), 1924-1951 (the housing resonance).
"""

from __future__ import annotations

import math

import numpy as np

from gearmon.simulator.bearings.rig import simulate_bearing_rig
from gearmon.simulator.dynamics.supports import JITTER_STREAM, jitter_rng
from gearmon.simulator.scenario import Scenario
from gearmon.simulator.sections import QUANTITIES
from gearmon.simulator.simulation import acquisition
from gearmon.simulator.simulation.labels import rig_metadata
from gearmon.simulator.simulation.record import UNITS, Record

__all__ = ["RIG_DOFS", "rig_internal_factor", "simulate_rig"]

#: sensor location -> column of the rig's displacement (x_s, y_s, x_h, y_h)
RIG_DOFS = {"pinion_x": 0, "pinion_y": 1, "pinion_housing": 3}
#: least internal steps per period of the housing mode
STEPS_PER_HOUSING_PERIOD = 20


def rig_internal_factor(scenario: Scenario) -> int:
    """The decimation factor D (at least 2): ``D fs`` is the rig's integration rate [Hz]."""
    rig = scenario.section("bearing_rig")
    fs = float(scenario.section("sensor").sample_rate_hz)
    need = max(
        rig.min_internal_rate_hz,
        STEPS_PER_HOUSING_PERIOD * scenario.bearings[0].housing_frequency_hz,
    )
    return max(2, math.ceil(need / fs - 1e-9))


def simulate_rig(scenario: Scenario) -> Record:
    """Simulate the record of a ``[bearing_rig]`` scenario (module docstring).

    Parameters
    ----------
    scenario : Scenario
        A scenario of kind ``"bearing_rig"``.

    Returns
    -------
    Record
        Primary channel ``<location>_<quantity>_<unit>`` (default the housing acceleration
        ``pinion_housing_acceleration_m_s2``), extra channels as requested, the metadata
        (:func:`gearmon.simulator.simulation.labels.rig_metadata`).

    References
    ----------
    Sawalhi & Randall (2008), part I; Newmark (1959).
    """
    if scenario.kind != "bearing_rig":
        raise TypeError(f"simulate_rig takes a [bearing_rig] scenario, got {scenario.kind!r}")
    rig = scenario.section("bearing_rig")
    sensor = scenario.section("sensor")
    bearing = scenario.bearings[0]
    fs = float(sensor.sample_rate_hz)
    factor = rig_internal_factor(scenario)
    fs_int = factor * fs
    n_out = max(1, round(sensor.duration_s * fs))
    pad = acquisition.margin(factor)
    first = round(rig.settling_time_s * fs_int)
    total = first + 2 * pad + (n_out - 1) * factor + 1
    response = simulate_bearing_rig(
        bearing,
        shaft_hz=rig.shaft_speed_rpm / 60.0,
        radial_load=rig.radial_load_n,
        duration=(total - 1) / fs_int,
        fs=fs_int,
        journal_mass_kg=rig.journal_mass_kg,
        rng=jitter_rng(sensor.seed, JITTER_STREAM),
    )
    location = sensor.location or "pinion_housing"
    wanted = [f"{location}_{sensor.quantity}"]
    wanted += [c for c in sensor.channels if c not in wanted]
    cols, names, order = [], [], []
    for w in wanted:
        loc, q = w.rsplit("_", 1)
        k = QUANTITIES.index(q)
        x = response.displacement[first:, RIG_DOFS[loc]]
        cols.append(acquisition.difference(x, fs_int, k))
        names.append(f"{loc}_{q}_{UNITS[('linear', q)]}")
        order.append(k)
    data = acquisition.decimate(np.stack(cols), factor, n_out, derivative=order)
    channels = {nm: data[i] for i, nm in enumerate(names)}
    primary = names[0]
    acquisition.add_sensor_outputs(
        channels, primary, sensor, lambda t: rig.shaft_speed_rpm / 60.0 * t
    )
    iters = response.newton_iterations[first:]
    meta = rig_metadata(
        scenario,
        signal_name=primary,
        internal_rate_hz=fs_int,
        factor=factor,
        radial_stiffness=response.radial_stiffness,
        damping=response.damping,
        newton_iterations=(float(np.mean(iters)), int(np.max(iters))),
    )
    return Record(signal=channels[primary], fs=fs, channels=channels, metadata=meta)
