"""The crack-severity classifier against the ideal detector's bound, on the evaluation set.

Out-of-fold class probabilities of the grouped cross-validation (the same folds as
``gearmon train``) give: the four-class accuracy on all records and on records at least 2
points of depth away from every bin edge (5, 25, 50 %), the none-vs-incipient balanced
accuracy, and the incipient recall at the threshold on P(cracked) that calls at most 5 % of
the none records cracked; beside each, the bound of :mod:`benchmarks.bench_ideal_detector`
(read from its results file when present), the datasets issue's goals, and the bound of the
same ideal observer when it does not know which tooth is cracked nor the start angle (no
classifier without them can beat it).

Run ``python -m benchmarks.bench_classifier --dataset DIR`` on a dataset of
``crack_severity`` (``gearmon dataset generate crack_severity -o DIR --jobs N``: 8.5 min on 2
cores); without ``--dataset`` it makes ``--limit`` records first.
"""

from __future__ import annotations

import json
import sys
from pathlib import Path

import numpy as np
from sklearn.metrics import balanced_accuracy_score

from benchmarks.evaluation_set import arguments, evaluation_set
from gearmon.classifier.model import train
from gearmon.datasets.store import load

RESULTS = Path(__file__).resolve().parent / "results"
EDGES = (5.0, 25.0, 50.0)


def evaluate(directory: Path, jobs: int = 2, folds: int = 5, seed: int = 0) -> dict:
    ds = load(directory)
    meta = ds.metadata
    _, rep = train(ds, "crack_severity", folds=folds, jobs=jobs, seed=seed)
    y = meta["crack_severity"].to_numpy()
    classes = np.array(rep.classes)
    proba = rep.probabilities
    pred = classes[np.argmax(proba, axis=1)]
    depth = meta["crack_depth_percent"].to_numpy()
    far = np.min(np.abs(depth[:, None] - np.array(EDGES)[None, :]), axis=1) >= 2.0
    ni = (y == "none") | (y == "incipient")
    p_cracked = 1 - proba[:, list(classes).index("none")]
    tau = np.quantile(p_cracked[y == "none"], 0.95)
    return {
        "records": len(y),
        "four_class_accuracy": float(np.mean(pred == y)),
        "four_class_accuracy_2_points_from_edges": float(np.mean(pred[far] == y[far])),
        "none_vs_incipient_balanced_accuracy": float(
            balanced_accuracy_score(
                y[ni] == "incipient", np.isin(pred[ni], ["incipient", "moderate", "severe"])
            )
        ),
        "incipient_recall_at_5_percent_false_calls": float(
            np.mean(p_cracked[y == "incipient"] > tau)
        ),
    }


def main(argv: list[str] | None = None) -> int:
    args = arguments(__doc__.splitlines()[0], argv)
    with evaluation_set(args) as d:
        ours = evaluate(d, args.jobs)
    bound_file = RESULTS / "ideal_detector.json"
    saved = json.loads(bound_file.read_text()) if bound_file.is_file() else {}
    bound = saved.get("bound", {})
    blind = saved.get("bound_position_unknown", {})  # the same observer, crack position unknown
    goals = {
        "four_class_accuracy": -0.03,
        "four_class_accuracy_2_points_from_edges": -0.03,
        "incipient_recall_at_5_percent_false_calls": -0.05,
    }
    print(f"crack-severity classifier, {ours['records']} records, grouped 5-fold CV")
    print(f"{'figure':<44} {'ours':>6} {'ideal':>6} {'goal':>6} {'ideal, position unknown':>24}")
    for k, v in ours.items():
        if k == "records":
            continue
        b = bound.get(k)
        goal = "" if b is None or k not in goals else f"{b + goals[k]:.3f}"
        if k == "four_class_accuracy_2_points_from_edges" and b is not None:
            goal = f"{max(0.95, b + goals[k]):.3f}"
        u = blind.get(k)
        print(
            f"{k:<44} {v:6.3f} {'' if b is None else f'{b:6.3f}':>6} {goal:>6} "
            f"{'' if u is None else f'{u:6.3f}':>24}"
        )
    return 0


if __name__ == "__main__":
    sys.exit(main())
