"""js/carousel.js's progress text, run under node (no browser needed)."""

import os
import shutil
import subprocess
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
NODE = shutil.which("node") or "/usr/bin/node"


@pytest.mark.skipif(not os.path.exists(NODE) and not os.environ.get("CI"), reason="node is not installed (CI installs it)")
def test_carousel_progress_text_under_node():
    proc = subprocess.run([NODE, "--test", str(ROOT / "tests" / "js" / "carousel_progress.test.mjs")],
                          capture_output=True, text=True, timeout=120)
    assert proc.returncode == 0, proc.stdout + proc.stderr
