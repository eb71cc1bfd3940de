"""Simulation: a scenario's run from plan to record.

Owns the plan of a run, its named steps from the scenario's tables to the Newmark problem
(:mod:`.plan`), the run and the record it gives (:mod:`.run`), the acquisition (anti-alias
filter, decimation, noise: :mod:`.acquisition`), the record and its files (:mod:`.record`) and the
labels and metadata (:mod:`.labels`), and the record of a ``[bearing_rig]`` scenario
(:mod:`.rig`). May import everything below it in
:mod:`gearmon.simulator`; the commands import it, never the other way.
"""

from gearmon.core.lazy import lazy_exports

__all__, __getattr__, __dir__ = lazy_exports(
    __name__,
    {
        "Plan": "plan",
        "plan_run": "plan",
        "run_plan": "run",
        "simulate": "run",
        "simulate_rig": "rig",
        "Record": "record",
        "condition": "labels",
        "faults": "labels",
    },
)
