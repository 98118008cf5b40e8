"""The package's structure: an import graph without cycles, and nothing cited outside the
repository."""

import ast
import graphlib
import re
from pathlib import Path

import slipgait

PACKAGE = Path(slipgait.__file__).parent


def _module_name(path: Path) -> str:
    parts = path.relative_to(PACKAGE.parent).with_suffix("").parts
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


def _imports(path: Path) -> set[str]:
    """The slipgait modules ``path`` imports, at module level or inside functions."""
    name = _module_name(path)
    package = name if path.name == "__init__.py" else name.rpartition(".")[0]
    found = set()
    for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
        if isinstance(node, ast.ImportFrom):
            if node.level:
                base = package.rsplit(".", node.level - 1)[0] if node.level > 1 else package
                target = f"{base}.{node.module}" if node.module else base
            else:
                target = node.module or ""
            candidates = [target] + [f"{target}.{alias.name}" for alias in node.names]
        elif isinstance(node, ast.Import):
            candidates = [alias.name for alias in node.names]
        else:
            continue
        found |= {c for c in candidates if c.startswith("slipgait") and _exists(c)}
    found.discard(name)
    return found


def _exists(module: str) -> bool:
    relative = Path(*module.split("."))
    return ((PACKAGE.parent / relative).with_suffix(".py").exists()
            or (PACKAGE.parent / relative / "__init__.py").exists())


def import_graph() -> dict[str, set[str]]:
    """Module → the package's modules it imports (a package's ``__init__`` excluded as a
    target: importing ``slipgait.x`` runs it, but it imports nothing back here)."""
    graph = {}
    for path in PACKAGE.rglob("*.py"):
        graph[_module_name(path)] = {m for m in _imports(path) if m != "slipgait"}
    return graph


def test_the_import_graph_has_no_cycle():
    """Every import, module-level or inside a function: a cycle means two modules each need
    the other, and one of them is in the wrong layer."""
    graph = import_graph()
    assert "slipgait.study" in graph and "slipgait.study" in graph["slipgait.claims"]
    graphlib.TopologicalSorter(graph).static_order()  # raises CycleError on a cycle


def test_the_study_layer_sits_below_report_claims_and_calibration():
    graph = import_graph()
    for low, high in (("slipgait.study", "slipgait.report"), ("slipgait.study", "slipgait.claims"),
                      ("slipgait.study", "slipgait.calibration"),
                      ("slipgait.calibration", "slipgait.report")):
        assert high not in _reachable(graph, low), f"{low} reaches up to {high}"


def _reachable(graph, start):
    seen, todo = set(), [start]
    while todo:
        for target in graph.get(todo.pop(), ()):
            if target not in seen:
                seen.add(target)
                todo.append(target)
    return seen


def test_nothing_cites_a_file_outside_the_repository():
    """What a maintainer needs lives in docs/; the design document the project started from
    is not in the repository."""
    root, cited = PACKAGE.parent.parent, "DESIGN" + ".md"
    for path in [*PACKAGE.rglob("*.py"), *(root / "tests").rglob("*.py"),
                 *(root / "docs").rglob("*.md")]:
        assert cited not in path.read_text(encoding="utf-8"), path


def test_every_documented_parameter_has_its_own_entry():
    """A grouped numpydoc entry (``a, b : float``) gives both names the first one's default on
    the API pages; each name gets its own entry, so the pages show each default."""
    grouped = re.compile(r"^\s+[a-z_0-9]+(?:, [a-z_0-9]+)+ : ", re.M)
    found = []
    for path in sorted(PACKAGE.rglob("*.py")):
        for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
            if isinstance(node, (ast.FunctionDef, ast.ClassDef, ast.Module)):
                doc = ast.get_docstring(node, clean=False) or ""
                found += [f"{path.name}: {m.group().strip()}" for m in grouped.finditer(doc)]
    assert not found, found
