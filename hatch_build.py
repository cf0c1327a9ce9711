"""Hatch build hook: the wheel ships the esbuild bundles of js/ (sfwidgets/static), built fresh.

With esbuild installed (``npm ci``) the hook runs ``node scripts/build_js.mjs`` first; without it
(e.g. building from an sdist, which carries the bundles) the bundles already there must match the
js/ sources (sfwidgets/widgets/_assets.py's check), or the build stops and says how to fix it.
"""

from __future__ import annotations

import importlib.util
import shutil
import subprocess
from pathlib import Path

from hatchling.builders.hooks.plugin.interface import BuildHookInterface


def _assets_module(root: Path):
    spec = importlib.util.spec_from_file_location("_sfw_assets", root / "sfwidgets" / "widgets" / "_assets.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


class CustomBuildHook(BuildHookInterface):
    def initialize(self, version, build_data):
        if version == "editable":  # a checkout: sfwidgets/widgets/_assets.py builds what is stale on import
            return
        root = Path(self.root)
        node = shutil.which("node")
        if node and (root / "node_modules" / "esbuild").is_dir() and (root / "js").is_dir():
            subprocess.run([node, str(root / "scripts" / "build_js.mjs")], cwd=root, check=True)
        assets = _assets_module(root)
        static = root / "sfwidgets" / "static"
        why = (
            assets.build_stale(static, root / "js")
            if (root / "js").is_dir()
            else (None if (static / "build.json").is_file() else f"{static / 'build.json'} is missing")
        )
        if why:
            raise RuntimeError(f"the wheel needs the JS bundle built from js/ ({why}): run `npm ci && npm run build`")
