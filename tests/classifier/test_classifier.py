"""The classifier: grouped CV, only signal + fs + speed reach it, safe model files, predict."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
import skops.io as sio
from sklearn.linear_model import LogisticRegression

from gearmon.classifier.model import (
    G,
    ModelError,
    dataset_features,
    load_model,
    predict_windows,
    save_model,
    train,
)
from gearmon.datasets.generate import generate
from gearmon.datasets.recipe import load_recipe
from gearmon.datasets.store import Dataset, load
from gearmon.errors import GearmonWarning, OutputError

# the tiny recipe of the dataset tests (tests/datasets/tiny_recipe.py)
sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "datasets"))
from tiny_recipe import BASE, RECIPE, write_recipe

pytestmark = pytest.mark.slow

CLASSES = RECIPE.replace("n_records = 5", "n_records = 20").replace(
    "uniform = [5.0, 70.0]", "uniform = [50.0, 65.0]"
)


@pytest.fixture(scope="module")
def small_dataset(tmp_path_factory):
    d = tmp_path_factory.mktemp("classifier")
    recipe = load_recipe(write_recipe(d / "recipe", CLASSES, BASE.replace("0.05", "0.2")))
    generate(recipe, d / "data", jobs=2)
    return load(d / "data")


@pytest.fixture(scope="module")
def trained(small_dataset):
    X = dataset_features(small_dataset, 36, difference=True)
    model, report = train(small_dataset, "crack_severity", folds=4, features=X)
    return X, model, report


def test_grouped_cv_separates_healthy_from_severe(small_dataset, trained):
    _, model, report = trained
    assert report.classes == ("none", "severe")
    assert report.cv_accuracy >= 0.9  # 50-65 % cracks at 20 dB on the pinion: well apart
    assert sum(map(sum, report.confusion)) == len(small_dataset) == 40
    assert set(report.per_class_recall) == {"none", "severe"}
    assert report.n_groups == small_dataset.metadata["group"].nunique()
    assert model.info.speed_rpm[0] >= 1200 and model.info.speed_rpm[1] < 1800
    assert model.info.teeth == (36, 90) and model.info.unit == "m/s2"
    assert next(iter(report.importance)) in model.info.features


def test_only_the_signal_and_the_speed_reach_the_model(small_dataset, trained):
    """Every metadata column but the target, the groups and the speed shuffled: the same CV."""
    _, _, report = trained
    meta = small_dataset.metadata.copy()
    rng = np.random.default_rng(0)
    keep = {"crack_severity", "group", "speed_rpm"}
    for col in meta.columns:
        if col not in keep:
            meta[col] = meta[col].to_numpy()[rng.permutation(len(meta))]
    shuffled = Dataset(small_dataset.directory, small_dataset.manifest, meta, small_dataset.signals)
    _, again = train(shuffled, "crack_severity", folds=4)
    assert np.array_equal(again.predictions, report.predictions)


def test_model_file_round_trip_and_untrusted_files(small_dataset, trained, tmp_path):
    _, model, _ = trained
    path = save_model(model, tmp_path / "m.skops")
    back = load_model(path)
    assert back.info == model.info
    x = np.asarray(small_dataset.signals[25], dtype=np.float64)
    rpm = float(small_dataset.metadata["speed_rpm"].iloc[25])
    a = predict_windows(model, x, small_dataset.fs, rpm)
    b = predict_windows(back, x, small_dataset.fs, rpm)
    assert a == b and len(a) == 1 and a[0]["label"] == "severe"
    assert abs(sum(a[0]["probabilities"].values()) - 1) < 1e-9
    # the same signal in g, said so: the same call
    c = predict_windows(back, x / G, small_dataset.fs, rpm, unit="g")
    assert c[0]["probabilities"] == pytest.approx(a[0]["probabilities"], rel=1e-9)
    with pytest.raises(OutputError, match="exists"):
        save_model(model, path)
    foreign = tmp_path / "foreign.skops"
    sio.dump({"pipeline": LogisticRegression(), "info": {}}, foreign)
    with pytest.raises(ModelError, match=r"refused unread.*LogisticRegression"):
        load_model(foreign)
    junk = tmp_path / "junk.skops"
    junk.write_bytes(b"PK\x03\x04 not a zip")
    with pytest.raises(ModelError, match="not a gearmon model file"):
        load_model(junk)


def test_input_outside_the_trained_ranges(small_dataset, trained):
    _, model, _ = trained
    x = np.asarray(small_dataset.signals[0], dtype=np.float64)
    with pytest.raises(
        ModelError, match=r"speed \[rev/min\] 3000 is outside the trained range \[12"
    ):
        predict_windows(model, x, small_dataset.fs, 3000.0)
    with pytest.raises(ModelError, match=r"sample rate \[Hz\] 10000 is outside"):
        predict_windows(model, x[::2], 10000.0, 1500.0)
    with pytest.raises(ModelError, match=r"teeth \(20, 50\) differ"):
        predict_windows(model, x, small_dataset.fs, 1500.0, teeth=(20, 50))
    out = predict_windows(model, x, small_dataset.fs, 3000.0, allow_out_of_range=True)
    assert out[0]["in_range"] is False


def _gearmon(*argv):
    return subprocess.run([sys.executable, "-m", "gearmon", *argv], capture_output=True, text=True)


def test_train_and_predict_on_csv(small_dataset, tmp_path):
    """The commands end to end: train on the dataset, predict on CSV records made by
    `gearmon simulate` outside the dataset pipeline."""
    model = tmp_path / "m.skops"
    done = _gearmon(
        "train",
        str(small_dataset.directory),
        "-o",
        str(model),
        "--folds",
        "4",
        "--json",
        "--confusion",
        str(tmp_path / "cm.png"),
    )
    assert done.returncode == 0, done.stderr
    rep = json.loads(done.stdout)
    for key in ("cv_accuracy", "cv_macro_f1", "classes", "n_records", "per_class_recall"):
        assert key in rep
    assert (tmp_path / "cm.png").stat().st_size > 5000
    for scenario, expected in (("healthy", "none"), ("crack_50", "severe")):
        toml = tmp_path / f"{scenario}.toml"
        toml.write_text(
            f'base = "{scenario}"\n[operation]\ninput_speed_rpm = 1500\nload_torque_nm = 250\n'
            '[sensor]\nsample_rate_hz = 20000\nduration_s = 0.6\nquantity = "acceleration"\n'
            "noise_snr_db = 20.0\n"
        )
        csv = tmp_path / f"{scenario}.csv"
        assert _gearmon("simulate", str(toml), "-o", str(csv)).returncode == 0
        done = _gearmon("predict", str(model), str(csv), "--rpm", "1500", "--json")
        assert done.returncode == 0, done.stderr
        windows = json.loads(done.stdout)["windows"]
        assert len(windows) == 3  # 0.6 s in windows of the trained 0.2 s
        assert [w["label"] for w in windows] == [expected] * 3
        assert all(w["in_range"] for w in windows)
    done = _gearmon("predict", str(model), str(csv), "--rpm", "2500")
    assert done.returncode == 2 and done.stderr.count("\n") == 1
    assert "speed [rev/min] 2500 is outside the trained range" in done.stderr
    done = _gearmon(
        "predict", str(model), str(csv), "--rpm", "2500", "--allow-out-of-range", "--json"
    )
    assert done.returncode == 0 and not json.loads(done.stdout)["windows"][0]["in_range"]
    disp = tmp_path / "disp.csv"
    pd.DataFrame(
        {"time_s": np.arange(4000) / 20000, "pinion_y_displacement_m": np.zeros(4000)}
    ).to_csv(disp, index=False)
    done = _gearmon("predict", str(model), str(disp), "--rpm", "1500")
    assert done.returncode == 2 and "is not an acceleration" in done.stderr


def test_a_feature_with_no_value_in_a_fold_does_not_stop_training(tmp_path):
    """Too few strong records for a template: its columns are NaN in every row, which the
    trees' binning (scikit-learn 1.9) cannot take; they become a constant instead (found by
    the command-line fuzz)."""
    d = tmp_path / "tiny"
    recipe = load_recipe(
        write_recipe(d / "recipe", RECIPE.replace("n_records = 5", "n_records = 6"))
    )
    generate(recipe, d / "data")
    with pytest.warns(GearmonWarning, match="class 'incipient' has 1 record.*2 folds"):
        model, report = train(load(d / "data"), "crack_severity", folds=2)
    assert report.n_records == 12 and 0.0 <= report.cv_accuracy <= 1.0  # each fold: < 5 strong
    assert model.pipeline.named_steps["template"].templates_.shape[0] == 1  # all 12: one
