"""Memory and time of intrinsic (or linear) families, one figure per process (tracemalloc peak).

    .venv/bin/python benchmarks/bench_intrinsic_memory.py FAMILY RENDERING OP

FAMILY: hands (the bundled set, its oracle's answers) or a number of points (hands resampled,
with hands' own answers: the same complex); RENDERING: intrinsic | linear; OP: canvas (the
TugCanvas geometry payload), html (Studio.to_html), tug, morph, project. Built families are
kept under build/bench_intrinsic/ for the next run. Figures: docs/reliability.md, issue #20 item 13.
"""

import os
import sys
import tempfile
import time
import tracemalloc
from pathlib import Path

import sfwidgets as sf
from sfwidgets.family import Family

CACHE = Path(__file__).resolve().parents[1] / "build" / "bench_intrinsic"


def family(which, rendering):
    ex = sf.examples.load("hands")
    if which == "hands":
        ds = ex.drawings
    else:
        ds = sf.register(ex.drawings, points_per_curve=int(which) // len(ex.drawings[0].curves), align_closed=False)
    CACHE.mkdir(parents=True, exist_ok=True)
    cache = CACHE / f"fam_{which}_{rendering}.json"
    if cache.exists():
        return _load(cache)
    if which == "hands":
        fam = Family(ds, rendering=rendering, oracle=ex.oracle)
        fam.classify_with()
    else:  # hands' own answers (the 150-point oracle's): the same complex, drawings of more points
        src = family("hands", rendering)
        fam = Family(ds, rendering=rendering)
        for qid, legal in src.answers:
            fam.answer(qid, legal)
    fam.build()
    fam.save(cache)
    return fam


def _load(cache):
    fam = Family.load(cache)
    if fam.complex is None or fam.space is None:
        fam.build()
    return fam


if __name__ == "__main__":
    which, rend, op = sys.argv[1:4]
    fam = family(which, rend)
    space = fam.space
    info = f"{which} {rend} N={fam.template.n_points} vertices={len(space.mesh.points)}"
    w = fam.sample(1, seed=1)[0]
    tracemalloc.start()
    t = time.perf_counter()
    out = ""
    try:
        if op == "canvas":
            from sfwidgets.widgets.tug_canvas import TugCanvas

            g = TugCanvas(fam).geometry
            b = sum(len(v["buffer"]) for v in g.values() if isinstance(v, dict) and "buffer" in v)
            r = g.get("rendering")
            if r:
                b += len(r["params"]["buffer"])
            out = f"geometry {b / 1e6:.2f} MB"
        elif op == "html":
            st = sf.Studio(fam)
            p = tempfile.mktemp(suffix=".html")
            st.to_html(p)
            out = f"html {os.path.getsize(p) / 1e6:.2f} MB"
            os.unlink(p)
        elif op == "tug":
            fam.tug(w, 3, fam.render(w).points[3] + 1.0)
        elif op == "morph":
            fam.morph(w, fam.sample(1, seed=2)[0], steps=10)
        elif op == "project":
            fam.project(fam.render(fam.sample(1, seed=3)[0]))
        out = out or "ok"
    except Exception as e:  # noqa: BLE001 - a refusal is a figure too
        out = f"{type(e).__name__}: {str(e)[:160]}"
    dt = time.perf_counter() - t
    peak = tracemalloc.get_traced_memory()[1]
    tracemalloc.stop()
    print(f"{info} | {op}: {out} | {dt:.2f} s | peak {peak / 2**20:.1f} MiB", flush=True)
