"""Drivetrains from finite elements: shafts, gear meshes, supports, reduction and the step problem.

Owns the drivetrain model (:mod:`.model`: an :class:`~gearmon.simulator.elements.assembly.Assembly`
with its gear meshes and their TVMS, the motor coupling at imposed speed, the load, the sensors;
its modes, its Craig-Bampton reduction and the
:class:`~gearmon.simulator.dynamics.newmark.problem.LowRankProblem` on a step grid aligned to every
mesh's contact switches) and the library's machines (:mod:`.two_stage`: seed 002's two-stage
gearbox; :mod:`.locomotive`: seed 003's helical locomotive drive). May import
:mod:`gearmon.simulator.elements`, :mod:`gearmon.simulator.stiffness`,
:mod:`gearmon.simulator.geometry`, :mod:`gearmon.simulator.cracks` (the shaft crack's
compliance), :mod:`gearmon.simulator.dynamics`; the record (decimation, channels) is
:mod:`gearmon.simulator.simulation.drivetrain`'s, which ``[drivetrain]`` scenarios reach.
"""

from gearmon.core.lazy import lazy_exports

__all__, __getattr__, __dir__ = lazy_exports(
    __name__,
    {
        "CrackableShaft": "model",
        "Drivetrain": "model",
        "ShaftCrackSpec": "model",
        "LOCOMOTIVE": "locomotive",
        "locomotive_drive": "locomotive",
        "MeshSpec": "model",
        "StepPlan": "model",
        "TWO_STAGE_NODES": "two_stage",
        "two_stage_gearbox": "two_stage",
    },
)
