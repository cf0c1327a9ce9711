"""Tests that kill the surviving mutants of ops/morphing.py (scripts/mutation.sh morphing): each
names the mutant it kills; each was seen to fail with that mutant planted."""

from __future__ import annotations

import re

import numpy as np
import pytest

from sfwidgets.complex import SimplicialComplex
from sfwidgets.geometry.drawing import Drawing
from sfwidgets.geometry.subdivision import subdivision_level
from sfwidgets.ops import morph
from strategies import complex_from_labels, make_space
from test_morphing import CORNERS, u_space


def _on_a_face_of_four_drawings(space):
    """The same U-shaped complex on the face w_3 = 0 of the 4-drawing simplex (every point of it
    has a zero weight)."""
    cx = space.complex
    points = np.hstack([cx.points, np.zeros((cx.n_vertices, 1))])
    fourth = Drawing([np.array([[0.5, -1.0]])])
    return make_space(SimplicialComplex(points, cx.simplices), [*CORNERS, fourth])


def _turns(space, rows):
    """Degrees the image-space path of the rows turns at each step."""
    x = space.render_weights(rows).reshape(len(rows), -1)
    d = np.diff(x, axis=0)
    cos = (d[:-1] * d[1:]).sum(axis=1) / (np.linalg.norm(d[:-1], axis=1) * np.linalg.norm(d[1:], axis=1))
    return np.degrees(np.arccos(np.clip(cos, -1.0, 1.0)))


@pytest.mark.parametrize("on_a_face", [False, True], ids=["three drawings", "a face of four"])
def test_a_morph_around_the_u_turns_smoothly(on_a_face):
    """The morph around the U's slot follows a spline through the taut path, so it turns by
    about a degree per step (the taut path itself turns by tens of degrees at the slot's
    corners); the same on the U lying on a face of four drawings, where every row has a zero
    weight. Kills _smooth__mutmut_90 (the spline rows divided by the sum of all of them: off the
    weight plane, so every row fell back to the piecewise-linear path, 18 degrees at a corner)
    and _inside__mutmut_10 (`>= +1e-9`: a row with a zero weight counted as outside, so on the
    face every row fell back to it)."""
    space = u_space()
    a, b = np.array([0.6, 0.05, 0.35]), np.array([0.05, 0.6, 0.35])
    if on_a_face:
        space, a, b = _on_a_face_of_four_drawings(space), np.append(a, 0.0), np.append(b, 0.0)
    res = morph(space, a, b, steps=60)
    assert space.complex.contains(res.weights).all()
    assert _turns(space, res.weights).max() < 5.0


@pytest.mark.parametrize("outside", ["w_from", "w_to"])
def test_an_end_outside_the_complex_is_named(outside):
    """An end that is convex weights but outside the complex is refused with its name and value.
    Kills morph__mutmut_40 (the message named "W_TO")."""
    pts = np.array([[1, 0, 0], [0.6, 0.4, 0], [0.6, 0, 0.4]])
    space = make_space(SimplicialComplex(pts, [(0, 1, 2)]), CORNERS)
    ends = {"w_from": [0.8, 0.1, 0.1], "w_to": [0.8, 0.1, 0.1], outside: [0.4, 0.3, 0.3]}
    message = f"{outside} = [0.4, 0.3, 0.3] is not inside the complex: morph between legal drawings"
    with pytest.raises(ValueError, match=re.escape(message)):
        morph(space, ends["w_from"], ends["w_to"])


def test_relaxing_a_path_around_a_thin_walls_tip_keeps_every_segment_inside():
    """`_relax` moves odd then even interior points, so each move is checked against the
    neighbours it ends up joined to: a path whose segments are inside keeps them inside, and does
    not grow. Random paths bent around the tip of a thin wall (a slot 0.08 wide coming down from
    corner 2). Kills _relax__mutmut_10 (every interior point moved at once, each checked against
    its neighbours' old places: two neighbours moving towards the tip from either side joined
    across the wall)."""
    from sfwidgets.ops.morphing import _length, _relax, segments_inside

    lev = subdivision_level(2, 5)
    w = lev.weights
    space = make_space(complex_from_labels(2, 5, ~((w[:, 2] >= 0.3) & (np.abs(w[:, 0] - w[:, 1]) <= 0.04))), CORNERS)
    tip, across, up = np.array([0.35, 0.35, 0.3]), np.array([-0.5, 0.5, 0.0]), np.array([-0.3, -0.3, 0.6])
    rng = np.random.default_rng(0)
    tried = 0
    for _ in range(60):
        k = int(rng.integers(4, 7))
        angle = np.sort(rng.uniform(-np.pi, 0.0, size=k))[::-1]
        r = rng.uniform(0.02, 0.25, size=k)
        P = tip + (r * np.cos(angle))[:, None] * across + (r * np.sin(angle))[:, None] * up
        if P.min() < 0 or not segments_inside(space, P[:-1], P[1:]).all():
            continue
        tried += 1
        R = _relax(space, P)
        assert segments_inside(space, R[:-1], R[1:]).all()
        assert _length(space, R) <= _length(space, P) + 1e-12
    assert tried >= 10
