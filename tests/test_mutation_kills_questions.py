"""Tests that kill the surviving mutants of authoring/questions.py (scripts/mutation.sh
questions): each names the mutant it kills; each was seen to fail with that mutant planted."""

from __future__ import annotations

import numpy as np
import pytest

from sfwidgets.authoring.questions import (
    BASE_LEVEL,
    QUESTION_LEAVES,
    UNIFORM_CANDIDATE_LEVEL,
    AuthoringState,
    default_max_level,
    default_uniform_level,
    hashed_tiebreak,
)
from sfwidgets.authoring.sample_points import EXTENDED_ID


def test_default_levels_of_every_size():
    """The deepest levels offered per drawing count (a family's question ids depend on them).
    Kills default_max_level__mutmut_10 (key 5 of the adaptive table renamed 6: KeyError for 5
    drawings) and default_uniform_level__mutmut_10 (level 5 for 5 drawings, 58,905 points)."""
    assert [default_max_level(n, "adaptive") for n in range(2, 7)] == [
        10,
        8,
        BASE_LEVEL[4],
        BASE_LEVEL[5],
        BASE_LEVEL[6],
    ]
    assert [default_max_level(n, "paper") for n in range(2, 7)] == [8, 6, 4, 3, 3]
    assert [default_uniform_level(n, "adaptive") for n in range(2, 7)] == [10, 8, 6, 4, 3]
    assert [default_uniform_level(n, "random") for n in range(2, 7)] == [8, 6, 4, 3, 3]


def splitmix64(x: int) -> int:
    """SplitMix64's finaliser in Python integers (an independent statement of the hash)."""
    mask = (1 << 64) - 1
    z = x & mask
    z = ((z ^ (z >> 30)) * 0xBF58476D1CE4E5B9) & mask
    z = ((z ^ (z >> 27)) * 0x94D049BB133111EB) & mask
    return z ^ (z >> 31)


def test_hashed_tiebreak_is_splitmix64():
    """The seeded order of ties is splitmix64 of id + seed * golden gamma, top 53 bits (kills
    hashed_tiebreak__mutmut_10/20/30/40: `/` for `*`, a None constant, the last xor-shift or
    the 2**53 divisor changed)."""
    ids = np.array([0, 1, 7, 12345, EXTENDED_ID + 99, (1 << 63) + 5], dtype=np.uint64)
    for seed in (0, 1, 2024):
        want = [(splitmix64(int(i) + seed * 0x9E3779B97F4A7C15) >> 11) / float(1 << 53) for i in ids]
        assert hashed_tiebreak(ids, seed).tolist() == want


def test_a_bad_seed_is_named():
    """kills AuthoringState.__init____mutmut_20 (check_seed(None, ...): the message named no argument)."""
    with pytest.raises(ValueError, match="^seed must"):
        AuthoringState(3, seed=-1)


def test_status_of_extended_ids():
    """Answers at points between grid points (extended ids, 4 to 6 drawings) are looked up by
    id among the others; an unanswered extended id is 0. Kills status_of__mutmut_20 (no sorted
    keys), _30 (the grid ids looked up instead), _40 (a position past the end) and _50 (`!=`)."""
    st = AuthoringState(4, strategy="adaptive", seed=0)
    bits = st.index.bits
    # three points off every grid level: numerators over 2**bits with an odd entry
    num = np.array([[1, 3, 5, (1 << bits) - 9], [3, 3, 3, (1 << bits) - 9], [5, 1, 1, (1 << bits) - 7]])
    ext = st.index.ids_of_numerators(num)
    assert (ext >= EXTENDED_ID).all()
    st.answer(int(ext[0]), True)
    st.answer(int(ext[2]), False)
    grid = st.index.new_ids(1)[0]
    st.answer(int(grid), False)
    query = np.array([ext[0], ext[1], ext[2], grid, 0, ext[2] + 1])
    assert st.status_of(query).tolist() == [1, 0, -1, -1, 1, 0]
    assert st.status_of(query[::-1]).tolist() == [0, 1, -1, -1, 0, 1]


def test_adaptive_values_are_the_answers_and_the_clipped_surrogate():
    """ "adaptive" values: +1 / -1 at answered points, the surrogate's mean clipped to [-1, 1]
    elsewhere. Kills values__mutmut_20 (clipped to [+1, 1]: every unknown point 1) and _30
    (`status != 1`: legal answers replaced by f)."""
    st = AuthoringState(3, strategy="adaptive", seed=0, max_level=3)
    ids = st.index.ids_of_level(3)
    st.answer(int(st.index.new_ids(2)[0]), True)
    st.answer(int(st.index.new_ids(3)[0]), False)
    v = st.values(3)
    status = st.status_of(ids)
    np.testing.assert_array_equal(v[status != 0], status[status != 0])
    free = v[status == 0]
    f = st.surrogate().mean(st.index.weights(ids[status == 0]))
    np.testing.assert_allclose(free, np.clip(f, -1, 1))
    assert (free < 1).any() and (free > -1).all()


def test_adaptive_with_every_candidate_answered_asks_nothing():
    """kills _surrogate_order__mutmut_20 (np.zeros(dtype=...) without a shape: a TypeError when
    no candidate is left)."""
    st = AuthoringState(2, strategy="adaptive", seed=0, max_level=1)
    for pid in st.next_ids(10):
        st.answer(int(pid), True)
    assert st.next_ids(5).tolist() == []


def test_four_drawings_adaptive_asks_between_grid_points():
    """ "adaptive" with 4 drawings builds on a refined mesh (kills __init____mutmut_90: refined
    only from 5 drawings, so 4 asked on the uniform level only)."""
    st = AuthoringState(4, strategy="adaptive", seed=0)
    assert st.refined and (st.open_order() >= EXTENDED_ID).any()
    assert not (AuthoringState(3, strategy="adaptive", seed=0).open_order() >= EXTENDED_ID).any()


def _four_drawings_answered():
    st = AuthoringState(4, strategy="adaptive", seed=0)
    for _ in range(3):
        for pid in st.next_ids(4):
            st.answer(int(pid), bool(st.index.weights(int(pid))[0] > 0.3))
    return st


def test_a_refined_mesh_grown_from_a_smaller_one_is_the_fresh_one():
    """`refined_mesh` goes on from the mesh of a smaller budget (the questions' mesh) and gives
    what a fresh refinement gives: the same leaves, and the id and value of each mesh point, one
    per point. Kills refined_mesh__mutmut_60 (the smaller mesh's labels not passed on: every one of
    its points was labelled again and appended, so ids and values no longer lined up with the
    points, 592 for 427)."""
    grown = _four_drawings_answered()
    grown.refined_mesh(500)
    mesh, ids, f = grown.refined_mesh(2000)
    fresh_mesh, fresh_ids, fresh_f = _four_drawings_answered().refined_mesh(2000)
    assert len(ids) == len(f) == len(mesh.codes)
    np.testing.assert_array_equal(ids, grown.index.ids_of_numerators(mesh.numerators))
    np.testing.assert_array_equal(mesh.leaves, fresh_mesh.leaves)
    np.testing.assert_array_equal(ids, fresh_ids)
    np.testing.assert_array_equal(f, fresh_f)


def test_refined_questions_include_every_leaf_centre():
    """4 drawings, "adaptive": the open questions include the centre of every leaf of the
    questions' mesh (rounded to the id grid; most mesh points lie on faces of the simplex, the
    centres inside). Kills _refined_candidates__mutmut_30 (the rounding fix written into the
    wrong column: the centres' last two weights swapped), and _10 and _50 (a crash whenever there
    are candidates)."""
    st = _four_drawings_answered()
    mesh, _, _ = st.refined_mesh(QUESTION_LEAVES[4])
    centre = np.rint(mesh.numerators[mesh.leaves].mean(axis=1)).astype(np.int64)
    centre[:, -1] = (1 << mesh.bits) - centre[:, :-1].sum(axis=1)
    ids = st.index.ids_of_numerators(centre)
    unanswered = ids[st.status_of(ids) == 0]
    assert len(unanswered) > 1000
    assert np.isin(unanswered, st.open_order()).all()


def test_uniform_levels_ask_the_grid_of_the_uniform_candidate_level():
    """`use_uniform_levels` (a family joining a union) leaves the refined mesh: the questions are
    the unanswered points of the uniform candidate level (refused once a question between grid
    points is answered). Kills use_uniform_levels__mutmut_10
    (`min(None, ...)`: a TypeError)."""
    with pytest.raises(ValueError, match="answers are at points between grid points"):
        _four_drawings_answered().use_uniform_levels()
    st = AuthoringState(4, strategy="adaptive", seed=0)
    st.use_uniform_levels()
    for pid in st.next_ids(3):
        st.answer(int(pid), True)
    level = min(UNIFORM_CANDIDATE_LEVEL[4], st.max_level)
    assert not st.refined and st.candidate_level == level
    grid = st.index.ids_of_level(level)
    assert sorted(st.open_order().tolist()) == sorted(grid[st.status_of(grid) == 0].tolist())
