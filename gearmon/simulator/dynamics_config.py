"""Scenario sections of the dynamics: [operation], [load], [sensor], [dynamics], [shaft_crack], [backlash].

Each section is a frozen dataclass whose field names are exactly the TOML keys; values are checked
in ``__post_init__`` with messages that name the key, the allowed range and the value received.
:data:`SECTIONS` maps each section name to its class so that the scenario loader can build them.

Defaults of physical parameters and their sources
-------------------------------------------------
- ``support_stiffness_n_m = 1e8``: radial stiffness of a rolling-element bearing support, the value
  used for single-stage spur pairs by Chaari, Fakhfakh & Haddar (2009), Eur. J. Mech. A/Solids 28(3),
  461-468, doi:10.1016/j.euromechsol.2008.07.007, and Mohammed, Rantatalo & Aidanpaa (2013), Eng.
  Fail. Anal. 34, 235-251 (seed 001's own table of dynamic parameters was lost in extraction).
- ``support_damping_ratio = 0.05``: modal damping ratio of each support mode (c = 2 zeta sqrt(k m)),
  within the 0.02-0.1 range reported for rolling-bearing supports; ``support_damping_ns_m`` overrides.
- ``mesh_damping_ratio = 0.07``: seed 000/001 give 0.03-0.17 for c_m = 2 zeta sqrt(k m_e); 0.07 is
  our choice inside that range (Kahraman & Singh 1990, J. Sound Vib. 142(1), 49-75, use 0.07).
- ``density_kg_m3 = 7850``: steel. Masses and inertias are those of discs between the root and the
  bore radius over the face width (seed 001 does not list them).
- Input shaft: a solid steel shaft of the pinion bore diameter and ``input_shaft_length_mm = 100``,
  torsional stiffness G pi d^4 / (32 L) (Timoshenko & Goodier, Theory of Elasticity, 1970, ch. 10),
  damped at ``input_shaft_damping_ratio = 0.05`` of the drive-line mode.
- Mesh error e(t) = e_m + e_r sin(2 pi f_m t + phase): seed 000's values were lost; off (0) by default.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, fields

from gearmon.errors import ScenarioError, check_choice, check_positive, check_range

LOCATIONS: dict[str, tuple[int, str]] = {
    # name -> (index in the 6-DOF vector x1, y1, phi1, x2, y2, phi2, kind)
    "pinion_x": (0, "linear"),
    "pinion_y": (1, "linear"),
    "pinion_rotation": (2, "angular"),
    "gear_x": (3, "linear"),
    "gear_y": (4, "linear"),
    "gear_rotation": (5, "angular"),
    # housing (y, along the line of action) at the bearing of that gear: needs a [bearing] on it
    # (the housing DOFs follow the six above; the model's DOF names locate them)
    "pinion_housing": (6, "linear"),
    "gear_housing": (6, "linear"),
}
QUANTITIES = ("displacement", "velocity", "acceleration")
EXTRA_CHANNELS = ("dte", "mesh_force")


def _opt_positive(name: str, value: float | None) -> float | None:
    return None if value is None else check_positive(name, value, error=ScenarioError)


def _nonneg(name: str, value: float) -> float:
    return check_range(name, value, 0.0, None, error=ScenarioError)


@dataclass(frozen=True)
class Operation:
    """[operation]: the imposed speed and the load.

    Parameters
    ----------
    input_speed_rpm : float or (float, float)
        Pinion (motor) speed [rev/min]; a pair ``[start, end]`` is a linear run-up over the record.
    load_torque_nm : float
        Mean load torque on the gear [N m].
    input_torque_nm : float, optional
        Driving torque [N m]; only checked: it must equal ``load_torque_nm * z1 / z2`` within 1 %
        (the motor imposes the speed, so the driving torque follows from the load).
    """

    input_speed_rpm: float | tuple[float, float]
    load_torque_nm: float
    input_torque_nm: float | None = None

    def __post_init__(self) -> None:
        s = self.input_speed_rpm
        if isinstance(s, list | tuple):
            if len(s) != 2:
                raise ScenarioError(
                    f"operation input_speed_rpm must be a number or [start, end], got {list(s)}"
                )
            pair = tuple(
                check_positive("operation input_speed_rpm", x, error=ScenarioError) for x in s
            )
            object.__setattr__(self, "input_speed_rpm", pair)
        else:
            check_positive("operation input_speed_rpm", s, error=ScenarioError)
        _nonneg("operation load_torque_nm", self.load_torque_nm)
        _opt_positive("operation input_torque_nm", self.input_torque_nm)

    @property
    def speed_range_rpm(self) -> tuple[float, float]:
        """``(start, end)`` speed [rev/min]; equal for a constant speed."""
        s = self.input_speed_rpm
        return (float(s[0]), float(s[1])) if isinstance(s, tuple) else (float(s), float(s))

    def check_torques(self, teeth: tuple[int, int]) -> None:
        """Raise unless ``input_torque_nm`` (when given) is ``load_torque_nm z1/z2`` within 1 %."""
        if self.input_torque_nm is None:
            return
        expected = self.load_torque_nm * teeth[0] / teeth[1]
        if not math.isclose(self.input_torque_nm, expected, rel_tol=0.01):
            raise ScenarioError(
                f"operation input_torque_nm must be load_torque_nm * z1 / z2 = {expected:.6g} "
                f"within 1 %, got {self.input_torque_nm:.6g}"
            )


@dataclass(frozen=True)
class Load:
    """[load]: the load torque history on top of ``load_torque_nm``.

    ``constant``: T_L = T_0; ``cosine``: T_L = T_0 + amplitude_nm cos(2 pi frequency_hz t) (seed 000
    sec. 4.2); ``step``: T_L = T_0 + step_nm for t >= step_time_s (t = 0 at the start of the record).
    """

    kind: str = "constant"
    amplitude_nm: float = 0.0
    frequency_hz: float = 0.0
    step_nm: float = 0.0
    step_time_s: float = 0.0

    def __post_init__(self) -> None:
        check_choice("load kind", self.kind, ("constant", "cosine", "step"), error=ScenarioError)
        _nonneg("load amplitude_nm", self.amplitude_nm)
        _nonneg("load frequency_hz", self.frequency_hz)
        check_range("load step_nm", self.step_nm, error=ScenarioError)
        _nonneg("load step_time_s", self.step_time_s)
        if self.kind == "cosine":
            check_positive("load frequency_hz", self.frequency_hz, error=ScenarioError)


@dataclass(frozen=True)
class Sensor:
    """[sensor]: what is recorded and how.

    Parameters
    ----------
    sample_rate_hz : float
        Output sample rate [Hz], at most 100 kHz (required: never defaulted).
    duration_s : float
        Record length [s] after the start-up transient.
    quantity : str
        ``displacement`` [m], ``velocity`` [m/s] or ``acceleration`` [m/s^2] (rad for rotations).
    location : str or None
        One of :data:`LOCATIONS`; default (``None``) ``pinion_y`` (y along the line of action), or
        ``<gear>_housing`` (the housing acceleration at the bearing) when a ``[bearing]`` is
        present; with a bearing on each gear (``[[bearing]]``) the housing of the one with a
        defect, the pinion's when both or neither have one.
    noise_snr_db : float, optional
        Additive Gaussian noise with 10 log10(var(signal) / var(noise)) = noise_snr_db.
    seed : int
        Seed of the noise generator.
    tachometer : bool
        Add a once-per-revolution pinion tachometer channel (5 V pulse, 10 % of a revolution).
    channels : tuple of str
        Extra channels: ``dte``, ``mesh_force`` or ``<location>_<quantity>``.
    """

    sample_rate_hz: float
    duration_s: float
    quantity: str = "acceleration"
    location: str | None = None
    noise_snr_db: float | None = None
    seed: int = 0
    tachometer: bool = False
    channels: tuple[str, ...] = ()

    def __post_init__(self) -> None:
        check_range("sensor sample_rate_hz", self.sample_rate_hz, 100.0, 100e3, error=ScenarioError)
        check_positive("sensor duration_s", self.duration_s, error=ScenarioError)
        check_choice("sensor quantity", self.quantity, QUANTITIES, error=ScenarioError)
        if self.location is not None:
            check_choice("sensor location", self.location, tuple(LOCATIONS), error=ScenarioError)
        if self.noise_snr_db is not None:
            check_range("sensor noise_snr_db", self.noise_snr_db, -60.0, 200.0, error=ScenarioError)
        if int(self.seed) != self.seed:
            raise ScenarioError(f"sensor seed must be an integer, got {self.seed}")
        chans = tuple(self.channels)
        allowed = EXTRA_CHANNELS + tuple(f"{loc}_{q}" for loc in LOCATIONS for q in QUANTITIES)
        for c in chans:
            check_choice("sensor channels entry", c, allowed, error=ScenarioError)
        object.__setattr__(self, "channels", chans)


@dataclass(frozen=True)
class Dynamics:
    """[dynamics]: the lumped model's parameters (see the module docstring for the sources).

    Masses ``mass_kg`` = (m1, m2) [kg] and inertias ``inertia_kg_m2`` = (I1, I2) [kg m^2] default to
    discs of the root and bore radii at ``density_kg_m3``. The internal rate is the smallest multiple
    of the output rate with at least ``steps_per_mesh_period`` steps per mesh period and
    ``steps_per_mode_period`` steps per period of the highest natural frequency. The default 17
    gives 200 kHz for the seed pair at 20 kHz output, where the dynamic transmission error is within
    1 % RMS of a converged (8x finer) solution (benchmarks/bench_dynamics.py: 0.9 %).
    """

    support_stiffness_n_m: float = 1e8
    support_damping_ns_m: float | None = None
    support_damping_ratio: float = 0.05
    mass_kg: tuple[float, float] | None = None
    inertia_kg_m2: tuple[float, float] | None = None
    density_kg_m3: float = 7850.0
    input_shaft_stiffness_nm_rad: float | None = None
    input_shaft_length_mm: float = 100.0
    input_shaft_damping_ratio: float = 0.05
    mesh_damping_ratio: float = 0.07
    mesh_error_mean_um: float = 0.0
    mesh_error_amplitude_um: float = 0.0
    mesh_error_phase_deg: float = 0.0
    rigid_input: bool = False
    settling_time_s: float | None = None
    steps_per_mesh_period: int = 64
    steps_per_mode_period: int = 17

    def __post_init__(self) -> None:
        check_positive(
            "dynamics support_stiffness_n_m", self.support_stiffness_n_m, error=ScenarioError
        )
        if self.support_damping_ns_m is not None:
            _nonneg("dynamics support_damping_ns_m", self.support_damping_ns_m)
        check_range(
            "dynamics support_damping_ratio", self.support_damping_ratio, 0, 1, error=ScenarioError
        )
        for name in ("mass_kg", "inertia_kg_m2"):
            val = getattr(self, name)
            if val is not None:
                if not isinstance(val, list | tuple) or len(val) != 2:
                    raise ScenarioError(f"dynamics {name} must be [pinion, gear], got {val}")
                pair = tuple(
                    check_positive(f"dynamics {name}", x, error=ScenarioError) for x in val
                )
                object.__setattr__(self, name, pair)
        check_positive("dynamics density_kg_m3", self.density_kg_m3, error=ScenarioError)
        _opt_positive("dynamics input_shaft_stiffness_nm_rad", self.input_shaft_stiffness_nm_rad)
        check_positive(
            "dynamics input_shaft_length_mm", self.input_shaft_length_mm, error=ScenarioError
        )
        check_range(
            "dynamics input_shaft_damping_ratio",
            self.input_shaft_damping_ratio,
            0,
            1,
            error=ScenarioError,
        )
        check_range(
            "dynamics mesh_damping_ratio", self.mesh_damping_ratio, 0, 1, error=ScenarioError
        )
        _nonneg("dynamics mesh_error_amplitude_um", self.mesh_error_amplitude_um)
        check_range("dynamics mesh_error_mean_um", self.mesh_error_mean_um, error=ScenarioError)
        check_range("dynamics mesh_error_phase_deg", self.mesh_error_phase_deg, error=ScenarioError)
        if self.settling_time_s is not None:
            _nonneg("dynamics settling_time_s", self.settling_time_s)
        check_range(
            "dynamics steps_per_mesh_period",
            self.steps_per_mesh_period,
            4,
            1e5,
            error=ScenarioError,
        )
        check_range(
            "dynamics steps_per_mode_period",
            self.steps_per_mode_period,
            2,
            1e4,
            error=ScenarioError,
        )


@dataclass(frozen=True)
class ShaftCrack:
    """[shaft_crack]: a breathing transverse crack in the pinion shaft.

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

    shaft_diameter_mm: float
    span_mm: float
    depth_ratio: float
    gear_position_mm: float | None = None
    crack_position_mm: float | None = None
    breathing: str = "mayes_davies"
    crack_angle_deg: float = 0.0

    def __post_init__(self) -> None:
        check_positive("shaft_crack shaft_diameter_mm", self.shaft_diameter_mm, error=ScenarioError)
        span = check_positive("shaft_crack span_mm", self.span_mm, error=ScenarioError)
        check_range("shaft_crack depth_ratio", self.depth_ratio, 0.0, 0.5, error=ScenarioError)
        for name in ("gear_position_mm", "crack_position_mm"):
            val = getattr(self, name)
            if val is not None:
                check_range(
                    f"shaft_crack {name}", val, 0.0, span, low_inclusive=False,
                    high_inclusive=False, error=ScenarioError,
                )  # fmt: skip
        check_choice(
            "shaft_crack breathing", self.breathing, ("mayes_davies", "cos2"), error=ScenarioError
        )
        check_range("shaft_crack crack_angle_deg", self.crack_angle_deg, error=ScenarioError)


@dataclass(frozen=True)
class Backlash:
    """[backlash]: dead zone of half-width ``half_width_um`` (seed 004 eq. 4); off unless enabled."""

    half_width_um: float = 0.0
    enabled: bool = True

    def __post_init__(self) -> None:
        _nonneg("backlash half_width_um", self.half_width_um)


#: section name -> dataclass, for the scenario loader
SECTIONS: dict[str, type] = {
    "operation": Operation,
    "load": Load,
    "sensor": Sensor,
    "dynamics": Dynamics,
    "shaft_crack": ShaftCrack,
    "backlash": Backlash,
}


def section_keys(name: str) -> tuple[str, ...]:
    """The TOML keys of section ``name``.

    Examples
    --------
    >>> section_keys("load")
    ('kind', 'amplitude_nm', 'frequency_hz', 'step_nm', 'step_time_s')
    """
    return tuple(f.name for f in fields(SECTIONS[name]))
