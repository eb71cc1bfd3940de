"""``gearmon dataset import``: measured files + a labels table -> the dataset layout."""

from __future__ import annotations

import subprocess
import sys

import numpy as np
import pytest
import scipy.io

from gearmon.datasets.measured import SIGNAL_NAME, import_records
from gearmon.datasets.store import load
from gearmon.errors import DatasetError, SignalError

G = 9.80665


@pytest.fixture()
def files(tmp_path):
    d = tmp_path / "files"
    d.mkdir()
    rng = np.random.default_rng(0)
    a = rng.standard_normal(2500)
    b = rng.standard_normal(1000)
    scipy.io.savemat(d / "a.mat", {"X1_DE_time": a[:, None], "X1RPM": 1797.0})
    (d / "b.csv").write_text(
        "time_s,acc_g\n" + "".join(f"{i / 1000},{v}\n" for i, v in enumerate(b))
    )
    return d, a, b


def test_the_unit_comes_from_the_column_suffix_or_unit(files, tmp_path):
    d, _, b = files
    labels = tmp_path / "labels.csv"
    labels.write_text("file,speed_rpm,label\nb.csv,1750,healthy\na.mat,1797,bearing\n")
    with pytest.raises(DatasetError, match="row 2: column 'X1_DE_time' names no unit"):
        import_records(d, labels, tmp_path / "x", fs=1000.0, column=None)
    labels.write_text("file,speed_rpm,label\nb.csv,1750,healthy\n")
    import_records(d, labels, tmp_path / "x")  # acc_g: in g, the rate from time_s
    np.testing.assert_allclose(load(tmp_path / "x").signals[0], (b * G).astype(np.float32))


def test_import_and_load(files, tmp_path):
    d, a, b = files
    scipy.io.savemat(d / "c.mat", {"X1_DE_time": b[:, None]})
    labels = tmp_path / "labels.csv"
    labels.write_text(
        "file;speed_rpm;bearing_defect;group\na.mat;1797;inner;rig1\nc.mat;1750;none;rig2\n"
    )
    m = import_records(
        d, labels, tmp_path / "ds", fs=1000.0, column="X1_DE_time", unit="g", window_s=1.0,
        bearing={"elements": 9, "element_diameter_mm": 7.94, "pitch_diameter_mm": 39.04,
                 "contact_angle_deg": 0.0},
    )  # fmt: skip
    assert m["records"] == 3 and m["counts"]["bearing_defect"] == {"inner": 2, "none": 1}
    ds = load(tmp_path / "ds", verify=True)
    assert ds.signal_name == SIGNAL_NAME and ds.fs == 1000.0
    meta = ds.metadata
    assert list(meta["file"]) == ["a.mat", "a.mat", "c.mat"]
    assert list(meta["window"]) == [0, 1, 0] and list(meta["group"]) == ["rig1", "rig1", "rig2"]
    assert list(meta["speed_rpm"]) == [1797.0, 1797.0, 1750.0]
    np.testing.assert_allclose(ds.signals[1], (a[1000:2000] * G).astype(np.float32))
    with pytest.raises(DatasetError, match="holds a dataset; use --overwrite"):
        import_records(d, labels, tmp_path / "ds", fs=1000.0, column="X1_DE_time", unit="g")


@pytest.mark.parametrize(
    ("table", "message"),
    [
        ("file,speed_rpm,label\n../x.mat,1797,none\n", "outside the directory"),
        ("file,speed_rpm,label\na.mat,fast,none\n", "row 1: speed_rpm must be a number"),
        ("file,speed_rpm,label\na.mat,1797,broken\n", "condition must be one of"),
        ("file,speed_rpm\na.mat,1797\n", "no label column"),
        ("file,speed_rpm,label,colour\na.mat,1797,none,red\n", "column 'colour' is not"),
        ("file,label\na.mat,none\n", "no column 'speed_rpm'"),
        ("file,speed_rpm,label\na.mat,1797\n", "line 2 has 2 fields where the header has 3"),
        ("file,speed_rpm,label\nmissing.mat,1797,none\n", "row 1: .*missing.mat: no such file"),
    ],
)
def test_labels_table_refusals_name_the_row(files, tmp_path, table, message):
    d, _, _ = files
    labels = tmp_path / "labels.csv"
    labels.write_text(table)
    with pytest.raises((DatasetError, SignalError), match=message):
        import_records(d, labels, tmp_path / "ds", fs=1000.0, column="X1_DE_time", unit="g")
    assert not (tmp_path / "ds").exists()  # nothing written before the table is read through


def test_short_file_and_rates_that_differ(files, tmp_path):
    d, _, b = files
    labels = tmp_path / "labels.csv"
    labels.write_text("file,speed_rpm,label\na.mat,1797,healthy\n")
    with pytest.raises(DatasetError, match=r"a.mat \(2.5 s\) is shorter than one window of 3 s"):
        import_records(d, labels, tmp_path / "ds", fs=1000.0, unit="g", window_s=3.0)
    (d / "fast.csv").write_text(
        "time_s,acc_g\n" + "".join(f"{i / 2000},{v}\n" for i, v in enumerate(b))
    )
    labels.write_text("file,speed_rpm,label\nb.csv,1797,healthy\nfast.csv,1797,healthy\n")
    with pytest.raises(DatasetError, match="sampled at 2000 Hz, the first file at 1000 Hz"):
        import_records(d, labels, tmp_path / "ds", window_s=0.5)


def test_import_command_exit_status(files, tmp_path):
    d, _, _ = files
    labels = tmp_path / "labels.csv"
    labels.write_text("file,speed_rpm,label\nb.csv,1797,healthy\n")
    out = tmp_path / "ds"
    run = [sys.executable, "-m", "gearmon", "dataset", "import", str(d), "--labels", str(labels)]
    p = subprocess.run([*run, "-o", str(out), "--window-s", "0.5"], capture_output=True, text=True)
    assert p.returncode == 0, p.stderr
    assert "2 records of 500 samples at 1000 Hz in 1 groups; condition: healthy 2" in p.stdout
    p = subprocess.run([*run, "-o", str(out)], capture_output=True, text=True)
    assert p.returncode == 2 and "use --overwrite" in p.stderr and "Traceback" not in p.stderr


def test_an_interrupted_import_is_made_again_by_the_same_command(files, tmp_path):
    d, _, _ = files
    labels = tmp_path / "labels.csv"
    labels.write_text("file,speed_rpm,label\nb.csv,1797,healthy\n")
    out = tmp_path / "ds"
    import_records(d, labels, out, window_s=0.5)
    (out / "manifest.json").unlink()  # killed before its last write
    with pytest.raises(DatasetError, match="run the same gearmon dataset import command"):
        load(out)
    import_records(d, labels, out, window_s=0.5)  # no --overwrite needed
    assert len(load(out)) == 2
    labels.write_text("file,speed_rpm,label\nb.csv,1797,bearing\n")  # other inputs: refused
    (out / "manifest.json").unlink()
    with pytest.raises(DatasetError, match="use --overwrite"):
        import_records(d, labels, out, window_s=0.5)
