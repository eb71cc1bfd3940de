"""Helical mesh stiffness by the slice method: spur limit, overlap ratio 1, ISO 6336-1, cracks."""

from __future__ import annotations

import math

import numpy as np
import pytest
from numpy.testing import assert_allclose

from gearmon.errors import GeometryError, ParameterError
from gearmon.simulator.cracks.tooth import Crack
from gearmon.simulator.geometry import GearPair, HelicalPair, UndercutWarning
from gearmon.simulator.sections import StiffnessOptions
from gearmon.simulator.stiffness.helical import helical_mesh_stiffness, helical_tvms_table
from gearmon.simulator.stiffness.iso6336 import iso6336_stiffness
from gearmon.simulator.stiffness.mesh import mesh_stiffness

SEED = {
    "teeth": (36, 90),
    "face_width_mm": 12.0,
    "bore_diameter_mm": (16.7, 41.8),
    "poisson_ratio": 0.289,
}
#: seed 003's locomotive pair; bores chosen (lost in extraction); its 17-tooth pinion is just
#: clear of undercut at 8 deg (transverse limit 16.6 teeth) and undercut as a spur pair
LOCO = {
    "normal_module_mm": 9.0,
    "teeth": (17, 105),
    "face_width_mm": 170.0,
    "helix_angle_deg": 8.0,
    "bore_diameter_mm": (90.0, 400.0),
    "dedendum_coefficient": 1.266,
}
CRACKS = [
    Crack(gear="pinion", tooth=3, depth_percent=40.0, angle_deg=45.0),
    Crack(gear="gear", tooth=5, depth_percent=20.0, angle_deg=45.0),
]
ANGLES = np.sort(np.random.default_rng(1).uniform(0.0, 2.0 * math.pi, 4000))


def seed_helical(beta_deg: float, **kw) -> HelicalPair:
    return HelicalPair(normal_module_mm=1.5, helix_angle_deg=beta_deg, **{**SEED, **kw})


@pytest.mark.parametrize("cracks", [[], CRACKS], ids=["healthy", "cracked"])
def test_zero_helix_is_the_spur_pair(cracks):
    """beta = 0: 50 slices of b/50 sum to the spur TVMS (measured 2.9e-15 of the peak)."""
    spur = GearPair(module_mm=1.5, **SEED)
    ref = mesh_stiffness(spur, ANGLES, cracks=cracks)
    r = helical_mesh_stiffness(seed_helical(0.0), ANGLES, cracks=cracks)
    assert np.abs(r.k_total - ref.k_total).max() <= 1e-9 * ref.k_total.max()
    assert r.k_mean == pytest.approx(ref.k_mean, rel=1e-9)
    assert r.overlap_ratio == 0.0
    assert_allclose(r.load_centre, 6e-3, rtol=1e-9)  # all slices alike: the mid-face


def test_overlap_ratio_one_flattens_the_tvms():
    """eps_beta = 1 (beta = 23.12 deg on the seed pair): peak-to-peak 1.07 % of the mean at 50
    slices (measured) against 51.1 % for the spur pair; the ripple is the midpoint rule's and
    halves with each doubling of the slices (2.14 / 1.07 / 0.53 %)."""
    beta = math.degrees(math.asin(math.pi * 1.5 / 12.0))
    pair = seed_helical(beta)
    assert pair.overlap_ratio == pytest.approx(1.0, rel=1e-12)
    ptp = {n: helical_mesh_stiffness(pair, ANGLES, n_slices=n).peak_to_peak for n in (25, 50, 100)}
    assert ptp[50] < 0.02
    assert ptp[25] / ptp[50] == pytest.approx(2.0, rel=0.05)
    assert ptp[50] / ptp[100] == pytest.approx(2.0, rel=0.05)
    spur = mesh_stiffness(GearPair(module_mm=1.5, **SEED), ANGLES)
    assert (spur.k_max - spur.k_min) / spur.k_mean == pytest.approx(0.511, abs=0.005)
    # the summary's extremes are those of the TVMS itself (sampled at random angles; between
    # its jumps the grid of 100 per cycle misses a smooth extreme by 2.6e-6, measured)
    r = helical_mesh_stiffness(pair, ANGLES)
    assert r.k_min <= r.k_total.min() * (1 + 1e-5) and r.k_max >= r.k_total.max() * (1 - 1e-5)
    assert np.ptp(r.k_total) / r.k_mean == pytest.approx(r.peak_to_peak, rel=0.01)


def test_k_mean_against_iso6336():
    """Slice k_mean over ISO 6336-1 c_gamma b (measured): seed pair 0.883 at 0 deg (the spur
    engine's known 1.132 calibration factor) and 0.892 at 8 deg; seed 003's pair 1.052 at 0 deg
    and 1.067 at 8 deg. The helix changes both by under 2 %, in the same direction."""
    ratio = {}
    for name, make in (("seed", seed_helical), ("loco", None)):
        for beta in (0.0, 8.0):
            if make is None and beta == 0.0:
                with pytest.warns(UndercutWarning):
                    pair = HelicalPair(**{**LOCO, "helix_angle_deg": beta})
            elif make is None:
                pair = HelicalPair(**LOCO)
            else:
                pair = make(beta)
            r = helical_mesh_stiffness(pair, [0.0], n_slices=20)
            ratio[name, beta] = r.k_mean / iso6336_stiffness(pair).k_mean
    assert ratio["seed", 0.0] == pytest.approx(1 / 1.132, abs=0.002)
    assert ratio["seed", 8.0] == pytest.approx(0.892, abs=0.003)
    assert ratio["loco", 0.0] == pytest.approx(1.052, abs=0.003)
    assert ratio["loco", 8.0] == pytest.approx(1.067, abs=0.003)


def test_seed_003_geometry():
    """Seed 003: centre distance 554.395 mm, overlap ratio 0.84 at b = 170 mm."""
    pair = HelicalPair(**LOCO)
    assert pair.centre_distance * 1e3 == pytest.approx(554.395, abs=5e-4)
    assert pair.overlap_ratio == pytest.approx(0.84, abs=0.005)
    assert pair.total_contact_ratio == pytest.approx(pair.transverse_contact_ratio + 0.8368, 1e-3)
    assert math.degrees(pair.base_helix_angle) == pytest.approx(7.5147, abs=1e-4)
    # ISO 6336-1: c' and c_gamma at 8 deg differ from the transverse spur pair's by cos(beta)
    # and the virtual teeth only
    iso_h = iso6336_stiffness(pair)
    assert iso_h.contact_ratio == pytest.approx(pair.transverse_contact_ratio)


def test_crack_on_part_of_the_face():
    """A crack across a fifth of the face costs about a fifth of the stiffness the same crack
    costs across the whole face (measured 0.2000 at beta = 8 deg, 50 slices); the cracked
    slices are the ones named and the moving load centre leaves the cracked part."""
    pair = seed_helical(8.0)
    crack = [Crack(gear="pinion", tooth=0, depth_percent=60.0, angle_deg=45.0)]
    healthy = helical_mesh_stiffness(pair, ANGLES)
    full = helical_mesh_stiffness(pair, ANGLES, cracks=crack)
    part = helical_mesh_stiffness(pair, ANGLES, cracks=crack, crack_span=[(0.0, 0.2)])
    assert part.cracks[0].slices == tuple(range(10))
    loss_full = healthy.k_mean - full.k_mean
    assert (healthy.k_mean - part.k_mean) / loss_full == pytest.approx(0.2, abs=0.01)
    assert full.cracks[0].loss_mean > 0.0
    # where the cracked tooth is in contact, the load centre moves away from the cracked slices
    diff = healthy.k_slices[:10] - part.k_slices[:10]
    hit = diff.sum(axis=0) > 0.01 * healthy.k_total
    assert hit.any()
    assert np.all(part.load_centre[hit] > healthy.load_centre[hit])


def test_normal_stiffness_and_moments():
    pair = seed_helical(15.0)
    r = helical_mesh_stiffness(pair, ANGLES[:200], n_slices=8)
    assert_allclose(r.k_normal, r.k_total / math.cos(pair.base_helix_angle) ** 2)
    assert_allclose(r.moment_1, (r.k_slices * r.slice_z[:, None]).sum(axis=0))
    assert_allclose(r.moment_2, (r.k_slices * r.slice_z[:, None] ** 2).sum(axis=0))
    assert np.all((r.load_centre > 0.0) & (r.load_centre < pair.face_width))


@pytest.mark.parametrize(
    "kw, match",
    [
        ({"n_slices": 0}, "n_slices must be an integer >= 1"),
        ({"calibration": "x"}, "calibration must be one of"),
        ({"cracks": CRACKS[:1], "crack_span": [(0.5, 0.4)]}, r"crack_span\[0\] must satisfy"),
        ({"cracks": CRACKS[:1], "crack_span": []}, "one \\(start, end\\) per crack"),
        ({"cracks": CRACKS[:1], "crack_span": [(0.0, 0.001)]}, "holds no slice centre"),
    ],
)
def test_bad_options_are_named(kw, match):
    with pytest.raises(ParameterError, match=match):
        helical_mesh_stiffness(seed_helical(8.0), [0.0], **kw)


def test_bad_helix_is_named():
    with pytest.raises(GeometryError, match=r"helical pair helix_angle_deg must be in \[0, 45\)"):
        seed_helical(50.0)


def test_iso_calibration_hits_c_gamma():
    pair = seed_helical(8.0)
    r = helical_mesh_stiffness(pair, ANGLES[:50], calibration="iso6336")
    assert r.k_mean == pytest.approx(iso6336_stiffness(pair).k_mean, rel=1e-12)


@pytest.mark.parametrize("cracked", [False, True])
def test_the_dynamics_tables_are_the_slice_sums(cracked):
    """:func:`helical_tvms_table` (the tables a drivetrain steps through: breaks at every slice's
    own contact switches) gives :func:`helical_mesh_stiffness`'s total and both moments at 300
    random angles within 5e-5 of their peaks (measured 3.1e-5 / 3.1e-5 / 3.3e-5: the slice
    tables' linear interpolation), seed 003's pair, healthy and with a 30 % pinion crack; one
    break per slice entry and exit over the period plus the origin (2 x 50 + 1 a mesh cycle,
    17 x 100 + 1 a revolution with the crack); ISO calibration makes the total's mean
    c_gamma b (to 2.3e-7: the two trapezoid rules' grids)."""
    pair = HelicalPair(**LOCO)
    cracks = [Crack(gear="pinion", tooth=0, depth_percent=30.0, angle_deg=45.0)] if cracked else []
    table = helical_tvms_table(pair, cracks=cracks)
    theta = np.random.default_rng(2).uniform(0.0, 2.0 * math.pi, 300)
    ref = helical_mesh_stiffness(pair, theta, cracks=cracks)
    for tab, want in ((table.total, ref.k_total), (table.moment_1, ref.moment_1),
                      (table.moment_2, ref.moment_2)):  # fmt: skip
        assert np.max(np.abs(tab.evaluate(theta) - want)) < 5e-5 * np.max(want)
    assert table.total.breaks.size == (17 if cracked else 1) * 100 + 1
    iso = helical_tvms_table(pair, StiffnessOptions(calibration="iso6336"), cracks=())
    assert iso.total.mean() == pytest.approx(iso6336_stiffness(pair).k_mean, rel=1e-6)
