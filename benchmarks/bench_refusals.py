"""Time and peak memory of every bad argument the public API refuses (issue #20), and of the
largest requests it still accepts (the limits of `sfwidgets.checks`).

The family is the bundled "hands" set (3 drawings) answered by its oracle (200 questions,
default strategy) and built. Each call runs once; the peak is tracemalloc's (Python and numpy
allocations) above what was allocated before the call.

    .venv/bin/python benchmarks/bench_refusals.py            # refusals and the limits
    .venv/bin/python benchmarks/bench_refusals.py --quick    # refusals only
"""

from __future__ import annotations

import sys
import time
import tracemalloc

import numpy as np

import sfwidgets as sf
from sfwidgets import checks


def measure(fn):
    """(outcome, seconds, peak MiB) of one call."""
    tracemalloc.start()
    tracemalloc.reset_peak()
    base = tracemalloc.get_traced_memory()[0]
    t = time.perf_counter()
    try:
        fn()
        outcome = "accepted"
    except Exception as exc:  # noqa: BLE001 - the point is to report what happened
        outcome = f"{type(exc).__name__}: {exc}"
    seconds = time.perf_counter() - t
    peak = (tracemalloc.get_traced_memory()[1] - base) / 2**20
    tracemalloc.stop()
    return outcome, seconds, peak


def main(quick: bool) -> None:
    ex = sf.examples.load("hands")
    fam = sf.Family(ex.drawings, rendering=ex.rendering, oracle=ex.oracle)
    fam.classify_with(budget=200)
    fam.build()
    a, b = fam.sample(2, seed=1)
    target = fam.render(b).points[3]
    n = fam.template.n_points
    print(f"hands: {fam.n_d} drawings of {n} points; complex {fam.complex}")
    refused = {
        "answer(id, 'no')": lambda: fam.answer(fam.next_question().id, "no"),
        "classify_with(oracle -> None)": lambda: fam.classify_with(lambda d: None, budget=3),
        "current = None": lambda: setattr(fam, "current", None),
        "sample(2.5)": lambda: fam.sample(2.5),
        "morph(steps=2.5)": lambda: fam.morph(a, b, steps=2.5),
        "tug(point_index=1.7)": lambda: fam.tug(a, 1.7, target),
        "tug(pinned=1.5)": lambda: fam.tug(a, 3, target, pinned=1.5),
        "Family(seed=2.5)": lambda: sf.Family(ex.drawings, seed=2.5),
        "Family(max_level=2.5)": lambda: sf.Family(ex.drawings, max_level=2.5),
        "upcoming(-1)": lambda: fam.upcoming(-1),
        "tug(tol=nan)": lambda: fam.tug(a, 3, target, tol=float("nan")),
        "tug(pin_weight=1e300)": lambda: fam.tug(a, 3, target, pinned=[0], pin_weight=1e300),
        "agreement(n=0)": lambda: fam.agreement(n=0),
        "morph_strip(cell=nan)": lambda: fam.morph_strip(a, b, cell=float("nan")),
        "Drawing([])": lambda: sf.Drawing([]),
        "Drawing(coordinate 1e77)": lambda: sf.Drawing([np.array([[0.0, 0.0], [1e77, 1.0]])]),
        "tug(target 1e77)": lambda: fam.tug(a, 3, [1e77, 0.0]),
        "project(points with 1e77)": lambda: fam.project(np.full((n, 2), 1e77)),
        "morph(w sum 1 + 1e-7)": lambda: fam.morph(a + np.array([1e-7, 0, 0]), b),
        "morph(steps=10**7)": lambda: fam.morph(a, b, steps=10**7),
        "sample(10**7)": lambda: fam.sample(10**7),
        "sample_drawings(10**6)": lambda: fam.sample_drawings(10**6),
        "upcoming(10**7)": lambda: fam.upcoming(10**7),
    }
    print(f"\n{'refused input':<30} {'ms':>8} {'peak MiB':>9}  message")
    for name, fn in refused.items():
        outcome, s, peak = measure(fn)
        print(f"{name:<30} {1e3 * s:>8.3f} {peak:>9.3f}  {outcome[:110]}")
    if quick:
        return
    k_draw = min(checks.MAX_DRAWINGS, checks.MAX_DRAWN_POINTS // n)
    accepted = {
        f"morph(steps={checks.MAX_MORPH_STEPS:,})": lambda: fam.morph(a, b, steps=checks.MAX_MORPH_STEPS),
        f"sample({checks.MAX_SAMPLES:,})": lambda: fam.sample(checks.MAX_SAMPLES),
        f"sample_drawings({k_draw:,})": lambda: fam.sample_drawings(k_draw),
    }
    print(f"\n{'largest accepted request':<30} {'s':>8} {'peak MiB':>9}")
    for name, fn in accepted.items():
        outcome, s, peak = measure(fn)
        print(f"{name:<30} {s:>8.2f} {peak:>9.1f}  {outcome[:60]}")


if __name__ == "__main__":
    main("--quick" in sys.argv)
