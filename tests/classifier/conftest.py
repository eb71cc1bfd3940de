"""A small dataset the classifier tests train on: healthy against severe cracks, 0.2 s records."""

from __future__ import annotations

import sys
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "datasets"))
from tiny_recipe import BASE, RECIPE, write_recipe

from gearmon.datasets.generate import generate
from gearmon.datasets.recipe import load_recipe
from gearmon.datasets.store import load

CLASSES = RECIPE.replace("n_records = 5", "n_records = 20").replace(
    "uniform = [5.0, 70.0]", "uniform = [50.0, 65.0]"
)


@pytest.fixture(scope="session")
def small_dataset(tmp_path_factory):
    d = tmp_path_factory.mktemp("classifier")
    recipe = load_recipe(write_recipe(d / "recipe", CLASSES, BASE.replace("0.05", "0.2")))
    generate(recipe, d / "data", jobs=2)
    return load(d / "data")
