"""The breathing transverse crack inside a shaft element: a rank-2 stiffness term.

A straight-fronted crack at ``s`` from node 1 of a Timoshenko element of length L adds a local
rotational compliance in bending, ``c_xi`` about the axis parallel to its front (the bending that
opens it) and ``c_eta`` about the perpendicular axis (Dimarogonas & Papadopoulos 1983; the values
come from :func:`gearmon.simulator.cracks.shaft.crack_compliance`). In one bending plane, with
node 1 clamped and the end loads (V, M) at node 2, the moment at the crack is ``M + V (L - s)``,
so by Castigliano the crack adds ``c g g^T`` to the end flexibility ``G_0`` with
``g = (L - s, 1)`` (node 2 translation and rotation per unit crack rotation). The element's
stiffness ``T G_0^-1 T^T`` (T the equilibrium of the end loads) becomes
``T (G_0 + c g g^T)^-1 T^T``, by Sherman-Morrison

    K_open = K - kappa a a^T,   a = K[:, node 2] g,   kappa = c / (1 + c g^T K_22 g),

exact for the element's own static shape functions (which the Timoshenko element's are), and
rigid-body free (``a`` is orthogonal to the rigid motions since K annihilates them). This is
the cracked-element stiffness of Papadopoulos (2008) and Sinou & Lees (2005) in closed form.

Breathing: the crack normal turns with the shaft, at ``psi(t)`` in the fixed x-y frame; the
plane of bending along ``d = (cos psi, sin psi)`` sees ``a_d = cos psi a_x + sin psi a_y`` (a_x,
a_y: the plane vector in the x-z and y-z planes' DOFs). With the closed fraction ``f(phi)``
(:meth:`BreathingCrack.closed_fraction`: Mayes & Davies' ``cos^2(phi / 2)``, open once per
revolution, or seed 003's ``cos^2 phi``, twice) the element's stiffness is

    K(t) = K - (1 - f) [kappa_xi a_d a_d^T + kappa_eta a_p a_p^T],   a_p = -sin psi a_x + cos psi a_y,

a rank-2 term on the columns ``[a_x, a_y]`` with the 2 x 2 matrix
``-(1 - f) [kappa_xi (c^2, cs, s^2) + kappa_eta (s^2, -cs, c^2)]`` (entries xx, xy, yy): the term
the assembly engine (:class:`~gearmon.simulator.dynamics.newmark.problem.LowRankProblem`) takes.

References
----------
Dimarogonas, A. D. & Papadopoulos, C. A. (1983). Vibration of cracked shafts in bending. J. Sound
Vib. 91(4), 583-593. doi:10.1016/0022-460X(83)90834-9
Papadopoulos, C. A. (2008). The strain energy release approach for modeling cracks in rotors.
Mech. Syst. Signal Process. 22(4), 763-789. doi:10.1016/j.ymssp.2007.11.009
Sinou, J.-J. & Lees, A. W. (2005). The influence of cracks in rotating shafts. J. Sound Vib.
285(4-5), 1015-1037. doi:10.1016/j.jsv.2004.09.008
Mayes, I. W. & Davies, W. G. R. (1984). J. Vib. Acoust. Stress Reliab. Des. 106(1), 139-145.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from gearmon.errors import ParameterError
from gearmon.simulator.cracks.shaft import BREATHING_LAWS, closed_fraction, principal_to_fixed
from gearmon.simulator.elements.shaft import ShaftElement

__all__ = ["BreathingCrack"]
# the element DOFs of the x-z plane (u_x, theta_y) and the y-z plane (u_y, theta_x), and the
# signs that turn the plane's slopes into those rotations (:meth:`ShaftElement.matrices`)
_PLANES = (([0, 3, 5, 8], 1.0), ([1, 2, 6, 7], -1.0))


@dataclass(frozen=True)
class BreathingCrack:
    """A breathing crack at ``position`` from node 1 of ``element``.

    Parameters
    ----------
    element : ShaftElement
        The uncracked element (its matrices stay in the assembly).
    position : float
        Distance of the crack from the element's node 1 [m], in [0, L].
    compliance_xi, compliance_eta : float
        Local bending compliances of the open crack [rad/(N m)]: about the axis parallel to
        its front, and perpendicular (:func:`gearmon.simulator.cracks.shaft.crack_compliance`).
    breathing : {"mayes_davies", "cos2"}
        The closed fraction's law.
    """

    element: ShaftElement
    position: float
    compliance_xi: float
    compliance_eta: float
    breathing: str = "mayes_davies"

    def __post_init__(self) -> None:
        if not 0.0 <= self.position <= self.element.length:
            raise ParameterError(
                f"crack position must be in [0, {self.element.length:g}] m (the element), got "
                f"{self.position!r}"
            )
        for name in ("compliance_xi", "compliance_eta"):
            v = getattr(self, name)
            if not (math.isfinite(v) and v >= 0.0):
                raise ParameterError(f"crack {name} must be >= 0 rad/(N m), got {v!r}")
        if self.breathing not in BREATHING_LAWS:
            raise ParameterError(
                f"crack breathing must be one of {', '.join(BREATHING_LAWS)}, got "
                f"{self.breathing!r}"
            )

    def _plane(self) -> tuple[np.ndarray, np.ndarray]:
        """``(a, g^T K_22 g)`` in one bending plane's DOFs (w_1, w_1', w_2, w_2')."""
        kb, _ = self.element._plane()
        g = np.array([self.element.length - self.position, 1.0])
        return kb[:, 2:4] @ g, float(g @ kb[2:4, 2:4] @ g)

    def columns(self) -> np.ndarray:
        """``[a_x, a_y]`` on the element's ten DOFs (node 1's then node 2's) [N, N m per rad]."""
        a, _ = self._plane()
        out = np.zeros((10, 2))
        for j, (idx, sign) in enumerate(_PLANES):
            out[idx, j] = np.array([1.0, sign, 1.0, sign]) * a
        return out

    @property
    def open_stiffness(self) -> tuple[float, float]:
        """``(kappa_xi, kappa_eta)`` [rad/(N m)]: the open crack removes ``kappa a a^T`` from the
        element's stiffness in each principal direction."""
        _, gkg = self._plane()
        return tuple(c / (1.0 + c * gkg) for c in (self.compliance_xi, self.compliance_eta))

    def closed_fraction(self, phi: np.ndarray) -> np.ndarray:
        """f(phi) in [0, 1], phi = 0 closed (:func:`~gearmon.simulator.cracks.shaft.closed_fraction`
        of its law)."""
        return closed_fraction(self.breathing, phi)

    def increment(self, phi: np.ndarray, closed_direction: float = 0.5 * math.pi) -> np.ndarray:
        """The term's 2 x 2 matrix (xx, xy, yy) over :meth:`columns` at crack angles ``phi``
        [rad] (shape (..., 3)).

        ``phi`` counts the crack's turn from its closed position, in the sense of the x-y frame
        (a shaft spinning about -z turns it negatively); there the crack normal points along
        ``closed_direction`` [rad from x]: the compressed side of the static bending, the
        direction the mesh force on the gear pushes away from (pi/2 for the lumped pair's line
        of action +y, :class:`gearmon.simulator.cracks.shaft.ShaftStiffness`).
        """
        phi = np.asarray(phi, dtype=float)
        k_xi, k_eta = self.open_stiffness
        w = -(1.0 - self.closed_fraction(phi))
        return principal_to_fixed(w * k_xi, w * k_eta, phi + closed_direction)
