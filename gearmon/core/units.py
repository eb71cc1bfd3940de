"""Unit conversions between the unit-suffixed names at the edges and SI inside.

Files and the CLI use ``module_mm``, ``speed_rpm``, ``torque_nm``, ``youngs_modulus_gpa`` ...;
every function inside gearmon takes SI floats: m, kg, s, N, Pa, rad, Hz.
"""

from __future__ import annotations

import math

__all__ = [
    "STANDARD_GRAVITY",
    "hz_to_rpm",
    "quantity_of",
    "rpm_to_hz",
    "rpm_to_rad_s",
]

MM = 1e-3  # [m] per mm
UM = 1e-6  # [m] per micrometre
GPA = 1e9  # [Pa] per GPa
DEG = math.pi / 180.0  # [rad] per degree
#: standard gravity [m/s^2] per g (CGPM 1901, ISO 80000-3)
STANDARD_GRAVITY = 9.80665

#: the unit suffixes of signal names (``pinion_housing_acceleration_m_s2``) and what they mean
_SUFFIXES = (
    ("_m_s2", "acceleration", "m/s2"),
    ("_g", "acceleration", "g"),
    ("_m_s", "velocity", "m/s"),
    ("_rad_s", "velocity", "rad/s"),
    ("_m", "displacement", "m"),
    ("_rad", "displacement", "rad"),
    ("_n", "force", "N"),
    ("_v", "voltage", "V"),
)


def quantity_of(name: str) -> tuple[str, str] | None:
    """``(quantity, unit)`` a signal's name says by its unit suffix, or ``None``.

    Examples
    --------
    >>> quantity_of("pinion_housing_acceleration_m_s2"), quantity_of("acc_g"), quantity_of("x")
    (('acceleration', 'm/s2'), ('acceleration', 'g'), None)
    >>> quantity_of("pinion_y_displacement_m")
    ('displacement', 'm')
    """
    for suffix, quantity, unit in _SUFFIXES:
        if name.endswith(suffix):
            return quantity, unit
    return None


def rpm_to_hz(speed_rpm: float) -> float:
    """Shaft speed [rev/min] to rotation frequency [Hz]."""
    return speed_rpm / 60.0


def rpm_to_rad_s(speed_rpm: float) -> float:
    """Shaft speed [rev/min] to angular velocity [rad/s]."""
    return speed_rpm * 2.0 * math.pi / 60.0


def hz_to_rpm(frequency_hz: float) -> float:
    """Rotation frequency [Hz] to shaft speed [rev/min]."""
    return frequency_hz * 60.0
