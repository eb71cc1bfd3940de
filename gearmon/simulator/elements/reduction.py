"""Craig-Bampton reduction: keep the boundary DOFs, represent the rest by its fixed-boundary modes.

The DOFs are split into boundary b (where meshes, bearings, sensors and imposed motions act)
and interior i. With the boundary held, the interior's modes Phi_i (K_ii Phi = M_ii Phi
Omega^2) up to a cut-off, and its static response to unit boundary motions Psi = -K_ii^-1 K_ib,
give the transformation x = T [x_b; q], T = [[I, 0], [Psi, Phi_i]]; the reduced matrices are
T^T M T and T^T K T. It is exact for static boundary loads and keeps the modes well below the
cut-off (Craig & Bampton 1968): the rule the drivetrain uses is a cut-off of max(3 x the
highest mesh frequency, fs / 2), so the step size follows the highest retained mode, not the
shaft elements' shear modes near 60 kHz.

References
----------
Craig, R. R. & Bampton, M. C. C. (1968). Coupling of substructures for dynamic analyses. AIAA J.
6(7), 1313-1319. doi:10.2514/3.4741
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import scipy.linalg

from gearmon.errors import ParameterError

__all__ = ["CraigBampton", "craig_bampton"]


@dataclass(frozen=True)
class CraigBampton:
    """A reduced model.

    Attributes
    ----------
    mass, stiffness : numpy.ndarray [shape=(n_b + n_q, n_b + n_q)]
        Reduced matrices, the boundary DOFs first, then the modal coordinates.
    transformation : numpy.ndarray [shape=(n, n_b + n_q)]
        x (all DOFs, original order) = T @ reduced coordinates.
    boundary : numpy.ndarray
        The boundary DOFs (indices into the full model).
    interior_frequencies_hz : numpy.ndarray
        The fixed-boundary interior modes kept [Hz].
    """

    mass: np.ndarray
    stiffness: np.ndarray
    transformation: np.ndarray
    boundary: np.ndarray
    interior_frequencies_hz: np.ndarray


def craig_bampton(
    mass: np.ndarray,
    stiffness: np.ndarray,
    boundary: Sequence[int],
    *,
    cutoff_hz: float | None = None,
    modes: int | None = None,
) -> CraigBampton:
    """Reduce (M, K) to the ``boundary`` DOFs plus the interior modes below ``cutoff_hz`` (or the
    lowest ``modes`` of them; one of the two).

    References
    ----------
    Craig & Bampton (1968).
    """
    n = mass.shape[0]
    b = np.unique(np.asarray(boundary, dtype=int))
    if b.size == 0 or b.min() < 0 or b.max() >= n:
        raise ParameterError(f"boundary DOFs must be in [0, {n - 1}], got {list(boundary)!r}")
    if (cutoff_hz is None) == (modes is None):
        raise ParameterError("craig_bampton takes one of cutoff_hz and modes")
    i = np.setdiff1d(np.arange(n), b)
    kii, kib = stiffness[np.ix_(i, i)], stiffness[np.ix_(i, b)]
    mii = mass[np.ix_(i, i)]
    psi = -scipy.linalg.solve(kii, kib, assume_a="sym")
    w2, phi = scipy.linalg.eigh(kii, mii)
    f = np.sqrt(np.maximum(w2, 0.0)) / (2.0 * np.pi)
    keep = np.arange(int(modes)) if modes is not None else np.flatnonzero(f <= cutoff_hz)
    phi = phi[:, keep]
    t = np.zeros((n, b.size + keep.size))
    t[b, : b.size] = np.eye(b.size)
    t[np.ix_(i, np.arange(b.size))] = psi
    t[np.ix_(i, np.arange(b.size, b.size + keep.size))] = phi
    return CraigBampton(
        mass=t.T @ mass @ t,
        stiffness=t.T @ stiffness @ t,
        transformation=t,
        boundary=b,
        interior_frequencies_hz=f[keep],
    )
