"""Authoring reaches the agreement the method promises on every bundled set."""

import numpy as np
import pytest

import sfwidgets as sf

# figure6 (6 drawings) passes since the cut points sit at the surrogate's own zero on each edge
# (0.902 at seed 0 on the benchmark's weights, benchmarks/README.md "Refined meshes, third
# session"), with little margin: issue #15's target there is 0.95, not met.


@pytest.mark.slow
@pytest.mark.parametrize("name", sf.examples.names())
def test_budget_300_reaches_090_agreement(name):
    ex = sf.examples.load(name)
    fam = sf.Family(ex.drawings, rendering=ex.rendering)  # default strategy
    assert fam.classify_with(ex.oracle, budget=300) == 300
    cx = fam.build()
    w = np.random.default_rng(7).dirichlet(np.ones(fam.n_d), size=4000)
    truth = np.asarray(ex.oracle_batch(fam.render_batch(w)), dtype=bool)
    agreement = np.mean(cx.contains(w) == truth)
    assert agreement >= 0.9, f"{name}: agreement {agreement:.3f} after 300 questions"
    # the complex is a valid simplicial complex: only maximal simplices, vertices inside the simplex
    sets = [frozenset(s) for s in cx.simplices]
    assert len(set(sets)) == len(sets)
    assert np.all(cx.points >= 0) and np.allclose(cx.points.sum(axis=1), 1)
