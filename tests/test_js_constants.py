"""The constants Python and the browser JS share are equal: each JS export named here is read by
node from the module itself and compared with its Python twin. A new upper-case export of a
parity module (the JS twin of a Python algorithm) must be listed here too, so that a tolerance
cannot be added or changed on one side only."""

from __future__ import annotations

import importlib
import json
import subprocess
from pathlib import Path

import pytest

from node_tests import NODE, node_missing

ROOT = Path(__file__).resolve().parents[1]

# (JS module in js/, its export, Python module, its attribute)
PAIRS = [
    ("tug_math.js", "ZERO", "sfwidgets.ops.tug_scalar", "ZERO"),
    ("tug_math.js", "PINV_RCOND", "sfwidgets.ops.tug_scalar", "PINV_RCOND"),
    ("tug_math.js", "IMPROVE_RTOL", "sfwidgets.ops.tug_scalar", "IMPROVE_RTOL"),
    ("tug_math.js", "TIE_RTOL", "sfwidgets.ops.tug_scalar", "TIE_RTOL"),
    ("tug_math.js", "TOL_RTOL", "sfwidgets.ops.tugging", "TOL_RTOL"),
    ("product_tug.js", "INSIDE_TOL", "sfwidgets.widgets.tug_canvas", "INSIDE_TOL"),
    ("codec.js", "DTYPES", "sfwidgets.widgets.serialize", "DTYPES"),
    ("svg_render.js", "DEFAULT_STYLE", "sfwidgets.geometry.drawing", "DEFAULT_STYLE"),
    ("svg_render.js", "STYLE_KEYS", "sfwidgets.geometry.svg_write", "STYLE_ATTRS"),
]
# JS modules that mirror a Python algorithm: every upper-case export of theirs must be in PAIRS
PARITY_MODULES = ("tug_math.js", "product_tug.js", "codec.js", "svg_render.js")
JS_ONLY: set[tuple[str, str]] = set()  # (module, name) of a deliberate JS-only constant; none today


def _js_values() -> dict:
    script = (
        "const out = {};\n"
        + "".join(f"out[{m!r}] = await import({(ROOT / 'js' / m).as_uri()!r});\n" for m in PARITY_MODULES)
        + (
            "const plain = {};\nfor (const [m, mod] of Object.entries(out)) plain[m] = Object.fromEntries("
            "Object.entries(mod).filter(([k]) => /^[A-Z][A-Z0-9_]*$/.test(k)));\n"
            "console.log(JSON.stringify(plain));\n"
        )
    )
    proc = subprocess.run([NODE, "--input-type=module", "-e", script], capture_output=True, text=True, timeout=60)
    assert proc.returncode == 0, proc.stderr
    return json.loads(proc.stdout)


@pytest.mark.skipif(node_missing(), reason="node is not installed (bootstrap installs it)")
def test_shared_constants_are_equal():
    js = _js_values()
    for module, name, py_module, attr in PAIRS:
        assert name in js[module], f"js/{module} does not export {name}"
        py = getattr(importlib.import_module(py_module), attr)
        value = js[module][name]
        if isinstance(py, tuple):
            py = list(py)
        assert value == py, f"js/{module} {name} = {value!r} but {py_module}.{attr} = {py!r}"


@pytest.mark.skipif(node_missing(), reason="node is not installed (bootstrap installs it)")
def test_every_parity_constant_has_a_python_twin():
    js = _js_values()
    listed = {(m, n) for m, n, _, _ in PAIRS} | JS_ONLY
    for module in PARITY_MODULES:
        for name in js[module]:
            assert (module, name) in listed, (
                f"js/{module} exports {name}: name its Python twin in tests/test_js_constants.py PAIRS"
            )
