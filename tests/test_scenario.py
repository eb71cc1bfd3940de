"""Scenario files: loading by name and path, validation messages, base files, packaging."""

from __future__ import annotations

import subprocess
import sys
import zipfile
from pathlib import Path

import pytest
from numpy.testing import assert_allclose

from gearmon.errors import ScenarioError
from gearmon.simulator.scenario import (
    StiffnessOptions,
    available_scenarios,
    build_section,
    load_scenario,
    scenario_dir,
)

REPO = Path(__file__).resolve().parents[1]

HEALTHY = """
[gear_pair]
module_mm = 1.5
teeth = [36, 90]
pressure_angle_deg = 20.0
face_width_mm = 12.0
bore_diameter_mm = [16.7, 41.8]
youngs_modulus_gpa = 206.0
poisson_ratio = 0.289
"""


def test_library_has_seed_cases():
    names = set(available_scenarios())
    expected = {"healthy", "crack_10", "crack_25", "crack_50", "crack_70"}
    expected |= {f"crack_50_angle_{a}" for a in (15, 30, 60, 75)}
    assert expected <= names


def test_load_by_name_and_by_path_agree():
    by_name = load_scenario("crack_50")
    by_path = load_scenario(scenario_dir() / "crack_50.toml")
    assert by_name.gear_pair == by_path.gear_pair
    assert by_name.cracks == by_path.cracks
    assert by_name.gear_pair.teeth == (36, 90)
    assert_allclose(by_name.gear_pair.bore_diameter_mm, (16.7, 41.8))
    (crack,) = by_name.cracks
    assert (crack.gear, crack.tooth) == ("pinion", 0)
    assert_allclose([crack.depth_percent, crack.angle_deg], [50.0, 45.0])


def test_stiffness_defaults_when_absent(tmp_path):
    f = tmp_path / "s.toml"
    f.write_text(HEALTHY)
    s = load_scenario(f)
    assert s.stiffness == StiffnessOptions()
    assert s.stiffness.method == "B" and s.cracks == ()
    assert s.name == "s"


def test_unknown_key_names_nearest(tmp_path):
    f = tmp_path / "bad.toml"
    f.write_text(HEALTHY.replace("module_mm", "modul_mm"))
    with pytest.raises(
        ScenarioError, match=r"unknown key 'modul_mm' in \[gear_pair\].*'module_mm'"
    ):
        load_scenario(f)


def test_unknown_table_names_nearest(tmp_path):
    f = tmp_path / "bad.toml"
    f.write_text(HEALTHY + "\n[stifness]\nmethod = 'A'\n")
    with pytest.raises(ScenarioError, match=r"unknown table or key 'stifness'.*'stiffness'"):
        load_scenario(f)


def test_missing_required_key(tmp_path):
    f = tmp_path / "bad.toml"
    f.write_text(HEALTHY.replace("teeth = [36, 90]\n", ""))
    with pytest.raises(ScenarioError, match=r"\[gear_pair\] is missing required key 'teeth'"):
        load_scenario(f)


def test_bad_choice_names_allowed(tmp_path):
    with pytest.raises(ScenarioError, match=r"method must be one of 'A' \| 'B', got 'C'"):
        build_section(StiffnessOptions, {"method": "C"}, "[stiffness]")


def test_crack_tooth_out_of_range(tmp_path):
    f = tmp_path / "bad.toml"
    f.write_text(
        HEALTHY + "\n[[crack]]\ngear='pinion'\ntooth=36\ndepth_percent=10.0\nangle_deg=45.0\n"
    )
    with pytest.raises(ScenarioError, match=r"tooth must be in \[0, 35\].*got 36"):
        load_scenario(f)


def test_base_resolves_relative_to_file_and_overrides(tmp_path):
    sub = tmp_path / "sub"
    sub.mkdir()
    (tmp_path / "pair.toml").write_text(HEALTHY)
    (sub / "child.toml").write_text('base = "../pair.toml"\n[gear_pair]\nface_width_mm = 20.0\n')
    s = load_scenario(sub / "child.toml")
    assert_allclose(s.gear_pair.face_width_mm, 20.0)
    assert s.gear_pair.teeth == (36, 90)
    assert s.name == "child"


def test_base_loop_is_an_error(tmp_path):
    (tmp_path / "a.toml").write_text('base = "b.toml"\n' + HEALTHY)
    (tmp_path / "b.toml").write_text('base = "a.toml"\n')
    with pytest.raises(ScenarioError, match="loop"):
        load_scenario(tmp_path / "a.toml")


def test_table_over_a_base_array_is_an_error(tmp_path):
    """A [bearing] table cannot silently replace the base's [[bearing]] pair."""
    from gearmon.simulator.scenario import scenario_dir

    base = scenario_dir() / "bearings_both_outer_gear.toml"
    (tmp_path / "child.toml").write_text(
        f'base = "{base.as_posix()}"\n[bearing]\nclearance_um = 10.0\n'
    )
    with pytest.raises(
        ScenarioError, match=r"\[bearing\] cannot override .*\[\[bearing\]\] array of 2"
    ):
        load_scenario(tmp_path / "child.toml")


def test_unknown_name_lists_library():
    with pytest.raises(ScenarioError, match=r"'crack_5O'.*did you mean 'crack_50'"):
        load_scenario("crack_5O")


def test_invalid_toml(tmp_path):
    f = tmp_path / "broken.toml"
    f.write_text("[gear_pair\nmodule_mm = 1")
    with pytest.raises(ScenarioError, match="not valid TOML"):
        load_scenario(f)


def test_wheel_ships_scenarios(tmp_path):
    # the wheel must carry simulator/scenarios as gearmon/scenarios (hatchling force-include)
    subprocess.run(
        [
            sys.executable,
            "-m",
            "pip",
            "wheel",
            "--no-deps",
            "--no-build-isolation",
            "-q",
            "-w",
            str(tmp_path),
            str(REPO),
        ],
        check=True,
        capture_output=True,
    )
    (wheel,) = tmp_path.glob("gearmon-*.whl")
    names = zipfile.ZipFile(wheel).namelist()
    assert "gearmon/scenarios/healthy.toml" in names
    assert "gearmon/scenarios/crack_50.toml" in names
    assert not any(n.startswith("simulator/") for n in names)
