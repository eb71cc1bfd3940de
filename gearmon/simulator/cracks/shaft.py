"""A breathing transverse crack in the pinion shaft: lateral stiffness varying with the shaft angle.

The pinion sits on a simply supported shaft (span L, pinion at distance a from the first bearing).
The uncracked lateral stiffness at the pinion is the beam value ``3 E I L / (a^2 (L - a)^2)``
(``48 E I / L^3`` at mid-span). A straight-fronted crack of depth ``d`` at ``x_c`` adds a local
rotational compliance ``c`` in bending; by Castigliano the extra flexibility at the pinion is
``c (M(x_c) / P)^2``, M/P the lever of the bending moment at the crack per unit load at the pinion.
The compliances ``c_xi`` (bending that opens the crack: moment about the axis parallel to the crack
front) and ``c_eta`` (about the perpendicular axis) follow Dimarogonas & Papadopoulos (1983): the
crack is cut into strips along its front, each an edge crack in a strip of height
``h = 2 sqrt(R^2 - z^2)`` with Tada's stress-intensity factors, and the strain energy release
integrated over the crack area.

Breathing: the stiffness in each principal direction of the crack varies between the open (cracked)
and the closed (uncracked) value as ``K(phi) = K_o + (K_c - K_o) f(phi)`` with
``f = cos^2(phi / 2)`` (Mayes & Davies 1984: open once per revolution, phi = 0 closed) or seed 003's
``f = cos^2(phi)`` (closed twice per revolution). The principal stiffnesses are rotated with the
shaft into the fixed x, y frame, so ``k_xy != 0`` couples the two directions. The Mayes-Davies crack
puts sidebands at ``f_m +- n f_r`` for every n >= 1; the cos^2 one, whose stiffness repeats every
half revolution, only at even n (``f_m +- 2 f_r, +- 4 f_r ...``), up to the weak odd ones the
interaction with the rotating anisotropy creates.

Where the shaft sits in the support: the crack's flexibility is that of the shaft between the
gear and its bearings, so the shaft is in series with the bearings (Mayes & Davies 1984 put the
cracked rotor's stiffness between the rotor stations and the bearing stations; Dimarogonas 1996).
On linear bearings the two springs condense into one support stiffness,
:func:`support_increment`. A nonlinear rolling bearing cannot be condensed that way: the shaft is
then a spring between the pinion and a journal (the shaft at its bearings, :func:`journal_mass`)
that the bearing carries, as the shaft stations at the bearings in Sawalhi & Randall's
gear-bearing model (2008); the breathing increment ``K(phi) - K_c`` acts between pinion and
journal (:func:`gearmon.simulator.dynamics.supports.with_journal`). A stiffness in parallel with the
bearing would be a second load path to ground that the shaft does not provide.

References
----------
Dimarogonas, A. D. & Papadopoulos, C. A. (1983). Vibration of cracked shafts in bending. J. Sound
Vib. 91(4), 583-593. doi:10.1016/0022-460X(83)90834-9
Papadopoulos, C. A. (2008). The strain energy release approach for modeling cracks in rotors: a
state of the art review. Mech. Syst. Signal Process. 22(4), 763-789. doi:10.1016/j.ymssp.2007.11.009
Mayes, I. W. & Davies, W. G. R. (1984). Analysis of the response of a multi-rotor-bearing system
containing a transverse crack in a rotor. J. Vib. Acoust. Stress Reliab. Des. 106(1), 139-145.
doi:10.1115/1.3269142
Tada, H., Paris, P. C. & Irwin, G. R. (2000). The Stress Analysis of Cracks Handbook, 3rd ed.,
ASME, p. 52-53 (edge-cracked strip in tension and bending).
Dimarogonas, A. D. (1996). Vibration of cracked structures: a state of the art review. Eng.
Fract. Mech. 55(5), 831-857. doi:10.1016/0013-7944(94)00175-8
Sawalhi, N. & Randall, R. B. (2008). Simulating gear and bearing interactions in the presence of
faults, part I. Mech. Syst. Signal Process. 22(8), 1924-1951. doi:10.1016/j.ymssp.2007.12.001
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass

import numpy as np

from gearmon.errors import ScenarioError, check_range
from gearmon.simulator.sections import check_keys, key, register

__all__ = [
    "BREATHING_LAWS",
    "ShaftCrack",
    "ShaftStiffness",
    "closed_fraction",
    "crack_compliance",
    "journal_mass",
    "principal_to_fixed",
    "shaft_stiffness",
    "support_increment",
]


#: the breathing laws: ``mayes_davies`` cos^2(phi / 2), ``cos2`` (seed 003) cos^2(phi)
BREATHING_LAWS = ("mayes_davies", "cos2")


def closed_fraction(law: str, phi: np.ndarray) -> np.ndarray:
    """Closed fraction f(phi) in [0, 1] of a breathing crack at crack angle ``phi`` [rad] (0:
    closed): ``cos^2(phi / 2)`` (Mayes & Davies 1984, open once per revolution) or seed 003's
    ``cos^2(phi)`` (twice)."""
    phi = np.asarray(phi, dtype=float)
    if law == "cos2":
        return np.cos(phi) ** 2
    return np.cos(0.5 * phi) ** 2


def principal_to_fixed(k_xi: np.ndarray, k_eta: np.ndarray, psi: np.ndarray) -> np.ndarray:
    """(xx, xy, yy) [shape (..., 3)] of the 2 x 2 symmetric matrix with ``k_xi`` along the
    direction ``psi`` [rad from x] and ``k_eta`` across it."""
    c, s = np.cos(psi), np.sin(psi)
    return np.stack([k_xi * c * c + k_eta * s * s, (k_xi - k_eta) * c * s,
                     k_xi * s * s + k_eta * c * c], axis=-1)  # fmt: skip


@register("shaft_crack")
@dataclass(frozen=True)
class ShaftCrack:
    """``[shaft_crack]``: a breathing transverse crack in the pinion shaft.

    Parameters
    ----------
    shaft_diameter_mm, span_mm : float
        Diameter and bearing span of the simply supported pinion shaft [mm].
    depth_ratio : float
        Crack depth over the shaft diameter, a / D in [0, 0.5]: up to the shaft centre, where the
        strip model of Dimarogonas & Papadopoulos (1983) holds (beyond it edge strips are cut
        through).
    gear_position_mm, crack_position_mm : float, optional
        Pinion and crack positions from the first bearing [mm]; default mid-span (both).
    breathing : str
        ``mayes_davies`` (K_o + dK cos^2(phi/2): opens once per revolution) or ``cos2`` (seed 003's
        K_o + dK cos^2 phi: twice per revolution).
    crack_angle_deg : float
        Angle of the crack normal at t = 0 from the fully closed position [deg].
    """

    shaft_diameter_mm: float = key(
        unit="mm", low=0.0, low_inclusive=False, doc="diameter D of the pinion shaft"
    )
    span_mm: float = key(
        unit="mm", low=0.0, low_inclusive=False, doc="bearing span L of the simply supported shaft"
    )
    depth_ratio: float = key(
        unit="-",
        low=0.0,
        high=0.5,
        doc="crack depth a / D, up to the shaft centre (the strip model's range)",
        source="Dimarogonas & Papadopoulos (1983)",
    )
    gear_position_mm: float | None = key(
        None,
        unit="mm",
        bounds="(0, span_mm)",
        doc="pinion position from the first bearing; default mid-span",
    )
    crack_position_mm: float | None = key(
        None,
        unit="mm",
        bounds="(0, span_mm)",
        doc="crack position from the first bearing; default the pinion's",
    )
    breathing: str = key(
        "mayes_davies",
        unit="",
        kind="str",
        choices=BREATHING_LAWS,
        doc="mayes_davies opens once per revolution, cos2 (seed 003) twice",
        source="Mayes & Davies (1984)",
    )
    crack_angle_deg: float = key(
        0.0, unit="deg", doc="angle of the crack normal at t = 0 from the closed position"
    )

    def __post_init__(self) -> None:
        check_keys(self)
        for name in ("gear_position_mm", "crack_position_mm"):
            val = getattr(self, name)
            if val is not None:
                check_range(
                    f"shaft_crack {name}", val, 0.0, self.span_mm, low_inclusive=False,
                    high_inclusive=False, error=ScenarioError,
                )  # fmt: skip


@functools.lru_cache(maxsize=8)
def _gauss_legendre(n: int) -> tuple[np.ndarray, np.ndarray]:
    """Gauss-Legendre nodes and weights on [-1, 1] (an eigenvalue problem: cached per n)."""
    x, w = np.polynomial.legendre.leggauss(n)
    x.setflags(write=False)
    w.setflags(write=False)
    return x, w


def _f_bending(s: np.ndarray) -> np.ndarray:
    """Tada's geometry factor of an edge-cracked strip in bending, crack depth ratio s."""
    lam = np.pi * s / 2.0
    return np.sqrt(np.tan(lam) / lam) * (0.923 + 0.199 * (1.0 - np.sin(lam)) ** 4) / np.cos(lam)


def _f_tension(s: np.ndarray) -> np.ndarray:
    """Tada's geometry factor of an edge-cracked strip in tension, crack depth ratio s."""
    lam = np.pi * s / 2.0
    return (
        np.sqrt(np.tan(lam) / lam)
        * (0.752 + 2.02 * s + 0.37 * (1.0 - np.sin(lam)) ** 3)
        / np.cos(lam)
    )


def crack_compliance(
    diameter: float, depth: float, youngs_modulus: float, poisson_ratio: float, *, n: int = 200
) -> tuple[float, float]:
    """Local bending compliances ``(c_xi, c_eta)`` [rad/(N m)] of a straight crack in a round shaft.

    Parameters
    ----------
    diameter : float
        Shaft diameter D [m].
    depth : float
        Crack depth d [m], ``0 <= d < D``.
    youngs_modulus : float
        E [Pa].
    poisson_ratio : float
        nu [-].
    n : int
        Gauss-Legendre points in each direction.

    Returns
    -------
    (float, float)
        Compliance under the moment that opens the crack (about the axis parallel to its front)
        and under the perpendicular moment.

    Notes
    -----
    With R = D/2, the crack front at distance R - d from the centre, half-width
    ``b = sqrt(R^2 - (R - d)^2)``, a strip at z has height ``h = 2 sqrt(R^2 - z^2)`` and local crack
    depth ``alpha = sqrt(R^2 - z^2) - (R - d)``. With ``K = sigma sqrt(pi a) F(a / h)``,
    ``sigma_xi = 4 M sqrt(R^2 - z^2) / (pi R^4)`` (bending of the strip) and
    ``sigma_eta = 4 M z / (pi R^4)`` (tension of the strip),
    ``c = 2 (1 - nu^2) / E * integral K^2 / M^2 da dz`` (Dimarogonas & Papadopoulos 1983).

    References
    ----------
    Dimarogonas & Papadopoulos (1983); Papadopoulos (2008); Tada, Paris & Irwin (2000).

    Examples
    --------
    >>> crack_compliance(0.02, 0.0, 206e9, 0.3)
    (0.0, 0.0)
    >>> cx, ce = crack_compliance(0.02, 0.01, 206e9, 0.3)
    >>> cx > ce > 0
    True
    """
    r = diameter / 2.0
    if depth <= 0.0:
        return 0.0, 0.0
    e_prime = youngs_modulus / (1.0 - poisson_ratio**2)
    b = math.sqrt(r * r - (r - depth) ** 2)
    xg, wg = _gauss_legendre(n)
    z = b * xg  # strip positions
    wz = b * wg
    half = np.sqrt(r * r - z * z)
    a_max = half - (r - depth)
    h = 2.0 * half
    u = 0.5 * (xg + 1.0)  # crack depth within the strip, 0..a_max
    a = a_max[:, None] * u[None, :]
    wa = 0.5 * a_max[:, None] * wg[None, :]
    s = np.clip(a / h[:, None], 1e-12, 0.999)
    k_xi = 4.0 * half[:, None] / (math.pi * r**4) * np.sqrt(math.pi * a) * _f_bending(s)
    k_eta = 4.0 * np.abs(z)[:, None] / (math.pi * r**4) * np.sqrt(math.pi * a) * _f_tension(s)
    c_xi = 2.0 / e_prime * float(np.sum(wz[:, None] * wa * k_xi**2))
    c_eta = 2.0 / e_prime * float(np.sum(wz[:, None] * wa * k_eta**2))
    return c_xi, c_eta


@dataclass(frozen=True)
class ShaftStiffness:
    """Lateral stiffnesses [N/m] of the pinion shaft at the pinion.

    Attributes
    ----------
    closed : float
        Uncracked (closed crack) stiffness, isotropic.
    open_xi, open_eta : float
        Stiffness of the open crack in its two principal directions.
    breathing : str
        ``mayes_davies`` or ``cos2``.
    angle0 : float
        Crack angle at t = 0 from the closed position [rad].
    """

    closed: float
    open_xi: float
    open_eta: float
    breathing: str
    angle0: float

    def breathing_function(self, phi: np.ndarray) -> np.ndarray:
        """Closed fraction f(phi) in [0, 1] (:func:`closed_fraction` of its law)."""
        return closed_fraction(self.breathing, phi)

    def matrix(self, theta: np.ndarray) -> np.ndarray:
        """Shaft stiffness (kxx, kxy, kyy) [N/m] at pinion angles ``theta`` [rad], shape (..., 3).

        The crack normal points along ``theta + angle0 + pi/2`` in the fixed frame: at phi = 0 it
        faces +y, the compressed side under the mesh force that pushes the pinion towards -y, so the
        crack is closed; half a revolution later it is on the tension side, open.
        """
        theta = np.asarray(theta, dtype=float)
        phi = theta + self.angle0
        f = self.breathing_function(phi)
        k_xi = self.open_xi + (self.closed - self.open_xi) * f
        k_eta = self.open_eta + (self.closed - self.open_eta) * f
        return principal_to_fixed(k_xi, k_eta, phi + 0.5 * math.pi)  # along the crack normal


def shaft_stiffness(
    section: ShaftCrack, youngs_modulus: float, poisson_ratio: float
) -> ShaftStiffness:
    """Closed and open stiffnesses of the pinion shaft described by ``section``.

    Parameters
    ----------
    section : ShaftCrack
        The [shaft_crack] table.
    youngs_modulus : float
        E [Pa] of the shaft.
    poisson_ratio : float
        nu [-].

    Returns
    -------
    ShaftStiffness

    References
    ----------
    Gere, J. M. & Goodno, B. J. (2012). Mechanics of Materials, 8th ed., Appendix G (simply
    supported beam, point load); Dimarogonas & Papadopoulos (1983) for the crack.

    Examples
    --------
    >>> s = shaft_stiffness(ShaftCrack(shaft_diameter_mm=20, span_mm=100, depth_ratio=0.0), 206e9, 0.3)
    >>> round(s.closed / 1e6, 2)  # 48 E I / L^3 with I = pi D^4 / 64
    77.66
    """
    d = section.shaft_diameter_mm * 1e-3
    span = section.span_mm * 1e-3
    a = section.gear_position_mm if section.gear_position_mm is not None else section.span_mm / 2
    a *= 1e-3
    xc = section.crack_position_mm * 1e-3 if section.crack_position_mm is not None else a
    inertia = math.pi * d**4 / 64.0
    bb = span - a
    k_closed = 3.0 * youngs_modulus * inertia * span / (a * a * bb * bb)
    lever = bb * xc / span if xc <= a else a * (span - xc) / span  # M(x_c) per unit load at a
    c_xi, c_eta = crack_compliance(d, section.depth_ratio * d, youngs_modulus, poisson_ratio)
    k_xi = 1.0 / (1.0 / k_closed + c_xi * lever**2)
    k_eta = 1.0 / (1.0 / k_closed + c_eta * lever**2)
    return ShaftStiffness(
        closed=k_closed,
        open_xi=k_xi,
        open_eta=k_eta,
        breathing=section.breathing,
        angle0=math.radians(section.crack_angle_deg),
    )


def support_increment(
    shaft: ShaftStiffness, bearing_stiffness: float, theta: np.ndarray
) -> tuple[float, np.ndarray]:
    """Pinion support stiffness: bearings in series with the (breathing) shaft.

    Returns ``(k_base, dk)``: the isotropic stiffness of bearings and uncracked shaft in series
    [N/m], and the increments (kxx, kxy, kyy) [N/m] of the cracked support over it at ``theta``.
    """
    k_base = 1.0 / (1.0 / shaft.closed + 1.0 / bearing_stiffness)
    ks = shaft.matrix(theta)
    kxx, kxy, kyy = ks[..., 0], ks[..., 1], ks[..., 2]
    # series combination (Ks^-1 + Kb^-1 I)^-1 of 2 x 2 symmetric matrices
    det = kxx * kyy - kxy**2
    sxx, sxy, syy = (
        kyy / det + 1.0 / bearing_stiffness,
        -kxy / det,
        kxx / det + 1.0 / bearing_stiffness,
    )
    dets = sxx * syy - sxy**2
    txx, txy, tyy = syy / dets, -sxy / dets, sxx / dets
    return k_base, np.stack([txx - k_base, txy, tyy - k_base], axis=-1)


#: Rayleigh's effective mass of a simply supported beam under a central load is 17/35 of the
#: beam's mass; the lumped journal carries the rest
JOURNAL_MASS_FRACTION = 18.0 / 35.0


def journal_mass(section: ShaftCrack, density: float) -> float:
    """Mass [kg] lumped at the journal when the shaft sits between the pinion and a bearing.

    With a nonlinear rolling bearing the shaft is a spring between the pinion hub and a journal
    (the shaft at its bearings) that the bearing carries. The shaft's mass
    ``rho pi D^2 / 4 L`` is split as in Rayleigh's lumping of a simply supported beam with a
    central load: 17/35 moves with the load point, the remaining 18/35 is given to the journal.
    The pinion keeps the disc mass of the linear-support model (which leaves the shaft's mass
    out altogether), so the 17/35 share is left out there too.

    Parameters
    ----------
    section : ShaftCrack
        The [shaft_crack] table (shaft diameter and span).
    density : float
        Shaft density [kg/m^3].

    Returns
    -------
    float

    References
    ----------
    Rao, S. S. (2011). Mechanical Vibrations, 5th ed., Pearson, sec. 2.8 (Rayleigh's effective
    mass of a beam, 17/35 m at mid-span).

    Examples
    --------
    >>> sec = ShaftCrack(shaft_diameter_mm=20, span_mm=100, depth_ratio=0.0)
    >>> round(journal_mass(sec, 7850.0), 4)
    0.1268
    """
    d = section.shaft_diameter_mm * 1e-3
    span = section.span_mm * 1e-3
    return JOURNAL_MASS_FRACTION * density * math.pi * d * d / 4.0 * span
