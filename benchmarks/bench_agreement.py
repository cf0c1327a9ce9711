"""Agreement against questions asked, per example set and strategy (plain script).

For every bundled example set (including the Roboto Flex glyph families, which are the
shared font sets), a family answers questions with the set's oracle up to each budget,
builds its complex, and is scored on 4,000 uniform random weights by agreement (the share
where `complex.contains(w) == oracle(render(w))`) and balanced accuracy (the mean of the
legal and the illegal recall, which agreement flatters where one label dominates).

    .venv/bin/python benchmarks/bench_agreement.py [--budgets 50 100 200 300] [--seeds 0]
        [--strategies paper] [--json benchmarks/results/agreement.json]
"""

from __future__ import annotations

import argparse
import json
import time
from pathlib import Path

import numpy as np

import sfwidgets as sf
from sfwidgets.scores import score_labels


def agreement_curve(name: str, strategy: str, seed: int, budgets: list[int], n_test: int = 4000) -> list[dict]:
    ex = sf.examples.load(name)
    fam = sf.Family(ex.drawings, rendering=ex.rendering, strategy=strategy, seed=seed)
    w = np.random.default_rng(1000 + seed).dirichlet(np.ones(fam.n_d), size=n_test)
    truth = np.asarray(ex.oracle_batch(fam.render_batch(w)), dtype=bool)
    rows, asked = [], 0
    for budget in budgets:
        t0 = time.perf_counter()
        asked += fam.classify_with(ex.oracle, budget=budget - asked)
        cx = fam.build()
        scores = score_labels(cx.contains(w), truth)
        rows.append(
            {
                "set": name,
                "strategy": strategy,
                "seed": seed,
                "budget": budget,
                "asked": asked,
                "agreement": scores.agreement,
                "balanced_accuracy": scores.balanced_accuracy,
                "simplices": len(cx),
                "level": cx.hierarchy.level if cx.hierarchy else None,
                "seconds": time.perf_counter() - t0,
            }
        )
    return rows


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--budgets", type=int, nargs="+", default=[50, 100, 200, 300])
    ap.add_argument("--seeds", type=int, nargs="+", default=[0])
    ap.add_argument("--strategies", nargs="+", default=["paper"])
    ap.add_argument("--sets", nargs="+", default=sf.examples.names())
    ap.add_argument("--json", default="benchmarks/results/agreement.json")
    args = ap.parse_args()
    rows = []
    for name in args.sets:
        for strategy in args.strategies:
            for seed in args.seeds:
                rows += agreement_curve(name, strategy, seed, sorted(args.budgets))
    for measure in ("agreement", "balanced_accuracy"):
        print(f"\n{measure.replace('_', ' ')}")
        print(
            f"{'set':<22} {'strategy':<8} {'seed':>4} " + " ".join(f"{'@' + str(b):>7}" for b in sorted(args.budgets))
        )
        for name in args.sets:
            for strategy in args.strategies:
                for seed in args.seeds:
                    sel = [r for r in rows if r["set"] == name and r["strategy"] == strategy and r["seed"] == seed]
                    print(f"{name:<22} {strategy:<8} {seed:>4} " + " ".join(f"{r[measure]:>7.3f}" for r in sel))
    out = Path(args.json)
    out.parent.mkdir(parents=True, exist_ok=True)
    out.write_text(json.dumps(rows, indent=1))


if __name__ == "__main__":
    main()
