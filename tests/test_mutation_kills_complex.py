"""Tests that kill the surviving mutants of complex.py (scripts/mutation.sh complex): each names
the mutant it kills; each was seen to fail with that mutant planted."""

from __future__ import annotations

import collections
import re

import numpy as np
import pytest

from sfwidgets.authoring.cutting import cut_complex
from sfwidgets.authoring.refinement import RefinedMesh, refine_boundary
from sfwidgets.complex import TET_FACES, SimplicialComplex, boundary_face_mask

TRIANGLE = np.eye(3)


def test_an_array_of_simplices_is_checked_and_kept():
    """Simplices given as one (S, k) int array (refined complexes) are checked vectorised: a
    repeated vertex, one past the last point and an empty row are refused with the simplex's
    number (the repeat sorted first, where a check of the later columns misses it); a good
    array and the hierarchy are kept. Kills __init____mutmut_40 (every non-empty
    array refused as empty), _50 (a triangle's repeated vertex let through), _60 (vertex index
    m let through), _70 (the hierarchy dropped) and _80 (`np.full` without its fill value)."""
    pts = np.array([[1.0, 0, 0], [0, 1.0, 0], [0, 0, 1.0], [0.5, 0.5, 0]])
    mesh = RefinedMesh.uniform(2, 1)
    hierarchy = cut_complex(mesh, np.ones(len(mesh.codes))).hierarchy
    cx = SimplicialComplex(pts, np.array([[0, 3, 2], [3, 1, 2]]), hierarchy=hierarchy)
    assert cx.hierarchy is hierarchy and len(cx) == 2
    np.testing.assert_array_equal(cx.sizes, [3, 3])
    assert cx.simplices == [(0, 3, 2), (3, 1, 2)]
    for rows, shown in [
        ([[0, 1, 2], [1, 3, 1]], "1 repeats a vertex or refers to one outside 0..3: (1, 3, 1)"),
        ([[0, 1, 4]], "0 repeats a vertex or refers to one outside 0..3: (0, 1, 4)"),
    ]:
        with pytest.raises(ValueError, match="^" + re.escape(f"simplex {shown}") + "$"):
            SimplicialComplex(pts, np.array(rows))
    with pytest.raises(ValueError, match="^simplex 0 is empty$"):
        SimplicialComplex(pts, np.zeros((2, 0), dtype=np.int64))


def test_a_tuple_outside_the_points_names_the_range():
    """Kills __init____mutmut_100 (the range in the message one short: 0..1 for three points)."""
    with pytest.raises(ValueError, match="^" + re.escape("simplex 1 refers to a vertex outside 0..2: (1, 3)") + "$"):
        SimplicialComplex(TRIANGLE, [(0, 1, 2), (1, 3)])


def test_boundary_faces_of_a_tetrahedral_mesh():
    """A face is on the boundary when exactly one tetrahedron has it, against a count of the
    sorted vertex triples. Kills boundary_face_mask__mutmut_50 (`f0 / m`: the key f0 + m f1 + f2
    is the same for (0, 2, 5) and (1, 2, 4), so distinct faces were counted as one)."""
    rng = np.random.default_rng(0)
    tets = np.array([rng.choice(9, size=4, replace=False) for _ in range(40)])
    faces = [tuple(sorted(f)) for f in tets[:, TET_FACES].reshape(-1, 3).tolist()]
    counts = collections.Counter(faces)
    np.testing.assert_array_equal(boundary_face_mask(tets), [counts[f] == 1 for f in faces])


def test_a_point_shared_by_a_triangle_and_an_edge_is_located_in_the_triangle():
    """Without a hierarchy, point location tries the largest simplices first: a vertex that a
    triangle and a dangling edge share is located in the triangle, with its coordinates there.
    Kills _locate_generic__mutmut_20 (smallest first: the edge)."""
    pts = np.array([[1.0, 0, 0], [0, 1.0, 0], [0.5, 0, 0.5], [0, 0.5, 0.5]])
    cx = SimplicialComplex(pts, [(0, 1, 3), (1, 2)])
    found, local = cx.locate(pts[1])
    assert found[0] == 0
    np.testing.assert_allclose(local[0], [0.0, 1.0, 0.0], atol=1e-12)


def test_weights_off_by_tol_in_every_coordinate_are_located():
    """Location is inclusive up to `tol` in every coordinate, so the sum may be off by n_d x tol.
    Kills locate__mutmut_30 (`/ n_d`: a sum off by 1.5e-9 was outside)."""
    cx = SimplicialComplex(TRIANGLE, [(0, 1, 2)])
    w = np.array([0.5, 0.3, 0.2]) + 0.5e-9
    assert cx.contains(w)[0] and not cx.contains(w + 1e-9)[0]


def _cut_mesh():
    mesh = RefinedMesh.uniform(2, 1)
    f = lambda w: 0.55 - w[:, 0] - 0.3 * w[:, 1] ** 2  # noqa: E731
    mesh = refine_boundary(mesh, lambda idx: f(mesh.weights[idx]) > 0, 10**4, 3)
    return cut_complex(mesh, f(mesh.weights)), f


def test_a_cut_complex_locates_points_in_its_cells():
    """A refined and cut complex locates through the leaves its simplices lie in (`cells`): every
    point inside is found in a simplex whose vertices, weighted by the coordinates returned,
    give the point back; points on the illegal side are outside. Kills _locate_cells__mutmut_10,
    _20, _30, _40, _50, _70, _80 and _90 (counts, offsets, the einsum, the tolerance, the
    coordinates; the sample's ninth, _60, is equivalent: `locate` copies into an int64 array)."""
    cx, f = _cut_mesh()
    assert cx.hierarchy.cells
    rng = np.random.default_rng(1)
    w = rng.dirichlet(np.ones(3), size=400)
    found, local = cx.locate(w)
    inside = f(w) > 0.01  # clear of the cut, where the linear cut and f may disagree
    assert (found[inside] >= 0).all() and (found[f(w) < -0.01] < 0).all()
    hit = found >= 0
    assert found.dtype == np.int64 and np.isnan(local[~hit]).all()
    np.testing.assert_allclose(
        np.einsum("pk,pkn->pn", local[hit], cx.points[cx.simplex_array[found[hit]]]), w[hit], atol=1e-12
    )
    assert (local[hit] >= 0).all()
    np.testing.assert_allclose(local[hit].sum(axis=1), 1.0)


def test_parts_and_their_sizes():
    """Two triangles apart and a stray vertex: parts numbered by size, -1 outside; part_sizes
    gives each part's simplices and top dimension; the repr counts simplices by dimension.
    Kills parts_of__mutmut_10 and _20, part_sizes__mutmut_10 and _20, __repr____mutmut_10."""
    pts = np.array([[1, 0, 0], [0.6, 0.4, 0], [0.6, 0, 0.4], [0.5, 0.4, 0.1], [0, 1, 0], [0, 0.6, 0.4], [0, 0, 1]])
    cx = SimplicialComplex(pts, [(4, 5), (0, 1, 2), (1, 2, 3), (6,)])
    np.testing.assert_array_equal(
        cx.parts_of([[0.8, 0.1, 0.1], [0, 0.8, 0.2], [0, 0, 1], [0.2, 0.2, 0.6]]), [0, 1, 2, -1]
    )
    np.testing.assert_array_equal(cx.part_sizes(), [[2, 2], [1, 1], [1, 0]])
    assert repr(cx) == "SimplicialComplex(7 vertices; 4 simplices: 2 of dim 2, 1 of dim 1, 1 of dim 0)"
    assert repr(SimplicialComplex(np.zeros((0, 3)), [])) == "SimplicialComplex(0 vertices; 0 simplices: none)"
