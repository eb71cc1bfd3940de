"""Rolling-element bearing: the ``[bearing]`` table, its geometry and Hertzian contact constants.

Model (Sawalhi & Randall 2008, part I; seed 002 section 4.3)
------------------------------------------------------------
The bearing connects the journal (inner race, on the shaft) to the housing (outer race). With the
journal displaced by u = (u_x, u_y) relative to the outer race, element j at cage angle phi_j is
compressed by

    delta_j = u_x cos(phi_j) + u_y sin(phi_j) - c / 2 - beta_j(t) H

where c is the **radial internal clearance** (ISO 5753: the total radial free play of one ring
relative to the other, Harris's diametral clearance P_d), so each element has c / 2 of free gap
with the rings centred (Harris & Kotzalas 2007 ch. 7: delta_psi = delta_r cos(psi) - P_d / 2, the
form the Stribeck check uses); H is the defect depth and beta_j in [0, 1] the fraction of it the
element has dropped into (:func:`gearmon.simulator.bearings.kernel.edge_drop`). The contact acts only in
compression: Q_j = K delta_j^n for delta_j > 0, else 0, with n = 3/2 (balls) or 10/9 (rollers)
and K from the Hertz geometry (:mod:`gearmon.simulator.bearings.hertz`). The force of the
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
from dataclasses import dataclass, fields
from typing import Any

from gearmon.core.kinematics import (
    BEARING_GEOMETRY,
    WHEELS,
    BearingFrequencies,
    bearing_frequencies,
    check_bearing_geometry,
)
from gearmon.core.units import DEG, GPA, MM, UM
from gearmon.errors import ParameterError, ScenarioError, nearest
from gearmon.simulator.bearings.hertz import (
    line_contact_palmgren,
    point_contact_brewe_hamrock,
    race_curvatures,
    reduced_modulus,
    series_stiffness,
)
from gearmon.simulator.sections import check_keys, key, register

__all__ = ["DEFECT_LOCATIONS", "Bearing", "BearingDefect", "order_bearings"]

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

    LABEL = "bearing defect"
    ERROR = ParameterError  # the class of the messages check_keys raises

    location: str = key(
        "outer",
        unit="",
        kind="str",
        choices=DEFECT_LOCATIONS,
        doc="outer race (fixed), inner race (turns with the shaft) or rolling element 0",
    )
    width_mm: float = key(
        1.0, unit="mm", low=0.0, low_inclusive=False, doc="extent in the rolling direction",
        source="seed 002 (the damage width)",
    )  # fmt: skip
    depth_um: float = key(
        20.0, unit="um", low=0.0, low_inclusive=False, doc="extra clearance fully in the defect",
        source="assumed (not in the seeds); below the 32 um a 7.94 mm ball drops into 1 mm",
    )  # fmt: skip
    angle_deg: float = key(
        270.0,
        unit="deg",
        low=-360.0,
        high=360.0,
        doc="outer: fixed position (270 = load-zone centre for a -y load); inner: at t = 0; "
        "element: on the ball at t = 0 from the outward radial direction",
    )
    profile: str = key(
        "geometric",
        unit="",
        kind="str",
        choices=("geometric", "step"),
        doc="geometric: the element bridges the edges; step: full depth over the width",
        source="geometric: Sawalhi & Randall (2008, part I); step: seed 002 eq. 19",
    )

    def __post_init__(self) -> None:
        check_keys(self)


@register("bearing", form="table_or_array", max_items=2, attribute="bearings")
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

    LABEL = "bearing"
    ERROR = ParameterError  # the class of the messages check_keys raises

    gear: str = key(
        "pinion",
        unit="",
        kind="str",
        choices=WHEELS,
        doc="the gear whose linear x/y support the bearing replaces",
    )
    elements: int = key(
        9, unit="", kind="int", low=3, high=100, doc="number of rolling elements Z",
        source="SKF 6205 (the CWRU bearing)",
    )  # fmt: skip
    element_diameter_mm: float = key(
        7.94, unit="mm", low=0.0, low_inclusive=False, doc="element diameter d",
        source="SKF 6205",
    )  # fmt: skip
    pitch_diameter_mm: float = key(
        39.04, unit="mm", low=0.0, low_inclusive=False, doc="pitch diameter D",
        source="SKF 6205",
    )  # fmt: skip
    contact_angle_deg: float = key(
        0.0, unit="deg", low=0.0, high=60.0, doc="contact angle alpha (0: deep groove, rollers)"
    )
    clearance_um: float = key(
        5.0,
        unit="um",
        low=0.0,
        high=1000.0,
        doc="radial internal clearance c (ISO 5753 total radial free play; c / 2 per side)",
        source="ISO group CN for a 25 mm bore is 5-20 um",
    )
    element_type: str = key(
        "ball",
        unit="",
        kind="str",
        choices=("ball", "roller"),
        doc="Hertz exponent 3/2 (point contact) or 10/9 (line contact)",
    )
    roller_length_mm: float | None = key(
        None, unit="mm", low=0.0, low_inclusive=False,
        doc="effective roller length (required for rollers)",
    )  # fmt: skip
    youngs_modulus_gpa: float = key(
        207.5,
        unit="GPa",
        low=1.0,
        high=1000.0,
        doc="Young's modulus of the bearing steel",
        source="AISI 52100, behind Harris & Kotzalas (2007, vol. 1 ch. 6)'s 2.79e-4 constant",
    )
    poisson_ratio: float = key(
        0.3, unit="-", low=0.0, high=0.5, high_inclusive=False,
        doc="Poisson's ratio of the bearing steel", source="AISI 52100",
    )  # fmt: skip
    inner_groove_ratio: float = key(
        0.52, unit="-", low=0.5, high=1.0, low_inclusive=False,
        doc="inner groove radius / element diameter",
        source="Harris & Kotzalas (2007, vol. 1 ch. 2): 0.515-0.53",
    )  # fmt: skip
    outer_groove_ratio: float = key(
        0.52, unit="-", low=0.5, high=1.0, low_inclusive=False,
        doc="outer groove radius / element diameter",
        source="Harris & Kotzalas (2007, vol. 1 ch. 2): 0.515-0.53",
    )  # fmt: skip
    damping_ns_m: float | None = key(
        None,
        unit="N s/m",
        low=0.0,
        doc="bearing damping c_b in x and y; default 1e-5 s x the radial stiffness at the load",
        source="Kraemer (1993), used by Sopanen & Mikkola (2003), Proc. IMechE K 217, 201-211",
    )
    slip_percent: float | None = key(
        None, unit="%", low=0.0, high=10.0, doc="mean cage slip: the cage turns at FTF (1 - s)"
    )
    jitter_percent: float = key(
        1.0,
        unit="%",
        low=0.0,
        high=10.0,
        doc="standard deviation of the per-pass element-position jitter, % of 2 pi / Z",
        source="Sawalhi & Randall (2008): 1-2 %",
    )
    housing_frequency_hz: float = key(
        5000.0,
        unit="Hz",
        low=100.0,
        high=50e3,
        doc="natural frequency of the housing mode the bearing excites",
        source="Sawalhi & Randall (2008): a lightly damped resonance of a few kHz",
    )
    housing_damping_ratio: float = key(
        0.05, unit="-", low=0.0, high=1.0, low_inclusive=False,
        doc="damping ratio of the housing mode",
        source="assumed (not in the seeds): a lightly damped mode, as in Sawalhi & Randall (2008)",
    )  # fmt: skip
    housing_mass_kg: float = key(
        1.0, unit="kg", low=0.0, low_inclusive=False,
        doc="modal mass of the housing (a pedestal's participating mass)",
        source="assumed (not in the seeds); the housing acceleration scales as 1 / mass",
    )  # fmt: skip
    defect: Any = key(
        None,
        unit="",
        kind="table",
        subtable=BearingDefect,
        doc="a localised defect, the [bearing.defect] sub-table; none: a healthy bearing",
    )

    def __post_init__(self) -> None:
        check_keys(self)
        if self.element_type == "roller" and self.roller_length_mm is None:
            raise ParameterError("bearing roller_length_mm is required for element_type 'roller'")
        check_bearing_geometry(
            self.elements,
            self.element_diameter_mm * MM,
            self.pitch_diameter_mm * MM,
            self.contact_angle_deg * DEG,
        )
        if isinstance(self.defect, Mapping):
            valid = [f.name for f in fields(BearingDefect)]
            for name in self.defect:
                if name not in valid:
                    hint = nearest(str(name), valid)
                    extra = f" (did you mean {hint!r}?)" if hint else ""
                    raise ParameterError(
                        f"unknown key {name!r} in [bearing.defect]{extra}; valid keys: "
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

    def geometry(self) -> dict[str, float]:
        """The keys of :data:`gearmon.core.kinematics.BEARING_GEOMETRY` and their values."""
        return {k: getattr(self, k) for k in BEARING_GEOMETRY}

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


def order_bearings(items: Any, *, where: str = "[[bearing]]") -> tuple[Bearing, ...]:
    """The bearings of a scenario, the pinion's first; at most one per gear.

    Parameters
    ----------
    items : sequence of Bearing
        The ``[bearing]`` table (one) or the ``[[bearing]]`` tables (one or two).
    where : str
        How to name the tables in messages.

    Returns
    -------
    tuple of Bearing
        Empty, one bearing, or the pinion's and the gear's.

    Raises
    ------
    ScenarioError
        Two bearings on the same gear, or an entry that is not a bearing.

    Examples
    --------
    >>> [b.gear for b in order_bearings([Bearing(gear="gear"), Bearing(gear="pinion")])]
    ['pinion', 'gear']
    """
    items = tuple(items)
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
