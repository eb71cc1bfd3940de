"""How a dataset and a training run are shown: report lines, the confusion matrix, seed 000's
relative-increment table against crack depth, healthy and cracked spectra (``gearmon demo``)."""

from __future__ import annotations

import itertools
import os

import numpy as np
import pandas as pd

from gearmon.classifier.model import TrainingReport
from gearmon.core.figures import pyplot, save_figure
from gearmon.datasets.store import Dataset
from gearmon.diagnostics.indicators import time_indicators
from gearmon.diagnostics.relative import relative_increment
from gearmon.errors import GearmonError
from gearmon.simulator.simulation.labels import SEVERITY_EDGES_PERCENT

__all__ = [
    "SEED_INDICATORS",
    "plot_confusion",
    "plot_increments",
    "plot_spectra",
    "relative_increment_table",
    "report_lines",
]


def report_lines(report: TrainingReport, *, top: int = 8) -> list[str]:
    """The report as text lines: scores, per-class recall, confusion matrix, top features."""
    r = report
    head = (
        f"{r.target}: {r.n_records} records, {r.n_groups} operating groups, "
        f"{r.folds}-fold grouped cross-validation"
    )
    lines = [head]
    if r.kind == "classification":
        lines.append(f"accuracy {r.cv_accuracy:.3f}, macro F1 {r.cv_macro_f1:.3f}")
        lines.append("recall: " + ", ".join(f"{c} {v:.3f}" for c, v in r.per_class_recall.items()))
        width = max(len(c) for c in r.classes)
        lines.append("confusion (rows true, columns predicted):")
        lines.append(" " * (width + 2) + " ".join(f"{c:>{width}}" for c in r.classes))
        for c, row in zip(r.classes, r.confusion, strict=True):
            lines.append(f"  {c:<{width}}" + " ".join(f"{v:>{width}d}" for v in row))
    else:
        lines.append(f"mean absolute error {r.cv_mae:.3g}, R^2 {r.cv_r2:.3f}")
    best = list(r.importance.items())[:top]
    lines.append(
        "features that matter (permutation importance): "
        + ", ".join(f"{k} {v:.3f}" for k, v in best)
    )
    return lines


def plot_confusion(
    report: TrainingReport, path: str | os.PathLike[str], *, overwrite: bool = False
) -> None:
    """The cross-validated confusion matrix, counts and row fractions, to an image."""
    cm = np.asarray(report.confusion, dtype=float)
    frac = cm / np.maximum(cm.sum(axis=1, keepdims=True), 1)
    plt = pyplot()
    fig, ax = plt.subplots(figsize=(5.2, 4.4), constrained_layout=True)
    im = ax.imshow(frac, cmap="Blues", vmin=0, vmax=1)
    n = len(report.classes)
    ax.set(
        xticks=range(n),
        yticks=range(n),
        xticklabels=report.classes,
        yticklabels=report.classes,
        xlabel="predicted",
        ylabel="true",
        title=f"{report.target}: accuracy {report.cv_accuracy:.3f} (grouped CV)",
    )
    for i in range(n):
        for j in range(n):
            ax.text(
                j, i, f"{int(cm[i, j])}\n{frac[i, j]:.2f}", ha="center", va="center",
                color="white" if frac[i, j] > 0.5 else "black", fontsize=8,
            )  # fmt: skip
    fig.colorbar(im, ax=ax, label="fraction of the true class")
    save_figure(fig, path, overwrite=overwrite, dpi=120)


#: the seed 000 indicators of its relative-increment table (sec. 4.3)
SEED_INDICATORS = ("rms", "kurtosis", "shape_factor", "impulse_factor", "crest_factor")


def relative_increment_table(dataset: Dataset) -> pd.DataFrame:
    """Seed 000's relative increments (X_i - X_0) / X_0 of its five indicators, per record.

    X_0 is the mean over the dataset's healthy records without a bearing defect (the baseline
    a user would record before the fault); X_i the record's indicator. Columns: ``index``,
    ``crack_depth_percent``, ``crack_severity``, then one per indicator.
    """
    sig = np.asarray(dataset.signals, dtype=np.float64)
    ind = time_indicators(sig, axis=1, detrend_kind="constant").as_dict()
    meta = dataset.metadata
    healthy = ((meta["condition"] == "healthy") & (meta["bearing_defect"] == "none")).to_numpy()
    if not healthy.any():
        raise GearmonError(
            "the dataset has no healthy record without a bearing defect: no baseline"
        )
    out = pd.DataFrame(
        {
            "index": meta["index"].to_numpy(),
            "crack_depth_percent": meta["crack_depth_percent"].to_numpy(),
            "crack_severity": meta["crack_severity"].to_numpy(),
        }
    )
    values = {name: np.asarray(ind[name]) for name in SEED_INDICATORS}
    baseline = {name: float(np.mean(v[healthy])) for name, v in values.items()}
    rows = [
        relative_increment({name: v[i] for name, v in values.items()}, baseline)
        for i in range(len(meta))
    ]
    for name in SEED_INDICATORS:
        out[name] = [r[name] for r in rows]
    return out


def plot_increments(
    table: pd.DataFrame, path: str | os.PathLike[str], *, overwrite: bool = False
) -> None:
    """Relative increments of the seed 000 indicators against crack depth (one panel each)."""
    plt = pyplot()
    fig, axes = plt.subplots(
        1, len(SEED_INDICATORS), figsize=(15, 3.4), sharex=True, constrained_layout=True
    )
    edges = SEVERITY_EDGES_PERCENT
    for ax, name in zip(axes, SEED_INDICATORS, strict=True):
        ax.scatter(table["crack_depth_percent"], 100 * table[name], s=6, alpha=0.5)
        mids, means = [], []
        for lo, hi in itertools.pairwise(edges):
            sel = (table["crack_depth_percent"] >= lo) & (table["crack_depth_percent"] < hi)
            if sel.any():
                mids.append(table.loc[sel, "crack_depth_percent"].mean())
                means.append(100 * table.loc[sel, name].mean())
        ax.plot(mids, means, "o-", color="C3", label="mean per class")
        ax.axhline(0, color="k", lw=0.5)
        ax.set(xlabel="crack depth [%]", title=name)
    axes[0].set_ylabel("relative increment [%]")
    axes[0].legend(fontsize=8)
    save_figure(fig, path, overwrite=overwrite, dpi=110)


def plot_spectra(
    dataset: Dataset, path: str | os.PathLike[str], *, overwrite: bool = False
) -> dict:
    """Amplitude spectra of a healthy and a severely cracked record at close speeds; returns
    which records were drawn."""
    meta = dataset.metadata
    healthy = meta[(meta["condition"] == "healthy") & (meta["bearing_defect"] == "none")]
    cracked = meta[(meta["crack_severity"] == "severe") & (meta["bearing_defect"] == "none")]
    if healthy.empty or cracked.empty:
        raise GearmonError("the dataset needs a healthy and a severe record without bearing defect")
    c = cracked.iloc[int(np.argmax(cracked["crack_depth_percent"].to_numpy()))]
    h = healthy.iloc[int(np.argmin(np.abs(healthy["speed_rpm"].to_numpy() - c["speed_rpm"])))]
    fs = dataset.fs
    plt = pyplot()
    fig, (ax1, ax2) = plt.subplots(2, 1, figsize=(10, 6.5), constrained_layout=True)
    z1 = dataset.manifest["machine"]["teeth"][0]
    k_best = 1
    for row, color in ((h, "C0"), (c, "C3")):
        x = dataset.signals[int(row.name)].astype(np.float64)
        x = x - x.mean()
        w = np.hanning(x.size)
        a = np.abs(np.fft.rfft(x * w)) * 2 / w.sum()
        f = np.fft.rfftfreq(x.size, 1 / fs)
        label = f"{row['condition']} {row['crack_depth_percent']:.0f} %, {row['speed_rpm']:.0f} rpm, {row['load_torque_nm']:.0f} N m"
        ax1.semilogy(f, a + 1e-12, lw=0.5, color=color, label=label)
        fr = row["speed_rpm"] / 60
        if color == "C0":  # the healthy record's strongest mesh harmonic, for both
            ks = np.arange(1, int(fs / 2 / (z1 * fr)))
            k_best = int(ks[np.argmax([a[round(k * z1 * fr * x.size / fs)] for k in ks])])
        fm = k_best * z1 * fr
        band = (f > fm - 12 * fr) & (f < fm + 12 * fr)
        ax2.semilogy((f[band] - fm) / fr, a[band], lw=0.8, color=color, label=label)
    ax1.set(xlabel="frequency [Hz]", ylabel="amplitude [m/s^2]", title="housing acceleration")
    ax2.set(
        xlabel=f"(f - {k_best} f_mesh) / f_pinion: sideband order",
        ylabel="amplitude [m/s^2]",
        title=f"around mesh harmonic {k_best}: the crack's pinion-rate sidebands",
    )
    ax1.legend(fontsize=8)
    save_figure(fig, path, overwrite=overwrite, dpi=110)
    return {"healthy": int(h["index"]), "cracked": int(c["index"])}
