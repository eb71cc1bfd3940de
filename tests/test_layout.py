"""The package's layout rules, read from the source: imports go one way, kernels stay apart.

- no import cycle among gearmon's modules, counting imports inside function bodies (only
  ``if TYPE_CHECKING:`` blocks are left out);
- the simulator never imports the diagnostics, neither imports the command line, and
  ``gearmon.core`` imports neither;
- the library imports its own modules at module level (a function-level import hides the
  dependency); only the command modules import lazily, to keep ``gearmon --help`` fast;
- no prefix-grouped flat modules in ``gearmon/simulator`` (a shared prefix is a subpackage);
- one module chooses the Newmark kernel, and no kernel module imports another;
- every module whose compiled functions call another module's compiled functions lists that
  module (and what it calls in turn) in its ``jit_cache.guard``, since numba keys its on-disk
  cache on the function's own file only.
"""

from __future__ import annotations

import ast
import importlib
import pkgutil
import sys
from pathlib import Path

import pytest

import gearmon

ROOT = Path(gearmon.__file__).resolve().parent


def _modules() -> dict[str, Path]:
    out = {}
    for f in ROOT.rglob("*.py"):
        parts = list(f.relative_to(ROOT.parent).with_suffix("").parts)
        if parts[-1] == "__init__":
            parts = parts[:-1]
        out[".".join(parts)] = f
    return out


MODULES = _modules()


def _imports(path: Path) -> list[ast.stmt]:
    out: list[ast.stmt] = []

    def visit(node: ast.AST) -> None:
        if isinstance(node, ast.If) and (
            getattr(node.test, "id", None) == "TYPE_CHECKING"
            or getattr(node.test, "attr", None) == "TYPE_CHECKING"
        ):
            for n in node.orelse:
                visit(n)
            return
        if isinstance(node, ast.Import | ast.ImportFrom):
            out.append(node)
        for child in ast.iter_child_nodes(node):
            visit(child)

    visit(ast.parse(path.read_text(), str(path)))
    return out


def _targets(name: str) -> set[str]:
    """The gearmon modules ``name`` imports (function bodies included)."""
    path = MODULES[name]
    here = name.split(".") if path.name == "__init__.py" else name.split(".")[:-1]
    found = set()
    for node in _imports(path):
        if isinstance(node, ast.Import):
            candidates = [a.name for a in node.names]
        else:
            base = node.module.split(".") if node.module else []
            if node.level:
                base = here[: len(here) - node.level + 1] + base
            b = ".".join(base)
            candidates = [f"{b}.{a.name}" if f"{b}.{a.name}" in MODULES else b for a in node.names]
        for t in candidates:
            while t and t not in MODULES:
                t = t.rpartition(".")[0]
            if t and t != name and t != "gearmon":
                found.add(t)
    return found


GRAPH = {name: _targets(name) for name in MODULES}


def test_no_import_cycle():
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    on: set[str] = set()
    cycles: list[list[str]] = []
    counter = [0]

    def strong(v: str) -> None:
        index[v] = low[v] = counter[0]
        counter[0] += 1
        stack.append(v)
        on.add(v)
        for w in GRAPH[v]:
            if w not in index:
                strong(w)
                low[v] = min(low[v], low[w])
            elif w in on:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            comp = []
            while True:
                w = stack.pop()
                on.discard(w)
                comp.append(w)
                if w == v:
                    break
            if len(comp) > 1:
                cycles.append(sorted(comp))

    limit = sys.getrecursionlimit()
    sys.setrecursionlimit(max(limit, 10_000))
    try:  # restored: a raised limit lets later tests' deep-nesting refusals pass unseen
        for v in GRAPH:
            if v not in index:
                strong(v)
    finally:
        sys.setrecursionlimit(limit)
    assert cycles == []


@pytest.mark.parametrize(
    ("importer", "forbidden"),
    [
        ("gearmon.simulator", ("gearmon.diagnostics", "gearmon.commands", "gearmon.cli")),
        ("gearmon.diagnostics", ("gearmon.simulator", "gearmon.commands", "gearmon.cli")),
        ("gearmon.core", ("gearmon.simulator", "gearmon.diagnostics", "gearmon.commands",
                          "gearmon.cli")),
        ("gearmon.datasets", ("gearmon.commands", "gearmon.cli", "gearmon.classifier")),
    ],
)  # fmt: skip
def test_layers_import_downward(importer, forbidden):
    bad = [
        (m, t)
        for m, targets in GRAPH.items()
        if m == importer or m.startswith(importer + ".")
        for t in targets
        if any(t == f or t.startswith(f + ".") for f in forbidden)
    ]
    assert bad == []


def test_library_imports_its_modules_at_module_level():
    hidden = []
    for name, path in MODULES.items():
        if name.startswith(("gearmon.commands", "gearmon.cli")):
            continue
        tree = ast.parse(path.read_text(), str(path))
        top = {n.lineno for n in tree.body} | {
            n.lineno for b in tree.body if isinstance(b, ast.If) for n in b.body
        }  # TYPE_CHECKING blocks are top level too
        for node in _imports(path):
            mod = node.module if isinstance(node, ast.ImportFrom) else node.names[0].name
            if (mod or "").startswith("gearmon") and node.lineno not in top:
                hidden.append(f"{name}:{node.lineno} imports {mod}")
    assert not hidden, hidden


def test_the_simulator_guide_lists_its_layers_in_import_order():
    """docs/guides/simulate.md lists the simulator's modules and subpackages, each importing
    only those above it: the list is complete and the claim true."""
    guide = (ROOT.parent / "docs" / "guides" / "simulate.md").read_text()
    block = guide.split("```text\ngearmon/simulator/\n", 1)[1].split("```", 1)[0]
    order = [line.split()[0].rstrip("/").removesuffix(".py") for line in block.splitlines()]
    units = {p.stem for p in (ROOT / "simulator").iterdir() if p.suffix == ".py" or p.is_dir()}
    units -= {"__init__", "__pycache__", "scenarios"}
    assert sorted(order) == sorted(units)
    rank = {u: i for i, u in enumerate(order)}
    wrong = []
    for name, path in MODULES.items():
        parts = name.split(".")
        if parts[:2] != ["gearmon", "simulator"] or len(parts) < 3:
            continue
        for node in _imports(path):
            for target in _targets_of(node, name):
                tp = target.split(".")
                if tp[:2] == ["gearmon", "simulator"] and len(tp) > 2 and tp[2] != parts[2]:
                    if rank[tp[2]] > rank[parts[2]]:
                        wrong.append(f"{name} imports {target}")
    assert not wrong, wrong


def _targets_of(node: ast.stmt, importer: str) -> list[str]:
    if isinstance(node, ast.Import):
        return [a.name for a in node.names]
    base = node.module or ""
    return [f"{base}.{a.name}" if f"{base}.{a.name}" in MODULES else base for a in node.names]


def test_no_prefix_grouped_flat_modules_in_the_simulator():
    flat = [p.stem for p in (ROOT / "simulator").glob("*.py") if p.stem != "__init__"]
    prefixes = [s.split("_")[0] for s in flat]
    shared = {p for p in prefixes if prefixes.count(p) > 1}
    assert shared == set(), f"modules sharing a prefix: {sorted(shared)}"


KERNELS = {
    "gearmon.simulator.dynamics.newmark.linear",
    "gearmon.simulator.dynamics.newmark.one_bearing",
    "gearmon.simulator.dynamics.newmark.two_bearings",
}


def test_one_dispatch_and_no_kernel_imports_another():
    for k in KERNELS:
        assert GRAPH[k] & KERNELS == set(), k
    importers = {m for m, t in GRAPH.items() if t & KERNELS}
    assert importers == {"gearmon.simulator.dynamics.newmark.solver"}


def _compiled_calls() -> dict[str, set[str]]:
    """Module -> the other modules whose compiled functions its compiled functions call."""
    from numba.core.registry import CPUDispatcher

    calls: dict[str, set[str]] = {}
    for info in pkgutil.walk_packages([str(ROOT / "simulator")], "gearmon.simulator."):
        mod = importlib.import_module(info.name)
        ns = vars(mod)
        own = [v for v in ns.values() if isinstance(v, CPUDispatcher)
               and v.py_func.__module__ == mod.__name__]  # fmt: skip
        deps: set[str] = set()
        for d in own:
            names = set()
            codes = [d.py_func.__code__]
            while codes:
                c = codes.pop()
                names |= set(c.co_names)
                codes += [k for k in c.co_consts if hasattr(k, "co_names")]
            for n in names:
                v = ns.get(n)
                if isinstance(v, CPUDispatcher) and v.py_func.__module__ != mod.__name__:
                    deps.add(v.py_func.__module__)
                elif hasattr(v, "__name__") and type(v).__name__ == "module":
                    for attr in names:
                        w = getattr(v, attr, None)
                        if isinstance(w, CPUDispatcher):
                            deps.add(w.py_func.__module__)
        if own or deps:
            calls[mod.__name__] = deps - {mod.__name__}
    return calls


def test_every_cross_module_compiled_call_is_guarded():
    from gearmon.simulator import jit_cache

    calls = _compiled_calls()
    assert "gearmon.simulator.dynamics.newmark.one_bearing" in calls  # the walk saw the kernels

    def closure(m: str, seen: set[str]) -> set[str]:
        for d in calls.get(m, ()):
            if d not in seen:
                seen.add(d)
                closure(d, seen)
        return seen

    missing = {}
    for m in calls:
        need = {str(Path(sys.modules[d].__file__).resolve()) for d in closure(m, set())}
        listed = set(jit_cache.GUARDS.get(str(Path(sys.modules[m].__file__).resolve()), ()))
        if need - listed:
            missing[m] = sorted(Path(p).stem for p in need - listed)
    assert missing == {}


#: what the repository's top level holds (a stray directory, a fuzz run's output written into
#: the working tree, fails here before it is committed)
TOP_LEVEL = {".ci", ".gitignore", "Makefile", "README.md", "benchmarks", "datasets", "docs",
             "gearmon", "notebooks", "pyproject.toml", "simulator", "tests"}  # fmt: skip


def test_the_repository_holds_only_its_own_top_level_entries():
    """Every top-level entry of the checkout is one of TOP_LEVEL or ignored by .gitignore (a
    stray file would be committed with the next ``git add -A``)."""
    import fnmatch

    repo = ROOT.parent
    ignored = [
        ln.strip().rstrip("/")
        for ln in (repo / ".gitignore").read_text().splitlines()
        if ln.strip() and not ln.startswith(("#", "!")) and "/" not in ln.strip().rstrip("/")
    ]
    stray = [
        p.name
        for p in repo.iterdir()
        if p.name not in TOP_LEVEL
        and p.name != ".git"
        and not any(fnmatch.fnmatch(p.name, pat) for pat in ignored)
    ]
    assert stray == []
