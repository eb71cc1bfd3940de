"""The TVMS a scenario's dynamics uses: tabulated between contact switches, cached per pair.

One period of the pinion angle (a mesh cycle healthy; z1 mesh cycles with a pinion crack, z2 with
a gear crack, their lcm with both) evaluated by the potential energy method
(:func:`gearmon.simulator.mesh.mesh_stiffness`) and stored as a
:class:`~gearmon.simulator.mesh_table.PiecewiseTVMS`; cached on the gear pair, stiffness
options, cracks and load when they are hashable.
"""

from __future__ import annotations

import functools
import math
from typing import Any

import numpy as np

from gearmon.simulator.mesh_table import PiecewiseTVMS
from gearmon.simulator.record_metadata import section as _section


def _period_turns(pair, cracks) -> int:
    """Mesh cycles in one period of the TVMS: 1, z1 (pinion crack), z2 (gear crack) or lcm."""
    z1, z2 = pair.teeth
    gears = {getattr(c, "gear", "pinion") for c in cracks}
    if not gears:
        return 1
    if gears == {"pinion"}:
        return z1
    if gears == {"gear"}:
        return z2
    return math.lcm(z1, z2)


def _tvms_uncached(
    pair, stiffness, cracks, n_samples: int, load: float | None = None
) -> PiecewiseTVMS:
    from gearmon.simulator.mesh import mesh_stiffness

    zones = pair.contact_zones()
    turns = _period_turns(pair, cracks)
    base = np.array([0.0, zones.double_end])
    breaks = (np.arange(turns)[:, None] * zones.period + base[None, :]).ravel()
    kwargs: dict[str, Any] = {}
    if stiffness is not None:
        kwargs = {"method": stiffness.method, "calibration": stiffness.calibration}
        if stiffness.calibration == "iso6336" and load is not None:
            kwargs["load"] = load  # ISO 6336-1 low-load correction of c'
        if getattr(stiffness, "coupling", False):
            kwargs["coupling"] = True

    def fun(theta):
        return mesh_stiffness(pair, theta, cracks=tuple(cracks), **kwargs).k_total

    return PiecewiseTVMS.from_function(fun, breaks, turns * zones.period, n_samples=n_samples)


@functools.lru_cache(maxsize=64)
def _tvms_cached(pair, stiffness, cracks, n_samples: int, load: float | None) -> PiecewiseTVMS:
    return _tvms_uncached(pair, stiffness, cracks, n_samples, load)


def scenario_tvms(scenario: Any, *, n_samples: int = 33) -> PiecewiseTVMS:
    """The scenario's TVMS tabulated between contact switches (cached when hashable)."""
    pair = scenario.gear_pair
    stiffness = getattr(scenario, "stiffness", None)
    cracks = tuple(getattr(scenario, "cracks", ()) or ())
    operation = _section(scenario, "operation")
    # nominal tangential load at the gear's reference circle [N], for ISO's low-load correction
    load = None if operation is None else operation.load_torque_nm / pair.gear(1).rp
    try:
        return _tvms_cached(pair, stiffness, cracks, n_samples, load)
    except TypeError:  # unhashable parts
        return _tvms_uncached(pair, stiffness, cracks, n_samples, load)
