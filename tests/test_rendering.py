"""Rendering maps: round trips, linear blending, intrinsic (Sederberg & Greenwood) blending."""

import json

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

from sfwidgets import Drawing
from sfwidgets.geometry.rendering import (
    MAP_NAMES,
    IntrinsicMap,
    LinearMap,
    RenderingMap,
    rendering_map,
)

# ---------------------------------------------------------------------------- strategies
topologies = st.lists(st.tuples(st.integers(1, 8), st.booleans()), min_size=1, max_size=4)
smooth = st.floats(-100, 100, allow_nan=False, allow_infinity=False)
# a coarse grid makes duplicate points (zero-length edges), collinear runs and reversals likely
grid = st.integers(-2, 2).map(float)


@st.composite
def drawing_sets(draw, n_drawings=1, coords=None):
    """n_drawings drawings sharing one random topology."""
    topo = draw(topologies)
    elems = draw(st.sampled_from([smooth, grid])) if coords is None else coords
    out = []
    for _ in range(n_drawings):
        curves = [draw(arrays(np.float64, (n, 2), elements=elems)) for n, _ in topo]
        out.append(Drawing(curves, closed=[c for _, c in topo]))
    return out


def edge_vectors(points, closed=True):
    """Edge vectors of one curve's points, including the closing edge when closed."""
    nxt = np.roll(points, -1, axis=0) if closed else points[1:]
    return nxt - points[: len(nxt)]


def angle_diff(a, b):
    """Signed difference of angles, wrapped to (-pi, pi]."""
    return np.pi - np.mod(np.pi - (a - b), 2 * np.pi)


# ---------------------------------------------------------------------------- round trips
@pytest.mark.parametrize("name", MAP_NAMES)
@settings(max_examples=150, deadline=None)
@given(data=st.data())
def test_round_trip(name, data):
    (d,) = data.draw(drawing_sets(1))
    m = rendering_map(name, d)
    p = m.params(d)
    assert p.shape == (m.n_params,)
    assert np.all(np.isfinite(p))
    np.testing.assert_allclose(m.render(p), d.points, rtol=0, atol=1e-9)
    # points given as an array or a flat vector give the same parameters
    np.testing.assert_array_equal(m.params(d.points), p)
    np.testing.assert_array_equal(m.params(d.points.reshape(-1)), p)


@pytest.mark.parametrize("name", MAP_NAMES)
@settings(max_examples=60, deadline=None)
@given(data=st.data())
def test_batch_forms_equal_single_forms(name, data):
    drawings = data.draw(drawing_sets(3))
    m = rendering_map(name, drawings[0])
    singles = np.stack([m.params(d) for d in drawings])
    pts = np.stack([d.points for d in drawings])
    P = m.params_batch(pts)
    np.testing.assert_array_equal(m.params_batch(drawings), P)
    if m.linear:
        np.testing.assert_array_equal(P, singles)
    else:
        np.testing.assert_array_equal(m.params_batch(pts, unwrap=False), singles)
        # unwrapping only moves first-edge directions by whole turns
        turns = (P - singles) / (2 * np.pi)
        np.testing.assert_allclose(turns, np.round(turns), atol=1e-9)
    R = m.render_batch(P)
    assert R.shape == pts.shape
    np.testing.assert_allclose(R, pts, rtol=0, atol=1e-9)
    np.testing.assert_allclose(R, np.stack([m.render(p) for p in P]), rtol=0, atol=1e-12)
    # the simplex's vertices reproduce the examples
    np.testing.assert_allclose(m.blend(np.eye(3), P), pts, rtol=0, atol=1e-9)
    W = np.random.default_rng(0).dirichlet(np.ones(3), size=5)
    B = m.blend(W, P)
    assert np.all(np.isfinite(B))
    np.testing.assert_allclose(B[2], m.blend(W[2], P), rtol=0, atol=1e-12)


def test_round_trip_many_curves_far_from_origin():
    # cumulative sums restart per curve, so rounding does not build up over the whole drawing
    rng = np.random.default_rng(3)
    curves = [rng.uniform(-1e4, 1e4, size=(2, 2)) + rng.normal(size=2) * 1e4 for _ in range(5000)]
    curves += [rng.uniform(-1e3, 1e3, size=(int(rng.integers(2, 30)), 2)) for _ in range(500)]
    d = Drawing(curves, closed=[False] * 5000 + [True] * 500)
    m = IntrinsicMap(d)
    np.testing.assert_allclose(m.render(m.params(d)), d.points, rtol=0, atol=1e-9)


# ---------------------------------------------------------------------------- linear map
def test_linear_blend_is_weighted_sum_of_points():
    rng = np.random.default_rng(1)
    d0 = Drawing([rng.normal(size=(6, 2)), rng.normal(size=(3, 2))], closed=[True, False])
    drawings = [d0.with_points(rng.normal(size=(9, 2))) for _ in range(4)]
    m = LinearMap(d0)
    assert m.linear and m.name == "linear" and m.n_params == 18
    P = m.params_batch(drawings)
    pts = np.stack([d.points for d in drawings])
    W = rng.dirichlet(np.ones(4), size=7)
    flat = pts.reshape(4, -1)
    np.testing.assert_array_equal(m.blend(W, P), (W @ flat).reshape(7, 9, 2))
    np.testing.assert_array_equal(m.blend(W[0], P), (W[0] @ flat).reshape(9, 2))


# ---------------------------------------------------------------------------- intrinsic map
def test_intrinsic_parameter_layout():
    d = Drawing(
        [[[0, 0], [1, 0], [1, 1]], [[5, 5]], [[0, 0], [2, 0], [2, 2], [0, 2]]],
        closed=[False, True, True],
    )
    m = IntrinsicMap(d)
    h = np.pi / 2
    positions = [0, 0, 5, 5, 0, 0]
    angles = [0, h] + [0, h, h, h]  # per curve: first-edge direction, then turning angles
    lengths = [1, 1] + [2, 2, 2, 2]  # the square's last edge is the closing one
    assert m.n_params == 6 + 6 + 6
    p = m.params(d)
    np.testing.assert_allclose(p[m.position_slice], positions, atol=1e-15)
    np.testing.assert_allclose(p[m.angle_slice], angles, atol=1e-15)
    np.testing.assert_allclose(p[m.length_slice], lengths, atol=1e-15)
    np.testing.assert_array_equal(m.theta_index, [6, 8])


def test_turning_angles_are_in_half_open_range():
    # a spike turns by exactly pi; -pi must not appear
    d = Drawing([[[0, 0], [1, 0], [0, 0], [0, -1], [-1, -1]]])
    m = IntrinsicMap(d)
    p = m.params(d)
    turns = p[m.angle_slice][1:]
    np.testing.assert_allclose(turns, [np.pi, np.pi / 2, -np.pi / 2], atol=1e-15)
    assert np.all(turns > -np.pi) and np.all(turns <= np.pi)
    # first edge pointing along -x with y = -0.0: arctan2 gives -pi, the parameter is pi
    d2 = Drawing([[[0.0, 0.0], [-1.0, -0.0]]])
    m2 = IntrinsicMap(d2)
    assert m2.params(d2)[m2.theta_index[0]] == pytest.approx(np.pi)


@pytest.mark.parametrize("which", ["forearm", "whole arm"])
def test_rotating_limb_keeps_segment_lengths(which):
    straight = Drawing([[[0, 0], [1, 0], [2, 0]]])
    if which == "forearm":  # forearm rotated 90 degrees about the elbow
        bent = Drawing([[[0, 0], [1, 0], [1, 1]]])
    else:  # whole arm rotated 90 degrees about the shoulder
        bent = Drawing([[[0, 0], [0, 1], [0, 2]]])
    w = np.array([0.5, 0.5])
    lengths = {}
    for name in MAP_NAMES:
        m = rendering_map(name, straight)
        pts = m.blend(w, m.params_batch([straight, bent]))
        lengths[name] = np.linalg.norm(np.diff(pts, axis=0), axis=1)
        if name == "intrinsic":
            dirs = np.degrees(np.arctan2(*np.diff(pts, axis=0)[:, ::-1].T))
            expected = [0, 45] if which == "forearm" else [45, 45]
            np.testing.assert_allclose(dirs, expected, atol=1e-12)
    np.testing.assert_allclose(lengths["intrinsic"], [1, 1], atol=1e-12)
    assert lengths["linear"].min() < 0.75  # linear blending shortens the rotating segment(s)


def test_first_edge_direction_blends_the_short_way():
    a = np.radians(179.0)
    d0 = Drawing([[[0, 0], [np.cos(a), np.sin(a)]]])
    d1 = Drawing([[[0, 0], [np.cos(-a), np.sin(-a)]]])
    m = IntrinsicMap(d0)
    (t,) = m.theta_index
    # one drawing at a time: the principal branch (-pi, pi]
    assert m.params(d0)[t] == pytest.approx(a)
    assert m.params(d1)[t] == pytest.approx(-a)
    P = m.params_batch([d0, d1])
    assert P[1, t] == pytest.approx(np.radians(181.0))
    mid = m.blend([0.5, 0.5], P)
    np.testing.assert_allclose(mid[1], [-1, 0], atol=1e-12)
    # without unwrapping the blend would swing the long way round, through 0 degrees
    raw = m.blend([0.5, 0.5], m.params_batch([d0, d1], unwrap=False))
    np.testing.assert_allclose(raw[1], [1, 0], atol=1e-12)


def _kkt_lengths(L, u):
    """Minimiser of sum (L'-L)^2/L s.t. sum L' u = 0, from the full KKT system (independent check)."""
    m = len(L)
    A = np.zeros((m + 2, m + 2))
    A[:m, :m] = np.diag(2.0 / L)
    A[:m, m:] = u
    A[m:, :m] = u.T
    rhs = np.concatenate([np.full(m, 2.0), [0.0, 0.0]])
    return np.linalg.solve(A, rhs)[:m]


def _pentagonish():
    t = np.radians(90 + 72 * np.arange(5))
    p = np.stack([2.0 * np.cos(t), 0.7 * np.sin(t)], axis=1)
    c, s = np.cos(np.radians(30)), np.sin(np.radians(30))
    return p @ np.array([[c, s], [-s, c]]) + [3, 1]


def test_closed_curves_stay_closed_with_minimal_length_change():
    square = np.array([[0, 0], [1, 0], [1, 1], [0.5, 1], [0, 1]], dtype=float)
    d0 = Drawing([square, [[9, 9], [10, 9]]], closed=[True, False])
    d1 = Drawing([_pentagonish(), [[9, 9], [9, 11]]], closed=[True, False])
    m = IntrinsicMap(d0)
    P = m.params_batch([d0, d1])
    W = np.array([[0.5, 0.5], [0.3, 0.7], [0.9, 0.1]])
    pts = m.blend(W, P)
    blended = W @ P
    for q, pb, Lr in zip(pts, blended, m.rendered_lengths(blended)):
        poly = q[:5]
        np.testing.assert_allclose(poly[0], pb[:2], atol=1e-12)  # starts at the blended point
        V = edge_vectors(poly)  # the last one is the implicit closing edge
        L_blend = pb[m.length_slice][:5]
        theta, turns = pb[m.angle_slice][0], pb[m.angle_slice][1:5]
        phi = theta + np.concatenate([[0.0], np.cumsum(turns)])
        u = np.stack([np.cos(phi), np.sin(phi)], axis=1)
        L_new = _kkt_lengths(L_blend, u)
        np.testing.assert_allclose(Lr[:5], L_new, atol=1e-9)
        assert np.abs(np.sum(L_new[:, None] * u, axis=0)).max() < 1e-9
        # the rendered edges, closing edge included, are the corrected lengths along the
        # blended directions: the closing edge returns exactly to the first point
        np.testing.assert_allclose(V, L_new[:, None] * u, atol=1e-9)
        # the blend did not close by itself, so the closing edge really was corrected
        assert np.abs(np.sum(L_blend[:, None] * u, axis=0)).max() > 1e-3
        assert abs(np.linalg.norm(V[-1]) - L_blend[-1]) > 1e-4
        # the rendered polygon's own parameters: same turning angles, corrected lengths
        pr = m.params(q)
        np.testing.assert_allclose(angle_diff(pr[m.angle_slice][1:5], turns), 0, atol=1e-9)
        np.testing.assert_allclose(pr[m.length_slice][:5], L_new, atol=1e-9)
        # the open curve is untouched by the correction
        open_length = pb[m.length_slice][5]
        np.testing.assert_allclose(np.linalg.norm(q[6] - q[5]), open_length, atol=1e-12)
        np.testing.assert_allclose(Lr[5], open_length, atol=1e-15)


def test_blending_a_closed_drawing_with_itself_gives_itself():
    d = Drawing([_pentagonish(), [[0, 0], [1, 0], [1, 2]]], closed=[True, True])
    m = IntrinsicMap(d)
    P = m.params_batch([d, d])
    W = np.array([[0.5, 0.5], [0.25, 0.75], [1.0, 0.0]])
    np.testing.assert_allclose(m.blend(W, P), np.broadcast_to(d.points, (3, 8, 2)), atol=1e-9)


@settings(max_examples=100, deadline=None)
@given(data=st.data())
def test_random_closed_blends_close(data):
    n = data.draw(st.integers(3, 9))
    polys = [data.draw(arrays(np.float64, (n, 2), elements=smooth)) for _ in range(2)]
    d0, d1 = (Drawing([p], closed=True) for p in polys)
    m = IntrinsicMap(d0)
    P = m.params_batch([d0, d1])
    w = data.draw(st.floats(0, 1))
    pb = np.array([w, 1 - w]) @ P
    q = m.render(pb)
    phi = np.cumsum(pb[m.angle_slice])
    u = np.stack([np.cos(phi), np.sin(phi)], axis=1)
    Lr = m.rendered_lengths(pb)
    scale = 1.0 + np.abs(Lr).max() + np.abs(pb[:2]).max()
    assert np.abs(np.sum(Lr[:, None] * u, axis=0)).max() < 1e-9 * scale
    np.testing.assert_allclose(edge_vectors(q), Lr[:, None] * u, atol=1e-9 * scale)


def test_thin_closed_curve_closes():
    # nearly collinear triangles: M is nearly singular, the gap across the line must still close
    h = 1e-7
    d0 = Drawing([[[0, 0], [1, 0], [2, h]]], closed=True)
    d1 = Drawing([[[0, 0], [0, 2], [-h, 3]]], closed=True)
    m = IntrinsicMap(d0)
    pb = np.array([0.5, 0.5]) @ m.params_batch([d0, d1])
    phi = np.cumsum(pb[m.angle_slice])
    u = np.stack([np.cos(phi), np.sin(phi)], axis=1)
    assert np.abs((pb[m.length_slice][:, None] * u).sum(axis=0)).max() > 1e-9  # a real gap
    Lr = m.rendered_lengths(pb)
    np.testing.assert_allclose(edge_vectors(m.render(pb)), Lr[:, None] * u, rtol=0, atol=1e-11)


def test_two_point_closed_curve_blends_as_a_segment():
    # its two edges are antiparallel (M is singular); blending must not distort it
    d0 = Drawing([[[0, 0], [3, 0]]], closed=True)
    d1 = Drawing([[[1, 1], [1, 2]]], closed=True)
    m = IntrinsicMap(d0)
    mid = m.blend([0.5, 0.5], m.params_batch([d0, d1]))
    r = 2 / np.sqrt(2)  # length (3 + 1) / 2, direction 45 degrees
    np.testing.assert_allclose(mid, [[0.5, 0.5], [0.5 + r, 0.5 + r]], atol=1e-12)


def test_zero_length_edges_are_finite_and_add_no_turn():
    d = Drawing(
        [
            [[0, 0], [0, 1], [0, 1], [-1, 1]],  # repeated interior point
            [[0, 0], [0, 0], [0, 1]],  # repeated first point
            [[2, 2], [2, 2], [2, 2]],  # closed curve collapsed to a point
            [[0, 0], [3, 0]],  # closed two-point curve (its edges are antiparallel)
        ],
        closed=[False, False, True, True],
    )
    m = IntrinsicMap(d)
    p = m.params(d)
    assert np.all(np.isfinite(p))
    h = np.pi / 2
    angles, lengths = p[m.angle_slice], p[m.length_slice]
    # the zero-length edge keeps the previous direction: no turn into it, one turn out of it
    np.testing.assert_allclose(angles[:3], [h, 0, h], atol=1e-15)
    np.testing.assert_allclose(lengths[:3], [1, 0, 1], atol=1e-15)
    # a leading zero-length edge takes the next edge's direction
    np.testing.assert_allclose(angles[3:5], [h, 0], atol=1e-15)
    np.testing.assert_allclose(lengths[3:5], [0, 1], atol=1e-15)
    np.testing.assert_allclose(m.render(p), d.points, atol=1e-12)
    other = d.with_points(d.points * 1.5 + np.arange(24).reshape(12, 2) % 3)
    out = m.blend(np.array([[0.5, 0.5], [0.2, 0.8]]), m.params_batch([d, other]))
    assert np.all(np.isfinite(out))
    # the two-point closed curve stays closed: its two edges are opposite
    seg = out[:, 10:12]
    v = np.stack([seg[:, 1] - seg[:, 0], seg[:, 0] - seg[:, 1]], axis=1)
    np.testing.assert_allclose(v.sum(axis=1), 0, atol=1e-12)


# ---------------------------------------------------------------------------- errors and saving
def test_topology_mismatch_names_the_counts():
    template = Drawing([np.zeros((3, 2)), np.zeros((4, 2))], closed=[False, True])
    for name in MAP_NAMES:
        m = rendering_map(name, template)
        other = Drawing([np.zeros((3, 2)), np.zeros((5, 2))], closed=[False, True])
        with pytest.raises(ValueError, match=r"\[3, 5\].*\[3, 4\]"):
            m.params(other)
        flipped = Drawing([np.zeros((3, 2)), np.zeros((4, 2))], closed=[True, True])
        with pytest.raises(ValueError, match=r"closed \[True, True\]"):
            m.params(flipped)
        with pytest.raises(ValueError, match="drawing 1"):
            m.params_batch([template, other])
        with pytest.raises(ValueError, match=r"\(k, 7, 2\)"):
            m.params_batch(np.zeros((2, 8, 2)))
        with pytest.raises(ValueError, match=r"\(7, 2\)"):
            m.params(np.zeros((6, 2)))
        with pytest.raises(ValueError, match=str(m.n_params)):
            m.render(np.zeros(m.n_params + 1))
        with pytest.raises(ValueError, match=r"\(k, "):
            m.render_batch(np.zeros(m.n_params))
        P = m.params_batch([template, template])
        with pytest.raises(ValueError, match="n_d = 2"):
            m.blend(np.ones(3) / 3, P)
    with pytest.raises(ValueError, match=r"\[3, 4\]"):
        rendering_map(IntrinsicMap(Drawing([np.zeros((3, 2))])), template)


def test_unknown_map_name_lists_choices():
    d = Drawing([np.zeros((2, 2))])
    with pytest.raises(ValueError, match=r"'spline'.*linear.*intrinsic|'spline'.*intrinsic.*linear"):
        rendering_map("spline", d)
    with pytest.raises(ValueError, match="intrinsic"):
        RenderingMap.from_dict({"name": "spline"}, d)
    with pytest.raises(ValueError, match="not 'linear'"):
        LinearMap.from_dict({"name": "intrinsic"}, d)
    with pytest.raises(ValueError, match="bad options"):
        RenderingMap.from_dict({"name": "linear", "smoothing": 3}, d)


@pytest.mark.parametrize("name", MAP_NAMES)
def test_to_dict_from_dict_round_trip(name):
    rng = np.random.default_rng(2)
    d = Drawing([rng.normal(size=(5, 2)), rng.normal(size=(2, 2))], closed=[True, False])
    m = rendering_map(name, d)
    saved = json.loads(json.dumps(m.to_dict()))
    assert saved["name"] == name
    for back in (RenderingMap.from_dict(saved, d), type(m).from_dict(saved, d), rendering_map(saved, d)):
        assert type(back) is type(m)
        assert back.n_params == m.n_params and back.linear == m.linear
        np.testing.assert_array_equal(back.params(d), m.params(d))
    assert rendering_map(m, d) is m
