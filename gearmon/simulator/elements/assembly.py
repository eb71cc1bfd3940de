"""Assembly: shaft elements, discs and supports into global mass and stiffness matrices.

Nodes are numbered from 0; node ``n``'s DOFs are ``5 n + j`` for ``j`` the index in
:data:`~gearmon.simulator.elements.shaft.DOFS`. A shaft element joins any two nodes (a shaft is a
chain of them); a disc adds its mass at a node; a support is a spring (and dashpot) from a DOF to
ground; a constraint removes DOFs (a clamped end, or DOFs a reduced model does not carry).

References
----------
Friswell, M. I., Penny, J. E. T., Garvey, S. D. & Lees, A. W. (2010). Dynamics of Rotating
Machines. Cambridge University Press, sec. 5.5 (assembly) and 5.7 (supports).
"""

from __future__ import annotations

from collections.abc import Iterable

import numpy as np
import scipy.linalg

from gearmon.errors import ParameterError
from gearmon.simulator.elements.shaft import DOFS, RigidDisc, ShaftElement

__all__ = ["Assembly", "natural_frequencies"]

_N = len(DOFS)


class Assembly:
    """Global matrices of shaft elements, discs and supports over ``n_nodes`` nodes.

    Parameters
    ----------
    n_nodes : int
        Number of nodes (each with the five :data:`~gearmon.simulator.elements.shaft.DOFS`).

    Examples
    --------
    >>> from gearmon.simulator.elements.shaft import ShaftElement
    >>> a = Assembly(3)
    >>> for i in (0, 1):
    ...     a.add_shaft(i, i + 1, ShaftElement(0.1, 0.03))
    >>> a.stiffness().shape, round(float(a.mass().trace() > 0), 0)
    ((15, 15), 1.0)
    """

    def __init__(self, n_nodes: int) -> None:
        if isinstance(n_nodes, bool) or not isinstance(n_nodes, int) or n_nodes < 1:
            raise ParameterError(f"n_nodes must be an integer >= 1, got {n_nodes!r}")
        self.n_nodes = n_nodes
        n = _N * n_nodes
        self._k = np.zeros((n, n))
        self._m = np.zeros((n, n))
        self._c = np.zeros((n, n))
        self.fixed: set[int] = set()

    def dof(self, node: int, name: str) -> int:
        """Global index of DOF ``name`` of ``node``."""
        if not 0 <= node < self.n_nodes:
            raise ParameterError(f"node must be in [0, {self.n_nodes - 1}], got {node!r}")
        if name not in DOFS:
            raise ParameterError(f"DOF must be one of {', '.join(DOFS)}, got {name!r}")
        return _N * node + DOFS.index(name)

    def _node_dofs(self, node: int) -> list[int]:
        self.dof(node, DOFS[0])
        return list(range(_N * node, _N * node + _N))

    def add_shaft(self, node_1: int, node_2: int, element: ShaftElement) -> None:
        """A shaft element from ``node_1`` to ``node_2``."""
        if node_1 == node_2:
            raise ParameterError(f"a shaft element joins two nodes, got {node_1} twice")
        k, m = element.matrices()
        idx = self._node_dofs(node_1) + self._node_dofs(node_2)
        self._k[np.ix_(idx, idx)] += k
        self._m[np.ix_(idx, idx)] += m

    def add_disc(self, node: int, disc: RigidDisc) -> None:
        """A rigid disc at ``node``."""
        idx = self._node_dofs(node)
        self._m[np.ix_(idx, idx)] += disc.mass_matrix()

    def add_support(
        self, node: int, dofs: Iterable[str], stiffness: float, damping: float = 0.0
    ) -> None:
        """A spring [N/m or N m/rad] and dashpot [N s/m] from each DOF in ``dofs`` to ground."""
        if not stiffness >= 0.0 or not damping >= 0.0:
            raise ParameterError(
                f"support stiffness and damping must be >= 0, got {stiffness!r}, {damping!r}"
            )
        for name in dofs:
            i = self.dof(node, name)
            self._k[i, i] += stiffness
            self._c[i, i] += damping

    def fix(self, node: int, dofs: Iterable[str] = DOFS) -> None:
        """Constrain DOFs of ``node`` to zero (removed from the free set)."""
        for name in dofs:
            self.fixed.add(self.dof(node, name))

    @property
    def free(self) -> np.ndarray:
        """Indices of the unconstrained DOFs, ascending."""
        return np.array([i for i in range(_N * self.n_nodes) if i not in self.fixed], dtype=int)

    def stiffness(self) -> np.ndarray:
        """K on the free DOFs."""
        f = self.free
        return self._k[np.ix_(f, f)].copy()

    def mass(self) -> np.ndarray:
        """M on the free DOFs."""
        f = self.free
        return self._m[np.ix_(f, f)].copy()

    def damping(self) -> np.ndarray:
        """The supports' C on the free DOFs (structural damping is the model's choice)."""
        f = self.free
        return self._c[np.ix_(f, f)].copy()


def natural_frequencies(
    mass: np.ndarray, stiffness: np.ndarray, count: int | None = None
) -> tuple[np.ndarray, np.ndarray]:
    """Undamped natural frequencies [Hz] and mass-normalised mode shapes, lowest first.

    Solves K phi = omega^2 M phi (``scipy.linalg.eigh``, generalised symmetric); rigid-body
    modes (omega^2 below 1e-9 of the largest) come out as 0 Hz.

    Parameters
    ----------
    mass, stiffness : numpy.ndarray [shape=(n, n)]
    count : int, optional
        The lowest ``count`` modes only.
    """
    n = mass.shape[0]
    subset = None if count is None else (0, min(int(count), n) - 1)
    w2, phi = scipy.linalg.eigh(stiffness, mass, subset_by_index=subset)
    w2 = np.where(np.abs(w2) < 1e-9 * max(np.abs(w2).max(), 1.0), 0.0, w2)
    if np.any(w2 < 0.0):
        raise ParameterError(f"negative eigenvalue {w2.min():.3g}: the stiffness is not positive")
    return np.sqrt(w2) / (2.0 * np.pi), phi
