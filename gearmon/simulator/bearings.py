"""Rolling-element bearing: parameters, Hertzian contact model and the arrays its kernel reads.

Model (Sawalhi & Randall 2008, part I; seed 002 section 4.3)
-----------------------------------------------------------
The bearing connects the journal (inner race, on the shaft) to the housing (outer race). With the
journal displaced by u = (u_x, u_y) relative to the outer race, element j at cage angle phi_j is
compressed by

    delta_j = u_x cos(phi_j) + u_y sin(phi_j) - c / 2 - beta_j(t) H

where c is the **radial internal clearance** (ISO 5753: the total radial free play of one ring
relative to the other, Harris's diametral clearance P_d), so each element has c / 2 of free gap
with the rings centred (Harris & Kotzalas 2007 ch. 7: delta_psi = delta_r cos(psi) - P_d / 2, the
form the Stribeck check uses); H is the defect depth and beta_j in [0, 1] the fraction of it the
element has dropped into (see :mod:`gearmon.simulator.bearing_defects`). The contact acts only in
compression: Q_j = K delta_j^n for delta_j > 0, else 0, with n = 3/2 (balls) or 10/9 (rollers)
and K from the Hertz geometry (:mod:`gearmon.simulator.bearing_hertz`). The force of the
bearing on the journal and its tangent stiffness are

    f = -sum_j Q_j (cos phi_j, sin phi_j) - c_b v,
    K_t = -df/du = sum_j n K delta_j^(n-1) e_j e_j^T,   e_j = (cos phi_j, sin phi_j),

with a linear viscous damping c_b on the relative velocity v (x and y alike); the housing receives
-f.

Conventions
-----------
Angles are measured from +x towards +y. The shaft (inner race) turns in the +phi direction, the
cage follows at FTF times the shaft speed. With the load on the journal along -y (the default),
the journal moves to -y and the load zone is centred at 270 deg. The cage angle of element j is

    phi_j = 2 pi j / Z + phi_0 + FTF (1 - s) theta_shaft + jitter_j(pass)

with theta_shaft the shaft angle, s the mean slip (only when ``slip_percent`` is given) and a
zero-mean Gaussian jitter redrawn for every pass of the element (Sawalhi & Randall 2008: sigma
1-2 % of the element spacing); everything is a function of the shaft angle, so run-ups work.

References
----------
Sawalhi, N. & Randall, R. B. (2008). Simulating gear and bearing interactions in the presence of
faults. Part I. The combined gear bearing dynamic model and the simulation of localised bearing
faults. MSSP 22(8), 1924-1951. doi:10.1016/j.ymssp.2007.12.001. Part II. Simulation of the
vibrations produced by extended bearing faults. MSSP 22(8), 1952-1966.
doi:10.1016/j.ymssp.2007.12.002
Harris, T. A. & Kotzalas, M. N. (2007). Rolling Bearing Analysis, 5th ed. CRC Press.
Brewe, D. E. & Hamrock, B. J. (1977). J. Lubrication Technology 99(4), 485-487.
Randall, R. B. & Antoni, J. (2011). Rolling element bearing diagnostics - a tutorial. MSSP 25(2),
485-520. doi:10.1016/j.ymssp.2010.07.017
Stribeck, R. (1901). Kugellager fuer beliebige Belastungen. Z. VDI 45, 73-125.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, field, fields
from typing import Any

from gearmon.core.kinematics import BearingFrequencies, bearing_frequencies
from gearmon.core.units import DEG, GPA, MM, UM
from gearmon.errors import (
    GeometryError,
    ParameterError,
    check_choice,
    check_positive,
    check_range,
    nearest,
)
from gearmon.simulator.bearing_hertz import (
    line_contact_palmgren,
    point_contact_brewe_hamrock,
    race_curvatures,
    reduced_modulus,
    series_stiffness,
)

DEFECT_LOCATIONS = ("outer", "inner", "element")


@dataclass(frozen=True)
class BearingDefect:
    """A localised defect (spall) of a bearing, the ``[bearing.defect]`` table.

    Parameters
    ----------
    location : {"outer", "inner", "element"}
        Outer race (fixed in space), inner race (turns with the shaft) or rolling element
        (element 0 carries it; it meets the outer and the inner race once each per spin).
    width_mm : float
        Extent of the defect in the rolling direction [mm] (seed 002: the damage width).
    depth_um : float
        Depth of the defect [um]: the extra clearance when an element is fully in it.
    angle_deg : float
        Outer race: the defect's fixed position (270 = load-zone centre for a -y load).
        Inner race: the defect's angle at t = 0 (turns with the shaft). Element: the angle of the
        defect on the ball at t = 0, measured from the outward radial direction (0 = touching the
        outer race, 180 = touching the inner race) in the sense of the ball's spin.
    profile : {"geometric", "step"}
        Entry and exit shape. ``"geometric"`` (default): the element sinks into the defect as its
        curved surface bridges the edges, R - sqrt(R^2 - e^2) at a distance e inside the nearer
        edge (R the effective radius of element and race in the rolling direction), capped at
        the depth; it enters and leaves over a finite arc set by the element size against the
        width, as in Sawalhi & Randall (2008, part I). The drop profile itself is symmetric;
        entry and exit differ in the response through the dynamics. ``"step"``: the full depth
        over the whole width (seed 002 eq. 19's extra clearance), a jump at each edge.
    """

    location: str = "outer"
    width_mm: float = 1.0
    depth_um: float = 20.0
    angle_deg: float = 270.0
    profile: str = "geometric"

    def __post_init__(self) -> None:
        check_choice("bearing defect location", self.location, DEFECT_LOCATIONS)
        check_range("bearing defect width_mm", self.width_mm, 0.0, None, low_inclusive=False)
        check_range("bearing defect depth_um", self.depth_um, 0.0, None, low_inclusive=False)
        check_range("bearing defect angle_deg", self.angle_deg, -360.0, 360.0)
        check_choice("bearing defect profile", self.profile, ("geometric", "step"))


@dataclass(frozen=True)
class Bearing:
    """A rolling-element bearing supporting one gear, the ``[bearing]`` table.

    The default geometry is an SKF 6205 deep-groove ball bearing (9 balls of 7.94 mm on a
    39.04 mm pitch circle, the bearing of the CWRU data set).

    Parameters
    ----------
    gear : {"pinion", "gear"}
        The gear whose linear support the bearing replaces (x and y). Angles (defect positions,
        the cage) are measured from +x towards +y in the sense the shaft turns in the model,
        which is the same +phi sense for both shafts: on the gear's bearing (whose shaft really
        counter-rotates) a defect at ``angle_deg`` = a sits where a physical, mirrored frame
        has 180 - a. Fault frequencies and the y channels are unaffected.
    elements : int
        Number of rolling elements Z (>= 3).
    element_diameter_mm, pitch_diameter_mm : float
        Element diameter d and pitch diameter D [mm].
    contact_angle_deg : float
        Contact angle alpha [deg], 0 for deep-groove ball and cylindrical roller bearings. The
        radial model projects element deflections radially; alpha enters the kinematics and the
        curvatures.
    clearance_um : float
        Radial internal clearance c [um] (ISO 5753 total radial free play; c / 2 per side).
        Default 5 um (issue 4 example; ISO group CN for a 25 mm bore is 5-20 um).
    element_type : {"ball", "roller"}
        Hertz exponent 3/2 (point contact) or 10/9 (line contact).
    roller_length_mm : float or None
        Effective roller length [mm]; required for rollers, unused for balls.
    youngs_modulus_gpa, poisson_ratio : float
        Bearing steel (AISI 52100): 207.5 GPa and 0.3, the steel-on-steel values behind Harris &
        Kotzalas's (2007, vol. 1 ch. 6) closed-form deflection constant 2.79e-4 (also Hamrock &
        Dowson 1981).
    inner_groove_ratio, outer_groove_ratio : float
        Groove radius over element diameter f = r / d, 0.52 for both races (the usual deep-groove
        ball bearing value, Harris & Kotzalas 2007 vol. 1 ch. 2: 0.515-0.53).
    damping_ns_m : float or None
        Linear viscous bearing damping c_b [N s/m] in x and y. ``None``: Kraemer's rule
        c_b = 1e-5 s times the bearing's radial stiffness at its operating load (the range
        (0.25-2.5)e-5 s, Kraemer 1993 "Dynamics of Rotors and Foundations", used by Sopanen &
        Mikkola 2003, Proc. IMechE K 217, 201-211), resolved when the operating load is known.
    slip_percent : float or None
        Mean cage slip [%]: the cage turns at FTF (1 - slip / 100). ``None``: no mean slip.
    jitter_percent : float
        Standard deviation of the zero-mean random element-position jitter, redrawn for every
        pass, as % of the element spacing 2 pi / Z. Default 1 (Sawalhi & Randall 2008: 1-2 %).
    housing_frequency_hz : float
        Natural frequency of the housing (structural) mode the bearing excites [Hz]. Default 5000:
        a lightly damped resonance of a few kHz, as Sawalhi & Randall (2008) add to carry the
        bearing impulses to the transducer.
    housing_damping_ratio : float
        Damping ratio of the housing mode [-]. Default 0.05.
    housing_mass_kg : float
        Modal mass of the housing [kg]. Default 1.0 (order of magnitude of a pedestal's
        participating mass; not given by the seeds).
    defect : BearingDefect, mapping or None
        A localised defect; ``None`` for a healthy bearing. A mapping (the TOML sub-table) is
        turned into a :class:`BearingDefect`.

    Examples
    --------
    >>> b = Bearing(defect={"location": "outer", "width_mm": 1.0, "depth_um": 20.0})
    >>> b.defect.location, b.exponent
    ('outer', 1.5)
    >>> round(b.frequencies().bpfo, 4)
    3.5848
    """

    gear: str = "pinion"
    elements: int = 9
    element_diameter_mm: float = 7.94
    pitch_diameter_mm: float = 39.04
    contact_angle_deg: float = 0.0
    clearance_um: float = 5.0
    element_type: str = "ball"
    roller_length_mm: float | None = None
    youngs_modulus_gpa: float = 207.5
    poisson_ratio: float = 0.3
    inner_groove_ratio: float = 0.52
    outer_groove_ratio: float = 0.52
    damping_ns_m: float | None = None
    slip_percent: float | None = None
    jitter_percent: float = 1.0
    housing_frequency_hz: float = 5000.0
    housing_damping_ratio: float = 0.05
    housing_mass_kg: float = 1.0
    defect: Any = field(default=None)

    def __post_init__(self) -> None:
        check_choice("bearing gear", self.gear, ("pinion", "gear"))
        check_choice("bearing element_type", self.element_type, ("ball", "roller"))
        if isinstance(self.elements, bool) or int(self.elements) != self.elements:
            raise GeometryError(
                f"bearing elements must be an integer in [3, 100], got {self.elements}"
            )
        check_range("bearing elements", self.elements, 3, 100, error=GeometryError)
        object.__setattr__(self, "elements", int(self.elements))
        check_positive("bearing element_diameter_mm", self.element_diameter_mm, error=GeometryError)
        check_positive("bearing pitch_diameter_mm", self.pitch_diameter_mm, error=GeometryError)
        check_range(
            "bearing contact_angle_deg", self.contact_angle_deg, 0.0, 60.0, error=GeometryError
        )
        check_range("bearing clearance_um", self.clearance_um, 0.0, 1000.0)
        check_range("bearing youngs_modulus_gpa", self.youngs_modulus_gpa, 1.0, 1000.0)
        check_range("bearing poisson_ratio", self.poisson_ratio, 0.0, 0.5, high_inclusive=False)
        for name in ("inner_groove_ratio", "outer_groove_ratio"):
            check_range(f"bearing {name}", getattr(self, name), 0.5, 1.0, low_inclusive=False)
        if self.damping_ns_m is not None:
            check_range("bearing damping_ns_m", self.damping_ns_m, 0.0, None)
        if self.slip_percent is not None:
            check_range("bearing slip_percent", self.slip_percent, 0.0, 10.0)
        check_range("bearing jitter_percent", self.jitter_percent, 0.0, 10.0)
        check_range("bearing housing_frequency_hz", self.housing_frequency_hz, 100.0, 50e3)
        check_range(
            "bearing housing_damping_ratio",
            self.housing_damping_ratio,
            0.0,
            1.0,
            low_inclusive=False,
        )
        check_positive("bearing housing_mass_kg", self.housing_mass_kg)
        if self.element_type == "roller":
            if self.roller_length_mm is None:
                raise ParameterError(
                    "bearing roller_length_mm is required for element_type 'roller'"
                )
            check_positive("bearing roller_length_mm", self.roller_length_mm, error=GeometryError)
        if self.element_diameter_mm >= self.pitch_diameter_mm / 2:
            raise GeometryError(
                f"bearing element_diameter_mm must be < pitch_diameter_mm / 2 "
                f"({self.pitch_diameter_mm / 2:.6g}), got {self.element_diameter_mm:.6g}"
            )
        spacing = math.pi * self.pitch_diameter_mm / self.elements
        if self.element_diameter_mm >= spacing:
            raise GeometryError(
                f"bearing element_diameter_mm must be < pitch spacing pi D / Z "
                f"({spacing:.6g}) so {self.elements} elements fit, got {self.element_diameter_mm:.6g}"
            )
        if isinstance(self.defect, Mapping):
            valid = [f.name for f in fields(BearingDefect)]
            for key in self.defect:
                if key not in valid:
                    hint = nearest(str(key), valid)
                    extra = f" (did you mean {hint!r}?)" if hint else ""
                    raise ParameterError(
                        f"unknown key {key!r} in [bearing.defect]{extra}; valid keys: "
                        + ", ".join(valid)
                    )
            object.__setattr__(self, "defect", BearingDefect(**self.defect))
        elif self.defect is not None and not isinstance(self.defect, BearingDefect):
            raise ParameterError(
                f"bearing defect must be a [bearing.defect] table or None, got {self.defect!r}"
            )

    # --- derived quantities (SI) ---------------------------------------------------------
    @property
    def exponent(self) -> float:
        """Load-deflection exponent n: 3/2 for balls, 10/9 for rollers [-]."""
        return 1.5 if self.element_type == "ball" else 10.0 / 9.0

    @property
    def clearance(self) -> float:
        """Radial internal clearance c [m]."""
        return self.clearance_um * UM

    def frequencies(self) -> BearingFrequencies:
        """BPFO, BPFI, BSF, FTF per unit shaft frequency (shared core kinematics), no slip."""
        return bearing_frequencies(
            self.elements,
            self.element_diameter_mm * MM,
            self.pitch_diameter_mm * MM,
            self.contact_angle_deg * DEG,
        )

    def contact_stiffness(self) -> tuple[float, float, float]:
        """Load-deflection constants (K_inner, K_outer, K) [N/m^n] of one element.

        Balls: Hertz point contact, Brewe & Hamrock (1977) ellipse parameters; rollers:
        Palmgren's line contact. K = [(1/K_i)^(1/n) + (1/K_o)^(1/n)]^(-n).
        """
        n = self.exponent
        if self.element_type == "roller":
            k_line = line_contact_palmgren(float(self.roller_length_mm) * MM)
            return k_line, k_line, series_stiffness(k_line, k_line, n)
        d, big_d = self.element_diameter_mm * MM, self.pitch_diameter_mm * MM
        alpha = self.contact_angle_deg * DEG
        e_red = reduced_modulus(self.youngs_modulus_gpa * GPA, self.poisson_ratio)
        ks = []
        for race, f in (("inner", self.inner_groove_ratio), ("outer", self.outer_groove_ratio)):
            inv_rx, inv_ry = race_curvatures(d, big_d, f * d, race=race, contact_angle=alpha)
            ks.append(point_contact_brewe_hamrock(inv_rx, inv_ry, e_red).k_n)
        return ks[0], ks[1], series_stiffness(ks[0], ks[1], n)

    @property
    def housing_stiffness(self) -> float:
        """k_h = m_h (2 pi f_h)^2 [N/m] of the housing mode."""
        return self.housing_mass_kg * (2.0 * math.pi * self.housing_frequency_hz) ** 2

    @property
    def housing_damping(self) -> float:
        """c_h = 2 zeta_h m_h (2 pi f_h) [N s/m] of the housing mode."""
        w = 2.0 * math.pi * self.housing_frequency_hz
        return 2.0 * self.housing_damping_ratio * self.housing_mass_kg * w


def bearing_tuple(value: Any, *, where: str = "[[bearing]]") -> tuple[Bearing, ...]:
    """The bearings of a scenario's ``bearing`` section, the pinion's first.

    Parameters
    ----------
    value : Bearing, sequence of Bearing or None
        What the ``[bearing]`` table (one bearing) or the ``[[bearing]]`` array of tables (one or
        two) gives.
    where : str
        How to name the tables in messages.

    Returns
    -------
    tuple of Bearing
        Empty, one bearing, or the pinion's and the gear's.

    Raises
    ------
    ScenarioError
        Two bearings on the same gear, or more than two.

    Examples
    --------
    >>> [b.gear for b in bearing_tuple([Bearing(gear="gear"), Bearing(gear="pinion")])]
    ['pinion', 'gear']
    """
    from gearmon.errors import ScenarioError

    if value is None:
        return ()
    items = (value,) if isinstance(value, Bearing) else tuple(value)
    seen: dict[str, int] = {}
    for i, brg in enumerate(items):
        if not isinstance(brg, Bearing):
            raise ScenarioError(f"{where} #{i + 1} must be a bearing table, got {brg!r}")
        if brg.gear in seen:
            raise ScenarioError(
                f"{where} #{i + 1} gear must differ from {where} #{seen[brg.gear] + 1}'s "
                f"(one bearing per gear), got {brg.gear!r}"
            )
        seen[brg.gear] = i
    return tuple(sorted(items, key=lambda b: b.gear != "pinion"))


@dataclass(frozen=True)
class KernelArrays:
    """The float arrays the bearing kernels read (see :mod:`gearmon.simulator.bearing_kernel`).

    Attributes
    ----------
    params : ndarray, shape (N_PARAMS + 3 Z,)
        Scalar parameters at the ``P_*`` indices, then the per-element tables
        (:func:`gearmon.simulator.bearing_kernel.fill_tables`).
    jitter : ndarray, shape (n_pass, Z)
        Jitter angle [rad] of element j on pass k in row k + 1.
    damping : float
        The bearing damping c_b actually used [N s/m].
    radial_stiffness : float
        Tangent radial stiffness of the healthy bearing at the operating load [N/m] (the value
        Kraemer's damping rule uses; also a linear stand-in for mode estimates).
    """

    params: Any
    jitter: Any
    damping: float
    radial_stiffness: float


def kernel_arrays(
    bearing: Bearing,
    *,
    shaft_angle_end: float,
    radial_load: float,
    load_angle_deg: float = 270.0,
    rng: Any = None,
) -> KernelArrays:
    """Build the kernel's parameter vector and draw the per-pass jitter.

    Parameters
    ----------
    bearing : Bearing
        The bearing.
    shaft_angle_end : float
        Largest shaft angle [rad] the simulation will reach (Omega t_end for a constant speed);
        sets the number of jitter rows.
    radial_load : float
        Static radial load the bearing carries [N] (>= 0), for the default damping.
    load_angle_deg : float
        Direction of the load on the journal [deg]; 270 = -y. It is the reference of the jitter
        passes when there is no race defect (the load-zone centre).
    rng : numpy.random.Generator, int or None
        Seed or generator for the jitter.

    Returns
    -------
    KernelArrays

    References
    ----------
    Sawalhi & Randall (2008), part I (random jitter of the element positions, 1-2 % of the
    spacing); Kraemer (1993) for the damping rule.
    """
    import numpy as np

    from gearmon.simulator import bearing_kernel as bk
    from gearmon.simulator.bearing_static import static_equilibrium

    check_range("shaft_angle_end [rad]", shaft_angle_end, 0.0, None)
    check_range("bearing radial_load [N]", radial_load, 0.0, None)
    gen = np.random.default_rng(rng)
    z = bearing.elements
    d, big_d = bearing.element_diameter_mm * MM, bearing.pitch_diameter_mm * MM
    freqs = bearing.frequencies()
    slip = 0.0 if bearing.slip_percent is None else bearing.slip_percent / 100.0
    p = np.zeros(bk.N_PARAMS)
    p[bk.P_Z] = z
    p[bk.P_K] = bearing.contact_stiffness()[2]
    p[bk.P_N] = bearing.exponent
    p[bk.P_GAP] = bearing.clearance / 2.0
    p[bk.P_CAGE] = freqs.ftf * (1.0 - slip)
    p[bk.P_PHI0] = 0.0
    p[bk.P_REF0] = load_angle_deg * DEG
    p[bk.P_REF_RATE] = 0.0
    r_out, r_in = (big_d + d) / 2.0, (big_d - d) / 2.0
    p[bk.P_REFF_OUT] = 1.0 / (2.0 / d - 1.0 / r_out)
    p[bk.P_REFF_IN] = 1.0 / (2.0 / d + 1.0 / r_in)
    defect = bearing.defect
    if defect is not None:
        p[bk.P_DEFECT] = {"outer": bk.DEFECT_OUTER, "inner": bk.DEFECT_INNER}.get(
            defect.location, bk.DEFECT_ELEMENT
        )
        p[bk.P_DEF0] = defect.angle_deg * DEG
        p[bk.P_DEPTH] = defect.depth_um * UM
        p[bk.P_HALF_WIDTH] = defect.width_mm * MM / 2.0
        if defect.profile == "step":
            p[bk.P_REFF_OUT] = p[bk.P_REFF_IN] = 0.0
        if defect.location == "outer":
            p[bk.P_ARC_RADIUS], p[bk.P_DEF_RATE] = r_out, 0.0
            p[bk.P_REF0] = p[bk.P_DEF0]
        elif defect.location == "inner":
            p[bk.P_ARC_RADIUS], p[bk.P_DEF_RATE] = r_in, 1.0
            p[bk.P_REF0], p[bk.P_REF_RATE] = p[bk.P_DEF0], 1.0
        else:
            p[bk.P_ARC_RADIUS], p[bk.P_DEF_RATE] = d / 2.0, freqs.bsf * (1.0 - slip)
    rate_rel = abs(p[bk.P_CAGE] - p[bk.P_REF_RATE])
    n_pass = math.ceil(rate_rel * shaft_angle_end / (2.0 * math.pi)) + 4
    sigma = bearing.jitter_percent / 100.0 * 2.0 * math.pi / z
    jitter = gen.normal(0.0, 1.0, size=(n_pass, z)) * sigma
    p = bk.fill_tables(p)
    # radial stiffness of the healthy bearing at the operating load (no jitter, no defect)
    healthy = p.copy()
    healthy[bk.P_DEFECT] = bk.DEFECT_NONE
    eq = static_equilibrium(
        healthy, max(radial_load, 1.0), load_angle_deg=load_angle_deg, shaft_angle=0.0
    )
    k_r = float(eq.stiffness_along_load)
    damping = 1e-5 * k_r if bearing.damping_ns_m is None else float(bearing.damping_ns_m)
    p[bk.P_DAMP] = damping
    return KernelArrays(params=p, jitter=jitter, damping=damping, radial_stiffness=k_r)
