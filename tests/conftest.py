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


# ------------------------------------------------------------------ parallel runs (pytest-xdist)
# scripts/test.sh runs the suite on two workers with ``--dist loadgroup``. Every test gets a
# group, so a group runs whole on one worker: a file's tests share their module fixtures and a
# notebook's cells (nbval) run in order on one kernel. The browser tests that share the session's
# JupyterLab server are one group, so one server starts; the docs build (shared by test_docs.py
# and the browser's docs test) and the two runs of scripts/studio.sh, which write into build/,
# each keep to one worker.
_SHARED_GROUPS = {
    "tests/test_docs.py": "docs-site",
    "tests/browser/test_docs_site.py": "docs-site",
    "tests/browser/test_offline_pages.py": "main-job",
    "tests/browser/test_readme_link.py": "main-job",
}


def xdist_group_of(path: Path) -> str:
    """The xdist group of the tests in ``path``: a shared group above, all other browser tests
    together (one JupyterLab server), else the file itself."""
    try:
        rel = path.resolve().relative_to(ROOT).as_posix()
    except ValueError:
        return str(path)
    if rel in _SHARED_GROUPS:
        return _SHARED_GROUPS[rel]
    if rel.startswith("tests/browser/"):
        return "jupyterlab"
    return rel


@pytest.hookimpl(tryfirst=True)
def pytest_collection_modifyitems(items):
    for item in items:
        item.add_marker(pytest.mark.xdist_group(xdist_group_of(Path(str(item.fspath)))))
