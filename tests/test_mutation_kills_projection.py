"""Projection behaviour that mutation testing found unchecked (scripts/mutation.sh projection):
the shape check of `project_point_to_simplex` and branch and bound's pruning."""

from __future__ import annotations

import re

import numpy as np
import pytest

from sfwidgets.ops import project, project_point_to_simplex
from strategies import build_labelled_complex, make_space, random_drawings
from test_projection import target_for


@pytest.mark.parametrize(
    ("G", "b", "shapes"),
    [
        (np.zeros((2, 3)), np.zeros(2), "(2, 3) and (2,)"),  # G not square (b fits its rows)
        (np.zeros(3), np.zeros(3), "(3,) and (3,)"),  # G not a matrix
        (np.eye(2), np.zeros(3), "(2, 2) and (3,)"),  # b of another size
    ],
)
def test_project_point_to_simplex_names_mismatched_shapes(G, b, shapes):
    with pytest.raises(ValueError, match="^" + re.escape(f"expected G (k, k) and b (k,), got {shapes}") + "$"):
        project_point_to_simplex(G, b, 0.0)


def test_project_point_to_simplex_takes_integer_input():
    lam, dist = project_point_to_simplex(np.array([[1, 0], [0, 1]]), np.array([0, 0]), 1)
    np.testing.assert_allclose(lam, [0.5, 0.5])
    assert dist == pytest.approx(np.sqrt(1.5))  # |(0.5, 0.5) - K|^2 = 0.5 - 0 + 1


def test_branch_and_bound_prunes_cells():
    """bnb finds brute force's answer while projecting fewer cells and simplices than the mesh has
    (the point of the bound): a bound slack that lets every cell through evaluates them all."""
    rng = np.random.default_rng(7)
    cx = build_labelled_complex(rng, 3, 3, 0.6)
    space = make_space(cx, random_drawings(rng, 4, 30))
    for _ in range(5):
        K = target_for(space, rng)
        bnb, brute = project(space, K, "bnb"), project(space, K, "brute")
        assert bnb.distance == pytest.approx(brute.distance, rel=1e-9)
        assert brute.evaluated == len(space.mesh)
        assert bnb.evaluated < brute.evaluated, (bnb.evaluated, brute.evaluated)


def test_image_space_names_example_parameters_of_the_wrong_shape():
    """One row of rendering parameters per example drawing: a row missing or too many, or a row of
    the wrong length, is refused naming both shapes (not a crash later inside a projection)."""
    from sfwidgets.geometry.rendering import rendering_map
    from sfwidgets.ops import ImageSpace

    rng = np.random.default_rng(1)
    cx = build_labelled_complex(rng, 3, 2, 0.8)
    drawings = random_drawings(rng, cx.n_d, 6)
    rmap = rendering_map("linear", drawings[0])
    P = rmap.params_batch(drawings)
    ImageSpace(cx, rmap, P)  # the right shape
    for bad in (P[:2], np.vstack([P, P[:1]]), P[:, :-1], P[0]):
        with pytest.raises(
            ValueError,
            match=re.escape(
                f"example_params must have shape ({cx.n_d}, {P.shape[1]}) "
                f"(one row per example drawing), got {bad.shape}"
            ),
        ):
            ImageSpace(cx, rmap, bad)


@pytest.mark.parametrize("seed", range(5))
def test_a_target_over_a_tetrahedrons_interior_projects_to_its_foot(seed):
    """Four vertex images in 6-D and a target at a known height over an interior point of their
    tetrahedron: the closest point is that foot (all four coordinates non-zero) at that height.
    The four-vertex face is solved with the 3 x 3 adjugate. Kills _psd_solve__mutmut_70 (the
    cofactor signs dropped: a wrong point of the face, or a face refused as infeasible)."""
    rng = np.random.default_rng(seed)
    V = rng.normal(size=(4, 6))
    lam0 = rng.dirichlet(np.ones(4))
    edges = (V[1:] - V[0]).T  # (6, 3)
    q, _ = np.linalg.qr(np.hstack([edges, rng.normal(size=(6, 1))]))
    normal = q[:, 3]  # orthogonal to the tetrahedron's affine hull
    height = 0.1 + rng.random()
    K = lam0 @ V + height * normal
    lam, dist = project_point_to_simplex(V @ V.T, V @ K, K @ K)
    np.testing.assert_allclose(lam, lam0, atol=1e-9)
    assert dist == pytest.approx(height, rel=1e-9)
