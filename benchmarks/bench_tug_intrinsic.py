"""Intrinsic families in the tug canvas: payload and the browser's per-frame cost, before/after.

Before (issue #20 item 13) the canvas got every mesh vertex's rendered image (vertices x 2N
float64) and a drag read its handle positions from them; now it gets the example parameters and
js/intrinsic_map.js renders: the dragged point at every vertex once at the press, then per frame
the few vertex images of the current simplex. Both front ends are timed side by side under node
on the same drags (js/tug_math.js tugStep + renderPoints per pointer move), on the bundled hands
(150 points) and hands resampled to 1,000 points, with hands' own answers (the same complex).

The Python engine (`sf.ops.tug`, one call per pointer move) is timed on the same drags too,
with the space's handle positions kept between moves (now) and forgotten before every move
(before: the dragged point's curve was rendered at every mesh vertex on each call).

    .venv/bin/python benchmarks/bench_tug_intrinsic.py
"""

from __future__ import annotations

import json
import subprocess
import sys
import tempfile
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent

import sfwidgets as sf  # noqa: E402
from sfwidgets.family import Family  # noqa: E402
from sfwidgets.ops.tugging import tug_state  # noqa: E402

NODE = r"""
import { readFileSync } from "node:fs";
import { createTugState, tugStep, renderPoints, handlePositions } from "JS/tug_math.js";
import { intrinsicImages } from "JS/intrinsic_map.js";
const d = JSON.parse(readFileSync(process.argv[2], "utf8"));
const f64 = (a) => Float64Array.from(a);
const common = {
  points: f64(d.points), nD: d.nD, simplices: Int32Array.from(d.simplices), nMax: d.nMax, nPoints: d.nPoints,
};
const before = () => createTugState({ ...common, basis: f64(d.vertexImages) });
const images = () => intrinsicImages({ ...common, params: f64(d.params), counts: d.counts, closed: d.closed });
const after = () => createTugState({ ...common, images: images() });
for (const [name, make] of [["before", before], ["after", after], ["before", before], ["after", after]]) {
  const st = make();
  const frames = [];
  let press = 0;
  for (const c of d.drags) {
    const t0 = performance.now();
    handlePositions(st, c.point);
    press += performance.now() - t0;
    let cur = { simplex: c.simplex, local: f64(c.local) };
    for (const tgt of c.targets) {
      const t = performance.now();
      const r = tugStep(st, cur, c.point, tgt);
      renderPoints(st, r.simplex, r.local);
      frames.push(performance.now() - t);
      cur = { simplex: r.simplex, local: r.local };
    }
  }
  frames.sort((a, b) => a - b);
  const q = (p) => frames[Math.min(frames.length - 1, Math.round(p * (frames.length - 1)))].toFixed(2);
  const perDrag = (press / d.drags.length).toFixed(1);
  console.log(`  ${name}: press ${perDrag} ms/drag; frame median ${q(0.5)} ms, p95 ${q(0.95)} ms`);
}
"""


def python_drags(space, drags) -> None:
    """Per-move wall time of sf.ops.tug on the drags, handle positions forgotten / kept."""
    import time

    from sfwidgets.ops import tug

    for name, forget in (("forgotten", True), ("kept", False), ("forgotten", True), ("kept", False)):
        times = []
        space._cache.pop("handle_positions", None)
        for c in drags:
            w = np.asarray(c["weights"])
            for tgt in c["targets"]:
                if forget:
                    space._cache.pop("handle_positions", None)
                t = time.perf_counter()
                res = tug(space, w, c["point"], tgt, simplex=c["simplex"], engine="auto")
                times.append(time.perf_counter() - t)
                w = res.weights
        ms = np.sort(times) * 1e3
        print(f"  python {name}: move median {np.median(ms):.2f} ms, p95 {ms[int(0.95 * (len(ms) - 1))]:.2f} ms")


def main() -> int:
    ex = sf.examples.load("hands")
    hands = Family(ex.drawings, rendering="intrinsic", oracle=ex.oracle)
    hands.classify_with()
    with tempfile.TemporaryDirectory() as tmp:
        script = Path(tmp) / "bench.mjs"
        script.write_text(NODE.replace("JS/", (ROOT / "js").as_uri() + "/"))
        for per_curve in (None, 500):
            ds = (
                ex.drawings
                if per_curve is None
                else sf.register(ex.drawings, points_per_curve=per_curve, align_closed=False)
            )
            fam = Family(ds, rendering="intrinsic")
            for qid, legal in hands.answers:
                fam.answer(qid, legal)
            fam.build()
            space = fam.space
            arr = space.tug_arrays()
            V = space.vertex_images
            rng = np.random.default_rng(5)
            drags = []
            for w in fam.sample(6, seed=9):
                p = int(rng.integers(space.n_points))
                s, local = tug_state(space, w)
                start = fam.render(w).points[p]
                step = rng.normal(size=2) * 0.02 * np.ptp(fam.example_points)
                drags.append(
                    {
                        "point": p,
                        "weights": np.asarray(w).tolist(),
                        "simplex": s,
                        "local": local.tolist(),
                        "targets": [(start + k * step).tolist() for k in range(1, 26)],
                    }
                )
            data = {
                **{k: np.asarray(arr[k]).tolist() for k in ("points", "simplices")},
                "nD": arr["nD"],
                "nMax": arr["nMax"],
                "nPoints": arr["nPoints"],
                "vertexImages": V.ravel().tolist(),
                "params": arr["rendering"]["params"].tolist(),
                "counts": arr["rendering"]["counts"],
                "closed": arr["rendering"]["closed"],
                "drags": drags,
            }
            path = Path(tmp) / "d.json"
            path.write_text(json.dumps(data))
            m, n = V.shape
            payload_before = V.nbytes + arr["points"].nbytes + arr["simplices"].nbytes
            payload_after = arr["rendering"]["params"].nbytes + arr["points"].nbytes + arr["simplices"].nbytes
            print(
                f"{space.n_points} points, {m} vertices, {len(space.mesh)} simplices: payload "
                f"{payload_before / 1e6:.2f} MB before, {payload_after / 1e6:.3f} MB after"
            )
            out = subprocess.run(["node", str(script), str(path)], capture_output=True, text=True, timeout=600)
            print(out.stdout + out.stderr, end="")
            python_drags(space, drags)
    return 0


if __name__ == "__main__":
    sys.exit(main())
