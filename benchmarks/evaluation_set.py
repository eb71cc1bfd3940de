"""The evaluation set the classifier benchmarks read: a given dataset directory, or a fresh
``--limit`` records of ``crack_severity`` generated into a temporary directory."""

from __future__ import annotations

import argparse
import contextlib
import tempfile
from collections.abc import Iterator
from pathlib import Path

from gearmon.datasets.generate import generate
from gearmon.datasets.recipe import load_recipe


def arguments(description: str, argv: list[str] | None) -> argparse.Namespace:
    """``--dataset DIR``, ``--limit N`` (default 800), ``--jobs N`` (default 2)."""
    ap = argparse.ArgumentParser(description=description)
    ap.add_argument("--dataset", type=Path, help="a dataset of crack_severity (default: make one)")
    ap.add_argument("--limit", type=int, default=800, help="records to make without --dataset")
    ap.add_argument("--jobs", type=int, default=2)
    return ap.parse_args(argv)


@contextlib.contextmanager
def evaluation_set(args: argparse.Namespace) -> Iterator[Path]:
    """The dataset directory to evaluate on (a temporary one is removed afterwards)."""
    if args.dataset is not None:
        yield args.dataset
        return
    with tempfile.TemporaryDirectory() as tmp:
        d = Path(tmp) / "crack_severity"
        generate(load_recipe("crack_severity"), d, jobs=args.jobs, limit=args.limit)
        yield d
