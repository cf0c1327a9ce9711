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


@pytest.fixture
def older():
    """Reopen an ImportSession as a file saved before undo steps existed does: its undo goes back by
    the curves (each edit's Remap back), not by the copy an undo step keeps."""

    def reopen(session):
        from sfwidgets.importing import ImportSession

        data = session.to_dict()
        for key in ("undo", "anchor_ids", "next_anchor"):
            data.pop(key, None)
        return ImportSession.from_dict(data)

    return reopen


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
# scripts/test.sh runs the suite on two workers with ``--dist loadfile``, refined here: a file's
# tests share their module fixtures and a notebook's cells (nbval) run in order on one kernel, as
# loadfile gives; beyond that, the browser tests that share the session's JupyterLab server run
# on one worker (one server starts), and so do the docs build's two users (test_docs.py and the
# browser's docs test share one build in build/site) and the two runs of scripts/studio.sh.
# (xdist's own ``--dist loadgroup`` does not work under pytest 9: it renames a node id through a
# private attribute that pytest 9 no longer reads.)
_SHARED_GROUPS = {
    "tests/test_docs.py": "docs-site",
    "tests/browser/test_docs_site.py": "docs-site",
    "tests/browser/test_offline_pages.py": "main-job",
    "tests/browser/test_readme_link.py": "main-job",
}


def xdist_group_of(path: str) -> str:
    """The worker group of a test file (a path relative to the repository): a shared group
    above, all other browser tests together, else the file itself."""
    if path in _SHARED_GROUPS:
        return _SHARED_GROUPS[path]
    if path.startswith("tests/browser/"):
        return "jupyterlab"
    return path


def pytest_xdist_make_scheduler(config, log):
    if config.getvalue("dist") != "loadfile":
        return None
    from xdist.scheduler import LoadScopeScheduling

    class FileGroupScheduling(LoadScopeScheduling):
        """Whole groups of files (xdist_group_of) go to one worker, in collection order."""

        def _split_scope(self, nodeid: str) -> str:
            return xdist_group_of(nodeid.split("::", 1)[0])

    return FileGroupScheduling(config, log)
