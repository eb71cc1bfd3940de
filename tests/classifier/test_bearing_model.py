"""The bearing-defect model: features free of level, a rig dataset, CV, the model file, predict
on a MATLAB file."""

from __future__ import annotations

import json
import subprocess
import sys

import numpy as np
import pytest
import scipy.io

from gearmon.classifier.model import ModelError, load_model, predict_windows, save_model, train
from gearmon.datasets.generate import generate
from gearmon.datasets.recipe import load_recipe
from gearmon.datasets.store import load
from gearmon.diagnostics.bearing_features import BEARING_FEATURE_NAMES, bearing_features
from gearmon.diagnostics.features import BearingFeatures, with_speed
from gearmon.simulator.scenario import scenario_from_dict
from gearmon.simulator.simulation.run import simulate

pytestmark = pytest.mark.slow

BASE = """\
[bearing_rig]
shaft_speed_rpm = 1797.0
[bearing]
housing_frequency_hz = 3000.0
[sensor]
sample_rate_hz = 12000.0
duration_s = 0.5
noise_rms_si = 3.0
"""
DEFECT = (
    '"bearing.defect.width_mm" = { uniform = [0.2, 0.5] }, '
    '"bearing.defect.angle_deg" = { uniform = [250.0, 290.0] }'
)
RECIPE = f"""\
name = "rig"
scenario = "rig_base.toml"
seed = 5
shard_records = 8
[group_by]
"bearing.housing_frequency_hz" = 1000.0
[vary]
"bearing_rig.shaft_speed_rpm" = {{ uniform = [1730.0, 1800.0] }}
"bearing.housing_frequency_hz" = {{ uniform = [2000.0, 5000.0] }}
"sensor.noise_rms_si" = {{ loguniform = [1.0, 10.0] }}
[[stratum]]
name = "none"
n_records = 12
[[stratum]]
name = "outer"
n_records = 12
vary = {{ "bearing.defect.location" = "outer", {DEFECT} }}
[[stratum]]
name = "inner"
n_records = 12
vary = {{ "bearing.defect.location" = "inner", {DEFECT} }}
"""
SKF6205 = {"elements": 9, "element_diameter_mm": 7.94, "pitch_diameter_mm": 39.04}


def _record(defect, seed=11, rpm=1760.0, fh=3500.0):
    b = {"housing_frequency_hz": fh}
    if defect:
        b["defect"] = {"location": defect, "width_mm": 0.3}
    return simulate(
        scenario_from_dict(
            {
                "bearing_rig": {"shaft_speed_rpm": rpm},
                "bearing": b,
                "sensor": {
                    "sample_rate_hz": 12000.0,
                    "duration_s": 1.0,
                    "noise_rms_si": 3.0,
                    "seed": seed,
                },
            }
        )
    )


def test_features_do_not_depend_on_the_level_or_unit():
    r = _record("outer")
    stage = BearingFeatures(fs=r.fs, **SKF6205)
    a = stage.fit_transform(with_speed(r.signal, 1760 / 60))[0]
    g = stage.transform(with_speed(r.signal / 9.80665, 1760 / 60))[0]  # the same record in g
    assert a.shape == (len(BEARING_FEATURE_NAMES),)
    np.testing.assert_allclose(g, a, rtol=1e-6, atol=1e-9)
    named = dict(zip(BEARING_FEATURE_NAMES, a, strict=True))
    assert named["bpfo_agreement"] >= 2 and named["bpfo_score"] > 20
    assert named["bpfi_score"] == 0.0


def test_features_of_a_family_the_spectrum_cannot_show_are_nan():
    x = np.random.default_rng(0).standard_normal(12000)
    brg = BearingFeatures(fs=12000.0, **SKF6205).fit(with_speed(x, 1.0))._bearing()
    f = dict(zip(BEARING_FEATURE_NAMES, bearing_features(x, 12000.0, 0.05, brg), strict=True))
    # at 3 rpm the FTF-spaced lines of 2 BSF are closer to 0 Hz than the SES resolves
    assert any(np.isnan(v) for k, v in f.items() if k.endswith("_h1_snr_db"))


@pytest.fixture(scope="module")
def rig_model(tmp_path_factory):
    d = tmp_path_factory.mktemp("rig")
    (d / "rig_base.toml").write_text(BASE)
    (d / "rig.toml").write_text(RECIPE)
    generate(load_recipe(d / "rig.toml"), d / "data", jobs=2)
    ds = load(d / "data")
    model, report = train(ds, "bearing_defect", folds=3)
    return d, ds, model, report


def test_grouped_cv_of_the_rig_dataset(rig_model):
    d, ds, model, report = rig_model
    recipe = load_recipe(d / "rig.toml")  # record i is the recipe's scenario i, simulated
    for i in (0, 30):
        np.testing.assert_array_equal(
            ds.signals[i], simulate(recipe.scenario(i)).signal.astype(np.float32)
        )
    assert ds.manifest["machine"]["teeth"] == [] and ds.manifest["machine"]["kind"] == "bearing_rig"
    assert report.classes == ("inner", "none", "outer")
    assert (
        report.cv_accuracy >= 0.85
    )  # measured 0.97 (one healthy called outer): 0.2-0.5 mm, 1-10 m/s^2
    assert model.info.features == BEARING_FEATURE_NAMES and model.info.teeth == ()
    with pytest.raises(ModelError, match="names no gear teeth"):
        train(ds, "crack_severity", folds=3)


def test_model_file_and_predict_on_a_mat_file(rig_model, tmp_path):
    _, _, model, _ = rig_model
    path = save_model(model, tmp_path / "rig.skops")
    back = load_model(path)
    rec = _record("inner", seed=99, rpm=1790.0, fh=4200.0)
    w = predict_windows(back, rec.signal, rec.fs, 1790.0, window_s=0.5)
    assert [x["label"] for x in w] == ["inner", "inner"]
    mat = tmp_path / "r.mat"  # as CWRU ships its records: a column vector in g, an RPM scalar
    scipy.io.savemat(mat, {"X1_DE_time": rec.signal[:, None] / 9.80665, "X1RPM": 1790.0})
    out = subprocess.run(
        [
            sys.executable, "-m", "gearmon", "predict", str(path), str(mat), "--fs", "12000",
            "--column", "X1_DE_time", "--unit", "g", "--rpm", "1790", "--json",
        ],
        capture_output=True, text=True,
    )  # fmt: skip
    assert out.returncode == 0, out.stderr
    labels = [x["label"] for x in json.loads(out.stdout)["windows"]]
    assert labels == ["inner", "inner"]
    with pytest.raises(ModelError, match="without gears"):
        predict_windows(back, rec.signal, rec.fs, 1790.0, teeth=(36, 90))
    with pytest.raises(ModelError, match=r"speed \[rev/min\] 1500 is outside"):
        predict_windows(back, rec.signal, rec.fs, 1500.0)
