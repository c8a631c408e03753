"""The project's import graph, read from the source (imports inside functions included)."""

import ast
from pathlib import Path

from tangent_unit._layout import SUBPACKAGES

__all__ = ["ROOT", "PACKAGES", "module_files", "import_graph", "circles"]

ROOT = Path(__file__).resolve().parents[2]
#: The installed package and the design card's folders it installs as its subpackages.
PACKAGES = {"tangent_unit": ROOT / "tangent_unit",
            **{f"tangent_unit.{name}": ROOT / name for name in SUBPACKAGES}}


def module_files():
    """``{module name: path}`` of every module of the installed package."""
    out = {}
    for package, folder in PACKAGES.items():
        for path in sorted(folder.rglob("*.py")):
            parts = path.relative_to(folder).with_suffix("").parts
            if "assets" in parts:
                continue
            if parts[-1] == "__init__":
                parts = parts[:-1]
            out[".".join((package, *parts))] = path
    return out


def _targets(node, module, is_package, known):
    """The project modules an import statement names."""
    if isinstance(node, ast.Import):
        names = [alias.name for alias in node.names]
    else:
        if node.level:
            base = module.split(".")
            base = base[:len(base) - node.level + (1 if is_package else 0)]
            prefix = ".".join(base + ([node.module] if node.module else []))
        else:
            prefix = node.module
        # ``from p import x``: the submodule p.x where there is one, else p (an attribute).
        names = [f"{prefix}.{alias.name}" if f"{prefix}.{alias.name}" in known else prefix
                 for alias in node.names]
    found = set()
    for name in names:
        # The longest known module the name starts with (``from x import f``: x).
        while name and name not in known:
            name = name.rpartition(".")[0]
        if name:
            found.add(name)
    return found


def import_graph():
    """``{module: set of project modules it imports}``, every import in the file counted,
    module level or inside a function. A package's ``__init__`` is not counted as imported
    by a module that imports one of its submodules (that is Python's doing, not an arrow)."""
    files = module_files()
    graph = {}
    for module, path in files.items():
        tree = ast.parse(path.read_text(encoding="utf-8"), filename=str(path))
        is_package = path.name == "__init__.py"
        edges = set()
        for node in ast.walk(tree):
            if isinstance(node, (ast.Import, ast.ImportFrom)):
                edges |= _targets(node, module, is_package, files)
        edges.discard(module)
        graph[module] = edges
    return graph


def circles(graph):
    """The strongly connected components of more than one module (Tarjan), sorted."""
    index, low, stack, on, out = {}, {}, [], set(), []
    counter = [0]

    def visit(v):
        index[v] = low[v] = counter[0]
        counter[0] += 1
        stack.append(v)
        on.add(v)
        for w in sorted(graph.get(v, ())):
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            part = []
            while True:
                w = stack.pop()
                on.discard(w)
                part.append(w)
                if w == v:
                    break
            if len(part) > 1:
                out.append(sorted(part))

    for v in sorted(graph):
        if v not in index:
            visit(v)
    return sorted(out)
