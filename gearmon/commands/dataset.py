"""Generate a training dataset from a recipe, describe one, or write one record's scenario.

  gearmon dataset generate RECIPE -o DIR [--jobs N | --scheduler ADDRESS] [--limit N]
  gearmon dataset info DIR [--json]
  gearmon dataset scenario RECIPE INDEX -o FILE.toml

RECIPE is a recipe file or a library name (``demo``, ``crack_severity``). ``generate`` writes
signal shards, a metadata table, a manifest and a dataset card into DIR; run the same command
again to resume an interrupted run. The records are the same whatever the number of jobs.
"""

from __future__ import annotations

import argparse

from gearmon.commands._args import number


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
        "--overwrite", action="store_true", help="replace a dataset of another recipe in DIR"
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
        counts = ", ".join(f"{k} {v}" for k, v in manifest["counts"]["crack_severity"].items())
        print(
            f"{args.output}: {manifest['records']} records in {len(manifest['shards'])} shards "
            f"({manifest['signal']['name']}, {manifest['signal']['samples']} samples at "
            f"{manifest['signal']['sample_rate_hz']:g} Hz); crack_severity: {counts}"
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
