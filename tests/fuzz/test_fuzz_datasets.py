"""Fuzz the recipe parser and the model loader: generated recipes (valid recipes with hostile
values, unknown keys and paths, wrong shapes), TOML bytes, and junk or foreign model files.

Property: :func:`~gearmon.datasets.recipe.load_recipe` returns a recipe whose every record's
scenario builds (or raises one of the package's own errors); :func:`load_model` returns a
model or raises :class:`ModelError`; nothing else escapes, no file is left open.
"""

from __future__ import annotations

import itertools
import tomllib
import warnings
import zipfile
from pathlib import Path

import pytest
import tomli_w
from hostile import FUZZ, junk_bytes, toml_value
from hypothesis import given
from hypothesis import strategies as st

from gearmon.classifier.model import ModelError, load_model
from gearmon.datasets.recipe import load_recipe, recipe_dir
from gearmon.errors import GearmonError, GearmonWarning

pytestmark = [
    pytest.mark.slow,  # 200 examples each in make test (GEARMON_FUZZ_EXAMPLES); make fuzz: 5000
    pytest.mark.filterwarnings("error::ResourceWarning"),
    pytest.mark.filterwarnings("error::pytest.PytestUnraisableExceptionWarning"),
]
_COUNTER = itertools.count()
DEMO = tomllib.loads((recipe_dir() / "demo.toml").read_text())
BASE = (recipe_dir() / "scenarios" / "crack_severity.toml").resolve()
PATHS = [*DEMO["vary"], "crack[1].tooth", "crack[3].gear", "bearing[0].defect", "sensor.seed",
         "dynamics.mesh_damping_ratio", "load", "crack", "lode.kind", "load.knd", "gear_pair.teeth",
         "operation.input_speed_rpm / operation.load_torque_nm", "crack[0]", "x.y.z.w", ""]  # fmt: skip
DRAWS = st.one_of(
    toml_value(),
    st.fixed_dictionaries({"uniform": toml_value()}),
    st.fixed_dictionaries({"integers": toml_value()}),
    st.fixed_dictionaries({"choice": toml_value()}, optional={"weights": toml_value()}),
    st.fixed_dictionaries({"grid": toml_value()}),
    st.fixed_dictionaries({"present": toml_value()}),
    st.fixed_dictionaries({"uniform": st.just([0.0, 1.0]), "times": st.sampled_from(PATHS)}),
)


@st.composite
def recipes(draw) -> dict:
    """The demo recipe with a few paths, draws, strata and top-level keys changed."""
    out = {k: (dict(v) if isinstance(v, dict) else [dict(s) for s in v] if isinstance(v, list) else v)
           for k, v in DEMO.items()}  # fmt: skip
    out["scenario"] = str(BASE)
    for _ in range(draw(st.integers(1, 4))):
        action = draw(st.sampled_from(["vary", "vary", "stratum", "top", "group_by", "drop"]))
        if action == "vary" and isinstance(out.get("vary"), dict):
            out["vary"][draw(st.sampled_from(PATHS))] = draw(DRAWS)
        elif action == "stratum" and isinstance(out.get("stratum"), list) and out["stratum"]:
            s = out["stratum"][draw(st.integers(0, len(out["stratum"]) - 1))]
            key = draw(st.sampled_from(["n_records", "name", "vary", "extra"]))
            s[key] = draw(
                st.one_of(toml_value(), st.dictionaries(st.sampled_from(PATHS), DRAWS, max_size=2))
            )
        elif action == "top":
            key = draw(
                st.sampled_from(
                    ["seed", "shard_records", "format", "dtype", "name", "scenario", "sheds"]
                )
            )
            out[key] = draw(toml_value())
        elif action == "group_by":
            out["group_by"] = draw(
                st.one_of(
                    toml_value(), st.dictionaries(st.sampled_from(PATHS), toml_value(), max_size=2)
                )
            )
        else:
            out.pop(
                draw(st.sampled_from(["vary", "stratum", "seed", "scenario", "group_by"])), None
            )
    return out


def _write(tmp: Path, data: bytes) -> Path:
    p = tmp / f"r{next(_COUNTER)}.toml"
    p.write_bytes(data)
    return p


def _load(path: Path) -> None:
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", GearmonWarning)
        try:
            r = load_recipe(path)
        except GearmonError:
            return
    assert r.n_records >= 1
    for i in sorted({0, r.n_records // 2, r.n_records - 1}):  # every drawn record builds
        r.scenario(i)
        assert r.group(r.values(i))


@FUZZ
@given(data=recipes())
def test_generated_recipes(tmp_path_factory, data):
    try:
        text = tomli_w.dumps(data).encode()
    except (TypeError, ValueError):  # not representable as TOML (a NaN key, a None): skip
        return
    _load(_write(tmp_path_factory.mktemp("recipes"), text))


@FUZZ
@given(
    data=st.one_of(
        junk_bytes(), st.binary(max_size=400).map(lambda b: b'scenario = "healthy"\n' + b)
    )
)
def test_recipe_bytes(tmp_path_factory, data):
    _load(_write(tmp_path_factory.mktemp("recipe_bytes"), data))


@FUZZ
@given(data=st.one_of(junk_bytes(), st.sampled_from(["zip", "schema", "foreign"])))
def test_model_files(tmp_path_factory, data):
    p = tmp_path_factory.mktemp("models") / f"m{next(_COUNTER)}.skops"
    if data == "zip":
        with zipfile.ZipFile(p, "w") as z:
            z.writestr("schema.json", "not json")
    elif data == "schema":
        with zipfile.ZipFile(p, "w") as z:
            z.writestr("schema.json", '{"__class__": "system", "__module__": "os", "content": []}')
    elif data == "foreign":
        import skops.io as sio
        from sklearn.linear_model import LogisticRegression

        sio.dump({"pipeline": LogisticRegression(), "info": {}}, p)
    else:
        p.write_bytes(data)
    with pytest.raises(ModelError):
        load_model(p)
