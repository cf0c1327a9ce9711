"""SimplicialComplex: location, containment, graphs, volumes; reconstruction shapes."""

import networkx as nx
import numpy as np
import pytest

from sfwidgets.authoring.reconstruction import reconstruct
from sfwidgets.complex import SimplicialComplex
from sfwidgets.geometry.simplex import regular_simplex_embedding
from sfwidgets.geometry.subdivision import subdivision_level

CENTRE = np.full(3, 1 / 3)


def radius(w):
    e = regular_simplex_embedding(3)
    return np.linalg.norm((w - CENTRE) @ e, axis=-1)


def test_ring_reconstructs_with_its_hole():
    lv = subdivision_level(2, 5)
    r = radius(lv.weights)
    legal = (r > 0.12) & (r < 0.3)
    cx = reconstruct(legal, 2, 5)
    assert cx.n_components() == 1
    # the hole: the centre is outside, points on the ring are inside
    assert not cx.contains(CENTRE[None])[0]
    e = regular_simplex_embedding(3)
    angles = np.linspace(0, 2 * np.pi, 24, endpoint=False)
    ring_pts = CENTRE + (0.21 * np.c_[np.cos(angles), np.sin(angles)]) @ np.linalg.pinv(e)
    assert cx.contains(ring_pts).all()
    # Euler characteristic of an annulus is 0: V - E + F
    counts = cx.counts_by_dim()
    assert cx.n_vertices - len(cx.edges) + counts.get(2, 0) == 0


def test_two_parts_reconstruct_as_two_components():
    lv = subdivision_level(2, 4)
    w = lv.weights
    legal = (w[:, 0] > 0.7) | (w[:, 1] > 0.7)
    cx = reconstruct(legal, 2, 4)
    assert cx.n_components() == 2
    assert nx.number_connected_components(cx.graph) == 2


def test_mixed_dimension_faces_are_kept():
    # legal points along one edge of the triangle only: a chain of 1-simplices
    lv = subdivision_level(2, 3)
    legal = lv.weights[:, 2] == 0
    cx = reconstruct(legal, 2, 3)
    assert cx.counts_by_dim() == {1: 8}
    assert cx.contains(np.array([[0.3, 0.7, 0.0]]))[0]
    assert not cx.contains(np.array([[0.3, 0.6, 0.1]]))[0]


def test_only_maximal_simplices_and_every_face_once():
    rng = np.random.default_rng(3)
    lv = subdivision_level(3, 3)
    legal = rng.random(len(lv.weights)) < 0.6
    cx = reconstruct(legal, 3, 3)
    sets = [frozenset(s) for s in cx.simplices]
    assert len(set(sets)) == len(sets)
    for a in sets:
        assert not any(a < b for b in sets)
    # every vertex is legal
    grid = cx.hierarchy.grid_vertex
    assert legal[grid].all()


@pytest.mark.parametrize("d,level,seed", [(2, 4, 0), (3, 3, 1), (4, 2, 2)])
def test_grid_location_equals_generic_location(d, level, seed):
    rng = np.random.default_rng(seed)
    lv = subdivision_level(d, level)
    legal = rng.random(len(lv.weights)) < 0.7
    cx = reconstruct(legal, d, level)
    w = np.vstack([rng.dirichlet(np.ones(d + 1), size=300), lv.weights])  # include exact grid points
    s_grid, loc_grid = cx.locate(w)
    s_gen, loc_gen = cx._locate_generic(w, 1e-9)
    assert np.array_equal(s_grid >= 0, s_gen >= 0)
    inside = s_grid >= 0
    # local coordinates reproduce the point in the simplex each method chose
    for s, loc in ((s_grid, loc_grid), (s_gen, loc_gen)):
        rows = np.flatnonzero(inside)
        for r in rows[:100]:
            verts = cx.simplex_points(int(s[r]))
            assert np.allclose(loc[r, : len(verts)] @ verts, w[r], atol=1e-9)
    # a legal grid point is inside; an illegal one is not
    assert np.array_equal(cx.contains(lv.weights), legal)


def test_volumes_adjacency_and_validation():
    pts = np.array([[1, 0, 0], [0, 1, 0], [0, 0, 1], [0.5, 0.5, 0.0]])
    cx = SimplicialComplex(pts, [(0, 3, 2), (3, 1)])
    assert cx.counts_by_dim() == {2: 1, 1: 1}
    assert cx.volumes[1] == pytest.approx(np.sqrt(2) / 2)
    assert cx.volumes[0] == pytest.approx(np.sqrt(3) / 4)
    assert cx.adjacency.edges[0, 1]["face"] == (3,)
    assert cx.contains(np.array([[0.25, 0.75, 0.0], [0.1, 0.8, 0.1]])).tolist() == [True, False]
    with pytest.raises(ValueError, match="repeats"):
        SimplicialComplex(pts, [(0, 0)])
    with pytest.raises(ValueError, match="outside"):
        SimplicialComplex(pts, [(0, 9)])
    with pytest.raises(ValueError, match="convex"):
        SimplicialComplex([[0.5, 0.6, 0.0]], [(0,)])
    with pytest.raises(ValueError, match="columns"):
        cx.contains(np.zeros((2, 4)))


@pytest.mark.parametrize("chunk", [None, 5])
@pytest.mark.parametrize("d,level,p", [(2, 3, 0.5), (3, 2, 0.6), (4, 2, 0.5), (5, 1, 0.6), (3, 3, 0.8)])
def test_reconstruction_equals_brute_force_maximal_faces(d, level, p, chunk, monkeypatch):
    if chunk is not None:  # many small batches (and faces with more candidates than a batch holds)
        monkeypatch.setattr("sfwidgets.authoring.reconstruction.PAIR_CHUNK", chunk)
    rng = np.random.default_rng(d * 7 + level)
    lv = subdivision_level(d, level)
    legal = rng.random(len(lv.weights)) < p
    cx = reconstruct(legal, d, level)
    faces = {frozenset(int(v) for v in leaf if legal[v]) for leaf in lv.simplices}
    faces.discard(frozenset())
    maximal = {f for f in faces if not any(f < g for g in faces)}
    got = {frozenset(int(cx.hierarchy.grid_vertex[v]) for v in s) for s in cx.simplices}
    assert got == maximal
    # every simplex is the legal face of the leaf recorded for it (its cell for branch and bound)
    assert len(cx.hierarchy.leaf_of_simplex) == len(cx)
    for s, leaf in zip(cx.simplices, cx.hierarchy.leaf_of_simplex):
        assert {int(cx.hierarchy.grid_vertex[v]) for v in s} == {int(v) for v in lv.simplices[leaf] if legal[v]}
    # every leaf's legal face lies in the simplex recorded for that leaf
    for leaf, sid in enumerate(cx.hierarchy.leaf_simplex):
        face = {int(v) for v in lv.simplices[leaf] if legal[v]}
        if face:
            assert face <= {int(cx.hierarchy.grid_vertex[v]) for v in cx.simplices[sid]}
        else:
            assert sid == -1


def test_weights_outside_the_interpolation_simplex_are_outside():
    lv = subdivision_level(2, 3)
    cx = reconstruct(np.ones(len(lv.weights), dtype=bool), 2, 3)
    w = np.array([[1.2, -0.2, 0.0], [0.5, 0.5, 0.1], [np.nan, 0.5, 0.5], [0.2, 0.3, 0.5]])
    assert cx.contains(w).tolist() == [False, False, False, True]
    assert cx._locate_generic(w[3:], 1e-9)[0][0] >= 0


def test_boundary_face_mask_small_and_huge_vertex_ids():
    """Two tetrahedra sharing face (1, 2, 3): that face is inner in both; large ids take the
    row-wise path and give the same answer."""
    from sfwidgets.complex import TET_FACES, boundary_face_mask

    tets = np.array([[0, 1, 2, 3], [4, 3, 2, 1]])
    mask = boundary_face_mask(tets)
    faces = np.sort(tets[:, TET_FACES].reshape(-1, 3), axis=1)
    assert sorted(map(tuple, faces[~mask].tolist())) == [(1, 2, 3), (1, 2, 3)]
    assert mask.sum() == 6
    np.testing.assert_array_equal(boundary_face_mask(tets + (1 << 22)), mask)
    assert boundary_face_mask(np.zeros((0, 4), dtype=int)).shape == (0,)


def test_reconstruction_refuses_labels_of_another_level():
    with pytest.raises(ValueError, match=r"^need one label per level-2 point \(15\), got \(10,\)$"):
        reconstruct(np.ones(10, dtype=bool), 2, 2)
