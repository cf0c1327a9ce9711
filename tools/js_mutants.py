"""Hand-planted bugs in the JS math, each of which the node tests must catch.

    python tools/js_mutants.py          # plants each bug in a scratch copy of js/, runs the node tests

For every bug below: copy js/ and tests/js/ to a scratch folder, apply the one-line change,
run tests/js/tug_math.test.mjs (with the Python-computed parity cases of tests/test_tug_js.py),
tests/js/codec.test.mjs and tests/js/intrinsic_map.test.mjs (cases of
tests/test_intrinsic_map_js.py), and report whether a test failed ("caught"). Exit status 1
when a bug is not caught or a change no longer applies (the source moved on: update the list).
"""

from __future__ import annotations

import json
import os
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path[:0] = [str(ROOT), str(ROOT / "tests")]
NODE = shutil.which("node") or "/usr/bin/node"

# (file, text, replacement, what the bug does)
BUGS = [
    (
        "tug_math.js",
        "while (it < maxIter && dist > stopTol)",
        "while (it <= maxIter && dist > stopTol)",
        "one iteration past maxIter",
    ),
    (
        "tug_math.js",
        "while (it < maxIter && dist > stopTol)",
        "while (it < maxIter && dist >= stopTol)",
        "tol 0 exactly at the target: a step is tried and the tug reports blocked",
    ),
    (
        "tug_math.js",
        "        choice = r;\n        break;",
        "        choice = r;",
        "tie-break: the last tied candidate instead of the lowest simplex index",
    ),
    ("tug_math.js", "      if (step[i] <= ZERO) step[i] = 0;\n", "", "step clamp: tiny coordinates are not set to 0"),
    (
        "tug_math.js",
        "const t = Math.min(1.0, tmin);",
        "const t = Math.min(2.0, tmin);",
        "the walk overshoots the least-squares step",
    ),
    (
        "tug_math.js",
        "if (dist - choice.obj <= IMPROVE_RTOL * scale)",
        "if (dist - choice.obj <= 0)",
        "blocked only when nothing improves at all (no relative tolerance)",
    ),
    ("tug_math.js", "if (l2 > PINV_RCOND * l1)", "if (l2 > 0)", "no eigenvalue cutoff in the 2x2 pseudo-inverse"),
    (
        "tug_math.js",
        "if (!fixed[i] && lam[i] <= ZERO && dlam[i] < 0)",
        "if (!fixed[i] && lam[i] < 0 && dlam[i] < 0)",
        "coordinates at 0 are not fixed when they would go negative (no sliding along a face)",
    ),
    (
        "tug_math.js",
        "if (lam[i] < -tol) ok = false;",
        "if (lam[i] < -1) ok = false;",
        "locate accepts points outside the simplex",
    ),
    (
        "tug_math.js",
        "      y = y + c * basis[b * width + cx + 1];",
        "      y = y + c * basis[b * width + cx];",
        "handle positions: y read from the x column",
    ),
    (
        "tug_math.js",
        "  const scale = Math.max(xmax - xmin, ymax - ymin) || 1.0;",
        "  const scale = xmax - xmin || 1.0;",
        "the tolerance scale ignores the y extent",
    ),
    (
        "codec.js",
        "if (len !== n * T.BYTES_PER_ELEMENT)",
        "if (len < n * T.BYTES_PER_ELEMENT)",
        "a buffer longer than the shape is accepted",
    ),
    (
        "codec.js",
        "const data = off % T.BYTES_PER_ELEMENT === 0 ?",
        "const data = true ?",
        "an odd byte offset is not copied (RangeError)",
    ),
    (
        "codec.js",
        "buf < 0 || buf >= buffers.length",
        "buf < 0 || buf > buffers.length",
        "a buffer index one past the end is accepted",
    ),
    (
        "codec.js",
        "typed.byteOffset === 0 && typed.byteLength === typed.buffer.byteLength ? typed : new T(typed)",
        "typed.byteOffset === 0 ? typed : new T(typed)",
        "encode sends a view's whole underlying buffer",
    ),
    (
        "intrinsic_map.js",
        "const mux = -(d * gx - b * gy) / det;",
        "const mux = (d * gx - b * gy) / det;",
        "closing correction of a closed curve with the wrong sign",
    ),
    (
        "intrinsic_map.js",
        "const muq = flat ? 0 : -(A * gq - B * gp) / det;",
        "const muq = flat ? 0 : (A * gq - B * gp) / det;",
        "thin closed curves: the across-the-line closing with the wrong sign",
    ),
    ("intrinsic_map.js", "  if (closed) closeCurve(L, c, s, m);\n", "", "closed curves are not closed again"),
    (
        "intrinsic_map.js",
        "phi = i === 0 ? q[2] : phi + q[2 + i];",
        "phi = i === 0 ? q[2] : q[2 + i];",
        "edge directions are the turns, not their cumulative sum",
    ),
    (
        "intrinsic_map.js",
        "for (let j = 0; j < k; j++) q[j] = q[j] + wb * Pc[row + j];",
        "for (let j = 1; j < k; j++) q[j] = q[j] + wb * Pc[row + j];",
        "handle positions: a vertex's start x is not blended",
    ),
]

# Changes that cannot alter a result (not run; kept so that nobody plants them again as a test gap)
EQUIVALENT = [
    (
        "tug_math.js: `if (choice.dlam[i] < 0 && choice.ti[i] <= choice.t) step[i] = 0;` removed",
        "lam + (lam / -dlam) * dlam is within 2.2e-16 * lam of 0, so the next line (<= ZERO -> 0) zeroes it anyway",
    ),
    (
        "tug_math.js: `nf >= 2` -> `nf >= 1` in direction()",
        "with one free coordinate its centred column is Hx - Hx = 0 exactly, so its dlam is 0 either way",
    ),
]


def cases_file(folder: Path) -> Path:
    import test_tug_js

    path = folder / "tug_cases.json"
    path.write_text(json.dumps(test_tug_js._cases()))
    return path


def intrinsic_cases_file(folder: Path) -> Path:
    import test_intrinsic_map_js

    path = folder / "intrinsic_cases.json"
    path.write_text(json.dumps(test_intrinsic_map_js._cases()))
    return path


def run_node(folder: Path, cases: Path) -> bool:
    """True when every node test passes in `folder`."""
    ok = True
    intrinsic = folder / "intrinsic_cases.json"
    for name in ("tug_math.test.mjs", "codec.test.mjs", "intrinsic_map.test.mjs"):
        proc = subprocess.run(
            [NODE, "--test", str(folder / "tests" / "js" / name)],
            capture_output=True,
            text=True,
            env={**os.environ, "TUG_CASES": str(cases), "INTRINSIC_CASES": str(intrinsic)},
            timeout=300,
        )
        ok = ok and proc.returncode == 0
    return ok


def main() -> int:
    bad = 0
    with tempfile.TemporaryDirectory() as tmp:
        tmp = Path(tmp)
        cases = cases_file(tmp)
        intrinsic_cases_file(tmp)
        shutil.copytree(ROOT / "tests" / "js", tmp / "tests" / "js")
        shutil.copytree(ROOT / "js", tmp / "js")
        if not run_node(tmp, cases):
            print("the node tests fail without any planted bug")
            return 1
        for n, (file, old, new, what) in enumerate(BUGS, 1):
            src = (ROOT / "js" / file).read_text()
            if src.count(old) != 1:
                print(f"{n:2d}. {file}: {what}: NOT APPLIED (the text is not in the source once)")
                bad += 1
                continue
            (tmp / "js" / file).write_text(src.replace(old, new))
            caught = not run_node(tmp, cases)
            (tmp / "js" / file).write_text(src)
            bad += not caught
            print(f"{n:2d}. {file}: {what}: {'caught' if caught else 'NOT CAUGHT'}")
    print(f"{len(BUGS) - bad} of {len(BUGS)} planted JS bugs caught")
    for what, why in EQUIVALENT:
        print(f"equivalent, not planted: {what}: {why}")
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
