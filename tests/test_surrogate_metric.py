"""The surrogate's metric between the drawings weights blend, and its choice by leave-one-out."""

import numpy as np
import pytest

from sfwidgets.authoring import surrogate as S
from sfwidgets.authoring.metric import drawing_embedding
from sfwidgets.authoring.questions import AuthoringState


def blend(points, w):
    return np.einsum("kn,nij->kij", w, points).reshape(len(w), -1)


def pair_distances(x):
    """Every pairwise distance (exact differences: no cancellation near 0)."""
    return np.linalg.norm(x[:, None, :] - x[None, :, :], axis=2)


def test_drawing_embedding_measures_the_blended_drawings():
    rng = np.random.default_rng(5)
    points = rng.normal(size=(4, 7, 2)) + 3.0
    w = rng.dirichlet(np.ones(4), size=12)
    drawn = pair_distances(blend(points, w))
    examples = pair_distances(points.reshape(4, -1))[np.triu_indices(4, 1)]
    rms = np.sqrt(np.mean(examples**2))
    e = drawing_embedding(points)
    assert np.allclose(pair_distances(w @ e), drawn / rms)
    assert np.sqrt(np.mean(pair_distances(e)[np.triu_indices(4, 1)] ** 2)) == pytest.approx(1.0)  # unit RMS edge
    regular = pair_distances(S.embed(w))
    assert np.allclose(pair_distances(w @ drawing_embedding(points, 1.0)), regular)
    mixed = pair_distances(w @ drawing_embedding(points, 0.25))
    assert np.allclose(mixed**2, 0.75 * (drawn / rms) ** 2 + 0.25 * regular**2)
    # scale-free (tiny drawings too), and two drawings are a unit segment
    assert np.allclose(drawing_embedding(points * 1e-3), e)
    pair = drawing_embedding(points[:2])
    assert np.linalg.norm(pair[0] - pair[1]) == pytest.approx(1.0)
    # the embedding is what `embed` and the surrogate use with a basis
    assert np.allclose(S.embed(w, e), w @ e)
    sur = S.Surrogate(w, w[:, 0] > 0.3, 0.3, 1e-2, basis=e)
    direct = S.rbf(w[:3] @ e, w @ e, 0.3) @ sur.alpha
    assert np.allclose(sur.mean(w[:3]), direct)
    assert np.allclose(sur.posterior(w[:3]).mean, direct)


def test_drawing_embedding_refuses_what_has_no_metric():
    points = np.ones((3, 5, 2))
    with pytest.raises(ValueError, match="all the same"):
        drawing_embedding(points)
    with pytest.raises(ValueError, match=r"mix must be in \[0, 1\], got 1.5"):
        drawing_embedding(np.random.default_rng(0).normal(size=(3, 5, 2)), 1.5)
    with pytest.raises(ValueError, match="at least 2"):
        drawing_embedding(np.ones((1, 5, 2)))


def near_twins():
    """Drawings 0 and 1 nearly the same, drawing 2 far: the drawings' metric all but merges 0 and 1."""
    base = np.random.default_rng(2).normal(size=(6, 2))
    return np.stack([base, base + 1e-3, base + 2.0])


def test_leave_one_out_picks_the_metric_the_labels_follow():
    points = near_twins()
    bases = [None, drawing_embedding(points)]
    w = np.random.default_rng(4).dirichlet(np.ones(3), size=80)
    # a rule on the drawing (it sees w0 + w1 only): the drawings' metric fits it
    on_drawing = np.where(w[:, 0] + w[:, 1] > 0.55, 1.0, -1.0)
    assert S.choose_basis(w, on_drawing, bases) == 1
    # a rule on w0 against w1, which the drawings cannot tell apart: the weights' metric
    on_weights = np.where(w[:, 0] > w[:, 1], 1.0, -1.0)
    assert S.choose_basis(w, on_weights, bases) == 0
    assert S.choose_basis(w, on_drawing, bases[:1]) == 0
    assert S.choose_basis(w, np.ones(len(w)), bases) == 0  # one class: nothing to learn, the first


def test_authoring_fits_the_chosen_metric_and_fixes_it_after_basis_answers(monkeypatch):
    from sfwidgets.authoring import questions

    monkeypatch.setattr(questions, "BASIS_ANSWERS", 30)
    points = np.concatenate([near_twins(), np.random.default_rng(3).normal(size=(1, 6, 2)) * 3], axis=0)
    st = AuthoringState(4, seed=0)
    assert st.bases == [None]  # the regular simplex only, by default
    st.bases = [None, drawing_embedding(points)]
    rng = np.random.default_rng(6)
    pool = rng.permutation(st.index.ids_of_level(st.max_level)[10:])[:70]
    w = st.index.weights(pool)
    # 30 answers by a rule on the drawing, then 40 by one the drawings cannot see (w0 against w1)
    legal = np.concatenate([w[:30, 0] + w[:30, 1] > 0.5, w[30:, 0] > w[30:, 1]])
    for pid, v in zip(pool, legal):
        st.answer(int(pid), bool(v))
    x = np.concatenate([st.index.weights(st.index.new_ids(0)), w])
    y = np.concatenate([np.ones(4), np.where(legal, 1.0, -1.0)])
    assert S.choose_basis(x[:34], y[:34], st.bases) == 1
    assert S.choose_basis(x, y, st.bases) == 0  # all answers would choose the weights' metric
    sur = st.surrogate()
    assert sur.basis is st.bases[1]  # chosen on the first 30 answers, then fixed
    assert (sur.length_scale, sur.ridge) == S.tune(x @ st.bases[1], y)
    assert np.allclose(sur.mean(w[:5]), S.Surrogate(x, y > 0, sur.length_scale, sur.ridge, st.bases[1]).mean(w[:5]))


def test_three_points_of_both_labels_are_enough_to_tune():
    """Leave-one-out tunes from 3 labelled points on (fewer, or one label, keep the defaults)."""
    x = S.embed(np.array([[1.0, 0, 0], [0.6, 0.4, 0], [0.2, 0.4, 0.4]]))
    y = np.array([1.0, 1.0, -1.0])
    tuned = S.tune(x, y)
    assert tuned != (S.DEFAULT_LENGTH_SCALE, S.DEFAULT_RIDGE)
    assert S.tune(x[:2], y[:2]) == (S.DEFAULT_LENGTH_SCALE, S.DEFAULT_RIDGE)
