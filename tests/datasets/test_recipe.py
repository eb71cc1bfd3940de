"""Recipes: paths, draws, strata, seeds, groups, and the errors that name the key."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
from tiny_recipe import BASE, RECIPE, write_recipe

from gearmon.datasets.recipe import available_recipes, load_recipe, record_seed
from gearmon.errors import DatasetError
from gearmon.simulator import load_scenario, simulate
from gearmon.simulator.simulation.labels import crack_severity


@pytest.fixture
def tiny(tmp_path: Path) -> Path:
    """The tiny recipe (tests/datasets/tiny_recipe.py) in a temporary directory."""
    return write_recipe(tmp_path / "recipe")


def _with(tmp_path: Path, old: str, new: str) -> Path:
    text = RECIPE.replace(old, new)
    assert text != RECIPE
    return write_recipe(tmp_path / "r", text)


def test_library_recipes_load():
    assert {"crack_severity", "demo"} <= set(available_recipes())
    r = load_recipe("crack_severity")
    assert r.n_records == 4000
    assert [s.n_records for s in r.strata] == [500, 500, 1000, 1000, 1000]
    assert r.base_path.parent.name == "scenarios"


def test_values_depend_on_the_index_and_the_path_only(tiny, tmp_path):
    r = load_recipe(tiny)
    a = [r.values(i) for i in range(r.n_records)]
    assert a == [r.values(i) for i in range(r.n_records)]  # repeatable
    assert len({v["operation.input_speed_rpm"] for v in a}) == r.n_records
    # a new path leaves every other path's draws as they were
    extra = _with(
        tmp_path,
        '"load.kind" = "cosine"',
        '"load.kind" = "cosine"\n"dynamics.mesh_damping_ratio" = { uniform = [0.05, 0.1] }',
    )
    b = [load_recipe(extra).values(i) for i in range(r.n_records)]
    for x, y in zip(a, b, strict=True):
        assert {k: y[k] for k in x} == x
        assert 0.05 <= y["dynamics.mesh_damping_ratio"] < 0.1


def test_draws_and_derived_values(tiny):
    r = load_recipe(tiny)
    for i in range(r.n_records):
        v = r.values(i)
        assert 1200 <= v["operation.input_speed_rpm"] < 1800
        frac = v["load.amplitude_nm"] / v["operation.load_torque_nm"]
        assert 0 <= frac < 0.2
        s = r.scenario(i)
        assert s.section("load").amplitude_nm == v["load.amplitude_nm"]
        assert s.section("sensor").seed == record_seed(3, i)
        if i < 5:
            assert s.cracks == () and "crack[0].tooth" not in v
        else:
            assert 0 <= s.cracks[0].tooth <= 35 and 5 <= s.cracks[0].depth_percent < 70


def test_the_base_input_torque_is_dropped_not_failed(tmp_path):
    base = (
        BASE + "[operation]\ninput_speed_rpm = 1500\nload_torque_nm = 250\ninput_torque_nm = 100\n"
    )
    r = load_recipe(write_recipe(tmp_path / "r", RECIPE, base))
    for i in range(r.n_records):
        op = r.scenario(i).section("operation")
        assert op.input_torque_nm is None and op.load_torque_nm != 250


def test_limit_takes_every_stratum_in_proportion():
    r = load_recipe("crack_severity")
    sel = r.select(40)
    assert sel.size == 40
    counts = pd.Series([r.stratum_of(int(i)).name for i in sel]).value_counts()
    assert counts.to_dict() == {
        "incipient": 10,
        "moderate": 10,
        "severe": 10,
        "none_healthy": 5,
        "none_crack": 5,
    }
    assert np.all(np.diff(sel) > 0)
    assert r.select(None).size == 4000


@pytest.mark.slow
def test_crack_severity_distribution():
    """The shipped evaluation recipe: 1000 per class, depths in range, 20 % bearing defects."""
    r = load_recipe("crack_severity")
    vals = [r.values(i) for i in range(r.n_records)]
    depth = np.array([v.get("crack[0].depth_percent", 0.0) for v in vals])
    sev = pd.Series([crack_severity(d) for d in depth]).value_counts().to_dict()
    assert sev == {"none": 1000, "incipient": 1000, "moderate": 1000, "severe": 1000}
    assert depth.max() < 70 and np.count_nonzero(depth == 0) == 500
    present = np.array([v["bearing.defect"] for v in vals])
    # binomial(4000, 0.2): 800 +- 25.3; 4 sigma
    assert abs(present.sum() - 800) < 4 * 25.3
    for name in ("none_healthy", "severe"):
        s = next(s for s in r.strata if s.name == name)
        frac = present[s.start : s.start + s.n_records].mean()
        assert abs(frac - 0.2) < 4 * np.sqrt(0.16 / s.n_records)
    loc = pd.Series([v["bearing.defect.location"] for v, p in zip(vals, present, strict=True) if p])
    assert set(loc) == {"outer", "inner", "element"}
    assert loc.value_counts().min() > 0.25 * present.sum()
    angle = np.array([v["operation.initial_pinion_angle_deg"] for v in vals])
    assert angle.min() >= 0 and angle.max() < 360
    groups = {r.group(v) for v in vals}
    assert len(groups) == 6 * 4 * 4  # 1200-1800 rpm by 100, 150-350 N m by 50, 0-20 % by 5


@pytest.mark.parametrize(
    ("old", "new", "message"),
    [
        ("seed = 3", "seed = 3\nsheds = 4", r"unknown key 'sheds'.*did you mean 'seed'"),
        ('"load.kind"', '"lode.kind"', r"unknown scenario table 'lode'.*did you mean 'load'"),
        ('"load.kind"', '"load.knd"', r"unknown key 'knd' in \[load\].*did you mean 'kind'"),
        (
            "uniform = [5.0, 70.0]",
            "uniform = [5.0, 120.0]",
            r"crack\[0\]\.depth_percent.*\[0, 100\)",
        ),
        (
            "uniform = [1200.0, 1800.0]",
            "uniform = [-5.0, 1800.0]",
            r"operation\.input_speed_rpm.*\(0, inf\)",
        ),
        (
            "uniform = [1200.0, 1800.0]",
            "uniform = [1800.0, 1200.0]",
            r"input_speed_rpm.*low < high",
        ),
        ("{ integers = [0, 35] }", "{ grid = [] }", r"crack\[0\]\.tooth.*non-empty list"),
        (
            "{ integers = [0, 35] }",
            "{ choice = [1, 2], weights = [1] }",
            r"weights must be 2 numbers",
        ),
        (
            "{ integers = [0, 35] }",
            "{ integer = [0, 35] }",
            r"unknown draw key 'integer'.*did you mean 'integers'",
        ),
        ('"load.kind" = "cosine"', '"load.kind" = "sine"', r"load\.kind.*'constant'"),
        ("n_records = 5\nvary = { crack", "vary = { crack", r"n_records is required"),
        (
            'times = "operation.load_torque_nm"',
            'times = "load.kind"',
            r"times 'load.kind'.*not a number",
        ),
        ('"crack[0].gear"', '"crack.gear"', r"\[\[crack\]\] is an array: write crack\[i\]\.gear"),
        (
            '"crack[0].tooth" = { integers = [0, 35] }',
            '"crack[0].tooth" = { integers = [0, 95] }',
            r"tooth must be in \[0, 35\]",
        ),
    ],
)
def test_errors_name_the_key(tmp_path, old, new, message):
    with pytest.raises(DatasetError, match=message):
        load_recipe(_with(tmp_path, old, new))


def test_missing_recipe_names_the_library():
    with pytest.raises(DatasetError, match=r"'crack_sever'.*did you mean 'crack_severity'"):
        load_recipe("crack_sever")


def test_a_present_table_the_base_sets_is_refused(tmp_path):
    base = BASE + '[bearing]\ngear = "pinion"\n[bearing.defect]\nlocation = "outer"\n'
    text = RECIPE.replace('"load.kind"', '"bearing.defect" = { present = 0.5 }\n"load.kind"')
    with pytest.raises(DatasetError, match=r"'bearing.defect' present: the base scenario"):
        load_recipe(write_recipe(tmp_path / "r", text, base))


def test_grid_walks_the_product(tmp_path):
    text = RECIPE.replace(
        '"load.kind" = "cosine"',
        '"load.kind" = { grid = ["cosine", "constant"] }\n"dynamics.mesh_damping_ratio" = { grid = [0.05, 0.07, 0.09] }',
    ).replace("n_records = 5\nvary = { crack", "vary = { crack")
    r = load_recipe(write_recipe(tmp_path / "r", text))
    assert r.strata[0].n_records == 6  # the grid's size when n_records is absent
    pts = [(r.values(i)["load.kind"], r.values(i)["dynamics.mesh_damping_ratio"]) for i in range(6)]
    assert len(set(pts)) == 6
    assert r.values(6)["load.kind"] == "cosine"  # the second stratum starts its own walk


@pytest.mark.slow
def test_scenario_file_through_gearmon_simulate_gives_the_record(tiny, tmp_path):
    """Record i of a recipe is the plain scenario file `gearmon dataset scenario` writes,
    simulated by `gearmon simulate`: equal to the bit."""
    r = load_recipe(tiny)
    for index in (2, 8):
        toml = tmp_path / f"r{index}.toml"
        out = tmp_path / f"r{index}.parquet"
        for argv in (
            ["dataset", "scenario", str(tiny), str(index), "-o", str(toml)],
            ["simulate", str(toml), "-o", str(out)],
        ):
            done = subprocess.run(
                [sys.executable, "-m", "gearmon", *argv], capture_output=True, text=True
            )
            assert done.returncode == 0, done.stderr
        direct = simulate(r.scenario(index))
        from_file = simulate(load_scenario(toml))
        assert np.array_equal(direct.signal, from_file.signal)
        on_disk = pd.read_parquet(out)[direct.signal_name].to_numpy()
        assert np.array_equal(on_disk, direct.signal)
