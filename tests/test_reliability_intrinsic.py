"""Issue #20, item 13: the intrinsic rendering map's memory and payload scale like the linear map's.

Before: every mesh vertex's rendered image (vertices x points) was built for a tug and sent to the
tug canvas (23.6 MB for the 150-point hands, 95 GiB at 200,000 points). Now a tug renders the
dragged point's curve only, the canvas gets the example parameters (the browser renders:
js/intrinsic_map.js), and what still needs every vertex image (projection, morphing) is refused
up front with the estimate when it is over sfwidgets.checks.MAX_IMAGE_BYTES.
"""

from __future__ import annotations

import time
import tracemalloc

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from sfwidgets import Drawing
from sfwidgets.checks import ArgumentError
from sfwidgets.family import Family
from sfwidgets.ops import morph, project, tug
from strategies import build_labelled_complex, make_space


def _drawings(rng, n_d: int, n_curves: int, per_curve: int) -> list[Drawing]:
    """n_d registered drawings of n_curves closed curves (jittered circles) of per_curve points."""
    t = np.linspace(0, 2 * np.pi, per_curve, endpoint=False)
    ring = np.c_[np.cos(t), np.sin(t)]
    out = []
    for _ in range(n_d):
        curves = [ring * (1 + 0.2 * rng.random()) + [3.0 * c, rng.random()] for c in range(n_curves)]
        out.append(Drawing(curves, closed=True))
    return out


def _nbytes(arrays) -> int:
    """Bytes of every array in tug_arrays (nested dicts included)."""
    if isinstance(arrays, dict):
        return sum(_nbytes(v) for v in arrays.values())
    return arrays.nbytes if isinstance(arrays, np.ndarray) else 0


def test_intrinsic_tug_payload_is_the_linear_one_plus_the_example_parameters():
    rng = np.random.default_rng(1)
    cx = build_labelled_complex(rng, 2, 4, 1.0)  # 153 vertices
    ds = _drawings(rng, 3, 4, 50)
    lin, intr = make_space(cx, ds), make_space(cx, ds, rendering="intrinsic")
    a_lin, a_intr = lin.tug_arrays(), intr.tug_arrays()
    assert a_intr["basis"] is None and a_intr["coords"] is None
    assert a_intr["rendering"]["name"] == "intrinsic"
    params = a_intr["rendering"]["params"]
    np.testing.assert_array_equal(params, intr.example_params.ravel())
    # the linear payload carries basis (the example images) and coords (the vertex weights) instead
    same = _nbytes(a_lin) - a_lin["basis"].nbytes - a_lin["coords"].nbytes
    assert _nbytes(a_intr) == same + params.nbytes
    assert _nbytes(a_intr) < 2 * _nbytes(a_lin)


def test_tug_canvas_sends_no_vertex_images_for_an_intrinsic_family():
    from sfwidgets.widgets import TugCanvas
    from sfwidgets.widgets.serialize import array_from_json

    rng = np.random.default_rng(2)
    ds = _drawings(rng, 3, 3, 40)
    sizes = {}
    for rendering in ("linear", "intrinsic"):
        fam = Family(ds, rendering=rendering, oracle=lambda d: True)
        fam.classify_with(budget=12)
        fam.build()
        g = TugCanvas(fam).geometry
        sizes[rendering] = sum(len(v["buffer"]) for v in g.values() if isinstance(v, dict) and "buffer" in v)
        if rendering == "intrinsic":
            r = g["rendering"]
            assert g["basis"] is None and r["counts"] == [40, 40, 40] and r["closed"] == [True] * 3
            P = array_from_json({**r["params"], "buffer": bytes(r["params"]["buffer"])})
            np.testing.assert_array_equal(P, fam.example_params.ravel())
            sizes[rendering] += len(r["params"]["buffer"])
            m = g["nVertices"]
    assert m > 30
    # before: m x 2N float64 (m x 1.9 kB); now the linear payload's size, give or take the parameters
    assert sizes["intrinsic"] <= 1.2 * sizes["linear"] + 3 * fam.example_params.shape[1] * 8


def test_an_intrinsic_tug_at_40000_points_holds_no_vertex_images():
    rng = np.random.default_rng(3)
    cx = build_labelled_complex(rng, 2, 5, 1.0)  # 561 vertices: their images would be 359 MB
    ds = _drawings(rng, 3, 20, 2000)
    space = make_space(cx, ds, rendering="intrinsic")
    w = np.array([0.5, 0.3, 0.2])
    p = 2000 * 7 + 123  # a point of curve 7
    here = space.render_weights(w)[0, p]
    tracemalloc.start()
    try:
        res = tug(space, w, p, here + [0.05, 0.02])
        arrays = space.tug_arrays()
        peak = tracemalloc.get_traced_memory()[1]
    finally:
        tracemalloc.stop()
    assert peak < 40 * 2**20, f"peak {peak / 2**20:.0f} MiB"
    assert "vertex_images" not in space.__dict__
    assert _nbytes(arrays) < 4 * 2**20
    assert res.iterations >= 1 and res.distance < 0.5 * res.distances[0]
    # the handle positions are the vertices' rendered point
    H = space.handle_positions(p)
    some = rng.choice(len(space.mesh.points), 5, replace=False)
    np.testing.assert_allclose(H[some], space.render_weights(space.mesh.points[some])[:, p], rtol=0, atol=1e-9)


def test_projection_and_morph_beyond_the_image_budget_are_refused_up_front():
    rng = np.random.default_rng(4)
    cx = build_labelled_complex(rng, 2, 6, 1.0)  # 2,145 vertices
    ds = _drawings(rng, 3, 50, 4000)  # 200,000 points: the vertex images would be 6.4 GiB
    space = make_space(cx, ds, rendering="intrinsic")
    need = 16 * len(space.mesh.points) * space.n_points
    assert need > 2 * 2**30  # sfwidgets.checks.MAX_IMAGE_BYTES
    target = space.render_weights([0.2, 0.3, 0.5])[0]
    for name, call in (
        ("project", lambda: project(space, target)),
        ("morph", lambda: morph(space, [0.8, 0.1, 0.1], [0.1, 0.1, 0.8], steps=5)),
    ):
        tracemalloc.start()
        t0 = time.perf_counter()
        try:
            with pytest.raises(
                ArgumentError, match=rf"2,145 rendered drawings of 200,000 points.*{need / 2**30:.1f} GiB"
            ):
                call()
            peak = tracemalloc.get_traced_memory()[1]
        finally:
            tracemalloc.stop()
        assert time.perf_counter() - t0 < 2.0, name
        assert peak < 64 * 2**20, f"{name}: peak {peak / 2**20:.0f} MiB"


def test_an_intrinsic_morph_holds_the_vertex_images_once_not_per_edge():
    """The morph's graph measured every mesh edge from an (edges x 2N) difference array: 975 MiB
    for hands at 1,000 points, where the vertex images are 142 MiB. Now in 8 MiB slices."""
    rng = np.random.default_rng(6)
    cx = build_labelled_complex(rng, 2, 4, 1.0)  # 153 vertices, 408 edges
    space = make_space(cx, _drawings(rng, 3, 10, 2000), rendering="intrinsic")
    images = 16 * len(space.mesh.points) * space.n_points  # 49 MB
    tracemalloc.start()
    try:
        path = morph(space, [0.8, 0.1, 0.1], [0.1, 0.1, 0.8], steps=5)
        peak = tracemalloc.get_traced_memory()[1]
    finally:
        tracemalloc.stop()
    assert path.weights.shape == (5, 3)
    assert peak < 2.5 * images, f"peak {peak / 2**20:.0f} MiB, vertex images {images / 2**20:.0f} MiB"


def test_a_tug_that_would_render_too_many_points_is_refused_up_front():
    """hands' 9,275-vertex complex with 100,000-point curves: the tug took 439 s (bounded memory);
    rendering one curve at every vertex is 927 million points, refused before any is rendered."""
    rng = np.random.default_rng(5)
    cx = build_labelled_complex(rng, 2, 6, 1.0)  # 2,145 vertices
    ds = _drawings(rng, 3, 2, 5000)  # curves of 5,000 points: 10.7 million points per tug
    space = make_space(cx, ds, rendering="intrinsic")
    t0 = time.perf_counter()
    with pytest.raises(ArgumentError, match=r"renders its curve \(5,000 points\) at each of the mesh's 2,145 vertices"):
        tug(space, np.array([0.5, 0.3, 0.2]), 10, [0.0, 0.0])
    assert time.perf_counter() - t0 < 1.0
    assert space.rendering.curve_points(10) == 5000 and make_space(cx, ds).rendering.curve_points(10) == 10_000


@settings(max_examples=40, deadline=None)
@given(
    counts=st.lists(st.tuples(st.integers(1, 9), st.booleans()), min_size=1, max_size=4),
    seed=st.integers(0, 2**32 - 1),
    k=st.integers(1, 5),
)
def test_blend_point_is_the_blended_drawings_point(counts, seed, k):
    """IntrinsicMap/LinearMap.blend_point (new): each point of every blend, curve alone = whole drawing."""
    from sfwidgets.geometry.rendering import IntrinsicMap, LinearMap

    rng = np.random.default_rng(seed)
    ds = [Drawing([rng.normal(size=(n, 2)) * 5 for n, _ in counts], closed=[c for _, c in counts]) for _ in range(3)]
    W = rng.dirichlet(np.ones(3), size=k)
    for cls in (IntrinsicMap, LinearMap):
        m = cls(ds[0])
        P = m.params_batch(ds)
        full = m.blend(W, P)
        scale = 1.0 + np.abs(full).max()
        for p in range(m.n_points):
            np.testing.assert_allclose(m.blend_point(W, P, p), full[:, p], rtol=0, atol=1e-9 * scale)
        with pytest.raises(ValueError, match="out of range"):
            m.blend_point(W, P, m.n_points)
        with pytest.raises(ValueError, match="weights must have shape"):
            m.blend_point(W[:, :2], P, 0)


def test_handle_positions_are_kept_per_point_read_only_and_bounded():
    """A drag tugs one point on every move: its curve is rendered at the vertices once, not per move."""
    from sfwidgets.ops.imagespace import HANDLE_CACHE_SIZE

    rng = np.random.default_rng(7)
    cx = build_labelled_complex(rng, 2, 3, 1.0)
    space = make_space(cx, _drawings(rng, 3, 3, 40), rendering="intrinsic")
    first = space.handle_positions(5)
    assert space.handle_positions(5) is first
    assert not first.flags.writeable
    np.testing.assert_array_equal(first, space.rendering.blend_point(space.mesh.points, space.example_params, 5))
    for p in range(HANDLE_CACHE_SIZE + 3):  # more points than are kept: the least recently used go first
        space.handle_positions(p)
        space.handle_positions(5)  # the dragged point, asked on every move, is never pushed out
    kept = space.cached("handle_positions", dict)
    assert len(kept) == HANDLE_CACHE_SIZE and 0 not in kept and HANDLE_CACHE_SIZE + 2 in kept
    assert space.handle_positions(5) is first
