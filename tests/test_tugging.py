"""Tugging: stays inside, never moves the handle away, slides along faces, stops at holes."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from sfwidgets.complex import SimplicialComplex
from sfwidgets.geometry.drawing import Drawing
from sfwidgets.geometry.subdivision import subdivision_level
from sfwidgets.ops import project_point_to_simplex, sample, tug, tug_state
from strategies import (
    complex_from_labels,
    font_complex,
    huge_coordinates,
    make_space,
    non_finite,
    not_integers,
    seeds,
    spaces,
)

TRI = np.array([[0.0, 0.0], [1.0, 0.0], [0.5, np.sqrt(0.75)]])
CORNERS = [Drawing([TRI[i : i + 1]]) for i in range(3)]


def handle_position(space, res, p):
    sa = space.mesh.simplex_array[res.simplex]
    k = int(space.mesh.sizes[res.simplex])
    return res.local[:k] @ space.handle_positions(p)[sa[:k]]


def random_drag(space_rng, seed, reach):
    """A legal start, a drawing point, its positions at the mesh vertices and a target near them."""
    space, _ = space_rng
    rng = np.random.default_rng(seed)
    w = sample(space.complex, 1, rng)[0]
    p = int(rng.integers(space.n_points))
    H = space.handle_positions(p)
    target = H.mean(axis=0) + rng.normal(size=2) * reach * (np.ptp(H, axis=0).max() + 1e-3)
    return space, w, p, H, target


@settings(max_examples=50, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(spaces(), seeds, st.sampled_from([0.05, 0.5, 3.0]))
def test_tug_stays_inside_and_never_moves_away(space_rng, seed, reach):
    space, w, p, H, target = random_drag(space_rng, seed, reach)
    res = tug(space, w, p, target, max_iter=40)
    assert space.complex.contains(res.weights[None])[0]
    assert res.local.min() >= 0 and res.local.sum() == pytest.approx(1.0, abs=1e-12)
    np.testing.assert_allclose(res.weights.sum(), 1.0, atol=1e-12)
    d = np.array(res.distances)
    assert len(d) == res.iterations + 1
    assert np.all(np.diff(d) <= 1e-12 * (d[0] + 1.0))
    assert res.distance == pytest.approx(np.linalg.norm(handle_position(space, res, p) - target))
    # the handle's linear-map position is the rendered point
    np.testing.assert_allclose(
        space.render_weights(res.weights)[0, p], handle_position(space, res, p), atol=1e-9 * (np.abs(H).max() + 1)
    )


@pytest.mark.parametrize("engine", ["scalar", "numpy"])
def test_tol_0_at_the_target_is_reached_not_blocked(engine):
    """A corner drawing dragged to its own corner with tol=0: distance 0 is within tol, so no step
    and not blocked (both engines; the JS twin in tests/js/tug_math.test.mjs). Kills the loop test
    `dist >= tol` (it ran a step, found nothing better and said blocked at distance 0)."""
    space = make_space(SimplicialComplex(np.eye(3), [(0, 1, 2)]), CORNERS)
    res = tug(space, [1.0, 0.0, 0.0], 0, TRI[0], tol=0.0, engine=engine)
    assert (res.blocked, res.iterations, res.distance) == (False, 0, 0.0)
    inside = tug(space, [0.8, 0.1, 0.1], 0, [0.5, 0.3], tol=0.0, engine=engine)
    assert (inside.blocked, inside.iterations, inside.distance) == (False, 1, 0.0)  # one exact step


def test_reaches_a_target_inside_and_projects_a_target_outside():
    space = make_space(SimplicialComplex(np.eye(3), [(0, 1, 2)]), CORNERS)
    w = np.array([0.8, 0.1, 0.1])
    res = tug(space, w, 0, [0.5, 0.3])
    assert not res.blocked and res.distance < 1e-9
    np.testing.assert_allclose(space.render_weights(res.weights)[0, 0], [0.5, 0.3], atol=1e-9)
    G = TRI @ TRI.T
    for target in ([2.0, -1.0], [-1.0, 3.0], [0.5, -2.0], [3.0, 3.0]):
        target = np.array(target)
        res = tug(space, w, 0, target)
        assert res.blocked
        lam, dist = project_point_to_simplex(G, TRI @ target, target @ target)
        assert res.distance == pytest.approx(dist, rel=1e-9)  # convex image: slides to the closest point
        np.testing.assert_allclose(res.weights, lam, atol=1e-9)


def test_walks_across_neighbouring_simplices():
    lev = subdivision_level(2, 3)
    cx = complex_from_labels(2, 3, np.ones(len(lev.weights), dtype=bool))  # 64 small triangles
    space = make_space(cx, CORNERS)
    res = tug(space, np.array([0.9, 0.05, 0.05]), 0, [0.45, 0.7])
    assert not res.blocked and res.distance < 1e-9
    assert res.iterations > 3  # had to cross several triangles


@pytest.mark.parametrize("engine", ["scalar", "numpy"])
def test_iteration_limit_zero_length_drag_and_blocked_start(engine):
    lev = subdivision_level(2, 3)
    cx = complex_from_labels(2, 3, np.ones(len(lev.weights), dtype=bool))
    space = make_space(cx, CORNERS)
    w = np.array([0.9, 0.05, 0.05])
    goal = [0.45, 0.7]
    full = tug(space, w, 0, goal, engine=engine)
    assert full.iterations > 3 and not full.blocked
    none = tug(space, w, 0, goal, max_iter=0, engine=engine)
    assert none.iterations == 0 and not none.blocked and none.distances == (none.distance,)
    np.testing.assert_array_equal(none.weights, w)
    for k in (1, 2):
        res = tug(space, w, 0, goal, max_iter=k, engine=engine)
        assert res.iterations == k and len(res.distances) == k + 1
        np.testing.assert_array_equal(res.distances, full.distances[: k + 1])
    here = tug(space, w, 0, w @ TRI, engine=engine)  # the point is already at the target
    assert here.iterations == 0 and not here.blocked and here.distance < 1e-12
    far = np.array([3.0, -2.0])
    end = tug(space, w, 0, far, engine=engine)
    again = tug(space, end.weights, 0, far, engine=engine)  # a blocked start stays put
    assert end.blocked and again.blocked and again.iterations == 0
    np.testing.assert_allclose(again.weights, end.weights, atol=1e-15)


@pytest.mark.parametrize("engine", ["scalar", "numpy"])
def test_tiny_and_vertical_drawings_tug_like_unit_ones(engine):
    """The pseudo-inverse's cutoff and the tolerances are relative to the drawing's size, and a
    family that only moves vertically (images on one vertical line) still moves."""
    for size in (1.0, 1e-10):
        tri = make_space(
            SimplicialComplex(np.eye(3), [(0, 1, 2)]), [Drawing([size * TRI[i : i + 1]]) for i in range(3)]
        )
        res = tug(tri, [0.8, 0.1, 0.1], 0, size * np.array([0.5, 0.3]), engine=engine)
        assert res.iterations == 1 and not res.blocked, size
        np.testing.assert_allclose(
            res.weights, np.linalg.solve(np.vstack([TRI.T, np.ones(3)]), [0.5, 0.3, 1.0]), atol=1e-9
        )  # the target's barycentric coordinates
        seg = make_space(SimplicialComplex(np.eye(2), [(0, 1)]), [Drawing([[[0.0, 0.0]]]), Drawing([[[0.0, size]]])])
        res = tug(seg, [1.0, 0.0], 0, [0.0, 0.25 * size], engine=engine)
        assert res.iterations == 1, size
        np.testing.assert_allclose(res.weights, [0.75, 0.25], atol=1e-12)


def test_stops_at_a_hole_and_slides_along_it():
    lev = subdivision_level(2, 4)
    w = lev.weights
    legal = ~((w[:, 2] >= 0.3) & (np.abs(w[:, 0] - w[:, 1]) <= 0.15))  # a U: slot from corner 2 down
    cx = complex_from_labels(2, 4, legal)
    space = make_space(cx, CORNERS)
    start = np.array([0.6, 0.05, 0.35])
    for goal in ([0.325, 0.325, 0.35], [0.0, 0.0, 1.0]):  # the middle of the slot, its top
        target = np.array(goal) @ TRI
        res = tug(space, start, 0, target)
        assert res.blocked and res.distance > 0.05
        assert cx.contains(res.weights[None])[0]
        assert res.distance < np.linalg.norm(start @ TRI - target)
        assert res.weights[0] - res.weights[1] > 0.15 - 1e-9  # still in the left arm, at the wall
        assert res.iterations > 1
    # a target across the slot at the same height is reached by a monotone walk under the slot
    res = tug(space, start, 0, np.array([0.05, 0.6, 0.35]) @ TRI)
    assert not res.blocked and res.distance < 1e-9


def test_pinned_point_stays_put():
    rng = np.random.default_rng(0)
    base = rng.normal(size=(2, 2))
    drawings = [Drawing([base + rng.normal(size=(2, 2))]) for _ in range(4)]
    space = make_space(SimplicialComplex(np.eye(4), [(0, 1, 2, 3)]), drawings)
    w = np.full(4, 0.25)
    p1_start = space.render_weights(w)[0, 1]
    target = space.render_weights(w)[0, 0] + np.array([0.3, -0.2])
    free = tug(space, w, 0, target)
    held = tug(space, w, 0, target, pinned=[1], pin_weight=10.0)
    moved_free = np.linalg.norm(space.render_weights(free.weights)[0, 1] - p1_start)
    moved_held = np.linalg.norm(space.render_weights(held.weights)[0, 1] - p1_start)
    assert moved_held < 0.2 * moved_free
    assert space.complex.contains(held.weights[None])[0]


def test_heavier_pins_drift_less():
    """pin_weight scales the pin rows: the pinned point's drift falls with the weight
    (about 1/weight^2 here: 0.037, 5e-4, 5e-6 at weights 1, 10, 100)."""
    rng = np.random.default_rng(0)
    base = rng.normal(size=(2, 2))
    drawings = [Drawing([base + rng.normal(size=(2, 2))]) for _ in range(4)]
    space = make_space(SimplicialComplex(np.eye(4), [(0, 1, 2, 3)]), drawings)
    w = np.full(4, 0.25)
    p1_start = space.render_weights(w)[0, 1]
    target = space.render_weights(w)[0, 0] + np.array([0.3, -0.2])
    drift = []
    for weight in (1.0, 10.0, 100.0):
        res = tug(space, w, 0, target, pinned=[1], pin_weight=weight)
        drift.append(np.linalg.norm(space.render_weights(res.weights)[0, 1] - p1_start))
    assert drift[0] > 0.01  # a weight-1 pin gives way: the handle pulls as hard as the pin holds
    assert drift[1] < drift[0] / 20 and drift[2] < drift[1] / 20, drift


def test_two_handles_at_once():
    rng = np.random.default_rng(1)
    drawings = [Drawing([rng.normal(size=(3, 2))]) for _ in range(5)]
    space = make_space(SimplicialComplex(np.eye(5), [(0, 1, 2, 3, 4)]), drawings)
    goal = np.array([0.1, 0.3, 0.2, 0.25, 0.15])
    targets = space.render_weights(goal)[0, [0, 2]]
    res = tug(space, np.full(5, 0.2), [0, 2], targets)
    assert res.distance < 1e-8 and not res.blocked
    np.testing.assert_allclose(space.render_weights(res.weights)[0, [0, 2]], targets, atol=1e-8)


def test_simplex_hint_and_nonlinear_map():
    cx, drawings = font_complex("robotoflex_y_3masters", 3)
    space = make_space(cx, drawings)
    w = sample(cx, 1, np.random.default_rng(2))[0]
    s, _ = tug_state(space, w)
    target = space.render_weights(w)[0, 10] + [40.0, -25.0]
    a, b = tug(space, w, 10, target), tug(space, w, 10, target, simplex=s)
    np.testing.assert_allclose(a.weights, b.weights, atol=1e-12)
    nl = make_space(cx, drawings, rendering="intrinsic", refine=1)
    res = tug(nl, w, 10, target)
    assert cx.contains(res.weights[None])[0]
    assert res.distance < np.linalg.norm(nl.render_weights(w)[0, 10] - target)


def test_bad_input_is_refused():
    space = make_space(SimplicialComplex(np.eye(3)[:2], [(0, 1)]), CORNERS)
    with pytest.raises(ValueError, match="not inside"):
        tug(space, [0.2, 0.2, 0.6], 0, [0, 0])
    with pytest.raises(ValueError, match="target_xy"):
        tug(space, [0.5, 0.5, 0.0], 0, [0, 0, 0])
    with pytest.raises(ValueError, match="out of range"):
        tug(space, [0.5, 0.5, 0.0], 3, [0, 0])
    with pytest.raises(ValueError, match="both dragged and pinned"):
        tug(space, [0.5, 0.5, 0.0], 0, [0, 0], pinned=[0])


@settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(spaces(), seeds, st.sampled_from([0.05, 0.5, 3.0]))
def test_scalar_and_numpy_engines_agree(space_rng, seed, reach):
    """The one-handle fast path (tug_scalar) and the vectorised loop take the same steps."""
    space, w, p, H, target = random_drag(space_rng, seed, reach)
    a = tug(space, w, p, target, max_iter=40, engine="scalar")
    b = tug(space, w, p, target, max_iter=40, engine="numpy")
    assert (a.simplex, a.iterations, a.blocked) == (b.simplex, b.iterations, b.blocked)
    np.testing.assert_allclose(a.local, b.local, rtol=0, atol=1e-12)
    np.testing.assert_allclose(a.distances, b.distances, rtol=1e-12, atol=1e-12 * (np.abs(H).max() + 1))


def test_engine_choice_is_checked():
    two = [Drawing([np.vstack([TRI[i], TRI[(i + 1) % 3]])]) for i in range(3)]
    space = make_space(SimplicialComplex(np.eye(3), [(0, 1, 2)]), two)
    w = np.array([0.8, 0.1, 0.1])
    with pytest.raises(ValueError, match="engine must be one of"):
        tug(space, w, 0, [0.5, 0.3], engine="fast")
    with pytest.raises(ValueError, match="one point with nothing pinned"):
        tug(space, w, 0, [0.5, 0.3], pinned=[1], engine="scalar")
    assert tug(space, w, [0], [[0.5, 0.3]], pinned=[], engine="scalar").distance < 1e-9


def test_ordered_reduce_is_sequential():
    """tugging._seq_sum trusts numpy to add a short contiguous axis in index order (as the JS does)."""
    from sfwidgets.ops.tugging import ORDERED_REDUCE_MAX, _seq_sum

    rng = np.random.default_rng(3)
    for n in range(1, ORDERED_REDUCE_MAX + 3):
        x = rng.standard_normal((50, n)) * 10.0 ** rng.integers(-8, 9, size=(50, n))
        acc = np.zeros(50)
        for i in range(n):
            acc = acc + x[:, i]
        assert np.array_equal(_seq_sum(x), acc), n
        y = rng.standard_normal((50, n, 2))
        acc = np.zeros((50, 2))
        for i in range(n):
            acc = acc + y[:, i]
        assert np.array_equal(_seq_sum(y, axis=1), acc), n


@settings(max_examples=50, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(spaces(), seeds, st.data())
def test_bad_tug_arguments_are_refused_by_name(space_rng, seed, data):
    """Point indices and pins that are not integers in range (1.7 was truncated to 1), a NaN
    or negative tol (nan silently did nothing), a pin weight out of [0, 1e6] (1e300 gave an
    IndexError), and targets beyond 1e15 (1e77 gave a TypeError) are refused by name."""
    space, w, p, H, target = random_drag(space_rng, seed, 0.5)
    n = space.n_points
    bad_index = data.draw(
        st.one_of(
            not_integers.filter(lambda v: not isinstance(v, list)), st.integers(max_value=-1), st.integers(min_value=n)
        )
    )
    with pytest.raises(ValueError, match="point_index"):
        tug(space, w, bad_index, target)
    if n > 1:
        with pytest.raises(ValueError, match="pinned point"):
            tug(space, w, p, target, pinned=[bad_index])
    with pytest.raises(ValueError, match="tol must be a finite number >= 0"):
        tug(space, w, p, target, tol=data.draw(st.one_of(non_finite, st.floats(max_value=-1e-300))))
    with pytest.raises(ValueError, match="pin_weight"):
        tug(
            space,
            w,
            p,
            target,
            pin_weight=data.draw(st.one_of(non_finite, st.floats(min_value=1.0000001e6), st.floats(max_value=-1e-300))),
        )
    far = np.array(target, dtype=float)
    far[data.draw(st.integers(0, 1))] = data.draw(huge_coordinates)
    with pytest.raises(ValueError, match="target_xy"):
        tug(space, w, p, far)
