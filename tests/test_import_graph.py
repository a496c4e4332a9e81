"""No import circles inside ``sim2d3d``: data flows one way between its modules.

The graph is built from the source with :mod:`ast`, not by importing: every ``import`` and
``from ... import`` anywhere in a module counts (module level, inside functions, under
``if TYPE_CHECKING:``), because a deferred import is still a circle between two concepts. Relative
imports are resolved, and ``from pkg import name`` is an edge to ``pkg.name`` when that is a module
(and to ``pkg`` only for names that are not submodules).
An edge goes to the module named, not to its parent packages (which Python also runs first), so a
package ``__init__`` that re-exports its submodules is not a circle by itself.
"""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

PACKAGE = "sim2d3d"
ROOT = Path(__file__).resolve().parents[1] / PACKAGE


def module_names(root: Path = ROOT, package: str = PACKAGE) -> dict[str, Path]:
    """Dotted module name -> source file, for every ``.py`` under ``root`` (``__init__`` = package)."""
    out: dict[str, Path] = {}
    for path in sorted(root.rglob("*.py")):
        parts = list(path.relative_to(root).with_suffix("").parts)
        if parts[-1] == "__init__":
            parts = parts[:-1]
        out[".".join([package, *parts])] = path
    return out


def _resolve_from(module: str, is_package: bool, node: ast.ImportFrom) -> str:
    """The absolute module a ``from X import ...`` statement in ``module`` names."""
    if not node.level:
        return node.module or ""
    base = module.split(".") if is_package else module.split(".")[:-1]
    if node.level > 1:
        base = base[: len(base) - (node.level - 1)]
    return ".".join([*base, *([node.module] if node.module else [])])


def _known(name: str, modules: dict[str, Path]) -> str | None:
    """The longest prefix of ``name`` that is one of ``modules`` (``a.b.c`` -> ``a.b``), or None."""
    parts = name.split(".")
    for n in range(len(parts), 0, -1):
        prefix = ".".join(parts[:n])
        if prefix in modules:
            return prefix
    return None


def imports_of(module: str, modules: dict[str, Path]) -> set[str]:
    """The package modules that ``module`` imports anywhere in its source (never itself)."""
    path = modules[module]
    is_package = path.name == "__init__.py"
    out: set[str] = set()
    for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"), filename=str(path))):
        if isinstance(node, ast.Import):
            for alias in node.names:
                if (hit := _known(alias.name, modules)) is not None:
                    out.add(hit)
        elif isinstance(node, ast.ImportFrom):
            base = _resolve_from(module, is_package, node)
            names_from_base = False
            for alias in node.names:
                if f"{base}.{alias.name}" in modules:  # `from pkg import submodule`: that module
                    out.add(f"{base}.{alias.name}")
                else:  # a name defined in base itself
                    names_from_base = True
            if names_from_base and (hit := _known(base, modules)) is not None:
                out.add(hit)
    out.discard(module)
    return out


def import_graph(modules: dict[str, Path]) -> dict[str, set[str]]:
    return {m: imports_of(m, modules) for m in modules}


def strongly_connected(graph: dict[str, set[str]]) -> list[list[str]]:
    """Tarjan's strongly connected components with more than one module (each sorted), sorted."""
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    on_stack: set[str] = set()
    found: list[list[str]] = []
    counter = 0
    for root in sorted(graph):
        if root in index:
            continue
        # Iterative DFS: (node, iterator over its successors).
        work = [(root, iter(sorted(graph[root])))]
        index[root] = low[root] = counter
        counter += 1
        stack.append(root)
        on_stack.add(root)
        while work:
            node, succ = work[-1]
            for nxt in succ:
                if nxt not in index:
                    index[nxt] = low[nxt] = counter
                    counter += 1
                    stack.append(nxt)
                    on_stack.add(nxt)
                    work.append((nxt, iter(sorted(graph[nxt]))))
                    break
                if nxt in on_stack:
                    low[node] = min(low[node], index[nxt])
            else:
                work.pop()
                if work:
                    parent = work[-1][0]
                    low[parent] = min(low[parent], low[node])
                if low[node] == index[node]:
                    comp = []
                    while True:
                        top = stack.pop()
                        on_stack.discard(top)
                        comp.append(top)
                        if top == node:
                            break
                    if len(comp) > 1:
                        found.append(sorted(comp))
    return sorted(found)


def a_cycle(graph: dict[str, set[str]], component: list[str]) -> list[str]:
    """One concrete circle through ``component``'s first module: ``[a, b, ..., a]``."""
    members = set(component)
    start = component[0]
    # Breadth-first from start's successors back to start, inside the component.
    prev: dict[str, str] = {}
    frontier = [start]
    while frontier:
        nxt_frontier = []
        for node in frontier:
            for nxt in sorted(graph[node] & members):
                if nxt == start:
                    path = [node]
                    while path[-1] != start:
                        path.append(prev[path[-1]])
                    return [start, *reversed(path[:-1]), start]
                if nxt not in prev:
                    prev[nxt] = node
                    nxt_frontier.append(nxt)
        frontier = nxt_frontier
    raise AssertionError(f"no cycle through {start} in {component}")  # not reached for an SCC


def test_the_package_has_no_import_circle():
    modules = module_names()
    assert len(modules) > 100, f"found only {len(modules)} modules under {ROOT}"
    graph = import_graph(modules)
    circles = strongly_connected(graph)
    report = "\n".join(
        f"  {len(c)} modules: {' -> '.join(a_cycle(graph, c))}   (all: {', '.join(c)})" for c in circles
    )
    assert not circles, f"{len(circles)} import circle(s) in {PACKAGE}:\n{report}"


# The checker itself, on small made-up packages.


def _package(tmp_path: Path, files: dict[str, str]) -> dict[str, set[str]]:
    root = tmp_path / "pkg"
    for rel, text in files.items():
        p = root / rel
        p.parent.mkdir(parents=True, exist_ok=True)
        p.write_text(text, encoding="utf-8")
    return import_graph(module_names(root, "pkg"))


def test_checker_sees_relative_deferred_and_submodule_imports(tmp_path):
    graph = _package(
        tmp_path,
        {
            "__init__.py": "",
            "a.py": "from . import b\n",  # relative, `from pkg import submodule`
            "b.py": "def f():\n    from pkg.sub.c import x\n",  # deferred, inside a function
            "sub/__init__.py": "",
            "sub/c.py": "from typing import TYPE_CHECKING\nif TYPE_CHECKING:\n    from ..a import y\n",
            "d.py": "import pkg.sub.c as c\nimport os\n",
            "e.py": "from .sub import c, nothing\nfrom .. import outside\n",
            "f.py": "class K:\n    def m(self):\n        import pkg.sub.c\n        from . import e, VALUE\n",
        },
    )
    assert graph["pkg.a"] == {"pkg.b"}
    assert graph["pkg.b"] == {"pkg.sub.c"}
    assert graph["pkg.sub.c"] == {"pkg.a"}
    assert graph["pkg.d"] == {"pkg.sub.c"}
    assert graph["pkg.e"] == {"pkg.sub", "pkg.sub.c"}
    assert graph["pkg.f"] == {"pkg.sub.c", "pkg.e", "pkg"}  # VALUE is a name in pkg/__init__.py
    circles = strongly_connected(graph)
    assert circles == [["pkg.a", "pkg.b", "pkg.sub.c"]]
    assert a_cycle(graph, circles[0]) == ["pkg.a", "pkg.b", "pkg.sub.c", "pkg.a"]


@pytest.mark.parametrize(
    "files, expected",
    [
        ({"__init__.py": "", "a.py": "from pkg import b\n", "b.py": "import os\n"}, []),
        ({"__init__.py": "from .a import x\n", "a.py": "x = 1\n"}, []),  # re-export is no circle
        ({"__init__.py": "", "a.py": "from .b import x\n", "b.py": "from .a import y\n"}, [["pkg.a", "pkg.b"]]),
        # through the package: b takes a name that pkg/__init__.py re-exports from a, which imports b
        ({"__init__.py": "from .a import x\n", "a.py": "from . import b\nx = 1\n", "b.py": "from pkg import x\n"},
         [["pkg", "pkg.a", "pkg.b"]]),
    ],
)
def test_checker_finds_exactly_the_circles(tmp_path, files, expected):
    assert strongly_connected(_package(tmp_path, files)) == expected
