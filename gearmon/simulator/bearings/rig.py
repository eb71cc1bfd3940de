"""A bearing test rig: journal mass on the nonlinear bearing, bearing in a housing mode.

Four DOF q = (x_s, y_s, x_h, y_h): the journal (shaft mass m_s, under a constant radial load) sits
in the bearing, whose outer race is the housing, a mass m_h on a spring and damper to ground tuned
to ``housing_frequency_hz`` (Sawalhi & Randall 2008 add such a resonance so that the bearing
impulses reach the transducer through a band that envelope analysis can demodulate). Integrated by
Newmark's average-acceleration rule with Newton iterations on the bearing force, in a compiled
loop that calls :mod:`gearmon.simulator.bearings.kernel` as the gear model's kernels do.

It is the bearing alone (no gears): a check of the kernel in a Newmark/Newton loop, of the
measurement path (housing acceleration), and of the cost per step.

References
----------
Newmark, N. M. (1959). A method of computation for structural dynamics. J. Eng. Mech. Div.
ASCE 85(EM3), 67-94.
Sawalhi, N. & Randall, R. B. (2008). MSSP 22(8), 1924-1951, part I (housing resonance).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numba import njit

from gearmon.errors import SimulationError, check_positive
from gearmon.simulator import jit_cache
from gearmon.simulator.bearings import kernel as bk
from gearmon.simulator.bearings.arrays import kernel_arrays
from gearmon.simulator.bearings.bearing import Bearing
from gearmon.simulator.bearings.statics import static_equilibrium

__all__ = [
    "RigResponse",
    "simulate_bearing_rig",
]

jit_cache.guard(__file__, bk.__file__)  # the rig's kernels call the bearing kernel's functions


@dataclass(frozen=True)
class RigResponse:
    """Response of :func:`simulate_bearing_rig` at the internal rate.

    Attributes
    ----------
    fs : float
        Sample rate [Hz] (the integration rate).
    displacement : ndarray, shape (n, 4)
        (x_s, y_s, x_h, y_h) [m].
    housing_acceleration : ndarray, shape (n, 2)
        Housing acceleration (x, y) [m/s^2], the sensor ``pinion_housing``.
    newton_iterations : ndarray, shape (n,)
        Newton iterations of each step.
    params, jitter : ndarray
        The kernel arrays used.
    damping : float
        The bearing damping c_b used [N s/m].
    radial_stiffness : float
        Tangent radial stiffness of the healthy bearing at the load [N/m].
    initial_state : ndarray, shape (4,)
        q at t = 0 [m] (velocities and accelerations start at zero).
    """

    fs: float
    displacement: np.ndarray
    housing_acceleration: np.ndarray
    newton_iterations: np.ndarray
    params: np.ndarray
    jitter: np.ndarray
    damping: float
    radial_stiffness: float
    initial_state: np.ndarray


def simulate_bearing_rig(
    bearing: Bearing,
    *,
    shaft_hz: float,
    radial_load: float,
    duration: float,
    fs: float,
    journal_mass_kg: float = 0.5,
    journal_offset: tuple[float, float] = (0.0, 0.0),
    rng=None,
) -> RigResponse:
    """Simulate the journal-bearing-housing rig at a constant shaft speed.

    Parameters
    ----------
    bearing : Bearing
        The bearing (with its housing mode and, optionally, a defect).
    shaft_hz : float
        Shaft speed [Hz].
    radial_load : float
        Constant load on the journal along -y [N].
    duration : float
        Simulated time [s].
    fs : float
        Integration rate [Hz]; at least 10 steps per housing period.
    journal_mass_kg : float
        Mass of the journal [kg]; default 0.5 (about the seed pinion's disc mass).
    journal_offset : tuple of float
        Initial displacement of the journal from its static equilibrium [m] (a free-vibration
        start for tests); default none.
    rng : numpy.random.Generator, int or None
        Seed of the element jitter.

    Returns
    -------
    RigResponse

    References
    ----------
    Newmark (1959); Sawalhi & Randall (2008), part I.
    """
    check_positive("shaft_hz [Hz]", shaft_hz)
    check_positive("radial_load [N]", radial_load)
    check_positive("duration [s]", duration)
    check_positive("journal_mass_kg", journal_mass_kg)
    if check_positive("fs [Hz]", fs) < 10.0 * bearing.housing_frequency_hz:
        raise SimulationError(
            f"rig fs must be >= 10 x housing_frequency_hz ({10 * bearing.housing_frequency_hz:.6g}"
            f" Hz), got {fs:.6g}"
        )
    n = round(duration * fs)
    h = 1.0 / fs
    theta = 2.0 * math.pi * shaft_hz * h * np.arange(n + 1)
    ka = kernel_arrays(bearing, shaft_angle_end=theta[-1], radial_load=radial_load, rng=rng)
    eq = static_equilibrium(ka.params, radial_load, shaft_angle=0.0, jitter=ka.jitter)
    kh, ch, mh = bearing.housing_stiffness, bearing.housing_damping, bearing.housing_mass_kg
    q0 = np.empty(4)
    q0[2:] = np.array([0.0, -radial_load]) / kh
    q0[:2] = q0[2:] + eq.displacement + np.asarray(journal_offset, dtype=float)
    q = np.empty((n + 1, 4))
    acc = np.empty((n + 1, 2))
    iters = np.zeros(n + 1, dtype=np.int64)
    ok = _rig_nb(
        theta, h, journal_mass_kg, mh, kh, ch, -radial_load, ka.params, ka.jitter, q0, q, acc, iters
    )
    if ok <= n:
        raise SimulationError(f"bearing rig Newton diverged at step {ok} (t = {ok * h:.6g} s)")
    return RigResponse(
        fs=fs,
        displacement=q,
        housing_acceleration=acc,
        newton_iterations=iters,
        params=ka.params,
        jitter=ka.jitter,
        damping=float(ka.damping),
        radial_stiffness=float(ka.radial_stiffness),
        initial_state=q0,
    )


@njit(cache=True)
def _solve4(a, b):  # pragma: no cover - compiled
    """Solve the 4x4 system a x = b in place (Gaussian elimination, partial pivoting)."""
    for c in range(4):
        p = c
        for r in range(c + 1, 4):
            if abs(a[r, c]) > abs(a[p, c]):
                p = r
        if p != c:
            for k in range(4):
                a[c, k], a[p, k] = a[p, k], a[c, k]
            b[c], b[p] = b[p], b[c]
        for r in range(c + 1, 4):
            f = a[r, c] / a[c, c]
            for k in range(c, 4):
                a[r, k] -= f * a[c, k]
            b[r] -= f * b[c]
    for c in range(3, -1, -1):
        s = b[c]
        for k in range(c + 1, 4):
            s -= a[c, k] * b[k]
        b[c] = s / a[c, c]


@njit(cache=True)
def _rig_nb(theta, h, ms, mh, kh, ch, fy, params, jitter, q0, q, acc, iters):  # pragma: no cover
    z = int(params[bk.P_Z])
    work = bk.new_work(z)
    out = np.empty(bk.N_OUT)
    mass = np.array([ms, ms, mh, mh])
    cb = params[bk.P_DAMP]
    qn = q0.copy()
    vn = np.zeros(4)
    an = np.zeros(4)
    f_ext = np.array([0.0, fy, 0.0, 0.0])
    jac = np.empty((4, 4))
    r = np.empty(4)
    # consistent initial acceleration from the equations of motion (v = 0)
    bk.element_state_nb(theta[0], params, jitter, work)
    bk.contact_nb(qn[0] - qn[2], qn[1] - qn[3], 0.0, 0.0, work, params, out)
    an[0] = (out[bk.OUT_FX] + f_ext[0]) / ms
    an[1] = (out[bk.OUT_FY] + f_ext[1]) / ms
    an[2] = (-out[bk.OUT_FX] - kh * qn[2]) / mh
    an[3] = (-out[bk.OUT_FY] - kh * qn[3]) / mh
    q[0] = qn
    acc[0, 0] = an[2]
    acc[0, 1] = an[3]
    for i in range(1, theta.size):
        bk.element_state_nb(theta[i], params, jitter, work)
        x = qn + h * vn + 0.5 * h * h * an  # predictor: a_{n+1} = a_n
        converged = False
        for it in range(50):
            a1 = 4.0 / (h * h) * (x - qn - h * vn) - an
            v1 = 2.0 / h * (x - qn) - vn
            bk.contact_nb(
                x[0] - x[2], x[1] - x[3], v1[0] - v1[2], v1[1] - v1[3],
                work, params, out,
            )  # fmt: skip
            fb0 = out[bk.OUT_FX]
            fb1 = out[bk.OUT_FY]
            # residual M a + C v + K q - F_ext - F_bearing (bearing acts +f on journal, -f housing)
            r[0] = mass[0] * a1[0] - f_ext[0] - fb0
            r[1] = mass[1] * a1[1] - f_ext[1] - fb1
            r[2] = mass[2] * a1[2] + ch * v1[2] + kh * x[2] + fb0
            r[3] = mass[3] * a1[3] + ch * v1[3] + kh * x[3] + fb1
            scale = abs(fy) + 1.0
            if abs(r[0]) + abs(r[1]) + abs(r[2]) + abs(r[3]) < 1e-9 * scale:
                converged = True
                iters[i] = it
                break
            kxx = out[bk.OUT_KXX] + 2.0 / h * cb
            kxy = out[bk.OUT_KXY]
            kyy = out[bk.OUT_KYY] + 2.0 / h * cb
            for a in range(4):
                for b in range(4):
                    jac[a, b] = 0.0
            for a in range(4):
                jac[a, a] = 4.0 / (h * h) * mass[a]
            jac[2, 2] += 2.0 / h * ch + kh
            jac[3, 3] += 2.0 / h * ch + kh
            # bearing tangent on the relative coordinates u = q_s - q_h
            for sa in range(2):
                for sb in range(2):
                    sign = 1.0 if sa == sb else -1.0
                    jac[2 * sa + 0, 2 * sb + 0] += sign * kxx
                    jac[2 * sa + 0, 2 * sb + 1] += sign * kxy
                    jac[2 * sa + 1, 2 * sb + 0] += sign * kxy
                    jac[2 * sa + 1, 2 * sb + 1] += sign * kyy
            for a in range(4):
                r[a] = -r[a]
            _solve4(jac, r)
            for a in range(4):
                x[a] += r[a]
        if not converged:
            return i
        a1 = 4.0 / (h * h) * (x - qn - h * vn) - an
        vn = 2.0 / h * (x - qn) - vn
        an = a1
        qn = x
        q[i] = qn
        acc[i, 0] = an[2]
        acc[i, 1] = an[3]
    return theta.size
