"""A drivetrain of finite elements: its matrices, modes, reduction and step problem.

Coordinates are the motions about the nominal rigid rotation (the motor imposes the input
speed Omega; each shaft spins at its ratio of it): lateral translations and tilts of every
node and the twist theta_z relative to the nominal angle. The motor acts through a torsional
coupling from the input node to ground; the load torque acts on the output node. The gear
meshes are time-varying rank-2 terms (:class:`~gearmon.simulator.elements.mesh.GearMesh`)
whose stiffness is the TVMS of the stiffness engine at each mesh's pinion angle
``theta_m(t) = r_m Omega t + phase_m``, with the mesh damping ``c_m = 2 zeta sqrt(k_m(t) m_e)``
of today's lumped model (``m_e = 1 / (v^T M^-1 v)`` of the model integrated). Structural
damping is Rayleigh's, ``C = alpha M + beta K`` of the structure without the meshes, plus the
supports' and the coupling's dashpots; the gyroscopic matrix at Omega joins C.

Reduction (``reduce=True`` in :meth:`~gearmon.simulator.drivetrain.model.Drivetrain.plan`): Craig-Bampton with the boundary at
every DOF a mesh, support, sensor, the coupling or the load acts on, the interior modes kept
up to ``cutoff_hz`` (default a measured factor, 2 or 3, times max(3 x the highest mesh
frequency, fs / 2), see :meth:`~gearmon.simulator.drivetrain.model.Drivetrain.default_cutoff`)
and the step rate taken from the highest mode of the reduced
model at mean mesh stiffness (17 steps per period, as the lumped model's
``steps_per_mode_period``). The step grid is uniform except that
every contact switch of every mesh splits its step, so the mesh stiffness jumps at nodes, as
in the lumped model's grid.

References
----------
Craig, R. R. & Bampton, M. C. C. (1968). AIAA J. 6(7), 1313-1319 (reduction).
Kahraman, A. (1994). J. Mech. Des. 116(3), 706-712 (multi-mesh geared rotor models).
Friswell, M. I. et al. (2010). Dynamics of Rotating Machines, ch. 3, 5 (Rayleigh damping,
gyroscopic rotors).
"""

from __future__ import annotations

import hashlib
import math
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import numpy as np
import scipy.linalg

from gearmon.errors import ParameterError, ScenarioError, SimulationError
from gearmon.simulator.bearings.arrays import kernel_arrays
from gearmon.simulator.cracks.shaft import ShaftCrack, crack_compliance
from gearmon.simulator.dynamics.newmark.problem import BearingCoupling, LowRankProblem
from gearmon.simulator.elements.assembly import Assembly, natural_frequencies
from gearmon.simulator.elements.crack import BreathingCrack
from gearmon.simulator.elements.mesh import GearMesh
from gearmon.simulator.elements.reduction import craig_bampton
from gearmon.simulator.elements.shaft import DOFS, RigidDisc, ShaftElement
from gearmon.simulator.geometry import GearPair, HelicalPair
from gearmon.simulator.sections import QUANTITIES
from gearmon.simulator.stiffness.table import PiecewiseTVMS

__all__ = [
    "HOUSING",
    "CrackableShaft",
    "Drivetrain",
    "MeshSpec",
    "ShaftCrackSpec",
    "StepPlan",
    "add_housing",
]

#: steps per period of the highest mode kept (the lumped model's steps_per_mode_period default)
STEPS_PER_MODE_PERIOD = 17


@dataclass(frozen=True)
class MeshSpec:
    """One gear mesh of a drivetrain.

    Attributes
    ----------
    name : str
        ``"stage_1"`` ...
    pinion_node, gear_node : int
        Assembly nodes of the pinion and the gear.
    pair : GearPair
        Its geometry.
    element : GearMesh
        Its directions and levers.
    tvms : PiecewiseTVMS
        Its mesh stiffness over the pinion angle [N/m].
    speed_ratio : float
        Pinion speed over the input speed (magnitude) [-].
    phase : float
        Pinion angle at t = 0 [rad].
    moments : (PiecewiseTVMS, PiecewiseTVMS), optional
        A helical mesh's slice moments about the entry face, ``sum k_i z_i`` [N] and
        ``sum k_i z_i^2`` [N m], on the breaks of ``tvms``
        (:class:`~gearmon.simulator.stiffness.helical.HelicalTVMS`); ``None`` for a spur mesh
        (its load acts at the mesh plane).
    """

    name: str
    pinion_node: int
    gear_node: int
    pair: GearPair | HelicalPair
    element: GearMesh
    tvms: PiecewiseTVMS
    speed_ratio: float
    phase: float = 0.0
    moments: tuple[PiecewiseTVMS, PiecewiseTVMS] | None = None

    def mesh_frequency(self, speed: float) -> float:
        """Mesh frequency [Hz] at input speed ``speed`` [rad/s]."""
        return self.pair.teeth[0] * self.speed_ratio * speed / (2.0 * math.pi)

    def normal_moments(
        self, theta: np.ndarray, seg: np.ndarray | None = None
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """``(S0, S1, S2)`` along the tooth normal about the mesh plane [N/m, N, N m] at pinion
        angles ``theta`` [rad] within the segments ``seg`` (the element's term,
        :meth:`~gearmon.simulator.elements.mesh.GearMesh.stiffness_matrix`): the transverse
        sums over ``cos^2(beta_b)``, the entry-face moments moved to zeta = hand (z - b / 2)."""
        k0 = self.tvms.evaluate(theta, seg)
        if self.moments is None:
            return self._about_mesh_plane(k0, None)
        return self._about_mesh_plane(k0, [t.evaluate(theta, seg) for t in self.moments])

    def mean_moments(self) -> tuple[float, float, float]:
        """Angle means of :meth:`normal_moments` (they are linear in the tables)."""
        moments = None if self.moments is None else [t.mean() for t in self.moments]
        return self._about_mesh_plane(self.tvms.mean(), moments)

    def _about_mesh_plane(self, k0, moments):
        """Transverse sum and entry-face moments (``None``: the load at the mesh plane) ->
        (S0, S1, S2) along the normal about the mesh plane: zeta = hand (z - b / 2), over
        cos^2(beta_b)."""
        proj = 1.0 / math.cos(self.element.base_helix_angle) ** 2
        if moments is None:
            return proj * k0, 0.0 * k0, 0.0 * k0
        m1, m2 = moments
        half = 0.5 * self.element.face_width
        s1 = self.element.hand * (m1 - half * k0)
        s2 = m2 - 2.0 * half * m1 + half * half * k0
        return proj * k0, proj * s1, proj * s2


@dataclass(frozen=True)
class ShaftCrackSpec:
    """A breathing crack in one shaft element of a drivetrain.

    Attributes
    ----------
    node_1, node_2 : int
        The element's nodes.
    crack : BreathingCrack
        The element, the crack's place in it and its compliances.
    spin : float
        The shaft's speed over the input speed, signed (-1: turns about -z) [-].
    phase : float
        The shaft's angle at t = 0 [rad] (the crack angle phi then is ``spin Omega t + phase``
        plus ``angle0``).
    angle0 : float
        Crack angle at the shaft's zero angle, from the closed position [rad].
    closed_direction : float
        Direction of the crack normal when closed, from x [rad]: the side of the shaft the mesh
        force on its gear pushes away from (the compressed side of the static bending).
    depth : float
        Crack depth [m] (reported; the diameter is the element's).
    """

    node_1: int
    node_2: int
    crack: BreathingCrack
    spin: float
    phase: float
    angle0: float
    closed_direction: float
    depth: float

    def increment(self, speed: float, t: np.ndarray) -> np.ndarray:
        """The term's (xx, xy, yy) [N/m ...] at times ``t`` [s], input speed ``speed`` [rad/s]."""
        phi = self.spin * speed * np.asarray(t, dtype=float) + self.phase + self.angle0
        return self.crack.increment(phi, self.closed_direction)

    def mean_increment(self) -> np.ndarray:
        """(xx, xy, yy) averaged over a revolution (720 points, exact for these trigonometric
        polynomials)."""
        phi = np.arange(720) * (2.0 * math.pi / 720)
        return self.crack.increment(phi, self.closed_direction).mean(axis=0)


@dataclass(frozen=True)
class CrackableShaft:
    """The shaft of a machine a ``[shaft_crack]`` cracks: its elements between two bearings.

    Attributes
    ----------
    name : str
        What it is, for messages (``"the locomotive's pinion shaft"``).
    nodes : tuple of int
        Its nodes in order along z; element k joins ``nodes[k]`` and ``nodes[k + 1]``.
    z : tuple of float
        The nodes' axial positions [m].
    elements : tuple of ShaftElement
        The elements.
    first_bearing_z, span, gear_z : float
        Axial position of its first bearing, the bearing span and its gear's position [m].
    spin, phase, closed_direction : float
        As :class:`ShaftCrackSpec`.
    """

    name: str
    nodes: tuple[int, ...]
    z: tuple[float, ...]
    elements: tuple[ShaftElement, ...]
    first_bearing_z: float
    span: float
    gear_z: float
    spin: float
    phase: float
    closed_direction: float

    def crack(self, section: ShaftCrack) -> ShaftCrackSpec:
        """The breathing crack ``section`` (a ``[shaft_crack]`` table) describes in this shaft.

        The table's shaft keys must be this shaft's (``shaft_diameter_mm``, ``span_mm``,
        ``gear_position_mm`` when given): the machine fixes them, the table states them, and a
        mismatch is an error that names both. ``crack_position_mm`` (from the first bearing,
        default the gear's) places the crack in the element that holds it (a crack at a node,
        within 1e-9 m, in the element that starts there, on the far side from the first
        bearing: at the gear node that is the side away from the first bearing, where the gear's
        mesh couple does not act; its compliances are
        :func:`~gearmon.simulator.cracks.shaft.crack_compliance` of the element's section and
        material at depth ``depth_ratio D``.
        """
        el0 = self.elements[0]
        want = {
            "shaft_diameter_mm": (section.shaft_diameter_mm, el0.outer_diameter * 1e3),
            "span_mm": (section.span_mm, self.span * 1e3),
        }
        gear_mm = (self.gear_z - self.first_bearing_z) * 1e3
        if section.gear_position_mm is not None:
            want["gear_position_mm"] = (section.gear_position_mm, gear_mm)
        for k, (got, own) in want.items():
            if abs(got - own) > 1e-6 * max(abs(own), 1.0):
                raise ScenarioError(
                    f"shaft_crack {k} must be {own:g} ({self.name}'s), got {got:g}: the "
                    "[drivetrain] machine fixes its shafts"
                )
        pos_mm = section.crack_position_mm if section.crack_position_mm is not None else gear_mm
        zc = self.first_bearing_z + pos_mm * 1e-3
        zs = np.asarray(self.z)
        near = int(np.argmin(np.abs(zs - zc)))
        if abs(zs[near] - zc) <= 1e-9:
            zc = float(zs[near])  # at a node: rounding must not choose the side
        k = int(np.clip(np.searchsorted(zs, zc, side="right") - 1, 0, len(self.elements) - 1))
        el = self.elements[k]
        depth = section.depth_ratio * el.outer_diameter
        c_xi, c_eta = crack_compliance(
            el.outer_diameter, depth, el.youngs_modulus, el.poisson_ratio
        )
        crack = BreathingCrack(
            el, min(max(zc - zs[k], 0.0), el.length), c_xi, c_eta, section.breathing
        )
        return ShaftCrackSpec(
            node_1=self.nodes[k], node_2=self.nodes[k + 1], crack=crack, spin=self.spin,
            phase=self.phase, angle0=math.radians(section.crack_angle_deg),
            closed_direction=self.closed_direction, depth=depth,
        )  # fmt: skip


@dataclass(frozen=True)
class StepPlan:
    """A drivetrain run ready to integrate.

    Attributes
    ----------
    problem : LowRankProblem
    fs_internal : float
        Uniform step rate [Hz].
    factor : int
        ``fs_internal / fs``.
    first_row : int
        Output row of t = 0.
    channels : dict
        ``<sensor>_<quantity>`` -> column of the recorded values.
    transformation : ndarray
        Integrated coordinates (reduced, modal) -> free DOFs.
    natural_frequencies : ndarray
        Modes of the integrated model at mean mesh stiffness [Hz].
    bearing : dict or None
        The rolling bearing's static ``radial_load`` [N], ``load_angle_deg``, and the
        ``damping`` [N s/m] and ``radial_stiffness`` [N/m] of its kernel arrays.
    """

    problem: LowRankProblem
    fs_internal: float
    factor: int
    first_row: int
    channels: dict[str, int]
    transformation: np.ndarray
    natural_frequencies: np.ndarray
    bearing: dict | None = None


@dataclass
class Drivetrain:
    """A geared drivetrain: an assembly, its meshes, coupling, load and sensors.

    Attributes
    ----------
    assembly : Assembly
        Shafts, discs, supports (including the motor coupling's torsional spring at
        ``input_node``).
    meshes : tuple of MeshSpec
    input_node, output_node : int
        Where the coupling and the load torque act (theta_z).
    output_spin : float
        Spin of the output shaft relative to the input (signed: -1 turns about -z) [-].
    support_dofs : list of (int, str)
        Node DOFs carrying supports (kept on the reduction's boundary).
    sensors : dict
        Channel name -> (node, DOF name) whose acceleration is recorded.
    rayleigh : tuple of float
        (alpha [1/s], beta [s]) of the structural damping.
    mesh_damping_ratio : float
        zeta of ``c_m = 2 zeta sqrt(k m_e)``.
    bearing : (int, int, Bearing), optional
        A nonlinear rolling bearing (:class:`~gearmon.simulator.bearings.bearing.Bearing`)
        between a journal node and its housing node (x and y), on the input shaft (its inner
        race turns with the input); the assembly has no linear spring there.
    bearing_linear_stiffness : float
        The bearing's linear stand-in [N/m] for the static state and the mode estimates.
    shaft_cracks : tuple of ShaftCrackSpec
        Breathing shaft cracks (each a rank-2 term of the step problem).
    cutoff_factor : float
        The reduction's default cut-off over max(3 x the highest mesh frequency, fs / 2)
        (:meth:`default_cutoff`), measured per machine.
    """

    assembly: Assembly
    meshes: tuple[MeshSpec, ...]
    input_node: int
    output_node: int
    output_spin: float
    support_dofs: list[tuple[int, str]] = field(default_factory=list)
    sensors: dict[str, tuple[int, str]] = field(default_factory=dict)
    rayleigh: tuple[float, float] = (0.0, 0.0)
    mesh_damping_ratio: float = 0.07
    bearing: tuple[int, int, Any] | None = None
    bearing_linear_stiffness: float = 1e8
    shaft_cracks: tuple[ShaftCrackSpec, ...] = ()
    cutoff_factor: float = 2.0

    # ---------------------------------------------------------------- matrices
    def _free_index(self, node: int, dof: str) -> int:
        return int(np.searchsorted(self.assembly.free, self.assembly.dof(node, dof)))

    def mesh_columns(self) -> np.ndarray:
        """``[v_0, w]`` of every mesh on the free DOFs [shape (n_free, 2 n_meshes)]."""
        return np.column_stack(
            [self.assembly.mesh_columns(m.pinion_node, m.gear_node, m.element) for m in self.meshes]
        )

    def structure(self, speed: float = 0.0) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """``(M, K, C)`` on the free DOFs without the meshes; C with Rayleigh damping and the
        gyroscopic matrix at ``speed`` [rad/s]."""
        a = self.assembly
        m, k = a.mass(), a.stiffness()
        alpha, beta = self.rayleigh
        c = a.damping() + alpha * m + beta * k + speed * a.gyroscopic()
        return m, k, c

    def mean_mesh_stiffness(self, columns: np.ndarray | None = None) -> np.ndarray:
        """Sum of the meshes' mean stiffness matrices on the free DOFs (``columns``: the
        :meth:`mesh_columns`, when already at hand)."""
        u = self.mesh_columns() if columns is None else columns
        return _rank_two_sum(u, [m.mean_moments() for m in self.meshes])

    def crack_columns(self) -> np.ndarray:
        """``[a_x, a_y]`` of every shaft crack on the free DOFs [shape (n_free, 2 n_cracks)]."""
        a = self.assembly
        cols = []
        for c in self.shaft_cracks:
            full = np.zeros((a.n_nodes * 5, 2))
            idx = [a.dof(n, d) for n in (c.node_1, c.node_2) for d in DOFS]
            full[idx] = c.crack.columns()
            cols.append(full[a.free])
        return np.column_stack(cols) if cols else np.zeros((a.free.size, 0))

    def mean_crack_stiffness(self, columns: np.ndarray | None = None) -> np.ndarray:
        """Sum of the shaft cracks' increments averaged over a revolution, on the free DOFs."""
        u = self.crack_columns() if columns is None else columns
        return _rank_two_sum(u, [c.mean_increment() for c in self.shaft_cracks])

    def modes(self, count: int | None = None) -> tuple[np.ndarray, np.ndarray]:
        """Undamped modes [Hz] at mean mesh stiffness (full model)."""
        m, k, _ = self.structure()
        k_mean = k + self.mean_mesh_stiffness() + self.mean_crack_stiffness()
        return natural_frequencies(m, k_mean, count)

    def boundary(self) -> np.ndarray:
        """Free-DOF indices kept physical by the reduction: every DOF of a gear node, the
        supports', the sensors', the coupling's and the load's."""
        keep = set()
        for mesh in self.meshes:
            for node in (mesh.pinion_node, mesh.gear_node):
                for d in ("u_x", "u_y", "theta_x", "theta_y", "theta_z"):
                    if self.assembly.dof(node, d) not in self.assembly.fixed:
                        keep.add(self._free_index(node, d))
        for c in self.shaft_cracks:
            for node in (c.node_1, c.node_2):
                for d in ("u_x", "u_y", "theta_x", "theta_y"):
                    if self.assembly.dof(node, d) not in self.assembly.fixed:
                        keep.add(self._free_index(node, d))
        for node, d in [*self.support_dofs, *self.sensors.values()]:
            keep.add(self._free_index(node, d))
        keep.add(self._free_index(self.input_node, "theta_z"))
        keep.add(self._free_index(self.output_node, "theta_z"))
        return np.array(sorted(keep), dtype=int)

    def default_cutoff(self, speed: float, fs: float) -> float:
        """``cutoff_factor`` max(3 x the highest mesh frequency, fs / 2) [Hz].

        The factor above the issue's floor is measured per machine against the full model
        (0.1 s records, housing RMS). The two-stage gearbox (1500 rpm, 100 N m, the full model
        at its own rate), factor 2: at max(3 f_m, fs / 2) = 10 kHz the housing RMS is 6.1 %
        high, at 20 kHz within 0.4 % (DTE 0.4 %), at 40 kHz within 0.05 %. The locomotive
        (2096 rpm, 18.5 kN m, both at 1.8 MHz), factor 3: at 20 kHz the housing y RMS is 2.0 %
        high (x 1.0 %), at 30 kHz within 0.08 % (x 0.02 %).
        """
        f_m = max(m.mesh_frequency(speed) for m in self.meshes)
        return self.cutoff_factor * max(3.0 * f_m, fs / 2.0)

    # ---------------------------------------------------------------- the step problem
    def plan(
        self,
        *,
        speed_rpm: float,
        load_torque_nm: float,
        duration_s: float,
        sample_rate_hz: float,
        reduce: bool = True,
        cutoff_hz: float | None = None,
        settling_time_s: float = 0.05,
        margin: int | Callable[[int], int] = 0,
        factor: int | None = None,
        modal: bool = True,
        gyroscopic: bool = False,
        outputs: list[tuple[str, int]] | None = None,
        max_steps: float = math.inf,
        max_memory: float = math.inf,
        bearing_rng: Any = 0,
    ) -> StepPlan:
        """The run as a :class:`~gearmon.simulator.dynamics.newmark.problem.LowRankProblem`
        (constant speed, constant load).

        Parameters
        ----------
        speed_rpm : float
            Input speed [rpm].
        load_torque_nm : float
            Load torque on the output shaft [N m].
        duration_s, sample_rate_hz : float
            Record length [s] and output rate [Hz].
        reduce : bool
            Craig-Bampton reduction (default) or the full model.
        cutoff_hz : float, optional
            Interior modes kept; default :meth:`default_cutoff`.
        settling_time_s : float
            Time run before t = 0 [s] (the transient from the static state decays).
        margin : int or callable
            Internal samples kept each side of the record (for the decimation filter), or a
            function of the decimation factor giving them.
        factor : int, optional
            Internal rate over ``sample_rate_hz``; default 17 steps per period of the highest
            mode of the integrated model.
        modal : bool
            Integrate in the structure's modal coordinates (default): M, K and Rayleigh's C
            diagonal, the dashpots and meshes rank-one terms, so a step costs O(n x terms);
            ``False`` keeps the (reduced) physical coordinates, dense matrices.
        gyroscopic : bool
            Add the gyroscopic matrix at the input speed to C (dense: the modal step then
            costs O(n^2)); default off.
        outputs : list of (str, int), optional
            Recorded channels: a sensor's name and 0 (displacement), 1 (velocity) or 2
            (acceleration); default every sensor's acceleration.
        max_steps, max_memory : float
            Refuse a run of more internal steps, or more bytes (about), before its arrays are
            made (``SimulationError`` naming what sets the rate).
        bearing_rng : numpy.random.Generator, int or None
            Seed of the rolling bearing's element jitter.

        Returns
        -------
        StepPlan
        """
        for name, v in (("speed_rpm", speed_rpm), ("duration_s", duration_s),
                        ("sample_rate_hz", sample_rate_hz)):  # fmt: skip
            if not (math.isfinite(v) and v > 0.0):
                raise ParameterError(f"drivetrain {name} must be > 0, got {v!r}")
        speed = speed_rpm * 2.0 * math.pi / 60.0
        fs = float(sample_rate_hz)
        a = self.assembly
        m_full, k_full = a.mass(), a.stiffness()
        u_full = self.mesh_columns()
        n_free = m_full.shape[0]
        cut = None
        if reduce:
            cut = self.default_cutoff(speed, fs) if cutoff_hz is None else float(cutoff_hz)
        tmat, modes = _structure_basis(m_full, k_full, self.boundary(), cut, modal)
        mass = tmat.T @ m_full @ tmat
        k0 = tmat.T @ k_full @ tmat
        dash = tmat.T @ a.damping() @ tmat  # the supports' dashpots (a few DOFs)
        alpha, beta = self.rayleigh
        gyro = speed * (tmat.T @ a.gyroscopic() @ tmat) if gyroscopic else None
        if modal:
            # the structure's modes: M = I, K and Rayleigh's C diagonal; the dashpots and the
            # meshes low-rank terms; the gyroscopic matrix (optional) stays dense
            w2s, phi = modes
            tmat = tmat @ phi
            dash = phi.T @ dash @ phi
            gyro = None if gyro is None else phi.T @ gyro @ phi
            mass = np.eye(w2s.size)
            k0 = np.diag(w2s)
            c0 = np.diag(alpha + beta * w2s)
            lam, vec = np.linalg.eigh(0.5 * (dash + dash.T))
            big = lam.max() if lam.size else 0.0
            keep = lam > 1e-12 * big if big > 0 else np.zeros(lam.size, dtype=bool)
            dash_cols, dash_c = vec[:, keep], lam[keep]
        else:
            c0 = alpha * mass + beta * k0 + dash
            dash_cols, dash_c = np.zeros((mass.shape[0], 0)), np.zeros(0)
        if gyro is not None:
            c0 = c0 + gyro
        u_mesh = tmat.T @ u_full
        crack_full = self.crack_columns()
        u_crack = tmat.T @ crack_full
        k_mean = k0 + tmat.T @ self.mean_mesh_stiffness(u_full) @ tmat
        k_mean = k_mean + tmat.T @ self.mean_crack_stiffness(crack_full) @ tmat
        u_brg = None
        if self.bearing is not None:
            journal, housing, _ = self.bearing
            rel = np.zeros((n_free, 2))
            for c, d in enumerate(("u_x", "u_y")):
                rel[self._free_index(journal, d), c] = 1.0
                rel[self._free_index(housing, d), c] = -1.0
            u_brg = tmat.T @ rel
            k_mean = k_mean + self.bearing_linear_stiffness * (u_brg @ u_brg.T)
        w2 = scipy.linalg.eigh(k_mean, mass, eigvals_only=True)
        fn = np.sqrt(np.maximum(w2, 0.0)) / (2.0 * math.pi)
        if factor is None:
            factor = max(1, math.ceil(STEPS_PER_MODE_PERIOD * fn[-1] / fs - 1e-9))
        factor = int(factor)
        if callable(margin):
            margin = int(margin(factor))
        fs_int = factor * fs
        h = 1.0 / fs_int
        n_out = round(duration_s * fs)
        k_start = math.ceil(settling_time_s * fs_int) + margin
        n_uni = k_start + (n_out - 1) * factor + margin + 1
        n_terms = len(self.meshes) + len(self.shaft_cracks) + int(dash_c.size)
        n_rec = len(self.sensors) if outputs is None else len(outputs)
        # the grid's arrays (t, 4 triples and 2 offsets per term, force, rows), the outputs
        # and the decimation's spectra, for about 1.1 x the uniform nodes (the switches)
        memory = 8.0 * 1.1 * n_uni * (4 + 14 * n_terms) + 24.0 * n_uni * (n_rec + 2 * n_terms)
        cause = (
            f"duration {duration_s:g} s + settling {settling_time_s:g} s at the internal rate "
            f"{factor * fs:.4g} Hz = {factor} x {fs:g} Hz, set by the highest mode kept, "
            f"{fn[-1]:.4g} Hz x {STEPS_PER_MODE_PERIOD}"
        )
        if n_uni > max_steps:
            raise SimulationError(
                f"the drivetrain run needs {n_uni:.3g} internal steps, more than max_steps "
                f"{max_steps:.3g} (--max-steps): {cause}"
            )
        if memory > max_memory:
            raise SimulationError(
                f"the drivetrain run needs about {memory / 2**30:.3g} GiB, more than max_memory "
                f"{max_memory / 2**30:.3g} GiB (--max-memory): {cause}"
            )
        t_uni = (np.arange(n_uni) - k_start) * h

        # contact switches of every mesh split their steps
        switches, segments = [], []
        for mesh in self.meshes:
            w = mesh.speed_ratio * speed
            th0, th1 = w * t_uni[0] + mesh.phase, w * t_uni[-1] + mesh.phase
            seg = np.arange(mesh.tvms.segment(th0) + 1, mesh.tvms.segment(th1) + 1)
            segments.append(seg)
            # a switch within 1e-9 of a step of a uniform node moves onto that node
            ts = (mesh.tvms.break_angle(seg) - mesh.phase) / w
            k = np.rint((ts - t_uni[0]) / h)
            near = t_uni[np.clip(k, 0, n_uni - 1).astype(np.int64)]
            switches.append(np.where(np.abs((ts - t_uni[0]) / h - k) < 1e-9, near, ts))
        t = np.unique(np.concatenate([t_uni, *switches]))
        nodes = t.size
        n_mesh = len(self.meshes)
        n_fixed = n_mesh + len(self.shaft_cracks)  # meshes, then cracks, then the dashpots
        nt = n_fixed + dash_c.size
        u = np.column_stack(
            [u_mesh, u_crack] + [np.column_stack([d, np.zeros_like(d)]) for d in dash_cols.T]
        )
        k_l = np.zeros((nodes, nt, 3))
        k_r = np.zeros((nodes, nt, 3))
        c_l = np.zeros((nodes, nt, 3))
        c_r = np.zeros((nodes, nt, 3))
        c_l[:, n_fixed:, 0] = dash_c
        c_r[:, n_fixed:, 0] = dash_c
        for j, crack in enumerate(self.shaft_cracks):  # smooth in time: no switches
            k_l[:, n_mesh + j] = k_r[:, n_mesh + j] = crack.increment(speed, t)
        minv_u = np.linalg.solve(mass, u)
        for j, mesh in enumerate(self.meshes):
            w = mesh.speed_ratio * speed
            theta = w * t + mesh.phase
            right = mesh.tvms.segment(theta)
            left = right.copy()
            # at a switch node the step arriving ends in the segment before, the next starts in
            # the switch's own segment (set from the switch, not from a rounded angle)
            # (two switches merged onto one node: the step arriving ends before the first,
            # the next starts in the last one's segment)
            at = np.searchsorted(t, switches[j])
            right[at] = np.iinfo(np.int64).min  # segments count negative before t = 0
            np.maximum.at(right, at, segments[j])
            left[at] = np.iinfo(np.int64).max
            np.minimum.at(left, at, segments[j] - 1)
            m_e = 1.0 / float(u[:, 2 * j] @ minv_u[:, 2 * j])
            zeta = self.mesh_damping_ratio
            k_r[:, j], c_r[:, j] = _mesh_triples(mesh, zeta, m_e, theta, right)
            # the left limits differ from the right ones at the switch nodes only
            k_l[:, j], c_l[:, j] = k_r[:, j], c_r[:, j]
            k_l[at, j], c_l[at, j] = _mesh_triples(mesh, zeta, m_e, theta[at], left[at])

        # the load on the output shaft, against its spin; the static state at mean stiffness
        basis = np.zeros((1, n_free))
        basis[0, self._free_index(self.output_node, "theta_z")] = -math.copysign(
            1.0, self.output_spin
        )
        basis = basis @ tmat
        q0 = np.linalg.solve(k_mean, load_torque_nm * basis[0])

        out_index = np.full(nodes, -1, dtype=np.int64)
        uni_pos = np.searchsorted(t, t_uni)
        first_out = k_start - margin
        out_index[uni_pos[first_out:]] = np.arange(n_uni - first_out)
        if outputs is None:
            outputs = [(c, 2) for c in self.sensors]
        n_red = mass.shape[0]
        # a sensor's displacement, velocity or acceleration: its row of the transformation
        # times q, q' or q''
        output = np.zeros((len(outputs), 3 * n_red))
        for i, (c, k) in enumerate(outputs):
            if c not in self.sensors or k not in (0, 1, 2):
                raise ParameterError(
                    f"drivetrain output must be (sensor, 0 | 1 | 2) with a sensor of "
                    f"{', '.join(self.sensors)}, got {(c, k)!r}"
                )
            output[i, k * n_red : (k + 1) * n_red] = tmat[self._free_index(*self.sensors[c])]
        names = [f"{c}_{QUANTITIES[k]}" for c, k in outputs]
        coupling = None
        brg_info = None
        if self.bearing is not None:
            journal, housing, brg = self.bearing
            # its static load (the stand-in's force) sets the default damping and the passes'
            # reference; its angle counts from the grid's first node (the angle origin of the
            # jitter table), the input shaft's phase added
            d0 = u_brg.T @ q0
            load = self.bearing_linear_stiffness * float(np.hypot(*d0))
            angle = math.degrees(math.atan2(-d0[1], -d0[0])) % 360.0 if load > 0 else 270.0
            theta = speed * (t - t[0]) + self.meshes[0].phase
            arr = kernel_arrays(
                brg, shaft_angle_end=float(theta[-1]) + 1.0, radial_load=max(load, 1.0),
                load_angle_deg=angle, rng=bearing_rng,
            )  # fmt: skip
            coupling = BearingCoupling(
                params=arr.params, jitter=arr.jitter, theta=theta,
                index=np.zeros(4, dtype=np.int64),
            )  # fmt: skip
            brg_info = {
                "radial_load": load, "load_angle_deg": angle, "damping": float(arr.damping),
                "radial_stiffness": float(arr.radial_stiffness),
            }  # fmt: skip
        problem = LowRankProblem(
            t=t, mass=mass, c0=c0, k0=k0, u=u, k_left=k_l, k_right=k_r, c_left=c_l,
            c_right=c_r, e=np.zeros((nodes, nt)), e_dot=np.zeros((nodes, nt)),
            force_coef=np.full((nodes, 1), float(load_torque_nm)), force_basis=basis,
            out_index=out_index, select=np.zeros(0, dtype=np.int64), q0=q0, qd0=np.zeros(n_red),
            limit=max(1e3 * float(np.max(np.abs(q0))), 1e-3), n_out=n_uni - first_out,
            output=output, bearing=coupling, bearing_columns=u_brg,
        )  # fmt: skip
        return StepPlan(
            problem=problem,
            fs_internal=fs_int,
            factor=factor,
            first_row=margin,
            channels={c: i for i, c in enumerate(names)},
            transformation=tmat,
            natural_frequencies=fn,
            bearing=brg_info,
        )


def _mesh_triples(
    mesh: MeshSpec, zeta: float, m_e: float, theta: np.ndarray, seg: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """The mesh term's stiffness and damping triples at pinion angles ``theta`` in segments
    ``seg``: (S0, S1, S2), and ``c (1, lam, lam^2)`` with ``c = 2 zeta sqrt(S0 m_e)`` along the
    line of contact through the load centre v0 + lam w, lam = S1 / S0 (the mesh plane for a
    spur mesh)."""
    s0, s1, s2 = mesh.normal_moments(theta, seg)
    c = 2.0 * zeta * np.sqrt(s0 * m_e)
    lam = s1 / s0
    return np.column_stack([s0, s1, s2]), np.column_stack([c, c * lam, c * lam * lam])


_BASES: dict[str, tuple[np.ndarray, tuple | None]] = {}


def _structure_basis(
    mass: np.ndarray, stiffness: np.ndarray, boundary: np.ndarray, cutoff: float | None,
    modal: bool,
) -> tuple[np.ndarray, tuple[np.ndarray, np.ndarray] | None]:  # fmt: skip
    """The Craig-Bampton transformation (``cutoff`` None: the identity) and, with ``modal``,
    the reduced structure's modes ``(omega^2, phi)``, cached by the matrices' contents (a
    dataset's records of one machine share them; the same arrays a fresh computation gives,
    read-only)."""
    digest = hashlib.sha1()
    for x in (mass, stiffness, np.asarray(boundary, dtype=np.int64)):
        digest.update(np.ascontiguousarray(x).tobytes())
    digest.update(repr((cutoff, modal, mass.shape)).encode())
    key = digest.hexdigest()
    if key not in _BASES:
        if cutoff is None:
            tmat = np.eye(mass.shape[0])
        else:
            tmat = craig_bampton(mass, stiffness, boundary, cutoff_hz=cutoff).transformation
        modes = None
        if modal:
            w2s, phi = scipy.linalg.eigh(tmat.T @ stiffness @ tmat, tmat.T @ mass @ tmat)
            modes = (np.maximum(w2s, 0.0), phi)
        for x in (tmat, *(modes or ())):
            x.setflags(write=False)
        if len(_BASES) >= 8:
            _BASES.pop(next(iter(_BASES)))
        _BASES[key] = (tmat, modes)
    return _BASES[key]


def _rank_two_sum(u: np.ndarray, matrices: list) -> np.ndarray:
    """``sum_j [u_2j, u_2j+1] [[a, b], [b, c]]_j [u_2j, u_2j+1]^T`` of the terms' (a, b, c)."""
    out = np.zeros((u.shape[0], u.shape[0]))
    for j, (a, b, c) in enumerate(matrices):
        x, y = u[:, 2 * j], u[:, 2 * j + 1]
        out += a * np.outer(x, x) + b * (np.outer(x, y) + np.outer(y, x)) + c * np.outer(y, y)
    return out


#: the housing patch that carries a machine's accelerometer, when no [bearing] sets it: a 1 kg
#: mass on a 5 kHz, 5 %-damped mode (gearmon's [bearing] housing defaults)
HOUSING = {"mass": 1.0, "frequency": 5000.0, "damping_ratio": 0.05}


def add_housing(assembly: Assembly, node: int, bearing: Any = None) -> None:
    """The housing patch at ``node`` (x and y only, on its own mode to ground): the
    :data:`HOUSING` values, or a rolling ``bearing``'s housing keys (mass, frequency, damping
    ratio) when the patch carries one.

    References
    ----------
    The ``[bearing]`` table's housing keys
    (:class:`~gearmon.simulator.bearings.bearing.Bearing`).
    """
    mass, freq, zeta = HOUSING["mass"], HOUSING["frequency"], HOUSING["damping_ratio"]
    if bearing is not None:
        mass, freq = bearing.housing_mass_kg, bearing.housing_frequency_hz
        zeta = bearing.housing_damping_ratio
    assembly.add_disc(node, RigidDisc(mass, 0.0, 0.0))
    assembly.fix(node, ["theta_x", "theta_y", "theta_z"])
    k = mass * (2.0 * math.pi * freq) ** 2
    assembly.add_support(node, ["u_x", "u_y"], k, 2.0 * zeta * math.sqrt(k * mass))


def rayleigh_coefficients(zeta: float, f_low: float, f_high: float) -> tuple[float, float]:
    """``(alpha, beta)`` giving damping ratio ``zeta`` at ``f_low`` and ``f_high`` [Hz]:
    ``zeta(w) = alpha / (2 w) + beta w / 2`` (Chopra 2017, sec. 11.4)."""
    w1, w2 = 2 * math.pi * f_low, 2 * math.pi * f_high
    beta = 2.0 * zeta / (w1 + w2)
    return beta * w1 * w2, beta
