"""Figures for the operations layer (not a test). Run: .venv/bin/python benchmarks/bench_ops.py

Prints a table per topic and writes benchmarks/results/ops.json:
- projection: branch and bound vs brute force on a complex of >= 1,000 simplices;
- Gram trick vs direct dot products for drawings of 10^3 .. 10^5 points;
- tug step p50 / p95 (Python, and js/tug_math.js under node when available) on a complex of
  >= 500 simplices with 2,000-point drawings;
- sampling throughput (weights/s) and rendering throughput (drawings/s);
- projection error of the intrinsic map's approximation by refine level.
"""

from __future__ import annotations

import json
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "tests"))

from sfwidgets.ops import project, sample, tug, tug_state  # noqa: E402
from sfwidgets.ops.projection import _project_mesh  # noqa: E402
from strategies import build_labelled_complex, font_complex, make_space, random_drawings  # noqa: E402


def timed(fn, repeat=1):
    t = time.perf_counter()
    for _ in range(repeat):
        out = fn()
    return (time.perf_counter() - t) / repeat, out


def table(title, header, rows):
    print(f"\n## {title}")
    widths = [max(len(str(h)), *(len(str(r[i])) for r in rows)) for i, h in enumerate(header)]
    print("  ".join(str(h).ljust(w) for h, w in zip(header, widths)))
    for r in rows:
        print("  ".join(str(v).ljust(w) for v, w in zip(r, widths)))


def illegal_targets(space, rng, n):
    W = rng.dirichlet(np.ones(space.n_d), 20 * n)
    W = W[~space.complex.contains(W)][:n]
    return space.render_weights(W) + rng.normal(size=(len(W), space.n_points, 2)) * 0.5


def bench_projection(results):
    rng = np.random.default_rng(0)
    rows = []
    cases = []
    cx = build_labelled_complex(rng, 3, 4, 0.75)
    cases.append(("random labels d=3 level 4", make_space(cx, random_drawings(rng, 4, 500))))
    cx = build_labelled_complex(rng, 3, 5, 0.75)
    cases.append(("random labels d=3 level 5", make_space(cx, random_drawings(rng, 4, 500))))
    cx, drawings = font_complex("robotoflex_y_3masters", 6)
    cases.append(("Roboto 'y' level 6", make_space(cx, drawings)))
    out = []
    for name, space in cases:
        targets = illegal_targets(space, rng, 40)
        tb, tbf, ev, agree = [], [], [], 0
        for K in targets:
            t1, a = timed(lambda: project(space, K, "bnb"))
            t2, b = timed(lambda: project(space, K, "brute"))
            tb.append(t1)
            tbf.append(t2)
            ev.append(a.evaluated)
            agree += abs(a.distance - b.distance) <= 1e-9 * max(b.distance, 1e-300)
        S = len(space.mesh)
        rec = dict(
            case=name,
            simplices=S,
            points=space.n_points,
            targets=len(targets),
            bnb_ms_p50=1e3 * float(np.median(tb)),
            brute_ms_p50=1e3 * float(np.median(tbf)),
            bnb_evaluated_mean=float(np.mean(ev)),
            brute_evaluated=S,
            agree=int(agree),
        )
        out.append(rec)
        rows.append(
            [
                name,
                S,
                space.n_points,
                f"{rec['bnb_ms_p50']:.2f}",
                f"{rec['brute_ms_p50']:.2f}",
                f"{rec['bnb_evaluated_mean']:.0f}",
                S,
                f"{agree}/{len(targets)}",
            ]
        )
    table(
        "Projection: branch and bound vs brute force (p50 per query)",
        ["complex", "simplices", "N", "bnb ms", "brute ms", "bnb solves", "brute solves", "agree"],
        rows,
    )
    results["projection"] = out


def bench_gram(results):
    """Per-query cost of projecting into every simplex: Gram form vs products of image vectors."""
    rng = np.random.default_rng(1)
    cx = build_labelled_complex(rng, 3, 3, 0.8)
    rows, out = [], []
    for N in (1_000, 10_000, 100_000):
        space = make_space(cx, random_drawings(rng, 4, N))
        K = space.render_weights(rng.dirichlet(np.ones(4)))[0].reshape(-1) + rng.normal(size=2 * N)
        idx = np.arange(len(space.mesh))
        _ = space.simplex_grams  # built once per complex

        def gram():
            dots, kk = space.vertex_dots(K)
            return _project_mesh(space, idx, dots, kk)

        def direct():
            mesh = space.mesh
            V = space.vertex_images - space.center  # per query: products of the N-point images
            Kc = K - space.center
            grams = np.zeros_like(space.simplex_grams)
            dots = V @ Kc
            for k in np.unique(mesh.sizes):
                sel = np.flatnonzero(mesh.sizes == k)
                for start in range(0, len(sel), 64):
                    j = sel[start : start + 64]
                    Vs = V[mesh.simplex_array[j, :k]]
                    grams[j, :k, :k] = Vs @ np.swapaxes(Vs, 1, 2)
            from sfwidgets.ops.projection import project_simplices

            res = []
            for k in np.unique(mesh.sizes):
                sel = np.flatnonzero(mesh.sizes == k)
                res.append(project_simplices(grams[sel, :k, :k], dots[mesh.simplex_array[sel, :k]], Kc @ Kc))
            return res

        tg, (lam, d2) = timed(gram, 3)
        td, _ = timed(direct, 1)
        rec = dict(points=N, simplices=len(cx), gram_ms=1e3 * tg, direct_ms=1e3 * td)
        out.append(rec)
        rows.append([N, len(cx), f"{rec['gram_ms']:.2f}", f"{rec['direct_ms']:.1f}", f"{td / tg:.0f}x"])
    table(
        "Gram trick vs direct products (projection into every simplex, per query)",
        ["N points", "simplices", "Gram ms", "direct ms", "speed-up"],
        rows,
    )
    results["gram"] = out


def _drag_cases(space, rng, n_drags=20, moves=10):
    """Drag sequences: pointer moves of 1-4% of the handle's extent, each move a tug call."""
    cases = []
    for _ in range(n_drags):
        w = sample(space.complex, 1, rng)[0]
        p = int(rng.integers(space.n_points))
        H = space.handle_positions(p)
        ext = float(np.ptp(H, axis=0).max())
        pos = space.render_weights(w)[0, p]
        direction = rng.normal(size=2)
        direction /= np.linalg.norm(direction)
        for _ in range(moves):
            pos = pos + direction * ext * rng.uniform(0.01, 0.04)
            cases.append((w, p, pos.copy()))
            w = tug(space, w, p, pos).weights
    return cases


def bench_tug(results):
    rng = np.random.default_rng(2)
    cx = build_labelled_complex(rng, 3, 4, 0.8)
    space = make_space(cx, random_drawings(rng, 4, 2000))
    cases = _drag_cases(space, rng)
    times, iters, blocked = [], [], 0
    js_cases = []
    for w, p, target in cases:
        s, local = tug_state(space, w)
        t = time.perf_counter()
        res = tug(space, w, p, target, simplex=s)
        times.append(time.perf_counter() - t)
        iters.append(res.iterations)
        blocked += res.blocked
        js_cases.append({"start": {"simplex": s, "local": local.tolist()}, "point": p, "target": target.tolist()})
    t_ms = 1e3 * np.array(times)
    rec = dict(
        simplices=len(cx),
        points=space.n_points,
        calls=len(cases),
        py_p50_ms=float(np.percentile(t_ms, 50)),
        py_p95_ms=float(np.percentile(t_ms, 95)),
        iterations_mean=float(np.mean(iters)),
        blocked=int(blocked),
    )
    node = shutil.which("node")
    if node:
        arrays = space.tug_arrays()
        payload = {
            "space": {k: (v.tolist() if isinstance(v, np.ndarray) else v) for k, v in arrays.items()},
            "cases": js_cases,
        }
        script = """
import { readFileSync } from "node:fs";
import { createTugState, tugStep, renderPoints } from "TUG_MATH_URL";
const data = JSON.parse(readFileSync(process.argv[2], "utf8"));
const state = createTugState(data.space);
const tug = [], render = [];
for (let rep = 0; rep < 2; rep++) for (const c of data.cases) {
  let t = performance.now();
  const r = tugStep(state, c.start, c.point, c.target);
  const t1 = performance.now();
  renderPoints(state, r.simplex, r.local);
  const t2 = performance.now();
  if (rep === 1) { tug.push(t1 - t); render.push(t2 - t1); }
}
const q = (a, p) => {
  const s = [...a].sort((x, y) => x - y);
  return s[Math.min(s.length - 1, Math.floor(p * s.length))];
};
console.log(JSON.stringify({p50: q(tug, 0.5), p95: q(tug, 0.95), render_p50: q(render, 0.5)}));
""".replace("TUG_MATH_URL", (ROOT / "js" / "tug_math.js").as_uri())
        with tempfile.TemporaryDirectory() as tmp:
            (Path(tmp) / "cases.json").write_text(json.dumps(payload))
            (Path(tmp) / "bench.mjs").write_text(script)
            proc = subprocess.run(
                [node, str(Path(tmp) / "bench.mjs"), str(Path(tmp) / "cases.json")],
                capture_output=True,
                text=True,
                timeout=600,
            )
        if proc.returncode == 0:
            js = json.loads(proc.stdout.strip().splitlines()[-1])
            rec.update(js_p50_ms=js["p50"], js_p95_ms=js["p95"], js_render_p50_ms=js["render_p50"])
        else:
            print(proc.stderr[-2000:])
    rows = [["python tug()", f"{rec['py_p50_ms']:.2f}", f"{rec['py_p95_ms']:.2f}"]]
    if "js_p50_ms" in rec:
        rows.append(["js tugStep()", f"{rec['js_p50_ms']:.3f}", f"{rec['js_p95_ms']:.3f}"])
        rows.append(["js renderPoints()", f"{rec['js_render_p50_ms']:.3f}", ""])
    table(
        f"Tug step: {len(cx)} simplices, {space.n_points}-point drawings, {len(cases)} pointer moves "
        f"(mean {rec['iterations_mean']:.1f} iterations, {blocked} blocked)",
        ["", "p50 ms", "p95 ms"],
        rows,
    )
    results["tug"] = rec


def bench_sampling(results):
    rng = np.random.default_rng(3)
    cx = build_labelled_complex(rng, 3, 4, 0.8)
    n = 1_000_000
    t, W = timed(lambda: sample(cx, n, rng))
    tn, _ = timed(lambda: sample(cx, 100_000, rng, near=W[0], spread=0.1))
    rows = [
        ["sample()", len(cx), f"{n / t:,.0f} weights/s"],
        ["sample(near=, spread=0.1)", len(cx), f"{100_000 / tn:,.0f} weights/s"],
    ]
    rec = dict(simplices=len(cx), weights_per_s=n / t, near_weights_per_s=1e5 / tn)
    for rendering in ("linear", "intrinsic"):
        space = make_space(cx, random_drawings(rng, 4, 2000), rendering=rendering)
        batch = W[:2000]
        tr, _ = timed(lambda: space.render_weights(batch), 3)
        rec[f"{rendering}_drawings_per_s"] = len(batch) / tr
        rows.append([f"render {rendering}, N=2000", len(cx), f"{len(batch) / tr:,.0f} drawings/s"])
    table("Sampling and rendering throughput", ["", "simplices", "rate"], rows)
    results["sampling"] = rec


def bench_intrinsic_error(results):
    """Projection through the intrinsic map's approximation vs a finely refined reference."""
    cx, drawings = font_complex("robotoflex_y_3masters", 3)
    spaces = {r: make_space(cx, drawings, rendering="intrinsic", refine=r) for r in (0, 1, 2, 4)}
    rng = np.random.default_rng(4)
    size = float(np.ptp(drawings[0].points, axis=0).max())
    targets = [
        spaces[0].render_weights(rng.dirichlet(np.ones(3)))[0] + rng.normal(size=(105, 2)) * 0.02 * size
        for _ in range(60)
    ]
    ref = [project(spaces[4], K).distance for K in targets]
    rows, rec = [], {"glyph_size": size, "targets": len(targets), "reference_refine": 4}
    for r in (0, 1, 2):
        err = np.array([project(spaces[r], K).distance - d for K, d in zip(targets, ref)]) / size
        rec[f"refine_{r}"] = dict(mean=float(err.mean()), max=float(err.max()), simplices=len(spaces[r].mesh))
        rows.append([r, len(spaces[r].mesh), f"{err.mean():.1e}", f"{err.max():.1e}"])
    table(
        "Intrinsic projection: excess distance over refine=4 reference, / glyph size (Roboto 'y', 60 targets)",
        ["refine", "mesh simplices", "mean", "max"],
        rows,
    )
    results["intrinsic_projection_error"] = rec


def main():
    results = {}
    for fn in (bench_projection, bench_gram, bench_tug, bench_sampling, bench_intrinsic_error):
        fn(results)
    out = ROOT / "benchmarks" / "results" / "ops.json"
    out.parent.mkdir(parents=True, exist_ok=True)
    out.write_text(json.dumps(results, indent=2))
    print(f"\nwrote {out.relative_to(ROOT)}")


if __name__ == "__main__":
    main()
