"""The "adaptive" strategy: kernel surrogate of the legal region, its questions and complex."""

import numpy as np
import pytest

import sfwidgets as sf
from sfwidgets.authoring import surrogate as S
from sfwidgets.authoring.questions import AuthoringState
from sfwidgets.geometry.subdivision import subdivision_level


def disc_rule(w):
    """Legal inside a disc around the centre of the triangle (a curved boundary)."""
    return bool(np.linalg.norm(S.embed(w)[0] - S.embed(np.full(3, 1 / 3))[0]) < 0.35)


def answer_some(st, k, rule=disc_rule):
    for _ in range(k):
        q = int(st.next_ids(1)[0])
        st.answer(q, rule(st.index.weights(q)))


def test_leave_one_out_shortcut_matches_refitting():
    rng = np.random.default_rng(3)
    w = rng.dirichlet(np.ones(3), size=25)
    x = S.embed(w)
    y = np.where(w[:, 0] > 0.3, 1.0, -1.0)
    # brute force: refit without each point, score every (length scale, ridge) of the grid
    scores = []
    for h in S.LENGTH_SCALES:
        for r in S.RIDGES:
            err = 0.0
            for i in range(len(y)):
                keep = np.arange(len(y)) != i
                k = S.rbf(x[keep], x[keep], h) + r * np.eye(len(y) - 1)
                pred = S.rbf(x[i : i + 1], x[keep], h) @ np.linalg.solve(k, y[keep])
                err += float((y[i] - pred[0]) ** 2)
            scores.append((err, h, r))
    low = min(e for e, _, _ in scores)
    expected = max((h, r) for e, h, r in scores if e <= low * (1 + S.TOLERANCE))
    assert S.tune(x, y) == pytest.approx(expected)
    assert S.tune(x, np.ones(len(y))) == (S.DEFAULT_LENGTH_SCALE, S.DEFAULT_RIDGE)  # one class: nothing to learn


def test_surrogate_interpolates_answers_and_is_unsure_far_away():
    w = np.array([[1, 0, 0], [0.5, 0.5, 0], [0.5, 0, 0.5]], dtype=float)
    sur = S.Surrogate(w, [True, False, True], length_scale=0.1, ridge=1e-6)
    assert np.allclose(np.sign(sur.mean(w)), [1, -1, 1])
    assert np.allclose(sur.mean(w), [1, -1, 1], atol=0.05)
    far = np.array([[0, 0.5, 0.5]])
    assert abs(sur.mean(far)[0]) < 0.05
    s = sur.posterior(np.vstack([w, far])).std
    assert np.all(s[:3] < 0.05) and s[3] > 0.95


def test_expected_errors_match_refitting_with_each_answer():
    from scipy.special import ndtr

    rng = np.random.default_rng(8)
    w = rng.dirichlet(np.ones(3), size=12)
    legal = w[:, 0] > 0.35
    h, r = 0.2, 1e-2
    sur = S.Surrogate(w, legal, h, r)
    grid = rng.dirichlet(np.ones(3), size=300)
    post = sur.posterior(grid)
    assert np.allclose(post.mean, sur.mean(grid))
    choices = np.array([0, 7, 150, 299])
    expected = []
    for c in grid[choices]:  # brute force: refit with the candidate answered legal, then illegal
        at_c = sur.posterior(c[None])
        f_c, s_c = at_c.mean[0], at_c.std[0]
        total = 0.0
        for answer, p in ((True, ndtr(f_c / s_c)), (False, ndtr(-f_c / s_c))):
            refit = S.Surrogate(np.vstack([w, c]), np.append(legal, answer), h, r)
            f, s = refit.mean(grid), refit.posterior(grid).std
            total += p * ndtr(-np.abs(f) / s).sum()
        expected.append(total)
    assert np.allclose(post.expected_errors(choices), expected, rtol=1e-6, atol=1e-8)


def test_the_question_asked_is_the_one_of_least_expected_error():
    from sfwidgets.authoring.questions import CHOICES, NEAR, SHORTLIST

    st = AuthoringState(3, seed=0)
    answer_some(st, 25)
    q = int(st.next_ids(1)[0])
    ids = st.index.ids_of_level(st.candidate_level)
    open_ids = ids[st.status[ids] == 0]
    sur = st.surrogate()
    w = st.index.weights(open_ids)
    near = np.argsort(np.abs(sur.mean(w)), kind="stable")[:NEAR]
    post = sur.posterior(w[near])
    choices = np.argsort((np.abs(post.mean) / post.std)[:SHORTLIST], kind="stable")[:CHOICES]
    errors = post.expected_errors(choices)
    candidates = list(open_ids[near[choices]])
    assert q in candidates
    assert errors[candidates.index(q)] <= errors.min() + 1e-9


def test_questions_are_new_candidates_and_the_examples_count_as_legal():
    st = AuthoringState(3, seed=4)
    assert st.strategy == "adaptive"
    candidates = set(st.index.ids_of_level(st.candidate_level).tolist()) - set(st.index.new_ids(0).tolist())
    asked = set()
    for _ in range(40):
        upcoming = st.next_ids(3)
        assert len(set(upcoming.tolist())) == 3
        q = int(upcoming[0])
        assert q in candidates and q not in asked
        asked.add(q)
        st.answer(q, disc_rule(st.index.weights(q)))
    # the examples (corners) are outside the disc but legal: their labels and the complex keep them
    corners = subdivision_level(2, 0).weights
    level = st.build_level()
    ids = st.index.ids_of_level(level)
    assert st.extended_labels(level)[np.isin(ids, st.index.new_ids(0))].all()
    assert st.build().contains(corners).all()


def test_questions_go_to_the_boundary():
    st = AuthoringState(3, seed=0)
    answer_some(st, 60)
    w = st.index.weights(np.array([p for p, _ in st.answers[30:]]))
    r = np.linalg.norm(S.embed(w) - S.embed(np.full(3, 1 / 3)), axis=1)
    # once the disc is found, most questions sit within a few grid steps of its rim
    assert np.mean(np.abs(r - 0.35) < 0.06) > 0.7


def test_order_is_a_function_of_the_answers_and_the_seed():
    a, b = AuthoringState(3, seed=2), AuthoringState(3, seed=2)
    answer_some(a, 35)
    for pid, legal in a.answers:  # a reload replays the answers
        b.answer(pid, legal)
    assert np.array_equal(a.next_ids(5), b.next_ids(5))
    assert np.array_equal(a.extended_labels(6), b.extended_labels(6))
    before = a.next_ids(5).copy()
    q = int(before[0])
    a.answer(q, True)
    a.undo()
    assert np.array_equal(a.next_ids(5), before)


def test_build_is_valid_and_answers_win():
    st = AuthoringState(3, seed=1, max_level=6)
    answer_some(st, 40)
    cx = st.build()
    assert cx.hierarchy.level == 6
    sets = [frozenset(s) for s in cx.simplices]
    assert len(set(sets)) == len(sets)
    assert not any(s < t for s in sets for t in sets if len(s) < 3)  # only maximal simplices
    assert np.all(cx.points >= 0) and np.allclose(cx.points.sum(axis=1), 1)
    ids = np.array([p for p, _ in st.answers])
    legal = np.array([v for _, v in st.answers])
    inside = cx.contains(st.index.weights(ids))
    assert not inside[~legal].any()  # an illegal answer is never in the complex
    lab = st.extended_labels(6)
    pos = {int(p): i for i, p in enumerate(st.index.ids_of_level(6))}
    assert np.array_equal(lab[[pos[int(p)] for p in ids]], legal)


def test_progress_and_values():
    st = AuthoringState(3, seed=0, max_level=5)
    p = st.progress()
    assert p["level"] == st.candidate_level == 5 and p["answered"] == 0
    answer_some(st, 10)
    p = st.progress()
    assert p["answered"] == 10 and p["unknown_in_level"] == p["points_in_level"] - 13
    assert p["inferred"] == p["unknown_in_level"] and 0 <= p["settled"] <= 1 and not p["done"]
    v = st.values()
    assert v.shape == (len(st.index.ids_of_level(5)),) and np.all(np.abs(v) <= 1)


# seed 0 reaches 0.969, 0.958 and 0.960 here; the floors leave room for other BLAS builds
@pytest.mark.parametrize(
    "name, budget, floor", [("glyph_y", 30, 0.95), ("glyph_guillemotright", 20, 0.94), ("hands", 40, 0.94)]
)
def test_agreement_floor_on_bundled_sets(name, budget, floor):
    ex = sf.examples.load(name)
    fam = sf.Family(ex.drawings, rendering=ex.rendering, seed=0)
    assert fam.classify_with(ex.oracle, budget=budget) == budget
    cx = fam.build()
    w = np.random.default_rng(11).dirichlet(np.ones(fam.n_d), size=3000)
    truth = np.asarray(ex.oracle_batch(fam.render_batch(w)), dtype=bool)
    assert np.mean(cx.contains(w) == truth) >= floor


def test_views_draw_a_coarser_grid_than_the_candidates_plus_every_answer():
    ex = sf.examples.load("hands")
    fam = sf.Family(ex.drawings, rendering=ex.rendering, seed=0)
    st = fam._state
    assert st.candidate_level == 7 and st.view_level() == 5
    fam.classify_with(ex.oracle, budget=15)
    ids, weights, status = fam.sample_points()
    view = st.index.ids_of_level(5)
    answered = np.array([p for p, _ in fam.answers])
    assert np.array_equal(ids, np.union1d(view, answered))
    assert len(view) == 561 and np.any(~np.isin(answered, view))  # some answers sit between view points
    assert np.array_equal(status[np.isin(ids, answered)] != 0, np.ones(len(answered), dtype=bool))
