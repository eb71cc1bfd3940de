"""Sphinx extension: the references generated from the code, so they cannot disagree with it.

- ``scenario-reference`` directive: every scenario table and key, with its unit, default,
  allowed values, meaning and source, read from the key metadata the validation reads
  (:mod:`gearmon.simulator.sections`);
- ``cli-reference`` directive: the ``--help`` of ``gearmon`` and of each subcommand;
- at ``config-inited``, before Sphinx lists its sources: the API pages
  (``reference/api/*.rst``, one per public module, its ``__all__`` as an autosummary table;
  compiled kernels left out) and the executed notebooks (:mod:`notebooks`, unless the caller
  already executed them for this build).
"""

from __future__ import annotations

import dataclasses
import importlib
import os
import re
from pathlib import Path

from docutils import nodes
from sphinx.util.docutils import SphinxDirective

#: the packages whose modules make the API reference (the command line has its own page)
API_PACKAGES = (
    "gearmon.simulator",
    "gearmon.diagnostics",
    "gearmon.datasets",
    "gearmon.classifier",
    "gearmon.core",
)
#: single modules of the API reference
API_SINGLE = ("gearmon.errors",)
#: the order tables are documented in (a file reads in this order); others follow
TABLE_ORDER = ("gear_pair", "stiffness", "crack", "operation", "load", "sensor", "dynamics",
               "bearing", "shaft_crack", "backlash")  # fmt: skip
HERE = Path(__file__).resolve().parent
DOCS = HERE.parent


# ---------------------------------------------------------------- scenario reference
def _toml(value) -> str:
    if value is None:
        return "(none)"
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, str):
        return f'"{value}"'
    if isinstance(value, tuple | list):
        return "[" + ", ".join(_toml(v) for v in value) + "]"
    if isinstance(value, float):
        return f"{value:g}"
    return str(value)


def _cell(text: str) -> str:
    return " ".join(str(text).split()) or " "


def _first_paragraph(doc: str | None) -> str:
    text = (doc or "").strip().split("\n\n")[0]
    return " ".join(text.split())


def _key_rows(cls) -> list[list[str]]:
    from gearmon.simulator.sections import key_specs

    rows = []
    for f, spec in key_specs(cls):
        if f.default is dataclasses.MISSING or spec.required:
            default = "**required**"
        else:
            default = f"``{_toml(f.default)}``"
        allowed = spec.allowed()
        if spec.items is not None:
            shape = spec.items_name if spec.items == 2 else f"a list of {spec.items}"
            alt = "a value or " if spec.scalar_or_items else ""
            if allowed.startswith("integer"):
                allowed = f"an {allowed}"
            elif allowed and not spec.choices:
                allowed = f"in {allowed}"
            allowed = f"{alt}{shape}" + (f", each {allowed}" if allowed else "")
        rows.append([f"``{f.name}``", spec.unit or " ", default, allowed or " ", spec.doc,
                     spec.source or " "])  # fmt: skip
    return rows


def _table_rst(title: str, cls, intro: str) -> list[str]:
    lines = [title, "~" * len(title), "", intro, ""]
    lines += [
        ".. list-table::",
        "   :header-rows: 1",
        "   :widths: 16 8 10 14 34 18",
        "",
        "   * - key",
        "     - unit",
        "     - default",
        "     - allowed",
        "     - meaning",
        "     - source of the default",
    ]
    for row in _key_rows(cls):
        lines.append(f"   * - {_cell(row[0])}")
        lines += [f"     - {_cell(c)}" for c in row[1:]]
    lines.append("")
    return lines


def scenario_reference_rst() -> list[str]:
    """The reStructuredText of every registered table, from the key metadata."""
    import gearmon.simulator.scenario  # noqa: F401  (the full registry)
    from gearmon.simulator.sections import key_specs, table_specs

    forms = {
        "table": "Written once, ``[{n}]``.",
        "array": "Zero or more ``[[{n}]]`` tables.",
        "table_or_array": "One ``[{n}]`` table, or up to {m} ``[[{n}]]`` tables.",
    }
    lines: list[str] = []
    specs = sorted(
        table_specs(),
        key=lambda s: TABLE_ORDER.index(s.name) if s.name in TABLE_ORDER else len(TABLE_ORDER),
    )
    for spec in specs:
        title = f"[[{spec.name}]]" if spec.form == "array" else f"[{spec.name}]"
        how = forms[spec.form].format(n=spec.name, m=spec.max_items)
        if spec.required:
            how += " Required."
        elif spec.attribute is None:
            how += " Absent: all defaults." if spec.has_defaults else " Absent: not simulated."
        where = (
            f"``Scenario.{spec.attribute}``"
            if spec.attribute
            else f'``Scenario.section("{spec.name}")``'
        )
        intro = (
            f"{_first_paragraph(spec.cls.__doc__)} {how} Read as {where}; class "
            f":class:`~{spec.cls.__module__}.{spec.cls.__qualname__}`."
        )
        lines += _table_rst(title, spec.cls, intro)
        for f, k in key_specs(spec.cls):
            if k.kind == "table" and k.subtable is not None:
                sub = f"[{spec.name}.{f.name}]"
                lines += _table_rst(sub, k.subtable, _first_paragraph(k.subtable.__doc__))
    return lines


class ScenarioReference(SphinxDirective):
    """``.. scenario-reference::``: the generated tables of every scenario key."""

    def run(self) -> list[nodes.Node]:
        return self.parse_text_to_nodes(
            "\n".join(scenario_reference_rst()), allow_section_headings=True
        )


# ---------------------------------------------------------------- command line reference
def cli_reference_rst() -> list[str]:
    """The ``--help`` of ``gearmon`` and of each subcommand, as literal blocks."""
    import argparse

    from gearmon.cli import build_parser

    parser = build_parser()
    os.environ.setdefault("COLUMNS", "100")
    lines = ["``gearmon``", "~~~~~~~~~~~", "", "::", ""]
    lines += ["   " + ln for ln in parser.format_help().splitlines()] + [""]
    sub = next(a for a in parser._actions if isinstance(a, argparse._SubParsersAction))
    todo = [(f"gearmon {name}", p) for name, p in sub.choices.items()]
    while todo:
        prog, p = todo.pop(0)
        title = f"``{prog}``"
        lines += [title, "~" * len(title), "", "::", ""]
        lines += ["   " + ln for ln in p.format_help().splitlines()] + [""]
        nested = [a for a in p._actions if isinstance(a, argparse._SubParsersAction)]
        for action in nested:  # gearmon dataset generate | info | scenario
            todo[:0] = [(f"{prog} {n}", q) for n, q in action.choices.items()]
    return lines


class CliReference(SphinxDirective):
    """``.. cli-reference::``: the help of every command."""

    def run(self) -> list[nodes.Node]:
        return self.parse_text_to_nodes("\n".join(cli_reference_rst()), allow_section_headings=True)


# ---------------------------------------------------------------- API pages
def _api_modules() -> list[str]:
    import pkgutil

    names = []
    for pkg in API_PACKAGES:
        mod = importlib.import_module(pkg)
        names.append(pkg)
        for info in pkgutil.walk_packages(mod.__path__, pkg + "."):
            if info.name.rsplit(".", 1)[-1].startswith("_"):
                continue
            names.append(info.name)
    return [*names, *API_SINGLE]


def _is_lazy_package(mod) -> bool:
    return hasattr(mod, "__path__") and "__getattr__" in vars(mod)


def _defined_here(module_name: str) -> list[str]:
    """The public names a module defines (its ``__all__``, else its own functions and
    classes); compiled kernels left out (their numpy references are documented)."""
    import inspect

    from numba.core.registry import CPUDispatcher

    mod = importlib.import_module(module_name)
    names = getattr(mod, "__all__", None)
    if names is None:
        names = [
            n
            for n, v in vars(mod).items()
            if not n.startswith("_")
            and (inspect.isfunction(v) or inspect.isclass(v) or isinstance(v, CPUDispatcher))
            and getattr(v, "__module__", None) == module_name
        ]
    listed = set(getattr(mod, "__all__", ()))
    keep = []
    for n in names:
        obj = getattr(mod, n, None)
        if obj is None or n.startswith("_"):
            continue
        if isinstance(obj, CPUDispatcher) and n not in listed:
            continue  # a compiled kernel: its numpy reference is documented
        if isinstance(obj, type(mod)):
            continue  # a submodule: it has its own page
        keep.append(n)
    return sorted(keep, key=str.lower)


def _home(obj, default: str, name: str) -> str:
    """The module whose page documents ``obj`` (for data: the first module listing ``name`` in
    its ``__all__`` with this very object)."""
    if callable(obj) or isinstance(obj, type):
        return getattr(obj, "__module__", None) or default
    for m in _api_modules():
        mod = importlib.import_module(m)
        if _is_lazy_package(mod):
            continue
        if name in getattr(mod, "__all__", ()) and getattr(mod, name, None) is obj:
            return m
    return default


def _page(name: str) -> str:
    mod = importlib.import_module(name)
    title = f"``{name}``"
    lines = [title, "=" * len(title), "", f".. automodule:: {name}", "   :no-members:", ""]
    if _is_lazy_package(mod):
        # the package's public names, each documented on the page of the module defining it
        rows = []
        for n in sorted(mod.__all__, key=str.lower):
            obj = getattr(mod, n)
            home = _home(obj, name, n)
            doc = (getattr(obj, "__doc__", None) or "").strip().splitlines()
            first = _ROLE.sub(lambda m: f"``{m.group(1)}``", doc[0]) if doc else " "
            if not callable(obj) and not isinstance(obj, type):
                first = " "  # data: its type's docstring says nothing of it
            rows.append((f":py:obj:`{n} <{home}.{n}>`", first))
        lines += [".. list-table::", "   :header-rows: 0", "   :widths: 30 70", ""]
        for ref, doc in rows:
            lines += [f"   * - {ref}", f"     - {' '.join(doc.split()) or ' '}"]
        lines.append("")
        return "\n".join(lines) + "\n"
    public = _defined_here(name)
    if public:
        lines += [f".. currentmodule:: {name}", "", ".. autosummary::", "   :toctree: generated",
                  "   :nosignatures:", ""]  # fmt: skip
        lines += [f"   {n}" for n in public]
    return "\n".join(lines) + "\n"


def write_api_pages(out: Path) -> list[str]:
    """One page per module of the library; returns the page names."""
    out.mkdir(parents=True, exist_ok=True)
    pages = []
    for name in _api_modules():
        page = name.replace("gearmon.", "", 1) if name != "gearmon.errors" else "errors"
        text = _page(name)
        target = out / f"{page}.rst"
        if not target.exists() or target.read_text() != text:
            target.write_text(text)
        pages.append(page)
    index = ["API reference", "=============", "",
             "Every module of the library, with the public names it defines (compiled kernels",
             "left out: their numpy references are documented). A package's page lists its",
             "public API, each name documented in the module that defines it;",
             "``gearmon.simulator`` re-exports the most used (``GearPair``, ``load_scenario``,",
             "``simulate``, the table classes, ``Record``...).", "",
             ".. toctree::", "   :maxdepth: 1", ""]  # fmt: skip
    index += [f"   {p}" for p in pages]
    text = "\n".join(index) + "\n"
    target = out / "index.rst"
    if not target.exists() or target.read_text() != text:
        target.write_text(text)
    for stale in set(out.glob("*.rst")) - {out / f"{p}.rst" for p in pages} - {target}:
        stale.unlink()
    # autosummary's stubs of names no longer listed (it writes the current ones itself)
    listed = {f"{m}.{n}.rst" for m in _api_modules() for n in _listed_names(m)}
    for stale in (out / "generated").glob("*.rst"):
        if stale.name not in listed:
            stale.unlink()
    return pages


def _listed_names(module_name: str) -> list[str]:
    mod = importlib.import_module(module_name)
    return [] if _is_lazy_package(mod) else _defined_here(module_name)


def _config_inited(app, config) -> None:
    # before Sphinx lists the source files: the API pages and the executed notebooks
    write_api_pages(DOCS / "reference" / "api")
    if os.environ.get("GEARMON_DOCS_NOTEBOOKS_EXECUTED") != "1":
        from notebooks import execute_notebooks

        failed = {n: e.errors for n, e in execute_notebooks().items() if e.errors}
        if failed:
            raise RuntimeError(f"notebooks failed to execute: {failed}")


_BARS = re.compile(r"(?<![`\\|])\|(?=[^\s|`])([^|`\n]{1,60}?)(?<=[^\s|])\|(?![`|])")
_ROLE = re.compile(r":[a-z]+:`~?([^`<]+?)(?:\s*<[^>]+>)?`")


def _plain_bars(app, what, name, obj, options, lines) -> None:
    """Docstrings write absolute values as |x| (plain text); outside literals reST would read
    them as substitutions, so escape them."""
    out = []
    for line in lines:
        parts = line.split("``")
        for i in range(0, len(parts), 2):  # outside inline literals only
            parts[i] = _BARS.sub(r"\\|\1\\|", parts[i])
        out.append("``".join(parts))
    lines[:] = out


def setup(app):
    app.setup_extension("sphinx.ext.autodoc")  # its events, before this extension connects
    app.connect("autodoc-process-docstring", _plain_bars)
    app.add_directive("scenario-reference", ScenarioReference)
    app.add_directive("cli-reference", CliReference)
    app.connect("config-inited", _config_inited)
    return {"parallel_read_safe": True, "parallel_write_safe": True, "version": "1"}
