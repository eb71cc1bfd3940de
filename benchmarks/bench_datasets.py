"""Dataset generation throughput and feature cost, as ratios measured in the same run.

- the median cost of one record of ``crack_severity`` (scenario, simulation, float32 cast,
  its row; one process) and of writing it;
- the wall time of the same N records (shards of 5) with 1 and 2 joblib workers, and with a
  dask.distributed ``LocalCluster`` of 2 and of 4 single-threaded worker processes against
  joblib with as many; targets (the datasets issue): throughput >= 0.9 x workers / median
  record cost (for workers <= cores), 2 workers >= 1.8 x one, dask within 10 % of joblib;
- the crack features per 1 s record (target <= 10 ms).

Run ``python -m benchmarks.bench_datasets [--records 40]``.
"""

from __future__ import annotations

import argparse
import os
import statistics
import sys
import tempfile
import time
import warnings
from pathlib import Path

import numpy as np

from gearmon.datasets.generate import generate
from gearmon.datasets.recipe import load_recipe
from gearmon.datasets.store import load, write_signals
from gearmon.diagnostics.synchronous_features import crack_features
from gearmon.simulator import simulate
from gearmon.simulator.simulation.warm import warm_up


def _recipe(tmp: Path, shard: int):
    lib = load_recipe("crack_severity")
    text = lib.text.replace("shard_records = 100", f"shard_records = {shard}").replace(
        'scenario = "scenarios/crack_severity.toml"', f'scenario = "{lib.base_path}"'
    )
    p = tmp / "bench_recipe.toml"
    p.write_text(text)
    return load_recipe(p)


def _wall(fn) -> float:
    t = time.perf_counter()
    fn()
    return time.perf_counter() - t


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--records", type=int, default=40)
    args = ap.parse_args(argv)
    cores = os.cpu_count() or 1
    warm_up()
    with tempfile.TemporaryDirectory() as tmp:
        tmp = Path(tmp)
        recipe = _recipe(tmp, 5)
        sel = recipe.select(args.records)
        costs, writes = [], []
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            for i in sel[:12]:
                t = time.perf_counter()
                rec = simulate(recipe.scenario(int(i)))
                x = rec.signal.astype(np.float32)[None, :]
                costs.append(time.perf_counter() - t)
                t = time.perf_counter()
                write_signals(tmp / f"w{i}.npy", x, "npy")
                writes.append(time.perf_counter() - t)
        median = statistics.median(costs) + statistics.median(writes)
        print(
            f"one record: {statistics.median(costs) * 1e3:.0f} ms simulation (median of 12), "
            f"{statistics.median(writes) * 1e3:.1f} ms writing; {cores} cores"
        )
        n = args.records
        walls = {}
        for jobs in (1, 2):
            walls[f"joblib {jobs}"] = _wall(
                lambda j=jobs: generate(recipe, tmp / f"j{j}", jobs=j, limit=n)
            )
        from distributed import Client, LocalCluster

        for workers in (2, 4):
            walls[f"joblib {workers}"] = walls.get(f"joblib {workers}") or _wall(
                lambda w=workers: generate(recipe, tmp / f"jj{w}", jobs=w, limit=n)
            )
            with (
                LocalCluster(
                    n_workers=workers, threads_per_worker=1, processes=True, dashboard_address=None
                ) as cl,
                Client(cl) as client,
            ):
                client.run(warm_up)
                walls[f"dask {workers}"] = _wall(
                    lambda c=client, w=workers: generate(
                        recipe, tmp / f"d{w}", scheduler=c, limit=n
                    )
                )
        for name, w in walls.items():
            workers = int(name.split()[-1])
            ideal = min(workers, cores) / median
            print(
                f"{name:>9}: {n} records in {w:6.1f} s = {n / w:5.2f} records/s; "
                f"{n / w / ideal:.2f} of min(workers, cores) / median record cost"
            )
        print(f"2 joblib workers / 1: {walls['joblib 1'] / walls['joblib 2']:.2f}x (target >= 1.8)")
        for w in (2, 4):
            print(
                f"dask {w} / joblib {w} wall: {walls[f'dask {w}'] / walls[f'joblib {w}']:.3f} (target <= 1.10)"
            )
        ds = load(tmp / "j1")
        sig = np.asarray(ds.signals, dtype=np.float64)
        hz = ds.metadata["speed_rpm"].to_numpy() / 60
        crack_features(sig[:2], ds.fs, hz[:2], 36)
        t = time.perf_counter()
        reps = 3
        for _ in range(reps):
            crack_features(sig, ds.fs, hz, 36)
        per = (time.perf_counter() - t) / (reps * len(sig))
        print(f"crack features: {per * 1e3:.2f} ms per 1 s record (target <= 10 ms)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
