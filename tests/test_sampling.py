"""Sampling: samples are inside, simplices are chosen by volume x density^(k-1), `near` is exact."""

from __future__ import annotations

import warnings

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.stats import chisquare

from sfwidgets.complex import SimplicialComplex
from sfwidgets.ops import sample
from strategies import (
    bad_weights,
    build_labelled_complex,
    delaunay_complexes,
    labelled_complexes,
    non_finite,
    not_integers,
    seeds,
)


@settings(max_examples=40, deadline=None)
@given(st.one_of(delaunay_complexes(), labelled_complexes()), seeds, st.floats(0.2, 5.0))
def test_samples_are_inside(cx, seed, density):
    W = sample(cx, 64, np.random.default_rng(seed), density=density)
    assert W.shape == (64, cx.n_d)
    assert cx.contains(W).all()
    np.testing.assert_allclose(W.sum(axis=1), 1.0, atol=1e-12)


def mixed_complex() -> SimplicialComplex:
    """Two triangles of different areas, a hanging edge and a lone vertex."""
    pts = np.array(
        [
            [1, 0, 0],
            [0, 1, 0],
            [0, 0, 1],
            [0.5, 0.5, 0],
            [0.5, 0, 0.5],
            [0.2, 0.4, 0.4],
            [0.1, 0.1, 0.8],
            [0.4, 0.1, 0.5],
        ]
    )
    return SimplicialComplex(pts, [(0, 3, 4), (3, 1, 5), (2, 6), (7,)])


@pytest.mark.parametrize("density", [1.0, 4.0])
def test_counts_follow_volume_weights(density):
    cx = mixed_complex()
    n = 20_000
    W = sample(cx, n, np.random.default_rng(11), density=density)
    found, _ = cx.locate(W)
    assert (found >= 0).all()
    observed = np.bincount(found, minlength=len(cx))
    weight = cx.volumes * density ** (cx.sizes - 1.0)
    expected = n * weight / weight.sum()
    assert chisquare(observed, expected).pvalue > 1e-3
    # and the test can tell: the counts are not those of plain (density-free) volumes mixed with edges
    if density != 1.0:
        wrong = n * cx.volumes / cx.volumes.sum()
        assert chisquare(observed, wrong).pvalue < 1e-6


def test_counts_on_subdivision_complex():
    cx = build_labelled_complex(np.random.default_rng(5), 2, 2, 0.75)
    n = 20_000
    W = sample(cx, n, np.random.default_rng(2), density=2.0)
    found, _ = cx.locate(W)
    observed = np.bincount(found, minlength=len(cx))
    weight = cx.volumes * 2.0 ** (cx.sizes - 1.0)
    assert chisquare(observed, n * weight / weight.sum()).pvalue > 1e-3


def test_near_matches_the_gaussian_weighted_density():
    """Per-simplex counts of `near` samples match a large uniform sample weighted by the Gaussian."""
    cx = build_labelled_complex(np.random.default_rng(8), 2, 2, 0.8)
    w0 = np.array([0.6, 0.3, 0.1])
    spread = 0.15
    W = sample(cx, 6000, np.random.default_rng(1), near=w0, spread=spread)
    assert cx.contains(W).all()
    found, _ = cx.locate(W)
    observed = np.bincount(found, minlength=len(cx))
    U = sample(cx, 400_000, np.random.default_rng(2))
    g = np.exp(-((U - w0) ** 2).sum(axis=1) / (2 * spread**2))
    fu, _ = cx.locate(U)
    ref = np.bincount(fu, weights=g, minlength=len(cx))
    expected = len(W) * ref / ref.sum()
    keep = expected > 5
    obs = observed[keep] * (expected[keep].sum() / observed[keep].sum())
    assert chisquare(obs, expected[keep]).pvalue > 1e-3
    plain = sample(cx, 6000, np.random.default_rng(1))
    assert np.linalg.norm(W - w0, axis=1).mean() < np.linalg.norm(plain - w0, axis=1).mean()


def test_seeds_reproduce_and_errors_are_clear():
    cx = mixed_complex()
    np.testing.assert_array_equal(sample(cx, 10, 3), sample(cx, 10, 3))
    assert sample(cx, 0, 1).shape == (0, 3)
    with pytest.raises(ValueError, match="k must"):
        sample(cx, -1, 0)
    with pytest.raises(ValueError, match="density"):
        sample(cx, 5, 0, density=0)
    with pytest.raises(ValueError, match="near"):
        sample(cx, 5, 0, near=[0.5, 0.5])
    with pytest.raises(ValueError, match="spread"):
        sample(cx, 5, 0, near=[0.5, 0.5, 0], spread=0)
    with pytest.raises(ValueError, match="no simplices"):
        sample(SimplicialComplex(np.eye(3), []), 5, 0)


@settings(max_examples=40, deadline=None)
@given(st.one_of(delaunay_complexes(), labelled_complexes()), seeds, st.integers(0, 200))
def test_k_rows_for_every_k_in_range(cx, seed, k):
    assert sample(cx, k, seed).shape == (k, cx.n_d)


@settings(max_examples=60, deadline=None)
@given(labelled_complexes(), not_integers)
def test_non_integer_k_is_refused_not_truncated(cx, k):
    with pytest.raises(ValueError, match="k must be an integer"):
        sample(cx, k, 0)


@settings(max_examples=40, deadline=None)
@given(labelled_complexes(), st.one_of(non_finite, st.floats(max_value=0.0)), st.sampled_from(["density", "spread"]))
def test_density_and_spread_must_be_positive_and_finite(cx, value, which):
    kw = {"density": value} if which == "density" else {"near": np.eye(cx.n_d)[0], "spread": value}
    with pytest.raises(ValueError, match=f"{which} must be a finite number > 0"):
        sample(cx, 3, 0, **kw)


@settings(max_examples=40, deadline=None)
@given(labelled_complexes(), st.data())
def test_near_must_be_convex_weights(cx, data):
    with pytest.raises(ValueError, match="near"):
        sample(cx, 3, 0, near=data.draw(bad_weights(cx.n_d)))


def degenerate_complex() -> SimplicialComplex:
    """A flat triangle (collinear weight points, volume 0) and an edge of positive length."""
    pts = np.array([[1, 0, 0], [0.5, 0.5, 0], [0, 1, 0], [0, 0, 1], [0.1, 0.1, 0.8]])
    return SimplicialComplex(pts, [(0, 1, 2), (3, 4)])


def test_zero_volume_simplices_are_never_sampled_and_raise_nothing():
    cx = degenerate_complex()
    assert cx.volumes[0] == 0
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # no log(0) warning either
        W = sample(cx, 200, 4)
        found, _ = cx.locate(W)
        assert np.all(found == 1)
        V = sample(cx, 50, 4, near=[1.0, 0.0, 0.0], spread=0.3)  # nearest the flat triangle: still the edge
        assert np.all(cx.locate(V)[0] == 1)
    with pytest.raises(ValueError, match=r"^every simplex of the complex has zero volume: nothing to sample from$"):
        sample(SimplicialComplex(cx.points, [(0, 1, 2)]), 5, 0)
    with pytest.raises(ValueError, match=r"^the complex has no simplices: there is no legal drawing to sample$"):
        sample(SimplicialComplex(np.eye(3), []), 5, 0)


def test_tiny_density_samples_the_lowest_dimension():
    """density**(k - 1) far below the float range still compares simplices (in logs)."""
    cx = mixed_complex()
    W = sample(cx, 100, 5, density=1e-200)
    found, _ = cx.locate(W)
    assert set(found.tolist()) == {3}  # the lone vertex: k = 1 has no density factor
    no_vertex = SimplicialComplex(cx.points, cx.simplices[:3])  # every weight about 1e-200 or less
    assert set(no_vertex.locate(sample(no_vertex, 100, 5, density=1e-200))[0].tolist()) == {2}  # the edge
    np.testing.assert_array_equal(sample(cx, 50, 6), sample(cx, 50, 6, density=1.0))  # the documented default


def test_near_outside_the_complex_gathers_at_its_closest_point():
    """A narrow Gaussian around an illegal drawing: the samples sit at the legal point nearest to it,
    found in a few proposals because every simplex is proposed by its distance to w0."""
    cx = mixed_complex()
    w0 = np.array([0.0, 0.5, 0.5])  # outside; the closest legal points are on an edge of the second triangle
    d_min = np.linalg.norm(sample(cx, 200_000, 1) - w0, axis=1).min()  # 0.232
    W = sample(cx, 20, 7, near=w0, spread=0.007)  # every simplex's Gaussian factor is below 1e-230
    assert np.all(cx.locate(W)[0] == 1)
    d = np.linalg.norm(W - w0, axis=1)
    assert d.min() > d_min - 0.005 and d.max() < d_min + 0.015
    np.testing.assert_array_equal(sample(cx, 30, 8, near=w0), sample(cx, 30, 8, near=w0, spread=0.1))  # default


def test_near_sampling_gives_up_with_a_clear_error(monkeypatch):
    monkeypatch.setattr("sfwidgets.ops.sampling.MAX_PROPOSALS", 1_500_000)  # more than one batch (1e6) holds
    cx = SimplicialComplex(np.eye(3), [(0, 1, 2)])
    with pytest.raises(
        ValueError,
        match=r"^near-sampling accepted only \d+ of 50 samples in \d+ proposals: "
        r"spread=1e-06 is too small for this complex; use a larger spread$",
    ):
        sample(cx, 50, 0, near=[0.2, 0.3, 0.5], spread=1e-6)
