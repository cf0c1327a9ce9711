"""ProductFamily: a face of two parts (eyes, mouth), each with its own family."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import sfwidgets as sf
from sfwidgets.composite import ProductFamily, UnionFamily, curve_point_map, split_drawing
from sfwidgets.examples.oracles import CurveRule

S = 40.0
FACE = {"stroke": "#333333", "fill": "#ffe0bd"}
EYE = {"stroke": "#222233", "fill": "#ffffff"}
LIPS = {"stroke": "#aa3333", "fill": "#ee8888"}


def ring(cx, cy, rx, ry, n):
    a = np.linspace(0, 2 * np.pi, n, endpoint=False)
    return np.c_[cx + rx * np.cos(a), cy + ry * np.sin(a)]


def eye(cx, kind):
    a = np.linspace(0, 2 * np.pi, 8, endpoint=False)
    x = 0.55 * np.cos(a)
    y = {
        "open": 0.38 * np.sin(a),
        "squint": 0.07 * np.sin(a),
        # happy: a closed arc with the lids swapped, so blends with an open eye pass through a flat eye
        "happy": -0.5 * (1 - (x / 0.55) ** 2) + 0.25 - 0.09 * np.sin(a),
    }[kind]
    return np.c_[cx + x, -0.8 + y]


def mouth(kind):
    a = np.linspace(0, 2 * np.pi, 12, endpoint=False)
    x, s = 1.1 * np.cos(a), np.sin(a)
    if kind == "open":
        return np.c_[0.55 * np.cos(a), 1.3 + 0.5 * s]
    y = {
        "smile": 1.1 + 0.45 * (1 - (x / 1.1) ** 2) + 0.12 * s,
        "frown": 1.5 - 0.45 * (1 - (x / 1.1) ** 2) + 0.12 * s,
        "smirk": 1.3 - 0.35 * (x / 1.1) - 0.15 * s,
    }[kind]  # drawn the other way round
    return np.c_[x, y]


OUTLINE = S * ring(0, 0, 2.6, 3.0, 20)
EYES = [
    sf.Drawing([OUTLINE, S * eye(-1.1, a), S * eye(1.1, b)], closed=True, style=[FACE, EYE, EYE])
    for a, b in [("open", "open"), ("squint", "squint"), ("happy", "happy"), ("open", "squint")]
]
MOUTHS = [sf.Drawing([S * mouth(k)], closed=True, style=[LIPS]) for k in ("smile", "frown", "open", "smirk")]
EYE_RULE = CurveRule(counts=(20, 8, 8), closed=(True,) * 3, simple=(1, 2), apart=((1, 2),), min_abs_area=0.02 * S * S)
MOUTH_RULE = CurveRule(counts=(12,), closed=(True,), simple=(0,), min_abs_area=0.15 * S * S)
N_EYES = 36  # whole-drawing points of the eyes part (outline and two eyes); the mouth's follow


@pytest.fixture(scope="module")
def face():
    eyes = sf.Family(EYES, oracle=EYE_RULE.check, max_level=3)
    mouth = sf.Family(MOUTHS, oracle=MOUTH_RULE.check, max_level=3)
    p = ProductFamily([eyes, mouth], names=["eyes", "mouth"])
    p.classify_with(budget=120)
    p.build()
    return p


def test_render_is_the_parts_side_by_side(face):
    eyes, mouth = face.parts
    assert face.sizes == [4, 4] and face.n_weights == 8 and not face.has_shared_points
    w = face.join([np.array([0.1, 0.2, 0.3, 0.4]), np.array([0.5, 0.0, 0.5, 0.0])])
    d = face.render(w)
    assert d.counts == [20, 8, 8, 12] and d.style == [FACE, EYE, EYE, LIPS]
    np.testing.assert_array_equal(d.points[:N_EYES], eyes.render(w[:4]).points)
    np.testing.assert_array_equal(d.points[N_EYES:], mouth.render(w[4:]).points)
    a, b = face.split(w)
    np.testing.assert_array_equal(a, w[:4])
    np.testing.assert_array_equal(b, w[4:])
    np.testing.assert_allclose(face.render_batch(np.stack([w, w]))[1], d.points, rtol=1e-12, atol=1e-9)


def test_sample_is_independent_per_factor(face):
    W = face.sample(300, seed=1)
    assert W.shape == (300, 8) and face.contains(W).all()
    eyes_w, mouth_w = face.split(W)
    assert face.parts[0].complex.contains(eyes_w).all() and face.parts[1].complex.contains(mouth_w).all()
    np.testing.assert_array_equal(W, face.sample(300, seed=1))
    assert not np.array_equal(W, face.sample(300, seed=2))
    # independent factors: the eyes' weights tell nothing about the mouth's
    corr = np.corrcoef(eyes_w[:, 0], mouth_w[:, 0])[0, 1]
    assert abs(corr) < 0.2


def test_projection_is_the_per_part_projection(face):
    eyes, mouth = face.parts
    rng = np.random.default_rng(0)
    for _ in range(4):
        w = face.join([rng.dirichlet(np.ones(4)), rng.dirichlet(np.ones(4))])
        K = face.render(w).points + rng.normal(size=(48, 2)) * 6.0
        got = face.project(K)
        pe, pm = eyes.project(K[:N_EYES]), mouth.project(K[N_EYES:])
        np.testing.assert_array_equal(got.weights, np.concatenate([pe.weights, pm.weights]))
        assert got.distance**2 == pytest.approx(pe.distance**2 + pm.distance**2, rel=1e-9)
        assert face.contains(got.weights[None])[0]
        W = face.sample(500, seed=int(rng.integers(1000)))
        assert got.distance <= np.linalg.norm(face.render_batch(W) - K, axis=(1, 2)).min() + 1e-9


@settings(max_examples=15, deadline=None)
@given(seed=st.integers(0, 2**31 - 1))
def test_projection_is_no_worse_than_any_legal_configuration(face, seed):
    rng = np.random.default_rng(seed)
    K = face.render(face.sample(1, seed=seed)[0]).points + rng.normal(size=(48, 2)) * rng.uniform(0.5, 30)
    got = face.project(K)
    W = face.sample(200, seed=seed + 1)
    assert got.distance <= np.linalg.norm(face.render_batch(W) - K, axis=(1, 2)).min() + 1e-9


def test_tugging_a_mouth_point_moves_only_the_mouth(face):
    w = face.join([np.eye(4)[0], np.eye(4)[0]])
    p = N_EYES + 3  # the middle of the lower lip
    start = face.render(w).points[p]
    target = start + [0.0, 25.0]
    res = face.tug_result(w, p, target, max_iter=100)
    assert res.moved == (1,)
    eyes_before, mouth_before = face.split(w)
    eyes_after, mouth_after = face.split(res.weights)
    np.testing.assert_array_equal(eyes_after, eyes_before)
    assert not np.array_equal(mouth_after, mouth_before)
    got = face.render(res.weights).points[p]
    assert np.linalg.norm(got - target) < np.linalg.norm(start - target) - 1.0
    assert face.contains(res.weights[None])[0]
    np.testing.assert_allclose(res.weights[4:], face.parts[1].tug(mouth_before, 3, target, max_iter=100))
    # an eye point moves only the eyes
    w2 = face.tug(w, 25, face.render(w).points[25] + [0.0, 8.0])
    np.testing.assert_array_equal(w2[4:], w[4:])
    # two handles in different parts move both
    both = face.tug_result(w, [25, p], [face.render(w).points[25] + [0.0, 8.0], target])
    assert both.moved == (0, 1)


def test_morph_is_per_factor_with_equal_steps(face):
    a = face.join([np.eye(4)[0], np.eye(4)[1]])
    b = face.join([np.eye(4)[3], np.eye(4)[2]])
    W = face.morph(a, b, steps=25)
    assert W.shape == (25, 8) and face.contains(W).all()
    np.testing.assert_array_equal(W[0], a)
    np.testing.assert_array_equal(W[-1], b)
    np.testing.assert_array_equal(W[:, 4:], face.parts[1].morph(np.eye(4)[1], np.eye(4)[2], steps=25))


def test_questions_name_their_part(face):
    fresh = ProductFamily([sf.Family(EYES, max_level=2), sf.Family(MOUTHS, max_level=2)], order="round_robin")
    q = fresh.next_question()
    assert q.part == 0 and q.drawing.counts == [20, 8, 8] and q.weights.shape == (4,)
    fresh.answer(q.id, True)
    q2 = fresh.next_question()
    assert q2.part == 1 and q2.drawing.counts == [12] and q2.id >= fresh._offsets[1]
    fresh.answer(q2.id, False)
    assert fresh.parts[1].answers == [(q2.part_id, False)]
    assert fresh.undo() == (q2.id, False) and fresh.parts[1].answers == []
    with pytest.raises(ValueError, match="needs an oracle"):
        fresh.classify_with(budget=1)
    assert fresh.classify_with([EYE_RULE.check, MOUTH_RULE.check], budget=6) == 6
    assert [len(f.answers) for f in fresh.parts] == [4, 3]
    assert face.progress()["answered"] == sum(len(f.answers) for f in face.parts)


def test_split_drawing_and_shared_points():
    faces = [sf.Drawing(e.curves + m.curves, closed=True, style=e.style + m.style) for e, m in zip(EYES, MOUTHS)]
    parts = split_drawing(faces[1], [[1, 2], [3]])
    assert [p.counts for p in parts] == [[8, 8], [12]]
    np.testing.assert_array_equal(parts[1].points, faces[1].points[N_EYES:])
    owners = curve_point_map(faces[0], [[0, 1, 2], [0, 3]])  # the outline belongs to both parts
    assert owners[0] == [(0, 0), (1, 0)] and owners[N_EYES] == [(1, 20)] and owners[21] == [(0, 21)]
    prod = ProductFamily.from_drawings(
        faces, [[0, 1, 2], [0, 3]], oracles=[lambda d: True, lambda d: True], max_level=2
    )
    assert prod.has_shared_points and prod.sizes == [4, 4]
    np.testing.assert_allclose(prod.render(prod.join([np.eye(4)[2], np.eye(4)[2]])).points, faces[2].points)
    with pytest.raises(ValueError, match=r"curves \[2\] are in no group"):
        curve_point_map(faces[0], [[0, 1], [3]])
    with pytest.raises(ValueError, match="names curve"):
        split_drawing(faces[0], [[0, 1, 2], [3, 4]])


def shared_pair():
    """Two one-segment parts; the whole drawing is a 3-point polyline whose middle point both own."""
    a = sf.Family(
        [sf.Drawing([[[0, 0], [1, 0]]]), sf.Drawing([[[0, 1], [1, 1]]]), sf.Drawing([[[1, 0], [2, 0]]])], max_level=2
    )
    b = sf.Family([sf.Drawing([[[1, 0], [2, 0]]]), sf.Drawing([[[1, -1], [2, -1]]])], max_level=2)
    for f in (a, b):
        f.classify_with(lambda d: True, budget=100)
    template = sf.Drawing([[[0, 0], [1, 0], [2, 0]]])
    return ProductFamily([a, b], point_map=[(0, 0), [(0, 1), (1, 0)], (1, 1)], template=template)


def test_a_shared_point_is_drawn_at_its_owners_mean_and_tugs_every_owner():
    prod = shared_pair()
    w = prod.join([np.array([1.0, 0, 0]), np.array([0.0, 1.0])])
    np.testing.assert_allclose(prod.render(w).points, [[0, 0], [1, -0.5], [2, -1]])
    res = prod.tug_result(w, 1, [1.0, 0.5])
    assert res.moved == (0, 1)
    a_w, b_w = prod.split(res.weights)
    np.testing.assert_allclose(prod.parts[0].render(a_w).points[1], [1.0, 0.5], atol=1e-9)
    np.testing.assert_allclose(prod.parts[1].render(b_w).points[0], [1.0, 0.0], atol=1e-9)  # as far as it goes
    first = prod.tug_result(w, 1, [1.0, 0.5], shared="first")
    assert first.moved == (0,)
    np.testing.assert_array_equal(prod.split(first.weights)[1], w[3:])
    with pytest.raises(ValueError, match="shared must be"):
        prod.tug(w, 1, [1.0, 0.5], shared="mean")


def test_a_union_can_be_a_part():
    mouths = UnionFamily(MOUTHS, subsets=[(0, 1, 2), (1, 2, 3)], oracle=MOUTH_RULE.check, max_level=3)
    eyes = sf.Family(EYES, oracle=EYE_RULE.check, max_level=2)
    prod = ProductFamily([eyes, mouths])
    prod.classify_with(budget=60)
    prod.build()
    assert prod.sizes == [4, 4]
    W = prod.sample(50, seed=0)
    assert prod.contains(W).all()
    w = W[0]
    res = prod.tug_result(w, N_EYES + 3, prod.render(w).points[N_EYES + 3] + [0, 10.0])
    assert res.moved == (1,) and prod.contains(res.weights[None])[0]
    np.testing.assert_array_equal(res.weights[:4], w[:4])


def test_bad_input():
    eyes, mouth = sf.Family(EYES, max_level=2), sf.Family(MOUTHS, max_level=2)
    template = sf.Drawing(EYES[0].curves + MOUTHS[0].curves, closed=True)
    with pytest.raises(ValueError, match="needs the whole drawing's template"):
        ProductFamily([eyes, mouth], point_map=[(0, i) for i in range(36)] + [(1, i) for i in range(12)])
    with pytest.raises(ValueError, match="48 points"):
        ProductFamily([eyes, mouth], point_map=[(0, i) for i in range(36)], template=template)
    short = sf.Drawing(EYES[0].curves + [MOUTHS[0].curves[0][:11]], closed=True)
    with pytest.raises(ValueError, match=r"points \[11\] of part 1 are used by no whole-drawing point"):
        ProductFamily(
            [eyes, mouth], point_map=[(0, i) for i in range(36)] + [(1, i) for i in range(11)], template=short
        )
    with pytest.raises(ValueError, match="used by whole points 0 and 47"):
        ProductFamily(
            [eyes, mouth],
            point_map=[(0, i) for i in range(36)] + [(1, i) for i in range(11)] + [(0, 0)],
            template=template,
        )
    with pytest.raises(ValueError, match="names point 12 of part 1"):
        ProductFamily(
            [eyes, mouth], point_map=[(0, i) for i in range(36)] + [(1, i + 1) for i in range(12)], template=template
        )
    with pytest.raises(TypeError, match="not a family"):
        ProductFamily([eyes, "mouth"])
    prod = ProductFamily([eyes, mouth])
    with pytest.raises(ValueError, match="8 weights"):
        prod.render(np.ones(4) / 4)
    with pytest.raises(ValueError, match=r"convex weights"):
        prod.tug(np.ones(8) / 8, 0, [0, 0])
    with pytest.raises(IndexError, match="outside 0..47"):
        prod.tug(prod.join([np.eye(4)[0], np.eye(4)[0]]), 48, [0, 0])
    with pytest.raises(Exception, match="convex"):
        prod.current = np.ones(8) / 8
