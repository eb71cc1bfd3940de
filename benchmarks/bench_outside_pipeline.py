"""The classifier on records made outside the dataset pipeline, as a user would make them.

A model is trained on a dataset of ``crack_severity`` (``--dataset DIR``, or ``--limit``
records generated first). Then ``--records`` new conditions are drawn from the same
distribution with another master seed, and each record goes the user's way: its scenario file
(:meth:`Recipe.scenario_file`), :func:`gearmon.simulator.simulate` of that file, the record
written as CSV with its sidecar, read back by :func:`gearmon.diagnostics.io.read_signal`
and classified by :func:`gearmon.classifier.model.predict_windows` at the record's speed.
Reported: the same figures as ``bench_classifier`` (four-class accuracy, on records 2 points
from every bin edge, none-vs-incipient balanced accuracy) on these records.

Run ``python -m benchmarks.bench_outside_pipeline --dataset DIR [--records 200]``.
"""

from __future__ import annotations

import sys
import tempfile
import warnings
from pathlib import Path

import numpy as np
from joblib import Parallel, delayed
from sklearn.metrics import balanced_accuracy_score

from benchmarks.evaluation_set import arguments, evaluation_set
from gearmon.classifier.model import predict_windows, train
from gearmon.datasets.recipe import load_recipe
from gearmon.datasets.store import load
from gearmon.diagnostics.io import read_signal
from gearmon.simulator import load_scenario, simulate
from gearmon.simulator.simulation.labels import crack_severity

EDGES = (5.0, 25.0, 50.0)


def _record(
    recipe_path: Path, index: int, work: Path
) -> tuple[str, float, np.ndarray, float, float]:
    """One record the user's way: scenario file -> simulate -> CSV -> read back."""
    recipe = load_recipe(recipe_path)
    toml = work / f"r{index}.toml"
    toml.write_text(recipe.scenario_file(index))
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        scenario = load_scenario(toml)
        rec = simulate(scenario)
    path = rec.save(work / f"r{index}.csv")
    sig = read_signal(path)
    depth = max(rec.metadata["crack_depth_percent"], default=0.0)
    rpm = float(np.mean(scenario.section("operation").speed_range_rpm))
    return crack_severity(depth), depth, sig.x, sig.fs, rpm


def main(argv: list[str] | None = None) -> int:
    args = arguments(__doc__.splitlines()[0], argv)
    n = 200
    with evaluation_set(args) as d, tempfile.TemporaryDirectory() as tmp:
        work = Path(tmp)
        model, rep = train(load(d), "crack_severity", jobs=args.jobs)
        lib = load_recipe("crack_severity")
        other = work / "other_seed.toml"
        other.write_text(
            lib.text.replace(f"seed = {lib.seed}", f"seed = {lib.seed + 1}").replace(
                'scenario = "scenarios/crack_severity.toml"', f'scenario = "{lib.base_path}"'
            )
        )
        recipe = load_recipe(other)
        picks = [int(i) for i in recipe.select(n)]
        rows = Parallel(n_jobs=args.jobs)(delayed(_record)(other, i, work) for i in picks)
    truth = np.array([r[0] for r in rows])
    depth = np.array([r[1] for r in rows])
    pred = np.array([predict_windows(model, x, fs, rpm)[0]["label"] for _, _, x, fs, rpm in rows])
    far = np.min(np.abs(depth[:, None] - np.array(EDGES)[None, :]), axis=1) >= 2.0
    ni = np.isin(truth, ["none", "incipient"])
    print(f"model: grouped CV accuracy {rep.cv_accuracy:.3f} on {rep.n_records} records")
    print(f"{len(rows)} records made outside the pipeline (seed {recipe.seed}, CSV, predict):")
    print(f"  four-class accuracy {np.mean(pred == truth):.3f}")
    print(
        f"  four-class accuracy, >= 2 points from every edge {np.mean(pred[far] == truth[far]):.3f}"
    )
    bal = balanced_accuracy_score(truth[ni] == "incipient", pred[ni] != "none")
    print(f"  none vs incipient balanced accuracy {bal:.3f}")
    for c in ("none", "incipient", "moderate", "severe"):
        print(f"  recall {c}: {np.mean(pred[truth == c] == c):.3f} ({np.sum(truth == c)} records)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
