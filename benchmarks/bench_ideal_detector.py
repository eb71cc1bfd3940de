"""The ideal crack detector: the physics' bound on any crack-severity classifier.

An observer who knows each record's healthy twin (the same speed, load, fluctuation, start
angle, bearing and seed, without the crack, noise free) tests for the crack's signature
``delta = s_crack - s_healthy`` with a matched filter: ``T = <x - s_healthy, delta> / |delta|``.
Under white Gaussian noise of standard deviation sigma (the records' 10 dB SNR:
sigma^2 = var(s) / 10) T is N(0, sigma^2) without the crack and N(|delta|, sigma^2) with it,
so its detectability is d' = |delta| / sigma. No classifier that does not know the twin, the
cracked tooth, the load and the phase does better.

1. d' at 5, 6, 8 and 10 % depth over conditions drawn from the evaluation distribution
   (``datasets/crack_severity.toml``, its incipient stratum's draws), against the datasets
   issue's 1.1 / 1.5 / 2.5 / 3.4 (within 10 % is the check).
2. The bound on the evaluation distribution's figures: per condition, d'(depth) tabulated
   over 0-70 %; the observer sees t = d'(depth) + N(0, 1) (the signature's shape is nearly
   the same at every depth: the correlation of delta(5 %) with delta(d) is printed) and calls
   the class of largest posterior under the recipe's class-balanced depth prior. Reported: the
   four-class accuracy, on all records and on records at least 2 points of depth away from
   every bin edge, the none-vs-incipient balanced accuracy, and the incipient recall at the
   threshold that calls 5 % of the none records cracked.

3. The same observer without the crack's position (``unknown_position``): it knows the twin and
   the signature's shape, but not which tooth is cracked nor the angle the record starts at,
   so it takes the largest match over every rotation of the signature within the revolution
   (the signature's TSA, 2048 angles; a generalised likelihood-ratio test). Its statistic's
   distributions are drawn by Monte Carlo in the TSA domain, where the noise is white and the
   signature keeps the d' of the record, and the classes are called from their densities. A
   classifier that is told neither the tooth nor the start angle cannot beat it: this is the
   bound the classifier's figures are compared with beside the first.

Run ``python -m benchmarks.bench_ideal_detector [--conditions 24] [--duration 1.0]``.
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import math
import sys
import time
import warnings
from pathlib import Path

import numpy as np
from joblib import Parallel, delayed
from scipy.stats import norm

from gearmon.datasets.recipe import load_recipe
from gearmon.diagnostics.tsa import synchronous_average
from gearmon.simulator import simulate
from gearmon.simulator.simulation.labels import SEVERITY_CLASSES, SEVERITY_EDGES_PERCENT

#: the datasets issue's d' of the ideal detector on 1 s of housing acceleration at 10 dB
ISSUE_D_PRIME = {5.0: 1.1, 6.0: 1.5, 8.0: 2.5, 10.0: 3.4}
DEPTHS = (
    1.0,
    2.0,
    3.0,
    4.0,
    5.0,
    6.0,
    8.0,
    10.0,
    12.5,
    15.0,
    20.0,
    25.0,
    30.0,
    40.0,
    50.0,
    60.0,
    70.0,
)
RESULTS = Path(__file__).resolve().parent / "results"


def condition_d_primes(recipe, index: int, duration: float) -> dict:
    """d'(depth) of one condition of the recipe (record ``index``'s draws), noise free twins."""
    base = recipe.scenario(index)
    sensor = dataclasses.replace(base.section("sensor"), noise_snr_db=None, duration_s=duration)
    snr = base.section("sensor").noise_snr_db
    crack = base.cracks[0]
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        healthy = simulate(base.replace(sensor=sensor, cracks=())).signal
        sigma = math.sqrt(np.var(healthy) / 10 ** (snr / 10))
        out, deltas = {}, {}
        for d in DEPTHS:
            c = dataclasses.replace(crack, depth_percent=d)
            s = simulate(base.replace(sensor=sensor, cracks=(c,))).signal
            delta = s - healthy
            out[d] = float(np.linalg.norm(delta) / sigma)
            deltas[d] = delta
    ref = deltas[5.0]
    corr = {
        d: float(np.dot(ref, v) / (np.linalg.norm(ref) * np.linalg.norm(v)))
        for d, v in deltas.items()
    }
    rpm = float(np.mean(base.section("operation").speed_range_rpm))
    tsa = synchronous_average(ref, float(sensor.sample_rate_hz), shaft_hz=rpm / 60.0).average
    return {
        "index": index,
        "d_prime": out,
        "corr_with_5": corr,
        "signature": (tsa / np.linalg.norm(tsa)).tolist(),
    }


def _class_of(depth: np.ndarray) -> np.ndarray:
    return np.searchsorted(np.asarray(SEVERITY_EDGES_PERCENT[1:-1]), depth, side="right")


def ideal_figures(curves: list[dict]) -> dict:
    """The bound's figures under the recipe's prior (module docstring, 2)."""
    # the prior of crack_severity.toml: none = half at 0, half U(0, 5); others U(bin) up to 70
    grid = {
        0: [(0.0, 0.5)] + [(d, 0.5 / 50) for d in np.linspace(0.05, 4.95, 50)],
        1: [(d, 1 / 200) for d in np.linspace(5.05, 24.95, 200)],
        2: [(d, 1 / 250) for d in np.linspace(25.05, 49.95, 250)],
        3: [(d, 1 / 200) for d in np.linspace(50.05, 69.95, 200)],
    }
    t = np.linspace(-8.0, 320.0, 32801)  # covers d' up to 300 (70 % is about 240)
    dt = t[1] - t[0]
    edges = np.asarray(SEVERITY_EDGES_PERCENT)
    acc, acc_far, bal, rec5 = [], [], [], []
    for c in curves:
        dd = np.array([0.0, *sorted(c["d_prime"])])
        dp = np.array([0.0, *[c["d_prime"][k] for k in sorted(c["d_prime"])]])
        classes = []
        for k in range(4):
            depths = np.array([d for d, _ in grid[k]])
            w = np.array([p for _, p in grid[k]])
            classes.append((depths, w / w.sum(), np.interp(depths, dd, dp)))
        # density of t under each class (the four classes equally likely)
        dens = np.array(
            [(w[:, None] * norm.pdf(t[None, :] - a[:, None])).sum(axis=0) for _, w, a in classes]
        )
        call = np.argmax(dens, axis=0)
        # the decision regions as intervals of t; P(t in region | a) from the normal CDF
        cuts = np.flatnonzero(np.diff(call)) + 1
        lo = np.concatenate([[-np.inf], 0.5 * (t[cuts - 1] + t[cuts])])
        hi = np.concatenate([lo[1:], [np.inf]])
        label = call[np.concatenate([[0], cuts])]
        correct_all = correct_far = n_far = 0.0
        for k, (depths, w, a) in enumerate(classes):
            mine = label == k
            p_right = (
                norm.cdf(hi[mine][None, :] - a[:, None]) - norm.cdf(lo[mine][None, :] - a[:, None])
            ).sum(axis=1)
            correct_all += 0.25 * float(np.sum(w * p_right))
            far = (np.min(np.abs(depths[:, None] - edges[None, :]), axis=1) >= 2.0) | (depths == 0)
            correct_far += 0.25 * float(np.sum((w * p_right)[far]))
            n_far += 0.25 * float(np.sum(w[far]))
        acc.append(correct_all)
        acc_far.append(correct_far / n_far)
        # none vs incipient: balanced accuracy at the best threshold; incipient recall at the
        # threshold that calls 5 % of the none records cracked
        cdf0 = np.cumsum(dens[0]) * dt
        cdf1 = np.cumsum(dens[1]) * dt
        bal.append(float(np.max(0.5 * (cdf0 + (1 - cdf1)))))
        tau = t[np.searchsorted(cdf0, 0.95)]
        rec5.append(float(1 - np.interp(tau, t, cdf1)))
    return {
        "four_class_accuracy": float(np.mean(acc)),
        "four_class_accuracy_2_points_from_edges": float(np.mean(acc_far)),
        "none_vs_incipient_balanced_accuracy": float(np.mean(bal)),
        "incipient_recall_at_5_percent_false_calls": float(np.mean(rec5)),
    }


#: the recipe's depth ranges of the cracked classes [%] (none: half at 0, half U(0, 5))
_RANGES = {1: (5.0, 25.0), 2: (25.0, 50.0), 3: (50.0, 70.0)}


def _draw(rng, k: int, size: int, u: np.ndarray, dd: np.ndarray, dp: np.ndarray) -> tuple:
    """Depths of class ``k`` and the position-unknown statistic of ``size`` TSA-domain records:
    the signature ``u`` (unit norm) at a random rotation, scaled to d'(depth), in white noise."""
    if k == 0:
        depth = np.where(rng.random(size) < 0.5, 0.0, rng.uniform(0.0, 5.0, size))
    else:
        depth = rng.uniform(*_RANGES[k], size)
    m = u.size
    a = np.interp(depth, dd, dp)
    x = rng.standard_normal((size, m))
    shift = rng.integers(0, m, size)
    x += a[:, None] * u[(np.arange(m)[None, :] - shift[:, None]) % m]
    spec = np.conj(np.fft.rfft(u))
    return depth, np.fft.irfft(np.fft.rfft(x, axis=1) * spec, n=m, axis=1).max(axis=1)


def unknown_position_figures(curves: list[dict], *, n: int = 4000, seed: int = 0) -> dict:
    """The bound's figures for the observer that does not know the crack's position (module
    docstring, 3): Monte Carlo per condition, ``n`` records per class to estimate the class
    densities of its statistic and ``n`` more to score the calls."""
    rng = np.random.default_rng(seed)
    edges = np.asarray(SEVERITY_EDGES_PERCENT)
    acc, acc_far, bal, rec5 = [], [], [], []
    for c in curves:
        u = np.asarray(c["signature"])
        dd = np.array([0.0, *sorted(c["d_prime"])])
        dp = np.array([0.0, *[c["d_prime"][k] for k in sorted(c["d_prime"])]])

        fit = [_draw(rng, k, n, u, dd, dp)[1] for k in range(4)]
        bins = np.quantile(np.concatenate(fit), np.linspace(0, 1, 201))
        bins[0], bins[-1] = -np.inf, np.inf
        dens = np.array([np.histogram(t, bins)[0] + 0.5 for t in fit])  # equal class sizes
        scored = [_draw(rng, k, n, u, dd, dp) for k in range(4)]
        right = far_right = far_n = 0.0
        for k, (depth, t) in enumerate(scored):
            call = np.argmax(dens[:, np.clip(np.searchsorted(bins, t) - 1, 0, 199)], axis=0)
            far = (np.min(np.abs(depth[:, None] - edges[None, :]), axis=1) >= 2.0) | (depth == 0)
            right += np.mean(call == k) / 4
            far_right += np.sum((call == k) & far)
            far_n += np.sum(far)
        acc.append(right)
        acc_far.append(far_right / far_n)
        t0, t1 = scored[0][1], scored[1][1]
        tau = np.quantile(t0, 0.95)
        rec5.append(float(np.mean(t1 > tau)))
        grid = np.quantile(np.concatenate([t0, t1]), np.linspace(0, 1, 401))
        bal.append(float(max(0.5 * (np.mean(t0 <= g) + np.mean(t1 > g)) for g in grid)))
    return {
        "four_class_accuracy": float(np.mean(acc)),
        "four_class_accuracy_2_points_from_edges": float(np.mean(acc_far)),
        "none_vs_incipient_balanced_accuracy": float(np.mean(bal)),
        "incipient_recall_at_5_percent_false_calls": float(np.mean(rec5)),
    }


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--conditions", type=int, default=24)
    ap.add_argument("--duration", type=float, default=1.0)
    ap.add_argument("--jobs", type=int, default=2)
    args = ap.parse_args(argv)
    recipe = load_recipe("crack_severity")
    inc = next(s for s in recipe.strata if s.name == "incipient")
    indices = [inc.start + i for i in range(args.conditions)]
    t0 = time.perf_counter()
    curves = Parallel(n_jobs=args.jobs)(
        delayed(condition_d_primes)(recipe, i, args.duration) for i in indices
    )
    elapsed = time.perf_counter() - t0
    print(f"ideal detector: {len(curves)} conditions of {args.duration:g} s ({elapsed:.0f} s)")
    print(
        f"{'depth [%]':>10} {'d prime mean':>13} {'median':>8} {'p10':>6} {'p90':>6} {'issue':>6} {'ratio':>6} {'corr(5 %)':>10}"
    )
    status = 0
    summary = {}
    for d in DEPTHS:
        v = np.array([c["d_prime"][d] for c in curves])
        r = np.array([c["corr_with_5"][d] for c in curves])
        issue = ISSUE_D_PRIME.get(d)
        ratio = v.mean() / issue if issue else math.nan
        summary[d] = {
            "mean": float(v.mean()),
            "median": float(np.median(v)),
            "corr_with_5": float(r.mean()),
        }
        print(
            f"{d:10g} {v.mean():13.2f} {np.median(v):8.2f} {np.percentile(v, 10):6.2f} "
            f"{np.percentile(v, 90):6.2f} {issue if issue else '':>6} "
            f"{'' if issue is None else f'{ratio:6.2f}':>6} {r.mean():10.3f}"
        )
        if issue and abs(ratio - 1) > 0.10:
            status = 1
    figures = ideal_figures(curves)
    unknown = unknown_position_figures(curves)
    for k, v in figures.items():
        print(f"bound: {k} {v:.3f}; position unknown {unknown[k]:.3f}")
    print("check d' within 10 % of the issue's: " + ("met" if status == 0 else "NOT met"))
    RESULTS.mkdir(exist_ok=True)
    record = {
        "d_prime": summary,
        "bound": figures,
        "bound_position_unknown": unknown,
        "conditions": len(curves),
        "classes": list(SEVERITY_CLASSES),
    }
    (RESULTS / "ideal_detector.json").write_text(json.dumps(record, indent=1))
    return 0


if __name__ == "__main__":
    sys.exit(main())
