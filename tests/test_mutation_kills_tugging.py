"""Tests that kill the surviving mutants of ops/tugging.py (scripts/mutation.sh tugging): each
names the mutant it kills; each was seen to fail with that mutant planted by hand."""

from __future__ import annotations

import re

import numpy as np
import pytest

from sfwidgets.complex import SimplicialComplex
from sfwidgets.geometry.drawing import Drawing
from sfwidgets.ops import tug, tug_state
from strategies import make_space

TRI = np.array([[0.0, 0.0], [1.0, 0.0], [0.5, np.sqrt(0.75)]])


def split_triangle(offset=(0.0, 0.0), size=1.0, points=1):
    """The whole weight triangle split into (0, 3, 2) and (3, 1, 2) at w3 = (0.5, 0.5, 0); three
    drawings of `points` points, point i of drawing k at corner (k + i) % 3 of a `size` triangle
    moved by `offset`."""
    pts = np.array([[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0], [0.5, 0.5, 0.0]])
    corners = TRI * size + np.asarray(offset)
    drawings = [Drawing([corners[[(k + i) % 3 for i in range(points)]]]) for k in range(3)]
    return make_space(SimplicialComplex(pts, [(0, 3, 2), (3, 1, 2)]), drawings)


W = np.array([0.2, 0.3, 0.5])


def test_a_wrong_simplex_hint_is_not_taken():
    """tug_state(simplex=j) with w in the other triangle: the hint is refused and w located
    (kills tug_state__mutmut_30: a lower bound of -1.000000001 took any simplex whose affine hull
    holds w, clipping its coordinates to another point)."""
    space = split_triangle()
    w = np.array([0.1, 0.6, 0.3])  # in (3, 1, 2) only
    located = space.mesh.locate(w[None])[0][0]
    hint = next(j for j in range(len(space.mesh)) if j != located)
    s, local = tug_state(space, w, simplex=hint)
    assert s != hint
    verts = space.mesh.simplex_array[s]
    k = int(space.mesh.sizes[s])
    np.testing.assert_allclose(local[:k] @ space.mesh.points[verts[:k]], w, atol=1e-12)


def test_messages_name_the_simplex_range_the_weights_and_the_pin():
    """The error texts (kills tug_state__mutmut_20: range 0..len-2; tug_state__mutmut_60: the
    weights replaced by round(6); tug__mutmut_70: a bad pin not named "pinned point")."""
    space = split_triangle(points=2)
    m = len(space.mesh)
    with pytest.raises(ValueError, match=re.escape(f"simplex {m} is not a simplex of the mesh (0..{m - 1})")):
        tug_state(space, W, simplex=m)
    edge = make_space(SimplicialComplex(np.eye(3)[:2], [(0, 1)]), [Drawing([p[None]]) for p in TRI])
    with pytest.raises(ValueError, match=re.escape("weights [0.7, 0.0, 0.3] are not inside the complex")):
        tug_state(edge, [0.7, 0.0, 0.3])
    with pytest.raises(ValueError, match=re.escape("pinned point 5 is out of range (outside 0..1)")):
        tug(space, W, 0, [0.5, 0.5], pinned=[5])


def test_negative_max_iter_is_refused():
    """kills tug__mutmut_90 (check_int without its minimum 0: max_iter=-1 ran no step, silently)."""
    space = split_triangle()
    with pytest.raises(ValueError, match="max_iter"):
        tug(space, W, 0, [0.5, 0.5], max_iter=-1)


@pytest.mark.parametrize("engine", ["scalar", "numpy"])
def test_a_small_drawing_far_from_the_origin_tugs_like_a_unit_one(engine):
    """The tolerances scale with the handle's extent per axis, not with its coordinates (kills
    tug__mutmut_140: np.ptp over both axes at once measured the offset 1000 between x and y, so
    the default tol became 1e-6 and a 5e-7 drag of a 1e-3 drawing at (1000, 0) did nothing)."""
    unit, small = split_triangle(), split_triangle(offset=(1000.0, 0.0), size=1e-3)
    here = unit.render_weights(W)[0, 0]
    a = tug(unit, W, 0, here + [5e-4, 0.0], engine=engine)
    b = tug(small, W, 0, 1000.0 * np.array([1.0, 0.0]) + 1e-3 * (here + [5e-4, 0.0]), engine=engine)
    assert a.iterations == b.iterations == 1
    np.testing.assert_allclose(b.weights, a.weights, atol=1e-9)


def test_distance_with_pins_is_the_handles_part_only():
    """`distance` is the handles' distance to their targets, the pins' rows left out (kills
    tug__mutmut_180: n_h = None summed the pin rows in, so a pinned tug reported the pin's drift
    too)."""
    space = split_triangle(points=2)
    w = np.array(W)
    target = np.array([3.0, 3.0])  # beyond the triangle: blocked on its edge
    res = tug(space, w, 0, target, pinned=[1], pin_weight=1.0)
    handle = space.render_weights(res.weights)[0, 0]
    assert res.distance == pytest.approx(float(np.linalg.norm(handle - target)), rel=1e-12)
    assert res.distances[0] == pytest.approx(float(np.linalg.norm(space.render_weights(w)[0, 0] - target)))
