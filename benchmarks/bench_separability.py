"""Which indicator separates the crack-severity classes: a per-indicator separability table.

Seed 000 finds kurtosis the most sensitive of its indicators (RMS, kurtosis, shape, impulse and
crest factors). Here every indicator of seed 000 and every crack feature of the classifier is
scored on a dataset of the evaluation distribution by the area under the ROC curve of the none
class against each other class (0.5: no separation, 1: complete; direction-free,
max(AUC, 1 - AUC)), over all the dataset's speeds, loads and fluctuations, as a user sees them.

Run ``python -m benchmarks.bench_separability [--dataset DIR] [--limit 800]``: without
``--dataset`` it generates ``--limit`` records of ``crack_severity`` first.
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np
from sklearn.metrics import roc_auc_score

from benchmarks.evaluation_set import arguments, evaluation_set
from gearmon.classifier.model import dataset_features
from gearmon.datasets.store import load
from gearmon.diagnostics.indicators import time_indicators
from gearmon.diagnostics.synchronous_features import CRACK_FEATURE_NAMES

SEED_000 = ("rms", "kurtosis", "shape_factor", "impulse_factor", "crest_factor")


def table(directory: Path, jobs: int = 2) -> list[tuple[str, dict[str, float]]]:
    ds = load(directory)
    y = ds.metadata["crack_severity"].to_numpy()
    sig = np.asarray(ds.signals, dtype=np.float64)
    ind = time_indicators(sig, axis=1, detrend_kind="constant").as_dict()
    cols = {f"seed 000 {k}": np.asarray(ind[k]) for k in SEED_000}
    F = dataset_features(ds, int(ds.manifest["machine"]["teeth"][0]), jobs=jobs)
    cols |= {f"feature {n}": F[:, i] for i, n in enumerate(CRACK_FEATURE_NAMES)}
    rows = []
    for name, v in cols.items():
        scores = {}
        for cls in ("incipient", "moderate", "severe"):
            sel = (y == "none") | (y == cls)
            ok = sel & np.isfinite(v)
            auc = roc_auc_score(y[ok] == cls, v[ok])
            scores[cls] = float(max(auc, 1 - auc))
        rows.append((name, scores))
    rows.sort(key=lambda r: -r[1]["incipient"])
    return rows


def main(argv: list[str] | None = None) -> int:
    args = arguments(__doc__.splitlines()[0], argv)
    with evaluation_set(args) as d:
        rows = table(d, args.jobs)
    print(f"{'indicator':<34} {'AUC none vs incipient':>22} {'moderate':>9} {'severe':>7}")
    for name, s in rows:
        print(f"{name:<34} {s['incipient']:22.3f} {s['moderate']:9.3f} {s['severe']:7.3f}")
    seed = [r for r in rows if r[0].startswith("seed 000")]
    best = max(seed, key=lambda r: np.mean(list(r[1].values())))
    print(f"most separating of seed 000's indicators (mean AUC over the classes): {best[0]}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
