"""The Freudenthal subdivision tiles the simplex, conforms, and only adds edge midpoints."""

import itertools
import math

import numpy as np
import pytest

from sfwidgets.geometry.simplex import simplex_volumes
from sfwidgets.geometry.subdivision import (
    child_scheme,
    expected_counts,
    leaf_index,
    staircase_to_weights,
    subdivision_level,
    weights_to_staircase,
)

CASES = [(d, level) for d in range(1, 6) for level in range(0, 4) if not (d == 5 and level == 3)]


@pytest.mark.parametrize("d,level", CASES)
def test_counts_and_volume(d, level):
    lv = subdivision_level(d, level)
    n_points, n_leaves = expected_counts(d, level)
    assert lv.numerators.shape == (n_points, d + 1)
    assert lv.simplices.shape == (n_leaves, d + 1)
    assert np.all(lv.numerators.sum(axis=1) == 1 << level)
    vols = simplex_volumes(lv.cell_weights())
    root = simplex_volumes(subdivision_level(d, 0).cell_weights())[0]
    assert vols.sum() == pytest.approx(root, rel=1e-12)
    # every leaf is a proper simplex of the same volume (Freudenthal: congruent up to reflection)
    assert np.allclose(vols, root / n_leaves, rtol=1e-9)


@pytest.mark.parametrize("d,level", [c for c in CASES if c[1] >= 1])
def test_children_fill_their_parent(d, level):
    lv = subdivision_level(d, level)
    coarse = subdivision_level(d, level - 1)
    counts = np.bincount(lv.parent, minlength=len(coarse.simplices))
    assert np.all(counts == 2**d)
    vols = simplex_volumes(lv.cell_weights())
    parent_vols = simplex_volumes(coarse.cell_weights())
    sums = np.bincount(lv.parent, weights=vols, minlength=len(coarse.simplices))
    assert np.allclose(sums, parent_vols, rtol=1e-12)
    # each child's vertices lie in its parent (barycentric coordinates >= 0)
    child_w = lv.cell_weights()  # (c, n, n)
    parent_w = coarse.cell_weights()[lv.parent]  # (c, n, n)
    coords = np.linalg.solve(np.swapaxes(parent_w, 1, 2), np.swapaxes(child_w, 1, 2))
    assert coords.min() > -1e-12


@pytest.mark.parametrize("d,level", [c for c in CASES if c[1] >= 1])
def test_new_points_are_edge_midpoints(d, level):
    lv = subdivision_level(d, level)
    coarse = subdivision_level(d, level - 1)
    coarse_keys = {tuple(k) for k in coarse.keys}
    mids = set()
    for a, b in coarse.edges():
        mids.add(tuple((coarse.keys[a] + coarse.keys[b]) // 2))
    for key in lv.keys:
        key = tuple(key)
        assert key in coarse_keys or key in mids


@pytest.mark.parametrize("d,level", [c for c in CASES if c[1] >= 1])
def test_random_points_lie_in_exactly_one_leaf(d, level):
    lv = subdivision_level(d, level)
    rng = np.random.default_rng(d * 10 + level)
    w = rng.dirichlet(np.ones(d + 1), size=200)
    cells = lv.cell_weights()  # (c, n, n): rows are vertex weights
    coords = np.einsum("cij,kj->kci", np.linalg.inv(np.swapaxes(cells, 1, 2)), w)
    inside = (coords > 1e-12).all(axis=2)
    assert np.all(inside.sum(axis=1) == 1)
    idx, local = leaf_index(w, d, level)
    assert np.all(inside[np.arange(len(w)), idx])
    assert np.allclose(np.einsum("kj,kjn->kn", local, cells[idx]), w, atol=1e-12)


@pytest.mark.parametrize("d,level", [c for c in CASES if c[1] >= 1])
def test_mesh_is_conforming(d, level):
    """Every (d-1)-face is shared by at most two leaves, and exactly the interior ones by two."""
    lv = subdivision_level(d, level)
    faces = {}
    for leaf in lv.simplices:
        for face in itertools.combinations(sorted(leaf.tolist()), d):
            faces[face] = faces.get(face, 0) + 1
    assert max(faces.values()) <= 2
    w = lv.weights
    for face, count in faces.items():
        on_boundary = np.any(np.all(w[list(face)] == 0, axis=0))
        assert count == (1 if on_boundary else 2)
    # the total (d-1)-volume of boundary faces equals the simplex's boundary
    boundary = [f for f, c in faces.items() if c == 1]
    bvol = simplex_volumes(w[np.array(boundary)]).sum()
    root = subdivision_level(d, 0).weights
    root_faces = np.array(list(itertools.combinations(range(d + 1), d)))
    assert bvol == pytest.approx(simplex_volumes(root[root_faces]).sum(), rel=1e-9)


def test_child_scheme_is_cached_and_uses_midpoints():
    for d in range(1, 6):
        scheme = child_scheme(d)
        assert scheme is child_scheme(d)
        assert len(scheme) == 2**d
        for child in scheme:
            assert len(child) == d + 1
            for i, j in child:
                assert 0 <= i <= j <= d


def test_staircase_round_trip():
    rng = np.random.default_rng(0)
    w = rng.dirichlet(np.ones(5), size=50)
    assert np.allclose(staircase_to_weights(weights_to_staircase(w)), w)


def test_level_limits():
    with pytest.raises(ValueError, match="level"):
        subdivision_level(2, -1)
    assert expected_counts(5, 3) == (math.comb(13, 5), 8**5)
