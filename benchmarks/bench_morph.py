"""How much shorter the shortened morph is than the paper's Dijkstra path, per example set.

For every bundled set: 200 questions with its oracle (default strategy), build, then morph
between every pair of example drawings that lie in one component; prints the image-space
lengths of the Dijkstra path and of the shortened path, and their ratio.

    .venv/bin/python benchmarks/bench_morph.py
"""

from __future__ import annotations

import itertools
import time

import numpy as np

import sfwidgets as sf
from sfwidgets.ops.morphing import morph


def main() -> None:
    print(f"{'set':<22} {'pair':>6} {'dijkstra':>10} {'shortened':>10} {'ratio':>6} {'rows in':>8} {'ms':>7}")
    for name in sf.examples.names():
        ex = sf.examples.load(name)
        fam = sf.Family(ex.drawings, rendering=ex.rendering)
        fam.classify_with(ex.oracle, budget=200)
        cx = fam.build()
        eye = np.eye(fam.n_d)
        for a, b in itertools.combinations(range(fam.n_d), 2):
            t = time.perf_counter()
            try:
                res = morph(fam.space, eye[a], eye[b], steps=50)
            except ValueError as exc:  # different components
                print(f"{name:<22} {a + 1}-{b + 1:<4} {'-':>10} {'-':>10} {'-':>6} {'-':>8} {'':>7}  ({exc})"[:140])
                continue
            ms = 1e3 * (time.perf_counter() - t)
            inside = cx.contains(res.weights).mean()
            print(
                f"{name:<22} {a + 1}-{b + 1:<4} {res.dijkstra_length:>10.1f} {res.shortened_length:>10.1f} "
                f"{res.shortened_length / res.dijkstra_length:>6.3f} {inside:>8.0%} {ms:>7.0f}"
            )


if __name__ == "__main__":
    main()
