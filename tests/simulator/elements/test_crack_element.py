"""The breathing crack in a shaft element: Castigliano's closed form, rigid motions, breathing."""

from __future__ import annotations

import math

import numpy as np
import pytest

from gearmon.errors import ParameterError
from gearmon.simulator.cracks.shaft import ShaftCrack, crack_compliance, shaft_stiffness
from gearmon.simulator.elements.assembly import Assembly
from gearmon.simulator.elements.crack import BreathingCrack
from gearmon.simulator.elements.shaft import ShaftElement

N_EL, SPAN, DIAM = 10, 0.4, 0.05


def _shaft(crack: BreathingCrack, element: int):
    """A simply supported shaft of N_EL elements; the crack's columns on the free DOFs."""
    el = crack.element
    a = Assembly(N_EL + 1)
    for i in range(N_EL):
        a.add_shaft(i, i + 1, el)
    for node in (0, N_EL):
        a.fix(node, ["u_x", "u_y"])
    a.fix(0, ["theta_z"])
    full = np.zeros((5 * (N_EL + 1), 2))
    full[5 * element : 5 * element + 10] = crack.columns()
    return a, full[a.free]


@pytest.mark.parametrize("where", [(6, 0.3), (4, 0.0), (3, 1.0)])
def test_open_crack_adds_castiglianos_flexibility(where):
    """Open crack at x_c, load at the node x_a = 0.16 m of a simply supported 50 mm shaft: the
    extra deflection is c (M(x_c) / P)^2 exactly, in both principal directions (measured to
    1e-12), the same increment as the lumped model's :func:`shaft_stiffness` (which has it from
    the same Castigliano argument on an Euler-Bernoulli shaft)."""
    element, frac = where
    le = SPAN / N_EL
    el = ShaftElement(le, DIAM)
    c_xi, c_eta = crack_compliance(DIAM, 0.4 * DIAM, el.youngs_modulus, el.poisson_ratio)
    crack = BreathingCrack(el, frac * le, c_xi, c_eta)
    a, u = _shaft(crack, element)
    k = a.stiffness()
    xx, xy, yy = crack.increment(math.pi)  # fully open, normal along -y (closed faces +y)
    k_open = k + u @ np.array([[xx, xy], [xy, yy]]) @ u.T
    load_node, x_a = 4, 4 * le
    x_c = (element + frac) * le
    lever = x_a * (SPAN - x_c) / SPAN if x_c >= x_a else x_c * (SPAN - x_a) / SPAN
    for dof, c in (("u_y", c_xi), ("u_x", c_eta)):
        i = int(np.searchsorted(a.free, a.dof(load_node, dof)))
        f = np.zeros(k.shape[0])
        f[i] = 1.0
        extra = np.linalg.solve(k_open, f)[i] - np.linalg.solve(k, f)[i]
        assert extra == pytest.approx(c * lever**2, rel=1e-9)
    section = ShaftCrack(shaft_diameter_mm=DIAM * 1e3, span_mm=SPAN * 1e3, depth_ratio=0.4,
                         gear_position_mm=x_a * 1e3, crack_position_mm=x_c * 1e3)  # fmt: skip
    s = shaft_stiffness(section, el.youngs_modulus, el.poisson_ratio)
    assert 1 / s.open_xi - 1 / s.closed == pytest.approx(c_xi * lever**2, rel=1e-9)


def test_columns_are_free_of_rigid_motion_and_breathing_laws():
    """The open crack removes no stiffness from rigid translations or rotations of the element
    (its columns are orthogonal to them to 1e-12); Mayes & Davies' law is closed at 0 and open
    at pi, period 2 pi; seed 003's cos^2 is closed at 0 and pi (period pi); the term's matrix
    turns with the crack: at phi = pi / 2 (open halfway) the principal directions are x and y
    swapped from phi = 0's."""
    el = ShaftElement(0.05, DIAM)
    crack = BreathingCrack(el, 0.02, 1e-7, 3e-8)
    cols = crack.columns()
    z = np.array([0.0, 0.05])
    for rigid in (
        np.tile([1.0, 0, 0, 0, 0], 2),  # u_x
        np.tile([0, 1.0, 0, 0, 0], 2),  # u_y
        np.concatenate([[z[0], 0, 0, 1.0, 0], [z[1], 0, 0, 1.0, 0]]),  # theta_y: u_x = z theta_y
        np.concatenate([[0, -z[0], 1.0, 0, 0], [0, -z[1], 1.0, 0, 0]]),  # theta_x: u_y = -z theta_x
    ):
        assert np.max(np.abs(rigid @ cols)) < 1e-12 * np.max(np.abs(cols))
    phi = np.array([0.0, math.pi, 2 * math.pi])
    assert crack.closed_fraction(phi) == pytest.approx([1.0, 0.0, 1.0], abs=1e-15)
    cos2 = BreathingCrack(el, 0.02, 1e-7, 3e-8, breathing="cos2")
    assert cos2.closed_fraction(phi) == pytest.approx([1.0, 1.0, 1.0], abs=1e-15)
    assert np.allclose(crack.increment(0.0), 0.0)
    k_xi, k_eta = crack.open_stiffness
    half = crack.increment(math.pi / 2, closed_direction=0.0)  # normal along y, half open
    assert half == pytest.approx([-0.5 * k_eta, 0.0, -0.5 * k_xi], rel=1e-12, abs=1e-12 * k_xi)
    with pytest.raises(ParameterError, match="crack position must be in"):
        BreathingCrack(el, 0.06, 1e-7, 3e-8)
    with pytest.raises(ParameterError, match="crack breathing must be one of"):
        BreathingCrack(el, 0.02, 1e-7, 3e-8, breathing="sine")
