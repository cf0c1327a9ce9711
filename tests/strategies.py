"""Random complexes and drawings for the ops tests (hypothesis strategies and plain builders).

- `delaunay_complex`: random weights in the simplex, scipy Delaunay of them in the regular
  simplex embedding, then random simplices dropped and some of their faces kept, so the
  complex has mixed dimension, holes and sometimes several parts.
- `labelled_complex`: a subdivision level with random legal labels at its grid points,
  reconstructed like the authoring layer does (each leaf keeps the face of its legal
  vertices), with a `Hierarchy` for branch and bound.
- `font_drawings` / `font_complex`: the Roboto Flex glyph families in sfwidgets/data/fonts,
  labelled by the same simple-ring rule as their CSVs (shapely), for bundled-like data.
"""

from __future__ import annotations

import itertools
import json
from pathlib import Path

import numpy as np
from hypothesis import strategies as st
from scipy.spatial import Delaunay

from sfwidgets.complex import Hierarchy, SimplicialComplex
from sfwidgets.geometry.drawing import Drawing
from sfwidgets.geometry.rendering import rendering_map
from sfwidgets.geometry.simplex import regular_simplex_embedding
from sfwidgets.geometry.subdivision import subdivision_level
from sfwidgets.ops import ImageSpace

FONTS = Path(__file__).resolve().parents[1] / "sfwidgets" / "data" / "fonts"


def maximal(faces) -> list[tuple[int, ...]]:
    """Drop faces that are proper subsets of other faces (and duplicates)."""
    faces = sorted({tuple(sorted(f)) for f in faces if f}, key=len, reverse=True)
    by_vertex: dict[int, list[frozenset]] = {}
    out = []
    for f in faces:
        fs = frozenset(f)
        if any(fs <= g for g in by_vertex.get(f[0], ())):
            continue
        out.append(f)
        for v in f:
            by_vertex.setdefault(v, []).append(fs)
    return out


def build_delaunay_complex(
    rng: np.random.Generator, n_d: int, n_points: int = 10, keep: float = 0.6, faces: float = 0.3
) -> SimplicialComplex:
    """Random Delaunay complex over n_d drawings (see module docstring)."""
    pts = np.vstack([np.eye(n_d), rng.dirichlet(np.ones(n_d), size=n_points)])
    if n_d == 2:
        order = np.argsort(pts[:, 0])
        tri = [tuple(int(v) for v in order[i : i + 2]) for i in range(len(order) - 1)]
    else:
        emb = pts @ regular_simplex_embedding(n_d)
        tri = [tuple(int(v) for v in s) for s in Delaunay(emb).simplices]
    kept, extra = [], []
    for s in tri:
        if rng.random() < keep:
            kept.append(s)
        elif rng.random() < faces:
            size = int(rng.integers(1, len(s)))
            extra.append(tuple(rng.choice(s, size=size, replace=False).tolist()))
    if not kept:
        kept.append(tri[int(rng.integers(len(tri)))])
    return SimplicialComplex(pts, maximal(kept + extra))


def complex_from_labels(d: int, level: int, legal: np.ndarray) -> SimplicialComplex:
    """Every leaf of the level keeps the face of its legal vertices; hierarchy attached."""
    lev = subdivision_level(d, level)
    legal = np.asarray(legal, dtype=bool)
    leaf_faces = [tuple(sorted(int(v) for v in leaf if legal[v])) for leaf in lev.simplices]
    simp = maximal(leaf_faces)
    if not simp:
        raise ValueError("no legal grid point")
    grid_vertex = np.unique(np.concatenate([np.array(s) for s in simp]))
    vid = {int(g): i for i, g in enumerate(grid_vertex)}
    index = {s: j for j, s in enumerate(simp)}
    leaf_of_simplex = np.full(len(simp), -1, dtype=np.int64)
    leaf_simplex = np.full(len(lev.simplices), -1, dtype=np.int64)
    members: dict[int, list[int]] = {}
    for j, s in enumerate(simp):
        for v in s:
            members.setdefault(v, []).append(j)
    for leaf, f in enumerate(leaf_faces):
        if not f:
            continue
        j = index.get(f)
        if j is None:
            fs = set(f)
            j = next(i for i in members[f[0]] if fs <= set(simp[i]))
        else:
            leaf_of_simplex[j] = leaf if leaf_of_simplex[j] < 0 else leaf_of_simplex[j]
        leaf_simplex[leaf] = j
    h = Hierarchy(
        dim=d, level=level, leaf_of_simplex=leaf_of_simplex, grid_vertex=grid_vertex, leaf_simplex=leaf_simplex
    )
    return SimplicialComplex(lev.weights[grid_vertex], [tuple(vid[v] for v in s) for s in simp], hierarchy=h)


def build_labelled_complex(rng: np.random.Generator, d: int, level: int, p_legal: float = 0.7) -> SimplicialComplex:
    lev = subdivision_level(d, level)
    legal = rng.random(len(lev.numerators)) < p_legal
    if not legal.any():
        legal[int(rng.integers(len(legal)))] = True
    return complex_from_labels(d, level, legal)


def random_drawings(rng: np.random.Generator, n_d: int, n_points: int) -> list[Drawing]:
    """n_d registered drawings: one open curve and one closed curve, jittered copies of a base shape."""
    base = rng.normal(size=(n_points, 2)) * 10.0
    cut = max(1, n_points // 2)
    out = []
    for _ in range(n_d):
        p = base + rng.normal(size=base.shape) * 4.0
        curves = [p[:cut], p[cut:]] if n_points > 1 else [p]
        out.append(Drawing(curves, closed=[False, True][: len(curves)]))
    return out


def make_space(cx: SimplicialComplex, drawings, rendering: str = "linear", refine: int = 0) -> ImageSpace:
    rmap = rendering_map(rendering, drawings[0])
    return ImageSpace(cx, rmap, rmap.params_batch(drawings), refine=refine)


def font_drawings(name: str = "robotoflex_y_3masters") -> list[Drawing]:
    data = json.loads((FONTS / f"{name}.json").read_text())
    return [Drawing([np.array(c, dtype=float) for c in master], closed=True) for master in data["contours"]]


def glyph_legal(drawings: list[Drawing], W: np.ndarray) -> np.ndarray:
    """The fonts' labelling rule: every contour a simple ring, contours apart in master 0 stay apart."""
    import shapely

    pts = np.tensordot(W, np.stack([d.points for d in drawings]), axes=1)  # (k, N, 2)
    off = drawings[0].offsets
    first = [shapely.LinearRing(drawings[0].points[off[c] : off[c + 1]]) for c in range(len(off) - 1)]
    apart = [(a, b) for a, b in itertools.combinations(range(len(first)), 2) if not first[a].intersects(first[b])]
    out = np.ones(len(W), dtype=bool)
    for i, p in enumerate(pts):
        rings = [shapely.LinearRing(p[off[c] : off[c + 1]]) for c in range(len(off) - 1)]
        ok = all(r.is_simple and abs(shapely.Polygon(r).area) > 1e-6 for r in rings)
        ok = ok and not any(rings[a].intersects(rings[b]) for a, b in apart)
        out[i] = ok
    return out


def font_complex(name: str = "robotoflex_y_3masters", level: int = 4) -> tuple[SimplicialComplex, list[Drawing]]:
    drawings = font_drawings(name)
    lev = subdivision_level(len(drawings) - 1, level)
    return complex_from_labels(len(drawings) - 1, level, glyph_legal(drawings, lev.weights)), drawings


# ---------------------------------------------------------------------- hypothesis strategies
seeds = st.integers(min_value=0, max_value=2**32 - 1)


@st.composite
def delaunay_complexes(draw, min_nd: int = 2, max_nd: int = 4):
    n_d = draw(st.integers(min_nd, max_nd))
    n_points = draw(st.integers(2, 9))
    rng = np.random.default_rng(draw(seeds))
    return build_delaunay_complex(rng, n_d, n_points)


@st.composite
def labelled_complexes(draw, min_d: int = 1, max_d: int = 3, max_level: int = 3):
    d = draw(st.integers(min_d, max_d))
    level = draw(st.integers(0, max_level if d < 3 else min(max_level, 2)))
    p = draw(st.floats(0.3, 0.95))
    rng = np.random.default_rng(draw(seeds))
    return build_labelled_complex(rng, d, level, p)


@st.composite
def spaces(draw, hierarchy: bool | None = None, max_points: int = 12):
    """(ImageSpace, rng) over a random complex with random linear drawings."""
    use_grid = draw(st.booleans()) if hierarchy is None else hierarchy
    cx = draw(labelled_complexes()) if use_grid else draw(delaunay_complexes())
    rng = np.random.default_rng(draw(seeds))
    drawings = random_drawings(rng, cx.n_d, draw(st.integers(1, max_points)))
    return make_space(cx, drawings), rng


# ---------------------------------------------------------------------- public arguments
# Values the public API must refuse (with a message naming the argument) or accept exactly;
# sfwidgets.checks holds the rules, these draw from both sides of every boundary.
WEIGHT_TOL = 1e-9  # the one tolerance of convex weights (sfwidgets.checks.WEIGHT_TOL)
MAX_COORDINATE = 1e15  # sfwidgets.checks.MAX_COORDINATE

#: anything that is not an integer: fractional and integral floats (2.0 is refused too: no
#: silent truncation), nan, inf, bools, numpy floats and bools, text, None, containers
not_integers = st.one_of(
    st.floats(allow_nan=True, allow_infinity=True),
    st.floats(-1e6, 1e6).map(lambda x: np.float64(x)),
    st.booleans(),
    st.just(np.True_),
    st.just(np.False_),
    st.text(max_size=3),
    st.none(),
    st.lists(st.integers(0, 3), max_size=2),
)

#: labels that are not True/False/1/0: text ("no" is truthy), None, other numbers, containers
bad_labels = st.one_of(
    st.text(max_size=4),
    st.none(),
    st.integers().filter(lambda v: v not in (0, 1)),
    st.floats(allow_nan=True),
    st.lists(st.booleans(), max_size=2),
)
good_labels = st.one_of(st.booleans(), st.sampled_from([np.True_, np.False_, 0, 1, np.int64(1), np.int8(0)]))

#: floats that are not finite
non_finite = st.sampled_from([float("nan"), float("inf"), float("-inf")])


@st.composite
def good_weights(draw, n_d: int):
    """Convex weights, sometimes off by less than the tolerance (accepted everywhere)."""
    w = np.random.default_rng(draw(seeds)).dirichlet(np.ones(n_d))
    if draw(st.booleans()):
        w = w.copy()
        w[draw(st.integers(0, n_d - 1))] += draw(st.floats(-0.5, 0.5)) * WEIGHT_TOL
    return w


@st.composite
def bad_weights(draw, n_d: int):
    """Not convex weights over n_d drawings: a negative entry, a sum off by more than the
    tolerance, a NaN or infinite entry, or the wrong length (refused everywhere)."""
    w = np.random.default_rng(draw(seeds)).dirichlet(np.ones(n_d))
    kind = draw(st.sampled_from(["negative", "sum", "non-finite", "length"]))
    i = draw(st.integers(0, n_d - 1))
    if kind == "negative":
        w[i] = -draw(st.floats(10 * WEIGHT_TOL, 1.0))
        w[(i + 1) % n_d] += 1.0 - w.sum()  # still sums to 1
    elif kind == "sum":
        w[i] += draw(st.floats(10 * WEIGHT_TOL, 1.0)) * draw(st.sampled_from([-1, 1]))
        w = np.abs(w)
    elif kind == "non-finite":
        w[i] = draw(non_finite)
    else:
        w = np.append(w, 0.0) if draw(st.booleans()) or n_d < 2 else w[:-1]
    return w


#: a coordinate beyond the largest the library computes with (finite)
huge_coordinates = st.floats(min_value=MAX_COORDINATE * 1.0001, max_value=1e308).map(
    lambda x: x if x > MAX_COORDINATE else 2 * MAX_COORDINATE
)
