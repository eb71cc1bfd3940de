"""Every library scenario gives the record it gave at e29c5e9, sample for sample, same channels.

Issue 10 moved the simulator into subpackages without changing its physics. The move itself was
checked once against full records at 1e-12 of each channel's largest value (same machine, same
numpy and numba). These pins keep it true: 128 evenly spaced samples, the RMS and the peak of
every channel of every library scenario, written by e29c5e9 (tests/simulator/data/). The
tolerance is 1e-9 of the channel's peak, not 1e-12: the backlash scenario amplifies a 1e-13
perturbation (one ulp of a different BLAS summation order) to about 1e-12, so a numpy or numba
upgrade would make a tighter pin flaky, while any change of the model moves these values by far
more than 1e-9.

The ``[drivetrain]`` scenarios (seed 002's two-stage gearbox and seed 003's locomotive drive,
added after e29c5e9) are pinned the same way by ``records_drivetrain.json``, written when each
machine was added (by simulating each ``two_stage_*`` and ``locomotive_*`` scenario and keeping
the same summary).
"""

from __future__ import annotations

import json
import warnings
from pathlib import Path

import numpy as np
import pytest

from gearmon.simulator import available_scenarios, load_scenario, simulate

_DATA = Path(__file__).parent / "data"
PINS = {
    **json.loads((_DATA / "records_e29c5e9.json").read_text())["records"],
    **json.loads((_DATA / "records_drivetrain.json").read_text())["records"],
}
RTOL_OF_PEAK = 1e-9


def test_every_library_scenario_is_pinned():
    assert sorted(PINS) == available_scenarios()


@pytest.mark.slow
@pytest.mark.parametrize("name", sorted(PINS))
def test_record_matches_its_pin(name):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # crack_70 warns that its tooth top is detached
        rec = simulate(load_scenario(name))
    pins = PINS[name]
    assert sorted(rec.channels) == sorted(pins)
    for channel, pin in pins.items():
        x = np.asarray(rec.channels[channel])
        assert x.size == pin["n"], channel
        idx = np.linspace(0, x.size - 1, len(pin["values"])).round().astype(int)
        atol = RTOL_OF_PEAK * pin["peak"]
        np.testing.assert_allclose(x[idx], pin["values"], rtol=0, atol=atol, err_msg=channel)
        np.testing.assert_allclose(np.sqrt(np.mean(x * x)), pin["rms"], rtol=0, atol=atol)
        np.testing.assert_allclose(np.max(np.abs(x)), pin["peak"], rtol=0, atol=atol)
