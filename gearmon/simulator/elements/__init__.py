"""Finite elements of drivetrains: shafts, rigid discs, their assembly and its reduction.

Owns the element matrices (:mod:`.shaft`: the Timoshenko shaft element of Nelson (1980) in two
bending planes with the torsional bar beside it, its gyroscopic matrix, and rigid discs), the
gear mesh between two shaft nodes, spur or helical slice by slice (:mod:`.mesh`), the breathing
transverse crack inside a shaft element as a rank-2 stiffness term (:mod:`.crack`), their assembly
into global mass, damping, gyroscopic and stiffness matrices with supports and the complex
modes (:mod:`.assembly`), and the Craig-Bampton reduction that keeps the DOFs the time-varying
and nonlinear elements act on (:mod:`.reduction`). Imports ``numpy``, ``scipy``,
:mod:`gearmon.errors` and, for the crack's breathing law, :mod:`gearmon.simulator.cracks.shaft`. The finite-element drivetrain of the
datasets' second machine builds on it (:mod:`gearmon.simulator.drivetrain`); the lumped-pair
dynamics do not use it yet.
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
        "complex_modes": "assembly",
        "whirl_direction": "assembly",
        "GearMesh": "mesh",
        "BreathingCrack": "crack",
        "CraigBampton": "reduction",
        "craig_bampton": "reduction",
    },
)
