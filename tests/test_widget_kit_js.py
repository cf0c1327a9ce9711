"""The widgets' shared front-end modules under node: js/kit.js (listeners, sends, disposal),
js/coords.js (number text, screen <-> drawing) and js/curves.js (curve geometry)."""

import os
import shutil
import subprocess
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
NODE = shutil.which("node") or "/usr/bin/node"


@pytest.mark.skipif(
    not os.path.exists(NODE) and not os.environ.get("CI"), reason="node is not installed (CI installs it)"
)
@pytest.mark.parametrize("name", ["kit", "coords", "curves"])
def test_shared_js_module_under_node(name):
    proc = subprocess.run(
        [NODE, "--test", str(ROOT / "tests" / "js" / f"{name}.test.mjs")], capture_output=True, text=True, timeout=120
    )
    assert proc.returncode == 0, proc.stdout[-4000:] + proc.stderr[-2000:]
    assert "# fail 0" in proc.stdout and "# pass 0" not in proc.stdout, proc.stdout[-2000:]
