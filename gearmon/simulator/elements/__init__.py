"""Finite elements of drivetrains: shafts, rigid discs, their assembly and its reduction.

Owns the element matrices (:mod:`.shaft`: the Timoshenko shaft element of Nelson (1980) in two
bending planes with the torsional bar beside it, and rigid discs), their assembly into global
mass and stiffness matrices with supports (:mod:`.assembly`), and the Craig-Bampton reduction
that keeps the DOFs the time-varying and nonlinear elements act on (:mod:`.reduction`). Imports
only ``numpy``, ``scipy`` and :mod:`gearmon.errors`. The finite-element drivetrain of the
datasets' second machine builds on it; the lumped-pair dynamics do not use it yet.
"""

from gearmon.core.lazy import lazy_exports

__all__, __getattr__, __dir__ = lazy_exports(
    __name__,
    {
        "DOFS": "shaft",
        "RigidDisc": "shaft",
        "ShaftElement": "shaft",
        "Assembly": "assembly",
        "natural_frequencies": "assembly",
        "CraigBampton": "reduction",
        "craig_bampton": "reduction",
    },
)
