"""Simplex math (geometry.simplex): volumes, the regular embedding, barycentric coordinates."""

import itertools
import math
import warnings

import numpy as np
import pytest

from sfwidgets.geometry.simplex import barycentric_in, regular_simplex_embedding, simplex_volumes


def test_volumes_in_any_embedding_dimension():
    tri = np.array([[[0.0, 0.0, 0.0], [2.0, 0.0, 0.0], [0.0, 3.0, 0.0]]])  # a right triangle in 3-D
    assert simplex_volumes(tri) == pytest.approx([3.0])
    tet = np.vstack([np.zeros((1, 3)), np.eye(3)])[None]
    assert simplex_volumes(tet) == pytest.approx([1 / 6])
    seg = np.array([[[1.0, 1.0], [4.0, 5.0]], [[0.0, 0.0], [0.0, 0.0]]])
    np.testing.assert_allclose(simplex_volumes(seg), [5.0, 0.0])  # a point-like segment has no length
    np.testing.assert_array_equal(simplex_volumes(np.zeros((2, 1, 4))), [1.0, 1.0])  # a vertex counts once
    flat = np.array(
        [
            [
                [0.1257302210933933, -0.1321048632913019, 0.6404226504432821],  # collinear: the Gram
                [0.230630338246433, -0.6677742364524129, 1.0020177053527668],  # determinant rounds
                [0.2625199785951138, -0.8306177500682229, 1.1119426183640846],
            ]
        ]
    )  # to -6e-17
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        assert simplex_volumes(flat)[0] == 0.0
    with pytest.raises(ValueError, match=r"expected \(s, k\+1, D\) vertices, got shape \(3, 2\)"):
        simplex_volumes(np.zeros((3, 2)))


@pytest.mark.parametrize("n", [2, 3, 4, 5, 6])
def test_regular_embedding_has_unit_edges_and_is_centred(n):
    e = regular_simplex_embedding(n)
    assert e.shape == (n, n - 1)
    for i, j in itertools.combinations(range(n), 2):
        assert np.linalg.norm(e[i] - e[j]) == pytest.approx(1.0, rel=1e-12)
    np.testing.assert_allclose(e.sum(axis=0), 0.0, atol=1e-12)
    assert simplex_volumes(e[None])[0] == pytest.approx(math.sqrt(n / 2 ** (n - 1)) / math.factorial(n - 1))


def test_regular_embedding_edge_cases():
    assert regular_simplex_embedding(1).shape == (1, 0)
    with pytest.raises(ValueError, match="^n must be at least 1$"):
        regular_simplex_embedding(0)


def test_barycentric_coordinates_and_residual():
    shift = np.array([3.0, -1.0, 2.0])  # the triangle away from the origin
    v = np.array([[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]]) + shift
    lam, resid = barycentric_in(np.array([[0.2, 0.3, 0.0], [0.5, 0.5, 2.0], [2.0, -1.0, 0.0]]) + shift, v)
    np.testing.assert_allclose(lam, [[0.5, 0.2, 0.3], [0.0, 0.5, 0.5], [0.0, 2.0, -1.0]], atol=1e-12)
    np.testing.assert_allclose(resid, [0.0, 2.0, 0.0], atol=1e-12)  # off the plane by 2; outside but in it
    lam1, resid1 = barycentric_in(np.array([0.25, 0.25, 0.0]) + shift, v)  # one point as a 1-D array
    assert lam1.shape == (1, 3) and resid1.shape == (1,)
    np.testing.assert_allclose(lam1[0], [0.5, 0.25, 0.25])
    lam0, resid0 = barycentric_in(np.array([[4.0, 5.0], [1.0, 1.0], [2.0, 3.0]]), np.array([[1.0, 1.0]]))
    np.testing.assert_array_equal(lam0, np.ones((3, 1)))  # a single vertex: weight 1, residual = distance
    np.testing.assert_allclose(resid0, [5.0, 0.0, math.sqrt(5.0)])
    lam2, resid2 = barycentric_in(np.array([[2.0, 1.0], [5.0, 3.0]]), np.array([[1.0, 1.0], [3.0, 1.0]]))  # a segment
    np.testing.assert_allclose(lam2, [[0.5, 0.5], [-1.0, 2.0]], atol=1e-12)
    np.testing.assert_allclose(resid2, [0.0, 2.0], atol=1e-12)
    lam_i, _ = barycentric_in(np.array([[1, 1]]), np.array([[0, 0], [3, 0], [0, 3]]))  # integer input
    np.testing.assert_allclose(lam_i, [[1 / 3, 1 / 3, 1 / 3]])
