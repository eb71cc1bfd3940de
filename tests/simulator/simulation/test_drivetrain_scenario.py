"""``[drivetrain]`` scenarios: the table's rules, the library's two-stage files, the record."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from gearmon.errors import ScenarioError, SimulationError
from gearmon.simulator.scenario import load_scenario, scenario_from_dict
from gearmon.simulator.simulation import simulate

BASE = {
    "drivetrain": {"machine": "two_stage"},
    "operation": {"input_speed_rpm": 1500.0, "load_torque_nm": 100.0},
    "sensor": {"sample_rate_hz": 20000.0, "duration_s": 0.1, "seed": 3},
}


def _with(**tables):
    out = {k: dict(v) for k, v in BASE.items()}
    for k, v in tables.items():
        if v is None:
            out.pop(k, None)
        else:
            out[k] = v
    return out


def test_the_library_has_seed_002s_depths():
    """two_stage_healthy, the stage-1 pinion cracks of seed 002 (15/30/45/60 %), the
    outer-race defect at node 5's bearing and the compound series (30 and 60 %)."""
    healthy = load_scenario("two_stage_healthy")
    assert healthy.kind == "drivetrain" and healthy.gear_pair is None
    assert healthy.section("drivetrain").machine == "two_stage"
    assert healthy.section("dynamics") is None and healthy.section("load") is None
    for depth in (15, 30, 45, 60):
        s = load_scenario(f"two_stage_crack_{depth}")
        assert [(c.gear, c.tooth, c.depth_percent) for c in s.cracks] == [("pinion", 0, depth)]
    outer = load_scenario("two_stage_bearing_outer")
    assert [b.defect.location for b in outer.bearings] == ["outer"] and not outer.cracks
    for depth in (30, 60):
        s = load_scenario(f"two_stage_compound_{depth}")
        assert s.cracks[0].depth_percent == depth and s.bearings[0].defect.location == "outer"
    # to_dict carries the machine's tables only
    assert set(outer.to_dict()) <= {
        "bearing",
        "name",
        "description",
        "drivetrain",
        "operation",
        "sensor",
        "crack",
        "stiffness",
    }


@pytest.mark.parametrize(
    "tables, match",
    [
        (
            _with(
                gear_pair={
                    "module_mm": 1.5,
                    "teeth": [36, 90],
                    "face_width_mm": 12.0,
                    "bore_diameter_mm": [16.7, 41.8],
                }
            ),
            "one of \\[gear_pair\\]",
        ),
        (_with(load={"kind": "constant"}), "remove \\[load\\]"),
        (
            _with(
                bearing=[
                    {
                        "gear": "gear",
                        "elements": 9,
                        "element_diameter_mm": 7.94,
                        "pitch_diameter_mm": 39.04,
                    }
                ]
            ),
            "takes one \\[bearing\\], gear = 'pinion'",
        ),
        (
            _with(
                bearing=[
                    {
                        "gear": "pinion",
                        "elements": 9,
                        "element_diameter_mm": 7.94,
                        "pitch_diameter_mm": 39.04,
                    },
                    {
                        "gear": "gear",
                        "elements": 9,
                        "element_diameter_mm": 7.94,
                        "pitch_diameter_mm": 39.04,
                    },
                ]
            ),
            "takes one \\[bearing\\]",
        ),
        (
            _with(operation={"input_speed_rpm": [1000.0, 1500.0], "load_torque_nm": 100.0}),
            "must be one speed",
        ),
        (
            _with(
                operation={
                    "input_speed_rpm": 1500.0,
                    "load_torque_nm": 100.0,
                    "input_torque_nm": 40.0,
                }
            ),
            "input_torque_nm is not used",
        ),
        (_with(sensor={**BASE["sensor"], "location": "pinion_y"}), "not on the drivetrain"),
        (_with(sensor={**BASE["sensor"], "channels": ["dte"]}), "not on the drivetrain"),
        (_with(drivetrain={"machine": "three_stage"}), "machine must be one of 'two_stage'"),
        (_with(drivetrain={"machine": "two_stage", "refine": 0}), "refine must be an integer"),
        (_with(drivetrain={"machine": "two_stage", "wheels": 3}), "unknown key 'wheels'"),
        (_with(drivetrain={}), "missing required key 'machine'"),
    ],
)
def test_refusals_name_the_key(tables, match):
    with pytest.raises(ScenarioError, match=match):
        scenario_from_dict(tables)


#: a plain gear pair (the seed pair), for the refusals of drivetrain-only sensors
GEAR_PAIR = {
    "gear_pair": {
        "module_mm": 1.5,
        "teeth": [36, 90],
        "face_width_mm": 12.0,
        "bore_diameter_mm": [16.7, 41.8],
    },
    "operation": {"input_speed_rpm": 1500.0, "load_torque_nm": 250.0},
}


def test_a_gear_pair_refuses_the_drivetrains_sensor():
    tables = {**GEAR_PAIR, "sensor": {"sample_rate_hz": 20000.0, "duration_s": 0.1,
                                      "location": "housing_y"}}  # fmt: skip
    with pytest.raises(ScenarioError, match="is a \\[drivetrain\\]'s"):
        scenario_from_dict(tables)


def test_a_drivetrain_without_operation_is_named():
    with pytest.raises(ScenarioError, match="needs \\[operation\\]"):
        simulate(scenario_from_dict(_with(operation=None)))


def test_a_crack_beyond_stage_1s_teeth_is_named():
    tables = _with(
        crack=[{"gear": "pinion", "tooth": 40, "depth_percent": 30.0, "angle_deg": 45.0}]
    )
    with pytest.raises(ScenarioError, match="stage 1"):
        simulate(scenario_from_dict(tables))


@pytest.mark.slow
def test_the_record_labels_noise_and_channels():
    """0.1 s with noise, a tachometer and an extra channel: the primary channel, the labels of
    a 30 % crack (moderate), the first-stage mesh in the metadata, reproducible to the bit."""
    tables = _with(
        sensor={
            **BASE["sensor"],
            "noise_snr_db": 20.0,
            "tachometer": True,
            "channels": ["housing_x_velocity"],
        },
        crack=[{"gear": "pinion", "tooth": 0, "depth_percent": 30.0, "angle_deg": 45.0}],
    )
    s = scenario_from_dict(tables, name="dt")
    r = simulate(s)
    assert r.metadata["signal_name"] == "housing_y_acceleration_m_s2"
    assert set(r.channels) == {
        "housing_y_acceleration_m_s2",
        "housing_x_velocity_m_s",
        "tachometer_v",
    }
    assert r.signal.size == 2000 and r.fs == 20000.0
    assert r.metadata["condition"] == "crack" and r.metadata["crack_severity"] == "moderate"
    assert r.metadata["crack_depth_percent"] == [30.0]
    meshes = r.metadata["drivetrain"]["meshes"]
    assert [m["mesh_frequency_hz"] for m in meshes] == pytest.approx([900.0, 270.0])
    assert r.metadata["drivetrain"]["dofs_integrated"] == 53
    again = simulate(s)
    assert np.array_equal(again.signal, r.signal)
    # the velocity channel is the integral of an acceleration of the same DOF family: finite
    assert np.all(np.isfinite(r.channels["housing_x_velocity_m_s"]))


def test_step_and_memory_limits_refuse_before_the_run():
    """The limits of ``gearmon simulate`` hold for a drivetrain: a clear error naming the rate's
    cause, before the grid's arrays exist."""
    s = scenario_from_dict(BASE)
    with pytest.raises(SimulationError, match=r"more than max_steps 1e\+03.*highest mode kept"):
        simulate(s, max_steps=1000)
    with pytest.raises(SimulationError, match="more than max_memory"):
        simulate(s, max_memory=1e6)


def test_the_command_line_on_a_drivetrain(tmp_path, capsys):
    """``gearmon stiffness`` names why a drivetrain has no single pair (exit 2, one line; the
    CLI fuzz found the crash); ``gearmon simulate --plot`` marks the first stage's mesh."""
    from gearmon.cli import main

    out = tmp_path / "k.csv"
    assert main(["stiffness", "two_stage_crack_30", "-o", str(out)]) == 2
    err = capsys.readouterr().err.strip()
    assert err.count("\n") == 0 and "is a [drivetrain]" in err and not out.exists()
    short = tmp_path / "short.toml"
    short.write_text(
        'base = "two_stage_healthy"\n[sensor]\nsample_rate_hz = 20000\nduration_s = 0.05\n'
    )
    rec, png = tmp_path / "r.csv", tmp_path / "r.png"
    assert main(["simulate", str(short), "-o", str(rec), "--plot", str(png)]) == 0
    assert rec.stat().st_size > 0 and png.stat().st_size > 0


def test_mesh_channels_carry_the_static_load():
    """``stage_<k>_dte`` and ``stage_<k>_mesh_force`` channels: over 0.1 s the stage-2 mesh force
    averages T / r_b4 = 100 N m / 56.38 mm = 1773.6 N (measured within 1e-4: the dynamics
    fluctuate about the static load), stage 1's F_2 r_b3 / r_b2; a gear pair refuses them."""
    tables = _with(
        sensor={
            **BASE["sensor"],
            "channels": ["stage_1_mesh_force", "stage_2_mesh_force", "stage_1_dte"],
        }
    )
    r = simulate(scenario_from_dict(tables))
    f1, f2 = r.channels["stage_1_mesh_force_n"], r.channels["stage_2_mesh_force_n"]
    rb = {k: m["teeth"] for k, m in enumerate(r.metadata["drivetrain"]["meshes"])}
    assert rb[1] == [27, 30]
    rb4 = 4e-3 * 30 / 2 * np.cos(np.radians(20.0))
    rb3, rb2 = 4e-3 * 27 / 2 * np.cos(np.radians(20.0)), 1.5e-3 * 90 / 2 * np.cos(np.radians(20.0))
    assert np.mean(f2) == pytest.approx(100.0 / rb4, rel=1e-3)
    assert np.mean(f1) == pytest.approx(100.0 / rb4 * rb3 / rb2, rel=1e-3)
    assert np.mean(r.channels["stage_1_dte_m"]) > 0
    pair = {**GEAR_PAIR, "sensor": {"sample_rate_hz": 20000.0, "duration_s": 0.1,
                                    "channels": ["stage_1_dte"]}}  # fmt: skip
    with pytest.raises(ScenarioError, match="is a \\[drivetrain\\]'s"):
        scenario_from_dict(pair)


def test_the_locomotive_scenarios_and_their_shaft_crack(tmp_path, capsys):
    """Seed 003's scenarios: depths 0/30/40/50 mm at 3000 N m (a / D = d / 120 mm) and torques
    1000/2000/3000 N m at 50 mm (axle torque x 17 / 105); a record's metadata names the crack
    (condition shaft_crack, depth, breathing, its element's nodes); a [shaft_crack] whose shaft
    keys are not the machine's is one line, exit 2, naming the key and both values."""
    from gearmon.cli import main

    depth = {d: load_scenario(f"locomotive_shaft_crack_{d}").section("shaft_crack").depth_ratio
             for d in (30, 40, 50)}  # fmt: skip
    assert depth == pytest.approx({d: d / 120 for d in (30, 40, 50)}, rel=1e-12)
    assert load_scenario("locomotive_healthy").section("shaft_crack") is None
    for torque in (1000, 2000, 3000):
        s = load_scenario(f"locomotive_torque_{torque}")
        assert s.section("operation").load_torque_nm * 17 / 105 == pytest.approx(torque, abs=0.05)
        assert s.section("shaft_crack").depth_ratio == pytest.approx(50 / 120)
    s = load_scenario("locomotive_shaft_crack_50")
    short = s.replace(sensor=dataclasses.replace(s.section("sensor"), duration_s=0.02))
    meta = simulate(short).metadata
    assert (meta["condition"], meta["faults"]) == ("shaft_crack", ["shaft_crack"])
    (crack,) = meta["drivetrain"]["shaft_cracks"]
    assert crack["depth_mm"] == pytest.approx(50.0) and crack["breathing"] == "mayes_davies"
    assert crack["nodes"] == [6, 7] and meta["drivetrain"]["meshes"][0]["teeth"] == [17, 105]
    bad = tmp_path / "bad.toml"
    bad.write_text(
        'base = "locomotive_healthy"\n[shaft_crack]\nshaft_diameter_mm = 100\nspan_mm = 400\n'
        "depth_ratio = 0.3\n"
    )
    assert main(["simulate", str(bad), "-o", str(tmp_path / "r.csv")]) == 2
    err = capsys.readouterr().err.strip()
    assert err.count("\n") == 0 and "shaft_diameter_mm must be 120" in err and "got 100" in err


def test_a_sensor_at_any_node_and_dof(tmp_path):
    """``node_<k>_<dof>`` records any DOF of the machine (kept on the reduction's boundary):
    the two-stage gearbox's stage-1 pinion (node 6, seed node 7) displaces along the line of
    action by its static share under load (the mean over 50 ms within 1 % of the static
    solution), its twist comes in rad; a node beyond the machine, a fixed DOF, a gear pair
    given a node sensor, a malformed name: each a one-line error naming it."""
    from gearmon.simulator.drivetrain.two_stage import two_stage_gearbox

    tables = {
        **load_scenario("two_stage_healthy").to_dict(),
        "sensor": {"sample_rate_hz": 20000, "duration_s": 0.05, "location": "node_6_u_y",
                   "quantity": "displacement", "channels": ["node_6_theta_z_velocity"]},
    }  # fmt: skip
    rec = simulate(scenario_from_dict(tables))
    assert sorted(rec.channels) == ["node_6_theta_z_velocity_rad_s", "node_6_u_y_displacement_m"]
    box = two_stage_gearbox()
    _, k, _ = box.structure()
    f = np.zeros(k.shape[0])
    f[box._free_index(box.output_node, "theta_z")] = -100.0
    q = np.linalg.solve(k + box.mean_mesh_stiffness(), f)
    static = q[box._free_index(6, "u_y")]
    assert np.mean(rec.signal) == pytest.approx(static, rel=0.01)
    for location, match in (
        ("node_99_u_x", "has nodes 0 to 32"),
        ("node_32_theta_x", "that DOF is fixed"),
    ):
        bad = {**tables, "sensor": {**tables["sensor"], "location": location, "channels": []}}
        with pytest.raises(ScenarioError, match=match):
            simulate(scenario_from_dict(bad))
    with pytest.raises(ScenarioError, match="is a \\[drivetrain\\]'s"):
        scenario_from_dict({**load_scenario("healthy").to_dict(), "sensor": {
            "sample_rate_hz": 20000, "duration_s": 0.1, "location": "node_3_u_y"}})  # fmt: skip
    with pytest.raises(ScenarioError, match=r"must be one of .*node_<k>_<u_x"):
        scenario_from_dict({**tables, "sensor": {**tables["sensor"], "location": "node_3_u_z"}})
