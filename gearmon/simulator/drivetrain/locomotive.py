"""Seed 003's locomotive drive as finite elements: a helical pair, the pinion shaft and the axle.

The pair is seed 003 Table 1's: normal module 9 mm, z 17/105, helix 8 deg, normal pressure
angle 20 deg, tip clearance coefficient 0.266 (dedendum 1.266 m_n), contact face 170 mm (the
gear's; the pinion is 174 mm wide), centre distance 554.395 mm, overlap ratio 0.837. The seed's
vehicle (car body, bogies, six wheelsets, track irregularities, wheel-rail creep) is not
modelled: the drive stands on the rails through its wheels, and the sensor is the gearbox
housing at the pinion shaft's motor-side bearing. Every other dimension was lost in extraction;
the choices, and where they come from:

- the pinion shaft ("gear shaft", seed 003: fm / fr = 17 makes the cracked shaft the pinion's):
  solid, D = 120 mm (below the pinion's 131.7 mm root circle, as an integral pinion shaft
  must be; the seed's 50 mm crack is then a / D = 0.417, inside the strip model's 0.5),
  bearings 400 mm apart with the pinion at mid-span, 50 mm elements from the motor coupling
  end (z = 0) to the far bearing (z = 0.5 m): bearings at z = 0.1 and 0.5 m, pinion at 0.3 m;
- the axle: solid, 200 mm, from the gear-side wheel (z = -0.1 m) to the far wheel (z = 1.4 m,
  wheels 1.5 m apart: the 1435 mm gauge plus the tread), 100 mm elements, the gear at z = 0.3 m
  between the gearbox's axle bearings at z = 0.1 and 0.5 m (the housing walls of the pinion
  shaft's bearings);
- gears: rigid discs of their root circles and face widths, the pinion's around its shaft, the
  gear's on the 200 mm axle seat (solid: a webbed gear weighs about half of its 867 kg); the
  TVMS's rim bores 90 mm (the integral pinion, whose body Sainsot's rim formula stands in for)
  and 200 mm;
- wheels: steel discs of the 1250 mm tread diameter (fr 34.9 Hz at 80 km/h with the ratio
  6.176 gives 1.25 m), 67.5 mm thick on the 200 mm axle: 634 kg (650 kg with the axle inside
  them), about a monobloc locomotive wheel's mass, on the rail by the linearised Hertz contact
  of Zhai's wheel-rail law ``delta = G P^(2/3)``, ``G = 4.57e-8 R^-0.149`` at half a 25 t axle
  load: 1.52e9 N/m vertically (y) and Mindlin's tangential ratio ``2 (1 - nu) / (2 - nu)`` of
  it longitudinally (x), both on the axle's centre: the rolling constraint at the contact point
  (``u_x + R theta_z``) and the creep are left out, so the axle's twist meets only its
  inertia, the gear and the load;
- bearings: linear, 1e9 N/m radial (the order of a 120 mm cylindrical roller bearing at the
  seed's 20 kN per bearing by Palmgren's line-contact law, softened by its seat), the motor-side
  one into a housing patch (gearmon's 1 kg, 5 kHz, 5 % end-cover patch of the two-stage
  gearbox) that carries the accelerometer, or the nonlinear rolling bearing of a ``[bearing]``;
- the motor: imposed speed through a 120 mm, 0.5 m torsion bar (G pi D^4 / (32 L));
  the load torque on the gear-side wheel;
- damping: Rayleigh 2 % at 200 Hz and 10 kHz, mesh damping ratio 0.07, as the two-stage
  gearbox;
- reduction: the interior modes up to 3 max(3 f_m, fs / 2) (30 kHz at 20 kHz sampling), not the
  two-stage gearbox's 2: at 20 kHz the housing RMS is 2.0 % above the full model's, at 30 kHz
  0.08 % (:meth:`~gearmon.simulator.drivetrain.model.Drivetrain.default_cutoff`).

Both centre lines lie in the x-z plane; the pinion turns about +z (the axle about -z), its line
of action at ``90 - alpha_wt`` deg from x, so the mesh force pushes the pinion towards -y
(its compressed side, where a shaft crack is closed, faces the line of action).

References
----------
Seed 003 (locomotive gear shaft crack), Table 1.
Zhai, W. (2020). Vehicle-Track Coupled Dynamics: Theory and Applications. Springer, ch. 2
(wheel-rail normal contact).
Mindlin, R. D. (1949). Compliance of elastic bodies in contact. J. Appl. Mech. 16, 259-268.
Palmgren, A. (1959). Ball and Roller Bearing Engineering, 3rd ed., SKF (line contact).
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
from gearmon.simulator.elements.assembly import Assembly
from gearmon.simulator.elements.mesh import GearMesh
from gearmon.simulator.elements.shaft import STEEL, RigidDisc, ShaftElement
from gearmon.simulator.geometry import HelicalPair
from gearmon.simulator.stiffness.helical import helical_tvms_table

__all__ = ["LOCOMOTIVE", "locomotive_drive", "locomotive_pair"]

#: the layout (module docstring) [m, N/m, kg]
LOCOMOTIVE = {
    "pinion_shaft_diameter": 0.12,
    "pinion_shaft_elements": 10,  # 50 mm each, z = 0 .. 0.5
    "pinion_node": 6,  # z = 0.3
    "pinion_bearings": (2, 10),  # z = 0.1, 0.5
    "axle_diameter": 0.2,
    "axle_elements": 15,  # 100 mm each, z = -0.1 .. 1.4
    "gear_node": 4,  # of the axle: z = 0.3
    "axle_bearings": (2, 6),  # z = 0.1, 0.5
    "wheels": (0, 15),  # z = -0.1, 1.4
    "bearing_stiffness": 1e9,
    "wheel_diameter": 1.25,
    "wheel_width": 0.0675,
    "axle_load_kg": 25e3,
    "coupling_length": 0.5,
    "n_slices": 50,
}


def locomotive_pair() -> HelicalPair:
    """Seed 003 Table 1's helical pair (the module docstring)."""
    return HelicalPair(
        normal_module_mm=9.0, teeth=(17, 105), face_width_mm=170.0, helix_angle_deg=8.0,
        bore_diameter_mm=(90.0, 200.0), dedendum_coefficient=1.266,
    )  # fmt: skip


def wheel_rail_stiffness() -> tuple[float, float]:
    """(longitudinal, vertical) linearised wheel-rail contact stiffness [N/m] (Zhai; Mindlin)."""
    p = LOCOMOTIVE["axle_load_kg"] * 9.81 / 2.0
    g = 4.57e-8 * (LOCOMOTIVE["wheel_diameter"] / 2.0) ** -0.149  # [m / N^(2/3)]
    k_n = 1.5 * p ** (1.0 / 3.0) / g  # dP / d delta of P = (delta / G)^(3/2)
    nu = STEEL["poisson_ratio"]
    return 2.0 * (1.0 - nu) / (2.0 - nu) * k_n, k_n


def locomotive_drive(
    *,
    cracks: Sequence[Any] = (),
    stiffness: Any = None,
    load_torque_nm: float = 3000.0 * 105 / 17,
    refine: int = 1,
    initial_angle: float = 0.0,
    bearing: Any = None,
    shaft_crack: Any = None,
    n_slices: int | None = None,
) -> Drivetrain:
    """Seed 003's drive (see the module docstring for every choice).

    Parameters
    ----------
    cracks : sequence of Crack
        Tooth-root cracks of the pair, across the whole face.
    stiffness : StiffnessOptions, optional
        The ``[stiffness]`` options of the slice TVMS.
    load_torque_nm : float
        Axle torque [N m] (the seed's driving torque times 105 / 17) at which ISO's low-load
        factor is evaluated.
    refine : int
        Each element cut into ``refine``.
    initial_angle : float
        Pinion angle at t = 0 [rad].
    bearing : Bearing, optional
        The nonlinear rolling bearing at the pinion shaft's motor-side bearing (the sensor's).
    shaft_crack : ShaftCrack, optional
        A breathing crack in the pinion shaft (its keys must state this shaft: D 120 mm, span
        400 mm, pinion at 200 mm).
    n_slices : int, optional
        Slices of the helical TVMS; default 50.

    Returns
    -------
    Drivetrain

    References
    ----------
    Seed 003 Table 1; see the module docstring.
    """
    if isinstance(refine, bool) or int(refine) != refine or refine < 1:
        raise ParameterError(f"refine must be an integer >= 1, got {refine!r}")
    r = int(refine)
    lay = LOCOMOTIVE
    pair = locomotive_pair()
    tp = pair.transverse()
    z1, z2 = pair.teeth
    n_p, n_a = lay["pinion_shaft_elements"] * r, lay["axle_elements"] * r
    o = n_p + 1  # the axle's first node
    housing = o + n_a + 1
    a = Assembly(housing + 1)
    spin_axle = -z1 / z2
    el_p = ShaftElement(0.5 / n_p, lay["pinion_shaft_diameter"])
    el_a = ShaftElement(1.5 / n_a, lay["axle_diameter"])
    for k in range(n_p):
        a.add_shaft(k, k + 1, el_p, spin=1.0)
    for k in range(n_a):
        a.add_shaft(o + k, o + k + 1, el_a, spin=spin_axle)
    pinion = lay["pinion_node"] * r
    gear = o + lay["gear_node"] * r
    g1, g2 = tp.gear(0), tp.gear(1)
    a.add_disc(pinion, RigidDisc.solid(2 * g1.rf, 0.174, lay["pinion_shaft_diameter"]))
    a.add_disc(gear, RigidDisc.solid(2 * g2.rf, pair.face_width, lay["axle_diameter"]),
               spin=spin_axle)  # fmt: skip
    wheel = RigidDisc.solid(lay["wheel_diameter"], lay["wheel_width"], lay["axle_diameter"])
    k_t, k_n = wheel_rail_stiffness()
    for w in lay["wheels"]:
        a.add_disc(o + w * r, wheel, spin=spin_axle)
        a.add_support(o + w * r, ["u_x"], k_t)
        a.add_support(o + w * r, ["u_y"], k_n)
    add_housing(a, housing, bearing)  # the patch at the motor-side pinion bearing
    k_b = lay["bearing_stiffness"]
    sensor_bearing = lay["pinion_bearings"][0] * r
    supports = []
    for node in [b * r for b in lay["pinion_bearings"]] + [o + b * r for b in lay["axle_bearings"]]:
        supports += [(node, "u_x"), (node, "u_y")]
        if node == sensor_bearing and bearing is not None:
            continue  # the rolling bearing: a nonlinear element
        a.add_support(
            node, ["u_x", "u_y"], k_b, to_node=housing if node == sensor_bearing else None
        )
    supports += [(o + w * r, d) for w in lay["wheels"] for d in ("u_x", "u_y")]
    supports += [(housing, "u_x"), (housing, "u_y")]
    d = lay["pinion_shaft_diameter"]
    k_coupling = el_p.shear_modulus * math.pi * d**4 / (32.0 * lay["coupling_length"])
    a.add_support(0, ["theta_z"], k_coupling)

    loa = 90.0 - math.degrees(tp.working_pressure_angle)
    element = GearMesh(
        base_radii=(g1.rb, g2.rb), line_of_action_deg=loa, drive_sense=1,
        base_helix_angle=pair.base_helix_angle, face_width=pair.face_width, hand=1,
    )  # fmt: skip
    table = helical_tvms_table(
        pair, stiffness, cracks, n_slices=n_slices or lay["n_slices"],
        tangential_load=load_torque_nm / g2.rp,
    )  # fmt: skip
    mesh = MeshSpec(
        "stage_1", pinion, gear, pair, element, table.total, 1.0, initial_angle,
        moments=(table.moment_1, table.moment_2),
    )  # fmt: skip
    cracked = ()
    if shaft_crack is not None:
        shaft = CrackableShaft(
            name="the locomotive's pinion shaft",
            nodes=tuple(range(n_p + 1)),
            z=tuple(k * 0.5 / n_p for k in range(n_p + 1)),
            elements=(el_p,) * n_p,
            first_bearing_z=0.1,
            span=0.4,
            gear_z=0.3,
            spin=1.0,
            phase=initial_angle,
            closed_direction=math.radians(loa),
        )
        cracked = (shaft.crack(shaft_crack),)
    return Drivetrain(
        assembly=a,
        meshes=(mesh,),
        input_node=0,
        output_node=o + lay["wheels"][0] * r,
        output_spin=spin_axle,
        support_dofs=supports,
        sensors={"housing_x": (housing, "u_x"), "housing_y": (housing, "u_y")},
        rayleigh=rayleigh_coefficients(0.02, 200.0, 10e3),
        mesh_damping_ratio=0.07,
        bearing=None if bearing is None else (sensor_bearing, housing, bearing),
        bearing_linear_stiffness=k_b,
        shaft_cracks=cracked,
        cutoff_factor=3.0,
    )
