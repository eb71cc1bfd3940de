"""Sim-to-real: bearing-defect models trained only on simulated records, applied to CWRU's records.

For each sample rate (12 and 48 kHz) the recipe ``cwru_bearing_<rate>`` (the ``[bearing_rig]``
scenario of CWRU's drive-end SKF 6205, the housing resonance, load, damping, jitter, slip and
noise drawn over ranges) is generated and a ``bearing_defect`` model trained on it (grouped
cross-validation over resonance x speed bins is reported). Each CWRU record of
``../shared/data/cwru`` (SOURCE.md: the drive-end channel in g, 97.mat at 48 kHz) then goes
through ``gearmon predict`` (``--column X<nnn>_DE_time --unit g --rpm <the file's RPM>``) in 1 s
windows; a record's call is the class of the largest mean probability over its windows. Beside
it, the rule-based call of :func:`gearmon.diagnostics.bearing_diagnosis.diagnose_bearing` on
the whole record.

The data are not part of the repository; without them this prints why and exits 0.

Run ``python -m benchmarks.bench_cwru [--work DIR] [--jobs N]``; ``DIR`` keeps the datasets and
models between runs.
"""

from __future__ import annotations

import argparse
import json
import subprocess
import sys
import tempfile
from pathlib import Path

import numpy as np

from gearmon.core.formats import Layout
from gearmon.diagnostics.bearing_diagnosis import diagnose_bearing
from gearmon.diagnostics.envelope import EnvelopeOptions
from gearmon.diagnostics.io import read_signal
from gearmon.simulator.scenario import load_bearing

DATA = Path(__file__).resolve().parents[2] / "shared" / "data" / "cwru"
#: record -> (truth, sample rate [Hz]) from SOURCE.md
RECORDS = {
    "97": ("none", 48000.0),
    "105": ("inner", 12000.0),
    "118": ("element", 12000.0),
    "130": ("outer", 12000.0),
    "209": ("inner", 12000.0),
    "222": ("element", 12000.0),
    "234": ("outer", 12000.0),
    "109": ("inner", 48000.0),
    "122": ("element", 48000.0),
}


def _gearmon(*args: str) -> str:
    out = subprocess.run(
        [sys.executable, "-m", "gearmon", *args], check=True, capture_output=True, text=True
    )
    return out.stdout


def _model(work: Path, rate: str, jobs: int) -> tuple[Path, dict]:
    d, m = work / f"cwru_{rate}", work / f"cwru_{rate}.skops"
    if not (d / "manifest.json").is_file():
        _gearmon("dataset", "generate", f"cwru_bearing_{rate}", "-o", str(d), "--jobs", str(jobs))
    report = {}
    if not m.is_file():
        report = json.loads(
            _gearmon("train", str(d), "-o", str(m), "--target", "bearing_defect", "--json")
        )
    return m, report


def _rpm(path: Path, number: str) -> float:
    """The speed the file records (its 1 x 1 variable XnnnRPM), read by gearmon's .mat reader."""
    return Layout(path).scalars[f"X{int(number):03d}RPM"]


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--work", type=Path, help="directory kept between runs (default: temporary)")
    p.add_argument("--jobs", type=int, default=2)
    args = p.parse_args(argv)
    if not all((DATA / f"{n}.mat").is_file() for n in RECORDS):
        print(f"bench_cwru: the CWRU records are not in {DATA}; nothing to do")
        return 0
    with tempfile.TemporaryDirectory() as tmp:
        work = args.work or Path(tmp)
        work.mkdir(parents=True, exist_ok=True)
        models = {}
        for rate in ("12k", "48k"):
            models[rate], rep = _model(work, rate, args.jobs)
            if rep:
                print(
                    f"{rate}: CV accuracy {rep['cv_accuracy']:.3f} on {rep['n_records']} "
                    f"simulated records, recall "
                    + ", ".join(f"{k} {v:.2f}" for k, v in rep["per_class_recall"].items())
                )
        bearing = load_bearing("skf6205").frequencies()
        right = rule_right = 0
        print("record  truth    fs     model call (mean probability)           rule call")
        for number, (truth, fs) in RECORDS.items():
            path = DATA / f"{number}.mat"
            column = f"X{int(number):03d}_DE_time"
            rpm = _rpm(path, number)
            rate = "12k" if fs == 12000.0 else "48k"
            out = json.loads(
                _gearmon(
                    "predict", str(models[rate]), str(path), "--fs", f"{fs:g}", "--column",
                    column, "--unit", "g", "--rpm", f"{rpm:g}", "--json",
                    "--allow-out-of-range",
                )
            )  # fmt: skip
            windows = out["windows"]
            classes = list(windows[0]["probabilities"])
            mean = np.mean([[w["probabilities"][c] for c in classes] for w in windows], axis=0)
            call = classes[int(np.argmax(mean))]
            sig = read_signal(path, fs=fs, column=column)
            rule = diagnose_bearing(
                sig.x, fs, options=EnvelopeOptions(bearing=bearing, shaft_hz=rpm / 60.0)
            ).fault
            right += call == truth
            rule_right += rule == truth
            probs = " ".join(f"{c[:2]} {v:.2f}" for c, v in zip(classes, mean, strict=True))
            print(
                f"{number:>6}  {truth:<7} {fs / 1000:4.0f}k  {call:<8} ({probs})  "
                f"{rule}{'' if rule == truth else ' (miss)'}"
                f"  windows {len(windows)}"
            )
        print(f"model: {right} of {len(RECORDS)} right; rule-based diagnosis: {rule_right} of 9")
    return 0


if __name__ == "__main__":
    sys.exit(main())
