"""Test-wide settings: in CI, hypothesis runs derandomized (the same examples every run), so a
property test fails the same way twice; locally it keeps exploring new examples."""

import os

from hypothesis import settings

settings.register_profile("ci", derandomize=True, deadline=None, print_blob=True)
settings.register_profile("dev", deadline=None)
settings.load_profile("ci" if os.environ.get("CI") else os.environ.get("HYPOTHESIS_PROFILE", "dev"))


# ------------------------------------------------------------------ the documentation site
import subprocess  # noqa: E402
import sys  # noqa: E402
import time  # noqa: E402
from pathlib import Path  # noqa: E402

import pytest  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]


@pytest.fixture(scope="session")
def docs_site():
    """Build the documentation site once per session with ``bash scripts/docs.sh`` (warnings are
    errors there) and return ``build/site``; tests/test_docs.py and the browser test share it."""
    start = time.perf_counter()
    proc = subprocess.run(
        ["bash", "scripts/docs.sh"],
        cwd=ROOT,
        env=dict(os.environ, PY=sys.executable),
        capture_output=True,
        text=True,
        timeout=1800,
    )
    if proc.returncode != 0:
        pytest.fail(f"scripts/docs.sh failed (exit {proc.returncode}):\n{proc.stdout[-4000:]}\n{proc.stderr[-8000:]}")
    print(f"\ndocs site built in {time.perf_counter() - start:.0f} s")
    return ROOT / "build" / "site"
