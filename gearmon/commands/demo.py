"""The main job, end to end, on the shipped demo recipe: dataset, indicators, classifier.

1. generates ``datasets/demo.toml`` (160 records of 1 s: the crack-severity distribution, 40
   per class, with bearing-defect distractors) into OUTPUT/dataset, with a progress bar;
2. computes seed 000's relative increments (RMS, kurtosis, shape, impulse, crest factor against
   the healthy records) per record and per severity class;
3. trains and cross-validates (grouped by operating bins) the crack-severity classifier and
   saves it as OUTPUT/model.skops;
4. writes OUTPUT/report.md with the figures: healthy vs cracked spectra, relative increments
   against crack depth, the confusion matrix.

Run it again with --overwrite to redo it; the dataset is kept (resumed) when it is complete.
"""

from __future__ import annotations

import argparse

from gearmon.commands._args import number


def add_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument(
        "--output", default="demo-output",
        help="directory for the dataset, model, report.md and figures (default demo-output)",
    )  # fmt: skip
    p.add_argument("--recipe", default="demo", help="recipe file or library name (default demo)")
    p.add_argument(
        "--jobs", type=number(1, 1024, integer=True), metavar="N",
        help="worker processes (default: the machine's cores, at most 8)",
    )  # fmt: skip
    p.add_argument(
        "--limit", type=number(8, 1e9, integer=True), metavar="N",
        help="only N records of the recipe, from every stratum in proportion (default: all)",
    )  # fmt: skip
    p.add_argument("--overwrite", action="store_true", help="replace an existing report")


def run(args: argparse.Namespace) -> int:
    import os
    from pathlib import Path

    from gearmon import __version__
    from gearmon.classifier.model import save_model, train
    from gearmon.classifier.report import (
        SEED_INDICATORS,
        plot_confusion,
        plot_increments,
        plot_spectra,
        relative_increment_table,
        report_lines,
    )
    from gearmon.core.files import atomic_write, check_output
    from gearmon.datasets.generate import generate
    from gearmon.datasets.recipe import load_recipe
    from gearmon.datasets.store import load
    from gearmon.errors import OutputError

    out = Path(args.output)
    if out.exists() and not out.is_dir():
        raise OutputError(f"--output {str(out)!r} exists and is not a directory")
    if not out.parent.is_dir():
        raise OutputError(f"--output directory {str(out.parent)!r} does not exist")
    report = out / "report.md"
    model_file = out / "model.skops"
    figures = {
        "spectra": out / "spectra_healthy_vs_cracked.png",
        "increments": out / "relative_increments_vs_depth.png",
        "confusion": out / "confusion_matrix.png",
    }
    out.mkdir(exist_ok=True)
    for p in (report, model_file, *figures.values()):
        check_output(p, overwrite=args.overwrite)
    recipe = load_recipe(args.recipe)
    jobs = args.jobs or max(1, min(8, os.cpu_count() or 1))
    data_dir = out / "dataset"
    print(f"1/4 generating {recipe.name!r} into {data_dir} on {jobs} worker(s)")
    generate(recipe, data_dir, jobs=jobs, limit=args.limit, overwrite=args.overwrite)
    dataset = load(data_dir)

    print("2/4 seed 000 relative increments against the healthy records")
    table = relative_increment_table(dataset)
    per_class = table.groupby("crack_severity")[list(SEED_INDICATORS)].mean() * 100
    order = [c for c in dataset.manifest["severity_classes"] if c in per_class.index]
    per_class = per_class.loc[order]
    plot_increments(table, figures["increments"], overwrite=args.overwrite)
    drawn = plot_spectra(dataset, figures["spectra"], overwrite=args.overwrite)

    print("3/4 training the crack-severity classifier (grouped cross-validation)")
    model, rep = train(dataset, "crack_severity", folds=5, jobs=jobs)
    save_model(model, model_file, overwrite=args.overwrite)
    plot_confusion(rep, figures["confusion"], overwrite=args.overwrite)

    print("4/4 writing the report")
    m = dataset.manifest
    sig = m["signal"]
    lines = [
        "# gearmon demo: a crack-severity dataset, its indicators and a classifier",
        "",
        f"gearmon {__version__}; recipe `{recipe.path.name}` ({recipe.description}).",
        "",
        "## The dataset",
        "",
        f"{m['records']} records of {sig['samples'] / sig['sample_rate_hz']:g} s at "
        f"{sig['sample_rate_hz']:g} Hz, channel `{sig['name']}` (a casing accelerometer at the "
        f"pinion bearing housing), in `{data_dir.name}/` ({len(m['shards'])} shards, "
        f"`metadata.parquet`, `manifest.json`).",
        "",
        "| label | counts |",
        "|---|---|",
    ]
    for col in ("crack_severity", "bearing_defect", "condition"):
        lines.append(
            f"| {col} | " + ", ".join(f"{k}: {v}" for k, v in m["counts"][col].items()) + " |"
        )
    lines += [
        "",
        f"![spectra]({figures['spectra'].name})",
        "",
        f"Records {drawn['healthy']} (healthy) and {drawn['cracked']} (the deepest crack without a "
        "bearing defect) at close speeds.",
        "",
        "## Seed 000's relative increments, mean per severity class [%]",
        "",
        "Against the mean of the healthy records without bearing defect, over varying speed "
        "(1200-1800 rpm), load (150-350 N m) and fluctuation (0-20 %): the spread of the "
        "operating conditions is of the order of the crack's effect on these indicators, which "
        "is why the classifier works on pinion-synchronous features instead.",
        "",
        "| class | " + " | ".join(SEED_INDICATORS) + " |",
        "|---|" + "---|" * len(SEED_INDICATORS),
    ]
    for cls, row in per_class.iterrows():
        lines.append(f"| {cls} | " + " | ".join(f"{v:+.1f}" for v in row) + " |")
    lines += [
        "",
        f"![relative increments]({figures['increments'].name})",
        "",
        "## The crack-severity classifier",
        "",
        "```",
        *report_lines(rep),
        "```",
        "",
        f"![confusion matrix]({figures['confusion'].name})",
        "",
        f"The model is `{model_file.name}`; apply it to a signal with "
        f"`gearmon predict {model_file} SIGNAL.csv --rpm RPM`.",
        "",
        "## Your own recipe or data",
        "",
        "```",
        "gearmon dataset generate my_recipe.toml -o my-data --jobs 4",
        "gearmon train my-data -o my-model.skops --confusion cm.png",
        "gearmon predict my-model.skops measured.csv --rpm 1500",
        "```",
        "",
    ]
    with atomic_write(report, overwrite=args.overwrite) as fh:
        fh.write("\n".join(lines))
    print(
        f"accuracy {rep.cv_accuracy:.3f} (grouped CV, {rep.n_records} records); wrote {report}, "
        f"{model_file} and {len(figures)} figures"
    )
    return 0
