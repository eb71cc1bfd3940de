"""Fuzz the scenario parser: generated tables (valid keys with hostile values, unknown keys,
wrong shapes), generated TOML text and bytes, library bases and loops.

Property: :func:`~gearmon.simulator.scenario.scenario_from_dict` and
:func:`~gearmon.simulator.scenario.load_scenario` return a :class:`Scenario` or raise one of the
package's own errors; a scenario they return survives ``to_dict`` and back unchanged, and every
number in it is finite.
"""

from __future__ import annotations

import dataclasses
import itertools
import math

import pytest
from hostile import FUZZ, junk_bytes, strict, toml_value
from hypothesis import given
from hypothesis import strategies as st

from gearmon.simulator import sections
from gearmon.simulator.scenario import Scenario, load_scenario, scenario_from_dict

pytestmark = [
    pytest.mark.slow,  # 200 examples each in make test (GEARMON_FUZZ_EXAMPLES); make fuzz: 5000
    pytest.mark.filterwarnings("error::ResourceWarning"),
    pytest.mark.filterwarnings("error::pytest.PytestUnraisableExceptionWarning"),
]
_COUNTER = itertools.count()
BASE = load_scenario("bearing_outer").to_dict()  # every table, every key, valid values
#: a bearing rig: the other kind of scenario
RIG_BASE = scenario_from_dict(
    {
        "bearing_rig": {"shaft_speed_rpm": 1797.0},
        "bearing": {"defect": {"location": "inner"}},
        "sensor": {"sample_rate_hz": 12000.0, "duration_s": 0.1, "noise_rms_si": 1.0},
    }
).to_dict()
#: a finite-element drivetrain, the third kind (every table it takes, with a crack)
DRIVETRAIN_BASE = load_scenario("two_stage_crack_30").to_dict()
#: the helical machine with its shaft crack
LOCOMOTIVE_BASE = load_scenario("locomotive_shaft_crack_50").to_dict()


def _keys(name: str) -> list[str]:
    spec = sections.table_spec(name)
    keys = [f.name for f, _ in sections.key_specs(spec.cls)]
    for f, k in sections.key_specs(spec.cls):
        if k.subtable is not None:
            keys += [f"{f.name}.{g.name}" for g, _ in sections.key_specs(k.subtable)]
    return keys


@st.composite
def tables(draw) -> dict:
    """A valid scenario with some keys changed, some tables dropped or doubled, junk added."""
    base = draw(st.sampled_from([BASE, RIG_BASE, DRIVETRAIN_BASE, LOCOMOTIVE_BASE]))
    out = {k: (dict(v) if isinstance(v, dict) else [dict(x) for x in v] if isinstance(v, list) else v)
           for k, v in base.items()}  # fmt: skip
    names = [s.name for s in sections.table_specs()]
    for _ in range(draw(st.integers(1, 4))):
        action = draw(st.sampled_from(["value", "value", "value", "drop", "unknown", "shape"]))
        name = draw(st.sampled_from(names))
        if action == "drop":
            out.pop(name, None)
        elif action == "unknown":
            out[draw(st.sampled_from([name + "s", name[:-1], "sensors", "x"]))] = draw(toml_value())
        elif action == "shape":
            out[name] = draw(toml_value())
        else:
            table = out.get(name)
            if isinstance(table, list):
                table = table[0] if table else {}
                out[name] = [table]
            if not isinstance(table, dict):
                out[name] = table = {}
            key = draw(st.sampled_from([*_keys(name), "bogus", "seed_", "Teeth"]))
            if "." in key:
                sub, k = key.split(".")
                table.setdefault(sub, {})
                if isinstance(table[sub], dict):
                    table[sub][k] = draw(toml_value())
            else:
                table[key] = draw(toml_value())
    return out


def _check(scenario: Scenario) -> None:
    again = scenario_from_dict(scenario.to_dict(), name=scenario.name)
    assert again.to_dict() == scenario.to_dict()

    def numbers(v):
        if isinstance(v, dict):
            for x in v.values():
                yield from numbers(x)
        elif isinstance(v, list | tuple):
            for x in v:
                yield from numbers(x)
        elif isinstance(v, float):
            yield v

    assert all(math.isfinite(v) for v in numbers(scenario.to_dict()))


@FUZZ
@given(t=tables())
def test_scenario_from_dict(t):
    s = strict(lambda: scenario_from_dict(t, name="fuzz"))
    if s is not None:
        _check(s)


def _toml_text(d) -> str:
    """A rough TOML writer for generated tables (enough to reach the parser's checks)."""
    import json

    def val(v):
        if isinstance(v, bool):
            return "true" if v else "false"
        if isinstance(v, float):
            return (
                "nan"
                if math.isnan(v)
                else ("inf" if v > 0 else "-inf")
                if math.isinf(v)
                else repr(v)
            )
        if isinstance(v, list | tuple):
            return "[" + ", ".join(val(x) for x in v) + "]"
        if isinstance(v, dict):
            return "{" + ", ".join(f"{json.dumps(k)} = {val(x)}" for k, x in v.items()) + "}"
        if isinstance(v, str):
            return json.dumps(v)
        return repr(v)

    lines = []
    for k, v in d.items():
        if not isinstance(v, dict | list):
            lines.insert(0, f"{json.dumps(k)} = {val(v)}")
        elif isinstance(v, list) and all(isinstance(x, dict) for x in v) and v:
            for x in v:
                lines.append(f"[[{json.dumps(k)}]]")
                lines += [f"{json.dumps(a)} = {val(b)}" for a, b in x.items()]
        elif isinstance(v, dict):
            lines.append(f"[{json.dumps(k)}]")
            lines += [f"{json.dumps(a)} = {val(b)}" for a, b in v.items()]
        else:
            lines.insert(0, f"{json.dumps(k)} = {val(v)}")
    return "\n".join(lines) + "\n"


@FUZZ
@given(
    t=tables(),
    base=st.sampled_from([None, "healthy", "crack_5O", "self", "../x", "/etc/passwd", "loop"]),
    mangle=st.sampled_from(["none", "none", "truncate", "junk", "utf16"]),
    junk=junk_bytes(),
    cut=st.integers(0, 4000),
)
def test_load_scenario_files(tmp_path_factory, t, base, mangle, junk, cut):
    folder = tmp_path_factory.mktemp("fuzz_scenarios", numbered=True)
    path = folder / f"s{next(_COUNTER)}.toml"
    if base is not None:
        t = {**t, "base": {"self": path.name, "loop": "other.toml"}.get(base, base)}
        (folder / "other.toml").write_text(f'base = "{path.name}"\n')
    text = _toml_text(t)
    data = {"none": text.encode(), "truncate": text.encode()[:cut], "junk": junk,
            "utf16": text.encode("utf-16")}[mangle]  # fmt: skip
    path.write_bytes(data)
    s = strict(lambda: load_scenario(path))
    if s is not None:
        _check(s)


@FUZZ
@given(
    name=st.one_of(
        st.sampled_from(["healthy", "crack_50", "", ".", "..", "/", "healthy.toml", "HEALTHY",
                         "crack_50/../healthy", "\x00", "a" * 300, "~", "-o"]),
        st.text(max_size=12),
    )
)  # fmt: skip
def test_load_scenario_by_name(name):
    s = strict(lambda: load_scenario(name))
    if s is not None:
        assert isinstance(s, Scenario) and dataclasses.is_dataclass(s)
