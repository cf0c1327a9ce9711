"""Imports point down the layers, never up, and no module reaches into another's private names.

The layers, bottom up (CONTRIBUTING.md explains each): a module may import from its own layer
and the layers below it, at module level or inside a function alike. The package's
``__init__`` (the public facade, whose names load on first use) stands above them all.
Read from the source with ``ast``, so the test needs no import of the package.
"""

from __future__ import annotations

import ast
from functools import cache
from pathlib import Path

import networkx as nx
import pytest

PACKAGE = Path(__file__).resolve().parents[1] / "sfwidgets"

# bottom up: (layer, module prefixes)
LAYERS = [
    ("base", ("sfwidgets.checks", "sfwidgets.fileio", "sfwidgets.scores", "sfwidgets.lazy")),
    ("geometry", ("sfwidgets.geometry", "sfwidgets.fonts", "sfwidgets.examples")),
    ("complex", ("sfwidgets.complex",)),
    ("authoring", ("sfwidgets.authoring",)),
    ("ops", ("sfwidgets.ops", "sfwidgets.persistence", "sfwidgets.journal")),
    ("family", ("sfwidgets.family", "sfwidgets.family_base", "sfwidgets.importing", "sfwidgets.figures")),
    ("composite", ("sfwidgets.composite",)),
    ("widgets", ("sfwidgets.widgets",)),
]
FACADE = "sfwidgets"

# Known exceptions, each with its reason; delete an entry once its import is gone (the tests below
# fail on an entry that no longer matches anything).
UPWARD_ALLOWED: set[tuple[str, str]] = set()
PRIVATE_ALLOWED: set[tuple[str, str]] = set()
CYCLES_ALLOWED: set[frozenset[str]] = set()


def _module_name(path: Path) -> str:
    parts = list(path.relative_to(PACKAGE.parent).with_suffix("").parts)
    if parts[-1] == "__init__":
        parts.pop()
    return ".".join(parts)


def _is_type_checking(node: ast.If) -> bool:
    t = node.test
    return (isinstance(t, ast.Name) and t.id == "TYPE_CHECKING") or (
        isinstance(t, ast.Attribute) and t.attr == "TYPE_CHECKING"
    )


def _imports(path: Path, text: str | None = None):
    """(target module, imported name or None, line, at module level) of every sfwidgets import in `path`."""
    module = _module_name(path)
    package = module if path.name == "__init__.py" else module.rpartition(".")[0]
    tree = ast.parse(path.read_text(encoding="utf-8") if text is None else text, str(path))
    skip = {
        id(n)
        for node in ast.walk(tree)
        if isinstance(node, ast.If) and _is_type_checking(node)
        for child in node.body
        for n in ast.walk(child)
    }
    top_level = {id(n) for n in tree.body} | {
        id(n) for node in tree.body if isinstance(node, (ast.If, ast.Try)) for n in ast.walk(node)
    } - skip
    for node in ast.walk(tree):
        if id(node) in skip:
            continue
        if isinstance(node, ast.ImportFrom):
            if node.level:
                base = package.split(".")[: len(package.split(".")) - (node.level - 1)]
                target = ".".join(base + ([node.module] if node.module else []))
            else:
                target = node.module or ""
            if not target.startswith(FACADE):
                continue
            for alias in node.names:
                sub = f"{target}.{alias.name}"
                # `from . import x` names a module when x is one
                if (PACKAGE.parent / Path(*sub.split("."))).with_suffix(".py").is_file() or (
                    PACKAGE.parent / Path(*sub.split("."))
                ).is_dir():
                    yield sub, None, node.lineno, id(node) in top_level
                else:
                    yield target, alias.name, node.lineno, id(node) in top_level
        elif isinstance(node, ast.Import):
            for alias in node.names:
                if alias.name.startswith(FACADE):
                    yield alias.name, None, node.lineno, id(node) in top_level


def _layer(module: str) -> int | None:
    for rank, (_, prefixes) in enumerate(LAYERS):
        if any(module == p or module.startswith(p + ".") for p in prefixes):
            return rank
    return None


def _sources():
    return sorted(PACKAGE.rglob("*.py"))


@cache
def _package_imports(path: Path) -> tuple:
    return tuple(_imports(path))


def _upward() -> set[tuple[str, str]]:
    found = set()
    for path in _sources():
        module = _module_name(path)
        if module == FACADE:
            continue
        for target, _, _, _ in _package_imports(path):
            if target != FACADE and _layer(target) > _layer(module):
                found.add((module, target))
    return found


def _private() -> set[tuple[str, str]]:
    """(importer, target.name) of names or modules with a leading underscore taken from another
    module; a package's own private modules (``from . import _assets`` in widgets/) are its own."""
    found = set()
    for path in _sources():
        module = _module_name(path)
        package = module if path.name == "__init__.py" else module.rpartition(".")[0]
        for target, name, _, _ in _package_imports(path):
            if name is not None and name.startswith("_") and not name.startswith("__"):
                found.add((module, f"{target}.{name}"))
            leaf_pkg, _, leaf = target.rpartition(".")
            if name is None and leaf.startswith("_") and not leaf.startswith("__") and leaf_pkg != package:
                found.add((module, target))
    return found


def _cycles() -> set[frozenset[str]]:
    """Import cycles between modules, counting imports inside functions too: a function-level
    import hides a cycle from Python's import machinery, not from the design."""
    g = nx.DiGraph()
    for path in _sources():
        module = _module_name(path)
        for target, _, _, _ in _package_imports(path):
            if target != module and not module.startswith(target + ".") and target != FACADE:
                g.add_edge(module, target)
    return {frozenset(c) for c in nx.strongly_connected_components(g) if len(c) > 1}


def test_every_module_has_a_layer():
    missing = [_module_name(p) for p in _sources() if _module_name(p) != FACADE and _layer(_module_name(p)) is None]
    assert not missing, f"place these modules in tests/test_layers.py LAYERS (and CONTRIBUTING.md): {missing}"


def test_imports_point_down_the_layers():
    found = _upward()
    new = sorted(found - UPWARD_ALLOWED)
    names = [n for n, _ in LAYERS]
    assert not new, (
        "imports up the layers ("
        + " -> ".join(names)
        + "): "
        + ", ".join(f"{a} ({names[_layer(a)]}) imports {b} ({names[_layer(b)]})" for a, b in new)
    )
    stale = sorted(UPWARD_ALLOWED - found)
    assert not stale, f"these allowed upward imports are gone: remove them from UPWARD_ALLOWED: {stale}"


def test_no_private_names_across_modules():
    found = _private()
    new = sorted(found - PRIVATE_ALLOWED)
    assert not new, "private names imported from another module (make them public or move the code): " + ", ".join(
        f"{a} imports {b}" for a, b in new
    )
    stale = sorted(PRIVATE_ALLOWED - found)
    assert not stale, f"remove from PRIVATE_ALLOWED: {stale}"


def test_no_import_cycles():
    found = _cycles()
    new = [sorted(c) for c in found - CYCLES_ALLOWED]
    assert not new, f"import cycles: {new}"
    stale = [sorted(c) for c in CYCLES_ALLOWED - found]
    assert not stale, f"remove from CYCLES_ALLOWED: {stale}"


@pytest.mark.parametrize(
    "source, expect",
    [
        ("from ..authoring.subdivision import leaf_index\n", ("sfwidgets.authoring.subdivision", "leaf_index")),
        ("from .. import complex\n", ("sfwidgets.complex", None)),
        ("from .union import _target_points\n", ("sfwidgets.composite.union", "_target_points")),
        ("from . import product\n", ("sfwidgets.composite.product", None)),
    ],
)
def test_the_reader_resolves_relative_imports(source, expect):
    """The checks above see what they claim: relative imports resolve to the right modules."""
    ((target, name, _, top),) = _imports(PACKAGE / "composite" / "probe.py", source)
    assert (target, name) == expect and top


# A module does one job, under about 500 lines (CONTRIBUTING.md). Counted as `wc -l` does, over
# the package and the JS sources (tools/ are scripts, not modules). A file that truly cannot be
# split goes here with its reason; an entry whose file is back under the limit fails the test.
MAX_MODULE_LINES = 500
LONG_MODULES_ALLOWED: dict[str, str] = {}


def _module_lines() -> dict[str, int]:
    root = PACKAGE.parent
    files = [*PACKAGE.rglob("*.py"), *(root / "js").glob("*.js")]
    return {str(f.relative_to(root)): f.read_bytes().count(b"\n") for f in files}


def test_modules_stay_under_the_line_limit():
    lines = _module_lines()
    long = {f: n for f, n in sorted(lines.items()) if n > MAX_MODULE_LINES and f not in LONG_MODULES_ALLOWED}
    assert not long, f"modules over {MAX_MODULE_LINES} lines (split them by job; CONTRIBUTING.md): " + ", ".join(
        f"{f} ({n})" for f, n in long.items()
    )
    stale = sorted(f for f in LONG_MODULES_ALLOWED if lines.get(f, 0) <= MAX_MODULE_LINES)
    assert not stale, f"these files are under the limit now: remove them from LONG_MODULES_ALLOWED: {stale}"
