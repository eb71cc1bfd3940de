"""Train a classifier on a dataset with grouped cross-validation and save it (skops).

Reports accuracy, macro F1, per-class recall, the confusion matrix and the features that
matter (permutation importance on the held-out folds); each fold holds out whole operating
bins of the recipe's group_by, so no test condition is seen in training.
"""

from __future__ import annotations

import argparse

from gearmon.commands._args import number

TARGETS = ("crack_severity", "bearing_defect", "condition", "crack_depth_percent")


def add_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("dataset", help="dataset directory (gearmon dataset generate)")
    p.add_argument("-o", "--output", required=True, help="model file (.skops)")
    p.add_argument(
        "--target", choices=TARGETS, default="crack_severity",
        help="label to learn (default crack_severity; crack_depth_percent is a regression)",
    )  # fmt: skip
    p.add_argument(
        "--folds", type=number(2, 100, integer=True), default=5, metavar="K",
        help="grouped cross-validation folds (default 5)",
    )  # fmt: skip
    p.add_argument(
        "--jobs", type=number(1, 1024, integer=True), default=1, metavar="N",
        help="processes for the features (default 1)",
    )  # fmt: skip
    p.add_argument(
        "--confusion", metavar="PNG", help="also draw the confusion matrix to this image"
    )
    p.add_argument("--overwrite", action="store_true", help="replace existing output files")
    p.add_argument("--json", action="store_true", help="print the report as JSON")


def run(args: argparse.Namespace) -> int:
    import json

    from gearmon.classifier.model import save_model, train
    from gearmon.classifier.report import plot_confusion, report_lines
    from gearmon.commands._output import json_safe
    from gearmon.core.figures import check_figure_output
    from gearmon.core.files import check_output
    from gearmon.datasets.store import load

    check_output(args.output, overwrite=args.overwrite, suffixes=(".skops",), what="model file")
    if args.confusion:
        check_figure_output(args.confusion, overwrite=args.overwrite)
    dataset = load(args.dataset)
    model, report = train(dataset, args.target, folds=args.folds, jobs=args.jobs)
    path = save_model(model, args.output, overwrite=args.overwrite)
    if args.confusion and report.kind == "classification":
        plot_confusion(report, args.confusion, overwrite=args.overwrite)
    if args.json:
        print(json.dumps(json_safe({**report.as_dict(), "model": str(path)}), indent=1))
    else:
        for line in report_lines(report):
            print(line)
        print(f"model: {path}")
    return 0
