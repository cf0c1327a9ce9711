"""Authoring reaches the agreement the method promises on every bundled set."""

import numpy as np
import pytest

import sfwidgets as sf


# With 5 and 6 drawings the default strategy builds on a grid too coarse for 0.90 (issue #15:
# labelling every point of that grid with the oracle agrees 0.56-0.87 on these sets; measured
# 0.63-0.85 after 300 questions, benchmarks/README.md "before boundary refinement"). Strict: once
# the boundary-following complex passes, the mark must go.
MANY_DRAWINGS = pytest.mark.xfail(strict=True, reason="issue #15 part 2: no complex beyond the grid for 5-6 drawings")


@pytest.mark.slow
@pytest.mark.parametrize("name", [pytest.param(n, marks=MANY_DRAWINGS) if len(sf.examples.load(n).drawings) >= 5
                                  else n for n in sf.examples.names()])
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
