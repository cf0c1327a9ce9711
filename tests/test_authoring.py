"""Question order (Eq. 1), answers, undo, progress."""

import numpy as np
import pytest

from sfwidgets.authoring.diffusion import diffuse, neighbour_operator
from sfwidgets.authoring.questions import AuthoringState
from sfwidgets.geometry.subdivision import subdivision_level


def test_diffusion_matches_equation_one_by_hand():
    lv = subdivision_level(2, 1)  # 3 vertices + 3 midpoints
    status = np.zeros(len(lv.weights))
    vertices = np.flatnonzero(lv.numerators.max(axis=1) == 2)
    status[vertices] = [1, 1, -1]
    op = neighbour_operator(2, 1).toarray()
    v = status.copy()
    for _ in range(3):
        new = v.copy()
        for p in np.flatnonzero(status == 0):
            nbrs = np.flatnonzero(op[p])
            new[p] = np.tanh(np.mean(v[nbrs]))
        v = new
    assert np.allclose(diffuse(status, 2, 1, iterations=3), v)
    assert np.all(diffuse(status, 2, 1)[vertices] == status[vertices])


def test_diffusion_history_is_every_iteration():
    lv = subdivision_level(2, 2)
    status = np.zeros(len(lv.weights))
    status[:3] = [1, -1, 1]
    steps = diffuse(status, 2, 2, iterations=3, history=True)
    assert isinstance(steps, list) and len(steps) == 3
    for k, step in enumerate(steps, 1):
        np.testing.assert_array_equal(step, diffuse(status, 2, 2, iterations=k))
    assert not np.array_equal(steps[0], steps[1])  # copies, not one array changed in place


def test_paper_order_asks_smallest_uncertainty_first():
    st = AuthoringState(3, strategy="paper", seed=0)
    level1 = st.index.new_ids(1)
    assert set(st.next_ids(3)) == set(level1)  # all of level 1 before level 2
    for pid in level1:
        st.answer(pid, st.index.weights(pid)[0] < 0.4)
    assert st.current_level() == 2
    values = np.abs(st.values(2))
    ids = st.index.ids_of_level(2)
    order = st.open_order()
    pos = {int(p): i for i, p in enumerate(ids)}
    got = values[[pos[int(p)] for p in order]]
    assert np.all(np.diff(got) >= -1e-15)


def test_ties_are_broken_by_the_seed():
    a = AuthoringState(4, strategy="paper", seed=1).open_order()
    b = AuthoringState(4, strategy="paper", seed=1).open_order()
    c = AuthoringState(4, strategy="paper", seed=2).open_order()
    assert np.array_equal(a, b)
    assert not np.array_equal(a, c)
    assert set(a) == set(c)


def test_answer_replace_undo_and_errors():
    st = AuthoringState(3, strategy="paper")
    q = int(st.next_ids(1)[0])
    st.answer(q, True)
    st.answer(q, False)
    assert st.answers == [(q, False)]
    st.undo()
    assert st.answers == [(q, True)]
    st.undo()
    assert st.answers == []
    assert st.undo() is None
    with pytest.raises(KeyError, match="unknown question id"):
        st.answer(10**6, True)
    with pytest.raises(ValueError, match="example"):
        st.answer(0, False)
    with pytest.raises(ValueError, match="strategy"):
        AuthoringState(3, strategy="clever")
    with pytest.raises(ValueError, match="at most 6"):
        AuthoringState(7)


@pytest.mark.parametrize("strategy", ["paper", "adaptive"])
def test_undo_of_a_re_answer_restores_the_first_answer(strategy):
    """Legal, then re-answered illegal, then undone: legal again, in the status that the
    question order and the complex read (not only in `answers`), and not asked again."""
    st = AuthoringState(3, strategy=strategy)
    q = int(st.next_ids(1)[0])
    st.answer(q, True)
    legal_order = st.open_order().copy()
    st.answer(q, False)
    assert st.undo() == (q, False)
    assert st.answers == [(q, True)]
    assert st.status[q] == 1 and st.known[q] == 1
    assert q not in st.open_order()
    np.testing.assert_array_equal(st.open_order(), legal_order)
    assert st.progress()["answered"] == 1
    assert st.undo() == (q, True) and st.status[q] == 0 and q in st.open_order()


def test_progress_reports_level_and_settledness():
    st = AuthoringState(3, strategy="paper", max_level=3)
    p = st.progress()
    assert p["answered"] == 0 and p["level"] == 1 and p["unknown_in_level"] == 3
    for pid in st.index.new_ids(1):
        st.answer(pid, True)
    p = st.progress()
    assert p["level"] == 2 and p["answered"] == 3
    # all-legal neighbours: every unknown point of level 2 is settled
    assert p["settled"] == 1.0
    while len(st.next_ids(1)):
        st.answer(int(st.next_ids(1)[0]), True)
    assert st.progress()["done"]


def test_random_strategy_is_a_permutation_of_the_level():
    st = AuthoringState(3, strategy="random", seed=5)
    assert sorted(st.open_order().tolist()) == sorted(st.index.new_ids(1).tolist())


def test_build_fills_unknown_points_by_diffusion_sign():
    st = AuthoringState(3, strategy="paper", max_level=4)
    for pid in st.index.new_ids(1):
        st.answer(pid, True)
    cx = st.build()  # level 1 fully legal: the whole triangle
    assert cx.counts_by_dim() == {2: 4}
    # answer one level-2 point illegal: the complex is built on level 2 and misses it
    q = int(st.next_ids(1)[0])
    st.answer(q, False)
    cx = st.build()
    assert cx.hierarchy.level == 2
    assert not cx.contains(st.index.weights(q)[None])[0]


def test_adaptive_builds_on_max_level_from_the_surrogate():
    st = AuthoringState(3, strategy="adaptive", max_level=5)
    assert st.current_level() == st.candidate_level == 5 and st.build_level() == 5
    for pid in st.index.new_ids(1):
        st.answer(pid, True)
    cx = st.build()  # every answer legal: the surrogate calls the whole triangle legal
    assert cx.hierarchy.level == 5 and cx.counts_by_dim() == {2: 4**5}
    q = int(st.next_ids(1)[0])
    st.answer(q, False)
    cx = st.build()
    assert not cx.contains(st.index.weights(q)[None])[0]
    assert cx.counts_by_dim()[2] < 4**5


@pytest.mark.parametrize("n_d, level", [(2, 6), (3, 4), (4, 3), (6, 2)])
def test_sample_point_ids_are_stable_first_appearance_numbers(n_d, level):
    """Ids number the points level by level in the order each level lists them, first
    appearance wins (so saved answers keep their meaning); a plain dict is the reference."""
    from sfwidgets.authoring.questions import SamplePointIndex
    from sfwidgets.geometry.subdivision import subdivision_level

    index = SamplePointIndex(n_d, level)
    reference: dict[bytes, int] = {}
    for lv in range(level + 1):
        keys = subdivision_level(n_d - 1, lv).keys
        want = [reference.setdefault(row.tobytes(), len(reference)) for row in keys]
        assert index.ids_of_level(lv).tolist() == want
    assert index.n_points == len(reference)
    assert [index.level_of(i) for i in index.new_ids(level)] == [level] * len(index.new_ids(level))
