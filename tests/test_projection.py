"""Projection: branch and bound == brute force == an independent QP, in image space."""

from __future__ import annotations

import itertools

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from scipy.optimize import minimize

from sfwidgets.complex import SimplicialComplex
from sfwidgets.geometry.drawing import Drawing
from sfwidgets.ops import ImageSpace, project, project_point_to_simplex, project_simplices
from strategies import build_labelled_complex, font_complex, make_space, random_drawings, seeds, spaces

RTOL = 1e-9


def reference(space: ImageSpace, K: np.ndarray) -> tuple[float, np.ndarray]:
    """Closest point by enumerating every face of every simplex with a direct image-space lstsq."""
    V_all = space.vertex_images
    best = (np.inf, None)
    for simp in space.mesh.simplices:
        V = V_all[list(simp)]
        for f in range(1, len(simp) + 1):
            for F in itertools.combinations(range(len(simp)), f):
                VF = V[list(F)]
                if f == 1:
                    point = VF[0]
                else:
                    D = (VF[1:] - VF[0]).T
                    alpha = np.linalg.lstsq(D, K - VF[0], rcond=None)[0]
                    lam = np.concatenate([[1 - alpha.sum()], alpha])
                    if lam.min() < -1e-10:
                        continue
                    point = np.clip(lam, 0, None) @ VF / np.clip(lam, 0, None).sum()
                d = float(np.linalg.norm(point - K))
                if d < best[0]:
                    best = (d, point)
    return best


def paper_rule(V: np.ndarray, K: np.ndarray) -> np.ndarray:
    """The paper's rule: drop every vertex with a negative coordinate at once, then recurse."""
    idx = list(range(len(V)))
    while True:
        if len(idx) == 1:
            return V[idx[0]]
        p0 = V[idx[0]]
        D = (V[idx[1:]] - p0).T
        a = np.linalg.lstsq(D, K - p0, rcond=None)[0]
        if (a < 0).any():
            idx = [idx[0]] + [i for i, x in zip(idx[1:], a) if x >= 0]
        elif a.sum() > 1:
            idx = idx[1:]
        else:
            return p0 + D @ a


def point_space(points_2d, simplices) -> ImageSpace:
    """Examples that are 1-point drawings at the given positions; complex over the given simplices."""
    drawings = [Drawing([np.array([p], dtype=float)]) for p in points_2d]
    n = len(points_2d)
    return make_space(SimplicialComplex(np.eye(n), simplices), drawings)


def target_for(space: ImageSpace, rng) -> np.ndarray:
    X = space.example_images
    spread = float(np.ptp(X)) + 1.0
    kind = rng.integers(3)
    if kind == 0:  # a blend of the examples (may be inside the complex)
        return rng.dirichlet(np.ones(len(X))) @ X
    if kind == 1:
        return rng.dirichlet(np.ones(len(X))) @ X + rng.normal(size=X.shape[1]) * 0.2 * spread
    return rng.normal(size=X.shape[1]) * spread


def check_same(space, K, res, ref_d, ref_point):
    scale = float(np.abs(space.vertex_images).max()) + float(np.abs(K).max()) + 1.0
    assert res.distance == pytest.approx(ref_d, rel=RTOL, abs=RTOL * scale)
    np.testing.assert_allclose(res.image.reshape(-1), ref_point, rtol=0, atol=1e-7 * scale)
    assert space.complex.contains(res.weights[None])[0]


@settings(max_examples=40, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(spaces(), seeds)
def test_bnb_equals_brute_equals_reference(space_rng, seed):
    space, _ = space_rng
    rng = np.random.default_rng(seed)
    K = target_for(space, rng)
    ref_d, ref_point = reference(space, K)
    brute = project(space, K, method="brute")
    bnb = project(space, K, method="bnb")
    check_same(space, K, brute, ref_d, ref_point)
    check_same(space, K, bnb, ref_d, ref_point)


@pytest.mark.parametrize("name", ["robotoflex_y_3masters", "robotoflex_guillemotright_3masters"])
def test_bnb_on_glyph_family(name):
    """Real registered drawings (Roboto Flex), complex from the fonts' labelling rule; the targets
    are the illegal blends (what one projects in practice) and some random drawings."""
    cx, drawings = font_complex(name, 4)
    space = make_space(cx, drawings)
    rng = np.random.default_rng(len(name))
    W = rng.dirichlet(np.ones(3), 300)
    targets = list(space.render_weights(W[~cx.contains(W)][:40])) + [target_for(space, rng) for _ in range(5)]
    for K in targets:
        bnb, brute = project(space, K, "bnb"), project(space, K, "brute")
        assert bnb.distance == pytest.approx(brute.distance, rel=RTOL)
        np.testing.assert_allclose(bnb.image, brute.image, atol=1e-7 * np.abs(K).max())
        assert 0 < bnb.evaluated


def test_bnb_on_deeper_hierarchy_matches_brute():
    rng = np.random.default_rng(7)
    cx = build_labelled_complex(rng, 3, 3, 0.6)
    space = make_space(cx, random_drawings(rng, 4, 30))
    for _ in range(5):
        K = target_for(space, rng)
        bnb, brute = project(space, K, "bnb"), project(space, K, "brute")
        assert bnb.distance == pytest.approx(brute.distance, rel=RTOL)


def test_paper_rule_lands_on_the_wrong_face_of_an_obtuse_triangle():
    V = np.array([[0.0, 0.0], [1.0, 0.0], [-1.0, 0.25]])  # obtuse at V[0]
    K = np.array([-2.0, -1.0])
    wrong = paper_rule(V, K)
    np.testing.assert_allclose(wrong, V[0])  # the rule drops V[2] and ends at V[0], distance sqrt(5)
    G = V @ V.T
    lam, dist = project_point_to_simplex(G, V @ K, K @ K)
    np.testing.assert_allclose(lam, [0.0, 0.0, 1.0], atol=1e-12)  # the true closest point is V[2]
    assert dist == pytest.approx(np.linalg.norm(V[2] - K), rel=1e-12)
    assert dist < np.linalg.norm(wrong - K) - 0.5
    space = point_space(V, [(0, 1, 2)])
    res = project(space, K)
    np.testing.assert_allclose(res.weights, [0, 0, 1], atol=1e-12)


@settings(max_examples=60, deadline=None)
@given(seeds, st.integers(1, 6))
def test_single_simplex_matches_slsqp(seed, k):
    rng = np.random.default_rng(seed)
    dim = int(rng.integers(1, 8))
    V = rng.normal(size=(k, dim))
    K = rng.normal(size=dim) * 2
    lam, dist = project_point_to_simplex(V @ V.T, V @ K, K @ K)
    assert lam.min() >= 0 and lam.sum() == pytest.approx(1.0, abs=1e-12)
    assert dist == pytest.approx(np.linalg.norm(lam @ V - K), rel=1e-6, abs=1e-6)
    res = minimize(
        lambda x: np.sum((x @ V - K) ** 2),
        np.full(k, 1 / k),
        method="SLSQP",
        bounds=[(0, 1)] * k,
        constraints=[{"type": "eq", "fun": lambda x: x.sum() - 1}],
        options={"ftol": 1e-14, "maxiter": 500},
    )
    assert dist <= np.sqrt(max(res.fun, 0)) + 1e-6


def test_ties_go_to_the_smaller_face_so_weights_are_sparse():
    """A target on a proper face gets exactly zero weight off that face: the larger faces reach
    the same distance up to rounding, and the docstring's tie rule keeps the smaller one."""
    rng = np.random.default_rng(7)
    n, k, dim = 2000, 4, 6
    V = rng.normal(size=(n, k, dim))
    on_face = rng.random((n, k)) < 0.5
    on_face[np.arange(n), rng.integers(k, size=n)] = True  # at least one vertex
    on_face[on_face.all(axis=1), 0] = False  # a proper face: at least one vertex off it
    lam_true = np.where(on_face, rng.random((n, k)) + 0.1, 0.0)
    lam_true /= lam_true.sum(axis=1, keepdims=True)
    K = np.einsum("nk,nkd->nd", lam_true, V)
    G = np.einsum("nid,njd->nij", V, V)
    lam, d2 = project_simplices(G, np.einsum("nkd,nd->nk", V, K), np.einsum("nd,nd->n", K, K))
    assert np.sqrt(d2).max() < 1e-6
    np.testing.assert_allclose(lam, lam_true, atol=1e-9)
    off = np.abs(np.where(on_face, 0.0, lam))
    assert np.count_nonzero(off) == 0, (
        f"{np.count_nonzero(off.any(axis=1))} of {n} targets on a face got weight up to {off.max():.1e} off it"
    )


@pytest.mark.parametrize(
    "points",
    [
        [[0.0, 0.0], [0.0, 0.0], [1.0, 1.0]],  # two identical drawings
        [[0.0, 0.0], [1.0, 1.0], [2.0, 2.0]],  # collinear drawings
        [[3.0, 1.0], [3.0, 1.0], [3.0, 1.0]],  # all identical
    ],
)
def test_degenerate_drawings(points):
    space = point_space(points, [(0, 1, 2)])
    for K in ([5.0, -2.0], [1.0, 1.0], [0.5, 0.6], [-4.0, 0.0]):
        K = np.array(K)
        res = project(space, K)
        assert np.all(np.isfinite(res.weights))
        ref_d, ref_point = reference(space, K)
        check_same(space, K, res, ref_d, ref_point)


def test_mixed_dimension_and_lone_vertex():
    pts = [[0.0, 0.0], [1.0, 0.0], [0.0, 1.0], [5.0, 5.0]]
    space = point_space(pts, [(0, 1), (1, 2), (3,)])
    for K in ([0.4, 0.4], [6.0, 6.0], [-1.0, -1.0], [0.0, 3.0]):
        K = np.array(K)
        ref_d, ref_point = reference(space, K)
        check_same(space, K, project(space, K), ref_d, ref_point)


@pytest.mark.parametrize("d, level, refine", [(2, 1, 2), (3, 1, 2), (4, 1, 1), (4, 0, 2)])
def test_refined_mesh_is_conforming(d, level, refine):
    """Refining a complex that fills the simplex: boundary facets (in one simplex only) must add up
    to the simplex's boundary, which fails if neighbours split a shared face differently."""
    from sfwidgets.geometry.simplex import simplex_volumes
    from sfwidgets.geometry.subdivision import subdivision_level
    from sfwidgets.ops import refine_complex
    from strategies import complex_from_labels

    cx = complex_from_labels(d, level, np.ones(len(subdivision_level(d, level).weights), dtype=bool))
    fine, parent = refine_complex(cx, refine)
    assert len(fine) == len(cx) * 2 ** (d * refine)
    assert np.sum(fine.volumes) == pytest.approx(np.sum(cx.volumes))
    assert set(parent.tolist()) == set(range(len(cx)))
    count: dict = {}
    for s in fine.simplices:
        for f in itertools.combinations(sorted(s), d):
            count[f] = count.get(f, 0) + 1
    assert max(count.values()) == 2
    outer = [f for f, c in count.items() if c == 1]
    area = simplex_volumes(fine.points[np.array(outer)]).sum()
    expected = (d + 1) * simplex_volumes(np.eye(d + 1)[None, :d]).item()
    assert area == pytest.approx(expected)


def test_intrinsic_projection_improves_with_refinement():
    cx, drawings = font_complex("robotoflex_guillemotright_3masters", 2)
    rng = np.random.default_rng(3)
    spaces_by_level = {r: make_space(cx, drawings, rendering="intrinsic", refine=r) for r in (0, 1, 3)}
    ref_space = spaces_by_level[3]
    err = {0: [], 1: []}
    for _ in range(8):
        K = ref_space.render_weights(rng.dirichlet(np.ones(3)))[0] + rng.normal(size=(14, 2)) * 5
        ref = project(ref_space, K)
        for r in (0, 1):
            res = project(spaces_by_level[r], K)
            assert cx.contains(res.weights[None])[0]
            assert res.distance == pytest.approx(np.linalg.norm(res.image - K))
            err[r].append(res.distance - ref.distance)
    assert np.mean(err[1]) <= np.mean(err[0]) + 1e-9


def test_bad_targets_are_refused():
    space = point_space([[0, 0], [1, 0], [0, 1]], [(0, 1, 2)])
    with pytest.raises(ValueError, match="points"):
        project(space, np.zeros((3, 2)))
    with pytest.raises(ValueError, match="NaN"):
        project(space, [np.nan, 0.0])
    with pytest.raises(ValueError, match="method"):
        project(space, [0.0, 0.0], method="fast")
