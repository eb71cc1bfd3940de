"""Apply a trained model to a signal file: a label and class probabilities per window.

The signal is read like every gearmon signal (CSV, NPY, Parquet, MATLAB .mat, a record with its
sidecar); it must be an acceleration (the column's unit suffix, the sidecar, or --unit). Input
outside what the model was trained on (speed, sample rate, window length, gear teeth) is refused,
naming the quantity, its value and the trained range, unless --allow-out-of-range.
"""

from __future__ import annotations

import argparse

from gearmon.commands._args import add_signal_arguments, number, rpm, teeth


def add_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("model", help="model file (.skops, from gearmon train)")
    add_signal_arguments(p)
    p.add_argument(
        "--rpm", type=rpm, required=True,
        help="input shaft speed [rev/min] (the pinion's; a bearing model: the shaft of the bearing)",
    )  # fmt: skip
    p.add_argument(
        "--unit", choices=("g", "m/s2"),
        help="unit of the signal (default: from the column's suffix _g / _m_s2 or the record)",
    )  # fmt: skip
    p.add_argument(
        "--window-s", type=number(0, 1e6, low_open=True), metavar="S",
        help="window length [s] (default: the trained window)",
    )  # fmt: skip
    p.add_argument(
        "--teeth", type=teeth, nargs=2, metavar=("Z1", "Z2"),
        help="teeth of the measured pair, checked against the model's (default: not checked)",
    )  # fmt: skip
    p.add_argument(
        "--allow-out-of-range", action="store_true",
        help="predict outside the trained ranges and mark those windows in_range false",
    )  # fmt: skip
    p.add_argument("--json", action="store_true", help="print the windows as JSON")


def _unit(name: str, given: str | None) -> str:
    from gearmon.classifier.model import ModelError
    from gearmon.core.units import quantity_of

    said = quantity_of(name)
    if given is not None:
        return given
    if said is None:
        raise ModelError(f"signal column {name!r} names no unit: give --unit g or --unit m/s2")
    if said[0] != "acceleration":
        raise ModelError(
            f"signal column {name!r} is not an acceleration (its unit suffix says {said[0]}): "
            "the model classifies accelerometer signals"
        )
    return said[1]


def run(args: argparse.Namespace) -> int:
    import json

    from gearmon.classifier.model import load_model, predict_windows
    from gearmon.commands._output import json_safe
    from gearmon.diagnostics.io import read_signal

    model = load_model(args.model)
    sig = read_signal(args.signal, fs=args.fs, column=args.column, time_column=args.time_column)
    unit = _unit(sig.name, args.unit)
    windows = predict_windows(
        model,
        sig.x,
        sig.fs,
        args.rpm,
        unit=unit,
        window_s=args.window_s,
        teeth=None if args.teeth is None else tuple(args.teeth),
        allow_out_of_range=args.allow_out_of_range,
    )
    if args.json:
        print(
            json.dumps(
                json_safe({"model": args.model, "target": model.info.target, "windows": windows}),
                indent=1,
            )
        )
        return 0
    for w in windows:
        mark = "" if w["in_range"] else "  (outside the trained ranges)"
        if "label" in w:
            p = w["probabilities"][w["label"]]
            print(f"{w['start_s']:10.3f} s  {w['label']:<12} p = {p:.2f}{mark}")
        else:
            print(f"{w['start_s']:10.3f} s  {model.info.target} = {w['value']:.3g}{mark}")
    return 0
