"""Time-varying mesh stiffness of a helical pair by the slice method.

The face width b is cut into ``n_slices`` thin transverse slices of width ``b / n_slices``; each
slice is a spur pair of the transverse section
(:meth:`~gearmon.simulator.geometry.HelicalPair.transverse`: module m_t, pressure angle
alpha_t) whose stiffness comes from the potential energy
engine (:func:`gearmon.simulator.stiffness.mesh.mesh_stiffness`, cracks included). The contact
line lies on the plane of action at the base helix angle beta_b, so the slice at axial position
``z`` (from the face where a tooth enters contact) meets the same phase of the engagement later
by ``z tan(beta_b)`` along the path of contact, a pinion angle ``z tan(beta_b) / r_b1``:

    k_i(theta) = k_slice(theta - z_i tan(beta_b) / r_b1),   k_total(theta) = sum_i k_i(theta).

``k_total`` is the stiffness in the transverse plane (transverse load along the transverse line of
action per transverse deflection), the quantity ISO 6336-1's c_gamma b states and the torsional
dynamics needs. The tooth force acts along the normal n to the tooth surface on the plane of
action, inclined by beta_b to the transverse plane: a mesh element along n with the slice
stiffness ``k_i / cos^2(beta_b)`` (:attr:`HelicalMeshStiffness.k_normal`) and the projection
``cos(beta_b)`` onto the transverse line of action stores the same energy, so pure torsion sees
``k_total`` exactly and the axial force is ``F_t tan(beta_b)``. The element's moments
``sum k_i z_i`` and ``sum k_i z_i^2`` keep the moving load centre (the tilting moments), which a
single spring at mid-face would lose.

Checked (tests): at beta = 0 the slices sum to the spur TVMS to 1e-9, cracks included; at an
overlap ratio of 1 the healthy TVMS is flat within the midpoint rule's error (the ripple falls
as 1 / n_slices); k_mean against ISO 6336-1 c_gamma b at beta = 0 and 8 deg.

A crack spans a range of the face (``crack_span``, fractions of b from the entry face): the
slices whose centres lie in it carry it; the others are healthy. Slices with the same cracks are
evaluated in one call, so a healthy pair costs one spur evaluation at ``n_slices`` times the
angles.

References
----------
Wan, Z., Cao, H., Zi, Y., He, W. & Chen, Y. (2015). Mesh stiffness calculation using an
accumulated integral potential energy method and dynamic analysis of helical gears. Mech. Mach.
Theory 92, 447-463. doi:10.1016/j.mechmachtheory.2015.06.011
Feng, M., Ma, H., Li, Z., Wang, Q. & Wen, B. (2018). An improved analytical method for
calculating time-varying mesh stiffness of helical gears. Meccanica 53, 1131-1145.
doi:10.1007/s11012-017-0746-6
ISO 6336-1:2006, Clause 9; ISO 21771:2007 (helical geometry).
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Iterable, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from gearmon.core.kinematics import WHEELS, hunting_period_revolutions
from gearmon.errors import ParameterError
from gearmon.simulator.geometry import HelicalPair
from gearmon.simulator.sections import CALIBRATIONS, StiffnessOptions
from gearmon.simulator.stiffness.iso6336 import iso6336_stiffness
from gearmon.simulator.stiffness.mesh import mesh_stiffness
from gearmon.simulator.stiffness.table import PiecewiseTVMS, tvms_table

__all__ = [
    "HelicalCrackReport",
    "HelicalMeshStiffness",
    "HelicalTVMS",
    "helical_mesh_stiffness",
    "helical_tvms_table",
]


@dataclass(frozen=True)
class HelicalCrackReport:
    """Where one crack sits on the face and what it costs.

    Attributes
    ----------
    gear : {"pinion", "gear"}
    tooth : int
    span : tuple of float
        The crack's range of the face, fractions of b from the entry face.
    slices : tuple of int
        The slices that carry it.
    loss_mean : float
        Loss of k_mean against the healthy pair [%] (all cracks present).
    """

    gear: str
    tooth: int
    span: tuple[float, float]
    slices: tuple[int, ...]
    loss_mean: float


@dataclass(frozen=True)
class HelicalMeshStiffness:
    """TVMS of a helical pair at the requested pinion angles, per slice and summed.

    Attributes
    ----------
    angle : ndarray, shape (n,)
        Pinion angles [rad]; 0 = pinion tooth 0 entering contact at the entry face.
    k_total : ndarray, shape (n,)
        Transverse-plane mesh stiffness, the sum of the slices [N/m].
    k_slices : ndarray, shape (n_slices, n)
        Each slice's transverse stiffness [N/m].
    slice_z : ndarray, shape (n_slices,)
        Axial position of each slice's centre from the entry face [m].
    base_helix_angle : float
        beta_b [rad].
    k_mean, k_min, k_max : float
        Mean over the averaging period (exact: each slice's own mean) and the least and largest
        total on a grid of ``points_per_mesh`` angles per mesh cycle plus both sides of every
        slice's contact entry and exit, where the total jumps [N/m].
    averaging_revolutions : int
        Pinion revolutions the summary covers.
    transverse_contact_ratio, overlap_ratio, total_contact_ratio : float
        eps_alpha, eps_beta, eps_gamma [-].
    calibration_factor : float
        ``c_gamma b / k_mean(healthy)`` with ``calibration="iso6336"``, else 1.
    cracks : tuple of HelicalCrackReport
    options : dict
        ``n_slices`` and the spur engine's options.
    """

    angle: np.ndarray
    k_total: np.ndarray
    k_slices: np.ndarray
    slice_z: np.ndarray
    base_helix_angle: float
    k_mean: float
    k_min: float
    k_max: float
    averaging_revolutions: int
    transverse_contact_ratio: float
    overlap_ratio: float
    total_contact_ratio: float
    calibration_factor: float = 1.0
    cracks: tuple[HelicalCrackReport, ...] = ()
    options: dict[str, Any] = field(default_factory=dict)

    @property
    def moment_1(self) -> np.ndarray:
        """``sum_i k_i z_i`` [N]: the first moment of the slice stiffnesses about the entry face."""
        return self.slice_z @ self.k_slices

    @property
    def moment_2(self) -> np.ndarray:
        """``sum_i k_i z_i^2`` [N m]."""
        return (self.slice_z**2) @ self.k_slices

    @property
    def load_centre(self) -> np.ndarray:
        """Axial position of the mesh force's line of action, ``sum k_i z_i / sum k_i`` [m]."""
        with np.errstate(invalid="ignore", divide="ignore"):
            return self.moment_1 / self.k_total

    @property
    def k_normal(self) -> np.ndarray:
        """Stiffness along the normal to the tooth surface, ``k_total / cos^2(beta_b)`` [N/m]."""
        return self.k_total / math.cos(self.base_helix_angle) ** 2

    @property
    def peak_to_peak(self) -> float:
        """``(k_max - k_min) / k_mean`` [-]."""
        return (self.k_max - self.k_min) / self.k_mean


def _spans(cracks: Sequence[Any], crack_span: Sequence[Sequence[float]] | None) -> list[tuple]:
    if crack_span is None:
        return [(0.0, 1.0)] * len(cracks)
    spans = list(crack_span)
    if len(spans) != len(cracks):
        raise ParameterError(
            f"crack_span must give one (start, end) per crack ({len(cracks)}), got {len(spans)}"
        )
    out = []
    for i, sp in enumerate(spans):
        try:
            lo, hi = (float(v) for v in sp)
        except (TypeError, ValueError):
            raise ParameterError(
                f"crack_span[{i}] must be (start, end) fractions of the face width, got {sp!r}"
            ) from None
        if not (0.0 <= lo < hi <= 1.0):
            raise ParameterError(
                f"crack_span[{i}] must satisfy 0 <= start < end <= 1, got ({lo:g}, {hi:g})"
            )
        out.append((lo, hi))
    return out


def _affected_cycles(
    teeth: tuple[int, int], cracked: Iterable[tuple[int, int]], revs: int, reach: int
) -> np.ndarray:
    """Mesh cycles in ``revs`` pinion revolutions during which a cracked tooth may be in
    contact on some slice (engagement ``e`` is in contact from cycle ``e`` to ``e + reach``)."""
    n_cycles = teeth[0] * revs
    cycles = np.arange(n_cycles)
    hit = np.zeros(n_cycles, dtype=bool)
    for j in range(reach + 1):
        e = cycles - j
        for gi, tooth in cracked:
            hit |= np.mod(e, teeth[gi]) == tooth
    return cycles[hit]


def _cycle_nodes(shift: np.ndarray, t: float, eps_alpha: float, ppm: int) -> np.ndarray:
    """Pinion angles over one mesh cycle [0, t) where the total is sampled for its extremes: a
    uniform grid at half-step offsets and both sides of every slice's contact entry and exit
    (the total jumps there; a grid commensurate with the slice shifts would miss the ripple)."""
    grid = (np.arange(ppm) + 0.5) * (t / ppm)
    steps = np.concatenate([shift, shift + eps_alpha * t]) % t
    d = 1e-9 * t
    return np.sort(np.concatenate([grid, (steps - d) % t, (steps + d) % t]))


def helical_mesh_stiffness(
    pair: HelicalPair,
    angles: Iterable[float] | np.ndarray,
    *,
    n_slices: int = 50,
    cracks: Sequence[Any] = (),
    crack_span: Sequence[Sequence[float]] | None = None,
    method: str = "B",
    calibration: str = "none",
    coupling: bool = False,
    load: float | None = None,
    points_per_mesh: int = 100,
    **options: Any,
) -> HelicalMeshStiffness:
    """Time-varying mesh stiffness of a helical pair: the slice method.

    Parameters
    ----------
    pair : HelicalPair
        The helical pair.
    angles : array_like, shape (n,)
        Pinion angles [rad].
    n_slices : int
        Transverse slices across the face width; default 50 (the ripple of the healthy TVMS at
        an overlap ratio of 1 is then below 2 % of the mean, see the module docstring).
    cracks : sequence of Crack
        Tooth-root cracks (the spur engine's; each on a range of slices).
    crack_span : sequence of (float, float), optional
        Per crack, the part of the face it covers, fractions of b from the entry face; default
        the whole face.
    method, coupling : as :func:`gearmon.simulator.stiffness.mesh.mesh_stiffness`
    calibration : {"none", "iso6336"}
        ``"iso6336"`` scales everything by ``c_gamma b / k_mean(healthy)`` of the helical pair.
    load : float, optional
        Tangential load [N] for the ISO low-load correction.
    points_per_mesh : int
        Summary grid per mesh cycle, and the spur engine's.
    **options
        Further options of the spur engine (``plane``, ``theta_f``, ``u_f``, ``n_gauss``,
        ``min_panels``).

    Returns
    -------
    HelicalMeshStiffness

    References
    ----------
    Wan et al. (2015); Feng et al. (2018); ISO 6336-1:2006 (see the module docstring).

    Examples
    --------
    >>> p = HelicalPair(normal_module_mm=1.5, teeth=(36, 90), face_width_mm=12.0,
    ...                 helix_angle_deg=0.0, bore_diameter_mm=(16.7, 41.8), poisson_ratio=0.289)
    >>> r = helical_mesh_stiffness(p, [0.0, 0.05], n_slices=10)
    >>> round(r.k_mean / 1e8, 3), r.overlap_ratio
    (2.393, 0.0)
    """
    if isinstance(n_slices, bool) or int(n_slices) != n_slices or n_slices < 1:
        raise ParameterError(f"n_slices must be an integer >= 1, got {n_slices!r}")
    if calibration not in CALIBRATIONS:
        raise ParameterError(
            f"calibration must be one of {', '.join(CALIBRATIONS)}, got {calibration!r}"
        )
    n = int(n_slices)
    theta = np.asarray(angles, dtype=float).ravel()
    if not np.all(np.isfinite(theta)):
        raise ParameterError("angles must be finite numbers [rad], got nan or inf")
    cracks = tuple(cracks)
    spans = _spans(cracks, crack_span)
    b = pair.face_width
    z = (np.arange(n) + 0.5) * b / n
    slice_pair = pair.transverse(face_width_mm=pair.face_width_mm / n)
    shift = z * math.tan(pair.base_helix_angle) / slice_pair.gear(0).rb  # [rad]
    t = slice_pair.mesh_period
    ppm = int(points_per_mesh)
    spur = {"method": method, "coupling": coupling, "points_per_mesh": ppm, **options}

    # slices grouped by the cracks they carry
    groups: dict[tuple[int, ...], list[int]] = {}
    for j in range(n):
        key = tuple(i for i, (lo, hi) in enumerate(spans) if lo * b <= z[j] < hi * b)
        groups.setdefault(key, []).append(j)
    for i, (lo, hi) in enumerate(spans):
        if not any(i in key for key in groups):
            raise ParameterError(
                f"crack_span[{i}] ({lo:g}, {hi:g}) holds no slice centre with n_slices {n}: "
                "widen it or add slices"
            )
    cracked = {(WHEELS.index(c.gear), int(c.tooth)) for c in cracks}
    revs = hunting_period_revolutions(pair.teeth) if any(g == 1 for g, _ in cracked) else 1
    reach = math.ceil(pair.total_contact_ratio) + 1
    affected = _affected_cycles(pair.teeth, cracked, revs, reach)
    n_cycles = pair.teeth[0] * revs
    nodes = _cycle_nodes(shift, t, slice_pair.contact_ratio, ppm)
    grid = (affected[:, None] * t + nodes[None, :]).ravel()

    k_slices = np.zeros((n, theta.size))
    n_nodes = nodes.size
    healthy_cycle = np.zeros(n_nodes)  # the healthy total over one cycle
    grid_total = np.zeros(grid.size)
    k_mean = 0.0
    healthy_slice_mean = None
    for key, members in groups.items():
        idx = np.array(members)
        sh = shift[idx][:, None]
        parts = [(theta[None, :] - sh).ravel(), (nodes[None, :] - sh).ravel()]
        if key:
            parts.append((grid[None, :] - sh).ravel())
        r = mesh_stiffness(
            slice_pair, np.concatenate(parts), cracks=[cracks[i] for i in key], **spur
        )
        m = idx.size
        k_slices[idx] = r.k_total[: m * theta.size].reshape(m, theta.size)
        rest = r.k_total[m * theta.size :]
        cycle = rest[: m * n_nodes].reshape(m, n_nodes).sum(axis=0)
        if key:
            grid_total += rest[m * n_nodes :].reshape(m, grid.size).sum(axis=0)
        else:
            healthy_cycle += cycle
            grid_total += np.tile(cycle, affected.size)
            healthy_slice_mean = r.k_mean
        k_mean += m * r.k_mean
    if healthy_slice_mean is None or len(groups) > 1:
        # the healthy slice over one cycle (all slices), for the unaffected cycles and the
        # calibration; cheap beside the cracked groups
        h = mesh_stiffness(slice_pair, (nodes[None, :] - shift[:, None]).ravel(), **spur)
        healthy_cycle = h.k_total.reshape(n, n_nodes).sum(axis=0)
        healthy_slice_mean = h.k_mean
    healthy_mean = n * healthy_slice_mean
    totals = [grid_total] if affected.size else []
    if affected.size < n_cycles:
        totals.append(healthy_cycle)
    all_totals = np.concatenate(totals)

    factor = 1.0
    if calibration == "iso6336":
        factor = iso6336_stiffness(pair, load=load).k_mean / healthy_mean
    reports = tuple(
        HelicalCrackReport(
            gear=c.gear,
            tooth=int(c.tooth),
            span=spans[i],
            slices=tuple(j for key, mem in groups.items() if i in key for j in mem),
            loss_mean=100.0 * (1.0 - k_mean / healthy_mean),
        )
        for i, c in enumerate(cracks)
    )
    return HelicalMeshStiffness(
        angle=theta,
        k_total=factor * k_slices.sum(axis=0),
        k_slices=factor * k_slices,
        slice_z=z,
        base_helix_angle=pair.base_helix_angle,
        k_mean=factor * k_mean,
        k_min=factor * float(all_totals.min()),
        k_max=factor * float(all_totals.max()),
        averaging_revolutions=revs,
        transverse_contact_ratio=pair.transverse_contact_ratio,
        overlap_ratio=pair.overlap_ratio,
        total_contact_ratio=pair.total_contact_ratio,
        calibration_factor=factor,
        cracks=reports,
        options={"n_slices": n, **spur, "calibration": calibration},
    )


@dataclass(frozen=True)
class HelicalTVMS:
    """A helical mesh's slice sums over the pinion angle, as the dynamics sees them.

    Three :class:`~gearmon.simulator.stiffness.table.PiecewiseTVMS` tables with the same breaks
    (every slice's contact switches) and period: the transverse total ``sum k_i`` [N/m] and its
    first and second moments about the entry face ``sum k_i z_i`` [N] and ``sum k_i z_i^2``
    [N m] (positive, so they are tables of the same kind), from which a mesh element takes its
    moments about the mesh plane
    (:meth:`gearmon.simulator.elements.mesh.GearMesh.stiffness_matrix`).

    Attributes
    ----------
    total, moment_1, moment_2 : PiecewiseTVMS
    slice_z : ndarray
        Slice centres from the entry face [m].
    calibration_factor : float
        The ISO 6336 scale applied (1 without calibration).
    """

    total: PiecewiseTVMS
    moment_1: PiecewiseTVMS
    moment_2: PiecewiseTVMS
    slice_z: np.ndarray
    calibration_factor: float = 1.0


def helical_tvms_table(
    pair: HelicalPair,
    options: StiffnessOptions | None = None,
    cracks: Sequence[Any] = (),
    *,
    n_slices: int = 50,
    tangential_load: float | None = None,
    n_samples: int = 9,
) -> HelicalTVMS:
    """The slice TVMS of ``pair`` and its moments, tabulated between every slice's switches.

    Each slice is the transverse spur pair of width b / n (its own table,
    :func:`~gearmon.simulator.stiffness.table.tvms_table`, cracks across the whole face) shifted
    by ``z_i tan(beta_b) / r_b1`` in pinion angle, as in :func:`helical_mesh_stiffness`; the sums
    are sampled at ``n_samples`` angles across each segment between consecutive switches of any
    slice, within which every slice is smooth, so a step grid split at the breaks sees each
    slice's jump at its own angle.

    Parameters
    ----------
    pair : HelicalPair
    options : StiffnessOptions, optional
        The ``[stiffness]`` table; ``calibration = "iso6336"`` scales the three tables by
        ``c_gamma b / k_mean`` of the helical pair (ISO 6336-1 extended to helical gears).
    cracks : sequence of Crack
        Tooth-root cracks across the whole face.
    n_slices : int
        Slices; default 50.
    tangential_load : float, optional
        Nominal tangential load [N] for ISO 6336's low-load correction.
    n_samples : int
        Samples per segment (the segments are a fraction 1 / (2 n) of a mesh cycle or less).

    Returns
    -------
    HelicalTVMS

    References
    ----------
    See the module docstring.
    """
    if isinstance(n_slices, bool) or int(n_slices) != n_slices or n_slices < 1:
        raise ParameterError(f"n_slices must be an integer >= 1, got {n_slices!r}")
    opts = options if options is not None else StiffnessOptions()
    raw = dataclasses.replace(opts, calibration="none")
    n = int(n_slices)
    b = pair.face_width
    z = (np.arange(n) + 0.5) * b / n
    slice_pair = pair.transverse(face_width_mm=pair.face_width_mm / n)
    shift = z * math.tan(pair.base_helix_angle) / slice_pair.gear(0).rb
    table = tvms_table(slice_pair, raw, tuple(cracks))
    period = table.period
    # every slice's switches over the period, shifted to its place on the face
    brk = ((table.breaks[None, :] + shift[:, None]) % period).ravel()
    brk = np.unique(np.concatenate([[0.0], brk]))
    keep = np.concatenate([[True], np.diff(brk) > 1e-12 * period])
    brk = brk[keep]
    if period - brk[-1] <= 1e-12 * period:
        brk = brk[:-1]
    ends = np.append(brk[1:], period)
    mid = 0.5 * (brk + ends)
    u = np.linspace(0.0, 1.0, int(n_samples))
    theta = brk[:, None] + (ends - brk)[:, None] * u[None, :]
    s0 = np.zeros_like(theta)
    s1 = np.zeros_like(theta)
    s2 = np.zeros_like(theta)
    for i in range(n):
        seg = table.segment(mid - shift[i])
        k = table.evaluate(theta - shift[i], seg[:, None])
        s0 += k
        s1 += z[i] * k
        s2 += z[i] ** 2 * k
    factor = 1.0
    if opts.calibration == "iso6336":  # against the healthy pair's mean
        healthy = tvms_table(slice_pair, raw) if cracks else table
        factor = iso6336_stiffness(pair, load=tangential_load).k_mean / (n * healthy.mean())
    return HelicalTVMS(
        total=PiecewiseTVMS(period=period, breaks=brk, values=factor * s0),
        moment_1=PiecewiseTVMS(period=period, breaks=brk, values=factor * s1),
        moment_2=PiecewiseTVMS(period=period, breaks=brk, values=factor * s2),
        slice_z=z,
        calibration_factor=factor,
    )
