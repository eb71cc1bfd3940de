"""Generate a training dataset from a recipe, describe one, or write one record's scenario.

  gearmon dataset generate RECIPE -o DIR [--jobs N | --scheduler ADDRESS] [--limit N]
  gearmon dataset info DIR [--json]
  gearmon dataset scenario RECIPE INDEX -o FILE.toml
  gearmon dataset import FILES --labels LABELS.csv -o DIR [--fs HZ] [--column C] [--unit g]

RECIPE is a recipe file or a library name (``demo``, ``crack_severity``). ``generate`` writes
signal shards, a metadata table, a manifest and a dataset card into DIR; run the same command
again to resume an interrupted run. The records are the same whatever the number of jobs.
``import`` builds the same layout from measured files (CSV, .npy, Parquet, MATLAB .mat) listed in
a labels table (``file``, ``speed_rpm``, and ``label`` or ``bearing_defect``, ``crack_severity``,
``condition``, ``crack_depth_percent``; optional ``group``), each file cut into windows.

"""

from __future__ import annotations

import argparse

from gearmon.commands._args import number, sample_rate, teeth


def add_arguments(p: argparse.ArgumentParser) -> None:
    sub = p.add_subparsers(dest="action", metavar="ACTION", required=True)
    g = sub.add_parser(
        "generate",
        help="simulate a recipe's records into a dataset directory",
        description="Simulate a recipe's records into a dataset directory (resumable).",
    )
    g.add_argument("recipe", help="recipe TOML file or library name (demo, crack_severity)")
    g.add_argument(
        "-o", "--output", required=True, help="dataset directory (new, empty, or a run to resume)"
    )
    g.add_argument(
        "--jobs", type=number(1, 1024, integer=True), default=1, metavar="N",
        help="local worker processes (default 1)",
    )  # fmt: skip
    g.add_argument(
        "--scheduler", metavar="ADDRESS",
        help="run on a dask.distributed cluster, e.g. tcp://host:8786 (default: local)",
    )  # fmt: skip
    g.add_argument(
        "--limit", type=number(1, 1e9, integer=True), metavar="N",
        help="only N records, from every stratum in proportion (default: all)",
    )  # fmt: skip
    g.add_argument(
        "--overwrite",
        action="store_true",
        help="replace the dataset in DIR (another recipe's, or this one's generated afresh "
        "instead of resumed)",
    )
    g.add_argument("--json", action="store_true", help="print the manifest as JSON")
    g.set_defaults(_action=_generate)

    i = sub.add_parser(
        "info", help="what a dataset directory holds", description="What a dataset directory holds."
    )
    i.add_argument("directory", help="dataset directory")
    i.add_argument("--json", action="store_true", help="print as JSON")
    i.set_defaults(_action=_info)

    s = sub.add_parser(
        "scenario",
        help="write one record of a recipe as a plain scenario file",
        description="Write record INDEX of a recipe as a scenario file over the recipe's base "
        "(gearmon simulate of it gives the record).",
    )
    s.add_argument("recipe", help="recipe TOML file or library name")
    s.add_argument("index", type=number(0, 1e9, integer=True), help="record index")
    s.add_argument("-o", "--output", required=True, help="scenario file (.toml)")
    s.add_argument("--overwrite", action="store_true", help="replace an existing file")
    s.set_defaults(_action=_scenario)

    m = sub.add_parser(
        "import",
        help="build a dataset from measured files and a labels table",
        description="Build a dataset (the layout of generate) from measured signal files listed "
        "in a labels table: columns file (relative to FILES), speed_rpm, and label or "
        "bearing_defect, crack_severity, condition, crack_depth_percent; optional group (the "
        "cross-validation group, default the file). Each file is cut into whole windows.",
    )
    m.add_argument(
        "files", metavar="FILES", help="directory the table's file names are relative to"
    )
    m.add_argument("--labels", required=True, help="labels table (CSV with a header)")
    m.add_argument("-o", "--output", required=True, help="dataset directory (new or empty)")
    m.add_argument(
        "--fs", type=sample_rate, metavar="HZ",
        help="sampling rate [Hz] of files without a time column",
    )  # fmt: skip
    m.add_argument("--column", help="the channel of every file, by name or 0-based index")
    m.add_argument(
        "--unit", choices=("g", "m/s2"),
        help="unit of the signals (default: the column's unit suffix _g / _m_s2)",
    )  # fmt: skip
    m.add_argument(
        "--window-s", type=number(0, 1e5, low_open=True), default=1.0, metavar="S",
        help="record length [s]: each file gives its whole windows (default 1)",
    )  # fmt: skip
    m.add_argument(
        "--target", default="condition",
        choices=("crack_severity", "bearing_defect", "condition", "crack_depth_percent"),
        help="what the table's label column is (default condition)",
    )  # fmt: skip
    m.add_argument(
        "--bearing", help="the bearing (TOML file or library name, e.g. skf6205) for a "
        "bearing_defect model",
    )  # fmt: skip
    m.add_argument(
        "--teeth", type=teeth, nargs=2, metavar=("Z1", "Z2"),
        help="teeth of the gear pair, for a crack model",
    )  # fmt: skip
    m.add_argument("--overwrite", action="store_true", help="replace a dataset in DIR")
    m.add_argument("--json", action="store_true", help="print the manifest as JSON")
    m.set_defaults(_action=_import)


def run(args: argparse.Namespace) -> int:
    return int(args._action(args) or 0)


def _generate(args: argparse.Namespace) -> int:
    import json

    from gearmon.commands._output import json_safe
    from gearmon.datasets.generate import generate
    from gearmon.datasets.recipe import load_recipe
    from gearmon.errors import DatasetError

    if args.scheduler is not None and args.jobs != 1:
        raise DatasetError("give --jobs or --scheduler, not both (the cluster has its own workers)")
    recipe = load_recipe(args.recipe)
    manifest = generate(
        recipe,
        args.output,
        jobs=args.jobs,
        scheduler=args.scheduler,
        limit=args.limit,
        overwrite=args.overwrite,
    )
    if args.json:
        print(json.dumps(json_safe(manifest), indent=1))
    else:
        by = manifest["counts"]
        label = next(
            (c for c in ("crack_severity", "bearing_defect") if len(by[c]) > 1), "condition"
        )
        counts = ", ".join(f"{k} {v}" for k, v in by[label].items())
        print(
            f"{args.output}: {manifest['records']} records in {len(manifest['shards'])} shards "
            f"({manifest['signal']['name']}, {manifest['signal']['samples']} samples at "
            f"{manifest['signal']['sample_rate_hz']:g} Hz); {label}: {counts}"
        )
    return 0


def _info(args: argparse.Namespace) -> int:
    import json

    from gearmon.commands._output import json_safe
    from gearmon.datasets.store import info

    d = info(args.directory)
    if args.json:
        print(json.dumps(json_safe(d), indent=1))
        return 0
    if not d["finished"]:
        ident = d["identity"]
        print(
            f"{d['directory']}: unfinished dataset of recipe {ident['recipe']!r}, "
            f"{d['shards_written']} shards written; run the same generate command to finish it"
        )
        return 0
    sig = d["signal"]
    print(
        f"{d['directory']}: recipe {d['recipe']!r}, {d['records']} records, "
        f"{len(d['shards'])} {d['format']} shards, {d['bytes'] / 1e6:.1f} MB"
    )
    print(
        f"signal {sig['name']}: {sig['samples']} samples at {sig['sample_rate_hz']:g} Hz, "
        f"{d['dtype']}; {d['groups']} cross-validation groups"
    )
    for col, counts in d["counts"].items():
        print(f"{col}: " + ", ".join(f"{k} {v}" for k, v in counts.items()))
    for w in d.get("warnings", {}).values():
        print(f"warned in {w['count']} records: {w['example']}")
    return 0


def _scenario(args: argparse.Namespace) -> int:
    from gearmon.core.files import atomic_write, check_output
    from gearmon.datasets.recipe import load_recipe

    check_output(args.output, overwrite=args.overwrite, suffixes=(".toml",), what="scenario file")
    recipe = load_recipe(args.recipe)
    text = recipe.scenario_file(args.index)
    with atomic_write(args.output, "w", overwrite=args.overwrite, encoding="utf-8") as fh:
        fh.write(text)
    print(f"{args.output}: record {args.index} of recipe {recipe.name!r}")
    return 0


def _import(args: argparse.Namespace) -> int:
    import json

    from gearmon.commands._output import json_safe
    from gearmon.datasets.measured import import_records

    bearing = None
    if args.bearing is not None:
        from gearmon.simulator.scenario import load_bearing

        bearing = load_bearing(args.bearing).geometry()
    manifest = import_records(
        args.files,
        args.labels,
        args.output,
        fs=args.fs,
        column=args.column,
        unit=args.unit,
        window_s=args.window_s,
        target=args.target,
        bearing=bearing,
        teeth=None if args.teeth is None else tuple(args.teeth),
        overwrite=args.overwrite,
    )
    if args.json:
        print(json.dumps(json_safe(manifest), indent=1))
        return 0
    counts = "; ".join(
        f"{c}: " + ", ".join(f"{k} {v}" for k, v in n.items())
        for c, n in manifest["counts"].items()
    )
    sig = manifest["signal"]
    print(
        f"{args.output}: {manifest['records']} records of {sig['samples']} samples at "
        f"{sig['sample_rate_hz']:g} Hz in {manifest['groups']} groups; {counts}"
    )
    return 0
