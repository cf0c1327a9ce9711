"""Where the default strategy's complex is wrong, for sets of 4 to 6 drawings (issue #15).

For one set, seed and budget: answers `budget` questions with the set's oracle (default
strategy), builds the complex and scores it on the 4,000 held-out weights of
`bench_labelling.held_out`. Then splits the errors

  - by kind: false legal (the complex holds an illegal weight) against false illegal;
  - by distance to the true boundary (to the nearest weight of opposite truth among a pool of
    uniform weights labelled by the oracle, in the unit-edge embedding): resolution errors sit
    within a leaf or two of it;
  - by distance to the nearest question asked: exploration errors sit far from every question;
  - by illegal pocket: the connected components of the pool's illegal weights (a radius graph),
    with how many questions landed in each and how much of it the complex holds.

and compares ceilings: the surrogate's own sign at the test weights; the same refined mesh
with every mesh point labelled by the true rule (the cut of that mesh can do no better); and a
mesh refined and cut on the true rule from the start (the representation's ceiling at the leaf
budget).

    .venv/bin/python benchmarks/diagnose_boundary.py figure5 figure6 --seed 0 --budget 300
"""

from __future__ import annotations

import os

for _var in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_var, "1")

import argparse  # noqa: E402
import sys  # noqa: E402
import time  # noqa: E402
from pathlib import Path  # noqa: E402

import numpy as np  # noqa: E402
from scipy.sparse.csgraph import connected_components  # noqa: E402
from scipy.spatial import cKDTree  # noqa: E402

sys.path.insert(0, str(Path(__file__).resolve().parent))

from bench_labelling import held_out  # noqa: E402

import sfwidgets as sf  # noqa: E402
from sfwidgets.authoring.cutting import cut_complex  # noqa: E402
from sfwidgets.authoring.questions import BASE_LEVEL, MAX_GENERATION, MAX_LEAVES  # noqa: E402
from sfwidgets.authoring.refinement import RefinedMesh, refine_boundary  # noqa: E402
from sfwidgets.authoring.surrogate import embed  # noqa: E402
from sfwidgets.scores import score_labels  # noqa: E402

POOL = 40_000
BINS = (0.0, 1 / 32, 1 / 16, 1 / 8, 1 / 4, np.inf)


def scored(inside, truth) -> str:
    s = score_labels(np.asarray(inside, dtype=bool), truth)
    return f"{s.agreement:.3f} / {s.balanced_accuracy:.3f}"


def truth_mesh(ex, d: int, max_leaves: int | None = None) -> tuple[RefinedMesh, np.ndarray]:
    """A mesh refined on the true rule from the base level (up to `max_leaves`, default the
    strategy's), and its +-1 values."""
    n = d + 1
    mesh = RefinedMesh.uniform(d, BASE_LEVEL[n])
    parts = []

    def label_of(idx):
        lab = np.asarray(ex.oracle_batch(ex.blend(mesh.numerators[idx] / float(1 << mesh.bits))), dtype=bool)
        parts.append(lab)
        return lab

    refine_boundary(mesh, label_of, max_leaves or MAX_LEAVES[n], MAX_GENERATION[n])
    return mesh, np.where(np.concatenate(parts), 1.0, -1.0)


def histogram(values, mask) -> str:
    counts = np.histogram(values[mask], bins=BINS)[0]
    return " ".join(f"{c:5d}" for c in counts)


def diagnose(name: str, seed: int, budget: int) -> None:
    ex = sf.examples.load(name)
    n = len(ex.drawings)
    w, truth = held_out(name, seed)
    t0 = time.process_time()
    fam = sf.Family(ex.drawings, rendering=ex.rendering, seed=seed)
    fam.classify_with(ex.oracle, budget=budget)
    state = fam._state
    cx = fam.build()
    inside = np.asarray(cx.contains(w), dtype=bool)
    sur = state.surrogate()
    print(f"\n== {name} ({n} drawings), seed {seed}, {budget} questions ({time.process_time() - t0:.0f} s CPU)")
    print(f"illegal share of the test weights {1 - truth.mean():.3f}; length scale {sur.length_scale:.3f}")
    print(f"complex                                  {scored(inside, truth)}  ({len(cx)} simplices)")
    print(f"surrogate sign at the test weights       {scored(sur.mean(w) > 0, truth)}")
    mesh, _, values = state.refined_mesh()
    true_at_mesh = np.asarray(ex.oracle_batch(ex.blend(mesh.weights)), dtype=bool)
    ceiling_same = cut_complex(mesh, np.where(true_at_mesh, 1.0, -1.0))
    print(
        f"same mesh, true labels at its points     {scored(ceiling_same.contains(w), truth)}"
        f"  ({len(mesh.leaves)} leaves; mesh labels agree with truth at {np.mean((values > 0) == true_at_mesh):.3f}"
        " of its points)"
    )
    tm, tv = truth_mesh(ex, n - 1)
    print(
        f"mesh refined and cut on the true rule    {scored(cut_complex(tm, tv).contains(w), truth)}"
        f"  ({len(tm.leaves)} leaves, generations {tm.generation.min()}-{tm.generation.max()})"
    )

    # distances, in the unit-edge embedding
    rng = np.random.default_rng([3000, seed])
    pool = rng.dirichlet(np.ones(n), size=POOL)
    pool_truth = np.asarray(ex.oracle_batch(ex.blend(pool)), dtype=bool)
    xe, pe = embed(w), embed(pool)
    to_boundary = np.where(
        truth,
        cKDTree(pe[~pool_truth]).query(xe)[0],
        cKDTree(pe[pool_truth]).query(xe)[0],
    )
    asked = np.array([pid for pid, _ in state.answers], dtype=np.int64)
    qe = embed(state.index.weights(asked))
    to_question = cKDTree(qe).query(xe)[0]
    false_legal, false_illegal = inside & ~truth, ~inside & truth
    print(f"errors: {false_legal.sum()} false legal, {false_illegal.sum()} false illegal of {len(w)}")
    head = " ".join(f"{'<' + format(b, '.3f') if np.isfinite(b) else '  >':>5}" for b in BINS[1:])
    print(f"distance to the true boundary (bins {head})")
    print(f"  false legal                            {histogram(to_boundary, false_legal)}")
    print(f"  false illegal                          {histogram(to_boundary, false_illegal)}")
    print(f"  all test weights                       {histogram(to_boundary, np.ones(len(w), bool))}")
    print("distance to the nearest question")
    print(f"  false legal                            {histogram(to_question, false_legal)}")
    print(f"  false illegal                          {histogram(to_question, false_illegal)}")
    print(f"  all test weights                       {histogram(to_question, np.ones(len(w), bool))}")

    # illegal pockets: components of the pool's illegal weights, radius graph
    radius = 3.0 * np.median(cKDTree(pe).query(pe[:2000], k=2)[0][:, 1])
    ill = pe[~pool_truth]
    graph = cKDTree(ill).sparse_distance_matrix(cKDTree(ill), radius, output_type="coo_matrix")
    n_comp, comp = connected_components(graph, directed=False)
    sizes = np.bincount(comp)
    order = np.argsort(-sizes)
    held = np.asarray(cx.contains(pool[~pool_truth]), dtype=bool)
    asked_legal = np.array([v for _, v in state.answers], dtype=bool)
    q_comp_d, q_comp_i = cKDTree(ill).query(qe)
    q_in = q_comp_d <= radius
    print(f"illegal pockets (pool of {POOL}, radius {radius:.3f}): {n_comp} components")
    print("  share of illegal  held by complex  questions in it (illegal answers)")
    for c in order[:8]:
        members = comp == c
        inq = q_in & (comp[q_comp_i] == c)
        print(
            f"  {sizes[c] / len(ill):16.3f}  {held[members].mean():15.3f}  {inq.sum():5d} ({(~asked_legal[inq]).sum()})"
        )
    small = sizes[order[8:]].sum() if n_comp > 8 else 0
    print(f"  the other {max(n_comp - 8, 0)} components: {small / len(ill):.3f} of the illegal weights")


def ceilings(name: str, seed: int, leaf_budgets) -> None:
    """The true-rule mesh's agreement at several leaf budgets (no questions asked)."""
    ex = sf.examples.load(name)
    w, truth = held_out(name, seed)
    for budget in leaf_budgets:
        t0 = time.process_time()
        mesh, values = truth_mesh(ex, len(ex.drawings) - 1, budget)
        cx = cut_complex(mesh, values)
        print(
            f"{name:<22} leaves <= {budget:>7}: {scored(cx.contains(w), truth)}  {len(mesh.leaves):>7} leaves"
            f" {len(cx):>7} simplices, generations {mesh.generation.max()}, {time.process_time() - t0:.1f} s CPU"
        )


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("sets", nargs="+")
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--budget", type=int, default=300)
    ap.add_argument(
        "--ceilings", type=int, nargs="+", default=None, help="only the true-rule mesh at these leaf budgets"
    )
    args = ap.parse_args()
    for name in args.sets:
        if args.ceilings:
            ceilings(name, args.seed, args.ceilings)
        else:
            diagnose(name, args.seed, args.budget)


if __name__ == "__main__":
    main()
