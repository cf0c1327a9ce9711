"""In-browser latency of the TugCanvas: pointer event -> redrawn SVG, and pointer-up -> Python.

Starts its own JupyterLab (127.0.0.1) and headless Chromium as the browser tests do
(tests/browser/conftest.py), opens a notebook with a family of 2,000-point drawings (the
bundled "hands" resampled to 1,000 points per outline) and a complex of >= 500 simplices, then
drags a point with Playwright's mouse. The widget times itself (js/tug_canvas.js `stats`, kept by js/latency_stats.js):

- event -> SVG: from the oldest pointer event a frame answers to the end of that frame's
  callback, when the tug step has run and the <path> data are set (the paint follows at once);
- event -> next frame: to the start of the following frame (an upper bound on the paint);
- event -> handler: from the event's timestamp to our pointermove handler: the browser's own
  input queueing (Chromium delivers pointer moves aligned to its frames), which no page code
  can shorten;
- handler -> SVG updated / next frame: the same two ends measured from the handler, i.e. the
  part the widget controls;
- tug step: tug_math's tugStep alone;
- pointer-up -> echo: from pointer-up until Python's answer to the final weights update is back
  in the browser (Python held the weights before that: it is an upper bound).

Prints the figures; not a test.  Run:  .venv/bin/python benchmarks/bench_browser.py [--drags 12]
"""

from __future__ import annotations

import argparse
import importlib.util
import statistics
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
_spec = importlib.util.spec_from_file_location("sfw_browser_fixtures", ROOT / "tests" / "browser" / "conftest.py")
fx = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(fx)

SETUP = """
import numpy as np
import sfwidgets as sf
from sfwidgets.family import Family
from sfwidgets.examples import CurveRule

def resample(d, n):
    # n points per curve, evenly spaced by arc length (the same rule for every drawing keeps them registered)
    curves = []
    for c, closed in zip(d.curves, d.closed):
        P = np.vstack([c, c[:1]]) if closed else c
        s = np.r_[0.0, np.cumsum(np.linalg.norm(np.diff(P, axis=0), axis=1))]
        t = np.linspace(0.0, s[-1], n, endpoint=not closed)
        curves.append(np.c_[np.interp(t, s, P[:, 0]), np.interp(t, s, P[:, 1])])
    return sf.Drawing(curves, closed=d.closed, style=d.style)

ex = sf.examples.load("hands")
drawings = [resample(d, 1000) for d in ex.drawings]
rule = CurveRule(tuple(drawings[0].counts), tuple(drawings[0].closed), apart=((0, 1),))
fam = Family(drawings, oracle=rule.check)
budget = 150
while True:
    fam.classify_with(budget=budget)
    fam.build()
    if len(fam.complex) >= 500 or fam.pending is None:
        break
print("N", fam.template.n_points, "simplices", len(fam.complex), "answers", len(fam.answers))
"""

TUG = "document.querySelector(\"[data-testid='sfw-tug']\")"


def pct(values, q):
    v = sorted(values)
    if not v:
        return float("nan")
    return v[min(len(v) - 1, int(round(q * (len(v) - 1))))]


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--drags", type=int, default=12, help="number of drags (default 12)")
    ap.add_argument("--steps", type=int, default=25, help="pointer moves per drag (default 25)")
    args = ap.parse_args()
    with tempfile.TemporaryDirectory() as tmp, fx.running_lab(Path(tmp)) as server, fx.chromium() as browser:
        page = browser.new_context(viewport={"width": 1400, "height": 1000}).new_page()
        errors = []
        page.on("pageerror", lambda e: errors.append(str(e)))
        lab = fx.LabPage(page, server)
        server.write_notebook(
            "bench.ipynb", [SETUP, "from sfwidgets.widgets import TugCanvas\nt = TugCanvas(fam, size=520)\nt"]
        )
        lab.open("bench.ipynb")
        lab.run_all()
        info = page.locator(".jp-OutputArea-output").first.inner_text().split()
        lab.widget("sfw-tug")
        page.wait_for_function(f"() => {TUG}.dataset.geometryVersion !== undefined", timeout=60_000)
        page.evaluate(f"() => {{ {TUG}.sfw.stats.trackPaint = true; }}")
        k = lab.kernel
        moves = 0
        t_start = time.perf_counter()
        for d in range(args.drags):
            k.run("t.reset(0)" if d % 4 == 0 else "pass")
            page.wait_for_function(f"() => {TUG}.dataset.sentSeq === {TUG}.dataset.echoSeq", timeout=20_000)
            k.run(fx.TUG_GOAL_CODE.replace("seed=5", f"seed={5 + d}"))
            start = page.evaluate(f"([x, y]) => {TUG}.sfw.toScreen(x, y)", k.value("P0.tolist()"))
            end = page.evaluate(f"([x, y]) => {TUG}.sfw.toScreen(x, y)", k.value("goal.tolist()"))
            sent = int(page.evaluate(f"() => {TUG}.dataset.sentSeq"))
            page.mouse.move(*start)
            page.mouse.down()
            page.mouse.move(*end, steps=args.steps)
            page.mouse.up()
            moves += args.steps
            page.wait_for_function(
                f"() => Number({TUG}.dataset.sentSeq) > {sent} && {TUG}.dataset.sentSeq === {TUG}.dataset.echoSeq",
                timeout=30_000,
            )
        wall = time.perf_counter() - t_start
        st = page.evaluate(
            f"() => {{ const s = {TUG}.sfw.stats; return {{frames: s.frames, sends: s.sends,"
            f" latencies: s.latencies, painted: s.painted, dispatch: s.dispatch, handled: s.handled,"
            f" handledPainted: s.handledPainted,"
            f" step: s.step, upToEcho: s.upToEcho}}; }}"
        )
        inside = k.value("bool(fam.complex.contains(fam.current[None])[0])")
        server.shutdown_sessions()
    if errors:
        print("page errors:", errors[:3])
        return 1
    n_points, n_simplices = int(info[info.index("N") + 1]), int(info[info.index("simplices") + 1])
    print(
        f"drawing: {n_points} points; complex: {n_simplices} simplices; {args.drags} drags, {moves} pointer moves, "
        f"{st['frames']} tug frames, {st['sends']} weight updates sent ({wall:.1f} s wall)"
    )
    rows = [
        ("event -> SVG updated", st["latencies"]),
        ("event -> next frame", st["painted"]),
        ("event -> handler (browser)", st["dispatch"]),
        ("handler -> SVG updated", st["handled"]),
        ("handler -> next frame", st["handledPainted"]),
        ("tug step (tugStep)", st["step"]),
        ("pointer-up -> Python echo", st["upToEcho"]),
    ]
    print(f"{'ms':28s} {'n':>5s} {'median':>8s} {'p95':>8s} {'max':>8s}")
    for name, v in rows:
        print(
            f"{name:28s} {len(v):5d} {statistics.median(v) if v else float('nan'):8.2f} {pct(v, 0.95):8.2f} "
            f"{max(v) if v else float('nan'):8.2f}"
        )
    print(f"final weights inside the complex: {inside}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
