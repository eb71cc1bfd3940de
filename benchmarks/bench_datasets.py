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
import math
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
            for i in sel[:: max(1, len(sel) // 12)][:12]:  # across the strata
                t = time.perf_counter()
                rec = simulate(recipe.scenario(int(i)))
                x = rec.signal.astype(np.float32)[None, :]
                costs.append(time.perf_counter() - t)
                t = time.perf_counter()
                write_signals(tmp / f"w{i}.npy", x, "npy")
                writes.append(time.perf_counter() - t)
        median = statistics.median(costs) + statistics.median(writes)
        print(
            f"one record: {statistics.median(costs) * 1e3:.0f} ms simulation (median of 12 across "
            "the strata), "
            f"{statistics.median(writes) * 1e3:.1f} ms writing; {cores} cores"
        )
        n = args.records
        runs = {}

        def timed(name, **kw):
            stamps = []
            t0 = time.perf_counter()
            generate(recipe, tmp / name.replace(" ", "_"), limit=n,
                     on_shard=lambda m: stamps.append((time.perf_counter(), m["records"])), **kw)  # fmt: skip
            wall = time.perf_counter() - t0
            # steady state: the records finished after the first shard, over the time between
            # the first and the last shard (worker start-up and imports left out)
            after = sum(r for _, r in stamps[1:])
            steady = after / (stamps[-1][0] - stamps[0][0]) if len(stamps) > 1 else math.nan
            runs[name] = (wall, steady)

        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            for jobs in (1, 2, 4):
                timed(f"joblib {jobs}", jobs=jobs)
            from distributed import Client, LocalCluster

            for workers in (2, 4):
                with (
                    LocalCluster(n_workers=workers, threads_per_worker=1, processes=True,
                                 dashboard_address=None) as cl,
                    Client(cl) as client,
                ):  # fmt: skip
                    client.run(warm_up)
                    timed(f"dask {workers}", scheduler=client)
        for name, (wall, steady) in runs.items():
            workers = int(name.split()[-1])
            ideal = min(workers, cores) / median
            print(
                f"{name:>9}: {n} records, wall {wall:5.1f} s ({n / wall:5.2f} records/s); steady "
                f"{steady:5.2f} records/s = {steady / ideal:.2f} of min(workers, cores) / median "
                "record cost (target >= 0.9)"
            )
        r1, r2 = runs["joblib 1"][1], runs["joblib 2"][1]
        print(f"2 joblib workers / 1, steady: {r2 / r1:.2f}x (target >= 1.8)")
        for w in (2, 4):
            ratio = runs[f"joblib {w}"][1] / runs[f"dask {w}"][1]
            print(f"joblib {w} / dask {w} steady rate: {ratio:.3f} (dask within 10 %: 0.9-1.1)")
        ds = load(tmp / "joblib_1")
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
