"""Degenerate sets and registration faults: mismatches are named; identical or collinear example
drawings (a simplex whose image is flat) still give exact projection and tugging, checked against
a brute-force convex QP per simplex (scipy SLSQP), with no division by zero or NaN."""

from __future__ import annotations

import warnings

import numpy as np
import pytest
from scipy.optimize import minimize

import sfwidgets as sf
from sfwidgets.complex import SimplicialComplex
from sfwidgets.geometry.registration import RegistrationError, check_registered, register

SQUARE = np.array([[0, 0], [1, 0], [1, 1], [0, 1]], dtype=float)
STICK = np.array([[0, 2], [0.5, 2.5], [1, 2]], dtype=float)


def drawing(shift, scale=1.0) -> sf.Drawing:
    s = np.asarray(shift, dtype=float)
    return sf.Drawing([SQUARE * scale + s, STICK * scale + s], closed=[True, False])


A, B, C = drawing((0, 0)), drawing((4, 0)), drawing((0, 4), scale=1.5)
MID = A.with_points((A.points + C.points) / 2)  # d2 = (d1 + d3) / 2: the three images are collinear
SETS = {
    "two identical of three": [A, A, C],
    "collinear": [A, MID, C],
    "all identical": [A, A, A],
    "two identical of two": [A, A],
    "identical and collinear of four": [A, MID, C, A],
}


def strict():
    """Any numpy floating-point error or warning fails the test (division by zero, invalid, overflow)."""
    ctx = warnings.catch_warnings()
    ctx.__enter__()
    warnings.simplefilter("error")
    err = np.errstate(divide="raise", invalid="raise", over="raise")
    err.__enter__()
    return ctx, err


def leave(ctx, err):
    err.__exit__(None, None, None)
    ctx.__exit__(None, None, None)


def built(drawings, oracle=lambda d: True):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", sf.DegenerateSimplexWarning)  # expected here: tested below
        fam = sf.Family(drawings, strategy="paper", max_level=3 if len(drawings) < 4 else 2, seed=1)
    fam.classify_with(oracle, budget=10_000)
    fam.build()
    return fam


def qp_min(V: np.ndarray, K: np.ndarray) -> float:
    """min |lam @ V - K| over the probability simplex, by SLSQP (an independent solver)."""
    k = len(V)
    res = minimize(
        lambda x: float(np.sum((x @ V - K) ** 2)),
        np.full(k, 1.0 / k),
        jac=lambda x: 2 * (x @ V - K) @ V.T,
        method="SLSQP",
        bounds=[(0, 1)] * k,
        constraints=[{"type": "eq", "fun": lambda x: x.sum() - 1, "jac": lambda x: np.ones(k)}],
        options={"ftol": 1e-15, "maxiter": 500},
    )
    return float(np.sqrt(max(res.fun, 0.0)))  # convex: one start is enough


def brute_distance(fam, images: np.ndarray, K: np.ndarray) -> float:
    """Smallest distance from K to the image of any simplex of the complex (vertex images (m, D))."""
    cx = fam.complex
    return min(qp_min(images[list(s)], K) for s in cx.simplices)


TARGETS = [np.array([5.0, -2.0]), np.array([0.5, 0.5]), np.array([-3.0, 7.0]), np.array([2.0, 2.0])]


@pytest.mark.parametrize("name", list(SETS))
def test_projection_of_degenerate_sets_matches_brute_force(name):
    fam = built(SETS[name], oracle=lambda d: bool(d.points[:, 0].min() < 1.5))
    vertex_images = fam.render_batch(fam.complex.points).reshape(len(fam.complex.points), -1)
    rng = np.random.default_rng(3)
    scale = float(np.abs(vertex_images).max()) + 1.0
    for k in range(4):
        w = rng.dirichlet(np.ones(fam.n_d))
        target = fam.render(w).points + rng.normal(size=(fam.template.n_points, 2)) * (0.1 + k)
        ctx, err = strict()
        try:
            res = fam.project(target)
        finally:
            leave(ctx, err)
        assert np.all(np.isfinite(res.weights)) and bool(fam.complex.contains(res.weights[None])[0])
        assert res.distance == pytest.approx(np.linalg.norm(res.drawing.points - target), rel=1e-9, abs=1e-9)
        ref = brute_distance(fam, vertex_images, target.reshape(-1))
        assert res.distance <= ref + 1e-7 * scale  # exact: never worse than an independent solver
        assert res.distance >= ref - 1e-5 * scale  # and SLSQP finds the same minimum


@pytest.mark.parametrize("name", list(SETS))
def test_tugging_of_degenerate_sets_reaches_the_brute_force_optimum(name):
    """On a complex that fills the simplex the handle's reachable set is convex, so tugging (a
    descent that slides along faces) must end at the brute-force closest position."""
    fam = built(SETS[name])
    whole = SimplicialComplex(np.eye(fam.n_d), [tuple(range(fam.n_d))])
    assert fam.complex.volumes.sum() == pytest.approx(whole.volumes[0])  # the complex fills the simplex
    n = fam.template.n_points
    rng = np.random.default_rng(5)
    for p in (0, 2, n - 1):
        for target in TARGETS:
            w0 = fam.sample(1, seed=int(rng.integers(1000)))[0]
            ctx, err = strict()
            try:
                res = fam.tug_result(w0, p, target)
            finally:
                leave(ctx, err)
            assert np.all(np.isfinite(res.weights)) and bool(fam.complex.contains(res.weights[None])[0])
            got = fam.render(res.weights).points[p]
            assert res.distance == pytest.approx(np.linalg.norm(got - target), abs=1e-9)
            assert np.all(np.diff(res.distances) <= 1e-9)  # never moves away
            ref = qp_min(fam.example_points[:, p, :], target)  # over the whole simplex
            assert res.distance == pytest.approx(ref, abs=1e-6 * (1 + np.abs(target).max()))


def test_all_identical_drawings_project_to_the_one_image():
    fam = built(SETS["all identical"])
    target = A.points + 0.25
    res = fam.project(target)
    assert res.distance == pytest.approx(np.linalg.norm(A.points - target))
    np.testing.assert_allclose(res.drawing.points, A.points)
    moved = fam.tug_result(np.array([1 / 3, 1 / 3, 1 / 3]), 0, [10.0, 10.0])
    assert moved.blocked and moved.iterations == 0  # nothing can move: blocked at once, no NaN


def test_degenerate_sets_sample_morph_and_save(tmp_path):
    for name, drawings in SETS.items():
        fam = built(drawings)
        W = fam.sample(50, seed=1)
        assert np.all(np.isfinite(fam.render_batch(W)))
        path = fam.morph(W[0], W[1], steps=10)
        assert np.all(fam.complex.contains(path))
        loaded = sf.Family.load(fam.save(tmp_path / f"{len(drawings)}.json"))
        assert loaded.answers == fam.answers, name


@pytest.mark.parametrize("name", list(SETS))
def test_degenerate_simplex_is_warned_about(name):
    with pytest.warns(sf.DegenerateSimplexWarning, match="degenerate simplex") as caught:
        sf.Family(SETS[name], strategy="paper", max_level=2)
    if name == "collinear":
        assert "blend of the others" in str(caught[0].message)
    else:
        assert "identical" in str(caught[0].message)


def test_a_proper_simplex_gives_no_degenerate_warning():
    with warnings.catch_warnings():
        warnings.simplefilter("error", sf.DegenerateSimplexWarning)
        sf.Family([A, B, C], strategy="paper", max_level=2)


# ---------------------------------------------------------------------------- registration faults
def test_registration_mismatches_name_drawing_curve_and_counts():
    short = sf.Drawing([SQUARE, STICK[:2]], closed=[True, False])
    with pytest.raises(RegistrationError, match=r"drawing 2, curve 1 has 2 points, drawing 0 has 3"):
        check_registered([A, B, short])
    with pytest.raises(RegistrationError, match=r"drawing 1 has 1 curves, drawing 0 has 2"):
        check_registered([A, sf.Drawing([SQUARE], closed=[True])])
    with pytest.raises(RegistrationError, match=r"drawing 1, curve 1 is closed, in drawing 0 it is open"):
        register([A, sf.Drawing([SQUARE, STICK], closed=[True, True])])
    with pytest.raises(
        ValueError,
        match=r"drawing 2 is not registered to drawing 0: 2 curves with point counts "
        r"\[4, 2\].*against 2 curves with point counts \[4, 3\]",
    ):
        sf.Family([A, B, short])
    with pytest.raises(
        RegistrationError,
        match=r"anchors\[0\] \(curve 1\), drawing 1: point index 9 is out of "
        r"range \(the curve has 3 points\)",
    ):
        register([A, B], anchors=[(1, [0, 9])])


def test_registering_degenerate_curves_gives_finite_points():
    """Zero-length curves (every point the same) and one-point curves resample without 0/0."""
    dot = sf.Drawing([np.zeros((1, 2)), np.full((3, 2), 7.0)], closed=[True, False])
    line = sf.Drawing([SQUARE, STICK], closed=[True, False])
    ctx, err = strict()
    try:
        out = register([dot, line], points_per_curve=[6, 5])
        again = register([line, dot], anchors=[(1, [0.5, 0.25])])
    finally:
        leave(ctx, err)
    for d in out + again:
        assert np.all(np.isfinite(d.points))
    assert out[0].counts == out[1].counts == [6, 5]
    np.testing.assert_allclose(out[0].curves[1], 7.0)
    fam = built(out)
    assert np.all(np.isfinite(fam.project(out[1].points + 0.5).weights))
