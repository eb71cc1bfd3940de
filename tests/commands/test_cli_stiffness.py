"""`gearmon stiffness` and `gearmon demo`: output, JSON keys, errors, files."""

from __future__ import annotations

import json

import pandas as pd
import pytest
from numpy.testing import assert_allclose

from gearmon.cli import main


def run_json(capsys, *argv):
    assert main(["stiffness", *argv, "--json"]) == 0
    return json.loads(capsys.readouterr().out)


def test_json_keys_and_iso(capsys):
    out = run_json(capsys, "healthy")
    for key in (
        "method",
        "calibration",
        "contact_ratio",
        "k_single_max",
        "k_mean",
        "k_min",
        "k_max",
    ):
        assert key in out
    assert out["method"] == "B" and out["calibration"] == "none"
    # ISO 6336-1 method B for the seed pair (our reading, issue 2): c' b ~ 1.72e8, c_gamma b ~ 2.71e8
    assert_allclose(out["iso6336"]["k_single_max"], 1.72e8, rtol=0.01)
    assert_allclose(out["iso6336"]["k_mean"], 2.71e8, rtol=0.01)
    assert out["k_min"] <= out["k_mean"] <= out["k_max"]
    assert_allclose(out["contact_ratio"], 1.7664, atol=1e-3)


def test_method_and_calibration_flags(capsys):
    a = run_json(capsys, "healthy", "--method", "A")
    b = run_json(capsys, "healthy", "--method", "B")
    assert a["method"] == "A" and b["k_mean"] < a["k_mean"]
    cal = run_json(capsys, "crack_50", "--calibrate", "iso6336")
    assert cal["calibration"] == "iso6336"
    # the factor is c_gamma b / k_mean of the *healthy* pair, so the cracked mean stays below ISO
    assert_allclose(cal["calibration_factor"], cal["iso6336"]["k_mean"] / b["k_mean"], rtol=1e-9)
    assert cal["k_mean"] < cal["iso6336"]["k_mean"]


def test_crack_report(capsys):
    out = run_json(capsys, "crack_50")
    (crack,) = out["cracks"]
    assert crack["gear"] == "pinion" and crack["tooth"] == 0 and crack["case"] == 2
    assert_allclose(crack["depth_mm"], 2.10, atol=0.01)  # seed 000: 50 % at 45 deg = 2.10 mm
    assert crack["loss_single"] > crack["loss_first_double"] > 0


def test_csv_and_plot_written_once(tmp_path, capsys):
    csv, png = tmp_path / "tvms.csv", tmp_path / "tvms.png"
    assert main(["stiffness", "crack_25", "-o", str(csv), "--plot", str(png)]) == 0
    frame = pd.read_csv(csv)
    assert len(frame) == 3600 and {"angle_rad", "angle_deg", "k_total_n_m"} <= set(frame.columns)
    assert png.stat().st_size > 10_000
    capsys.readouterr()
    assert main(["stiffness", "crack_25", "-o", str(csv)]) == 2
    assert "--overwrite" in capsys.readouterr().err
    assert main(["stiffness", "crack_25", "-o", str(csv), "--overwrite"]) == 0


@pytest.mark.parametrize(
    ("argv", "needle"),
    [
        (["stiffness", "no_such_case"], "no_such_case"),
        (["stiffness", "healthy", "--points-per-degree", "0"], "--points-per-degree"),
        (["stiffness", "healthy", "--method", "C"], "--method"),
    ],
)
def test_bad_input_one_line_exit_2(capsys, argv, needle):
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert needle in err and err.count("\n") == 1 and "Traceback" not in err


def test_bad_scenario_value(tmp_path, capsys):
    f = tmp_path / "bad.toml"
    f.write_text(
        "[gear_pair]\nmodule_mm = -1.5\nteeth = [36, 90]\nface_width_mm = 12.0\n"
        "bore_diameter_mm = [16.7, 41.8]\n"
    )
    assert main(["stiffness", str(f)]) == 2
    err = capsys.readouterr().err
    assert "module_mm" in err and "-1.5" in err and err.count("\n") == 1


@pytest.mark.slow
def test_demo_report(tmp_path, capsys):
    """`gearmon demo`: dataset, relative increments, classifier, report; never overwritten."""
    out = tmp_path / "demo"
    assert main(["demo", "--output", str(out), "--limit", "40", "--jobs", "2"]) == 0
    text = (out / "report.md").read_text()
    for name in (
        "spectra_healthy_vs_cracked.png",
        "relative_increments_vs_depth.png",
        "confusion_matrix.png",
    ):
        assert (out / name).stat().st_size > 10_000 and name in text
    assert (out / "model.skops").stat().st_size > 10_000
    assert "| severe |" in text and "accuracy" in text
    printed = capsys.readouterr().out
    assert "1/4 generating 'demo'" in printed and "accuracy" in printed
    assert main(["demo", "--output", str(out), "--limit", "40"]) == 2  # never overwritten silently
