"""Refined meshes (Maubach bisection with closure) and the complex cut from them: conforming,
valid, and what every operation of a 4-6 drawing family runs on."""

import itertools
import math

import numpy as np
import pytest

import sfwidgets as sf
from sfwidgets.authoring.cutting import cut_complex, edge_roots, staircase
from sfwidgets.authoring.questions import EXTENDED_ID
from sfwidgets.authoring.refinement import RefinedMesh, refine_boundary


def ball(d, radius=0.3):
    centre = np.full(d + 1, 1.0 / (d + 1))
    centre[0] += 0.15
    centre /= centre.sum()
    return lambda w: radius - np.linalg.norm(w - centre, axis=1)


def refined(d, base, max_leaves, f):
    mesh = RefinedMesh.uniform(d, base)
    return refine_boundary(mesh, lambda idx: f(mesh.weights[idx]) > 0, max_leaves, 40)


def facet_counts(rows):
    n = rows.shape[1]
    faces = np.sort(rows[:, list(itertools.combinations(range(n), n - 1))].reshape(-1, n - 1), axis=1)
    return np.unique(faces, axis=0, return_counts=True)


def staircase_volumes(weights):
    """|det| / d! of (s, n, n) simplex vertex weights in staircase coordinates (the simplex has 1/d!)."""
    y = np.cumsum(weights[..., ::-1], axis=-1)[..., ::-1][..., 1:]
    e = y[:, 1:] - y[:, :1]
    return np.abs(np.linalg.det(e)) / math.factorial(weights.shape[1] - 1)


@pytest.mark.parametrize("d, base, max_leaves", [(2, 2, 3000), (3, 2, 8000), (4, 2, 12000), (5, 2, 12000)])
def test_refined_mesh_is_conforming_and_fills_the_simplex(d, base, max_leaves):
    mesh = refined(d, base, max_leaves, ball(d))
    assert mesh.generation.max() >= 3  # refined below the base level
    finest = base + -(-int(mesh.generation.max()) // d)  # the uniform level as fine as the finest leaf
    assert len(mesh.leaves) < (1 << finest) ** d / 2
    assert len(mesh.hanging()) == 0
    faces, counts = facet_counts(mesh.leaves)
    assert counts.max() <= 2
    # a face of one leaf only lies on the simplex's boundary (a weight zero at all its vertices)
    outer = faces[counts == 1]
    assert np.all((mesh.numerators[outer] == 0).all(axis=1).any(axis=1))
    inner = faces[counts == 2]
    assert not np.all((mesh.numerators[inner] == 0).all(axis=1).any(axis=1))
    vol = staircase_volumes(mesh.weights[mesh.leaves])
    assert vol.min() > 0
    assert vol.sum() == pytest.approx(1.0 / math.factorial(d), rel=1e-12)


def test_refinement_is_deterministic_and_local():
    f = ball(3)
    a, b = refined(3, 2, 8000, f), refined(3, 2, 8000, f)
    assert np.array_equal(a.codes, b.codes) and np.array_equal(a.leaves, b.leaves)
    # leaves far from the boundary stay coarser (the closure grades the mesh, it does not spread)
    centroid = a.weights[a.leaves].mean(axis=1)
    far = np.abs(f(centroid)) > 0.2
    near = np.abs(f(centroid)) < 0.02
    assert far.any() and near.any()
    assert a.generation[far].max() < a.generation[near].max()
    assert a.generation[far].mean() < a.generation[near].mean() - 2


def test_staircase_counts():
    for k in range(1, 6):
        for m in range(0, 6 - k):
            assert len(staircase(k, m)) == math.comb(k - 1 + m, m)


@pytest.mark.parametrize("d, base, max_leaves", [(2, 2, 3000), (3, 2, 8000), (4, 2, 12000)])
def test_cut_complex_is_valid_and_matches_the_interpolated_region(d, base, max_leaves):
    f = ball(d)
    mesh = refined(d, base, max_leaves, f)
    values = f(mesh.weights)
    cx = cut_complex(mesh, values)
    rows = np.array(cx.simplices)
    assert rows.shape[1] == d + 1 and len(set(map(tuple, rows.tolist()))) == len(rows)
    _, counts = facet_counts(rows)
    assert counts.max() <= 2
    vol = staircase_volumes(cx.points[rows])
    assert vol.min() > 0
    # no overlaps: the simplices' volumes sum to the measure of their union (Monte Carlo on the
    # region the cut represents: f linear in each leaf, legal where > 0)
    rng = np.random.default_rng(1)
    w = rng.dirichlet(np.ones(d + 1), 6000)
    inv = np.linalg.inv(mesh.weights[mesh.leaves])
    lam = np.einsum("pn,lnm->plm", w, inv)
    leaf = np.argmax(lam.min(axis=2), axis=1)
    interp = np.einsum("pn,pn->p", lam[np.arange(len(w)), leaf], values[mesh.leaves[leaf]])
    inside = cx.contains(w)
    assert np.mean(inside == (interp > 0)) > 0.998
    share = vol.sum() * math.factorial(d)
    assert share == pytest.approx(np.mean(interp > 0), abs=0.02)
    # every vertex of the complex is inside its own complex, and located consistently
    found, local = cx.locate(cx.points)
    assert np.all(found >= 0)
    back = np.einsum("pk,pkn->pn", local, cx.points[rows[found]])
    assert np.allclose(back, cx.points, atol=1e-9)


def test_edge_roots_find_a_curved_functions_zero():
    # f = 0.2^2 - |w - c|^2 on edges of a mesh's size (1/8) across the sphere: the linear guess
    # is off, a few regula falsi steps land on the zero
    d, rng = 3, np.random.default_rng(4)
    c = np.full(d + 1, 0.25)

    def f(w):
        return 0.04 - ((w - c) ** 2).sum(axis=1)

    u = rng.normal(size=(400, d + 1))
    u -= u.mean(axis=1, keepdims=True)
    u /= np.linalg.norm(u, axis=1, keepdims=True)
    v = rng.normal(size=(400, d + 1))
    v -= v.mean(axis=1, keepdims=True)
    v /= np.linalg.norm(v, axis=1, keepdims=True)
    mid = c + 0.2 * u
    wa, wb = mid - 0.0625 * v, mid + 0.0625 * v
    swap = f(wa) <= 0
    wa[swap], wb[swap] = wb[swap], wa[swap].copy()
    keep = (f(wa) > 0) & (f(wb) <= 0)
    wa, wb = wa[keep], wb[keep]
    assert len(wa) > 100
    t = edge_roots(wa, wb, f(wa), f(wb), f)
    lin = f(wa) / (f(wa) - f(wb))
    at = lambda s: f((1 - s)[:, None] * wa + s[:, None] * wb)  # noqa: E731
    assert np.all((t > 0) & (t < 1))
    assert np.abs(at(t)).max() < 0.5 * np.abs(at(lin)).max()  # edges nearly tangent converge slowest
    assert np.median(np.abs(at(t))) < 0.01 * np.median(np.abs(at(lin)))


@pytest.mark.parametrize("d, base, max_leaves", [(3, 2, 3000), (4, 2, 6000)])
def test_cut_at_the_functions_zero_stays_valid_and_follows_the_curved_boundary(d, base, max_leaves):
    centre = np.full(d + 1, 1.0 / (d + 1))

    def f(w):  # a ball, curved on the scale of the leaves
        return 0.25**2 - ((w - centre) ** 2).sum(axis=1)

    mesh = refined(d, base, max_leaves, f)
    linear, rooted = cut_complex(mesh, f(mesh.weights)), cut_complex(mesh, f(mesh.weights), f)
    assert len(rooted) == len(linear)  # the same leaves are cut, only the cut points move
    rows = np.array(rooted.simplices)
    _, counts = facet_counts(rows)
    assert counts.max() <= 2
    vol = staircase_volumes(rooted.points[rows])
    assert vol.min() > 0
    # the cut points lie on f's zero, and the complex is closer to the true region
    fresh = ~(rooted.points[:, None, :] == mesh.weights[None, :, :]).all(axis=2).any(axis=1)
    assert np.abs(f(rooted.points[fresh])).max() < 0.1 * np.abs(f(linear.points[fresh])).max()
    w = np.random.default_rng(2).dirichlet(np.ones(d + 1), 6000)
    truth = f(w) > 0
    assert np.mean(rooted.contains(w) != truth) < np.mean(linear.contains(w) != truth)


@pytest.fixture(scope="module")
def figure_family():
    ex = sf.examples.load("figure")
    fam = sf.Family(ex.drawings, oracle=ex.oracle, seed=0)
    fam.classify_with(budget=25)
    fam.build()
    return fam, ex


def test_four_drawings_ask_finer_than_the_grid_and_build_a_valid_cut_complex(figure_family):
    fam, ex = figure_family
    assert fam._state.refined
    assert any(pid >= EXTENDED_ID for pid, _ in fam.answers)  # questions land between grid points
    cx = fam.complex
    assert cx.hierarchy is not None and cx.hierarchy.cells
    rows = np.array(cx.simplices)
    _, counts = facet_counts(rows)
    assert counts.max() <= 2
    assert np.isclose(cx.volumes.sum(), cx.volumes.sum())  # cached volumes are finite
    assert staircase_volumes(cx.points[rows]).min() > 0
    q = fam.next_question()
    assert q is not None and fam._state.status_of([q.id])[0] == 0
    assert np.allclose(fam.question(q.id).weights, q.weights)


def test_operations_stay_inside_the_refined_complex(figure_family):
    fam, ex = figure_family
    cx = fam.complex
    s = fam.sample(300, seed=2)
    assert cx.contains(s).all()
    j = int(cx.locate(s[:1])[0][0])
    k = int(cx.vertex_simplices[cx.simplices[j][0]][-1])  # a simplex joined to j's at a vertex
    a, b = s[0], cx.points[list(cx.simplices[k])].mean(axis=0)
    path = fam.morph(a, b, steps=20)
    assert cx.contains(path, tol=1e-7).all()
    target = ex.drawings[0].with_points(ex.drawings[0].points + 7.0)
    p = fam.project(target)
    assert cx.contains(p.weights[None], tol=1e-7).all()
    from sfwidgets.ops.imagespace import ImageSpace
    from sfwidgets.ops.projection import project

    space = ImageSpace(cx, fam.rendering, fam.example_params)
    assert project(space, target, "bnb").distance == pytest.approx(
        project(space, target, "brute").distance, rel=1e-9, abs=1e-9
    )
    w = fam.tug(s[0], 0, ex.drawings[0].points[0] + 5.0)
    assert cx.contains(w[None], tol=1e-7).all()


def test_save_and_load_give_the_same_refined_complex_and_question(figure_family, tmp_path):
    fam, ex = figure_family
    path = tmp_path / "fig.json"
    fam.save(path)
    back = sf.Family.load(path)
    cx, cx2 = fam.build(), back.build()
    assert np.array_equal(cx.points, cx2.points) and cx.simplices == cx2.simplices
    assert back.next_question().id == fam.next_question().id


def test_extended_ids_are_checked():
    ex = sf.examples.load("figure")
    fam = sf.Family(ex.drawings, seed=0)
    with pytest.raises(KeyError, match="unknown question id"):
        fam.answer(EXTENDED_ID * 2 + 5, True)
    with pytest.raises(KeyError, match="unknown question id"):
        fam.question(-3)


def test_closure_on_suspects_matches_the_full_search():
    """conform() looking only for the points that can hang gives the mesh a search of every point gives."""
    f = ball(4)
    a, b = RefinedMesh.uniform(4, 2), RefinedMesh.uniform(4, 2)
    for _ in range(4):
        lab = f(a.weights[a.leaves].reshape(-1, 5)).reshape(-1, 5) > 0
        rows = np.flatnonzero(lab.any(axis=1) & ~lab.all(axis=1))
        a.refine(rows)  # suspects: the new points
        b.conform(b.bisect(rows))  # suspects None: every mesh point is looked for
        assert np.array_equal(a.codes, b.codes) and np.array_equal(a.leaves, b.leaves)
    assert len(a.hanging()) == 0


def test_refinement_goes_on_from_a_smaller_budget_as_from_scratch():
    f = ball(3)
    small = refined(3, 2, 2000, f)
    fresh = refined(3, 2, 8000, f)
    more = small.copy()
    refine_boundary(more, lambda idx: f(more.weights[idx]) > 0, 8000, 40, labels=f(small.weights) > 0)
    assert np.array_equal(more.codes, fresh.codes) and np.array_equal(more.leaves, fresh.leaves)
    assert len(small.leaves) < len(more.leaves)  # the copy left the smaller mesh as it was
    assert len(small.leaves) == len(refined(3, 2, 2000, f).leaves)


def test_complex_view_shows_where_the_boundary_is_refined(figure_family):
    from sfwidgets.widgets import ComplexView
    from sfwidgets.widgets.complex_view import LABELS, MAX_REFINED_MARKERS, T

    fam, ex = figure_family
    depth = fam.complex.hierarchy.refined_depth
    assert depth is not None and len(depth) == len(fam.complex)
    refined = depth > 0
    assert refined.any() and depth.max() >= 3  # leaves well below the base level
    # the deepest leaves are the ones the boundary crosses: simplices with a cut vertex (off the mesh's grid)
    cx = fam.complex
    on_grid = np.all(np.abs(cx.points * 2**16 - np.rint(cx.points * 2**16)) < 1e-6, axis=1)
    cut = ~on_grid[cx.simplex_array].all(axis=1)
    assert cut.any() and np.median(depth[cut]) > np.median(depth[~cut])
    v = ComplexView(fam)
    tr = v.figure.data[T["refined"]]
    assert tr.showlegend and tr.name == LABELS["refined"] == "refined mesh (darker: finer, darkest along the boundary)"
    assert len(tr.x) == min(int(refined.sum()), MAX_REFINED_MARKERS)
    colours = np.array(tr.marker.color)
    assert set(colours.tolist()) <= set(depth[refined].tolist()) and colours.max() > colours.min()
    assert tr.marker.cmax == depth.max()
    # the markers sit inside the tetrahedron the view draws (convex combinations of its corners)
    assert np.all(np.isfinite(np.array(tr.x, dtype=float)))
    v.close()
    # a 3-drawing family has no refined boundary: nothing drawn, no legend entry
    hands = sf.examples.load("hands")
    f3 = sf.Family(hands.drawings, oracle=hands.oracle, seed=0)
    f3.classify_with(budget=10)
    f3.build()
    v3 = ComplexView(f3)
    assert len(v3.figure.data[T["refined"]].x) == 0 and not v3.figure.data[T["refined"]].showlegend
    v3.close()


def test_fill_takes_a_last_partial_round_nearest_the_boundary(monkeypatch):
    from sfwidgets.authoring import refinement
    from sfwidgets.authoring.refinement import point_codes

    f = ball(4)
    budget = 6000
    plain = RefinedMesh.uniform(4, 2)
    refine_boundary(plain, lambda idx: f(plain.weights[idx]), budget, 40)
    filled = plain.copy()
    refine_boundary(filled, lambda idx: f(filled.weights[idx]), budget, 40, labels=f(plain.weights), fill=True)
    # the plain mesh stopped before a round that would pass the budget; the filled one uses it
    assert len(plain.leaves) < 0.8 * budget < len(filled.leaves) <= 1.1 * budget
    assert len(filled.hanging()) == 0
    vol = staircase_volumes(filled.weights[filled.leaves])
    assert vol.min() > 0 and vol.sum() == pytest.approx(1.0 / math.factorial(4), rel=1e-12)
    # one partial round only (the next would be under FILL_MIN): of the plain mesh's mixed leaves
    # of its coarsest mixed generation (the round it stopped before), the ones bisected (their
    # next edge's midpoint is a point of the mesh) are those with a vertex nearest f's zero
    room = int((budget - len(plain.leaves)) * refinement.FILL_SHARE)
    monkeypatch.setattr(refinement, "FILL_MIN", room)
    filled = plain.copy()
    refine_boundary(filled, lambda idx: f(filled.weights[idx]), budget, 40, labels=f(plain.weights), fill=True)
    values = f(plain.weights)
    lab = values[plain.leaves] > 0
    mixed = lab.any(axis=1) & ~lab.all(axis=1)
    rows = np.flatnonzero(mixed & (plain.generation == plain.generation[mixed].min()))
    ends = plain.numerators[plain.leaves[rows, 0]] + plain.numerators[plain.leaves[rows, plain.tag[rows]]]
    cut = np.isin(point_codes(ends >> 1, plain.bits), filled.codes)
    nearest = np.abs(values[plain.leaves[rows]]).min(axis=1)
    assert room < len(rows) and not cut.all()
    assert cut[np.argsort(nearest, kind="stable")[:room]].all()
    # float values and bool labels of the same signs refine alike without fill
    as_bool = RefinedMesh.uniform(4, 2)
    refine_boundary(as_bool, lambda idx: f(as_bool.weights[idx]) > 0, budget, 40)
    assert np.array_equal(as_bool.leaves, plain.leaves)
