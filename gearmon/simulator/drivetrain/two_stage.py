"""Seed 002's two-stage parallel-shaft gearbox as finite elements.

Topology (seed 002 sec. 4, its node numbers, 1-based): the input shaft in 12 Timoshenko
elements (nodes 1-13), the intermediate shaft in 8 (nodes 14-22), the output shaft in 9 (nodes
23-32); the stage-1 pinion at node 7 meshing with the stage-1 gear at node 16, the stage-2
pinion at node 20 with the stage-2 gear at node 29; bearings at nodes 5, 13, 14, 22, 23 and 31;
speed imposed on the input shaft (node 1, through the motor coupling), torque on the output
shaft (node 32); the accelerometer on the end cover at the input shaft's bearing at node 5 (a
housing mass, node 33 here). Every node keeps Nelson's five DOFs (u_x, u_y, theta_x, theta_y,
theta_z); seed 002's "two lateral translations and one torsion" per node is this model with the
tilts condensed, which the Craig-Bampton reduction does for the interior nodes.

The seed's gear, shaft and bearing tables were lost in extraction. The choices, and where they
come from:

- stage 1: the seeds' shared pair (seed 001 Table 1: m 1.5 mm, z 36/90, b 12 mm, 20 deg, E 206
  GPa, nu 0.289, bores 16.7 / 41.8 mm). Seed 002's 36-tooth pinion is this one: its crack starts
  at radius 25.38 mm (seed 002 sec. 2, point (25.337, 1.4847)), between this pinion's root
  (25.125 mm) and base (25.37 mm) circles;
- stage 2: seed 004's pair (m 4 mm, z 27/30, b 20 mm, 20 deg), bores 41.8 / 50 mm;
- shafts: solid, of the gears' bore diameters (16.7, 41.8, 50 mm), elements 20 mm long, so both
  housing walls are at z = 80 and 240 mm from the coupling end (bearings 5, 14, 23 and 13, 22,
  31) and both meshes are in one plane each (z = 120 and 200 mm);
- bearings: linear, 1e8 N/m radial (gearmon's [dynamics] support_stiffness_n_m); the housing at
  node 5 a 1 kg mass with a 5 kHz, 5 %-damped mode (gearmon's [bearing] housing defaults);
- the motor coupling: the lumped model's input shaft, G pi d^4 / (32 L) with d 16.7 mm and L 100
  mm (6.1e3 N m/rad);
- structural damping: Rayleigh, 2 % at 200 Hz and 10 kHz (assumed: the usual 1-5 % of steel
  gearbox structures); mesh damping ratio 0.07 (gearmon's default).

Both centre lines lie along +x (the shafts side by side in one plane); the input turns about +z.

References
----------
Seed 002 (wind-turbine test bench gearbox, sec. 4); seed 001 Table 1; seed 004 Table 1.
Nelson, H. D. (1980). J. Mech. Des. 102(4), 793-803.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Any

from gearmon.errors import ParameterError
from gearmon.simulator.drivetrain.model import (
    CrackableShaft,
    Drivetrain,
    MeshSpec,
    add_housing,
    rayleigh_coefficients,
)
from gearmon.simulator.dynamics.model import input_shaft_stiffness
from gearmon.simulator.elements.assembly import Assembly
from gearmon.simulator.elements.mesh import GearMesh
from gearmon.simulator.elements.shaft import RigidDisc, ShaftElement
from gearmon.simulator.geometry import GearPair
from gearmon.simulator.stiffness.table import tvms_table

__all__ = ["TWO_STAGE_NODES", "stage_1_pair", "stage_2_pair", "two_stage_gearbox"]

#: seed 002's node numbers (1-based)
TWO_STAGE_NODES = {
    "input_shaft": (1, 13),
    "intermediate_shaft": (14, 22),
    "output_shaft": (23, 32),
    "stage_1_pinion": 7,
    "stage_1_gear": 16,
    "stage_2_pinion": 20,
    "stage_2_gear": 29,
    "bearings": (5, 13, 14, 22, 23, 31),
    "housing": 33,
}
ELEMENT_LENGTH = 0.02  # [m]
SUPPORT_STIFFNESS = 1e8  # [N/m]


def stage_1_pair() -> GearPair:
    """The default first stage: the seeds' pair (seed 001 Table 1)."""
    return GearPair(module_mm=1.5, teeth=(36, 90), face_width_mm=12.0,
                    bore_diameter_mm=(16.7, 41.8), poisson_ratio=0.289)  # fmt: skip


def stage_2_pair() -> GearPair:
    """The default second stage: seed 004's pair (m 4 mm, z 27/30, b 20 mm)."""
    return GearPair(module_mm=4.0, teeth=(27, 30), face_width_mm=20.0,
                    bore_diameter_mm=(41.8, 50.0), poisson_ratio=0.3)  # fmt: skip


def _gear_disc(pair: GearPair, i: int) -> RigidDisc:
    g = pair.gear(i)
    return RigidDisc.solid(2.0 * g.rf, pair.face_width, 2.0 * g.r_int)


def two_stage_gearbox(
    *,
    stage_1: GearPair | None = None,
    stage_2: GearPair | None = None,
    cracks: Sequence[Any] = (),
    stiffness: Any = None,
    load_torque_nm: float = 100.0,
    refine: int = 1,
    initial_angle: float = 0.0,
    bearing: Any = None,
    shaft_crack: Any = None,
) -> Drivetrain:
    """Seed 002's two-stage gearbox (see the module docstring for every choice).

    Parameters
    ----------
    stage_1, stage_2 : GearPair, optional
        The pairs; defaults the seed pairs above.
    cracks : sequence of Crack
        Tooth-root cracks of stage 1 (seed 002's crack is on its pinion).
    stiffness : StiffnessOptions, optional
        The ``[stiffness]`` options of both TVMS.
    load_torque_nm : float
        Output torque [N m] the TVMS's ISO low-load factor is evaluated at.
    refine : int
        Each of seed 002's elements cut into ``refine`` (a convergence study); 1 keeps the
        seed's mesh.
    initial_angle : float
        Input shaft (stage-1 pinion) angle at t = 0 [rad]; the stage-2 pinion is then at
        ``initial_angle z1 / z2``.
    bearing : Bearing, optional
        The nonlinear rolling bearing at node 5 (seed 002's faulty bearing, on the cracked
        gear's side), in place of the linear one; its housing keys set the housing mode.
    shaft_crack : ShaftCrack, optional
        A breathing crack in the input shaft between its bearings (nodes 5 and 13: D 16.7 mm,
        span 160 mm, the stage-1 pinion at 40 mm).

    Returns
    -------
    Drivetrain
        Nodes 0-based; with ``refine = 1`` seed node k is node k - 1 (the housing is node 32).

    References
    ----------
    Seed 002 sec. 4 (topology); seed 001 Table 1 and seed 004 Table 1 (the pairs).
    """
    p1 = stage_1 or stage_1_pair()
    p2 = stage_2 or stage_2_pair()
    if isinstance(refine, bool) or int(refine) != refine or refine < 1:
        raise ParameterError(f"refine must be an integer >= 1, got {refine!r}")
    r = int(refine)
    z1, z2 = p1.teeth
    z3, z4 = p2.teeth
    spin = {"input": 1.0, "intermediate": -z1 / z2, "output": (z1 / z2) * (z3 / z4)}
    nodes = TWO_STAGE_NODES
    shafts = (
        ("input", nodes["input_shaft"], p1.bore_diameter_mm[0]),
        ("intermediate", nodes["intermediate_shaft"], p1.bore_diameter_mm[1]),
        ("output", nodes["output_shaft"], p2.bore_diameter_mm[1]),
    )
    # seed node k of a shaft starting at seed node f sits at offset + (k - f) r
    offset, start = {}, 0
    for name, (first, last), _ in shafts:
        offset[name] = (first, start)
        start += (last - first) * r + 1

    def node(k: int) -> int:
        for name, (first, last), _ in shafts:
            if first <= k <= last:
                f, o = offset[name]
                return o + (k - f) * r
        return start  # the housing

    a = Assembly(start + 1)
    for name, (first, last), d_mm in shafts:
        el = ShaftElement(ELEMENT_LENGTH / r, d_mm * 1e-3)
        for k in range(node(first), node(last)):
            a.add_shaft(k, k + 1, el, spin=spin[name])
    a.add_disc(node(nodes["stage_1_pinion"]), _gear_disc(p1, 0), spin=spin["input"])
    a.add_disc(node(nodes["stage_1_gear"]), _gear_disc(p1, 1), spin=spin["intermediate"])
    a.add_disc(node(nodes["stage_2_pinion"]), _gear_disc(p2, 0), spin=spin["intermediate"])
    a.add_disc(node(nodes["stage_2_gear"]), _gear_disc(p2, 1), spin=spin["output"])
    housing = start
    add_housing(a, housing, bearing)
    supports = []
    for b in nodes["bearings"]:
        if b == 5 and bearing is not None:
            supports += [(node(b), "u_x"), (node(b), "u_y")]
            continue  # the rolling bearing: a nonlinear element, not a spring
        to = housing if b == 5 else None
        a.add_support(node(b), ["u_x", "u_y"], SUPPORT_STIFFNESS, to_node=to)
        supports += [(node(b), "u_x"), (node(b), "u_y")]
    supports += [(housing, "u_x"), (housing, "u_y")]
    a.add_support(0, ["theta_z"], input_shaft_stiffness(p1, 0.1))

    meshes = []
    for name, pair, pin, gear, sense, ratio in (
        ("stage_1", p1, nodes["stage_1_pinion"], nodes["stage_1_gear"], 1, 1.0),
        ("stage_2", p2, nodes["stage_2_pinion"], nodes["stage_2_gear"], -1, z1 / z2),
    ):
        rb = (pair.gear(0).rb, pair.gear(1).rb)
        loa = sense * (90.0 - math.degrees(pair.working_pressure_angle))
        element = GearMesh(base_radii=rb, line_of_action_deg=loa, drive_sense=sense)
        # the nominal tangential load at the gear's reference circle (ISO low-load factor)
        gear_torque = load_torque_nm if name == "stage_2" else load_torque_nm * z3 / z4
        tvms = tvms_table(
            pair,
            stiffness,
            cracks if name == "stage_1" else (),
            tangential_load=gear_torque / pair.gear(1).rp,
        )
        phase = initial_angle * ratio
        meshes.append(MeshSpec(name, node(pin), node(gear), pair, element, tvms, ratio, phase))
    cracked = ()
    if shaft_crack is not None:
        first, last = nodes["input_shaft"]
        el = ShaftElement(ELEMENT_LENGTH / r, p1.bore_diameter_mm[0] * 1e-3)
        count = (last - first) * r
        shaft = CrackableShaft(
            name="the two-stage gearbox's input shaft",
            nodes=tuple(range(node(first), node(last) + 1)),
            z=tuple(k * ELEMENT_LENGTH / r for k in range(count + 1)),
            elements=(el,) * count,
            first_bearing_z=(5 - first) * ELEMENT_LENGTH,
            span=(13 - 5) * ELEMENT_LENGTH,
            gear_z=(nodes["stage_1_pinion"] - first) * ELEMENT_LENGTH,
            spin=spin["input"],
            phase=initial_angle,
            closed_direction=math.radians(meshes[0].element.line_of_action_deg),
        )
        cracked = (shaft.crack(shaft_crack),)
    return Drivetrain(
        assembly=a,
        meshes=tuple(meshes),
        input_node=0,
        output_node=node(nodes["output_shaft"][1]),
        output_spin=spin["output"],
        support_dofs=supports,
        sensors={"housing_x": (housing, "u_x"), "housing_y": (housing, "u_y")},
        rayleigh=rayleigh_coefficients(0.02, 200.0, 10e3),
        mesh_damping_ratio=0.07,
        bearing=None if bearing is None else (node(5), housing, bearing),
        bearing_linear_stiffness=SUPPORT_STIFFNESS,
        shaft_cracks=cracked,
    )
