"""The complex of a refined mesh cut along the surrogate's zero level set ("marching simplices").

The paper's reconstruction keeps a leaf whole only when all its vertices are legal, so the
complex misses a layer one leaf thick along the whole boundary; in 5-D that layer is most of
the error. Here every leaf with legal and illegal vertices keeps its legal part instead:
f is taken linear inside the leaf, each edge from a legal vertex a to an illegal vertex b is
cut at f = 0, and the legal part conv(A + cut points) is triangulated.

That part is combinatorially the product of simplices Delta(A) x Delta({a itself} + B) (its
vertex q(a, b) is the cut point on edge ab, q(a, *) is a itself). Its staircase
triangulation (monotone lattice paths through the |A| x (|B| + 1) grid of vertices, rows in
order of the mesh vertex index, the column * first) is the pulling triangulation of that
order, so it is valid for any polytope of this combinatorial type and induces the same
triangulation on a face from both of the leaves sharing it: the complex stays conforming.
Cut points are keyed by their edge, so neighbouring leaves share them exactly.

Where the caller can evaluate f itself (`value_at`, the surrogate's mean), a cut point sits at
f's own zero on its edge (a few regula falsi steps from the linear guess) rather than where
the linear interpolation of the end values puts it: with the mesh a leaf or two coarser than
the boundary's curvature, the linear guess is most of the complex's error. A cut is a function
of its edge only, so shared faces still get the same cut points.
"""

from __future__ import annotations

import itertools
from functools import lru_cache

import numpy as np

from ..complex import Hierarchy, SimplicialComplex
from .refinement import RefinedMesh

#: cut points stay this far (as a fraction of the edge) from the edge's ends: no slivers
CUT_MARGIN = 1e-3


@lru_cache(maxsize=64)
def staircase(k: int, m: int) -> np.ndarray:
    """(C(k-1+m, m), k+m, 2) the (row, column) cells of every monotone path from (0, 0) to
    (k-1, m): the simplices of the staircase triangulation of Delta_{k-1} x Delta_m."""
    paths = []
    for ups in itertools.combinations(range(k - 1 + m), m):  # positions of the column steps
        i = j = 0
        cells = [(0, 0)]
        for step in range(k - 1 + m):
            if step in ups:
                j += 1
            else:
                i += 1
            cells.append((i, j))
        paths.append(cells)
    return np.array(paths, dtype=np.int64).reshape(len(paths), k + m, 2)


#: regula falsi (Illinois) steps towards f's zero on a cut edge (`cut_complex`'s value_at)
ROOT_STEPS = 4


def edge_roots(wa: np.ndarray, wb: np.ndarray, fa: np.ndarray, fb: np.ndarray, value_at, steps: int = ROOT_STEPS):
    """(k,) t in (0, 1) of a zero of f on each edge from wa (f = fa > 0) to wb (f = fb <= 0).

    Regula falsi (Illinois variant) inside the bracket, evaluating value_at((k, n) weights) -> (k,)
    f; where an evaluation does not bracket (the end values are the answers' margins, not f),
    the step keeps the linear guess. Vectorised over the edges."""
    lo, hi = np.zeros(len(fa)), np.ones(len(fa))
    f_lo, f_hi = fa.astype(np.float64).copy(), fb.astype(np.float64).copy()
    last = np.zeros(len(fa), dtype=np.int8)  # the end replaced by the previous step: +1 lo, -1 hi
    t = f_lo / (f_lo - f_hi)
    for _ in range(steps):
        f_t = np.asarray(value_at((1.0 - t)[:, None] * wa + t[:, None] * wb), dtype=np.float64)
        legal = f_t > 0
        # Illinois: the end kept twice in a row has its value halved (no one-sided stalls)
        f_hi = np.where(legal, np.where(last == 1, 0.5 * f_hi, f_hi), f_t)
        f_lo = np.where(legal, f_t, np.where(last == -1, 0.5 * f_lo, f_lo))
        lo, hi = np.where(legal, t, lo), np.where(legal, hi, t)
        last = np.where(legal, 1, -1).astype(np.int8)
        t = lo + (hi - lo) * f_lo / (f_lo - f_hi)
    return t


def cut_complex(mesh: RefinedMesh, values: np.ndarray, value_at=None) -> SimplicialComplex:
    """The complex of the legal part (values > 0) of a conforming mesh: f linear in each leaf,
    or, given value_at((k, n) weights) -> (k,) f, each cut point at f's zero on its edge."""
    values = np.asarray(values, dtype=np.float64)
    n, leaves = mesh.n, mesh.leaves
    legal = values > 0
    lab = legal[leaves]
    k_of = lab.sum(axis=1)
    n_pts = len(mesh.codes)
    weights = mesh.weights
    simplices, owners = [], []
    full = np.flatnonzero(k_of == n)
    simplices.append(np.sort(leaves[full], axis=1))
    owners.append(full)
    cut_keys = []
    for k in range(1, n):
        rows = np.flatnonzero(k_of == k)
        if not len(rows):
            continue
        m = n - k
        lv, lb = leaves[rows], lab[rows]
        # legal ids ascending, then illegal ids ascending
        key = np.where(lb, lv, lv + n_pts)
        srt = np.sort(key, axis=1)
        a_ids = srt[:, :k]
        b_ids = srt[:, k:] - n_pts
        paths = staircase(k, m)  # (P, n, 2)
        i_idx, j_idx = paths[..., 0], paths[..., 1]
        a = a_ids[:, i_idx]  # (R, P, n)
        b = np.where(j_idx > 0, b_ids[:, np.maximum(j_idx - 1, 0)], -1)
        # vertex id: a mesh point (j = 0) or a cut point keyed by its edge (a, b)
        vid = np.where(b < 0, a, n_pts + a * n_pts + np.maximum(b, 0))
        simplices.append(vid.reshape(-1, n))
        owners.append(np.repeat(rows, len(paths)))
        cut_keys.append(vid[b >= 0])
    simp = np.concatenate(simplices) if simplices else np.zeros((0, n), dtype=np.int64)
    owner = np.concatenate(owners) if owners else np.zeros(0, dtype=np.int64)
    cuts = np.unique(np.concatenate(cut_keys)) if cut_keys else np.zeros(0, dtype=np.int64)
    ca, cb = np.divmod(cuts - n_pts, n_pts)
    fa, fb = values[ca], values[cb]
    t = fa / (fa - fb) if value_at is None else edge_roots(weights[ca], weights[cb], fa, fb, value_at)
    t = np.clip(t, CUT_MARGIN, 1.0 - CUT_MARGIN)
    cut_w = (1.0 - t)[:, None] * weights[ca] + t[:, None] * weights[cb]
    # compact vertex numbering: used mesh points, then cut points
    used_mesh = np.unique(simp[simp < n_pts]) if len(simp) else np.zeros(0, dtype=np.int64)
    all_ids = np.concatenate([used_mesh, cuts])
    points = np.concatenate([weights[used_mesh], cut_w]) if len(all_ids) else np.zeros((0, n))
    new = np.searchsorted(all_ids, simp)
    hierarchy = Hierarchy(
        dim=mesh.d,
        level=mesh.base_level,
        leaf_of_simplex=mesh.base[owner],
        grid_vertex=np.zeros(0, dtype=np.int64),
        leaf_simplex=np.zeros(0, dtype=np.int64),
        cells=True,
        refined_depth=mesh.generation[owner],
    )
    return SimplicialComplex(points, np.sort(new, axis=1), hierarchy=hierarchy)
