"""Tests that kill the surviving mutants of authoring/cutting.py (scripts/mutation.sh cutting):
each names the mutant it kills; each was seen to fail with that mutant planted."""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.optimize import brentq

from sfwidgets.authoring.cutting import CUT_MARGIN, cut_complex, edge_roots
from sfwidgets.authoring.refinement import RefinedMesh, refine_boundary


@pytest.mark.parametrize(
    "f",
    [lambda t: 0.3 - t**3, lambda t: 0.25 - t**2, lambda t: math.cos(2.0 * t) - 0.5],
    ids=["cubic", "square", "cosine"],
)
def test_edge_roots_find_fs_zero_in_a_few_steps(f):
    """On a smooth f whose graph bends one way along the edge, plain regula falsi keeps one end
    and creeps towards the zero; the Illinois variant halves the kept end's value and is within
    1e-4 of the zero after ROOT_STEPS steps. Kills edge_roots__mutmut_60 (the legal end halved
    when the illegal end was not kept twice: 1e-3 off on the cubic)."""
    wa, wb = np.array([[1.0, 0.0, 0.0]]), np.array([[0.0, 0.0, 1.0]])
    t = edge_roots(wa, wb, np.array([f(0.0)]), np.array([f(1.0)]), lambda w: np.array([f(x) for x in w[:, 2]]))
    assert abs(t[0] - brentq(f, 0.0, 1.0, xtol=1e-15)) < 1e-4


def test_a_mesh_without_a_mixed_leaf_cuts_nothing():
    """With every point legal the complex is the whole mesh, with none it is empty, and neither
    has a cut point. Kills cut_complex__mutmut_140 (`np.zeros(None)` for the empty list of cut
    points: a TypeError whenever no leaf is mixed), _190 (`np.zeros(dtype=...)` for no mesh
    point used: a TypeError) and _200 (one point (0, 0, 0) in the empty complex)."""
    mesh = RefinedMesh.uniform(2, 2)
    whole = cut_complex(mesh, np.ones(len(mesh.codes)))
    assert len(whole) == len(mesh.leaves) and whole.n_vertices == len(mesh.codes)
    np.testing.assert_allclose(whole.volumes.sum(), math.sqrt(3) / 2)  # the unit triangle's area
    empty = cut_complex(mesh, -np.ones(len(mesh.codes)))
    assert len(empty) == 0 and empty.n_vertices == 0


@pytest.mark.parametrize("f_legal", [1e-9, 5e-324])  # the smallest positive float too
def test_a_cut_point_keeps_its_margin_from_a_barely_legal_vertex(f_legal):
    """A legal vertex with f just above 0 puts the linear cut almost on it; the cut points stay
    CUT_MARGIN of the edge away (no sliver simplices). Kills cut_complex__mutmut_170 (no lower
    clip: the legal part became a triangle 1e-9 wide)."""
    mesh = RefinedMesh.uniform(2, 0)  # one leaf: the corners
    values = np.where(mesh.weights[:, 2] == 1.0, f_legal, -1.0)
    cx = cut_complex(mesh, values)
    assert len(cx) == 1 and cx.n_vertices == 3
    cuts = cx.points[cx.points[:, 2] < 1.0]
    np.testing.assert_allclose(np.sort(cuts, axis=1), [[0.0, CUT_MARGIN, 1.0 - CUT_MARGIN]] * 2)
    assert cx.volumes[0] > 0.5 * CUT_MARGIN**2


def test_each_cut_simplex_carries_the_depth_of_the_leaf_it_lies_in():
    """`hierarchy.refined_depth` (what the 3-D view colours) is, for each simplex of the cut
    complex, the bisections below its base leaf of the mesh leaf it lies in: found here by
    locating the simplex's centroid among the leaves. Kills cut_complex__mutmut_220 (no
    refined_depth: the view showed no refinement)."""
    mesh = RefinedMesh.uniform(2, 1)
    f = lambda w: 0.55 - w[:, 0] - 0.3 * w[:, 1] ** 2  # noqa: E731
    mesh = refine_boundary(mesh, lambda idx: f(mesh.weights[idx]) > 0, 10**4, 3)
    cx = cut_complex(mesh, f(mesh.weights))
    depth = cx.hierarchy.refined_depth
    assert depth is not None and depth.shape == (len(cx),) and depth.max() == 3 and depth.min() == 0
    centroids = cx.points[cx.simplex_array].mean(axis=1)  # (S, 3)
    inv = np.linalg.inv(mesh.weights[mesh.leaves])  # (L, 3, 3): barycentric coordinates = w @ inv
    lam = np.einsum("sn,lnm->slm", centroids, inv)
    inside = lam.min(axis=2) >= -1e-12
    assert (inside.sum(axis=1) == 1).all()  # a centroid is interior to one leaf
    np.testing.assert_array_equal(depth, mesh.generation[inside.argmax(axis=1)])


def test_a_leaf_whose_first_point_is_illegal_keeps_the_rest():
    """Mesh point 0 (the last drawing's corner) illegal, the other corners legal, f linear: the
    legal part is the triangle without its corner at point 0, cut at the two edges' midpoints, 3/4
    of the area. Kills cut_complex__mutmut_115 (`b > 0`: cut points on edges to point 0 were left
    out, and the simplices pointed at other points)."""
    mesh = RefinedMesh.uniform(2, 0)
    assert mesh.weights[0].tolist() == [0.0, 0.0, 1.0]
    cx = cut_complex(mesh, np.array([-1.0, 1.0, 1.0]))
    np.testing.assert_allclose(cx.volumes.sum(), 0.75 * math.sqrt(3) / 2)
    cuts = cx.points[cx.points.max(axis=1) < 1.0]
    np.testing.assert_allclose(cuts[np.lexsort(cuts.T[::-1])], [[0.0, 0.5, 0.5], [0.5, 0.0, 0.5]])
    assert cx.contains(np.array([[0.4, 0.4, 0.2], [0.1, 0.1, 0.8]])).tolist() == [True, False]
