"""Benchmark of `gearmon spectrum` and `gearmon envelope` with --window-s: peak memory and speed.

Both commands stream the file and average over 1 s segments (overlap 0.5). The peak resident set
size of each child process (``resource.getrusage(RUSAGE_CHILDREN)`` in a fresh wrapper process)
is measured on a small CSV and on a large one (~2 GB by default, single column, 20 kHz): with
streaming it must not grow with the file (target < 300 MB on the large file, and large / small
below 1.5). The whole-file path (no --window-s) is measured on the small file as the baseline
that grows with the file. Files are generated in a temporary directory and removed afterwards.

Run: ``python -m benchmarks.bench_averaging [--size-gb G] [--small-gb G]``.
"""

from __future__ import annotations

import argparse
import os
import sys
import tempfile
from pathlib import Path

from benchmarks.bench_indicators import _peak_rss_mb, _write_big_csv

FS = 20_000.0
TARGET_MB = 300.0
TARGET_GROWTH = 1.5


def _commands(f: Path) -> dict[str, list[str]]:
    base = [sys.executable, "-m", "gearmon"]
    avg = ["--fs", str(FS), "--window-s", "1", "--json"]
    return {
        "spectrum --window-s 1": [*base, "spectrum", str(f), *avg],
        "envelope --window-s 1 --band": [*base, "envelope", str(f), *avg, "--band", "2000", "4000"],
    }


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--size-gb", type=float, default=2.0, help="size of the large CSV (2)")
    p.add_argument("--small-gb", type=float, default=0.1, help="size of the small CSV (0.1)")
    args = p.parse_args(argv)
    print("bench_averaging: streamed segment averaging, peak RSS and throughput")
    print(f"   python {sys.version.split()[0]}, {os.cpu_count()} CPUs")
    with tempfile.TemporaryDirectory(prefix="gearmon-bench-") as d:
        small, big = Path(d) / "small.csv", Path(d) / "big.csv"
        rows = {small: _write_big_csv(small, int(args.small_gb * 1e9))}
        whole = {
            "spectrum (whole file)": [
                sys.executable, "-m", "gearmon", "spectrum", str(small), "--fs", str(FS), "--json"
            ],
            "envelope (whole file)": [
                sys.executable, "-m", "gearmon", "envelope", str(small), "--fs", str(FS),
                "--band", "2000", "4000", "--json",
            ],
        }  # fmt: skip
        results: dict[tuple[str, Path], tuple[float, float]] = {}
        for label, cmd in {**_commands(small), **whole}.items():
            results[(label, small)] = _peak_rss_mb(cmd)
        rows[big] = _write_big_csv(big, int(args.size_gb * 1e9))
        for label, cmd in _commands(big).items():
            results[(label, big)] = _peak_rss_mb(cmd)
        print(
            f"\n   {'command':30s} {'file':>9s} {'samples':>13s} {'peak RSS':>10s} {'wall':>8s} {'MB/s':>6s}"
        )
        for (label, f), (mb, wall) in results.items():
            size = f.stat().st_size
            print(
                f"   {label:30s} {size / 1e9:7.2f}GB {rows[f]:13,d} {mb:8.1f}MB {wall:7.1f}s "
                f"{size / 1e6 / wall:6.0f}"
            )
        print()
        for label in _commands(big):
            mb_big, mb_small = results[(label, big)][0], results[(label, small)][0]
            growth = mb_big / mb_small
            ok = mb_big < TARGET_MB and growth < TARGET_GROWTH
            print(
                f"   {label:30s} large / small RSS {growth:.2f} (target < {TARGET_GROWTH}), "
                f"large {mb_big:.0f} MB (target < {TARGET_MB:.0f}) -> {'OK' if ok else 'ABOVE TARGET'}"
            )
    return 0


if __name__ == "__main__":
    sys.exit(main())
