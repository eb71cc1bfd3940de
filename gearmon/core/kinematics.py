"""Gear and rolling-bearing kinematic frequencies, shared by the simulator and the diagnostics.

All frequencies in Hz. Shaft speeds are rotation frequencies in Hz (use
:func:`gearmon.core.units.rpm_to_hz` at the edge).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from gearmon.errors import GeometryError, check_positive

__all__ = [
    "BEARING_GEOMETRY",
    "WHEELS",
    "BearingFrequencies",
    "bearing_frequencies",
    "check_bearing_geometry",
    "gear_frequencies",
    "hunting_period_revolutions",
]

#: What a rolling bearing's kinematics need, as the scenario's ``[bearing]`` keys name it (the
#: geometry a dataset's manifest records and a bearing-defect model keeps)
BEARING_GEOMETRY = ("elements", "element_diameter_mm", "pitch_diameter_mm", "contact_angle_deg")

#: The two wheels of a spur pair, in the order of every (pinion, gear) pair of values: the pinion
#: on the input shaft, the gear on the output shaft.
WHEELS: tuple[str, str] = ("pinion", "gear")


def gear_frequencies(input_shaft_hz: float, teeth: tuple[int, int]) -> dict[str, float]:
    """Shaft, mesh and hunting-tooth frequencies of a spur pair.

    Parameters
    ----------
    input_shaft_hz : float
        Rotation frequency of the input (pinion) shaft [Hz].
    teeth : tuple of int
        ``(z1, z2)``: teeth of the pinion (driving) and of the gear (driven).

    Returns
    -------
    dict
        ``pinion_shaft_hz``, ``gear_shaft_hz``, ``mesh_hz`` = z1 f1, and ``hunting_hz`` =
        f1 gcd(z1, z2) / z2, the rate at which the same pair of teeth meets again.

    Examples
    --------
    >>> f = gear_frequencies(25.0, (36, 90))
    >>> f["mesh_hz"], f["gear_shaft_hz"], f["hunting_hz"]
    (900.0, 10.0, 5.0)
    """
    f1 = check_positive("input shaft frequency [Hz]", input_shaft_hz)
    z1, z2 = (int(z) for z in teeth)
    if z1 < 1 or z2 < 1:
        raise GeometryError(f"teeth must be positive integers, got {teeth}")
    return {
        "pinion_shaft_hz": f1,
        "gear_shaft_hz": f1 * z1 / z2,
        "mesh_hz": f1 * z1,
        "hunting_hz": f1 * math.gcd(z1, z2) / z2,
    }


def hunting_period_revolutions(teeth: tuple[int, int]) -> int:
    """Pinion revolutions after which the same pinion and gear teeth meet again: z2 / gcd(z1, z2)."""
    z1, z2 = (int(z) for z in teeth)
    return z2 // math.gcd(z1, z2)


@dataclass(frozen=True)
class BearingFrequencies:
    """Kinematic fault frequencies of a rolling bearing, as multiples of the shaft speed.

    Attributes
    ----------
    bpfo, bpfi, bsf, ftf : float
        Ball-pass frequency of the outer race, of the inner race, ball-spin frequency and
        fundamental train (cage) frequency, each per unit shaft frequency [-].
    """

    bpfo: float
    bpfi: float
    bsf: float
    ftf: float

    def at(self, shaft_hz: float) -> dict[str, float]:
        """The four frequencies [Hz] at a shaft rotation frequency ``shaft_hz`` [Hz]."""
        return {
            "bpfo_hz": self.bpfo * shaft_hz,
            "bpfi_hz": self.bpfi * shaft_hz,
            "bsf_hz": self.bsf * shaft_hz,
            "ftf_hz": self.ftf * shaft_hz,
        }


def check_bearing_geometry(
    elements: int, element_diameter: float, pitch_diameter: float, contact_angle: float = 0.0
) -> None:
    """Raise :class:`~gearmon.errors.GeometryError` unless the elements fit on the pitch circle.

    ``elements`` an integer in [3, 100]; diameters > 0 [m]; the contact angle in [0, 90) deg
    [rad]; and Z elements of diameter d fit on the pitch circle of diameter D without overlap
    only if the chord between neighbouring centres exceeds d: ``d < D sin(pi / Z)``. Messages
    give lengths in mm and angles in degrees, the units of the scenario keys and the flags.

    Examples
    --------
    >>> check_bearing_geometry(9, 7.94e-3, 39.04e-3)
    >>> check_bearing_geometry(90, 7.94e-3, 39.04e-3)
    Traceback (most recent call last):
    ...
    gearmon.errors.GeometryError: bearing element diameter must be below pitch diameter x sin(pi / elements) = 1.36248 mm so 90 elements fit on the 39.04 mm pitch circle, got 7.94 mm
    """
    if isinstance(elements, bool) or int(elements) != elements or not 3 <= elements <= 100:
        raise GeometryError(f"bearing elements must be an integer in [3, 100], got {elements}")
    for name, value in (("element diameter", element_diameter), ("pitch diameter", pitch_diameter)):
        if not (math.isfinite(value) and value > 0.0):
            raise GeometryError(f"bearing {name} must be > 0 mm, got {value * 1e3:.6g} mm")
    if not (math.isfinite(contact_angle) and 0.0 <= contact_angle < math.pi / 2):
        raise GeometryError(
            f"bearing contact angle must be in [0, 90) deg, got {math.degrees(contact_angle):.6g} deg"
        )
    limit = pitch_diameter * math.sin(math.pi / int(elements))
    if not element_diameter < limit:
        raise GeometryError(
            f"bearing element diameter must be below pitch diameter x sin(pi / elements) = "
            f"{limit * 1e3:.6g} mm so {int(elements)} elements fit on the "
            f"{pitch_diameter * 1e3:.6g} mm pitch circle, got {element_diameter * 1e3:.6g} mm"
        )


def bearing_frequencies(
    elements: int,
    element_diameter: float,
    pitch_diameter: float,
    contact_angle: float = 0.0,
) -> BearingFrequencies:
    """Kinematic bearing frequencies for a rotating inner race and a stationary outer race.

    With r = (d / D) cos(alpha): FTF = (1 - r) / 2, BPFO = n (1 - r) / 2, BPFI = n (1 + r) / 2,
    BSF = D / (2 d) (1 - r^2), each a multiple of the shaft frequency (no slip).

    Parameters
    ----------
    elements : int
        Number of rolling elements n.
    element_diameter : float
        Rolling-element diameter d [m].
    pitch_diameter : float
        Pitch diameter D [m].
    contact_angle : float
        Contact angle alpha [rad], 0 for a deep-groove ball or cylindrical roller bearing.

    References
    ----------
    Harris, T. A. & Kotzalas, M. N. (2007). Rolling Bearing Analysis, 5th ed., ch. 8.
    Randall, R. B. & Antoni, J. (2011). Rolling element bearing diagnostics - a tutorial.
    MSSP 25(2), 485-520, eqs. (1)-(4). doi:10.1016/j.ymssp.2010.07.017

    Examples
    --------
    SKF 6205 (9 balls, d 7.94 mm, D 39.04 mm):

    >>> f = bearing_frequencies(9, 7.94e-3, 39.04e-3)
    >>> round(f.bpfo, 4), round(f.bpfi, 4), round(f.ftf, 4), round(f.bsf, 3)
    (3.5848, 5.4152, 0.3983, 2.357)
    """
    check_bearing_geometry(elements, element_diameter, pitch_diameter, contact_angle)
    d, big_d, alpha = float(element_diameter), float(pitch_diameter), float(contact_angle)
    r = d / big_d * math.cos(alpha)
    n = int(elements)
    return BearingFrequencies(
        bpfo=n * (1.0 - r) / 2.0,
        bpfi=n * (1.0 + r) / 2.0,
        bsf=big_d / (2.0 * d) * (1.0 - r * r),
        ftf=(1.0 - r) / 2.0,
    )
