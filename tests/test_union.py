"""UnionFamily: nine drawings authored as four subsets, merged into one valid complex."""

from __future__ import annotations

import networkx as nx
import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import sfwidgets as sf
from sfwidgets.authoring.reconstruction import reconstruct
from sfwidgets.composite import UnionFamily, complex_at_level, merge_complexes, propose_subsets
from sfwidgets.examples.oracles import CurveRule
from sfwidgets.geometry.subdivision import subdivision_level
from sfwidgets.ops import ImageSpace, project
from sfwidgets.ops import sample as sample_complex

SUBSETS = [(0, 1, 2, 3), (2, 3, 4, 5), (4, 5, 6, 7), (0, 6, 7, 8)]
FISH = (
    np.array(
        [
            [0, 2.2],
            [0.7, 1.0],
            [0.8, -0.4],
            [0.4, -1.3],
            [0.9, -2.2],
            [0, -1.7],
            [-0.9, -2.2],
            [-0.4, -1.3],
            [-0.8, -0.4],
            [-0.7, 1.0],
        ]
    )
    * 12.0
)
TAIL = [4, 5, 6]


def fish_ring(n: int = 9, radius: float = 100.0, rock: float = 66.0) -> list[sf.Drawing]:
    """A fish swimming once around a rock, wagging its tail: drawing i at angle 2 pi i / n."""
    a = np.linspace(0, 2 * np.pi, 14, endpoint=False)
    rk = np.c_[np.cos(a), np.sin(a)] * rock * (1 + 0.06 * np.cos(3 * a))[:, None]
    out = []
    for i in range(n):
        t = 2 * np.pi * i / n
        body = FISH.copy()
        body[TAIL, 0] += 6.0 * np.cos(2.2 * i)
        rot = np.array([[np.cos(t), -np.sin(t)], [np.sin(t), np.cos(t)]])
        out.append(
            sf.Drawing(
                [rk, (body + [radius, 0.0]) @ rot.T],
                closed=[True, True],
                style=[{"fill": "#9aa5b1", "stroke": "#56606b"}, {"fill": "#f4a340", "stroke": "#8a4b00"}],
            )
        )
    return out


RULE = CurveRule(counts=(14, 10), closed=(True, True), simple=(1,), apart=((0, 1),))
DRAWINGS = fish_ring()
E = np.eye(9)
LEVEL = 3  # deepest subdivision level of the subsets: keeps the union small enough for brute-force checks


def make(**kwargs):
    kwargs.setdefault("subsets", SUBSETS)
    kwargs.setdefault("max_level", LEVEL)
    return UnionFamily(DRAWINGS, **kwargs)


@pytest.fixture(scope="module")
def union():
    u = make(oracle=RULE.check)
    u.classify_with(budget=90)
    u.build()
    return u


def carriers(cx, W, tol=1e-9, simplices=None):
    """For each row of W: the set of carrier faces (vertices with positive coordinate) over
    every simplex of cx (or of `simplices`) that contains it. A valid complex gives exactly one."""
    out = [set() for _ in range(len(W))]
    pool = np.arange(len(cx)) if simplices is None else np.asarray(simplices, dtype=np.int64)
    Wa = np.concatenate([W, np.ones((len(W), 1))], axis=1)
    for k in np.unique(cx.sizes[pool]):
        idx = pool[cx.sizes[pool] == k]
        V = cx.points[cx.simplex_array[idx, :k]]  # (s, k, n)
        A = np.concatenate([np.swapaxes(V, 1, 2), np.ones((len(idx), 1, k))], axis=1)  # (s, n+1, k)
        Ap = np.linalg.pinv(A)  # (s, k, n+1)
        step = max(1, 2_000_000 // (len(idx) * A.shape[1] * k))
        for start in range(0, len(W), step):
            Q = Wa[start : start + step]
            lam = np.einsum("skn,qn->qsk", Ap, Q)
            resid = np.abs(np.einsum("snk,qsk->qsn", A, lam) - Q[:, None, :]).max(axis=2)
            hit = (lam.min(axis=2) >= -tol) & (resid <= tol)
            for q, j in zip(*np.nonzero(hit)):
                verts = cx.simplex_array[idx[j], :k]
                out[start + q].add(frozenset(verts[lam[q, j] > tol].tolist()))
    return out


def face_checks(cx, subsets, rng, per=2, limit=400):
    """(points, simplices to test them against) for every face shared by two subsets: random
    points in the parts of cx's simplices on that face, and the simplices with a vertex on it
    (the only ones that can contain a point of the face)."""
    checks = []
    for a in range(len(subsets)):
        for b in range(a + 1, len(subsets)):
            shared = sorted(set(subsets[a]) & set(subsets[b]))
            if not shared:
                continue
            outside = np.setdiff1d(np.arange(cx.n_d), shared)
            on = ~np.any(cx.points[:, outside] > 0, axis=1)
            faces = [[v for v in s if on[v]] for s in cx.simplices]
            touching = [j for j, f in enumerate(faces) if f]
            if not touching:
                continue
            pick = rng.permutation(touching)[:limit]
            pts = np.concatenate([rng.dirichlet(np.ones(len(faces[j])), size=per) @ cx.points[faces[j]] for j in pick])
            checks.append((pts, touching))
    return checks


def assert_valid_union(merged, subsets, rng, interior=50):
    cx = merged.complex
    assert len(np.unique(merged.keys, axis=0)) == cx.n_vertices
    np.testing.assert_array_equal(merged.keys / 2.0**24, cx.points)
    sets = [frozenset(s) for s in cx.simplices]
    assert len(set(sets)) == len(sets)
    by_vertex = {}
    for j, s in enumerate(sets):
        for v in s:
            by_vertex.setdefault(v, []).append(j)
    for j, s in enumerate(sets):  # maximal: no simplex is a face of another
        others = set.intersection(*(set(by_vertex[v]) for v in s)) - {j}
        assert not others, f"simplex {cx.simplices[j]} lies in simplices {sorted(others)}"
    for W, pool in face_checks(cx, subsets, rng):
        bad = [i for i, c in enumerate(carriers(cx, W, simplices=pool)) if len(c) != 1]
        assert not bad, f"{len(bad)} points on a shared face lie in simplices meeting in no common face: {W[bad[0]]}"
    js = rng.permutation(len(cx))[:interior]
    W = np.concatenate([cx.simplex_points(j).mean(axis=0, keepdims=True) for j in js])
    assert all(len(c) == 1 for c in carriers(cx, W))


# ---------------------------------------------------------------------- authoring
def test_subsets_are_families_and_questions_name_their_subset():
    u = make(subsets=[(3, 2, 1, 0), (2, 3, 4, 5), (4, 5, 6, 7), (8, 7, 6, 0)])
    assert u.subsets == SUBSETS and len(u.families) == 4 and u.n_d == 9
    assert all(isinstance(f, sf.Family) and f.n_d == 4 for f in u.families)
    q = u.next_question()
    sub = u.subsets[q.subset]
    assert q.weights.shape == (9,) and np.all(q.weights[np.setdiff1d(np.arange(9), sub)] == 0)
    np.testing.assert_array_equal(q.weights[list(sub)], q.subset_weights)
    np.testing.assert_allclose(q.drawing.points, u.render(q.weights).points)
    np.testing.assert_allclose(q.drawing.points, u.families[q.subset].question(q.subset_id).drawing.points)
    assert u.question(q.id).subset_id == q.subset_id and u.question(q.id).subset == q.subset
    with pytest.raises(KeyError, match="unknown question id"):
        u.answer(u.n_questions, True)


def _shared_edge_question(u, s, a, b):
    """The id (in subset s) of the midpoint of drawings a and b."""
    ids, W, _ = u.families[s].sample_points(1)
    target = np.zeros(9)
    target[[a, b]] = 0.5
    hit = [int(i) for i, w in zip(ids, W) if np.array_equal(u.embed(s, w), target)]
    assert len(hit) == 1
    return hit[0]


def test_an_answer_on_a_shared_face_is_given_to_every_subset_and_undone_with_it():
    u = make()
    q0 = _shared_edge_question(u, 0, 2, 3)
    q1 = _shared_edge_question(u, 1, 2, 3)
    u.answer(int(u._offsets[0]) + q0, False)
    assert dict(u.families[0].answers) == {q0: False} and dict(u.families[1].answers) == {q1: False}
    assert u.families[2].answers == [] and u.families[3].answers == []
    assert sorted(u.answers) == sorted([(int(u._offsets[0]) + q0, False), (int(u._offsets[1]) + q1, False)])
    assert u.undo() == (int(u._offsets[0]) + q0, False)
    assert u.families[0].answers == [] and u.families[1].answers == []
    # a point inside one subset only is not copied
    q = _shared_edge_question(u, 0, 0, 1)
    u.answer(int(u._offsets[0]) + q, True)
    assert [len(f.answers) for f in u.families] == [1, 0, 0, 0]
    off = make(share_answers=False)
    off.answer(int(off._offsets[0]) + q0, False)
    assert [len(f.answers) for f in off.families] == [1, 0, 0, 0]


def test_orders_and_direct_member_answers():
    rr = make(order="round_robin", share_answers=False)
    seen = []
    for _ in range(8):
        q = rr.next_question()
        seen.append(q.subset)
        rr.answer(q.id, bool(RULE.check(q.drawing)))
    assert seen == [0, 1, 2, 3, 0, 1, 2, 3]
    ls = make()
    for _ in range(12):
        q = ls.next_question()
        levels = [f.progress()["level"] for f in ls.families]
        assert levels[q.subset] == min(levels)
        ls.answer(q.id, bool(RULE.check(q.drawing)))
    # answering a subset directly (e.g. from a carousel over one subset) is seen by the union
    before, n_before = ls.answers_version, len(ls.answers)
    last = q.subset  # the subset of the last answer given through the union
    fq = ls.families[last].next_question()
    ls.families[last].answer(fq.id, True)
    assert ls.answers_version > before and (int(ls._offsets[last]) + fq.id, True) in ls.answers
    with pytest.raises(RuntimeError, match="answered directly"):
        ls.undo()
    assert len(ls.answers) == n_before + 1  # nothing was undone
    ls.families[last].undo()
    assert ls.undo() is not None and len(ls.answers) < n_before
    with pytest.raises(ValueError, match="unknown order"):
        make(order="random")


def test_the_union_complex_is_valid(union):
    assert union.level == max(f.complex.hierarchy.level for f in union.families)
    cx = union.complex
    assert cx.n_d == 9 and cx.hierarchy is None
    for i in range(9):  # every example is one vertex, shared by the subsets that have it
        rows = np.flatnonzero(np.all(cx.points == E[i], axis=1))
        assert len(rows) == 1
        owners = np.flatnonzero(union.merged.vertex_subsets[rows[0]])
        assert sorted(owners.tolist()) == [s for s, sub in enumerate(SUBSETS) if i in sub]
    shared_edge = np.zeros(9)
    shared_edge[[2, 3]] = 0.5
    row = np.flatnonzero(np.all(cx.points == shared_edge, axis=1))
    assert len(row) == 1 and union.merged.vertex_subsets[row[0]].tolist() == [True, True, False, False]
    assert cx.n_components() == 1
    assert_valid_union(union.merged, SUBSETS, np.random.default_rng(0))
    # the union is exactly the union of the subsets' complexes at the build level
    rng = np.random.default_rng(1)
    for s, fam in enumerate(union.families):
        sub_cx = complex_at_level(fam, union.level)
        W = sample_complex(sub_cx, 200, rng)
        assert union.contains(union.embed(s, W)).all()
    W = union.sample(400, seed=5)
    in_some = np.zeros(len(W), dtype=bool)
    for s, fam in enumerate(union.families):
        sub = list(SUBSETS[s])
        local = W[:, sub]
        on = np.abs(local.sum(axis=1) - 1) < 1e-12
        in_some[on] |= complex_at_level(fam, union.level).contains(local[on] / local[on].sum(axis=1, keepdims=True))
    assert in_some.all()


def test_subsets_at_different_levels_are_lifted_to_one_level():
    u = make(strategy="paper", max_level=3, share_answers=False)
    u.families[0].classify_with(RULE.check, budget=10)  # subset 0 reaches level 2, the others stay at 1
    u.build()
    levels = [f.complex.hierarchy.level for f in u.families]
    assert levels[0] == 2 and levels[1:] == [1, 1, 1] and u.level == 2
    assert all(p.hierarchy.level == 2 for p in u.complex.parts)
    assert_valid_union(u.merged, SUBSETS, np.random.default_rng(3))
    assert u.complex.n_components() == 1


def test_merging_subsets_built_at_different_levels_is_caught_by_the_check():
    """The validity check can fail: the same region at levels 1 and 2 on a shared edge does not conform."""
    d = 2
    lv1, lv2 = subdivision_level(d, 1), subdivision_level(d, 2)
    a = reconstruct(np.ones(len(lv1.numerators), dtype=bool), d, 1)
    b = reconstruct(np.ones(len(lv2.numerators), dtype=bool), d, 2)
    merged = merge_complexes([a, b], [(0, 1, 2), (1, 2, 3)], 4)
    W, pool = face_checks(merged.complex, [(0, 1, 2), (1, 2, 3)], np.random.default_rng(0))[0]
    assert any(len(c) > 1 for c in carriers(merged.complex, W, simplices=pool))
    good = merge_complexes([b, b], [(0, 1, 2), (1, 2, 3)], 4)
    assert_valid_union(good, [(0, 1, 2), (1, 2, 3)], np.random.default_rng(0))


def _embed(local, s, n):
    out = np.zeros((len(local), n))
    out[:, list(s)] = local
    return out


@st.composite
def labelled_subsets(draw):
    n = draw(st.integers(4, 7))
    level = draw(st.integers(1, 2))
    k = draw(st.integers(2, 4))
    subsets = [
        tuple(sorted(draw(st.sets(st.integers(0, n - 1), min_size=2, max_size=k))))
        for _ in range(draw(st.integers(2, 4)))
    ]
    labels = []
    for s in subsets:
        lv = subdivision_level(len(s) - 1, level)
        lab = np.array(draw(st.lists(st.booleans(), min_size=len(lv.numerators), max_size=len(lv.numerators))))
        lab[np.flatnonzero(lv.numerators.max(axis=1) == lv.scale)] = True  # the examples are legal
        labels.append(lab)
    return n, level, subsets, labels


@settings(max_examples=25, deadline=None, suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large])
@given(labelled_subsets(), st.integers(0, 2**31 - 1))
def test_merge_of_random_subset_complexes_is_a_valid_complex_equal_to_their_union(case, seed):
    n, level, subsets, labels = case
    parts = [reconstruct(lab, len(s) - 1, level) for s, lab in zip(subsets, labels)]
    merged = merge_complexes(parts, subsets, n)
    rng = np.random.default_rng(seed)
    assert_valid_union(merged, subsets, rng)
    cx = merged.complex
    for s, part in zip(subsets, parts):
        W = np.zeros((60, n))
        W[:, list(s)] = (
            sample_complex(part, 60, rng)
            if part.volumes.max() > 0
            else part.points[rng.integers(part.n_vertices, size=60)]
        )
        assert cx.contains(W).all()
    # point location through the subsets' grids agrees with a search over every simplex
    plain = sf.SimplicialComplex(cx.points, cx.simplices)
    W = np.concatenate([_embed(rng.dirichlet(np.ones(len(s)) * 0.5, size=40), s, n) for s in subsets])
    # weights within 1e-7 of a face are put on it: there the two methods' boundary tolerances
    # (local leaf coordinates against weight-space distance) legitimately differ
    W = np.where(W < 1e-7, 0.0, W)
    W /= W.sum(axis=1, keepdims=True)
    W = np.concatenate(
        [W, cx.points, np.stack([rng.dirichlet(np.ones(k)) @ cx.simplex_points(j) for j, k in enumerate(cx.sizes)])]
    )
    found, local = cx.locate(W)
    np.testing.assert_array_equal(found >= 0, plain.contains(W))
    hit = found >= 0
    recon = np.einsum(
        "qk,qkn->qn",
        np.nan_to_num(local[hit]),
        np.where((cx.simplex_array[found[hit]] >= 0)[..., None], cx.points[cx.simplex_array[found[hit]]], 0.0),
    )
    np.testing.assert_allclose(recon, W[hit], atol=1e-9)
    for j in rng.integers(len(cx), size=min(len(cx), 20)):
        w = rng.dirichlet(np.ones(cx.sizes[j])) @ cx.simplex_points(j)
        ok = False
        for s, part in zip(subsets, parts):
            outside = np.setdiff1d(np.arange(n), s)
            if not np.any(w[outside] > 1e-12):
                ok |= bool(part.contains(w[list(s)][None])[0])
        assert ok


# ---------------------------------------------------------------------- operations on the union
def test_render_and_sample(union):
    w = np.full(9, 1 / 9)
    np.testing.assert_allclose(union.render(w).points, np.mean([d.points for d in DRAWINGS], axis=0), atol=1e-9)
    W = union.sample(300, seed=2)
    assert W.shape == (300, 9) and union.contains(W).all()
    simplex, _ = union.complex.locate(W)
    assert set(union.merged.simplex_subset[simplex].tolist()) == {0, 1, 2, 3}
    np.testing.assert_array_equal(W, union.sample(300, seed=2))
    near = union.sample(50, seed=3, near=E[4], spread=0.05)
    assert union.contains(near).all() and near[:, 4].mean() > 0.5


def test_morph_between_subsets_goes_through_shared_faces(union):
    res = union.morph_result(E[1], E[5], steps=30)
    W = res.weights
    np.testing.assert_array_equal(W[0], E[1])
    np.testing.assert_array_equal(W[-1], E[5])
    assert union.contains(W).all()
    assert all(union.subsets_of(w) for w in W)  # every row in some subset's simplex
    assert {s for w in W for s in union.subsets_of(w)} >= {0, 1}
    path = union.complex.points[res.path_vertices]
    assert any(union.subsets_of(p) == [0, 1] for p in path)  # the graph path visits the shared edge (2, 3)
    assert res.shortened_length <= res.dijkstra_length + 1e-9


def test_projection_is_the_best_over_the_subsets(union):
    rng = np.random.default_rng(4)
    pts = np.stack([d.points for d in DRAWINGS])
    for _ in range(4):
        K = np.einsum("d,dnc->nc", rng.dirichlet(np.ones(9) * 0.3), pts) + rng.normal(size=pts.shape[1:]) * 3
        got = union.project(K)  # branch and bound in every subset
        brute = union.project(K, method="brute")  # every simplex of the merged complex
        assert union.contains(got.weights[None])[0] and union.contains(brute.weights[None])[0]
        assert got.distance == pytest.approx(brute.distance, rel=1e-9)
        np.testing.assert_allclose(got.drawing.points, brute.drawing.points, atol=1e-6)
        per_subset = []
        for fam in union.families:
            space = ImageSpace(complex_at_level(fam, union.level), fam.rendering, fam.example_params)
            per_subset.append(project(space, K, method="brute").distance)
        assert got.distance == pytest.approx(min(per_subset), rel=1e-9)
        W = union.sample(300, seed=7)
        assert got.distance <= np.linalg.norm(union.render_batch(W) - K, axis=(1, 2)).min() + 1e-9
    assert union.project(DRAWINGS[6]).distance == pytest.approx(0.0, abs=1e-9)
    with pytest.raises(ValueError, match="method"):
        union.project(DRAWINGS[6], method="bnb")


def test_tug_crosses_a_shared_face(union):
    start = 0.5 * E[1] + 0.5 * E[2]  # only subset 0 has drawings 1 and 2
    assert union.subsets_of(start) == [0]
    nose = 14  # the fish (curve 1) follows the rock's 14 points
    target = DRAWINGS[4].points[nose]  # where drawing 4 (subsets 1 and 2) has the nose
    res = union.tug_result(start, nose, target, max_iter=200)
    assert union.contains(res.weights[None])[0]
    assert 1 in union.subsets_of(res.weights) and 0 not in union.subsets_of(res.weights)
    assert res.distance < 1e-6 * np.ptp(union.example_points)
    assert np.all(np.diff(res.distances) <= 1e-9)
    np.testing.assert_allclose(union.render(res.weights).points[nose], target, atol=1e-6)
    assert union.tug(start, nose, target, max_iter=200).shape == (9,)


def test_widget_traits_and_current(union):
    assert union.complex_version >= 1
    union.current = E[3]
    assert union.current.shape == (9,)
    with pytest.raises(Exception, match="convex"):
        union.current = np.full(9, 0.5)


def test_agreement_is_that_of_the_subsets(union):
    got = union.agreement(n=2000, batch=RULE.check_batch)
    per_subset = [f.agreement(n=2000, batch=RULE.check_batch) for f in union.families]
    assert got > 0.7 and got == pytest.approx(np.mean(per_subset), abs=0.05)


def test_union_scores_hold_agreement_and_balanced_accuracy(union):
    s = union.scores(n=2000, batch=RULE.check_batch)
    assert s.agreement == union.agreement(n=2000, batch=RULE.check_batch)
    assert s.balanced_accuracy == union.balanced_accuracy(n=2000, batch=RULE.check_batch)
    assert s.n_legal + s.n_illegal == 2000 // len(union.subsets) * len(union.subsets)
    assert min(s.legal_recall, s.illegal_recall) <= s.balanced_accuracy <= max(s.legal_recall, s.illegal_recall)


def test_intrinsic_rendering_needs_every_subset_on_the_unions_angle_branch():
    five = UnionFamily(DRAWINGS[:5], subsets=[(0, 1, 2), (2, 3, 4)], rendering="intrinsic", max_level=2)
    w = np.array([0.2, 0.5, 0.3])
    np.testing.assert_allclose(five.render(five.embed(1, w)).points, five.families[1].render(w).points, atol=1e-9)
    with pytest.raises(ValueError, match="different branch"):
        make(rendering="intrinsic")  # the fish turns a full circle: subset (4, 5, 6, 7) unwraps elsewhere


def test_bad_input():
    with pytest.raises(ValueError, match="2 to 6"):
        UnionFamily(DRAWINGS, subsets=[tuple(range(7)), (6, 7, 8)])
    with pytest.raises(ValueError, match=r"drawings \[8\] are in no subset"):
        UnionFamily(DRAWINGS, subsets=[(0, 1, 2, 3), (3, 4, 5, 6, 7)])
    with pytest.raises(ValueError, match="lies inside subset"):
        UnionFamily(DRAWINGS, subsets=[(0, 1, 2, 3), (1, 2), (3, 4, 5, 6, 7, 8)])
    with pytest.raises(ValueError, match="twice"):
        UnionFamily(DRAWINGS, subsets=[(0, 1, 1), (1, 2, 3, 4, 5, 6), (6, 7, 8)])
    odd = DRAWINGS[:8] + [sf.Drawing([DRAWINGS[8].curves[1]], closed=[True])]
    with pytest.raises(ValueError, match="drawing 8 is not registered"):
        UnionFamily(odd, subsets=SUBSETS)
    with pytest.raises(TypeError, match="unexpected keyword"):
        make(colour="red")
    u = make()
    with pytest.raises(ValueError, match="render"):
        u.render(np.ones(4) / 4)
    with pytest.raises(ValueError, match="dyadic|multiples"):
        merge_complexes([sf.SimplicialComplex([[1 / 3, 2 / 3], [1, 0]], [(0, 1)])], [(0, 1)], 3)


# ---------------------------------------------------------------------- proposing subsets
def _connected(subsets, need=1) -> bool:
    g = nx.Graph()
    g.add_nodes_from(range(len(subsets)))
    g.add_edges_from(
        (i, j)
        for i in range(len(subsets))
        for j in range(i + 1, len(subsets))
        if len(set(subsets[i]) & set(subsets[j])) >= need
    )
    return nx.is_connected(g)


def test_proposed_subsets_of_the_ring_are_windows_sharing_edges():
    subsets = propose_subsets(DRAWINGS, max_size=4)
    assert {v for s in subsets for v in s} == set(range(9))
    assert all(len(s) <= 4 for s in subsets) and _connected(subsets, need=2)
    for s in subsets:  # each subset is a run of neighbours around the ring
        assert any(sorted((np.array(s) - r) % 9) == list(range(len(s))) for r in s)
    u = UnionFamily(DRAWINGS, max_size=4, max_level=2)
    assert u.subsets == [tuple(sorted(s)) for s in subsets]


@settings(max_examples=60, deadline=None)
@given(st.integers(2, 14), st.integers(2, 6), st.integers(1, 3), st.integers(0, 2**31 - 1))
def test_proposed_subsets_cover_and_connect(n, max_size, overlap, seed):
    overlap = min(overlap, max_size - 1)
    X = np.random.default_rng(seed).normal(size=(n, 6))
    subsets = propose_subsets(X, max_size=max_size, overlap=overlap)
    assert {v for s in subsets for v in s} == set(range(n))
    assert all(2 <= len(s) <= max_size and list(s) == sorted(set(s)) for s in subsets)
    assert _connected(subsets, need=1)
    assert not any(i != j and set(a) <= set(b) for i, a in enumerate(subsets) for j, b in enumerate(subsets))


def test_propose_subsets_bad_input():
    with pytest.raises(ValueError, match="max_size"):
        propose_subsets(np.zeros((9, 2)), max_size=7)
    with pytest.raises(ValueError, match="overlap"):
        propose_subsets(np.zeros((9, 2)), max_size=3, overlap=3)
    with pytest.raises(ValueError, match="NaN"):
        propose_subsets(np.full((9, 2), np.nan))
