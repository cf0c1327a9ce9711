"""Find the widgets' JS/CSS: the ES module bundles esbuild builds from ``js/``.

anywidget loads a widget's ``_esm`` from one blob URL, where relative imports cannot resolve,
so every front end is bundled into one module by esbuild (``scripts/build_js.mjs``, run by
``npm run build`` and by scripts/bootstrap.sh) into ``sfwidgets/static/``; the wheel ships that
folder. In a checkout (``js/`` beside the package) the bundle's ``build.json`` must record the
sha256 of every file now in ``js/``: a missing or stale bundle is rebuilt when esbuild is
installed (``npm ci``), and is otherwise an error that says how to build it.
"""

from __future__ import annotations

import contextlib
import hashlib
import json
import shutil
import subprocess
from pathlib import Path

try:
    import fcntl
except ImportError:  # pragma: no cover - not POSIX: concurrent rebuilds are not serialised
    fcntl = None  # type: ignore[assignment]

__all__ = ["static_dir", "asset_path", "esm", "css", "build_stale"]

PACKAGE = Path(__file__).resolve().parent.parent
STATIC = PACKAGE / "static"
REPO = PACKAGE.parent
SOURCES = REPO / "js"
BUILD_SCRIPT = REPO / "scripts" / "build_js.mjs"


def _in_checkout() -> bool:
    return (SOURCES / "codec.js").is_file() and BUILD_SCRIPT.is_file()


def build_stale(static: Path = STATIC, sources: Path = SOURCES) -> str | None:
    """Why the bundle in ``static`` does not match the files in ``sources`` (None: it matches)."""
    manifest = static / "build.json"
    if not manifest.is_file():
        return f"{manifest} is missing"
    recorded = json.loads(manifest.read_text(encoding="utf-8")).get("sources", {})
    now = {p.name: hashlib.sha256(p.read_bytes()).hexdigest() for p in sources.iterdir() if p.suffix in (".js", ".css")}
    changed = sorted(set(recorded) ^ set(now) | {k for k in now if recorded.get(k) != now[k]})
    return f"js/ changed since the last build: {', '.join(changed)}" if changed else None


def _build() -> None:
    node = shutil.which("node")
    if node is None or not (REPO / "node_modules" / "esbuild").is_dir():
        raise FileNotFoundError(
            f"sfwidgets' JS bundle is not built: {build_stale()}. Build it with `npm ci && npm run build` "
            f"in {REPO} (scripts/bootstrap.sh does both)"
        )
    proc = subprocess.run([node, str(BUILD_SCRIPT)], cwd=REPO, capture_output=True, text=True, timeout=300)
    if proc.returncode != 0:
        raise RuntimeError(f"building sfwidgets' JS (node scripts/build_js.mjs) failed:\n{proc.stderr[-4000:]}")


@contextlib.contextmanager
def _build_lock():
    """One process at a time checks and rebuilds (kernels of one checkout start together)."""
    if fcntl is None:
        yield
        return
    with open(PACKAGE / ".static.lock", "a") as f:
        fcntl.flock(f, fcntl.LOCK_EX)
        try:
            yield
        finally:
            fcntl.flock(f, fcntl.LOCK_UN)


def static_dir() -> Path:
    """The folder holding the built JS: ``sfwidgets/static``, rebuilt first in a checkout whose ``js/`` changed."""
    if _in_checkout():
        with _build_lock():
            if build_stale() is not None:
                _build()
        return STATIC
    if (STATIC / "build.json").is_file():
        return STATIC
    raise FileNotFoundError(f"sfwidgets' JS bundle was not found in {STATIC}; reinstall sfwidgets")


def asset_path(name: str) -> Path:
    p = static_dir() / name
    if not p.is_file():
        raise FileNotFoundError(f"sfwidgets asset {name!r} is missing from {p.parent} (not a js/ entry module?)")
    return p


def esm(entry: str) -> str:
    """The ES module text of front end ``entry`` (e.g. "carousel.js"), its imports inlined by esbuild."""
    return asset_path(entry).read_text(encoding="utf-8")


def css(name: str = "widgets.css") -> str:
    return asset_path(name).read_text(encoding="utf-8")
