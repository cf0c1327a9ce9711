"""Hierarchical midpoint subdivision of the interpolation simplex.

We use Freudenthal's (Kuhn's) edgewise subdivision instead of the paper's appendix
algorithm. It has the properties the paper asks of its scheme and more:

* every simplex splits into 2^d children that fill it without overlap;
* every new sample point is the midpoint of an edge of the level above;
* the mesh of every level is *conforming* (neighbouring leaves share whole faces),
  because level L is exactly the Freudenthal triangulation of the grid with spacing
  2^-L, restricted to the simplex;
* all leaves have the same shape (no slivers however deep one goes), and point
  location is O(d log d) per point with no search: scale, floor, sort.

Coordinates. Barycentric weights w (n = d + 1 entries) map to the "staircase"
coordinates y_i = w_i + ... + w_d (i = 1..d), so the simplex is
1 >= y_1 >= ... >= y_d >= 0. At level L we scale by s = 2^L: the sample points are the
integer z with s >= z_1 >= ... >= z_d >= 0 (all weights that are multiples of 1/s), and a
leaf is a base corner a plus a permutation p of the axes: vertices a, a + e_p1,
a + e_p1 + e_p2, ..., a + 1.

The scheme (children of a reference simplex) depends only on the dimension and is
cached per dimension (`child_scheme`); whole levels are cached per (dimension, level).
"""

from __future__ import annotations

import itertools
import math
from dataclasses import dataclass
from functools import cache, lru_cache

import numpy as np

KEY_BITS = 24  # weights are stored exactly as integer numerators over 2**KEY_BITS
MAX_DEPTH = KEY_BITS


def weights_to_staircase(w: np.ndarray) -> np.ndarray:
    """(k, n) barycentric weights -> (k, n-1) staircase coordinates y_i = sum_{j>=i} w_j."""
    w = np.asarray(w, dtype=np.float64)
    tail = np.cumsum(w[:, ::-1], axis=1)[:, ::-1]
    return tail[:, 1:]


def staircase_to_weights(y: np.ndarray) -> np.ndarray:
    """Inverse of `weights_to_staircase`."""
    y = np.asarray(y, dtype=np.float64)
    k = y.shape[0]
    full = np.hstack([np.ones((k, 1)), y, np.zeros((k, 1))])
    return full[:, :-1] - full[:, 1:]


@cache
def child_scheme(d: int) -> tuple[tuple[tuple[int, int], ...], ...]:
    """The 2^d children of a d-simplex v_0..v_d as tuples of vertex pairs (i, j).

    (i, i) is the parent's vertex v_i, (i, j) with i < j the midpoint of edge v_i v_j.
    Computed once per dimension from the level-1 Freudenthal triangulation.
    """
    level = subdivision_level(d, 1)
    scheme = []
    for simplex in level.simplices:
        pts = level.numerators[simplex]  # (d+1, n) numerators over 2
        pairs = []
        for row in pts:
            nz = np.flatnonzero(row)
            pairs.append((int(nz[0]), int(nz[0])) if len(nz) == 1 else (int(nz[0]), int(nz[1])))
        scheme.append(tuple(pairs))
    return tuple(scheme)


@dataclass(frozen=True)
class SubdivisionLevel:
    """All sample points and leaf simplices of one level of the hierarchy.

    numerators: (p, n) int64, the points' weights times 2^level (exact).
    simplices: (s, n) int64 indices into the points, one row per leaf, in Freudenthal order
        (vertex 0 = base corner); shared faces appear with the same indices.
    parent: (s,) index of each leaf's parent leaf at level - 1 (-1 at level 0).
    """

    dim: int
    level: int
    numerators: np.ndarray
    simplices: np.ndarray
    parent: np.ndarray

    @property
    def scale(self) -> int:
        return 1 << self.level

    @property
    def weights(self) -> np.ndarray:
        return self.numerators / float(self.scale)

    @property
    def keys(self) -> np.ndarray:
        """Exact integer keys (numerators over 2**KEY_BITS) of the points, (p, n)."""
        return self.numerators << (KEY_BITS - self.level)

    def edges(self) -> np.ndarray:
        """(e, 2) unique edges of the level's leaves (sorted index pairs)."""
        return _simplex_edges(self.simplices)

    def cell_weights(self) -> np.ndarray:
        """(s, n, n) barycentric weights of every leaf's vertices."""
        return self.weights[self.simplices]


def _simplex_edges(simplices: np.ndarray) -> np.ndarray:
    n = simplices.shape[1]
    pairs = np.array(list(itertools.combinations(range(n), 2)), dtype=np.int64)
    if len(pairs) == 0:
        return np.zeros((0, 2), dtype=np.int64)
    e = np.sort(simplices[:, pairs].reshape(-1, 2), axis=1)
    if not len(e):
        return e
    m = int(e.max()) + 1  # one int64 code per edge: np.unique(axis=0) sorts rows as slow void scalars
    return np.stack(np.divmod(np.unique(e[:, 0] * m + e[:, 1]), m), axis=1)


def _perm_code(perm: np.ndarray, d: int) -> np.ndarray:
    """Integer code of each permutation row (mixed radix d)."""
    code = np.zeros(len(perm), dtype=np.int64)
    for i in range(d):
        code = code * d + perm[:, i]
    return code


def _leaf_code(base: np.ndarray, perm: np.ndarray, s: int, d: int) -> np.ndarray:
    code = np.zeros(len(base), dtype=np.int64)
    for i in range(d):
        code = code * s + base[:, i]
    return code * (d**d) + _perm_code(perm, d)


def _enumerate_leaves(d: int, s: int) -> tuple[np.ndarray, np.ndarray]:
    """Bases (c, d) and permutations (c, d) of the Freudenthal simplices inside the scaled simplex."""
    if d == 0:
        return np.zeros((1, 0), dtype=np.int64), np.zeros((1, 0), dtype=np.int64)
    # non-increasing bases in [0, s-1]^d
    bases = np.array(list(itertools.combinations_with_replacement(range(s - 1, -1, -1), d)), dtype=np.int64)
    perms = np.array(list(itertools.permutations(range(d))), dtype=np.int64)
    rank = np.argsort(perms, axis=1)  # rank[p, axis] = step at which axis is incremented
    # where base_i == base_{i+1}, axis i must be incremented before axis i+1
    eq = bases[:, :-1] == bases[:, 1:]  # (B, d-1)
    ok_perm = rank[:, :-1] < rank[:, 1:]  # (P, d-1)
    valid = ~(eq[:, None, :] & ~ok_perm[None, :, :]).any(axis=2)  # (B, P)
    bi, pi = np.nonzero(valid)
    return bases[bi], perms[pi]


def _leaf_vertices(base: np.ndarray, perm: np.ndarray, d: int) -> np.ndarray:
    """(c, d+1, d) integer staircase coordinates of the leaves' vertices."""
    c = len(base)
    steps = np.zeros((c, d + 1, d), dtype=np.int64)
    rows = np.arange(c)
    for j in range(d):
        steps[:, j + 1] = steps[:, j]
        steps[rows, j + 1, perm[:, j]] += 1
    return base[:, None, :] + steps


def _staircase_int_to_numerators(z: np.ndarray, s: int) -> np.ndarray:
    """Integer staircase coordinates (..., d) -> weight numerators (..., d+1) over s."""
    shape = z.shape[:-1]
    full = np.concatenate(
        [np.full(shape + (1,), s, dtype=np.int64), z, np.zeros(shape + (1,), dtype=np.int64)], axis=-1
    )
    return full[..., :-1] - full[..., 1:]


def locate_in_level(w: np.ndarray, d: int, level: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Freudenthal cell of each weight vector at a level.

    Returns (base (k, d) int, perm (k, d) int, local (k, d+1) float): the leaf's base corner,
    axis order and the point's barycentric coordinates in that leaf (vertex order as in
    `_leaf_vertices`). Points on shared faces get one of the leaves containing them.
    """
    s = 1 << level
    w = np.atleast_2d(np.asarray(w, dtype=np.float64))
    z = weights_to_staircase(w) * s
    base = np.clip(np.floor(z), 0, s - 1).astype(np.int64)
    # keep bases non-increasing (floating noise at the upper/lower boundary)
    base = np.minimum.accumulate(base, axis=1)
    frac = np.clip(z - base, 0.0, 1.0)
    # descending fractional parts; stable so that equal parts keep axis order (stays inside the simplex)
    perm = np.argsort(-frac, axis=1, kind="stable")
    f_sorted = np.take_along_axis(frac, perm, axis=1)
    k = len(w)
    local = np.empty((k, d + 1))
    local[:, 0] = 1.0 - f_sorted[:, 0]
    local[:, 1:d] = f_sorted[:, :-1] - f_sorted[:, 1:]
    local[:, d] = f_sorted[:, -1]
    return base, perm, np.clip(local, 0.0, None)


@lru_cache(maxsize=32)
def subdivision_level(d: int, level: int) -> SubdivisionLevel:
    """Level `level` of the hierarchical subdivision of the d-simplex (cached)."""
    if not 0 <= level <= MAX_DEPTH:
        raise ValueError(f"subdivision level must be between 0 and {MAX_DEPTH}, got {level}")
    if not 0 <= d <= 8:
        raise ValueError(f"dimension must be between 0 and 8 (at most 9 drawings), got {d}")
    s = 1 << level
    base, perm = _enumerate_leaves(d, s)
    verts = _leaf_vertices(base, perm, d)  # (c, d+1, d)
    num = _staircase_int_to_numerators(verts, s)  # (c, d+1, n)
    flat = num.reshape(-1, d + 1)
    # rows in lexicographic order, as np.unique(flat, axis=0) gives them, through one int64 code per
    # row (numerators lie in 0..s, so the mixed-radix code sorts like the row)
    _, first, inverse = np.unique(_codes(flat, s + 1), return_index=True, return_inverse=True)
    points = flat[first]
    simplices = inverse.reshape(len(base), d + 1).astype(np.int64)
    if level == 0 or d == 0:
        parent = np.full(len(base), -1, dtype=np.int64)
    else:
        coarse = subdivision_level(d, level - 1)
        centroid = num.mean(axis=1) / s
        pb, pp, _ = locate_in_level(centroid, d, level - 1)
        sorted_codes, order = _leaf_lookup(d, level - 1)
        parent = order[np.searchsorted(sorted_codes, _leaf_code(pb, pp, s // 2, d))]
        assert len(coarse.simplices) == len(sorted_codes)
    return SubdivisionLevel(dim=d, level=level, numerators=points.astype(np.int64), simplices=simplices, parent=parent)


def leaf_index(w: np.ndarray, d: int, level: int) -> tuple[np.ndarray, np.ndarray]:
    """Index of the leaf (in `subdivision_level(d, level).simplices`) containing each w,
    and w's barycentric coordinates in that leaf, aligned with the leaf's vertex columns."""
    s = 1 << level
    base, perm, local = locate_in_level(w, d, level)
    sorted_codes, order = _leaf_lookup(d, level)
    pos = np.searchsorted(sorted_codes, _leaf_code(base, perm, s, d))
    return order[pos], local


@lru_cache(maxsize=32)
def _leaf_lookup(d: int, level: int) -> tuple[np.ndarray, np.ndarray]:
    """Sorted leaf codes of a level and the leaf index of each (for searchsorted)."""
    s = 1 << level
    cb, cp = _enumerate_leaves(d, s)
    codes = _leaf_code(cb, cp, s, d)
    order = np.argsort(codes)
    return codes[order], order


def expected_counts(d: int, level: int) -> tuple[int, int]:
    """(points, leaves) at a level: C(2^L + d, d) and 2^(L d)."""
    s = 1 << level
    return math.comb(s + d, d), s**d


def _codes(numerators: np.ndarray, base: int) -> np.ndarray:
    code = np.zeros(len(numerators), dtype=np.int64)
    for i in range(numerators.shape[1]):
        code = code * base + numerators[:, i]
    return code


@lru_cache(maxsize=32)
def midpoint_diamonds(d: int, level: int) -> tuple[np.ndarray, np.ndarray]:
    """For the points born at `level`: their indices in the level, and the vertices of every
    leaf of level-1 that contains their parent edge (indices into level-1, padded with -1).

    A new point whose 'diamond' of coarse vertices all carry one label can take that label
    without a question (the adaptive strategy).
    """
    if level < 1:
        raise ValueError("points are born at level 1 or deeper")
    fine = subdivision_level(d, level)
    coarse = subdivision_level(d, level - 1)
    n = d + 1
    pairs = np.array(list(itertools.combinations(range(n), 2)), dtype=np.int64)
    leaves = coarse.simplices  # (L, n)
    a = leaves[:, pairs[:, 0]]  # (L, E)
    b = leaves[:, pairs[:, 1]]
    mid_num = coarse.numerators[a] + coarse.numerators[b]  # (L, E, n) over 2^level
    base = (1 << level) + 1
    fine_codes = _codes(fine.numerators, base)
    order = np.argsort(fine_codes)
    mid = order[np.searchsorted(fine_codes[order], _codes(mid_num.reshape(-1, n), base))]  # (L*E,)
    verts = np.repeat(leaves, len(pairs), axis=0)  # (L*E, n)
    code = np.unique(mid[:, None] * len(coarse.numerators) + verts)
    mids, vs = np.divmod(code, len(coarse.numerators))
    new_points, starts, counts = np.unique(mids, return_index=True, return_counts=True)
    k = int(counts.max())
    out = np.full((len(new_points), k), -1, dtype=np.int64)
    col = np.arange(len(mids)) - np.repeat(starts, counts)
    out[np.repeat(np.arange(len(new_points)), counts), col] = vs
    return new_points, out
