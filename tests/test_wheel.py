"""The wheel carries the widgets' JS (js/ -> sfwidgets/static/) and the installed package finds it."""

from __future__ import annotations

import subprocess
import sys
import zipfile
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
JS = sorted(p.name for p in (ROOT / "js").glob("*.js"))


@pytest.fixture(scope="module")
def wheel(tmp_path_factory) -> Path:
    out = tmp_path_factory.mktemp("wheel")
    # hatchling is in the venv, so no isolated build environment (and no download) is needed
    subprocess.run([sys.executable, "-m", "pip", "wheel", "--no-deps", "--no-build-isolation", "-q",
                    "-w", str(out), str(ROOT)], check=True, capture_output=True, text=True)
    wheels = list(out.glob("sfwidgets-*.whl"))
    assert len(wheels) == 1, wheels
    return wheels[0]


def test_wheel_contains_the_js(wheel):
    names = set(zipfile.ZipFile(wheel).namelist())
    assert {"codec.js", "svg_render.js", "carousel.js", "tug_canvas.js", "tug_math.js"} <= set(JS)
    for name in JS + ["widgets.css"]:
        assert f"sfwidgets/static/{name}" in names, f"{name} missing from {wheel.name}"
    # the package's Python files are there too, and the JS is not shipped twice
    assert "sfwidgets/widgets/tug_canvas.py" in names
    assert not any(n.startswith("js/") for n in names)


def test_installed_wheel_bundles_its_own_static_js(wheel, tmp_path):
    target = tmp_path / "site"
    subprocess.run([sys.executable, "-m", "pip", "install", "--no-deps", "-q", "--target", str(target),
                    str(wheel)], check=True, capture_output=True, text=True)
    code = (
        "import sys; sys.path.insert(0, sys.argv[1])\n"
        "from sfwidgets.widgets import _assets\n"
        "d = _assets.static_dir(); print(d)\n"
        "text = _assets.esm('tug_canvas.js'); assert 'createTugState' in text and 'export default' in text\n"
        "print(len(text))\n"
    )
    r = subprocess.run([sys.executable, "-c", code, str(target)], capture_output=True, text=True, check=True)
    found = Path(r.stdout.splitlines()[0])
    assert found == target / "sfwidgets" / "static"
    assert int(r.stdout.splitlines()[1]) > 1000
