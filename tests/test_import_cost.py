"""Importing the widgets package, or one widget, loads only what that widget needs: every kernel
and test subprocess pays for what an import pulls in. Each case runs in a fresh interpreter."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
HEAVY = ("plotly", "sfwidgets.importing", "sfwidgets.figures.diffusion", "sfwidgets.widgets.complex_view")


def loaded_after(statement: str) -> list[str]:
    """Which of HEAVY a fresh interpreter has imported after running `statement`."""
    code = f"import json, sys\n{statement}\nprint(json.dumps([m for m in {HEAVY!r} if m in sys.modules]))"
    env = dict(os.environ, PYTHONPATH=str(ROOT) + os.pathsep + os.environ.get("PYTHONPATH", ""))
    proc = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=env, timeout=120)
    assert proc.returncode == 0, proc.stderr
    return json.loads(proc.stdout.splitlines()[-1])


@pytest.mark.parametrize(
    "statement, allowed",
    [
        ("from sfwidgets.widgets import TugCanvas", ()),
        ("from sfwidgets.widgets import ComplexView", ("plotly", "sfwidgets.widgets.complex_view")),
    ],
)
def test_a_widget_import_loads_only_what_it_needs(statement, allowed):
    """(TugCanvas covers ``import sfwidgets.widgets`` too: the package itself imports no widget.)"""
    assert sorted(set(loaded_after(statement)) - set(allowed)) == []
