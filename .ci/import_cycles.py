#!/usr/bin/env python3
"""Import structure check: the module import graph of the source tree, built with ``ast``.

Every ``import``/``from ... import`` of a bridgetrain module is an edge, found anywhere in a
file and tagged by where it runs:

- *module level*: runs when the importing module is imported (top level, class bodies, ``try``
  and ``if`` blocks at top level);
- *deferred*: inside a function (or lambda), or under ``if __name__ == "__main__":``; runs only
  when called.

Imports under ``if TYPE_CHECKING:`` are left out (they never run). The folders and the package
names they install as are read from setup.cfg's ``package_dir``, so the check needs no import
of the package (and no Exudyn): stdlib only.

The check fails (exit status 1) on any cycle among the module-level edges (a module that
cannot be imported first without the other half-initialised), on any cycle of the whole graph
(deferred edges included) through the output catalogue or a declaration module (``COLLECTED``:
the catalogue collects the declarations without importing the code that writes the outputs, so
no chain of imports, even inside functions, leads from a code module back into it and out
again), and on a package-level edge against the layering below, at module level. It reports
the strongly connected components of the whole graph (the other deferred cycles are lazy
imports of registries and helpers, listed, not failed) and every package edge against the
layering (deferred ones are listed, not failed).

Layering, top to bottom (an edge may point down or sideways, never up)::

    studies -> toolbox (bridgetrain, bridgetrain.components) -> models -> nonlinear -> base

``base``: the toolbox modules every layer may use (``BASE``: errors, units, the input-file layer,
signal filters, the output catalogue, its declarations and the Series it makes; a package listed
there with its submodules); they import nothing above them at module level.

Usage: ``python .ci/import_cycles.py [--root DIR] [--edges]``.
"""
from __future__ import annotations

import argparse
import ast
import configparser
import sys
from dataclasses import dataclass
from pathlib import Path

ROOT_PACKAGE = "bridgetrain"
# the layers, top first; a module's layer is the longest package prefix listed here
LAYERS = {"bridgetrain.studies": 0, "bridgetrain": 1, "bridgetrain.components": 1,
          "bridgetrain.models": 2, "bridgetrain.nonlinear": 3}
# the toolbox modules below every package (a module listed here is its own layer, the lowest)
BASE = ("bridgetrain._version", "bridgetrain.errors", "bridgetrain.units", "bridgetrain.inputs",
        "bridgetrain.signals", "bridgetrain.catalogue", "bridgetrain.declarations", "bridgetrain.series")
# the output catalogue and its declaration modules (with submodules): no cycle through them, even
# counting the imports inside functions
COLLECTED = ("bridgetrain.catalogue", "bridgetrain.declarations")
LAYER_NAMES = {0: "studies", 1: "toolbox", 2: "models", 3: "nonlinear", 4: "base"}


@dataclass(frozen=True)
class Edge:
    """One import of module ``target`` by module ``source`` (file line ``line``)."""

    source: str
    target: str
    line: int
    deferred: bool      # inside a function or under ``if __name__ == "__main__"``


def package_dirs(root: Path) -> dict[str, Path]:
    """The package name -> folder map of setup.cfg's ``[options] package_dir``."""
    cfg = configparser.ConfigParser()
    cfg.read(root / "setup.cfg")
    mapping = {}
    for line in cfg.get("options", "package_dir").strip().splitlines():
        name, _, folder = line.partition("=")
        mapping[name.strip()] = root / folder.strip()
    return mapping


def modules(root: Path) -> dict[str, Path]:
    """Every module of the source tree: dotted name -> file (a package is its ``__init__.py``)."""
    found: dict[str, Path] = {}
    for package, folder in package_dirs(root).items():
        for path in sorted(folder.rglob("*.py")):
            parts = path.relative_to(folder).with_suffix("").parts
            if any(not p.isidentifier() for p in parts):
                continue
            if parts[-1] == "__init__":
                parts = parts[:-1]
            name = ".".join((package, *parts))
            # a subfolder that setup.cfg maps itself (none today) keeps its own mapping
            found.setdefault(name, path)
    return found


def _is_type_checking(test: ast.expr) -> bool:
    return (isinstance(test, ast.Name) and test.id == "TYPE_CHECKING") or (
        isinstance(test, ast.Attribute) and test.attr == "TYPE_CHECKING")


def _is_main_guard(test: ast.expr) -> bool:
    return (isinstance(test, ast.Compare) and isinstance(test.left, ast.Name) and test.left.id == "__name__"
            and len(test.comparators) == 1 and isinstance(test.comparators[0], ast.Constant)
            and test.comparators[0].value == "__main__")


class _Collector(ast.NodeVisitor):
    def __init__(self, module: str, is_package: bool, known: set[str]):
        self.module, self.is_package, self.known = module, is_package, known
        self.depth = 0          # > 0: inside a function or the __main__ block
        self.edges: list[Edge] = []
        self.seen: set[tuple[str, str, bool]] = set()

    def _add(self, target: str, line: int) -> None:
        # the longest known module the dotted name starts with (``a.b.c`` of a function c: ``a.b``)
        while target and target not in self.known:
            target = target.rpartition(".")[0]
        if target and target != self.module:
            edge = Edge(self.module, target, line, self.depth > 0)
            if (edge.source, edge.target, edge.deferred) not in self.seen:
                self.seen.add((edge.source, edge.target, edge.deferred))
                self.edges.append(edge)

    def _deferred(self, node: ast.AST) -> None:
        self.depth += 1
        self.generic_visit(node)
        self.depth -= 1

    visit_FunctionDef = visit_AsyncFunctionDef = visit_Lambda = _deferred

    def visit_If(self, node: ast.If) -> None:
        if _is_type_checking(node.test):
            for child in node.orelse:
                self.visit(child)
        elif _is_main_guard(node.test):
            self.depth += 1
            for child in node.body:
                self.visit(child)
            self.depth -= 1
            for child in node.orelse:
                self.visit(child)
        else:
            self.generic_visit(node)

    def visit_Import(self, node: ast.Import) -> None:
        for alias in node.names:
            if alias.name == ROOT_PACKAGE or alias.name.startswith(ROOT_PACKAGE + "."):
                self._add(alias.name, node.lineno)

    def visit_ImportFrom(self, node: ast.ImportFrom) -> None:
        if node.level:
            base = self.module if self.is_package else self.module.rpartition(".")[0]
            for _ in range(node.level - 1):
                base = base.rpartition(".")[0]
            name = f"{base}.{node.module}" if node.module else base
        else:
            name = node.module or ""
        if not (name == ROOT_PACKAGE or name.startswith(ROOT_PACKAGE + ".")):
            return
        for alias in node.names:     # ``from pkg import submodule`` imports the submodule
            sub = f"{name}.{alias.name}"
            self._add(sub if sub in self.known else name, node.lineno)


def import_edges(root: Path) -> list[Edge]:
    """The import edges among the modules of the source tree, one per (importer, imported module,
    deferred or not), with the line of the first such import (TYPE_CHECKING imports left out)."""
    mods = modules(root)
    known = set(mods)
    edges: list[Edge] = []
    for name, path in mods.items():
        tree = ast.parse(path.read_text(encoding="utf-8"), filename=str(path))
        collector = _Collector(name, path.name == "__init__.py", known)
        collector.visit(tree)
        edges += collector.edges
    return edges


def strongly_connected(nodes: set[str], edges: list[Edge]) -> list[list[str]]:
    """The strongly connected components with more than one module (Tarjan, iterative), sorted."""
    succ: dict[str, set[str]] = {n: set() for n in nodes}
    for e in edges:
        succ[e.source].add(e.target)
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    on_stack: set[str] = set()
    stack: list[str] = []
    found: list[list[str]] = []
    counter = 0
    for start in sorted(nodes):
        if start in index:
            continue
        work = [(start, iter(sorted(succ[start])))]
        index[start] = low[start] = counter
        counter += 1
        stack.append(start)
        on_stack.add(start)
        while work:
            node, children = work[-1]
            for child in children:
                if child not in index:
                    index[child] = low[child] = counter
                    counter += 1
                    stack.append(child)
                    on_stack.add(child)
                    work.append((child, iter(sorted(succ[child]))))
                    break
                if child in on_stack:
                    low[node] = min(low[node], index[child])
            else:
                work.pop()
                if work:
                    low[work[-1][0]] = min(low[work[-1][0]], low[node])
                if low[node] == index[node]:
                    component = []
                    while True:
                        member = stack.pop()
                        on_stack.discard(member)
                        component.append(member)
                        if member == node:
                            break
                    if len(component) > 1:
                        found.append(sorted(component))
    return sorted(found, key=lambda c: (-len(c), c))


def _within(module: str, packages: tuple[str, ...]) -> bool:
    return any(module == p or module.startswith(p + ".") for p in packages)


def layer(module: str) -> int:
    """The layer of a module (0 top: studies ... 4 bottom: base)."""
    if _within(module, BASE):
        return 4
    best = ""
    for package in LAYERS:
        if (module == package or module.startswith(package + ".")) and len(package) > len(best):
            best = package
    return LAYERS[best]


def upward(edges: list[Edge]) -> list[Edge]:
    """The edges that point up the layering (a lower layer importing a higher one)."""
    return [e for e in edges if layer(e.source) > layer(e.target)]


def collected_cycles(components: list[list[str]]) -> list[list[str]]:
    """The strongly connected components (of the whole graph) holding a COLLECTED module."""
    return [c for c in components if any(_within(m, COLLECTED) for m in c)]


def package_matrix(edges: list[Edge]) -> dict[tuple[str, str], tuple[int, int]]:
    """(source layer, target layer) -> (module-level, deferred) edge counts, across layers only."""
    counts: dict[tuple[str, str], list[int]] = {}
    for e in edges:
        a, b = LAYER_NAMES[layer(e.source)], LAYER_NAMES[layer(e.target)]
        if a != b:
            counts.setdefault((a, b), [0, 0])[e.deferred] += 1
    return {k: (v[0], v[1]) for k, v in sorted(counts.items())}


def _short(module: str) -> str:
    return module.removeprefix(ROOT_PACKAGE + ".") if module != ROOT_PACKAGE else module


def report(root: Path, show_edges: bool = False) -> tuple[str, bool]:
    """The text report and whether the check passes (no module-level cycle, no cycle through the
    catalogue even counting deferred imports, no module-level upward edge)."""
    mods = modules(root)
    edges = import_edges(root)
    nodes = set(mods)
    top = [e for e in edges if not e.deferred]
    deferred = [e for e in edges if e.deferred]
    pairs = {(e.source, e.target) for e in edges}
    top_pairs = {(e.source, e.target) for e in top}
    lines = [f"modules: {len(mods)}; imported module pairs: {len(pairs)} ({len(top_pairs)} at module level, "
             f"{len(pairs - top_pairs)} = {100 * len(pairs - top_pairs) / max(len(pairs), 1):.0f} % only inside "
             f"functions); import edges (pair x where): {len(edges)}"]
    cycles = strongly_connected(nodes, top)
    lines.append(f"module-level cycles: {len(cycles)}")
    for comp in cycles:
        lines.append(f"  CYCLE ({len(comp)} modules): " + ", ".join(_short(m) for m in comp))
        members = set(comp)
        for e in top:
            if e.source in members and e.target in members:
                lines.append(f"    {_short(e.source)} -> {_short(e.target)}  ({mods[e.source].relative_to(root)}:{e.line})")
    whole = strongly_connected(nodes, edges)
    lines.append(f"cycles counting deferred imports too: {len(whole)}")
    for comp in whole:
        members = set(comp)
        inside = sum(1 for e in deferred if e.source in members and e.target in members)
        lines.append(f"  {len(comp)} modules ({inside} deferred edges among them): " + ", ".join(_short(m) for m in comp))
    through = collected_cycles(whole)
    lines.append(f"cycles through the output catalogue or a declaration module, deferred imports counted: {len(through)}")
    for comp in through:
        lines.append(f"  CATALOGUE CYCLE ({len(comp)} modules): " + ", ".join(_short(m) for m in comp))
        members = set(comp)
        for e in sorted(edges, key=lambda e: (e.source, e.target)):
            if e.source in members and e.target in members:
                where = "deferred" if e.deferred else "module level"
                lines.append(f"    {_short(e.source)} -> {_short(e.target)}  ({mods[e.source].relative_to(root)}:{e.line}, "
                             f"{where})")
    lines.append("package dependencies (module level / deferred edges):")
    for (a, b), (n_top, n_def) in package_matrix(edges).items():
        lines.append(f"  {a:9s} -> {b:9s} {n_top:4d} / {n_def:d}")
    up = upward(edges)
    up_top = [e for e in up if not e.deferred]
    lines.append(f"edges against the layering studies -> toolbox -> models -> nonlinear -> base: "
                 f"{len(up_top)} module level, {len(up) - len(up_top)} deferred")
    for e in sorted(up, key=lambda e: (e.deferred, e.source, e.target)):
        where = "deferred" if e.deferred else "MODULE LEVEL"
        lines.append(f"  {_short(e.source)} -> {_short(e.target)}  ({mods[e.source].relative_to(root)}:{e.line}, {where})")
    if show_edges:
        lines.append("all edges:")
        for e in sorted(edges, key=lambda e: (e.source, e.target, e.line)):
            lines.append(f"  {_short(e.source)} -> {_short(e.target)}  {e.line}{' deferred' if e.deferred else ''}")
    ok = not cycles and not through and not up_top
    lines.append("import structure: " + ("ok" if ok else "FAILED (module-level cycle, cycle through the catalogue "
                                          "or upward edge)"))
    return "\n".join(lines), ok


def main(argv: list[str] | None = None) -> int:
    """Print the report; exit status 1 when the check fails."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--root", type=Path, default=Path(__file__).resolve().parent.parent,
                        help="the source tree (the folder holding setup.cfg)")
    parser.add_argument("--edges", action="store_true", help="list every edge too")
    args = parser.parse_args(argv)
    text, ok = report(args.root, args.edges)
    print(text)
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
