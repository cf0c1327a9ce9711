"""Python tug latency per pointer move and per iteration (plain script; prints one line).

Uses the drag cases of bench_ops.py (20 drags of 10 pointer moves each, 2,000-point drawings)
on two random complexes over 4 drawings: ~500 simplices (the issue's size) and ~1,900. The
default engine is the one-handle scalar path; the vectorised loop (several handles, pins) is
timed side by side on the same moves.

    .venv/bin/python benchmarks/bench_tug.py
"""

import sys
import time
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))
sys.path.insert(0, str(HERE.parent / "tests"))

import bench_ops as B  # noqa: E402

from sfwidgets.ops.tugging import tug, tug_state  # noqa: E402


def timed(space, cases, engine):
    times, iters = [], []
    for s, w, p, t in cases:
        t0 = time.perf_counter()
        res = tug(space, w, p, t, simplex=s, engine=engine)
        times.append(time.perf_counter() - t0)
        iters.append(res.iterations)
    return 1e3 * np.array(times), np.maximum(np.array(iters), 1)


def main() -> None:
    for level, p_legal in ((4, 0.45), (4, 0.8)):
        rng = np.random.default_rng(2)
        cx = B.build_labelled_complex(rng, 3, level, p_legal)
        space = B.make_space(cx, B.random_drawings(rng, 4, 2000))
        cases = [(tug_state(space, w)[0], w, p, t) for w, p, t in B._drag_cases(space, rng)]
        for engine in ("auto", "numpy"):
            ms, it = timed(space, cases, engine)
            print(
                f"{len(cx)} simplices, {space.n_points} points, {len(cases)} moves, engine {engine}: per move p50 "
                f"{np.percentile(ms, 50):.2f} / p95 {np.percentile(ms, 95):.2f} ms; mean {it.mean():.1f} "
                f"iterations; per iteration p50 {np.percentile(ms / it, 50):.2f} / p95 "
                f"{np.percentile(ms / it, 95):.2f} ms"
            )


if __name__ == "__main__":
    main()
