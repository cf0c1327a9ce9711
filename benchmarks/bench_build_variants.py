"""Complexes built from the same questions, side by side (issue #15, 4 to 6 drawings).

The questions of the default strategy do not depend on how build() cuts its mesh, so one
session can score several builds at every budget of the grid:

  linear    the cut of the MAX_LEAVES mesh with f linear in each leaf (the second session's build);
  root      the same mesh, each cut point at the surrogate's own zero on its edge (the default now);
  root2x    as root on a mesh refined to BIGGER leaves;
  sign      the surrogate's sign at the test weights (no complex: what a finer mesh tends to).

Each session's rows are appended to the rows file as it ends (a stopped run keeps them; a
rerun skips sessions already there).

    nice -n 10 .venv/bin/python benchmarks/bench_build_variants.py --sets figure5 figure6 --seeds 0 1
"""

from __future__ import annotations

import os

for _var in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_var, "1")

import argparse  # noqa: E402
import json  # noqa: E402
import sys  # noqa: E402
import time  # noqa: E402
from pathlib import Path  # noqa: E402

import numpy as np  # noqa: E402

sys.path.insert(0, str(Path(__file__).resolve().parent))

from bench_labelling import append_rows, held_out, rows_done  # noqa: E402

import sfwidgets as sf  # noqa: E402
from sfwidgets.authoring.cutting import cut_complex  # noqa: E402
from sfwidgets.authoring.questions import MAX_LEAVES  # noqa: E402
from sfwidgets.scores import score_labels  # noqa: E402

BIGGER = {4: 80_000, 5: 100_000, 6: 60_000}
BUDGETS = (25, 50, 100, 150, 200, 300)


def session(name: str, seed: int, budgets) -> list[dict]:
    ex = sf.examples.load(name)
    n = len(ex.drawings)
    w, truth = held_out(name, seed)
    fam = sf.Family(ex.drawings, rendering=ex.rendering, seed=seed)
    state = fam._state
    rows, asked = [], 0
    for budget in budgets:
        asked += fam.classify_with(ex.oracle, budget=budget - asked)
        sur = state.surrogate()
        row = {"set": name, "seed": seed, "budget": budget, "asked": asked}
        variants = {
            "linear": (MAX_LEAVES[n], None),
            "root": (MAX_LEAVES[n], sur.mean),
            "root2x": (BIGGER[n], sur.mean),
        }
        for key, (leaves, value_at) in variants.items():
            t0 = time.process_time()
            mesh, _, values = state.refined_mesh(leaves)
            cx = cut_complex(mesh, values, value_at)
            cpu = time.process_time() - t0
            s = score_labels(np.asarray(cx.contains(w), dtype=bool), truth)
            row[key] = {
                "agreement": s.agreement,
                "balanced_accuracy": s.balanced_accuracy,
                "simplices": len(cx),
                "leaves": len(mesh.leaves),
                "cpu_s": round(cpu, 3),
            }
        s = score_labels(sur.mean(w) > 0, truth)
        row["sign"] = {"agreement": s.agreement, "balanced_accuracy": s.balanced_accuracy}
        rows.append(row)
    return rows


VARIANTS = ("linear", "root", "root2x", "sign")


def tables(paths, svm_rows=None) -> None:
    """Median over seeds per set, variant and budget, and questions to 0.95 (median of the
    seeds' first budget reaching it; the SVM's from a bench_labelling rows file)."""
    from bench_labelling import curve_row, questions_to

    rows = [json.loads(line) for p in paths for line in Path(p).read_text().splitlines() if line.strip()]
    rows = list({(r["set"], r["seed"], r["budget"]): r for r in reversed(rows)}.values())[::-1]  # one per session
    svm = []
    if svm_rows:
        svm = [r for r in map(json.loads, Path(svm_rows).read_text().splitlines()) if r["strategy"] == "svm"]
    sets = list(dict.fromkeys(r["set"] for r in rows))
    budgets = sorted({r["budget"] for r in rows})
    for measure in ("agreement", "balanced_accuracy"):
        print(f"\nmedian {measure} over seeds (seeds in brackets); then questions to 0.95 (median)")
        print(f"{'set':<22} {'variant':<7}" + "".join(f"{b:>7}" for b in budgets) + "   to 0.95  per seed")
        for name in sets:
            mine = [r for r in rows if r["set"] == name]
            seeds = sorted({r["seed"] for r in mine})
            lines = [
                (
                    v,
                    {
                        sd: [
                            {"budget": r["budget"], "asked": r["asked"], measure: r[v][measure]}
                            for r in mine
                            if r["seed"] == sd
                        ]
                        for sd in seeds
                    },
                )
                for v in VARIANTS
            ]
            other = [r for r in svm if r["set"] == name and r["seed"] in seeds]
            if other:
                lines.append(("svm", {sd: [r for r in other if r["seed"] == sd] for sd in seeds}))
            for v, by_seed in lines:
                curve = [
                    np.median([r[measure] for sd in seeds for r in by_seed[sd] if r["budget"] == b] or [np.nan])
                    for b in budgets
                ]
                need = [questions_to(by_seed[sd], 0.95, measure) for sd in seeds]
                print(curve_row(f"{name} [{len(seeds)}]", v, 7, curve, need))


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--sets", nargs="+", default=None, help="default: every bundled set of 4 to 6 drawings")
    ap.add_argument("--seeds", type=int, nargs="+", default=[0, 1, 2, 3, 4])
    ap.add_argument("--budgets", type=int, nargs="+", default=list(BUDGETS))
    ap.add_argument("--rows", default="benchmarks/results/build_variants.rows.jsonl")
    ap.add_argument("--tables", nargs="+", metavar="JSONL", help="print the tables of these rows files and stop")
    ap.add_argument("--svm-rows", metavar="JSONL", help="with --tables: bench_labelling rows with the svm sessions")
    args = ap.parse_args()
    if args.tables:
        return tables(args.tables, args.svm_rows)
    sets = args.sets or [m for m in sf.examples.names() if len(sf.examples.load(m).drawings) >= 4]
    path = Path(args.rows)
    path.parent.mkdir(parents=True, exist_ok=True)
    done = rows_done(path, "set", "seed")
    for seed in args.seeds:  # seed by seed: a stopped run has every set at the first seeds
        for name in sets:
            if (name, seed) in done:
                continue
            t0 = time.process_time()
            got = session(name, seed, sorted(args.budgets))
            append_rows(path, got)
            last = got[-1]
            print(
                f"{name} seed {seed} ({time.process_time() - t0:.0f} s CPU) at {last['budget']}: "
                + "  ".join(
                    f"{k} {last[k]['agreement']:.3f}/{last[k]['balanced_accuracy']:.3f}"
                    for k in ("linear", "root", "root2x", "sign")
                ),
                flush=True,
            )


if __name__ == "__main__":
    main()
