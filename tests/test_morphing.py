"""Morphing: endpoints exact, every row inside, shortening never lengthens, a U is walked around."""

from __future__ import annotations

import networkx as nx
import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from sfwidgets.complex import SimplicialComplex
from sfwidgets.geometry.drawing import Drawing
from sfwidgets.geometry.subdivision import subdivision_level
from sfwidgets.ops import morph, sample
from sfwidgets.ops.morphing import segments_inside
from strategies import bad_weights, complex_from_labels, font_complex, make_space, not_integers, seeds, spaces

CORNERS = [
    Drawing([np.array([[0.0, 0.0]])]),
    Drawing([np.array([[1.0, 0.0]])]),
    Drawing([np.array([[0.5, np.sqrt(0.75)]])]),
]  # 1-point drawings: image space = the triangle


def u_space(level: int = 4):
    """Legal everywhere except a slot that comes down from corner 2: the complex is a U."""
    lev = subdivision_level(2, level)
    w = lev.weights
    legal = ~((w[:, 2] >= 0.3) & (np.abs(w[:, 0] - w[:, 1]) <= 0.15))
    return make_space(complex_from_labels(2, level, legal), CORNERS)


def check_rows(space, res, a, b, steps):
    assert res.weights.shape == (steps, space.n_d)
    np.testing.assert_array_equal(res.weights[0], a)
    np.testing.assert_array_equal(res.weights[-1], b)
    assert space.complex.contains(res.weights).all()
    assert res.shortened_length <= res.dijkstra_length + 1e-12 * max(1.0, res.dijkstra_length)


@settings(max_examples=30, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(spaces(max_points=6), seeds)
def test_rows_inside_and_shortening_never_lengthens(space_rng, seed):
    space, _ = space_rng
    rng = np.random.default_rng(seed)
    a, b = sample(space.complex, 2, rng)
    cx = space.complex
    comp = {j: i for i, c in enumerate(nx.connected_components(cx.adjacency)) for j in c}
    sa, sb = cx.locate(np.stack([a, b]))[0]
    if comp[int(sa)] != comp[int(sb)]:
        with pytest.raises(ValueError, match="different components"):
            morph(space, a, b)
        return
    res = morph(space, a, b, steps=20)
    check_rows(space, res, a, b, 20)
    assert res.dijkstra_length == pytest.approx(
        float(
            space.image_distance(
                np.vstack([a, space.mesh.points[res.path_vertices]]),
                np.vstack([space.mesh.points[res.path_vertices], b]),
            ).sum()
        )
    )
    plain = morph(space, a, b, steps=20, shorten=False)
    check_rows(space, plain, a, b, 20)
    assert plain.shortened_length == plain.dijkstra_length


def test_u_shaped_complex_is_walked_around():
    space = u_space()
    cx = space.complex
    a = np.array([0.6, 0.05, 0.35])
    b = np.array([0.05, 0.6, 0.35])
    assert cx.contains(np.stack([a, b])).all()
    t = np.linspace(0, 1, 101)[:, None]
    assert not cx.contains((1 - t) * a + t * b).all()  # the straight morph leaves the complex
    assert not segments_inside(space, a[None], b[None])[0]
    res = morph(space, a, b, steps=60)
    check_rows(space, res, a, b, 60)
    assert res.shortened_length < res.dijkstra_length
    # the path has to go below the slot, whose bottom is at w2 = 0.3
    assert res.weights[:, 2].min() < 0.3
    # a straight-line morph would be |a - b| in image space; around the slot it is longer
    assert res.shortened_length > float(space.image_distance(a, b)[0])
    assert segments_inside(space, res.weights[:-1], res.weights[1:]).mean() > 0.5
    # the shortest path in a polygonal domain runs through its vertices: Dijkstra on the
    # visibility graph of the complex's vertices (plus a and b) gives the true geodesic
    P = np.vstack([a, b, space.mesh.points])
    i, j = np.triu_indices(len(P), 1)
    seen = segments_inside(space, P[i], P[j])
    d = space.image_distance(P[i], P[j])
    g = nx.Graph()
    g.add_weighted_edges_from(zip(i[seen].tolist(), j[seen].tolist(), d[seen].tolist()))
    geodesic = nx.dijkstra_path_length(g, 0, 1)
    assert res.shortened_length == pytest.approx(geodesic, rel=1e-6)
    assert res.dijkstra_length > 1.1 * geodesic


def test_same_simplex_morph_is_a_straight_line():
    space = make_space(SimplicialComplex(np.eye(3), [(0, 1, 2)]), CORNERS)
    a, b = np.array([0.7, 0.2, 0.1]), np.array([0.1, 0.3, 0.6])
    res = morph(space, a, b, steps=11)
    check_rows(space, res, a, b, 11)
    assert res.path_vertices == []
    assert res.dijkstra_length == pytest.approx(float(space.image_distance(a, b)[0]))
    np.testing.assert_allclose(res.weights, np.linspace(a, b, 11), atol=1e-9)


def test_separate_components_and_outside_points_are_refused():
    pts = np.array([[1, 0, 0], [0.6, 0.4, 0], [0.6, 0, 0.4], [0, 1, 0], [0, 0.6, 0.4], [0.4, 0.6, 0]])
    space = make_space(SimplicialComplex(pts, [(0, 1, 2), (3, 4, 5)]), CORNERS)
    with pytest.raises(ValueError, match="different components"):
        morph(space, [0.8, 0.1, 0.1], [0.1, 0.8, 0.1])
    with pytest.raises(ValueError, match="not inside"):
        morph(space, [0.4, 0.3, 0.3], [0.8, 0.1, 0.1])
    with pytest.raises(ValueError, match="steps"):
        morph(space, [0.8, 0.1, 0.1], [0.8, 0.1, 0.1], steps=1)


def test_segment_test_is_exact_on_a_notch():
    pts = np.array([[1, 0, 0], [0, 1, 0], [0, 0, 1], [0.5, 0.5, 0]])
    space = make_space(SimplicialComplex(pts, [(0, 3, 2), (3, 1, 2)]), CORNERS)  # the whole triangle, split
    P = np.array([[0.9, 0.05, 0.05], [0.9, 0.05, 0.05], [0.5, 0.5, 0.0]])
    Q = np.array([[0.05, 0.9, 0.05], [0.05, 0.05, 0.9], [0.0, 0.5, 0.5]])
    assert segments_inside(space, P, Q).all()  # crossing the shared edge is fine
    space2 = make_space(SimplicialComplex(pts, [(0, 3, 2), (3, 1)]), CORNERS)  # second triangle gone
    assert segments_inside(space2, P, Q).tolist() == [False, True, False]


def test_glyph_morph_intrinsic():
    cx, drawings = font_complex("robotoflex_guillemotright_3masters", 3)
    space = make_space(cx, drawings, rendering="intrinsic")
    W = sample(cx, 40, np.random.default_rng(4))
    comp = {j: i for i, c in enumerate(nx.connected_components(cx.adjacency)) for j in c}
    s = cx.locate(W)[0]
    pair = next(
        (i, j)
        for i in range(40)
        for j in range(i + 1, 40)
        if comp[s[i]] == comp[s[j]] and np.linalg.norm(W[i] - W[j]) > 0.3
    )
    a, b = W[pair[0]], W[pair[1]]
    res = morph(space, a, b, steps=30)
    check_rows(space, res, a, b, 30)


def test_morph_exports_as_animated_svg_and_strip():
    import defusedxml.ElementTree as ET

    import sfwidgets as sf

    ex = sf.examples.load("glyph_y")
    fam = sf.Family(ex.drawings)
    fam.classify_with(ex.oracle, budget=80)
    fam.build()
    eye = np.eye(3)
    svg = fam.morph_svg(eye[0], eye[1], steps=12, duration=3.0, bounce=False)
    root = ET.fromstring(svg)
    ns = "{http://www.w3.org/2000/svg}"
    anims = list(root.iter(ns + "animate"))
    assert len(anims) == len(fam.template.curves)
    frames = anims[0].get("values").split(";")
    assert len(frames) == 12 and anims[0].get("dur") == "3s"
    drawings = fam.morph_drawings(eye[0], eye[1], steps=12)
    first = np.array([[float(v) for v in xy.split(",")] for xy in frames[0].split()])
    last = np.array([[float(v) for v in xy.split(",")] for xy in frames[-1].split()])
    assert np.allclose(first, drawings[0].curves[0]) and np.allclose(last, drawings[-1].curves[0])
    strip = ET.fromstring(fam.morph_strip(eye[0], eye[1], frames=5))
    assert len(list(strip.iter(ns + "g"))) == 5


@settings(max_examples=40, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(spaces(max_points=6), seeds, st.data())
def test_bad_ends_and_steps_are_refused(space_rng, seed, data):
    """Ends that are not convex weights and steps that are not integers in 2..100,000 are
    refused by name (steps=2.5 was truncated to 2)."""
    space, _ = space_rng
    a = sample(space.complex, 1, seed)[0]
    bad = data.draw(bad_weights(space.n_d))
    with pytest.raises(ValueError, match="w_from"):
        morph(space, bad, a)
    with pytest.raises(ValueError, match="w_to"):
        morph(space, a, bad)
    steps = data.draw(st.one_of(not_integers, st.integers(max_value=1), st.integers(min_value=100_001)))
    with pytest.raises(ValueError, match="steps must be an integer >= 2 and <= 100,000"):
        morph(space, a, a, steps=steps)


def test_dijkstra_path_is_the_shortest_vertex_path_in_image_space():
    """The mesh-graph path is the shortest in image space, against an independent Dijkstra on the
    mesh edges weighted by the distance of their vertex images (the drawings are stretched 10:1,
    so the path with fewest edges is not the shortest). Kills `_image_graph__mutmut_10` (every
    edge weighted by the distance of its second vertex to itself, 0: any path is "shortest")."""
    stretched = [Drawing([np.array(p)]) for p in ([[0.0, 0.0]], [[10.0, 0.0]], [[0.0, 1.0]])]
    lev = subdivision_level(2, 4)
    w = lev.weights
    legal = ~((w[:, 2] >= 0.3) & (np.abs(w[:, 0] - w[:, 1]) <= 0.15))
    space = make_space(complex_from_labels(2, 4, legal), stretched)
    a, b = np.array([0.6, 0.05, 0.35]), np.array([0.05, 0.6, 0.35])
    res = morph(space, a, b, steps=4, shorten=False)
    mesh, images = space.mesh, space.vertex_images
    g = nx.Graph()
    e = mesh.edges
    g.add_weighted_edges_from(
        zip(e[:, 0].tolist(), e[:, 1].tolist(), np.linalg.norm(images[e[:, 0]] - images[e[:, 1]], axis=1).tolist())
    )
    ends = {"a": a, "b": b}
    for name, wt in ends.items():
        simplex = mesh.simplices[int(mesh.locate(wt[None])[0][0])]
        here = space.render_weights(wt[None]).reshape(-1)
        for v in simplex:
            g.add_edge(name, int(v), weight=float(np.linalg.norm(here - images[int(v)])))
    shortest = nx.dijkstra_path_length(g, "a", "b")
    assert res.dijkstra_length == pytest.approx(shortest, rel=1e-9)


def test_relax_pulls_a_bent_path_straight():
    """`_relax` moves interior points to their neighbours' midpoint when that is shorter and
    inside: a 3-point path ends exactly on the chord, a 5-point zigzag within 1e-9 of its length.
    Kills `_relax__mutmut_50` (`+ X`: every trial point leaves the weight plane, so nothing
    moves), `_relax__mutmut_40` (first step 2.0 reflects the point: never shorter, so only the
    halving steps move it, 2**-16 short after 16 sweeps)."""
    from sfwidgets.ops.morphing import _length, _relax

    space = make_space(SimplicialComplex(np.eye(3), [(0, 1, 2)]), CORNERS)
    a, b = np.array([0.8, 0.1, 0.1]), np.array([0.1, 0.1, 0.8])
    bend = np.array([0.05, -0.05, 0.0])
    P = np.stack([a, (a + b) / 2 + bend, b])
    np.testing.assert_allclose(_relax(space, P)[1], (a + b) / 2, atol=1e-15)
    t = np.linspace(0, 1, 5)[:, None]
    zigzag = (1 - t) * a + t * b + np.array([0, 1, -1, 1, 0])[:, None] * bend
    straight = float(space.image_distance(a, b)[0])
    assert _length(space, _relax(space, zigzag)) == pytest.approx(straight, abs=1e-9)
