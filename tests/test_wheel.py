"""The wheel carries the widgets' JS as esbuild bundles (sfwidgets/static/), equal byte for byte to
a fresh build of js/, and the installed package finds them."""

from __future__ import annotations

import json
import shutil
import subprocess
import sys
import zipfile
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
FRONT_ENDS = {"carousel.js", "tug_canvas.js", "correspondence.js", "importer.js", "standalone.js"}
NODE = shutil.which("node") or "/usr/bin/node"
HAVE_ESBUILD = (ROOT / "node_modules" / "esbuild").is_dir()


@pytest.fixture(scope="module")
def wheel(tmp_path_factory) -> Path:
    out = tmp_path_factory.mktemp("wheel")
    # hatchling is in the venv, so no isolated build environment (and no download) is needed
    subprocess.run(
        [sys.executable, "-m", "pip", "wheel", "--no-deps", "--no-build-isolation", "-q", "-w", str(out), str(ROOT)],
        check=True,
        capture_output=True,
        text=True,
    )
    wheels = list(out.glob("sfwidgets-*.whl"))
    assert len(wheels) == 1, wheels
    return wheels[0]


def _static(wheel: Path) -> dict[str, bytes]:
    with zipfile.ZipFile(wheel) as z:
        return {
            n.removeprefix("sfwidgets/static/"): z.read(n) for n in z.namelist() if n.startswith("sfwidgets/static/")
        }


def test_wheel_contains_the_bundles(wheel):
    names = set(zipfile.ZipFile(wheel).namelist())
    static = _static(wheel)
    assert FRONT_ENDS | {"widgets.css", "build.json"} <= set(static), sorted(static)
    assert json.loads(static["build.json"])["entries"] == sorted(FRONT_ENDS)
    # the bundles inline their modules: the sources are not shipped, nor js/ itself
    assert "codec.js" not in static and "tug_math.js" not in static
    assert "sfwidgets/widgets/tug_canvas.py" in names
    assert not any(n.startswith("js/") for n in names)
    for entry in FRONT_ENDS:
        assert b"\nimport " not in static[entry], entry


@pytest.mark.skipif(not HAVE_ESBUILD, reason="esbuild is not installed (npm ci; scripts/bootstrap.sh runs it)")
def test_wheel_js_equals_a_fresh_esbuild_build(wheel, tmp_path):
    out = tmp_path / "fresh"
    subprocess.run(
        [NODE, str(ROOT / "scripts" / "build_js.mjs"), "--out", str(out)],
        check=True,
        capture_output=True,
        text=True,
        timeout=300,
    )
    fresh = {p.name: p.read_bytes() for p in out.iterdir()}
    shipped = _static(wheel)
    assert sorted(shipped) == sorted(fresh)
    for name, data in fresh.items():
        assert shipped[name] == data, f"{name} in the wheel differs from a fresh build of js/"


def test_installed_wheel_bundles_its_own_static_js(wheel, tmp_path):
    target = tmp_path / "site"
    subprocess.run(
        [sys.executable, "-m", "pip", "install", "--no-deps", "-q", "--target", str(target), str(wheel)],
        check=True,
        capture_output=True,
        text=True,
    )
    code = (
        "import sys; sys.path.insert(0, sys.argv[1])\n"
        "from sfwidgets.widgets import _assets\n"
        "d = _assets.static_dir(); print(d)\n"
        "text = _assets.esm('tug_canvas.js'); assert 'createTugState' in text and 'as default' in text\n"
        "print(len(text))\n"
    )
    r = subprocess.run(
        [sys.executable, "-c", code, str(target)], capture_output=True, text=True, check=True, cwd=tmp_path
    )
    found = Path(r.stdout.splitlines()[0])
    assert found == target / "sfwidgets" / "static"
    assert int(r.stdout.splitlines()[1]) > 1000
