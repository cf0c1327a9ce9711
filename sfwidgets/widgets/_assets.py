"""Find the widgets' JS/CSS and join each widget's ES modules into one module text.

The JS lives in ``js/`` of the repository; the wheel carries it as ``sfwidgets/static/``
(pyproject force-includes it). anywidget loads a widget's ``_esm`` from one blob URL, where
relative imports cannot resolve, so :func:`esm` inlines the modules an entry imports: each
dependency becomes a function scope returning its exports, and every
``import { a, b as c } from "./dep.js";`` line becomes a destructuring of that object. Only
this plain form of import/export is supported (the project's own modules are written so); any
other import is an error, which also keeps CDN imports out.
"""

from __future__ import annotations

import re
from functools import lru_cache
from pathlib import Path

__all__ = ["static_dir", "asset_path", "esm", "css"]

_IMPORT = re.compile(r"^\s*import\s*\{([^}]*)\}\s*from\s*[\"'](\./[\w.-]+\.js)[\"']\s*;?[ \t]*$", re.M)
_ANY_IMPORT = re.compile(r"^\s*import[\s{*\"']", re.M)
_DYNAMIC_IMPORT = re.compile(r"\bimport\s*\(")
_EXPORT = re.compile(r"^export\s+(?:async\s+)?(function\*?|const|let|class)\s+([A-Za-z_$][\w$]*)", re.M)
_EXPORT_DEFAULT = re.compile(r"^export\s+default\b", re.M)


def static_dir() -> Path:
    """The folder holding the JS: ``sfwidgets/static`` in a wheel, ``<repo>/js`` in a checkout."""
    here = Path(__file__).resolve().parent.parent
    for candidate in (here / "static", here.parent / "js"):
        if (candidate / "codec.js").is_file():
            return candidate
    raise FileNotFoundError(
        f"sfwidgets' JS files were not found in {here / 'static'} (wheel) or {here.parent / 'js'} "
        "(checkout); reinstall sfwidgets")


def asset_path(name: str) -> Path:
    p = static_dir() / name
    if not p.is_file():
        raise FileNotFoundError(f"sfwidgets asset {name!r} is missing from {p.parent}")
    return p


def _imports(name: str, text: str) -> list[tuple[str, list[tuple[str, str]]]]:
    found = []
    for m in _IMPORT.finditer(text):
        names = []
        for part in m.group(1).split(","):
            part = part.strip()
            if not part:
                continue
            bits = part.split()
            if len(bits) == 1:
                names.append((bits[0], bits[0]))
            elif len(bits) == 3 and bits[1] == "as":
                names.append((bits[0], bits[2]))
            else:
                raise ValueError(f"{name}: cannot read the import item {part!r}")
        found.append((m.group(2)[2:], names))
    plain = _IMPORT.sub("", text)
    stray = _ANY_IMPORT.search(plain) or _DYNAMIC_IMPORT.search(plain)
    if stray:
        line = plain[stray.start():].splitlines()[0]
        raise ValueError(f"{name}: only `import {{ ... }} from \"./file.js\";` is allowed, found {line.strip()!r}")
    return found


def _scope_name(name: str) -> str:
    return "__sfw_" + re.sub(r"\W", "_", name[:-3])


def _destructure(dep: str, names: list[tuple[str, str]]) -> str:
    items = ", ".join(a if a == b else f"{a}: {b}" for a, b in names)
    return f"const {{ {items} }} = {_scope_name(dep)};"


def _rewrite_imports(text: str) -> str:
    def repl(m):
        names = []
        for part in m.group(1).split(","):
            bits = part.split()
            if bits:
                names.append((bits[0], bits[-1]))
        return _destructure(m.group(2)[2:], names)

    return _IMPORT.sub(repl, text)


def _bundle(entry: str, root: Path) -> str:
    order: list[str] = []
    texts: dict[str, str] = {}

    def visit(name: str, stack: tuple[str, ...]):
        if name in stack:
            raise ValueError(f"JS import cycle: {' -> '.join(stack + (name,))}")
        if name in texts:
            return
        path = root / name
        if not path.is_file():
            raise FileNotFoundError(f"{stack[-1] if stack else 'bundle'} imports {name}, missing from {root}")
        text = path.read_text(encoding="utf-8")
        texts[name] = text
        for dep, _ in _imports(name, text):
            visit(dep, stack + (name,))
        order.append(name)

    visit(entry, ())
    parts = [f"// sfwidgets: {entry} with its modules inlined by sfwidgets/widgets/_assets.py\n"]
    for name in order[:-1]:
        text = texts[name]
        if _EXPORT_DEFAULT.search(text):
            raise ValueError(f"{name}: a module imported by another must not have a default export")
        exports = [m.group(2) for m in _EXPORT.finditer(text)]
        body = _EXPORT.sub(lambda m: m.group(0)[len("export "):].lstrip(), _rewrite_imports(text))
        parts.append(f"// ---- {name}\nconst {_scope_name(name)} = (() => {{\n{body}\n"
                     f"return {{ {', '.join(exports)} }};\n}})();\n")
    parts.append(f"// ---- {entry}\n{_rewrite_imports(texts[entry])}")
    return "\n".join(parts)


@lru_cache(maxsize=None)
def _cached(entry: str, root: str, stamp: tuple) -> str:
    return _bundle(entry, Path(root))


def esm(entry: str) -> str:
    """One ES module text for ``entry`` (e.g. "carousel.js") with its imports inlined."""
    root = static_dir()
    stamp = tuple(sorted((p.name, p.stat().st_mtime_ns) for p in root.glob("*.js")))
    return _cached(entry, str(root), stamp)


def css(name: str = "widgets.css") -> str:
    return asset_path(name).read_text(encoding="utf-8")
