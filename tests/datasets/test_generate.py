"""Generation: the same dataset on any number or kind of workers, resumed after a kill,
never written over another recipe's; the directory's reader."""

from __future__ import annotations

import filecmp
import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest
from tiny_recipe import RECIPE, write_recipe

from gearmon.datasets import load
from gearmon.datasets.generate import DatasetWarning, generate
from gearmon.datasets.recipe import load_recipe
from gearmon.datasets.store import info
from gearmon.errors import DatasetError
from gearmon.simulator import simulate


@pytest.fixture
def tiny(tmp_path: Path) -> Path:
    """The tiny recipe (tests/datasets/tiny_recipe.py) in a temporary directory."""
    return write_recipe(tmp_path / "recipe")


def _same(a: Path, b: Path) -> None:
    """Two dataset directories hold the same bytes (signals, metadata, sidecars, manifest)."""
    names = sorted(p.relative_to(a).as_posix() for p in a.rglob("*") if p.is_file())
    assert names == sorted(p.relative_to(b).as_posix() for p in b.rglob("*") if p.is_file())
    for n in names:
        if n == "README.md" or n.endswith("dataset.json"):
            continue  # the card and the description name the recipe's path
        assert filecmp.cmp(a / n, b / n, shallow=False), n


@pytest.fixture(scope="module")
def serial(tmp_path_factory):
    d = tmp_path_factory.mktemp("serial")
    recipe = load_recipe(write_recipe(d / "recipe"))
    generate(recipe, d / "out")
    return recipe, d / "out"


def test_records_are_the_simulated_scenarios(serial):
    recipe, out = serial
    ds = load(out, verify=True)
    assert len(ds) == 10 and ds.signals.shape == (10, 1000) and ds.signals.dtype == np.float32
    assert list(ds.metadata["index"]) == list(range(10))
    for i in (0, 7):
        rec = simulate(recipe.scenario(i))
        assert np.array_equal(ds.signals[i], rec.signal.astype(np.float32))
        row = ds.metadata.iloc[i]
        assert row["seed"] == rec.metadata["seed"]
        assert row["crack_severity"] == rec.metadata["crack_severity"]
    m = ds.metadata
    assert set(m["condition"]) == {"healthy", "crack"}
    assert (m.loc[m["stratum"] == "healthy", "crack_severity"] == "none").all()
    assert np.allclose(m["fluctuation_fraction"], m["load.amplitude_nm"] / m["load_torque_nm"])
    assert ds.manifest["counts"]["stratum"] == {"cracked": 5, "healthy": 5}
    # the lazy array: slices, index arrays, masks, negative indices, batches
    whole = np.asarray(ds.signals)
    assert np.array_equal(ds.signals[2:9:3], whole[2:9:3])
    assert np.array_equal(ds.signals[[9, 0, 4]], whole[[9, 0, 4]])
    assert np.array_equal(ds.signals[m["condition"] == "crack"], whole[5:])
    assert np.array_equal(ds.signals[-1], whole[9])
    got = [(len(meta), sig.shape) for meta, sig in ds.batches(4)]
    assert got == [(4, (4, 1000)), (4, (4, 1000)), (2, (2, 1000))]
    with pytest.raises(IndexError):
        ds.signals[10]


@pytest.mark.slow
def test_two_workers_give_the_same_bytes(serial, tmp_path):
    recipe, out = serial
    generate(recipe, tmp_path / "two", jobs=2)
    _same(out, tmp_path / "two")


@pytest.mark.slow
def test_a_dask_cluster_gives_the_same_bytes(serial, tmp_path):
    distributed = pytest.importorskip("distributed")
    recipe, out = serial
    with (
        distributed.LocalCluster(
            n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None
        ) as cluster,
        distributed.Client(cluster) as client,
    ):
        generate(recipe, tmp_path / "dask", scheduler=client)
        generate(recipe, tmp_path / "dask_address", scheduler=cluster.scheduler_address)
    _same(out, tmp_path / "dask")
    _same(out, tmp_path / "dask_address")


def test_parquet_shards_and_float64(tmp_path, serial):
    _, out = serial
    text = RECIPE.replace(
        "shard_records = 4", 'shard_records = 4\nformat = "parquet"\ndtype = "float64"'
    )
    recipe = load_recipe(write_recipe(tmp_path / "r", text))
    generate(recipe, tmp_path / "pq")
    ds = load(tmp_path / "pq", verify=True)
    assert ds.signals.dtype == np.float64
    assert np.array_equal(ds.signals[:].astype(np.float32), np.asarray(load(out).signals))
    assert np.array_equal(ds.signals[6], simulate(recipe.scenario(6)).signal)


def test_limit_and_resume_and_refusals(tiny, tmp_path):
    recipe = load_recipe(tiny)
    d = tmp_path / "lim"
    m = generate(recipe, d, limit=4)
    assert m["records"] == 4 and list(load(d).metadata["index"]) == [0, 1, 5, 6]
    # the full run is other settings: refused without overwrite, named
    with pytest.raises(DatasetError, match=r"other settings.*--overwrite"):
        generate(recipe, d)
    other = load_recipe(write_recipe(tmp_path / "other", RECIPE.replace("seed = 3", "seed = 4")))
    with pytest.raises(DatasetError, match=r"another recipe.*'tiny'.*--overwrite"):
        generate(other, d)
    generate(other, d, overwrite=True)
    assert load(d).manifest["identity"]["recipe_sha256"] == other.sha256
    # a directory with foreign files is never written into
    foreign = tmp_path / "foreign"
    foreign.mkdir()
    (foreign / "thesis.tex").write_text("x")
    for ow in (False, True):
        with pytest.raises(DatasetError, match=r"holds other files.*thesis.tex"):
            generate(recipe, foreign, overwrite=ow)
    assert (foreign / "thesis.tex").read_text() == "x"
    with pytest.raises(DatasetError, match="parent does not exist"):
        generate(recipe, tmp_path / "no" / "such")


def test_a_finished_shard_is_kept_a_damaged_one_remade(serial, tmp_path):
    recipe, out = serial
    d = tmp_path / "partial"
    made = []
    generate(recipe, d, on_shard=lambda m: made.append(m["shard"]))
    assert made == [0, 1, 2]
    (d / "manifest.json").unlink()
    with pytest.raises(DatasetError, match=r"not finished.*run the same"):
        load(d)
    assert info(d)["finished"] is False
    shard1 = d / "shards" / "shard-000001.npy"
    shard1.write_bytes(shard1.read_bytes()[:-8] + b"\0" * 8)  # damaged after its sidecar
    made.clear()
    generate(recipe, d, on_shard=lambda m: made.append(m["shard"]))
    assert made == [1]
    _same(out, d)
    made.clear()  # the same dataset with overwrite: made afresh (after a simulator change)
    generate(recipe, d, overwrite=True, on_shard=lambda m: made.append(m["shard"]))
    assert sorted(made) == [0, 1, 2]
    _same(out, d)


def test_damaged_datasets_are_refused(serial, tmp_path):
    import shutil

    _, out = serial
    d = tmp_path / "copy"
    shutil.copytree(out, d)
    (d / "shards" / "shard-000002.npy").write_bytes(b"\x93NUMPY garbage")
    with pytest.raises(DatasetError, match=r"shard-000002.npy.*checksum"):
        load(d, verify=True)
    with pytest.raises(DatasetError, match=r"shard-000002.npy.*cannot read the shard"):
        load(d).signals[9]
    (d / "shards" / "shard-000000.npy").unlink()
    with pytest.raises(DatasetError, match=r"shard-000000.npy is missing"):
        load(d)
    with pytest.raises(DatasetError, match="not a gearmon dataset"):
        load(tmp_path)


def test_repeated_warnings_are_counted_once_per_kind(tmp_path):
    text = RECIPE.replace("uniform = [5.0, 70.0]", "uniform = [75.0, 80.0]")  # detached teeth
    recipe = load_recipe(write_recipe(tmp_path / "r", text))
    with pytest.warns(DatasetWarning) as caught:
        m = generate(recipe, tmp_path / "w")
    kinds = [w for w in m["warnings"] if "DetachedTooth" in w]
    assert len(kinds) == 1 and m["warnings"][kinds[0]]["count"] == 5
    mine = [str(w.message) for w in caught if "DetachedTooth" in str(w.message)]
    assert len(mine) == 1 and mine[0].startswith("5 of 10 records warned: record 5:")


def test_a_record_that_fails_names_its_index(tmp_path):
    text = RECIPE.replace("uniform = [5.0, 70.0]", "uniform = [95.0, 99.0]")  # no tooth left
    recipe = load_recipe(write_recipe(tmp_path / "r", text))
    with pytest.raises(DatasetError, match=r"recipe 'tiny' record 5: .*TVMS"):
        generate(recipe, tmp_path / "f")


@pytest.mark.slow
def test_killed_then_resumed_gives_the_same_dataset(serial, tmp_path):
    """SIGKILL the command after its first shard, run it again: the dataset of an
    uninterrupted run, no shard made twice, no temporary left."""
    recipe, out = serial
    d = tmp_path / "killed"
    argv = [sys.executable, "-m", "gearmon", "dataset", "generate", str(recipe.path), "-o", str(d)]
    proc = subprocess.Popen(argv, stderr=subprocess.PIPE, start_new_session=True)
    deadline = time.monotonic() + 120
    while not (d / "shards" / "shard-000000.json").exists():
        assert proc.poll() is None and time.monotonic() < deadline
        time.sleep(0.01)
    os.killpg(proc.pid, signal.SIGKILL)
    proc.wait()
    assert not (d / "manifest.json").exists()
    done = subprocess.run(argv, capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
    assert "resuming: " in done.stderr
    _same(out, d)
    assert not [p for p in d.rglob(".*") if p.name.endswith((".part", ".part.npy", ".part.json"))]
    meta = json.loads((d / "manifest.json").read_text())
    assert [s["first_index"] for s in meta["shards"]] == [0, 4, 8]


@pytest.mark.slow
def test_relative_directories_with_reused_workers(serial, tmp_path, monkeypatch):
    """loky reuses its worker processes, whose working directory is the first caller's: a
    relative DIR must still land where this call is (it once landed in the first's)."""
    recipe, out = serial
    for sub in ("first", "second"):
        (tmp_path / sub).mkdir()
        monkeypatch.chdir(tmp_path / sub)
        generate(recipe, "data", jobs=2)
        _same(out, tmp_path / sub / "data")
